"""IMPASS in "1-1" contact (thesis Ch. 9): forward kinematics with the spherical tail, the
virtual serial models, and inverse kinematics.

Units: any consistent length unit (the thesis uses inches) and radians. Frames (Sec. 9.1):

- the body frame {b} has its origin at the middle of the axle, x_b toward the wheel whose
  spoke touches at P1 (p1 = [+l_a/2, 0, -d1]), y_b forward in the body's plane;
- the ground frame {o} has its origin at the contact P2, x_o toward P1 and z_o up
  (z_o along x_o x (P2 - P3), Eq. 9.6); ``pose`` is o_T_b = H_O^B (Eq. 9.8), 4x4;
- actual joints: theta, the wheels' phase (Eq. 9.3 as printed), and d1, d2, the contacting
  spokes' lengths from the wheel centres; contact "parallel" (both spokes at theta) or "skew"
  (the second spoke at theta - pi/3, Eq. 9.2* as corrected in docs/errata.md);
- virtual joints (Sec. 9.4.1): (Theta1, D2, gamma) for parallel contact (Eq. 9.13*, 9.13**)
  and (Theta1, Theta2, gamma) for skew contact (Eq. 9.14 as reconstructed in docs/conventions.md).

Every configuration of a "1-1" contact case belongs to a topology with a constant: the spoke
difference dd = d1 - d2 for parallel contact (Eq. 9.4; 0 for "parallel & equal") and the
contact distance e = |P1 P2| for skew contact (Eq. 9.4*). Inverse kinematics takes it as
``spoke_difference`` or ``contact_distance`` (the forward kinematics result reports both).

Feasibility (:data:`FLAGS`): every inverse kinematics branch is returned with four labels;
``feasible`` is their conjunction. The thesis gives the angle rule (Theta1 and gamma in
[-pi/2, pi/2], after Eqs. 9.27, 9.28 and 9.30) and says the tail's upper sphere is "imaginary"
and that spoke lengths are bounded; the others are this package's reading of those remarks:

- ``physical_branch``: in the ground frame of Eq. 9.6 the sphere centre is above the ground
  (C_c,G = +R) and the tail touches behind the pivot line P1P2 (C_b,G < 0) — the forward
  kinematics' physical tangent branch (its other branch fails it);
- ``lower_hemisphere``: the tail touches below the sphere's centre in the body frame
  (P3_z < C_c): only the lower part of the sphere exists on the prototype;
- ``spokes_in_range``: 0 <= d1, d2 <= spoke_length;
- ``angles_in_range``: Theta1 and gamma in [-pi/2, pi/2].
"""
from __future__ import annotations

import math
import warnings
from dataclasses import dataclass, field
import threading
from typing import Mapping, Optional, Sequence

import numpy as np

from ._arrays import _DOUBLES, _INTS, as_array, double_ptr, int_ptr, require_finite, uncleared_allocate
from ._core import ffi, lib
from ._errors import SingularConfigurationWarning, Status, UnreachableError
from ._lazy_record import LazyFields, Record, _set

__all__ = [
    "Geometry",
    "ForwardResult",
    "ForwardBatch",
    "Solution",
    "SolutionBatch",
    "forward_kinematics",
    "inverse_kinematics",
    "virtual_serial_pose",
    "actual_joints",
    "joints_from_pose",
    "CONTACTS",
    "TARGETS",
    "FLAGS",
]

#: Contact cases (Figs. 9.1, 9.2).
CONTACTS = {"parallel": lib.PARLOCO_IMPASS_PARALLEL, "skew": lib.PARLOCO_IMPASS_SKEW}
#: The specifiable entries of H_O^B (Eq. 9.10): y_b = (h12, h22, h32), B = (h14, h24, h34).
TARGETS = ("h12", "h22", "h32", "h14", "h24", "h34")
#: Target pairs solved in closed form by the virtual serial models, in their C order.
_PAIRS = {
    ("h14", "h24"): lib.PARLOCO_IMPASS_H14_H24,
    ("h14", "h34"): lib.PARLOCO_IMPASS_H14_H34,
    ("h24", "h34"): lib.PARLOCO_IMPASS_H24_H34,
    ("h12", "h22"): lib.PARLOCO_IMPASS_H12_H22,
    ("h12", "h32"): lib.PARLOCO_IMPASS_H12_H32,
    ("h22", "h32"): lib.PARLOCO_IMPASS_H22_H32,
}
#: Feasibility labels and their bits (enum parloco_impass_flags); see the module docstring.
FLAGS = {
    "physical_branch": lib.PARLOCO_IMPASS_PHYSICAL_BRANCH,
    "lower_hemisphere": lib.PARLOCO_IMPASS_LOWER_HEMISPHERE,
    "spokes_in_range": lib.PARLOCO_IMPASS_SPOKES_IN_RANGE,
    "angles_in_range": lib.PARLOCO_IMPASS_ANGLES_IN_RANGE,
}
_FEASIBLE = lib.PARLOCO_IMPASS_FEASIBLE
_N = lib.PARLOCO_IMPASS_MAX_SOLUTIONS
_METHODS = ("virtual_serial", "forward_model")
#: Python scalar types taken as one value without numpy (the single-call fast paths).
_SCALARS = (float, int)
#: Results are frozen dataclasses; their single-call builders fill a bare instance's fields
#: (the same attributes __init__ would set) instead of paying a frozen __setattr__ per field.
_new = object.__new__


