"""STriDER's inverse displacement comes out of the R-perp-R-par-R leg class (one code path).

derive/robots/strider.py emits no IK derivation of its own: its C kernels are the leg class's
closed forms (derive/legs/rprr.py) on STriDER's canonical model, which is the canonical-frame
code of parloco_gen.leg_structure run in SymPy arithmetic. Three checks, each of which fails
when a second derivation comes back or the mapping of the thesis's branch labels is wrong:

- the canonical model in closed form equals, at random geometries, the numbers the robot
  folders' path computes for a TOML description of STriDER with those dimensions;
- the emitted frame point is the class's (to 30 digits) and the emitted atan2 arguments are
  the class's functions composed here from rprr itself (structural equality, so an
  equivalent hand-written form fails too);
- the compiled strider IK (every knee x rotator branch) equals the general leg IK of
  Robot.from_description on the labelled slot, at random geometries, poses and targets.
"""
from __future__ import annotations

import math
import sys
from pathlib import Path

import mpmath
import numpy as np
import pytest
import sympy as sp

from derive.kinematics.frames import rigid_inverse, symbolic_transform
from derive.legs import rprr
from derive.robots import strider as derivation
from parloco_gen import Robot, strider
from parloco_gen.leg_structure import RPRR

sys.path.insert(0, str(Path(__file__).parent))
from strider_description import strider_robot_from_toml  # noqa: E402

# the thesis's branch labels -> the leg class's slot labels (parloco_leg_rprr_ik)
SLOT_OF_BRANCH = {("up", "normal"): "home/knee+", ("down", "normal"): "home/knee-",
                  ("up", "flipped"): "flipped/knee+", ("down", "flipped"): "flipped/knee-"}
# worst |strider - Robot| seen: 9e-15 rad in 6900 comparisons; both are closed forms of the same
# arguments composed in another order (world -> body -> canonical frame vs base -> canonical)
AGREEMENT = 1e-13


def _random_geometry(rng) -> np.ndarray:
    """(3, 7) per-leg geometry in the ranges of tests/test_strider_vs_sympy.py."""
    return np.array([[rng.uniform(0.0, 0.3), rng.uniform(0.0, 0.1), rng.uniform(0.0, 0.3),
                      rng.uniform(0.2, 1.5), rng.uniform(0.2, 1.5), rng.uniform(-math.pi, math.pi),
                      rng.uniform(-math.pi, math.pi)] for _ in range(3)])


def _robot(tmp_path, rows) -> Robot:
    return strider_robot_from_toml(rows, tmp_path / "strider_random.toml")


def _model_values(row) -> dict:
    """The leg-model symbols' numbers for one geometry row (parloco_strider_model_init)."""
    numbers = sp.lambdify(derivation.LEG_GEOMETRY, list(derivation.LEG_MODEL_DEFINITION))(*row)
    return dict(zip(derivation.LEG_MODEL, numbers))


def test_the_toml_for_the_default_geometry_is_robots_strider_toml(tmp_path):
    """The generator of random descriptions writes what robots/strider.toml describes."""
    shipped = Robot.from_description(Path(__file__).resolve().parents[1] / "robots" / "strider.toml")
    ours = _robot(tmp_path, strider.Geometry().per_leg())
    for a, b in zip(ours.legs, shipped.legs):
        np.testing.assert_allclose(a.classification.poe, b.classification.poe, rtol=0, atol=1e-15)


def test_canonical_model_in_closed_form_is_the_described_legs_model(tmp_path):
    """derivation.canonical_model() (SymPy) against parloco_gen.leg_structure's numbers for a
    description of STriDER with the same dimensions: every RPRR_MODEL entry, 1e-14."""
    closed_form = [sp.lambdify(derivation.LEG_MODEL, derivation.canonical_model()[s]) for s in rprr.RPRR_MODEL]
    rng = np.random.default_rng(12)
    for case in range(20):
        rows = strider.Geometry().per_leg() if case == 0 else _random_geometry(rng)
        robot = _robot(tmp_path, rows)
        for leg, row in zip(robot.legs, rows):
            assert leg.structure == RPRR
            values = _model_values(row)
            expected = np.array([float(f(*values.values())) for f in closed_form])
            assert np.max(np.abs(expected - leg.classification.rprr_model)) <= 1e-14, (
                f"case {case} leg {leg.index}: closed form {expected} vs described "
                f"{leg.classification.rprr_model}")


def _spec(name):
    return next(s for s in derivation.module().functions if s.name == name)


def _leg_class(expr):
    return sp.sympify(expr).xreplace(derivation.canonical_model())


