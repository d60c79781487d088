"""Leg kernels of parloco_gen.Robot (generated/parloco_leg.c) on synthetic legs.

Generated C against the SymPy closed forms at 30 digits, against an independent numpy product
of exponentials, and in inverse -> forward round trips over random R⊥R∥R legs with every
offset, rotated frames and mirrored knees. The real robots (URDFs of example-robot-data with
Pinocchio as the oracle) are in tests/test_robot_oracle.py.
"""
from __future__ import annotations

import types

import mpmath
import numpy as np
import pytest
import sympy as sp

from parloco_gen import Status, UnreachableError
from parloco_gen.leg_structure import GENERAL_3R, RPRR, classify
from parloco_gen.robot import Robot

from derive.legs import poe as poe_derivation
from leg_constructions import (go1_like_robot, random_robot, random_rprr_leg, reference_foot,
                               wrapped_distance)


def _robot(seed=0, n_legs=4):
    return Robot(random_robot(np.random.default_rng(seed), n_legs))


def test_feet_jacobians_and_torques_against_sympy_at_30_digits():
    rng = np.random.default_rng(1)
    symbols = (*poe_derivation.POE_MODEL, *poe_derivation.JOINTS)
    foot = sp.lambdify(symbols, poe_derivation.foot_position(), "mpmath")
    jacobian = sp.lambdify(symbols, poe_derivation.foot_jacobian(), "mpmath")
    mpmath.mp.dps = 30
    for trial in range(20):
        robot = _robot(trial, 1)
        leg = robot.legs[0]
        q = rng.uniform(-np.pi, np.pi, 3)
        values = [mpmath.mpf(float(v)) for v in (*leg.classification.poe, *q)]
        exact_foot = np.array(foot(*values).tolist(), dtype=float).ravel()
        exact_jacobian = np.array(jacobian(*values).tolist(), dtype=float)
        assert np.max(np.abs(robot.feet_from_joints(q[None]) - exact_foot)) <= 1e-14
        assert np.max(np.abs(robot.foot_jacobian(0, q) - exact_jacobian)) <= 1e-14
        force = rng.normal(size=3)
        assert np.max(np.abs(robot.joint_torques(q[None], force[None])[0] - exact_jacobian.T @ force)) <= 1e-13


def test_feet_agree_with_an_independent_product_of_exponentials():
    rng = np.random.default_rng(2)
    description = random_robot(rng, 4)
    robot = Robot(description)
    pose = np.eye(4)
    pose[:3, :3] = np.linalg.qr(rng.normal(size=(3, 3)))[0] * [1, 1, 1]
    if np.linalg.det(pose[:3, :3]) < 0:
        pose[:3, 0] *= -1
    pose[:3, 3] = rng.normal(size=3)
    for _ in range(50):
        q = rng.uniform(-np.pi, np.pi, (4, 3))
        feet = robot.feet_from_joints(q, pose)
        for i, leg in enumerate(description.legs):
            expected = pose[:3, :3] @ reference_foot(leg.axes, leg.points, leg.foot, q[i]) + pose[:3, 3]
            assert np.max(np.abs(feet[i] - expected)) <= 1e-14


def test_every_branch_round_trips_and_the_true_angles_are_among_them():
    rng = np.random.default_rng(3)
    worst_residual, worst_angle, checked = 0.0, 0.0, 0
    for trial in range(40):
        robot = _robot(100 + trial, 1)
        leg = robot.legs[0]
        assert leg.structure == RPRR
        for _ in range(50):
            q = rng.uniform(-np.pi, np.pi, 3)
            foot = robot.feet_from_joints(q[None])[0]
            branches = robot.leg_inverse_kinematics(0, foot)
            assert 1 <= len(branches) <= 4
            for branch in branches:
                again = robot.feet_from_joints(branch.joints[None])[0]
                assert np.linalg.norm(again - foot) <= 1e-12
                assert branch.residual <= 1e-12
                worst_residual = max(worst_residual, branch.residual)
            nearest = min(wrapped_distance(b.joints, q) for b in branches)
            worst_angle = max(worst_angle, nearest)
            checked += 1
    assert worst_angle <= 1e-9, worst_angle
    assert checked == 2000


