"""Encoder fault injection: turn a gait's true joint angles into the readings a tracker sees.

Fault specs are small frozen dataclasses; :func:`inject` applies a list of them to true
joints (T, n_legs, 3) [rad] (e.g. :attr:`parloco_gen.gaits.GaitLog.joints`) and returns the
readings with the ground truth a scorer needs (:class:`InjectedReadings`). Cycles are the
control cycles of the log (0-based row indices); legs are row indices of the leg axis (for a
Robot: ``robot.legs`` order; for STriDER leg i + 1 is row i); joints 0, 1, 2 base to foot.

- :class:`WhiteNoise`: Gaussian noise of ``sigma`` [rad] on every reading from ``start`` on.
- :class:`BiasStep`: ``bias`` [rad] added to one reading from ``start`` on.
- :class:`StuckEncoder`: one reading holds its value of cycle ``start`` from then on.
- :class:`DroppedReading`: one reading missing over [start, stop): ``sensor_ok`` False and
  the reading NaN (the encoder's driver reports the loss).

Faults apply in this order: every noise first (each WhiteNoise draws from one seeded
generator, in list order), then the bias steps, stuck encoders and dropped readings in list
order, so a second fault on a joint acts on what the first left (a stuck encoder holds a
biased or noisy value). Several faults may be active at once (a second fault while the first
is active).
"""
from __future__ import annotations

import math
import numbers
from dataclasses import dataclass, field
from typing import Optional, Sequence, Union

import numpy as np

__all__ = ["StuckEncoder", "BiasStep", "WhiteNoise", "DroppedReading", "InjectedReadings",
           "inject", "ONSET_THRESHOLD"]

#: A stuck encoder's fault is scored from the first cycle its reading is this far [rad] off
#: the truth (the issue's target: "within 2 cycles of its reading being 0.05 rad off").
ONSET_THRESHOLD = 0.05


def _index(name: str, value) -> int:
    if isinstance(value, bool) or not isinstance(value, numbers.Integral) or value < 0:
        raise ValueError(f"{name} must be an integer >= 0, got {value!r}")
    return int(value)


def _finite(name: str, value) -> float:
    try:
        number = float(value)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be a number, got {value!r}") from None
    if not math.isfinite(number):
        raise ValueError(f"{name} must be finite, got {value!r}")
    return number


class _OneReading:
    """A fault on one reading: ``leg`` (row), ``joint`` (0-2), from cycle ``start``."""

    leg: int
    joint: int
    start: int

    def _check_reading(self) -> None:
        object.__setattr__(self, "leg", _index("leg", self.leg))
        object.__setattr__(self, "joint", _index("joint", self.joint))
        object.__setattr__(self, "start", _index("start", self.start))
        if self.joint > 2:
            raise ValueError(f"joint must be 0, 1 or 2, got {self.joint}")


@dataclass(frozen=True)
class StuckEncoder(_OneReading):
    """From cycle ``start`` on, the reading of ``joint`` of ``leg`` keeps its value of cycle
    ``start`` (what the encoder read then, noise included)."""

    leg: int
    joint: int
    start: int

    def __post_init__(self):
        self._check_reading()


@dataclass(frozen=True)
class BiasStep(_OneReading):
    """From cycle ``start`` on, ``bias`` [rad] is added to the reading of ``joint`` of ``leg``."""

    leg: int
    joint: int
    start: int
    bias: float

    def __post_init__(self):
        self._check_reading()
        object.__setattr__(self, "bias", _finite("bias", self.bias))


@dataclass(frozen=True)
class DroppedReading(_OneReading):
    """Over cycles [``start``, ``stop``) (``stop`` None: to the end) the reading of ``joint``
    of ``leg`` is missing: ``sensor_ok`` False and the reading NaN."""

    leg: int
    joint: int
    start: int
    stop: Optional[int] = None

    def __post_init__(self):
        self._check_reading()
        if self.stop is not None:
            object.__setattr__(self, "stop", _index("stop", self.stop))
            if self.stop <= self.start:
                raise ValueError(f"stop must be > start ({self.start}), got {self.stop}")


@dataclass(frozen=True)
class WhiteNoise:
    """Independent Gaussian noise of standard deviation ``sigma`` [rad] on every reading from
    cycle ``start`` on."""

    sigma: float
    start: int = 0

    def __post_init__(self):
        sigma = _finite("sigma", self.sigma)
        if sigma < 0.0:
            raise ValueError(f"sigma must be >= 0, got {self.sigma!r}")
        object.__setattr__(self, "sigma", sigma)
        object.__setattr__(self, "start", _index("start", self.start))


Fault = Union[StuckEncoder, BiasStep, DroppedReading, WhiteNoise]


