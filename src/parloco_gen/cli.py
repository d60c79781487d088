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
    print(f"  compiled: parloco_stance_forward_displacement on STriDER's legs; total {result.total} (printed "
          f"{TABLE_3_4_TOTAL}), real: {len(result.poses)} assembly modes ({len(result.solutions)} leg "
          "configurations; printed 6)")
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
    print("  compiled: parloco_stance_jacobians (Eqs. 4.5-4.10 generalised); line geometry of Sec. 5.3")
    print(f"  rank of the six reciprocal screws: {report.rank}, variety {report.variety} "
          "(thesis: Case 5b, the three wrench planes share a line)")
    axis = report.screw_axes[0] if report.screw_axes else None
    if axis is not None and axis.point is not None:  # (None: a pure translation)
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


# ---- IMPASS (Ch. 9) ----

def _impass_check(title: str, source: str, entries) -> bool:
    """Print (name, computed, printed, erratum) rows; True when every entry is within the
    printed precision of the printed value, or of its corrected value where an erratum is
    documented (thesis_examples.py, docs/errata.md)."""
    from .thesis_examples import IMPASS_PRECISION

    print(title)
    print(f"  {source}")
    print(f"  {'entry':>16} {'computed':>12} {'printed':>9} {'diff':>9}")
    ok = True
    for name, computed, printed, erratum in entries:
        expected = printed if erratum is None else erratum[0]
        good = abs(computed - expected) <= IMPASS_PRECISION + 1e-12
        ok &= good
        note = "" if erratum is None else f"  erratum: {erratum[1]}"
        flag = "" if good else "  MISMATCH"
        print(f"  {name:>16} {computed:12.6f} {printed:9.3f} {computed - printed:9.1e}{note}{flag}")
    print(f"  {'matches the printed precision' if ok else 'MISMATCH'} "
          f"(|diff| <= {IMPASS_PRECISION}, corrected values where an erratum is cited)\n")
    return ok


def _impass_fk(contact):
    from . import impass
    from .thesis_examples import EQ_9_12_JOINTS, EQ_9_33_JOINTS, TABLE_9_1

    joints = EQ_9_12_JOINTS if contact == "parallel" else EQ_9_33_JOINTS
    return impass.forward_kinematics(*joints, contact=contact, geometry=impass.Geometry(**TABLE_9_1))


def _nearest(solutions, key, printed):
    return min(solutions, key=lambda s: max(abs(a - b) for a, b in zip(key(s), printed)))


def _demo_eq_9_12() -> bool:
    from .thesis_examples import EQ_9_12, EQ_9_12_ERRATA, EQ_9_12_TANGENT_POINTS

    fk = _impass_fk("parallel")
    entries = [(f"h{r + 1}{c + 1}", fk.pose[r, c], EQ_9_12[r][c], EQ_9_12_ERRATA.get((r, c)))
               for r in range(3) for c in range(4)]
    for label, point, printed in (("P3", fk.tail_contact, EQ_9_12_TANGENT_POINTS[0]),
                                  ("P3 (upper)", fk.alternate.tail_contact, EQ_9_12_TANGENT_POINTS[1])):
        entries += [(f"{label} {axis}", point[k], printed[k], None) for k, axis in enumerate("xyz")]
    return _impass_check("Eq. 9.12  IMPASS forward kinematics, parallel, theta = 0.5, d1 = 14, d2 = 10",
                         "compiled: parloco_impass_forward_kinematics (Eqs. 9.1-9.8, both tangent "
                         "points)", entries)


def _demo_eq_9_33() -> bool:
    from .thesis_examples import EQ_9_33

    fk = _impass_fk("skew")
    entries = [(f"h{r + 1}{c + 1}", fk.pose[r, c], EQ_9_33[r][c], None)
               for r in range(3) for c in range(4)]
    return _impass_check("Eq. 9.33  IMPASS forward kinematics, skew, theta = 0.1, d1 = d2 = 10",
                         "compiled: parloco_impass_forward_kinematics (Eq. 9.2* with theta - pi/3)",
                         entries)


def _unrounded(pose, names):
    index = {"h12": (0, 1), "h22": (1, 1), "h32": (2, 1), "h14": (0, 3), "h24": (1, 3), "h34": (2, 3)}
    return {n: float(pose[index[n]]) for n in names}


def _demo_forward_model_table(title, names, table, errata) -> bool:
    from . import impass
    from .thesis_examples import EQ_9_12_SPOKE_DIFFERENCE, TABLE_9_2_COLUMNS, corrected

    fk = _impass_fk("parallel")
    solutions = impass.inverse_kinematics(_unrounded(fk.pose, names),
                                          spoke_difference=EQ_9_12_SPOKE_DIFFERENCE,
                                          method="forward_model")
    fixed = corrected(table, errata)
    entries = []
    for k, row in enumerate(fixed):
        s = _nearest(solutions, lambda s: (s.theta, s.d1, s.d2, *s.tail_contact), row)
        values = (s.theta, s.d1, s.d2, *s.tail_contact)
        for c, column in enumerate(TABLE_9_2_COLUMNS):
            entries.append((f"sol {k + 1} {column}", values[c], table[k][c], errata.get((k, column))))
    ok = len(solutions) == len(table)
    return _impass_check(title, f"forward-model IK (Sec. 9.2, Newton) from the unrounded H of "
                         f"Eq. 9.12: {len(solutions)} solutions, printed {len(table)}",
                         entries) and ok


