"""Fault-tolerant state estimation every control cycle: ``Robot.tracker`` and ``strider.Tracker``.

A tracker follows the assembly mode the robot is in (thesis Sec. 2.4 and Ch. 10): each step is
Gauss-Newton from the previous estimate on the loop equations of the stance feet with the
readings in use, verified (converged, no jump, not near a singularity), with the complete solve
of the sensing case (``Robot.forward_displacement``'s C) as the fallback; a fault is detected
when the fitted feet miss the ground by more than ``fault_tolerance`` and isolated by freeing
each reading in turn; the faulty reading is excluded (the sensing case steps down: 3-3-3 ->
3-3-2 -> ...) until it agrees with its estimate again for ``readmit_cycles`` steps. The C is
generated/parloco_tracker.c (derivation: derive/stance/tracker.py); docs/tracking.md explains
the method, the settings and the measured scores.
"""
from __future__ import annotations

import struct
from dataclasses import dataclass
from typing import NamedTuple, Optional

import numpy as np

from ._arrays import double_ptr, int_ptr
from ._core import ffi, lib
from ._errors import Status
from ._lazy_record import LazyRecord, _new, _set

_new_tuple = tuple.__new__  # a NamedTuple from its values without its Python-level __new__
_FLOAT64 = np.dtype(np.float64)
_DOUBLES = ffi.typeof("double[]")
_from_buffer = ffi.from_buffer
_tracker_step = lib.parloco_tracker_step

MAX_LEGS = lib.PARLOCO_TRACKER_MAX_LEGS
_STATUS = {int(s): s for s in Status}
_SINGULAR, _BAD_INPUT = int(Status.SINGULAR), int(Status.BAD_INPUT)  # plain ints: cheaper to compare
_VERDICTS = {1: "sensor", 2: "leg", 3: "multiple_legs"}
_SETTINGS = ("fault_tolerance", "max_joint_step", "max_rotation_step", "max_translation_step",
             "condition_limit", "readmit_tolerance", "readmit_cycles")


@dataclass(frozen=True)
class TrackerSettings:
    """A tracker's tuning (defaults: ``parloco_tracker_default_settings``, docs/tracking.md).

    ``fault_tolerance`` [m]: largest stance-foot misfit of consistent readings (default 2e-3 of
    the legs' scale, the mean distance of the feet at zero angles from the base origin);
    ``max_joint_step`` [rad], ``max_rotation_step`` [rad], ``max_translation_step`` [m]: the
    largest change per step of an estimated joint and of the body (more: a jump, checked by
    the complete solve); ``condition_limit``: above it the sensing case is near a singularity;
    ``readmit_tolerance`` [rad] and ``readmit_cycles``: a reading found faulty is used again
    after it agrees with its estimate within the tolerance for that many steps.
    """

    fault_tolerance: float
    max_joint_step: float
    max_rotation_step: float
    max_translation_step: float
    condition_limit: float
    readmit_tolerance: float
    readmit_cycles: int


@dataclass(frozen=True)
class TrackerFault:
    """A tracker's fault verdict (the fields of the strider module's fault report).

    ``status``: "sensor" (one reading: ``leg`` and ``joint``), "leg" (the readings of
    ``leg``: freeing that leg's readings, and no single one, explains the misfit; four or more
    stance legs) or "multiple_legs" (inconsistent readings that no single reading or leg
    explains: more than one fault, or too little redundancy to isolate one: see
    ``redundancy``). ``leg``/``joint``: in the convention of the tracker's module (Robot:
    0-based index in ``robot.legs`` and in the leg's ``joint_names``; strider: leg 1-3 and
    joint 2-4 as in theta_{joint,leg}); ``leg_name``/``joint_name`` where known. Evidence:
    ``misfit`` [m], the largest stance-foot misfit with every reading in use, against
    ``tolerance`` (NaN for a verdict found inside :meth:`Tracker.run`, which records no
    per-cycle misfit); ``cycle``, the step (0-based, counted from the tracker's start) it was found.
    """

    status: str
    leg: Optional[int]
    joint: Optional[int]
    misfit: float
    tolerance: float
    cycle: int
    redundancy: int
    leg_name: Optional[str] = None
    joint_name: Optional[str] = None


