"""The output block of one forward displacement call, decoded into its solution records.

parloco_py_stance_forward_displacement (src/parloco_gen/_python_calls.c) writes a single
call's whole result into one buffer of doubles: poses (16 per solution slot), solution joints
(9), feet (9), residuals (1), closest, then as doubles (exact small integers) stable (one per
slot), pose index (one per slot), n_solutions, n_total, n_poses, consistent. Both
strider.forward_displacement and Robot.forward_displacement keep their own copy of it and build
their records from it when a field is first read, here.

Reading every field of the six solutions of Table 3.4's 2-2-2 call cost 16-18 us from Python
(issue 15 item 2) when each solution was built field by field (a slice, a reshape and a row
iterator per array, a list per scalar column). Here the call's arrays come from three reshapes
of the block and an ``operator.itemgetter`` of the first n rows (one C call makes the n views;
a row iterator costs ~0.19 us a view on this host, indexing ~0.1 us), the scalars from one
``tolist`` of the block's tail, and the records from one ``map`` over them (no Python loop).
"""
from __future__ import annotations

import operator
from itertools import repeat

from ._core import lib

MAX_SOLUTIONS = lib.PARLOCO_STANCE_MAX_FK_SOLUTIONS
_M = MAX_SOLUTIONS
JOINTS_AT = 16 * _M  # offsets in the block of doubles
FEET_AT = JOINTS_AT + 9 * _M
RESIDUALS_AT = FEET_AT + 9 * _M
CLOSEST_AT = RESIDUALS_AT + _M
FLAGS_AT = CLOSEST_AT + 1  # stable (M), then pose index (M)
COUNTS_AT = FLAGS_AT + 2 * _M  # n_solutions, n_total, n_poses, consistent
SIZE = COUNTS_AT + 4
# offsets in the block's tail (from RESIDUALS_AT on), read as one list of Python floats
_CLOSEST, _STABLE, _INDEX, _COUNTS = _M, _M + 1, 2 * _M + 1, 3 * _M + 1
_new_tuple = tuple.__new__  # a NamedTuple from its values without its Python-level __new__


def _first_rows(n: int):
    """A callable giving the first n rows of an array as a tuple of views (one C call)."""
    if n == 0:
        return lambda array: ()
    if n == 1:
        return lambda array: (array[0],)
    return operator.itemgetter(*range(n))


_ROWS = [_first_rows(n) for n in range(_M + 1)]


def decode(out, record: type, copy_poses: bool):
    """(solutions, distinct poses, total, closest, consistent) of a block copy ``out``.

    ``solutions``: a list of ``record`` (a NamedTuple of pose, joints, feet, residual, stable,
    pose_index), its arrays views of ``out``; the distinct poses (one per assembly mode, in
    order of first appearance) are those views, or with ``copy_poses`` rows of one copy of them
    (a result whose poses are arrays of their own)."""
    tail = out[RESIDUALS_AT:].tolist()
    n, total, n_poses, consistent = (int(value) for value in tail[_COUNTS:])
    rows = _ROWS[n]
    poses = rows(out[:JOINTS_AT].reshape(_M, 4, 4))
    joints_and_feet = out[JOINTS_AT:RESIDUALS_AT].reshape(2, _M, 3, 3)
    solutions: list = list(map(_new_tuple, repeat(record, n),
                               zip(poses, rows(joints_and_feet[0]), rows(joints_and_feet[1]), tail[:n],
                                   map(bool, tail[_STABLE:_STABLE + n]), map(int, tail[_INDEX:_INDEX + n]))))
    if n_poses == n:  # every solution its own assembly mode (pose indices 0, 1, ..., n - 1)
        distinct = _ROWS[n](out[:16 * n].reshape(n, 4, 4).copy()) if copy_poses else poses
    else:
        first: dict = {}
        for solution in solutions:
            first.setdefault(solution.pose_index, solution.pose)
        distinct = tuple(first[index].copy() if copy_poses else first[index] for index in sorted(first))
    return solutions, distinct, total, tail[_CLOSEST], consistent != 0
