"""STriDER instantaneous kinematics (thesis Ch. 4) and the derived pieces of its singularity
analysis (Ch. 5): joint screws, reciprocal screws, J_x and J_q, and the twist mapping.

Conventions (docs/conventions.md):

- Ch. 4 renumbers the joints: $1, $2, $3 of leg i are the rotator, flexure and knee, i.e. the
  DH angles theta2i, theta3i, theta4i of Ch. 1-2; $4, $5, $6 are the passive foot joints, three
  orthogonal revolutes through the foot along the body axes x_B, y_B, z_B (Eq. 4.5).
- Screws are [S; So] with So = r x S, twists [w; v] with v the velocity of the point at the body
  origin, both in body-frame components (derive/kinematics/screws.py).
- Sign of Eq. 4.10: with $B the twist of the body relative to the ground (body frame) and q' the
  DH angle rates, J_x $B = -J_q q'. The printed "+" holds for rates measured from the ground to
  the body; the chain here runs body -> foot, so ground-relative-to-body = sum q'_j $_j.
- Eq. 4.10's diagonal misprint: entries 2 and 3 are $r2i^T $2i and $r3i^T $3i. Closed forms
  -L3 cos th3 - L4 cos(th3 + th4), 4 L3 L4 sin th4 / f1 with f1 = 4 L4, and
  -4 L3 L4 sin th4 / f2 with f2 = 4 sqrt(L3^2 + L4^2 + 2 L3 L4 cos th4).

Two forms of every quantity live here: the *thesis form* (Eqs. 4.5-4.9 built literally from the
Table 1.2 chain, in the geometry symbols; the reference the tests evaluate with mpmath and the
benchmark lambdifies), and the *emitted form* (the same vectors composed in the leg plane,
in the leg-model symbols, with unit directions exact rather than normalised by a square root).

Why this module (generated/parloco_strider_jacobian.c) stays now that the strider module runs on
the general stance kernels (parloco_stance_jacobian.h, derive/legs/stance_jacobian.py): it is the
thesis's own formulation, Eqs. 4.7-4.9 row by row in the leg plane, which the general rule does
not reproduce where its line is a pencil (the foot on the rotator axis, Eq. 5.1: the strider
module completes those rows from Eqs. 4.8-4.9 itself). parloco_gen calls none of it at runtime;
it is the independent reference the general kernels are measured against: the thesis-form
tests (tests/test_strider_jacobian_vs_sympy.py against the printed equations,
tests/test_strider_jacobian.py's C entry points, tests/c/test_c_jacobian.c, the fuzz and
cross-compiled vectors) and bench/bench_strider_jacobian.py's thesis row and lambdify baseline.
"""
from __future__ import annotations

import sympy as sp

from derive.codegen.spec import Arg, CModule, FunctionSpec, Macro, Output
from derive.kinematics.screws import cross, dot, line, reciprocal_product, screw_transpose
from derive.legs import stance_jacobian
from derive.robots import strider
from derive.robots.strider import (
    JOINTS,
    JOINTS_DOC,
    LEG_GEOMETRY,
    LEG_MODEL,
    LEG_MODEL_DOC,
    POSE_DOC,
    L2,
    L3,
    L4,
    in_model_terms,
    leg_frames_in_body,
    theta3,
    theta4,
)

HALF_PI = sp.pi / 2
UNIT = (sp.Matrix([1, 0, 0]), sp.Matrix([0, 1, 0]), sp.Matrix([0, 0, 1]))

# ---------------------------------------------------------------------------------------
# Thesis form: Eqs. 4.5-4.10 exactly as printed (geometry symbols, Table 1.2 chain)
# ---------------------------------------------------------------------------------------


def thesis_joint_points_and_axes(geometry=LEG_GEOMETRY, joints=JOINTS):
    """Eqs. 4.5-4.6: axes S_1i..S_6i and points r_1i..r_4i of leg i in the body frame."""
    frames = leg_frames_in_body(geometry, joints)
    axes = [frames[k][:3, 2] for k in (1, 2, 3)] + list(UNIT)
    points = [frames[k][:3, 3] for k in (1, 2, 3, 4)]
    return axes, points


