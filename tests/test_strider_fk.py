"""STriDER forward displacement (Sec. 2.3): Table 3.4, every sensing case, the 16th-order
polynomial against exact arithmetic, round trips, counts, fault detection, bad input."""
import itertools
import math

import mpmath
import numpy as np
import pytest
import sympy as sp
from hypothesis import given
from hypothesis import strategies as st

from derive.robots import strider_fk as derivation
from parloco_gen import Status, strider
from parloco_gen._arrays import double_ptr
from parloco_gen._core import ffi, lib

import strider_constructions as build
from parloco_gen.thesis_examples import (
    TABLE_3_1,
    TABLE_3_2,
    TABLE_3_4_DEG,
    TABLE_3_4_POSE_ROW,
    TABLE_3_4_PRECISION_DEG,
    TABLE_3_4_STABLE,
    TABLE_3_4_TOTAL,
    TABLE_3_4_UNSENSED,
)


def _sides(feet):
    feet = np.asarray(feet, dtype=float)
    return np.array([np.linalg.norm(feet[0] - feet[1]), np.linalg.norm(feet[1] - feet[2]),
                     np.linalg.norm(feet[2] - feet[0])])


def _table_3_1_pose():
    return strider.body_pose(TABLE_3_1["roll"], TABLE_3_1["pitch"], TABLE_3_1["yaw"], TABLE_3_1["position"])


def _wrapped(a, b):
    return np.abs((np.asarray(a) - np.asarray(b) + math.pi) % (2 * math.pi) - math.pi)


def _table_3_4_inputs():
    """Full-precision Table 3.3 angles (from Tables 3.1-3.2) and the rounded Table 3.2 sides."""
    joints = strider.inverse_displacement(_table_3_1_pose(), TABLE_3_2, knee="down")
    mask = np.ones((3, 3), dtype=bool)
    for leg, joint in TABLE_3_4_UNSENSED:
        mask[leg, joint] = False
    return joints, mask, _sides(TABLE_3_2)


def _unsensed_angles(solution):
    return np.degrees([solution.joints[leg, joint] for leg, joint in TABLE_3_4_UNSENSED])


def _match_rows(solutions, rows, tolerance):
    """Index of the solution matching each printed row (wrapped degrees), or None."""
    matches = []
    for row in rows:
        found = [k for k, s in enumerate(solutions)
                 if np.all(np.abs((_unsensed_angles(s) - row + 180.0) % 360.0 - 180.0) <= tolerance)]
        matches.append(found[0] if len(found) == 1 else None)
    return matches


def test_table_3_4():
    joints, mask, sides = _table_3_4_inputs()
    np.testing.assert_allclose(sides, [1.240111, 1.24, 1.240111], atol=5e-7)
    result = strider.forward_displacement(joints, mask, base_sides=sides)
    assert result.case == "2-2-2"
    assert result.total == TABLE_3_4_TOTAL
    assert len(result.solutions) == 6, "16 complex solutions, exactly 6 real (Sec. 3.2)"
    matches = _match_rows(result.solutions, TABLE_3_4_DEG, TABLE_3_4_PRECISION_DEG)
    assert None not in matches and len(set(matches)) == 6, (
        f"rows {matches}; computed {[_unsensed_angles(s).round(4).tolist() for s in result.solutions]}")
    for row, index in enumerate(matches):
        assert result.solutions[index].stable == TABLE_3_4_STABLE[row], f"row {row + 1} stability"
        assert result.solutions[index].residual < 1e-9
    pose_solution = result.solutions[matches[TABLE_3_4_POSE_ROW]]
    np.testing.assert_allclose(pose_solution.pose, _table_3_1_pose(), atol=1e-9)
    np.testing.assert_allclose(pose_solution.joints, joints, atol=1e-9)
    np.testing.assert_allclose(pose_solution.feet, TABLE_3_2, atol=1e-9)


def test_table_3_4_row_1_printed_sign_is_not_a_solution():
    """Erratum: row 1's printed theta32 = +100.922 does not close the loops."""
    joints, mask, sides = _table_3_4_inputs()
    printed = joints.copy()
    printed[0, 0], printed[1, 1], printed[2, 2] = np.radians([174.937, 100.922, 138.802])
    feet = strider.feet_from_joints(printed, np.eye(4))
    assert np.max(np.abs(_sides(feet) - sides)) > 0.5
    corrected = printed.copy()
    corrected[1, 1] = np.radians(-100.922)
    assert np.max(np.abs(_sides(strider.feet_from_joints(corrected, np.eye(4))) - sides)) < 1e-4


# ---- The polynomial against exact arithmetic ----

def _exact_circles(joints, unsensed, geometry_row):
    """Each leg's circle (Q, A, B) from the SymPy derivation at 40 digits, as exact rationals."""
    from derive.robots import strider as leg_derivation

    circles = []
    for leg in range(3):
        centre, a, b = derivation.foot_circle(unsensed[leg])
        values = dict(zip(leg_derivation.LEG_GEOMETRY, geometry_row[leg]))
        values.update({j: joints[leg, k] for k, j in enumerate(leg_derivation.JOINTS) if k != unsensed[leg]})
        exprs = list(centre) + list(a) + list(b)
        with mpmath.workdps(40):
            function = sp.lambdify(list(values), exprs, modules="mpmath")
            numbers = function(*[mpmath.mpf(float(v)) for v in values.values()])
        circles.append([sp.Rational(str(mpmath.nstr(v, 40))) for v in numbers])
    return circles


