"""3D pictures of STriDER and IMPASS configurations, as the thesis draws them (matplotlib).

Optional: needs the ``plot`` extra (``pip install 'parloco_gen[plot]'``). matplotlib is
imported inside the functions, so importing this module (or the rest of the package) never
imports it; no backend is chosen here (use ``matplotlib.use("Agg")`` for headless rendering).

Every function returns the matplotlib object it drew on (an ``Axes`` or a ``Figure``); nothing
is shown or saved. Artists carry a ``gid`` (``artist.get_gid()``) naming what they draw, so
scripts and tests can read the drawn geometry back:

``strider``
    lines (``Line3D``, read back with ``get_data_3d()``): ``"body"`` (the closed triangle
    through the three abductor points), ``"leg{i}_hip"``, ``"leg{i}_pelvis"``,
    ``"leg{i}_thigh"``, ``"leg{i}_shank"`` (i = 1, 2, 3; the hip link abductor -> rotator base
    is drawn only when L1 > 0), ``"feet"`` (markers at ``strider.feet_from_joints``),
    ``"base"`` (the closed triangle P1 P2 P3), ``"ground"`` (the outline of a patch of the
    z = 0 plane of the global frame); the filled faces ``"body_face"`` and ``"ground_face"``
    (``Poly3DCollection``); with ``frames=True`` ``"frame_global"``,
    ``"frame_body"`` and ``"frame_leg{i}_{abductor|rotator|flexure|knee|foot}"``, each a
    triad of three lines (x red, y green, z blue) with that gid.
``singularity``
    ``"screw_leg{i}_{rotator|flexure|knee}"`` per active reciprocal screw,
    ``"free_twist{k}"`` per free twist axis, plus the robot's gids when joints are given.
``impass``, ``impass_solutions``, ``two_two_range``
    listed in their docstrings.

Units follow the inputs (metres for STriDER, the geometry's unit for IMPASS); angles in
radians, as everywhere in parloco_gen.
"""
from __future__ import annotations

import math

import numpy as np

from ._arrays import as_array, require_finite, require_rigid

__all__ = ["strider", "strider_solutions", "singularity", "impass", "impass_solutions",
           "two_two_range", "tracking"]

#: One colour per leg (legs 1, 2, 3), used for the links and their reciprocal screws.
LEG_COLOURS = ("tab:blue", "tab:orange", "tab:purple")
STABLE_COLOUR = "tab:green"
UNSTABLE_COLOUR = "tab:red"
_LINK_FRAMES = ("abductor", "rotator", "flexure", "knee", "foot")
_JOINT_NAMES = {2: "rotator", 3: "flexure", 4: "knee"}


# ---------------------------------------------------------------------------------------
# matplotlib access and small helpers
# ---------------------------------------------------------------------------------------

def _pyplot():
    try:
        import matplotlib.pyplot as plt
    except ImportError as exc:  # pragma: no cover - depends on the installation
        raise ImportError("parloco_gen.plot needs matplotlib: pip install 'parloco_gen[plot]'"
                          ) from exc
    return plt


def _poly3d(*args, **kwargs):
    from mpl_toolkits.mplot3d.art3d import Poly3DCollection

    return Poly3DCollection(*args, **kwargs)


def _axes3d(ax):
    """``ax`` checked to be a 3D Axes, or a new one on a new figure."""
    if ax is None:
        figure = _pyplot().figure(figsize=(6.0, 6.0))
        return figure.add_subplot(projection="3d")
    if getattr(ax, "name", None) != "3d":
        raise ValueError("ax must be a 3D matplotlib Axes (add_subplot(projection='3d')), "
                         f"got {type(ax).__name__}")
    return ax


def _pose(pose, name: str = "pose") -> np.ndarray:
    array = as_array(pose, name, (4, 4))
    if array.ndim != 2:
        raise ValueError(f"{name} must have shape (4, 4) (one pose), got {array.shape}")
    require_rigid(array, name)
    return array


def _joints(joints, name: str = "joints") -> np.ndarray:
    array = as_array(joints, name, (3, 3))
    if array.ndim != 2:
        raise ValueError(f"{name} must have shape (3, 3) (one configuration), got {array.shape}")
    require_finite(array, name)
    return array


def _transform(pose: np.ndarray, points: np.ndarray) -> np.ndarray:
    """Points (..., 3) mapped by the rigid transform pose (4, 4)."""
    return points @ pose[:3, :3].T + pose[:3, 3]


def _polyline(ax, points, gid, **style):
    points = np.asarray(points, dtype=float)
    (line,) = ax.plot(points[:, 0], points[:, 1], points[:, 2], **style)
    line.set_gid(gid)
    return line


def _triad(ax, origin_T, length, gid):
    """A frame's x, y, z axes as red, green, blue lines, all with ``gid``."""
    origin = origin_T[:3, 3]
    for column, colour in enumerate(("red", "green", "blue")):
        tip = origin + length * origin_T[:3, column]
        _polyline(ax, [origin, tip], gid, color=colour, linewidth=1.2)


def _equal_limits(ax, points, margin: float = 0.05):
    """Cube limits around ``points`` (N, 3) and a 1:1:1 box, so lengths look true."""
    points = np.asarray(points, dtype=float).reshape(-1, 3)
    low, high = points.min(axis=0), points.max(axis=0)
    centre = 0.5 * (low + high)
    half = 0.5 * float(np.max(high - low)) * (1.0 + margin)
    half = half if half > 0 else 1.0
    ax.set_xlim(centre[0] - half, centre[0] + half)
    ax.set_ylim(centre[1] - half, centre[1] + half)
    ax.set_zlim(centre[2] - half, centre[2] + half)
    try:
        ax.set_box_aspect((1.0, 1.0, 1.0), zoom=1.1)
    except TypeError:  # pragma: no cover - matplotlib < 3.6 has no zoom
        ax.set_box_aspect((1.0, 1.0, 1.0))
    from matplotlib.ticker import MaxNLocator

    for axis in (ax.xaxis, ax.yaxis, ax.zaxis):
        axis.set_major_locator(MaxNLocator(5))
    ax.tick_params(labelsize=7)


