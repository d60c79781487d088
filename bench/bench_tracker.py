"""`make bench`: the fault-tolerant tracker on simulated gaits with injected faults (issue 14).

For STriDER in triple stance, the Go1 crawl (example-robot-data) and the hexapod's tripod gait
(robots/hexapod.urdf): CYCLES control cycles at 1 kHz of each scenario of
parloco_gen.tracking_scenarios (no fault; encoder noise 1e-4 rad; a 0.05 rad bias step; a
stuck encoder; a dropped reading; a bias and then a stuck encoder with noise), scored by
parloco_gen.tracking_scores: pose error (mm, degrees), cycles from each fault to its detection
and isolation, false alarms per 1e5 cycles, assembly-mode jumps, lost estimates. Then the C
time per step (bench/c_bench_tracker.c, each step timed: median, 99.9th percentile, maximum)
beside the baseline a user would otherwise run every cycle: the complete solve of the sensing
case (Robot.forward_displacement's C, in a C loop through its batch entry point), whose
solutions they would still have to sort by assembly mode. Targets: median <= 2 us and worst
<= 50 us per step for STriDER and the quadruped; no jump, no lost estimate; bias detected
within 2 cycles; at most 1 false alarm per 1e5 cycles at 1e-4 rad noise. Nothing is asserted.
"""
from __future__ import annotations

import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
CYCLES = int(os.environ.get("PARLOCO_BENCH_TRACKER_CYCLES", "100000"))
REPEATS = int(os.environ.get("PARLOCO_BENCH_TRACKER_REPEATS", "5"))  # runs of each step for its minimum


def robots():
    from parloco_gen import gaits
    from parloco_gen.example_robots import shipped_path, urdf_path
    from parloco_gen.robot import Robot

    yield "STriDER", gaits.strider_tripod(CYCLES), None
    try:
        go1 = Robot.from_urdf(urdf_path("go1"))
        yield "Go1", gaits.quadruped_crawl(go1, CYCLES), go1
    except (FileNotFoundError, LookupError, ValueError) as exc:  # example-robot-data missing
        print(f"Go1 skipped: {exc}")
    hexapod = Robot.from_urdf(shipped_path("hexapod.urdf"))
    yield "hexapod", gaits.hexapod_tripod(hexapod, CYCLES), hexapod


def harness(tmp: Path) -> Path:
    exe = tmp / "c_bench_tracker"
    sources = sorted(str(p) for p in (ROOT / "generated").glob("*.c"))
    subprocess.run([os.environ.get("CC", "cc"), "-std=c99", "-O2", "-I", str(ROOT / "generated"),
                    str(ROOT / "bench" / "c_bench_tracker.c"), *sources, "-lm", "-o", str(exe)], check=True)
    return exe


def write_log(path: Path, log, injected, poe) -> None:
    """The harness's input file (see bench/c_bench_tracker.c)."""
    readings = np.where(injected.sensor_ok, injected.readings, 0.0)
    with open(path, "wb") as f:
        np.array([log.n_legs, log.n_cycles], dtype=np.int32).tofile(f)
        np.ascontiguousarray(poe, dtype=np.float64).tofile(f)
        np.ascontiguousarray(readings, dtype=np.float64).tofile(f)
        np.ascontiguousarray(injected.sensor_ok, dtype=np.int32).tofile(f)
        np.ascontiguousarray(log.stance, dtype=np.int32).tofile(f)
        np.ascontiguousarray(log.feet, dtype=np.float64).tofile(f)


KINDS = ("isolation", "complete solve", "detection", "readmission", "stance change")  # c_bench_tracker.c's bits


def kind_names(bits: int) -> str:
    return "+".join(name for m, name in enumerate(KINDS) if (bits >> m) & 1) or "plain"


def c_step_times(exe: Path, tmp: Path, log, injected, poe) -> tuple:
    """(raw, minima, work, per_kind) from the harness: raw (median, 99.9%, max, fault/solve max) us
    and the complete solves; minima (median, 99.9%, max) us of the per-step minima over REPEATS
    runs from the same state, the worst one's kind and cycle; the most work of any step (fits,
    Newton iterations, loop evaluations, candidates, complete solves); the worst per-step minimum
    of each kind [us]."""
    path = tmp / "log.bin"
    write_log(path, log, injected, poe)
    lines = subprocess.run([str(exe), str(path), "-", str(REPEATS)], check=True, capture_output=True,
                           text=True).stdout.splitlines()
    raw, minima, work, per_kind = (line.split() for line in lines[:4])
    return ((*(float(v) / 1e3 for v in raw[:4]), int(raw[4])),
            (*(float(v) / 1e3 for v in minima[:3]), kind_names(int(minima[3])), int(minima[4])),
            tuple(int(v) for v in work), tuple(float(v) / 1e3 for v in per_kind))


