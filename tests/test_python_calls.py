"""The Python layer's single-call entry points (src/parloco_gen/_python_calls.c): each returns
what the generated kernel it forwards to returns, bit for bit, in its packed output layout, and
the file is held to generated/'s rules (strict C99 under gcc and clang, no allocation, no I/O,
no mutable statics)."""
from __future__ import annotations

import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest

from parloco_gen import Robot, Status, impass, strider
from parloco_gen import thesis_examples as thesis
from parloco_gen._core import ffi, lib

ROOT = Path(__file__).resolve().parents[1]
SOURCE = ROOT / "src" / "parloco_gen" / "_python_calls.c"
STRICT = ["-std=c99", "-Wall", "-Wextra", "-Werror", "-pedantic", "-Wshadow", "-Wdouble-promotion",
          "-Wconversion"]


def _doubles(array):
    return ffi.from_buffer("double[]", array)


def _ints(array):
    return ffi.from_buffer("int[]", array)


@pytest.mark.parametrize("compiler", ["gcc", "clang"])
def test_entry_points_compile_under_the_strict_flags(compiler, tmp_path):
    if shutil.which(compiler) is None:
        pytest.skip(f"{compiler} not installed")
    result = subprocess.run([compiler, *STRICT, "-O2", "-I", str(ROOT / "generated"), "-c", str(SOURCE),
                             "-o", str(tmp_path / "calls.o")], capture_output=True, text=True)
    assert result.returncode == 0, result.stderr


def test_entry_points_allocate_nothing_and_keep_no_state():
    text = SOURCE.read_text()
    for forbidden in ("malloc(", "calloc(", "realloc(", "free(", "printf(", "fopen(", "exit(", "static "):
        assert forbidden not in text, forbidden


@pytest.fixture(scope="module")
def strider_robot():
    return Robot.from_description(ROOT / "robots" / "strider.toml")


def test_leg_ik_entry_point_equals_the_kernel(strider_robot):
    rng = np.random.default_rng(3)
    b = lib.PARLOCO_LEG_BRANCHES
    for leg in strider_robot.legs:
        model = np.concatenate([leg._poe, leg._rprr, leg._c_limits])
        for foot in [*rng.uniform(-1.0, 1.0, (20, 3)), np.array([50.0, 0.0, 0.0]), np.array([np.nan, 0, 0])]:
            joints, residual = np.full((b, 3), -7.0), np.full(b, -7.0)
            status_out, within = np.full(b, -7, np.intc), np.full(b, -7, np.intc)
            expected = lib.parloco_leg_rprr_ik(_doubles(leg._poe), _doubles(leg._rprr), _doubles(leg._c_limits),
                                               _doubles(foot), _doubles(joints), _doubles(residual),
                                               _ints(status_out), _ints(within))
            out = np.full(6 * b, -7.0)
            got = lib.parloco_py_leg_rprr_ik(_doubles(model), *foot.tolist(), _doubles(out))
            assert got == expected
            np.testing.assert_array_equal(out, np.concatenate([joints.ravel(), residual, status_out, within]))


def test_impass_ik_entry_point_equals_the_kernel():
    n = impass._N
    geometry = impass._DEFAULT_GEOMETRY._ptr
    for contact, topology, targets in [("parallel", 4.0, (5.336, 4.438)), ("parallel", 0.0, (8.0, 5.0)),
                                       ("skew", 20.0, (3.0, 2.0)), ("parallel", 4.0, (np.nan, 1.0))]:
        for pair in impass._PAIRS.values():
            virtual, joints, tail = (np.full(3 * n, -7.0) for _ in range(3))
            pose, flags, count = np.full(16 * n, -7.0), np.full(n, -7, np.intc), np.full(1, -7, np.intc)
            expected = lib.parloco_impass_inverse_kinematics(
                geometry, impass.CONTACTS[contact], topology, pair, list(targets), _doubles(virtual),
                _doubles(joints), _doubles(pose), _doubles(tail), _ints(flags), _ints(count))
            doubles, ints = np.full(25 * n, -7.0), np.full(n + 1, -7, np.intc)
            got = lib.parloco_py_impass_inverse_kinematics(geometry, impass.CONTACTS[contact], topology, pair,
                                                           *targets, _doubles(doubles), _ints(ints))
            assert got == expected
            np.testing.assert_array_equal(doubles, np.concatenate([joints, virtual, tail, pose]))
            np.testing.assert_array_equal(ints, np.concatenate([flags, count]))