def thesis_joint_screws(geometry=LEG_GEOMETRY, joints=JOINTS) -> list[sp.Matrix]:
    """Eqs. 4.5-4.6: $1i..$6i as [S; r x S]; r_4i = r_5i = r_6i is the foot."""
    axes, points = thesis_joint_points_and_axes(geometry, joints)
    on = points[:3] + [points[3]] * 3
    return [line(r, s) for r, s in zip(on, axes)]


def thesis_reciprocal_screws(geometry=LEG_GEOMETRY, joints=JOINTS) -> list[sp.Matrix]:
    """Eqs. 4.7-4.9: $r1i (through the foot along S_2i = S_3i), $r2i (the shank line, along
    r4 - r3) and $r3i (the line from the flexure origin r2 to the foot), unit directions."""
    axes, points = thesis_joint_points_and_axes(geometry, joints)
    r2, r3, foot = points[1], points[2], points[3]

    def unit(v):
        return v / sp.sqrt(dot(v, v))

    return [line(foot, axes[1]), line(foot, unit(foot - r3)), line(foot, unit(foot - r2))]


def thesis_jq_diagonal(geometry=LEG_GEOMETRY, joints=JOINTS) -> list[sp.Expr]:
    """Eq. 4.10 with the misprint corrected: $rji^T $ji for j = 1, 2, 3 (orthogonal product)."""
    screws = thesis_joint_screws(geometry, joints)
    return [reciprocal_product(r, s)
            for r, s in zip(thesis_reciprocal_screws(geometry, joints), screws[:3])]


def jq_closed_form(l3=L3, l4=L4, th3=theta3, th4=theta4) -> list[sp.Expr]:
    """The J_q diagonal of one leg (Eq. 4.10 corrected; f1 = 4 L4, f2 = 4 |r4 - r2|)."""
    f1 = 4 * l4
    f2 = 4 * sp.sqrt(l3**2 + l4**2 + 2 * l3 * l4 * sp.cos(th4))
    return [-sp.cos(th3) * l3 - sp.cos(th3 + th4) * l4,
            4 * sp.sin(th4) * l3 * l4 / f1,
            -4 * sp.sin(th4) * l3 * l4 / f2]


def thesis_jx_rows(geometry=LEG_GEOMETRY, joints=JOINTS) -> list[sp.Matrix]:
    """Eq. 4.10: the three rows [Sor^T, Sr^T] of J_x for leg i (screw transposes)."""
    return [screw_transpose(r) for r in thesis_reciprocal_screws(geometry, joints)]


# ---------------------------------------------------------------------------------------
# Emitted form: the leg plane, in the leg-model symbols
# ---------------------------------------------------------------------------------------


