"""generated/parloco_stance_jacobian: the screw-based Jacobians of any three-leg stance.

Thesis Ch. 4 (Eqs. 4.7-4.10) generalised from STriDER's legs to any leg of three revolute
joints and a point foot (a spherical contact with the ground), on the product-of-exponentials
model of derive/legs/poe.py (a runtime argument, 21 doubles per leg).

At joint angles theta the leg's joint j has the current unit axis w'_j through q'_j
(w'_1 = w_1, w'_2 = R_1 w_2, w'_3 = R_1 R_2 w_3, points moved alike: the columns of the spatial
Jacobian, Lynch and Park Eq. 5.11), and c_j = w'_j x (P - q'_j) is the foot's velocity per unit
rate of joint j (column j of the foot Jacobian). The reciprocal screw of joint j is the line
through the foot P that is reciprocal to the other two joints k1 < k2 and to the foot's
spherical joint:

- it passes through P (reciprocal to the three passive foot screws) and lies in the plane
  through P and axis k (normal c_k) for k = k1, k2 (it meets axis k or is parallel to it), so
  its direction is c_k1 x c_k2; when axes k1 and k2 are parallel (STriDER's flexure and knee,
  every R-perp-R-par-R leg's joints 2 and 3) it is the line through P along them, w'_k2;
- sign (STriDER's, Eqs. 4.7-4.9): the line points from where it meets axis k2 (the more distal
  of the other two) toward the foot, i.e. S_r . (P - q'_k2)_perp > 0 with (P - q'_k2)_perp =
  c_k2 x w'_k2; along w'_k2 when it is parallel to that axis. On STriDER this gives Eq. 4.7
  (along the flexure axis), Eq. 4.8 (the shank, knee to foot) and Eq. 4.9 (hip to foot);
- row [S_or; S_r] with unit S_r and S_or = P x S_r (moment about the base origin), and
  J_q = $_r^T $_j = S_r . c_j, so that J_x $B = -J_q q' for the body twist $B relative to the
  ground in the base frame and the joint rates q' (the feet fixed on the ground:
  -(w x P + v) = sum_j q'_j c_j, dotted with S_r).

The line is undefined (row NaN, PARLOCO_SINGULAR) when the foot lies on axis k1 or k2 (c_k = 0)
or the two planes through the foot coincide (c_k1 parallel to c_k2); then the leg's own foot
Jacobian is singular too.

The runtime kernels take a *stance Jacobian model* built once per stance
(parloco_stance_jacobian_model): per leg the chain model of derive/legs/chain.py (foot =
A0 Rz(t1) A1 Rz(t2) A2 Rz(t3) a3) and the leg's length scale, so that a call evaluates the
current screws by z rotations with parloco_sincos instead of Rodrigues' formula with the C
library's trigonometry, and no scale is recomputed per call. On the chain, joint j's current axis
is w'_j = R(A0) Rz(t1) ... R(A_j) e_z and c_j is the chain's foot-Jacobian column j.

Instantaneous kinematics on top of J_x, J_q (the strider module's, Ch. 4): joint rates
q'_k = -(J_x[k] . $B) / J_q[k]; the body twist from at least six active rates by least
squares; the conditioning of the active rows; the joint screws [w'_j; q'_j x w'_j] with
q'_j x w'_j = P x w'_j + c_j (Eqs. 4.5-4.6), then the passive foot screws along the base axes
through the foot; the shank's angular velocity relative to the ground w_B + sum_j q'_j w'_j
(the rates of the passive foot screws, Eq. 4.3); and Eq. 4.11's change of twist components.
"""
from __future__ import annotations

import sympy as sp

from derive.codegen.spec import Arg, CModule, FunctionSpec, Macro, Output
from derive.kinematics.screws import cross, dot
from derive.kinematics.frames import symbolic_transform
from derive.legs import chain, poe

# The stance Jacobian model holds the three legs' chain models lane-major (element k of leg m at
# k * LANES + m; a fourth lane repeats leg 3), so that one lane kernel evaluates the three legs'
# screws at once (PARLOCO_LANES of parloco_common.h, which the runtime checks), then the scales
# and a tag.
LANES = 4
MODEL_SIZE = LANES * len(chain.CHAIN_MODEL) + 3 + 1

# Layout of the per-joint terms of stance_jacobian_reciprocal_terms (9 doubles per joint).
TERMS = ("d_0", "d_1", "d_2", "d_sq", "c_k1_sq", "c_k2_sq", "parallel_sq", "beta", "d_dot_axis")
TERMS_PER_JOINT = len(TERMS)


