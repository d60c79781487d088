"""The strider module is a thin layer over the general stance machinery (issue 13, section 4).

strider.jacobians, strider.singularity, strider.joint_rates, strider.body_twist,
strider.conditioning, strider.joint_screws and strider.detect_sensor_faults are compared with the
Robot's own calls on a STriDER Robot read independently from a TOML description (for random
geometries: a file written here from the geometry's numbers; for the prototype:
robots/strider.toml), at random configurations; only the conventions differ (legs 1-3 and
joints 2-4 against 0-based indices, base sides against foot distances). Where the general
kernel leaves a row undefined (the foot on the rotator axis, Eq. 5.1) the strider layer's
thesis rows are checked against screw theory directly. The thesis numbers themselves stay in
test_strider_*.py (Tables 3.3/3.4, Fig. 5.23).
"""
from __future__ import annotations

import math
import re
import sys
from pathlib import Path

import numpy as np
import pytest

from parloco_gen import Status, strider
from parloco_gen import _stance_jacobian
from parloco_gen.robot import Robot

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(Path(__file__).parent))

import strider_constructions as build  # noqa: E402
from strider_description import strider_robot_from_toml  # noqa: E402

STANCE = (0, 1, 2)


def _random_geometry(rng) -> strider.Geometry:
    return strider.Geometry(L0=rng.uniform(0.05, 0.2, 3), L1=rng.uniform(0.0, 0.05, 3),
                            L2=rng.uniform(0.05, 0.15, 3), L3=rng.uniform(0.4, 0.8, 3),
                            L4=rng.uniform(0.9, 1.5, 3), theta1=rng.uniform(-0.2, 0.2, 3),
                            leg_angles=np.radians([0.0, 120.0, 240.0]) + rng.uniform(-0.2, 0.2, 3))


def _toml_robot(geometry: strider.Geometry, path: Path) -> Robot:
    """The STriDER Robot of ``geometry`` through a TOML file in the format of robots/strider.toml,
    read by Robot.from_description: independent of the strider module's builder."""
    return strider_robot_from_toml(geometry.per_leg(), path)


def _random_joints(rng, n=None):
    shape = (3,) if n is None else (n, 3)
    return np.stack([rng.uniform(-1.0, 1.0, shape), rng.uniform(0.2, 1.4, shape),
                     -rng.uniform(0.3, 2.5, shape)], axis=-1)


def _robot_pairs(pairs):
    return [(leg - 1, joint - 2) for leg, joint in pairs]


@pytest.fixture(scope="module")
def prototype() -> Robot:
    return Robot.from_description(ROOT / "robots" / "strider.toml")


def test_one_definition_of_the_shared_names():
    """The strider names of the Ch. 4-5 machinery are the general module's objects."""
    assert strider.SingularJacobianError is _stance_jacobian.SingularJacobianError
    assert strider.ScrewAxis is _stance_jacobian.ScrewAxis
    assert strider.RANK_TOLERANCE == _stance_jacobian.RANK_TOLERANCE
    header = (ROOT / "generated" / "parloco_strider_jacobian.h").read_text()
    match = re.search(r"#define PARLOCO_STRIDER_FOOT_AT_FLEXURE (\S+)", header)
    from parloco_gen._strider_jacobian import FOOT_AT_FLEXURE
    assert match and float(match.group(1)) == FOOT_AT_FLEXURE


def test_the_description_joint_zero_is_the_thesis_joint_zero(prototype, tmp_path):
    """Robot joint angles (DH theta minus the row's offset) are the thesis's (theta2i, theta3i,
    theta4i): the same readings give the same feet, for the prototype and random geometries."""
    rng = np.random.default_rng(3)
    for trial in range(5):
        geometry = strider.Geometry() if trial == 0 else _random_geometry(rng)
        robot = prototype if trial == 0 else _toml_robot(geometry, tmp_path / f"strider{trial}.toml")
        joints = _random_joints(rng)
        np.testing.assert_allclose(robot.feet_from_joints(joints),
                                   strider.feet_from_joints(joints, np.eye(4), geometry), rtol=0, atol=1e-14)


