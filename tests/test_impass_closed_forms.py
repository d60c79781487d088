"""Checks of the Ch. 7-8 closed forms that do not trust the derivation: explicit constructions,
finite differences, dense sampling, the thesis's printed statements, and bad input.

The functions under test are the compiled ones (parloco_gen._impass_topology wraps
generated/parloco_impass_topology.c).
"""
import math
import re
import warnings
from pathlib import Path

import numpy as np
import pytest

from parloco_gen import SingularConfigurationWarning
from parloco_gen import _impass_topology as it

ROOT = Path(__file__).resolve().parents[1]
SQRT3 = math.sqrt(3.0)


def _chord_frame_construction(c, phi):
    """Fig. 7.12 built from scratch: P1 = (-c/2, 0), P2 = (c/2, 0); O on the perpendicular
    bisector where the chord subtends 120 deg; the hub on the circle at angle phi from the axis
    that runs from the chord's midpoint through O."""
    p1, p2 = np.array([-c / 2, 0.0]), np.array([c / 2, 0.0])
    radius = (c / 2) / math.sin(math.radians(60.0))  # half-chord over sin(half the central angle)
    centre = np.array([0.0, math.sqrt(radius**2 - (c / 2) ** 2)])
    hub = centre + radius * np.array([math.sin(phi), math.cos(phi)])
    return p1, p2, centre, hub


# ---------------------------------------------------------------------------------------------
# Eqs. 7.12-7.13 and the hub's circle (Figs. 7.8, 7.12)
# ---------------------------------------------------------------------------------------------
@pytest.mark.parametrize("c", [0.7, 10.0, 23.0])
def test_lengths_from_phi_match_the_lateral_construction(c):
    phis = np.linspace(-it.PHI_LIMIT, it.PHI_LIMIT, 241)
    l1, l2 = it.lengths_from_phi(phis, c)
    for phi, a, b in zip(phis, l1, l2):
        p1, p2, centre, hub = _chord_frame_construction(c, phi)
        assert abs(np.linalg.norm(hub - p1) - a) <= 1e-12 * c
        assert abs(np.linalg.norm(hub - p2) - b) <= 1e-12 * c
        if min(a, b) > 1e-6 * c:   # the inscribed angle at the hub is 60 deg (beta of Fig. 7.8)
            cosine = (p1 - hub) @ (p2 - hub) / (a * b)
            assert abs(cosine - 0.5) <= 1e-9
        circle = it.axle_circle(c, phi)
        assert np.allclose(circle.centre, centre, atol=1e-12 * c)
        assert np.allclose(circle.hub, hub, atol=1e-12 * c)
        assert abs(circle.radius - c / SQRT3) <= 1e-15 * c          # r = c / sqrt 3 (printed)
        assert abs(circle.offset - c / (2 * SQRT3)) <= 1e-15 * c    # a = c / (2 sqrt 3) (printed)
        assert abs(it.two_spoke_constraint(a, b, c).residual) <= 1e-12 * c * c   # Eq. 7.12


def test_thesis_comments_on_fig_7_9b():
    c = 10.0
    # (2) l1 = l2 gives l1 = l2 = c (point C1): phi = 0 only
    assert it.lengths_from_phi(0.0, c) == pytest.approx((c, c), rel=1e-15)
    # (3) the longest spoke is 2c/sqrt 3 (C2, C3), at phi = +-60 deg, the Eq. 7.14 singularities
    phis = np.linspace(-it.PHI_LIMIT, it.PHI_LIMIT, 200001)
    l1, l2 = it.lengths_from_phi(phis, c)
    assert np.max(l1) == pytest.approx(2 * c / SQRT3, rel=1e-12)
    assert abs(phis[np.argmax(l1)] - math.pi / 3) < 1e-4
    assert abs(phis[np.argmax(l2)] + math.pi / 3) < 1e-4
    # (1) symmetric about l1 = l2
    assert np.allclose(l1, l2[::-1], atol=1e-12)


def test_printed_eq_7_13_fails_and_the_consistent_form_holds():
    c = 10.0
    r2 = c * c / 3
    printed = np.array([[r2, SQRT3 * r2], [r2, -SQRT3 * r2]])
    consistent = np.array([[SQRT3 * r2, r2], [-SQRT3 * r2, r2]])
    failures = 0
    for phi in np.linspace(-2.0, 2.0, 41):
        l1, l2 = it.lengths_from_phi(phi, c)
        rhs = np.array([l1 * l1 - 2 * r2, l2 * l2 - 2 * r2])
        trig = np.array([math.sin(phi), math.cos(phi)])
        assert np.allclose(consistent @ trig, rhs, atol=1e-11 * r2)
        failures += not np.allclose(printed @ trig, rhs, atol=1e-3 * r2)
        assert it.phi_from_lengths(l1, l2, c) == pytest.approx(phi, abs=1e-13)
    assert failures == 41