def test_branch_labels_and_count_on_a_quadruped_leg():
    robot = Robot(go1_like_robot())
    leg = robot.legs[0]
    q = np.array([0.1, 0.8, -1.5])
    every = np.tile(q, (4, 1))
    foot = robot.feet_from_joints(every)[0]
    branches = robot.leg_inverse_kinematics("FL_foot", foot)
    assert [b.branch for b in branches] == list(leg.branch_labels)
    standing = [b for b in branches if b.within_limits]
    assert len(standing) == 1 and standing[0].branch == "home/knee-"
    assert wrapped_distance(standing[0].joints, q) <= 1e-12


def test_angles_move_into_the_limits_by_two_pi():
    # a thigh at 4 rad (Unitree's thigh range reaches 4.5 rad): the wrapped -2.28 is outside
    robot = Robot(go1_like_robot())
    q = np.array([0.0, 4.0, -1.2])
    foot = robot.feet_from_joints(np.tile(q, (4, 1)))[0]
    inside = [b for b in robot.leg_inverse_kinematics(0, foot) if b.within_limits]
    assert len(inside) == 1
    assert np.allclose(inside[0].joints, q, atol=1e-12)
    assert robot.within_limits(0, inside[0].joints)


def test_a_leg_within_the_tolerance_is_refined_on_the_exact_model():
    rng = np.random.default_rng(4)
    leg = random_rprr_leg(rng)
    tilt = np.cross(leg.axes[2], rng.normal(size=3))
    leg.axes = leg.axes.copy()
    leg.axes[2] = leg.axes[2] + 3e-10 * tilt / np.linalg.norm(tilt)
    robot = Robot(types.SimpleNamespace(name="tilted", base="base", legs=[leg]))
    assert robot.legs[0].structure == RPRR and robot.legs[0].classification.parallelism > 1e-10
    for _ in range(100):
        q = rng.uniform(-np.pi, np.pi, 3)
        foot = robot.feet_from_joints(q[None])[0]
        branches = robot.leg_inverse_kinematics(0, foot)
        assert max(b.residual for b in branches) <= 1e-13
        assert min(wrapped_distance(b.joints, q) for b in branches) <= 1e-9


def test_classification_reports_its_tolerance():
    rng = np.random.default_rng(5)
    leg = random_rprr_leg(rng)
    assert classify(leg.axes, leg.points, leg.foot).structure == RPRR
    skewed = leg.axes.copy()
    skewed[2] = skewed[2] + 1e-3 * skewed[0]
    c = classify(skewed, leg.points, leg.foot)
    assert c.structure == GENERAL_3R and c.parallelism > 1e-4 and c.tolerance == 1e-9
    assert classify(skewed, leg.points, leg.foot, tolerance=1e-2).structure == RPRR


def test_unreachable_feet_give_no_branch_and_inverse_displacement_names_the_leg():
    robot = Robot(go1_like_robot())
    assert robot.leg_inverse_kinematics(1, [3.0, 0.0, 0.0]) == []
    # inside the hip-offset cylinder: y^2 + z^2 < d^2 in the leg's frame
    assert robot.leg_inverse_kinematics(0, [0.188, 0.047, 0.0]) == []
    feet = robot.feet_from_joints(np.tile([0.0, 0.8, -1.6], (4, 1)))
    feet[2] = [3.0, 0.0, 0.0]
    with pytest.raises(UnreachableError, match="RL_foot") as info:
        robot.inverse_displacement(np.eye(4), feet)
    assert info.value.leg == 3


