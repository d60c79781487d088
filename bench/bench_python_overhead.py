"""`make bench`: what the Python layer costs on top of the C it wraps, for every public
function of parloco_gen.strider and parloco_gen.impass, and the Robot API.

For each function: us per call from Python and us per call of its C entry point, timed in a C
loop (bench/c_bench_python_overhead.c, built with the extension's flags) on the same inputs
(written by this script as raw float64 files), and the difference. Batched calls: ns per item
from Python and in the C batch loop (the entry point the Python call makes, over the same
items into outputs allocated once; the Python call makes fresh outputs every time, as a user's
does: bench/bench_strider_fk.py's batch line times it the same way, against its single-reading
C loop), and their ratio. Targets (issue 15, item 2): a single call
at most its C call + 3 us, a batched call at most 1.5x its C loop per item. Functions with no C
entry point of their own (pure Python/numpy, or composed of several C calls in Python) are
listed with their Python time only. The shared host's speed swings 1.5-2x between minutes, so
every row is timed in ROUNDS rounds, each round going once through all rows (Python, then its C
loop), and each row keeps its best Python and its best C time; every round starts with a fixed
reference loop (pure Python) whose time is printed, so a reader sees how fast the host was in
each round. Results whose fields are decoded when first read also get rows timing the call
with every field read ("+ read all", and the fields a controller reads), in a table of their
own: the read's cost (call + read minus the call, both from Python) beside its floor, the
cheapest numpy construction of as many arrays and records from one buffer, timed in the same
rounds (see floor_case), and their ratio; the C + 3 us target is the call's (a read of n
fields makes n objects). Nothing is asserted (speed is not a unit test). Batches: BATCH items (see there). Arguments: only the rows whose name
contains one of them (e.g. ``bench/bench_python_overhead.py impass.phi``).
"""
from __future__ import annotations

import dataclasses
import math
import operator
import os
import subprocess
import sys
import tempfile
import timeit
import warnings
from dataclasses import dataclass
from pathlib import Path
from typing import Callable, Optional

import numpy as np

ROOT = Path(__file__).resolve().parents[1]

from parloco_gen import Robot, SingularConfigurationWarning, impass, strider  # noqa: E402
from parloco_gen import _build_ffi  # noqa: E402  (the extension's compile flags)
from parloco_gen import thesis_examples as thesis  # noqa: E402
from parloco_gen._stance_jacobian import jacobian_model as jacobian_model_of  # noqa: E402
from parloco_gen._stance_fk import StanceResult  # noqa: E402
from parloco_gen._tracker import TrackerEstimate  # noqa: E402

SINGLE_BUDGET_US = 3.0  # Python may add at most this to a single C call
BATCH_RATIO = 1.5  # a batched call may cost at most this times its C loop per item
# Items of a batched call (the forward displacement: FK_BATCH). At 10,000 the outputs (at most
# 16 MB) come back from the allocator's free lists; at 100,000 the largest (160 MB for the
# IMPASS IK) are fresh mmap pages on every call, and the kernel zeroing them costs more than
# the Python layer: LARGE_BATCH shows that once (the C loop reuses its outputs).
BATCH = 10_000
LARGE_BATCH = 100_000
FK_BATCH = 2_000  # 16 solution slots of 561 doubles per item: 9 MB of outputs
ROUNDS = 5  # rounds over all rows (each row keeps its best round)

