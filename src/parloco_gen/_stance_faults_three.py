"""Sensor-fault detection on a three-leg stance: the thesis's Sec. 2.4.1 for any robot.

Step 1 compares the distances between the three feet that the nine readings produce (through
the legs' product of exponentials) with the feet's on the ground: a single faulty leg changes
exactly the two distances that meet at its foot. Step 2 re-solves that leg k with one of its
readings at a time kept (the 3-3-1 case of :meth:`parloco_gen.Robot.forward_displacement`,
the foot on the surface its other two joints sweep, against the circle the other two feet
allow) and looks for the readings whose solution sets share a foot: the two good readings
share one, the faulty reading's set does not. The pose is then re-estimated with the faulty
reading unsensed (3-3-2). With four or more legs, :mod:`parloco_gen._stance_fit` uses the
extra legs' redundancy instead.
"""
from __future__ import annotations

import itertools

import numpy as np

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


def detect_three_leg_faults(robot, joints, legs, feet, foot_distances, tol, report_type):
    """The report (``report_type``: parloco_gen._stance_fit.StanceFaultReport) for a 3-leg stance."""
    q = robot._joints(joints)
    if q.ndim != 2:
        raise ValueError(f"joints must have shape ({robot.n_legs}, 3) (one stance at a time), got {q.shape}")
    if not np.all(np.isfinite(q[list(legs)])):
        raise ValueError("joints of the stance legs contain NaN or inf")
    sides = _feet_distances(feet, foot_distances)
    where = {"feet": feet} if feet is not None else {"foot_distances": sides}
    body = robot.feet_from_joints(q)[list(legs)]
    errors = np.array([np.linalg.norm(body[i] - body[j]) - sides[n] for n, (i, j) in enumerate(PAIRS)])
    side_errors = {(legs[i], legs[j]): float(errors[n]) for n, (i, j) in enumerate(PAIRS)}
    nan_pose = np.full((4, 4), np.nan)
    bad = np.abs(errors) > tol
    if not bad.any():
        all_sensed = np.ones((robot.n_legs, 3), dtype=bool)
        fit = robot.forward_displacement(q, all_sensed, legs, tolerance=tol, **where)
        best = min(fit.solutions, key=lambda s: s.residual)
        return report_type("ok", None, None, tol, best.pose, best.residual, side_errors=side_errors,
                           evidence="Step 1: the three foot distances match")
    if bad.sum() != 2:
        return report_type("multiple_legs", None, None, tol, nan_pose, float("nan"), side_errors=side_errors,
                           evidence=f"Step 1: {int(bad.sum())} foot distance(s) off; a single faulty leg "
                                    "changes exactly the two that meet at its foot")
    good = int(np.flatnonzero(~bad)[0])
    m = 3 - PAIRS[good][0] - PAIRS[good][1]  # the suspect's place in the stance
    leg = robot.legs[legs[m]]
    # Step 2: leg k with one reading kept at a time (3-3-1); its foot (base frame) per solution
    foot_sets, refits = {}, {}
    for keep in range(3):
        sensed = np.ones((robot.n_legs, 3), dtype=bool)
        sensed[legs[m]] = False
        sensed[legs[m], keep] = True
        result = robot.forward_displacement(q, sensed, legs, tolerance=tol, **where)
        feet_k = []
        for s in result.solutions:
            if s.residual <= tol:
                full = q.copy()
                full[list(legs)] = s.joints
                feet_k.append(robot.feet_from_joints(full)[legs[m]])
        foot_sets[keep] = np.array(feet_k).reshape(-1, 3)
        refits[keep] = (len(feet_k), str(result.status.name))
    distances = {(a, b): min((float(np.linalg.norm(x - y)) for x in foot_sets[a] for y in foot_sets[b]),
                             default=float("inf"))
                 for a, b in itertools.combinations(range(3), 2)}
    common = [pair for pair, d in distances.items() if d <= tol]
    report = report_type("leg", leg.index, None, tol, nan_pose, float("nan"), leg_name=leg.name,
                         side_errors=side_errors, joint_refits={j: refits[j] for j in range(3)})
    if len(common) != 1:
        (a, b), closest = min(distances.items(), key=lambda item: item[1])
        report.evidence = (f"Step 1: the distances at leg {leg.index}'s foot are off; Step 2: "
                           + ("no two of its 3-3-1 solution sets share a foot, so two or more of its "
                              f"readings are off (closest: keeping joints {a} and {b}, {closest:.2g} m)"
                              if not common else f"ambiguous, {len(common)} pairs of readings agree {common}"))
        return report
    joint = ({0, 1, 2} - set(common[0])).pop()
    sensed = np.ones((robot.n_legs, 3), dtype=bool)
    sensed[legs[m], joint] = False  # 3-3-2 without the faulty reading
    result = robot.forward_displacement(q, sensed, legs, tolerance=tol, **where)
    a, b = common[0]
    shared = min(((x, y) for x in foot_sets[a] for y in foot_sets[b]), key=lambda p: np.linalg.norm(p[0] - p[1]))
    target = 0.5 * (shared[0] + shared[1])

    def foot_of(solution):
        full = q.copy()
        full[list(legs)] = solution.joints
        return robot.feet_from_joints(full)[legs[m]]

    best = min(result.solutions, key=lambda s: np.linalg.norm(foot_of(s) - target))
    joints_fixed = q.copy()
    joints_fixed[list(legs)] = best.joints
    report.status, report.joint, report.joint_name = "sensor", joint, leg.joint_names[joint]
    report.pose, report.residual, report.joints = best.pose, best.residual, joints_fixed
    report.evidence = (f"Step 1: the distances at leg {leg.index}'s foot are off; Step 2: the 3-3-1 "
                       f"solutions keeping joints {a} and {b} share a foot, the one keeping joint {joint} "
                       "does not; the pose is re-estimated with that reading unsensed (3-3-2)")
    return report
