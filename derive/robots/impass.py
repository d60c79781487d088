"""IMPASS (thesis Ch. 9): forward kinematics with the spherical tail, the virtual serial
models, and the closed-form (reduced) inverse kinematics of the "1-1" contact cases.

Conventions (docs/conventions.md; they reproduce Eq. 9.12 and Eq. 9.33):
- Eq. 9.3's matrix exactly as printed, M(theta) = [[1,0,0],[0,c,s],[0,-s,c]] (= R_x(-theta));
- p1 = [+l_a/2, 0, -d1] (P1 on the +x_b wheel), p2 = [-l_a/2, 0, -d2];
- skew contact: P2 = M(theta - pi/3) p2 (Eq. 9.2*; the printed theta + pi/3 is off);
- ground frame: origin P2, x0 = (P1 - P2)/|P1 - P2|, z0 = x0 x (P2 - P3)/|.| (Eqs. 9.6-9.7);
- the physical tangent point is the one with the sphere centre above the ground (C_G,z = +R).

Virtual serial models (Sec. 9.4.1), H_O^B = R_x(Theta1) H'(...):
- "1-1: parallel": R_x(Theta1) T_x(l_d/2) R_y(beta) T_z(D2) R_x(gamma), Eq. 9.13 with the
  erratum R_y(beta) (the text says "about the current y0 axis"), beta = -arctan(dd/l_a),
  l_d = sqrt(l_a^2 + dd^2), dd = d1 - d2 (Eq. 9.4); gamma = theta, D2 = (d1 + d2)/2.
- "1-1: parallel & equal" (dd = 0): R_x(Theta1) T_x(l_a/2) T_z(D2) R_x(gamma), Eq. 9.13**.
- "1-1: skew": R_x(Theta1) T_x(e/2) R_z(alpha_tw) T_z(a) R_x(Theta2) T_z(r) R_x(gamma), the
  Eq. 9.14 missing from the thesis copy (reconstructed in docs/conventions.md), with
  c^2 = d1^2 - d1 d2 + d2^2 = e^2 - l_a^2 (Eq. 9.4*), r = c/sqrt(3), a = c/(2 sqrt(3)),
  alpha_tw = atan2(c, l_a); joints d1 = 2 r sin(pi/3 - Theta2/2), d2 = 2 r cos(pi/6 - Theta2/2),
  theta = gamma + Theta2/2 + pi/6 (the signed, smooth square roots of the notes' d1^2, d2^2).

Geometry is a runtime argument, ``geometry[6] = (l_a, C_a, C_b, C_c, R, L)`` (Table 9.1:
axle length, tail sphere centre in the body frame, its radius, spoke length); the topology's
constant (dd for parallel contact, e = |P1 P2| for skew) is a separate runtime argument.

The reduced inverse kinematics (Eqs. 9.15-9.25, 9.28) is organised around one observation:
H = R_x(Theta1) H', the first row of H does not depend on Theta1, and the position column
(targets h14, h24, h34) and the y_b column (h12, h22, h32) of H' each depend on one virtual
variable only (the "column variable" x: D2 or gamma for parallel contact, Theta2 or
Theta3 = Theta2 + gamma for skew contact). Every target pair is then two closed-form steps
(x, then Theta1; or |column| for x, then Theta1 by a rotation) followed by the tangency
C_c,G = R (Eq. 9.22/9.24) for the remaining variable y, linear in D2 or a cos y + b sin y = c.
The derivation below extracts every coefficient from the symbolic chains; the runtime C
(templates/impass_runtime.c.jinja) only enumerates the branches.
"""
from __future__ import annotations

import sympy as sp

from derive.codegen.spec import Arg, CModule, FunctionSpec, Macro, Output
from derive.kinematics.dh import chain
from derive.kinematics.frames import (
    homogeneous,
    rigid_inverse,
    rot_x,
    rot_x_cs,
    rot_y,
    rot_y_cs,
    rot_z,
    rot_z_cs,
    symbolic_transform,
    translation,
)

# ---------------------------------------------------------------------------------------
# Symbols
# ---------------------------------------------------------------------------------------

l_a = sp.symbols("l_a", positive=True)
C_a, C_b, C_c = sp.symbols("C_a C_b C_c", real=True)
R_tail, L_spoke = sp.symbols("R L", positive=True)
GEOMETRY = (l_a, C_a, C_b, C_c, R_tail, L_spoke)
GEOMETRY_DOC = ("geometry (l_a, C_a, C_b, C_c, R, L): axle length, tail sphere centre in the "
                "body frame, sphere radius, spoke length (Table 9.1) [length]")
CENTER = sp.Matrix([C_a, C_b, C_c])

theta, d1, d2 = sp.symbols("theta d1 d2", real=True)
JOINTS = (theta, d1, d2)
JOINTS_DOC = "actual joints (theta [rad], d1, d2 [length]): wheel phase and contacting spokes"

Theta1, Theta2, Theta3, gamma, D2 = sp.symbols("Theta1 Theta2 Theta3 gamma D2", real=True)
dd = sp.symbols("dd", real=True)       # spoke difference d1 - d2 (Eq. 9.4)
e_dist = sp.symbols("e", positive=True)  # contact distance |P1 P2| (Eq. 9.4*)

# Trigonometry-free stand-ins: cos/sin of the virtual angles as free symbols.
cT1, sT1, cT2, sT2, cT3, sT3, cg, sg = sp.symbols(
    "cT1 sT1 cT2 sT2 cT3 sT3 cg sg", real=True)

SQRT3 = sp.sqrt(3)

