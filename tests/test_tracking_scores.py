"""The scorer (parloco_gen.tracking_scores) on synthetic estimates whose scores are known: the
truth moved by chosen offsets, excluded masks and verdicts built by hand, so that every score
can come out wrong."""
from __future__ import annotations

import math
import sys
from pathlib import Path

import numpy as np
import pytest

from parloco_gen import Robot, gaits
from parloco_gen.faults import BiasStep, DroppedReading, StuckEncoder, WhiteNoise, inject
from parloco_gen.tracking_scores import score

sys.path.insert(0, str(Path(__file__).resolve().parent / "robots"))
import erd  # noqa: E402

T = 2000


@pytest.fixture(scope="module")
def log():
    return gaits.strider_tripod(T)


def rotated_z(poses, angle):
    """poses with their orientation turned by ``angle`` [rad] about the body's z."""
    c, s = math.cos(angle), math.sin(angle)
    turn = np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])
    out = poses.copy()
    out[:, :3, :3] = poses[:, :3, :3] @ turn
    return out


def test_the_truth_itself_scores_zero(log):
    injected = inject(log.joints, [WhiteNoise(1e-4)], seed=1)
    scores = score(log, injected, log.poses, ~injected.sensor_ok, status=np.zeros(T, int),
                   branch_changed=np.zeros(T, bool), detected=np.zeros(T, bool))
    assert scores.position_max_mm == 0.0 and scores.orientation_max_deg == pytest.approx(0.0, abs=1e-6)
    assert scores.lost == 0 and scores.pose_jumps == 0 and scores.branch_changes == 0
    assert scores.false_alarms == 0 and scores.faults == () and scores.noise_sigma == 1e-4


def test_known_offsets_give_their_errors_and_jumps(log):
    estimate = log.poses.copy()
    estimate[:1000, 0, 3] += 1e-3       # 1 mm
    estimate[1000:, 1, 3] -= 3e-3       # 3 mm (a 3.2 mm change of the error: no jump)
    estimate = rotated_z(estimate, math.radians(0.01))
    estimate[1500:1510, 2, 3] += 0.05   # 50 mm for ten cycles: a jump away and one back
    estimate[1700] = rotated_z(estimate[1700:1701], math.radians(2.0))[0]  # 2 deg for one cycle
    scores = score(log, inject(log.joints, []), estimate, np.zeros((T, 3, 3), bool))
    assert scores.position_median_mm == pytest.approx(2.0, abs=1e-9)  # the mean of 1 and 3 mm
    assert scores.position_max_mm == pytest.approx(math.hypot(3.0, 50.0), abs=1e-6)
    assert scores.orientation_median_deg == pytest.approx(0.01, abs=1e-9)
    assert scores.orientation_max_deg == pytest.approx(2.01, abs=1e-9)
    np.testing.assert_allclose(scores.position_error_mm[[0, 999, 1000]], [1.0, 1.0, 3.0], atol=1e-9)
    assert scores.pose_jumps == 4 and scores.lost == 0 and scores.branch_changes is None
    # thresholds are parameters: a 1 mm threshold also counts the 1 -> 3 mm step
    assert score(log, inject(log.joints, []), estimate, np.zeros((T, 3, 3), bool),
                 jump_mm=1.0).pose_jumps == 5


def test_lost_cycles_are_counted_and_left_out_of_the_errors(log):
    estimate = log.poses.copy()
    estimate[:, 0, 3] += 2e-3
    estimate[100:105] = np.nan
    estimate[200:210, 0, 3] += 1.0  # wrong, but reported lost: not in the errors, no jump
    status = np.zeros(T, int)
    status[200:210] = 4  # NO_CONVERGENCE
    scores = score(log, inject(log.joints, []), estimate, np.zeros((T, 3, 3), bool), status=status)
    assert scores.lost == 15 and scores.pose_jumps == 0
    assert scores.position_max_mm == pytest.approx(2.0, abs=1e-9)
    assert np.all(np.isnan(scores.position_error_mm[100:105])) and np.all(np.isnan(scores.position_error_mm[200:210]))
    branch = np.zeros(T, bool)
    branch[[300, 900]] = True
    assert score(log, inject(log.joints, []), log.poses, np.zeros((T, 3, 3), bool),
                 branch_changed=branch).branch_changes == 2


