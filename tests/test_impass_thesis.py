"""IMPASS (thesis Ch. 9): every printed number of Sec. 9.3 and Sec. 9.4.3, at the printed
precision (half a unit of the third decimal). Where the printed number is wrong, the corrected
value is asserted and the erratum cited (src/parloco_gen/thesis_examples.py, docs/errata.md).

Tables 9.2, 9.3 and Eqs. 9.29-9.32, 9.37-9.39 were computed by the thesis from the unrounded
H: with the printed 3-decimal inputs those problems are ill-conditioned (checked below, so
the tolerance is never loosened to hide it).
"""
import math

import numpy as np
import pytest
import sympy as sp

from derive.robots import impass as derivation
from parloco_gen import impass
from parloco_gen import thesis_examples as ex

TOL = ex.IMPASS_PRECISION
GEOMETRY = impass.Geometry(**ex.TABLE_9_1)
ROW_COL = {"h12": (0, 1), "h22": (1, 1), "h32": (2, 1), "h14": (0, 3), "h24": (1, 3), "h34": (2, 3)}


def parallel_fk():
    return impass.forward_kinematics(*ex.EQ_9_12_JOINTS, contact="parallel", geometry=GEOMETRY)


def skew_fk():
    return impass.forward_kinematics(*ex.EQ_9_33_JOINTS, contact="skew", geometry=GEOMETRY)


def unrounded(pose, names):
    return {n: float(pose[ROW_COL[n]]) for n in names}


def assert_printed(computed, printed, what):
    computed, printed = np.asarray(computed, float), np.asarray(printed, float)
    error = np.abs(computed - printed)
    assert np.all(error <= TOL + 1e-12), f"{what}: computed {computed} vs printed {printed}"


def solution_rows(solutions):
    return np.array([[s.theta, s.d1, s.d2, *s.tail_contact] for s in solutions])


def match_rows(computed, printed):
    """Assignment of printed rows to computed rows (each printed row to its nearest)."""
    order = []
    for row in np.asarray(printed, float):
        distance = np.max(np.abs(computed - row), axis=1)
        order.append(int(np.argmin(distance)))
    assert len(set(order)) == len(order), "two printed solutions matched the same computed one"
    return order


def test_geometry_defaults_are_table_9_1():
    assert impass.Geometry() == GEOMETRY


# ---- Sec. 9.3.1: forward kinematics ----

def test_eq_9_12_pose_with_errata():
    pose = parallel_fk().pose
    assert_printed(pose[:3], ex.corrected(ex.EQ_9_12, ex.EQ_9_12_ERRATA), "Eq. 9.12")
    np.testing.assert_array_equal(pose[3], [0, 0, 0, 1])


def test_eq_9_12_errata_are_real():
    """The two printed entries that are off: h21 (0.0925 printed 0.093) and h34 (truncated)."""
    pose = parallel_fk().pose
    for (row, col), (value, _) in ex.EQ_9_12_ERRATA.items():
        assert abs(pose[row, col] - ex.EQ_9_12[row][col]) > TOL
        assert abs(pose[row, col] - value) <= TOL


def test_eq_9_12_both_tangent_points():
    fk = parallel_fk()
    physical, other = ex.EQ_9_12_TANGENT_POINTS
    assert_printed(fk.tail_contact, physical, "physical tangent point")
    assert_printed(fk.alternate.tail_contact, other, "other tangent point")
    # The eliminated one is on the upper portion of the sphere (Sec. 9.3.1).
    assert fk.tail_contact[2] < GEOMETRY.tail_center[2] < fk.alternate.tail_contact[2]


def test_tangent_points_solve_eq_9_5_star():
    fk = parallel_fk()
    P1, P2 = fk.spoke_tips
    center, radius = np.array(GEOMETRY.tail_center), GEOMETRY.tail_radius
    for P3 in (fk.tail_contact, fk.alternate.tail_contact):
        q = P3 - center
        assert abs(q @ q - radius**2) < 1e-11
        assert abs(q @ (P1 - P3)) < 1e-11
        assert abs(q @ (P2 - P3)) < 1e-11


def test_eq_9_33_skew_pose():
    assert_printed(skew_fk().pose[:3], ex.EQ_9_33, "Eq. 9.33")


