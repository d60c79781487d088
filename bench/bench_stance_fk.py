"""`make bench`: the stance forward displacement (issue 13, section 6) in one run.

1. us per complete 2-2-2 solve in C (all 16 roots, every real pose; feet given by their three
   distances, as STriDER's base sides) for a quadruped's three-leg stance (Go1, ANYmal C:
   random feasible configurations, random stance and random unsensed joints; median and
   spread), side by side with the thesis-form reference parloco_strider_forward_displacement on Table 3.4's
   readings, and with the same readings through the general solver (robots/strider.toml).
   Target: the quadruped's median no slower than STriDER's.
2. us per 3-3-3 solve in C (every joint sensed; the pose in the frame of Eqs. 2.9-2.11) and
   per 4-leg least-squares fit (parloco_stance_least_squares_pose) on the same configurations.
   Target: <= 1 us each.
3. Batched 3-3-3 from Python against the numpy a user would write (feet by a vectorised
   product of exponentials, then the frame of Eqs. 2.9-2.11). Robot.forward_displacement has
   no batched form yet, so the batch is parloco_stance_forward_displacement_batch called
   through cffi directly; Robot.forward_displacement is timed one call at a time.
All C timings come from one process (bench/c_bench_stance_fk.c), the jobs interleaved over five
trials, best trial per job. Nothing is asserted: speed is not a unit test. Run time about 25 s.
"""
from __future__ import annotations

import itertools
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
sys.path.insert(0, str(ROOT / "bench"))

import erd  # noqa: E402
from bench_strider_fk import table_3_4_inputs  # noqa: E402
from parloco_gen import strider  # noqa: E402
from parloco_gen._arrays import double_ptr, int_ptr  # noqa: E402
from parloco_gen._core import ffi, lib  # noqa: E402
from parloco_gen.robot import Robot  # noqa: E402

QUADRUPEDS = ("go1", "anymal_c")
CONFIGURATIONS = 24  # per quadruped
REPEATS_222 = 800    # calls per trial of one 2-2-2 job
REPEATS_FAST = 2000  # calls per trial of one 3-3-3 or least-squares job
BATCH = 20_000
CALLS = 1000         # one-call-at-a-time loops from Python
MAX = lib.PARLOCO_STANCE_MAX_FK_SOLUTIONS


def random_pose(rng):
    """A body pose within about 20 deg and 0.3 m of the identity (as tests/test_stance_fk.py)."""
    vector = rng.normal(0.0, 0.3, 3)
    angle = float(np.linalg.norm(vector))
    k = vector / angle
    cross = np.array([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])
    pose = np.eye(4)
    pose[:3, :3] = np.eye(3) + math.sin(angle) * cross + (1 - math.cos(angle)) * cross @ cross
    pose[:3, 3] = rng.normal(0.0, 0.3, 3)
    return pose


def random_joints(robot, rng, n=None):
    shape = (robot.n_legs, 3) if n is None else (n, robot.n_legs, 3)
    joints = rng.uniform(-2.0, 2.0, shape)
    for leg in robot.legs:
        if leg.limits is not None:
            low, high = np.maximum(leg.limits[:, 0], -2.0), np.minimum(leg.limits[:, 1], 2.0)
            joints[..., leg.index, :] = rng.uniform(low, high, joints[..., leg.index, :].shape)
    return joints


def wrapped(angles):
    return np.angle(np.exp(1j * np.asarray(angles)))


def distances(feet):
    return np.array([np.linalg.norm(feet[k] - feet[(k + 1) % 3]) for k in range(3)])


# ---- the C jobs (bench/c_bench_stance_fk.c's stdin format) ----

def _numbers(values) -> str:
    return " ".join(f"{float(x):.17g}" for x in np.ravel(values))


def stance_job(poe, joints, mask, foot_distances=None, repeats=REPEATS_222) -> str:
    has_d = foot_distances is not None
    return " ".join(["0", str(repeats), _numbers(poe), _numbers(joints),
                     " ".join(str(int(b)) for b in np.ravel(mask)),
                     "1" if has_d else "0", _numbers(foot_distances if has_d else np.zeros(3)),
                     "0", _numbers(np.zeros(9))])


def strider_job(joints, mask, sides) -> str:
    geometry = strider.Geometry().per_leg()
    return " ".join(["1", str(REPEATS_222), _numbers(geometry), _numbers(joints),
                     " ".join(str(int(b)) for b in np.ravel(mask)), _numbers(sides)])


