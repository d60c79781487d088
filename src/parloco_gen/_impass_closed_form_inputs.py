"""Input checks and C-call helpers shared by the Ch. 7-8 closed-form wrappers.

The closed forms (``_impass_constraint``, ``_impass_turning``) are compiled C
(generated/parloco_impass_topology.c, derived by SymPy in derive/robots/impass_topology.py).
Their wrappers validate with these helpers, call C and wrap the results; ValueError names the
offending argument.
"""

from __future__ import annotations

import math

import numpy as np

from ._core import ffi
from ._errors import Status
from ._impass_wheels import Geometry, _geometry_lengths


#: Largest |input| of the Ch. 7-8 functions (PARLOCO_IMPASS_TOPOLOGY_RANGE in C).
TOPOLOGY_RANGE = 1e6
_FLOATS = (float, np.float64)  # scalars that take the single-call fast paths


def _number(value, name: str) -> float:
    if type(value) in _FLOATS and -TOPOLOGY_RANGE <= value <= TOPOLOGY_RANGE:  # (False for NaN)
        return float(value)  # (np.float64 -> float)
    try:
        number = float(value)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be a number, got {value!r}") from None
    if not math.isfinite(number):
        raise ValueError(f"{name} must be finite, got {value!r}")
    if abs(number) > TOPOLOGY_RANGE:
        raise ValueError(f"{name} must be at most {TOPOLOGY_RANGE:g} in magnitude "
                         f"(PARLOCO_IMPASS_TOPOLOGY_RANGE), got {value!r}")
    return number


def _positive(value, name: str) -> float:
    if type(value) in _FLOATS and 0.0 < value <= TOPOLOGY_RANGE:  # the common case, one test
        return float(value)
    number = _number(value, name)
    if not number > 0.0:
        raise ValueError(f"{name} must be > 0, got {value!r}")
    return number


def _nonnegative(value, name: str) -> float:
    if type(value) in _FLOATS and 0.0 <= value <= TOPOLOGY_RANGE:  # the common case, one test
        return float(value)
    number = _number(value, name)
    if not number >= 0.0:
        raise ValueError(f"{name} must be >= 0, got {value!r}")
    return number


def _float_array(value, name: str) -> np.ndarray:
    """``value`` as a C-contiguous float64 array of its own shape (0-d for a scalar)."""
    try:
        return np.array(value, dtype=np.float64, order="C")
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be numeric, got {value!r}") from None




def _axle_length(geometry) -> float:
    if geometry is None:  # the default, without building (and validating) a Geometry per call
        return Geometry.axle_length
    return _geometry_lengths(geometry)[0]


_DOUBLE_ARRAYS: dict = {}  # n -> the cffi type double[n] (ffi.new of a type skips the parse)


def _doubles(n: int):
    try:
        return ffi.new(_DOUBLE_ARRAYS[n])
    except KeyError:
        _DOUBLE_ARRAYS[n] = ffi.typeof(f"double[{n}]")
        return ffi.new(_DOUBLE_ARRAYS[n])


def _bad(status: int, function: str) -> None:  # pragma: no cover - every input is checked first
    raise ValueError(f"{function}: invalid input ({Status(status).name})")
