"""The R-perp-R-par-R leg class: closed-form inverse kinematics to a foot point.

STriDER's legs (rotator perp. flexure par. knee, Eqs. 2.1-2.8) and every quadruped leg of
example-robot-data (abduction perp. hip par. knee) have this structure, with any offsets. In
the leg's canonical frame (built from the description by parloco_gen.leg_structure):

- x is the first joint's axis w1 (through the frame's origin), y the second joint's axis
  direction w2 at zero angles made perpendicular to x, z = x cross y, so that
  w2 = (s_w, c_w, 0) with s_w = w1 . w2 the sine of the skew between axes 1 and 2 (0 for a
  leg exactly of the class, 4.9e-12 for ANYmal's and HyQ's rotated URDF frames);
- joints 2 and 3 rotate about lines parallel to w2 (exactly, for the closed form to be
  exact), so they move the foot in a plane normal to w2 at the constant w2-component d
  (the hip offset), in-plane coordinates (X, Z) along u = (c_w, -s_w, 0) and z, where the
  planar 2R chain reads, with e(beta) = (cos beta, -sin beta) in (X, Z) and beta increasing
  with a rotation about +w2:
      (X, Z) = A + L1 e(beta1 + theta2) + L2 e(beta2 + theta2 + s3 theta3),
  A = (ax, az) the second axis, L1 e(beta1) the third axis from it, L2 e(beta2) the foot from
  the third, s3 = +-1 the knee axis along +-w2 (mirrored legs);
- joint 1 turns that plane about x: p = Rx(theta1) (c_w X + s_w d, c_w d - s_w X, Z).

Inverse kinematics (the generalisation of Eqs. 2.1-2.8), foot p in the base frame:
  p_c = R_c (p - o_c) = (x, y, z); the foot's component along Rx(theta1) w2 is d, i.e.
  y cos theta1 + z sin theta1 = d' = (d - s_w x) / c_w (Eq. 2.5's equation, d' for d), so
  Z = +-sqrt(y^2 + z^2 - d'^2) (the first-joint branch), theta1 = atan2(z, y) - atan2(Z, d')
  (Eq. 2.5's role), X = (x - s_w d) / c_w; with s_w = 0 these are d' = d and X = x;
  D = (X, Z) - A, |D|^2 = L1^2 + L2^2 + 2 L1 L2 cos(gamma), gamma the knee's relative angle
  (Eq. 2.7's role), two knee branches gamma = atan2(+-sqrt(disc), c) (Eq. 2.6);
  theta2 from the direction of D (Eq. 2.8's role), theta3 = s3 (gamma + beta1 - beta2).
Each angle is one atan2 of derived arguments (the angle-difference identity
atan2(a, b) - atan2(c, e) = atan2(a e - b c, b e + a c)), so the runtime takes one atan2 per
joint, and knee-'s theta3 is knee+'s mirrored (knee_mirror_sum); with a_z = 0 the first-joint
branches mirror too (branch_mirror_sum): five atan2 per target instead of eight. The closed form is exact for
any skew s_w between axes 1 and 2 (ANYmal's and HyQ's legs: their axes 2 and 3 are exactly
parallel); a leg whose axes 2 and 3 are parallel only within the classification tolerance
gets one Newton step on the exact model's error with this leg's Jacobian in closed form
(ideal_step_terms). STriDER's inverse displacement (generated/parloco_strider.c) is these closed forms on
its canonical model in closed form (symbolic_canonical_model, derive/robots/strider.py).
"""
from __future__ import annotations

from dataclasses import replace

import sympy as sp

