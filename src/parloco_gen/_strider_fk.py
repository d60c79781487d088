"""STriDER forward displacement (thesis Sec. 2.3) and joint-sensor fault detection (Sec. 2.4).

Re-exported by :mod:`parloco_gen.strider`; see that module for frames and units. Both run on
the general stance machinery through STriDER's Robot (:mod:`._strider_robot`), one
implementation: forward displacement is parloco_stance_forward_displacement (generated/
parloco_stance.c, as Robot.forward_displacement) on legs 1-3, whose R-perp-R-par-R hook
intersects the sphere, torus and ring of Sec. 2.3.4 (templates/_stance_loci.jinja), with the
base sides as the foot distances; fault detection is Robot.detect_sensor_faults
(:mod:`._stance_faults_three`), renamed here (legs 1-3, joints theta2-theta4), with the thesis's
two-leg confirmation added.
"""
from __future__ import annotations

import itertools
import math
import dataclasses
from dataclasses import dataclass, field
from typing import NamedTuple

import numpy as np

from . import _fk_block
from ._fk_block import UNKEYED, fk_setup, lengths_key
from ._arrays import _DOUBLES, _FLOAT64, _INTS, as_array, double_ptr, exact_pointer, int_ptr
from ._core import ffi, lib
from ._errors import Status
from ._lazy_record import LazyFields
from ._strider_robot import stance_poe_pointer

MAX_SOLUTIONS = lib.PARLOCO_STANCE_MAX_FK_SOLUTIONS
JOINT_LABELS = ("theta2", "theta3", "theta4")  # rotator, flexure, knee (Table 1.2)
MAX_READING = 1e6  # rad, PARLOCO_STANCE_MAX_READING in parloco_stance.h


class FKSolution(NamedTuple):
    """One real solution: a leg configuration (all nine joints) and its body pose.

    ``pose``: o_T_b (4, 4) in the base frame of Eqs. 2.9-2.11 (origin at the feet's centroid,
    X toward P1, Z up from the base); ``joints``: (3, 3), all nine angles [rad];
    ``feet``: (3, 3), the feet in that frame [m]; ``residual``: largest base-side error [m]
    (but for 2-2-2, at the least-squares fit); ``stable``: the body is above the base
    plane and projects inside the base triangle; ``pose_index``: which of
    :attr:`FKResult.poses` (the distinct body poses, assembly modes) this solution has: two leg
    branches reaching the same foot are two solutions of one pose.
    """

    pose: np.ndarray
    joints: np.ndarray
    feet: np.ndarray
    residual: float
    stable: bool
    pose_index: int = 0


class _FKOutputs(LazyFields):
    """What a call wrote, owned by its FKResult: ``_raw`` (a single call's block, see
    _fk_block, or a batch item's arguments of _batch_solutions), ``_entry`` (a single call's
    validated mask: (mask, C flags, case name, their pointer)). The fields left unset are
    decoded from them when first read."""

    __slots__ = ("_raw", "_entry", "__weakref__")

    # a single call's scalars in one group (one short read of the block, one __getattr__ for
    # them all), its records in another (the costly part, for a caller who reads them)
    _groups = {"solutions": "solutions", "poses": "solutions", "total": "scalars", "closest": "scalars",
               "consistent": "scalars", "status": "scalars", "case": "scalars", "sensed": "scalars"}

    def _decode_solutions(self) -> None:
        raw = self._raw
        if type(raw) is tuple:  # an item of a batch
            solutions, poses = _batch_solutions(*raw)
        else:
            solutions, poses = _fk_block.decode(raw, FKSolution, copy_poses=False)
        _set_object(self, "solutions", solutions)
        _set_object(self, "poses", poses)

    def _decode_scalars(self) -> None:  # (a single call's: a batch item's are set when it is made)
        _, total, _, consistent, status, closest = _fk_block.counts(self._raw)
        _set_object(self, "total", int(total))
        _set_object(self, "closest", closest)
        _set_object(self, "consistent", consistent != 0.0)
        _set_object(self, "status", _STATUS[int(status)])
        _set_object(self, "case", self._entry[2])
        _set_object(self, "sensed", self._entry[0])