@dataclass(frozen=True)
class Geometry:
    """IMPASS's dimensions (Table 9.1; inches there, any consistent unit works).

    axle_length: l_a, between the two wheels' spoke planes; tail_center: the centre of the
    tail's spherical surface in the body frame; tail_radius: its radius R; spoke_length: the
    longest a spoke extends (the spoke range of the feasibility labels).
    """

    axle_length: float = 16.0
    tail_center: Sequence[float] = (0.0, -35.0, 14.0)
    tail_radius: float = 21.0
    spoke_length: float = 23.5

    def __post_init__(self) -> None:
        try:
            center = np.asarray(self.tail_center, dtype=float)
        except (TypeError, ValueError):
            center = np.zeros(0)
        if center.shape != (3,) or isinstance(self.tail_center, (str, bytes)):
            raise ValueError(f"Geometry.tail_center must be three numbers, got {self.tail_center!r}")
        object.__setattr__(self, "tail_center", tuple(float(v) for v in center))
        for name in ("axle_length", "tail_radius", "spoke_length"):
            raw = getattr(self, name)
            try:
                value = float(raw) if np.ndim(raw) == 0 and not isinstance(raw, (str, bytes)) \
                    else math.nan
            except (TypeError, ValueError):
                value = math.nan
            if not math.isfinite(value) or value <= 0.0:
                raise ValueError(f"Geometry.{name} must be a finite number > 0, got {raw!r}")
            object.__setattr__(self, name, value)
        if not all(math.isfinite(v) for v in self.tail_center):
            raise ValueError(f"Geometry.tail_center must be finite, got {self.tail_center!r}")
        array = np.array([self.axle_length, *self.tail_center, self.tail_radius, self.spoke_length])
        if lib.parloco_impass_check_geometry(double_ptr(array)) != Status.OK:
            raise ValueError("Geometry: every dimension must be at most 1e6 in magnitude and "
                             "axle_length, tail_radius, spoke_length at least 1e-6 and at least "
                             "1e-9 of the largest "
                             f"(parloco_impass_check_geometry), got {tuple(array)}")
        object.__setattr__(self, "_array", array)
        object.__setattr__(self, "_ptr", double_ptr(array))

    def array(self) -> np.ndarray:
        """(l_a, C_a, C_b, C_c, R, L), the C geometry (PARLOCO_IMPASS_GEOMETRY_SIZE doubles)."""
        return self._array.copy()  # type: ignore[attr-defined]


_DEFAULT_GEOMETRY = Geometry()


def _geometry(geometry: Optional[Geometry]) -> Geometry:
    if geometry is None:
        return _DEFAULT_GEOMETRY
    if not isinstance(geometry, Geometry):
        raise ValueError(f"geometry must be a parloco_gen.impass.Geometry, got {type(geometry).__name__}")
    return geometry


def _contact(contact) -> int:
    try:
        return CONTACTS[contact]
    except (KeyError, TypeError):
        raise ValueError(f"contact must be one of {sorted(CONTACTS)}, got {contact!r}") from None


def _setup(contact, geometry: Optional[Geometry], spoke_difference, contact_distance) -> tuple:
    """(geometry, contact code, topology constant) of a call, validated: the common one (default
    geometry, parallel contact, a float spoke difference within PARLOCO_IMPASS_MAX_LENGTH) read
    off directly, any other through _geometry, _contact and _topology (in that order)."""
    if geometry is None and type(contact) is str and contact == "parallel" and contact_distance is None \
            and type(spoke_difference) is float and -1e6 <= spoke_difference <= 1e6:
        return _DEFAULT_GEOMETRY, _PARALLEL, spoke_difference
    geo = _geometry(geometry)
    code = _contact(contact)
    return geo, code, _topology(contact, geo, spoke_difference, contact_distance)


def _fresh_pointer(value, shape: tuple):
    """(value, its cffi pointer) when ``value`` is a C-contiguous float64 ndarray of ``shape``
    (no copy), else (None, None)."""
    if type(value) is np.ndarray and value.shape == shape and value.dtype is _FLOAT64:
        try:
            return value, _from_buffer(_DOUBLES, value)
        except ValueError:  # not C-contiguous
            pass
    return None, None


def _topology(contact: str, geometry: Geometry, spoke_difference, contact_distance) -> float:
    """The topology constant passed to C: dd (parallel) or e (skew), validated."""
    if contact == "parallel":
        if contact_distance is not None:
            raise ValueError("contact_distance applies to contact='skew'; parallel contact takes "
                             "spoke_difference = d1 - d2 (Eq. 9.4)")
        if spoke_difference is None:
            raise ValueError("contact='parallel' needs spoke_difference = d1 - d2, the constant of "
                             "the current topology (Eq. 9.4; 0 for equal spokes)")
        value, name = spoke_difference, "spoke_difference"
    else:
        if spoke_difference is not None:
            raise ValueError("spoke_difference applies to contact='parallel'; skew contact takes "
                             "contact_distance = |P1 P2| (Eq. 9.4*)")
        if contact_distance is None:
            raise ValueError("contact='skew' needs contact_distance = |P1 P2|, the constant of the "
                             "current topology (Eq. 9.4*)")
        value, name = contact_distance, "contact_distance"
    try:
        number = float(value)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be a number, got {value!r}") from None
    if not math.isfinite(number):
        raise ValueError(f"{name} must be finite, got {value!r}")
    if abs(number) > 1e6:  # PARLOCO_IMPASS_MAX_LENGTH (a float macro: not in the cdef)
        raise ValueError(f"{name} must be at most 1e6 in magnitude (PARLOCO_IMPASS_MAX_LENGTH), "
                         f"got {value!r}")
    if contact == "skew" and not number > geometry.axle_length:
        raise ValueError(f"contact_distance must exceed the axle length {geometry.axle_length} "
                         f"(e^2 = l_a^2 + d1^2 - d1 d2 + d2^2, Eq. 9.4*), got {value!r}")
    return number


# ---------------------------------------------------------------------------------------
# Forward kinematics
# ---------------------------------------------------------------------------------------

