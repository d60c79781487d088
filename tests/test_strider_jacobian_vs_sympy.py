"""Generated Jacobian C against the thesis form of the derivation (Eqs. 4.5-4.11) evaluated
with 30 significant digits, and the J_q closed forms against SymPy's simplification.

The references are built literally from the Table 1.2 chain in the geometry symbols (joint
screws Eqs. 4.5-4.6, reciprocal screws normalised by a square root as Eqs. 4.8-4.9 print them,
J_q as reciprocal products), not the leg-plane model-form expressions the C was generated from.
"""
import math

import mpmath
import numpy as np
import sympy as sp

from derive.kinematics.frames import symbolic_transform
from derive.robots import strider as displacement
from derive.robots import strider_jacobian as derivation
from parloco_gen._arrays import double_ptr
from parloco_gen._core import lib

from test_strider_vs_sympy import _leg_model, _random_leg_geometry, mp_function

mpmath.mp.dps = 30
CASES = 300
TOLERANCE = 1e-12


def _close(computed, exact, what):
    scale = max(1.0, float(np.max(np.abs(exact))))
    error = float(np.max(np.abs(computed - exact)))
    assert error <= TOLERANCE * scale, f"{what}: C {computed} vs SymPy {exact} (error {error:.3g})"


ANGLES = (displacement.theta1, displacement.psi, displacement.theta2, displacement.theta3,
          displacement.theta4)
_COS_SIN = {a: sp.symbols(f"c_{a} s_{a}", real=True) for a in ANGLES}


def trig_reduce(expr):
    """Canonical form of a polynomial in sin/cos of the angles: sin(a), cos(a) -> s_a, c_a,
    expanded, then reduced modulo s_a^2 + c_a^2 - 1. Zero exactly when expr is identically 0."""
    out = sp.expand_trig(sp.sympify(expr))
    out = out.subs({sp.cos(a): c for a, (c, _) in _COS_SIN.items()})
    out = sp.expand(out.subs({sp.sin(a): s for a, (_, s) in _COS_SIN.items()}))
    for c, s in _COS_SIN.values():
        if out.has(s):
            out = sp.expand(sp.rem(sp.Poly(out, s), sp.Poly(s**2 + c**2 - 1, s)).as_expr())
    return out


def test_jq_closed_forms_equal_the_simplified_reciprocal_products():
    """Eq. 4.10's diagonal (misprint corrected: $r2i^T $2i, $r3i^T $3i) equals the closed forms
    -L3 cos th3 - L4 cos(th3 + th4), 4 L3 L4 sin th4 / f1, -4 L3 L4 sin th4 / f2 with f1 = 4 L4 and
    f2 = 4 sqrt(L3^2 + L4^2 + 2 L3 L4 cos th4), identically in all geometry and joint symbols.

    The unit directions of Eqs. 4.8-4.9 are (foot - r) / |foot - r|; |foot - r|^2 is reduced to
    L4^2 and (f2 / 4)^2 first, then each entry times that norm is reduced to zero.
    """
    L3, L4 = displacement.L3, displacement.L4
    th3, th4 = displacement.theta3, displacement.theta4
    f1 = 4 * L4
    f2 = 4 * sp.sqrt(L3**2 + L4**2 + 2 * L3 * L4 * sp.cos(th4))
    expected = [-L3 * sp.cos(th3) - L4 * sp.cos(th3 + th4),
                4 * L3 * L4 * sp.sin(th4) / f1,
                -4 * L3 * L4 * sp.sin(th4) / f2]
    assert expected == derivation.jq_closed_form()
    axes, points = derivation.thesis_joint_points_and_axes()
    foot = points[3]
    unnormalised = [axes[1], foot - points[2], foot - points[1]]  # Eqs. 4.7, 4.8, 4.9
    norms = [1, L4, f2 / 4]  # L3, L4 > 0
    for k in range(3):
        assert trig_reduce(derivation.dot(unnormalised[k], unnormalised[k])
                           - sp.expand(norms[k] ** 2)) == 0, f"|direction {k + 1}|"
    screws = derivation.thesis_joint_screws()
    for k in range(3):
        product = derivation.reciprocal_product(derivation.line(foot, unnormalised[k]), screws[k])
        assert trig_reduce(product - expected[k] * norms[k]) == 0, f"J_q entry {k + 1}"
    # The printed misprint (Eq. 4.10's 2nd and 3rd entries as $2i^T $2i, $3i^T $3i) would be 0:
    assert trig_reduce(derivation.reciprocal_product(screws[1], screws[1])) == 0
    # The emitted closed forms are these. |r4 - r2| is emitted as the norm of r4 - r2 itself
    # (accurate when L3 ~ L4 and the knee is folded); its square is (f2 / 4)^2.
    plane = derivation.LegPlane()
    assert trig_reduce(plane.hip_to_foot**2 - sp.expand((f2 / 4) ** 2)) == 0
    emitted = plane.jq_diagonal()
    for k in range(3):
        as_geometry = emitted[k].subs(plane.hip_to_foot, f2 / 4)
        assert trig_reduce((as_geometry - expected[k]) * norms[k]) == 0, f"emitted entry {k + 1}"


