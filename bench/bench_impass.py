"""`make bench`: IMPASS reduced (closed-form) inverse kinematics against the forward-model
inverse kinematics of Sec. 9.2 (the thesis's approach: six equations solved numerically, here
Newton from a grid of starts, vectorised numpy), and forward kinematics, in one run.

Figures: ns per reduced IK call in a C loop (per target pair, both contact cases), us per call
from Python (one call, and per item of a batch), ms per forward-model IK call, and ns per
forward kinematics call (C loop and Python). Targets of the issue: reduced IK <= 1 us in C and
at least 1000x faster than the forward-model IK. Nothing is asserted (speed is not a unit test).
"""
from __future__ import annotations

import math
import os
import subprocess
import tempfile
import time
import timeit
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]

from parloco_gen import impass  # noqa: E402

PAIRS = [("h14", "h24"), ("h14", "h34"), ("h24", "h34"), ("h12", "h22"), ("h12", "h32"), ("h22", "h32")]
ENTRY = {"h12": (0, 1), "h22": (1, 1), "h32": (2, 1), "h14": (0, 3), "h24": (1, 3), "h34": (2, 3)}
JOINTS = {"parallel": (0.5, 14.0, 10.0), "skew": (0.3, 12.0, 8.0)}  # Eq. 9.12; a generic skew case
# (Eq. 9.33's d1 = d2 sits on a fold of the (h24, h34) map: Newton converges only linearly there)
BATCH = 100_000


def c_loop():
    """{(kind, contact, pair index or None): ns per call} from bench/c_bench_impass.c."""
    with tempfile.TemporaryDirectory() as tmp:
        exe = Path(tmp) / "c_bench_impass"
        sources = sorted(str(p) for p in (ROOT / "generated").glob("*.c"))
        subprocess.run([os.environ.get("CC", "cc"), "-std=c99", "-O2", "-I", str(ROOT / "generated"),
                        str(ROOT / "bench" / "c_bench_impass.c"), *sources, "-lm", "-o", str(exe)],
                       check=True)
        out = subprocess.run([str(exe), "300"], check=True, capture_output=True, text=True).stdout
    figures = {}
    for line in out.splitlines():
        parts = line.split()
        if parts[0] == "fk":
            figures["fk", parts[1], None] = float(parts[2])
        else:
            figures["ik", parts[1], int(parts[2])] = float(parts[3])
    return figures


def _compare(reduced, reference, contact, targets, topology) -> str:
    """How the feasible sets compare. A feasible closed-form branch that Newton's multi-start
    did not reach is checked against the six equations of Sec. 9.2 directly."""
    from parloco_gen._forward_model import residual

    def close(a, b):
        return (abs(math.remainder(a.theta - b.theta, 2 * math.pi)) < 1e-6
                and abs(a.d1 - b.d1) < 1e-6 and abs(a.d2 - b.d2) < 1e-6)

    ours = [s for s in reduced if s.feasible]
    theirs = [s for s in reference if s.feasible]
    extra = [s for s in theirs if not any(close(s, o) for o in ours)]
    missed = [s for s in ours if not any(close(s, t) for t in theirs)]
    if extra:
        return f"DIFFER: {len(extra)} feasible forward-model root(s) not in the closed form"
    if not missed:
        return f"agree ({len(ours)} feasible)"
    constant = next(iter(topology.values()))
    worst = max(residual(impass.Geometry(), contact, constant, targets, s.joints, s.tail_contact)
                for s in missed)
    return (f"agree on {len(ours) - len(missed)}; Newton missed {len(missed)} "
            f"(a root of Sec. 9.2's equations: residual {worst:.0e})")


def best_of(function, number, repeat=5) -> float:
    """Seconds per call, best of `repeat` runs of `number` calls."""
    return min(timeit.repeat(function, number=number, repeat=repeat)) / number


