"""`parloco strider ik | fk | jacobian | singularity | faults`: the STriDER command line.

Inputs come from flags or a JSON file (``--input case.json``, keys named like the long flags
with dashes as underscores; flags win). Angles are radians unless ``--degrees``; lengths are
metres. Output is a readable table, or JSON with ``--json``. Bad input prints one line naming
the field and exits with status 2; an unsolvable problem exits with status 1.
"""
from __future__ import annotations

import argparse
import json
import math
import sys

import numpy as np

GEOMETRY_FIELDS = ("L0", "L1", "L2", "L3", "L4", "theta1")
JOINT_ROWS = ("leg 1", "leg 2", "leg 3")


class InputError(ValueError):
    """A CLI input problem; the message names the field."""


# ---- input handling ----

def _load_json(path):
    if path is None:
        return {}
    try:
        with open(path, encoding="utf-8") as handle:
            data = json.load(handle)
    except OSError as exc:
        raise InputError(f"input: cannot read {path}: {exc.strerror}") from None
    except json.JSONDecodeError as exc:
        raise InputError(f"input: {path} is not valid JSON ({exc.msg}, line {exc.lineno})") from None
    if not isinstance(data, dict):
        raise InputError(f"input: {path} must hold a JSON object")
    return data


def _value(args, data, name, default=None):
    flag = getattr(args, name, None)
    if flag is not None:
        return flag
    return data.get(name, default)


def _numbers(value, name, count):
    if value is None:
        raise InputError(f"{name}: required ({count} numbers)")
    try:
        array = np.asarray(value, dtype=float).ravel()
    except (TypeError, ValueError):
        raise InputError(f"{name}: expected {count} numbers, got {value!r}") from None
    if array.size != count:
        raise InputError(f"{name}: expected {count} numbers, got {array.size}")
    if not np.all(np.isfinite(array)):
        raise InputError(f"{name}: values must be finite")
    return array


def _angle_scale(degrees):
    return math.pi / 180.0 if degrees else 1.0


def _geometry(args, data):
    from . import strider

    given = data.get("geometry") or {}
    if not isinstance(given, dict):
        raise InputError(f"geometry: expected an object of NAME: VALUE with NAME in "
                         f"{', '.join(GEOMETRY_FIELDS)}, got {given!r}")
    fields = dict(given)
    for text in getattr(args, "geometry", None) or []:
        key, _, raw = text.partition("=")
        if key not in GEOMETRY_FIELDS or not raw:
            raise InputError(f"geometry: expected NAME=VALUE with NAME in {', '.join(GEOMETRY_FIELDS)}, got {text!r}")
        values = [float(v) for v in raw.split(",")]
        fields[key] = values[0] if len(values) == 1 else values
    unknown = set(fields) - set(GEOMETRY_FIELDS) - {"leg_angles"}
    if unknown:
        raise InputError(f"geometry: unknown field(s) {sorted(unknown)}")
    try:
        return strider.Geometry(**fields)
    except ValueError as exc:
        raise InputError(f"geometry: {exc}") from None


def _joint_labels(values, name):
    """Thesis labels "ki" (joint k = 2, 3, 4; leg i = 1, 2, 3) -> list of (leg 0-2, joint 0-2)."""
    pairs = []
    for label in values or []:
        text = str(label).replace("theta", "")
        if len(text) != 2 or text[0] not in "234" or text[1] not in "123":
            raise InputError(f"{name}: expected thesis joint labels like 21 (theta21 = rotator of "
                             f"leg 1) or 43 (knee of leg 3), got {label!r}")
        pairs.append((int(text[1]) - 1, int(text[0]) - 2))
    return pairs


def _joints(args, data, scale):
    return (_numbers(_value(args, data, "joints"), "joints", 9) * scale).reshape(3, 3)


# ---- output ----

def _emit(args, payload, lines):
    if args.json:
        json.dump(payload, sys.stdout, indent=2, sort_keys=True)
        sys.stdout.write("\n")
    else:
        print("\n".join(lines))


def _fmt_joints(joints, degrees):
    unit = "deg" if degrees else "rad"
    values = np.degrees(joints) if degrees else joints
    lines = [f"  {'':6s} {'theta2 (rotator)':>17s} {'theta3 (flexure)':>17s} {'theta4 (knee)':>15s}  [{unit}]"]
    for name, row in zip(JOINT_ROWS, values):
        lines.append(f"  {name:6s} {row[0]:17.6f} {row[1]:17.6f} {row[2]:15.6f}")
    return lines


