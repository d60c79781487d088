"""STriDER (thesis Ch. 1-2): DH leg chains, body pose, foot positions, inverse displacement.

Conventions (docs/conventions.md, checked against Table 3.3):
- standard DH, Rz(theta) Tz(d) Tx(a) Rx(alpha), Table 1.2 with alpha_2 = +90 deg
  (the printed 0 puts the feet 0.95 m off);
- H_B^{0i} = Rz(psi_i) Tx(L0), psi = 0, 120, 240 deg for legs 1, 2, 3;
- body orientation R = Rz(yaw) Ry(pitch) Rx(roll);
- Arctan2(x, y) in Eqs. 2.5-2.8 is Spong's order, atan2(y, x) in C.

Per-leg geometry is a runtime argument, ``leg_geometry[7] = (L0, L1, L2, L3, L4, theta1, psi)``,
turned once into a leg model (its sin/cos and knee constants precomputed, Pinocchio's
model/data split) by ``parloco_strider_model_init``; every per-call function takes the model.

The inverse displacement is not derived here: the leg (Table 1.2's chain at zero angles, a
product-of-exponentials model) goes through the R-perp-R-par-R leg class of derive/legs/rprr.py,
the path every described robot takes, with its canonical model in closed form in the geometry
(``canonical_model``), and the class's atan2 arguments are emitted with the thesis's branch
labels (rotator normal = the class's home slot, knee up = knee+). ``hip_point``,
``knee_cosine`` and ``leg_ik_angles`` keep Eqs. 2.1-2.8 as printed: the reference that
tests/test_strider_vs_sympy.py and bench/bench_strider.py evaluate; no C comes from them.
"""
from __future__ import annotations

from functools import cache

import sympy as sp

from derive.codegen.spec import Arg, CModule, FunctionSpec, Macro, Output
from derive.kinematics.dh import dh_transform
from derive.legs import rprr
from derive.kinematics.frames import (
    rigid_inverse,
    rot_x,
    rot_y,
    rot_z,
    symbolic_transform,
    translation,
)

L0, L1, L2, L3, L4 = sp.symbols("L0 L1 L2 L3 L4", real=True)
theta1, psi = sp.symbols("theta1 psi", real=True)
LEG_GEOMETRY = (L0, L1, L2, L3, L4, theta1, psi)
theta2, theta3, theta4 = sp.symbols("theta2 theta3 theta4", real=True)
JOINTS = (theta2, theta3, theta4)

LEG_GEOMETRY_DOC = (
    "per-leg geometry (L0, L1, L2, L3, L4, theta1, psi): body, hip, pelvis, thigh and shank "
    "link lengths [m], the abductor angle theta1 [rad] and the leg's angle psi about z_B [rad]"
)
JOINTS_DOC = "DH joint angles (theta2, theta3, theta4) of the leg: rotator, flexure, knee [rad]"
POSE_DOC = "o_T_b, the body pose in the global frame, 4x4 row-major (last row 0 0 0 1) [m]"

HALF_PI = sp.pi / 2


def body_to_leg_base(geometry=LEG_GEOMETRY) -> sp.Matrix:
    """H_B^{0i} = Rz(psi_i) Tx(L0i): the abductor frame of leg i in the body frame (Fig. 1.5)."""
    l0, psi_i = geometry[0], geometry[6]
    return rot_z(psi_i) * translation(x=l0)


def leg_link_transforms(geometry=LEG_GEOMETRY, joints=JOINTS) -> list[sp.Matrix]:
    """H_{0i}^{1i}, H_{1i}^{2i}, H_{2i}^{3i}, H_{3i}^{4i} from Table 1.2 (alpha_2 = +90 deg)."""
    _, l1, l2, l3, l4, th1, _ = geometry
    th2, th3, th4 = joints
    return [
        dh_transform(th1 + HALF_PI, 0, l1, HALF_PI),
        dh_transform(th2 - HALF_PI, l2, 0, HALF_PI),
        dh_transform(th3, 0, l3, 0),
        dh_transform(th4, 0, l4, 0),
    ]


