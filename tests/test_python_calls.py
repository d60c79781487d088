"""The Python layer's single-call entry points (src/parloco_gen/_python_calls.c): each returns
what the generated kernel it forwards to returns, bit for bit, in its packed output layout, and
the file is held to generated/'s rules (strict C99 under gcc and clang, no allocation, no I/O,
no mutable statics)."""
from __future__ import annotations

import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest

from parloco_gen import Robot, Status, impass, strider
from parloco_gen import thesis_examples as thesis
from parloco_gen._core import ffi, lib

ROOT = Path(__file__).resolve().parents[1]
SOURCE = ROOT / "src" / "parloco_gen" / "_python_calls.c"
STRICT = ["-std=c99", "-Wall", "-Wextra", "-Werror", "-pedantic", "-Wshadow", "-Wdouble-promotion",
          "-Wconversion"]


def _doubles(array):
    return ffi.from_buffer("double[]", array)


def _ints(array):
    return ffi.from_buffer("int[]", array)


@pytest.mark.parametrize("compiler", ["gcc", "clang"])
def test_entry_points_compile_under_the_strict_flags(compiler, tmp_path):
    if shutil.which(compiler) is None:
        pytest.skip(f"{compiler} not installed")
    result = subprocess.run([compiler, *STRICT, "-O2", "-I", str(ROOT / "generated"), "-c", str(SOURCE),
                             "-o", str(tmp_path / "calls.o")], capture_output=True, text=True)
    assert result.returncode == 0, result.stderr


def test_entry_points_allocate_nothing_and_keep_no_state():
    text = SOURCE.read_text()
    for forbidden in ("malloc(", "calloc(", "realloc(", "free(", "printf(", "fopen(", "exit(", "static "):
        assert forbidden not in text, forbidden


@pytest.fixture(scope="module")
def strider_robot():
    return Robot.from_description(ROOT / "robots" / "strider.toml")


def test_leg_ik_entry_point_equals_the_kernel(strider_robot):
    rng = np.random.default_rng(3)
    b = lib.PARLOCO_LEG_BRANCHES
    for leg in strider_robot.legs:
        model = np.concatenate([leg._poe, leg._rprr, leg._c_limits])
        for foot in [*rng.uniform(-1.0, 1.0, (20, 3)), np.array([50.0, 0.0, 0.0]), np.array([np.nan, 0, 0])]:
            joints, residual = np.full((b, 3), -7.0), np.full(b, -7.0)
            status_out, within = np.full(b, -7, np.intc), np.full(b, -7, np.intc)
            expected = lib.parloco_leg_rprr_ik(_doubles(leg._poe), _doubles(leg._rprr), _doubles(leg._c_limits),
                                               _doubles(foot), _doubles(joints), _doubles(residual),
                                               _ints(status_out), _ints(within))
            out = np.full(6 * b, -7.0)
            got = lib.parloco_py_leg_rprr_ik(_doubles(model), *foot.tolist(), _doubles(out))
            assert got == expected
            np.testing.assert_array_equal(out, np.concatenate([joints.ravel(), residual, status_out, within]))


def test_impass_ik_entry_point_equals_the_kernel():
    n = impass._N
    geometry = impass._DEFAULT_GEOMETRY._ptr
    for contact, topology, targets in [("parallel", 4.0, (5.336, 4.438)), ("parallel", 0.0, (8.0, 5.0)),
                                       ("skew", 20.0, (3.0, 2.0)), ("parallel", 4.0, (np.nan, 1.0))]:
        for pair in impass._PAIRS.values():
            virtual, joints, tail = (np.full(3 * n, -7.0) for _ in range(3))
            pose, flags, count = np.full(16 * n, -7.0), np.full(n, -7, np.intc), np.full(1, -7, np.intc)
            expected = lib.parloco_impass_inverse_kinematics(
                geometry, impass.CONTACTS[contact], topology, pair, list(targets), _doubles(virtual),
                _doubles(joints), _doubles(pose), _doubles(tail), _ints(flags), _ints(count))
            doubles, ints = np.full(25 * n, -7.0), np.full(n + 1, -7, np.intc)
            got = lib.parloco_py_impass_inverse_kinematics(geometry, impass.CONTACTS[contact], topology, pair,
                                                           *targets, _doubles(doubles), _ints(ints))
            assert got == expected
            np.testing.assert_array_equal(doubles, np.concatenate([joints, virtual, tail, pose]))
            np.testing.assert_array_equal(ints, np.concatenate([flags, count]))


