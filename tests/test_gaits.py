"""Simulated gaits (parloco_gen.gaits): every generated log checked as the ground truth it claims
to be, by the forward kinematics (feet from joints and poses), the stance pattern and the joint
limits, never by the generator's own arithmetic."""
from __future__ import annotations

import math
import sys
from pathlib import Path

import numpy as np
import pytest

from parloco_gen import Robot, example_robots, gaits, strider
from parloco_gen.thesis_examples import TABLE_3_2

sys.path.insert(0, str(Path(__file__).resolve().parent / "robots"))
import erd  # noqa: E402

CYCLES = 2000  # 2 s at 1 kHz: one period of the crawl and of STriDER's motion, two of the hexapod's
STEP_BOUND = 0.01  # rad per cycle: the fastest joint here moves 0.005 (5 rad/s); a branch jump >> 0.1
CURVATURE_BOUND = 2e-4  # rad per cycle^2 (200 rad/s^2): the joints' second differences, smooth motion


@pytest.fixture(scope="module")
def quadrupeds():
    return {name: Robot.from_urdf(erd.urdf_path(name)) for name in ("go1", "anymal_c")}


@pytest.fixture(scope="module")
def hexapod():
    return Robot.from_urdf(example_robots.shipped_path("hexapod.urdf"))


@pytest.fixture(scope="module")
def logs(quadrupeds, hexapod):
    out = {"strider": (None, gaits.strider_tripod(CYCLES))}
    for name, robot in quadrupeds.items():
        out[name] = (robot, gaits.quadruped_crawl(robot, CYCLES))
    out["hexapod"] = (hexapod, gaits.hexapod_tripod(hexapod, CYCLES))
    return out


ALL = ["strider", "go1", "anymal_c", "hexapod"]


def stance_runs(stance):
    """(leg, first, last) of each maximal run of stance cycles."""
    runs = []
    for leg in range(stance.shape[1]):
        padded = np.concatenate([[False], stance[:, leg], [False]])
        edges = np.flatnonzero(padded[1:] != padded[:-1])
        runs += [(leg, int(a), int(b) - 1) for a, b in zip(edges[::2], edges[1::2])]
    return runs


@pytest.mark.parametrize("name", ALL)
def test_shapes_dt_and_read_only(logs, name):
    robot, log = logs[name]
    n_legs = 3 if robot is None else robot.n_legs
    assert log.n_cycles == CYCLES and log.dt == 1e-3 and log.n_legs == n_legs
    assert log.poses.shape == (CYCLES, 4, 4) and log.joints.shape == (CYCLES, n_legs, 3)
    assert log.stance.shape == (CYCLES, n_legs) and log.stance.dtype == bool
    assert log.feet.shape == (CYCLES, n_legs, 3) and len(log.legs) == n_legs
    assert np.all(np.isfinite(log.joints)) and np.all(np.isfinite(log.poses))
    np.testing.assert_allclose(log.times[[0, -1]], [0.0, (CYCLES - 1) * 1e-3])
    with pytest.raises(ValueError):
        log.joints[0, 0, 0] = 1.0
    rotation = log.poses[:, :3, :3]
    np.testing.assert_allclose(np.einsum("tji,tjk->tik", rotation, rotation),
                               np.broadcast_to(np.eye(3), rotation.shape), atol=1e-12)
    np.testing.assert_array_equal(log.poses[:, 3], np.broadcast_to([0, 0, 0, 1.0], (CYCLES, 4)))


@pytest.mark.parametrize("name", ALL)
def test_feet_from_the_true_joints_and_poses_are_the_logged_feet(logs, name):
    robot, log = logs[name]
    if robot is None:
        feet, status = strider.feet_from_joints(log.joints, log.poses)
    else:
        feet, status = robot.feet_from_joints(log.joints, log.poses)
    assert np.all(status == 0)
    error = np.linalg.norm(feet - log.feet, axis=-1)
    assert np.max(error[log.stance]) < 1e-9
    assert np.max(error) < 1e-9  # the swing feet too: their joints come from the same solve


@pytest.mark.parametrize("name", ALL)
def test_stance_feet_stay_exactly_where_they_touched_down_on_the_ground(logs, name):
    _, log = logs[name]
    for leg, first, last in stance_runs(log.stance):
        assert np.array_equal(log.feet[first:last + 1, leg],
                              np.broadcast_to(log.feet[first, leg], (last + 1 - first, 3))), (leg, first)
        assert log.feet[first, leg, 2] == pytest.approx(TABLE_3_2[leg][2] if name == "strider" else 0.0)
    swinging = ~log.stance
    if np.any(swinging):
        assert np.min(log.feet[..., 2][swinging]) > 0.0  # a swing foot is off the ground


