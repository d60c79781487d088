"""IMPASS variable topology (thesis Ch. 6-8): contact cases, mobility, the 2-2 constraint, turning.

Private module; ``parloco_gen.impass`` re-exports its public names (``mobility``,
``contact_case``, ``CaseName``, ``ContactCase``, ``MobilityReport``, the Eq. 7.12-7.17 and
8.1-8.4 functions and ``plan_turn``) when the IMPASS branches are merged. Until then import it as
``from parloco_gen import _impass_topology``.

Two layers:

* **Mobility** (numpy, this file's first half): contact cases by name, the Modified
  Grubler-Kutzbach count of Eq. 7.3 from the rank of the stacked planar pencils, the common and
  redundant constraints, and beyond the thesis which DOF are continuous (finite-motion Newton
  projection, cross-checked by an exact second-order test) with each DOF described as a motion.
* **Closed forms** (compiled C, derived by SymPy in derive/robots/impass_topology.py and emitted
  to generated/parloco_impass_topology.[ch]): Eqs. 7.12-7.14 of "2-2: parallel & equal", the
  effective range of phi (Figs. 7.10-7.11, corrected bounds), the axle's circular path, Eq. 7.17 of
  "1-1: skew", the turning geometry of Eqs. 8.1-8.4; and a small steering planner (Sec. 6.2/8.3)
  built on them.

The mobility model
------------------
The axle of IMPASS, rigidly joined to its two spoke-wheel hubs, is the moving platform of a
parallel mechanism whose limbs are the spokes touching the ground. Each touching spoke is a
spherical-prismatic (S-P) limb: a spherical joint at the (non-slipping) ground contact P_i and a
prismatic joint along the spoke, whose direction s_i (unit, hub -> tip) is fixed in the hub.
The tail is left out, as in Ch. 7; the body has the axle's DOF plus its rotation about the axle.

Screw conventions (all arrays are float64, row-major)
-----------------------------------------------------
* twist  ``t = (w, v_O)``: angular velocity w, and v_O the velocity of the body point that is
  momentarily at the origin of the input coordinates.  A rotation about the line through p with
  direction u is ``(u, p x u)``; a translation along u is ``(0, u)``.
* wrench ``W = (f, m_O)``: force f and its moment about the origin; a force along the line through
  p with direction u is ``(u, p x u)``.
* reciprocal (virtual-power) product ``W o t = f . v_O + m_O . w``  (:func:`reciprocal_product`).

The limb's joint twists (3 rotations about axes through P_i, one translation along s_i) form a
4-system; the wrenches reciprocal to it are the forces through P_i perpendicular to s_i: the planar
pencil of Fig. 7.1, centred at P_i, in the plane normal to s_i (:func:`limb_constraint_wrenches`).
The platform twists allowed by all limbs are the twists reciprocal to every pencil, so the
instantaneous mobility is ``6 - rank`` of the stacked wrenches; the thesis's Modified
Grubler-Kutzbach criterion (Eq. 7.3) with n = k+2 links, g = 2k joints, sum f = 4k is that same
number identically (see "Thesis vs computed" below).

Body frame (Eqs. 9.1-9.3): origin at the axle midpoint, x_b along the axle towards the RIGHT wheel
centre, y_b forward, z_b up.  Left hub at ``(-l/2, 0, 0)``, right hub at ``(+l/2, 0, 0)``.  Each
wheel has three spokes that pass through the hub, i.e. six spoke tips ("slots") 60 degrees apart
(Sec. 6: "three linearly actuated spokes that pass through the hub ... six effective spokes that
are set 60 degrees from each other").  Slot j of a wheel at phase theta points along
``(0, -sin(theta + j pi/3), -cos(theta + j pi/3))`` -- slot 0 at theta = 0 points straight down and
reproduces p1 = [+l/2, 0, -d1] of Eq. 9.1 with Eq. 9.3's printed matrix; slot 5 (= -1) is the
``theta - pi/3`` spoke of the corrected Eq. 9.2*.  Slots j and j+3 are the two ends of the same
rod, so their lengths add up to ``geometry.spoke_length``.

Tolerances (all documented at their use)
----------------------------------------
* rank: singular values of the (scale-normalised) wrench matrix count if ``> rtol * sigma_max``,
  ``rtol = 1e-10`` by default.  Coordinates are first shifted to the contact centroid and divided by
  the contact spread L, a change of basis that leaves the rank unchanged but makes force and
  moment rows commensurate.
* continuity: finite step ``step = 1e-3`` (radians / L) and Newton (Gauss-Newton, minimum norm)
  projection back onto the closure; see :func:`mobility`.

Thesis vs computed, errata (evidence in tests/test_impass_topology.py)
--------------------------------------------------------------------
* Eq. 7.15: "+16+3" should be "+16+2" (v = 2: rank 6 from 8 wrenches).
* Eq. 7.3 with n = k+2, g = 2k, sum f = 4k is identically m = 6 - rank, whatever S^c is: it counts
  *instantaneous* DOF. "1-1: parallel & equal" has m = 3 of which 2 are continuous (the third,
  omega_z of Fig. 7.4, is instantaneous); "1-3: parallel & equal" and "1-2: skew" have m = 1 and
  0 continuous. ``mobility`` checks the identity on every call.
* S^c of "1-1: parallel & equal" is not empty: the two pencils are coplanar and share the force
  along P1P2 (d = 5, v = 0, m = 3; the thesis's d = 6, v = 1 gives the same m). ``redundant`` is
  the S^c-consistent v, ``redundant_total = 2k - rank`` what the thesis prints.
* "1-3: parallel & equal" has its instantaneous DOF only when the middle right spoke is normal to
  the ground; "1-2: skew" only when the axle is parallel to the ground (a screw of non-zero pitch
  when the wheel is tilted) and the left spoke reaches the right contact line.
* Fig. 7.8: the hub travels on the circle of radius r = c/sqrt 3 about O (a = c/(2 sqrt 3) from
  P1P2), but the *instantaneous* axis is the line where the pencil planes meet, through the point
  O' opposite the hub; the body turns at half the rate at which the hub goes round O.
* Eq. 7.13 (consistent form, phi from the axis that runs from the midpoint of P1P2 through O):
  [[sqrt3 r^2, r^2], [-sqrt3 r^2, r^2]] [sin phi, cos phi]^T = [l1^2 - 2r^2, l2^2 - 2r^2]^T; the
  printed matrix fails at every point (at phi = 0 it gives (2 + sqrt3) r^2 instead of c^2).
  Eq. 7.14's second line has l2-dot. Cross-references "Eq.(7.11)" in Sec. 7.2.2/7.3 mean Eq. 7.12.
* The Fig. 7.18 cases are reconstructed (figure missing): 1-3, 2-3 and 3-3 "parallel & unequal".
* Sensitivity: in 2-1 / 1-2 / 2-2 the smallest singular value grows like (length difference)^2,
  so with rtol = 1e-10 lengths within ~1e-4 (of ~11 in) count as "equal" by rank.

Geometry
--------
``Geometry`` below is a minimal stand-in for ``parloco_gen.impass.Geometry`` (same fields and
defaults, Table 9.1). This module only reads ``.axle_length`` and ``.spoke_length``, so any object
with those two attributes (the library's ``impass.Geometry`` included) can be passed instead.
Nothing but numpy and the package's compiled core is imported (a test blocks sympy and scipy).
"""

from __future__ import annotations

import math
import re
import warnings
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np

from ._arrays import double_ptr, int_ptr
from ._core import ffi, lib
from ._errors import SingularConfigurationWarning, Status

__all__ = [
    "Geometry",
    "CaseName",
    "Contact",
    "ContactCase",
    "Screw",
    "MobilityReport",
    "RELATIONS",
    "STANDARD_CASES",
    "contact_case",
    "spoke_direction",
    "mobility",
    "limb_constraint_wrenches",
    "limb_joint_twists",
    "reciprocal_product",
    "follow_motion",
    "spoke_extensions",
    "lengths_from_phi",
    "phi_from_lengths",
    "two_spoke_constraint",
    "phi_rate",
    "phi_range",
    "phi_range_bounds",
    "axle_circle",
    "skew_constraint",
    "skew_chord",
    "turning_step",
    "turning_ratio",
    "plan_turn",
    "Constraint",
    "PhiRate",
    "PhiRange",
    "PhiRangeBounds",
    "AxleCircle",
    "TurningStep",
    "Stance",
    "TurnPlan",
    "PLAN_ASSUMPTIONS",
    "PHI_LIMIT",
    "SINGULAR_TOLERANCE",
]

LEFT, RIGHT = "left", "right"
SLOT_ANGLE = math.pi / 3.0  # six spoke tips per wheel, 60 degrees apart


# --------------------------------------------------------------------------------------------
# Geometry stand-in
# --------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class Geometry:
    """IMPASS dimensions (Table 9.1, inches; any consistent unit works).

    Stand-in for ``parloco_gen.impass.Geometry``.  Only ``axle_length`` (l_a, hub-to-hub) and
    ``spoke_length`` (total rod length; the two ends of a rod add up to it) are used here; the tail
    sphere is carried for completeness (the mobility analysis of Ch. 7 omits the tail).
    """

    axle_length: float = 16.0
    tail_center: tuple = (0.0, -35.0, 14.0)
    tail_radius: float = 21.0
    spoke_length: float = 23.5

    def __post_init__(self):
        for name in ("axle_length", "tail_radius", "spoke_length"):
            val = getattr(self, name)
            if not (isinstance(val, (int, float, np.floating)) and math.isfinite(val) and val > 0):
                raise ValueError(f"Geometry.{name} must be a finite positive number, got {val!r}")
        tc = np.asarray(self.tail_center, dtype=float)
        if tc.shape != (3,) or not np.all(np.isfinite(tc)):
            raise ValueError(f"Geometry.tail_center must be 3 finite numbers, got {self.tail_center!r}")


def _geometry_lengths(geometry) -> tuple[float, float]:
    try:
        la = float(geometry.axle_length)
        ls = float(geometry.spoke_length)
    except (AttributeError, TypeError, ValueError) as exc:
        raise ValueError("geometry must have numeric .axle_length and .spoke_length") from exc
    if not (math.isfinite(la) and la > 0 and math.isfinite(ls) and ls > 0):
        raise ValueError("geometry: axle_length and spoke_length must be finite and positive")
    return la, ls


# --------------------------------------------------------------------------------------------
# Nomenclature "n1-n2: parallel & equal / parallel & unequal / skew" (Sec. 6.1)
# --------------------------------------------------------------------------------------------
RELATIONS = ("parallel & equal", "parallel & unequal", "skew")

_NAME_RE = re.compile(r"^\s*(\d+)\s*-\s*(\d+)\s*:?\s*(.*?)\s*$")


def _normalise_relation(text: str) -> str | None:
    t = text.lower().strip()
    t = re.sub(r"\band\b", "&", t)
    t = t.replace(",", " & ").replace("/", " & ")
    words = [w for w in re.split(r"[\s&]+", t) if w]
    if words == ["skew"]:
        return "skew"
    if words == ["parallel", "equal"]:
        return "parallel & equal"
    if words == ["parallel", "unequal"]:
        return "parallel & unequal"
    return None


