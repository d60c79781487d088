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
from parloco_gen._stance_jacobian import SingularJacobianError
from parloco_gen.robot import Robot

from leg_constructions import go1_like_robot, random_robot, wrapped_distance

ROOT = Path(__file__).resolve().parents[1]
STRICT = "-std=c99 -Wall -Wextra -Werror -pedantic -O2"
CC = shutil.which("cc") or shutil.which("gcc")
pytestmark = pytest.mark.skipif(CC is None, reason="no C compiler")


def _folder(robot, name, out):
    sys.path.insert(0, str(ROOT))
    from derive.robot_folder import write_robot_folder
    return write_robot_folder(robot, name, out)


@pytest.fixture(scope="module")
def go1_like_folder(tmp_path_factory):
    """(robot, folder, {file: bytes}) of the Go1-like robot, rendered once for the tests below."""
    robot = Robot(go1_like_robot())
    folder = tmp_path_factory.mktemp("go1_like") / "go1_like"
    rendered = {p.name: p.read_bytes() for p in _folder(robot, "go1_like", folder)}
    return robot, folder, rendered


def _build(robot, name, tmp_path, rendered=None):
    """Render (or copy the already rendered folder), build with its Makefile, link the driver."""
    folder = tmp_path / name
    if rendered is None:
        _folder(robot, name, folder)
    else:
        shutil.copytree(rendered, folder)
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


@pytest.mark.parametrize("name", ["go1_like", "tri"])
def test_folded_folder_builds_alone_and_matches_the_runtime_kernels(name, go1_like_folder, tmp_path):
    if name == "go1_like":
        robot, rendered, _ = go1_like_folder
        _, driver = _build(robot, name, tmp_path, rendered)
    else:
        robot = Robot(random_robot(np.random.default_rng(11), 3))
        _, driver = _build(robot, name, tmp_path)
    _check_legs(robot, driver, np.random.default_rng(12))


def _check_legs(robot, driver, rng):
    """Feet, foot Jacobians, every inverse-kinematics slot and the statics of the folder's C
    against parloco_gen.Robot (generated/'s runtime kernels) over random joint angles."""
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
        within = robot.leg_inverse_kinematics(i, feet[k, i])
        assert [bool(b.within_limits) for b in within] == [bool(v) for v in row[21:25][ok]]
        # the angles that made the target are among the branches
        assert min(wrapped_distance(row[1 + 3 * s: 4 + 3 * s], q[k, i]) for s in np.flatnonzero(ok)) <= 1e-8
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


def test_rendering_is_byte_stable_and_names_are_checked(go1_like_folder, tmp_path):
    robot, _, first = go1_like_folder
    second = {p.name: p.read_bytes() for p in _folder(robot, "go1_like", tmp_path / "b")}
    assert first == second and "README.md" in first
    readme = first["README.md"].decode()
    assert "FL_foot" in readme and "FL_hip_joint, FL_thigh_joint, FL_calf_joint" in readme
    with pytest.raises(ValueError, match="C identifier"):
        _folder(robot, "Go1-robot", tmp_path / "c")
    assert not (tmp_path / "c").exists()


# ---- stance kinematics in the folder (issue 13, section 4) ---------------------------------

# Go1, ANYmal C (its joint frames rotated) and three general 3R legs (tests/robots/general3r.urdf:
# Pieper's reduction in the folder); the hexapod's six legs run through the same per-leg
# template (its 23 s of rendering were the slowest of make test)
STANCE_ROBOTS = ["go1", "anymal_c", "general3r"]
HEXAPOD = ROOT / "robots" / "hexapod.urdf"
# (sensed joints of the three stance legs, how the feet are given): 2-2-2 and 3-2-1 twice
STANCE_CASES = [
    ([[1, 1, 1], [1, 1, 1], [1, 1, 1]], "none"),
    ([[1, 1, 1], [1, 1, 1], [1, 0, 1]], "world"),
    ([[1, 1, 1], [1, 1, 1], [0, 0, 1]], "distances"),
    ([[1, 1, 1], [0, 1, 1], [1, 1, 0]], "world"),
    ([[1, 1, 1], [1, 0, 1], [0, 1, 0]], "world"),
    ([[1, 1, 1], [0, 1, 1], [1, 0, 0]], "distances"),
    ([[1, 1, 0], [0, 1, 1], [1, 0, 1]], "world"),
    ([[0, 1, 1], [1, 0, 1], [1, 1, 0]], "distances"),
]


