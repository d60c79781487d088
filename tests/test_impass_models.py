"""IMPASS models: the derivation against the printed equations, the virtual serial models
against the forward kinematics, and the joint maps (Eq. 9.26 included)."""
import math

import numpy as np
import pytest
import sympy as sp

from derive.kinematics.frames import rot_x
from derive.robots import impass as derivation
from parloco_gen import UnreachableError, impass

rng_seed = 20100318
GEOMETRY = impass.Geometry()
T1, T2, D2, g = derivation.Theta1, derivation.Theta2, derivation.D2, derivation.gamma


def _numeric(expr, values):
    return float(sp.sympify(expr).subs(values))


def _random_values(rng, symbols, low=-3.0, high=3.0):
    return {s: float(rng.uniform(low, high)) for s in symbols}


def test_eq_9_3_as_printed_is_a_left_handed_rotation():
    theta = sp.Symbol("theta", real=True)
    assert sp.simplify(derivation.wheel_rotation(theta) - rot_x(-theta)) == sp.zeros(4, 4)


def _printed_eq_9_13_star(beta, ld):
    """Eq. 9.13* transcribed from the thesis."""
    c, s = sp.cos, sp.sin
    return sp.Matrix([
        [c(beta), s(beta) * s(g), c(g) * s(beta), ld / 2 + D2 * s(beta)],
        [s(T1) * s(beta), c(T1) * c(g) - c(beta) * s(T1) * s(g),
         -c(beta) * c(g) * s(T1) - c(T1) * s(g), -D2 * c(beta) * s(T1)],
        [-c(T1) * s(beta), s(T1) * c(g) + c(beta) * c(T1) * s(g),
         c(T1) * c(beta) * c(g) - s(T1) * s(g), D2 * c(T1) * c(beta)],
        [0, 0, 0, 1]])


def test_eq_9_13_star_matches_the_printed_matrix():
    """The chain with R_y(beta) (erratum: the printed Eq. 9.13 has R_x) is the printed 9.13*."""
    ld, beta = derivation.parallel_constants()
    difference = derivation.virtual_pose_parallel() - _printed_eq_9_13_star(beta, ld)
    rng = np.random.default_rng(rng_seed)
    for _ in range(20):
        values = _random_values(rng, [T1, D2, g, derivation.dd])
        values[derivation.l_a] = float(rng.uniform(5, 30))
        assert max(abs(_numeric(x, values)) for x in difference) < 1e-12


def test_eq_9_13_with_r_x_beta_as_printed_is_wrong():
    ld, beta = derivation.parallel_constants()
    printed_chain = (rot_x(T1) * derivation.translation(x=ld / 2) * rot_x(beta)
                     * derivation.translation(z=D2) * rot_x(g))
    values = {T1: 0.3, D2: 12.0, g: 0.5, derivation.dd: 4.0, derivation.l_a: 16.0}
    difference = printed_chain - _printed_eq_9_13_star(beta, ld)
    assert max(abs(_numeric(x, values)) for x in difference) > 0.1


def test_eq_9_13_double_star():
    printed = sp.Matrix([
        [1, 0, 0, derivation.l_a / 2],
        [0, sp.cos(T1 + g), -sp.sin(T1 + g), -D2 * sp.sin(T1)],
        [0, sp.sin(T1 + g), sp.cos(T1 + g), D2 * sp.cos(T1)],
        [0, 0, 0, 1]])
    derived = derivation.virtual_pose_parallel_equal()
    assert sp.simplify(derived - printed) == sp.zeros(4, 4)
    at_zero = derivation.virtual_pose_parallel().subs(derivation.dd, 0)
    assert sp.simplify(at_zero - derived) == sp.zeros(4, 4)


