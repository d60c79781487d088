"""`make soak`, IMPASS part: random FK -> IK -> FK round trips in both "1-1" contact cases.

Per contact case ("parallel", "skew") and per group of poses sharing a topology constant
(dd = d1 - d2, or e = |P1 P2| with d1^2 + d2^2 - d1 d2 = e^2 - l_a^2 sampled through the
consistent Eq. 7.13), random actual joints go through the batched forward kinematics; each
of the six target pairs read off the physical pose goes through the batched reduced inverse
kinematics (Eqs. 9.15-9.28) with that constant; then every IK solution goes through the
forward kinematics again.

- a *miss*: an item whose IK status is OK or UNREACHABLE but whose solutions do not contain
  the joints it came from (theta wrapped, d1, d2 to 1e-6 of the geometry's size). Want 0.
  Found to within 1e-4 only is reported apart: beside another branch (a near-double root of
  the closed-form quadratic) the joints are determined to about sqrt(eps) of the separation.
- a *flagged* item: SINGULAR (the pair does not determine the configuration, e.g. equal
  spokes with h14) without the joints among the solutions.
- the worst residual: over every IK solution on the physical branch, |FK(solution joints) -
  solution pose| relative to the geometry's size, and the worst joint error of the matches.
  (The other branches' poses are in the IK's ground frame, z with the sphere above it, which
  for them is not the FK's frame of Eq. 9.6.)

Usage: python tests/soak_impass.py [N] [SEED]; summary in build/reliability/soak_impass.json.
"""
from __future__ import annotations

import json
import math
import sys
import time
from pathlib import Path

import numpy as np

from parloco_gen import Status, impass

ROOT = Path(__file__).resolve().parents[1]
PAIRS = [("h14", "h24"), ("h14", "h34"), ("h24", "h34"), ("h12", "h22"), ("h12", "h32"), ("h22", "h32")]
ENTRY = {"h12": (0, 1), "h22": (1, 1), "h32": (2, 1), "h14": (0, 3), "h24": (1, 3), "h34": (2, 3)}
GROUPS = 40


def group_joints(contact, rng, n, geometry):
    """n actual joints sharing one topology constant, and that constant."""
    theta = rng.uniform(-1.2, 1.2, n)
    if contact == "parallel":
        dd = rng.uniform(-8.0, 8.0) if rng.uniform() < 0.8 else 0.0  # some 'parallel & equal'
        d1 = rng.uniform(max(0.5, dd + 0.5), min(23.0, 23.0 + dd), n)
        return np.stack([theta, d1, d1 - dd], axis=1), {"spoke_difference": dd}
    c = rng.uniform(5.0, 20.0)  # chord sqrt(e^2 - l_a^2)
    e = math.hypot(c, geometry.axle_length)
    phi = rng.uniform(-1.9, 1.9, n)
    d1, d2 = impass.lengths_from_phi(phi, c)
    return np.stack([theta, d1, d2], axis=1), {"contact_distance": e}


