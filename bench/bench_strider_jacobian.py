"""`make bench`: STriDER whole-robot Jacobians (Eq. 4.10: J_x 9x6 and J_q, 3 legs), compiled
vs the baseline a user would otherwise write.

The baseline is the thesis form of the same derivation (Eqs. 4.5-4.10 from the Table 1.2 chain,
derive/robots/strider_jacobian.py) through sympy.lambdify(..., cse=True) with numpy, vectorised
over the batch. One run prints all figures and the ratios; nothing here is asserted.
"""
from __future__ import annotations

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

from derive.robots import strider as displacement  # noqa: E402
from derive.robots import strider_jacobian as derivation  # noqa: E402
from parloco_gen import _build_ffi, strider  # noqa: E402  (the extension's compile flags)

BATCH = 100_000


def c_loop_ns() -> tuple[float, float, float]:
    with tempfile.TemporaryDirectory() as tmp:
        exe = Path(tmp) / "c_bench_strider_jacobian"
        sources = sorted(str(p) for p in (ROOT / "generated").glob("*.c"))
        # the extension's flags (-O3, AVX2 target clones where available): the code Python calls
        macros = [f"-D{name}={value}" for name, value in _build_ffi.DEFINE_MACROS]
        subprocess.run([os.environ.get("CC", "cc"), *_build_ffi.EXTRA_COMPILE_ARGS, *macros, "-I", str(ROOT / "generated"),
                        str(ROOT / "bench" / "c_bench_strider_jacobian.c"), *sources, "-lm", "-o",
                        str(exe)], check=True)
        out = subprocess.run([str(exe), "300"], check=True, capture_output=True, text=True).stdout
    thesis_ns, general_ns, conditioning_ns, _ = out.split()
    return float(thesis_ns), float(general_ns), float(conditioning_ns)


def lambdified_whole_robot():
    """f(joints9, geometry21) -> 54 J_x entries then 9 J_q entries (thesis form)."""
    joints = sp.symbols("q_0:9", real=True)
    geometry = sp.symbols("g_0:21", real=True)
    rows, diagonal = [], []
    for leg in range(3):
        g = dict(zip(displacement.LEG_GEOMETRY, geometry[7 * leg: 7 * leg + 7]))
        g.update(zip(displacement.JOINTS, joints[3 * leg: 3 * leg + 3]))
        rows.extend(e.subs(g) for row in derivation.thesis_jx_rows() for e in row)
        diagonal.extend(e.subs(g) for e in derivation.thesis_jq_diagonal())
    return sp.lambdify([joints, geometry], rows + diagonal, modules="numpy", cse=True)


def main() -> int:
    rng = np.random.default_rng(0)
    geometry = strider.Geometry()
    table = list(geometry.per_leg().ravel())
    joints = np.column_stack([rng.uniform(-0.5, 0.5, (BATCH, 3)), rng.uniform(0.3, 1.2, (BATCH, 3)),
                              -rng.uniform(0.4, 1.8, (BATCH, 3))]).reshape(BATCH, 3, 3)
    print("STriDER whole-robot Jacobians (J_x 9x6 and J_q, Eqs. 4.5-4.10)")
    ns_thesis_c, ns_c, ns_conditioning = c_loop_ns()

    one = joints[0]
    calls = 20000
    ns_call = min(timeit.repeat(lambda: strider.jacobians(one, geometry), number=calls,
                                repeat=5)) / calls * 1e9
    best = []
    for _ in range(5):
        start = time.perf_counter()
        J_x, J_q, status = strider.jacobians(joints, geometry)
        best.append(time.perf_counter() - start)
    ns_batch = min(best) / BATCH * 1e9
    assert np.all(status == 0)

    start = time.perf_counter()
    baseline = lambdified_whole_robot()
    lambdify_seconds = time.perf_counter() - start
    columns = list(joints.reshape(BATCH, 9).T)
    best = []
    for _ in range(5):
        start = time.perf_counter()
        reference = baseline(columns, table)
        best.append(time.perf_counter() - start)
    ns_baseline_batch = min(best) / BATCH * 1e9
    reference = np.array([np.broadcast_to(r, (BATCH,)) for r in reference])
    agreement = max(float(np.max(np.abs(reference[:54].T.reshape(BATCH, 9, 6) - J_x))),
                    float(np.max(np.abs(reference[54:].T - J_q))))
    q9 = list(one.ravel())
    ns_baseline_call = min(timeit.repeat(lambda: baseline(q9, table), number=2000,
                                         repeat=5)) / 2000 * 1e9

    rows = [
        ("C loop, strider_jacobians (thesis)", ns_thesis_c, None, "target <= 300 ns"),
        ("C loop, stance_jacobians (general)", ns_c, None, "what strider.jacobians calls, <= thesis"),
        ("Python, one call", ns_call, ns_baseline_call, ""),
        (f"Python, batched over {BATCH:,} configs", ns_batch, ns_baseline_batch, ""),
    ]
    print(f"  {'':38s} {'ns/config':>10s} {'lambdify ns':>12s} {'speed-up':>9s}")
    for name, ns, base, target in rows:
        ratio = f"{base / ns:8.1f}x" if base else "        -"
        base_text = f"{base:12.1f}" if base else f"{'':12s}"
        print(f"  {name:38s} {ns:10.1f} {base_text} {ratio}   {target}")
    print(f"  C conditioning check (9 active rows, Jacobi SVD): {ns_conditioning:.0f} ns/config")
    print(f"  baseline: sympy.lambdify(cse=True, numpy) of the thesis form built in "
          f"{lambdify_seconds:.2f} s; max |compiled - baseline| = {agreement:.1e}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