def test_length_derivatives_and_constraint_gradient_against_finite_differences():
    c, h = 10.0, 1e-6
    for phi in np.linspace(-1.9, 1.9, 39):
        _, _, d1, d2 = it.lengths_from_phi(phi, c, derivatives=True)
        plus, minus = it.lengths_from_phi(phi + h, c), it.lengths_from_phi(phi - h, c)
        assert d1 == pytest.approx((plus[0] - minus[0]) / (2 * h), abs=1e-7)
        assert d2 == pytest.approx((plus[1] - minus[1]) / (2 * h), abs=1e-7)
    rng = np.random.default_rng(3)
    for l1, l2, chord in rng.uniform(1, 20, (50, 3)):
        grad = it.two_spoke_constraint(l1, l2, chord).gradient
        f = lambda a, b: it.two_spoke_constraint(a, b, chord).residual  # noqa: E731
        assert grad[0] == pytest.approx((f(l1 + h, l2) - f(l1 - h, l2)) / (2 * h), rel=1e-7)
        assert grad[1] == pytest.approx((f(l1, l2 + h) - f(l1, l2 - h)) / (2 * h), rel=1e-7)


def test_phi_from_lengths_round_trip_in_batches_and_rejects_inconsistent_lengths():
    c = 12.0
    phis = np.linspace(-it.PHI_LIMIT, it.PHI_LIMIT, 1001)
    l1, l2 = it.lengths_from_phi(phis, c)
    assert np.allclose(it.phi_from_lengths(l1, l2, c), phis, atol=1e-12)
    with pytest.raises(ValueError, match="l1, l2 .* Eq. 7.12"):
        it.phi_from_lengths(c, 1.01 * c, c)
    assert it.phi_from_lengths(c, c * (1 + 1e-7), c, tolerance=1e-6) == pytest.approx(0.0, abs=1e-6)


# ---------------------------------------------------------------------------------------------
# Eq. 7.14: phi-dot from the spoke rates
# ---------------------------------------------------------------------------------------------
def test_phi_rate_against_finite_differences_of_a_motion():
    c, omega, h = 10.0, 0.7, 1e-6
    r2 = c * c / 3
    for phi in np.linspace(-1.9, 1.9, 37):
        if min(abs(phi - math.pi / 3), abs(phi + math.pi / 3)) < 0.05:
            continue
        l1, l2 = it.lengths_from_phi(phi, c)
        plus, minus = it.lengths_from_phi(phi + omega * h, c), it.lengths_from_phi(phi - omega * h, c)
        rates = [(p - m) / (2 * h) for p, m in zip(plus, minus)]
        result = it.phi_rate(l1, l2, rates[0], rates[1], c)
        assert not result.singular
        assert result.phi == pytest.approx(phi, abs=1e-12)
        assert result.phi_rate == pytest.approx(omega, rel=1e-7)
        assert abs(result.rate_residual) < 1e-8                    # rates keep the contacts fixed
        # each printed line on its own: C1 phi' = 2 l1 l1', and C2 phi' = 2 l2 l2' (l2-dot)
        assert result.c1 * omega == pytest.approx(2 * l1 * rates[0], rel=1e-6, abs=1e-6)
        assert result.c2 * omega == pytest.approx(2 * l2 * rates[1], rel=1e-6, abs=1e-6)
        assert result.c1 == pytest.approx(SQRT3 * r2 * math.cos(phi) - r2 * math.sin(phi), abs=1e-9)
        # the printed second line with l1-dot fails wherever l1' != l2'
        if abs(rates[0] - rates[1]) > 1e-3:
            assert abs(result.c2 * omega - 2 * l2 * rates[0]) > 1e-3


