"""The C root finder (runtime/parloco_roots.c) against mpmath and known roots."""
import math

import mpmath
import numpy as np
import pytest

from parloco_gen._core import ffi, lib

U = 2.0**-53
OK, BAD_INPUT, NO_CONVERGENCE = 0, 3, 4


def solve(coefficients, degree=None):
    c = ffi.new("double[]", [float(x) for x in coefficients])
    d = len(coefficients) - 1 if degree is None else degree
    re, im, n = ffi.new("double[16]"), ffi.new("double[16]"), ffi.new("int *")
    status = lib.parloco_poly_roots(d, c, re, im, n)
    return status, np.array([complex(re[k], im[k]) for k in range(n[0])])


def condition(coefficients, root):
    """Relative condition number of a simple root: S(|r|) / (|r| |p'(r)|)."""
    with mpmath.workdps(40):
        r = mpmath.mpc(root)
        s = sum(abs(mpmath.mpf(a)) * abs(r) ** k for k, a in enumerate(coefficients))
        dp = sum(k * mpmath.mpf(a) * r ** (k - 1) for k, a in enumerate(coefficients) if k)
        return float(s / (abs(r) * abs(dp)))


def match(found, expected):
    """Greedy nearest matching (roots are well separated in these tests)."""
    left = list(found)
    pairs = []
    for z in expected:
        k = int(np.argmin([abs(z - w) for w in left]))
        pairs.append((left.pop(k), z))
    return pairs


def check_structure(roots):
    n_real = int(np.sum(roots.imag == 0.0))
    assert np.all(roots[:n_real].imag == 0.0) and np.all(np.diff(roots[:n_real].real) >= 0)
    pairs = roots[n_real:]
    assert len(pairs) % 2 == 0
    for k in range(0, len(pairs), 2):
        assert pairs[k] == np.conj(pairs[k + 1])


def test_random_degree_16_against_mpmath():
    rng = np.random.default_rng(0)
    for _ in range(12):
        coefficients = rng.normal(size=17) * 10.0 ** rng.uniform(-3, 3, 17)
        status, roots = solve(coefficients)
        assert status == OK and len(roots) == 16
        check_structure(roots)
        with mpmath.workdps(50):
            exact = [complex(z) for z in mpmath.polyroots([mpmath.mpf(c) for c in coefficients[::-1]],
                                                          maxsteps=500, extraprec=500)]
        for z, r in match(roots, exact):
            tolerance = 64 * condition(coefficients, r) * U + 4 * U
            assert abs(z - r) <= tolerance * abs(r), (z, r)


