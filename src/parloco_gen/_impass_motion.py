"""Finite motions of IMPASS's axle on its spoke limbs (beyond the thesis's instantaneous Ch. 7).

The closure equations say that every ground contact stays on its spoke line (the limbs of
``_impass_screws``); a pose (R, t) of the platform, q -> R q + t, relative to its reference
satisfies them or not. On them rest: the SE(3) exponential of a twist, the Gauss-Newton
projection back onto the closure (used by the continuity test of ``mobility``),
:func:`follow_motion` (predictor-corrector continuation of a continuous motion) and
:func:`spoke_extensions` (how each spoke's length changes along it).
"""

from __future__ import annotations

import math

import numpy as np

from ._impass_screws import _check_inputs, _null_space, _skew, _unit_perp_basis


class _Closure:
    """Closure equations in normalised coordinates (contacts X_i, directions s_i).

    Pose (R, t) of the platform relative to its reference; contact i is on spoke line i iff
    g_i = E_i^T (R^T (X_i - t) - X_i) = 0 (2 equations, E_i spans the plane normal to s_i).
    Perturbations are spatial twists delta = (dw, dv) applied on the left."""

    def __init__(self, X, S):
        self.X, self.S = X, S
        self.E = np.array([np.stack(_unit_perp_basis(s), axis=1) for s in S])  # (k,3,2)

    def g(self, R, t):
        q = (self.X - t) @ R                      # rows: R^T (X_i - t)
        return np.einsum("kij,ki->kj", self.E, q - self.X).reshape(-1)

    def jac(self, R, t):
        rows = []
        for X, E in zip(self.X, self.E):
            A = np.hstack([_skew(X), -np.eye(3)])   # dq = R^T ([X]x dw - dv)
            rows.append(E.T @ R.T @ A)
        return np.vstack(rows)

    def project(self, R, t, keep=None, iters=100):
        """Gauss-Newton (minimum-norm) projection onto g = 0.  ``keep``: unit twist whose
        coordinate is held fixed (the step is restricted to its orthogonal complement).

        Iterates until the step is below 1e-15 or the residual stops decreasing, so that a
        singular (isolated) solution, where Gauss-Newton converges only linearly, is approached
        to the sqrt(machine epsilon) limit instead of stopping at a residual threshold."""
        Pk = None if keep is None else np.eye(6) - np.outer(keep, keep)
        res = np.linalg.norm(self.g(R, t))
        for _ in range(iters):
            if res == 0.0:
                break
            J = self.jac(R, t)
            if Pk is not None:
                J = J @ Pk
            delta = -np.linalg.lstsq(J, self.g(R, t), rcond=1e-12)[0]
            if Pk is not None:
                delta = Pk @ delta
            if np.linalg.norm(delta) <= 1e-15:
                break
            Rn = _rot(delta[:3]) @ R
            tn = _rot(delta[:3]) @ t + delta[3:]
            rn = np.linalg.norm(self.g(Rn, tn))
            if rn > res:                            # no progress: round-off or least-squares floor
                break
            R, t, res = Rn, tn, rn
        return R, t, res


def _rot(w):
    th = float(np.linalg.norm(w))
    K = _skew(w)
    if th < 1e-8:
        return np.eye(3) + K + 0.5 * K @ K
    return np.eye(3) + (math.sin(th) / th) * K + ((1 - math.cos(th)) / th**2) * K @ K


def _rotvec(R):
    a = 0.5 * np.array([R[2, 1] - R[1, 2], R[0, 2] - R[2, 0], R[1, 0] - R[0, 1]])
    s = float(np.linalg.norm(a))
    c = 0.5 * (np.trace(R) - 1.0)
    if s < 1e-300:
        return np.zeros(3)
    return math.atan2(s, c) * a / s


def _pose_coords(R, t):
    return np.concatenate([_rotvec(R), t])


def _exp_twist(xi):
    """SE(3) exponential of the spatial twist xi = (w, v_O): pose (R, t), q -> R q + t."""
    w, v = xi[:3], xi[3:]
    th = float(np.linalg.norm(w))
    K = _skew(w)
    if th < 1e-8:
        V = np.eye(3) + 0.5 * K + K @ K / 6.0
    else:
        V = np.eye(3) + ((1 - math.cos(th)) / th**2) * K + ((th - math.sin(th)) / th**3) * K @ K
    return _rot(w), V @ v