def test_phi_rate_singular_at_plus_minus_60_degrees():
    c = 10.0
    for phi in (math.pi / 3, -math.pi / 3):
        l1, l2 = it.lengths_from_phi(phi, c)
        assert max(l1, l2) == pytest.approx(2 * c / SQRT3, rel=1e-15)  # a spoke along a diameter
        with pytest.warns(SingularConfigurationWarning, match="60"):
            result = it.phi_rate(l1, l2, 0.0, 1.0, c)
        assert result.singular and min(abs(result.c1), abs(result.c2)) < 1e-12 * c * c
        # the locked spoke's rate says nothing about phi-dot: the other one fixes it
        other = l2 if phi > 0 else l1
        other_c = result.c2 if phi > 0 else result.c1
        rates = (0.0, 1.0) if phi > 0 else (1.0, 0.0)
        with pytest.warns(SingularConfigurationWarning):
            result = it.phi_rate(l1, l2, *rates, c)
        assert result.phi_rate == pytest.approx(2 * other / other_c, rel=1e-12)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        l1, l2 = it.lengths_from_phi(math.pi / 3 + 1e-6, c)
        assert not it.phi_rate(l1, l2, 0.0, 1.0, c).singular


# ---------------------------------------------------------------------------------------------
# Figs. 7.10-7.11: the effective range of phi against dense sampling
# ---------------------------------------------------------------------------------------------
GRID = np.linspace(-it.PHI_LIMIT, it.PHI_LIMIT, 400001)
SPACING = GRID[1] - GRID[0]


def _sampled(c, l_min, l_max):
    l1, l2 = it.lengths_from_phi(GRID, c)
    feasible = (l1 >= l_min) & (l1 <= l_max) & (l2 >= l_min) & (l2 <= l_max)
    edges = np.flatnonzero(np.diff(feasible.astype(int)))
    pieces = (len(edges) + int(feasible[0]) + int(feasible[-1])) // 2
    return feasible, pieces


def _check_against_sampling(c, l_min, l_max):
    result = it.phi_range(c, l_min, l_max)
    feasible, pieces = _sampled(c, l_min, l_max)
    inside = result.contains(GRID)
    # every feasible sample is inside the reported range ...
    assert not np.any(feasible & ~inside), (c, l_min, l_max, result)
    # ... and every sample more than a grid step inside a reported piece is feasible
    deep = result.contains(GRID, atol=-2 * SPACING)
    assert not np.any(deep & ~feasible), (c, l_min, l_max, result)
    widths = [hi - lo for lo, hi in result.intervals]
    if all(w > 4 * SPACING for w in widths):
        assert len(result.intervals) == pieces, (c, l_min, l_max, result, pieces)
    for lo, hi in result.intervals:   # the range is symmetric about phi = 0
        assert (-hi, -lo) in [(pytest.approx(a, abs=1e-12), pytest.approx(b, abs=1e-12))
                              for a, b in result.intervals]
    return result


def _expected_kind(c, l_min, l_max):
    """The corrected bounds (docs/errata.md) with the three-piece threshold on l_min."""
    longest = 2 * c / SQRT3
    if l_max < c or l_min > c:
        return "empty"
    if l_max >= longest:
        return "continuous"
    threshold = (l_max - math.sqrt(4 * c * c - 3 * l_max * l_max)) / 2
    return "three pieces" if l_min <= threshold else "continuous"


def test_phi_range_against_dense_sampling_random():
    rng = np.random.default_rng(7)
    kinds = set()
    for _ in range(120):
        c = rng.uniform(2.0, 20.0)
        l_min, l_max = sorted(rng.uniform(0.0, 1.3 * c, 2))
        result = _check_against_sampling(c, l_min, l_max)
        assert result.kind == _expected_kind(c, l_min, l_max), (c, l_min, l_max)
        bounds = it.phi_range_bounds(c, l_max)
        assert bounds.longest == pytest.approx(2 * c / SQRT3, rel=1e-15)
        kinds.add(result.kind)
    assert kinds == {"empty", "continuous", "three pieces"}


@pytest.mark.parametrize("l_min,l_max,kind", [
    (0.0, 30.0, "continuous"),      # l_max >= 2c/sqrt 3: Fig. 7.10(a)
    (4.0, 11.6, "continuous"),
    (0.0, 11.0, "three pieces"),    # c <= l_max < 2c/sqrt 3, small l_min: Fig. 7.10(b)
    (2.0, 11.5, "three pieces"),
    (5.0, 11.0, "continuous"),      # ... but l_min above the threshold 2.459: only the middle
    (0.0, 9.9, "empty"),            # l_max < c: Fig. 7.11(a)
    (10.1, 12.0, "empty"),          # l_min > c: Fig. 7.11(b)
])
def test_phi_range_cases_of_figs_7_10_and_7_11(l_min, l_max, kind):
    assert _check_against_sampling(10.0, l_min, l_max).kind == kind