# The reduced-IK models: geometry, topology constant and the derived constants of the chain.
l_d, c_beta, s_beta = sp.symbols("l_d c_beta s_beta", real=True)
c_skew, r_skew, a_skew, c_alpha, s_alpha = sp.symbols("c r a c_alpha s_alpha", real=True)
PARALLEL_MODEL = GEOMETRY + (dd, l_d, c_beta, s_beta)
SKEW_MODEL = GEOMETRY + (e_dist, c_skew, r_skew, a_skew, c_alpha, s_alpha)
PARALLEL_MODEL_DOC = ("parallel model (l_a, C_a, C_b, C_c, R, L, dd, l_d, cos beta, sin beta) "
                      "from impass_parallel_model")
SKEW_MODEL_DOC = ("skew model (l_a, C_a, C_b, C_c, R, L, e, c, r, a, cos alpha_tw, "
                  "sin alpha_tw) from impass_skew_model")


def parallel_constants(spoke_difference=dd, axle=l_a):
    """l_d = sqrt(l_a^2 + dd^2) and beta = -arctan(dd/l_a) (Eq. 9.13, sign per the errata)."""
    return sp.sqrt(axle**2 + spoke_difference**2), -sp.atan(spoke_difference / axle)


def skew_constants(contact_distance=e_dist, axle=l_a):
    """c, r, a, alpha_tw of the skew model (Eq. 9.4*, Eq. 9.14 of docs/conventions.md)."""
    c = sp.sqrt(contact_distance**2 - axle**2)
    return c, c / SQRT3, c / (2 * SQRT3), sp.atan2(c, axle)


PARALLEL_MODEL_DEFINITION = (
    *GEOMETRY, dd, parallel_constants()[0],
    sp.cos(parallel_constants()[1]), sp.sin(parallel_constants()[1]))
SKEW_MODEL_DEFINITION = (
    *GEOMETRY, e_dist, *skew_constants()[:3],
    l_a / e_dist, skew_constants()[0] / e_dist)  # cos, sin of atan2(c, l_a), c^2 + l_a^2 = e^2


# ---------------------------------------------------------------------------------------
# Forward kinematics, Eqs. 9.1-9.8
# ---------------------------------------------------------------------------------------

def wheel_rotation(angle: sp.Expr) -> sp.Matrix:
    """Eq. 9.3 exactly as printed: [[1,0,0],[0,c,s],[0,-s,c]] (R_x(-angle) right-handed)."""
    c, s = sp.cos(angle), sp.sin(angle)
    return sp.Matrix([[1, 0, 0, 0], [0, c, s, 0], [0, -s, c, 0], [0, 0, 0, 1]])


def spoke_tips(contact: str, joints=JOINTS, axle=l_a) -> tuple[sp.Matrix, sp.Matrix]:
    """P1, P2 in the body frame: Eq. 9.1, Eq. 9.2 (parallel) or Eq. 9.2* (skew, theta - pi/3)."""
    th, s1, s2 = joints
    p1 = sp.Matrix([axle / 2, 0, -s1, 1])
    p2 = sp.Matrix([-axle / 2, 0, -s2, 1])
    second = th if contact == "parallel" else th - sp.pi / 3
    P1 = wheel_rotation(th) * p1
    P2 = (wheel_rotation(second) * p2).applyfunc(sp.expand_trig)
    return P1[:3, 0], P2[:3, 0]


def tangent_point(P1: sp.Matrix, P2: sp.Matrix, branch: sp.Expr,
                  center=CENTER, radius=R_tail) -> tuple[sp.Matrix, sp.Expr]:
    """Closed-form solution of Eq. 9.5*: the points where the planes through the line P1P2
    touch the tail sphere.

    With u = P1 - P2, q = C - P2, w = q - (q.u/u.u) u (the perpendicular from the line to C,
    |w| = delta) and v = u x w / |u| (|v| = delta), the tangent planes have unit normals
    n = (R w - branch sqrt(delta^2 - R^2) v) / delta^2 and touch at P3 = C - R n.
    branch = +1 is the physical point (the sphere centre above the ground frame of Eq. 9.6),
    branch = -1 the other one. Returns (P3, delta^2 - R^2); real only when delta > R.
    """
    u = P1 - P2
    q = center - P2
    uu = u.dot(u)
    w = q - (q.dot(u) / uu) * u
    delta2 = w.dot(w)
    v = u.cross(w) / sp.sqrt(uu)
    discriminant = delta2 - radius**2
    n = (radius * w - branch * sp.sqrt(discriminant) * v) / delta2
    return center - radius * n, discriminant


def ground_frame(P1: sp.Matrix, P2: sp.Matrix, P3: sp.Matrix) -> sp.Matrix:
    """H_B^O of Eqs. 9.6-9.7: x0 = (P1-P2)/|.|, z0 = x0 x (P2-P3)/|.|, y0 = z0 x x0, origin P2."""
    x0 = (P1 - P2) / sp.sqrt((P1 - P2).dot(P1 - P2))
    cross = x0.cross(P2 - P3)
    z0 = cross / sp.sqrt(cross.dot(cross))
    y0 = z0.cross(x0)
    return homogeneous(sp.Matrix.hstack(x0, y0, z0), P2)


def body_pose_from_contacts(P1, P2, P3) -> sp.Matrix:
    """H_O^B = (H_B^O)^-1 (Eq. 9.8): the body pose in the ground frame."""
    return rigid_inverse(ground_frame(P1, P2, P3))


def tail_in_ground(pose: sp.Matrix, center=CENTER) -> sp.Matrix:
    """[C_a,G, C_b,G, C_c,G] = H_O^B [C; 1] (Eq. 9.17)."""
    return (pose * sp.Matrix([*center, 1]))[:3, 0]


