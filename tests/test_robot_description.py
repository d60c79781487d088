"""Robot descriptions (issue 12, part 1): legs read from URDF and TOML, checked against Pinocchio.

The oracle is independent of parloco_gen: Pinocchio parses the same URDF with urdfdom (not
yourdfpy) and computes forward kinematics its own way. Robots: the quadrupeds of
example-robot-data (no one here wrote them), a hexapod (robots/, shipped) and a general-3R
robot written for the tests (tests/robots/), and STriDER from robots/. Pinocchio and example-robot-data are test
extras: without them these tests skip, except under PARLOCO_REQUIRE_ORACLE=1 (CI), where they fail.
"""
from __future__ import annotations

import math
import shutil
from pathlib import Path

import numpy as np
import pytest

from parloco_gen import strider
from parloco_gen.description import (
    DescriptionError,
    LegDescription,
    RobotDescription,
    load_description,
    load_urdf,
)
from robots import erd

ROOT = Path(__file__).resolve().parents[1]
TEST_ROBOTS = Path(__file__).resolve().parent / "robots"
LOCAL_URDFS = {
    "hexapod": ROOT / "robots" / "hexapod.urdf",
    "general3r": TEST_ROBOTS / "general3r.urdf",
    "strider": ROOT / "robots" / "strider.urdf",
}
STRIDER_TOML = ROOT / "robots" / "strider.toml"
TOLERANCE = 1e-12


def _unitree():
    return {f"{p}_foot": (f"{p}_hip_joint", f"{p}_thigh_joint", f"{p}_calf_joint")
            for p in ("FL", "FR", "RL", "RR")}


def _haa_hfe_kfe(feet, suffix=""):
    return {foot: tuple(f"{foot.split('_')[0]}_{j}{suffix}" for j in ("HAA", "HFE", "KFE"))
            for foot in feet}


# The legs each URDF must give by the default rule (rotor, sensor, camera and shell links are
# leaves too, reached through fewer joints): foot -> joints base to foot, in legs order.
EXPECTED_LEGS = {
    "a1": _unitree(), "go1": _unitree(), "go2": _unitree(), "b1": _unitree(),
    "laikago": _unitree(),
    "solo12": _haa_hfe_kfe(["FL_FOOT", "FR_FOOT", "HL_FOOT", "HR_FOOT"]),
    "anymal_b": _haa_hfe_kfe(["LF_FOOT", "LH_FOOT", "RF_FOOT", "RH_FOOT"]),
    "anymal_c": _haa_hfe_kfe(["LF_FOOT", "LH_FOOT", "RF_FOOT", "RH_FOOT"]),
    "hyq": {f"{p}_foot": (f"{p}_haa_joint", f"{p}_hfe_joint", f"{p}_kfe_joint")
            for p in ("lf", "lh", "rf", "rh")},
    "hexapod": {f"foot_{s}": (f"coxa_{s}", f"femur_{s}", f"tibia_{s}")
                for s in ("L1", "L2", "L3", "R1", "R2", "R3")},
    "general3r": {f"leg{k}_tip": (f"leg{k}_j1", f"leg{k}_j2", f"leg{k}_j3") for k in (1, 2, 3)},
    "strider": {f"foot{k}": (f"theta2{k}", f"theta3{k}", f"theta4{k}") for k in (1, 2, 3)},
}
ORACLE_ROBOTS = list(erd.URDFS) + list(LOCAL_URDFS)


def _urdf_path(robot: str) -> Path:
    return LOCAL_URDFS[robot] if robot in LOCAL_URDFS else erd.urdf_path(robot)


@pytest.fixture(scope="module")
def pin():
    return erd.import_oracle("pinocchio")


@pytest.fixture(scope="module", params=ORACLE_ROBOTS)
def oracle_robot(request, pin):
    """(robot name, RobotDescription, Pinocchio model), each URDF loaded once per module."""
    path = _urdf_path(request.param)
    return request.param, load_urdf(path), pin.buildModelFromUrdf(str(path))


def _pin_joint(model, name):
    assert model.existJointName(name), f"Pinocchio has no joint {name!r}"
    return model.getJointId(name)


# ---------------------------------------------------------------------------------------------
# Every robot against Pinocchio
# ---------------------------------------------------------------------------------------------

