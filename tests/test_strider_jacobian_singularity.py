"""Singularities by line geometry and their elimination by redundant actuation (Ch. 5).

Each configuration is constructed geometrically (tests/strider_constructions.py) in the spirit
of Figs. 5.18-5.23; the report's classification is compared with the construction, and every
elimination is verified independently by the rank of the enlarged J_x (numpy SVD).
"""
import math
from itertools import combinations

import numpy as np
import pytest

from parloco_gen import strider
from parloco_gen import _line_geometry as lg

import strider_constructions as build
from strider_constructions import ALL_JOINTS, FLEXURE_AND_KNEE

TOL = 1e-9


def rank_with(joints, active, geometry=None):  # noqa: D103 (numpy SVD, independent of the report)
    J_x, _ = strider.jacobians(joints, geometry)
    mask = strider.active_mask(active, minimum=0).astype(bool)
    sigma = np.linalg.svd(J_x[mask], compute_uv=False)
    return int(np.sum(sigma > TOL * sigma[0]))


def lines_of(joints, pairs, geometry=None):
    J_x, _ = strider.jacobians(joints, geometry)
    feet = strider.feet_from_joints(joints, np.eye(4), geometry)
    return {p: lg.Line.from_row(J_x[3 * (p[0] - 1) + p[1] - 2], feet[p[0] - 1]) for p in pairs}


def axis_passes(axis, point, tolerance=1e-9):
    return np.linalg.norm(np.cross(np.asarray(point) - axis.point, axis.direction)) <= tolerance


def assert_free_twists_are_free(report, joints, active, geometry=None):
    J_x, _ = strider.jacobians(joints, geometry)
    mask = strider.active_mask(active).astype(bool)
    assert report.free_twists.shape == (6 - report.rank, 6)
    np.testing.assert_allclose(J_x[mask] @ report.free_twists.T, 0, atol=1e-12)


def assert_fix_restores_rank(report, joints, geometry=None):
    assert report.fix, "a fix was expected"
    assert rank_with(joints, list(report.active) + report.fix, geometry) == 6
    # and it is the smallest: no smaller set of extra joints works
    passive = [p for p in ALL_JOINTS if p not in report.active]
    for size in range(1, len(report.fix)):
        for extra in combinations(passive, size):
            assert rank_with(joints, list(report.active) + list(extra), geometry) < 6


def test_generic_configuration_is_regular():
    joints = np.array([[0.1, 0.6, -0.8], [-0.2, 0.5, -0.7], [0.3, 0.7, -0.9]])
    report = strider.singularity(joints, FLEXURE_AND_KNEE)
    assert report.rank == 6 and report.variety is None and report.fix == []
    assert report.inverse == [] and report.free_twists.shape == (0, 6) and not report.singular


def test_knees_straight_fig_5_18_inverse_and_fixed_by_all_three_rotators():
    joints = build.straight_knees()
    report = strider.singularity(joints, FLEXURE_AND_KNEE)
    assert report.inverse == [(1, "knee_straight"), (2, "knee_straight"), (3, "knee_straight")]
    # the flexure and knee reciprocal screws of each leg coincide: three Case 1 circuits
    assert report.rank == 3 and report.variety == "1"
    assert [c for c, _ in report.circuits] == [((1, 3), (1, 4)), ((2, 3), (2, 4)), ((3, 3), (3, 4))]
    assert_free_twists_are_free(report, joints, FLEXURE_AND_KNEE)
    # "three orthogonal rotational DOF with the centres at the intersection of the leg lines"
    lines = list(lines_of(joints, [(1, 3), (2, 3), (3, 3)]).values())
    centre = lg.concurrent(lines, 1e-9)
    assert isinstance(centre, np.ndarray)
    for axis in report.screw_axes:
        assert abs(axis.pitch) < 1e-12 and axis_passes(axis, centre)
    # "all three rotator joints have to be actuated"
    assert report.fix == [(1, 2), (2, 2), (3, 2)]
    assert_fix_restores_rank(report, joints)