class _ForwardOutputs(LazyFields):
    """One single forward kinematics call's outputs, owned by its result: ``_buffer`` (53
    doubles: joints (3), both branches' poses (32), tail contacts (6), virtual joints (6),
    spoke tips (6)) and ``_branch`` (0: the result, 1: its alternate). The arrays are decoded
    (views of the buffer) when first read."""

    __slots__ = ("_buffer", "_branch")

    # the pose and the alternate alone (what is read most), the other arrays together
    _groups = {"joints": "points", "tail_contact": "points", "virtual_joints": "points", "spoke_tips": "points"}

    def _decode_pose(self) -> np.ndarray:
        at = 3 + 16 * self._branch
        return self._buffer[at:at + 16].reshape(4, 4)

    def _decode_points(self) -> None:
        buffer, branch = self._buffer, self._branch
        _set(self, "joints", buffer[:3])
        _set(self, "tail_contact", buffer[35 + 3 * branch:38 + 3 * branch])
        _set(self, "virtual_joints", buffer[41 + 3 * branch:44 + 3 * branch])
        _set(self, "spoke_tips", buffer[47:].reshape(2, 3))

    def _decode_alternate(self) -> Optional["ForwardResult"]:
        if self._branch == 1:
            return None
        alternate = _new(ForwardResult)
        _set(alternate, "_buffer", self._buffer)
        _set(alternate, "_branch", 1)
        _set(alternate, "contact", self.contact)  # type: ignore[attr-defined]
        return alternate


@dataclass(frozen=True, slots=True)
class ForwardResult(_ForwardOutputs):
    """One forward kinematics solution (Eqs. 9.1-9.8).

    pose: o_T_b (4, 4); tail_contact: P3 (3,) in the body frame; virtual_joints (3,);
    spoke_tips: (2, 3), P1 and P2 in the body frame; alternate: the same for the other
    tangent plane through P1P2 (the upper part of the sphere, sphere centre below its ground
    frame; None on the alternate itself); spoke_difference = d1 - d2 and contact_distance
    = |P1 P2| are the topology constants inverse_kinematics takes. (A single call's result
    keeps the call's outputs and builds each field when first read.)
    """

    joints: np.ndarray
    contact: str
    pose: np.ndarray
    tail_contact: np.ndarray
    virtual_joints: np.ndarray
    spoke_tips: np.ndarray
    alternate: Optional["ForwardResult"] = None

    @property
    def spoke_difference(self) -> float:
        return float(self.joints[1] - self.joints[2])

    @property
    def contact_distance(self) -> float:
        return float(np.linalg.norm(self.spoke_tips[0] - self.spoke_tips[1]))


@dataclass(frozen=True)
class ForwardBatch:
    """Batched forward kinematics: arrays with the input's batch shape in front; items whose
    status is not OK are NaN (status: parloco_gen.Status per item)."""

    pose: np.ndarray
    tail_contact: np.ndarray
    virtual_joints: np.ndarray
    alternate_pose: np.ndarray
    alternate_tail_contact: np.ndarray
    alternate_virtual_joints: np.ndarray
    status: np.ndarray


def forward_kinematics(theta, d1, d2, contact: str = "parallel",
                       geometry: Optional[Geometry] = None):
    """Body pose and tail contact from the actual joints (Eqs. 9.1-9.8).

    The tail contact P3 is in closed form: the two planes through the line P1P2 tangent to the
    tail sphere (Eq. 9.5*). The result is the physical one (sphere centre above the ground of
    Eq. 9.6); ``.alternate`` is the other. Raises :class:`parloco_gen.UnreachableError` when
    the line P1P2 meets the sphere (no tangent plane exists) and ValueError for NaN/inf or an
    unknown contact.

    Batched: array-valued theta, d1, d2 (broadcast together) give a :class:`ForwardBatch`,
    computed in one C loop; items with NaN/inf get Status.BAD_INPUT, items without a tangent
    plane Status.UNREACHABLE (their outputs are NaN).
    """
    geo = _geometry(geometry)
    code = _contact(contact)
    if type(theta) in _SCALARS and type(d1) in _SCALARS and type(d2) in _SCALARS:
        return _forward_single(geo, contact, code, float(theta), float(d1), float(d2))
    arrays = [np.asarray(v, dtype=np.float64) for v in (theta, d1, d2)]
    if all(a.ndim == 0 for a in arrays):
        return _forward_single(geo, contact, code, *(float(a) for a in arrays))
    shape = np.broadcast_shapes(*(a.shape for a in arrays))
    joints = np.ascontiguousarray(np.stack([np.broadcast_to(a, shape) for a in arrays], axis=-1))
    count = int(np.prod(shape, dtype=np.int64))
    pose = np.empty(shape + (2, 4, 4))
    tail = np.empty(shape + (2, 3))
    virtual = np.empty(shape + (2, 3))
    status_array = np.empty(shape, dtype=np.intc)
    lib.parloco_impass_forward_kinematics_batch(
        count, geo._ptr, code, double_ptr(joints), 3, double_ptr(pose),  # type: ignore[attr-defined]
        double_ptr(tail), double_ptr(virtual), int_ptr(status_array))
    return ForwardBatch(pose[..., 0, :, :], tail[..., 0, :], virtual[..., 0, :],
                        pose[..., 1, :, :], tail[..., 1, :], virtual[..., 1, :], status_array)


# One single forward kinematics call's buffer, per thread (cffi releases the GIL): the
# inputs and outputs of ForwardResult's _buffer, with the cffi pointers made once; a call
# copies it into its result before anything else can run in its thread.
_fk_scratch = threading.local()


def _new_fk_scratch():
    buffer = np.empty(53)
    p = ffi.from_buffer(_DOUBLES, buffer)
    _fk_scratch.buffers = (buffer, p, (p + 3, p + 35, p + 41, p + 47))
    return _fk_scratch.buffers


