"""Any leg of three revolute joints and a point foot, by the product of exponentials.

The leg model is what a robot description gives at zero joint angles, in the base frame:
the unit axis w_i and a point q_i of each joint and the foot's home position p0 (Lynch and
Park, Modern Robotics, Eq. 4.14; the screws S_i = (w_i, -w_i x q_i)):

    foot(theta) = e^{[S1] theta1} e^{[S2] theta2} e^{[S3] theta3} p0,

each factor a rotation about a line, x -> q + R(w, theta)(x - q) with Rodrigues'
R = cos(theta) I + sin(theta) [w]x + (1 - cos(theta)) w w^T. The foot Jacobian is the
derivative of that closed form, and the statics (tau = J^T f, f = J^-T tau) follow from it:
this module is shared by every leg class (R-perp-R-par-R and general 3R). The same closed
forms are emitted with the model as a runtime argument (generated/parloco_leg.c, what the
Python Robot calls) and with one robot's numbers folded in (a robot's own C folder).
"""
from __future__ import annotations

from dataclasses import replace

import sympy as sp

# The model: axes w_i, points q_i (rows i = 1, 2, 3), the foot's home position p0.
AXES = sp.Matrix(3, 3, sp.symbols("w_0:9", real=True))
POINTS = sp.Matrix(3, 3, sp.symbols("q_0:9", real=True))
HOME_FOOT = sp.Matrix(sp.symbols("p0_0:3", real=True))
POE_MODEL = tuple(AXES) + tuple(POINTS) + tuple(HOME_FOOT)
POE_MODEL_DOC = (
    "product-of-exponentials leg model at zero joint angles in the base frame: unit joint "
    "axes w_1, w_2, w_3 (9), a point q_1, q_2, q_3 on each axis (9) [m], the foot p0 (3) [m]"
)
JOINTS = sp.symbols("theta_0:3", real=True)
JOINTS_DOC = "joint angles (theta_1, theta_2, theta_3), base to foot, of the description [rad]"


def rodrigues(axis: sp.Matrix, cos_angle, sin_angle) -> sp.Matrix:
    """R(w, theta) = cos I + sin [w]x + (1 - cos) w w^T for a unit axis w."""
    wx, wy, wz = axis
    cross = sp.Matrix([[0, -wz, wy], [wz, 0, -wx], [-wy, wx, 0]])
    return cos_angle * sp.eye(3) + sin_angle * cross + (1 - cos_angle) * axis * axis.T


def rotate_about_line(axis, point, angle, x: sp.Matrix) -> sp.Matrix:
    """e^{[S] theta} applied to the point x, S the zero-pitch screw through ``point``."""
    return point + rodrigues(axis, sp.cos(angle), sp.sin(angle)) * (x - point)


def foot_position(axes=AXES, points=POINTS, home_foot=HOME_FOOT, joints=JOINTS) -> sp.Matrix:
    """foot(theta) = e^{[S1] theta1} e^{[S2] theta2} e^{[S3] theta3} p0 (innermost first)."""
    foot = sp.Matrix(home_foot)
    for i in (2, 1, 0):
        foot = rotate_about_line(axes[i, :].T, points[i, :].T, joints[i], foot)
    return foot


def foot_position_from_trig(cos_sin, axes=AXES, points=POINTS, home_foot=HOME_FOOT) -> sp.Matrix:
    """The same foot from (cos theta_i, sin theta_i) pairs: no trigonometry at run time, for an
    inverse-kinematics step that has them algebraically (the atan2 arguments)."""
    foot = sp.Matrix(home_foot)
    for i in (2, 1, 0):
        rotation = rodrigues(axes[i, :].T, cos_sin[2 * i], cos_sin[2 * i + 1])
        foot = points[i, :].T + rotation * (foot - points[i, :].T)
    return foot