def test_stance_fk_entry_point_equals_the_kernel_on_the_stance_rows(strider_robot):
    m = lib.PARLOCO_STANCE_MAX_FK_SOLUTIONS
    table_3_1 = thesis.TABLE_3_1
    pose = strider.body_pose(table_3_1["roll"], table_3_1["pitch"], table_3_1["yaw"], table_3_1["position"])
    feet = np.array(thesis.TABLE_3_2)
    joints = strider_robot.inverse_displacement(pose, feet)
    two_two_two = np.ones((3, 3), dtype=bool)
    for leg, joint in thesis.TABLE_3_4_UNSENSED:
        two_two_two[leg, joint] = False
    for stance in [(0, 1, 2), (2, 0, 1), (1, 2, 0)]:
        for sensed in (two_two_two, np.ones((3, 3), dtype=bool)):
            readings = np.where(sensed, joints[list(stance)], 0.0)
            c_mask = np.ascontiguousarray(sensed, dtype=np.intc)
            poe = np.ascontiguousarray(np.concatenate([strider_robot.legs[k]._poe for k in stance]))
            world = np.ascontiguousarray(feet[list(stance)])
            marked = joints.copy()
            for m_row, leg in enumerate(stance):
                marked[leg][~sensed[m_row]] = np.nan  # unsensed readings must not reach the solve
            outputs = {"poses": np.full(16 * m, -7.0), "joints": np.full(9 * m, -7.0), "feet": np.full(9 * m, -7.0),
                       "residuals": np.full(m, -7.0), "closest": np.full(1, -7.0), "stable": np.zeros(m, np.intc),
                       "pose_index": np.zeros(m, np.intc), "counts": np.full(4, -7, np.intc)}  # (ints: the entry point starts from 0)
            o, c = outputs, outputs["counts"]
            expected = lib.parloco_stance_forward_displacement(
                _doubles(poe), _doubles(readings), _ints(c_mask), ffi.NULL, _doubles(world), 1e-6,
                _doubles(o["poses"]), _doubles(o["joints"]), _doubles(o["feet"]), _doubles(o["residuals"]),
                _ints(o["stable"]), _ints(c[0:]), _ints(c[1:]), _doubles(o["closest"]), _ints(o["pose_index"]),
                _ints(c[2:]), _ints(c[3:]))
            out = np.full(37 * m + 5, -7.0)
            got = lib.parloco_py_stance_forward_displacement(
                _doubles(poe), _doubles(marked), len(marked), *stance, _ints(c_mask), ffi.NULL, _doubles(world),
                1e-6, _doubles(out))
            assert got == expected == 0
            np.testing.assert_array_equal(out, np.concatenate([o["poses"], o["joints"], o["feet"], o["residuals"],
                                                               o["closest"], o["stable"], o["pose_index"], c]))
    out = np.full(37 * m + 5, -7.0)
    for bad in [(0, 1, 3), (0, 1, -1), (0, 1, 1)]:  # a leg beyond the joints' rows, negative, repeated
        assert lib.parloco_py_stance_forward_displacement(
            _doubles(poe), _doubles(marked), len(marked), *bad, _ints(c_mask), ffi.NULL, _doubles(world), 1e-6,
            _doubles(out)) == Status.BAD_INPUT
        assert np.all(out == -7.0)  # nothing written


