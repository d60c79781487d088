"""Stance Jacobians and singularities of any Robot (generated/parloco_stance_jacobian.c).

Checks that do not trust the derivation: J_x @ twist == -J_q * rates against central finite
differences of the closed loop (the base moved by a small twist, each stance leg's inverse
kinematics re-solved for its fixed foot), each row a unit line through the foot reciprocal to
the leg's other two joints (foot Jacobian columns by finite differences of the feet), the C
against an mpmath product of exponentials at 30 digits, and STriDER's description through
Robot against the strider module (rows, J_q, singularity reports of the Ch. 5 constructions).
"""
from __future__ import annotations

import math
import re
import sys
from itertools import combinations
from pathlib import Path

import mpmath
import numpy as np
import pytest

from parloco_gen import Status, strider
from parloco_gen._stance_jacobian import FOOT_ON_AXIS, leg_scale
from parloco_gen._strider_jacobian import SingularJacobianError
from parloco_gen.robot import Robot

import strider_constructions as build
from leg_constructions import go1_like_robot, random_robot, rotation_about, wrapped_distance

sys.path.insert(0, str(Path(__file__).resolve().parent / "robots"))
import erd  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
LOCAL = {"hexapod": ROOT / "robots" / "hexapod.urdf", "general3r": ROOT / "tests" / "robots" / "general3r.urdf"}
STRIDER_TOML = ROOT / "robots" / "strider.toml"
ROBOTS = list(erd.URDFS) + list(LOCAL) + ["go1_like", "synthetic"]


def _load(name) -> Robot:
    if name in LOCAL:
        return Robot.from_urdf(LOCAL[name])
    if name == "go1_like":
        return Robot(go1_like_robot())
    if name == "synthetic":
        return Robot(random_robot(np.random.default_rng(7), 5))
    try:
        path = erd.urdf_path(name)
    except FileNotFoundError as exc:
        erd.missing(str(exc))
    return Robot.from_urdf(path)


@pytest.fixture(scope="module", params=ROBOTS)
def robot(request) -> Robot:
    return _load(request.param)


@pytest.fixture(scope="module")
def strider_robot() -> Robot:
    return Robot.from_description(STRIDER_TOML)


def _random_joints(robot, rng):
    joints = rng.uniform(-math.pi, math.pi, (robot.n_legs, 3))
    for leg in robot.legs:
        if leg.limits is not None:
            low = np.maximum(leg.limits[:, 0], -math.pi)
            high = np.minimum(leg.limits[:, 1], math.pi)
            joints[leg.index] = rng.uniform(low, high)
    return joints


def _well_conditioned(robot, joints, stance, margin=0.05):
    for leg in stance:
        sigma = np.linalg.svd(robot.foot_jacobian(leg, joints[leg]), compute_uv=False)
        if sigma[-1] < margin * sigma[0]:
            return False
    return True


def _stances(robot, count=3):
    return list(combinations(range(robot.n_legs), 3))[:count]


def _samples(robot, rng, stance, count):
    out = []
    while len(out) < count:
        joints = _random_joints(robot, rng)
        if _well_conditioned(robot, joints, stance):
            out.append(joints)
    return out


def _nearest_branch(robot, leg, foot, reference):
    branches = robot.leg_inverse_kinematics(leg, foot)
    best = min(branches, key=lambda b: wrapped_distance(b.joints, reference))
    assert wrapped_distance(best.joints, reference) < 1e-3
    delta = best.joints - reference
    return reference + np.arctan2(np.sin(delta), np.cos(delta))


def _moved_joints(robot, joints, stance, twist, epsilon):
    """The stance legs' joints after the base moves by epsilon * twist, feet fixed."""
    omega, velocity = twist[:3], twist[3:]
    angle = np.linalg.norm(omega) * epsilon
    rotation = rotation_about(omega, angle)
    origin = velocity * epsilon
    feet = robot.feet_from_joints(joints)
    out = []
    for leg in stance:
        new_foot = rotation.T @ (feet[leg] - origin)  # the ground-fixed foot in the moved base
        out.append(_nearest_branch(robot, leg, new_foot, joints[leg]))
    return np.array(out)