def tail_contact_in_body(pose: sp.Matrix, center=CENTER) -> sp.Matrix:
    """The tangent point in the body frame: the foot of the sphere centre on the ground plane
    (Eqs. 9.19-9.21), C - C_c,G * z0 with z0 = (h31, h32, h33) the ground normal in {b}."""
    height = tail_in_ground(pose, center)[2]
    return center - height * pose[2, :3].T


# ---------------------------------------------------------------------------------------
# Virtual serial models, Eqs. 9.13*, 9.13**, 9.14
# ---------------------------------------------------------------------------------------

def virtual_pose_parallel(Th1=Theta1, Dist=D2, gam=gamma, spoke_difference=dd) -> sp.Matrix:
    """Eq. 9.13* : R_x(Theta1) T_x(l_d/2) R_y(beta) T_z(D2) R_x(gamma)."""
    ld, beta = parallel_constants(spoke_difference)
    return chain(rot_x(Th1), translation(x=ld / 2), rot_y(beta), translation(z=Dist), rot_x(gam))


def virtual_pose_parallel_equal(Th1=Theta1, Dist=D2, gam=gamma) -> sp.Matrix:
    """Eq. 9.13** (dd = 0): R_x(Theta1) T_x(l_a/2) T_z(D2) R_x(gamma)."""
    return chain(rot_x(Th1), translation(x=l_a / 2), translation(z=Dist), rot_x(gam))


def virtual_pose_skew(Th1=Theta1, Th2=Theta2, gam=gamma, contact_distance=e_dist) -> sp.Matrix:
    """Eq. 9.14 (reconstructed): R_x(Theta1) T_x(e/2) R_z(alpha_tw) T_z(a) R_x(Theta2) T_z(r) R_x(gamma)."""
    c, r, a, alpha = skew_constants(contact_distance)
    return chain(rot_x(Th1), translation(x=contact_distance / 2), rot_z(alpha), translation(z=a),
                 rot_x(Th2), translation(z=r), rot_x(gam))


def parallel_chain_cs() -> sp.Matrix:
    """H' of Eq. 9.13* in the parallel-model symbols, trigonometry-free."""
    return chain(translation(x=l_d / 2), rot_y_cs(c_beta, s_beta), translation(z=D2),
                 rot_x_cs(cg, sg))


def skew_chain_cs() -> sp.Matrix:
    """H' of Eq. 9.14 in the skew-model symbols, trigonometry-free."""
    return chain(translation(x=e_dist / 2), rot_z_cs(c_alpha, s_alpha), translation(z=a_skew),
                 rot_x_cs(cT2, sT2), translation(z=r_skew), rot_x_cs(cg, sg))


def _reduce_unit(expr: sp.Expr, c: sp.Symbol, s: sp.Symbol) -> sp.Expr:
    """expr with s^2 replaced by 1 - c^2 (c = cos, s = sin of one angle), expanded."""
    expr = sp.expand(expr)
    return sp.expand(expr.subs(s**2, 1 - c**2))


def skew_chain_cs_theta3() -> sp.Matrix:
    """H' of the skew model in (Theta2, Theta3 = Theta2 + gamma): gamma eliminated with
    cos(Theta3 - Theta2), sin(Theta3 - Theta2) and cos^2 + sin^2 = 1 (the form behind
    Eq. 9.37.3, where the y_b column depends on Theta3 only)."""
    difference = {cg: cT3 * cT2 + sT3 * sT2, sg: sT3 * cT2 - cT3 * sT2}
    out = skew_chain_cs().subs(difference, simultaneous=True)
    return out.applyfunc(lambda x: _reduce_unit(x, cT2, sT2))


def actual_from_virtual_parallel(virtual=(Theta1, D2, gamma), spoke_difference=dd):
    """theta = gamma, d1 = D2 + dd/2, d2 = D2 - dd/2 (Eqs. 9.4, 9.13)."""
    _, Dist, gam = virtual
    return gam, Dist + spoke_difference / 2, Dist - spoke_difference / 2


def actual_from_virtual_skew(virtual=(Theta1, Theta2, gamma), r=None):
    """theta = gamma + Theta2/2 + pi/6, d1 = 2r sin(pi/3 - Theta2/2), d2 = 2r cos(pi/6 - Theta2/2)."""
    _, Th2, gam = virtual
    if r is None:
        r = skew_constants()[1]
    return gam + Th2 / 2 + sp.pi / 6, 2 * r * sp.sin(sp.pi / 3 - Th2 / 2), \
        2 * r * sp.cos(sp.pi / 6 - Th2 / 2)


def virtual_from_actual_skew_angles(joints=JOINTS):
    """Theta2 = 2 atan2(sqrt(3)(d2 - d1), d1 + d2), gamma = theta - Theta2/2 - pi/6 (the inverse
    of actual_from_virtual_skew for d1 + d2 >= 0), and c = sqrt(d1^2 - d1 d2 + d2^2)."""
    th, s1, s2 = joints
    half = sp.atan2(SQRT3 * (s2 - s1), s1 + s2)
    return 2 * half, th - half - sp.pi / 6, sp.sqrt(s1**2 - s1 * s2 + s2**2)


def theta1_from_pose(pose: sp.Matrix, rest: sp.Matrix) -> sp.Expr:
    """Theta1 from H = R_x(Theta1) H': R_x(Theta1) = R R'^T, Theta1 = atan2((R R'^T)_32, (R R'^T)_22)."""
    product = pose[:3, :3] * rest[:3, :3].T
    return sp.atan2(product[2, 1], product[1, 1])


