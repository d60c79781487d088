"""Four or more legs in stance: the body pose by least squares, and which sensor is wrong.

With every joint of the stance legs sensed, each leg puts its foot at b_i in the base frame
(its product of exponentials) and the feet are known in the world (where they touched down),
w_i. :func:`least_squares_pose` returns the base pose o_T_b minimising
sum_i |o_T_b b_i - w_i|^2 in closed form (Horn's absolute orientation, generated/
parloco_stance_fit.c). :func:`detect_sensor_faults` generalises the thesis's Sec. 2.4 with the
redundancy of the extra legs: a leg whose readings disagree with the others is the one whose
removal makes the fit exact, and its faulty joint the one whose re-solve (the foot on the
circle that joint sweeps) brings the leg back onto the others' pose.

Numbering: legs are 0-based indices of ``robot.legs`` (as ``stance``), joints 0-based indices
into ``leg.joint_names`` (base to foot); angles in radians, lengths in metres.
"""
from __future__ import annotations

import itertools
import threading
from dataclasses import dataclass, field

import numpy as np

from ._arrays import _DOUBLES, double_ptr, int_ptr
from ._core import ffi, lib
from ._errors import Status

MAX_LEGS = lib.PARLOCO_STANCE_MAX_LEGS
_OK = int(Status.OK)
FOUR_LEG_DISTANCES_MESSAGE = ("fault detection for four or more stance legs needs their feet's world "
                              "positions (feet); foot_distances is for three-leg stances")
# Alternations of (re-solve the faulty joint against the pose, re-fit the pose) at most; with
# exact readings the first is exact, with noise they approach the joint least-squares optimum.
REFIT_ITERATIONS = 50
REFIT_ANGLE_TOL = 1e-15


@dataclass(frozen=True)
class StancePose:
    """The least-squares body pose of a stance (:meth:`parloco_gen.Robot.least_squares_pose`).

    ``pose``: o_T_b (4, 4), the base's pose in the world frame; ``leg_residuals``:
    |o_T_b foot_i - world_i| [m] per stance leg, in ``stance`` order; ``residual``: the largest
    of them; ``status``: :class:`parloco_gen.Status` (OK for a single call, which raises
    otherwise); ``stance``: the 0-based leg indices. Batched: ``pose`` (N, 4, 4),
    ``leg_residuals`` (N, k), ``residual`` (N,), ``status`` (N,) int (OK, SINGULAR for
    collinear or coincident feet, BAD_INPUT; NaN outputs unless OK).

    A single call's ``pose`` and ``leg_residuals`` are views of its own copy of the C outputs,
    made on first read (:func:`_single_pose`).
    """

    pose: np.ndarray
    leg_residuals: np.ndarray
    residual: float | np.ndarray
    status: int | np.ndarray
    stance: tuple

    def __getattr__(self, name):
        # Reached only for attributes missing from the instance: a single call's array fields.
        if name == "pose" or name == "leg_residuals":
            raw = self.__dict__.get("_raw")  # (the call's copy of the outputs, k)
            if raw is not None:
                out, k = raw
                self.__dict__.update(pose=out[:16].reshape(4, 4), leg_residuals=out[16:16 + k])
                return self.__dict__[name]
        raise AttributeError(f"{type(self).__name__!r} object has no attribute {name!r}")


def _single_pose(out: np.ndarray, k: int, stance: tuple) -> StancePose:
    """A single call's StancePose from the fit's outputs ``out`` (the pose's 16 entries, the
    ``k`` leg residuals, at 16 + k the largest, as parloco_py_stance_least_squares_pose writes
    them): one copy of them, the arrays made on first read (StancePose.__getattr__)."""
    result = _new(StancePose)  # the frozen dataclass's fields, without its __init__'s cost
    _set(result, "__dict__", {"residual": out.item(16 + k), "status": _STATUS_OK, "stance": stance,
                              "_raw": (out.copy(), k)})
    return result


@dataclass(frozen=True)
class LegOutFit:
    """The fit without one leg: ``pose`` (4, 4), ``leg_residuals`` {leg: residual [m]} of the
    legs kept, ``residual`` (their largest), ``status`` (SINGULAR when the rest are collinear)."""

    pose: np.ndarray
    leg_residuals: dict
    residual: float
    status: int


