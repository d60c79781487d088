"""parloco_atan2 (the generated code's atan2) against the C library and mpmath."""
import math

import mpmath
import numpy as np

from parloco_gen._core import lib


def _ulp_error(value, exact):
    return abs(value - exact) / math.ulp(abs(exact)) if exact != 0 else abs(value)


def test_random_arguments_within_two_ulp_of_the_exact_value():
    rng = np.random.default_rng(7)
    worst = 0.0
    for _ in range(20000):
        scale = 10.0 ** rng.uniform(-30, 30)
        y, x = rng.normal(size=2) * [scale, 10.0 ** rng.uniform(-30, 30)]
        exact = float(mpmath.atan2(mpmath.mpf(y), mpmath.mpf(x)))
        worst = max(worst, _ulp_error(lib.parloco_atan2(y, x), exact))
    assert worst <= 2.0, f"worst error {worst:.2f} ulp"


def test_dense_unit_circle_and_reduction_boundaries():
    tan_pi_8 = math.tan(math.pi / 8)
    angles = np.concatenate([np.linspace(-math.pi, math.pi, 20001),
                             [math.atan(tan_pi_8) + d for d in (-1e-15, 0, 1e-15)]])
    worst = 0.0
    for a in angles:
        y, x = math.sin(a), math.cos(a)
        exact = float(mpmath.atan2(mpmath.mpf(y), mpmath.mpf(x)))
        worst = max(worst, _ulp_error(lib.parloco_atan2(y, x), exact))
    assert worst <= 2.0, f"worst error {worst:.2f} ulp"


def test_special_values_match_the_c_library():
    specials = [0.0, -0.0, 1.0, -1.0, math.inf, -math.inf, math.nan, 5e-324, -5e-324,
                1e-310, 1e300, -1e300, 2.0**600, 2.0**-600]
    for y in specials:
        for x in specials:
            ours, reference = lib.parloco_atan2(y, x), math.atan2(y, x)
            if math.isnan(reference):
                assert math.isnan(ours), (y, x)
            else:
                assert ours == reference or _ulp_error(ours, reference) <= 2.0, (y, x, ours, reference)
                assert math.copysign(1.0, ours) == math.copysign(1.0, reference), (y, x)
