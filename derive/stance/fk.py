"""Forward displacement of any three legs in stance (thesis Sec. 2.3 generalised).

STriDER's sensing cases (3-3-3, 3-3-2, 3-3-1, 3-2-2, 3-2-1, 2-2-2) rest on two loci of a
foot, and both exist for any leg of three revolute joints (derive/legs/poe.py):

- one unsensed joint: the foot is affine in that joint's (cos, sin) (each factor of the
  product of exponentials is Rodrigues' rotation, affine in its own cos and sin), so it moves
  on the circle P(theta) = Q + A cos(theta) + B sin(theta) whose parameter is the joint angle.
  STriDER's 2-2-2 elimination (Eqs. 2.12-2.17, the 16th-order polynomial) takes three such
  circles whatever leg produced them, and so does the circle-against-foot step of 3-3-2 and
  3-2-2: those derivations are reused from derive/robots/strider_fk.py unchanged.
- two unsensed joints a < b (the sensed one s held): foot = e^{[S_a'] theta_a} Q(theta_b),
  where Q(theta_b) is the foot at theta_a = 0 (a circle in theta_b) and S_a' is joint a's
  axis as the joints before it place it. A rotation about that axis (point o, unit n) keeps
  both z = n.(X - o) and w = |X - o|^2, and both are affine in (cos, sin) of theta_b along Q:
      z = h0 + h1 cos + h2 sin,   w = rho0 + rho1 cos + rho2 sin.
  A point X is on the surface swept by the two joints exactly when this linear system in
  (cos theta_b, sin theta_b) has a solution on the unit circle. With u = z(X) - h0,
  v = w(X) - rho0 and det = h1 rho2 - h2 rho1 (Cramer):
      alpha = rho2 u - h2 v,  beta = h1 v - rho1 u,  alpha^2 + beta^2 - det^2 = 0,
  and cos theta_b = alpha / det, sin theta_b = beta / det. On the base circle C_{i,j} of
  3-3-1, X(phi) = M + a cos(phi) + b sin(phi) makes u and v affine in (cos phi, sin phi), so
  the surface condition is a quadratic in (cos phi, sin phi): with t = tan(phi / 2), a
  quartic. STriDER's sphere, spindle torus and ring (Figs. 2.3-2.6) are this surface for its
  axes; the torus's degree-8 polynomial of derive/robots/strider_fk.py is this quartic times
  a factor that vanishes on real circles. When det vanishes identically (rank 1: the two axes
  meet, so the foot stays on a sphere about the meeting point, or are parallel, so it stays in
  a plane) the condition becomes one linear trigonometric equation in phi and theta_b has two
  branches (the runtime, templates/stance_runtime.c.jinja, tells the cases apart).
"""
from __future__ import annotations

import math
from dataclasses import replace

import sympy as sp

from derive.codegen.spec import Arg, CModule, FunctionSpec, Macro, Output
from derive.legs import poe
from derive.robots import strider_fk

UNSENSED_PAIRS = ((0, 1), (0, 2), (1, 2))  # the two unsensed joints of 3-3-1, by sensed joint 2, 1, 0
# sine of the angle by which an R-perp-R-par-R leg's plane misses its first axis, at most, for
# its surface over joints 1 and 3 to be Sec. 2.3.4's torus (PARLOCO_STANCE_TORUS_TOLERANCE)
TORUS_TOLERANCE = 1e-9


def _dot(a, b):
    return sum(x * y for x, y in zip(a, b))


def _circle_of(foot, cos_b, sin_b):
    """(Q, A, B) of a foot affine in (cos_b, sin_b): the coefficients, exactly."""
    centre = foot.subs({cos_b: 0, sin_b: 0})
    return (tuple(centre), tuple(foot.subs({cos_b: 1, sin_b: 0}) - centre),
            tuple(foot.subs({cos_b: 0, sin_b: 1}) - centre))


def leg_circle(unsensed: int):
    """Circle of the foot over joint ``unsensed``: inputs the other joints' (cos, sin)."""
    cos_sin = list(sp.symbols("c_0 s_0 c_1 s_1 c_2 s_2", real=True))
    others = tuple(cos_sin[2 * j + k] for j in range(3) if j != unsensed for k in range(2))
    foot = poe.foot_position_from_trig(cos_sin)
    return others, _circle_of(foot, cos_sin[2 * unsensed], cos_sin[2 * unsensed + 1])


def leg_surface(pair: tuple[int, int]):
    """Joint a's axis as placed by the joints before it (o, n) and the circle Q(theta_b) of the
    foot at theta_a = 0, for the unsensed pair (a, b); input the sensed joint's (cos, sin)."""
    a, b = pair
    sensed = 3 - a - b
    cos_sin = list(sp.symbols("c_0 s_0 c_1 s_1 c_2 s_2", real=True))
    cos_sin[2 * a], cos_sin[2 * a + 1] = sp.S(1), sp.S(0)
    foot = poe.foot_position_from_trig(cos_sin)
    axis, point = poe.AXES[a, :].T, poe.POINTS[a, :].T
    if sensed < a:  # the sensed joint comes first: it carries joint a's axis
        rotation = poe.rodrigues(poe.AXES[sensed, :].T, cos_sin[2 * sensed], cos_sin[2 * sensed + 1])
        origin = poe.POINTS[sensed, :].T
        point = origin + rotation * (point - origin)
        axis = rotation * axis
    trig = (cos_sin[2 * sensed], cos_sin[2 * sensed + 1])
    return trig, tuple(point), tuple(axis), _circle_of(foot, cos_sin[2 * b], cos_sin[2 * b + 1])


