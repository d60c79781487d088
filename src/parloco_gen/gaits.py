"""Ground-truth stance trajectories: simulated gaits sampled at a control rate (1 kHz default).

Each generator returns a :class:`GaitLog`: for every control cycle k (time k * dt) the true
body pose, the true joint angles, which feet are on the ground and where every foot is. They
are what a state estimator (a tracker fed with encoder readings, see
:mod:`parloco_gen.faults`) is scored against (:mod:`parloco_gen.tracking_scores`).

- :func:`strider_tripod`: STriDER in triple stance, all three feet fixed, the body moving
  through the posture changes of one step of its tripedal gait (thesis Sec. 1.1, Fig. 1.2).
- :func:`quadruped_crawl`: a statically stable crawl of any four-legged :class:`Robot`.
- :func:`hexapod_tripod`: the alternating-tripod gait of any six-legged :class:`Robot`.

Frames and units: the world frame has z up and the ground at z = 0; ``poses`` are o_T_b, the
body (base link) frame in the world, metres; joint angles in radians. Every trajectory is
smooth (C2: positions from quintic smoothsteps and sinusoids), so the joints change by small
amounts from one cycle to the next; each generator checks that (no branch switch) and that
every angle stays within the robot's joint limits, and raises ValueError when the requested
motion leaves the workspace or the limits. Generators are deterministic in their arguments.
"""
from __future__ import annotations

import math
import numbers
from dataclasses import dataclass, field
from typing import Optional

import numpy as np

from . import strider
from ._errors import Status
from .robot import Robot

__all__ = ["GaitLog", "strider_tripod", "quadruped_crawl", "hexapod_tripod", "standing_feet",
           "MAX_JOINT_RATE"]

#: The fastest joint rate [rad/s] a generated gait may have. A larger step between two
#: consecutive cycles means the inverse kinematics changed branch; the generators refuse it.
MAX_JOINT_RATE = 20.0


@dataclass(frozen=True)
class GaitLog:
    """A simulated gait, one row per control cycle k (time ``k * dt``); arrays read-only.

    - ``name``: what was simulated (e.g. "go1 crawl").
    - ``poses`` (T, 4, 4): the true body pose o_T_b in the world frame [m].
    - ``joints`` (T, n_legs, 3): the true joint angles [rad]. For a :class:`Robot`: the URDF's
      angles, legs in ``robot.legs`` order; for STriDER: :mod:`parloco_gen.strider`'s (3, 3)
      convention (row i = theta2i, theta3i, theta4i).
    - ``stance`` (T, n_legs) bool: the foot is on the ground.
    - ``feet`` (T, n_legs, 3): every foot in the world frame [m]. A stance foot stays exactly
      (bit for bit) where it touched down.
    - ``dt``: the control period [s] (1e-3: 1 kHz).
    - ``legs``: the leg names, in the order of the leg axis.
    - ``period``: the gait's period [s] (the motion repeats, shifted forward, every period).
    - ``stance_changes`` (derived): the cycles k >= 1 at which the set of stance feet differs
      from cycle k - 1 (a foot lifted or touched down).
    """

    name: str
    poses: np.ndarray
    joints: np.ndarray
    stance: np.ndarray
    feet: np.ndarray
    dt: float = 1e-3
    legs: tuple = ()
    period: float = math.nan
    stance_changes: np.ndarray = field(init=False, repr=False, compare=False)

    def __post_init__(self):
        poses = np.array(self.poses, dtype=np.float64)
        joints = np.array(self.joints, dtype=np.float64)
        stance = np.array(self.stance, dtype=bool)
        feet = np.array(self.feet, dtype=np.float64)
        t = poses.shape[0] if poses.ndim == 3 else -1
        n = joints.shape[1] if joints.ndim == 3 else -1
        if poses.shape != (t, 4, 4) or t < 1:
            raise ValueError(f"poses must have shape (T, 4, 4), got {poses.shape}")
        if joints.shape != (t, n, 3):
            raise ValueError(f"joints must have shape ({t}, n_legs, 3), got {joints.shape}")
        if stance.shape != (t, n) or feet.shape != (t, n, 3):
            raise ValueError(f"stance and feet must have shapes ({t}, {n}) and ({t}, {n}, 3), "
                             f"got {stance.shape} and {feet.shape}")
        _require_positive("dt", self.dt)
        changes = np.flatnonzero(np.any(stance[1:] != stance[:-1], axis=1)) + 1
        for name, array in (("poses", poses), ("joints", joints), ("stance", stance),
                            ("feet", feet), ("stance_changes", changes)):
            array.flags.writeable = False
            object.__setattr__(self, name, array)
        object.__setattr__(self, "dt", float(self.dt))
        object.__setattr__(self, "legs", tuple(self.legs))

    @property
    def n_cycles(self) -> int:
        """T, the number of control cycles."""
        return self.poses.shape[0]

    @property
    def n_legs(self) -> int:
        return self.joints.shape[1]

    @property
    def times(self) -> np.ndarray:
        """(T,) the time of each cycle [s], k * dt."""
        return np.arange(self.n_cycles) * self.dt

    def stance_legs(self, k: int) -> tuple:
        """The legs (indices) on the ground at cycle k."""
        return tuple(int(i) for i in np.flatnonzero(self.stance[k]))


