"""STriDER inverse displacement: Table 3.3, round trips, batches and bad input."""
import math
import warnings

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

import parloco_gen
from parloco_gen import Status, UnreachableError, strider
from parloco_gen.thesis_examples import (
    TABLE_3_1,
    TABLE_3_2,
    TABLE_3_3_DEG,
    TABLE_3_3_PRECISION_DEG,
)

BRANCHES = [(k, r) for k in ("down", "up") for r in ("normal", "flipped")]


def table_3_1_pose():
    return strider.body_pose(TABLE_3_1["roll"], TABLE_3_1["pitch"], TABLE_3_1["yaw"],
                             TABLE_3_1["position"])


def test_table_3_3_from_tables_3_1_and_3_2():
    joints = strider.inverse_displacement(table_3_1_pose(), TABLE_3_2, knee="down")
    np.testing.assert_allclose(np.degrees(joints), TABLE_3_3_DEG, rtol=0,
                               atol=TABLE_3_3_PRECISION_DEG)


def test_table_3_3_is_the_knee_down_branch_only():
    """The header's "elbow down" is the branch that matches (Sec. 3.1's "knee-up" is wrong)."""
    up = strider.inverse_displacement(table_3_1_pose(), TABLE_3_2, knee="up")
    assert np.max(np.abs(np.degrees(up) - TABLE_3_3_DEG)) > 1.0


def test_body_pose_convention_rz_ry_rx():
    pose = strider.body_pose(0.1, 0.2, 0.3, [1.0, 2.0, 3.0])
    c, s = np.cos, np.sin
    rx = np.array([[1, 0, 0], [0, c(0.1), -s(0.1)], [0, s(0.1), c(0.1)]])
    ry = np.array([[c(0.2), 0, s(0.2)], [0, 1, 0], [-s(0.2), 0, c(0.2)]])
    rz = np.array([[c(0.3), -s(0.3), 0], [s(0.3), c(0.3), 0], [0, 0, 1]])
    np.testing.assert_allclose(pose[:3, :3], rz @ ry @ rx, atol=1e-15)
    np.testing.assert_array_equal(pose[:3, 3], [1.0, 2.0, 3.0])
    np.testing.assert_array_equal(pose[3], [0, 0, 0, 1])


def test_body_pose_batched_matches_scalar():
    roll = np.linspace(-1, 1, 5)
    batch = strider.body_pose(roll, 0.2, -0.4, [0.0, 0.1, 1.0])
    assert batch.shape == (5, 4, 4)
    for k in range(5):
        np.testing.assert_array_equal(batch[k], strider.body_pose(roll[k], 0.2, -0.4, [0, 0.1, 1]))


# ---- Round trips over random feasible poses and geometries (hypothesis) ----

lengths = st.floats(0.0, 0.3)
limbs = st.floats(0.2, 1.5)
angles = st.floats(-math.pi, math.pi)


@st.composite
def geometries(draw):
    return strider.Geometry(
        L0=draw(st.tuples(lengths, lengths, lengths)),
        L1=draw(st.floats(0.0, 0.1)),
        L2=draw(lengths),
        L3=draw(st.tuples(limbs, limbs, limbs)),
        L4=draw(limbs),
        theta1=draw(st.tuples(angles, angles, angles)),
    )


@st.composite
def configurations(draw):
    geometry = draw(geometries())
    pose = strider.body_pose(draw(angles), draw(angles), draw(angles),
                             [draw(st.floats(-2, 2)) for _ in range(3)])
    knee_angle = st.floats(0.05, 3.0) | st.floats(-3.0, -0.05)
    joints = np.array([[draw(angles), draw(angles), draw(knee_angle)] for _ in range(3)])
    return geometry, pose, joints


@given(configurations())
def test_round_trip_all_four_branches(config):
    geometry, pose, joints = config
    feet = strider.feet_from_joints(joints, pose, geometry)
    found = np.zeros(3, dtype=bool)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", parloco_gen.SingularConfigurationWarning)
        for knee, rotator in BRANCHES:
            solved = strider.inverse_displacement(pose, feet, geometry, knee=knee, rotator=rotator)
            np.testing.assert_allclose(strider.feet_from_joints(solved, pose, geometry), feet,
                                       rtol=0, atol=1e-12)
            assert np.all(np.abs(solved) <= math.pi)
            difference = np.abs((solved - joints + math.pi) % (2 * math.pi) - math.pi)
            found |= np.all(difference < 1e-9, axis=1)
    assert found.all(), "the original joints must be one of the four branches of every leg"