def joints_from_pose(contact: str, pose: sp.Matrix, topology) -> tuple[sp.Expr, sp.Expr, sp.Expr]:
    """Eq. 9.26 in signed form: spoke vectors hub -> tip in the body frame.

    P2 is the ground origin and P1 = (l_d or e, 0, 0); the hubs are H1 = H [l_a/2, 0, 0]
    (the P1 side) and H2 = H [-l_a/2, 0, 0]. s_i = R^T (P_i - H_i) = M(.)[0, 0, -d_i]: so
    theta = atan2(-s1_y, -s1_z) (= VectorAngle(y_b, H1 P1) - pi/2 of Eq. 9.26 for
    |theta| <= pi/2), d1 = |s1| and d2 = -(s2_y sin(phi2) + s2_z cos(phi2)) with phi2 = theta
    (parallel) or theta - pi/3 (skew), signed.
    """
    if contact == "parallel":
        distance = parallel_constants(topology)[0]
    else:
        distance = topology
    rotation_t = pose[:3, :3].T
    hub1 = (pose * sp.Matrix([l_a / 2, 0, 0, 1]))[:3, 0]
    hub2 = (pose * sp.Matrix([-l_a / 2, 0, 0, 1]))[:3, 0]
    s1 = rotation_t * (sp.Matrix([distance, 0, 0]) - hub1)
    s2 = rotation_t * (-hub2)
    th = sp.atan2(-s1[1], -s1[2])
    second = th if contact == "parallel" else th - sp.pi / 3
    length1 = sp.sqrt(s1.dot(s1))
    length2 = -(s2[1] * sp.sin(second) + s2[2] * sp.cos(second))
    return th, length1, length2


# ---------------------------------------------------------------------------------------
# Reduced inverse kinematics: the pieces of each closed-form step
# ---------------------------------------------------------------------------------------

COLUMNS = {"position": 3, "direction": 1}


class ReducedCase:
    """One (contact, column) case of the reduced IK: the chain H' and its variables.

    x: the column variable (the column of H' depends on it alone); y: the variable left for
    the tangency C_c,G = R. Each is ("linear", symbol) or ("angle", (cos, sin)).
    """

    def __init__(self, contact: str, column: str):
        self.contact, self.column = contact, column
        self.k = COLUMNS[column]
        if contact == "parallel":
            self.model, self.model_doc = PARALLEL_MODEL, PARALLEL_MODEL_DOC
            self.rest = parallel_chain_cs()
            if column == "position":
                self.x, self.y = ("linear", D2), ("angle", (cg, sg))
            else:
                self.x, self.y = ("angle", (cg, sg)), ("linear", D2)
        else:
            self.model, self.model_doc = SKEW_MODEL, SKEW_MODEL_DOC
            if column == "position":
                self.rest = skew_chain_cs()
                self.x, self.y = ("angle", (cT2, sT2)), ("angle", (cg, sg))
            else:
                self.rest = skew_chain_cs_theta3()
                self.x, self.y = ("angle", (cT3, sT3)), ("angle", (cT2, sT2))
        self.pose = (rot_x_cs(cT1, sT1) * self.rest).applyfunc(sp.expand)

    @property
    def name(self) -> str:
        return f"impass_{self.contact}_{self.column}"

    def x_symbols(self):
        kind, value = self.x
        return (value,) if kind == "linear" else value

    def y_symbols(self):
        kind, value = self.y
        return (value,) if kind == "linear" else value

    def column_vector(self) -> sp.Matrix:
        """Column k of H' (depends on x only)."""
        vector = self.rest[:3, self.k]
        extra = set().union(*(sp.sympify(v).free_symbols for v in vector)) - set(self.model) \
            - set(self.x_symbols())
        if extra:
            raise AssertionError(f"{self.name}: column depends on {extra}")
        return vector

    def first_coefficients(self):
        """v1(x) = h1k: (m, k0, 0) with m x + k0 (linear x) or (a, b, k0) with
        a cos x + b sin x + k0 (angle x)."""
        return _linear_coefficients(self.column_vector()[0], self.x)

    def norm_coefficients(self, rho2: sp.Symbol):
        """v2(x)^2 + v3(x)^2 - rho2 = A z^2 + B z + C0 with z = x (linear) or cos x (angle)."""
        vector = self.column_vector()
        norm = vector[1] ** 2 + vector[2] ** 2 - rho2
        kind, value = self.x
        z = value if kind == "linear" else value[0]
        if kind == "angle":
            norm = _reduce_unit(norm, *value)
        poly = sp.Poly(sp.expand(norm), z)
        if poly.degree() > 2 or (kind == "angle" and value[1] in norm.free_symbols):
            raise AssertionError(f"{self.name}: |column| is not a quadratic in {z}")
        coefficients = [poly.coeff_monomial(z**n) for n in (2, 1, 0)]
        return tuple(sp.simplify(c) for c in coefficients)

    def theta1_coefficients(self):
        """h2k = a2 cos Theta1 + b2 sin Theta1, h3k = a3 cos Theta1 + b3 sin Theta1 (x fixed)."""
        out = []
        for row in (1, 2):
            a, b, k0 = _linear_coefficients(self.pose[row, self.k], ("angle", (cT1, sT1)))
            if k0 != 0:
                raise AssertionError(f"{self.name}: row {row} has a Theta1-free term {k0}")
            out += [a, b]
        return tuple(out)

    def tangency_coefficients(self):
        """C_c,G(y) - R (Eq. 9.22/9.24) as (m, k0 - R, 0) or (a, b, k0 - R)."""
        height = (self.pose * sp.Matrix([*CENTER, 1]))[2]
        if self.contact == "skew" and self.column == "direction":
            height = _reduce_unit(height, cT2, sT2)
        first, second, constant = _linear_coefficients(height, self.y)
        if self.y[0] == "linear":
            return first, second - R_tail, sp.S.Zero
        return first, second, constant - R_tail