def test_printed_bounds_of_figs_7_10_are_misprints():
    """Printed: continuous if l_max >= c/sqrt 3; three pieces if c/sqrt 3 >= l_max >= c (an empty
    condition, c/sqrt 3 < c). Counterexamples from sampling; the corrected bound is 2c/sqrt 3."""
    c = 10.0
    l_max = 0.8 * c                           # >= c/sqrt 3 = 5.77, yet the range is empty
    assert l_max >= c / SQRT3 and _sampled(c, 0.0, l_max)[1] == 0
    assert it.phi_range(c, 0.0, l_max).kind == "empty"
    assert _sampled(c, 0.0, 1.1 * c)[1] == 3  # three pieces at c <= l_max < 2c/sqrt 3
    assert _sampled(c, 0.0, 2 * c / SQRT3 + 1e-9)[1] == 1
    assert it.phi_range_bounds(c, 1.1 * c).three_piece_threshold == pytest.approx(
        (11.0 - math.sqrt(400.0 - 363.0)) / 2, rel=1e-14)
    assert it.phi_range_bounds(c, 12.0).three_piece_threshold == -math.inf
    assert it.phi_range_bounds(c, 9.0).three_piece_threshold == -math.inf


def test_phi_range_boundary_cases():
    c = 10.0
    point = it.phi_range(c, c, c)                 # only l1 = l2 = c: the point phi = 0
    assert point.kind == "continuous" and point.intervals == ((0.0, 0.0),)
    assert math.copysign(1.0, point.intervals[0][0]) == 1.0   # no -0.0
    full = it.phi_range(c, 0.0, 2 * c / SQRT3)    # exactly 2c/sqrt 3: continuous
    assert full.kind == "continuous"
    assert full.intervals[0] == pytest.approx((-it.PHI_LIMIT, it.PHI_LIMIT), abs=1e-12)
    assert it.phi_range(c, 0.0, c).kind == "three pieces"   # outer pieces shrink to the arc's ends


# ---------------------------------------------------------------------------------------------
# Eq. 7.17: "1-1: skew" from the 3D contact case
# ---------------------------------------------------------------------------------------------
def test_skew_constraint_on_the_3d_contact_case():
    rng = np.random.default_rng(5)
    for _ in range(50):
        d1, d2 = rng.uniform(4.0, 20.0, 2)
        theta = rng.uniform(-1, 1)
        case = it.contact_case("1-1: skew", theta=theta, left=d2, right=d1)
        left, right = case.contact_points   # P2 (left, d2) and P1 (right, d1)
        e = float(np.linalg.norm(right - left))
        assert abs(it.skew_constraint(d1, d2, e).residual) <= 1e-12 * e * e
        chord = it.skew_chord(e)
        assert it.two_spoke_constraint(d1, d2, chord).residual == pytest.approx(0.0, abs=1e-11 * e * e)
        grad = it.skew_constraint(d1, d2, e).gradient
        h = 1e-6
        f = lambda a, b: it.skew_constraint(a, b, e).residual  # noqa: E731
        assert grad == pytest.approx([(f(d1 + h, d2) - f(d1 - h, d2)) / (2 * h),
                                      (f(d1, d2 + h) - f(d1, d2 - h)) / (2 * h)], rel=1e-6)
        assert abs(it.skew_constraint(d1 + 0.1, d2, e).residual) > 1e-3


# ---------------------------------------------------------------------------------------------
# Eqs. 8.1-8.4 against the explicit 3D construction of "2-2: parallel & unequal"
# ---------------------------------------------------------------------------------------------
AHEAD = -1  # the spoke that touches next when rolling forward (+y) is the slot before


def _stance_points(l, k, j, w, slot=0):
    """Body frame: inner (left) hub at (-w/2, 0, 0), outer at (+w/2, 0, 0); current pair at
    ``slot``, next pair at slot - 1; returns A1, A2, B1, B2 (3-vectors)."""
    hl, hr = np.array([-w / 2, 0.0, 0.0]), np.array([w / 2, 0.0, 0.0])
    s, t = it.spoke_direction(slot % 6), it.spoke_direction((slot + AHEAD) % 6)
    return hl + l * s, hr + k * l * s, hl + j * l * t, hr + k * j * l * t


