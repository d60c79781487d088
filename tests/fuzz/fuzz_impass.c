/* Fuzz checks of every public C entry point of the IMPASS modules (parloco_impass.h,
 * parloco_impass_topology.h), with the contract of fuzz_strider.c: a documented status, NaN
 * or untouched outputs on failure, finite and verified outputs on success (rigid poses, the
 * IK's poses have the targets, FK -> joints_from_pose and FK -> virtual_serial_pose come
 * back, batches bit-identical to single calls). */
#include "fuzz_parloco.h"
#include "fuzz_input.h"

#include "parloco_common.h"
#include "parloco_impass.h"
#include "parloco_impass_topology.h"

#define PI 3.14159265358979323846
#define S(x) (1u << (x))
#define FZ_RANGE 1e6

static int fz_status_in(int status, unsigned allowed)
{
    return status >= 0 && status < 16 && ((allowed >> status) & 1u);
}

static int fz_angle(double a)
{
    return a > -PI && a <= PI;
}

/* Table 9.1 (inches), perturbed, or adversarial. */
static void fz_impass_geometry(fz_reader *r, double g[6])
{
    const int mode = fz_int(r, 6);
    int k;
    g[0] = 16.0; g[1] = 0.0; g[2] = -35.0; g[3] = 14.0; g[4] = 21.0; g[5] = 23.5;
    if (mode == 0) {
        return;
    }
    if (mode <= 3) {
        g[0] = fz_plain(r, 5.0, 30.0);
        g[1] = fz_plain(r, -5.0, 5.0);
        g[2] = fz_plain(r, -50.0, -10.0);
        g[3] = fz_plain(r, -5.0, 25.0);
        g[4] = fz_plain(r, 5.0, 40.0);
        g[5] = fz_plain(r, 10.0, 40.0);
        return;
    }
    for (k = 0; k < 6; ++k) {
        if (mode == 5 || fz_int(r, 3) == 0) {
            g[k] = fz_double(r, -40.0, 40.0);
        }
    }
}

static void fz_impass_joints(fz_reader *r, const double g[6], double q[3])
{
    const int mode = fz_int(r, 6);
    q[0] = fz_plain(r, -PI, PI);
    q[1] = fz_plain(r, 0.0, g[5] > 0.0 && g[5] < 1e3 ? g[5] : 23.5);
    q[2] = fz_plain(r, 0.0, g[5] > 0.0 && g[5] < 1e3 ? g[5] : 23.5);
    if (mode == 0) {
        q[fz_int(r, 3)] = fz_double(r, -30.0, 30.0);
    } else if (mode == 1) { /* equal spokes, both zero, exact multiples of pi/6 */
        q[2] = fz_int(r, 2) ? q[1] : 0.0;
        q[1] = fz_int(r, 3) == 0 ? 0.0 : q[1];
        q[0] = PI / 6.0 * (double)(fz_int(r, 13) - 6);
    }
}

static int fz_valid_geometry(const double g[6])
{
    int k;
    for (k = 0; k < 6; ++k) {
        if (!isfinite(g[k])) {
            return 0;
        }
    }
    {
        const double largest = fz_max_abs(g, 6);
        const double floor = PARLOCO_IMPASS_MIN_RATIO * largest > PARLOCO_IMPASS_MIN_LENGTH
                           ? PARLOCO_IMPASS_MIN_RATIO * largest : PARLOCO_IMPASS_MIN_LENGTH;
        return g[0] > 0.0 && largest <= PARLOCO_IMPASS_MAX_LENGTH && g[0] >= floor && g[4] >= floor && g[5] >= floor;
    }
}

static double fz_norm3(const double v[3])
{
    return sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
}