@dataclass(frozen=True, slots=True)
class FKResult(_FKOutputs):
    """Every real solution of one forward displacement problem.

    ``solutions``: list of :class:`FKSolution` (leg configurations), possibly empty;
    ``poses``: tuple of the distinct body poses o_T_b (4, 4) among them, one per assembly
    mode, in order of first appearance (``solutions[s].pose_index`` indexes it); ``total``: the
    case's bound on the number of leg configurations, counted over the complex numbers and with
    every leg branch (16 for 2-2-2; 8 for 3-3-1 with a torus locus and 4 with a sphere or ring,
    2 points times 2 leg branches; 2 for 3-3-2, 4 for 3-2-2, 16 or 8 for 3-2-1, 1 for 3-3-3), so
    ``len(solutions) <= total``; ``case``: the sensing case in the thesis's N1-N2-N3 form
    (sensed joints of legs 1, 2, 3, e.g. "2-2-2"); ``closest``: the smallest base-side error
    over all candidates [m] (how far off inconsistent readings are); ``consistent``: some
    solution's residual is within the tolerance (``closest <= tolerance``); ``status``:
    :class:`parloco_gen.Status` (OK, NO_SOLUTION, SINGULAR, NO_CONVERGENCE).

    Every case but 2-2-2 (the redundant 3-3-3, 3-3-2, 3-3-1, 3-2-2, and 3-2-1) returns the
    least-squares best fit of each assembly mode whether or not the readings are consistent;
    noisy readings give ``consistent`` False, not an empty result.

    A result from :func:`forward_displacement` keeps the block C solved into (its own) and
    builds each field on first access from it (wrapping up to 16 solutions into
    numpy views costs more than the solve's Python call otherwise; a controller often reads
    one of them); an item of :class:`FKBatch` builds ``solutions`` and ``poses`` on first
    access. Read-only; its arrays are views of the result's own block or batch.
    """

    solutions: list
    total: int
    case: str
    closest: float
    status: Status
    sensed: np.ndarray = field(repr=False)
    poses: tuple
    consistent: bool

    def __setstate__(self, state):
        # (the pickled state is the fields' values in order; dataclass's own __setstate__ would
        # pair a dict state, an FKResult pickled before its fields were slots, with the wrong fields)
        if type(state) is dict:
            raise TypeError("this FKResult was pickled by an older parloco_gen (its fields in a __dict__): "
                            "solve it again to pickle it with this version")
        for name, value in zip((f.name for f in dataclasses.fields(self)), state):
            _set_object(self, name, value)


_MASKS: dict = {}  # validated masks by their bytes: (mask, C flags, case name)
_BOOL_MASKS: dict = {}  # the same entries by a bool (3, 3) array's bytes (the common mask)
_BOOL = np.dtype(np.bool_)
_RAW_MASKS: dict = {}  # the same entries by the caller's own array (dtype, shape, bytes)
_SIDES: dict = {}  # validated base sides by their values: cffi double[3]
_CACHE_LIMIT = 1024


def _validated_mask(sensed):
    """(bool mask (3, 3), C int flags (9,), case name), validated once per distinct mask."""
    if type(sensed) is np.ndarray:
        raw_key = (sensed.dtype.char, sensed.shape, sensed.tobytes())
        cached = _RAW_MASKS.get(raw_key)
        if cached is not None:
            return cached
    else:
        raw_key = None
    try:
        raw = np.asarray(sensed)
        mask = raw.astype(bool)
    except (TypeError, ValueError):
        raise ValueError(f"sensed must be a (3, 3) boolean mask, got {sensed!r}") from None
    if raw.dtype != bool and not np.all((raw == 0) | (raw == 1)):
        raise ValueError(f"sensed must hold booleans or 0/1 only, got {sensed!r}")
    key = (mask.shape, mask.tobytes())
    cached = _MASKS.get(key)
    if cached is not None:
        _remember_raw(sensed, raw_key, cached)
        return cached
    if mask.shape == (9,):
        mask = mask.reshape(3, 3)
    if mask.shape != (3, 3):
        raise ValueError(f"sensed must be a (3, 3) boolean mask (row i = leg i), got shape {mask.shape}")
    per_leg = mask.sum(axis=1)
    if np.any(per_leg == 0):
        legs = [int(i) + 1 for i in np.flatnonzero(per_leg == 0)]
        raise ValueError(f"sensed: leg(s) {legs} have no sensed joint; every leg needs at least one")
    if mask.sum() < 6:
        raise ValueError(f"sensed: {int(mask.sum())} joints sensed; forward displacement needs at "
                         "least six (the body has six DOF)")
    mask = mask.copy()
    mask.setflags(write=False)
    c_mask = np.ascontiguousarray(mask.ravel(), dtype=np.intc)
    entry = (mask, c_mask, "-".join(str(int(n)) for n in per_leg), ffi.from_buffer(_INTS, c_mask))
    if len(_MASKS) < _CACHE_LIMIT:
        _MASKS[key] = entry
        _remember_raw(sensed, raw_key, entry)
    return entry


def _remember_raw(sensed, raw_key, entry) -> None:
    """Keeps ``entry`` by the caller's own array (its dtype, shape and bytes), and a bool (3, 3)
    array's by its bytes alone (the key forward_displacement looks up first)."""
    if raw_key is not None and len(_RAW_MASKS) < _CACHE_LIMIT:
        _RAW_MASKS[raw_key] = entry
        if sensed.dtype is _BOOL and sensed.shape == (3, 3):
            _BOOL_MASKS[raw_key[2]] = entry


def _mask(sensed) -> np.ndarray:
    return _validated_mask(sensed)[0]