@given(configurations())
def test_batch_equals_scalar_calls(config):
    geometry, pose, joints = config
    feet = strider.feet_from_joints(joints, pose, geometry)
    poses = np.stack([pose, pose])
    batch_joints, status = strider.inverse_displacement(poses, feet, geometry, knee="up")
    assert status.shape == (2,) and batch_joints.shape == (2, 3, 3)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", parloco_gen.SingularConfigurationWarning)
        single = strider.inverse_displacement(pose, feet, geometry, knee="up")
    assert set(status.tolist()) <= {Status.OK, Status.SINGULAR}
    np.testing.assert_array_equal(batch_joints[0], single)
    feet_batch, feet_status = strider.feet_from_joints(batch_joints, poses, geometry)
    assert np.all(feet_status == Status.OK)
    np.testing.assert_allclose(feet_batch, np.stack([feet, feet]), rtol=0, atol=1e-12)


def test_per_leg_branches():
    pose, feet = table_3_1_pose(), TABLE_3_2
    mixed = strider.inverse_displacement(pose, feet, knee=("down", "up", "down"),
                                         rotator=("normal", "normal", "flipped"))
    down = strider.inverse_displacement(pose, feet, knee="down")
    up = strider.inverse_displacement(pose, feet, knee="up")
    flipped = strider.inverse_displacement(pose, feet, knee="down", rotator="flipped")
    np.testing.assert_array_equal(mixed[0], down[0])
    np.testing.assert_array_equal(mixed[1], up[1])
    np.testing.assert_array_equal(mixed[2], flipped[2])


def test_leg_frames_end_at_the_feet_and_are_rigid():
    joints = np.radians(TABLE_3_3_DEG)
    frames = strider.leg_frames(joints)
    pose = table_3_1_pose()
    assert frames.shape == (3, 5, 4, 4)
    for leg in range(3):
        foot = pose @ frames[leg, 4] @ [0, 0, 0, 1]
        np.testing.assert_allclose(foot[:3], strider.feet_from_joints(joints, pose)[leg], atol=1e-14)
        for k in range(5):
            rotation = frames[leg, k, :3, :3]
            np.testing.assert_allclose(rotation.T @ rotation, np.eye(3), atol=1e-14)


def test_geometry_per_leg_values_reach_the_c_core():
    geometry = strider.Geometry(L3=(0.5, 0.6, 0.7))
    table = geometry.per_leg()
    assert table.shape == (3, 7)
    np.testing.assert_array_equal(table[:, 3], [0.5, 0.6, 0.7])
    np.testing.assert_allclose(table[:, 6], np.radians([0, 120, 240]))
    joints = np.radians(TABLE_3_3_DEG)
    pose = table_3_1_pose()
    feet = strider.feet_from_joints(joints, pose, geometry)
    assert not np.allclose(feet, strider.feet_from_joints(joints, pose))
    np.testing.assert_allclose(
        strider.feet_from_joints(strider.inverse_displacement(pose, feet, geometry), pose, geometry),
        feet, atol=1e-12)


# ---- Bad input ----

def test_unreachable_foot_names_the_leg():
    feet = np.array(TABLE_3_2)
    feet[1] = [-3.0, 3.0, 0.0]
    with pytest.raises(UnreachableError, match="leg 2") as info:
        strider.inverse_displacement(table_3_1_pose(), feet)
    assert info.value.leg == 2
    assert isinstance(info.value, ValueError)


def test_unreachable_in_batch_is_a_status_not_an_exception():
    feet = np.array([TABLE_3_2, TABLE_3_2])
    feet[1, 2] = [0.0, -5.0, 0.0]
    joints, status = strider.inverse_displacement(table_3_1_pose(), feet)
    assert status.tolist() == [Status.OK, Status.UNREACHABLE]
    assert np.all(np.isfinite(joints[0])) and np.all(np.isnan(joints[1, 2]))


@pytest.mark.parametrize("bad", [np.nan, np.inf, -np.inf])
def test_non_finite_inputs(bad):
    feet = np.array(TABLE_3_2)
    feet[0, 1] = bad
    with pytest.raises(ValueError, match="feet"):
        strider.inverse_displacement(table_3_1_pose(), feet)
    pose = table_3_1_pose()
    pose[0, 3] = bad
    with pytest.raises(ValueError, match="pose"):
        strider.inverse_displacement(pose, TABLE_3_2)
    joints = np.zeros((3, 3))
    joints[2, 2] = bad
    with pytest.raises(ValueError, match="joints"):
        strider.feet_from_joints(joints, table_3_1_pose())
    with pytest.raises(ValueError, match="roll"):
        strider.body_pose(bad, 0.0, 0.0, [0, 0, 1])
    _, status = strider.inverse_displacement(np.stack([pose, table_3_1_pose()]), TABLE_3_2)
    assert status.tolist() == [Status.BAD_INPUT, Status.OK]


