"""Random legs and a reference product of exponentials for the leg tests (numpy only).

The reference does not share code with the kernels: rotations by Rodrigues' formula in
numpy, applied innermost first (foot = e^[S1]t1 e^[S2]t2 e^[S3]t3 p0).
"""
from __future__ import annotations

import types

import numpy as np


def rotation_about(axis, angle) -> np.ndarray:
    w = np.asarray(axis, dtype=float) / np.linalg.norm(axis)
    k = np.array([[0, -w[2], w[1]], [w[2], 0, -w[0]], [-w[1], w[0], 0]])
    return np.eye(3) + np.sin(angle) * k + (1 - np.cos(angle)) * (k @ k)


def reference_foot(axes, points, foot, joints) -> np.ndarray:
    p = np.asarray(foot, dtype=float)
    for i in (2, 1, 0):
        p = points[i] + rotation_about(axes[i], joints[i]) @ (p - points[i])
    return p


def random_rotation(rng) -> np.ndarray:
    q, r = np.linalg.qr(rng.normal(size=(3, 3)))
    q = q * np.sign(np.diag(r))
    return q if np.linalg.det(q) > 0 else -q


def random_rprr_leg(rng, name="leg", mirrored_knee=None, limits=None, scale=0.3, in_first_plane=False):
    """An R⊥R∥R leg with every offset nonzero, in a random frame of the base; with
    in_first_plane, the second axis in the first joint's plane (a_z = 0, the mirrored branches)."""
    rotation = random_rotation(rng)  # canonical -> base
    origin = rng.normal(size=3) * scale
    knee_sign = (1 if rng.random() < 0.5 else -1) if mirrored_knee is None else (-1 if mirrored_knee else 1)
    canonical_axes = np.array([[1.0, 0, 0], [0, 1.0, 0], [0, knee_sign * 1.0, 0]])
    a = np.array([0.0, rng.normal() * scale, rng.normal() * 0.3 * scale])  # axis 2 (a_z offset)
    if in_first_plane:
        a[2] = 0.0
    b = a + np.array([rng.uniform(0.5, 1.0) * scale, rng.normal() * scale, rng.normal() * scale])
    f = b + np.array([rng.normal() * 0.3 * scale, rng.normal() * scale, -rng.uniform(0.5, 1.0) * scale])
    # points anywhere along their axes
    points_c = np.array([[rng.normal(), 0, 0], a, b]) + canonical_axes * rng.normal(size=(3, 1)) * scale
    axes = canonical_axes @ rotation.T
    points = origin + points_c @ rotation.T
    home = origin + rotation @ f
    return types.SimpleNamespace(name=name, joint_names=(f"{name}_1", f"{name}_2", f"{name}_3"),
                                 axes=axes, points=points, foot=home, limits=limits)


def random_robot(rng, n_legs=4, name="synthetic"):
    legs = [random_rprr_leg(rng, name=f"foot{i}") for i in range(n_legs)]
    return types.SimpleNamespace(name=name, base="base", legs=legs)


def go1_like_robot():
    """Four legs with Unitree's structure (numbers of the same size), mirrored left/right."""
    legs = []
    for name, x, side in (("FL", 0.188, 1), ("FR", 0.188, -1), ("RL", -0.188, 1), ("RR", -0.188, -1)):
        hip = np.array([x, side * 0.047, 0.0])
        legs.append(types.SimpleNamespace(
            name=f"{name}_foot", joint_names=(f"{name}_hip_joint", f"{name}_thigh_joint", f"{name}_calf_joint"),
            axes=np.array([[1.0, 0, 0], [0, 1.0, 0], [0, 1.0, 0]]),
            points=np.array([hip, hip + [0, side * 0.08, 0], hip + [0, side * 0.08, -0.213]]),
            foot=hip + [0, side * 0.08, -0.426],
            limits=np.array([[-0.863, 0.863], [-0.686, 4.501], [-2.818, -0.888]])))
    return types.SimpleNamespace(name="go1_like", base="trunk", legs=legs)


def wrapped_distance(a, b) -> float:
    d = np.asarray(a) - np.asarray(b)
    return float(np.max(np.abs(np.arctan2(np.sin(d), np.cos(d)))))