def case_name(sensed) -> str:
    """The thesis's N1-N2-N3 name of a sensing mask (sensed joints in legs 1, 2, 3)."""
    return "-".join(str(int(n)) for n in _mask(sensed).sum(axis=1))


def _base_sides(base_sides, mask: np.ndarray):
    if base_sides is None:
        if not mask.all():
            raise ValueError("base_sides (d12, d23, d31) is required when fewer than nine joints "
                             "are sensed: the base triangle is what constrains the unsensed joints")
        return None
    try:
        d = [float(x) for x in base_sides]
    except (TypeError, ValueError):
        raise ValueError(f"base_sides must be three lengths (d12, d23, d31), got {base_sides!r}") from None
    if len(d) != 3 or not all(math.isfinite(x) and x > 0 for x in d):
        raise ValueError(f"base_sides must be three positive lengths (d12, d23, d31), got {base_sides!r}")
    for k in range(3):
        if not d[k] < d[(k + 1) % 3] + d[(k + 2) % 3]:
            raise ValueError(f"base_sides {d} violate the triangle inequality")
    return np.array(d)


def _sides_pointer(base_sides, mask: np.ndarray):
    """base_sides validated (as _base_sides) and as a cffi double[3] (NULL for None), cached by
    value: a robot's premeasured base is passed again and again."""
    if base_sides is None:
        _base_sides(None, mask)
        return ffi.NULL
    key = lengths_key(base_sides)  # by value: equal bytes or equal floats, equal lengths
    cached = _SIDES.get(key) if key is not UNKEYED else None
    if cached is not None:
        return cached
    pointer = ffi.new("double[3]", _base_sides(base_sides, mask).tolist())
    if key is not UNKEYED and len(_SIDES) < _CACHE_LIMIT:
        _SIDES[key] = pointer
    return pointer


def _joints(joints, mask: np.ndarray) -> np.ndarray:
    array = as_array(joints, "joints", (3, 3))
    values = np.where(mask, array, 0.0)  # unsensed entries are ignored (NaN allowed)
    if values.ndim > 2:  # batched: a bad item gets PARLOCO_BAD_INPUT from the C loop, not an exception
        return values
    if not np.isfinite(values).all():
        raise ValueError("joints: a sensed joint angle is NaN or inf")
    if np.any(np.abs(values) > MAX_READING):
        raise ValueError(f"joints: a sensed joint angle exceeds {MAX_READING:g} rad in magnitude "
                         "(PARLOCO_STANCE_MAX_READING: beyond it wrapping it into (-pi, pi] loses "
                         "the angle)")
    return values


class _Buffers:
    """Caller-allocated outputs of the C batch forward displacement for `count` items."""

    def __init__(self, count: int):
        # NaN beyond each item's `count` solutions (the C loop writes only those): FKBatch's
        # fixed-capacity arrays (the four float ones views of one block: see there)
        self.poses, self.joints, self.feet, self.residuals = _fk_block.batch_solution_arrays(count)
        self.stable = np.zeros((count, MAX_SOLUTIONS), dtype=np.intc)
        self.pose_index = np.full((count, MAX_SOLUTIONS), -1, dtype=np.intc)
        self.count = np.zeros(count, dtype=np.intc)
        self.total = np.zeros(count, dtype=np.intc)
        self.n_poses = np.zeros(count, dtype=np.intc)
        self.consistent = np.zeros(count, dtype=np.intc)
        self.closest = np.zeros(count)
        self.status = np.zeros(count, dtype=np.intc)


_STATUS = {int(s): s for s in Status}
_new_tuple = tuple.__new__
_new_object, _set_object = object.__new__, object.__setattr__


def _batch_solutions(n, poses, joints, feet, residuals, stable, pose_index, n_poses):
    """(solutions, poses) of one item of a batch: poses (>= n, 4, 4), joints and feet
    (>= n, 3, 3), the lists residuals, stable, pose_index (n each); as a single call's
    (the same _fk_block decoder)."""
    pose_rows = _fk_block.rows(poses, n)
    solutions = _fk_block.solutions(FKSolution, n, pose_rows, _fk_block.rows(joints, n), _fk_block.rows(feet, n),
                                    residuals, stable, pose_index)
    return solutions, _fk_block.distinct_poses(solutions, n_poses, pose_rows, poses, copy_poses=False)


def _result(buffers: _Buffers, k: int, mask: np.ndarray, case: str) -> FKResult:
    """FKResult of item k of a batch, its solutions and poses built on first access."""
    n = int(buffers.count[k])
    result = _new_object(FKResult)  # a frozen dataclass: its fields set without __setattr__
    for name, value in (("total", int(buffers.total[k])), ("case", case), ("closest", float(buffers.closest[k])),
                        ("status", _STATUS[int(buffers.status[k])]), ("sensed", mask),
                        ("consistent", bool(buffers.consistent[k])),
                        ("_raw", (n, buffers.poses[k], buffers.joints[k], buffers.feet[k],
                                  buffers.residuals[k, :n].tolist(), buffers.stable[k, :n].tolist(),
                                  buffers.pose_index[k, :n].tolist(), int(buffers.n_poses[k])))):
        _set_object(result, name, value)
    return result


