"""Reliability under bad input (issue 8) for parloco_gen.impass: the contract of
test_reliability.py (a result, a ValueError subclass or a SingularConfigurationWarning; never
another exception, a hang, a numpy RuntimeWarning or a NaN without a status) over the Ch. 7-9
API, with Table 9.1's geometry, other robots, adversarial numbers, both "1-1" contact cases,
spokes at 0 or equal, the phi = +-60 deg singularity of Eq. 7.14 and the ends of the hub's arc.
"""
from __future__ import annotations

import dataclasses
import json
import math
from pathlib import Path

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from parloco_gen import Status, UnreachableError, impass
from test_reliability import CALLS, array_of, call, finite, number

GOOD = impass.Geometry()


@pytest.fixture(scope="module", autouse=True)
def _report_call_counts():
    before = dict(CALLS)
    yield
    out = Path(__file__).resolve().parents[1] / "build" / "reliability"
    out.mkdir(parents=True, exist_ok=True)
    mine = {k: CALLS[k] - before.get(k, 0) for k in CALLS}
    (out / "python_calls_impass.json").write_text(json.dumps(mine, indent=2, sort_keys=True) + "\n")
POSITIVE = st.one_of(st.floats(0.5, 40.0), st.sampled_from([5e-324, 1e-300, 1e300, math.inf, 0.0, -1.0]))
SIXTY = math.pi / 3


def no_silent_nan(value, path="result"):
    """Every float in a result (dataclass fields, tuples, arrays) is finite, except fields
    that are statuses, flags or documented bounds (-inf threshold of phi_range_bounds)."""
    skip = ("status", "three_piece_threshold", "alternate")
    if dataclasses.is_dataclass(value) and not isinstance(value, type):
        for f in dataclasses.fields(value):
            if f.name not in skip:
                no_silent_nan(getattr(value, f.name), f"{path}.{f.name}")
    elif hasattr(value, "_fields") and not isinstance(value, type):  # a NamedTuple or a LazyRecord
        for name in value._fields:
            if name not in skip:
                no_silent_nan(getattr(value, name), f"{path}.{name}")
    elif isinstance(value, (tuple, list)):
        for k, item in enumerate(value):
            no_silent_nan(item, f"{path}[{k}]")
    elif isinstance(value, (float, np.floating)):
        assert math.isfinite(value), f"{path} = {value} without a status"
    elif isinstance(value, np.ndarray) and value.dtype.kind == "f":
        assert np.all(np.isfinite(value)), f"{path} has NaN/inf without a status"


@st.composite
def geometries(draw):
    kind = draw(st.integers(0, 3))
    if kind == 0:
        return GOOD
    fields = dict(axle_length=draw(st.floats(5, 30)), tail_center=(0.0, draw(st.floats(-50, -10)),
                                                                     draw(st.floats(-5, 25))),
                  tail_radius=draw(st.floats(5, 40)), spoke_length=draw(st.floats(10, 40)))
    if kind == 3:
        name = draw(st.sampled_from(sorted(fields)))
        fields[name] = draw(st.one_of(number, st.just(None), st.just("x"), array_of((2,))))
    outcome = call(impass.Geometry, **fields)
    assume(outcome.ok)
    return outcome.value


joint_values = st.one_of(st.floats(0.0, 23.5), st.sampled_from([0.0, 23.5]), number)
contacts = st.one_of(st.sampled_from(["parallel", "skew"]), st.sampled_from(["PARALLEL", None, 1]))


@given(st.dictionaries(st.sampled_from(["axle_length", "tail_center", "tail_radius", "spoke_length"]),
                       st.one_of(number, array_of((3,)), st.just(None), st.just("abc"))))
def test_geometry(fields):
    outcome = call(impass.Geometry, **fields)
    if outcome.ok:
        assert finite(outcome.value.array())


@given(st.floats(-math.pi, math.pi) | number, joint_values, joint_values, contacts, geometries())
def test_forward_kinematics(theta, d1, d2, contact, geometry):
    outcome = call(impass.forward_kinematics, theta, d1, d2, contact, geometry)
    if not outcome.ok:
        return
    result = outcome.value
    if outcome.warned:  # SINGULAR (skew, d1 = d2 = 0): NaN virtual joints, said so
        result = dataclasses.replace(result, virtual_joints=np.zeros(3), alternate=None)
    no_silent_nan(result)
    if result.alternate is not None:
        no_silent_nan(result.alternate)
    R = result.pose[:3, :3]
    assert np.allclose(R.T @ R, np.eye(3), atol=1e-9)


@given(st.lists(st.tuples(st.floats(-math.pi, math.pi) | number, joint_values, joint_values),
                min_size=1, max_size=4), st.sampled_from(["parallel", "skew"]))
