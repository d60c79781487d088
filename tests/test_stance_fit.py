"""Four or more legs in stance (issue 13, section 2): the least-squares body pose and fault detection.

The robots are the quadrupeds of example-robot-data, the hexapod (robots/) and the general-3R
robot (tests/robots/). World feet come from Pinocchio's forward kinematics (the oracle, no parloco
code) moved by a random body pose; the C fit is compared with a numpy SVD (Kabsch) fit, never
with itself; the one-joint re-solve with a dense scan of the angle.
"""
from __future__ import annotations

import itertools
import math
import sys
from pathlib import Path

import numpy as np
import pytest

from parloco_gen import Status
from parloco_gen._arrays import double_ptr
from parloco_gen._core import ffi, lib
from parloco_gen.robot import Robot

sys.path.insert(0, str(Path(__file__).resolve().parent / "robots"))
import erd  # noqa: E402

LOCAL = {"hexapod": Path(__file__).resolve().parents[1] / "robots" / "hexapod.urdf",
         "general3r": Path(__file__).resolve().parent / "robots" / "general3r.urdf"}
QUADRUPEDS = list(erd.URDFS)
FAULT = 0.05  # rad, the injected sensor fault


@pytest.fixture(scope="module")
def pin():
    return erd.import_oracle("pinocchio")


_ROBOTS: dict = {}


def robot_and_model(name, pin):
    if name not in _ROBOTS:
        path = LOCAL[name] if name in LOCAL else erd.urdf_path(name)
        model = pin.buildModelFromUrdf(str(path))
        _ROBOTS[name] = Robot.from_urdf(path), model, model.createData()
    return _ROBOTS[name]


def random_joints(robot, rng):
    joints = rng.uniform(-math.pi, math.pi, (robot.n_legs, 3))
    for leg in robot.legs:
        if leg.limits is not None:
            joints[leg.index] = rng.uniform(np.maximum(leg.limits[:, 0], -math.pi),
                                            np.minimum(leg.limits[:, 1], math.pi))
    return joints


