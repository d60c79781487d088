/* Single-call entry points for the Python layer: see _python_calls.h. Each one forwards to a
 * kernel of generated/ with the same checks and results; only the argument packing differs.
 * No allocation, no state, no I/O (as generated/). */
#include "parloco_impass.h"
#include "parloco_leg.h"
#include "parloco_stance.h"

#include "_python_calls.h"

/* parloco_leg_rprr_ik. leg_model: the leg's PoE model (21), its R⊥R∥R constants (23) and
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
    status = parloco_leg_rprr_ik(leg_model, leg_model + 21, leg_model + 44, foot, out,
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