# ---- shared profiles and checks ---------------------------------------------------------

#: A swing's progress within this of 0 or 1 counts as stance (k * dt and the swing's start
#: differ by rounding; the foot is then within 1e-40 of its liftoff or touchdown point).
_EDGE = 1e-9


def _smoothstep(u: np.ndarray) -> np.ndarray:
    """Quintic 0 -> 1 on [0, 1] with zero first and second derivatives at both ends (C2)."""
    u = np.clip(u, 0.0, 1.0)
    return u * u * u * (10.0 + u * (-15.0 + 6.0 * u))


def _bump(u: np.ndarray) -> np.ndarray:
    """64 u^3 (1 - u)^3: 0 at both ends (with two derivatives), 1 at u = 1/2."""
    u = np.clip(u, 0.0, 1.0)
    return 64.0 * (u * (1.0 - u)) ** 3


def _require_cycles(n_cycles) -> int:
    if isinstance(n_cycles, bool) or not isinstance(n_cycles, numbers.Integral) or n_cycles < 1:
        raise ValueError(f"n_cycles must be an integer >= 1, got {n_cycles!r}")
    return int(n_cycles)


def _require_positive(name: str, value) -> float:
    try:
        number = float(value)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be a number, got {value!r}") from None
    if not math.isfinite(number) or number <= 0.0:
        raise ValueError(f"{name} must be finite and > 0, got {value!r}")
    return number


def _require_finite(name: str, value) -> float:
    try:
        number = float(value)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be a number, got {value!r}") from None
    if not math.isfinite(number):
        raise ValueError(f"{name} must be finite, got {value!r}")
    return number


def _check_continuous(joints: np.ndarray, dt: float, what: str) -> None:
    """No step between consecutive cycles faster than MAX_JOINT_RATE (a branch switch)."""
    if joints.shape[0] < 2:
        return
    steps = np.abs(np.diff(joints, axis=0))
    worst = float(np.max(steps))
    if worst > MAX_JOINT_RATE * dt:
        k, leg, joint = np.unravel_index(int(np.argmax(steps)), steps.shape)
        raise ValueError(f"{what}: joint {joint} of leg {leg} moves by {worst:.3g} rad between cycles "
                         f"{k} and {k + 1} (more than {MAX_JOINT_RATE:g} rad/s * dt): a branch switch "
                         "or too fast a motion; lower the speed or the amplitudes, or raise dt's rate")


# ---- STriDER ---------------------------------------------------------------------------