def test_legs_found_by_the_default_rule(oracle_robot):
    robot, description, _ = oracle_robot
    found = {leg.name: leg.joint_names for leg in description.legs}
    assert found == EXPECTED_LEGS[robot]
    assert [leg.name for leg in description.legs] == sorted(found)  # legs sorted by foot name


def test_joints_run_from_base_to_foot(oracle_robot):
    _, description, model = oracle_robot
    for leg in description.legs:
        ids = [_pin_joint(model, name) for name in leg.joint_names]
        assert model.parents[ids[0]] == 0, f"{leg.name}: first joint not on the base"
        assert [model.parents[ids[1]], model.parents[ids[2]]] == ids[:2], leg.name


def test_foot_positions_match_pinocchio(oracle_robot, pin):
    _, description, model = oracle_robot
    data = model.createData()
    legs = description.legs
    rng = np.random.default_rng(1234)
    joints = rng.uniform(-math.pi, math.pi, size=(40, len(legs), 3))
    ours = np.stack([leg.foot_position(joints[:, k]) for k, leg in enumerate(legs)], axis=1)
    worst = 0.0
    for sample in range(len(joints)):
        pin.framesForwardKinematics(model, data, erd.pin_configuration(pin, model, legs, joints[sample]))
        for k, leg in enumerate(legs):
            theirs = data.oMf[model.getFrameId(leg.name, pin.BODY)].translation
            worst = max(worst, float(np.max(np.abs(ours[sample, k] - theirs))))
            single = leg.foot_position(joints[sample, k])  # the unbatched call agrees too
            worst = max(worst, float(np.max(np.abs(single - theirs))))
    assert worst <= TOLERANCE


def test_screws_and_frames_at_zero_angles_match_pinocchio(oracle_robot, pin):
    _, description, model = oracle_robot
    data = model.createData()
    q = erd.pin_configuration(pin, model, description.legs, np.zeros((len(description.legs), 3)))
    jacobian = pin.computeJointJacobians(model, data, q)  # world frame, (linear; angular)
    pin.updateFramePlacements(model, data)
    for leg in description.legs:
        for i, name in enumerate(leg.joint_names):
            joint_id = _pin_joint(model, name)
            column = jacobian[:, model.joints[joint_id].idx_v]
            np.testing.assert_allclose(leg.screws[i], np.concatenate([column[3:], column[:3]]),
                                       rtol=0, atol=TOLERANCE, err_msg=f"{leg.name} {name}")
            np.testing.assert_allclose(leg.joint_frames[i], data.oMi[joint_id].homogeneous,
                                       rtol=0, atol=TOLERANCE, err_msg=f"{leg.name} {name}")
            np.testing.assert_allclose(leg.points[i], data.oMi[joint_id].translation,
                                       rtol=0, atol=TOLERANCE)
        foot_frame = data.oMf[model.getFrameId(leg.name, pin.BODY)].homogeneous
        np.testing.assert_allclose(leg.foot_frame, foot_frame, rtol=0, atol=TOLERANCE)
        np.testing.assert_allclose(leg.foot, foot_frame[:3, 3], rtol=0, atol=TOLERANCE)
        np.testing.assert_allclose(np.linalg.norm(leg.axes, axis=1), 1.0, rtol=0, atol=1e-15)


def test_limits_match_pinocchio(oracle_robot):
    _, description, model = oracle_robot
    for leg in description.legs:
        continuous = []
        for i, name in enumerate(leg.joint_names):
            joint = model.joints[_pin_joint(model, name)]
            continuous.append(joint.nq == 2)  # Pinocchio's unbounded revolute: (cos, sin)
            assert leg.joint_types[i] == ("continuous" if joint.nq == 2 else "revolute")
            if leg.limits is None:
                continue
            if joint.nq == 2:
                assert tuple(leg.limits[i]) == (-math.inf, math.inf)
            else:
                assert tuple(leg.limits[i]) == (model.lowerPositionLimit[joint.idx_q],
                                                model.upperPositionLimit[joint.idx_q])
        assert (leg.limits is None) == all(continuous), leg.name


# ---------------------------------------------------------------------------------------------
# The test robots are what they claim to be
# ---------------------------------------------------------------------------------------------