@dataclass
class StanceFaultReport:
    """Which joint readings of a 4-or-more-leg stance disagree (Sec. 2.4 generalised).

    ``status``: "ok" (every leg fits the least-squares pose within ``tolerance``), "sensor"
    (one reading off: ``leg`` and ``joint`` name it), "leg" (the readings of ``leg`` are off
    but no single joint's re-solve explains it: two or more of its joints) or
    "multiple_legs" (no single leg, left out, makes the others agree: faults in more than one
    leg; only the case is detected). ``leg``: 0-based index in ``robot.legs``, ``leg_name``
    its foot; ``joint``: 0-based index in that leg's ``joint_names``, ``joint_name`` the
    description's name. ``pose``: o_T_b re-estimated without the faulty reading ("ok": all
    legs; "sensor": all legs, the faulty joint treated as unsensed and re-solved, its angle in
    ``joints``; "leg": without that leg; "multiple_legs": NaN, nothing trustworthy);
    ``residual``: the largest leg residual of that pose [m].

    Evidence: ``leg_residuals`` {leg: residual} of the fit of all stance legs; ``side_errors``
    {(i, j): |b_i - b_j| - |w_i - w_j|} [m] (Step 1 of Sec. 2.4: the feet's distances from
    the joints against the world's); ``leave_one_out`` {leg: :class:`LegOutFit`};
    ``joint_refits`` {joint: (angle [rad], distance [m])} of the suspect leg: the angle of
    that joint alone that puts its foot nearest where the others' pose puts it, and how far
    the foot still is; ``evidence`` in words. A three-leg stance (Sec. 2.4.1 Step 2) has
    instead ``joint_refits`` {joint: (consistent solutions, status)} of the suspect leg's 3-3-1
    re-solves keeping that joint's reading, ``foot_sets`` {joint: (n, 3) feet of the suspect
    leg over those solutions [m, base frame]}, ``pair_distances`` {(a, b): distance of the
    closest feet of sets a and b [m] (inf when one is empty or a continuum)} and ``common``:
    the pairs whose sets share a foot.
    """

    status: str
    leg: int | None
    joint: int | None
    tolerance: float
    pose: np.ndarray
    residual: float
    leg_name: str | None = None
    joint_name: str | None = None
    joints: np.ndarray | None = None
    leg_residuals: dict = field(default_factory=dict)
    side_errors: dict = field(default_factory=dict)
    leave_one_out: dict = field(default_factory=dict)
    joint_refits: dict = field(default_factory=dict)
    evidence: str = ""
    foot_sets: dict = field(default_factory=dict)
    pair_distances: dict = field(default_factory=dict)
    common: list = field(default_factory=list)


def stance_legs(robot, stance) -> tuple:
    """``stance`` as a tuple of distinct 0-based leg indices (indices or foot names), 3 to
    PARLOCO_STANCE_MAX_LEGS of them."""
    if type(stance) is tuple and 3 <= len(stance) <= MAX_LEGS:  # distinct int indices: the stance itself
        n = len(robot.legs)
        for leg in stance:
            if type(leg) is not int or not 0 <= leg < n:
                break
        else:
            if len(set(stance)) == len(stance):
                return stance
    if isinstance(stance, (str, bytes)) or not hasattr(stance, "__iter__"):
        raise ValueError(f"stance must be a sequence of leg indices or foot names, got {stance!r}")
    legs = tuple(robot.leg(leg).index for leg in stance)
    if len(set(legs)) != len(legs):
        raise ValueError(f"stance {tuple(stance)!r} names a leg more than once")
    if not 3 <= len(legs) <= MAX_LEGS:
        raise ValueError(f"stance must have 3 to {MAX_LEGS} legs (the pose needs three feet not on one "
                         f"line), got {len(legs)}")
    return legs


def _stance_models(robot, legs: tuple) -> np.ndarray:
    return robot._stance_poe(legs)


def _stance_rows(robot, joints: np.ndarray, legs: tuple) -> np.ndarray:
    """The rows of ``legs`` of one (n_legs, 3) reading, contiguous (no copy when the stance is
    every leg in order)."""
    if legs == robot._all_legs:
        return joints
    return np.ascontiguousarray(joints[list(legs)])


def _as_float(value, name) -> np.ndarray:
    try:
        return np.ascontiguousarray(value, dtype=np.float64)
    except (TypeError, ValueError) as exc:
        raise ValueError(f"{name} must be numeric: {exc}") from None


