"""A walk through the thesis's numeric examples, computed vs printed.

    .venv/bin/python examples/thesis_walkthrough.py

Tables 3.3 and 3.4 (STriDER inverse and 2-2-2 forward displacement), a Jacobian and the
Fig. 5.23 singularity, IMPASS Eq. 9.12 (forward kinematics) and Eqs. 9.27-9.28 (reduced
inverse kinematics). Exits 1 if a number is off by more than the printed precision.
"""
import math
import sys

import numpy as np

from parloco_gen import impass, strider
from parloco_gen import thesis_examples as ex

failures = []


def compare(label, computed, printed, tol, unit=""):
    diff = float(np.max(np.abs(np.asarray(computed) - np.asarray(printed))))
    ok = diff <= tol
    print(f"  {label:32s} max |computed - printed| = {diff:.1e}{unit}  {'ok' if ok else 'OFF'}")
    if not ok:
        failures.append(label)


print("Table 3.3: STriDER inverse displacement (Eqs. 2.1-2.8), knee down, degrees")
t = ex.TABLE_3_1
pose = strider.body_pose(t["roll"], t["pitch"], t["yaw"], t["position"])
joints = strider.inverse_displacement(pose, ex.TABLE_3_2)
for i, (row, printed) in enumerate(zip(np.degrees(joints), ex.TABLE_3_3_DEG)):
    print(f"  leg {i + 1}: computed {np.round(row, 3)}  printed {printed}")
compare("Table 3.3", np.degrees(joints), ex.TABLE_3_3_DEG, ex.TABLE_3_3_PRECISION_DEG, " deg")

print("\nTable 3.4: forward displacement, 2-2-2 (theta21, theta32, theta43 unsensed)")
sensed = np.ones((3, 3), dtype=bool)
for leg, joint in ex.TABLE_3_4_UNSENSED:
    sensed[leg, joint] = False
feet = np.array(ex.TABLE_3_2)
sides = [np.linalg.norm(feet[i] - feet[(i + 1) % 3]) for i in range(3)]
result = strider.forward_displacement(joints, sensed, base_sides=sides)
print(f"  case {result.case}: {len(result.solutions)} real of {result.total} solutions "
      f"(printed: 6 of {ex.TABLE_3_4_TOTAL})")
unsensed = [(leg, joint) for leg, joint in ex.TABLE_3_4_UNSENSED]
computed = [np.degrees([s.joints[leg, joint] for leg, joint in unsensed]) for s in result.solutions]
for k, printed in enumerate(ex.TABLE_3_4_DEG):
    wrapped = [math.degrees(math.remainder(math.radians(v), 2 * math.pi)) for v in printed]
    best = min(computed, key=lambda c: np.max(np.abs(c - wrapped)))
    note = " (erratum: printed +100.922)" if ex.TABLE_3_4_PRINTED_DEG[k] != printed else ""
    print(f"  printed row {k + 1} {printed}{note}: computed {np.round(best, 3)}")
    compare(f"Table 3.4 row {k + 1}", best, wrapped, ex.TABLE_3_4_PRECISION_DEG, " deg")
if (len(result.solutions), result.total) != (6, 16):
    failures.append("Table 3.4 counts")

print("\nJacobians (Eq. 4.10, J_x $B = -J_q qdot) and the Fig. 5.23 singularity")
J_x, J_q = strider.jacobians(joints)
active = [(leg, joint) for leg in (1, 2, 3) for joint in (3, 4)]
print(f"  Table 3.3 pose: J_x {J_x.shape}, J_q {J_q.shape}; flexures and knees actuated: "
      f"rank {strider.singularity(joints, active).rank}, "
      f"1/cond = {strider.conditioning(joints, active).inverse_condition:.3f}")
radius, height = 0.716, 1.6
level_feet = [[radius * math.cos(a), radius * math.sin(a), 0.0] for a in (0, 2 * math.pi / 3,
                                                                          4 * math.pi / 3)]
level = strider.inverse_displacement(strider.body_pose(0, 0, 0, [0, 0, height]), level_feet)
report = strider.singularity(level, active)
print(f"  level stance, flexures and knees actuated: rank {report.rank}, variety "
      f"{report.variety} (thesis: Case 5b); fix: actuate {report.fix}")
fixed = strider.singularity(level, active + list(report.fix))
print(f"  with the fix: rank {fixed.rank}")
if (report.rank, report.variety, fixed.rank) != (5, "5b", 6):
    failures.append("Fig. 5.23")

print("\nEq. 9.12: IMPASS forward kinematics, parallel contact, theta = 0.5, d1 = 14, d2 = 10 in")
fk = impass.forward_kinematics(*ex.EQ_9_12_JOINTS, contact="parallel")
printed = np.array(ex.corrected(ex.EQ_9_12, ex.EQ_9_12_ERRATA))
for row in fk.pose[:3]:
    print("  " + " ".join(f"{v:8.3f}" for v in row))
compare("Eq. 9.12 (with its 2 errata)", fk.pose[:3], printed, ex.IMPASS_PRECISION)
compare("tail contact P3 (Sec. 9.3.1)", fk.tail_contact, ex.EQ_9_12_TANGENT_POINTS[0],
        ex.IMPASS_PRECISION)

print("\nEqs. 9.27-9.28: reduced inverse kinematics for (h14, h24) = (5.336, 4.438)")
solutions = impass.inverse_kinematics(ex.EQ_9_27_TARGETS, contact="parallel",
                                      spoke_difference=ex.EQ_9_12_SPOKE_DIFFERENCE)
for s in solutions:
    print(f"  Theta1 {s.virtual_joints[0]:+.3f} D2 {s.virtual_joints[1]:.3f} gamma "
          f"{s.virtual_joints[2]:+.3f} -> theta {s.theta:+.3f} d1 {s.d1:.3f} d2 {s.d2:.3f}"
          f"  {'feasible' if s.feasible else 'infeasible'}")
feasible = [s for s in solutions if s.feasible]
print(f"  printed: Theta1 = {ex.EQ_9_27_THETA1}, D2 = {ex.EQ_9_27_D2}, feasible gamma = "
      f"{ex.EQ_9_28_GAMMA[1]} (theta = 0.5, d1 = 14, d2 = 10)")
if len(feasible) != 1:
    failures.append("Eq. 9.28 feasible count")
else:
    compare("Eq. 9.28 feasible joints", [feasible[0].theta, feasible[0].d1, feasible[0].d2],
            ex.EQ_9_12_JOINTS, 0.005)

print(f"\n{'all examples match' if not failures else 'MISMATCH: ' + ', '.join(failures)}")
sys.exit(1 if failures else 0)
