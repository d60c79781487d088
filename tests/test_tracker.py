"""The fault-tolerant stance tracker (generated/parloco_tracker.c: Robot.tracker, strider.Tracker).

Truth: smooth body motions over fixed feet, every joint from the inverse displacement; the
tracker must follow the assembly mode the robot is in, with every sensing case, isolate faults
to the right reading, readmit it once healthy, continue across stance changes, and refuse bad
input with clear errors. The feet of its estimates are checked with Pinocchio where installed.
"""
from __future__ import annotations

import numpy as np
import pytest

from parloco_gen import Status, strider
from parloco_gen._core import ffi, lib
from parloco_gen._tracker import TrackerSettings, _strider_robot, feet_from_distances
from parloco_gen.example_robots import urdf_path
from parloco_gen.robot import Robot

CYCLES = 400


def _rotation(roll, pitch, yaw):
    return strider.body_pose(roll, pitch, yaw)[:3, :3]


def _motion(cycles, height, amplitude, seed):
    """Smooth body poses (T, 4, 4): a few sines in every degree of freedom at 1 kHz."""
    rng = np.random.default_rng(seed)
    t = np.arange(cycles) * 1e-3
    phases = rng.uniform(0, 2 * np.pi, 6)
    rates = rng.uniform(1.0, 4.0, 6)
    poses = np.repeat(np.eye(4)[None], cycles, axis=0)
    for k in range(cycles):
        s = np.sin(rates * t[k] + phases)  # not at rest at t = 0: away from the symmetric stance
        poses[k, :3, :3] = _rotation(*(0.05 * s[:3]))
        poses[k, :3, 3] = amplitude * s[3:] + [0.0, 0.0, height]
    return poses


def _robot_log(robot, stance_joints, cycles=CYCLES, seed=0):
    """(poses, joints (T, n, 3), world feet (n, 3)) of a robot whose feet stay where stance_joints put them."""
    base = np.eye(4)
    feet = robot.feet_from_joints(stance_joints, base)
    height = -float(feet[:, 2].mean())
    feet[:, 2] += height
    poses = _motion(cycles, height, 0.01, seed)
    joints = np.empty((cycles, robot.n_legs, 3))
    reference = stance_joints
    for k in range(cycles):
        joints[k] = robot.inverse_displacement(poses[k], feet, reference=reference)
        reference = joints[k]
    assert np.max(np.abs(np.diff(joints, axis=0))) < 0.05, "the truth itself jumps"
    return poses, joints, feet


@pytest.fixture(scope="module")
def go1():
    return Robot.from_urdf(urdf_path("go1"))


@pytest.fixture(scope="module")
def go1_log(go1):
    return _robot_log(go1, np.tile([0.0, 0.8, -1.6], (4, 1)))


@pytest.fixture(scope="module")
def strider_log():
    feet = strider.feet_from_joints(np.array([[0.0, 0.3, -1.0]] * 3), strider.body_pose(0, 0, 0, (0, 0, 1.2)))
    feet[:, 2] = 0.0
    poses = _motion(CYCLES, 1.1, 0.05, 3)
    joints, status = strider.inverse_displacement(poses, np.broadcast_to(feet, (CYCLES, 3, 3)))
    assert np.all(status == 0)
    return poses, joints, feet


def _errors(poses, truth):
    position = np.linalg.norm(poses[:, :3, 3] - truth[:, :3, 3], axis=1)
    relative = np.einsum("tji,tjk->tik", poses[:, :3, :3], truth[:, :3, :3])
    vee = np.stack([relative[:, 2, 1] - relative[:, 1, 2], relative[:, 0, 2] - relative[:, 2, 0],
                    relative[:, 1, 0] - relative[:, 0, 1]], axis=1)
    trace = np.einsum("tii->t", relative)
    return position, np.arctan2(np.linalg.norm(vee, axis=1) / 2.0, (trace - 1.0) / 2.0)


# ---- STriDER's legs as products of exponentials --------------------------------------------

