"""The ``parloco`` command line. ``parloco demo`` reproduces the thesis's numeric examples
with the compiled solvers, printed beside the printed values."""
from __future__ import annotations

import argparse
import sys

import numpy as np


def _demo_table_3_3() -> bool:
    from . import strider
    from .thesis_examples import TABLE_3_1, TABLE_3_2, TABLE_3_3_DEG, TABLE_3_3_PRECISION_DEG

    pose = strider.body_pose(TABLE_3_1["roll"], TABLE_3_1["pitch"], TABLE_3_1["yaw"],
                             TABLE_3_1["position"])
    joints = np.degrees(strider.inverse_displacement(pose, TABLE_3_2, knee="down"))
    printed = np.array(TABLE_3_3_DEG)
    print("Table 3.3  STriDER inverse displacement (elbow down), from Tables 3.1 and 3.2")
    print("  compiled: parloco_strider_inverse_displacement (Eqs. 2.1-2.8)")
    print(f"  {'leg':>3} {'joint':>7} {'computed [deg]':>15} {'printed [deg]':>14} {'diff':>9}")
    ok = True
    for leg in range(3):
        for k, name in enumerate(("theta2", "theta3", "theta4")):
            diff = joints[leg, k] - printed[leg, k]
            ok &= abs(diff) <= TABLE_3_3_PRECISION_DEG
            print(f"  {leg + 1:>3} {name + str(leg + 1):>7} {joints[leg, k]:15.6f} "
                  f"{printed[leg, k]:14.3f} {diff:9.1e}")
    print(f"  {'matches the printed precision' if ok else 'MISMATCH'} "
          f"(|diff| <= {TABLE_3_3_PRECISION_DEG} deg)\n")
    return ok


def _demo_table_3_4() -> bool:
    from . import strider
    from .thesis_examples import (TABLE_3_1, TABLE_3_2, TABLE_3_4_DEG, TABLE_3_4_PRECISION_DEG,
                                  TABLE_3_4_PRINTED_DEG, TABLE_3_4_STABLE, TABLE_3_4_TOTAL,
                                  TABLE_3_4_UNSENSED)

    pose = strider.body_pose(TABLE_3_1["roll"], TABLE_3_1["pitch"], TABLE_3_1["yaw"],
                             TABLE_3_1["position"])
    joints = strider.inverse_displacement(pose, TABLE_3_2, knee="down")
    feet = np.asarray(TABLE_3_2)
    sides = [np.linalg.norm(feet[i] - feet[(i + 1) % 3]) for i in range(3)]
    mask = np.ones((3, 3), dtype=bool)
    for leg, joint in TABLE_3_4_UNSENSED:
        mask[leg, joint] = False
    result = strider.forward_displacement(joints, mask, base_sides=sides)
    print("Table 3.4  STriDER forward displacement, 2-2-2 (theta21, theta32, theta43 unsensed)")
    print("  inputs: the Table 3.3 angles at full precision; base sides from the rounded Table 3.2 "
          f"feet: {', '.join(f'{d:.6f}' for d in sides)} m")
    print(f"  compiled: parloco_strider_forward_displacement; total {result.total} (printed "
          f"{TABLE_3_4_TOTAL}), real {len(result.solutions)} (printed 6)")
    print(f"  {'row':>3} {'computed theta21 theta32 theta43 [deg]':>42} {'printed':>27} "
          f"{'max diff':>8} {'stable':>7}")
    ok = result.total == TABLE_3_4_TOTAL and len(result.solutions) == 6
    used = set()
    for row, (expected, printed) in enumerate(zip(TABLE_3_4_DEG, TABLE_3_4_PRINTED_DEG)):
        best, best_diff = None, np.inf
        for k, solution in enumerate(result.solutions):
            angles = np.degrees([solution.joints[l, j] for l, j in TABLE_3_4_UNSENSED])
            diff = np.max(np.abs((angles - np.array(expected) + 180.0) % 360.0 - 180.0))
            if diff < best_diff and k not in used:
                best, best_diff = k, diff
        used.add(best)
        solution = result.solutions[best]
        angles = np.degrees([solution.joints[l, j] for l, j in TABLE_3_4_UNSENSED])
        note = ""
        if tuple(expected) != tuple(printed):
            note = "  erratum: printed +100.922 leaves loop residuals of metres"
        elif any(abs(p) > 180.0 for p in printed):
            note = "  (printed 190.845 = -169.155 wrapped)"
        match = best_diff <= TABLE_3_4_PRECISION_DEG and solution.stable == TABLE_3_4_STABLE[row]
        ok &= match
        print(f"  {row + 1:>3} {angles[0]:14.4f}{angles[1]:14.4f}{angles[2]:14.4f} "
              f"{printed[0]:9.3f}{printed[1]:9.3f}{printed[2]:9.3f} {best_diff:8.1e} "
              f"{'yes' if solution.stable else 'no':>7}{note}")
    print(f"  {'matches the printed precision' if ok else 'MISMATCH'} (|diff| <= "
          f"{TABLE_3_4_PRECISION_DEG} deg; solutions 4 and 5 stable, 5 is the pose)\n")
    return ok


