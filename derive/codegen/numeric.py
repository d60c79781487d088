"""Numeric constants the runtime C needs, computed at derive time with mpmath (deterministic).

``atan_coefficients``: the polynomial P of parloco_atan2's kernel
atan(t) = t + t^3 P(t^2) on |t| <= tan(pi/8), interpolated at Chebyshev nodes in s = t^2
with 50-digit arithmetic. Degree 10 gives a relative kernel error of 5e-18 (below half an ulp),
measured on 2001 points; the double rounding of the coefficients adds less than that.

``sin_coefficients`` / ``cos_coefficients``: parloco_sincos's kernels on the reduced angle
|r| <= pi/4, sin r = r + r^3 P(r^2) and cos r = 1 - r^2/2 + r^4 Q(r^2), interpolated the same
way (degree 7 each: kernel errors below 1e-19, far under half an ulp), and ``half_pi_split``:
pi/2 = P1 + P2 + P3 with P1 and P2 of 33 significant bits, so that n P1 and n P2 are exact for
|n| < 2^20 (Cody and Waite's reduction r = ((x - n P1) - n P2) - n P3, |x| <= 1e6).
"""
from __future__ import annotations

import mpmath

ATAN_DEGREE = 10
SINCOS_DEGREE = 7


def _atan_kernel(s):
    """(atan(sqrt s) - sqrt s) / s^(3/2), continued by its limit -1/3 at s = 0."""
    if s == 0:
        return mpmath.mpf(-1) / 3
    root = mpmath.sqrt(s)
    return (mpmath.atan(root) - root) / (s * root)


def atan_coefficients(degree: int = ATAN_DEGREE) -> tuple[float, ...]:
    """Coefficients c_0..c_degree of P(s) = sum c_j s^j, rounded to double."""
    with mpmath.workdps(50):
        return _chebyshev_fit(_atan_kernel, mpmath.tan(mpmath.pi / 8) ** 2, degree)


def _chebyshev_fit(kernel, s_max, degree: int) -> tuple[float, ...]:
    """The degree-``degree`` polynomial through ``kernel`` at the Chebyshev nodes of [0, s_max]
    (in the caller's mpmath precision), its coefficients lowest first, rounded to double."""
    nodes = [s_max / 2 * (1 + mpmath.cos(mpmath.pi * (k + mpmath.mpf(1) / 2) / (degree + 1)))
             for k in range(degree + 1)]
    vandermonde = mpmath.matrix([[x**j for j in range(degree + 1)] for x in nodes])
    values = mpmath.matrix([kernel(x) for x in nodes])
    return tuple(float(c) for c in mpmath.lu_solve(vandermonde, values))


def _sin_kernel(s):
    """(sin(sqrt s) - sqrt s) / s^(3/2), continued by its limit -1/6 at s = 0."""
    if s == 0:
        return mpmath.mpf(-1) / 6
    root = mpmath.sqrt(s)
    return (mpmath.sin(root) - root) / (s * root)


def _cos_kernel(s):
    """(cos(sqrt s) - 1 + s/2) / s^2, continued by its limit 1/24 at s = 0."""
    if s == 0:
        return mpmath.mpf(1) / 24
    return (mpmath.cos(mpmath.sqrt(s)) - 1 + s / 2) / (s * s)


def _reduced_range():
    return (mpmath.pi / 4 * mpmath.mpf("1.0001")) ** 2  # |r| a hair above pi/4 after rounding n


def sin_coefficients(degree: int = SINCOS_DEGREE) -> tuple[float, ...]:
    with mpmath.workdps(50):
        return _chebyshev_fit(_sin_kernel, _reduced_range(), degree)


def cos_coefficients(degree: int = SINCOS_DEGREE) -> tuple[float, ...]:
    with mpmath.workdps(50):
        return _chebyshev_fit(_cos_kernel, _reduced_range(), degree)


def half_pi_split() -> tuple[float, float, float]:
    """(P1, P2, P3): pi/2 = P1 + P2 + P3 to about 2^-118, P1 and P2 of 33 significant bits."""
    with mpmath.workdps(60):
        rest = mpmath.pi / 2
        parts = []
        for _ in range(2):
            exponent = int(mpmath.floor(mpmath.log(abs(rest), 2)))
            quantum = mpmath.mpf(2) ** (exponent - 32)  # 33 bits: the leading one and 32 more
            part = mpmath.floor(rest / quantum) * quantum
            parts.append(float(part))
            rest -= part
        return parts[0], parts[1], float(rest)


def estrin_statements(coefficients: list[str], variable: str, result: str) -> list[str]:
    """C statements evaluating sum_j c_j x^j into `result` by Estrin's scheme.

    Horner's rule is one chain of n multiply-adds: in parloco_atan2 (degree 10) that chain was
    the longest latency of a whole-robot IK. Estrin pairs terms, c_2k + c_2k+1 x, then pairs the
    pairs with x^2, x^4, ...: depth about 2 log2(n) instead of 2n, the same number of flops
    plus log2(n) squarings. `coefficients` are C literals, lowest degree first.
    """
    terms = list(coefficients)
    lines: list[str] = []
    power, level = variable, 0
    while len(terms) > 2:
        level += 1
        paired = []
        for k in range(0, len(terms) - 1, 2):
            name = f"{result}_{level}_{k // 2}"
            lines.append(f"const double {name} = {terms[k]} + {terms[k + 1]} * {power};")
            paired.append(name)
        if len(terms) % 2:
            paired.append(terms[-1])  # an odd one out waits for the next level
        square = f"{variable}_pow{2 ** level}"
        lines.append(f"const double {square} = {power} * {power};")
        power, terms = square, paired
    lines.append(f"{result} = {terms[0]} + {terms[1]} * {power};" if len(terms) == 2
                 else f"{result} = {terms[0]};")
    return lines


def tan_pi_8() -> float:
    with mpmath.workdps(50):
        return float(mpmath.tan(mpmath.pi / 8))
