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
from . import _fk_block
from ._fk_block import UNKEYED, fk_setup, lengths_key
from ._lazy_record import LazyFields, _new, _set

MAX_SOLUTIONS = lib.PARLOCO_STANCE_MAX_FK_SOLUTIONS
MAX_READING = 1e6  # rad, PARLOCO_STANCE_MAX_READING in parloco_stance.h (a float macro: not in the cdef)
_STATUS = {int(s): s for s in Status}
_C_DOUBLES = ffi.typeof("double[]")
_BAD_INPUT = int(Status.BAD_INPUT)  # a plain int: cheaper to compare than the IntEnum member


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


class _StanceOutputs(LazyFields):
    """What one single call wrote, owned by its result: ``_out`` (the block C solved into, see
    _fk_block), ``_entry`` (the call's :class:`_Setup`). The result's fields are decoded from
    them when first read."""

    __slots__ = ("_out", "_entry")

    # the scalars in one group (one short read of the block, one __getattr__ for them all), the
    # records in another (the costly part, for a caller who reads them)
    _groups = {"solutions": "solutions", "poses": "solutions", "total": "scalars", "closest": "scalars",
               "consistent": "scalars", "status": "scalars", "case": "scalars", "stance": "scalars",
               "sensed": "scalars"}

    def _decode_solutions(self) -> None:
        solutions, poses = _fk_block.decode(self._out, StanceSolution, copy_poses=True)
        _set(self, "solutions", solutions)
        _set(self, "poses", poses)

    def _decode_scalars(self) -> None:
        _, total, _, consistent, status, closest = _fk_block.counts(self._out)
        entry = self._entry
        _set(self, "total", int(total))
        _set(self, "consistent", consistent != 0.0)
        _set(self, "closest", closest)
        _set(self, "status", _STATUS[int(status)])
        _set(self, "case", entry.mask_entry.case)
        _set(self, "stance", entry.legs)
        _set(self, "sensed", entry.mask_entry.mask.copy())


@dataclass(frozen=True, slots=True)
class StanceResult(_StanceOutputs):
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

    A single call's result keeps the block C solved into and builds each field when first
    read (so the call costs little more than its C solve); it is read-only and owns its arrays:
    the solutions' are views of that block, ``poses`` rows of one copy of the distinct poses
    (see :meth:`parloco_gen.Robot.forward_displacement`).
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


class _MaskEntry(NamedTuple):
    """A validated sensing mask of three stance legs: ``mask`` (3, 3) bool (read-only),
    ``c_mask`` its int copy for C (and ``c_mask_pointer`` to it), ``case`` ("3-2-2"), ``index``: for each of the nine stance
    readings, its index in the flat joints row-list with a 0.0 appended (unsensed: the 0.0)."""

    mask: np.ndarray
    c_mask: np.ndarray
    case: str
    index: tuple
    c_mask_pointer: object


class _Setup(NamedTuple):
    """A single call's fixed inputs, validated: ``setup`` (parloco_py_fk_setup, see
    src/parloco_gen/_python_calls.h), ``mask_entry``, ``legs`` (the stance's indices),
    ``shape`` (n_legs, 3) of the joints and mask it takes, ``poe`` (the stance legs' models'
    pointer), ``given`` (the stance as it was given). A robot keeps the ones it has seen (see
    forward_displacement)."""

    setup: object
    mask_entry: _MaskEntry
    legs: tuple
    shape: tuple
    poe: object
    given: tuple


# Validated masks by (mask bytes, stance legs): few distinct ones occur in a program
_BOOL = np.dtype(np.bool_)
_MASKS: dict = {}
_MASKS_KEPT = 4096