def test_skew_model_matches_eqs_9_28_9_34_9_37():
    """The reconstructed Eq. 9.14 reproduces, term by term, the entries the thesis prints."""
    c, s = sp.cos, sp.sin
    _, r, a, alpha = derivation.skew_constants()
    e = derivation.e_dist
    pose = derivation.virtual_pose_skew()
    T3 = T2 + g
    printed = {
        (0, 1): -c(T3) * s(alpha),                                                  # 9.28.1
        (1, 1): c(alpha) * c(T1) * c(T3) - s(T1) * s(T3),                          # 9.28.1-2
        (2, 1): c(alpha) * s(T1) * c(T3) + c(T1) * s(T3),                          # 9.28.2-3
        (0, 3): e / 2 + r * s(alpha) * s(T2),                                       # 9.34
        (1, 3): -(a + r * c(T2)) * s(T1) - r * c(alpha) * c(T1) * s(T2),           # 9.34
    }
    Ca, Cb, Cc = derivation.C_a, derivation.C_b, derivation.C_c
    tail_height = (c(T1) * (a + r * c(T2) + Cc * c(T3) + Cb * s(T3))
                   + s(T1) * (Ca * s(alpha) + c(alpha) * (Cb * c(T3) - r * s(T2) - Cc * s(T3))))
    height = derivation.tail_in_ground(pose)[2]                                     # 9.37.3
    rng = np.random.default_rng(rng_seed + 1)
    for _ in range(20):
        values = _random_values(rng, [T1, T2, g, Ca, Cb, Cc])
        values[derivation.l_a] = float(rng.uniform(5, 30))
        values[e] = values[derivation.l_a] + float(rng.uniform(0.5, 20))
        for (row, col), expr in printed.items():
            assert abs(_numeric(pose[row, col] - expr, values)) < 1e-12, (row, col)
        assert abs(_numeric(height - tail_height, values)) < 1e-11


def test_skew_joint_map_is_the_notes_squared_form():
    """d1^2 = 2r^2 - sqrt(3) r^2 sin Theta2 + r^2 cos Theta2, d2^2 = 2r^2 + sqrt(3) ..., and
    Eq. 9.4*: d1^2 - d1 d2 + d2^2 = c^2 = 3 r^2, with d1 + d2 >= 0 on |Theta2| <= pi."""
    r = sp.Symbol("r", positive=True)
    theta, s1, s2 = derivation.actual_from_virtual_skew((T1, T2, g), r)
    sq3 = sp.sqrt(3)
    assert sp.simplify(sp.expand_trig(s1**2 - (2 * r**2 - sq3 * r**2 * sp.sin(T2) + r**2 * sp.cos(T2)))) == 0
    assert sp.simplify(sp.expand_trig(s2**2 - (2 * r**2 + sq3 * r**2 * sp.sin(T2) + r**2 * sp.cos(T2)))) == 0
    assert sp.simplify(sp.expand_trig(s1**2 - s1 * s2 + s2**2 - 3 * r**2)) == 0
    assert sp.simplify(theta - (g + T2 / 2 + sp.pi / 6)) == 0
    for value in np.linspace(-math.pi, math.pi, 41):
        assert float((s1 + s2).subs({r: 1.0, T2: value})) >= -1e-15


def test_skew_joint_map_inverse():
    theta2, gam, c = derivation.virtual_from_actual_skew_angles()
    th, s1, s2 = derivation.JOINTS
    r = c / sp.sqrt(3)
    back = derivation.actual_from_virtual_skew((T1, theta2, gam), r)
    rng = np.random.default_rng(rng_seed + 2)
    for _ in range(50):
        values = {th: rng.uniform(-3, 3), s1: rng.uniform(0.1, 25), s2: rng.uniform(0.1, 25)}
        computed = [_numeric(x, values) for x in back]
        assert abs(computed[0] - values[th]) < 1e-12
        assert abs(computed[1] - values[s1]) < 1e-11 and abs(computed[2] - values[s2]) < 1e-11


def _random_joints(rng, contact):
    return rng.uniform(-math.pi, math.pi), rng.uniform(0.0, 23.5), rng.uniform(0.0, 23.5)


@pytest.mark.parametrize("contact", ["parallel", "skew"])
def test_virtual_serial_pose_equals_forward_kinematics(contact):
    """H from the virtual serial model = H from Eqs. 9.1-9.8, both tangent branches (1e-12)."""
    rng = np.random.default_rng(rng_seed + 3)
    checked = 0
    while checked < 300:
        theta, d1, d2 = _random_joints(rng, contact)
        try:
            fk = impass.forward_kinematics(theta, d1, d2, contact=contact)
        except UnreachableError:
            continue
        topology = ({"spoke_difference": fk.spoke_difference} if contact == "parallel"
                    else {"contact_distance": fk.contact_distance})
        for result in (fk, fk.alternate):
            pose = impass.virtual_serial_pose(result.virtual_joints, contact, **topology)
            np.testing.assert_allclose(pose, result.pose, rtol=0, atol=1e-12)
        checked += 1