def _exact_polynomial(circles, sides):
    """Degree-16 coefficients in exact rationals via SymPy's own resultant (independent of the
    generated program): Res_t2(E1, Res_t3(E2, E3))."""
    t1, t2, t3 = sp.symbols("t1 t2 t3")
    ts = (t1, t2, t3)
    polys = []
    for i, j, d in ((0, 1, sides[0]), (1, 2, sides[1]), (2, 0, sides[2])):
        ci = (circles[i][0:3], circles[i][3:6], circles[i][6:9])
        cj = (circles[j][0:3], circles[j][3:6], circles[j][6:9])
        q = derivation.loop_q(ci, cj, sp.Rational(str(d)))
        a = derivation.loop_a_from_q(q)
        polys.append(sum(a[3 * m + n] * ts[i] ** m * ts[j] ** n for m in range(3) for n in range(3)))
    r = sp.resultant(sp.Poly(polys[1], t3), sp.Poly(polys[2], t3))
    final = sp.resultant(sp.Poly(polys[0], t2), sp.Poly(r.as_expr(), t2))
    return [final.as_expr().coeff(t1, k) for k in range(17)]


@pytest.mark.parametrize("unsensed", list(itertools.product(range(3), repeat=3)))
def test_polynomial_coefficients_and_roots_against_exact_arithmetic(unsensed):
    """Every one of the 27 choices of unsensed joints, each at its own random configuration;
    all but the first with a random geometry (L1 > 0, per-leg theta1)."""
    rng = np.random.default_rng(sum(u * 3**k for k, u in enumerate(unsensed)))
    if unsensed == (0, 0, 0):
        geometry = strider.Geometry()
    else:
        geometry = strider.Geometry(L0=rng.uniform(0.05, 0.2), L1=rng.uniform(0.0, 0.05),
                                    L2=rng.uniform(0.05, 0.2), L3=rng.uniform(0.4, 0.8),
                                    L4=rng.uniform(0.9, 1.5), theta1=tuple(rng.uniform(-0.3, 0.3, 3)))
    joints = np.column_stack([rng.uniform(-0.5, 0.5, 3), rng.uniform(0.4, 1.0, 3), rng.uniform(-1.2, -0.5, 3)])
    unsensed = np.array(unsensed)
    sides = _sides(strider.feet_from_joints(joints, np.eye(4), geometry))
    computed = strider.fk_polynomial(joints, unsensed, geometry, sides)
    circles = _exact_circles(joints, unsensed, geometry.per_leg())
    exact = np.array([float(c) for c in _exact_polynomial(circles, [float(s) for s in sides])])
    scale = exact / np.linalg.norm(exact) * np.linalg.norm(computed)  # same polynomial up to a factor
    if np.dot(scale, computed) < 0:
        scale = -scale
    # the solve's circles come from the legs' product-of-exponentials model (parloco_stance):
    # worst case (2, 0, 1) 1.5e-13, where the thesis-form closed-form circles gave 8.2e-14
    assert np.linalg.norm(computed - scale) <= 3e-13 * np.linalg.norm(scale), (computed, scale)
    # roots of the computed polynomial within 1e-6 of the exact polynomial's roots
    with mpmath.workdps(50):
        exact_roots = mpmath.polyroots([mpmath.mpf(float(c)) for c in exact[::-1]], maxsteps=400, extraprec=400)
    re, im, n = np.empty(16), np.empty(16), ffi.new("int *")
    lib.parloco_poly_roots(16, double_ptr(computed), double_ptr(re), double_ptr(im), n)
    for root in (complex(z) for z in exact_roots):
        distance = min(abs(complex(re[k], im[k]) - root) for k in range(n[0]))
        assert distance <= 1e-6 * max(1.0, abs(root)), (root, distance)


def test_the_generated_program_equals_the_symbolic_determinant():
    """The degree-16 program (the resultant from E1's roots, Newton's identities) and the
    determinant's grouped expansion both evaluate the expanded 6x6 determinant exactly
    (rationals)."""
    from derive.kinematics.elimination import evaluate_program

    p, r, det = derivation.sylvester_determinant()
    rng = np.random.default_rng(5)
    values = {str(s): [sp.Rational(int(v), 7) for v in rng.integers(-20, 20, 3)] for s in p}
    values.update({str(s): [sp.Rational(int(v), 11) for v in rng.integers(-20, 20, 5)] for s in r})
    t = sp.Symbol("t")
    as_poly = {name: sum(c * t**k for k, c in enumerate(cs)) for name, cs in values.items()}
    expected = sp.Poly(sp.expand(det.subs({s: as_poly[str(s)] for s in (*p, *r)})), t).all_coeffs()[::-1]
    for program in (derivation.degree16_program(), derivation.degree16_determinant_program()):
        got = evaluate_program(program, values)
        assert [sp.nsimplify(x) for x in got] == list(expected) + [0] * (len(got) - len(expected))
    assert derivation.degree16_program().flops() < derivation.degree16_determinant_program().flops()


def test_the_factored_resultant_grid_equals_the_expanded_resultant():
    """R(t1, t2) as convolutions of the 2x2 minors is Res_{t3}(E2, E3) expanded, coefficient by
    coefficient (symbolically)."""
    a2 = sp.symbols("a2_0:9", real=True)
    a3 = sp.symbols("a3_0:9", real=True)
    factored = derivation.resultant_grid(a2, a3)
    expanded = derivation.resultant_grid_expanded(a2, a3)
    assert len(factored) == len(expanded) == 25
    for k, (f, e) in enumerate(zip(factored, expanded)):
        assert sp.expand(f - e) == 0, k


