"""STriDER in triple stance (thesis Ch. 1-3): geometry, body pose, feet, inverse displacement.

Units: metres and radians. Frames (thesis Fig. 1.5, Table 1.2):

- the global frame {O} is fixed to the ground; ``pose`` is ``o_T_b``, the 4x4 pose of the
  body frame {B} in {O} (row-major, last row 0 0 0 1);
- leg i (1, 2, 3) leaves the body at angle psi_i (0, 120, 240 deg) about z_B:
  H_B^{0i} = Rz(psi_i) Tx(L0); its chain is standard DH (Table 1.2 with alpha_2 = +90 deg);
- ``joints`` is (3, 3): row i = (theta2i, theta3i, theta4i) = rotator, flexure, knee, the
  DH angles of Table 1.2; ``feet`` is (3, 3): row i = foot P_i in {O}.

Every function accepts leading batch dimensions ((N, 4, 4) poses, (N, 3, 3) feet or joints);
the loop then runs in C and the result is ``(values, status)`` with ``status`` an int array of
:class:`parloco_gen.Status` per item instead of an exception.
"""
from __future__ import annotations

import math
import warnings
from dataclasses import dataclass, field
from typing import Sequence, Union

import numpy as np

from ._arrays import (
    _DOUBLES,
    _FLOAT64,
    Batch,
    as_array,
    double_ptr,
    exact_pointer,
    int_ptr,
    require_finite,
    require_rigid,
)
from ._core import ffi, lib
from ._errors import SingularConfigurationWarning, Status, UnreachableError

__all__ = [
    "Geometry",
    "body_pose",
    "feet_from_joints",
    "inverse_displacement",
    "leg_frames",
    "forward_displacement",
    "fk_polynomial",
    "case_name",
    "detect_sensor_faults",
    "Tracker",
    "FKResult",
    "FKSolution",
    "FKBatch",
    "SensorFaultReport",
    "KNEE_BRANCHES",
    "MAX_LENGTH",
    "ROTATOR_BRANCHES",
]  # + the instantaneous kinematics of Ch. 4-5, from _strider_jacobian (end of this file)

PerLeg = Union[float, Sequence[float]]

#: Knee branch names and their sign (thesis "elbow down" is theta4 < 0, Eq. 2.6's minus root).
KNEE_BRANCHES = {"down": lib.PARLOCO_STRIDER_KNEE_DOWN, "up": lib.PARLOCO_STRIDER_KNEE_UP}
#: Rotator branch names: Eq. 2.5's theta2, or theta2 + pi.
ROTATOR_BRANCHES = {
    "normal": lib.PARLOCO_STRIDER_ROTATOR_NORMAL,
    "flipped": lib.PARLOCO_STRIDER_ROTATOR_FLIPPED,
}
_LEGS = lib.PARLOCO_STRIDER_LEGS
_LEG_MODEL = lib.PARLOCO_STRIDER_LEG_MODEL_SIZE
_from_buffer = ffi.from_buffer
#: Python scalar types taken as one value without numpy (the single-call fast paths).
_SCALARS = (float, int)
#: Largest accepted link length [m] (PARLOCO_STRIDER_MAX_LENGTH in parloco_strider.h).
MAX_LENGTH = 1e6


def _per_leg(name: str, value: PerLeg) -> Union[float, tuple[float, float, float]]:
    try:
        array = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise ValueError(f"Geometry.{name} must be a number or three per-leg values, "
                         f"got {value!r}") from None
    if value is None or isinstance(value, (str, bytes)):
        raise ValueError(f"Geometry.{name} must be a number or three per-leg values, got {value!r}")
    if array.ndim == 0:
        number = float(array)
        values = (number,)
        result: Union[float, tuple[float, float, float]] = number
    else:
        if array.shape != (3,):
            raise ValueError(f"Geometry.{name} must be a number or three per-leg values, "
                             f"got shape {array.shape}")
        values = tuple(float(v) for v in array)  # type: ignore[assignment]
        result = values  # type: ignore[assignment]
    if not all(math.isfinite(v) for v in values):
        raise ValueError(f"Geometry.{name} must be finite, got {value!r}")
    return result


