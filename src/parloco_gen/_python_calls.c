/* Single-call entry points for the Python layer: see _python_calls.h. Each one forwards to a
 * kernel of generated/ with the same checks and results; only the argument packing differs.
 * No allocation, no state, no I/O (as generated/). */
#include <math.h>
#include <string.h>

#include "parloco_impass.h"
#include "parloco_leg.h"
#include "parloco_stance.h"
#include "parloco_stance_fit.h"
#include "parloco_stance_jacobian.h"

#include "_python_calls.h"

/* parloco_leg_rprr_ik. leg_model: the leg's PoE model (21), its R⊥R∥R constants (25) and
 * its limits (6), contiguous; (x, y, z): the foot. out: joints (4 x 3), residuals (4), then
 * each slot's status and within-limits flag (4 each) as doubles (exact small integers), so that
 * Python reads the whole result with one conversion. */
int parloco_py_leg_rprr_ik(const double *leg_model, double x, double y, double z, double *out)
{
    const double foot[3] = {x, y, z};
    int flags[2 * PARLOCO_LEG_BRANCHES] = {0};
    int status, k;
    if (leg_model == NULL || out == NULL) {
        return PARLOCO_BAD_INPUT;
    }
    status = parloco_leg_rprr_ik(leg_model, leg_model + PARLOCO_LEG_POE_SIZE,
                                 leg_model + PARLOCO_LEG_POE_SIZE + PARLOCO_LEG_RPRR_MODEL_SIZE, foot, out,
                                 out + 3 * PARLOCO_LEG_BRANCHES, flags,
                                 flags + PARLOCO_LEG_BRANCHES);
    for (k = 0; k < 2 * PARLOCO_LEG_BRANCHES; ++k) {
        out[4 * PARLOCO_LEG_BRANCHES + k] = (double)flags[k];
    }
    return status;
}

/* parloco_impass_inverse_kinematics with targets (first, second). With N =
 * PARLOCO_IMPASS_MAX_SOLUTIONS, doubles: joints, virtual joints, tail contacts (3 N each),
 * then poses (16 N); ints: flags (N), then the count. */
int parloco_py_impass_inverse_kinematics(const double *geometry, int contact, double topology,
                                         int pair, double first, double second, double *doubles,
                                         int *ints)
{
    const int n = PARLOCO_IMPASS_MAX_SOLUTIONS;
    const double targets[2] = {first, second};
    if (doubles == NULL || ints == NULL) {
        return PARLOCO_BAD_INPUT;
    }
    return parloco_impass_inverse_kinematics(geometry, contact, topology, pair, targets,
                                             doubles + 3 * n, doubles, doubles + 9 * n,
                                             doubles + 6 * n, ints, ints + n);
}

/* parloco_stance_forward_displacement on the rows leg_i, leg_j, leg_k (distinct, each below
 * n_legs) of joints (n_legs rows of three angles), the unsensed readings passed as 0 (the solve
 * ignores them); PARLOCO_BAD_INPUT, nothing written, for a leg out of range or repeated. With
 * M = PARLOCO_STANCE_MAX_FK_SOLUTIONS, out: poses (16 M), solution joints (9 M), feet (9 M),
 * residuals (M), closest, then as doubles (exact small integers) stable (M), pose index (M),
 * n_solutions, n_total, n_poses, consistent: the whole result in one buffer. */
int parloco_py_stance_forward_displacement(const double *poe, const double *joints, int n_legs,
                                           int leg_i, int leg_j, int leg_k, const int *sensed,
                                           const double *foot_distances,
                                           const double *world_feet, double tolerance, double *out)
{
    enum { M = PARLOCO_STANCE_MAX_FK_SOLUTIONS, FLAGS = 2 * M + 4 };
    const int legs[3] = {leg_i, leg_j, leg_k};
    double readings[9];
    int flags[FLAGS] = {0};
    int row, joint, k, status;
    if (joints == NULL || sensed == NULL || out == NULL || leg_i < 0 || leg_j < 0 || leg_k < 0
        || leg_i >= n_legs || leg_j >= n_legs || leg_k >= n_legs || leg_i == leg_j || leg_j == leg_k
        || leg_i == leg_k) {
        return PARLOCO_BAD_INPUT;
    }
    for (row = 0; row < 3; ++row) {
        for (joint = 0; joint < 3; ++joint) {
            readings[3 * row + joint] =
                sensed[3 * row + joint] ? joints[3 * legs[row] + joint] : 0.0;
        }
    }
    status = parloco_stance_forward_displacement(
        poe, readings, sensed, foot_distances, world_feet, tolerance, out, out + 16 * M,
        out + 25 * M, out + 34 * M, flags, flags + 2 * M, flags + 2 * M + 1, out + 35 * M,
        flags + M, flags + 2 * M + 2, flags + 2 * M + 3);
    for (k = 0; k < FLAGS; ++k) {
        out[35 * M + 1 + k] = (double)flags[k];
    }
    return status;
}

