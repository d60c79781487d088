"""Tests for parloco_gen._impass_topology: the contact cases of thesis Ch. 7 and the mobility machinery.

Every expected number below is the thesis's (or derived from its text, marked so); the values
under test come from the rank computation on the geometry, never from a lookup.
"""

import math

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st, HealthCheck

from parloco_gen import _impass_topology as it
from parloco_gen.thesis_examples import CH7_MOBILITY_TABLE, EQ_7_15_CORRECTED, EQ_7_15_PRINTED

# name, kwargs, thesis n, g, sum f, v (with S^c = empty, as printed), m, continuous DOF, source:
# the table lives in parloco_gen.thesis_examples (the demo prints it too).
THESIS_CASES = list(CH7_MOBILITY_TABLE)
IDS = [f"{c[0]}{' ' + str(c[1]) if c[1] else ''}" for c in THESIS_CASES]


@pytest.fixture(scope="module")
def reports():
    return {i: (it.contact_case(c[0], **c[1]), it.contact_case(c[0], **c[1]).mobility())
            for i, c in zip(IDS, THESIS_CASES)}


@pytest.mark.parametrize("case", THESIS_CASES, ids=IDS)
def test_thesis_case_numbers(case, reports):
    name, kw, n, g, sum_f, v, m, cont, _src = case
    cc, r = reports[f"{name}{' ' + str(kw) if kw else ''}"]
    # the thesis's own arithmetic with d = 6 is consistent with its m ...
    assert 6 * (n - g - 1) + sum_f + v == m
    # ... and ours reproduces every term from the geometry
    assert (r.n_links, r.n_joints, r.sum_f) == (n, g, sum_f)
    assert r.redundant_total == v
    assert r.rank == 6 - m
    assert r.mobility == m
    assert r.continuous == cont
    assert r.second_order == cont            # the exact second-order test agrees
    assert len(r.twists) == len(r.motions) == m
    assert sum(r.continuous_mask) == cont
    # Eq. 7.3 with our S^c bookkeeping gives the same m (it is 6 - rank identically)
    assert r.d * (r.n_links - r.n_joints - 1) + r.sum_f + r.redundant - r.v_local == m
    if r.common == 0:
        assert r.redundant == v


def test_eq_7_15_erratum(reports):
    _, r = reports["2-2: parallel & unequal"]
    assert r.redundant == 2
    assert r.criterion() == EQ_7_15_CORRECTED
    assert EQ_7_15_PRINTED.replace("+ 3", "+ 2") == EQ_7_15_CORRECTED
    assert 6 * (6 - 8 - 1) + 16 + 3 - 0 == 1          # as printed: not 0


def test_common_constraint_of_1_1_parallel_equal(reports):
    """The two coplanar pencils share the force along P1P2: S^c is one line (the thesis writes
    empty); with it d = 5 and v = 0, and Eq. 7.3 still gives m = 3."""
    cc, r = reports["1-1: parallel & equal"]
    assert r.common == 1 and r.d == 5 and r.redundant == 0 and r.mobility == 3
    f, mom = r.common_wrenches[0, :3], r.common_wrenches[0, 3:]
    p1, p2 = cc.contact_points
    assert np.linalg.norm(np.cross(f, p2 - p1)) < 1e-9 * np.linalg.norm(f) * np.linalg.norm(p2 - p1)
    assert np.allclose(mom, np.cross(p1, f), atol=1e-9)
    for name in ("1-1: parallel & unequal", "1-1: skew", "2-2: parallel & equal"):
        assert reports[name][1].common == 0


# ------------------------------------------------------------------------------------------
# screws: reciprocity, free motions, descriptions
# ------------------------------------------------------------------------------------------
@pytest.mark.parametrize("case", THESIS_CASES, ids=IDS)
def test_reciprocity_of_pencils_with_limb_joints(case):
    cc = it.contact_case(case[0], **case[1])
    r = cc.mobility()
    for i, (p, s) in enumerate(zip(cc.contact_points, cc.spoke_directions)):
        W = it.limb_constraint_wrenches(p, s)
        T = it.limb_joint_twists(p, s)
        assert np.linalg.matrix_rank(W) == 2 and np.linalg.matrix_rank(T) == 4
        for w in np.vstack([W, r.wrenches[2 * i:2 * i + 2]]):
            for t in T:
                assert abs(it.reciprocal_product(w, t)) < 1e-12
        # the pencil is all of the reciprocal system: 2 + 4 = 6 and forces are perpendicular to s
        assert np.allclose(r.wrenches[2 * i:2 * i + 2, :3] @ s, 0, atol=1e-15)