def _stance_robot(name):
    if name == "hexapod":
        return Robot.from_urdf(HEXAPOD)
    if name == "general3r":
        return Robot.from_urdf(ROOT / "tests" / "robots" / "general3r.urdf")
    sys.path.insert(0, str(ROOT / "tests" / "robots"))
    import erd
    return Robot.from_urdf(erd.urdf_path(name))


@pytest.fixture(scope="module", params=STANCE_ROBOTS)
def stance_folder(request, tmp_path_factory):
    """(robot, driver) of the robot's folder, built alone with the strict flags."""
    robot = _stance_robot(request.param)
    tmp = tmp_path_factory.mktemp(request.param)
    folder = tmp / request.param
    _folder(robot, request.param, folder)
    subprocess.run(["make", "-s", "-C", str(folder), f"CC={CC}", f"CFLAGS={STRICT}"], check=True)
    driver = tmp / "driver"
    name = request.param
    subprocess.run([CC, *STRICT.split(), f'-DROBOT_HEADER="parloco_{name}.h"',
                    f'-DROBOT_STANCE_HEADER="parloco_{name}_stance.h"',
                    f'-DROBOT_TRACKER_HEADER="parloco_{name}_tracker.h"', f"-DROBOT={name}",
                    f"-DROBOT_UPPER={name.upper()}", f"-I{folder}", str(ROOT / "tests/robot_folder/driver.c"),
                    str(folder / "libparloco.a"), "-lm", "-o", str(driver)], check=True)
    return robot, driver, folder


def _numbers(values):
    return " ".join(repr(float(v)) for v in np.ravel(values))


def _random_state(robot, rng):
    joints = rng.uniform(-1.5, 1.5, (robot.n_legs, 3))
    for leg in robot.legs:
        if leg.limits is not None:
            joints[leg.index] = rng.uniform(np.maximum(leg.limits[:, 0], -1.5), np.minimum(leg.limits[:, 1], 1.5))
    pose = np.eye(4)
    axis = rng.normal(0.0, 0.3, 3)
    angle = float(np.linalg.norm(axis))
    k = axis / angle
    cross = np.array([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])
    pose[:3, :3] = np.eye(3) + np.sin(angle) * cross + (1 - np.cos(angle)) * cross @ cross
    pose[:3, 3] = rng.normal(0.0, 0.3, 3)
    return joints, pose


def _fd_line(robot, stance, joints, sensed, kind, given):
    code = {"none": 0, "distances": 1, "world": 2}[kind]
    line = f"fd {stance[0]} {stance[1]} {stance[2]} {code} {_numbers(joints)} " + " ".join(
        str(int(v)) for v in np.ravel(sensed))
    return line + ("" if given is None else " " + _numbers(given))


def _parse_fd(row):
    status, n, total, n_poses, consistent = (int(v) for v in row[:5])
    closest, same = row[5], int(row[6])
    solutions = [row[7 + 37 * s: 7 + 37 * (s + 1)] for s in range(n)]
    return status, total, n_poses, consistent, closest, same, solutions


def _stances(robot):
    if robot.n_legs == 6:
        return [(0, 2, 4), (1, 3, 5), (3, 4, 2)]
    if robot.n_legs == 3:
        return [(0, 1, 2), (2, 0, 1), (1, 2, 0)]
    return [(0, 1, 2), (1, 3, 2), (3, 0, 1), (2, 3, 0)]