def test_strider_leg_poe_reproduces_the_strider_feet():
    rng = np.random.default_rng(1)
    for _ in range(5):
        geometry = strider.Geometry(L0=tuple(rng.uniform(0.05, 0.2, 3)), L1=tuple(rng.uniform(0.0, 0.1, 3)),
                                    L2=tuple(rng.uniform(0.0, 0.2, 3)), L3=tuple(rng.uniform(0.3, 0.8, 3)),
                                    L4=tuple(rng.uniform(0.8, 1.5, 3)), theta1=tuple(rng.uniform(-0.3, 0.3, 3)))
        poe = np.empty(63)
        model = strider._model(geometry)
        for leg in range(3):
            lib.parloco_strider_leg_poe(model + lib.PARLOCO_STRIDER_LEG_MODEL_SIZE * leg,
                                        ffi.cast("double *", ffi.from_buffer(poe)) + 21 * leg)
        robot = _strider_robot(geometry)
        ours, theirs = poe.reshape(3, 7, 3), robot._poe.reshape(3, 7, 3)
        np.testing.assert_allclose(ours[:, :3], theirs[:, :3], atol=1e-14)   # the axes
        np.testing.assert_allclose(ours[:, 6], theirs[:, 6], atol=1e-14)     # the feet
        along = np.cross(ours[:, 3:6] - theirs[:, 3:6], ours[:, :3])         # points on the same lines
        np.testing.assert_allclose(along, 0.0, atol=1e-14)
        q = rng.uniform(-np.pi, np.pi, (3, 3))
        np.testing.assert_allclose(robot.feet_from_joints(q), strider.feet_from_joints(q, np.eye(4), geometry), atol=1e-13)


# ---- tracking without faults -----------------------------------------------------------------

def test_strider_follows_its_motion_with_every_reading(strider_log):
    poses, joints, feet = strider_log
    tracker = strider.Tracker(feet=feet)
    run = tracker.run(joints)
    position, angle = _errors(run.pose, poses)
    assert position.max() < 1e-9 and angle.max() < 1e-9
    assert np.all(run.status == Status.OK) and not run.branch_changed.any() and not run.fault_detected.any()
    assert set(run.case) == {"3-3-3"}
    np.testing.assert_allclose(run.joints, joints, atol=1e-9)


@pytest.mark.parametrize("mask, case", [
    ([[1, 1, 1], [1, 1, 1], [1, 1, 0]], "3-3-2"),
    ([[1, 1, 1], [1, 0, 1], [0, 1, 1]], "3-2-2"),
    ([[1, 1, 1], [0, 1, 1], [0, 0, 1]], "3-2-1"),
    ([[1, 1, 1], [1, 1, 1], [0, 0, 1]], "3-3-1"),
    ([[0, 1, 1], [1, 0, 1], [1, 1, 0]], "2-2-2"),
])
def test_strider_every_sensing_case_estimates_the_unsensed_joints(strider_log, mask, case):
    poses, joints, feet = strider_log
    ok = np.broadcast_to(np.array(mask, dtype=bool), joints.shape)
    readings = np.where(ok, joints, np.nan)  # what is not sensed is not read
    tracker = strider.Tracker(feet=feet, initial_pose=poses[0])
    run = tracker.run(readings, ok)
    position, angle = _errors(run.pose, poses)
    assert position.max() < 1e-8 and angle.max() < 1e-8, case
    # sensed joints as read; the unsensed ones put every foot where it stands (two leg branches
    # that reach one foot are one assembly mode: either may be reported, but always the same)
    np.testing.assert_allclose(np.where(ok, run.joints, 0.0), np.where(ok, joints, 0.0), atol=1e-9)
    robot = _strider_robot(strider.Geometry())
    for k in range(0, CYCLES, 37):
        np.testing.assert_allclose(robot.feet_from_joints(run.joints[k], run.pose[k]), feet, atol=1e-9)
    assert np.max(np.abs(np.diff(run.joints, axis=0))) < 0.05
    assert set(run.case) == {case} and not run.branch_changed.any()
    np.testing.assert_array_equal(run.excluded[0], ~np.array(mask, dtype=bool))
    assert np.all(run.status == Status.OK)