# Canonical model: R_c (rows x, y, z of the canonical frame in the base frame), o_c, the
# hip offset d, the second axis A = (ax, az), link lengths L1, L2, cos/sin of beta1 and of
# beta1 - beta2, the knee axis sign s3, the side of the home foot (sign of Z at zero) and the
# sine/cosine of the skew between axes 1 and 2 (w2 = (s_w, c_w, 0); 0 and 1 for most legs).
FRAME = sp.symbols("R_c_0:9", real=True)
ORIGIN = sp.symbols("o_c_0:3", real=True)
d, ax, az = sp.symbols("d a_x a_z", real=True)
L1, L2 = sp.symbols("L1 L2", positive=True)
cos_b1, sin_b1, cos_b12, sin_b12 = sp.symbols("cos_beta1 sin_beta1 cos_beta12 sin_beta12", real=True)
s3, home_side = sp.symbols("s3 home_side", real=True)
sin_skew, cos_skew = sp.symbols("sin_skew cos_skew", real=True)
RPRR_MODEL = (*FRAME, *ORIGIN, d, ax, az, L1, L2, cos_b1, sin_b1, cos_b12, sin_b12, s3, home_side,
              sin_skew, cos_skew)
RPRR_MODEL_DOC = (
    "R-perp-R-par-R leg model (parloco_gen.leg_structure): canonical frame R_c (9, rows in the "
    "base frame), origin o_c (3) [m], hip offset d, second axis (a_x, a_z), link lengths L1, L2 "
    "[m], cos/sin beta1, cos/sin (beta1 - beta2), knee axis sign s3, home-foot side (+-1), "
    "sine/cosine of the skew between axes 1 and 2"
)


def canonical_foot(joints) -> sp.Matrix:
    """The foot in the canonical frame from the joint angles (the model's forward map)."""
    th1, th2, th3 = joints
    beta1 = sp.atan2(sin_b1, cos_b1)
    beta2 = beta1 - sp.atan2(sin_b12, cos_b12)
    big_x = ax + L1 * sp.cos(beta1 + th2) + L2 * sp.cos(beta2 + th2 + s3 * th3)
    big_z = az - L1 * sp.sin(beta1 + th2) - L2 * sp.sin(beta2 + th2 + s3 * th3)
    along = cos_skew * d - sin_skew * big_x  # d' of the foot (module docstring)
    return sp.Matrix([cos_skew * big_x + sin_skew * d, along * sp.cos(th1) - big_z * sp.sin(th1),
                      along * sp.sin(th1) + big_z * sp.cos(th1)])


def atan2_difference(a, b, c, e):
    """(y, x) with atan2(y, x) = atan2(a, b) - atan2(c, e) (mod 2 pi)."""
    return a * e - b * c, b * e + a * c


def canonical_point(foot):
    """p_c = R_c (p - o_c): the foot in the canonical frame."""
    rotation = sp.Matrix(3, 3, FRAME)
    return tuple(rotation * (sp.Matrix(foot) - sp.Matrix(ORIGIN)))


def hip_offset(x):
    """d' = (d - s_w x) / c_w: y cos theta1 + z sin theta1 = d' is the foot's component d
    along the turned second axis Rx(theta1) w2 (Eq. 2.5's equation; d' = d without skew)."""
    return (d - sin_skew * x) / cos_skew


def plane_x(x):
    """X = (x - s_w d) / c_w: the foot's in-plane coordinate along u = (c_w, -s_w, 0) (x
    without skew), from x = c_w X + s_w d (canonical_foot)."""
    return (x - sin_skew * d) / cos_skew


def first_joint_reach(x, y, z):
    """y^2 + z^2 - d'^2: the first joint's reach (>= 0 when reachable), Z^2 of its branches."""
    return y**2 + z**2 - hip_offset(x) ** 2


def leg_frame_point(foot):
    """p_c = R_c (p - o_c) and y^2 + z^2 - d'^2 (the first joint's reach, >= 0 when reachable)."""
    x, y, z = canonical_point(foot)
    return x, y, z, first_joint_reach(x, y, z)


def knee_terms(x, big_z):
    """D = (X, Z) - A, c = |D|^2 - L1^2 - L2^2 = 2 L1 L2 cos(gamma), disc = (2 L1 L2)^2 - c^2."""
    dx, dz = plane_x(x) - ax, big_z - az
    c = dx**2 + dz**2 - L1**2 - L2**2
    return dx, dz, c, 4 * L1**2 * L2**2 - c**2