def test_knee_folded_and_rotator_axis_through_the_foot_eqs_5_1_5_2():
    th4 = -0.8
    # Eq. 5.1: L3 cos th3 + L4 cos(th3 + th4) = 0, the foot on the rotator axis
    th3 = math.atan2(0.5 + 1.3 * math.cos(th4), 1.3 * math.sin(th4))
    assert abs(0.5 * math.cos(th3) + 1.3 * math.cos(th3 + th4)) < 1e-15
    joints = np.array([[0.3, th3, th4], [0.1, 0.6, math.pi], [0.2, 0.7, -0.9]])
    report = strider.singularity(joints, ALL_JOINTS)
    assert report.inverse == [(1, "rotator_axis"), (2, "knee_folded")]
    frames = strider.leg_frames(joints)
    foot, axis_point, axis = frames[0, 4, :3, 3], frames[0, 1, :3, 3], frames[0, 1, :3, 2]
    assert np.linalg.norm(np.cross(foot - axis_point, axis)) < 1e-12
    with pytest.raises(strider.SingularJacobianError) as info:
        strider.joint_rates(np.ones(6), joints)
    assert info.value.joints == [(1, 2), (2, 3), (2, 4)]


def test_case_1_fig_5_19_collinear_along_a_base_side():
    joints = build.case_1()
    report = strider.singularity(joints, FLEXURE_AND_KNEE)
    assert report.rank == 5 and report.variety == "1" and report.circuit == ((1, 3), (2, 3))
    assert report.inverse == []
    lines = lines_of(joints, [(1, 3), (2, 3)])
    feet = strider.feet_from_joints(joints, np.eye(4))
    # the (corrected) vector conditions: P2 x Sr_n1 = Sor_n1 and P1 x Sr_n2 = Sor_n2
    assert lg.passes_through(lines[1, 3], feet[1], 1e-12)
    assert lg.passes_through(lines[2, 3], feet[0], 1e-12)
    assert_free_twists_are_free(report, joints, FLEXURE_AND_KNEE)
    # the free twist: a rotation about the line in the body plane through the two points
    # where leg 3's reciprocal screws pierce it
    (axis,) = report.screw_axes
    assert abs(axis.pitch) < 1e-12 and abs(axis.direction[2]) < 1e-12 and abs(axis.point[2]) < 1e-12
    for line in lines_of(joints, [(3, 3), (3, 4)]).values():
        t = -line.point[2] / line.direction[2]
        assert axis_passes(axis, line.point + t * line.direction)
    # "redundant actuation at any leg can eliminate this singularity"
    assert len(report.fix) == 1
    assert_fix_restores_rank(report, joints)
    for leg in (1, 2, 3):
        assert rank_with(joints, FLEXURE_AND_KNEE + [(leg, 2)]) == 6


def test_case_2b_fig_5_20_flat_pencil():
    joints = build.case_2b()
    report = strider.singularity(joints, FLEXURE_AND_KNEE)
    assert report.rank == 5 and report.variety == "2b"
    assert report.circuit == ((1, 3), (2, 3), (2, 4))
    feet = strider.feet_from_joints(joints, np.eye(4))
    lines = lines_of(joints, report.circuit)
    # Sr_n1 along P1P2 and P2 on the wrench plane X2 of leg 2
    assert np.linalg.norm(np.cross(lines[1, 3].direction, feet[1] - feet[0])) < 1e-12
    assert lg.on_plane(feet[1], lg.wrench_plane(lines[2, 3], lines[2, 4]), 1e-12)
    assert "passes P2" in report.evidence[0]
    assert_free_twists_are_free(report, joints, FLEXURE_AND_KNEE)
    assert_fix_restores_rank(report, joints)


def test_case_3d_fig_5_21_four_coplanar_lines_in_the_body_plane():
    joints = build.case_3d_body_plane()
    report = strider.singularity(joints, FLEXURE_AND_KNEE)
    assert report.rank == 5 and report.variety == "3d"
    assert report.circuit == ((1, 3), (1, 4), (2, 3), (2, 4))
    for line in lines_of(joints, report.circuit).values():
        assert abs(line.direction[2]) < 1e-12 and abs(line.point[2]) < 1e-12
    assert_free_twists_are_free(report, joints, FLEXURE_AND_KNEE)
    assert_fix_restores_rank(report, joints)