@pytest.mark.parametrize("name", ALL)
def test_joints_are_continuous_smooth_and_within_the_limits(logs, name):
    robot, log = logs[name]
    assert np.max(np.abs(np.diff(log.joints, axis=0))) < STEP_BOUND
    assert np.max(np.abs(np.diff(log.joints, 2, axis=0))) < CURVATURE_BOUND
    assert np.max(np.abs(np.diff(log.poses[:, :3, 3], 2, axis=0))) < 1e-4  # m per cycle^2
    if robot is not None:
        for leg in robot.legs:
            assert np.all(robot.within_limits(leg, log.joints[:, leg.index])), leg.name


def test_strider_keeps_one_branch_far_from_the_others(logs):
    """Elbow down (theta4 < 0) and the normal rotator everywhere, and at every cycle each other
    inverse-displacement branch is far away: the trajectory never comes near a branch switch."""
    _, log = logs["strider"]
    assert np.max(log.joints[..., 2]) < -0.5
    np.testing.assert_array_equal(log.feet, np.broadcast_to(np.array(TABLE_3_2), (CYCLES, 3, 3)))
    assert np.all(log.stance) and log.stance_changes.size == 0
    for knee, rotator in (("up", "normal"), ("down", "flipped"), ("up", "flipped")):
        other, status = strider.inverse_displacement(log.poses, log.feet[0], knee=knee, rotator=rotator)
        assert np.all(status == 0)
        per_leg = np.max(np.abs(np.angle(np.exp(1j * (other - log.joints)))), axis=-1)
        assert np.min(per_leg) > 0.5, (knee, rotator)
    # the motion of Sec. 1.1: the body leans toward the edge P2-P3 (-x) and back, and turns
    x = log.poses[:, 0, 3]
    assert x[0] == pytest.approx(0.0) and np.min(x) == pytest.approx(-0.15, abs=1e-6)
    assert log.poses[0, 2, 3] == pytest.approx(1.6)
    yaw = np.arctan2(log.poses[:, 1, 0], log.poses[:, 0, 0])
    assert np.max(yaw) == pytest.approx(0.2, abs=1e-3)


def _support_margin(log, k):
    """Signed distance [m] of the base's ground projection inside the stance feet's triangle."""
    legs = np.flatnonzero(log.stance[k])
    p = log.feet[k, legs, :2]
    c = log.poses[k, :2, 3]
    area = (p[1, 0] - p[0, 0]) * (p[2, 1] - p[0, 1]) - (p[1, 1] - p[0, 1]) * (p[2, 0] - p[0, 0])
    margins = []
    for i in range(3):
        a, b = p[i], p[(i + 1) % 3]
        cross = (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])
        margins.append(math.copysign(1.0, area) * cross / np.linalg.norm(b - a))
    return min(margins)


@pytest.mark.parametrize("name", ["go1", "anymal_c"])
def test_crawl_swings_one_leg_at_a_time_in_order_over_the_support_triangle(logs, name):
    robot, log = logs[name]
    on_ground = log.stance.sum(axis=1)
    assert set(np.unique(on_ground)) == {3, 4}
    # stance changes: lift-off and touchdown of each of the four legs, once each per period
    assert log.stance_changes.size == 8
    np.testing.assert_array_equal(log.stance_changes,
                                  np.flatnonzero(np.any(log.stance[1:] != log.stance[:-1], axis=1)) + 1)
    lifted = [int(np.flatnonzero(~log.stance[k])[0]) for k in log.stance_changes[::2]]
    feet = robot.feet_from_joints(log.joints[0])
    order = [(feet[leg, 1] > 0, feet[leg, 0] > 0) for leg in lifted]  # (left, front)
    assert order == [(True, False), (True, True), (False, False), (False, True)]  # LH LF RH RF
    # a four-feet phase between swings, and statically stable during each swing
    assert np.min(np.diff(log.stance_changes)) >= 50
    three = np.flatnonzero(on_ground == 3)
    assert min(_support_margin(log, k) for k in three[::10]) > 0.02
    # the body walks forward (+x), its feet too: each foot lands stride ahead of where it lifted
    assert log.poses[-1, 0, 3] > log.poses[0, 0, 3] + 0.05
    for leg in range(4):
        ahead = log.feet[-1, leg, 0] - log.feet[0, leg, 0]
        assert ahead == pytest.approx(0.25 * log.poses[0, 2, 3], rel=1e-9)