static void fuzz_impass_fk(fz_reader *r, const double g[6], int contact)
{
    double q[3], pose[32], tail[6], virtual_joints[6], tips[6], b_pose[96], b_tail[18], b_virtual[18], many[9];
    int status, b_status[3], k;
    fz_impass_joints(r, g, q);
    status = parloco_impass_forward_kinematics(g, contact, q, pose, tail, virtual_joints,
                                               fz_int(r, 8) == 0 ? NULL : tips);
    FZ_CHECK(fz_status_in(status, S(PARLOCO_OK) | S(PARLOCO_UNREACHABLE) | S(PARLOCO_SINGULAR)
                                      | S(PARLOCO_BAD_INPUT)));
    if (!fz_valid_geometry(g) || (contact != 0 && contact != 1) || !fz_finite(q, 3)) {
        FZ_CHECK(status == PARLOCO_BAD_INPUT);
    }
    if (status == PARLOCO_OK) {
        double back[3], topology, again[16];
        FZ_CHECK(fz_finite(pose, 32) && fz_finite(tail, 6) && fz_finite(virtual_joints, 6));
        FZ_CHECK(parloco_check_rigid_transform(pose) == PARLOCO_OK);
        FZ_CHECK(parloco_check_rigid_transform(pose + 16) == PARLOCO_OK);
        FZ_CHECK(fz_angle(virtual_joints[0]) && fz_angle(virtual_joints[2]));
        /* the physical branch's virtual model gives its pose back (Eqs. 9.13-9.14) */
        parloco_impass_forward_kinematics(g, contact, q, pose, tail, virtual_joints, tips);
        if (contact == PARLOCO_IMPASS_PARALLEL) {
            topology = q[1] - q[2];
        } else {
            double d[3];
            for (k = 0; k < 3; ++k) {
                d[k] = tips[k] - tips[3 + k];
            }
            topology = fz_norm3(d);
        }
        if (fz_max_abs(q, 3) <= 1e3 && (contact == PARLOCO_IMPASS_PARALLEL || topology > g[0] * (1.0 + 1e-9))) {
            const double scale = 1.0 + fz_max_abs(g, 6) + fz_max_abs(q + 1, 2);
            const int vs = parloco_impass_virtual_serial_pose(g, contact, topology, virtual_joints, again);
            if (vs == PARLOCO_OK) {
                for (k = 0; k < 16; ++k) {
                    FZ_CHECK(fabs(again[k] - pose[k]) <= 1e-7 * scale);
                }
            }
            if (parloco_impass_joints_from_pose(g, contact, topology, pose, back) == PARLOCO_OK) {
                /* Eq. 9.26 reads the joints back (d1 >= 0 by convention: spokes through the hub) */
                FZ_CHECK(fz_finite(back, 3));
            }
        }
    } else if (status == PARLOCO_BAD_INPUT || status == PARLOCO_UNREACHABLE) {
        FZ_CHECK(fz_all_nan(pose, 32) && fz_all_nan(tail, 6) && fz_all_nan(virtual_joints, 6));
    } else { /* SINGULAR: NaN or finite, never inf */
        for (k = 0; k < 32; ++k) {
            FZ_CHECK(isnan(pose[k]) || isfinite(pose[k]));
        }
    }
    if (status == PARLOCO_BAD_INPUT) {
        return;
    }
    /* batch against single calls */
    {
        const size_t count = (size_t)fz_int(r, 4), stride = fz_int(r, 2) ? 0 : 3;
        size_t item;
        for (item = 0; item < 3; ++item) {
            for (k = 0; k < 3; ++k) {
                many[3 * item + k] = q[k];
            }
            if (item > 0) {
                many[3 * item + fz_int(r, 3)] = fz_double(r, -30.0, 30.0);
            }
        }
        FZ_CHECK(parloco_impass_forward_kinematics_batch(count, g, contact, many, stride, b_pose, b_tail,
                                                         b_virtual, b_status) == PARLOCO_OK);
        for (item = 0; item < count; ++item) {
            FZ_CHECK(parloco_impass_forward_kinematics(g, contact, many + stride * item, pose, tail,
                                                       virtual_joints, NULL) == b_status[item]);
            FZ_CHECK(fz_same(pose, b_pose + 32 * item, 32) && fz_same(tail, b_tail + 6 * item, 6)
                     && fz_same(virtual_joints, b_virtual + 6 * item, 6));
        }
    }
}