def test_emitted_frame_point_is_the_leg_class_frame_point():
    """strider_leg_frame_point against rprr.leg_frame_point on the body-frame foot with the
    canonical model substituted as it is (no constant folded), and D against rprr.knee_terms'
    c / (2 L1 L2), evaluated with 30 digits at random geometries, poses and feet: 1e-25."""
    spec = _spec("strider_leg_frame_point")
    o_T_b, pose_symbols = symbolic_transform("o_T_b")
    foot = spec.inputs[2].symbols
    assert tuple(spec.inputs[1].symbols) == tuple(pose_symbols)
    b_p_foot = (rigid_inverse(o_T_b) * sp.Matrix([*foot, 1]))[:3, 0]
    x, y, z, reach = (_leg_class(e) for e in rprr.leg_frame_point(b_p_foot))
    c = _leg_class(rprr.knee_terms(x, sp.sqrt(reach))[2])
    reference = (x, y, z, c / (2 * derivation.L3 * derivation.L4), sp.sqrt(reach))
    arguments = [derivation.LEG_MODEL, pose_symbols, foot]
    emitted = sp.lambdify(arguments, list(spec.outputs[0].exprs), modules="mpmath")
    expected = sp.lambdify(arguments, list(reference), modules="mpmath")
    model = sp.lambdify(derivation.LEG_GEOMETRY, list(derivation.LEG_MODEL_DEFINITION), modules="mpmath")
    rng = np.random.default_rng(7)
    with mpmath.workdps(30):
        for case in range(50):
            values = [mpmath.mpf(float(v)) for v in _random_geometry(rng)[0]]
            pose = strider.body_pose(*rng.uniform(-math.pi, math.pi, 3), rng.uniform(-2.0, 2.0, 3))
            point = [[mpmath.mpf(float(v)) for v in group]
                     for group in (pose.ravel(), rng.uniform(-2.0, 2.0, 3))]
            ours, theirs = emitted(model(*values), *point), expected(model(*values), *point)
            for k, (a, b) in enumerate(zip(ours, theirs)):
                assert abs(a - b) <= mpmath.mpf("1e-25") * max(1, abs(b)), (
                    f"case {case} entry {k}: emitted {a} vs leg class {b}")


def test_emitted_atan2_arguments_are_the_leg_class_angle_arguments():
    """strider_leg_ik_atan2_arguments is rprr.angle_arguments, expression for expression, with
    rotator_sign as the first-joint slot (home = normal) and knee_sign as the knee slot."""
    spec = _spec("strider_leg_ik_atan2_arguments")
    x, y, z, d_cos, rho = spec.inputs[1].symbols
    knee_sign, rotator_sign = spec.inputs[2].symbols[0], spec.inputs[3].symbols[0]
    big_z = rotator_sign * rprr.home_side * rho
    dx, dz = x - rprr.ax, big_z - rprr.az
    c = 2 * rprr.L1 * rprr.L2 * d_cos
    root = knee_sign * rprr.s3 * 2 * rprr.L1 * rprr.L2 * sp.sqrt(1 - d_cos**2)
    pairs = rprr.angle_arguments(x, y, z, big_z, dx, dz, c, root)
    assert tuple(spec.outputs[0].exprs) == tuple(_leg_class(p[0]) for p in pairs)
    assert tuple(spec.outputs[1].exprs) == tuple(_leg_class(p[1]) for p in pairs)


def _wrapped(a, b):
    return np.abs((np.asarray(a) - np.asarray(b) + math.pi) % (2 * math.pi) - math.pi)


@pytest.mark.parametrize("seed", range(3))
def test_compiled_strider_ik_is_the_described_robots_leg_ik(tmp_path, seed):
    """parloco_strider_inverse_displacement (every knee x rotator branch) against
    Robot.from_description(...).leg_inverse_kinematics on the slot SLOT_OF_BRANCH names, at
    random geometries, body poses and targets away from the singularities of Eq. 5.1."""
    rng = np.random.default_rng(1200 + seed)
    compared = 0
    for _ in range(10):
        rows = _random_geometry(rng)
        geometry = strider.Geometry(*(rows[:, k] for k in range(6)), leg_angles=rows[:, 6])
        robot = _robot(tmp_path, rows)
        for _ in range(10):
            q = np.column_stack([rng.uniform(-math.pi, math.pi, 3), rng.uniform(-math.pi, math.pi, 3),
                                 rng.choice([-1, 1], 3) * rng.uniform(0.3, 2.8, 3)])
            pose = strider.body_pose(*rng.uniform(-math.pi, math.pi, 3), rng.uniform(-2.0, 2.0, 3))
            feet = strider.feet_from_joints(q, pose, geometry)
            b_feet = (np.linalg.inv(pose) @ np.column_stack([feet, np.ones(3)]).T).T[:, :3]
            frames = strider.leg_frames(q, geometry)  # rotator axis z_1 and its origin, body frame
            for leg in range(3):
                axis, origin = frames[leg, 1, :3, 2], frames[leg, 1, :3, 3]
                offset = b_feet[leg] - origin
                if np.linalg.norm(np.cross(axis, offset)) < 0.05 * (rows[leg, 3] + rows[leg, 4]):
                    continue  # near the rotator axis: theta2 ill-conditioned
                branches = {b.branch: b.joints for b in robot.leg_inverse_kinematics(leg, b_feet[leg])}
                for (knee, rotator), slot in SLOT_OF_BRANCH.items():
                    ours = strider.inverse_displacement(pose, feet, geometry, knee=knee, rotator=rotator)[leg]
                    error = _wrapped(ours, branches[slot]).max()
                    assert error <= AGREEMENT, (f"leg {leg} {knee}/{rotator} vs {slot}: strider {ours}, "
                                                f"Robot {branches[slot]} (error {error:.3g})")
                compared += 1
    assert compared >= 200
