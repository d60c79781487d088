"""STriDER forward displacement (thesis Sec. 2.3) and the 16th-order polynomial of 2-2-2 sensing.

The body is placed at the origin (Sec. 2.3.2); each leg's foot then lies on a locus fixed by
its sensed joints (Sec. 2.3.3-2.3.5):

- one unsensed joint: a circle P(theta) = Q + A cos(theta) + B sin(theta), A = r u, B = r v,
  whose parameter is the unsensed joint angle itself (DH offset included; docs/conventions.md);
- theta2, theta3 unsensed: a sphere about the flexure joint (Fig. 2.3);
- theta2, theta4 unsensed: a spindle torus about the rotator axis, major radius L3 |cos theta3|
  (Figs. 2.4-2.5; the thesis's "horn torus");
- theta3, theta4 unsensed: a planar ring in the leg's plane (Fig. 2.6).

2-2-2 sensing (Eqs. 2.12-2.17): three loop equations, biquadratic in the half-angle tangents
t_i = tan(theta_i / 2). The resultant in t3 of E2(t2, t3) and E3(t3, t1) is a 2x2-minor
formula (R(t1, t2), degree 4 in each); the 6x6 Sylvester determinant of E1(t1, t2) (degree 2
in t2) and R (degree 4 in t2) is the 16th-order polynomial in t1. Its 17 coefficients are
*not* expanded symbolically (about 1.9 million terms, 24 M operations, measured by the issue's
author): the generated C runs a polynomial program (derive/kinematics/elimination.py) with
fixed-size convolutions, p2^4 R(a) R(b) over the roots a, b of E1 in t2 by Newton's identities
(exactly the determinant; its 22-term expansion grouped by R's coefficients took 1.5x the flops).

Why this module's C (generated/parloco_strider_fk.c) stays now that parloco_gen.strider's
forward displacement, fk_polynomial and fault detection run on the general solver
(generated/parloco_stance.c on STriDER's Robot, whose R-perp-R-par-R hook of
templates/_stance_loci.jinja intersects the same sphere, torus and ring): it is the thesis's
own formulation on the leg model of Table 1.2 (the loci above in the geometry symbols, each
point recovered by STriDER's inverse displacement, Eqs. 2.1-2.8), which the general solver
(loci from the product-of-exponentials model, legs completed by a rotation about an axis) does
not share a line of code with past the shared solver. parloco_gen calls none of it at runtime;
it is the independent reference the general solver is measured against:
tests/test_strider_one_implementation.py (every sensing mask, the same statuses, totals,
solutions and order), the C-level tests (tests/test_strider_fk.py's warm start,
tests/c/test_c_core.c, the fuzz and cross-compiled vectors), docs/example_embed.c and
bench/bench_stance_fk.py's reference row. Its shared closed forms (the loop equations, the
degree-16 program, the base circle, the pose from the feet, the torus polynomial) are those of
generated/parloco_fk_elimination.c and parloco_stance.c.
"""
from __future__ import annotations

import sympy as sp

from derive.codegen.spec import Arg, CModule, FunctionSpec, Macro, Output
from derive.kinematics.elimination import (
    determinant_program,
    half_angle_polynomial,
    quadratic_resultant,
    quadratic_resultant_program,
    sylvester_matrix,
)
from derive.robots import strider as leg

JOINT_NAMES = ("theta2", "theta3", "theta4")


def _vector(name: str) -> tuple[sp.Symbol, ...]:
    return sp.symbols(f"{name}_0:3", real=True)


def _dot(a, b):
    return sum(x * y for x, y in zip(a, b))


def _cross(a, b):
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


# ---------------------------------------------------------------------------------------
# Foot loci (body at the origin)
# ---------------------------------------------------------------------------------------

def foot_circle(unsensed: int):
    """(Q, A, B) with foot = Q + A cos(theta_k) + B sin(theta_k), theta_k the unsensed joint.

    The foot is affine in (cos, sin) of any one revolute joint, so Q, A, B follow from the foot
    at theta_k = 0, pi and pi/2 exactly (Eqs. 2.14-2.15's circle C_i).
    """
    foot = leg.foot_in_body()
    theta = leg.JOINTS[unsensed]
    at_0, at_pi, at_half = (foot.subs(theta, v) for v in (0, sp.pi, sp.pi / 2))
    centre = (at_0 + at_pi) / 2
    return tuple(centre), tuple((at_0 - at_pi) / 2), tuple(at_half - centre)


