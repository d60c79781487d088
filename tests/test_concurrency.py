"""Concurrency (issue 8): the batched C loops release the GIL, and concurrent calls from several
Python threads give results bit-identical to serial calls.

The C is reentrant (no globals or mutable statics: test_packaging checks the source) and cffi's
API mode releases the GIL around every C call. The first test proves the release without
timing two threads against one (noisy on a shared machine): while one thread is inside a long
batched C call, the main thread must keep running Python code.
"""
from __future__ import annotations

import math
import threading
import time

import numpy as np

from parloco_gen import strider

MASK_222 = np.array([[0, 1, 1], [1, 0, 1], [1, 1, 0]], dtype=bool)
FEET = np.array([[0.716, 0.0, 0.0], [-0.358, 0.620, 0.0], [-0.358, -0.620, 0.0]])
SIDES = [float(np.linalg.norm(FEET[i] - FEET[(i + 1) % 3])) for i in range(3)]


def _stances(n: int, seed: int):
    rng = np.random.default_rng(seed)
    poses = strider.body_pose(rng.uniform(-0.3, 0.3, n), rng.uniform(-0.3, 0.3, n),
                              rng.uniform(-math.pi, math.pi, n),
                              np.stack([rng.uniform(-0.2, 0.2, n), rng.uniform(-0.2, 0.2, n),
                                        rng.uniform(1.0, 1.6, n)], axis=1))
    joints, status = strider.inverse_displacement(poses, FEET)
    return poses, joints[status == 0]


def test_batched_c_loop_releases_the_gil():
    _, joints = _stances(400, 1)
    batch = np.concatenate([joints] * 8)  # ~3000 2-2-2 solves: well over 50 ms of C
    window = {}

    def worker():
        window["start"] = time.perf_counter()
        strider.forward_displacement(batch, MASK_222, base_sides=SIDES)
        window["end"] = time.perf_counter()

    thread = threading.Thread(target=worker)
    ticks = []
    thread.start()
    while thread.is_alive():
        ticks.append(time.perf_counter())  # Python bytecode: needs the GIL
    thread.join()
    start, end = window["start"], window["end"]
    inside = [t for t in ticks if start + 0.2 * (end - start) < t < end - 0.2 * (end - start)]
    # with the GIL held for the whole C call, the main thread could not run in its middle 60%
    assert len(inside) > 1000, (len(inside), end - start)


def _run_all(poses, joints):
    """Every batched entry point once, results as a tuple of arrays."""
    fk = strider.forward_displacement(joints, MASK_222, base_sides=SIDES)
    ik, ik_status = strider.inverse_displacement(poses[: len(joints)], FEET)
    feet, feet_status = strider.feet_from_joints(joints, poses[: len(joints)])
    J_x, J_q, jac_status = strider.jacobians(joints)
    twist = np.tile([0.1, -0.2, 0.05, 0.3, 0.0, -0.1], (len(joints), 1))
    rates, rates_status = strider.joint_rates(twist, joints)
    body, residual, body_status = strider.body_twist(np.nan_to_num(rates), np.ones((3, 3), bool), joints)
    report = strider.conditioning(joints, np.ones((3, 3), bool))
    solutions = np.concatenate([fk.joints[k, :n] for k, n in enumerate(fk.count)])
    poses_fk = np.concatenate([fk.poses[k, :n] for k, n in enumerate(fk.count)])  # the rest is unwritten
    return (solutions, poses_fk, fk.count, fk.status, fk.total, ik, ik_status, feet, feet_status,
            J_x, J_q, jac_status, rates, rates_status, body, residual, body_status,
            report.sigma_min, report.inverse_condition, report.status)


def _identical(a, b) -> bool:
    return all(x.shape == y.shape and np.array_equal(x, y, equal_nan=x.dtype.kind == "f")
               for x, y in zip(a, b))


def test_concurrent_calls_give_results_identical_to_serial_calls():
    inputs = [_stances(150, seed) for seed in range(4)]
    serial = [_run_all(poses, joints) for poses, joints in inputs]
    results: dict[int, list] = {k: [] for k in range(len(inputs))}
    errors = []
    barrier = threading.Barrier(len(inputs))

    def worker(k):
        try:
            barrier.wait()
            for _ in range(3):
                results[k].append(_run_all(*inputs[k]))
        except Exception as exc:  # pragma: no cover - reported below
            errors.append(exc)

    threads = [threading.Thread(target=worker, args=(k,)) for k in range(len(inputs))]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert not errors, errors
    for k in range(len(inputs)):
        for repeat in results[k]:
            assert _identical(repeat, serial[k]), f"thread {k} differs from the serial result"
