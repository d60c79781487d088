"""The first-joint branches of an R⊥R∥R leg with a_z = 0 mirror (derive/legs/rprr.py
branch_mirror_sum): branch 1's theta2 and theta3 come from branch 0's without their own atan2.
Each mirrored branch must still be a solution whose reported residual is the true one, and
ANYmal C's legs (a_z of 1e-34 and 6e-15 m from its URDF's rotated frames) must take the mirror;
so must random legs with a_z = 0, through the single call and the batched call (its lane
blocks, equal to the single call bit for bit).
"""
from __future__ import annotations

import math
import sys
import types
from pathlib import Path

import numpy as np
import pytest

from parloco_gen import Status
from parloco_gen.leg_structure import RPRR_MODEL_FIELDS
from parloco_gen.robot import Robot

from leg_batch_call import rprr_ik_batch
from leg_constructions import random_rprr_leg

sys.path.insert(0, str(Path(__file__).resolve().parent / "robots"))
import erd  # noqa: E402

A_Z = RPRR_MODEL_FIELDS.index("a_z")


@pytest.mark.parametrize("name", ["go1", "anymal_c", "solo12"])
def test_mirrored_branches_report_their_true_residuals(name):
    robot = Robot.from_urdf(erd.urdf_path(name))
    rng = np.random.default_rng(12)
    for leg in robot.legs:
        assert leg.classification.rprr_model[A_Z] == 0.0, (name, leg.index)
        q = rng.uniform(np.maximum(leg.limits[:, 0], -math.pi), np.minimum(leg.limits[:, 1], math.pi), (40, 3))
        joints = np.zeros((len(q), robot.n_legs, 3))
        joints[:, leg.index] = q
        feet = robot.feet_from_joints(joints)[0][:, leg.index]
        for foot in feet:
            branches = robot.leg_inverse_kinematics(leg.index, foot)
            assert len(branches) == 4
            for branch in branches:
                all_joints = np.zeros((robot.n_legs, 3))
                all_joints[leg.index] = branch.joints
                reached = robot.feet_from_joints(all_joints)[leg.index]
                true_residual = np.linalg.norm(reached - foot)
                assert true_residual <= 1e-10, (name, leg.index, branch.branch)
                assert abs(branch.residual - true_residual) <= 1e-14, (name, leg.index, branch.branch)


def _batch(leg, feet):
    """The batched call with the joints as (N, 4, 3)."""
    joints, *rest = rprr_ik_batch(leg, feet)
    return (joints.reshape(len(joints), 4, 3), *rest)


def test_random_legs_in_the_first_plane_mirror_in_single_and_batched_calls():
    """Random R⊥R∥R legs with a_z = 0 (random frames, offsets, link lengths and knee signs):
    the model takes the mirror (a_z exactly 0), every branch of the batched call (targets not
    a multiple of the lane block) equals the single call's bit for bit, reaches its target and
    reports its true residual |foot(joints) - target|."""
    rng = np.random.default_rng(2024)
    for trial in range(12):
        description = types.SimpleNamespace(name=f"plane{trial}", base="base", legs=[
            random_rprr_leg(rng, name=f"foot{i}", in_first_plane=True) for i in range(2)])
        robot = Robot(description)
        for leg in robot.legs:
            assert leg.classification.rprr_model[A_Z] == 0.0, (trial, leg.index)
            q = rng.uniform(-math.pi, math.pi, (4 * 5 + 3, robot.n_legs, 3))
            feet = robot.feet_from_joints(q)[0][:, leg.index]
            joints, residual, branch_status, within, status = _batch(leg, feet)
            for k, foot in enumerate(feet):
                branches = robot.leg_inverse_kinematics(leg.index, foot)
                assert status[k] == Status.OK and len(branches) == 4, (trial, leg.index, k)
                for slot, branch in enumerate(branches):
                    assert joints[k, slot].tobytes() == branch.joints.tobytes(), (trial, leg.index, k, slot)
                    assert residual[k, slot].tobytes() == np.float64(branch.residual).tobytes()
                    assert bool(within[k, slot]) == bool(branch.within_limits)
                    all_joints = np.zeros((robot.n_legs, 3))
                    all_joints[leg.index] = joints[k, slot]
                    true_residual = np.linalg.norm(robot.feet_from_joints(all_joints)[leg.index] - foot)
                    assert true_residual <= 1e-10, (trial, leg.index, k, slot)
                    assert abs(residual[k, slot] - true_residual) <= 1e-14, (trial, leg.index, k, slot)
