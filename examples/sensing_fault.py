"""A sensing fault on STriDER (Sec. 2.4): detect a biased joint sensor, then recover the pose.

    .venv/bin/python examples/sensing_fault.py

The robot stands in the pose of Table 3.1 on the feet of Table 3.2 (base sides premeasured).
The hip-flexure encoder of leg 2 (theta32) reads 2 degrees high. detect_sensor_faults
(Sec. 2.4.1) compares the base triangle the nine readings imply with the premeasured one,
then re-solves the suspect leg with one reading left out at a time; the faulty sensor is the
one whose omission makes the readings consistent again. The pose is then recovered by forward
displacement with the eight healthy readings (case 3-2-3, Sec. 2.3).
"""
import sys

import numpy as np

from parloco_gen import strider
from parloco_gen import thesis_examples as ex

t = ex.TABLE_3_1
true_pose = strider.body_pose(t["roll"], t["pitch"], t["yaw"], t["position"])
feet = np.array(ex.TABLE_3_2)
sides = [np.linalg.norm(feet[i] - feet[(i + 1) % 3]) for i in range(3)]  # d12, d23, d31
true_joints = strider.inverse_displacement(true_pose, feet)

# 1. The fault: theta32 (leg 2, joint 3 = hip flexure) biased by +2 degrees.
leg, joint, bias = 2, 3, np.radians(2.0)
readings = true_joints.copy()
readings[leg - 1, joint - 2] += bias
print(f"injected: theta{joint}{leg} reads {np.degrees(bias):+.1f} deg off")

# 2. Detection (Sec. 2.4.1).
healthy = strider.detect_sensor_faults(true_joints, base_sides=sides)
report = strider.detect_sensor_faults(readings, base_sides=sides)
print(f"healthy readings: status {healthy.status!r}, "
      f"base-side errors {np.abs(healthy.side_errors).max():.1e} m")
print(f"faulty readings:  status {report.status!r}, leg {report.leg}, joint {report.joint}")
print(f"  Step 1, base-side errors (d12, d23, d31) [m]: {np.round(report.side_errors, 4)}")
print(f"  Step 2, readings of leg {report.leg} whose solution sets agree: {report.common}")
if report.evidence:
    print("  evidence: " + report.evidence.replace("\n", "\n            "))

# 3. Recovery: forward displacement without the faulty sensor.
sensed = np.ones((3, 3), dtype=bool)
sensed[report.leg - 1, report.joint - 2] = False
result = strider.forward_displacement(readings, sensed, base_sides=sides)
print(f"recovery: case {result.case}, {len(result.solutions)} solution(s) of {result.total}")
# The feet's centroid is the origin of Table 3.2 and P1 lies on +x, so the base frame of
# Eqs. 2.9-2.11 is the global frame here and the poses compare directly.
errors = [np.abs(s.pose - true_pose).max() for s in result.solutions]
best = result.solutions[int(np.argmin(errors))]
recovered = np.degrees(best.joints[report.leg - 1, report.joint - 2])
print(f"  recovered theta{report.joint}{report.leg} = {recovered:.4f} deg "
      f"(true {np.degrees(true_joints[leg - 1, joint - 2]):.4f}, "
      f"reading {np.degrees(readings[leg - 1, joint - 2]):.4f})")
print(f"  largest pose error against the true pose: {min(errors):.1e}")

ok = (healthy.status == "ok" and report.status == "sensor" and (report.leg, report.joint) == (leg, joint)
      and min(errors) < 1e-9)
print("fault found and pose recovered" if ok else "FAILED")
sys.exit(0 if ok else 1)
