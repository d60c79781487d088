"""Generated C of parloco_impass_topology against the thesis's equations at 30 digits (mpmath).

The references are the printed equations (with the errata of docs/errata.md: the consistent
Eq. 7.13, Eq. 7.14 with l2-dot, "jl^2" = j l^2 in Eq. 8.4), evaluated with mpmath, not the
expressions the C was generated from, so each derivation (the hub's circle, the 3D skew and
turning constructions, the asin / atan2 rewrites of the printed arccos) is checked too. A second
group checks the derivation module's symbolic results against the printed forms exactly.
Tolerance 1e-12, relative normwise per output: |C - exact| <= 1e-12 * max(1, max|exact|).
"""
import math

import mpmath
import numpy as np
import sympy as sp

from derive.robots import impass_topology as derivation
from parloco_gen._core import ffi, lib

mpmath.mp.dps = 30
CASES = 400
TOLERANCE = 1e-12
mpf = mpmath.mpf
SQRT3 = mpmath.sqrt(3)


def _assert_close(computed, exact, what):
    computed = np.asarray(computed, dtype=float)
    exact = np.array([float(x) for x in np.atleast_1d(exact)])
    scale = max(1.0, float(np.max(np.abs(exact))))
    error = float(np.max(np.abs(computed - exact)))
    assert error <= TOLERANCE * scale, f"{what}: C {computed} vs exact {exact} (error {error:.3g})"


def _out(n):
    return ffi.new(f"double[{n}]")


def _eq_7_13_rows(phi, c):
    """The consistent Eq. 7.13: (l1^2, l2^2) = 2 r^2 + M [sin phi, cos phi]."""
    r2 = mpf(c) ** 2 / 3
    s, co = mpmath.sin(phi), mpmath.cos(phi)
    return 2 * r2 + SQRT3 * r2 * s + r2 * co, 2 * r2 - SQRT3 * r2 * s + r2 * co


def test_lengths_from_phi_against_eq_7_13():
    rng = np.random.default_rng(10)
    for case in range(CASES):
        c, phi = rng.uniform(0.5, 40.0), rng.uniform(-2.0, 2.0)
        out = _out(4)
        assert lib.parloco_impass_lengths_from_phi(phi, c, out) == lib.PARLOCO_OK
        rows = _eq_7_13_rows(mpf(phi), c)
        lengths = [mpmath.sqrt(x) for x in rows]
        slopes = [mpmath.diff(lambda t, i=i: mpmath.sqrt(_eq_7_13_rows(t, c)[i]), mpf(phi))
                  for i in range(2)]
        _assert_close([out[i] for i in range(4)], lengths + slopes, f"lengths_from_phi case {case}")


def test_phi_from_lengths_against_eq_7_13_solved():
    rng = np.random.default_rng(11)
    for case in range(CASES):
        c = rng.uniform(0.5, 40.0)
        l1, l2 = (float(x) for x in (mpmath.sqrt(v) for v in _eq_7_13_rows(mpf(rng.uniform(-2, 2)), c)))
        r2 = mpf(c) ** 2 / 3
        matrix = mpmath.matrix([[SQRT3 * r2, r2], [-SQRT3 * r2, r2]])
        s, co = mpmath.lu_solve(matrix, mpmath.matrix([mpf(l1) ** 2 - 2 * r2, mpf(l2) ** 2 - 2 * r2]))
        phi, residual = ffi.new("double *"), ffi.new("double *")
        assert lib.parloco_impass_phi_from_lengths(l1, l2, c, 1e-9, phi, residual) == lib.PARLOCO_OK
        exact_residual = (mpf(l1) ** 2 + mpf(l2) ** 2 - mpf(l1) * mpf(l2) - mpf(c) ** 2) / mpf(c) ** 2
        _assert_close([phi[0]], [mpmath.atan2(s, co)], f"phi_from_lengths case {case}")
        assert abs(residual[0] - float(exact_residual)) <= 1e-14, f"residual case {case}"