@dataclass(frozen=True)
class CaseName:
    """A contact-case name: numbers of touching spokes on the left / right wheel and the relation.

    ``str(CaseName(1, 1, "parallel & equal")) == "1-1: parallel & equal"``.
    :meth:`parse` accepts the thesis's spellings ("1-1: parallel, equal", "1-1 parallel and
    unequal", any case and spacing) and ``parse(str(x)) == x`` for every valid name.
    """

    n_left: int
    n_right: int
    relation: str

    def __post_init__(self):
        for attr in ("n_left", "n_right"):
            n = getattr(self, attr)
            if not isinstance(n, (int, np.integer)) or not (1 <= int(n) <= 3):
                raise ValueError(f"name: {attr} must be an integer 1..3 (a wheel has at most 3 "
                                 f"spokes on one flat support), got {n!r}")
        if self.relation not in RELATIONS:
            raise ValueError(f"name: relation must be one of {RELATIONS}, got {self.relation!r}")

    def __str__(self) -> str:
        return f"{self.n_left}-{self.n_right}: {self.relation}"

    @classmethod
    def parse(cls, text: str) -> "CaseName":
        if not isinstance(text, str):
            raise ValueError(f"name must be a string, got {type(text).__name__}")
        m = _NAME_RE.match(text)
        if not m:
            raise ValueError(f"name {text!r} is not of the form 'n1-n2: parallel & equal / "
                             f"parallel & unequal / skew'")
        rel = _normalise_relation(m.group(3))
        if rel is None:
            raise ValueError(f"name {text!r}: relation {m.group(3)!r} is not one of {RELATIONS}")
        return cls(int(m.group(1)), int(m.group(2)), rel)

    def mirrored(self) -> "CaseName":
        return CaseName(self.n_right, self.n_left, self.relation)


# --------------------------------------------------------------------------------------------
# Contact cases
# --------------------------------------------------------------------------------------------
def spoke_direction(slot: int, theta: float = 0.0) -> np.ndarray:
    """Unit direction hub -> tip of spoke slot ``slot`` (0..5) at wheel phase ``theta`` (rad).

    ``(0, -sin(phi), -cos(phi))`` with ``phi = theta + slot * pi/3`` (Eqs. 9.1-9.3 and the
    corrected 9.2*; slot 0 at theta = 0 points along -z_b)."""
    phi = float(theta) + int(slot) * SLOT_ANGLE
    return np.array([0.0, -math.sin(phi), -math.cos(phi)])


@dataclass(frozen=True)
class Contact:
    """One spoke tip on the ground: ``wheel`` ('left'/'right'), ``slot`` (0..5), ``length``
    (hub centre to contact point, same unit as the geometry)."""

    wheel: str
    slot: int
    length: float


@dataclass(frozen=True)
class ContactCase:
    """A contact case: which spoke tips of the left and right wheel touch the ground.

    Attributes: ``geometry``, ``theta`` (common wheel phase, rad), ``contacts`` (tuple of
    :class:`Contact`, ordered left wheel first then right, each by slot), ``phase_offset`` (extra
    phase of the right wheel; 0 under the thesis's assumption 2 of Sec. 6.1).

    Derived (numpy, body frame): ``contact_points`` (k,3), ``spoke_directions`` (k,3, unit,
    hub -> tip), ``hubs`` (k,3, the hub of each contact), ``wheels`` (k,), ``lengths`` (k,).
    ``name`` / ``case_name``: the nomenclature computed from the geometry -- parallel means two
    touching spokes of different wheels with the same direction (|s_l x s_r| <= 1e-9,
    s_l . s_r > 0); "equal" if every such pair has lengths equal within ``1e-9 * spoke_length``;
    "skew" if there is no parallel pair.  ``coplanar`` tells whether the contacts lie on one plane
    (flat ground) or not (uneven ground, Fig. 7.19).
    """

    geometry: object
    theta: float
    contacts: tuple
    phase_offset: float = 0.0

    def __post_init__(self):
        la, ls = _geometry_lengths(self.geometry)
        if not math.isfinite(float(self.theta)):
            raise ValueError(f"theta must be finite, got {self.theta!r}")
        if not math.isfinite(float(self.phase_offset)):
            raise ValueError(f"phase_offset must be finite, got {self.phase_offset!r}")
        seen = {}
        for c in self.contacts:
            if not isinstance(c, Contact):
                raise ValueError(f"contacts must be Contact objects, got {c!r}")
            if c.wheel not in (LEFT, RIGHT):
                raise ValueError(f"contacts: wheel must be 'left' or 'right', got {c.wheel!r}")
            if not isinstance(c.slot, (int, np.integer)) or not 0 <= int(c.slot) <= 5:
                raise ValueError(f"contacts: slot must be an integer 0..5, got {c.slot!r}")
            d = float(c.length)
            if not math.isfinite(d) or d <= 0.0 or d > ls * (1 + 1e-12):
                raise ValueError(f"{c.wheel}: spoke length {c.length!r} of slot {c.slot} must be in "
                                 f"(0, spoke_length = {ls}]")
            key = (c.wheel, int(c.slot))
            if key in seen:
                raise ValueError(f"contacts: slot {c.slot} of the {c.wheel} wheel given twice")
            seen[key] = d
        for (wheel, slot), d in seen.items():
            other = seen.get((wheel, (slot + 3) % 6))
            if other is not None and abs(d + other - ls) > 1e-9 * ls:
                raise ValueError(f"{wheel}: slots {slot} and {(slot + 3) % 6} are the two ends of one "
                                 f"rod; their lengths must add up to spoke_length = {ls}")
        n_l = sum(c.wheel == LEFT for c in self.contacts)
        n_r = sum(c.wheel == RIGHT for c in self.contacts)
        if n_l < 1 or n_r < 1:
            raise ValueError("contacts: each wheel needs at least one touching spoke")

    # -- geometry -------------------------------------------------------------------------
    @property
    def wheels(self) -> tuple:
        return tuple(c.wheel for c in self.contacts)

    @property
    def lengths(self) -> np.ndarray:
        return np.array([float(c.length) for c in self.contacts])

    @property
    def spoke_directions(self) -> np.ndarray:
        return np.array([spoke_direction(c.slot, self.theta + (self.phase_offset if c.wheel == RIGHT
                                                               else 0.0))
                         for c in self.contacts])

    @property
    def hubs(self) -> np.ndarray:
        la, _ = _geometry_lengths(self.geometry)
        return np.array([[(-0.5 if c.wheel == LEFT else 0.5) * la, 0.0, 0.0] for c in self.contacts])

    @property
    def axle(self) -> np.ndarray:
        """(2,3): left and right hub centres."""
        la, _ = _geometry_lengths(self.geometry)
        return np.array([[-0.5 * la, 0.0, 0.0], [0.5 * la, 0.0, 0.0]])

    @property
    def contact_points(self) -> np.ndarray:
        return self.hubs + self.lengths[:, None] * self.spoke_directions

    @property
    def coplanar(self) -> bool:
        p = self.contact_points
        if len(p) <= 3:
            return True
        sv = np.linalg.svd(p - p.mean(axis=0), compute_uv=False)
        return bool(sv[2] <= 1e-9 * max(sv[0], 1e-300))

    # -- nomenclature ----------------------------------------------------------------------
    def parallel_pairs(self) -> list:
        """Index pairs (i_left, j_right) of touching spokes with the same direction."""
        s = self.spoke_directions
        pairs = []
        for i, ci in enumerate(self.contacts):
            for j, cj in enumerate(self.contacts):
                if ci.wheel == LEFT and cj.wheel == RIGHT:
                    if np.linalg.norm(np.cross(s[i], s[j])) <= 1e-9 and s[i] @ s[j] > 0:
                        pairs.append((i, j))
        return pairs

    @property
    def case_name(self) -> CaseName:
        _, ls = _geometry_lengths(self.geometry)
        n_l = sum(w == LEFT for w in self.wheels)
        n_r = len(self.contacts) - n_l
        pairs = self.parallel_pairs()
        if not pairs:
            rel = "skew"
        else:
            d = self.lengths
            equal = all(abs(d[i] - d[j]) <= 1e-9 * ls for i, j in pairs)
            rel = "parallel & equal" if equal else "parallel & unequal"
        return CaseName(n_l, n_r, rel)

    @property
    def name(self) -> str:
        return str(self.case_name)

    @property
    def label(self) -> str:
        """``name`` plus ' (non-coplanar)' when the contacts are not on one plane."""
        return self.name + ("" if self.coplanar else " (non-coplanar)")

    def mobility(self, **kwargs) -> "MobilityReport":
        """:func:`mobility` of this case (wheel labels and hubs passed for the descriptions)."""
        return mobility(self.contact_points, self.spoke_directions, wheels=self.wheels,
                        axle=self.axle, **kwargs)


# Standard cases by name: (left slots, right slots, left lengths, right lengths).  Slots are
# given for separation 60 deg; "sep" entries are replaced by [0, 1] (60) or [5, 1] (120).
# Flat ground: a wheel with collinear tips sits at height h above its ground line, a tip of
# slot j reaching it at h / cos(angle to the foot of the perpendicular) -> 3 tips (2h, h, 2h).
_SEP = "sep"
_STANDARD = {
    "1-1: parallel & equal": ([0], [0], [12.0], [12.0]),
    "1-1: parallel & unequal": ([0], [0], [10.0], [14.0]),          # d2 = 10 left, d1 = 14 right
    "1-1: skew": ([5], [0], [10.0], [14.0]),                         # Eq. 9.2*: left at theta-pi/3
    "2-1: parallel & equal": (_SEP, "first", [11.0, 13.0], [11.0]),
    "2-1: parallel & unequal": (_SEP, "first", [11.0, 13.0], [14.0]),
    "2-2: parallel & equal": (_SEP, _SEP, [11.0, 13.0], [11.0, 13.0]),
    "2-2: parallel & unequal": (_SEP, _SEP, [11.0, 13.0], [13.2, 15.6]),  # right = 1.2 x left
    "3-3: parallel & equal": ([5, 0, 1], [5, 0, 1], [20.0, 10.0, 20.0], [20.0, 10.0, 20.0]),
    "1-3: parallel & equal": ([0], [5, 0, 1], [10.0], [20.0, 10.0, 20.0]),
    "1-2: skew": ([0], [5, 1], [10.0], [20.0, 20.0]),
    # Fig. 7.18 (figure not in this copy; reconstructed from the text: all parallel pairs
    # unequal, no coplanar pencils, v = 2, 4, 6 -> 4, 5, 6 contacts, flat ground)
    "1-3: parallel & unequal": ([0], [5, 0, 1], [8.0], [20.0, 10.0, 20.0]),
    "2-3: parallel & unequal": ([0, 1], [5, 0, 1], [8.0, 16.0], [20.0, 10.0, 20.0]),
    "3-3: parallel & unequal": ([5, 0, 1], [5, 0, 1], [16.0, 8.0, 16.0], [20.0, 10.0, 20.0]),
}
_ALIASES = {
    "fig7.18a": "1-3: parallel & unequal",
    "fig7.18b": "2-3: parallel & unequal",
    "fig7.18c": "3-3: parallel & unequal",
    "fig7.19": "2-2: parallel & unequal, non-coplanar",
}
_NONCOPLANAR_DEFAULT = ([0, 1], [0, 1], [11.0, 13.0], [13.2, 14.5])  # Fig. 7.19