def test_fault_latencies_and_errors_after_isolation(log):
    faults = [WhiteNoise(1e-4), StuckEncoder(1, 2, 300), BiasStep(0, 1, 800, 0.05),
              DroppedReading(2, 0, 1200, 1300)]
    injected = inject(log.joints, faults, seed=2)
    stuck_onset = injected.onsets[1]
    assert 300 < stuck_onset < 800 and injected.onsets[2:] == (800, 1200)
    excluded = ~injected.sensor_ok
    excluded[stuck_onset + 1:, 1, 2] = True   # stuck: isolated one cycle after its onset
    excluded[802:, 0, 1] = True               # bias: isolated two cycles after its step
    detected = np.zeros(T, bool)
    detected[[stuck_onset + 1, 801]] = True    # the bias detected one cycle after its step
    estimate = log.poses.copy()
    estimate[stuck_onset:stuck_onset + 1, 0, 3] += 0.02   # 20 mm while the stuck reading is used
    estimate[stuck_onset + 1:800, 0, 3] += 4e-4          # 0.4 mm after it is isolated
    estimate[800:802, 1, 3] += 0.006                     # 6 mm while the bias is used
    estimate[802:, 1, 3] += 7e-4                         # 0.7 mm after
    scores = score(log, injected, estimate, excluded, detected=detected)
    stuck, bias, dropped = scores.faults
    assert (stuck.kind, stuck.leg, stuck.joint, stuck.start, stuck.onset) == ("StuckEncoder", 1, 2, 300, stuck_onset)
    assert (stuck.detection, stuck.isolation, stuck.isolated_at) == (1, 1, stuck_onset + 1)
    assert stuck.position_after_mm == pytest.approx(0.4, abs=1e-9)
    assert (bias.detection, bias.isolation, bias.detected_at) == (1, 2, 801)
    assert bias.position_after_mm == pytest.approx(0.7, abs=1e-9)
    assert dropped.kind == "DroppedReading" and dropped.detection is None and dropped.isolation == 0
    assert dropped.position_after_mm == pytest.approx(0.7, abs=1e-9)
    assert scores.false_alarms == 0
    # never isolated or detected: None, and NaN errors after
    late = score(log, injected, estimate, ~injected.sensor_ok)
    assert late.faults[0].isolation is None and late.faults[0].detection is None
    assert math.isnan(late.faults[0].position_after_mm)
    # caught before the 0.05 rad onset: a negative latency
    early = excluded.copy()
    early[310:, 1, 2] = True
    assert score(log, injected, estimate, early).faults[0].isolation == 310 - stuck_onset


def test_false_alarms_are_runs_that_start_on_healthy_readings(log):
    injected = inject(log.joints, [DroppedReading(2, 0, 1200, 1300), BiasStep(1, 1, 1500, 0.1)])
    excluded = ~injected.sensor_ok
    excluded[100:110, 0, 0] = True      # a healthy reading excluded for ten cycles: one event
    excluded[500, 0, 2] = True          # and for one cycle: another
    excluded[1300:1350, 2, 0] = True    # held back after the drop ends: not a false alarm
    excluded[1500:, 1, 1] = True        # the biased reading: right
    excluded[1490:1500, 1, 0] = True    # its neighbour, just before: a false alarm
    scores = score(log, injected, log.poses, excluded)
    assert scores.false_alarms == 3 and scores.false_alarm_cycles == 10 + 1 + 50 + 10
    assert scores.false_alarms_per_1e5 == pytest.approx(3 * 1e5 / T)


def test_swing_legs_are_not_scored_for_false_alarms_or_isolation():
    robot = Robot.from_urdf(erd.urdf_path("go1"))
    log = gaits.quadruped_crawl(robot, T)
    swinging = ~log.stance
    injected = inject(log.joints, [])
    # an estimator that marks every swing leg's readings unused: no false alarm
    scores = score(log, injected, log.poses, np.repeat(swinging[:, :, None], 3, axis=2))
    assert scores.false_alarms == 0 and scores.false_alarm_cycles == 0
    # one that keeps a leg excluded for 5 cycles after its touchdown: one event per touchdown
    excluded = np.repeat(swinging[:, :, None], 3, axis=2)
    touchdowns = log.stance_changes[1::2]
    for k in touchdowns:
        leg = int(np.flatnonzero(swinging[k - 1])[0])
        excluded[k:k + 5, leg, 0] = True
    scores = score(log, injected, log.poses, excluded)
    assert scores.false_alarms == len(touchdowns) and scores.false_alarm_cycles == 5 * len(touchdowns)
    # a stuck encoder on a swinging leg is isolated when the leg is on the ground again
    leg = int(np.flatnonzero(swinging[log.stance_changes[0]])[0])
    start = int(log.stance_changes[0]) + 10
    faulty = inject(log.joints, [StuckEncoder(leg, 1, start)])
    excluded = np.repeat(swinging[:, :, None], 3, axis=2)
    excluded[start:, leg, 1] = True
    assert score(log, faulty, log.poses, excluded).faults[0].isolated_at == log.stance_changes[1]