def first_joint_arguments(x, y, z, big_z):
    """(y, x) of theta1 = atan2(z, y) - atan2(Z, d') for one first-joint branch (Eq. 2.5's role)."""
    return atan2_difference(z, y, big_z, hip_offset(x))


def planar_arguments(dx, dz, c, root):
    """(y, x) of theta2 and of theta3 for one knee branch; root = +-sqrt(disc) = 2 L1 L2 sin(gamma).

    theta2 + beta1 = angle of D - angle of (L1 e(0) + L2 e(gamma)) in the beta sense (Eq. 2.8's
    role); theta3 = s3 (gamma + beta1 - beta2) (Eq. 2.6's role).
    """
    y0, x0 = atan2_difference(-dz, dx, root, 2 * L1**2 + c)
    t2 = (y0 * cos_b1 - x0 * sin_b1, x0 * cos_b1 + y0 * sin_b1)
    t3 = (s3 * (root * cos_b12 + c * sin_b12), c * cos_b12 - root * sin_b12)
    return t2, t3


def knee_mirror_sum():
    """theta3(knee+) + theta3(knee-) = 2 s3 (beta1 - beta2): gamma -> -gamma between the two knee
    branches (planar_arguments: theta3 = s3 (gamma + beta1 - beta2), Eq. 2.6's role), the two
    knees symmetric about the line from the second axis to the foot; so one atan2 per
    first-joint branch gives both knees' theta3."""
    return 2 * s3 * sp.atan2(sin_b12, cos_b12)


def branch_mirror_sum():
    """theta2 of first-joint branch 1 plus theta2 of branch 0 with the other knee, -2 beta1, for
    a leg whose second axis lies in the first joint's plane (a_z = 0): then the branches' Z =
    +-sqrt(y^2 + z^2 - d'^2) give D_z = +-Z with one |D|^2, so c, disc and root are the same
    for both (and so theta3), the direction of D mirrors (atan2(-D_z, D_x) changes sign) and
    the knee triangle's angle atan2(root, 2 L1^2 + c) changes sign with the knee: theta2(1, k) +
    beta1 = -(theta2(0, -k) + beta1) (planar_arguments, Eq. 2.8's role). So with a_z = 0 the
    runtime takes five atan2 per target (theta2 of branch 0's knees, theta3 of its knee+, theta1
    of both branches) instead of eight, the others mirrored (mod 2 pi)."""
    return -2 * sp.atan2(sin_b1, cos_b1)


def first_joint_norm(x, y, z, big_z2):
    """|(y1, x1)|^2 of theta1's atan2 arguments, both first-joint branches, from Z^2 (no sqrt):
    |(a e - b c, b e + a c)|^2 = (a^2 + b^2)(c^2 + e^2) = (y^2 + z^2)(Z^2 + d'^2)."""
    return (y**2 + z**2) * (big_z2 + hip_offset(x) ** 2)


def planar_norms(dx, dz, c, root2):
    """|(y2, x2)|^2 and |(y3, x3)|^2 of one first-joint branch, both knees, from root^2 = disc:
    the difference identity as in first_joint_norm, each rotation by beta1 (beta1 - beta2)
    keeping its factor cos^2 + sin^2 (1 to rounding). The runtime forms cos/sin of theta2 and
    theta3 from these with one sqrt per norm, shared by the two knee branches."""
    return ((dx**2 + dz**2) * (root2 + (2 * L1**2 + c) ** 2) * (cos_b1**2 + sin_b1**2),
            (root2 + c**2) * (cos_b12**2 + sin_b12**2))


def angle_arguments(x, y, z, big_z, dx, dz, c, root):
    """(y, x) of theta1, theta2, theta3 = atan2(y, x) for one branch."""
    return (first_joint_arguments(x, y, z, big_z), *planar_arguments(dx, dz, c, root))


