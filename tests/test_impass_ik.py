"""IMPASS inverse kinematics: round trips, the closed form against the forward-model method,
batches, and bad input."""
import math
import warnings

import numpy as np
import pytest
from hypothesis import assume, given
from hypothesis import strategies as st

from parloco_gen import SingularConfigurationWarning, Status, UnreachableError, impass

PAIRS = [("h14", "h24"), ("h14", "h34"), ("h24", "h34"), ("h12", "h22"), ("h12", "h32"), ("h22", "h32")]
ENTRY = {"h12": (0, 1), "h22": (1, 1), "h32": (2, 1), "h14": (0, 3), "h24": (1, 3), "h34": (2, 3)}


def wrapped(a, b):
    return abs(math.remainder(a - b, 2 * math.pi))


def topology(fk, contact):
    return ({"spoke_difference": fk.spoke_difference} if contact == "parallel"
            else {"contact_distance": fk.contact_distance})


def targets_of(pose, pair):
    return {name: float(pose[ENTRY[name]]) for name in pair}


def find(solutions, joints, tolerance):
    """The solution whose joints are within tolerance of joints (theta modulo 2 pi)."""
    for s in solutions:
        if (wrapped(s.theta, joints[0]) <= tolerance and abs(s.d1 - joints[1]) <= tolerance
                and abs(s.d2 - joints[2]) <= tolerance):
            return s
    return None


# ---- Round trips (hypothesis): random joints and geometry -> FK -> IK contains them ----

@st.composite
def configurations(draw, contact):
    geometry = impass.Geometry(
        axle_length=draw(st.floats(8.0, 30.0)),
        tail_center=(draw(st.floats(-5.0, 5.0)), draw(st.floats(-50.0, -20.0)),
                     draw(st.floats(0.0, 25.0))),
        tail_radius=draw(st.floats(10.0, 30.0)),
        spoke_length=draw(st.floats(20.0, 40.0)),
    )
    theta = draw(st.floats(-math.pi, math.pi))
    d1 = draw(st.floats(1.0, 25.0))
    if contact == "parallel":
        # |dd| >= 0.5: equal spokes make h14, h12 constant (tested separately below)
        difference = draw(st.floats(0.5, 10.0)) * draw(st.sampled_from([-1.0, 1.0]))
        d2 = d1 - difference
    else:
        d2 = draw(st.floats(1.0, 25.0))
    return geometry, (theta, d1, d2)


def _moved(contact, joints, d_theta, d_shape, geometry):
    """FK pose after moving along the 2-DOF configuration set: theta, and the spokes within
    the topology (both by the same amount for parallel contact, along Theta2 for skew)."""
    theta, d1, d2 = joints
    if contact == "parallel":
        moved = (theta + d_theta, d1 + d_shape, d2 + d_shape)
    else:
        c = math.sqrt(d1 * d1 - d1 * d2 + d2 * d2)
        r = c / math.sqrt(3)
        half = math.atan2(math.sqrt(3) * (d2 - d1), d1 + d2) + d_shape / (2 * r)
        moved = (theta + d_theta, 2 * r * math.sin(math.pi / 3 - half),
                 2 * r * math.cos(math.pi / 6 - half))
    return impass.forward_kinematics(*moved, contact=contact, geometry=geometry).pose


def target_conditioning(contact, joints, pair, geometry):
    """Smallest singular value of d(targets)/d(configuration), targets and lengths scaled by
    the geometry: where it vanishes the two targets do not determine the configuration to
    first order (a singularity of the target map) and no solver recovers it to 1e-6."""
    size = geometry.spoke_length
    h = 1e-6
    columns = []
    for d_theta, d_shape in ((h, 0.0), (0.0, h * size)):
        plus = _moved(contact, joints, d_theta, d_shape, geometry)
        minus = _moved(contact, joints, -d_theta, -d_shape, geometry)
        columns.append([(plus[ENTRY[n]] - minus[ENTRY[n]]) / (2 * h) / (size if n.endswith("4") else 1.0)
                        for n in pair])
    return float(np.linalg.svd(np.array(columns).T, compute_uv=False)[-1])


