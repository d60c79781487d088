"""Steady state turning of IMPASS (thesis Sec. 8.4, Eqs. 8.1-8.4, Fig. 8.7).

In the "2-2: parallel & unequal" stance with inner spokes l and outer spokes k l, both pivot
lines meet the axle line at a centre O on the ground; each step turns the heading by the angle
of Eq. 8.2. :func:`turning_step` computes one step, :func:`turning_ratio` inverts Eqs. 8.1-8.2
for the ratio k of a wanted heading change. Compiled C (generated/parloco_impass_topology.c);
in Eq. 8.4, "jl^2" means j * l^2.
"""

from __future__ import annotations

import math
from typing import NamedTuple

from ._core import ffi, lib
from ._errors import Status
from ._impass_closed_form_inputs import _axle_length, _bad, _doubles, _number, _positive


_new_tuple = tuple.__new__  # a NamedTuple from its values without its Python-level __new__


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
        e, g, heading_change = ffi.unpack(out, 3)
        values = (e, g, e, g, length, heading_change)
    else:
        out = _doubles(6)
        status = lib.parloco_impass_turning_step_general(length, ratio, next_ratio, w, out)
        values = tuple(ffi.unpack(out, 6))
    if status != 0:
        _bad(status, "turning_step")
    return _new_tuple(TurningStep, values)


def turning_ratio(l, heading_change, geometry=None) -> tuple:
    """Eqs. 8.1-8.2 inverted: ``(k, g)``, the spoke ratio and inner radius that turn the heading
    by ``heading_change`` (0 < heading_change < 60 deg, rad) per step with inner spokes l."""
    length, step = _positive(l, "l"), _positive(heading_change, "heading_change")
    out = _doubles(2)
    status = lib.parloco_impass_turning_ratio(length, step, _axle_length(geometry), out)
    if status == 0:
        return out[0], out[1]
    if status == Status.UNREACHABLE:
        raise ValueError(f"heading_change must be below 60 deg per step (the limit k -> inf), "
                         f"got {math.degrees(step):.6g} deg")
    if status != Status.OK:
        _bad(status, "turning_ratio")
    return out[0], out[1]
