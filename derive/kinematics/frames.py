"""Elementary homogeneous transforms (4x4 SymPy matrices), right-handed, active rotations."""
from __future__ import annotations

import sympy as sp


def rot_x(angle: sp.Expr) -> sp.Matrix:
    c, s = sp.cos(angle), sp.sin(angle)
    return sp.Matrix([[1, 0, 0, 0], [0, c, -s, 0], [0, s, c, 0], [0, 0, 0, 1]])


def rot_y(angle: sp.Expr) -> sp.Matrix:
    c, s = sp.cos(angle), sp.sin(angle)
    return sp.Matrix([[c, 0, s, 0], [0, 1, 0, 0], [-s, 0, c, 0], [0, 0, 0, 1]])


def rot_z(angle: sp.Expr) -> sp.Matrix:
    c, s = sp.cos(angle), sp.sin(angle)
    return sp.Matrix([[c, -s, 0, 0], [s, c, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]])


def translation(x: sp.Expr = 0, y: sp.Expr = 0, z: sp.Expr = 0) -> sp.Matrix:
    return sp.Matrix([[1, 0, 0, x], [0, 1, 0, y], [0, 0, 1, z], [0, 0, 0, 1]])


def homogeneous(rotation: sp.Matrix, position: sp.Matrix) -> sp.Matrix:
    out = sp.eye(4)
    out[:3, :3] = rotation
    out[:3, 3] = position
    return out


def rigid_inverse(transform: sp.Matrix) -> sp.Matrix:
    """Inverse of a rigid transform: [R^T, -R^T p] (Eqs. 2.2-2.3)."""
    rotation_t = transform[:3, :3].T
    return homogeneous(rotation_t, -rotation_t * transform[:3, 3])


def symbolic_transform(prefix: str) -> tuple[sp.Matrix, tuple[sp.Symbol, ...]]:
    """A 4x4 rigid transform of free symbols ``prefix_0 .. prefix_11`` (rows 0-2, row-major).

    The last row is the constant [0, 0, 0, 1]; the C parameter is the full 16-entry array.
    """
    symbols = sp.symbols(f"{prefix}_0:16", real=True)
    matrix = sp.Matrix(4, 4, list(symbols[:12]) + [0, 0, 0, 1])
    return matrix, tuple(symbols)