def _plot(args, draw):
    if not getattr(args, "plot", None):
        return
    try:
        import matplotlib

        matplotlib.use("Agg")
        from . import plot
    except ImportError:
        raise InputError("plot: --plot needs matplotlib and parloco_gen.plot "
                         "(pip install 'parloco_gen[plot]')") from None
    figure = draw(plot)
    if hasattr(figure, "savefig"):
        figure.savefig(args.plot, dpi=110)
    else:  # an Axes
        figure.figure.savefig(args.plot, dpi=110)
    print(f"wrote {args.plot}", file=sys.stderr)


# ---- commands ----

def cmd_ik(args):
    from . import strider

    data = _load_json(args.input)
    degrees = bool(_value(args, data, "degrees", False))
    scale = _angle_scale(degrees)
    geometry = _geometry(args, data)
    pose_values = _numbers(_value(args, data, "pose"), "pose", 6)
    pose = strider.body_pose(pose_values[0] * scale, pose_values[1] * scale, pose_values[2] * scale,
                             pose_values[3:])
    feet = _numbers(_value(args, data, "feet"), "feet", 9).reshape(3, 3)
    knee = _value(args, data, "knee", "down")
    rotator = _value(args, data, "rotator", "normal")
    knee = knee[0] if isinstance(knee, list) and len(knee) == 1 else knee
    rotator = rotator[0] if isinstance(rotator, list) and len(rotator) == 1 else rotator
    joints = strider.inverse_displacement(pose, feet, geometry, knee=knee, rotator=rotator)
    values = np.degrees(joints) if degrees else joints
    _emit(args, {"joints": values.tolist(), "units": "deg" if degrees else "rad", "knee": knee,
                 "rotator": rotator},
          [f"STriDER inverse displacement (Eqs. 2.1-2.8), knee {knee}, rotator {rotator}",
           *_fmt_joints(joints, degrees)])
    _plot(args, lambda plot: plot.strider(pose, joints, geometry))
    return 0


def cmd_fk(args):
    from . import strider

    data = _load_json(args.input)
    degrees = bool(_value(args, data, "degrees", False))
    scale = _angle_scale(degrees)
    geometry = _geometry(args, data)
    joints = _joints(args, data, scale)
    unsensed = _joint_labels(_value(args, data, "unsensed", []), "unsensed")
    sensed = np.ones((3, 3), dtype=bool)
    for leg, joint in unsensed:
        sensed[leg, joint] = False
    sides = _value(args, data, "base_sides")
    sides = None if sides is None else _numbers(sides, "base_sides", 3)
    tolerance = float(_value(args, data, "tolerance", 1e-6))
    try:
        result = strider.forward_displacement(joints, sensed, geometry, sides, tolerance)
    except ValueError as exc:
        raise InputError(str(exc)) from None
    payload = {"case": result.case, "total": result.total, "status": result.status.name,
               "closest": result.closest, "consistent": result.consistent,
               "units": "deg" if degrees else "rad",
               "poses": [pose.tolist() for pose in result.poses],
               "solutions": [{"pose": s.pose.tolist(),
                              "joints": (np.degrees(s.joints) if degrees else s.joints).tolist(),
                              "feet": s.feet.tolist(), "residual": s.residual, "stable": s.stable,
                              "pose_index": s.pose_index}
                             for s in result.solutions]}
    lines = [f"STriDER forward displacement {result.case}: {_modes(result)} "
             f"(at most {result.total} leg configurations; {result.status.name})"]
    if result.solutions and not result.consistent:
        lines.append(f"  readings inconsistent to the tolerance {tolerance:g} m: least-squares best fits, "
                     f"smallest base-side error {result.closest:.3g} m")
    for k, s in enumerate(result.solutions, start=1):
        position = s.pose[:3, 3]
        lines.append(f" solution {k} (assembly mode {s.pose_index + 1}): "
                     f"{'stable' if s.stable else 'unstable'}, residual {s.residual:.1e} m, "
                     f"body at ({position[0]:.4f}, {position[1]:.4f}, {position[2]:.4f}) m")
        lines.extend(_fmt_joints(s.joints, degrees))
    if not result.solutions:
        lines.append(f"  no configuration matches; closest base-side error {result.closest:.3g} m")
    _emit(args, payload, lines)
    _plot(args, lambda plot: plot.strider_solutions(result, geometry))
    return 0 if result.solutions else 1