def _linear_coefficients(expr: sp.Expr, variable):
    """Coefficients of expr, linear in a linear variable or in (cos, sin) of an angle."""
    expr = sp.expand(expr)
    kind, value = variable
    if kind == "linear":
        m = expr.coeff(value, 1)
        k0 = expr.coeff(value, 0)
        if sp.expand(m * value + k0 - expr) != 0 or value in m.free_symbols:
            raise AssertionError(f"{expr} is not linear in {value}")
        return sp.factor_terms(m), sp.factor_terms(k0), sp.S.Zero
    c, s = value
    a = expr.coeff(c, 1).coeff(s, 0)
    b = expr.coeff(s, 1).coeff(c, 0)
    k0 = expr.coeff(c, 0).coeff(s, 0)
    if sp.expand(a * c + b * s + k0 - expr) != 0 or ({c, s} & (a + b + k0).free_symbols):
        raise AssertionError(f"{expr} is not linear in ({c}, {s})")
    return sp.factor_terms(a), sp.factor_terms(b), sp.factor_terms(k0)


def reduced_cases() -> list[ReducedCase]:
    return [ReducedCase(c, k) for c in ("parallel", "skew") for k in ("position", "direction")]


def solution_outputs(contact: str):
    """From the virtual trig values: virtual joints, actual joints, pose, tail in {O}, tail
    contact in {b}. Trig values: (cT1, sT1, D2, -, cg, sg) or (cT1, sT1, cT2, sT2, cg, sg)."""
    if contact == "parallel":
        rest = parallel_chain_cs()
        q2 = D2
        virtual = (sp.atan2(sT1, cT1), D2, sp.atan2(sg, cg))
        joints = actual_from_virtual_parallel(virtual, dd)
    else:
        rest = skew_chain_cs()
        q2 = sp.atan2(sT2, cT2)
        virtual = (sp.atan2(sT1, cT1), q2, sp.atan2(sg, cg))
        joints = actual_from_virtual_skew(virtual, r_skew)
    pose = rot_x_cs(cT1, sT1) * rest
    return virtual, joints, pose, tail_in_ground(pose), tail_contact_in_body(pose)


# ---------------------------------------------------------------------------------------
# Function specs
# ---------------------------------------------------------------------------------------

def _flatten(matrix: sp.Matrix) -> tuple[sp.Expr, ...]:
    return tuple(matrix.reshape(matrix.rows * matrix.cols, 1))


def _geometry_arg() -> Arg:
    return Arg.array_arg("geometry", GEOMETRY, GEOMETRY_DOC)


def _joints_arg() -> Arg:
    return Arg.array_arg("joints", JOINTS, JOINTS_DOC)


POSE_DOC = "o_T_b = H_O^B, the body pose in the ground frame, 4x4 row-major"
VIRTUAL_PARALLEL_DOC = "virtual joints (Theta1 [rad], D2 [length], gamma [rad])"
VIRTUAL_SKEW_DOC = "virtual joints (Theta1, Theta2, gamma) [rad]"
TIP_SYMBOLS = sp.symbols("P1x P1y P1z P2x P2y P2z", real=True)


def spec_tips(contact: str) -> FunctionSpec:
    P1, P2 = spoke_tips(contact)
    _, discriminant = tangent_point(sp.Matrix(TIP_SYMBOLS[:3]), sp.Matrix(TIP_SYMBOLS[3:]), 1)
    discriminant = discriminant.subs(dict(zip(TIP_SYMBOLS, [*P1, *P2])), simultaneous=True)
    u = P1 - P2
    equation = "Eq. 9.1-9.3" + (" and Eq. 9.2 (parallel spokes)" if contact == "parallel"
                                else " with Eq. 9.2* (skew spokes, M(theta - pi/3))")
    return FunctionSpec(
        name=f"impass_{contact}_tips",
        brief=f"Spoke contact points P1, P2 in the body frame ({contact} contact).",
        equation=equation,
        inputs=(_geometry_arg(), _joints_arg()),
        outputs=(Output("tips", "(P1, P2) in the body frame, |P1 - P2|^2, and delta^2 - R^2 "
                        "(delta: distance from the sphere centre to the line P1P2; a tangent "
                        "plane exists only when it is > 0)",
                        (*P1, *P2, u.dot(u), discriminant)),),
        static=True,
    )


def spec_fk_pose() -> FunctionSpec:
    branch = sp.symbols("branch", real=True)
    P1, P2 = sp.Matrix(TIP_SYMBOLS[:3]), sp.Matrix(TIP_SYMBOLS[3:])
    P3, _ = tangent_point(P1, P2, branch)
    pose = body_pose_from_contacts(P1, P2, P3)
    return FunctionSpec(
        name="impass_fk_pose",
        brief="Tail contact P3 and the body pose from the spoke contacts P1, P2.",
        equation="Eq. 9.5* (in closed form: the tangent planes through P1P2), Eqs. 9.6-9.8",
        inputs=(_geometry_arg(), Arg.array_arg("tips", TIP_SYMBOLS, "(P1, P2) in the body frame"),
                Arg.scalar_arg(branch, "+1: the physical tangent point, -1: the other one")),
        outputs=(Output("o_T_b", POSE_DOC, _flatten(pose)),
                 Output("tail_contact", "P3 in the body frame", tuple(P3))),
        static=True,
    )


