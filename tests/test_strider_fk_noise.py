"""Forward displacement of noisy joint readings (issue 15, items 1 and 3).

Redundant sensing returns the least-squares best fit of each assembly mode; exact sensing
solves the noisy readings exactly. Either way the pose error must be what the noise implies
to first order: J = d(pose)/d(readings) by central differences of the forward displacement
itself at the noise-free readings, and the first-order RMS error of a reading noise sigma is
sigma * ||J||_F (position and rotation separately). Stated and tested: over seeded random
stances of every sensing mask and sigma = 1e-5, 1e-4, 1e-3 rad, the pose error is at most
3x that prediction in at least 99% of trials and at most 6x in every trial, and exactly one
returned pose lies within 5x of the true one (each assembly mode once).

Left out are the stances that the largest noise makes ambiguous: those whose true pose lies
within 20x the sigma = 1e-3 prediction of another assembly mode (two modes merging into a
near-double root, which the noise can turn complex: the singular configurations of Ch. 5),
and those where another configuration closes the loops to within 20x the base-side error
that noise implies (redundant sensing: a local best fit that the noise can make better than
the true one), and those so near a singular configuration that the first-order error at
sigma = 1e-3 exceeds 5% of a leg's length (or 0.05 rad): a tangency there splits into two
poses under noise that the noise-free readings show as one. There the readings do not single
out one pose, and first order does not hold.
"""
from __future__ import annotations


import numpy as np
import pytest

from parloco_gen import Status, strider

import strider_constructions as build

SIGMAS = (1e-5, 1e-4, 1e-3)
DRAWS = 4  # noisy readings per stance and sigma
STEP = 1e-6  # central-difference step of the readings [rad]
TYPICAL, WORST, ONCE = 3.0, 6.0, 5.0  # the stated factors
SEPARATION = 10.0  # stances left out: another mode within this times the first-order error
AMBIGUOUS = 5.0  # ... or another fit with a residual within this times it
LINEAR = 0.05  # ... or a first-order error at sigma = 1e-3 beyond this fraction of a leg [m] or [rad]


MASKS = build.sensing_masks()


def _stance(rng):
    geometry, joints = build.random_configuration(rng)
    feet = strider.feet_from_joints(joints, np.eye(4), geometry)
    sides = np.array([np.linalg.norm(feet[i] - feet[(i + 1) % 3]) for i in range(3)])
    return geometry, joints, sides


def _error(pose, truth):
    """(position error (3,) [m], rotation error (3,) [rad]) of pose against truth."""
    r = truth[:3, :3].T @ pose[:3, :3]
    return pose[:3, 3] - truth[:3, 3], 0.5 * np.array([r[2, 1] - r[1, 2], r[0, 2] - r[2, 0], r[1, 0] - r[0, 1]])


def _nearest(result, truth):
    return min(result.poses, key=lambda pose: np.max(np.abs(pose - truth)))


def _first_order(geometry, joints, mask, sides, truth):
    """(position, rotation) RMS error per unit reading noise: ||J||_F of each part."""
    columns = []
    for leg, joint in np.argwhere(mask):
        ends = []
        for sign in (1.0, -1.0):
            moved = joints.copy()
            moved[leg, joint] += sign * STEP
            result = strider.forward_displacement(moved, mask, geometry, sides)
            ends.append(np.concatenate(_error(_nearest(result, truth), truth)))
        columns.append((ends[0] - ends[1]) / (2 * STEP))
    jacobian = np.array(columns).T
    return np.linalg.norm(jacobian[:3]), np.linalg.norm(jacobian[3:])


def _trials(index):
    """Ratios of pose error to the first-order prediction, and the count of returned poses
    within ONCE times it, for mask `index` over seeded stances."""
    mask = MASKS[index]
    ratios, copies, skipped = [], [], 0
    for stance in range(3):
        rng = np.random.default_rng(7_000 + 100 * index + stance)
        geometry, joints, sides = _stance(rng)
        truth = strider.forward_displacement(joints, np.ones((3, 3), bool), geometry).solutions[0].pose
        exact = strider.forward_displacement(joints, mask, geometry, sides)
        per_position, per_rotation = _first_order(geometry, joints, mask, sides, truth)
        others = [p for p in exact.poses if np.max(np.abs(p - truth)) > 1e-9]
        reach = AMBIGUOUS * max(SIGMAS) * per_position  # [m]
        near_misses = [s for s in strider.forward_displacement(joints, mask, geometry, sides,
                                                               tolerance=reach).solutions
                       if s.residual > 1e-9]
        leg = float(np.mean(geometry.per_leg()[:, 3] + geometry.per_leg()[:, 4]))  # L3 + L4 [m]
        singular = max(SIGMAS) * per_position > LINEAR * leg or max(SIGMAS) * per_rotation > LINEAR
        if singular or near_misses or any(np.linalg.norm(e[0]) < SEPARATION * max(SIGMAS) * per_position
                              and np.linalg.norm(e[1]) < SEPARATION * max(SIGMAS) * per_rotation
                              for e in (_error(p, truth) for p in others)):
            skipped += 1
            continue
        for sigma in SIGMAS:
            for _ in range(DRAWS):
                noisy = np.where(mask, joints + rng.normal(0.0, sigma, (3, 3)), np.nan)
                result = strider.forward_displacement(noisy, mask, geometry, sides)
                assert result.status == Status.OK and result.poses, (result.case, sigma, result.status)
                position, rotation = _error(_nearest(result, truth), truth)
                ratios.append(max(np.linalg.norm(position) / (sigma * per_position),
                                  np.linalg.norm(rotation) / (sigma * per_rotation)))
                copies.append(sum(
                    1 for p in result.poses
                    if np.linalg.norm(_error(p, truth)[0]) <= ONCE * sigma * per_position
                    and np.linalg.norm(_error(p, truth)[1]) <= ONCE * sigma * per_rotation))
    return ratios, copies, skipped