def test_strider_first_step_is_the_assembly_mode_nearest_the_initial_pose(strider_log):
    """2-2-2 has several assembly modes: each one the complete solve lists is tracked when the
    initial pose names it, and the default start is a stable one."""
    poses, joints, feet = strider_log
    sensed = np.array([[0, 1, 1], [1, 0, 1], [1, 1, 0]], dtype=bool)
    complete = _strider_robot(strider.Geometry()).forward_displacement(joints[0], sensed, (0, 1, 2), feet=feet)
    assert len(complete.poses) >= 2
    for mode in complete.poses:
        tracker = strider.Tracker(feet=feet, initial_pose=mode)
        estimate = tracker.step(joints[0], sensed)
        np.testing.assert_allclose(estimate.pose, mode, atol=1e-9)
    default = strider.Tracker(feet=feet).step(joints[0], sensed)
    stable = [s.pose for s in complete.solutions if s.stable]
    assert min(np.abs(default.pose - p).max() for p in stable) < 1e-9


def test_base_sides_give_poses_in_the_frame_of_the_feet(strider_log):
    poses, joints, feet = strider_log
    sides = [np.linalg.norm(feet[k] - feet[(k + 1) % 3]) for k in range(3)]
    in_frame = feet_from_distances(sides)
    np.testing.assert_allclose([np.linalg.norm(in_frame[k] - in_frame[(k + 1) % 3]) for k in range(3)], sides)
    estimate = strider.Tracker(base_sides=sides).step(joints[0])
    expected = strider.forward_displacement(joints[0], np.ones((3, 3), bool), base_sides=sides).solutions[0].pose
    np.testing.assert_allclose(estimate.pose, expected, atol=1e-9)


@pytest.mark.parametrize("stance", [(0, 1, 2, 3), (0, 1, 3), (3, 2, 0)])
def test_quadruped_follows_its_motion_on_three_or_four_feet(go1, go1_log, stance):
    poses, joints, feet = go1_log
    tracker = go1.tracker(stance, feet=feet[list(stance)])
    run = tracker.run(joints)
    position, angle = _errors(run.pose, poses)
    assert position.max() < 1e-9 and angle.max() < 1e-9
    assert np.all(run.status == Status.OK) and not run.branch_changed.any()
    assert set(run.case) == {"-".join(["3"] * len(stance))}
    assert run.used[:, [k for k in range(4) if k not in stance]].sum() == 0


def test_quadruped_missing_readings_estimated_and_checked_with_pinocchio(go1, go1_log):
    pin = pytest.importorskip("pinocchio")
    poses, joints, feet = go1_log
    ok = np.ones((4, 3), dtype=bool)
    ok[0, 1] = ok[2, 2] = ok[3, 0] = False
    tracker = go1.tracker((0, 1, 2, 3), feet=feet)
    run = tracker.run(np.where(ok, joints, np.nan), np.broadcast_to(ok, joints.shape))
    assert set(run.case) == {"2-3-2-2"}
    model = pin.buildModelFromUrdf(str(urdf_path("go1")), pin.JointModelFreeFlyer())
    data = model.createData()
    frames = [model.getFrameId(leg.name) for leg in go1.legs]
    for k in range(0, CYCLES, 97):
        q = np.zeros(model.nq)
        q[:3] = run.pose[k, :3, 3]
        q[3:7] = pin.Quaternion(run.pose[k, :3, :3]).coeffs()
        for leg in go1.legs:
            for j, name in enumerate(leg.joint_names):
                q[model.joints[model.getJointId(name)].idx_q] = run.joints[k, leg.index, j]
        pin.framesForwardKinematics(model, data, q)
        for leg in go1.legs:
            np.testing.assert_allclose(data.oMf[frames[leg.index]].translation, feet[leg.index], atol=1e-9)


def test_run_is_the_steps_in_one_loop(go1, go1_log):
    _, joints, feet = go1_log
    noisy = joints[:50] + np.random.default_rng(4).normal(0, 1e-4, joints[:50].shape)
    run = go1.tracker((0, 1, 2, 3), feet=feet).run(noisy)
    stepper = go1.tracker((0, 1, 2, 3), feet=feet)
    for k in range(50):
        e = stepper.step(noisy[k])
        np.testing.assert_array_equal(e.pose, run.pose[k])
        np.testing.assert_array_equal(e.joints, run.joints[k])
        assert e.case == run.case[k] and int(e.status) == run.status[k]


