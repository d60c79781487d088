"""The output block of one forward displacement call, and the solution records of a call.

parloco_py_stance_fk (src/parloco_gen/_python_calls.c) writes a single call's whole result
into one block of doubles: poses (16 per solution slot), solution joints (9), feet (9), then a
compact tail: n_solutions, n_total, n_poses, consistent, status, closest, and the first
n_solutions residuals, stable flags and pose indices (as doubles: exact small integers), zeros
to its end. Both strider.forward_displacement and Robot.forward_displacement solve into a
block of their result's own (``allocate(BLOCK)``, no copy) and build their records from it when
a field is first read (:func:`decode`); an item of a batch builds its records from the batch's
arrays with the same :func:`solutions` and :func:`distinct_poses`.

Reading every field of the six solutions of Table 3.4's 2-2-2 call cost 16-18 us from Python
(issue 15 item 2) when each solution was built field by field (a slice, a reshape and a row
iterator per array, a list per scalar column). Here the call's arrays come from three reshapes
of the block and an ``operator.itemgetter`` of the first n rows (one C call makes the n views;
a row iterator costs ~0.19 us a view on this host, indexing ~0.1 us), the scalars from one
``ffi.unpack`` of the compact tail, and the records from one ``map`` over them (no Python
loop).
"""
from __future__ import annotations

import operator
from itertools import repeat

import numpy as np

from ._arrays import uncleared_allocate
from ._core import ffi, lib

MAX_SOLUTIONS = lib.PARLOCO_STANCE_MAX_FK_SOLUTIONS


def batch_solution_arrays(count: int) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """A batch's (poses (count, M, 4, 4), joints (count, M, 3, 3), feet (count, M, 3, 3),
    residuals (count, M)), M = MAX_SOLUTIONS, NaN beyond what the C loop writes: views of one
    allocation of 35 M doubles per item, for strider.forward_displacement's and
    Robot.forward_displacement's batches.

    One block, not four arrays: as four, the poses' lifted glibc's mmap threshold to its size
    and the others came from the heap, whose free top then exceeded the trim threshold (twice
    the mmap threshold) and went back to the kernel after every call, so that each call
    page-faulted its 9 MB (2,000 items) in again: these buffers took 6-9 ms for 2,000 items
    (3-4.5 us per item, timeit best of 15), against 0.6 ms as one block, which lifts the
    threshold to its own size and is reused from the heap; Table 3.4's reading batched over
    2,000 went from 12.0-12.2 to 8.8-9.1 us per item (alternated runs). Keeping one of the four
    keeps the block's memory (the batch results hold all four)."""
    size = count * MAX_SOLUTIONS
    block = np.full(35 * size, np.nan)
    return (block[:16 * size].reshape(count, MAX_SOLUTIONS, 4, 4),
            block[16 * size:25 * size].reshape(count, MAX_SOLUTIONS, 3, 3),
            block[25 * size:34 * size].reshape(count, MAX_SOLUTIONS, 3, 3),
            block[34 * size:].reshape(count, MAX_SOLUTIONS))
_M = MAX_SOLUTIONS
JOINTS_AT = 16 * _M  # offsets in the block of doubles
FEET_AT = JOINTS_AT + 9 * _M
TAIL_AT = FEET_AT + 9 * _M  # the compact tail: the six scalars, then 3 n_solutions values
TAIL_SIZE = 3 * _M + 6
SIZE = TAIL_AT + TAIL_SIZE

# A result's own block: one uncleared cffi allocation (~0.18 us on this host, against ~0.36 us
# for a numpy copy of a reused scratch block and ~0.45 us for a fresh array and its cffi
# pointer); C writes every value that is read (poses, joints and feet of the first
# n_solutions slots, the whole tail).
# (callers write ``allocate(BLOCK)`` inline: a Python function around it costs ~0.06 us more)
BLOCK = ffi.typeof(f"double[{SIZE}]")
allocate = uncleared_allocate
_unpack, _buffer, _float64, _ndarray = ffi.unpack, ffi.buffer, np.dtype(np.float64), np.ndarray
_new_tuple = tuple.__new__  # a NamedTuple from its values without its Python-level __new__


def counts(block) -> list:
    """n_solutions, n_total, n_poses, consistent, status (floats: exact small integers) and
    closest of a call's block."""
    return _unpack(block + TAIL_AT, 6)