def leg_frames_in_body(geometry=LEG_GEOMETRY, joints=JOINTS) -> list[sp.Matrix]:
    """b_T_{ki} for k = 0..4: the abductor, rotator, flexure, knee and foot frames of leg i."""
    frames = [body_to_leg_base(geometry)]
    for link in leg_link_transforms(geometry, joints):
        frames.append(frames[-1] * link)
    return frames


def foot_in_body(geometry=LEG_GEOMETRY, joints=JOINTS) -> sp.Matrix:
    """Position of foot P_i in the body frame: the origin of frame {4i}."""
    return leg_frames_in_body(geometry, joints)[-1][:3, 3]


def body_rotation(roll, pitch, yaw) -> sp.Matrix:
    """R = Rz(yaw) Ry(pitch) Rx(roll) (the order that reproduces Table 3.3)."""
    return (rot_z(yaw) * rot_y(pitch) * rot_x(roll))[:3, :3]


# ---------------------------------------------------------------------------------------
# Eqs. 2.1-2.8 as printed: the independent reference of the tests and the benchmark baseline
# (the generated C takes the leg class's closed forms, below).
# ---------------------------------------------------------------------------------------

def hip_point(geometry, o_T_b: sp.Matrix, o_p_foot: sp.Matrix) -> sp.Matrix:
    """Eqs. 2.1-2.4: the foot in the rotator base frame {1i}, d_{1i}^{Pi} = (x_P, y_P, z_P).

    (H_o^B H_B^{0i} H_{0i}^{1i})^{-1} applied to the foot one factor at a time, so that the
    emitted code transforms a point (about 40 flops) instead of multiplying the matrices out.
    """
    point = sp.Matrix([*o_p_foot, 1])
    for transform in (o_T_b, body_to_leg_base(geometry), leg_link_transforms(geometry)[0]):
        point = rigid_inverse(transform) * point
    return point[:3, 0]


def knee_cosine(geometry, x, y, z) -> sp.Expr:
    """Eq. 2.7: D = cos(theta4) from the foot position in frame {1i}."""
    _, _, l2, l3, l4, _, _ = geometry
    return (x**2 + y**2 + (z - l2) ** 2 - l3**2 - l4**2) / (2 * l3 * l4)


def leg_ik_angles(geometry, x, y, z, d_cos, rho, knee_sign, rotator_sign):
    """Eqs. 2.5, 2.6, 2.8 for all four branches.

    knee_sign = -1 is the thesis's elbow down (theta4 < 0, the minus root of Eq. 2.6);
    rotator_sign = -1 is the flipped rotator branch theta2 + pi, for which the planar
    elbow problem sees the foot at -rho.  rho = sqrt(x^2 + y^2) and d_cos = D are inputs so
    that the runtime can validate and clamp them before the angles are formed.
    """
    _, _, l2, l3, l4, _, _ = geometry
    sin4 = knee_sign * sp.sqrt(1 - d_cos**2)
    th2 = sp.atan2(rotator_sign * y, rotator_sign * x) + HALF_PI
    th4 = sp.atan2(sin4, d_cos)
    th3 = sp.atan2(z - l2, rotator_sign * rho) - sp.atan2(l4 * sin4, l3 + l4 * d_cos)
    return th2, th3, th4


# ---------------------------------------------------------------------------------------
# The leg model: the geometry with its trigonometry and knee constants computed once
# (parloco_strider_model_init), so that the per-call closed forms evaluate no sin/cos of
# constants and no division by the link lengths.
# ---------------------------------------------------------------------------------------