def test_parallel_equal_spokes_uses_eq_9_13_double_star():
    fk = impass.forward_kinematics(0.4, 12.0, 12.0)
    assert fk.spoke_difference == 0.0
    pose = impass.virtual_serial_pose(fk.virtual_joints, "parallel", spoke_difference=0.0)
    np.testing.assert_allclose(pose, fk.pose, atol=1e-12)
    np.testing.assert_allclose(pose[0], [1, 0, 0, GEOMETRY.axle_length / 2], atol=1e-15)


@pytest.mark.parametrize("contact", ["parallel", "skew"])
def test_joint_maps_and_eq_9_26_recover_the_joints(contact):
    rng = np.random.default_rng(rng_seed + 4)
    checked = 0
    while checked < 200:
        theta, d1, d2 = _random_joints(rng, contact)
        try:
            fk = impass.forward_kinematics(theta, d1, d2, contact=contact)
        except UnreachableError:
            continue
        topology = ({"spoke_difference": fk.spoke_difference} if contact == "parallel"
                    else {"contact_distance": fk.contact_distance})
        for result in (fk, fk.alternate):
            joints = impass.actual_joints(result.virtual_joints, contact, **topology)
            np.testing.assert_allclose(joints, [theta, d1, d2], atol=1e-10)
            from_pose = impass.joints_from_pose(result.pose, contact, **topology)
            np.testing.assert_allclose(from_pose, [theta, d1, d2], atol=1e-10)
        checked += 1


def test_eq_9_26_with_a_negative_spoke_gives_the_equivalent_configuration():
    """d1 = |H1 P1| >= 0 in Eq. 9.26: (theta, -d1, -d2) is read back as (theta + pi, d1, d2),
    the same spoke tips and the same pose."""
    fk = impass.forward_kinematics(0.3, -8.0, -12.0)
    joints = impass.joints_from_pose(fk.pose, "parallel", spoke_difference=fk.spoke_difference)
    assert joints[1] > 0
    other = impass.forward_kinematics(*joints)
    np.testing.assert_allclose(other.pose, fk.pose, atol=1e-12)
    assert abs(math.remainder(joints[0] - 0.3 - math.pi, 2 * math.pi)) < 1e-12


def test_forward_kinematics_batch_matches_single():
    rng = np.random.default_rng(rng_seed + 5)
    theta, d1, d2 = rng.uniform(-1, 1, 20), rng.uniform(5, 20, 20), rng.uniform(5, 20, 20)
    for contact in ("parallel", "skew"):
        batch = impass.forward_kinematics(theta, d1, d2, contact=contact)
        for k in range(20):
            if batch.status[k] != 0:
                assert np.all(np.isnan(batch.pose[k]))
                continue
            single = impass.forward_kinematics(theta[k], d1[k], d2[k], contact=contact)
            np.testing.assert_array_equal(batch.pose[k], single.pose)
            np.testing.assert_array_equal(batch.alternate_pose[k], single.alternate.pose)
            np.testing.assert_array_equal(batch.virtual_joints[k], single.virtual_joints)


def test_virtual_serial_pose_batch_matches_single():
    virtual = np.random.default_rng(rng_seed + 6).uniform(-2, 2, (7, 3))
    batch = impass.virtual_serial_pose(virtual, "skew", contact_distance=20.0)
    assert batch.shape == (7, 4, 4)
    for k in range(7):
        np.testing.assert_array_equal(batch[k], impass.virtual_serial_pose(
            virtual[k], "skew", contact_distance=20.0))


def test_ch7_8_names_are_reexported_and_take_this_geometry():
    """parloco_gen.impass re-exports the Ch. 6-8 API of _impass_topology (its planned home);
    those functions accept impass.Geometry (the topology module's Geometry was a stand-in)."""
    from parloco_gen import _impass_topology

    for name in _impass_topology.__all__:
        if name != "Geometry":
            assert getattr(impass, name) is getattr(_impass_topology, name)
            assert name in impass.__all__
    case = impass.contact_case("1-1: parallel & unequal", geometry=impass.Geometry(axle_length=12.0))
    assert case.geometry.axle_length == 12.0