def fit_job(poe4, joints4, world4) -> str:
    return " ".join(["2", str(REPEATS_FAST), _numbers(poe4), _numbers(joints4), _numbers(world4)])


def run_c(jobs: list[str]) -> list[tuple[float, int, int]]:
    with tempfile.TemporaryDirectory() as tmp:
        exe = Path(tmp) / "c_bench_stance_fk"
        sources = sorted(str(p) for p in (ROOT / "generated").glob("*.c"))
        subprocess.run([os.environ.get("CC", "cc"), "-std=c99", "-O2", "-I", str(ROOT / "generated"),
                        str(ROOT / "bench" / "c_bench_stance_fk.c"), *sources, "-lm", "-o", str(exe)],
                       check=True)
        out = subprocess.run([str(exe)], input=f"{len(jobs)}\n" + "\n".join(jobs), check=True,
                             capture_output=True, text=True).stdout.splitlines()
    return [(float(us), int(status), int(n)) for us, status, n in (line.split() for line in out[:len(jobs)])]


# ---- the numpy a user would write for 3-3-3 ----

def numpy_feet(poe, joints):
    """Feet (N, 3, 3) of three legs from joints (N, 3, 3) by the product of exponentials
    e^[S1]t1 e^[S2]t2 e^[S3]t3 p0 (Rodrigues' formula about each axis through its point)."""
    models = poe.reshape(3, 21)
    feet = np.empty(joints.shape)
    for leg in range(3):
        w, q, p0 = models[leg, :9].reshape(3, 3), models[leg, 9:18].reshape(3, 3), models[leg, 18:]
        p = np.broadcast_to(p0, (len(joints), 3))
        for j in (2, 1, 0):
            theta = joints[:, leg, j:j + 1]
            v = p - q[j]
            p = (v * np.cos(theta) + np.cross(w[j], v) * np.sin(theta)
                 + np.outer(v @ w[j], w[j]) * (1 - np.cos(theta)) + q[j])
        feet[:, leg] = p
    return feet


def numpy_333(poe, joints):
    """Poses (N, 4, 4) of the body in the frame of Eqs. 2.9-2.11 of its feet: origin at the
    centroid, X toward P1, Z = X x (P2 - centroid) normalised."""
    feet = numpy_feet(poe, joints)
    centroid = feet.mean(axis=1)
    x = feet[:, 0] - centroid
    x /= np.linalg.norm(x, axis=1, keepdims=True)
    z = np.cross(x, feet[:, 1] - centroid)
    z /= np.linalg.norm(z, axis=1, keepdims=True)
    rotation = np.stack([x, np.cross(z, x), z], axis=1)
    poses = np.tile(np.eye(4), (len(joints), 1, 1))
    poses[:, :3, :3] = rotation
    poses[:, :3, 3] = -np.einsum("nij,nj->ni", rotation, centroid)
    return poses


def numpy_333_one(poe, joints):
    """The same for one reading (3, 3), as a user writes it call by call: a 3x3 rotation per
    joint (Rodrigues), applied to the foot from the last joint in; then the frame."""
    models = poe.reshape(3, 21)
    feet = np.empty((3, 3))
    for leg in range(3):
        p = models[leg, 18:]
        for j in (2, 1, 0):
            w, q = models[leg, 3 * j:3 * j + 3], models[leg, 9 + 3 * j:12 + 3 * j]
            k = np.array([[0.0, -w[2], w[1]], [w[2], 0.0, -w[0]], [-w[1], w[0], 0.0]])
            theta = joints[leg, j]
            rotation = np.eye(3) + math.sin(theta) * k + (1.0 - math.cos(theta)) * (k @ k)
            p = rotation @ (p - q) + q
        feet[leg] = p
    centroid = feet.mean(axis=0)
    x = (feet[0] - centroid) / np.linalg.norm(feet[0] - centroid)
    z = np.cross(x, feet[1] - centroid)
    z /= np.linalg.norm(z)
    pose = np.eye(4)
    pose[:3, :3] = np.array([x, np.cross(z, x), z])
    pose[:3, 3] = -pose[:3, :3] @ centroid
    return pose


def batch_outputs(n):
    """Output arrays of n items at the batch's fixed capacity (16 solutions per item)."""
    return (np.empty((n, MAX, 4, 4)), np.empty((n, MAX, 3, 3)), np.empty((n, MAX, 3, 3)), np.empty((n, MAX)),
            np.empty(n), np.empty((n, MAX), dtype=np.intc), np.empty((n, MAX), dtype=np.intc),
            np.empty((5, n), dtype=np.intc))