def ideal_step_terms(cos_sin, error):
    """(det M, adj(M) u): a Newton step delta = adj(M) u / det M on foot(theta) = target for a
    leg whose axes 2 and 3 are parallel only within the classification tolerance (about
    1e-9), from a closed-form branch's (cos, sin) and the exact model's error target - foot:
    the Jacobian is that of the leg with exactly parallel axes 2, 3 (the model's canonical_foot
    differentiated, Eqs. 2.1-2.8 generalised), so the step costs a 3x3 of mostly zeros instead
    of the exact model's Jacobian; its error relative to the exact one is the axes' skew, so
    the step's residual is the skew times the closed form's (1e-9 times 1e-9 and less), or
    what Newton on the exact model gives (the runtime's fallback).

    In the plane of joints 2 and 3 (canonical frame turned back by theta1), with D = (D_x,
    D_z) the foot from the second axis and F = (F_x, F_z) = L2 e(beta2 + theta2 + s3 theta3)
    the foot from the third (in-plane coordinates along u = (c_w, -s_w, 0) and z), Z = a_z +
    D_z, d' = c_w d - s_w (a_x + D_x):
        d foot / d theta1 = Rx(theta1) (0, -Z, d'), d / d theta2 = Rx(theta1) (c_w D_z, -s_w D_z, -D_x),
        d / d theta3 = s3 Rx(theta1) (c_w F_z, -s_w F_z, -F_x)   (w2 x u = -z, w2 x z = u),
    so J = R_c^T Rx(theta1) M and J delta = e is M delta = u, u = Rx(-theta1) R_c e."""
    c1, s1, c2, s2, c3, s3_ = cos_sin
    # (cos, sin) of beta1 + theta2, then of beta2 + theta2 + s3 theta3 (angle sums)
    ca, sa = cos_b1 * c2 - sin_b1 * s2, sin_b1 * c2 + cos_b1 * s2
    cb, sb = ca * cos_b12 + sa * sin_b12, sa * cos_b12 - ca * sin_b12
    ce, se = cb * c3 - sb * s3 * s3_, sb * c3 + cb * s3 * s3_
    f_x, f_z = L2 * ce, -L2 * se
    d_x, d_z = L1 * ca + f_x, -L1 * sa + f_z
    big_z = az + d_z
    along = cos_skew * d - sin_skew * (ax + d_x)
    # Cramer's rule on placeholders (M's zeros kept), then the closed forms put in
    m = sp.symbols("m_0:8", real=True)
    u = sp.symbols("u_0:3", real=True)
    matrix = sp.Matrix([[0, m[0], m[1]], [m[2], m[5], m[6]], [m[7], m[3], m[4]]])
    terms = (matrix.det(method="berkowitz"), *(matrix.adjugate() * sp.Matrix(u)))
    v = sp.Matrix(3, 3, FRAME) * sp.Matrix(error)
    values = dict(zip(m, (cos_skew * d_z, cos_skew * s3 * f_z, -big_z, -d_x, -s3 * f_x,
                          -sin_skew * d_z, -sin_skew * s3 * f_z, along)))
    values.update(zip(u, (v[0], c1 * v[1] + s1 * v[2], c1 * v[2] - s1 * v[1])))
    return tuple(sp.expand(t).xreplace(values) for t in terms)


