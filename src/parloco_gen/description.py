"""Robot descriptions: the legs of a robot as data, read from a URDF or the project's TOML.

A robot is a base link and legs; a leg is the chain of three revolute (or continuous) joints
from the base to a foot link, with fixed joints merged. Each leg is kept as a product of
exponentials (Lynch & Park; the model that the leg-class derivations start from)::

    foot(theta) = exp([S1] theta1) exp([S2] theta2) exp([S3] theta3) foot,
    S_i = (w_i, -w_i x q_i),

with w_i the unit axis of joint i and q_i a point on it (the joint frame's origin), both in the
base frame at zero joint angles, and ``foot`` the foot point there too.

Frames and units: the base frame is the base link's own frame (the URDF link frame, or the
``base`` of a TOML description); lengths in metres, angles in radians (a TOML file says which
unit its angles are in; docs/robots.md). Joint angles are the URDF's joint positions, or for a
TOML description the DH joint variables (the DH theta minus the row's offset), so that zero
angles are the configuration at which axes, points and foot are given.

Reading URDF uses yourdfpy (imported on first use: it pulls trimesh, ~1.5 s) without any mesh
access; every problem with a file is one :class:`DescriptionError` naming the leg and the reason.
"""
from __future__ import annotations

import hashlib
import io
import math
import os
from dataclasses import dataclass, field
from typing import Optional, Sequence

import numpy as np

__all__ = ["DescriptionError", "LegDescription", "RobotDescription", "load_urdf",
           "load_description", "DEGENERACY_TOLERANCE"]

DEGENERACY_TOLERANCE = 1e-9
"""Coincident axes and a foot on the last axis are detected to this tolerance: radians for the
angle between consecutive axes, and this times the leg's size (at least 1 m) for distances."""

REVOLUTE_TYPES = ("revolute", "continuous")
_NOT_LEG_TYPES = ("prismatic", "floating", "planar")


class DescriptionError(ValueError):
    """A robot description that cannot be used: ``leg`` names the leg (the foot link; None for a
    problem of the whole file), ``reason`` says what is wrong, ``source`` the file."""

    def __init__(self, reason: str, leg: Optional[str] = None, source: Optional[str] = None):
        self.reason = reason
        self.leg = leg
        self.source = source
        where = f"{source}: " if source else ""
        what = f"leg {leg!r}: " if leg is not None else ""
        super().__init__(f"{where}{what}{reason}")

    def __reduce__(self):  # picklable (multiprocessing) despite the keyword arguments
        return (DescriptionError, (self.reason, self.leg, self.source))


def _frozen_array(value, shape: tuple[int, ...], what: str, leg: str) -> np.ndarray:
    try:
        array = np.array(value, dtype=np.float64)
    except (TypeError, ValueError) as exc:
        raise DescriptionError(f"{what} must be numeric with shape {shape}: {exc}", leg) from None
    if array.shape != shape:
        raise DescriptionError(f"{what} must have shape {shape}, got {array.shape}", leg)
    array.setflags(write=False)
    return array


def _line_distance(point, origin, direction) -> float:
    """Distance of ``point`` from the line through ``origin`` along the unit ``direction``."""
    return float(np.linalg.norm(np.cross(np.asarray(point) - origin, direction)))


def _rotate_about_axes(points, axes, origins, angles):
    """Rodrigues' formula: ``points`` (..., 3) turned by ``angles`` (...) about the lines
    through ``origins`` along the unit ``axes`` (3,) — exp([S] theta) applied to a point."""
    relative = points - origins
    cos, sin = np.cos(angles)[..., None], np.sin(angles)[..., None]
    along = (relative @ axes)[..., None] * axes
    return origins + relative * cos + np.cross(axes, relative) * sin + along * (1.0 - cos)


