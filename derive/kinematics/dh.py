"""Standard Denavit-Hartenberg transform (Spong's convention, thesis Sec. 1.2 [53])."""
from __future__ import annotations

import sympy as sp

from .frames import rot_x, rot_z, translation


def dh_transform(theta: sp.Expr, d: sp.Expr, a: sp.Expr, alpha: sp.Expr) -> sp.Matrix:
    """H_{k-1}^{k} = Rz(theta) Tz(d) Tx(a) Rx(alpha)."""
    return rot_z(theta) * translation(z=d) * translation(x=a) * rot_x(alpha)


def chain(*transforms: sp.Matrix) -> sp.Matrix:
    """Product of transforms, left to right."""
    out = sp.eye(4)
    for t in transforms:
        out = out * t
    return out
