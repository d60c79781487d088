/* C-loop benchmark of the 4-leg least-squares body pose (parloco_stance_least_squares_pose:
 * four feet from the joints, Horn's fit), built by bench/bench_stance_fit.py against
 * generated/. Reads from stdin the four legs' product-of-exponentials models (4 x 21), then
 * ITEMS items of 12 joint angles and 12 world feet coordinates; prints the best ns per call
 * over 5 trials and a checksum (so that the calls are not optimised away). */
#define _POSIX_C_SOURCE 199309L
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include "parloco_stance_fit.h"

enum { LEGS = 4, ITEMS = 1024 };

static double now_seconds(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

int main(int argc, char **argv)
{
    static double poe[LEGS * PARLOCO_LEG_POE_SIZE], joints[ITEMS][3 * LEGS], feet[ITEMS][3 * LEGS];
    const long repeats = argc > 1 ? atol(argv[1]) : 20;
    double pose[16], residuals[LEGS], checksum = 0.0, best = 1e30;
    int k, j, trial, failures = 0;
    for (k = 0; k < LEGS * PARLOCO_LEG_POE_SIZE; ++k) {
        if (scanf("%lf", &poe[k]) != 1) {
            return 1;
        }
    }
    for (k = 0; k < ITEMS; ++k) {
        for (j = 0; j < 3 * LEGS; ++j) {
            if (scanf("%lf", &joints[k][j]) != 1) {
                return 1;
            }
        }
        for (j = 0; j < 3 * LEGS; ++j) {
            if (scanf("%lf", &feet[k][j]) != 1) {
                return 1;
            }
        }
    }
    for (trial = 0; trial < 5; ++trial) {
        const double start = now_seconds();
        double ns;
        long r;
        for (r = 0; r < repeats; ++r) {
            for (k = 0; k < ITEMS; ++k) {
                failures += parloco_stance_least_squares_pose(LEGS, poe, joints[k], feet[k], pose, residuals) != 0;
                checksum += pose[3] + residuals[1];
            }
        }
        ns = 1e9 * (now_seconds() - start) / ((double)repeats * ITEMS);
        best = ns < best ? ns : best;
    }
    printf("%.1f %d %g\n", best, failures, checksum);
    return 0;
}