def _table_pose_and_joints(robot):
    table_3_1 = thesis.TABLE_3_1
    pose = strider.body_pose(table_3_1["roll"], table_3_1["pitch"], table_3_1["yaw"], table_3_1["position"])
    feet = np.array(thesis.TABLE_3_2)
    return pose, feet, robot.inverse_displacement(pose, feet)


def test_feet_in_base_entry_point_is_the_inverse_rigid_map(strider_robot):
    rng = np.random.default_rng(5)
    pose, feet, _ = _table_pose_and_joints(strider_robot)
    poses = np.stack([pose, np.eye(4), strider.body_pose(0.3, -0.2, 1.0, (0.1, -0.2, 1.3))])
    many = rng.uniform(-1.0, 1.0, (3, 4, 3))
    out = np.full((3, 4, 3), -7.0)
    lib.parloco_py_feet_in_base(3, 4, _doubles(poses), 16, _doubles(many), _doubles(out))
    expected = np.einsum("kri,kjr->kji", poses[:, :3, :3], many - poses[:, None, :3, 3])
    np.testing.assert_allclose(out, expected, rtol=0, atol=1e-15)
    one = np.full((3, 4, 3), -7.0)  # a shared pose (stride 0) is pose 0 for every item
    lib.parloco_py_feet_in_base(3, 4, _doubles(poses), 0, _doubles(many), _doubles(one))
    for k in range(3):
        single = np.full((4, 3), -7.0)
        lib.parloco_py_feet_in_base(1, 4, _doubles(poses[0]), 0, _doubles(many[k]), _doubles(single))
        np.testing.assert_array_equal(one[k], single)


def _nearest_joints(robot, pose, feet, reference):
    """Robot.inverse_displacement's choice from the leg IK kernel itself (numpy choice)."""
    base = np.full((robot.n_legs, 3), -7.0)
    lib.parloco_py_feet_in_base(1, robot.n_legs, _doubles(pose), 0, _doubles(feet), _doubles(base))
    b = lib.PARLOCO_LEG_BRANCHES
    chosen = []
    for k, leg in enumerate(robot.legs):
        joints, residual = np.empty((b, 3)), np.empty(b)
        status, within = np.empty(b, np.intc), np.empty(b, np.intc)
        lib.parloco_leg_rprr_ik(_doubles(leg._poe), _doubles(leg._rprr), _doubles(leg._c_limits),
                                _doubles(np.ascontiguousarray(base[k])), _doubles(joints), _doubles(residual),
                                _ints(status), _ints(within))
        delta = joints - reference[k]
        distance = np.max(np.abs(np.arctan2(np.sin(delta), np.cos(delta))), axis=-1)
        usable = (status != Status.UNREACHABLE) & (within != 0)
        if not usable.any():
            return None, Status.UNREACHABLE
        best = int(np.argmin(np.where(usable, distance, np.inf)))
        if status[best] == Status.SINGULAR:
            return None, Status.SINGULAR
        chosen.append(joints[best])
    return np.array(chosen), Status.OK