def _other_joints(j: int) -> tuple[int, int]:
    k1, k2 = (k for k in range(3) if k != j)
    return k1, k2


def current_screws(axes=poe.AXES, points=poe.POINTS, home_foot=poe.HOME_FOOT, joints=poe.JOINTS):
    """Foot P, current axes w'_j and foot-velocity columns c_j = w'_j x (P - q'_j).

    The points and axes of joint j move with the joints before it (e^{[S1] t1} ... applied to
    q_j and, as a direction, to w_j); P is the product of exponentials of derive/legs/poe.py.
    """
    foot = poe.foot_position(axes, points, home_foot, joints)
    current_axes, current_points = [], []
    for j in range(3):
        axis, point = axes[j, :].T, points[j, :].T
        for i in reversed(range(j)):  # innermost first: e^{[S_{j-1}]} ... then e^{[S_1]}
            rotation = poe.rodrigues(axes[i, :].T, sp.cos(joints[i]), sp.sin(joints[i]))
            axis = rotation * axis
            point = poe.rotate_about_line(axes[i, :].T, points[i, :].T, joints[i], point)
        current_axes.append(axis)
        current_points.append(point)
    columns = [cross(w, foot - q) for w, q in zip(current_axes, current_points)]
    return foot, current_axes, columns


def chain_screws(cos_sin=chain.COS_SIN, transforms=chain.TRANSFORMS, foot_in_last=chain.FOOT_IN_LAST):
    """Foot P, current axes w'_j and columns c_j of one leg from its chain model (as
    :func:`current_screws` on the POE model it comes from), built in the chain's factored order."""
    foot, jacobian = chain.foot_and_jacobian(cos_sin, transforms, foot_in_last)
    c, s = cos_sin[0::2], cos_sin[1::2]
    axes = []
    for i in range(3):
        axis = transforms[i][:, 2]  # R(A_i) e_z, then carried to the base through joints i-1..1
        for j in range(i - 1, -1, -1):
            axis = transforms[j][:, :3] * sp.Matrix([c[j] * axis[0] - s[j] * axis[1],
                                                      s[j] * axis[0] + c[j] * axis[1], axis[2]])
        axes.append(axis)
    return foot, axes, [jacobian[:, i] for i in range(3)]


def _vectors(prefix: str, count: int) -> list[sp.Matrix]:
    symbols = sp.symbols(f"{prefix}_0:{3 * count}", real=True)
    return [sp.Matrix(symbols[3 * k: 3 * k + 3]) for k in range(count)]


FOOT = _vectors("foot", 1)[0]
AXES_NOW = _vectors("axis", 3)
COLUMNS = _vectors("column", 3)


def reciprocal_terms(axes=AXES_NOW, columns=COLUMNS) -> list[sp.Expr]:
    """Per joint j, what the runtime needs to pick and orient its reciprocal line."""
    terms: list[sp.Expr] = []
    for j in range(3):
        k1, k2 = _other_joints(j)
        direction = cross(columns[k1], columns[k2])
        parallel = cross(axes[k1], axes[k2])
        toward_foot = cross(columns[k2], axes[k2])  # (P - q'_k2) perpendicular to axis k2
        terms += [*direction, dot(direction, direction), dot(columns[k1], columns[k1]),
                  dot(columns[k2], columns[k2]), dot(parallel, parallel),
                  dot(direction, toward_foot), dot(direction, axes[k2])]
    return terms


def joint_screws(foot=FOOT, axes=AXES_NOW, columns=COLUMNS) -> list[sp.Expr]:
    """The six unit screws [S; So] of one leg (Eqs. 4.5-4.6): joints 1-3 [w'_j; P x w'_j + c_j]
    (So = q'_j x w'_j), then the passive foot joints along the base axes x, y, z through P."""
    screws: list[sp.Expr] = []
    for axis, column in zip(axes, columns):
        screws += [*axis, *(cross(foot, axis) + column)]
    for k in range(3):
        unit = sp.Matrix([1 if i == k else 0 for i in range(3)])
        screws += [*unit, *cross(foot, unit)]
    return screws


RATES = sp.Matrix(sp.symbols("rate_0:3", real=True))
OMEGA = sp.Matrix(sp.symbols("omega_0:3", real=True))


def foot_rates(axes=AXES_NOW, rates=RATES, omega=OMEGA) -> list[sp.Expr]:
    """The shank's angular velocity relative to the ground: w_B + sum_j q'_j w'_j (Eq. 4.3)."""
    total = sp.Matrix(omega)
    for axis, rate in zip(axes, rates):
        total += rate * axis
    return list(total)


