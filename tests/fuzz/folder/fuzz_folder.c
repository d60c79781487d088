/* Fuzz checks of a robot's own C folder (derive/robot_folder.py: parloco_NAME.h, _stance.h,
 * _tracker.h), with the contract of tests/fuzz/fuzz_strider.c: a documented status, NaN outputs
 * on failure, finite and verified outputs on success, batches bit-identical to single calls.
 *
 * Built by tests/test_robot_folder.py against each folder it renders, with
 *   -DROBOT=name -DROBOT_UPPER=NAME -DROBOT_HEADER='"parloco_name.h"'
 *   -DROBOT_STANCE_HEADER='"parloco_name_stance.h"' -DROBOT_TRACKER_HEADER='"parloco_name_tracker.h"'
 * under ASan/UBSan. `fuzz_folder N [SEED]` runs N pseudo-random inputs (splitmix64: a run is
 * reproducible), `fuzz_folder FILE...` replays saved inputs; LLVMFuzzerTestOneInput is the
 * libFuzzer entry point. Verified on success: an IK branch reaches its target to its stated
 * residual, a foot built from joints is reached by some branch, inverse displacement puts the
 * feet where asked, statics round-trip, every forward-displacement solution is a rigid pose
 * whose legs' feet (leg FK at its joints) lie where the solution says. */
#include <stddef.h>
#include <stdint.h>

#include "fuzz_input.h"

#include ROBOT_HEADER
#include ROBOT_STANCE_HEADER
#include ROBOT_TRACKER_HEADER

#define CAT2(a, b) a##b
#define CAT(a, b) CAT2(a, b)
#define CALL(suffix) CAT(CAT(parloco_, ROBOT), suffix)
#define TYPE(suffix) CAT(CAT(parloco_, ROBOT), suffix)
#define LEGS CAT(CAT(PARLOCO_, ROBOT_UPPER), _LEGS)
#define PI 3.14159265358979323846
#define S(x) (1u << (x))

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static int fz_status_in(int status, unsigned allowed)
{
    return status >= 0 && status < 16 && ((allowed >> status) & 1u);
}

/* Joint angles: mostly realistic, sometimes adversarial. */
static void fz_joints(fz_reader *r, double *q, int n)
{
    int k;
    for (k = 0; k < n; ++k) {
        q[k] = fz_int(r, 16) == 0 ? fz_double(r, -10.0, 10.0) : fz_plain(r, -PI, PI);
    }
}

/* A rigid transform from a quaternion and a translation, or (rarely) garbage. */
static void fz_pose(fz_reader *r, double pose[16])
{
    double q[4], n = 0.0;
    int k;
    for (k = 0; k < 4; ++k) {
        q[k] = fz_plain(r, -1.0, 1.0);
        n += q[k] * q[k];
    }
    if (!(n > 1e-6)) {
        q[0] = 1.0;
        n = 1.0;
    }
    pose[0] = (q[0] * q[0] + q[1] * q[1] - q[2] * q[2] - q[3] * q[3]) / n;
    pose[1] = 2.0 * (q[1] * q[2] - q[0] * q[3]) / n;
    pose[2] = 2.0 * (q[1] * q[3] + q[0] * q[2]) / n;
    pose[4] = 2.0 * (q[1] * q[2] + q[0] * q[3]) / n;
    pose[5] = (q[0] * q[0] - q[1] * q[1] + q[2] * q[2] - q[3] * q[3]) / n;
    pose[6] = 2.0 * (q[2] * q[3] - q[0] * q[1]) / n;
    pose[8] = 2.0 * (q[1] * q[3] - q[0] * q[2]) / n;
    pose[9] = 2.0 * (q[2] * q[3] + q[0] * q[1]) / n;
    pose[10] = (q[0] * q[0] - q[1] * q[1] - q[2] * q[2] + q[3] * q[3]) / n;
    pose[3] = fz_plain(r, -2.0, 2.0);
    pose[7] = fz_plain(r, -2.0, 2.0);
    pose[11] = fz_plain(r, -2.0, 2.0);
    pose[12] = pose[13] = pose[14] = 0.0;
    pose[15] = 1.0;
    if (fz_int(r, 16) == 0) {
        pose[fz_int(r, 16)] = fz_double(r, -2.0, 2.0);
    }
}

static double fz_distance3(const double a[3], const double b[3])
{
    return sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) + (a[2] - b[2]) * (a[2] - b[2]));
}