# ---- faults ----------------------------------------------------------------------------------

@pytest.mark.parametrize("leg", range(3))
@pytest.mark.parametrize("joint", range(3))
def test_strider_bias_isolated_to_its_reading(strider_log, leg, joint):
    poses, joints, feet = strider_log
    readings = joints.copy()
    readings[200:, leg, joint] += 0.05
    tracker = strider.Tracker(feet=feet)
    run = tracker.run(readings)
    assert not run.fault_detected[:200].any()
    assert run.fault_detected[200] and run.fault_verdict[200] == 1
    assert tracker.fault.status == "sensor" and (tracker.fault.leg, tracker.fault.joint) == (leg + 1, joint + 2)
    assert run.excluded[-1].sum() == 1 and run.excluded[-1, leg, joint]
    assert set(run.case[201:]) == {"-".join("2" if m == leg else "3" for m in range(3))}
    position, angle = _errors(run.pose, poses)
    assert position.max() < 1e-7 and angle.max() < 1e-7


@pytest.mark.parametrize("stance", [(0, 1, 2, 3), (1, 2, 3)])
def test_quadruped_bias_and_stuck_encoder_isolated(go1, go1_log, stance):
    poses, joints, feet = go1_log
    for leg in stance:
        for joint in range(3):
            readings = joints.copy()
            other = stance[0] if leg != stance[0] else stance[1]    # a second fault, in another leg
            readings[150:, leg, joint] += 0.05                         # a bias step
            if len(stance) == 4:
                readings[250:, other, 0] = readings[250, other, 0]     # then a stuck encoder
            tracker = go1.tracker(stance, feet=feet[list(stance)])
            run = tracker.run(readings)
            assert run.fault_detected[150], (leg, joint)
            isolated = np.flatnonzero(run.fault_verdict == 1)
            # four feet: isolated within 2 cycles; three: a hip and a knee of one leg explain the
            # misfit almost equally (their foot motions nearly agree), evidence takes longer
            assert isolated.size and isolated[0] <= (152 if len(stance) == 4 else 200), (leg, joint)
            assert run.excluded[isolated[0] + 1:, leg, joint].all() and run.excluded[isolated[0] + 1].sum() == 1
            position, angle = _errors(run.pose, poses)
            end = 250 if len(stance) == 4 else CYCLES
            assert position[isolated[0] + 1:end].max() < 1e-6 and angle[isolated[0] + 1:end].max() < 1e-6
            stuck_off = np.flatnonzero(np.abs(readings[:, other, 0] - joints[:, other, 0]) >= 0.05)
            stuck_off = stuck_off[stuck_off >= 250]
            caught = np.flatnonzero(run.excluded[:, other, 0])
            if len(stance) == 4:  # (three feet: a second fault leaves too little redundancy to isolate fast)
                assert caught.size and caught[0] >= 250, (leg, joint)
                assert not stuck_off.size or caught[0] <= stuck_off[0] + 2
                # until caught its error is within what the tolerance lets through; then none
                assert position[250:].max() < tracker.settings.fault_tolerance
                assert position[caught[0] + 1:].max() < 1e-6 and angle[caught[0] + 1:].max() < 1e-6


def test_a_reading_comes_back_after_agreeing_for_the_readmit_cycles(strider_log):
    poses, joints, feet = strider_log
    defaults = strider.Tracker(feet=feet).settings
    settings = TrackerSettings(**{**defaults.__dict__, "readmit_cycles": 40})
    readings = joints.copy()
    readings[100:150, 1, 1] += 0.1   # a bias for 50 cycles, then healthy again
    run = strider.Tracker(feet=feet, settings=settings).run(readings)
    assert run.excluded[100:150, 1, 1].all()
    back = np.flatnonzero(~run.excluded[150:, 1, 1])[0] + 150
    assert back == 150 + 40
    assert not run.excluded[back:].any() and set(run.case[back:]) == {"3-3-3"}


def test_second_fault_while_the_first_is_active(strider_log):
    poses, joints, feet = strider_log
    readings = joints.copy()
    readings[100:, 0, 2] += 0.08
    readings[200:, 2, 0] -= 0.06
    run = strider.Tracker(feet=feet).run(readings)
    assert run.excluded[-1, 0, 2] and run.excluded[-1, 2, 0] and run.excluded[-1].sum() == 2
    assert run.case[-1] == "2-3-2"
    position, angle = _errors(run.pose, poses)
    assert position.max() < 1e-7 and angle.max() < 1e-7


