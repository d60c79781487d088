"""The chain leg model (derive/legs/chain.py) and parloco_sincos against the product of
exponentials, the C library and mpmath: the kernels the batch calls and the tracker use."""
import math
import sys
from pathlib import Path

import mpmath
import numpy as np
import pytest

from parloco_gen._core import ffi, lib
from parloco_gen.robot import Robot

sys.path.insert(0, str(Path(__file__).parent / "robots"))
import erd  # noqa: E402


def _ptr(array):
    return ffi.from_buffer("double[]", array)


def _ulp_error(value, exact):
    return abs(value - exact) / math.ulp(abs(exact)) if exact != 0 else abs(value)


def test_sincos_within_two_ulp_of_the_exact_value():
    rng = np.random.default_rng(3)
    near_quadrants = np.arange(-2000, 2000) * (math.pi / 2) + rng.uniform(-1e-9, 1e-9, 4000)
    xs = np.concatenate([rng.uniform(-1e6, 1e6, 4000), rng.uniform(-10, 10, 8000),
                         rng.uniform(-1e-3, 1e-3, 2000), near_quadrants, [0.0, -0.0, 1e-300, math.pi / 4]])
    sine, cosine = ffi.new("double *"), ffi.new("double *")
    worst = 0.0
    for x in xs:
        lib.parloco_sincos(float(x), sine, cosine)
        with mpmath.workdps(40):
            exact_sin = float(mpmath.sin(mpmath.mpf(float(x))))
            exact_cos = float(mpmath.cos(mpmath.mpf(float(x))))
        worst = max(worst, _ulp_error(sine[0], exact_sin), _ulp_error(cosine[0], exact_cos))
    assert worst <= 2.0, f"worst error {worst:.2f} ulp"


def test_sincos_beyond_its_range_is_the_c_library():
    sine, cosine = ffi.new("double *"), ffi.new("double *")
    for x in (1e6 + 1.0, -3e7, 1e300):
        lib.parloco_sincos(x, sine, cosine)
        assert (sine[0], cosine[0]) == (math.sin(x), math.cos(x))
    for x in (math.nan, math.inf, -math.inf):
        lib.parloco_sincos(x, sine, cosine)
        assert math.isnan(sine[0]) and math.isnan(cosine[0])


def _random_poe(rng, aligned):
    axes = rng.normal(size=(3, 3))
    if aligned:  # coordinate axes, signs flipped: the URDFs' usual case
        axes = np.eye(3)[rng.permutation(3)] * rng.choice([-1.0, 1.0], size=(3, 1))
    axes /= np.linalg.norm(axes, axis=1, keepdims=True)
    return np.concatenate([axes.ravel(), rng.normal(size=9) * 0.3, rng.normal(size=3) * 0.3])


def _chain(poe):
    chain = np.empty(lib.PARLOCO_LEG_CHAIN_SIZE)
    assert lib.parloco_leg_chain_from_poe(_ptr(poe), _ptr(chain)) == lib.PARLOCO_OK
    return chain


def _both(poe, chain, q):
    f1, j1, f2, j2 = np.empty(3), np.empty(9), np.empty(3), np.empty(9)
    lib.parloco_leg_foot_and_jacobian(_ptr(poe), _ptr(q), _ptr(f1), _ptr(j1))
    lib.parloco_leg_chain_foot_and_jacobian(_ptr(chain), _ptr(q), _ptr(f2), _ptr(j2))
    return f1, j1, f2, j2


def test_chain_kernels_equal_the_product_of_exponentials_on_random_legs():
    rng = np.random.default_rng(11)
    for trial in range(1500):
        poe = _random_poe(rng, aligned=trial % 2 == 0)
        chain = _chain(poe)
        q = rng.uniform(-7.0, 7.0, 3) if trial % 5 else rng.uniform(-1e5, 1e5, 3)
        f1, j1, f2, j2 = _both(poe, chain, q)
        assert np.allclose(f2, f1, rtol=0, atol=1e-14), trial
        assert np.allclose(j2, j1, rtol=0, atol=1e-14), trial
        foot = np.empty(3)
        lib.parloco_leg_chain_foot(_ptr(chain), _ptr(q), _ptr(foot))
        assert np.array_equal(foot, f2)


@pytest.mark.parametrize("name", ["go1", "anymal_c", "hyq"])
def test_chain_kernels_equal_the_product_of_exponentials_on_real_legs(name):
    robot = Robot.from_urdf(erd.urdf_path(name))
    rng = np.random.default_rng(5)
    for leg in range(robot.n_legs):
        poe = np.ascontiguousarray(robot.legs[leg]._poe)
        chain = _chain(poe)
        for q in rng.uniform(-math.pi, math.pi, (200, 3)):
            f1, j1, f2, j2 = _both(poe, chain, q)
            assert np.allclose(f2, f1, rtol=0, atol=1e-15) and np.allclose(j2, j1, rtol=0, atol=1e-15)


def test_chain_from_a_bad_model_is_refused_and_nan():
    rng = np.random.default_rng(2)
    chain = np.zeros(lib.PARLOCO_LEG_CHAIN_SIZE)
    for k, value in ((0, math.nan), (10, math.inf), (0, 2.0)):  # NaN, inf, an axis of length != 1
        poe = _random_poe(rng, aligned=True)
        poe[k] = value
        assert lib.parloco_leg_chain_from_poe(_ptr(poe), _ptr(chain)) == lib.PARLOCO_BAD_INPUT
        assert np.all(np.isnan(chain))
    assert lib.parloco_leg_chain_from_poe(ffi.NULL, _ptr(chain)) == lib.PARLOCO_BAD_INPUT


def test_batched_feet_and_jacobians_in_lanes_equal_the_single_legs():
    """parloco_leg_feet_and_jacobians_batch (chain models, PARLOCO_LANES = 4 items per SIMD
    kernel call): n not a multiple of the lanes, refused items among them (NaN, an angle beyond
    PARLOCO_LEG_MAX_ANGLE: their outputs NaN, the other lanes unaffected)."""
    rng = np.random.default_rng(17)
    n_legs, n = 3, 2 * 4 + 3
    poe = np.concatenate([_random_poe(rng, aligned=leg == 0) for leg in range(n_legs)])
    joints = rng.uniform(-4.0, 4.0, (n, n_legs, 3))
    joints[4, 1, 2] = math.nan
    joints[6, 2, 0] = 3e6
    feet, jacobians = np.empty((n, n_legs, 3)), np.empty((n, n_legs, 3, 3))
    status = np.empty(n, dtype=np.intc)
    lib.parloco_leg_feet_and_jacobians_batch(n, n_legs, _ptr(poe), _ptr(joints), _ptr(feet), _ptr(jacobians),
                                             ffi.from_buffer("int[]", status))
    assert list(np.flatnonzero(status != lib.PARLOCO_OK)) == [4, 6]
    assert np.all(np.isnan(feet[[4, 6]])) and np.all(np.isnan(jacobians[[4, 6]]))
    for k in set(range(n)) - {4, 6}:
        for leg in range(n_legs):
            f, j = np.empty(3), np.empty(9)
            lib.parloco_leg_foot_and_jacobian(_ptr(np.ascontiguousarray(poe[21 * leg:21 * leg + 21])),
                                              _ptr(np.ascontiguousarray(joints[k, leg])), _ptr(f), _ptr(j))
            assert np.allclose(feet[k, leg], f, rtol=0, atol=1e-14)
            assert np.allclose(jacobians[k, leg].ravel(), j, rtol=0, atol=1e-14)