def strider_tripod(n_cycles: int, dt: float = 1e-3, period: float = 2.0,
                   geometry: Optional[strider.Geometry] = None, feet=None, height: float = 1.6,
                   sway: float = 0.15, dip: float = 0.1, lean: float = 0.15, twist: float = 0.2,
                   knee: str = "down", rotator: str = "normal") -> GaitLog:
    """STriDER in triple stance while its body goes through the posture changes of a step.

    The three feet stay on the ground (``feet`` (3, 3) [m, world], default Table 3.2's, whose
    centroid is the origin: the frame of Eqs. 2.9-2.11). Each ``period`` [s] the body, from
    its nominal posture (level, ``height`` [m] above the feet's centroid), leans toward the
    edge P2-P3 — the direction it falls in to start a step with leg 1 as the swing leg
    (Sec. 1.1, Fig. 1.2(b)) — and returns to it, as it does when its posture is reset after a
    step (Fig. 1.2(f)). With s = (1 - cos 2 pi t / period) / 2 (0 -> 1 -> 0) and
    w = sin 2 pi t / period: the body moves ``sway`` * s [m] toward the edge and 0.3 ``sway`` *
    w sideways, drops by ``dip`` * s [m], pitches by ``lean`` * s, rolls by ``lean`` / 2 * w
    and yaws by ``twist`` * w [rad] (R = Rz(yaw) Ry(pitch) Rx(roll), as
    :func:`parloco_gen.strider.body_pose`).

    Joints from :func:`parloco_gen.strider.inverse_displacement` with one branch (``knee``,
    ``rotator``) held for every cycle; ValueError if a pose is out of reach or singular, or if
    the joints jump between cycles (see :data:`MAX_JOINT_RATE`). ``n_cycles``: T >= 1;
    ``dt`` > 0 [s].
    """
    n = _require_cycles(n_cycles)
    dt = _require_positive("dt", dt)
    period = _require_positive("period", period)
    height = _require_positive("height", height)
    sway, dip, lean, twist = (_require_finite(name, value) for name, value in
                              (("sway", sway), ("dip", dip), ("lean", lean), ("twist", twist)))
    if feet is None:
        from .thesis_examples import TABLE_3_2
        feet = TABLE_3_2
    ground = np.array(feet, dtype=np.float64)
    if ground.shape != (3, 3) or not np.all(np.isfinite(ground)):
        raise ValueError(f"feet must be three finite foot positions (3, 3), got {ground.shape}")
    centroid = ground.mean(axis=0)
    forward = (ground[1] + ground[2]) / 2.0 - centroid
    forward[2] = 0.0
    if np.linalg.norm(forward) < 1e-9:
        raise ValueError("feet: P1 must not lie above the midpoint of P2-P3")
    forward /= np.linalg.norm(forward)
    lateral = np.cross([0.0, 0.0, 1.0], forward)

    phase = 2.0 * np.pi * np.arange(n) * dt / period
    s = 0.5 * (1.0 - np.cos(phase))
    w = np.sin(phase)
    position = (centroid + np.outer(sway * s, forward) + np.outer(0.3 * sway * w, lateral)
                + np.outer(height - dip * s, [0.0, 0.0, 1.0]))
    poses = strider.body_pose(0.5 * lean * w, lean * s, twist * w, position)
    joints, status = strider.inverse_displacement(poses, ground, geometry, knee=knee, rotator=rotator)
    bad = np.flatnonzero(status != Status.OK)
    if bad.size:
        raise ValueError(f"strider_tripod: at cycle {bad[0]} the body pose is "
                         f"{Status(int(status[bad[0]])).name.lower()} on the {knee}/{rotator} branch; "
                         "lower the amplitudes or the height")
    _check_continuous(joints, dt, "strider_tripod")
    feet_log = np.broadcast_to(ground, (n, 3, 3))
    return GaitLog(name="STriDER triple stance", poses=poses, joints=joints,
                   stance=np.ones((n, 3), dtype=bool), feet=feet_log, dt=dt,
                   legs=("leg 1", "leg 2", "leg 3"), period=period)


# ---- legged robots ---------------------------------------------------------------------