def test_robot_inverse_displacement_entry_point_equals_the_leg_kernels_and_their_nearest_branch(strider_robot):
    robot = strider_robot
    models = robot._leg_ik_models_all()
    rng = np.random.default_rng(8)
    pose, feet, joints = _table_pose_and_joints(robot)
    for reference in [None, joints, joints + rng.uniform(-0.5, 0.5, (3, 3)), rng.uniform(-3.0, 3.0, (3, 3))]:
        for target in [feet, feet + rng.uniform(-0.05, 0.05, (3, 3)), feet + [[9.0, 0.0, 0.0], [0, 0, 0], [0, 0, 0]]]:
            target = np.ascontiguousarray(target)
            expected, expected_status = _nearest_joints(robot, pose, target,
                                                        np.zeros((3, 3)) if reference is None else reference)
            out = np.full((3, 3), -7.0)
            got = lib.parloco_py_robot_inverse_displacement(
                models, 3, _doubles(pose), _doubles(target), ffi.NULL if reference is None else _doubles(reference),
                _doubles(out))
            assert got == expected_status
            if got == Status.OK:
                np.testing.assert_array_equal(out, expected)
                np.testing.assert_array_equal(robot.inverse_displacement(pose, target, reference=reference), out)
    not_rigid, nan_feet, nan_reference = pose.copy(), feet.copy(), joints.copy()
    not_rigid[0, 0] += 1e-3
    nan_feet[1, 2] = np.nan
    nan_reference[2, 0] = np.inf
    for bad_pose, bad_feet, bad_reference in [(not_rigid, feet, joints), (pose, nan_feet, joints),
                                              (pose, feet, nan_reference)]:
        out = np.full((3, 3), -7.0)
        assert lib.parloco_py_robot_inverse_displacement(
            models, 3, _doubles(bad_pose), _doubles(bad_feet), _doubles(bad_reference), _doubles(out)) == Status.BAD_INPUT
        assert np.all(out == -7.0)  # nothing written


def test_stance_jacobians_entry_point_equals_the_kernel_on_the_stance_rows(strider_robot):
    from parloco_gen._stance_jacobian import jacobian_model

    _, _, joints = _table_pose_and_joints(strider_robot)
    for stance in [(0, 1, 2), (2, 0, 1), (1, 2, 0)]:
        model = jacobian_model(strider_robot, stance)[1]
        for reading in (joints, np.where(np.arange(9).reshape(3, 3) == 4, np.nan, joints)):
            reading = np.ascontiguousarray(reading)
            J_x, J_q = np.full(54, -7.0), np.full(9, -7.0)
            expected = lib.parloco_stance_jacobians(model, _doubles(np.ascontiguousarray(reading[list(stance)])),
                                                    _doubles(J_x), _doubles(J_q))
            got_x, got_q = np.full(54, -7.0), np.full(9, -7.0)
            got = lib.parloco_py_stance_jacobians(model, _doubles(reading), 3, *stance, _doubles(got_x), _doubles(got_q))
            assert got == expected
            np.testing.assert_array_equal(got_x, J_x)
            np.testing.assert_array_equal(got_q, J_q)
    model = jacobian_model(strider_robot, (0, 1, 2))[1]
    for bad in [(0, 1, 3), (0, 1, -1), (0, 1, 1)]:
        got_x, got_q = np.full(54, -7.0), np.full(9, -7.0)
        assert lib.parloco_py_stance_jacobians(model, _doubles(joints), 3, *bad, _doubles(got_x),
                                               _doubles(got_q)) == Status.BAD_INPUT
        assert np.all(got_x == -7.0) and np.all(got_q == -7.0)


def test_least_squares_pose_entry_point_equals_the_kernel_with_the_largest_residual(strider_robot):
    pose, feet, joints = _table_pose_and_joints(strider_robot)
    rng = np.random.default_rng(2)
    for stance in [(0, 1, 2), (2, 0, 1)]:
        poe = np.ascontiguousarray(np.concatenate([strider_robot.legs[k]._poe for k in stance]))
        for reading, world in [(joints, feet), (joints + rng.normal(0.0, 1e-3, (3, 3)), feet),
                               (joints, np.zeros((3, 3))), (np.where(np.eye(3) > 0, np.nan, joints), feet)]:
            reading, world = np.ascontiguousarray(reading), np.ascontiguousarray(world[list(stance)])
            fitted, residuals = np.full(16, -7.0), np.full(3, -7.0)
            expected = lib.parloco_stance_least_squares_pose(
                3, _doubles(poe), _doubles(np.ascontiguousarray(reading[list(stance)])), _doubles(world),
                _doubles(fitted), _doubles(residuals))
            out = np.full(20, -7.0)
            got = lib.parloco_py_stance_least_squares_pose(_doubles(poe), _doubles(reading), 3,
                                                           ffi.new("int[]", list(stance)), 3, _doubles(world),
                                                           _doubles(out))
            assert got == expected
            np.testing.assert_array_equal(out[:19], np.concatenate([fitted, residuals]))
            if got == Status.OK:
                assert out[19] == max(residuals.tolist())
    for legs, k in [((0, 1, 3), 3), ((0, 1, -1), 3), ((0, 1, 1), 3), ((0, 1), 2), ((0, 1, 2), 9)]:
        out = np.full(20, -7.0)
        assert lib.parloco_py_stance_least_squares_pose(_doubles(poe), _doubles(joints), 3,
                                                        ffi.new("int[]", list(legs)), k, _doubles(feet),
                                                        _doubles(out)) == Status.BAD_INPUT
        assert np.all(out == -7.0)