def test_hexapod_legs_are_coxa_perpendicular_femur_parallel_tibia_with_tilted_coxa():
    description = load_urdf(LOCAL_URDFS["hexapod"])
    assert len(description.legs) == 6
    azimuths = []
    for leg in description.legs:
        coxa, femur, tibia = leg.axes
        assert abs(coxa @ femur) < TOLERANCE
        assert np.linalg.norm(np.cross(femur, tibia)) < TOLERANCE
        # distinct parallel lines: the knee is off the femur axis
        assert np.linalg.norm(np.cross(leg.points[2] - leg.points[1], femur)) > 0.05
        assert math.degrees(math.acos(abs(coxa[2]))) == pytest.approx(15.0, abs=1e-9)
        azimuths.append(math.atan2(leg.points[0, 1], leg.points[0, 0]) % (2 * math.pi))
    # six hips on the ellipse (0.18 cos phi, 0.12 sin phi), phi = 30, 90, ..., 330 deg
    phi = np.radians(np.arange(30, 360, 60))
    np.testing.assert_allclose(sorted(azimuths),
                               np.arctan2(0.12 * np.sin(phi), 0.18 * np.cos(phi)) % (2 * math.pi),
                               rtol=0, atol=1e-12)


def test_general3r_legs_have_no_parallel_or_intersecting_consecutive_axes():
    description = load_urdf(LOCAL_URDFS["general3r"])
    for leg in description.legs:
        for i in range(2):
            normal = np.cross(leg.axes[i], leg.axes[i + 1])
            assert np.linalg.norm(normal) > 0.3, f"{leg.name}: axes {i}, {i + 1} near parallel"
            distance = abs((leg.points[i + 1] - leg.points[i]) @ normal) / np.linalg.norm(normal)
            assert distance > 5e-3, f"{leg.name}: axes {i}, {i + 1} nearly intersect"


# ---------------------------------------------------------------------------------------------
# Options of load_urdf
# ---------------------------------------------------------------------------------------------

def test_feet_given_set_the_legs_and_their_order():
    description = load_urdf(LOCAL_URDFS["hexapod"], feet=["foot_R1", "foot_L3"], name="two")
    assert [leg.name for leg in description.legs] == ["foot_R1", "foot_L3"]
    assert description.name == "two" and description.base == "body"
    assert load_urdf(LOCAL_URDFS["hexapod"]).name == "hexapod"  # the URDF's name by default


def test_a_base_below_the_root_expresses_the_leg_in_that_link_frame():
    in_body = load_urdf(LOCAL_URDFS["hexapod"], feet=["foot_L1"]).legs[0]
    in_mount = load_urdf(LOCAL_URDFS["hexapod"], feet=["foot_L1"], base="mount_L1").legs[0]
    mount_T_body = in_mount.joint_frames[0] @ np.linalg.inv(in_body.joint_frames[0])
    joints = np.random.default_rng(5).uniform(-2, 2, size=(20, 3))
    expected = in_body.foot_position(joints) @ mount_T_body[:3, :3].T + mount_T_body[:3, 3]
    np.testing.assert_allclose(in_mount.foot_position(joints), expected, rtol=0, atol=TOLERANCE)
    np.testing.assert_allclose(in_mount.joint_frames[0][:3, 3], 0.0, atol=TOLERANCE)


def test_a_path_object_and_a_str_give_the_same_robot():
    assert (load_urdf(LOCAL_URDFS["general3r"]).digest
            == load_urdf(str(LOCAL_URDFS["general3r"])).digest)


# ---------------------------------------------------------------------------------------------
# STriDER: the TOML description, the URDF and the existing strider module agree
# ---------------------------------------------------------------------------------------------

@pytest.fixture(scope="module")
def strider_toml():
    return load_description(STRIDER_TOML)


def test_strider_toml_feet_equal_strider_feet_from_joints(strider_toml):
    assert [leg.name for leg in strider_toml.legs] == ["foot1", "foot2", "foot3"]
    assert strider_toml.name == "strider" and strider_toml.base == "body"
    rng = np.random.default_rng(7)
    joints = rng.uniform(-math.pi, math.pi, size=(200, 3, 3))  # (theta2i, theta3i, theta4i)
    feet, status = strider.feet_from_joints(joints, np.eye(4))
    assert np.all(status == 0)
    ours = np.stack([leg.foot_position(joints[:, i]) for i, leg in enumerate(strider_toml.legs)],
                    axis=1)
    np.testing.assert_allclose(ours, feet, rtol=0, atol=TOLERANCE)


