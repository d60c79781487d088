"""Generated C against the SymPy derivation evaluated with 30 significant digits (mpmath).

The references are the geometry-form expressions exactly as the thesis writes them (Table 1.2
chain, Eqs. 2.1-2.8 with two atan2 in Eq. 2.8), not the model-form expressions the C was
generated from, so the model substitution and the one-atan2 rewrite are checked too.
600 seeded random configurations and geometries per function; tolerance 1e-12 relative,
normwise per output: |c - exact| <= 1e-12 * max(1, max|exact|).
"""
import math

import mpmath
import numpy as np
import pytest
import sympy as sp

from derive.kinematics.frames import symbolic_transform
from derive.robots import strider as derivation
from parloco_gen import strider
from parloco_gen._arrays import double_ptr
from parloco_gen._core import ffi, lib

mpmath.mp.dps = 30
CASES = 600
TOLERANCE = 1e-12
LEG_MODEL_SIZE = lib.PARLOCO_STRIDER_LEG_MODEL_SIZE


def mp_function(arguments, exprs):
    """mpmath evaluation of exprs; arguments is a list of symbol groups (tuples or symbols)."""
    function = sp.lambdify(arguments, list(exprs), modules="mpmath")

    def evaluate(*values):
        converted = [mpmath.mpf(float(v)) if np.ndim(v) == 0 else [mpmath.mpf(float(x)) for x in v]
                     for v in values]
        return np.array([float(v) for v in function(*converted)])

    return evaluate


def _random_leg_geometry(rng):
    return np.array([rng.uniform(0.0, 0.3), rng.uniform(0.0, 0.1), rng.uniform(0.0, 0.3),
                     rng.uniform(0.2, 1.5), rng.uniform(0.2, 1.5), rng.uniform(-math.pi, math.pi),
                     rng.uniform(-math.pi, math.pi)])


def _leg_model(leg_geometry):
    """C model of a robot whose three legs all have leg_geometry; (model, pointer to leg 0)."""
    model = np.empty(lib.PARLOCO_STRIDER_MODEL_SIZE)
    geometry = np.tile(leg_geometry, 3)
    assert lib.parloco_strider_model_init(double_ptr(geometry), double_ptr(model)) == 0
    return model, double_ptr(model)


def _random_pose(rng):
    return strider.body_pose(*rng.uniform(-math.pi, math.pi, 3), rng.uniform(-2.0, 2.0, 3))


def _assert_close(computed, exact, what):
    scale = max(1.0, float(np.max(np.abs(exact))))
    error = float(np.max(np.abs(computed - exact)))
    assert error <= TOLERANCE * scale, f"{what}: C {computed} vs SymPy {exact} (error {error:.3g})"


def test_body_pose_and_dh_transform():
    rng = np.random.default_rng(1)
    specs = {s.name: s for s in derivation.module().functions}
    pose_spec, dh_spec = specs["parloco_strider_body_pose"], specs["parloco_strider_dh_transform"]
    pose_exact = mp_function([a.symbols[0] if a.scalar else a.symbols for a in pose_spec.inputs],
                             pose_spec.outputs[0].exprs)
    dh_exact = mp_function([a.symbols[0] for a in dh_spec.inputs], dh_spec.outputs[0].exprs)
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
    geometry, joints = derivation.LEG_GEOMETRY, derivation.JOINTS
    o_T_b, pose_symbols = symbolic_transform("o_T_b")
    frames = [e for f in derivation.leg_frames_in_body() for e in f.reshape(16, 1)]
    foot = derivation.foot_in_body()
    foot_world = (o_T_b * sp.Matrix([*foot, 1]))[:3, 0]
    frames_exact = mp_function([geometry, joints], frames)
    body_exact = mp_function([geometry, joints], foot)
    world_exact = mp_function([geometry, pose_symbols, joints], foot_world)
    for case in range(CASES):
        leg_geometry, q = _random_leg_geometry(rng), rng.uniform(-math.pi, math.pi, 3)
        _, leg_model = _leg_model(leg_geometry)
        pose = _random_pose(rng).ravel()
        c_frames, c_body, c_world = np.empty(80), np.empty(3), np.empty(3)
        lib.parloco_strider_leg_frames(leg_model, double_ptr(q), double_ptr(c_frames))
        lib.parloco_strider_leg_foot_in_body(leg_model, double_ptr(q), double_ptr(c_body))
        lib.parloco_strider_leg_foot_in_world(leg_model, double_ptr(pose), double_ptr(q),
                                              double_ptr(c_world))
        _assert_close(c_frames, frames_exact(leg_geometry, q), f"leg_frames case {case}")
        _assert_close(c_body, body_exact(leg_geometry, q), f"foot_in_body case {case}")
        _assert_close(c_world, world_exact(leg_geometry, pose, q), f"foot_in_world case {case}")


