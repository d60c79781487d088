"""STriDER instantaneous kinematics (Ch. 4): screw reciprocity, J_x and J_q against finite
differences of the displacement solutions, the twist conventions, batches and bad input.

The finite-difference checks do not trust the derivation: they move the body along a twist,
solve the joint angles with the compiled inverse displacement (Ch. 2, feet fixed on the
ground) and difference them.
"""
import math

import numpy as np
import pytest

from parloco_gen import Status, strider
from parloco_gen._arrays import double_ptr
from parloco_gen._core import lib

ALL = np.ones((3, 3), dtype=bool)
FLEXURE_AND_KNEE = [(leg, joint) for leg in (1, 2, 3) for joint in (3, 4)]
STEP = 1e-6


def hat(w):
    return np.array([[0, -w[2], w[1]], [w[2], 0, -w[0]], [-w[1], w[0], 0]])


def vee(m):
    return np.array([m[2, 1] - m[1, 2], m[0, 2] - m[2, 0], m[1, 0] - m[0, 1]]) / 2


def exp_twist(twist, t):
    """exp(t [w; v]^) as a 4x4 transform (Rodrigues; v the velocity of the origin)."""
    w, v = np.asarray(twist[:3]) * t, np.asarray(twist[3:]) * t
    angle = np.linalg.norm(w)
    k = hat(w)
    if angle < 1e-12:
        rotation, left = np.eye(3) + k, np.eye(3) + k / 2
    else:
        a, b = math.sin(angle) / angle, (1 - math.cos(angle)) / angle**2
        c = (angle - math.sin(angle)) / angle**3
        rotation, left = np.eye(3) + a * k + b * k @ k, np.eye(3) + b * k + c * k @ k
    out = np.eye(4)
    out[:3, :3], out[:3, 3] = rotation, left @ v
    return out


def branches_of(joints, pose, feet, geometry=None):
    """The (knee, rotator) labels per leg for which the inverse displacement returns joints."""
    knees, rotators = [], []
    for leg in range(3):
        for knee, rotator in [(k, r) for k in ("down", "up") for r in ("normal", "flipped")]:
            q = strider.inverse_displacement(pose, feet, geometry, knee=knee, rotator=rotator)
            if np.max(np.abs(np.angle(np.exp(1j * (q[leg] - joints[leg]))))) < 1e-9:
                knees.append(knee)
                rotators.append(rotator)
                break
    assert len(knees) == 3, "no branch reproduces the joints"
    return knees, rotators


def ik_rates(joints, pose, twist, frame="body", geometry=None):
    """DH joint rates by central differences of the inverse displacement (feet fixed)."""
    feet = strider.feet_from_joints(joints, pose, geometry)
    knees, rotators = branches_of(joints, pose, feet, geometry)

    def moved(t):
        if frame == "body":
            return pose @ exp_twist(twist, t)
        out = np.eye(4)
        out[:3, :3] = exp_twist(np.r_[twist[:3], 0, 0, 0], t)[:3, :3] @ pose[:3, :3]
        out[:3, 3] = pose[:3, 3] + t * np.asarray(twist[3:])
        return out

    plus = strider.inverse_displacement(moved(STEP), feet, geometry, knee=knees, rotator=rotators)
    minus = strider.inverse_displacement(moved(-STEP), feet, geometry, knee=knees, rotator=rotators)
    difference = np.angle(np.exp(1j * (plus - minus)))
    return difference / (2 * STEP), moved


def random_configuration(rng, geometry=None):
    """Joints away from the inverse singularities, with a random body pose."""
    while True:
        joints = np.column_stack([rng.uniform(-0.8, 0.8, 3), rng.uniform(0.2, 1.4, 3),
                                  rng.choice([-1, 1], 3) * rng.uniform(0.4, 2.5, 3)])
        _, J_q = strider.jacobians(joints, geometry)
        if np.min(np.abs(J_q)) > 0.05:
            break
    pose = strider.body_pose(*rng.uniform(-0.4, 0.4, 3), rng.uniform(-0.2, 0.2, 3) + [0, 0, 1.3])
    return joints, pose