def test_forward_kinematics_batch(joints, contact):
    theta, d1, d2 = (np.array(v) for v in zip(*joints))
    outcome = call(impass.forward_kinematics, theta, d1, d2, contact)
    if not outcome.ok:
        return
    batch = outcome.value
    for k, s in enumerate(batch.status):
        CALLS["statuses_or_warnings"] += int(s != Status.OK)
        if s == Status.OK:
            assert finite(batch.pose[k], batch.tail_contact[k], batch.virtual_joints[k])
        elif s in (Status.BAD_INPUT, Status.UNREACHABLE):
            assert np.all(np.isnan(batch.pose[k]))


PAIRS = [("h14", "h24"), ("h14", "h34"), ("h24", "h34"), ("h12", "h22"), ("h12", "h32"), ("h22", "h32")]
ENTRY = {"h12": (0, 1), "h22": (1, 1), "h32": (2, 1), "h14": (0, 3), "h24": (1, 3), "h34": (2, 3)}


@st.composite
def ik_problems(draw):
    contact = draw(st.sampled_from(["parallel", "skew"]))
    theta, d1, d2 = draw(st.floats(-1.2, 1.2)), draw(st.floats(0.5, 23)), draw(st.floats(0.5, 23))
    pair = draw(st.sampled_from(PAIRS))
    try:
        fk = impass.forward_kinematics(theta, d1, d2, contact)
    except ValueError:
        fk = None
    if fk is not None and draw(st.booleans()):
        targets = {n: float(fk.pose[ENTRY[n]]) for n in pair}
    else:
        targets = {n: draw(number) for n in pair}
    if draw(st.integers(0, 5)) == 0:  # a mixed pair, an unknown name, three targets
        targets = draw(st.sampled_from([{"h12": 0.1, "h14": 1.0}, {"h99": 1.0, "h14": 2.0},
                                        {"h14": 1.0, "h24": 1.0, "h34": 1.0}]))
    topology = (fk.spoke_difference if contact == "parallel" else fk.contact_distance) if fk else 1.0
    if draw(st.integers(0, 5)) == 0:
        topology = draw(number)
    key = "spoke_difference" if contact == "parallel" else "contact_distance"
    if draw(st.integers(0, 9)) == 0:  # the wrong topology keyword
        key = "contact_distance" if contact == "parallel" else "spoke_difference"
    return contact, targets, {key: topology}


@given(ik_problems())
def test_inverse_kinematics(problem):
    contact, targets, topology = problem
    outcome = call(impass.inverse_kinematics, targets, contact, None, **topology)
    if not outcome.ok:
        return
    for solution in outcome.value:
        no_silent_nan(solution)
        for name, value in targets.items():
            scale = 1.0 + abs(value)
            assert abs(solution.pose[ENTRY[name]] - value) <= 1e-7 * scale, (name, value)