def _mask_entry(robot, sensed, legs) -> _MaskEntry:
    """The validated mask of ``sensed`` for ``legs`` (cached: the checks run once per mask)."""
    key = None
    if type(sensed) is np.ndarray and sensed.dtype is _BOOL and sensed.shape == (len(robot.legs), 3):
        key = (sensed.tobytes(), legs)  # (the bytes' length says n_legs)
        entry = _MASKS.get(key)
        if entry is not None:
            return entry
    mask = np.array(_mask(robot, sensed, legs), dtype=bool)
    mask.flags.writeable = False
    rows = mask.tolist()
    flat_zero = 3 * robot.n_legs
    index = tuple(3 * leg + j if rows[m][j] else flat_zero for m, leg in enumerate(legs) for j in range(3))
    c_mask = np.ascontiguousarray(mask, dtype=np.intc)
    entry = _MaskEntry(mask, c_mask, _case(mask), index, int_ptr(c_mask))
    if key is not None:
        if len(_MASKS) >= _MASKS_KEPT:
            _MASKS.clear()
        _MASKS[key] = entry
    return entry


def _stance(robot, stance) -> tuple[int, int, int]:
    try:
        legs = tuple(robot.leg(leg).index for leg in stance)
    except TypeError:
        raise ValueError(f"stance must be three legs (indices or foot names), got {stance!r}") from None
    if len(legs) != 3 or len(set(legs)) != 3:
        raise ValueError(f"stance must be three distinct legs, got {stance!r}")
    return legs


def _mask(robot, sensed, legs) -> np.ndarray:
    if type(sensed) is np.ndarray and sensed.dtype == np.bool_ and sensed.shape == (robot.n_legs, 3):
        # a bool mask as given (a copy: the result keeps it)
        mask = sensed.copy() if legs == robot._all_legs else sensed[list(legs)]
    else:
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
    per_leg = [sum(row) for row in mask.tolist()]  # 3 x 3 flags: Python sums cost less than numpy's
    if 0 in per_leg:
        names = [robot.legs[legs[m]].name for m, count in enumerate(per_leg) if count == 0]
        raise ValueError(f"sensed: stance leg(s) {names} have no sensed joint; each needs at least one")
    if sum(per_leg) < 6:
        raise ValueError(f"sensed: {sum(per_leg)} joints of the stance legs sensed; the body's "
                         "six degrees of freedom need at least six")
    return mask


def _case(mask: np.ndarray) -> str:
    """The sensing case of a (3, 3) stance mask, e.g. "3-2-2"."""
    return "-".join(str(sum(row)) for row in mask.tolist())


def _distances(foot_distances) -> np.ndarray:
    if type(foot_distances) is np.ndarray and foot_distances.dtype == np.float64 \
            and foot_distances.shape == (3,) and foot_distances.flags.c_contiguous:
        d = foot_distances  # as C takes it (fault detection passes its sides to every solve)
    else:
        try:
            d = np.ascontiguousarray(foot_distances, dtype=np.float64)
        except (TypeError, ValueError):
            raise ValueError("foot_distances must be three lengths (|P_iP_j|, |P_jP_k|, |P_kP_i|)") from None
    if d.shape != (3,):
        raise ValueError(f"foot_distances must be three positive lengths, got {foot_distances!r}")
    a, b, c = d.tolist()  # Python floats: numpy's reductions over 3 values cost microseconds each
    if not (0.0 < a < math.inf and 0.0 < b < math.inf and 0.0 < c < math.inf):
        raise ValueError(f"foot_distances must be three positive lengths, got {foot_distances!r}")
    if not (a < b + c and b < c + a and c < a + b):
        raise ValueError(f"foot_distances {[a, b, c]} violate the triangle inequality")
    return d


def _world_feet(feet) -> np.ndarray:
    try:
        w = np.ascontiguousarray(feet, dtype=np.float64)
    except (TypeError, ValueError):
        raise ValueError("feet must be the stance feet's world positions, shape (3, 3)") from None
    if w.shape != (3, 3) or not lib.parloco_all_finite(ffi.from_buffer(_C_DOUBLES, w), 9):
        raise ValueError(f"feet must be a finite (3, 3) array (row m = the m-th stance foot), got shape {w.shape}")
    # the C solver's rule (fk_triangle_ok): twice the area above 1e-6 of the longest side squared
    # (in Python floats: numpy's cross and norm of 3-vectors cost several us each)
    (x0, y0, z0), (x1, y1, z1), (x2, y2, z2) = w.tolist()
    longest = max((x0 - x1) ** 2 + (y0 - y1) ** 2 + (z0 - z1) ** 2, (x1 - x2) ** 2 + (y1 - y2) ** 2 + (z1 - z2) ** 2,
                  (x2 - x0) ** 2 + (y2 - y0) ** 2 + (z2 - z0) ** 2)
    ux, uy, uz, vx, vy, vz = x1 - x0, y1 - y0, z1 - z0, x2 - x0, y2 - y0, z2 - z0
    area2 = math.sqrt((uy * vz - uz * vy) ** 2 + (uz * vx - ux * vz) ** 2 + (ux * vy - uy * vx) ** 2)
    if not area2 > 1e-6 * longest:
        raise ValueError("feet are collinear or coincident: they do not fix the body's pose")
    return w


