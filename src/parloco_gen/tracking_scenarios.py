"""The tracker on simulated gaits with injected faults: the scenarios of docs/tracking.md.

One concept: run the fault-tolerant tracker (:mod:`parloco_gen._tracker`) over a
:class:`parloco_gen.gaits.GaitLog` with readings from :func:`parloco_gen.faults.inject`, and
score it (:func:`parloco_gen.tracking_scores.score`). Used by tests/test_tracking_scenarios.py,
bench/bench_tracker.py and examples/tracking.py; every scenario is deterministic.
"""
from __future__ import annotations

from dataclasses import dataclass, replace
from typing import Optional

import numpy as np

from . import faults as fault_specs
from .faults import InjectedReadings, inject
from .gaits import GaitLog
from .tracking_scores import TrackingScores, score

NOISE = 1e-4  # rad: the encoder noise of the noisy scenarios (a 14-bit encoder's count is 3.8e-4)


def make_tracker(log: GaitLog, robot=None, settings=None):
    """The tracker for a log: STriDER's (``robot`` None) on the log's feet, else
    ``robot.tracker`` on the stance and feet of the log's first cycle."""
    if robot is None:
        from . import strider
        return strider.Tracker(feet=log.feet[0], settings=settings)
    legs = tuple(int(k) for k in np.flatnonzero(log.stance[0]))
    return robot.tracker(legs, feet=log.feet[0][list(legs)], settings=settings)


def track(log: GaitLog, injected: InjectedReadings, robot=None, settings=None, tracker=None):
    """The tracker's run over the log (one C loop): the log's stance per cycle and its feet
    (a foot that touches down is given where it lands). Returns the
    :class:`parloco_gen._tracker.TrackerRun`."""
    if tracker is None:
        tracker = make_tracker(log, robot, settings)
    readings = np.where(injected.sensor_ok, injected.readings, 0.0)
    if robot is None:
        return tracker.run(readings, injected.sensor_ok)
    return tracker.run(readings, injected.sensor_ok, stance_log=log.stance, feet_log=log.feet)


def scored(log: GaitLog, injected: InjectedReadings, run, name: str) -> TrackingScores:
    scores = score(log, injected, run.pose, run.excluded, status=run.status, branch_changed=run.branch_changed,
                   detected=run.fault_detected)
    return replace(scores, name=name)


@dataclass(frozen=True)
class Scenario:
    """One scored scenario: ``label``, the injected readings, the tracker's run and the scores."""

    label: str
    injected: InjectedReadings
    run: object
    scores: TrackingScores


def _stance_reading(log: GaitLog, cycle: int, rank: int, joint: int) -> tuple:
    """(leg, joint) of the rank-th leg in stance at ``cycle`` (a reading the tracker uses)."""
    legs = np.flatnonzero(log.stance[cycle])
    return int(legs[rank % len(legs)]), joint


def fault_scenarios(log: GaitLog, noise: float = NOISE) -> list:
    """(label, fault specs) of the standard scenarios on this log: no fault; encoder noise;
    a 0.05 rad bias step; a stuck encoder; a dropped reading; a bias then a stuck encoder on
    another leg while the first is active, with noise."""
    n = log.n_cycles
    quarter, half = n // 4, n // 2
    leg_a, joint_a = _stance_reading(log, quarter, 0, 2)
    leg_b, joint_b = _stance_reading(log, quarter, 1, 1)
    leg_c, joint_c = _stance_reading(log, quarter, 2, 0)
    leg_d, joint_d = _stance_reading(log, half, 1, 2)
    if leg_d == leg_a:
        leg_d, joint_d = _stance_reading(log, half, 2, 2)
    return [
        ("no faults, no noise", []),
        (f"noise {noise:.0e} rad", [fault_specs.WhiteNoise(noise)]),
        ("bias 0.05 rad", [fault_specs.BiasStep(leg_a, joint_a, quarter, 0.05)]),
        ("stuck encoder", [fault_specs.StuckEncoder(leg_b, joint_b, quarter)]),
        ("dropped reading", [fault_specs.DroppedReading(leg_c, joint_c, quarter, half)]),
        (f"bias, then stuck, noise {noise:.0e}",
         [fault_specs.WhiteNoise(noise), fault_specs.BiasStep(leg_a, joint_a, quarter, 0.05),
          fault_specs.StuckEncoder(leg_d, joint_d, half)]),
    ]


def evaluate(log: GaitLog, robot=None, noise: float = NOISE, seed: int = 0, settings=None,
             labels: Optional[list] = None) -> list:
    """Every standard scenario on ``log`` (or those whose label is in ``labels``): a list of
    :class:`Scenario`."""
    out = []
    for label, specs in fault_scenarios(log, noise):
        if labels is not None and label not in labels:
            continue
        injected = inject(log.joints, specs, seed=seed)
        run = track(log, injected, robot, settings)
        out.append(Scenario(label, injected, run, scored(log, injected, run, f"{log.name}: {label}")))
    return out
