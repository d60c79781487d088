"""Reliability under bad input (issue 8): every public function of parloco_gen, adversarial inputs.

One contract for every call: it returns, raises a documented error (ValueError or a subclass:
UnreachableError, SingularJacobianError) or warns SingularConfigurationWarning — never another
exception, a hang (each call has a time limit), a numpy RuntimeWarning (an overflow or invalid
operation in the Python layer is a silent NaN path) or a NaN/inf result without a status.
Batched calls may return NaN only for items whose status says so.

Inputs: NaN, +-inf, +-0, denormals, 1e300, DBL_MAX, exact multiples of pi/2, zero, negative,
denormal and huge link lengths, wrong shapes and types, unreachable and singular
configurations (theta4 = 0 or pi, a foot on its rotator axis, the foot on the flexure joint),
degenerate base triangles (collinear or coincident feet) and near-double roots of the 2-2-2
polynomial (a forward singularity, perturbed). Example counts follow the hypothesis profile of
tests/conftest.py (PARLOCO_HYPOTHESIS_EXAMPLES); the number of calls made is written to
build/reliability/python_calls.json for the issue report.
"""
from __future__ import annotations

import json
import math
import os
import signal
import sys
import tempfile
import warnings
from contextlib import contextmanager
from pathlib import Path

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

import strider_constructions as build
from parloco_gen import SingularConfigurationWarning, Status, UnreachableError, cli, strider

ROOT = Path(__file__).resolve().parents[1]
DBL_MAX = sys.float_info.max
SPECIAL = [math.nan, math.inf, -math.inf, 0.0, -0.0, 5e-324, 1e-310, 1e-300, 1e300, -1e300,
           DBL_MAX, -DBL_MAX, math.pi, -math.pi, math.pi / 2, 1e-12, -1e-12]
GOOD = strider.Geometry()
EQUAL_LINKS = strider.Geometry(L3=0.9, L4=0.9)
TIME_LIMIT = 20.0  # seconds per call: far above any legitimate call, a hang fails the test
CALLS = {"calls": 0, "documented_errors": 0, "statuses_or_warnings": 0}
VALID_MASKS = [m for m in (np.array([(bits >> k) & 1 for k in range(9)], bool).reshape(3, 3)
                           for bits in range(512)) if m.sum() >= 6 and m.any(axis=1).all()]
assert len(VALID_MASKS) == 127


@pytest.fixture(scope="module", autouse=True)
def _report_call_counts():
    yield
    out = ROOT / "build" / "reliability"
    out.mkdir(parents=True, exist_ok=True)
    (out / "python_calls.json").write_text(json.dumps(CALLS, indent=2, sort_keys=True) + "\n")


# ---------------------------------------------------------------------------------------
# The contract
# ---------------------------------------------------------------------------------------

@contextmanager
def _time_limit(seconds: float):
    def _hang(signum, frame):
        raise TimeoutError(f"call did not return within {seconds} s (a hang)")

    previous = signal.signal(signal.SIGALRM, _hang)
    signal.setitimer(signal.ITIMER_REAL, seconds)
    try:
        yield
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, previous)


class Outcome:
    """What one call did: ``value`` (None after an error), ``error``, ``warned``."""

    def __init__(self, value=None, error=None, warned=False):
        self.value, self.error, self.warned = value, error, warned

    @property
    def ok(self) -> bool:
        return self.error is None