def test_eq_2_17_as_printed():
    """The a_jk the derivation produces are Eqs. 2.17.1-9."""
    q = sp.symbols("q1:10")
    a = derivation.loop_a_from_q(q)
    printed = {
        (0, 0): q[0] + q[4] + q[6] + q[8], (0, 1): 2 * (q[1] + q[7]), (0, 2): -q[0] + q[4] - q[6] + q[8],
        (1, 0): 2 * (q[2] + q[5]), (1, 1): 4 * q[3], (1, 2): -2 * (q[2] - q[5]),
        (2, 0): -q[0] - q[4] + q[6] + q[8], (2, 1): -2 * (q[1] - q[7]), (2, 2): q[0] - q[4] - q[6] + q[8],
    }
    for (j, k), expected in printed.items():
        assert sp.expand(a[3 * j + k] - expected) == 0, (j, k)


# ---- Every sensing case: round trips ----

MASKS = build.sensing_masks()
_random_configuration = build.random_configuration


def _check_round_trip(geometry, joints, mask):
    feet_body = strider.feet_from_joints(joints, np.eye(4), geometry)
    sides = _sides(feet_body)
    result = strider.forward_displacement(np.where(mask, joints, np.nan), mask, geometry, sides)
    assert result.status == Status.OK, (result.case, mask.astype(int).tolist(), result.closest)
    assert 1 <= len(result.solutions) <= result.total
    found = False
    for s in result.solutions:
        assert s.residual < 1e-9
        assert np.all(_wrapped(s.joints[mask], joints[mask]) < 1e-12), "sensed angles reproduced"
        feet = strider.feet_from_joints(s.joints, np.eye(4), geometry)
        assert np.max(np.abs(_sides(feet) - sides)) < 1e-9, "the loops close"
        found |= bool(np.all(_wrapped(s.joints, joints) < 1e-8))
    assert found, f"the true joints are among the {len(result.solutions)} solutions ({result.case})"
    return result


@pytest.mark.parametrize("index", range(len(MASKS)))
def test_every_sensing_mask_recovers_the_configuration(index):
    mask = MASKS[index]
    rng = np.random.default_rng(100 + index)
    for _ in range(3):
        geometry, joints = _random_configuration(rng)
        result = _check_round_trip(geometry, joints, mask)
        # the true pose (base frame of Eqs. 2.9-2.11) is one of the solutions' poses
        reference = strider.forward_displacement(joints, np.ones((3, 3), bool), geometry).solutions[0].pose
        assert any(np.max(np.abs(s.pose - reference)) < 1e-8 for s in result.solutions)


@given(st.integers(0, len(MASKS) - 1), st.integers(0, 2**32 - 1))
def test_round_trip_random_masks_and_geometries(index, seed):
    geometry, joints = _random_configuration(np.random.default_rng(seed))
    _check_round_trip(geometry, joints, MASKS[index])


def _multistart_torus_solutions(geometry, joints, sides, starts=16):
    """Independent count for 3-3-1 with theta23, theta43 unsensed: Newton (numerical Jacobian)
    from a grid of starts on the two base-side equations, distinct converged points."""
    def residual(x):
        q = joints.copy()
        q[2, 0], q[2, 2] = x
        feet = strider.feet_from_joints(q, np.eye(4), geometry)
        return np.array([np.linalg.norm(feet[2] - feet[0]) - sides[2],
                         np.linalg.norm(feet[2] - feet[1]) - sides[1]])

    found = []
    for a in np.linspace(-math.pi, math.pi, starts, endpoint=False):
        for b in np.linspace(-math.pi, math.pi, starts, endpoint=False):
            x = np.array([a, b])
            for _ in range(40):
                f = residual(x)
                jac = np.column_stack([(residual(x + h) - f) / 1e-7 for h in np.eye(2) * 1e-7])
                try:
                    x = x - np.linalg.solve(jac, f)
                except np.linalg.LinAlgError:
                    break
            if np.max(np.abs(residual(x))) < 1e-10:
                x = (x + math.pi) % (2 * math.pi) - math.pi
                if not any(np.max(_wrapped(x, y)) < 1e-6 for y in found):
                    found.append(x)
    return len(found)


def test_torus_counts_four_real_near_the_prototype_and_match_an_independent_count():
    rng = np.random.default_rng(11)
    mask = np.ones((3, 3), dtype=bool)
    mask[2] = [False, True, False]  # theta23, theta43 unsensed: the torus locus
    base_joints, _, _ = _table_3_4_inputs()
    counts = []
    for trial in range(6):
        joints = base_joints + rng.uniform(-0.1, 0.1, (3, 3))
        sides = _sides(strider.feet_from_joints(joints, np.eye(4)))
        result = strider.forward_displacement(joints, mask, base_sides=sides)
        assert result.total == 8
        counts.append(len(result.solutions))
        if trial < 2:
            assert counts[-1] == _multistart_torus_solutions(strider.Geometry(), joints, sides)
    assert counts.count(4) >= 5, counts
    rng = np.random.default_rng(12)
    geometry, joints = _random_configuration(rng)  # away from the prototype: 2 or 4
    sides = _sides(strider.feet_from_joints(joints, np.eye(4), geometry))
    assert (len(strider.forward_displacement(joints, mask, geometry, sides).solutions)
            == _multistart_torus_solutions(geometry, joints, sides))


def test_2_2_2_has_sixteen_solutions_in_total():
    rng = np.random.default_rng(13)
    for _ in range(10):
        geometry, joints = _random_configuration(rng)
        sides = _sides(strider.feet_from_joints(joints, np.eye(4), geometry))
        mask = np.ones((3, 3), dtype=bool)
        mask[[0, 1, 2], rng.integers(0, 3, 3)] = False
        result = strider.forward_displacement(joints, mask, geometry, sides)
        assert result.total == 16 and len(result.solutions) % 2 == 0, len(result.solutions)