# Why the calls that miss their target still do (issue 15 item 2, step 3): what the Python
# layer does beyond the C call, measured on this 2-core host (load average about 3) with
# timeit loops of the pieces alone. Printed under the tables for the rows that miss.
WHY_MISSES = {
    "impass.inverse_kinematics": "one Solution record per branch (~0.25 us each: object.__new__ of the record "
                                 "~0.13 us with its teardown, its (outputs, k) tuple and slot ~0.09 us; the fields "
                                 "are decoded when first read), the one lookup by the keys and contact, the 7-argument cffi call "
                                 "(~0.3 us over C) and the call's own uncleared cffi block (~0.15 us)",
    "impass.inverse_kinematics(skew)": "as impass.inverse_kinematics, with 8 Solution records (~1.8 us of the "
                                       "~3.2 us, written out per count: the range loop with append took 2.1; the "
                                       "rest: the call with its keyword argument ~0.08 us, the one lookup by the "
                                       "keys and the contact ~0.15-0.2 us, the targets' and constant's checks "
                                       "~0.2 us, the block ~0.2-0.3 us and the 7-argument cffi call ~0.3 us over "
                                       "C; staged timeit of the path). Measured and not taken (timeit, 8 records "
                                       "with teardown): list(map(object.__new__, ...)) then a per-record set "
                                       "2.17-2.75 us; a helper per record 2.64, two records per loop step 2.51; "
                                       "records holding the outputs alone 1.70 us, but a branch must know its "
                                       "index (a list of ids costs 0.55 us, a list of the records makes a "
                                       "reference cycle); a metaclass allocating through type.__call__ 1.79 us "
                                       "(changes Solution's metaclass for 0.2 us); object.__setattr__ for the "
                                       "slot 2.74 against the slot's __set__ 2.11 (loop form); the block returned "
                                       "by value as a struct (cffi allocates it) 0.08 us less than the allocation "
                                       "and pointer (a prototype; not taken for that)",
    "impass.forward_kinematics": "the cffi call and one copy of the 53 outputs; the fields are decoded when read",
    "strider.forward_displacement": "Python's own work is ~1.9 us beyond the bare cffi call of parloco_py_stance_fk "
                                    "(timeit: the keyword call, the reading's, mask's and sides' type checks, their "
                                    "two tobytes() and the kept setup's lookup, the reading's tobytes(), the "
                                    "uncleared cffi block ~0.18 us, the FKResult and its two slots ~0.22 us); the C "
                                    "solve (88k instructions, the same count in both) runs slower between Python's "
                                    "work than in the C loop, which repeats one input (~0.5 us here: callgrind's "
                                    "cache simulation gave it ~210 L1d misses per call from Python against <1 in "
                                    "the loop, and ~150 more mispredicted branches)",
    "Robot.forward_displacement": "as strider.forward_displacement (the robot's kept setup by mask bytes, stance, "
                                  "tolerance and foot distances, the joints' and feet's tobytes(), the StanceResult and its two "
                                  "slots; ~2.0 us beyond the bare cffi call); the C solve (115k instructions) runs "
                                  "~0.5 us slower from Python than in the C loop (~215 L1d misses and ~140 "
                                  "mispredicted branches more per call, callgrind's simulation)",
    "Robot.leg_inverse_kinematics": "~26k instructions of Python/cffi work per call under callgrind; staged timeit "
                                    "of the fast path: the method call, leg lookup and foot checks ~0.25 us, the "
                                    "scratch, foot.tolist() and kept model ~0.3 us, the cffi call ~0.2 us over C, "
                                    "the 12 slot outputs as floats with the reachability test ~0.3 us, one copy "
                                    "of the four rows ~0.3-0.45 us and their four views ~0.45-0.6 us (numpy 2.4: "
                                    "~0.12 us a view; the array's iterator 1.4 us for four, itemgetter the same "
                                    "as indexing), the 4 Branch NamedTuples ~0.75-0.85 us (tuple.__new__ of a "
                                    "tuple subclass; map over zip 1.19 us against 0.74). Measured and not taken: "
                                    "the flags as bytes read through a bool view's tolist() 0.48 against 0.42 us "
                                    "for the eight comparisons, a tuple membership test for reachability 0.21 "
                                    "against 0.17, a kept attribute for the model pointer ~0.04 us less than the "
                                    "dict lookup",
    "Robot.inverse_displacement": "one C call does every leg's IK and the branch choice; the rest is the pose's, "
                                  "feet's and output's cffi pointers (~0.3 us each)",
    "Robot.least_squares_pose": "two inputs' cffi pointers, the per-stance cache lookup, the 7-argument call and "
                                "one copy of the outputs into a StancePose (pose and leg_residuals made from it on "
                                "first read)",
    "Robot.jacobians": "the stance check, the joints' pointer and the 8-argument call, two copies out of the scratch",
    "Robot.joint_torques": "two inputs' pointers, one output array and its pointer",
    "Robot.tracker.step": "one bytearray copy of the C estimate and a TrackerEstimate that decodes its fields "
                          "when read (~1 us); the reading's pointer and the cffi call (~1 us)",
}
# What a read row's cost is beyond its floor (printed under the reading table): measured with
# timeit loops of one field's first read after the call (best of 7).
WHY_READS = {
    "strider.forward_displacement + read all": "the decode of the block (src/parloco_gen/_fk_block.py, ~7.4 us "
                                               "with teardown for Table 3.4's six solutions: three arrays made "
                                               "with their shapes, their 18 row views by itemgetter, 6 NamedTuples "
                                               "by map, the scalars' unpack) against the floor's ~3 us, two "
                                               "__getattr__ fallbacks (~0.7 us each: the slot's AttributeError "
                                               "first), the scalars' group (7 slot sets) and the reader's own "
                                               "tuple(s) per solution",
    "Robot.forward_displacement + read all": "as strider.forward_displacement + read all, and one copy of the "
                                             "distinct poses and of the mask (the result's poses and sensed are "
                                             "arrays of their own)",
    "Robot.tracker.step + read all": "17 fields in 7 decode groups: each first read through __getattr__ after "
                                     "the slot's AttributeError (~0.7 us each); pose and joints ~0.7 us each "
                                     "(one np.ndarray on the bytearray), the masks two arrays and two astype "
                                     "(~2.6 us), the details the C struct's fields through cffi (~2.7 us), the "
                                     "case's lookup by the used-joint bytes",
}


@dataclass
class Case:
    """One row: ``name`` (the C harness's case, "[batch]" for the batched form), the Python
    call, and the C inputs in the layout of the harness's runner (None: no C entry point)."""

    name: str
    python: Callable[[], object]
    c_inputs: Optional[np.ndarray] = None
    items: int = 1
    note: str = ""
    c_case: str = ""  # the harness's case when it differs from ``name``
    read_of: str = ""  # a read row (see read_rows): the row of the call it reads the result of
    floor_of: str = ""  # a read row's floor (see floor_case): that read row's name


def _flat(*parts) -> np.ndarray:
    return np.concatenate([np.asarray(p, dtype=np.float64).ravel() for p in parts])


