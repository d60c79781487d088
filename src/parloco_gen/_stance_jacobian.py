"""Instantaneous kinematics and singularities of a three-leg stance of any :class:`Robot`
(thesis Ch. 4-5 generalised from STriDER), called through ``Robot.jacobians`` and
``Robot.singularity``.

Conventions (the strider module's, see :mod:`parloco_gen._strider_jacobian`):

- ``stance``: three distinct legs (indices into ``robot.legs`` or foot names), in the order
  that numbers the rows: row ``3 m + j`` of J_x and entry ``3 m + j`` of J_q belong to joint j
  (0, 1, 2, base to foot) of the m-th stance leg.
- A twist is ``[w; v]``: the angular velocity of the base relative to the ground and the
  velocity of the base origin, in base-frame components; ``J_x @ twist == -J_q * rates`` for
  the stance legs' joint rates flattened leg-major, the feet fixed on the ground.
- Row ``3 m + j`` is the reciprocal screw ``[S_or; S_r]`` of joint j: the line through the foot
  reciprocal to the leg's other two joints and to the foot's spherical joint (it meets both
  other axes, or runs along them when they are parallel), unit S_r oriented from the more
  distal of the other two axes toward the foot (along that axis when parallel to it), moment
  about the base origin; ``J_q[3 m + j]`` its reciprocal product with joint j's unit screw.
  On STriDER's description these are exactly the strider module's rows (Eqs. 4.7-4.10).
- ``active``: an (n_legs, 3) boolean mask laid out like ``joints`` (rows of legs outside the
  stance ignored), or ``(leg, joint)`` pairs, leg an index or a foot name, joint 0-2.
- Joint rates are laid out like ``joints``, (n_legs, 3) [rad/s]: :func:`joint_rates` returns
  NaN rows for the legs outside the stance (their rates do not follow from the twist) and
  :func:`body_twist` does not read them. With ``pose`` (o_T_b), twists (and foot rates) are in
  world-frame components (Eq. 4.11 with B_p_n = 0), else in base-frame components.

The C kernels (generated/parloco_stance_jacobian.h) take a stance Jacobian model (each leg's
chain model and length scale, parloco_stance_jacobian_model) built once per stance and kept on
the robot.
"""
from __future__ import annotations

import numbers
import threading
from dataclasses import dataclass, field
from itertools import combinations
from typing import NamedTuple, Optional, Sequence

import numpy as np

from . import _line_geometry as lg
from ._arrays import Batch, as_array, double_ptr, exact_pointer, int_ptr, require_finite, require_rigid
from ._core import ffi, lib
from ._errors import Status

_OK = int(Status.OK)

__all__ = ["StanceSingularityReport", "StanceConditioning", "jacobians", "singularity", "stance_legs",
           "active_rows", "forward_analysis", "ForwardAnalysis", "ScrewAxis", "SingularJacobianError",
           "joint_rates", "body_twist", "conditioning", "joint_screws", "jacobian_model"]

#: Default relative tolerance, PARLOCO_STRIDER_RANK_TOLERANCE in parloco_strider_jacobian.h:
#: a singular value counts as zero when sigma <= RANK_TOLERANCE * sigma_max, a J_q entry when
#: |J_q| <= RANK_TOLERANCE * (the leg's length scale).
RANK_TOLERANCE = 1e-9
#: Geometric predicates (a point on a line or plane, two lines meeting) of the variety
#: classification compare lengths with GEOMETRY_FACTOR * tolerance * (robot size).
GEOMETRY_FACTOR = 1e3

_POE = lib.PARLOCO_LEG_POE_SIZE
_ROWS = lib.PARLOCO_STANCE_JACOBIAN_ROWS
#: PARLOCO_STANCE_JACOBIAN_FOOT_ON_AXIS of parloco_stance_jacobian.h: a foot within this times
#: the leg scale of a joint axis is on it (tests/test_stance_jacobian.py checks the header).
FOOT_ON_AXIS = 1e-6


class SingularJacobianError(ValueError):
    """The configuration is singular for the requested instantaneous kinematics.

    ``.kind`` is ``"inverse"`` (a J_q entry vanishes or a reciprocal line is undefined, Eqs.
    5.1-5.2: ``.joints`` lists the (leg, joint) pairs, in the calling module's numbering, whose
    rates are undetermined) or ``"forward"`` (the active rows of J_x have rank < 6: the twist is
    not determined; see the singularity report).
    """

    def __init__(self, message: str, kind: str, joints: Sequence[tuple[int, int]] = ()):
        super().__init__(message)
        self.kind = kind
        self.joints = list(joints)


