"""Leg classes: which closed form a leg of three revolute joints gets, and its model arrays.

A leg's description (axes w_i, points q_i, home foot p0 in the base frame at zero angles) is
classified from its axes:

- ``"R⊥R∥R"``: w1 perpendicular to w2 and w2 parallel to w3, to ``tolerance`` (the sine of
  the angle by which either fails, reported on the result). STriDER's legs and every quadruped
  leg of example-robot-data. Closed-form inverse kinematics, up to four branches
  (derive/legs/rprr.py), in the leg's canonical frame computed here.
- ``"general 3R"``: any other axes. The positioning problem eliminated to a univariate
  polynomial (derive/legs/general_3r.py), every real branch refined.

Both classes share the product-of-exponentials model of derive/legs/poe.py for the foot, the
foot Jacobian and the statics; that model is exact, so a leg classified R⊥R∥R within the
tolerance is refined by Newton's method on it after the closed form.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

RPRR = "R⊥R∥R"
GENERAL_3R = "general 3R"
DEFAULT_TOLERANCE = 1e-9  # sine of the angle off perpendicular / parallel

# derive/legs/rprr.py RPRR_MODEL, in order
RPRR_MODEL_FIELDS = (
    *(f"R_c_{k}" for k in range(9)), "o_c_0", "o_c_1", "o_c_2", "d", "a_x", "a_z", "L1", "L2",
    "cos_beta1", "sin_beta1", "cos_beta12", "sin_beta12", "s3", "home_side", "sin_skew", "cos_skew",
)


@dataclass(frozen=True)
class LegStructure:
    """The class of one leg and the model arrays its C kernels take.

    ``structure``: ``"R⊥R∥R"`` or ``"general 3R"``; ``perpendicularity``: |w1 . w2| (the sine
    of the angle by which axes 1 and 2 miss being perpendicular); ``parallelism``:
    |w2 x w3|; ``tolerance``: the bound both had to meet for ``"R⊥R∥R"``; ``poe``: the
    product-of-exponentials model (21,); ``rprr_model``: the canonical model (25,) of an
    R⊥R∥R leg, else None.
    """

    structure: str
    perpendicularity: float
    parallelism: float
    tolerance: float
    poe: np.ndarray = field(repr=False)
    rprr_model: np.ndarray | None = field(repr=False, default=None)


def poe_model(axes, points, foot) -> np.ndarray:
    """(w_1, w_2, w_3, q_1, q_2, q_3, p0) flattened, the axes normalised: PARLOCO_LEG_POE_SIZE."""
    axes = np.asarray(axes, dtype=np.float64).reshape(3, 3)
    norms = np.linalg.norm(axes, axis=1)
    if not np.all(norms > 0.0):
        raise ValueError("a joint axis has zero length")
    return np.concatenate([(axes / norms[:, None]).ravel(),
                           np.asarray(points, dtype=np.float64).reshape(9),
                           np.asarray(foot, dtype=np.float64).reshape(3)])


def classify(axes, points, foot, tolerance: float = DEFAULT_TOLERANCE) -> LegStructure:
    """The leg's class from its axes, and its model arrays (see the module docstring)."""
    poe = poe_model(axes, points, foot)
    w = poe[:9].reshape(3, 3)
    perpendicularity = abs(float(w[0] @ w[1]))
    parallelism = float(np.linalg.norm(np.cross(w[1], w[2])))
    if perpendicularity <= tolerance and parallelism <= tolerance:
        return LegStructure(RPRR, perpendicularity, parallelism, tolerance, poe,
                            rprr_canonical_model(poe))
    return LegStructure(GENERAL_3R, perpendicularity, parallelism, tolerance, poe)


class NumericOps:
    """The arithmetic :func:`canonical_model_entries` needs, on floats (a described leg)."""

    norm = staticmethod(lambda v: float(np.linalg.norm(v)))
    hypot = staticmethod(math.hypot)
    sqrt = staticmethod(math.sqrt)
    atan2 = staticmethod(math.atan2)
    cos = staticmethod(math.cos)
    sin = staticmethod(math.sin)
    exact = staticmethod(lambda v: v)  # numbers are what they are

    @staticmethod
    def positive(value) -> bool:
        return bool(value > 0.0)

    @staticmethod
    def check_lengths(l1, l2, a, b, f) -> None:
        size = max(1.0, float(np.max(np.abs(np.concatenate([a, b, f])))))
        if l1 <= 1e-12 * size:
            raise ValueError("joint axes 2 and 3 lie on one line")
        if l2 <= 1e-12 * size:
            raise ValueError("the foot lies on the last joint axis")


