"""Instantaneous kinematics of any Robot's stance (Robot.joint_rates, .body_twist, .conditioning,
.joint_screws; generated/parloco_stance_jacobian.c).

Checks that do not trust the reciprocal screws: the joint rates keep every stance foot fixed on
the ground to first order (the base's twist moves the foot by w x P + v, the leg's own foot
Jacobian, from parloco_leg, by J q'); the body twist recovers the twist from six to nine of
those rates; the conditioning agrees with numpy's SVD; the joint screws are the foot Jacobian's
columns (So - P x S = c_j) and reciprocal to the rows of J_x; world-frame twists are Eq. 4.11.
"""
from __future__ import annotations

import math
from itertools import combinations

import numpy as np
import pytest

from parloco_gen import Status
from parloco_gen._stance_jacobian import SingularJacobianError, leg_scale
from parloco_gen.robot import Robot

from leg_constructions import go1_like_robot, random_robot

ROBOTS = ["go1_like", "synthetic", "strider"]


def _load(name) -> Robot:
    if name == "go1_like":
        return Robot(go1_like_robot())
    if name == "synthetic":
        return Robot(random_robot(np.random.default_rng(7), 5))
    from pathlib import Path
    return Robot.from_description(Path(__file__).resolve().parents[1] / "robots" / "strider.toml")


@pytest.fixture(scope="module", params=ROBOTS)
def robot(request) -> Robot:
    return _load(request.param)


def _samples(robot, rng, stance, count, margin=0.05):
    out = []
    while len(out) < count:
        joints = rng.uniform(-math.pi, math.pi, (robot.n_legs, 3))
        if all(np.linalg.svd(robot.foot_jacobian(leg, joints[leg]), compute_uv=False)[-1]
               > margin * np.linalg.svd(robot.foot_jacobian(leg, joints[leg]), compute_uv=False)[0]
               for leg in stance):
            out.append(joints)
    return out


def _cases(robot, seed, count=4):
    rng = np.random.default_rng(seed)
    for stance in list(combinations(range(robot.n_legs), 3))[:3]:
        for joints in _samples(robot, rng, stance, count):
            scale = max(np.linalg.norm(robot.feet_from_joints(joints)[list(stance)], axis=1))
            yield rng, stance, joints, rng.normal(size=6) * np.repeat([1.0, scale], 3)


def test_joint_rates_keep_the_feet_on_the_ground(robot):
    worst = 0.0
    for _, stance, joints, twist in _cases(robot, 3):
        rates = robot.joint_rates(joints, stance, twist)
        outside = [leg for leg in range(robot.n_legs) if leg not in stance]
        assert np.all(np.isnan(rates[outside]))
        feet = robot.feet_from_joints(joints)
        for leg in stance:
            base_motion = np.cross(twist[:3], feet[leg]) + twist[3:]
            foot_motion = robot.foot_jacobian(leg, joints[leg]) @ rates[leg]
            error = np.linalg.norm(base_motion + foot_motion) / np.linalg.norm(base_motion)
            worst = max(worst, error)
    assert worst < 1e-10, f"{robot.name}: the feet slip by {worst:.1e} of the base motion"


