"""`make bench`: legs of real robots (example-robot-data URDFs) against what a user would write.

Per robot, in one run:
- leg inverse kinematics, every branch: ns per leg in C over the robot's own folder (parloco
  derive --urdf, its numbers folded in), by a loop of single calls (parloco_NAME_leg_ik) and by
  the batched call (parloco_NAME_leg_ik_batch: PARLOCO_LANES targets per lane block), each
  built twice: with the folder Makefile's -O2 and with the Python extension's flags (-O3
  -fno-math-errno -fno-trapping-math, AVX2 target clones: the lane blocks in SIMD); and
  batched from Python (the runtime kernels of parloco_gen.Robot), beside Pinocchio's
  damped-least-squares Newton from Python started at the neutral posture (one branch per
  solve; its success rate and how many of its answers lie outside the joint limits);
- feet plus foot Jacobians of the whole robot: batched from Python (and in the C loop) beside
  Pinocchio's per-call forward kinematics with the feet read out and the feet's frame
  Jacobians.
Needs the test extras (pin, example-robot-data). Nothing is asserted: speed is not a unit test.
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
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "tests" / "robots"))

import erd  # noqa: E402
from derive.robot_folder import write_robot_folder  # noqa: E402
from parloco_gen.robot import Robot  # noqa: E402

ROBOTS = ("go1", "anymal_c", "solo12", "hyq")
BATCH = 100_000
NEWTON_TARGETS = 200


def _random_joints(robot, rng, n):
    joints = rng.uniform(-math.pi, math.pi, (n, robot.n_legs, 3))
    for leg in robot.legs:
        if leg.limits is not None:
            low = np.maximum(leg.limits[:, 0], -math.pi)
            high = np.minimum(leg.limits[:, 1], math.pi)
            joints[:, leg.index] = rng.uniform(low, high, (n, 3))
    return joints


# The folder Makefile's optimisation, and the Python extension's (src/parloco_gen/_build_ffi.py)
BUILDS = {"O2": ["-O2"], "ext": ["-O3", "-fno-math-errno", "-fno-trapping-math", "-Wno-psabi", "-DPARLOCO_TARGET_CLONES"]}


def c_loop(robot, name, base_feet):
    """{build: (ns per leg IK with all branches by single calls, ns per whole-robot feet +
    Jacobians, ns per leg IK by the batched call)} in C, for each of BUILDS."""
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp) / name
        write_robot_folder(robot, name, folder)
        cc = os.environ.get("CC", "cc")
        lines = "\n".join(f"{k % robot.n_legs} " + " ".join(repr(float(v)) for v in base_feet[k, k % robot.n_legs])
                          for k in range(min(4096, len(base_feet))))
        result = {}
        for build, flags in BUILDS.items():
            exe = Path(tmp) / f"bench_{build}"
            subprocess.run([cc, "-std=c99", *flags, f'-DROBOT_HEADER="parloco_{name}.h"', f"-DROBOT={name}",
                            f"-DROBOT_UPPER={name.upper()}", "-I", str(folder),
                            str(ROOT / "bench" / "c_bench_robot.c"),
                            *sorted(str(p) for p in folder.glob("*.c")), "-lm", "-o", str(exe)], check=True)
            runs = [subprocess.run([str(exe)], input=lines, capture_output=True, text=True,
                                   check=True).stdout.split() for _ in range(3)]
            result[build] = tuple(min(float(r[k]) for r in runs) for k in range(3))
        return result


def python_batched_ik_ns(robot, base_feet):
    best = math.inf
    for _ in range(5):
        start = time.perf_counter()
        for leg in robot.legs:
            robot.leg_inverse_kinematics(leg.index, base_feet[:, leg.index])
        best = min(best, (time.perf_counter() - start) / (len(base_feet) * robot.n_legs))
    return best * 1e9


def python_batched_fk_ns(robot, joints):
    best = math.inf
    for _ in range(5):
        start = time.perf_counter()
        robot.feet_and_jacobians(joints)
        best = min(best, (time.perf_counter() - start) / len(joints))
    return best * 1e9


def pinocchio_newton(pin, model, robot, joints, limits_of):
    """Damped least squares on the foot position from the neutral posture, from Python."""
    data = model.createData()
    solved = outside = 0
    elapsed = 0.0
    for k in range(len(joints)):
        leg = robot.legs[k % robot.n_legs]
        frame = model.getFrameId(leg.name, pin.BODY)
        q = erd.pin_configuration(pin, model, robot.legs, joints[k])
        pin.framesForwardKinematics(model, data, q)
        target = data.oMf[frame].translation.copy()
        start = time.perf_counter()
        q = pin.neutral(model)
        for _ in range(100):
            pin.framesForwardKinematics(model, data, q)
            error = data.oMf[frame].translation - target
            if np.linalg.norm(error) < 1e-10:
                break
            jacobian = pin.computeFrameJacobian(model, data, q, frame, pin.LOCAL_WORLD_ALIGNED)[:3]
            step = -jacobian.T @ np.linalg.solve(jacobian @ jacobian.T + 1e-8 * np.eye(3), error)
            q = pin.integrate(model, q, step)
        elapsed += time.perf_counter() - start
        if np.linalg.norm(error) < 1e-10:
            solved += 1
            low, high = limits_of(leg)
            angles = np.array([q[model.joints[model.getJointId(j)].idx_q] for j in leg.joint_names])
            outside += not np.all((angles >= low) & (angles <= high))
    return elapsed / len(joints) * 1e6, solved / len(joints), outside / max(solved, 1)


def pinocchio_fk_us(pin, model, robot, joints):
    data = model.createData()
    frames = [model.getFrameId(leg.name, pin.BODY) for leg in robot.legs]
    qs = [erd.pin_configuration(pin, model, robot.legs, j) for j in joints[:2000]]
    best_fk = best_all = math.inf
    for _ in range(3):
        start = time.perf_counter()
        for q in qs:
            pin.framesForwardKinematics(model, data, q)
            [data.oMf[f].translation.copy() for f in frames]
        best_fk = min(best_fk, (time.perf_counter() - start) / len(qs))
        start = time.perf_counter()
        for q in qs:
            pin.computeJointJacobians(model, data, q)
            pin.framesForwardKinematics(model, data, q)
            [data.oMf[f].translation.copy() for f in frames]
            [pin.getFrameJacobian(model, data, f, pin.LOCAL_WORLD_ALIGNED)[:3] for f in frames]
        best_all = min(best_all, (time.perf_counter() - start) / len(qs))
    return best_fk * 1e6, best_all * 1e6


def main() -> int:
    pin = erd.import_oracle("pinocchio")
    print("Robot legs (issue 12): every IK branch per leg, and feet + foot Jacobians per robot")
    print(f"load average at start: {os.getloadavg()[0]:.2f}")
    print("leg IK [ns/leg]: C single = a loop of parloco_NAME_leg_ik, C batch = parloco_NAME_leg_ik_batch, "
          "each built -O2 (the folder Makefile) and with the extension's flags (ext: -O3, SIMD)")
    print(f"{'robot':10s} {'single O2':>9s} {'batch O2':>9s} {'single ext':>10s} {'batch ext':>9s} "
          f"{'Py batch':>9s} {'pin DLS':>9s} {'ratio':>8s} {'DLS ok':>7s} {'out-lim':>7s} | "
          f"{'C feet+J':>9s} {'Py batch':>9s} {'pin FK':>8s} {'pin FK+J':>9s} {'ratio':>7s}")
    print(f"{'':10s} {'[ns/leg]':>9s} {'[ns/leg]':>9s} {'[ns/leg]':>10s} {'[ns/leg]':>9s} {'[ns/leg]':>9s} "
          f"{'[us]':>9s} {'>=1000x':>8s} {'':>7s} {'':>7s} | "
          f"{'[ns]':>9s} {'[ns]':>9s} {'[us]':>8s} {'[us]':>9s} {'>=50x':>7s}")
    rng = np.random.default_rng(0)
    for name in ROBOTS:
        path = erd.urdf_path(name)
        robot = Robot.from_urdf(path)
        model = pin.buildModelFromUrdf(str(path))
        joints = _random_joints(robot, rng, BATCH)
        base_feet = robot.feet_from_joints(joints)[0]
        c = c_loop(robot, name, base_feet)
        py_ik = python_batched_ik_ns(robot, base_feet)
        py_fk = python_batched_fk_ns(robot, joints)

        def limits_of(leg):
            return leg.limits[:, 0], leg.limits[:, 1]

        newton_us, success, outside = pinocchio_newton(pin, model, robot, joints[:NEWTON_TARGETS], limits_of)
        pin_fk, pin_all = pinocchio_fk_us(pin, model, robot, joints)
        ratio_ik = newton_us * 1e3 / py_ik
        ratio_fk = pin_all * 1e3 / py_fk
        print(f"{name:10s} {c['O2'][0]:9.1f} {c['O2'][2]:9.1f} {c['ext'][0]:10.1f} {c['ext'][2]:9.1f} "
              f"{py_ik:9.1f} {newton_us:9.1f} {ratio_ik:7.0f}x {success:7.1%} {outside:7.1%} | "
              f"{c['O2'][1]:9.1f} {py_fk:9.1f} {pin_fk:8.2f} {pin_all:9.2f} {ratio_fk:6.0f}x")
    print(f"load average at end: {os.getloadavg()[0]:.2f}")
    print("targets: C leg IK <= 60 ns per leg (all branches); Python batched >= 1000x the DLS Newton; "
          "feet + Jacobians batched >= 50x Pinocchio's per-call FK + Jacobians; ours solve 100% of "
          "reachable targets (tests/test_robot_oracle.py)")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