def call(fn, *args, **kwargs) -> Outcome:
    """Run ``fn`` under the contract; a forbidden outcome fails the test right here."""
    CALLS["calls"] += 1
    with warnings.catch_warnings(record=True) as caught, _time_limit(TIME_LIMIT):
        warnings.simplefilter("always")
        try:
            with np.errstate(over="warn", invalid="warn", divide="warn", under="ignore"):
                value = fn(*args, **kwargs)
        except ValueError as exc:  # the documented errors, all ValueError subclasses
            CALLS["documented_errors"] += 1
            assert str(exc), f"{fn.__name__}: an error must say what is wrong"
            outcome = Outcome(error=exc)
        else:
            outcome = Outcome(value=value)
    numeric = [w for w in caught if issubclass(w.category, RuntimeWarning)]
    assert not numeric, f"{fn.__name__}: numpy warned {numeric[0].message} (a silent NaN path)"
    outcome.warned = any(issubclass(w.category, SingularConfigurationWarning) for w in caught)
    others = [w for w in caught if not issubclass(w.category, SingularConfigurationWarning)]
    assert not others, f"{fn.__name__}: unexpected warning {others[0].message}"
    if outcome.warned:
        CALLS["statuses_or_warnings"] += 1
    return outcome


def finite(*arrays) -> bool:
    return all(np.all(np.isfinite(np.asarray(a, dtype=float))) for a in arrays)


def assert_batch(values, status, nan_statuses, finite_statuses=(Status.OK,)):
    """Items whose status is in ``finite_statuses`` are finite; NaN only for ``nan_statuses``."""
    status = np.asarray(status)
    assert set(np.unique(status)) <= {int(s) for s in Status}, status
    CALLS["statuses_or_warnings"] += int(np.sum(status != Status.OK))
    flat = np.asarray(values).reshape(status.size, -1)
    for item, s in zip(flat, status.ravel()):
        if s in [int(x) for x in finite_statuses]:
            assert finite(item), f"status {Status(s).name} with non-finite values {item}"
        elif not finite(item):
            assert s in [int(x) for x in nan_statuses], f"NaN under status {Status(s).name}"


def wrapped(a):
    return np.angle(np.exp(1j * np.asarray(a, dtype=float)))


# ---------------------------------------------------------------------------------------
# Strategies
# ---------------------------------------------------------------------------------------

number = st.one_of(st.sampled_from(SPECIAL), st.floats(-4.0, 4.0))
plain = st.floats(-1.0, 1.0)


def array_of(shape, elements=number):
    size = int(np.prod(shape))
    return st.lists(elements, min_size=size, max_size=size).map(
        lambda v: np.array(v, dtype=float).reshape(shape))


@st.composite
def spoiled(draw, base: np.ndarray, chance: float = 0.5):
    """``base`` with (maybe) some entries replaced by adversarial numbers."""
    out = np.array(base, dtype=float, copy=True)
    if draw(st.floats(0, 1)) < chance:
        for _ in range(draw(st.integers(1, 3))):
            out.flat[draw(st.integers(0, out.size - 1))] = draw(number)
    return out


@st.composite
def realistic_joints(draw):
    rows = [[draw(st.floats(-1.0, 1.0)), draw(st.floats(0.2, 1.2)), draw(st.floats(-2.0, -0.3))]
            for _ in range(3)]
    return np.array(rows)


@st.composite
def poses(draw):
    """A rigid body pose near the prototype's stance, or spoiled, or 16 arbitrary numbers."""
    kind = draw(st.integers(0, 3))
    if kind == 0:
        return draw(array_of((4, 4)))
    pose = strider.body_pose(draw(st.floats(-0.5, 0.5)), draw(st.floats(-0.5, 0.5)),
                             draw(st.floats(-math.pi, math.pi)),
                             [draw(st.floats(-0.3, 0.3)), draw(st.floats(-0.3, 0.3)),
                              draw(st.floats(0.8, 1.7))])
    return draw(spoiled(pose)) if kind == 1 else pose


@st.composite
def geometries(draw):
    """The prototype, another robot of the family, or adversarial per-leg values."""
    kind = draw(st.integers(0, 4))
    if kind == 0:
        return GOOD
    if kind == 1:
        return EQUAL_LINKS
    fields = {}
    for name, low, high in (("L0", 0.0, 0.3), ("L1", 0.0, 0.2), ("L2", 0.0, 0.3),
                            ("L3", 0.1, 1.5), ("L4", 0.1, 1.5), ("theta1", -0.5, 0.5)):
        if kind == 2 or draw(st.booleans()):
            fields[name] = draw(st.floats(low, high))
        if kind == 4 and draw(st.booleans()):
            fields[name] = draw(st.one_of(number, array_of((3,)), st.just("0.5"), st.just([1.0, 2.0])))
    outcome = call(strider.Geometry, **fields)
    assume(outcome.ok)
    return outcome.value