def _table_3_4_inputs():
    """(pose, feet, sensed) of Table 3.4's 2-2-2 example: Table 3.1's pose on Table 3.2's feet."""
    table_3_1 = thesis.TABLE_3_1
    pose = strider.body_pose(table_3_1["roll"], table_3_1["pitch"], table_3_1["yaw"],
                             table_3_1["position"])
    sensed = np.ones((3, 3), dtype=bool)
    for leg, joint in thesis.TABLE_3_4_UNSENSED:
        sensed[leg, joint] = False
    return pose, np.array(thesis.TABLE_3_2), sensed


def strider_cases(rng) -> list[Case]:
    pose, feet, sensed = _table_3_4_inputs()
    joints = strider.inverse_displacement(pose, feet)
    sides = np.array([np.linalg.norm(feet[i] - feet[(i + 1) % 3]) for i in range(3)])
    unsensed = np.array([joint for _, joint in thesis.TABLE_3_4_UNSENSED], dtype=np.intc)
    active = np.ones((3, 3), dtype=bool)
    twist = np.array([0.01, -0.02, 0.03, 0.1, 0.05, -0.02])
    rates = np.array([[0.1, -0.2, 0.3], [0.05, 0.1, -0.1], [-0.2, 0.15, 0.05]])

    angles = rng.uniform(-0.2, 0.2, (BATCH, 3))
    positions = np.column_stack([rng.uniform(-0.1, 0.1, (BATCH, 2)), rng.uniform(1.4, 1.7, BATCH)])
    poses = strider.body_pose(angles[:, 0], angles[:, 1], angles[:, 2], positions)
    many_joints = np.column_stack([rng.uniform(-0.5, 0.5, (BATCH, 3)), rng.uniform(0.3, 1.2, (BATCH, 3)),
                                   -rng.uniform(0.4, 1.8, (BATCH, 3))]).reshape(BATCH, 3, 3)
    reachable, status = strider.inverse_displacement(poses[:2 * FK_BATCH], feet)
    fk_joints = reachable[status == 0][:FK_BATCH]  # real readings only (no BAD_INPUT items)
    mask9 = sensed.astype(np.float64)
    active9 = active.astype(np.float64)
    sensors = np.where(sensed, joints, 0.0)
    faulty = joints.copy()
    faulty[2, 1] += 0.05  # one bad reading on leg 3 (Sec. 2.4.1)
    return [
        Case("strider.body_pose", lambda: strider.body_pose(0.1, 0.05, 0.0, (0.0, 0.0, 1.6)),
             _flat(0.1, 0.05, 0.0, (0.0, 0.0, 1.6))),
        Case("strider.body_pose[batch]",
             lambda: strider.body_pose(angles[:, 0], angles[:, 1], angles[:, 2], positions),
             _flat(angles, positions), BATCH),
        Case("strider.feet_from_joints", lambda: strider.feet_from_joints(joints, pose),
             _flat(pose, joints)),
        Case("strider.feet_from_joints[batch]", lambda: strider.feet_from_joints(many_joints, pose),
             _flat(pose, many_joints), BATCH),
        Case("strider.inverse_displacement", lambda: strider.inverse_displacement(pose, feet),
             _flat(pose, feet), note="Table 3.3"),
        Case("strider.inverse_displacement[batch]",
             lambda: strider.inverse_displacement(poses, feet), _flat(feet, poses), BATCH),
        Case("strider.leg_frames", lambda: strider.leg_frames(joints), _flat(joints),
             note="3 C calls"),
        Case("strider.forward_displacement",
             lambda: strider.forward_displacement(joints, sensed, base_sides=sides),
             _flat(sensors, mask9, sides), note="Table 3.4"),
        Case("strider.forward_displacement[batch]",
             lambda: strider.forward_displacement(fk_joints, sensed, base_sides=sides),
             _flat(mask9, sides, np.where(sensed, fk_joints, 0.0)), FK_BATCH),
        Case("strider.fk_polynomial",
             lambda: strider.fk_polynomial(joints, unsensed, base_sides=sides),
             _flat(sensors, unsensed, sides)),
        Case("strider.jacobians", lambda: strider.jacobians(joints), _flat(joints)),
        Case("strider.jacobians[batch]", lambda: strider.jacobians(many_joints), _flat(many_joints),
             BATCH),
        Case("strider.conditioning", lambda: strider.conditioning(joints, active),
             _flat(active9, joints)),
        Case("strider.conditioning[batch]", lambda: strider.conditioning(many_joints, active),
             _flat(active9, many_joints), BATCH),
        Case("strider.joint_rates", lambda: strider.joint_rates(twist, joints), _flat(twist, joints)),
        Case("strider.joint_rates[batch]", lambda: strider.joint_rates(twist, many_joints),
             _flat(twist, many_joints), BATCH),
        Case("strider.body_twist", lambda: strider.body_twist(rates, active, joints),
             _flat(active9, rates, joints)),
        Case("strider.body_twist[batch]", lambda: strider.body_twist(rates, active, many_joints),
             _flat(active9, rates, many_joints), BATCH),
        Case("strider.joint_screws", lambda: strider.joint_screws(joints), _flat(joints)),
        Case("strider.active_mask", lambda: strider.active_mask(active)),
        Case("strider.case_name", lambda: strider.case_name(sensed)),
        Case("strider.mobility", lambda: strider.mobility()),
        Case("strider.detect_sensor_faults",
             lambda: strider.detect_sensor_faults(faulty, base_sides=sides),
             note="composed of C calls"),
        Case("strider.singularity", lambda: strider.singularity(joints, active),
             note="SVD and circuits in numpy"),
    ]


