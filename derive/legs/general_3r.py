"""The general 3R leg: a point foot on three revolute joints with arbitrary axes.

Model (product of exponentials, base frame, zero angles): unit axes w1, w2, w3 through points
on them, the home foot p0; foot(theta) = e^{[S1] theta1} e^{[S2] theta2} e^{[S3] theta3} p0
with S_i = (w_i, -w_i x q_i). A rotation about the line (w, q) moves a point y to
q + R(w, theta) (y - q), R by Rodrigues' formula.

Inverse kinematics (position only) by Pieper's reduction (Pieper 1968; Craig, "Introduction
to Robotics", Sec. 4.7, in screw form):

- c1 on axis 1 and c2 on axis 2 with v = c2 - c1 = a x_hat perpendicular to w2: the feet of
  the common normal (Pieper's choice) when they lie within 10 L of the leg, else (nearly
  parallel axes, whose common normal runs off to infinity and would cancel F's leading digits
  away) c1 is the point of axis 1 near the leg and c2 its projection on axis 2. Frame {2} has
  origin c2, z = w2, x = x_hat, y = z x x; w1 = w1_x x + w1_y y + cos(alpha) z (w1_x = 0 for
  the common normal; w1_y = (w1 x w2) . v / a vanishes exactly when axes 1 and 2 are coplanar).
- u(theta3) = e^{[S3] theta3} p0 - c2 in frame {2} is m + cos(theta3) e + sin(theta3) f
  (q3 the foot's projection on axis 3, r = p0 - q3 perpendicular to w3: e = r, f = w3 x r), and
  |u|^2 = U0 + Uc cos(theta3) + Us sin(theta3) is linear in (cos, sin) because |e| = |f|, e.f = 0.
- rho = |p - c1|^2 and h = w1.(p - c1) are invariant under theta1. With R2 u the rotation of u
  by theta2 about z (frame {2}):
      (E1)  2 a X = rho - a^2 - |u|^2 =: P,              X = (R2 u)_x = cos(th2) u_x - sin(th2) u_y
      (E2)  w1_x X + w1_y Y = h - a w1_x - cos(alpha) u_z,  Y = (R2 u)_y = sin(th2) u_x + cos(th2) u_y
- Eliminating theta2 (X^2 + Y^2 = u_x^2 + u_y^2 = |u|^2 - u_z^2), with
  Q = 2 a (h - a w1_x - cos(alpha) u_z) - w1_x P = 2 a w1_y Y:
      F(theta3) = 4 a^2 w1_y^2 (|u|^2 - u_z^2) - w1_y^2 P^2 - Q^2 = 0,
  a trigonometric polynomial of degree 2 in theta3: a quartic in t = tan((theta3 - phi)/2).
- theta2 from the 2x2 linear system (E1, E2); theta1 from the rotation about axis 1 that takes
  e^{[S2] theta2} e^{[S3] theta3} p0 - c1 to p - c1.

Degenerate sub-cases, chosen per leg when the model is built (PARLOCO_LEG_GENERAL_3R_SPECIAL_TOL):

- axes 1 and 2 intersect at c1 = c2 (a = 0; x_hat = w1 x w2 / |w1 x w2| so that w1_x = 0):
  E1 alone is |u|^2 = rho (degree 1 in theta3: a quadratic), E2 gives Y and X = +-sqrt(...),
  two theta2 per theta3;
- axes 1 and 2 coplanar with a != 0 (parallel, or meeting far from the leg: w1_y = 0): F
  degenerates to -Q^2, so the equation is Q(theta3) = 0 (a quadratic); E1 gives X and
  Y = +-sqrt(...), two theta2 per theta3;
- a root at theta3 = pi (the leading coefficient of the half-angle polynomial vanishes) is not
  special: the runtime substitutes t = tan((theta3 - phi)/2) with the offset phi among eight
  (multiples of pi/4) that keeps |F(phi + pi)| largest, so no root goes to infinity.

A leg within the tolerance of a degenerate case (not exactly on it) is solved in the
degenerate formulation; Newton's method on the exact foot equations then removes the
neglected terms.

Every derivation below returns a FunctionSpec; templates/leg_general_3r_runtime.c.jinja
validates inputs, picks the formulation and the offset, calls the root finder, refines each
branch by Newton's method on the foot equations and orders the branches.
"""
from __future__ import annotations