def reachable_feet(joints, pose, geometry=None):
    return strider.feet_from_joints(joints, pose, geometry)


branch = st.one_of(st.sampled_from(["down", "up", "normal", "flipped"]),
                   st.lists(st.sampled_from(["down", "up", "normal", "flipped", "x"]), min_size=2,
                            max_size=4),
                   st.sampled_from([None, 1, -1, "", "DOWN"]))


# ---------------------------------------------------------------------------------------
# Geometry, body pose, feet, leg frames
# ---------------------------------------------------------------------------------------

@given(st.dictionaries(st.sampled_from(["L0", "L1", "L2", "L3", "L4", "theta1", "leg_angles"]),
                       st.one_of(number, array_of((3,)), array_of((2,)), st.just("abc"),
                                 st.just(None), st.just([[1.0]]))))
def test_geometry_is_valid_or_a_value_error(fields):
    outcome = call(strider.Geometry, **fields)
    if outcome.ok:
        geometry = outcome.value
        assert finite(geometry.model()), "an accepted geometry has a finite model"
        table = geometry.per_leg()
        assert np.all(table[:, 3:5] > 0) and np.all(table[:, :3] >= 0)
        assert np.all(table[:, :5] <= strider.MAX_LENGTH)


@given(number, number, number, st.one_of(array_of((3,)), array_of((2, 3)), array_of((4,))))
def test_body_pose(roll, pitch, yaw, position):
    outcome = call(strider.body_pose, roll, pitch, yaw, position)
    if outcome.ok:
        pose = outcome.value
        assert finite(pose)
        if max(abs(roll), abs(pitch), abs(yaw)) <= 1e6:
            for p in pose.reshape(-1, 4, 4):
                assert np.allclose(p[:3, :3].T @ p[:3, :3], np.eye(3), atol=1e-12)
    else:
        assert not finite([roll, pitch, yaw], position) or np.shape(position)[-1] != 3


@given(st.one_of(realistic_joints().flatmap(spoiled), array_of((3, 3)), array_of((2, 3, 3)),
                 array_of((3,))), poses(), geometries())
def test_feet_from_joints(joints, pose, geometry):
    outcome = call(strider.feet_from_joints, joints, pose, geometry)
    if not outcome.ok:
        return
    if isinstance(outcome.value, tuple):
        feet, status = outcome.value
        assert_batch(feet, status, nan_statuses=(Status.BAD_INPUT,))
    else:
        assert finite(outcome.value)


@given(st.one_of(realistic_joints().flatmap(spoiled), array_of((3, 3)), array_of((3, 2))),
       geometries())
def test_leg_frames(joints, geometry):
    outcome = call(strider.leg_frames, joints, geometry)
    if outcome.ok:
        frames = outcome.value
        assert frames.shape == (3, 5, 4, 4) and finite(frames)


# ---------------------------------------------------------------------------------------
# Inverse displacement
# ---------------------------------------------------------------------------------------

@st.composite
def ik_problems(draw):
    """(pose, feet): reachable feet (from joints), spoiled ones, or anywhere."""
    pose = draw(poses())
    kind = draw(st.integers(0, 3))
    if kind == 0:
        return pose, draw(array_of((3, 3)))
    with np.errstate(all="ignore"):
        good_pose = pose if finite(pose) and abs(np.linalg.det(pose[:3, :3]) - 1) < 1e-9 \
            and np.allclose(pose[:3, :3].T @ pose[:3, :3], np.eye(3), atol=1e-10) \
            and np.allclose(pose[3], [0, 0, 0, 1]) else np.eye(4)
    joints = draw(realistic_joints())
    if kind == 3:  # exact singular values: straight or folded knee, rotator at pi/2 multiples
        joints[draw(st.integers(0, 2)), 2] = draw(st.sampled_from([0.0, math.pi, -math.pi]))
    feet = reachable_feet(joints, good_pose)
    if kind == 2:
        feet = draw(spoiled(feet, chance=1.0))
    return good_pose, feet


