"""`parloco robot info | fk | ik ROBOT`: any robot from its URDF or TOML description.

ROBOT is a ``.urdf`` file or a parloco ``.toml`` description (docs/robots.md); ``--feet``
names the foot links (default: every leaf reached through three revolute joints) and
``--base`` the base link (default: the root). Angles in radians unless ``--degrees``; feet in
metres in the base link's frame; output as a table or ``--json``.
"""
from __future__ import annotations

import argparse

import numpy as np

from ._cli_strider import InputError, _emit

EXAMPLES = {
    "info": "parloco robot info go1.urdf",
    "fk": "parloco robot fk go1.urdf --leg FL_foot --joints 0 0.8 -1.6",
    "ik": "parloco robot ik go1.urdf --leg FL_foot --foot 0.19 0.13 -0.3",
}


def load_robot(args):
    from .robot import Robot

    path = str(args.robot)
    feet = args.feet.split(",") if getattr(args, "feet", None) else None
    if path.endswith(".toml"):
        if feet or args.base:
            raise InputError("--feet and --base apply to URDF files; a TOML description names its legs")
        return Robot.from_description(path)
    return Robot.from_urdf(path, feet=feet, base=args.base)


def _leg(robot, text):
    try:
        return robot.leg(int(text))
    except ValueError:
        return robot.leg(text)


def _three(values, name):
    if values is None or len(values) != 3:
        raise InputError(f"{name}: expected three numbers")
    return np.array(values, dtype=float)


def cmd_info(args):
    robot = load_robot(args)
    payload = {"name": robot.name, "base": robot.base, "legs": [
        {"index": leg.index, "name": leg.name, "joint_names": list(leg.joint_names),
         "structure": leg.structure, "branches": list(leg.branch_labels),
         "limits": None if leg.limits is None else leg.limits.tolist(),
         "perpendicularity": leg.classification.perpendicularity,
         "parallelism": leg.classification.parallelism} for leg in robot.legs]}
    _emit(args, payload, [robot.info()])
    return 0


def cmd_fk(args):
    robot = load_robot(args)
    leg = _leg(robot, args.leg)
    scale = np.pi / 180.0 if args.degrees else 1.0
    joints = _three(args.joints, "--joints") * scale
    every = np.zeros((robot.n_legs, 3))
    every[leg.index] = joints
    foot = robot.feet_from_joints(every)[leg.index]
    jacobian = robot.foot_jacobian(leg.index, joints)
    payload = {"leg": leg.name, "foot": foot.tolist(), "jacobian": jacobian.tolist()}
    lines = [f"{robot.name} leg {leg.index} {leg.name}: foot in the base frame [m]",
             "  " + " ".join(f"{v:+.6f}" for v in foot), "  foot Jacobian [m/rad]:"]
    lines += ["  " + " ".join(f"{v:+.6f}" for v in row) for row in jacobian]
    _emit(args, payload, lines)
    return 0


def cmd_ik(args):
    robot = load_robot(args)
    leg = _leg(robot, args.leg)
    foot = _three(args.foot, "--foot")
    branches = robot.leg_inverse_kinematics(leg.index, foot)
    scale = 180.0 / np.pi if args.degrees else 1.0
    unit = "deg" if args.degrees else "rad"
    payload = {"leg": leg.name, "foot": foot.tolist(), "branches": [
        {"branch": b.branch, "joints": (b.joints * scale).tolist(), "residual": b.residual,
         "within_limits": b.within_limits, "singular": b.singular} for b in branches]}
    lines = [f"{robot.name} leg {leg.index} {leg.name} ({leg.structure}): {len(branches)} branches "
             f"to foot {', '.join(f'{v:.6f}' for v in foot)} m"]
    if not branches:
        lines.append("  out of reach")
    for b in branches:
        flags = ("within limits" if b.within_limits else "OUTSIDE limits") + (", singular" if b.singular else "")
        lines.append(f"  {b.branch:14s} " + " ".join(f"{v:+10.5f}" for v in b.joints * scale)
                     + f" {unit}  residual {b.residual:.1e} m  {flags}")
    _emit(args, payload, lines)
    return 0


def add_parser(subparsers):
    parser = subparsers.add_parser("robot", help="any robot from its URDF or TOML description",
                                   description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    commands = parser.add_subparsers(dest="robot_command", required=True)

    def common(name, help_text, func):
        p = commands.add_parser(name, help=help_text, description=help_text,
                                epilog=f"example:\n  {EXAMPLES[name]}",
                                formatter_class=argparse.RawDescriptionHelpFormatter)
        p.add_argument("robot", metavar="ROBOT", help="a .urdf file or a parloco .toml description")
        p.add_argument("--feet", help="comma-separated foot links (URDF; default: every 3-joint leaf)")
        p.add_argument("--base", help="base link (URDF; default: the root link)")
        p.add_argument("--json", action="store_true", help="print JSON instead of a table")
        p.add_argument("--degrees", action="store_true", help="angles in degrees (default radians)")
        p.set_defaults(func=func)
        return p

    common("info", "legs, their structure, joint order and limits", cmd_info)
    p = common("fk", "one leg's foot and foot Jacobian from its joint angles", cmd_fk)
    p.add_argument("--leg", required=True, help="leg index or foot name")
    p.add_argument("--joints", nargs=3, type=float, metavar=("Q1", "Q2", "Q3"))
    p = common("ik", "every inverse-kinematics branch of one leg to a foot point", cmd_ik)
    p.add_argument("--leg", required=True, help="leg index or foot name")
    p.add_argument("--foot", nargs=3, type=float, metavar=("X", "Y", "Z"), help="base frame [m]")