import sympy as sp

from derive.codegen.spec import Arg, CModule, FunctionSpec, Macro, Output
from derive.kinematics.elimination import half_angle_polynomial
from derive.kinematics.screws import cross, dot


def _vector(name: str) -> sp.Matrix:
    return sp.Matrix(sp.symbols(f"{name}_0:3", real=True))


# ---------------------------------------------------------------------------------------
# The model: what parloco_leg_general_3r_model_init writes (order is the C layout)
# ---------------------------------------------------------------------------------------

W1, C1, W2, C2, W3, Q3, P0 = (_vector(n) for n in ("w1", "c1", "w2", "c2", "w3", "q3", "p0"))
X_HAT, Y_HAT = _vector("x_hat"), _vector("y_hat")
A, COS_ALPHA, W1_X, W1_Y = sp.symbols("a cos_alpha w1_x w1_y", real=True)
U_SQ = sp.symbols("u_sq_0 u_sq_c u_sq_s", real=True)
M, E, F = _vector("m"), _vector("e"), _vector("f")
FORMULATION, SCALE, NEGLECTED, TAG = sp.symbols("formulation scale neglected tag", real=True)

MODEL_FIELDS = (
    ("w1", tuple(W1), "unit axis of joint 1"),
    ("c1", tuple(C1), "point of axis 1: foot of the common normal, or near the leg [m]"),
    ("w2", tuple(W2), "unit axis of joint 2"),
    ("c2", tuple(C2), "point of axis 2: the projection of c1 on it [m]"),
    ("w3", tuple(W3), "unit axis of joint 3"),
    ("q3", tuple(Q3), "point of axis 3: the projection of the home foot on it [m]"),
    ("p0", tuple(P0), "home foot (all joints at zero) [m]"),
    ("x_hat", tuple(X_HAT), "x of frame {2}: along c1 -> c2 (w1 x w2 when they meet)"),
    ("y_hat", tuple(Y_HAT), "y of frame {2}: w2 x x_hat"),
    ("a", (A,), "|c2 - c1| [m]"),
    ("cos_alpha", (COS_ALPHA,), "w1 . w2"),
    ("w1_x", (W1_X,), "w1 . x_hat"),
    ("w1_y", (W1_Y,), "w1 . y_hat (w1 = w1_x x_hat + w1_y y_hat + cos_alpha w2)"),
    ("m", tuple(M), "u(theta3) = m + cos(theta3) e + sin(theta3) f in frame {2} [m]"),
    ("e", tuple(E), "see m [m]"),
    ("f", tuple(F), "see m [m]"),
    ("u_sq", U_SQ, "|u(theta3)|^2 = U0 + Uc cos(theta3) + Us sin(theta3) [m^2]"),
    ("formulation", (FORMULATION,), "0 general, 1 axes 1-2 intersecting, 2 axes 1-2 coplanar"),
    ("scale", (SCALE,), "leg length scale (tolerances) [m]"),
    ("neglected", (NEGLECTED,), "what the formulation neglects, relative: |w1_y| (coplanar), "
     "a / scale (intersecting), 0 (general)"),
    ("tag", (TAG,), "PARLOCO_LEG_GENERAL_3R_MODEL_TAG once the model is valid"),
)
MODEL = tuple(s for _, symbols, _ in MODEL_FIELDS for s in symbols)
MODEL_DOC = "leg model from parloco_leg_general_3r_model_init"


def model_index(field: str) -> int:
    """Offset of a model field in the C array."""
    offset = 0
    for name, symbols, _ in MODEL_FIELDS:
        if name == field:
            return offset
        offset += len(symbols)
    raise KeyError(field)