def _line_intersection(p, u, q, v):
    """Closest points of two lines; returns their midpoint and distance."""
    a = np.array([u, -v]).T
    (s, t), *_ = np.linalg.lstsq(a, q - p, rcond=None)
    x, y = p + s * u, q + t * v
    return (x + y) / 2, float(np.linalg.norm(x - y))


@pytest.mark.parametrize("seed", range(40))
def test_turning_formulas_on_the_3d_construction(seed):
    rng = np.random.default_rng(seed)
    l, w = rng.uniform(5.0, 15.0), rng.uniform(8.0, 24.0)
    k, j = 1 + rng.uniform(0.02, 1.0), (1.0 if seed % 2 else rng.uniform(0.5, 1.5))
    a1, a2, b1, b2 = _stance_points(l, k, j, w)
    # both pivot lines meet the axle line at one point O ...
    o_a, gap_a = _line_intersection(a1, a2 - a1, np.zeros(3), np.array([1.0, 0, 0]))
    o_b, gap_b = _line_intersection(b1, b2 - b1, np.zeros(3), np.array([1.0, 0, 0]))
    assert gap_a < 1e-12 * w and gap_b < 1e-12 * w and np.allclose(o_a, o_b, atol=1e-12 * w)
    o = o_a
    # ... so the four contacts are coplanar: a flat ground exists for every l, k, j
    normal = np.cross(a2 - a1, b1 - a1)
    assert abs(normal @ (b2 - a1)) <= 1e-12 * np.linalg.norm(normal) * w
    step = it.turning_step(l, k, j, geometry=it.Geometry(axle_length=w))
    assert step.e == pytest.approx(np.linalg.norm(a2 - a1), rel=1e-13)
    assert step.g == pytest.approx(np.linalg.norm(a1 - o), rel=1e-12)          # inner radius
    assert k * step.g == pytest.approx(np.linalg.norm(a2 - o), rel=1e-12)      # outer radius
    assert step.f == pytest.approx(np.linalg.norm(b2 - b1), rel=1e-13)
    assert step.h == pytest.approx(np.linalg.norm(b1 - o), rel=1e-12)
    assert step.c == pytest.approx(np.linalg.norm(b1 - a1), rel=1e-13)
    u, v = a1 - o, b1 - o
    angle = math.atan2(np.linalg.norm(np.cross(u, v)), u @ v)
    assert step.heading_change == pytest.approx(angle, rel=1e-11)
    # the heading is normal to the pivot line in the ground plane: same angle
    n = normal / np.linalg.norm(normal)
    head_a, head_b = np.cross(n, a2 - a1), np.cross(n, b2 - b1)
    heading = math.acos(np.clip(head_a @ head_b / np.linalg.norm(head_a) / np.linalg.norm(head_b), -1, 1))
    assert heading == pytest.approx(angle, rel=1e-6)


def _ground_pose(points_body, anchor_body, anchor_world):
    """Rigid map body -> world putting the plane of points_body on z = 0 with anchor_body[0:2]
    (two points of the plane) at anchor_world[0:2] and the hubs above the ground."""
    p, q = anchor_body
    x = (q - p) / np.linalg.norm(q - p)
    n = np.cross(points_body[1] - points_body[0], points_body[2] - points_body[0])
    n /= np.linalg.norm(n)
    if (np.zeros(3) - p) @ n < 0:   # the axle's midpoint above the ground
        n = -n
    body = np.array([x, np.cross(n, x), n]).T
    pw, qw = anchor_world
    xw = (qw - pw) / np.linalg.norm(qw - pw)
    world = np.array([xw, np.cross([0, 0, 1.0], xw), [0, 0, 1.0]]).T
    rotation = world @ body.T
    return rotation, pw - rotation @ p