class TrackerWork(NamedTuple):
    """The work one step did (C ``parloco_tracker_work``; its bound: docs/tracking.md, "Work per
    step"): ``fits`` (Gauss-Newton fits started), ``newton_iterations`` (linearisations of every
    stance foot's loop equations, each with its normal equations factored), ``loop_evaluations``
    (loop residuals alone), ``candidates`` (isolation candidates fitted), ``complete_solves``."""

    fits: int
    newton_iterations: int
    loop_evaluations: int
    candidates: int
    complete_solves: int


_ESTIMATE = "parloco_tracker_estimate"
_F8, _I4 = np.dtype(np.float64), np.dtype(np.intc)
_ndarray = np.ndarray
_INT = struct.Struct("=i")  # a C int (the estimate's status)
_STATUS_AT = ffi.offsetof(_ESTIMATE, "status")
_POSE_AT, _JOINTS_AT = ffi.offsetof(_ESTIMATE, "pose"), ffi.offsetof(_ESTIMATE, "joints")
_USED_AT, _EXCLUDED_AT = ffi.offsetof(_ESTIMATE, "used"), ffi.offsetof(_ESTIMATE, "excluded")
_FAULTY_AT = ffi.offsetof(_ESTIMATE, "faulty")


class TrackerEstimate(LazyRecord):
    """One step's estimate.

    ``pose`` (4, 4): o_T_b in the frame of the feet (world frame when feet were given, else the
    frame of Eqs. 2.9-2.11); ``joints`` (n_legs, 3) [rad]: every joint (unsensed and excluded
    ones estimated for stance legs; swing legs: the reading, or the last estimate);
    ``status``: :class:`parloco_gen.Status` (OK; SINGULAR near a singularity of the sensing
    case, the branch nearest the prediction kept; NO_SOLUTION: inconsistent readings not
    isolated, the pose is their least-squares fit and not to be trusted; NO_CONVERGENCE: no
    estimate, the previous one repeated); ``case``: the sensing case, readings in use per
    stance leg in stance order (e.g. "3-3-2"); ``excluded`` (n_legs, 3) bool: readings not
    used (``sensor_ok`` False, not finite, or found faulty); ``fault``: the last
    :class:`TrackerFault` (or None); ``branch_changed``: the estimate left the previous step's
    assembly mode; ``condition``: estimated condition number of the scaled loop Jacobian
    (distance to singularity: large = near).

    Also: ``residual`` [m] (largest stance-foot misfit of the fit), ``faulty`` (n_legs, 3) bool
    (verdicts in force), ``fault_detected`` (this step's readings were inconsistent),
    ``redundancy`` (loop equations minus unknowns: 0 undetectable, 1 detectable, >= 2
    isolable), ``complete_solve`` (the step fell back to it), ``iterations``, ``stance``, and
    ``singularity``: when the status is SINGULAR on a three-leg stance, Ch. 5's report of the
    sensing case (:meth:`parloco_gen.Robot.singularity` with the readings in use as the active
    joints, relative tolerance 10 / condition_limit): ``.variety`` (Merlet's type of the
    dependent lines), ``.rank``, ``.free_twists``, ``.fix``; None otherwise. ``work``: the
    step's :class:`TrackerWork`.

    Made from one copy of the C estimate, each field decoded when first read (a
    :class:`parloco_gen._lazy_record.LazyRecord`: read-only, iterable and indexable in field
    order as the NamedTuple it was, picklable); it stays valid after the tracker's next step.
    """

    _fields = ("pose", "joints", "status", "case", "excluded", "fault", "branch_changed", "condition",
               "residual", "faulty", "fault_detected", "redundancy", "complete_solve", "iterations", "stance",
               "singularity", "work")
    _field_defaults = {"singularity": None, "work": None}
    # decoded when first read: pose, joints, status and case each alone (what a controller
    # reads every cycle), the two masks together, and the other scalars together
    _groups = {"excluded": "masks", "faulty": "masks",
               **{name: "details" for name in ("branch_changed", "condition", "residual", "fault_detected",
                                               "redundancy", "complete_solve", "iterations", "work")}}
    __slots__ = _fields + ("_raw", "_tracker")

    pose: np.ndarray
    joints: np.ndarray
    status: Status
    case: str
    excluded: np.ndarray
    fault: Optional[TrackerFault]
    branch_changed: bool
    condition: float
    residual: float
    faulty: np.ndarray
    fault_detected: bool
    redundancy: int
    complete_solve: bool
    iterations: int
    stance: tuple
    singularity: Optional[object]
    work: Optional[TrackerWork]

    # ---- decoded from _raw (a bytearray copy of the C estimate: the arrays are views of it,
    # owned by this estimate and writable as the copies they replace were)

    # (each array made with its shape by one np.ndarray call: a frombuffer and a reshape made
    # two arrays, ~0.3 us more per field on this host)

    def _decode_pose(self) -> np.ndarray:
        return _ndarray((4, 4), _F8, self._raw, _POSE_AT)

    def _decode_joints(self) -> np.ndarray:
        return _ndarray((self._tracker._n, 3), _F8, self._raw, _JOINTS_AT)

    def _decode_status(self) -> Status:
        return _STATUS[_INT.unpack_from(self._raw, _STATUS_AT)[0]]

    def _decode_case(self) -> str:
        n = self._tracker._n
        return self._tracker._case(bytes(self._raw[_USED_AT:_USED_AT + 4 * n]), self.stance)

    def _decode_masks(self) -> None:
        raw, shape = self._raw, (self._tracker._n, 3)
        _set(self, "excluded", _ndarray(shape, _I4, raw, _EXCLUDED_AT).astype(np.bool_))
        _set(self, "faulty", _ndarray(shape, _I4, raw, _FAULTY_AT).astype(np.bool_))

    def _decode_details(self) -> None:
        c = ffi.from_buffer("parloco_tracker_estimate *", self._raw)  # the copy, read as the C struct
        _set(self, "branch_changed", c.branch_changed != 0)
        _set(self, "condition", c.condition)
        _set(self, "residual", c.residual)
        _set(self, "fault_detected", c.fault_detected != 0)
        _set(self, "redundancy", c.redundancy)
        _set(self, "complete_solve", c.complete_solve != 0)
        _set(self, "iterations", c.iterations)
        w = c.work
        _set(self, "work", _new_tuple(TrackerWork, (w.fits, w.newton_iterations, w.loop_evaluations, w.candidates,
                                                    w.complete_solves)))

    def _decode_singularity(self) -> None:
        return None  # set when the estimate is made, for a SINGULAR step