FOOT = _vector("foot")
TRIG = sp.symbols("cos_1 sin_1 cos_2 sin_2 cos_3 sin_3", real=True)
TRIG_DOC = "(cos, sin) of theta1, theta2, theta3"
FOURIER = sp.symbols("k_0:5", real=True)
FOURIER_DOC = ("F(theta3) = k0 + k1 cos(theta3) + k2 sin(theta3) + k3 cos(2 theta3) "
               "+ k4 sin(2 theta3)")
OFFSET = sp.symbols("cos_phi sin_phi cos_2phi sin_2phi", real=True)
OFFSET_DOC = "(cos, sin) of the half-angle offset phi and of 2 phi"


# ---------------------------------------------------------------------------------------
# Forward kinematics and the foot Jacobian (product of exponentials)
# ---------------------------------------------------------------------------------------


def rotate(axis: sp.Matrix, cos: sp.Expr, sin: sp.Expr, vector: sp.Matrix) -> sp.Matrix:
    """Rodrigues: R(axis, theta) vector = c v + s (w x v) + (1 - c)(w . v) w, unit w."""
    return cos * vector + sin * cross(axis, vector) + (1 - cos) * dot(axis, vector) * axis


def foot_and_jacobian(trig=TRIG) -> tuple[sp.Matrix, sp.Matrix]:
    """foot(theta) and d foot / d theta (3x3, column j = joint j) from the model's screws.

    Joint j's axis at the current configuration is the zero-angle axis moved by the joints
    before it, so column j = R1..R_{j-1} (w_j x (point after joint j - q_j)) — the spatial
    Jacobian of a point, w_j' x (p - q_j').
    """
    c1, s1, c2, s2, c3, s3 = trig
    d3 = rotate(W3, c3, s3, P0 - Q3)
    d2 = rotate(W2, c2, s2, Q3 + d3 - C2)
    d1 = rotate(W1, c1, s1, C2 + d2 - C1)
    foot = C1 + d1
    column3 = rotate(W1, c1, s1, rotate(W2, c2, s2, cross(W3, d3)))
    column2 = rotate(W1, c1, s1, cross(W2, d2))
    column1 = cross(W1, d1)
    return foot, sp.Matrix.hstack(column1, column2, column3)


# ---------------------------------------------------------------------------------------
# Pieper's reduction
# ---------------------------------------------------------------------------------------

COS3, SIN3 = sp.symbols("cos_theta3 sin_theta3", real=True)
COS2, SIN2 = sp.symbols("cos_theta2 sin_theta2", real=True)


def target_invariants(foot=FOOT) -> tuple[sp.Expr, sp.Expr]:
    """rho = |p - c1|^2 and h = w1 . (p - c1): unchanged by a rotation about axis 1."""
    g = foot - C1
    return dot(g, g), dot(W1, g)


def u_frame2(cos3=COS3, sin3=SIN3) -> sp.Matrix:
    """u(theta3) = e^{[S3] theta3} p0 - c2 in frame {2}."""
    return M + cos3 * E + sin3 * F


def u_squared(cos3=COS3, sin3=SIN3) -> sp.Expr:
    """|u(theta3)|^2, linear in (cos, sin) (|e| = |f|, e . f = 0)."""
    return U_SQ[0] + U_SQ[1] * cos3 + U_SQ[2] * sin3


def elimination_residual(formulation: str, foot=FOOT, cos3=COS3, sin3=SIN3) -> sp.Expr:
    """F(theta3) of one formulation: zero exactly at the theta3 of the solutions."""
    rho, h = target_invariants(foot)
    u = u_frame2(cos3, sin3)
    usq = u_squared(cos3, sin3)
    p = rho - A**2 - usq
    if formulation == "general":
        q = 2 * A * (h - A * W1_X - COS_ALPHA * u[2]) - W1_X * p
        return 4 * A**2 * W1_Y**2 * (usq - u[2] ** 2) - W1_Y**2 * p**2 - q**2
    if formulation == "intersecting":  # E1 with a = 0
        return usq - rho
    if formulation == "coplanar":  # E1 and E2 with w1_y = 0: Q = 0
        return 2 * A * (h - A * W1_X - COS_ALPHA * u[2]) - W1_X * p
    raise ValueError(formulation)