def test_table_has_one_line_per_score(log):
    injected = inject(log.joints, [WhiteNoise(1e-4), BiasStep(0, 1, 800, 0.05)], seed=4)
    excluded = ~injected.sensor_ok
    excluded[801:, 0, 1] = True
    detected = np.zeros(T, bool)
    detected[801] = True
    scores = score(log, injected, log.poses, excluded, status=np.zeros(T, int),
                   branch_changed=np.zeros(T, bool), detected=detected)
    lines = scores.table().splitlines()
    assert len(lines) == 6 + 1 and str(scores) == scores.table()
    assert "position error [mm]" in lines[1] and "orientation error [deg]" in lines[2]
    assert "lost" in lines[3] and "branch_changed 0" in lines[4] and "false alarms" in lines[5]
    assert "BiasStep(leg 0, joint 1, start 800)" in lines[6] and "detected +1 cycles" in lines[6]
    assert "isolated +1 cycles" in lines[6] and "1.0e-04" in lines[0]


def test_bad_inputs_raise_value_error(log):
    injected = inject(log.joints, [])
    ok = np.zeros((T, 3, 3), bool)
    with pytest.raises(ValueError, match="pose"):
        score(log, injected, log.poses[:-1], ok)
    with pytest.raises(ValueError, match="excluded"):
        score(log, injected, log.poses, ok[:, :2])
    with pytest.raises(ValueError, match="status"):
        score(log, injected, log.poses, ok, status=np.zeros(T - 1))
    with pytest.raises(ValueError, match="detected"):
        score(log, injected, log.poses, ok, detected=np.zeros((T, 2), bool))
    with pytest.raises(ValueError, match="injected"):
        score(log, inject(log.joints[:10], []), log.poses, ok)
    with pytest.raises(ValueError, match="GaitLog"):
        score(log.joints, injected, log.poses, ok)
    with pytest.raises(ValueError, match="jump"):
        score(log, injected, log.poses, ok, jump_mm=math.nan)


def least_squares_estimate(robot, log, readings):
    """Each cycle's pose by the stance least squares of the package (not a tracker): the
    stance legs' readings against their feet where they touched down."""
    pose = np.full((log.n_cycles, 4, 4), np.nan)
    status = np.zeros(log.n_cycles, int)
    for stance in {tuple(np.flatnonzero(row)) for row in log.stance}:
        rows = np.flatnonzero(np.all(log.stance == np.isin(np.arange(log.n_legs), stance), axis=1))
        fit = robot.least_squares_pose(readings[rows], stance, log.feet[rows][:, list(stance)])
        pose[rows], status[rows] = fit.pose, fit.status
    return pose, status


def test_a_least_squares_estimate_of_a_crawl_scores_zero_clean_and_small_with_noise():
    """End to end on a real estimate: exact readings give the truth back (to 1e-9 mm), encoder
    noise of 1e-4 rad a pose error of hundredths of a millimetre, and neither a jump."""
    robot = Robot.from_urdf(erd.urdf_path("go1"))
    log = gaits.quadruped_crawl(robot, T)
    clean = inject(log.joints, [])
    pose, status = least_squares_estimate(robot, log, clean.readings)
    scores = score(log, clean, pose, ~clean.sensor_ok, status=status)
    assert scores.lost == 0 and scores.position_max_mm < 1e-9 and scores.orientation_max_deg < 1e-9
    noisy = inject(log.joints, [WhiteNoise(1e-4)], seed=5)
    pose, status = least_squares_estimate(robot, log, noisy.readings)
    scores = score(log, noisy, pose, ~noisy.sensor_ok, status=status)
    assert scores.lost == 0 and scores.pose_jumps == 0 and scores.false_alarms == 0
    assert 0.005 < scores.position_median_mm < 0.1 and scores.position_max_mm < 0.5
    assert 0.0005 < scores.orientation_median_deg < 0.05
