"""generated/parloco_stance_fit: the body pose of four or more stance legs by least squares.

With every joint of n >= 3 stance legs sensed, each leg puts its foot at b_i (base frame) and
the feet are known in the world, w_i. The body pose o_T_b = (R, t) minimising
sum_i |R b_i + t - w_i|^2 is the absolute orientation problem (Horn, "Closed-form solution of
absolute orientation using unit quaternions", J. Opt. Soc. Am. A 4(4), 1987): with centred
points and the cross-covariance S = sum_i b_i w_i^T,

    sum_i w_i . R b_i = tr(R S) = q^T N q    for R = R(q), q a unit quaternion,

so the rotation is the eigenvector of the largest eigenvalue of the symmetric 4x4 N (Horn's
Sec. 4) and t = w_bar - R b_bar. N is derived here from the quadratic form, not typed in, and
so are the coefficients of its characteristic polynomial (Horn's quartic; N is traceless:
lambda^4 + c2 lambda^2 + c1 lambda + c0) and the adjugate of N - lambda I. At run time
(templates/stance_fit_runtime.c.jinja) Newton's method finds the largest root of the quartic
from the upper bound (sum |b_i|^2 + sum |w_i|^2) / 2 (monotone from above: every root is real),
and the eigenvector is the adjugate's largest column (adj(N - lambda_1 I) is rank one, along
the eigenvector). The rotation is undetermined when lambda_1 - lambda_2 = 2 (sigma_2 + sigma_3)
(the singular values of S) vanishes: collinear or coincident feet.

Fault detection (Sec. 2.4 generalised) re-solves one joint of one leg with the others' pose:
the foot then lies on the circle that joint sweeps, and the angle whose foot is nearest a
target point is atan2(B, A) in closed form (stance_joint_circle_arguments_j below).
"""
from __future__ import annotations

import sympy as sp

from derive.codegen.spec import Arg, CModule, FunctionSpec, Macro, Output
from derive.kinematics.screws import cross, dot
from derive.legs import poe

QUATERNION = sp.symbols("q_0:4", real=True)  # (w, x, y, z)
COVARIANCE = sp.Matrix(3, 3, sp.symbols("S_0:9", real=True))


def quaternion_rotation(q) -> sp.Matrix:
    """R(q) for a unit quaternion (q0, v): (q0^2 - v.v) I + 2 v v^T + 2 q0 [v]x (Horn Eq. 4)."""
    q0, x, y, z = q
    v = sp.Matrix([x, y, z])
    skew = sp.Matrix([[0, -z, y], [z, 0, -x], [-y, x, 0]])
    return (q0**2 - (v.T * v)[0]) * sp.eye(3) + 2 * v * v.T + 2 * q0 * skew


def horn_matrix(covariance: sp.Matrix = COVARIANCE) -> sp.Matrix:
    """N with q^T N q = tr(R(q) S), S = sum_i b_i w_i^T: half the Hessian of the quadratic form."""
    form = sp.expand((quaternion_rotation(QUATERNION) * covariance).trace())
    return sp.hessian(form, QUATERNION) / 2


def spec_horn_matrix() -> FunctionSpec:
    matrix = horn_matrix()
    assert matrix == matrix.T
    return FunctionSpec(
        name="stance_horn_matrix",
        brief="Horn's symmetric 4x4 matrix N of the absolute orientation problem.",
        equation="Sec. 2.4 generalised (Horn 1987, Sec. 4: q^T N q = tr(R(q) S))",
        inputs=(Arg.array_arg("covariance", tuple(COVARIANCE),
                              "S = sum_i b_i w_i^T of the centred body and world feet, 3x3 row-major [m^2]"),),
        outputs=(Output("horn", "N, 4x4 row-major [m^2]", tuple(matrix)),),
        static=True,
    )


def spec_horn_characteristic() -> FunctionSpec:
    lam = sp.Symbol("lambda_", real=True)
    coefficients = [sp.expand(c) for c in horn_matrix().charpoly(lam).all_coeffs()]
    assert coefficients[0] == 1 and coefficients[1] == 0, "N is traceless: a depressed quartic"
    return FunctionSpec(
        name="stance_horn_characteristic",
        brief="Horn's quartic: det(lambda I - N) = lambda^4 + c2 lambda^2 + c1 lambda + c0.",
        equation="Sec. 2.4 generalised (Horn 1987, Sec. 4.B: the quartic of the largest eigenvalue)",
        inputs=(Arg.array_arg("covariance", tuple(COVARIANCE),
                              "S = sum_i b_i w_i^T of the centred body and world feet, 3x3 row-major [m^2]"),),
        outputs=(Output("coefficients", "(c2, c1, c0) [m^4, m^6, m^8]",
                        tuple(sp.expand(c) for c in coefficients[2:])),),
        static=True,
    )


def spec_symmetric_adjugate() -> FunctionSpec:
    entries = sp.symbols("A_0:16", real=True)
    # the upper triangle defines the symmetric matrix; the entries below the diagonal are unused
    matrix = sp.Matrix(4, 4, lambda r, c: entries[4 * min(r, c) + max(r, c)])
    return FunctionSpec(
        name="stance_symmetric_adjugate",
        brief="Adjugate of a symmetric 4x4 matrix (its upper triangle read).",
        equation="Sec. 2.4 generalised (adj(N - lambda_1 I) = prod_j (lambda_j - lambda_1) v v^T)",
        inputs=(Arg.array_arg("matrix", entries, "4x4 row-major, symmetric (upper triangle read)"),),
        outputs=(Output("adjugate", "adj(matrix), 4x4 row-major", tuple(matrix.adjugate())),),
        static=True,
    )


