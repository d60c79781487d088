"""`make bench`: STriDER whole-robot inverse displacement (3 legs), compiled vs the baseline.

The baseline is what a user would otherwise write: the same SymPy expressions through
sympy.lambdify(..., cse=True) with numpy, vectorised over the batch. One run prints all
figures and the ratios; nothing here is asserted (speed is not a unit test).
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
import sympy as sp

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from derive.kinematics.frames import symbolic_transform  # noqa: E402
from derive.robots import strider as derivation  # noqa: E402
from parloco_gen import strider  # noqa: E402

BATCH = 100_000


def c_loop_ns() -> float:
    with tempfile.TemporaryDirectory() as tmp:
        exe = Path(tmp) / "c_bench_strider"
        sources = sorted(str(p) for p in (ROOT / "generated").glob("*.c"))
        subprocess.run([os.environ.get("CC", "cc"), "-std=c99", "-O2", "-I", str(ROOT / "generated"),
                        str(ROOT / "bench" / "c_bench_strider.c"), *sources, "-lm", "-o", str(exe)],
                       check=True)
        # best of three runs (each already the best of five trials): the shared host's speed drifts
        return min(float(subprocess.run([str(exe), "300"], check=True, capture_output=True,
                                        text=True).stdout.split()[0]) for _ in range(3))


def lambdified_whole_robot_ik():
    """f(pose12, feet9, geometry21) -> 9 joint angles, knee down / rotator normal."""
    o_T_b, pose_symbols = symbolic_transform("o_T_b")
    feet = sp.symbols("foot_0:9", real=True)
    geometry = sp.symbols("g_0:21", real=True)
    outputs = []
    for leg in range(3):
        g = geometry[7 * leg: 7 * leg + 7]
        x, y, z = derivation.hip_point(g, o_T_b, sp.Matrix(feet[3 * leg: 3 * leg + 3]))
        d_cos = derivation.knee_cosine(g, x, y, z)  # Eqs. 2.5-2.8 as printed
        rho = sp.sqrt(x**2 + y**2)
        outputs.extend(derivation.leg_ik_angles(g, x, y, z, d_cos, rho, -1, 1))
    return sp.lambdify([pose_symbols[:12], feet, geometry], outputs, modules="numpy", cse=True)


def main() -> int:
    rng = np.random.default_rng(0)
    geometry = strider.Geometry()
    table = geometry.per_leg().ravel()
    joints = np.array([[0.1, 0.6, -0.8], [-0.2, 0.5, -0.7], [0.3, 0.7, -0.9]])
    poses = strider.body_pose(rng.uniform(-0.2, 0.2, BATCH), rng.uniform(-0.2, 0.2, BATCH),
                              rng.uniform(-1, 1, BATCH),
                              np.column_stack([rng.uniform(-0.1, 0.1, (BATCH, 2)),
                                               rng.uniform(1.2, 1.6, BATCH)]))
    feet, status = strider.feet_from_joints(joints, poses, geometry)
    assert np.all(status == 0)

    print("STriDER whole-robot inverse displacement (3 legs, Eqs. 2.1-2.8)")
    ns_c = c_loop_ns()

    start = time.perf_counter()
    baseline = lambdified_whole_robot_ik()
    lambdify_seconds = time.perf_counter() - start
    pose_columns = list(poses.reshape(BATCH, 16)[:, :12].T)
    feet_columns = list(feet.reshape(BATCH, 9).T)
    geometry_columns = list(table)
    pose1, feet1 = poses[0], feet[0]
    p12, f9 = list(pose1.ravel()[:12]), list(feet1.ravel())

    # Ours and the baseline alternate, best of each kept: this machine's speed drifts (shared
    # host), and a drift between two separate series would show up in the ratio.
    calls, baseline_calls = 20000, 2000
    ns_call = ns_baseline_call = ns_batch = ns_baseline_batch = math.inf
    for _ in range(7):
        ns_call = min(ns_call, timeit.timeit(lambda: strider.inverse_displacement(pose1, feet1, geometry),
                                             number=calls) / calls * 1e9)
        ns_baseline_call = min(ns_baseline_call, timeit.timeit(lambda: baseline(p12, f9, geometry_columns),
                                                               number=baseline_calls) / baseline_calls * 1e9)
        start = time.perf_counter()
        batch_joints, batch_status = strider.inverse_displacement(poses, feet, geometry)
        ns_batch = min(ns_batch, (time.perf_counter() - start) / BATCH * 1e9)
        start = time.perf_counter()
        reference = np.array(baseline(pose_columns, feet_columns, geometry_columns))
        ns_baseline_batch = min(ns_baseline_batch, (time.perf_counter() - start) / BATCH * 1e9)
    assert np.all(batch_status == 0)
    wrapped = (reference.T.reshape(BATCH, 3, 3) - batch_joints + math.pi) % (2 * math.pi) - math.pi
    agreement = float(np.max(np.abs(wrapped)))

    start = time.perf_counter()
    with tempfile.TemporaryDirectory() as tmp:
        subprocess.run([sys.executable, "-m", "derive", "--quiet", "--out", tmp], cwd=ROOT, check=True)
    derive_seconds = time.perf_counter() - start

    rows = [
        ("C loop (generated C, -O2)", ns_c, None, "target <= 150 ns"),
        ("Python, one call", ns_call, ns_baseline_call, "target >= 10x"),
        (f"Python, batched over {BATCH:,} poses", ns_batch, ns_baseline_batch, "target >= 5x"),
    ]
    print(f"  {'':38s} {'ns/pose':>10s} {'lambdify ns':>12s} {'speed-up':>9s}")
    for name, ns, base, target in rows:
        ratio = f"{base / ns:8.1f}x" if base else "        -"
        base_text = f"{base:12.1f}" if base else f"{'':12s}"
        print(f"  {name:38s} {ns:10.1f} {base_text} {ratio}   {target}")
    print(f"  baseline: sympy.lambdify(cse=True, numpy) built in {lambdify_seconds:.2f} s; "
          f"max |compiled - baseline| = {agreement:.1e} rad")
    print(f"  make derive (python -m derive): {derive_seconds:.1f} s   target < 60 s")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