def line_row(foot=FOOT, direction=None, sign=None, column=None):
    """[P x S_r; S_r] with S_r = sign d / |d|, and J_q = S_r . c_j."""
    unit = sign * direction / sp.sqrt(dot(direction, direction))
    return [*cross(foot, unit), *unit], dot(unit, column)


def leg_scale(axes=poe.AXES, points=poe.POINTS, home_foot=poe.HOME_FOOT) -> sp.Expr:
    """Sum of the home foot's distances to the three axes [m]: the leg's length scale."""
    return sum(sp.sqrt(dot(v, v)) for v in
               (cross(axes[i, :].T, home_foot - points[i, :].T) for i in range(3)))


def _poe_arg() -> Arg:
    return Arg.array_arg("poe", poe.POE_MODEL, poe.POE_MODEL_DOC)


def spec_leg_screws() -> FunctionSpec:
    foot, axes, columns = current_screws()
    return FunctionSpec(
        name="stance_jacobian_leg_screws",
        brief="Foot, current joint axes and foot-velocity columns of one leg.",
        equation="Eqs. 4.5-4.6 generalised: the joint screws at theta by the product of exponentials",
        details=("axes[3*j ..] = w'_j, the unit axis of joint j at theta; columns[3*j ..] = "
                 "c_j = w'_j x (P - q'_j), d P / d theta_j (the foot Jacobian's column j)."),
        inputs=(_poe_arg(), Arg.array_arg("joints", poe.JOINTS, poe.JOINTS_DOC)),
        outputs=(Output("foot", "foot P in the base frame [m]", tuple(foot)),
                 Output("axes", "current unit joint axes w'_1, w'_2, w'_3", tuple(e for a in axes for e in a)),
                 Output("columns", "c_1, c_2, c_3 [m/rad]", tuple(e for c in columns for e in c))),
        static=True,
    )


def spec_chain_screws() -> FunctionSpec:
    foot, axes, columns = chain_screws()
    return FunctionSpec(
        name="stance_jacobian_chain_screws",
        brief="Foot, current joint axes and foot-velocity columns of one leg from its chain model.",
        equation="Eqs. 4.5-4.6 generalised: the joint screws at theta along the chain of z rotations",
        details=("axes[3*j ..] = w'_j = R(A0) Rz(t1) .. R(A_j) e_z; columns[3*j ..] = c_j = d P / d "
                 "theta_j (derive/legs/chain.py), exactly stance_jacobian_leg_screws on the POE model."),
        inputs=(Arg.array_arg("chain", chain.CHAIN_MODEL, chain.CHAIN_MODEL_DOC),
                Arg.array_arg("cos_sin", chain.COS_SIN,
                              "(cos theta_1, sin theta_1, ..., cos theta_3, sin theta_3)")),
        outputs=(Output("foot", "foot P in the base frame [m]", tuple(foot)),
                 Output("axes", "current unit joint axes w'_1, w'_2, w'_3", tuple(e for a in axes for e in a)),
                 Output("columns", "c_1, c_2, c_3 [m/rad]", tuple(e for c in columns for e in c))),
        static=True,
    )


def spec_joint_screws() -> FunctionSpec:
    return FunctionSpec(
        name="stance_jacobian_joint_screws",
        brief="The six joint screws of one leg in the base frame.",
        equation="Eqs. 4.5-4.6 generalised ($1-$3 the leg's joints, $4-$6 the passive foot joints)",
        details=("screws[6*j ..] = [S; So] = [w'_j; q'_j x w'_j] for j = 0, 1, 2 (q'_j x w'_j = "
                 "P x w'_j + c_j), then [e_k; P x e_k] for the base axes e_x, e_y, e_z through the foot."),
        inputs=(Arg.array_arg("foot", tuple(FOOT), "foot P [m]"),
                Arg.array_arg("axes", tuple(e for a in AXES_NOW for e in a), "w'_1, w'_2, w'_3"),
                Arg.array_arg("columns", tuple(e for c in COLUMNS for e in c), "c_1, c_2, c_3 [m/rad]")),
        outputs=(Output("screws", "six unit screws [S; So] [-, m]", tuple(joint_screws())),),
        static=True,
    )