/* x = T b for a rigid transform T (row-major 4x4). */
static void fz_apply(const double pose[16], const double b[3], double x[3])
{
    int k;
    for (k = 0; k < 3; ++k) {
        x[k] = pose[4 * k] * b[0] + pose[4 * k + 1] * b[1] + pose[4 * k + 2] * b[2] + pose[4 * k + 3];
    }
}

static void fuzz_legs(fz_reader *r)
{
    const int leg = fz_int(r, 8) == 0 ? fz_int(r, LEGS + 4) - 2 : fz_int(r, LEGS);
    const int from_joints = fz_int(r, 2);
    double q[3], foot[3], jacobian[9], target[3], joints[12], residual[4], b_joints[12], b_residual[4];
    int status, jstatus, branch_status[4], within[4], b_branch[4], b_within[4], b_status, slot, reached = 0;
    int from_foot; /* the target is the foot of joint angles: some branch must reach it */
    fz_joints(r, q, 3);
    fz_fill(foot, 3);
    status = CALL(_leg_fk)(leg, FZ_MAYBE_NULL(r, q), foot);
    jstatus = CALL(_foot_jacobian)(leg, q, jacobian);
    FZ_CHECK(fz_status_in(status, S(PARLOCO_OK) | S(PARLOCO_BAD_INPUT)));
    if (status == PARLOCO_OK) {
        FZ_CHECK(fz_finite(foot, 3));
        FZ_CHECK(jstatus == PARLOCO_OK && fz_finite(jacobian, 9));
    } else {
        FZ_CHECK(fz_all_nan(foot, 3));
    }
    from_foot = from_joints && status == PARLOCO_OK;
    if (from_foot) {
        target[0] = foot[0];
        target[1] = foot[1];
        target[2] = foot[2];
    } else {
        int k;
        for (k = 0; k < 3; ++k) {
            target[k] = fz_int(r, 16) == 0 ? fz_double(r, -3.0, 3.0) : fz_plain(r, -1.0, 1.0);
        }
    }
    status = CALL(_leg_ik)(leg, target, joints, residual, branch_status, within);
    FZ_CHECK(fz_status_in(status, S(PARLOCO_OK) | S(PARLOCO_UNREACHABLE) | S(PARLOCO_BAD_INPUT)
                                      | S(PARLOCO_SINGULAR) | S(PARLOCO_NO_CONVERGENCE)));
    for (slot = 0; slot < 4; ++slot) {
        const double *branch = joints + 3 * slot;
        if (status == PARLOCO_BAD_INPUT || branch_status[slot] == PARLOCO_UNREACHABLE) {
            FZ_CHECK(status == PARLOCO_BAD_INPUT || branch_status[slot] == PARLOCO_UNREACHABLE);
            FZ_CHECK(fz_all_nan(branch, 3) && isnan(residual[slot]) && within[slot] == 0);
            continue;
        }
        FZ_CHECK(status == PARLOCO_OK);
        FZ_CHECK(fz_status_in(branch_status[slot], S(PARLOCO_OK) | S(PARLOCO_SINGULAR)));
        FZ_CHECK(fz_finite(branch, 3) && residual[slot] >= 0.0 && (within[slot] == 0 || within[slot] == 1));
        {
            double reached_foot[3];
            FZ_CHECK(CALL(_leg_fk)(leg, branch, reached_foot) == PARLOCO_OK);
            /* the stated residual is the branch's, to rounding of the target's size */
            FZ_CHECK(fabs(fz_distance3(reached_foot, target) - residual[slot]) <= 1e-12 * (1.0 + fz_max_abs(target, 3)));
            /* a branch on a singularity (a fully bent or straight knee...) is accurate to
               about sqrt(eps) of the leg's size: its Newton step has no unique direction */
            reached |= residual[slot] <= (branch_status[slot] == PARLOCO_SINGULAR ? 1e-7 : 1e-9)
                                         * (1.0 + fz_max_abs(target, 3));
        }
    }
    if (from_foot) {
        FZ_CHECK(status == PARLOCO_OK && reached);  /* a foot of the leg is reachable */
    }
    CALL(_leg_ik_batch)(leg, 1, target, b_joints, b_residual, b_branch, b_within, &b_status);
    FZ_CHECK(b_status == status && fz_same(b_joints, joints, 12) && fz_same(b_residual, residual, 4));
    FZ_CHECK(memcmp(b_branch, branch_status, sizeof b_branch) == 0 && memcmp(b_within, within, sizeof b_within) == 0);
    { /* a batch of up to 9 targets (the lane blocks' every position, a partial last block): this
         one at a fuzzed position, the others fuzzed (NaN, inf, huge, plain); each item as its
         single call, bit for bit */
        double m_feet[27], m_joints[108], m_residual[36];
        int m_branch[36], m_within[36], m_status[9], item, k;
        const int m = 1 + fz_int(r, 9), at = fz_int(r, m);
        for (item = 0; item < m; ++item) {
            for (k = 0; k < 3; ++k) {
                m_feet[3 * item + k] = item == at ? target[k]
                                     : fz_int(r, 8) == 0 ? fz_double(r, -3.0, 3.0) : fz_plain(r, -1.0, 1.0);
            }
        }
        CALL(_leg_ik_batch)(leg, (size_t)m, m_feet, m_joints, m_residual, m_branch, m_within, m_status);
        for (item = 0; item < m; ++item) {
            b_status = CALL(_leg_ik)(leg, m_feet + 3 * item, b_joints, b_residual, b_branch, b_within);
            FZ_CHECK(m_status[item] == b_status && fz_same(m_joints + 12 * item, b_joints, 12)
                     && fz_same(m_residual + 4 * item, b_residual, 4));
            FZ_CHECK(memcmp(m_branch + 4 * item, b_branch, sizeof b_branch) == 0
                     && memcmp(m_within + 4 * item, b_within, sizeof b_within) == 0);
        }
    }
}