def test_jacobians_are_the_robots(prototype, tmp_path):
    rng = np.random.default_rng(7)
    for trial in range(6):
        geometry = strider.Geometry() if trial == 0 else _random_geometry(rng)
        robot = prototype if trial == 0 else _toml_robot(geometry, tmp_path / f"strider{trial}.toml")
        for _ in range(20):
            joints = _random_joints(rng)
            J_x, J_q = strider.jacobians(joints, geometry)
            R_x, R_q = robot.jacobians(joints, STANCE)
            np.testing.assert_allclose(J_x, R_x, rtol=0, atol=1e-13)
            np.testing.assert_allclose(J_q, R_q, rtol=0, atol=1e-13)
        many = _random_joints(rng, 50)
        J_x, J_q, status = strider.jacobians(many, geometry)
        R_x, R_q, robot_status = robot.jacobians(many, STANCE)
        np.testing.assert_array_equal(status, robot_status)
        np.testing.assert_allclose(J_x, R_x, rtol=0, atol=1e-13)
        np.testing.assert_allclose(J_q, R_q, rtol=0, atol=1e-13)


def test_instantaneous_kinematics_are_the_robots(prototype, tmp_path):
    """joint_rates (with foot rates, body and global frames), body_twist, conditioning and
    joint_screws against the Robot from TOML, single and batched. The conditioning's J_q term
    is relative to L3 + L4 in the strider module and to the leg scale in the Robot's."""
    rng = np.random.default_rng(41)
    for trial in range(5):
        geometry = strider.Geometry() if trial == 0 else _random_geometry(rng)
        robot = prototype if trial == 0 else _toml_robot(geometry, tmp_path / f"strider{trial}.toml")
        table = geometry.per_leg()
        thesis_scale = np.repeat(table[:, 3] + table[:, 4], 3)
        robot_scale = np.repeat([_stance_jacobian.leg_scale(robot, leg) for leg in STANCE], 3)
        for _ in range(10):
            joints = _random_joints(rng)
            twist = rng.normal(size=6)
            pose = strider.body_pose(*rng.uniform(-0.5, 0.5, 3), rng.normal(size=3))
            rates, foot = strider.joint_rates(twist, joints, geometry, passive=True)
            robot_rates, robot_foot = robot.joint_rates(joints, STANCE, twist, passive=True)
            np.testing.assert_allclose(rates, robot_rates, rtol=1e-12, atol=1e-12)
            np.testing.assert_allclose(foot, robot_foot, rtol=1e-12, atol=1e-12)
            world = strider.joint_rates(twist, joints, geometry, frame="global", pose=pose, passive=True)
            robot_world = robot.joint_rates(joints, STANCE, twist, pose=pose, passive=True)
            np.testing.assert_allclose(world[0], robot_world[0], rtol=1e-12, atol=1e-12)
            np.testing.assert_allclose(world[1], robot_world[1], rtol=1e-12, atol=1e-12)
            pairs = [p for p in build.ALL_JOINTS if rng.random() < 0.8]
            if len(pairs) < 6:
                pairs = build.FLEXURE_AND_KNEE
            found, residual = strider.body_twist(rates, pairs, joints, geometry)
            robot_found, robot_residual = robot.body_twist(joints, STANCE, rates, _robot_pairs(pairs))
            np.testing.assert_allclose(found, robot_found, rtol=0, atol=1e-12)
            assert residual == pytest.approx(robot_residual, abs=1e-12)
            ours = strider.conditioning(joints, pairs, geometry)
            theirs = robot.conditioning(joints, STANCE, _robot_pairs(pairs))
            np.testing.assert_allclose([ours.sigma_min, ours.sigma_max, ours.inverse_condition],
                                       [theirs.sigma_min, theirs.sigma_max, theirs.inverse_condition],
                                       rtol=1e-12, atol=1e-14)
            J_q = strider.jacobians(joints, geometry)[1]
            assert ours.jq_min == pytest.approx(np.min(np.abs(J_q) / thesis_scale), rel=1e-12)
            assert theirs.jq_min == pytest.approx(np.min(np.abs(J_q) / robot_scale), rel=1e-12)
            np.testing.assert_allclose(strider.joint_screws(joints, geometry), robot.joint_screws(joints, STANCE),
                                       rtol=0, atol=1e-13)
        many, twists = _random_joints(rng, 20), rng.normal(size=(20, 6))
        rates, status = strider.joint_rates(twists, many, geometry)
        robot_rates, robot_status = robot.joint_rates(many, STANCE, twists)
        np.testing.assert_array_equal(status, robot_status)
        np.testing.assert_allclose(rates, robot_rates, rtol=1e-12, atol=1e-12)
        found, _, status = strider.body_twist(rates, build.ALL_JOINTS, many, geometry)
        robot_found, _, robot_status = robot.body_twist(many, STANCE, rates, np.ones((3, 3), bool))
        np.testing.assert_array_equal(status, robot_status)
        np.testing.assert_allclose(found, robot_found, rtol=0, atol=1e-10)


