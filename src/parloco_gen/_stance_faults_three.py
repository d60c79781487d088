"""Sensor-fault detection on a three-leg stance: the thesis's Sec. 2.4.1 for any robot.

Step 1 compares the distances between the three feet that the nine readings produce (through
the legs' product of exponentials) with the feet's on the ground: a single faulty leg changes
exactly the two distances that meet at its foot. Step 2 re-solves that leg k with one of its
readings at a time kept (the 3-3-1 case of :meth:`parloco_gen.Robot.forward_displacement`,
the foot on the surface its other two joints sweep, against the circle the other two feet
allow) and looks for the readings whose solution sets share a foot: the two good readings
share one, the faulty reading's set does not. A 3-3-1 case whose circle lies on the surface
(a continuum of solutions, status SINGULAR) has no finite set to compare: it shares with
another set when a foot of that set lies on its locus (the leg reaches it with the kept
reading). The pose is then re-estimated with the faulty reading unsensed (3-3-2). With four or more legs, :mod:`parloco_gen._stance_fit` uses the
extra legs' redundancy instead.
"""
from __future__ import annotations

import itertools
import math

import numpy as np

from ._errors import Status
from ._stance_fk import _distances, _world_feet

PAIRS = ((0, 1), (1, 2), (2, 0))  # stance feet (P_i P_j, P_j P_k, P_k P_i)


def _feet_distances(feet, foot_distances) -> np.ndarray:
    """(|P_iP_j|, |P_jP_k|, |P_kP_i|) from the feet or as given, validated as forward_displacement does."""
    if feet is not None and foot_distances is not None:
        raise ValueError("give feet or foot_distances, not both")
    if feet is not None:
        world = _world_feet(feet)
        return np.array([np.linalg.norm(world[i] - world[j]) for i, j in PAIRS])
    if foot_distances is None:
        raise ValueError("feet or foot_distances (|P_iP_j|, |P_jP_k|, |P_kP_i|) is required")
    return _distances(foot_distances)


def detect_three_leg_faults(robot, joints, legs, feet, foot_distances, tol, report_type, estimate_pose=True):
    """The report (``report_type``: parloco_gen._stance_fit.StanceFaultReport) for a 3-leg stance.
    ``estimate_pose=False``: the verdict and its evidence only, without the FK solve that
    re-estimates the pose ("ok": 3-3-3, "sensor": 3-3-2); ``.pose`` and ``.residual`` stay NaN."""
    q = robot._joints(joints)
    if q.ndim != 2:
        raise ValueError(f"joints must have shape ({robot.n_legs}, 3) (one stance at a time), got {q.shape}")
    if not np.all(np.isfinite(q[list(legs)])):
        raise ValueError("joints of the stance legs contain NaN or inf")
    sides = _feet_distances(feet, foot_distances)
    where = {"feet": feet} if feet is not None else {"foot_distances": sides}
    body = robot.feet_from_joints(q)[list(legs)]
    errors = np.linalg.norm(body - body[[1, 2, 0]], axis=1) - sides  # the PAIRS' distances
    side_errors = {(legs[i], legs[j]): error for (i, j), error in zip(PAIRS, errors.tolist())}
    nan_pose = np.full((4, 4), np.nan)
    bad = np.abs(errors) > tol
    if not bad.any():
        pose, residual = nan_pose, float("nan")
        if estimate_pose:
            all_sensed = np.ones((robot.n_legs, 3), dtype=bool)
            fit = robot.forward_displacement(q, all_sensed, legs, tolerance=tol, **where)
            best = min(fit.solutions, key=lambda s: s.residual)
            pose, residual = best.pose, best.residual
        return report_type("ok", None, None, tol, pose, residual, side_errors=side_errors,
                           evidence="Step 1: the three foot distances match")
    if bad.sum() != 2:
        return report_type("multiple_legs", None, None, tol, nan_pose, float("nan"), side_errors=side_errors,
                           evidence=f"Step 1: {int(bad.sum())} foot distance(s) off; a single faulty leg "
                                    "changes exactly the two that meet at its foot")
    good = int(np.flatnonzero(~bad)[0])
    m = 3 - PAIRS[good][0] - PAIRS[good][1]  # the suspect's place in the stance
    leg = robot.legs[legs[m]]
    # Step 2: leg k with one reading kept at a time (3-3-1); its foot (base frame) per solution
    foot_sets, refits, continua = {}, {}, []
    for keep in range(3):
        sensed = np.ones((robot.n_legs, 3), dtype=bool)
        sensed[legs[m]] = False
        sensed[legs[m], keep] = True
        result = robot.forward_displacement(q, sensed, legs, tolerance=tol, **where)
        if result.status == Status.SINGULAR:
            continua.append(keep)
        consistent = [s.joints for s in result.solutions if s.residual <= tol]
        foot_sets[keep] = _leg_feet(robot, q, legs, m, consistent)
        refits[keep] = (len(consistent), str(result.status.name))
    distances = {(a, b): _closest(foot_sets[a], foot_sets[b]) for a, b in itertools.combinations(range(3), 2)}
    # A foot error of tol [m] is at least an angle error of tol / reach at a joint whose axis lies
    # within `reach` of the foot (the leg's length bounds that distance).
    angle_tol = tol / _leg_length(leg.description)

    def shares(a: int, b: int) -> bool:
        """Sets a and b share a foot to tol [m]. A continuum has no finite set to compare: then a
        foot of the other set must lie on its locus. Comparing feet, not readings on loci, matters
        otherwise: a foot of the faulty set lies within rounding of the locus of a good reading
        whenever the fault moves it along that locus."""
        if a not in continua and b not in continua:
            return distances[a, b] <= tol
        return (any(_on_locus(robot, leg.index, p, b, q[leg.index, b], angle_tol) for p in foot_sets[a])
                or any(_on_locus(robot, leg.index, p, a, q[leg.index, a], angle_tol) for p in foot_sets[b]))

    common = [pair for pair in distances if shares(*pair)]
    report = report_type("leg", leg.index, None, tol, nan_pose, float("nan"), leg_name=leg.name,
                         side_errors=side_errors, joint_refits={j: refits[j] for j in range(3)},
                         foot_sets=foot_sets, pair_distances=distances, common=common)
    if len(common) != 1:
        (a, b), closest = min(distances.items(), key=lambda item: item[1])
        if not common:
            why = ("no two of its 3-3-1 solution sets share a foot, so two or more of its readings are off "
                   f"(closest: keeping joints {a} and {b}, {closest:.2g} m apart)")
        elif continua:
            why = (f"ambiguous: keeping joint(s) {continua} gives a continuum of solutions (the circle lies "
                   "on its locus, a singular configuration), consistent with either of the others")
        else:
            why = f"ambiguous, {len(common)} pairs of readings agree {common}"
        report.evidence = f"Step 1: the distances at leg {leg.index}'s foot are off; Step 2: {why}"
        return report
    joint = ({0, 1, 2} - set(common[0])).pop()
    a, b = common[0]
    report.status, report.joint, report.joint_name = "sensor", joint, leg.joint_names[joint]
    if estimate_pose:
        _reestimate_without(robot, q, legs, m, joint, foot_sets[a], foot_sets[b], tol, where, report)
    report.evidence = (f"Step 1: the distances at leg {leg.index}'s foot are off; Step 2: the 3-3-1 "
                       f"solutions keeping joints {a} and {b} share a foot, the one keeping joint {joint} "
                       "does not" + ("; the pose is re-estimated with that reading unsensed (3-3-2)"
                                     if estimate_pose else ""))
    return report


