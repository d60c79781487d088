"""Pictures (parloco_gen.plot): rendered headless to PNG, and the drawn geometry read back from
the artists and compared with the numbers the solvers compute."""
import dataclasses
import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import matplotlib

matplotlib.use("Agg")  # headless, forced here only (the package never chooses a backend)
import matplotlib.image  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402

from parloco_gen import impass, plot, strider  # noqa: E402
from parloco_gen.thesis_examples import (  # noqa: E402
    EQ_9_12_JOINTS,
    EQ_9_12_SPOKE_DIFFERENCE,
    EQ_9_12_TANGENT_POINTS,
    EQ_9_33,
    EQ_9_33_JOINTS,
    IMPASS_PRECISION,
    TABLE_3_1,
    TABLE_3_2,
    TABLE_3_4_STABLE,
    TABLE_3_4_UNSENSED,
    TABLE_9_2,
    TABLE_9_2_FEASIBLE,
    TABLE_9_3,
    TABLE_9_3_FEASIBLE,
)

import strider_constructions as build  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]


@pytest.fixture(autouse=True)
def _close_figures():
    yield
    plt.close("all")


@pytest.fixture(scope="module")
def table_3_3():
    pose = strider.body_pose(TABLE_3_1["roll"], TABLE_3_1["pitch"], TABLE_3_1["yaw"],
                             TABLE_3_1["position"])
    return pose, strider.inverse_displacement(pose, TABLE_3_2, knee="down")


@pytest.fixture(scope="module")
def table_3_4(table_3_3):
    _, joints = table_3_3
    feet = np.array(TABLE_3_2)
    sides = [np.linalg.norm(feet[i] - feet[(i + 1) % 3]) for i in range(3)]
    sensed = np.ones((3, 3), dtype=bool)
    for leg, joint in TABLE_3_4_UNSENSED:
        sensed[leg, joint] = False
    return strider.forward_displacement(joints, sensed, base_sides=sides)


@pytest.fixture(scope="module")
def fig_5_23():
    """The level tripod stance of Fig. 5.23 (flexure and knee actuated): Case 5b."""
    feet = [[0.716 * math.cos(a), 0.716 * math.sin(a), 0.0]
            for a in (0.0, 2 * math.pi / 3, 4 * math.pi / 3)]
    pose = strider.body_pose(0.0, 0.0, 0.0, [0.0, 0.0, 1.6])
    joints = strider.inverse_displacement(pose, feet)
    return pose, joints, strider.singularity(joints, build.FLEXURE_AND_KNEE)


def lines(ax, gid):
    return [line for line in ax.lines if line.get_gid() == gid]


def line_points(ax, gid) -> np.ndarray:
    (line,) = lines(ax, gid)
    return np.column_stack(line.get_data_3d())


def assert_rendered(figure, path: Path, min_fraction=0.01):
    """The PNG exists, is not tiny, and has enough pixels that are not background."""
    figure.savefig(path, dpi=45)
    assert path.stat().st_size > 5_000
    image = matplotlib.image.imread(path)[..., :3]
    drawn = np.any(image < 0.9, axis=-1)  # background is white
    assert drawn.mean() > min_fraction, f"only {drawn.mean():.3%} of the pixels are drawn"
    return image


def to_body(pose, points):
    return (np.asarray(points) - pose[:3, 3]) @ pose[:3, :3]


# ---- the package never imports matplotlib unless a picture is asked for ------------------

def test_importing_the_package_and_plot_does_not_import_matplotlib():
    code = ("import sys, parloco_gen, parloco_gen.strider, parloco_gen.plot, parloco_gen.cli\n"
            "assert 'matplotlib' not in sys.modules, 'matplotlib imported'\nprint('ok')")
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert result.returncode == 0, result.stderr
    import ast

    for path in (ROOT / "src" / "parloco_gen").glob("*.py"):
        if path.name == "plot.py":
            continue
        for node in ast.parse(path.read_text()).body:  # module level: imported on import
            names = ([a.name for a in node.names] if isinstance(node, ast.Import) else
                     [node.module or ""] if isinstance(node, ast.ImportFrom) else [])
            assert not any(n.split(".")[0] == "matplotlib" for n in names), path.name


# ---- plot.strider -------------------------------------------------------------------------

