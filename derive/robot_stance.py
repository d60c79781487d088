"""A robot folder's stance kinematics: parloco_NAME_stance.{h,c} (issue 13, section 4).

The stance modules of generated/ take the legs' models as a runtime argument; here each leg's
numbers are substituted into the same derivations, so that zero offsets and unit axes vanish:

- forward displacement (Sec. 2.3 generalised, derive/stance/fk.py): per leg the circle of the
  foot over each joint and the surface over each pair of joints, folded; the shared solver
  templates/_fk_solver.jinja (with templates/_stance_loci.jinja) is included once, its `model`
  pointer being the stance's three leg indices, and its hooks dispatch on them;
- least squares (Horn, derive/stance/fit.py): the folded feet, then Horn's fit on the points
  (templates/_horn_fit.jinja); the fit has no model in it, so nothing is left to fold;
- Jacobians (Ch. 4, derive/legs/stance_jacobian.py): per leg the current screws, folded, and
  its length scale evaluated at derive time; the rows are templates/_stance_jacobian_leg.jinja,
  the joint rates, body twist and conditioning on top of them templates/_stance_rates.jinja
  (as generated/parloco_stance_jacobian.c's).

The robot-independent closed forms (the 2-2-2 elimination, the base circle, Horn's matrix, the
reciprocal line) are emitted once, unchanged.
"""
from __future__ import annotations

from dataclasses import replace

import sympy as sp

from derive.codegen.spec import CModule, FunctionSpec, Macro
from derive.legs import poe, stance_jacobian
from derive.robots import strider_fk
from derive.stance import fit, fk

MAX_SOLUTIONS = 16  # 2-2-2's bound, as PARLOCO_STANCE_MAX_FK_SOLUTIONS


def _folded(spec: FunctionSpec, name: str, substitute: dict) -> FunctionSpec:
    """``spec`` with the leg's numbers substituted and its model parameter ``poe`` dropped."""
    inputs = tuple(a for a in spec.inputs if a.name != "poe")
    outputs = tuple(replace(o, exprs=tuple(sp.sympify(e).xreplace(substitute) for e in o.exprs))
                    for o in spec.outputs)
    return replace(spec, name=name, inputs=inputs, outputs=outputs, static=True,
                   brief=spec.brief + " This leg's numbers folded in.")


def leg_specs(index: int, substitute: dict) -> list[FunctionSpec]:
    """The folded closed forms of leg ``index`` that the stance runtime calls."""
    prefix = f"leg{index}"
    by_name = {s.name: s for s in poe.leg_specs("stance_leg")}
    specs = [_folded(by_name["stance_leg_foot"], f"{prefix}_foot", substitute),
             _folded(by_name["stance_leg_foot_from_trig"], f"{prefix}_foot_from_trig", substitute)]
    specs += [_folded(fk.spec_leg_circle(j), f"{prefix}_circle_{j}", substitute) for j in range(3)]
    specs += [_folded(fk.spec_leg_surface(pair), f"{prefix}_surface_{pair[0]}{pair[1]}", substitute)
              for pair in fk.UNSENSED_PAIRS]
    specs.append(_folded(stance_jacobian.spec_leg_screws(), f"{prefix}_screws", substitute))
    return specs


def leg_scale(substitute: dict) -> float:
    """The leg's length scale (parloco_stance_jacobian_leg_scale), evaluated at derive time."""
    return float(stance_jacobian.leg_scale().xreplace(substitute).evalf(30))


def shared_specs() -> list[FunctionSpec]:
    """The closed forms without a leg in them, as generated/ emits them."""
    renamed = [replace(s, name=s.name.replace("parloco_strider_", "stance_fk_").replace("strider_fk_", "stance_fk_"),
                       static=True)
               for s in (strider_fk.spec_pose_from_feet(),)]  # the loop equations: parloco_fk_elimination
    horn = [replace(s, static=True) for s in (fit.spec_horn_matrix(), fit.spec_horn_characteristic(),
                                              fit.spec_symmetric_adjugate(), fit.spec_quaternion_rotation())]
    rates = [stance_jacobian.spec_foot_rates(), stance_jacobian.spec_joint_screws(),
             replace(stance_jacobian.spec_twist_mapping("stance_twist_to_world", True), static=True),
             replace(stance_jacobian.spec_twist_mapping("stance_twist_to_base", False), static=True)]
    return [fk.spec_surface_quartic(), fk.spec_torus_polynomial(), *renamed, *horn,
            stance_jacobian.spec_reciprocal_terms(), stance_jacobian.spec_line(), *rates]


