"""The raw batched leg IK call (parloco_leg_rprr_ik_batch) on a leg's runtime model, for the
tests that compare it with the single calls bit for bit."""
from __future__ import annotations

import numpy as np

from parloco_gen._core import ffi, lib


def rprr_ik_batch(leg, feet):
    """parloco_leg_rprr_ik_batch over feet (N, 3): joints (N, 12: 4 slots of 3), residuals (N, 4),
    slot statuses (N, 4), within-limits flags (N, 4), item statuses (N,)."""
    n = len(feet)
    joints, residual = np.empty((n, 12)), np.empty((n, 4))
    branch_status, within = np.empty((n, 4), dtype=np.intc), np.empty((n, 4), dtype=np.intc)
    status = np.empty(n, dtype=np.intc)
    feet = np.ascontiguousarray(feet, dtype=float)
    lib.parloco_leg_rprr_ik_batch(
        n, ffi.cast("double *", leg._poe.ctypes.data), ffi.cast("double *", leg._rprr.ctypes.data),
        ffi.cast("double *", leg._c_limits.ctypes.data), ffi.cast("double *", feet.ctypes.data),
        ffi.cast("double *", joints.ctypes.data), ffi.cast("double *", residual.ctypes.data),
        ffi.cast("int *", branch_status.ctypes.data), ffi.cast("int *", within.ctypes.data),
        ffi.cast("int *", status.ctypes.data))
    return joints, residual, branch_status, within, status