def test_strider_urdf_gives_the_same_model_as_the_toml(strider_toml):
    from_urdf = load_urdf(LOCAL_URDFS["strider"])
    assert (from_urdf.name, from_urdf.base) == (strider_toml.name, strider_toml.base)
    for ours, theirs in zip(strider_toml.legs, from_urdf.legs):
        assert (ours.name, ours.joint_names) == (theirs.name, theirs.joint_names)
        for field in ("axes", "points", "foot", "joint_frames", "foot_frame"):
            np.testing.assert_allclose(getattr(ours, field), getattr(theirs, field), rtol=0,
                                       atol=TOLERANCE, err_msg=f"{ours.name}.{field}")
        assert ours.limits is None and theirs.limits is None  # the thesis gives no limits
        assert ours.joint_types == theirs.joint_types == ("continuous",) * 3
    assert from_urdf.digest == strider_toml.digest


# ---------------------------------------------------------------------------------------------
# The data classes
# ---------------------------------------------------------------------------------------------

def test_digest_is_independent_of_the_path_and_follows_numbers_and_names(tmp_path, strider_toml):
    copy = tmp_path / "copy.toml"
    shutil.copy(STRIDER_TOML, copy)
    assert load_description(copy).digest == strider_toml.digest
    assert len(strider_toml.digest) == 64
    text = STRIDER_TOML.read_text()
    for old, new in (("a = 1.3", "a = 1.3000001"), ('name = "foot3"', 'name = "foot4"'),
                     ('"theta42"', '"knee2"'), ('name = "strider"', 'name = "strider2"')):
        assert old in text
        changed = tmp_path / "changed.toml"
        changed.write_text(text.replace(old, new, 1))
        assert load_description(changed).digest != strider_toml.digest, (old, new)


def test_leg_arrays_are_read_only(strider_toml):
    leg = strider_toml.legs[0]
    for field in ("axes", "points", "foot", "joint_frames", "foot_frame"):
        with pytest.raises(ValueError):
            getattr(leg, field)[0] = 1.0


def test_leg_description_checks_what_it_is_given(strider_toml):
    leg = strider_toml.legs[0]
    fields = dict(name=leg.name, joint_names=leg.joint_names, axes=leg.axes, points=leg.points,
                  foot=leg.foot)
    assert LegDescription(**fields).limits is None
    with pytest.raises(DescriptionError, match="unit vectors"):
        LegDescription(**{**fields, "axes": 2 * leg.axes})
    with pytest.raises(DescriptionError, match="shape"):
        LegDescription(**{**fields, "points": leg.points[:2]})
    with pytest.raises(DescriptionError, match="NaN"):
        LegDescription(**{**fields, "foot": [np.nan, 0, 0]})
    with pytest.raises(DescriptionError, match="also in leg"):
        RobotDescription(name="r", base="b", legs=(leg, LegDescription(**{**fields, "name": "x"})))


def test_foot_position_rejects_bad_joints(strider_toml):
    leg = strider_toml.legs[0]
    assert leg.foot_position(np.zeros((2, 5, 3))).shape == (2, 5, 3)
    for bad, message in (([0.0, 0.0], "shape"), ([0.0, np.nan, 0.0], "NaN"),
                         ([0.0, np.inf, 0.0], "NaN or inf"), ("abc", "numeric")):
        with pytest.raises(ValueError, match=message):
            leg.foot_position(bad)


# ---------------------------------------------------------------------------------------------
# Bad descriptions: one DescriptionError naming the leg and the reason, nothing written
# ---------------------------------------------------------------------------------------------

GOOD_URDF = """<?xml version="1.0" encoding="utf-8"?>
<robot name="tiny">
  <link name="base"/>
  <link name="imu"/>
  <link name="hip"/>
  <link name="thigh"/>
  <link name="shank"/>
  <link name="foot"/>
  <joint name="imu_fixed" type="fixed"><parent link="base"/><child link="imu"/></joint>
  <joint name="hip_joint" type="revolute">
    <parent link="base"/><child link="hip"/>
    <origin xyz="0.2 0.1 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/>
  </joint>
  <joint name="thigh_joint" type="revolute">
    <parent link="hip"/><child link="thigh"/>
    <origin xyz="0 0.08 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2" upper="2" effort="1" velocity="1"/>
  </joint>
  <joint name="knee_joint" type="revolute">
    <parent link="thigh"/><child link="shank"/>
    <origin xyz="0 0 -0.2"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.5" upper="0" effort="1" velocity="1"/>
  </joint>
  <joint name="foot_fixed" type="fixed">
    <parent link="shank"/><child link="foot"/>
    <origin xyz="0 0 -0.21"/>
  </joint>
</robot>
"""
_SENSOR = ('</robot>', '<link name="shank_sensor"/><joint name="sensor_fixed" type="fixed">'
           '<parent link="shank"/><child link="shank_sensor"/><origin xyz="0.01 0 -0.1"/>'
           '</joint></robot>')