def rprr_specs(prefix: str, substitute=None):
    """The three derived steps of the inverse kinematics, for the runtime to chain.

    ``substitute`` folds one leg's numbers into the model symbols (a robot's own folder).
    """
    from derive.codegen.spec import Arg, FunctionSpec, Output

    # a folded robot keeps the parameter (unused) so that the runtime calls both alike
    model = (Arg.array_arg("model", RPRR_MODEL, RPRR_MODEL_DOC),)

    def fold(exprs):
        return tuple(sp.sympify(e).xreplace(substitute) if substitute else e for e in exprs)

    foot = sp.symbols("foot_0:3", real=True)
    x, y, z, big_z, dx, dz, c, root = sp.symbols("x y z Z D_x D_z c root", real=True)
    big_z2, root2 = sp.symbols("Z2 root2", nonnegative=True)
    t1, t2, t3 = angle_arguments(x, y, z, big_z, dx, dz, c, root)
    cos_sin = sp.symbols("c_0 s_0 c_1 s_1 c_2 s_2", real=True)
    error = sp.symbols("e_0:3", real=True)
    canonical_xyz = tuple(Arg.scalar_arg(v, f"{v} of the foot in the canonical frame [m]") for v in (x, y, z))
    return (
        FunctionSpec(
            name=f"{prefix}_leg_frame_point",
            brief="The foot in the leg's canonical frame and the first joint's reach.",
            equation="Eqs. 2.1-2.4 generalised: p_c = R_c (p - o_c); y^2 + z^2 - d'^2",
            inputs=(*model, Arg.array_arg("foot", foot, "foot target in the base frame [m]")),
            outputs=(Output("point", "(x, y, z, y^2 + z^2 - d'^2) [m, m^2]",
                            fold(leg_frame_point(foot))),),
            static=True,
        ),
        FunctionSpec(
            name=f"{prefix}_knee_terms",
            brief="The planar 2R reach of joints 2 and 3 for one first-joint branch.",
            equation="Eq. 2.7 generalised: D = (X, Z) - A, c = |D|^2 - L1^2 - L2^2, disc = (2 L1 L2)^2 - c^2",
            inputs=(*model, Arg.scalar_arg(x, "x of the foot in the canonical frame [m]"),
                    Arg.scalar_arg(big_z, "Z = +-sqrt(y^2 + z^2 - d'^2) of the branch [m]")),
            outputs=(Output("knee", "(D_x, D_z, c, disc) [m, m, m^2, m^4]",
                            fold(knee_terms(x, big_z))),),
            static=True,
        ),
        FunctionSpec(
            name=f"{prefix}_first_joint_arguments",
            brief="Arguments of the atan2 of the first joint angle for one first-joint branch.",
            equation="Eq. 2.5 generalised (one atan2): d' = (d - s_w x) / c_w",
            inputs=(*model,
                    *canonical_xyz,
                    Arg.scalar_arg(big_z, "Z of the first-joint branch [m]")),
            outputs=(Output("arguments", "(y, x) with theta1 = atan2(y, x)", fold(t1)),),
            static=True,
        ),
        FunctionSpec(
            name=f"{prefix}_first_joint_norm",
            brief="Squared norm of the first joint's atan2 arguments (both first-joint branches).",
            equation="Eq. 2.5 generalised: |(y1, x1)|^2 = (y^2 + z^2)(Z^2 + d'^2), for cos/sin of theta1",
            inputs=(*model,
                    *canonical_xyz,
                    Arg.scalar_arg(big_z2, "Z^2 = max(y^2 + z^2 - d'^2, 0) [m^2]")),
            outputs=(Output("norm", "|(y1, x1)|^2 [m^4]", fold((first_joint_norm(x, y, z, big_z2),))),),
            static=True,
        ),
        FunctionSpec(
            name=f"{prefix}_planar_norms",
            brief="Squared norms of the atan2 arguments of theta2 and theta3 (both knee branches).",
            equation="Eqs. 2.6, 2.8 generalised: the norms of planar_arguments, for cos/sin of theta2, theta3",
            inputs=(*model,
                    Arg.array_arg("knee", (dx, dz, c), "(D_x, D_z, c) of the knee terms"),
                    Arg.scalar_arg(root2, "root^2 = max(disc, 0) of the first-joint branch [m^4]")),
            outputs=(Output("norms", "(|(y2, x2)|^2, |(y3, x3)|^2)",
                            fold(planar_norms(dx, dz, c, root2))),),
            static=True,
        ),
        FunctionSpec(
            name=f"{prefix}_planar_arguments",
            brief="Arguments of the atan2 of the second and third joint angles for one knee branch.",
            equation="Eqs. 2.6, 2.8 generalised (one atan2 per angle)",
            inputs=(*model,
                    Arg.array_arg("knee", (dx, dz, c), "(D_x, D_z, c) of the knee terms"),
                    Arg.scalar_arg(root, "+-sqrt(disc) = 2 L1 L2 sin(gamma) of the knee branch")),
            outputs=(Output("arguments", "(y2, x2, y3, x3) with theta_k = atan2(y_k, x_k)",
                            fold((*t2, *t3))),),
            static=True,
        ),
        FunctionSpec(
            name=f"{prefix}_mirror_sums",
            brief="The sums of mirrored angles between branches, the same for every target of the leg.",
            equation="Eqs. 2.6, 2.8 generalised: theta3 = s3 (gamma + beta1 - beta2), gamma -> -gamma; "
                     "theta2 + beta1 -> -(theta2 + beta1) between first-joint branches when a_z = 0",
            inputs=model,
            outputs=(Output("sums", "(theta3 of knee+ plus knee-: 2 s3 (beta1 - beta2) [rad], theta2 of "
                                    "first-joint branch 1 plus branch 0's with the other knee when a_z = 0: "
                                    "-2 beta1 [rad], a_z [m]: the branches mirror when it is 0)",
                            fold((knee_mirror_sum(), branch_mirror_sum(), az))),),
            static=True,
        ),
        FunctionSpec(
            name=f"{prefix}_ideal_step_terms",
            brief="A Newton step on the exact model's error with the parallel-axes leg's Jacobian (Cramer terms).",
            equation="Eqs. 2.1-2.8 generalised, differentiated: delta = adj(M) u / det M, J = R_c^T Rx(theta1) M",
            inputs=(*model,
                    Arg.array_arg("cos_sin", cos_sin,
                                  "(cos theta_1, sin theta_1, ..., cos theta_3, sin theta_3) of the branch"),
                    Arg.array_arg("error", error, "target - foot(theta) on the exact model [m]")),
            outputs=(Output("terms", "(det M, then adj(M) u (3)): delta = terms[1..3] / terms[0] [rad]",
                            fold(ideal_step_terms(cos_sin, error))),),
            static=True,
        ),
    )