def test_eq_9_33_needs_the_corrected_eq_9_2_star():
    """With the printed M(theta + pi/3) of Eq. 9.2* the skew pose misses Eq. 9.33 by far
    (docs/errata.md: the second spoke is at theta - pi/3)."""
    from parloco_gen._forward_model import _tangent_points, pose_from_contacts, spoke_tips

    theta, d1, d2 = ex.EQ_9_33_JOINTS
    fk = skew_fk()
    P1, P2 = spoke_tips(np.array([theta, d1, d2]), "skew", GEOMETRY.axle_length)
    np.testing.assert_allclose(np.array([P1, P2]), fk.spoke_tips, atol=1e-12)
    _, printed_P2 = spoke_tips(np.array([theta + math.pi / 3, d1, d2]), "parallel",
                               GEOMETRY.axle_length)
    center = np.array(GEOMETRY.tail_center)
    misses = [np.max(np.abs(pose_from_contacts(P1, printed_P2, P3)[:3] - np.array(ex.EQ_9_33)))
              for P3 in _tangent_points(P1, printed_P2, center, GEOMETRY.tail_radius)]
    assert min(misses) > 1.0


# ---- Sec. 9.3.2: forward-model IK (Tables 9.2, 9.3) ----

def _forward_model(targets, contact="parallel", **topology):
    return impass.inverse_kinematics(targets, contact=contact, geometry=GEOMETRY,
                                     method="forward_model", **topology)


def test_table_9_2_from_the_unrounded_h():
    targets = unrounded(parallel_fk().pose, ("h14", "h24"))
    solutions = _forward_model(targets, spoke_difference=ex.EQ_9_12_SPOKE_DIFFERENCE)
    assert len(solutions) == len(ex.TABLE_9_2) == 4
    rows = solution_rows(solutions)
    order = match_rows(rows, ex.TABLE_9_2)
    assert_printed(rows[order], ex.TABLE_9_2, "Table 9.2")
    feasible = [i for i, k in enumerate(order) if solutions[k].feasible]
    assert tuple(feasible) == ex.TABLE_9_2_FEASIBLE


def test_table_9_2_from_the_printed_inputs():
    """The same four solutions from the printed 5.336, 4.438: every entry at the printed
    precision except those the input rounding moves by one unit of the last digit (listed in
    thesis_examples.TABLE_9_2_INPUT_SENSITIVE; the unrounded test above matches them all)."""
    solutions = _forward_model(ex.TABLE_9_2_TARGETS, spoke_difference=ex.EQ_9_12_SPOKE_DIFFERENCE)
    assert len(solutions) == 4
    rows = solution_rows(solutions)
    order = match_rows(rows, ex.TABLE_9_2)
    computed, printed = rows[order], np.array(ex.TABLE_9_2)
    sensitive = {(r, ex.TABLE_9_2_COLUMNS.index(c)) for r, c in ex.TABLE_9_2_INPUT_SENSITIVE}
    for r in range(4):
        for c in range(6):
            error = abs(computed[r, c] - printed[r, c])
            if (r, c) in sensitive:
                assert TOL < error < 2 * TOL, (r, c, computed[r, c])
            else:
                assert error <= TOL, (r, c, computed[r, c], printed[r, c])


def test_table_9_3_from_the_unrounded_h_with_errata():
    targets = unrounded(parallel_fk().pose, ex.TABLE_9_3_TARGETS)
    solutions = _forward_model(targets, spoke_difference=ex.EQ_9_12_SPOKE_DIFFERENCE)
    assert len(solutions) == len(ex.TABLE_9_3) == 8
    rows = solution_rows(solutions)
    table = ex.corrected(ex.TABLE_9_3, ex.TABLE_9_3_ERRATA)
    order = match_rows(rows, table)
    assert_printed(rows[order], table, "Table 9.3 (corrected)")
    for (r, column), _ in ex.TABLE_9_3_ERRATA.items():
        c = ex.TABLE_9_2_COLUMNS.index(column)
        assert abs(rows[order[r], c] - ex.TABLE_9_3[r][c]) > 1.0  # the printed value is wrong
    feasible = tuple(i for i, k in enumerate(order) if solutions[k].feasible)
    assert feasible == ex.TABLE_9_3_FEASIBLE


def test_table_9_3_printed_inputs_are_ill_conditioned():
    """From the printed -0.116, 0.989 the solutions move by far more than the printed digits."""
    solutions = _forward_model({"h12": -0.116, "h22": 0.989},
                               spoke_difference=ex.EQ_9_12_SPOKE_DIFFERENCE)
    rows = solution_rows(solutions)
    table = np.array(ex.corrected(ex.TABLE_9_3, ex.TABLE_9_3_ERRATA))
    worst = max(np.min(np.max(np.abs(rows - row), axis=1)) for row in table)
    assert worst > 0.1


# ---- Sec. 9.4.3: reduced (virtual serial) IK ----

def _reduced(targets, contact="parallel", **topology):
    return impass.inverse_kinematics(targets, contact=contact, geometry=GEOMETRY, **topology)