def _forward_single(geo: Geometry, contact: str, code: int, theta: float, d1: float,
                    d2: float) -> ForwardResult:
    try:
        scratch, pointer, outputs = _fk_scratch.buffers
    except AttributeError:
        scratch, pointer, outputs = _new_fk_scratch()
    scratch[0], scratch[1], scratch[2] = theta, d1, d2
    status = lib.parloco_impass_forward_kinematics(geo._ptr, code, pointer, *outputs)  # type: ignore[attr-defined]
    buffer = scratch.copy()  # the result's own (the next call reuses the scratch)
    if status != 0:
        _forward_error(status, buffer[:3], buffer[3:35])
    result = _new(ForwardResult)  # the frozen dataclass: its arrays decoded from the buffer when read
    _set(result, "_buffer", buffer)
    _set(result, "_branch", 0)
    _set(result, "contact", contact)
    return result


def _forward_error(status: int, joints: np.ndarray, pose: np.ndarray) -> None:
    if status == Status.BAD_INPUT:
        for value, name in zip(joints, ("theta", "d1", "d2")):
            if not math.isfinite(value):
                raise ValueError(f"{name} must be finite, got {value}")
        raise ValueError("forward_kinematics: invalid input (PARLOCO_BAD_INPUT)")  # pragma: no cover
    if status == Status.UNREACHABLE:
        raise UnreachableError(
            f"joints (theta, d1, d2) = {joints.tolist()}: the line through the spoke contacts "
            "P1, P2 meets the tail sphere, so no ground plane touches all three (Eq. 9.5*)")
    if np.isnan(pose[0]):
        raise UnreachableError(
            f"joints (theta, d1, d2) = {joints.tolist()}: the line through the spoke contacts "
            "P1, P2 touches the tail sphere, so the ground plane is undefined (Eq. 9.6)")
    if status == Status.SINGULAR:  # skew contact with d1 = d2 = 0: Theta2 is undefined
        warnings.warn("d1 = d2 = 0: the skew model's Theta2 is undefined (NaN virtual joints)",
                      SingularConfigurationWarning, stacklevel=3)


# ---------------------------------------------------------------------------------------
# Virtual serial models and joint maps
# ---------------------------------------------------------------------------------------

def virtual_serial_pose(virtual_joints, contact: str = "parallel",
                        geometry: Optional[Geometry] = None, spoke_difference=None,
                        contact_distance=None) -> np.ndarray:
    """o_T_b (4, 4) of the virtual serial model: Eq. 9.13* (parallel, spoke_difference != 0),
    Eq. 9.13** (parallel, spoke_difference == 0) or Eq. 9.14 (skew, contact_distance).

    ``virtual_joints``: (Theta1, D2, gamma) or (Theta1, Theta2, gamma); (N, 3) gives (N, 4, 4)
    computed in one C loop.
    """
    geo, code, topology = _setup(contact, geometry, spoke_difference, contact_distance)
    virtual, virtual_ptr = _fresh_pointer(virtual_joints, (3,))
    if virtual is None:
        virtual = as_array(virtual_joints, "virtual_joints", (3,))
        virtual_ptr = double_ptr(virtual) if virtual.ndim == 1 else None
    if virtual.ndim == 1:  # the C checks the joints; Python names the problem when it fails
        pose = np.empty((4, 4))
        status = lib.parloco_impass_virtual_serial_pose(geo._ptr, code, topology, virtual_ptr,  # type: ignore[attr-defined]
                                                        _from_buffer(_DOUBLES, pose))
        if status != Status.OK:
            _check_virtual(virtual)
            raise ValueError(f"virtual_serial_pose: invalid input ({Status(status).name})")
        return pose
    _check_virtual(virtual)
    lead = virtual.shape[:-1]
    count = int(np.prod(lead, dtype=np.int64))
    pose = np.empty(lead + (4, 4))
    status = np.empty(lead, dtype=np.intc)
    lib.parloco_impass_virtual_serial_pose_batch(count, geo._ptr, code, topology,  # type: ignore[attr-defined]
                                                 double_ptr(virtual), 3, double_ptr(pose),
                                                 int_ptr(status))
    return pose


def actual_joints(virtual_joints, contact: str = "parallel", geometry: Optional[Geometry] = None,
                  spoke_difference=None, contact_distance=None) -> np.ndarray:
    """(theta, d1, d2) from the virtual joints: theta = gamma, d1,2 = D2 +- dd/2 (parallel);
    theta = gamma + Theta2/2 + pi/6, d1 = 2r sin(pi/3 - Theta2/2), d2 = 2r cos(pi/6 - Theta2/2)
    (skew, r = sqrt(e^2 - l_a^2)/sqrt(3)). theta in (-pi, pi]."""
    geo, code, topology = _setup(contact, geometry, spoke_difference, contact_distance)
    virtual, virtual_ptr = _fresh_pointer(virtual_joints, (3,))
    if virtual is None:
        virtual = as_array(virtual_joints, "virtual_joints", (3,))
        if virtual.ndim != 1:
            raise ValueError(f"virtual_joints must have shape (3,), got {virtual.shape}")
        virtual_ptr = double_ptr(virtual)
    joints = np.empty(3)
    status = lib.parloco_impass_actual_joints(geo._ptr, code, topology, virtual_ptr,  # type: ignore[attr-defined]
                                              _from_buffer(_DOUBLES, joints))
    if status != Status.OK:  # the C checks the joints; Python names the problem
        _check_virtual(virtual)
        raise ValueError(f"actual_joints: invalid input ({Status(status).name})")
    return joints


