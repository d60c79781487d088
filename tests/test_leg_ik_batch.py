"""The batched leg inverse kinematics against the single call, item by item.

parloco_leg_rprr_ik_batch (what ``Robot.leg_inverse_kinematics(leg, feet (N, 3))`` calls for
an R⊥R∥R leg) runs PARLOCO_LANES targets per block through lane kernels, phase by phase; the
single call parloco_leg_rprr_ik runs one target through scalar code. Each lane does the single
call's operations in its order, so every output must agree bit for bit: angles, residuals,
slot statuses, limit flags and the item's status, in every position of a block and of a
partial last block, next to unreachable, NaN, inf and oversized items. Robots: every
quadruped of example-robot-data (ANYmal's and HyQ's legs take the Newton steps in lanes) and
the hexapod and general-3R robots of the oracle tests (general 3R legs through the public API).
"""
from __future__ import annotations

import math
import shutil
import subprocess
import sys
import types
from pathlib import Path

import numpy as np
import pytest

from parloco_gen import Status
from parloco_gen._core import ffi, lib
from parloco_gen.leg_structure import RPRR
from parloco_gen.robot import Robot

from leg_batch_call import rprr_ik_batch
from leg_constructions import go1_like_robot, random_rprr_leg, reference_foot

sys.path.insert(0, str(Path(__file__).resolve().parent / "robots"))
import erd  # noqa: E402

LOCAL = {"hexapod": Path(__file__).resolve().parents[1] / "robots" / "hexapod.urdf",
         "general3r": Path(__file__).resolve().parent / "robots" / "general3r.urdf"}
ROBOTS = list(erd.URDFS) + list(LOCAL)
COUNT = 4 * 6 + 3  # not a multiple of PARLOCO_LANES: a partial last block


def _robot(name):
    return Robot.from_urdf(LOCAL[name] if name in LOCAL else erd.urdf_path(name))


def _targets(robot, leg, rng, count=COUNT):
    """Feet of random joint angles (within the limits), with bad items in the middle: out of
    reach, NaN, +-inf, beyond PARLOCO_LEG_MAX_LENGTH, the first joint's axis."""
    q = rng.uniform(-math.pi, math.pi, (count, robot.n_legs, 3))
    if leg.limits is not None:
        q[:, leg.index] = rng.uniform(np.maximum(leg.limits[:, 0], -math.pi),
                                      np.minimum(leg.limits[:, 1], math.pi), (count, 3))
    feet = robot.feet_from_joints(q)[0][:, leg.index].copy()
    feet[5] *= 50.0                                    # out of reach
    feet[6] = [np.nan, 0.1, 0.2]
    feet[9] = [0.1, np.inf, 0.2]
    feet[13] = [-np.inf, 0.0, 0.0]
    feet[14] = [2e6, 0.0, 0.0]                         # beyond the largest accepted length
    feet[17] = leg.classification.poe[9:12]            # on the first joint's axis
    return feet


def _single(leg, foot):
    joints, residual = np.empty(12), np.empty(4)
    flags = np.empty(8, dtype=np.intc)
    pointer = ffi.cast("double *", foot.ctypes.data)
    status = lib.parloco_leg_rprr_ik(
        ffi.cast("double *", leg._poe.ctypes.data), ffi.cast("double *", leg._rprr.ctypes.data),
        ffi.cast("double *", leg._c_limits.ctypes.data), pointer, ffi.cast("double *", joints.ctypes.data),
        ffi.cast("double *", residual.ctypes.data), ffi.cast("int *", flags.ctypes.data),
        ffi.cast("int *", flags.ctypes.data) + 4)
    return joints, residual, flags[:4], flags[4:], np.intc(status)


def _assert_rprr_batch_is_single_calls(leg, feet):
    batch = rprr_ik_batch(leg, feet)
    for k in range(len(feet)):
        single = _single(leg, np.ascontiguousarray(feet[k]))
        for name, b, s in zip(("joints", "residual", "branch_status", "within", "status"),
                              (batch[0][k], batch[1][k], batch[2][k], batch[3][k], batch[4][k]), single):
            assert np.asarray(b).tobytes() == np.asarray(s).tobytes(), (k, name, b, s)
    return batch