@dataclass(frozen=True)
class FKBatch:
    """Forward displacement of N readings with one mask (arrays of fixed capacity 16).

    ``poses`` (N, 16, 4, 4), ``joints`` and ``feet`` (N, 16, 3, 3), ``residuals`` (N, 16), ``stable``
    (N, 16), ``pose_index`` (N, 16; -1 beyond the count): the first ``count[k]`` entries of item
    k are its solutions; ``total``, ``closest``, ``status``, ``n_poses`` (distinct body poses),
    ``consistent``: (N,) as in :class:`FKResult`. ``result(k)`` gives item k as an
    :class:`FKResult`.

    ``poses``, ``joints``, ``feet`` and ``residuals`` are views of one block of memory (one
    allocation per call, which the heap reuses): keeping any one of them keeps all four's
    memory, about 4.5 KB per item; copy the one you keep to release the rest.
    """

    poses: np.ndarray
    joints: np.ndarray
    feet: np.ndarray
    residuals: np.ndarray
    stable: np.ndarray
    count: np.ndarray
    total: np.ndarray
    closest: np.ndarray
    status: np.ndarray
    sensed: np.ndarray = field(repr=False)
    _buffers: _Buffers = field(repr=False)
    _model: object = field(repr=False)
    pose_index: np.ndarray = field(default=None)  # type: ignore[assignment]
    n_poses: np.ndarray = field(default=None)  # type: ignore[assignment]
    consistent: np.ndarray = field(default=None)  # type: ignore[assignment]

    def result(self, k: int) -> FKResult:
        return _result(self._buffers, k, self.sensed, "-".join(str(int(n)) for n in self.sensed.sum(axis=1)))


# A single call solves into a block of its result's own (see _fk_block: no scratch to copy,
# nothing shared between threads, whose calls cffi runs without the GIL).
_allocate, _BLOCK = _fk_block.allocate, _fk_block.BLOCK
_from_buffer = ffi.from_buffer
_strider_module = None


_default_model = None  # legs 1-3 of the default geometry's Robot, as C takes them


def _default_model_pointer():
    global _default_model
    _default_model = stance_poe_pointer((_strider_module or _strider())._DEFAULT_GEOMETRY)
    return _default_model


def _strider():
    """parloco_gen.strider (imported once; it imports this module at its end)."""
    global _strider_module
    if _strider_module is None:
        from . import strider as module
        _strider_module = module
    return _strider_module


_solve = lib.parloco_py_stance_fk
_solve_batch = lib.parloco_stance_forward_displacement_batch
_NULL = ffi.NULL
_set_raw, _set_entry = _FKOutputs._raw.__set__, _FKOutputs._entry.__set__  # type: ignore[attr-defined]
# The single call's fixed inputs as parloco_py_fk_setup (src/parloco_gen/_python_calls.h) and
# its mask entry (see _validated_mask), validated once, by (the bool (3, 3) mask's bytes, the
# float64 (3,) base sides' bytes or None, the float tolerance): a robot's program passes the
# same ones again and again, and the call then passes C four arguments (against eleven, two
# lookups and a pointer to the reading before; with the reading's bytes and the result's own
# block, Table 3.4's call went from C + 3.95 to C + 2.30 us in bench/bench_python_overhead.py).
_SETUPS: dict = {}


def _new_setup(mask_entry, sides_pointer, tolerance: float):
    """parloco_py_fk_setup of a validated mask entry, base sides (a cffi double[3] or NULL)
    and tolerance: legs 1-3 of three."""
    return fk_setup(3, (0, 1, 2), mask_entry[1].tolist(), None if sides_pointer == _NULL else sides_pointer[0:3],
                    tolerance)


def _forward_one(model, reading: bytes, setup, mask_entry):
    """One C forward displacement (``model``: legs 1-3 of STriDER's Robot, ``reading``: the nine
    angles' bytes) and its FKResult (every field but sensed read off its block on first
    access); None when C says BAD_INPUT."""
    block = _allocate(_BLOCK)
    if _solve(model, setup, reading, _NULL, block) == 3:  # PARLOCO_BAD_INPUT: let the checks name the argument
        return None
    result = _new_object(FKResult)  # a frozen dataclass: its fields decoded from the block when read
    _set_raw(result, block)
    _set_entry(result, mask_entry)
    return result


