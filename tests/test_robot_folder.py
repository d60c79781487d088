"""A robot's own C folder (parloco derive --urdf / derive/robot_folder.py).

Rendered for a synthetic robot, copied alone, built with its own Makefile under the strict
flags, and driven from tests/robot_folder/driver.c: its folded closed forms must give the
numbers of the runtime kernels (generated/parloco_leg.c) that parloco_gen.Robot calls.
"""
from __future__ import annotations

import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from parloco_gen import Status
from parloco_gen.robot import Robot

from leg_constructions import go1_like_robot, random_robot

ROOT = Path(__file__).resolve().parents[1]
STRICT = "-std=c99 -Wall -Wextra -Werror -pedantic -O2"
CC = shutil.which("cc") or shutil.which("gcc")
pytestmark = pytest.mark.skipif(CC is None, reason="no C compiler")


def _folder(robot, name, out):
    sys.path.insert(0, str(ROOT))
    from derive.robot_folder import write_robot_folder
    return write_robot_folder(robot, name, out)


def _build(robot, name, tmp_path):
    folder = tmp_path / name
    _folder(robot, name, folder)
    subprocess.run(["make", "-s", "-C", str(folder), f"CC={CC}", f"CFLAGS={STRICT}"], check=True)
    driver = tmp_path / f"{name}_driver"
    subprocess.run([CC, *STRICT.split(), f'-DROBOT_HEADER="parloco_{name}.h"', f"-DROBOT={name}",
                    f"-DROBOT_UPPER={name.upper()}", f"-I{folder}", str(ROOT / "tests/robot_folder/driver.c"),
                    str(folder / "libparloco.a"), "-lm", "-o", str(driver)], check=True)
    return folder, driver


def _run(driver, lines):
    out = subprocess.run([str(driver)], input="\n".join(lines) + "\n", capture_output=True, text=True,
                         check=True).stdout.split("\n")
    return [np.array(line.split(), dtype=float) for line in out if line]


@pytest.mark.parametrize("make, name", [(go1_like_robot, "go1_like"),
                                        (lambda: random_robot(np.random.default_rng(11), 3), "tri")])
def test_folded_folder_builds_alone_and_matches_the_runtime_kernels(make, name, tmp_path):
    robot = Robot(make())
    _, driver = _build(robot, name, tmp_path)
    rng = np.random.default_rng(12)
    q = rng.uniform(-np.pi, np.pi, (30, robot.n_legs, 3))
    feet = np.array([robot.feet_from_joints(qk) for qk in q])
    lines = [f"fk {i} " + " ".join(repr(float(v)) for v in q[k, i]) for k in range(30) for i in range(robot.n_legs)]
    lines += [f"ik {i} " + " ".join(repr(float(v)) for v in feet[k, i]) for k in range(30) for i in range(robot.n_legs)]
    forces = rng.normal(size=(robot.n_legs, 3))
    lines.append("torques " + " ".join(repr(float(v)) for v in (*q[0].ravel(), *forces.ravel())))
    results = _run(driver, lines)
    n = 30 * robot.n_legs
    for row, (k, i) in zip(results[:n], [(k, i) for k in range(30) for i in range(robot.n_legs)]):
        assert row[0] == Status.OK
        assert np.max(np.abs(row[1:4] - feet[k, i])) <= 1e-13
        assert np.max(np.abs(row[4:13] - robot.foot_jacobian(i, q[k, i]).ravel())) <= 1e-12
    for row, (k, i) in zip(results[n:2 * n], [(k, i) for k in range(30) for i in range(robot.n_legs)]):
        joints, status = robot.leg_inverse_kinematics(i, feet[k, i][None])
        assert row[0] == Status.OK
        assert list(row[17:21].astype(int)) == list(status[0])
        ok = status[0] != Status.UNREACHABLE
        assert np.max(np.abs(row[1:13].reshape(4, 3)[ok] - joints[0][ok])) <= 1e-11
        assert np.all(row[13:17][ok] <= 1e-12)
    torques = robot.joint_torques(q[0], forces)
    assert np.max(np.abs(results[-1][1:] - torques.ravel())) <= 1e-12


def test_folding_removes_the_zero_offsets():
    sys.path.insert(0, str(ROOT))
    from derive.robot_folder import robot_module
    from derive.codegen.cse import lower
    from derive.legs.module import module as runtime_module

    folded = {s.name: lower(s).total_ops for s in robot_module(Robot(go1_like_robot()), "go1_like").functions}
    generic = {s.name: lower(s).total_ops for s in runtime_module().functions}
    assert folded["go1_like_leg0_foot"] < generic["parloco_leg_foot"] / 4
    assert folded["go1_like_leg0_foot_jacobian"] < generic["parloco_leg_foot_jacobian"] / 4


def test_rendering_is_byte_stable_and_names_are_checked(tmp_path):
    robot = Robot(go1_like_robot())
    first = {p.name: p.read_bytes() for p in _folder(robot, "go1_like", tmp_path / "a")}
    second = {p.name: p.read_bytes() for p in _folder(robot, "go1_like", tmp_path / "b")}
    assert first == second and "README.md" in first
    readme = first["README.md"].decode()
    assert "FL_foot" in readme and "FL_hip_joint, FL_thigh_joint, FL_calf_joint" in readme
    with pytest.raises(ValueError, match="C identifier"):
        _folder(robot, "Go1-robot", tmp_path / "c")
    assert not (tmp_path / "c").exists()
