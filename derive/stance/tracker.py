"""generated/parloco_tracker: the body pose every control cycle from the previous one (Sec. 2.4, Ch. 10).

A tracker follows one assembly mode in time. Each stance leg i closes a loop: its foot, placed
by the body pose o_T_b = (R, t) and the leg's joints q_i, is where it stands on the ground,

    e_i = R b_i(q_i) + t - w_i = 0          (the loop equations of Sec. 2.3, one per stance foot)

with b_i the foot in the body frame (product of exponentials, parloco_leg.h) and w_i its world
position. The sensed joints are fixed to their readings; the pose and the unsensed joints are
the unknowns. The tracker's Gauss-Newton step linearises e_i about the previous estimate with
a small world-frame rotation omega (R <- exp([omega]) R), a translation dt and joint changes dq:

    de_i = -[R b_i]x omega + dt + R J_i dq_i,      J_i = d b_i / d q_i (the foot Jacobian)

(tracker_foot_rows below). The rotation update is the unit quaternion (1, omega / 2) normalised
(tracker_rotation_update): exactly orthogonal, equal to exp([omega]) to second order, so the
Newton step keeps its quadratic convergence. Everything else (the normal equations, their
Cholesky factor, verification, fault isolation) is runtime numerics in
templates/tracker_runtime.c.jinja.
"""
from __future__ import annotations

import sympy as sp

from derive.codegen.spec import Arg, CModule, FunctionSpec, Macro, Output
from derive.stance.fit import quaternion_rotation

ROTATION = sp.Matrix(3, 3, sp.symbols("R_0:9", real=True))
TRANSLATION = sp.Matrix(sp.symbols("t_0:3", real=True))
BODY_FOOT = sp.Matrix(sp.symbols("b_0:3", real=True))
WORLD_FOOT = sp.Matrix(sp.symbols("w_0:3", real=True))
LEG_JACOBIAN = sp.Matrix(3, 3, sp.symbols("J_0:9", real=True))
OMEGA = sp.Matrix(sp.symbols("omega_0:3", real=True))

MAX_LEGS = 8  # legs of one robot the tracker follows (PARLOCO_TRACKER_MAX_LEGS)


def skew(v: sp.Matrix) -> sp.Matrix:
    return sp.Matrix([[0, -v[2], v[1]], [v[2], 0, -v[0]], [-v[1], v[0], 0]])


def foot_rows() -> tuple[sp.Matrix, sp.Matrix]:
    """The loop residual e = R b + t - w and its 3 x 9 Jacobian in (omega, dt, dq)."""
    rotated = ROTATION * BODY_FOOT
    residual = rotated + TRANSLATION - WORLD_FOOT
    omega = sp.Matrix(sp.symbols("o_0:3", real=True))
    # d/d omega of exp([omega]) R b at omega = 0, by differentiating the first-order rotation
    perturbed = (sp.eye(3) + skew(omega)) * rotated
    d_omega = perturbed.jacobian(omega)
    rows = sp.Matrix.hstack(d_omega, sp.eye(3), ROTATION * LEG_JACOBIAN)
    assert d_omega == -skew(rotated)
    return residual, rows


def spec_foot_rows() -> FunctionSpec:
    residual, rows = foot_rows()
    return FunctionSpec(
        name="tracker_foot_rows",
        brief="One stance foot's loop residual and its linearisation in the pose and the leg's joints.",
        equation="Sec. 2.3 loop equations (R b_i(q_i) + t - w_i = 0) linearised for Newton's method",
        inputs=(Arg.array_arg("rotation", tuple(ROTATION), "R of o_T_b, 3x3 row-major"),
                Arg.array_arg("translation", tuple(TRANSLATION), "t of o_T_b [m]"),
                Arg.array_arg("body_foot", tuple(BODY_FOOT), "the foot in the body frame b_i(q_i) [m]"),
                Arg.array_arg("leg_jacobian", tuple(LEG_JACOBIAN),
                              "d b_i / d q_i, 3x3 row-major [m/rad] (parloco_leg_foot_and_jacobian)"),
                Arg.array_arg("world_foot", tuple(WORLD_FOOT), "where the foot stands, w_i [m]")),
        outputs=(Output("residual", "R b + t - w [m]", tuple(residual)),
                 Output("rows", "3x9 row-major d residual / d (omega, dt, dq_1..3) [m/rad, 1, m/rad]",
                        tuple(rows))),
        static=True,
    )