# ---------------------------------------------------------------------------------------
# STriDER
# ---------------------------------------------------------------------------------------

def _strider_points(pose: np.ndarray, joints: np.ndarray, geometry):
    """(global link frames (3, 5, 4, 4), feet (3, 3)) of one configuration."""
    from . import strider as _strider

    frames = pose @ _strider.leg_frames(joints, geometry)  # (3, 5, 4, 4) o_T_k
    feet = _strider.feet_from_joints(joints, pose, geometry)
    return frames, feet


def _draw_strider(ax, pose, joints, geometry, frames=False, ground=True, body_colour="0.35"):
    link_frames, feet = _strider_points(pose, joints, geometry)
    origins = link_frames[:, :, :3, 3]  # (3, 5, 3): abductor, rotator, flexure, knee, foot
    drawn = [origins.reshape(-1, 3), pose[:3, 3][None, :]]

    abductors = origins[:, 0]
    body = _poly3d([abductors], facecolors=body_colour, edgecolors="none", alpha=0.6)
    body.set_gid("body_face")
    ax.add_collection3d(body)
    _polyline(ax, np.vstack([abductors, abductors[:1]]), "body", color="black", linewidth=1.5)

    for leg in range(3):
        colour = LEG_COLOURS[leg]
        o = origins[leg]
        if np.linalg.norm(o[1] - o[0]) > 0.0:
            _polyline(ax, o[0:2], f"leg{leg + 1}_hip", color=colour, linewidth=4.0)
        _polyline(ax, o[1:3], f"leg{leg + 1}_pelvis", color=colour, linewidth=4.0,
                  solid_capstyle="round")
        _polyline(ax, o[2:4], f"leg{leg + 1}_thigh", color=colour, linewidth=3.0, marker="o",
                  markersize=4, markevery=[0])
        _polyline(ax, o[3:5], f"leg{leg + 1}_shank", color=colour, linewidth=2.0, marker="o",
                  markersize=4, markevery=[0])

    _polyline(ax, np.vstack([feet, feet[:1]]), "base", color="black", linewidth=1.0,
              linestyle="--")
    _polyline(ax, feet, "feet", linestyle="none", marker="o", markersize=7,
              markerfacecolor="black", markeredgecolor="white", zorder=5)
    drawn.append(feet)

    size = float(np.max(np.linalg.norm(origins - pose[:3, 3], axis=-1)))
    if ground:
        xy = np.vstack([origins.reshape(-1, 3), pose[:3, 3][None, :]])[:, :2]
        low, high = xy.min(axis=0), xy.max(axis=0)
        pad = 0.15 * max(float(np.max(high - low)), size, 1e-3)
        x0, y0 = low - pad
        x1, y1 = high + pad
        corners = np.array([[x0, y0, 0.0], [x1, y0, 0.0], [x1, y1, 0.0], [x0, y1, 0.0]])
        plane = _poly3d([corners], facecolors="0.85", edgecolors="none", alpha=0.35)
        plane.set_gid("ground_face")
        ax.add_collection3d(plane)
        _polyline(ax, np.vstack([corners, corners[:1]]), "ground", color="0.6", linewidth=0.8)
        drawn.append(corners)

    if frames:
        length = 0.12 * max(size, 1e-3)
        if ground:
            _triad(ax, np.eye(4), length, "frame_global")
            drawn.append(np.zeros((1, 3)))
        _triad(ax, pose, length, "frame_body")
        for leg in range(3):
            for k, name in enumerate(_LINK_FRAMES):
                _triad(ax, link_frames[leg, k], 0.5 * length, f"frame_leg{leg + 1}_{name}")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_zlabel("z [m]")
    return np.vstack(drawn), feet


def strider(pose, joints, geometry=None, ax=None, frames=False):
    """Draw STriDER in triple stance: body, legs, feet, base triangle and ground (Fig. 1.5).

    ``pose``: o_T_b (4, 4); ``joints``: (3, 3), row i = (theta2i, theta3i, theta4i) [rad];
    ``geometry``: :class:`parloco_gen.strider.Geometry` (default: the thesis prototype).
    Draws the body triangle through the three abductor points, each leg as pelvis (rotator
    base -> flexure), thigh (flexure -> knee) and shank (knee -> foot) from
    ``strider.leg_frames`` mapped by ``pose``, the feet at ``strider.feet_from_joints``, the
    base triangle through them and the z = 0 plane of the global frame; ``frames=True`` adds
    RGB triads of the global, body and link frames. ``ax``: a 3D Axes to draw on (default: a
    new figure). Returns the Axes. Raises ValueError naming the argument for wrong shapes,
    NaN/inf, a pose that is not rigid or an ``ax`` that is not 3D.
    """
    pose_array = _pose(pose)
    joints_array = _joints(joints)
    ax = _axes3d(ax)
    points, _ = _draw_strider(ax, pose_array, joints_array, geometry, frames=bool(frames))
    _equal_limits(ax, points)
    return ax