def test_singularity_reports_are_the_robots(prototype, tmp_path):
    """Random configurations and random actuation (6 to 9 joints), and the Ch. 5 constructions
    (singular, with their varieties): rank, circuits, varieties, fix, free twists agree."""
    rng = np.random.default_rng(19)
    cases = []
    for trial in range(4):
        geometry = strider.Geometry() if trial == 0 else _random_geometry(rng)
        robot = prototype if trial == 0 else _toml_robot(geometry, tmp_path / f"strider{trial}.toml")
        for _ in range(3):
            pairs = [p for p in build.ALL_JOINTS if rng.random() < 0.8]
            if len(pairs) >= 6:
                cases.append((geometry, robot, _random_joints(rng), pairs))
    for construction in (build.straight_knees, build.case_1, build.case_2b, build.case_3c, build.case_5b):
        cases.append((strider.Geometry(), prototype, construction(), build.FLEXURE_AND_KNEE))
    for geometry, robot, joints, pairs in cases:
        ours = strider.singularity(joints, pairs, geometry)
        theirs = robot.singularity(joints, _robot_pairs(pairs), STANCE)
        assert (ours.rank, ours.variety) == (theirs.rank, theirs.variety)
        assert _robot_pairs(ours.active) == list(theirs.active)
        assert [(tuple(_robot_pairs(c)), v) for c, v in ours.circuits] == theirs.circuits
        assert (None if ours.fix is None else _robot_pairs(ours.fix)) == theirs.fix
        np.testing.assert_allclose(ours.singular_values, theirs.singular_values, rtol=0, atol=1e-12)
        assert ours.free_twists.shape == theirs.free_twists.shape
        overlap = ours.free_twists @ theirs.free_twists.T  # orthonormal bases of one space: |.|_F^2 = dim
        assert np.linalg.norm(overlap) ** 2 == pytest.approx(ours.free_twists.shape[0], abs=1e-9)
        assert {leg - 1 for leg, _ in ours.inverse} == {leg for leg, _, _ in theirs.inverse}


def test_the_thesis_rows_where_the_general_line_is_a_pencil(prototype):
    """Eq. 5.1 (the foot on the rotator axis): every line through the foot meets that axis, so
    the general kernel leaves the flexure and knee rows undefined; the strider layer gives the
    thesis's (Eqs. 4.8-4.9). Checked by screw theory, not by the formulas: each row is a unit
    line through the foot, reciprocal to every other joint screw of its leg (the two other
    joints and the spherical foot), its J_q the reciprocal product with its own joint."""
    th4 = -0.8
    th3 = math.atan2(0.5 + 1.3 * math.cos(th4), 1.3 * math.sin(th4))
    joints = np.array([[0.3, th3, th4], [0.1, 0.6, -1.1], [0.2, 0.7, -0.9]])
    R_x, _, status = prototype.jacobians(joints[None], STANCE)
    assert status[0] == Status.SINGULAR and np.all(np.isnan(R_x[0, 1:3]))
    J_x, J_q = strider.jacobians(joints)
    np.testing.assert_allclose(J_x[[0, *range(3, 9)]], R_x[0, [0, *range(3, 9)]], rtol=0, atol=1e-13)
    screws = strider.joint_screws(joints)
    foot = strider.feet_from_joints(joints, np.eye(4))[0]
    for k in (1, 2):
        moment, direction = J_x[k, :3], J_x[k, 3:]
        assert abs(np.linalg.norm(direction) - 1.0) < 1e-15
        np.testing.assert_allclose(np.cross(foot, direction), moment, atol=1e-15)  # through the foot
        products = screws[0] @ J_x[k]
        np.testing.assert_allclose(np.delete(products, k), 0.0, atol=1e-15)
        assert products[k] == pytest.approx(J_q[k], abs=1e-15) and abs(J_q[k]) > 0.1
    assert abs(J_q[0]) < 1e-12  # Eq. 5.1: the rotator's entry vanishes
    _, _, batch_status = strider.jacobians(np.stack([joints, joints]))
    assert list(batch_status) == [Status.OK, Status.OK]
    # the rates, twist and conditioning use those rows too: the flexure and knee rates of leg 1
    # are defined (only the rotator's vanishes), the general Robot leaves them undetermined
    twist = np.array([0.01, -0.02, 0.03, 0.1, 0.05, -0.02])
    rates, status = strider.joint_rates(twist, joints[None])
    assert status[0] == Status.SINGULAR and np.isnan(rates[0, 0, 0]) and np.all(np.isfinite(rates[0, 0, 1:]))
    np.testing.assert_allclose(rates[0, 0, 1:], -(J_x[1:3] @ twist) / J_q[1:3], rtol=1e-12)
    with pytest.raises(strider.SingularJacobianError) as info:
        prototype.joint_rates(joints, STANCE, twist)
    assert info.value.joints == [(0, 0), (0, 1), (0, 2)]
    flexure_and_knee = build.FLEXURE_AND_KNEE
    found, residual = strider.body_twist(np.nan_to_num(rates[0]), flexure_and_knee, joints)
    np.testing.assert_allclose(J_x[[1, 2, 4, 5, 7, 8]] @ found, -(J_q * np.nan_to_num(rates[0]).ravel())[[1, 2, 4, 5, 7, 8]],
                               atol=1e-12)
    report = strider.conditioning(joints, flexure_and_knee)
    sigma = np.linalg.svd(J_x[[1, 2, 4, 5, 7, 8]], compute_uv=False)
    assert report.sigma_min == pytest.approx(sigma[-1], rel=1e-10) and report.status == Status.SINGULAR


