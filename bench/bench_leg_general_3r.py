"""`make bench`: general 3R leg inverse kinematics (every branch), compiled vs the baseline a
user would otherwise write.

The baseline is damped-least-squares Newton in numpy from the zero posture (one branch per
solve, what Pinocchio users write around its forward kinematics), with the same forward
kinematics. Legs: eight random general 3R legs (seeded); targets: feet of random joint angles
(all reachable). One run prints all figures and the ratios; nothing here is asserted.
"""
from __future__ import annotations

import math
import os
import subprocess
import sys
import tempfile
import time
import timeit
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from parloco_gen._leg_general_3r import (  # noqa: E402
    general_3r_ik,
    general_3r_ik_batch,
    general_3r_model,
)

LEGS, TARGETS = 8, 256  # as in bench/c_bench_leg_general_3r.c
BATCH = 20_000
BASELINE_SOLVES = 400


def rotation(axis, angle):
    w = axis / np.linalg.norm(axis)
    k = np.array([[0, -w[2], w[1]], [w[2], 0, -w[0]], [-w[1], w[0], 0]])
    return np.eye(3) + math.sin(angle) * k + (1 - math.cos(angle)) * k @ k


def foot_of(leg, joints):
    axes, points, home = leg
    p = np.array(home, float)
    for i in (2, 1, 0):
        p = points[i] + rotation(axes[i], joints[i]) @ (p - points[i])
    return p


def dls_newton(leg, target, damping=1e-3, iterations=100, tolerance=1e-10):
    """Damped least squares from zero angles; the joint angles, or None."""
    q = np.zeros(3)
    for _ in range(iterations):
        error = target - foot_of(leg, q)
        if np.linalg.norm(error) < tolerance:
            return q
        J = np.empty((3, 3))
        for j in range(3):  # numeric Jacobian keeps the baseline honest about its FK
            step = np.zeros(3)
            step[j] = 1e-7
            J[:, j] = (foot_of(leg, q + step) - foot_of(leg, q - step)) / 2e-7
        q = q + J.T @ np.linalg.solve(J @ J.T + damping**2 * np.eye(3), error)
    return None


def random_legs(rng):
    return [(rng.normal(size=(3, 3)), rng.normal(size=(3, 3)) * 0.3, rng.normal(size=3) * 0.5)
            for _ in range(LEGS)]


def c_loop(legs, targets) -> tuple[float, float]:
    text = []
    for leg, feet in zip(legs, targets):
        text.append(" ".join(f"{x:.17g}" for x in np.concatenate([leg[0].ravel(), leg[1].ravel(),
                                                                   leg[2]])))
        text.append(" ".join(f"{x:.17g}" for x in feet.ravel()))
    with tempfile.TemporaryDirectory() as tmp:
        exe = Path(tmp) / "c_bench_leg_general_3r"
        sources = sorted(str(p) for p in (ROOT / "generated").glob("*.c"))
        subprocess.run([os.environ.get("CC", "cc"), "-std=c99", "-O2", "-I", str(ROOT / "generated"),
                        str(ROOT / "bench" / "c_bench_leg_general_3r.c"), *sources, "-lm", "-o",
                        str(exe)], check=True)
        out = subprocess.run([str(exe), "10"], input="\n".join(text), check=True,
                             capture_output=True, text=True).stdout
    ns, mean_branches, _ = out.split()
    return float(ns), float(mean_branches)


def main() -> int:
    rng = np.random.default_rng(0)
    legs = random_legs(rng)
    models = [general_3r_model(*leg) for leg in legs]
    targets = [np.array([foot_of(leg, rng.uniform(-np.pi, np.pi, 3)) for _ in range(TARGETS)])
               for leg in legs]
    print("General 3R leg inverse kinematics (every branch; 8 random legs, reachable targets)")
    ns_c, mean_branches = c_loop(legs, targets)

    one_model, one_target = models[0], targets[0][0]
    calls = 5000
    ns_call = min(timeit.repeat(lambda: general_3r_ik(one_model, one_target), number=calls,
                                repeat=5)) / calls * 1e9
    feet = np.concatenate([targets[0]] * (BATCH // TARGETS + 1))[:BATCH]
    best = []
    for _ in range(5):
        start = time.perf_counter()
        _, residual, n_branches, status = general_3r_ik_batch(one_model, feet)
        best.append(time.perf_counter() - start)
    ns_batch = min(best) / BATCH * 1e9
    solved_batch = float(np.mean(status == 0))

    solved = 0
    start = time.perf_counter()
    for k in range(BASELINE_SOLVES):
        leg = legs[k % LEGS]
        target = targets[k % LEGS][k // LEGS]
        q = dls_newton(leg, target)
        solved += q is not None
    ns_baseline = (time.perf_counter() - start) / BASELINE_SOLVES * 1e9

    rows = [
        ("C loop (generated C, -O2)", ns_c),
        ("Python, one call", ns_call),
        (f"Python, batched over {BATCH:,} targets", ns_batch),
    ]
    print(f"  {'':40s} {'ns/solve':>10s} {'vs DLS Newton':>14s}")
    for name, ns in rows:
        print(f"  {name:40s} {ns:10.1f} {ns_baseline / ns:13.0f}x")
    print(f"  every branch: {mean_branches:.2f} branches per target on average; batched: "
          f"{100 * solved_batch:.1f} % of the (reachable) targets solved")
    print(f"  baseline: numpy damped-least-squares Newton from zero angles, {ns_baseline / 1e3:.0f} "
          f"us per solve, one branch, {100 * solved / BASELINE_SOLVES:.1f} % converged")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
