"""Robot.forward_displacement: the body from the joints of any three stance legs (Sec. 2.3).

On the quadrupeds of example-robot-data, the test hexapod, the general-3R robot and STriDER's
URDF: for every three-leg stance (a sample of the hexapod's twenty) and every sensing mask
(127: each case of 3-3-3, 3-3-2, 3-3-1, 3-2-2, 3-2-1, 2-2-2 in every leg order and every
choice of unsensed joints), a random configuration within the joint limits and a random body
pose. The stance feet's world positions come from Pinocchio (the independent oracle) where the
robot is one of example-robot-data's. Checked: the true pose and joints are among the
solutions (1e-8), every solution puts the stance feet on the given ones (1e-9 m, through the
leg kernels), reproduces the sensed readings, and ``poses`` lists each assembly mode once.
"""
from __future__ import annotations

import itertools
import math
import sys
from pathlib import Path

import numpy as np
import pytest

from parloco_gen import Status, strider
from parloco_gen.robot import Robot

sys.path.insert(0, str(Path(__file__).resolve().parent / "robots"))
import erd  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
LOCAL = {"hexapod": ROOT / "robots" / "hexapod.urdf",
         "general3r": ROOT / "tests" / "robots" / "general3r.urdf",
         "strider": ROOT / "robots" / "strider.urdf"}
ROBOTS = list(erd.URDFS) + list(LOCAL)
HEXAPOD_STANCES = ((0, 2, 4), (1, 3, 5), (0, 1, 5), (3, 4, 2))  # tripod gaits and two others


def all_masks():
    """Every (3, 3) sensing mask with a sensed joint per leg and six or more in all: 127."""
    subsets = [s for n in (1, 2, 3) for s in itertools.combinations(range(3), n)]
    for rows in itertools.product(subsets, repeat=3):
        if sum(len(r) for r in rows) >= 6:
            mask = np.zeros((3, 3), dtype=bool)
            for leg, row in enumerate(rows):
                mask[leg, list(row)] = True
            yield mask


MASKS = list(all_masks())


def test_the_masks_are_the_thesis_cases():
    cases = {"-".join(str(int(n)) for n in sorted(m.sum(axis=1), reverse=True)) for m in MASKS}
    assert len(MASKS) == 127 and cases == {"3-3-3", "3-3-2", "3-3-1", "3-2-2", "3-2-1", "2-2-2"}


def _rotation(vector):
    angle = float(np.linalg.norm(vector))
    k = np.asarray(vector) / angle
    cross = np.array([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])
    return np.eye(3) + math.sin(angle) * cross + (1 - math.cos(angle)) * cross @ cross


def random_pose(rng):
    pose = np.eye(4)
    pose[:3, :3] = _rotation(rng.normal(0.0, 0.3, 3))
    pose[:3, 3] = rng.normal(0.0, 0.3, 3)
    return pose


def random_joints(robot, rng):
    joints = rng.uniform(-2.0, 2.0, (robot.n_legs, 3))
    for leg in robot.legs:
        if leg.limits is not None:
            joints[leg.index] = rng.uniform(np.maximum(leg.limits[:, 0], -2.0), np.minimum(leg.limits[:, 1], 2.0))
    return joints


def wrapped(angles):
    return np.angle(np.exp(1j * np.asarray(angles)))


@pytest.fixture(scope="module", params=ROBOTS)
def case(request):
    """(name, robot, world feet of (joints, pose)) with Pinocchio's feet for example-robot-data."""
    name = request.param
    if name in LOCAL:
        robot = Robot.from_urdf(LOCAL[name])
        return name, robot, lambda joints, pose: robot.feet_from_joints(joints, pose)
    pin = erd.import_oracle("pinocchio")
    path = erd.urdf_path(name)
    robot = Robot.from_urdf(path)
    model = pin.buildModelFromUrdf(str(path))
    data = model.createData()
    frames = [model.getFrameId(leg.name, pin.BODY) for leg in robot.legs]

    def feet(joints, pose):
        pin.framesForwardKinematics(model, data, erd.pin_configuration(pin, model, robot.legs, joints))
        base = np.array([data.oMf[f].translation for f in frames])
        return base @ pose[:3, :3].T + pose[:3, 3]

    return name, robot, feet