def complete_solve_us(robot_like, log, injected) -> float:
    """The baseline: the complete solve of a three-leg stance's sensing case in the C batch loop
    (3-3-3 with every reading, as the tracker's noise scenario uses), us per cycle."""
    legs = tuple(int(k) for k in np.flatnonzero(log.stance[0]))[:3]
    sensed = np.zeros((log.n_legs, 3), dtype=bool)
    sensed[list(legs)] = True
    count = min(log.n_cycles, 20000)
    q = np.ascontiguousarray(np.where(injected.sensor_ok, injected.readings, 0.0)[:count])
    feet = np.ascontiguousarray(log.feet[:count][:, list(legs)])
    best = float("inf")
    for _ in range(3):
        start = time.perf_counter()
        robot_like.forward_displacement(q, sensed, legs, feet=feet)
        best = min(best, (time.perf_counter() - start) / count * 1e6)
    return best


def main() -> int:
    sys.path.insert(0, str(ROOT / "src"))
    from parloco_gen import strider, tracking_scenarios
    from parloco_gen._tracker import _strider_robot

    print(f"Tracker (issue 14): {CYCLES} cycles at 1 kHz per scenario; C step times best of 3 runs")
    rows, minimum_rows = [], []
    with tempfile.TemporaryDirectory() as name:
        tmp = Path(name)
        exe = harness(tmp)
        for label, log, robot in robots():
            robot_like = robot if robot is not None else _strider_robot(strider.Geometry())
            start = time.perf_counter()
            scenarios = tracking_scenarios.evaluate(log, robot)
            elapsed = time.perf_counter() - start
            print(f"\n== {label}: {log.name} ({elapsed:.1f} s for {len(scenarios)} scenarios from Python, "
                  "C loop per run)")
            for scenario in scenarios:
                print(scenario.scores.table())
            for scenario in scenarios:
                if scenario.label.startswith(("noise", "bias, then")):
                    raw, minima, work, per_kind = c_step_times(exe, tmp, log, scenario.injected, robot_like._poe)
                    rows.append((label, scenario.label, *raw))
                    minimum_rows.append((label, scenario.label, minima, work, per_kind))
            baseline = complete_solve_us(robot_like, log, tracking_scenarios.evaluate(
                log, robot, labels=[scenarios[1].label])[0].injected)
            rows.append((label, "baseline: complete 3-3-3 solve per cycle", baseline, float("nan"),
                         float("nan"), float("nan"), -1))
    print("\nC time per step [us] (targets: median <= 2, worst <= 50 for STriDER and the quadruped).")
    print("'fault/solve max': the slowest step that detected a fault or fell back to the complete solve")
    print("(isolation's candidate fits: the most work a step does). On this shared, non-real-time host")
    print("the 1 kHz kernel tick lands in about one step in 440 (10-70 us), which sets 99.9% and max.")
    print(f"{'robot':9s} {'scenario':42s} {'median':>8s} {'99.9%':>8s} {'max':>8s} {'fault/solve max':>16s} "
          f"{'complete solves':>16s}")
    for label, scenario, median, p999, worst, heavy, fallbacks in rows:
        extra = "" if fallbacks < 0 else str(fallbacks)
        print(f"{label:9s} {scenario:42s} {median:8.2f} {p999:8.2f} {worst:8.2f} {heavy:16.2f} {extra:>16s}")
    print(f"\nThe algorithm's time per step [us], apart from OS interruptions: each step run {REPEATS} times")
    print("from a copy of the state before it, the fastest kept; median, 99.9% and max of those minima,")
    print("the worst step's kind and cycle, and the most work of any step (fits / Newton iterations /")
    print("loop evaluations / isolation candidates / complete solves: parloco_tracker_work).")
    print(f"{'robot':9s} {'scenario':34s} {'median':>7s} {'99.9%':>7s} {'max':>7s}  {'worst step (cycle)':34s} "
          f"{'most work':>16s}")
    for label, scenario, (median, p999, worst, kind, cycle), work, _ in minimum_rows:
        print(f"{label:9s} {scenario:34s} {median:7.2f} {p999:7.2f} {worst:7.2f}  {f'{kind} ({cycle})':34s} "
              f"{'/'.join(str(v) for v in work):>16s}")
    print("\nWorst per-step minimum of each kind of step [us] (-: none in the log).")
    print(f"{'robot':9s} {'scenario':34s} " + " ".join(f"{name:>14s}" for name in KINDS))
    for label, scenario, _, _, per_kind in minimum_rows:
        print(f"{label:9s} {scenario:34s} " + " ".join(f"{v:14.2f}" if v > 0 else f"{'-':>14s}" for v in per_kind))
    return 0


if __name__ == "__main__":
    sys.exit(main())