def _check_virtual(virtual: np.ndarray) -> None:
    require_finite(virtual, "virtual_joints")
    if np.any(np.abs(virtual[..., 1]) > 1e6):  # PARLOCO_IMPASS_MAX_LENGTH (D2 is a length)
        raise ValueError("virtual_joints: the second virtual joint must be at most 1e6 in "
                         "magnitude (PARLOCO_IMPASS_MAX_LENGTH)")


def joints_from_pose(pose, contact: str = "parallel", geometry: Optional[Geometry] = None,
                     spoke_difference=None, contact_distance=None) -> np.ndarray:
    """Eq. 9.26: (theta, d1, d2) read off a pose of the virtual model, the spokes running hub
    to tip (d1 = |H1 P1| >= 0, d2 signed along its spoke). ValueError for a non-rigid pose."""
    geo, code, topology = _setup(contact, geometry, spoke_difference, contact_distance)
    pose_array, pose_ptr = _fresh_pointer(pose, (4, 4))
    if pose_array is None:
        pose_array = as_array(pose, "pose", (4, 4))
        if pose_array.ndim != 2:
            raise ValueError(f"pose must have shape (4, 4), got {pose_array.shape}")
        pose_ptr = double_ptr(pose_array)
    joints = np.empty(3)
    status = lib.parloco_impass_joints_from_pose(geo._ptr, code, topology,  # type: ignore[attr-defined]
                                                 pose_ptr, _from_buffer(_DOUBLES, joints))
    if status != Status.OK:
        from ._arrays import require_rigid

        require_rigid(pose_array, "pose")
        raise ValueError("joints_from_pose: invalid input (PARLOCO_BAD_INPUT)")  # pragma: no cover
    return joints


# ---------------------------------------------------------------------------------------
# Inverse kinematics
# ---------------------------------------------------------------------------------------

class _DecodedField:
    """A field of a closed-form :class:`Solution`: its first read decodes the branch's scalar
    fields (theta, d1, d2, flags, method, residual: what ``feasible`` and a filter read) or
    its arrays into the instance's ``__dict__``, where later reads find them first, at the
    speed of a plain attribute (this descriptor has no ``__set__``)."""

    __slots__ = ("name", "decode")

    def __set_name__(self, owner, name: str) -> None:
        self.name = name
        self.decode = owner._decode_arrays if name in _ARRAY_FIELDS else owner._decode_scalars

    def __get__(self, solution, owner=None):
        if solution is None:
            return self
        return self.decode(solution)[self.name]  # (the decoder returns the instance's __dict__)


_ARRAY_FIELDS = ("virtual_joints", "pose", "tail_contact")


class Solution(Record):
    """One inverse kinematics branch (immutable; fields compared as a tuple).

    theta [rad, (-pi, pi]], d1, d2: actual joints; virtual_joints (3,); pose: o_T_b (4, 4);
    tail_contact: P3 (3,) in the body frame; flags: the bits of :data:`FLAGS`; feasible: all
    four labels hold; method: "virtual_serial" or "forward_model"; residual: the largest
    residual of the six equations of Sec. 9.2 (0 for the closed form, which has none).

    A record with the NamedTuple's behaviour (fields in order, iteration, unpacking, indexing,
    ``_fields``, ``_asdict``, ``_replace``, ``_make``, pickling; see
    :class:`parloco_gen._lazy_record.Record`), not a ``tuple`` subclass. A closed-form
    branch keeps its call's outputs (one block shared by the call's branches) and decodes its
    fields when one is first read: the call costs about its C solve, not twelve numpy arrays.
    """

    _fields = ("theta", "d1", "d2", "virtual_joints", "pose", "tail_contact", "flags", "method", "residual")
    _field_defaults = {"residual": 0.0}
    __slots__ = ("_at", "__dict__")  # the fields live in __dict__ (set when made or decoded)
    _at: tuple  # a closed-form branch's (outputs, k), see _decode_scalars

    theta: float = _DecodedField()  # type: ignore[assignment]
    d1: float = _DecodedField()  # type: ignore[assignment]
    d2: float = _DecodedField()  # type: ignore[assignment]
    virtual_joints: np.ndarray = _DecodedField()  # type: ignore[assignment]
    pose: np.ndarray = _DecodedField()  # type: ignore[assignment]
    tail_contact: np.ndarray = _DecodedField()  # type: ignore[assignment]
    flags: int = _DecodedField()  # type: ignore[assignment]
    method: str = _DecodedField()  # type: ignore[assignment]
    residual: float = _DecodedField()  # type: ignore[assignment]

    # A closed-form branch: _at = (outputs, k), branch k of a call whose outputs = [its own copy
    # of the doubles (a numpy copy of the scratch of _new_ik_scratch, or the fast path's cffi
    # block, laid out as _PY_IK_BLOCK with the flags after the poses), its ints as a list (the
    # fast path: its count), its joints as floats or None, its array blocks or None], shared by
    # the call's branches. (C writes the first count rows of each output: the decoders read no
    # other.) Each decoder returns the instance's __dict__ (see _DecodedField.__get__).

    def _decode_scalars(self) -> dict:
        outputs, k = self._at
        doubles, fields = outputs[0], self.__dict__
        if type(doubles) is not np.ndarray:
            # the fast path's cffi block: this branch's four values read from it, no list of every
            # branch's (timeit: the first branch's first read 1.2 against 2.6 us when the flags and
            # joints of all were unpacked into lists first; 0.6 against 0.8 us each after it)
            fields["theta"], fields["d1"], fields["d2"] = doubles[3 * k], doubles[3 * k + 1], doubles[3 * k + 2]
            fields["flags"] = int(doubles[_FLAGS_AT + k])
        else:
            joints = outputs[2]
            if joints is None:
                joints = outputs[2] = doubles[:3 * outputs[1][_N]].tolist()
            fields["theta"], fields["d1"], fields["d2"] = joints[3 * k], joints[3 * k + 1], joints[3 * k + 2]
            fields["flags"] = outputs[1][k]
        fields["method"], fields["residual"] = "virtual_serial", 0.0
        return fields

    def _decode_arrays(self) -> dict:
        outputs, k = self._at
        blocks = outputs[3]
        if blocks is None:  # (an integer index makes a view more cheaply than a slice)
            doubles = outputs[0]
            if type(doubles) is not np.ndarray:  # the fast path's block (cffi)
                doubles = np.frombuffer(ffi.buffer(doubles), np.float64)
            blocks = outputs[3] = (doubles[3 * _N:6 * _N].reshape(_N, 3), doubles[6 * _N:9 * _N].reshape(_N, 3),
                                   doubles[9 * _N:25 * _N].reshape(_N, 4, 4))
        virtual, tail, pose = blocks  # views of the shared copy, as the eager tuples held
        fields = self.__dict__
        fields["virtual_joints"], fields["tail_contact"], fields["pose"] = virtual[k], tail[k], pose[k]
        return fields

    @property
    def feasible(self) -> bool:
        return (self.flags & _FEASIBLE) == _FEASIBLE

    @property
    def joints(self) -> np.ndarray:
        return np.array([self.theta, self.d1, self.d2])

    @property
    def checks(self) -> dict:
        """Each feasibility label by name (see the module docstring)."""
        return {name: bool(self.flags & bit) for name, bit in FLAGS.items()}