def _stances(robot):
    if robot.n_legs == 6:
        return HEXAPOD_STANCES
    return tuple(itertools.combinations(range(robot.n_legs), 3))


def test_every_stance_and_sensing_case_recovers_the_true_pose(case):
    name, robot, oracle_feet = case
    rng = np.random.default_rng(sum(map(ord, name)))
    misses, worst_closure, solved = [], 0.0, 0
    for stance in _stances(robot):
        legs = list(stance)
        for mask in MASKS:
            joints = random_joints(robot, rng)
            pose = random_pose(rng)
            world = oracle_feet(joints, pose)[legs]
            sensed = np.zeros((robot.n_legs, 3), dtype=bool)
            sensed[legs] = mask
            readings = np.where(sensed, joints, np.nan)  # unsensed readings are never looked at
            result = robot.forward_displacement(readings, sensed, stance, feet=world, tolerance=1e-9)
            assert result.stance == stance and result.case == "-".join(str(int(n)) for n in mask.sum(axis=1))
            assert len(result.solutions) <= result.total
            errors = [max(np.max(np.abs(s.pose - pose)), np.max(np.abs(wrapped(s.joints - joints[legs]))))
                      for s in result.solutions]
            if not (errors and min(errors) <= 1e-8):
                misses.append((stance, mask.astype(int).tolist(), result.status, min(errors, default=None)))
            for s in result.solutions:
                full = joints.copy()
                full[legs] = s.joints
                feet = robot.feet_from_joints(full, s.pose)[legs]
                worst_closure = max(worst_closure, float(np.max(np.abs(feet - world))), s.residual)
                assert np.allclose(feet, s.feet, atol=1e-9)
                assert np.all(np.abs(wrapped(s.joints[mask] - joints[legs][mask])) <= 1e-9)
                assert np.max(np.abs(s.pose - result.poses[s.pose_index])) <= 1e-8  # FK_SAME_POSE
            for a, b in itertools.combinations(result.poses, 2):  # each assembly mode once
                assert np.max(np.abs(a - b)) > 1e-7
            solved += 1
    assert not misses, f"{name}: the true pose missing in {len(misses)} of {solved}: {misses[:3]}"
    assert worst_closure <= 1e-9, (name, worst_closure)


def _feet_frame(world):
    """f_T_world of Eqs. 2.9-2.11 for feet (3, 3): origin at the centroid, X toward P1."""
    centroid = world.mean(axis=0)
    x = (world[0] - centroid) / np.linalg.norm(world[0] - centroid)
    z = np.cross(x, world[1] - centroid)
    z /= np.linalg.norm(z)
    rotation = np.array([x, np.cross(z, x), z])
    frame = np.eye(4)
    frame[:3, :3] = rotation
    frame[:3, 3] = -rotation @ centroid
    return frame


@pytest.mark.parametrize("name", ["go1", "anymal_c", "hexapod"])
def test_foot_distances_give_the_pose_in_the_frame_of_the_feet(name):
    robot = Robot.from_urdf(LOCAL[name] if name in LOCAL else erd.urdf_path(name))
    rng = np.random.default_rng(7)
    stance = (0, 1, 2)
    for mask in MASKS[::7]:
        joints, pose = random_joints(robot, rng), random_pose(rng)
        world = robot.feet_from_joints(joints, pose)[list(stance)]
        distances = [np.linalg.norm(world[k] - world[(k + 1) % 3]) for k in range(3)]
        sensed = np.zeros((robot.n_legs, 3), dtype=bool)
        sensed[list(stance)] = mask
        result = robot.forward_displacement(joints, sensed, stance, foot_distances=distances)
        expected = _feet_frame(world) @ pose
        assert min(np.max(np.abs(s.pose - expected)) for s in result.solutions) <= 1e-8
        for s in result.solutions:
            assert np.allclose(s.feet[:, 2], 0.0, atol=1e-9)  # the feet's plane is z = 0


