"""IMPASS variable topology (thesis Ch. 7-8): the closed forms behind the contact cases.

Every closed form here is derived from a construction, not typed in from the thesis, and the
tests compare each against the thesis's printed equation (with the errata of
docs/errata.md) at 30 digits:

- "2-2: parallel & equal" (Sec. 7.2.2, Figs. 7.8 and 7.12). Lateral (wheel-plane) view of one
  wheel with two touching spokes beta = 60 deg apart and the contacts P1, P2 a chord c apart.
  By the inscribed-angle theorem the hub H lies on the circle through P1 and P2 of radius
  r = c / (2 sin beta) = c / sqrt 3 whose centre O is a = r cos beta = c / (2 sqrt 3) from the
  chord. Chord frame: origin at the midpoint of P1P2, x from P1 to P2, y normal to the chord on
  the hub's side; O = (0, a), H = O + r (sin phi, cos phi), P1 = (-c/2, 0), P2 = (c/2, 0).
  phi = 0 puts H on the far side of O (l1 = l2 = c); the hub's arc is -120 deg < phi < 120 deg.
  l_i = |H - P_i| gives Eq. 7.12 and the consistent form of Eq. 7.13
  ([[sqrt3 r^2, r^2], [-sqrt3 r^2, r^2]] [sin phi, cos phi]^T = [l1^2 - 2r^2, l2^2 - 2r^2]^T;
  the printed matrix has its columns swapped), and its time derivative Eq. 7.14 (second line
  with l2-dot).
- "1-1: skew" (Sec. 7.3, Fig. 9.8): spokes of lengths d1, d2 on the two wheels, 60 deg apart in
  the wheel planes, both normal to the axle of length l_a; e = |P1P2| gives Eq. 7.17.
- Steady state turning (Sec. 8.4, Fig. 8.7): "2-2: parallel & unequal" with the inner (left)
  spokes l and j l, the outer (right) ones k l and k j l (k > 1), 60 deg apart, axle length w.
  Both pivot lines meet the axle line at the same point O on the ground; Eqs. 8.1-8.4 are the
  distances and the angle between the pivot lines seen from O.
"""
from __future__ import annotations

import sympy as sp

from derive.codegen.spec import Arg, CModule, FunctionSpec, Macro, Output

BETA = sp.pi / 3  # separation of adjacent spokes of one wheel (Sec. 6: six tips, 60 deg apart)

l1, l2 = sp.symbols("l1 l2", positive=True)
l1_rate, l2_rate = sp.symbols("l1_rate l2_rate", real=True)
c = sp.Symbol("c", positive=True)
phi = sp.Symbol("phi", real=True)
length = sp.Symbol("length", positive=True)
d1, d2, e, axle_length = sp.symbols("d1 d2 e axle_length", positive=True)
l, k, j, w = sp.symbols("l k j w", positive=True)
heading_step = sp.Symbol("heading_step", positive=True)
_k_minus_1 = sp.Symbol("k_minus_1", positive=True)  # k > 1 (the thesis's left turn)

C_DOC = "distance c = |P1P2| between the two contacts of one wheel (Eq. 7.12), > 0 [length]"
PHI_DOC = "phi, the rotation of the hub about O (Fig. 7.12; 0: l1 = l2 = c) [rad]"


# ---------------------------------------------------------------------------------------
# "2-2: parallel & equal": the lateral construction of Figs. 7.8 and 7.12
# ---------------------------------------------------------------------------------------

def circle_of_the_hub(chord=c):
    """(r, a): radius of the hub's circle and distance of its centre O from P1P2 (Fig. 7.8).

    Inscribed-angle theorem: the chord P1P2 subtends beta at the hub, 2 beta at O."""
    radius = chord / (2 * sp.sin(BETA))
    return sp.nsimplify(radius), sp.nsimplify(radius * sp.cos(BETA))


def lateral_points(chord=c, angle=phi):
    """O, H, P1, P2 in the chord frame (module docstring), as 2-vectors."""
    radius, offset = circle_of_the_hub(chord)
    centre = sp.Matrix([0, offset])
    hub = centre + radius * sp.Matrix([sp.sin(angle), sp.cos(angle)])
    return centre, hub, sp.Matrix([-chord / 2, 0]), sp.Matrix([chord / 2, 0])


