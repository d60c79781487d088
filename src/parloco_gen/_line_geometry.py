"""Grassmann line geometry for the forward singularities of the 3-SRRR family (thesis Sec. 5.2-5.3).

Lines are unit Plücker coordinates ``(S, So)``, ``So = r x S`` for any point r on the line,
carried here with a point on them (the foot they pass through). Twists are ``[w; v]``.
A set of lines is linearly dependent when the 6-vectors ``[S; So]`` are; the smallest dependent
subset (a *circuit*) of k lines spans a variety of order k - 1, whose type (Merlet's notation,
thesis Fig. 5.3) names the thesis's Case:

===  =======================================================================================
1    two collinear lines
2b   three lines of a flat pencil (coplanar, concurrent)
3a   regulus (pairwise skew)          3b  two flat pencils sharing a line
3c   bundle (concurrent, not coplanar) 3d  coplanar (not concurrent)
4a   linear spread (elliptic)         4b  lines meeting two skew lines (hyperbolic)
4c   one-parameter family of flat pencils (parabolic)
4d   lines in a plane or through a point of that plane
5a   general complex (the free twist has a non-zero pitch)
5b   special complex: all lines meet one line (zero-pitch free twist)
===  =======================================================================================

Varieties 3-5 are decided from the circuit's free twists (the twists reciprocal to all its
lines): a congruence (order 4) by the zero-pitch screws of its 2-system of free twists, a complex
(order 5) by the pitch of its free twist. The thesis's own vector conditions for 2-2-2 wrench
planes are here too (:func:`wrench_plane`, :func:`plane_intersection`, :func:`common_point`),
with the Case 5a/5b sign erratum corrected.
"""
from __future__ import annotations

from dataclasses import dataclass
from itertools import combinations
from typing import Sequence

import numpy as np


@dataclass(frozen=True)
class Line:
    """A line through ``point`` with unit ``direction``; ``moment = point x direction``."""

    direction: np.ndarray
    moment: np.ndarray
    point: np.ndarray

    @staticmethod
    def through(point, direction) -> "Line":
        point = np.asarray(point, dtype=float)
        direction = np.asarray(direction, dtype=float)
        direction = direction / np.linalg.norm(direction)
        return Line(direction, np.cross(point, direction), point)

    @staticmethod
    def from_row(row, point) -> "Line":
        """From a J_x row [Sor; Sr] (Eq. 4.10) and a point known to lie on the line."""
        row = np.asarray(row, dtype=float)
        return Line(row[3:], row[:3], np.asarray(point, dtype=float))

    def plucker(self) -> np.ndarray:
        return np.concatenate([self.direction, self.moment])


def reciprocal_product(a: Line, b: Line) -> float:
    """S_a . So_b + So_a . S_b: zero exactly when the lines intersect or are parallel (Eq. 4.2)."""
    return float(a.direction @ b.moment + a.moment @ b.direction)


def passes_through(line: Line, point, tolerance: float) -> bool:
    """The thesis's ``P x Sr = Sor`` (Cases 1, 3c) to within ``tolerance`` [m]."""
    return float(np.linalg.norm(np.cross(point, line.direction) - line.moment)) <= tolerance


def wrench_plane(a: Line, b: Line) -> tuple[np.ndarray, float]:
    """The plane X_mni of two intersecting lines as (N, No) with N unit and N . x = No."""
    normal = np.cross(a.direction, b.direction)
    normal = normal / np.linalg.norm(normal)
    return normal, float(normal @ a.point)


def plane_intersection(plane_1, plane_2, printed_sign: bool = False) -> Line:
    """The line common to planes N1 . x = No1 and N2 . x = No2: [N1 x N2; No2 N1 - No1 N2].

    This is Case 4b's form. Cases 5a and 5b print the moment as No1 N2 - No2 N1, which is the
    line mirrored through the origin (an erratum, docs/errata.md); ``printed_sign=True`` returns
    that printed line, so that tests can show it misses the planes.
    """
    (n1, d1), (n2, d2) = plane_1, plane_2
    direction = np.cross(n1, n2)
    moment = d1 * n2 - d2 * n1 if printed_sign else d2 * n1 - d1 * n2
    size = np.linalg.norm(direction)
    direction, moment = direction / size, moment / size
    return Line(direction, moment, np.cross(direction, moment))


def common_point(a: Line, b: Line) -> np.ndarray:
    """Homogeneous intersection of two coplanar lines, [So_a x So_b; S_b . So_a] (Case 5a).

    Undefined (all zeros) when the point is the origin or the lines are parallel.
    """
    return np.concatenate([np.cross(a.moment, b.moment), [b.direction @ a.moment]])


def on_plane(point, plane, tolerance: float) -> bool:
    """``P . N = No`` (Cases 2b, 3b, 3d, 4d) to within ``tolerance`` [m]."""
    normal, offset = plane
    return abs(float(normal @ point) - offset) <= tolerance