def test_hexapod_alternates_tripods_with_six_feet_phases(logs):
    robot, log = logs["hexapod"]
    on_ground = log.stance.sum(axis=1)
    assert set(np.unique(on_ground)) == {3, 6}
    feet = robot.feet_from_joints(log.joints[0])
    tripods = {tuple(np.flatnonzero(log.stance[k])) for k in np.flatnonzero(on_ground == 3)}
    assert len(tripods) == 2
    for tripod in tripods:  # two legs on one side (front and hind), the middle one on the other
        sides = sorted(np.sign(feet[list(tripod), 1]))
        assert sides in ([-1, 1, 1], [-1, -1, 1])
    assert log.stance_changes.size == 8  # two periods, two lift-offs and touchdowns each
    three = np.flatnonzero(on_ground == 3)
    assert min(_support_margin(log, k) for k in three[::10]) > 0.05


def test_generators_are_deterministic_and_take_their_parameters(quadrupeds):
    a = gaits.strider_tripod(300, dt=2e-3, period=1.0, sway=0.1)
    b = gaits.strider_tripod(300, dt=2e-3, period=1.0, sway=0.1)
    assert np.array_equal(a.joints, b.joints) and a.dt == 2e-3 and a.period == 1.0
    go1 = quadrupeds["go1"]
    slow = gaits.quadruped_crawl(go1, 500, stride=0.04, lift=0.03)
    assert np.max(slow.feet[..., 2]) == pytest.approx(0.03, rel=1e-3)
    assert np.array_equal(slow.joints, gaits.quadruped_crawl(go1, 500, stride=0.04, lift=0.03).joints)
    single = gaits.quadruped_crawl(go1, 1)
    assert single.n_cycles == 1 and single.stance_changes.size == 0


def test_bad_arguments_raise_clear_value_errors(quadrupeds, hexapod):
    go1 = quadrupeds["go1"]
    for bad in (0, -5, 1.5, True, "10", None):
        with pytest.raises(ValueError, match="n_cycles"):
            gaits.strider_tripod(bad)
        with pytest.raises(ValueError, match="n_cycles"):
            gaits.quadruped_crawl(go1, bad)
    for bad in (0.0, -1e-3, math.nan, math.inf):
        with pytest.raises(ValueError, match="dt"):
            gaits.strider_tripod(10, dt=bad)
        with pytest.raises(ValueError, match="dt"):
            gaits.hexapod_tripod(hexapod, 10, dt=bad)
        with pytest.raises(ValueError, match="period"):
            gaits.quadruped_crawl(go1, 10, period=bad)
    with pytest.raises(ValueError, match="sway"):
        gaits.strider_tripod(10, sway=math.nan)
    with pytest.raises(ValueError, match="stride"):
        gaits.quadruped_crawl(go1, 10, stride=math.nan)
    with pytest.raises(ValueError, match="6 legs"):
        gaits.quadruped_crawl(hexapod, 10)
    with pytest.raises(ValueError, match="needs 6"):
        gaits.hexapod_tripod(go1, 10)
    with pytest.raises(ValueError, match="period / 4"):
        gaits.quadruped_crawl(go1, 10, swing=0.6)
    with pytest.raises(ValueError, match="Robot"):
        gaits.quadruped_crawl("go1", 10)
    with pytest.raises(ValueError, match="feet"):
        gaits.strider_tripod(10, feet=[[0, 0, 0]])
    with pytest.raises(ValueError, match="standing_feet"):
        gaits.quadruped_crawl(go1, 10, standing_feet=np.zeros((3, 3)))
    # a motion out of reach is refused with the cycle named, not returned with NaN
    with pytest.raises(ValueError, match="cycle"):
        gaits.strider_tripod(10, height=1.9)
    with pytest.raises(ValueError, match="cannot reach"):
        gaits.quadruped_crawl(go1, 2000, stride=1.5)
    # too fast for the control rate: the joints would jump between cycles
    with pytest.raises(ValueError, match="rad/s"):
        gaits.strider_tripod(100, period=0.01)