@pytest.mark.parametrize("case", THESIS_CASES, ids=IDS)
def test_motions_are_free(case):
    cc = it.contact_case(case[0], **case[1])
    r = cc.mobility()
    if r.mobility == 0:
        assert r.twist_array.shape == (0, 6)
        return
    assert np.linalg.matrix_rank(r.twist_array, tol=1e-8) == r.mobility
    for tw, scr in zip(r.twist_array, r.twists):
        assert np.allclose(tw, scr.twist())
        for w in r.wrenches:
            assert abs(it.reciprocal_product(w, tw)) < 1e-12 * max(1.0, np.abs(tw).max())


@pytest.mark.parametrize("case", THESIS_CASES, ids=IDS)
def test_finite_step_violation_separates_continuous_from_instantaneous(case):
    cc = it.contact_case(case[0], **case[1])
    r1 = cc.mobility(step=1e-3)
    r2 = cc.mobility(step=5e-4)
    for cm, v1, v2 in zip(r1.continuous_mask, r1.violations, r2.violations):
        if cm:
            assert v1 < 1e-13 and v2 < 1e-13
        else:                                   # grows at second order in the step
            assert v1 > 1e-2 * 1e-6
            assert 3.5 < v1 / v2 < 4.5


def test_motion_descriptions_and_axes(reports):
    cc, r = reports["1-1: parallel & unequal"]
    assert "translation along the (parallel) contacting spokes" in r.motions[0]
    assert "pivot line through P1 and P2" in r.motions[1]
    assert np.allclose(r.twists[0].direction, -cc.spoke_directions[0]) or \
        np.allclose(r.twists[0].direction, cc.spoke_directions[0])

    cc, r = reports["1-1: parallel & equal"]
    inst = [m for m, c in zip(r.motions, r.continuous_mask) if not c]
    assert len(inst) == 1 and "normal to the plane of the axle and the spokes" in inst[0]
    scr = r.twists[2]
    assert scr.kind == "rotation" and abs(abs(scr.direction @ np.cross([1, 0, 0],
                                                                      cc.spoke_directions[0])) - 1) < 1e-9

    cc, r = reports["2-2: parallel & equal"]
    scr = r.twists[0]
    assert scr.kind == "rotation" and np.allclose(np.abs(scr.direction), [1, 0, 0], atol=1e-9)
    for p, s in zip(cc.contact_points, cc.spoke_directions):      # axis lies in every pencil plane
        assert abs((scr.point - p) @ s) < 1e-9
    assert "pencil planes" in r.motions[0]

    cc, r = reports["1-1: skew"]
    assert "pivot line" in r.motions[0] and "pencil planes" in r.motions[1]

    for name in ("1-3: parallel & equal", "1-2: skew"):
        cc, r = reports[name]
        assert "line through the right-wheel contacts" in r.motions[0]
        scr = r.twists[0]
        right = cc.contact_points[[w == "right" for w in cc.wheels]]
        for p in right:
            assert np.linalg.norm(np.cross(p - scr.point, scr.direction)) < 1e-9
        assert scr.pitch == 0.0


def test_fig_7_19_fourth_contact_is_redundant(reports):
    cc, r = reports["fig7.19"]
    assert not cc.coplanar
    first3 = it.mobility(cc.contact_points[:3], cc.spoke_directions[:3])
    assert first3.rank == 6 and r.rank == 6 and r.redundant == 2


def test_flat_cases_are_coplanar(reports):
    for key, (cc, _) in reports.items():
        assert cc.coplanar == (key != "fig7.19"), key


# ------------------------------------------------------------------------------------------
# the DOF depend on the geometry (these fail if the rank is not computed)
# ------------------------------------------------------------------------------------------
def _tilted_three(h, alpha):
    """Lengths of slots 5, 0, 1 reaching a ground line at distance h whose foot of perpendicular
    is alpha from slot 0 (flat ground)."""
    return [h / math.cos(j * math.pi / 3 - alpha) for j in (-1, 0, 1)]