@pytest.mark.parametrize("source", ["printed", "unrounded"])
def test_eqs_9_27_9_28(source):
    targets = (ex.EQ_9_27_TARGETS if source == "printed"
               else unrounded(parallel_fk().pose, ("h14", "h24")))
    solutions = _reduced(targets, spoke_difference=ex.EQ_9_12_SPOKE_DIFFERENCE)
    assert len(solutions) == 4
    distances = {s.virtual_joints[1] for s in solutions}
    # Eq. 9.27.1: one D2 for all branches. From the rounded inputs D2 moves by up to
    # 0.0005/|sin beta| (the rounding of h14 through Eq. 9.27.1), so the printed "12" holds to
    # that bound; from the unrounded H it holds at the printed precision.
    assert max(distances) - min(distances) < 1e-12
    spoke_difference = ex.EQ_9_12_SPOKE_DIFFERENCE
    sin_beta = spoke_difference / math.hypot(GEOMETRY.axle_length, spoke_difference)
    length_tol = TOL if source == "unrounded" else TOL + 0.0005 / sin_beta
    assert abs(solutions[0].virtual_joints[1] - ex.EQ_9_27_D2) <= length_tol
    in_range = [s for s in solutions if abs(s.virtual_joints[0]) <= math.pi / 2]
    assert_printed([s.virtual_joints[0] for s in in_range], [ex.EQ_9_27_THETA1] * 2, "Theta1")
    assert_printed(sorted(s.virtual_joints[2] for s in in_range), ex.EQ_9_28_GAMMA, "gamma")
    feasible = [s for s in solutions if s.feasible]
    assert len(feasible) == 1
    assert_printed(feasible[0].virtual_joints[2], ex.EQ_9_28_GAMMA[1], "feasible gamma")
    assert_printed(feasible[0].theta, 0.5, "Eq. 9.28 theta")
    assert np.all(np.abs(feasible[0].joints[1:] - [14.0, 10.0]) <= length_tol)
    upper = [s for s in in_range if not s.feasible][0]
    assert upper.tail_contact[2] > GEOMETRY.tail_center[2]  # "the upper portion ... contacts"


def test_eqs_9_29_to_9_32_from_the_unrounded_h():
    targets = unrounded(parallel_fk().pose, ex.EQ_9_29_TARGETS)
    solutions = _reduced(targets, spoke_difference=ex.EQ_9_12_SPOKE_DIFFERENCE)
    assert len(solutions) == 4
    pairs = np.array([[s.virtual_joints[0], s.virtual_joints[2]] for s in solutions])
    table = ex.corrected(ex.EQ_9_30, ex.EQ_9_30_ERRATA)
    order = match_rows(pairs, table)
    assert_printed(pairs[order], table, "Eq. 9.30 (corrected)")
    for (r, c), _ in ex.EQ_9_30_ERRATA.items():  # the truncated entries are 1 unit off
        assert TOL < abs(pairs[order[r], c] - ex.EQ_9_30[r][c]) < 2 * TOL
    third, fourth = solutions[order[2]], solutions[order[3]]
    assert_printed([fourth.virtual_joints[1], third.virtual_joints[1]], ex.EQ_9_31, "Eq. 9.31")
    assert_printed([third.theta, third.d1, third.d2], ex.EQ_9_32[0], "Eq. 9.32.1")
    assert_printed([fourth.theta, fourth.d1, fourth.d2], ex.EQ_9_32[1], "Eq. 9.32.2")
    assert {i for i, k in enumerate(order) if solutions[k].feasible} == {2, 3}


def test_eq_9_29_printed_inputs_are_ill_conditioned():
    solutions = _reduced({"h22": 0.989, "h32": 0.095}, spoke_difference=ex.EQ_9_12_SPOKE_DIFFERENCE)
    theta1 = [s.virtual_joints[0] for s in solutions if s.feasible]
    assert min(abs(t - ex.EQ_9_27_THETA1) for t in theta1) > 0.01


def test_eqs_9_34_to_9_36():
    fk = skew_fk()
    solutions = _reduced(ex.EQ_9_34_TARGETS, contact="skew", contact_distance=fk.contact_distance)
    assert len(solutions) == 4  # Theta2 = pi has no real Theta1
    pairs = {(round(s.virtual_joints[0], 3), round(s.virtual_joints[1], 3) + 0.0) for s in solutions}
    assert pairs == set(ex.EQ_9_35)
    gammas = sorted(s.virtual_joints[2] for s in solutions if abs(s.virtual_joints[0]) <= math.pi / 2)
    assert_printed(gammas, ex.EQ_9_36_GAMMA, "Eq. 9.36")
    feasible = [s for s in solutions if s.feasible]
    assert len(feasible) == 1
    assert_printed(feasible[0].virtual_joints[2], ex.EQ_9_36_GAMMA[1], "feasible gamma")
    assert_printed(feasible[0].joints, [0.1, 10.0, 10.0], "Eq. 9.36 joints")