def sphere_locus():
    """theta2, theta3 unsensed: centre (the flexure joint, frame {2i}'s origin) and radius^2."""
    centre = leg.leg_frames_in_body()[2][:3, 3]
    radius_sq = leg.L3**2 + leg.L4**2 + 2 * leg.L3 * leg.L4 * sp.cos(leg.theta4)
    return tuple(centre), radius_sq


def torus_locus():
    """theta2, theta4 unsensed: axis point O (frame {1i}'s origin), unit axis n (z_1), the
    axial offset z0 = L2 + L3 sin(theta3) of the tube's centre circle, and its radius^2
    (L3 cos(theta3))^2. Points X: (|X-O|^2 - 2 z z0 + z0^2 + R^2 - L4^2)^2 = 4 R^2 (|X-O|^2 - z^2),
    z = n.(X - O)."""
    frame1 = leg.leg_frames_in_body()[1]
    origin, axis = frame1[:3, 3], frame1[:3, 2]
    z0 = leg.L2 + leg.L3 * sp.sin(leg.theta3)
    return tuple(origin), tuple(axis), z0, (leg.L3 * sp.cos(leg.theta3)) ** 2


def ring_locus():
    """theta3, theta4 unsensed: the leg's plane (through frame {2i}'s origin, normal z_2) and
    the ring's radii^2 (L3 - L4)^2 and (L3 + L4)^2 about the flexure joint."""
    frame2 = leg.leg_frames_in_body()[2]
    return tuple(frame2[:3, 3]), tuple(frame2[:3, 2]), (leg.L3 - leg.L4) ** 2, (leg.L3 + leg.L4) ** 2


def torus_polynomial(expanded: bool = False):
    """Degree-8 polynomial in t = tan(phi/2) whose roots put X(phi) = M + a cos + b sin on the
    torus (Sec. 2.3.4, theta2 & theta4 unsensed): inputs M - O, a, b, n, z0, R^2, L4^2.

    The torus equation w^2 - 4 R^2 (|x|^2 - z^2) = 0, w = |x|^2 - 2 z z0 + z0^2 + R^2 - L4^2,
    times (1 + t^2)^4. Emitted as polynomial arithmetic in t: (1 + t^2) x = X0 + X1 t + X2 t^2
    with X0 = M + a, X1 = 2 b, X2 = M - a, so (1 + t^2)^2 |x|^2 = |X|^2 and (1 + t^2) z = n.X;
    about 200 operations and a small stack frame. The fully expanded half-angle form
    (``expanded=True``, the same polynomial: tests/test_reliability.py checks it exactly) was
    592 temporaries, which clang -O2 spilled into an 8.5 KB stack frame.
    """
    m, a, b, n = _vector("m"), _vector("a"), _vector("b"), _vector("n")
    z0, r_sq, l4_sq = sp.symbols("z0 R_sq L4_sq", real=True)
    inputs = (m, a, b, n, z0, r_sq, l4_sq)
    if expanded:
        c, s, t = sp.symbols("c s t", real=True)
        x = [m[k] + a[k] * c + b[k] * s for k in range(3)]
        z = _dot(n, x)
        distance_sq = _dot(x, x)
        w = distance_sq - 2 * z * z0 + z0**2 + r_sq - l4_sq
        torus = w**2 - 4 * r_sq * (distance_sq - z**2)
        return inputs, half_angle_polynomial(torus, c, s, t, 4)

    def times(p, q):
        out = [sp.S(0)] * (len(p) + len(q) - 1)
        for i, pi in enumerate(p):
            for j, qj in enumerate(q):
                out[i + j] += pi * qj
        return out

    def plus(*polys):
        out = [sp.S(0)] * max(len(p) for p in polys)
        for p in polys:
            for k, pk in enumerate(p):
                out[k] += pk
        return out

    X = [[m[k] + a[k] for k in range(3)], [2 * b[k] for k in range(3)], [m[k] - a[k] for k in range(3)]]
    squared = [sum((_dot(X[i], X[k - i]) for i in range(3) if 0 <= k - i <= 2), sp.S(0))
               for k in range(5)]  # |X|^2, degree 4
    axial = [_dot(n, X[k]) for k in range(3)]  # n.X, degree 2
    one_plus_t_sq = [sp.S(1), sp.S(0), sp.S(1)]
    w = plus(squared, [-2 * z0 * e for e in times(axial, one_plus_t_sq)],
             [(z0**2 + r_sq - l4_sq) * e for e in times(one_plus_t_sq, one_plus_t_sq)])
    radial = plus(squared, [-e for e in times(axial, axial)])  # (|x|^2 - z^2) (1 + t^2)^2
    torus = plus(times(w, w), [-4 * r_sq * e for e in times(radial, times(one_plus_t_sq, one_plus_t_sq))])
    return inputs, torus