#: Names :func:`contact_case` builds (mirrored "n2-n1" versions of every "n1-n2" entry too).
STANDARD_CASES = tuple(_STANDARD) + ("2-2: parallel & unequal, non-coplanar",) + tuple(_ALIASES)


def _as_lengths(value, n, argname):
    arr = np.atleast_1d(np.asarray(value, dtype=float)) if value is not None else None
    if arr is None:
        return None
    if arr.ndim != 1 or arr.shape[0] != n:
        raise ValueError(f"{argname} must give {n} spoke length(s) for this case, got {value!r}")
    if not np.all(np.isfinite(arr)) or np.any(arr <= 0):
        raise ValueError(f"{argname} must be finite positive spoke lengths, got {value!r}")
    return [float(x) for x in arr]


def contact_case(name: str, geometry=None, *, theta: float = 0.0, left=None, right=None,
                 separation: float = 60, phase_offset: float = 0.0) -> ContactCase:
    """Build a standard contact case by name.

    ``name``: a nomenclature string (any spelling :meth:`CaseName.parse` accepts), optionally
    followed by ", non-coplanar" (Fig. 7.19), or one of the aliases ``fig7.18a`` / ``fig7.18b`` /
    ``fig7.18c`` / ``fig7.19``.  "n2-n1" names are built as the mirror image of "n1-n2" ones.

    Keywords (lengths in the geometry's unit, defaults below):

    ========================================  ============  ============  ===================
    case                                      left slots    right slots   left / right lengths
    ========================================  ============  ============  ===================
    1-1: parallel & equal                     0             0             12 / 12
    1-1: parallel & unequal                   0             0             10 / 14 (Table 9.1's
                                                                          d2 = 10, d1 = 14)
    1-1: skew                                 5 (-60 deg)   0             10 / 14
    2-1: parallel & equal                     S             S[0]          (11, 13) / 11
    2-1: parallel & unequal                   S             S[0]          (11, 13) / 14
    2-2: parallel & equal                     S             S             (11, 13) / (11, 13)
    2-2: parallel & unequal                   S             S             (11, 13) / (13.2, 15.6)
    2-2: parallel & unequal, non-coplanar     0, 1          0, 1          (11, 13) / (13.2, 14.5)
    3-3: parallel & equal                     5, 0, 1       5, 0, 1       (20, 10, 20) both
    1-3: parallel & equal                     0             5, 0, 1       10 / (20, 10, 20)
    1-2: skew                                 0             5, 1          10 / (20, 20)
    1-3: parallel & unequal (fig7.18a)        0             5, 0, 1       8 / (20, 10, 20)
    2-3: parallel & unequal (fig7.18b)        0, 1          5, 0, 1       (8, 16) / (20, 10, 20)
    3-3: parallel & unequal (fig7.18c)        5, 0, 1       5, 0, 1       (16, 8, 16) / (20, 10, 20)
    ========================================  ============  ============  ===================

    with S = (0, 1) for ``separation=60`` (default, adjacent tips) or (5, 1) for ``separation=120``
    (Fig. 7.16: the middle spokes of 3-3 retracted).  1-2 cases are the mirror of 2-1.

    * ``left``, ``right``: override the lengths (scalar or sequence, in the slot order above).
      The case is then re-classified from the geometry and must still have the requested name
      (ValueError otherwise).  Coplanarity is *not* enforced (uneven ground is allowed) except
      that a name ending in ", non-coplanar" requires non-coplanar contacts.
    * ``theta``: common wheel phase (rad, default 0).  ``phase_offset``: right-wheel extra phase.
    * ``geometry``: a :class:`Geometry` (default Table 9.1).
    """
    geometry = Geometry() if geometry is None else geometry
    _geometry_lengths(geometry)
    if not isinstance(name, str):
        raise ValueError(f"name must be a string, got {type(name).__name__}")
    key = _ALIASES.get(name.strip().lower(), name)
    noncoplanar = False
    m = re.match(r"^(.*?)[\s,(]+non-coplanar\)?\s*$", key, flags=re.IGNORECASE)
    if m:
        key, noncoplanar = m.group(1), True
    cname = CaseName.parse(key)
    if separation not in (60, 120):
        raise ValueError(f"separation must be 60 or 120 (degrees), got {separation!r}")
    sep_slots = [0, 1] if separation == 60 else [5, 1]

    mirrored = False
    if noncoplanar:
        if str(cname) != "2-2: parallel & unequal":
            raise ValueError(f"name: only '2-2: parallel & unequal, non-coplanar' (Fig. 7.19) is a "
                             f"standard non-coplanar case, got {name!r}")
        ls, rs, ll, rl = _NONCOPLANAR_DEFAULT
        ls, rs = list(ls), list(rs)
    else:
        entry = _STANDARD.get(str(cname))
        if entry is None:
            entry = _STANDARD.get(str(cname.mirrored()))
            mirrored = entry is not None
        if entry is None:
            raise ValueError(f"name {name!r} is not a standard case; known: {STANDARD_CASES} "
                             f"(and their mirror images)")
        ls, rs, ll, rl = entry
        ls = sep_slots if ls == _SEP else list(ls)
        rs = sep_slots if rs == _SEP else ([ls[0]] if rs == "first" else list(rs))
        if mirrored:
            ls, rs, ll, rl = rs, ls, rl, ll
    ll = _as_lengths(left, len(ls), "left") or list(ll)
    rl = _as_lengths(right, len(rs), "right") or list(rl)
    contacts = tuple([Contact(LEFT, s, d) for s, d in zip(ls, ll)]
                     + [Contact(RIGHT, s, d) for s, d in zip(rs, rl)])
    case = ContactCase(geometry, float(theta), contacts, float(phase_offset))
    if case.case_name != cname:
        raise ValueError(f"left/right: the lengths given make a {case.name!r} case, not {str(cname)!r}")
    if noncoplanar and case.coplanar:
        raise ValueError("left/right: the lengths given put the contacts on one plane; "
                         "a non-coplanar case was requested")
    return case


# --------------------------------------------------------------------------------------------
# Screws
# --------------------------------------------------------------------------------------------
def _skew(a):
    return np.array([[0.0, -a[2], a[1]], [a[2], 0.0, -a[0]], [-a[1], a[0], 0.0]])


def reciprocal_product(wrench, twist) -> float:
    """``f . v_O + m_O . w`` for wrench (f, m_O) and twist (w, v_O)."""
    w = np.asarray(wrench, dtype=float)
    t = np.asarray(twist, dtype=float)
    return float(w[:3] @ t[3:] + w[3:] @ t[:3])


def _unit_perp_basis(s):
    """Two unit vectors e1, e2 with (e1, e2, s) right-handed orthonormal."""
    a = np.eye(3)[int(np.argmin(np.abs(s)))]
    e1 = np.cross(s, a)
    e1 /= np.linalg.norm(e1)
    return e1, np.cross(s, e1)


def limb_joint_twists(contact_point, spoke_direction) -> np.ndarray:
    """(4,6) joint twists of an S-P limb: rotations about x, y, z through the contact point
    (spherical joint) and the translation along the spoke (prismatic joint)."""
    p = np.asarray(contact_point, dtype=float)
    s = np.asarray(spoke_direction, dtype=float)
    s = s / np.linalg.norm(s)
    rows = [np.concatenate([e, np.cross(p, e)]) for e in np.eye(3)]
    rows.append(np.concatenate([np.zeros(3), s]))
    return np.array(rows)


def limb_constraint_wrenches(contact_point, spoke_direction) -> np.ndarray:
    """(2,6) basis of the planar pencil reciprocal to an S-P limb (Fig. 7.1): unit forces through
    the contact point along two orthonormal directions perpendicular to the spoke."""
    p = np.asarray(contact_point, dtype=float)
    s = np.asarray(spoke_direction, dtype=float)
    s = s / np.linalg.norm(s)
    return np.array([np.concatenate([e, np.cross(p, e)]) for e in _unit_perp_basis(s)])


@dataclass(frozen=True)
class Screw:
    """A twist as a screw: axis through ``point`` along unit ``direction`` with ``pitch``
    (0 = pure rotation, ``inf`` = pure translation along ``direction``, ``point`` then arbitrary).
    ``point`` is the point of the axis closest to the contact centroid."""

    point: np.ndarray
    direction: np.ndarray
    pitch: float

    @property
    def kind(self) -> str:
        if math.isinf(self.pitch):
            return "translation"
        return "rotation" if abs(self.pitch) < 1e-9 else "screw"

    def twist(self) -> np.ndarray:
        """Unit-amplitude twist (w, v_O): |w| = 1, or |v| = 1 for a translation."""
        if math.isinf(self.pitch):
            return np.concatenate([np.zeros(3), self.direction])
        return np.concatenate([self.direction,
                               np.cross(self.point, self.direction) + self.pitch * self.direction])

    @classmethod
    def from_twist(cls, twist, centre=None, scale: float = 1.0) -> "Screw":
        """Screw of a twist (w, v_O).  A pure translation if |w| * scale <= 1e-9 |v_centre|;
        pitch set to 0 if |pitch| <= 1e-9 scale.  ``centre``: the axis point returned is the one
        closest to it (default origin); ``scale``: a length typical of the problem."""
        t = np.asarray(twist, dtype=float)
        if t.shape != (6,) or not np.all(np.isfinite(t)) or not np.any(t):
            raise ValueError("twist must be a finite non-zero 6-vector (w, v_O)")
        w, v = t[:3], t[3:]
        c = np.zeros(3) if centre is None else np.asarray(centre, dtype=float)
        vc = v + np.cross(w, c)
        nw = np.linalg.norm(w)
        if nw * scale <= 1e-9 * np.linalg.norm(vc):
            return cls(c.copy(), _canonical_sign(vc / np.linalg.norm(vc)), math.inf)
        u = w / nw
        pitch = float(w @ v) / nw**2
        p0 = np.cross(w, v) / nw**2                     # axis point closest to the origin
        p = p0 + ((c - p0) @ u) * u                      # closest to the centre
        if abs(pitch) <= 1e-9 * scale:
            pitch = 0.0
        return cls(p, u, pitch)


def _canonical_sign(d):
    i = int(np.argmax(np.abs(d)))
    return d if d[i] > 0 else -d