def test_closed_loop_finite_differences(robot):
    rng = np.random.default_rng(sum(map(ord, robot.name)) + 13)
    epsilon = 1e-6
    worst = 0.0
    for stance in _stances(robot):
        for joints in _samples(robot, rng, stance, 3):
            J_x, J_q = robot.jacobians(joints, stance)
            scale = max(np.linalg.norm(robot.feet_from_joints(joints)[list(stance)], axis=1))
            twist = rng.normal(size=6) * np.repeat([1.0, scale], 3) * 0.3
            rates = (_moved_joints(robot, joints, stance, twist, epsilon)
                     - _moved_joints(robot, joints, stance, twist, -epsilon)).ravel() / (2 * epsilon)
            lhs, rhs = J_x @ twist, -J_q * rates
            error = np.max(np.abs(lhs - rhs)) / max(np.max(np.abs(lhs)), 1e-3 * scale)
            worst = max(worst, error)
    assert worst < 1e-7, f"{robot.name}: J_x twist vs -J_q rates off by {worst:.2e} (relative)"


def test_rows_are_unit_lines_through_the_foot_reciprocal_to_the_other_joints(robot):
    rng = np.random.default_rng(sum(map(ord, robot.name)) + 29)
    h = 1e-6
    for stance in _stances(robot, 2):
        for joints in _samples(robot, rng, stance, 3):
            J_x, J_q = robot.jacobians(joints, stance)
            feet = robot.feet_from_joints(joints)
            for m, leg in enumerate(stance):
                # columns c_j = d foot / d theta_j by central differences of the feet
                columns = []
                for j in range(3):
                    plus, minus = joints.copy(), joints.copy()
                    plus[leg, j] += h
                    minus[leg, j] -= h
                    columns.append((robot.feet_from_joints(plus)[leg]
                                    - robot.feet_from_joints(minus)[leg]) / (2 * h))
                length = max(np.linalg.norm(c) for c in columns)
                for j in range(3):
                    row = J_x[3 * m + j]
                    direction, moment = row[3:], row[:3]
                    assert abs(np.linalg.norm(direction) - 1) < 1e-14
                    np.testing.assert_allclose(moment, np.cross(feet[leg], direction), atol=1e-14)
                    for k in range(3):
                        expected = J_q[3 * m + j] if k == j else 0.0
                        assert abs(direction @ columns[k] - expected) < 1e-8 * length, (robot.name, leg, j, k)


# --- the C against a product of exponentials in mpmath at 30 digits ------------------------

def _mp_vector(values):
    return [mpmath.mpf(float(v)) for v in values]


def _mp_cross(a, b):
    return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]


def _mp_dot(a, b):
    return sum(x * y for x, y in zip(a, b))


def _mp_rotate(axis, angle, v):
    """Rodrigues: cos v + sin (w x v) + (1 - cos)(w . v) w."""
    c, s = mpmath.cos(angle), mpmath.sin(angle)
    wxv = _mp_cross(axis, v)
    wv = _mp_dot(axis, v)
    return [c * v[i] + s * wxv[i] + (1 - c) * wv * axis[i] for i in range(3)]