@pytest.mark.parametrize("shape", [(3,), (4, 3), (2, 3, 4), ()])
def test_wrong_shapes_name_the_argument(shape):
    with pytest.raises(ValueError, match="feet"):
        strider.inverse_displacement(table_3_1_pose(), np.zeros(shape))
    with pytest.raises(ValueError, match="pose"):
        strider.inverse_displacement(np.eye(3) if shape == () else np.zeros(shape), TABLE_3_2)
    with pytest.raises(ValueError, match="joints"):
        strider.feet_from_joints(np.zeros(shape), np.eye(4))


def test_non_rigid_pose_is_rejected():
    pose = table_3_1_pose()
    pose[:3, :3] *= 1.01
    with pytest.raises(ValueError, match="rotation"):
        strider.inverse_displacement(pose, TABLE_3_2)
    reflection = np.diag([1.0, 1.0, -1.0, 1.0])
    with pytest.raises(ValueError, match="rotation"):
        strider.inverse_displacement(reflection, TABLE_3_2)
    _, status = strider.inverse_displacement(np.stack([pose]), TABLE_3_2)
    assert status.tolist() == [Status.BAD_INPUT]


def test_bad_branch_names():
    with pytest.raises(ValueError, match="knee"):
        strider.inverse_displacement(table_3_1_pose(), TABLE_3_2, knee="sideways")
    with pytest.raises(ValueError, match="rotator"):
        strider.inverse_displacement(table_3_1_pose(), TABLE_3_2, rotator=("normal", "flipped"))


@pytest.mark.parametrize("field,value", [("L3", 0.0), ("L4", -1.0), ("L0", -0.1),
                                         ("L2", np.nan), ("L3", (0.5, 0.5)), ("theta1", np.inf)])
def test_degenerate_geometry(field, value):
    with pytest.raises(ValueError, match=field):
        strider.Geometry(**{field: value})


def test_rotator_axis_singularity_warns_and_returns_a_valid_solution():
    """Eq. 5.1: a foot on the rotator axis leaves theta2 arbitrary."""
    joints = np.radians(TABLE_3_3_DEG)
    geometry = strider.Geometry()
    pose = table_3_1_pose()
    # Put leg 1's foot on its rotator axis: thigh and shank folded into a line along z_1.
    joints[0] = [0.3, math.pi / 2, 0.0]
    feet = strider.feet_from_joints(joints, pose, geometry)
    with pytest.warns(parloco_gen.SingularConfigurationWarning, match=r"\[1\]"):
        solved = strider.inverse_displacement(pose, feet, geometry, knee="up")
    np.testing.assert_allclose(strider.feet_from_joints(solved, pose, geometry), feet, atol=1e-12)
    _, status = strider.inverse_displacement(np.stack([pose]), feet, geometry, knee="up")
    assert status.tolist() == [Status.SINGULAR]


def test_full_stretch_far_from_the_origin_is_reachable():
    """The reach slack scales with the coordinates' rounding (a body kilometres away)."""
    geometry = strider.Geometry()
    for knee in (0.0, math.pi):
        joints = np.array([[0.2, 0.4, knee], [0.1, 0.5, -0.7], [-0.1, 0.6, -0.8]])
        for offset in (1.5e3, 3e3, 1e5):
            pose = strider.body_pose(0.1, -0.2, 0.3, [offset, -offset, 1.6])
            feet = strider.feet_from_joints(joints, pose, geometry)
            with warnings.catch_warnings():
                warnings.simplefilter("ignore", parloco_gen.SingularConfigurationWarning)
                solved = strider.inverse_displacement(pose, feet, geometry, knee="up")
            np.testing.assert_allclose(strider.feet_from_joints(solved, pose, geometry), feet,
                                       atol=1e-9 * offset)


def test_lengths_beyond_double_precision_are_rejected():
    for tiny_or_huge in (1e-170, 1e170):
        with pytest.raises(ValueError, match="double precision"):
            strider.Geometry(L3=tiny_or_huge, L4=tiny_or_huge)


def _single_call(model, pose, feet, knee, rotator):
    """The C single-pose entry point: (joints, status), for comparing the lane-blocked batch."""
    from parloco_gen._core import ffi, lib
    joints = np.empty(9)
    pose = np.ascontiguousarray(pose, dtype=float)
    feet = np.ascontiguousarray(feet, dtype=float)
    status = lib.parloco_strider_inverse_displacement(
        model, ffi.cast("double *", pose.ctypes.data), ffi.cast("double *", feet.ctypes.data),
        knee, rotator, ffi.cast("double *", joints.ctypes.data), ffi.NULL)
    return joints.reshape(3, 3), status