@dataclass(frozen=True)
class TrackerRun:
    """:meth:`Tracker.run` over T cycles: ``pose`` (T, 4, 4), ``joints`` (T, n_legs, 3),
    ``status`` (T,) int (:class:`parloco_gen.Status` values), ``case`` (T,) str, ``excluded``
    (T, n_legs, 3) bool, ``branch_changed`` (T,) bool, and ``fault_detected`` (T,) bool,
    ``fault_verdict`` (T,) int (0 none, 1 sensor, 2 leg, 3 not isolated), ``condition`` (T,),
    ``residual`` (T,) [m], ``used`` (T, n_legs) int (readings in use per leg, 0 for swing legs)."""

    pose: np.ndarray
    joints: np.ndarray
    status: np.ndarray
    case: np.ndarray
    excluded: np.ndarray
    branch_changed: np.ndarray
    fault_detected: np.ndarray
    fault_verdict: np.ndarray
    condition: np.ndarray
    residual: np.ndarray
    used: np.ndarray


def feet_from_distances(foot_distances) -> np.ndarray:
    """Three feet (3, 3) in the frame of Eqs. 2.9-2.11 from their distances (d12, d23, d31):
    a triangle with those sides, placed in that frame by parloco_strider_pose_from_feet (the
    SymPy-derived frame: origin at the feet's centroid, X toward P1, Z = X x (P2 - centroid))."""
    d12, d23, d31 = (float(v) for v in foot_distances)
    x3 = (d31 * d31 + d12 * d12 - d23 * d23) / (2.0 * d12)  # the law of cosines at P1
    triangle = np.ascontiguousarray([[0.0, 0.0, 0.0], [d12, 0.0, 0.0],
                                     [x3, np.sqrt(max(d31 * d31 - x3 * x3, 0.0)), 0.0]])
    frame, degeneracy = np.empty((4, 4)), np.empty(2)
    lib.parloco_strider_pose_from_feet(double_ptr(triangle), double_ptr(frame), double_ptr(degeneracy))
    return np.ascontiguousarray(triangle @ frame[:3, :3].T + frame[:3, 3])