def _stance_feet(feet, k: int, n: int | None) -> np.ndarray:
    """World feet (k, 3), or (n, k, 3) for a batch (one (k, 3) is shared by every item)."""
    if feet is None:
        raise ValueError("feet (the stance feet's world positions, one row per stance leg) is required")
    array = _as_float(feet, "feet")
    if n is None:
        if array.shape != (k, 3):
            raise ValueError(f"feet must have shape ({k}, 3): one world position per stance leg, got {array.shape}")
        if not np.all(np.isfinite(array)):
            raise ValueError("feet contains NaN or inf")
        return array
    if array.shape == (k, 3):
        return np.ascontiguousarray(np.broadcast_to(array, (n, k, 3)))
    if array.shape != (n, k, 3):
        raise ValueError(f"feet must have shape ({k}, 3) or ({n}, {k}, 3) for joints of {n} items, got {array.shape}")
    return array


def _raise_for(status: int, what: str) -> None:
    if status == Status.SINGULAR:
        raise ValueError(f"{what}: the feet are collinear or coincident, so the body's rotation about "
                         "their line is not determined (PARLOCO_SINGULAR)")
    if status == Status.BAD_INPUT:
        raise ValueError(f"{what}: joints or feet out of range (|angle| <= 1e6 rad, |coordinate| <= 1e6 m)")
    if status != Status.OK:
        raise ValueError(f"{what}: {ffi.string(lib.parloco_status_name(status)).decode()}")


# One single call's outputs, per thread (cffi releases the GIL during the call), as
# parloco_py_stance_least_squares_pose writes them: the pose (16), the leg residuals (k), their
# largest; with views of the pose and of the first k residuals and the cffi pointer, made once.
# A call copies what it returns out of it before anything else runs in its thread.
_fit_scratch = threading.local()
_py_fit = lib.parloco_py_stance_least_squares_pose  # (src/parloco_gen/_python_calls.c: rows by leg index)
_new = object.__new__
_set = object.__setattr__
_STATUS_OK = Status.OK
_FLOAT64 = np.dtype(np.float64)
_from_buffer = ffi.from_buffer


def _new_fit_scratch():
    out = np.empty(16 + MAX_LEGS + 1)
    residuals = {k: out[16:16 + k] for k in range(3, MAX_LEGS + 1)}
    _fit_scratch.buffers = (out, out[:16].reshape(4, 4), residuals, ffi.from_buffer(_DOUBLES, out))
    return _fit_scratch.buffers


def _fit_legs(robot, stance: tuple):
    """(the stance legs, a cffi pointer to their models, the legs as a C int array, k, n_legs,
    the shapes (n_legs, 3) and (k, 3) of the joints and feet) of a stance given as a tuple of
    ints, made once per stance (stance_legs checks it the first time)."""
    key = ("least squares legs", stance)
    try:
        return robot._pointers[key]
    except KeyError:
        legs = stance_legs(robot, stance)
        k, n_legs = len(legs), len(robot.legs)
        entry = robot._pointers[key] = (legs, robot._stance_poe_pointer(legs), ffi.new("int[]", list(legs)), k,
                                        n_legs, (n_legs, 3), (k, 3))
        return entry


def least_squares_pose(robot, joints, stance, feet) -> StancePose:
    """See :meth:`parloco_gen.Robot.least_squares_pose`."""
    # One stance reading as C takes it (an int tuple stance, float64 arrays of the exact
    # shapes; the stance rows are read in C), written out inline: each helper call costs about
    # a tenth of the C solve. Anything else, or a reading C refuses, takes the checks below
    # (they name the problem).
    if type(stance) is tuple and type(joints) is np.ndarray and type(feet) is np.ndarray:
        for leg in stance:
            if type(leg) is not int:  # (no float or bool may match an int stance's entry)
                break
        else:
            legs, poe_pointer, legs_pointer, k, n_legs, joints_shape, feet_shape = \
                robot._pointers.get(("least squares legs", stance)) or _fit_legs(robot, stance)
            if joints.shape == joints_shape and feet.shape == feet_shape and joints.dtype is _FLOAT64 \
                    and feet.dtype is _FLOAT64:
                try:
                    joints_pointer, feet_pointer = _from_buffer(_DOUBLES, joints), _from_buffer(_DOUBLES, feet)
                    out, pose, residuals, out_pointer = _fit_scratch.buffers
                except ValueError:  # not C-contiguous
                    joints_pointer = None
                except AttributeError:  # this thread's first call
                    out, pose, residuals, out_pointer = _new_fit_scratch()
                if joints_pointer is not None and \
                        _py_fit(poe_pointer, joints_pointer, n_legs, legs_pointer, k, feet_pointer, out_pointer) == _OK:
                    return _single_pose(out, k, legs)
    legs = stance_legs(robot, stance)
    q = robot._joints(joints)
    if q.ndim not in (2, 3):
        raise ValueError(f"joints must have shape ({robot.n_legs}, 3) or (N, {robot.n_legs}, 3), got {q.shape}")
    single = q.ndim == 2
    q = np.ascontiguousarray(q.reshape(-1, robot.n_legs, 3)[:, legs])
    n, k = q.shape[0], len(legs)
    if single and not np.all(np.isfinite(q)):
        raise ValueError("joints of the stance legs contain NaN or inf")
    world = _stance_feet(feet, k, None if single else n)
    poses = np.empty((n, 4, 4))
    residuals = np.empty((n, k))
    status = np.empty(n, dtype=np.intc)
    lib.parloco_stance_least_squares_pose_batch(n, k, double_ptr(_stance_models(robot, legs)), double_ptr(q),
                                                double_ptr(world), double_ptr(poses), double_ptr(residuals),
                                                int_ptr(status))
    if single:
        _raise_for(int(status[0]), "least_squares_pose")
        return StancePose(poses[0], residuals[0], float(np.max(residuals[0])), Status.OK, legs)
    largest = np.max(residuals, axis=1)  # NaN where the item failed
    return StancePose(poses, residuals, largest, status, legs)