def test_conditioning_and_body_twist_entry_points_equal_the_kernels_with_a_bool_mask():
    from parloco_gen._strider_robot import stance_model

    model = stance_model(strider._DEFAULT_GEOMETRY)[1]
    _, _, joints = _table_pose_and_joints(Robot.from_description(ROOT / "robots" / "strider.toml"))
    rates = np.array([[0.1, -0.2, 0.3], [0.05, 0.1, -0.1], [-0.2, 0.15, 0.05]])
    masks = [np.ones((3, 3), dtype=bool), np.array([[1, 1, 0], [1, 1, 0], [1, 1, 1]], dtype=bool),
             np.array([[1, 0, 0], [1, 1, 0], [1, 1, 1]], dtype=bool)]  # 9, 7 and 5 active
    for mask in masks:
        c_mask = np.ascontiguousarray(mask, dtype=np.intc)
        for reading in (joints, np.where(np.eye(3) > 0, np.nan, joints)):
            reading = np.ascontiguousarray(reading)
            report, got_report = np.full(4, -7.0), np.full(4, -7.0)
            expected = lib.parloco_stance_conditioning(model, _doubles(reading), _ints(c_mask), 1e-9, _doubles(report))
            got = lib.parloco_py_stance_conditioning(model, _doubles(reading), ffi.from_buffer("unsigned char[]", mask),
                                                     1e-9, _doubles(got_report))
            twist, residual, out = np.full(6, -7.0), np.full(1, -7.0), np.full(7, -7.0)
            expected_twist = lib.parloco_stance_body_twist(model, _doubles(reading), _ints(c_mask), _doubles(rates),
                                                           ffi.NULL, _doubles(twist), _doubles(residual))
            got_twist = lib.parloco_py_stance_body_twist(model, _doubles(reading),
                                                         ffi.from_buffer("unsigned char[]", mask), _doubles(rates),
                                                         _doubles(out))
            if mask.sum() < 6:  # refused before the kernel: nothing written
                assert got == got_twist == Status.BAD_INPUT
                assert np.all(got_report == -7.0) and np.all(out == -7.0)
                continue
            assert got == expected and got_twist == expected_twist
            np.testing.assert_array_equal(got_report, report)
            np.testing.assert_array_equal(out, np.concatenate([twist, residual]))


def test_statics_entry_points_equal_the_batch_kernels_of_one_item(strider_robot):
    _, _, joints = _table_pose_and_joints(strider_robot)
    poe = strider_robot._poe
    forces = np.array([[0.0, 0.0, 30.0], [1.0, 0.0, 25.0], [0.0, -1.0, 28.0]])
    singular = joints.copy()
    singular[0, 2] = 0.0  # a straight knee: that leg's foot Jacobian is singular
    for reading, values in [(joints, forces), (singular, forces), (joints, np.full((3, 3), np.nan)),
                            (np.full((3, 3), 1e7), forces)]:
        for batch, single in [(lib.parloco_leg_joint_torques_batch, lib.parloco_py_leg_joint_torques),
                              (lib.parloco_leg_foot_forces_batch, lib.parloco_py_leg_foot_forces)]:
            expected, status = np.full((3, 3), -7.0), np.full(1, -7, np.intc)
            batch(1, 3, _doubles(poe), _doubles(reading), _doubles(values), _doubles(expected), _ints(status))
            out = np.full((3, 3), -7.0)
            assert single(_doubles(poe), 3, _doubles(reading), _doubles(values), _doubles(out)) == status[0]
            np.testing.assert_array_equal(out, expected)