# the slots a step sets, set directly (cheaper than object.__setattr__ by name)
_set_raw, _set_tracker, _set_stance, _set_fault = (getattr(TrackerEstimate, name).__set__
                                                   for name in ("_raw", "_tracker", "stance", "fault"))


class Tracker:
    """A stance tracker for one robot (build it with :meth:`parloco_gen.Robot.tracker` or
    :class:`parloco_gen.strider.Tracker`). ``step`` per control cycle, ``run`` over a log,
    ``set_stance`` when a foot lifts or touches down; ``settings``; ``cycle`` (steps so far)."""

    def __init__(self, robot, stance, feet=None, foot_distances=None, initial_pose=None,
                 nominal_joints=None, settings: Optional[TrackerSettings] = None,
                 convention: str = "robot", strider_model=None):
        self.robot = robot
        self._n = robot.n_legs
        if self._n > MAX_LEGS:
            raise ValueError(f"a tracker follows at most {MAX_LEGS} legs; {robot.name} has {self._n}")
        self._convention = convention
        self._poe = np.ascontiguousarray(robot._poe, dtype=np.float64)
        self._state = ffi.new("parloco_tracker_state *")
        self._estimate = ffi.new("parloco_tracker_estimate *")
        self._estimate_bytes = ffi.buffer(self._estimate)
        self._cases: dict = {}
        c_settings = ffi.new("parloco_tracker_settings *")
        if lib.parloco_tracker_default_settings(self._n, double_ptr(self._poe), c_settings) != 0:
            raise ValueError("the robot's leg models are not finite")
        if settings is not None:
            if not isinstance(settings, TrackerSettings):
                raise TypeError("settings must be a TrackerSettings (see Tracker.default_settings)")
            for name in _SETTINGS:
                setattr(c_settings, name, getattr(settings, name))
        pose_ptr = ffi.NULL
        if initial_pose is not None:
            pose = np.ascontiguousarray(initial_pose, dtype=np.float64)
            if pose.shape != (4, 4) or not np.all(np.isfinite(pose)):
                raise ValueError("initial_pose must be a finite (4, 4) rigid transform")
            pose_ptr = double_ptr(pose)
        nominal_ptr = ffi.NULL
        if nominal_joints is not None:
            nominal = np.ascontiguousarray(nominal_joints, dtype=np.float64)
            if nominal.shape != (self._n, 3) or not np.all(np.isfinite(nominal)):
                raise ValueError(f"nominal_joints must be a finite ({self._n}, 3) array")
            nominal_ptr = double_ptr(nominal)
        if strider_model is not None:  # STriDER's legs from its own model (parloco_strider_leg_poe)
            status = lib.parloco_strider_tracker_init(self._state, strider_model, c_settings, pose_ptr, nominal_ptr)
        else:
            status = lib.parloco_tracker_init(self._state, self._n, double_ptr(self._poe), c_settings, pose_ptr,
                                              nominal_ptr)
        if status != 0:
            raise ValueError("tracker settings out of range (tolerances must be positive) or "
                             "initial_pose is not a rigid transform")
        self.settings = TrackerSettings(*(getattr(self._state.settings, n) for n in _SETTINGS))
        self.cycle = 0
        self.fault: Optional[TrackerFault] = None
        self._stance_flags = np.zeros(self._n, dtype=np.intc)
        self._flags_pointed, self._flags_pointer = None, ffi.NULL  # _stance_flags' cffi pointer, and of which array
        self._feet = np.zeros((self._n, 3))
        self._stance_order: tuple = ()
        self._pending_feet = True
        self.set_stance(stance, feet, foot_distances)

    # ---- stance ------------------------------------------------------------------------

    def set_stance(self, stance, feet=None, foot_distances=None) -> None:
        """The legs on the ground from the next step on: ``stance`` three or more legs (indices
        or foot names). ``feet`` (len(stance), 3): their world positions in stance order; or
        ``foot_distances`` (three legs only: |P_iP_j|, |P_jP_k|, |P_kP_i|, poses then in the
        frame of Eqs. 2.9-2.11); or neither after the first step: legs that stay keep their
        feet and a foot that touches down is placed where the estimate puts it."""
        try:
            legs = tuple(self.robot.leg(leg).index for leg in stance)
        except TypeError:
            raise ValueError(f"stance must be three or more legs (indices or foot names), got {stance!r}") from None
        if len(legs) < 3 or len(set(legs)) != len(legs):
            raise ValueError(f"stance must be three or more distinct legs, got {stance!r}")
        if feet is not None and foot_distances is not None:
            raise ValueError("give feet or foot_distances, not both")
        world = None
        if foot_distances is not None:
            if len(legs) != 3:
                raise ValueError("foot_distances fix three feet: the stance must be three legs")
            from ._stance_fk import _distances
            world = feet_from_distances(_distances(foot_distances))
        elif feet is not None:
            try:
                world = np.asarray(feet, dtype=np.float64)
            except (TypeError, ValueError):
                raise ValueError("feet must be a (len(stance), 3) array of world positions") from None
            if world.shape != (len(legs), 3) or not np.all(np.isfinite(world)):
                raise ValueError(f"feet must be a finite ({len(legs)}, 3) array (row m = the m-th "
                                 f"stance foot), got shape {world.shape}")
        elif self.cycle == 0:
            raise ValueError("the first stance needs its feet: feet (world positions) or foot_distances")
        flags = np.zeros(self._n, dtype=np.intc)
        flags[list(legs)] = 1
        if world is not None:
            spread = world - world.mean(axis=0)
            if np.linalg.matrix_rank(spread, tol=1e-6 * max(float(np.abs(spread).max()), 1e-300)) < 2:
                raise ValueError("feet are collinear or coincident: they do not fix the body's pose")
            self._feet = np.zeros((self._n, 3))
            self._feet[list(legs)] = world
            self._pending_feet = True
        else:
            self._pending_feet = False
        self._stance_flags = flags
        self._stance_order = legs

    @property
    def stance(self) -> tuple:
        return self._stance_order

    # ---- one step ----------------------------------------------------------------------

    def _readings(self, joints, sensor_ok):
        try:
            q = np.ascontiguousarray(joints, dtype=np.float64)
        except (TypeError, ValueError):
            raise ValueError(f"joints must be a ({self._n}, 3) array of angles [rad]") from None
        if q.shape != (self._n, 3):
            raise ValueError(f"joints must have shape ({self._n}, 3), got {q.shape}")
        ok = None
        if sensor_ok is not None:
            raw = np.asarray(sensor_ok)
            if raw.shape != (self._n, 3):
                raise ValueError(f"sensor_ok must have shape ({self._n}, 3), got {raw.shape}")
            if raw.dtype != bool and not np.all((raw == 0) | (raw == 1)):
                raise ValueError("sensor_ok must hold booleans or 0/1 only")
            ok = np.ascontiguousarray(raw, dtype=np.intc)
        return q, ok

    def step(self, joints, sensor_ok=None) -> TrackerEstimate:
        """One control cycle: ``joints`` (n_legs, 3) readings [rad], ``sensor_ok`` (n_legs, 3)
        bool (default all True; a NaN reading counts as not ok). Returns a
        :class:`TrackerEstimate`."""
        joints_ptr = None
        if sensor_ok is None and type(joints) is np.ndarray and joints.dtype is _FLOAT64 \
                and joints.shape == (self._n, 3):  # the readings as C takes them (inline: a call costs)
            try:
                joints_ptr = _from_buffer(_DOUBLES, joints)
            except ValueError:  # not C-contiguous
                pass
        ok_ptr = ffi.NULL
        if joints_ptr is None:  # not a C-contiguous float64 (n_legs, 3) array, or a mask given
            q, ok = self._readings(joints, sensor_ok)
            joints_ptr, ok_ptr = double_ptr(q), (ffi.NULL if ok is None else int_ptr(ok))
        feet = double_ptr(self._feet) if self._pending_feet else ffi.NULL
        flags = self._stance_flags
        if flags is not self._flags_pointed:  # the stance's pointer, made once per stance array
            self._flags_pointer, self._flags_pointed = int_ptr(flags), flags
        status = _tracker_step(self._state, joints_ptr, ok_ptr, self._flags_pointer, feet, self._estimate)
        if status == _BAD_INPUT:
            raise ValueError("the tracker refused the step (stance or feet not valid)")
        self._pending_feet = not self._state.initialized  # the feet again until a first estimate
        # the step's estimate: a copy of the C estimate, its fields decoded when read
        e = self._estimate
        if e.fault_verdict in _VERDICTS:
            self.fault = self._fault(int(e.fault_verdict), int(e.fault_leg), int(e.fault_joint),
                                     float(e.fault_misfit), int(e.redundancy), self.cycle)
        estimate = _new(TrackerEstimate)
        _set_raw(estimate, bytearray(self._estimate_bytes))
        _set_tracker(estimate, self)
        _set_stance(estimate, self._stance_order)
        _set_fault(estimate, self.fault)
        if e.status == _SINGULAR:
            _set(estimate, "singularity", self._singularity(estimate.joints, estimate.excluded))
        # (any other step: singularity is None, decoded when read)
        self.cycle += 1
        return estimate

    def _singularity(self, joints, excluded):
        """Ch. 5's report of a three-leg sensing case near its singularity (None otherwise)."""
        if len(self._stance_order) != 3:
            return None
        active = np.zeros((self._n, 3), dtype=bool)
        legs = list(self._stance_order)
        active[legs] = ~excluded[legs]
        try:
            return self.robot.singularity(joints, active, self._stance_order,
                                          tolerance=10.0 / self.settings.condition_limit)
        except ValueError:  # fewer than six readings in use: no report of that kind
            return None

    def _case(self, used: bytes, stance: tuple) -> str:
        """The sensing case from the C estimate's per-leg reading counts (their bytes: the
        cache key with the stance, as few distinct cases occur in a run)."""
        case = self._cases.get((used, stance))
        if case is None:
            counts = np.frombuffer(used, dtype=np.intc)
            case = "-".join(str(int(counts[leg])) for leg in stance)
            self._cases[(used, stance)] = case
        return case

    def _fault(self, verdict, leg, joint, misfit, redundancy, cycle) -> TrackerFault:
        leg_index = None if leg < 0 else leg
        joint_index = None if joint < 0 else joint
        leg_name = None if leg_index is None else self.robot.legs[leg_index].name
        joint_name = (None if leg_index is None or joint_index is None
                      else self.robot.legs[leg_index].joint_names[joint_index])
        if self._convention == "strider":  # theta_{joint,leg}: leg 1-3, joint 2-4
            leg_index = None if leg_index is None else leg_index + 1
            joint_index = None if joint_index is None else joint_index + 2
        return TrackerFault(_VERDICTS[verdict], leg_index, joint_index, misfit, self.settings.fault_tolerance,
                            cycle, redundancy, leg_name, joint_name)

    # ---- a recorded log ------------------------------------------------------------------

    def run(self, joints_log, sensor_ok_log=None, stance_log=None, feet_log=None) -> TrackerRun:
        """``step`` over a log of T readings in one C loop: ``joints_log`` (T, n_legs, 3),
        ``sensor_ok_log`` (T, n_legs, 3) bool or None; ``stance_log`` (T, n_legs) bool (the
        feet on the ground per cycle; default: the current stance throughout) with
        ``feet_log`` (T, n_legs, 3) world feet (default: kept, and a foot that touches down
        placed where the estimate puts it). Returns a :class:`TrackerRun`; ``fault`` holds
        the last verdict afterwards."""
        try:
            q = np.ascontiguousarray(joints_log, dtype=np.float64)
        except (TypeError, ValueError):
            raise ValueError(f"joints_log must be a (T, {self._n}, 3) array") from None
        if q.ndim != 3 or q.shape[1:] != (self._n, 3) or q.shape[0] < 1:
            raise ValueError(f"joints_log must have shape (T, {self._n}, 3) with T >= 1, got {q.shape}")
        t = q.shape[0]
        ok = None
        if sensor_ok_log is not None:
            raw = np.asarray(sensor_ok_log)
            if raw.shape != q.shape:
                raise ValueError(f"sensor_ok_log must have shape {q.shape}, got {raw.shape}")
            ok = np.ascontiguousarray(raw, dtype=np.intc)
        if stance_log is None:
            stance = np.ascontiguousarray(np.broadcast_to(self._stance_flags, (t, self._n)), dtype=np.intc)
        else:
            stance = np.ascontiguousarray(stance_log, dtype=np.intc)
            if stance.shape != (t, self._n):
                raise ValueError(f"stance_log must have shape ({t}, {self._n}), got {stance.shape}")
            if np.any(stance.sum(axis=1) < 3):
                raise ValueError("stance_log: every cycle needs three or more feet on the ground")
        feet = None
        if feet_log is not None:
            feet = np.ascontiguousarray(feet_log, dtype=np.float64)
            if feet.shape != (t, self._n, 3):
                raise ValueError(f"feet_log must have shape ({t}, {self._n}, 3), got {feet.shape}")
        out = TrackerRun(pose=np.empty((t, 4, 4)), joints=np.empty((t, self._n, 3)),
                         status=np.empty(t, dtype=np.intc), case=np.empty(t, dtype=object),
                         excluded=np.empty((t, self._n, 3), dtype=np.intc),
                         branch_changed=np.empty(t, dtype=np.intc), fault_detected=np.empty(t, dtype=np.intc),
                         fault_verdict=np.empty(t, dtype=np.intc), condition=np.empty(t), residual=np.empty(t),
                         used=np.empty((t, self._n), dtype=np.intc))
        fault_leg = np.empty(t, dtype=np.intc)
        fault_joint = np.empty(t, dtype=np.intc)
        n3 = 3 * self._n

        def c_run(start: int, count: int, feet_ptr) -> None:
            lib.parloco_tracker_run(
                self._state, count, double_ptr(q) + n3 * start,
                ffi.NULL if ok is None else int_ptr(ok) + n3 * start, int_ptr(stance) + self._n * start, feet_ptr,
                double_ptr(out.pose) + 16 * start, double_ptr(out.joints) + n3 * start,
                int_ptr(out.status) + start, int_ptr(out.used) + self._n * start,
                int_ptr(out.excluded) + n3 * start, int_ptr(out.branch_changed) + start,
                int_ptr(out.fault_detected) + start, int_ptr(out.fault_verdict) + start, int_ptr(fault_leg) + start,
                int_ptr(fault_joint) + start, double_ptr(out.condition) + start, double_ptr(out.residual) + start)

        start = 0
        if feet is not None:
            c_run(0, t, double_ptr(feet))
            start = t
        while start < t and self._pending_feet and not self._state.initialized:
            c_run(start, 1, double_ptr(self._feet))  # the first stance's feet until a first estimate
            start += 1
        if start < t:
            c_run(start, t - start, ffi.NULL)
        self._pending_feet = not self._state.initialized
        self._stance_flags = np.ascontiguousarray(stance[-1])
        cases: dict = {}
        for k in range(t):
            key = (stance[k].tobytes(), out.used[k].tobytes())
            if key not in cases:
                on_ground = set(int(leg) for leg in np.flatnonzero(stance[k]))
                legs = [leg for leg in self._stance_order if leg in on_ground]
                legs += sorted(on_ground - set(legs))
                cases[key] = "-".join(str(int(out.used[k, leg])) for leg in legs)
            out.case[k] = cases[key]
        for k in np.flatnonzero((out.fault_verdict >= 1) & (out.fault_verdict <= 3)):
            self.fault = self._fault(int(out.fault_verdict[k]), int(fault_leg[k]), int(fault_joint[k]),
                                     float("nan"), -1, self.cycle + int(k))
        order = tuple(int(k) for k in np.flatnonzero(stance[-1]))
        if set(order) != set(self._stance_order):
            self._stance_order = order
        self.cycle += t
        return TrackerRun(out.pose, out.joints, out.status, out.case, out.excluded.astype(bool),
                          out.branch_changed.astype(bool), out.fault_detected.astype(bool), out.fault_verdict,
                          out.condition, out.residual, out.used)


