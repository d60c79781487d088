"""`make bench`: STriDER 2-2-2 forward displacement (Table 3.4's case), compiled vs baselines.

Baselines, what a user would otherwise write:
(a) a numpy pipeline: circles, Eqs. 2.16-2.17 and the 6x6 Sylvester determinant evaluated
    at 17 points and interpolated (numpy.polyfit), numpy.roots, back-substitution and the
    pose from the feet, all in numpy;
(b) scipy.optimize.fsolve on the three loop equations from one start (finds one of 16).
One run prints every figure and the ratios; nothing is asserted.
"""
from __future__ import annotations

import math
import os
import re
import subprocess
import tempfile
import timeit
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
from parloco_gen import _build_ffi, strider  # noqa: E402  (the extension's compile flags)
from parloco_gen._strider_robot import STANCE, strider_robot  # noqa: E402

UNSENSED = (0, 1, 2)  # theta21, theta32, theta43 (Table 3.4)


def table_3_4_inputs():
    pose = strider.body_pose(math.radians(10), math.radians(5), 0.0, [0, 0, 1.6])
    feet = np.array([[0.716, 0, 0], [-0.358, 0.620, 0], [-0.358, -0.620, 0]])
    joints = strider.inverse_displacement(pose, feet)
    sides = np.array([np.linalg.norm(feet[i] - feet[(i + 1) % 3]) for i in range(3)])
    mask = np.ones((3, 3), dtype=bool)
    for leg, joint in enumerate(UNSENSED):
        mask[leg, joint] = False
    return joints, mask, sides


# ---- (a) the numpy pipeline ----

def _dh(theta, d, a, alpha):
    ct, st, ca, sa = np.cos(theta), np.sin(theta), np.cos(alpha), np.sin(alpha)
    return np.array([[ct, -st * ca, st * sa, a * ct], [st, ct * ca, -ct * sa, a * st],
                     [0, sa, ca, d], [0, 0, 0, 1.0]])


def _foot(leg, q):
    psi = 2 * math.pi / 3 * leg
    base = np.array([[math.cos(psi), -math.sin(psi), 0, 0.0935 * math.cos(psi)],
                     [math.sin(psi), math.cos(psi), 0, 0.0935 * math.sin(psi)], [0, 0, 1, 0], [0, 0, 0, 1]])
    t = base @ _dh(math.pi / 2, 0, 0, math.pi / 2) @ _dh(q[0] - math.pi / 2, 0.0935, 0, math.pi / 2)
    t = t @ _dh(q[1], 0, 0.5, 0) @ _dh(q[2], 0, 1.3, 0)
    return t[:3, 3]


