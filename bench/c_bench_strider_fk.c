/* C-loop benchmark of the 2-2-2 forward displacement (all 16 roots and every real pose),
 * built by bench/bench_strider_fk.py. argv: repeats, then 9 joints and 3 base sides. */
#define _POSIX_C_SOURCE 199309L
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include "parloco_strider_fk.h"

static double now_seconds(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

int main(int argc, char **argv)
{
    static double poses[256], joints_out[144], feet_out[144];
    double geometry[PARLOCO_STRIDER_GEOMETRY_SIZE], model[PARLOCO_STRIDER_MODEL_SIZE];
    double joints[9], sides[3], residuals[16], closest, best = 1e30, checksum = 0.0;
    const int sensed[9] = {0, 1, 1, 1, 0, 1, 1, 1, 0};
    int stable[16], pose_index[16], n, total, n_poses, consistent, leg, k, trial;
    long r, repeats;
    if (argc != 14) {
        return 2;
    }
    repeats = atol(argv[1]);
    for (k = 0; k < 9; ++k) {
        joints[k] = atof(argv[2 + k]);
    }
    for (k = 0; k < 3; ++k) {
        sides[k] = atof(argv[11 + k]);
    }
    for (leg = 0; leg < 3; ++leg) {
        double *g = geometry + 7 * leg;
        g[0] = 0.0935; g[1] = 0.0; g[2] = 0.0935; g[3] = 0.5; g[4] = 1.3; g[5] = 0.0;
        g[6] = 2.0 * PARLOCO_PI / 3.0 * leg;
    }
    if (parloco_strider_model_init(geometry, model) != PARLOCO_OK) {
        return 1;
    }
    for (trial = 0; trial < 5; ++trial) {
        const double start = now_seconds();
        for (r = 0; r < repeats; ++r) {
            joints[1] += 1e-12; /* defeat any hoisting */
            parloco_strider_forward_displacement(model, joints, sensed, sides, 1e-6, poses, joints_out, feet_out, residuals,
                                                 stable, &n, &total, &closest, pose_index, &n_poses, &consistent);
            checksum += joints_out[1] + n;
        }
        {
            const double us = (now_seconds() - start) * 1e6 / (double)repeats;
            best = us < best ? us : best;
        }
    }
    printf("%.4f %d %.6g\n", best, n, checksum);
    return 0;
}
