"""generated/parloco_fk_elimination: the closed forms of Sec. 2.3 that do not depend on the legs.

The loop equations of three feet on circles (Eqs. 2.16-2.17), the resultant and the degree-16
Sylvester program of 2-2-2 sensing, the base circle C_{i,j} and a circle against a sphere,
derived in derive/robots/strider_fk.py. STriDER's forward displacement and any robot's
(generated/parloco_strider_fk.c, parloco_stance.c: both include templates/_fk_solver.jinja)
call this one copy: emitting the 2-2-2 program in each module doubled about 40 KB of code.
"""
from __future__ import annotations

from dataclasses import replace

from derive.codegen.spec import CModule
from derive.robots import strider_fk


def _public(spec):
    name = spec.name.replace("parloco_strider_", "parloco_fk_").replace("strider_fk_", "parloco_fk_")
    return replace(spec, name=name, static=False)


def module() -> CModule:
    return CModule(
        name="fk_elimination",
        brief="Loop equations and the 2-2-2 elimination of Sec. 2.3, shared by every leg model.",
        functions=tuple(_public(s) for s in (strider_fk.spec_circle_sphere(), strider_fk.spec_base_circle(),
                                              strider_fk.spec_loop_coefficients(), strider_fk.spec_resultant())),
        api_template="fk_elimination_api.h.jinja",
        source_template="fk_elimination_runtime.c.jinja",
        extra={"poly_program": strider_fk.degree16_program(), "derivation": "derive/robots/strider_fk.py"},
    )