def test_impass_ik_count_entry_point_equals_the_kernel_and_returns_the_count():
    n = impass._N
    geometry = impass._DEFAULT_GEOMETRY._ptr
    seen = set()
    for contact, topology, targets in [("parallel", 4.0, (5.336, 4.438)), ("parallel", 0.0, (8.0, 5.0)),
                                       ("skew", 20.0, (3.0, 2.0)), ("parallel", 4.0, (np.nan, 1.0)),
                                       ("parallel", 4.0, (500.0, 400.0))]:
        for pair in impass._PAIRS.values():
            virtual, joints, tail = (np.full(3 * n, -7.0) for _ in range(3))
            pose, flags, count = np.full(16 * n, -7.0), np.zeros(n, np.intc), np.full(1, -7, np.intc)  # (ints: the entry point starts from 0)
            status = lib.parloco_impass_inverse_kinematics(
                geometry, impass.CONTACTS[contact], topology, pair, list(targets), _doubles(virtual),
                _doubles(joints), _doubles(pose), _doubles(tail), _ints(flags), _ints(count))
            out = np.full(26 * n, -7.0)
            got = lib.parloco_py_impass_inverse_kinematics_count(geometry, impass.CONTACTS[contact], topology,
                                                                 pair, *targets, _doubles(out))
            seen.add(int(status))
            if status in (Status.BAD_INPUT, Status.SINGULAR):
                assert got == -status
            else:
                assert got == count[0] >= 0
            np.testing.assert_array_equal(out, np.concatenate([joints, virtual, tail, pose, flags]))
    assert {int(Status.OK), int(Status.BAD_INPUT)} <= seen


def test_robot_jacobians_seen_stance_path_equals_the_general_path_and_keeps_every_refusal(strider_robot):
    """Robot.jacobians keeps the stance tuples it has checked (the inline single-call path):
    a later call with that tuple gives the general path's result bit for bit, unaliased, and a
    float, bool or list spelling equal to it, a NaN reading, a non-contiguous reading or a
    pickled robot still take the checks (the same errors as before the stance was seen)."""
    import pickle

    from parloco_gen import _stance_jacobian

    _, _, joints = _table_pose_and_joints(strider_robot)
    robot = Robot.from_description(ROOT / "robots" / "strider.toml")
    stance = (2, 0, 1)
    first = robot.jacobians(joints, stance)  # checked, then kept
    assert robot._jacobian_stances[stance][0] is stance
    second = robot.jacobians(joints, stance)
    third = robot.jacobians(joints + 0.01, stance)
    general = _stance_jacobian.jacobians(robot, joints, stance)
    for got in (first, second):
        np.testing.assert_array_equal(got[0], general[0])
        np.testing.assert_array_equal(got[1], general[1])
    assert not np.array_equal(third[0], first[0])  # the next call does not overwrite a kept result
    assert not np.shares_memory(second[0], third[0]) and not np.shares_memory(second[1], third[1])
    for spelling in [(2.0, 0, 1), (2, False, 1)]:
        with pytest.raises(ValueError):
            robot.jacobians(joints, spelling)
    np.testing.assert_array_equal(robot.jacobians(joints, [2, 0, 1])[0], general[0])
    bad = joints.copy()
    bad[0, 1] = np.nan
    with pytest.raises(ValueError, match="finite"):
        robot.jacobians(bad, stance)
    np.testing.assert_array_equal(robot.jacobians(np.asfortranarray(joints), stance)[0], general[0])
    copy = pickle.loads(pickle.dumps(robot))
    assert copy._jacobian_stances == {}
    np.testing.assert_array_equal(copy.jacobians(joints, stance)[0], general[0])