def test_phi_rate_against_eq_7_14():
    """Eq. 7.14 as printed (with l2-dot in the second line), C1, C2 as printed functions of
    phi; phi-dot the least-squares solution of the two lines."""
    rng = np.random.default_rng(12)
    for case in range(CASES):
        c = rng.uniform(0.5, 40.0)
        phi = mpf(rng.uniform(-2.0, 2.0))
        l1, l2 = (float(mpmath.sqrt(x)) for x in _eq_7_13_rows(phi, c))
        a_rate, b_rate = rng.uniform(-3, 3, 2)
        out = _out(5)
        status = lib.parloco_impass_phi_rate(l1, l2, a_rate, b_rate, c, 1e-9, out)
        assert status in (lib.PARLOCO_OK, lib.PARLOCO_SINGULAR)
        L1, L2, c_mp = mpf(l1), mpf(l2), mpf(c)
        r2 = c_mp**2 / 3
        phi_exact = mpmath.atan2((L1**2 - L2**2) / SQRT3, L1**2 + L2**2 - 4 * r2)
        C1 = SQRT3 * r2 * mpmath.cos(phi_exact) - r2 * mpmath.sin(phi_exact)
        C2 = -SQRT3 * r2 * mpmath.cos(phi_exact) - r2 * mpmath.sin(phi_exact)
        rhs1, rhs2 = 2 * L1 * mpf(a_rate), 2 * L2 * mpf(b_rate)
        rate = (C1 * rhs1 + C2 * rhs2) / (C1**2 + C2**2)
        consistency = ((2 * L1 - L2) * mpf(a_rate) + (2 * L2 - L1) * mpf(b_rate)) / c_mp**2
        _assert_close([out[i] for i in range(5)],
                      [phi_exact, rate, C1 / (2 * r2), C2 / (2 * r2), consistency],
                      f"phi_rate case {case}")


def test_phi_range_endpoints_against_eq_7_13_roots():
    """Each interior endpoint of the range is a phi where l1 or l2 equals l_min or l_max."""
    rng = np.random.default_rng(13)
    checked = 0
    for case in range(CASES):
        c = rng.uniform(1.0, 30.0)
        l_min, l_max = sorted(rng.uniform(0.0, 1.3 * c, 2))
        intervals, count = _out(6), ffi.new("int *")
        assert lib.parloco_impass_phi_range(c, l_min, l_max, intervals, count) == lib.PARLOCO_OK
        for i in range(2 * count[0]):
            end = mpf(intervals[i])
            lengths = [mpmath.sqrt(x) for x in _eq_7_13_rows(end, c)]
            gaps = [abs(x - bound) for x in lengths for bound in (mpf(l_min), mpf(l_max))]
            if abs(abs(end) - mpmath.pi * 2 / 3) < 1e-12:
                continue  # the arc's end (l = 0)
            # the bound is hit by the length whose slope is not zero there
            assert min(gaps) <= 1e-12 * max(1.0, c), f"phi_range case {case}: endpoint {end}"
            checked += 1
    assert checked > 200


def test_phi_range_bounds_against_eq_7_12():
    rng = np.random.default_rng(14)
    for case in range(CASES):
        c = rng.uniform(1.0, 30.0)
        l_max = rng.uniform(c, 2 * c / math.sqrt(3))
        out = _out(3)
        assert lib.parloco_impass_phi_range_bounds(c, l_max, out) == lib.PARLOCO_OK
        # smaller root x of Eq. 7.12 with l2 = l_max: x^2 - l_max x + l_max^2 - c^2 = 0
        L, C = mpf(l_max), mpf(c)
        root = (L - mpmath.sqrt(L**2 - 4 * (L**2 - C**2))) / 2
        _assert_close([out[0], out[1], out[2]], [C, 2 * C / SQRT3, root], f"bounds case {case}")


def test_axle_circle_against_fig_7_8():
    rng = np.random.default_rng(15)
    for case in range(CASES):
        c, phi = rng.uniform(0.5, 40.0), rng.uniform(-4, 4)
        out = _out(6)
        lib.parloco_impass_axle_circle(c, phi, out)
        r, a = mpf(c) / SQRT3, mpf(c) / (2 * SQRT3)  # as printed
        exact = [r, a, 0, a, r * mpmath.sin(phi), a + r * mpmath.cos(phi)]
        _assert_close([out[i] for i in range(6)], exact, f"axle_circle case {case}")


def test_skew_constraint_against_eq_7_17():
    rng = np.random.default_rng(16)
    for case in range(CASES):
        d1, d2, e, la = rng.uniform(1, 25, 4)
        out = _out(3)
        lib.parloco_impass_skew_constraint(d1, d2, e, la, out)
        D1, D2, E, LA = (mpf(x) for x in (d1, d2, e, la))
        exact = [D1**2 + D2**2 - D1 * D2 - (E**2 - LA**2), 2 * D1 - D2, 2 * D2 - D1]
        _assert_close([out[i] for i in range(3)], exact, f"skew_constraint case {case}")
        chord = ffi.new("double *")
        status = lib.parloco_impass_skew_chord(e, la, chord)
        if e >= la:
            assert status == lib.PARLOCO_OK
            _assert_close([chord[0]], [mpmath.sqrt(E**2 - LA**2)], f"skew_chord case {case}")
        else:
            assert status == lib.PARLOCO_NO_SOLUTION