def spec_foot_rates() -> FunctionSpec:
    return FunctionSpec(
        name="stance_jacobian_foot_rates",
        brief="Passive foot joint rates: the shank's angular velocity relative to the ground.",
        equation="Eq. 4.3 for the passive screws $4, $5, $6 (base axes through the foot)",
        details="w_shank = w_B + q'_1 w'_1 + q'_2 w'_2 + q'_3 w'_3.",
        inputs=(Arg.array_arg("axes", tuple(e for a in AXES_NOW for e in a), "w'_1, w'_2, w'_3"),
                Arg.array_arg("rate", tuple(RATES), "the leg's joint rates [rad/s]"),
                Arg.array_arg("omega", tuple(OMEGA), "body angular velocity w_B [rad/s]")),
        outputs=(Output("foot_rates", "shank angular velocity relative to the ground [rad/s]",
                        tuple(foot_rates())),),
        static=True,
    )


TWIST_DOC = "twist [w; v]: angular velocity [rad/s] and velocity of the base origin [m/s]"
POSE_DOC = "o_T_b, the base pose in the world frame, 4x4 row-major (last row 0 0 0 1) [m]"


def spec_twist_mapping(name: str, to_global: bool, frames: tuple[str, str] = ("base", "world"),
                       subject: str = "A twist", twist_doc: str = TWIST_DOC,
                       pose_doc: str = POSE_DOC) -> FunctionSpec:
    """Eq. 4.11 with B_p_n = 0: the same twist in the other frame's components. ``frames``:
    the moving frame (whose origin is the reference point) and the fixed one, as the docs name
    them (STriDER's module says body and global)."""
    moving, fixed = frames
    o_T_b, pose_symbols = symbolic_transform("o_T_b")
    twist = sp.symbols("twist_0:6", real=True)
    rotation = o_T_b[:3, :3] if to_global else o_T_b[:3, :3].T
    omega, velocity = sp.Matrix(twist[:3]), sp.Matrix(twist[3:])
    out = (*(rotation * omega), *(rotation * velocity))
    source, target = (moving, fixed) if to_global else (fixed, moving)
    return FunctionSpec(
        name=name,
        brief=f"{subject} in {source}-frame components to {target}-frame components.",
        equation=f"Eq. 4.11 with B_p_n = 0 (the {moving} origin is the instantaneous reference point)",
        details=("G_w = R B_w, G_v = R B_v with R = o_T_b[:3, :3]: the same angular velocity and the "
                 f"same velocity of the {moving} origin, in the other frame's components." if to_global else
                 "B_w = R^T G_w, B_v = R^T G_v with R = o_T_b[:3, :3] (the inverse of Eq. 4.11)."),
        inputs=(Arg.array_arg("o_T_b", pose_symbols, pose_doc),
                Arg.array_arg("twist", twist, f"{source}-frame {twist_doc}")),
        outputs=(Output(f"{target}_twist", f"{target}-frame {twist_doc}", out),),
    )


def spec_reciprocal_terms() -> FunctionSpec:
    return FunctionSpec(
        name="stance_jacobian_reciprocal_terms",
        brief="Per joint, the candidate direction of its reciprocal line and the tests on it.",
        equation="Eqs. 4.7-4.9 generalised: the line through the foot meeting the other two axes",
        details=("terms[9*j ..] for joint j with the other joints k1 < k2: d = c_k1 x c_k2 (3), |d|^2, "
                 "|c_k1|^2, |c_k2|^2, |w'_k1 x w'_k2|^2 (axes k1, k2 parallel), d . (c_k2 x w'_k2) "
                 "(positive when d points from axis k2 toward the foot), d . w'_k2."),
        inputs=(Arg.array_arg("axes", tuple(e for a in AXES_NOW for e in a), "w'_1, w'_2, w'_3"),
                Arg.array_arg("columns", tuple(e for c in COLUMNS for e in c), "c_1, c_2, c_3 [m/rad]")),
        outputs=(Output("terms", "9 terms per joint, see above", tuple(reciprocal_terms())),),
        static=True,
    )


def spec_line() -> FunctionSpec:
    direction = sp.Matrix(sp.symbols("direction_0:3", real=True))
    column = sp.Matrix(sp.symbols("column_0:3", real=True))
    sign = sp.Symbol("sign", real=True)
    row, jq = line_row(FOOT, direction, sign, column)
    return FunctionSpec(
        name="stance_jacobian_line",
        brief="One row of J_x and its J_q entry from the line's direction.",
        equation="Eq. 4.10 generalised: [Sor; Sr] with unit Sr, J_q = $r^T $j",
        inputs=(Arg.array_arg("foot", tuple(FOOT), "foot P [m]"),
                Arg.array_arg("direction", tuple(direction), "a non-zero vector along the line"),
                Arg.scalar_arg(sign, "+1 or -1: the orientation of S_r along direction"),
                Arg.array_arg("column", tuple(column), "c_j of the joint [m/rad]")),
        outputs=(Output("row", "[P x S_r; S_r] [m, -]", tuple(row)),
                 Output("jq", "J_q = S_r . c_j [m]", (jq,))),
        static=True,
    )


