"""A robot folder's tracker: parloco_NAME_tracker.{h,c} (fault-tolerant state estimation).

The same runtime as generated/parloco_tracker.c (templates/_tracker_core.jinja, derivation
derive/stance/tracker.py), with each leg's foot and foot Jacobian folded (the leg's numbers
substituted into derive/legs/poe.py, as the folder's stance module does) and the folder's own
complete solves (parloco_NAME_forward_displacement, parloco_NAME_least_squares_pose) behind
the hooks; the legs' scale is evaluated at derive time.
"""
from __future__ import annotations

import math

from derive.codegen.spec import CModule, FunctionSpec
from derive.legs import poe
from derive.robot_stance import _folded
from derive.stance import tracker


def leg_specs(index: int, substitute: dict) -> list[FunctionSpec]:
    by_name = {s.name: s for s in poe.leg_specs("tracker_leg")}
    return [_folded(by_name["tracker_leg_foot_and_jacobian"], f"tracker_leg{index}_foot_and_jacobian", substitute),
            _folded(by_name["tracker_leg_foot"], f"tracker_leg{index}_foot", substitute)]


def legs_scale(poe_values: list) -> float:
    """The mean distance of the feet at zero angles from the base origin (as parloco_tracker)."""
    return sum(math.sqrt(sum(float(v) ** 2 for v in values[18:21])) for values in poe_values) / len(poe_values)


def tracker_module(name: str, legs: list[dict], substitutions: list[dict], poe_values: list) -> CModule:
    functions: list[FunctionSpec] = []
    for leg, substitute in zip(legs, substitutions):
        functions += leg_specs(leg["index"], substitute)
    functions += [tracker.spec_foot_rows(), tracker.spec_rotation_update()]
    upper = f"PARLOCO_{name.upper()}_TRACKER"
    return CModule(
        name=f"{name}_tracker",
        brief=f"Fault-tolerant stance state estimation of the robot folder {name!r}: the body pose every "
              "control cycle, each leg's numbers folded in.",
        functions=tuple(functions),
        macros=tracker.tracker_macros(upper),
        api_template="robot_tracker_api.h.jinja",
        source_template="robot_tracker_runtime.c.jinja",
        extra={"derivation": "derive/robot_tracker.py (derive/stance/tracker.py, derive/legs/poe.py)",
               "c_name": name, "legs": legs, "scale": repr(legs_scale(poe_values)),
               "includes": [f"parloco_{name}_stance.h"]},
    )