def forward_displacement(joints, sensed, geometry=None, base_sides=None, tolerance=1e-6):
    """Every body pose and joint set consistent with the sensed joints (Sec. 2.3).

    ``joints``: (3, 3), row i = (theta2i, theta3i, theta4i) [rad]; entries that are not sensed
    are ignored (NaN is fine). ``sensed``: (3, 3) boolean mask, at least six sensed and at least
    one per leg (3-3-3, 3-3-2, 3-3-1, 3-2-2, 3-2-1 and 2-2-2 in any leg order). ``base_sides``:
    (d12, d23, d31) [m], required unless all nine are sensed. ``tolerance`` [m]: the largest
    base-side error of readings called consistent (``FKResult.consistent``). It decides nothing
    else but for 2-2-2: every other case refines its closed-form candidates by least squares
    over the unsensed joints (Levenberg-Marquardt on the loop constraints of Sec. 2.3) and
    returns each assembly mode's best fit, noisy or not (those within the tolerance or within
    10x the best residual). 2-2-2 solves its square loop equations exactly, and the tolerance
    is its acceptance test of a root.

    Returns :class:`FKResult` (no exception for inconsistent readings: ``consistent`` is False
    and ``closest`` says how far off they are). Batched: joints (N, 3, 3) with one mask loops in
    C and returns :class:`FKBatch` (entries beyond an item's ``count`` are NaN; an item with a
    NaN, inf or too large sensed reading gets status BAD_INPUT and no solutions). Raises
    ValueError for a bad mask, shapes, base sides that are not a triangle, and (single call) a
    NaN, inf or too large sensed joint.
    """
    if geometry is None:
        model = _default_model or _default_model_pointer()
    else:
        strider = _strider_module or _strider()
        if not isinstance(geometry, strider.Geometry):
            strider._model(geometry)  # raises the strider module's error for a wrong type
        model = geometry.__dict__.get("_stance_poe_pointer") or stance_poe_pointer(geometry)
    # The common single call, inline (a Python call costs ~0.1 us): a float64 (3, 3) reading, a
    # bool (3, 3) mask, float64 (3,) base sides or None and a float tolerance seen before. C
    # checks the reading; a refused one takes the path below, whose checks name the problem.
    if type(joints) is np.ndarray and type(sensed) is np.ndarray and type(tolerance) is float \
            and joints.dtype is _FLOAT64 and joints.shape == (3, 3) and sensed.dtype is _BOOL \
            and sensed.shape == (3, 3):
        sides_key = lengths_key(base_sides)
        cached = _SETUPS.get((sensed.tobytes(), sides_key, tolerance)) if sides_key is not UNKEYED else None
        if cached is not None:  # (as _forward_one, written out inline)
            block = _allocate(_BLOCK)
            if _solve(model, cached[0], joints.tobytes(), _NULL, block) != 3:  # PARLOCO_BAD_INPUT
                result = _new_object(FKResult)
                _set_raw(result, block)
                _set_entry(result, cached[1])
                return result
    if type(sensed) is np.ndarray:
        mask_entry = _BOOL_MASKS.get(sensed.tobytes()) if sensed.dtype is _BOOL and sensed.shape == (3, 3) \
            else _RAW_MASKS.get((sensed.dtype.char, sensed.shape, sensed.tobytes()))
    else:
        mask_entry = None
    if mask_entry is None:
        mask_entry = _validated_mask(sensed)
    mask, c_mask = mask_entry[0], mask_entry[1]
    sides_pointer = _sides_pointer(base_sides, mask)
    if type(tolerance) is not float:
        try:
            tolerance = float(tolerance)
        except (TypeError, ValueError):
            raise ValueError(f"tolerance must be a finite non-negative length, got {tolerance!r}") from None
    if not 0.0 <= tolerance < math.inf:
        raise ValueError(f"tolerance must be a finite non-negative length, got {tolerance!r}")
    single = type(joints) is np.ndarray and joints.dtype is _FLOAT64 and joints.shape == (3, 3)
    if single:  # one float64 reading: C checks it (the checks below run only when C refuses it)
        values = joints
    else:
        values = _joints(joints, mask)  # raises for a bad sensed reading
        single = values.ndim == 2
    if single:
        setup = _new_setup(mask_entry, sides_pointer, tolerance)
        if type(sensed) is np.ndarray and sensed.dtype is _BOOL and sensed.shape == (3, 3) \
                and len(_SETUPS) < _CACHE_LIMIT:  # the fast path's key (see _SETUPS)
            sides_key = lengths_key(base_sides)
            if sides_key is not UNKEYED:
                _SETUPS[sensed.tobytes(), sides_key, tolerance] = (setup, mask_entry)
        result = _forward_one(model, values.tobytes(), setup, mask_entry)
        if result is None:  # C refused the reading: the checks name the problem
            _joints(joints, mask)
            raise ValueError("forward_displacement: invalid input (PARLOCO_BAD_INPUT)")  # pragma: no cover
        return result
    batch_shape = values.shape[:-2]
    flat = np.ascontiguousarray(values.reshape(-1, 3, 3))
    count = flat.shape[0]
    out = _Buffers(count)
    sides = _NULL  # the batch takes each item's foot distances: the base sides for every item
    if sides_pointer != _NULL:
        sides_array = np.tile(np.frombuffer(ffi.buffer(sides_pointer, 24)), count)
        sides = double_ptr(sides_array)
    status = _solve_batch(
        count, model, double_ptr(flat), int_ptr(c_mask), sides, _NULL, tolerance,
        double_ptr(out.poses), double_ptr(out.joints), double_ptr(out.feet), double_ptr(out.residuals),
        int_ptr(out.stable), int_ptr(out.count), int_ptr(out.total), double_ptr(out.closest),
        int_ptr(out.status), int_ptr(out.pose_index), int_ptr(out.n_poses), int_ptr(out.consistent))
    if status != Status.OK:  # pragma: no cover - mask, sides and tolerance validated above
        raise ValueError("forward_displacement: the batch was refused (PARLOCO_BAD_INPUT)")
    shape = batch_shape
    return FKBatch(poses=out.poses.reshape(shape + (MAX_SOLUTIONS, 4, 4)),
                   joints=out.joints.reshape(shape + (MAX_SOLUTIONS, 3, 3)),
                   feet=out.feet.reshape(shape + (MAX_SOLUTIONS, 3, 3)),
                   residuals=out.residuals.reshape(shape + (MAX_SOLUTIONS,)),
                   stable=out.stable.reshape(shape + (MAX_SOLUTIONS,)).astype(bool),
                   count=out.count.reshape(shape), total=out.total.reshape(shape),
                   closest=out.closest.reshape(shape), status=out.status.reshape(shape),
                   sensed=mask, _buffers=out, _model=model,
                   pose_index=out.pose_index.reshape(shape + (MAX_SOLUTIONS,)),
                   n_poses=out.n_poses.reshape(shape), consistent=out.consistent.reshape(shape).astype(bool))