def random_pose(rng):
    q = rng.normal(size=4)
    w, x, y, z = q / np.linalg.norm(q)
    pose = np.eye(4)
    pose[:3, :3] = [[1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
                    [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
                    [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)]]
    pose[:3, 3] = rng.uniform(-2.0, 2.0, 3)
    return pose


def pinocchio_world_feet(pin, robot, model, data, joints, pose, stance):
    """The stance feet in the world: Pinocchio's feet in the base frame, moved by ``pose``."""
    pin.framesForwardKinematics(model, data, erd.pin_configuration(pin, model, robot.legs, joints))
    base = np.array([data.oMf[model.getFrameId(robot.legs[i].name, pin.BODY)].translation for i in stance])
    return base @ pose[:3, :3].T + pose[:3, 3]


def kabsch(body, world):
    """The numpy fit a user would write: SVD of the cross-covariance, reflection removed."""
    b_mean, w_mean = body.mean(axis=0), world.mean(axis=0)
    u, _, vt = np.linalg.svd((body - b_mean).T @ (world - w_mean))
    d = np.diag([1.0, 1.0, np.sign(np.linalg.det(vt.T @ u.T))])
    pose = np.eye(4)
    pose[:3, :3] = vt.T @ d @ u.T
    pose[:3, 3] = w_mean - pose[:3, :3] @ b_mean
    return pose


def stances(robot):
    """Every 4-leg stance of a quadruped; some 4-, 5- and 6-leg ones of the hexapod; the
    general-3R robot's three legs."""
    if robot.n_legs == 6:
        return [(0, 1, 2, 3), (0, 2, 3, 5), (1, 2, 4, 5), (0, 1, 2, 3, 4), (0, 2, 3, 4, 5),
                (0, 1, 2, 3, 4, 5)]
    return [tuple(range(robot.n_legs))]


# ---- least squares ------------------------------------------------------------------------

@pytest.mark.parametrize("name", QUADRUPEDS + list(LOCAL))
def test_least_squares_recovers_the_pose_without_noise(name, pin):
    robot, model, data = robot_and_model(name, pin)
    rng = np.random.default_rng(sum(map(ord, name)))
    worst_pose = worst_residual = 0.0
    for _ in range(10):
        joints, pose = random_joints(robot, rng), random_pose(rng)
        for stance in stances(robot):
            feet = pinocchio_world_feet(pin, robot, model, data, joints, pose, stance)
            fit = robot.least_squares_pose(joints, stance, feet)
            assert fit.status == Status.OK and fit.stance == stance
            assert fit.pose.shape == (4, 4) and fit.leg_residuals.shape == (len(stance),)
            assert fit.residual == np.max(fit.leg_residuals)
            worst_pose = max(worst_pose, np.max(np.abs(fit.pose - pose)))
            worst_residual = max(worst_residual, fit.residual)
    assert worst_pose <= 1e-12, (name, worst_pose)
    assert worst_residual <= 1e-12, (name, worst_residual)


@pytest.mark.parametrize("name", ["go1", "anymal_c", "solo12", "hexapod"])
def test_with_noise_the_fit_is_kabsch_and_its_residuals_are_the_noise(name, pin):
    robot, model, data = robot_and_model(name, pin)
    rng = np.random.default_rng(7 + sum(map(ord, name)))
    sigma = 1e-4
    for _ in range(20):
        joints, pose = random_joints(robot, rng), random_pose(rng)
        stance = stances(robot)[-1]
        feet = pinocchio_world_feet(pin, robot, model, data, joints, pose, stance)
        noisy = feet + rng.normal(scale=sigma, size=feet.shape)
        fit = robot.least_squares_pose(joints, stance, noisy)
        body = robot.feet_from_joints(joints)[list(stance)]
        reference = kabsch(body, noisy)
        assert np.max(np.abs(fit.pose - reference)) <= 1e-10
        theirs = np.linalg.norm(body @ reference[:3, :3].T + reference[:3, 3] - noisy, axis=1)
        assert np.max(np.abs(fit.leg_residuals - theirs)) <= 1e-12
        # the residuals are the noise (a few sigma), and the pose error is what that noise allows
        assert 0 < fit.residual <= 6 * sigma
        assert np.max(np.abs(fit.pose[:3, 3] - pose[:3, 3])) <= 10 * sigma
        spread = np.sqrt(np.mean(np.sum((body - body.mean(axis=0)) ** 2, axis=1)))
        assert np.max(np.abs(fit.pose[:3, :3] - pose[:3, :3])) <= 10 * sigma / spread


def test_the_c_fit_of_random_point_sets_is_kabsch():
    rng = np.random.default_rng(3)
    for n in range(3, lib.PARLOCO_STANCE_MAX_LEGS + 1):
        for _ in range(200):
            body = rng.normal(scale=0.4, size=(n, 3))
            world = body @ random_pose(rng)[:3, :3].T + rng.normal(size=3) + rng.normal(scale=0.01, size=(n, 3))
            pose, residuals = np.empty(16), np.empty(n)
            status = lib.parloco_stance_fit_points(n, double_ptr(body), double_ptr(world), double_ptr(pose),
                                                   double_ptr(residuals))
            assert status == Status.OK
            reference = kabsch(body, world)
            assert np.max(np.abs(pose.reshape(4, 4) - reference)) <= 1e-10, n
            rotation = pose.reshape(4, 4)[:3, :3]
            assert np.max(np.abs(rotation.T @ rotation - np.eye(3))) <= 1e-14
            assert abs(np.linalg.det(rotation) - 1.0) <= 1e-14


def test_thin_but_determined_feet_are_fitted_as_well_as_kabsch():
    # feet within 1 cm of a 1 m line: determined (sigma_2 / sigma_1 ~ 1e-4), ill-conditioned
    rng = np.random.default_rng(8)
    worst = worst_kabsch = 0.0
    for _ in range(300):
        n = int(rng.integers(3, 9))
        body = np.outer(rng.uniform(-0.5, 0.5, n), rng.normal(size=3)) + rng.normal(scale=1e-2, size=(n, 3))
        truth = random_pose(rng)
        world = body @ truth[:3, :3].T + truth[:3, 3]
        pose, residuals = np.empty(16), np.empty(n)
        status = lib.parloco_stance_fit_points(n, double_ptr(np.ascontiguousarray(body)), double_ptr(world),
                                               double_ptr(pose), double_ptr(residuals))
        assert status == Status.OK
        worst = max(worst, np.max(np.abs(pose.reshape(4, 4) - truth)))
        worst_kabsch = max(worst_kabsch, np.max(np.abs(kabsch(body, world) - truth)))
    assert worst <= max(1e-11, 10 * worst_kabsch), (worst, worst_kabsch)
    # within 1e-5 of the spread of a line: the gap is 1e-10 of the scale, SINGULAR
    body = np.outer(np.linspace(-0.5, 0.5, 5), [0.6, 0.8, 0.0]) + rng.normal(scale=1e-5, size=(5, 3))
    world = body @ truth[:3, :3].T
    assert lib.parloco_stance_fit_points(5, double_ptr(np.ascontiguousarray(body)), double_ptr(world),
                                         double_ptr(pose), double_ptr(residuals)) == Status.SINGULAR


def test_batched_fit_equals_the_single_calls_and_flags_bad_items(pin):
    robot, model, data = robot_and_model("go1", pin)
    rng = np.random.default_rng(11)
    stance = (0, 1, 2, 3)
    joints = np.array([random_joints(robot, rng) for _ in range(16)])
    poses = np.array([random_pose(rng) for _ in range(16)])
    feet = np.array([robot.feet_from_joints(j, p) for j, p in zip(joints, poses)])
    feet[5, 2] = feet[5, 0] + [0.0, 0.0, 0.0]  # two coincident ...
    feet[5, 1] = feet[5, 0] + [1.0, 0.0, 0.0]
    feet[5, 3] = feet[5, 0] + [3.0, 0.0, 0.0]  # ... and all four on one line: SINGULAR
    joints[9, 1, 2] = np.nan  # BAD_INPUT
    batch = robot.least_squares_pose(joints, stance, feet)
    assert batch.pose.shape == (16, 4, 4) and batch.leg_residuals.shape == (16, 4)
    assert batch.status[5] == Status.SINGULAR and batch.status[9] == Status.BAD_INPUT
    assert np.all(np.isnan(batch.pose[[5, 9]])) and np.all(np.isnan(batch.residual[[5, 9]]))
    for k in set(range(16)) - {5, 9}:
        single = robot.least_squares_pose(joints[k], stance, feet[k])
        assert batch.status[k] == Status.OK
        assert np.array_equal(batch.pose[k], single.pose)
        assert np.array_equal(batch.leg_residuals[k], single.leg_residuals)
        assert np.max(np.abs(single.pose - poses[k])) <= 1e-12
    shared = robot.least_squares_pose(joints[:3], stance, feet[0])  # one set of feet for every item
    assert shared.status[0] == Status.OK and np.array_equal(shared.pose[0], batch.pose[0])


def test_stance_by_foot_names_and_ignored_rows(pin):
    robot, model, data = robot_and_model("hexapod", pin)
    rng = np.random.default_rng(5)
    joints, pose = random_joints(robot, rng), random_pose(rng)
    stance = (5, 0, 3, 2)  # any order: feet follow it
    feet = robot.feet_from_joints(joints, pose)[list(stance)]
    joints[1] = np.nan  # a swing leg's row is not read
    fit = robot.least_squares_pose(joints, [robot.legs[i].name for i in stance], feet)
    assert fit.stance == stance and np.max(np.abs(fit.pose - pose)) <= 1e-12


def test_the_single_call_fast_path_takes_only_int_stances_and_equals_the_general_path(pin):
    """A stance seen once is kept by its int tuple: a float or bool spelling that compares
    equal to it must still be refused, and a list or foot names give the same fit."""
    robot, _, _ = robot_and_model("hexapod", pin)
    rng = np.random.default_rng(6)
    joints, pose = random_joints(robot, rng), random_pose(rng)
    stance = (4, 1, 2)
    feet = robot.feet_from_joints(joints, pose)[list(stance)]
    fast = robot.least_squares_pose(joints, stance, feet)
    for spelling in ([4, 1, 2], tuple(robot.legs[i].name for i in stance), tuple(np.array(stance))):
        other = robot.least_squares_pose(joints, spelling, feet)
        assert other.stance == fast.stance == stance
        assert np.array_equal(other.pose, fast.pose) and np.array_equal(other.leg_residuals, fast.leg_residuals)
        assert other.residual == fast.residual == max(fast.leg_residuals.tolist())
    for bad in [(4.0, 1, 2), (4, True, 2), (4, 1, 1), (4, 1, 99)]:
        with pytest.raises(ValueError):
            robot.least_squares_pose(joints, bad, feet)
        with pytest.raises(ValueError):
            robot.jacobians(joints, bad[:3])


# ---- fault detection -------------------------------------------------------------------

@pytest.mark.parametrize("name", QUADRUPEDS + ["hexapod"])
def test_a_single_sensor_fault_is_isolated_to_its_leg_and_joint(name, pin):
    robot, model, data = robot_and_model(name, pin)
    rng = np.random.default_rng(100 + sum(map(ord, name)))
    stance_sets = [tuple(range(4))] if robot.n_legs == 4 else [(0, 1, 3, 4), (0, 1, 2, 3, 4, 5)]
    for _ in range(3):
        joints, pose = random_joints(robot, rng), random_pose(rng)
        for stance in stance_sets:
            feet = pinocchio_world_feet(pin, robot, model, data, joints, pose, stance)
            clean = robot.detect_sensor_faults(joints, stance, feet)
            assert clean.status == "ok" and clean.leg is None and clean.joint is None, clean.evidence
            assert np.max(np.abs(clean.pose - pose)) <= 1e-12
            for leg, joint in itertools.product(stance, range(3)):
                faulty = joints.copy()
                faulty[leg, joint] += FAULT * rng.choice((-1.0, 1.0))
                report = robot.detect_sensor_faults(faulty, stance, feet)
                assert (report.status, report.leg, report.joint) == ("sensor", leg, joint), \
                    (name, stance, leg, joint, report.status, report.evidence)
                assert report.joint_name == robot.legs[leg].joint_names[joint]
                assert report.leg_name == robot.legs[leg].name
                assert np.max(np.abs(report.pose - pose)) <= 1e-9
                assert abs(report.joints[leg, joint] - joints[leg, joint]) <= 1e-9
                assert report.residual <= 1e-9
                assert set(report.leave_one_out) == set(stance) and set(report.joint_refits) == {0, 1, 2}


@pytest.mark.parametrize("name", ["go1", "anymal_c", "hyq", "hexapod"])
def test_faults_on_two_legs_are_multiple_legs_and_two_joints_of_one_leg_are_leg(name, pin):
    robot, model, data = robot_and_model(name, pin)
    rng = np.random.default_rng(200 + sum(map(ord, name)))
    stance = (0, 1, 2, 3)
    for _ in range(4):
        joints, pose = random_joints(robot, rng), random_pose(rng)
        feet = pinocchio_world_feet(pin, robot, model, data, joints, pose, stance)
        first, second = rng.choice(stance, 2, replace=False)
        faulty = joints.copy()
        faulty[first, rng.integers(3)] += FAULT
        faulty[second, rng.integers(3)] -= FAULT
        report = robot.detect_sensor_faults(faulty, stance, feet)
        assert report.status == "multiple_legs" and report.leg is None, report.evidence
        assert np.all(np.isnan(report.pose))
        faulty = joints.copy()
        faulty[first, 1] += FAULT
        faulty[first, 2] += FAULT
        report = robot.detect_sensor_faults(faulty, stance, feet)
        assert (report.status, report.leg, report.joint) == ("leg", first, None), report.evidence
        assert np.max(np.abs(report.pose - pose)) <= 1e-12  # the other three legs' pose


def test_fault_evidence_is_consistent(pin):
    robot, model, data = robot_and_model("go1", pin)
    rng = np.random.default_rng(9)
    joints, pose = random_joints(robot, rng), random_pose(rng)
    stance = (0, 1, 2, 3)
    feet = robot.feet_from_joints(joints, pose)
    faulty = joints.copy()
    faulty[2, 0] += FAULT
    report = robot.detect_sensor_faults(faulty, stance, feet)
    fit = robot.least_squares_pose(faulty, stance, feet)
    assert report.leg_residuals == dict(zip(stance, fit.leg_residuals.tolist()))
    # Step 1: only the distances from the faulty foot change
    assert all(abs(error) <= 1e-12 for pair, error in report.side_errors.items() if 2 not in pair)
    assert max(abs(error) for pair, error in report.side_errors.items() if 2 in pair) > 1e-6
    for out, legout in report.leave_one_out.items():
        assert (legout.residual <= 1e-12) == (out == 2)
    assert report.joint_refits[0][1] <= 1e-12 < min(report.joint_refits[1][1], report.joint_refits[2][1])
    assert "leg 2" in report.evidence and robot.legs[2].joint_names[0] in report.evidence


def test_foot_distances_need_three_legs_and_feet_are_required(pin):
    robot, _, _ = robot_and_model("go1", pin)
    joints = np.zeros((4, 3))
    feet = robot.feet_from_joints(joints)
    with pytest.raises(ValueError, match="world"):
        robot.detect_sensor_faults(joints, (0, 1, 2, 3), foot_distances=(0.3, 0.4, 0.5))
    with pytest.raises(ValueError, match="feet"):
        robot.detect_sensor_faults(joints, (0, 1, 2, 3))
    with pytest.raises(ValueError, match="required"):
        robot.detect_sensor_faults(joints, (0, 1, 2))
    with pytest.raises(ValueError, match="not both"):
        robot.detect_sensor_faults(joints, (0, 1, 2), feet[:3], foot_distances=(0.3, 0.4, 0.5))
    with pytest.raises(ValueError, match="tol"):
        robot.detect_sensor_faults(joints, (0, 1, 2, 3), feet, tol=-1.0)


@pytest.mark.parametrize("name", ["go1", "anymal_c", "hexapod", "general3r"])
def test_three_leg_stance_faults_are_isolated_as_sec_2_4(name, pin):
    """Sec. 2.4.1 on any robot's three-leg stance: a 0.05 rad fault on each leg and joint is
    found (Step 1: the two foot distances at its foot; Step 2: the 3-3-1 sets), from the feet
    or from their distances, and the pose re-estimated without it is the true one."""
    robot, _, _ = robot_and_model(name, pin)
    rng = np.random.default_rng(sum(map(ord, name)) + 3)
    stance = (0, 1, 2)
    found = tried = 0
    for trial in range(3):
        joints = random_joints(robot, rng)
        pose = random_pose(rng)
        world = robot.feet_from_joints(joints, pose)[list(stance)]
        distances = [np.linalg.norm(world[k] - world[(k + 1) % 3]) for k in range(3)]
        clean = robot.detect_sensor_faults(joints, stance, world)
        assert clean.status == "ok" and np.max(np.abs(clean.pose - pose)) <= 1e-9
        for m, joint in itertools.product(range(3), range(3)):
            faulty = joints.copy()
            faulty[stance[m], joint] += 0.05
            where = {"feet": world} if trial % 2 == 0 else {"foot_distances": distances}
            report = robot.detect_sensor_faults(faulty, stance, **where)
            tried += 1
            if report.status == "sensor" and report.leg == stance[m] and report.joint == joint:
                found += 1
                if "feet" in where:
                    assert np.max(np.abs(report.pose - pose)) <= 1e-9
                assert np.max(np.abs(np.angle(np.exp(1j * (report.joints - joints))))) <= 1e-9
            else:  # the thesis's method can only mark the leg when the fault moves the foot
                assert report.status == "leg" and report.leg == stance[m], (m, joint, report.evidence)
    assert found >= tried - 2, (name, found, tried)
    two = joints.copy()
    two[0, 1] += 0.05
    two[2, 2] -= 0.05
    assert robot.detect_sensor_faults(two, stance, world).status == "multiple_legs"


# ---- bad input ---------------------------------------------------------------------------

def test_bad_input_gives_clear_errors(pin):
    robot, _, _ = robot_and_model("go1", pin)
    joints = random_joints(robot, np.random.default_rng(1))
    feet = robot.feet_from_joints(joints)
    cases = [
        (dict(joints=np.full((4, 3), np.nan)), "NaN"),
        (dict(feet=np.where(np.eye(4, 3) > 0, np.nan, feet)), "NaN"),
        (dict(joints=np.zeros((3, 3))), "shape"),
        (dict(joints=np.zeros((2, 5, 4, 3))), "shape"),
        (dict(feet=feet[:3]), "shape"),
        (dict(stance=(0, 1, 1, 2)), "more than once"),
        (dict(stance=(0, 1), feet=feet[:2]), "3 to 8 legs"),
        (dict(stance=(0, 1, 7)), "leg must be"),
        (dict(stance=3), "sequence"),
        (dict(joints="zeros"), "numeric"),
        (dict(feet=np.array([[0.0, 0, 0], [1, 1, 1], [2, 2, 2], [3, 3, 3]])), "collinear"),
        (dict(feet=np.zeros((4, 3))), "collinear or coincident"),
    ]
    for change, message in cases:
        arguments = {**dict(joints=joints, stance=(0, 1, 2, 3), feet=feet), **change}
        with pytest.raises(ValueError, match=message):
            robot.least_squares_pose(**arguments)
        with pytest.raises(ValueError):
            robot.detect_sensor_faults(**arguments)


def test_c_entry_points_report_a_status_and_nan_for_bad_input():
    pose, residuals = np.empty(16), np.empty(8)
    points = np.random.default_rng(2).normal(size=(8, 3))
    null = ffi.NULL
    assert lib.parloco_stance_fit_points(4, null, double_ptr(points), double_ptr(pose),
                                         double_ptr(residuals)) == Status.BAD_INPUT
    assert np.all(np.isnan(pose)) and np.all(np.isnan(residuals[:4]))
    for n in (0, 2, 9):
        assert lib.parloco_stance_fit_points(n, double_ptr(points), double_ptr(points), double_ptr(pose),
                                             double_ptr(residuals)) == Status.BAD_INPUT
    huge = points.copy()
    huge[1, 1] = 1e7
    assert lib.parloco_stance_fit_points(4, double_ptr(huge), double_ptr(points), double_ptr(pose),
                                         double_ptr(residuals)) == Status.BAD_INPUT
    line = np.outer(np.arange(4.0), [0.3, -0.2, 0.1]) + 1e-13 * points[:4]  # collinear to rounding
    assert lib.parloco_stance_fit_points(4, double_ptr(np.ascontiguousarray(line)), double_ptr(points),
                                         double_ptr(pose), double_ptr(residuals)) == Status.SINGULAR
    assert np.all(np.isnan(pose)) and np.all(np.isnan(residuals[:4]))
    # three feet: exactly determined, so a fit of its own rigid motion is exact
    moved = points[:3] @ random_pose(np.random.default_rng(4))[:3, :3].T + 0.5
    assert lib.parloco_stance_fit_points(3, double_ptr(np.ascontiguousarray(points[:3])),
                                         double_ptr(np.ascontiguousarray(moved)), double_ptr(pose),
                                         double_ptr(residuals)) == Status.OK
    assert np.max(residuals[:3]) <= 1e-14


# ---- the one-joint re-solve ---------------------------------------------------------------

def _foot(leg, angles):
    poe = leg._poe
    foot = np.empty(3)
    lib.parloco_leg_foot(double_ptr(poe), double_ptr(np.ascontiguousarray(angles, dtype=float)), double_ptr(foot))
    return foot


@pytest.mark.parametrize("name", ["go1", "hexapod", "general3r"])
def test_refit_joint_is_the_nearest_point_of_the_circle(name, pin):
    robot, _, _ = robot_and_model(name, pin)
    rng = np.random.default_rng(31)
    scan = np.linspace(-math.pi, math.pi, 20001)
    angle, distance = ffi.new("double *"), ffi.new("double *")
    for _ in range(10):
        leg = robot.legs[rng.integers(robot.n_legs)]
        joints = rng.uniform(-math.pi, math.pi, 3)
        target = _foot(leg, joints + rng.normal(scale=0.2, size=3)) + rng.normal(scale=0.02, size=3)
        for joint in range(3):
            status = lib.parloco_stance_refit_joint(double_ptr(leg._poe), double_ptr(joints), joint,
                                                    double_ptr(target), angle, distance)
            assert status == Status.OK
            trial = np.repeat(joints[None], len(scan), axis=0)
            trial[:, joint] = scan
            distances = [np.linalg.norm(_foot(leg, t) - target) for t in trial]
            best = int(np.argmin(distances))
            assert distance[0] <= distances[best] + 1e-12
            assert abs(math.remainder(angle[0] - scan[best], 2 * math.pi)) <= 2 * (scan[1] - scan[0])
            moved = joints.copy()
            moved[joint] = angle[0]
            assert abs(np.linalg.norm(_foot(leg, moved) - target) - distance[0]) <= 1e-15
    # a target on joint 1's axis: every angle of joint 1 is equally near
    leg = robot.legs[0]
    on_axis = leg._poe[9:12] + 0.3 * leg._poe[0:3]
    assert lib.parloco_stance_refit_joint(double_ptr(leg._poe), double_ptr(np.zeros(3)), 0,
                                          double_ptr(np.ascontiguousarray(on_axis)), angle, distance) == Status.SINGULAR
    assert math.isnan(angle[0]) and math.isnan(distance[0])
    for joint in (-1, 3):
        assert lib.parloco_stance_refit_joint(double_ptr(leg._poe), double_ptr(np.zeros(3)), joint,
                                              double_ptr(np.zeros(3)), angle, distance) == Status.BAD_INPUT