def _demo_table_9_2() -> bool:
    from .thesis_examples import TABLE_9_2

    return _demo_forward_model_table("Table 9.2  IMPASS IK, B_x and B_y specified (h14, h24)",
                                     ("h14", "h24"), TABLE_9_2, {})


def _demo_table_9_3() -> bool:
    from .thesis_examples import TABLE_9_3, TABLE_9_3_ERRATA, TABLE_9_3_TARGETS

    return _demo_forward_model_table("Table 9.3  IMPASS IK, y_bx and y_by specified (h12, h22)",
                                     TABLE_9_3_TARGETS, TABLE_9_3, TABLE_9_3_ERRATA)


def _demo_reduced_parallel() -> bool:
    from . import impass
    from . import thesis_examples as ex

    fk = _impass_fk("parallel")
    first = impass.inverse_kinematics(_unrounded(fk.pose, ("h14", "h24")), spoke_difference=4.0)
    in_range = sorted((s for s in first if abs(s.virtual_joints[0]) <= 1.5708),
                      key=lambda s: s.virtual_joints[2])
    entries = [("9.27 D2", in_range[0].virtual_joints[1], ex.EQ_9_27_D2, None),
               ("9.27 Theta1", in_range[0].virtual_joints[0], ex.EQ_9_27_THETA1, None)]
    entries += [(f"9.28 gamma{k + 1}", s.virtual_joints[2], ex.EQ_9_28_GAMMA[k], None)
                for k, s in enumerate(in_range)]
    second = impass.inverse_kinematics(_unrounded(fk.pose, ex.EQ_9_29_TARGETS), spoke_difference=4.0)
    pairs = []
    for k, printed in enumerate(ex.corrected(ex.EQ_9_30, ex.EQ_9_30_ERRATA)):
        s = _nearest(second, lambda s: (s.virtual_joints[0], s.virtual_joints[2]), printed)
        pairs.append(s)
        for c, name in enumerate(("Theta1", "gamma")):
            entries.append((f"9.30 {name},{k + 1}", (s.virtual_joints[0], s.virtual_joints[2])[c],
                            ex.EQ_9_30[k][c], ex.EQ_9_30_ERRATA.get((k, c))))
    entries += [("9.31 D2,1", pairs[3].virtual_joints[1], ex.EQ_9_31[0], None),
                ("9.31 D2,2", pairs[2].virtual_joints[1], ex.EQ_9_31[1], None)]
    for k, s in enumerate((pairs[2], pairs[3])):
        for name, value, printed in zip(("gamma", "d1", "d2"), (s.theta, s.d1, s.d2), ex.EQ_9_32[k]):
            entries.append((f"9.32.{k + 1} {name}", value, printed, None))
    feasible = (sum(s.feasible for s in first), sum(s.feasible for s in second))
    ok = _impass_check("Eqs. 9.27-9.32  IMPASS reduced IK, parallel (h14, h24; then h22, h32)",
                       "compiled: parloco_impass_inverse_kinematics (virtual serial model, "
                       "Eq. 9.13*), targets from the unrounded H of Eq. 9.12", entries)
    print(f"  feasible branches: {feasible[0]} of {len(first)} for Eq. 9.27, {feasible[1]} of "
          f"{len(second)} for Eq. 9.29 (the thesis keeps 1 and 2)\n")
    return ok and feasible == (1, 2)


