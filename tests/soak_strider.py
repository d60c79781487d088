"""`make soak`: random IK -> FK round trips at scale, over every sensing mask (issue 8).

For each of the 127 valid sensing masks (>= 6 sensed, >= 1 per leg), a random base (three
planted feet) and N / 127 random body poses over it go through the batched inverse
displacement (knee down and knee up); the IK joints, read through the mask, go through the
batched forward displacement with that base's sides. The stance must come back:

- a *miss* is an item whose FK status is OK or NO_SOLUTION but whose solutions do not
  contain the IK joints (all nine, to 1e-6 rad): an unflagged wrong answer. Want 0.
- a *flagged* item has a SINGULAR or NO_CONVERGENCE status and the stance is not among its
  solutions: the library said it could not be sure.
- the worst residual is the largest joint error [rad] of the matching solution, and the
  largest base-side residual [m] it reports.

Usage: python tests/soak_strider.py [N] [SEED]; the summary is also written to
build/reliability/soak.json. Exit status 1 if there is a miss.
"""
from __future__ import annotations

import json
import math
import sys
import time
from collections import defaultdict
from pathlib import Path

import numpy as np

from parloco_gen import Status, strider

ROOT = Path(__file__).resolve().parents[1]
MATCH = 1e-6  # rad: the FK solution that is the stance


def valid_masks():
    masks = []
    for bits in range(512):
        mask = np.array([(bits >> k) & 1 for k in range(9)], dtype=bool).reshape(3, 3)
        if mask.sum() >= 6 and mask.any(axis=1).all():
            masks.append(mask)
    return masks


def random_base(rng: np.random.Generator) -> np.ndarray:
    """Three feet on the ground around the prototype's stance (Table 3.2), each moved by up to
    0.15 m: the base a group of stances shares (the feet stay planted, the body moves)."""
    feet = np.array([[0.716, 0.0, 0.0], [-0.358, 0.620, 0.0], [-0.358, -0.620, 0.0]])
    feet[:, :2] += rng.uniform(-0.15, 0.15, (3, 2))
    return feet


def random_poses(n: int, rng: np.random.Generator) -> np.ndarray:
    """Body poses over the base: tilt up to 0.3 rad, any yaw, 0.9-1.7 m high."""
    angles = np.stack([rng.uniform(-0.3, 0.3, n), rng.uniform(-0.3, 0.3, n),
                       rng.uniform(-math.pi, math.pi, n)], axis=1)
    position = np.stack([rng.uniform(-0.25, 0.25, n), rng.uniform(-0.25, 0.25, n),
                         rng.uniform(0.9, 1.7, n)], axis=1)
    return strider.body_pose(angles[:, 0], angles[:, 1], angles[:, 2], position)


def main(argv=None) -> int:
    argv = sys.argv[1:] if argv is None else argv
    n = int(argv[0]) if argv else 100_000
    seed = int(argv[1]) if len(argv) > 1 else 2010
    rng = np.random.default_rng(seed)
    masks = valid_masks()
    assert len(masks) == 127
    start = time.perf_counter()
    per_case = defaultdict(lambda: {"items": 0, "misses": 0, "flagged": 0, "found": 0,
                                    "worst_joint_error": 0.0, "worst_residual": 0.0,
                                    "statuses": defaultdict(int)})
    miss_examples = []
    ik_items = ik_ok_count = 0
    ik_error = 0.0
    counts = [len(c) for c in np.array_split(np.arange(n), len(masks))]
    for mask, count in zip(masks, counts):
        feet = random_base(rng)
        sides = [float(np.linalg.norm(feet[i] - feet[(i + 1) % 3])) for i in range(3)]
        poses = random_poses(count, rng)
        # batched IK (feet broadcast), then the batched FK of the IK joints with this mask
        for knee in ("down", "up"):
            joints, status = strider.inverse_displacement(poses, feet, knee=knee)
            ok = status == Status.OK
            ik_items += count
            ik_ok_count += int(ok.sum())
            if ok.any():
                back, _ = strider.feet_from_joints(joints[ok], poses[ok])
                ik_error = max(ik_error, float(np.max(np.abs(back - feet))))
            truth = joints[ok]
            if not len(truth):
                continue
            batch = strider.forward_displacement(truth, mask, base_sides=sides)
            case = strider.case_name(mask)
            entry = per_case[case]
            for k in range(len(truth)):
                found = int(batch.count[k])
                errors = np.max(np.abs(np.angle(np.exp(1j * (batch.joints[k, :found] - truth[k])))),
                                axis=(1, 2)) if found else np.array([math.inf])
                best = float(np.min(errors))
                item_status = Status(int(batch.status[k]))
                entry["items"] += 1
                entry["statuses"][item_status.name] += 1
                if best <= MATCH:
                    entry["found"] += 1
                    entry["worst_joint_error"] = max(entry["worst_joint_error"], best)
                    entry["worst_residual"] = max(entry["worst_residual"],
                                                  float(batch.residuals[k, int(np.argmin(errors))]))
                elif item_status in (Status.OK, Status.NO_SOLUTION):  # wrong, and said to be sure
                    entry["misses"] += 1
                    if len(miss_examples) < 5:
                        miss_examples.append({"case": case, "mask": mask.astype(int).tolist(),
                                              "joints": truth[k].tolist(), "sides": sides,
                                              "best_error": best})
                else:
                    entry["flagged"] += 1
    elapsed = time.perf_counter() - start

    total = {key: sum(e[key] for e in per_case.values()) for key in ("items", "misses", "flagged", "found")}
    worst_joint = max(e["worst_joint_error"] for e in per_case.values())
    worst_residual = max(e["worst_residual"] for e in per_case.values())
    print(f"soak: {n} random body poses (seed {seed}) over 127 random bases, one per sensing "
          f"mask, knee down and up: IK OK for {ik_ok_count} of {ik_items} (worst IK foot error "
          f"{ik_error:.1e} m); each IK solution through the FK of its mask")
    print(f"  {'case':7s} {'items':>7s} {'found':>7s} {'misses':>6s} {'flagged':>7s} "
          f"{'worst joint err [rad]':>21s} {'worst residual [m]':>18s}  statuses")
    for case in sorted(per_case, reverse=True):
        e = per_case[case]
        statuses = ", ".join(f"{k} {v}" for k, v in sorted(e["statuses"].items()))
        print(f"  {case:7s} {e['items']:7d} {e['found']:7d} {e['misses']:6d} {e['flagged']:7d} "
              f"{e['worst_joint_error']:21.1e} {e['worst_residual']:18.1e}  {statuses}")
    print(f"  {'all':7s} {total['items']:7d} {total['found']:7d} {total['misses']:6d} "
          f"{total['flagged']:7d} {worst_joint:21.1e} {worst_residual:18.1e}  ({elapsed:.1f} s)")
    for example in miss_examples:
        print(f"  MISS {example}")
    out = ROOT / "build" / "reliability"
    out.mkdir(parents=True, exist_ok=True)
    summary = {"poses": n, "seed": seed, "ik_items": ik_items, "ik_ok": ik_ok_count,
               "ik_worst_foot_error": ik_error,
               **total, "worst_joint_error": worst_joint, "worst_residual": worst_residual,
               "seconds": elapsed,
               "cases": {c: {k: (dict(v) if k == "statuses" else v) for k, v in e.items()}
                         for c, e in per_case.items()},
               "miss_examples": miss_examples}
    (out / "soak.json").write_text(json.dumps(summary, indent=2, sort_keys=True) + "\n")
    return 1 if total["misses"] else 0


if __name__ == "__main__":
    raise SystemExit(main())