# --------------------------------------------------------------------------------------------
# Mobility
# --------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class MobilityReport:
    """Mobility of the axle (platform) of a contact case.

    * ``rank``: rank of the constraint screw system <S^r> (2k wrenches), SVD, ``tolerance``.
    * ``common``: dim S^c, the wrenches shared by *every* limb (intersection of the pencils);
      ``common_wrenches`` (common, 6) a basis.  ``d = 6 - common``.
    * ``redundant``: v = card <S_v^r> = k (2 - common) - (rank - common), the limb constraints left
      after the common ones that are linearly dependent; ``redundant_total = 2k - rank`` is the
      bookkeeping with S^c left in the limbs (what the thesis prints when S^c is non-empty).
    * ``n_links = k + 2``, ``n_joints = 2k``, ``sum_f = 4k``, ``v_local = 0``;
      ``mobility``: m = d (n - g - 1) + sum f + v - v_local (Eq. 7.3), always equal to 6 - rank.
    * ``continuous``: how many of the m instantaneous DOF are finite (continuous) motions, from the
      finite-motion test (see :func:`mobility`); ``second_order``: dimension of the subspace of
      instantaneous twists that pass the exact second-order closure test (cross-check).
    * ``twists`` (m, Screw), ``twist_array`` (m,6), ``motions`` (m, str), ``continuous_mask`` (m,),
      ``violations`` (m,): closure violation (divided by the contact spread L) after a finite step
      ``step`` along each twist and a Newton projection that keeps that twist's coordinate fixed --
      round-off for a continuous motion, ~ step**2 for an instantaneous-only one.
    * ``wrenches`` (2k,6): the pencils, two per limb in input order; ``singular_values`` (6,) of the
      normalised wrench matrix (padded with exact zeros when 2k < 6); ``continuity_sv`` (m,): singular values of the extrapolated
      projected-displacement matrix of the continuity test (~1 continuous, ~step**2 or 0 not).
    """

    rank: int
    common: int
    common_wrenches: np.ndarray
    d: int
    redundant: int
    redundant_total: int
    n_links: int
    n_joints: int
    sum_f: int
    v_local: int
    mobility: int
    continuous: int
    second_order: int
    twists: tuple
    twist_array: np.ndarray
    motions: tuple
    continuous_mask: tuple
    violations: np.ndarray
    wrenches: np.ndarray
    singular_values: np.ndarray
    continuity_sv: np.ndarray
    tolerance: float
    step: float
    length_scale: float
    centroid: np.ndarray

    def criterion(self) -> str:
        """Eq. 7.3 written out, e.g. ``'m = 6(4-4-1) + 8 + 0 - 0 = 2'``."""
        return (f"m = {self.d}({self.n_links}-{self.n_joints}-1) + {self.sum_f} + {self.redundant}"
                f" - {self.v_local} = {self.mobility}")

    def summary(self) -> str:
        lines = [f"rank {self.rank}, S^c {self.common}, v {self.redundant}, {self.criterion()}, "
                 f"continuous {self.continuous}"]
        lines += [f"  {i + 1}. {txt}" for i, txt in enumerate(self.motions)]
        return "\n".join(lines)


def _check_inputs(contact_points, spoke_directions):
    try:
        P = np.array(contact_points, dtype=float)
    except (TypeError, ValueError) as exc:
        raise ValueError("contact_points must be a (k,3) array of numbers") from exc
    try:
        S = np.array(spoke_directions, dtype=float)
    except (TypeError, ValueError) as exc:
        raise ValueError("spoke_directions must be a (k,3) array of numbers") from exc
    if P.ndim != 2 or P.shape[1] != 3:
        raise ValueError(f"contact_points must have shape (k,3), got {P.shape}")
    if S.ndim != 2 or S.shape[1] != 3:
        raise ValueError(f"spoke_directions must have shape (k,3), got {S.shape}")
    if P.shape[0] < 2:
        raise ValueError(f"contact_points: at least two contacts are needed, got {P.shape[0]}")
    if S.shape[0] != P.shape[0]:
        raise ValueError(f"spoke_directions has {S.shape[0]} rows but contact_points has {P.shape[0]}")
    if not np.all(np.isfinite(P)):
        raise ValueError("contact_points contains NaN or inf")
    if not np.all(np.isfinite(S)):
        raise ValueError("spoke_directions contains NaN or inf")
    norms = np.linalg.norm(S, axis=1)
    scale = max(1.0, float(np.max(norms)))
    if np.any(norms <= 1e-12 * scale):
        bad = int(np.argmin(norms))
        raise ValueError(f"spoke_directions[{bad}] has zero length")
    return P, S / norms[:, None]


def _null_space(M, rtol, atol=0.0):
    """Orthonormal basis (columns) of the null space of M, and its singular values."""
    n = M.shape[1]
    if M.shape[0] == 0:
        return np.eye(n), np.zeros(0)
    U, sv, Vt = np.linalg.svd(M)
    thr = max(rtol * (sv[0] if sv.size else 0.0), atol)
    r = int(np.sum(sv > thr))
    return Vt[r:].T.copy(), sv


def _orth(M, rtol=1e-10):
    """Orthonormal basis of the column space of M."""
    if M.size == 0:
        return np.zeros((M.shape[0], 0))
    U, sv, _ = np.linalg.svd(M, full_matrices=False)
    if sv.size == 0 or sv[0] == 0:
        return np.zeros((M.shape[0], 0))
    return U[:, sv > rtol * sv[0]]


class _Closure:
    """Closure equations in normalised coordinates (contacts X_i, directions s_i).

    Pose (R, t) of the platform relative to its reference; contact i is on spoke line i iff
    g_i = E_i^T (R^T (X_i - t) - X_i) = 0 (2 equations, E_i spans the plane normal to s_i).
    Perturbations are spatial twists delta = (dw, dv) applied on the left."""

    def __init__(self, X, S):
        self.X, self.S = X, S
        self.E = np.array([np.stack(_unit_perp_basis(s), axis=1) for s in S])  # (k,3,2)

    def g(self, R, t):
        q = (self.X - t) @ R                      # rows: R^T (X_i - t)
        return np.einsum("kij,ki->kj", self.E, q - self.X).reshape(-1)

    def jac(self, R, t):
        rows = []
        for X, E in zip(self.X, self.E):
            A = np.hstack([_skew(X), -np.eye(3)])   # dq = R^T ([X]x dw - dv)
            rows.append(E.T @ R.T @ A)
        return np.vstack(rows)

    def project(self, R, t, keep=None, iters=100):
        """Gauss-Newton (minimum-norm) projection onto g = 0.  ``keep``: unit twist whose
        coordinate is held fixed (the step is restricted to its orthogonal complement).

        Iterates until the step is below 1e-15 or the residual stops decreasing, so that a
        singular (isolated) solution, where Gauss-Newton converges only linearly, is approached
        to the sqrt(machine epsilon) limit instead of stopping at a residual threshold."""
        Pk = None if keep is None else np.eye(6) - np.outer(keep, keep)
        res = np.linalg.norm(self.g(R, t))
        for _ in range(iters):
            if res == 0.0:
                break
            J = self.jac(R, t)
            if Pk is not None:
                J = J @ Pk
            delta = -np.linalg.lstsq(J, self.g(R, t), rcond=1e-12)[0]
            if Pk is not None:
                delta = Pk @ delta
            if np.linalg.norm(delta) <= 1e-15:
                break
            Rn = _rot(delta[:3]) @ R
            tn = _rot(delta[:3]) @ t + delta[3:]
            rn = np.linalg.norm(self.g(Rn, tn))
            if rn > res:                            # no progress: round-off or least-squares floor
                break
            R, t, res = Rn, tn, rn
        return R, t, res


def _rot(w):
    th = float(np.linalg.norm(w))
    K = _skew(w)
    if th < 1e-8:
        return np.eye(3) + K + 0.5 * K @ K
    return np.eye(3) + (math.sin(th) / th) * K + ((1 - math.cos(th)) / th**2) * K @ K


def _rotvec(R):
    a = 0.5 * np.array([R[2, 1] - R[1, 2], R[0, 2] - R[2, 0], R[1, 0] - R[0, 1]])
    s = float(np.linalg.norm(a))
    c = 0.5 * (np.trace(R) - 1.0)
    if s < 1e-300:
        return np.zeros(3)
    return math.atan2(s, c) * a / s


def _pose_coords(R, t):
    return np.concatenate([_rotvec(R), t])