def test_noise_gives_no_false_alarm(go1, go1_log):
    poses, joints, feet = go1_log
    rng = np.random.default_rng(9)
    for stance in [(0, 1, 2, 3), (0, 1, 2)]:
        tracker = go1.tracker(stance, feet=feet[list(stance)])
        for _ in range(5):
            noisy = joints + rng.normal(0.0, 1e-4, joints.shape)
            run = tracker.run(noisy)
            assert not run.fault_detected.any() and not run.excluded.any()
            # every joint sensed: the estimate is the least-squares pose of the feet (Horn), to
            # what one Gauss-Newton step from the velocity prediction leaves (< 2e-6 of the scale)
            fit = go1.least_squares_pose(noisy, stance, feet[list(stance)])
            position, angle = _errors(run.pose, fit.pose)
            assert position.max() < 2e-6 * 0.4 and angle.max() < 2e-6


# ---- stance changes --------------------------------------------------------------------------

def test_a_foot_lifts_and_touches_down_again(go1, go1_log):
    poses, joints, feet = go1_log
    stance = np.ones((CYCLES, 4), dtype=bool)
    stance[100:200, 2] = False  # the foot lifts (its joints still read: here, still the truth)
    tracker = go1.tracker((0, 1, 2, 3), feet=feet)
    run = tracker.run(joints, stance_log=stance)
    position, angle = _errors(run.pose, poses)
    assert position.max() < 1e-9 and angle.max() < 1e-9
    # the foot that touches down is placed by the others' estimate and joins the fit a cycle later
    assert set(run.case[100:200]) == {"3-3-3"} and run.case[200] == "3-3-0-3" and set(run.case[201:]) == {"3-3-3-3"}
    tracker.set_stance((0, 1, 3))
    estimate = tracker.step(joints[-1])
    assert estimate.case == "3-3-3" and estimate.stance == (0, 1, 3)


# ---- the condition number ------------------------------------------------------------------

def test_condition_estimates_the_scaled_loop_jacobian(go1, go1_log):
    _, joints, feet = go1_log
    ok = np.ones((4, 3), dtype=bool)
    ok[1, 2] = False
    tracker = go1.tracker((0, 1, 2), feet=feet[:3])
    estimate = tracker.step(joints[0], ok)
    # the scaled Jacobian of the loop equations by central differences
    scale = float(np.mean([np.linalg.norm(leg.description.foot) for leg in go1.legs]))

    def residual(x):
        from parloco_gen.strider import body_pose
        pose = estimate.pose.copy()
        pose[:3, :3] = body_pose(*x[:3])[:3, :3] @ pose[:3, :3]
        pose[:3, 3] += x[3:6] * scale
        q = estimate.joints.copy()
        q[1, 2] += x[6]
        world = go1.feet_from_joints(q, pose)[:3]
        return (world - feet[:3]).ravel() / scale

    h = 1e-6
    jac = np.array([(residual(np.eye(7)[k] * h) - residual(-np.eye(7)[k] * h)) / (2 * h) for k in range(7)]).T
    exact = np.linalg.cond(jac)
    assert exact / 3 < estimate.condition < exact * 3


def test_singular_sensing_case_says_so_and_names_the_variety():
    """STriDER level and centred over its feet, one joint unsensed per leg (2-2-2): the
    symmetric stance is a singularity of that sensing case (the complete solve's roots meet)."""
    feet = strider.feet_from_joints(np.array([[0.0, 0.3, -1.0]] * 3), strider.body_pose(0, 0, 0, (0, 0, 1.2)))
    feet[:, 2] = 0.0
    pose = np.eye(4)
    pose[2, 3] = 1.1
    joints = strider.inverse_displacement(pose, feet)
    sensed = np.array([[0, 1, 1], [1, 0, 1], [1, 1, 0]], dtype=bool)
    estimate = strider.Tracker(feet=feet, initial_pose=pose).step(np.where(sensed, joints, 0.0), sensed)
    assert estimate.status == Status.SINGULAR and estimate.condition > 1e4
    # a double root with an infinite condition: readings one ulp apart move the pose by up to
    # 6e-4 (measured over 1000 one-ulp perturbations of these joints; 35 % beyond 1e-6), so the
    # pose is checked to what the readings determine, not to sqrt(eps)
    np.testing.assert_allclose(estimate.pose, pose, atol=2e-3)
    report = estimate.singularity
    assert report is not None and report.rank < 6 and report.variety is not None
    regular = strider.Tracker(feet=feet, initial_pose=pose).step(joints)  # 3-3-3 there: regular
    assert regular.status == Status.OK and regular.singularity is None


