"""Single-call results that decode their fields from one copy of the C outputs on first read
(parloco_gen._lazy_record, issue 15 item 2): every field is there with its documented type and
shape, the record is read-only, a kept result does not change when the next call runs, and it
survives pickle and deepcopy with the same fields.
"""
from __future__ import annotations

import copy
import math
import pickle
from pathlib import Path

import numpy as np
import pytest

from parloco_gen import Robot, Status, strider
from parloco_gen import thesis_examples as thesis
from parloco_gen._tracker import TrackerEstimate, TrackerWork

ROOT = Path(__file__).resolve().parents[1]


def assert_same(a, b, path="result"):
    """Field by field (arrays bitwise, NaN equal to NaN; records, tuples and lists recursively)."""
    if hasattr(a, "_fields"):
        assert type(a) is type(b), path
        for name in a._fields:
            assert_same(getattr(a, name), getattr(b, name), f"{path}.{name}")
    elif isinstance(a, np.ndarray):
        assert isinstance(b, np.ndarray) and a.dtype == b.dtype and a.shape == b.shape, path
        np.testing.assert_array_equal(a, b, err_msg=path)
    elif isinstance(a, (list, tuple)):
        assert type(a) is type(b) and len(a) == len(b), path
        for k, (x, y) in enumerate(zip(a, b)):
            assert_same(x, y, f"{path}[{k}]")
    elif isinstance(a, float) and a != a:
        assert isinstance(b, float) and b != b, path
    else:
        assert type(a) is type(b) and a == b, f"{path}: {a!r} != {b!r}"


def snapshot(record):
    """Every field decoded now and deep-copied (what the record must still hold later)."""
    return copy.deepcopy(record._asdict())


def assert_record_contract(record, fields):
    """The NamedTuple behaviour the record replaces: fields in order, read-only, indexable,
    iterable, a NamedTuple-style repr, pickle and deepcopy with the same fields."""
    assert record._fields == fields
    assert len(record) == len(fields)
    for k, name in enumerate(fields):
        assert record[k] is getattr(record, name)
    assert [id(v) for v in record] == [id(getattr(record, name)) for name in fields]
    assert repr(record).startswith(f"{type(record).__name__}({fields[0]}=")
    for name in fields + ("anything",):
        with pytest.raises(AttributeError):
            setattr(record, name, None)
    with pytest.raises(AttributeError):
        delattr(record, fields[0])
    with pytest.raises(AttributeError):
        record.no_such_field  # noqa: B018
    for clone in (pickle.loads(pickle.dumps(record)), copy.deepcopy(record), copy.copy(record)):
        assert_same(clone, record)
    replaced = record._replace(**{fields[-1]: "changed"})
    assert getattr(replaced, fields[-1]) == "changed"
    assert_same(type(record)._make(tuple(record)), record)


# ---- the tracker's estimate --------------------------------------------------------------

@pytest.fixture(scope="module")
def strider_robot():
    return Robot.from_description(ROOT / "robots" / "strider.toml")


def _table_stance(robot):
    t = thesis.TABLE_3_1
    pose = strider.body_pose(t["roll"], t["pitch"], t["yaw"], t["position"])
    feet = np.array(thesis.TABLE_3_2)
    return pose, feet, robot.inverse_displacement(pose, feet)