def mobility(contact_points, spoke_directions, *, wheels=None, axle=None, rtol: float = 1e-10,
             step: float = 1e-3) -> MobilityReport:
    """Mobility of a rigid platform held by k S-P limbs (IMPASS axle + wheels, Ch. 7).

    Parameters
    ----------
    contact_points : (k,3) ground contact points P_i (k >= 2), any frame and unit.
    spoke_directions : (k,3) spoke directions hub -> tip (normalised here; zero rows rejected).
    wheels : optional k labels 'left'/'right' (only used to word the motion descriptions).
    axle : optional (2,3) left and right hub centres (only used to word the descriptions).
    rtol : relative SVD tolerance for every rank decision (default 1e-10).
    step : finite step of the continuity test, in radians / (contact spread L) (default 1e-3).

    Method
    ------
    1. Normalise: X_i = (P_i - c) / L with c the contact centroid and L the largest |P_i - c|.
       Stack the pencils (two unit forces through X_i normal to s_i) into W (2k x 6); rank by SVD
       (sigma > rtol sigma_max); the instantaneous twists K = null space of the reciprocal
       products, m = 6 - rank.  S^c = intersection of all the limbs' 2-systems.
    2. Continuous DOF (beyond the thesis).  For each basis twist xi of K, move the platform by
       exp(h xi) for h = step and step/2, Newton-project back onto the exact closure (the contacts
       on their spoke lines; Gauss-Newton, minimum norm) and record the displacement of the
       projected pose divided by h, Richardson-extrapolated to h -> 0.  These vectors span the
       tangent space of the set of closed configurations; its dimension (singular values > 1e-2,
       continuous directions give ~1, instantaneous ones ~h) is ``continuous``.
       Cross-check: the exact second-order condition -- a curve with tangent xi exists to second
       order iff N^T B(xi, xi) = 0 with N the cokernel of the constraint Jacobian and
       B_i = E_i^T (w x (w x X_i + v)); ``second_order`` is the dimension of the common null
       space of these quadratic forms on K.  When both agree the exact second-order subspace is
       used as the continuous basis.  Finally each reported twist is re-tested with a finite step
       and a Newton projection that keeps its own coordinate fixed (``violations``).
    3. Descriptions: geometric candidates (translation along the spokes; rotation about a pivot
       line through two contacts, about the line through a wheel's contacts, about the line where
       two pencil planes meet, about the axle) are taken when they lie in the continuous (then the
       instantaneous) subspace; the rest is described as the screw orthogonal to them.
    """
    P, S = _check_inputs(contact_points, spoke_directions)
    k = P.shape[0]
    if wheels is not None:
        wheels = tuple(wheels)
        if len(wheels) != k or any(w not in (LEFT, RIGHT) for w in wheels):
            raise ValueError(f"wheels must be {k} labels 'left'/'right', got {wheels!r}")
    if axle is not None:
        axle = np.array(axle, dtype=float)
        if axle.shape != (2, 3) or not np.all(np.isfinite(axle)):
            raise ValueError("axle must be a finite (2,3) array: left and right hub centres")
    if not (0 < rtol < 1e-2):
        raise ValueError(f"rtol must be in (0, 1e-2), got {rtol!r}")
    if not (0 < step < 1e-2):
        raise ValueError(f"step must be in (0, 1e-2), got {step!r}")

    c = P.mean(axis=0)
    L = float(np.max(np.linalg.norm(P - c, axis=1)))
    if L <= 0:
        L = 1.0
    X = (P - c) / L
    clo = _Closure(X, S)

    # wrenches (normalised coords), reciprocal-product matrix A (rows act on twists (w, v))
    Wn = np.vstack([limb_constraint_wrenches(x, s) for x, s in zip(X, S)])      # (2k,6) (f, m)
    A = np.hstack([Wn[:, 3:], Wn[:, :3]])                                       # A t = m.w + f.v
    U, sv, Vt = np.linalg.svd(A)
    thr = rtol * sv[0]
    rank = int(np.sum(sv > thr))
    K = Vt[rank:].T.copy()                                                      # (6,m)
    m = 6 - rank
    N = U[:, rank:]                                                             # cokernel (2k,c)

    # common constraints: intersection of the limbs' 2-systems
    stack = []
    for i in range(k):
        Bi = Wn[2 * i:2 * i + 2].T                                              # (6,2) orthonormal
        stack.append(np.eye(6) - Bi @ Bi.T)
    Cn, _ = _null_space(np.vstack(stack), rtol, atol=1e-10)
    lam = Cn.shape[1]
    d = 6 - lam
    v = k * (2 - lam) - (rank - lam)
    n_links, n_joints, sum_f, v_local = k + 2, 2 * k, 4 * k, 0
    m_gk = d * (n_links - n_joints - 1) + sum_f + v - v_local
    if m_gk != m:
        raise RuntimeError(f"Eq. 7.3 gave {m_gk} but 6 - rank = {m}; inconsistent rank decisions")

    # ---- continuity --------------------------------------------------------------------
    cont_dim, T, second, sD = 0, np.zeros((6, 0)), 0, np.zeros(0)
    if m > 0:
        D = np.zeros((6, m))
        for h, wgt in ((step, -1.0), (step / 2, 2.0)):
            for a in range(m):
                R0, t0 = _exp_twist(h * K[:, a])
                R1, t1, _ = clo.project(R0, t0)
                D[:, a] += wgt * _pose_coords(R1, t1) / h
        sD = np.linalg.svd(D, compute_uv=False)
        cont_dim = int(np.sum(sD > 1e-2))
        # exact second-order forms on K
        if N.shape[1] == 0:
            R2 = K.copy()
        else:
            Qs = []
            for j in range(N.shape[1]):
                Q = np.zeros((m, m))
                for a in range(m):
                    for b in range(m):
                        val = 0.0
                        for i in range(k):
                            wa, va = K[:3, a], K[3:, a]
                            wb, vb = K[:3, b], K[3:, b]
                            ua = np.cross(wa, X[i]) + va
                            ub = np.cross(wb, X[i]) + vb
                            bi = 0.5 * (np.cross(wa, ub) + np.cross(wb, ua))
                            val += N[2 * i:2 * i + 2, j] @ (clo.E[i].T @ bi)
                        Q[a, b] = val
                Qs.append(Q)
            # normalised coordinates: the forms are O(1) unless they vanish
            Z, _ = _null_space(np.vstack(Qs), rtol=1e-8, atol=1e-8)
            R2 = K @ Z
        second = R2.shape[1]
        TD = _orth(D, rtol=1e-2)[:, :cont_dim] if cont_dim else np.zeros((6, 0))
        TD = _orth(K @ (K.T @ TD)) if cont_dim else TD
        if second == cont_dim and (cont_dim == 0 or np.linalg.norm(TD - R2 @ (R2.T @ TD)) < 1e-3):
            T = R2
        else:
            T = TD

    # ---- descriptions --------------------------------------------------------------------
    axle_n = None if axle is None else (axle - c) / L
    cands = _candidates(X, S, wheels, axle_n)
    twists_n, labels, mask = _choose_basis(K, T, cands)

    # back to input coordinates: w unchanged, v_O = L v_c - w x c ; wrench m_O = L m_c + c x f
    def to_orig_twist(tn):
        w, vc = tn[:3], tn[3:] * L
        return np.concatenate([w, vc - np.cross(w, c)])

    def to_orig_wrench(wn):
        f, mc = wn[:3], wn[3:] * L
        return np.concatenate([f, mc + np.cross(c, f)])

    screws, tw, viol = [], [], []
    for a, tn in enumerate(twists_n):
        scr = Screw.from_twist(to_orig_twist(tn), centre=c, scale=L)
        if labels[a] is None:
            labels[a] = _fallback_label(scr, c, S, axle)
        screws.append(scr)
        tw.append(scr.twist())
        xi = tn / np.linalg.norm(tn)
        R0, t0 = _exp_twist(step * xi)
        viol.append(clo.project(R0, t0, keep=xi)[2])
    motions = tuple(f"{'continuous' if cm else 'instantaneous only'}: {lab}"
                    for lab, cm in zip(labels, mask))
    return MobilityReport(
        rank=rank, common=lam,
        common_wrenches=np.array([to_orig_wrench(w) for w in Cn.T]).reshape(lam, 6),
        d=d, redundant=v, redundant_total=2 * k - rank, n_links=n_links, n_joints=n_joints,
        sum_f=sum_f, v_local=v_local, mobility=m, continuous=cont_dim, second_order=second,
        twists=tuple(screws), twist_array=np.array(tw).reshape(len(tw), 6), motions=motions,
        continuous_mask=tuple(mask), violations=np.array(viol),
        wrenches=np.array([to_orig_wrench(w) for w in Wn]),
        singular_values=np.concatenate([sv, np.zeros(6 - sv.size)]), continuity_sv=sD,
        tolerance=rtol, step=step, length_scale=L, centroid=c)


def _line_twist(p, u):
    u = u / np.linalg.norm(u)
    return np.concatenate([u, np.cross(p, u)])


def _pname(idx):
    return ", ".join(f"P{i + 1}" for i in idx)


def _candidates(X, S, wheels, axle):
    """Named candidate twists (label, twist) in normalised coordinates, in order of preference."""
    k = len(X)
    out = []
    # translations along spoke directions
    dirs = []
    for i, s in enumerate(S):
        if not any(np.linalg.norm(np.cross(s, d)) < 1e-9 for d, _ in dirs):
            dirs.append((s, i))
    if len(dirs) == 1:
        out.append(("translation along the (parallel) contacting spokes",
                    np.concatenate([np.zeros(3), S[0]])))
    else:
        for s, i in dirs:
            out.append((f"translation along the spoke at P{i + 1}", np.concatenate([np.zeros(3), s])))
    # lines through contacts: cross-wheel pivot lines first, then each wheel's contact line
    pairs = [(i, j) for i in range(k) for j in range(i + 1, k) if np.linalg.norm(X[i] - X[j]) > 1e-9]
    if wheels is not None:
        pairs.sort(key=lambda ij: wheels[ij[0]] == wheels[ij[1]])
    for i, j in pairs:
        u = X[j] - X[i]
        u = u / np.linalg.norm(u)
        on = [q for q in range(k) if np.linalg.norm(np.cross(X[q] - X[i], u)) < 1e-9]
        if wheels is not None and wheels[i] == wheels[j]:
            same = [q for q in range(k) if wheels[q] == wheels[i]]
            if set(same) <= set(on):
                lab = f"rotation about the line through the {wheels[i]}-wheel contacts ({_pname(same)})"
            else:
                lab = f"rotation about the line through {_pname(on)} ({wheels[i]} wheel)"
        elif len(on) > 2:
            lab = f"rotation about the line through the contacts {_pname(on)}"
        else:
            lab = f"rotation about the pivot line through P{i + 1} and P{j + 1}"
        out.append((lab, _line_twist(X[i], u)))
    # intersections of distinct pencil planes (plane i: s_i . x = s_i . X_i)
    planes = []
    for i, (x, s) in enumerate(zip(X, S)):
        off = float(s @ x)
        for pl in planes:
            if np.linalg.norm(np.cross(pl[0], s)) < 1e-9 and abs(pl[0] @ s * off - pl[1]) < 1e-9:
                pl[2].append(i)
                break
        else:
            planes.append([s, off, [i]])
    for a in range(len(planes)):
        for b in range(a + 1, len(planes)):
            n1, o1, i1 = planes[a]
            n2, o2, i2 = planes[b]
            u = np.cross(n1, n2)
            if np.linalg.norm(u) < 1e-9:
                continue
            p = np.linalg.lstsq(np.vstack([n1, n2]), np.array([o1, o2]), rcond=None)[0]
            lab = (f"rotation about the line where the pencil planes of {{{_pname(i1)}}} and "
                   f"{{{_pname(i2)}}} meet (instantaneous axis of the circular motion of Figs. "
                   f"7.8/7.14; the hubs circle about the parallel virtual axis O)")
            out.append((lab, _line_twist(p, u)))
    if axle is not None:
        out.append(("rotation about the axle", _line_twist(axle[0], axle[1] - axle[0])))
    return out


def _residual(t, B):
    t = t / np.linalg.norm(t)
    if B.shape[1] == 0:
        return 1.0
    return float(np.linalg.norm(t - B @ (B.T @ t)))


def _describe_direction(u, S, axle):
    tags = []
    if axle is not None:
        ax = axle[1] - axle[0]
        ax = ax / np.linalg.norm(ax)
        if np.linalg.norm(np.cross(u, ax)) < 1e-6:
            tags.append("parallel to the axle")
        if len(S) and all(np.linalg.norm(np.cross(S[0], s)) < 1e-9 for s in S):
            nrm = np.cross(ax, S[0])
            if np.linalg.norm(np.cross(u, nrm)) < 1e-6:
                tags.append("normal to the plane of the axle and the spokes")
    if len(S) and all(np.linalg.norm(np.cross(S[0], s)) < 1e-9 for s in S):
        if np.linalg.norm(np.cross(u, S[0])) < 1e-6:
            tags.append("along the spokes")
    return f" ({', '.join(tags)})" if tags else ""


def _choose_basis(K, T, cands):
    """Basis of K: named candidates lying in T first, then candidates in K independent of T, then
    orthogonal fill (label None).  Returns twists (normalised), labels, continuity mask."""
    m, r = K.shape[1], T.shape[1]
    chosen, labels, mask = [], [], []

    def span_of(cont):
        mats = ([] if cont else [T]) + ([np.array(chosen).T] if chosen else [])
        mats = [M for M in mats if M.shape[1]]
        return _orth(np.hstack(mats)) if mats else np.zeros((6, 0))

    for cont, space, target in ((True, T, r), (False, K, m - r)):
        count = lambda: sum(1 for f in mask if f == cont)  # noqa: E731
        for lab, tw in cands:
            if count() >= target:
                break
            if _residual(tw, space) < 1e-6 and _residual(tw, span_of(cont)) > 1e-6:
                chosen.append(tw / np.linalg.norm(tw))
                labels.append(lab)
                mask.append(cont)
        while count() < target:
            span = span_of(cont)
            comp = space - span @ (span.T @ space) if span.shape[1] else space
            chosen.append(_orth(comp, rtol=1e-6)[:, 0])
            labels.append(None)
            mask.append(cont)
    return chosen, labels, mask


def _fallback_label(scr, centroid, S, axle):
    fmt = lambda a: "(" + ", ".join(f"{x:.4g}" for x in np.where(np.abs(a) < 5e-13, 0.0, a)) + ")"  # noqa: E731
    if scr.kind == "translation":
        lab = f"translation along {fmt(scr.direction)}"
    else:
        where = ("the contact centroid " if np.linalg.norm(scr.point - centroid)
                 <= 1e-9 * max(1.0, np.linalg.norm(centroid)) else "")
        kind = "rotation" if scr.kind == "rotation" else f"screw motion (pitch {scr.pitch:.6g})"
        lab = f"{kind} about the axis through {where}{fmt(scr.point)} along {fmt(scr.direction)}"
    return lab + _describe_direction(scr.direction, S, axle)