_INTC = np.dtype(np.intc)


_fk_polynomial = lib.parloco_stance_fk_polynomial


def _c_triple(value, c_type, dtype):
    """Three numbers as cffi takes them without a copy (a (3,) ``dtype`` ndarray as a pointer,
    a tuple or list of three as itself), else None."""
    if type(value) is np.ndarray:
        if value.shape == (3,) and value.dtype == dtype:
            try:
                return _from_buffer(c_type, value)
            except ValueError:  # not contiguous
                return None
        return None
    if type(value) in (tuple, list) and len(value) == 3:
        return value
    return None


def fk_polynomial(joints, unsensed, geometry=None, base_sides=None, offset=0.0) -> np.ndarray:
    """The 17 coefficients (ascending) of the 2-2-2 polynomial in t = tan((theta - offset)/2),
    theta leg 1's unsensed angle; ``unsensed[i]`` in {0, 1, 2} is leg i's unsensed joint
    (theta2, theta3, theta4). Eqs. 2.16-2.17 and the Sylvester elimination
    (parloco_stance_fk_polynomial on STriDER's legs, the polynomial the 2-2-2 solve roots)."""
    strider = _strider_module or _strider()
    if geometry is None:
        geometry = strider._DEFAULT_GEOMETRY
    elif not isinstance(geometry, strider.Geometry):
        strider._model(geometry)  # raises the strider module's error for a wrong type
    model = geometry.__dict__.get("_stance_poe_pointer") or stance_poe_pointer(geometry)
    if type(joints) is np.ndarray and type(unsensed) is np.ndarray and type(base_sides) is np.ndarray \
            and type(offset) is float and joints.shape == (3, 3) and joints.dtype is _FLOAT64 \
            and unsensed.shape == (3,) and unsensed.dtype == _INTC and base_sides.shape == (3,) \
            and base_sides.dtype is _FLOAT64:  # every input an array as C takes it (inline: a call costs)
        try:
            joints_c, unsensed_c, sides_c = (_from_buffer(_DOUBLES, joints), _from_buffer(_INTS, unsensed),
                                             _from_buffer(_DOUBLES, base_sides))
        except ValueError:  # not contiguous: the general path below
            joints_c = None
        if joints_c is not None:
            coefficients = np.empty(17)
            if _fk_polynomial(model, joints_c, unsensed_c, sides_c, offset, _from_buffer(_DOUBLES, coefficients)) == 0:
                return coefficients  # else the general path below says what is wrong
    joints_pointer = exact_pointer(joints, (3, 3))
    unsensed_c, sides_c = _c_triple(unsensed, _INTS, _INTC), _c_triple(base_sides, _DOUBLES, _FLOAT64)
    if (joints_pointer is not None and unsensed_c is not None and sides_c is not None
            and type(offset) is float):  # as C takes them: C checks them, and on failure the
        coefficients = np.empty(17)      # general path below says what is wrong
        try:
            status = lib.parloco_stance_fk_polynomial(model, joints_pointer, unsensed_c, sides_c, offset,
                                                      _from_buffer(_DOUBLES, coefficients))
        except (TypeError, OverflowError):  # a list item cffi does not take as a C number
            status = Status.BAD_INPUT
        if status == 0:
            return coefficients
    values = as_array(joints, "joints", (3, 3))
    choice = np.ascontiguousarray(unsensed, dtype=np.intc)
    sides = as_array(base_sides, "base_sides", (3,))
    if choice.shape != (3,) or np.any((choice < 0) | (choice > 2)):
        raise ValueError(f"unsensed must be three joint indices in 0..2, got {unsensed!r}")
    coefficients = np.empty(17)
    if lib.parloco_stance_fk_polynomial(model, double_ptr(values), int_ptr(choice), double_ptr(sides),
                                        float(offset), double_ptr(coefficients)) != Status.OK:
        raise ValueError("fk_polynomial: joints, base_sides and offset must be finite")
    return coefficients