def follow_motion(contact_points, spoke_directions, twist, step: float, n_steps: int,
                  max_correction: float = 0.3):
    """Follow a continuous motion of the platform from its reference pose.

    Predictor-corrector continuation: at each step, move by the SE(3) exponential of ``step``
    times the instantaneous twist closest to the previous one (normalised to |w| = 1, or |v| = 1
    for a translation: ``step`` is then an angle in rad or a length), then Newton-project onto
    the closure (contacts stay on their spoke lines).  ``twist`` (w, v_O) in the input frame gives
    the initial direction.  Returns a list of n_steps poses (R, t), q -> R q + t in the input
    frame (reference = identity).

    Raises ValueError when the motion is not continuous: if the closure cannot be restored, or if
    the Newton correction exceeds ``max_correction`` times the predicted displacement (both
    measured as rotation angle + displacement of the contact centroid / contact spread).  Along a
    true curve the correction is O(step^2); after a step along an instantaneous-only twist it is
    as large as the step itself.
    """
    P, S = _check_inputs(contact_points, spoke_directions)
    tw = np.asarray(twist, dtype=float)
    if tw.shape != (6,) or not np.all(np.isfinite(tw)) or np.linalg.norm(tw) == 0:
        raise ValueError("twist must be a finite non-zero 6-vector (w, v_O)")
    if not (isinstance(n_steps, (int, np.integer)) and n_steps >= 1):
        raise ValueError(f"n_steps must be a positive integer, got {n_steps!r}")
    if not (isinstance(step, (int, float)) and math.isfinite(step) and step != 0):
        raise ValueError(f"step must be finite and non-zero, got {step!r}")
    clo = _Closure(P, S)
    cen = P.mean(axis=0)
    Ls = max(float(np.max(np.linalg.norm(P - cen, axis=1))), 1e-300)
    rotational = np.linalg.norm(tw[:3]) * Ls > 1e-9 * np.linalg.norm(tw[3:] + np.cross(tw[:3], cen))

    def size(Ra, ta, Rb, tb):
        """Distance between poses a and b: rotation angle + centroid displacement / Ls."""
        return (np.linalg.norm(_rotvec(Rb @ Ra.T))
                + np.linalg.norm((Rb @ cen + tb) - (Ra @ cen + ta)) / Ls)

    R, t = np.eye(3), np.zeros(3)
    prev = tw.copy()
    poses = []
    for _ in range(n_steps):
        Kc, _ = _null_space(clo.jac(R, t), 1e-10)
        xi = Kc @ (Kc.T @ prev)
        if Kc.shape[1] == 0 or np.linalg.norm(xi) < 1e-6 * np.linalg.norm(prev):
            raise ValueError("follow_motion: twist is not an instantaneous motion here")
        xi = xi / (np.linalg.norm(xi[:3]) if rotational else np.linalg.norm(xi[3:]))
        dR, dt = _exp_twist(step * xi)
        Rp, tp = dR @ R, dR @ t + dt
        Rc, tc, res = clo.project(Rp, tp)
        if res > 1e-10 * max(1.0, float(np.max(np.abs(P)))):
            raise ValueError(f"follow_motion: closure residual {res:.3g} after projection; the "
                             f"motion is not continuous")
        if size(Rp, tp, Rc, tc) > max_correction * size(R, t, Rp, tp):
            raise ValueError("follow_motion: the Newton correction is as large as the step; the "
                             "twist is an instantaneous-only motion")
        R, t = Rc, tc
        poses.append((R.copy(), t.copy()))
        prev = xi
    return poses


def spoke_extensions(contact_points, spoke_directions, R, t) -> np.ndarray:
    """(k,) change of each spoke length when the platform is at pose (R, t) with the contacts
    fixed: the contact, seen from the platform, sits at P_i + lambda_i s_i (+ residual off-line)."""
    P, S = _check_inputs(contact_points, spoke_directions)
    R = np.asarray(R, dtype=float)
    t = np.asarray(t, dtype=float)
    q = (P - t) @ R
    return np.einsum("ki,ki->k", q - P, S)