# ---------------------------------------------------------------------------------------
# 2-2-2: Eqs. 2.16-2.17 and the elimination
# ---------------------------------------------------------------------------------------

def loop_q(circle_i, circle_j, d):
    """Eq. 2.16.1-9 with r u = A, r v = B: the loop P_i -> P_j of length d."""
    q_i, a_i, b_i = circle_i
    q_j, a_j, b_j = circle_j
    dq = [q_j[k] - q_i[k] for k in range(3)]
    r_i_sq = (_dot(a_i, a_i) + _dot(b_i, b_i)) / 2
    r_j_sq = (_dot(a_j, a_j) + _dot(b_j, b_j)) / 2
    return (
        2 * _dot(a_i, a_j), 2 * _dot(a_i, b_j), 2 * _dot(b_i, a_j), 2 * _dot(b_i, b_j),
        2 * _dot(dq, a_i), 2 * _dot(dq, b_i), -2 * _dot(dq, a_j), -2 * _dot(dq, b_j),
        d**2 - r_i_sq - r_j_sq - _dot(dq, dq),
    )


def loop_a_from_q(q):
    """Eq. 2.17: a_jk (j: power of t_i, k: power of t_j), derived by the half-angle substitution
    of Eq. 2.16 (tests compare with the printed Eqs. 2.17.1-9). Returns a[3*j + k]."""
    ci, si, cj, sj, ti, tj = sp.symbols("ci si cj sj ti tj", real=True)
    e = (q[0] * ci * cj + q[1] * ci * sj + q[2] * si * cj + q[3] * si * sj + q[4] * ci + q[5] * si
         + q[6] * cj + q[7] * sj + q[8])
    substituted = sp.expand(e.subs({ci: 1 - ti**2, si: 2 * ti}).subs({cj: 1 - tj**2, sj: 2 * tj})
                            + (q[4] * (1 - ti**2) + q[5] * 2 * ti) * tj**2
                            + (q[6] * (1 - tj**2) + q[7] * 2 * tj) * ti**2
                            + q[8] * (ti**2 + tj**2 + ti**2 * tj**2))
    poly = sp.Poly(substituted, ti, tj)
    return tuple(poly.coeff_monomial(ti**j * tj**k) for j in range(3) for k in range(3))


def resultant_grid(a2, a3):
    """R(t1, t2) = Res_{t3}(E2(t2, t3), E3(t3, t1)) as r[5*n + m], coefficient of t1^n t2^m.

    E2 = sum a2[3j+k] t2^j t3^k (loop 2 -> 3), E3 = sum a3[3j+k] t3^j t1^k (loop 3 -> 1).
    Left factored as quadratic_resultant's 2x2 minors, M1^2 - M2 M3 with each minor
    alpha_k beta_j - alpha_j beta_k a 3x3 grid in (t1, t2) of two-term differences: the
    grid's 25 coefficients as convolutions of the minors' (CSE keeps each minor once), about a
    third of the operations of the expanded coefficients (tests compare with the expansion).
    """
    def minor(k, j):  # alpha_k beta_j - alpha_j beta_k, [n][m]: t1^n t2^m
        return [[a2[3 * m + k] * a3[3 * j + n] - a2[3 * m + j] * a3[3 * k + n] for m in range(3)]
                for n in range(3)]

    m1, m2, m3 = minor(2, 0), minor(2, 1), minor(1, 0)
    grid = [[sp.S(0)] * 5 for _ in range(5)]
    for n1 in range(3):
        for m1_ in range(3):
            for n2 in range(3):
                for m2_ in range(3):
                    grid[n1 + n2][m1_ + m2_] += m1[n1][m1_] * m1[n2][m2_] - m2[n1][m1_] * m3[n2][m2_]
    return tuple(grid[n][m] for n in range(5) for m in range(5))