def _mp_leg_rows(description, joints):
    """The rule of the module docstring at 30 digits: rows [P x S_r; S_r] and J_q."""
    axes = [_mp_vector(a) for a in description.axes]
    points = [_mp_vector(p) for p in description.points]
    theta = _mp_vector(joints)
    foot = _mp_vector(description.foot)
    for i in (2, 1, 0):
        foot = [points[i][r] + x for r, x in
                enumerate(_mp_rotate(axes[i], theta[i], [foot[r] - points[i][r] for r in range(3)]))]
    now_axes, now_points = [], []
    for j in range(3):
        axis, point = axes[j], points[j]
        for i in reversed(range(j)):
            axis = _mp_rotate(axes[i], theta[i], axis)
            point = [points[i][r] + x for r, x in
                     enumerate(_mp_rotate(axes[i], theta[i], [point[r] - points[i][r] for r in range(3)]))]
        now_axes.append(axis)
        now_points.append(point)
    columns = [_mp_cross(w, [foot[r] - q[r] for r in range(3)]) for w, q in zip(now_axes, now_points)]
    rows, jq = [], []
    for j in range(3):
        k1, k2 = (k for k in range(3) if k != j)
        if mpmath.sqrt(_mp_dot(*[_mp_cross(now_axes[k1], now_axes[k2])] * 2)) <= 1e-9:
            direction = now_axes[k2]
        else:
            d = _mp_cross(columns[k1], columns[k2])
            beta = _mp_dot(d, _mp_cross(columns[k2], now_axes[k2]))
            if abs(beta) > 1e-9 * mpmath.sqrt(_mp_dot(d, d) * _mp_dot(columns[k2], columns[k2])):
                sign = 1 if beta > 0 else -1
            else:
                sign = 1 if _mp_dot(d, now_axes[k2]) >= 0 else -1
            direction = [sign * x for x in d]
        norm = mpmath.sqrt(_mp_dot(direction, direction))
        unit = [x / norm for x in direction]
        rows.append([float(x) for x in (*_mp_cross(foot, unit), *unit)])
        jq.append(float(_mp_dot(unit, columns[j])))
    return np.array(rows), np.array(jq)


def test_c_against_mpmath_at_30_digits(robot):
    mpmath.mp.dps = 30
    rng = np.random.default_rng(sum(map(ord, robot.name)) + 41)
    for stance in _stances(robot, 2):
        for joints in _samples(robot, rng, stance, 4):
            J_x, J_q = robot.jacobians(joints, stance)
            for m, leg in enumerate(stance):
                rows, jq = _mp_leg_rows(robot.legs[leg].description, joints[leg])
                size = leg_scale(robot, leg)
                np.testing.assert_allclose(J_x[3 * m: 3 * m + 3], rows, rtol=0, atol=1e-13 * max(size, 1))
                np.testing.assert_allclose(J_q[3 * m: 3 * m + 3], jq, rtol=0, atol=1e-13 * max(size, 1))


def test_stance_order_numbers_the_rows(robot):
    rng = np.random.default_rng(3)
    stance = _stances(robot, 1)[0]
    joints = _samples(robot, rng, stance, 1)[0]
    J_x, J_q = robot.jacobians(joints, stance)
    turned = (stance[2], stance[0], stance[1])
    names = [robot.legs[leg].name for leg in turned]
    K_x, K_q = robot.jacobians(joints, names)
    order = np.r_[6:9, 0:3, 3:6]
    np.testing.assert_array_equal(K_x, J_x[order])
    np.testing.assert_array_equal(K_q, J_q[order])


def test_batch_matches_single_calls_and_flags_each_item(robot):
    rng = np.random.default_rng(5)
    stance = _stances(robot, 1)[0]
    joints = np.array(_samples(robot, rng, stance, 4))
    joints[2, stance[1], 0] = np.nan
    J_x, J_q, status = robot.jacobians(joints, stance)
    assert J_x.shape == (4, 9, 6) and J_q.shape == (4, 9) and status.shape == (4,)
    assert list(status) == [Status.OK, Status.OK, Status.BAD_INPUT, Status.OK]
    assert np.all(np.isnan(J_x[2])) and np.all(np.isnan(J_q[2]))
    for k in (0, 1, 3):
        single = robot.jacobians(joints[k], stance)
        np.testing.assert_array_equal(J_x[k], single[0])
        np.testing.assert_array_equal(J_q[k], single[1])
    nested = robot.jacobians(joints.reshape(2, 2, robot.n_legs, 3), stance)
    assert nested[0].shape == (2, 2, 9, 6) and nested[2].shape == (2, 2)


def test_a_leg_outside_the_stance_is_not_read(robot):
    if robot.n_legs == 3:
        pytest.skip("every leg is in the stance")
    rng = np.random.default_rng(8)
    stance = (0, 1, 2)
    joints = _samples(robot, rng, stance, 1)[0]
    other = joints.copy()
    other[3:] = np.nan
    J_x, J_q, status = robot.jacobians(other[None], stance)
    assert status[0] == Status.OK
    np.testing.assert_array_equal(J_x[0], robot.jacobians(joints, stance)[0])


# --- STriDER through its description -------------------------------------------------------

