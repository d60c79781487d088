"""A robot's own C folder: its legs' closed forms with the description's numbers folded in.

``parloco derive --urdf go1.urdf --name go1 --out DIR`` (or ``--description robot.toml``)
calls :func:`write_robot_folder`: each leg is classified (parloco_gen.leg_structure), the leg
class's derivation (derive/legs/) is evaluated with that leg's constants substituted, so that
zero offsets and unit axes vanish from the emitted code, and the runtime of
templates/_leg_kernels.jinja is instantiated once per leg. The folder builds alone (header,
source, parloco_common, Makefile, CMakeLists.txt, README listing legs, joint order, frames).
"""
from __future__ import annotations

import math
import re
from dataclasses import replace
from pathlib import Path

import sympy as sp

from derive.codegen.spec import CModule, Macro
from derive import robot_stance
from derive.legs import poe, rprr

NAME = re.compile(r"^[a-z][a-z0-9_]{0,31}$")
SNAP = 1e-15  # model numbers this close to 0 or +-1 are taken as exactly that


def _number(value: float):
    for exact in (0.0, 1.0, -1.0):
        if abs(value - exact) <= SNAP:
            return sp.Integer(int(exact))
    return sp.Float(repr(float(value)), 17)


def _c_number(value: float) -> str:
    if math.isinf(value):
        return "HUGE_VAL" if value > 0 else "-HUGE_VAL"
    return repr(float(value))


def _substitution(symbols, values):
    return {symbol: _number(float(v)) for symbol, v in zip(symbols, values)}


def robot_module(robot, name: str) -> CModule:
    """The CModule of one robot (a parloco_gen.Robot) with its legs folded in."""
    if not NAME.match(name):
        raise ValueError(f"robot name {name!r} must be a C identifier: lower case letters, digits, "
                         "underscores, starting with a letter (at most 32 characters)")
    from parloco_gen.leg_structure import RPRR
    from parloco_gen._leg_general_3r import general_3r_formulation

    functions = []
    legs = []
    for leg in robot.legs:
        prefix = f"{name}_leg{leg.index}"
        poe_values = leg.classification.poe
        general = leg.structure != RPRR
        # the foot-from-trig form serves the R-perp-R-par-R closed form's exact residual only
        wanted = ("_foot", "_foot_jacobian", "_foot_and_jacobian", "_joint_torques",
                  *(() if general else ("_foot_from_trig", "_foot_and_jacobian_from_trig")))
        leg_functions = [s for s in poe.leg_specs(prefix, substitute=_substitution(poe.POE_MODEL, poe_values),
                                                  static=True)
                         if s.name.endswith(wanted)]
        functions += leg_functions
        if not general:  # the batched inverse kinematics' residual and Newton steps, in lanes
            functions += poe.newton_lane_specs(leg_functions)
        entry = {
            "index": leg.index, "prefix": prefix, "name": leg.name,
            "joint_names": list(leg.joint_names), "structure": leg.structure,
            "poe": [_c_number(v) for v in poe_values],
            "limits": [_c_number(v) for v in leg._c_limits],
            "limits_text": "none" if leg.limits is None else ", ".join(
                f"[{leg.limits[k, 0]:+.6g}, {leg.limits[k, 1]:+.6g}]" for k in range(3)),
            "general_model": None,
        }
        if general:
            # Pieper's reduction with a runtime model (generated/parloco_leg_general_3r.c, shipped
            # with the folder): the model parloco_leg_general_3r_model_init computed for this leg,
            # the same numbers parloco_gen.Robot passes, so both return the same branches
            entry["general_model"] = [_c_number(v) for v in leg._general]
            entry["formulation"] = general_3r_formulation(leg._general)
        else:
            model_values = leg.classification.rprr_model
            substitute = _substitution(rprr.RPRR_MODEL, model_values)
            functions += rprr.rprr_specs(f"{prefix}_rprr", substitute=substitute)
            functions += rprr.rprr_lane_specs(f"{prefix}_rprr", substitute=substitute)
            entry["model"] = [_c_number(v) for v in model_values]
        legs.append(entry)
    any_general = any(entry["general_model"] is not None for entry in legs)
    any_rprr = any(entry["general_model"] is None for entry in legs)
    # the 3x3 solves work on numbers and are shared by every leg: J^-T tau (statics) always,
    # J^-1 e for the Newton refinement of an R-perp-R-par-R closed form
    solves = [replace(s, name=s.name.replace(f"{name}_shared", "leg"), static=True)
              for s in poe.leg_specs(f"{name}_shared")
              if "solve" in s.name and (any_rprr or "transposed" in s.name)]
    functions += solves + list(poe.newton_lane_specs(solves) if any_rprr else ())
    upper = name.upper()
    return CModule(
        name=name,
        brief=f"Leg kinematics of the robot {robot.name!r} ({len(legs)} legs), its description folded in.",
        functions=tuple(functions),
        macros=(
            Macro(f"PARLOCO_{upper}_LEGS", str(len(legs)), "legs, in the order of the README"),
            Macro(f"PARLOCO_{upper}_BRANCHES", "4", "inverse-kinematics branch slots per leg"),
            Macro(f"PARLOCO_{upper}_MAX_LENGTH", "1e6", "largest accepted foot coordinate [m]",
                  integer=False),
            Macro(f"PARLOCO_{upper}_MAX_ANGLE", "1e6", "largest accepted |joint angle| [rad]",
                  integer=False),
        ),
        api_template="robot_api.h.jinja",
        source_template="robot_runtime.c.jinja",
        extra={"derivation": "parloco_gen's derive/legs/poe.py and derive/legs/rprr.py"
                             + (" (general 3R legs: derive/legs/general_3r.py)" if any_general else ""),
               "legs": legs, "robot_name": robot.name, "base": robot.base, "c_name": name,
               "includes": ["parloco_leg_general_3r.h"] if any_general else []},
    )