_FLOATING_ROOT = ('<link name="base"/>', '<link name="world"/><link name="base"/><joint '
                  'name="root" type="{}"><parent link="world"/><child link="base"/></joint>')
_FOURTH_JOINT = ('<joint name="foot_fixed" type="fixed">', '<joint name="foot_fixed" '
                 'type="revolute"><axis xyz="1 0 0"/><limit lower="-1" upper="1"/>')

# id: (replacements in GOOD_URDF, load_urdf keywords, the leg named, a fragment of the reason)
URDF_ERRORS = {
    "malformed-xml": ([("</robot>", "</robo")], {}, None, "malformed XML"),
    "not-a-urdf": ([(GOOD_URDF[GOOD_URDF.index("<robot"):], '<sdf version="1.6"/>\n')], {},
                   None, "not a URDF"),
    "foot-not-in-file": ([], {"feet": ["toe"]}, "toe", "no link of this name"),
    "base-not-in-file": ([], {"base": "pelvis"}, None, "no link named 'pelvis'"),
    "foot-not-below-base": ([], {"feet": ["foot"], "base": "imu"}, "foot", "not below the base"),
    "foot-is-base": ([], {"feet": ["base"]}, "base", "the foot is the base"),
    "prismatic": ([('name="knee_joint" type="revolute"', 'name="knee_joint" type="prismatic"')],
                  {"feet": ["foot"]}, "foot", "'knee_joint' is prismatic"),
    "floating": ([(_FLOATING_ROOT[0], _FLOATING_ROOT[1].format("floating"))], {}, "foot",
                 "'root' is floating"),
    "planar": ([(_FLOATING_ROOT[0], _FLOATING_ROOT[1].format("planar"))], {}, "foot",
               "'root' is planar"),
    "unknown-type": ([('name="knee_joint" type="revolute"', 'name="knee_joint" type="screw"')],
                     {"feet": ["foot"]}, "foot", "unknown type 'screw'"),
    "two-joints": ([('name="knee_joint" type="revolute"', 'name="knee_joint" type="fixed"')],
                   {"feet": ["foot"]}, "foot", "2 revolute/continuous joints"),
    "four-joints": ([_FOURTH_JOINT], {"feet": ["foot"]}, "foot", "4 revolute/continuous joints"),
    "four-joints-default": ([_FOURTH_JOINT], {}, None,
                            "no leaf link is reached through exactly three"),
    "ambiguous-default-feet": ([_SENSOR], {}, None, "pass feet="),
    "shared-joints": ([_SENSOR], {"feet": ["foot", "shank_sensor"]}, "shank_sensor",
                      "also in leg 'foot'"),
    "foot-twice": ([], {"feet": ["foot", "foot"]}, "foot", "given twice"),
    "feet-a-string": ([], {"feet": "foot"}, None, "sequence of link names"),
    "zero-axis": ([('<axis xyz="1 0 0"/>', '<axis xyz="0 0 0"/>')], {}, "foot",
                  "'hip_joint': zero-length axis"),
    "nan-axis": ([('<axis xyz="1 0 0"/>', '<axis xyz="nan 0 0"/>')], {}, "foot",
                 "axis must be three finite numbers"),
    "inf-axis": ([('<axis xyz="1 0 0"/>', '<axis xyz="1 inf 0"/>')], {}, "foot",
                 "axis must be three finite numbers"),
    "nan-origin-xyz": ([('xyz="0.2 0.1 0"', 'xyz="0.2 nan 0"')], {}, "foot",
                       "'hip_joint': NaN or inf in its origin"),
    "inf-origin-rpy": ([('rpy="0 0 0"', 'rpy="0 inf 0"')], {}, "foot",
                       "'hip_joint': NaN or inf in its origin"),
    "nan-fixed-origin": ([('xyz="0 0 -0.21"', 'xyz="0 0 nan"')], {}, "foot",
                         "'foot_fixed': NaN or inf in its origin"),
    "nan-limit": ([('lower="-1" upper="1"', 'lower="nan" upper="1"')], {}, "foot",
                  "'hip_joint': NaN or inf in its limit"),
    "inf-limit": ([('lower="-2" upper="2"', 'lower="-2" upper="inf"')], {}, "foot",
                  "'thigh_joint': NaN or inf in its limit"),
    "no-limit": ([('<limit lower="-1" upper="1" effort="1" velocity="1"/>', '')], {}, "foot",
                 "'hip_joint' has no <limit>"),
    "lower-above-upper": ([('lower="-2.5" upper="0"', 'lower="0.5" upper="0"')], {}, "foot",
                          "lower limit 0.5 is above the upper limit 0.0"),
    "coincident-axes": ([('<origin xyz="0 0 -0.2"/>', '<origin xyz="0 0.3 0"/>')], {}, "foot",
                        "same line"),
    "foot-on-last-axis": ([('xyz="0 0 -0.21"', 'xyz="0 0.05 0"')], {}, "foot",
                          "foot lies on the axis of its last joint 'knee_joint'"),
    "mimic": ([('<axis xyz="0 1 0"/>\n    <limit lower="-2.5"',
                '<axis xyz="0 1 0"/><mimic joint="thigh_joint"/>\n    <limit lower="-2.5"')],
              {}, "foot", "'knee_joint' mimics 'thigh_joint'"),
    "not-a-tree": ([("</robot>", '<joint name="extra" type="fixed"><parent link="base"/>'
                                 '<child link="shank"/></joint></robot>')], {}, None,
                   "child of two joints"),
    "missing-link": ([("</robot>", '<joint name="extra" type="fixed"><parent link="ghost"/>'
                                   '<child link="imu"/></joint></robot>')], {}, None,
                     "the link 'ghost', which the file does not have"),
    "xyz-not-numbers": ([('xyz="0.2 0.1 0"', 'xyz="0.2 a 0"')], {}, None,
                        "joint 'hip_joint': <origin xyz=\"0.2 a 0\"> is not three numbers"),
    "xyz-two-numbers": ([('xyz="0 0.08 0"', 'xyz="0 0.08"')], {}, None,
                        "joint 'thigh_joint': <origin xyz=\"0 0.08\"> is not three numbers"),
    "limit-not-a-number": ([('upper="2"', 'upper="2 3"')], {}, None,
                           "joint 'thigh_joint': <limit upper=\"2 3\"> is not a number"),
    "joint-without-child": ([('<child link="hip"/>', '')], {}, None,
                            "joint 'hip_joint' has no <child link="),
    "joint-without-name": ([('<joint name="imu_fixed" type="fixed">', '<joint type="fixed">')],
                           {}, None, "a <joint> has no name"),
    "two-roots": ([("</robot>", '<link name="orphan"/></robot>')], {}, None, "2 root links"),
}