def resultant_grid_expanded(a2, a3):
    """resultant_grid expanded from quadratic_resultant (the reference the factored form is tested
    against)."""
    t1, t2 = sp.symbols("t1 t2", real=True)
    alpha = tuple(sum(a2[3 * j + k] * t2**j for j in range(3)) for k in range(3))
    beta = tuple(sum(a3[3 * j + k] * t1**k for k in range(3)) for j in range(3))
    poly = sp.Poly(sp.expand(quadratic_resultant(alpha, beta)), t1, t2)
    return tuple(poly.coeff_monomial(t1**n * t2**m) for n in range(5) for m in range(5))


def sylvester_determinant():
    """det of the Sylvester matrix of p (degree 2) and r (degree 4), in p0..p2, r0..r4."""
    p = sp.symbols("p0:3", real=True)
    r = sp.symbols("r0:5", real=True)
    return p, r, sp.expand(sylvester_matrix(p, r).det(method="berkowitz"))


def degree16_program():
    """The program the generated C runs: Res_{t2}(E1, R) from the roots of E1 (quadratic in t2)
    and Newton's identities, exactly the Sylvester determinant (tests) in about half the
    operations of its expansion."""
    p = sp.symbols("p0:3", real=True)
    r = sp.symbols("r0:5", real=True)
    return quadratic_resultant_program(p, 2, r, 4, prefix="poly")


def degree16_determinant_program():
    """The same determinant grouped by its expansion's r-monomials (determinant_program): the
    former program, kept as the tests' second reference."""
    p, r, det = sylvester_determinant()
    return determinant_program(p, 2, r, 4, det, prefix="poly")


# ---------------------------------------------------------------------------------------
# Body pose from the feet (Eqs. 2.9.2-2.11.2)
# ---------------------------------------------------------------------------------------

def pose_from_feet():
    """o_T_b = (H_B^o)^{-1} with H_B^o = [u_x u_y u_z P_c] built from the feet in the body
    frame; also |P_1 - P_c| and |u_x x (P_2 - P_c)| (degenerate base when ~0)."""
    feet = [_vector(f"p{i}") for i in range(3)]
    centroid = [sum(f[k] for f in feet) / 3 for k in range(3)]
    to_1 = [feet[0][k] - centroid[k] for k in range(3)]
    to_2 = [feet[1][k] - centroid[k] for k in range(3)]
    norm_1 = sp.sqrt(_dot(to_1, to_1))
    u_x = [v / norm_1 for v in to_1]
    normal = _cross(u_x, to_2)
    norm_z = sp.sqrt(_dot(normal, normal))
    u_z = [v / norm_z for v in normal]
    u_y = _cross(u_z, u_x)
    rotation = sp.Matrix([u_x, u_y, u_z])  # rows: [u_x u_y u_z]^T
    position = -rotation * sp.Matrix(centroid)
    pose = sp.eye(4)
    pose[:3, :3] = rotation
    pose[:3, 3] = position
    return feet, tuple(pose.reshape(16, 1)), (norm_1, norm_z)


# ---------------------------------------------------------------------------------------
# Specs
# ---------------------------------------------------------------------------------------

def _leg_model_arg() -> Arg:
    return Arg.array_arg("leg_model", leg.LEG_MODEL, leg.LEG_MODEL_DOC)


def _model(exprs):
    return tuple(leg.in_model_terms(e) for e in exprs)


def spec_circle(unsensed: int) -> FunctionSpec:
    sensed = tuple(j for k, j in enumerate(leg.JOINTS) if k != unsensed)
    centre, a, b = foot_circle(unsensed)
    names = ", ".join(JOINT_NAMES[k] for k in range(3) if k != unsensed)
    return FunctionSpec(
        name=f"strider_fk_circle_{JOINT_NAMES[unsensed]}",
        brief=f"Foot circle of a leg whose {JOINT_NAMES[unsensed]} is unsensed (body at the origin).",
        equation="Eqs. 2.14-2.15 (circle C_i, parameter = the unsensed joint angle)",
        inputs=(_leg_model_arg(), Arg.array_arg("sensed", sensed, f"the sensed ({names}) [rad]")),
        outputs=(Output("circle", "(Q, A, B): centre and r u, r v in the body frame [m]",
                        _model(centre + a + b)),),
        static=True,
    )


