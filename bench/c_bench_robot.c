/* C-loop benchmark of one robot's own folder (derive/robot_folder.py): every branch of one
 * leg's inverse kinematics, and the whole robot's feet and foot Jacobians. Built by
 * bench/bench_robot.py with -DROBOT=name -DROBOT_UPPER=NAME -DROBOT_HEADER='"parloco_name.h"'.
 * Reads "leg x y z" targets from standard input; prints ns per leg IK (all branches) by single
 * calls, ns per whole-robot feet + Jacobians, ns per leg IK by the batched call (the same
 * targets, grouped by leg, one parloco_NAME_leg_ik_batch call per leg) and a checksum. */
#define _POSIX_C_SOURCE 199309L
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include ROBOT_HEADER

#define CAT2(a, b) a##b
#define CAT(a, b) CAT2(a, b)
#define CALL(suffix) CAT(CAT(parloco_, ROBOT), suffix)
#define LEGS CAT(CAT(PARLOCO_, ROBOT_UPPER), _LEGS)

enum { TARGETS = 4096 };

static double now_seconds(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

int main(void)
{
    static double feet[TARGETS][3], grouped[TARGETS][3], batch_joints[TARGETS][12], batch_residual[TARGETS][4];
    static int legs[TARGETS], batch_status[TARGETS][4], batch_within[TARGETS][4], item_status[TARGETS];
    size_t group_start[LEGS + 1];
    double joints[12], residual[4], checksum = 0.0, best_ik = 1e30, best_fk = 1e30, best_batch = 1e30;
    double q[3 * LEGS], all_feet[3 * LEGS], jacobians[9 * LEGS];
    int branch_status[4], within[4], n = 0, k, trial, leg;
    while (n < TARGETS && scanf("%d %lf %lf %lf", &legs[n], &feet[n][0], &feet[n][1], &feet[n][2]) == 4) {
        ++n;
    }
    if (n == 0) {
        return 1;
    }
    group_start[0] = 0;
    for (leg = 0; leg < LEGS; ++leg) { /* the targets of each leg, contiguous */
        size_t m = group_start[leg];
        for (k = 0; k < n; ++k) {
            if (legs[k] == leg) {
                grouped[m][0] = feet[k][0];
                grouped[m][1] = feet[k][1];
                grouped[m][2] = feet[k][2];
                ++m;
            }
        }
        group_start[leg + 1] = m;
    }
    for (trial = 0; trial < 7; ++trial) {
        double start = now_seconds(), elapsed;
        int repeat;
        for (repeat = 0; repeat < 50; ++repeat) {
            for (k = 0; k < n; ++k) {
                CALL(_leg_ik)(legs[k], feet[k], joints, residual, branch_status, within);
                checksum += joints[3];
            }
        }
        elapsed = (now_seconds() - start) / (50.0 * n);
        best_ik = elapsed < best_ik ? elapsed : best_ik;
        start = now_seconds();
        for (k = 0; k < n; ++k) {
            for (leg = 0; leg < 3 * LEGS; ++leg) {
                q[leg] = 1e-4 * k + 0.1 * leg;
            }
            CALL(_feet_and_jacobians)(q, all_feet, jacobians);
            checksum += all_feet[0] + jacobians[4];
        }
        elapsed = (now_seconds() - start) / n;
        best_fk = elapsed < best_fk ? elapsed : best_fk;
        start = now_seconds();
        for (repeat = 0; repeat < 50; ++repeat) {
            for (leg = 0; leg < LEGS; ++leg) {
                const size_t at = group_start[leg];
                CALL(_leg_ik_batch)(leg, group_start[leg + 1] - at, grouped[at], batch_joints[at], batch_residual[at],
                                    batch_status[at], batch_within[at], item_status + at);
            }
            checksum += batch_joints[repeat][3];
        }
        elapsed = (now_seconds() - start) / (50.0 * n);
        best_batch = elapsed < best_batch ? elapsed : best_batch;
    }
    printf("%.2f %.2f %.2f %g\n", 1e9 * best_ik, 1e9 * best_fk, 1e9 * best_batch, checksum);
    return 0;
}