def test_strider_draws_the_computed_geometry(table_3_3, tmp_path):
    pose, joints = table_3_3
    ax = plot.strider(pose, joints)
    assert ax.name == "3d"
    feet = strider.feet_from_joints(joints, pose)
    np.testing.assert_allclose(line_points(ax, "feet"), feet, rtol=0, atol=1e-12)
    np.testing.assert_allclose(feet, TABLE_3_2, atol=1e-12)  # Table 3.2, at the markers
    frames = pose @ strider.leg_frames(joints)
    origins = frames[:, :, :3, 3]
    for leg in range(3):
        name = f"leg{leg + 1}"
        np.testing.assert_allclose(line_points(ax, f"{name}_pelvis"), origins[leg, 1:3], atol=1e-12)
        np.testing.assert_allclose(line_points(ax, f"{name}_thigh"), origins[leg, 2:4], atol=1e-12)
        np.testing.assert_allclose(line_points(ax, f"{name}_shank"), origins[leg, 3:5], atol=1e-12)
        np.testing.assert_allclose(line_points(ax, f"{name}_shank")[-1], feet[leg], atol=1e-12)
        assert not lines(ax, f"{name}_hip")  # L1 = 0 on the prototype
        # link lengths as drawn: pelvis L2, thigh L3, shank L4
        for gid, length in (("pelvis", 0.0935), ("thigh", 0.5), ("shank", 1.3)):
            p = line_points(ax, f"{name}_{gid}")
            assert np.linalg.norm(p[1] - p[0]) == pytest.approx(length, abs=1e-12)
    body = line_points(ax, "body")
    np.testing.assert_allclose(body, np.vstack([origins[:, 0], origins[:1, 0]]), atol=1e-12)
    np.testing.assert_allclose(to_body(pose, body[:3])[:, 2], 0.0, atol=1e-12)  # in z_B = 0
    np.testing.assert_allclose(np.linalg.norm(to_body(pose, body[:3]), axis=1), 0.0935, atol=1e-12)
    np.testing.assert_allclose(line_points(ax, "base"), np.vstack([feet, feet[:1]]), atol=1e-12)
    ground = line_points(ax, "ground")
    np.testing.assert_array_equal(ground[:, 2], 0.0)
    assert np.all(ground[:, :2].min(axis=0) < feet[:, :2].min(axis=0))
    assert np.all(ground[:, :2].max(axis=0) > feet[:, :2].max(axis=0))
    assert [c.get_gid() for c in ax.collections] == ["body_face", "ground_face"]
    assert not [line for line in ax.lines if (line.get_gid() or "").startswith("frame")]
    assert_rendered(ax.figure, tmp_path / "strider.png")


def test_strider_frames_and_given_axes(table_3_3, tmp_path):
    pose, joints = table_3_3
    figure = plt.figure()
    given = figure.add_subplot(projection="3d")
    ax = plot.strider(pose, joints, ax=given, frames=True)
    assert ax is given
    names = ("abductor", "rotator", "flexure", "knee", "foot")
    for gid in ["frame_global", "frame_body"] + [f"frame_leg{i}_{n}" for i in (1, 2, 3)
                                                  for n in names]:
        assert len(lines(ax, gid)) == 3, gid
    body = lines(ax, "frame_body")
    for column, line in enumerate(body):
        points = np.column_stack(line.get_data_3d())
        np.testing.assert_allclose(points[0], pose[:3, 3], atol=1e-12)
        direction = (points[1] - points[0]) / np.linalg.norm(points[1] - points[0])
        np.testing.assert_allclose(direction, pose[:3, column], atol=1e-12)
        assert line.get_color() == ("red", "green", "blue")[column]
    foot_frame = np.column_stack(lines(ax, "frame_leg2_foot")[0].get_data_3d())
    np.testing.assert_allclose(foot_frame[0], strider.feet_from_joints(joints, pose)[1], atol=1e-12)
    assert_rendered(figure, tmp_path / "frames.png")


def test_strider_other_geometry(table_3_3):
    pose, _ = table_3_3
    geometry = strider.Geometry(L1=0.05, L3=0.6, L4=1.2)
    joints = strider.inverse_displacement(pose, TABLE_3_2, geometry)
    ax = plot.strider(pose, joints, geometry)
    np.testing.assert_allclose(line_points(ax, "feet"), TABLE_3_2, atol=1e-12)
    hip = line_points(ax, "leg1_hip")
    assert np.linalg.norm(hip[1] - hip[0]) == pytest.approx(0.05, abs=1e-12)


@pytest.mark.parametrize("pose, joints, match", [
    (np.full((4, 4), np.nan), np.zeros((3, 3)), "pose"),
    (np.eye(3), np.zeros((3, 3)), "pose"),
    (np.stack([np.eye(4)] * 2), np.zeros((3, 3)), "pose"),
    (2.0 * np.eye(4), np.zeros((3, 3)), "pose"),
    (np.eye(4), np.zeros((3, 2)), "joints"),
    (np.eye(4), [[0, 0, np.nan], [0, 0, 0], [0, 0, 0]], "joints"),
    (np.eye(4), np.zeros((2, 3, 3)), "joints"),
    (np.eye(4), "abc", "joints"),
])
def test_strider_bad_input_names_the_argument(pose, joints, match):
    with pytest.raises(ValueError, match=match):
        plot.strider(pose, joints)


def test_strider_rejects_a_2d_axes_and_a_wrong_geometry(table_3_3):
    pose, joints = table_3_3
    with pytest.raises(ValueError, match="ax"):
        plot.strider(pose, joints, ax=plt.figure().add_subplot())
    with pytest.raises(ValueError, match="geometry"):
        plot.strider(pose, joints, geometry={"L3": 0.5})