def test_fault_detection_is_the_robots(prototype, tmp_path):
    """strider.detect_sensor_faults and Robot.detect_sensor_faults on STriDER's robot (three-leg
    stance, the base sides as foot distances): the same verdict, numbers and Step 2 sets."""
    rng = np.random.default_rng(23)
    verdicts = set()
    for trial in range(12):
        geometry = strider.Geometry() if trial % 3 == 0 else _random_geometry(rng)
        robot = prototype if trial % 3 == 0 else _toml_robot(geometry, tmp_path / f"strider{trial}.toml")
        joints = _random_joints(rng)
        feet = strider.feet_from_joints(joints, np.eye(4), geometry)
        sides = [float(np.linalg.norm(feet[k] - feet[(k + 1) % 3])) for k in range(3)]
        faulty = joints.copy()
        if trial % 4 != 0:
            faulty[rng.integers(3), rng.integers(3)] += 0.03
        if trial % 4 == 3:
            faulty[rng.integers(3), rng.integers(3)] -= 0.04
        ours = strider.detect_sensor_faults(faulty, geometry, base_sides=sides)
        theirs = robot.detect_sensor_faults(faulty, STANCE, foot_distances=sides)
        verdicts.add(ours.status)
        assert ours.status == theirs.status, (ours.evidence, theirs.evidence)
        assert ours.leg == (None if theirs.leg is None else theirs.leg + 1)
        assert ours.joint == (None if theirs.joint is None else theirs.joint + 2)
        np.testing.assert_allclose(ours.side_errors, list(theirs.side_errors.values()), rtol=0, atol=1e-13)
        assert sorted(ours.solution_sets) == [j + 2 for j in sorted(theirs.foot_sets)]
        for joint, feet_k in theirs.foot_sets.items():
            np.testing.assert_allclose(ours.solution_sets[joint + 2], feet_k, rtol=0, atol=1e-12)
        assert ours.common == [(a + 2, b + 2) for a, b in theirs.common]
    assert {"ok", "sensor", "multiple_legs"} <= verdicts, verdicts


def test_a_new_geometry_used_from_many_threads_at_once():
    """The Robot of a geometry is built on first use and kept on the geometry; threads that
    race to build it all get the same numbers (the robot is immutable, either copy is kept)."""
    from concurrent.futures import ThreadPoolExecutor

    rng = np.random.default_rng(31)
    joints = _random_joints(rng)
    geometries = [_random_geometry(rng) for _ in range(8)]
    expected = [strider.jacobians(joints, strider.Geometry(**{n: getattr(g, n) for n in
                                                              ("L0", "L1", "L2", "L3", "L4", "theta1", "leg_angles")}))
                for g in geometries]
    with ThreadPoolExecutor(8) as pool:
        results = list(pool.map(lambda k: strider.jacobians(joints, geometries[k % 8]), range(64)))
    for k, (J_x, J_q) in enumerate(results):
        np.testing.assert_array_equal(J_x, expected[k % 8][0])
        np.testing.assert_array_equal(J_q, expected[k % 8][1])