def test_inverse_displacement_picks_the_branch_within_limits_nearest_the_reference():
    rng = np.random.default_rng(6)
    robot = Robot(go1_like_robot())
    pose = np.eye(4)
    pose[:3, 3] = [0.1, -0.2, 0.3]
    for _ in range(100):
        q = np.column_stack([rng.uniform(-0.8, 0.8, 4), rng.uniform(-0.6, 2.5, 4), rng.uniform(-2.7, -0.95, 4)])
        feet = robot.feet_from_joints(q, pose)
        solved = robot.inverse_displacement(pose, feet, reference=q)
        assert np.max(np.abs(solved - q)) <= 1e-9
        assert np.max(np.abs(robot.feet_from_joints(solved, pose) - feet)) <= 1e-12
    other = robot.inverse_displacement(pose, feet, branch="flipped/knee+")
    assert np.max(np.abs(robot.feet_from_joints(other, pose) - feet)) <= 1e-12
    with pytest.raises(ValueError, match="not one of"):
        robot.inverse_displacement(pose, feet, branch="elbow")


def test_statics_round_trip_and_singular_legs():
    robot = Robot(go1_like_robot())
    rng = np.random.default_rng(7)
    q = np.column_stack([rng.uniform(-0.8, 0.8, 4), rng.uniform(-0.6, 2.5, 4), rng.uniform(-2.7, -0.95, 4)])
    forces = rng.normal(size=(4, 3)) * 50
    torques = robot.joint_torques(q, forces)
    assert np.max(np.abs(robot.foot_forces(q, torques) - forces)) <= 1e-9
    straight = q.copy()
    straight[:, 2] = 0.0  # straight knee: the foot Jacobian loses rank
    with pytest.raises(ValueError, match="singular"):
        robot.foot_forces(straight, torques)
    values, status = robot.foot_forces(np.stack([q, straight]), np.stack([torques, torques]))
    assert list(status) == [Status.OK, Status.SINGULAR]
    assert np.all(np.isfinite(values[0]))

    # values whose result overflows a double: BAD_INPUT and all NaN, never inf (found by the
    # folder fuzzer: forces at DBL_MAX gave inf foot forces with status OK)
    huge = np.full((4, 3), 1.7e308)
    with pytest.raises(ValueError, match="overflows"):
        robot.foot_forces(q, huge)
    for scale in (1.0, -1.0):  # J^T f: finite, or refused when it overflows
        try:
            assert np.all(np.isfinite(robot.joint_torques(q, scale * np.full((4, 3), np.finfo(float).max))))
        except ValueError as error:
            assert "overflows" in str(error)
    values, status = robot.foot_forces(np.stack([q, q]), np.stack([torques, huge]))
    assert list(status) == [Status.OK, Status.BAD_INPUT]
    assert np.all(np.isfinite(values[0])) and np.all(np.isnan(values[1]))


def test_batches_equal_single_calls_bit_for_bit_and_flag_bad_items():
    robot = _robot(8, 3)
    rng = np.random.default_rng(8)
    q = rng.uniform(-np.pi, np.pi, (20, 3, 3))
    q[5, 1, 2] = np.nan
    feet, status = robot.feet_from_joints(q)
    assert status[5] == Status.BAD_INPUT and np.all(np.isnan(feet[5]))
    for k in (0, 7, 19):
        assert np.array_equal(feet[k], robot.feet_from_joints(q[k]))
    targets = feet[:, 1]
    targets[5] = [0.1, 0.2, 0.3]
    joints, slot_status = robot.leg_inverse_kinematics(1, targets)
    assert joints.shape == (20, 4, 3) and slot_status.shape == (20, 4)
    for k in (0, 7, 19):
        single = robot.leg_inverse_kinematics(1, targets[k])
        found = [s for s in range(4) if slot_status[k, s] != Status.UNREACHABLE]
        assert [robot.legs[1].branch_labels[s] for s in found] == [b.branch for b in single]
        for s, branch in zip(found, single):
            assert np.array_equal(joints[k, s], branch.joints)
    jacobians, status = robot.foot_jacobians(q)
    assert status[5] == Status.BAD_INPUT
    assert np.array_equal(jacobians[3, 2], robot.foot_jacobian(2, q[3, 2]))