def _demo_reduced_skew() -> bool:
    from . import impass
    from . import thesis_examples as ex

    fk = _impass_fk("skew")
    first = impass.inverse_kinematics(ex.EQ_9_34_TARGETS, "skew", contact_distance=fk.contact_distance)
    entries = []
    for k, printed in enumerate(ex.EQ_9_35):
        s = _nearest(first, lambda s: s.virtual_joints[:2], printed)
        entries += [(f"9.35 Theta1,{k + 1}", s.virtual_joints[0], printed[0], None),
                    (f"9.35 Theta2,{k + 1}", s.virtual_joints[1], printed[1], None)]
    for k, printed in enumerate(ex.EQ_9_36_GAMMA):
        s = _nearest(first, lambda s: (s.virtual_joints[0], s.virtual_joints[2]), (0.494, printed))
        entries.append((f"9.36 gamma{k + 1}", s.virtual_joints[2], printed, None))
    second = impass.inverse_kinematics(_unrounded(fk.pose, ex.EQ_9_37_TARGETS), "skew",
                                       contact_distance=fk.contact_distance)
    fixed = ex.corrected(ex.EQ_9_38_PAIRS, ex.EQ_9_38_PAIRS_ERRATA)
    for k in (2, 3):  # the pairs with a real Theta2 (9.38.1-2 have none: out of range anyway)
        s = _nearest(second, lambda s: (s.virtual_joints[0], s.virtual_joints[1] + s.virtual_joints[2]),
                     fixed[k])
        entries += [(f"9.38.{k + 1} Theta1", s.virtual_joints[0], ex.EQ_9_38_PAIRS[k][0], None),
                    (f"9.38.{k + 1} Theta3", s.virtual_joints[1] + s.virtual_joints[2],
                     ex.EQ_9_38_PAIRS[k][1], ex.EQ_9_38_PAIRS_ERRATA.get((k, 1)))]
    for k, printed in enumerate(ex.EQ_9_38_JOINTS):
        s = _nearest(second, lambda s: (s.d1, s.d2, s.theta), printed)
        for name, value, p in zip(("d1", "d2", "theta"), (s.d1, s.d2, s.theta), printed):
            entries.append((f"9.38.{k + 1} {name}", value, p, None))
    feasible = (sum(s.feasible for s in first), sum(s.feasible for s in second))
    ok = _impass_check("Eqs. 9.34-9.39  IMPASS reduced IK, skew (h14, h24 printed; then h22, h32)",
                       "compiled: parloco_impass_inverse_kinematics (virtual serial model, "
                       "Eq. 9.14 reconstructed); h22, h32 from the unrounded H of Eq. 9.33", entries)
    print(f"  feasible branches: {feasible[0]} of {len(first)} for Eq. 9.34, {feasible[1]} of "
          f"{len(second)} for Eq. 9.37 (the thesis keeps 1 and 4)\n")
    return ok and feasible == (1, 4)


def cmd_demo(args: argparse.Namespace) -> int:
    results = [_demo_table_3_3(), _demo_table_3_4(), _demo_singularity(), _demo_ch7_mobility(),
               _demo_sec_7_2_2(), _demo_eq_9_12(), _demo_eq_9_33(), _demo_table_9_2(),
               _demo_table_9_3(), _demo_reduced_parallel(), _demo_reduced_skew()]
    print(f"{sum(results)} of {len(results)} thesis examples reproduced")
    return 0 if all(results) else 1


def cmd_derive(args: argparse.Namespace) -> int:
    """`python -m derive` from the source tree (derive/ is repository tooling, not installed)."""
    import os
    import subprocess
    from pathlib import Path

    root = Path(__file__).resolve().parents[2]
    if not (root / "derive" / "__main__.py").exists():
        print("parloco derive: derive/ is not here: run it from a source checkout "
              "(pip install -e '.[derive]')", file=sys.stderr)
        return 2
    try:
        import jinja2  # noqa: F401
        import sympy  # noqa: F401
    except ImportError:
        print("parloco derive: needs the 'derive' extra: pip install -e '.[derive]'", file=sys.stderr)
        return 2
    env = dict(os.environ, PYTHONPATH=str(root), PYTHONHASHSEED="0")
    if args.urdf or args.description:
        if not (args.name and args.out):
            print("parloco derive: --urdf/--description need --name NAME and --out DIR", file=sys.stderr)
            return 2
        command = [sys.executable, "-m", "derive.robot_folder", "--name", args.name, "--out", args.out]
        command += ["--urdf", args.urdf] if args.urdf else ["--description", args.description]
        command += ["--feet", args.feet] if args.feet else []
        command += ["--base", args.base] if args.base else []
        return subprocess.call(command, cwd=root, env=env)
    command = [sys.executable, "-m", "derive"] + (["--out", args.out] if args.out else [])
    return subprocess.call(command, cwd=root, env=env)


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
    from . import _cli_impass, _cli_robot, _cli_strider

    _cli_strider.add_parser(sub)
    _cli_impass.add_parser(sub)
    _cli_robot.add_parser(sub)
    derive = sub.add_parser("derive", help="regenerate generated/, or write a robot's own C folder "
                                           "(needs the 'derive' extra)",
                            description="Run every SymPy derivation and write generated/, printing each "
                                        "derivation with its time and op count (python -m derive); with "
                                        "--urdf or --description, write one robot's C folder instead.",
                            epilog="example:\n  parloco derive --out /tmp/generated\n"
                                   "  parloco derive --urdf go1.urdf --name go1 --out go1_c",
                            formatter_class=argparse.RawDescriptionHelpFormatter)
    derive.add_argument("--out", help="output folder (default: generated/ of the source tree)")
    derive.add_argument("--urdf", help="a robot's URDF: write its own C folder to --out")
    derive.add_argument("--description", help="a parloco TOML description: write its C folder to --out")
    derive.add_argument("--name", help="the robot's C name (functions parloco_NAME_...)")
    derive.add_argument("--feet", help="comma-separated foot links (URDF)")
    derive.add_argument("--base", help="base link (URDF)")
    derive.set_defaults(func=cmd_derive)
    args = parser.parse_args(argv)
    command = " ".join(filter(None, ["parloco", args.command, getattr(args, "strider_command", None),
                                     getattr(args, "impass_command", None),
                                     getattr(args, "robot_command", None)]))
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