/* parloco_py_stance_forward_displacement with the fixed inputs in setup (legs, mask, foot
 * distances when has_foot_distances, tolerance) and the readings as raw bytes: joints, the
 * n_legs x 3 doubles of every leg (a numpy array's tobytes(): cffi passes a bytes object
 * without a copy, which costs less than a pointer to the array's buffer; copied here, so any
 * alignment), world_feet 9 doubles or NULL. out (37 M + 6 doubles): poses (16 M), solution
 * joints (9 M), feet (9 M) as parloco_py_stance_forward_displacement writes them, then its
 * tail rewritten (3 M + 6 doubles; not for PARLOCO_BAD_INPUT) as n_solutions, n_total,
 * n_poses, consistent, status, closest, the first n_solutions residuals, stable flags and
 * pose indices, and zeros to its end: a single call's scalars in one short read.
 * PARLOCO_BAD_INPUT, nothing written, for a leg out of range or repeated or a NULL setup,
 * joints or out. */
int parloco_py_stance_fk(const double *poe, const parloco_py_fk_setup *setup,
                         const unsigned char *joints, const unsigned char *world_feet, double *out)
{
    enum { M = PARLOCO_STANCE_MAX_FK_SOLUTIONS };
    double readings[9], feet[9], old_tail[3 * M + 5];
    int row, k, status;
    if (setup == NULL || joints == NULL || out == NULL || setup->legs[0] == setup->legs[1]
        || setup->legs[1] == setup->legs[2] || setup->legs[0] == setup->legs[2]) {
        return PARLOCO_BAD_INPUT;
    }
    for (row = 0; row < 3; ++row) {
        if (setup->legs[row] < 0 || setup->legs[row] >= setup->n_legs) {
            return PARLOCO_BAD_INPUT;
        }
        memcpy(readings + 3 * row, joints + 3 * sizeof(double) * (size_t)setup->legs[row],
               3 * sizeof(double));
    }
    if (world_feet != NULL) {
        memcpy(feet, world_feet, sizeof feet);
    }
    status = parloco_py_stance_forward_displacement(
        poe, readings, 3, 0, 1, 2, setup->sensed,
        setup->has_foot_distances ? setup->foot_distances : NULL, world_feet != NULL ? feet : NULL,
        setup->tolerance, out);
    if (status != PARLOCO_BAD_INPUT) {
        double *tail = out + 34 * M;
        int n = (int)tail[3 * M + 1];
        if (n < 0 || n > M) { /* never from the solver; kept in [0, M] so that no write below leaves the block */
            n = n < 0 ? 0 : M;
        }
        memcpy(old_tail, tail, sizeof old_tail);
        memcpy(tail, old_tail + 3 * M + 1, 4 * sizeof(double));
        tail[0] = (double)n;
        tail[4] = (double)status;
        tail[5] = old_tail[M];
        for (k = 0; k < n; ++k) {
            tail[6 + k] = old_tail[k];
            tail[6 + n + k] = old_tail[M + 1 + k];
            tail[6 + 2 * n + k] = old_tail[2 * M + 1 + k];
        }
        for (k = 6 + 3 * n; k < 3 * M + 6; ++k) {
            tail[k] = 0.0;
        }
    }
    return status;
}

/* R^T (p - o) of each of the n_legs feet p (3 each, world frame) under the base pose (R, o):
 * the feet in the base frame, for Robot.inverse_displacement (single and batched alike, so
 * both paths solve the same targets bit for bit). n items, pose k at poses + pose_stride k. */
void parloco_py_feet_in_base(size_t n, size_t n_legs, const double *poses, size_t pose_stride,
                             const double *feet, double *base_feet)
{
    size_t item, leg;
    int r;
    for (item = 0; item < n; ++item) {
        const double *T = poses + pose_stride * item;
        for (leg = 0; leg < n_legs; ++leg) {
            const double *p = feet + 3 * (n_legs * item + leg);
            double *out = base_feet + 3 * (n_legs * item + leg);
            const double d0 = p[0] - T[3], d1 = p[1] - T[7], d2 = p[2] - T[11];
            for (r = 0; r < 3; ++r) {
                out[r] = T[r] * d0 + T[4 + r] * d1 + T[8 + r] * d2;
            }
        }
    }
}