def standing_feet(robot: Robot) -> np.ndarray:
    """A standing posture of ``robot``: the feet (n_legs, 3) in the base frame [m].

    Each foot is placed below its second joint's point, pulled in from where the foot is at
    zero angles by a spread factor and lowered by a crouch factor times the leg's length; the
    factors (a grid of 0.5 to 0.9) are the ones whose inverse kinematics (nearest zero angles)
    keeps every joint farthest inside its limits. ValueError if no grid point is reachable.
    """
    legs = robot.description.legs  # the LegDescriptions (points and foot at zero angles)
    hips = np.array([leg.points[1] for leg in legs])
    zero_feet = np.array([leg.foot for leg in legs])
    reach = np.linalg.norm(zero_feet - hips, axis=1)
    best, best_margin = None, -np.inf
    for spread in (0.5, 0.6, 0.7, 0.8, 0.9):
        for crouch in (0.5, 0.6, 0.7, 0.8, 0.9):
            feet = hips.copy()
            feet[:, :2] += spread * (zero_feet - hips)[:, :2]
            feet[:, 2] -= crouch * reach
            feet[:, 2] = feet[:, 2].mean()  # one ground plane
            joints, status = robot.inverse_displacement(np.eye(4), feet[None])
            if np.any(status != Status.OK):
                continue
            margin = _limit_margin(robot, joints[0])
            if margin > best_margin:
                best, best_margin = feet, margin
    if best is None:
        raise ValueError(f"{robot.name}: no standing posture found; pass standing_feet")
    return best


def _limit_margin(robot: Robot, joints: np.ndarray) -> float:
    """The smallest distance [rad] of any angle in joints (..., n_legs, 3) to its limits."""
    margin = np.inf
    for leg in robot.legs:
        if leg.limits is None:
            continue
        q = joints[..., leg.index, :]
        margin = min(margin, float(np.min(np.minimum(q - leg.limits[:, 0], leg.limits[:, 1] - q))))
    return margin


def _legged_gait(robot: Robot, name: str, n: int, dt: float, period: float, windows: tuple,
                 stride: float, lift: float, sway_y, attitude: float, base_feet) -> GaitLog:
    """The common part of the legged gaits.

    ``windows``: (starts (n_legs,), swing): each leg's swing start within the period [s] and
    the swing's duration [s]; the body moves forward (+x) at stride / period, sideways by
    ``sway_y(t)``, its height constant, rolling and pitching by ``attitude`` sinusoids. A
    leg's touchdown point is chosen so that its foot, seen from the body, sweeps symmetrically
    about its standing position while in stance.
    """
    starts, swing = windows
    times = np.arange(n) * dt
    speed = stride / period
    height = -float(np.mean(base_feet[:, 2]))
    home = base_feet + np.array([0.0, 0.0, height])  # the feet in the world at t = 0, body at rest

    feet = np.empty((n, robot.n_legs, 3))
    stance = np.empty((n, robot.n_legs), dtype=bool)
    for leg in range(robot.n_legs):
        # m: the latest swing that started at or before t; u: its progress (swing while 0 < u < 1)
        m = np.floor((times - starts[leg]) / period)
        u = (times - (starts[leg] + m * period)) / swing
        swinging = (u > _EDGE) & (u < 1.0 - _EDGE)

        def touchdown(index):  # x of the foot after swing `index` (mid-stance under its hip)
            return home[leg, 0] + speed * (starts[leg] + index * period + swing + 0.5 * (period - swing))

        landed, lifted = touchdown(m), touchdown(m - 1)
        # in stance the foot is where the latest finished swing put it (u = 0: about to lift)
        feet[:, leg, 0] = np.where(swinging, lifted + _smoothstep(u) * (landed - lifted),
                                   np.where(u >= 0.5, landed, lifted))
        feet[:, leg, 1] = home[leg, 1]
        feet[:, leg, 2] = np.where(swinging, lift * _bump(u), 0.0)
        stance[:, leg] = ~swinging

    phase = 2.0 * np.pi * times / period
    position = np.stack([speed * times, sway_y(times), np.full(n, height)], axis=1)
    poses = strider.body_pose(attitude * np.sin(phase), 0.5 * attitude * np.sin(2.0 * phase),
                              np.zeros(n), position)
    joints = _continuous_ik(robot, poses, feet, name)
    _check_continuous(joints, dt, name)
    return GaitLog(name=name, poses=poses, joints=joints, stance=stance, feet=feet, dt=dt,
                   legs=tuple(leg.name for leg in robot.legs), period=period)