def surface_quartic():
    """Rows h, rho (the surface), u, v (the base circle against it), det and the quartic in
    t = tan(phi / 2) of the base circle's points on the surface (module docstring)."""
    m, a, b = (sp.symbols(f"{n}_0:3", real=True) for n in ("m", "a", "b"))
    o, n = sp.symbols("o_0:3", real=True), sp.symbols("n_0:3", real=True)
    qc, qa, qb = (sp.symbols(f"{x}_0:3", real=True) for x in ("qc", "qa", "qb"))
    dq = [qc[k] - o[k] for k in range(3)]
    dm = [m[k] - o[k] for k in range(3)]
    h = (_dot(n, dq), _dot(n, qa), _dot(n, qb))
    rho = (_dot(dq, dq) + (_dot(qa, qa) + _dot(qb, qb)) / 2, 2 * _dot(dq, qa), 2 * _dot(dq, qb))
    u = (_dot(n, dm) - h[0], _dot(n, a), _dot(n, b))
    v = (_dot(dm, dm) + (_dot(a, a) + _dot(b, b)) / 2 - rho[0], 2 * _dot(dm, a), 2 * _dot(dm, b))
    alpha = [rho[2] * u[k] - h[2] * v[k] for k in range(3)]
    beta = [h[1] * v[k] - rho[1] * u[k] for k in range(3)]
    det = h[1] * rho[2] - h[2] * rho[1]

    def half_angle(f):  # (1 + t^2) (f0 + f1 cos + f2 sin), ascending in t
        return (f[0] + f[1], 2 * f[2], f[0] - f[1])

    def square(p):
        return [sum(p[i] * p[k - i] for i in range(3) if 0 <= k - i <= 2) for k in range(5)]

    one = (1, 0, 1)
    quartic = [x + y - det**2 * z for x, y, z in zip(square(half_angle(alpha)), square(half_angle(beta)),
                                                       square(one))]
    inputs = (m, a, b, o, n, qc, qa, qb)
    return inputs, (*h, *rho, *u, *v, det, *quartic)


def _trig_doc(names):
    return f"({', '.join(names)})"


def spec_leg_circle(unsensed: int) -> FunctionSpec:
    others, (centre, a, b) = leg_circle(unsensed)
    names = [f"{f}(theta_{j + 1})" for j in range(3) if j != unsensed for f in ("cos", "sin")]
    return FunctionSpec(
        name=f"stance_leg_circle_{unsensed}",
        brief=f"Circle of a leg's foot over joint {unsensed + 1}, the other two held.",
        equation="Eqs. 2.14-2.15 generalised: the foot is affine in the joint's (cos, sin)",
        inputs=(Arg.array_arg("poe", poe.POE_MODEL, poe.POE_MODEL_DOC),
                Arg.array_arg("trig", others, _trig_doc(names))),
        outputs=(Output("circle", "(Q, A, B): foot = Q + A cos(theta) + B sin(theta) [m]",
                        (*centre, *a, *b)),),
        static=True,
    )


def spec_leg_surface(pair: tuple[int, int]) -> FunctionSpec:
    a, b = pair
    trig, point, axis, (centre, ca, cb) = leg_surface(pair)
    sensed = 3 - a - b
    return FunctionSpec(
        name=f"stance_leg_surface_{a}{b}",
        brief=f"Surface of a leg's foot over joints {a + 1} and {b + 1}: joint {a + 1}'s axis and the "
              f"circle over joint {b + 1} at theta_{a + 1} = 0.",
        equation="Sec. 2.3.4 generalised (the sphere, torus and ring of Figs. 2.3-2.6)",
        inputs=(Arg.array_arg("poe", poe.POE_MODEL, poe.POE_MODEL_DOC),
                Arg.array_arg("trig", trig, _trig_doc([f"cos(theta_{sensed + 1})", f"sin(theta_{sensed + 1})"]))),
        outputs=(Output("surface", f"(o, n) of joint {a + 1}'s axis [m, unit], then (Q, A, B) of the "
                                   f"foot over joint {b + 1} [m]", (*point, *axis, *centre, *ca, *cb)),),
        static=True,
    )