def test_leg_rows_and_jq_against_the_printed_equations():
    rng = np.random.default_rng(21)
    geometry, joints = displacement.LEG_GEOMETRY, displacement.JOINTS
    rows_exact = mp_function([geometry, joints],
                             [e for row in derivation.thesis_jx_rows() for e in row])
    jq_exact = mp_function([geometry, joints], derivation.thesis_jq_diagonal())
    screws_exact = mp_function([geometry, joints],
                               [e for s in derivation.thesis_joint_screws() for e in s])
    for case in range(CASES):
        leg_geometry = _random_leg_geometry(rng)
        q = rng.uniform(-math.pi, math.pi, 3)
        if abs(math.sin(q[2])) < 1e-3:  # keep clear of the foot-at-hip 0/0 when L3 ~ L4
            continue
        _, leg_model = _leg_model(leg_geometry)
        rows, jq, screws = np.empty(18), np.empty(3), np.empty(36)
        lib.parloco_strider_jacobian_leg_rows(leg_model, double_ptr(q), double_ptr(rows),
                                              double_ptr(jq))
        lib.parloco_strider_jacobian_leg_joint_screws(leg_model, double_ptr(q), double_ptr(screws))
        _close(rows, rows_exact(leg_geometry, q), f"J_x rows case {case}")
        _close(jq, jq_exact(leg_geometry, q), f"J_q case {case}")
        _close(screws, screws_exact(leg_geometry, q), f"joint screws case {case}")


def test_twist_mappings_eq_4_11():
    rng = np.random.default_rng(22)
    o_T_b, pose_symbols = symbolic_transform("o_T_b")
    twist = sp.symbols("t_0:6", real=True)
    rotation = o_T_b[:3, :3]
    to_global = mp_function([pose_symbols, twist],
                            [*(rotation * sp.Matrix(twist[:3])), *(rotation * sp.Matrix(twist[3:]))])
    to_body = mp_function([pose_symbols, twist], [*(rotation.T * sp.Matrix(twist[:3])),
                                                  *(rotation.T * sp.Matrix(twist[3:]))])
    from parloco_gen import strider
    for case in range(CASES):
        pose = strider.body_pose(*rng.uniform(-math.pi, math.pi, 3), rng.uniform(-2, 2, 3)).ravel()
        t = rng.normal(size=6)
        out = np.empty(6)
        lib.parloco_strider_twist_to_global(double_ptr(pose), double_ptr(t), double_ptr(out))
        _close(out, to_global(pose, t), f"twist_to_global case {case}")
        lib.parloco_strider_twist_to_body(double_ptr(pose), double_ptr(t), double_ptr(out))
        _close(out, to_body(pose, t), f"twist_to_body case {case}")


def test_python_jacobians_against_the_printed_equations():
    """strider.jacobians, the general stance kernel on STriDER's robot (thesis rows completed
    where the general line is a pencil), against Eqs. 4.7-4.9 at 30 digits: random per-leg
    geometries and configurations to TOLERANCE, and configurations near Eq. 5.1 (the foot at
    d = |J_q rotator| from the rotator axis, 1e-6..1e-3 of L3 + L4), where the general
    construction (the planes through the foot and the other two axes) loses digits as 1 / d:
    error <= 1e-15 (L3 + L4) / d, measured 4.3e-12 at d = 1.1e-5 m on the prototype."""
    from parloco_gen import strider

    rng = np.random.default_rng(23)
    rows_exact = mp_function([displacement.LEG_GEOMETRY, displacement.JOINTS],
                             [e for row in derivation.thesis_jx_rows() for e in row])
    jq_exact = mp_function([displacement.LEG_GEOMETRY, displacement.JOINTS], derivation.thesis_jq_diagonal())
    for case in range(60):
        table = np.array([_random_leg_geometry(rng) for _ in range(3)])
        geometry = strider.Geometry(*(table[:, k] for k in range(7)))
        joints = rng.uniform(-math.pi, math.pi, (3, 3))
        near = case % 2 == 1
        if near:  # every leg near Eq. 5.1: L3 cos th3 + L4 cos(th3 + th4) = 0, th3 moved by ~d
            for leg in range(3):
                L3, L4, th4 = table[leg, 3], table[leg, 4], joints[leg, 2]
                offset = 10.0 ** rng.uniform(-6, -3) * (L3 + L4) / math.hypot(L3 + L4 * math.cos(th4),
                                                                            L4 * math.sin(th4))
                joints[leg, 1] = math.atan2(L3 + L4 * math.cos(th4), L4 * math.sin(th4)) + offset
        if np.any(np.abs(np.sin(joints[:, 2])) < 1e-3):  # keep clear of the foot-at-hip 0/0
            continue
        J_x, J_q = strider.jacobians(joints, geometry)
        for leg in range(3):
            exact_rows = rows_exact(table[leg], joints[leg])
            exact_jq = jq_exact(table[leg], joints[leg])
            size = table[leg, 3] + table[leg, 4]
            bound = TOLERANCE * max(1.0, float(np.max(np.abs(exact_rows))))
            if near:
                bound = max(bound, 1e-15 * size / abs(exact_jq[0]))
            error = float(np.max(np.abs(J_x[3 * leg: 3 * leg + 3].ravel() - exact_rows)))
            assert error <= bound, f"case {case} leg {leg + 1}: J_x error {error:.3g} > {bound:.3g}"
            assert float(np.max(np.abs(J_q[3 * leg: 3 * leg + 3] - exact_jq))) <= bound, f"case {case} J_q"