def _continuous_ik(robot: Robot, poses: np.ndarray, feet: np.ndarray, name: str) -> np.ndarray:
    """Joints for every cycle, each leg on the branch nearest the previous cycle's joints.

    The feet are brought into the base frame here (R^T (p - o), vectorised) and solved with
    the identity pose, so that ``robot.inverse_displacement`` checks one pose, not T.
    Batched: the first pass takes the branch nearest the first cycle's solution (nearest zero
    angles) for every cycle; each further pass uses the previous pass shifted by one cycle as
    the reference, until nothing changes (then every cycle's branch is the one nearest the
    previous cycle's joints).
    """
    in_base = np.einsum("tji,tlj->tli", poses[:, :3, :3], feet - poses[:, None, :3, 3])
    first, status = robot.inverse_displacement(np.eye(4), in_base[:1])
    _require_reached(status, name)
    reference = np.broadcast_to(first[0], feet.shape)
    for _ in range(4):
        joints, status = robot.inverse_displacement(np.eye(4), in_base, reference=reference)
        _require_reached(status, name)
        previous = np.concatenate([first, joints[:-1]])
        if np.array_equal(previous, reference):
            return joints
        reference = previous
    raise ValueError(f"{name}: the branch nearest the previous cycle's joints does not settle")


def _require_reached(status: np.ndarray, name: str) -> None:
    bad = np.argwhere(status != Status.OK)
    if bad.size:
        k, leg = bad[0]
        raise ValueError(f"{name}: at cycle {k} leg {leg} cannot reach its foot within its joint "
                         f"limits ({Status(int(status[k, leg])).name}); lower the stride, lift or sway")


def _legged_arguments(robot, n_cycles, dt, period, swing, legs_wanted):
    if not isinstance(robot, Robot):
        raise ValueError(f"robot must be a parloco_gen.Robot, got {type(robot).__name__}")
    if robot.n_legs != legs_wanted:
        raise ValueError(f"{robot.name} has {robot.n_legs} legs, this gait needs {legs_wanted}")
    return (_require_cycles(n_cycles), _require_positive("dt", dt),
            _require_positive("period", period), _require_positive("swing", swing))


def _base_feet(robot: Robot, given) -> np.ndarray:
    if given is None:
        return standing_feet(robot)
    feet = np.array(given, dtype=np.float64)
    if feet.shape != (robot.n_legs, 3) or not np.all(np.isfinite(feet)):
        raise ValueError(f"standing_feet must be finite with shape ({robot.n_legs}, 3), got {feet.shape}")
    if np.ptp(feet[:, 2]) > 1e-12 or feet[0, 2] >= 0.0:
        raise ValueError("standing_feet must lie on one horizontal plane below the base")
    return feet


def _sides(base_feet: np.ndarray):
    """Each side's legs (indices) from front to back: (left, right), by the standing feet."""
    left = [i for i in np.argsort(-base_feet[:, 0]) if base_feet[i, 1] > 0.0]
    right = [i for i in np.argsort(-base_feet[:, 0]) if base_feet[i, 1] < 0.0]
    return left, right