@dataclass(frozen=True)
class Geometry:
    """STriDER's link lengths [m] and constant angles [rad]; defaults: the thesis prototype.

    Each field is one number for all three legs or three per-leg values. L0: body link
    (body centre to abductor), L1: hip link (0 on the prototype), L2: pelvis, L3: thigh,
    L4: shank; theta1: the abductor angle, held constant (Sec. 2.2); leg_angles: psi_i, the
    angle of leg i about z_B (0, 120, 240 deg, Fig. 1.5). L3, L4 > 0 and L0, L1, L2 >= 0, all
    finite and at most MAX_LENGTH; ValueError otherwise.
    """

    L0: PerLeg = 0.0935
    L1: PerLeg = 0.0
    L2: PerLeg = 0.0935
    L3: PerLeg = 0.5
    L4: PerLeg = 1.3
    theta1: PerLeg = 0.0
    leg_angles: Sequence[float] = field(
        default=(0.0, 2.0 * math.pi / 3.0, 4.0 * math.pi / 3.0)
    )

    def __post_init__(self) -> None:
        for name in ("L0", "L1", "L2", "L3", "L4", "theta1"):
            object.__setattr__(self, name, _per_leg(name, getattr(self, name)))
        angles = _per_leg("leg_angles", self.leg_angles)
        if isinstance(angles, float):
            raise ValueError("Geometry.leg_angles must be three per-leg angles")
        object.__setattr__(self, "leg_angles", angles)
        table = self.per_leg()
        for column, name in ((0, "L0"), (1, "L1"), (2, "L2")):
            if np.any(table[:, column] < 0.0):
                raise ValueError(f"Geometry.{name} must be >= 0, got {getattr(self, name)!r}")
        for column, name in ((3, "L3"), (4, "L4")):
            if np.any(table[:, column] <= 0.0):
                raise ValueError(f"Geometry.{name} must be > 0, got {getattr(self, name)!r}")
        for column, name in enumerate(("L0", "L1", "L2", "L3", "L4")):
            if np.any(table[:, column] > MAX_LENGTH):
                raise ValueError(f"Geometry.{name} must be <= {MAX_LENGTH:g} m (headroom in "
                                 f"double precision for its squares and products), got "
                                 f"{getattr(self, name)!r}")
        model = np.empty(lib.PARLOCO_STRIDER_MODEL_SIZE)
        if lib.parloco_strider_model_init(double_ptr(table), double_ptr(model)) != Status.OK:
            raise ValueError("Geometry: L3 and L4 are too small or too large for double precision "
                             f"(L3^2 + L4^2 and 1/(2 L3 L4) must be finite): {self!r}")
        object.__setattr__(self, "_model", model)
        pointer = double_ptr(model)
        object.__setattr__(self, "_model_ptr", pointer)
        object.__setattr__(self, "_leg_model_ptrs", tuple(pointer + _LEG_MODEL * leg
                                                          for leg in range(_LEGS)))

    def per_leg(self) -> np.ndarray:
        """(3, 7) array, row i = (L0, L1, L2, L3, L4, theta1, psi) of leg i + 1."""
        columns = [np.broadcast_to(np.asarray(getattr(self, n), dtype=float), (3,))
                   for n in ("L0", "L1", "L2", "L3", "L4", "theta1", "leg_angles")]
        return np.ascontiguousarray(np.stack(columns, axis=1))

    def model(self) -> np.ndarray:
        """The C model (PARLOCO_STRIDER_MODEL_SIZE doubles) of parloco_strider_model_init."""
        return self._model.copy()  # type: ignore[attr-defined]


_DEFAULT_GEOMETRY = Geometry()


def _model(geometry: Geometry | None):
    """cffi pointer to the geometry's precomputed C model."""
    if geometry is None:
        return _DEFAULT_GEOMETRY._model_ptr  # type: ignore[attr-defined]
    if not isinstance(geometry, Geometry):
        raise ValueError(f"geometry must be a parloco_gen.strider.Geometry, got {type(geometry).__name__}")
    return geometry._model_ptr  # type: ignore[attr-defined]