def _side_errors(solution, geometry, sides):
    body_feet = strider.feet_from_joints(solution.joints, np.eye(4), geometry)
    return [abs(np.linalg.norm(body_feet[k] - body_feet[(k + 1) % 3]) - sides[k]) for k in range(3)]


def test_residuals_and_stability_follow_from_each_solution():
    """Each solution's residual (the largest base-side error) and stability (the body above the
    base plane, projecting inside the base triangle) recomputed in numpy from its joints, pose and
    feet. The solver takes both without branches on the data (a maximum with a NaN flag; all
    three side tests combined): a wrong maximum or side test shows here. Stability on random
    2-2-2 stances and unsensed joints (solutions within 1e-9 m of a triangle side or of the base
    plane left out: their stability is a matter of rounding); the residual also on noisy fully
    sensed readings (3-3-3), whose best fits miss the sides by up to millimetres (2-2-2 closes
    them to rounding level)."""
    rng = np.random.default_rng(29)
    checked = stable = 0
    for _ in range(40):
        geometry, joints = _random_configuration(rng)
        sides = _sides(strider.feet_from_joints(joints, np.eye(4), geometry))
        mask = np.ones((3, 3), dtype=bool)
        mask[[0, 1, 2], rng.integers(0, 3, 3)] = False
        for s in strider.forward_displacement(joints, mask, geometry, sides).solutions:
            assert abs(s.residual - max(_side_errors(s, geometry, sides))) <= 1e-12
            x, y, z = s.pose[:3, 3]
            turns = [(s.feet[(k + 1) % 3, 0] - s.feet[k, 0]) * (y - s.feet[k, 1])
                     - (s.feet[(k + 1) % 3, 1] - s.feet[k, 1]) * (x - s.feet[k, 0]) for k in range(3)]
            sizes = [np.linalg.norm(s.feet[(k + 1) % 3, :2] - s.feet[k, :2]) for k in range(3)]
            if abs(z) <= 1e-9 or min(abs(t) / d for t, d in zip(turns, sizes)) <= 1e-9:
                continue
            checked += 1
            stable += s.stable
            assert s.stable == (z > 0.0 and min(turns) > 0.0), (s.pose.tolist(), s.feet.tolist())
        noisy = joints + rng.uniform(-1e-3, 1e-3, (3, 3))
        for s in strider.forward_displacement(noisy, np.ones((3, 3), dtype=bool), geometry, sides,
                                              tolerance=1.0).solutions:
            errors = _side_errors(s, geometry, sides)
            assert max(errors) > 1e-6 and abs(s.residual - max(errors)) <= 1e-12, (s.residual, errors)
    assert checked >= 100 and 0 < stable < checked, (checked, stable)  # (186 and 19 with this seed)


def test_2_2_2_roots_in_a_cluster_each_give_their_solution():
    """Real roots of the 16th-order polynomial closer than 1e-2 (1 + |t|) to one another (Table
    3.4 has four such): the solver tries the spread starts only when the starts from the roots
    themselves found fewer solutions in the cluster than it has roots. Each simple real root is
    one solution, so the count must equal the number of real roots (numpy.roots on the same
    coefficients); polynomials with a complex pair near the real axis are left out (there the
    count of real roots is what the solver has to decide)."""
    rng = np.random.default_rng(21)
    clustered = 0
    for _ in range(150):
        joints = np.column_stack([rng.uniform(-0.6, 0.6, 3), rng.uniform(0.3, 1.2, 3), -rng.uniform(0.4, 1.6, 3)])
        sides = _sides(strider.feet_from_joints(joints, np.eye(4)))
        unsensed = rng.integers(0, 3, 3)
        roots = np.roots(strider.fk_polynomial(joints, unsensed, None, sides)[::-1])
        scale = 1.0 + np.abs(roots.real)
        real = np.abs(roots.imag) <= 1e-7 * scale
        if np.any(~real & (np.abs(roots.imag) <= 1e-2 * scale)):
            continue
        values = np.sort(roots.real[real])
        if not np.any(np.diff(values) <= 1e-2 * (1.0 + np.abs(values[1:]))):
            continue
        clustered += 1
        mask = np.ones((3, 3), dtype=bool)
        mask[[0, 1, 2], unsensed] = False
        result = strider.forward_displacement(joints, mask, base_sides=sides)
        assert len(result.solutions) == int(real.sum()), (joints.tolist(), unsensed.tolist(), values)
        assert any(np.max(np.abs(_wrapped(s.joints, joints))) <= 1e-8 for s in result.solutions)
    assert clustered >= 10, clustered  # the sample holds clustered roots (22 with this seed)


def test_batch_equals_single_calls():
    joints, mask, sides = _table_3_4_inputs()
    batch_joints = np.stack([joints, joints + 0.01, joints])
    batch = strider.forward_displacement(batch_joints, mask, base_sides=sides)
    assert batch.count.shape == (3,) and batch.poses.shape == (3, 16, 4, 4)
    for k in range(3):
        single = strider.forward_displacement(batch_joints[k], mask, base_sides=sides)
        assert batch.count[k] == len(single.solutions)
        for s, solution in enumerate(single.solutions):
            np.testing.assert_array_equal(batch.joints[k, s], solution.joints)
            np.testing.assert_array_equal(batch.result(k).solutions[s].pose, solution.pose)