def quadruped_crawl(robot: Robot, n_cycles: int, dt: float = 1e-3, period: float = 2.0,
                    swing: float = 0.3, stride: Optional[float] = None, lift: Optional[float] = None,
                    sway: Optional[float] = None, attitude: float = 0.03,
                    standing_feet=None) -> GaitLog:
    """A statically stable crawl of a four-legged :class:`Robot`, walking along the world's +x.

    One leg swings at a time, in the order left hind, left front, right hind, right front
    (legs told apart by their standing feet: +y is left, +x is front), each for ``swing`` [s]
    of the ``period`` [s]; between two swings the four feet are on the ground for
    period / 4 - swing. The body moves forward at ``stride`` / ``period`` (``stride`` [m] per
    period, default a quarter of the standing height), keeps its height, and shifts its weight
    sideways by ``sway`` [m] (default 0.4 times the half distance between the left and right
    feet) away from the side that swings, the shift changing side (a quintic smoothstep) in
    the four-feet phases between the left and the right swings; it rolls and pitches by
    ``attitude`` [rad] sinusoids. A swinging foot rises by ``lift`` [m] (default 0.15 times the
    standing height) on a 64 u^3 (1 - u)^3 profile and moves forward on a quintic smoothstep.
    ``standing_feet`` (4, 3): the feet in the base frame at rest (default
    :func:`standing_feet`). The world's ground is z = 0; the body starts over the origin.

    Joints from ``robot.inverse_displacement`` (batched), each leg on the branch within limits
    nearest to its previous cycle's joints; ValueError if a foot cannot be reached within the
    joint limits or the joints jump between cycles.
    """
    n, dt, period, swing = _legged_arguments(robot, n_cycles, dt, period, swing, 4)
    quarter = period / 4.0
    if swing >= quarter:
        raise ValueError(f"swing must be shorter than period / 4 = {quarter:g} s (a four-feet phase "
                         f"between swings), got {swing!r}")
    base_feet = _base_feet(robot, standing_feet)
    height = -float(base_feet[0, 2])
    stride = 0.25 * height if stride is None else _require_finite("stride", stride)
    lift = 0.15 * height if lift is None else _require_positive("lift", lift)
    attitude = _require_finite("attitude", attitude)
    left, right = _sides(base_feet)
    if len(left) != 2 or len(right) != 2:
        raise ValueError(f"{robot.name}: needs two feet on each side (y > 0 and y < 0) when standing")
    half_width = 0.25 * float(base_feet[left, 1].sum() - base_feet[right, 1].sum())
    sway = 0.4 * half_width if sway is None else _require_finite("sway", sway)

    four_feet = quarter - swing
    starts = np.empty(4)
    for slot, leg in enumerate((left[1], left[0], right[1], right[0])):  # LH, LF, RH, RF
        starts[leg] = slot * quarter + 0.5 * four_feet

    def sway_y(t):
        # -sway while the left legs swing (first half period), +sway for the right ones; the
        # change runs through the four-feet phases centred on t = 0 and t = period / 2.
        local = np.mod(t + 0.5 * four_feet, period)
        to_right = _smoothstep(local / four_feet)            # at the start of the period
        to_left = _smoothstep((local - 0.5 * period) / four_feet)
        return sway * (2.0 * (to_left - to_right) + 1.0)

    return _legged_gait(robot, f"{robot.name} crawl", n, dt, period, (starts, swing), stride, lift,
                        sway_y, attitude, base_feet)


def hexapod_tripod(robot: Robot, n_cycles: int, dt: float = 1e-3, period: float = 1.0,
                   swing: float = 0.4, stride: Optional[float] = None, lift: Optional[float] = None,
                   attitude: float = 0.02, standing_feet=None) -> GaitLog:
    """The alternating-tripod gait of a six-legged :class:`Robot`, walking along the world's +x.

    The legs (three on each side, told apart by their standing feet: +y left, +x front) form
    two tripods, {left front, left hind, right middle} and {right front, right hind, left
    middle}; each swings for ``swing`` [s] of the ``period`` [s] while the other stands, and
    all six feet are on the ground for period / 2 - swing at each switch. The body moves
    forward at ``stride`` / ``period`` (default stride: 0.4 times the standing height) at a
    constant height, rolling and pitching by ``attitude`` [rad] sinusoids; a swinging foot
    rises by ``lift`` [m] (default 0.2 times the standing height). ``standing_feet`` (6, 3):
    the feet in the base frame at rest (default :func:`standing_feet`). Joints and errors as
    :func:`quadruped_crawl`.
    """
    n, dt, period, swing = _legged_arguments(robot, n_cycles, dt, period, swing, 6)
    half = period / 2.0
    if swing >= half:
        raise ValueError(f"swing must be shorter than period / 2 = {half:g} s (a six-feet phase at "
                         f"each switch), got {swing!r}")
    base_feet = _base_feet(robot, standing_feet)
    height = -float(base_feet[0, 2])
    stride = 0.4 * height if stride is None else _require_finite("stride", stride)
    lift = 0.2 * height if lift is None else _require_positive("lift", lift)
    attitude = _require_finite("attitude", attitude)
    left, right = _sides(base_feet)
    if len(left) != 3 or len(right) != 3:
        raise ValueError(f"{robot.name}: needs three feet on each side (y > 0 and y < 0) when standing")
    six_feet = half - swing
    starts = np.empty(6)
    for leg in (left[0], left[2], right[1]):
        starts[leg] = 0.5 * six_feet
    for leg in (right[0], right[2], left[1]):
        starts[leg] = half + 0.5 * six_feet
    return _legged_gait(robot, f"{robot.name} tripod gait", n, dt, period, (starts, swing), stride,
                        lift, lambda t: np.zeros_like(t), attitude, base_feet)