@dataclass(frozen=True)
class SolutionBatch:
    """Batched reduced inverse kinematics: per item up to PARLOCO_IMPASS_MAX_SOLUTIONS
    branches, padded with NaN (flags 0) beyond ``count``.

    joints (..., 8, 3), virtual_joints (..., 8, 3), pose (..., 8, 4, 4), tail_contact
    (..., 8, 3), flags (..., 8), feasible (..., 8), count (...), status (...).
    """

    joints: np.ndarray
    virtual_joints: np.ndarray
    pose: np.ndarray
    tail_contact: np.ndarray
    flags: np.ndarray
    count: np.ndarray
    status: np.ndarray
    feasible: np.ndarray = field(init=False)

    def __post_init__(self) -> None:
        object.__setattr__(self, "feasible", (self.flags & _FEASIBLE) == _FEASIBLE)


_MIXED = ("targets {} mix B and y_b: the virtual serial method solves two entries of B (h14, "
          "h24, h34) or two of y_b (h12, h22, h32); use method='forward_model' for a mixed pair")


#: Both spellings of every pair of target names, in TARGETS order (the dict fast path).
_ORDERED = {(a, b): (a, b) for i, a in enumerate(TARGETS) for b in TARGETS[i + 1:]}
_ORDERED.update({(b, a): (a, b) for (a, b) in list(_ORDERED)})
#: inverse_kinematics' fast path: (the dict's keys as given, the contact) -> (the pair's C code,
#: the names in TARGETS order, the contact's code, whether the constant is spoke_difference), for
#: the pairs solved in closed form.
_CLOSED_FORM_CALLS = {(*given, contact): (_PAIRS[names], *names, code, contact == "parallel")
                      for given, names in _ORDERED.items() if names in _PAIRS for contact, code in CONTACTS.items()}
_PARALLEL = CONTACTS["parallel"]
_FLOAT64 = np.dtype(np.float64)
_from_buffer = ffi.from_buffer


def _target_pair(targets) -> tuple[tuple[str, str], list]:
    if type(targets) is dict and len(targets) == 2:
        try:
            names = _ORDERED[tuple(targets)]
        except KeyError:
            pass  # unknown names: the checks below say which
        else:
            return names, [targets[names[0]], targets[names[1]]]
    if not isinstance(targets, Mapping):
        raise ValueError(f"targets must be a dict of two entries among {list(TARGETS)}, "
                         f"got {type(targets).__name__}")
    unknown = [k for k in targets if k not in TARGETS]
    if unknown:
        raise ValueError(f"unknown target name(s) {unknown}: targets are two of {list(TARGETS)} "
                         "(H_O^B entries h_ij, Eq. 9.10)")
    if len(targets) != 2:
        raise ValueError(f"targets must specify exactly two entries of H_O^B (the 1-1 cases have "
                         f"2 DOF, Sec. 9.2), got {len(targets)}: {sorted(targets)}")
    names = tuple(sorted(targets, key=TARGETS.index))
    return names, [targets[n] for n in names]  # type: ignore[return-value]