def test_batch_flags_a_bad_item_instead_of_raising_and_pads_with_nan():
    joints, mask, sides = _table_3_4_inputs()
    batch_joints = np.stack([joints, joints, joints, joints])
    batch_joints[1, 0, 1] = np.nan   # a sensed reading NaN
    batch_joints[2, 1, 2] = 1e9      # beyond PARLOCO_STRIDER_MAX_READING
    batch_joints[3, 0, 0] = np.nan   # an unsensed entry: ignored
    batch = strider.forward_displacement(batch_joints, mask, base_sides=sides)
    assert batch.status.tolist() == [Status.OK, Status.BAD_INPUT, Status.BAD_INPUT, Status.OK]
    assert batch.count.tolist() == [6, 0, 0, 6]
    for k in range(4):  # nothing but NaN beyond each item's solutions
        assert np.isnan(batch.poses[k, batch.count[k]:]).all()
        assert np.isnan(batch.joints[k, batch.count[k]:]).all()
        assert np.isnan(batch.residuals[k, batch.count[k]:]).all()
        assert not batch.stable[k, batch.count[k]:].any()
    with pytest.raises(ValueError, match="NaN or inf"):  # the single call still raises
        strider.forward_displacement(batch_joints[1], mask, base_sides=sides)


@pytest.mark.parametrize("tolerance", [1e-6, 1e-4])
@pytest.mark.parametrize("knee", [-1.5e-6, 3.4e-7, 0.0, 2e-3])
def test_near_straight_legs_count_each_solution_once(tolerance, knee):
    """Near a straight knee both knee branches of a foot lie within the near-miss window of the
    sensed reading: each solution once, never more solutions than the count over the complex
    numbers (n_solutions <= n_total; the 0.05 rad window with every branch kept gave 8 of 4)."""
    joints = np.array([[0.1, 0.6, -0.8], [-0.2, 0.5, -0.7], [0.13, 0.81, knee]])
    sides = _sides(strider.feet_from_joints(joints, np.eye(4)))
    for sensed_joint in range(3):  # 3-3-1 with the ring, torus and sphere of leg 3
        mask = np.ones((3, 3), dtype=bool)
        mask[2] = [k == sensed_joint for k in range(3)]
        result = strider.forward_displacement(joints, mask, base_sides=sides, tolerance=tolerance)
        assert len(result.solutions) <= result.total, (sensed_joint, len(result.solutions), result.total)
        for a, b in itertools.combinations(result.solutions, 2):  # distinct joint sets
            assert np.max(np.abs(_wrapped(a.joints, b.joints))) > 1e-9, sensed_joint


# ---- Bad input and inconsistent readings ----

def test_too_few_sensed_or_a_leg_without_sensors():
    joints, _, sides = _table_3_4_inputs()
    five = np.array([[1, 1, 0], [1, 1, 0], [1, 0, 0]], dtype=bool)
    with pytest.raises(ValueError, match="at least six"):
        strider.forward_displacement(joints, five, base_sides=sides)
    none = np.array([[1, 1, 1], [1, 1, 1], [0, 0, 0]], dtype=bool)
    with pytest.raises(ValueError, match=r"leg\(s\) \[3\]"):
        strider.forward_displacement(joints, none, base_sides=sides)
    with pytest.raises(ValueError, match="base_sides"):
        strider.forward_displacement(joints, np.ones((3, 3), bool) & ~np.eye(3, dtype=bool))
    with pytest.raises(ValueError, match="triangle"):
        strider.forward_displacement(joints, np.ones((3, 3), bool), base_sides=[1.0, 1.0, 3.0])
    with pytest.raises(ValueError, match="sensed"):
        strider.forward_displacement(joints, np.ones((2, 3), bool), base_sides=sides)
    bad = joints.copy()
    bad[0, 1] = np.nan
    with pytest.raises(ValueError, match="NaN"):
        strider.forward_displacement(bad, np.ones((3, 3), bool), base_sides=sides)


def test_inconsistent_readings_give_their_best_fit_flagged_inconsistent():
    """Redundant sensing returns the least-squares fit whatever the residual; the tolerance
    only decides `consistent`. A base side 30% off is far beyond any tolerance."""
    joints, _, sides = _table_3_4_inputs()
    mask = np.ones((3, 3), dtype=bool)
    mask[2, 2] = False  # 3-3-2
    wrong = sides * [1.0, 1.3, 1.0]
    result = strider.forward_displacement(joints, mask, base_sides=wrong)
    assert result.status == Status.OK and not result.consistent
    assert 0.01 < result.closest < 1.0
    assert len(result.poses) >= 1
    assert min(s.residual for s in result.solutions) == pytest.approx(result.closest, rel=1e-12)
    loose = strider.forward_displacement(joints, mask, base_sides=wrong, tolerance=1.0)
    assert loose.consistent and len(loose.poses) >= len(result.poses)
    # consistent readings: flagged consistent, the one pose of Table 3.3
    exact = strider.forward_displacement(joints, mask, base_sides=sides)
    assert exact.consistent and len(exact.poses) == 1 and exact.solutions[0].residual < 1e-9


def test_exact_sensing_keeps_its_tolerance_as_the_acceptance_test():
    """2-2-2 base sides 30% off: no real solution closes all three loops (no least squares
    there), so nothing comes back and closest says how far off the readings are."""
    joints, mask, sides = _table_3_4_inputs()
    result = strider.forward_displacement(joints, mask, base_sides=sides * [1.0, 1.3, 1.0])
    assert all(s.residual <= 1e-6 for s in result.solutions)
    assert result.consistent == bool(result.solutions)


# ---- Sensor-fault detection (Sec. 2.4) ----