class StanceBatch:
    """Batched :meth:`parloco_gen.Robot.forward_displacement`: the C outputs as arrays over N
    items (solution slots beyond ``n_solutions[k]`` are NaN or unset) and ``result(k)``.

    ``poses`` (N, 16, 4, 4), ``joints`` (N, 16, 3, 3), ``feet`` (N, 16, 3, 3), ``residuals``
    (N, 16), ``stable`` (N, 16), ``pose_index`` (N, 16); per item ``n_solutions``, ``total``,
    ``n_poses``, ``closest``, ``consistent`` and ``status`` (a bad item, e.g. NaN readings or
    collinear feet, has status BAD_INPUT and no solutions; nothing is raised per item).

    ``poses``, ``joints``, ``feet`` and ``residuals`` are views of one block of memory (one
    allocation per call, which the heap reuses): keeping any one of them keeps all four's
    memory, about 4.5 KB per item; copy the one you keep to release the rest.
    """

    poses: np.ndarray
    joints: np.ndarray
    feet: np.ndarray
    residuals: np.ndarray
    stable: np.ndarray
    pose_index: np.ndarray
    n_solutions: np.ndarray
    total: np.ndarray
    n_poses: np.ndarray
    closest: np.ndarray
    consistent: np.ndarray
    status: np.ndarray

    def __init__(self, arrays: dict, case: str, stance: tuple, mask: np.ndarray):
        self.__dict__.update(arrays)
        self.case, self.stance, self.sensed = case, stance, mask

    def __len__(self) -> int:
        return len(self.status)

    def result(self, k: int) -> StanceResult:
        """Item k as a :class:`StanceResult`: its records made by the single call's decoder
        (parloco_gen._fk_block), their arrays rows of one copy of the item's outputs (apart from
        this batch's arrays), its distinct poses arrays of their own."""
        n = int(self.n_solutions[k])
        poses = self.poses[k, :n].copy()
        pose_rows = _fk_block.rows(poses, n)
        solutions = _fk_block.solutions(StanceSolution, n, pose_rows, _fk_block.rows(self.joints[k, :n].copy(), n),
                                        _fk_block.rows(self.feet[k, :n].copy(), n), self.residuals[k, :n].tolist(),
                                        self.stable[k, :n].tolist(), self.pose_index[k, :n].tolist())
        return StanceResult(solutions, _fk_block.distinct_poses(solutions, int(self.n_poses[k]), pose_rows, poses, True),
                            int(self.total[k]), self.case, float(self.closest[k]), bool(self.consistent[k]),
                            _STATUS[int(self.status[k])], self.stance, self.sensed.copy())