@dataclass(frozen=True)
class ScrewAxis:
    """The axis of a free twist [w; v] (base frame; STriDER's body frame): a point on it
    closest to the base origin [m] (None for a pure translation), the unit direction, and the
    pitch |v_par| / |w| [m/rad] (0 for a pure rotation, inf for a translation)."""

    point: Optional[np.ndarray]
    direction: np.ndarray
    pitch: float


def stance_legs(robot, stance) -> tuple[int, int, int]:
    """The stance as three distinct leg indices; ValueError naming the problem."""
    if type(stance) is tuple and len(stance) == 3:  # three distinct int indices: the stance itself
        i, j, k = stance
        n = len(robot.legs)
        if type(i) is int and type(j) is int and type(k) is int and 0 <= i < n and 0 <= j < n \
                and 0 <= k < n and i != j and j != k and i != k:
            return stance
    if isinstance(stance, (str, bytes)) or not hasattr(stance, "__len__"):
        raise ValueError(f"stance must be three legs (indices or foot names), got {stance!r}")
    if len(stance) != 3:
        raise ValueError(f"stance must name exactly three legs, got {len(stance)}: {list(stance)!r}")
    legs = tuple(robot.leg(leg).index for leg in stance)
    if len(set(legs)) != 3:
        raise ValueError(f"stance legs must be distinct, got {list(stance)!r}")
    return legs  # type: ignore[return-value]


def jacobian_model(robot, legs: tuple):
    """(model, cffi pointer) of parloco_stance_jacobian_model for the stance ``legs`` (each
    leg's chain model and own length scale), built once per stance and kept on the robot."""
    key = ("stance_jacobian_model", legs)
    try:
        return robot._pointers[key]
    except KeyError:
        pass
    model = np.empty(lib.PARLOCO_STANCE_JACOBIAN_MODEL_SIZE)
    status = lib.parloco_stance_jacobian_model(double_ptr(robot._stance_poe(legs)), ffi.NULL, double_ptr(model))
    if status != Status.OK:  # pragma: no cover - a Robot's legs always give a valid model
        raise ValueError(f"the legs {list(legs)} give no valid stance Jacobian model ({Status(status).name})")
    model.flags.writeable = False
    entry = robot._pointers[key] = (model, ffi.from_buffer("double[]", model))
    return entry


def _stance_joints(robot, joints, legs, name: str = "joints") -> np.ndarray:
    q = robot._joints(joints, name)
    if legs == robot._all_legs:  # every leg in order: the reading as it is
        return q
    return np.ascontiguousarray(q[..., list(legs), :])


def _batch_done(name: str, status: int) -> None:
    """A batch's own return: anything but OK means C wrote nothing (a model, mask or tolerance
    that the checks before the call should have refused), so the outputs must not be returned."""
    if status != _OK:  # pragma: no cover - the Python checks refuse such input first
        raise ValueError(f"{name}: the batch was refused ({Status(status).name}): the stance model, "
                         "active mask or tolerance is invalid")


def _undefined_rows(J_x: np.ndarray) -> list[int]:
    return [k for k in range(_ROWS) if not np.all(np.isfinite(J_x[k]))]


# One single call's J_x (9, 6) and J_q (9,), per thread (cffi releases the GIL during the call),
# with their cffi pointers; a call copies them out before anything else runs in its thread.
_jacobians_scratch = threading.local()
_py_jacobians = lib.parloco_py_stance_jacobians  # (src/parloco_gen/_python_calls.c: rows by leg index)


def _new_jacobians_scratch():
    J_x, J_q = np.empty((9, 6)), np.empty(9)
    _jacobians_scratch.buffers = (J_x, J_q, ffi.from_buffer("double[]", J_x), ffi.from_buffer("double[]", J_q))
    return _jacobians_scratch.buffers