def impass_cases(rng) -> list[Case]:
    parallel, skew = impass.CONTACTS["parallel"], impass.CONTACTS["skew"]
    h14_h24 = impass._PAIRS["h14", "h24"]
    fk = impass.forward_kinematics(0.5, 14.0, 10.0)
    fk_skew = impass.forward_kinematics(0.3, 12.0, 8.0, "skew")
    e = fk_skew.contact_distance
    skew_targets = {"h14": float(fk_skew.pose[0, 3]), "h24": float(fk_skew.pose[1, 3])}
    thetas = rng.uniform(-0.8, 0.8, BATCH)
    batch_joints = np.column_stack([thetas, np.full(BATCH, 14.0), np.full(BATCH, 10.0)])
    h14 = fk.pose[0, 3] + rng.uniform(-0.5, 0.5, BATCH)
    h24 = fk.pose[1, 3] + rng.uniform(-0.5, 0.5, BATCH)
    h14_large = fk.pose[0, 3] + rng.uniform(-0.5, 0.5, LARGE_BATCH)
    h24_large = fk.pose[1, 3] + rng.uniform(-0.5, 0.5, LARGE_BATCH)
    virtual = fk.virtual_joints
    many_virtual = virtual + rng.uniform(-0.1, 0.1, (BATCH, 3))
    phis = rng.uniform(-1.0, 1.0, BATCH)
    lengths = np.column_stack(impass.lengths_from_phi(phis, 12.0))
    case = impass.contact_case("2-2: parallel & equal")
    points, directions = case.contact_points, case.spoke_directions
    report = case.mobility()
    motion = report.twist_array[0]  # the one continuous motion (rolling about the contacts)
    return [
        Case("impass.forward_kinematics", lambda: impass.forward_kinematics(0.5, 14.0, 10.0),
             _flat(parallel, (0.5, 14.0, 10.0)), note="Eq. 9.12"),
        Case("impass.forward_kinematics[batch]",
             lambda: impass.forward_kinematics(thetas, 14.0, 10.0),
             _flat(parallel, batch_joints), BATCH),
        Case("impass.inverse_kinematics",
             lambda: impass.inverse_kinematics({"h14": 5.336, "h24": 4.438}, contact="parallel",
                                               spoke_difference=4.0),
             _flat(parallel, 4.0, h14_h24, (5.336, 4.438)), note="parallel, 4 branches"),
        Case("impass.inverse_kinematics(skew)",
             lambda: impass.inverse_kinematics(skew_targets, "skew", contact_distance=e),
             _flat(skew, e, h14_h24, (skew_targets["h14"], skew_targets["h24"])),
             note="skew, h14,h24", c_case="impass.inverse_kinematics"),
        Case("impass.inverse_kinematics[batch]",
             lambda: impass.inverse_kinematics({"h14": h14, "h24": h24}, spoke_difference=4.0),
             _flat(parallel, 4.0, h14_h24, np.column_stack([h14, h24])), BATCH),
        Case("impass.inverse_kinematics[large batch]",
             lambda: impass.inverse_kinematics({"h14": h14_large, "h24": h24_large},
                                               spoke_difference=4.0),
             _flat(parallel, 4.0, h14_h24, np.column_stack([h14_large, h24_large])), LARGE_BATCH,
             c_case="impass.inverse_kinematics[batch]", note="fresh output pages"),
        Case("impass.virtual_serial_pose",
             lambda: impass.virtual_serial_pose(virtual, spoke_difference=4.0),
             _flat(parallel, 4.0, virtual)),
        Case("impass.virtual_serial_pose[batch]",
             lambda: impass.virtual_serial_pose(many_virtual, spoke_difference=4.0),
             _flat(parallel, 4.0, many_virtual), BATCH),
        Case("impass.actual_joints", lambda: impass.actual_joints(virtual, spoke_difference=4.0),
             _flat(parallel, 4.0, virtual)),
        Case("impass.joints_from_pose", lambda: impass.joints_from_pose(fk.pose, spoke_difference=4.0),
             _flat(parallel, 4.0, fk.pose)),
        Case("impass.two_spoke_constraint", lambda: impass.two_spoke_constraint(11.0, 13.0, 12.0),
             _flat(11.0, 13.0, 12.0)),
        Case("impass.lengths_from_phi", lambda: impass.lengths_from_phi(0.3, 12.0), _flat(12.0, 0.3)),
        Case("impass.lengths_from_phi[batch]", lambda: impass.lengths_from_phi(phis, 12.0),
             _flat(12.0, phis), BATCH),
        Case("impass.phi_from_lengths",
             lambda: impass.phi_from_lengths(lengths[0, 0], lengths[0, 1], 12.0),
             _flat(12.0, lengths[0])),
        Case("impass.phi_from_lengths[batch]",
             lambda: impass.phi_from_lengths(lengths[:, 0], lengths[:, 1], 12.0),
             _flat(12.0, lengths), BATCH),
        Case("impass.phi_rate",
             lambda: impass.phi_rate(lengths[0, 0], lengths[0, 1], 0.1, -0.2, 12.0),
             _flat(lengths[0], 0.1, -0.2, 12.0)),
        Case("impass.phi_range", lambda: impass.phi_range(12.0, 8.0, 13.0), _flat(12.0, 8.0, 13.0)),
        Case("impass.phi_range_bounds", lambda: impass.phi_range_bounds(12.0, 13.0),
             _flat(12.0, 13.0)),
        Case("impass.axle_circle", lambda: impass.axle_circle(12.0, 0.3), _flat(12.0, 0.3)),
        Case("impass.skew_constraint", lambda: impass.skew_constraint(12.0, 8.0, 20.0),
             _flat(12.0, 8.0, 20.0, 16.0)),
        Case("impass.skew_chord", lambda: impass.skew_chord(20.0), _flat(20.0, 16.0)),
        Case("impass.turning_step", lambda: impass.turning_step(12.0, 1.5), _flat(12.0, 1.5, 16.0)),
        Case("impass.turning_step(j)", lambda: impass.turning_step(12.0, 1.5, 1.2),
             _flat(12.0, 1.5, 1.2, 16.0), c_case="impass.turning_step_general"),
        Case("impass.turning_ratio", lambda: impass.turning_ratio(12.0, 0.3), _flat(12.0, 0.3, 16.0)),
        Case("impass.spoke_direction", lambda: impass.spoke_direction(2, 0.3)),
        Case("impass.reciprocal_product",
             lambda: impass.reciprocal_product(np.arange(6.0), np.arange(6.0)[::-1])),
        Case("impass.limb_joint_twists", lambda: impass.limb_joint_twists(points[0], directions[0])),
        Case("impass.limb_constraint_wrenches",
             lambda: impass.limb_constraint_wrenches(points[0], directions[0])),
        Case("impass.spoke_extensions",
             lambda: impass.spoke_extensions(points, directions, np.eye(3), np.zeros(3))),
        Case("impass.contact_case", lambda: impass.contact_case("2-2: parallel & equal"),
             note="classifies in numpy"),
        Case("impass.mobility", lambda: impass.mobility(points, directions), note="SVDs in numpy"),
        Case("impass.follow_motion",
             lambda: impass.follow_motion(points, directions, motion, 1e-2, 5), note="5 steps"),
        Case("impass.plan_turn", lambda: impass.plan_turn(math.radians(30.0))),
    ]