# ---- bad input -------------------------------------------------------------------------------

def test_bad_input_is_refused_clearly(go1, go1_log):
    _, joints, feet = go1_log
    with pytest.raises(ValueError, match="three or more"):
        go1.tracker((0, 1), feet=feet[:2])
    with pytest.raises(ValueError, match="distinct"):
        go1.tracker((0, 1, 1), feet=feet[:3])
    with pytest.raises(ValueError, match="first stance needs its feet"):
        go1.tracker((0, 1, 2))
    with pytest.raises(ValueError, match="collinear"):
        go1.tracker((0, 1, 2), feet=np.array([[0, 0, 0], [1, 0, 0], [2, 0, 0.0]]))
    with pytest.raises(ValueError, match="three legs"):
        go1.tracker((0, 1, 2, 3), foot_distances=(1, 1, 1))
    with pytest.raises(ValueError, match="shape"):
        go1.tracker((0, 1, 2), feet=feet[:2])
    tracker = go1.tracker((0, 1, 2, 3), feet=feet)
    with pytest.raises(ValueError, match="shape"):
        tracker.step(joints[0][:3])
    with pytest.raises(ValueError, match="sensor_ok"):
        tracker.step(joints[0], np.ones((3, 3), bool))
    with pytest.raises(ValueError, match="joints_log"):
        tracker.run(joints[0])
    bad = TrackerSettings(*([-1.0] + list(tracker.settings.__dict__.values())[1:]))
    with pytest.raises(ValueError, match="settings"):
        go1.tracker((0, 1, 2, 3), feet=feet, settings=bad)
    with pytest.raises(ValueError, match="initial_pose"):
        go1.tracker((0, 1, 2, 3), feet=feet, initial_pose=np.eye(3))
    with pytest.raises(ValueError, match="base_sides or as feet"):
        strider.Tracker()
    # a NaN reading is a dropped reading, reported, never a NaN pose
    readings = joints[0].copy()
    readings[2, 1] = np.nan
    estimate = tracker.step(readings)
    assert estimate.excluded[2, 1] and np.all(np.isfinite(estimate.pose)) and estimate.case == "3-3-2-3"


def test_c_entry_points_refuse_null_and_bad_values():
    state = ffi.new("parloco_tracker_state *")
    estimate = ffi.new("parloco_tracker_estimate *")
    poe = np.ascontiguousarray(_strider_robot(strider.Geometry())._poe)
    p = ffi.cast("double *", ffi.from_buffer(poe))
    assert lib.parloco_tracker_init(ffi.NULL, 3, p, ffi.NULL, ffi.NULL, ffi.NULL) == Status.BAD_INPUT
    assert lib.parloco_tracker_init(state, 2, p, ffi.NULL, ffi.NULL, ffi.NULL) == Status.BAD_INPUT
    assert lib.parloco_tracker_init(state, 9, p, ffi.NULL, ffi.NULL, ffi.NULL) == Status.BAD_INPUT
    poe_nan = poe.copy()
    poe_nan[4] = np.nan
    assert lib.parloco_tracker_init(state, 3, ffi.cast("double *", ffi.from_buffer(poe_nan)), ffi.NULL, ffi.NULL,
                                    ffi.NULL) == Status.BAD_INPUT
    assert lib.parloco_strider_tracker_init(state, ffi.new("double[34]"), ffi.NULL, ffi.NULL, ffi.NULL) \
        == Status.BAD_INPUT
    assert lib.parloco_tracker_init(state, 3, p, ffi.NULL, ffi.NULL, ffi.NULL) == Status.OK
    q = ffi.new("double[9]")
    assert lib.parloco_tracker_step(ffi.NULL, q, ffi.NULL, ffi.NULL, ffi.NULL, estimate) == Status.BAD_INPUT
    assert lib.parloco_tracker_step(state, q, ffi.NULL, ffi.NULL, ffi.NULL, estimate) == Status.BAD_INPUT  # no stance yet
    assert lib.parloco_tracker_step(state, ffi.NULL, ffi.NULL, ffi.NULL, ffi.NULL, estimate) == Status.BAD_INPUT
    stance = ffi.new("int[3]", [1, 1, 1])
    feet = ffi.new("double[9]", [1.0, 0, 0, -0.5, 0.8, 0, -0.5, -0.8, float("nan")])
    assert lib.parloco_tracker_step(state, q, ffi.NULL, stance, feet, estimate) == Status.BAD_INPUT
    assert np.isnan(estimate.pose[0]) and state.initialized == 0