def test_1_3_instantaneous_dof_needs_the_middle_spoke_normal_to_the_ground():
    for alpha, m in ((0.0, 1), (0.05, 0), (-0.1, 0)):
        r3 = _tilted_three(8.0, alpha)
        cc = it.contact_case("1-3: parallel & equal", left=r3[1], right=r3)
        assert cc.coplanar
        assert cc.mobility().mobility == m


def test_1_2_skew_dof_needs_the_axle_parallel_to_the_ground():
    for l0, m in ((10.0, 1), (9.0, 0), (12.0, 0)):
        assert it.contact_case("1-2: skew", left=l0).mobility().mobility == m
    # tilted wheel, axle still parallel to the ground: m = 1 but a screw, not a pure rotation
    r3 = _tilted_three(8.0, 0.1)
    r = it.contact_case("1-2: skew", left=r3[1], right=[r3[0], r3[2]]).mobility()
    assert r.mobility == 1 and r.continuous == 0 and abs(r.twists[0].pitch) > 0.1


def test_equal_versus_unequal_is_decided_by_the_rank():
    assert it.contact_case("2-1: parallel & equal").mobility().mobility == 1
    sig = []
    for eps in (1e-2, 1e-3):
        r = it.contact_case("2-1: parallel & unequal", right=11.0 + eps).mobility()
        assert r.mobility == 0
        sig.append(r.singular_values[-1])
    # the coincident axle-direction lines are the dependency, and they stay coincident to first
    # order: the smallest singular value grows like (length difference)^2, so with the default
    # rtol = 1e-10 a difference below ~1e-4 in (L ~ 11 in) counts as equal
    assert 80 < sig[0] / sig[1] < 120
    assert it.contact_case("2-1: parallel & unequal", right=11.0 + 1e-5).mobility().mobility == 1
    assert it.contact_case("2-1: parallel & unequal", right=11.0 + 1e-5).mobility(
        rtol=1e-14).mobility == 0
    r = it.contact_case("1-1: parallel & unequal", left=12.0, right=12.0 + 1e-4).mobility()
    assert r.mobility == 2 and r.rank == 4


# ------------------------------------------------------------------------------------------
# finite motions: Figs. 7.8 / 7.12 and Eqs. 7.12-7.14, 7.17
# ------------------------------------------------------------------------------------------
def _circumcentre(H, A, B):
    M = np.array([A - H, B - H])
    rhs = 0.5 * np.array([(A - H) @ (A - H), (B - H) @ (B - H)])
    # solve in the wheel plane (x fixed)
    yz = np.linalg.solve(M[:, 1:], rhs)
    return H + np.r_[0.0, yz]