def _branch_array(value, table: dict, name: str):
    try:
        labels = [value] * _LEGS if isinstance(value, str) else list(value)
    except TypeError:  # None, a number
        labels = []
    if len(labels) != _LEGS or not all(isinstance(v, str) and v in table for v in labels):
        raise ValueError(f"{name} must be one of {sorted(table)} or three of them, got {value!r}")
    return ffi.new("int[3]", [table[v] for v in labels])


_BRANCH_CACHE: dict = {}


def _branches(knee, rotator):
    """(knee, rotator) as two cffi int[3] arrays, cached for the hashable spellings."""
    try:
        return _BRANCH_CACHE[knee, rotator]
    except (KeyError, TypeError):
        pass
    pair = (_branch_array(knee, KNEE_BRANCHES, "knee"),
            _branch_array(rotator, ROTATOR_BRANCHES, "rotator"))
    try:
        _BRANCH_CACHE[knee, rotator] = pair
    except TypeError:  # unhashable (a list): not cached
        pass
    return pair


def body_pose(roll, pitch, yaw, position=(0.0, 0.0, 0.0)) -> np.ndarray:
    """Body pose o_T_b (4, 4) with R = Rz(yaw) Ry(pitch) Rx(roll) (Table 3.1's convention).

    Angles in radians, position in metres. Arrays broadcast: angles of shape (N,) and/or
    position of shape (N, 3) give (N, 4, 4) (computed in C). Raises ValueError on NaN/inf.
    """
    if (type(roll) in _SCALARS and type(pitch) in _SCALARS and type(yaw) in _SCALARS
            and type(position) in (tuple, list) and len(position) == 3
            and type(position[0]) in _SCALARS and type(position[1]) in _SCALARS
            and type(position[2]) in _SCALARS):  # one pose from Python numbers
        # One finiteness test of the sums (finite terms can overflow one: then test each).
        if not (math.isfinite(roll + pitch + yaw)
                and math.isfinite(position[0] + position[1] + position[2])):
            if not (math.isfinite(roll) and math.isfinite(pitch) and math.isfinite(yaw)):
                raise ValueError("roll/pitch/yaw contains NaN or inf")
            if not all(math.isfinite(v) for v in position):
                raise ValueError("position contains NaN or inf")
        o_T_b = np.empty((4, 4))  # cffi passes the position list/tuple as a double[3]
        lib.parloco_strider_body_pose(roll, pitch, yaw, position, _from_buffer(_DOUBLES, o_T_b))
        return o_T_b
    angles = [np.asarray(a, dtype=np.float64) for a in (roll, pitch, yaw)]
    position_array = as_array(position, "position", (3,))
    lead = np.broadcast_shapes(*(a.shape for a in angles), position_array.shape[:-1])
    stacked = np.ascontiguousarray(np.stack([np.broadcast_to(a, lead) for a in angles], axis=-1))
    positions = np.ascontiguousarray(np.broadcast_to(position_array, lead + (3,)))
    for array, name in ((stacked, "roll/pitch/yaw"), (positions, "position")):
        require_finite(array, name)
    count = int(np.prod(lead, dtype=np.int64))
    out = np.empty(lead + (4, 4))
    status = np.empty(lead, dtype=np.intc)
    lib.parloco_strider_body_pose_batch(count, double_ptr(stacked), double_ptr(positions),
                                        double_ptr(out), int_ptr(status))
    return out


def _check_status_scalar(status: int, what: str) -> None:
    if status == Status.BAD_INPUT:
        raise ValueError(f"{what}: invalid input (PARLOCO_BAD_INPUT)")