def squared_lengths_from_phi(chord=c, angle=phi):
    """(l1^2, l2^2) = |H - P1|^2, |H - P2|^2, expanded: the rows of Eq. 7.13."""
    _, hub, p1, p2 = lateral_points(chord, angle)
    pythagoras = {sp.sin(angle) ** 2: 1 - sp.cos(angle) ** 2}
    return tuple(sp.expand(sp.expand((hub - p).dot(hub - p)).subs(pythagoras)) for p in (p1, p2))


def eq_7_13_matrix(chord=c):
    """The consistent Eq. 7.13: M [sin phi, cos phi]^T = [l1^2 - 2 r^2, l2^2 - 2 r^2]^T.

    Read off the construction: each l_i^2 - 2 r^2 is linear in (sin phi, cos phi)."""
    radius, _ = circle_of_the_hub(chord)
    rows = []
    for squared in squared_lengths_from_phi(chord):
        rest = sp.expand(squared - 2 * radius**2)
        rows.append([rest.coeff(sp.sin(phi)), rest.coeff(sp.cos(phi))])
        if sp.simplify(rest - rows[-1][0] * sp.sin(phi) - rows[-1][1] * sp.cos(phi)) != 0:
            raise AssertionError("Eq. 7.13: l_i^2 - 2 r^2 is not linear in sin, cos phi")
    return sp.Matrix(rows)


def lengths_from_phi_exprs(chord=c, angle=phi):
    """(l1, l2) as chords of the hub's circle: |H - P_i| = 2 r sin(|phi - phi_i| / 2) with
    phi_1 = -120 deg, phi_2 = +120 deg, i.e. 2 r cos(phi/2 -+ 30 deg) on the hub's arc.

    This is the square root of Eq. 7.13's rows without a sqrt (no cancellation near l = 0);
    the tests check that its square is the row."""
    radius, _ = circle_of_the_hub(chord)
    return (2 * radius * sp.cos(angle / 2 - sp.pi / 6), 2 * radius * sp.cos(angle / 2 + sp.pi / 6))


def sin_cos_phi_from_lengths(chord=c, a=l1, b=l2):
    """(sin phi, cos phi) solving the consistent Eq. 7.13 for the sensed lengths."""
    s, co = sp.symbols("s co", real=True)
    radius, _ = circle_of_the_hub(chord)
    system = eq_7_13_matrix(chord) * sp.Matrix([s, co]) - sp.Matrix([a**2 - 2 * radius**2,
                                                                      b**2 - 2 * radius**2])
    solution = sp.solve(list(system), [s, co], dict=True)[0]
    return sp.simplify(solution[s]), sp.simplify(solution[co])


def phi_from_lengths_expr(chord=c, a=l1, b=l2):
    """phi = atan2(sin phi, cos phi) of Eq. 7.13, both scaled by 2 c^2 / 3 = 2 r^2 > 0."""
    sin_phi, cos_phi = sin_cos_phi_from_lengths(chord, a, b)
    scale = 2 * circle_of_the_hub(chord)[0] ** 2
    return sp.atan2(sp.expand(sin_phi * scale), sp.expand(cos_phi * scale))


def constraint_7_12(a=l1, b=l2, chord=c):
    """Eq. 7.12: law of cosines in triangle H P1 P2 with the angle beta = 60 deg at H."""
    return sp.expand(a**2 + b**2 - 2 * a * b * sp.cos(BETA) - chord**2)


def eq_7_14_coefficients(chord=c, angle=phi):
    """(C1, C2) of Eq. 7.14: d/dt of Eq. 7.13 is M [cos phi, -sin phi]^T phi' = 2 l_i l_i'."""
    return tuple(eq_7_13_matrix(chord) * sp.Matrix([sp.cos(angle), -sp.sin(angle)]))


def eq_7_14_coefficients_in_lengths(chord=c, a=l1, b=l2):
    """C1, C2 with sin phi, cos phi from Eq. 7.13: rational in the lengths, no trigonometry."""
    sin_phi, cos_phi = sin_cos_phi_from_lengths(chord, a, b)
    s, co = sp.symbols("s co", real=True)
    generic = eq_7_13_matrix(chord) * sp.Matrix([co, -s])
    return tuple(sp.expand(x.subs({s: sin_phi, co: cos_phi})) for x in generic)