@pytest.mark.parametrize("l,k", [(12.0, 1.2), (10.0, 1.8), (8.0, 1.05)])
def test_steady_state_turning_rolls_on_concentric_circles(l, k):
    """Simulate n steps of 1-1 / 2-2 parallel & unequal in 3D: each step pivots about the new
    pair until the next one lands. The heading turns by Eq. 8.2's Delta phi per step (to the
    inner side), and every contact lies on the circle of radius g or k g about one O."""
    w, n = 16.0, 7
    step = it.turning_step(l, k)
    a1, a2, b1, b2 = _stance_points(l, k, 1.0, w, slot=0)
    start = (np.zeros(3), np.array([np.linalg.norm(a2 - a1), 0.0, 0.0]))  # A1 at the origin
    rotation, shift = _ground_pose([a1, a2, b1], (a1, a2), start)
    inner, outer = [rotation @ a1 + shift], [rotation @ a2 + shift]
    headings = []
    for i in range(n):
        a1, a2, b1, b2 = _stance_points(l, k, 1.0, w, slot=-i)
        world = [rotation @ x + shift for x in (a1, a2, b1, b2)]
        assert np.allclose([p[2] for p in world], 0.0, atol=1e-10)    # the next pair lands
        assert (rotation @ np.array([-w / 2, 0, 0]) + shift)[2] > 0    # hubs above the ground
        inner.append(world[2])
        outer.append(world[3])
        pivot = world[1] - world[0]
        headings.append(math.atan2(pivot[1], pivot[0]))
        # pivot about the new pair: the next stance's plane onto the ground, B1 B2 kept
        nxt = _stance_points(l, k, 1.0, w, slot=-i - 1)
        rotation, shift = _ground_pose([nxt[0], nxt[1], nxt[2]], (nxt[0], nxt[1]), (world[2], world[3]))
    turns = np.diff(np.unwrap(headings))
    assert np.allclose(turns, step.heading_change, rtol=1e-10)      # Eq. 8.2 per step
    assert np.all(turns > 0)                                          # toward the inner (left) side
    centre, _ = _line_intersection(inner[0], outer[0] - inner[0], inner[-1], outer[-1] - inner[-1])
    assert np.allclose(np.linalg.norm(np.array(inner) - centre, axis=1), step.g, rtol=1e-10)
    assert np.allclose(np.linalg.norm(np.array(outer) - centre, axis=1), k * step.g, rtol=1e-10)


def test_eq_8_4_reduces_to_8_2_and_j_changes_the_radius():
    for l, k in ((12.0, 1.2), (6.0, 3.0)):
        equal = it.turning_step(l, k)
        near = it.turning_step(l, k, j=1 + 1e-9)
        assert near.heading_change == pytest.approx(equal.heading_change, rel=1e-8)
        assert (equal.f, equal.h, equal.c) == (equal.e, equal.g, l)
        other = it.turning_step(l, k, j=0.8)
        assert other.h < equal.g and other.heading_change != pytest.approx(equal.heading_change)
        assert other.h == pytest.approx(it.turning_step(0.8 * l, k).g, rel=1e-13)  # Eq. 8.3


def test_turning_ratio_round_trip_and_limit():
    for l in (6.0, 12.0):
        for k in (1.001, 1.2, 2.0, 10.0):
            step = it.turning_step(l, k)
            ratio, radius = it.turning_ratio(l, step.heading_change)
            assert ratio == pytest.approx(k, rel=1e-10) and radius == pytest.approx(step.g, rel=1e-12)
    assert it.turning_step(12.0, 1e6).heading_change < math.pi / 3    # the limit is 60 deg
    with pytest.raises(ValueError, match="heading_change"):
        it.turning_ratio(12.0, math.pi / 3)


# ---------------------------------------------------------------------------------------------
# The steering planner
# ---------------------------------------------------------------------------------------------
ENTRY_LEFT = ["1-1: parallel & equal", "2-1: parallel & equal", "1-1: skew",
              "1-2: parallel & unequal", "1-1: parallel & unequal"]
EXIT_LEFT = ["2-1: parallel & unequal", "1-1: skew", "1-2: parallel & equal", "1-1: parallel & equal"]


def _mirror(name):
    m = re.match(r"(\d)-(\d)(.*)", name)
    return f"{m.group(2)}-{m.group(1)}{m.group(3)}"


