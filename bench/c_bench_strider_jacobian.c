/* C-loop benchmark of the whole-robot Jacobians (3 legs, J_x 9x6 and J_q): the thesis kernel
 * parloco_strider_jacobians and the general stance kernel parloco_stance_jacobians on STriDER's
 * stance model (what strider.jacobians calls), and of the general conditioning check (what
 * strider.conditioning calls), built by bench/bench_strider_jacobian.py against generated/ with
 * the extension's compile flags. Prints ns per call of each kernel, ns per conditioning call,
 * and a checksum. */
#define _POSIX_C_SOURCE 199309L
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include "parloco_leg.h"
#include "parloco_stance_jacobian.h"
#include "parloco_strider.h"
#include "parloco_strider_jacobian.h"

enum { CONFIGURATIONS = 1024 };

static double now_seconds(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

int main(int argc, char **argv)
{
    static double joints[CONFIGURATIONS][9];
    static const int active[9] = {1, 1, 1, 1, 1, 1, 1, 1, 1};
    const long repeats = argc > 1 ? atol(argv[1]) : 300;
    double geometry[PARLOCO_STRIDER_GEOMETRY_SIZE], model[PARLOCO_STRIDER_MODEL_SIZE];
    double poe[3 * PARLOCO_LEG_POE_SIZE], stance[PARLOCO_STANCE_JACOBIAN_MODEL_SIZE];
    const double thesis_scales[3] = {1.8, 1.8, 1.8}; /* L3 + L4, as the strider module's model */
    double J_x[54], J_q[9], report[4], checksum = 0.0, best = 1e30, best_general = 1e30,
           best_conditioning = 1e30;
    int leg, k, j, trial;
    for (leg = 0; leg < 3; ++leg) {
        double *g = geometry + 7 * leg;
        g[0] = 0.0935; g[1] = 0.0; g[2] = 0.0935; g[3] = 0.5; g[4] = 1.3; g[5] = 0.0;
        g[6] = 2.0 * PARLOCO_PI / 3.0 * leg;
    }
    if (parloco_strider_model_init(geometry, model) != PARLOCO_OK) {
        return 1;
    }
    for (leg = 0; leg < 3; ++leg) {
        parloco_strider_leg_poe(model + PARLOCO_STRIDER_LEG_MODEL_SIZE * leg, poe + PARLOCO_LEG_POE_SIZE * leg);
    }
    if (parloco_stance_jacobian_model(poe, thesis_scales, stance) != PARLOCO_OK) {
        return 1;
    }
    for (k = 0; k < CONFIGURATIONS; ++k) {
        for (j = 0; j < 9; ++j) {
            joints[k][j] = (j % 3 == 2 ? -0.8 : 0.4) + 1e-3 * (double)((k * 7 + j * 13) % 101);
        }
    }
    for (trial = 0; trial < 5; ++trial) {
        long r;
        double start = now_seconds(), ns;
        for (r = 0; r < repeats; ++r) {
            for (k = 0; k < CONFIGURATIONS; ++k) {
                parloco_strider_jacobians(model, joints[k], J_x, J_q);
                checksum += J_x[31] + J_q[4];
            }
        }
        ns = (now_seconds() - start) * 1e9 / ((double)repeats * CONFIGURATIONS);
        best = ns < best ? ns : best;
        start = now_seconds();
        for (r = 0; r < repeats; ++r) {
            for (k = 0; k < CONFIGURATIONS; ++k) {
                parloco_stance_jacobians(stance, joints[k], J_x, J_q);
                checksum += J_x[31] + J_q[4];
            }
        }
        ns = (now_seconds() - start) * 1e9 / ((double)repeats * CONFIGURATIONS);
        best_general = ns < best_general ? ns : best_general;
        start = now_seconds();
        for (r = 0; r < repeats / 10 + 1; ++r) {
            for (k = 0; k < CONFIGURATIONS; ++k) {
                parloco_stance_conditioning(stance, joints[k], active, 1e-9, report);
                checksum += report[0];
            }
        }
        ns = (now_seconds() - start) * 1e9 / ((double)(repeats / 10 + 1) * CONFIGURATIONS);
        best_conditioning = ns < best_conditioning ? ns : best_conditioning;
    }
    printf("%.3f %.3f %.3f %.6g\n", best, best_general, best_conditioning, checksum);
    return 0;
}