def render_robot_folder(robot, name: str) -> dict[str, str]:
    """Every file of the robot's folder, by name."""
    from derive.__main__ import lower_module, render_common
    from derive.codegen.render import environment

    env = environment()
    module = robot_module(robot, name)
    files = render_common(env)
    # the stance's root finder (2-2-2, the surface quartic) ships with the folder
    files = {k: v for k, v in files.items() if k.startswith(("parloco_common", "parloco_roots"))}
    entry = lower_module(module, lambda *_: None)
    from derive.codegen.status import STATUSES
    from derive.stance import elimination

    if module.extra["includes"]:  # a general 3R leg's inverse kinematics, as generated/ has it
        from derive.legs import general_3r

        shared = {"statuses": STATUSES, "cdef": False, **lower_module(general_3r.module(), lambda *_: None)}
        files["parloco_leg_general_3r.h"] = env.get_template("module.h.jinja").render(shared)
        files["parloco_leg_general_3r.c"] = env.get_template("module.c.jinja").render(shared)
    if robot.n_legs >= 3:  # and the loop equations and 2-2-2 elimination, as generated/ has them
        shared = {"statuses": STATUSES, "cdef": False, **lower_module(elimination.module(), lambda *_: None)}
        files["parloco_fk_elimination.h"] = env.get_template("module.h.jinja").render(shared)
        files["parloco_fk_elimination.c"] = env.get_template("module.c.jinja").render(shared)

    context = {"statuses": STATUSES, "cdef": False, **entry}
    files[f"parloco_{name}.h"] = env.get_template("module.h.jinja").render(context)
    files[f"parloco_{name}.c"] = env.get_template("module.c.jinja").render(context)
    if robot.n_legs >= 3:  # a stance needs three legs
        stance = robot_stance.stance_module(name, module.extra["legs"], [
            _substitution(poe.POE_MODEL, leg.classification.poe) for leg in robot.legs])
        stance_entry = lower_module(stance, lambda *_: None)
        stance_context = {"statuses": STATUSES, "cdef": False, **stance_entry}
        files[f"parloco_{name}_stance.h"] = env.get_template("module.h.jinja").render(stance_context)
        files[f"parloco_{name}_stance.c"] = env.get_template("module.c.jinja").render(stance_context)
        entry["static_functions"] = entry["static_functions"] + stance_entry["static_functions"]
        from derive import robot_tracker

        tracker = robot_tracker.tracker_module(name, module.extra["legs"], [
            _substitution(poe.POE_MODEL, leg.classification.poe) for leg in robot.legs],
            [leg.classification.poe for leg in robot.legs])
        tracker_entry = lower_module(tracker, lambda *_: None)
        tracker_context = {"statuses": STATUSES, "cdef": False, **tracker_entry}
        files[f"parloco_{name}_tracker.h"] = env.get_template("module.h.jinja").render(tracker_context)
        files[f"parloco_{name}_tracker.c"] = env.get_template("module.c.jinja").render(tracker_context)
    sources = sorted(n for n in files if n.endswith(".c"))
    headers = sorted(n for n in files if n.endswith(".h"))
    build = {"sources": sources, "headers": headers, "module": module,
             "ops": {fn.spec.name: fn.total_ops for fn in entry["static_functions"]}}
    files["Makefile"] = env.get_template("generated.Makefile.jinja").render(build)
    files["CMakeLists.txt"] = env.get_template("generated.CMakeLists.txt.jinja").render(build)
    files["README.md"] = env.get_template("robot.README.md.jinja").render(build)
    return files


def write_robot_folder(robot, name: str, out: Path) -> list[Path]:
    """Render everything first, then write (nothing is written when a step fails)."""
    files = render_robot_folder(robot, name)
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    written = []
    for filename in sorted(files):
        path = out / filename
        data = files[filename].encode("utf-8")
        if not path.exists() or path.read_bytes() != data:
            path.write_bytes(data)
        written.append(path)
    return written


def main(argv=None) -> int:
    """`python -m derive.robot_folder --urdf F | --description F --name N --out DIR`."""
    import argparse
    import sys

    parser = argparse.ArgumentParser(prog="python -m derive.robot_folder", description=__doc__)
    source = parser.add_mutually_exclusive_group(required=True)
    source.add_argument("--urdf")
    source.add_argument("--description")
    parser.add_argument("--name", required=True)
    parser.add_argument("--out", required=True, type=Path)
    parser.add_argument("--feet")
    parser.add_argument("--base")
    args = parser.parse_args(argv)
    from parloco_gen.robot import Robot

    try:
        robot = (Robot.from_urdf(args.urdf, feet=args.feet.split(",") if args.feet else None,
                                 base=args.base)
                 if args.urdf else Robot.from_description(args.description))
        written = write_robot_folder(robot, args.name, args.out)
    except ValueError as exc:
        print(f"parloco derive: {exc}", file=sys.stderr)
        return 1
    print(f"wrote {len(written)} files for {robot.name} ({robot.n_legs} legs) to {args.out}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