def spec_virtual_from_pose(contact: str) -> FunctionSpec:
    o_T_b, pose_symbols = symbolic_transform("o_T_b")
    th, s1, s2 = JOINTS
    if contact == "parallel":
        rest = chain(rot_y(parallel_constants(s1 - s2)[1]), rot_x(th))
        virtual = (theta1_from_pose(o_T_b, rest), (s1 + s2) / 2, th)
        doc, equation = VIRTUAL_PARALLEL_DOC, "Eq. 9.13*: gamma = theta, D2 = (d1 + d2)/2, " \
            "Theta1 from H = R_x(Theta1) H'"
    else:
        theta2, gam, c = virtual_from_actual_skew_angles()
        rest = chain(rot_z(sp.atan2(c, l_a)), rot_x(theta2 + gam))
        virtual = (theta1_from_pose(o_T_b, rest), theta2, gam)
        doc, equation = VIRTUAL_SKEW_DOC, "Eq. 9.14 (reconstructed): Theta2 = 2 atan2(sqrt(3)" \
            "(d2 - d1), d1 + d2), gamma = theta - Theta2/2 - pi/6, Theta1 from H = R_x(Theta1) H'"
    virtual = tuple(sp.expand_trig(v) if i == 0 else v for i, v in enumerate(virtual))
    return FunctionSpec(
        name=f"impass_{contact}_virtual_from_pose",
        brief=f"Virtual joints of the {contact} model from the actual joints and the pose.",
        equation=equation,
        inputs=(_geometry_arg(), _joints_arg(), Arg.array_arg("o_T_b", pose_symbols, POSE_DOC)),
        outputs=(Output("virtual_joints", doc + "; angles from atan2, Theta2 in [-2 pi, 2 pi]",
                        virtual),),
        static=True,
    )


def spec_virtual_pose(which: str) -> FunctionSpec:
    if which == "parallel":
        virtual = (Theta1, D2, gamma)
        pose = virtual_pose_parallel()
        extra = (Arg.scalar_arg(dd, "spoke difference dd = d1 - d2 (Eq. 9.4) [length]"),)
        doc, equation = VIRTUAL_PARALLEL_DOC, "Eq. 9.13* (R_y(beta), beta = -arctan(dd/l_a))"
    elif which == "parallel_equal":
        virtual = (Theta1, D2, gamma)
        pose = virtual_pose_parallel_equal()
        extra = ()
        doc, equation = VIRTUAL_PARALLEL_DOC, "Eq. 9.13** (equal spokes, dd = 0)"
    else:
        virtual = (Theta1, Theta2, gamma)
        pose = virtual_pose_skew()
        extra = (Arg.scalar_arg(e_dist, "contact distance e = |P1 P2| > l_a (Eq. 9.4*) [length]"),)
        doc, equation = VIRTUAL_SKEW_DOC, "Eq. 9.14 (reconstructed, docs/conventions.md)"
    pose = pose.applyfunc(lambda x: sp.expand_trig(sp.expand(x)))
    return FunctionSpec(
        name=f"impass_{which}_virtual_pose",
        brief=f"Body pose of the {which.replace('_', ' & ')} virtual serial model.",
        equation=equation,
        inputs=(_geometry_arg(), *extra, Arg.array_arg("virtual_joints", virtual, doc)),
        outputs=(Output("o_T_b", POSE_DOC, _flatten(pose)),),
        static=True,
    )


def spec_actual_from_virtual(contact: str) -> FunctionSpec:
    if contact == "parallel":
        virtual = (Theta1, D2, gamma)
        joints = actual_from_virtual_parallel(virtual, dd)
        extra = Arg.scalar_arg(dd, "spoke difference dd = d1 - d2 [length]")
        doc, equation = VIRTUAL_PARALLEL_DOC, "Eqs. 9.4, 9.13: theta = gamma, d1,2 = D2 +- dd/2"
    else:
        virtual = (Theta1, Theta2, gamma)
        joints = actual_from_virtual_skew(virtual)
        extra = Arg.scalar_arg(e_dist, "contact distance e > l_a [length]")
        doc, equation = VIRTUAL_SKEW_DOC, "Eq. 9.14 joint map (docs/conventions.md), signed roots"
    return FunctionSpec(
        name=f"impass_{contact}_actual_from_virtual",
        brief=f"Actual joints from the virtual joints ({contact} contact).",
        equation=equation,
        inputs=(_geometry_arg(), extra, Arg.array_arg("virtual_joints", virtual, doc)),
        outputs=(Output("joints", "(theta [rad, unwrapped], d1, d2)", joints),),
        static=True,
    )


def spec_joints_from_pose(contact: str) -> FunctionSpec:
    o_T_b, pose_symbols = symbolic_transform("o_T_b")
    topology = dd if contact == "parallel" else e_dist
    joints = joints_from_pose(contact, o_T_b, topology)
    doc = ("spoke difference dd = d1 - d2" if contact == "parallel"
           else "contact distance e = |P1 P2|")
    return FunctionSpec(
        name=f"impass_{contact}_joints_from_pose",
        brief=f"Actual joints from a pose of the {contact} virtual model (hub-to-tip spokes).",
        equation="Eq. 9.26 (signed: d2 along the spoke direction of theta)",
        inputs=(_geometry_arg(), Arg.scalar_arg(topology, doc + " [length]"),
                Arg.array_arg("o_T_b", pose_symbols, POSE_DOC)),
        outputs=(Output("joints", "(theta [rad], d1 >= 0, d2)", joints),),
        static=True,
    )


