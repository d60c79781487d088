"""Generated C against the SymPy derivation evaluated with 30 significant digits (mpmath).

Every public derived STriDER function, and the inverse displacement assembled from its two
derived stages, at 600 seeded random configurations and geometries, to 1e-12 relative
(normwise per output: |c - exact| <= 1e-12 * max(1, max|exact|)).
"""
import math

import mpmath
import numpy as np
import pytest
import sympy as sp

from derive.robots import strider as derivation
from parloco_gen import strider
from parloco_gen._arrays import double_ptr
from parloco_gen._core import lib

mpmath.mp.dps = 30
CASES = 600
TOLERANCE = 1e-12


def _evaluator(spec):
    """mpmath function of the spec's input arrays returning all outputs, flat."""
    arguments = [a.symbols[0] if a.scalar else a.symbols for a in spec.inputs]
    flat = [e for out in spec.outputs for e in out.exprs]
    function = sp.lambdify(arguments, flat, modules="mpmath")

    def evaluate(*values):
        converted = [mpmath.mpf(v) if np.ndim(v) == 0 else [mpmath.mpf(x) for x in v]
                     for v in values]
        return np.array([float(v) for v in function(*converted)])

    return evaluate


def _spec(name):
    return {s.name: s for s in derivation.module().functions}[name]


def _random_leg_geometry(rng):
    return np.array([rng.uniform(0.0, 0.3), rng.uniform(0.0, 0.1), rng.uniform(0.0, 0.3),
                     rng.uniform(0.2, 1.5), rng.uniform(0.2, 1.5), rng.uniform(-math.pi, math.pi),
                     rng.uniform(-math.pi, math.pi)])


def _random_pose(rng):
    return strider.body_pose(*rng.uniform(-math.pi, math.pi, 3), rng.uniform(-2.0, 2.0, 3))


def _assert_close(computed, exact, what):
    scale = max(1.0, float(np.max(np.abs(exact))))
    error = float(np.max(np.abs(computed - exact)))
    assert error <= TOLERANCE * scale, f"{what}: C {computed} vs SymPy {exact} (error {error:.3g})"


def test_body_pose_and_dh_transform():
    rng = np.random.default_rng(1)
    pose_exact = _evaluator(_spec("parloco_strider_body_pose"))
    dh_exact = _evaluator(_spec("parloco_strider_dh_transform"))
    for case in range(CASES):
        angles, position = rng.uniform(-4, 4, 3), rng.uniform(-3, 3, 3)
        _assert_close(strider.body_pose(*angles, position).ravel(),
                      pose_exact(*angles, position), f"body_pose case {case}")
        theta, d, a, alpha = rng.uniform(-4, 4, 4)
        out = np.empty(16)
        lib.parloco_strider_dh_transform(theta, d, a, alpha, double_ptr(out))
        _assert_close(out, dh_exact(theta, d, a, alpha), f"dh_transform case {case}")


def test_leg_chain_functions():
    rng = np.random.default_rng(2)
    frames_exact = _evaluator(_spec("parloco_strider_leg_frames"))
    body_exact = _evaluator(_spec("parloco_strider_leg_foot_in_body"))
    world_exact = _evaluator(_spec("parloco_strider_leg_foot_in_world"))
    for case in range(CASES):
        geometry, joints = _random_leg_geometry(rng), rng.uniform(-math.pi, math.pi, 3)
        pose = _random_pose(rng)
        frames, foot_b, foot_o = np.empty(80), np.empty(3), np.empty(3)
        lib.parloco_strider_leg_frames(double_ptr(geometry), double_ptr(joints), double_ptr(frames))
        lib.parloco_strider_leg_foot_in_body(double_ptr(geometry), double_ptr(joints), double_ptr(foot_b))
        lib.parloco_strider_leg_foot_in_world(double_ptr(geometry), double_ptr(pose.ravel()),
                                              double_ptr(joints), double_ptr(foot_o))
        _assert_close(frames, frames_exact(geometry, joints), f"leg_frames case {case}")
        _assert_close(foot_b, body_exact(geometry, joints), f"foot_in_body case {case}")
        _assert_close(foot_o, world_exact(geometry, pose.ravel(), joints), f"foot_in_world case {case}")


def _wrapped_difference(a, b):
    return np.abs((np.asarray(a) - np.asarray(b) + math.pi) % (2 * math.pi) - math.pi)


def test_inverse_displacement_stages():
    """C IK (all four branches) against the two derived stages evaluated in mpmath."""
    rng = np.random.default_rng(3)
    hip_exact = _evaluator(_spec("strider_leg_hip_point"))
    angles_exact = _evaluator(_spec("strider_leg_ik_angles"))
    checked = 0
    while checked < CASES:
        geometry = _random_leg_geometry(rng)
        joints = np.array([rng.uniform(-math.pi, math.pi), rng.uniform(-math.pi, math.pi),
                           rng.choice([-1, 1]) * rng.uniform(0.2, 2.9)])
        pose = _random_pose(rng)
        foot = np.empty(3)
        lib.parloco_strider_leg_foot_in_world(double_ptr(geometry), double_ptr(pose.ravel()),
                                              double_ptr(joints), double_ptr(foot))
        x, y, z, d_cos, rho = hip_exact(geometry, pose.ravel(), foot)
        if rho < 1e-3:  # keep away from the rotator-axis singularity (ill-conditioned theta2)
            continue
        for knee in (-1, 1):
            for rotator in (-1, 1):
                exact = angles_exact(geometry, [x, y, z, min(1.0, max(-1.0, d_cos)), rho],
                                     float(knee), float(rotator))
                out = np.empty(3)
                status = lib.parloco_strider_leg_inverse_displacement(
                    double_ptr(geometry), double_ptr(pose.ravel()), double_ptr(foot),
                    knee, rotator, double_ptr(out))
                assert status == 0
                error = _wrapped_difference(out, exact).max()
                assert error <= TOLERANCE * max(1.0, np.abs(exact).max()), (
                    f"IK case {checked} branch ({knee}, {rotator}): C {out} vs SymPy {exact}")
        checked += 1


@pytest.mark.parametrize("branch", [(-1, 1), (1, 1), (-1, -1), (1, -1)])
def test_ik_closes_the_symbolic_chain(branch):
    """The closed forms of Eqs. 2.5-2.8 invert the DH chain exactly (40-digit check)."""
    knee, rotator = branch
    mpmath.mp.dps = 40
    try:
        rng = np.random.default_rng(4)
        hip = _evaluator(_spec("strider_leg_hip_point"))
        angles = _evaluator(_spec("strider_leg_ik_angles"))
        foot_in_world = _evaluator(_spec("parloco_strider_leg_foot_in_world"))
        for _ in range(50):
            geometry = _random_leg_geometry(rng)
            pose = _random_pose(rng).ravel()
            joints = np.array([0.3, 0.8, -1.1])
            foot = foot_in_world(geometry, pose, joints)
            x, y, z, d_cos, rho = hip(geometry, pose, foot)
            solved = angles(geometry, [x, y, z, d_cos, rho], float(knee), float(rotator))
            _assert_close(foot_in_world(geometry, pose, solved), foot, "FK(IK(foot))")
    finally:
        mpmath.mp.dps = 30
