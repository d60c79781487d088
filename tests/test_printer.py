"""Golden strings for the C99 printer rules (derive/codegen/printer.py)."""
import sympy as sp

from derive.codegen.printer import ccode

x, y = sp.symbols("x y", real=True)


def test_small_powers_are_products():
    assert ccode(x**2) == "(x*x)"
    assert ccode(x**3) == "(x*x*x)"
    assert ccode((x + y) ** 2) == "((x + y)*(x + y))"


def test_roots_and_reciprocals():
    assert ccode(sp.sqrt(x)) == "sqrt(x)"
    assert ccode(1 / sp.sqrt(x)) == "(1.0/sqrt(x))"
    assert ccode(1 / x) == "(1.0/x)"
    assert ccode(x**-2) == "(1.0/(x*x))"
    assert ccode(x**7) == "pow(x, 7.0)"


def test_literals_are_doubles():
    assert ccode(sp.Rational(1, 2) * x) == "(0.5)*x"
    assert ccode(sp.Rational(1, 3)) == "(1.0/3.0)"
    assert ccode(sp.Integer(2) + x) == "x + 2.0"
    assert ccode(sp.Float(0.1)) == "0.1"


def test_pi_is_the_named_constant_not_a_posix_macro():
    assert ccode(sp.pi / 2) == "(0.5)*PARLOCO_PI"
    assert ccode(sp.pi) == "PARLOCO_PI"
    assert "M_" not in ccode(sp.sqrt(2) * sp.pi / 4 + sp.pi / 2)