@pytest.mark.parametrize("degrees", [5.0, 30.0, 90.0, 200.0, -45.0, -360.0])
def test_plan_turn_reaches_the_heading_with_legal_stances(degrees):
    target = math.radians(degrees)
    plan = it.plan_turn(target, 12.0, l_max=20.0)
    assert plan.direction == ("left" if degrees > 0 else "right")
    step = it.turning_step(plan.inner_length, plan.ratio)
    assert plan.steps * step.heading_change == pytest.approx(abs(target), rel=1e-12)
    assert plan.radius == pytest.approx(step.g, rel=1e-12)
    assert plan.outer_length <= 20.0 * (1 + 1e-12)
    # the fewest steps: one fewer would need the outer spoke beyond l_max
    if plan.steps > 1:
        assert abs(target) / (plan.steps - 1) > it.turning_step(12.0, 20.0 / 12.0).heading_change
    names = [s.name for s in plan.stances]
    steady = ["2-2: parallel & unequal", "1-1: parallel & unequal"] * plan.steps
    expected = ENTRY_LEFT + steady + EXIT_LEFT
    if degrees < 0:
        expected = [_mirror(x) for x in expected]
    assert names == expected
    for stance in plan.stances:   # every stance, built from its contacts, has its name
        case = stance.contact_case()
        assert case.name == stance.name and case.coplanar
    assert plan.stances[-1].heading == pytest.approx(target, rel=1e-12)
    # the turning centre is on the side of the shorter spokes: 2-2 stances have inner = shorter
    for stance in plan.stances:
        if stance.name == "2-2: parallel & unequal":
            shorter = stance.left if degrees > 0 else stance.right
            longer = stance.right if degrees > 0 else stance.left
            assert all(a[1] < b[1] for a, b in zip(shorter, longer))
    assert plan.assumptions == it.PLAN_ASSUMPTIONS and "heading-neutral" in " ".join(plan.assumptions)


def test_plan_turn_options():
    wide = it.plan_turn(math.radians(40), 12.0, l_max=20.0, steps=8)
    tight = it.plan_turn(math.radians(40), 12.0, l_max=20.0)
    assert wide.steps == 8 and wide.ratio < tight.ratio and wide.radius > tight.radius
    bare = it.plan_turn(math.radians(40), 12.0, entry=False, exit=False)
    assert [s.name for s in bare.stances][0] == "1-1: parallel & unequal"
    assert len(bare.stances) == 1 + 2 * bare.steps
    straight = it.plan_turn(0.0)
    assert straight.steps == 0 and [s.name for s in straight.stances] == ["1-1: parallel & equal"]
    assert "left turn" in tight.summary() and "2-2: parallel & unequal" in tight.summary()


@pytest.mark.parametrize("kwargs,match", [
    ({"heading_change": float("nan")}, "heading_change"),
    ({"heading_change": 1.0, "spoke_length": -1.0}, "spoke_length"),
    ({"heading_change": 1.0, "spoke_length": 20.0, "l_max": 20.0}, "spoke_length"),
    ({"heading_change": 1.0, "spoke_length": 12.0, "l_max": 30.0}, "l_max"),
    ({"heading_change": 1.0, "spoke_length": 12.0, "l_min": 13.0}, "spoke_length"),
    ({"heading_change": 1.0, "walking_length": 25.0}, "walking_length"),
    ({"heading_change": math.radians(90), "steps": 1}, "steps"),
    ({"heading_change": 0.0, "steps": 3}, "steps"),
])
def test_plan_turn_bad_input(kwargs, match):
    with pytest.raises(ValueError, match=match):
        it.plan_turn(**kwargs)


# ---------------------------------------------------------------------------------------------
# Bad input: every wrapper names its argument; the C statuses agree
# ---------------------------------------------------------------------------------------------
NAN = float("nan")


@pytest.mark.parametrize("call,match", [
    (lambda: it.lengths_from_phi(NAN, 10.0), "phi"),
    (lambda: it.lengths_from_phi([0.0, NAN], 10.0), "phi"),
    (lambda: it.lengths_from_phi(2.1, 10.0), "phi"),
    (lambda: it.lengths_from_phi("x", 10.0), "phi"),
    (lambda: it.lengths_from_phi(0.0, 0.0), "c"),
    (lambda: it.lengths_from_phi(0.0, -1.0), "c"),
    (lambda: it.phi_from_lengths(NAN, 10.0, 10.0), "l1"),
    (lambda: it.phi_from_lengths(10.0, -1.0, 10.0), "l2"),
    (lambda: it.phi_from_lengths(10.0, 10.0, NAN), "c"),
    (lambda: it.phi_from_lengths(10.0, 10.0, 10.0, tolerance=-1.0), "tolerance"),
    (lambda: it.phi_from_lengths([1.0, 2.0], [1.0, 2.0, 3.0], 10.0), "broadcast"),
    (lambda: it.phi_rate(10.0, 10.0, NAN, 0.0, 10.0), "l1_rate"),
    (lambda: it.phi_rate(10.0, 10.0, 0.0, float("inf"), 10.0), "l2_rate"),
    (lambda: it.phi_rate(10.0, 12.0, 0.0, 0.0, 10.0), "Eq. 7.12"),
    (lambda: it.phi_range(10.0, 5.0, 4.0), "l_max"),
    (lambda: it.phi_range(10.0, -1.0, 4.0), "l_min"),
    (lambda: it.phi_range(0.0, 1.0, 4.0), "c"),
    (lambda: it.phi_range_bounds(10.0, NAN), "l_max"),
    (lambda: it.axle_circle(-1.0), "c"),
    (lambda: it.axle_circle(1.0, NAN), "phi"),
    (lambda: it.two_spoke_constraint(-1.0, 1.0, 1.0), "l1"),
    (lambda: it.skew_constraint(1.0, 1.0, 0.0), "e"),
    (lambda: it.skew_chord(10.0), "shorter than the axle"),
    (lambda: it.skew_chord(20.0, geometry=object()), "geometry"),
    (lambda: it.turning_step(12.0, 1.0), "k"),
    (lambda: it.turning_step(12.0, 0.5), "k"),
    (lambda: it.turning_step(0.0, 1.2), "l"),
    (lambda: it.turning_step(12.0, 1.2, j=0.0), "j"),
    (lambda: it.turning_step(12.0, NAN), "k"),
    (lambda: it.turning_ratio(12.0, -0.1), "heading_change"),
])
def test_wrappers_reject_bad_input(call, match):
    with pytest.raises(ValueError, match=match):
        call()


