"""The first-joint branches of an R⊥R∥R leg with a_z = 0 mirror (derive/legs/rprr.py
branch_mirror_sum): branch 1's theta2 and theta3 come from branch 0's without their own atan2.
Each mirrored branch must still be a solution whose reported residual is the true one, and
ANYmal C's legs (a_z of 1e-34 and 6e-15 m from its URDF's rotated frames) must take the mirror.
"""
from __future__ import annotations

import math
import sys
from pathlib import Path

import numpy as np
import pytest

from parloco_gen.leg_structure import RPRR_MODEL_FIELDS
from parloco_gen.robot import Robot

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