def _strider_pair(pair):
    leg, joint = pair
    return (leg - 1, joint - 2)


def test_strider_description_gives_the_strider_modules_jacobians(strider_robot):
    rng = np.random.default_rng(11)
    for _ in range(100):
        joints = rng.uniform([-1.0, 0.2, -2.8], [1.0, 1.4, 2.8], (3, 3))
        J_x, J_q = strider_robot.jacobians(joints, (0, 1, 2))
        S_x, S_q = strider.jacobians(joints)
        # the same lines composed differently: rounding of the leg length (1.8 m) apart
        np.testing.assert_allclose(J_x, S_x, rtol=0, atol=1e-13)
        np.testing.assert_allclose(J_q, S_q, rtol=0, atol=1e-13)
        # legs in another order: the same rows, renumbered
        K_x, K_q = strider_robot.jacobians(joints, ("foot3", "foot1", "foot2"))
        np.testing.assert_array_equal(K_x, J_x[np.r_[6:9, 0:3, 3:6]])
        np.testing.assert_array_equal(K_q, J_q[np.r_[6:9, 0:3, 3:6]])


CONSTRUCTIONS = {
    "generic": lambda: (np.array([[0.1, 0.6, -0.8], [-0.2, 0.5, -0.7], [0.3, 0.7, -0.9]]),
                        build.FLEXURE_AND_KNEE),
    "straight_knees": lambda: (build.straight_knees(), build.FLEXURE_AND_KNEE),
    "case_1": lambda: (build.case_1(), build.FLEXURE_AND_KNEE),
    "case_2b": lambda: (build.case_2b(), build.FLEXURE_AND_KNEE),
    "case_3d": lambda: (build.case_3d_body_plane(), build.FLEXURE_AND_KNEE),
    "case_3c": lambda: (build.case_3c(), build.FLEXURE_AND_KNEE),
    "case_3b": lambda: (build.case_3b(), build.FLEXURE_AND_KNEE),
    "case_4d": lambda: build.case_4d(),
    "case_5b": lambda: (build.case_5b(), build.FLEXURE_AND_KNEE),
    "collinear_feet": lambda: (build.collinear_feet()[0], build.ALL_JOINTS),
}


@pytest.mark.parametrize("name", sorted(CONSTRUCTIONS))
def test_strider_singularity_reports_agree(strider_robot, name):
    joints, active = CONSTRUCTIONS[name]()
    expected = strider.singularity(joints, active)
    report = strider_robot.singularity(joints, [_strider_pair(p) for p in active], (0, 1, 2))
    assert report.rank == expected.rank and report.variety == expected.variety
    assert report.active == tuple(_strider_pair(p) for p in expected.active)
    assert report.circuit == tuple(_strider_pair(p) for p in expected.circuit)
    assert [(tuple(map(_strider_pair, c)), v) for c, v in expected.circuits] == report.circuits
    assert report.fix == (None if expected.fix is None else [_strider_pair(p) for p in expected.fix])
    np.testing.assert_allclose(report.singular_values, expected.singular_values, rtol=0, atol=1e-12)
    assert report.free_twists.shape == expected.free_twists.shape
    if report.free_twists.size:  # the same free-twist space
        np.testing.assert_allclose(report.free_twists @ np.linalg.pinv(expected.free_twists) @ expected.free_twists,
                                   report.free_twists, atol=1e-10)
    assert {leg for leg, _, _ in report.inverse} == {leg - 1 for leg, _ in expected.inverse}
    assert report.singular == expected.singular


def test_straight_knee_is_an_inverse_singularity_of_that_leg():
    robot = Robot(go1_like_robot())
    joints = np.tile([0.1, 0.7, -1.4], (4, 1))
    joints[1, 2] = 0.0  # FR's knee straight: the foot Jacobian is singular
    J_x, J_q = robot.jacobians(joints, (0, 1, 3))
    assert abs(J_q[4]) < 1e-15 and abs(J_q[5]) < 1e-15 and abs(J_q[3]) > 0.01
    report = robot.singularity(joints, np.ones((4, 3), bool), ("FL_foot", "FR_foot", "RR_foot"))
    assert report.inverse == [(1, 1, "leg_singular"), (1, 2, "leg_singular")]
    assert any("FR_foot" in line and "sigma_min / sigma_max" in line for line in report.evidence)
    assert "leg 1 joint 1 (leg_singular)" in str(report)