class LegPlane:
    """The vectors of one leg in the body frame, composed so that CSE sees the structure.

    Frame {1i} is constant; frame {2i} turns with theta2 about z_1 (the rotator axis). The
    flexure and knee axes are both z_2 (Rz(theta3), Rz(theta4) keep z), so the thigh and shank
    directions are x_3 = c3 x_2 + s3 y_2 and x_4 = c34 x_2 + s34 y_2 with c34 = cos(th3 + th4)
    expanded into products (no extra sin/cos call).
    """

    def __init__(self):
        frames = leg_frames_in_body()
        frame1 = frames[1].applyfunc(in_model_terms)
        rotation1, self.origin1 = frame1[:3, :3], frame1[:3, 3]
        self.z1 = rotation1[:, 2]
        link2 = strider.leg_link_transforms()[1]  # Rz(theta2 - pi/2) Tz(L2) Rx(pi/2)
        rotation2 = rotation1 * link2[:3, :3]
        self.x2, self.y2, self.z2 = rotation2[:, 0], rotation2[:, 1], rotation2[:, 2]
        self.hip = self.origin1 + L2 * self.z1  # r_2i: where the rotator and flexure axes meet
        c3, s3, c4, s4 = sp.cos(theta3), sp.sin(theta3), sp.cos(theta4), sp.sin(theta4)
        self.c3, self.s4 = c3, s4
        self.c34 = c3 * c4 - s3 * s4
        self.s34 = s3 * c4 + c3 * s4
        self.x3 = c3 * self.x2 + s3 * self.y2
        self.x4 = self.c34 * self.x2 + self.s34 * self.y2
        self.knee = self.hip + L3 * self.x3  # r_3i
        self.foot = self.knee + L4 * self.x4  # r_4i = P_i
        # |r4 - r2| (f2 / 4 of Eq. 4.10) as the norm of r4 - r2 = u x_2 + v y_2 itself, not as
        # sqrt(L3^2 + L4^2 + 2 L3 L4 cos th4): that difference cancels when L3 ~ L4 and the
        # knee is folded (th4 ~ pi), costing eps (L3 + L4)^2 / |r4 - r2|^2 of relative accuracy
        # (the fuzzer found |Sr| = 1 + 3e-9); the norm of the vector keeps Sr unit to rounding.
        u = L3 * c3 + L4 * self.c34
        v = L3 * s3 + L4 * self.s34
        self.hip_to_foot = sp.sqrt(u**2 + v**2)

    def joint_screws(self) -> list[sp.Matrix]:
        """$1..$6 of Eqs. 4.5-4.6 as [S; r x S]."""
        return [line(self.origin1, self.z1), line(self.hip, self.z2), line(self.knee, self.z2),
                *(line(self.foot, e) for e in UNIT)]

    def jx_rows(self) -> list[sp.Matrix]:
        """Rows [Sor; Sr] of Eqs. 4.7-4.10; |x_4| = 1 exactly, and r4 - r2 = L3 x_3 + L4 x_4."""
        toward_foot = (L3 * self.x3 + L4 * self.x4) / self.hip_to_foot
        return [screw_transpose(line(self.foot, self.z2)),
                screw_transpose(line(self.foot, self.x4)),
                sp.Matrix([*(cross(self.hip, self.foot) / self.hip_to_foot), *toward_foot])]

    def jq_diagonal(self) -> list[sp.Expr]:
        """The closed forms of the J_q diagonal (the tests check them against the screws)."""
        return [-L3 * self.c3 - L4 * self.c34, L3 * self.s4, -L3 * L4 * self.s4 / self.hip_to_foot]


# ---------------------------------------------------------------------------------------
# Function specs
# ---------------------------------------------------------------------------------------

TWIST_DOC = ("twist [w; v]: angular velocity [rad/s] and velocity of the body origin [m/s]")


def _leg_model_arg() -> Arg:
    return Arg.array_arg("leg_model", LEG_MODEL, LEG_MODEL_DOC)


def _joints_arg() -> Arg:
    return Arg.array_arg("joints", JOINTS, JOINTS_DOC)


def _flat(vectors) -> tuple[sp.Expr, ...]:
    return tuple(e for v in vectors for e in v)


def spec_leg_joint_screws(plane: LegPlane) -> FunctionSpec:
    return FunctionSpec(
        name="parloco_strider_jacobian_leg_joint_screws",
        brief="The six joint screws of one leg in the body frame.",
        equation="Eqs. 4.5-4.6 (Ch. 4 numbering: $1, $2, $3 = rotator, flexure, knee)",
        details=(
            "screws[6*j .. 6*j+5] is $_(j+1) = [S; So], So = r x S, for j = 0 (rotator, axis z_1 "
            "through the origin of frame {1i}), 1 (flexure, z_2 through r_2i), 2 (knee, z_3 = z_2 "
            "through r_3i), 3, 4, 5 (the passive foot joints: x_B, y_B, z_B through the foot)."
        ),
        inputs=(_leg_model_arg(), _joints_arg()),
        outputs=(Output("screws", "six unit screws [S; So] in the body frame [-, m]",
                        _flat(plane.joint_screws())),),
    )


def spec_leg_jacobian_rows(plane: LegPlane) -> FunctionSpec:
    return FunctionSpec(
        name="parloco_strider_jacobian_leg_rows",
        brief="Leg i's three rows of J_x (reciprocal screws) and its J_q diagonal entries.",
        equation="Eqs. 4.7-4.10 (J_q entries 2, 3 corrected to $r2i^T $2i, $r3i^T $3i)",
        details=(
            "J_x_rows[6*j .. 6*j+5] = [Sor; Sr] of the reciprocal screw of joint j = 0 (rotator: "
            "through the foot along the flexure axis, Eq. 4.7), 1 (flexure: the shank line, Eq. "
            "4.8), 2 (knee: from r_2i to the foot, Eq. 4.9); unit Sr. J_q[j] = $rj^T $j: "
            "-L3 cos th3 - L4 cos(th3 + th4), L3 sin th4, -L3 L4 sin th4 / |r_4i - r_2i|. With $B "
            "the body twist relative to the ground in the body frame and q' the DH rates: "
            "J_x_rows[j] . $B = -J_q[j] q'_j."
        ),
        inputs=(_leg_model_arg(), _joints_arg()),
        outputs=(
            Output("J_x_rows", "three rows [Sor; Sr] of J_x [m, -]", _flat(plane.jx_rows())),
            Output("J_q", "three diagonal entries of J_q [m]", tuple(plane.jq_diagonal())),
        ),
    )