def test_case_3d_1_fig_5_12_four_coplanar_lines_in_the_base_plane():
    joints, active, base_normal, feet = build.case_3d_base_plane()
    np.testing.assert_allclose(strider.feet_from_joints(joints, np.eye(4)), feet, atol=1e-12)
    assert np.max(np.abs(feet @ base_normal)) < 1e-12  # the feet span the base plane
    report = strider.singularity(joints, active)
    assert report.rank == 5 and report.variety == "3d"
    assert report.circuit == ((1, 3), (1, 4), (2, 2), (3, 2))
    # the thesis's condition: Sr . N_base = 0 for Lr_n1, Lr_m1, Lr_n2, Lr_n3
    for line in lines_of(joints, report.circuit).values():
        assert abs(line.direction @ base_normal) < 1e-12
    assert report.evidence[0].startswith("Case 3d-1")
    (axis,) = report.screw_axes  # a rotation about a line of the base plane
    assert abs(axis.pitch) < 1e-12 and abs(axis.direction @ base_normal) < 1e-12
    assert abs(axis.point @ base_normal) < 1e-12
    assert_free_twists_are_free(report, joints, active)
    assert_fix_restores_rank(report, joints)


def test_case_3d_2_coincident_wrench_planes_fully_actuated_is_5b():
    """Sec. 5.3: if the two legs with coincident wrench planes are both actuated redundantly,
    their six reciprocal screws still form a Case 5b set (all meet P1P2); leg 3 fixes it."""
    joints = build.case_3d_body_plane()
    report = strider.singularity(joints, FLEXURE_AND_KNEE)
    assert report.evidence[0].startswith("Case 3d-2")
    both = [(leg, joint) for leg in (1, 2) for joint in (2, 3, 4)]
    assert rank_with(joints, both) == 5
    lines = lines_of(joints, both)
    feet = strider.feet_from_joints(joints, np.eye(4))
    side = lg.Line.through(feet[0], feet[1] - feet[0])
    assert max(abs(lg.reciprocal_product(side, l)) for l in lines.values()) < 1e-12
    assert all(rank_with(joints, both + [(3, j)]) == 6 for j in (2, 3, 4))


def test_case_3c_fig_5_11_bundle_not_fixed_by_leg_i():
    joints = build.case_3c()
    report = strider.singularity(joints, FLEXURE_AND_KNEE)
    assert report.rank == 5 and report.variety == "3c"
    assert report.circuit == ((1, 3), (1, 4), (2, 3), (3, 3))
    feet = strider.feet_from_joints(joints, np.eye(4))
    for line in lines_of(joints, report.circuit).values():
        assert lg.passes_through(line, feet[0], 1e-12)  # P1 x Sr = Sor
    # "the redundant actuation of leg i cannot eliminate the singularity"
    assert rank_with(joints, FLEXURE_AND_KNEE + [(1, 2)]) == 5
    assert report.fix and report.fix[0][0] != 1
    assert_fix_restores_rank(report, joints)


def test_case_3b_fig_5_10_two_pencils_sharing_a_base_side():
    joints = build.case_3b()
    report = strider.singularity(joints, FLEXURE_AND_KNEE)
    assert report.rank == 5 and report.variety == "3b"
    assert report.circuit == ((1, 3), (1, 4), (2, 3), (2, 4))
    feet = strider.feet_from_joints(joints, np.eye(4))
    lines = lines_of(joints, report.circuit)
    assert lg.on_plane(feet[1], lg.wrench_plane(lines[1, 3], lines[1, 4]), 1e-12)
    assert lg.on_plane(feet[0], lg.wrench_plane(lines[2, 3], lines[2, 4]), 1e-12)
    assert len(report.fix) == 1  # "3-2-2 actuation will eliminate this singularity"
    assert_fix_restores_rank(report, joints)