@dataclass(frozen=True, eq=False)
class LegDescription:
    """One leg: three revolute joints from the base link to a foot, at zero joint angles.

    Fields (base frame = the base link's frame; metres; radians; arrays read-only):

    - ``name``: the foot link's name (the leg's name).
    - ``joint_names``: the three joint names, base to foot.
    - ``axes`` (3, 3): row i = w_i, the unit axis of joint i in the base frame.
    - ``points`` (3, 3): row i = q_i, the origin of joint i's frame, a point on its axis.
    - ``foot`` (3,): the foot point (the foot link's origin).
    - ``limits`` (3, 2) or None: row i = (lower, upper) of joint i. A continuous joint (or a
      TOML joint without limits) has the row (-inf, inf); ``limits`` is None when none of the
      three joints is limited.
    - ``joint_types``: "revolute" (limited) or "continuous" (unlimited) per joint.
    - ``joint_frames`` (3, 4, 4): base_T_joint_i, the pose of joint i's frame (URDF: the child
      link of joint i; TOML: the DH frame whose z is the joint axis).
    - ``foot_frame`` (4, 4): base_T_foot, the foot link's pose.

    Built by :func:`load_urdf` and :func:`load_description`; direct construction checks the
    same things: finite numbers, unit axes, no two consecutive axes on one line, the foot off
    the last axis (to :data:`DEGENERACY_TOLERANCE`), lower <= upper. DescriptionError otherwise.
    """

    name: str
    joint_names: tuple
    axes: np.ndarray
    points: np.ndarray
    foot: np.ndarray
    limits: Optional[np.ndarray] = None
    joint_types: tuple = ("continuous", "continuous", "continuous")
    joint_frames: Optional[np.ndarray] = None
    foot_frame: Optional[np.ndarray] = None

    def __post_init__(self) -> None:
        leg = self.name
        if not isinstance(leg, str) or not leg:
            raise DescriptionError(f"the leg name must be a non-empty string, got {leg!r}", None)
        names = tuple(self.joint_names)
        if len(names) != 3 or not all(isinstance(n, str) and n for n in names):
            raise DescriptionError(f"joint_names must be three non-empty strings, got {names!r}",
                                   leg)
        object.__setattr__(self, "joint_names", names)
        types = tuple(self.joint_types)
        if len(types) != 3 or any(t not in REVOLUTE_TYPES for t in types):
            raise DescriptionError(f"joint_types must be three of {REVOLUTE_TYPES}, got {types!r}",
                                   leg)
        object.__setattr__(self, "joint_types", types)
        axes = _frozen_array(self.axes, (3, 3), "axes", leg)
        points = _frozen_array(self.points, (3, 3), "points", leg)
        foot = _frozen_array(self.foot, (3,), "foot", leg)
        for what, array in (("axes", axes), ("points", points), ("foot", foot)):
            if not np.all(np.isfinite(array)):
                raise DescriptionError(f"{what} contain NaN or inf", leg)
        norms = np.linalg.norm(axes, axis=1)
        if np.any(np.abs(norms - 1.0) > DEGENERACY_TOLERANCE):
            raise DescriptionError(f"axes must be unit vectors, got norms {norms.tolist()}", leg)
        for attribute, array in (("axes", axes), ("points", points), ("foot", foot)):
            object.__setattr__(self, attribute, array)
        if self.limits is not None:
            limits = _frozen_array(self.limits, (3, 2), "limits", leg)
            if np.any(np.isnan(limits)):
                raise DescriptionError("limits contain NaN", leg)
            for i in range(3):
                if not limits[i, 0] <= limits[i, 1]:
                    raise DescriptionError(
                        f"joint {names[i]!r}: lower limit {float(limits[i, 0])!r} is above the "
                        f"upper limit {float(limits[i, 1])!r}", leg)
            object.__setattr__(self, "limits", limits)
        for attribute, shape in (("joint_frames", (3, 4, 4)), ("foot_frame", (4, 4))):
            value = getattr(self, attribute)
            if value is not None:
                object.__setattr__(self, attribute, _frozen_array(value, shape, attribute, leg))
        self._check_degeneracy()

    def _check_degeneracy(self) -> None:
        scale = max(1.0, float(np.max(np.abs(self.points))), float(np.max(np.abs(self.foot))))
        tolerance = DEGENERACY_TOLERANCE * scale
        for i in range(2):
            same_direction = np.linalg.norm(np.cross(self.axes[i], self.axes[i + 1]))
            if (same_direction < DEGENERACY_TOLERANCE
                    and _line_distance(self.points[i + 1], self.points[i], self.axes[i]) < tolerance):
                raise DescriptionError(
                    f"joints {self.joint_names[i]!r} and {self.joint_names[i + 1]!r} turn about "
                    "the same line (coincident consecutive axes): the leg has fewer than three "
                    "degrees of freedom", self.name)
        if _line_distance(self.foot, self.points[2], self.axes[2]) < tolerance:
            raise DescriptionError(
                f"the foot lies on the axis of its last joint {self.joint_names[2]!r}, which then "
                "cannot move it (degenerate leg)", self.name)

    @property
    def screws(self) -> np.ndarray:
        """(3, 6) row i = S_i = (w_i, -w_i x q_i): joint i's unit screw in the base frame at zero
        angles (angular part first, then the moment of the axis line about the base origin)."""
        return np.concatenate([self.axes, -np.cross(self.axes, self.points)], axis=1)

    def foot_position(self, joints) -> np.ndarray:
        """The foot (..., 3) in the base frame [m] for ``joints`` (..., 3) [rad], base to foot.

        The product of exponentials exp([S1] t1) exp([S2] t2) exp([S3] t3) applied to ``foot``,
        in numpy (a reference for tests, not a fast path); leading dimensions are a batch.
        ValueError for a wrong shape or NaN/inf angles.
        """
        try:
            angles = np.asarray(joints, dtype=np.float64)
        except (TypeError, ValueError) as exc:
            raise ValueError(f"joints must be numeric with shape (..., 3): {exc}") from None
        if angles.ndim < 1 or angles.shape[-1] != 3:
            raise ValueError(f"joints must have shape (3,) or (..., 3), got {angles.shape}")
        if not np.all(np.isfinite(angles)):
            raise ValueError("joints contain NaN or inf")
        point = np.broadcast_to(self.foot, angles.shape).copy()
        for i in (2, 1, 0):  # the last exponential acts first
            point = _rotate_about_axes(point, self.axes[i], self.points[i], angles[..., i])
        return point


