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


def rigidity_residuals(transform: sp.Matrix) -> tuple[sp.Expr, ...]:
    """What must vanish for a rigid transform: the six distinct entries of R^T R - I,
    det(R) - 1, and the last row minus (0, 0, 0, 1)."""
    rotation = transform[:3, :3]
    gram = rotation.T * rotation - sp.eye(3)
    upper = [gram[i, j] for i in range(3) for j in range(i, 3)]
    last_row = [transform[3, k] - (1 if k == 3 else 0) for k in range(4)]
    return (*upper, rotation.det(method="berkowitz") - 1, *last_row)


def spec_rigidity_residuals():
    """The derived check behind parloco_check_rigid_transform (parloco_common.c)."""
    from derive.codegen.spec import Arg, FunctionSpec, Output

    symbols = sp.symbols("T_0:16", real=True)
    residuals = rigidity_residuals(sp.Matrix(4, 4, symbols))
    return FunctionSpec(
        name="common_rigidity_residuals",
        brief="Residuals that vanish exactly for a rigid transform.",
        equation="Eqs. 2.2-2.3 (R^T is the inverse of R only for a rotation)",
        inputs=(Arg.array_arg("transform", symbols, "4x4 row-major transform"),),
        outputs=(Output("residuals", "R^T R - I (upper triangle, 6), det R - 1, last row - "
                        "(0, 0, 0, 1) (4)", residuals),),
        static=True,
    )


# Trigonometry-free elementary rotations: the cosine and sine of the angle are free symbols
# (or expressions), so that a chain can be evaluated from (cos, sin) pairs that an inverse
# kinematics step produced algebraically, without calling sin/cos at run time.
# rot_x(angle) == rot_x_cs(cos(angle), sin(angle)), and likewise for y and z.

def rot_x_cs(c: sp.Expr, s: sp.Expr) -> sp.Matrix:
    return sp.Matrix([[1, 0, 0, 0], [0, c, -s, 0], [0, s, c, 0], [0, 0, 0, 1]])


def rot_y_cs(c: sp.Expr, s: sp.Expr) -> sp.Matrix:
    return sp.Matrix([[c, 0, s, 0], [0, 1, 0, 0], [-s, 0, c, 0], [0, 0, 0, 1]])


def rot_z_cs(c: sp.Expr, s: sp.Expr) -> sp.Matrix:
    return sp.Matrix([[c, -s, 0, 0], [s, c, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]])