cos_theta1, sin_theta1, cos_psi, sin_psi = sp.symbols("cos_theta1 sin_theta1 cos_psi sin_psi", real=True)
knee_sum, knee_inverse = sp.symbols("knee_sum knee_inverse", positive=True)
LEG_MODEL = (L0, L1, L2, L3, L4, cos_theta1, sin_theta1, cos_psi, sin_psi, knee_sum, knee_inverse)
LEG_MODEL_DEFINITION = (L0, L1, L2, L3, L4, sp.cos(theta1), sp.sin(theta1), sp.cos(psi),
                        sp.sin(psi), L3**2 + L4**2, 1 / (2 * L3 * L4))
LEG_MODEL_DOC = (
    "per-leg model (L0, L1, L2, L3, L4, cos theta1, sin theta1, cos psi, sin psi, L3^2 + L4^2, "
    "1/(2 L3 L4)), leg i's block of the model written by parloco_strider_model_init"
)
_TRIG_TO_MODEL = {sp.cos(theta1): cos_theta1, sp.sin(theta1): sin_theta1,
                  sp.cos(psi): cos_psi, sp.sin(psi): sin_psi}


def in_model_terms(expr: sp.Expr) -> sp.Expr:
    """Rewrite an expression of the geometry in the leg-model symbols (no theta1/psi left)."""
    out = sp.sympify(expr).subs(_TRIG_TO_MODEL)
    left = out.free_symbols & {theta1, psi}
    if left:
        raise ValueError(f"{expr} still depends on {left} after the model substitution")
    return out


# ---------------------------------------------------------------------------------------
# The leg as the R-perp-R-par-R class (derive/legs/rprr.py): its canonical model in closed
# form, through the canonical-frame code every described leg's numbers go through.
# ---------------------------------------------------------------------------------------

# The lengths with the signs parloco_strider_model_init accepts (L0, L1, L2 >= 0; L3, L4 > 0),
# so that the canonical frame's sign decisions (knee axis, home side) are decided.
_VALID_LENGTHS = {L0: sp.Symbol("L0", nonnegative=True), L1: sp.Symbol("L1", nonnegative=True),
                  L2: sp.Symbol("L2", nonnegative=True), L3: sp.Symbol("L3", positive=True),
                  L4: sp.Symbol("L4", positive=True)}


def leg_poe_in_geometry() -> tuple[sp.Matrix, sp.Matrix, sp.Matrix]:
    """The leg's product-of-exponentials model (derive/legs/poe.py) in the geometry symbols:
    theta_k turns about z of frame {k-1} of Table 1.2's chain at zero angles, so the axes
    (rows) are z of the rotator base, flexure and knee frames, the points their origins, and
    the home foot the origin of frame {4i}."""
    frames = leg_frames_in_body(LEG_GEOMETRY, (0, 0, 0))
    axes = sp.Matrix.vstack(*(frames[k][:3, 2].T for k in (1, 2, 3)))
    points = sp.Matrix.vstack(*(frames[k][:3, 3].T for k in (1, 2, 3)))
    return axes, points, frames[4][:3, 3]


@cache
def canonical_model() -> dict:
    """{RPRR_MODEL symbol: closed form in the leg-model symbols}: the leg's canonical model
    (rprr.symbolic_canonical_model on leg_poe_in_geometry), the numbers
    parloco_gen.leg_structure computes for robots/strider.toml at any geometry."""
    axes, points, foot = (m.xreplace(_VALID_LENGTHS) for m in leg_poe_in_geometry())
    back = {v: k for k, v in _VALID_LENGTHS.items()}
    model = rprr.symbolic_canonical_model(axes, points, foot)
    return {k: in_model_terms(sp.expand_trig(v.xreplace(back))) for k, v in model.items()}


def in_leg_class_terms(expr) -> sp.Expr:
    """An expression of derive/legs/rprr.py's model symbols in STriDER's leg model."""
    return sp.sympify(expr).xreplace(canonical_model())