def cffi_batch(poe, joints, mask, outputs=None):
    """parloco_stance_forward_displacement_batch through cffi (all sensed: neither feet nor
    distances), into fresh arrays or into `outputs`: (poses, n_solutions, status)."""
    n = len(joints)
    joints = np.ascontiguousarray(joints)
    sensed = np.ascontiguousarray(np.ravel(mask), dtype=np.intc)
    poses, solution_joints, feet, residuals, closest, stable, pose_index, counts = outputs or batch_outputs(n)
    # counts rows: n_solutions, n_total, status, n_poses, consistent
    lib.parloco_stance_forward_displacement_batch(
        n, double_ptr(poe), double_ptr(joints), int_ptr(sensed), ffi.NULL, ffi.NULL,
        1e-6, double_ptr(poses), double_ptr(solution_joints), double_ptr(feet), double_ptr(residuals),
        int_ptr(stable), int_ptr(counts[0]), int_ptr(counts[1]), double_ptr(closest), int_ptr(counts[2]),
        int_ptr(pose_index), int_ptr(counts[3]), int_ptr(counts[4]))
    return poses, counts[0], counts[2]


def best_of(function, repeats=5) -> float:
    best = math.inf
    for _ in range(repeats):
        start = time.perf_counter()
        function()
        best = min(best, time.perf_counter() - start)
    return best