# ---------------------------------------------------------------------------------------
# Sensor-fault detection (Sec. 2.4)
# ---------------------------------------------------------------------------------------

@dataclass(frozen=True)
class SensorFaultReport:
    """Sec. 2.4's verdict on the nine joint readings.

    ``status``: "ok", "sensor" (one reading off: ``leg`` 1-3 and ``joint`` 2-4 name it, as in
    theta_{joint,leg}), "leg" (two or more off in one leg: ``leg`` names it) or
    "multiple_legs" (faults in more than one leg: only the case can be detected).
    ``side_errors``: Step 1's |P_i - P_j| - p_i p_j for (d12, d23, d31) [m].
    ``solution_sets``: Step 2, for each reading l of the suspect leg kept as sensed, the feet
    of that leg over the 3-3-1 solutions (body frame) [m]. ``common``: which of those sets
    share a solution. ``confirmation``: the two-leg method's findings (dict).
    ``pair_distances``: for each pair of those sets, the distance between their closest feet
    [m] (inf when a set is empty or a continuum). With noisy readings a verdict "leg" whose
    closest pair lies just above ``tol`` while the other pairs are far off points at a
    near-tangential intersection amplifying the noise: ``tol`` has to be larger there.
    """

    status: str
    leg: int | None
    joint: int | None
    side_errors: np.ndarray
    tolerance: float
    solution_sets: dict = field(default_factory=dict)
    common: list = field(default_factory=list)
    confirmation: dict = field(default_factory=dict)
    evidence: str = ""
    pair_distances: dict = field(default_factory=dict)


def _feet_in_body(joints: np.ndarray, model) -> np.ndarray:
    feet = np.empty((3, 3))
    for leg in range(3):
        lib.parloco_strider_leg_foot_in_body(model + lib.PARLOCO_STRIDER_LEG_MODEL_SIZE * leg,
                                             double_ptr(np.ascontiguousarray(joints[leg])),
                                             double_ptr(feet[leg]))
    return feet


def _sphere_circle_points(poe, joints, leg, unsensed, centre, radius):
    """C_lj (leg ``leg``'s foot over joint ``unsensed``) against the sphere about ``centre``."""
    points, angles = np.empty(6), np.empty(2)
    n = ffi.new("int *")
    lib.parloco_stance_fk_circle_sphere_points(poe, leg, double_ptr(np.ascontiguousarray(joints[leg])),
                                               unsensed, double_ptr(np.ascontiguousarray(centre)),
                                               float(radius), double_ptr(points), double_ptr(angles), n)
    return points.reshape(2, 3)[: max(n[0], 0)]


def _share(a: np.ndarray, b: np.ndarray, tol: float) -> bool:
    others = b.tolist()  # at most two points each: Python floats, not numpy's per-call overhead
    return any(math.dist(x, y) <= tol for x in a.tolist() for y in others)