def strider_solutions(fk_result, geometry=None, ncols=None, frames=False):
    """A grid of every real assembly mode of a forward displacement (Figs. 3.1-3.6).

    ``fk_result``: the :class:`parloco_gen.strider.FKResult` of ``strider.forward_displacement``;
    ``geometry``: the Geometry it was computed with (default: the thesis prototype). One 3D
    subplot per solution, in the result's order, in its base frame (origin at the feet's
    centroid, z up from the base plane, which is drawn as the ground); titles give the number,
    "stable" (green) or "unstable" (red) and the residual; all subplots share one scale.
    ``ncols``: columns of the grid (default up to 3). Returns the Figure (with one text
    panel when there is no real solution).

    Raises ValueError when ``fk_result`` is not an FKResult or when the legs drawn with
    ``geometry`` do not reach the result's feet (the wrong geometry).
    """
    from ._strider_fk import FKResult

    if not isinstance(fk_result, FKResult):
        raise ValueError("fk_result must be the FKResult of strider.forward_displacement, got "
                         f"{type(fk_result).__name__}")
    solutions = list(fk_result.solutions)
    count = len(solutions)
    plt = _pyplot()
    if ncols is None:
        ncols = min(3, max(count, 1))
    if not (isinstance(ncols, (int, np.integer)) and ncols >= 1):
        raise ValueError(f"ncols must be a positive integer, got {ncols!r}")
    ncols = int(min(ncols, max(count, 1)))
    nrows = max(1, math.ceil(count / ncols))
    figure = plt.figure(figsize=(4.2 * ncols, 4.6 * nrows))
    header = (f"{fk_result.case} forward displacement: {count} real of {fk_result.total} "
              "solutions")
    figure.suptitle(header)
    if count == 0:
        ax = figure.add_subplot()
        ax.set_axis_off()
        ax.text(0.5, 0.5, f"no real solution\n(closest base-side error "
                f"{fk_result.closest:.3g} m, status {fk_result.status.name})",
                ha="center", va="center", transform=ax.transAxes)
        return figure
    all_points, axes = [], []
    for k, solution in enumerate(solutions):
        ax = figure.add_subplot(nrows, ncols, k + 1, projection="3d")
        colour = STABLE_COLOUR if solution.stable else UNSTABLE_COLOUR
        pose = _pose(solution.pose, f"fk_result.solutions[{k}].pose")
        joints = _joints(solution.joints, f"fk_result.solutions[{k}].joints")
        points, feet = _draw_strider(ax, pose, joints, geometry, frames=frames,
                                     body_colour=colour)
        miss = float(np.max(np.linalg.norm(feet - np.asarray(solution.feet), axis=1)))
        if not miss <= 1e-6 + 10.0 * float(solution.residual):
            plt.close(figure)
            raise ValueError(f"geometry: the legs of solution {k + 1} drawn with this geometry "
                             f"miss fk_result's feet by {miss:.3g} m; pass the Geometry given "
                             "to forward_displacement")
        ax.set_title(f"Solution {k + 1}: {'stable' if solution.stable else 'unstable'}\n"
                     f"residual {solution.residual:.1e} m", color=colour, fontsize=10)
        all_points.append(points)
        axes.append(ax)
    union = np.vstack(all_points)
    for ax in axes:
        _equal_limits(ax, union)
    figure.subplots_adjust(left=0.02, right=0.95, bottom=0.04, top=0.9, wspace=0.12,
                           hspace=0.22)
    return figure


def _singular_values(J_x: np.ndarray, active) -> np.ndarray:
    rows = [3 * (leg - 1) + joint - 2 for leg, joint in active]
    return np.linalg.svd(J_x[rows], compute_uv=False)


def singularity(report, joints=None, geometry=None, pose=None, ax=None, length=None):
    """Draw a singularity report: the active reciprocal screws and the free twist axes
    (Figs. 5.19-5.23).

    ``report``: the :class:`parloco_gen.strider.SingularityReport` of ``strider.singularity``.
    Its geometry is in the body frame. With ``joints`` (the (3, 3) configuration the report
    was computed for) the robot is drawn and each active joint's reciprocal screw (row of
    ``strider.jacobians(joints, geometry)[0]``, Plücker ``[Sor; Sr]``) as a segment of the
    line through its point closest to the body origin, ``Sr x Sor``; without joints only the
    free twist axes are drawn. Each free twist is drawn along its axis (through
    ``ScrewAxis.point``; a translation as an arrow from the body origin). ``pose`` (o_T_b)
    draws everything in the global frame with the ground; by default the picture is in the
    body frame, without ground. ``length``: the segments' length [m] (default: 1.8 times the
    longest leg, L0 + L1 + L2 + L3 + L4). The circuit's lines (``report.circuit``) are drawn
    thicker; the title
    gives the rank, the Case and the fix. Returns the Axes.

    Raises ValueError for a report that is not a SingularityReport, bad joints or pose, or
    joints whose active reciprocal screws do not have the report's singular values.
    """
    from . import strider as _strider
    from ._strider_jacobian import SingularityReport

    if not isinstance(report, SingularityReport):
        raise ValueError("report must be the SingularityReport of strider.singularity, got "
                         f"{type(report).__name__}")
    pose_array = np.eye(4) if pose is None else _pose(pose)
    joints_array = None if joints is None else _joints(joints)
    if length is not None and not (isinstance(length, (int, float)) and math.isfinite(length)
                                   and length > 0):
        raise ValueError(f"length must be a positive number [m], got {length!r}")
    if geometry is not None and not isinstance(geometry, _strider.Geometry):
        raise ValueError("geometry must be a parloco_gen.strider.Geometry, got "
                         f"{type(geometry).__name__}")
    table = (geometry or _strider._DEFAULT_GEOMETRY).per_leg()
    reach = float(np.max(np.sum(table[:, :5], axis=1)))
    half = 0.5 * length if length is not None else 0.9 * reach
    ax = _axes3d(ax)
    drawn = [pose_array[:3, 3][None, :]]

    if joints_array is not None:
        J_x, _ = _strider.jacobians(joints_array, geometry)
        expected = np.asarray(report.singular_values, dtype=float)
        got = _singular_values(J_x, report.active)
        if got.shape != expected.shape or not np.allclose(got, expected, rtol=1e-9,
                                                          atol=1e-12 * max(1.0, got.max())):
            raise ValueError("joints: the active reciprocal screws of these joints do not have "
                             "the report's singular values; pass the joints (and geometry) "
                             "given to strider.singularity")
        points, _ = _draw_strider(ax, pose_array, joints_array, geometry,
                                  ground=pose is not None)
        drawn.append(points)
        circuit = set(report.circuit)
        for leg, joint in report.active:
            row = J_x[3 * (leg - 1) + joint - 2]
            direction, moment = row[3:], row[:3]
            closest = np.cross(direction, moment)  # Sr x Sor: the point nearest the origin
            ends = np.array([closest - half * direction, closest + half * direction])
            ends = _transform(pose_array, ends)
            emphasised = (leg, joint) in circuit
            _polyline(ax, ends, f"screw_leg{leg}_{_JOINT_NAMES[joint]}",
                      color=LEG_COLOURS[leg - 1], linewidth=2.2 if emphasised else 1.1,
                      linestyle="-" if emphasised else "-.", alpha=0.9)
            drawn.append(ends)

    for k, axis in enumerate(report.screw_axes):
        direction = np.asarray(axis.direction, dtype=float)
        if axis.point is None:  # a pure translation: an arrow from the body origin
            ends = np.array([np.zeros(3), half * direction])
            label = "free translation"
            style = dict(marker=">", markevery=[1])
        else:
            point = np.asarray(axis.point, dtype=float)
            ends = np.array([point - half * direction, point + half * direction])
            pitch = 0.0 if abs(axis.pitch) <= 1e-9 * reach else axis.pitch
            label = f"free twist axis (pitch {pitch:.3g} m/rad)"
            style = {}
        ends = _transform(pose_array, ends)
        _polyline(ax, ends, f"free_twist{k}", color="black", linewidth=3.0, linestyle="--",
                  label=label, **style)
        drawn.append(ends)

    title = f"rank {report.rank} of 6"
    if report.variety is not None:
        title += f", Case {report.variety}"
    if report.fix:
        title += f"\nfix: actuate {list(report.fix)}"
    elif report.fix is None:
        title += "\n3-3-3 actuation does not restore rank 6"
    ax.set_title(title, fontsize=10)
    if report.screw_axes:
        ax.legend(loc="upper left", fontsize=8)
    _equal_limits(ax, np.vstack(drawn))
    return ax