def phi_crossings(chord=c, fraction=sp.Symbol("fraction", positive=True)):
    """The two phi on the hub's arc where l1 = fraction * 2r (0 <= fraction <= 1): the rising
    and the falling branch; l2 takes the same value at their negatives.

    Solved from l1(phi) = 2 r cos(phi/2 - 30 deg) = fraction * 2 r. The length enters as the
    fraction of the largest length 2r so that the caller can clamp it to [0, 1] exactly."""
    radius, _ = circle_of_the_hub(chord)
    l1_of_phi = lengths_from_phi_exprs(chord)[0]
    roots = sp.solve(sp.Eq(l1_of_phi, fraction * 2 * radius), phi)
    roots = sorted(roots, key=lambda root: float(root.subs({fraction: sp.Rational(1, 2)})))
    if len(roots) != 2:
        raise AssertionError(f"l1(phi) = L should have two roots on the arc, got {roots}")
    return tuple(roots)


def three_piece_threshold(chord=c, upper=length):
    """Largest l_min for which the range of phi splits into three pieces when c <= l_max < 2r.

    The outer pieces start where the square's top edge l2 = l_max meets the ellipse on its
    rising branch; l1 there is the smaller root of Eq. 7.12 with l2 = l_max."""
    x = sp.Symbol("x", real=True)
    roots = sp.solve(constraint_7_12(x, upper, chord), x)
    return sorted(roots, key=lambda root: float(root.subs({upper: 1.1, chord: 1})))[0]


# ---------------------------------------------------------------------------------------
# "1-1: skew": Eq. 7.17 from the 3D construction
# ---------------------------------------------------------------------------------------

def skew_contacts(right_length=d1, left_length=d2, axle=axle_length, theta=0):
    """P1 (right wheel, spoke at theta) and P2 (left wheel, at theta - 60 deg, Eq. 9.2*) in the
    body frame: hubs at (+-l_a/2, 0, 0), spoke (0, -sin, -cos) of the wheel angle."""
    def spoke(angle):
        return sp.Matrix([0, -sp.sin(angle), -sp.cos(angle)])
    p1 = sp.Matrix([axle / 2, 0, 0]) + right_length * spoke(theta)
    p2 = sp.Matrix([-axle / 2, 0, 0]) + left_length * spoke(theta - BETA)
    return p1, p2


def constraint_7_17(right_length=d1, left_length=d2, distance=e, axle=axle_length):
    """Eq. 7.17: |P1P2|^2 = e^2 with the contacts of skew_contacts, i.e.
    d1^2 + d2^2 - d1 d2 - (e^2 - l_a^2) (the residual, zero on the constraint)."""
    p1, p2 = skew_contacts(right_length, left_length, axle)
    return sp.expand(sp.simplify(sp.expand_trig(sp.expand((p1 - p2).dot(p1 - p2)))) - distance**2)


# ---------------------------------------------------------------------------------------
# Steady state turning (Sec. 8.4): the 2-2: parallel & unequal construction
# ---------------------------------------------------------------------------------------

def turning_construction(inner=l, ratio=k, next_ratio=j, axle=w):
    """Body frame with the inner (left) hub at the origin, x toward the outer (right) hub.

    Current pair along (0, 0, -1): A1 (inner, length l), A2 (outer, k l); next pair 60 deg on,
    along (0, -sin 60, -cos 60): B1 (j l), B2 (k j l). Returns (O, A1, A2, B1, B2) with O the
    point where the pivot line A1A2 meets the axle line (B1B2 meets it there too)."""
    down = sp.Matrix([0, 0, -1])
    ahead = sp.Matrix([0, -sp.sin(BETA), -sp.cos(BETA)])
    inner_hub, outer_hub = sp.zeros(3, 1), sp.Matrix([axle, 0, 0])
    a1, a2 = inner_hub + inner * down, outer_hub + ratio * inner * down
    b1, b2 = inner_hub + next_ratio * inner * ahead, outer_hub + ratio * next_ratio * inner * ahead
    t = sp.Symbol("t", real=True)
    along = sp.solve((a1 + t * (a2 - a1))[2], t)[0]  # the spoke component vanishes on the axle
    centre = sp.simplify(a1 + along * (a2 - a1))
    return centre, a1, a2, b1, b2