@given(ik_problems(), geometries(), branch, branch)
def test_inverse_displacement(problem, geometry, knee, rotator):
    pose, feet = problem
    outcome = call(strider.inverse_displacement, pose, feet, geometry, knee=knee, rotator=rotator)
    if not outcome.ok:
        if isinstance(outcome.error, UnreachableError):
            assert outcome.error.leg in (1, 2, 3)
        return
    joints = outcome.value
    assert finite(joints) and np.all(joints > -math.pi) and np.all(joints <= math.pi)
    back = strider.feet_from_joints(joints, pose, geometry)
    scale = 1.0 + np.max(np.abs(feet)) + np.max(np.abs(pose[:3, 3]))
    assert np.max(np.abs(back - feet)) <= 1e-6 * scale  # the joints reach the target


@given(st.lists(ik_problems(), min_size=1, max_size=4), geometries())
def test_inverse_displacement_batch(problems, geometry):
    poses_ = np.array([p for p, _ in problems])
    feet = np.array([f for _, f in problems])
    outcome = call(strider.inverse_displacement, poses_, feet, geometry)
    if outcome.ok:
        joints, status = outcome.value
        assert_batch(joints, status, nan_statuses=(Status.BAD_INPUT, Status.UNREACHABLE),
                     finite_statuses=(Status.OK, Status.SINGULAR))


def test_inverse_displacement_unreachable_and_singular_cases():
    pose = strider.body_pose(0.0, 0.0, 0.0, [0.0, 0.0, 5.0])  # body 5 m above the feet
    feet = [[0.716, 0, 0], [-0.358, 0.62, 0], [-0.358, -0.62, 0]]
    with pytest.raises(UnreachableError) as info:
        strider.inverse_displacement(pose, feet)
    assert info.value.leg == 1
    joints, status = strider.inverse_displacement(np.array([pose, np.eye(4)]), np.array([feet, feet]))
    assert status[0] == Status.UNREACHABLE and np.all(np.isnan(joints[0]))
    # A foot on the rotator axis (Eq. 5.1): theta2 is arbitrary, warned, still exact.
    point, axis = build.rotator_axis(1)
    on_axis = np.array(strider.leg_frames(np.zeros((3, 3)))[:, 4, :3, 3])
    on_axis[0] = point + 0.9 * axis
    outcome = call(strider.inverse_displacement, np.eye(4), on_axis)
    assert outcome.ok and outcome.warned
    assert np.allclose(strider.feet_from_joints(outcome.value, np.eye(4)), on_axis, atol=1e-12)
    # Straight and folded knees (Eq. 5.2), exactly.
    for knee in (0.0, math.pi):
        joints = np.array([[0.2, 0.6, knee], [0.1, 0.5, -1.0], [-0.1, 0.7, -1.2]])
        feet = strider.feet_from_joints(joints, np.eye(4))
        back = call(strider.inverse_displacement, np.eye(4), feet)
        assert back.ok
        assert np.allclose(strider.feet_from_joints(back.value, np.eye(4)), feet, atol=1e-9)


# ---------------------------------------------------------------------------------------
# Forward displacement, the 2-2-2 polynomial, fault detection
# ---------------------------------------------------------------------------------------

def base_sides_of(joints, geometry=None):
    feet = strider.leg_frames(np.nan_to_num(joints), geometry)[:, 4, :3, 3]
    return [float(np.linalg.norm(feet[i] - feet[(i + 1) % 3])) for i in range(3)]