# ---- plot.strider_solutions ---------------------------------------------------------------

def test_strider_solutions_table_3_4(table_3_4, tmp_path):
    result = table_3_4
    figure = plot.strider_solutions(result)
    axes = [ax for ax in figure.axes if ax.name == "3d"]
    assert len(axes) == len(result.solutions) == 6
    assert [s.stable for s in result.solutions].count(True) == TABLE_3_4_STABLE.count(True) == 2
    limits = {(ax.get_xlim(), ax.get_ylim(), ax.get_zlim()) for ax in axes}
    assert len(limits) == 1  # one scale for all
    for k, (ax, solution) in enumerate(zip(axes, result.solutions)):
        np.testing.assert_allclose(line_points(ax, "feet"), solution.feet, rtol=0, atol=1e-12)
        np.testing.assert_allclose(line_points(ax, "feet"),
                                   strider.feet_from_joints(solution.joints, solution.pose),
                                   rtol=0, atol=1e-15)
        shank = line_points(ax, "leg3_shank")
        np.testing.assert_allclose(shank[-1], solution.feet[2], atol=1e-12)
        title = ax.get_title()
        assert title.startswith(f"Solution {k + 1}: ")
        assert ("unstable" not in title) == solution.stable
        assert f"residual {solution.residual:.1e} m" in title
        colour = ax.title.get_color()
        assert colour == (plot.STABLE_COLOUR if solution.stable else plot.UNSTABLE_COLOUR)
        face = [c for c in ax.collections if c.get_gid() == "body_face"][0]
        np.testing.assert_allclose(face.get_facecolor()[0][:3],
                                   matplotlib.colors.to_rgb(colour), atol=1e-12)
        # the FK base frame: the feet in z = 0, which is the ground drawn
        np.testing.assert_array_equal(line_points(ax, "ground")[:, 2], 0.0)
    assert "6 real of 16" in figure._suptitle.get_text()
    assert_rendered(figure, tmp_path / "solutions.png")


def test_strider_solutions_other_grids_and_no_solution(table_3_4, tmp_path):
    figure = plot.strider_solutions(table_3_4, ncols=2)
    assert figure.axes[0].get_subplotspec().get_gridspec().get_geometry() == (3, 2)
    one = dataclasses.replace(table_3_4, solutions=table_3_4.solutions[2:3])
    assert len(plot.strider_solutions(one).axes) == 1
    none = dataclasses.replace(table_3_4, solutions=[])
    figure = plot.strider_solutions(none)
    assert [ax.name for ax in figure.axes] == ["rectilinear"]
    assert "no real solution" in figure.axes[0].texts[0].get_text()
    assert_rendered(figure, tmp_path / "none.png", min_fraction=0.001)


def test_strider_solutions_bad_input(table_3_4):
    with pytest.raises(ValueError, match="fk_result"):
        plot.strider_solutions(table_3_4.solutions)
    with pytest.raises(ValueError, match="geometry"):
        plot.strider_solutions(table_3_4, geometry=strider.Geometry(L4=1.2))
    with pytest.raises(ValueError, match="ncols"):
        plot.strider_solutions(table_3_4, ncols=0)
    assert plt.get_fignums() == []  # the failed figure is not left open


# ---- plot.singularity ---------------------------------------------------------------------

def assert_screws_drawn(ax, report, joints, pose=np.eye(4)):
    J_x, _ = strider.jacobians(joints)
    for leg, joint in report.active:
        row = J_x[3 * (leg - 1) + joint - 2]
        name = {2: "rotator", 3: "flexure", 4: "knee"}[joint]
        points = to_body(pose, line_points(ax, f"screw_leg{leg}_{name}"))
        direction = (points[1] - points[0]) / np.linalg.norm(points[1] - points[0])
        np.testing.assert_allclose(abs(direction @ row[3:]), 1.0, atol=1e-12)
        for p in points:  # on the line: p x Sr = Sor (Eq. 4.7-4.9's Plücker form)
            np.testing.assert_allclose(np.cross(p, row[3:]), row[:3], atol=1e-12)
        # through the point nearest the body origin, Sr x Sor, at the segment's middle
        np.testing.assert_allclose(points.mean(axis=0), np.cross(row[3:], row[:3]), atol=1e-12)
    screws = [line for line in ax.lines if (line.get_gid() or "").startswith("screw")]
    assert len(screws) == len(report.active)


def test_singularity_fig_5_23(fig_5_23, tmp_path):
    pose, joints, report = fig_5_23
    assert (report.rank, report.variety) == (5, "5b")
    ax = plot.singularity(report, joints)  # body frame
    assert_screws_drawn(ax, report, joints)
    axis = line_points(ax, "free_twist0")
    direction = (axis[1] - axis[0]) / np.linalg.norm(axis[1] - axis[0])
    np.testing.assert_allclose(abs(direction[2]), 1.0, atol=1e-9)  # the body z axis ...
    np.testing.assert_allclose(axis.mean(axis=0), report.screw_axes[0].point, atol=1e-12)
    np.testing.assert_allclose(np.cross(axis[0], direction), 0.0, atol=1e-9)  # ... through B
    assert "Case 5b" in ax.get_title() and "fix" in ax.get_title()
    assert not lines(ax, "ground")  # body frame: no ground
    np.testing.assert_allclose(line_points(ax, "feet"), strider.leg_frames(joints)[:, 4, :3, 3],
                               atol=1e-12)
    assert_rendered(ax.figure, tmp_path / "fig_5_23.png")