def _thesis_inverse_displacement():
    """Eqs. 2.1-2.8 as printed (two atan2 in Eq. 2.8), in the geometry symbols."""
    geometry = derivation.LEG_GEOMETRY
    o_T_b, pose_symbols = symbolic_transform("o_T_b")
    foot = sp.symbols("foot_0:3", real=True)
    x, y, z = derivation.hip_point(geometry, o_T_b, sp.Matrix(foot))
    hip = mp_function([geometry, pose_symbols, foot],
                      (x, y, z, derivation.knee_cosine(geometry, x, y, z), sp.sqrt(x**2 + y**2)))
    xs, ys, zs, ds, rs, ks, rots = sp.symbols("x y z D rho k r", real=True)
    angles = mp_function([geometry, (xs, ys, zs, ds, rs), ks, rots],
                         derivation.leg_ik_angles(geometry, xs, ys, zs, ds, rs, ks, rots))
    return hip, angles


def _wrapped_difference(a, b):
    return np.abs((np.asarray(a) - np.asarray(b) + math.pi) % (2 * math.pi) - math.pi)


def test_inverse_displacement_against_the_printed_equations():
    """C IK (all four branches) against Eqs. 2.1-2.8 evaluated in mpmath."""
    rng = np.random.default_rng(3)
    hip_exact, angles_exact = _thesis_inverse_displacement()
    checked = 0
    while checked < CASES:
        leg_geometry = _random_leg_geometry(rng)
        model, _ = _leg_model(leg_geometry)
        q = np.array([rng.uniform(-math.pi, math.pi), rng.uniform(-math.pi, math.pi),
                      rng.choice([-1, 1]) * rng.uniform(0.2, 2.9)])
        pose = _random_pose(rng).ravel()
        foot = np.empty(3)
        lib.parloco_strider_leg_foot_in_world(double_ptr(model), double_ptr(pose), double_ptr(q),
                                              double_ptr(foot))
        x, y, z, d_cos, rho = hip_exact(leg_geometry, pose, foot)
        if rho < 1e-3:  # away from the rotator-axis singularity (ill-conditioned theta2)
            continue
        for knee in (-1, 1):
            for rotator in (-1, 1):
                exact = angles_exact(leg_geometry, [x, y, z, min(1.0, max(-1.0, d_cos)), rho],
                                     knee, rotator)
                out = np.empty(3)
                status = lib.parloco_strider_leg_inverse_displacement(
                    double_ptr(model), 0, double_ptr(pose), double_ptr(foot), knee, rotator,
                    double_ptr(out))
                assert status == 0
                assert np.all(np.abs(out) <= math.pi)
                error = _wrapped_difference(out, exact).max()
                assert error <= TOLERANCE * max(1.0, np.abs(exact).max()), (
                    f"IK case {checked} branch ({knee}, {rotator}): C {out} vs SymPy {exact}")
        checked += 1


@pytest.mark.parametrize("branch", [(-1, 1), (1, 1), (-1, -1), (1, -1)])
def test_printed_ik_closes_the_symbolic_chain(branch):
    """Eqs. 2.5-2.8 invert the Table 1.2 chain exactly (checked with 40 digits)."""
    knee, rotator = branch
    mpmath.mp.dps = 40
    try:
        rng = np.random.default_rng(4)
        hip_exact, angles_exact = _thesis_inverse_displacement()
        o_T_b, pose_symbols = symbolic_transform("o_T_b")
        foot_world = (o_T_b * sp.Matrix([*derivation.foot_in_body(), 1]))[:3, 0]
        world_exact = mp_function([derivation.LEG_GEOMETRY, pose_symbols, derivation.JOINTS],
                                  foot_world)
        for _ in range(50):
            leg_geometry = _random_leg_geometry(rng)
            pose = _random_pose(rng).ravel()
            foot = world_exact(leg_geometry, pose, [0.3, 0.8, -1.1])
            solved = angles_exact(leg_geometry, hip_exact(leg_geometry, pose, foot), knee, rotator)
            _assert_close(world_exact(leg_geometry, pose, solved), foot, "FK(IK(foot))")
    finally:
        mpmath.mp.dps = 30


def test_model_init_rejects_degenerate_geometry():
    model = np.zeros(lib.PARLOCO_STRIDER_MODEL_SIZE)
    for bad in ([0.1, 0, 0.1, 0.0, 1.3, 0, 0], [0.1, 0, 0.1, 0.5, -1.3, 0, 0],
                [-0.1, 0, 0.1, 0.5, 1.3, 0, 0], [0.1, 0, float("nan"), 0.5, 1.3, 0, 0]):
        geometry = np.tile(bad, 3)
        assert lib.parloco_strider_model_init(double_ptr(geometry), double_ptr(model)) == 3
        assert np.all(np.isnan(model))
    assert lib.parloco_strider_model_init(ffi.NULL, double_ptr(model)) == 3