def test_robot_least_squares_pose_seen_stance_path_equals_the_general_path(strider_robot):
    """Robot.least_squares_pose keeps the int stance tuples it has fitted: a later call with the
    tuple gives the general path's StancePose bit for bit, its arrays its own, and a float or
    bool spelling, NaN feet or a pickled robot still take the checks."""
    import pickle

    from parloco_gen import _stance_fit

    pose, feet, joints = _table_pose_and_joints(strider_robot)
    robot = Robot.from_description(ROOT / "robots" / "strider.toml")
    stance = (1, 2, 0)
    world = np.ascontiguousarray(feet[list(stance)])
    first = robot.least_squares_pose(joints, stance, world)
    assert robot._fit_stances[stance][0] is stance
    second = robot.least_squares_pose(joints, stance, world)
    general = _stance_fit.least_squares_pose(robot, joints, stance, world)
    for got in (first, second):
        np.testing.assert_array_equal(got.pose, general.pose)
        np.testing.assert_array_equal(got.leg_residuals, general.leg_residuals)
        assert got.residual == general.residual and got.status == general.status and got.stance == general.stance
    moved = robot.least_squares_pose(joints + 0.01, stance, world)
    assert not np.array_equal(moved.pose, second.pose) and not np.shares_memory(moved.pose, second.pose)
    for spelling in [(1.0, 2, 0), (True, 2, 0)]:
        with pytest.raises(ValueError):
            robot.least_squares_pose(joints, spelling, world)
    bad = world.copy()
    bad[1, 2] = np.nan
    with pytest.raises(ValueError):
        robot.least_squares_pose(joints, stance, bad)
    copy = pickle.loads(pickle.dumps(robot))
    assert copy._fit_stances == {}
    np.testing.assert_array_equal(copy.least_squares_pose(joints, stance, world).pose, general.pose)


def test_strider_fk_base_sides_cache_is_keyed_by_value_not_by_bytes_alone():
    """strider.forward_displacement keeps validated base sides by a float64 (3,) array's bytes: an
    array of another dtype with the same bytes (an int64 view: other lengths) is validated and
    used as its own values, not given the cached float lengths."""
    table_3_1 = thesis.TABLE_3_1
    pose = strider.body_pose(table_3_1["roll"], table_3_1["pitch"], table_3_1["yaw"], table_3_1["position"])
    feet = np.array(thesis.TABLE_3_2)
    joints = strider.inverse_displacement(pose, feet)
    sensed = np.ones((3, 3), dtype=bool)
    for leg, joint in thesis.TABLE_3_4_UNSENSED:
        sensed[leg, joint] = False
    sides = np.array([np.linalg.norm(feet[k] - feet[(k + 1) % 3]) for k in range(3)])
    assert len(strider.forward_displacement(joints, sensed, base_sides=sides).solutions) == 6  # cached now
    same_bytes = sides.view(np.int64)  # lengths of about 4.6e18 m
    got = strider.forward_displacement(joints, sensed, base_sides=same_bytes)
    expected = strider.forward_displacement(joints, sensed, base_sides=same_bytes.astype(float))
    assert (got.status, got.total, len(got.solutions)) == (expected.status, expected.total, len(expected.solutions))
    assert len(got.solutions) == 0


