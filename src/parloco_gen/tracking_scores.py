"""Scoring a state estimate against the truth of a simulated gait (the targets of issue 14).

:func:`score` compares what an estimator (a tracker) produced over a :class:`GaitLog` fed
with :func:`parloco_gen.faults.inject`'s readings against the log's truth and the injected
faults, and returns a :class:`TrackingScores` whose ``table()`` prints one line per score.

Definitions (cycles are the log's rows; "valid" cycles are those with status OK and a finite
pose; the others are lost estimates):

- pose error: position |p_est - p_true| [mm]; orientation: the angle of R_true^T R_est [deg].
- a fault's detection: the first cycle at or after its start at which ``detected`` is True;
  its isolation: the first cycle at or after its start at which its reading is excluded while
  its leg is in stance. Both are reported as cycles counted from the fault's onset
  (:attr:`parloco_gen.faults.InjectedReadings.onsets`): 0 is the onset's own cycle, negative
  means before it (a stuck encoder caught while less than the onset threshold off).
- error after isolation: the largest pose error over the valid cycles from the isolation to
  the next start of another fault (or the fault's own stop, or the end of the log).
- false alarm: a run of consecutive cycles in which a reading of a stance leg is excluded,
  whose first cycle is a healthy reading (sensor_ok True and no fault active on it); a run
  that starts while the reading was affected and continues after the fault ended (a tracker
  waiting before it takes the reading back) is not one. Counted as events, per 1e5 cycles.
- assembly-mode jumps: the cycles with ``branch_changed`` True, and the pose jumps: cycles at
  which the pose error changes, from the previous valid cycle, by more than ``jump_mm`` in
  position or ``jump_deg`` in orientation (the estimate moved to another assembly mode, or
  lost its track, while the truth moved smoothly).
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Optional

import numpy as np

from .faults import DroppedReading, InjectedReadings, WhiteNoise
from .gaits import GaitLog

__all__ = ["FaultScore", "TrackingScores", "score", "JUMP_MM", "JUMP_DEG"]

#: Default pose-jump thresholds: an estimate whose error changes by more than this between two
#: consecutive cycles has jumped (a 1 kHz tracker's error changes smoothly, by micrometres).
JUMP_MM = 10.0
JUMP_DEG = 1.0


@dataclass(frozen=True)
class FaultScore:
    """The scores of one injected fault (not noise). ``kind``: the spec's class name;
    ``leg``, ``joint``, ``start``, ``onset`` as the spec and the injection; ``detected_at`` /
    ``isolated_at``: absolute cycles or None; ``detection`` / ``isolation``: cycles from the
    onset (None if never, or if the fault has no onset); ``position_after_mm`` /
    ``orientation_after_deg``: the largest error after the isolation (NaN if not isolated or
    no valid cycle follows). A dropped reading is reported by ``sensor_ok``, so its
    ``detection`` is None; its isolation is when the estimator stopped using it."""

    kind: str
    leg: int
    joint: int
    start: int
    onset: Optional[int]
    detected_at: Optional[int]
    isolated_at: Optional[int]
    detection: Optional[int]
    isolation: Optional[int]
    position_after_mm: float
    orientation_after_deg: float


@dataclass(frozen=True)
class TrackingScores:
    """The scores of one run (see the module docstring for the definitions).

    Pose errors: ``position_error_mm`` and ``orientation_error_deg`` (T,) per cycle (NaN where
    lost), their ``*_median`` and ``*_max`` over the valid cycles (NaN if none). Faults:
    ``faults`` (one :class:`FaultScore` per fault that is not noise). False alarms:
    ``false_alarms`` (events), ``false_alarm_cycles`` (excluded healthy reading-cycles) and
    ``false_alarms_per_1e5`` (events per 1e5 cycles). Jumps: ``branch_changes`` (None when
    not given), ``pose_jumps`` with the thresholds ``jump_mm`` and ``jump_deg``. ``lost``: the
    cycles with status != OK or a non-finite pose. ``noise_sigma`` [rad], ``n_cycles``, ``name``.
    """

    name: str
    n_cycles: int
    noise_sigma: float
    position_error_mm: np.ndarray
    orientation_error_deg: np.ndarray
    position_median_mm: float
    position_max_mm: float
    orientation_median_deg: float
    orientation_max_deg: float
    faults: tuple
    false_alarms: int
    false_alarm_cycles: int
    false_alarms_per_1e5: float
    branch_changes: Optional[int]
    pose_jumps: int
    jump_mm: float
    jump_deg: float
    lost: int

    def table(self) -> str:
        """The scores as text, one line per score (errors in mm and degrees)."""
        lines = [f"{self.name}: {self.n_cycles} cycles, encoder noise sigma {self.noise_sigma:.1e} rad",
                 f"  position error [mm]            median {self.position_median_mm:.4f}  "
                 f"max {self.position_max_mm:.4f}",
                 f"  orientation error [deg]        median {self.orientation_median_deg:.5f}  "
                 f"max {self.orientation_max_deg:.5f}",
                 f"  lost estimates (status != OK)  {self.lost}",
                 f"  assembly-mode jumps            branch_changed "
                 f"{'n/a' if self.branch_changes is None else self.branch_changes}, pose jumps "
                 f"{self.pose_jumps} (> {self.jump_mm:g} mm or > {self.jump_deg:g} deg between cycles)",
                 f"  false alarms                   {self.false_alarms} events "
                 f"({self.false_alarms_per_1e5:.2f} per 1e5 cycles), {self.false_alarm_cycles} reading-cycles"]
        for number, fault in enumerate(self.faults, start=1):
            lines.append(
                f"  fault {number} {fault.kind}(leg {fault.leg}, joint {fault.joint}, start {fault.start}): "
                f"onset {_cycle(fault.onset)}, detected {_latency(fault.detection)}, isolated "
                f"{_latency(fault.isolation)}, after isolation max {fault.position_after_mm:.4f} mm "
                f"/ {fault.orientation_after_deg:.5f} deg")
        return "\n".join(lines)

    def __str__(self) -> str:
        return self.table()


def _cycle(value: Optional[int]) -> str:
    return "never" if value is None else f"cycle {value}"


def _latency(value: Optional[int]) -> str:
    return "n/a" if value is None else f"{value:+d} cycles"


def score(log: GaitLog, injected: InjectedReadings, pose, excluded, status=None,
          branch_changed=None, detected=None, jump_mm: float = JUMP_MM,
          jump_deg: float = JUMP_DEG) -> TrackingScores:
    """Score an estimate of ``log`` made from ``injected``'s readings.

    ``pose`` (T, 4, 4): the estimated o_T_b per cycle (NaN allowed where lost); ``excluded``
    (T, n_legs, 3) bool: the readings the estimator did not use; ``status`` (T,) int
    (0 = :attr:`parloco_gen.Status.OK`; default: OK wherever the pose is finite);
    ``branch_changed`` (T,) bool: the estimator reported an assembly-mode change;
    ``detected`` (T,) bool: it reported a fault verdict that cycle (default: none given, so
    no detection is scored). ``jump_mm``, ``jump_deg``: the pose-jump thresholds. ValueError
    for shapes that do not match the log.
    """
    if not isinstance(log, GaitLog) or not isinstance(injected, InjectedReadings):
        raise ValueError("score needs a parloco_gen.gaits.GaitLog and a parloco_gen.faults.InjectedReadings")
    t, n = log.n_cycles, log.n_legs
    if injected.readings.shape != (t, n, 3):
        raise ValueError(f"injected readings have shape {injected.readings.shape}, the log ({t}, {n}, 3)")
    estimate = _array("pose", pose, (t, 4, 4), np.float64)
    excluded = _array("excluded", excluded, (t, n, 3), bool)
    finite = np.all(np.isfinite(estimate.reshape(t, 16)), axis=1)
    status = np.zeros(t, dtype=np.int64) if status is None else _array("status", status, (t,), np.int64)
    valid = finite & (status == 0)
    changed = None if branch_changed is None else _array("branch_changed", branch_changed, (t,), bool)
    verdicts = None if detected is None else _array("detected", detected, (t,), bool)
    if not (jump_mm > 0.0 and jump_deg > 0.0):
        raise ValueError("jump_mm and jump_deg must be > 0")

    position_vector = np.where(valid[:, None], estimate[:, :3, 3] - log.poses[:, :3, 3], np.nan)
    position = 1e3 * np.linalg.norm(position_vector, axis=1)
    relative = np.einsum("tji,tjk->tik", log.poses[:, :3, :3], np.where(valid[:, None, None],
                                                                         estimate[:, :3, :3], np.nan))
    orientation = np.degrees(_rotation_angle(relative))

    fault_scores = []
    specs = injected.faults
    starts = [spec.start for spec in specs if not isinstance(spec, WhiteNoise)]
    for spec, onset in zip(specs, injected.onsets):
        if isinstance(spec, WhiteNoise):
            continue
        detected_at = None
        if verdicts is not None and not isinstance(spec, DroppedReading):
            detected_at = _first(verdicts[spec.start:], spec.start)
        used = excluded[:, spec.leg, spec.joint] & log.stance[:, spec.leg]
        isolated_at = _first(used[spec.start:], spec.start)
        after_mm = after_deg = math.nan
        if isolated_at is not None:
            end = min([s for s in starts if s > isolated_at] + [t])
            if isinstance(spec, DroppedReading) and spec.stop is not None:
                end = min(end, spec.stop)
            window = valid[isolated_at:end]
            if np.any(window):
                after_mm = float(np.max(position[isolated_at:end][window]))
                after_deg = float(np.max(orientation[isolated_at:end][window]))
        fault_scores.append(FaultScore(
            kind=type(spec).__name__, leg=spec.leg, joint=spec.joint, start=spec.start, onset=onset,
            detected_at=detected_at, isolated_at=isolated_at,
            detection=None if detected_at is None or onset is None else detected_at - onset,
            isolation=None if isolated_at is None or onset is None else isolated_at - onset,
            position_after_mm=after_mm, orientation_after_deg=after_deg))

    # false alarms: runs of excluded stance readings that begin on a healthy reading
    watched = excluded & log.stance[:, :, None]
    begins = watched & ~np.concatenate([np.zeros((1, n, 3), dtype=bool), watched[:-1]])
    healthy = injected.sensor_ok & ~injected.affected
    false_alarms = int(np.sum(begins & healthy))
    false_alarm_cycles = int(np.sum(watched & healthy))

    return TrackingScores(
        name=log.name, n_cycles=t, noise_sigma=injected.noise_sigma,
        position_error_mm=_read_only(position), orientation_error_deg=_read_only(orientation),
        position_median_mm=_stat(np.median, position[valid]), position_max_mm=_stat(np.max, position[valid]),
        orientation_median_deg=_stat(np.median, orientation[valid]),
        orientation_max_deg=_stat(np.max, orientation[valid]),
        faults=tuple(fault_scores), false_alarms=false_alarms, false_alarm_cycles=false_alarm_cycles,
        false_alarms_per_1e5=false_alarms * 1e5 / t,
        branch_changes=None if changed is None else int(np.sum(changed)),
        pose_jumps=_pose_jumps(position_vector, log.poses[:, :3, :3], estimate[:, :3, :3], valid,
                               jump_mm, jump_deg),
        jump_mm=float(jump_mm), jump_deg=float(jump_deg), lost=int(np.sum(~valid)))


def _array(name: str, value, shape: tuple, dtype) -> np.ndarray:
    try:
        array = np.asarray(value, dtype=dtype)
    except (TypeError, ValueError) as exc:
        raise ValueError(f"{name} must be an array of shape {shape}: {exc}") from None
    if array.shape != shape:
        raise ValueError(f"{name} must have shape {shape} (one row per cycle of the log), got {array.shape}")
    return array


def _first(mask: np.ndarray, offset: int) -> Optional[int]:
    return offset + int(np.argmax(mask)) if np.any(mask) else None


def _stat(function, values: np.ndarray) -> float:
    return float(function(values)) if values.size else math.nan


def _read_only(array: np.ndarray) -> np.ndarray:
    array.flags.writeable = False
    return array


def _rotation_angle(rotations: np.ndarray) -> np.ndarray:
    """The angle [rad] of each rotation (..., 3, 3), accurate near 0 (atan2 of the axis part)."""
    skew = np.stack([rotations[..., 2, 1] - rotations[..., 1, 2], rotations[..., 0, 2] - rotations[..., 2, 0],
                     rotations[..., 1, 0] - rotations[..., 0, 1]], axis=-1)
    trace = rotations[..., 0, 0] + rotations[..., 1, 1] + rotations[..., 2, 2]
    return np.arctan2(0.5 * np.linalg.norm(skew, axis=-1), 0.5 * (trace - 1.0))


def _pose_jumps(position_vector, true_rotations, estimated_rotations, valid, jump_mm, jump_deg) -> int:
    cycles = np.flatnonzero(valid)
    if cycles.size < 2:
        return 0
    error = position_vector[cycles]
    moved = 1e3 * np.linalg.norm(np.diff(error, axis=0), axis=1)
    rotation_error = np.einsum("tji,tjk->tik", true_rotations[cycles], estimated_rotations[cycles])
    turned = np.degrees(_rotation_angle(np.einsum("tji,tjk->tik", rotation_error[:-1], rotation_error[1:])))
    return int(np.sum((moved > jump_mm) | (turned > jump_deg)))