def rprr_lane_specs(prefix: str, substitute=None):
    """rprr_specs as lane kernels (``<name>_lanes``) for the batched inverse kinematics:
    PARLOCO_LANES targets of one leg per call, every input but the model per lane. The
    expressions are rprr_specs', so a batch item gets the single call's bits."""
    lanes = (spec.in_lanes(tuple(a.name for a in spec.inputs if a.name != "model")
                           + tuple(o.name for o in spec.outputs))
             for spec in rprr_specs(prefix, substitute)
             if not spec.name.endswith("_mirror_sums"))  # numbers per leg, not per lane
    # the lane block's kernels also on GCC's vectors (_v4, templates/_macros.jinja), not the Newton step's
    return tuple(spec if spec.name.endswith("_ideal_step_terms_lanes") else replace(spec, tags=spec.tags + ("vector4",))
                 for spec in lanes)


# ---------------------------------------------------------------------------------------
# The canonical model in closed form: a leg whose description is symbolic in its geometry
# (STriDER's Table 1.2 with runtime link lengths) goes through the same canonical-frame code
# as a described leg's numbers (parloco_gen.leg_structure.canonical_model_entries), here in
# SymPy arithmetic, so its inverse kinematics is this module's, not a second derivation.
# ---------------------------------------------------------------------------------------