@dataclass(frozen=True, eq=False)
class RobotDescription:
    """A robot: its ``name``, its ``base`` link, its ``legs`` and where it was read from.

    ``legs``: a tuple of :class:`LegDescription`, in the order of ``feet`` when given, else
    sorted by foot name. ``source``: the file's path. ``digest`` (computed, not passed): the
    sha256 hex digest of the robot, base, leg and joint names and of the model numbers (axes,
    points, foot, limits rounded to 1e-12), identical for the same robot read from any path;
    meant for caches and generated-folder names.
    """

    name: str
    base: str
    legs: tuple
    source: str = ""
    digest: str = field(init=False)

    def __post_init__(self) -> None:
        legs = tuple(self.legs)
        if not legs or not all(isinstance(leg, LegDescription) for leg in legs):
            raise DescriptionError("a robot needs at least one LegDescription", None, self.source)
        object.__setattr__(self, "legs", legs)
        seen_feet: set[str] = set()
        owner: dict[str, str] = {}
        for leg in legs:
            if leg.name in seen_feet:
                raise DescriptionError("two legs have this foot", leg.name, self.source)
            seen_feet.add(leg.name)
            for joint in leg.joint_names:
                if joint in owner:
                    raise DescriptionError(
                        f"joint {joint!r} is also in leg {owner[joint]!r}: legs may not share "
                        "joints", leg.name, self.source)
                owner[joint] = leg.name
        object.__setattr__(self, "digest", _digest(self.name, self.base, legs))

    @property
    def leg_names(self) -> tuple:
        """The feet, in ``legs`` order."""
        return tuple(leg.name for leg in self.legs)


def _digest(name: str, base: str, legs: Sequence[LegDescription]) -> str:
    def numbers(array) -> str:
        out = []
        for value in np.asarray(array, dtype=np.float64).ravel():
            text = f"{value:.12f}" if math.isfinite(value) else str(value)
            out.append("0.000000000000" if text == "-0.000000000000" else text)
        return " ".join(out)

    lines = ["parloco_gen robot description 1", f"robot {name}", f"base {base}"]
    for leg in legs:
        lines += [f"leg {leg.name}", "joints " + " ".join(leg.joint_names),
                  "axes " + numbers(leg.axes), "points " + numbers(leg.points),
                  "foot " + numbers(leg.foot),
                  "limits " + ("none" if leg.limits is None else numbers(leg.limits))]
    return hashlib.sha256("\n".join(lines).encode("utf-8")).hexdigest()