def _batch(robot, q, mask, legs, distances, world, tolerance) -> StanceBatch:
    n = q.shape[0]
    readings = np.ascontiguousarray(q[:, list(legs)])
    readings[:, ~mask] = 0.0  # ignored by the solve
    d = w = None
    if distances is not None:
        d = np.ascontiguousarray(np.broadcast_to(np.asarray(distances, dtype=np.float64), (n, 3)))
    if world is not None:
        w = np.ascontiguousarray(np.broadcast_to(np.asarray(world, dtype=np.float64), (n, 3, 3)))
    poe = robot._stance_poe(legs)
    out = dict(zip(("poses", "joints", "feet", "residuals"), _fk_block.batch_solution_arrays(n)))  # (one block)
    out.update({"stable": np.zeros((n, MAX_SOLUTIONS), dtype=np.intc),
                "pose_index": np.full((n, MAX_SOLUTIONS), -1, dtype=np.intc)})
    for name in ("n_solutions", "total", "status", "n_poses", "consistent"):
        out[name] = np.zeros(n, dtype=np.intc)
    out["closest"] = np.empty(n)
    c_mask = np.ascontiguousarray(mask.ravel(), dtype=np.intc)
    status = lib.parloco_stance_forward_displacement_batch(
        n, double_ptr(poe), double_ptr(readings), int_ptr(c_mask), ffi.NULL if d is None else double_ptr(d),
        ffi.NULL if w is None else double_ptr(w), float(tolerance), double_ptr(out["poses"]),
        double_ptr(out["joints"]), double_ptr(out["feet"]), double_ptr(out["residuals"]), int_ptr(out["stable"]),
        int_ptr(out["n_solutions"]), int_ptr(out["total"]), double_ptr(out["closest"]), int_ptr(out["status"]),
        int_ptr(out["pose_index"]), int_ptr(out["n_poses"]), int_ptr(out["consistent"]))
    if status != Status.OK:
        raise ValueError("forward_displacement: the batch was refused (a model out of range)")
    out["stable"] = out["stable"].astype(bool)
    out["consistent"] = out["consistent"].astype(bool)
    return StanceBatch(out, _case(mask), legs, mask)


def _batch_feet(value, n: int, shape: tuple, name: str):
    try:
        array = np.asarray(value, dtype=np.float64)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be numeric") from None
    if array.shape not in (shape, (n, *shape)):
        raise ValueError(f"{name} must have shape {shape} or {(n, *shape)} for {n} items, got {array.shape}")
    return array


# A single call solves into a block of its result's own (see _fk_block: no scratch to copy,
# nothing shared between threads, whose calls cffi runs without the GIL), through
# parloco_py_stance_fk (src/parloco_gen/_python_calls.c) with the call's _Setup.
_solve = lib.parloco_py_stance_fk
_allocate, _BLOCK = _fk_block.allocate, _fk_block.BLOCK
_FLOAT64 = np.dtype(np.float64)
_NULL = ffi.NULL
_SETUPS_KEPT = 1024  # per robot


def _new_setup(robot, entry: _MaskEntry, stance, legs: tuple, distances, tolerance: float) -> _Setup:
    """The _Setup of validated inputs (``distances``: a float64 (3,) array or None)."""
    setup = fk_setup(robot.n_legs, legs, entry.c_mask.ravel().tolist(), None if distances is None else distances.tolist(),
                     tolerance)
    return _Setup(setup, entry, legs, (robot.n_legs, 3), robot._pointers.get(legs) or robot._stance_poe_pointer(legs),
                  stance)


def _result(block, setup: _Setup) -> "StanceResult":
    result = _new(StanceResult)  # the frozen dataclass: its fields decoded from the block when read
    _set_out(result, block)
    _set_entry(result, setup)
    return result


def _check_single(readings: list, tolerance, foot_distances, feet, mask) -> None:
    """The single call's input checks, in order, each with its own message (run when the C
    solve refused the input, or before it for an input the fast path does not take)."""
    if not all(math.isfinite(value) and abs(value) <= MAX_READING for value in readings):
        raise ValueError("joints: the sensed readings of the stance legs must be finite (|angle| <= 1e6 rad)")
    if not (isinstance(tolerance, (int, float)) and math.isfinite(tolerance) and tolerance >= 0):
        raise ValueError(f"tolerance must be a non-negative length [m], got {tolerance!r}")
    if foot_distances is not None and feet is not None:
        raise ValueError("give foot_distances or feet, not both")
    if foot_distances is not None:
        _distances(foot_distances)
    elif feet is not None:
        _world_feet(feet)
    elif not mask.all():
        raise ValueError("foot_distances or feet is required when a stance joint is unsensed: the feet "
                         "on the ground are what constrain the unsensed joints")