def turning_distances(inner=l, ratio=k, next_ratio=j, axle=w):
    """(e, g, f, h, c) of Eqs. 8.1, 8.3, 8.4 measured on the construction:
    e = |A1A2|, g = |O A1|, f = |B1B2|, h = |O B1|, c = |A1B1| (k > 1)."""
    subs = {ratio: _k_minus_1 + 1}
    centre, a1, a2, b1, b2 = (p.subs(subs) for p in turning_construction(inner, ratio, next_ratio, axle))

    def distance(p, q):
        return sp.sqrt(sp.factor(sp.simplify((p - q).dot(p - q))))

    back = {_k_minus_1: ratio - 1}
    return tuple(sp.simplify(distance(p, q)).subs(back)
                 for p, q in ((a1, a2), (centre, a1), (b1, b2), (centre, b1), (a1, b1)))


def turning_heading_change(inner=l, ratio=k, next_ratio=j, axle=w):
    """The angle A1 O B1 between the pivot lines (Eq. 8.4's Delta phi), as atan2(|u x v|, u.v)
    of u = A1 - O, v = B1 - O scaled by 2 (k-1)^2 > 0: no arccos, so no loss of digits when
    the step is small and no NaN from rounding past +-1."""
    subs = {ratio: _k_minus_1 + 1}
    centre, a1, _, b1, _ = (p.subs(subs) for p in turning_construction(inner, ratio, next_ratio, axle))
    u, v = a1 - centre, b1 - centre
    scale = 2 * _k_minus_1**2
    dot = sp.factor(sp.simplify(u.dot(v) * scale))
    cross = sp.sqrt(sp.factor(sp.simplify(u.cross(v).dot(u.cross(v)) * scale**2)))
    return sp.atan2(cross, dot).subs({_k_minus_1: ratio - 1})


def turning_heading_change_equal(inner=l, radius=sp.Symbol("g", positive=True)):
    """Eq. 8.2 (j = 1): |O A1| = |O B1| = g and |A1 B1| = l, so Delta phi = 2 asin(l / (2 g))
    (the printed arccos((2 g^2 - l^2) / (2 g^2)) is the same angle; l / (2 g) < 1/2)."""
    return 2 * sp.asin(inner / (2 * radius))


def turning_ratio_for_step(inner=l, step=heading_step, axle=w):
    """Eqs. 8.1-8.2 inverted: the ratio k and radius g that turn the heading by `step` per step.

    Eq. 8.2: g = l / (2 sin(step / 2)); Eq. 8.1: g^2 = l^2 + (w / (k - 1))^2."""
    radius = sp.Symbol("g", positive=True)
    g_solution = sp.solve(sp.Eq(turning_heading_change_equal(inner, radius), step), radius)
    if len(g_solution) != 1:
        raise AssertionError(f"Eq. 8.2 should have one radius, got {g_solution}")
    g_value = sp.simplify(g_solution[0])
    q = sp.Symbol("q", positive=True)  # k - 1
    sample = {inner: 1, step: sp.Rational(3, 10), axle: 1}
    q_solution = [root for root in sp.solve(sp.Eq(inner**2 + (axle / q) ** 2, g_value**2), q)
                  if root.subs(sample).evalf() > 0]  # SymPy cannot tell the sign: k - 1 > 0
    if len(q_solution) != 1:
        raise AssertionError(f"Eq. 8.1 should have one ratio k > 1, got {q_solution}")
    return sp.simplify(1 + q_solution[0]), g_value


# ---------------------------------------------------------------------------------------
# Function specs
# ---------------------------------------------------------------------------------------

def _scalar(symbol, doc):
    return Arg.scalar_arg(symbol, doc)