@pytest.mark.parametrize("name", ROBOTS)
def test_batch_equals_single_calls_bit_for_bit_on_every_leg(name):
    robot = _robot(name)
    rng = np.random.default_rng(sum(map(ord, name)))
    for leg in robot.legs:
        feet = _targets(robot, leg, rng)
        bad = ~np.all(np.isfinite(feet), axis=1) | (np.linalg.norm(np.nan_to_num(feet, posinf=1e9,
                                                                                 neginf=1e9), axis=1) > 1e6)
        if leg.structure == RPRR:
            joints, residual, branch_status, within, status = _assert_rprr_batch_is_single_calls(leg, feet)
            assert np.all(status[bad] == Status.BAD_INPUT) and np.all(branch_status[bad] == Status.BAD_INPUT)
            assert np.all(np.isnan(joints[bad])) and np.all(np.isnan(residual[bad])) and not np.any(within[bad])
            assert status[5] == Status.UNREACHABLE and np.all(np.isnan(joints[5]))
            good = ~bad
            good[[5, 17]] = False  # out of reach; the first axis (in reach only with no hip offset)
            assert np.all(status[good] == Status.OK)
        # the public batched call: the slots and angles of the single call's branches
        joints, slot_status = robot.leg_inverse_kinematics(leg.index, feet)
        assert joints.shape == (COUNT, 4, 3) and slot_status.shape == (COUNT, 4)
        assert np.all(np.isnan(joints[bad])) and not np.any(slot_status[bad] == Status.OK)
        for k in np.flatnonzero(~bad):
            branches = robot.leg_inverse_kinematics(leg.index, feet[k])
            found = [s for s in range(4) if slot_status[k, s] != Status.UNREACHABLE]
            assert [leg.branch_labels[s] for s in found] == [b.branch for b in branches]
            for s, branch in zip(found, branches):
                assert np.array_equal(joints[k, s], branch.joints)


@pytest.mark.parametrize("count", [1, 2, 3, 4, 5, 7, 8, 9, 13])
def test_every_position_of_a_block_and_of_a_partial_block(count):
    """A NaN item, an unreachable item and a good one in each position of blocks of every
    fill: the neighbours of a bad lane keep their single-call bits."""
    robot = Robot(go1_like_robot())
    leg = robot.legs[2]
    rng = np.random.default_rng(count)
    for position in range(count):
        feet = _targets(robot, leg, rng, count=max(count, 18))[:count]
        feet[position] = [np.nan, np.nan, np.nan] if position % 2 == 0 else [5.0, 5.0, 5.0]
        status = _assert_rprr_batch_is_single_calls(leg, feet)[4]
        assert status[position] == (Status.BAD_INPUT if position % 2 == 0 else Status.UNREACHABLE)


def test_batch_with_null_outputs_or_no_items_writes_no_garbage():
    robot = Robot(go1_like_robot())
    leg = robot.legs[0]
    status = np.full(3, 99, dtype=np.intc)
    feet = np.zeros((3, 3))
    lib.parloco_leg_rprr_ik_batch(3, ffi.cast("double *", leg._poe.ctypes.data),
                                  ffi.cast("double *", leg._rprr.ctypes.data),
                                  ffi.cast("double *", leg._c_limits.ctypes.data),
                                  ffi.cast("double *", feet.ctypes.data), ffi.NULL, ffi.NULL, ffi.NULL,
                                  ffi.NULL, ffi.cast("int *", status.ctypes.data))
    assert list(status) == [Status.BAD_INPUT] * 3
    joints, status = robot.leg_inverse_kinematics(0, np.empty((0, 3)))
    assert joints.shape == (0, 4, 3) and status.shape == (0, 4)