def detect_sensor_faults(joints, geometry=None, base_sides=None, tol=1e-6) -> SensorFaultReport:
    """Sec. 2.4.1: which joint sensors disagree with the premeasured base triangle.

    ``joints``: all nine readings (3, 3) [rad]; ``base_sides``: the premeasured (d12, d23, d31)
    [m]; ``tol``: the tolerance of Step 1's side check and of "common solution" [m].
    Step 1 compares the base the nine readings produce with base_sides; Step 2 re-solves the
    suspect leg k with one of its readings at a time (3-3-1, a sphere, torus or ring against
    C_{i,j}) and looks for common solutions; the two-leg method (SP_ji against C_lj) confirms.
    """
    from ._stance_fit import detect_sensor_faults as detect_on_robot
    from ._strider_robot import strider_robot
    from .strider import _DEFAULT_GEOMETRY, _model

    model = _model(geometry)
    readings = as_array(joints, "joints", (3, 3))
    if readings.ndim != 2:
        raise ValueError(f"joints must have shape (3, 3), got {readings.shape}")
    if not np.all(np.isfinite(readings)):
        raise ValueError("joints contains NaN or inf")
    if base_sides is None:
        raise ValueError("base_sides (the premeasured d12, d23, d31) is required")
    sides = _base_sides(base_sides, np.zeros((3, 3), dtype=bool))
    if not (np.isfinite(tol) and tol > 0):
        raise ValueError(f"tol must be a positive length, got {tol!r}")
    # Sec. 2.4.1 as every robot's three-leg stance runs it (Robot.detect_sensor_faults on
    # STriDER's robot; this report has no pose, so none is re-estimated); this layer renames:
    # legs 1-3, joints theta2-theta4, the base sides.
    general = detect_on_robot(strider_robot(geometry or _DEFAULT_GEOMETRY), readings, (0, 1, 2),
                              foot_distances=sides, tol=float(tol), estimate_pose=False)
    errors = np.array(list(general.side_errors.values()))  # (d12, d23, d31): the stance's pairs
    if general.status == "ok":
        return SensorFaultReport("ok", None, None, errors, tol,
                                 evidence="Step 1: all three base sides match")
    if general.status == "multiple_legs":
        return SensorFaultReport(
            "multiple_legs", None, None, errors, tol,
            evidence=f"Step 1: {int(np.sum(np.abs(errors) > tol))} base side(s) off; a single faulty "
                     "leg changes exactly the two sides that meet at its foot")
    k = int(general.leg)  # type: ignore[arg-type]  # "sensor" and "leg" name their leg
    i, j = ((0, 1), (1, 2), (2, 0))[(k + 1) % 3]  # the base side that does not meet P_k (d12, d23, d31)
    foot_sets = {joint + 2: feet for joint, feet in general.foot_sets.items()}
    distances = {(a + 2, b + 2): d for (a, b), d in general.pair_distances.items()}
    common = [(a + 2, b + 2) for a, b in general.common]
    continua = [joint + 2 for joint, (_, status) in general.joint_refits.items() if status == "SINGULAR"]
    confirmation = _two_leg_check(model, stance_poe_pointer(geometry or _DEFAULT_GEOMETRY), readings, sides,
                                  i, j, k, tol)
    if general.status == "sensor":
        faulty = int(general.joint) + 2  # type: ignore[arg-type]  # "sensor" names its joint
        return SensorFaultReport(
            "sensor", k + 1, faulty, errors, tol, foot_sets, common, confirmation, pair_distances=distances,
            evidence=f"Step 1: the sides at leg {k + 1}'s foot are off; Step 2: the 3-3-1 solutions "
                     f"keeping theta{common[0][0]} and theta{common[0][1]} agree, the one keeping "
                     f"theta{faulty} does not")
    if not common:
        (a, b), closest = min(distances.items(), key=lambda item: item[1])
        return SensorFaultReport(
            "leg", k + 1, None, errors, tol, foot_sets, common, confirmation, pair_distances=distances,
            evidence=f"Step 1: the sides at leg {k + 1}'s foot are off; Step 2: no two of its "
                     "3-3-1 solution sets share a solution, so two or more of its sensors are off "
                     f"(closest: the sets keeping theta{a} and theta{b}, {closest:.2g} m apart, tol {tol:g} m)")
    why = (f"keeping theta{continua} gives a continuum of solutions (C_(i,j) lies on its locus, "
           "a singular configuration), consistent with either of the others"
           if continua else f"common pairs {common}")
    return SensorFaultReport(
        "leg", k + 1, None, errors, tol, foot_sets, common, confirmation, pair_distances=distances,
        evidence=f"Step 1: the sides at leg {k + 1}'s foot are off; Step 2 is ambiguous ({why}): "
                 "the leg is marked, not a sensor")


def _two_leg_check(model, poe, readings, sides, i, j, k, tol) -> dict:
    """Sec. 2.4.1's second method: SP_ji (sphere about P_i) against C_lj, l = 2, 3, 4 (``model``:
    the strider leg model of the feet, ``poe``: legs 1-3 of STriDER's Robot for the circles)."""
    feet = _feet_in_body(readings, model)
    side = {(0, 1): sides[0], (1, 2): sides[1], (0, 2): sides[2]}

    def d(a, b):
        return side[(min(a, b), max(a, b))]

    def sets(anchor, leg):
        return {l + 2: _sphere_circle_points(poe, readings, leg, l, feet[anchor], d(anchor, leg))
                for l in range(3)}

    def common_point(groups):
        values = list(groups.values())
        return any(_share(values[a], values[b], tol) for a, b in itertools.combinations(range(3), 2))

    ij = sets(i, j)
    ki, kj = sets(i, k), sets(j, k)
    return {
        f"legs {i + 1} and {j + 1} accurate": common_point(ij),
        f"leg {k + 1} has a failed sensor": not (common_point(ki) and common_point(kj)),
        f"leg {k + 1} has two or more failed sensors":
            all(len(v) == 0 for v in ki.values()) and all(len(v) == 0 for v in kj.values()),
    }