def foot_jacobian_from_trig(cos_sin, axes=AXES, points=POINTS, home_foot=HOME_FOOT) -> sp.Matrix:
    """d foot / d theta from (cos theta_i, sin theta_i): column i is
    -sin theta_i d foot / d cos theta_i + cos theta_i d foot / d sin theta_i (the chain rule
    through c = cos theta, s = sin theta), so a Newton step needs no trigonometry."""
    foot = foot_position_from_trig(cos_sin, axes, points, home_foot)
    columns = [-cos_sin[2 * i + 1] * foot.diff(cos_sin[2 * i]) + cos_sin[2 * i] * foot.diff(cos_sin[2 * i + 1])
               for i in range(3)]
    return sp.Matrix.hstack(*columns)


def foot_jacobian(axes=AXES, points=POINTS, home_foot=HOME_FOOT, joints=JOINTS) -> sp.Matrix:
    """d foot / d theta (3 x 3, column j = derivative by theta_j), by differentiation."""
    foot = foot_position(axes, points, home_foot, joints)
    return foot.jacobian(sp.Matrix(joints))


def cramer_terms(matrix: sp.Matrix, rhs: sp.Matrix) -> tuple[sp.Expr, ...]:
    """(det M, adj(M) rhs): the solution of M x = rhs is adj(M) rhs / det M (Cramer's rule)."""
    return (matrix.det(method="berkowitz"), *(matrix.adjugate() * rhs))


def _flatten(matrix: sp.Matrix) -> tuple[sp.Expr, ...]:
    return tuple(matrix.reshape(matrix.rows * matrix.cols, 1))