class SymbolicOps:
    """The arithmetic of canonical_model_entries on SymPy expressions: every intermediate
    vector simplified (so that atan2 of a frame-aligned offset evaluates to a multiple of
    pi/2), sign decisions taken from the symbols' assumptions or refused."""

    @staticmethod
    def exact(vector):
        import numpy as np

        return np.array([sp.simplify(e) for e in vector], dtype=object)

    @staticmethod
    def norm(vector):
        return sp.sqrt(sp.simplify(sum(e**2 for e in vector)))

    @staticmethod
    def hypot(a, b):
        return sp.sqrt(sp.simplify(a**2 + b**2))

    @staticmethod
    def sqrt(value):
        return sp.sqrt(sp.simplify(value))

    @staticmethod
    def atan2(y, x):
        return sp.atan2(sp.simplify(y), sp.simplify(x))

    cos = staticmethod(sp.cos)
    sin = staticmethod(sp.sin)

    @staticmethod
    def positive(value) -> bool:
        decided = sp.simplify(value).is_positive
        if decided is None:
            raise ValueError(f"the sign of {value} is not decided by the symbols' assumptions")
        return bool(decided)

    @staticmethod
    def check_lengths(l1, l2, a, b, f) -> None:
        if sp.simplify(l1) == 0:
            raise ValueError("joint axes 2 and 3 lie on one line")
        if sp.simplify(l2) == 0:
            raise ValueError("the foot lies on the last joint axis")


def _runtime_leg_structure():
    """The runtime's src/parloco_gen/leg_structure.py (numpy and the standard library only),
    loaded from its file: the derivation runs from a bare checkout with the derive extras
    alone, where importing the parloco_gen package (its compiled core, yourdfpy) would fail,
    and the canonical frame must still be the one implementation the runtime uses."""
    import importlib.util
    import sys
    from pathlib import Path

    name = "_parloco_derive_leg_structure"
    if name not in sys.modules:
        path = Path(__file__).resolve().parents[2] / "src" / "parloco_gen" / "leg_structure.py"
        spec = importlib.util.spec_from_file_location(name, path)
        module = importlib.util.module_from_spec(spec)
        sys.modules[name] = module  # dataclasses look their module up while the class is built
        spec.loader.exec_module(module)
    return sys.modules[name]


def symbolic_canonical_model(axes: sp.Matrix, points: sp.Matrix, home_foot: sp.Matrix) -> dict:
    """{RPRR_MODEL symbol: closed form} for a leg given symbolically (rows of ``axes`` and
    ``points`` are w_i, q_i at zero angles, as derive/legs/poe.py's model). The leg must be
    R-perp-R-par-R exactly (w1 . w2 and w2 x w3 simplify to zero): ValueError otherwise."""
    import numpy as np

    canonical_model_entries = _runtime_leg_structure().canonical_model_entries
    w = np.array(axes.tolist(), dtype=object)
    q = np.array(points.tolist(), dtype=object)
    p0 = np.array(list(home_foot), dtype=object)
    if sp.simplify(w[0] @ w[1]) != 0 or any(sp.simplify(e) != 0 for e in np.cross(w[1], w[2])):
        raise ValueError("the leg is not R-perp-R-par-R exactly: no closed-form canonical model")
    entries = canonical_model_entries(w, q, p0, SymbolicOps)
    return {symbol: sp.Integer(int(value)) if isinstance(value, float) else sp.simplify(value)
            for symbol, value in zip(RPRR_MODEL, entries)}


def knee_from_cosine(cos_gamma, knee):
    """c and root of one knee branch from the knee's cosine (Eqs. 2.6-2.7 generalised):
    c = 2 L1 L2 cos(gamma), root = 2 L1 L2 sin(gamma) with s3 sin(gamma) of the sign of
    ``knee`` (+1: the knee+ slot of parloco_leg_rprr_ik), |cos(gamma)| <= 1 (clamped)."""
    return 2 * L1 * L2 * cos_gamma, knee * s3 * 2 * L1 * L2 * sp.sqrt(1 - cos_gamma**2)


def branch_first_joint_z(rho, first):
    """Z of a first-joint branch: first = +1 the home slot (Z on the home foot's side), -1 the
    flipped one; rho = sqrt(y^2 + z^2 - d^2) (the slots of parloco_leg_rprr_ik)."""
    return first * home_side * rho
