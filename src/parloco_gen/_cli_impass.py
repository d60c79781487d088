"""`parloco impass fk | ik | mobility | turning`: the IMPASS command line (thesis Ch. 6-9).

Lengths in any consistent unit (the thesis uses inches; Table 9.1 is the default geometry);
angles in radians unless ``--degrees``. Inputs from flags or ``--input case.json`` (keys as
the long flags, dashes as underscores; flags win); output as a table or ``--json``.
"""
from __future__ import annotations

import argparse
import math


from ._cli_strider import InputError, _emit, _load_json, _numbers, _plot, _value, subcommand_factory

TARGET_NAMES = ("h12", "h22", "h32", "h14", "h24", "h34")


def _geometry(args, data):
    from . import impass

    fields = dict(data.get("geometry") or {})
    for text in getattr(args, "geometry", None) or []:
        key, _, raw = text.partition("=")
        if key not in ("axle_length", "tail_radius", "spoke_length", "tail_center") or not raw:
            raise InputError("geometry: expected NAME=VALUE with NAME in axle_length, tail_center, "
                             f"tail_radius, spoke_length, got {text!r}")
        values = [float(v) for v in raw.split(",")]
        fields[key] = tuple(values) if key == "tail_center" else values[0]
    try:
        return impass.Geometry(**fields)
    except (TypeError, ValueError) as exc:
        raise InputError(f"geometry: {exc}") from None


def _scale(args, data):
    return math.pi / 180.0 if _value(args, data, "degrees", False) else 1.0


def cmd_fk(args):
    from . import impass

    data = _load_json(args.input)
    scale = _scale(args, data)
    joints = _numbers(_value(args, data, "joints"), "joints", 3)
    contact = _value(args, data, "contact", "parallel")
    geometry = _geometry(args, data)
    result = impass.forward_kinematics(joints[0] * scale, joints[1], joints[2], contact, geometry)
    pose = result.pose
    payload = {"pose": pose.tolist(), "tail_contact": result.tail_contact.tolist(),
               "virtual_joints": result.virtual_joints.tolist(),
               "alternate_tail_contact": None if result.alternate is None else result.alternate.tail_contact.tolist()}
    lines = [f"IMPASS forward kinematics (Eqs. 9.1-9.8), {contact} contact: o_T_b"]
    lines += ["  " + " ".join(f"{v:11.5f}" for v in row) for row in pose]
    lines.append("  tail contact P3 (body frame): " + ", ".join(f"{v:.5f}" for v in result.tail_contact))
    if result.alternate is not None:
        lines.append("  other tangent branch P3:      " + ", ".join(f"{v:.5f}" for v in result.alternate.tail_contact))
    _emit(args, payload, lines)
    _plot(args, lambda plot: plot.impass(result, geometry=geometry))
    return 0


def cmd_ik(args):
    from . import impass

    data = _load_json(args.input)
    targets = {}
    for text in _value(args, data, "target", []) or []:
        name, _, raw = str(text).partition("=")
        if name not in TARGET_NAMES or not raw:
            raise InputError(f"target: expected NAME=VALUE with NAME in {', '.join(TARGET_NAMES)}, got {text!r}")
        try:
            targets[name] = float(raw)
        except ValueError:
            raise InputError(f"target: {name} must be a number, got {raw!r}") from None
    targets.update({k: float(v) for k, v in (data.get("targets") or {}).items()})
    if len(targets) != 2:
        raise InputError(f"target: exactly two of {', '.join(TARGET_NAMES)} are needed, got {sorted(targets)}")
    contact = _value(args, data, "contact", "parallel")
    method = _value(args, data, "method", "virtual_serial")
    spoke_difference = _value(args, data, "spoke_difference")
    contact_distance = _value(args, data, "contact_distance")
    geometry = _geometry(args, data)
    try:
        solutions = impass.inverse_kinematics(targets, contact, geometry, spoke_difference,
                                              contact_distance, method)
    except ValueError as exc:
        raise InputError(str(exc)) from None
    degrees = bool(_value(args, data, "degrees", False))
    unit = "deg" if degrees else "rad"
    payload = {"solutions": [{"theta": math.degrees(s.theta) if degrees else s.theta, "d1": s.d1, "d2": s.d2,
                              "virtual_joints": s.virtual_joints.tolist(), "feasible": s.feasible,
                              "checks": s.checks, "pose": s.pose.tolist()} for s in solutions],
               "units": unit}
    lines = [f"IMPASS inverse kinematics ({method}, {contact} contact): {len(solutions)} branch(es)",
             f"  {'#':>2} {'theta [' + unit + ']':>14} {'d1':>10} {'d2':>10}  feasible"]
    for k, s in enumerate(solutions, start=1):
        theta = math.degrees(s.theta) if degrees else s.theta
        failed = [name for name, ok in s.checks.items() if not ok]
        lines.append(f"  {k:>2} {theta:14.6f} {s.d1:10.5f} {s.d2:10.5f}  "
                     f"{'yes' if s.feasible else 'no (' + ', '.join(failed) + ')'}")
    _emit(args, payload, lines)
    _plot(args, lambda plot: plot.impass_solutions(solutions, contact, geometry))
    return 0 if solutions else 1