def rank(rows: np.ndarray, tolerance: float) -> int:
    """Number of singular values above ``tolerance * sigma_max``."""
    sigma = np.linalg.svd(np.atleast_2d(rows), compute_uv=False)
    if sigma.size == 0 or sigma[0] == 0.0:
        return 0
    return int(np.sum(sigma > tolerance * sigma[0]))


def null_space(rows: np.ndarray, tolerance: float) -> np.ndarray:
    """Orthonormal basis (as rows) of the vectors x with rows @ x = 0."""
    _, sigma, vt = np.linalg.svd(np.atleast_2d(rows))
    r = int(np.sum(sigma > tolerance * sigma[0])) if sigma.size and sigma[0] > 0 else 0
    return vt[r:]


def minimal_circuits(lines: Sequence[Line], tolerance: float, largest: int = 6):
    """All smallest linearly dependent subsets (index tuples) of at most ``largest`` lines."""
    rows = np.array([l.plucker() for l in lines])
    for size in range(2, min(largest, len(lines)) + 1):
        found = [subset for subset in combinations(range(len(lines)), size)
                 if rank(rows[list(subset)], tolerance) < size]
        if found:
            return found
    return []


def concurrent(lines: Sequence[Line], tolerance: float):
    """The common point of the lines, ``"infinity"`` when all are parallel, or None."""
    directions = np.array([l.direction for l in lines])
    if rank(directions, 1e-9) == 1:
        return "infinity"
    projectors = [np.eye(3) - np.outer(s, s) for s in directions]
    a = np.vstack(projectors)
    b = np.concatenate([p @ l.point for p, l in zip(projectors, lines)])
    point = np.linalg.lstsq(a, b, rcond=None)[0]
    distance = max(float(np.linalg.norm(p @ (point - l.point))) for p, l in zip(projectors, lines))
    return point if distance <= tolerance else None


def coplanar(lines: Sequence[Line], tolerance: float, scale: float):
    """The common plane (N, No) of the lines, or None."""
    base = lines[0].point
    rows = [(l.point - base) / scale for l in lines[1:]] + [l.direction for l in lines]
    _, sigma, vt = np.linalg.svd(np.array(rows))
    if sigma.size >= 3 and sigma[2] > tolerance:
        return None
    normal = vt[2]
    return normal, float(normal @ base)


def twist_pitch(twist: np.ndarray, scale: float, tolerance: float) -> float:
    """Pitch w . v / |w|^2 of a twist [w; v]; inf for a translation."""
    omega, velocity = twist[:3], twist[3:]
    size = np.hypot(np.linalg.norm(omega), np.linalg.norm(velocity) / scale)
    if np.linalg.norm(omega) <= tolerance * size:
        return float("inf")
    return float(omega @ velocity / (omega @ omega))


def circuit_free_twists(lines: Sequence[Line]) -> np.ndarray:
    """The 7 - k twists reciprocal to a circuit of k lines (its rank is k - 1), as rows."""
    rows = np.array([l.plucker() for l in lines])
    # rows @ [w; v] is not the reciprocal product: swap to the screw transposes [So; S].
    transposes = np.concatenate([rows[:, 3:], rows[:, :3]], axis=1)
    return np.linalg.svd(transposes)[2][len(lines) - 1:]


def classify_circuit(lines: Sequence[Line], tolerance: float, scale: float) -> str:
    """Merlet's variety type of a circuit of 2 to 6 lines (rank = number of lines - 1).

    ``tolerance`` is relative: lengths are compared with ``tolerance * scale`` [m].
    """
    count = len(lines)
    length = tolerance * scale
    if count == 2:
        return "1"
    if count == 3:
        return "2b"  # three dependent lines that are not collinear: a flat pencil
    if count == 4:
        if concurrent(lines, length) is not None:
            return "3c"
        if coplanar(lines, tolerance, scale) is not None:
            return "3d"
        if any(abs(reciprocal_product(a, b)) <= length for a, b in combinations(lines, 2)):
            return "3b"
        return "3a"
    free = circuit_free_twists(lines)
    # Twists in units where |w| and |v| / scale weigh alike.
    free = free / np.hypot(np.linalg.norm(free[:, :3], axis=1),
                           np.linalg.norm(free[:, 3:], axis=1) / scale)[:, None]
    if count == 5:
        # The congruence is the set of lines reciprocal to a 2-system of free twists; its type
        # is read from the zero-pitch screws of that 2-system: Q(a, b) = w . v of a T1 + b T2.
        t1, t2 = free
        q11 = t1[:3] @ t1[3:] / scale
        q22 = t2[:3] @ t2[3:] / scale
        q12 = 0.5 * (t1[:3] @ t2[3:] + t2[:3] @ t1[3:]) / scale
        size = max(abs(q11), abs(q22), abs(q12))
        if size <= tolerance:
            return "4d"  # every free twist is a line: a flat pencil of free axes
        discriminant = (q12 * q12 - q11 * q22) / (size * size)
        if abs(discriminant) <= tolerance:
            return "4c"
        return "4b" if discriminant > 0 else "4a"
    pitch = twist_pitch(free[0], scale, tolerance)
    return "5b" if not np.isfinite(pitch) or abs(pitch) <= length else "5a"