def test_bad_arguments_get_clear_errors():
    robot = _robot(9, 2)
    with pytest.raises(ValueError, match=r"shape \(2, 3\)"):
        robot.feet_from_joints(np.zeros((3, 3)))
    with pytest.raises(ValueError, match="NaN"):
        robot.leg_inverse_kinematics(0, [np.nan, 0, 0])
    with pytest.raises(ValueError, match="no leg"):
        robot.leg("nope")
    with pytest.raises(ValueError, match="index"):
        robot.leg(5)
    with pytest.raises(ValueError, match="rotation"):
        robot.feet_from_joints(np.zeros((2, 3)), np.diag([2.0, 1, 1, 1]))
    with pytest.raises(ValueError, match="finite"):
        robot.foot_jacobian(0, [np.inf, 0, 0])


def test_rprr_closed_form_against_sympy_at_30_digits():
    """The derived inverse kinematics (derive/legs/rprr.py) evaluated at 30 digits: its angles
    put the canonical forward map on the target to 1e-25, and the C agrees to 1e-12."""
    from derive.legs import rprr

    mpmath.mp.dps = 30
    foot_symbols = sp.symbols("foot_0:3", real=True)
    x, y, z, big_z, dx, dz, c, root = sp.symbols("x y z Z D_x D_z c root", real=True)
    frame = sp.lambdify((*rprr.RPRR_MODEL, *foot_symbols), rprr.leg_frame_point(foot_symbols), "mpmath")
    knee = sp.lambdify((*rprr.RPRR_MODEL, x, big_z), rprr.knee_terms(x, big_z), "mpmath")
    args = sp.lambdify((*rprr.RPRR_MODEL, x, y, z, big_z, dx, dz, c, root),
                       rprr.angle_arguments(x, y, z, big_z, dx, dz, c, root), "mpmath")
    thetas = sp.symbols("t0:3", real=True)
    forward = sp.lambdify((*rprr.RPRR_MODEL, *thetas), rprr.canonical_foot(thetas), "mpmath")
    rng = np.random.default_rng(10)
    checked = 0
    for trial in range(15):
        robot = _robot(200 + trial, 1)
        leg = robot.legs[0]
        model = [mpmath.mpf(float(v)) for v in leg.classification.rprr_model]
        model[24] = mpmath.sqrt(1 - model[23] ** 2)  # the skew's cosine to 30 digits
        q = rng.uniform(-np.pi, np.pi, 3)
        target = robot.feet_from_joints(q[None])[0]
        point = frame(*model, *[mpmath.mpf(float(v)) for v in target])
        slots = robot.leg_inverse_kinematics(0, target)
        c_joints = {b.branch: b.joints for b in slots}
        for first, side in ((0, 1), (1, -1)):
            big = side * model[22] * mpmath.sqrt(max(point[3], 0))
            kn = knee(*model, point[0], big)
            if kn[3] < 0:
                continue
            for k, sign in ((0, 1), (1, -1)):
                r = sign * model[21] * mpmath.sqrt(kn[3])
                angles = [mpmath.atan2(a, b) for a, b in args(*model, point[0], point[1], point[2], big, kn[0], kn[1], kn[2], r)]
                back = forward(*model, *angles)
                assert max(abs(back[i] - point[i]) for i in range(3)) < mpmath.mpf("1e-25")
                label = leg.branch_labels[2 * first + k]
                assert wrapped_distance(c_joints[label], [float(a) for a in angles]) <= 1e-12
                checked += 1
    assert checked >= 30


