"""An IMPASS turning sequence (Ch. 6-8): plan a 90-degree left turn and check each step.

    .venv/bin/python examples/impass_turning.py

plan_turn proposes the contact-case sequence: the turning gait transition out of straight
walking (Sec. 6.2, 8.3), n steps of steady state turning with inner spokes l and outer spokes
k l (Eqs. 8.1-8.2), and the transition back. Each steady step is re-derived with
turning_step, and each stance's contact case is rebuilt from its spokes and classified by
mobility (Eq. 7.3). Lengths in inches (Table 9.1), angles in radians (printed in degrees).
"""
import math
import sys

from parloco_gen import impass

plan = impass.plan_turn(math.radians(90.0), spoke_length=12.0)
print(plan.summary())
print()

# The steady state steps: Eqs. 8.1-8.2 for the plan's l and k.
step = impass.turning_step(plan.inner_length, plan.ratio)
print(f"turning_step(l={plan.inner_length}, k={plan.ratio:.4f}): heading change "
      f"{math.degrees(step.heading_change):.3f} deg per step, inner radius g = {step.g:.3f} in, "
      f"|A1A2| = e = {step.e:.3f} in")
total = plan.steps * step.heading_change
print(f"{plan.steps} steps x {math.degrees(step.heading_change):.3f} deg = "
      f"{math.degrees(total):.3f} deg (requested 90)")
k, g = impass.turning_ratio(plan.inner_length, step.heading_change)
print(f"turning_ratio inverts Eqs. 8.1-8.2: k = {k:.4f}, g = {g:.3f} in")

# Each stance as a contact case (Ch. 6) with its mobility (Ch. 7).
print("\nstance  contact case rebuilt     m (Eq. 7.3)  continuous DOF")
names_match = True
for index, stance in enumerate(plan.stances):
    case = stance.contact_case()
    report = case.mobility()
    names_match &= case.name == stance.name
    print(f"  {index:2d}.   {case.name:25s} {report.mobility:2d}           {report.continuous}")

ok = (names_match and abs(total - math.radians(90.0)) < 1e-9
      and abs(step.heading_change - plan.heading_per_step) < 1e-12 and abs(k - plan.ratio) < 1e-9 and abs(g - plan.radius) < 1e-9
      and plan.outer_length <= impass.Geometry().spoke_length)
print("\nplan consistent with Eqs. 8.1-8.2" if ok else "\nINCONSISTENT")
sys.exit(0 if ok else 1)