def robot_cases(rng) -> list[Case]:
    """parloco_gen.Robot on robots/strider.toml (STriDER as a description: three R⊥R∥R legs),
    at Table 3.1's pose and Table 3.2's feet. The C rows run the leg and stance kernels the
    Robot calls (parloco_leg.h, parloco_stance*.h, parloco_tracker.h) on the legs' models."""
    robot = Robot.from_description(ROOT / "robots" / "strider.toml")
    table_3_1 = thesis.TABLE_3_1
    pose = strider.body_pose(table_3_1["roll"], table_3_1["pitch"], table_3_1["yaw"],
                             table_3_1["position"])
    feet = np.array(thesis.TABLE_3_2)
    joints = robot.inverse_displacement(pose, feet)
    base_foot = robot.feet_from_joints(joints)[0]
    base_feet = base_foot + rng.uniform(-0.02, 0.02, (BATCH, 3))
    sensed = np.ones((3, 3), dtype=bool)
    for leg, joint in thesis.TABLE_3_4_UNSENSED:
        sensed[leg, joint] = False
    stance = (0, 1, 2)
    many_joints = joints + rng.uniform(-0.05, 0.05, (BATCH, 3, 3))
    forces = np.array([[0.0, 0.0, 30.0], [1.0, 0.0, 25.0], [0.0, -1.0, 28.0]])
    faulty = joints.copy()
    faulty[2, 1] += 0.05  # one bad reading on leg 3 (Sec. 2.4.1)
    poe = robot._poe
    jacobian_model = jacobian_model_of(robot, stance)[0]  # what Robot.jacobians passes to C
    leg0 = robot.legs[0]
    leg_models = [_flat(leg._poe, leg._rprr, leg._c_limits) for leg in robot.legs]
    tracker = robot.tracker(stance, feet=feet)
    tracker.step(joints)  # the first step's complete solve; then a controller's steady state
    return [
        Case("Robot.feet_from_joints", lambda: robot.feet_from_joints(joints, pose),
             _flat(poe, pose, joints)),
        Case("Robot.feet_from_joints[batch]", lambda: robot.feet_from_joints(many_joints),
             _flat(poe, np.eye(4), many_joints), BATCH),
        Case("Robot.foot_jacobian", lambda: robot.foot_jacobian(0, joints[0]),
             _flat(leg0._poe, joints[0])),
        Case("Robot.joint_torques", lambda: robot.joint_torques(joints, forces),
             _flat(poe, joints, forces)),
        Case("Robot.leg_inverse_kinematics", lambda: robot.leg_inverse_kinematics(0, base_foot),
             _flat(leg_models[0], base_foot), note="4 branches"),
        Case("Robot.leg_inverse_kinematics[batch]",
             lambda: robot.leg_inverse_kinematics(0, base_feet), _flat(leg_models[0], base_feet),
             BATCH),
        Case("Robot.inverse_displacement", lambda: robot.inverse_displacement(pose, feet),
             _flat(pose, feet, *leg_models), note="one C call: 3 legs' IK and the branch choice"),
        Case("Robot.forward_displacement",
             lambda: robot.forward_displacement(joints, sensed, stance, feet=feet),
             _flat(poe, np.where(sensed, joints, 0.0), sensed.astype(np.float64), feet),
             note="2-2-2"),
        Case("Robot.least_squares_pose", lambda: robot.least_squares_pose(joints, stance, feet),
             _flat(poe, joints, feet)),
        Case("Robot.jacobians", lambda: robot.jacobians(joints, stance), _flat(jacobian_model, joints)),
        Case("Robot.jacobians[batch]", lambda: robot.jacobians(many_joints, stance),
             _flat(jacobian_model, many_joints), BATCH),
        Case("Robot.tracker.step", lambda: tracker.step(joints), _flat(poe, feet, joints),
             note="steady state"),
        Case("Robot.detect_sensor_faults",
             lambda: robot.detect_sensor_faults(faulty, stance, feet=feet),
             note="composed of C calls"),
        Case("Robot.singularity", lambda: robot.singularity(joints, sensed, stance),
             note="SVD and circuits in numpy"),
    ]