def _fault_inputs():
    """A generic configuration near the thesis's: Table 3.3's angles made asymmetric. (With
    Table 3.3 itself, leg 1's ring locus contains the whole circle C_(2,3): see below.)"""
    joints, _, _ = _table_3_4_inputs()
    joints = joints + np.array([[0.03, -0.02, 0.05], [0.01, 0.04, -0.03], [-0.02, 0.03, 0.02]])
    return joints, _sides(strider.feet_from_joints(joints, np.eye(4)))


def test_thesis_configuration_is_singular_for_leg_1_ring_and_fault_detection_says_so():
    joints, _, sides = _table_3_4_inputs()
    mask = np.ones((3, 3), dtype=bool)
    mask[0] = [True, False, False]  # theta31, theta41 unsensed: the ring of leg 1
    assert strider.forward_displacement(joints, mask, base_sides=sides).status == Status.SINGULAR
    faulty = joints.copy()
    faulty[0, 1] += 0.02
    report = strider.detect_sensor_faults(faulty, base_sides=sides)
    assert (report.status, report.leg) == ("leg", 1) and "continuum" in report.evidence


@pytest.mark.parametrize("leg,joint", [(leg, joint) for leg in range(3) for joint in range(3)])
def test_each_single_faulty_sensor_is_marked(leg, joint):
    joints, sides = _fault_inputs()
    assert strider.detect_sensor_faults(joints, base_sides=sides).status == "ok"
    faulty = joints.copy()
    faulty[leg, joint] += 0.02
    report = strider.detect_sensor_faults(faulty, base_sides=sides)
    assert (report.status, report.leg, report.joint) == ("sensor", leg + 1, joint + 2), report.evidence


@pytest.mark.parametrize("leg,joint", [(leg, joint) for leg in range(3) for joint in range(3)])
def test_small_faults_are_marked_too(leg, joint):
    """A 1e-4 rad fault moves the faulty set's foot by ~1e-4 m, sometimes along the locus of a
    good reading: the sets are compared by their feet (to tol), not by whether a foot reproduces
    a reading on a locus (which marked the leg instead for 6 of these 9)."""
    joints, sides = _fault_inputs()
    faulty = joints.copy()
    faulty[leg, joint] += 1e-4
    report = strider.detect_sensor_faults(faulty, base_sides=sides)
    assert (report.status, report.leg, report.joint) == ("sensor", leg + 1, joint + 2), report.evidence
    good = tuple(j for j in (2, 3, 4) if j != joint + 2)
    assert report.pair_distances[good] <= 1e-6 < min(d for p, d in report.pair_distances.items() if p != good)


def test_noisy_readings_with_a_tolerance_to_match():
    """Gaussian noise on all nine readings (1e-6 rad) and one 0.05 rad fault, over random
    generic configurations, tol = 40x the noise in metres: the fault is marked in nearly all
    (the rest, near-tangential intersections that amplify the noise, say "leg" and report the
    closest pair's distance); noise alone is never a fault."""
    rng = np.random.default_rng(1)
    marked, trials = 0, 40
    for _ in range(trials):
        joints = np.column_stack([rng.uniform(-0.6, 0.6, 3), rng.uniform(0.3, 1.2, 3),
                                  -rng.uniform(0.4, 1.6, 3)])
        sides = _sides(strider.feet_from_joints(joints, np.eye(4)))
        leg, joint = rng.integers(0, 3), rng.integers(0, 3)
        faulty = joints + rng.normal(0, 1e-6, (3, 3))
        faulty[leg, joint] += 0.05
        report = strider.detect_sensor_faults(faulty, base_sides=sides, tol=4e-5)
        if (report.status, report.leg, report.joint) == ("sensor", leg + 1, joint + 2):
            marked += 1
        else:
            assert (report.status, report.leg) == ("leg", leg + 1), report.evidence
            assert "apart" in report.evidence or "ambiguous" in report.evidence
        noisy = joints + rng.normal(0, 1e-6, (3, 3))
        assert strider.detect_sensor_faults(noisy, base_sides=sides, tol=4e-5).status == "ok"
    assert marked >= 36, marked  # 37 of 40 measured


@pytest.mark.parametrize("leg", range(3))
def test_two_faults_in_one_leg_mark_the_leg(leg):
    joints, sides = _fault_inputs()
    faulty = joints.copy()
    faulty[leg, 0] += 0.02
    faulty[leg, 2] -= 0.03
    report = strider.detect_sensor_faults(faulty, base_sides=sides)
    assert (report.status, report.leg) == ("leg", leg + 1), report.evidence


def test_faults_in_two_legs():
    joints, sides = _fault_inputs()
    faulty = joints.copy()
    faulty[0, 1] += 0.02
    faulty[2, 2] -= 0.02
    assert strider.detect_sensor_faults(faulty, base_sides=sides).status == "multiple_legs"


@given(st.integers(0, 2**32 - 1))
def test_inverse_then_forward_displacement_recovers_the_pose(seed):
    """IK -> FK (2-2-2, random unsensed choice): the pose is among the solutions, expressed in
    the base frame of Eqs. 2.9-2.11 built from the global feet."""
    rng = np.random.default_rng(seed)
    geometry, joints = _random_configuration(rng)
    pose = strider.body_pose(*rng.uniform(-0.3, 0.3, 3), rng.uniform(-1, 1, 3))
    feet = strider.feet_from_joints(joints, pose, geometry)
    solved = strider.inverse_displacement(pose, feet, geometry)
    centroid = feet.mean(axis=0)
    u_x = (feet[0] - centroid) / np.linalg.norm(feet[0] - centroid)
    u_z = np.cross(u_x, feet[1] - centroid)
    u_z /= np.linalg.norm(u_z)
    base_T_o = np.eye(4)
    base_T_o[:3, :3] = np.array([u_x, np.cross(u_z, u_x), u_z])
    base_T_o[:3, 3] = -base_T_o[:3, :3] @ centroid
    mask = np.ones((3, 3), dtype=bool)
    mask[[0, 1, 2], rng.integers(0, 3, 3)] = False
    result = strider.forward_displacement(solved, mask, geometry, _sides(feet))
    assert any(np.max(np.abs(s.pose - base_T_o @ pose)) < 1e-8 for s in result.solutions)