def cmd_mobility(args):
    from . import impass

    data = _load_json(args.input)
    name = _value(args, data, "case")
    if not name:
        raise InputError("case: required, a contact case name such as '2-2: parallel & equal'")
    try:
        case = impass.contact_case(name, _geometry(args, data))
        report = case.mobility()
    except ValueError as exc:
        raise InputError(f"case: {exc}") from None
    payload = {"case": str(case.name), "rank": int(report.rank), "mobility": int(report.mobility),
               "continuous": int(report.continuous), "redundant": int(report.redundant),
               "criterion": report.criterion(), "motions": list(report.motions)}
    _emit(args, payload, [f"IMPASS mobility (Ch. 7) of {case.name}:", report.summary()])
    return 0


def cmd_turning(args):
    from . import impass

    data = _load_json(args.input)
    scale = _scale(args, data)
    heading = _value(args, data, "heading")
    if heading is None:
        raise InputError("heading: required, the heading change to plan (positive = left)")
    spoke = float(_value(args, data, "spoke_length", 12.0))
    try:
        plan = impass.plan_turn(float(heading) * scale, spoke, _geometry(args, data))
    except ValueError as exc:
        raise InputError(str(exc)) from None
    payload = {"direction": plan.direction, "steps": plan.steps, "heading_per_step": plan.heading_per_step,
               "ratio": plan.ratio, "inner_length": plan.inner_length, "outer_length": plan.outer_length,
               "radius": plan.radius, "stances": [s.name for s in plan.stances]}
    _emit(args, payload, ["IMPASS turning plan (Ch. 8, Eqs. 8.1-8.4):", plan.summary()])
    return 0


EXAMPLES = {
    "fk": "parloco impass fk --degrees --joints 30 5 8",
    "ik": "parloco impass ik --target h24=-3 --target h34=10 --spoke-difference -2",
    "mobility": "parloco impass mobility --case '2-2: parallel & equal'",
    "turning": "parloco impass turning --degrees --heading 90",
}


def add_parser(subparsers):
    parser = subparsers.add_parser("impass", help="IMPASS spoke-wheel robot kinematics (thesis Ch. 6-9)",
                                   description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    commands = parser.add_subparsers(dest="impass_command", required=True)

    common = subcommand_factory(commands, EXAMPLES, "override axle_length, tail_radius, spoke_length "
                                                    "or tail_center=x,y,z")

    p = common("fk", "forward kinematics with the spherical tail (Eqs. 9.1-9.8)", cmd_fk)
    p.add_argument("--joints", nargs=3, type=float, metavar=("THETA", "D1", "D2"))
    p.add_argument("--contact", choices=("parallel", "skew"))
    p.add_argument("--plot", metavar="PNG")
    p = common("ik", "inverse kinematics for two specified components of H (Eqs. 9.15-9.28)", cmd_ik)
    p.add_argument("--target", action="append", metavar="NAME=VALUE", help=f"one of {', '.join(TARGET_NAMES)}")
    p.add_argument("--contact", choices=("parallel", "skew"))
    p.add_argument("--method", choices=("virtual_serial", "forward_model"))
    p.add_argument("--spoke-difference", dest="spoke_difference", type=float, help="d1 - d2 (parallel contact)")
    p.add_argument("--contact-distance", dest="contact_distance", type=float, help="|P1 P2| (skew contact)")
    p.add_argument("--plot", metavar="PNG")
    p = common("mobility", "mobility of a contact case (Modified Gruebler-Kutzbach, Ch. 7)", cmd_mobility)
    p.add_argument("--case", help="contact case name, e.g. '1-1: parallel & unequal'")
    p = common("turning", "a steering plan for a heading change (Ch. 8)", cmd_turning)
    p.add_argument("--heading", type=float, help="heading change (positive = left)")
    p.add_argument("--spoke-length", dest="spoke_length", type=float, help="inner spoke length (default 12)")