def _check_error(error: DescriptionError, path: Path, leg, fragment: str) -> None:
    assert error.leg == leg
    assert fragment in error.reason, error.reason
    message = str(error)
    assert fragment in message and str(path) in message
    if leg is not None:
        assert f"leg {leg!r}" in message


def test_the_good_urdf_loads(tmp_path):
    # The error cases below each break this file in one place.
    path = tmp_path / "tiny.urdf"
    path.write_text(GOOD_URDF)
    description = load_urdf(path)
    assert [leg.name for leg in description.legs] == ["foot"]
    assert description.legs[0].joint_names == ("hip_joint", "thigh_joint", "knee_joint")
    np.testing.assert_array_equal(description.legs[0].limits, [[-1, 1], [-2, 2], [-2.5, 0]])


@pytest.mark.parametrize("case", sorted(URDF_ERRORS))
def test_bad_urdf_gives_one_description_error(case, tmp_path):
    replacements, keywords, leg, fragment = URDF_ERRORS[case]
    text = GOOD_URDF
    for old, new in replacements:
        assert text.count(old) == 1, f"{case}: {old!r} must occur once"
        text = text.replace(old, new)
    path = tmp_path / "robot.urdf"
    path.write_text(text)
    with pytest.raises(DescriptionError) as caught:
        load_urdf(path, **keywords)
    _check_error(caught.value, path, leg, fragment)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["robot.urdf"]  # nothing written


