"""STriDER instantaneous kinematics and singularities (thesis Ch. 4-5), re-exported by
:mod:`parloco_gen.strider`.

``jacobians`` and ``singularity`` are the general stance machinery (:mod:`._stance_jacobian`,
Robot.jacobians / Robot.singularity) on STriDER's Robot (:mod:`._strider_robot`); this module
converts the conventions and adds the thesis's own: Eqs. 4.8-4.9 where the general line is a
pencil (the foot on the rotator axis, Eq. 5.1), the inverse kinds of Eqs. 5.1-5.2 and the vector
conditions of Sec. 5.3. ``joint_rates``, ``body_twist``, ``conditioning`` and ``joint_screws``
are Robot.joint_rates, Robot.body_twist, Robot.conditioning and Robot.joint_screws's kernels
(parloco_stance_*), with J_q relative to the thesis's L3 + L4 and, on the measure-zero set where a
general row is undefined, the thesis's rows passed to the kernels' *_from_jacobians forms.

Conventions (thesis Eqs. 4.3-4.11; signs in docs/conventions.md, errata in docs/errata.md):

- ``joints`` is (3, 3) as everywhere: row i = (theta2i, theta3i, theta4i), the DH angles of the
  rotator, flexure and knee of leg i. Joint rates use the same layout.
- A *twist* is ``[w; v]`` (6,): the angular velocity of the body **relative to the ground**
  and the velocity of the body origin. ``frame="body"`` (default) gives body-frame components
  (the thesis's $B); ``frame="global"`` gives global-frame components of the same two vectors
  (Eq. 4.11 with B_p_n = 0) and needs ``pose`` (o_T_b).
- ``jacobians`` returns J_x (9, 6) and the diagonal J_q (9,), rows ordered (rotator, flexure,
  knee) of leg 1, then 2, then 3; row k of J_x is the reciprocal screw ``[Sor; Sr]`` of joint k
  (Eqs. 4.7-4.10), and **J_x $B = -J_q q'** for the DH angle rates q' (the printed "+" of
  Eq. 4.10 is for rates measured from the ground to the body).
- ``active`` names the actuated joints, either as a (3, 3) boolean mask laid out like
  ``joints`` (row = leg, columns = rotator, flexure, knee) or as ``(leg, joint)`` pairs with
  leg 1-3 and joint 2 (rotator, theta2i), 3 (flexure, theta3i) or 4 (knee, theta4i) — the
  thesis's theta_{joint, leg} numbering. E.g. 2-2-2 flexure-and-knee actuation is
  ``[(1, 3), (1, 4), (2, 3), (2, 4), (3, 3), (3, 4)]``.
"""
from __future__ import annotations

import math
import numbers
import threading
from dataclasses import dataclass, field
from typing import Optional

import numpy as np

from . import _line_geometry as lg
from ._arrays import (
    _DOUBLES,
    Batch,
    as_array,
    double_ptr,
    exact_pointer,
    int_ptr,
    require_finite,
    require_rigid,
)
from ._core import ffi, lib
from ._errors import Status
from ._stance_jacobian import (  # the general machinery; re-exported names keep their strider spelling
    _batch_done,
    GEOMETRY_FACTOR,
    RANK_TOLERANCE,
    ScrewAxis,
    SingularJacobianError,
    forward_analysis,
)
from ._strider_robot import stance_model, stance_model_pointer
from .strider import Geometry, _DEFAULT_GEOMETRY, _model, leg_frames

__all__ = [
    "JOINT_NAMES",
    "RANK_TOLERANCE",
    "Conditioning",
    "ScrewAxis",
    "SingularJacobianError",
    "SingularityReport",
    "active_mask",
    "body_twist",
    "conditioning",
    "jacobians",
    "joint_rates",
    "joint_screws",
    "mobility",
    "singularity",
]

#: Joint numbers of ``(leg, joint)`` pairs (thesis theta_{joint, leg}) and their names.
JOINT_NAMES = {2: "rotator", 3: "flexure", 4: "knee"}
#: PARLOCO_STRIDER_FOOT_AT_FLEXURE of parloco_strider_jacobian.h: a foot within this times
#: L3 + L4 of its flexure joint leaves Eq. 4.9's direction undefined.
FOOT_AT_FLEXURE = 1e-6
_FRAMES = ("body", "global")
_STATUS = {int(s): s for s in Status}
_OK, _SINGULAR = int(Status.OK), int(Status.SINGULAR)
#: Results are frozen dataclasses; single calls fill a bare instance's fields (the attributes
#: __init__ would set) instead of paying a frozen __setattr__ per field.
_new = object.__new__
_from_buffer = ffi.from_buffer
_BOOL = np.dtype(bool)
_FLOAT64 = np.dtype(np.float64)
_BYTES = ffi.typeof("unsigned char[]")
# The common single calls (default geometry, a (3, 3) bool mask, float64 readings) go straight
# to C, which counts the active joints (src/parloco_gen/_python_calls.c); their outputs land in a
# per-thread scratch (cffi releases the GIL during the call) that each call reads or copies out
# of before anything else runs in its thread: conditioning's report (4), body_twist's twist (6)
# and residual.
_py_conditioning = lib.parloco_py_stance_conditioning
_py_body_twist = lib.parloco_py_stance_body_twist
_scratch = threading.local()


def _new_scratch():
    out = np.empty(7)
    _scratch.buffers = (out, out[:6], _from_buffer(_DOUBLES, out))
    return _scratch.buffers


def _bool_mask_pointer(active):
    """cffi pointer to the bytes of a C-contiguous (3, 3) bool array, else None."""
    if type(active) is np.ndarray and active.dtype is _BOOL and active.shape == (3, 3):
        try:
            return _from_buffer(_BYTES, active)
        except ValueError:  # not C-contiguous
            return None
    return None


# ---------------------------------------------------------------------------------------
# Input helpers
# ---------------------------------------------------------------------------------------