def stance_module(name: str, legs: list[dict], substitutions: list[dict]) -> CModule:
    """The CModule ``NAME_stance`` of a robot folder; ``legs`` as derive/robot_folder.py lists them."""
    functions: list[FunctionSpec] = []
    for leg, substitute in zip(legs, substitutions):
        functions += leg_specs(leg["index"], substitute)
    functions += shared_specs()
    upper = name.upper()
    scales = [repr(leg_scale(s)) for s in substitutions]
    return CModule(
        name=f"{name}_stance",
        brief=f"Stance kinematics of the robot folder {name!r}: forward displacement of three legs in every "
              "sensing case, least squares on three or more, Jacobians; each leg's numbers folded in.",
        functions=tuple(functions),
        macros=(
            Macro(f"PARLOCO_{upper}_MAX_FK_SOLUTIONS", str(MAX_SOLUTIONS),
                  "capacity of the forward-displacement solution arrays: 16 for 2-2-2"),
            Macro(f"PARLOCO_{upper}_MAX_READING", "1e6", "largest accepted |sensed joint angle| [rad]",
                  integer=False),
            Macro(f"PARLOCO_{upper}_RANK_TOLERANCE", "1e-9",
                  "a two-joint surface is of rank 1 (the axes meet or are parallel) when |det| is at most "
                  "this times |h| |rho| (derive/stance/fk.py)", integer=False),
            Macro(f"PARLOCO_{upper}_STANCE_NEWTON_STEPS", "100",
                  "Newton steps at most on Horn's quartic (as PARLOCO_STANCE_NEWTON_STEPS)"),
            Macro(f"PARLOCO_{upper}_STANCE_SINGULAR_GAP", "1e-7",
                  "Horn's rotation is undetermined (PARLOCO_SINGULAR) when its two largest eigenvalues "
                  "are within this times sqrt(sum |b_i|^2 sum |w_i|^2) (as PARLOCO_STANCE_SINGULAR_GAP)",
                  integer=False),
            Macro(f"PARLOCO_{upper}_JACOBIAN_PARALLEL", "1e-9",
                  "two axes are parallel when the sine of their angle is at or below this "
                  "(as PARLOCO_STANCE_JACOBIAN_PARALLEL)", integer=False),
            Macro(f"PARLOCO_{upper}_JACOBIAN_RANK_TOLERANCE", "1e-9",
                  "a J_q entry vanishes when |J_q| <= this times its leg scale (joint rates), a singular "
                  "value when sigma <= this times sigma_max (body twist), as "
                  "PARLOCO_STANCE_JACOBIAN_RANK_TOLERANCE", integer=False),
            Macro(f"PARLOCO_{upper}_JACOBIAN_FOOT_ON_AXIS", "1e-6",
                  "a foot within this times the leg scale of one of the other two axes leaves the "
                  "reciprocal line undefined (as PARLOCO_STANCE_JACOBIAN_FOOT_ON_AXIS)", integer=False),
        ),
        api_template="robot_stance_api.h.jinja",
        source_template="robot_stance_runtime.c.jinja",
        extra={"derivation": "derive/robot_stance.py (derive/stance/fk.py, derive/stance/fit.py, "
                             "derive/legs/stance_jacobian.py)",
               "poly_program": strider_fk.degree16_program(), "legs": legs, "c_name": name,
               "scales": scales, "header_includes": [f"parloco_{name}.h"],
               "torus_legs": [int(fk.torus_leg([float(v) for v in substitute.values()]))
                              for substitute in substitutions],
               "includes": ["parloco_roots.h", "parloco_fk_elimination.h"],
               "terms_per_joint": stance_jacobian.TERMS_PER_JOINT},
    )

