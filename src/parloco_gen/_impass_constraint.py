"""The "2-2: parallel & equal" constraint and its "1-1: skew" twin (thesis Eqs. 7.12-7.17).

Two spokes of one wheel, 60 deg apart, touching the ground a chord c apart keep Eq. 7.12; the
hub then travels on a circle of radius r = c/sqrt 3 (Fig. 7.8), at angle phi (Eq. 7.13), with
the rates of Eq. 7.14 and the effective range of Figs. 7.9-7.11. "1-1: skew" obeys the same
equations with c = sqrt(e^2 - l_a^2) (Eq. 7.17). Compiled C (generated/parloco_impass_topology.c,
derived by SymPy in derive/robots/impass_topology.py); these wrappers validate, call C and wrap
the results.

Thesis vs computed (evidence in tests/test_impass_closed_forms.py)
------------------------------------------------------------------
* Eq. 7.13 (consistent form, phi from the axis that runs from the midpoint of P1P2 through O):
  [[sqrt3 r^2, r^2], [-sqrt3 r^2, r^2]] [sin phi, cos phi]^T = [l1^2 - 2r^2, l2^2 - 2r^2]^T; the
  printed matrix fails at every point (at phi = 0 it gives (2 + sqrt3) r^2 instead of c^2).
  Eq. 7.14's second line has l2-dot. Cross-references "Eq.(7.11)" in Sec. 7.2.2/7.3 mean Eq. 7.12.
* Figs. 7.10-7.11: phi's range is continuous when l_max >= 2c/sqrt 3 (printed c/sqrt 3), three
  pieces when c <= l_max < 2c/sqrt 3, and empty when l_max < c or l_min > c.
"""

from __future__ import annotations

import math
import warnings
from typing import NamedTuple

import numpy as np

from ._arrays import _DOUBLES, double_ptr, int_ptr
from ._core import ffi, lib
from ._errors import SingularConfigurationWarning, Status
from ._impass_closed_form_inputs import (_FLOATS, TOPOLOGY_RANGE, _axle_length, _bad, _doubles,
                                         _float_array, _nonnegative, _number, _positive)


#: phi of "2-2: parallel & equal" stays within +-PHI_LIMIT (120 deg) on the hub's arc
#: (PARLOCO_IMPASS_PHI_LIMIT in parloco_impass_topology.h; a test checks they agree).
PHI_LIMIT = 2.0943951023931957  # the double nearest 2 pi / 3 (2 * math.pi / 3 is one ulp less)
#: |C_i| / (2 r^2) at or below this is reported as the Eq. 7.14 singularity phi = +-60 deg
#: (PARLOCO_IMPASS_SINGULAR_TOLERANCE).
SINGULAR_TOLERANCE = 1e-9
_from_buffer = ffi.from_buffer
_INT_POINTER = ffi.typeof("int *")
_new_tuple = tuple.__new__  # a NamedTuple from its values without its Python-level __new__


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
    out = np.empty(3)  # the residual, then the gradient
    lib.parloco_impass_two_spoke_constraint(a, b, chord, _from_buffer(_DOUBLES, out))
    return _new_tuple(Constraint, (out.item(0), out[1:]))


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
        a, b = np.broadcast_arrays(_as_floats(l1, "l1"), _as_floats(l2, "l2"))
    except ValueError as exc:
        if str(exc).startswith("l"):
            raise
        raise ValueError("l1 and l2 must broadcast to one shape") from None
    pairs = np.stack([a, b], axis=-1)  # a new C-contiguous array
    phi = np.empty(a.shape)
    status = np.empty(a.shape, dtype=np.intc)
    lib.parloco_impass_phi_from_lengths_batch(a.size, double_ptr(pairs), chord, tol,
                                              double_ptr(phi), int_ptr(status))
    if status.any():  # C flags NaN/inf and negative lengths too: name them as before
        for array, name in ((a, "l1"), (b, "l2")):
            if not np.all(np.isfinite(array)):
                raise ValueError(f"{name} contains NaN or inf")
            if np.any(array < 0.0):
                raise ValueError(f"{name} must be >= 0")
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


def _as_floats(value, name: str) -> np.ndarray:
    """``value`` as a float64 array (no copy when it is one: the batch copies it into pairs)."""
    try:
        return np.asarray(value, dtype=np.float64)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be numeric, got {value!r}") from None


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
    if status != 0:
        if status == Status.NO_SOLUTION:
            phi_from_lengths(a, b, chord, tolerance=tol)  # raises with the residual
        if status != Status.SINGULAR:
            _bad(status, "phi_rate")
    scale = 2.0 * chord * chord / 3.0  # 2 r^2
    singular = status == 2  # Status.SINGULAR
    phi = out[0]
    if singular:
        warnings.warn(f"phi = {math.degrees(phi):.6f} deg is the Eq. 7.14 singularity "
                      "(phi = +-60 deg): one spoke's rate does not determine phi-dot",
                      SingularConfigurationWarning, stacklevel=2)
    return _new_tuple(PhiRate, (phi, out[1], out[2] * scale, out[3] * scale, out[4], singular))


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
_MAX_BOUNDS = 2 * lib.PARLOCO_IMPASS_MAX_PHI_PIECES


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
    intervals = _doubles(_MAX_BOUNDS)
    count = ffi.new(_INT_POINTER)
    status = lib.parloco_impass_phi_range(chord, low, high, intervals, count)
    if status != 0:
        _bad(status, "phi_range")
    n = count[0]
    bounds = ffi.unpack(intervals, 2 * n)
    return _new_tuple(PhiRange, (tuple(zip(bounds[::2], bounds[1::2])), _RANGE_KINDS[n]))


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
    if status != 0:
        _bad(status, "phi_range_bounds")
    return _new_tuple(PhiRangeBounds, ffi.unpack(out, 3))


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
    out = np.empty(6)  # radius, offset, centre (2), hub (2)
    lib.parloco_impass_axle_circle(chord, angle, _from_buffer(_DOUBLES, out))
    return _new_tuple(AxleCircle, (out.item(0), out.item(1), out[2:4], out[4:]))


def skew_constraint(d1, d2, e, geometry=None) -> Constraint:
    """Eq. 7.17 of "1-1: skew": residual ``d1^2 + d2^2 - d1 d2 - (e^2 - l_a^2)`` and its gradient
    in (d1, d2); d1 the right, d2 the left contacting spoke, e = |P1P2|, l_a the axle length
    (``geometry.axle_length``)."""
    a, b = _nonnegative(d1, "d1"), _nonnegative(d2, "d2")
    distance = _positive(e, "e")
    out = np.empty(3)  # the residual, then the gradient
    lib.parloco_impass_skew_constraint(a, b, distance, _axle_length(geometry),
                                       _from_buffer(_DOUBLES, out))
    return _new_tuple(Constraint, (out.item(0), out[1:]))


def skew_chord(e, geometry=None) -> float:
    """c = sqrt(e^2 - l_a^2): with it "1-1: skew" obeys Eqs. 7.12-7.14 (Eq. 7.17, Fig. 9.8)."""
    distance = _positive(e, "e")
    axle = _axle_length(geometry)
    out = _doubles(1)
    status = lib.parloco_impass_skew_chord(distance, axle, out)
    if status == 0:
        return out[0]
    if status == Status.NO_SOLUTION:
        raise ValueError(f"e = {e!r} is shorter than the axle ({axle!r}): the contacting spokes "
                         f"are normal to the axle, so their contacts are at least l_a apart")
    if status != Status.OK:
        _bad(status, "skew_chord")
    return out[0]
