"""IMPASS: the generated C against the SymPy derivation evaluated with 30 digits (mpmath).

The references are the geometry-form expressions as the thesis writes them (Eqs. 9.1-9.8
with the closed-form tangent point, the virtual chains 9.13*, 9.13**, 9.14 in angles, the
joint maps, Eq. 9.26), not the trigonometry-free model forms the IK was generated from, so
those rewrites are checked too. Seeded random configurations and geometries (the geometry is
a runtime argument); tolerance 1e-12 relative, normwise: |c - exact| <= 1e-12 max(1, |exact|).
"""
import math

import mpmath
import numpy as np
import pytest
import sympy as sp

from derive.kinematics.frames import symbolic_transform
from derive.robots import impass as derivation
from parloco_gen._arrays import double_ptr
from parloco_gen._core import ffi, lib

mpmath.mp.dps = 30
CASES = 300
TOLERANCE = 1e-12
CONTACTS = ("parallel", "skew")
CODE = {"parallel": lib.PARLOCO_IMPASS_PARALLEL, "skew": lib.PARLOCO_IMPASS_SKEW}


def _mp(value):
    return value if isinstance(value, mpmath.mpf) else mpmath.mpf(float(value))


def mp_function(arguments, exprs, exact=False):
    """mpmath evaluation of exprs (inputs: numbers or sequences; mpf inputs kept exact).
    Returns floats, or the mpf values themselves when exact=True (to chain stages)."""
    function = sp.lambdify(arguments, list(exprs), modules="mpmath", cse=True)

    def evaluate(*values):
        converted = [_mp(v) if np.ndim(v) == 0 and not isinstance(v, list) else [_mp(x) for x in v]
                     for v in values]
        out = function(*converted)
        return list(out) if exact else np.array([float(v) for v in out])

    return evaluate


def assert_close(computed, exact, what, tolerance=TOLERANCE):
    scale = max(1.0, float(np.max(np.abs(exact))))
    error = float(np.max(np.abs(np.asarray(computed) - exact)))
    assert error <= tolerance * scale, f"{what}: C {computed} vs SymPy {exact} (error {error:.3g})"


def random_geometry(rng):
    return np.array([rng.uniform(6, 30), rng.uniform(-5, 5), rng.uniform(-50, -20),
                     rng.uniform(5, 25), rng.uniform(10, 30), rng.uniform(15, 40)])


def fk_reference(contact):
    """Eqs. 9.1-9.3 for the tips, then Eq. 9.5* (closed form) and Eqs. 9.6-9.8, chained in
    mpmath (two stages, so that SymPy never expands the tips into the pose)."""
    branch = sp.Symbol("branch", real=True)
    tips = sp.symbols("p0:6", real=True)
    P1, P2 = sp.Matrix(tips[:3]), sp.Matrix(tips[3:])
    P3, _ = derivation.tangent_point(P1, P2, branch)
    pose = derivation.body_pose_from_contacts(P1, P2, P3)
    tips_exact = mp_function([derivation.GEOMETRY, derivation.JOINTS],
                             [*derivation.spoke_tips(contact)[0], *derivation.spoke_tips(contact)[1]],
                             exact=True)
    pose_exact = mp_function([derivation.GEOMETRY, tips, branch], [*pose[:3, :].reshape(12, 1), *P3])

    def evaluate(geometry, joints, sign):
        return pose_exact(geometry, tips_exact(geometry, joints), sign)

    return evaluate


@pytest.mark.parametrize("contact", CONTACTS)
def test_forward_kinematics(contact):
    rng = np.random.default_rng(11 if contact == "parallel" else 12)
    exact = fk_reference(contact)
    checked = 0
    while checked < CASES:
        geometry = random_geometry(rng)
        joints = np.array([rng.uniform(-math.pi, math.pi), rng.uniform(0, 30), rng.uniform(0, 30)])
        pose, tail, virtual, tips = np.empty(32), np.empty(6), np.empty(6), np.empty(6)
        status = lib.parloco_impass_forward_kinematics(
            double_ptr(geometry), CODE[contact], double_ptr(joints), double_ptr(pose),
            double_ptr(tail), double_ptr(virtual), double_ptr(tips))
        if status == lib.PARLOCO_UNREACHABLE:
            continue
        assert status == 0
        for k, branch in enumerate((1, -1)):
            reference = exact(geometry, joints, branch)
            assert_close(np.concatenate([pose[16 * k: 16 * k + 12], tail[3 * k: 3 * k + 3]]),
                         reference, f"{contact} FK case {checked} branch {branch}")
        checked += 1