def spec_two_spoke_constraint() -> FunctionSpec:
    residual = constraint_7_12()
    return FunctionSpec(
        name="parloco_impass_two_spoke_constraint",
        brief="The no-slip constraint of two spokes of one wheel 60 deg apart, and its gradient.",
        equation="Eq. 7.12: l1^2 + l2^2 - l1 l2 = c^2 (law of cosines, beta = 60 deg)",
        details=("Zero on the constraint. Holds for \"2-2: parallel & equal\" and \"2-1 / 1-2: "
                 "parallel & equal\" (the chord c of the two contacts of one wheel); for \"1-1: "
                 "skew\" use c^2 = e^2 - l_a^2 (Eq. 7.17)."),
        inputs=(_scalar(l1, "length l1 of the spoke touching at P1, >= 0 [length]"),
                _scalar(l2, "length l2 of the spoke touching at P2, >= 0 [length]"),
                _scalar(c, C_DOC)),
        outputs=(Output("constraint", "(l1^2 + l2^2 - l1 l2 - c^2, d/dl1, d/dl2) [length^2, length]",
                        (residual, sp.diff(residual, l1), sp.diff(residual, l2))),),
    )


def spec_lengths_from_phi() -> FunctionSpec:
    lengths = lengths_from_phi_exprs()
    return FunctionSpec(
        name="impass_lengths_from_phi",
        brief="Spoke lengths l1, l2 and their derivatives in phi on the hub's circle.",
        equation="Eq. 7.13 (consistent form; l_i = |H - P_i| on the circle of Fig. 7.12)",
        inputs=(_scalar(phi, PHI_DOC), _scalar(c, C_DOC)),
        outputs=(Output("lengths", "(l1, l2, dl1/dphi, dl2/dphi) [length, length/rad]",
                        (*lengths, *(sp.diff(x, phi) for x in lengths))),),
        static=True,
    )


def spec_phi_from_lengths() -> FunctionSpec:
    return FunctionSpec(
        name="impass_phi_from_lengths",
        brief="phi from the two spoke lengths, and the relative residual of Eq. 7.12.",
        equation="Eq. 7.13 (consistent form) solved for (sin phi, cos phi); Eq. 7.12",
        inputs=(_scalar(l1, "l1 [length]"), _scalar(l2, "l2 [length]"), _scalar(c, C_DOC)),
        outputs=(Output("phi_residual", "(phi [rad], (l1^2 + l2^2 - l1 l2 - c^2) / c^2)",
                        (phi_from_lengths_expr(), sp.expand(constraint_7_12() / c**2))),),
        static=True,
    )


def spec_phi_rate() -> FunctionSpec:
    c1, c2 = eq_7_14_coefficients_in_lengths()
    # Least squares of the two lines of Eq. 7.14, C_i phi' = 2 l_i l_i' (C1^2 + C2^2 > 0).
    rate = (c1 * 2 * l1 * l1_rate + c2 * 2 * l2 * l2_rate) / (c1**2 + c2**2)
    radius, _ = circle_of_the_hub()
    consistency = sp.diff(constraint_7_12(), l1) * l1_rate + sp.diff(constraint_7_12(), l2) * l2_rate
    return FunctionSpec(
        name="impass_phi_rate",
        brief="phi-dot from the spoke rates (both lines of Eq. 7.14, least squares).",
        equation="Eq. 7.14 (second line with l2-dot), C1, C2 in terms of the lengths via Eq. 7.13",
        inputs=(_scalar(l1, "l1 [length]"), _scalar(l2, "l2 [length]"),
                _scalar(l1_rate, "dl1/dt [length/s]"), _scalar(l2_rate, "dl2/dt [length/s]"),
                _scalar(c, C_DOC)),
        outputs=(Output("rates",
                        "(phi-dot [rad/s], C1 / (2 r^2), C2 / (2 r^2), d/dt of Eq. 7.12 / c^2 [1/s])",
                        (rate, sp.expand(c1 / (2 * radius**2)), sp.expand(c2 / (2 * radius**2)),
                         sp.expand(consistency / c**2))),),
        static=True,
    )


def spec_phi_crossings() -> FunctionSpec:
    fraction = sp.Symbol("fraction", positive=True)
    rising, falling = phi_crossings(c, fraction)
    return FunctionSpec(
        name="impass_phi_crossings",
        brief="The two phi where l1 equals a fraction of its largest length 2r = 2c/sqrt 3.",
        equation="Eq. 7.13 / Fig. 7.9(b): l1(phi) = 2 r cos(phi/2 - 30 deg); l2(phi) = l1(-phi)",
        inputs=(_scalar(fraction, "l / (2c/sqrt 3), clamped to [0, 1] by the caller"),),
        outputs=(Output("crossings", "(phi on the rising branch, phi on the falling branch) [rad]",
                        (rising, falling)),),
        static=True,
    )