# --------------------------------------------------------------------------------------------
# Reading files
# --------------------------------------------------------------------------------------------

def _read_bytes(path) -> tuple[bytes, str]:
    try:
        source = os.fspath(path)
    except TypeError:
        raise DescriptionError(f"the path must be a str or os.PathLike, got {path!r}") from None
    if not os.path.exists(source):
        raise DescriptionError("no such file", None, source)
    if not os.path.isfile(source):
        raise DescriptionError("not a regular file", None, source)
    try:
        with open(source, "rb") as handle:
            return handle.read(), source
    except OSError as exc:
        raise DescriptionError(f"cannot read the file: {exc.strerror or exc}", None, source) from None


def _with_source(error: DescriptionError, source: str) -> DescriptionError:
    return DescriptionError(error.reason, error.leg, source)


def _limit_row(lower: float, upper: float) -> np.ndarray:
    return np.array([lower, upper], dtype=np.float64)


def _leg_from_frames(name, joint_names, joint_types, joint_frames, local_axes, foot_frame,
                     limits) -> LegDescription:
    """A LegDescription from base_T_joint_i, each joint's axis in its own frame, base_T_foot."""
    frames = np.asarray(joint_frames, dtype=np.float64)
    axes = np.einsum("kij,kj->ki", frames[:, :3, :3], np.asarray(local_axes, dtype=np.float64))
    axes /= np.linalg.norm(axes, axis=1, keepdims=True)
    limits_array = np.asarray(limits, dtype=np.float64)
    if np.all(np.isinf(limits_array)):
        limits_array = None
    return LegDescription(name=name, joint_names=tuple(joint_names), axes=axes,
                          points=frames[:, :3, 3], foot=np.asarray(foot_frame)[:3, 3],
                          limits=limits_array, joint_types=tuple(joint_types),
                          joint_frames=frames, foot_frame=foot_frame)


# --- URDF ------------------------------------------------------------------------------------

def load_urdf(path, feet: Optional[Sequence[str]] = None, base: Optional[str] = None,
              name: Optional[str] = None) -> RobotDescription:
    """The legs of the robot in a URDF file, as a :class:`RobotDescription`.

    ``base``: the link whose frame is the base frame (default: the URDF's root link). ``feet``:
    the foot links, one per leg, in the order wanted; by default every leaf link below the base
    reached through exactly three revolute or continuous joints (sensor, rotor and other links
    reached through fewer are not legs), sorted by name. Fixed joints along a leg are merged;
    joint origins (xyz, rpy with R = Rz(yaw) Ry(pitch) Rx(roll)) and axes may be anything.
    ``name``: the robot's name (default: the URDF's). Joint angles are the URDF's.

    Raises :class:`DescriptionError` (naming the leg when there is one) for: a missing or
    unreadable file, malformed XML or a file that is not a URDF, a base or a foot not in the
    file, a foot not below the base, a leg with a prismatic, floating or planar joint or with
    other than three revolute/continuous joints, a revolute joint without ``<limit>``, a zero or
    NaN/inf axis, NaN/inf in an origin or a limit, coincident consecutive axes, a foot on its
    last axis, default feet that are ambiguous (two leaves after the same three joints) or none.
    """
    data, source = _read_bytes(path)
    try:
        return _robot_from_urdf(data, source, feet, base, name)
    except DescriptionError as error:
        raise _with_source(error, source) from None