def spec_foot_from_trig() -> FunctionSpec:
    """The foot in the body frame with (cos, sin) of each joint as inputs: a candidate solution
    shares its sensed joints with the readings, so their sin/cos are computed once per solve."""
    trig = sp.symbols("cos_theta2 sin_theta2 cos_theta3 sin_theta3 cos_theta4 sin_theta4", real=True)
    substitution = {}
    for k, theta in enumerate(leg.JOINTS):
        substitution[sp.cos(theta)] = trig[2 * k]
        substitution[sp.sin(theta)] = trig[2 * k + 1]
    foot = leg.foot_in_body().subs(substitution)
    return FunctionSpec(
        name="strider_fk_foot_from_trig",
        brief="Foot position of one leg in the body frame from the cos and sin of its joints.",
        equation="Table 1.2 chain (as parloco_strider_leg_foot_in_body), trigonometry as inputs",
        inputs=(_leg_model_arg(),
                Arg.array_arg("joint_trig", trig, "cos, sin of theta2, theta3, theta4")),
        outputs=(Output("b_p_foot", "foot P_i in the body frame [m]", _model(tuple(foot))),),
        static=True,
    )


def spec_sphere() -> FunctionSpec:
    centre, radius_sq = sphere_locus()
    return FunctionSpec(
        name="strider_fk_sphere",
        brief="Foot sphere of a leg whose theta2 and theta3 are unsensed.",
        equation="Sec. 2.3.4, Fig. 2.3 (sphere S_3 about the intersection of z_1 and z_2)",
        inputs=(_leg_model_arg(), Arg.scalar_arg(leg.theta4, "the sensed knee angle [rad]")),
        outputs=(Output("sphere", "(centre, radius^2) in the body frame [m, m^2]",
                        _model(centre + (radius_sq,))),),
        static=True,
    )


def spec_torus() -> FunctionSpec:
    origin, axis, z0, r_sq = torus_locus()
    return FunctionSpec(
        name="strider_fk_torus",
        brief="Foot torus of a leg whose theta2 and theta4 are unsensed.",
        equation="Sec. 2.3.4, Figs. 2.4-2.5 (spindle torus T_3; major radius L3 |cos theta3|)",
        inputs=(_leg_model_arg(), Arg.scalar_arg(leg.theta3, "the sensed flexure angle [rad]")),
        outputs=(Output("torus", "(O, n, z0, R^2, L4^2) in the body frame",
                        _model(origin + axis + (z0, r_sq, leg.L4**2))),),
        static=True,
    )


def spec_ring() -> FunctionSpec:
    point, normal, inner_sq, outer_sq = ring_locus()
    return FunctionSpec(
        name="strider_fk_ring",
        brief="Foot ring of a leg whose theta3 and theta4 are unsensed.",
        equation="Sec. 2.3.4, Fig. 2.6 (planar circular ring CR_3)",
        inputs=(_leg_model_arg(), Arg.scalar_arg(leg.theta2, "the sensed rotator angle [rad]")),
        outputs=(Output("ring", "(centre, plane normal, inner radius^2, outer radius^2)",
                        _model(point + normal + (inner_sq, outer_sq))),),
        static=True,
    )


def spec_torus_polynomial() -> FunctionSpec:
    (m, a, b, n, z0, r_sq, l4_sq), coefficients = torus_polynomial()
    return FunctionSpec(
        name="strider_fk_torus_polynomial",
        brief="Degree-8 polynomial in tan(phi/2) for the circle M + a cos(phi) + b sin(phi) on a torus.",
        equation="Sec. 2.3.4 (torus T_3 and circle C_{1,2}), half-angle substitution",
        inputs=(Arg.array_arg("m", m, "circle centre minus the torus axis point O [m]"),
                Arg.array_arg("a", a, "circle axis r e1 [m]"), Arg.array_arg("b", b, "circle axis r e2 [m]"),
                Arg.array_arg("n", n, "unit torus axis"), Arg.scalar_arg(z0, "axial offset [m]"),
                Arg.scalar_arg(r_sq, "major radius^2 [m^2]"), Arg.scalar_arg(l4_sq, "tube radius^2 [m^2]")),
        outputs=(Output("coefficients", "ascending coefficients of t^0..t^8", tuple(coefficients)),),
        static=True,
    )