def test_c_statuses_for_bad_input():
    from parloco_gen._core import ffi, lib
    out = ffi.new("double[6]")
    n = ffi.new("int *")
    phi = ffi.new("double *")
    assert lib.parloco_impass_lengths_from_phi(NAN, 1.0, out) == lib.PARLOCO_BAD_INPUT
    assert math.isnan(out[0]) and math.isnan(out[3])
    assert lib.parloco_impass_lengths_from_phi(2.2, 1.0, out) == lib.PARLOCO_UNREACHABLE
    assert lib.parloco_impass_lengths_from_phi(0.0, 1.0, ffi.NULL) == lib.PARLOCO_BAD_INPUT
    assert lib.parloco_impass_phi_from_lengths(1.0, 1.2, 1.0, 1e-9, phi, ffi.NULL) == lib.PARLOCO_NO_SOLUTION
    assert math.isnan(phi[0])
    assert lib.parloco_impass_phi_range(1.0, NAN, 2.0, out, n) == lib.PARLOCO_BAD_INPUT and n[0] == 0
    assert lib.parloco_impass_phi_range(1.0, 0.0, 2.0, out, ffi.NULL) == lib.PARLOCO_BAD_INPUT
    assert lib.parloco_impass_turning_step(1.0, 1.0, 1.0, out) == lib.PARLOCO_BAD_INPUT
    assert math.isnan(out[0])
    assert lib.parloco_impass_turning_step_general(1.0, 2.0, -1.0, 1.0, out) == lib.PARLOCO_BAD_INPUT
    assert lib.parloco_impass_turning_ratio(1.0, 1.1, 1.0, out) == lib.PARLOCO_UNREACHABLE
    assert lib.parloco_impass_skew_chord(1.0, 2.0, phi) == lib.PARLOCO_NO_SOLUTION
    status = np.empty(2, dtype=np.intc)
    angles = np.array([0.0, 3.0])
    lengths = np.empty(8)
    from parloco_gen._arrays import double_ptr, int_ptr
    assert lib.parloco_impass_lengths_from_phi_batch(2, double_ptr(angles), 1.0, double_ptr(lengths),
                                                     int_ptr(status)) == lib.PARLOCO_OK
    assert list(status) == [lib.PARLOCO_OK, lib.PARLOCO_UNREACHABLE]


def test_python_constants_match_the_header():
    header = (ROOT / "generated" / "parloco_impass_topology.h").read_text()
    limit = float(re.search(r"#define PARLOCO_IMPASS_PHI_LIMIT (\S+)", header).group(1))
    tolerance = float(re.search(r"#define PARLOCO_IMPASS_SINGULAR_TOLERANCE (\S+)", header).group(1))
    assert limit == it.PHI_LIMIT and abs(limit - 2 * math.pi / 3) <= 5e-16
    assert tolerance == it.SINGULAR_TOLERANCE


def test_demo_prints_and_reproduces_the_ch7_examples(capsys):
    from parloco_gen import cli
    assert cli._demo_ch7_mobility() is True
    assert cli._demo_sec_7_2_2() is True
    out = capsys.readouterr().out
    assert "Ch. 7  IMPASS mobility" in out and out.count(" ok ") >= 19
    assert "MISMATCH" not in out and "+ 16 + 3 - 0 = 0" in out