def spec_leg_shank_rate(plane: LegPlane) -> FunctionSpec:
    rates = sp.symbols("rate_2 rate_3 rate_4", real=True)
    omega = sp.symbols("omega_0:3", real=True)
    shank = sp.Matrix(omega) + rates[0] * plane.z1 + (rates[1] + rates[2]) * plane.z2
    return FunctionSpec(
        name="strider_jacobian_leg_foot_rates",
        brief="Passive foot joint rates: angular velocity of the shank relative to the ground.",
        equation="Eq. 4.3 for the passive screws $4, $5, $6 (x_B, y_B, z_B through the foot)",
        details="w_shank = w_B + th2' z_1 + (th3' + th4') z_2 (the flexure and knee axes are both z_2).",
        inputs=(_leg_model_arg(), _joints_arg(),
                Arg.array_arg("joint_rates", rates, "(th2', th3', th4') of the leg [rad/s]"),
                Arg.array_arg("omega", omega, "body angular velocity w_B [rad/s]")),
        outputs=(Output("foot_rates", "shank angular velocity relative to the ground [rad/s]",
                        tuple(shank)),),
        static=True,
    )


def _twist_mapping(name: str, to_global: bool) -> FunctionSpec:
    """The general stance's Eq. 4.11 map, in the thesis's frame names (body, global)."""
    return stance_jacobian.spec_twist_mapping(name, to_global, ("body", "global"), "Body twist", TWIST_DOC, POSE_DOC)


def module() -> CModule:
    plane = LegPlane()
    displacement = strider.module()
    return CModule(
        name="strider_jacobian",
        brief="STriDER instantaneous kinematics: screw-based Jacobians, conditioning, twists.",
        functions=(
            spec_leg_shank_rate(plane),
            spec_leg_joint_screws(plane),
            spec_leg_jacobian_rows(plane),
            _twist_mapping("parloco_strider_twist_to_global", True),
            _twist_mapping("parloco_strider_twist_to_body", False),
        ),
        macros=(
            Macro("PARLOCO_STRIDER_JACOBIAN_ROWS", "9",
                  "rows of J_x and entries of J_q: (rotator, flexure, knee) of leg 1, 2, 3"),
            Macro("PARLOCO_STRIDER_TWIST_SIZE", "6", "doubles of a twist [w; v]"),
            Macro("PARLOCO_STRIDER_CONDITIONING_SIZE", "4",
                  "doubles of a conditioning report: sigma_min, sigma_max, sigma_min / sigma_max, "
                  "min |J_q| / (L3 + L4)"),
            Macro("PARLOCO_STRIDER_RANK_TOLERANCE", "1e-9",
                  "default relative tolerance: singular value sigma_k counts as zero when "
                  "sigma_k <= tolerance * sigma_max, a J_q entry when |J_q| <= tolerance (L3 + L4)",
                  integer=False),
            Macro("PARLOCO_STRIDER_FOOT_AT_FLEXURE", "1e-6",
                  "a foot closer than this times (L3 + L4) to its flexure joint makes the knee's "
                  "reciprocal screw (Eq. 4.9) undefined: its row is NaN and the status SINGULAR "
                  "(beyond it the row is accurate to eps / this)",
                  integer=False),
        ),
        api_template="strider_jacobian_api.h.jinja",
        source_template="strider_jacobian_runtime.c.jinja",
        extra={"model_size": displacement.value("PARLOCO_STRIDER_MODEL_SIZE"),
               "leg_model_size": displacement.value("PARLOCO_STRIDER_LEG_MODEL_SIZE"),
               "header_includes": ["parloco_strider.h"]},
    )
