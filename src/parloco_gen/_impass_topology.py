"""IMPASS variable topology (thesis Ch. 6-8): the index of the modules that implement it.

``parloco_gen.impass`` re-exports every name of ``__all__`` below except ``Geometry`` (it has its
own, which these functions accept: they read ``.axle_length`` and ``.spoke_length``). Each
concept lives in its own private module:

* ``_impass_wheels``: wheel labels, the six spoke slots of a wheel (Eqs. 9.1-9.3, 9.2*) and the
  ``Geometry`` stand-in (Table 9.1);
* ``_impass_contact``: the contact-case nomenclature (Sec. 6.1) and the cases of Ch. 7 by name;
* ``_impass_screws``: twists, wrenches and the S-P limbs' screw systems (Fig. 7.1);
* ``_impass_motion``: the closure equations, finite motions and their following;
* ``_impass_mobility``: the count of Eq. 7.3, which DOF are continuous, and their descriptions;
* ``_impass_constraint``: the "2-2: parallel & equal" constraint, phi and its range, the axle
  circle and the "1-1: skew" constraint (Eqs. 7.12-7.17, Figs. 7.8-7.11; compiled C);
* ``_impass_turning``: steady state turning (Eqs. 8.1-8.4; compiled C);
* ``_impass_turn_plan``: a steering planner on top of them (Sec. 6.2, 8.3-8.4);
* ``_impass_closed_form_inputs``: the input checks the compiled closed forms share.

Nothing but numpy and the package's compiled core is imported (a test blocks sympy and scipy).
"""

from __future__ import annotations

from ._impass_constraint import (PHI_LIMIT, SINGULAR_TOLERANCE, AxleCircle, Constraint, PhiRange,
                                 PhiRangeBounds, PhiRate, axle_circle, lengths_from_phi,
                                 phi_from_lengths, phi_range, phi_range_bounds, phi_rate,
                                 skew_chord, skew_constraint, two_spoke_constraint)
from ._impass_contact import RELATIONS, STANDARD_CASES, CaseName, Contact, ContactCase, contact_case
from ._impass_mobility import MobilityReport, mobility
from ._impass_motion import follow_motion, spoke_extensions
from ._impass_screws import Screw, limb_constraint_wrenches, limb_joint_twists, reciprocal_product
from ._impass_turn_plan import PLAN_ASSUMPTIONS, Stance, TurnPlan, plan_turn
from ._impass_turning import TurningStep, turning_ratio, turning_step
from ._impass_wheels import Geometry, spoke_direction

# Private names the tests reach through this module (tests/test_impass_topology.py).
from ._impass_contact import _STANDARD  # noqa: F401
from ._impass_motion import _rotvec  # noqa: F401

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