@pytest.fixture(scope="module")
def trials():
    results = [_trials(index) for index in range(len(MASKS))]
    return {strider.case_name(MASKS[k]) + f" #{k}": r for k, r in enumerate(results)}


def test_pose_error_is_the_first_order_error_of_the_noise(trials):
    ratios = np.concatenate([r for r, _, _ in trials.values()])
    skipped = sum(s for _, _, s in trials.values())
    assert len(ratios) >= 0.7 * len(MASKS) * 3 * len(SIGMAS) * DRAWS, f"{skipped} stances skipped"
    typical = np.mean(ratios <= TYPICAL)
    assert typical >= 0.99, f"{typical:.3f} of {len(ratios)} trials within {TYPICAL}x"
    worst = {case: max(r) for case, (r, _, _) in trials.items() if r}
    assert max(worst.values()) <= WORST, sorted(worst.items(), key=lambda item: -item[1])[:5]


def test_each_assembly_mode_comes_back_once(trials):
    bad = {case: c for case, (_, c, _) in trials.items() if any(n != 1 for n in c)}
    assert not bad, bad


def _issue_stance():
    geometry, joints, sides = _stance(np.random.default_rng(2015))
    return geometry, joints, sides


@pytest.mark.parametrize("unsensed", [(), ((2, 2),), ((1, 2), (2, 2))], ids=["3-3-3", "3-3-2", "3-2-2"])
def test_encoder_noise_gives_one_best_fit_pose_flagged_inconsistent(unsensed):
    """The issue's report: sigma = 1e-5 rad (far below one count of a 14-bit encoder) gave no
    solution at the default tolerance, and 1e-6 two near-copies of one pose. Now one pose,
    near the truth, flagged inconsistent at the default tolerance and consistent at one that
    covers the noise."""
    geometry, joints, sides = _issue_stance()
    mask = np.ones((3, 3), dtype=bool)
    for leg, joint in unsensed:
        mask[leg, joint] = False
    truth = strider.forward_displacement(joints, np.ones((3, 3), bool), geometry).solutions[0].pose
    rng = np.random.default_rng(1)
    for sigma in (1e-6, 1e-5, 3.8e-4):
        noisy = joints + rng.normal(0.0, sigma, (3, 3))
        result = strider.forward_displacement(noisy, mask, geometry, sides)
        assert result.status == Status.OK and len(result.poses) == 1, (sigma, len(result.poses))
        assert result.consistent == (result.closest <= 1e-6)
        if sigma >= 1e-5:  # side errors of metres times the noise: beyond the default 1e-6 m
            assert not result.consistent
        position, rotation = _error(result.poses[0], truth)
        assert np.linalg.norm(position) < 100 * sigma and np.linalg.norm(rotation) < 100 * sigma
        loose = strider.forward_displacement(noisy, mask, geometry, sides, tolerance=10 * result.closest)
        assert loose.consistent and len(loose.poses) == 1
        assert np.array_equal(loose.poses[0], result.poses[0]), "the tolerance moved the pose"



def test_the_fit_reduces_the_residual_of_the_closed_form_candidate():
    """3-3-2 with noise: the closed form puts leg 3's foot at the right distance from one
    foot and leaves the other side off; the fit spreads the error over both sides."""
    geometry, joints, sides = _issue_stance()
    mask = np.ones((3, 3), dtype=bool)
    mask[2, 2] = False
    noisy = joints + np.random.default_rng(4).normal(0.0, 1e-4, (3, 3))
    result = strider.forward_displacement(noisy, mask, geometry, sides)
    fitted = result.solutions[0]
    feet = strider.feet_from_joints(fitted.joints, np.eye(4), geometry)
    errors = np.array([np.linalg.norm(feet[i] - feet[(i + 1) % 3]) - sides[i] for i in range(3)])
    assert fitted.residual == pytest.approx(np.max(np.abs(errors)), rel=1e-9)
    # the unsensed angle minimises the squared errors of the two sides it moves: both sides
    # around the minimum are worse
    for step in (1e-5, -1e-5):
        moved = fitted.joints.copy()
        moved[2, 2] += step
        f = strider.feet_from_joints(moved, np.eye(4), geometry)
        off = np.array([np.linalg.norm(f[i] - f[(i + 1) % 3]) - sides[i] for i in range(3)])
        assert np.sum(off[1:] ** 2) > np.sum(errors[1:] ** 2)