def _strider_robot(geometry):
    """STriDER's legs as a Robot (robots/strider.toml's DH chain with this geometry's numbers):
    the one the strider module's Jacobians and fault detection use, built once per geometry."""
    from ._strider_robot import strider_robot

    return strider_robot(geometry)


def strider_nominal_joints(geometry, feet) -> Optional[np.ndarray]:
    """STriDER's nominal stance on these feet: the body level, centred above the feet at
    0.6 (L3 + L4) of the mean leg, each leg on the default branches (knee down, rotator normal)
    of strider.inverse_displacement; None when that pose is out of reach."""
    from . import strider

    table = geometry.per_leg()
    pose = np.eye(4)
    pose[:3, 3] = feet.mean(axis=0)
    pose[2, 3] += 0.6 * float(np.mean(table[:, 3] + table[:, 4]))
    try:
        return np.asarray(strider.inverse_displacement(pose, feet, geometry), dtype=np.float64)
    except ValueError:
        return None


class StriderTracker(Tracker):
    """STriDER's tracker (``parloco_gen.strider.Tracker``): the feet fixed on the ground, as
    ``base_sides`` (|P1P2|, |P2P3|, |P3P1|) [m] (poses then in the frame of Eqs. 2.9-2.11) or
    ``feet`` (3, 3) world positions (poses in the world frame); ``initial_pose`` (4, 4) picks
    the starting assembly mode. Default start: among the stable solutions of the first
    reading (body above the feet, inside their triangle), the one nearest the nominal stance
    (:func:`strider_nominal_joints`: the body level above the feet's centroid at 0.6 (L3 + L4),
    knees down). ``step(joints (3, 3), sensor_ok=None)``, ``run(joints_log (T, 3, 3), ...)``;
    fault verdicts name leg 1-3 and joint 2-4 as theta_{joint,leg}. ``settings``: a
    :class:`TrackerSettings` (default: the C defaults)."""

    def __init__(self, geometry=None, base_sides=None, feet=None, initial_pose=None,
                 settings: Optional[TrackerSettings] = None):
        from . import strider

        if geometry is None:
            geometry = strider.Geometry()
        elif not isinstance(geometry, strider.Geometry):
            raise ValueError(f"geometry must be a parloco_gen.strider.Geometry, got {type(geometry).__name__}")
        if (base_sides is None) == (feet is None):
            raise ValueError("give the feet on the ground as base_sides or as feet (world positions), one of them")
        if base_sides is not None:
            from ._stance_fk import _distances
            world = feet_from_distances(_distances(base_sides))
        else:
            world = np.asarray(feet, dtype=np.float64)
            if world.shape != (3, 3) or not np.all(np.isfinite(world)):
                raise ValueError(f"feet must be a finite (3, 3) array (row i = P_i), got shape {world.shape}")
        self.geometry = geometry
        nominal = strider_nominal_joints(geometry, world) if initial_pose is None else None
        super().__init__(_strider_robot(geometry), (0, 1, 2), feet=world, initial_pose=initial_pose,
                         nominal_joints=nominal, settings=settings, convention="strider",
                         strider_model=strider._model(geometry))