def test_2_2_parallel_equal_hub_circle_and_eq_7_13():
    cc = it.contact_case("2-2: parallel & equal")
    r = cc.mobility()
    P, S = cc.contact_points, cc.spoke_directions
    H = cc.axle[0]
    P1, P2 = P[0], P[1]                               # left wheel, slots 0 and 1
    c = np.linalg.norm(P1 - P2)
    rad = c / math.sqrt(3)
    O = _circumcentre(H, P1, P2)
    assert abs(np.linalg.norm(O - H) - rad) < 1e-12 * c                 # r = c / sqrt 3
    Mid = 0.5 * (P1 + P2)
    assert abs(np.linalg.norm(O - Mid) - c / (2 * math.sqrt(3))) < 1e-12 * c   # a = c / 2 sqrt 3
    Y = (O - Mid) / np.linalg.norm(O - Mid)
    X = (P1 - O - rad * math.cos(-2 * math.pi / 3) * Y) / (rad * math.sin(-2 * math.pi / 3))
    assert abs(X @ Y) < 1e-12 and abs(np.linalg.norm(X) - 1) < 1e-12
    scr = r.twists[0]                 # instantaneous axis through O' (opposite the hub), not O
    assert np.linalg.norm(np.cross(2 * O - H - scr.point, scr.direction)) < 1e-9 * c
    assert np.linalg.norm(np.cross(O - scr.point, scr.direction)) > 0.5 * rad
    poses = it.follow_motion(P, S, r.twist_array[0], 0.02, 25)
    phi0 = math.atan2((H - O) @ X, (H - O) @ Y)
    for R, t in poses:                # the hub goes round O twice as fast as the body turns
        Hn = R @ H + t
        turn = np.linalg.norm(it._rotvec(R))
        assert abs(abs(math.atan2((Hn - O) @ X, (Hn - O) @ Y) - phi0) - 2 * turn) < 1e-9
    r2 = rad * rad
    phis, ls = [], []
    printed_fails = 0
    for R, t in poses:
        Hn = R @ H + t
        assert abs(np.linalg.norm(Hn - O) - rad) < 1e-9 * c                # hub on the circle
        lens = cc.lengths + it.spoke_extensions(P, S, R, t)
        assert np.allclose(lens[:2], lens[2:], atol=1e-9)                   # pairs stay equal
        l1, l2 = lens[0], lens[1]
        assert abs(l1 * l1 + l2 * l2 - l1 * l2 - c * c) < 1e-9 * c * c      # Eq. 7.12
        phi = math.atan2((Hn - O) @ X, (Hn - O) @ Y)
        e1, e2 = it.lengths_from_phi(phi, c)                                 # corrected Eq. 7.13
        assert abs(e1 - l1) < 1e-9 * c and abs(e2 - l2) < 1e-9 * c
        assert abs(it.phi_from_lengths(l1, l2, c) - phi) < 1e-9
        printed = 2 * r2 + r2 * math.sin(phi) + math.sqrt(3) * r2 * math.cos(phi)
        printed_fails += abs(printed - l1 * l1) > 1e-3 * c * c
        phis.append(phi)
        ls.append((l1, l2))
    assert printed_fails == len(poses)                # Eq. 7.13 as printed does not hold
    phis, ls = np.array(phis), np.array(ls)
    assert np.ptp(phis) > 0.3                          # a finite motion really happened
    # Eq. 7.14 (second line with l2-dot): C1 phi' = 2 l1 l1', C2 phi' = 2 l2 l2'
    dphi = np.gradient(phis)
    dl = np.gradient(ls, axis=0)
    C1 = math.sqrt(3) * r2 * np.cos(phis) - r2 * np.sin(phis)
    C2 = -math.sqrt(3) * r2 * np.cos(phis) - r2 * np.sin(phis)
    assert np.allclose((C1 * dphi)[1:-1], (2 * ls[:, 0] * dl[:, 0])[1:-1], rtol=2e-3, atol=1e-3)
    assert np.allclose((C2 * dphi)[1:-1], (2 * ls[:, 1] * dl[:, 1])[1:-1], rtol=2e-3, atol=1e-3)


def test_1_1_skew_eq_7_17_along_the_motion():
    cc = it.contact_case("1-1: skew")
    r = cc.mobility()
    P, S = cc.contact_points, cc.spoke_directions
    la = cc.geometry.axle_length
    e = np.linalg.norm(P[0] - P[1])
    pencil = r.twist_array[[("pencil planes" in m) for m in r.motions].index(True)]
    lens_seen = []
    for R, t in it.follow_motion(P, S, pencil, 0.02, 15):
        d1, d2 = cc.lengths + it.spoke_extensions(P, S, R, t)
        assert abs(d1 * d1 + d2 * d2 - d1 * d2 - (e * e - la * la)) < 1e-8 * e * e
        lens_seen.append(d1)
    assert np.ptp(lens_seen) > 0.5
    # the pivot-line rotation leaves the lengths unchanged
    pivot = r.twist_array[0]
    for R, t in it.follow_motion(P, S, pivot, 0.05, 5):
        assert np.allclose(it.spoke_extensions(P, S, R, t), 0, atol=1e-9)


def test_1_1_parallel_equal_finite_motions():
    cc = it.contact_case("1-1: parallel & equal")
    r = cc.mobility()
    P, S = cc.contact_points, cc.spoke_directions
    for R, t in it.follow_motion(P, S, r.twist_array[0], 0.5, 4):          # along the spokes
        ext = it.spoke_extensions(P, S, R, t)
        assert abs(ext[0] - ext[1]) < 1e-9
    with pytest.raises(ValueError):
        it.follow_motion(P, S, r.twist_array[2], 0.05, 3)                  # omega_z: not finite