def _log(robot, pose, feet, cycles):
    poses = np.repeat(pose[None], cycles, axis=0)
    poses[:, 0, 3] += 0.002 * np.sin(np.arange(cycles) * 0.3)
    poses[:, 2, 3] += 0.003 * np.cos(np.arange(cycles) * 0.2)
    joints = np.array([robot.inverse_displacement(p, feet) for p in poses])
    sensor_ok = np.ones((cycles, 3, 3), dtype=bool)
    sensor_ok[cycles // 2:, 2, 1] = False  # one reading lost midway: 3-3-3, then 3-3-2
    return joints, sensor_ok


def test_tracker_estimates_kept_in_a_list_do_not_change_on_later_steps(strider_robot):
    pose, feet, _ = _table_stance(strider_robot)
    joints, sensor_ok = _log(strider_robot, pose, feet, 24)
    tracker = strider_robot.tracker((0, 1, 2), feet=feet)
    kept, at_the_time = [], []
    for k, reading in enumerate(joints):
        estimate = tracker.step(reading, None if sensor_ok[k].all() else sensor_ok[k])
        kept.append(estimate)
        # half of them decoded at once, the other half only after every later step ran
        at_the_time.append(snapshot(estimate) if k % 2 == 0 else None)
    log = strider_robot.tracker((0, 1, 2), feet=feet).run(joints, sensor_ok)
    for k, estimate in enumerate(kept):
        if at_the_time[k] is not None:
            for name, value in at_the_time[k].items():
                assert_same(getattr(estimate, name), value, f"step {k}: {name}")
        np.testing.assert_array_equal(estimate.pose, log.pose[k])
        np.testing.assert_array_equal(estimate.joints, log.joints[k])
        np.testing.assert_array_equal(estimate.excluded, log.excluded[k])
        assert (int(estimate.status), estimate.case, estimate.branch_changed) == \
            (int(log.status[k]), log.case[k], bool(log.branch_changed[k])), k
    assert [e.case for e in kept] == ["3-3-3"] * 12 + ["3-3-2"] * 12
    assert not kept[0].excluded.any() and kept[-1].excluded[2, 1] and kept[-1].excluded.sum() == 1
    assert kept[0].work.complete_solves == 1 and kept[1].work.complete_solves == 0  # each its own


def test_tracker_estimate_fields_types_and_record_contract(strider_robot):
    _, feet, joints = _table_stance(strider_robot)
    tracker = strider_robot.tracker((0, 1, 2), feet=feet)
    estimate = tracker.step(joints)
    assert isinstance(estimate, TrackerEstimate)
    assert estimate.pose.shape == (4, 4) and estimate.pose.dtype == np.float64
    assert estimate.joints.shape == (3, 3) and estimate.excluded.dtype == bool and estimate.faulty.shape == (3, 3)
    assert estimate.status is Status.OK and estimate.case == "3-3-3" and estimate.stance == (0, 1, 2)
    for name in ("branch_changed", "fault_detected", "complete_solve"):
        assert type(getattr(estimate, name)) is bool
    for name in ("condition", "residual"):
        assert type(getattr(estimate, name)) is float
    assert type(estimate.redundancy) is int and type(estimate.iterations) is int
    assert estimate.fault is None and estimate.singularity is None
    assert isinstance(estimate.work, TrackerWork) and estimate.work.fits >= 1
    assert_record_contract(tracker.step(joints), TrackerEstimate._fields)
    built = TrackerEstimate(*tuple(estimate))  # the NamedTuple's constructor still works
    assert_same(built, estimate)
    with pytest.raises(TypeError):
        TrackerEstimate(estimate.pose)  # fields without defaults are required


# ---- Robot.forward_displacement ----------------------------------------------------------

def test_stance_result_kept_does_not_change_on_the_next_call_and_keeps_its_contract(strider_robot):
    import dataclasses

    from parloco_gen._stance_fk import StanceResult, StanceSolution

    pose, feet, joints = _table_stance(strider_robot)
    sensed = np.ones((3, 3), dtype=bool)
    for leg, joint in thesis.TABLE_3_4_UNSENSED:
        sensed[leg, joint] = False
    first = strider_robot.forward_displacement(joints, sensed, (0, 1, 2), feet=feet)
    early = strider_robot.forward_displacement(joints, sensed, (0, 1, 2), feet=feet)
    early_fields = copy.deepcopy(dataclasses.asdict(early))  # decoded at once
    # other calls in between: another case (3-3-3, one solution) and another stance order
    other = strider_robot.forward_displacement(joints + 0.01, np.ones((3, 3), bool), (1, 2, 0), feet=feet[[1, 2, 0]])
    assert other.case == "3-3-3" and len(other.solutions) == 1 and other.stance == (1, 2, 0)
    assert isinstance(first, StanceResult) and dataclasses.is_dataclass(first)
    assert first.case == "2-2-2" and first.total == 16 and first.status is Status.OK and first.stance == (0, 1, 2)
    assert type(first.closest) is float and type(first.consistent) is bool and first.consistent
    assert len(first.solutions) == 6 and len(first.poses) == 6  # Table 3.4: six real solutions
    assert all(isinstance(s, StanceSolution) and s.pose.shape == (4, 4) and s.joints.shape == (3, 3)
               and s.feet.shape == (3, 3) and type(s.residual) is float and type(s.stable) is bool
               for s in first.solutions)
    assert [s.pose_index for s in first.solutions] == list(range(6))
    assert any(np.allclose(p, pose, atol=1e-9) for p in first.poses)  # the pose of Table 3.1 is among them
    np.testing.assert_array_equal(first.sensed, sensed)
    for name, value in early_fields.items():
        assert_same(getattr(early, name), value, name)
    for a, b in zip(first.solutions, early.solutions):
        assert_same(a, b)
    assert first.solutions[0].pose.base is not early.solutions[0].pose.base  # each owns its outputs
    with pytest.raises(dataclasses.FrozenInstanceError):
        first.case = "3-3-3"  # type: ignore[misc]
    for clone in (pickle.loads(pickle.dumps(first)), copy.deepcopy(first)):
        for f in dataclasses.fields(StanceResult):
            assert_same(getattr(clone, f.name), getattr(first, f.name), f.name)
    assert "solutions=[StanceSolution(pose=array(" in repr(first) and "sensed" not in repr(first)
    # a mask kept by the result is its own: changing it changes neither the next call nor the cache
    first.sensed[:] = True
    assert strider_robot.forward_displacement(joints, sensed, (0, 1, 2), feet=feet).case == "2-2-2"
    assert first.sensed.all() and not early.sensed.all()


def test_stance_fast_path_keeps_every_input_check(strider_robot):
    pose, feet, joints = _table_stance(strider_robot)
    sensed = np.ones((3, 3), dtype=bool)
    sensed[0, 2] = sensed[1, 2] = sensed[2, 2] = False
    fd = strider_robot.forward_displacement
    bad = joints.copy()
    bad[0, 0] = np.nan
    with pytest.raises(ValueError, match="sensed readings of the stance legs must be finite"):
        fd(bad, sensed, (0, 1, 2), feet=feet)
    bad[0, 0], bad[0, 2] = 0.0, np.nan  # an unsensed reading is ignored
    assert fd(bad, sensed, (0, 1, 2), feet=feet).case == "2-2-2"
    with pytest.raises(ValueError, match="collinear"):
        fd(joints, sensed, (0, 1, 2), feet=np.array([[0.0, 0, 0], [1, 0, 0], [2, 0, 0]]))
    with pytest.raises(ValueError, match="finite"):
        fd(joints, sensed, (0, 1, 2), feet=np.full((3, 3), np.nan))
    with pytest.raises(ValueError, match="feet is required"):
        fd(joints, sensed, (0, 1, 2))
    for tolerance in (-1.0, float("nan"), float("inf"), "1e-6"):
        with pytest.raises(ValueError, match="tolerance"):
            fd(joints, sensed, (0, 1, 2), feet=feet, tolerance=tolerance)
    with pytest.raises(ValueError, match="distinct"):
        fd(joints, sensed, (0, 1, 1), feet=feet)
    with pytest.raises(ValueError):
        fd(joints, sensed, (0, 1, 3), feet=feet)
    two_legs = sensed.copy()
    two_legs[2] = False
    with pytest.raises(ValueError, match="no sensed joint"):
        fd(joints, two_legs, (0, 1, 2), feet=feet)
    assert fd(joints, sensed, (0, 1, 2), feet=feet, tolerance=0).case == "2-2-2"  # an int tolerance


# ---- Robot.leg_inverse_kinematics ----------------------------------------------------------

def test_leg_branches_kept_do_not_change_on_the_next_call(strider_robot):
    from parloco_gen.robot import Branch

    _, _, joints = _table_stance(strider_robot)
    feet = strider_robot.feet_from_joints(joints)
    first = strider_robot.leg_inverse_kinematics(0, feet[0])
    at_the_time = [copy.deepcopy(tuple(b)) for b in first]
    second = strider_robot.leg_inverse_kinematics(0, feet[0] + [0.05, -0.03, 0.02])  # other joints
    far = strider_robot.leg_inverse_kinematics(0, np.array([50.0, 0.0, 0.0]))  # out of reach: none
    assert len(first) == len(second) == 4 and far == []
    for branch, kept in zip(first, at_the_time):
        assert type(branch) is Branch and isinstance(branch, tuple)
        assert_same(tuple(branch), kept)
        assert branch.joints.shape == (3,) and branch.joints.flags.writeable
        assert type(branch.residual) is float and branch.residual < 1e-12
        assert type(branch.within_limits) is bool and type(branch.singular) is bool and not branch.singular
    assert not np.allclose(first[0].joints, second[0].joints)
    assert [b.branch for b in first] == list(strider_robot.legs[0].branch_labels)
    assert any(np.allclose(b.joints, joints[0], atol=1e-9) for b in first)
    first[0].joints[:] = 0.0  # a branch's joints are its own: the next call is not affected
    assert_same(strider_robot.leg_inverse_kinematics(0, feet[0])[1], first[1])


# ---- IMPASS ----------------------------------------------------------------------------------

def test_impass_solutions_kept_do_not_change_and_keep_the_namedtuple_contract():
    from parloco_gen import impass

    targets = {"h14": 5.336, "h24": 4.438}
    first = impass.inverse_kinematics(targets, contact="parallel", spoke_difference=4.0)
    early = impass.inverse_kinematics(targets, contact="parallel", spoke_difference=4.0)
    early_fields = [snapshot(s) for s in early]  # decoded at once
    other = impass.inverse_kinematics({"h14": 5.0, "h24": 4.0}, contact="parallel", spoke_difference=4.0)
    assert len(first) == 4 and len(other) >= 1
    for solution, kept, fields in zip(first, early, early_fields):
        assert isinstance(solution, impass.Solution)
        for name, value in fields.items():
            assert_same(getattr(kept, name), value, name)
        assert_same(solution, kept)
        assert type(solution.theta) is float and type(solution.d1) is float and type(solution.flags) is int
        assert solution.pose.shape == (4, 4) and solution.virtual_joints.shape == (3,)
        assert solution.tail_contact.shape == (3,) and solution.method == "virtual_serial"
        assert solution.residual == 0.0
        np.testing.assert_allclose(solution.pose[:2, 3], [5.336, 4.438], atol=1e-9)
        np.testing.assert_array_equal(solution.joints, [solution.theta, solution.d1, solution.d2])
        assert solution.feasible == all(solution.checks.values())
        theta, d1, d2, *_ = solution  # unpacks as the NamedTuple did
        assert (theta, d1, d2) == (solution.theta, solution.d1, solution.d2)
        assert solution == solution and solution != 1  # (two with equal arrays: ambiguous, as tuples)
    assert not np.allclose(other[0].pose, first[0].pose)
    assert_record_contract(first[0], impass.Solution._fields)
    made = impass.Solution(first[0].theta, first[0].d1, first[0].d2, first[0].virtual_joints, first[0].pose,
                           first[0].tail_contact, first[0].flags, "forward_model")
    assert made.residual == 0.0 and made.method == "forward_model" and made.feasible == first[0].feasible


def test_impass_forward_result_kept_does_not_change_on_the_next_call():
    import dataclasses

    from parloco_gen import impass

    first = impass.forward_kinematics(0.5, 14.0, 10.0)
    early = impass.forward_kinematics(0.5, 14.0, 10.0)
    early_fields = copy.deepcopy(dataclasses.asdict(early))
    impass.forward_kinematics(-0.3, 12.0, 9.0)
    for name, value in early_fields.items():
        if name != "alternate":
            assert_same(getattr(early, name), value, name)
    for name in ("pose", "tail_contact", "virtual_joints", "spoke_tips"):
        assert_same(getattr(first.alternate, name), early_fields["alternate"][name], f"alternate.{name}")
    assert first.alternate.alternate is None and first.contact == first.alternate.contact == "parallel"
    assert first.pose.shape == (4, 4) and first.spoke_tips.shape == (2, 3)
    np.testing.assert_array_equal(first.joints, [0.5, 14.0, 10.0])
    assert first.spoke_difference == 4.0
    with pytest.raises(dataclasses.FrozenInstanceError):
        first.contact = "skew"  # type: ignore[misc]
    for clone in (pickle.loads(pickle.dumps(first)), copy.deepcopy(first)):
        for f in dataclasses.fields(first):
            if f.name != "alternate":
                assert_same(getattr(clone, f.name), getattr(first, f.name), f.name)
        np.testing.assert_array_equal(clone.alternate.pose, first.alternate.pose)


def test_stance_checks_name_the_first_bad_input_whatever_the_feet_type(strider_robot):
    """Readings are checked before feet, whether the feet come as an array (checked after the
    C solve refused them) or as a list (checked before it), as before the fast path."""
    _, feet, joints = _table_stance(strider_robot)
    bad = joints.copy()
    bad[1, 1] = np.inf
    collinear = [[0.0, 0, 0], [1, 0, 0], [2, 0, 0]]
    for given in (collinear, np.array(collinear)):
        with pytest.raises(ValueError, match="readings of the stance legs must be finite"):
            strider_robot.forward_displacement(bad, np.ones((3, 3), bool), (0, 1, 2), feet=given)
        with pytest.raises(ValueError, match="collinear"):
            strider_robot.forward_displacement(joints, np.ones((3, 3), bool), (0, 1, 2), feet=given)
    listed = strider_robot.forward_displacement(joints, np.ones((3, 3), bool), (0, 1, 2), feet=feet.tolist())
    assert listed.case == "3-3-3" and len(listed.solutions) == 1


# ---- Robot.least_squares_pose ----------------------------------------------------------------

@pytest.mark.parametrize("path", ["robot", "module"])
def test_least_squares_pose_kept_does_not_change_and_decodes_its_arrays_on_first_read(strider_robot, path):
    """A single fit keeps one copy of the C outputs and makes pose and leg_residuals from it on
    first read: both fast paths (Robot's seen-stance one and _stance_fit's) give the general
    fit's fields with their types, a kept result (read before or after) does not change on the
    next call, and pickle, deepcopy, repr, equality and asdict read the same fields."""
    import dataclasses

    from parloco_gen import _stance_fit

    _, feet, joints = _table_stance(strider_robot)
    stance = (2, 0, 1)
    world = np.ascontiguousarray(feet[list(stance)])
    if path == "robot":
        strider_robot.least_squares_pose(joints, stance, world)  # the stance seen once: the fast path next

        def fit(reading):
            return strider_robot.least_squares_pose(reading, stance, world)
    else:
        def fit(reading):
            return _stance_fit.least_squares_pose(strider_robot, reading, stance, world)
    first, unread = fit(joints), fit(joints)
    early = dataclasses.asdict(fit(joints))  # decoded at once
    reference = _stance_fit.least_squares_pose(strider_robot, joints.tolist(), list(stance), world.tolist())
    moved = fit(joints + 0.02)  # another reading in between
    for result in (first, unread):
        assert isinstance(result, _stance_fit.StancePose)
        assert result.pose.shape == (4, 4) and result.pose.dtype == np.float64 and result.pose.flags.writeable
        assert result.leg_residuals.shape == (3,) and result.leg_residuals.dtype == np.float64
        assert type(result.residual) is float and result.residual == result.leg_residuals.max()
        assert result.status is Status.OK and result.stance == stance
        np.testing.assert_array_equal(result.pose, reference.pose)
        np.testing.assert_array_equal(result.leg_residuals, reference.leg_residuals)
        assert result.residual == reference.residual
        for name, value in early.items():
            assert_same(getattr(result, name), value, name)
    assert not np.array_equal(moved.pose, first.pose) and not np.shares_memory(moved.pose, first.pose)
    assert not np.shares_memory(first.pose, unread.pose)
    for clone in (pickle.loads(pickle.dumps(fit(joints))), copy.deepcopy(fit(joints)), copy.copy(fit(joints))):
        for name, value in early.items():
            assert_same(getattr(clone, name), value, name)
    assert repr(fit(joints)) == repr(reference)
    assert dataclasses.asdict(fit(joints)).keys() == early.keys()
    with pytest.raises(dataclasses.FrozenInstanceError):
        first.residual = 0.0  # type: ignore[misc]
    with pytest.raises(AttributeError):
        fit(joints).no_such_field  # noqa: B018
    first.pose[:] = 0.0  # a result's arrays are its own
    np.testing.assert_array_equal(fit(joints).pose, reference.pose)


# ---- strider.forward_displacement ------------------------------------------------------------

def test_strider_fk_result_read_off_its_own_copy_equals_the_batch_item_and_keeps_its_contract():
    """A single call's FKResult reads total, closest, consistent, solutions and poses off its
    own copy of the C block on first access: each field with its type, equal to the batch's
    item (whose fields are set at once), unchanged by later calls, and the same after pickle,
    deepcopy and asdict, read or not."""
    import dataclasses

    from parloco_gen._strider_fk import FKResult, FKSolution

    pose = strider.body_pose(thesis.TABLE_3_1["roll"], thesis.TABLE_3_1["pitch"], thesis.TABLE_3_1["yaw"],
                             thesis.TABLE_3_1["position"])
    feet = np.array(thesis.TABLE_3_2)
    joints = strider.inverse_displacement(pose, feet)
    sides = np.array([np.linalg.norm(feet[i] - feet[(i + 1) % 3]) for i in range(3)])
    sensed = np.ones((3, 3), dtype=bool)
    for leg, joint in thesis.TABLE_3_4_UNSENSED:
        sensed[leg, joint] = False

    def solve(reading):
        return strider.forward_displacement(reading, sensed, base_sides=sides)

    first, unread = solve(joints), solve(joints)
    early = dataclasses.asdict(solve(joints))
    later = solve(joints + 0.01)  # another reading in between
    item = strider.forward_displacement(np.stack([joints, joints + 0.01]), sensed, base_sides=sides).result(0)
    # the other single path: a reading that is not a float64 C-contiguous array
    for result in (first, unread, solve(np.asfortranarray(joints)), solve(joints.tolist())):
        assert isinstance(result, FKResult) and result.case == "2-2-2" and result.status is Status.OK
        assert type(result.total) is int and result.total == 16 and type(result.closest) is float
        assert type(result.consistent) is bool and result.consistent
        assert len(result.solutions) == 6 and len(result.poses) == 6
        assert all(type(s) is FKSolution and type(s.residual) is float and type(s.stable) is bool
                   and type(s.pose_index) is int and s.pose.shape == (4, 4) for s in result.solutions)
        for name, value in early.items():
            assert_same(getattr(result, name), value, name)
        for name in ("total", "closest", "consistent", "case", "status"):
            assert getattr(result, name) == getattr(item, name), name
        assert_same(result.solutions, item.solutions)
        assert_same(result.poses, item.poses)
    assert not np.shares_memory(first.solutions[0].pose, unread.solutions[0].pose)
    assert not np.array_equal(later.solutions[0].joints, first.solutions[0].joints)
    for clone in (pickle.loads(pickle.dumps(solve(joints))), copy.deepcopy(solve(joints))):
        for name, value in early.items():
            assert_same(getattr(clone, name), value, name)
    assert repr(solve(joints)) == repr(first)
    with pytest.raises(AttributeError):
        solve(joints).no_such_field  # noqa: B018
    first.solutions[0].pose[:] = 0.0  # a result's arrays are its own
    assert_same(solve(joints).solutions[0].pose, unread.solutions[0].pose)


# ---- the forward displacements' block decoding (parloco_gen._fk_block) ----------------------

def _table_pose_feet():
    t = thesis.TABLE_3_1
    return strider.body_pose(t["roll"], t["pitch"], t["yaw"], t["position"]), np.array(thesis.TABLE_3_2)


# (sensed mask, base-side scale, solutions, distinct poses): Table 3.4's 2-2-2 (six solutions,
# six poses), 1-2-3 (leg branches sharing a pose: eight solutions of four poses), 2-2-2 on a base
# three times too large (no solution), 3-3-3 (one)
_TABLE_3_4_MASK = tuple(tuple(not any((leg, joint) == u for u in thesis.TABLE_3_4_UNSENSED) for joint in range(3))
                        for leg in range(3))
_BLOCK_CASES = [(_TABLE_3_4_MASK, 1.0, 6, 6), (((0, 0, 1), (0, 1, 1), (1, 1, 1)), 1.0, 8, 4),
                (_TABLE_3_4_MASK, 3.0, 0, 0), (((1, 1, 1),) * 3, 1.0, 1, 1)]


@pytest.mark.parametrize("mask, scale, n, n_poses", _BLOCK_CASES)
def test_single_forward_displacements_decode_their_block_as_the_batch_item(strider_robot, mask, scale, n, n_poses):
    """strider.forward_displacement and Robot.forward_displacement decode a single call's block
    in a few numpy operations (_fk_block): every solution and distinct pose equal to the batch
    item's (built field by field), with its types, for a full count, leg branches sharing a
    pose, no solution and one; the stance result's poses are arrays of their own, apart from its
    solutions' (as the batch item's), strider's the solutions' own pose arrays."""
    from parloco_gen._stance_fk import StanceSolution
    from parloco_gen._strider_fk import FKSolution

    sensed = np.array(mask, dtype=bool)
    pose, feet = _table_pose_feet()
    joints = strider.inverse_displacement(pose, feet)
    sides = np.array([np.linalg.norm(feet[i] - feet[(i + 1) % 3]) for i in range(3)])
    single = strider.forward_displacement(joints, sensed, base_sides=sides * scale)
    item = strider.forward_displacement(np.stack([joints, joints]), sensed, base_sides=sides * scale).result(1)
    assert len(single.solutions) == n and len(single.poses) == n_poses
    assert_same(single.solutions, item.solutions)
    assert_same(single.poses, item.poses)
    assert all(type(s) is FKSolution for s in single.solutions)
    for k, pose_k in enumerate(single.poses):  # the first solution of each pose holds that array
        first = next(s for s in single.solutions if s.pose_index == k)
        assert first.pose is pose_k

    robot_joints = strider_robot.inverse_displacement(pose, feet)
    legs = (0, 1, 2)
    distances = sides * scale
    result = strider_robot.forward_displacement(robot_joints, sensed, legs, foot_distances=distances)
    batch = strider_robot.forward_displacement(np.stack([robot_joints, robot_joints]), sensed, legs,
                                               foot_distances=distances).result(0)
    assert len(result.solutions) == n and len(result.poses) == n_poses
    assert_same(result.solutions, batch.solutions)
    assert_same(result.poses, batch.poses)
    assert all(type(s) is StanceSolution for s in result.solutions)
    assert not any(np.shares_memory(p, s.pose) for p in result.poses for s in result.solutions)


# ---- the single forward displacements' kept setups (parloco_py_stance_fk) -------------------

def _table_3_4_fresh_setups(robot):
    """Table 3.4's inputs (feet, the robot's joints, base sides, mask, strider's joints) with no
    kept setup yet, in the strider module or in ``robot``."""
    from parloco_gen import _strider_fk

    pose, feet, joints = _table_stance(robot)
    sides = np.array([np.linalg.norm(feet[k] - feet[(k + 1) % 3]) for k in range(3)])
    sensed = np.ones((3, 3), dtype=bool)
    for leg, joint in thesis.TABLE_3_4_UNSENSED:
        sensed[leg, joint] = False
    _strider_fk._SETUPS.clear()
    robot._pointers.clear()
    return feet, joints, sides, sensed, strider.inverse_displacement(pose, feet)


def _fields(result):
    import dataclasses

    return [getattr(result, f.name) for f in dataclasses.fields(result)]


def test_forward_displacements_on_seen_inputs_equal_the_checked_path_and_keep_every_refusal(strider_robot):
    """strider.forward_displacement and Robot.forward_displacement keep a call's validated mask,
    stance, base sides and tolerance (one parloco_py_fk_setup) and take it for the next call with
    the same ones: the results equal the first (checked) call's bit for bit, for a contiguous, a
    Fortran-ordered and a strided reading and in a second thread, and every bad input still gets
    its own error after the setup is kept (NaN reading, wrong shapes, bad mask, bad sides,
    negative or NaN tolerance)."""
    import threading

    from parloco_gen import _strider_fk

    feet, joints, sides, sensed, strider_joints = _table_3_4_fresh_setups(strider_robot)
    stance = (0, 1, 2)

    def calls():
        strided = np.zeros((3, 6))
        strided[:, ::2] = strider_joints
        robot_strided = np.zeros((3, 6))
        robot_strided[:, ::2] = joints
        return [strider.forward_displacement(reading, sensed, base_sides=sides)
                for reading in (strider_joints, np.asfortranarray(strider_joints), strided[:, ::2])] + \
               [strider_robot.forward_displacement(reading, sensed, stance, feet=world)
                for reading in (joints, np.asfortranarray(joints), robot_strided[:, ::2])
                for world in (feet, np.asfortranarray(feet))]

    checked = calls()  # the first calls validate and keep the setups
    assert len(_strider_fk._SETUPS) == 1 and any(type(key) is tuple and len(key) == 4 and type(key[0]) is bytes
                                                 for key in strider_robot._pointers)
    threaded: list = []
    thread = threading.Thread(target=lambda: threaded.append(calls()))
    thread.start()
    thread.join()
    for results in (calls(), threaded[0]):
        for got, expected in zip(results, checked):
            assert type(got) is type(expected)
            assert_same(_fields(got), _fields(expected))
    for result in checked[:3]:
        assert result.case == "2-2-2" and result.status is Status.OK and len(result.solutions) == 6
    fd, rfd = strider.forward_displacement, strider_robot.forward_displacement
    sensed_entry = tuple(np.argwhere(sensed)[0])
    bad = strider_joints.copy()
    bad[sensed_entry] = np.nan
    with pytest.raises(ValueError, match="NaN or inf"):
        fd(bad, sensed, base_sides=sides)
    with pytest.raises(ValueError, match="shape"):
        fd(np.zeros((3, 4)), sensed, base_sides=sides)
    with pytest.raises(ValueError, match="no sensed joint"):
        fd(strider_joints, np.array([[1, 1, 1], [1, 1, 1], [0, 0, 0]], dtype=bool), base_sides=sides)
    with pytest.raises(ValueError, match="triangle"):
        fd(strider_joints, sensed, base_sides=np.array([1.0, 1.0, 3.0]))
    for tolerance in (-1.0, float("nan")):
        with pytest.raises(ValueError, match="tolerance"):
            fd(strider_joints, sensed, base_sides=sides, tolerance=tolerance)
        with pytest.raises(ValueError, match="tolerance"):
            rfd(joints, sensed, stance, feet=feet, tolerance=tolerance)
    bad = joints.copy()
    bad[sensed_entry] = np.inf
    with pytest.raises(ValueError, match="must be finite"):
        rfd(bad, sensed, stance, feet=feet)
    with pytest.raises(ValueError, match="shape"):
        rfd(np.zeros((3, 4)), sensed, stance, feet=feet)
    with pytest.raises(ValueError, match="shape"):
        rfd(joints, sensed.ravel(), stance, feet=feet)  # the same bytes, another shape
    with pytest.raises(ValueError, match="finite"):
        rfd(joints, sensed, stance, feet=np.full((3, 3), np.nan))
    with pytest.raises(ValueError):
        rfd(joints, sensed, stance, feet=np.zeros((3, 2)))
    for spelling in ((0.0, 1.0, 2.0), (False, True, 2)):  # equal to the kept stance as a key, refused by the checks
        with pytest.raises(ValueError, match="leg must be an index"):
            rfd(joints, sensed, spelling, feet=feet)
    assert_same(_fields(rfd(joints, sensed, tuple([0, 1, 2]), feet=feet)), _fields(checked[3]))  # an equal int tuple


def test_seen_base_sides_and_foot_distances_in_any_float_spelling_take_the_kept_setup(strider_robot):
    """Base sides and foot distances given as a float64 array, a tuple or a list of floats key
    one kept setup each (the call then takes the fast path, results bit for bit the checked
    call's); spellings that would equal floats as keys but not pass the checks (complex, bool)
    and other types key none; feet and distances both given are refused after the distances'
    setup is kept; a stance that is not a tuple (a frozenset) works on every call."""
    from parloco_gen import _fk_block, _strider_fk

    feet, joints, sides, sensed, strider_joints = _table_3_4_fresh_setups(strider_robot)
    key = _fk_block.lengths_key
    assert key(None) is None and key(sides) == sides.tobytes()
    assert key(tuple(sides.tolist())) == tuple(sides.tolist()) == key(list(sides))  # list items np.float64
    for unkeyed in (tuple(complex(x) for x in sides), (True, True, True), (1, 2, 2), sides[:2], sides.astype(np.float32),
                    np.array([sides]), [[1.0, 2.0, 2.0]], "abc", 3.0):
        assert key(unkeyed) is _fk_block.UNKEYED, unkeyed

    reference = strider.forward_displacement(strider_joints, sensed, base_sides=sides)
    for spelling in (tuple(sides.tolist()), sides.tolist(), list(sides)):
        for _ in range(2):  # checked, then kept
            assert_same(_fields(strider.forward_displacement(strider_joints, sensed, base_sides=spelling)),
                        _fields(reference))
    assert {k[1] for k in _strider_fk._SETUPS} == {sides.tobytes(), tuple(sides.tolist())}
    with pytest.raises(ValueError, match="triangle"):  # a new bad spelling after the good ones are kept
        strider.forward_displacement(strider_joints, sensed, base_sides=(1.0, 1.0, 3.0))

    stance = (0, 1, 2)
    reference = strider_robot.forward_displacement(joints, sensed, stance, foot_distances=sides)
    for spelling in (sides, tuple(sides.tolist()), sides.tolist()):
        for _ in range(2):
            assert_same(_fields(strider_robot.forward_displacement(joints, sensed, stance, foot_distances=spelling)),
                        _fields(reference))
    assert {k[3] for k in strider_robot._pointers if type(k) is tuple and len(k) == 4} == \
        {sides.tobytes(), tuple(sides.tolist())}
    with pytest.raises(ValueError, match="not both"):
        strider_robot.forward_displacement(joints, sensed, stance, foot_distances=sides, feet=feet)
    with_feet = strider_robot.forward_displacement(joints, sensed, stance, feet=feet)
    for _ in range(3):
        assert_same(_fields(strider_robot.forward_displacement(joints, sensed, frozenset(stance), feet=feet)),
                    _fields(with_feet))


def test_fk_result_refuses_the_state_of_an_older_pickle_and_can_be_weakly_referenced():
    """An FKResult pickled before its fields were slots has a dict state: unpickling it names
    the cause instead of pairing the dict's keys with the fields; weak references work."""
    import weakref

    pose, feet = _table_pose_feet()
    sides = np.array([np.linalg.norm(feet[k] - feet[(k + 1) % 3]) for k in range(3)])
    result = strider.forward_displacement(strider.inverse_displacement(pose, feet), np.array(_TABLE_3_4_MASK),
                                          base_sides=sides)
    assert len(result.solutions) == 6
    assert weakref.ref(result)() is result
    assert_same(_fields(pickle.loads(pickle.dumps(result))), _fields(result))
    empty = strider.FKResult.__new__(strider.FKResult)
    with pytest.raises(TypeError, match="older parloco_gen"):
        empty.__setstate__({"case": "2-2-2", "status": Status.OK, "_out": np.zeros(3)})



def test_impass_fast_path_equals_the_checked_path_for_every_branch_count_and_keeps_every_refusal():
    from parloco_gen import impass

    fk_skew = impass.forward_kinematics(0.3, 12.0, 8.0, "skew")
    skew = {"h14": float(fk_skew.pose[0, 3]), "h24": float(fk_skew.pose[1, 3])}
    calls = [(skew, "skew", {"contact_distance": fk_skew.contact_distance}),
             ({"h24": skew["h24"], "h14": skew["h14"]}, "skew", {"contact_distance": fk_skew.contact_distance}),
             ({"h14": 5.336, "h24": 4.438}, "parallel", {"spoke_difference": 4.0}),
             ({"h34": 4.438, "h24": 5.0}, "parallel", {"spoke_difference": 4.0}),
             ({"h12": 0.3, "h22": 0.8}, "parallel", {"spoke_difference": 4.0}),
             ({"h14": 50.0, "h24": 4.0}, "parallel", {"spoke_difference": 4.0})]
    counts = set()
    for targets, contact, constant in calls:
        fast = impass.inverse_kinematics(targets, contact, **constant)
        checked = impass.inverse_kinematics(targets, contact, geometry=impass.Geometry(), **constant)
        counts.add(len(fast))
        assert type(fast) is list and len(fast) == len(checked)
        for k in reversed(range(len(fast))):  # the last branch's fields decoded first
            assert type(fast[k]) is impass.Solution
            assert (fast[k].flags, fast[k].d2) == (checked[k].flags, checked[k].d2)
        for got, expected in zip(fast, checked):
            assert_same(got, expected)
    assert {0, 4, 8} <= counts
    # every count the written-out builder takes: branch k holds (outputs, k)
    outputs = [None, 0, None, None]
    for n in range(impass._N + 1):
        made = impass._lazy_solutions(outputs, n)
        assert type(made) is list and [s._at for s in made] == [(outputs, k) for k in range(n)]
        assert all(type(s) is impass.Solution for s in made) and len({id(s) for s in made}) == n
    # what the fast path does not take gets the checked path's errors
    targets = {"h14": 5.336, "h24": 4.438}
    for bad, message in [({"targets": {"h14": 1.0, "h24": 2.0, "h34": 3.0}}, "exactly two"),
                         ({"targets": {"h14": 1.0}}, "exactly two"),
                         ({"targets": {"h14": 1.0, "hxx": 2.0}}, "unknown target"),
                         ({"targets": {"h14": math.nan, "h24": 2.0}}, "finite"),
                         ({"contact": ["skew"]}, "contact must be one of"),
                         ({"contact": "tilted"}, "contact must be one of"),
                         ({"contact_distance": 3.0}, "contact_distance applies to contact=.skew."),
                         ({"spoke_difference": math.inf}, "spoke_difference must be finite")]:
        arguments = {"targets": targets, "contact": "parallel", "spoke_difference": 4.0, **bad}
        with pytest.raises(ValueError, match=message):
            impass.inverse_kinematics(**arguments)


def test_batch_solution_arrays_are_views_of_a_fresh_nan_block_per_call():
    from parloco_gen import _fk_block

    m = _fk_block.MAX_SOLUTIONS
    for count in (0, 1, 3):
        arrays = _fk_block.batch_solution_arrays(count)
        shapes = [(count, m, 4, 4), (count, m, 3, 3), (count, m, 3, 3), (count, m)]
        assert [a.shape for a in arrays] == shapes
        assert all(a.dtype == np.float64 and a.flags.c_contiguous and a.flags.writeable for a in arrays)
        assert all(np.isnan(a).all() for a in arrays)
        if count:
            assert len({a.base.ctypes.data for a in arrays}) == 1  # one block
            again = _fk_block.batch_solution_arrays(count)
            assert not any(np.shares_memory(a, b) for a in arrays for b in again)
            assert not any(np.shares_memory(a, b) for k, a in enumerate(arrays) for b in arrays[k + 1:])
    pose = strider.body_pose(thesis.TABLE_3_1["roll"], thesis.TABLE_3_1["pitch"], thesis.TABLE_3_1["yaw"],
                             thesis.TABLE_3_1["position"])
    feet = np.array(thesis.TABLE_3_2)
    joints = strider.inverse_displacement(pose, feet)
    sides = np.array([np.linalg.norm(feet[i] - feet[(i + 1) % 3]) for i in range(3)])
    sensed = np.array(_TABLE_3_4_MASK)
    batch = strider.forward_displacement(np.stack([joints, joints]), sensed, base_sides=sides)
    single = strider.forward_displacement(joints, sensed, base_sides=sides)
    n = len(single.solutions)
    assert n > 0
    for k in range(2):
        assert int(batch.count[k]) == n
        np.testing.assert_array_equal(batch.poses[k, :n], np.array([s.pose for s in single.solutions]))
        assert np.isnan(batch.poses[k, n:]).all() and np.isnan(batch.residuals[k, n:]).all()