def test_sensed_mask_must_be_boolean():
    joints, _, sides = _table_3_4_inputs()
    with pytest.raises(ValueError, match="0/1"):
        strider.forward_displacement(joints, np.full((3, 3), 2), base_sides=sides)


def _fk_c(joints, mask, sides, warm):
    """parloco_strider_forward_displacement_warm (warm may be ffi.NULL: the cold call)."""
    from parloco_gen.strider import _model

    c_mask = ffi.new("int[9]", [int(x) for x in np.asarray(mask).ravel()])
    values = np.ascontiguousarray(joints, dtype=float)
    poses, out_joints, feet, residuals = np.empty(256), np.empty(144), np.empty(144), np.empty(16)
    stable, n, total, closest = ffi.new("int[16]"), ffi.new("int *"), ffi.new("int *"), ffi.new("double *")
    status = lib.parloco_strider_forward_displacement_warm(
        _model(None), double_ptr(values), c_mask, double_ptr(np.asarray(sides, dtype=float)), 1e-6,
        double_ptr(poses), double_ptr(out_joints), double_ptr(feet), double_ptr(residuals), stable, n, total,
        closest, ffi.new("int[16]"), ffi.new("int *"), ffi.new("int *"), warm)
    return status, total[0], out_joints[:9 * n[0]].reshape(-1, 9), poses[:16 * n[0]].reshape(-1, 16)


def test_warm_start_along_a_trajectory_gives_the_cold_solutions():
    """Readings of a moving body (1 kHz, 0.2 m/s) solved with the previous reading's roots as the
    root finder's start: every step has the cold call's status, total and solutions; switching the
    unsensed joints and a 3-2-2 reading in between (which ignores the state) do not disturb it."""
    feet = np.array([[0.716, 0, 0], [-0.358, 0.620, 0], [-0.358, -0.620, 0]])
    sides = _sides(feet)
    first, second, redundant = np.ones((3, 3), bool), np.ones((3, 3), bool), np.ones((3, 3), bool)
    first[[0, 1, 2], [0, 1, 2]] = False
    second[[0, 1, 2], [2, 0, 1]] = False
    redundant[[1, 2], [1, 2]] = False
    warm = ffi.new("parloco_strider_fk_warm_start *")
    found = 0
    for k in range(120):
        s = 1e-3 * k
        pose = strider.body_pose(0.17 + 0.3 * s, 0.09 - 0.2 * s, 0.25 * s, [0.2 * s, 0.05 * s, 1.6 - 0.1 * s])
        joints = strider.inverse_displacement(pose, feet)
        mask = redundant if k == 60 else (first if k < 80 else second)
        cold = _fk_c(joints, mask, sides, ffi.NULL)
        hot = _fk_c(joints, mask, sides, warm)
        assert hot[:2] == cold[:2] and hot[2].shape == cold[2].shape, (k, hot[:2], cold[:2])
        order_hot, order_cold = np.lexsort(hot[2].T), np.lexsort(cold[2].T)
        np.testing.assert_allclose(hot[2][order_hot], cold[2][order_cold], atol=1e-9)
        np.testing.assert_allclose(hot[3][order_hot], cold[3][order_cold], atol=1e-9)
        assert any(np.allclose(p.reshape(4, 4), pose, atol=1e-9) for p in hot[3]), k  # the true pose
        found += len(hot[2])
        if mask is not redundant:
            assert warm.n_roots == 16 and list(warm.unsensed) == [int(np.flatnonzero(~mask[leg])[0])
                                                                 for leg in range(3)]
    assert found > 120
def test_warm_start_through_theta_pi_gives_the_cold_solutions():
    """The root finder's warm start extrapolates the last two calls' roots, in 1/t past |t| = 1:
    along bench/bench_strider_fk.py's motion a real root of the 2-2-2 polynomial passes
    t = infinity (theta21 through pi) near step 409 and roots meet near step 244, where the
    roots' order changes and the prediction is poor for a step. Every call there still has the
    cold call's status, total and solutions."""
    feet = np.array([[0.716, 0, 0], [-0.358, 0.620, 0], [-0.358, -0.620, 0]])
    sides = _sides(feet)
    mask = np.ones((3, 3), bool)
    mask[[0, 1, 2], [0, 1, 2]] = False
    for steps in (range(236, 256), range(400, 420)):
        warm = ffi.new("parloco_strider_fk_warm_start *")
        for k in steps:
            s = 1e-3 * k
            pose = strider.body_pose(math.radians(10) + 0.3 * s, math.radians(5) - 0.2 * s, 0.25 * s,
                                     [0.2 * s, 0.05 * s, 1.6 - 0.1 * s])
            joints = strider.inverse_displacement(pose, feet)
            cold = _fk_c(joints, mask, sides, ffi.NULL)
            hot = _fk_c(joints, mask, sides, warm)
            assert hot[:2] == cold[:2] and hot[2].shape == cold[2].shape, (k, hot[:2], cold[:2])
            order_hot, order_cold = np.lexsort(hot[2].T), np.lexsort(cold[2].T)
            np.testing.assert_allclose(hot[2][order_hot], cold[2][order_cold], atol=1e-9)
            np.testing.assert_allclose(hot[3][order_hot], cold[3][order_cold], atol=1e-9)
            assert any(np.allclose(p.reshape(4, 4), pose, atol=1e-9) for p in hot[3]), k
            assert warm.n_roots == 16 and warm.n_before == (16 if k > steps[0] else 0)