def _demo_ch7_mobility() -> bool:
    from . import _impass_topology as topology
    from .thesis_examples import CH7_MOBILITY_TABLE, EQ_7_15_CORRECTED, EQ_7_15_PRINTED

    print("Ch. 7  IMPASS mobility of the contact cases (Modified Grubler-Kutzbach, Eq. 7.3)")
    print("  computed: rank of the stacked planar pencils (SVD), v = 2k - rank, m = 6(n-g-1) + "
          "sum f + v; continuous DOF by finite motion + Newton projection")
    print(f"  {'case':50s} {'printed n g sf v m cont':>24s} {'computed':>24s} {'rank':>4s}")
    ok = True
    for name, options, n, g, sum_f, v, m, cont, source in CH7_MOBILITY_TABLE:
        case = topology.contact_case(name, **options)
        report = case.mobility()
        computed = (report.n_links, report.n_joints, report.sum_f, report.redundant_total,
                    report.mobility, report.continuous)
        match = computed == (n, g, sum_f, v, m, cont)
        ok &= match
        label = case.label + (" (120 deg)" if options.get("separation") == 120 else "")
        if name.startswith("fig"):
            label = f"{name}: {label}"
        print(f"  {label:50s} {n:3d}{g:3d}{sum_f:4d}{v:3d}{m:3d}{cont:5d}      "
              f"{computed[0]:3d}{computed[1]:3d}{computed[2]:4d}{computed[3]:3d}{computed[4]:3d}"
              f"{computed[5]:5d}  {report.rank:4d}  {'ok' if match else 'MISMATCH'}  {source}")
    print(f"  Eq. 7.15 erratum: printed {EQ_7_15_PRINTED!r} sums to 1; computed "
          f"{topology.contact_case('2-2: parallel & unequal').mobility().criterion()!r} "
          f"(expected {EQ_7_15_CORRECTED!r})")
    print(f"  {'every case matches' if ok else 'MISMATCH'} (m counts instantaneous DOF; "
          "'cont' is how many are continuous)\n")
    return ok


def _demo_sec_7_2_2() -> bool:
    import math
    import warnings

    from . import _impass_topology as topology
    from .thesis_examples import SEC_7_2_2, SEC_7_2_2_PRECISION

    c = 10.0
    circle = topology.axle_circle(c, 0.0)
    l_equal = topology.lengths_from_phi(0.0, c)[0]
    longest = max(topology.lengths_from_phi(math.radians(60.0), c))
    singular = []
    for degrees in (-60.0, 0.0, 60.0):
        l1, l2 = topology.lengths_from_phi(math.radians(degrees), c)
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            singular.append(topology.phi_rate(l1, l2, 0.0, 0.0, c).singular)
    rows = [
        ("r / c (Fig. 7.8)", circle.radius / c, SEC_7_2_2["r_over_c"]),
        ("a / c (Fig. 7.8)", circle.offset / c, SEC_7_2_2["a_over_c"]),
        ("l1 = l2 at phi = 0, / c (C1)", l_equal / c, SEC_7_2_2["equal_length_over_c"]),
        ("longest spoke / c (C2, C3)", longest / c, SEC_7_2_2["longest_over_c"]),
    ]
    print("Sec. 7.2.2  \"2-2: parallel & equal\": the hub's circle and Eqs. 7.12-7.14 (c = 10)")
    print("  compiled: parloco_impass_axle_circle, parloco_impass_lengths_from_phi (consistent "
          "Eq. 7.13), parloco_impass_phi_rate")
    ok = True
    for label, computed, printed in rows:
        match = abs(computed - printed) <= SEC_7_2_2_PRECISION
        ok &= match
        print(f"  {label:32s} {computed:.15f}  printed {printed:.15f}  {'ok' if match else 'MISMATCH'}")
    match = singular == [True, False, True]
    ok &= match
    print(f"  Eq. 7.14 singular at phi = -60, 0, +60 deg: {singular} (printed: +-60 deg)  "
          f"{'ok' if match else 'MISMATCH'}")
    print(f"  {'matches the printed values' if ok else 'MISMATCH'}\n")
    return ok