def test_foot_on_the_first_axis_is_singular(strider_robot):
    th4 = -0.8  # Eq. 5.1 on leg 1: the foot on the rotator axis; leg 2's knee folded
    th3 = math.atan2(0.5 + 1.3 * math.cos(th4), 1.3 * math.sin(th4))
    joints = np.array([[0.3, th3, th4], [0.1, 0.6, math.pi], [0.2, 0.7, -0.9]])
    with pytest.raises(SingularJacobianError) as info:
        strider_robot.jacobians(joints, (0, 1, 2))
    assert info.value.kind == "inverse" and info.value.joints == [(0, 1), (0, 2)]
    J_x, J_q, status = strider_robot.jacobians(joints[None], (0, 1, 2))
    assert status[0] == Status.SINGULAR
    assert np.all(np.isnan(J_x[0, 1:3])) and np.all(np.isfinite(J_x[0, [0, *range(3, 9)]]))
    assert abs(J_q[0, 0]) < 1e-12  # the line along the flexure axis meets the rotator axis at the foot
    report = strider_robot.singularity(joints, np.ones((3, 3), bool), (0, 1, 2))
    assert report.inverse == [(0, 0, "foot_on_axis"), (0, 1, "foot_on_axis"), (0, 2, "foot_on_axis"),
                              (1, 1, "leg_singular"), (1, 2, "leg_singular")]
    assert strider.singularity(joints, build.ALL_JOINTS).inverse == [(1, "rotator_axis"), (2, "knee_folded")]
    assert any("axis of joint(s) [0]" in line for line in report.evidence)
    assert report.rank == np.linalg.matrix_rank(J_x[0][np.isfinite(J_x[0, :, 0])], tol=1e-9)


# --- bad input -------------------------------------------------------------------------------

def test_bad_input_gives_clear_errors():
    robot = Robot(go1_like_robot())
    joints = np.tile([0.1, 0.7, -1.4], (4, 1))
    for stance, message in (((0, 1), "exactly three"), ((0, 1, 1), "distinct"), ("FL_foot", "three legs"),
                            ((0, 1, "nope"), "no leg"), ((0, 1, 7), "index"), (5, "three legs")):
        with pytest.raises(ValueError, match=message):
            robot.jacobians(joints, stance)
    bad = joints.copy()
    bad[0, 1] = np.nan
    with pytest.raises(ValueError, match="finite"):
        robot.jacobians(bad, (0, 1, 2))
    bad[0, 1] = 1e7
    with pytest.raises(ValueError, match="finite"):
        robot.jacobians(bad, (0, 1, 2))
    with pytest.raises(ValueError, match="shape"):
        robot.jacobians(np.zeros((3, 3)), (0, 1, 2))
    with pytest.raises(ValueError, match="numeric"):
        robot.jacobians([["a"] * 3] * 4, (0, 1, 2))
    everything = np.ones((4, 3), bool)
    with pytest.raises(ValueError, match="at least 6"):
        robot.singularity(joints, [(0, 1), (0, 2), (1, 1), (1, 2), (2, 1)], (0, 1, 2))
    with pytest.raises(ValueError, match="not in the stance"):
        robot.singularity(joints, [(3, 1)] + [(l, j) for l in range(3) for j in (1, 2)], (0, 1, 2))
    with pytest.raises(ValueError, match="joint must be 0, 1 or 2"):
        robot.singularity(joints, [(0, 3)] + [(l, j) for l in range(3) for j in (1, 2)], (0, 1, 2))
    with pytest.raises(ValueError, match="twice"):
        robot.singularity(joints, [(0, 1)] + [(l, j) for l in range(3) for j in (1, 2)], (0, 1, 2))
    with pytest.raises(ValueError, match="mask"):
        robot.singularity(joints, np.ones((3, 3), bool), (0, 1, 2))
    with pytest.raises(ValueError, match="tolerance"):
        robot.singularity(joints, everything, (0, 1, 2), tolerance=0.0)
    with pytest.raises(ValueError, match="one configuration"):
        robot.singularity(joints[None], everything, (0, 1, 2))
    bad[0, 1] = np.inf
    with pytest.raises(ValueError, match="finite"):
        robot.singularity(bad, everything, (0, 1, 2))


