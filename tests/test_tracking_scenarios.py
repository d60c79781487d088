"""The tracker on the simulated gaits with injected faults (parloco_gen.tracking_scenarios):
the issue's targets on shorter logs than make bench's 1e5 cycles, every scenario scored by
parloco_gen.tracking_scores against the gaits' truth."""
from __future__ import annotations

import numpy as np
import pytest

from parloco_gen import gaits, tracking_scenarios
from parloco_gen.example_robots import shipped_path, urdf_path
from parloco_gen.robot import Robot

CYCLES = 6000


@pytest.fixture(scope="module", params=["strider", "go1", "hexapod"])
def scenarios(request):
    if request.param == "strider":
        log, robot = gaits.strider_tripod(CYCLES), None
    elif request.param == "go1":
        robot = Robot.from_urdf(urdf_path("go1"))
        log = gaits.quadruped_crawl(robot, CYCLES)
    else:
        robot = Robot.from_urdf(shipped_path("hexapod.urdf"))
        log = gaits.hexapod_tripod(robot, CYCLES)
    return request.param, {s.label: s for s in tracking_scenarios.evaluate(log, robot)}


def test_no_jump_no_lost_estimate_no_false_alarm(scenarios):
    name, by_label = scenarios
    for scenario in by_label.values():
        scores = scenario.scores
        assert scores.pose_jumps == 0 and scores.branch_changes == 0, (name, scenario.label)
        assert scores.false_alarms == 0, (name, scenario.label)
        # no estimate lost without a fault; with one, only the cycles of a pending isolation whose
        # candidates disagree on the pose are flagged (NO_SOLUTION), and every other is accurate
        assert scores.lost == 0 or scenario.injected.faults, (name, scenario.label)
        assert scores.lost <= 0.15 * CYCLES, (name, scenario.label)
        # (a stuck reading creeping up below the tolerance, 3.6 mm on STriDER, moves the pose
        # before it is caught)
        assert scores.position_max_mm < 4.0 and scores.orientation_max_deg < 0.5, (name, scenario.label)
    clean = by_label["no faults, no noise"].scores
    assert clean.position_max_mm < 1e-6 and clean.orientation_max_deg < 1e-6
    noisy = by_label[f"noise {tracking_scenarios.NOISE:.0e} rad"].scores
    assert noisy.position_max_mm < 1.0 and noisy.orientation_max_deg < 0.1


def test_faults_detected_isolated_and_worked_around(scenarios):
    name, by_label = scenarios
    bias = by_label["bias 0.05 rad"].scores.faults[0]
    assert bias.detection is not None and bias.detection <= 2, name
    assert bias.isolation is not None and bias.isolation <= 10, name
    assert bias.position_after_mm < 1.0 and bias.orientation_after_deg < 0.1
    stuck = by_label["stuck encoder"].scores.faults[0]
    assert stuck.isolation is not None and stuck.isolation <= 2, name
    assert stuck.position_after_mm < 1.0 and stuck.orientation_after_deg < 0.1
    dropped = by_label["dropped reading"].scores.faults[0]
    assert dropped.isolation == 0 and dropped.position_after_mm < 1e-6
    second = by_label[f"bias, then stuck, noise {tracking_scenarios.NOISE:.0e}"].scores.faults
    assert second[0].detection is not None and second[0].detection <= 2
    assert second[0].isolation is not None  # to the right joint (a wrong one would be a false alarm)


def test_the_picture_draws_every_series(scenarios):
    pytest.importorskip("matplotlib")
    import matplotlib

    matplotlib.use("Agg")
    from parloco_gen import plot

    name, by_label = scenarios
    scenario = by_label["bias 0.05 rad"]
    figure = plot.tracking(scenario.scores, scenario.run, np.ones(CYCLES), title=name)
    assert [ax.get_gid() for ax in figure.axes if ax.get_gid()] == ["error", "case", "faults", "time"]
    case = figure.axes[1].lines[0].get_ydata()
    assert case[0] > case[-1]  # the faulty reading left out
