/* C-loop benchmark of the whole-robot inverse displacement (3 legs), built by
 * bench/bench_strider.py against generated/. Prints ns per call. */
#define _POSIX_C_SOURCE 199309L
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include "parloco_strider.h"

enum { POSES = 1024 };

static double now_seconds(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

int main(int argc, char **argv)
{
    static double poses[POSES][16], feet[POSES][9];
    const int knee[3] = {-1, -1, -1}, rotator[3] = {1, 1, 1};
    const long repeats = argc > 1 ? atol(argv[1]) : 2000;
    double geometry[PARLOCO_STRIDER_GEOMETRY_SIZE], model[PARLOCO_STRIDER_MODEL_SIZE], joints[9], checksum = 0.0, best = 1e30;
    int leg, k, trial;
    for (leg = 0; leg < 3; ++leg) {
        double *g = geometry + 7 * leg;
        g[0] = 0.0935; g[1] = 0.0; g[2] = 0.0935; g[3] = 0.5; g[4] = 1.3; g[5] = 0.0;
        g[6] = 2.0 * PARLOCO_PI / 3.0 * leg;
    }
    if (parloco_strider_model_init(geometry, model) != PARLOCO_OK) {
        return 1;
    }
    for (k = 0; k < POSES; ++k) {
        const double position[3] = {0.001 * k, -0.0005 * k, 1.2 + 0.0003 * k};
        const double q[9] = {0.1, 0.6 + 1e-4 * k, -0.8, -0.2, 0.5, -0.7, 0.3, 0.7, -0.9};
        parloco_strider_body_pose(1e-3 * k, -2e-4 * k, 0.2, position, poses[k]);
        parloco_strider_feet_from_joints(model, poses[k], q, feet[k]);
    }
    for (trial = 0; trial < 5; ++trial) {
        long r;
        const double start = now_seconds();
        for (r = 0; r < repeats; ++r) {
            for (k = 0; k < POSES; ++k) {
                parloco_strider_inverse_displacement(model, poses[k], feet[k], knee, rotator, joints, NULL);
                checksum += joints[4];
            }
        }
        {
            const double ns = (now_seconds() - start) * 1e9 / ((double)repeats * POSES);
            best = ns < best ? ns : best;
        }
    }
    printf("%.3f %.6g\n", best, checksum);
    return 0;
}