# --------------------------------------------------------------------------------------------
# Finite motions and the "2-2: parallel & equal" constraint (Eqs. 7.12-7.14)
# --------------------------------------------------------------------------------------------
def _exp_twist(xi):
    """SE(3) exponential of the spatial twist xi = (w, v_O): pose (R, t), q -> R q + t."""
    w, v = xi[:3], xi[3:]
    th = float(np.linalg.norm(w))
    K = _skew(w)
    if th < 1e-8:
        V = np.eye(3) + 0.5 * K + K @ K / 6.0
    else:
        V = np.eye(3) + ((1 - math.cos(th)) / th**2) * K + ((th - math.sin(th)) / th**3) * K @ K
    return _rot(w), V @ v


def follow_motion(contact_points, spoke_directions, twist, step: float, n_steps: int,
                  max_correction: float = 0.3):
    """Follow a continuous motion of the platform from its reference pose.

    Predictor-corrector continuation: at each step, move by the SE(3) exponential of ``step``
    times the instantaneous twist closest to the previous one (normalised to |w| = 1, or |v| = 1
    for a translation: ``step`` is then an angle in rad or a length), then Newton-project onto
    the closure (contacts stay on their spoke lines).  ``twist`` (w, v_O) in the input frame gives
    the initial direction.  Returns a list of n_steps poses (R, t), q -> R q + t in the input
    frame (reference = identity).

    Raises ValueError when the motion is not continuous: if the closure cannot be restored, or if
    the Newton correction exceeds ``max_correction`` times the predicted displacement (both
    measured as rotation angle + displacement of the contact centroid / contact spread).  Along a
    true curve the correction is O(step^2); after a step along an instantaneous-only twist it is
    as large as the step itself.
    """
    P, S = _check_inputs(contact_points, spoke_directions)
    tw = np.asarray(twist, dtype=float)
    if tw.shape != (6,) or not np.all(np.isfinite(tw)) or np.linalg.norm(tw) == 0:
        raise ValueError("twist must be a finite non-zero 6-vector (w, v_O)")
    if not (isinstance(n_steps, (int, np.integer)) and n_steps >= 1):
        raise ValueError(f"n_steps must be a positive integer, got {n_steps!r}")
    if not (isinstance(step, (int, float)) and math.isfinite(step) and step != 0):
        raise ValueError(f"step must be finite and non-zero, got {step!r}")
    clo = _Closure(P, S)
    cen = P.mean(axis=0)
    Ls = max(float(np.max(np.linalg.norm(P - cen, axis=1))), 1e-300)
    rotational = np.linalg.norm(tw[:3]) * Ls > 1e-9 * np.linalg.norm(tw[3:] + np.cross(tw[:3], cen))

    def size(Ra, ta, Rb, tb):
        """Distance between poses a and b: rotation angle + centroid displacement / Ls."""
        return (np.linalg.norm(_rotvec(Rb @ Ra.T))
                + np.linalg.norm((Rb @ cen + tb) - (Ra @ cen + ta)) / Ls)

    R, t = np.eye(3), np.zeros(3)
    prev = tw.copy()
    poses = []
    for _ in range(n_steps):
        Kc, _ = _null_space(clo.jac(R, t), 1e-10)
        xi = Kc @ (Kc.T @ prev)
        if Kc.shape[1] == 0 or np.linalg.norm(xi) < 1e-6 * np.linalg.norm(prev):
            raise ValueError("follow_motion: twist is not an instantaneous motion here")
        xi = xi / (np.linalg.norm(xi[:3]) if rotational else np.linalg.norm(xi[3:]))
        dR, dt = _exp_twist(step * xi)
        Rp, tp = dR @ R, dR @ t + dt
        Rc, tc, res = clo.project(Rp, tp)
        if res > 1e-10 * max(1.0, float(np.max(np.abs(P)))):
            raise ValueError(f"follow_motion: closure residual {res:.3g} after projection; the "
                             f"motion is not continuous")
        if size(Rp, tp, Rc, tc) > max_correction * size(R, t, Rp, tp):
            raise ValueError("follow_motion: the Newton correction is as large as the step; the "
                             "twist is an instantaneous-only motion")
        R, t = Rc, tc
        poses.append((R.copy(), t.copy()))
        prev = xi
    return poses


def spoke_extensions(contact_points, spoke_directions, R, t) -> np.ndarray:
    """(k,) change of each spoke length when the platform is at pose (R, t) with the contacts
    fixed: the contact, seen from the platform, sits at P_i + lambda_i s_i (+ residual off-line)."""
    P, S = _check_inputs(contact_points, spoke_directions)
    R = np.asarray(R, dtype=float)
    t = np.asarray(t, dtype=float)
    q = (P - t) @ R
    return np.einsum("ki,ki->k", q - P, S)


# --------------------------------------------------------------------------------------------
# Closed forms of Eqs. 7.12-7.17 and 8.1-8.4: compiled C (generated/parloco_impass_topology.c,
# derived by SymPy in derive/robots/impass_topology.py). These wrappers validate, call C and
# wrap the results; ValueError names the offending argument.
# --------------------------------------------------------------------------------------------
#: phi of "2-2: parallel & equal" stays within +-PHI_LIMIT (120 deg) on the hub's arc
#: (PARLOCO_IMPASS_PHI_LIMIT in parloco_impass_topology.h; a test checks they agree).
PHI_LIMIT = 2.0943951023931957  # the double nearest 2 pi / 3 (2 * math.pi / 3 is one ulp less)
#: |C_i| / (2 r^2) at or below this is reported as the Eq. 7.14 singularity phi = +-60 deg
#: (PARLOCO_IMPASS_SINGULAR_TOLERANCE).
SINGULAR_TOLERANCE = 1e-9


def _number(value, name: str) -> float:
    try:
        number = float(value)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be a number, got {value!r}") from None
    if not math.isfinite(number):
        raise ValueError(f"{name} must be finite, got {value!r}")
    if abs(number) > TOPOLOGY_RANGE:
        raise ValueError(f"{name} must be at most {TOPOLOGY_RANGE:g} in magnitude "
                         f"(PARLOCO_IMPASS_TOPOLOGY_RANGE), got {value!r}")
    return number


#: Largest |input| of the Ch. 7-8 functions (PARLOCO_IMPASS_TOPOLOGY_RANGE in C).
TOPOLOGY_RANGE = 1e6


def _positive(value, name: str) -> float:
    number = _number(value, name)
    if not number > 0.0:
        raise ValueError(f"{name} must be > 0, got {value!r}")
    return number


def _nonnegative(value, name: str) -> float:
    number = _number(value, name)
    if not number >= 0.0:
        raise ValueError(f"{name} must be >= 0, got {value!r}")
    return number


def _float_array(value, name: str) -> np.ndarray:
    """``value`` as a C-contiguous float64 array of its own shape (0-d for a scalar)."""
    try:
        return np.array(value, dtype=np.float64, order="C")
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be numeric, got {value!r}") from None


_FLOATS = (float, np.float64)  # scalars that take the single-call fast paths


def _axle_length(geometry) -> float:
    if geometry is None:  # the default, without building (and validating) a Geometry per call
        return Geometry.axle_length
    return _geometry_lengths(geometry)[0]


def _doubles(n: int):
    return ffi.new(f"double[{n}]")


def _bad(status: int, function: str) -> None:  # pragma: no cover - every input is checked first
    raise ValueError(f"{function}: invalid input ({Status(status).name})")


class Constraint(NamedTuple):
    """A scalar constraint at a point: ``residual`` (zero on the constraint) and its
    ``gradient`` (2,) with respect to the two spoke lengths."""

    residual: float
    gradient: np.ndarray


def two_spoke_constraint(l1, l2, c) -> Constraint:
    """Eq. 7.12 for two spokes of one wheel 60 deg apart touching the ground a chord c apart:
    residual ``l1^2 + l2^2 - l1 l2 - c^2`` and its gradient ``(2 l1 - l2, 2 l2 - l1)``.

    "2-2: parallel & equal" and "2-1 / 1-2: parallel & equal" keep it at zero (no slip); for
    "1-1: skew" see :func:`skew_constraint`. Lengths in any unit; c > 0.
    """
    a, b = _nonnegative(l1, "l1"), _nonnegative(l2, "l2")
    chord = _positive(c, "c")
    out = _doubles(3)
    lib.parloco_impass_two_spoke_constraint(a, b, chord, out)
    return Constraint(out[0], np.array([out[1], out[2]]))


def lengths_from_phi(phi, c, *, derivatives: bool = False):
    """Spoke lengths ``(l1, l2)`` of "2-2: parallel & equal" at hub angle phi (Eq. 7.13, in its
    consistent form ``[[sqrt3 r^2, r^2], [-sqrt3 r^2, r^2]] [sin phi, cos phi]^T =
    [l1^2 - 2r^2, l2^2 - 2r^2]^T`` with r = c / sqrt 3).

    phi (rad) is the hub's angle about the centre O of its circle, from the axis that runs from
    the midpoint of P1P2 through O: phi = 0 gives l1 = l2 = c; |phi| <= 2 pi/3 (PHI_LIMIT, where a
    length reaches 0). l1 = 2r cos(phi/2 - 30 deg), l2 = 2r cos(phi/2 + 30 deg). ``phi`` may be
    an array (the loop runs in C); then l1 and l2 are arrays of its shape. With
    ``derivatives=True`` also returns dl1/dphi and dl2/dphi. Raises ValueError for phi outside
    the arc, NaN, or c <= 0.
    """
    chord = _positive(c, "c")
    if type(phi) in _FLOATS and math.isfinite(phi):  # one angle: the single C call
        out = _doubles(4)
        if lib.parloco_impass_lengths_from_phi(phi, chord, out) == Status.OK:
            values = (out[0], out[1], out[2], out[3])
            return values if derivatives else values[:2]
    angles = _float_array(phi, "phi")
    if not np.all(np.isfinite(angles)):
        raise ValueError("phi contains NaN or inf")
    out = np.empty(angles.shape + (4,))
    status = np.empty(angles.shape, dtype=np.intc)
    lib.parloco_impass_lengths_from_phi_batch(angles.size, double_ptr(angles), chord,
                                              double_ptr(out), int_ptr(status))
    if np.any(status != Status.OK):
        bad = np.flatnonzero(status.ravel() != Status.OK)[0]
        if status.ravel()[bad] == Status.UNREACHABLE:
            raise ValueError(f"phi = {angles.ravel()[bad]!r} is outside the hub's arc "
                             f"|phi| <= 2 pi/3 (a spoke length would be negative)")
        _bad(int(status.ravel()[bad]), "lengths_from_phi")
    columns = [out[..., i] if angles.ndim else float(out[..., i]) for i in range(4)]
    return tuple(columns) if derivatives else (columns[0], columns[1])