def numpy_pipeline(joints, sides):
    circles = []
    for leg, u in enumerate(UNSENSED):
        q = joints[leg].copy()
        points = []
        for value in (0.0, math.pi, math.pi / 2):
            q[u] = value
            points.append(_foot(leg, q))
        centre = (points[0] + points[1]) / 2
        circles.append((centre, (points[0] - points[1]) / 2, points[2] - centre))
    loops = []
    for i, j, d in ((0, 1, sides[0]), (1, 2, sides[1]), (2, 0, sides[2])):
        (qi, ai, bi), (qj, aj, bj) = circles[i], circles[j]
        dq = qj - qi
        q = [2 * ai @ aj, 2 * ai @ bj, 2 * bi @ aj, 2 * bi @ bj, 2 * dq @ ai, 2 * dq @ bi, -2 * dq @ aj,
             -2 * dq @ bj, d * d - (ai @ ai + bi @ bi) / 2 - (aj @ aj + bj @ bj) / 2 - dq @ dq]
        a = np.array([[q[0] + q[4] + q[6] + q[8], 2 * (q[1] + q[7]), -q[0] + q[4] - q[6] + q[8]],
                      [2 * (q[2] + q[5]), 4 * q[3], -2 * (q[2] - q[5])],
                      [-q[0] - q[4] + q[6] + q[8], -2 * (q[1] - q[7]), q[0] - q[4] - q[6] + q[8]]])
        loops.append((np.array(q), a))  # a[j, k]: t_i^j t_j^k

    def determinant(t1):
        p = [sum(loops[0][1][j, k] * t1**j for j in range(3)) for k in range(3)]  # E1 in t2
        a2, a3 = loops[1][1], loops[2][1]
        alpha = [np.poly1d([a2[2, k], a2[1, k], a2[0, k]]) for k in range(3)]  # in t2
        beta = [sum(a3[j, k] * t1**k for k in range(3)) for j in range(3)]
        r = (alpha[2] * beta[0] - alpha[0] * beta[2]) ** 2 - (alpha[2] * beta[1] - alpha[1] * beta[2]) * (
            alpha[1] * beta[0] - alpha[0] * beta[1])
        rc = np.concatenate([np.zeros(5 - len(r.coeffs)), r.coeffs])  # descending in t2
        m = np.zeros((6, 6))
        for s in range(4):
            m[s, s:s + 3] = [p[2], p[1], p[0]]
        for s in range(2):
            m[4 + s, s:s + 5] = rc
        return np.linalg.det(m)

    nodes = np.cos(np.pi * (np.arange(17) + 0.5) / 17) * 2.0
    coefficients = np.polyfit(nodes, [determinant(t) for t in nodes], 16)
    solutions = []
    for root in np.roots(coefficients):
        if abs(root.imag) > 1e-6 * (1 + abs(root)):
            continue
        t1 = 2 * math.atan(root.real)
        q1 = loops[0][0]
        c1, s1 = math.cos(t1), math.sin(t1)
        alpha, beta, gamma = q1[0] * c1 + q1[2] * s1 + q1[6], q1[1] * c1 + q1[3] * s1 + q1[7], q1[4] * c1 + q1[5] * s1 + q1[8]
        rho = math.hypot(alpha, beta)
        if rho == 0 or abs(gamma) > rho:
            continue
        for t2 in (math.atan2(beta, alpha) + s * math.acos(-gamma / rho) for s in (-1, 1)):
            q2, q3 = loops[1][0], loops[2][0]
            c2, s2 = math.cos(t2), math.sin(t2)
            mat = np.array([[q2[0] * c2 + q2[2] * s2 + q2[6], q2[1] * c2 + q2[3] * s2 + q2[7]],
                            [q3[0] * c1 + q3[1] * s1 + q3[4], q3[2] * c1 + q3[3] * s1 + q3[5]]])
            rhs = -np.array([q2[4] * c2 + q2[5] * s2 + q2[8], q3[6] * c1 + q3[7] * s1 + q3[8]])
            c3, s3 = np.linalg.solve(mat, rhs)
            if abs(c3 * c3 + s3 * s3 - 1) > 1e-6:
                continue
            q = joints.copy()
            q[0, 0], q[1, 1], q[2, 2] = t1, t2, math.atan2(s3, c3)
            feet = np.array([_foot(leg, q[leg]) for leg in range(3)])
            centroid = feet.mean(axis=0)
            ux = (feet[0] - centroid) / np.linalg.norm(feet[0] - centroid)
            uz = np.cross(ux, feet[1] - centroid)
            uz /= np.linalg.norm(uz)
            rotation = np.array([ux, np.cross(uz, ux), uz])
            pose = np.eye(4)
            pose[:3, :3], pose[:3, 3] = rotation, -rotation @ centroid
            solutions.append((q, pose))
    return solutions


def loop_residuals(theta, joints, sides):
    q = joints.copy()
    q[0, 0], q[1, 1], q[2, 2] = theta
    feet = [_foot(leg, q[leg]) for leg in range(3)]
    return [np.linalg.norm(feet[i] - feet[(i + 1) % 3]) - sides[i] for i in range(3)]