@pytest.mark.parametrize("count", [1, 2, 3, 4, 5, 7, 8, 9, 13])
@pytest.mark.parametrize("branch", BRANCHES)
def test_lane_blocked_batch_equals_single_calls_bit_for_bit(count, branch):
    """The batch runs PARLOCO_LANES poses per lane kernel (SIMD) and the single call one pose
    with scalar code: the same operations, so the same bits, the same statuses, in every
    position of a partial block, for good and bad items alike, with strided inputs."""
    from parloco_gen._core import ffi, lib
    rng = np.random.default_rng(count)
    geometry = strider.Geometry()
    joints = rng.uniform(-1, 1, (count, 3, 3))
    joints[..., 2] = -np.abs(joints[..., 2]) - 0.1
    poses = strider.body_pose(rng.uniform(-0.3, 0.3, count), rng.uniform(-0.3, 0.3, count),
                              rng.uniform(-3, 3, count), rng.uniform(-0.5, 0.5, (count, 3)))
    feet, status = strider.feet_from_joints(joints, poses, geometry)
    assert np.all(status == Status.OK)
    kinds = rng.permutation(np.arange(count) % 6)  # every kind once count >= 6, anywhere in a block
    on_axis = np.array(strider.leg_frames(np.zeros((3, 3)))[:, 1, :3, 3])  # rotator origins
    for item, kind in enumerate(kinds):
        if kind == 1:
            feet[item, 1] += 10.0  # leg 2 out of reach
        elif kind == 2:
            poses[item, 0, 0] = 1.5  # not a rigid transform
        elif kind == 3:
            feet[item, 2, 0] = np.nan
        elif kind == 4:  # a foot at a rotator origin: atan2(0, 0), the C library's case
            poses[item] = np.eye(4)
            feet[item, 0] = on_axis[0]
    # every other row of a larger array: strided poses and feet
    strided_poses = np.repeat(poses, 2, axis=0)[::2]
    strided_feet = np.repeat(feet, 2, axis=0)[::2]
    knee, rotator = branch
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", parloco_gen.SingularConfigurationWarning)
        batch, batch_status = strider.inverse_displacement(strided_poses, strided_feet, geometry,
                                                           knee=knee, rotator=rotator)
    model_array = geometry.model()
    model = ffi.cast("double *", model_array.ctypes.data)
    signs = [ffi.new("int[3]", [v] * 3) for v in (
        lib.PARLOCO_STRIDER_KNEE_DOWN if knee == "down" else lib.PARLOCO_STRIDER_KNEE_UP,
        lib.PARLOCO_STRIDER_ROTATOR_NORMAL if rotator == "normal" else lib.PARLOCO_STRIDER_ROTATOR_FLIPPED)]
    for item in range(count):
        single, single_status = _single_call(model, poses[item], feet[item], *signs)
        assert batch_status[item] == single_status, (item, kinds[item])
        assert batch[item].tobytes() == single.tobytes(), (item, kinds[item])


def test_batch_status_never_hides_nan_joints():
    """A singular leg and an unreachable leg in one pose: the status is UNREACHABLE (the NaN
    joints), not the first non-OK leg's SINGULAR; the single call raises for the leg."""
    joints = np.array([[0.2, 0.6, -0.9], [0.1, 0.5, -1.0], [-0.1, 0.7, -1.2]])
    rotator_axis_feet = strider.feet_from_joints(joints, np.eye(4))
    # leg 1 exactly on its rotator axis (singular), leg 2 out of reach
    axis_point = np.array(strider.leg_frames(np.zeros((3, 3)))[0, 1])  # rotator frame of leg 1
    rotator_axis_feet[0] = axis_point[:3, 3] + 0.9 * axis_point[:3, 2]
    rotator_axis_feet[1] += 10.0
    for count in (1, 5):
        values, status = strider.inverse_displacement(np.repeat(np.eye(4)[None], count, axis=0),
                                                      np.repeat(rotator_axis_feet[None], count, axis=0))
        assert np.all(status == Status.UNREACHABLE)
        assert np.all(np.isnan(values[:, 1])) and np.all(np.isfinite(values[:, 0]))
    with pytest.raises(UnreachableError) as info:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", parloco_gen.SingularConfigurationWarning)
            strider.inverse_displacement(np.eye(4), rotator_axis_feet)
    assert info.value.leg == 2