def fourier_coefficients(expr: sp.Expr, cos3=COS3, sin3=SIN3) -> list[sp.Expr]:
    """(k0, k1, k2, k3, k4) of a polynomial of degree <= 2 in (cos, sin) of one angle, as
    k0 + k1 cos + k2 sin + k3 cos 2x + k4 sin 2x (cos^2 = (1 + cos 2x)/2, sin^2 = (1 - cos 2x)/2,
    cos sin = sin(2x)/2)."""
    poly = sp.Poly(sp.expand(expr), cos3, sin3)
    if poly.total_degree() > 2:
        raise ValueError("trigonometric degree above 2")
    k = [sp.S(0)] * 5
    half = sp.Rational(1, 2)
    for (i, j), coefficient in poly.terms():
        if (i, j) == (0, 0):
            k[0] += coefficient
        elif (i, j) == (1, 0):
            k[1] += coefficient
        elif (i, j) == (0, 1):
            k[2] += coefficient
        elif (i, j) == (2, 0):
            k[0] += half * coefficient
            k[3] += half * coefficient
        elif (i, j) == (0, 2):
            k[0] += half * coefficient
            k[3] -= half * coefficient
        else:  # (1, 1)
            k[4] += half * coefficient
    return [sp.expand(c) for c in k]


T = sp.Symbol("t", real=True)


def half_angle_coefficients(degree: int, fourier=FOURIER, offset=OFFSET) -> list[sp.Expr]:
    """Coefficients (ascending in t) of (1 + t^2)^degree F(phi + psi), t = tan(psi / 2).

    F(phi + psi) = k0 + k1' cos psi + k2' sin psi + k3' cos 2psi + k4' sin 2psi with (k1', k2')
    the pair (k1, k2) rotated by phi and (k3', k4') the pair (k3, k4) rotated by 2 phi; the
    leading coefficient is F(phi + pi). degree 2 (general) or 1 (k3 = k4 = 0).
    """
    k0, k1, k2, k3, k4 = fourier
    cos_phi, sin_phi, cos_2phi, sin_2phi = offset
    c, s = sp.symbols("cos_psi sin_psi", real=True)
    k1r, k2r = k1 * cos_phi + k2 * sin_phi, k2 * cos_phi - k1 * sin_phi
    expr = k0 + k1r * c + k2r * s
    if degree == 2:
        k3r, k4r = k3 * cos_2phi + k4 * sin_2phi, k4 * cos_2phi - k3 * sin_2phi
        expr += k3r * (c**2 - s**2) + 2 * k4r * s * c
    coefficients = half_angle_polynomial(expr, c, s, T, degree)
    return coefficients + [sp.S(0)] * (2 * degree + 1 - len(coefficients))


def theta2_terms(foot=FOOT, cos3=COS3, sin3=SIN3) -> tuple[sp.Expr, ...]:
    """(u_x, u_y, P, h - a w1_x - cos(alpha) u_z): E1 is 2 a X = P, E2 is
    w1_x X + w1_y Y = the last term."""
    rho, h = target_invariants(foot)
    u = u_frame2(cos3, sin3)
    return u[0], u[1], rho - A**2 - u_squared(cos3, sin3), h - A * W1_X - COS_ALPHA * u[2]


def theta1_angle(foot=FOOT, cos3=COS3, sin3=SIN3, cos2=COS2, sin2=SIN2) -> sp.Expr:
    """theta1 = the rotation about w1 from d = e^{[S2]}e^{[S3]} p0 - c1 to g = p - c1:
    atan2(w1 . (d x g), d . g - (w1 . d)(w1 . g))."""
    u = u_frame2(cos3, sin3)
    rotated = (cos2 * u[0] - sin2 * u[1]) * X_HAT + (sin2 * u[0] + cos2 * u[1]) * Y_HAT + u[2] * W2
    d = C2 - C1 + rotated
    g = foot - C1
    return sp.atan2(dot(W1, cross(d, g)), dot(d, g) - dot(W1, d) * dot(W1, g))