@pytest.mark.parametrize("tilt", [4.9e-12, 3e-10])
def test_a_skewed_leg_reaches_the_exact_tolerance_with_true_residuals_in_lanes(tilt):
    """A leg within the classification tolerance (knee axis tilted by ``tilt``: ANYmal's and
    HyQ's 4.9e-12, and more) takes the ideal-Jacobian step after the closed form, in lanes and
    in the single call alike: every branch, knee- (whose theta3 is knee+'s mirrored) included,
    ends within 1e-12 m (LEG_EXACT_TOLERANCE, 1e-13, times the leg's size), and its reported
    residual is |foot(joints) - target| recomputed here from the returned angles by the exact
    forward map (numpy, not the kernel's trig)."""
    rng = np.random.default_rng(int(1e12 * tilt))
    leg = random_rprr_leg(rng)
    axis = np.cross(leg.axes[2], rng.normal(size=3))
    leg.axes = leg.axes.copy()
    leg.axes[2] = leg.axes[2] + tilt * axis / np.linalg.norm(axis)
    robot = Robot(types.SimpleNamespace(name="tilted", base="base", legs=[leg]))
    model = robot.legs[0]
    assert model.structure == RPRR and model.classification.parallelism > 0.5 * tilt
    q = rng.uniform(-math.pi, math.pi, (4 * 10 + 1, 3))
    feet = robot.feet_from_joints(q[:, None, :])[0].reshape(-1, 3)
    joints, residual, branch_status, _, status = _assert_rprr_batch_is_single_calls(model, feet)
    assert np.all(status == Status.OK)
    for k, target in enumerate(feet):
        for slot in np.flatnonzero(branch_status[k] != Status.UNREACHABLE):
            angles = joints[k, 3 * slot:3 * slot + 3]
            true = np.linalg.norm(reference_foot(leg.axes, leg.points, leg.foot, angles) - target)
            assert residual[k, slot] <= 1e-12 and true <= 1e-12, (k, slot, residual[k, slot], true)
            assert abs(residual[k, slot] - true) <= 1e-14, (k, slot, residual[k, slot], true)


CC = shutil.which("cc") or shutil.which("gcc")
GENERATED = Path(__file__).resolve().parents[1] / "generated"
# the Python extension's flags (src/parloco_gen/_build_ffi.py), the lane blocks everywhere
EXTENSION_FLAGS = ["-std=c99", "-Wall", "-Wextra", "-Werror", "-pedantic", "-O3", "-fno-math-errno",
                   "-fno-trapping-math", "-DPARLOCO_TARGET_CLONES", "-DPARLOCO_WIDE_LANES=1"]


@pytest.fixture(scope="module")
def dump_drivers(tmp_path_factory):
    """tests/c/leg_ik_batch_dump.c against generated/ built twice: the lane block on GCC's
    vectors (PARLOCO_VECTOR4 1, where the compiler is GCC 9 or later) and in the C99 lane loops
    (PARLOCO_VECTOR4 0, what clang and other compilers build)."""
    if CC is None:
        pytest.skip("no C compiler")
    tmp = tmp_path_factory.mktemp("leg_dump")
    sources = [str(GENERATED / "parloco_leg.c"), str(GENERATED / "parloco_common.c"),
               str(GENERATED / "parloco_roots.c"), str(Path(__file__).resolve().parent / "c" / "leg_ik_batch_dump.c")]
    drivers = {}
    for vectors in (1, 0):
        drivers[vectors] = tmp / f"dump_{vectors}"
        subprocess.run([CC, *EXTENSION_FLAGS, f"-DPARLOCO_VECTOR4={vectors}", f"-I{GENERATED}", *sources, "-lm",
                        "-o", str(drivers[vectors])], check=True)
    return drivers


@pytest.mark.parametrize("name", list(erd.URDFS))
def test_vector_and_c99_lane_blocks_agree_bit_for_bit(name, dump_drivers):
    """The lane block on GCC's vectors and its C99 fallback (the same operations) give the same
    bits, each equal to its single calls, on every leg of every quadruped of example-robot-data
    (Go1, ANYmal C and Solo12 mirror the first-joint branches, HyQ takes eight atan2; ANYmal's
    and HyQ's legs take the Newton steps), with the bad items of _targets and a partial block."""
    robot = _robot(name)
    rng = np.random.default_rng(sum(map(ord, name)) + 1)
    for leg in robot.legs:
        if leg.structure != RPRR:
            continue
        feet = _targets(robot, leg, rng, count=4 * 40 + 3)
        numbers = np.concatenate([leg._poe, leg._rprr, leg._c_limits])
        text = " ".join(repr(float(v)) for v in numbers) + f"\n{len(feet)}\n" + "\n".join(
            " ".join(repr(float(v)) for v in foot) for foot in feet) + "\n"
        outputs = {vectors: subprocess.run([str(driver)], input=text, capture_output=True, text=True,
                                           check=True).stdout.splitlines()
                   for vectors, driver in dump_drivers.items()}
        assert len(outputs[1]) == 2 * len(feet)
        assert outputs[1] == outputs[0], (name, leg.index)
        assert outputs[1][:len(feet)] == outputs[1][len(feet):], (name, leg.index)  # batch == single calls