def phi_from_lengths(l1, l2, c, *, tolerance: float = 1e-9):
    """phi of "2-2: parallel & equal" from the sensed spoke lengths (Eq. 7.13, consistent form,
    solved for sin phi and cos phi): ``atan2((l1^2 - l2^2) / sqrt 3, l1^2 + l2^2 - 4 c^2 / 3)``.

    Raises ValueError (naming l1, l2) when the lengths violate Eq. 7.12 by more than
    ``tolerance`` relative to c^2 -- no hub position fits them. ``l1`` and ``l2`` may be arrays
    (broadcast; the loop runs in C).
    """
    chord = _positive(c, "c")
    tol = _nonnegative(tolerance, "tolerance")
    if type(l1) in _FLOATS and type(l2) in _FLOATS:  # two lengths: the single C call
        phi = _doubles(1)
        if lib.parloco_impass_phi_from_lengths(l1, l2, chord, tol, phi, ffi.NULL) == Status.OK:
            return phi[0]
    try:
        a, b = np.broadcast_arrays(_float_array(l1, "l1"), _float_array(l2, "l2"))
    except ValueError as exc:
        if str(exc).startswith("l"):
            raise
        raise ValueError("l1 and l2 must broadcast to one shape") from None
    for array, name in ((a, "l1"), (b, "l2")):
        if not np.all(np.isfinite(array)):
            raise ValueError(f"{name} contains NaN or inf")
        if np.any(array < 0.0):
            raise ValueError(f"{name} must be >= 0")
    pairs = np.array(np.stack([a, b], axis=-1), order="C")
    phi = np.empty(a.shape)
    status = np.empty(a.shape, dtype=np.intc)
    lib.parloco_impass_phi_from_lengths_batch(a.size, double_ptr(pairs), chord, tol,
                                              double_ptr(phi), int_ptr(status))
    if np.any(status != Status.OK):
        bad = np.flatnonzero(status.ravel() != Status.OK)[0]
        x, y = pairs.reshape(-1, 2)[bad]
        if status.ravel()[bad] == Status.BAD_INPUT:
            raise ValueError(f"l1, l2 = {x!r}, {y!r}: lengths must be at most {TOPOLOGY_RANGE:g} "
                             "(PARLOCO_IMPASS_TOPOLOGY_RANGE)")
        with np.errstate(all="ignore"):  # a c near 1e-308 overflows the message's residual
            residual = (x * x + y * y - x * y - chord * chord) / (chord * chord)
        raise ValueError(f"l1, l2 = {x!r}, {y!r} do not satisfy Eq. 7.12 for c = {chord!r}: "
                         f"(l1^2 + l2^2 - l1 l2 - c^2) / c^2 = {residual:.3g}, tolerance {tol:g}")
    return phi if a.ndim else float(phi)


class PhiRate(NamedTuple):
    """Eq. 7.14 at one configuration of "2-2: parallel & equal".

    ``phi`` [rad], ``phi_rate`` [rad/s] (least squares of both lines of Eq. 7.14, so defined
    everywhere on the arc), the thesis's ``c1 = sqrt3 r^2 cos phi - r^2 sin phi`` and
    ``c2 = -sqrt3 r^2 cos phi - r^2 sin phi`` [length^2], ``rate_residual`` = the time
    derivative of Eq. 7.12 over c^2 [1/s] (zero when the rates keep the contacts fixed), and
    ``singular``: phi = +-60 deg, where C1 or C2 vanishes and that spoke's rate does not
    determine phi-dot."""

    phi: float
    phi_rate: float
    c1: float
    c2: float
    rate_residual: float
    singular: bool


def phi_rate(l1, l2, l1_rate, l2_rate, c, *, tolerance: float = 1e-9) -> PhiRate:
    """phi-dot of "2-2: parallel & equal" from the spoke rates (Eq. 7.14, second line with
    l2-dot): C1 phi' = 2 l1 l1', C2 phi' = 2 l2 l2'.

    At the forward singularity phi = +-60 deg (one spoke along a diameter, length 2c/sqrt 3)
    the result is still returned, with ``singular=True`` and a
    :class:`parloco_gen.SingularConfigurationWarning`: with only that pair of spokes locked
    phi has an infinitesimal motion (Sec. 7.2.2). Raises ValueError as :func:`phi_from_lengths`.
    """
    a, b = _nonnegative(l1, "l1"), _nonnegative(l2, "l2")
    a_rate, b_rate = _number(l1_rate, "l1_rate"), _number(l2_rate, "l2_rate")
    chord = _positive(c, "c")
    tol = _nonnegative(tolerance, "tolerance")
    out = _doubles(5)
    status = lib.parloco_impass_phi_rate(a, b, a_rate, b_rate, chord, tol, out)
    if status == Status.NO_SOLUTION:
        phi_from_lengths(a, b, chord, tolerance=tol)  # raises with the residual
    if status not in (Status.OK, Status.SINGULAR):
        _bad(status, "phi_rate")
    scale = 2.0 * chord * chord / 3.0  # 2 r^2
    singular = status == Status.SINGULAR
    if singular:
        warnings.warn(f"phi = {math.degrees(out[0]):.6f} deg is the Eq. 7.14 singularity "
                      "(phi = +-60 deg): one spoke's rate does not determine phi-dot",
                      SingularConfigurationWarning, stacklevel=2)
    return PhiRate(out[0], out[1], out[2] * scale, out[3] * scale, out[4], singular)


class PhiRange(NamedTuple):
    """The effective range of phi (Figs. 7.10-7.11): closed ``intervals`` ((lo, hi), ...) in
    increasing order [rad] and their ``kind``: "empty", "continuous" or "three pieces"."""

    intervals: tuple
    kind: str

    def contains(self, phi, atol: float = 0.0):
        """Whether phi (scalar or array) lies in the range (within ``atol`` rad)."""
        angles = np.asarray(phi, dtype=np.float64)
        inside = np.zeros(angles.shape, dtype=bool)
        for lo, hi in self.intervals:
            inside |= (angles >= lo - atol) & (angles <= hi + atol)
        return inside if angles.ndim else bool(inside)


_RANGE_KINDS = {0: "empty", 1: "continuous", 3: "three pieces"}


def phi_range(c, l_min, l_max) -> PhiRange:
    """The effective range of phi of "2-2: parallel & equal" for spokes limited to
    [l_min, l_max] (Figs. 7.9-7.11 with the corrected bounds).

    The set of phi on the hub's arc with both lengths within the limits. For
    l_min <= c <= l_max it contains phi = 0 and is one piece when l_max >= 2c/sqrt 3 (the
    printed c/sqrt 3 is a misprint), three pieces when c <= l_max < 2c/sqrt 3 *and* l_min is
    at most the threshold of :func:`phi_range_bounds`, and otherwise one (the middle) piece. It is
    empty when l_max < c or l_min > c (Fig. 7.11).
    """
    chord = _positive(c, "c")
    low = _nonnegative(l_min, "l_min")
    high = _nonnegative(l_max, "l_max")
    if high < low:
        raise ValueError(f"l_max = {l_max!r} must be >= l_min = {l_min!r}")
    intervals = _doubles(2 * lib.PARLOCO_IMPASS_MAX_PHI_PIECES)
    count = ffi.new("int *")
    status = lib.parloco_impass_phi_range(chord, low, high, intervals, count)
    if status != Status.OK:
        _bad(status, "phi_range")
    n = int(count[0])
    return PhiRange(tuple((intervals[2 * i], intervals[2 * i + 1]) for i in range(n)),
                    _RANGE_KINDS[n])


class PhiRangeBounds(NamedTuple):
    """The bounds that classify :func:`phi_range` for a given c and l_max: ``c`` (empty below
    it), ``longest`` = 2c/sqrt 3 (continuous at or above it) and ``three_piece_threshold``, the
    largest l_min giving three pieces (-inf when no l_min does)."""

    c: float
    longest: float
    three_piece_threshold: float


def phi_range_bounds(c, l_max) -> PhiRangeBounds:
    """See :class:`PhiRangeBounds`; threshold (l_max - sqrt(4c^2 - 3 l_max^2)) / 2 from Eq. 7.12."""
    chord, high = _positive(c, "c"), _nonnegative(l_max, "l_max")
    out = _doubles(3)
    status = lib.parloco_impass_phi_range_bounds(chord, high, out)
    if status != Status.OK:
        _bad(status, "phi_range_bounds")
    return PhiRangeBounds(out[0], out[1], out[2])


class AxleCircle(NamedTuple):
    """The axle's circular path in "2-2: parallel & equal" (Fig. 7.8), in the chord frame:
    origin at the midpoint of P1P2, x from P1 to P2, y normal to the ground toward the hub
    (wheel plane). ``radius`` r = c/sqrt 3, ``offset`` a = c/(2 sqrt 3) (O's distance from
    P1P2), ``centre`` O (2,), ``hub`` H (2,) at the given phi."""

    radius: float
    offset: float
    centre: np.ndarray
    hub: np.ndarray


def axle_circle(c, phi=0.0) -> AxleCircle:
    """The hub's circle of "2-2: parallel & equal" and the hub at phi (see :class:`AxleCircle`)."""
    chord, angle = _positive(c, "c"), _number(phi, "phi")
    out = _doubles(6)
    lib.parloco_impass_axle_circle(chord, angle, out)
    return AxleCircle(out[0], out[1], np.array([out[2], out[3]]), np.array([out[4], out[5]]))


def skew_constraint(d1, d2, e, geometry=None) -> Constraint:
    """Eq. 7.17 of "1-1: skew": residual ``d1^2 + d2^2 - d1 d2 - (e^2 - l_a^2)`` and its gradient
    in (d1, d2); d1 the right, d2 the left contacting spoke, e = |P1P2|, l_a the axle length
    (``geometry.axle_length``)."""
    a, b = _nonnegative(d1, "d1"), _nonnegative(d2, "d2")
    distance = _positive(e, "e")
    out = _doubles(3)
    lib.parloco_impass_skew_constraint(a, b, distance, _axle_length(geometry), out)
    return Constraint(out[0], np.array([out[1], out[2]]))


def skew_chord(e, geometry=None) -> float:
    """c = sqrt(e^2 - l_a^2): with it "1-1: skew" obeys Eqs. 7.12-7.14 (Eq. 7.17, Fig. 9.8)."""
    distance = _positive(e, "e")
    axle = _axle_length(geometry)
    out = _doubles(1)
    status = lib.parloco_impass_skew_chord(distance, axle, out)
    if status == Status.NO_SOLUTION:
        raise ValueError(f"e = {e!r} is shorter than the axle ({axle!r}): the contacting spokes "
                         f"are normal to the axle, so their contacts are at least l_a apart")
    if status != Status.OK:
        _bad(status, "skew_chord")
    return out[0]


class TurningStep(NamedTuple):
    """One step of steady state turning (Sec. 8.4, Fig. 8.7), lengths in the geometry's unit:
    ``e`` = |A1A2| and ``g`` = the inner contact circle's radius (Eq. 8.1); ``f``, ``h`` the
    same for the next pair (Eq. 8.3; = e, g when j = 1); ``c`` = |A1B1| (Eq. 8.4; = l when
    j = 1); ``heading_change`` Delta phi [rad] (Eq. 8.2, or 8.4 when j != 1), positive for the
    turn toward the inner (shorter-spoked) wheel."""

    e: float
    g: float
    f: float
    h: float
    c: float
    heading_change: float