def test_known_roots_real_and_complex_pairs():
    """Polynomials built from chosen roots: the real count is right, and the roots match
    mpmath's roots of the (rounded) double coefficients to the condition-number bound."""
    rng = np.random.default_rng(1)
    for _ in range(20):
        n_real = 2 * rng.integers(0, 5)
        real = rng.uniform(-3, 3, n_real)
        pairs = rng.uniform(-2, 2, (8 - n_real // 2, 2)) + [0, 0.3]
        expected = list(real) + [complex(a, b) for a, b in pairs] + [complex(a, -b) for a, b in pairs]
        coefficients = np.real(np.polynomial.polynomial.polyfromroots(expected))
        status, roots = solve(coefficients)
        assert status == OK and len(roots) == 16
        check_structure(roots)
        assert int(np.sum(roots.imag == 0.0)) == n_real
        with mpmath.workdps(50):
            exact = [complex(z) for z in mpmath.polyroots([mpmath.mpf(c) for c in coefficients[::-1]],
                                                          maxsteps=500, extraprec=500)]
        for z, r in match(roots, exact):
            assert abs(z - r) <= (64 * condition(coefficients, r) * U + 4 * U) * abs(r)


@pytest.mark.parametrize("reals", [
    [0.95, 1.0, -2.0, -2.08, 0.3, 4.0],
    [0.95, 1.0, -2.0, -2.06, 0.3, 4.0, 4.1, -0.5],
    [0.1, 0.104, 0.5, 0.52, 3.0, 3.1],
])
def test_real_roots_closer_than_the_sign_grid_are_all_real(reals):
    """Pairs of real roots closer than the cold start's sign grid (ratio 1.27 between radii:
    no sign change between them, so the start counts none there) still come back as real
    roots, each to the condition-number bound of the rounded coefficients' exact roots: the
    pair approximations that fall onto the real axis are split, or the unconstrained phase
    finishes them."""
    rng = np.random.default_rng(len(reals))
    n_pairs = (16 - len(reals)) // 2
    pairs = list(rng.uniform(-2, 2, n_pairs) + 1j * rng.uniform(0.4, 2, n_pairs))
    coefficients = np.real(np.polynomial.polynomial.polyfromroots(reals + pairs + [z.conjugate() for z in pairs]))
    status, roots = solve(coefficients)
    assert status == OK and len(roots) == 16
    check_structure(roots)
    assert int(np.sum(roots.imag == 0.0)) == len(reals)
    with mpmath.workdps(50):
        exact = [complex(z) for z in mpmath.polyroots([mpmath.mpf(c) for c in coefficients[::-1]],
                                                      maxsteps=500, extraprec=500)]
    for z, r in match(roots, exact):
        tolerance = 64 * condition(coefficients, r) * U + 4 * U
        assert abs(z - r) <= tolerance * abs(r), (z, r)


def test_degree_reduction_and_zero_roots():
    status, roots = solve([0.0, 0.0, 2.0, -3.0, 1.0])  # t^2 (t - 1)(t - 2)
    assert status == OK and sorted(roots.real.tolist()) == pytest.approx([0, 0, 1, 2], abs=1e-15)
    status, roots = solve([-1.0, 1.0, 0.0, 0.0])  # leading zeros: t - 1
    assert status == OK and len(roots) == 1 and roots[0] == pytest.approx(1.0)


@pytest.mark.parametrize("coefficients,degree", [
    ([1.0, math.nan, 1.0], None), ([1.0, math.inf, 1.0], None), ([0.0, 0.0, 0.0], None),
    ([1.0], 0), ([1.0] * 18, 17),
])
def test_bad_input(coefficients, degree):
    status, roots = solve(coefficients, degree)
    assert status == BAD_INPUT and len(roots) == 0
    re, im, n = ffi.new("double[16]"), ffi.new("double[16]"), ffi.new("int *")
    assert lib.parloco_poly_roots(2, ffi.NULL, re, im, n) == BAD_INPUT


def test_hostile_scales_never_return_nan_with_ok():
    rng = np.random.default_rng(2)
    for _ in range(300):
        coefficients = rng.normal(size=17) * 10.0 ** rng.uniform(-300, 300, 17)
        status, roots = solve(coefficients)
        assert status in (OK, NO_CONVERGENCE)
        if status == OK:
            assert np.all(np.isfinite(roots.real)) and np.all(np.isfinite(roots.imag))


def solve_warm(coefficients, start):
    """parloco_poly_roots_warm from the start roots; (status, roots, sweeps)."""
    c = ffi.new("double[]", [float(x) for x in coefficients])
    start = list(start)
    sre = ffi.new("double[]", [z.real for z in start] or [0.0])
    sim = ffi.new("double[]", [z.imag for z in start] or [0.0])
    re, im, n, it = ffi.new("double[16]"), ffi.new("double[16]"), ffi.new("int *"), ffi.new("int *")
    status = lib.parloco_poly_roots_warm(len(coefficients) - 1, c, len(start), sre, sim, re, im, n, ffi.NULL,
                                         ffi.NULL, it)
    return status, np.array([complex(re[k], im[k]) for k in range(n[0])]), it[0]


def sweeps(coefficients):
    c = ffi.new("double[]", [float(x) for x in coefficients])
    re, im, n, it = ffi.new("double[16]"), ffi.new("double[16]"), ffi.new("int *"), ffi.new("int *")
    lib.parloco_poly_roots_ex(len(coefficients) - 1, c, re, im, n, ffi.NULL, ffi.NULL, it)
    return it[0]


def test_warm_start_from_a_nearby_polynomial_is_as_accurate_in_fewer_sweeps():
    """Roots of a polynomial started from those of a nearby one (a trajectory's previous step):
    the same condition-number bound against mpmath as the cold solve, in fewer sweeps."""
    rng = np.random.default_rng(3)
    warm_sweeps, cold_sweeps = [], []
    for _ in range(12):
        n_real = 2 * rng.integers(0, 5)
        real = rng.uniform(-3, 3, n_real)
        pairs = rng.uniform(-2, 2, (8 - n_real // 2, 2)) + [0, 0.3]
        expected = list(real) + [complex(a, b) for a, b in pairs] + [complex(a, -b) for a, b in pairs]
        previous = np.real(np.polynomial.polynomial.polyfromroots(expected))
        coefficients = previous * (1.0 + 1e-5 * rng.normal(size=17))
        status, start = solve(previous)
        assert status == OK
        status, roots, used = solve_warm(coefficients, start)
        assert status == OK and len(roots) == 16
        check_structure(roots)
        with mpmath.workdps(50):
            exact = [complex(z) for z in mpmath.polyroots([mpmath.mpf(c) for c in coefficients[::-1]],
                                                          maxsteps=500, extraprec=500)]
        for z, r in match(roots, exact):
            assert abs(z - r) <= (64 * condition(coefficients, r) * U + 4 * U) * abs(r)
        warm_sweeps.append(used)
        cold_sweeps.append(sweeps(coefficients))
    assert sum(warm_sweeps) < sum(cold_sweeps), (warm_sweeps, cold_sweeps)


def predict(last, before):
    """parloco_poly_roots_predict: (number extrapolated, the starts)."""
    n = len(last)
    re, im = ffi.new("double[]", [z.real for z in last] or [0.0]), ffi.new("double[]", [z.imag for z in last] or [0.0])
    bre = ffi.new("double[]", [z.real for z in before] or [0.0])
    bim = ffi.new("double[]", [z.imag for z in before] or [0.0])
    out_re, out_im = ffi.new("double[16]"), ffi.new("double[16]")
    moved = lib.parloco_poly_roots_predict(n, re, im, len(before), bre, bim, out_re, out_im)
    return moved, np.array([complex(out_re[k], out_im[k]) for k in range(n)])


def _path_roots(s):
    """Roots along a smooth path: reals tan(theta / 2) of angles, one of them passing theta = pi
    (its t through infinity, back from the other side), and pairs drifting."""
    angles = [0.4 + 2.0 * s, -1.1 - 0.5 * s, 3.1 + 3.0 * s, 0.2 - s, 2.0 + 0.7 * s, -2.5 + 0.3 * s]
    reals = [math.tan(a / 2) for a in angles]
    pairs = [complex(0.3 + s, 0.8 - 0.3 * s), complex(-1.2 + 0.2 * s, 0.5 + s), complex(2.0 - s, 1.5),
             complex(-0.4, 2.5 + 0.5 * s), complex(0.9 * s, 0.35)]
    return reals + pairs + [z.conjugate() for z in pairs]


def test_predicted_starts_are_nearer_than_the_last_roots_through_infinity():
    """Along a smooth path the two last steps' roots extrapolated (in 1/t past |t| = 1) are far
    nearer the next roots than the last ones, also for the real root that passes through
    infinity (theta = pi), and keep the layout; the warm solve from them takes at most four
    (Newton) sweeps. Only at the step after the crossing, where the order of the reals has
    changed between the last two steps, are the predictions poor; the roots are right at
    every step."""
    h = 2e-3
    poor = 0
    for step in range(40):
        s = 0.005 + step * h  # the third real crosses theta = pi near s = 0.0139
        polys = [np.real(np.polynomial.polynomial.polyfromroots(_path_roots(s + k * h))) for k in range(3)]
        (_, before), (_, last), (_, now) = solve(polys[0]), solve(polys[1]), solve(polys[2])
        moved, start = predict(last, before)
        assert np.sum(start.imag == 0.0) == 6
        for k in range(6, 16, 2):
            assert start[k] == np.conj(start[k + 1])
        chord = [abs(z - r) / math.sqrt((1 + abs(z) ** 2) * (1 + abs(r) ** 2)) for z, r in match(start, now)]
        chord_last = [abs(z - r) / math.sqrt((1 + abs(z) ** 2) * (1 + abs(r) ** 2)) for z, r in match(last, now)]
        status, roots, sweeps = solve_warm(polys[2], start)
        assert status == OK
        for z, r in match(roots, now):
            assert abs(z - r) <= 1e-9 * max(1.0, abs(r))
        if moved == 16 and max(chord) <= 0.05 * max(chord_last):
            assert sweeps <= 4, (step, sweeps)  # Newton from the prediction, certified
        else:
            poor += 1
    assert poor <= 1


@pytest.mark.parametrize("before", [
    [1.0, 2.0],                               # another count
    [1.0, math.nan, 3.0, 1 + 1j, 1 - 1j, 4.0],  # not finite
    [],                                       # none
])
def test_prediction_keeps_the_last_roots_when_it_cannot_extrapolate(before):
    last = [0.5, 1.5, 2.5, 1 - 2j, 1 + 2j, 3.5]
    moved, start = predict(last, before)
    assert moved == 0 and np.array_equal(start, np.array(last, dtype=complex))


def test_prediction_does_not_change_a_roots_kind():
    """A pair whose imaginary parts would cross the axis, and reals matched with pair members,
    keep their last values (only Aberth can change the real count)."""
    last = [-1.0, 2.0, 0.5 - 0.01j, 0.5 + 0.01j]
    before = [-1.1, 1.9 - 0.2j, 0.5 - 0.03j, 0.5 + 0.03j]  # the pair moves toward the axis by 0.02
    moved, start = predict(last, before)
    assert moved == 1  # the first real only
    assert abs(start[0] + 0.9) < 1e-15 and start[1] == 2.0 and start[2] == last[2] and start[3] == last[3]
    moved, start = predict(last, [-1.1, 1.9, 0.5 - 0.009j, 0.5 + 0.009j])  # the pair away from the axis
    assert moved == 4 and start[2] == np.conj(start[3]) and abs(start[3] - (0.5 + 0.011j)) < 1e-15


def test_warm_start_with_one_root_twice_still_gives_every_root():
    """Two starting points at one root: plain Newton from each converges to that root twice and
    misses another, so the warm solve must not take Newton's result (overlapping inclusion
    discs) and finds all 16 roots by Aberth from the same start."""
    reals = [-2.0, -0.7, 0.3, 0.9, 1.6, 3.0]
    pairs = [complex(-1.0, 0.6), complex(0.2, 1.1), complex(1.4, 0.4), complex(-0.3, 2.0), complex(2.2, 1.3)]
    expected = reals + pairs + [z.conjugate() for z in pairs]
    coefficients = np.real(np.polynomial.polynomial.polyfromroots(expected))
    start = [z * (1 + 1e-7) for z in [-2.0, -0.7, 0.3, 0.3, 1.6, 3.0]] + pairs + [z.conjugate() for z in pairs]
    status, roots, sweeps = solve_warm(coefficients, start)
    assert status == OK and len(roots) == 16
    check_structure(roots)
    for z, r in match(roots, expected):
        assert abs(z - r) <= 1e-12 * max(1.0, abs(r))
    assert sweeps > 2  # the Newton sweeps, then Aberth's


@pytest.mark.parametrize("now,before", [
    ([1.2 + 0.01j, 1.2 - 0.01j], [1.21, 1.19]),  # two reals have met and left as a pair
    ([1.21, 1.19], [1.2 + 0.01j, 1.2 - 0.01j]),  # a pair has met the axis and split
])
def test_warm_start_across_a_change_of_the_real_count(now, before):
    """A trajectory through a double root: the start has another real count than the
    polynomial. The symmetric phase cannot turn reals into a pair or back; the fallback must."""
    common = [-1.5, -0.5, 0.25, 1.0, 2.0, 2.5]
    coefficients = np.real(np.polynomial.polynomial.polyfromroots(common + now))
    _, start = solve(np.real(np.polynomial.polynomial.polyfromroots(common + before)))
    status, roots, _ = solve_warm(coefficients, start)
    assert status == OK
    check_structure(roots)
    assert int(np.sum(roots.imag == 0.0)) == 6 + sum(1 for z in now if complex(z).imag == 0)
    for z, r in match(roots, [complex(x) for x in common + now]):
        assert abs(z - r) <= 1e-12 * max(1.0, abs(r))


@pytest.mark.parametrize("start", [
    [1.0, 2.0, 3.0],                           # wrong count
    [1.0, 2.0, 3.0, 1 + 1j, 2 + 1j, 0.5],      # not conjugate-symmetric
    [1.0, 2.0, math.nan, 1 + 1j, 1 - 1j, 0.5],  # not finite
    [],                                        # none
])
def test_a_warm_start_that_does_not_fit_gives_the_cold_result(start):
    coefficients = [1.0, -2.0, 0.5, 3.0, -1.0, 0.25, 1.0]
    status, cold = solve(coefficients)
    warm_status, warm, _ = solve_warm(coefficients, start)
    assert warm_status == status == OK
    assert np.array_equal(warm, cold)  # the cold path, bit for bit


def test_warm_start_bad_input():
    c = ffi.new("double[]", [1.0, 2.0, 1.0])
    re, im, n = ffi.new("double[16]"), ffi.new("double[16]"), ffi.new("int *")
    start = ffi.new("double[]", [1.0, 1.0])
    assert lib.parloco_poly_roots_warm(2, c, -1, start, start, re, im, n, ffi.NULL, ffi.NULL, ffi.NULL) == BAD_INPUT
    assert lib.parloco_poly_roots_warm(2, c, 2, ffi.NULL, start, re, im, n, ffi.NULL, ffi.NULL, ffi.NULL) == BAD_INPUT
    assert lib.parloco_poly_roots_warm(2, ffi.NULL, 2, start, start, re, im, n, ffi.NULL, ffi.NULL, ffi.NULL) == BAD_INPUT
    assert n[0] == 0


def solve_warm_near_axis(coefficients, start, window):
    """parloco_poly_roots_warm_near_axis; (status, roots, errors, sweeps)."""
    c = ffi.new("double[]", [float(x) for x in coefficients])
    start = list(start)
    sre = ffi.new("double[]", [z.real for z in start] or [0.0])
    sim = ffi.new("double[]", [z.imag for z in start] or [0.0])
    re, im, err = ffi.new("double[16]"), ffi.new("double[16]"), ffi.new("double[16]")
    n, it = ffi.new("int *"), ffi.new("int *")
    status = lib.parloco_poly_roots_warm_near_axis(len(coefficients) - 1, c, len(start), sre, sim, window, re, im,
                                                   n, err, ffi.NULL, it)
    return (status, np.array([complex(re[k], im[k]) for k in range(n[0])]), np.array([err[k] for k in range(n[0])]),
            it[0])


def test_warm_start_near_axis_polishes_only_within_its_window():
    """The 2-2-2 solve's root finder: from a start 1e-5 off, the roots within the window (every
    real, the pairs near the axis) are parloco_poly_roots_warm's bit for bit; a pair beyond it
    may be taken after one Newton step, unpolished, yet within its error bound of an exact root
    that lies beyond the window too; window 0 is parloco_poly_roots_warm itself. A pair whose
    exact root lies just beyond the window (by 1e-9), so that its disc after one step (radius
    about 34 times the start's 1e-7 error) still reaches into it, is polished on, to rounding:
    a window test that ignored the disc's radius would take it after that step (1e-13 off)."""
    rng = np.random.default_rng(5)
    unpolished, newton_both = 0, 0
    for _ in range(16):
        n_real = 2 * rng.integers(0, 5)
        real = rng.uniform(-3, 3, n_real)
        pairs = rng.uniform(-2, 2, (8 - n_real // 2, 2)) + [0, 0.3]
        pairs[0, 1] = 0.02 * (1 + abs(pairs[0, 0]))  # one pair inside the window
        pairs[1, 1] = 0.05 * (1 + abs(pairs[1, 0]))  # and one on its edge: the window is set from it below
        expected = list(real) + [complex(a, b) for a, b in pairs] + [complex(a, -b) for a, b in pairs]
        previous = np.real(np.polynomial.polynomial.polyfromroots(expected))
        coefficients = previous * (1.0 + 1e-5 * rng.normal(size=17))
        _, start = solve(previous)
        with mpmath.workdps(50):
            exact = [complex(z) for z in mpmath.polyroots([mpmath.mpf(c) for c in coefficients[::-1]],
                                                          maxsteps=500, extraprec=500)]
        edge = min(exact, key=lambda r: abs(r - complex(*pairs[1])))
        edge = complex(edge.real, abs(edge.imag))
        window = (edge.imag - 1e-9) / (1 + abs(edge.real))  # its exact root 1e-9 beyond the window
        status, polished, sweeps_polished = solve_warm(coefficients, start)
        near_status, roots, errors, sweeps_near = solve_warm_near_axis(coefficients, start, window)
        assert status == near_status == OK and len(roots) == 16
        check_structure(roots)
        assert np.array_equal(solve_warm_near_axis(coefficients, start, 0.0)[1], polished)
        # Newton's result taken by both: this call's proven by a far root left unpolished (a
        # fallback polishes every root), parloco_poly_roots_warm's by its sweep count
        # (WARM_NEWTON_SWEEPS; a fallback's sweeps could also be few, which would show here as
        # different bits within the window)
        near_newton = any(z not in polished for z in roots if abs(z.imag) > 0.2 * (1 + abs(z.real)))
        both_newton = near_newton and sweeps_polished <= 6
        newton_both += both_newton
        for z, r in match(roots, exact):
            k = int(np.argmin(np.abs(roots - z)))
            if abs(z.imag) <= window * (1 + abs(z.real)):
                assert abs(z - r) <= (64 * condition(coefficients, r) * U + 4 * U) * abs(r)
                if both_newton:
                    assert z in polished  # the same bits
            elif abs(abs(r.imag) - edge.imag) <= 1e-6:  # the pair on the window's edge
                assert abs(z - r) <= (64 * condition(coefficients, r) * U + 4 * U) * abs(r)
            else:
                assert abs(z - r) <= 2 * 17 * errors[k]  # within its inclusion disc
                assert abs(r.imag) > window * (1 + abs(r.real))
                unpolished += z not in polished
    assert newton_both >= 8 and unpolished > 0, (newton_both, unpolished)  # 11 of 16, and 104 roots


def test_warm_start_near_axis_bad_window():
    c = ffi.new("double[]", [1.0, 2.0, 1.0])
    re, im, n = ffi.new("double[16]"), ffi.new("double[16]"), ffi.new("int *")
    start = ffi.new("double[]", [-1.0, -1.0])
    zero = ffi.new("double[]", [0.0, 0.0])
    for window in (-1e-3, math.nan):
        assert lib.parloco_poly_roots_warm_near_axis(2, c, 2, start, zero, window, re, im, n, ffi.NULL, ffi.NULL,
                                                     ffi.NULL) == BAD_INPUT
        assert n[0] == 0


def test_generated_copies_are_the_runtime_files_byte_for_byte():
    """runtime/ is the only place the root finder is written; generated/ carries a copy."""
    from pathlib import Path

    root = Path(__file__).resolve().parents[1]
    for name in ("parloco_roots.h", "parloco_roots.c"):
        assert (root / "generated" / name).read_bytes() == (root / "runtime" / name).read_bytes()