def test_stable_takes_world_up_whatever_the_order_of_the_feet():
    robot = Robot.from_urdf(erd.urdf_path("go1"))
    # standing, the feet below the body (perturbed: the exactly symmetric stance is a double
    # root of the 2-2-2 polynomial, docs/robots.md)
    joints = np.tile([0.0, 0.8, -1.6], (4, 1)) + np.random.default_rng(5).normal(0.0, 0.05, (4, 3))
    pose = np.eye(4)
    pose[2, 3] = 0.3
    world = robot.feet_from_joints(joints, pose)
    sensed = np.ones((4, 3), dtype=bool)
    sensed[0, 1] = sensed[1, 2] = sensed[2, 0] = False
    for stance in ((0, 1, 2), (2, 1, 0), (1, 3, 2), (2, 3, 1)):  # both windings of two triangles
        result = robot.forward_displacement(joints, sensed, stance, feet=world[list(stance)])
        true = [s for s in result.solutions if np.max(np.abs(s.pose - pose)) < 1e-8]
        assert true and all(s.stable for s in true), stance


def test_strider_through_robot_matches_the_strider_module():
    """robots/strider.toml through Robot and the strider module: the same poses (Table 3.4's
    2-2-2 readings and a 3-3-1 mask), both in the frame of Eqs. 2.9-2.11."""
    robot = Robot.from_description(ROOT / "robots" / "strider.toml")
    rng = np.random.default_rng(3)
    joints = np.array([[0.3, 1.1, 0.9], [-0.2, 1.0, 1.2], [0.4, 0.8, 1.0]])
    feet = strider.feet_from_joints(joints, np.eye(4))
    assert np.allclose(robot.feet_from_joints(joints), feet, atol=1e-12)  # same angles, same legs
    sides = [float(np.linalg.norm(feet[k] - feet[(k + 1) % 3])) for k in range(3)]
    for mask in (MASKS[0], MASKS[-1], MASKS[int(rng.integers(len(MASKS)))]):
        ours = robot.forward_displacement(joints, mask, (0, 1, 2), foot_distances=sides)
        theirs = strider.forward_displacement(joints, mask, base_sides=sides)
        assert len(ours.poses) == len(theirs.poses), mask.astype(int).tolist()
        for pose in theirs.poses:
            assert min(np.max(np.abs(pose - p)) for p in ours.poses) <= 1e-8


def test_noisy_readings_return_the_true_assembly_mode():
    robot = Robot.from_urdf(erd.urdf_path("anymal_c"))
    rng = np.random.default_rng(11)
    mask = np.ones((4, 3), dtype=bool)
    mask[2, 1] = False  # 3-3-2 over legs 0, 1, 2
    for _ in range(20):
        joints, pose = random_joints(robot, rng), random_pose(rng)
        world = robot.feet_from_joints(joints, pose)[:3]
        noisy = joints + rng.normal(0.0, 1e-4, joints.shape)
        result = robot.forward_displacement(noisy, mask, (0, 1, 2), feet=world)
        assert result.solutions and not result.consistent
        error = min(np.max(np.abs(s.pose[:3, 3] - pose[:3, 3])) for s in result.solutions)
        assert error <= 2e-3  # 1e-4 rad on legs about 0.5 m long: 5e-5 m per joint to first order