def main(argv=None) -> int:
    argv = sys.argv[1:] if argv is None else argv
    n = int(argv[0]) if argv else 100_000
    seed = int(argv[1]) if len(argv) > 1 else 2011
    rng = np.random.default_rng(seed)
    geometry = impass.Geometry()
    scale = 1.0 + float(np.max(np.abs(geometry.array())))
    start = time.perf_counter()
    summary = {}
    miss_examples = []
    for contact in ("parallel", "skew"):
        entry = {"poses": 0, "fk_ok": 0, "items": 0, "found": 0, "misses": 0, "flagged": 0,
                 "near_double_root": 0, "worst_near_double_root": 0.0,
                 "solutions": 0, "worst_joint_error": 0.0, "worst_fk_residual": 0.0,
                 "statuses": {}}
        per_group = max(1, n // (2 * GROUPS))
        for _ in range(GROUPS):
            joints, topology = group_joints(contact, rng, per_group, geometry)
            fk = impass.forward_kinematics(joints[:, 0], joints[:, 1], joints[:, 2], contact)
            ok = fk.status == Status.OK
            entry["poses"] += len(joints)
            entry["fk_ok"] += int(ok.sum())
            truth, poses = joints[ok], fk.pose[ok]
            if not len(truth):
                continue
            for pair in PAIRS:
                targets = {name: poses[:, ENTRY[name][0], ENTRY[name][1]] for name in pair}
                batch = impass.inverse_kinematics(targets, contact, **topology)
                for k in range(len(truth)):
                    count, status = int(batch.count[k]), Status(int(batch.status[k]))
                    entry["items"] += 1
                    entry["statuses"][status.name] = entry["statuses"].get(status.name, 0) + 1
                    solutions = batch.joints[k, :count]
                    error = np.abs(solutions - truth[k])
                    error[:, 0] = np.abs(np.angle(np.exp(1j * (solutions[:, 0] - truth[k, 0]))))
                    best = float(np.min(np.max(error / [1.0, scale, scale], axis=1))) if count else math.inf
                    if best <= 1e-6:
                        entry["found"] += 1
                        entry["worst_joint_error"] = max(entry["worst_joint_error"], best)
                    elif best <= 1e-4:  # beside another branch: a near-double root's sqrt(eps)
                        entry["near_double_root"] += 1
                        entry["worst_near_double_root"] = max(entry["worst_near_double_root"], best)
                    elif status in (Status.OK, Status.UNREACHABLE):  # wrong, and said to be sure
                        entry["misses"] += 1
                        if len(miss_examples) < 5:
                            miss_examples.append({"contact": contact, "pair": pair,
                                                  "joints": truth[k].tolist(), **topology,
                                                  "best_error": best})
                    else:
                        entry["flagged"] += 1
                # IK -> FK: every solution's joints give its pose back (one of the two branches)
                valid = (np.arange(batch.joints.shape[1])[None, :] < batch.count[:, None]) \
                    & ((batch.flags & impass.FLAGS["physical_branch"]) != 0)
                q = batch.joints[valid]
                if len(q):
                    again = impass.forward_kinematics(q[:, 0], q[:, 1], q[:, 2], contact)
                    mine = batch.pose[valid]
                    good = again.status == Status.OK
                    residual = np.max(np.abs(again.pose - mine), axis=(1, 2))
                    entry["solutions"] += int(good.sum())
                    if good.any():
                        entry["worst_fk_residual"] = max(entry["worst_fk_residual"],
                                                         float(np.max(residual[good])) / scale)
        summary[contact] = entry
    elapsed = time.perf_counter() - start
    misses = sum(e["misses"] for e in summary.values())
    print(f"soak (IMPASS): {sum(e['poses'] for e in summary.values())} random joint sets (seed {seed}) "
          f"in {GROUPS} topologies per contact case, FK -> IK (6 target pairs) -> FK")
    print(f"  {'contact':8s} {'FK ok':>7s} {'IK items':>8s} {'found':>7s} {'misses':>6s} {'flagged':>7s} "
          f"{'worst joint err':>15s} {'worst IK->FK rel':>16s}  statuses")
    for contact, e in summary.items():
        statuses = ", ".join(f"{k} {v}" for k, v in sorted(e["statuses"].items()))
        print(f"  {contact:8s} {e['fk_ok']:7d} {e['items']:8d} {e['found']:7d} {e['misses']:6d} "
              f"{e['flagged']:7d} {e['worst_joint_error']:15.1e} {e['worst_fk_residual']:16.1e}  {statuses}")
        if e["near_double_root"]:
            print(f"  {'':8s} and {e['near_double_root']} found only to "
                  f"{e['worst_near_double_root']:.1e} (beside another branch: near-double roots)")
    print(f"  ({elapsed:.1f} s)")
    for example in miss_examples:
        print(f"  MISS {example}")
    out = ROOT / "build" / "reliability"
    out.mkdir(parents=True, exist_ok=True)
    (out / "soak_impass.json").write_text(json.dumps({"seed": seed, "cases": summary, "misses": misses,
                                                      "miss_examples": miss_examples, "seconds": elapsed},
                                                     indent=2, sort_keys=True) + "\n")
    return 1 if misses else 0


if __name__ == "__main__":
    raise SystemExit(main())