def read_cases() -> list[tuple[str, str, Callable[[], object]]]:
    """The results whose fields are decoded when first read: (the row timing the call alone,
    what is read, the call with those fields read once). Timed as rows of the single-call
    table against the same C entry point and budget: what a user who reads the result pays."""
    robot = Robot.from_description(ROOT / "robots" / "strider.toml")
    pose, feet, sensed = _table_3_4_inputs()
    joints = robot.inverse_displacement(pose, feet)
    strider_joints = strider.inverse_displacement(pose, feet)
    sides = np.array([np.linalg.norm(feet[i] - feet[(i + 1) % 3]) for i in range(3)])
    tracker = robot.tracker((0, 1, 2), feet=feet)
    tracker.step(joints)

    def forward():
        return robot.forward_displacement(joints, sensed, (0, 1, 2), feet=feet)

    def strider_forward():
        return strider.forward_displacement(strider_joints, sensed, base_sides=sides)

    def step():
        return tracker.step(joints)

    def fk():
        return impass.forward_kinematics(0.5, 14.0, 10.0)

    def ik():
        return impass.inverse_kinematics({"h14": 5.336, "h24": 4.438}, contact="parallel", spoke_difference=4.0)

    # every field read once, as a user's code reads them (attribute by attribute; a solution
    # NamedTuple's fields by unpacking it)
    estimate_fields = operator.attrgetter(*TrackerEstimate._fields)
    stance_fields = operator.attrgetter(*(f.name for f in dataclasses.fields(StanceResult)))
    strider_fields = operator.attrgetter(*(f.name for f in dataclasses.fields(strider.FKResult)))
    forward_fields = operator.attrgetter(*(f.name for f in dataclasses.fields(impass.ForwardResult)))
    solution_fields = operator.attrgetter(*impass.Solution._fields)

    def forward_read():
        result = forward()
        return stance_fields(result), [tuple(s) for s in result.solutions]

    def strider_forward_read():
        result = strider_forward()
        return strider_fields(result), [tuple(s) for s in result.solutions]

    def fk_read():
        result = fk()
        return forward_fields(result), forward_fields(result.alternate)

    def step_pose_status():
        estimate = step()
        return estimate.pose, estimate.status

    def fk_pose():
        return fk().pose

    def ik_read():
        return [solution_fields(s) for s in ik()]

    def ik_feasible_poses():
        return [s.pose for s in ik() if s.feasible]

    everything = "+ read all"
    return [("Robot.tracker.step", everything, lambda: estimate_fields(step())),
            ("Robot.tracker.step", "+ read pose, status", step_pose_status),
            ("strider.forward_displacement", everything, strider_forward_read),
            ("Robot.forward_displacement", everything, forward_read),
            ("impass.forward_kinematics", everything, fk_read),
            ("impass.forward_kinematics", "+ read pose", fk_pose),
            ("impass.inverse_kinematics", everything, ik_read),
            ("impass.inverse_kinematics", "+ read feasible poses", ik_feasible_poses)]


def read_rows(cases: list[Case]) -> list[Case]:
    """The rows of :func:`read_cases`, each after its call's row (``read_of``), and each read
    row's floor (:func:`floor_case`)."""
    timed = {case.name: case for case in cases}
    rows = []
    for name, what, call in read_cases():
        case = timed[name]
        read = Case(f"{name} {what}", call, note=case.note, read_of=name)
        rows += [read, floor_case(read)]
    return rows


def _objects_read(value, arrays: dict, records: dict) -> None:
    """The distinct ndarrays and records (NamedTuples, records of parloco_gen._lazy_record,
    dataclass instances) in ``value``, by id, recursing into lists, tuples, dicts and records."""
    if isinstance(value, np.ndarray):
        arrays[id(value)] = value
        return
    if hasattr(value, "_fields") or dataclasses.is_dataclass(value) and not isinstance(value, type):
        if id(value) in records:
            return
        records[id(value)] = value
        names = value._fields if hasattr(value, "_fields") else [f.name for f in dataclasses.fields(value)]
        for name in names:
            _objects_read(getattr(value, name), arrays, records)
        return
    if isinstance(value, dict):
        value = list(value.values())
    if isinstance(value, (list, tuple)):
        for item in value:
            _objects_read(item, arrays, records)