def test_body_twist_recovers_the_twist_from_six_to_nine_rates(robot):
    for rng, stance, joints, twist in _cases(robot, 5, 2):
        rates = robot.joint_rates(joints, stance, twist)
        for size in (9, 7, 6):
            rows = sorted(rng.choice(9, size, replace=False).tolist())
            active = [(stance[k // 3], k % 3) for k in rows]
            masked = rates.copy()
            for k in set(range(9)) - set(rows):
                masked[stance[k // 3], k % 3] = np.nan  # inactive entries are not read
            try:
                found, residual = robot.body_twist(joints, stance, masked, active)
            except SingularJacobianError as error:  # six rows of a forward-singular set
                assert error.kind == "forward" and size < 9
                continue
            np.testing.assert_allclose(found, twist, rtol=0, atol=1e-8 * np.max(np.abs(twist)))
            assert residual < 1e-9 * np.max(np.abs(twist))


def test_world_frame_twists_are_eq_4_11(robot):
    from parloco_gen import strider
    for rng, stance, joints, twist in _cases(robot, 11, 2):
        pose = strider.body_pose(*rng.uniform(-1, 1, 3), rng.normal(size=3))
        rotation = pose[:3, :3]
        world = np.concatenate([rotation @ twist[:3], rotation @ twist[3:]])
        rates, foot = robot.joint_rates(joints, stance, world, pose=pose, passive=True)
        body_rates, body_foot = robot.joint_rates(joints, stance, twist, passive=True)
        np.testing.assert_allclose(rates, body_rates, rtol=1e-12, atol=1e-12)
        np.testing.assert_allclose(foot[list(stance)], body_foot[list(stance)] @ rotation.T, atol=1e-12)
        found, _ = robot.body_twist(joints, stance, rates, np.ones((robot.n_legs, 3), bool), pose=pose)
        np.testing.assert_allclose(found, world, atol=1e-9 * np.max(np.abs(world)))


def test_joint_screws_are_the_foot_jacobian_and_reciprocal_to_j_x(robot):
    for _, stance, joints, _ in _cases(robot, 17, 2):
        screws = robot.joint_screws(joints, stance)
        J_x, J_q = robot.jacobians(joints, stance)
        feet = robot.feet_from_joints(joints)
        for m, leg in enumerate(stance):
            columns = robot.foot_jacobian(leg, joints[leg]).T
            for j in range(3):
                axis, moment = screws[m, j, :3], screws[m, j, 3:]
                assert abs(np.linalg.norm(axis) - 1.0) < 1e-14
                np.testing.assert_allclose(moment - np.cross(feet[leg], axis), columns[j], atol=1e-13)
            np.testing.assert_allclose(screws[m, 3:, :3], np.eye(3), atol=0)
            # rows [Sor; Sr] against screws [S; So]: the plain product is the reciprocal product
            reciprocal = J_x[3 * m: 3 * m + 3] @ screws[m].T
            expected = np.zeros((3, 6))
            expected[range(3), range(3)] = J_q[3 * m: 3 * m + 3]
            np.testing.assert_allclose(reciprocal, expected, atol=1e-12)


def test_foot_rates_are_the_last_links_angular_velocity(robot):
    for _, stance, joints, twist in _cases(robot, 19, 2):
        rates, foot = robot.joint_rates(joints, stance, twist, passive=True)
        screws = robot.joint_screws(joints, stance)
        for m, leg in enumerate(stance):
            np.testing.assert_allclose(foot[leg], twist[:3] + screws[m, :3, :3].T @ rates[leg], atol=1e-12)


def test_conditioning_matches_numpy(robot):
    for rng, stance, joints, _ in _cases(robot, 23, 2):
        J_x, J_q = robot.jacobians(joints, stance)
        mask = np.zeros((robot.n_legs, 3), bool)
        rows = sorted(rng.choice(9, 7, replace=False).tolist())
        for k in rows:
            mask[stance[k // 3], k % 3] = True
        report = robot.conditioning(joints, stance, mask)
        sigma = np.linalg.svd(J_x[rows], compute_uv=False)
        np.testing.assert_allclose([report.sigma_min, report.sigma_max], [sigma[-1], sigma[0]],
                                   rtol=1e-12, atol=1e-14)
        scales = np.repeat([leg_scale(robot, leg) for leg in stance], 3)
        np.testing.assert_allclose(report.jq_min, np.min(np.abs(J_q) / scales), rtol=1e-12)
        expected = Status.SINGULAR if min(sigma[-1] / sigma[0], report.jq_min) <= 1e-3 else Status.OK
        assert robot.conditioning(joints, stance, mask, tolerance=1e-3).status == expected


def test_batches_match_single_calls(robot):
    rng = np.random.default_rng(29)
    stance = (0, 1, 2)
    joints = np.stack(_samples(robot, rng, stance, 5))
    joints[3, 1, 2] = np.nan
    twists = rng.normal(size=(5, 6))
    rates, foot, status = robot.joint_rates(joints, stance, twists, passive=True)
    twist_back, residual, twist_status = robot.body_twist(joints, stance, rates, np.ones((robot.n_legs, 3), bool))
    report = robot.conditioning(joints, stance, np.ones((robot.n_legs, 3), bool))
    assert status[3] == twist_status[3] == report.status[3] == Status.BAD_INPUT
    for k in (0, 1, 2, 4):
        assert status[k] == Status.OK
        single, single_foot = robot.joint_rates(joints[k], stance, twists[k], passive=True)
        np.testing.assert_array_equal(rates[k], single)
        np.testing.assert_array_equal(foot[k], single_foot)
        np.testing.assert_allclose(twist_back[k], twists[k], atol=1e-8)
        assert report.sigma_min[k] == robot.conditioning(joints[k], stance, np.ones((robot.n_legs, 3), bool)).sigma_min


def test_singular_and_bad_input_are_errors_with_a_cause():
    robot = Robot(go1_like_robot())
    joints = np.tile([0.1, 0.7, -1.4], (robot.n_legs, 1))
    straight = joints.copy()
    straight[0, 2] = 0.0  # a straight knee: the leg's foot Jacobian is singular
    with pytest.raises(SingularJacobianError) as info:
        robot.joint_rates(straight, (0, 1, 2), np.ones(6))
    assert info.value.kind == "inverse" and all(leg == 0 for leg, _ in info.value.joints)
    assert robot.conditioning(straight, (0, 1, 2), np.ones((robot.n_legs, 3), bool)).status == Status.SINGULAR
    with pytest.raises(ValueError, match="joints contains NaN"):
        robot.joint_rates(np.full((robot.n_legs, 3), np.nan), (0, 1, 2), np.ones(6))
    with pytest.raises(ValueError, match="twist contains NaN"):
        robot.joint_rates(joints, (0, 1, 2), np.array([0, 0, np.nan, 0, 0, 0]))
    with pytest.raises(ValueError, match="rotation matrix"):
        robot.joint_rates(joints, (0, 1, 2), np.ones(6), pose=np.diag([2.0, 1, 1, 1]))
    with pytest.raises(ValueError, match="at least 6"):
        robot.body_twist(joints, (0, 1, 2), np.zeros((robot.n_legs, 3)), [(0, 0), (0, 1)])
    with pytest.raises(ValueError, match="joint_rates \\(active entries\\) contains NaN"):
        robot.body_twist(joints, (0, 1, 2), np.full((robot.n_legs, 3), np.nan), np.ones((robot.n_legs, 3), bool))
    with pytest.raises(ValueError, match="tolerance"):
        robot.conditioning(joints, (0, 1, 2), np.ones((robot.n_legs, 3), bool), tolerance=-1.0)
    with pytest.raises(ValueError, match="overflow"):
        robot.joint_rates(joints, (0, 1, 2), np.full(6, 1e308))


def test_from_jacobians_forms_call_degenerate_given_jacobians_singular_not_ok():
    """The *_from_jacobians forms take the caller's J_x: an all-zero J_x (rank 0) must not come
    back OK with a NaN ratio, and a NaN row gives that rate NaN with PARLOCO_SINGULAR."""
    from parloco_gen import Status
    from parloco_gen._core import ffi, lib

    def doubles(a):
        return ffi.from_buffer("double[]", a)

    J_x, J_q, scales = np.zeros((9, 6)), np.ones(9), np.ones(3)
    active, report = np.ones(9, dtype=np.intc), np.full(4, -7.0)
    status = lib.parloco_stance_conditioning_from_jacobians(doubles(J_x), doubles(J_q), doubles(scales),
                                                           ffi.from_buffer("int[]", active), 1e-9, doubles(report))
    assert status == Status.SINGULAR
    assert report[0] == 0.0 and np.isnan(report[2])

    rng = np.random.default_rng(5)
    J_x = rng.normal(size=(9, 6))
    J_x[4] = np.nan
    twist, rates = rng.normal(size=6), np.full(9, -7.0)
    status = lib.parloco_stance_joint_rates_from_jacobians(doubles(J_x), doubles(J_q), doubles(scales), ffi.NULL,
                                                          doubles(twist), ffi.NULL, doubles(rates), ffi.NULL)
    assert status == Status.SINGULAR
    assert np.isnan(rates[4]) and np.all(np.isfinite(np.delete(rates, 4)))
    np.testing.assert_allclose(np.delete(rates, 4), np.delete(-(J_x @ twist) / J_q, 4), rtol=1e-15)