def test_python_constant_matches_the_header():
    header = (ROOT / "generated" / "parloco_stance_jacobian.h").read_text()
    value = re.search(r"#define PARLOCO_STANCE_JACOBIAN_FOOT_ON_AXIS (\S+)", header).group(1)
    assert float(value) == FOOT_ON_AXIS


def test_c_entry_points_refuse_null_and_non_finite_models():
    from parloco_gen._arrays import double_ptr, int_ptr
    from parloco_gen._core import ffi, lib

    robot = Robot(go1_like_robot())
    poe = np.ascontiguousarray(np.concatenate([leg._poe for leg in robot.legs[:3]]))
    model = np.empty(lib.PARLOCO_STANCE_JACOBIAN_MODEL_SIZE)
    assert lib.parloco_stance_jacobian_model(double_ptr(poe), ffi.NULL, double_ptr(model)) == Status.OK
    bad_poe = poe.copy()
    bad_poe[30] = np.inf
    assert lib.parloco_stance_jacobian_model(double_ptr(bad_poe), ffi.NULL, double_ptr(np.empty_like(model))) \
        == Status.BAD_INPUT
    assert lib.parloco_stance_jacobian_model(double_ptr(poe), double_ptr(np.array([1.0, 0.0, 1.0])),
                                             double_ptr(np.empty_like(model))) == Status.BAD_INPUT
    joints = np.ascontiguousarray(np.tile([0.1, 0.7, -1.4], 3))
    J_x, J_q = np.zeros(54), np.zeros(9)
    assert lib.parloco_stance_jacobians(double_ptr(model), double_ptr(joints), double_ptr(J_x),
                                        double_ptr(J_q)) == Status.OK
    assert lib.parloco_stance_jacobians(ffi.NULL, double_ptr(joints), double_ptr(J_x),
                                        double_ptr(J_q)) == Status.BAD_INPUT
    assert np.all(np.isnan(J_x)) and np.all(np.isnan(J_q))
    assert lib.parloco_stance_jacobians(double_ptr(model), ffi.NULL, double_ptr(J_x),
                                        double_ptr(J_q)) == Status.BAD_INPUT
    assert lib.parloco_stance_jacobians(double_ptr(model), double_ptr(joints), ffi.NULL,
                                        double_ptr(J_q)) == Status.BAD_INPUT
    bad = model.copy()
    bad[-1] = 0.0  # not a model written by parloco_stance_jacobian_model (its tag)
    assert lib.parloco_stance_jacobians(double_ptr(bad), double_ptr(joints), double_ptr(J_x),
                                        double_ptr(J_q)) == Status.BAD_INPUT
    status = np.zeros(1, dtype=np.intc)
    assert lib.parloco_stance_jacobians_batch(1, double_ptr(bad), double_ptr(joints), 9, double_ptr(J_x),
                                              double_ptr(J_q), int_ptr(status)) == Status.BAD_INPUT
    assert lib.parloco_stance_jacobians_batch(1, double_ptr(model), double_ptr(joints), 9, double_ptr(J_x),
                                              double_ptr(J_q), ffi.NULL) == Status.BAD_INPUT
    # NULL outputs are refused even for an empty batch; stride 0 broadcasts one configuration
    assert lib.parloco_stance_jacobians_batch(0, double_ptr(model), double_ptr(joints), 9, ffi.NULL,
                                              ffi.NULL, ffi.NULL) == Status.BAD_INPUT
    many_x, many_q, many_status = np.zeros((2, 54)), np.zeros((2, 9)), np.zeros(2, dtype=np.intc)
    assert lib.parloco_stance_jacobians_batch(2, double_ptr(model), double_ptr(joints), 0, double_ptr(many_x),
                                              double_ptr(many_q), int_ptr(many_status)) == Status.OK
    np.testing.assert_array_equal(many_x[0], many_x[1])
    assert list(many_status) == [Status.OK, Status.OK]