def _readings(q: np.ndarray, entry: _MaskEntry) -> list:
    """The stance legs' nine readings of joints ``q`` (n_legs, 3), unsensed ones 0 (for the
    checks of :func:`_check_single`)."""
    flat = q.ravel().tolist()
    flat.append(0.0)
    return list(map(flat.__getitem__, entry.index))


def forward_displacement(self, joints, sensed, stance, foot_distances=None, feet=None,
                         tolerance: float = 1e-6):
    """The body pose from the joints of three legs in stance, every sensing case (Sec. 2.3).

    ``joints`` (n_legs, 3) [rad] (rows of legs outside the stance and unsensed entries are
    ignored); ``sensed`` (n_legs, 3) bool, at least one per stance leg and six in all;
    ``stance``: three distinct legs (indices or foot names), in the order that defines the
    feet P_i, P_j, P_k. The feet on the ground: ``feet`` (3, 3), their world positions
    (poses then in the world frame), or ``foot_distances`` (|P_iP_j|, |P_jP_k|, |P_kP_i|)
    [m] (poses in the frame of the feet of Eqs. 2.9-2.11); one of them unless all nine
    joints are sensed. ``tolerance`` [m]: the largest foot-distance error of a consistent
    solution. Returns a :class:`parloco_gen._stance_fk.StanceResult` (``.solutions``,
    ``.poses`` one per assembly mode, ``.total``, ``.case``, ``.closest``,
    ``.consistent``, ``.status``). Raises ValueError for a bad mask, stance or shape, NaN
    readings, distances that violate the triangle inequality or collinear feet. A result's
    arrays are its own but not each a separate allocation: a solution's ``pose``, ``joints``
    and ``feet`` are views (``.base`` set) of the block the call solved into, and
    ``poses`` are rows of one copy of the distinct poses (memory apart from the solutions';
    each pose its own copy when leg branches share a pose), so an array's ``.base`` is not
    None and writing to one changes no other.

    Batched: ``joints`` (N, n_legs, 3) with one mask, and ``feet`` (3, 3) or (N, 3, 3) (or
    ``foot_distances`` (3,) or (N, 3)), loops in C and returns a
    :class:`parloco_gen._stance_fk.StanceBatch` (arrays over the items, ``.status`` per item,
    ``.result(k)``); a bad item gets status BAD_INPUT instead of an exception.
    """
    # (Robot.forward_displacement is this function: ``self`` is the robot)
    # The common single call, inline (a Python call costs ~0.1 us): float64 joints, a bool mask,
    # the stance and a float tolerance seen before with this robot (its _Setup kept in
    # robot._pointers by (the mask's bytes, the stance tuple as given, the tolerance, the foot
    # distances' key, see _fk_block.lengths_key): its cffi
    # objects are not pickled; taken only for the stance's very items, as small ints are: a
    # stance (0.0, 1.0, 2.0) equals (0, 1, 2) as a key but is refused by the checks), float64
    # (3, 3) feet or none. C checks the readings and feet; a refused call takes the path below,
    # whose checks name the problem.
    if type(stance) is tuple and type(tolerance) is float and type(joints) is np.ndarray \
            and type(sensed) is np.ndarray and joints.dtype is _FLOAT64 and sensed.dtype is _BOOL:
        distances_key = lengths_key(foot_distances)
        try:
            cached = self._pointers.get((sensed.tobytes(), stance, tolerance, distances_key)) \
                if distances_key is not UNKEYED else None
        except TypeError:  # an unhashable stance item
            cached = None
        if cached is not None and joints.shape == cached.shape and sensed.shape == cached.shape and (
                stance is cached.given or stance[0] is cached.given[0] and stance[1] is cached.given[1]
                and stance[2] is cached.given[2]):  # the very items (an equal float or bool spelling takes the checks)
            if feet is None:
                block = _allocate(_BLOCK)
                status = _solve(cached.poe, cached.setup, joints.tobytes(), _NULL, block)
            elif distances_key is None and type(feet) is np.ndarray and feet.dtype is _FLOAT64 \
                    and feet.shape == (3, 3):  # (feet and distances both given: the checks refuse them)
                block = _allocate(_BLOCK)
                status = _solve(cached.poe, cached.setup, joints.tobytes(), feet.tobytes(), block)
            else:
                status = _BAD_INPUT  # feet to convert: the path below
            if status != _BAD_INPUT:
                result = _new(StanceResult)  # (as _result, written out inline)
                _set_out(result, block)
                _set_entry(result, cached)
                return result
    return _forward_checked(self, joints, sensed, stance, foot_distances, feet, tolerance)