def spec_model(contact: str) -> FunctionSpec:
    if contact == "parallel":
        topology = Arg.scalar_arg(dd, "spoke difference dd = d1 - d2 [length]")
        _, definition, doc = PARALLEL_MODEL, PARALLEL_MODEL_DEFINITION, PARALLEL_MODEL_DOC
        equation = "Eq. 9.13: l_d = sqrt(l_a^2 + dd^2), beta = -arctan(dd/l_a)"
    else:
        topology = Arg.scalar_arg(e_dist, "contact distance e > l_a [length]")
        _, definition, doc = SKEW_MODEL, SKEW_MODEL_DEFINITION, SKEW_MODEL_DOC
        equation = "Eq. 9.4*, Eq. 9.14: c = sqrt(e^2 - l_a^2), r = c/sqrt(3), a = c/(2 sqrt(3))"
    return FunctionSpec(
        name=f"impass_{contact}_model",
        brief=f"Constants of the {contact} virtual serial chain for one topology.",
        equation=equation,
        inputs=(_geometry_arg(), topology),
        outputs=(Output("model", doc, tuple(sp.simplify(d) for d in definition)),),
        static=True,
    )


def _x_arg(case: ReducedCase) -> Arg:
    kind, value = case.x
    if kind == "linear":
        return Arg.array_arg("x", (value,), f"the column variable {value}")
    return Arg.array_arg("x", value, "cos and sin of the column variable "
                         + ("gamma" if value[0] == cg else "Theta2" if value[0] == cT2 else "Theta3"))


def spec_first(case: ReducedCase) -> FunctionSpec:
    kind = case.x[0]
    return FunctionSpec(
        name=f"{case.name}_first",
        brief=f"h1{case.k + 1} as a function of the column variable ({case.contact}, {case.column}).",
        equation=_first_equation(case),
        inputs=(Arg.array_arg("model", case.model, case.model_doc),),
        outputs=(Output("coefficients",
                        "(m, k0, 0): h = m x + k0" if kind == "linear"
                        else "(a, b, k0): h = a cos x + b sin x + k0",
                        case.first_coefficients()),),
        static=True,
    )


def _first_equation(case: ReducedCase) -> str:
    return {("parallel", "position"): "Eq. 9.15.1-2 (first line)",
            ("parallel", "direction"): "Eq. 9.23.1, 9.23.3 (first line)",
            ("skew", "position"): "Eq. 9.34 (first line)",
            ("skew", "direction"): "Eq. 9.28.1, 9.28.3 (first line)"}[(case.contact, case.column)]


def spec_norm(case: ReducedCase) -> FunctionSpec:
    rho2 = sp.symbols("rho2", nonnegative=True)
    kind = case.x[0]
    return FunctionSpec(
        name=f"{case.name}_norm",
        brief=f"|(h2{case.k + 1}, h3{case.k + 1})|^2 as a quadratic in the column variable.",
        equation={"position": "Eq. 9.15.3", "direction": "Eq. 9.23.2"}[case.column]
        if case.contact == "parallel" else
        {"position": "Eq. 9.28 analogue for (h24, h34)", "direction": "Eq. 9.28.2 / 9.37.1-2"}[case.column],
        details="R_x(Theta1) preserves the norm of the (y, z) part of a column of H', so the "
                "two targets fix |column| and leave one rotation for Theta1.",
        inputs=(Arg.array_arg("model", case.model, case.model_doc),
                Arg.scalar_arg(rho2, "h2k^2 + h3k^2 of the targets")),
        outputs=(Output("coefficients", "(A, B, C0): A z^2 + B z + C0 = 0 with z = "
                        + ("x" if kind == "linear" else "cos x"), case.norm_coefficients(rho2)),),
        static=True,
    )


def spec_theta1(case: ReducedCase) -> FunctionSpec:
    return FunctionSpec(
        name=f"{case.name}_theta1",
        brief="Coefficients of the two Theta1 equations for a known column variable.",
        equation="H = R_x(Theta1) H' (Eqs. 9.13*, 9.14): rows 2 and 3 of the target column",
        inputs=(Arg.array_arg("model", case.model, case.model_doc), _x_arg(case)),
        outputs=(Output("coefficients", "(a2, b2, a3, b3): h2k = a2 cos Theta1 + b2 sin Theta1, "
                        "h3k = a3 cos Theta1 + b3 sin Theta1", case.theta1_coefficients()),),
        static=True,
    )


def spec_tangency(case: ReducedCase) -> FunctionSpec:
    kind = case.y[0]
    return FunctionSpec(
        name=f"{case.name}_tangency",
        brief="The tangency C_c,G = R in the remaining variable.",
        equation={"position": "Eq. 9.22", "direction": "Eq. 9.24"}[case.column]
        if case.contact == "parallel" else
        {"position": "Eq. 9.22 with Eq. 9.14", "direction": "Eq. 9.37.3"}[case.column],
        inputs=(Arg.array_arg("model", case.model, case.model_doc),
                Arg.array_arg("theta1", (cT1, sT1), "cos and sin of Theta1"), _x_arg(case)),
        outputs=(Output("coefficients", "(m, k0, 0): C_c,G - R = m y + k0" if kind == "linear"
                        else "(a, b, k0): C_c,G - R = a cos y + b sin y + k0",
                        case.tangency_coefficients()),),
        static=True,
    )