def _round_trip(contact, configuration):
    geometry, joints = configuration
    try:
        fk = impass.forward_kinematics(*joints, contact=contact, geometry=geometry)
        for pair in PAIRS:
            target_conditioning(contact, joints, pair, geometry)
    except UnreachableError:
        assume(False)
    for pair in PAIRS:
        solutions = impass.inverse_kinematics(targets_of(fk.pose, pair), contact=contact,
                                              geometry=geometry, **topology(fk, contact))
        if target_conditioning(contact, joints, pair, geometry) < 1e-3:
            continue  # the targets do not determine the configuration here
        match = find(solutions, joints, 1e-6)
        assert match is not None, (pair, joints, [s.joints for s in solutions])
        np.testing.assert_allclose(match.pose, fk.pose, atol=1e-6 * geometry.spoke_length)
        np.testing.assert_allclose(match.tail_contact, fk.tail_contact, atol=1e-5 * geometry.spoke_length)
        assert match.checks["physical_branch"]


@given(configurations("parallel"))
def test_round_trip_parallel(configuration):
    _round_trip("parallel", configuration)


@given(configurations("skew"))
def test_round_trip_skew(configuration):
    _round_trip("skew", configuration)


def test_every_branch_reproduces_the_targets_and_the_tangency():
    rng = np.random.default_rng(7)
    for contact in ("parallel", "skew"):
        for _ in range(40):
            joints = (rng.uniform(-1.5, 1.5), rng.uniform(3, 20), rng.uniform(3, 20))
            try:
                fk = impass.forward_kinematics(*joints, contact=contact)
            except UnreachableError:
                continue
            for pair in PAIRS:
                targets = targets_of(fk.pose, pair)
                for s in impass.inverse_kinematics(targets, contact=contact, **topology(fk, contact)):
                    for name, value in targets.items():
                        assert abs(s.pose[ENTRY[name]] - value) < 1e-9
                    center = s.pose @ np.array([*impass.Geometry().tail_center, 1.0])
                    assert abs(center[2] - impass.Geometry().tail_radius) < 1e-9
                    rotation = s.pose[:3, :3]
                    np.testing.assert_allclose(rotation.T @ rotation, np.eye(3), atol=1e-12)
                    assert abs(np.linalg.det(rotation) - 1.0) < 1e-12


# ---- The closed form against the forward-model method of Sec. 9.2 ----

def _feasible_joints(solutions):
    return sorted((round(s.theta, 6), round(s.d1, 6), round(s.d2, 6)) for s in solutions if s.feasible)


@pytest.mark.parametrize("contact", ["parallel", "skew"])
def test_reduced_and_forward_model_agree_on_the_feasible_set(contact):
    rng = np.random.default_rng(8 if contact == "parallel" else 9)
    compared = 0
    while compared < 12:
        joints = (rng.uniform(-0.9, 0.9), rng.uniform(4, 20), rng.uniform(4, 20))
        try:
            fk = impass.forward_kinematics(*joints, contact=contact)
        except UnreachableError:
            continue
        if not (abs(fk.virtual_joints[0]) < 1.4 and fk.tail_contact[2] < 14.0):
            continue  # start from a feasible configuration
        pair = PAIRS[compared % len(PAIRS)]
        targets = targets_of(fk.pose, pair)
        reduced = impass.inverse_kinematics(targets, contact=contact, **topology(fk, contact))
        reference = impass.inverse_kinematics(targets, contact=contact, method="forward_model",
                                              **topology(fk, contact))
        assert _feasible_joints(reduced) == _feasible_joints(reference), (contact, pair, joints)
        assert find([s for s in reduced if s.feasible], joints, 1e-9) is not None
        assert all(s.residual < 1e-10 for s in reference)
        compared += 1


@pytest.mark.parametrize("contact", ["parallel", "skew"])
def test_physical_reduced_branches_solve_the_six_equations_of_sec_9_2(contact):
    """Independent of Newton's coverage: every closed-form branch on the physical tangent
    branch is a root of the forward-model system (Eqs. 9.11, 9.5*, 9.4/9.4*)."""
    from parloco_gen._forward_model import residual

    rng = np.random.default_rng(11)
    geometry = impass.Geometry()
    checked = 0
    while checked < 60:
        joints = (rng.uniform(-2, 2), rng.uniform(-5, 25), rng.uniform(-5, 25))
        try:
            fk = impass.forward_kinematics(*joints, contact=contact)
        except UnreachableError:
            continue
        constant = fk.spoke_difference if contact == "parallel" else fk.contact_distance
        pair = PAIRS[checked % len(PAIRS)]
        targets = targets_of(fk.pose, pair)
        for s in impass.inverse_kinematics(targets, contact=contact, **topology(fk, contact)):
            if s.checks["physical_branch"]:
                assert residual(geometry, contact, constant, targets, s.joints, s.tail_contact) < 1e-12
        checked += 1