def _virtual_reference(which):
    if which == "parallel":
        virtual = (derivation.Theta1, derivation.D2, derivation.gamma)
        pose, topology = derivation.virtual_pose_parallel(), (derivation.dd,)
    elif which == "parallel_equal":
        virtual = (derivation.Theta1, derivation.D2, derivation.gamma)
        pose, topology = derivation.virtual_pose_parallel_equal(), ()
    else:
        virtual = (derivation.Theta1, derivation.Theta2, derivation.gamma)
        pose, topology = derivation.virtual_pose_skew(), (derivation.e_dist,)
    return mp_function([derivation.GEOMETRY, *topology, virtual], pose[:3, :].reshape(12, 1))


@pytest.mark.parametrize("which", ["parallel", "parallel_equal", "skew"])
def test_virtual_serial_poses(which):
    rng = np.random.default_rng({"parallel": 21, "parallel_equal": 22, "skew": 23}[which])
    exact = _virtual_reference(which)
    contact = "skew" if which == "skew" else "parallel"
    for case in range(CASES):
        geometry = random_geometry(rng)
        virtual = np.array([rng.uniform(-4, 4), rng.uniform(-30, 30), rng.uniform(-4, 4)])
        if which == "skew":
            virtual[1] = rng.uniform(-4, 4)
            topology = geometry[0] + rng.uniform(0.1, 30)
        else:
            topology = 0.0 if which == "parallel_equal" else rng.uniform(-20, 20)
        pose = np.empty(16)
        assert lib.parloco_impass_virtual_serial_pose(double_ptr(geometry), CODE[contact], topology,
                                                      double_ptr(virtual), double_ptr(pose)) == 0
        reference = exact(geometry, virtual) if which == "parallel_equal" else \
            exact(geometry, topology, virtual)
        assert_close(pose[:12], reference, f"{which} virtual pose case {case}")


@pytest.mark.parametrize("contact", CONTACTS)
def test_joint_maps_and_eq_9_26(contact):
    rng = np.random.default_rng(31 if contact == "parallel" else 32)
    o_T_b, pose_symbols = symbolic_transform("o_T_b")
    if contact == "parallel":
        virtual = (derivation.Theta1, derivation.D2, derivation.gamma)
        topology = derivation.dd
        forward = derivation.actual_from_virtual_parallel(virtual, topology)
        chain = derivation.virtual_pose_parallel()
    else:
        virtual = (derivation.Theta1, derivation.Theta2, derivation.gamma)
        topology = derivation.e_dist
        forward = derivation.actual_from_virtual_skew(virtual)
        chain = derivation.virtual_pose_skew()
    map_exact = mp_function([derivation.GEOMETRY, topology, virtual], forward)
    chain_exact = mp_function([derivation.GEOMETRY, topology, virtual], chain.reshape(16, 1))
    eq_9_26 = mp_function([derivation.GEOMETRY, topology, pose_symbols],
                          derivation.joints_from_pose(contact, o_T_b, topology))
    for case in range(CASES):
        geometry = random_geometry(rng)
        if contact == "parallel":
            q = np.array([rng.uniform(-1.5, 1.5), rng.uniform(5, 30), rng.uniform(-1.5, 1.5)])
            top = rng.uniform(-20, 20)
        else:
            q = np.array([rng.uniform(-1.5, 1.5), rng.uniform(-2.0, 2.0), rng.uniform(-1.5, 1.5)])
            top = geometry[0] + rng.uniform(0.5, 30)
        joints = np.empty(3)
        assert lib.parloco_impass_actual_joints(double_ptr(geometry), CODE[contact], top,
                                                double_ptr(q), double_ptr(joints)) == 0
        reference = map_exact(geometry, top, q)
        reference[0] = math.remainder(reference[0], 2 * math.pi)
        assert_close(joints, reference, f"{contact} joint map case {case}")
        pose = chain_exact(geometry, top, q)
        back = np.empty(3)
        assert lib.parloco_impass_joints_from_pose(double_ptr(geometry), CODE[contact], top,
                                                   double_ptr(pose), double_ptr(back)) == 0
        assert_close(back, eq_9_26(geometry, top, pose), f"{contact} Eq. 9.26 case {case}")