def _fit(robot, legs: tuple, body: dict, world: dict):
    """(pose, residuals {leg: r}, status) of the feet body[leg] (base frame) onto world[leg]."""
    b = np.ascontiguousarray([body[i] for i in legs], dtype=np.float64)
    w = np.ascontiguousarray([world[i] for i in legs], dtype=np.float64)
    pose = np.empty(16)
    residuals = np.empty(len(legs))
    status = lib.parloco_stance_fit_points(len(legs), double_ptr(b), double_ptr(w), double_ptr(pose),
                                           double_ptr(residuals))
    return pose.reshape(4, 4), dict(zip(legs, residuals.tolist())), int(status)


def _refit_joint(leg, angles: np.ndarray, joint: int, target: np.ndarray):
    """(angle, distance, status): joint ``joint`` of ``leg`` alone re-solved so that its foot is
    nearest ``target`` (base frame); the angle is taken within pi of the reading."""
    angle, distance = ffi.new("double *"), ffi.new("double *")
    status = lib.parloco_stance_refit_joint(double_ptr(leg._poe), double_ptr(np.ascontiguousarray(angles)),
                                            joint, double_ptr(np.ascontiguousarray(target)), angle, distance)
    if status != Status.OK:
        return np.nan, np.nan, int(status)
    reading = float(angles[joint])
    return reading + float(np.remainder(angle[0] - reading + np.pi, 2 * np.pi) - np.pi), distance[0], int(status)


def _base_feet(robot, q: np.ndarray, legs: tuple) -> np.ndarray:
    """Feet (n_legs, 3) in the base frame; the rows of legs outside the stance are not read."""
    angles = np.zeros_like(q)
    angles[list(legs)] = q[list(legs)]
    return robot.feet_from_joints(angles)


def _in_base(pose: np.ndarray, point: np.ndarray) -> np.ndarray:
    return pose[:3, :3].T @ (point - pose[:3, 3])