def test_stance_fk_entry_point_equals_the_kernel_on_the_stance_rows(strider_robot):
    m = lib.PARLOCO_STANCE_MAX_FK_SOLUTIONS
    table_3_1 = thesis.TABLE_3_1
    pose = strider.body_pose(table_3_1["roll"], table_3_1["pitch"], table_3_1["yaw"], table_3_1["position"])
    feet = np.array(thesis.TABLE_3_2)
    joints = strider_robot.inverse_displacement(pose, feet)
    two_two_two = np.ones((3, 3), dtype=bool)
    for leg, joint in thesis.TABLE_3_4_UNSENSED:
        two_two_two[leg, joint] = False
    for stance in [(0, 1, 2), (2, 0, 1), (1, 2, 0)]:
        for sensed in (two_two_two, np.ones((3, 3), dtype=bool)):
            readings = np.where(sensed, joints[list(stance)], 0.0)
            c_mask = np.ascontiguousarray(sensed, dtype=np.intc)
            poe = np.ascontiguousarray(np.concatenate([strider_robot.legs[k]._poe for k in stance]))
            world = np.ascontiguousarray(feet[list(stance)])
            marked = joints.copy()
            for m_row, leg in enumerate(stance):
                marked[leg][~sensed[m_row]] = np.nan  # unsensed readings must not reach the solve
            outputs = {"poses": np.full(16 * m, -7.0), "joints": np.full(9 * m, -7.0), "feet": np.full(9 * m, -7.0),
                       "residuals": np.full(m, -7.0), "closest": np.full(1, -7.0), "stable": np.zeros(m, np.intc),
                       "pose_index": np.zeros(m, np.intc), "counts": np.full(4, -7, np.intc)}  # (ints: the entry point starts from 0)
            o, c = outputs, outputs["counts"]
            expected = lib.parloco_stance_forward_displacement(
                _doubles(poe), _doubles(readings), _ints(c_mask), ffi.NULL, _doubles(world), 1e-6,
                _doubles(o["poses"]), _doubles(o["joints"]), _doubles(o["feet"]), _doubles(o["residuals"]),
                _ints(o["stable"]), _ints(c[0:]), _ints(c[1:]), _doubles(o["closest"]), _ints(o["pose_index"]),
                _ints(c[2:]), _ints(c[3:]))
            out = np.full(37 * m + 5, -7.0)
            got = lib.parloco_py_stance_forward_displacement(
                _doubles(poe), _doubles(marked), len(marked), *stance, _ints(c_mask), ffi.NULL, _doubles(world),
                1e-6, _doubles(out))
            assert got == expected == 0
            np.testing.assert_array_equal(out, np.concatenate([o["poses"], o["joints"], o["feet"], o["residuals"],
                                                               o["closest"], o["stable"], o["pose_index"], c]))
    out = np.full(37 * m + 5, -7.0)
    for bad in [(0, 1, 3), (0, 1, -1), (0, 1, 1)]:  # a leg beyond the joints' rows, negative, repeated
        assert lib.parloco_py_stance_forward_displacement(
            _doubles(poe), _doubles(marked), len(marked), *bad, _ints(c_mask), ffi.NULL, _doubles(world), 1e-6,
            _doubles(out)) == Status.BAD_INPUT
        assert np.all(out == -7.0)  # nothing written
