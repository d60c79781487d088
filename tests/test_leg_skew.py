"""The R⊥R∥R closed form with a skew between axes 1 and 2 (derive/legs/rprr.py hip_offset,
plane_x): a leg whose axes 2 and 3 are exactly parallel has an exact closed form for any
angle between axes 1 and 2 (ANYmal C's and HyQ's legs: |w1 . w2| = 4.9e-12, w2 x w3 = 0), so
its branches need no Newton step. Synthetic legs with w1 . w2 = 1e-3 and 1e-9 (classified with
tolerance 1e-2), axes 2 and 3 exactly parallel."""
from __future__ import annotations

import types

import mpmath
import numpy as np
import pytest
import sympy as sp
from leg_constructions import random_rprr_leg, reference_foot, rotation_about, wrapped_distance

from parloco_gen.leg_structure import RPRR
from parloco_gen.robot import Robot

SKEWS = (1e-3, 1e-9)


def _skewed_leg(rng, skew):
    """random_rprr_leg with axes 2 and 3 turned together about w1 x w2 so that w1 . w2 = skew,
    axis 3 exactly +-axis 2 (w2 x w3 = 0 in floating point)."""
    leg = random_rprr_leg(rng)
    turn = rotation_about(np.cross(leg.axes[0], leg.axes[1]), -np.arcsin(skew))
    axes = leg.axes.copy()
    axes[1] = turn @ axes[1]
    axes[2] = axes[1] * np.sign(leg.axes[2] @ leg.axes[1])
    return types.SimpleNamespace(name=leg.name, joint_names=leg.joint_names, axes=axes, points=leg.points,
                                 foot=leg.foot, limits=None)


def _robot(leg):
    return Robot(types.SimpleNamespace(name="skewed", base="base", legs=[leg]), tolerance=1e-2)


def _closed_form():
    """The derived closed form (no refinement) as mpmath functions of the model and the foot:
    every branch's angles, or None for a branch out of reach."""
    from derive.legs import rprr

    foot = sp.symbols("foot_0:3", real=True)
    x, y, z, big_z, dx, dz, c, root = sp.symbols("x y z Z D_x D_z c root", real=True)
    frame = sp.lambdify((*rprr.RPRR_MODEL, *foot), rprr.leg_frame_point(foot), "mpmath")
    knee = sp.lambdify((*rprr.RPRR_MODEL, x, big_z), rprr.knee_terms(x, big_z), "mpmath")
    args = sp.lambdify((*rprr.RPRR_MODEL, x, y, z, big_z, dx, dz, c, root),
                       rprr.angle_arguments(x, y, z, big_z, dx, dz, c, root), "mpmath")

    def branches(model, target):
        point = frame(*model, *target)
        out = []
        for side in (1, -1):
            big = side * model[22] * mpmath.sqrt(max(point[3], 0))
            kn = knee(*model, point[0], big)
            for sign in (1, -1):
                if kn[3] < 0:
                    out.append(None)
                    continue
                r = sign * model[21] * mpmath.sqrt(kn[3])
                pairs = args(*model, point[0], point[1], point[2], big, kn[0], kn[1], kn[2], r)
                out.append([mpmath.atan2(a, b) for a, b in pairs])
        return out

    return branches


def _model_30_digits(leg, skew_terms=True):
    model = [mpmath.mpf(float(v)) for v in leg.classification.rprr_model]
    model[24] = mpmath.sqrt(1 - model[23] ** 2)  # the skew's cosine to 30 digits
    if not skew_terms:  # the ideal leg's closed form: the skew dropped
        model[23], model[24] = mpmath.mpf(0), mpmath.mpf(1)
    return model


def test_skewed_legs_are_classified_with_their_skew_and_exact_parallelism():
    rng = np.random.default_rng(40)
    for skew in SKEWS:
        leg = _robot(_skewed_leg(rng, skew)).legs[0]
        assert leg.structure == RPRR
        assert leg.classification.parallelism == 0.0
        assert abs(leg.classification.perpendicularity - skew) <= 1e-6 * skew
        sin_skew, cos_skew = leg.classification.rprr_model[23:25]
        assert abs(abs(sin_skew) - skew) <= 1e-6 * skew and abs(sin_skew**2 + cos_skew**2 - 1) <= 1e-15