def spec_quaternion_rotation() -> FunctionSpec:
    q = sp.Matrix(QUATERNION)
    rotation = quaternion_rotation(QUATERNION) / (q.T * q)[0]
    return FunctionSpec(
        name="stance_quaternion_rotation",
        brief="Rotation matrix of a quaternion (any non-zero norm: R(q) / |q|^2).",
        equation="Sec. 2.4 generalised (Horn 1987, Eq. 4)",
        inputs=(Arg.array_arg("quaternion", QUATERNION, "(w, x, y, z), not zero"),),
        outputs=(Output("rotation", "3x3 row-major rotation", tuple(rotation)),),
        static=True,
    )


def _inverse_rotate_about_line(axis, point, angle, x: sp.Matrix) -> sp.Matrix:
    """e^{-[S] theta} applied to x (the rotation about the line by -theta)."""
    return point + poe.rodrigues(axis, sp.cos(angle), -sp.sin(angle)) * (x - point)


def joint_circle_arguments(joint: int) -> tuple[sp.Expr, sp.Expr, sp.Expr]:
    """(A, B, |r|^2) for joint ``joint`` of the product of exponentials: with the other two
    angles fixed the foot is g_up(q + R(w, theta)(y - q)), g_up the joints before it and y the
    joints after it applied to p0 (Modern Robotics Eq. 4.14). With p' = g_up^-1(target),
    c = q + w w^T (y - q), r = y - c, d = p' - c, |foot - target| is least where
    cos(theta) A + sin(theta) B is largest, A = r.d, B = w.(r x d): theta = atan2(B, A)."""
    axes, points = poe.AXES, poe.POINTS
    target = sp.Matrix(sp.symbols("p_0:3", real=True))
    y = sp.Matrix(poe.HOME_FOOT)
    for i in range(2, joint, -1):
        y = poe.rotate_about_line(axes[i, :].T, points[i, :].T, poe.JOINTS[i], y)
    local = target
    for i in range(joint):
        local = _inverse_rotate_about_line(axes[i, :].T, points[i, :].T, poe.JOINTS[i], local)
    w, q = axes[joint, :].T, points[joint, :].T
    centre = q + w * dot(w, y - q)
    r = y - centre
    d = local - centre
    return dot(r, d), dot(w, cross(r, d)), dot(r, r)


def spec_joint_circle_arguments(joint: int) -> FunctionSpec:
    target = sp.symbols("p_0:3", real=True)
    return FunctionSpec(
        name=f"stance_joint_circle_arguments_{joint + 1}",
        brief=f"The foot's circle as joint {joint + 1} alone turns: atan2 arguments of the angle "
              "nearest a target.",
        equation="Sec. 2.4 generalised (one unsensed joint: the foot on a circle, Sec. 2.3)",
        inputs=(Arg.array_arg("poe", poe.POE_MODEL, poe.POE_MODEL_DOC),
                Arg.array_arg("joints", poe.JOINTS, poe.JOINTS_DOC + f"; theta_{joint + 1} unused"),
                Arg.array_arg("target", target, "target foot position in the base frame [m]")),
        outputs=(Output("arguments", "(A, B, |r|^2): theta = atan2(B, A) puts the foot nearest the "
                        "target; |r| is the circle's radius [m^2, m^2, m^2]",
                        joint_circle_arguments(joint)),),
        static=True,
    )


def module() -> CModule:
    return CModule(
        name="stance_fit",
        brief="Four or more legs in stance: the body pose by least squares (Horn), one joint re-solved.",
        functions=(spec_horn_matrix(), spec_horn_characteristic(), spec_symmetric_adjugate(),
                   spec_quaternion_rotation(),
                   *(spec_joint_circle_arguments(j) for j in range(3))),
        macros=(
            Macro("PARLOCO_STANCE_MAX_LEGS", "8", "most stance legs of one least-squares fit"),
            Macro("PARLOCO_STANCE_NEWTON_STEPS", "100",
                  "Newton steps at most on Horn's quartic (and on the deflated cubic for the "
                  "gap); from the upper bound they converge quadratically in 1 to 4 for a "
                  "determined fit, linearly (a bit per step) only at a double root"),
            Macro("PARLOCO_STANCE_SINGULAR_GAP", "1e-7",
                  "the rotation is undetermined (PARLOCO_SINGULAR) when Horn's two largest "
                  "eigenvalues are within this times sqrt(sum |b_i|^2 sum |w_i|^2) (centred feet): "
                  "collinear or coincident feet, or feet within about 3e-4 of their spread of one "
                  "line (the gap scales with the square of that ratio; a double root is found to "
                  "about sqrt(DBL_EPSILON) = 1.5e-8 of it, hence the margin)", integer=False),
            Macro("PARLOCO_STANCE_CIRCLE_TOL", "1e-12",
                  "a joint re-solve is PARLOCO_SINGULAR (every angle equally near) when the "
                  "circle's radius, or the target's distance from its axis, is within this times "
                  "the leg's scale", integer=False),
        ),
        api_template="stance_fit_api.h.jinja",
        source_template="stance_fit_runtime.c.jinja",
        extra={"derivation": "derive/stance/fit.py", "poe_size": len(poe.POE_MODEL),
               "header_includes": ["parloco_leg.h"]},
    )
