/* Single-call entry points for the Python layer: see _python_calls.h. Each one forwards to a
 * kernel of generated/ with the same checks and results; only the argument packing differs.
 * No allocation, no state, no I/O (as generated/). */
#include "parloco_impass.h"
#include "parloco_leg.h"
#include "parloco_stance.h"

#include "_python_calls.h"

/* parloco_leg_rprr_ik. leg_model: the leg's PoE model (21), its R⊥R∥R constants (23) and
 * its limits (6), contiguous; (x, y, z): the foot. doubles: joints (4 x 3), then residuals
 * (4); ints: branch status (4), then within limits (4). */
int parloco_py_leg_rprr_ik(const double *leg_model, double x, double y, double z, double *doubles,
                           int *ints)
{
    const double foot[3] = {x, y, z};
    if (leg_model == NULL || doubles == NULL || ints == NULL) {
        return PARLOCO_BAD_INPUT;
    }
    return parloco_leg_rprr_ik(leg_model, leg_model + 21, leg_model + 44, foot, doubles,
                               doubles + 3 * PARLOCO_LEG_BRANCHES, ints,
                               ints + PARLOCO_LEG_BRANCHES);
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

/* parloco_stance_forward_displacement on the rows leg_i, leg_j, leg_k of joints (one row of
 * three angles per leg), the unsensed readings passed as 0 (the solve ignores them). With
 * M = PARLOCO_STANCE_MAX_FK_SOLUTIONS, doubles: poses (16 M), solution joints (9 M), feet
 * (9 M), residuals (M), closest; ints: stable (M), pose index (M), then n_solutions,
 * n_total, n_poses, consistent. */
int parloco_py_stance_forward_displacement(const double *poe, const double *joints, int leg_i,
                                           int leg_j, int leg_k, const int *sensed,
                                           const double *foot_distances,
                                           const double *world_feet, double tolerance,
                                           double *doubles, int *ints)
{
    const int m = PARLOCO_STANCE_MAX_FK_SOLUTIONS;
    const int legs[3] = {leg_i, leg_j, leg_k};
    double readings[9];
    int row, joint;
    if (joints == NULL || sensed == NULL || doubles == NULL || ints == NULL || leg_i < 0
        || leg_j < 0 || leg_k < 0) {
        return PARLOCO_BAD_INPUT;
    }
    for (row = 0; row < 3; ++row) {
        for (joint = 0; joint < 3; ++joint) {
            readings[3 * row + joint] =
                sensed[3 * row + joint] ? joints[3 * legs[row] + joint] : 0.0;
        }
    }
    return parloco_stance_forward_displacement(
        poe, readings, sensed, foot_distances, world_feet, tolerance, doubles, doubles + 16 * m,
        doubles + 25 * m, doubles + 34 * m, ints, ints + 2 * m, ints + 2 * m + 1, doubles + 35 * m,
        ints + m, ints + 2 * m + 2, ints + 2 * m + 3);
}