def _no_hip_offset() -> None:
    """The thesis's leg has no hip offset (d = 0) and its knee plane contains the rotator axis
    (a_z = 0): Eq. 2.7's D, formed once per leg and clamped, then serves both rotator branches."""
    model = canonical_model()
    if model[rprr.d] != 0 or model[rprr.az] != 0:
        raise ValueError(f"STriDER's canonical model has d = {model[rprr.d]}, a_z = {model[rprr.az]}")


_GEOMETRY_TRIG = {v: k for k, v in _TRIG_TO_MODEL.items()}


def _constant_folded(expr: sp.Expr, variables) -> sp.Expr:
    """``expr``, linear in ``variables``, with its constant part simplified in the geometry
    (the trigonometric identities the independent model symbols cannot see), as a robot folder
    folds its numbers: for the canonical point, -R_c o_c = -(L0 cos theta1 + L2,
    L0 sin theta1 - L1, 0) instead of R_c applied to o_c at every call."""
    constant = expr.xreplace({v: 0 for v in variables})
    linear = sum((expr.diff(v) * v for v in variables), sp.Integer(0))
    if sp.expand(linear + constant - expr) != 0:
        raise ValueError(f"{expr} is not linear in {variables}")
    folded = sp.trigsimp(sp.expand(constant.xreplace(_GEOMETRY_TRIG)))
    return linear + in_model_terms(sp.expand_trig(folded))


def leg_frame_point(o_T_b: sp.Matrix, o_p_foot: sp.Matrix) -> tuple[sp.Expr, ...]:
    """Eqs. 2.1-2.4 and 2.7 by the leg class: (x, y, z, D, rho) with (x, y, z) the foot in the
    leg's canonical frame (rprr.canonical_point on the foot in the body frame, o_T_b^-1 applied
    to the point, its constant offset folded in closed form), rho = sqrt(y^2 + z^2 - d'^2)
    (rprr.first_joint_reach: |Z| of the class, rho of Eq. 2.5) and D = c / (2 L1 L2) the
    knee's cosine of Eq. 2.7 (c of rprr.knee_terms), with the model's L3^2 + L4^2 and
    1/(2 L3 L4)."""
    _no_hip_offset()
    b_p = sp.symbols("b_p_foot_0:3", real=True)  # the foot in the body frame
    x, y, z = (_constant_folded(in_leg_class_terms(e), b_p) for e in rprr.canonical_point(b_p))
    reach = in_leg_class_terms(rprr.first_joint_reach(x, y, z))
    b_p_foot = (rigid_inverse(o_T_b) * sp.Matrix([*o_p_foot, 1]))[:3, 0]
    x, y, z, reach = (e.xreplace(dict(zip(b_p, b_p_foot))) for e in (x, y, z, reach))
    xs, rhos = sp.symbols("x rho", real=True)
    c = in_leg_class_terms(rprr.knee_terms(xs, rprr.branch_first_joint_z(rhos, 1))[2])
    d_cos = c.subs(L3**2 + L4**2, knee_sum) * knee_inverse
    if sp.simplify(d_cos.subs({knee_sum: L3**2 + L4**2, knee_inverse: 1 / (2 * L3 * L4)}) * 2 * L3 * L4 - c) != 0:
        raise ValueError(f"D = {d_cos} is not c / (2 L1 L2)")
    rho = sp.sqrt(reach)
    return x, y, z, d_cos.xreplace({xs: x, rhos: rho}), rho


def leg_ik_atan2_arguments(x, y, z, d_cos, rho, knee_sign, rotator_sign):
    """Eqs. 2.5, 2.6, 2.8 by the leg class: the (y, x) of one atan2 per joint angle
    (rprr.angle_arguments) for the thesis's branch, rotator_sign = +1 (normal) the class's home
    first-joint slot (Z = +rho on the home foot's side), -1 (flipped, theta2 + pi) the other,
    and knee_sign = +1 (knee up, theta4 > 0) its knee+ slot (s3 sin(gamma) > 0); D clamped."""
    big_z = rprr.branch_first_joint_z(rho, rotator_sign)
    dx, dz, _, _ = rprr.knee_terms(x, big_z)
    c, root = rprr.knee_from_cosine(d_cos, knee_sign)
    angles = rprr.angle_arguments(x, y, z, big_z, dx, dz, c, root)
    return tuple(tuple(in_leg_class_terms(e) for e in pair) for pair in angles)


