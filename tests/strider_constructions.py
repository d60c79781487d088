"""Constructed STriDER configurations for the singularity tests (thesis Figs. 5.18-5.23).

Every construction works in the body frame (pose = identity) and solves each leg's joints
with the compiled inverse displacement, choosing the branch whose knee is where the
construction put it. Nothing here decides a classification: the tests compare the report
of ``strider.singularity`` with the geometry built here.
"""
from __future__ import annotations

import itertools
import math

import numpy as np

from parloco_gen import strider
from parloco_gen._arrays import double_ptr
from parloco_gen._core import lib

IDENTITY = np.eye(4)
FLEXURE_AND_KNEE = [(leg, joint) for leg in (1, 2, 3) for joint in (3, 4)]
ALL_JOINTS = [(leg, joint) for leg in (1, 2, 3) for joint in (2, 3, 4)]


def unit(v):
    v = np.asarray(v, dtype=float)
    return v / np.linalg.norm(v)


def frames(joints, geometry=None):
    return strider.leg_frames(joints, geometry)


def rotator_axis(leg, geometry=None):
    """(point, direction) of the rotator axis z_1 of leg (1-3): constant in the body frame."""
    f = frames(np.zeros((3, 3)), geometry)[leg - 1, 1]
    return f[:3, 3], f[:3, 2]


def hip(leg, geometry=None):
    """r_2i, where the rotator and flexure axes meet (constant in the body frame)."""
    return frames(np.zeros((3, 3)), geometry)[leg - 1, 2][:3, 3]


def leg_ik(leg, foot, geometry=None, knee_point=None, prefer=None):
    """Joint row (theta2, theta3, theta4) putting leg's foot at ``foot`` (body frame).

    With ``knee_point`` the branch whose knee is there is chosen (and must exist); otherwise
    ``prefer`` = (knee, rotator) signs, default knee down / rotator normal.
    """
    geometry = geometry or strider.Geometry()
    model = geometry._model_ptr
    foot = np.ascontiguousarray(foot, dtype=float)
    best, best_error = None, math.inf
    for knee in (-1, 1):
        for rotator in (1, -1):
            out = np.empty(3)
            status = lib.parloco_strider_leg_inverse_displacement(
                model, leg - 1, double_ptr(IDENTITY), double_ptr(foot), knee, rotator,
                double_ptr(out))
            assert status in (0, 2), f"leg {leg}: foot {foot} unreachable (status {status})"
            if knee_point is None:
                if (knee, rotator) == (prefer or (-1, 1)):
                    return out
                continue
            q = np.zeros((3, 3))
            q[leg - 1] = out
            error = np.linalg.norm(frames(q, geometry)[leg - 1, 3][:3, 3] - knee_point)
            if error < best_error:
                best, best_error = out, error
    assert best_error < 1e-9, f"leg {leg}: no branch has its knee at {knee_point}"
    return best


def planar_leg_through(leg, knee_angle, target, toward, geometry=None):
    """Leg lying in the body plane z_B = 0 whose shank line passes ``target``.

    The knee sits at hip + L3 (cos a, sin a, 0); the foot is L4 from the knee on the line
    knee -> target, on the target's side when ``toward`` else on the other side.
    """
    geometry = geometry or strider.Geometry()
    l3, l4 = geometry.per_leg()[leg - 1, 3:5]
    knee = hip(leg, geometry) + l3 * np.array([math.cos(knee_angle), math.sin(knee_angle), 0.0])
    direction = unit(target - knee)
    foot = knee + (l4 if toward else -l4) * direction
    return leg_ik(leg, foot, geometry, knee_point=knee), foot, knee


def planar_leg(leg, knee_angle, shank_angle, geometry=None):
    """Leg lying in the body plane with its thigh and shank at the given angles about z_B."""
    geometry = geometry or strider.Geometry()
    l3, l4 = geometry.per_leg()[leg - 1, 3:5]
    knee = hip(leg, geometry) + l3 * np.array([math.cos(knee_angle), math.sin(knee_angle), 0.0])
    foot = knee + l4 * np.array([math.cos(shank_angle), math.sin(shank_angle), 0.0])
    return leg_ik(leg, foot, geometry, knee_point=knee), foot, knee


def leg_in_plane(leg, normal, reach=1.2, angle=-1.9, geometry=None):
    """Leg whose leg plane contains its rotator axis and has the given normal (which must be
    perpendicular to the rotator axis); the foot at ``reach`` from the hip, ``angle`` from the
    rotator direction within the plane."""
    geometry = geometry or strider.Geometry()
    _, axis = rotator_axis(leg, geometry)
    normal = unit(normal)
    assert abs(normal @ axis) < 1e-12
    in_plane = np.cross(normal, axis)
    foot = hip(leg, geometry) + reach * (math.cos(angle) * axis + math.sin(angle) * in_plane)
    return leg_ik(leg, foot, geometry), foot