@dataclass(frozen=True)
class InjectedReadings:
    """What :func:`inject` returns; arrays (T, n_legs, 3) unless stated, read-only.

    - ``readings`` [rad]: the encoder readings (NaN where dropped).
    - ``sensor_ok`` bool: False where a reading was dropped (what the driver reports).
    - ``faulty`` bool (ground truth): a bias or stuck fault makes the reading differ from what
      a healthy encoder would read (the truth plus the noise). Dropped readings are not
      ``faulty`` (``sensor_ok`` reports them); a stuck encoder is not ``faulty`` at its
      ``start`` (it still reads that cycle's value).
    - ``affected`` bool: a bias, stuck or dropped fault is active on the reading (whether or
      not its value happens to be right): a scorer does not call its exclusion a false alarm.
    - ``faults``: the specs, in the order given; ``onsets``: per fault the cycle it is scored
      from (None if never): the step for a bias, the loss for a dropped reading, the start of
      a noise, and for a stuck encoder the first cycle its reading is >= ``onset_threshold``
      [rad] off the truth.
    - ``noise_sigma`` [rad]: the root sum of squares of the noises' sigmas (0 without noise);
      ``seed``: the noise generator's seed; ``onset_threshold`` [rad]: the stuck encoders'
      onset threshold used; ``truth``: the true joints given to :func:`inject`.
    """

    readings: np.ndarray
    sensor_ok: np.ndarray
    faulty: np.ndarray
    affected: np.ndarray
    faults: tuple
    onsets: tuple
    noise_sigma: float
    seed: int
    onset_threshold: float = ONSET_THRESHOLD
    truth: np.ndarray = field(repr=False, default=None)  # type: ignore[assignment]

    def __post_init__(self):
        for name in ("readings", "sensor_ok", "faulty", "affected", "truth"):
            getattr(self, name).flags.writeable = False


def inject(joints, faults: Union[Fault, Sequence[Fault]] = (), seed: int = 0,
           onset_threshold: float = ONSET_THRESHOLD) -> InjectedReadings:
    """The readings of ``joints`` (T, n_legs, 3) [rad, the truth] under ``faults`` (one spec or
    a sequence; see the module docstring for the order they act in), with noise drawn from
    ``numpy.random.default_rng(seed)``. ValueError for a bad shape, NaN/inf joints, a fault
    whose leg is out of range, or a non-spec in ``faults``."""
    truth = np.array(joints, dtype=np.float64)
    if truth.ndim != 3 or truth.shape[-1] != 3 or truth.shape[0] < 1 or truth.shape[1] < 1:
        raise ValueError(f"joints must have shape (T, n_legs, 3), got {truth.shape}")
    if not np.all(np.isfinite(truth)):
        raise ValueError("joints contains NaN or inf")
    specs = (faults,) if isinstance(faults, (StuckEncoder, BiasStep, DroppedReading, WhiteNoise)) \
        else tuple(faults)
    n_cycles, n_legs, _ = truth.shape
    for spec in specs:
        if not isinstance(spec, (StuckEncoder, BiasStep, DroppedReading, WhiteNoise)):
            raise ValueError(f"faults must be StuckEncoder, BiasStep, DroppedReading or WhiteNoise, "
                             f"got {spec!r}")
        if not isinstance(spec, WhiteNoise) and spec.leg >= n_legs:
            raise ValueError(f"{spec!r}: leg must be < {n_legs}")
    seed = _index("seed", seed)
    onset_threshold = _finite("onset_threshold", onset_threshold)

    rng = np.random.default_rng(seed)
    healthy = truth.copy()
    variance = 0.0
    for spec in specs:
        if isinstance(spec, WhiteNoise):
            noise = rng.normal(0.0, spec.sigma, truth.shape) if spec.sigma > 0.0 else np.zeros(truth.shape)
            healthy[spec.start:] += noise[spec.start:]
            variance += spec.sigma ** 2
    readings = healthy.copy()
    sensor_ok = np.ones(truth.shape, dtype=bool)
    affected = np.zeros(truth.shape, dtype=bool)
    onsets: list = []
    for spec in specs:
        if isinstance(spec, WhiteNoise):
            onsets.append(spec.start if spec.start < n_cycles else None)
            continue
        window = slice(spec.start, spec.stop if isinstance(spec, DroppedReading) else None)
        column = (window, spec.leg, spec.joint)
        affected[column] = True
        onset: Optional[int] = spec.start if spec.start < n_cycles else None
        if isinstance(spec, BiasStep):
            readings[column] += spec.bias
        elif isinstance(spec, StuckEncoder):
            if onset is not None:
                readings[column] = readings[spec.start, spec.leg, spec.joint]
                off = np.abs(readings[column] - truth[column]) >= onset_threshold
                onset = spec.start + int(np.argmax(off)) if np.any(off) else None
        else:
            readings[column] = np.nan
            sensor_ok[column] = False
        onsets.append(onset)
    faulty = affected & sensor_ok & (readings != healthy)
    return InjectedReadings(readings=readings, sensor_ok=sensor_ok, faulty=faulty, affected=affected,
                            faults=specs, onsets=tuple(onsets), noise_sigma=math.sqrt(variance),
                            seed=seed, onset_threshold=onset_threshold, truth=truth)