def test_folder_forward_displacement_matches_the_robot(stance_folder):
    robot, driver, _ = stance_folder
    rng = np.random.default_rng(21)
    calls, lines = [], []
    for stance in _stances(robot):
        for mask3, kind in STANCE_CASES:
            joints, pose = _random_state(robot, rng)
            sensed = np.zeros((robot.n_legs, 3), dtype=bool)
            sensed[list(stance)] = np.array(mask3, dtype=bool)
            world = robot.feet_from_joints(joints, pose)[list(stance)]
            distances = np.array([np.linalg.norm(world[k] - world[(k + 1) % 3]) for k in range(3)])
            given = {"none": None, "world": world, "distances": distances}[kind]
            readings = np.where(sensed, joints, 0.0)
            calls.append((stance, readings, sensed, kind, given))
            lines.append(_fd_line(robot, stance, readings, sensed, kind, given))
    cases = set()
    for (stance, readings, sensed, kind, given), row in zip(calls, _run(driver, lines)):
        result = robot.forward_displacement(readings, sensed, stance, foot_distances=given if kind == "distances"
                                            else None, feet=given if kind == "world" else None)
        status, total, n_poses, consistent, closest, same, solutions = _parse_fd(row)
        cases.add(result.case)
        assert same == 1, "the batched call wrote other numbers"
        assert status == result.status
        assert (total, n_poses, bool(consistent)) == (result.total, len(result.poses), result.consistent)
        assert len(solutions) == len(result.solutions) and len(solutions) >= 1
        assert abs(closest - result.closest) <= 1e-12
        for reference in result.solutions:
            flat = np.concatenate([reference.pose.ravel(), reference.joints.ravel(), reference.feet.ravel()])
            errors = [np.max(np.abs(s[:34] - flat)) for s in solutions]
            best = solutions[int(np.argmin(errors))]
            assert min(errors) <= 1e-12, (result.case, stance, min(errors))
            assert abs(best[34] - reference.residual) <= 1e-12 and bool(best[35]) == reference.stable
    assert {"3-3-3", "3-3-2", "3-3-1", "3-2-2", "3-2-1", "2-2-2"} <= cases


def test_folder_legs_match_the_robot(stance_folder):
    """Real robots' legs (Go1, ANYmal C's rotated joint frames) and general 3R legs (Pieper's
    reduction, shipped as parloco_leg_general_3r.c with the leg models folded in)."""
    robot, driver, folder = stance_folder
    _check_legs(robot, driver, np.random.default_rng(20))
    general = any(leg.structure != "R⊥R∥R" for leg in robot.legs)
    assert (folder / "parloco_leg_general_3r.c").exists() == general


def test_folder_least_squares_and_jacobians_match_the_robot(stance_folder):
    robot, driver, _ = stance_folder
    rng = np.random.default_rng(22)
    calls, lines = [], []
    for k in range(3, robot.n_legs + 1):
        for _ in range(4):
            joints, pose = _random_state(robot, rng)
            stance = tuple(int(i) for i in rng.permutation(robot.n_legs)[:k])
            world = robot.feet_from_joints(joints, pose)[list(stance)] + rng.normal(0.0, 1e-3, (k, 3))
            calls.append(("ls", stance, joints, world))
            lines.append(f"ls {k} {' '.join(map(str, stance))} {_numbers(joints)} {_numbers(world)}")
    for stance in _stances(robot):
        for _ in range(4):
            joints, _pose = _random_state(robot, rng)
            calls.append(("jac", stance, joints, None))
            lines.append(f"jac {stance[0]} {stance[1]} {stance[2]} {_numbers(joints)}")
    for (kind, stance, joints, world), row in zip(calls, _run(driver, lines)):
        assert row[0] == Status.OK and row[1] == 1
        if kind == "ls":
            fit = robot.least_squares_pose(joints, stance, world)
            assert np.max(np.abs(row[2:18] - fit.pose.ravel())) <= 1e-12
            assert np.max(np.abs(row[18:] - fit.leg_residuals)) <= 1e-12
        else:
            J_x, J_q = robot.jacobians(joints, stance)
            assert np.max(np.abs(row[2:56] - J_x.ravel())) <= 1e-12
            assert np.max(np.abs(row[56:65] - J_q)) <= 1e-12