def main() -> int:
    print("IMPASS reduced inverse kinematics (Eqs. 9.15-9.28, closed form in C) vs the "
          "forward-model IK (Sec. 9.2, Newton from a grid of starts, numpy)")
    c = c_loop()
    rows = []
    for contact in ("parallel", "skew"):
        fk = impass.forward_kinematics(*JOINTS[contact], contact=contact)
        topology = ({"spoke_difference": fk.spoke_difference} if contact == "parallel"
                    else {"contact_distance": fk.contact_distance})
        for index, pair in enumerate(PAIRS):
            targets = {n: float(fk.pose[ENTRY[n]]) for n in pair}
            python_s = best_of(lambda: impass.inverse_kinematics(targets, contact, **topology), 2000)
            start = time.perf_counter()
            reference = impass.inverse_kinematics(targets, contact, method="forward_model", **topology)
            model_s = time.perf_counter() - start
            for _ in range(2):
                start = time.perf_counter()
                impass.inverse_kinematics(targets, contact, method="forward_model", **topology)
                model_s = min(model_s, time.perf_counter() - start)
            reduced = impass.inverse_kinematics(targets, contact, **topology)
            rows.append((contact, pair, c["ik", contact, index], python_s, model_s, len(reduced),
                         len(reference), _compare(reduced, reference, contact, targets, topology)))

    print(f"  {'contact':8s} {'targets':9s} {'C loop':>9s} {'Python':>9s} {'fwd model':>10s} "
          f"{'vs C':>9s} {'vs Python':>10s}  branches  feasible sets")
    print(f"  {'':8s} {'':9s} {'ns/call':>9s} {'us/call':>9s} {'ms/call':>10s}")
    for contact, pair, c_ns, py_s, model_s, n_reduced, n_model, verdict in rows:
        print(f"  {contact:8s} {pair[0] + ',' + pair[1]:9s} {c_ns:9.1f} {py_s * 1e6:9.2f} "
              f"{model_s * 1e3:10.1f} {model_s / (c_ns * 1e-9):8.0f}x {model_s / py_s:9.0f}x"
              f"  {n_reduced} vs {n_model:<3d}   {verdict}")
    print("  (branches: closed form vs Newton roots; the forward model also finds the other "
          "tangent branch and, for skew contact, each root's twin (theta + pi, -d1, -d2))")
    worst_c = max(r[2] for r in rows)
    worst_ratio = min(r[4] / (r[2] * 1e-9) for r in rows)
    worst_python_ratio = min(r[4] / r[3] for r in rows)
    print(f"  slowest reduced IK in C: {worst_c:.1f} ns (target <= 1000 ns); smallest speed-up "
          f"over the forward model: {worst_ratio:,.0f}x from C, {worst_python_ratio:,.0f}x from "
          "Python (target >= 1000x)")

    rng = np.random.default_rng(0)
    fk = impass.forward_kinematics(0.5, 14.0, 10.0)
    h14 = fk.pose[0, 3] + rng.uniform(-0.5, 0.5, BATCH)
    h24 = fk.pose[1, 3] + rng.uniform(-0.5, 0.5, BATCH)
    batch_s = math.inf
    for _ in range(3):  # best of 3: the first run pays the page faults of ~160 MB of output
        start = time.perf_counter()
        batch = impass.inverse_kinematics({"h14": h14, "h24": h24}, spoke_difference=4.0)
        batch_s = min(batch_s, (time.perf_counter() - start) / BATCH)
    print(f"  batched from Python (parallel, h14,h24, {BATCH:,} targets): {batch_s * 1e9:.1f} ns "
          f"per item ({int(np.sum(batch.count))} branches, {int(np.sum(batch.feasible))} feasible)")

    print("IMPASS forward kinematics (Eqs. 9.1-9.8, closed-form tail tangency)")
    for contact in ("parallel", "skew"):
        theta, d1, d2 = JOINTS[contact]
        py_s = best_of(lambda: impass.forward_kinematics(theta, d1, d2, contact), 5000)
        thetas = rng.uniform(-0.8, 0.8, BATCH)
        batch_fk = math.inf
        for _ in range(3):
            start = time.perf_counter()
            impass.forward_kinematics(thetas, d1, d2, contact)
            batch_fk = min(batch_fk, (time.perf_counter() - start) / BATCH)
        print(f"  {contact:8s} C loop {c['fk', contact, None]:7.1f} ns/call   Python one call "
              f"{py_s * 1e6:6.2f} us   batched {batch_fk * 1e9:6.1f} ns/item")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