/* Robot.inverse_displacement of one pose with no branch named, every leg R⊥R∥R:
 * leg_models holds n_legs packed leg models (as parloco_py_leg_rprr_ik takes them, 50 doubles
 * each); each foot into the base frame (parloco_py_feet_in_base), parloco_leg_rprr_ik, then
 * the slot within limits nearest reference (n_legs x 3, NULL: zero angles) in the largest
 * wrapped angle difference |atan2(sin d, cos d)|, the first at the smallest. joints: n_legs x 3.
 * PARLOCO_BAD_INPUT for a pose that is not rigid or a NaN/inf foot or reference;
 * PARLOCO_UNREACHABLE when a leg has no usable slot, PARLOCO_SINGULAR when the slot taken is
 * singular: then joints is incomplete and the Python layer's general path raises or warns. */
int parloco_py_robot_inverse_displacement(const double *leg_models, int n_legs, const double *pose,
                                          const double *feet, const double *reference,
                                          double *joints)
{
    enum { B = PARLOCO_LEG_BRANCHES, MODEL = PARLOCO_LEG_POE_SIZE + PARLOCO_LEG_RPRR_MODEL_SIZE + 6 };
    int leg, slot, best, r;
    if (leg_models == NULL || pose == NULL || feet == NULL || joints == NULL || n_legs < 1
        || parloco_check_rigid_transform(pose) != PARLOCO_OK
        || !parloco_all_finite(feet, 3 * (size_t)n_legs)
        || (reference != NULL && !parloco_all_finite(reference, 3 * (size_t)n_legs))) {
        return PARLOCO_BAD_INPUT;
    }
    for (leg = 0; leg < n_legs; ++leg) {
        const double *model = leg_models + MODEL * leg;
        double foot[3], slots[3 * B], residual[B], distance[B];
        int status[B], within[B];
        parloco_py_feet_in_base(1, 1, pose, 0, feet + 3 * leg, foot);
        parloco_leg_rprr_ik(model, model + PARLOCO_LEG_POE_SIZE,
                            model + PARLOCO_LEG_POE_SIZE + PARLOCO_LEG_RPRR_MODEL_SIZE, foot, slots,
                            residual, status, within);
        best = -1;
        for (slot = 0; slot < B; ++slot) {
            distance[slot] = 0.0;
            for (r = 0; r < 3; ++r) {
                const double d = slots[3 * slot + r] - (reference == NULL ? 0.0 : reference[3 * leg + r]);
                const double wrapped = fabs(atan2(sin(d), cos(d)));
                distance[slot] = wrapped > distance[slot] ? wrapped : distance[slot];
            }
            if (status[slot] != PARLOCO_UNREACHABLE && within[slot]
                && (best < 0 || distance[slot] < distance[best])) {
                best = slot;
            }
        }
        if (best < 0) {
            return PARLOCO_UNREACHABLE;
        }
        if (status[best] == PARLOCO_SINGULAR) {
            return PARLOCO_SINGULAR;
        }
        for (r = 0; r < 3; ++r) {
            joints[3 * leg + r] = slots[3 * best + r];
        }
    }
    return PARLOCO_OK;
}

/* parloco_stance_jacobians on the rows leg_i, leg_j, leg_k (distinct, each below n_legs) of
 * joints (n_legs rows of three angles); PARLOCO_BAD_INPUT, nothing written, for a leg out of
 * range or repeated. */
int parloco_py_stance_jacobians(const double *model, const double *joints, int n_legs, int leg_i,
                                int leg_j, int leg_k, double *J_x, double *J_q)
{
    const int legs[3] = {leg_i, leg_j, leg_k};
    double rows[9];
    int row, joint;
    if (joints == NULL || leg_i < 0 || leg_j < 0 || leg_k < 0 || leg_i >= n_legs || leg_j >= n_legs
        || leg_k >= n_legs || leg_i == leg_j || leg_j == leg_k || leg_i == leg_k) {
        return PARLOCO_BAD_INPUT;
    }
    for (row = 0; row < 3; ++row) {
        for (joint = 0; joint < 3; ++joint) {
            rows[3 * row + joint] = joints[3 * legs[row] + joint];
        }
    }
    return parloco_stance_jacobians(model, rows, J_x, J_q);
}

/* parloco_stance_least_squares_pose on the rows legs[0..k-1] (distinct, each below n_legs; 3 <=
 * k <= PARLOCO_STANCE_MAX_LEGS) of joints (n_legs rows of three angles), poe the stance legs'
 * models in that order, world_feet k x 3. out: the pose (16), the leg residuals (k), then the
 * largest of them. PARLOCO_BAD_INPUT, nothing written, for a bad leg list. */