def test_forward_model_solves_a_mixed_pair():
    fk = impass.forward_kinematics(0.3, 15.0, 11.0)
    targets = {"h22": float(fk.pose[1, 1]), "h24": float(fk.pose[1, 3])}
    solutions = impass.inverse_kinematics(targets, spoke_difference=4.0, method="forward_model")
    assert find(solutions, (0.3, 15.0, 11.0), 1e-9) is not None


# ---- Equal spokes (Eq. 9.13**, Eq. 9.25) ----

def test_equal_spokes_b_y_b_z_determine_the_configuration():
    fk = impass.forward_kinematics(0.2, 12.0, 12.0)
    solutions = impass.inverse_kinematics(targets_of(fk.pose, ("h24", "h34")), spoke_difference=0.0)
    assert find(solutions, (0.2, 12.0, 12.0), 1e-10) is not None


@pytest.mark.parametrize("pair", [("h14", "h24"), ("h14", "h34"), ("h12", "h22"), ("h22", "h32")])
def test_equal_spokes_undetermined_pairs_raise(pair):
    fk = impass.forward_kinematics(0.2, 12.0, 12.0)
    with pytest.raises(ValueError, match="do not determine"):
        impass.inverse_kinematics(targets_of(fk.pose, pair), spoke_difference=0.0)


def test_equal_spokes_h14_off_its_constant_is_unreachable():
    assert impass.inverse_kinematics({"h14": 3.0, "h24": 1.0}, spoke_difference=0.0) == []


# ---- Batches ----

@pytest.mark.parametrize("contact", ["parallel", "skew"])
def test_batch_matches_single(contact):
    rng = np.random.default_rng(10)
    fk = impass.forward_kinematics(0.4, 14.0, 10.0, contact=contact)
    for pair in PAIRS:
        base = targets_of(fk.pose, pair)
        values = {k: v + rng.uniform(-0.02, 0.02, 9) * (1 if k.endswith("2") else 10)
                  for k, v in base.items()}
        first = pair[0]
        values[first][4] = np.nan
        batch = impass.inverse_kinematics(values, contact=contact, **topology(fk, contact))
        assert batch.joints.shape == (9, 8, 3) and batch.pose.shape == (9, 8, 4, 4)
        for k in range(9):
            if k == 4:
                assert batch.status[k] == Status.BAD_INPUT and batch.count[k] == 0
                continue
            single = impass.inverse_kinematics({n: values[n][k] for n in pair}, contact=contact,
                                               **topology(fk, contact))
            assert batch.count[k] == len(single)
            for i, s in enumerate(single):
                np.testing.assert_array_equal(batch.joints[k, i], s.joints)
                np.testing.assert_array_equal(batch.pose[k, i], s.pose)
                assert batch.feasible[k, i] == s.feasible
            assert np.all(np.isnan(batch.joints[k, len(single):]))


# ---- Bad input ----

GOOD = {"h14": 5.336, "h24": 4.438}


@pytest.mark.parametrize("targets, message", [
    ({"h14": 1.0, "h44": 2.0}, "unknown target name"),
    ({"h14": 1.0}, "exactly two"),
    ({"h14": 1.0, "h24": 2.0, "h34": 3.0}, "exactly two"),
    ({"h14": float("nan"), "h24": 2.0}, "h14"),
    ({"h14": "x", "h24": 2.0}, "h14"),
    ({"h22": 0.9, "h24": 2.0}, "forward_model"),
    ([("h14", 1.0), ("h24", 2.0)], "dict"),
])
def test_bad_targets(targets, message):
    with pytest.raises(ValueError, match=message):
        impass.inverse_kinematics(targets, spoke_difference=4.0)