def test_instantaneous_only_motion_cannot_be_followed():
    for name in ("1-3: parallel & equal", "1-2: skew"):
        cc = it.contact_case(name)
        r = cc.mobility()
        with pytest.raises(ValueError):
            it.follow_motion(cc.contact_points, cc.spoke_directions, r.twist_array[0], 0.05, 3)


# ------------------------------------------------------------------------------------------
# geometry and nomenclature
# ------------------------------------------------------------------------------------------
def test_body_frame_matches_eqs_9_1_to_9_3():
    theta = 0.5
    cc = it.contact_case("1-1: parallel & unequal", theta=theta)
    Mx = lambda a: np.array([[1, 0, 0], [0, math.cos(a), math.sin(a)],  # noqa: E731
                             [0, -math.sin(a), math.cos(a)]])           # Eq. 9.3 as printed
    left, right = cc.contact_points
    assert np.allclose(right, Mx(theta) @ [8.0, 0, -14.0])               # P1, d1 = 14, +x wheel
    assert np.allclose(left, Mx(theta) @ [-8.0, 0, -10.0])               # P2, d2 = 10
    sk = it.contact_case("1-1: skew", theta=theta)
    assert np.allclose(sk.contact_points[0], Mx(theta - math.pi / 3) @ [-8.0, 0, -10.0])  # Eq. 9.2*
    for c in (cc, sk):
        assert np.allclose(np.linalg.norm(c.spoke_directions, axis=1), 1)
        assert np.allclose(c.contact_points, c.hubs + c.lengths[:, None] * c.spoke_directions)


def test_six_tips_sixty_degrees_apart():
    dirs = np.array([it.spoke_direction(j, 0.3) for j in range(6)])
    for j in range(6):
        assert abs(dirs[j] @ dirs[(j + 1) % 6] - 0.5) < 1e-15
        assert np.allclose(dirs[j], -dirs[(j + 3) % 6])
    with pytest.raises(ValueError, match="rod"):                        # two ends of one rod
        it.ContactCase(it.Geometry(), 0.0, (it.Contact("left", 0, 10.0), it.Contact("left", 3, 10.0),
                                            it.Contact("right", 0, 10.0)))


@pytest.mark.parametrize("name", list(it._STANDARD) + ["2-1: skew", "3-1: parallel & unequal",
                                                       "3-2: parallel & unequal",
                                                       "2-1: parallel & equal"])
def test_name_round_trip(name):
    cn = it.CaseName.parse(name)
    assert str(cn) == name
    assert it.CaseName.parse(str(cn)) == cn
    cc = it.contact_case(name)
    assert cc.name == name and cc.case_name == cn


@pytest.mark.parametrize("text,canon", [
    ("1-1: parallel, equal", "1-1: parallel & equal"),
    ("1-1 parallel and unequal", "1-1: parallel & unequal"),
    ("  2 - 2 :  PARALLEL & EQUAL ", "2-2: parallel & equal"),
    ("1-2:skew", "1-2: skew"),
    ("2-1: parallel / unequal", "2-1: parallel & unequal"),
])
def test_name_spellings(text, canon):
    assert str(it.CaseName.parse(text)) == canon


@pytest.mark.parametrize("bad", ["", "1-1", "1-1: parallel", "1-1: equal", "4-1: skew", "0-2: skew",
                                 "a-b: skew", "1-1: parallel & skew"])
def test_bad_names(bad):
    with pytest.raises(ValueError, match="name"):
        it.CaseName.parse(bad)


def test_name_is_computed_from_geometry():
    g = it.Geometry()
    c = it.ContactCase(g, 0.0, (it.Contact("left", 1, 12.0), it.Contact("right", 1, 12.0)))
    assert c.name == "1-1: parallel & equal"
    c = it.ContactCase(g, 0.0, (it.Contact("left", 1, 12.0), it.Contact("right", 2, 12.0)))
    assert c.name == "1-1: skew"
    c = it.ContactCase(g, 0.0, (it.Contact("left", 0, 12.0), it.Contact("right", 0, 12.0)),
                       phase_offset=0.2)                                # wheels out of phase
    assert c.name == "1-1: skew"
    assert it.contact_case("fig7.19").label == "2-2: parallel & unequal (non-coplanar)"
    assert it.contact_case("2-2: parallel & unequal, non-coplanar").name == "2-2: parallel & unequal"