def axis3_terms() -> tuple[sp.Expr, ...]:
    """m, e, f (frame {2}) and (U0, Uc, Us) from the axes, for the model."""
    r = P0 - Q3
    n = Q3 - C2
    w3_x_r = cross(W3, r)
    frame = (X_HAT, Y_HAT, W2)
    m = [dot(axis, n) for axis in frame]
    e = [dot(axis, r) for axis in frame]
    f = [dot(axis, w3_x_r) for axis in frame]
    u_sq = [dot(n, n) + dot(r, r), 2 * dot(n, r), 2 * dot(n, w3_x_r)]
    return (*m, *e, *f, *u_sq)


# ---------------------------------------------------------------------------------------
# Function specs
# ---------------------------------------------------------------------------------------

EQUATION = "the general 3R positioning problem (Pieper's reduction; not in the thesis)"


def _model_arg() -> Arg:
    return Arg.array_arg("model", MODEL, MODEL_DOC)


def _foot_arg() -> Arg:
    return Arg.array_arg("foot", tuple(FOOT), "target foot position in the base frame [m]")


def spec_foot_and_jacobian() -> FunctionSpec:
    foot, jacobian = foot_and_jacobian()
    return FunctionSpec(
        name="leg_general_3r_foot_and_jacobian_trig",
        brief="Foot position and the 3x3 foot Jacobian from the joints' cos and sin.",
        equation="product of exponentials foot = e^{[S1]th1} e^{[S2]th2} e^{[S3]th3} p0",
        details=("jacobian is row-major: jacobian[3 i + j] = d foot_i / d theta_j = "
                 "(w_j' x (foot - q_j'))_i, w_j' and q_j' joint j's axis and point moved by the "
                 "joints before it."),
        inputs=(_model_arg(), Arg.array_arg("trig", TRIG, TRIG_DOC)),
        outputs=(Output("foot", "foot in the base frame [m]", tuple(foot)),
                 Output("jacobian", "d foot / d theta, row-major [m/rad]", tuple(jacobian))),
        static=True,
    )


def spec_fourier(formulation: str) -> FunctionSpec:
    residual = elimination_residual(formulation)
    k = fourier_coefficients(residual)
    described = {
        "general": ("F = 4 a^2 w1_y^2 (|u|^2 - u_z^2) - w1_y^2 P^2 - Q^2 with P = rho - a^2 - "
                    "|u|^2, Q = 2 a (h - a w1_x - cos(alpha) u_z) - w1_x P: theta2 eliminated "
                    "from E1 and E2"),
        "intersecting": "F = |u|^2 - rho (E1 with a = 0: axes 1 and 2 intersect)",
        "coplanar": ("F = Q = 2 a (h - a w1_x - cos(alpha) u_z) - w1_x P (E1 in E2 with "
                     "w1_y = 0: axes 1 and 2 parallel, or meeting away from c1)"),
    }[formulation]
    return FunctionSpec(
        name=f"leg_general_3r_fourier_{formulation}",
        brief=f"Fourier coefficients of the theta3 equation F(theta3) = 0 ({formulation} axes 1-2).",
        equation=EQUATION,
        details=(f"{described}; rho = |p - c1|^2, h = w1 . (p - c1) are invariant under theta1. "
                 "Also returns (rho, h)."),
        inputs=(_model_arg(), _foot_arg()),
        outputs=(Output("fourier", FOURIER_DOC, tuple(k)),
                 Output("invariants", "(rho, h) [m^2, m]", target_invariants())),
        static=True,
    )


def spec_half_angle(degree: int) -> FunctionSpec:
    name = {2: "quartic", 1: "quadratic"}[degree]
    return FunctionSpec(
        name=f"leg_general_3r_{name}",
        brief=f"The {name} in t = tan((theta3 - phi)/2) whose real roots give theta3.",
        equation=EQUATION,
        details=("(1 + t^2)^d F(phi + psi) with cos psi = (1 - t^2)/(1 + t^2), sin psi = "
                 "2 t/(1 + t^2); the leading coefficient is F(phi + pi)."),
        inputs=(Arg.array_arg("fourier", FOURIER[: 5 if degree == 2 else 3], FOURIER_DOC),
                Arg.array_arg("offset", OFFSET[: 4 if degree == 2 else 2], OFFSET_DOC)),
        outputs=(Output("coeffs", "ascending coefficients of the polynomial in t",
                        tuple(half_angle_coefficients(degree))),),
        static=True,
    )