def test_rprr_argument_norms_are_the_squared_norms_of_the_atan2_arguments():
    """The runtime forms cos/sin of each angle as its atan2 arguments over sqrt of a derived
    squared norm (derive/legs/rprr.py first_joint_norm, planar_norms): each norm is the
    arguments' squared norm identically, for any model (s3 = +-1) and either branch sign."""
    from derive.legs import rprr

    x, y, z, big_z, dx, dz, c, root = sp.symbols("x y z Z D_x D_z c root", real=True)
    t1, t2, t3 = rprr.angle_arguments(x, y, z, big_z, dx, dz, c, root)
    norm2, norm3 = rprr.planar_norms(dx, dz, c, root**2)
    for args, norm in ((t1, rprr.first_joint_norm(x, y, z, big_z**2)), (t2, norm2), (t3, norm3)):
        assert sp.expand((args[0] ** 2 + args[1] ** 2 - norm).subs(rprr.s3**2, 1)) == 0


def test_feet_and_jacobians_together_equal_the_separate_calls():
    robot = _robot(13, 3)
    q = np.random.default_rng(13).uniform(-np.pi, np.pi, (5, 3, 3))
    feet, jacobians, status = robot.feet_and_jacobians(q)
    assert np.all(status == Status.OK)
    assert np.max(np.abs(feet - robot.feet_from_joints(q)[0])) <= 1e-15
    assert np.max(np.abs(jacobians - robot.foot_jacobians(q)[0])) <= 1e-15
    one_feet, one_jacobians = robot.feet_and_jacobians(q[0])
    assert np.array_equal(one_feet, feet[0]) and np.array_equal(one_jacobians, jacobians[0])


def test_batched_inverse_displacement_equals_single_calls_and_flags_items():
    robot = Robot(go1_like_robot())
    rng = np.random.default_rng(14)
    n = 30
    q = np.stack([np.column_stack([rng.uniform(-0.8, 0.8, 4), rng.uniform(-0.6, 2.5, 4),
                                   rng.uniform(-2.7, -0.95, 4)]) for _ in range(n)])
    poses = np.tile(np.eye(4), (n, 1, 1))
    poses[:, :3, 3] = rng.normal(size=(n, 3)) * 0.1
    feet = np.stack([robot.feet_from_joints(q[k], poses[k]) for k in range(n)])
    feet[4, 2] = [5.0, 0.0, 0.0]
    joints, status = robot.inverse_displacement(poses, feet, reference=q)
    assert status[4, 2] == Status.UNREACHABLE and np.all(np.isnan(joints[4, 2]))
    assert np.all(status[np.arange(n) != 4] == Status.OK)
    for k in (0, 9, 29):
        assert np.array_equal(joints[k], robot.inverse_displacement(poses[k], feet[k], reference=q[k]))
    assert np.max(np.abs(joints[:4] - q[:4])) <= 1e-9


def test_strider_from_its_description_reproduces_table_3_3():
    """robots/strider.toml through the general leg machinery: Table 3.3 to its printed
    precision on one branch label for all three legs, and every branch of the strider module
    (knee up/down x rotator normal/flipped) is a branch of the general solver."""
    from pathlib import Path

    from parloco_gen import strider
    from parloco_gen.thesis_examples import TABLE_3_1, TABLE_3_2, TABLE_3_3_DEG, TABLE_3_3_PRECISION_DEG

    robot = Robot.from_description(Path(__file__).resolve().parents[1] / "robots" / "strider.toml")
    assert [leg.structure for leg in robot.legs] == [RPRR] * 3
    pose = strider.body_pose(TABLE_3_1["roll"], TABLE_3_1["pitch"], TABLE_3_1["yaw"], TABLE_3_1["position"])
    printed = np.radians(TABLE_3_3_DEG)
    labels = set()
    for leg in robot.legs:
        base_foot = np.linalg.solve(pose, [*TABLE_3_2[leg.index], 1.0])[:3]
        branches = robot.leg_inverse_kinematics(leg.index, base_foot)
        matching = [b for b in branches
                    if np.max(np.abs(np.degrees(np.angle(np.exp(1j * (b.joints - printed[leg.index]))))))
                    <= TABLE_3_3_PRECISION_DEG]
        assert len(matching) == 1
        labels.add(matching[0].branch)
        for knee in ("down", "up"):
            for rotator in ("normal", "flipped"):
                theirs = strider.inverse_displacement(pose, TABLE_3_2, knee=knee, rotator=rotator)[leg.index]
                assert min(wrapped_distance(b.joints, theirs) for b in branches) <= 1e-12
    assert len(labels) == 1
    joints = robot.inverse_displacement(pose, np.asarray(TABLE_3_2), branch=labels.pop())
    assert np.max(np.abs(np.degrees(joints) - np.asarray(TABLE_3_3_DEG))) <= TABLE_3_3_PRECISION_DEG