def feet_from_joints(joints, pose, geometry: Geometry | None = None):
    """Feet (3, 3) in the global frame, row i = P_i, from joints (3, 3) and pose o_T_b.

    Batched: joints (N, 3, 3) and/or pose (N, 4, 4) give ``(feet (N, 3, 3), status (N,))``.
    """
    model = _model(geometry)
    joints_pointer, pose_pointer = exact_pointer(joints, (3, 3)), exact_pointer(pose, (4, 4))
    if joints_pointer is not None and pose_pointer is not None:  # one reading, as C takes it
        feet = np.empty((3, 3))
        if lib.parloco_strider_feet_from_joints(model, pose_pointer, joints_pointer,
                                                _from_buffer(_DOUBLES, feet)) == 0:
            return feet  # else: the checks below name the bad argument
    joints_array = as_array(joints, "joints", (3, 3))
    pose_array = as_array(pose, "pose", (4, 4))
    if joints_array.ndim == 2 and pose_array.ndim == 2:
        feet = np.empty((3, 3))
        status = lib.parloco_strider_feet_from_joints(
            model, double_ptr(pose_array), double_ptr(joints_array), double_ptr(feet))
        if status != Status.OK:  # diagnose in Python to name the argument
            require_finite(joints_array, "joints")
            require_rigid(pose_array, "pose")
            _check_status_scalar(status, "feet_from_joints")
        return feet
    batch = Batch([(pose_array, 2), (joints_array, 2)])
    feet = np.empty(batch.shape + (3, 3))
    status_array = np.empty(batch.shape, dtype=np.intc)
    lib.parloco_strider_feet_from_joints_batch(
        batch.count, model, batch.pointer(0), batch.stride(0),
        batch.pointer(1), batch.stride(1), double_ptr(feet), int_ptr(status_array))
    return feet, status_array


def inverse_displacement(pose, feet, geometry: Geometry | None = None,
                         knee="down", rotator="normal"):
    """Joint angles (3, 3), row i = (theta2i, theta3i, theta4i), from body pose and feet.

    Thesis Eqs. 2.1-2.8. ``knee``: "down" (the thesis's elbow down, theta4 < 0) or "up";
    ``rotator``: "normal" (Eq. 2.5) or "flipped" (theta2 + pi); each may also be a sequence of
    three, one per leg. Angles are wrapped into (-pi, pi].

    Raises :class:`parloco_gen.UnreachableError` naming the leg whose foot is out of reach,
    ValueError for wrong shapes, NaN/inf, or a pose that is not rigid. When a foot lies on its
    rotator axis (Eq. 5.1) theta2 is arbitrary: a valid solution is returned with a
    :class:`parloco_gen.SingularConfigurationWarning`.

    Batched: pose (N, 4, 4) and/or feet (N, 3, 3) give ``(joints (N, 3, 3), status (N,))``,
    status per item BAD_INPUT, else UNREACHABLE if any leg is out of reach, else SINGULAR if
    any leg is singular, else OK (NaN joints for BAD_INPUT and for the unreachable legs).
    """
    # Fast path for one pose as C-contiguous float64 arrays with branches seen before (a
    # controller's call): the checks inlined, since each Python call here is ~10% of the time.
    if (type(pose) is np.ndarray and type(feet) is np.ndarray and pose.shape == (4, 4)
            and feet.shape == (3, 3) and pose.dtype is _FLOAT64 and feet.dtype is _FLOAT64
            and (geometry is None or type(geometry) is Geometry)):
        try:
            knee_signs, rotator_signs = _BRANCH_CACHE[knee, rotator]
            pose_pointer, feet_pointer = ffi.from_buffer(_DOUBLES, pose), ffi.from_buffer(_DOUBLES, feet)
        except (KeyError, TypeError, ValueError):  # new or unhashable branches, not C-contiguous
            pass
        else:
            joints = np.empty((3, 3))
            if lib.parloco_strider_inverse_displacement(
                    (geometry or _DEFAULT_GEOMETRY)._model_ptr, pose_pointer, feet_pointer,  # type: ignore[attr-defined]
                    knee_signs, rotator_signs, ffi.from_buffer(_DOUBLES, joints), ffi.NULL) == 0:
                return joints
    model = _model(geometry)
    knee_signs, rotator_signs = _branches(knee, rotator)
    pose_array = as_array(pose, "pose", (4, 4))
    feet_array = as_array(feet, "feet", (3, 3))
    if pose_array.ndim == 2 and feet_array.ndim == 2:
        joints = np.empty((3, 3))
        first = lib.parloco_strider_inverse_displacement(
            model, double_ptr(pose_array), double_ptr(feet_array),
            knee_signs, rotator_signs, double_ptr(joints), ffi.NULL)
        if first == Status.OK:
            return joints
        # Slow path: name the argument or the leg.
        require_rigid(pose_array, "pose")
        require_finite(feet_array, "feet")
        leg_status = np.empty(3, dtype=np.intc)
        lib.parloco_strider_inverse_displacement(
            model, double_ptr(pose_array), double_ptr(feet_array),
            knee_signs, rotator_signs, double_ptr(joints), int_ptr(leg_status))
        for leg, status in enumerate(leg_status, start=1):
            if status == Status.UNREACHABLE:
                raise UnreachableError(
                    f"foot of leg {leg} at {feet_array[leg - 1].tolist()} is out of reach "
                    f"(Eq. 2.7: |cos theta4| > 1)", leg=leg)
            _check_status_scalar(int(status), f"inverse_displacement, leg {leg}")
        singular = [leg for leg, s in enumerate(leg_status, start=1) if s == Status.SINGULAR]
        if singular:
            warnings.warn(
                f"leg(s) {singular}: the foot lies on the rotator axis (Eq. 5.1); theta2 is "
                "arbitrary and the returned value is one of infinitely many",
                SingularConfigurationWarning, stacklevel=2)
        return joints
    batch = Batch([(pose_array, 2), (feet_array, 2)])
    joints = np.empty(batch.shape + (3, 3))
    status_array = np.empty(batch.shape, dtype=np.intc)
    lib.parloco_strider_inverse_displacement_batch(
        batch.count, model, batch.pointer(0), batch.stride(0),
        batch.pointer(1), batch.stride(1), knee_signs, rotator_signs,
        double_ptr(joints), int_ptr(status_array))
    return joints, status_array