def canonical_model_entries(w, q, p0, ops=NumericOps) -> list:
    """The canonical model of derive/legs/rprr.py (RPRR_MODEL order) from the axes w (3, 3),
    points q (3, 3) and home foot p0 (3,), in the arithmetic of ``ops``: floats here, SymPy
    expressions of a leg's geometry for derive/legs/rprr.py (STriDER's legs, in closed form).

    x = w1, y = w2 made exactly perpendicular to x, z = x cross y, so w2 = (s_w, c_w, 0) with
    s_w = w1 . w2 (the skew's sine, 0 for a leg exactly of the class); the origin is the foot
    on axis 1 of the perpendicular from the second joint's point. Joints 2 and 3 turn about
    lines parallel to w2: a point v (canonical frame) has the in-plane coordinates
    (c_w v_x - s_w v_y, v_z) along u = (c_w, -s_w, 0) and z, where a_x, a_z, L1, L2, beta1,
    beta2 are measured, and the component s_w v_x + c_w v_y along w2 (the hip offset d for
    the home foot).
    """
    x = ops.exact(w[0] / ops.norm(w[0]))
    w2 = ops.exact(w[1] / ops.norm(w[1]))
    sin_skew = w2 @ x
    cos_skew = ops.sqrt(1 - sin_skew * sin_skew)  # exactly 1 for |s_w| < 1e-8
    y = w2 - sin_skew * x
    y = ops.exact(y / ops.norm(y))
    z = ops.exact(np.cross(x, y))
    frame = np.vstack([x, y, z])
    origin = ops.exact(q[0] + ((q[1] - q[0]) @ x) * x)
    a, b, f = (ops.exact(frame @ (v - origin)) for v in (q[1], q[2], p0))
    a_u, b_u, f_u = (cos_skew * v[0] - sin_skew * v[1] for v in (a, b, f))  # in-plane X
    l1 = ops.hypot(b_u - a_u, b[2] - a[2])
    l2 = ops.hypot(f_u - b_u, f[2] - b[2])
    ops.check_lengths(l1, l2, a, b, f)
    beta1 = ops.atan2(-(b[2] - a[2]), b_u - a_u)
    beta2 = ops.atan2(-(f[2] - b[2]), f_u - b_u)
    s3 = 1.0 if ops.positive(w[2] @ w2) else -1.0
    home_side = -1.0 if ops.positive(-f[2]) else 1.0
    return [*frame.ravel(), *origin, sin_skew * f[0] + cos_skew * f[1], a_u, a[2], l1, l2, ops.cos(beta1),
            ops.sin(beta1), ops.cos(beta1 - beta2), ops.sin(beta1 - beta2), s3, home_side, sin_skew, cos_skew]


def rprr_canonical_model(poe: np.ndarray) -> np.ndarray:
    """The canonical model of derive/legs/rprr.py from a product-of-exponentials model
    (:func:`canonical_model_entries` on its numbers). Raises ValueError for a degenerate leg
    (axes 2 and 3 on one line, the foot on axis 3).
    """
    w = poe[:9].reshape(3, 3)
    q = poe[9:18].reshape(3, 3)
    model = np.array(canonical_model_entries(w, q, poe[18:21]), dtype=np.float64)
    if abs(model[_A_Z]) <= AXIS_PLANE_SNAP * (model[_L1] + model[_L2]):
        model[_A_Z] = 0.0
    return model


# The second axis this close to the first joint's plane (|a_z| at most this times L1 + L2) is
# taken in it (a_z = 0): the first-joint branches then mirror and the inverse kinematics takes
# five atan2 instead of eight (derive/legs/rprr.py branch_mirror_sum). ANYmal C's rotated URDF
# frames leave a_z = 6.2e-15 m on two legs (and 1.9e-34 on the others); the closed form then
# solves a leg that far from the described one, and the residual, on the exact product of
# exponentials, shows it (~1e-14 m; above LEG_EXACT_TOLERANCE times the size the Newton steps
# follow). Snapped here, not only in a robot's folder, so that parloco_gen.Robot and the
# folder take the same closed form (the folder alone came out 1.3e-11 rad apart from it).
AXIS_PLANE_SNAP = 1e-12
_A_Z, _L1, _L2 = (RPRR_MODEL_FIELDS.index(name) for name in ("a_z", "L1", "L2"))


# Branch slots of parloco_leg_rprr_ik (slot = 2 * first + knee).
RPRR_BRANCH_LABELS = ("home/knee+", "home/knee-", "flipped/knee+", "flipped/knee-")