def _circle_arg(name="circle"):
    q, a, b = _vector("cq"), _vector("ca"), _vector("cb")
    return (q, a, b), Arg.array_arg(name, q + a + b, "(Q, A, B): X(phi) = Q + A cos(phi) + B sin(phi) [m]")


def spec_circle_sphere() -> FunctionSpec:
    """|X(phi) - C|^2 - rho^2 = alpha cos + beta sin + gamma (A, B orthogonal, equal length)."""
    (q, a, b), circle = _circle_arg()
    centre = _vector("centre")
    radius_sq = sp.Symbol("radius_sq", positive=True)
    dq = [q[k] - centre[k] for k in range(3)]
    return FunctionSpec(
        name="strider_fk_circle_sphere",
        brief="A circle against a sphere: the linear trigonometric equation of their intersection.",
        equation="Sec. 2.3.3-2.3.4 (circle C_3 and the sphere about a known foot; sphere S_3)",
        inputs=(circle, Arg.array_arg("centre", centre, "sphere centre [m]"),
                Arg.scalar_arg(radius_sq, "sphere radius^2 [m^2]")),
        outputs=(Output("trig", "(alpha, beta, gamma)",
                        (2 * _dot(dq, a), 2 * _dot(dq, b),
                         _dot(dq, dq) + (_dot(a, a) + _dot(b, b)) / 2 - radius_sq)),),
        static=True,
    )


def spec_circle_plane() -> FunctionSpec:
    (q, a, b), circle = _circle_arg()
    point, normal = _vector("point"), _vector("normal")
    dq = [q[k] - point[k] for k in range(3)]
    return FunctionSpec(
        name="strider_fk_circle_plane",
        brief="A circle against a plane: N.(X(phi) - C) = alpha cos + beta sin + gamma.",
        equation="Sec. 2.3.4 (circle C_{1,2} and the plane of the ring CR_3)",
        inputs=(circle, Arg.array_arg("point", point, "a point of the plane [m]"),
                Arg.array_arg("normal", normal, "plane normal")),
        outputs=(Output("trig", "(alpha, beta, gamma)",
                        (_dot(normal, a), _dot(normal, b), _dot(normal, dq))),),
        static=True,
    )


def spec_base_circle() -> FunctionSpec:
    """C_{i,j}: points at d_ik from P_i and d_jk from P_j (Sec. 2.3.3, Fig. 2.2)."""
    p_i, p_j = _vector("pi"), _vector("pj")
    d_ik, d_jk = sp.symbols("d_ik d_jk", positive=True)
    axis = [p_j[k] - p_i[k] for k in range(3)]
    length_sq = _dot(axis, axis)
    along = (d_ik**2 - d_jk**2 + length_sq) / (2 * length_sq)  # fraction of P_i -> P_j
    centre = [p_i[k] + along * axis[k] for k in range(3)]
    radius_sq = d_ik**2 - along**2 * length_sq
    return FunctionSpec(
        name="strider_fk_base_circle",
        brief="The circle C_{i,j} on which the third foot lies when P_i, P_j and the base are known.",
        equation="Sec. 2.3.3, Fig. 2.2 (circle C_{1,2} about the line P_1 P_2, radius M P_3)",
        inputs=(Arg.array_arg("p_i", p_i, "foot P_i [m]"), Arg.array_arg("p_j", p_j, "foot P_j [m]"),
                Arg.scalar_arg(d_ik, "base side |P_i P_k| [m]"), Arg.scalar_arg(d_jk, "base side |P_j P_k| [m]")),
        outputs=(Output("base_circle", "(centre M, axis P_j - P_i, radius^2, |P_j - P_i|^2)",
                        tuple(centre) + tuple(axis) + (radius_sq, length_sq)),),
        static=True,
    )