# ---------------------------------------------------------------------------------------
# Function specs
# ---------------------------------------------------------------------------------------

def _leg_model_arg() -> Arg:
    return Arg.array_arg("leg_model", LEG_MODEL, LEG_MODEL_DOC)


def _flatten(matrix: sp.Matrix) -> tuple[sp.Expr, ...]:
    return tuple(matrix.reshape(matrix.rows * matrix.cols, 1))


def _model_terms(exprs) -> tuple[sp.Expr, ...]:
    return tuple(in_model_terms(e) for e in exprs)


def spec_dh_transform() -> FunctionSpec:
    th, d, a, al = sp.symbols("theta d a alpha", real=True)
    return FunctionSpec(
        name="parloco_strider_dh_transform",
        brief="Standard Denavit-Hartenberg link transform H_{k-1}^{k}.",
        equation="Sec. 1.2, Table 1.2 (Spong [53]): Rz(theta) Tz(d) Tx(a) Rx(alpha)",
        inputs=(
            Arg.scalar_arg(th, "joint angle theta [rad]"),
            Arg.scalar_arg(d, "offset d along z_{k-1} [m]"),
            Arg.scalar_arg(a, "length a along x_k [m]"),
            Arg.scalar_arg(al, "twist alpha about x_k [rad]"),
        ),
        outputs=(Output("transform", "4x4 row-major homogeneous transform",
                        _flatten(dh_transform(th, d, a, al))),),
    )


def spec_body_pose() -> FunctionSpec:
    roll, pitch, yaw = sp.symbols("roll pitch yaw", real=True)
    position = sp.symbols("position_0:3", real=True)
    pose = sp.eye(4)
    pose[:3, :3] = body_rotation(roll, pitch, yaw)
    pose[:3, 3] = sp.Matrix(position)
    return FunctionSpec(
        name="parloco_strider_body_pose",
        brief="Body pose o_T_b from roll, pitch, yaw and position.",
        equation="Table 3.1 convention: R = Rz(yaw) Ry(pitch) Rx(roll)",
        inputs=(
            Arg.scalar_arg(roll, "rotation about X [rad]"),
            Arg.scalar_arg(pitch, "rotation about Y [rad]"),
            Arg.scalar_arg(yaw, "rotation about Z [rad]"),
            Arg.array_arg("position", position, "body origin in the global frame [m]"),
        ),
        outputs=(Output("o_T_b", "4x4 row-major body pose in the global frame",
                        _flatten(pose)),),
    )


def spec_leg_model() -> FunctionSpec:
    return FunctionSpec(
        name="strider_leg_model",
        brief="The leg model: geometry with its trigonometry and knee constants precomputed.",
        equation="Table 1.2 constants (theta1, psi) and the constants of Eq. 2.7",
        inputs=(Arg.array_arg("leg_geometry", LEG_GEOMETRY, LEG_GEOMETRY_DOC),),
        outputs=(Output("leg_model", LEG_MODEL_DOC, LEG_MODEL_DEFINITION),),
        static=True,
    )


def spec_leg_frames() -> FunctionSpec:
    frames = leg_frames_in_body()
    exprs = tuple(e for frame in frames for e in _flatten(frame))
    return FunctionSpec(
        name="parloco_strider_leg_frames",
        brief="All link frames of one leg in the body frame.",
        equation="Table 1.2 chain: H_B^{0i}, H_B^{0i} H_{0i}^{1i}, ..., H_B^{4i}",
        details=(
            "frames[16*k .. 16*k+15] is b_T_{ki}, k = 0 (abductor, after H_B^{0i} = "
            "Rz(psi) Tx(L0)), 1 (rotator base), 2 (flexure), 3 (knee), 4 (foot)."
        ),
        inputs=(_leg_model_arg(), Arg.array_arg("joints", JOINTS, JOINTS_DOC)),
        outputs=(Output("frames", "five 4x4 row-major transforms, k = 0..4", _model_terms(exprs)),),
    )