def _parse_urdf(data: bytes):
    """yourdfpy's model of the file, after a strict XML parse (yourdfpy's own parse would log
    the error and recover from malformed XML)."""
    from lxml import etree  # yourdfpy's own XML library
    import yourdfpy

    try:
        root = etree.fromstring(data, parser=etree.XMLParser(remove_blank_text=True))
    except etree.XMLSyntaxError as exc:
        raise DescriptionError(f"malformed XML: {exc}") from None
    if root.tag != "robot":
        raise DescriptionError(f"not a URDF: the root element is <{root.tag}>, not <robot>")
    _check_urdf_elements(root)
    try:
        # (NaN or inf in an rpy would make numpy warn; the origin's check reports it instead)
        with np.errstate(invalid="ignore", over="ignore"):
            return yourdfpy.URDF.load(io.BytesIO(data), load_meshes=False,
                                      build_scene_graph=False, build_collision_scene_graph=False,
                                      load_collision_meshes=False)
    except Exception as exc:  # yourdfpy reports a bad element with whatever Python raised
        raise DescriptionError(f"not a valid URDF: {type(exc).__name__}: {exc}") from None


def _check_urdf_elements(root) -> None:
    """What yourdfpy would fail on without saying where: names, parent/child, numbers."""
    for link in root.findall("link"):
        if not link.get("name"):
            raise DescriptionError("a <link> has no name")
    for joint in root.findall("joint"):
        name = joint.get("name")
        if not name:
            raise DescriptionError("a <joint> has no name")
        if not joint.get("type"):
            raise DescriptionError(f"joint {name!r} has no type")
        for tag in ("parent", "child"):
            element = joint.find(tag)
            if element is None or not element.get("link"):
                raise DescriptionError(f"joint {name!r} has no <{tag} link=\"...\"/>")
        for tag, attributes in (("origin", ("xyz", "rpy")), ("axis", ("xyz",)),
                                ("limit", ("lower", "upper"))):
            element = joint.find(tag)
            for attribute in attributes if element is not None else ():
                text = element.get(attribute)
                if text is None:
                    continue
                count = 1 if tag == "limit" else 3
                try:
                    numbers = [float(part) for part in text.split()]
                except ValueError:
                    numbers = []
                if len(numbers) != count:
                    raise DescriptionError(f"joint {name!r}: <{tag} {attribute}=\"{text}\"> is not "
                                           f"{'a number' if count == 1 else 'three numbers'}")


def _robot_from_urdf(data, source, feet, base, name) -> RobotDescription:
    model = _parse_urdf(data)
    robot = model.robot
    links = [link.name for link in robot.links]
    link_set = set(links)
    parent_joint: dict = {}
    has_children: set = set()
    for joint in robot.joints:
        for end in (joint.parent, joint.child):
            if end not in link_set:
                raise DescriptionError(f"joint {joint.name!r} names the link {end!r}, which the "
                                       "file does not have")
        if joint.child in parent_joint:
            raise DescriptionError(f"link {joint.child!r} is the child of two joints "
                                   f"({parent_joint[joint.child].name!r}, {joint.name!r}): "
                                   "not a tree")
        parent_joint[joint.child] = joint
        has_children.add(joint.parent)
    roots = [link for link in links if link not in parent_joint]
    if base is None:
        if len(roots) != 1:
            raise DescriptionError(f"the URDF has {len(roots)} root links {roots}: pass base=")
        base = roots[0]
    elif base not in link_set:
        raise DescriptionError(f"no link named {base!r} for the base")

    def chain_to(foot: str):
        """The joints from the base to ``foot``, or None when ``foot`` is not below the base."""
        joints, link, seen = [], foot, set()
        while link != base:
            if link in seen or link not in parent_joint:
                return None
            seen.add(link)
            joints.append(parent_joint[link])
            link = parent_joint[link].parent
        return joints[::-1]

    if feet is None:
        foot_names = _default_feet(links, has_children, chain_to, base)
    else:
        if isinstance(feet, str):
            raise DescriptionError(f"feet must be a sequence of link names, got the string {feet!r}")
        foot_names = list(feet)
        for foot in foot_names:
            if not isinstance(foot, str):
                raise DescriptionError(f"feet must be link names, got {foot!r}")
        for foot in foot_names:
            if foot_names.count(foot) > 1:
                raise DescriptionError("this foot is given twice in feet=", foot)
            if foot not in link_set:
                raise DescriptionError("no link of this name in the file", foot)
            if foot == base:
                raise DescriptionError("the foot is the base link", foot)
    legs = []
    for foot in foot_names:
        chain = chain_to(foot)
        if chain is None:
            raise DescriptionError(f"the foot is not below the base {base!r}", foot)
        legs.append(_urdf_leg(foot, chain))
    return RobotDescription(name=robot.name if name is None else name, base=base,
                            legs=tuple(legs), source=source)