@st.composite
def fk_problems(draw):
    joints = draw(st.one_of(realistic_joints(), array_of((3, 3))))
    mask = draw(st.one_of(st.sampled_from(VALID_MASKS),
                          st.lists(st.booleans(), min_size=9, max_size=9).map(
                              lambda v: np.array(v).reshape(3, 3)),
                          st.just([[1, 1], [1, 1]]), st.just("all")))
    kind = draw(st.integers(0, 4))
    if kind == 0:
        sides = base_sides_of(joints)
    elif kind == 1:
        sides = list(draw(spoiled(np.array(base_sides_of(joints)), chance=1.0)))
    elif kind == 2:
        sides = None
    elif kind == 3:  # degenerate base: collinear (d, d, 2d) or coincident feet (0, d, d)
        d = draw(st.floats(0.1, 1.0))
        sides = draw(st.sampled_from([[d, d, 2 * d], [0.0, d, d], [d, d, 2 * d * (1 - 1e-12)],
                                      [d, d, 1e-13]]))
    else:
        sides = draw(st.one_of(array_of((3,)), st.just("abc"), array_of((2,))))
    tolerance = draw(st.one_of(st.just(1e-6), number))
    return joints, mask, sides, tolerance


def check_fk_result(result, joints, sides, tolerance):
    assert isinstance(result.status, Status)
    if result.status != Status.OK:
        CALLS["statuses_or_warnings"] += 1
    assert result.status in (Status.OK, Status.NO_SOLUTION, Status.SINGULAR,
                             Status.NO_CONVERGENCE), result.status
    assert (result.status == Status.OK) <= (len(result.solutions) >= 1)
    assert not math.isnan(result.closest)
    if result.solutions:
        assert math.isfinite(result.closest)
    mask = result.sensed
    for solution in result.solutions:
        assert finite(solution.pose, solution.joints, solution.feet, solution.residual)
        R = solution.pose[:3, :3]
        assert np.allclose(R.T @ R, np.eye(3), atol=1e-9)
        if sides is not None and result.case == "2-2-2":  # the one case without least squares
            assert solution.residual <= tolerance
        assert solution.residual >= result.closest
        assert np.all(np.abs(wrapped(solution.joints[mask] - joints[mask])) <= 1e-6)
        assert np.allclose(solution.pose, result.poses[solution.pose_index], atol=1e-7)
    assert result.consistent == (bool(result.solutions) and result.closest <= tolerance)
    assert sorted({s.pose_index for s in result.solutions}) == list(range(len(result.poses)))


@given(fk_problems(), geometries())
def test_forward_displacement(problem, geometry):
    joints, mask, sides, tolerance = problem
    outcome = call(strider.forward_displacement, joints, mask, geometry, sides, tolerance)
    if outcome.ok:
        check_fk_result(outcome.value, np.asarray(joints), sides, tolerance)


@given(st.lists(realistic_joints().flatmap(spoiled), min_size=1, max_size=3),
       st.sampled_from(VALID_MASKS))
def test_forward_displacement_batch(readings, mask):
    joints = np.array(readings)
    sides = base_sides_of(readings[0])
    outcome = call(strider.forward_displacement, joints, mask, None, sides)
    if not outcome.ok:
        return
    batch = outcome.value
    for k in range(len(readings)):
        result = batch.result(k)
        sensed = joints[k][mask]
        if not (np.isfinite(sensed).all() and np.all(np.abs(sensed) <= 1e6)):
            # a bad item is flagged, not raised, and has no solutions (its neighbours are solved)
            assert result.status == Status.BAD_INPUT and batch.count[k] == 0
            CALLS["statuses_or_warnings"] += 1
            continue
        check_fk_result(result, joints[k], sides, 1e-6)
        n = int(batch.count[k])
        assert finite(batch.poses[k, :n], batch.joints[k, :n], batch.feet[k, :n])


@given(st.one_of(realistic_joints(), array_of((3, 3))),
       st.one_of(st.lists(st.integers(-1, 3), min_size=3, max_size=3), st.just([0, 1])),
       st.one_of(array_of((3,), st.floats(0.1, 2.0)), array_of((3,))), number)
def test_fk_polynomial(joints, unsensed, sides, offset):
    outcome = call(strider.fk_polynomial, joints, unsensed, None, sides, offset)
    if outcome.ok:
        assert outcome.value.shape == (17,) and finite(outcome.value)


