"""Forward displacement of any robot's three legs in stance: ``Robot.forward_displacement``.

The body pose from the joint readings of three stance legs whose feet stand still on the
ground, for every sensing case of the thesis (Sec. 2.3: 3-3-3, 3-3-2, 3-3-1, 3-2-2, 3-2-1 and
2-2-2 in any leg order, any choice of unsensed joints), for any legs of three revolute joints
and a point foot. The solve is generated/parloco_stance.c: STriDER's solver
(templates/_fk_solver.jinja) on product-of-exponentials legs, with the two-joint surface of
derive/stance/fk.py in place of STriDER's sphere, torus and ring.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import NamedTuple

import numpy as np

from ._arrays import double_ptr, int_ptr
from ._core import ffi, lib
from ._errors import Status

MAX_SOLUTIONS = lib.PARLOCO_STANCE_MAX_FK_SOLUTIONS
MAX_READING = 1e6  # rad, PARLOCO_STANCE_MAX_READING in parloco_stance.h (a float macro: not in the cdef)
_STATUS = {int(s): s for s in Status}


class StanceSolution(NamedTuple):
    """One real solution: the stance legs' joints and the body pose.

    ``pose``: the base link's pose (4, 4) in the world frame (``feet`` given) or in the frame
    of the feet of Eqs. 2.9-2.11 (``foot_distances`` given: origin at the feet's centroid, X
    toward the first stance foot, Z = X x (second foot - centroid) normalised); ``joints``:
    (3, 3), row m = the m-th stance leg's three angles [rad] (all of them, unsensed ones
    solved), wrapped into (-pi, pi]; ``feet``: (3, 3), the stance feet in the frame of
    ``pose`` [m]; ``residual``: largest foot-distance error [m]; ``stable``: the body is above
    the feet's plane (world +Z up with ``feet``, the frame's +Z otherwise) and projects inside
    their triangle; ``pose_index``: which of :attr:`StanceResult.poses` it has.
    """

    pose: np.ndarray
    joints: np.ndarray
    feet: np.ndarray
    residual: float
    stable: bool
    pose_index: int = 0


@dataclass(frozen=True)
class StanceResult:
    """Every real solution of one stance forward displacement (fields as strider's FKResult).

    ``solutions``: list of :class:`StanceSolution` (leg configurations); ``poses``: the
    distinct body poses (assembly modes), in order of first appearance; ``total``: the case's
    bound on leg configurations (16 for 2-2-2, 8 for 3-2-1, 4 for 3-3-1 and 3-2-2, 2 for
    3-3-2, 1 for 3-3-3); ``case``: the sensing case in stance order (e.g. "3-2-2");
    ``closest``: smallest foot-distance error over every candidate [m]; ``consistent``: some
    solution is within the tolerance; ``status``: :class:`parloco_gen.Status`; ``stance``: the
    three legs' indices in ``robot.legs``; ``sensed``: the (3, 3) mask of the stance legs.

    The redundant cases (seven or more joints sensed) and 3-2-1 return each assembly mode's
    least-squares best fit whether or not the readings are consistent (noise gives
    ``consistent`` False, not an empty result); 2-2-2 accepts roots within the tolerance.
    """

    solutions: list
    poses: tuple
    total: int
    case: str
    closest: float
    consistent: bool
    status: Status
    stance: tuple
    sensed: np.ndarray = field(repr=False)


def _stance(robot, stance) -> tuple[int, int, int]:
    try:
        legs = tuple(robot.leg(leg).index for leg in stance)
    except TypeError:
        raise ValueError(f"stance must be three legs (indices or foot names), got {stance!r}") from None
    if len(legs) != 3 or len(set(legs)) != 3:
        raise ValueError(f"stance must be three distinct legs, got {stance!r}")
    return legs


def _mask(robot, sensed, legs) -> np.ndarray:
    try:
        raw = np.asarray(sensed)
        mask = raw.astype(bool)
    except (TypeError, ValueError):
        raise ValueError(f"sensed must be a ({robot.n_legs}, 3) boolean mask") from None
    if raw.dtype != bool and not np.all((raw == 0) | (raw == 1)):
        raise ValueError("sensed must hold booleans or 0/1 only")
    if mask.shape != (robot.n_legs, 3):
        raise ValueError(f"sensed must have shape ({robot.n_legs}, 3) (row i = leg i), got {mask.shape}")
    mask = np.ascontiguousarray(mask[list(legs)])
    per_leg = mask.sum(axis=1)
    if np.any(per_leg == 0):
        names = [robot.legs[legs[m]].name for m in np.flatnonzero(per_leg == 0)]
        raise ValueError(f"sensed: stance leg(s) {names} have no sensed joint; each needs at least one")
    if mask.sum() < 6:
        raise ValueError(f"sensed: {int(mask.sum())} joints of the stance legs sensed; the body's "
                         "six degrees of freedom need at least six")
    return mask


def _distances(foot_distances) -> np.ndarray:
    try:
        d = np.asarray(foot_distances, dtype=np.float64)
    except (TypeError, ValueError):
        raise ValueError("foot_distances must be three lengths (|P_iP_j|, |P_jP_k|, |P_kP_i|)") from None
    if d.shape != (3,) or not np.all(np.isfinite(d)) or not np.all(d > 0):
        raise ValueError(f"foot_distances must be three positive lengths, got {foot_distances!r}")
    for k in range(3):
        if not d[k] < d[(k + 1) % 3] + d[(k + 2) % 3]:
            raise ValueError(f"foot_distances {d.tolist()} violate the triangle inequality")
    return d


def _world_feet(feet) -> np.ndarray:
    try:
        w = np.ascontiguousarray(feet, dtype=np.float64)
    except (TypeError, ValueError):
        raise ValueError("feet must be the stance feet's world positions, shape (3, 3)") from None
    if w.shape != (3, 3) or not np.all(np.isfinite(w)):
        raise ValueError(f"feet must be a finite (3, 3) array (row m = the m-th stance foot), got shape {w.shape}")
    normal = np.cross(w[1] - w[0], w[2] - w[0])
    size = max(float(np.max(np.abs(w - w.mean(axis=0)))), 1e-300)
    if not np.linalg.norm(normal) > 1e-9 * size * size:
        raise ValueError("feet are collinear or coincident: they do not fix the body's pose")
    return w


def forward_displacement(robot, joints, sensed, stance, foot_distances=None, feet=None,
                         tolerance: float = 1e-6) -> StanceResult:
    """See :meth:`parloco_gen.Robot.forward_displacement`."""
    legs = _stance(robot, stance)
    q = robot._joints(joints)
    if q.ndim != 2:
        raise ValueError(f"joints must have shape ({robot.n_legs}, 3), got {q.shape}")
    mask = _mask(robot, sensed, legs)
    readings = np.ascontiguousarray(q[list(legs)])
    if not np.all(np.isfinite(readings[mask])) or not np.all(np.abs(readings[mask]) <= MAX_READING):
        raise ValueError("joints: the sensed readings of the stance legs must be finite (|angle| <= 1e6 rad)")
    readings[~mask] = 0.0  # ignored by the solve
    if not (isinstance(tolerance, (int, float)) and math.isfinite(tolerance) and tolerance >= 0):
        raise ValueError(f"tolerance must be a non-negative length [m], got {tolerance!r}")
    distances = world = None
    if foot_distances is not None and feet is not None:
        raise ValueError("give foot_distances or feet, not both")
    if foot_distances is not None:
        distances = _distances(foot_distances)
    elif feet is not None:
        world = _world_feet(feet)
    elif not mask.all():
        raise ValueError("foot_distances or feet is required when a stance joint is unsensed: the feet "
                         "on the ground are what constrain the unsensed joints")
    poe = np.ascontiguousarray(robot._poe.reshape(robot.n_legs, -1)[list(legs)].ravel())
    poses = np.empty((MAX_SOLUTIONS, 4, 4))
    solution_joints = np.empty((MAX_SOLUTIONS, 3, 3))
    solution_feet = np.empty((MAX_SOLUTIONS, 3, 3))
    residuals = np.empty(MAX_SOLUTIONS)
    stable = np.zeros(MAX_SOLUTIONS, dtype=np.intc)
    pose_index = np.empty(MAX_SOLUTIONS, dtype=np.intc)
    counts = np.zeros(4, dtype=np.intc)  # n_solutions, n_total, n_poses, consistent
    closest = np.empty(1)
    c_mask = np.ascontiguousarray(mask.ravel(), dtype=np.intc)
    status = lib.parloco_stance_forward_displacement(
        double_ptr(poe), double_ptr(readings), int_ptr(c_mask),
        ffi.NULL if distances is None else double_ptr(distances),
        ffi.NULL if world is None else double_ptr(world), float(tolerance), double_ptr(poses),
        double_ptr(solution_joints), double_ptr(solution_feet), double_ptr(residuals), int_ptr(stable),
        int_ptr(counts[0:]), int_ptr(counts[1:]), double_ptr(closest), int_ptr(pose_index),
        int_ptr(counts[2:]), int_ptr(counts[3:]))
    if status == Status.BAD_INPUT:
        raise ValueError("forward_displacement: the solver refused the input (a model or reading out of range)")
    n = int(counts[0])
    solutions = [StanceSolution(poses[s].copy(), solution_joints[s].copy(), solution_feet[s].copy(),
                                float(residuals[s]), bool(stable[s]), int(pose_index[s])) for s in range(n)]
    first: dict[int, int] = {}
    for s in range(n):
        first.setdefault(int(pose_index[s]), s)
    distinct = tuple(poses[first[p]].copy() for p in sorted(first))
    return StanceResult(solutions, distinct, int(counts[1]), "-".join(str(int(k)) for k in mask.sum(axis=1)),
                        float(closest[0]), bool(counts[3]), _STATUS[int(status)], legs, mask)