def spec_leg_foot_in_body() -> FunctionSpec:
    return FunctionSpec(
        name="parloco_strider_leg_foot_in_body",
        brief="Foot position of one leg in the body frame.",
        equation="Table 1.2 chain: origin of H_B^{0i} H_{0i}^{1i} H_{1i}^{2i} H_{2i}^{3i} H_{3i}^{4i}",
        inputs=(_leg_model_arg(), Arg.array_arg("joints", JOINTS, JOINTS_DOC)),
        outputs=(Output("b_p_foot", "foot P_i in the body frame [m]",
                        _model_terms(foot_in_body())),),
    )


def spec_leg_foot_in_world() -> FunctionSpec:
    o_T_b, pose_symbols = symbolic_transform("o_T_b")
    foot = o_T_b * sp.Matrix([*foot_in_body(), 1])
    return FunctionSpec(
        name="parloco_strider_leg_foot_in_world",
        brief="Foot position of one leg in the global frame.",
        equation="o_T_b H_B^{4i} (Eq. 2.1 extended to the foot)",
        inputs=(_leg_model_arg(), Arg.array_arg("o_T_b", pose_symbols, POSE_DOC),
                Arg.array_arg("joints", JOINTS, JOINTS_DOC)),
        outputs=(Output("o_p_foot", "foot P_i in the global frame [m]",
                        _model_terms(foot[:3, 0])),),
    )


def spec_leg_frame_point() -> FunctionSpec:
    o_T_b, pose_symbols = symbolic_transform("o_T_b")
    o_p_foot = sp.symbols("o_p_foot_0:3", real=True)
    return FunctionSpec(
        name="strider_leg_frame_point",
        brief="Foot in the leg's canonical frame (R-perp-R-par-R class), the knee cosine D and rho.",
        equation="Eqs. 2.1-2.4 and 2.7 by derive/legs/rprr.py: p_c = R_c (o_T_b^-1 p - o_c), D = c / (2 L3 L4)",
        inputs=(_leg_model_arg(), Arg.array_arg("o_T_b", pose_symbols, POSE_DOC),
                Arg.array_arg("o_p_foot", o_p_foot, "foot P_i in the global frame [m]")),
        outputs=(Output("frame_point", "(x, y, z, D, rho), rho = sqrt(y^2 + z^2) (x along the rotator axis)",
                        leg_frame_point(o_T_b, sp.Matrix(o_p_foot))),),
        static=True,
    )


def spec_leg_ik_atan2_arguments() -> FunctionSpec:
    """The (y, x) of the one atan2 per angle of Eqs. 2.5, 2.6, 2.8; the runtime applies
    parloco_atan2 (scalar) or parloco_atan2_lanes (batch), so both paths share these terms."""
    x, y, z, d_cos, rho = sp.symbols("x y z D rho", real=True)
    knee_sign, rotator_sign = sp.symbols("knee_sign rotator_sign", real=True)
    angles = leg_ik_atan2_arguments(x, y, z, d_cos, rho, knee_sign, rotator_sign)
    return FunctionSpec(
        name="strider_leg_ik_atan2_arguments",
        brief="Arguments of the atan2 of each joint angle of one leg, from its frame point.",
        equation="Eqs. 2.5, 2.6, 2.8 by derive/legs/rprr.py angle_arguments (one atan2 per angle)",
        inputs=(_leg_model_arg(),
                Arg.array_arg("frame_point", (x, y, z, d_cos, rho),
                              "(x, y, z, D, rho) of strider_leg_frame_point with D clamped to [-1, 1]"),
                Arg.scalar_arg(knee_sign, "-1: knee down (theta4 < 0), +1: knee up"),
                Arg.scalar_arg(rotator_sign, "+1: rotator normal, -1: flipped (theta2 + pi)")),
        outputs=(Output("atan2_y", "y of (theta2, theta3, theta4) = atan2(y, x)",
                        tuple(pair[0] for pair in angles)),
                 Output("atan2_x", "x of (theta2, theta3, theta4) = atan2(y, x)",
                        tuple(pair[1] for pair in angles))),
        static=True,
    )


