"""Input coercion and validation shared by the Python API (numpy in, numpy out)."""
from __future__ import annotations

from typing import Sequence

import numpy as np

from ._core import ffi

RIGID_TOLERANCE = 1e-9  # PARLOCO_RIGID_TOLERANCE in parloco_common.h
_DOUBLES = ffi.typeof("double[]")
_INTS = ffi.typeof("int[]")
# A cffi block a call's outputs are written into and its result keeps: not cleared (C writes
# every value that is read).
uncleared_allocate = ffi.new_allocator(should_clear_after_alloc=False)


def as_array(value, name: str, trailing: tuple[int, ...]) -> np.ndarray:
    """``value`` as a C-contiguous float64 array whose last dims are ``trailing``."""
    if type(value) is np.ndarray and value.shape == trailing and value.dtype == np.float64 \
            and value.flags.c_contiguous:
        return value  # the common single-call case, without the general checks
    try:
        array = np.asarray(value, dtype=np.float64)
        shape = array.shape
        array = np.ascontiguousarray(array)
    except (TypeError, ValueError) as exc:
        raise ValueError(f"{name} must be numeric with shape (..., {_dims(trailing)}): {exc}") from None
    if len(shape) < len(trailing) or shape[len(shape) - len(trailing):] != trailing:
        raise ValueError(
            f"{name} must have shape ({_dims(trailing)}) or (N, ..., {_dims(trailing)}), "
            f"got {shape}"
        )
    return array


def _dims(shape: tuple[int, ...]) -> str:
    return ", ".join(str(n) for n in shape)


def require_finite(array: np.ndarray, name: str) -> None:
    if not np.all(np.isfinite(array)):
        raise ValueError(f"{name} contains NaN or inf")


def require_rigid(pose: np.ndarray, name: str = "pose") -> None:
    """A 4x4 rigid transform: finite, R orthonormal with det +1, last row (0, 0, 0, 1)."""
    require_finite(pose, name)
    rotation = pose[:3, :3]
    if np.max(np.abs(pose[3] - (0.0, 0.0, 0.0, 1.0))) > RIGID_TOLERANCE:
        raise ValueError(f"{name} must have last row (0, 0, 0, 1), got {pose[3]}")
    if (np.max(np.abs(rotation)) > 1.0 + RIGID_TOLERANCE  # (also keeps R^T R from overflowing)
            or np.max(np.abs(rotation.T @ rotation - np.eye(3))) > RIGID_TOLERANCE
            or abs(np.linalg.det(rotation) - 1.0) > RIGID_TOLERANCE):
        raise ValueError(f"{name}[:3, :3] must be a rotation matrix (orthonormal and det +1 to "
                         f"{RIGID_TOLERANCE:g}; float32 rotations are not accurate enough)")


class Batch:
    """Broadcasts inputs over their leading (batch) dimensions for a C batch loop.

    Each input is passed to C with a stride in doubles: the item size when it varies over the
    batch, 0 when one value is broadcast; other broadcasts are materialised.
    """

    def __init__(self, arrays: Sequence[tuple[np.ndarray, int]]):
        leading = [a.shape[: a.ndim - nd] for a, nd in arrays]
        try:
            self.shape = np.broadcast_shapes(*leading)
        except ValueError:
            raise ValueError(
                "batch dimensions do not broadcast: " + ", ".join(str(s) for s in leading)
            ) from None
        self.count = int(np.prod(self.shape, dtype=np.int64))
        self.items = []
        for (array, nd), lead in zip(arrays, leading):
            item = array.shape[array.ndim - nd:]
            size = int(np.prod(item, dtype=np.int64))
            if lead == self.shape:
                self.items.append((array, size))
            elif lead == () or int(np.prod(lead, dtype=np.int64)) == 1:
                self.items.append((np.ascontiguousarray(array.reshape(item)), 0))
            else:
                full = np.ascontiguousarray(np.broadcast_to(array, self.shape + item))
                self.items.append((full, size))

    def pointer(self, k: int):
        return ffi.from_buffer(_DOUBLES, self.items[k][0])

    def stride(self, k: int) -> int:
        return self.items[k][1]


_FLOAT64 = np.dtype(np.float64)
_from_buffer = ffi.from_buffer


def exact_pointer(value, shape: tuple[int, ...]):
    """cffi pointer to ``value`` (no copy) when it already is a C-contiguous float64 ndarray of
    exactly ``shape``, else None: the single-call fast paths, whose other inputs take the
    general coercion and checks (as_array)."""
    if type(value) is np.ndarray and value.shape == shape and value.dtype is _FLOAT64:
        try:
            return _from_buffer(_DOUBLES, value)
        except ValueError:  # not C-contiguous
            return None
    return None


def double_ptr(array: np.ndarray):
    """cffi pointer to a C-contiguous float64 array (no copy)."""
    return ffi.from_buffer(_DOUBLES, array)


def int_ptr(array: np.ndarray):
    return ffi.from_buffer(_INTS, array)