def spec_rotation_update() -> FunctionSpec:
    q = (sp.Integer(1), OMEGA[0] / 2, OMEGA[1] / 2, OMEGA[2] / 2)
    norm = sum(c**2 for c in q)
    updated = (quaternion_rotation(q) / norm) * ROTATION
    return FunctionSpec(
        name="tracker_rotation_update",
        brief="R <- R(1, omega / 2) R: a small world-frame rotation applied, exactly orthogonal.",
        equation="Newton step on the rotation (unit quaternion (1, omega/2)/|.|, exp([omega]) to 2nd order)",
        inputs=(Arg.array_arg("omega", tuple(OMEGA), "the rotation increment in the world frame [rad]"),
                Arg.array_arg("rotation", tuple(ROTATION), "R, 3x3 row-major")),
        outputs=(Output("updated", "the rotated R, 3x3 row-major", tuple(updated)),),
        static=True,
    )


NEWTON_STEPS = 8           # per fit (the main fit, the complete solve's refinement)
ISOLATION_STEPS = 6        # per isolation candidate fit
ISOLATION_READINGS = 3     # single-reading candidates fitted per step
ISOLATION_LEGS = 2         # whole-leg candidates fitted per step


def step_bound() -> dict:
    """The most work one tracker step can do (templates/_tracker_core.jinja, the step's order):
    the main fit, on a fault the isolation candidates chosen by the pre-screen (each fit, then
    its misfit evaluated), then at most one complete solve (the three-leg or Horn solve, its
    refinement fit and, if that does not converge, one misfit of the solve's own solution).
    A fit of at most s steps linearises at most s + 1 times (the last one at the step cap)."""
    candidates = ISOLATION_READINGS + ISOLATION_LEGS
    return {
        "FITS": 2 + candidates,
        "NEWTON_ITERATIONS": 2 * (NEWTON_STEPS + 1) + candidates * (ISOLATION_STEPS + 1),
        "LOOP_EVALUATIONS": candidates + 1,
        "CANDIDATES": candidates,
        "COMPLETE_SOLVES": 1,
    }


def tracker_macros(prefix: str) -> tuple[Macro, ...]:
    """The runtime's bounds, named PREFIX_...: generated/ and every robot folder share them."""
    bound = step_bound()
    return (
        Macro(f"{prefix}_NEWTON_STEPS", str(NEWTON_STEPS),
              "Gauss-Newton steps at most per fit (from the previous cycle's estimate 2 or 3 "
              "reach the rounding floor)"),
        Macro(f"{prefix}_ISOLATION_STEPS", str(ISOLATION_STEPS),
              "Gauss-Newton steps at most of each candidate fit of fault isolation"),
        Macro(f"{prefix}_ISOLATION_READINGS", str(ISOLATION_READINGS),
              "single-reading isolation candidates fitted per step at most: those whose freeing "
              "explains the most of the misfit, linearised at the main fit"),
        Macro(f"{prefix}_ISOLATION_LEGS", str(ISOLATION_LEGS),
              "whole-leg isolation candidates fitted per step at most (four or more stance legs, "
              "when no single reading explains), chosen likewise"),
        Macro(f"{prefix}_READMIT_CYCLES", "200",
              "default cycles a reading found faulty must agree with the estimate before it "
              "is used again (0.2 s at 1 kHz)"),
        Macro(f"{prefix}_MAX_STEP_FITS", str(bound["FITS"]),
              "Gauss-Newton fits per step at most (work.fits): 2 + ISOLATION_READINGS + ISOLATION_LEGS"),
        Macro(f"{prefix}_MAX_STEP_NEWTON_ITERATIONS", str(bound["NEWTON_ITERATIONS"]),
              "linearisations per step at most (work.newton_iterations): 2 (NEWTON_STEPS + 1) + "
              "(ISOLATION_READINGS + ISOLATION_LEGS) (ISOLATION_STEPS + 1)"),
        Macro(f"{prefix}_MAX_STEP_LOOP_EVALUATIONS", str(bound["LOOP_EVALUATIONS"]),
              "loop residual evaluations per step at most (work.loop_evaluations): one per "
              "candidate and one for the complete solve"),
        Macro(f"{prefix}_MAX_STEP_COMPLETE_SOLVES", str(bound["COMPLETE_SOLVES"]),
              "complete solves of a sensing case per step at most (work.complete_solves)"),
    )


def module() -> CModule:
    return CModule(
        name="tracker",
        brief="Fault-tolerant stance state estimation: the body pose every control cycle (Sec. 2.4, Ch. 10).",
        functions=(spec_foot_rows(), spec_rotation_update()),
        macros=(Macro("PARLOCO_TRACKER_MAX_LEGS", str(MAX_LEGS), "legs of one robot a tracker follows"),
                *tracker_macros("PARLOCO_TRACKER")),
        api_template="tracker_api.h.jinja",
        source_template="tracker_runtime.c.jinja",
        extra={"derivation": "derive/stance/tracker.py", "max_legs": MAX_LEGS,
               "header_includes": ["parloco_leg.h"],
               "includes": ["parloco_stance.h", "parloco_stance_fit.h", "parloco_strider.h"]},
    )
