"""Render the README's pictures into docs/img/ (headless; CI can run it).

    python examples/make_pictures.py [--out docs/img]

strider_table_3_4.png: the six real assembly modes of the thesis's 2-2-2 forward displacement
example (Table 3.4, Figs. 3.1-3.6), computed by the compiled solver from the Table 3.3 joint
angles with theta21, theta32 and theta43 unsensed, numbered as in Table 3.4; solutions 4 and
5 (the stable ones, marked green) have the body above the base triangle, and 5 is the pose
of Table 3.1.
"""
from __future__ import annotations

import argparse
import dataclasses
from pathlib import Path

import matplotlib

matplotlib.use("Agg")

import numpy as np  # noqa: E402

from parloco_gen import plot, strider  # noqa: E402
from parloco_gen.thesis_examples import (  # noqa: E402
    TABLE_3_1,
    TABLE_3_2,
    TABLE_3_4_DEG,
    TABLE_3_4_UNSENSED,
)

ROOT = Path(__file__).resolve().parents[1]
# No software version in the PNG, so that re-rendering with the same matplotlib is byte-stable.
METADATA = {"Software": None}


def table_3_4_result():
    pose = strider.body_pose(TABLE_3_1["roll"], TABLE_3_1["pitch"], TABLE_3_1["yaw"],
                             TABLE_3_1["position"])
    joints = strider.inverse_displacement(pose, TABLE_3_2, knee="down")     # Table 3.3
    feet = np.array(TABLE_3_2)
    sides = [np.linalg.norm(feet[i] - feet[(i + 1) % 3]) for i in range(3)]  # d12, d23, d31
    sensed = np.ones((3, 3), dtype=bool)
    for leg, joint in TABLE_3_4_UNSENSED:
        sensed[leg, joint] = False
    result = strider.forward_displacement(joints, sensed, base_sides=sides)
    return dataclasses.replace(result, solutions=in_table_order(result.solutions))


def in_table_order(solutions):
    """The solutions in the order of Table 3.4 (matched by the unsensed angles), so that the
    subplots carry the thesis's numbers (Figs. 3.1-3.6); unmatched ones follow."""
    def unsensed(solution):
        return np.array([solution.joints[leg, joint] for leg, joint in TABLE_3_4_UNSENSED])

    left = list(solutions)
    ordered = []
    for row in np.radians(TABLE_3_4_DEG):
        if not left:
            break
        gaps = [np.max(np.abs(np.angle(np.exp(1j * (unsensed(s) - row))))) for s in left]
        ordered.append(left.pop(int(np.argmin(gaps))))
    return ordered + left


def strider_table_3_4(out: Path) -> Path:
    import matplotlib.pyplot as plt

    figure = plot.strider_solutions(table_3_4_result())
    path = out / "strider_table_3_4.png"
    figure.savefig(path, dpi=72, metadata=METADATA)
    plt.close(figure)
    return path


PICTURES = (strider_table_3_4,)


def main(argv=None) -> list[Path]:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=ROOT / "docs" / "img",
                        help="folder for the PNG files (default: docs/img)")
    args = parser.parse_args(argv)
    args.out.mkdir(parents=True, exist_ok=True)
    written = [picture(args.out) for picture in PICTURES]
    for path in written:
        print(f"wrote {path} ({path.stat().st_size // 1024} KB)")
    return written


if __name__ == "__main__":
    main()