PAIRS = [("h14", "h24"), ("h14", "h34"), ("h24", "h34"), ("h12", "h22"), ("h12", "h32"), ("h22", "h32")]
ENTRY = {"h12": 1, "h22": 5, "h32": 9, "h14": 3, "h24": 7, "h34": 11}


@pytest.mark.parametrize("contact", CONTACTS)
def test_reduced_ik_branches(contact):
    """Every branch the C returns: its pose is the angle-form chain at its virtual joints, its
    joints are the joint map of them, and it meets both targets and the tangency C_c,G = R."""
    rng = np.random.default_rng(41 if contact == "parallel" else 42)
    if contact == "parallel":
        virtual = (derivation.Theta1, derivation.D2, derivation.gamma)
        topology_symbol, chain = derivation.dd, derivation.virtual_pose_parallel()
        joint_map = derivation.actual_from_virtual_parallel(virtual, topology_symbol)
    else:
        virtual = (derivation.Theta1, derivation.Theta2, derivation.gamma)
        topology_symbol, chain = derivation.e_dist, derivation.virtual_pose_skew()
        joint_map = derivation.actual_from_virtual_skew(virtual)
    height = derivation.tail_in_ground(chain)[2]
    exact = mp_function([derivation.GEOMETRY, topology_symbol, virtual],
                        [*chain[:3, :].reshape(12, 1), height, *joint_map])
    n = lib.PARLOCO_IMPASS_MAX_SOLUTIONS
    branches = 0
    case = 0
    while case < CASES // 3:
        geometry = random_geometry(rng)
        joints = np.array([rng.uniform(-1.2, 1.2), rng.uniform(2, 25), rng.uniform(2, 25)])
        poses, tails, virtual_fk, tips = np.empty(32), np.empty(6), np.empty(6), np.empty(6)
        if lib.parloco_impass_forward_kinematics(
                double_ptr(geometry), CODE[contact], double_ptr(joints), double_ptr(poses),
                double_ptr(tails), double_ptr(virtual_fk), double_ptr(tips)) != 0:
            continue
        start = poses[:16]
        top = (joints[1] - joints[2] if contact == "parallel"
               else float(np.linalg.norm(tips[:3] - tips[3:])))
        case += 1
        for pair_index, pair in enumerate(PAIRS):
            targets = np.array([start[ENTRY[pair[0]]], start[ENTRY[pair[1]]]])
            out_v, out_j, out_t = np.empty(3 * n), np.empty(3 * n), np.empty(3 * n)
            out_p, flags, count = np.empty(16 * n), np.empty(n, dtype=np.intc), ffi.new("int *")
            status = lib.parloco_impass_inverse_kinematics(
                double_ptr(geometry), CODE[contact], top, pair_index, double_ptr(targets),
                double_ptr(out_v), double_ptr(out_j), double_ptr(out_p), double_ptr(out_t),
                ffi.from_buffer("int[]", flags), count)
            assert status in (0, lib.PARLOCO_SINGULAR) and count[0] >= 1
            for i in range(count[0]):
                reference = exact(geometry, top, out_v[3 * i: 3 * i + 3])
                pose = out_p[16 * i: 16 * i + 12]
                assert_close(pose, reference[:12], f"{contact} {pair} case {case} branch {i} pose")
                joints = out_j[3 * i: 3 * i + 3].copy()
                joints[0] -= round((joints[0] - reference[13]) / (2 * math.pi)) * 2 * math.pi
                assert_close(joints, reference[13:], f"{contact} {pair} case {case} joints")
                scale = max(1.0, geometry[4])
                assert abs(reference[12] - geometry[4]) <= 1e-9 * scale, "tangency C_c,G = R"
                for k, name in enumerate(pair):
                    assert abs(reference[ENTRY[name]] - targets[k]) <= 1e-9 * max(1.0, abs(targets[k]))
                branches += 1
    assert branches >= CASES // 3 * len(PAIRS)