def spec_solution(contact: str) -> FunctionSpec:
    virtual, joints, pose, center_ground, contact_body = solution_outputs(contact)
    if contact == "parallel":
        trig = (cT1, sT1, D2, sp.Symbol("unused", real=True), cg, sg)
        model, model_doc = PARALLEL_MODEL, PARALLEL_MODEL_DOC
        trig_doc = "(cos Theta1, sin Theta1, D2, unused, cos gamma, sin gamma)"
        equation = "Eqs. 9.13*, 9.17, 9.20 and the joint map theta = gamma, d1,2 = D2 +- dd/2"
    else:
        trig = (cT1, sT1, cT2, sT2, cg, sg)
        model, model_doc = SKEW_MODEL, SKEW_MODEL_DOC
        trig_doc = "(cos Theta1, sin Theta1, cos Theta2, sin Theta2, cos gamma, sin gamma)"
        equation = "Eqs. 9.14, 9.17, 9.20 and the skew joint map (docs/conventions.md)"
    return FunctionSpec(
        name=f"impass_{contact}_solution",
        brief="Everything about one reduced-IK branch from its virtual cosines and sines.",
        equation=equation,
        inputs=(Arg.array_arg("model", model, model_doc), Arg.array_arg("trig", trig, trig_doc)),
        outputs=(Output("virtual_joints", "virtual joints, angles in [-pi, pi]", virtual),
                 Output("joints", "(theta [rad, unwrapped], d1, d2)", joints),
                 Output("o_T_b", POSE_DOC, _flatten(pose)),
                 Output("tail_ground", "[C_a,G, C_b,G, C_c,G] (Eq. 9.17)", tuple(center_ground)),
                 Output("tail_contact", "the tangent point in the body frame",
                        tuple(contact_body))),
        static=True,
    )


def spec_angle_difference() -> FunctionSpec:
    a, b = sp.symbols("a b", real=True)
    ca, sa, cb, sb = sp.symbols("ca sa cb sb", real=True)
    trig = {sp.cos(a): ca, sp.sin(a): sa, sp.cos(b): cb, sp.sin(b): sb}
    outputs = tuple(sp.expand_trig(f(a - b)).subs(trig) for f in (sp.cos, sp.sin))
    return FunctionSpec(
        name="impass_angle_difference",
        brief="cos and sin of a - b from those of a and b (gamma = Theta3 - Theta2).",
        equation="Eq. 9.37: Theta3 = Theta2 + gamma",
        inputs=(Arg.array_arg("first", (ca, sa), "cos a, sin a"),
                Arg.array_arg("second", (cb, sb), "cos b, sin b")),
        outputs=(Output("difference", "cos(a - b), sin(a - b)", outputs),),
        static=True,
    )


def spec_label_quantities() -> FunctionSpec:
    o_T_b, pose_symbols = symbolic_transform("o_T_b")
    return FunctionSpec(
        name="impass_label_quantities",
        brief="Tail sphere centre in the ground frame and the tangent point in the body frame.",
        equation="Eq. 9.17 and Eqs. 9.19-9.21",
        inputs=(_geometry_arg(), Arg.array_arg("o_T_b", pose_symbols, POSE_DOC)),
        outputs=(Output("tail_ground", "[C_a,G, C_b,G, C_c,G]", tuple(tail_in_ground(o_T_b))),
                 Output("tail_contact", "C - C_c,G (h31, h32, h33) in the body frame",
                        tuple(tail_contact_in_body(o_T_b)))),
        static=True,
    )


def module() -> CModule:
    cases = reduced_cases()
    functions = [
        spec_tips("parallel"), spec_tips("skew"), spec_fk_pose(),
        spec_virtual_from_pose("parallel"), spec_virtual_from_pose("skew"),
        spec_virtual_pose("parallel"), spec_virtual_pose("parallel_equal"), spec_virtual_pose("skew"),
        spec_actual_from_virtual("parallel"), spec_actual_from_virtual("skew"),
        spec_joints_from_pose("parallel"), spec_joints_from_pose("skew"),
        spec_model("parallel"), spec_model("skew"),
    ]
    for case in cases:
        functions += [spec_first(case), spec_norm(case), spec_theta1(case), spec_tangency(case)]
    functions += [spec_solution("parallel"), spec_solution("skew"), spec_angle_difference(),
                  spec_label_quantities()]
    return CModule(
        name="impass",
        brief="IMPASS spoke-wheel robot in \"1-1\" contact: forward kinematics with the "
              "spherical tail, virtual serial models, closed-form inverse kinematics.",
        functions=tuple(functions),
        macros=(
            Macro("PARLOCO_IMPASS_GEOMETRY_SIZE", "6",
                  "doubles of the geometry: l_a, C_a, C_b, C_c, R, L (Table 9.1)"),
            Macro("PARLOCO_IMPASS_MAX_SOLUTIONS", "8",
                  "most branches of the reduced inverse kinematics (skew contact)"),
            Macro("PARLOCO_IMPASS_PARALLEL_MODEL_SIZE", str(len(PARALLEL_MODEL)),
                  "doubles of the parallel-contact chain model"),
            Macro("PARLOCO_IMPASS_SKEW_MODEL_SIZE", str(len(SKEW_MODEL)),
                  "doubles of the skew-contact chain model"),
            Macro("PARLOCO_IMPASS_MAX_LENGTH", "1e6",
                  "largest accepted |dimension|, |topology constant| and |spoke length| (any unit): "
                  "keeps the squares and products of lengths far from overflow",
                  integer=False),
            Macro("PARLOCO_IMPASS_MIN_LENGTH", "1e-6",
                  "l_a, R and L must be at least this (any unit; a geometry of denormals passed the "
                  "relative test)",
                  integer=False),
            Macro("PARLOCO_IMPASS_MIN_RATIO", "1e-9",
                  "l_a, R and L must be at least this fraction of the largest dimension (a "
                  "denormal axle made the virtual models 0/0)",
                  integer=False),
        ),
        api_template="impass_api.h.jinja",
        source_template="impass_runtime.c.jinja",
    )