def trajectory_readings(steps=500):
    """Readings along a motion sampled at 1 kHz (0.2 m/s, 0.2-0.3 rad/s): the body of Table 3.4
    moving over fixed feet, each reading the unsensed-joint case of Table 3.4."""
    feet = np.array([[0.716, 0, 0], [-0.358, 0.620, 0], [-0.358, -0.620, 0]])
    readings = []
    for k in range(steps):
        s = k * 1e-3
        pose = strider.body_pose(math.radians(10) + 0.3 * s, math.radians(5) - 0.2 * s, 0.25 * s,
                                 [0.2 * s, 0.05 * s, 1.6 - 0.1 * s])
        readings.append(strider.inverse_displacement(pose, feet))
    return np.array(readings)


# The C loop built two ways: -O2 (the standalone generated/ folder's level) and with the Python
# extension's flags (-O3, no errno, no FP traps, AVX2 target clones where available: the code
# Python runs, src/parloco_gen/_build_ffi.py).
BUILDS = {"-O2": ["-std=c99", "-O2"],
          "extension flags": [*_build_ffi.EXTRA_COMPILE_ARGS,
                              *(f"-D{name}={value}" for name, value in _build_ffi.DEFINE_MACROS)]}


def _polished_window() -> str:
    """FK_POLISHED_WINDOW of generated/parloco_strider_fk.c as a C expression (its
    FK_NEAR_REAL written in), for the C bench's warm root stage."""
    source = (ROOT / "generated" / "parloco_strider_fk.c").read_text()
    macros = dict(re.findall(r"^#define (FK_POLISHED_WINDOW|FK_NEAR_REAL) (.+)$", source, re.MULTILINE))
    return macros["FK_POLISHED_WINDOW"].replace("FK_NEAR_REAL", f"({macros['FK_NEAR_REAL']})")


def _c_bench(tmp, name, flags):
    exe = Path(tmp) / f"c_bench_strider_fk_{len(name)}"
    sources = sorted(str(p) for p in (ROOT / "generated").glob("*.c"))
    subprocess.run([os.environ.get("CC", "cc"), *flags, f"-DFK_POLISHED_WINDOW={_polished_window()}",
                    "-I", str(ROOT / "generated"),
                    str(ROOT / "bench" / "c_bench_strider_fk.c"), *sources, "-lm", "-o", str(exe)], check=True)
    return exe


ROUNDS, REPEATS = 6, 1500  # alternated runs per build, solves per trial (five trials per run)
BATCH_RUNS = 15  # runs of the batched Python call (its best kept)