def leg_frames(joints, geometry: Geometry | None = None) -> np.ndarray:
    """(3, 5, 4, 4): for each leg, b_T_k of the abductor, rotator, flexure, knee, foot frames.

    In the body frame; Table 1.2's chain. ``joints`` is (3, 3) as everywhere.
    """
    _model(geometry)  # checks the type
    joints_pointer = exact_pointer(joints, (3, 3))
    if joints_pointer is None:
        joints_array = as_array(joints, "joints", (3, 3))
        if joints_array.ndim != 2:
            raise ValueError(f"joints must have shape (3, 3), got {joints_array.shape}")
        joints_pointer = double_ptr(joints_array)
    if not lib.parloco_all_finite(joints_pointer, 9):
        raise ValueError("joints contains NaN or inf")
    frames = np.empty((3, 5, 4, 4))
    frames_pointer = _from_buffer(_DOUBLES, frames)
    leg1, leg2, leg3 = (geometry or _DEFAULT_GEOMETRY)._leg_model_ptrs  # type: ignore[attr-defined]
    lib.parloco_strider_leg_frames(leg1, joints_pointer, frames_pointer)
    lib.parloco_strider_leg_frames(leg2, joints_pointer + 3, frames_pointer + 80)
    lib.parloco_strider_leg_frames(leg3, joints_pointer + 6, frames_pointer + 160)
    return frames


from ._strider_fk import (  # noqa: E402  (forward displacement builds on the above)
    FKBatch,
    FKResult,
    FKSolution,
    SensorFaultReport,
    case_name,
    detect_sensor_faults,
    fk_polynomial,
    forward_displacement,
)
from . import _strider_jacobian  # noqa: E402
from ._strider_jacobian import *  # noqa: E402,F401,F403  (Ch. 4-5: jacobians, singularity, ...)

__all__ += _strider_jacobian.__all__


# The fault-tolerant tracker (issue: state estimation every control cycle): src/parloco_gen/_tracker.py
from ._tracker import StriderTracker as Tracker  # noqa: E402