def test_bad_input_gives_clear_errors():
    robot = Robot.from_urdf(erd.urdf_path("go1"))
    joints = np.tile([0.0, 0.8, -1.6], (4, 1))
    world = robot.feet_from_joints(joints)[:3]
    sensed = np.ones((4, 3), dtype=bool)
    some = sensed.copy()
    some[0, 0] = False
    with pytest.raises(ValueError, match="distinct"):
        robot.forward_displacement(joints, sensed, (0, 0, 1))
    with pytest.raises(ValueError, match="no leg"):
        robot.forward_displacement(joints, sensed, (0, 1, "nope"))
    with pytest.raises(ValueError, match="shape"):
        robot.forward_displacement(joints[:3], sensed, (0, 1, 2))
    with pytest.raises(ValueError, match="shape"):
        robot.forward_displacement(joints, sensed[:3], (0, 1, 2))
    with pytest.raises(ValueError, match="no sensed joint"):
        bad = sensed.copy()
        bad[1] = False
        robot.forward_displacement(joints, bad, (0, 1, 2), feet=world)
    with pytest.raises(ValueError, match="at least six"):
        bad = np.zeros((4, 3), dtype=bool)
        bad[:3, 0] = bad[0, 1] = True
        robot.forward_displacement(joints, bad, (0, 1, 2), feet=world)
    nan = joints.copy()
    nan[1, 1] = np.nan
    with pytest.raises(ValueError, match="finite"):
        robot.forward_displacement(nan, sensed, (0, 1, 2), feet=world)
    with pytest.raises(ValueError, match="required"):
        robot.forward_displacement(joints, some, (0, 1, 2))
    with pytest.raises(ValueError, match="not both"):
        robot.forward_displacement(joints, some, (0, 1, 2), feet=world, foot_distances=(1, 1, 1))
    with pytest.raises(ValueError, match="triangle"):
        robot.forward_displacement(joints, some, (0, 1, 2), foot_distances=(0.1, 0.1, 0.5))
    with pytest.raises(ValueError, match="collinear"):
        robot.forward_displacement(joints, some, (0, 1, 2), feet=[[0, 0, 0], [1, 0, 0], [2, 0, 0]])
    with pytest.raises(ValueError, match="tolerance"):
        robot.forward_displacement(joints, some, (0, 1, 2), feet=world, tolerance=-1.0)
    # an unreachable stance: feet far apart; no solution is an explicit status, not an error
    far = world * 10.0
    result = robot.forward_displacement(joints, some, (0, 1, 2), feet=far)
    assert result.status in (Status.OK, Status.NO_SOLUTION) and not result.consistent


def test_the_batch_equals_the_single_calls_and_flags_bad_items():
    robot = Robot.from_urdf(erd.urdf_path("anymal_c"))
    rng = np.random.default_rng(13)
    stance = (3, 1, 0)
    sensed = np.ones((4, 3), dtype=bool)
    sensed[3, 0] = sensed[1, 2] = sensed[0, 1] = False  # 2-2-2
    joints = np.array([random_joints(robot, rng) for _ in range(6)])
    world = np.array([robot.feet_from_joints(q, random_pose(rng))[list(stance)] for q in joints])
    joints[4, 1, 1] = np.nan  # a bad item
    batch = robot.forward_displacement(joints, sensed, stance, feet=world)
    assert len(batch) == 6 and batch.status[4] == Status.BAD_INPUT and batch.n_solutions[4] == 0
    for k in (0, 1, 2, 3, 5):
        single = robot.forward_displacement(joints[k], sensed, stance, feet=world[k])
        item = batch.result(k)
        assert item.status == single.status and item.total == single.total and item.case == single.case
        assert len(item.solutions) == len(single.solutions) and len(item.poses) == len(single.poses)
        for a, b in zip(item.solutions, single.solutions):
            assert np.array_equal(a.pose, b.pose) and np.array_equal(a.joints, b.joints) and a.residual == b.residual
    shared = robot.forward_displacement(joints[:2], sensed, stance, feet=world[0])  # one set of feet for all
    assert shared.result(0).solutions[0].residual == robot.forward_displacement(joints[0], sensed, stance,
                                                                                 feet=world[0]).solutions[0].residual
    with pytest.raises(ValueError, match="shape"):
        robot.forward_displacement(joints, sensed, stance, feet=world[:2])