def c_loop_us(joints, sides, trajectory):
    """Per build (BUILDS): (cold us, real solutions) for one reading solved repeatedly, (cold us,
    warm us, real solutions cold, warm, polynomial us, warm root finder us) over the trajectory (the
    last two: the warm solve's first two stages alone along it), and (polynomial us, root finder
    us, solve us) for the cold solve's first two stages alone and the whole solve, each the best
    over the runs;
    best of ROUNDS runs (each the best of five trials), the builds' runs alternating: the shared
    host's speed drifts by 1.5-2x within seconds, and with three rounds of 3000 solves one
    build's rows could all land in slow spells (a morning's run put the extension's build 1.7x
    behind -O2; alternated A/B runs and callgrind, 90k against 87k instructions per solve, show
    the two builds equally fast). Callgrind now (gcc 12, bench/c_bench_strider_fk.c's solves): a
    cold Table 3.4 solve 74.1k instructions at -O2, 78.8k with the extension's flags (its root
    finder 49.3k, 55.9k: -O3 leaves horner2 unpacked, no slower in wall time); a warm solve along
    the path 41.8k and 38.8k (45.6k and 42.6k before its root finder polished only the roots
    near the real axis, parloco_poly_roots_warm_near_axis, 43.4k and 40.0k then; the
    back-substitution's data-dependent branches made branch-free had taken 0.2 us off it at
    about the same count, 45.2k -> 45.6k and 42.4k -> 42.6k: its time goes to mispredictions
    as much as to instructions)."""
    feed = f"{len(trajectory)}\n" + "\n".join(" ".join(map(repr, r.ravel().tolist())) for r in trajectory)
    runs = {name: {"single": [], "along": [], "stages": []} for name in BUILDS}
    with tempfile.TemporaryDirectory() as tmp:
        exes = {name: _c_bench(tmp, name, flags) for name, flags in BUILDS.items()}
        poe = strider_robot(strider.Geometry())._stance_poe(STANCE)  # what strider.forward_displacement solves on
        for _ in range(ROUNDS):
            for name, exe in exes.items():
                args = [str(exe), str(REPEATS), *map(repr, joints.ravel().tolist()), *map(repr, sides.tolist()),
                        *map(repr, poe.tolist())]
                out = runs[name]
                out["single"].append(subprocess.run(args, check=True, capture_output=True, text=True).stdout.split())
                out["along"].append(subprocess.run(args + ["trajectory"], input=feed, check=True, capture_output=True,
                                                   text=True).stdout.split())
                out["stages"].append(subprocess.run(args + ["stages"], check=True, capture_output=True,
                                                    text=True).stdout.split())
    result = {}
    for name, out in runs.items():
        best = min(out["single"], key=lambda o: float(o[0]))
        cold = min(float(o[0]) for o in out["along"])
        warm = min(float(o[1]) for o in out["along"])
        warm_polynomial = min(float(o[4]) for o in out["along"])
        warm_roots = min(float(o[5]) for o in out["along"])
        # each stage's best over the runs (the best run of the solve alone could hold a slow spell
        # of one stage: a split so taken came out negative)
        split = [min(float(o[k]) for o in out["stages"]) for k in range(3)]
        result[name] = ((float(best[0]), int(best[1])),
                        (cold, warm, int(out["along"][0][2]), int(out["along"][0][3]), warm_polynomial, warm_roots),
                        (split[0], split[1], split[2]))
    return result


def _load_average():
    try:
        return f"{os.getloadavg()[0]:.1f} on {os.cpu_count() or '?'} cores"
    except OSError:
        return "unknown"