def spec_theta2_terms() -> FunctionSpec:
    return FunctionSpec(
        name="leg_general_3r_theta2_terms",
        brief="The terms of E1 and E2, linear in (cos theta2, sin theta2), at one theta3.",
        equation=EQUATION,
        details=("terms = (u_x, u_y, P, R) with X = cos(th2) u_x - sin(th2) u_y = P / (2 a) (E1: "
                 "P = rho - a^2 - |u|^2) and Y = sin(th2) u_x + cos(th2) u_y = (R - w1_x X) / w1_y "
                 "(E2: R = h - a w1_x - cos(alpha) u_z); then (cos th2, sin th2) ~ "
                 "(u_x X + u_y Y, u_x Y - u_y X)."),
        inputs=(_model_arg(), _foot_arg(),
                Arg.array_arg("trig3", (COS3, SIN3), "(cos theta3, sin theta3)")),
        outputs=(Output("terms", "(u_x, u_y, P, R) [m, m, m^2, m]",
                        theta2_terms()),),
        static=True,
    )


def spec_theta1() -> FunctionSpec:
    return FunctionSpec(
        name="leg_general_3r_theta1",
        brief="theta1 from theta2 and theta3: the rotation about axis 1 onto the target.",
        equation=EQUATION,
        details=("d = e^{[S2]th2} e^{[S3]th3} p0 - c1, g = p - c1: theta1 = atan2(w1 . (d x g), "
                 "d . g - (w1 . d)(w1 . g)) (their components perpendicular to w1)."),
        inputs=(_model_arg(), _foot_arg(),
                Arg.array_arg("trig23", (COS2, SIN2, COS3, SIN3),
                              "(cos theta2, sin theta2, cos theta3, sin theta3)")),
        outputs=(Output("theta1", "theta1 in [-pi, pi] [rad]", (theta1_angle(),)),),
        static=True,
    )


def spec_axis3_terms() -> FunctionSpec:
    inputs = (
        Arg.array_arg("x_hat", tuple(X_HAT), "x of frame {2}"),
        Arg.array_arg("y_hat", tuple(Y_HAT), "y of frame {2}"),
        Arg.array_arg("w2", tuple(W2), "unit axis 2 (z of frame {2})"),
        Arg.array_arg("c2", tuple(C2), "origin of frame {2} on axis 2 [m]"),
        Arg.array_arg("w3", tuple(W3), "unit axis 3"),
        Arg.array_arg("q3", tuple(Q3), "projection of the home foot on axis 3 [m]"),
        Arg.array_arg("p0", tuple(P0), "home foot [m]"),
    )
    return FunctionSpec(
        name="leg_general_3r_axis3_terms",
        brief="u(theta3) = m + cos(theta3) e + sin(theta3) f in frame {2} and |u|^2's terms.",
        equation=EQUATION,
        details=("r = p0 - q3 (perpendicular to w3), n = q3 - c2: m, e, f are n, r, w3 x r in "
                 "frame {2}; |u|^2 = |n|^2 + |r|^2 + 2 (n . r) cos + 2 (n . (w3 x r)) sin."),
        inputs=inputs,
        outputs=(Output("terms", "m, e, f (frame {2}) then U0, Uc, Us [m, m^2]", axis3_terms()),),
        static=True,
    )


def offset_table() -> list[tuple[str, ...]]:
    """cos, sin of phi_j = j pi / 4 - pi and of 2 phi_j, j = 0..7, printed for the runtime:
    with offset phi_j the root at infinity of the half-angle polynomial is theta3 = j pi / 4."""
    from derive.codegen.printer import ccode

    rows = []
    for j in range(8):
        phi = sp.pi * j / 4 - sp.pi
        rows.append(tuple(ccode(sp.Float(sp.N(v, 30), 17))
                          for v in (sp.cos(phi), sp.sin(phi), sp.cos(2 * phi), sp.sin(2 * phi))))
    return rows


