/* Drives a robot's own C folder (derive/robot_folder.py) from standard input, for
 * tests/test_robot_folder.py: compiled with -DROBOT_HEADER='"parloco_NAME.h"' and
 * -DROBOT=NAME. Each input line is a command; each output line the numbers it produced.
 *   fk LEG q1 q2 q3         -> status foot(3) jacobian(9)
 *   ik LEG x y z            -> status joints(12) residual(4) branch_status(4) within(4)
 *   torques q(3L) f(3L)     -> status torques(3L)
 * and, with -DROBOT_STANCE_HEADER='"parloco_NAME_stance.h"' (robots of three legs or more):
 *   fd i j k feet_kind q(3L) sensed(3L) [d(3) | world(9)]
 *                           -> status n_solutions n_total n_poses consistent closest same, then
 *                              per solution pose(16) joints(9) feet(9) residual stable pose_index
 *                              (feet_kind 0: neither, 1: foot distances, 2: world feet; same: 1
 *                              when the batched call with one item wrote the same numbers)
 *   ls k legs(k) q(3L) world(3k) -> status same pose(16) residuals(k)
 *   jac i j k q(3L)         -> status same J_x(54) J_q(9)
 * and, with -DROBOT_TRACKER_HEADER='"parloco_NAME_tracker.h"':
 *   track T stance(L) feet(3L) then T cycles of q(3L) ok(3L)
 *                           -> one line per cycle: status verdict leg joint pose(16) joints(3L)
 *                              excluded(3L) (the first cycle with the feet, then NULL feet)
 */
#include <stdio.h>
#include <string.h>

#include ROBOT_HEADER
#ifdef ROBOT_STANCE_HEADER
#include ROBOT_STANCE_HEADER
#endif
#ifdef ROBOT_TRACKER_HEADER
#include ROBOT_TRACKER_HEADER
#endif

#define CAT2(a, b) a##b
#define CAT(a, b) CAT2(a, b)
#define CALL(suffix) CAT(CAT(parloco_, ROBOT), suffix)
#define LEGS CAT(CAT(PARLOCO_, ROBOT_UPPER), _LEGS)

#ifdef ROBOT_STANCE_HEADER
static int read_doubles(double *values, int n)
{
    int k;
    for (k = 0; k < n; ++k) {
        if (scanf("%lf", &values[k]) != 1) return 0;
    }
    return 1;
}

static void print_doubles(const double *values, int n)
{
    int k;
    for (k = 0; k < n; ++k) printf(" %.17g", values[k]);
}

static int forward_displacement(void)
{
    int stance[3], kind, sensed[3 * LEGS], stable[16], pose_index[16], counts[4], k, s, status, batch_status;
    int stable_b[16], pose_index_b[16], counts_b[4], same;
    double q[3 * LEGS], given[9], poses[256], joints[144], feet[144], residuals[16], closest;
    double poses_b[256], joints_b[144], feet_b[144], residuals_b[16], closest_b;
    const double *distances = NULL, *world = NULL;
    if (scanf("%d %d %d %d", &stance[0], &stance[1], &stance[2], &kind) != 4) return 0;
    if (!read_doubles(q, 3 * LEGS)) return 0;
    for (k = 0; k < 3 * LEGS; ++k) if (scanf("%d", &sensed[k]) != 1) return 0;
    if (kind == 1 && read_doubles(given, 3)) distances = given;
    if (kind == 2 && read_doubles(given, 9)) world = given;
    status = CALL(_forward_displacement)(stance, q, sensed, distances, world, 1e-6, poses, joints, feet, residuals,
                                         stable, &counts[0], &counts[1], &closest, pose_index, &counts[2],
                                         &counts[3]);
    same = CALL(_forward_displacement_batch)(1, stance, q, sensed, distances, world, 1e-6, poses_b, joints_b,
                                             feet_b, residuals_b, stable_b, &counts_b[0], &counts_b[1], &closest_b,
                                             &batch_status, pose_index_b, &counts_b[2], &counts_b[3]) == PARLOCO_OK
        ? batch_status == status && memcmp(counts, counts_b, sizeof counts) == 0
        : status == PARLOCO_BAD_INPUT;
    for (s = 0; same && status != PARLOCO_BAD_INPUT && s < counts[0]; ++s) {
        same = memcmp(poses + 16 * s, poses_b + 16 * s, 16 * sizeof(double)) == 0
            && memcmp(joints + 9 * s, joints_b + 9 * s, 9 * sizeof(double)) == 0
            && memcmp(feet + 9 * s, feet_b + 9 * s, 9 * sizeof(double)) == 0 && stable[s] == stable_b[s]
            && pose_index[s] == pose_index_b[s];
    }
    printf("%d %d %d %d %d %.17g %d", status, counts[0], counts[1], counts[2], counts[3], closest, same);
    for (s = 0; s < counts[0]; ++s) {
        print_doubles(poses + 16 * s, 16);
        print_doubles(joints + 9 * s, 9);
        print_doubles(feet + 9 * s, 9);
        printf(" %.17g %d %d", residuals[s], stable[s], pose_index[s]);
    }
    printf("\n");
    return 1;
}