def plane_normal_containing(leg, direction, geometry=None):
    """Normal of the plane that contains leg's rotator axis and ``direction``."""
    _, axis = rotator_axis(leg, geometry)
    return unit(np.cross(axis, direction))


# ---- the configurations -------------------------------------------------------------------

GENERIC_LEG_3 = np.array([0.2, 0.6, -0.8])


def case_1():
    """Fig. 5.19: legs 1 and 2 in the body plane, their shank lines both on the base side
    P1P2 (flexure and knee actuated); leg 3 generic."""
    g = strider.Geometry()
    l3 = g.per_leg()[0, 3]
    knee_1 = hip(1) + l3 * np.array([math.cos(1.2), math.sin(1.2), 0.0])
    knee_2 = hip(2) + l3 * np.array([math.cos(2.9), math.sin(2.9), 0.0])
    side = unit(knee_2 - knee_1)
    foot_1, foot_2 = knee_1 - 1.3 * side, knee_2 + 1.3 * side
    joints = np.array([leg_ik(1, foot_1, knee_point=knee_1), leg_ik(2, foot_2, knee_point=knee_2),
                       GENERIC_LEG_3])
    return joints


def case_2b():
    """Fig. 5.20: legs 1 and 2 in the body plane, leg 1's shank line through P2."""
    row_2, foot_2, _ = planar_leg(2, 2.4, 1.6)
    row_1, _, _ = planar_leg_through(1, -0.9, foot_2, toward=False)
    return np.array([row_1, row_2, GENERIC_LEG_3])


def case_3d_body_plane():
    """Fig. 5.21: legs 1 and 2 in the body plane (four coplanar lines), leg 3 generic."""
    row_1, _, _ = planar_leg(1, -0.7, -1.8)
    row_2, _, _ = planar_leg(2, 2.4, 1.6)
    return np.array([row_1, row_2, GENERIC_LEG_3])


def case_3d_base_plane(tilt=0.5):
    """Fig. 5.12 (Case 3d-1): four reciprocal screws in the base plane P1P2P3.

    The base plane contains the body x axis (leg 1's rotator axis), tilted by ``tilt`` about
    it; leg 1's leg plane is that plane (flexure and knee lines in it); legs 2 and 3 stand in
    planes perpendicular to it with their feet in it, so their rotator reciprocal screws (along
    the leg-plane normals) lie in it. Actuation: (1, 3), (1, 4), (2, 2), (2, 3), (3, 2), (3, 4).
    """
    base_normal = np.array([0.0, -math.sin(tilt), math.cos(tilt)])
    row_1, foot_1 = leg_in_plane(1, base_normal, reach=1.2, angle=-1.9)
    rows, feet = [row_1], [foot_1]
    for leg in (2, 3):
        _, axis = rotator_axis(leg)
        leg_normal = unit(np.cross(axis, base_normal))  # leg plane contains the base normal
        trace = unit(np.cross(base_normal, leg_normal))  # the leg plane meets the base here
        trace = trace if trace[2] < 0 else -trace
        # foot on the trace (a line through the body origin) at 1.2 m from the hip
        h = hip(leg)
        b = trace @ h
        s = b + math.sqrt(b * b - h @ h + 1.2**2)
        foot = s * trace
        rows.append(leg_ik(leg, foot))
        feet.append(foot)
    active = [(1, 3), (1, 4), (2, 2), (2, 3), (3, 2), (3, 4)]
    return np.array(rows), active, base_normal, np.array(feet)


def case_4d():
    """Fig. 5.22: 3-2-1 actuation, leg 2's wrench plane (its leg plane) contains P1."""
    row_1 = np.array([0.15, 0.7, -0.9])
    q = np.array([row_1, np.zeros(3), np.zeros(3)])
    foot_1 = frames(q)[0, 4][:3, 3]
    point, axis = rotator_axis(2)
    normal = unit(np.cross(axis, foot_1 - point))
    row_2, _ = leg_in_plane(2, normal, reach=1.25, angle=-1.8)
    joints = np.array([row_1, row_2, GENERIC_LEG_3])
    active = [(1, 2), (1, 3), (1, 4), (2, 3), (2, 4), (3, 4)]
    return joints, active


def case_5b(direction=(0.0, 0.0, 1.0), geometry=None):
    """Fig. 5.23: the three leg planes share a line along ``direction`` through the point where
    the rotator axes meet (the body origin for the prototype); flexure and knee actuated."""
    rows = []
    for leg, angle in zip((1, 2, 3), (-1.9, -2.0, -1.7)):
        normal = plane_normal_containing(leg, direction, geometry)
        rows.append(leg_in_plane(leg, normal, reach=1.2 + 0.05 * leg, angle=angle,
                                 geometry=geometry)[0])
    return np.array(rows)


