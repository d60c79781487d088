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


def cmd_demo(args: argparse.Namespace) -> int:
    results = [_demo_table_3_3()]
    print(f"{sum(results)} of {len(results)} thesis examples reproduced")
    return 0 if all(results) else 1


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(
        prog="parloco",
        description="Kinematics of parallel locomotion mechanisms (STriDER, IMPASS).",
        epilog="example: parloco demo",
    )
    sub = parser.add_subparsers(dest="command", required=True)
    demo = sub.add_parser("demo", help="reproduce the thesis's numeric examples",
                          description="Compute every numeric example of the thesis with the "
                                      "compiled solvers and print it beside the printed values.")
    demo.set_defaults(func=cmd_demo)
    args = parser.parse_args(argv)
    return args.func(args)


if __name__ == "__main__":
    sys.exit(main())