def test_folder_instantaneous_kinematics_match_the_robot(stance_folder):
    """parloco_NAME_joint_rates / _body_twist / _conditioning / _joint_screws (and their batch
    forms) against Robot.joint_rates / .body_twist / .conditioning / .joint_screws."""
    robot, driver, _ = stance_folder
    rng = np.random.default_rng(24)
    calls, lines = [], []
    for stance in _stances(robot):
        for _ in range(3):
            joints, pose = _random_state(robot, rng)
            twist, rates = rng.normal(size=6), rng.normal(size=9)
            calls.append((stance, joints, twist, pose, rates))
            lines.append(f"rates {stance[0]} {stance[1]} {stance[2]} {_numbers(joints)} {_numbers(twist)} "
                         f"{_numbers(pose)} {_numbers(rates)}")
    everything = np.ones((robot.n_legs, 3), dtype=bool)
    checked = 0
    for (stance, joints, twist, pose, rates), row in zip(calls, _run(driver, lines)):
        assert row[5] == 1  # the batch forms give the single calls' numbers
        legs = list(stance)
        try:
            expected, foot = robot.joint_rates(joints, stance, twist, passive=True)
        except SingularJacobianError:
            assert row[0] == Status.SINGULAR
            continue
        checked += 1
        assert row[0] == row[1] == row[4] == Status.OK
        np.testing.assert_allclose(row[6:15], expected[legs].ravel(), rtol=1e-12, atol=1e-12)
        np.testing.assert_allclose(row[15:24], foot[legs].ravel(), rtol=1e-12, atol=1e-12)
        world, world_foot = robot.joint_rates(joints, stance, twist, pose=pose, passive=True)
        np.testing.assert_allclose(row[24:33], world[legs].ravel(), rtol=1e-12, atol=1e-12)
        np.testing.assert_allclose(row[33:42], world_foot[legs].ravel(), rtol=1e-12, atol=1e-12)
        spread = np.zeros((robot.n_legs, 3))
        spread[legs] = rates.reshape(3, 3)
        try:
            found, residual = robot.body_twist(joints, stance, spread, everything)
            assert row[2] == Status.OK
            np.testing.assert_allclose(row[42:48], found, rtol=1e-10, atol=1e-10)
            assert row[48] == pytest.approx(residual, rel=1e-10, abs=1e-12)
        except SingularJacobianError:
            assert row[2] == Status.SINGULAR
        report = robot.conditioning(joints, stance, everything)
        assert row[3] == report.status
        np.testing.assert_allclose(row[49:53], [report.sigma_min, report.sigma_max, report.inverse_condition,
                                                report.jq_min], rtol=1e-10, atol=1e-14)
        np.testing.assert_allclose(row[53:161], robot.joint_screws(joints, stance).ravel(), rtol=0, atol=1e-12)
    assert checked >= len(calls) // 2