def floor_case(read: Case) -> Case:
    """The floor of a read row: the cheapest numpy construction of as many arrays and records as
    the read gives (the distinct ndarrays and records in what it returns, see _objects_read),
    from one buffer: the arrays as (4, 4) views from one reshape and one ``operator.itemgetter``
    (one C call makes them all), the records as tuples of six views from one ``zip``. No scalars
    (a field read as a float or an int costs ~0.05 us more). What a reader of one buffer cannot
    go below while each field is its own ndarray and each record its own object."""
    arrays: dict = {}
    records: dict = {}
    _objects_read(read.python(), arrays, records)
    n_arrays, n_records = len(arrays), len(records)
    buffer = np.zeros(16 * max(n_arrays, 1))
    views = operator.itemgetter(*range(n_arrays)) if n_arrays > 1 else operator.itemgetter(slice(n_arrays))
    fields = (None,) * n_records  # the records' items when there are fewer arrays than records

    def floor():
        made = views(buffer.reshape(-1, 4, 4))
        return made, list(zip(*((made if n_arrays > 1 and n_arrays >= n_records else fields)[:n_records],) * 6))

    if n_records == 0:
        floor = (lambda: buffer.reshape(4, 4)) if n_arrays == 1 else (lambda: views(buffer.reshape(-1, 4, 4)))

    return Case(f"floor of {read.name}", floor, note=f"{n_arrays} arrays, {n_records} records",
                floor_of=read.name)


class CLoop:
    """The C timing harness as a child process (one request per case, see its header)."""

    def __init__(self, folder: Path):
        exe = folder / "c_bench_python_overhead"
        sources = sorted(str(p) for p in (ROOT / "generated").glob("*.c")) + [str(_build_ffi.PYTHON_CALLS.with_suffix(".c"))]
        macros = [f"-D{name}={value}" for name, value in _build_ffi.DEFINE_MACROS]
        subprocess.run([os.environ.get("CC", "cc"), *_build_ffi.EXTRA_COMPILE_ARGS, *macros,
                        "-I", str(ROOT / "generated"), "-I", str(_build_ffi.PYTHON_CALLS.parent),
                        str(ROOT / "bench" / "c_bench_python_overhead.c"), *sources, "-lm",
                        "-o", str(exe)], check=True)
        self.folder = folder
        self.process = subprocess.Popen([str(exe)], stdin=subprocess.PIPE, stdout=subprocess.PIPE,
                                        text=True)

    def ns_per_item(self, case: Case, seconds: float) -> float:
        """Best ns per item; ``seconds`` sizes the number of calls of each of the five runs."""
        path = self.folder / "inputs.bin"
        assert case.c_inputs is not None
        case.c_inputs.tofile(path)
        probe = self._request(case, 1, path) * 1e-9 * case.items
        calls = max(1, int(seconds / max(probe, 1e-9)))
        return self._request(case, calls, path)

    def _request(self, case: Case, calls: int, path: Path) -> float:
        assert self.process.stdin is not None and self.process.stdout is not None
        c_case = case.c_case or case.name
        self.process.stdin.write(f"{c_case} {calls} {case.items} {path}\n")
        self.process.stdin.flush()
        name, ns = self.process.stdout.readline().split()
        assert name == c_case, (name, c_case)
        return float(ns)

    def close(self) -> None:
        assert self.process.stdin is not None
        self.process.stdin.close()
        self.process.wait()


def python_seconds(case: Case, seconds: float, repeat: int = 15) -> float:
    """Best seconds per call of the Python function (best of ``repeat`` short runs: a run that
    the shared host interrupts is discarded)."""
    once = min(timeit.repeat(case.python, number=1, repeat=3))
    number = max(1, int(seconds / max(once, 1e-7)))
    return min(timeit.repeat(case.python, number=number, repeat=repeat)) / number


def _reference_work() -> int:
    """The fixed reference loop: pure interpreter work (no numpy, no C of this project)."""
    total = 0
    for k in range(1000):
        total += k * k
    return total


def reference_us() -> float:
    """The host's speed now: best us of the reference loop over 20 runs."""
    return min(timeit.repeat(_reference_work, number=20, repeat=20)) / 20 * 1e6


def time_rows(cases: list[Case], loop: "CLoop", rounds: int) -> tuple[list[tuple], list[float]]:
    """(case, best Python s/item, best C s/item or None) per row, and the reference loop's us at
    the start of each round. Rows are interleaved: each round times every row once (Python
    then C), so a slow minute slows one round of every row, not every round of some rows."""
    best_py = [math.inf] * len(cases)
    best_c = [math.inf] * len(cases)
    references = []
    for _ in range(rounds):
        references.append(reference_us())
        for index, case in enumerate(cases):
            seconds = 0.03 if case.items > 1 else 0.003
            best_py[index] = min(best_py[index], python_seconds(case, seconds, repeat=5) / case.items)
            if case.c_inputs is not None:
                best_c[index] = min(best_c[index], loop.ns_per_item(case, seconds) * 1e-9)
    rows = [(case, py, c if case.c_inputs is not None else None)
            for case, py, c in zip(cases, best_py, best_c)]
    return rows, references