@pytest.mark.parametrize("seed", range(3))
def test_adversarial_feet_get_a_status_never_a_silent_nan(seed):
    """Huge, tiny, denormal, inf and NaN coordinates, the hip-offset cylinder, the axis: every
    slot is UNREACHABLE (NaN angles) or has finite angles and residual; nothing else."""
    robot = _robot(300 + seed, 1)
    rng = np.random.default_rng(300 + seed)
    specials = [0.0, 5e-324, 1e-300, 1e-8, 1.0, 1e6, 1e7, 1e300, np.inf, -np.inf, np.nan]
    feet = np.array([[rng.choice(specials) * rng.choice([-1, 1]) for _ in range(3)] for _ in range(300)])
    feet[:50] = rng.normal(size=(50, 3)) * 0.3
    feet[50:60] = robot.legs[0].classification.poe[9:12]  # on the first axis
    joints, status = robot.leg_inverse_kinematics(0, feet)
    with np.errstate(over="ignore"):
        size = np.linalg.norm(np.where(np.isfinite(feet), feet, 0.0), axis=1)
    finite_input = np.all(np.isfinite(feet), axis=1) & (size <= 1e6)
    for k in range(len(feet)):
        for slot in range(4):
            if status[k, slot] == Status.UNREACHABLE or status[k, slot] == Status.BAD_INPUT:
                assert np.all(np.isnan(joints[k, slot]))
            else:
                assert finite_input[k] and np.all(np.isfinite(joints[k, slot]))
        if not finite_input[k]:
            assert np.all(status[k] == Status.BAD_INPUT)


def test_robot_copies_and_pickles_and_a_copy_computes_the_same():
    """A Robot (and its legs) deep-copies, pickles and converts with dataclasses.asdict as a
    plain object: the single-call fast paths keep no cffi pointers on it."""
    import copy
    import dataclasses
    import pickle

    robot = _robot(seed=3)
    q = np.random.default_rng(3).uniform(-1.0, 1.0, (robot.n_legs, 3))
    for clone in (copy.deepcopy(robot), pickle.loads(pickle.dumps(robot))):
        np.testing.assert_array_equal(clone.feet_from_joints(q), robot.feet_from_joints(q))
        foot = robot.feet_from_joints(q)[1]
        assert [b.branch for b in clone.leg_inverse_kinematics(1, foot)] == \
            [b.branch for b in robot.leg_inverse_kinematics(1, foot)]
    assert dataclasses.asdict(robot.legs[0])["name"] == robot.legs[0].name


def test_robot_state_without_the_newer_caches_unpickles_and_computes():
    """A Robot's pickled state from before a per-stance cache existed (no such key) restores to
    a Robot whose calls work: __setstate__ starts the missing caches empty."""
    import pickle

    robot = _robot(seed=4)
    state = robot.__getstate__()
    for cache in ("_pointers", "_jacobian_stances", "_fit_stances"):
        del state[cache]
    clone = pickle.loads(pickle.dumps(robot))
    clone.__setstate__(state)
    q = np.random.default_rng(4).uniform(-1.0, 1.0, (robot.n_legs, 3))
    np.testing.assert_array_equal(clone.feet_from_joints(q), robot.feet_from_joints(q))
    stance = (0, 1, 2)
    for a, b in zip(clone.jacobians(q, stance), robot.jacobians(q, stance)):
        np.testing.assert_array_equal(a, b)