def test_case_4d_fig_5_22_under_3_2_1_actuation():
    joints, active = build.case_4d()
    report = strider.singularity(joints, active)
    assert report.rank == 5 and report.variety == "4d"
    assert report.circuit == ((1, 2), (1, 3), (1, 4), (2, 3), (2, 4))
    feet = strider.feet_from_joints(joints, np.eye(4))
    lines = lines_of(joints, active)
    plane_2 = lg.wrench_plane(lines[2, 3], lines[2, 4])
    assert lg.on_plane(feet[0], plane_2, 1e-12)  # P1 lies in the wrench plane of leg 2
    # the free twist: rotation about the line from P1 to where leg 3's screw meets X2
    (axis,) = report.screw_axes
    normal, offset = plane_2
    line_3 = lines[3, 4]
    pierce = line_3.point + (offset - normal @ line_3.point) / (normal @ line_3.direction) * line_3.direction
    assert abs(axis.pitch) < 1e-12 and axis_passes(axis, feet[0]) and axis_passes(axis, pierce)
    assert_free_twists_are_free(report, joints, active)
    assert_fix_restores_rank(report, joints)
    # "redundant actuation at leg 3 can eliminate this singularity": either joint of leg 3
    for joint in (2, 3):
        assert rank_with(joints, active + [(3, joint)]) == 6


@pytest.mark.parametrize("direction", [(0.0, 0.0, 1.0), (0.3, -0.2, 1.0)])
def test_case_5b_fig_5_23_wrench_planes_share_a_line(direction):
    joints = build.case_5b(direction)
    report = strider.singularity(joints, FLEXURE_AND_KNEE)
    assert report.rank == 5 and report.variety == "5b"
    (axis,) = report.screw_axes  # rotation about the common line, through the body centre
    assert abs(axis.pitch) < 1e-12 and axis_passes(axis, np.zeros(3))
    np.testing.assert_allclose(abs(axis.direction @ build.unit(direction)), 1.0, atol=1e-12)
    assert_free_twists_are_free(report, joints, FLEXURE_AND_KNEE)
    # "actuation of any rotator joint will eliminate this singularity"
    assert report.fix == [(1, 2)]
    for leg in (1, 2, 3):
        assert rank_with(joints, FLEXURE_AND_KNEE + [(leg, 2)]) == 6


def test_case_5b_plane_intersection_sign_erratum():
    """With the rotator axes meeting off the body origin the common line misses the origin:
    [N1 x N2; No2 N1 - No1 N2] (Case 4b's form) is that line; Case 5b's printed
    [N1 x N2; No1 N2 - No2 N1] is its mirror image, which meets none of the six screws."""
    geometry = build.concurrent_rotator_geometry()
    joints = build.case_5b((0.2, 0.1, 1.0), geometry)
    report = strider.singularity(joints, FLEXURE_AND_KNEE, geometry)
    assert report.rank == 5 and report.variety == "5b"
    lines = lines_of(joints, FLEXURE_AND_KNEE, geometry)
    planes = [lg.wrench_plane(lines[leg, 3], lines[leg, 4]) for leg in (1, 2, 3)]
    corrected = lg.plane_intersection(planes[0], planes[1])
    printed = lg.plane_intersection(planes[0], planes[1], printed_sign=True)
    assert np.linalg.norm(corrected.moment) > 0.01  # the sign matters here
    assert max(abs(lg.reciprocal_product(corrected, l)) for l in lines.values()) < 1e-12
    assert max(abs(lg.reciprocal_product(printed, l)) for l in lines.values()) > 1e-2
    # the corrected line lies in the third plane and is the free twist's axis
    assert lg.on_plane(corrected.point, planes[2], 1e-12) and abs(corrected.direction @ planes[2][0]) < 1e-12
    (axis,) = report.screw_axes
    assert axis_passes(axis, corrected.point) and abs(abs(axis.direction @ corrected.direction) - 1) < 1e-12
    assert not axis_passes(axis, printed.point, 1e-3)
    assert any("printed sign" in line for line in report.evidence)