static int least_squares(void)
{
    int n, legs[LEGS], k, status, batch_status;
    double q[3 * LEGS], world[3 * LEGS], pose[16], residuals[LEGS], pose_b[16], residuals_b[LEGS];
    if (scanf("%d", &n) != 1 || n < 1 || n > LEGS) return 0;
    for (k = 0; k < n; ++k) if (scanf("%d", &legs[k]) != 1) return 0;
    if (!read_doubles(q, 3 * LEGS) || !read_doubles(world, 3 * n)) return 0;
    status = CALL(_least_squares_pose)((size_t)n, legs, q, world, pose, residuals);
    CALL(_least_squares_pose_batch)(1, (size_t)n, legs, q, world, pose_b, residuals_b, &batch_status);
    printf("%d %d", status, batch_status == status && memcmp(pose, pose_b, sizeof pose) == 0
                                && memcmp(residuals, residuals_b, (size_t)n * sizeof(double)) == 0);
    print_doubles(pose, 16);
    print_doubles(residuals, n);
    printf("\n");
    return 1;
}

static int jacobians(void)
{
    int stance[3], status, batch_status[2];
    double q[3 * LEGS], J_x[54], J_q[9], J_x_b[108], J_q_b[18];
    if (scanf("%d %d %d", &stance[0], &stance[1], &stance[2]) != 3 || !read_doubles(q, 3 * LEGS)) return 0;
    status = CALL(_jacobians)(stance, q, J_x, J_q);
    /* two items with stride 0: both the one configuration */
    if (CALL(_jacobians_batch)(2, stance, q, 0, J_x_b, J_q_b, batch_status) != PARLOCO_OK) {
        batch_status[0] = batch_status[1] = PARLOCO_BAD_INPUT;
        memcpy(J_x_b, J_x, sizeof J_x);
        memcpy(J_x_b + 54, J_x, sizeof J_x);
        memcpy(J_q_b, J_q, sizeof J_q);
        memcpy(J_q_b + 9, J_q, sizeof J_q);
    }
    printf("%d %d", status, batch_status[0] == status && batch_status[1] == status
                                && memcmp(J_x_b, J_x, sizeof J_x) == 0 && memcmp(J_x_b + 54, J_x, sizeof J_x) == 0
                                && memcmp(J_q_b, J_q, sizeof J_q) == 0 && memcmp(J_q_b + 9, J_q, sizeof J_q) == 0);
    print_doubles(J_x, 54);
    print_doubles(J_q, 9);
    printf("\n");
    return 1;
}

/* stance, joints, a base-frame twist, the pose o_T_b and nine rates: the joint rates (base
 * and world frames, with foot rates), the body twist of the rates (all nine active), the
 * conditioning and the joint screws; the batch forms checked against the single calls. */
static int rates(void)
{
    static const int all[9] = {1, 1, 1, 1, 1, 1, 1, 1, 1};
    int stance[3], s_rates, s_world, s_twist, s_cond, s_screws, same = 1, batch_status[2];
    double q[3 * LEGS], twist[6], pose[16], in[9], out[9], foot[9], world[9], world_foot[9], found[6], residual;
    double report[4], screws[108], b_rates[18], b_twist[12], b_residual[2], b_report[8];
    if (scanf("%d %d %d", &stance[0], &stance[1], &stance[2]) != 3 || !read_doubles(q, 3 * LEGS)
        || !read_doubles(twist, 6) || !read_doubles(pose, 16) || !read_doubles(in, 9)) return 0;
    s_rates = CALL(_joint_rates)(stance, q, twist, NULL, out, foot);
    s_world = CALL(_joint_rates)(stance, q, twist, pose, world, world_foot);
    s_twist = CALL(_body_twist)(stance, q, all, in, NULL, found, &residual);
    s_cond = CALL(_conditioning)(stance, q, all, 1e-9, report);
    s_screws = CALL(_joint_screws)(stance, q, screws);
    same &= CALL(_joint_rates_batch)(2, stance, q, 0, twist, 0, NULL, 0, b_rates, NULL, batch_status) == PARLOCO_OK
            && batch_status[0] == s_rates && memcmp(b_rates + 9, out, sizeof out) == 0;
    same &= CALL(_body_twist_batch)(2, stance, q, 0, all, in, 0, NULL, 0, b_twist, b_residual, batch_status)
                == PARLOCO_OK && batch_status[1] == s_twist && memcmp(b_twist + 6, found, sizeof found) == 0;
    same &= CALL(_conditioning_batch)(2, stance, q, 0, all, 1e-9, b_report, batch_status) == PARLOCO_OK
            && batch_status[1] == s_cond && memcmp(b_report + 4, report, sizeof report) == 0;
    printf("%d %d %d %d %d %d", s_rates, s_world, s_twist, s_cond, s_screws, same);
    print_doubles(out, 9);
    print_doubles(foot, 9);
    print_doubles(world, 9);
    print_doubles(world_foot, 9);
    print_doubles(found, 6);
    print_doubles(&residual, 1);
    print_doubles(report, 4);
    print_doubles(screws, 108);
    printf("\n");
    return 1;
}
#endif