def test_stance_fk_setup_entry_point_equals_the_stance_rows_entry_point_with_a_compact_tail(strider_robot):
    """parloco_py_stance_fk (the fixed inputs in one parloco_py_fk_setup, the readings and feet
    as bytes) writes the poses, joints and feet of parloco_py_stance_forward_displacement bit for
    bit, then its tail compacted (counts, status, closest, the n residuals, stable flags and pose
    indices, zeros); a bad stance or a NULL input is refused with nothing written."""
    m = lib.PARLOCO_STANCE_MAX_FK_SOLUTIONS
    _, feet, joints = _table_pose_and_joints(strider_robot)
    two_two_two = np.ones((3, 3), dtype=bool)
    for leg, joint in thesis.TABLE_3_4_UNSENSED:
        two_two_two[leg, joint] = False
    sides = np.array([np.linalg.norm(feet[k] - feet[(k + 1) % 3]) for k in range(3)])
    for stance in [(0, 1, 2), (2, 0, 1)]:
        poe = np.ascontiguousarray(np.concatenate([strider_robot.legs[k]._poe for k in stance]))
        world = np.ascontiguousarray(feet[list(stance)])
        for sensed, distances, world_feet in [(two_two_two, None, world), (two_two_two, sides, None),
                                              (np.ones((3, 3), dtype=bool), None, None),
                                              (two_two_two, sides * 3.0, None)]:  # no solution
            c_mask = np.ascontiguousarray(sensed, dtype=np.intc)
            setup = ffi.new("parloco_py_fk_setup *")
            setup.n_legs, setup.legs, setup.sensed, setup.tolerance = 3, list(stance), c_mask.ravel().tolist(), 1e-6
            if distances is not None:
                setup.has_foot_distances, setup.foot_distances = 1, distances.tolist()
            expected = np.full(37 * m + 5, -7.0)
            expected_status = lib.parloco_py_stance_forward_displacement(
                _doubles(poe), _doubles(joints), 3, *stance, _ints(c_mask),
                ffi.NULL if distances is None else _doubles(distances),
                ffi.NULL if world_feet is None else _doubles(world_feet), 1e-6, _doubles(expected))
            out = np.full(37 * m + 6, -7.0)
            status = lib.parloco_py_stance_fk(_doubles(poe), setup, joints.tobytes(),
                                              ffi.NULL if world_feet is None else world_feet.tobytes(), _doubles(out))
            assert status == expected_status != Status.BAD_INPUT
            tail = expected[34 * m:]
            n = int(tail[3 * m + 1])
            np.testing.assert_array_equal(out[:16 * m].reshape(m, 16)[:n], expected[:16 * m].reshape(m, 16)[:n])
            np.testing.assert_array_equal(out[16 * m:34 * m].reshape(2, m, 9)[:, :n],
                                          expected[16 * m:34 * m].reshape(2, m, 9)[:, :n])
            compact = np.concatenate([tail[3 * m + 1:], [status, tail[m]], tail[:n], tail[m + 1:m + 1 + n],
                                      tail[2 * m + 1:2 * m + 1 + n], np.zeros(3 * (m - n))])
            np.testing.assert_array_equal(out[34 * m:], compact)
    for legs, n_legs in [((0, 1, 3), 3), ((0, 1, -1), 3), ((0, 1, 1), 3), ((0, 1, 2), 2)]:
        setup = ffi.new("parloco_py_fk_setup *")
        setup.n_legs, setup.legs, setup.sensed, setup.tolerance = n_legs, list(legs), [1] * 9, 1e-6
        out = np.full(37 * m + 6, -7.0)
        assert lib.parloco_py_stance_fk(_doubles(poe), setup, joints.tobytes(), ffi.NULL,
                                        _doubles(out)) == Status.BAD_INPUT
        assert np.all(out == -7.0)  # nothing written
    assert lib.parloco_py_stance_fk(_doubles(poe), ffi.NULL, joints.tobytes(), ffi.NULL,
                                    _doubles(out)) == Status.BAD_INPUT
    assert lib.parloco_py_stance_fk(_doubles(poe), setup, ffi.NULL, ffi.NULL, _doubles(out)) == Status.BAD_INPUT
    assert np.all(out == -7.0)