def inverse_kinematics(targets, contact: str = "parallel", geometry: Optional[Geometry] = None,
                       spoke_difference=None, contact_distance=None,
                       method: str = "virtual_serial"):
    """Every configuration whose pose has the two specified entries of H_O^B.

    ``targets``: a dict of two entries among h12, h22, h32 (y_b) and h14, h24, h34 (B), e.g.
    ``{"h14": 5.336, "h24": 4.438}``. The topology's constant comes from the current contact
    case: ``spoke_difference`` = d1 - d2 for contact="parallel" (Eq. 9.4), ``contact_distance``
    = |P1 P2| for contact="skew" (Eq. 9.4*); ForwardResult reports both.

    method="virtual_serial" (default): the reduced equation systems of Sec. 9.4 in closed form
    in C — two entries of B or two of y_b (Eqs. 9.15, 9.23, 9.28): up to 4 branches for
    parallel contact and 8 for skew contact, with the tangency C_c,G = +R (Eq. 9.22) imposed.
    method="forward_model": the six equations of Sec. 9.2 (Eqs. 9.11, 9.5, 9.4/9.4*) in
    theta, d1, d2 and P3, solved by Newton's method from a grid of starts (numpy; the
    reference); any two targets, including mixed pairs; both tangent branches are found, as
    in Tables 9.2 and 9.3.

    Returns a list of :class:`Solution`, every branch with its feasibility labels (filter on
    ``.feasible``). An empty list means no configuration reaches the targets. Raises
    ValueError for unknown or too many/few target names, NaN/inf, a missing or misplaced
    topology constant, a mixed pair with method="virtual_serial", and targets that do not
    determine the configuration (equal spokes: Eq. 9.13** makes h14 = l_a/2 and h12 = 0
    constant and h22, h32 fix only Theta1 + gamma; use h24, h34, Eq. 9.25.1). Branches that
    are determined beside an undetermined one come with a SingularConfigurationWarning.

    Batched (virtual_serial only): array-valued target values give a :class:`SolutionBatch`,
    computed in one C loop; items with NaN/inf targets get Status.BAD_INPUT, unreachable ones
    Status.UNREACHABLE and count 0, undetermined ones Status.SINGULAR.
    """
    if type(targets) is dict and geometry is None and method == "virtual_serial":
        # The common single call (two float targets of a closed-form pair, the default
        # geometry, a float topology constant) goes straight to C, which checks every input;
        # a refused or undetermined one takes the path below, whose checks name the problem.
        # One lookup by the names as given and the contact (timeit: ~0.05 us less than the
        # pair's lookup by tuple(targets) and the contact's of its own).
        try:
            given_first, given_second = targets
            fast = _CLOSED_FORM_CALLS.get((given_first, given_second, contact))
        except (ValueError, TypeError):  # not two targets, or an unhashable contact
            fast = None
        if fast is not None:
            pair, first, second, code, parallel = fast
            first, second = targets[first], targets[second]
            if parallel:
                topology, misplaced = spoke_difference, contact_distance
            else:
                topology, misplaced = contact_distance, spoke_difference
            if type(first) is float and type(second) is float and type(topology) is float and misplaced is None:
                block = _allocate(_PY_IK_BLOCK)
                n = _py_inverse_kinematics(_DEFAULT_GEOMETRY_PTR, code, topology, pair, first, second, block)
                if n >= 0:  # (else minus BAD_INPUT or SINGULAR)
                    return _lazy_solutions([block, n, None, None], n)
    geo = _geometry(geometry)
    code = _contact(contact)
    names, values = _target_pair(targets)
    if method not in _METHODS:
        raise ValueError(f"method must be one of {list(_METHODS)}, got {method!r}")
    topology = _topology(contact, geo, spoke_difference, contact_distance)
    if method == "virtual_serial" and type(values[0]) is float and type(values[1]) is float:
        if names not in _PAIRS:  # the fast path: two Python floats
            raise ValueError(_MIXED.format(list(names)))
        for name, value in zip(names, values):
            if not math.isfinite(value):
                raise ValueError(f"targets[{name!r}] must be finite, got {value}")
        return _reduced_single(geo, contact, code, topology, _PAIRS[names], names, values)
    arrays = []
    for name, value in zip(names, values):
        try:
            array = np.asarray(value, dtype=np.float64)
        except (TypeError, ValueError):
            raise ValueError(f"targets[{name!r}] must be numeric, got {value!r}") from None
        arrays.append(array)
    batched = any(a.ndim for a in arrays)
    if not batched:  # a batch flags NaN items with Status.BAD_INPUT instead
        for name, array in zip(names, arrays):
            require_finite(array, f"targets[{name!r}]")
    if method == "forward_model":
        if batched:
            raise ValueError("method='forward_model' takes scalar targets (it is the slow "
                             "reference); use method='virtual_serial' for batches")
        from ._forward_model import solve

        return solve(geo, contact, code, topology, dict(zip(names, (float(a) for a in arrays))))
    if names not in _PAIRS:
        raise ValueError(_MIXED.format(list(names)))
    pair = _PAIRS[names]
    if not batched:
        return _reduced_single(geo, contact, code, topology, pair, names,
                               [float(arrays[0]), float(arrays[1])])
    shape = np.broadcast_shapes(arrays[0].shape, arrays[1].shape)
    packed = np.ascontiguousarray(np.stack([np.broadcast_to(a, shape) for a in arrays], axis=-1))
    count = int(np.prod(shape, dtype=np.int64))
    joints = np.empty(shape + (_N, 3))  # the C pads unused rows with NaN, flags 0
    virtual = np.empty(shape + (_N, 3))
    pose = np.empty(shape + (_N, 4, 4))
    tail = np.empty(shape + (_N, 3))
    flags = np.empty(shape + (_N,), dtype=np.intc)
    counts = np.empty(shape, dtype=np.intc)
    status = np.empty(shape, dtype=np.intc)
    lib.parloco_impass_inverse_kinematics_batch(
        count, geo._ptr, code, topology, pair, double_ptr(packed), 2,  # type: ignore[attr-defined]
        double_ptr(virtual), double_ptr(joints), double_ptr(pose), double_ptr(tail),
        int_ptr(flags), int_ptr(counts), int_ptr(status))
    return SolutionBatch(joints, virtual, pose, tail, flags, counts, status)


# One call's outputs, per thread (cffi releases the GIL): doubles = joints, virtual joints,
# tail contacts (3 N each), poses (16 N); ints = flags (N), then the count. A call copies the
# doubles out before anything else can run in its thread.
_ik_scratch = threading.local()
# The fast path's entry point (src/parloco_gen/_python_calls.c: the targets by value, every
# output in one buffer, the flags as doubles after the poses, the count returned), solving into
# a block of the call's own: one uncleared cffi allocation (~0.15 us on this host, against
# ~0.25 us for a numpy copy of a reused scratch; C writes every value that is read: the first
# count rows of each output and all the flags).
_py_inverse_kinematics = lib.parloco_py_impass_inverse_kinematics_count
_PY_IK_BLOCK = ffi.typeof(f"double[{26 * _N}]")
_FLAGS_AT = 25 * _N  # (the block's flags, as doubles, after the poses)
_allocate = uncleared_allocate
_DEFAULT_GEOMETRY_PTR = _DEFAULT_GEOMETRY._ptr  # type: ignore[attr-defined]