def _default_feet(links, has_children, chain_to, base) -> list:
    """Every leaf below the base reached through exactly three revolute/continuous joints."""
    counts: dict[str, int] = {}
    feet_by_joints: dict[tuple, list] = {}
    for link in links:
        if link in has_children or link == base:
            continue
        chain = chain_to(link)
        if chain is None:
            continue
        moving = tuple(j.name for j in chain if j.type in REVOLUTE_TYPES)
        counts[link] = len(moving)
        if len(moving) == 3:
            feet_by_joints.setdefault(moving, []).append(link)
    for joints, leaves in sorted(feet_by_joints.items()):
        if len(leaves) > 1:
            raise DescriptionError(
                f"the leaf links {sorted(leaves)} all end the chain of joints {list(joints)}, so "
                "the default rule cannot tell which is the foot: pass feet=[...] to choose")
    if not feet_by_joints:
        found = ", ".join(f"{link}: {count}" for link, count in sorted(counts.items()))
        raise DescriptionError(
            "no leaf link is reached through exactly three revolute or continuous joints from "
            f"the base {base!r} (leaf links and their joint counts: {found or 'none'}): pass "
            "feet=[...] (and base=) to name the legs")
    return sorted(leaf for leaves in feet_by_joints.values() for leaf in leaves)


def _urdf_leg(foot: str, chain) -> LegDescription:
    """The leg model from the URDF joints base -> foot (fixed joints merged)."""
    transform = np.eye(4)
    names, types, frames, local_axes, limits = [], [], [], [], []
    for joint in chain:
        if joint.type in _NOT_LEG_TYPES:
            raise DescriptionError(f"joint {joint.name!r} is {joint.type}: a leg may have only "
                                   "revolute, continuous and fixed joints", foot)
        if joint.type not in REVOLUTE_TYPES + ("fixed",):
            raise DescriptionError(f"joint {joint.name!r} has the unknown type {joint.type!r}",
                                   foot)
        origin = np.eye(4) if joint.origin is None else np.asarray(joint.origin, dtype=np.float64)
        if not np.all(np.isfinite(origin)):
            raise DescriptionError(f"joint {joint.name!r}: NaN or inf in its origin xyz/rpy", foot)
        transform = transform @ origin
        if joint.type == "fixed":
            continue
        if joint.mimic is not None:
            raise DescriptionError(f"joint {joint.name!r} mimics {joint.mimic.joint!r}: a leg "
                                   "needs three independent joints", foot)
        axis = np.asarray(joint.axis, dtype=np.float64)
        if axis.shape != (3,) or not np.all(np.isfinite(axis)):
            raise DescriptionError(f"joint {joint.name!r}: its axis must be three finite numbers, "
                                   f"got {axis.tolist()}", foot)
        if np.linalg.norm(axis) < DEGENERACY_TOLERANCE:
            raise DescriptionError(f"joint {joint.name!r}: zero-length axis", foot)
        names.append(joint.name)
        types.append(joint.type)
        frames.append(transform.copy())
        local_axes.append(axis)
        limits.append(_urdf_limits(joint, foot))
    if len(names) != 3:
        listed = ", ".join(repr(n) for n in names) or "none"
        raise DescriptionError(f"{len(names)} revolute/continuous joints ({listed}) from the base: "
                               "a leg needs exactly three", foot)
    return _leg_from_frames(foot, names, types, frames, local_axes, transform, limits)


def _urdf_limits(joint, foot: str) -> np.ndarray:
    if joint.type == "continuous":
        return _limit_row(-math.inf, math.inf)
    if joint.limit is None:
        raise DescriptionError(f"revolute joint {joint.name!r} has no <limit> (URDF requires one; "
                               "an unlimited joint is type=\"continuous\")", foot)
    # URDF: a missing lower or upper attribute is 0.
    lower = 0.0 if joint.limit.lower is None else float(joint.limit.lower)
    upper = 0.0 if joint.limit.upper is None else float(joint.limit.upper)
    if not (math.isfinite(lower) and math.isfinite(upper)):
        raise DescriptionError(f"joint {joint.name!r}: NaN or inf in its limit "
                               f"(lower={lower!r}, upper={upper!r})", foot)
    return _limit_row(lower, upper)


