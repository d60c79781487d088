"""The inverse kinematics of Sec. 9.2: six equations in theta, d1, d2, P3x, P3y, P3z, solved
numerically (the thesis used Mathematica's solver; here Newton's method from a grid of starts).

This is the reference the closed form is checked against, and the baseline of `make bench`.
It follows the thesis literally: the pose is Eqs. 9.1-9.8 with P3 an unknown, constrained by
the tangency equations 9.5* (sphere, and the tangent plane through P1 and P2) and the
topology constraint 9.4 (d1 - d2 = dd) or 9.4* (d1^2 - d1 d2 + d2^2 = e^2 - l_a^2). Both
tangent branches solve these equations, so both are found (as in Tables 9.2 and 9.3).

Everything is vectorised over the starts (numpy); the Jacobian is exact, by complex steps.
"""
from __future__ import annotations

import math

import numpy as np

#: (row, column) of each target in H_O^B (Eq. 9.10), 0-based.
_ENTRY = {"h12": (0, 1), "h22": (1, 1), "h32": (2, 1), "h14": (0, 3), "h24": (1, 3), "h34": (2, 3)}
THETA_STARTS = 24
SPOKE_STARTS = 21
ITERATIONS = 60
TOLERANCE = 1e-11  # on the scaled residual (lengths / geometry size, areas / size^2)


def _norm(v):
    return np.sqrt(np.sum(v * v, axis=-1, keepdims=True))  # complex-step safe (no abs)


def spoke_tips(joints, contact: str, axle: float):
    """Eqs. 9.1-9.3 (and 9.2* for skew contact) for arrays of joints (..., 3)."""
    th, d1, d2 = joints[..., 0], joints[..., 1], joints[..., 2]
    second = th if contact == "parallel" else th - math.pi / 3
    half = np.full_like(th, axle / 2)
    P1 = np.stack([half, -np.sin(th) * d1, -np.cos(th) * d1], axis=-1)
    P2 = np.stack([-half, -np.sin(second) * d2, -np.cos(second) * d2], axis=-1)
    return P1, P2


def pose_from_contacts(P1, P2, P3):
    """Eqs. 9.6-9.8: o_T_b (..., 4, 4) from the three contacts in the body frame."""
    x0 = (P1 - P2) / _norm(P1 - P2)
    cross = np.cross(x0, P2 - P3)
    z0 = cross / _norm(cross)
    y0 = np.cross(z0, x0)
    rotation_t = np.stack([x0, y0, z0], axis=-2)  # rows: the ground axes in {b}
    pose = np.zeros(P1.shape[:-1] + (4, 4), dtype=P1.dtype)
    pose[..., :3, :3] = rotation_t
    pose[..., :3, 3] = -np.einsum("...ij,...j->...i", rotation_t, P2)
    pose[..., 3, 3] = 1.0
    return pose


def _residuals(X, problem):
    """The six equations of Sec. 9.2, scaled to be dimensionless."""
    contact, center, radius, axle, constant, targets, size = problem
    P1, P2 = spoke_tips(X[..., :3], contact, axle)
    P3 = X[..., 3:]
    pose = pose_from_contacts(P1, P2, P3)
    out = []
    for name, value in targets.items():
        row, col = _ENTRY[name]
        out.append((pose[..., row, col] - value) / (size if col == 3 else 1.0))
    q = P3 - center
    area = size * size
    out.append((np.sum(q * q, axis=-1) - radius * radius) / area)        # Eq. 9.5*, line 1
    out.append(np.sum(q * (P1 - P3), axis=-1) / area)                     # line 2
    out.append(np.sum(q * (P2 - P3), axis=-1) / area)                     # line 3
    d1, d2 = X[..., 1], X[..., 2]
    if contact == "parallel":
        out.append((d1 - d2 - constant) / size)                           # Eq. 9.4
    else:
        out.append((d1 * d1 - d1 * d2 + d2 * d2 - (constant**2 - axle**2)) / area)  # Eq. 9.4*
    return np.stack(out, axis=-1)


def _jacobian(X, problem):
    step = 1e-30
    columns = []
    for j in range(6):
        Xc = X.astype(complex)
        Xc[:, j] += 1j * step
        columns.append(_residuals(Xc, problem).imag / step)
    return np.stack(columns, axis=-1)


def _tangent_points(P1, P2, center, radius):
    """Both closed-form tangent points (the starting guesses only)."""
    u = P1 - P2
    q = center - P2
    w = q - (np.sum(q * u, -1, keepdims=True) / np.sum(u * u, -1, keepdims=True)) * u
    delta2 = np.sum(w * w, -1, keepdims=True)
    v = np.cross(u, w) / _norm(u)
    root = np.sqrt(np.maximum(delta2 - radius * radius, 0.0))
    return [center - radius * (radius * w - b * root * v) / delta2 for b in (1.0, -1.0)]