def random_geometry(rng):
    return strider.Geometry(L0=tuple(rng.uniform(0.05, 0.2, 3)), L1=rng.uniform(0.0, 0.08),
                            L2=rng.uniform(0.0, 0.15), L3=tuple(rng.uniform(0.3, 0.8, 3)),
                            L4=rng.uniform(0.8, 1.4), theta1=tuple(rng.uniform(-0.4, 0.4, 3)))


# ---- screws ------------------------------------------------------------------------------

def test_each_reciprocal_screw_is_reciprocal_to_every_other_joint_screw_of_its_leg():
    rng = np.random.default_rng(10)
    for case in range(300):
        geometry = random_geometry(rng) if case % 2 else None
        joints = rng.uniform(-math.pi, math.pi, (3, 3))
        J_x, J_q = strider.jacobians(joints, geometry)
        screws = strider.joint_screws(joints, geometry)
        for leg in range(3):
            products = J_x[3 * leg: 3 * leg + 3] @ screws[leg].T  # (reciprocal k, joint j)
            off = products - np.diag(np.diag(products[:, :3])) @ np.eye(3, 6)
            assert np.max(np.abs(off)) <= 1e-12, f"case {case} leg {leg + 1}:\n{products}"
            np.testing.assert_allclose(np.diag(products[:, :3]), J_q[3 * leg: 3 * leg + 3],
                                       rtol=0, atol=1e-12)