# --- TOML (docs/robots.md) -------------------------------------------------------------------

_ROBOT_KEYS = {"name", "base", "angle_unit"}
_LEG_KEYS = {"name", "placement", "dh"}
_PLACEMENT_KEYS = {"rx", "ry", "rz", "tx", "ty", "tz"}
_FIXED_ROW_KEYS = {"theta", "d", "a", "alpha"}
_JOINT_ROW_KEYS = {"joint", "offset", "d", "a", "alpha", "limits"}
_ANGLE_UNITS = {"degrees": math.pi / 180.0, "radians": 1.0}


def load_description(path) -> RobotDescription:
    """A robot from the project's TOML description (format: docs/robots.md).

    Per leg: a hip placement (a product of elementary rotations and translations from the base
    frame) and a standard DH table, Rz(theta) Tz(d) Tx(a) Rx(alpha) per row, each row fixed
    (``theta``) or a revolute joint (``joint`` name, DH theta = joint angle + ``offset``,
    optional ``limits``). Exactly three joint rows per leg; the foot is the origin of the last
    DH frame. The file states its angle unit (``angle_unit = "degrees"`` or ``"radians"``);
    lengths are metres. Legs sorted by name.

    Raises :class:`DescriptionError` (naming the leg when there is one) for a missing or
    unreadable file, malformed TOML, a missing, unknown or non-numeric key, NaN or inf in any
    number, other than three joint rows, coincident consecutive axes or a foot on its last axis.
    """
    data, source = _read_bytes(path)
    try:
        return _robot_from_toml(data, source)
    except DescriptionError as error:
        raise _with_source(error, source) from None


def _toml_loads(text: str) -> dict:
    try:
        import tomllib
    except ImportError:  # Python < 3.11
        import tomli as tomllib  # type: ignore[no-redef]
    try:
        return tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise DescriptionError(f"malformed TOML: {exc}") from None


def _check_keys(table, allowed: set, required: set, what: str, leg) -> None:
    if not isinstance(table, dict):
        raise DescriptionError(f"{what} must be a table, got {table!r}", leg)
    unknown = sorted(set(table) - allowed)
    if unknown:
        raise DescriptionError(f"{what}: unknown key(s) {unknown} (allowed: {sorted(allowed)})",
                               leg)
    missing = sorted(required - set(table))
    if missing:
        raise DescriptionError(f"{what}: missing key(s) {missing}", leg)


def _number(value, what: str, leg) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise DescriptionError(f"{what} must be a number, got {value!r}", leg)
    if not math.isfinite(value):
        raise DescriptionError(f"{what} is {value!r}: NaN and inf are not allowed", leg)
    return float(value)


def _string(value, what: str, leg) -> str:
    if not isinstance(value, str) or not value:
        raise DescriptionError(f"{what} must be a non-empty string, got {value!r}", leg)
    return value


def _rotation(axis: int, angle: float) -> np.ndarray:
    c, s = math.cos(angle), math.sin(angle)
    i, j = [(1, 2), (2, 0), (0, 1)][axis]
    out = np.eye(4)
    out[i, i], out[i, j], out[j, i], out[j, j] = c, -s, s, c
    return out


def _translation(axis: int, length: float) -> np.ndarray:
    out = np.eye(4)
    out[axis, 3] = length
    return out


def _dh(theta: float, d: float, a: float, alpha: float) -> np.ndarray:
    """Standard DH (Table 1.2, Spong): Rz(theta) Tz(d) Tx(a) Rx(alpha)."""
    return _rotation(2, theta) @ _translation(2, d) @ _translation(0, a) @ _rotation(0, alpha)