static void fuzz_body(fz_reader *r)
{
    double pose[16], q[3 * LEGS], feet[3 * LEGS], again[3 * LEGS], torques[3 * LEGS], forces[3 * LEGS];
    double back[3 * LEGS];
    int branch[LEGS], leg_status[LEGS], status, leg, k;
    fz_pose(r, pose);
    fz_joints(r, q, 3 * LEGS);
    status = CALL(_feet_from_joints)(pose, q, feet);
    FZ_CHECK(fz_status_in(status, S(PARLOCO_OK) | S(PARLOCO_BAD_INPUT)));
    if (status != PARLOCO_OK) {
        FZ_CHECK(fz_all_nan(feet, 3 * LEGS));
        return;
    }
    FZ_CHECK(fz_finite(feet, 3 * LEGS));
    for (leg = 0; leg < LEGS; ++leg) {
        double b[3], w[3];
        FZ_CHECK(CALL(_leg_fk)(leg, q + 3 * leg, b) == PARLOCO_OK);
        fz_apply(pose, b, w);
        FZ_CHECK(fz_distance3(w, feet + 3 * leg) <= 1e-12 * (1.0 + fz_max_abs(feet, 3 * LEGS)));
        branch[leg] = fz_int(r, 32) == 0 ? fz_int(r, 8) - 2 : fz_int(r, 4);
    }
    /* inverse displacement: each leg on its chosen branch puts its foot where asked */
    status = CALL(_inverse_displacement)(pose, feet, branch, again, leg_status);
    FZ_CHECK(fz_status_in(status, S(PARLOCO_OK) | S(PARLOCO_UNREACHABLE) | S(PARLOCO_BAD_INPUT)
                                      | S(PARLOCO_SINGULAR) | S(PARLOCO_NO_CONVERGENCE)));
    for (leg = 0; leg < LEGS; ++leg) {
        if (status == PARLOCO_BAD_INPUT || leg_status[leg] == PARLOCO_UNREACHABLE
            || leg_status[leg] == PARLOCO_BAD_INPUT) {
            FZ_CHECK(fz_all_nan(again + 3 * leg, 3));
            continue;
        }
        {
            double b[3], w[3];
            FZ_CHECK(CALL(_leg_fk)(leg, again + 3 * leg, b) == PARLOCO_OK);
            fz_apply(pose, b, w);
            FZ_CHECK(fz_distance3(w, feet + 3 * leg) <= (leg_status[leg] == PARLOCO_SINGULAR ? 1e-7 : 1e-9)
                                                          * (1.0 + fz_max_abs(feet, 3 * LEGS)));
        }
    }
    /* statics: foot forces back from the torques they make, where no leg is singular */
    for (k = 0; k < 3 * LEGS; ++k) {
        forces[k] = fz_int(r, 16) == 0 ? fz_double(r, -100.0, 100.0) : fz_plain(r, -100.0, 100.0);
    }
    status = CALL(_joint_torques)(q, forces, torques);
    FZ_CHECK(fz_status_in(status, S(PARLOCO_OK) | S(PARLOCO_BAD_INPUT)));
    if (status != PARLOCO_OK) {
        FZ_CHECK(fz_all_nan(torques, 3 * LEGS));
        return;
    }
    FZ_CHECK(fz_finite(torques, 3 * LEGS));
    status = CALL(_foot_forces)(q, torques, back);
    FZ_CHECK(fz_status_in(status, S(PARLOCO_OK) | S(PARLOCO_SINGULAR) | S(PARLOCO_BAD_INPUT)));
    if (status == PARLOCO_BAD_INPUT) {  /* a force overflows: nothing half-written */
        FZ_CHECK(fz_all_nan(back, 3 * LEGS));
        return;
    }
    for (leg = 0; leg < LEGS; ++leg) {
        double jacobian[9], det;
        (void)CALL(_foot_jacobian)(leg, q + 3 * leg, jacobian);
        det = jacobian[0] * (jacobian[4] * jacobian[8] - jacobian[5] * jacobian[7])
            - jacobian[1] * (jacobian[3] * jacobian[8] - jacobian[5] * jacobian[6])
            + jacobian[2] * (jacobian[3] * jacobian[7] - jacobian[4] * jacobian[6]);
        if (isnan(back[3 * leg])) {
            FZ_CHECK(status == PARLOCO_SINGULAR && fz_all_nan(back + 3 * leg, 3));
        } else if (fabs(det) > 1e-3 * fz_max_abs(jacobian, 9) * fz_max_abs(jacobian, 9) * fz_max_abs(jacobian, 9)) {
            /* well conditioned: the round trip is accurate */
            double error[3];
            for (k = 0; k < 3; ++k) {
                error[k] = back[3 * leg + k] - forces[3 * leg + k];
            }
            FZ_CHECK(fz_max_abs(error, 3) <= 1e-6 * (1.0 + fz_max_abs(forces + 3 * leg, 3)));
        }
    }
}