# Rotator axes that do not meet (theta1 != 0, L1 != 0): the leg planes share no point, so
# the body origin is not on the wrench planes and the sign of the trace formula matters.
SKEWED = strider.Geometry(L1=0.04, theta1=(0.3, -0.2, 0.1))


def _generic_singular(seed, geometry=SKEWED):
    """A 2-2-2 (flexure and knee) configuration made singular by solving det J_x = 0 for
    theta23 (bisection on every sign change over a grid)."""
    rng = np.random.default_rng(seed)
    mask = strider.active_mask(FLEXURE_AND_KNEE).astype(bool)
    base = np.column_stack([rng.uniform(-0.5, 0.5, 3), rng.uniform(0.4, 1.2, 3),
                            -rng.uniform(0.5, 1.5, 3)])

    def det(t):
        q = base.copy()
        q[2, 0] = t
        return np.linalg.det(strider.jacobians(q, geometry)[0][mask])

    grid = np.linspace(-math.pi, math.pi, 721)
    roots = []
    for a, b in zip(grid, grid[1:]):
        da, db = det(a), det(b)
        if da * db < 0:
            for _ in range(100):
                m = 0.5 * (a + b)
                if da * det(m) <= 0:
                    b = m
                else:
                    a, da = m, det(m)
            q = base.copy()
            q[2, 0] = 0.5 * (a + b)
            roots.append(q)
    return base, roots


def _traces(joints, geometry, printed=False):
    """Case 5a: L_i = X_i ∩ base, the wrench planes' traces on the base plane P1P2P3."""
    feet = strider.feet_from_joints(joints, np.eye(4), geometry)
    lines = lines_of(joints, FLEXURE_AND_KNEE, geometry)
    normal = build.unit(np.cross(feet[1] - feet[0], feet[2] - feet[0]))
    base = (normal, float(normal @ feet[0]))
    return [lg.plane_intersection(lg.wrench_plane(lines[l, 3], lines[l, 4]), base,
                                  printed_sign=printed) for l in (1, 2, 3)], feet, base


def _concurrency_miss(traces):
    point = lg.common_point(traces[0], traces[1])  # ri_12 = [So_L1 x So_L2; S_L2 . So_L1]
    point = point[:3] / point[3]
    return float(np.linalg.norm(np.cross(point, traces[2].direction) - traces[2].moment))


def test_case_5a_generic_singularity_and_its_trace_condition():
    """Sec. 5.3 Case 5a: at a generic singularity the six screws form a general complex and
    the traces L_i of the wrench planes on the base plane meet at one point (the coplanar
    lines of a complex are concurrent); away from it they do not. With the printed sign the
    L_i are the traces mirrored through the body origin: they miss the feet."""
    seen = 0
    for seed in (1, 2, 3):
        base_joints, roots = _generic_singular(seed)
        for joints in roots:
            report = strider.singularity(joints, FLEXURE_AND_KNEE, SKEWED)
            assert report.rank == 5 and report.variety == "5a", report
            seen += 1
            (axis,) = report.screw_axes
            assert abs(axis.pitch) > 1e-6  # a general complex: the free twist is a screw
            traces, feet, base = _traces(joints, SKEWED)
            assert abs(base[1]) > 1e-3  # the base plane misses the body origin
            for trace, foot in zip(traces, feet):
                assert lg.passes_through(trace, foot, 1e-12)
            assert _concurrency_miss(traces) < 1e-9
            printed, _, _ = _traces(joints, SKEWED, printed=True)
            assert min(np.linalg.norm(np.cross(f, t.direction) - t.moment)
                       for f, t in zip(feet, printed)) > 1e-2
            assert any("printed sign" in line for line in report.evidence)
            assert_fix_restores_rank(report, joints, SKEWED)
        assert rank_with(base_joints, FLEXURE_AND_KNEE, SKEWED) == 6
        assert _concurrency_miss(_traces(base_joints, SKEWED)[0]) > 1e-4
    assert seen >= 2