def spec_surface_quartic() -> FunctionSpec:
    inputs, outputs = surface_quartic()
    m, a, b, o, n, qc, qa, qb = inputs
    return FunctionSpec(
        name="stance_surface_quartic",
        brief="The base circle X(phi) against a two-joint surface: the rows and the quartic in tan(phi/2).",
        equation="Sec. 2.3.4 generalised (derive/stance/fk.py): alpha^2 + beta^2 - det^2 = 0",
        inputs=(Arg.array_arg("base_circle", (*m, *a, *b), "(M, a, b): X = M + a cos(phi) + b sin(phi) [m]"),
                Arg.array_arg("surface", (*o, *n, *qc, *qa, *qb), "from stance_leg_surface_*")),
        outputs=(Output("terms", "(h0..2, rho0..2, u0..2, v0..2, det, quartic coefficients ascending in t)",
                        outputs),),
        static=True,
    )


def spec_torus_polynomial() -> FunctionSpec:
    """Sec. 2.3.4's degree-8 polynomial of a circle on a torus (the R-perp-R-par-R hook of
    templates/_stance_loci.jinja: the leg's two-joint surface recognised as a torus)."""
    return replace(strider_fk.spec_torus_polynomial(), name="stance_torus_polynomial", static=True)


def rprr_leg(poe_values) -> bool:
    """Whether a leg is R-perp-R-par-R by its product-of-exponentials axes (w1, w2, w3 first in
    poe_values): |w1.w2| and |w2 x w3| at most TORUS_TOLERANCE, the rule stance_leg_rprr of
    templates/stance_runtime.c.jinja applies to a runtime model. Decided from the numbers, not
    from the Robot's class, so that a robot folder and parloco_stance agree on every leg
    whatever tolerance the Robot was classified with."""
    w1, w2, w3 = (tuple(float(v) for v in poe_values[k:k + 3]) for k in (0, 3, 6))
    cross = (w2[1] * w3[2] - w2[2] * w3[1], w2[2] * w3[0] - w2[0] * w3[2], w2[0] * w3[1] - w2[1] * w3[0])
    return abs(_dot(w1, w2)) <= TORUS_TOLERANCE and math.sqrt(_dot(cross, cross)) <= TORUS_TOLERANCE


def torus_leg(poe_values) -> bool:
    """Whether a leg's surface over joints 1 and 3 (joint 2 sensed) is a torus about axis 1:
    an R-perp-R-par-R leg (rprr_leg) whose plane, through the foot and normal to axes 2 and 3,
    contains axis 1, i.e. no hip offset along axis 2: |w2 . (p0 - q1)| <= TORUS_TOLERANCE
    |p0 - q1| (STriDER's legs, Figs. 2.4-2.5). Such a leg also gets Sec. 2.3.4's sphere and ring
    rules (templates/_stance_loci.jinja). The rule stance_leg_torus of
    templates/stance_runtime.c.jinja applies to a runtime model."""
    w2, q1, p0 = (tuple(float(v) for v in poe_values[k:k + 3]) for k in (3, 9, 18))
    offset = [p0[k] - q1[k] for k in range(3)]
    return rprr_leg(poe_values) and abs(_dot(w2, offset)) <= TORUS_TOLERANCE * math.sqrt(_dot(offset, offset))


def _renamed(spec: FunctionSpec) -> FunctionSpec:
    name = spec.name.replace("parloco_strider_", "stance_fk_").replace("strider_fk_", "stance_fk_")
    return replace(spec, name=name, static=True)


def module() -> CModule:
    foot_from_trig = next(s for s in poe.leg_specs("stance_leg") if s.name == "stance_leg_foot_from_trig")
    return CModule(
        name="stance",
        brief="Forward displacement of any three legs in stance, every sensing case (Sec. 2.3 generalised).",
        functions=(
            foot_from_trig, *(spec_leg_circle(j) for j in range(3)),
            *(spec_leg_surface(p) for p in UNSENSED_PAIRS), spec_surface_quartic(), spec_torus_polynomial(),
            _renamed(strider_fk.spec_pose_from_feet()),
        ),
        macros=(
            Macro("PARLOCO_STANCE_MAX_FK_SOLUTIONS", "16",
                  "capacity of the solution arrays: 16 for 2-2-2"),
            Macro("PARLOCO_STANCE_MAX_READING", "1e6",
                  "largest accepted |sensed joint angle| [rad]", integer=False),
            Macro("PARLOCO_STANCE_RANK_TOLERANCE", "1e-9",
                  "a two-joint surface is of rank 1 (the axes meet or are parallel) when |det| is "
                  "at most this times |h| |rho| (derive/stance/fk.py)", integer=False),
            Macro("PARLOCO_STANCE_TORUS_TOLERANCE", repr(TORUS_TOLERANCE),
                  "an R-perp-R-par-R leg (|w1.w2| and |w2 x w3| at most this too) whose plane misses "
                  "its first axis by at most this (|w2.(p0 - q1)| / |p0 - q1|) sweeps Sec. 2.3.4's torus "
                  "over joints 1 and 3: 3-3-1 on it counts 8, the degree of the thesis's polynomial "
                  "(4 of its roots are always t = +-i; a circle meets a torus in at most 4 points)",
                  integer=False),
        ),
        api_template="stance_api.h.jinja",
        source_template="stance_runtime.c.jinja",
        extra={"derivation": "derive/stance/fk.py", "header_includes": ["parloco_leg.h"],
               "includes": ["parloco_roots.h", "parloco_fk_elimination.h"]},
    )