def _reestimate_without(robot, q, legs, m, joint, set_a, set_b, tol, where, report) -> None:
    """The pose and joints of ``report`` from the 3-3-2 case without the faulty reading (joint
    of the m-th stance leg): the solution whose foot is nearest the two good sets' shared one."""
    sensed = np.ones((robot.n_legs, 3), dtype=bool)
    sensed[legs[m], joint] = False  # 3-3-2 without the faulty reading
    result = robot.forward_displacement(q, sensed, legs, tolerance=tol, **where)
    shared = min(((x, y) for x in set_a for y in set_b), key=lambda p: np.linalg.norm(p[0] - p[1]))
    target = 0.5 * (shared[0] + shared[1])

    def foot_of(solution):
        full = q.copy()
        full[list(legs)] = solution.joints
        return robot.feet_from_joints(full)[legs[m]]

    if result.solutions:  # else (not seen): the verdict stands, the pose stays NaN
        best = min(result.solutions, key=lambda s: np.linalg.norm(foot_of(s) - target))
        joints_fixed = q.copy()
        joints_fixed[list(legs)] = best.joints
        report.pose, report.residual, report.joints = best.pose, best.residual, joints_fixed


def _leg_feet(robot, q: np.ndarray, legs, m: int, stance_joints: list) -> np.ndarray:
    """(n, 3): the m-th stance leg's foot [m, base frame] for each (3, 3) of ``stance_joints``
    (the stance legs' angles of one solution), the other legs' readings as in ``q``."""
    if not stance_joints:
        return np.zeros((0, 3))
    full = np.repeat(q[None], len(stance_joints), axis=0)
    full[:, list(legs)] = np.asarray(stance_joints)
    feet, _ = robot.feet_from_joints(full)  # one C loop; finite solutions' angles: status OK
    return np.ascontiguousarray(feet[:, legs[m]])


def _closest(a: np.ndarray, b: np.ndarray) -> float:
    """The distance [m] of the closest points of sets a (n, 3) and b (k, 3); inf if one is empty."""
    if not len(a) or not len(b):
        return float("inf")
    others = b.tolist()  # a few points each: Python floats beat numpy's broadcasting here
    return min(math.dist(x, y) for x in a.tolist() for y in others)


def _leg_length(leg_description) -> float:
    """|q_2 - q_1| + |q_3 - q_2| + |foot - q_3| at zero angles [m] (the joint points of the
    description): bounds the foot's distance to each of the leg's axes."""
    points = [*np.asarray(leg_description.points, dtype=float).tolist(),
              np.asarray(leg_description.foot, dtype=float).tolist()]
    return sum(math.dist(points[k], points[k + 1]) for k in range(3))


def _on_locus(robot, leg: int, point: np.ndarray, joint: int, reading: float, angle_tol: float) -> bool:
    """Whether the leg reaches ``point`` (base frame) with ``joint`` at ``reading`` to ``angle_tol``
    [rad] on one of its inverse-kinematics branches."""
    return any(abs((branch.joints[joint] - reading + np.pi) % (2 * np.pi) - np.pi) <= angle_tol
               for branch in robot.leg_inverse_kinematics(leg, point))