def _forward_checked(robot, joints, sensed, stance, foot_distances, feet, tolerance):
    """forward_displacement with every input checked (and its _Setup kept when it can be)."""
    n_legs = len(robot.legs)
    legs = None
    if type(stance) is tuple and len(stance) == 3:  # three distinct in-range ints: the stance itself
        i, j, k = stance
        if type(i) is int and type(j) is int and type(k) is int and 0 <= i < n_legs and 0 <= j < n_legs \
                and 0 <= k < n_legs and i != j and j != k and i != k:
            legs = stance
    if legs is None:
        legs = _stance(robot, stance)
    if type(joints) is np.ndarray and joints.dtype is _FLOAT64 and joints.shape == (n_legs, 3):
        q = joints
        single = True
    else:
        q = robot._joints(joints)
        single = q.ndim == 2
    entry = None
    if type(sensed) is np.ndarray and sensed.dtype is _BOOL and sensed.shape == (n_legs, 3):
        entry = _MASKS.get((sensed.tobytes(), legs))  # a mask validated before
    if entry is None:
        entry = _mask_entry(robot, sensed, legs)
    if not single and q.ndim == 3:
        mask = np.array(entry.mask)
        if not (isinstance(tolerance, (int, float)) and math.isfinite(tolerance) and tolerance >= 0):
            raise ValueError(f"tolerance must be a non-negative length [m], got {tolerance!r}")
        if foot_distances is not None and feet is not None:
            raise ValueError("give foot_distances or feet, not both")
        if foot_distances is None and feet is None and not mask.all():
            raise ValueError("foot_distances or feet is required when a stance joint is unsensed")
        distances = None if foot_distances is None else _batch_feet(foot_distances, q.shape[0], (3,), "foot_distances")
        world = None if feet is None else _batch_feet(feet, q.shape[0], (3, 3), "feet")
        return _batch(robot, q, mask, legs, distances, world, tolerance)
    if not single:
        raise ValueError(f"joints must have shape ({robot.n_legs}, 3) or (N, {robot.n_legs}, 3), got {q.shape}")
    # Every check in order, each with its own message (C checks the readings, feet and mask
    # counts too, and refuses what it cannot solve: then the checks name what is wrong).
    readings = _readings(q, entry)
    _check_single(readings, tolerance, foot_distances, feet, entry.mask)
    tolerance = float(tolerance)
    distances = None if foot_distances is None else _distances(foot_distances)
    world = None if feet is None else _world_feet(feet)
    setup = _new_setup(robot, entry, stance, legs, distances, tolerance)
    block = _allocate(_BLOCK)
    status = _solve(setup.poe, setup.setup, q.tobytes(), _NULL if world is None else world.tobytes(), block)
    if status == _BAD_INPUT:
        raise ValueError("forward_displacement: the solver refused the input (a model or reading out of range)")
    distances_key = lengths_key(foot_distances)
    if type(stance) is tuple and distances_key is not UNKEYED and type(sensed) is np.ndarray \
            and sensed.dtype is _BOOL and type(joints) is np.ndarray and joints.dtype is _FLOAT64 \
            and len(robot._pointers) < _SETUPS_KEPT:
        try:  # the fast path's key (see forward_displacement)
            robot._pointers[sensed.tobytes(), stance, tolerance, distances_key] = setup
        except TypeError:  # an unhashable stance item
            pass
    return _result(block, setup)


# the result's slots, set directly (cheaper than object.__setattr__ by name)
_set_out, _set_entry = StanceResult._out.__set__, StanceResult._entry.__set__  # type: ignore[attr-defined]