def test_singularity_in_the_global_frame(fig_5_23, tmp_path):
    pose, joints, report = fig_5_23
    ax = plot.singularity(report, joints, pose=pose, length=3.0)
    assert_screws_drawn(ax, report, joints, pose)
    np.testing.assert_allclose(line_points(ax, "feet"), strider.feet_from_joints(joints, pose),
                               atol=1e-12)
    np.testing.assert_array_equal(line_points(ax, "ground")[:, 2], 0.0)
    axis = line_points(ax, "free_twist0")
    assert np.linalg.norm(axis[1] - axis[0]) == pytest.approx(3.0, abs=1e-12)
    np.testing.assert_allclose(axis[:, :2], 0.0, atol=1e-9)  # vertical through the body centre
    assert_rendered(ax.figure, tmp_path / "global.png")


def test_singularity_case_4d_axis_off_the_origin():
    joints, active = build.case_4d()
    report = strider.singularity(joints, active)
    ax = plot.singularity(report, joints)
    assert_screws_drawn(ax, report, joints)
    (axis,) = report.screw_axes
    points = line_points(ax, "free_twist0")
    np.testing.assert_allclose(points.mean(axis=0), axis.point, atol=1e-12)
    direction = (points[1] - points[0]) / np.linalg.norm(points[1] - points[0])
    np.testing.assert_allclose(direction, axis.direction, atol=1e-12)
    names = {2: "rotator", 3: "flexure", 4: "knee"}
    circuit = {f"screw_leg{leg}_{names[joint]}" for leg, joint in report.circuit}
    for line in ax.lines:
        if (line.get_gid() or "").startswith("screw"):
            assert (line.get_linewidth() > 2) == (line.get_gid() in circuit)


def test_singularity_without_joints_and_a_translation(fig_5_23, tmp_path):
    _, _, report = fig_5_23
    ax = plot.singularity(report)
    assert {line.get_gid() for line in ax.lines} == {"free_twist0"}
    translation = dataclasses.replace(report, screw_axes=[
        strider.ScrewAxis(None, np.array([1.0, 0.0, 0.0]), math.inf)])
    ax = plot.singularity(translation, length=2.0)
    np.testing.assert_allclose(line_points(ax, "free_twist0"), [[0, 0, 0], [1, 0, 0]], atol=1e-15)
    regular = strider.singularity(fig_5_23[1], build.ALL_JOINTS)
    ax = plot.singularity(regular, fig_5_23[1])
    assert not [l for l in ax.lines if (l.get_gid() or "").startswith("free")]
    assert ax.get_title() == "rank 6 of 6"
    assert_rendered(ax.figure, tmp_path / "regular.png")


def test_singularity_bad_input(fig_5_23, table_3_3):
    pose, joints, report = fig_5_23
    with pytest.raises(ValueError, match="report"):
        plot.singularity(joints)
    with pytest.raises(ValueError, match="joints"):
        plot.singularity(report, table_3_3[1])  # not the report's configuration
    with pytest.raises(ValueError, match="joints"):
        plot.singularity(report, np.zeros(3))
    with pytest.raises(ValueError, match="pose"):
        plot.singularity(report, joints, pose=np.zeros((4, 4)))
    with pytest.raises(ValueError, match="length"):
        plot.singularity(report, joints, length=-1.0)
    with pytest.raises(ValueError, match="geometry"):
        plot.singularity(report, joints, geometry="prototype")


# ---- examples/make_pictures.py and the committed README picture --------------------------