def _modes(result) -> str:
    """"N assembly modes (M leg configurations)": distinct body poses and joint sets."""
    modes, configurations = len(result.poses), len(result.solutions)
    return (f"{modes} assembly mode{'' if modes == 1 else 's'} ({configurations} leg "
            f"configuration{'' if configurations == 1 else 's'})")


def cmd_jacobian(args):
    from . import strider

    data = _load_json(args.input)
    degrees = bool(_value(args, data, "degrees", False))
    geometry = _geometry(args, data)
    joints = _joints(args, data, _angle_scale(degrees))
    j_x, j_q = strider.jacobians(joints, geometry)
    lines = ["STriDER Jacobians (Eq. 4.10): J_x $B = -J_q qdot, rows (rotator, flexure, knee) per leg",
             f"  {'row':10s} {'J_x row = reciprocal screw [Sor (moment, m); Sr (unit direction)]':>66s} "
             f"{'J_q':>12s}"]
    for r in range(9):
        label = f"leg {r // 3 + 1} {('rot', 'flex', 'knee')[r % 3]}"
        lines.append(f"  {label:10s} " + " ".join(f"{v:10.5f}" for v in j_x[r]) + f" {j_q[r]:12.6f}")
    _emit(args, {"J_x": j_x.tolist(), "J_q": j_q.tolist()}, lines)
    return 0


def cmd_singularity(args):
    from . import strider

    data = _load_json(args.input)
    degrees = bool(_value(args, data, "degrees", False))
    geometry = _geometry(args, data)
    joints = _joints(args, data, _angle_scale(degrees))
    active_pairs = _joint_labels(_value(args, data, "active", []), "active")
    if not active_pairs:
        raise InputError("active: required, the actuated joints as thesis labels (e.g. 31 41 32 42 33 43)")
    active = [(leg + 1, joint + 2) for leg, joint in active_pairs]
    try:
        report = strider.singularity(joints, active, geometry)
    except ValueError as exc:
        raise InputError(str(exc)) from None
    fix = None if report.fix is None else [list(map(int, p)) for p in report.fix]
    payload = {"rank": int(report.rank), "variety": report.variety,
               "inverse": [list(map(str, x)) for x in report.inverse],
               "free_twists": np.asarray(report.free_twists).tolist(), "fix": fix}
    lines = [f"STriDER singularity (Ch. 5): rank {report.rank} of the active reciprocal screws, "
             f"variety {report.variety or '-'}",
             f"  inverse singular legs: {report.inverse or 'none'}",
             f"  unconstrained twists: {len(np.asarray(report.free_twists))}",
             f"  fix by redundant actuation: {fix if fix else ('none needed' if fix == [] else 'not possible, even 3-3-3')}"]
    _emit(args, payload, lines)
    _plot(args, lambda plot: plot.singularity(report, joints=joints, geometry=geometry))
    return 0


def cmd_faults(args):
    from . import strider

    data = _load_json(args.input)
    degrees = bool(_value(args, data, "degrees", False))
    geometry = _geometry(args, data)
    joints = _joints(args, data, _angle_scale(degrees))
    sides = _numbers(_value(args, data, "base_sides"), "base_sides", 3)
    tol = float(_value(args, data, "tolerance", 1e-6))
    try:
        report = strider.detect_sensor_faults(joints, geometry, sides, tol)
    except ValueError as exc:
        raise InputError(str(exc)) from None
    where = ""
    if report.status == "sensor":
        where = f": theta{report.joint}{report.leg} (leg {report.leg}, joint {report.joint})"
    elif report.status == "leg":
        where = f": leg {report.leg}"
    _emit(args, {"status": report.status, "leg": report.leg, "joint": report.joint,
                 "side_errors": report.side_errors.tolist(), "evidence": report.evidence},
          [f"STriDER sensor-fault detection (Sec. 2.4): {report.status}{where}",
           f"  base-side errors (d12, d23, d31): {', '.join(f'{e:+.3g}' for e in report.side_errors)} m",
           f"  evidence: {report.evidence}"])
    return 0


