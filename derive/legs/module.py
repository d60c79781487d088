"""generated/parloco_leg: the leg kernels with the model as a runtime argument.

What ``parloco_gen.Robot`` calls for any robot it reads: the product-of-exponentials foot,
Jacobian and statics of any 3R leg (derive/legs/poe.py; derive/legs/chain.py for the batch
and tracker kernels) and the closed-form inverse
kinematics of the R-perp-R-par-R class (derive/legs/rprr.py). A robot's own C folder
(``parloco derive --urdf``) renders the same closed forms with its numbers folded in.
"""
from __future__ import annotations

from dataclasses import replace

from derive.codegen.spec import CModule, Macro
from derive.legs import chain, poe, rprr


def _leg_functions():
    public = ("parloco_leg_foot", "parloco_leg_foot_jacobian", "parloco_leg_foot_and_jacobian",
              "parloco_leg_joint_torques")
    specs = []
    for spec in poe.leg_specs("parloco_leg"):
        if spec.name not in public:
            spec = replace(spec, name=spec.name.replace("parloco_leg_", "leg_"), static=True)
        specs.append(spec)
    # the lane kernels serve parloco_leg_rprr_ik_batch
    return (*specs, *chain.leg_chain_specs("leg"), *rprr.rprr_specs("leg_rprr"),
            *poe.newton_lane_specs(specs), *rprr.rprr_lane_specs("leg_rprr"))


def module() -> CModule:
    return CModule(
        name="leg",
        brief="Legs of three revolute joints: foot, Jacobian, statics, R-perp-R-par-R inverse kinematics.",
        functions=_leg_functions(),
        macros=(
            Macro("PARLOCO_LEG_POE_SIZE", str(len(poe.POE_MODEL)),
                  "doubles of a product-of-exponentials leg model (w_1..3, q_1..3, p0)"),
            Macro("PARLOCO_LEG_CHAIN_SIZE", str(len(chain.CHAIN_MODEL)),
                  "doubles of a chain leg model (parloco_leg_chain_from_poe: A0, A1, A2, a3)"),
            Macro("PARLOCO_LEG_RPRR_MODEL_SIZE", str(len(rprr.RPRR_MODEL)),
                  "doubles of an R-perp-R-par-R canonical model (parloco_gen.leg_structure)"),
            Macro("PARLOCO_LEG_NEWTON_STEPS", "3",
                  "Newton steps at most on the exact model after a closed-form branch"),
            Macro("PARLOCO_LEG_SINGULAR_DET", "1e-10",
                  "|det J| at or below this times the product of J's column norms is singular",
                  integer=False),
            Macro("PARLOCO_LEG_MAX_LENGTH", "1e6", "largest accepted foot coordinate [m]",
                  integer=False),
            Macro("PARLOCO_LEG_MAX_ANGLE", "1e6", "largest accepted |joint angle| [rad]",
                  integer=False),
        ),
        api_template="leg_api.h.jinja",
        source_template="leg_runtime.c.jinja",
        extra={"derivation": "derive/legs/poe.py, derive/legs/chain.py and derive/legs/rprr.py"},
    )