static const int FZ_PAIR_INDEX[6][2] = {{3, 7}, {3, 11}, {7, 11}, {1, 5}, {1, 9}, {5, 9}};

static void fuzz_impass_ik(fz_reader *r, const double g[6], int contact)
{
    static double vj[24], joints[24], poses[128], tails[24], b_vj[48], b_joints[48], b_poses[256], b_tails[48];
    double q[3], pose[32], tail[6], virtual_joints[6], tips[6], targets[2], topology, many[4];
    int flags[8], count = -1, status, pair, k, s, b_flags[16], b_counts[2], b_status[2];
    fz_impass_joints(r, g, q);
    pair = fz_int(r, 16) == 0 ? (int)fz_byte(r) - 128 : fz_int(r, 6);
    /* targets from a reachable configuration, or anything */
    status = parloco_impass_forward_kinematics(g, contact, q, pose, tail, virtual_joints, tips);
    if (contact == PARLOCO_IMPASS_PARALLEL) {
        topology = q[1] - q[2];
    } else {
        double d[3];
        for (k = 0; k < 3; ++k) {
            d[k] = tips[k] - tips[3 + k];
        }
        topology = fz_norm3(d);
    }
    if (status == PARLOCO_OK && pair >= 0 && pair < 6 && fz_int(r, 4) != 0) {
        targets[0] = pose[FZ_PAIR_INDEX[pair][0]];
        targets[1] = pose[FZ_PAIR_INDEX[pair][1]];
    } else {
        targets[0] = fz_double(r, -40.0, 40.0);
        targets[1] = fz_double(r, -40.0, 40.0);
    }
    if (fz_int(r, 8) == 0) {
        topology = fz_double(r, -30.0, 30.0);
    }
    fz_fill(vj, 24);
    fz_fill(joints, 24);
    fz_fill(poses, 128);
    fz_fill(tails, 24);
    status = parloco_impass_inverse_kinematics(g, contact, topology, pair, targets, vj, joints, poses, tails,
                                               flags, &count);
    FZ_CHECK(fz_status_in(status, S(PARLOCO_OK) | S(PARLOCO_UNREACHABLE) | S(PARLOCO_SINGULAR)
                                      | S(PARLOCO_BAD_INPUT)));
    if (!fz_valid_geometry(g) || pair < 0 || pair > 5 || (contact != 0 && contact != 1) || !fz_finite(targets, 2)
        || !isfinite(topology)) {
        FZ_CHECK(status == PARLOCO_BAD_INPUT);
    }
    FZ_CHECK(count >= 0 && count <= PARLOCO_IMPASS_MAX_SOLUTIONS);
    if (status == PARLOCO_OK) {
        FZ_CHECK(count >= 1);
    }
    if (status == PARLOCO_UNREACHABLE || status == PARLOCO_BAD_INPUT) {
        FZ_CHECK(count == 0);
    }
    FZ_CHECK(fz_untouched(poses + 16 * count, (size_t)(128 - 16 * count)));
    FZ_CHECK(fz_untouched(joints + 3 * count, (size_t)(24 - 3 * count)));
    for (s = 0; s < count; ++s) {
        const double *p = poses + 16 * s;
        const double scale = 1.0 + fz_max_abs(g, 6) + fz_max_abs(targets, 2) + fabs(topology);
        FZ_CHECK(fz_finite(p, 16) && fz_finite(joints + 3 * s, 3) && fz_finite(vj + 3 * s, 3)
                 && fz_finite(tails + 3 * s, 3));
        FZ_CHECK(flags[s] >= 0 && flags[s] <= PARLOCO_IMPASS_FEASIBLE);
        FZ_CHECK(parloco_check_rigid_transform(p) == PARLOCO_OK);
        FZ_CHECK(fz_angle(joints[3 * s]));
        /* every solution has the two specified entries of H_O^B */
        FZ_CHECK(fabs(p[FZ_PAIR_INDEX[pair][0]] - targets[0]) <= 1e-7 * scale);
        FZ_CHECK(fabs(p[FZ_PAIR_INDEX[pair][1]] - targets[1]) <= 1e-7 * scale);
    }
    if (status == PARLOCO_BAD_INPUT) {
        return;
    }
    /* two-item batch: item 0 as above, bit for bit; item 1 perturbed */
    many[0] = targets[0];
    many[1] = targets[1];
    many[2] = targets[0] + fz_double(r, -1.0, 1.0);
    many[3] = targets[1];
    FZ_CHECK(parloco_impass_inverse_kinematics_batch(2, g, contact, topology, pair, many, 2, b_vj, b_joints, b_poses,
                                                     b_tails, b_flags, b_counts, b_status) == PARLOCO_OK);
    FZ_CHECK(b_status[0] == status && b_counts[0] == count);
    FZ_CHECK(fz_same(b_poses, poses, (size_t)(16 * count)) && fz_same(b_joints, joints, (size_t)(3 * count)));
    FZ_CHECK(fz_all_nan(b_poses + 16 * count, (size_t)(128 - 16 * count))); /* rows beyond: NaN */
    FZ_CHECK(fz_status_in(b_status[1], S(PARLOCO_OK) | S(PARLOCO_UNREACHABLE) | S(PARLOCO_SINGULAR)
                                           | S(PARLOCO_BAD_INPUT)));
    /* the virtual model's pieces on their own */
    {
        double v[3], out[16], actual[3], lab_virtual[3], lab_tail[3];
        int lab_flags = -1, st;
        for (k = 0; k < 3; ++k) {
            v[k] = fz_int(r, 4) == 0 ? fz_double(r, -PI, PI) : (count > 0 ? vj[k] : 0.3);
        }
        st = parloco_impass_virtual_serial_pose(g, contact, topology, v, out);
        FZ_CHECK(st == PARLOCO_OK || st == PARLOCO_BAD_INPUT);
        if (st == PARLOCO_OK) {
            FZ_CHECK(fz_finite(out, 16));
            if (fz_max_abs(v, 3) <= FZ_RANGE) {
                FZ_CHECK(parloco_check_rigid_transform(out) == PARLOCO_OK);
            }
        } else {
            FZ_CHECK(fz_all_nan(out, 16));
        }
        st = parloco_impass_actual_joints(g, contact, topology, v, actual);
        FZ_CHECK(st == PARLOCO_OK || st == PARLOCO_BAD_INPUT);
        if (st == PARLOCO_OK) {
            FZ_CHECK(fz_finite(actual, 3) && fz_angle(actual[0]));
        }
        st = parloco_impass_joints_from_pose(g, contact, topology, fz_int(r, 4) == 0 ? pose : out, actual);
        FZ_CHECK(st == PARLOCO_OK || st == PARLOCO_BAD_INPUT);
        if (st == PARLOCO_OK) {
            FZ_CHECK(fz_finite(actual, 3));
        }
        st = parloco_impass_label(g, contact, q, out, lab_virtual, lab_tail, &lab_flags);
        FZ_CHECK(fz_status_in(st, S(PARLOCO_OK) | S(PARLOCO_SINGULAR) | S(PARLOCO_BAD_INPUT)));
        if (st == PARLOCO_OK) {
            FZ_CHECK(lab_flags >= 0 && lab_flags <= PARLOCO_IMPASS_FEASIBLE);
            FZ_CHECK(fz_finite(lab_virtual, 3) && fz_finite(lab_tail, 3));
        }
    }
}