def _starts(problem):
    """A grid over the two free coordinates of the topology, both tangent points each: theta
    and d1 (d2 = d1 - dd, Eq. 9.4) for parallel contact; theta and the position on the ellipse
    of Eq. 9.4* (d1 = 2r sin(pi/3 - phi), d2 = 2r cos(pi/6 - phi), r = c/sqrt(3)) for skew."""
    contact, center, radius, axle, constant, _, size = problem
    thetas = np.linspace(-math.pi, math.pi, THETA_STARTS, endpoint=False)
    if contact == "parallel":
        spokes = np.linspace(-2.5 * size, 2.5 * size, SPOKE_STARTS)
        th, s1 = (a.ravel() for a in np.meshgrid(thetas, spokes, indexing="ij"))
        joints = np.stack([th, s1, s1 - constant], axis=-1)
    else:
        r = math.sqrt(max(constant**2 - axle**2, 0.0)) / math.sqrt(3.0)
        phases = np.linspace(-math.pi, math.pi, SPOKE_STARTS, endpoint=False)
        th, phi = (a.ravel() for a in np.meshgrid(thetas, phases, indexing="ij"))
        joints = np.stack([th, 2 * r * np.sin(math.pi / 3 - phi),
                           2 * r * np.cos(math.pi / 6 - phi)], axis=-1)
    P1, P2 = spoke_tips(joints, contact, axle)
    guesses = [np.concatenate([joints, P3], axis=-1) for P3 in _tangent_points(P1, P2, center, radius)]
    return np.concatenate(guesses)


def newton(problem):
    """Converged, de-duplicated roots (M, 6) and their scaled residuals (M,).

    Damped Newton from every start at once: each iteration solves J dx = -F per start, clips
    the step, and backtracks (1, 1/2, 1/4, 1/8) to lower |F|. A start leaves the active set
    when it converges (scaled residual below TOLERANCE after two polishing steps), diverges
    (non-finite or beyond 10 sizes) or meets a singular Jacobian."""
    size = problem[-1]
    X = _starts(problem)
    limit = np.array([0.5, 0.25 * size, 0.25 * size, 0.25 * size, 0.25 * size, 0.25 * size])
    converged = []
    polish = np.zeros(len(X), dtype=int)
    with np.errstate(all="ignore"):
        for _ in range(ITERATIONS):
            F = _residuals(X, problem)
            error = np.max(np.abs(F), axis=-1)
            polish = np.where(error < TOLERANCE, polish + 1, 0)
            done = polish > 2
            converged.append(X[done])
            keep = ~done & np.all(np.isfinite(F), -1) & np.all(np.abs(X[:, 1:]) < 10 * size, -1)
            X, F, polish = X[keep], F[keep], polish[keep]
            if len(X) == 0:
                break
            J = _jacobian(X, problem)
            regular = np.all(np.isfinite(J), (-2, -1))
            regular[regular] = np.abs(np.linalg.det(J[regular])) > 1e-300
            X, F, J, polish = X[regular], F[regular], J[regular], polish[regular]
            step = np.clip(np.linalg.solve(J, -F[..., None])[..., 0], -limit, limit)
            norm = np.sum(F * F, axis=-1)
            chosen = np.ones(len(X))
            pending = np.ones(len(X), dtype=bool)
            for alpha in (1.0, 0.5, 0.25, 0.125):
                trial = _residuals(X + alpha * step, problem)
                better = pending & (np.sum(trial * trial, axis=-1) < norm)
                chosen[better] = alpha
                pending &= ~better
            X = X + chosen[:, None] * step
            X[:, 0] = np.mod(X[:, 0] + math.pi, 2 * math.pi) - math.pi
        converged.append(X)  # the rest: kept only if within tolerance
        X = np.concatenate(converged)
        F = _residuals(X, problem)
    error = np.max(np.abs(F), axis=-1)
    X, error = X[error < TOLERANCE], error[error < TOLERANCE]
    order = np.lexsort((X[:, 1], X[:, 0]))
    roots, residuals = [], []
    for x, r in zip(X[order], error[order]):
        if any(_same(x, y, size) for y in roots):
            continue
        roots.append(x)
        residuals.append(r)
    return np.array(roots).reshape(-1, 6), np.array(residuals)


def _same(x, y, size) -> bool:
    dtheta = abs((x[0] - y[0] + math.pi) % (2 * math.pi) - math.pi)
    return dtheta < 1e-6 and np.max(np.abs(x[1:] - y[1:])) < 1e-6 * size


def solve(geometry, contact: str, code: int, constant: float, targets: dict) -> list:
    """Sec. 9.2's inverse kinematics as a list of impass.Solution (labelled by the C runtime)."""
    from .impass import Solution, _label

    center = np.array(geometry.tail_center)
    size = max(geometry.axle_length, geometry.tail_radius, geometry.spoke_length,
               float(np.max(np.abs(center))))
    problem = (contact, center, geometry.tail_radius, geometry.axle_length, constant, targets, size)
    roots, residuals = newton(problem)
    solutions = []
    for x, residual in zip(roots, residuals):
        joints = x[:3].copy()
        P1, P2 = spoke_tips(joints, contact, geometry.axle_length)
        pose = pose_from_contacts(P1, P2, x[3:])
        virtual, tail, flags = _label(geometry, code, joints, pose)
        solutions.append(Solution(float(joints[0]), float(joints[1]), float(joints[2]), virtual,
                                  pose, x[3:].copy(), flags, "forward_model", float(residual)))
    return solutions


def residual(geometry, contact: str, constant: float, targets: dict, joints, tail_contact) -> float:
    """Largest scaled residual of the six equations of Sec. 9.2 at (theta, d1, d2, P3)."""
    center = np.array(geometry.tail_center)
    size = max(geometry.axle_length, geometry.tail_radius, geometry.spoke_length,
               float(np.max(np.abs(center))))
    problem = (contact, center, geometry.tail_radius, geometry.axle_length, constant, targets, size)
    X = np.concatenate([np.asarray(joints, float), np.asarray(tail_contact, float)])[None, :]
    return float(np.max(np.abs(_residuals(X, problem))))