def _all_masks():
    import itertools

    masks = []
    for bits in itertools.product((False, True), repeat=9):
        mask = np.array(bits).reshape(3, 3)
        if mask.sum() >= 6 and mask.sum(axis=1).min() >= 1:
            masks.append(mask)
    return masks


def _thesis_form_reference(geometry, joints, mask, sides, tolerance=1e-6):
    """parloco_strider_forward_displacement (generated/parloco_strider_fk.c: STriDER's own sphere,
    torus and ring, each point recovered by the leg's inverse displacement): status, total,
    closest, consistent and the solutions' joints (n, 3, 3), pose indices and n_poses."""
    from parloco_gen._arrays import double_ptr
    from parloco_gen._core import ffi, lib

    poses, out_joints, feet, residuals = np.empty(256), np.empty(144), np.empty(144), np.empty(16)
    stable, pose_index = ffi.new("int[16]"), ffi.new("int[16]")
    n, total, n_poses, consistent, closest = (ffi.new("int *"), ffi.new("int *"), ffi.new("int *"),
                                              ffi.new("int *"), ffi.new("double *"))
    status = lib.parloco_strider_forward_displacement(
        geometry._model_ptr, double_ptr(np.ascontiguousarray(joints, dtype=float)),
        ffi.new("int[9]", [int(x) for x in mask.ravel()]), double_ptr(np.asarray(sides, dtype=float)), tolerance,
        double_ptr(poses), double_ptr(out_joints), double_ptr(feet), double_ptr(residuals), stable, n, total, closest,
        pose_index, n_poses, consistent)
    return (status, total[0], closest[0], bool(consistent[0]), out_joints[:9 * n[0]].reshape(-1, 3, 3),
            list(pose_index[0:n[0]]), n_poses[0])


def test_forward_displacement_equals_the_thesis_form_reference():
    """strider.forward_displacement runs the general solver (parloco_stance on STriDER's Robot,
    its R-perp-R-par-R hook for the sphere, torus and ring). Against the thesis-form reference
    C, for every sensing mask at random exact readings of the prototype and random geometries:
    the same status, total (8 for the torus), closest, consistency, assembly modes and solution
    set, and the same solution order but where the least-squares starts of a sphere or ring
    (3-3-1, 3-2-1 with theta2 or theta4 sensed on the one-sensor leg) may converge to the same
    solutions in another order."""
    rng = np.random.default_rng(2024)
    reordered = compared = 0
    for trial in range(4):
        geometry = strider.Geometry() if trial == 0 else _random_geometry(rng)
        joints = _random_joints(rng)
        feet = strider.feet_from_joints(joints, np.eye(4), geometry)
        sides = [float(np.linalg.norm(feet[k] - feet[(k + 1) % 3])) for k in range(3)]
        for mask in _all_masks():
            ours = strider.forward_displacement(joints, mask, geometry, base_sides=sides)
            status, total, closest, consistent, joints_ref, pose_index, n_poses = _thesis_form_reference(
                geometry, joints, mask, sides)
            case = mask.astype(int).tolist()
            assert (int(ours.status), ours.total, ours.consistent) == (status, total, consistent), case
            assert ours.closest == pytest.approx(closest, abs=1e-12), case
            assert len(ours.solutions) == len(joints_ref) and len(ours.poses) == n_poses, case
            mine = np.array([s.joints for s in ours.solutions]).reshape(-1, 3, 3)
            for q in joints_ref:  # the same set (near a tangency both are accurate to about sqrt(eps))
                assert min(np.max(np.abs(q - m)) for m in mine) <= 1e-6, case
            compared += 1
            if len(mine) and np.max(np.abs(mine - joints_ref)) > 1e-6:
                one_sensor = [row for row in mask if row.sum() == 1]
                assert one_sensor and not one_sensor[0][1], (case, "only a sphere or ring start may reorder")
                reordered += 1
            else:
                assert [s.pose_index for s in ours.solutions] == pose_index, case
    assert reordered <= compared // 50, (reordered, compared)
