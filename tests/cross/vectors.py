"""C test vectors for the embedded-target check (`make cross`, issue 8).

Inputs and the expected outputs of every public C entry point, computed on this (x86-64)
machine by the compiled core that the rest of the test suite checks against SymPy, written as
a C header of exact hexadecimal double literals. tests/cross/test_vectors.c recomputes every
output on the target (under qemu-user) and compares. The header goes under build/, never into
generated/.

    python tests/cross/vectors.py build/cross/parloco_vectors.h
"""
from __future__ import annotations

import math
import sys
from pathlib import Path

import numpy as np

from parloco_gen import strider
from parloco_gen._arrays import double_ptr, int_ptr
from parloco_gen._core import ffi, lib
from parloco_gen._strider_robot import STANCE, strider_robot

GEOMETRIES = [
    strider.Geometry(),
    strider.Geometry(L0=(0.09, 0.1, 0.095), L1=(0.0, 0.01, 0.02), L2=0.1, L3=(0.52, 0.48, 0.5),
                     L4=(1.25, 1.3, 1.35), theta1=(0.0, 0.05, -0.04)),
    strider.Geometry(L3=0.9, L4=0.9),  # equal links: the foot can reach the flexure joint
]
MASKS = [  # every case family, Table 3.4's 2-2-2 first
    [[0, 1, 1], [1, 0, 1], [1, 1, 0]], [[1, 1, 1]] * 3, [[1, 1, 1], [1, 1, 1], [0, 1, 1]],
    [[1, 1, 1], [1, 1, 1], [0, 0, 1]], [[1, 1, 1], [1, 1, 1], [0, 1, 0]],
    [[1, 1, 1], [1, 1, 1], [1, 0, 0]], [[1, 1, 1], [1, 0, 1], [0, 1, 1]],
    [[0, 1, 1], [1, 1, 1], [0, 1, 0]], [[0, 1, 1]] * 3, [[1, 0, 1]] * 3, [[1, 1, 0]] * 3,
]
TABLE_3_2 = [[0.716, 0.0, 0.0], [-0.358, 0.620, 0.0], [-0.358, -0.620, 0.0]]


def literal(x: float) -> str:
    """An exact C99 double literal (hexadecimal), NAN / HUGE_VAL for non-finite values."""
    x = float(x)
    if math.isnan(x):
        return "NAN"
    if math.isinf(x):
        return "HUGE_VAL" if x > 0 else "-HUGE_VAL"
    return float.hex(x)


def c_array(name: str, values, ctype: str = "double") -> str:
    flat = np.asarray(values, dtype=float if ctype == "double" else np.int64).ravel()
    items = [literal(v) if ctype == "double" else str(int(v)) for v in flat]
    lines = [", ".join(items[k:k + 4]) for k in range(0, len(items), 4)] or ["0"]
    body = ",\n    ".join(lines)
    return f"static const {ctype} {name}[{max(len(items), 1)}] = {{\n    {body}\n}};\n"


def _poses(rng, n):
    return [strider.body_pose(rng.uniform(-0.3, 0.3), rng.uniform(-0.3, 0.3), rng.uniform(-3, 3),
                              [rng.uniform(-0.2, 0.2), rng.uniform(-0.2, 0.2), rng.uniform(1.0, 1.6)])
            for _ in range(n)]


def _joints(rng, n):
    return [np.stack([rng.uniform(-0.8, 0.8, 3), rng.uniform(0.3, 1.2, 3), rng.uniform(-2.2, -0.4, 3)], 1)
            for _ in range(n)]