EXAMPLES = {
    "ik": "parloco strider ik --degrees --pose 10 5 0 0 0 1.6 --feet 0.716 0 0 -0.358 0.62 0 -0.358 -0.62 0",
    "fk": "parloco strider fk --degrees --joints -10 59.628 -49.243 0.802 34.781 -38.275 9.817 61.252 -49.877 "
          "--unsensed 21 32 43 --base-sides 1.240111 1.24 1.240111 --tolerance 1e-3",
    "jacobian": "parloco strider jacobian --degrees --joints -10 59.6 -49.2 0.8 34.8 -38.3 9.8 61.3 -49.9",
    "singularity": "parloco strider singularity --degrees --joints 0 30 -60 0 30 -60 0 30 -60 "
                   "--active 31 41 32 42 33 43",
    "faults": "parloco strider faults --degrees --joints -10 59.628 -49.243 0.802 34.781 -38.275 9.817 "
              "61.252 -49.877 --base-sides 1.240111 1.24 1.240111 --tolerance 1e-3",
}


def subcommand_factory(commands, examples, geometry_help):
    """A function adding one subcommand with the options every command shares."""

    def common(name, help_text, func):
        p = commands.add_parser(name, help=help_text, description=help_text,
                                epilog=f"example:\n  {examples[name]}",
                                formatter_class=argparse.RawDescriptionHelpFormatter)
        p.add_argument("--input", metavar="FILE", help="JSON file with the inputs (keys as the long flags)")
        p.add_argument("--json", action="store_true", help="print JSON instead of a table")
        p.add_argument("--degrees", action="store_true", default=None, help="angles in degrees (default radians)")
        p.add_argument("--geometry", action="append", metavar="NAME=VALUE", help=geometry_help)
        p.set_defaults(func=func)
        return p

    return common


def add_parser(subparsers):
    strider_parser = subparsers.add_parser("strider", help="STriDER tripod kinematics (thesis Ch. 1-5)",
                                           description=__doc__,
                                           formatter_class=argparse.RawDescriptionHelpFormatter)
    commands = strider_parser.add_subparsers(dest="strider_command", required=True)

    common = subcommand_factory(commands, EXAMPLES, "override a geometry field (L0..L4, theta1; one "
                                                    "value or three per leg)")

    p = common("ik", "inverse displacement: joint angles from the body pose and the feet (Eqs. 2.1-2.8)", cmd_ik)
    p.add_argument("--pose", nargs=6, type=float, metavar=("ROLL", "PITCH", "YAW", "X", "Y", "Z"))
    p.add_argument("--feet", nargs=9, type=float, metavar="C", help="P1, P2, P3 in the global frame [m]")
    p.add_argument("--knee", choices=("down", "up"))
    p.add_argument("--rotator", choices=("normal", "flipped"))
    p.add_argument("--plot", metavar="PNG")
    p = common("fk", "forward displacement for any sensing case (Sec. 2.3)", cmd_fk)
    p.add_argument("--joints", nargs=9, type=float, metavar="Q", help="theta2i theta3i theta4i for legs 1-3")
    p.add_argument("--unsensed", nargs="*", metavar="KI", help="unsensed joints as thesis labels, e.g. 21 32 43")
    p.add_argument("--base-sides", dest="base_sides", nargs=3, type=float, metavar=("D12", "D23", "D31"))
    p.add_argument("--tolerance", type=float, help="largest accepted base-side error [m] (default 1e-6)")
    p.add_argument("--plot", metavar="PNG")
    p = common("jacobian", "screw-based Jacobians J_x (9x6) and J_q (9) (Eq. 4.10)", cmd_jacobian)
    p.add_argument("--joints", nargs=9, type=float, metavar="Q")
    p = common("singularity", "inverse and forward singularities and their elimination (Ch. 5)", cmd_singularity)
    p.add_argument("--joints", nargs=9, type=float, metavar="Q")
    p.add_argument("--active", nargs="*", metavar="KI", help="actuated joints as thesis labels")
    p.add_argument("--plot", metavar="PNG")
    p = common("faults", "joint-sensor fault detection (Sec. 2.4)", cmd_faults)
    p.add_argument("--joints", nargs=9, type=float, metavar="Q")
    p.add_argument("--base-sides", dest="base_sides", nargs=3, type=float, metavar=("D12", "D23", "D31"))
    p.add_argument("--tolerance", type=float, help="tolerance of the side check [m] (default 1e-6)")