def detect_sensor_faults(robot, joints, stance, feet=None, foot_distances=None, tol=1e-6,
                         estimate_pose: bool = True) -> StanceFaultReport:
    """See :meth:`parloco_gen.Robot.detect_sensor_faults`. ``estimate_pose=False`` (three legs
    only): the verdict and its evidence without the FK solve that re-estimates the pose."""
    legs = stance_legs(robot, stance)
    if not (isinstance(tol, (int, float, np.floating)) and np.isfinite(tol) and tol > 0):
        raise ValueError(f"tol must be a positive length [m], got {tol!r}")
    tol = float(tol)
    if len(legs) == 3:  # Sec. 2.4.1 itself, on the three-leg sensing cases
        from ._stance_faults_three import detect_three_leg_faults
        return detect_three_leg_faults(robot, joints, legs, feet, foot_distances, tol, StanceFaultReport,
                                       estimate_pose)
    if foot_distances is not None:
        raise ValueError(FOUR_LEG_DISTANCES_MESSAGE)
    q = robot._joints(joints)
    if q.ndim != 2:
        raise ValueError(f"joints must have shape ({robot.n_legs}, 3) (one stance at a time), got {q.shape}")
    if not np.all(np.isfinite(q[list(legs)])):
        raise ValueError("joints of the stance legs contain NaN or inf")
    world_rows = _stance_feet(feet, len(legs), None)
    world = {leg: world_rows[n] for n, leg in enumerate(legs)}
    body_rows = _base_feet(robot, q, legs)
    body = {leg: body_rows[leg] for leg in legs}

    pose, residuals, status = _fit(robot, legs, body, world)
    _raise_for(status, "detect_sensor_faults (all stance legs)")
    sides = {(i, j): float(np.linalg.norm(body[i] - body[j]) - np.linalg.norm(world[i] - world[j]))
             for i, j in itertools.combinations(legs, 2)}
    report = StanceFaultReport("ok", None, None, tol, pose, max(residuals.values()), leg_residuals=residuals,
                               side_errors=sides)
    if report.residual <= tol:
        report.evidence = f"every stance leg fits the least-squares pose within {tol:g} m"
        return report

    # leave each leg out: a single faulty leg is the one whose removal makes the rest agree
    for out in legs:
        kept = tuple(leg for leg in legs if leg != out)
        fit_pose, fit_residuals, fit_status = _fit(robot, kept, body, world)
        largest = max(fit_residuals.values()) if fit_status == Status.OK else np.nan
        report.leave_one_out[out] = LegOutFit(fit_pose, fit_residuals, largest, fit_status)
    clean = [leg for leg, fit in report.leave_one_out.items() if fit.status == Status.OK and fit.residual <= tol]
    worst = max(residuals, key=lambda leg: residuals[leg])
    if len(clean) != 1:
        report.status, report.pose, report.residual = "multiple_legs", np.full((4, 4), np.nan), np.nan
        report.evidence = (f"the fit of all legs leaves {report.leg_residuals[worst]:.3g} m at leg {worst}; "
                           + ("no leg, left out, lets the others agree within "
                              f"{tol:g} m: faults in more than one leg" if not clean else
                              f"legs {clean} each, left out, let the others agree: the stance cannot tell "
                              "which leg is faulty"))
        return report
    faulty = clean[0]
    leg = robot.legs[faulty]
    others = report.leave_one_out[faulty]
    target = _in_base(others.pose, world[faulty])
    for joint in range(3):
        angle, distance, _ = _refit_joint(leg, q[faulty], joint, target)
        report.joint_refits[joint] = (angle, distance)
    fixed = [j for j, (_, distance) in report.joint_refits.items() if distance <= tol]
    report.leg, report.leg_name = faulty, leg.name
    evidence = (f"leg {faulty} ({leg.name}) is {np.linalg.norm(others.pose[:3, :3] @ body[faulty] + others.pose[:3, 3] - world[faulty]):.3g} m "
                f"off the pose of the other {len(legs) - 1} legs, which agree within {others.residual:.3g} m")
    if len(fixed) != 1:
        report.status, report.pose, report.residual = "leg", others.pose, others.residual
        report.evidence = evidence + (f"; re-solving one joint alone leaves it "
                                      f"{min(d for _, d in report.joint_refits.values()):.3g} m off: two or "
                                      "more of its readings are wrong" if not fixed else
                                      f"; re-solving any one of joints {fixed} alone brings it back: the "
                                      "faulty reading is not determined")
        return report
    joint = fixed[0]
    report.status, report.joint, report.joint_name = "sensor", joint, leg.joint_names[joint]
    report.pose, report.joints, report.residual = _refit_with_joint_unsensed(robot, legs, q, faulty, joint,
                                                                             report.joint_refits[joint][0], body, world)
    report.evidence = evidence + (f"; re-solving joint {joint} ({leg.joint_names[joint]}) alone brings it within "
                                  f"{report.joint_refits[joint][1]:.3g} m (reading {q[faulty, joint]:.6f} rad, "
                                  f"re-solved {report.joint_refits[joint][0]:.6f} rad)")
    return report


def _refit_with_joint_unsensed(robot, legs, q, faulty, joint, angle, body, world):
    """The pose of every stance leg with joint ``joint`` of leg ``faulty`` unsensed: alternately
    re-fit the pose with that angle and re-solve the angle against the pose (each step lowers
    the sum of squares); (pose, corrected joints (n_legs, 3), largest leg residual)."""
    corrected = q.copy()
    body = dict(body)
    for _ in range(REFIT_ITERATIONS):
        corrected[faulty, joint] = angle
        body[faulty] = _base_feet(robot, corrected, legs)[faulty]
        pose, residuals, status = _fit(robot, legs, body, world)
        _raise_for(status, "detect_sensor_faults (re-fit)")
        new_angle, _, refit_status = _refit_joint(robot.legs[faulty], corrected[faulty], joint,
                                                  _in_base(pose, world[faulty]))
        if refit_status != Status.OK or abs(new_angle - angle) <= REFIT_ANGLE_TOL:
            break
        angle = new_angle
    return pose, corrected, max(residuals.values())