/* Three distinct legs, or (rarely) a bad stance. */
static void fz_stance(fz_reader *r, int stance[3])
{
    stance[0] = fz_int(r, LEGS);
    stance[1] = (stance[0] + 1 + fz_int(r, LEGS - 1)) % LEGS;
    do {
        stance[2] = fz_int(r, LEGS);
        if (r->pos >= r->size) {  /* exhausted input reads zeros: take the first free leg */
            for (stance[2] = 0; stance[2] == stance[0] || stance[2] == stance[1]; ++stance[2]) {
            }
        }
    } while (stance[2] == stance[0] || stance[2] == stance[1]);
    if (fz_int(r, 32) == 0) {
        stance[fz_int(r, 3)] = fz_int(r, LEGS + 4) - 2;
    }
}

static void fuzz_stance(fz_reader *r)
{
    static const double identity[16] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
    double pose[16], q[3 * LEGS], world[3 * LEGS], given[9], distances[3], tolerance;
    double poses[256], joints[144], feet[144], residuals[16], closest;
    double b_poses[256], b_joints[144], b_feet[144], b_residuals[16], b_closest;
    int stance[3], sensed[3 * LEGS], stable[16], pose_index[16], n, total, n_poses, consistent, status, k, s;
    int b_stable[16], b_pose_index[16], b_n, b_total, b_n_poses, b_consistent, b_status;
    const int kind = fz_int(r, 3);  /* feet given as: 0 neither, 1 distances, 2 world */
    fz_pose(r, pose);
    fz_joints(r, q, 3 * LEGS);
    fz_stance(r, stance);
    for (k = 0; k < 3 * LEGS; ++k) {
        sensed[k] = fz_int(r, 4) != 0;
    }
    if (CALL(_feet_from_joints)(pose, q, world) != PARLOCO_OK) {
        CALL(_feet_from_joints)(identity, q, world);
    }
    for (k = 0; k < 3; ++k) {
        const int leg = stance[k] >= 0 && stance[k] < LEGS ? stance[k] : 0;
        memcpy(given + 3 * k, world + 3 * leg, 3 * sizeof(double));
        if (fz_int(r, 16) == 0) {
            given[3 * k + fz_int(r, 3)] = fz_double(r, -2.0, 2.0);
        }
    }
    for (k = 0; k < 3; ++k) {
        distances[k] = fz_distance3(given + 3 * k, given + 3 * ((k + 1) % 3));
    }
    tolerance = fz_int(r, 16) == 0 ? fz_double(r, -1.0, 1.0) : 1e-6;
    fz_fill(poses, 256);
    status = CALL(_forward_displacement)(stance, q, sensed, kind == 1 ? distances : NULL, kind == 2 ? given : NULL,
                                         tolerance, poses, joints, feet, residuals, stable, &n, &total, &closest,
                                         pose_index, &n_poses, &consistent);
    FZ_CHECK(fz_status_in(status, S(PARLOCO_OK) | S(PARLOCO_NO_SOLUTION) | S(PARLOCO_SINGULAR)
                                      | S(PARLOCO_NO_CONVERGENCE) | S(PARLOCO_BAD_INPUT)));
    if (status == PARLOCO_BAD_INPUT) {
        FZ_CHECK(n == 0 && total == 0 && n_poses == 0 && consistent == 0 && closest == HUGE_VAL);
        FZ_CHECK(fz_untouched(poses, 256));
    } else {
        FZ_CHECK(n >= 0 && n <= 16 && n_poses >= 0 && n_poses <= n && (consistent == 0 || consistent == 1));
        FZ_CHECK(status != PARLOCO_OK || n >= 1);
        for (s = 0; s < n; ++s) {
            const double *p = poses + 16 * s;
            FZ_CHECK(fz_finite(p, 16) && parloco_check_rigid_transform(p) == PARLOCO_OK);
            FZ_CHECK(fz_finite(joints + 9 * s, 9) && fz_finite(feet + 9 * s, 9));
            FZ_CHECK(residuals[s] >= 0.0 && (stable[s] == 0 || stable[s] == 1));
            FZ_CHECK(pose_index[s] >= 0 && pose_index[s] < n_poses);
            for (k = 0; k < 3; ++k) {  /* each stance leg's foot is where the solution puts it */
                double b[3], w[3];
                FZ_CHECK(CALL(_leg_fk)(stance[k], joints + 9 * s + 3 * k, b) == PARLOCO_OK);
                fz_apply(p, b, w);
                FZ_CHECK(fz_distance3(w, feet + 9 * s + 3 * k) <= 1e-9 * (1.0 + fz_max_abs(feet + 9 * s, 9)));
            }
        }
    }
    b_status = CALL(_forward_displacement_batch)(1, stance, q, sensed, kind == 1 ? distances : NULL,
                                                 kind == 2 ? given : NULL, tolerance, b_poses, b_joints, b_feet,
                                                 b_residuals, b_stable, &b_n, &b_total, &b_closest, &k,
                                                 b_pose_index, &b_n_poses, &b_consistent);
    if (b_status == PARLOCO_OK) {  /* else the batch refused the whole call, writing nothing */
        FZ_CHECK(k == status && b_n == n && b_total == total && b_n_poses == n_poses && b_consistent == consistent);
        FZ_CHECK(fz_same(b_poses, poses, (size_t)(16 * n)) && fz_same(b_joints, joints, (size_t)(9 * n)));
        FZ_CHECK(fz_same(&b_closest, &closest, 1) && fz_same(b_residuals, residuals, (size_t)n));
    } else {
        FZ_CHECK(b_status == PARLOCO_BAD_INPUT && status == PARLOCO_BAD_INPUT);
    }
    /* least squares on 3..LEGS legs (the stance's legs first), and the stance Jacobians */
    {
        int legs[LEGS], count = 3 + fz_int(r, LEGS - 2), used[LEGS] = {0};
        double fit[16], leg_residuals[LEGS], targets[3 * LEGS], J_x[54], J_q[9], b_J_x[54], b_J_q[9];
        int j = 0, jac_status, b_jac;
        for (k = 0; k < 3; ++k) {
            legs[j++] = stance[k];
            if (stance[k] >= 0 && stance[k] < LEGS) {
                used[stance[k]] = 1;
            }
        }
        for (k = 0; k < LEGS && j < count; ++k) {
            if (!used[k]) {
                legs[j++] = k;
            }
        }
        count = j;
        for (k = 0; k < count; ++k) {
            const int leg = legs[k] >= 0 && legs[k] < LEGS ? legs[k] : 0;
            int c;
            for (c = 0; c < 3; ++c) {
                targets[3 * k + c] = world[3 * leg + c] + (fz_int(r, 4) == 0 ? fz_plain(r, -1e-3, 1e-3) : 0.0);
            }
        }
        status = CALL(_least_squares_pose)((size_t)count, legs, q, targets, fit, leg_residuals);
        FZ_CHECK(fz_status_in(status, S(PARLOCO_OK) | S(PARLOCO_SINGULAR) | S(PARLOCO_NO_CONVERGENCE)
                                          | S(PARLOCO_BAD_INPUT)));
        if (status == PARLOCO_OK) {
            FZ_CHECK(parloco_check_rigid_transform(fit) == PARLOCO_OK && fz_finite(leg_residuals, (size_t)count));
        } else {
            FZ_CHECK(fz_all_nan(fit, 16) && fz_all_nan(leg_residuals, (size_t)count));
        }
        jac_status = CALL(_jacobians)(stance, q, J_x, J_q);
        FZ_CHECK(fz_status_in(jac_status, S(PARLOCO_OK) | S(PARLOCO_SINGULAR) | S(PARLOCO_BAD_INPUT)));
        if (jac_status == PARLOCO_OK) {
            FZ_CHECK(fz_finite(J_x, 54) && fz_finite(J_q, 9));
        } else if (jac_status == PARLOCO_BAD_INPUT) {
            FZ_CHECK(fz_all_nan(J_x, 54) && fz_all_nan(J_q, 9));
        }
        if (CALL(_jacobians_batch)(1, stance, q, 0, b_J_x, b_J_q, &b_jac) == PARLOCO_OK) {
            FZ_CHECK(b_jac == jac_status && fz_same(b_J_x, J_x, 54) && fz_same(b_J_q, J_q, 9));
        }
    }
}

