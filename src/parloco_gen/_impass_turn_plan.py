"""A steering planner for IMPASS (thesis Sec. 6.2 and 8.3-8.4; the thesis leaves planning to
future work).

:func:`plan_turn` proposes the contact-case sequence of a heading change: the turning gait
transition from straight walking (Sec. 6.2, 8.3, Fig. 8.6), steady state turning steps of
Eqs. 8.1-8.2 (``_impass_turning``), and the transition back, one contact change per stance;
``PLAN_ASSUMPTIONS`` lists what the plan takes for granted.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ._impass_closed_form_inputs import _nonnegative, _number, _positive
from ._impass_contact import Contact, ContactCase
from ._impass_turning import turning_ratio, turning_step
from ._impass_wheels import LEFT, RIGHT, Geometry, _geometry_lengths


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
