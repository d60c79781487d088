"""Screws, Plücker lines and the reciprocal product (thesis Sec. 4.1, Eqs. 4.1-4.2).

Conventions used throughout parloco_gen:

- a unit *screw* (or a line, a zero-pitch screw) is the 6-vector ``$ = [S; So]``: its
  direction S and its moment ``So = r x S`` about the origin for any point r on the axis
  (thesis Sec. 4.4: "the dual unit So = r x S");
- a *twist* is ``[w; v]``: angular velocity and the velocity of the point at the origin;
- the *screw transpose* of ``[S; So]`` is ``[So; S]``, so that ``transpose($r) . twist`` is
  the reciprocal (virtual-work) product ``S . v + So . w`` (the rows of J_x in Eq. 4.10);
- two screws are reciprocal when their reciprocal product vanishes (Eq. 4.2); two lines are
  reciprocal exactly when they intersect or are parallel.
"""
from __future__ import annotations

import sympy as sp


def cross(a: sp.Matrix, b: sp.Matrix) -> sp.Matrix:
    """a x b for 3x1 matrices (no simplification, so CSE sees the structure)."""
    return sp.Matrix([a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]])


def dot(a: sp.Matrix, b: sp.Matrix) -> sp.Expr:
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def line(point: sp.Matrix, direction: sp.Matrix) -> sp.Matrix:
    """Plücker coordinates [S; So] = [direction; point x direction] (Eqs. 4.5-4.9)."""
    return sp.Matrix([*direction, *cross(point, direction)])


def screw_transpose(screw: sp.Matrix) -> sp.Matrix:
    """[S; So] -> [So; S]: the row of J_x that dots a twist [w; v] (Eq. 4.10)."""
    return sp.Matrix([*screw[3:, 0], *screw[:3, 0]])


def reciprocal_product(a: sp.Matrix, b: sp.Matrix) -> sp.Expr:
    """S_a . So_b + So_a . S_b: zero when the two screws are reciprocal (Eq. 4.2)."""
    return dot(a[:3, 0], b[3:, 0]) + dot(a[3:, 0], b[:3, 0])