def print_reads(rows: list[tuple]) -> None:
    """The read rows: what reading the result costs (call + read minus the call, both from
    Python, best rounds) beside its floor (see floor_case), and their ratio. The C + 3 us target
    is the call's (issue 15 item 2): a read of n fields makes n numpy arrays and records,
    ~0.1-0.2 us each at the very least, on top of the call."""
    python = {case.name: py for case, py, _ in rows}
    reads = [(case, py) for case, py, _ in rows if case.read_of]
    if not reads:
        return
    print(f"\n  {'reading a result (call + read - call)':50s} {'call+read':>10s} {'read us':>9s} {'floor us':>9s}"
          f" {'ratio':>7s}  (floor: as many arrays and records from one buffer)")
    for case, py in reads:
        read = (py - python[case.read_of]) if case.read_of in python else math.nan
        floor = python.get(f"floor of {case.name}", math.nan)
        note = next((c.note for c, _, _ in rows if c.floor_of == case.name), "")
        print(f"  {case.name:50s} {py * 1e6:10.2f} {read * 1e6:9.2f} {floor * 1e6:9.2f} {read / floor:6.1f}x  ({note})")
    explained = [case.name for case, _ in reads if case.name in WHY_READS]
    if explained:
        print("\n  where the reads' cost beyond the floor goes:")
        for name in explained:
            print(f"    {name}: {WHY_READS[name]}")


def main() -> int:
    rng = np.random.default_rng(0)
    warnings.simplefilter("error", SingularConfigurationWarning)  # the inputs are regular
    cases = strider_cases(rng) + impass_cases(rng) + robot_cases(rng)
    cases += read_rows(cases)
    if sys.argv[1:]:  # only the rows whose name contains one of the arguments (a read row with its call's)
        chosen = {c.name for c in cases if any(word in c.name for word in sys.argv[1:])}
        chosen |= {c.read_of for c in cases if c.name in chosen and c.read_of}
        chosen |= {c.name for c in cases if c.floor_of in chosen}
        cases = [c for c in cases if c.name in chosen]
    print("Python overhead over the C core, every public function of parloco_gen.strider, "
          f"parloco_gen.impass and parloco_gen.Robot (targets: single <= C + {SINGLE_BUDGET_US:g} us, batched <= "
          f"{BATCH_RATIO:g}x the C loop per item; batches of {BATCH:,} items, the forward "
          f"displacement {FK_BATCH:,})")
    one, five, fifteen = os.getloadavg()
    print(f"load average at the start: {one:.2f} {five:.2f} {fifteen:.2f} on {os.cpu_count() or '?'} cores (the "
          f"host is shared: {ROUNDS} rounds over all rows, each row's best kept)")
    with tempfile.TemporaryDirectory() as tmp:
        loop = CLoop(Path(tmp))
        rows, references = time_rows(cases, loop, ROUNDS)
        loop.close()
    fastest = min(references)
    print("host speed per round (reference loop, us; its fastest round = 1.00x): "
          + ", ".join(f"{us:.1f} ({us / fastest:.2f}x)" for us in references))
    one, five, fifteen = os.getloadavg()
    print(f"load average at the end: {one:.2f} {five:.2f} {fifteen:.2f}")

    print(f"\n  {'single call':50s} {'Python us':>10s} {'C us':>9s} {'diff us':>8s}  verdict")
    misses = 0
    for case, py, c in rows:
        if case.items > 1 or case.read_of or case.floor_of:
            continue
        if c is None:
            print(f"  {case.name:50s} {py * 1e6:10.2f} {'-':>9s} {'-':>8s}  no C entry point "
                  f"({case.note or 'pure Python/numpy'})")
            continue
        diff = (py - c) * 1e6
        verdict = "PASS" if diff <= SINGLE_BUDGET_US else "MISS"
        misses += verdict == "MISS"
        note = f"  ({case.note})" if case.note else ""
        print(f"  {case.name:50s} {py * 1e6:10.2f} {c * 1e6:9.2f} {diff:8.2f}  {verdict}{note}")
    print(f"\n  {'batched call':50s} {'Python ns':>10s} {'C ns':>9s} {'ratio':>8s}  verdict "
          "(per item)")
    for case, py, c in rows:
        if case.items == 1:
            continue
        if c is None:
            print(f"  {case.name:50s} {py * 1e9:10.1f} {'-':>9s} {'-':>8s}  ({case.note})")
            continue
        ratio = py / c
        verdict = "PASS" if ratio <= BATCH_RATIO else "MISS"
        if case.note:
            verdict = f"({case.note}: {case.items:,} items)"
        else:
            misses += verdict == "MISS"
        print(f"  {case.name:50s} {py * 1e9:10.1f} {c * 1e9:9.1f} {ratio:7.2f}x  {verdict}")
    timed = sum(c is not None and not (case.items > 1 and case.note) for case, _, c in rows)
    untimed_batches = sum(c is None and case.items > 1 for case, _, c in rows)
    reads = sum(bool(case.read_of or case.floor_of) for case, _, _ in rows)
    print(f"\n  {timed - misses} of {timed} calls with a C entry point meet their target; "
          f"{len(rows) - timed - untimed_batches - reads} functions have none")
    print_reads(rows)
    missed = [case.name for case, py, c in rows if c is not None and case.items == 1 and not case.read_of
              and (py - c) * 1e6 > SINGLE_BUDGET_US]
    if missed:
        print("\n  why the misses still miss (the Python work beyond the C call):")
        for name in missed:
            print(f"    {name}: {WHY_MISSES.get(name, 'within the timing noise of this host (no known cost)')}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