# plain ints: reading an IntEnum member costs ~0.2 us on CPython 3.11, twice per call here
_BAD_INPUT, _SINGULAR = int(Status.BAD_INPUT), int(Status.SINGULAR)


def _new_ik_scratch():
    doubles, ints = np.empty(25 * _N), np.empty(_N + 1, dtype=np.intc)
    d, i = ffi.from_buffer(_DOUBLES, doubles), ffi.from_buffer(_INTS, ints)
    _ik_scratch.buffers = (doubles, ints, (d + 3 * _N, d, d + 9 * _N, d + 6 * _N, i, i + _N))
    return _ik_scratch.buffers


def _reduced_single(geo, contact, code, topology, pair, names, targets) -> list:
    try:
        doubles, ints, outputs = _ik_scratch.buffers
    except AttributeError:
        doubles, ints, outputs = _new_ik_scratch()
    status = lib.parloco_impass_inverse_kinematics(geo._ptr, code, topology, pair, targets,  # type: ignore[attr-defined]
                                                   *outputs)  # (cffi passes the list as double[2])
    buffer, flags = doubles.copy(), ints.tolist()
    n = flags[_N]
    if status == _BAD_INPUT:  # pragma: no cover - validated above
        raise ValueError("inverse_kinematics: invalid input (PARLOCO_BAD_INPUT)")
    if status == _SINGULAR:
        message = (f"targets {dict(zip(names, targets))} do not determine the "
                   f"{contact} configuration (a step of the reduced system holds for every "
                   "value of its variable")
        if contact == "parallel" and topology == 0.0:
            message += ("; with equal spokes h14 = l_a/2 and h12 = 0 are constant and h22, h32 "
                        "fix only Theta1 + gamma (Eq. 9.13**): specify h24 and h34 (Eq. 9.25.1)")
        if n == 0:
            raise ValueError(message + ")")
        warnings.warn(message + "); only the determined branches are returned",
                      SingularConfigurationWarning, stacklevel=3)
    if n == 0:
        return []
    return _lazy_solutions([buffer, flags, None, None], n)


_set_at = Solution._at.__set__  # type: ignore[attr-defined]


def _lazy_solutions(outputs: list, n: int) -> list:
    """The ``n`` branches of one closed-form call, each holding ``outputs`` (the call's own
    copy of the doubles or the fast path's cffi block, its ints as a list or the fast path's
    count, None, None) and its index: fields decoded when read (see Solution._decode_scalars).

    Written out for each count up to PARLOCO_IMPASS_MAX_SOLUTIONS (8) rather than as a loop
    over range(n) with append: 1.86 against 2.13 us for 8 branches, 1.02 against 1.22 us for 4
    (timeit, alternated runs, with the list's teardown); a comprehension calling a helper per
    branch took 2.64 us, two branches per loop step 2.51."""
    if n == 0:
        return []
    s0 = _new(Solution); _set_at(s0, (outputs, 0))  # noqa: E702
    if n == 1:
        return [s0]
    s1 = _new(Solution); _set_at(s1, (outputs, 1))  # noqa: E702
    if n == 2:
        return [s0, s1]
    s2 = _new(Solution); _set_at(s2, (outputs, 2))  # noqa: E702
    if n == 3:
        return [s0, s1, s2]
    s3 = _new(Solution); _set_at(s3, (outputs, 3))  # noqa: E702
    if n == 4:
        return [s0, s1, s2, s3]
    s4 = _new(Solution); _set_at(s4, (outputs, 4))  # noqa: E702
    if n == 5:
        return [s0, s1, s2, s3, s4]
    s5 = _new(Solution); _set_at(s5, (outputs, 5))  # noqa: E702
    if n == 6:
        return [s0, s1, s2, s3, s4, s5]
    s6 = _new(Solution); _set_at(s6, (outputs, 6))  # noqa: E702
    if n == 7:
        return [s0, s1, s2, s3, s4, s5, s6]
    s7 = _new(Solution); _set_at(s7, (outputs, 7))  # noqa: E702
    return [s0, s1, s2, s3, s4, s5, s6, s7]


if _N != 8:  # _lazy_solutions writes out at most eight branches
    raise ImportError(f"parloco_gen._core has PARLOCO_IMPASS_MAX_SOLUTIONS = {_N}, expected 8: rebuild it (make build)")


def _label(geo: Geometry, code: int, joints: np.ndarray, pose: np.ndarray):
    """Virtual joints, tail contact and flags of an externally computed solution (C)."""
    virtual, tail = np.empty(3), np.empty(3)
    flags = ffi.new("int *")
    lib.parloco_impass_label(geo._ptr, code, double_ptr(np.ascontiguousarray(joints)),  # type: ignore[attr-defined]
                             double_ptr(np.ascontiguousarray(pose)), double_ptr(virtual),
                             double_ptr(tail), flags)
    return virtual, tail, int(flags[0])


# ---------------------------------------------------------------------------------------
# Ch. 6-8 (variable topology, mobility, the 2-2 constraint, turning): implemented in
# _impass_topology, re-exported here as its docstring plans. Its functions take this module's
# Geometry (they read axle_length and spoke_length); its own Geometry was a stand-in.
# ---------------------------------------------------------------------------------------

from . import _impass_topology  # noqa: E402

_TOPOLOGY_NAMES = [name for name in _impass_topology.__all__ if name != "Geometry"]
globals().update({name: getattr(_impass_topology, name) for name in _TOPOLOGY_NAMES})
__all__ += _TOPOLOGY_NAMES