def concurrent_rotator_geometry(centre=(0.03, 0.02, 0.0)):
    """A geometry whose three rotator axes meet at ``centre`` != body origin (per-leg theta1),
    so that a Case 5b common line through it misses the origin (the sign erratum matters)."""
    prototype = strider.Geometry()
    centre = np.asarray(centre, dtype=float)
    theta1 = []
    for leg in range(3):
        psi = prototype.leg_angles[leg]
        abductor = prototype.L0 * np.array([math.cos(psi), math.sin(psi), 0.0])
        d = abductor - centre
        theta1.append(math.atan2(d[1], d[0]) - psi)
    return strider.Geometry(theta1=tuple(theta1))


def straight_knees(theta3=0.45):
    """Fig. 5.18: all knees straight (theta4 = 0), symmetric stance."""
    return np.array([[0.0, theta3, 0.0]] * 3)


def collinear_feet():
    """All three feet on one line: every reciprocal screw meets it, even under 3-3-3."""
    line_point, line_direction = np.array([0.0, 0.05, -1.2]), unit([1.0, 0.1, 0.0])
    feet = [line_point + t * line_direction for t in (0.65, -0.3, 0.1)]
    return np.array([leg_ik(leg, foot) for leg, foot in zip((1, 2, 3), feet)]), line_point, \
        line_direction


def leg_shank_through(leg, target, knee_angle=-1.0, toward=False, geometry=None):
    """Leg whose shank line passes ``target`` (body frame): its leg plane is the plane of its
    rotator axis and the target, the knee on the thigh circle at ``knee_angle`` in it."""
    geometry = geometry or strider.Geometry()
    l3, l4 = geometry.per_leg()[leg - 1, 3:5]
    point, axis = rotator_axis(leg, geometry)
    normal = unit(np.cross(axis, target - point))
    knee = hip(leg, geometry) + l3 * (math.cos(knee_angle) * axis
                                      + math.sin(knee_angle) * np.cross(normal, axis))
    direction = unit(target - knee)
    foot = knee + (l4 if toward else -l4) * direction
    return leg_ik(leg, foot, geometry, knee_point=knee), foot


def case_3c():
    """Fig. 5.11: the shank lines of legs 2 and 3 pass P1, so four lines meet at P1."""
    row_1 = np.array([0.1, 0.7, -0.9])
    foot_1 = frames(np.array([row_1, np.zeros(3), np.zeros(3)]))[0, 4][:3, 3]
    row_2, _ = leg_shank_through(2, foot_1, knee_angle=-1.0)
    row_3, _ = leg_shank_through(3, foot_1, knee_angle=-1.1)
    return np.array([row_1, row_2, row_3])


def case_3b(t=0.7):
    """Fig. 5.10: P2 in the wrench plane of leg 1 and P1 in that of leg 2 (flexure and knee):
    with the prototype both leg planes hold the body origin, so P2 = t P1."""
    row_1 = np.array([0.1, 0.7, -0.9])
    foot_1 = frames(np.array([row_1, np.zeros(3), np.zeros(3)]))[0, 4][:3, 3]
    return np.array([row_1, leg_ik(2, t * foot_1), GENERIC_LEG_3])


def sensing_masks() -> list:
    """Every sensing mask of Sec. 2.3 (at least six of the nine joints sensed, one or more per
    leg), as (3, 3) bool arrays in a fixed order: the 127 cases and their unsensed choices."""
    subsets = [s for n in (1, 2, 3) for s in itertools.combinations(range(3), n)]
    masks = []
    for choice in itertools.product(subsets, repeat=3):
        if sum(len(c) for c in choice) >= 6:
            mask = np.zeros((3, 3), dtype=bool)
            for leg, joints in enumerate(choice):
                mask[leg, list(joints)] = True
            masks.append(mask)
    return masks


def random_configuration(rng):
    """A random STriDER geometry and a feasible-looking stance (joints (3, 3), knee down)."""
    geometry = strider.Geometry(L0=rng.uniform(0.05, 0.2), L2=rng.uniform(0.05, 0.2),
                                L3=rng.uniform(0.4, 0.8), L4=rng.uniform(0.9, 1.5),
                                theta1=tuple(rng.uniform(-0.3, 0.3, 3)))
    joints = np.column_stack([rng.uniform(-0.6, 0.6, 3), rng.uniform(0.3, 1.2, 3),
                              -rng.uniform(0.4, 1.6, 3)])
    return geometry, joints
