"""Screw algebra of IMPASS's spoke limbs (thesis Ch. 7, Fig. 7.1): twists, wrenches, reciprocity.

The axle of IMPASS, rigidly joined to its two spoke-wheel hubs, is the moving platform of a
parallel mechanism whose limbs are the spokes touching the ground. Each touching spoke is a
spherical-prismatic (S-P) limb: a spherical joint at the (non-slipping) ground contact P_i and a
prismatic joint along the spoke, whose direction s_i (unit, hub -> tip) is fixed in the hub.

Screw conventions (all arrays are float64, row-major)
-----------------------------------------------------
* twist  ``t = (w, v_O)``: angular velocity w, and v_O the velocity of the body point that is
  momentarily at the origin of the input coordinates.  A rotation about the line through p with
  direction u is ``(u, p x u)``; a translation along u is ``(0, u)``.
* wrench ``W = (f, m_O)``: force f and its moment about the origin; a force along the line through
  p with direction u is ``(u, p x u)``.
* reciprocal (virtual-power) product ``W o t = f . v_O + m_O . w``  (:func:`reciprocal_product`).

The limb's joint twists (3 rotations about axes through P_i, one translation along s_i) form a
4-system (:func:`limb_joint_twists`); the wrenches reciprocal to it are the forces through P_i
perpendicular to s_i: the planar pencil of Fig. 7.1, centred at P_i, in the plane normal to s_i
(:func:`limb_constraint_wrenches`). Also here: the input check of a set of limbs and the SVD
bases (null space, column space) the mobility analysis takes of screw systems.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np


def _skew(a):
    return np.array([[0.0, -a[2], a[1]], [a[2], 0.0, -a[0]], [-a[1], a[0], 0.0]])


def reciprocal_product(wrench, twist) -> float:
    """``f . v_O + m_O . w`` for wrench (f, m_O) and twist (w, v_O)."""
    w = np.asarray(wrench, dtype=float)
    t = np.asarray(twist, dtype=float)
    return float(w[:3] @ t[3:] + w[3:] @ t[:3])


def _unit_perp_basis(s):
    """Two unit vectors e1, e2 with (e1, e2, s) right-handed orthonormal."""
    a = np.eye(3)[int(np.argmin(np.abs(s)))]
    e1 = np.cross(s, a)
    e1 /= np.linalg.norm(e1)
    return e1, np.cross(s, e1)


def limb_joint_twists(contact_point, spoke_direction) -> np.ndarray:
    """(4,6) joint twists of an S-P limb: rotations about x, y, z through the contact point
    (spherical joint) and the translation along the spoke (prismatic joint)."""
    p = np.asarray(contact_point, dtype=float)
    s = np.asarray(spoke_direction, dtype=float)
    s = s / np.linalg.norm(s)
    rows = [np.concatenate([e, np.cross(p, e)]) for e in np.eye(3)]
    rows.append(np.concatenate([np.zeros(3), s]))
    return np.array(rows)


def limb_constraint_wrenches(contact_point, spoke_direction) -> np.ndarray:
    """(2,6) basis of the planar pencil reciprocal to an S-P limb (Fig. 7.1): unit forces through
    the contact point along two orthonormal directions perpendicular to the spoke."""
    p = np.asarray(contact_point, dtype=float)
    s = np.asarray(spoke_direction, dtype=float)
    s = s / np.linalg.norm(s)
    return np.array([np.concatenate([e, np.cross(p, e)]) for e in _unit_perp_basis(s)])


@dataclass(frozen=True)
class Screw:
    """A twist as a screw: axis through ``point`` along unit ``direction`` with ``pitch``
    (0 = pure rotation, ``inf`` = pure translation along ``direction``, ``point`` then arbitrary).
    ``point`` is the point of the axis closest to the contact centroid."""

    point: np.ndarray
    direction: np.ndarray
    pitch: float

    @property
    def kind(self) -> str:
        if math.isinf(self.pitch):
            return "translation"
        return "rotation" if abs(self.pitch) < 1e-9 else "screw"

    def twist(self) -> np.ndarray:
        """Unit-amplitude twist (w, v_O): |w| = 1, or |v| = 1 for a translation."""
        if math.isinf(self.pitch):
            return np.concatenate([np.zeros(3), self.direction])
        return np.concatenate([self.direction,
                               np.cross(self.point, self.direction) + self.pitch * self.direction])

    @classmethod
    def from_twist(cls, twist, centre=None, scale: float = 1.0) -> "Screw":
        """Screw of a twist (w, v_O).  A pure translation if |w| * scale <= 1e-9 |v_centre|;
        pitch set to 0 if |pitch| <= 1e-9 scale.  ``centre``: the axis point returned is the one
        closest to it (default origin); ``scale``: a length typical of the problem."""
        t = np.asarray(twist, dtype=float)
        if t.shape != (6,) or not np.all(np.isfinite(t)) or not np.any(t):
            raise ValueError("twist must be a finite non-zero 6-vector (w, v_O)")
        w, v = t[:3], t[3:]
        c = np.zeros(3) if centre is None else np.asarray(centre, dtype=float)
        vc = v + np.cross(w, c)
        nw = np.linalg.norm(w)
        if nw * scale <= 1e-9 * np.linalg.norm(vc):
            return cls(c.copy(), _canonical_sign(vc / np.linalg.norm(vc)), math.inf)
        u = w / nw
        pitch = float(w @ v) / nw**2
        p0 = np.cross(w, v) / nw**2                     # axis point closest to the origin
        p = p0 + ((c - p0) @ u) * u                      # closest to the centre
        if abs(pitch) <= 1e-9 * scale:
            pitch = 0.0
        return cls(p, u, pitch)


def _canonical_sign(d):
    i = int(np.argmax(np.abs(d)))
    return d if d[i] > 0 else -d


def _check_inputs(contact_points, spoke_directions):
    try:
        P = np.array(contact_points, dtype=float)
    except (TypeError, ValueError) as exc:
        raise ValueError("contact_points must be a (k,3) array of numbers") from exc
    try:
        S = np.array(spoke_directions, dtype=float)
    except (TypeError, ValueError) as exc:
        raise ValueError("spoke_directions must be a (k,3) array of numbers") from exc
    if P.ndim != 2 or P.shape[1] != 3:
        raise ValueError(f"contact_points must have shape (k,3), got {P.shape}")
    if S.ndim != 2 or S.shape[1] != 3:
        raise ValueError(f"spoke_directions must have shape (k,3), got {S.shape}")
    if P.shape[0] < 2:
        raise ValueError(f"contact_points: at least two contacts are needed, got {P.shape[0]}")
    if S.shape[0] != P.shape[0]:
        raise ValueError(f"spoke_directions has {S.shape[0]} rows but contact_points has {P.shape[0]}")
    if not np.all(np.isfinite(P)):
        raise ValueError("contact_points contains NaN or inf")
    if not np.all(np.isfinite(S)):
        raise ValueError("spoke_directions contains NaN or inf")
    norms = np.linalg.norm(S, axis=1)
    scale = max(1.0, float(np.max(norms)))
    if np.any(norms <= 1e-12 * scale):
        bad = int(np.argmin(norms))
        raise ValueError(f"spoke_directions[{bad}] has zero length")
    return P, S / norms[:, None]


def _null_space(M, rtol, atol=0.0):
    """Orthonormal basis (columns) of the null space of M, and its singular values."""
    n = M.shape[1]
    if M.shape[0] == 0:
        return np.eye(n), np.zeros(0)
    U, sv, Vt = np.linalg.svd(M)
    thr = max(rtol * (sv[0] if sv.size else 0.0), atol)
    r = int(np.sum(sv > thr))
    return Vt[r:].T.copy(), sv


def _orth(M, rtol=1e-10):
    """Orthonormal basis of the column space of M."""
    if M.size == 0:
        return np.zeros((M.shape[0], 0))
    U, sv, _ = np.linalg.svd(M, full_matrices=False)
    if sv.size == 0 or sv[0] == 0:
        return np.zeros((M.shape[0], 0))
    return U[:, sv > rtol * sv[0]]