def test_contact_case_bad_arguments():
    with pytest.raises(ValueError, match="name"):
        it.contact_case("4-4: parallel & equal")
    with pytest.raises(ValueError, match="name"):
        it.contact_case(11)
    with pytest.raises(ValueError, match="left"):
        it.contact_case("1-1: parallel & equal", left=[1.0, 2.0])
    with pytest.raises(ValueError, match="left"):
        it.contact_case("1-1: parallel & equal", left=-3.0)
    with pytest.raises(ValueError, match="right"):
        it.contact_case("1-1: parallel & unequal", right=float("nan"))
    with pytest.raises(ValueError, match="left/right"):                # would be "equal"
        it.contact_case("1-1: parallel & unequal", left=14.0)
    with pytest.raises(ValueError, match="left/right"):
        it.contact_case("fig7.19", right=[13.2, 15.6])                  # that one is flat
    with pytest.raises(ValueError, match="spoke_length"):
        it.contact_case("1-1: parallel & equal", left=30.0, right=30.0)
    with pytest.raises(ValueError, match="separation"):
        it.contact_case("2-2: parallel & equal", separation=90)
    with pytest.raises(ValueError, match="geometry"):
        it.contact_case("1-1: skew", geometry=object())
    with pytest.raises(ValueError, match="axle_length"):
        it.Geometry(axle_length=-1.0)


# ------------------------------------------------------------------------------------------
# bad inputs to mobility()
# ------------------------------------------------------------------------------------------
P2 = np.array([[0.0, 0, -10], [16.0, 0, -10]])
S2 = np.array([[0.0, 0, -1], [0.0, 0, -1]])


@pytest.mark.parametrize("pts,dirs,arg", [
    (P2[:1], S2[:1], "contact_points"),                       # fewer than two contacts
    (np.zeros((0, 3)), np.zeros((0, 3)), "contact_points"),
    (P2, np.array([[0.0, 0, -1], [0, 0, 0]]), "spoke_directions"),   # zero-length direction
    (np.array([[np.nan, 0, -10], [16.0, 0, -10]]), S2, "contact_points"),
    (P2, np.array([[0.0, np.nan, -1], [0, 0, -1]]), "spoke_directions"),
    (np.array([[np.inf, 0, -10], [16.0, 0, -10]]), S2, "contact_points"),
    (P2[:, :2], S2, "contact_points"),                        # wrong shapes
    (P2, S2[:, :2], "spoke_directions"),
    (P2.ravel(), S2, "contact_points"),
    (P2[None], S2, "contact_points"),
    (P2, np.vstack([S2, S2[:1]]), "spoke_directions"),        # k mismatch
    ([["a", "b", "c"], [1, 2, 3]], S2, "contact_points"),
])
def test_mobility_bad_inputs(pts, dirs, arg):
    with pytest.raises(ValueError, match=arg):
        it.mobility(pts, dirs)


def test_mobility_bad_options():
    with pytest.raises(ValueError, match="wheels"):
        it.mobility(P2, S2, wheels=["left"])
    with pytest.raises(ValueError, match="axle"):
        it.mobility(P2, S2, axle=np.zeros(3))
    with pytest.raises(ValueError, match="rtol"):
        it.mobility(P2, S2, rtol=0.5)
    with pytest.raises(ValueError, match="step"):
        it.mobility(P2, S2, step=0.0)


def test_directions_are_normalised_and_labels_optional():
    r = it.mobility(P2, 7.0 * S2)
    assert r.mobility == 3 and r.continuous == 2
    assert all(isinstance(m, str) and m for m in r.motions)


# ------------------------------------------------------------------------------------------
# properties (hypothesis)
# ------------------------------------------------------------------------------------------
lengths = st.floats(min_value=4.0, max_value=20.0, allow_nan=False)
SETTINGS = settings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.too_slow])