def spec_phi_range_bounds() -> FunctionSpec:
    radius, _ = circle_of_the_hub()
    return FunctionSpec(
        name="impass_phi_range_bounds",
        brief="The corrected bounds of Figs. 7.10-7.11 that classify the effective range of phi.",
        equation="Figs. 7.9-7.11 with the corrected bounds (docs/errata.md)",
        inputs=(_scalar(c, C_DOC),
                _scalar(length, "l_max, with c <= l_max < 2c/sqrt 3 for the threshold [length]")),
        outputs=(Output("bounds", "(2c/sqrt 3, three-piece threshold on l_min) [length]",
                        (2 * radius, three_piece_threshold())),),
        static=True,
    )


def spec_axle_circle() -> FunctionSpec:
    radius, offset = circle_of_the_hub()
    centre, hub, _, _ = lateral_points()
    return FunctionSpec(
        name="parloco_impass_axle_circle",
        brief="The axle's circular path in \"2-2: parallel & equal\": radius, centre O and hub.",
        equation="Sec. 7.2.2, Fig. 7.8: r = c/sqrt 3, a = c/(2 sqrt 3); Fig. 7.12",
        details=("Chord frame: origin at the midpoint of P1P2, x from P1 to P2, y normal to the "
                 "ground on the hub's side (in the wheel plane); P1 = (-c/2, 0), P2 = (c/2, 0)."),
        inputs=(_scalar(c, C_DOC), _scalar(phi, PHI_DOC)),
        outputs=(Output("circle", "(r, a, O_x, O_y, H_x, H_y): radius, distance of O from P1P2, "
                                  "the centre O and the hub H in the chord frame [length]",
                        (radius, offset, centre[0], centre[1], hub[0], hub[1])),),
    )


def spec_skew_constraint() -> FunctionSpec:
    residual = constraint_7_17()
    return FunctionSpec(
        name="parloco_impass_skew_constraint",
        brief="The \"1-1: skew\" constraint on the two contacting spokes, and its gradient.",
        equation="Eq. 7.17: d1^2 + d2^2 - d1 d2 = e^2 - l_a^2 (Sec. 7.3, Fig. 9.8)",
        details=("Derived from the contacts of Eq. 9.1 and the corrected Eq. 9.2* (right spoke "
                 "at theta, left at theta - 60 deg): |P1P2|^2 - e^2. Zero on the constraint."),
        inputs=(_scalar(d1, "length d1 of the right contacting spoke [length]"),
                _scalar(d2, "length d2 of the left contacting spoke [length]"),
                _scalar(e, "distance e = |P1P2| of the two contacts [length]"),
                _scalar(axle_length, "axle length l_a [length]")),
        outputs=(Output("constraint", "(d1^2 + d2^2 - d1 d2 - e^2 + l_a^2, d/dd1, d/dd2) "
                                      "[length^2, length, length]",
                        (residual, sp.diff(residual, d1), sp.diff(residual, d2))),),
    )


def spec_skew_chord() -> FunctionSpec:
    return FunctionSpec(
        name="impass_skew_chord",
        brief="The chord c of the \"1-1: skew\" case's lateral projection.",
        equation="Sec. 9.4.1, Fig. 9.8: the rectangle P1P3P2P4 has sides l_a and c, c^2 = e^2 - l_a^2",
        details=("With this c the skew case's second DOF obeys Eqs. 7.12-7.14 (Eq. 7.17 is Eq. "
                 "7.12 with c^2 = e^2 - l_a^2)."),
        inputs=(_scalar(e, "distance e = |P1P2|, >= l_a [length]"),
                _scalar(axle_length, "axle length l_a [length]")),
        outputs=(Output("chord", "c [length]", (sp.sqrt(e**2 - axle_length**2),)),),
        static=True,
    )


_TURN_INPUTS_DOC = {
    l: "length l of the inner (left) contacting spoke, > 0 [length]",
    k: "ratio k > 1 of the outer (right) spoke to the inner one",
    j: "ratio j > 0 of the next contacting spokes to the current ones",
    w: "axle length w, > 0 [length]",
}