int parloco_py_stance_least_squares_pose(const double *poe, const double *joints, int n_legs,
                                         const int *legs, int k, const double *world_feet,
                                         double *out)
{
    double rows[3 * PARLOCO_STANCE_MAX_LEGS];
    int m, other, joint, status;
    if (poe == NULL || joints == NULL || legs == NULL || world_feet == NULL || out == NULL || k < 3
        || k > PARLOCO_STANCE_MAX_LEGS) {
        return PARLOCO_BAD_INPUT;
    }
    for (m = 0; m < k; ++m) {
        if (legs[m] < 0 || legs[m] >= n_legs) {
            return PARLOCO_BAD_INPUT;
        }
        for (other = 0; other < m; ++other) {
            if (legs[other] == legs[m]) {
                return PARLOCO_BAD_INPUT;
            }
        }
        for (joint = 0; joint < 3; ++joint) {
            rows[3 * m + joint] = joints[3 * legs[m] + joint];
        }
    }
    status = parloco_stance_least_squares_pose((size_t)k, poe, rows, world_feet, out, out + 16);
    out[16 + k] = out[16];
    for (m = 1; m < k; ++m) {
        out[16 + k] = out[16 + m] > out[16 + k] ? out[16 + m] : out[16 + k];
    }
    return status;
}

/* active (9 bytes, nonzero: active, a numpy bool mask's layout) as the int mask the stance
 * kernels take; the number of active joints. */
int parloco_py_active_mask(const unsigned char *active, int *mask)
{
    int k, count = 0;
    for (k = 0; k < 9; ++k) {
        mask[k] = active[k] != 0;
        count += mask[k];
    }
    return count;
}

/* parloco_stance_conditioning with the active mask as 9 bytes (a numpy (3, 3) bool array);
 * PARLOCO_BAD_INPUT, nothing written, for fewer than six active joints. */
int parloco_py_stance_conditioning(const double *model, const double *joints,
                                   const unsigned char *active, double tolerance, double *report)
{
    int mask[9];
    if (active == NULL || parloco_py_active_mask(active, mask) < 6) {
        return PARLOCO_BAD_INPUT;
    }
    return parloco_stance_conditioning(model, joints, mask, tolerance, report);
}

/* parloco_stance_body_twist (base-frame twist) with the active mask as 9 bytes (a numpy (3, 3)
 * bool array); out: the twist (6), then the residual. PARLOCO_BAD_INPUT, nothing written, for
 * fewer than six active joints. */
int parloco_py_stance_body_twist(const double *model, const double *joints,
                                 const unsigned char *active, const double *joint_rates,
                                 double *out)
{
    int mask[9];
    if (active == NULL || out == NULL || parloco_py_active_mask(active, mask) < 6) {
        return PARLOCO_BAD_INPUT;
    }
    return parloco_stance_body_twist(model, joints, mask, joint_rates, NULL, out, out + 6);
}

/* parloco_leg_joint_torques_batch of one item, its status returned (no status cell to make). */
int parloco_py_leg_joint_torques(const double *poe, size_t n_legs, const double *joints,
                                 const double *forces, double *torques)
{
    int status = PARLOCO_BAD_INPUT;
    parloco_leg_joint_torques_batch(1, n_legs, poe, joints, forces, torques, &status);
    return status;
}

/* parloco_leg_foot_forces_batch of one item, its status returned. */
int parloco_py_leg_foot_forces(const double *poe, size_t n_legs, const double *joints,
                               const double *torques, double *forces)
{
    int status = PARLOCO_BAD_INPUT;
    parloco_leg_foot_forces_batch(1, n_legs, poe, joints, torques, forces, &status);
    return status;
}

/* parloco_impass_inverse_kinematics with targets (first, second), every output in one buffer:
 * with N = PARLOCO_IMPASS_MAX_SOLUTIONS, out holds joints, virtual joints, tail contacts (3 N
 * each), poses (16 N), then the flags (N) as doubles (exact small integers). Returns the
 * count of solutions, or minus the status when it is PARLOCO_BAD_INPUT or PARLOCO_SINGULAR
 * (the Python layer's general path then names the problem or warns). */
int parloco_py_impass_inverse_kinematics_count(const double *geometry, int contact,
                                               double topology, int pair, double first,
                                               double second, double *out)
{
    enum { N = PARLOCO_IMPASS_MAX_SOLUTIONS };
    int ints[N + 1] = {0};
    int status, k;
    if (out == NULL) {
        return -PARLOCO_BAD_INPUT;
    }
    status = parloco_py_impass_inverse_kinematics(geometry, contact, topology, pair, first, second,
                                                  out, ints);
    for (k = 0; k < N; ++k) {
        out[25 * N + k] = (double)ints[k];
    }
    if (status == PARLOCO_BAD_INPUT || status == PARLOCO_SINGULAR) {
        return -status;
    }
    return ints[N];
}