@given(ik_problems())
@settings(max_examples=max(5, settings().max_examples // 20))  # Newton from a grid of starts
def test_inverse_kinematics_forward_model(problem):
    contact, targets, topology = problem
    outcome = call(impass.inverse_kinematics, targets, contact, None, method="forward_model", **topology)
    if outcome.ok:
        for solution in outcome.value:
            no_silent_nan(solution)


@given(st.lists(ik_problems(), min_size=1, max_size=3))
def test_inverse_kinematics_batch(problems):
    contact, targets, topology = problems[0]
    names = sorted(targets)
    values = {n: np.array([p[1].get(n, 0.0) if sorted(p[1]) == names else 0.0 for p in problems])
              for n in names}
    outcome = call(impass.inverse_kinematics, values, contact, None, **topology)
    if not outcome.ok:
        return
    batch = outcome.value
    status = np.asarray(batch.status)
    counts = np.asarray(batch.count)
    for k in range(status.size):
        CALLS["statuses_or_warnings"] += int(status.flat[k] != Status.OK)
        if status.flat[k] == Status.OK:
            assert counts.flat[k] >= 1


@given(st.one_of(array_of((3,), st.floats(-1.5, 1.5)), array_of((3,)), array_of((2, 3), st.floats(-1, 1))),
       st.sampled_from(["parallel", "skew"]), st.one_of(st.floats(-5, 5), number))
def test_virtual_serial_models(virtual_joints, contact, constant):
    key = "spoke_difference" if contact == "parallel" else "contact_distance"
    topology = {key: abs(constant) + 17.0 if contact == "skew" and math.isfinite(constant) else constant}
    for fn in (impass.virtual_serial_pose, impass.actual_joints):
        outcome = call(fn, virtual_joints, contact, None, **topology)
        if outcome.ok:
            no_silent_nan(outcome.value)
    pose = call(impass.virtual_serial_pose, np.asarray(virtual_joints)[..., :3].reshape(-1, 3)[0],
                contact, None, **topology)
    if pose.ok:
        back = call(impass.joints_from_pose, pose.value, contact, None, **topology)
        if back.ok:
            no_silent_nan(back.value)


# ---------------------------------------------------------------------------------------
# Ch. 7-8: "2-2: parallel & equal", the singularity phi = +-60 deg, turning
# ---------------------------------------------------------------------------------------

phis = st.one_of(st.floats(-2.2, 2.2), st.sampled_from([SIXTY, -SIXTY, 2 * SIXTY, -2 * SIXTY, 0.0]),
                 number)


@given(phis, POSITIVE, st.booleans())
def test_lengths_and_phi(phi, c, derivatives):
    outcome = call(impass.lengths_from_phi, phi, c, derivatives=derivatives)
    if not outcome.ok:
        return
    no_silent_nan(outcome.value)
    l1, l2 = outcome.value[:2]
    back = call(impass.phi_from_lengths, l1, l2, c)
    if back.ok:
        no_silent_nan(back.value)
        if abs(phi) < 2.0 and c < 1e5:
            assert abs(float(back.value) - phi) <= 1e-6


@given(POSITIVE | number, POSITIVE | number, st.floats(-2, 2) | number, st.floats(-2, 2) | number,
       POSITIVE, st.one_of(st.just(1e-9), number))
def test_phi_rate_including_the_sixty_degree_singularity(l1, l2, r1, r2, c, tolerance):
    outcome = call(impass.phi_rate, l1, l2, r1, r2, c, tolerance=tolerance)
    if outcome.ok:
        no_silent_nan(outcome.value)


@given(st.sampled_from([SIXTY, -SIXTY]), st.floats(1.0, 30.0), st.floats(-1e-10, 1e-10))
def test_phi_rate_at_plus_minus_sixty_degrees_is_flagged(phi, c, nudge):
    l1, l2 = impass.lengths_from_phi(phi + nudge, c)[:2]
    rate = call(impass.phi_rate, l1, l2, 0.1, -0.1, c).value
    no_silent_nan(rate)
    assert rate.singular, rate


@given(POSITIVE | number, POSITIVE | number, POSITIVE | number)
def test_phi_range_and_bounds(c, l_min, l_max):
    for fn, args in ((impass.phi_range, (c, l_min, l_max)), (impass.phi_range_bounds, (c, l_max)),
                     (impass.axle_circle, (c, l_min)), (impass.two_spoke_constraint, (l_min, l_max, c)),
                     (impass.skew_chord, (c,)), (impass.skew_constraint, (l_min, l_max, c))):
        outcome = call(fn, *args)
        if outcome.ok:
            no_silent_nan(outcome.value)


@given(POSITIVE | number, st.floats(0.5, 4.0) | number, st.floats(0.1, 3.0) | number,
       st.floats(0.0, 1.2) | number)
def test_turning(l, k, j, heading):
    for fn, args in ((impass.turning_step, (l, k, j)), (impass.turning_ratio, (l, heading))):
        outcome = call(fn, *args)
        if outcome.ok:
            no_silent_nan(outcome.value)


@given(st.floats(-3.0, 3.0) | number, st.floats(1.0, 30.0) | number)
@settings(max_examples=max(5, settings().max_examples // 10))
def test_plan_turn(heading, spoke):
    outcome = call(impass.plan_turn, heading, spoke)
    if outcome.ok:
        assert outcome.value is not None


@given(st.sampled_from(list(impass.STANDARD_CASES)) | st.sampled_from(["9-9: nonsense", "", "1-1"]),
       st.floats(-math.pi, math.pi) | number)
@settings(max_examples=max(5, settings().max_examples // 10))  # a rank computation per call
def test_contact_case_and_mobility(name, theta):
    outcome = call(impass.contact_case, name, theta=theta)
    if not outcome.ok:
        return
    case = outcome.value
    report = call(impass.mobility, case.contact_points, case.spoke_directions)
    if report.ok:
        assert report.value is not None


def test_unreachable_forward_kinematics_is_an_unreachable_error():
    """Spokes so short that the line P1P2 cuts the tail sphere: no tangent plane."""
    for contact in ("parallel", "skew"):
        outcome = call(impass.forward_kinematics, 0.0, 0.0, 0.0, contact)
        if not outcome.ok:
            assert isinstance(outcome.error, (UnreachableError, ValueError))
        elif not outcome.warned:  # (skew with d1 = d2 = 0 warns: Theta2 is undefined)
            no_silent_nan(outcome.value)