def _demo_singularity() -> bool:
    """Fig. 5.23: the level tripod stance is forward singular under flexure-and-knee actuation."""
    import math

    from . import strider

    radius, height = 0.716, 1.6
    feet = [[radius * math.cos(a), radius * math.sin(a), 0.0]
            for a in (0.0, 2 * math.pi / 3, 4 * math.pi / 3)]
    joints = strider.inverse_displacement(strider.body_pose(0, 0, 0, [0, 0, height]), feet)
    active = [(leg, joint) for leg in (1, 2, 3) for joint in (3, 4)]
    report = strider.singularity(joints, active)
    print("Fig. 5.23  level body 1.6 m above an equilateral foot triangle, flexure and knee "
          "actuated (2-2-2)")
    print("  compiled: parloco_strider_jacobians (Eqs. 4.5-4.10); line geometry of Sec. 5.3")
    print(f"  rank of the six reciprocal screws: {report.rank}, variety {report.variety} "
          "(thesis: Case 5b, the three wrench planes share a line)")
    axis = report.screw_axes[0] if report.screw_axes else None
    if axis is not None:
        print(f"  free twist: rotation about {np.round(axis.direction, 6).tolist()} through "
              f"{np.round(axis.point, 6).tolist()} (pitch {abs(axis.pitch):.1e}): the body z axis")
    print(f"  fix: actuate {report.fix} (thesis: any rotator joint)")
    fixed = strider.singularity(joints, active + (report.fix or []))
    print(f"  rank with the fix: {fixed.rank}; conditioning 1/cond = "
          f"{strider.conditioning(joints, active + (report.fix or [])).inverse_condition:.3f}")
    ok = (report.rank == 5 and report.variety == "5b" and axis is not None
          and abs(abs(axis.direction[2]) - 1.0) < 1e-9 and fixed.rank == 6)
    print(f"  {'matches the thesis' if ok else 'MISMATCH'}\n")
    return ok


def cmd_demo(args: argparse.Namespace) -> int:
    results = [_demo_table_3_3(), _demo_table_3_4(), _demo_singularity(), _demo_ch7_mobility(),
               _demo_sec_7_2_2()]
    print(f"{sum(results)} of {len(results)} thesis examples reproduced")
    return 0 if all(results) else 1


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(
        prog="parloco",
        description="Kinematics of parallel locomotion mechanisms (STriDER, IMPASS).",
        epilog="examples:\n  parloco demo\n  parloco strider ik --help",
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    sub = parser.add_subparsers(dest="command", required=True)
    demo = sub.add_parser("demo", help="reproduce the thesis's numeric examples",
                          description="Compute every numeric example of the thesis with the "
                                      "compiled solvers and print it beside the printed values.")
    demo.set_defaults(func=cmd_demo)
    from . import _cli_strider

    _cli_strider.add_parser(sub)
    args = parser.parse_args(argv)
    command = " ".join(filter(None, ["parloco", args.command, getattr(args, "strider_command", None)]))
    try:
        return args.func(args)
    except _cli_strider.InputError as exc:
        print(f"{command}: {exc}", file=sys.stderr)
        return 2
    except ValueError as exc:  # from the library: the message names the argument or the leg
        print(f"{command}: {exc}", file=sys.stderr)
        return 1


if __name__ == "__main__":
    sys.exit(main())