def _robot_from_toml(data: bytes, source: str) -> RobotDescription:
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise DescriptionError(f"malformed TOML: not UTF-8 ({exc})") from None
    document = _toml_loads(text)
    _check_keys(document, {"robot", "legs"}, {"robot", "legs"}, "the file", None)
    header = document["robot"]
    _check_keys(header, _ROBOT_KEYS, _ROBOT_KEYS, "[robot]", None)
    name = _string(header["name"], "[robot] name", None)
    base = _string(header["base"], "[robot] base", None)
    unit = header["angle_unit"]
    if unit not in _ANGLE_UNITS:
        raise DescriptionError(f"[robot] angle_unit must be one of {sorted(_ANGLE_UNITS)}, "
                               f"got {unit!r}")
    to_radians = _ANGLE_UNITS[unit]
    tables = document["legs"]
    if not isinstance(tables, list) or not tables:
        raise DescriptionError("legs must be a non-empty array of tables ([[legs]])")
    legs = []
    for k, table in enumerate(tables):
        leg = table.get("name") if isinstance(table, dict) else None
        label = leg if isinstance(leg, str) and leg else f"legs[{k}]"
        _check_keys(table, _LEG_KEYS, {"name", "dh"}, "[[legs]]", label)
        legs.append(_toml_leg(_string(leg, "the leg name", label), table, to_radians))
    legs.sort(key=lambda leg: leg.name)
    return RobotDescription(name=name, base=base, legs=tuple(legs), source=source)


def _toml_leg(leg: str, table: dict, to_radians: float) -> LegDescription:
    transform = np.eye(4)
    placement = table.get("placement", [])
    if not isinstance(placement, list):
        raise DescriptionError("placement must be an array of one-key tables, e.g. "
                               "[{ rz = 120.0 }, { tx = 0.1 }]", leg)
    for step in placement:
        if not isinstance(step, dict) or len(step) != 1:
            raise DescriptionError(f"placement: each step is a one-key table, got {step!r}", leg)
        _check_keys(step, _PLACEMENT_KEYS, set(), "placement", leg)
        ((kind, value),) = step.items()
        value = _number(value, f"placement {kind}", leg)
        axis = "xyz".index(kind[1])
        transform = transform @ (_rotation(axis, value * to_radians) if kind[0] == "r"
                                 else _translation(axis, value))
    rows = table["dh"]
    if not isinstance(rows, list) or not rows:
        raise DescriptionError("dh must be a non-empty array of row tables", leg)
    names, frames, limits, types = [], [], [], []
    for r, row in enumerate(rows):
        what = f"dh row {r + 1}"
        if not isinstance(row, dict) or ("joint" in row) == ("theta" in row):
            raise DescriptionError(f"{what}: a row has either theta (fixed) or joint "
                                   f"(revolute), got {row!r}", leg)
        if "joint" in row:
            _check_keys(row, _JOINT_ROW_KEYS, {"joint", "d", "a", "alpha"}, what, leg)
            names.append(_string(row["joint"], f"{what} joint", leg))
            frames.append(transform.copy())
            theta = _number(row.get("offset", 0.0), f"{what} offset", leg) * to_radians
            if "limits" in row:
                bounds = row["limits"]
                if not isinstance(bounds, list) or len(bounds) != 2:
                    raise DescriptionError(f"{what} limits must be [lower, upper], got {bounds!r}",
                                           leg)
                limits.append(_limit_row(*(_number(b, f"{what} limits", leg) * to_radians
                                               for b in bounds)))
                types.append("revolute")
            else:
                limits.append(_limit_row(-math.inf, math.inf))
                types.append("continuous")
        else:
            _check_keys(row, _FIXED_ROW_KEYS, _FIXED_ROW_KEYS, what, leg)
            theta = _number(row["theta"], f"{what} theta", leg) * to_radians
        d = _number(row["d"], f"{what} d", leg)
        a = _number(row["a"], f"{what} a", leg)
        alpha = _number(row["alpha"], f"{what} alpha", leg) * to_radians
        transform = transform @ _dh(theta, d, a, alpha)
    if len(names) != 3:
        raise DescriptionError(f"{len(names)} joint rows ({', '.join(map(repr, names)) or 'none'})"
                               ": a leg needs exactly three", leg)
    z_axes = [(0.0, 0.0, 1.0)] * 3  # a DH joint turns about z of the frame before its row
    return _leg_from_frames(leg, names, types, frames, z_axes, transform, limits)
