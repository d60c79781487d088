/* C-loop benchmark of the general 3R leg inverse kinematics (parloco_leg_general_3r_ik, every
 * branch), built by bench/bench_leg_general_3r.py against generated/. Legs and reachable
 * targets are read from stdin (per leg: 9 axes, 9 points, 3 home foot, then TARGETS targets of
 * 3); prints ns per solve, the mean branch count and a checksum. */
#define _POSIX_C_SOURCE 199309L
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include "parloco_leg_general_3r.h"

enum { LEGS = 8, TARGETS = 256 };

static double now_seconds(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

int main(int argc, char **argv)
{
    static double models[LEGS][PARLOCO_LEG_GENERAL_3R_MODEL_SIZE], targets[LEGS][TARGETS][3];
    const long repeats = argc > 1 ? atol(argv[1]) : 20;
    double joints[12], residual[4], checksum = 0.0, best = 1e30;
    long branches = 0, solves = 0;
    int leg, k, trial, n;
    for (leg = 0; leg < LEGS; ++leg) {
        double description[21];
        for (k = 0; k < 21; ++k) {
            if (scanf("%lf", &description[k]) != 1) {
                return 1;
            }
        }
        if (parloco_leg_general_3r_model_init(description, description + 9, description + 18,
                                              models[leg]) != PARLOCO_OK) {
            return 1;
        }
        for (k = 0; k < 3 * TARGETS; ++k) {
            if (scanf("%lf", &targets[leg][k / 3][k % 3]) != 1) {
                return 1;
            }
        }
    }
    for (trial = 0; trial < 5; ++trial) {
        long r;
        const double start = now_seconds();
        double ns;
        for (r = 0; r < repeats; ++r) {
            for (leg = 0; leg < LEGS; ++leg) {
                for (k = 0; k < TARGETS; ++k) {
                    parloco_leg_general_3r_ik(models[leg], targets[leg][k], joints, residual, &n);
                    checksum += n > 0 ? joints[0] : 0.0;
                    branches += n;
                    ++solves;
                }
            }
        }
        ns = (now_seconds() - start) * 1e9 / ((double)repeats * LEGS * TARGETS);
        best = ns < best ? ns : best;
    }
    printf("%.3f %.4f %.6g\n", best, (double)branches / (double)solves, checksum);
    return 0;
}
