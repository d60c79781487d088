"""parloco_gen.Robot on robots no one here wrote, with Pinocchio as the independent oracle.

For each quadruped of example-robot-data (and the hexapod of robots/ and the general-3R robot
of tests/robots/): feet and foot Jacobians from the compiled leg kernels against Pinocchio's
forward kinematics and frame Jacobians to 1e-12 at random joint angles; every
inverse-kinematics branch reproduces the foot (Pinocchio's) to 1e-10 m, the angles that made
the target are among the branches, and the limit flags agree with Pinocchio's limits.
"""
from __future__ import annotations

import math
import sys
from pathlib import Path

import numpy as np
import pytest

from parloco_gen.robot import Robot

sys.path.insert(0, str(Path(__file__).resolve().parent / "robots"))
import erd  # noqa: E402

LOCAL = {"hexapod": Path(__file__).resolve().parents[1] / "robots" / "hexapod.urdf",
         "general3r": Path(__file__).resolve().parent / "robots" / "general3r.urdf"}
ROBOTS = list(erd.URDFS) + list(LOCAL)
SAMPLES = 40


@pytest.fixture(scope="module")
def pin():
    return erd.import_oracle("pinocchio")


@pytest.fixture(scope="module", params=ROBOTS)
def case(request, pin):
    path = LOCAL[request.param] if request.param in LOCAL else erd.urdf_path(request.param)
    model = pin.buildModelFromUrdf(str(path))
    return request.param, Robot.from_urdf(path), model, model.createData()


def _random_joints(robot, rng):
    joints = rng.uniform(-math.pi, math.pi, (robot.n_legs, 3))
    for leg in robot.legs:
        if leg.limits is not None:
            low = np.maximum(leg.limits[:, 0], -math.pi)
            high = np.minimum(leg.limits[:, 1], math.pi)
            joints[leg.index] = rng.uniform(low, high)
    return joints


def test_feet_and_foot_jacobians_match_pinocchio(case, pin):
    name, robot, model, data = case
    rng = np.random.default_rng(sum(map(ord, name)))
    worst_foot = worst_jacobian = 0.0
    for _ in range(SAMPLES):
        joints = rng.uniform(-math.pi, math.pi, (robot.n_legs, 3))
        q = erd.pin_configuration(pin, model, robot.legs, joints)
        pin.computeJointJacobians(model, data, q)
        pin.framesForwardKinematics(model, data, q)
        feet = robot.feet_from_joints(joints)
        jacobians = robot.foot_jacobians(joints)
        for leg in robot.legs:
            frame = model.getFrameId(leg.name, pin.BODY)
            worst_foot = max(worst_foot, np.max(np.abs(feet[leg.index] - data.oMf[frame].translation)))
            theirs = pin.getFrameJacobian(model, data, frame, pin.LOCAL_WORLD_ALIGNED)[:3]
            columns = [model.joints[model.getJointId(j)].idx_v for j in leg.joint_names]
            worst_jacobian = max(worst_jacobian, np.max(np.abs(jacobians[leg.index] - theirs[:, columns])))
    assert worst_foot <= 1e-12, (name, worst_foot)
    assert worst_jacobian <= 1e-12, (name, worst_jacobian)


def test_every_branch_reproduces_the_foot_and_the_true_angles_are_among_them(case, pin):
    name, robot, model, data = case
    if any(leg.structure != "R⊥R∥R" for leg in robot.legs):
        pytest.importorskip("parloco_gen._leg_general_3r", reason="general-3R kernel not built in")
    rng = np.random.default_rng(1 + sum(map(ord, name)))
    for _ in range(SAMPLES):
        joints = _random_joints(robot, rng)
        q = erd.pin_configuration(pin, model, robot.legs, joints)
        pin.framesForwardKinematics(model, data, q)
        for leg in robot.legs:
            target = data.oMf[model.getFrameId(leg.name, pin.BODY)].translation.copy()
            branches = robot.leg_inverse_kinematics(leg.index, target)
            assert branches, (name, leg.name)
            nearest = min(np.max(np.abs(np.angle(np.exp(1j * (b.joints - joints[leg.index])))))
                          for b in branches)
            assert nearest <= 1e-9, (name, leg.name, nearest)
            for branch in branches:
                every = joints.copy()
                every[leg.index] = branch.joints
                pin.framesForwardKinematics(model, data, erd.pin_configuration(pin, model, robot.legs, every))
                reached = data.oMf[model.getFrameId(leg.name, pin.BODY)].translation
                assert np.linalg.norm(reached - target) <= 1e-10, (name, leg.name, branch.branch)
                lower = [model.lowerPositionLimit[model.joints[model.getJointId(j)].idx_q] for j in leg.joint_names]
                upper = [model.upperPositionLimit[model.joints[model.getJointId(j)].idx_q] for j in leg.joint_names]
                inside = all(lo <= v <= hi for v, lo, hi in zip(branch.joints, lower, upper))
                if all(model.joints[model.getJointId(j)].nq == 1 for j in leg.joint_names):
                    assert branch.within_limits == inside, (name, leg.name, branch)
            # the configuration that made the target is within the limits: a branch says so
            assert any(b.within_limits for b in branches) or leg.limits is None


def test_inverse_displacement_recovers_a_standing_configuration(case, pin):
    name, robot, model, data = case
    if any(leg.structure != "R⊥R∥R" for leg in robot.legs):
        pytest.importorskip("parloco_gen._leg_general_3r", reason="general-3R kernel not built in")
    rng = np.random.default_rng(2 + sum(map(ord, name)))
    pose = np.eye(4)
    pose[:3, 3] = [0.3, -0.1, 0.5]
    for _ in range(10):
        joints = _random_joints(robot, rng)
        feet = robot.feet_from_joints(joints, pose)
        solved = robot.inverse_displacement(pose, feet, reference=joints)
        assert np.max(np.abs(robot.feet_from_joints(solved, pose) - feet)) <= 1e-10
        assert np.max(np.abs(np.angle(np.exp(1j * (solved - joints))))) <= 1e-9