def _random_rotation(a, b, c):
    def rz(x):
        return np.array([[math.cos(x), -math.sin(x), 0], [math.sin(x), math.cos(x), 0], [0, 0, 1]])

    def ry(x):
        return np.array([[math.cos(x), 0, math.sin(x)], [0, 1, 0], [-math.sin(x), 0, math.cos(x)]])
    return rz(a) @ ry(b) @ rz(c)


@SETTINGS
@given(l1=lengths, l2=lengths, theta=st.floats(-math.pi, math.pi))
def test_property_1_1_parallel(l1, l2, theta):
    if abs(l1 - l2) < 1e-6:
        l2 = l1
    name = "1-1: parallel & equal" if l1 == l2 else "1-1: parallel & unequal"
    r = it.contact_case(name, left=l1, right=l2, theta=theta).mobility()
    assert (r.mobility, r.continuous) == ((3, 2) if l1 == l2 else (2, 2))


@SETTINGS
@given(l1=lengths, l2=lengths, k=st.floats(0.5, 1.15), sep=st.sampled_from([60, 120]))
def test_property_2_2(l1, l2, k, sep):
    if abs(k - 1) < 1e-3:
        k = 1.0
    name = "2-2: parallel & equal" if k == 1.0 else "2-2: parallel & unequal"
    cc = it.contact_case(name, left=[l1, l2], right=[k * l1, k * l2], separation=sep)
    assert cc.coplanar
    r = cc.mobility()
    assert (r.mobility, r.continuous) == ((1, 1) if k == 1.0 else (0, 0))


@SETTINGS
@given(a=st.floats(-3, 3), b=st.floats(-3, 3), c=st.floats(-3, 3),
       t=st.lists(st.floats(-50, 50), min_size=3, max_size=3), scale=st.floats(0.01, 100),
       idx=st.integers(0, len(THESIS_CASES) - 1), perm_seed=st.integers(0, 1000))
def test_property_invariance_under_rigid_motion_scale_and_order(a, b, c, t, scale, idx, perm_seed):
    name, kw = THESIS_CASES[idx][:2]
    cc = it.contact_case(name, **kw)
    ref = cc.mobility()
    R = _random_rotation(a, b, c)
    perm = np.random.default_rng(perm_seed).permutation(len(cc.contacts))
    P = (scale * cc.contact_points @ R.T + np.array(t))[perm]
    S = (cc.spoke_directions @ R.T)[perm]
    r = it.mobility(P, S)
    assert (r.rank, r.mobility, r.continuous, r.common, r.redundant) == \
        (ref.rank, ref.mobility, ref.continuous, ref.common, ref.redundant)
    for w in r.wrenches:
        for tw in r.twist_array:
            assert abs(it.reciprocal_product(w, tw)) < 1e-10 * max(1.0, np.abs(tw).max())


@SETTINGS
@given(l=st.lists(lengths, min_size=4, max_size=4), bump=st.floats(0.3, 3.0))
def test_property_non_coplanar_four_contacts_are_rigid(l, bump):
    """Sec. 7.4: most cases with four non-coplanar contacts have zero DOF."""
    cc = it.contact_case("2-2: parallel & unequal", left=l[:2], right=[l[2], l[3] + bump]) \
        if abs(l[0] - l[2]) > 1e-3 else None
    if cc is None or cc.coplanar:
        return
    assert cc.mobility().mobility == 0


def test_module_imports_without_sympy_scipy_or_the_derivation():
    """The runtime module needs numpy and the compiled core only (docs/architecture.md: the runtime is thin)."""
    import subprocess
    import sys
    code = ("import sys\n"
            "for name in ('sympy', 'scipy', 'jinja2', 'mpmath', 'derive'):\n"
            "    sys.modules[name] = None\n"
            "from parloco_gen import _impass_topology as it\n"
            "print(it.contact_case('2-2: parallel & equal').mobility().mobility)\n"
            "bad = [m for m in sys.modules if m.split('.')[0] in ('sympy', 'scipy', 'jinja2')\n"
            "       and sys.modules[m] is not None]\n"
            "assert not bad, bad")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         cwd=__import__("os").path.dirname(__file__))
    assert out.returncode == 0, out.stderr
    assert out.stdout.strip() == "1"