@pytest.mark.parametrize("skew", SKEWS)
def test_the_closed_form_is_exact_for_a_skew_between_axes_1_and_2(skew):
    """The derived closed form at 30 digits, without any refinement, puts an independent
    product of exponentials (leg_constructions.reference_foot) on the target to 1e-14 m on
    every branch; the same closed form with the skew dropped (the ideal leg's, which needed a
    Newton step before) misses by about the skew times the leg's size."""
    branches = _closed_form()
    rng = np.random.default_rng(41)
    worst = ideal_miss = 0.0
    checked = 0
    mpmath.mp.dps = 30
    for _ in range(6):
        description = _skewed_leg(rng, skew)
        leg = _robot(description).legs[0]
        for _target in range(5):
            q = rng.uniform(-np.pi, np.pi, 3)
            target = reference_foot(description.axes, description.points, description.foot, q)
            point = [mpmath.mpf(float(v)) for v in target]
            for exact, model in ((True, _model_30_digits(leg)), (False, _model_30_digits(leg, False))):
                for angles in branches(model, point):
                    if angles is None:
                        continue
                    reached = reference_foot(description.axes, description.points, description.foot,
                                             [float(a) for a in angles])
                    miss = float(np.linalg.norm(reached - target))
                    if exact:
                        worst = max(worst, miss)
                        checked += 1
                    else:
                        ideal_miss = max(ideal_miss, miss)
    assert checked >= 40
    assert worst <= 1e-14, f"closed form misses by {worst:.3g} m"
    assert ideal_miss >= 0.1 * skew, f"without the skew terms the miss is only {ideal_miss:.3g} m"


@pytest.mark.parametrize("skew", SKEWS)
def test_the_runtime_returns_the_exact_closed_form_branches(skew):
    """parloco_leg_rprr_ik (Robot.leg_inverse_kinematics) and the batched call on skewed legs:
    every branch's residual below 1e-12 m and the true |foot(theta) - target| (the independent
    product of exponentials), the true angles among the branches, and each branch the closed
    form's angles (30 digits, no refinement) to 1e-9 rad (the angles' conditioning near a
    singular target allows more than the feet's 1e-16), batch items the single calls' bits."""
    branches = _closed_form()
    rng = np.random.default_rng(42)
    mpmath.mp.dps = 30
    checked = 0
    for _ in range(5):
        description = _skewed_leg(rng, skew)
        robot = _robot(description)
        leg = robot.legs[0]
        model = _model_30_digits(leg)
        qs = rng.uniform(-np.pi, np.pi, (8, 3))
        targets = np.array([reference_foot(description.axes, description.points, description.foot, q)
                            for q in qs])
        batch = robot.leg_inverse_kinematics(0, targets)
        for k, (q, target) in enumerate(zip(qs, targets)):
            slots = robot.leg_inverse_kinematics(0, target)
            closed = branches(model, [mpmath.mpf(float(v)) for v in target])
            assert min(wrapped_distance(b.joints, q) for b in slots) <= 1e-9
            assert len(slots) == sum(angles is not None for angles in closed)
            for branch in slots:
                slot = leg.branch_labels.index(branch.branch)
                angles = closed[slot]
                reached = reference_foot(description.axes, description.points, description.foot, branch.joints)
                true_residual = float(np.linalg.norm(reached - target))
                assert branch.residual <= 1e-12 and true_residual <= 1e-12
                assert abs(branch.residual - true_residual) <= 1e-15
                assert wrapped_distance(branch.joints, [float(a) for a in angles]) <= 1e-9
                assert np.array_equal(batch[0][k, slot], branch.joints)
                checked += 1
    assert checked >= 100