def test_eqs_9_37_to_9_39_from_the_unrounded_h():
    fk = skew_fk()
    targets = unrounded(fk.pose, ex.EQ_9_37_TARGETS)
    solutions = _reduced(targets, contact="skew", contact_distance=fk.contact_distance)
    assert len(solutions) == 4 and all(s.feasible for s in solutions)  # "all four ... feasible"
    joints = np.array([[s.d1, s.d2, s.theta] for s in solutions])
    order = match_rows(joints, ex.EQ_9_38_JOINTS)
    assert_printed(joints[order], ex.EQ_9_38_JOINTS, "Eq. 9.38 (second numbering)")
    theta1_theta2 = {}
    for s in solutions:
        theta1_theta2.setdefault(round(s.virtual_joints[0], 3), []).append(s.virtual_joints[1])
    assert set(theta1_theta2) == set(ex.EQ_9_39)
    for theta1, printed in ex.EQ_9_39.items():
        assert_printed(sorted(theta1_theta2[theta1]), sorted(printed), f"Eq. 9.39, Theta1 {theta1}")
    pairs = ex.corrected(ex.EQ_9_38_PAIRS, ex.EQ_9_38_PAIRS_ERRATA)
    theta3 = {round(s.virtual_joints[0], 3): s.virtual_joints[1] + s.virtual_joints[2]
              for s in solutions}
    for theta1, value in pairs[2:]:
        assert_printed(theta3[theta1], value, "Eq. 9.38.3-4 Theta3")


def test_eq_9_38_pairs_and_why_two_give_no_solution():
    """Eqs. 9.37.1-2 have four (Theta1, Theta3) roots (Eq. 9.38); the two out of range have no
    real Theta2 in Eq. 9.37.3, which is why the closed form returns four complete branches."""
    fk = skew_fk()
    targets = unrounded(fk.pose, ex.EQ_9_37_TARGETS)
    case = derivation.ReducedCase("skew", "direction")
    model_values = _skew_model(fk.contact_distance)
    rho2 = sp.Symbol("rho2")
    A, B, C0 = (float(c.subs(model_values).subs(rho2, targets["h22"] ** 2 + targets["h32"] ** 2))
                for c in case.norm_coefficients(rho2))
    cosines = np.roots([A, B, C0]).real
    pairs = []
    for c3 in cosines:
        for s3 in (math.sqrt(1 - c3 * c3), -math.sqrt(1 - c3 * c3)):
            a2, b2, a3, b3 = (float(x.subs(model_values).subs({derivation.cT3: c3, derivation.sT3: s3}))
                              for x in case.theta1_coefficients())
            det = a2 * b3 - b2 * a3
            cos1 = (targets["h22"] * b3 - b2 * targets["h32"]) / det
            sin1 = (a2 * targets["h32"] - a3 * targets["h22"]) / det
            theta1 = math.atan2(sin1, cos1)
            a, b, k0 = (float(x.subs(model_values).subs({derivation.cT1: cos1, derivation.sT1: sin1,
                                                          derivation.cT3: c3, derivation.sT3: s3}))
                        for x in case.tangency_coefficients())
            pairs.append((theta1, math.atan2(s3, c3), a * a + b * b - k0 * k0 >= 0))
    table = ex.corrected(ex.EQ_9_38_PAIRS, ex.EQ_9_38_PAIRS_ERRATA)
    computed = np.array([p[:2] for p in pairs])
    order = match_rows(computed, table)
    assert_printed(computed[order], table, "Eq. 9.38 (corrected)")
    solvable = [pairs[k][2] for k in order]
    assert solvable == [False, False, True, True]


def _skew_model(contact_distance):
    values = dict(zip(derivation.GEOMETRY, GEOMETRY.array()))
    values[derivation.e_dist] = contact_distance
    model = {}
    for symbol, definition in zip(derivation.SKEW_MODEL, derivation.SKEW_MODEL_DEFINITION):
        model[symbol] = float(sp.sympify(definition).subs(values))
    return model


def test_eq_9_37_printed_inputs_are_ill_conditioned():
    fk = skew_fk()
    solutions = _reduced({"h22": 0.876, "h32": 0.005}, contact="skew",
                         contact_distance=fk.contact_distance)
    joints = np.array([[s.d1, s.d2, s.theta] for s in solutions])
    worst = max(np.min(np.max(np.abs(joints - row), axis=1)) for row in ex.EQ_9_38_JOINTS)
    assert worst > 0.01


def test_demo_reproduces_the_impass_examples(capsys):
    """`parloco demo`'s IMPASS entries (each True when it matches the printed precision or a
    documented erratum)."""
    from parloco_gen import cli

    for demo in (cli._demo_eq_9_12, cli._demo_eq_9_33, cli._demo_table_9_2, cli._demo_table_9_3,
                 cli._demo_reduced_parallel, cli._demo_reduced_skew):
        assert demo(), demo.__name__
    assert "MISMATCH" not in capsys.readouterr().out