def spec_leg_scale() -> FunctionSpec:
    return FunctionSpec(
        name="parloco_stance_jacobian_leg_scale",
        brief="A leg's length scale: the sum of its home foot's distances to its three axes.",
        equation="Ch. 5 tolerances (the length that makes J_q and the foot-on-axis test relative)",
        details=("scale = sum_i |w_i x (p0 - q_i)| [m]; a J_q entry counts as vanishing when |J_q| "
                 "<= tolerance * scale (parloco_gen.Robot.singularity)."),
        inputs=(_poe_arg(),),
        outputs=(Output("scale", "the leg's length scale [m]", (leg_scale(),)),),
    )


def module() -> CModule:
    return CModule(
        name="stance_jacobian",
        brief="Screw-based Jacobians J_x, J_q of any three-leg stance of 3R point-foot legs.",
        functions=(spec_chain_screws().in_lanes(("chain", "cos_sin", "foot", "axes", "columns")),
                   spec_reciprocal_terms().in_lanes(("axes", "columns", "terms")), spec_line(), spec_joint_screws(),
                   spec_foot_rates(), spec_leg_scale(),
                   spec_twist_mapping("parloco_stance_twist_to_world", True),
                   spec_twist_mapping("parloco_stance_twist_to_base", False)),
        macros=(
            Macro("PARLOCO_STANCE_JACOBIAN_LEGS", "3", "legs in a stance"),
            Macro("PARLOCO_STANCE_JACOBIAN_ROWS", "9",
                  "rows of J_x and entries of J_q: joints 1, 2, 3 of stance leg 1, 2, 3"),
            Macro("PARLOCO_STANCE_JACOBIAN_TERMS", str(TERMS_PER_JOINT),
                  "doubles per joint of stance_jacobian_reciprocal_terms"),
            Macro("PARLOCO_STANCE_JACOBIAN_PARALLEL", "1e-9",
                  "two axes are parallel when the sine of their angle is at or below this; the "
                  "line then runs along them, and it is parallel to axis k2 when the sine of its "
                  "angle to that axis is at or below this", integer=False),
            Macro("PARLOCO_STANCE_JACOBIAN_FOOT_ON_AXIS", "1e-6",
                  "a foot within this times the leg scale of one of the other two axes, or two "
                  "planes through the foot within this angle [rad], leaves the reciprocal line "
                  "undefined: its row is NaN and the status PARLOCO_SINGULAR", integer=False),
            Macro("PARLOCO_STANCE_JACOBIAN_MAX_ANGLE", "1e6", "largest accepted |joint angle| [rad]",
                  integer=False),
            Macro("PARLOCO_STANCE_JACOBIAN_MODEL_SIZE", str(MODEL_SIZE),
                  "doubles of a stance Jacobian model (parloco_stance_jacobian_model): the three legs' "
                  "chain models lane-major (PARLOCO_LEG_CHAIN_SIZE x PARLOCO_LANES), their scales, a tag"),
            Macro("PARLOCO_STANCE_JACOBIAN_MODEL_TAG", "20100318.25",
                  "last entry of a model written by parloco_stance_jacobian_model, which checked every "
                  "other entry: the kernels check the tag (and the scales), not the 120 doubles",
                  integer=False),
            Macro("PARLOCO_STANCE_JACOBIAN_RANK_TOLERANCE", "1e-9",
                  "default relative tolerance: a J_q entry vanishes when |J_q| <= this times its leg "
                  "scale (joint rates), a singular value when sigma <= this times sigma_max (body twist)",
                  integer=False),
            Macro("PARLOCO_STANCE_CONDITIONING_SIZE", "4",
                  "doubles of a conditioning report: sigma_min, sigma_max, their ratio, min |J_q| / scale"),
        ),
        api_template="stance_jacobian_api.h.jinja",
        source_template="stance_jacobian_runtime.c.jinja",
        extra={"derivation": "derive/legs/stance_jacobian.py", "poe_size": len(poe.POE_MODEL),
               "model_size": MODEL_SIZE, "lanes": LANES, "chain_size": len(chain.CHAIN_MODEL),
               "includes": ["parloco_leg.h"]},
    )