def spec_loop_coefficients() -> FunctionSpec:
    circle_i = (_vector("qi"), _vector("ai"), _vector("bi"))
    circle_j = (_vector("qj"), _vector("aj"), _vector("bj"))
    d = sp.Symbol("d", positive=True)
    q = loop_q(circle_i, circle_j, d)
    qs = sp.symbols("q1:10", real=True)
    a = [expr.subs(dict(zip(qs, q))) for expr in loop_a_from_q(qs)]
    return FunctionSpec(
        name="strider_fk_loop_coefficients",
        brief="Eqs. 2.16-2.17 for the loop P_i -> P_j: the q's and the a_jk of the biquadratic.",
        equation="Eqs. 2.16.1-2.16.9 and 2.17.1-2.17.9",
        inputs=(Arg.array_arg("circle_i", sum(circle_i, ()), "(Q, A, B) of leg i [m]"),
                Arg.array_arg("circle_j", sum(circle_j, ()), "(Q, A, B) of leg j [m]"),
                Arg.scalar_arg(d, "base side d_ij [m]")),
        outputs=(Output("q", "q1..q9 of Eq. 2.16", q),
                 Output("a", "a[3*j + k] multiplies t_i^j t_j^k (Eq. 2.17)", tuple(a))),
        static=True,
    )


def spec_resultant() -> FunctionSpec:
    a2 = sp.symbols("a2_0:9", real=True)
    a3 = sp.symbols("a3_0:9", real=True)
    return FunctionSpec(
        name="strider_fk_resultant",
        brief="R(t1, t2) = Res_{t3}(E2, E3) from 2x2 minors, degree 4 in t1 and in t2.",
        equation="Eq. 2.17 and Sylvester's dialytic elimination [7], first step",
        inputs=(Arg.array_arg("a2", a2, "a_jk of loop 2 -> 3 (t2^j t3^k)"),
                Arg.array_arg("a3", a3, "a_jk of loop 3 -> 1 (t3^j t1^k)")),
        outputs=(Output("r", "r[5*n + m] multiplies t1^n t2^m", resultant_grid(a2, a3)),),
        static=True,
    )


def spec_pose_from_feet() -> FunctionSpec:
    feet, pose, norms = pose_from_feet()
    return FunctionSpec(
        name="parloco_strider_pose_from_feet",
        brief="Body pose in the base frame from the three feet in the body frame.",
        equation="Eqs. 2.9.2, 2.10, 2.11.1-2.11.2",
        details=(
            "The global frame has its origin at the feet's centroid, X toward P1 and Z = "
            "u_x x (P2 - Pc) normalised (feet counter-clockwise seen from above). degeneracy "
            "= (|P1 - Pc|, |u_x x (P2 - Pc)|): the base is degenerate when either is ~0."
        ),
        inputs=(Arg.array_arg("b_p_feet", sum(feet, ()), "feet P1, P2, P3 in the body frame [m]"),),
        outputs=(Output("o_T_b", "4x4 row-major body pose in the base frame", pose),
                 Output("degeneracy", "(|P1 - Pc|, |u_x x (P2 - Pc)|) [m]", norms)),
    )


def module() -> CModule:
    program = degree16_program()
    return CModule(
        name="strider_fk",
        brief="STriDER forward displacement for every sensing case (Sec. 2.3) in the thesis's form: the "
              "reference of the general solver (parloco_stance.h), which parloco_gen.strider calls.",
        functions=(
            spec_circle(0), spec_circle(1), spec_circle(2), spec_foot_from_trig(),
            spec_sphere(), spec_torus(), spec_ring(), spec_torus_polynomial(),
            spec_circle_sphere(), spec_circle_plane(), spec_pose_from_feet(),
        ),
        macros=(
            Macro("PARLOCO_STRIDER_MAX_FK_SOLUTIONS", "16",
                  "capacity of the solution arrays: 16 for 2-2-2 (and for 3-2-1 with a torus)"),
            Macro("PARLOCO_STRIDER_FK_POLY_FLOPS", str(program.flops()),
                  "floating-point operations of the degree-16 coefficient program"),
            Macro("PARLOCO_STRIDER_MAX_READING", "1e6",
                  "largest accepted |sensed joint angle| [rad]: beyond it the wrap into (-pi, pi] "
                  "(fmod by a rounded 2 pi) no longer matches the angle that sin and cos see",
                  integer=False),
        ),
        api_template="strider_fk_api.h.jinja",
        source_template="strider_fk_runtime.c.jinja",
        extra={"poly_program": program, "model_size": leg.module().value("PARLOCO_STRIDER_MODEL_SIZE"),
               "header_includes": ["parloco_strider.h"], "includes": ["parloco_roots.h", "parloco_fk_elimination.h"]},
    )