def test_missing_or_unreadable_files(tmp_path):
    for loader in (load_urdf, load_description):
        with pytest.raises(DescriptionError) as caught:
            loader(tmp_path / "nothing.urdf")
        _check_error(caught.value, tmp_path / "nothing.urdf", None, "no such file")
        with pytest.raises(DescriptionError) as caught:
            loader(tmp_path)
        _check_error(caught.value, tmp_path, None, "not a regular file")
    with pytest.raises(DescriptionError, match="str or os.PathLike"):
        load_urdf(12)


def test_a_real_robot_with_a_degenerate_foot_choice():
    # go1's calf link frame lies on the knee axis: as a "foot" the knee could not move it.
    with pytest.raises(DescriptionError) as caught:
        load_urdf(erd.urdf_path("go1"), feet=["FR_foot", "FR_calf"])
    assert caught.value.leg == "FR_calf"
    assert "foot lies on the axis of its last joint 'FR_calf_joint'" in caught.value.reason


GOOD_TOML = """\
[robot]
name = "tiny"
base = "body"
angle_unit = "degrees"

[[legs]]
name = "foot"
placement = [{ rz = 30.0 }, { tx = 0.1 }]
dh = [
    { joint = "hip", offset = 90.0, d = 0.0, a = 0.05, alpha = 90.0, limits = [-45.0, 45.0] },
    { joint = "thigh", d = 0.0, a = 0.3, alpha = 0.0 },
    { joint = "knee", offset = -10.0, d = 0.02, a = 0.3, alpha = 0.0, limits = [-150.0, 0.0] },
]
"""
_KNEE_ROW = '    { joint = "knee", offset = -10.0, d = 0.02, a = 0.3, alpha = 0.0, limits = [-150.0, 0.0] },\n'

TOML_ERRORS = {
    "malformed-toml": ([('name = "tiny"', "name = tiny")], None, "malformed TOML"),
    "missing-key": ([('angle_unit = "degrees"\n', "")], None, "missing key(s) ['angle_unit']"),
    "missing-legs": ([(GOOD_TOML[GOOD_TOML.index("[[legs]]"):], "")], None,
                     "missing key(s) ['legs']"),
    "angle-unit": ([('"degrees"', '"gradians"')], None, "angle_unit must be one of"),
    "unknown-key": ([("d = 0.0, a = 0.3, alpha = 0.0 }", "d = 0.0, a = 0.3, alpah = 0.0 }")],
                    "foot", "unknown key(s) ['alpah']"),
    "nan-dh": ([("d = 0.0, a = 0.3, alpha = 0.0 }", "d = nan, a = 0.3, alpha = 0.0 }")], "foot",
               "dh row 2 d is nan: NaN and inf are not allowed"),
    "inf-placement": ([("tx = 0.1", "tx = inf")], "foot", "placement tx is inf"),
    "nan-offset": ([("offset = -10.0", "offset = nan")], "foot", "dh row 3 offset is nan"),
    "inf-limit": ([("[-150.0, 0.0]", "[-inf, 0.0]")], "foot", "dh row 3 limits is -inf"),
    "string-number": ([("a = 0.05", 'a = "0.05"')], "foot", "dh row 1 a must be a number"),
    "bool-number": ([("d = 0.02", "d = true")], "foot", "dh row 3 d must be a number"),
    "two-joints": ([('{ joint = "thigh", d', "{ theta = 0.0, d")], "foot", "2 joint rows"),
    "four-joints": ([(_KNEE_ROW, _KNEE_ROW + '    { joint = "ankle", d = 0.0, a = 0.1, '
                                             'alpha = 90.0 },\n')], "foot", "4 joint rows"),
    "theta-and-joint": ([('{ joint = "thigh",', '{ joint = "thigh", theta = 0.0,')], "foot",
                        "either theta (fixed) or joint"),
    "coincident-axes": ([("d = 0.0, a = 0.3, alpha = 0.0 }", "d = 0.0, a = 0.0, alpha = 0.0 }")],
                        "foot", "joints 'thigh' and 'knee' turn about the same line"),
    "foot-on-last-axis": ([("d = 0.02, a = 0.3", "d = 0.02, a = 0.0")], "foot",
                          "foot lies on the axis of its last joint 'knee'"),
    "lower-above-upper": ([("[-45.0, 45.0]", "[45.0, -45.0]")], "foot",
                          "joint 'hip': lower limit"),
    "placement-step": ([("{ rz = 30.0 }", "{ rz = 30.0, tx = 0.1 }")], "foot",
                       "each step is a one-key table"),
    "placement-key": ([("{ rz = 30.0 }", "{ rw = 30.0 }")], "foot", "unknown key(s) ['rw']"),
}