def turning_step(l, k, j=1.0, geometry=None) -> TurningStep:
    """Eqs. 8.1-8.4: one step of steady state turning with inner spokes l (current) and j l
    (next), outer spokes k l and k j l (k > 1; "jl^2" of Eq. 8.4 is j * l^2), axle length
    w = ``geometry.axle_length``. The heading is the normal to the pivot line; both pivot
    lines of the "2-2: parallel & unequal" stance meet the axle line at the centre O on the
    ground, g = |O A1| away from the inner contact."""
    length, ratio, next_ratio = _positive(l, "l"), _number(k, "k"), _positive(j, "j")
    if not ratio > 1.0:
        raise ValueError(f"k must be > 1 (the outer spoke longer; mirror the wheels for a turn "
                         f"the other way), got {k!r}")
    w = _axle_length(geometry)
    if next_ratio == 1.0:
        out = _doubles(3)
        status = lib.parloco_impass_turning_step(length, ratio, w, out)
        values = (out[0], out[1], out[0], out[1], length, out[2])
    else:
        out = _doubles(6)
        status = lib.parloco_impass_turning_step_general(length, ratio, next_ratio, w, out)
        values = tuple(out[i] for i in range(6))
    if status != Status.OK:
        _bad(status, "turning_step")
    return TurningStep(*values)


def turning_ratio(l, heading_change, geometry=None) -> tuple:
    """Eqs. 8.1-8.2 inverted: ``(k, g)``, the spoke ratio and inner radius that turn the heading
    by ``heading_change`` (0 < heading_change < 60 deg, rad) per step with inner spokes l."""
    length, step = _positive(l, "l"), _positive(heading_change, "heading_change")
    out = _doubles(2)
    status = lib.parloco_impass_turning_ratio(length, step, _axle_length(geometry), out)
    if status == Status.UNREACHABLE:
        raise ValueError(f"heading_change must be below 60 deg per step (the limit k -> inf), "
                         f"got {math.degrees(step):.6g} deg")
    if status != Status.OK:
        _bad(status, "turning_ratio")
    return out[0], out[1]


# --------------------------------------------------------------------------------------------
# Steering planner (Sec. 6.2 and 8.3-8.4; the thesis leaves planning to future work)
# --------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class Stance:
    """One stance of a plan: which spoke tips touch the ground and how long they are.

    ``left`` / ``right``: ((slot, length), ...) in the slot numbering of :func:`spoke_direction`
    (the robot rolls forward, so each newly touching spoke is the slot before the last one);
    ``name``: the contact case computed from this geometry; ``heading``: the heading after the
    stance relative to the start [rad] (positive = left); ``note``: what happens."""

    name: str
    left: tuple
    right: tuple
    heading: float
    note: str

    def contact_case(self, geometry=None) -> "ContactCase":
        """The stance as a :class:`ContactCase` at wheel phase 0 (its name is ``name``);
        ``geometry``: the one the plan was made for (default Table 9.1)."""
        contacts = tuple(Contact(LEFT, s, d) for s, d in self.left) + \
            tuple(Contact(RIGHT, s, d) for s, d in self.right)
        return ContactCase(Geometry() if geometry is None else geometry, 0.0, contacts)


@dataclass(frozen=True)
class TurnPlan:
    """A proposed steering sequence (see :func:`plan_turn`).

    ``heading_change`` requested [rad]; ``direction`` "left", "right" or "straight";
    ``steps``: steady-turning steps n, each turning by ``heading_per_step``;
    ``inner_length`` l, ``ratio`` k, ``outer_length`` k l of the turning spokes,
    ``walking_length`` of the straight stances; ``radius`` g and ``outer_radius`` k g of the
    contact circles about the turning centre O (Eq. 8.1); ``stances``: the sequence;
    ``assumptions``: what the plan takes for granted."""

    heading_change: float
    direction: str
    steps: int
    heading_per_step: float
    inner_length: float
    ratio: float
    outer_length: float
    walking_length: float
    radius: float
    outer_radius: float
    stances: tuple
    assumptions: tuple

    def summary(self) -> str:
        lines = [f"{self.direction} turn of {math.degrees(self.heading_change):.4f} deg: "
                 f"{self.steps} steps of {math.degrees(self.heading_per_step):.4f} deg, "
                 f"k = {self.ratio:.6f} (spokes {self.inner_length:g} / {self.outer_length:.6g}), "
                 f"contact circles g = {self.radius:.6g}, k g = {self.outer_radius:.6g}"]
        for i, stance in enumerate(self.stances):
            lines.append(f"  {i:3d}. {stance.name:26s} heading {math.degrees(stance.heading):9.4f}"
                         f" deg  {stance.note}")
        return "\n".join(lines)


PLAN_ASSUMPTIONS = (
    "flat ground, no slip, both wheels in phase (Sec. 6.1, assumptions 1-3); the body's "
    "rotation about the axle (the tail) is not planned",
    "steady state turning (Sec. 8.4): the inner spokes keep length l and the outer k l (j = 1 "
    "in Eq. 8.4), so every step turns the heading by the same Delta phi of Eq. 8.2 about the "
    "same centre O; n is the fewest steps with k l <= l_max, and k is then solved exactly from "
    "Eqs. 8.1-8.2",
    "turning gait transition (Sec. 6.2, 8.3, Fig. 8.6): one contact changes per stance; entry "
    "1-1: parallel & equal -> 2-1: parallel & equal -> 1-1: skew -> 1-2: parallel & unequal -> "
    "1-1: parallel & unequal (mirrored for a right turn), exit the reverse with the roles of the "
    "wheels swapped. The thesis's text goes from 1-1: skew to 2-2: parallel & unequal in one "
    "move; the plan splits it into single contact changes",
    "the transitions are taken as heading-neutral: the two DOF of 1-1: skew are assumed to be "
    "used to land the next pair with its pivot line parallel to the previous one. The thesis "
    "gives no formula for the heading change of a transition, and this plan does not verify "
    "that the skew stance can reach that landing; only the steady-state steps are exact",
)


def plan_turn(heading_change, spoke_length=12.0, geometry=None, *, walking_length=None,
              l_min: float = 0.0, l_max=None, steps=None, entry: bool = True,
              exit: bool = True) -> TurnPlan:
    """Propose the contact-case sequence and spoke ratios for a heading change (rad, positive =
    left). Beyond the thesis, which leaves planning to future work (Sec. 8.4).

    ``spoke_length`` l: the inner (shorter) contacting spoke during the turn; the outer spoke is
    k l. ``walking_length``: the spokes of the straight-walking stances before and after
    (default l). ``l_min``, ``l_max``: the spoke's limits (default 0 and the geometry's
    ``spoke_length``, the only limit the thesis names; pass the real stroke). ``steps``: the
    number of steady-turning steps (default: the fewest with k l <= l_max; more steps give a
    smaller k and a wider turn). ``entry`` / ``exit``: include the turning gait transitions from
    and back to straight walking. See ``PLAN_ASSUMPTIONS`` (also ``plan.assumptions``).
    """
    target = _number(heading_change, "heading_change")
    geometry = Geometry() if geometry is None else geometry
    axle, rod = _geometry_lengths(geometry)
    inner = _positive(spoke_length, "spoke_length")
    walking = inner if walking_length is None else _positive(walking_length, "walking_length")
    low = _nonnegative(l_min, "l_min")
    high = rod if l_max is None else _positive(l_max, "l_max")
    if high > rod:
        raise ValueError(f"l_max = {l_max!r} exceeds the geometry's spoke_length {rod!r}")
    for value, name in ((inner, "spoke_length"), (walking, "walking_length")):
        if not low <= value <= high:
            raise ValueError(f"{name} = {value!r} is outside [l_min, l_max] = [{low!r}, {high!r}]")
    direction = "straight" if target == 0.0 else ("left" if target > 0.0 else "right")
    start = Stance("1-1: parallel & equal", ((0, walking),), ((0, walking),), 0.0,
                   "straight walking (Sec. 6.2)")
    if direction == "straight":
        if steps not in (None, 0):
            raise ValueError(f"steps must be 0 or None for heading_change = 0, got {steps!r}")
        return TurnPlan(0.0, direction, 0, 0.0, inner, 1.0, inner, walking, math.inf, math.inf,
                        (start,), PLAN_ASSUMPTIONS)
    k_max = high / inner
    if not k_max > 1.0:
        raise ValueError(f"spoke_length = {inner!r} leaves no room to turn: the outer spoke k l "
                         f"must exceed it within l_max = {high!r}")
    widest = turning_step(inner, k_max, 1.0, geometry).heading_change
    fewest = max(1, math.ceil(abs(target) / widest - 1e-12))
    if steps is None:
        n = fewest
    else:
        if not isinstance(steps, (int, np.integer)) or steps < fewest:
            raise ValueError(f"steps must be an integer >= {fewest} (the fewest with k l <= "
                             f"l_max for this heading_change), got {steps!r}")
        n = int(steps)
    per_step = abs(target) / n
    k, radius = turning_ratio(inner, per_step, geometry)
    k = min(k, k_max)  # rounding: with n == fewest the bound can be tight
    outer = k * inner
    sign = 1.0 if direction == "left" else -1.0

    def stance(inner_contacts, outer_contacts, heading, note):
        left, right = (inner_contacts, outer_contacts) if sign > 0 else (outer_contacts, inner_contacts)
        contacts = tuple(Contact(LEFT, s % 6, d) for s, d in left) + \
            tuple(Contact(RIGHT, s % 6, d) for s, d in right)
        name = ContactCase(geometry, 0.0, contacts).name  # computed from the geometry
        return Stance(name, tuple((s % 6, d) for s, d in left), tuple((s % 6, d) for s, d in right),
                      heading, note)

    side = direction
    other = "right" if side == "left" else "left"
    stances = [start] if entry else []
    slot = 0
    if entry:
        nxt = slot - 1
        stances += [
            stance(((slot, walking), (nxt, inner)), ((slot, walking),), 0.0,
                   f"the {side} (inner) wheel's next spoke lands at length l"),
            stance(((nxt, inner),), ((slot, walking),), 0.0,
                   f"the {side} wheel's old spoke lifts: pivot line skew to the axle"),
            stance(((nxt, inner),), ((slot, walking), (nxt, outer)), 0.0,
                   f"the {other} (outer) wheel's next spoke lands at k l (skew DOF used to tilt "
                   f"the axle)"),
            stance(((nxt, inner),), ((nxt, outer),), 0.0,
                   "steady state turning starts: the pivot line meets the axle line at O"),
        ]
        slot = nxt
    else:
        stances.append(stance(((slot, inner),), ((slot, outer),), 0.0,
                              "steady state turning (start)"))
    heading = 0.0
    for i in range(n):
        nxt = slot - 1
        heading += sign * per_step
        stances += [
            stance(((slot, inner), (nxt, inner)), ((slot, outer), (nxt, outer)), heading,
                   f"step {i + 1}/{n}: the next pair lands; both pivot lines meet the axle at O "
                   f"(Eqs. 8.1-8.2)"),
            stance(((nxt, inner),), ((nxt, outer),), heading, "the previous pair lifts"),
        ]
        slot = nxt
    if exit:
        nxt = slot - 1
        stances += [
            stance(((slot, inner), (nxt, walking)), ((slot, outer),), heading,
                   f"the {side} wheel's next spoke lands at the walking length"),
            stance(((nxt, walking),), ((slot, outer),), heading,
                   f"the {side} wheel's turning spoke lifts: pivot line skew to the axle"),
            stance(((nxt, walking),), ((slot, outer), (nxt, walking)), heading,
                   f"the {other} wheel's next spoke lands at the walking length"),
            stance(((nxt, walking),), ((nxt, walking),), heading, "straight walking again"),
        ]
    return TurnPlan(target, direction, n, per_step, inner, k, outer, walking, radius, k * radius,
                    tuple(stances), PLAN_ASSUMPTIONS)
