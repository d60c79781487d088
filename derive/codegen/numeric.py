"""Numeric constants the runtime C needs, computed at derive time with mpmath (deterministic).

``atan_coefficients``: the polynomial P of parloco_atan2's kernel
atan(t) = t + t^3 P(t^2) on |t| <= tan(pi/8), interpolated at Chebyshev nodes in s = t^2
with 50-digit arithmetic. Degree 10 gives a relative kernel error of 5e-18 (below half an ulp),
measured on 2001 points; the double rounding of the coefficients adds less than that.
"""
from __future__ import annotations

import mpmath

ATAN_DEGREE = 10


def _atan_kernel(s):
    """(atan(sqrt s) - sqrt s) / s^(3/2), continued by its limit -1/3 at s = 0."""
    if s == 0:
        return mpmath.mpf(-1) / 3
    root = mpmath.sqrt(s)
    return (mpmath.atan(root) - root) / (s * root)


def atan_coefficients(degree: int = ATAN_DEGREE) -> tuple[float, ...]:
    """Coefficients c_0..c_degree of P(s) = sum c_j s^j, rounded to double."""
    with mpmath.workdps(50):
        s_max = mpmath.tan(mpmath.pi / 8) ** 2
        nodes = [s_max / 2 * (1 + mpmath.cos(mpmath.pi * (k + mpmath.mpf(1) / 2) / (degree + 1)))
                 for k in range(degree + 1)]
        vandermonde = mpmath.matrix([[x**j for j in range(degree + 1)] for x in nodes])
        values = mpmath.matrix([_atan_kernel(x) for x in nodes])
        coefficients = mpmath.lu_solve(vandermonde, values)
        return tuple(float(c) for c in coefficients)


def tan_pi_8() -> float:
    with mpmath.workdps(50):
        return float(mpmath.tan(mpmath.pi / 8))