def test_a_symmetric_standing_stance_is_a_forward_singularity_and_still_solved():
    """Go1 standing with identical legs, one encoder lost per stance leg (2-2-2): the true pose
    is a double root of the 16th-order polynomial (two assembly modes merge). The solve returns
    it, to the accuracy a double root allows (sqrt(eps)), with status SINGULAR."""
    robot = Robot.from_urdf(erd.urdf_path("go1"))
    joints = np.tile([0.0, 0.8, -1.6], (4, 1))
    pose = np.eye(4)
    pose[2, 3] = 0.3
    world = robot.feet_from_joints(joints, pose)[:3]
    sensed = np.ones((4, 3), dtype=bool)
    sensed[0, 1] = sensed[1, 2] = sensed[2, 0] = False
    result = robot.forward_displacement(joints, sensed, (0, 1, 2), feet=world)
    assert result.status == Status.SINGULAR
    assert min(np.max(np.abs(s.pose - pose)) for s in result.solutions) <= 1e-6


def _one_sensor_masks():
    """3-3-1 (the one-sensor leg's surface a ring, torus or sphere by its sensed joint) and
    3-2-1 (the ring, with one more joint unsensed), on stance (0, 1, 2) of a 4-leg robot."""
    masks = []
    for sensed_joint in (0, 1, 2):
        mask = np.ones((4, 3), dtype=bool)
        mask[2] = False
        mask[2, sensed_joint] = True
        masks.append(mask)
    mask = masks[0].copy()
    mask[1, 2] = False
    return masks + [mask]


@pytest.mark.parametrize("tilt", [3e-9, 1e-8, 3e-8])
def test_a_leg_nearly_of_the_rprr_class_keeps_every_assembly_mode(tilt):
    """Axis 2 tilted just beyond the rank tolerance (1e-9): the surface is nearly of rank 1 and
    its quartic ill-conditioned; the rank-1 points start fits too, so the true pose is found."""
    sys.path.insert(0, str(Path(__file__).parent))
    from leg_constructions import go1_like_robot

    description = go1_like_robot()
    for leg in description.legs:
        leg.axes = leg.axes.copy()
        leg.axes[1] = [0.0, math.cos(tilt), math.sin(tilt)]
    robot = Robot(description)
    rng = np.random.default_rng(23)
    for mask in _one_sensor_masks():
        for _ in range(25):
            joints = rng.uniform(-1.2, 1.2, (4, 3))
            pose = random_pose(rng)
            world = robot.feet_from_joints(joints, pose)[:3]
            result = robot.forward_displacement(joints, mask, (0, 1, 2), feet=world)
            assert result.consistent, mask.astype(int).tolist()
            error = min(np.max(np.abs(p - pose)) for p in result.poses)
            assert error <= 1e-6, (tilt, mask.astype(int).tolist())


def test_noisy_one_sensor_legs_still_give_the_true_assembly_mode():
    """Go1 (hip offsets: the general rules, every sphere and ring point a start) with 1e-3 rad of
    encoder noise: the best fits include the true pose in nearly every trial (a near-tangent
    intersection can still be lost to noise)."""
    robot = Robot.from_urdf(erd.urdf_path("go1"))
    rng = np.random.default_rng(29)
    for mask in _one_sensor_masks():
        found = 0
        for _ in range(30):
            joints, pose = random_joints(robot, rng), random_pose(rng)
            world = robot.feet_from_joints(joints, pose)[:3]
            noisy = joints + rng.normal(0.0, 1e-3, joints.shape)
            result = robot.forward_displacement(noisy, mask, (0, 1, 2), feet=world)
            errors = [np.max(np.abs(p[:3, 3] - pose[:3, 3])) for p in result.poses]
            found += bool(errors) and min(errors) <= 1e-2
        assert found >= 27, (mask.astype(int).tolist(), found)