def sample_table() -> list[tuple[str, ...]]:
    """cos, sin of j pi / 4 and of 2 j pi / 4: F is sampled there to choose the offset."""
    from derive.codegen.printer import ccode

    rows = []
    for j in range(8):
        x = sp.pi * j / 4
        rows.append(tuple(ccode(sp.Float(sp.N(v, 30), 17))
                          for v in (sp.cos(x), sp.sin(x), sp.cos(2 * x), sp.sin(2 * x))))
    return rows


FORMULATIONS = ("general", "intersecting", "coplanar")


def module() -> CModule:
    size = str(len(MODEL))
    # model_init writes axis3_terms' output straight into the model from field m on
    start = model_index("m")
    assert MODEL[start: start + 12] == (*M, *E, *F, *U_SQ), "model layout vs axis3_terms"
    return CModule(
        name="leg_general_3r",
        brief="General 3R leg (arbitrary revolute axes, point foot): inverse kinematics, every branch.",
        functions=(
            spec_foot_and_jacobian(),
            spec_axis3_terms(),
            *(spec_fourier(f) for f in FORMULATIONS),
            spec_half_angle(2),
            spec_half_angle(1),
            spec_theta2_terms(),
            spec_theta1(),
        ),
        macros=(
            Macro("PARLOCO_LEG_GENERAL_3R_MODEL_SIZE", size,
                  "doubles of a leg model (parloco_leg_general_3r_model_init)"),
            Macro("PARLOCO_LEG_GENERAL_3R_MAX_BRANCHES", "4", "most inverse-kinematics branches"),
            Macro("PARLOCO_LEG_GENERAL_3R_GENERAL", "0",
                  "formulation: axes 1 and 2 skew (the quartic of Pieper's reduction)"),
            Macro("PARLOCO_LEG_GENERAL_3R_INTERSECTING", "1",
                  "formulation: axes 1 and 2 intersect (a quadratic, two theta2 per theta3)"),
            Macro("PARLOCO_LEG_GENERAL_3R_COPLANAR", "2",
                  "formulation: axes 1 and 2 parallel, or meeting away from the leg (a "
                  "quadratic, two theta2 per theta3)"),
            Macro("PARLOCO_LEG_GENERAL_3R_MODEL_TAG", "19680301.5",
                  "value of the model's last entry once parloco_leg_general_3r_model_init has "
                  "run (Pieper's thesis, 1968)", integer=False),
            Macro("PARLOCO_LEG_GENERAL_3R_DEGENERATE_TOL", "1e-9",
                  "relative tolerance of a degenerate leg (BAD_INPUT): a home foot within this "
                  "times the leg scale of axis 3, |det J| within this times scale^3 at every "
                  "sample configuration", integer=False),
            Macro("PARLOCO_LEG_GENERAL_3R_SPECIAL_TOL", "1e-6",
                  "the intersecting formulation is used when a <= this times the leg scale, the "
                  "coplanar one when |w1_y| <= this; axes 1 and 2 (or 2 and 3) within this "
                  "angle [rad] and distance (times the scale) are coincident (BAD_INPUT)",
                  integer=False),
            Macro("PARLOCO_LEG_GENERAL_3R_ACCEPT_TOL", "1e-9",
                  "a refined branch is returned when |foot(theta) - target| <= this times the "
                  "leg scale", integer=False),
            Macro("PARLOCO_LEG_GENERAL_3R_AXIS_TOL", "1e-7",
                  "a target within this times the leg scale of axis 1, or a branch's joint-3 "
                  "point within it of axis 2, is singular: theta1 (theta2) is undetermined (about "
                  "sqrt(eps): double roots are that accurate)", integer=False),
        ),
        api_template="leg_general_3r_api.h.jinja",
        source_template="leg_general_3r_runtime.c.jinja",
        extra={
            "model_size": size,
            "index": {name: model_index(name) for name, _, _ in MODEL_FIELDS},
            "offsets": offset_table(),
            "samples": sample_table(),
            "derivation": "derive/legs/general_3r.py",
            "includes": ["parloco_roots.h"],
        },
    )