def spec_turning_step() -> FunctionSpec:
    e_, g_, _, _, _ = turning_distances()
    g_symbol = sp.Symbol("g", positive=True)
    heading = turning_heading_change_equal(l, g_symbol).subs(g_symbol, g_)
    return FunctionSpec(
        name="impass_turning_step",
        brief="One step of steady state turning with equal consecutive spokes (j = 1).",
        equation="Eqs. 8.1-8.2 (heading change as 2 asin(l / 2g), equal to the printed arccos)",
        inputs=tuple(_scalar(s, _TURN_INPUTS_DOC[s]) for s in (l, k, w)),
        outputs=(Output("turn", "(e = |A1A2|, g = inner contact circle's radius, heading change "
                                "Delta phi) [length, length, rad]", (e_, g_, heading)),),
        static=True,
    )


def spec_turning_step_general() -> FunctionSpec:
    e_, g_, f_, h_, c_ = turning_distances()
    return FunctionSpec(
        name="impass_turning_step_general",
        brief="One step of steady state turning whose next spokes are j times the current ones.",
        equation="Eqs. 8.1, 8.3, 8.4 (j l^2 in Eq. 8.4 is j * l^2; Delta phi as atan2, equal to the printed arccos)",
        inputs=tuple(_scalar(s, _TURN_INPUTS_DOC[s]) for s in (l, k, j, w)),
        outputs=(Output("turn", "(e, g, f, h, c, Delta phi): |A1A2|, |OA1|, |B1B2|, |OB1|, |A1B1| "
                                "[length] and the heading change [rad]",
                        (e_, g_, f_, h_, c_, turning_heading_change())),),
        static=True,
    )


def spec_turning_ratio() -> FunctionSpec:
    ratio, radius = turning_ratio_for_step()
    return FunctionSpec(
        name="impass_turning_ratio",
        brief="The spoke ratio k and radius g that turn the heading by a given step (j = 1).",
        equation="Eqs. 8.1-8.2 solved for g, then k",
        inputs=(_scalar(l, _TURN_INPUTS_DOC[l]),
                _scalar(heading_step, "heading change per step, 0 < step < 60 deg [rad]"),
                _scalar(w, _TURN_INPUTS_DOC[w])),
        outputs=(Output("ratio", "(k, g) [1, length]", (ratio, radius)),),
        static=True,
    )


def module() -> CModule:
    return CModule(
        name="impass_topology",
        brief="IMPASS variable topology: the 2-2 and skew constraints (Ch. 7) and turning geometry (Ch. 8).",
        functions=(
            spec_lengths_from_phi(),
            spec_phi_from_lengths(),
            spec_phi_rate(),
            spec_phi_crossings(),
            spec_turning_step(),
            spec_turning_step_general(),
            spec_turning_ratio(),
            spec_two_spoke_constraint(),
            spec_phi_range_bounds(),
            spec_axle_circle(),
            spec_skew_chord(),
            spec_skew_constraint(),
        ),
        macros=(
            Macro("PARLOCO_IMPASS_MAX_PHI_PIECES", "3",
                  "most pieces of the effective range of phi (Figs. 7.10-7.11)"),
            Macro("PARLOCO_IMPASS_PHI_LIMIT", str(sp.N(2 * sp.pi / 3, 21)),
                  "|phi| <= 2 pi/3 on the hub's arc: at +-120 deg one spoke has length 0 [rad]",
                  integer=False),
            Macro("PARLOCO_IMPASS_SINGULAR_TOLERANCE", "1e-9",
                  "|C_i| / (2 r^2) at or below this is the Eq. 7.14 singularity phi = +-60 deg "
                  "(|phi -+ 60 deg| <~ 1e-9 rad)", integer=False),
            Macro("PARLOCO_IMPASS_TOPOLOGY_RANGE", "1e6",
                  "every scalar input of the functions below (lengths, angles, rates, "
                  "tolerances) must be finite and at most this in magnitude, else "
                  "PARLOCO_BAD_INPUT: squares and products of lengths stay far from overflow",
                  integer=False),
        ),
        api_template="impass_topology_api.h.jinja",
        source_template="impass_topology_runtime.c.jinja",
    )