#ifdef ROBOT_TRACKER_HEADER
#define TRACKER(suffix) CAT(CAT(CAT(parloco_, ROBOT), _tracker), suffix)
static int track(void)
{
    CAT(CAT(parloco_, ROBOT), _tracker_state) state;
    CAT(CAT(parloco_, ROBOT), _tracker_estimate) estimate;
    int cycles, stance[LEGS], ok[3 * LEGS], k, t;
    double feet[3 * LEGS], q[3 * LEGS];
    if (scanf("%d", &cycles) != 1) return 0;
    for (k = 0; k < LEGS; ++k) if (scanf("%d", &stance[k]) != 1) return 0;
    if (!read_doubles(feet, 3 * LEGS)) return 0;
    if (TRACKER(_init)(&state, NULL, NULL, NULL) != PARLOCO_OK) return 0;
    for (t = 0; t < cycles; ++t) {
        if (!read_doubles(q, 3 * LEGS)) return 0;
        for (k = 0; k < 3 * LEGS; ++k) if (scanf("%d", &ok[k]) != 1) return 0;
        TRACKER(_step)(&state, q, ok, stance, t == 0 ? feet : NULL, &estimate);
        printf("%d %d %d %d", estimate.status, estimate.fault_verdict, estimate.fault_leg, estimate.fault_joint);
        print_doubles(estimate.pose, 16);
        print_doubles(estimate.joints, 3 * LEGS);
        for (k = 0; k < 3 * LEGS; ++k) printf(" %d", estimate.excluded[k]);
        printf("\n");
    }
    return 1;
}
#endif

int main(void)
{
    char command[16];
    while (scanf("%15s", command) == 1) {
        if (strcmp(command, "fk") == 0) {
            int leg, status, k;
            double q[3], foot[3], jacobian[9];
            if (scanf("%d %lf %lf %lf", &leg, &q[0], &q[1], &q[2]) != 4) return 1;
            status = CALL(_leg_fk)(leg, q, foot);
            (void)CALL(_foot_jacobian)(leg, q, jacobian);
            printf("%d", status);
            for (k = 0; k < 3; ++k) printf(" %.17g", foot[k]);
            for (k = 0; k < 9; ++k) printf(" %.17g", jacobian[k]);
            printf("\n");
        } else if (strcmp(command, "ik") == 0) {
            int leg, status, k, branch_status[4], within[4];
            double p[3], joints[12], residual[4];
            if (scanf("%d %lf %lf %lf", &leg, &p[0], &p[1], &p[2]) != 4) return 1;
            status = CALL(_leg_ik)(leg, p, joints, residual, branch_status, within);
            printf("%d", status);
            for (k = 0; k < 12; ++k) printf(" %.17g", joints[k]);
            for (k = 0; k < 4; ++k) printf(" %.17g", residual[k]);
            for (k = 0; k < 4; ++k) printf(" %d", branch_status[k]);
            for (k = 0; k < 4; ++k) printf(" %d", within[k]);
            printf("\n");
        } else if (strcmp(command, "torques") == 0) {
            double q[3 * LEGS], f[3 * LEGS], tau[3 * LEGS];
            int k, status;
            for (k = 0; k < 3 * LEGS; ++k) if (scanf("%lf", &q[k]) != 1) return 1;
            for (k = 0; k < 3 * LEGS; ++k) if (scanf("%lf", &f[k]) != 1) return 1;
            status = CALL(_joint_torques)(q, f, tau);
            printf("%d", status);
            for (k = 0; k < 3 * LEGS; ++k) printf(" %.17g", tau[k]);
            printf("\n");
#ifdef ROBOT_STANCE_HEADER
        } else if (strcmp(command, "fd") == 0) {
            if (!forward_displacement()) return 1;
        } else if (strcmp(command, "ls") == 0) {
            if (!least_squares()) return 1;
        } else if (strcmp(command, "jac") == 0) {
            if (!jacobians()) return 1;
        } else if (strcmp(command, "rates") == 0) {
            if (!rates()) return 1;
#endif
#ifdef ROBOT_TRACKER_HEADER
        } else if (strcmp(command, "track") == 0) {
            if (!track()) return 1;
#endif
        } else {
            return 1;
        }
    }
    return 0;
}