def test_prototype_flexure_knee_singular_when_body_centre_in_the_feet_plane():
    """With the prototype's concurrent rotator axes every flexure-and-knee wrench plane holds
    the body centre, so the traces concur there (Case 5a) whenever the feet plane does."""
    _, roots = _generic_singular(1, geometry=strider.Geometry())
    kinds = set()
    for joints in roots:
        report = strider.singularity(joints, FLEXURE_AND_KNEE)
        kinds.add(report.variety)
        if report.variety == "5a":
            traces, _, base = _traces(joints, None)
            assert abs(base[1]) < 1e-12 and _concurrency_miss(traces) < 1e-9
    assert kinds == {"5a", "5b"}


def test_collinear_feet_even_3_3_3_does_not_restore_rank_6():
    joints, point, direction = build.collinear_feet()
    report = strider.singularity(joints, ALL_JOINTS)
    assert report.rank == 5 and report.fix is None and report.variety == "5b"
    assert "even 3-3-3" in str(report)
    (axis,) = report.screw_axes  # the robot can roll about the line through its feet
    assert abs(axis.pitch) < 1e-12 and axis_passes(axis, point)
    np.testing.assert_allclose(abs(axis.direction @ direction), 1.0, atol=1e-12)


def test_classifier_on_textbook_varieties():
    """The circuit classifier alone, on line sets built directly (no robot)."""
    o, x, y, z = np.zeros(3), np.eye(3)[0], np.eye(3)[1], np.eye(3)[2]
    L = lg.Line.through
    tol, scale = 1e-9, 1.0

    def kind(lines):
        assert lg.rank(np.array([l.plucker() for l in lines]), tol) == len(lines) - 1
        assert lg.minimal_circuits(lines, tol) == [tuple(range(len(lines)))]
        return lg.classify_circuit(lines, tol, scale)

    assert kind([L(o, x), L(2 * x, -x)]) == "1"
    assert kind([L(o, x), L(o, y), L(o, x + y)]) == "2b"
    assert kind([L(o, x), L(o, y), L(o, z), L(o, x + y + z)]) == "3c"
    assert kind([L(o, x), L(y, x + y), L(x, y), L(2 * y, x - y)]) == "3d"
    # two flat pencils (centre 0 in z = 0, centre x in y = 0) sharing the x axis
    assert kind([L(o, x + y), L(o, y), L(x, z), L(x, x + z)]) == "3b"
    # four generators of one family of the hyperboloid x^2 + y^2 - z^2 = 1
    assert kind([L([math.cos(t), math.sin(t), 0], [-math.sin(t), math.cos(t), 1])
                 for t in (0, 1, 2, 3)]) == "3a"
    # lines from the x axis to the skew line {x = 0, z = 1}
    assert kind([L([a, 0, 0], [-a, c, 1]) for a, c in ((0.5, 2), (1, 0.5), (2, -1), (-1, 1),
                                                      (-0.3, 3))]) == "4b"
    # lines in the plane z = 0 or through the origin (a point of it)
    assert kind([L(x, y), L(y, x), L(o, z), L(o, x + z), L(o, y + 2 * z)]) == "4d"
    # all lines meeting the z axis
    assert kind([L([0, 0, h], d) for h, d in ((0, x), (1, y), (2, x + y), (-1, x - y + z),
                                               (3, y + z), (0.5, x + 2 * z))]) == "5b"
    # six lines reciprocal to the pitch-1 screw about z ([w; v] = [z; z]): S_z + (p x S)_z = 0
    general = [L(p, [dx, dy, -(p[0] * dy - p[1] * dx)])
               for p, (dx, dy) in (([1, 0, 0], (0, 1)), ([0, 1, 0], (1, 0.3)), ([1, 1, 0], (1, -1)),
                                   ([2, 0, 1], (0.4, 1)), ([0, 2, -1], (1, 1)), ([1, -1, 2], (2, 1)))]
    assert kind(general) == "5a"


def test_demo_singularity_example(capsys):
    from parloco_gen.cli import _demo_singularity

    assert _demo_singularity()
    out = capsys.readouterr().out
    assert "variety 5b" in out and "rank with the fix: 6" in out