def test_folder_stance_refuses_bad_input(stance_folder):
    robot, driver, _ = stance_folder
    n = robot.n_legs
    joints, pose = _random_state(robot, np.random.default_rng(23))
    world = robot.feet_from_joints(joints, pose)
    all_sensed = np.ones((n, 3), dtype=bool)
    one_unsensed = all_sensed.copy()
    one_unsensed[2, 0] = False
    nan_joints = joints.copy()
    nan_joints[1, 1] = np.nan
    no_joint = all_sensed.copy()
    no_joint[0] = False
    bad = [
        _fd_line(robot, (0, 0, 1), joints, all_sensed, "none", None),       # a repeated leg
        _fd_line(robot, (0, 1, n), joints, all_sensed, "none", None),       # no such leg
        _fd_line(robot, (0, 1, -1), joints, all_sensed, "none", None),
        _fd_line(robot, (0, 1, 2), nan_joints, all_sensed, "none", None),   # a NaN reading
        _fd_line(robot, (0, 1, 2), joints, no_joint, "world", world[:3]),   # a leg with no sensed joint
        _fd_line(robot, (0, 1, 2), joints, one_unsensed, "none", None),     # neither feet nor distances
        _fd_line(robot, (0, 1, 2), joints, one_unsensed, "distances", [1.0, 1.0, 3.0]),  # not a triangle
        _fd_line(robot, (0, 1, 2), joints, one_unsensed, "world", np.zeros(9)),  # coincident feet
    ]
    for row in _run(driver, bad):
        status, total, n_poses, consistent, closest, same, solutions = _parse_fd(row)
        assert status == Status.BAD_INPUT and same == 1
        assert (len(solutions), total, n_poses, consistent, closest) == (0, 0, 0, 0, np.inf)
    # a NaN in an unsensed reading is never read
    row = _run(driver, [_fd_line(robot, (0, 1, 2), np.where(one_unsensed, joints, np.nan), one_unsensed,
                                 "world", world[:3])])[0]
    assert row[0] != Status.BAD_INPUT and row[1] >= 1
    least = [f"ls 2 0 1 {_numbers(joints)} {_numbers(world[:2])}",
             f"ls 3 0 1 1 {_numbers(joints)} {_numbers(world[:3])}",
             f"ls 3 0 1 {n} {_numbers(joints)} {_numbers(world[:3])}",
             f"ls 3 0 1 2 {_numbers(nan_joints)} {_numbers(world[:3])}",
             f"ls 3 0 1 2 {_numbers(joints)} {_numbers(np.full(9, np.inf))}"]
    for row in _run(driver, least):
        assert row[0] == Status.BAD_INPUT and np.all(np.isnan(row[2:18]))
    collinear = np.array([[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [2.0, 0.0, 0.0]])
    row = _run(driver, [f"ls 3 0 1 2 {_numbers(joints)} {_numbers(collinear)}"])[0]
    assert row[0] == Status.SINGULAR and np.all(np.isnan(row[2:18]))
    for line in (f"jac 0 0 1 {_numbers(joints)}", f"jac 0 1 {n} {_numbers(joints)}",
                 f"jac 0 1 2 {_numbers(nan_joints)}"):
        row = _run(driver, [line])[0]
        assert row[0] == Status.BAD_INPUT and row[1] == 1 and np.all(np.isnan(row[2:]))


def test_folder_with_stance_is_warning_free_under_the_lint_flags(go1_like_folder, tmp_path):
    """The Go1-like folder's own sources, stance included, at -O0, -O2 and -O3 (where gcc's
    flow-dependent warnings differ) with make lint's flags (gcc, clang); parloco_common and
    parloco_roots are generated/'s, which make lint covers at every -O."""
    _, folder, _ = go1_like_folder
    assert (folder / "parloco_go1_like_stance.c").exists() and (folder / "parloco_roots.c").exists()
    flags = "-std=c99 -Wall -Wextra -Werror -pedantic -Wshadow -Wdouble-promotion -Wconversion".split()
    for cc in filter(None, {shutil.which("gcc"), shutil.which("clang")}):
        for opt in ("-O0", "-O2", "-O3"):
            for source in sorted(folder.glob("parloco_go1_like*.c")):
                subprocess.run([cc, *flags, opt, "-c", str(source), "-o", str(tmp_path / "x.o")], check=True)


def test_every_stance_folder_is_warning_free_at_O1_too(stance_folder, tmp_path):
    """Each stance robot's own sources (Go1, ANYmal C, the general-3R robot: every leg class)
    with make lint's flags at -O1 too, where gcc's -Wmaybe-uninitialized sees other paths than at
    -O2 (the fixture's build): every folder's tracker once failed there through the per-leg
    switch's default case."""
    robot, _, folder = stance_folder
    flags = "-std=c99 -Wall -Wextra -Werror -pedantic -Wshadow -Wdouble-promotion -Wconversion".split()
    sources = sorted(folder.glob("parloco_*.c"))
    assert any(p.name.endswith("_tracker.c") for p in sources)
    for source in sources:
        subprocess.run([CC, *flags, "-O1", "-c", str(source), "-o", str(tmp_path / "x.o")], check=True)


def test_folder_tracker_matches_the_robot_tracker(stance_folder):
    """parloco_NAME_tracker (folded legs, the folder's complete solves) against Robot.tracker
    (generated/parloco_tracker.c, runtime leg models) standing on four feet (a robot of three
    or six legs on three) with a dropped reading and a bias fault: the same statuses, exclusions and
    estimates (to rounding), and the fault isolated."""
    robot, driver, _ = stance_folder
    rng = np.random.default_rng(31)
    stance = _stances(robot)[0] if robot.n_legs in (3, 6) else (0, 1, 2, 3)
    joints, pose = _random_state(robot, rng)
    world = robot.feet_from_joints(joints, pose)
    cycles = 60
    readings = np.repeat(joints[None], cycles, axis=0)  # standing still
    ok = np.ones_like(readings, dtype=bool)
    ok[10:20, stance[0], 1] = False                      # a dropped reading
    readings[30:, stance[1], 2] += 0.05                  # a bias step
    flags = np.zeros(robot.n_legs, dtype=int)
    flags[list(stance)] = 1
    feet = np.zeros((robot.n_legs, 3))
    feet[list(stance)] = world[list(stance)]
    line = f"track {cycles} " + " ".join(str(v) for v in flags) + " " + _numbers(feet) + " " + " ".join(
        _numbers(readings[t]) + " " + " ".join(str(int(v)) for v in ok[t].ravel()) for t in range(cycles))
    rows = _run(driver, [line])
    tracker = robot.tracker(stance, feet=world[list(stance)])
    n = robot.n_legs
    for t, row in enumerate(rows):
        estimate = tracker.step(readings[t], ok[t])
        assert int(row[0]) == int(estimate.status), t
        np.testing.assert_allclose(row[4:20].reshape(4, 4), estimate.pose, atol=1e-9)
        np.testing.assert_allclose(row[20:20 + 3 * n].reshape(n, 3), estimate.joints, atol=1e-8)
        np.testing.assert_array_equal(row[20 + 3 * n:].reshape(n, 3).astype(bool), estimate.excluded)
    assert estimate.excluded[stance[1], 2] and estimate.fault.status == "sensor"


FUZZ_RUNS = 20000


def test_folder_survives_the_fuzzer(stance_folder, tmp_path):
    """tests/fuzz/folder/fuzz_folder.c on the folder's sources under ASan/UBSan: every leg,
    body, stance and tracker entry point with adversarial and realistic inputs (documented
    statuses, NaN on failure, verified outputs on success, batches equal to single calls),
    FUZZ_RUNS seeded inputs (reproducible: `fuzz_folder N SEED`)."""
    robot, _, folder = stance_folder
    name = folder.name
    binary = tmp_path / "fuzz_folder"
    sanitize = "-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all".split()
    subprocess.run([CC, "-std=c99", "-Wall", "-Wextra", "-Werror", "-pedantic", "-g", "-O1", *sanitize,
                    "-DPARLOCO_FUZZ_STANDALONE", "-DPARLOCO_WIDE_LANES=1",  # the leg IK batch in lane blocks
                    f"-DROBOT={name}", f"-DROBOT_UPPER={name.upper()}",
                    f'-DROBOT_HEADER="parloco_{name}.h"', f'-DROBOT_STANCE_HEADER="parloco_{name}_stance.h"',
                    f'-DROBOT_TRACKER_HEADER="parloco_{name}_tracker.h"', f"-I{folder}",
                    f"-I{ROOT / 'tests' / 'fuzz'}", str(ROOT / "tests/fuzz/folder/fuzz_folder.c"),
                    *sorted(str(p) for p in folder.glob("*.c")), "-lm", "-o", str(binary)], check=True)
    run = subprocess.run([str(binary), str(FUZZ_RUNS), str(robot.n_legs)], capture_output=True, text=True)
    assert run.returncode == 0, run.stderr[-2000:]
    assert f"{FUZZ_RUNS} random inputs, all checks passed" in run.stdout