# ---------------------------------------------------------------------------------------
# IMPASS: the "2-2: parallel & equal" constraint (Ch. 7)
# ---------------------------------------------------------------------------------------

def two_two_range(c, l_min, l_max, samples=400):
    """The "2-2: parallel & equal" constraint and the effective range of phi (Figs. 7.9-7.11).

    ``c``: the distance P1P2 between the two contacts of a wheel; ``[l_min, l_max]``: the
    spoke length limits (one unit for all three). Left, as Figs. 7.9-7.11: the ellipse
    l1^2 + l2^2 - l1 l2 = c^2 of Eq. 7.12 (dotted; semi-axes sqrt2 c and sqrt(2/3) c along
    l1 = +-l2), its effective segment l1, l2 >= 0 (grey), the square [l_min, l_max]^2 and the
    admissible pieces of the segment inside it (thick), with C1 = (c, c) and
    C2, C3 = (2c/sqrt3, c/sqrt3) and (c/sqrt3, 2c/sqrt3). Right, as Figs. 7.8 and 7.12: the
    wheel's lateral view, the hub's arc |phi| <= 120 deg on its circle (centre O, r = c/sqrt3,
    a = c/(2 sqrt3) above P1P2), the contacts P1, P2 and the admissible arcs of phi (phi = 0
    above O, l1 = l2 = c; Eq. 7.13 in its consistent form); the title says whether the range
    is continuous, in three pieces or empty, with the intervals in degrees. The numbers come
    from the compiled closed forms of the IMPASS topology (``phi_range``,
    ``lengths_from_phi``, ``axle_circle``: Eqs. 7.12-7.13, the bounds corrected as in
    docs/errata.md).

    gids: ``"ellipse"``, ``"effective"``, ``"square"``, ``"range{k}"`` (left),
    ``"hub_circle"``, ``"contacts"``, ``"arc{k}"`` (right), ``"C1"``, ``"C2"``, ``"C3"``.
    Returns the Figure. Raises ValueError for c <= 0, negative, NaN or inf limits, or
    l_max < l_min (naming the argument).
    """
    from . import impass as topology  # the Ch. 6-8 closed forms, re-exported

    if not (isinstance(samples, (int, np.integer)) and samples >= 16):
        raise ValueError(f"samples must be an integer >= 16, got {samples!r}")
    phi_range = topology.phi_range(c, l_min, l_max)  # validates c, l_min, l_max
    chord, low, high = float(c), float(l_min), float(l_max)
    intervals, kind = phi_range.intervals, phi_range.kind
    limit = topology.PHI_LIMIT  # the hub's arc |phi| <= 120 deg
    circle_of_hub = topology.axle_circle(chord)
    r, (o_x, o_y) = circle_of_hub.radius, circle_of_hub.centre
    plt = _pyplot()
    figure, (left, right) = plt.subplots(1, 2, figsize=(10.0, 4.8))

    def piece(lo, hi):
        return np.linspace(lo, hi, max(2, int(samples * (hi - lo) / (2 * limit)) + 2))

    # Left: the ellipse in the (l1, l2) plane.
    t = np.linspace(0.0, 2.0 * math.pi, 2 * samples + 1)
    u, v = math.sqrt(2.0) * chord * np.cos(t), math.sqrt(2.0 / 3.0) * chord * np.sin(t)
    (line,) = left.plot((u + v) / math.sqrt(2.0), (u - v) / math.sqrt(2.0), ":", color="0.5",
                        linewidth=1.0, label="Eq. 7.12")
    line.set_gid("ellipse")
    l1, l2 = topology.lengths_from_phi(np.linspace(-limit, limit, samples + 1), chord)
    (line,) = left.plot(l1, l2, color="0.6", linewidth=1.5, label="l1, l2 >= 0")
    line.set_gid("effective")
    (line,) = left.plot([low, high, high, low, low], [low, low, high, high, low], color="black",
                        linewidth=1.0, label="[l_min, l_max]²")
    line.set_gid("square")
    for k, (lo, hi) in enumerate(intervals):
        a, b = topology.lengths_from_phi(piece(lo, hi), chord)
        (line,) = left.plot(a, b, color=STABLE_COLOUR, linewidth=3.5,
                            label="effective range" if k == 0 else None)
        line.set_gid(f"range{k}")
    for name, (x, y) in (("C1", (chord, chord)), ("C2", (2 * r, r)), ("C3", (r, 2 * r))):
        (line,) = left.plot([x], [y], "o", color="black", markersize=4)
        line.set_gid(name)
        left.annotate(name, (x, y), textcoords="offset points", xytext=(4, 4), fontsize=8)
    left.axhline(0.0, color="0.8", linewidth=0.8)
    left.axvline(0.0, color="0.8", linewidth=0.8)
    left.set_aspect("equal")
    left.set_xlabel("l1")
    left.set_ylabel("l2")
    left.set_title(f"l1² + l2² − l1 l2 = c², c = {chord:.4g}", fontsize=10)
    left.legend(loc="lower left", fontsize=7)

    # Right: the wheel's lateral view in the chord frame of impass.axle_circle: P1 = (-c/2, 0),
    # P2 = (c/2, 0), O = (0, a), the hub at O + r (sin phi, cos phi).
    arc = np.linspace(-limit, limit, samples + 1)
    (line,) = right.plot(o_x + r * np.sin(arc), o_y + r * np.cos(arc), color="0.6", linewidth=1.0)
    line.set_gid("hub_circle")
    below = np.linspace(limit, 2.0 * math.pi - limit, samples // 4 + 1)
    right.plot(o_x + r * np.sin(below), o_y + r * np.cos(below), ":", color="0.6", linewidth=1.0)
    (line,) = right.plot([-chord / 2, chord / 2], [0.0, 0.0], "o", color="black")
    line.set_gid("contacts")
    right.axhline(0.0, color="0.4", linewidth=1.0)
    for label, x in (("P1", -chord / 2), ("P2", chord / 2)):
        right.annotate(label, (x, 0.0), textcoords="offset points", xytext=(-6, -14), fontsize=9)
    right.plot([o_x], [o_y], "+", color="black")
    right.annotate("O", (o_x, o_y), textcoords="offset points", xytext=(4, -10), fontsize=9)
    for k, (lo, hi) in enumerate(intervals):
        angles = piece(lo, hi)
        (line,) = right.plot(o_x + r * np.sin(angles), o_y + r * np.cos(angles),
                             color=STABLE_COLOUR, linewidth=3.5)
        line.set_gid(f"arc{k}")
    hub = circle_of_hub.hub  # phi = 0: the two spokes, both of length c
    for x in (-chord / 2, chord / 2):
        right.plot([x, hub[0]], [0.0, hub[1]], "--", color="0.5", linewidth=0.8)
    right.set_aspect("equal")
    right.set_xlim(-1.2 * r - chord / 2, 1.2 * r + chord / 2)
    right.set_ylim(-0.35 * r, o_y + 1.3 * r)
    pieces = " ∪ ".join(f"[{math.degrees(lo):.1f}°, {math.degrees(hi):.1f}°]"
                        for lo, hi in intervals) or "∅"
    right.set_title(f"φ: {kind}\n{pieces}\nl ∈ [{low:.4g}, {high:.4g}]", fontsize=10)
    right.set_xlabel("along P1P2")
    right.set_ylabel("normal to the ground")
    figure.subplots_adjust(left=0.08, right=0.98, bottom=0.1, top=0.84, wspace=0.28)
    return figure


# ---------------------------------------------------------------------------------------
# IMPASS in "1-1" contact (Ch. 9)
# ---------------------------------------------------------------------------------------

_SPOKES_PER_WHEEL = 3  # each passes through the hub: six half-spokes 60 deg apart (Sec. 6.1)


def _spoke_direction(phase: float) -> np.ndarray:
    """Body-frame direction of the half-spoke at wheel phase ``phase``: Eq. 9.3's matrix as
    printed applied to -z_b, (0, -sin, -cos) (p1 = M(theta) [l_a/2, 0, -d1], Eq. 9.1)."""
    return np.array([0.0, -math.sin(phase), -math.cos(phase)])


def _impass_wheels(joints: np.ndarray, contact: str, geometry):
    """Body-frame hubs (2, 3), spoke tips P1, P2 (2, 3) and the spokes [(gid, end, end,
    contacting)] of both wheels: each spoke is a bar of the spoke length through its hub
    (when 0 <= d <= spoke length), the contacting one with its tip at signed distance d."""
    theta, d1, d2 = (float(v) for v in joints)
    half_axle, total = 0.5 * geometry.axle_length, geometry.spoke_length
    hubs = np.array([[half_axle, 0.0, 0.0], [-half_axle, 0.0, 0.0]])
    # wheel 1 (+x_b) touches at phase theta; wheel 2 at theta (parallel) or theta - pi/3 (skew,
    # Eq. 9.2* as corrected in docs/errata.md)
    phases = (theta, theta if contact == "parallel" else theta - math.pi / 3.0)
    lengths = (d1, d2)
    tips, spokes = [], []
    for wheel in range(2):
        for k in range(_SPOKES_PER_WHEEL):
            direction = _spoke_direction(phases[wheel] + k * math.pi / 3.0)
            if k == 0:  # the contacting spoke: tip at d, the other end spoke_length behind it
                tip = hubs[wheel] + lengths[wheel] * direction
                tips.append(tip)
                ends = (tip - total * direction, tip)
            else:
                half = 0.5 * total * direction
                ends = (hubs[wheel] - half, hubs[wheel] + half)
            spokes.append((f"wheel{wheel + 1}_spoke{k}", ends[0], ends[1], k == 0))
    return hubs, np.array(tips), spokes


def _impass_input(pose_or_joints, contact, geometry, spoke_difference, contact_distance):
    """(pose, joints (3,), tail contact (3,), alternate tail contact or None, contact)."""
    from . import impass as _impass

    if hasattr(pose_or_joints, "pose") and hasattr(pose_or_joints, "tail_contact"):
        item = pose_or_joints  # an impass.ForwardResult or impass.Solution
        own = getattr(item, "contact", None)
        if contact is not None and own is not None and contact != own:
            raise ValueError(f"contact={contact!r} contradicts the result's contact {own!r}")
        contact = contact or own or "parallel"
        pose = _pose(item.pose, "pose_or_joints.pose")
        joints = np.asarray(item.joints, dtype=float)
        tail = np.asarray(item.tail_contact, dtype=float)
        if joints.shape != (3,) or not np.all(np.isfinite(joints)):
            raise ValueError("pose_or_joints.joints must be three finite numbers (theta, d1, d2)")
        if tail.shape != (3,) or not np.all(np.isfinite(tail)):
            raise ValueError("pose_or_joints.tail_contact must be three finite numbers")
        alternate = getattr(item, "alternate", None)
        return pose, joints, tail, None if alternate is None else alternate.tail_contact, contact
    contact = contact or "parallel"
    if contact not in _impass.CONTACTS:
        raise ValueError(f"contact must be one of {sorted(_impass.CONTACTS)}, got {contact!r}")
    try:
        array = np.asarray(pose_or_joints, dtype=float)
    except (TypeError, ValueError):
        raise ValueError("pose_or_joints must be joints (theta, d1, d2), a (4, 4) pose or an "
                         f"impass result, got {pose_or_joints!r}") from None
    if array.shape == (3,):
        require_finite(array, "pose_or_joints")
        result = _impass.forward_kinematics(*array, contact=contact, geometry=geometry)
        return result.pose, array, result.tail_contact, result.alternate.tail_contact, contact
    if array.shape == (4, 4):
        pose = _pose(array, "pose_or_joints")
        joints = _impass.joints_from_pose(pose, contact, geometry, spoke_difference,
                                          contact_distance)
        result = _impass.forward_kinematics(*joints, contact=contact, geometry=geometry)
        for candidate in (result, result.alternate):
            scale = max(1.0, float(np.max(np.abs(candidate.pose[:3, 3]))))
            if np.max(np.abs(candidate.pose - pose)) <= 1e-8 * scale:
                other = result.alternate if candidate is result else result
                return pose, joints, candidate.tail_contact, other.tail_contact, contact
        raise ValueError("pose_or_joints: this pose is not reached by any configuration of the "
                         f"contact case (contact={contact!r}, the given topology constant)")
    raise ValueError("pose_or_joints must be joints (theta, d1, d2) of shape (3,), a pose of "
                     f"shape (4, 4) or an impass result, got shape {array.shape}")


def _draw_impass(ax, pose, joints, tail, alternate, contact, geometry, frames=False,
                 body_colour="0.45"):
    hubs_b, tips_b, segments = _impass_wheels(joints, contact, geometry)
    hubs, tips = _transform(pose, hubs_b), _transform(pose, tips_b)
    scale = max(geometry.spoke_length, geometry.axle_length)
    miss = float(np.max(np.abs(tips[:, 2])))
    if miss > 1e-6 * scale:
        raise ValueError(f"contact: with contact={contact!r} the spoke tips are {miss:.3g} off "
                         "the ground of this pose; pass the contact case the configuration "
                         "was computed for")
    drawn = [hubs, tips]
    for gid, start, end, contacting in segments:
        ends = _transform(pose, np.array([start, end]))
        _polyline(ax, ends, gid, color="tab:blue" if contacting else "0.55",
                  linewidth=3.0 if contacting else 1.5, alpha=1.0 if contacting else 0.6)
        drawn.append(ends)
    # the hubs, as small circles in the wheel planes x_b = +-l_a/2
    angles = np.linspace(0.0, 2.0 * math.pi, 25)
    radius = 0.06 * geometry.spoke_length
    for wheel in range(2):
        ring = np.column_stack([np.full(angles.shape, hubs_b[wheel, 0]), radius * np.cos(angles),
                                radius * np.sin(angles)])
        _polyline(ax, _transform(pose, ring), f"wheel{wheel + 1}_hub", color="black",
                  linewidth=1.5)
    _polyline(ax, hubs, "axle", color="black", linewidth=3.0)

    # the body: a plane behind the axle joined to the tail sphere by a bar (Fig. 6.2)
    center_b = np.asarray(geometry.tail_center, dtype=float)
    width = 0.4 * geometry.axle_length
    rear = 0.45 * center_b[1] if center_b[1] != 0.0 else -0.5 * geometry.axle_length
    plate_b = np.array([[-width, 0.0, 0.0], [width, 0.0, 0.0], [width, rear, 0.0],
                        [-width, rear, 0.0]])
    plate = _transform(pose, plate_b)
    face = _poly3d([plate], facecolors=body_colour, edgecolors="none", alpha=0.5)
    face.set_gid("body_face")
    ax.add_collection3d(face)
    _polyline(ax, np.vstack([plate, plate[:1]]), "body", color="black", linewidth=1.0)
    centre = _transform(pose, center_b)
    _polyline(ax, [0.5 * (plate[2] + plate[3]), centre], "tail_bar", color="black", linewidth=2.0)
    u, v = np.meshgrid(np.linspace(0.0, 2.0 * math.pi, 25), np.linspace(0.0, math.pi, 13))
    sphere_b = center_b + geometry.tail_radius * np.stack(
        [np.cos(u) * np.sin(v), np.sin(u) * np.sin(v), np.cos(v)], axis=-1)
    sphere = _transform(pose, sphere_b)
    surface = ax.plot_surface(sphere[..., 0], sphere[..., 1], sphere[..., 2], color="tab:orange",
                              alpha=0.12, linewidth=0.0, shade=False)
    surface.set_gid("tail_sphere")
    drawn.extend([plate, centre[None, :], sphere.reshape(-1, 3)])

    # contacts: spoke tips P1, P2, the tail's tangent point P3, the support triangle, ground
    p3 = _transform(pose, np.asarray(tail, dtype=float))
    _polyline(ax, tips, "contacts", linestyle="none", marker="o", markersize=7,
              markerfacecolor="black", markeredgecolor="white", zorder=5)
    _polyline(ax, [p3], "tail_contact", linestyle="none", marker="o", markersize=7,
              markerfacecolor="tab:red", markeredgecolor="white", zorder=5)
    if alternate is not None:
        other = _transform(pose, np.asarray(alternate, dtype=float))
        _polyline(ax, [other], "alternate_contact", linestyle="none", marker="o", markersize=6,
                  markerfacecolor="none", markeredgecolor="tab:red")
    support = np.vstack([tips, p3[None, :], tips[:1]])
    _polyline(ax, support, "support", color="black", linewidth=1.0, linestyle="--")
    points = np.vstack(drawn + [p3[None, :]])
    low, high = points[:, :2].min(axis=0), points[:, :2].max(axis=0)
    pad = 0.1 * float(np.max(high - low))
    (x0, y0), (x1, y1) = low - pad, high + pad
    corners = np.array([[x0, y0, 0.0], [x1, y0, 0.0], [x1, y1, 0.0], [x0, y1, 0.0]])
    plane = _poly3d([corners], facecolors="0.85", edgecolors="none", alpha=0.35)
    plane.set_gid("ground_face")
    ax.add_collection3d(plane)
    _polyline(ax, np.vstack([corners, corners[:1]]), "ground", color="0.6", linewidth=0.8)
    if frames:
        length = 0.25 * geometry.axle_length
        _triad(ax, np.eye(4), length, "frame_ground")
        _triad(ax, pose, length, "frame_body")
    for setter, name in ((ax.set_xlabel, "x"), (ax.set_ylabel, "y"), (ax.set_zlabel, "z")):
        setter(name)
    return np.vstack([points, corners]), tips, p3


def impass(pose_or_joints, contact=None, geometry=None, ax=None, frames=False,
           spoke_difference=None, contact_distance=None):
    """Draw IMPASS in "1-1" contact: wheels, spokes, axle, body, tail sphere, ground and the
    tangent point (Figs. 9.4-9.6), in the ground frame of Eq. 9.6 (origin at P2, x toward P1,
    z up).

    ``pose_or_joints``: the actual joints (theta, d1, d2) (forward kinematics gives the pose),
    an ``impass.ForwardResult`` or ``impass.Solution`` (drawn as they are, branch included), or
    a pose o_T_b (4, 4) with the topology constant (``spoke_difference`` for parallel contact,
    ``contact_distance`` for skew) from which Eq. 9.26 gives the joints. ``contact``:
    "parallel" or "skew" (default: the result's, else "parallel"). ``geometry``:
    :class:`parloco_gen.impass.Geometry` (default: Table 9.1).

    Drawn: each wheel's three spokes, bars of the spoke length 60 deg apart through the hub
    (Sec. 6.1; the contacting one in blue with its tip at P1 or P2, d from the hub and its
    other end spoke_length - d beyond; the others centred on the hub, their extension being
    irrelevant to the kinematics), the hubs, the
    axle, the body as a plane behind the axle with a bar to the tail sphere (transparent and
    whole, as Fig. 9.4), the tangent point P3 (red; the other tangent branch's point hollow
    when known), the support triangle P1 P2 P3 and the ground z = 0. ``frames=True`` adds the
    ground and body triads. gids: ``"wheel{w}_spoke{k}"`` (w = 1 the +x_b wheel, k = 0 the
    contacting spoke, drawn from its far end to its tip), ``"wheel{w}_hub"``, ``"axle"``,
    ``"body"``, ``"body_face"``,
    ``"tail_bar"``, ``"tail_sphere"``, ``"contacts"``, ``"tail_contact"``,
    ``"alternate_contact"``, ``"support"``, ``"ground"``, ``"ground_face"``,
    ``"frame_ground"``, ``"frame_body"``. Returns the Axes.

    Raises ValueError naming the argument for bad shapes or NaN, a pose that no configuration
    of the case reaches, or a contact case under which the spoke tips miss the ground.
    """
    from . import impass as _impass

    if geometry is not None and not isinstance(geometry, _impass.Geometry):
        raise ValueError(f"geometry must be a parloco_gen.impass.Geometry, got "
                         f"{type(geometry).__name__}")
    geometry = geometry or _impass.Geometry()
    pose, joints, tail, alternate, contact = _impass_input(
        pose_or_joints, contact, geometry, spoke_difference, contact_distance)
    ax = _axes3d(ax)
    points, _, _ = _draw_impass(ax, pose, joints, tail, alternate, contact, geometry,
                                frames=bool(frames))
    _equal_limits(ax, points)
    return ax


#: The feasibility labels of impass.FLAGS as the titles of impass_solutions name them.
_SHORT_FLAGS = {"physical_branch": "branch", "lower_hemisphere": "hemisphere",
                "spokes_in_range": "spokes", "angles_in_range": "angles"}


def impass_solutions(ik_solutions, contact="parallel", geometry=None, ncols=None):
    """A grid of inverse kinematics solutions (Figs. 9.5, 9.6): one 3D subplot per
    ``impass.Solution`` of ``impass.inverse_kinematics``, titled with its number, "feasible"
    (green) or "infeasible" (red) with the labels of ``impass.FLAGS`` it fails (branch:
    physical_branch, hemisphere: lower_hemisphere, spokes: spokes_in_range, angles:
    angles_in_range), and its joints (theta [rad], d1, d2). ``contact``:
    the case they were computed for. Returns the Figure (a text panel for an empty list).
    Raises ValueError for items that are not solutions or a contact under which their spoke
    tips miss the ground.
    """
    from . import impass as _impass

    solutions = list(ik_solutions) if not isinstance(ik_solutions, (str, bytes)) else None
    if solutions is None or not all(isinstance(s, _impass.Solution) for s in solutions):
        raise ValueError("ik_solutions must be a list of impass.Solution (the result of "
                         "impass.inverse_kinematics)")
    if contact not in _impass.CONTACTS:
        raise ValueError(f"contact must be one of {sorted(_impass.CONTACTS)}, got {contact!r}")
    if geometry is not None and not isinstance(geometry, _impass.Geometry):
        raise ValueError(f"geometry must be a parloco_gen.impass.Geometry, got "
                         f"{type(geometry).__name__}")
    geometry = geometry or _impass.Geometry()
    count = len(solutions)
    if ncols is None:
        ncols = min(4, max(count, 1))
    if not (isinstance(ncols, (int, np.integer)) and ncols >= 1):
        raise ValueError(f"ncols must be a positive integer, got {ncols!r}")
    ncols = int(min(ncols, max(count, 1)))
    nrows = max(1, math.ceil(count / ncols))
    plt = _pyplot()
    figure = plt.figure(figsize=(4.2 * ncols, 4.6 * nrows))
    figure.suptitle(f"IMPASS inverse kinematics ({contact} contact): {count} solutions, "
                    f"{sum(s.feasible for s in solutions)} feasible")
    if count == 0:
        ax = figure.add_subplot()
        ax.set_axis_off()
        ax.text(0.5, 0.5, "no solution", ha="center", va="center", transform=ax.transAxes)
        return figure
    axes, all_points = [], []
    try:
        for k, solution in enumerate(solutions):
            ax = figure.add_subplot(nrows, ncols, k + 1, projection="3d")
            colour = STABLE_COLOUR if solution.feasible else UNSTABLE_COLOUR
            pose, joints, tail, _, _ = _impass_input(solution, contact, geometry, None, None)
            points, _, _ = _draw_impass(ax, pose, joints, tail, None, contact, geometry,
                                        body_colour=colour)
            failed = [_SHORT_FLAGS.get(name, name) for name, ok in solution.checks.items()
                      if not ok]
            status = "feasible" if solution.feasible else f"infeasible ({', '.join(failed)})"
            ax.set_title(f"Solution {k + 1}: {status}\nθ = {solution.theta:.3f}, "
                         f"d1 = {solution.d1:.3f}, d2 = {solution.d2:.3f}", color=colour,
                         fontsize=8)
            axes.append(ax)
            all_points.append(points)
    except ValueError:
        plt.close(figure)
        raise
    union = np.vstack(all_points)
    for ax in axes:
        _equal_limits(ax, union)
    figure.subplots_adjust(left=0.02, right=0.95, bottom=0.04, top=0.88, wspace=0.12,
                           hspace=0.25)
    return figure


# ---------------------------------------------------------------------------------------
# The tracker over time (parloco_gen._tracker, parloco_gen.tracking_scenarios)
# ---------------------------------------------------------------------------------------

def tracking(scores, run, step_us=None, dt: float = 1e-3, title=None):
    """Time series of one tracker run: pose error, sensing case, fault flags and step time.

    ``scores``: the run's :class:`parloco_gen.tracking_scores.TrackingScores` (its per-cycle
    ``position_error_mm`` and ``orientation_error_deg``); ``run``: the
    :class:`parloco_gen._tracker.TrackerRun` (``used``, ``fault_detected``, ``excluded``);
    ``step_us`` (T,) optional C time per step [us] (bench/c_bench_tracker.c); ``dt`` [s].
    Returns the Figure (rows: ``"error"``, ``"case"``, ``"faults"`` and, with ``step_us``,
    ``"time"``: each Axes' gid)."""
    plt = _pyplot()
    used = np.asarray(run.used)
    t = np.arange(used.shape[0]) * dt
    rows = 4 if step_us is not None else 3
    fig, axes = plt.subplots(rows, 1, figsize=(8.0, 1.9 * rows), sharex=True)
    error, case, faults = axes[0], axes[1], axes[2]
    error.set_gid("error")
    error.plot(t, scores.position_error_mm, color="tab:blue", lw=0.8, label="position [mm]")
    twin = error.twinx()
    twin.plot(t, scores.orientation_error_deg, color="tab:orange", lw=0.8, label="orientation [deg]")
    error.set_ylabel("position\nerror [mm]", color="tab:blue")
    twin.set_ylabel("orientation\nerror [deg]", color="tab:orange")
    case.set_gid("case")
    case.step(t, used.sum(axis=1), where="post", color="tab:green", lw=0.9)
    case.set_ylabel("readings\nin use")
    faults.set_gid("faults")
    faults.step(t, np.asarray(run.fault_detected, dtype=float), where="post", color="tab:red", lw=0.8,
                label="fault detected")
    faults.step(t, np.asarray(run.excluded).reshape(len(t), -1).sum(axis=1) * 0.25, where="post",
                color="0.3", lw=0.8, label="excluded readings / 4")
    faults.set_ylabel("faults")
    faults.legend(loc="upper left", fontsize=7, frameon=False)
    if step_us is not None:
        timing = axes[3]
        timing.set_gid("time")
        timing.plot(t, step_us, color="0.2", lw=0.5)
        timing.set_yscale("log")
        timing.set_ylabel("C step [us]")
    axes[-1].set_xlabel("time [s]")
    if title:
        fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    return fig
