"""General 3R leg inverse kinematics (generated/parloco_leg_general_3r.c).

Layer 2: the C polynomial and back-substitution against the SymPy derivation evaluated with
30 digits (mpmath), and against a leg built in mpmath (the polynomial vanishes at the angles
that made the target). Layer 3, not trusting the derivation: forward kinematics by an
independent numpy product of exponentials, round trips over random legs and joints, branch
counts against a multistart Newton search, STriDER's closed-form leg IK (an R-perp-R-par-R leg)
as a cross-check, and the degenerate sub-cases, bad inputs and the batch.
"""
import math
import zlib

import mpmath
import numpy as np
import pytest
import sympy as sp

from derive.legs import general_3r as derivation
from parloco_gen import Status, strider
from parloco_gen._arrays import double_ptr
from parloco_gen._core import ffi, lib
from parloco_gen._leg_general_3r import (
    MODEL_SIZE,
    general_3r_formulation,
    general_3r_ik,
    general_3r_ik_batch,
    general_3r_model,
)

mpmath.mp.dps = 30
ANGLE_TOL = 1e-10  # rad: the angles that made a target are among the branches
FOOT_TOL = 1e-10  # m: every branch reproduces the target


# ---------------------------------------------------------------------------------------
# Independent references
# ---------------------------------------------------------------------------------------

def rotation(axis, angle):
    w = np.asarray(axis, float) / np.linalg.norm(axis)
    k = np.array([[0, -w[2], w[1]], [w[2], 0, -w[0]], [-w[1], w[0], 0]])
    return np.eye(3) + math.sin(angle) * k + (1 - math.cos(angle)) * k @ k


def foot_of(axes, points, home, joints):
    """Product of exponentials, innermost joint first: e^{[S1]}e^{[S2]}e^{[S3]} p0."""
    p = np.array(home, float)
    for i in (2, 1, 0):
        p = points[i] + rotation(axes[i], joints[i]) @ (p - points[i])
    return p


def wrapped_distance(a, b):
    return np.abs(np.angle(np.exp(1j * (np.asarray(a) - np.asarray(b))))).max(axis=-1)


def unit(v):
    return np.asarray(v, float) / np.linalg.norm(v)


def random_leg(rng, kind="general"):
    axes = rng.normal(size=(3, 3))
    points = rng.normal(size=(3, 3)) * 0.3
    home = rng.normal(size=3) * 0.5
    if kind == "intersecting":  # axis 2 through a point of axis 1
        points[1] = points[0] + rng.normal() * axes[0]
    elif kind == "parallel":
        axes[1] = axes[0] * rng.choice([-1.0, 1.0]) * rng.uniform(0.5, 2.0)
    elif kind in ("rprr", "rprr_offset"):  # R perp R par R (STriDER's structure)
        w1 = unit(axes[0])
        w2 = unit(np.cross(w1, rng.normal(size=3)))
        axes = np.array([w1, w2, w2 * rng.choice([-1.0, 1.0])])
        if kind == "rprr":
            points[1] = points[0] + rng.normal() * w1
    return axes, points, home


def c_fk(model, joints):
    foot, jacobian = np.empty(3), np.empty(9)
    status = lib.parloco_leg_general_3r_fk(double_ptr(model), double_ptr(np.asarray(joints, float)),
                                           double_ptr(foot), double_ptr(jacobian))
    return foot, jacobian.reshape(3, 3), status


def c_polynomial(model, foot):
    coeffs, degree, offset = np.empty(5), ffi.new("int *"), ffi.new("double *")
    status = lib.parloco_leg_general_3r_theta3_polynomial(double_ptr(model), double_ptr(foot),
                                                         double_ptr(coeffs), degree, offset)
    assert status == Status.OK
    return coeffs[: degree[0] + 1], offset[0]


def c_back_substitute(model, foot, theta3):
    joints, n = np.empty(6), ffi.new("int *")
    status = lib.parloco_leg_general_3r_back_substitute(double_ptr(model), double_ptr(foot), theta3,
                                                        double_ptr(joints), n)
    return joints[: 3 * n[0]].reshape(-1, 3), status


def well_conditioned(model, joints, limit=1e-6):
    return condition(model, joints) < 1.0 / limit


def condition(model, joints):
    _, jacobian, _ = c_fk(model, joints)
    singular = np.linalg.svd(jacobian, compute_uv=False)
    return singular[0] / singular[-1]


