"""The product of exponentials as a chain of z-rotations between constant frames.

For a runtime leg model (generated/parloco_leg.c), Rodrigues' rotation about a general axis
costs most of the foot and Jacobian (derive/legs/poe.py). Each factor of the product of
exponentials is e^{[S_i] theta_i} = F_i Rz(theta_i) F_i^-1 for any frame F_i whose z axis is
w_i and whose origin lies on the joint's line, so

    foot(theta) = A0 Rz(theta1) A1 Rz(theta2) A2 Rz(theta3) a3,
    A0 = F1, A1 = F1^-1 F2, A2 = F2^-1 F3, a3 = F3^-1 p0,

with A0, A1, A2 rigid transforms and a3 a point, all constant: the *chain model*, computed once
from the POE model by ``parloco_leg_chain_from_poe`` (templates/leg_runtime.c.jinja). A z
rotation of a vector is 4 multiplications instead of Rodrigues' 20-odd, and the Jacobian
follows the same chain: d/dtheta Rz(theta) v = e_z x (Rz(theta) v), so column i is that cross
product at joint i carried to the base by the rotations between (no differentiation of the
whole product). Exactly the POE's foot and Jacobian; tests/test_leg_chain.py checks both
against the POE kernels.
"""
from __future__ import annotations

import sympy as sp

# A0, A1, A2: each a rotation (row-major 3x3) and a translation; a3: the foot in frame 3.
TRANSFORMS = tuple(sp.Matrix(3, 4, sp.symbols(f"A{i}_0:12", real=True)) for i in range(3))
FOOT_IN_LAST = sp.Matrix(sp.symbols("a3_0:3", real=True))
CHAIN_MODEL = tuple(s for transform in TRANSFORMS for s in transform) + tuple(FOOT_IN_LAST)
CHAIN_MODEL_DOC = (
    "chain leg model (parloco_leg_chain_from_poe): A0, A1, A2 as 3x4 row-major [R | t] (36) "
    "and the foot in the last joint's frame a3 (3) [m]"
)
COS_SIN = sp.symbols("c_0 s_0 c_1 s_1 c_2 s_2", real=True)


def _rotate_z(c, s, v):
    return sp.Matrix([c * v[0] - s * v[1], s * v[0] + c * v[1], v[2]])


def _z_cross(v):
    """e_z x v."""
    return sp.Matrix([-v[1], v[0], 0])


def _rotation(transform):
    return transform[:, :3]


def foot_and_jacobian(cos_sin=COS_SIN, transforms=TRANSFORMS, foot_in_last=FOOT_IN_LAST):
    """(foot (3,), jacobian (3, 3)) of the chain, built in its factored order so that the
    common subexpressions are the chain's intermediate points."""
    c = cos_sin[0::2]
    s = cos_sin[1::2]
    points = [None, None, None]  # u_i = Rz(theta_i) (what follows joint i), in frame i
    v = sp.Matrix(foot_in_last)
    for i in (2, 1, 0):
        points[i] = _rotate_z(c[i], s[i], v)
        v = _rotation(transforms[i]) * points[i] + transforms[i][:, 3]
    foot = v
    columns = []
    for i in range(3):
        column = _z_cross(points[i])
        for j in range(i, -1, -1):
            if j < i:
                column = _rotate_z(c[j], s[j], column)
            column = _rotation(transforms[j]) * column
        columns.append(column)
    return foot, sp.Matrix.hstack(*columns)


def leg_chain_specs(prefix: str):
    """The chain model's foot and foot-and-Jacobian kernels from (cos, sin) of the joints
    (static: the public parloco_leg_chain_* wrappers in templates/leg_runtime.c.jinja take
    the angles and compute the trigonometry with parloco_sincos)."""
    from derive.codegen.spec import Arg, FunctionSpec, Output

    chain = Arg.array_arg("chain", CHAIN_MODEL, CHAIN_MODEL_DOC)
    cos_sin = Arg.array_arg("cos_sin", COS_SIN, "(cos theta_1, sin theta_1, ..., cos theta_3, sin theta_3)")
    foot, jacobian = foot_and_jacobian()
    with_jacobian = FunctionSpec(
        name=f"{prefix}_chain_foot_and_jacobian_from_trig",
        brief="Foot position and foot Jacobian of one leg from its chain model and (cos, sin).",
        equation="Sec. 2.1 and Ch. 4 generalised: the chain and d/dt Rz(t) v = e_z x Rz(t) v",
        details="jacobian[3*r + c] = d foot_r / d theta_c (row-major 3x3) [m/rad].",
        inputs=(chain, cos_sin),
        outputs=(Output("foot", "foot position in the base frame [m]", tuple(foot)),
                 Output("jacobian", "3x3 row-major foot Jacobian [m/rad]", tuple(jacobian.reshape(9, 1)))),
        static=True,
    )
    return (
        with_jacobian,
        with_jacobian.in_lanes(("cos_sin", "foot", "jacobian")),  # the batch's SIMD kernel
        FunctionSpec(
            name=f"{prefix}_chain_foot_from_trig",
            brief="Foot position of one leg from its chain model and the cosines and sines of its angles.",
            equation="Sec. 2.1 generalised: A0 Rz(t1) A1 Rz(t2) A2 Rz(t3) a3, the product of exponentials",
            inputs=(chain, cos_sin),
            outputs=(Output("foot", "foot position in the base frame [m]", tuple(foot)),),
            static=True,
        ),
    )