def jacobians(robot, joints, stance):
    """``(J_x (9, 6), J_q (9,))`` of the stance for joints (n_legs, 3) [rad].

    Batched: joints (N, n_legs, 3) give ``(J_x (N, 9, 6), J_q (N, 9), status (N,))`` (status
    SINGULAR with NaN rows where a reciprocal line is undefined, BAD_INPUT with NaN outputs for
    NaN/inf angles). A single call raises ValueError for bad input and
    :class:`SingularJacobianError` (kind "inverse", ``.joints`` the (leg, joint) pairs) when a
    reciprocal line is undefined: the foot on one of the other two joint axes, or the planes
    through the foot and those axes coinciding.
    """
    legs = stance_legs(robot, stance)
    model = jacobian_model(robot, legs)[1]
    rows = exact_pointer(joints, (robot.n_legs, 3))
    if rows is not None:  # one reading as C takes it: the stance rows read in C, the outputs copied
        try:  # out of this thread's scratch (cheaper than two arrays and their pointers)
            J_x, J_q, x_pointer, q_pointer = _jacobians_scratch.buffers
        except AttributeError:
            J_x, J_q, x_pointer, q_pointer = _new_jacobians_scratch()
        if _py_jacobians(model, rows, robot.n_legs, legs[0], legs[1], legs[2], x_pointer, q_pointer) == _OK:
            return J_x.copy(), J_q.copy()  # else the call below names the problem
    q = _stance_joints(robot, joints, legs)
    if q.ndim == 2:
        J_x, J_q = np.empty((9, 6)), np.empty(9)
        status = lib.parloco_stance_jacobians(model, double_ptr(q), double_ptr(J_x), double_ptr(J_q))
        if status == Status.BAD_INPUT:
            raise ValueError("joints of the stance legs must be finite angles (|angle| <= 1e6 rad)")
        if status == Status.SINGULAR:
            pairs = [(legs[k // 3], k % 3) for k in _undefined_rows(J_x)]
            raise SingularJacobianError(
                f"the reciprocal screws of (leg, joint) {pairs} are undefined: the foot lies on "
                "one of the other two joint axes, or the planes through the foot and those axes "
                "coincide (the leg's foot Jacobian is singular); Robot.singularity reports it",
                "inverse", pairs)
        return J_x, J_q
    shape = q.shape[:-2]
    flat = np.ascontiguousarray(q.reshape(-1, 3, 3))
    n = flat.shape[0]
    J_x, J_q = np.empty((n, 9, 6)), np.empty((n, 9))
    status_array = np.empty(n, dtype=np.intc)
    _batch_done("jacobians", lib.parloco_stance_jacobians_batch(
        n, model, double_ptr(flat), 9, double_ptr(J_x), double_ptr(J_q), int_ptr(status_array)))
    return J_x.reshape(shape + (9, 6)), J_q.reshape(shape + (9,)), status_array.reshape(shape)


def leg_scale(robot, leg: int) -> float:
    """The leg's length scale [m] (parloco_stance_jacobian_leg_scale): the sum of its home
    foot's distances to its three axes."""
    out = ffi.new("double[1]")
    lib.parloco_stance_jacobian_leg_scale(double_ptr(robot.legs[leg]._poe), out)
    return float(out[0])


def active_rows(robot, active, legs, minimum: int = 6) -> np.ndarray:
    """``active`` as a (9,) bool mask in the row order of the stance's J_x."""
    if isinstance(active, str):
        raise ValueError("active must be an (n_legs, 3) mask or (leg, joint) pairs, not a string")
    try:
        array = np.asarray(active, dtype=object)
    except (TypeError, ValueError) as exc:  # pragma: no cover - ragged input
        raise ValueError(f"active must be an (n_legs, 3) mask or (leg, joint) pairs: {exc}") from None
    mask = np.zeros(_ROWS, dtype=bool)
    if array.shape == (robot.n_legs, 3) and all(isinstance(x, (bool, np.bool_)) or x in (0, 1)
                                                 for x in array.ravel()):
        for m, leg in enumerate(legs):
            mask[3 * m: 3 * m + 3] = np.asarray(array[leg], dtype=bool)
    elif array.ndim == 2 and array.shape[1] == 2 or array.size == 0:
        for pair in array.reshape(-1, 2):
            leg_key, joint = pair
            index = robot.leg(leg_key.item() if isinstance(leg_key, np.generic) else leg_key).index
            if index not in legs:
                raise ValueError(f"active pair {tuple(pair)}: leg {robot.legs[index].name!r} is not "
                                 f"in the stance {[robot.legs[k].name for k in legs]}")
            if isinstance(joint, bool) or not isinstance(joint, (int, np.integer)) or not 0 <= joint <= 2:
                raise ValueError(f"active pair {tuple(pair)}: joint must be 0, 1 or 2 (base to foot)")
            row = 3 * legs.index(index) + int(joint)
            if mask[row]:
                raise ValueError(f"active pair {tuple(pair)} is listed twice")
            mask[row] = True
    else:
        raise ValueError(f"active must be an ({robot.n_legs}, 3) boolean mask laid out like joints or "
                         f"a sequence of (leg, joint) pairs, got shape {array.shape}")
    if int(mask.sum()) < minimum:
        raise ValueError(f"at least {minimum} active joints of the stance are needed to determine the "
                         f"body twist (6 DOF), got {int(mask.sum())}")
    return mask


@dataclass(frozen=True)
class StanceSingularityReport:
    """What :func:`singularity` finds, with the fields of the strider module's
    SingularityReport (all geometry in the base frame; legs are indices into robot.legs,
    joints 0-2 base to foot).

    - ``stance``: the three legs; ``active``: the actuated joints as (leg, joint) pairs.
    - ``inverse``: ``(leg, joint, kind)`` per joint whose J_q entry vanishes (``|J_q| <=
      tolerance * leg scale``) or whose reciprocal line is undefined: kind ``"foot_on_axis"``
      (the foot lies on one of the leg's joint axes) or ``"leg_singular"`` (the leg's foot
      Jacobian is singular otherwise, e.g. a straight or folded knee); the evidence gives the
      leg's condition (sigma_min / sigma_max of its foot Jacobian).
    - ``rank``: rank of the active reciprocal screws that are defined (singular values >
      tolerance * sigma_max); 6 means no forward singularity.
    - ``variety``, ``circuit``, ``circuits``: Merlet's type of the smallest dependent subsets of
      the active lines (thesis Sec. 5.3 Cases, :mod:`parloco_gen._line_geometry`), None at rank 6.
    - ``free_twists``: (6 - rank, 6) orthonormal basis of the twists [w; v] the locked active
      joints cannot resist; ``screw_axes`` their axes.
    - ``fix``: the fewest extra stance joints (first in row order) whose actuation restores
      rank 6; ``[]`` at rank 6, None when even all nine leave it below 6.
    - ``singular_values`` (descending) of the defined active rows of J_x, ``J_x`` and ``J_q``
      (NaN rows where undefined), and ``evidence`` as text.
    """

    stance: tuple[int, int, int]
    active: tuple[tuple[int, int], ...]
    inverse: list[tuple[int, int, str]]
    rank: int
    variety: Optional[str]
    circuit: tuple[tuple[int, int], ...]
    circuits: list[tuple[tuple[tuple[int, int], ...], str]]
    free_twists: np.ndarray
    screw_axes: list[ScrewAxis]
    fix: Optional[list[tuple[int, int]]]
    singular_values: np.ndarray
    J_x: np.ndarray = field(repr=False)
    J_q: np.ndarray = field(repr=False)
    evidence: list[str] = field(default_factory=list)

    @property
    def singular(self) -> bool:
        """True for an inverse or a forward singularity."""
        return bool(self.inverse) or self.rank < 6

    def __str__(self) -> str:
        lines = [f"stance legs {list(self.stance)}, active joints {list(self.active)}: rank {self.rank} of 6"]
        if self.inverse:
            lines.append("inverse singular joints: " + ", ".join(
                f"leg {leg} joint {joint} ({kind})" for leg, joint, kind in self.inverse))
        if self.variety is not None:
            lines.append(f"variety {self.variety} (Case {self.variety}), dependent screws {list(self.circuit)}")
        for axis in self.screw_axes:
            where = "at infinity" if axis.point is None else f"through {np.round(axis.point, 4).tolist()}"
            lines.append(f"free twist: axis {np.round(axis.direction, 4).tolist()} {where}, "
                         f"pitch {axis.pitch:.3g}")
        if self.fix == []:
            lines.append("no forward singularity")
        elif self.fix is None:
            lines.append("even actuating all nine stance joints does not restore rank 6")
        else:
            lines.append(f"actuate {self.fix} to restore rank 6")
        lines.extend(self.evidence)
        return "\n".join(lines)


def _normalised_twists(basis: np.ndarray) -> np.ndarray:
    """Unit twists, each signed so that its largest component is positive."""
    out = []
    for twist in basis:
        twist = twist / np.linalg.norm(twist)
        biggest = int(np.argmax(np.abs(twist)))
        out.append(twist if twist[biggest] > 0 else -twist)
    return np.array(out).reshape(-1, 6)


def _screw_axis(twist: np.ndarray, scale: float, tolerance: float) -> ScrewAxis:
    omega, velocity = twist[:3], twist[3:]
    pitch = lg.twist_pitch(twist, scale, tolerance)
    if not np.isfinite(pitch):
        return ScrewAxis(None, velocity / np.linalg.norm(velocity), np.inf)
    return ScrewAxis(np.cross(omega, velocity) / (omega @ omega), omega / np.linalg.norm(omega),
                     pitch)


def _fix(J_x: np.ndarray, used: np.ndarray, candidates: np.ndarray, tolerance: float):
    """Fewest extra ``candidates`` rows (first in row order) that make the ``used`` rows rank 6."""
    if lg.rank(J_x[used], tolerance) == 6:
        return []
    passive = [k for k in range(_ROWS) if candidates[k] and not used[k]]
    for size in range(1, len(passive) + 1):
        for extra in combinations(passive, size):
            rows = used.copy()
            rows[list(extra)] = True
            if lg.rank(J_x[rows], tolerance) == 6:
                return list(extra)
    return None


class ForwardAnalysis(NamedTuple):
    """The forward-singularity part of a report, rows numbered as J_x's (0-8): see
    :func:`forward_analysis`."""

    rank: int
    singular_values: np.ndarray
    free_twists: np.ndarray
    screw_axes: list
    circuits: list  # (rows of one smallest dependent subset, Merlet type), first = ``circuit``
    fix: Optional[list]  # extra rows, [] at rank 6, None when no candidates restore rank 6
    scale: float  # the robot's size [m]: the largest foot distance from the base origin


def forward_analysis(J_x: np.ndarray, used: np.ndarray, candidates: np.ndarray, feet: np.ndarray,
                     tolerance: float) -> ForwardAnalysis:
    """Rank, free twists, line varieties and the fix of the reciprocal screws ``J_x[used]``
    (thesis Ch. 5, Sec. 5.3's Cases by :mod:`parloco_gen._line_geometry`).

    ``used``/``candidates`` (9,) bool: the rows analysed, and the rows a fix may add; row
    ``3 m + j`` is a line through ``feet[m]`` (3, 3) [m, base frame]. ``tolerance`` relative, as
    :func:`singularity`'s. Every robot's report (Robot.singularity, strider.singularity) is this.
    """
    scale = max(float(np.max(np.linalg.norm(feet, axis=1))), 1e-3)
    geometric = GEOMETRY_FACTOR * tolerance
    active_matrix = J_x[used]
    sigma = np.linalg.svd(active_matrix, compute_uv=False)
    rank_value = lg.rank(active_matrix, tolerance)
    free = _normalised_twists(lg.null_space(active_matrix, tolerance)) if rank_value < 6 \
        else np.zeros((0, 6))
    axes = [_screw_axis(t, scale, geometric) for t in free]
    circuits: list = []
    if rank_value < 6:
        rows = [k for k in range(_ROWS) if used[k]]
        lines = [lg.Line.from_row(J_x[k], feet[k // 3]) for k in rows]
        for subset in lg.minimal_circuits(lines, tolerance):
            members = [lines[i] for i in subset]
            circuits.append((tuple(rows[i] for i in subset), lg.classify_circuit(members, geometric, scale)))
    return ForwardAnalysis(rank_value, sigma, free, axes, circuits, _fix(J_x, used, candidates, tolerance), scale)


def _foot_on_axis(robot, leg: int, joints: np.ndarray, foot: np.ndarray, length: float):
    """The joints (0-2) whose current axis passes within ``length`` of the foot."""
    columns = robot.foot_jacobian(leg, joints).T  # c_j = w'_j x (P - q'_j): |c_j| = distance
    return [j for j in range(3) if np.linalg.norm(columns[j]) <= length], columns


def singularity(robot, joints, active, stance, tolerance: float = RANK_TOLERANCE):
    """Inverse and forward singularities of a stance configuration (thesis Ch. 5).

    ``joints`` (n_legs, 3); ``active`` as in the module doc (at least six stance joints);
    ``tolerance`` relative: singular values of J_x[active] above ``tolerance * sigma_max``
    count toward the rank, a J_q entry vanishes when ``|J_q| <= tolerance * leg scale`` (see
    :func:`leg_scale`), and the geometric predicates use ``GEOMETRY_FACTOR * tolerance`` times
    the robot's size. Undefined reciprocal lines (foot on an axis) are reported as inverse
    singularities and left out of the forward analysis. Returns a
    :class:`StanceSingularityReport`.
    """
    legs = stance_legs(robot, stance)
    mask = active_rows(robot, active, legs)
    if not (isinstance(tolerance, numbers.Real) and 0 < tolerance < 1):
        raise ValueError(f"tolerance must be in (0, 1), got {tolerance!r}")
    q = robot._joints(joints)
    if q.ndim != 2:
        raise ValueError(f"joints must have shape ({robot.n_legs}, 3) (one configuration), got {q.shape}")
    J_x, J_q, status = jacobians(robot, q[None], legs)
    J_x, J_q = J_x[0], J_q[0]
    if status[0] == Status.BAD_INPUT:
        raise ValueError("joints of the stance legs must be finite angles (|angle| <= 1e6 rad)")
    feet = robot.feet_from_joints(q)[list(legs)]
    defined = np.array([np.all(np.isfinite(J_x[k])) for k in range(_ROWS)])
    evidence: list[str] = []

    inverse: list[tuple[int, int, str]] = []
    for m, leg in enumerate(legs):
        size = leg_scale(robot, leg)
        rows = range(3 * m, 3 * m + 3)
        vanishing = [k for k in rows if not defined[k] or not abs(J_q[k]) > tolerance * size]
        if not vanishing:
            continue
        on_axis, columns = _foot_on_axis(robot, leg, q[leg], feet[m],
                                         FOOT_ON_AXIS * size)
        kind = "foot_on_axis" if on_axis else "leg_singular"
        sigma = np.linalg.svd(columns, compute_uv=False)
        name = robot.legs[leg].name
        condition = f"foot Jacobian sigma_min / sigma_max = {sigma[-1] / sigma[0]:.1e}"
        if on_axis:
            evidence.append(f"leg {leg} ({name}): the foot is on the axis of joint(s) {on_axis}; {condition}")
        else:
            evidence.append(f"leg {leg} ({name}): {condition}")
        for k in vanishing:
            inverse.append((leg, k % 3, kind))
            if not defined[k]:
                evidence.append(f"leg {leg} joint {k % 3}: reciprocal line undefined, left out of the "
                                "forward analysis")

    pair_of = [(legs[k // 3], k % 3) for k in range(_ROWS)]
    forward = forward_analysis(J_x, mask & defined, defined, feet, tolerance)
    circuits = [(tuple(pair_of[k] for k in rows), kind) for rows, kind in forward.circuits]
    circuit, variety = circuits[0] if circuits else ((), None)
    return StanceSingularityReport(
        stance=legs, active=tuple(pair_of[k] for k in range(_ROWS) if mask[k]), inverse=inverse,
        rank=forward.rank, variety=variety, circuit=circuit, circuits=circuits,
        free_twists=forward.free_twists, screw_axes=forward.screw_axes,
        fix=None if forward.fix is None else [pair_of[k] for k in forward.fix],
        singular_values=forward.singular_values, J_x=J_x, J_q=J_q, evidence=evidence)


# ---------------------------------------------------------------------------------------
# Instantaneous kinematics: joint rates, body twist, conditioning, joint screws (Ch. 4)
# ---------------------------------------------------------------------------------------

_OK, _SINGULAR = int(Status.OK), int(Status.SINGULAR)


def _optional_pose(pose):
    return None if pose is None else as_array(pose, "pose", (4, 4))


def _spread(robot, legs, stance_values: np.ndarray) -> np.ndarray:
    """(..., 3, 3) rows of the stance legs as (..., n_legs, 3), NaN rows outside the stance."""
    if legs == robot._all_legs:
        return stance_values
    out = np.full(stance_values.shape[:-2] + (robot.n_legs, 3), np.nan)
    out[..., list(legs), :] = stance_values
    return out


def _mask(robot, active, legs):
    mask = np.ascontiguousarray(active_rows(robot, active, legs).astype(np.intc))
    return mask, int_ptr(mask)


def _inverse_error(legs, rates: np.ndarray) -> SingularJacobianError:
    pairs = [(legs[k // 3], k % 3) for k in range(_ROWS) if np.isnan(rates.reshape(-1)[k])]
    return SingularJacobianError(
        f"inverse singularity: J_q vanishes (or the reciprocal line is undefined) for (leg, joint) "
        f"{pairs}; their rates are undetermined or unbounded (Robot.singularity tells why)",
        "inverse", pairs)


def joint_rates(robot, joints, stance, twist, pose=None, passive: bool = False):
    """Inverse instantaneous kinematics of a stance: the joint rates (n_legs, 3) [rad/s] that
    move the base with ``twist`` [w; v] relative to the ground, the feet fixed.

    ``twist`` in base-frame components, or world-frame ones with ``pose`` (o_T_b, Eq. 4.11).
    Each stance rate is ``-(J_x[k] @ twist) / J_q[k]``; rows of legs outside the stance are NaN.
    ``passive=True`` also returns the foot rates (n_legs, 3): each stance leg's last-link angular
    velocity relative to the ground (the passive foot screws' rates), in the twist's frame.
    A single call raises :class:`SingularJacobianError` (kind "inverse") when a J_q entry
    vanishes (``|J_q| <= RANK_TOLERANCE * leg scale``); batched (leading dims on joints,
    twist or pose): ``(rates, [foot_rates,] status)`` with NaN for singular joints.
    """
    legs = stance_legs(robot, stance)
    model = jacobian_model(robot, legs)[1]
    q = _stance_joints(robot, joints, legs)
    twist_array = as_array(twist, "twist", (6,))
    pose_array = _optional_pose(pose)
    if q.ndim == 2 and twist_array.ndim == 1 and (pose_array is None or pose_array.ndim == 2):
        rates = np.empty((3, 3))
        foot = np.empty((3, 3)) if passive else None
        status = lib.parloco_stance_joint_rates(
            model, double_ptr(q), double_ptr(twist_array),
            ffi.NULL if pose_array is None else double_ptr(pose_array), double_ptr(rates),
            ffi.NULL if foot is None else double_ptr(foot))
        if status != _OK:
            require_finite(q, "joints")
            require_finite(twist_array, "twist")
            if pose_array is not None:
                require_rigid(pose_array, "pose")
            if status == _SINGULAR:
                raise _inverse_error(legs, rates)
            raise ValueError("joint_rates: invalid input: joint angles must be finite (|angle| <= 1e6 "
                             "rad) and the rates must not overflow double precision")
        if passive:
            return _spread(robot, legs, rates), _spread(robot, legs, foot)
        return _spread(robot, legs, rates)
    items = [(twist_array, 1), (q, 2)] + ([] if pose_array is None else [(pose_array, 2)])
    batch = Batch(items)
    rates = np.empty(batch.shape + (3, 3))
    foot = np.empty(batch.shape + (3, 3)) if passive else None
    status_array = np.empty(batch.shape, dtype=np.intc)
    _batch_done("joint_rates", lib.parloco_stance_joint_rates_batch(
        batch.count, model, batch.pointer(1), batch.stride(1), batch.pointer(0), batch.stride(0),
        ffi.NULL if pose_array is None else batch.pointer(2), 0 if pose_array is None else batch.stride(2),
        double_ptr(rates), ffi.NULL if foot is None else double_ptr(foot), int_ptr(status_array)))
    if passive:
        return _spread(robot, legs, rates), _spread(robot, legs, foot), status_array
    return _spread(robot, legs, rates), status_array


def body_twist(robot, joints, stance, joint_rates, active, pose=None):
    """Forward instantaneous kinematics of a stance: ``(twist (6,), residual)`` from the rates
    of at least six ``active`` stance joints.

    ``joint_rates`` (n_legs, 3) like ``joints`` [rad/s], only the active entries read. Solves
    ``J_x[A] twist = -J_q[A] rates[A]`` (exactly for six, by least squares for seven to nine)
    for the base twist [w; v] relative to the ground (world components with ``pose``), and
    the residual ``|J_x[A] twist + J_q[A] rates[A]|`` [m/s]. Raises ValueError for bad input
    and :class:`SingularJacobianError` (kind "forward") at rank < 6 of the active rows;
    batched (leading dims on joints, joint_rates or pose): ``(twist, residual, status)``.
    """
    legs = stance_legs(robot, stance)
    model = jacobian_model(robot, legs)[1]
    mask, mask_pointer = _mask(robot, active, legs)
    q = _stance_joints(robot, joints, legs)
    rates = _stance_joints(robot, joint_rates, legs, "joint_rates")
    pose_array = _optional_pose(pose)
    if q.ndim == 2 and rates.ndim == 2 and (pose_array is None or pose_array.ndim == 2):
        buffer = np.empty(7)  # the twist, then the residual
        pointer = double_ptr(buffer)
        status = lib.parloco_stance_body_twist(model, double_ptr(q), mask_pointer, double_ptr(rates),
                                               ffi.NULL if pose_array is None else double_ptr(pose_array),
                                               pointer, pointer + 6)
        if status != _OK:
            require_finite(q, "joints")
            require_finite(rates.reshape(-1)[mask.astype(bool)], "joint_rates (active entries)")
            if pose_array is not None:
                require_rigid(pose_array, "pose")
            if status == _SINGULAR:
                raise SingularJacobianError(
                    "forward singularity: the active joints leave the base twist undetermined (rank of "
                    "J_x[active] < 6, or an active reciprocal line is undefined; Robot.singularity tells "
                    "which variety and which extra joints fix it)", "forward")
            raise ValueError("body_twist: invalid input: joint angles must be finite (|angle| <= 1e6 rad) "
                             "and the twist must not overflow double precision")
        return buffer[:6], float(buffer[6])
    items = [(rates, 2), (q, 2)] + ([] if pose_array is None else [(pose_array, 2)])
    batch = Batch(items)
    twist = np.empty(batch.shape + (6,))
    residual = np.empty(batch.shape)
    status_array = np.empty(batch.shape, dtype=np.intc)
    _batch_done("body_twist", lib.parloco_stance_body_twist_batch(
        batch.count, model, batch.pointer(1), batch.stride(1), mask_pointer, batch.pointer(0), batch.stride(0),
        ffi.NULL if pose_array is None else batch.pointer(2), 0 if pose_array is None else batch.stride(2),
        double_ptr(twist), double_ptr(residual), int_ptr(status_array)))
    return twist, residual, status_array


@dataclass(frozen=True)
class StanceConditioning:
    """Result of :func:`conditioning` (arrays with the batch shape when batched): sigma_min,
    sigma_max (extreme singular values of the active rows of J_x, moments in m about the base
    origin), inverse_condition = sigma_min / sigma_max, jq_min = the smallest |J_q| / leg scale
    over all nine stance joints, status: OK, or SINGULAR when inverse_condition or jq_min <= the
    tolerance or a reciprocal line is undefined (then NaN values)."""

    sigma_min: float | np.ndarray
    sigma_max: float | np.ndarray
    inverse_condition: float | np.ndarray
    jq_min: float | np.ndarray
    status: Status | np.ndarray


def _tolerance(tolerance) -> float:
    value = float(tolerance) if isinstance(tolerance, numbers.Real) and not isinstance(tolerance, bool) \
        else float("nan")
    if not (value >= 0 and np.isfinite(value)):
        raise ValueError(f"tolerance must be a finite number >= 0, got {tolerance!r}")
    return value


def conditioning(robot, joints, stance, active, tolerance: float = RANK_TOLERANCE):
    """A controller's per-configuration check of a stance (parloco_stance_conditioning): a
    :class:`StanceConditioning`. ``tolerance`` relative (RANK_TOLERANCE flags exact
    singularities; a controller keeping clear of them would use e.g. 1e-3). Batched over
    joints (N, n_legs, 3)."""
    legs = stance_legs(robot, stance)
    model = jacobian_model(robot, legs)[1]
    mask, mask_pointer = _mask(robot, active, legs)
    q = _stance_joints(robot, joints, legs)
    value = _tolerance(tolerance)
    if q.ndim == 2:
        report = np.empty(4)
        status = lib.parloco_stance_conditioning(model, double_ptr(q), mask_pointer, value, double_ptr(report))
        if status == Status.BAD_INPUT:
            raise ValueError("conditioning: joint angles must be finite (|angle| <= 1e6 rad)")
        values = report.tolist()
        return StanceConditioning(values[0], values[1], values[2], values[3], Status(status))
    flat = np.ascontiguousarray(q.reshape(-1, 3, 3))
    report = np.empty((flat.shape[0], 4))
    status_array = np.empty(flat.shape[0], dtype=np.intc)
    _batch_done("conditioning", lib.parloco_stance_conditioning_batch(
        flat.shape[0], model, double_ptr(flat), 9, mask_pointer, value, double_ptr(report), int_ptr(status_array)))
    report = report.reshape(q.shape[:-2] + (4,))
    return StanceConditioning(report[..., 0], report[..., 1], report[..., 2], report[..., 3],
                              status_array.reshape(q.shape[:-2]))


def joint_screws(robot, joints, stance) -> np.ndarray:
    """The joint screws of the stance legs (Eqs. 4.5-4.6): (3, 6, 6), [m, j] = [S; So] of joint
    j of the m-th stance leg in the base frame (j = 0-2 its joints, So = q x S about the base
    origin; 3-5 the passive foot joints along the base axes x, y, z through the foot).
    ``J_x[3 m + k] @ screws[m, j]`` is 0 for j != k and J_q[3 m + k] for j = k."""
    legs = stance_legs(robot, stance)
    model = jacobian_model(robot, legs)[1]
    q = _stance_joints(robot, joints, legs)
    if q.ndim != 2:
        raise ValueError(f"joints must have shape ({robot.n_legs}, 3) (one configuration), got {q.shape}")
    screws = np.empty((3, 6, 6))
    if lib.parloco_stance_joint_screws(model, double_ptr(q), double_ptr(screws)) != _OK:
        raise ValueError("joint_screws: joint angles must be finite (|angle| <= 1e6 rad)")
    return screws