def test_two_spoke_constraint_against_eq_7_12():
    rng = np.random.default_rng(17)
    for case in range(CASES):
        l1, l2, c = rng.uniform(0, 25, 3)
        out = _out(3)
        lib.parloco_impass_two_spoke_constraint(l1, l2, c, out)
        L1, L2, C = (mpf(x) for x in (l1, l2, c))
        _assert_close([out[i] for i in range(3)],
                      [L1**2 + L2**2 - L1 * L2 - C**2, 2 * L1 - L2, 2 * L2 - L1],
                      f"two_spoke_constraint case {case}")


def _printed_8_1_to_8_4(l, k, j, w):
    l, k, j, w = (mpf(x) for x in (l, k, j, w))
    e = mpmath.sqrt((k * l - l) ** 2 + w**2)                     # Eq. 8.1
    g = e / (k - 1)
    f = mpmath.sqrt((k * j * l - j * l) ** 2 + w**2)             # Eq. 8.3
    h = f / (k - 1)
    c = mpmath.sqrt((j * l) ** 2 + l**2 - j * l**2)              # Eq. 8.4, "jl^2" = j l^2
    turn = mpmath.acos((e**2 + f**2 - (k * c - c) ** 2) / (2 * e * f))
    turn_equal = mpmath.acos((2 * g**2 - l**2) / (2 * g**2))    # Eq. 8.2
    return e, g, f, h, c, turn, turn_equal


def test_turning_against_eqs_8_1_to_8_4():
    rng = np.random.default_rng(18)
    for case in range(CASES):
        l, w = rng.uniform(3, 20), rng.uniform(5, 30)
        k = 1 + 10 ** rng.uniform(-3, 0.5)
        j = rng.uniform(0.2, 1.8)
        e, g, f, h, c, turn, turn_equal = _printed_8_1_to_8_4(l, k, j, w)
        out = _out(6)
        assert lib.parloco_impass_turning_step_general(l, k, j, w, out) == lib.PARLOCO_OK
        _assert_close([out[i] for i in range(6)], [e, g, f, h, c, turn], f"general case {case}")
        out3 = _out(3)
        assert lib.parloco_impass_turning_step(l, k, w, out3) == lib.PARLOCO_OK
        _assert_close([out3[i] for i in range(3)], [e, g, turn_equal], f"turning_step case {case}")
        # the heading change alone, relative: small steps keep their digits (no arccos in C)
        assert abs(out3[2] - float(turn_equal)) <= 1e-14 * float(turn_equal)


def test_turning_ratio_inverts_eqs_8_1_8_2():
    rng = np.random.default_rng(19)
    for case in range(CASES):
        l, w = rng.uniform(3, 20), rng.uniform(5, 30)
        step = rng.uniform(1e-3, math.radians(59.0))
        out = _out(2)
        assert lib.parloco_impass_turning_ratio(l, step, w, out) == lib.PARLOCO_OK
        # Eq. 8.2 solved for g at 30 digits, then Eq. 8.1 for k
        g = mpmath.findroot(lambda x: mpmath.acos((2 * x**2 - mpf(l) ** 2) / (2 * x**2)) - mpf(step),
                            mpf(l) / (2 * mpmath.sin(mpf(step) / 2)))
        k = 1 + mpf(w) / mpmath.sqrt(g**2 - mpf(l) ** 2)
        _assert_close([out[0], out[1]], [k, g], f"turning_ratio case {case}")


# ---------------------------------------------------------------------------------------------
# The derivation module's symbolic results against the printed forms (exact)
# ---------------------------------------------------------------------------------------------
def test_derived_eq_7_13_is_the_consistent_form_not_the_printed_one():
    c, r = derivation.c, derivation.c / sp.sqrt(3)
    consistent = sp.Matrix([[sp.sqrt(3) * r**2, r**2], [-sp.sqrt(3) * r**2, r**2]])
    printed = sp.Matrix([[r**2, sp.sqrt(3) * r**2], [r**2, -sp.sqrt(3) * r**2]])
    assert sp.simplify(derivation.eq_7_13_matrix() - consistent) == sp.zeros(2, 2)
    assert sp.simplify(derivation.eq_7_13_matrix() - printed) != sp.zeros(2, 2)
    # at phi = 0 the printed matrix gives l1^2 = (2 + sqrt 3) r^2, not c^2 = 3 r^2
    at_zero = printed * sp.Matrix([0, 1]) + sp.Matrix([2 * r**2, 2 * r**2])
    assert sp.simplify(at_zero[0] - (2 + sp.sqrt(3)) * r**2) == 0
    assert sp.simplify(at_zero[0] - c**2) != 0
    # and the derived radius/offset are the printed r = c/sqrt 3, a = c/(2 sqrt 3)
    radius, offset = derivation.circle_of_the_hub()
    assert sp.simplify(radius - c / sp.sqrt(3)) == 0 and sp.simplify(offset - c / (2 * sp.sqrt(3))) == 0


