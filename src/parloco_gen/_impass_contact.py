"""IMPASS's contact cases (thesis Sec. 6.1 and Ch. 7): which spoke tips touch, and their name.

The nomenclature "n1-n2: parallel & equal / parallel & unequal / skew" (Sec. 6.1) counts the
touching spokes of the left and right wheel and relates them: parallel when two touching spokes
of different wheels have the same direction, "equal" when such spokes are also equally long,
skew otherwise. :func:`contact_case` builds the cases of Ch. 7 by name; the Fig. 7.18 cases are
reconstructed (the figure is missing from the thesis copy): 1-3, 2-3 and 3-3 "parallel &
unequal". A :class:`ContactCase` knows its contact points and spoke directions in the body frame
(``_impass_wheels``) and computes its own name and ``mobility``.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass

import numpy as np

from ._impass_mobility import MobilityReport, mobility
from ._impass_wheels import LEFT, RIGHT, Geometry, _geometry_lengths, spoke_direction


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