def build_vectors(seed: int = 8) -> dict[str, tuple[str, np.ndarray]]:
    rng = np.random.default_rng(seed)
    out: dict[str, tuple[str, np.ndarray]] = {}

    def put(name, values, ctype="double"):
        out[name] = (ctype, np.asarray(values))

    models = [g.model() for g in GEOMETRIES]
    put("pv_geometry", [g.per_leg() for g in GEOMETRIES])
    put("pv_model", models)

    # body pose
    rpy = rng.uniform(-1.5, 1.5, (6, 3))
    position = rng.uniform(-1, 1, (6, 3))
    put("pv_rpy", rpy)
    put("pv_position", position)
    put("pv_body_pose", [strider.body_pose(*a, p) for a, p in zip(rpy, position)])

    # inverse displacement: per geometry, random reachable stances over Table 3.2, both knees,
    # one unreachable (body 4 m up) and one with a foot on leg 1's rotator axis (SINGULAR)
    ik_model, ik_pose, ik_feet, ik_knee, ik_rot, ik_joints, ik_status, ik_legs = ([] for _ in range(8))
    for g, (geometry, model) in enumerate(zip(GEOMETRIES, models)):
        cases = [(p, np.array(TABLE_3_2)) for p in _poses(rng, 4)]
        cases.append((strider.body_pose(0, 0, 0, [0, 0, 4.0]), np.array(TABLE_3_2)))
        frames = strider.leg_frames(np.zeros((3, 3)), geometry)
        on_axis = frames[:, 4, :3, 3].copy()
        on_axis[0] = frames[0, 1, :3, 3] + 0.9 * frames[0, 1, :3, 2]
        cases.append((np.eye(4), on_axis))
        for pose, feet in cases:
            for knee, rotator in (((-1, -1, -1), (1, 1, 1)), ((1, -1, 1), (-1, 1, 1))):
                joints, legs = np.empty(9), np.empty(3, dtype=np.intc)
                status = lib.parloco_strider_inverse_displacement(
                    double_ptr(model), double_ptr(np.ascontiguousarray(pose)),
                    double_ptr(np.ascontiguousarray(feet)), ffi.new("int[3]", list(knee)),
                    ffi.new("int[3]", list(rotator)), double_ptr(joints), int_ptr(legs))
                ik_model.append(g)
                ik_pose.append(pose)
                ik_feet.append(feet)
                ik_knee.append(knee)
                ik_rot.append(rotator)
                ik_joints.append(joints)
                ik_status.append(status)
                ik_legs.append(legs)
    put("pv_ik_model", ik_model, "int")
    put("pv_ik_pose", ik_pose)
    put("pv_ik_feet", ik_feet)
    put("pv_ik_knee", ik_knee, "int")
    put("pv_ik_rotator", ik_rot, "int")
    put("pv_ik_joints", ik_joints)
    put("pv_ik_status", ik_status, "int")
    put("pv_ik_leg_status", ik_legs, "int")

    # feet and leg frames
    fj_pose, fj_joints = _poses(rng, 6), _joints(rng, 6)
    put("pv_fj_pose", fj_pose)
    put("pv_fj_joints", fj_joints)
    put("pv_fj_feet", [strider.feet_from_joints(q, p, GEOMETRIES[1]) for p, q in zip(fj_pose, fj_joints)])
    put("pv_frames", [strider.leg_frames(q, GEOMETRIES[1]) for q in fj_joints])

    # forward displacement: Table 3.3's stance and random ones, every case family
    fk_joints, fk_sides, fk_mask, fk_status, fk_n, fk_total = ([] for _ in range(6))
    fk_poses, fk_sol, fk_feet, fk_res, fk_stable = ([] for _ in range(5))
    table_pose = strider.body_pose(math.radians(10), math.radians(5), 0.0, [0, 0, 1.6])
    stances = [strider.inverse_displacement(table_pose, TABLE_3_2)]
    stances += [strider.inverse_displacement(p, TABLE_3_2) for p in _poses(rng, 2)]
    feet_array = np.array(TABLE_3_2)
    sides = [float(np.linalg.norm(feet_array[i] - feet_array[(i + 1) % 3])) for i in range(3)]
    for joints in stances:
        for mask in MASKS:
            result = strider.forward_displacement(joints, np.array(mask, bool), None, sides)
            n = len(result.solutions)
            fk_joints.append(joints)
            fk_sides.append(sides)
            fk_mask.append(np.array(mask).ravel())
            fk_status.append(int(result.status))
            fk_n.append(n)
            fk_total.append(result.total)
            pad = 16 - n
            fk_poses.append(np.concatenate([[s.pose for s in result.solutions], np.zeros((pad, 4, 4))])
                            if n else np.zeros((16, 4, 4)))
            fk_sol.append(np.concatenate([[s.joints for s in result.solutions], np.zeros((pad, 3, 3))])
                          if n else np.zeros((16, 3, 3)))
            fk_feet.append(np.concatenate([[s.feet for s in result.solutions], np.zeros((pad, 3, 3))])
                           if n else np.zeros((16, 3, 3)))
            fk_res.append([s.residual for s in result.solutions] + [0.0] * pad)
            fk_stable.append([int(s.stable) for s in result.solutions] + [0] * pad)
    # what strider.forward_displacement and fk_polynomial solve on: parloco_stance_* on legs 1-3
    # of STriDER's Robot (the default geometry)
    put("pv_fk_poe", strider_robot(strider.Geometry())._stance_poe(STANCE))
    put("pv_fk_joints", fk_joints)
    put("pv_fk_sides", fk_sides)
    put("pv_fk_mask", fk_mask, "int")
    put("pv_fk_status", fk_status, "int")
    put("pv_fk_n", fk_n, "int")
    put("pv_fk_total", fk_total, "int")
    put("pv_fk_poses", fk_poses)
    put("pv_fk_solutions", fk_sol)
    put("pv_fk_feet", fk_feet)
    put("pv_fk_residuals", fk_res)
    put("pv_fk_stable", fk_stable, "int")
    poly = strider.fk_polynomial(stances[0], [0, 1, 2], None, sides, 0.3)
    put("pv_poly_joints", stances[0])
    put("pv_poly_sides", sides)
    put("pv_poly", poly)

    # instantaneous kinematics
    jac_joints = _joints(rng, 5) + [np.array([[0.2, 0.7, 0.0], [0.1, 0.6, -1.0], [-0.1, 0.8, -1.2]])]
    twists = rng.uniform(-1, 1, (len(jac_joints), 6))
    active = [1, 0, 1, 0, 1, 1, 1, 1, 1]
    jx, jq, cond, rates, foot_rates, rates_status, bt, bt_res, bt_status, cond_status = (
        [] for _ in range(10))
    for q, twist in zip(jac_joints, twists):
        J_x, J_q = np.empty(54), np.empty(9)
        lib.parloco_strider_jacobians(double_ptr(models[0]), double_ptr(q), double_ptr(J_x), double_ptr(J_q))
        jx.append(J_x)
        jq.append(J_q)
        report = np.empty(4)
        cond_status.append(lib.parloco_strider_jacobian_conditioning(
            double_ptr(models[0]), double_ptr(q), int_ptr(np.array(active, np.intc)), 1e-9,
            double_ptr(report)))
        cond.append(report)
        r, f = np.empty(9), np.empty(9)
        rates_status.append(lib.parloco_strider_joint_rates(
            double_ptr(models[0]), double_ptr(q), double_ptr(twist), double_ptr(fj_pose[0]),
            double_ptr(r), double_ptr(f)))
        rates.append(r)
        foot_rates.append(f)
        t, res = np.empty(6), ffi.new("double *")
        rate_in = np.nan_to_num(r)
        bt_status.append(lib.parloco_strider_body_twist(
            double_ptr(models[0]), double_ptr(q), int_ptr(np.array(active, np.intc)),
            double_ptr(rate_in), ffi.NULL, double_ptr(t), res))
        bt.append(t)
        bt_res.append(res[0])
    put("pv_jac_joints", jac_joints)
    put("pv_twists", twists)
    put("pv_active", active, "int")
    put("pv_jx", jx)
    put("pv_jq", jq)
    put("pv_cond", cond)
    put("pv_cond_status", cond_status, "int")
    put("pv_rates", rates)
    put("pv_foot_rates", foot_rates)
    put("pv_rates_status", rates_status, "int")
    put("pv_bt", bt)
    put("pv_bt_residual", bt_res)
    put("pv_bt_status", bt_status, "int")

    # the root finder: well-separated roots, degrees 3..16
    roots_coeffs, roots_degree, roots_re, roots_im, roots_n = ([] for _ in range(5))
    for degree in (3, 5, 8, 12, 16):
        real = np.sort(rng.uniform(-3, 3, degree // 2))
        pairs = [complex(rng.uniform(-2, 2), rng.uniform(0.3, 2)) for _ in range((degree - len(real)) // 2)]
        roots = list(real) + [z for p in pairs for z in (p, p.conjugate())]
        while len(roots) < degree:
            roots.append(rng.uniform(3.5, 4))
        coeffs = np.real(np.poly(roots))[::-1]
        re_, im_, n_ = np.empty(16), np.empty(16), ffi.new("int *")
        lib.parloco_poly_roots(degree, double_ptr(np.ascontiguousarray(coeffs)), double_ptr(re_),
                               double_ptr(im_), n_)
        roots_coeffs.append(np.concatenate([coeffs, np.zeros(17 - len(coeffs))]))
        roots_degree.append(degree)
        roots_re.append(re_)
        roots_im.append(im_)
        roots_n.append(n_[0])
    put("pv_roots_coeffs", roots_coeffs)
    put("pv_roots_degree", roots_degree, "int")
    put("pv_roots_re", [np.where(np.arange(16) < n, r, 0.0) for r, n in zip(roots_re, roots_n)])
    put("pv_roots_im", [np.where(np.arange(16) < n, r, 0.0) for r, n in zip(roots_im, roots_n)])
    put("pv_roots_n", roots_n, "int")

    # IMPASS (Ch. 9): forward kinematics and the reduced IK of its poses, both contact cases
    geometry = np.array([16.0, 0.0, -35.0, 14.0, 21.0, 23.5])
    fk_in, fk_contact, fk_status, fk_pose, fk_tail, fk_virtual = ([] for _ in range(6))
    ik_contact, ik_topology, ik_pair, ik_targets, ik_status, ik_count, ik_joints, ik_pose = (
        [] for _ in range(8))
    entries = [(3, 7), (3, 11), (7, 11), (1, 5), (1, 9), (5, 9)]
    for contact in (0, 1):
        for _ in range(6):
            q = np.array([rng.uniform(-1.2, 1.2), rng.uniform(2, 22), rng.uniform(2, 22)])
            pose, tail, virtual, tips = np.empty(32), np.empty(6), np.empty(6), np.empty(6)
            status = lib.parloco_impass_forward_kinematics(double_ptr(geometry), contact, double_ptr(q),
                                                           double_ptr(pose), double_ptr(tail),
                                                           double_ptr(virtual), double_ptr(tips))
            fk_in.append(q)
            fk_contact.append(contact)
            fk_status.append(status)
            fk_pose.append(pose)
            fk_tail.append(tail)
            fk_virtual.append(virtual)
            if status != 0:
                continue
            topology = q[1] - q[2] if contact == 0 else float(np.linalg.norm(tips[:3] - tips[3:]))
            for pair in range(6):
                targets = np.array([pose[entries[pair][0]], pose[entries[pair][1]]])
                vj, joints, poses = np.empty(24), np.empty(24), np.empty(128)
                tails, flags, count = np.empty(24), np.empty(8, dtype=np.intc), ffi.new("int *")
                status = lib.parloco_impass_inverse_kinematics(
                    double_ptr(geometry), contact, topology, pair, double_ptr(targets), double_ptr(vj),
                    double_ptr(joints), double_ptr(poses), double_ptr(tails), int_ptr(flags), count)
                n = count[0]
                ik_contact.append(contact)
                ik_topology.append(topology)
                ik_pair.append(pair)
                ik_targets.append(targets)
                ik_status.append(status)
                ik_count.append(n)
                ik_joints.append(np.where(np.arange(24) < 3 * n, joints, 0.0))
                ik_pose.append(np.where(np.arange(128) < 16 * n, poses, 0.0))
    put("pv_impass_geometry", geometry)
    put("pv_ifk_joints", fk_in)
    put("pv_ifk_contact", fk_contact, "int")
    put("pv_ifk_status", fk_status, "int")
    put("pv_ifk_pose", fk_pose)
    put("pv_ifk_tail", fk_tail)
    put("pv_ifk_virtual", fk_virtual)
    put("pv_iik_contact", ik_contact, "int")
    put("pv_iik_topology", ik_topology)
    put("pv_iik_pair", ik_pair, "int")
    put("pv_iik_targets", ik_targets)
    put("pv_iik_status", ik_status, "int")
    put("pv_iik_count", ik_count, "int")
    put("pv_iik_joints", ik_joints)
    put("pv_iik_pose", ik_pose)

    atan_in = np.concatenate([rng.uniform(-3, 3, (16, 2)), [[0.0, -1.0], [1e-200, 1.0], [1.0, 0.0]]])
    put("pv_atan2_in", atan_in)
    put("pv_atan2_out", [lib.parloco_atan2(y, x) for y, x in atan_in])
    return out


def header(vectors: dict[str, tuple[str, np.ndarray]]) -> str:
    parts = ["/* C test vectors for tests/cross/test_vectors.c: inputs and the outputs the x86-64\n"
             " * build of generated/ computed for them (tests/cross/vectors.py). Written by the test\n"
             " * suite into build/; do not edit. */\n",
             "#ifndef PARLOCO_VECTORS_H\n#define PARLOCO_VECTORS_H\n#include <math.h>\n"]
    counts = {
        "PV_GEOMETRIES": len(GEOMETRIES), "PV_POSES": len(vectors["pv_rpy"][1]),
        "PV_IK": len(vectors["pv_ik_status"][1]), "PV_FJ": len(vectors["pv_fj_pose"][1]),
        "PV_FK": len(vectors["pv_fk_status"][1]), "PV_JAC": len(vectors["pv_jac_joints"][1]),
        "PV_ROOTS": len(vectors["pv_roots_n"][1]), "PV_ATAN2": len(vectors["pv_atan2_out"][1]),
        "PV_IFK": len(vectors["pv_ifk_status"][1]), "PV_IIK": len(vectors["pv_iik_status"][1]),
    }
    parts += [f"#define {k} {v}\n" for k, v in counts.items()]
    for name, (ctype, values) in vectors.items():
        parts.append(c_array(name, values, ctype))
    parts.append("#endif /* PARLOCO_VECTORS_H */\n")
    return "\n".join(parts)


def write_header(path: Path) -> Path:
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(header(build_vectors()), encoding="utf-8")
    return path


if __name__ == "__main__":
    print(f"wrote {write_header(Path(sys.argv[1] if len(sys.argv) > 1 else 'build/cross/parloco_vectors.h'))}")