def test_the_good_toml_loads(tmp_path):
    path = tmp_path / "tiny.toml"
    path.write_text(GOOD_TOML)
    leg = load_description(path).legs[0]
    assert leg.joint_names == ("hip", "thigh", "knee")
    assert leg.joint_types == ("revolute", "continuous", "revolute")
    np.testing.assert_allclose(leg.limits, np.radians([[-45, 45], [-np.inf, np.inf], [-150, 0]]))
    # Placement Rz(30 deg) Tx(0.1): the hip axis is z of that frame, through its origin.
    np.testing.assert_allclose(leg.points[0], [0.1 * math.cos(math.pi / 6),
                                               0.1 * math.sin(math.pi / 6), 0.0], atol=1e-15)
    np.testing.assert_allclose(leg.axes[0], [0, 0, 1], atol=1e-15)


@pytest.mark.parametrize("case", sorted(TOML_ERRORS))
def test_bad_toml_gives_one_description_error(case, tmp_path):
    replacements, leg, fragment = TOML_ERRORS[case]
    text = GOOD_TOML
    for old, new in replacements:
        assert text.count(old) == 1, f"{case}: {old!r} must occur once"
        text = text.replace(old, new)
    path = tmp_path / "robot.toml"
    path.write_text(text)
    with pytest.raises(DescriptionError) as caught:
        load_description(path)
    _check_error(caught.value, path, leg, fragment)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["robot.toml"]  # nothing written


def test_toml_that_is_not_utf8(tmp_path):
    path = tmp_path / "robot.toml"
    path.write_bytes(b"\xff\xfe[robot]")
    with pytest.raises(DescriptionError) as caught:
        load_description(path)
    _check_error(caught.value, path, None, "not UTF-8")


def test_a_missing_oracle_fails_under_parloco_require_oracle(monkeypatch):
    monkeypatch.setenv("PARLOCO_REQUIRE_ORACLE", "1")
    with pytest.raises(pytest.fail.Exception, match="may not be skipped"):
        erd.import_oracle("no_such_oracle_module")
    monkeypatch.setenv("PARLOCO_REQUIRE_ORACLE", "0")
    with pytest.raises(pytest.skip.Exception):
        erd.import_oracle("no_such_oracle_module")


def test_the_toml_example_of_docs_robots_md_loads(tmp_path, strider_toml):
    import re

    (block,) = re.findall(r"```toml\n(.*?)```", (ROOT / "docs" / "robots.md").read_text(), re.S)
    path = tmp_path / "example.toml"
    path.write_text(block)
    leg = load_description(path).legs[0]
    np.testing.assert_allclose(leg.limits[1], np.radians([-90.0, 90.0]))
    np.testing.assert_allclose(leg.foot, strider_toml.legs[0].foot, rtol=0, atol=TOLERANCE)


def test_descriptions_load_with_the_derivation_tools_blocked():
    # parloco_gen.description is runtime code: no sympy, jinja2 or derive (as test_packaging).
    import subprocess
    import sys

    script = f"""
import sys
class Block:
    def find_spec(self, name, path=None, target=None):
        if name.split('.')[0] in ('sympy', 'jinja2', 'mpmath', 'derive'):
            raise ImportError('blocked: ' + name)
sys.meta_path.insert(0, Block())
from parloco_gen.description import load_description, load_urdf
a = load_urdf({str(LOCAL_URDFS['strider'])!r})
b = load_description({str(STRIDER_TOML)!r})
assert a.digest == b.digest
print('ok')
"""
    result = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True,
                            cwd=TEST_ROBOTS)
    assert result.returncode == 0, result.stderr
    assert result.stdout.strip() == "ok"