static void fuzz_tracker(fz_reader *r)
{
    TYPE(_tracker_state) state;
    TYPE(_tracker_estimate) estimate;
    double pose[16], truth[3 * LEGS], feet[3 * LEGS], readings[3 * LEGS];
    int stance[LEGS], ok[3 * LEGS], t, k, status;
    const int steps = 1 + fz_int(r, 6);
    fz_pose(r, pose);
    fz_joints(r, truth, 3 * LEGS);
    for (k = 0; k < LEGS; ++k) {
        stance[k] = k < 3 || fz_int(r, 2);
    }
    if (CALL(_feet_from_joints)(pose, truth, feet) != PARLOCO_OK) {
        return;
    }
    if (CALL(_tracker_init)(&state, NULL, fz_int(r, 2) ? pose : NULL, NULL) != PARLOCO_OK) {
        FZ_CHECK(0);  /* defaults and a rigid pose (or none) are always accepted */
        return;
    }
    for (t = 0; t < steps; ++t) {
        for (k = 0; k < 3 * LEGS; ++k) {
            readings[k] = truth[k] + (fz_int(r, 8) == 0 ? fz_double(r, -0.1, 0.1) : 0.0);
            ok[k] = fz_int(r, 10) != 0;
        }
        status = CALL(_tracker_step)(&state, readings, ok, fz_int(r, 8) == 0 ? NULL : stance,
                                     t == 0 || fz_int(r, 4) == 0 ? feet : NULL, &estimate);
        FZ_CHECK(status == estimate.status);
        FZ_CHECK(fz_status_in(status, S(PARLOCO_OK) | S(PARLOCO_NO_SOLUTION) | S(PARLOCO_SINGULAR)
                                          | S(PARLOCO_NO_CONVERGENCE) | S(PARLOCO_BAD_INPUT)));
        if (status == PARLOCO_OK || status == PARLOCO_SINGULAR) {
            FZ_CHECK(parloco_check_rigid_transform(estimate.pose) == PARLOCO_OK);
            FZ_CHECK(fz_finite(estimate.joints, 3 * LEGS));
        }
    }
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    fz_reader reader = {data, size, 0};
    switch (fz_int(&reader, 4)) {
    case 0: fuzz_legs(&reader); break;
    case 1: fuzz_body(&reader); break;
    case 2: fuzz_stance(&reader); break;
    default: fuzz_tracker(&reader); break;
    }
    return 0;
}

#define FZ_STANDALONE_NAME "fuzz_folder"
#define FZ_STANDALONE_BUFFER (1 << 12)
#define FZ_STANDALONE_MAX_SIZE 400u
#include "fuzz_standalone.h"
