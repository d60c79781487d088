"""The general 3R leg (three revolute joints with arbitrary axes, a point foot) over its C
module parloco_leg_general_3r: model building and every inverse-kinematics branch.

Frames and units: everything in the leg's base frame at zero joint angles, metres and
radians; the joint axes w_i through points q_i, the home foot p0, and
foot(theta) = e^{[S1] th1} e^{[S2] th2} e^{[S3] th3} p0 (product of exponentials).
"""
from __future__ import annotations

import numpy as np

from ._arrays import as_array, double_ptr, int_ptr, require_finite
from ._core import ffi, lib
from ._errors import Status

MODEL_SIZE = lib.PARLOCO_LEG_GENERAL_3R_MODEL_SIZE
MAX_BRANCHES = lib.PARLOCO_LEG_GENERAL_3R_MAX_BRANCHES
#: The formulation chosen per leg at model time (parloco_leg_general_3r_formulation).
FORMULATIONS = {
    lib.PARLOCO_LEG_GENERAL_3R_GENERAL: "general",
    lib.PARLOCO_LEG_GENERAL_3R_INTERSECTING: "intersecting",
    lib.PARLOCO_LEG_GENERAL_3R_COPLANAR: "coplanar",
}


def general_3r_model(axes, points, foot) -> np.ndarray:
    """The C model of one leg: ``axes`` (3, 3) rows w1, w2, w3 (any nonzero length), ``points``
    (3, 3) a point of each axis [m], ``foot`` (3,) the home foot [m], all in the base frame.

    Raises ValueError for NaN/inf, a zero axis, coincident consecutive axes, a home foot on
    axis 3 or a leg whose foot cannot move in three directions (see
    parloco_leg_general_3r_model_init in parloco_leg_general_3r.h).
    """
    axes = as_array(axes, "axes", (3, 3))
    points = as_array(points, "points", (3, 3))
    foot = as_array(foot, "foot", (3,))
    for array, name in ((axes, "axes"), (points, "points"), (foot, "foot")):
        if array.ndim != {"foot": 1}.get(name, 2):
            raise ValueError(f"{name} must be one leg's, got shape {array.shape}")
        require_finite(array, name)
    model = np.empty(MODEL_SIZE)
    if lib.parloco_leg_general_3r_model_init(double_ptr(axes), double_ptr(points), double_ptr(foot),
                                             double_ptr(model)) != Status.OK:
        raise ValueError("degenerate leg: a zero axis, coincident consecutive axes, the home foot "
                         "on axis 3, or a foot that cannot move in three directions")
    return model


def general_3r_formulation(model: np.ndarray) -> str:
    """Which formulation the model's leg got: "general", "intersecting" or "coplanar"."""
    return FORMULATIONS[lib.parloco_leg_general_3r_formulation(double_ptr(_model(model)))]


def general_3r_ik(model: np.ndarray, foot) -> tuple[np.ndarray, np.ndarray, Status]:
    """Every inverse-kinematics branch of one leg for a foot target (3,) in the base frame:
    ``joints`` (n, 3) [rad, wrapped into (-pi, pi]], ``residual`` (n,) |foot(joints) - target|
    [m] and the C status (OK; UNREACHABLE with n = 0; SINGULAR when a joint is free, set to 0).
    Branches are sorted by theta1, then theta2, then theta3.
    """
    model = _model(model)
    foot = as_array(foot, "foot", (3,))
    if foot.ndim != 1:
        raise ValueError(f"foot must have shape (3,), got {foot.shape} (see general_3r_ik_batch)")
    joints = np.empty((MAX_BRANCHES, 3))
    residual = np.empty(MAX_BRANCHES)
    count = ffi.new("int *")
    status = lib.parloco_leg_general_3r_ik(double_ptr(model), double_ptr(foot), double_ptr(joints),
                                           double_ptr(residual), count)
    if status == Status.BAD_INPUT:
        raise ValueError("foot contains NaN or inf")
    return joints[: count[0]], residual[: count[0]], Status(status)


def general_3r_ik_batch(model: np.ndarray, feet) -> tuple[np.ndarray, np.ndarray, np.ndarray,
                                                           np.ndarray]:
    """general_3r_ik over feet (..., 3), looping in C: ``joints`` (..., 4, 3) and ``residual``
    (..., 4), NaN beyond each item's ``n_branches`` (...,), and ``status`` (...,) per item."""
    model = _model(model)
    feet = as_array(feet, "feet", (3,))
    shape = feet.shape[:-1]
    count = int(np.prod(shape, dtype=np.int64))
    joints = np.empty(shape + (MAX_BRANCHES, 3))
    residual = np.empty(shape + (MAX_BRANCHES,))
    n_branches = np.empty(shape, dtype=np.intc)
    status = np.empty(shape, dtype=np.intc)
    lib.parloco_leg_general_3r_ik_batch(count, double_ptr(model), double_ptr(feet), 3,
                                        double_ptr(joints), double_ptr(residual), int_ptr(n_branches),
                                        int_ptr(status))
    return joints, residual, n_branches, status


def _model(model) -> np.ndarray:
    model = as_array(model, "model", (MODEL_SIZE,))
    if model.ndim != 1 or not lib.parloco_leg_general_3r_model_valid(double_ptr(model)):
        raise ValueError("model must come from general_3r_model")
    return model
