"""STriDER's :class:`parloco_gen.strider.Geometry` as a :class:`parloco_gen.Robot`: the strider
module's instantaneous kinematics, singularities and fault detection run on the general stance
machinery through this robot (one implementation, the strider module converting conventions).

The robot is robots/strider.toml's description with the geometry's numbers: per leg i the hip
placement Rz(psi_i) Tx(L0), then Table 1.2's DH rows (alpha_2 = +90 deg, offsets theta1 + 90,
theta2 - 90), built by the description reader's own leg builder. Its joint angles (DH theta
minus the row's offset) are the thesis's (theta2i, theta3i, theta4i) themselves, its legs
foot1..foot3 are legs 1..3 in order, and its base frame is the body frame {B}; the conversions
left to the strider module are the numbering ((leg 1-3, joint 2-4) pairs against (leg 0-2,
joint 0-2)) and the premeasured base sides against the feet.
"""
from __future__ import annotations

import math

import numpy as np

from ._arrays import double_ptr
from ._core import ffi, lib
from .description import RobotDescription, _toml_leg
from .robot import Robot

#: The stance of the strider module: legs 1, 2, 3 in the thesis's order (rows of J_x).
STANCE = (0, 1, 2)
_QUARTER = math.pi / 2


def _description(geometry) -> RobotDescription:
    """robots/strider.toml's legs with this geometry's lengths and angles (radians)."""
    legs = []
    for i, (l0, l1, l2, l3, l4, theta1, psi) in enumerate(geometry.per_leg().tolist()):
        table = {"placement": [{"rz": psi}, {"tx": l0}], "dh": [
            {"theta": theta1 + _QUARTER, "d": 0.0, "a": l1, "alpha": _QUARTER},  # abductor (fixed)
            {"joint": f"theta2{i + 1}", "offset": -_QUARTER, "d": l2, "a": 0.0, "alpha": _QUARTER},
            {"joint": f"theta3{i + 1}", "offset": 0.0, "d": 0.0, "a": l3, "alpha": 0.0},
            {"joint": f"theta4{i + 1}", "offset": 0.0, "d": 0.0, "a": l4, "alpha": 0.0}]}
        legs.append(_toml_leg(f"foot{i + 1}", table, 1.0))
    return RobotDescription(name="strider", base="body", legs=tuple(legs),
                            source="parloco_gen.strider.Geometry")


def strider_robot(geometry) -> Robot:
    """The STriDER Robot of ``geometry`` (a validated strider.Geometry), built once per geometry
    object and kept on it (a Geometry is immutable)."""
    robot = geometry.__dict__.get("_robot")
    if robot is None:  # two threads may both build it: the same robot, either one is kept
        robot = Robot(_description(geometry))
        # the model first: whoever sees the robot sees its model (stance_model_pointer)
        object.__setattr__(geometry, "_stance_model", _stance_model(robot, geometry))
        object.__setattr__(geometry, "_robot", robot)
    return robot


def _stance_model(robot: Robot, geometry):
    """(the stance Jacobian model of legs 1-3, its cffi pointer, the legs' L3 + L4): the general
    kernels' model (parloco_stance_jacobian_model) with the thesis's length L3 + L4 as each leg's
    scale, so that J_q entries vanish (Eqs. 5.1-5.2) and a foot sits on its flexure joint
    relative to L3 + L4 as in Ch. 5."""
    table = geometry.per_leg()
    scales = np.ascontiguousarray(table[:, 3] + table[:, 4])
    model = np.empty(lib.PARLOCO_STANCE_JACOBIAN_MODEL_SIZE)
    status = lib.parloco_stance_jacobian_model(double_ptr(robot._stance_poe(STANCE)), double_ptr(scales),
                                               double_ptr(model))
    if status != 0:  # pragma: no cover - a validated Geometry always gives a valid model
        raise ValueError(f"STriDER geometry gives no valid stance model (status {status})")
    model.flags.writeable = False
    scales.flags.writeable = False
    return model, ffi.from_buffer("double[]", model), scales


def stance_model(geometry):
    """(model, cffi pointer, scales (3,)) of :func:`_stance_model` for ``geometry``: what the
    general stance kernels (parloco_stance_jacobians, parloco_stance_joint_rates, ...) take."""
    entry = geometry.__dict__.get("_stance_model")
    if entry is None:
        strider_robot(geometry)
        entry = geometry.__dict__["_stance_model"]  # set before (or with) the robot
    return entry


def stance_model_pointer(geometry):
    """cffi pointer to :func:`stance_model`'s model."""
    return stance_model(geometry)[1]


def stance_poe_pointer(geometry):
    """cffi pointer to the product-of-exponentials models of legs 1-3 of STriDER's Robot
    (what the general forward displacement, parloco_stance_forward_displacement, takes), kept
    on the geometry."""
    pointer = geometry.__dict__.get("_stance_poe_pointer")
    if pointer is None:
        pointer = strider_robot(geometry)._stance_poe_pointer(STANCE)
        object.__setattr__(geometry, "_stance_poe_pointer", pointer)
    return pointer


def robot_pair(pair: tuple[int, int]) -> tuple[int, int]:
    """A thesis (leg 1-3, joint 2-4) pair as the Robot's (leg 0-2, joint 0-2)."""
    return (pair[0] - 1, pair[1] - 2)


def thesis_pair(pair: tuple[int, int]) -> tuple[int, int]:
    """A Robot (leg 0-2, joint 0-2) pair as the thesis's (leg 1-3, joint 2-4), theta_{joint,leg}."""
    return (int(pair[0]) + 1, int(pair[1]) + 2)