def leg_specs(prefix: str, model_symbols=POE_MODEL, substitute=None, static=False):
    """FunctionSpecs of the foot, its Jacobian and the statics.

    ``substitute`` maps the model symbols to numbers (a robot's own folder folds its
    constants in); without it the model is the runtime argument ``poe``.
    """
    from derive.codegen.spec import Arg, FunctionSpec, Output

    joints = Arg.array_arg("joints", JOINTS, JOINTS_DOC)
    # a folded robot keeps the parameter (unused) so that the runtime calls both alike
    model = (Arg.array_arg("poe", model_symbols, POE_MODEL_DOC),)

    def fold(exprs):
        return tuple(sp.sympify(e).xreplace(substitute) if substitute else e for e in exprs)

    foot = foot_position()
    jacobian = foot_jacobian()
    forces = sp.symbols("f_0:3", real=True)
    tau = jacobian.T * sp.Matrix(forces)
    # 3x3 solves on a numeric Jacobian (the adjugate of the symbolic one would be huge)
    j = sp.Matrix(3, 3, sp.symbols("J_0:9", real=True))
    rhs = sp.Matrix(sp.symbols("b_0:3", real=True))
    jacobian_arg = Arg.array_arg("jacobian", tuple(j), "3x3 row-major foot Jacobian J [m/rad]")
    rhs_arg = Arg.array_arg("rhs", tuple(rhs), "right-hand side b")
    cos_sin = sp.symbols("c_0 s_0 c_1 s_1 c_2 s_2", real=True)
    return (
        FunctionSpec(
            name=f"{prefix}_foot_from_trig",
            brief="Foot position of one leg from the cosines and sines of its joint angles.",
            equation="Sec. 2.1 generalised: the product of exponentials with (cos, sin) inputs",
            inputs=(*model, Arg.array_arg("cos_sin", cos_sin,
                                          "(cos theta_1, sin theta_1, ..., cos theta_3, sin theta_3)")),
            outputs=(Output("foot", "foot position in the base frame [m]",
                            fold(foot_position_from_trig(cos_sin))),),
            static=True,
        ),
        FunctionSpec(
            name=f"{prefix}_foot_and_jacobian_from_trig",
            brief="Foot position and foot Jacobian of one leg from the cosines and sines of its angles.",
            equation="Sec. 2.1 and Ch. 4 generalised, with (cos, sin) inputs (Newton steps without trigonometry)",
            inputs=(*model, Arg.array_arg("cos_sin", cos_sin,
                                          "(cos theta_1, sin theta_1, ..., cos theta_3, sin theta_3)")),
            outputs=(Output("foot", "foot position in the base frame [m]",
                            fold(foot_position_from_trig(cos_sin))),
                     Output("jacobian", "3x3 row-major foot Jacobian [m/rad]",
                            fold(_flatten(foot_jacobian_from_trig(cos_sin))))),
            static=True,
        ),
        FunctionSpec(
            name=f"{prefix}_foot_and_jacobian",
            brief="Foot position and foot Jacobian of one leg (one evaluation of the trigonometry).",
            equation="Sec. 2.1 and Ch. 4 generalised: the product of exponentials and its derivative",
            inputs=(*model, joints),
            outputs=(Output("foot", "foot position in the base frame [m]", fold(foot)),
                     Output("jacobian", "3x3 row-major foot Jacobian [m/rad]", fold(_flatten(jacobian)))),
            static=static,
        ),
        FunctionSpec(
            name=f"{prefix}_foot",
            brief="Foot position of one leg in the base frame.",
            equation="Sec. 2.1 generalised: product of exponentials e^[S1]t1 e^[S2]t2 e^[S3]t3 p0",
            inputs=(*model, joints),
            outputs=(Output("foot", "foot position in the base frame [m]", fold(foot)),),
            static=static,
        ),
        FunctionSpec(
            name=f"{prefix}_foot_jacobian",
            brief="Foot Jacobian d(foot in base)/d(joints) of one leg.",
            equation="Ch. 4 generalised: the derivative of the product of exponentials",
            details="jacobian[3*r + c] = d foot_r / d theta_c (row-major 3x3) [m/rad].",
            inputs=(*model, joints),
            outputs=(Output("jacobian", "3x3 row-major foot Jacobian [m/rad]",
                            fold(_flatten(jacobian))),),
            static=static,
        ),
        FunctionSpec(
            name=f"{prefix}_joint_torques",
            brief="Joint torques that balance a force at the foot: tau = J^T f.",
            equation="Ch. 4 statics (virtual work): tau = J^T f",
            details=("f is the force the foot exerts on the ground (or any contact) [N]; tau are the joint "
                     "torques that produce it quasi-statically [N m] (virtual work)."),
            inputs=(*model, joints, Arg.array_arg("force", forces, "foot force in the base frame [N]")),
            outputs=(Output("torques", "joint torques (tau_1, tau_2, tau_3) [N m]", fold(tau)),),
            static=static,
        ),
        FunctionSpec(
            name=f"{prefix}_solve_terms",
            brief="det J and adj(J) b: the solution of J x = b is adj(J) b / det J.",
            equation="Cramer's rule (Newton steps on the foot equations)",
            inputs=(jacobian_arg, rhs_arg),
            outputs=(Output("terms", "(det J, then adj(J) b (3))", cramer_terms(j, rhs)),),
            static=True,
        ),
        FunctionSpec(
            name=f"{prefix}_solve_transposed_terms",
            brief="det J and adj(J)^T b: the solution of J^T x = b is adj(J)^T b / det J.",
            equation="Ch. 4 statics inverted: f = J^-T tau (Cramer's rule)",
            inputs=(jacobian_arg, rhs_arg),
            outputs=(Output("terms", "(det J, then adj(J)^T b (3))", cramer_terms(j.T, rhs)),),
            static=True,
        ),
    )


def newton_lane_specs(specs):
    """The foot-from-trig, foot-and-Jacobian-from-trig and 3x3 solve kernels among ``specs``
    (leg_specs' output) as lane kernels (``<name>_lanes``, the model shared): the residual
    check and Newton steps of the batched R-perp-R-par-R inverse kinematics, PARLOCO_LANES
    targets at once, each lane the scalar kernel's operations (so the single call's bits)."""
    wanted = ("_foot_from_trig", "_foot_and_jacobian_from_trig", "_solve_terms")
    lanes = (spec.in_lanes(tuple(a.name for a in spec.inputs if a.name != "poe")
                           + tuple(o.name for o in spec.outputs))
             for spec in specs if spec.name.endswith(wanted))
    # the lane block's residual also on GCC's vectors (_v4, templates/_macros.jinja)
    return tuple(replace(spec, tags=spec.tags + ("vector4",)) if spec.name.endswith("_foot_from_trig_lanes") else spec
                 for spec in lanes)