def angle_tolerance(model, joints):
    """ANGLE_TOL, or 1e-14 times the Jacobian's condition number where that is larger: the
    target's rounding (about 1e-16 of the leg's size) moves the angles by up to cond times it
    (over 30,000 random legs the error was at most 3.4e-15 cond)."""
    return max(ANGLE_TOL, 1e-14 * condition(model, joints))


# ---------------------------------------------------------------------------------------
# Layer 2: the generated polynomial and back-substitution against SymPy / mpmath
# ---------------------------------------------------------------------------------------

_FORMULATION_NAMES = {"general": "general", "intersecting": "intersecting", "parallel": "coplanar"}


_REFERENCES: dict = {}


def _sympy_polynomial(model, foot, offset, formulation):
    """The derivation's coefficients (fourier -> half-angle), lambdified to mpmath once and
    evaluated with 30 digits."""
    if formulation not in _REFERENCES:
        fourier = derivation.fourier_coefficients(derivation.elimination_residual(formulation))
        degree = 2 if formulation == "general" else 1
        coefficients = [c.subs(dict(zip(derivation.FOURIER, fourier)))
                        for c in derivation.half_angle_coefficients(degree)]
        phi = sp.Symbol("phi", real=True)
        coefficients = [c.subs(dict(zip(derivation.OFFSET, (sp.cos(phi), sp.sin(phi), sp.cos(2 * phi),
                                                            sp.sin(2 * phi))))) for c in coefficients]
        _REFERENCES[formulation] = sp.lambdify(
            [derivation.MODEL, tuple(derivation.FOOT), phi], coefficients, modules="mpmath")
    mp = [mpmath.mpf(float(v)) for v in model]
    return _REFERENCES[formulation](mp, [mpmath.mpf(float(v)) for v in foot], mpmath.mpf(offset))


def _mp_foot(axes, points, home, joints):
    """The product of exponentials in mpmath (30 digits)."""
    p = mpmath.matrix([mpmath.mpf(float(x)) for x in home])
    for i in (2, 1, 0):
        w = mpmath.matrix([mpmath.mpf(float(x)) for x in axes[i]])
        w = w / mpmath.norm(w)
        q = mpmath.matrix([mpmath.mpf(float(x)) for x in points[i]])
        r = p - q
        c, s = mpmath.cos(joints[i]), mpmath.sin(joints[i])
        cross = mpmath.matrix([w[1] * r[2] - w[2] * r[1], w[2] * r[0] - w[0] * r[2],
                               w[0] * r[1] - w[1] * r[0]])
        dot = w[0] * r[0] + w[1] * r[1] + w[2] * r[2]
        p = q + c * r + s * cross + (1 - c) * dot * w
    return p