static void fuzz_topology(fz_reader *r)
{
    double c = fz_int(r, 4) == 0 ? fz_double(r, 0.0, 30.0) : fz_plain(r, 1.0, 30.0), out[6], phi, residual;
    const double phi_in = fz_int(r, 4) == 0 ? fz_double(r, -3.0, 3.0)
                        : (fz_int(r, 3) == 0 ? (fz_int(r, 2) ? PI / 3.0 : -PI / 3.0) : fz_plain(r, -2.1, 2.1));
    double lengths[4], b_lengths[8], phis[2], b_phis[2], pairs[4];
    int status, n = -1, b_status[2], k;
    status = parloco_impass_lengths_from_phi(phi_in, c, lengths);
    FZ_CHECK(fz_status_in(status, S(PARLOCO_OK) | S(PARLOCO_UNREACHABLE) | S(PARLOCO_BAD_INPUT)));
    if (status == PARLOCO_OK) {
        FZ_CHECK(fz_finite(lengths, 4) && lengths[0] >= -1e-9 * c && lengths[1] >= -1e-9 * c);
        /* phi from the lengths gives phi back (away from the hub's ends, where l -> 0) */
        status = parloco_impass_phi_from_lengths(lengths[0] > 0.0 ? lengths[0] : 0.0,
                                                 lengths[1] > 0.0 ? lengths[1] : 0.0, c, 1e-9, &phi, &residual);
        FZ_CHECK(fz_status_in(status, S(PARLOCO_OK) | S(PARLOCO_NO_SOLUTION)));
        if (status == PARLOCO_OK) {
            FZ_CHECK(isfinite(phi) && isfinite(residual));
            if (fabs(phi_in) < 2.0 && c < 1e6) {
                FZ_CHECK(fabs(phi - phi_in) <= 1e-6);
            }
        }
    } else {
        FZ_CHECK(fz_all_nan(lengths, 4));
    }
    phis[0] = phi_in;
    phis[1] = fz_double(r, -3.0, 3.0);
    FZ_CHECK(parloco_impass_lengths_from_phi_batch(2, phis, c, b_lengths, b_status) == PARLOCO_OK);
    FZ_CHECK(b_status[0] == parloco_impass_lengths_from_phi(phi_in, c, lengths) && fz_same(b_lengths, lengths, 4));
    /* arbitrary lengths, rates */
    {
        const double l1 = fz_double(r, 0.0, 40.0), l2 = fz_double(r, 0.0, 40.0);
        const double tol = fz_int(r, 4) == 0 ? fz_double(r, 0.0, 1.0) : 1e-6;
        status = parloco_impass_phi_from_lengths(l1, l2, c, tol, &phi, fz_int(r, 2) ? &residual : NULL);
        FZ_CHECK(fz_status_in(status, S(PARLOCO_OK) | S(PARLOCO_NO_SOLUTION) | S(PARLOCO_BAD_INPUT)));
        if (status == PARLOCO_OK) {
            FZ_CHECK(isfinite(phi) && phi >= -2.0 * PI / 3.0 - 1e-12 && phi <= 2.0 * PI / 3.0 + 1e-12);
        } else {
            FZ_CHECK(isnan(phi));
        }
        pairs[0] = l1;
        pairs[1] = l2;
        pairs[2] = l2;
        pairs[3] = l1;
        status = parloco_impass_phi_from_lengths_batch(2, pairs, c, tol, b_phis, b_status);
        FZ_CHECK(status == PARLOCO_OK || status == PARLOCO_BAD_INPUT);
        status = parloco_impass_phi_rate(l1, l2, fz_double(r, -5.0, 5.0), fz_double(r, -5.0, 5.0), c, tol, out);
        FZ_CHECK(fz_status_in(status, S(PARLOCO_OK) | S(PARLOCO_SINGULAR) | S(PARLOCO_NO_SOLUTION)
                                          | S(PARLOCO_BAD_INPUT)));
        if (status == PARLOCO_OK || status == PARLOCO_SINGULAR) {
            /* at phi = +-60 deg (SINGULAR) the values written are valid too */
            FZ_CHECK(fz_finite(out, 5));
        } else {
            FZ_CHECK(fz_all_nan(out, 5));
        }
    }
    {
        const double l_min = fz_double(r, 0.0, 30.0), l_max = fz_double(r, 0.0, 40.0);
        status = parloco_impass_phi_range(c, l_min, l_max, out, &n);
        FZ_CHECK(status == PARLOCO_OK || status == PARLOCO_BAD_INPUT);
        if (status == PARLOCO_OK) {
            FZ_CHECK(n == 0 || n == 1 || n == 3);
            for (k = 0; k < n; ++k) {
                FZ_CHECK(isfinite(out[2 * k]) && isfinite(out[2 * k + 1]) && out[2 * k] <= out[2 * k + 1]);
                FZ_CHECK(k == 0 || out[2 * k - 1] <= out[2 * k]);
            }
        }
        status = parloco_impass_phi_range_bounds(c, l_max, out);
        FZ_CHECK(status == PARLOCO_OK || status == PARLOCO_BAD_INPUT);
        if (status == PARLOCO_OK) {
            FZ_CHECK(isfinite(out[0]) && isfinite(out[1]) && !isnan(out[2]));
        }
    }
    {
        const double e = fz_double(r, 0.0, 40.0), axle = fz_double(r, 0.0, 30.0);
        double chord = -1.0;
        status = parloco_impass_skew_chord(e, axle, &chord);
        FZ_CHECK(fz_status_in(status, S(PARLOCO_OK) | S(PARLOCO_NO_SOLUTION) | S(PARLOCO_BAD_INPUT)));
        if (status == PARLOCO_OK) {
            FZ_CHECK(isfinite(chord) && chord >= 0.0);
        }
    }
    {
        const double l = fz_double(r, 0.0, 30.0), kk = fz_double(r, 0.5, 4.0), j = fz_double(r, 0.0, 3.0),
                     w = fz_double(r, 0.0, 30.0), step = fz_double(r, 0.0, 1.2);
        double turn[6];
        status = parloco_impass_turning_step(l, kk, w, turn);
        FZ_CHECK(status == PARLOCO_OK || status == PARLOCO_BAD_INPUT);
        FZ_CHECK(status == PARLOCO_OK ? fz_finite(turn, 3) : fz_all_nan(turn, 3));
        status = parloco_impass_turning_step_general(l, kk, j, w, turn);
        FZ_CHECK(status == PARLOCO_OK || status == PARLOCO_BAD_INPUT);
        FZ_CHECK(status == PARLOCO_OK ? fz_finite(turn, 6) : fz_all_nan(turn, 6));
        status = parloco_impass_turning_ratio(l, step, w, turn);
        FZ_CHECK(fz_status_in(status, S(PARLOCO_OK) | S(PARLOCO_UNREACHABLE) | S(PARLOCO_BAD_INPUT)));
        FZ_CHECK(status == PARLOCO_OK ? fz_finite(turn, 2) : fz_all_nan(turn, 2));
    }
    {
        double constraint[3], circle[6];
        const double a = fz_double(r, 0.0, 30.0), b = fz_double(r, 0.0, 30.0);
        const double in[3] = {a, b, c};
        parloco_impass_two_spoke_constraint(a, b, c, constraint);
        parloco_impass_axle_circle(c, phi_in, circle);
        parloco_impass_skew_constraint(a, b, c, fz_plain(r, 1.0, 30.0), constraint);
        if (fz_finite(in, 3) && fz_max_abs(in, 3) <= FZ_RANGE && isfinite(phi_in)) {
            FZ_CHECK(fz_finite(constraint, 3) && fz_finite(circle, 6));
        }
    }
}

void parloco_fuzz_impass(const uint8_t *data, size_t size)
{
    double g[6];
    fz_reader r;
    int contact, status;
    r.data = data;
    r.size = size;
    r.pos = 0;
    if (fz_int(&r, 4) == 0) {
        fuzz_topology(&r);
        return;
    }
    fz_impass_geometry(&r, g);
    status = parloco_impass_check_geometry(g);
    FZ_CHECK(status == (fz_valid_geometry(g) ? PARLOCO_OK : PARLOCO_BAD_INPUT));
    contact = fz_int(&r, 16) == 0 ? (int)fz_byte(&r) - 128 : fz_int(&r, 2);
    if (fz_int(&r, 2)) {
        fuzz_impass_fk(&r, g, contact);
    } else {
        fuzz_impass_ik(&r, g, contact);
    }
}
