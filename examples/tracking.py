"""The fault-tolerant tracker on a Go1 crawl with injected faults: scores and a picture.

    python examples/tracking.py [--cycles 20000] [--out docs/img/tracking_go1.png]

A Go1 (example-robot-data) crawls at 1 kHz; encoder noise of 1e-4 rad throughout, a 0.05 rad
bias step on a knee at a quarter of the run and a stuck encoder on another leg at half. The
tracker (Robot.tracker: Gauss-Newton from the previous estimate, complete solve on doubt,
fault isolation) runs over the log in one C loop; the scores print, and the picture shows the
pose error, the readings in use, the fault flags and the C time per step (bench's harness).
"""
from __future__ import annotations

import argparse
import sys
import tempfile
from pathlib import Path

import matplotlib

matplotlib.use("Agg")

import numpy as np  # noqa: E402

from parloco_gen import gaits, plot, tracking_scenarios  # noqa: E402
from parloco_gen.example_robots import urdf_path  # noqa: E402
from parloco_gen.robot import Robot  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--cycles", type=int, default=20000)
    parser.add_argument("--out", type=Path, default=ROOT / "docs" / "img" / "tracking_go1.png")
    args = parser.parse_args(argv)
    robot = Robot.from_urdf(urdf_path("go1"))
    log = gaits.quadruped_crawl(robot, args.cycles)
    label = f"bias, then stuck, noise {tracking_scenarios.NOISE:.0e}"
    scenario = tracking_scenarios.evaluate(log, robot, labels=[label])[0]
    print(scenario.scores.table())
    sys.path.insert(0, str(ROOT / "bench"))
    import bench_tracker

    with tempfile.TemporaryDirectory() as name:
        tmp = Path(name)
        exe = bench_tracker.harness(tmp)
        path = tmp / "log.bin"
        times = tmp / "times.bin"
        bench_tracker.write_log(path, log, scenario.injected, robot._poe)
        import subprocess
        subprocess.run([str(exe), str(path), str(times)], check=True, capture_output=True)
        step_us = np.fromfile(times, dtype=np.float64) / 1e3
    print(f"C step: median {np.median(step_us):.2f} us, 99.9% {np.percentile(step_us, 99.9):.2f} us")
    figure = plot.tracking(scenario.scores, scenario.run, step_us,
                           title=f"Go1 crawl, 1 kHz: {label} (bias on a knee at 5 s, stuck encoder at 10 s)"
                           if args.cycles == 20000 else f"Go1 crawl: {label}")
    args.out.parent.mkdir(parents=True, exist_ok=True)
    figure.savefig(args.out, dpi=110, metadata={"Software": None})
    print(f"wrote {args.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
