"""`make bench`: the 4-leg least-squares body pose (issue 13, section 2) against the numpy a user
would write, in one run.

Per quadruped (example-robot-data URDFs): ns per 4-leg fit (feet from the joints, then Horn's
closed-form absolute orientation) in a C loop over generated/ and batched from Python
(Robot.least_squares_pose over (N, 4, 3) joints), beside numpy's SVD Kabsch on the same feet
(the feet from parloco's batched kinematics, not timed for it): one call at a time, and
vectorised over the batch (np.linalg.svd on (N, 3, 3)). Target: <= 1 us per fit in C. Nothing
is asserted: speed is not a unit test.
"""
from __future__ import annotations

import math
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests" / "robots"))

import erd  # noqa: E402
from parloco_gen.robot import Robot  # noqa: E402

ROBOTS = ("go1", "anymal_c", "solo12", "hyq")
ITEMS = 1024  # as in bench/c_bench_stance_fit.c
BATCH = 100_000
STANCE = (0, 1, 2, 3)


def random_joints(robot, rng, n):
    joints = rng.uniform(-math.pi, math.pi, (n, robot.n_legs, 3))
    for leg in robot.legs:
        if leg.limits is not None:
            joints[:, leg.index] = rng.uniform(np.maximum(leg.limits[:, 0], -math.pi),
                                               np.minimum(leg.limits[:, 1], math.pi), (n, 3))
    return joints


def random_poses(rng, n):
    q = rng.normal(size=(n, 4))
    w, x, y, z = (q / np.linalg.norm(q, axis=1, keepdims=True)).T
    poses = np.tile(np.eye(4), (n, 1, 1))
    poses[:, :3, :3] = np.stack([
        np.stack([1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)], -1),
        np.stack([2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)], -1),
        np.stack([2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)], -1)], -2)
    poses[:, :3, 3] = rng.uniform(-2, 2, (n, 3))
    return poses


def kabsch(body, world):
    """One fit as a user writes it with numpy."""
    b_mean, w_mean = body.mean(axis=0), world.mean(axis=0)
    u, _, vt = np.linalg.svd((body - b_mean).T @ (world - w_mean))
    d = np.diag([1.0, 1.0, np.sign(np.linalg.det(vt.T @ u.T))])
    rotation = vt.T @ d @ u.T
    pose = np.eye(4)
    pose[:3, :3], pose[:3, 3] = rotation, w_mean - rotation @ b_mean
    return pose


def kabsch_batch(body, world):
    """The same fit vectorised over a batch (N, k, 3)."""
    b_mean, w_mean = body.mean(axis=1, keepdims=True), world.mean(axis=1, keepdims=True)
    u, _, vt = np.linalg.svd(np.swapaxes(body - b_mean, 1, 2) @ (world - w_mean))
    v = np.swapaxes(vt, 1, 2)
    sign = np.sign(np.linalg.det(v @ np.swapaxes(u, 1, 2)))
    v[:, :, 2] *= sign[:, None]
    rotation = v @ np.swapaxes(u, 1, 2)
    poses = np.tile(np.eye(4), (len(body), 1, 1))
    poses[:, :3, :3] = rotation
    poses[:, :3, 3] = w_mean[:, 0] - np.einsum("nij,nj->ni", rotation, b_mean[:, 0])
    return poses


def c_loop(robot, joints, feet) -> tuple[float, int]:
    models = np.concatenate([robot.legs[i]._poe for i in STANCE])
    text = [" ".join(f"{x:.17g}" for x in models)]
    for k in range(ITEMS):
        text.append(" ".join(f"{x:.17g}" for x in joints[k, list(STANCE)].ravel()))
        text.append(" ".join(f"{x:.17g}" for x in feet[k].ravel()))
    with tempfile.TemporaryDirectory() as tmp:
        exe = Path(tmp) / "c_bench_stance_fit"
        sources = sorted(str(p) for p in (ROOT / "generated").glob("*.c"))
        subprocess.run([os.environ.get("CC", "cc"), "-std=c99", "-O2", "-I", str(ROOT / "generated"),
                        str(ROOT / "bench" / "c_bench_stance_fit.c"), *sources, "-lm", "-o", str(exe)],
                       check=True)
        out = subprocess.run([str(exe), "20"], input="\n".join(text), check=True, capture_output=True,
                             text=True).stdout
    ns, failures, _ = out.split()
    return float(ns), int(failures)


def best_of(function, repeats=5) -> float:
    best = math.inf
    for _ in range(repeats):
        start = time.perf_counter()
        function()
        best = min(best, time.perf_counter() - start)
    return best


def main() -> int:
    print("4-leg least-squares body pose (issue 13, section 2): ns per fit, feet from the joints included "
          "for parloco")
    print(f"{'robot':10s} {'C loop':>8s} {'Py batch':>9s} {'Py 1 call':>10s} | {'numpy 1 call':>12s} "
          f"{'numpy batch':>11s} | {'vs 1 call':>9s} {'vs batch':>8s} {'max |dT|':>9s}")
    rng = np.random.default_rng(0)
    for name in ROBOTS:
        robot = Robot.from_urdf(erd.urdf_path(name))
        joints = random_joints(robot, rng, BATCH)
        poses = random_poses(rng, BATCH)
        world = robot.feet_from_joints(joints, poses)[0][:, list(STANCE)]
        body = robot.feet_from_joints(joints)[0][:, list(STANCE)]
        c_ns, failures = c_loop(robot, joints, world)
        batch = robot.least_squares_pose(joints, STANCE, world)
        py_batch = best_of(lambda: robot.least_squares_pose(joints, STANCE, world)) / BATCH * 1e9
        calls = 2000
        py_call = best_of(lambda: [robot.least_squares_pose(joints[k], STANCE, world[k])
                                   for k in range(calls)]) / calls * 1e9
        np_call = best_of(lambda: [kabsch(body[k], world[k]) for k in range(calls)]) / calls * 1e9
        np_batch = best_of(lambda: kabsch_batch(body, world)) / BATCH * 1e9
        error = max(np.max(np.abs(batch.pose - poses)), np.max(np.abs(kabsch_batch(body, world) - poses)))
        print(f"{name:10s} {c_ns:8.1f} {py_batch:9.1f} {py_call:10.0f} | {np_call:12.0f} {np_batch:11.1f} | "
              f"{np_call / py_batch:8.0f}x {np_batch / py_batch:7.1f}x {error:9.1e}"
              + ("" if failures == 0 and np.all(batch.status == 0) else "  (some fits FAILED)"))
    print("ratios: numpy's time over parloco's batched time (numpy one call at a time, and numpy "
          "vectorised over the batch); target: C <= 1000 ns per 4-leg fit")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