def test_warm_start_through_clustered_roots_gives_the_cold_solutions():
    """Random 2-2-2 readings whose polynomial has real roots in a cluster (closer than 1e-2 (1 +
    |t|), as in test_2_2_2_roots_in_a_cluster_each_give_their_solution) or a complex pair near
    the real axis, each moved along a short random path: the warm calls, whose root finder
    polishes only the roots near the axis (parloco_poly_roots_warm_near_axis), have the cold
    calls' status, total and solutions at every step (the cluster and pair tests see the same
    roots near the axis; 8 paths, 4 of them with a pair near the axis, with this seed)."""
    rng = np.random.default_rng(34)
    paths = near_pairs = 0
    for _ in range(400):
        if paths >= 8:
            break
        joints = np.column_stack([rng.uniform(-0.6, 0.6, 3), rng.uniform(0.3, 1.2, 3), -rng.uniform(0.4, 1.6, 3)])
        unsensed = rng.integers(0, 3, 3)
        roots = np.roots(strider.fk_polynomial(joints, unsensed, None,
                                               _sides(strider.feet_from_joints(joints, np.eye(4))))[::-1])
        scale = 1.0 + np.abs(roots.real)
        real = np.abs(roots.imag) <= 1e-7 * scale
        values = np.sort(roots.real[real])
        near_pair = bool(np.any(~real & (np.abs(roots.imag) <= 2e-2 * scale)))
        if not near_pair and not np.any(np.diff(values) <= 1e-2 * (1.0 + np.abs(values[1:]))):
            continue
        paths += 1
        near_pairs += near_pair
        mask = np.ones((3, 3), dtype=bool)
        mask[[0, 1, 2], unsensed] = False
        direction = rng.normal(size=(3, 3))
        warm = ffi.new("parloco_strider_fk_warm_start *")
        for k in range(12):
            step = joints + 2e-4 * k * direction
            sides = _sides(strider.feet_from_joints(step, np.eye(4)))
            cold = _fk_c(step, mask, sides, ffi.NULL)
            hot = _fk_c(step, mask, sides, warm)
            assert hot[:2] == cold[:2] and hot[2].shape == cold[2].shape, (paths, k, hot[:2], cold[:2])
            order_hot, order_cold = np.lexsort(hot[2].T), np.lexsort(cold[2].T)
            np.testing.assert_allclose(hot[2][order_hot], cold[2][order_cold], atol=1e-9)
            np.testing.assert_allclose(hot[3][order_hot], cold[3][order_cold], atol=1e-9)
    assert paths == 8 and near_pairs >= 4, (paths, near_pairs)

# ---- assembly modes: distinct body poses (issue 15, item 3) ----

@pytest.mark.parametrize("sensed_joint", [0, 1, 2], ids=["ring", "torus", "sphere"])
def test_each_assembly_mode_is_listed_once_in_poses(sensed_joint):
    """3-3-1: each foot point on C_(1,2) is reached by two leg branches of leg 3 (the sphere
    and ring loci), so there are more leg configurations than body poses. `poses` holds
    each body pose once and every solution names its own."""
    rng = np.random.default_rng(15)
    for _ in range(5):
        geometry, joints = _random_configuration(rng)
        mask = np.ones((3, 3), dtype=bool)
        mask[2] = False
        mask[2, sensed_joint] = True
        result = _check_round_trip(geometry, joints, mask)
        assert 1 <= len(result.poses) <= len(result.solutions) <= result.total
        for s in result.solutions:
            np.testing.assert_allclose(s.pose, result.poses[s.pose_index], atol=1e-9)
        for a, b in itertools.combinations(result.poses, 2):
            assert np.max(np.abs(a - b)) > 1e-6, "two entries of poses are one body pose"
        counts = np.bincount([s.pose_index for s in result.solutions])
        if sensed_joint != 1:  # sphere, ring: two leg branches per foot point
            assert np.all(counts == 2), counts


def test_table_3_4_has_six_assembly_modes():
    joints, mask, sides = _table_3_4_inputs()
    result = strider.forward_displacement(joints, mask, base_sides=sides)
    assert len(result.poses) == len(result.solutions) == 6
    assert [s.pose_index for s in result.solutions] == list(range(6))
    assert result.consistent


def test_batch_reports_pose_indices_like_single_calls():
    rng = np.random.default_rng(3)
    geometry, joints = _random_configuration(rng)
    mask = np.ones((3, 3), dtype=bool)
    mask[2] = [False, False, True]  # 3-3-1 sphere: two leg configurations per pose
    sides = _sides(strider.feet_from_joints(joints, np.eye(4), geometry))
    readings = np.stack([joints, joints + 1e-4])
    batch = strider.forward_displacement(readings, mask, geometry, sides)
    for k in range(2):
        single = strider.forward_displacement(readings[k], mask, geometry, sides)
        n = batch.count[k]
        assert batch.n_poses[k] == len(single.poses) and bool(batch.consistent[k]) == single.consistent
        assert batch.pose_index[k, :n].tolist() == [s.pose_index for s in single.solutions]
        assert np.all(batch.pose_index[k, n:] == -1)
        assert batch.result(k).poses[0].tolist() == single.poses[0].tolist()