def _load_example():
    import importlib.util

    spec = importlib.util.spec_from_file_location("make_pictures",
                                                  ROOT / "examples" / "make_pictures.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_make_pictures_writes_the_readme_picture(tmp_path, capsys):
    example = _load_example()
    result = example.table_3_4_result()
    assert [s.stable for s in result.solutions] == list(TABLE_3_4_STABLE)  # thesis numbering
    (path,) = example.main(["--out", str(tmp_path)])
    assert path.name == "strider_table_3_4.png" and "wrote" in capsys.readouterr().out
    image = matplotlib.image.imread(path)[..., :3]
    assert np.any(image < 0.9, axis=-1).mean() > 0.02
    committed = ROOT / "docs" / "img" / "strider_table_3_4.png"
    assert committed.is_file() and committed.stat().st_size < 300_000
    assert matplotlib.image.imread(committed).shape == matplotlib.image.imread(path).shape


# ---- plot.two_two_range (Figs. 7.9-7.11) --------------------------------------------------

C = 10.0
LONGEST = 2 * C / math.sqrt(3)


def brute_force_pieces(c, l_min, l_max, n=240_001):
    """Pieces of phi in [-120, 120] deg with both lengths in range, by dense sampling of the
    geometry itself: the hub on its circle, the lengths as distances to P1 and P2."""
    r, a = c / math.sqrt(3), c / (2 * math.sqrt(3))
    phi = np.linspace(-2 * math.pi / 3, 2 * math.pi / 3, n)
    hub = np.column_stack([r * np.sin(phi), a + r * np.cos(phi)])
    l1 = np.linalg.norm(hub - [-c / 2, 0.0], axis=1)
    l2 = np.linalg.norm(hub - [c / 2, 0.0], axis=1)
    ok = (l1 >= l_min) & (l1 <= l_max) & (l2 >= l_min) & (l2 <= l_max)
    starts = np.flatnonzero(np.diff(np.concatenate([[0], ok.astype(int)])) == 1)
    ends = np.flatnonzero(np.diff(np.concatenate([ok.astype(int), [0]])) == -1)
    return [(phi[s], phi[e]) for s, e in zip(starts, ends)], phi[1] - phi[0]


@pytest.mark.parametrize("l_min, l_max, kind, pieces", [
    (3.0, 12.0, "continuous", 1),            # l_max >= 2c/sqrt3 = 11.547
    (0.0, LONGEST, "continuous", 1),         # the whole arc, both ends (a zero spoke) included
    (1.0, 10.5, "three pieces", 3),          # c <= l_max < 2c/sqrt3, l_min small
    (6.0, 10.5, "continuous", 1),            # ... with l_min too long for the outer pieces
    (3.0, 9.0, "empty", 0),                  # l_max < c (Fig. 7.11a)
    (10.5, 11.0, "empty", 0),                # l_min > c (Fig. 7.11b)
])
def test_two_two_range_pieces_and_geometry(l_min, l_max, kind, pieces, tmp_path):
    figure = plot.two_two_range(C, l_min, l_max)
    left, right = figure.axes
    assert kind in right.get_title()
    ranges = sorted((l for l in left.lines if (l.get_gid() or "").startswith("range")),
                    key=lambda l: l.get_gid())
    arcs = sorted((l for l in right.lines if (l.get_gid() or "").startswith("arc")),
                  key=lambda l: l.get_gid())
    assert len(ranges) == len(arcs) == pieces
    expected, step = brute_force_pieces(C, l_min, l_max)
    assert len(expected) == pieces
    r, a = C / math.sqrt(3), C / (2 * math.sqrt(3))
    for k, (piece, arc) in enumerate(zip(ranges, arcs)):
        l1, l2 = piece.get_xdata(), piece.get_ydata()
        np.testing.assert_allclose(l1**2 + l2**2 - l1 * l2, C**2, rtol=1e-12)  # Eq. 7.12
        assert np.all((l1 >= l_min - 1e-12) & (l1 <= l_max + 1e-12))
        assert np.all((l2 >= l_min - 1e-12) & (l2 <= l_max + 1e-12))
        x, y = arc.get_xdata(), arc.get_ydata()
        np.testing.assert_allclose(np.hypot(x, y - a), r, rtol=1e-12)  # on the hub's circle
        # the same configurations in both panels: l1 = |H P1|, l2 = |H P2|
        np.testing.assert_allclose(np.hypot(x + C / 2, y), l1, rtol=1e-12, atol=1e-12)
        np.testing.assert_allclose(np.hypot(x - C / 2, y), l2, rtol=1e-12, atol=1e-12)
        phi = np.arctan2(x, y - a)
        assert phi[0] == pytest.approx(expected[k][0], abs=step)
        assert phi[-1] == pytest.approx(expected[k][1], abs=step)
    ellipse = left.lines[0]
    assert ellipse.get_gid() == "ellipse"
    e1, e2 = ellipse.get_xdata(), ellipse.get_ydata()
    np.testing.assert_allclose(e1**2 + e2**2 - e1 * e2, C**2, rtol=1e-12)
    assert e1.min() < 0 < e1.max()  # the whole ellipse, semi-major sqrt2 c along l1 = l2
    assert np.max(np.hypot(e1, e2)) == pytest.approx(math.sqrt(2) * C, rel=1e-4)
    marks = (("C1", (C, C)), ("C2", (LONGEST, LONGEST / 2)), ("C3", (LONGEST / 2, LONGEST)))
    for name, point in marks:
        (line,) = [l for l in left.lines if l.get_gid() == name]
        np.testing.assert_allclose([line.get_xdata()[0], line.get_ydata()[0]], point, rtol=1e-15)
    assert_rendered(figure, tmp_path / "two_two.png")


def test_two_two_range_the_thesis_bounds():
    # docs/errata.md: continuous iff l_max >= 2c/sqrt3 (printed c/sqrt3), empty iff l_max < c or
    # l_min > c; just below and above each bound.
    def kind(l_min, l_max):
        return plot.two_two_range(C, l_min, l_max).axes[1].get_title().splitlines()[0]

    assert kind(0.5, LONGEST * (1 + 1e-9)) == "φ: continuous"
    assert kind(0.5, LONGEST * (1 - 1e-6)) == "φ: three pieces"
    assert kind(0.5, C / math.sqrt(3)) == "φ: empty"  # the printed bound c/sqrt3 < c
    assert kind(0.5, C * (1 - 1e-9)) == "φ: empty"
    assert kind(C * (1 + 1e-9), 2 * C) == "φ: empty"
    assert kind(C * (1 - 1e-6), 2 * C) == "φ: continuous"
    plt.close("all")


@pytest.mark.parametrize("args, match", [
    ((0.0, 1.0, 2.0), "c"), ((-1.0, 1.0, 2.0), "c"), ((np.nan, 1.0, 2.0), "c"),
    ((10.0, -1.0, 2.0), "l_min"), ((10.0, 1.0, np.inf), "l_max"), ((10.0, "a", 2.0), "l_min"),
    ((10.0, 5.0, 4.0), "l_max"),
])
def test_two_two_range_bad_input(args, match):
    with pytest.raises(ValueError, match=match):
        plot.two_two_range(*args)


# ---- `parloco strider ... --plot` draws with these functions ------------------------------

@pytest.mark.parametrize("command", ["ik", "fk", "singularity"])
def test_cli_plot(command, tmp_path, capsys):
    import shlex

    from parloco_gen import cli
    from parloco_gen._cli_strider import EXAMPLES

    argv = shlex.split(EXAMPLES[command])[1:] + ["--plot", str(tmp_path / "out.png")]
    if command == "fk":  # another robot of the family: the legs must be drawn with its geometry
        geometry = strider.Geometry(L3=0.55, L4=1.25)
        pose = strider.body_pose(0.1, 0.05, 0.0, [0.0, 0.0, 1.6])
        joints = strider.inverse_displacement(pose, TABLE_3_2, geometry)
        feet = np.asarray(TABLE_3_2)
        sides = [float(np.linalg.norm(feet[i] - feet[(i + 1) % 3])) for i in range(3)]
        argv = (["strider", "fk", "--joints", *map(repr, joints.ravel().tolist()), "--unsensed",
                 "21", "32", "43", "--base-sides", *map(repr, sides), "--geometry", "L3=0.55",
                 "--geometry", "L4=1.25", "--plot", str(tmp_path / "out.png")])
    assert cli.main(argv) == 0
    assert "wrote" in capsys.readouterr().err
    image = matplotlib.image.imread(tmp_path / "out.png")[..., :3]
    assert np.any(image < 0.9, axis=-1).mean() > 0.01


@pytest.mark.parametrize("argv", [
    "impass fk --degrees --joints 30 5 8",
    "impass fk --joints 0.1 10 10 --contact skew --geometry axle_length=15",
    "impass ik --target h24=-3 --target h34=10 --spoke-difference -2",
    "impass ik --target h14=9.434 --target h24=-4.109 --contact skew --contact-distance 20.3",
])
def test_cli_impass_plot(argv, tmp_path, capsys):
    from parloco_gen import cli

    code = cli.main(argv.split() + ["--plot", str(tmp_path / "out.png")])
    assert code == 0, capsys.readouterr()
    assert "wrote" in capsys.readouterr().err
    image = matplotlib.image.imread(tmp_path / "out.png")[..., :3]
    assert np.any(image < 0.9, axis=-1).mean() > 0.01


# ---- plot.impass and plot.impass_solutions (Figs. 9.4-9.6) --------------------------------

@pytest.fixture(scope="module")
def eq_9_12():
    return impass.forward_kinematics(*EQ_9_12_JOINTS)


def test_impass_eq_9_12(eq_9_12, tmp_path):
    geometry = impass.Geometry()
    ax = plot.impass(EQ_9_12_JOINTS, frames=True)
    pose = eq_9_12.pose
    tips = line_points(ax, "contacts")
    np.testing.assert_allclose(tips, eq_9_12.spoke_tips @ pose[:3, :3].T + pose[:3, 3],
                               atol=1e-12)
    np.testing.assert_allclose(tips[1], 0.0, atol=1e-12)  # the ground frame's origin is P2
    np.testing.assert_allclose(tips[0], [eq_9_12.contact_distance, 0.0, 0.0], atol=1e-12)
    p3 = line_points(ax, "tail_contact")[0]
    np.testing.assert_allclose(p3, pose[:3, :3] @ eq_9_12.tail_contact + pose[:3, 3], atol=1e-12)
    assert p3[2] == pytest.approx(0.0, abs=1e-12)  # the tail touches the ground
    physical, upper = EQ_9_12_TANGENT_POINTS  # Sec. 9.3.1, printed to 3 decimals
    np.testing.assert_allclose(to_body(pose, [p3])[0], physical, atol=IMPASS_PRECISION)
    alternate = to_body(pose, line_points(ax, "alternate_contact"))[0]
    np.testing.assert_allclose(alternate, upper, atol=IMPASS_PRECISION)
    centre = line_points(ax, "tail_bar")[1]
    np.testing.assert_allclose(to_body(pose, [centre])[0], geometry.tail_center, atol=1e-12)
    assert centre[2] == pytest.approx(geometry.tail_radius, abs=1e-9)  # tangent: R above ground
    assert np.linalg.norm(p3 - centre) == pytest.approx(geometry.tail_radius, abs=1e-9)
    hubs = line_points(ax, "axle")
    assert np.linalg.norm(hubs[0] - hubs[1]) == pytest.approx(geometry.axle_length, abs=1e-12)
    for wheel, (tip, length) in enumerate(zip(tips, EQ_9_12_JOINTS[1:]), start=1):
        spoke = line_points(ax, f"wheel{wheel}_spoke0")  # the contacting spoke, far end -> tip
        np.testing.assert_allclose(spoke[1], tip, atol=1e-12)
        assert np.linalg.norm(spoke[1] - spoke[0]) == pytest.approx(geometry.spoke_length,
                                                                    abs=1e-12)
        assert np.linalg.norm(tip - hubs[wheel - 1]) == pytest.approx(length, abs=1e-12)
        directions = []
        for k in range(3):
            seg = line_points(ax, f"wheel{wheel}_spoke{k}")
            direction = (seg[1] - seg[0]) / np.linalg.norm(seg[1] - seg[0])
            offset = hubs[wheel - 1] - seg[0]
            # through the hub
            np.testing.assert_allclose(np.cross(offset, direction), 0.0, atol=1e-12)
            assert direction @ (hubs[0] - hubs[1]) == pytest.approx(0.0, abs=1e-12)
            directions.append(direction)
        for k in range(3):  # three spokes 60 deg apart
            assert abs(directions[k] @ directions[(k + 1) % 3]) == pytest.approx(0.5, abs=1e-12)
    np.testing.assert_allclose(line_points(ax, "support"), np.vstack([tips, [p3], tips[:1]]),
                               atol=1e-12)
    np.testing.assert_array_equal(line_points(ax, "ground")[:, 2], 0.0)
    assert len(lines(ax, "frame_ground")) == len(lines(ax, "frame_body")) == 3
    assert [c.get_gid() for c in ax.collections if c.get_gid()] == ["body_face", "tail_sphere",
                                                                    "ground_face"]
    assert_rendered(ax.figure, tmp_path / "fig_9_4.png")


def test_impass_inputs_agree(eq_9_12):
    drawn = []
    for given in (EQ_9_12_JOINTS, eq_9_12, eq_9_12.pose):
        extra = {"spoke_difference": EQ_9_12_SPOKE_DIFFERENCE} if np.shape(given) == (4, 4) else {}
        ax = plot.impass(given, **extra)
        drawn.append({line.get_gid(): np.column_stack(line.get_data_3d()) for line in ax.lines})
    for other in drawn[1:]:
        assert other.keys() == drawn[0].keys()
        for gid in other:
            np.testing.assert_allclose(other[gid], drawn[0][gid], atol=1e-9, err_msg=gid)


def test_impass_skew_contact(tmp_path):
    result = impass.forward_kinematics(*EQ_9_33_JOINTS, contact="skew")
    ax = plot.impass(result)
    tips = line_points(ax, "contacts")
    np.testing.assert_allclose(tips[:, 2], 0.0, atol=1e-12)
    assert np.linalg.norm(tips[0] - tips[1]) == pytest.approx(result.contact_distance, abs=1e-12)
    one = np.diff(line_points(ax, "wheel1_spoke0"), axis=0)[0]
    two = np.diff(line_points(ax, "wheel2_spoke0"), axis=0)[0]
    cosine = one @ two / (np.linalg.norm(one) * np.linalg.norm(two))
    assert cosine == pytest.approx(0.5, abs=1e-12)  # the contacting spokes are 60 deg apart
    np.testing.assert_allclose(result.pose[:3], EQ_9_33, atol=IMPASS_PRECISION)  # Eq. 9.33
    with pytest.raises(ValueError, match="contact"):
        plot.impass(result, contact="parallel")
    with pytest.raises(ValueError, match="contact"):
        plot.impass(impass.Solution(0.5, 14.0, 10.0, result.virtual_joints, result.pose,
                                    result.tail_contact, 0, "virtual_serial"), contact="parallel")
    assert_rendered(ax.figure, tmp_path / "skew.png")


@pytest.mark.parametrize("given, kwargs, match", [
    ((0.5, 14.0), {}, "pose_or_joints"),
    ((0.5, np.nan, 10.0), {}, "pose_or_joints"),
    ("abc", {}, "pose_or_joints"),
    (np.eye(4), {}, "spoke_difference"),
    (EQ_9_12_JOINTS, {"contact": "diagonal"}, "contact"),
    (EQ_9_12_JOINTS, {"geometry": "Table 9.1"}, "geometry"),
])
def test_impass_bad_input(given, kwargs, match):
    with pytest.raises(ValueError, match=match):
        plot.impass(given, **kwargs)


def test_impass_pose_not_reached(eq_9_12):
    moved = eq_9_12.pose.copy()
    moved[2, 3] += 1.0  # lifted off the ground: no configuration of the case has this pose
    with pytest.raises(ValueError, match="pose_or_joints"):
        plot.impass(moved, spoke_difference=EQ_9_12_SPOKE_DIFFERENCE)


@pytest.mark.parametrize("method", ["forward_model", "virtual_serial"])
def test_impass_solutions_table_9_2(method, eq_9_12, tmp_path):
    solutions = impass.inverse_kinematics({"h14": eq_9_12.pose[0, 3], "h24": eq_9_12.pose[1, 3]},
                                          spoke_difference=EQ_9_12_SPOKE_DIFFERENCE, method=method)
    assert len(solutions) == len(TABLE_9_2) == 4
    figure = plot.impass_solutions(solutions)
    axes = [ax for ax in figure.axes if ax.name == "3d"]
    assert len(axes) == 4
    for k, (ax, solution) in enumerate(zip(axes, solutions)):
        tips = line_points(ax, "contacts")
        np.testing.assert_allclose(tips[:, 2], 0.0, atol=1e-9)
        p3 = line_points(ax, "tail_contact")[0]
        np.testing.assert_allclose(p3, solution.pose[:3, :3] @ solution.tail_contact
                                   + solution.pose[:3, 3], atol=1e-12)
        assert p3[2] == pytest.approx(0.0, abs=1e-9)
        title = ax.get_title()
        assert title.startswith(f"Solution {k + 1}: ")
        assert ("infeasible" not in title) == solution.feasible
        assert f"θ = {solution.theta:.3f}" in title
        colour = plot.STABLE_COLOUR if solution.feasible else plot.UNSTABLE_COLOUR
        assert ax.title.get_color() == colour
    feasible = [s for s in solutions if s.feasible]
    assert len(feasible) == len(TABLE_9_2_FEASIBLE) == 1  # "only one feasible solution"
    printed_theta = TABLE_9_2[TABLE_9_2_FEASIBLE[0]][0]
    assert feasible[0].theta == pytest.approx(printed_theta, abs=IMPASS_PRECISION)
    assert_rendered(figure, tmp_path / f"table_9_2_{method}.png")


def test_impass_solutions_table_9_3(eq_9_12):
    # y_b specified (h12, h22 of the unrounded Eq. 9.12): eight solutions, some with spokes
    # pushed through the hub (d < 0), two feasible (Sec. 9.3.2)
    solutions = impass.inverse_kinematics({"h12": eq_9_12.pose[0, 1], "h22": eq_9_12.pose[1, 1]},
                                          spoke_difference=EQ_9_12_SPOKE_DIFFERENCE,
                                          method="forward_model")
    assert len(solutions) == len(TABLE_9_3) == 8
    figure = plot.impass_solutions(solutions)
    axes = [ax for ax in figure.axes if ax.name == "3d"]
    assert len(axes) == 8
    assert sum(ax.title.get_color() == plot.STABLE_COLOUR for ax in axes) == len(TABLE_9_3_FEASIBLE)
    for ax, solution in zip(axes, solutions):
        hubs, tips = line_points(ax, "axle"), line_points(ax, "contacts")
        np.testing.assert_allclose(tips[:, 2], 0.0, atol=1e-9)
        for wheel, d in enumerate((solution.d1, solution.d2)):
            spoke = line_points(ax, f"wheel{wheel + 1}_spoke0")
            np.testing.assert_allclose(spoke[1], tips[wheel], atol=1e-12)
            np.testing.assert_allclose(np.linalg.norm(tips[wheel] - hubs[wheel]), abs(d), atol=1e-9)
        if not solution.checks["spokes_in_range"]:
            assert "spokes" in ax.get_title()


def test_impass_solutions_bad_input_and_empty(eq_9_12):
    with pytest.raises(ValueError, match="ik_solutions"):
        plot.impass_solutions([eq_9_12])
    result = impass.forward_kinematics(0.5, 14.0, 10.0, contact="skew")
    skew = impass.inverse_kinematics({"h14": result.pose[0, 3], "h24": result.pose[1, 3]},
                                     contact="skew", contact_distance=result.contact_distance)
    assert skew
    with pytest.raises(ValueError, match="contact"):
        plot.impass_solutions(skew, contact="parallel")
    assert plt.get_fignums() == []  # the failed figure is not left open
    figure = plot.impass_solutions(skew, contact="skew")
    assert len([ax for ax in figure.axes if ax.name == "3d"]) == len(skew)
    assert any(s.feasible for s in skew)
    figure = plot.impass_solutions([])
    assert "no solution" in figure.axes[0].texts[0].get_text()