def main() -> int:
    rng = np.random.default_rng(13)
    jobs: list[str] = []
    rows: list[tuple[str, str, slice]] = []  # (robot, measurement, the jobs' slice)
    found: dict[str, str] = {}
    for name in QUADRUPEDS:
        robot = Robot.from_urdf(erd.urdf_path(name))
        poe_all = robot._poe.reshape(robot.n_legs, -1)
        stances = list(itertools.combinations(range(robot.n_legs), 3))
        start_222, hits, configurations = len(jobs), 0, []
        for _ in range(CONFIGURATIONS):
            stance = list(stances[int(rng.integers(len(stances)))])
            joints, pose = random_joints(robot, rng), random_pose(rng)
            world = robot.feet_from_joints(joints, pose)
            sensed = np.ones((robot.n_legs, 3), dtype=bool)
            sensed[stance, rng.integers(0, 3, 3)] = False  # one unsensed joint per stance leg: 2-2-2
            d = distances(world[stance])
            poe = poe_all[stance].ravel()
            jobs.append(stance_job(poe, joints[stance], sensed[stance], d))
            result = robot.forward_displacement(np.where(sensed, joints, np.nan), sensed, tuple(stance),
                                                foot_distances=d, tolerance=1e-9)
            hits += any(np.max(np.abs(wrapped(s.joints - joints[stance]))) <= 1e-8 for s in result.solutions)
            configurations.append((stance, joints, pose, poe))
        rows.append((name, "2-2-2", slice(start_222, len(jobs))))
        found[name] = f"true joints among the solutions in {hits}/{CONFIGURATIONS}"
        start = len(jobs)
        for stance, joints, _, poe in configurations:
            jobs.append(stance_job(poe, joints[stance], np.ones((3, 3), dtype=bool), None, REPEATS_FAST))
        rows.append((name, "3-3-3", slice(start, len(jobs))))
        start = len(jobs)
        for _, joints, pose, _ in configurations:
            jobs.append(fit_job(robot._poe, joints, robot.feet_from_joints(joints, pose)))
        rows.append((name, "4-leg fit", slice(start, len(jobs))))
    joints, mask, sides = table_3_4_inputs()
    jobs.append(strider_job(joints, mask, sides))
    rows.append(("strider", "2-2-2 Table 3.4, thesis-form reference parloco_strider_forward_displacement", slice(len(jobs) - 1, len(jobs))))
    strider_robot = Robot.from_description(ROOT / "robots" / "strider.toml")
    jobs.append(stance_job(strider_robot._poe, joints, mask, sides))
    rows.append(("strider", "2-2-2 Table 3.4, general solver (robots/strider.toml)",
                 slice(len(jobs) - 1, len(jobs))))

    results = run_c(jobs)
    print("Stance forward displacement (issue 13, section 6): us per call in C (-O2), one process, "
          "best of 5 interleaved trials per case")
    print(f"  {'robot':9s} {'case':55s} {'median':>8s} {'min':>7s} {'max':>7s} {'real sol.':>10s}  status")
    medians: dict[tuple[str, str], float] = {}
    for robot_name, what, part in rows:
        chunk = results[part]
        us = np.array([r[0] for r in chunk])
        statuses = sorted({r[1] for r in chunk})
        n_real = [r[2] for r in chunk]
        medians[(robot_name, what)] = float(np.median(us))
        label = what if len(chunk) == 1 else f"{what}, {len(chunk)} random configurations"
        print(f"  {robot_name:9s} {label:55s} {np.median(us):8.3f} {us.min():7.3f} {us.max():7.3f} "
              f"{np.median(n_real):10.0f}  {','.join(map(str, statuses))}")
    for name in QUADRUPEDS:
        print(f"  {name}: 2-2-2 {found[name]} (through Robot.forward_displacement, same inputs)")
    reference = medians[("strider", "2-2-2 Table 3.4, thesis-form reference parloco_strider_forward_displacement")]
    general = medians[("strider", "2-2-2 Table 3.4, general solver (robots/strider.toml)")]
    print("  ratios (the thesis-form reference parloco_strider_forward_displacement over the case, > 1: faster than "
          "STriDER's; target >= 1):")
    for name in QUADRUPEDS:
        print(f"    {name} 2-2-2 median: {reference / medians[(name, '2-2-2')]:.2f}x")
    print(f"    STriDER's readings through the general solver: {reference / general:.2f}x")
    print("  targets: 3-3-3 and 4-leg fit <= 1 us in C: "
          + ", ".join(f"{name} {medians[(name, '3-3-3')]:.3f} / {medians[(name, '4-leg fit')]:.3f} us"
                      for name in QUADRUPEDS))

    print(f"\n3-3-3 from Python, Go1 stance (0, 1, 2), {BATCH:,} random configurations: us per item")
    robot = Robot.from_urdf(erd.urdf_path("go1"))
    legs = [0, 1, 2]
    poe = np.ascontiguousarray(robot._poe.reshape(robot.n_legs, -1)[legs].ravel())
    joints_all = random_joints(robot, rng, BATCH)
    joints = np.ascontiguousarray(joints_all[:, legs])
    all_sensed = np.ones((3, 3), dtype=bool)
    poses, n_solutions, status = cffi_batch(poe, joints, all_sensed)
    reference_poses = numpy_333(poe, joints)
    agree = float(np.max(np.abs(poses[:, 0] - reference_poses)))
    us_batch = best_of(lambda: cffi_batch(poe, joints, all_sensed)) / BATCH * 1e6
    outputs = batch_outputs(BATCH)
    us_batch_reused = best_of(lambda: cffi_batch(poe, joints, all_sensed, outputs)) / BATCH * 1e6
    us_numpy_batch = best_of(lambda: numpy_333(poe, joints)) / BATCH * 1e6
    sensed = np.ones((robot.n_legs, 3), dtype=bool)
    us_call = best_of(lambda: [robot.forward_displacement(joints_all[k], sensed, (0, 1, 2))
                               for k in range(CALLS)]) / CALLS * 1e6
    us_numpy_call = best_of(lambda: [numpy_333_one(poe, joints[k]) for k in range(CALLS)]) / CALLS * 1e6
    agree = max(agree, max(float(np.max(np.abs(numpy_333_one(poe, joints[k]) - poses[k, 0]))) for k in range(CALLS)))
    ok = int(np.sum((status == 0) & (n_solutions == 1)))
    print(f"  {'parloco C batch via cffi (no batched Robot API yet)':55s} {us_batch:8.3f}")
    print(f"  {'  the same into preallocated outputs (C only)':55s} {us_batch_reused:8.3f}")
    print(f"  {'parloco Robot.forward_displacement, one call':55s} {us_call:8.3f}")
    print(f"  {'numpy, vectorised over the batch':55s} {us_numpy_batch:8.3f}")
    print(f"  {'numpy, one call at a time (3x3 Rodrigues per joint)':55s} {us_numpy_call:8.3f}")
    print(f"  ratios: numpy batch / parloco batch {us_numpy_batch / us_batch:.1f}x (preallocated "
          f"{us_numpy_batch / us_batch_reused:.1f}x), numpy one call / "
          f"parloco one call {us_numpy_call / us_call:.1f}x, numpy one call / parloco batch "
          f"{us_numpy_call / us_batch:.0f}x")
    print(f"  {ok}/{BATCH} items OK with one solution; max |parloco pose - numpy pose| {agree:.1e}")
    print(f"  fresh outputs hold {MAX} solution slots per item ({sum(a.nbytes for a in outputs) / BATCH / 1024:.1f} KiB): "
          "allocating and first touching them is the gap to the preallocated call")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