def leg_poe() -> tuple[sp.Expr, ...]:
    """The leg's product-of-exponentials model (leg_poe_in_geometry) in the leg-model symbols,
    flattened as derive/legs/poe.py's POE_MODEL (w_1..3, q_1..3, p0)."""
    axes, points, foot = leg_poe_in_geometry()
    exprs = [*axes, *points, *foot]
    return tuple(sp.simplify(in_model_terms(e)) for e in exprs)


def spec_leg_poe() -> FunctionSpec:
    from derive.legs.poe import POE_MODEL_DOC
    return FunctionSpec(
        name="parloco_strider_leg_poe",
        brief="The leg as a product of exponentials: STriDER's legs for the any-robot stance machinery.",
        equation="Sec. 2.1, Table 1.2 chain at zero angles: axes z_{1i}, z_{2i}, z_{3i}, foot o_{4i}",
        inputs=(_leg_model_arg(),),
        outputs=(Output("poe", POE_MODEL_DOC + " (PARLOCO_LEG_POE_SIZE doubles)", leg_poe()),),
    )


def module() -> CModule:
    return CModule(
        name="strider",
        brief="STriDER tripod in triple stance (3-SRRR): leg chains and inverse displacement.",
        functions=(
            spec_dh_transform(),
            spec_body_pose(),
            spec_leg_model(),
            spec_leg_frames(),
            spec_leg_foot_in_body(),
            spec_leg_foot_in_world(),
            spec_leg_frame_point(),
            spec_leg_ik_atan2_arguments(),
            spec_leg_poe(),
            # the batch kernels: the same closed forms, PARLOCO_LANES poses per call
            spec_leg_frame_point().in_lanes(("o_T_b", "o_p_foot", "frame_point")),
            spec_leg_ik_atan2_arguments().in_lanes(("frame_point", "atan2_y", "atan2_x")),
        ),
        macros=(
            Macro("PARLOCO_STRIDER_LEGS", "3", "legs"),
            Macro("PARLOCO_STRIDER_JOINTS", "9", "actuated joints, (theta2, theta3, theta4) per leg"),
            Macro("PARLOCO_STRIDER_LEG_GEOMETRY_SIZE", "7",
                  "doubles per leg of the geometry: L0, L1, L2, L3, L4, theta1, psi"),
            Macro("PARLOCO_STRIDER_GEOMETRY_SIZE", "21", "doubles of the geometry, leg-major"),
            Macro("PARLOCO_STRIDER_LEG_MODEL_SIZE", str(len(LEG_MODEL)),
                  "doubles per leg of the model (see parloco_strider_model_init)"),
            Macro("PARLOCO_STRIDER_MODEL_SIZE", str(3 * len(LEG_MODEL) + 1),
                  "doubles of the model: three leg blocks and a validity tag"),
            Macro("PARLOCO_STRIDER_MODEL_TAG", "20100318.5",
                  "value of the model's last entry once parloco_strider_model_init has run",
                  integer=False),
            Macro("PARLOCO_STRIDER_MAX_LENGTH", "1e6",
                  "largest accepted link length [m]: keeps every square and product of lengths "
                  "far from overflow",
                  integer=False),
        ),
        api_template="strider_api.h.jinja",
        source_template="strider_runtime.c.jinja",
    )