@given(st.one_of(realistic_joints().flatmap(spoiled), array_of((3, 3))),
       st.one_of(st.none(), array_of((3,), st.floats(0.1, 2.0)), array_of((3,))),
       st.one_of(st.just(1e-6), number), st.booleans())
@settings(max_examples=max(10, settings().max_examples // 4))  # up to 3 FK solves a call
def test_detect_sensor_faults(joints, sides, tol, consistent):
    if consistent and finite(joints):
        sides = base_sides_of(joints)
    outcome = call(strider.detect_sensor_faults, joints, None, sides, tol)
    if outcome.ok:
        report = outcome.value
        assert report.status in ("ok", "sensor", "leg", "multiple_legs")
        assert finite(report.side_errors)
        for feet in report.solution_sets.values():
            assert finite(feet)


@given(st.sampled_from(VALID_MASKS), st.floats(-1e-5, 1e-5), st.sampled_from(
    [(0.0, 0.0, 1.0), (0.2, 0.1, 1.0), (0.5, -0.3, 1.0)]))
@settings(max_examples=max(10, settings().max_examples // 4))
def test_forward_displacement_near_a_double_root(mask, epsilon, direction):
    """At a forward singularity two assembly modes meet (a double root of the 2-2-2
    polynomial when flexure and knee are sensed); nearby, a near-double root. The true
    configuration must be among the solutions (to the sqrt(eps) a double root allows) or the
    status must say why not."""
    joints = build.case_5b(direction)
    joints[0, 2] += epsilon
    sensed = mask if epsilon > 0 else np.array([[0, 1, 1]] * 3, bool)
    result = call(strider.forward_displacement, joints, sensed, None, base_sides_of(joints)).value
    check_fk_result(result, joints, base_sides_of(joints), 1e-6)
    errors = [np.max(np.abs(wrapped(s.joints - joints))) for s in result.solutions]
    if result.status == Status.OK:
        assert min(errors) <= 1e-6, (result.status, sorted(errors)[:3])


@pytest.mark.parametrize("sides", [[0.5, 0.5, 1.0], [0.0, 0.7, 0.7], [1.0, 1.0, 3.0]])
def test_degenerate_base_triangles_are_value_errors(sides):
    joints = build.straight_knees()
    mask = np.array([[0, 1, 1]] * 3, bool)
    with pytest.raises(ValueError, match="triangle|positive"):
        strider.forward_displacement(joints, mask, base_sides=sides)
    with pytest.raises(ValueError, match="triangle|positive"):
        strider.detect_sensor_faults(joints, base_sides=sides)


@pytest.mark.parametrize("stretch", [0.0, 1e-14, 1e-9])
def test_collinear_feet_are_flagged_not_solved(stretch):
    """Feet on one line: the base sides are not a triangle (a ValueError) or, when d12 is a
    hair shorter than d23 + d31 (height ~1e-7 m for 1e-14), the frame of Eqs. 2.9-2.11 does
    not exist (SINGULAR, nothing written). At 1e-9 (height 2e-5 m) the triangle is thin but
    real: solutions are written and must be right."""
    joints, _, _ = build.collinear_feet()
    sides = base_sides_of(joints)
    sides[0] *= 1.0 - stretch
    for mask in (np.ones((3, 3), bool), np.array([[0, 1, 1]] * 3, bool)):
        outcome = call(strider.forward_displacement, joints, mask, None, sides)
        if not outcome.ok:
            assert stretch == 0.0 and "triangle" in str(outcome.error)
            continue
        check_fk_result(outcome.value, joints, sides, 1e-6)
        if stretch < 1e-12:
            assert outcome.value.status in (Status.SINGULAR, Status.NO_SOLUTION)
            assert not outcome.value.solutions


# ---------------------------------------------------------------------------------------
# Instantaneous kinematics and singularities
# ---------------------------------------------------------------------------------------

active_masks = st.one_of(
    st.sampled_from(VALID_MASKS),
    st.lists(st.booleans(), min_size=9, max_size=9).map(lambda v: np.array(v).reshape(3, 3)),
    st.just(build.FLEXURE_AND_KNEE), st.just([(1, 2), (1, 2), (2, 3), (2, 4), (3, 3), (3, 4)]),
    st.just([(0, 5)]), st.just("all"), st.just([[0.5] * 3] * 3), array_of((3, 3)))

singular_joints = st.sampled_from([build.straight_knees(), build.case_5b(), build.case_3c(),
                                   np.array([[0.1, 0.6, math.pi]] * 3), np.zeros((3, 3))])
any_joints = st.one_of(realistic_joints().flatmap(spoiled), array_of((3, 3)), singular_joints,
                       array_of((2, 3, 3), plain))


@given(any_joints, geometries())
def test_jacobians(joints, geometry):
    outcome = call(strider.jacobians, joints, geometry)
    if not outcome.ok:
        return
    if len(outcome.value) == 3:
        J_x, J_q, status = outcome.value
        assert_batch(np.concatenate([J_x.reshape(len(status), -1), J_q.reshape(len(status), -1)], 1),
                     status, nan_statuses=(Status.SINGULAR, Status.BAD_INPUT))
    else:
        J_x, J_q = outcome.value
        assert finite(J_x, J_q)
        assert np.allclose(np.linalg.norm(J_x[:, 3:], axis=1), 1.0, atol=1e-9)


@given(any_joints, geometries())
def test_joint_screws(joints, geometry):
    outcome = call(strider.joint_screws, joints, geometry)
    if outcome.ok:
        assert finite(outcome.value)


@given(st.one_of(array_of((6,)), array_of((6,), plain), array_of((2, 6), plain)), any_joints,
       geometries(), st.sampled_from(["body", "global", "world"]), st.one_of(st.none(), poses()),
       st.booleans())
def test_joint_rates(twist, joints, geometry, frame, pose, passive):
    outcome = call(strider.joint_rates, twist, joints, geometry, frame, pose, passive)
    if not outcome.ok:
        return
    value = outcome.value
    if isinstance(value, tuple) and np.ndim(value[-1]) >= 1 and value[-1].dtype.kind == "i":
        status = value[-1]
        for array in value[:-1]:
            assert_batch(array, status, nan_statuses=(Status.SINGULAR, Status.BAD_INPUT))
    else:
        for array in (value if passive else (value,)):
            assert finite(array)


@given(st.one_of(array_of((3, 3)), array_of((3, 3), plain)), active_masks, any_joints,
       geometries(), st.sampled_from(["body", "global"]), st.one_of(st.none(), poses()))
def test_body_twist(rates, active, joints, geometry, frame, pose):
    outcome = call(strider.body_twist, rates, active, joints, geometry, frame, pose)
    if not outcome.ok:
        return
    if len(outcome.value) == 3:
        twist, residual, status = outcome.value
        assert_batch(np.concatenate([twist.reshape(status.size, -1), residual.reshape(status.size, 1)], 1),
                     status, nan_statuses=(Status.SINGULAR, Status.BAD_INPUT))
    else:
        twist, residual = outcome.value
        assert finite(twist, residual) and residual >= 0


@given(any_joints, active_masks, geometries(), st.one_of(st.just(1e-9), number))
def test_conditioning(joints, active, geometry, tolerance):
    outcome = call(strider.conditioning, joints, active, geometry, tolerance)
    if not outcome.ok:
        return
    report = outcome.value
    values = np.stack([np.asarray(getattr(report, f), float) for f in
                       ("sigma_min", "sigma_max", "inverse_condition", "jq_min")], -1)
    status = np.asarray(report.status)
    if status.ndim == 0:
        assert finite(values)  # a single call raises rather than return NaN
        assert report.status in (Status.OK, Status.SINGULAR)
    else:
        assert_batch(values, status, nan_statuses=(Status.SINGULAR, Status.BAD_INPUT))


@given(st.one_of(realistic_joints(), singular_joints, array_of((3, 3))), active_masks,
       st.one_of(st.just(1e-9), number))
@settings(max_examples=max(10, settings().max_examples // 4))  # line-geometry classification
def test_singularity(joints, active, tolerance):
    outcome = call(strider.singularity, joints, active, None, tolerance)
    if outcome.ok:
        report = outcome.value
        assert 0 <= report.rank <= 6
        assert finite(report.free_twists, report.singular_values)
        assert report.free_twists.shape == (6 - report.rank, 6)
        assert str(report)


@given(active_masks, st.integers(0, 9))
def test_active_mask(active, minimum):
    outcome = call(strider.active_mask, active, minimum)
    if outcome.ok:
        mask = outcome.value
        assert mask.shape == (9,) and set(np.unique(mask)) <= {0, 1} and mask.sum() >= minimum


@given(st.one_of(st.sampled_from(VALID_MASKS), st.just("x"), st.just([[1, 1], [1, 1]]),
                 array_of((3, 3))))
def test_case_name(mask):
    outcome = call(strider.case_name, mask)
    if outcome.ok:
        assert len(outcome.value) == 5


def test_mobility():
    assert strider.mobility() == 6


# ---------------------------------------------------------------------------------------
# The command line: one line naming the field, exit 1 or 2, never a traceback
# ---------------------------------------------------------------------------------------

json_values = st.one_of(number.filter(math.isfinite), st.just("abc"), st.none(), st.booleans(),
                        st.lists(number.filter(math.isfinite), max_size=10),
                        st.dictionaries(st.sampled_from(["L3", "L4", "x"]), number.filter(math.isfinite),
                                        max_size=2))


@given(st.sampled_from(["ik", "fk", "jacobian", "singularity", "faults"]),
       st.dictionaries(st.sampled_from(["pose", "feet", "joints", "unsensed", "base_sides",
                                        "tolerance", "active", "knee", "rotator", "degrees",
                                        "geometry"]), json_values))
@settings(max_examples=max(10, settings().max_examples // 4))
def test_cli_reports_bad_input_without_a_traceback(command, data):
    with tempfile.TemporaryDirectory() as folder:
        path = os.path.join(folder, "case.json")
        with open(path, "w", encoding="utf-8") as handle:
            json.dump(data, handle)
        import contextlib
        import io

        out, err = io.StringIO(), io.StringIO()
        with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
            try:
                code = call(cli.main, ["strider", command, "--input", path, "--json"]).value
            except SystemExit as exc:  # argparse
                code = exc.code
        assert code in (0, 1, 2), (code, err.getvalue())
        if code:
            assert len(err.getvalue().strip().splitlines()) == 1, err.getvalue()


# ---------------------------------------------------------------------------------------
# Derivation changes made for the embedded target
# ---------------------------------------------------------------------------------------

def test_torus_polynomial_structured_form_equals_the_half_angle_expansion():
    """derive emits the 3-3-1 torus polynomial as polynomial arithmetic in t (a small stack
    frame on every compiler); it must be the same polynomial as the half-angle expansion."""
    import sympy as sp

    from derive.robots.strider_fk import torus_polynomial

    _, structured = torus_polynomial()
    _, expanded = torus_polynomial(expanded=True)
    assert len(structured) == len(expanded) == 9
    for k, (a, b) in enumerate(zip(structured, expanded)):
        assert sp.expand(a - b) == 0, f"coefficient of t^{k}"


def test_status_members_spelled_for_type_checkers_match_the_compiled_enum():
    import inspect

    from parloco_gen import _errors
    from parloco_gen._core import ffi

    compiled = {name.replace("PARLOCO_", ""): value
                for value, name in ffi.typeof("enum parloco_status").elements.items()}
    assert {s.name: int(s) for s in Status} == compiled
    source = inspect.getsource(_errors)
    for name, value in compiled.items():
        assert f"        {name} = {value}\n" in source, f"TYPE_CHECKING Status lacks {name}"