def _step_bound():
    """The documented most work of one step, as the C macros state it (and their formula)."""
    candidates = lib.PARLOCO_TRACKER_ISOLATION_READINGS + lib.PARLOCO_TRACKER_ISOLATION_LEGS
    assert lib.PARLOCO_TRACKER_MAX_STEP_NEWTON_ITERATIONS == 2 * (lib.PARLOCO_TRACKER_NEWTON_STEPS + 1) \
        + candidates * (lib.PARLOCO_TRACKER_ISOLATION_STEPS + 1)
    assert lib.PARLOCO_TRACKER_MAX_STEP_FITS == 2 + candidates
    assert lib.PARLOCO_TRACKER_MAX_STEP_LOOP_EVALUATIONS == candidates + 1
    return {"fits": lib.PARLOCO_TRACKER_MAX_STEP_FITS,
            "newton_iterations": lib.PARLOCO_TRACKER_MAX_STEP_NEWTON_ITERATIONS,
            "loop_evaluations": lib.PARLOCO_TRACKER_MAX_STEP_LOOP_EVALUATIONS,
            "candidates": candidates, "complete_solves": lib.PARLOCO_TRACKER_MAX_STEP_COMPLETE_SOLVES}


def test_work_per_step_stays_within_its_documented_bound(go1, go1_log):
    """Isolation fits only the candidates the linearised pre-screen ranks best: with four feet
    (12 readings and 4 legs to free) a single bias is still isolated to its reading, two biases
    on one leg to that leg, and no step does more work than the macros state."""
    poses, joints, feet = go1_log
    bound = _step_bound()
    for faults, verdict in [([(2, 1, 0.05)], 1), ([(1, 1, 0.05), (1, 2, -0.06)], 2)]:
        readings = joints.copy()
        for leg, joint, bias in faults:
            readings[150:, leg, joint] += bias
        tracker = go1.tracker((0, 1, 2, 3), feet=feet)
        most = dict.fromkeys(bound, 0)
        verdicts = []
        for k in range(CYCLES):
            estimate = tracker.step(readings[k])
            for name in bound:
                most[name] = max(most[name], getattr(estimate.work, name))
            if estimate.fault_detected:
                verdicts.append(tracker.fault.status)
            assert estimate.work.complete_solves == (1 if estimate.complete_solve else 0)
        assert all(most[name] <= bound[name] for name in bound), (most, bound)
        # the cap is what bounded it: all 12 readings (and 4 legs) would otherwise have been fitted
        assert most["candidates"] == (lib.PARLOCO_TRACKER_ISOLATION_READINGS if verdict == 1 else bound["candidates"])
        assert verdicts and verdicts[-1] == ("sensor" if verdict == 1 else "leg"), verdicts
        # in the end only the faulty readings are excluded (a leg verdict's healthy hip is taken
        # back after readmit_cycles of agreement)
        expected = np.zeros((4, 3), bool)
        for leg, joint, _ in faults:
            expected[leg, joint] = True
        assert np.array_equal(estimate.excluded, expected), estimate.excluded
        position, angle = _errors(np.array([estimate.pose]), poses[-1:])
        assert position.max() < 1e-6 and angle.max() < 1e-6