def main() -> int:
    joints, mask, sides = table_3_4_inputs()
    print("STriDER 2-2-2 forward displacement (Table 3.4: all 16 roots and every real pose)")
    print(f"  load average at the start: {_load_average()}")
    trajectory = trajectory_readings()
    loops = c_loop_us(joints, sides, trajectory)
    calls = 2000
    us_python = min(timeit.repeat(lambda: strider.forward_displacement(joints, mask, base_sides=sides),
                                  number=calls, repeat=5)) / calls * 1e6
    # FKResult builds its solutions on first access: also time a caller reading every pose
    us_read = min(timeit.repeat(
        lambda: [s.pose for s in strider.forward_displacement(joints, mask, base_sides=sides).solutions],
        number=calls, repeat=5)) / calls * 1e6
    # the batched call as bench_python_overhead times its [batch] rows: one call at a time (each
    # with fresh outputs: 9 MB for 2,000 items), its best run kept (15 here: 3 runs of a 20 ms
    # call on this shared host could all land in slow spells)
    batch = np.broadcast_to(joints, (2000, 3, 3)).copy()
    us_batch = min(timeit.repeat(lambda: strider.forward_displacement(batch, mask, base_sides=sides),
                                 number=1, repeat=BATCH_RUNS)) / len(batch) * 1e6
    found = numpy_pipeline(joints, sides)
    us_numpy = min(timeit.repeat(lambda: numpy_pipeline(joints, sides), number=20, repeat=3)) / 20 * 1e6
    rows = []
    for name, ((us_c, n_c), (us_cold_path, us_warm_path, found_cold, found_warm, _, _), _) in loops.items():
        rows += [(f"C loop, cold, Table 3.4 ({name})", us_c, f"{n_c} real"),
                 (f"C loop, cold, {len(trajectory)}-step path ({name})", us_cold_path, f"{found_cold} real in all"),
                 (f"C loop, warm-started, same path ({name})", us_warm_path, f"{found_warm} real in all")]
    rows += [("Python, one call", us_python, ""),
             ("Python, one call + every pose read", us_read, ""),
             ("Python, batched over 2,000", us_batch, "")]
    try:
        from scipy.optimize import fsolve

        start_point = np.radians([170.0, -160.0, 170.0])
        us_fsolve = min(timeit.repeat(lambda: fsolve(loop_residuals, start_point, args=(joints, sides)),
                                      number=50, repeat=3)) / 50 * 1e6
    except ImportError:
        us_fsolve = None
    print(f"  {'':52s} {'us/solve':>10s} {'numpy x':>9s} {'fsolve x':>9s}")
    for name, us, note in rows:
        fsolve_ratio = f"{us_fsolve / us:8.1f}x" if us_fsolve else "        -"
        print(f"  {name:52s} {us:10.2f} {us_numpy / us:8.0f}x {fsolve_ratio} {note}")
    for name, (_, _, (us_polynomial, us_roots, us_solve)) in loops.items():
        print(f"  where a cold Table 3.4 solve's time goes ({name}; each stage alone, best of its runs, beside a "
              f"{us_solve:.2f} us solve): the degree-16 polynomial (Eqs. 2.12-2.17) {us_polynomial:.2f} us, its 16 "
              f"roots (parloco_poly_roots) {us_roots:.2f} us, back-substitution and the rest (the difference) "
              f"{us_solve - us_polynomial - us_roots:.2f} us")
    for name, (_, (_, us_warm_path, _, _, us_polynomial, us_roots), _) in loops.items():
        print(f"  where a warm-started solve's time goes along the path ({name}; each stage alone, best of its runs, "
              f"beside a {us_warm_path:.2f} us solve): the polynomial {us_polynomial:.2f} us, its 16 roots from the "
              f"last two steps' (parloco_poly_roots_predict + parloco_poly_roots_warm_near_axis) {us_roots:.2f} us, "
              f"back-substitution and the rest (the difference) {us_warm_path - us_polynomial - us_roots:.2f} us")
    print(f"  baseline (a) numpy pipeline: {us_numpy:.0f} us, {len(found)} real solutions")
    if us_fsolve:
        print(f"  baseline (b) scipy.optimize.fsolve, one start: {us_fsolve:.0f} us, one solution of 16")
    else:
        print("  baseline (b) scipy not installed: `pip install scipy` to time fsolve")
    print("  cold: each call starts the root finder afresh (parloco_stance_forward_displacement on STriDER's")
    print("  legs, what strider.forward_displacement calls); warm: parloco_stance_forward_displacement_warm")
    print("  along the path, the root finder started from the last two readings' roots extrapolated, by Newton,")
    print("  certified, Aberth where it is not (1 kHz readings of a moving body)")
    print("  targets: C <= 5 us per complete solve; >= 1000x faster than the numpy pipeline")
    for name, ((us_c, _), (us_cold_path, us_warm_path, _, _, _, _), _) in loops.items():
        print(f"  this run ({name}): cold {us_c:.2f} us ({us_numpy / us_c:.0f}x numpy), warm along the path "
              f"{us_warm_path:.2f} us ({us_numpy / us_warm_path:.0f}x numpy), cold along the path "
              f"{us_cold_path:.2f} us ({us_numpy / us_cold_path:.0f}x numpy)")
    us_c = loops["extension flags"][0][0]
    print(f"  Python over the C loop built as Python's: one call +{us_python - us_c:.2f} us (target <= 3), reading "
          f"every solution +{us_read - us_c:.2f} us; batch {us_batch / us_c:.2f}x the C loop per item (target <= 1.5)")
    print("  (batch: Python's one call over 2,000 copies of the reading, per item, best of "
          f"{BATCH_RUNS} calls, against the C loop's cold solve of that reading with outputs reused;")
    print("  bench/bench_python_overhead.py's [batch] rows time the Python call the same way, against the C "
          "batch loop over the same items into outputs allocated once)")
    print(f"  load average at the end: {_load_average()}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