def _pairs_from_mask(mask: np.ndarray) -> list[tuple[int, int]]:
    return [(k // 3 + 1, k % 3 + 2) for k in range(9) if mask[k]]


def active_mask(active, minimum: int = 6) -> np.ndarray:
    """``active`` as the (9,) int mask the C functions take (row order of J_x).

    Accepts a (3, 3) boolean (or 0/1) mask or a sequence of ``(leg, joint)`` pairs (leg 1-3,
    joint 2-4). Raises ValueError naming the problem; at least ``minimum`` joints must be active.
    """
    if isinstance(active, str):
        raise ValueError("active must be a (3, 3) mask or (leg, joint) pairs, not a string")
    try:
        array = np.asarray(active)
    except (TypeError, ValueError) as exc:
        raise ValueError(f"active must be a (3, 3) mask or (leg, joint) pairs: {exc}") from None
    if array.shape == (3, 3):
        if array.dtype != bool and not np.all(np.isin(array, (0, 1))):
            raise ValueError("a (3, 3) active mask must hold booleans or 0/1 (row = leg, columns = "
                             f"rotator, flexure, knee); got {array.tolist()} — (leg, joint) "
                             "pairs have two entries each")
        mask = array.astype(bool).ravel()
    elif array.ndim == 2 and array.shape[1] == 2 or array.size == 0:
        pairs = [tuple(int(x) for x in pair) for pair in array.reshape(-1, 2)]
        if not np.all(array.reshape(-1, 2) == np.asarray(pairs, dtype=float).reshape(-1, 2)):
            raise ValueError(f"active (leg, joint) pairs must be integers, got {array.tolist()}")
        mask = np.zeros(9, dtype=bool)
        for leg, joint in pairs:
            if leg not in (1, 2, 3) or joint not in JOINT_NAMES:
                raise ValueError(f"active pair {(leg, joint)}: leg must be 1-3 and joint 2 "
                                 "(rotator), 3 (flexure) or 4 (knee)")
            if mask[3 * (leg - 1) + joint - 2]:
                raise ValueError(f"active pair {(leg, joint)} is listed twice")
            mask[3 * (leg - 1) + joint - 2] = True
    else:
        raise ValueError("active must be a (3, 3) boolean mask or a sequence of (leg, joint) "
                         f"pairs, got shape {array.shape}")
    if int(mask.sum()) < minimum:
        raise ValueError(f"at least {minimum} active joints are needed to determine the body "
                         f"twist (6 DOF), got {int(mask.sum())}: {_pairs_from_mask(mask)}")
    return np.ascontiguousarray(mask.astype(np.intc))


_MASKS: dict = {}  # hashable spelling of ``active`` -> (read-only (9,) int mask, its pointer)
_MASK_CACHE_SIZE = 1024


def _active(active):
    """(mask, cffi pointer) of :func:`active_mask`, cached for (3, 3) bool arrays and for
    tuples/lists of pairs (the check and conversion cost more than most C calls)."""
    if type(active) is np.ndarray:
        key = (active.dtype.char, active.shape, active.tobytes()) \
            if active.size <= 9 and active.dtype.kind in "biuf" else None
    elif type(active) in (tuple, list):
        key = tuple(tuple(p) if type(p) in (tuple, list) else p for p in active)
    else:
        key = None
    try:
        return _MASKS[key]
    except (KeyError, TypeError):  # new, or unhashable (e.g. pairs as arrays)
        pass
    mask = active_mask(active)
    mask.flags.writeable = False
    entry = (mask, int_ptr(mask))
    if key is not None:
        try:
            if len(_MASKS) >= _MASK_CACHE_SIZE:
                _MASKS.clear()
            _MASKS[key] = entry
        except TypeError:
            pass
    return entry


def _frame_pose(frame: str, pose):
    if frame not in _FRAMES:
        raise ValueError(f"frame must be 'body' or 'global', got {frame!r}")
    if frame == "body":
        return None
    if pose is None:
        raise ValueError("frame='global' needs pose (o_T_b) to map the twist (Eq. 4.11)")
    return as_array(pose, "pose", (4, 4))


def _single_joints(joints) -> np.ndarray:
    array = as_array(joints, "joints", (3, 3))
    if array.ndim != 2:
        raise ValueError(f"joints must have shape (3, 3), got {array.shape}")
    return array


def _inverse_singular(J_q: np.ndarray, geometry: Geometry | None, tolerance: float):
    """(leg, joint) pairs whose J_q entry vanishes relative to L3 + L4 of the leg."""
    table = (geometry or _DEFAULT_GEOMETRY).per_leg()
    scale = np.repeat(table[:, 3] + table[:, 4], 3)
    return [(k // 3 + 1, k % 3 + 2) for k in range(9)
            if not abs(J_q[k]) > tolerance * scale[k]]


# ---------------------------------------------------------------------------------------
# Jacobians, joint rates, body twist, conditioning
# ---------------------------------------------------------------------------------------

_DEFAULT_MODEL_POINTER: list = []  # the default geometry's stance model pointer, once made


def jacobians(joints, geometry: Geometry | None = None):
    """Screw-based Jacobians (Eq. 4.10): ``(J_x (9, 6), J_q (9,))`` in the body frame.

    Row k = 3 (i - 1) + j of J_x is the reciprocal screw ``[Sor; Sr]`` of joint j (0 rotator,
    1 flexure, 2 knee) of leg i (Eqs. 4.7-4.9, unit Sr, moments about the body origin [m]);
    J_q holds -L3 cos th3 - L4 cos(th3 + th4), L3 sin th4 and -L3 L4 sin th4 / |r4 - r2| per
    leg. They satisfy ``J_x @ twist == -J_q * rates`` for the body twist relative to the ground
    (body frame) and the DH joint rates, both flattened leg-major.

    Batched: joints (N, 3, 3) gives ``(J_x (N, 9, 6), J_q (N, 9), status (N,))``.
    Raises ValueError for NaN/inf or a wrong shape, :class:`SingularJacobianError` when a foot
    sits on its flexure joint (L3 = L4, theta4 = pi), where Eq. 4.9's direction is undefined.
    """
    # The general stance kernel (Robot.jacobians, parloco_stance_jacobians) on STriDER's robot:
    # its rows are Eqs. 4.7-4.9 wherever the reciprocal line is unique.
    if geometry is None and _DEFAULT_MODEL_POINTER:  # (the default geometry's, kept: no helper calls)
        geometry, poe = _DEFAULT_GEOMETRY, _DEFAULT_MODEL_POINTER[0]
    else:
        geometry = _geometry(geometry)
        poe = stance_model_pointer(geometry)
        if geometry is _DEFAULT_GEOMETRY and not _DEFAULT_MODEL_POINTER:
            _DEFAULT_MODEL_POINTER.append(poe)
    joints_pointer = exact_pointer(joints, (3, 3))
    if joints_pointer is not None:  # one configuration as C takes it
        J_x, J_q = np.empty((9, 6)), np.empty(9)
        if lib.parloco_stance_jacobians(poe, joints_pointer, _from_buffer(_DOUBLES, J_x),
                                        _from_buffer(_DOUBLES, J_q)) == 0:
            return J_x, J_q  # else: the general path below says what is wrong
    joints_array = as_array(joints, "joints", (3, 3))
    if joints_array.ndim == 2:
        buffer = np.empty(63)  # J_x (54), then J_q (9)
        pointer = double_ptr(buffer)
        status = lib.parloco_stance_jacobians(poe, double_ptr(joints_array), pointer, pointer + 54)
        J_x, J_q = buffer[:54].reshape(9, 6), buffer[54:]
        if status == _SINGULAR:
            status = _thesis_rows(joints_array, geometry, J_x, J_q)
        if status != Status.OK:
            require_finite(joints_array, "joints")
            if status == Status.SINGULAR:
                legs = [k // 3 + 1 for k in range(9) if not np.all(np.isfinite(J_x[k]))]
                raise SingularJacobianError(
                    f"leg(s) {sorted(set(legs))}: the foot is at the flexure joint (L3 = L4, "
                    "theta4 = pi); the knee's reciprocal screw (Eq. 4.9) is undefined",
                    "inverse", [(leg, 4) for leg in sorted(set(legs))])
            raise ValueError(f"jacobians: invalid input ({Status(status).name}): joint angles must be "
                             "finite, |angle| <= 1e6 rad")
        return J_x, J_q
    batch = Batch([(joints_array, 2)])
    J_x = np.empty(batch.shape + (9, 6))
    J_q = np.empty(batch.shape + (9,))
    status_array = np.empty(batch.shape, dtype=np.intc)
    _batch_done("jacobians", lib.parloco_stance_jacobians_batch(
        batch.count, poe, batch.pointer(0), batch.stride(0), double_ptr(J_x), double_ptr(J_q), int_ptr(status_array)))
    singular = np.flatnonzero(status_array.reshape(-1) == _SINGULAR)
    if singular.size:  # Eq. 5.1 and the like: a measure-zero set, completed item by item
        flat_joints = joints_array.reshape(-1, 3, 3) if joints_array.shape[:-2] == batch.shape \
            else np.broadcast_to(joints_array, batch.shape + (3, 3)).reshape(-1, 3, 3)
        flat_x, flat_q, flat_status = J_x.reshape(-1, 9, 6), J_q.reshape(-1, 9), status_array.reshape(-1)
        for item in singular.tolist():
            flat_status[item] = _thesis_rows(flat_joints[item], geometry, flat_x[item], flat_q[item])
    return J_x, J_q, status_array


def _geometry(geometry: Geometry | None) -> Geometry:
    _model(geometry)  # checks the type
    return geometry or _DEFAULT_GEOMETRY


def _thesis_rows(joints: np.ndarray, geometry: Geometry, J_x: np.ndarray, J_q: np.ndarray) -> int:
    """Complete, in place, the rows the general kernel leaves undefined (NaN) on STriDER's legs.

    The general rule (a line through the foot meeting the other two joint axes) has a whole
    pencil of solutions when the foot lies on one of those axes, e.g. on the rotator axis
    (Eq. 5.1): every line through the foot meets it. Eqs. 4.8-4.9 still name one member: the
    flexure row along r4 - r3 (foot to knee joint), the knee row along r4 - r2 (flexure joint
    to foot), both in the leg plane, which contains the rotator axis. Only the knee row with
    the foot at the flexure joint (|r4 - r2| <= FOOT_AT_FLEXURE (L3 + L4)) stays undefined.
    Returns the status: OK, SINGULAR (rows still NaN) or BAD_INPUT.
    """
    if not np.all(np.isfinite(joints)):
        return int(Status.BAD_INPUT)
    undefined = ~np.isfinite(J_x).all(axis=1) | ~np.isfinite(J_q)
    frames = leg_frames(joints, geometry)
    screws = joint_screws(joints, geometry)
    table = geometry.per_leg()
    status = _OK
    for k in np.flatnonzero(undefined).tolist():
        leg, joint = divmod(k, 3)
        foot = frames[leg, 4, :3, 3]
        # Eq. 4.8: the knee joint r3 (frame 3); Eq. 4.9: the flexure joint r2 (frame 2)
        through = {1: frames[leg, 3, :3, 3], 2: frames[leg, 2, :3, 3]}.get(joint)
        reach = None if through is None else foot - through
        if reach is None or not np.linalg.norm(reach) > FOOT_AT_FLEXURE * (table[leg, 3] + table[leg, 4]):
            J_x[k], J_q[k] = np.nan, np.nan
            status = _SINGULAR
            continue
        direction = reach / np.linalg.norm(reach)
        J_x[k, :3], J_x[k, 3:] = np.cross(foot, direction), direction  # [Sor; Sr]
        J_q[k] = J_x[k] @ screws[leg, joint]  # the reciprocal product with $_joint (Eqs. 4.5-4.6)
    return status


def joint_screws(joints, geometry: Geometry | None = None) -> np.ndarray:
    """The joint screws of Eqs. 4.5-4.6: (3, 6, 6), [leg, j] = $_(j+1) = [S; So] in the body frame.

    j = 0 rotator, 1 flexure, 2 knee, 3-5 the passive foot joints (x_B, y_B, z_B through the
    foot). ``J_x[3 leg + k] @ screws[leg, j]`` is the reciprocal product: 0 for j != k (Eqs.
    4.7-4.9 make each reciprocal screw reciprocal to every other joint screw of its leg) and
    J_q[3 leg + k] for j = k.
    """
    model = stance_model(_geometry(geometry))[1]  # parloco_stance_joint_screws (Robot.joint_screws)
    joints_pointer = exact_pointer(joints, (3, 3))
    if joints_pointer is None:
        joints_pointer = double_ptr(_single_joints(joints))
    screws = np.empty((3, 6, 6))
    if lib.parloco_stance_joint_screws(model, joints_pointer, _from_buffer(_DOUBLES, screws)) != _OK:
        raise ValueError("joints contains NaN or inf (or an angle above 1e6 rad)")
    return screws


def _completed(joints: np.ndarray, geometry: Geometry):
    """(J_x, J_q, axes (27,)) of one configuration with the thesis's rows where the general line
    is a pencil (:func:`_thesis_rows`): what the *_from_jacobians kernels take on the measure-zero
    set where the general kernels return PARLOCO_SINGULAR for an undefined row."""
    buffer = np.empty(63)
    pointer = double_ptr(buffer)
    status = lib.parloco_stance_jacobians(stance_model(geometry)[1], double_ptr(joints), pointer, pointer + 54)
    J_x, J_q = buffer[:54].reshape(9, 6), buffer[54:]
    if status == _SINGULAR:
        _thesis_rows(joints, geometry, J_x, J_q)
    axes = np.ascontiguousarray(joint_screws(joints, geometry)[:, :3, :3])
    return J_x, J_q, axes


def _items(array: np.ndarray, shape: tuple, trailing: tuple) -> np.ndarray:
    """``array`` broadcast to the batch ``shape`` and flattened to (count, *trailing)."""
    return np.broadcast_to(array, shape + trailing).reshape((-1,) + trailing)


def joint_rates(twist, joints, geometry: Geometry | None = None, frame: str = "body", pose=None,
                passive: bool = False):
    """Inverse instantaneous kinematics: DH joint rates (3, 3) producing a body twist.

    ``twist`` is ``[w; v]`` of the body relative to the ground, in body-frame components
    (``frame="body"``) or global ones (``frame="global"``, with ``pose`` = o_T_b; Eq. 4.11).
    Each rate is ``-(J_x[k] @ twist_B) / J_q[k]``; all nine are returned, whether actuated or
    not. With ``passive=True`` the result is ``(rates, foot_rates)``, foot_rates (3, 3) row i =
    the angular velocity of shank i relative to the ground [rad/s], i.e. the rates of the
    passive foot screws $4i, $5i, $6i (axes x, y, z of the twist's frame through the foot).

    Raises :class:`SingularJacobianError` (kind "inverse") when a J_q entry vanishes
    (Eqs. 5.1-5.2): the rate of that joint is undetermined or unbounded.
    Batched (leading dims on twist, joints or pose): ``(rates, [foot_rates,] status)`` with
    NaN for the rates of singular joints and status SINGULAR.
    """
    # Robot.joint_rates's kernel (parloco_stance_joint_rates) on STriDER's robot, J_q relative
    # to L3 + L4; where a general row is undefined (Eq. 5.1) the thesis's rows are used.
    geometry = _geometry(geometry)
    model = stance_model(geometry)[1]
    if frame == "body" and pose is None:  # one configuration as C takes it: no checks first
        twist_pointer, joints_pointer = exact_pointer(twist, (6,)), exact_pointer(joints, (3, 3))
        if twist_pointer is not None and joints_pointer is not None:
            rates = np.empty((3, 3))
            foot = np.empty((3, 3)) if passive else None
            if lib.parloco_stance_joint_rates(
                    model, joints_pointer, twist_pointer, ffi.NULL, _from_buffer(_DOUBLES, rates),
                    ffi.NULL if foot is None else _from_buffer(_DOUBLES, foot)) == 0:
                return (rates, foot) if passive else rates
            # else: the general path below says what is wrong
    pose_array = _frame_pose(frame, pose)
    twist_array = as_array(twist, "twist", (6,))
    joints_array = as_array(joints, "joints", (3, 3))
    single = twist_array.ndim == 1 and joints_array.ndim == 2 and (
        pose_array is None or pose_array.ndim == 2)
    if single:
        rates = np.empty((3, 3))
        foot = np.empty((3, 3)) if passive else None
        pose_pointer = ffi.NULL if pose_array is None else double_ptr(pose_array)
        foot_pointer = ffi.NULL if foot is None else double_ptr(foot)
        status = lib.parloco_stance_joint_rates(model, double_ptr(joints_array), double_ptr(twist_array),
                                                pose_pointer, double_ptr(rates), foot_pointer)
        if status == _SINGULAR:
            J_x, J_q, axes = _completed(joints_array, geometry)
            status = lib.parloco_stance_joint_rates_from_jacobians(
                double_ptr(J_x), double_ptr(J_q), double_ptr(stance_model(geometry)[2]), double_ptr(axes),
                double_ptr(twist_array), pose_pointer, double_ptr(rates), foot_pointer)
        if status != Status.OK:
            require_finite(twist_array, "twist")
            require_finite(joints_array, "joints")
            if pose_array is not None:
                require_rigid(pose_array, "pose")
            if status == Status.SINGULAR:
                singular = [(k // 3 + 1, k % 3 + 2) for k in range(9)
                            if np.isnan(rates.ravel()[k])]
                raise SingularJacobianError(
                    f"inverse singularity (Eqs. 5.1-5.2): J_q vanishes for (leg, joint) "
                    f"{singular}; their rates are undetermined or unbounded "
                    f"(see strider.singularity)", "inverse", singular)
            raise ValueError(f"joint_rates: invalid input ({Status(status).name}): the twist is finite "
                             "but the rates overflow double precision")
        return (rates, foot) if passive else rates
    items = [(twist_array, 1), (joints_array, 2)] + ([] if pose_array is None else [(pose_array, 2)])
    batch = Batch(items)
    rates = np.empty(batch.shape + (3, 3))
    foot = np.empty(batch.shape + (3, 3)) if passive else None
    status_array = np.empty(batch.shape, dtype=np.intc)
    _batch_done("joint_rates", lib.parloco_stance_joint_rates_batch(
        batch.count, model, batch.pointer(1), batch.stride(1), batch.pointer(0), batch.stride(0),
        ffi.NULL if pose_array is None else batch.pointer(2),
        0 if pose_array is None else batch.stride(2), double_ptr(rates),
        ffi.NULL if foot is None else double_ptr(foot), int_ptr(status_array)))
    completed = np.flatnonzero(status_array.reshape(-1) == _SINGULAR)
    if completed.size:  # Eq. 5.1 and the like: a measure-zero set, completed item by item
        flat_joints = _items(joints_array, batch.shape, (3, 3))
        flat_twists = _items(twist_array, batch.shape, (6,))
        flat_poses = None if pose_array is None else _items(pose_array, batch.shape, (4, 4))
        flat_rates, flat_status = rates.reshape(-1, 3, 3), status_array.reshape(-1)
        flat_foot = None if foot is None else foot.reshape(-1, 3, 3)
        scales = double_ptr(stance_model(geometry)[2])
        for item in completed.tolist():
            J_x, J_q, axes = _completed(np.ascontiguousarray(flat_joints[item]), geometry)
            flat_status[item] = lib.parloco_stance_joint_rates_from_jacobians(
                double_ptr(J_x), double_ptr(J_q), scales, double_ptr(axes),
                double_ptr(np.ascontiguousarray(flat_twists[item])),
                ffi.NULL if flat_poses is None else double_ptr(np.ascontiguousarray(flat_poses[item])),
                double_ptr(flat_rates[item]), ffi.NULL if flat_foot is None else double_ptr(flat_foot[item]))
    return (rates, foot, status_array) if passive else (rates, status_array)


def body_twist(joint_rates, active, joints, geometry: Geometry | None = None,
               frame: str = "body", pose=None):
    """Forward instantaneous kinematics: ``(twist (6,), residual)`` from active joint rates.

    ``joint_rates`` (3, 3) like ``joints`` [rad/s]; only the ``active`` entries are read (the
    others may be NaN). Solves ``J_x[A] twist = -J_q[A] rates[A]`` — exactly for six active
    joints, by least squares (SVD) for seven to nine — and returns the body twist relative to
    the ground (``frame`` and ``pose`` as in :func:`joint_rates`) and the consistency residual
    ``|J_x[A] twist + J_q[A] rates[A]|`` [m/s] (0 up to rounding for six joints; for redundant
    rates it measures their disagreement).

    Raises ValueError for fewer than six active joints or NaN inputs, and
    :class:`SingularJacobianError` (kind "forward") when the active rows of J_x have rank < 6.
    Batched (leading dims on joint_rates, joints or pose): ``(twist, residual, status)``.
    """
    # Robot.body_twist's kernel (parloco_stance_body_twist) on STriDER's robot; the thesis's
    # rows where a general row is undefined (Eq. 5.1).
    if geometry is None and frame == "body" and pose is None:  # the common call, no checks first
        active_pointer = _bool_mask_pointer(active)
        rates_pointer = exact_pointer(joint_rates, (3, 3))
        joints_pointer = exact_pointer(joints, (3, 3))
        if active_pointer is not None and rates_pointer is not None and joints_pointer is not None:
            try:
                out, twist, out_pointer = _scratch.buffers
            except AttributeError:
                out, twist, out_pointer = _new_scratch()
            if _py_body_twist(stance_model(_DEFAULT_GEOMETRY)[1], joints_pointer, active_pointer, rates_pointer,
                              out_pointer) == _OK:
                return twist.copy(), out.item(6)
            # else: the general path below says what is wrong
    geometry = _geometry(geometry)
    model = stance_model(geometry)[1]
    mask, mask_pointer = _active(active)
    if frame == "body" and pose is None:  # one configuration as C takes it: no checks first
        rates_pointer = exact_pointer(joint_rates, (3, 3))
        joints_pointer = exact_pointer(joints, (3, 3))
        if rates_pointer is not None and joints_pointer is not None:
            twist = np.empty(6)
            residual = ffi.new("double *")
            if lib.parloco_stance_body_twist(model, joints_pointer, mask_pointer, rates_pointer,
                                             ffi.NULL, _from_buffer(_DOUBLES, twist), residual) == 0:
                return twist, residual[0]
            # else: the general path below says what is wrong
    pose_array = _frame_pose(frame, pose)
    rates_array = as_array(joint_rates, "joint_rates", (3, 3))
    joints_array = as_array(joints, "joints", (3, 3))
    single = rates_array.ndim == 2 and joints_array.ndim == 2 and (
        pose_array is None or pose_array.ndim == 2)
    if single:
        buffer = np.empty(7)  # the twist (6), then the residual
        pointer = double_ptr(buffer)
        pose_pointer = ffi.NULL if pose_array is None else double_ptr(pose_array)
        status = lib.parloco_stance_body_twist(model, double_ptr(joints_array), mask_pointer,
                                               double_ptr(rates_array), pose_pointer, pointer, pointer + 6)
        if status == _SINGULAR:
            J_x, J_q, _ = _completed(joints_array, geometry)
            status = lib.parloco_stance_body_twist_from_jacobians(
                double_ptr(J_x), double_ptr(J_q), mask_pointer, double_ptr(rates_array), pose_pointer,
                pointer, pointer + 6)
        twist = buffer[:6]
        if status != Status.OK:
            require_finite(joints_array, "joints")
            require_finite(rates_array.ravel()[mask.astype(bool)], "joint_rates (active entries)")
            if pose_array is not None:
                require_rigid(pose_array, "pose")
            if status == Status.SINGULAR:
                raise SingularJacobianError(
                    f"forward singularity: the active joints {_pairs_from_mask(mask)} leave the "
                    "body twist undetermined (rank of J_x[active] < 6; strider.singularity tells "
                    "which variety and which extra joints fix it)", "forward")
            raise ValueError(f"body_twist: invalid input ({Status(status).name}): the rates are finite "
                             "but the twist overflows double precision")
        return twist, float(buffer[6])
    items = [(rates_array, 2), (joints_array, 2)] + ([] if pose_array is None else [(pose_array, 2)])
    batch = Batch(items)
    twist = np.empty(batch.shape + (6,))
    residual = np.empty(batch.shape)
    status_array = np.empty(batch.shape, dtype=np.intc)
    _batch_done("body_twist", lib.parloco_stance_body_twist_batch(
        batch.count, model, batch.pointer(1), batch.stride(1), mask_pointer, batch.pointer(0),
        batch.stride(0), ffi.NULL if pose_array is None else batch.pointer(2),
        0 if pose_array is None else batch.stride(2), double_ptr(twist), double_ptr(residual),
        int_ptr(status_array)))
    singular = np.flatnonzero(status_array.reshape(-1) == _SINGULAR)
    if singular.size:  # a rank deficiency stays SINGULAR; an undefined row gets the thesis's
        flat_joints = _items(joints_array, batch.shape, (3, 3))
        flat_rates = _items(rates_array, batch.shape, (3, 3))
        flat_poses = None if pose_array is None else _items(pose_array, batch.shape, (4, 4))
        flat_twist, flat_residual, flat_status = twist.reshape(-1, 6), residual.reshape(-1), status_array.reshape(-1)
        for item in singular.tolist():
            J_x, J_q, _ = _completed(np.ascontiguousarray(flat_joints[item]), geometry)
            flat_status[item] = lib.parloco_stance_body_twist_from_jacobians(
                double_ptr(J_x), double_ptr(J_q), mask_pointer, double_ptr(np.ascontiguousarray(flat_rates[item])),
                ffi.NULL if flat_poses is None else double_ptr(np.ascontiguousarray(flat_poses[item])),
                double_ptr(flat_twist[item]), double_ptr(flat_residual[item:item + 1]))
    return twist, residual, status_array


@dataclass(frozen=True)
class Conditioning:
    """Result of :func:`conditioning` (arrays with the batch shape when batched).

    sigma_min, sigma_max: extreme singular values of the active rows of J_x (moments in m
    about the body origin); inverse_condition = sigma_min / sigma_max; jq_min = the smallest
    |J_q| / (L3 + L4) over all nine joints; status: OK, or SINGULAR when inverse_condition or
    jq_min <= the tolerance (an int array per item when batched).
    """

    sigma_min: float | np.ndarray
    sigma_max: float | np.ndarray
    inverse_condition: float | np.ndarray
    jq_min: float | np.ndarray
    status: Status | np.ndarray


def conditioning(joints, active, geometry: Geometry | None = None,
                 tolerance: float = RANK_TOLERANCE) -> Conditioning:
    """The controller's per-configuration check (parloco_stance_conditioning in C, on STriDER's
    robot with J_q relative to L3 + L4).

    ``tolerance`` is relative: RANK_TOLERANCE flags exact singularities; a controller keeping
    clear of them would use a margin such as 1e-3. Batched over joints (N, 3, 3).
    """
    if geometry is None and type(tolerance) is float and 0.0 <= tolerance < math.inf:
        # the common call straight to C (a (3, 3) bool mask, one float64 reading); the path
        # below takes a refused one (it names the problem) and an undefined row (Eq. 5.1)
        # (_bool_mask_pointer, exact_pointer and the kept model pointer written out inline: each
        # helper call costs ~0.1 us)
        joints_pointer = None
        if type(active) is np.ndarray and type(joints) is np.ndarray and active.dtype is _BOOL \
                and joints.dtype is _FLOAT64 and active.shape == (3, 3) and joints.shape == (3, 3):
            try:
                active_pointer, joints_pointer = _from_buffer(_BYTES, active), _from_buffer(_DOUBLES, joints)
                out, _, out_pointer = _scratch.buffers
            except ValueError:  # not C-contiguous: the general path below
                joints_pointer = None
            except AttributeError:  # this thread's first call
                out, _, out_pointer = _new_scratch()
        if joints_pointer is not None:
            model = _DEFAULT_MODEL_POINTER[0] if _DEFAULT_MODEL_POINTER else stance_model(_DEFAULT_GEOMETRY)[1]
            status = _py_conditioning(model, joints_pointer, active_pointer, tolerance, out_pointer)
            sigma_min, sigma_max, inverse_condition, jq_min, _, _, _ = out.tolist()
            if status == _OK or (status == _SINGULAR and math.isfinite(sigma_min) and math.isfinite(sigma_max)
                                 and math.isfinite(inverse_condition) and math.isfinite(jq_min)):
                result = _new(Conditioning)  # the frozen dataclass's fields, without its __init__'s cost
                result.__dict__.update(sigma_min=sigma_min, sigma_max=sigma_max, inverse_condition=inverse_condition,
                                       jq_min=jq_min, status=_STATUS[status])
                return result
    geometry = _geometry(geometry)
    _, model, scales = stance_model(geometry)
    mask, mask_pointer = _active(active)
    joints_pointer = exact_pointer(joints, (3, 3))
    if joints_pointer is not None:
        joints_array = joints
    else:
        joints_array = as_array(joints, "joints", (3, 3))
        if joints_array.ndim == 2:
            joints_pointer = double_ptr(joints_array)
    if not (type(tolerance) is float or isinstance(tolerance, numbers.Real)) \
            or not (tolerance >= 0 and math.isfinite(tolerance)):
        raise ValueError(f"tolerance must be a finite number >= 0, got {tolerance!r}")
    if joints_pointer is not None:
        report = np.empty(4)
        status = lib.parloco_stance_conditioning(model, joints_pointer, mask_pointer, float(tolerance),
                                                 double_ptr(report))
        if status == Status.BAD_INPUT:
            require_finite(joints_array, "joints")
            raise ValueError("conditioning: invalid input")
        if status != Status.OK and not np.all(np.isfinite(report)):
            J_x, J_q, _ = _completed(np.ascontiguousarray(joints_array), geometry)  # Eq. 5.1's rows
            status = lib.parloco_stance_conditioning_from_jacobians(
                double_ptr(J_x), double_ptr(J_q), double_ptr(scales), mask_pointer, float(tolerance),
                double_ptr(report))
            if not np.all(np.isfinite(report)):
                jacobians(joints_array, geometry)  # raises the precise SingularJacobianError
        values = report.tolist()
        result = _new(Conditioning)  # the frozen dataclass's fields, without its __init__'s cost
        result.__dict__.update(sigma_min=values[0], sigma_max=values[1],
                               inverse_condition=values[2], jq_min=values[3],
                               status=_STATUS[status])
        return result
    batch = Batch([(joints_array, 2)])
    report = np.empty(batch.shape + (4,))
    status_array = np.empty(batch.shape, dtype=np.intc)
    _batch_done("conditioning", lib.parloco_stance_conditioning_batch(
        batch.count, model, batch.pointer(0), batch.stride(0), mask_pointer, float(tolerance),
        double_ptr(report), int_ptr(status_array)))
    flat_report, flat_status = report.reshape(-1, 4), status_array.reshape(-1)
    undefined = np.flatnonzero((flat_status == _SINGULAR) & np.isnan(flat_report[:, 0]))
    if undefined.size:  # Eq. 5.1: the thesis's rows, item by item
        flat_joints = _items(joints_array, batch.shape, (3, 3))
        for item in undefined.tolist():
            J_x, J_q, _ = _completed(np.ascontiguousarray(flat_joints[item]), geometry)
            flat_status[item] = lib.parloco_stance_conditioning_from_jacobians(
                double_ptr(J_x), double_ptr(J_q), double_ptr(scales), mask_pointer, float(tolerance),
                double_ptr(flat_report[item]))
    return Conditioning(report[..., 0], report[..., 1], report[..., 2], report[..., 3],
                        status_array)


def mobility(legs: int = 3) -> int:
    """Grübler-Kutzbach mobility of the triple stance (Sec. 2.1): F = 6 (n - j - 1) + sum f_i.

    n = ground + body + three links per leg (11 for three legs), j = three revolutes and one
    spherical foot per leg (12), sum f_i = 1 per revolute + 3 per spherical (18): F = 6.
    """
    links = 2 + 3 * legs
    freedoms = [1] * (3 * legs) + [3] * legs
    return 6 * (links - len(freedoms) - 1) + sum(freedoms)


# ---------------------------------------------------------------------------------------
# Singularity analysis (Ch. 5)
# ---------------------------------------------------------------------------------------

@dataclass(frozen=True)
class SingularityReport:
    """What :func:`singularity` finds (all geometry in the body frame).

    - ``active``: the actuated joints as (leg, joint) pairs.
    - ``inverse``: ``(leg, kind)`` per inverse-singular leg (empty when none), kind
      ``"rotator_axis"`` (Eq. 5.1: the rotator axis passes through the foot), ``"knee_straight"``
      or ``"knee_folded"`` (Eq. 5.2: theta4 = 0 or pi).
    - ``rank``: rank of the active reciprocal screws, the order of their line variety
      (singular values > tolerance * sigma_max); 6 means no forward singularity.
    - ``variety``: at rank < 6 the Merlet type (thesis Sec. 5.3 Case) of the smallest dependent
      subset of the active reciprocal screws, ``circuit`` (its (leg, joint) pairs): "1", "2b",
      "3a"-"3d", "4a"-"4d", "5a", "5b"; None at rank 6. ``circuits`` lists every smallest one.
    - ``free_twists``: (6 - rank, 6) orthonormal basis of the twists [w; v] the locked active
      joints cannot resist (J_x[active] @ t = 0); ``screw_axes`` their axes.
    - ``fix``: the fewest extra joints (first in (leg, joint) order) whose actuation restores
      rank 6; ``[]`` when the rank is already 6, None when even 3-3-3 actuation leaves it < 6.
    - ``singular_values`` (descending) of J_x[active], and ``evidence``: the thesis's vector
      conditions (Sec. 5.3) evaluated for the circuit, as text.
    """

    active: tuple[tuple[int, int], ...]
    inverse: list[tuple[int, str]]
    rank: int
    variety: Optional[str]
    circuit: tuple[tuple[int, int], ...]
    circuits: list[tuple[tuple[tuple[int, int], ...], str]]
    free_twists: np.ndarray
    screw_axes: list[ScrewAxis]
    fix: Optional[list[tuple[int, int]]]
    singular_values: np.ndarray
    evidence: list[str] = field(default_factory=list)

    @property
    def singular(self) -> bool:
        """True for an inverse or a forward singularity."""
        return bool(self.inverse) or self.rank < 6

    def __str__(self) -> str:
        lines = [f"active joints {list(self.active)}: rank {self.rank} of 6"]
        if self.inverse:
            lines.append("inverse singular legs: " + ", ".join(f"leg {l} ({k})" for l, k in self.inverse))
        if self.variety is not None:
            lines.append(f"variety {self.variety} (Case {self.variety}), dependent screws "
                         f"{list(self.circuit)}")
        for axis in self.screw_axes:
            where = "at infinity" if axis.point is None else f"through {np.round(axis.point, 4).tolist()}"
            lines.append(f"free twist: axis {np.round(axis.direction, 4).tolist()} {where}, "
                         f"pitch {axis.pitch:.3g}")
        if self.fix == []:
            lines.append("no forward singularity")
        elif self.fix is None:
            lines.append("even 3-3-3 actuation does not restore rank 6")
        else:
            lines.append(f"actuate {self.fix} to restore rank 6")
        lines.extend(self.evidence)
        return "\n".join(lines)


def singularity(joints, active, geometry: Geometry | None = None,
                tolerance: float = RANK_TOLERANCE) -> SingularityReport:
    """Inverse and forward singularities of a configuration and how to eliminate them (Ch. 5).

    ``active``: (3, 3) mask or (leg, joint) pairs, at least six. ``tolerance`` is relative: the
    rank counts singular values of J_x[active] above ``tolerance * sigma_max``; J_q entries
    vanish when ``|J_q| <= tolerance * (L3 + L4)``; the geometric predicates of the variety
    classification use ``GEOMETRY_FACTOR * tolerance`` times the robot's size. Returns a
    :class:`SingularityReport`; a single (3, 3) configuration only.
    """
    geometry = geometry or _DEFAULT_GEOMETRY
    mask = active_mask(active).astype(bool)
    joints_array = _single_joints(joints)
    require_finite(joints_array, "joints")
    if not (isinstance(tolerance, numbers.Real) and 0 < tolerance < 1):
        raise ValueError(f"tolerance must be in (0, 1), got {tolerance!r}")
    J_x, J_q = jacobians(joints_array, geometry)
    feet = leg_frames(joints_array, geometry)[:, 4, :3, 3]
    # The general analysis (Robot.singularity's) of the thesis's rows; the strider layer adds
    # only the thesis's names: the inverse kinds of Eqs. 5.1-5.2 and Sec. 5.3's conditions.
    forward = forward_analysis(J_x, mask, np.ones(9, dtype=bool), feet, tolerance)
    inverse = []
    for leg, joint in _inverse_singular(J_q, geometry, tolerance):
        if joint == 2:
            kind = "rotator_axis"
        else:
            kind = "knee_straight" if math.cos(joints_array[leg - 1, 2]) > 0 else "knee_folded"
        if (leg, kind) not in inverse:
            inverse.append((leg, kind))
    circuits = [(tuple(_pair(k) for k in rows), kind) for rows, kind in forward.circuits]
    circuit, variety = circuits[0] if circuits else ((), None)
    evidence = [] if variety is None else \
        _thesis_conditions(variety, circuit, J_x, feet, GEOMETRY_FACTOR * tolerance * forward.scale)
    return SingularityReport(
        active=tuple(_pairs_from_mask(mask)), inverse=inverse, rank=forward.rank, variety=variety,
        circuit=circuit, circuits=circuits, free_twists=forward.free_twists,
        screw_axes=forward.screw_axes, fix=None if forward.fix is None else [_pair(k) for k in forward.fix],
        singular_values=forward.singular_values, evidence=evidence)


def _pair(row: int) -> tuple[int, int]:
    """Row k of J_x as the thesis's (leg 1-3, joint 2-4)."""
    return (row // 3 + 1, row % 3 + 2)


# ---------------------------------------------------------------------------------------
# The thesis's vector conditions (Sec. 5.3), evaluated as evidence for a classification
# ---------------------------------------------------------------------------------------

def _line(J_x, feet, pair) -> lg.Line:
    leg, joint = pair
    return lg.Line.from_row(J_x[3 * (leg - 1) + joint - 2], feet[leg - 1])


def _name(pair) -> str:
    leg, joint = pair
    return f"Lr({JOINT_NAMES[joint]}, leg {leg})"


def _legs_of(circuit) -> dict[int, list[tuple[int, int]]]:
    legs: dict[int, list[tuple[int, int]]] = {}
    for pair in circuit:
        legs.setdefault(pair[0], []).append(pair)
    return legs


def _thesis_conditions(variety, circuit, J_x, feet, length) -> list[str]:
    """The vector equations of Sec. 5.3 for the circuit's case, with their residuals [m]."""
    lines = {pair: _line(J_x, feet, pair) for pair in circuit}
    legs = _legs_of(circuit)
    out: list[str] = []

    def residual_through(pair, leg) -> float:
        line = lines[pair]
        return float(np.linalg.norm(np.cross(feet[leg - 1], line.direction) - line.moment))

    if variety == "1":
        a, b = circuit
        if a[0] == b[0]:
            out.append(f"Case 1 within leg {a[0]}: {_name(a)} and {_name(b)} coincide "
                       "(the thigh and shank are aligned, Eq. 5.2)")
        else:
            out.append(f"Case 1: P{b[0]} x Sr - Sor = {residual_through(a, b[0]):.1e} for "
                       f"{_name(a)} and P{a[0]} x Sr - Sor = {residual_through(b, a[0]):.1e} for "
                       f"{_name(b)}: both lie on the base side P{a[0]}P{b[0]}")
    elif variety in ("2b", "3c"):
        point = lg.concurrent(list(lines.values()), length)
        foot = None
        if isinstance(point, np.ndarray):
            distances = np.linalg.norm(feet - point, axis=1)
            foot = int(np.argmin(distances)) + 1 if distances.min() <= length else None
        if foot is not None:
            worst = max(residual_through(pair, foot) for pair in circuit)
            out.append(f"Case {variety}: every dependent line passes P{foot} "
                       f"(max |P{foot} x Sr - Sor| = {worst:.1e})")
        if variety == "2b":
            plane = lg.coplanar(list(lines.values()), 1e-6, 1.0)
            if plane is not None:
                out.append("Case 2b: the three lines lie in one plane (a flat pencil)")
    elif variety == "3d":
        plane = lg.coplanar(list(lines.values()), 1e-6, 1.0)
        if plane is not None:
            normal, offset = plane
            worst = max(abs(float(lines[p].direction @ normal)) for p in circuit)
            on_base = all(abs(float(normal @ f) - offset) <= length for f in feet)
            pairs = [leg for leg, members in legs.items() if len(members) == 2]
            if on_base:
                where = "-1: the plane is the base plane P1P2P3"
            elif len(pairs) == 2:
                where = f"-2: the wrench planes of legs {pairs[0]} and {pairs[1]} coincide"
            else:
                where = ""
            out.append(f"Case 3d{where}; Sr . N = 0 for all four lines (max {worst:.1e}), "
                       f"N = {np.round(normal, 4).tolist()}")
    elif variety in ("3b", "4d"):
        for leg_i, pairs_i in legs.items():
            if len(pairs_i) != 2:
                continue
            plane = lg.wrench_plane(lines[pairs_i[0]], lines[pairs_i[1]])
            for leg_j in legs:
                if leg_j != leg_i and lg.on_plane(feet[leg_j - 1], plane, length):
                    out.append(f"Case {variety}: P{leg_j} lies in the wrench plane X{leg_i} "
                               f"(P . N - No = {float(plane[0] @ feet[leg_j - 1]) - plane[1]:.1e})")
    elif variety in ("5a", "5b") and len(legs) == 3 and all(len(v) == 2 for v in legs.values()):
        planes = {leg: lg.wrench_plane(lines[p[0]], lines[p[1]]) for leg, p in legs.items()}
        if variety == "5b":
            for printed in (False, True):
                common = lg.plane_intersection(planes[1], planes[2], printed_sign=printed)
                worst = max(abs(lg.reciprocal_product(common, l)) for l in lines.values())
                out.append(f"Case 5b: L12 = X1 ∩ X2 "
                           f"{'with the printed sign [N1 x N2; No1 N2 - No2 N1]' if printed else '= [N1 x N2; No2 N1 - No1 N2]'}"
                           f": max reciprocal product with the six lines {worst:.1e} m")
        else:
            base_normal = np.cross(feet[1] - feet[0], feet[2] - feet[0])
            base_normal /= np.linalg.norm(base_normal)
            base = (base_normal, float(base_normal @ feet[0]))
            for printed in (False, True):
                traces = [lg.plane_intersection(planes[leg], base, printed_sign=printed)
                          for leg in (1, 2, 3)]
                # Case 5a's common point ri_12 = [So_L1 x So_L2; S_L2 . So_L1], then L3 through it
                homogeneous = lg.common_point(traces[0], traces[1])
                point = homogeneous[:3] / homogeneous[3]
                miss = float(np.linalg.norm(np.cross(point, traces[2].direction) - traces[2].moment))
                off_feet = max(float(np.linalg.norm(np.cross(feet[k], traces[k].direction)
                                                    - traces[k].moment)) for k in range(3))
                out.append(f"Case 5a: traces L_i = X_i ∩ base "
                           f"{'with the printed sign' if printed else '= [N_i x N_B; No_B N_i - No_i N_B]'}"
                           f": L3 misses ri_12 by {miss:.1e} m, the L_i miss their feet by "
                           f"up to {off_feet:.1e} m")
    return out