def test_rows_are_unit_lines_through_the_feet():
    rng = np.random.default_rng(11)
    for _ in range(100):
        joints = rng.uniform(-math.pi, math.pi, (3, 3))
        J_x, _ = strider.jacobians(joints)
        feet = strider.feet_from_joints(joints, np.eye(4))
        for k in range(9):
            direction, moment = J_x[k, 3:], J_x[k, :3]
            assert abs(np.linalg.norm(direction) - 1) < 1e-14
            np.testing.assert_allclose(moment, np.cross(feet[k // 3], direction), atol=1e-14)


def test_row_geometry_of_eqs_4_7_to_4_9():
    """$r1 is parallel to the flexure axis, $r2 to the shank, $r3 to r2 -> foot."""
    joints = np.array([[0.1, 0.6, -0.8], [-0.2, 0.5, -0.7], [0.3, 0.7, -0.9]])
    J_x, _ = strider.jacobians(joints)
    frames = strider.leg_frames(joints)
    for leg in range(3):
        foot, knee, flexure = frames[leg, 4, :3, 3], frames[leg, 3, :3, 3], frames[leg, 2]
        rows = J_x[3 * leg: 3 * leg + 3, 3:]
        np.testing.assert_allclose(rows[0], flexure[:3, 2], atol=1e-15)
        np.testing.assert_allclose(rows[1], (foot - knee) / np.linalg.norm(foot - knee), atol=1e-15)
        hip = flexure[:3, 3]
        np.testing.assert_allclose(rows[2], (foot - hip) / np.linalg.norm(foot - hip), atol=1e-15)


# ---- finite differences of the displacement solutions -----------------------------------

@pytest.mark.parametrize("seed", range(6))
def test_jacobians_against_finite_differences_of_inverse_displacement(seed):
    """J_x $B = -J_q q' for the body twist relative to the ground and the DH rates."""
    rng = np.random.default_rng(100 + seed)
    geometry = random_geometry(rng) if seed % 2 else None
    joints, pose = random_configuration(rng, geometry)
    J_x, J_q = strider.jacobians(joints, geometry)
    for _ in range(4):
        twist = rng.normal(size=6) * [0.5, 0.5, 0.5, 0.2, 0.2, 0.2]
        rates, _ = ik_rates(joints, pose, twist, geometry=geometry)
        np.testing.assert_allclose(J_x @ twist, -J_q * rates.ravel(), rtol=0, atol=2e-7)
        # and the printed "+" sign of Eq. 4.10 is wrong for these rates
        assert np.max(np.abs(J_x @ twist - J_q * rates.ravel())) > 1e-2
        np.testing.assert_allclose(strider.joint_rates(twist, joints, geometry), rates,
                                   rtol=0, atol=2e-7)


def test_global_frame_twist_eq_4_11():
    rng = np.random.default_rng(7)
    for _ in range(5):
        joints, pose = random_configuration(rng)
        twist = rng.normal(size=6) * 0.3
        rates, _ = ik_rates(joints, pose, twist, frame="global")
        np.testing.assert_allclose(
            strider.joint_rates(twist, joints, frame="global", pose=pose), rates, atol=2e-7)
        body = np.r_[pose[:3, :3].T @ twist[:3], pose[:3, :3].T @ twist[3:]]
        np.testing.assert_allclose(strider.joint_rates(body, joints), rates, atol=2e-7)
        found, _ = strider.body_twist(rates, ALL, joints, frame="global", pose=pose)
        np.testing.assert_allclose(found, twist, atol=1e-6)


def test_passive_foot_rates_are_the_shank_angular_velocity():
    rng = np.random.default_rng(8)
    for frame in ("body", "global"):
        joints, pose = random_configuration(rng)
        twist = rng.normal(size=6) * 0.3
        rates, moved = ik_rates(joints, pose, twist, frame=frame)
        feet = strider.feet_from_joints(joints, pose)
        knees, rotators = branches_of(joints, pose, feet)
        shanks = []
        for t in (STEP, -STEP):
            q = strider.inverse_displacement(moved(t), feet, knee=knees, rotator=rotators)
            shanks.append(moved(t)[:3, :3] @ strider.leg_frames(q)[:, 4, :3, :3])
        for leg in range(3):
            rotation = pose[:3, :3] @ strider.leg_frames(joints)[leg, 4, :3, :3]
            omega_global = vee((shanks[0][leg] - shanks[1][leg]) / (2 * STEP) @ rotation.T)
            expected = omega_global if frame == "global" else pose[:3, :3].T @ omega_global
            computed = strider.joint_rates(twist, joints, frame=frame, pose=pose, passive=True)[1]
            np.testing.assert_allclose(computed[leg], expected, atol=2e-7)


def test_body_twist_from_six_seven_and_nine_rates():
    rng = np.random.default_rng(9)
    joints, _ = random_configuration(rng)
    twist = rng.normal(size=6) * 0.3
    rates = strider.joint_rates(twist, joints)
    for active in (FLEXURE_AND_KNEE, FLEXURE_AND_KNEE + [(2, 2)], ALL,
                   [(1, 2), (1, 3), (1, 4), (2, 3), (2, 4), (3, 4)]):
        found, residual = strider.body_twist(rates, active, joints)
        np.testing.assert_allclose(found, twist, atol=1e-12)
        assert residual < 1e-12
    # inactive entries are not read
    masked = rates.copy()
    masked[:, 0] = np.nan
    np.testing.assert_allclose(strider.body_twist(masked, FLEXURE_AND_KNEE, joints)[0], twist,
                               atol=1e-12)


def test_redundant_rates_least_squares_and_consistency_residual():
    rng = np.random.default_rng(12)
    joints, _ = random_configuration(rng)
    twist = rng.normal(size=6) * 0.3
    rates = strider.joint_rates(twist, joints)
    J_x, J_q = strider.jacobians(joints)
    noisy = rates + rng.normal(size=(3, 3)) * 1e-3
    found, residual = strider.body_twist(noisy, ALL, joints)
    expected = np.linalg.lstsq(J_x, -J_q * noisy.ravel(), rcond=None)[0]
    np.testing.assert_allclose(found, expected, atol=1e-12)
    np.testing.assert_allclose(residual, np.linalg.norm(J_x @ expected + J_q * noisy.ravel()),
                               rtol=1e-10)
    assert residual > 1e-5  # nine inconsistent rates
    _, exact_residual = strider.body_twist(noisy, FLEXURE_AND_KNEE, joints)
    assert exact_residual < 1e-12  # six rates are always consistent


def test_conditioning_check_matches_numpy():
    rng = np.random.default_rng(13)
    for _ in range(50):
        joints = rng.uniform(-math.pi, math.pi, (3, 3))
        J_x, J_q = strider.jacobians(joints)
        for active in (ALL, FLEXURE_AND_KNEE):
            mask = strider.active_mask(active).astype(bool)
            sigma = np.linalg.svd(J_x[mask], compute_uv=False)
            report = strider.conditioning(joints, active)
            np.testing.assert_allclose([report.sigma_min, report.sigma_max],
                                       [sigma[-1], sigma[0]], rtol=1e-12, atol=1e-14)
            jq = np.min(np.abs(J_q) / np.repeat([1.8, 1.8, 1.8], 3))
            np.testing.assert_allclose(report.jq_min, jq, rtol=1e-12)
            expected = Status.SINGULAR if min(sigma[-1] / sigma[0], jq) <= 1e-3 else Status.OK
            assert strider.conditioning(joints, active, tolerance=1e-3).status == expected


def test_conditioning_flags_singularities():
    straight = np.array([[0.0, 0.5, 0.0]] * 3)
    assert strider.conditioning(straight, ALL).status == Status.SINGULAR  # inverse (J_q = 0)
    stance = np.array([[0.0, 1.1, -1.8], [0.0, 0.9, -1.7], [0.0, 1.0, -1.6]])  # Fig. 5.23
    report = strider.conditioning(stance, FLEXURE_AND_KNEE)
    assert report.status == Status.SINGULAR and report.inverse_condition < 1e-14
    assert strider.conditioning(stance, FLEXURE_AND_KNEE + [(1, 2)]).status == Status.OK


def test_mobility_is_six():
    """Sec. 2.1: F = 6 (11 - 12 - 1) + (1 x 9 + 3 x 3) = 6."""
    assert strider.mobility() == 6


# ---- batches ------------------------------------------------------------------------------

def test_batches_match_single_calls_and_isolate_bad_items():
    rng = np.random.default_rng(14)
    joints = rng.uniform(-math.pi, math.pi, (6, 3, 3))
    joints[4, 1, 2] = np.nan
    twists = rng.normal(size=(6, 6))
    poses = strider.body_pose(rng.uniform(-1, 1, 6), 0.1, 0.2, [0, 0, 1.4])
    J_x, J_q, status = strider.jacobians(joints)
    rates, foot, rate_status = strider.joint_rates(twists, joints, frame="global", pose=poses,
                                                  passive=True)
    twist_back, residual, twist_status = strider.body_twist(rates, ALL, joints, frame="global",
                                                            pose=poses)
    report = strider.conditioning(joints, ALL)
    assert status[4] == rate_status[4] == twist_status[4] == report.status[4] == Status.BAD_INPUT
    for k in (0, 1, 2, 3, 5):
        assert status[k] == Status.OK
        single = strider.jacobians(joints[k])
        np.testing.assert_array_equal(J_x[k], single[0])
        np.testing.assert_array_equal(J_q[k], single[1])
        r, f = strider.joint_rates(twists[k], joints[k], frame="global", pose=poses[k], passive=True)
        np.testing.assert_array_equal(rates[k], r)
        np.testing.assert_array_equal(foot[k], f)
        np.testing.assert_allclose(twist_back[k], twists[k], atol=1e-9)
        assert report.sigma_min[k] == strider.conditioning(joints[k], ALL).sigma_min
    # broadcasting one configuration over many twists
    many, many_status = strider.joint_rates(twists, joints[0])
    assert many.shape == (6, 3, 3) and np.all(many_status == Status.OK)
    np.testing.assert_array_equal(many[2], strider.joint_rates(twists[2], joints[0]))


def test_batched_inverse_singularity_gets_a_status_and_nan_rates():
    joints = np.array([[[0.0, 0.5, 0.0]] * 3, [[0.1, 0.6, -0.8]] * 3])
    rates, status = strider.joint_rates(np.ones(6), joints)
    assert list(status) == [Status.SINGULAR, Status.OK]
    assert np.all(np.isnan(rates[0, :, 1:])) and np.all(np.isfinite(rates[0, :, 0]))


# ---- errors -------------------------------------------------------------------------------

def test_inverse_singularity_raises_with_the_joints():
    straight = np.array([[0.1, 0.5, 0.0], [0.1, 0.5, -0.7], [0.3, 0.7, -0.9]])
    with pytest.raises(strider.SingularJacobianError) as info:
        strider.joint_rates(np.ones(6), straight)
    assert info.value.kind == "inverse" and info.value.joints == [(1, 3), (1, 4)]


def test_forward_singularity_raises():
    stance = np.array([[0.0, 1.1, -1.8], [0.0, 0.9, -1.7], [0.0, 1.0, -1.6]])
    with pytest.raises(strider.SingularJacobianError, match="forward singularity") as info:
        strider.body_twist(np.zeros((3, 3)), FLEXURE_AND_KNEE, stance)
    assert info.value.kind == "forward"


def test_foot_on_the_flexure_joint_is_reported():
    geometry = strider.Geometry(L3=0.9, L4=0.9)
    folded = np.array([[0.1, 0.5, math.pi], [0.1, 0.5, -0.7], [0.3, 0.7, -0.9]])
    with pytest.raises(strider.SingularJacobianError, match="flexure joint"):
        strider.jacobians(folded, geometry)
    _, _, status = strider.jacobians(folded[None], geometry)
    assert status[0] == Status.SINGULAR


@pytest.mark.parametrize("active, message", [
    ([(1, 3), (1, 4), (2, 3), (2, 4), (3, 3)], "at least 6 active joints"),
    ([(1, 3), (1, 3), (2, 3), (2, 4), (3, 3), (3, 4)], "listed twice"),
    ([(4, 3), (1, 4), (2, 3), (2, 4), (3, 3), (3, 4)], "leg must be 1-3"),
    ([(1, 1), (1, 4), (2, 3), (2, 4), (3, 3), (3, 4)], "joint 2"),
    ([[1, 2, 0], [1, 1, 1], [1, 1, 1]], "booleans or 0/1"),
    (np.ones((2, 3)), "shape"),
    ("2-2-2", "not a string"),
])
def test_bad_active_sets(active, message):
    joints = np.array([[0.1, 0.6, -0.8]] * 3)
    with pytest.raises(ValueError, match=message):
        strider.body_twist(np.zeros((3, 3)), active, joints)
    with pytest.raises(ValueError, match=message):
        strider.singularity(joints, active)


def test_bad_input_gets_clear_errors():
    joints = np.array([[0.1, 0.6, -0.8]] * 3)
    with pytest.raises(ValueError, match=r"joints must have shape \(3, 3\)"):
        strider.jacobians(np.zeros((3, 2)))
    with pytest.raises(ValueError, match="joints contains NaN"):
        strider.jacobians(np.full((3, 3), np.nan))
    with pytest.raises(ValueError, match=r"twist must have shape \(6\)"):
        strider.joint_rates(np.zeros(5), joints)
    with pytest.raises(ValueError, match="twist contains NaN"):
        strider.joint_rates(np.array([0, 0, np.nan, 0, 0, 0]), joints)
    with pytest.raises(ValueError, match="frame must be"):
        strider.joint_rates(np.zeros(6), joints, frame="world")
    with pytest.raises(ValueError, match="needs pose"):
        strider.joint_rates(np.zeros(6), joints, frame="global")
    with pytest.raises(ValueError, match="rotation matrix"):
        strider.joint_rates(np.zeros(6), joints, frame="global", pose=np.diag([2.0, 1, 1, 1]))
    with pytest.raises(ValueError, match="joint_rates \\(active entries\\) contains NaN"):
        strider.body_twist(np.full((3, 3), np.nan), ALL, joints)
    with pytest.raises(ValueError, match="joints contains NaN"):
        strider.singularity(np.full((3, 3), np.nan), ALL)
    with pytest.raises(ValueError, match=r"joints must have shape \(3, 3\)"):
        strider.singularity(np.zeros((2, 3, 3)), ALL)
    with pytest.raises(ValueError, match="tolerance"):
        strider.conditioning(joints, ALL, tolerance=-1.0)
    with pytest.raises(ValueError, match="Geometry"):
        strider.jacobians(joints, geometry="prototype")


def test_c_entry_points_reject_bad_input_with_a_status():
    model = strider.Geometry()._model_ptr
    joints = np.array([[0.1, 0.6, -0.8]] * 3)
    J_x, J_q = np.empty((9, 6)), np.empty(9)
    active = np.ones(9, dtype=np.intc)
    report = np.empty(4)
    bad = joints.copy()
    bad[1, 1] = np.inf
    assert lib.parloco_strider_jacobians(model, double_ptr(bad), double_ptr(J_x),
                                         double_ptr(J_q)) == Status.BAD_INPUT
    assert np.all(np.isnan(J_x)) and np.all(np.isnan(J_q))
    invalid_model = np.zeros(lib.PARLOCO_STRIDER_MODEL_SIZE)
    assert lib.parloco_strider_jacobians(double_ptr(invalid_model), double_ptr(joints),
                                         double_ptr(J_x), double_ptr(J_q)) == Status.BAD_INPUT
    from parloco_gen._arrays import int_ptr
    five = active.copy()
    five[:4] = 0
    assert lib.parloco_strider_jacobian_conditioning(model, double_ptr(joints), int_ptr(five), 1e-9,
                                                     double_ptr(report)) == Status.BAD_INPUT
    two = active.copy()
    two[0] = 2
    assert lib.parloco_strider_jacobian_conditioning(model, double_ptr(joints), int_ptr(two), 1e-9,
                                                     double_ptr(report)) == Status.BAD_INPUT
    assert lib.parloco_strider_jacobian_conditioning(model, double_ptr(joints), int_ptr(active),
                                                     float("nan"), double_ptr(report)) == Status.BAD_INPUT


def test_tolerance_constant_matches_the_header():
    from pathlib import Path
    header = (Path(__file__).resolve().parents[1] / "generated" / "parloco_strider_jacobian.h").read_text()
    import re
    value = re.search(r"#define PARLOCO_STRIDER_RANK_TOLERANCE (\S+)", header).group(1)
    assert float(value) == strider.RANK_TOLERANCE


def test_overflowing_rates_and_twists_are_errors_not_nan():
    """Finite but huge inputs whose results overflow: an error, never a NaN with OK."""
    import numpy as np
    import pytest

    from parloco_gen import strider

    joints = np.array([[0.1, 0.6, -0.8], [-0.2, 0.5, -0.7], [0.3, 0.7, -0.9]])
    active = [(1, 3), (1, 4), (2, 3), (2, 4), (3, 3), (3, 4)]
    with pytest.raises(ValueError, match="overflow"):
        strider.body_twist(np.full((3, 3), 1e308), active, joints)
    with pytest.raises(ValueError, match="overflow"):
        strider.joint_rates(np.full(6, 1e308), joints)