def test_bad_topology_contact_method_geometry():
    with pytest.raises(ValueError, match="spoke_difference"):
        impass.inverse_kinematics(GOOD)
    with pytest.raises(ValueError, match="contact_distance applies"):
        impass.inverse_kinematics(GOOD, spoke_difference=4.0, contact_distance=20.0)
    with pytest.raises(ValueError, match="contact_distance"):
        impass.inverse_kinematics(GOOD, contact="skew")
    with pytest.raises(ValueError, match="exceed the axle length"):
        impass.inverse_kinematics(GOOD, contact="skew", contact_distance=15.0)
    with pytest.raises(ValueError, match="spoke_difference must be finite"):
        impass.inverse_kinematics(GOOD, spoke_difference=float("inf"))
    with pytest.raises(ValueError, match="contact must be"):
        impass.inverse_kinematics(GOOD, contact="tripod", spoke_difference=4.0)
    with pytest.raises(ValueError, match="method must be"):
        impass.inverse_kinematics(GOOD, spoke_difference=4.0, method="mathematica")
    with pytest.raises(ValueError, match="geometry must be"):
        impass.inverse_kinematics(GOOD, spoke_difference=4.0, geometry=(16, 0, -35, 14, 21, 23.5))
    with pytest.raises(ValueError, match="scalar targets"):
        impass.inverse_kinematics({"h14": [5.3, 5.4], "h24": 4.4}, spoke_difference=4.0,
                                  method="forward_model")
    for bad in ({"tail_radius": -1.0}, {"axle_length": 0.0}, {"tail_center": (0, 1)},
                {"spoke_length": float("nan")}):
        with pytest.raises(ValueError, match="Geometry"):
            impass.Geometry(**bad)


def test_unreachable_targets_give_an_empty_list():
    assert impass.inverse_kinematics({"h14": 500.0, "h24": 4.0}, spoke_difference=4.0) == []
    assert impass.inverse_kinematics({"h22": 1.5, "h32": 0.1}, spoke_difference=4.0) == []
    assert impass.inverse_kinematics({"h12": 0.9, "h22": 0.1}, contact="skew",
                                     contact_distance=17.0) == []


def test_forward_kinematics_errors():
    with pytest.raises(ValueError, match="d1 must be finite"):
        impass.forward_kinematics(0.5, float("nan"), 10.0)
    with pytest.raises(ValueError, match="contact must be"):
        impass.forward_kinematics(0.5, 14.0, 10.0, contact="both")
    with pytest.raises(UnreachableError, match="meets the tail sphere"):
        impass.forward_kinematics(1.95, 37.7, 37.7)  # the line P1P2 through the sphere centre
    batch = impass.forward_kinematics([0.5, 1.95, 0.5], [14.0, 37.7, np.nan], [10.0, 37.7, 10.0])
    assert list(batch.status) == [Status.OK, Status.UNREACHABLE, Status.BAD_INPUT]
    assert np.all(np.isnan(batch.pose[1:])) and not np.any(np.isnan(batch.pose[0]))


def test_virtual_pose_and_joint_map_errors():
    with pytest.raises(ValueError, match="virtual_joints"):
        impass.virtual_serial_pose([0.1, 2.0], spoke_difference=4.0)
    with pytest.raises(ValueError, match="virtual_joints contains NaN"):
        impass.virtual_serial_pose([0.1, float("nan"), 0.2], spoke_difference=4.0)
    with pytest.raises(ValueError, match="rotation"):
        impass.joints_from_pose(np.diag([2.0, 1.0, 1.0, 1.0]), spoke_difference=4.0)


def test_undetermined_tangency_raises():
    """A tail centred at the body origin makes C_c,G = h34 independent of gamma: with h34 = R
    the tangency holds for every gamma (PARLOCO_SINGULAR, no branch determined: ValueError),
    with any other h34 for none (an empty list)."""
    geometry = impass.Geometry(tail_center=(0.0, 0.0, 0.0), tail_radius=5.0)
    with pytest.raises(ValueError, match="do not determine"):
        impass.inverse_kinematics({"h14": 6.0, "h34": 5.0}, spoke_difference=4.0, geometry=geometry)
    assert impass.inverse_kinematics({"h14": 6.0, "h34": 6.0}, spoke_difference=4.0,
                                     geometry=geometry) == []
    with warnings.catch_warnings():
        warnings.simplefilter("error", SingularConfigurationWarning)
        assert impass.inverse_kinematics(GOOD, spoke_difference=4.0)  # the regular case: no warning