def _first_rows(n: int):
    """A callable giving the first n rows of an array as a tuple of views (one C call)."""
    if n == 0:
        return lambda array: ()
    if n == 1:
        return lambda array: (array[0],)
    return operator.itemgetter(*range(n))


_ROWS = [_first_rows(n) for n in range(_M + 1)]


def solutions(record: type, n: int, poses: tuple, joints: tuple, feet: tuple, residuals, stable, pose_index) -> list:
    """The ``n`` records (a NamedTuple of pose, joints, feet, residual, stable, pose_index) of
    one call: its arrays the views ``poses``, ``joints`` and ``feet`` (n each, see
    :func:`rows`), its scalars from the sequences ``residuals``, ``stable`` and ``pose_index``
    (n each)."""
    return list(map(_new_tuple, repeat(record, n),
                    zip(poses, joints, feet, residuals, map(bool, stable), map(int, pose_index))))


def rows(array, n: int) -> tuple:
    """The first ``n`` rows of ``array`` as a tuple of views (one C call)."""
    return _ROWS[n](array)


def distinct_poses(records: list, n_poses: int, pose_rows: tuple, poses, copy_poses: bool) -> tuple:
    """The distinct poses of ``records`` (one per assembly mode, in order of first appearance):
    the records' pose views ``pose_rows``, or with ``copy_poses`` rows of one copy of them (a
    result whose poses are arrays of their own); ``poses`` is the array they are rows of."""
    n = len(records)
    if n_poses == n:  # every solution its own assembly mode (pose indices 0, 1, ..., n - 1)
        return _ROWS[n](poses[:n].copy()) if copy_poses else pose_rows
    first: dict = {}
    for record in records:
        first.setdefault(record.pose_index, record.pose)
    return tuple(first[index].copy() if copy_poses else first[index] for index in sorted(first))


def decode(block, record: type, copy_poses: bool):
    """(solutions, distinct poses) of a call's block: the records' arrays are views of it (see
    :func:`solutions` and :func:`distinct_poses`)."""
    n = int(block[TAIL_AT])
    tail = _unpack(block + TAIL_AT + 6, 3 * n)
    buffer = _buffer(block, 8 * TAIL_AT)  # (one array object per output, made with its shape)
    poses = _ndarray((n, 4, 4), _float64, buffer)
    pose_rows = _ROWS[n](poses)
    records = solutions(record, n, pose_rows, _ROWS[n](_ndarray((n, 3, 3), _float64, buffer, 8 * JOINTS_AT)),
                        _ROWS[n](_ndarray((n, 3, 3), _float64, buffer, 8 * FEET_AT)), tail[:n], tail[n:2 * n],
                        tail[2 * n:])
    return records, distinct_poses(records, int(block[TAIL_AT + 2]), pose_rows, poses, copy_poses)


def fk_setup(n_legs: int, legs, sensed: list, distances, tolerance: float):
    """parloco_py_fk_setup (src/parloco_gen/_python_calls.h) of validated inputs: the robot's
    leg count, the three stance legs, the C flags of the (n_legs, 3) mask as a list, the three
    foot distances (a sequence of floats) or None, the tolerance [m]."""
    setup = ffi.new("parloco_py_fk_setup *")
    setup.n_legs = n_legs
    setup.legs = list(legs)
    setup.sensed = sensed
    if distances is not None:
        setup.has_foot_distances = 1
        setup.foot_distances = list(distances)
    setup.tolerance = tolerance
    return setup


_FLOATS = (float, np.float64)
UNKEYED = object()  # lengths that key no kept setup


def lengths_key(lengths):
    """The key of three lengths (base sides, foot distances) among kept setups: None for None,
    a float64 (3,) array's bytes, a tuple or list of three floats as a tuple, else UNKEYED (not
    kept: validated anew each call). A bytes key never equals a tuple, and equal keys are equal
    lengths (only floats: 1 + 0j or True would equal 1.0 as a key but not pass the checks)."""
    if lengths is None:
        return None
    if type(lengths) is np.ndarray:
        return lengths.tobytes() if lengths.dtype is _float64 and lengths.shape == (3,) else UNKEYED
    if (type(lengths) is tuple or type(lengths) is list) and len(lengths) == 3:
        key = tuple(lengths)
        if type(key[0]) in _FLOATS and type(key[1]) in _FLOATS and type(key[2]) in _FLOATS:
            return key
    return UNKEYED