def test_derived_lengths_square_to_the_rows_and_satisfy_eq_7_12():
    phi, c = derivation.phi, derivation.c
    rows = derivation.squared_lengths_from_phi()
    lengths = derivation.lengths_from_phi_exprs()
    for length, row in zip(lengths, rows):
        assert sp.simplify(sp.expand_trig(length**2 - row)) == 0
    l1, l2 = lengths
    assert sp.simplify(sp.expand_trig(l1**2 + l2**2 - l1 * l2 - c**2)) == 0  # Eq. 7.12 on the circle
    # and both lengths are >= 0 on the whole arc |phi| <= 120 deg
    for value in np.linspace(-2 * math.pi / 3, 2 * math.pi / 3, 41):
        assert all(float(x.subs({phi: value, c: 1})) >= -1e-15 for x in lengths)


def test_derived_eq_7_14_coefficients_are_the_printed_ones():
    phi, c = derivation.phi, derivation.c
    r2 = c**2 / 3
    c1, c2 = derivation.eq_7_14_coefficients()
    assert sp.simplify(c1 - (sp.sqrt(3) * r2 * sp.cos(phi) - r2 * sp.sin(phi))) == 0
    assert sp.simplify(c2 - (-sp.sqrt(3) * r2 * sp.cos(phi) - r2 * sp.sin(phi))) == 0
    # they vanish at phi = 60 deg (C1) and -60 deg (C2): the singularities
    assert sp.simplify(c1.subs(phi, sp.pi / 3)) == 0 and sp.simplify(c2.subs(phi, -sp.pi / 3)) == 0
    # the time derivative of row i is C_i phi' = 2 l_i l_i' -- with l_i' of spoke i, i.e. the
    # printed second line's l1-dot must be l2-dot
    t = sp.Symbol("t", real=True)
    phi_t = sp.Function("phi")(t)
    rows = [row.subs(phi, phi_t) for row in derivation.squared_lengths_from_phi()]
    for row, coefficient in zip(rows, (c1, c2)):
        assert sp.simplify(sp.diff(row, t) - coefficient.subs(phi, phi_t) * sp.diff(phi_t, t)) == 0


def test_derived_eq_7_17_and_8_1_to_8_4_match_the_printed_forms():
    d1, d2, e, la = derivation.d1, derivation.d2, derivation.e, derivation.axle_length
    assert sp.expand(derivation.constraint_7_17() - (d1**2 + d2**2 - d1 * d2 - e**2 + la**2)) == 0
    l, k, j, w = derivation.l, derivation.k, derivation.j, derivation.w
    e_, g_, f_, h_, c_ = derivation.turning_distances()
    printed = (sp.sqrt((k * l - l) ** 2 + w**2), sp.sqrt((k * l - l) ** 2 + w**2) / (k - 1),
               sp.sqrt((k * j * l - j * l) ** 2 + w**2), sp.sqrt((k * j * l - j * l) ** 2 + w**2) / (k - 1),
               sp.sqrt((j * l) ** 2 + l**2 - j * l**2))
    rng = np.random.default_rng(20)
    heading = derivation.turning_heading_change()
    for _ in range(20):  # exact rationals, 40 digits: the square roots do not simplify jointly
        values = {l: sp.Rational(int(rng.integers(3, 30)), 2), k: 1 + sp.Rational(int(rng.integers(1, 99)), 50),
                  j: sp.Rational(int(rng.integers(1, 40)), 20), w: sp.Rational(int(rng.integers(5, 40)))}
        for derived, reference in zip((e_, g_, f_, h_, c_), printed):
            assert abs(sp.N((derived - reference).subs(values), 40)) < 1e-35
        E, F, C = (sp.N(x.subs(values), 50) for x in (printed[0], printed[2], printed[4]))
        kk = values[k]
        printed_turn = sp.acos((E**2 + F**2 - (kk * C - C) ** 2) / (2 * E * F))
        assert abs(sp.N(heading.subs(values), 40) - printed_turn) < 1e-30