@pytest.mark.parametrize("kind", ["general", "intersecting", "parallel"])
def test_polynomial_matches_sympy_and_vanishes_at_the_generating_theta3(kind):
    rng = np.random.default_rng({"general": 11, "intersecting": 12, "parallel": 13}[kind])
    for _ in range(12):
        axes, points, home = random_leg(rng, kind)
        model = general_3r_model(axes, points, home)
        assert general_3r_formulation(model) == _FORMULATION_NAMES[kind]
        joints = [mpmath.mpf(float(x)) for x in rng.uniform(-3.0, 3.0, 3)]
        exact_foot = _mp_foot(axes, points, home, joints)
        foot = np.array([float(x) for x in exact_foot])
        coeffs, offset = c_polynomial(model, foot)
        assert len(coeffs) == (5 if kind == "general" else 3)
        reference = _sympy_polynomial(model, foot, offset, _FORMULATION_NAMES[kind])
        scale = max(abs(float(c)) for c in reference)
        for c, r in zip(coeffs, reference):
            assert abs(c - float(r)) <= 1e-12 * scale, (kind, coeffs, reference)
        # the exact polynomial (30 digits, model of the C) vanishes at the generating theta3,
        # up to the rounding of the target to doubles (relative 1e-16 of the leg's F ~ L^d)
        t = mpmath.tan((joints[2] - mpmath.mpf(offset)) / 2)
        value = sum(r * t**k for k, r in enumerate(reference)) / (1 + t**2) ** (len(reference) // 2)
        length = float(model[derivation.model_index("scale")]) + float(np.linalg.norm(foot))
        assert abs(value) <= 1e-13 * length ** (4 if kind == "general" else 2), (kind, value)


@pytest.mark.parametrize("kind", ["general", "intersecting", "parallel"])
def test_back_substitution_recovers_theta1_theta2_from_the_exact_theta3(kind):
    rng = np.random.default_rng({"general": 21, "intersecting": 22, "parallel": 23}[kind])
    checked = 0
    for _ in range(60):
        axes, points, home = random_leg(rng, kind)
        model = general_3r_model(axes, points, home)
        joints = rng.uniform(-3.0, 3.0, 3)
        if not well_conditioned(model, joints, 1e-3):
            continue
        foot = np.array([float(x) for x in _mp_foot(axes, points, home,
                                                     [mpmath.mpf(float(x)) for x in joints])])
        candidates, status = c_back_substitute(model, foot, joints[2])
        assert status == Status.OK and len(candidates) == (1 if kind == "general" else 2)
        assert np.min(wrapped_distance(candidates, joints)) <= 1e-9, (candidates, joints)
        checked += 1
    assert checked >= 30


# ---------------------------------------------------------------------------------------
# Layer 3: forward kinematics and round trips
# ---------------------------------------------------------------------------------------

def test_fk_and_jacobian_against_numpy_and_finite_differences():
    rng = np.random.default_rng(31)
    for _ in range(50):
        axes, points, home = random_leg(rng)
        model = general_3r_model(axes, points, home)
        joints = rng.uniform(-np.pi, np.pi, 3)
        foot, jacobian, status = c_fk(model, joints)
        assert status == Status.OK
        np.testing.assert_allclose(foot, foot_of(axes, points, home, joints), atol=1e-13)
        h = 1e-6
        for j in range(3):
            step = np.zeros(3)
            step[j] = h
            numeric = (foot_of(axes, points, home, joints + step)
                       - foot_of(axes, points, home, joints - step)) / (2 * h)
            np.testing.assert_allclose(jacobian[:, j], numeric, atol=1e-8)


@pytest.mark.parametrize("kind", ["general", "intersecting", "parallel", "rprr", "rprr_offset"])
def test_round_trips_over_random_legs(kind):
    """The angles that made the target are a branch to 1e-10 rad, every branch reproduces it
    to 1e-10 m (numpy forward kinematics), and the formulation is the one documented."""
    rng = np.random.default_rng(zlib.crc32(kind.encode()))  # hash(str) varies with PYTHONHASHSEED
    expected = {"general": "general", "intersecting": "intersecting", "parallel": "coplanar",
                "rprr": "intersecting", "rprr_offset": "general"}[kind]
    checked = 0
    for _ in range(150):
        axes, points, home = random_leg(rng, kind)
        model = general_3r_model(axes, points, home)
        assert general_3r_formulation(model) == expected
        joints = rng.uniform(-np.pi, np.pi, 3)
        target = foot_of(axes, points, home, joints)
        branches, residual, status = general_3r_ik(model, target)
        assert status == Status.OK and 1 <= len(branches) <= 4
        for branch, r in zip(branches, residual):
            assert np.linalg.norm(foot_of(axes, points, home, branch) - target) <= FOOT_TOL
            assert r <= FOOT_TOL
            assert np.all(branch > -np.pi) and np.all(branch <= np.pi)
        order = [tuple(b) for b in branches]
        assert order == sorted(order)
        if well_conditioned(model, joints):  # else the angles are not determined to 1e-10
            assert np.min(wrapped_distance(branches, joints)) <= angle_tolerance(model, joints), (branches, joints)
            checked += 1
    assert checked >= 145


def test_strider_legs_give_the_four_closed_form_branches():
    """STriDER's legs (R-perp-R-par-R, Eqs. 2.5-2.8): the four (knee x rotator) solutions of
    parloco_strider_leg_inverse_displacement are this solver's four branches."""
    geometry = strider.Geometry()
    model = geometry.model()
    frames = strider.leg_frames(np.zeros((3, 3)), geometry)
    rng = np.random.default_rng(41)
    identity = np.eye(4)
    for leg in range(3):
        # joint k + 2 turns about z of frame k (k = 1, 2, 3); the foot is frame 4's origin
        axes = np.array([frames[leg, k, :3, 2] for k in (1, 2, 3)])
        points = np.array([frames[leg, k, :3, 3] for k in (1, 2, 3)])
        leg_model = general_3r_model(axes, points, frames[leg, 4, :3, 3])
        for _ in range(20):
            joints = np.array([rng.uniform(-1, 1), rng.uniform(0.2, 1.3), -rng.uniform(0.3, 2.0)])
            target = strider.leg_frames(np.tile(joints, (3, 1)), geometry)[leg, 4, :3, 3]
            branches, _, status = general_3r_ik(leg_model, np.ascontiguousarray(target))
            assert status == Status.OK and len(branches) == 4
            for knee in (-1, 1):
                for rotator in (-1, 1):
                    closed = np.empty(3)
                    assert lib.parloco_strider_leg_inverse_displacement(
                        double_ptr(model), leg, double_ptr(identity),
                        double_ptr(np.ascontiguousarray(target)), knee, rotator,
                        double_ptr(closed)) == Status.OK
                    assert np.min(wrapped_distance(branches, closed)) <= 1e-10


def _multistart_solutions(model, target, scale):
    """Every solution found by Newton's method from a 6 x 6 x 6 grid of starts, with the
    forward kinematics and Jacobian of parloco_leg_general_3r_fk (checked against numpy and
    finite differences above): independent of the elimination."""
    found = []
    grid = np.linspace(-np.pi, np.pi, 6, endpoint=False) + 0.1
    for start in np.array(np.meshgrid(grid, grid, grid)).reshape(3, -1).T:
        q = start.copy()
        for _ in range(60):
            foot, jacobian, _ = c_fk(model, q)
            r = foot - target
            if np.linalg.norm(r) < 1e-13 * scale:
                break
            q = q - np.clip(np.linalg.lstsq(jacobian, r, rcond=None)[0], -0.5, 0.5)
        if np.linalg.norm(c_fk(model, q)[0] - target) < 1e-11 * scale:
            if not found or np.min(wrapped_distance(np.array(found), q)) > 1e-6:
                found.append(np.angle(np.exp(1j * q)))
    return np.array(found).reshape(-1, 3)


def test_branch_count_matches_a_multistart_newton_search():
    rng = np.random.default_rng(51)
    counts = set()
    for kind in ("general", "general", "general", "intersecting", "parallel"):
        axes, points, home = random_leg(rng, kind)
        model = general_3r_model(axes, points, home)
        scale = float(model[derivation.model_index("scale")])
        for _ in range(3):
            # a target from random joints (reachable) or a random point (maybe not)
            target = (foot_of(axes, points, home, rng.uniform(-np.pi, np.pi, 3))
                      if rng.uniform() < 0.7 else points[0] + rng.normal(size=3) * 0.6)
            branches, _, status = general_3r_ik(model, target)
            independent = _multistart_solutions(model, target, scale)
            assert len(branches) == len(independent), (kind, branches, independent)
            for q in independent:
                assert np.min(wrapped_distance(branches, q)) <= 1e-8
            assert status == (Status.OK if len(branches) else Status.UNREACHABLE)
            counts.add(len(branches))
    assert {2, 4} <= counts


# ---------------------------------------------------------------------------------------
# Degenerate sub-cases
# ---------------------------------------------------------------------------------------

def test_a_root_at_theta3_pi_is_found_with_the_offset_half_angle():
    """theta3 = pi is t = inf for the plain tan(theta3 / 2): the offset keeps it finite."""
    rng = np.random.default_rng(61)
    for kind in ("general", "intersecting", "parallel"):
        for _ in range(30):
            axes, points, home = random_leg(rng, kind)
            model = general_3r_model(axes, points, home)
            joints = np.array([*rng.uniform(-np.pi, np.pi, 2), np.pi])
            target = foot_of(axes, points, home, joints)
            coeffs, offset = c_polynomial(model, target)
            assert abs(coeffs[-1]) >= 0.1 * np.max(np.abs(coeffs))  # no root near infinity
            branches, _, status = general_3r_ik(model, target)
            assert status == Status.OK
            if well_conditioned(model, joints):
                assert np.min(wrapped_distance(branches, joints)) <= ANGLE_TOL


def test_target_on_axis_1_is_singular():
    rng = np.random.default_rng(71)
    seen = 0
    for _ in range(200):
        axes, points, home = random_leg(rng, "rprr")
        w2 = unit(axes[1])
        home = home - np.dot(home - points[0], w2) * w2  # the foot's plane contains axis 1
        model = general_3r_model(axes, points, home)
        # STriDER-like legs reach points of their rotator axis (Eq. 5.1's singularity)
        target = points[0] + unit(axes[0]) * rng.uniform(-0.3, 0.3)
        branches, residual, status = general_3r_ik(model, target)
        if len(branches) == 0:
            continue
        assert status == Status.SINGULAR  # theta1 is free: any value found is valid
        for branch in branches:
            assert np.linalg.norm(foot_of(axes, points, home, branch) - target) <= FOOT_TOL
        seen += 1
    assert seen >= 10


def test_joint3_point_on_axis_2_is_singular():
    # axis 2 = z through 0; joint 3's circle (about x through (0, 0, 1), radius 0.5) meets
    # axis 2 at theta3 = +-pi/2; axis 1 = y through (0, 0, -0.3)
    axes = np.array([[0.0, 1.0, 0.0], [0.0, 0.0, 1.0], [1.0, 0.0, 0.0]])
    points = np.array([[0.0, 0.0, -0.3], [0.0, 0.0, 0.0], [0.0, 0.0, 1.0]])
    home = np.array([0.0, 0.5, 1.0])
    model = general_3r_model(axes, points, home)
    for theta1 in (-1.0, 0.4, 2.0):
        target = foot_of(axes, points, home, [theta1, 0.7, np.pi / 2])
        branches, _, status = general_3r_ik(model, target)
        assert status == Status.SINGULAR  # theta2 is free: (theta1, theta3) are determined
        assert np.min(np.abs(np.angle(np.exp(1j * (branches[:, [0, 2]] - [theta1, np.pi / 2]))))
                      .max(axis=1)) <= 1e-7
        for branch in branches:
            assert np.linalg.norm(foot_of(axes, points, home, branch) - target) <= FOOT_TOL


def test_nearly_degenerate_legs_keep_every_branch():
    """Legs within 1e-9 .. 1e-2 of intersecting or parallel axes 1 and 2 (URDF decimals):
    the formulation switches at PARLOCO_LEG_GENERAL_3R_SPECIAL_TOL; Newton's method on the
    exact leg removes what the degenerate formulation neglects."""
    rng = np.random.default_rng(81)
    for eps in (1e-9, 1e-7, 1e-6, 1e-4, 1e-2):
        for near in ("parallel", "intersecting"):
            checked = 0
            for _ in range(30):
                axes, points, home = random_leg(rng)
                if near == "parallel":
                    axes[1] = unit(axes[0]) + eps * unit(np.cross(axes[0], rng.normal(size=3)))
                else:
                    normal = unit(np.cross(axes[0], axes[1]))
                    points[1] = points[0] + rng.normal() * axes[0] + eps * normal
                model = general_3r_model(axes, points, home)
                joints = rng.uniform(-np.pi, np.pi, 3)
                target = foot_of(axes, points, home, joints)
                branches, _, status = general_3r_ik(model, target)
                if well_conditioned(model, joints, 1e-3):
                    assert status == Status.OK
                    assert np.min(wrapped_distance(branches, joints)) <= ANGLE_TOL, (eps, near)
                    checked += 1
            assert checked >= 25


# ---------------------------------------------------------------------------------------
# Bad inputs, unreachable targets, the batch
# ---------------------------------------------------------------------------------------

def _init_status(axes, points, home):
    model = np.empty(MODEL_SIZE)
    status = lib.parloco_leg_general_3r_model_init(
        double_ptr(np.ascontiguousarray(axes, float)), double_ptr(np.ascontiguousarray(points, float)),
        double_ptr(np.ascontiguousarray(home, float)), double_ptr(model))
    return status, model


def test_bad_legs_get_bad_input():
    rng = np.random.default_rng(91)
    axes, points, home = random_leg(rng)
    assert _init_status(axes, points, home)[0] == Status.OK
    cases = {}
    for name, index in (("nan axis", (0, 1)), ("inf point", (2, 0))):
        a, p = axes.copy(), points.copy()
        (a if name == "nan axis" else p)[index] = np.nan if name == "nan axis" else np.inf
        cases[name] = (a, p, home)
    cases["nan foot"] = (axes, points, np.array([0.0, np.nan, 0.0]))
    zero = axes.copy()
    zero[1] = 0.0
    cases["zero axis"] = (zero, points, home)
    coincident12 = axes.copy(), points.copy()
    coincident12[0][1] = -2.0 * axes[0]
    coincident12[1][1] = points[0] + 0.4 * axes[0]
    cases["axes 1, 2 coincident"] = (*coincident12, home)
    coincident23 = axes.copy(), points.copy()
    coincident23[0][2] = axes[1]
    coincident23[1][2] = points[1] - 0.7 * axes[1]
    cases["axes 2, 3 coincident"] = (*coincident23, home)
    on_axis3 = points[2] + 0.3 * axes[2]
    cases["foot on axis 3"] = (axes, points, on_axis3)
    cases["all axes parallel"] = (np.tile(axes[0], (3, 1)), points, home)
    common = rng.normal(size=3)
    cases["all axes through one point"] = (axes, np.tile(common, (3, 1)) + 0.2 * axes, home)
    for name, (a, p, h) in cases.items():
        status, model = _init_status(a, p, h)
        assert status == Status.BAD_INPUT, name
        assert np.all(np.isnan(model)), name
        with pytest.raises(ValueError):
            general_3r_model(a, p, h)
    model = np.empty(MODEL_SIZE)
    assert lib.parloco_leg_general_3r_model_init(ffi.NULL, double_ptr(points), double_ptr(home),
                                                 double_ptr(model)) == Status.BAD_INPUT


def test_bad_targets_and_models_get_bad_input_without_nan_surprises():
    rng = np.random.default_rng(92)
    model = general_3r_model(*random_leg(rng))
    joints, residual, count = np.zeros(12), np.zeros(4), ffi.new("int *")
    for foot in ([np.nan, 0.0, 0.0], [0.0, np.inf, 0.0]):
        count[0] = 7
        assert lib.parloco_leg_general_3r_ik(double_ptr(model), double_ptr(np.array(foot)),
                                             double_ptr(joints), double_ptr(residual),
                                             count) == Status.BAD_INPUT
        assert count[0] == 0 and np.all(np.isnan(joints)) and np.all(np.isnan(residual))
        with pytest.raises(ValueError):
            general_3r_ik(model, foot)
    invalid = np.zeros(MODEL_SIZE)
    assert lib.parloco_leg_general_3r_ik(double_ptr(invalid), double_ptr(np.zeros(3)),
                                         double_ptr(joints), double_ptr(residual),
                                         count) == Status.BAD_INPUT
    assert lib.parloco_leg_general_3r_ik(double_ptr(model), double_ptr(np.zeros(3)), ffi.NULL,
                                         double_ptr(residual), count) == Status.BAD_INPUT
    with pytest.raises(ValueError):
        general_3r_ik(invalid, np.zeros(3))
    assert lib.parloco_leg_general_3r_formulation(double_ptr(invalid)) == -1
    foot, _, status = c_fk(model, [0.0, np.nan, 0.0])
    assert status == Status.BAD_INPUT and np.all(np.isnan(foot))


def test_unreachable_targets():
    rng = np.random.default_rng(93)
    for _ in range(20):
        axes, points, home = random_leg(rng)
        model = general_3r_model(axes, points, home)
        scale = float(model[derivation.model_index("scale")])
        for distance in (10.0, 1e3, 1e150):
            target = points[0] + unit(rng.normal(size=3)) * distance * scale
            branches, residual, status = general_3r_ik(model, target)
            assert status == Status.UNREACHABLE and len(branches) == 0 and len(residual) == 0


def test_batch_equals_single_calls_bit_for_bit():
    rng = np.random.default_rng(94)
    axes, points, home = random_leg(rng)
    model = general_3r_model(axes, points, home)
    feet = np.array([foot_of(axes, points, home, rng.uniform(-np.pi, np.pi, 3)) for _ in range(60)]
                    + [points[0] + rng.normal(size=3) for _ in range(30)]
                    + [[np.nan, 0.0, 0.0], [1e300, 0.0, 0.0]])
    joints, residual, n_branches, status = general_3r_ik_batch(model, feet)
    assert joints.shape == (92, 4, 3) and residual.shape == (92, 4)
    for k, foot in enumerate(feet):
        single_joints, single_residual, single_count = np.empty(12), np.empty(4), ffi.new("int *")
        single_status = lib.parloco_leg_general_3r_ik(double_ptr(model), double_ptr(foot),
                                                      double_ptr(single_joints),
                                                      double_ptr(single_residual), single_count)
        assert status[k] == single_status and n_branches[k] == single_count[0]
        assert np.array_equal(joints[k].ravel(), single_joints, equal_nan=True)
        assert np.array_equal(residual[k], single_residual, equal_nan=True)
    assert status[-2] == Status.BAD_INPUT and status[-1] == Status.UNREACHABLE
    empty = general_3r_ik_batch(model, np.empty((0, 3)))
    assert empty[0].shape == (0, 4, 3) and empty[3].shape == (0,)
