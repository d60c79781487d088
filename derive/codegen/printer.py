"""The C99 expression printer used for every generated closed form.

Rules (tested as golden strings in tests/test_printer.py):
- small integer powers are products (``x*x``, ``x*x*x``), not ``pow(x, 2)``;
- ``x**(1/2)`` is ``sqrt(x)``, ``x**(-1)`` is ``1.0/x``;
- dyadic rationals are exact decimal literals (``0.5``), other rationals ``(1.0/3.0)``;
- every numeric literal is a double literal, so no integer division can appear;
- pi is the named constant ``PARLOCO_PI`` from parloco_common.h;
- atan2 is ``parloco_atan2`` (parloco_common.c: 2 ulp, several times faster than libm's).
"""
from __future__ import annotations

from fractions import Fraction

import sympy as sp
from sympy.printing.c import C99CodePrinter


def _double_literal(value: Fraction) -> str:
    """Shortest decimal that round-trips to the double nearest ``value``."""
    text = repr(float(value))
    if "." not in text and "e" not in text and "inf" not in text:
        text += ".0"
    return text


def _is_dyadic(q: int) -> bool:
    return q > 0 and (q & (q - 1)) == 0


class ParlocoCPrinter(C99CodePrinter):
    """C99 printer with the project's expression rules (see module docstring)."""

    _default_settings = dict(C99CodePrinter._default_settings)

    def __init__(self, settings=None):
        super().__init__(settings)
        # atan2 goes through the runtime's faster kernel (parloco_common.c), same accuracy class.
        self.known_functions = dict(self.known_functions, atan2="parloco_atan2")

    def _print_Pow(self, expr: sp.Pow) -> str:  # noqa: N802 (SymPy's naming)
        base, exp = expr.base, expr.exp
        prec = sp.printing.precedence.precedence(expr)
        if exp == sp.S.Half:
            return f"sqrt({self._print(base)})"
        if exp == -sp.S.Half:
            return f"(1.0/sqrt({self._print(base)}))"
        if exp.is_Integer and 1 < abs(int(exp)) <= 4:
            factor = self.parenthesize(base, prec)
            product = "*".join([factor] * abs(int(exp)))
            return f"({product})" if exp > 0 else f"(1.0/({product}))"
        if exp == -1:
            return f"(1.0/{self.parenthesize(base, prec)})"
        return f"pow({self._print(base)}, {self._print(exp)})"

    def _print_Rational(self, expr: sp.Rational) -> str:  # noqa: N802
        p, q = int(expr.p), int(expr.q)
        if _is_dyadic(q):
            return _double_literal(Fraction(p, q))
        return f"({_double_literal(Fraction(p))}/{_double_literal(Fraction(q))})"

    def _print_Integer(self, expr: sp.Integer) -> str:  # noqa: N802
        return _double_literal(Fraction(int(expr)))

    def _print_Float(self, expr: sp.Float) -> str:  # noqa: N802
        return _double_literal(Fraction(float(expr)))

    def _print_Pi(self, expr: sp.Expr) -> str:  # noqa: N802
        return "PARLOCO_PI"

    def _print_Exp1(self, expr: sp.Expr) -> str:  # noqa: N802
        return "exp(1.0)"


# math_macros={} stops SymPy from emitting M_PI_2, M_SQRT2, ... (POSIX, not C99).
_PRINTER = ParlocoCPrinter({"math_macros": {}})


def ccode(expr: sp.Expr) -> str:
    """C99 source text for one scalar expression."""
    return _PRINTER.doprint(sp.sympify(expr))
