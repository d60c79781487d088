/* C-loop benchmark of STriDER's 2-2-2 forward displacement (all 16 roots and every real pose)
 * as parloco_gen.strider.forward_displacement runs it: parloco_stance_forward_displacement on
 * legs 1-3 of STriDER's Robot. Built by bench/bench_strider_fk.py. argv: repeats, then 9
 * joints, 3 base sides and the legs' 63 product-of-exponentials numbers: one reading
 * solved `repeats` times by cold calls (prints us per solve, real solutions, checksum).
 * With a last argument "trajectory": stdin holds a count and that many readings (9 joints
 * each) along a motion, solved in order by cold calls and by warm-started calls
 * (parloco_stance_forward_displacement_warm); prints us per solve of both, best of five
 * passes each, the real solutions found by each, and the warm solve's first two stages alone
 * along the path (us per step, best of five passes, alternated with the others): the degree-16
 * polynomial (parloco_stance_fk_polynomial) and its roots as the warm solve finds them (the
 * last two steps' roots extrapolated, parloco_poly_roots_predict, and
 * parloco_poly_roots_warm_near_axis, as the solve calls it).
 * With a last argument "stages": the solve's first two stages alone, `repeats` times each, best
 * of five, each trial also timing the whole cold solve (so that the three come from the same
 * moments of a shared host): the degree-16 polynomial (parloco_stance_fk_polynomial, Eqs.
 * 2.12-2.17), its 16 roots (parloco_poly_roots, the call the solve makes) and the solve;
 * prints us per call of each. */
#define _POSIX_C_SOURCE 199309L
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "parloco_roots.h"
#include "parloco_stance.h"

static double now_seconds(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

/* The window the 2-2-2 solve's warm call polishes within: bench/bench_strider_fk.py passes
 * generated/parloco_strider_fk.c's FK_POLISHED_WINDOW (-D), so the two cannot drift apart. */
#ifndef FK_POLISHED_WINDOW
#error "build with -DFK_POLISHED_WINDOW=... (bench/bench_strider_fk.py does)"
#endif

static double trajectory[9 * 4096];
static double trajectory_polynomials[17 * 4096];

/* One pass over the trajectory; warm == NULL: cold calls. Returns us per solve. */
static double trajectory_pass(const double *model, long count, const double sides[3],
                              parloco_stance_fk_warm_start *warm, long *found)
{
    static double poses[256], joints_out[144], feet_out[144];
    double residuals[16], closest;
    const int sensed[9] = {0, 1, 1, 1, 0, 1, 1, 1, 0};
    int stable[16], n, total, pose_index[16], n_poses, consistent;
    long r;
    const double start = now_seconds();
    *found = 0;
    if (warm != NULL) {
        warm->n_roots = 0; /* each pass starts cold */
    }
    for (r = 0; r < count; ++r) {
        parloco_stance_forward_displacement_warm(model, trajectory + 9 * r, sensed, sides, NULL, 1e-6, poses,
                                                 joints_out, feet_out, residuals, stable, &n, &total,
                                                 &closest, pose_index, &n_poses, &consistent, warm);
        *found += n;
    }
    return (now_seconds() - start) * 1e6 / (double)count;
}

/* The warm solve's stages alone along the trajectory: its polynomials (stored for the roots
 * pass), then their roots started as fk_222 starts them. us per step of each. */
static void trajectory_stages(const double *model, long count, const double sides[3], double *us_polynomial,
                              double *us_roots, double *checksum)
{
    const int unsensed[3] = {0, 1, 2};
    double re[2][16], im[2][16], start_re[16], start_im[16], start;
    int n_roots[2] = {0, 0}, last = 0;
    long r;
    start = now_seconds();
    for (r = 0; r < count; ++r) {
        parloco_stance_fk_polynomial(model, trajectory + 9 * r, unsensed, sides, 0.0, trajectory_polynomials + 17 * r);
    }
    *us_polynomial = (now_seconds() - start) * 1e6 / (double)count;
    start = now_seconds();
    for (r = 0; r < count; ++r) { /* re[last]: the last step's roots, re[!last] the step before's */
        const int next = !last;
        int status;
        if (n_roots[last] > 0) {
            (void)parloco_poly_roots_predict(n_roots[last], re[last], im[last], n_roots[next], re[next], im[next],
                                             start_re, start_im);
        }
        status = parloco_poly_roots_warm_near_axis(16, trajectory_polynomials + 17 * r, n_roots[last], start_re,
                                                   start_im, FK_POLISHED_WINDOW, re[next], im[next], &n_roots[next],
                                                   NULL, NULL, NULL);
        if (status != 0) {
            n_roots[next] = 0;
        }
        *checksum += re[next][0];
        last = next;
    }
    *us_roots = (now_seconds() - start) * 1e6 / (double)count;
}

int main(int argc, char **argv)
{
    static double poses[256], joints_out[144], feet_out[144];
    double model[3 * PARLOCO_LEG_POE_SIZE];
    double joints[9], sides[3], residuals[16], closest, best = 1e30, checksum = 0.0;
    const int sensed[9] = {0, 1, 1, 1, 0, 1, 1, 1, 0};
    int stable[16], pose_index[16], n, total, n_poses, consistent, k, trial;
    long r, repeats;
    if (argc != 77 && argc != 78) {
        return 2;
    }
    repeats = atol(argv[1]);
    for (k = 0; k < 9; ++k) {
        joints[k] = atof(argv[2 + k]);
    }
    for (k = 0; k < 3; ++k) {
        sides[k] = atof(argv[11 + k]);
    }
    for (k = 0; k < 3 * PARLOCO_LEG_POE_SIZE; ++k) {
        model[k] = atof(argv[14 + k]);
    }
    if (argc == 78 && strcmp(argv[77], "stages") == 0) { /* the polynomial, then its roots */
        const int unsensed[3] = {0, 1, 2};
        double coefficients[17], re[16], im[16], best_polynomial = 1e30, best_roots = 1e30, best_solve = 1e30;
        int n_roots;
        for (trial = 0; trial < 5; ++trial) {
            double start = now_seconds(), us;
            for (r = 0; r < repeats; ++r) {
                joints[1] += 1e-12; /* defeat any hoisting */
                parloco_stance_fk_polynomial(model, joints, unsensed, sides, 0.0, coefficients);
                checksum += coefficients[8];
            }
            us = (now_seconds() - start) * 1e6 / (double)repeats;
            best_polynomial = us < best_polynomial ? us : best_polynomial;
            start = now_seconds();
            for (r = 0; r < repeats; ++r) {
                coefficients[0] *= 1.0 + 1e-15;
                parloco_poly_roots(16, coefficients, re, im, &n_roots);
                checksum += re[0] + n_roots;
            }
            us = (now_seconds() - start) * 1e6 / (double)repeats;
            best_roots = us < best_roots ? us : best_roots;
            start = now_seconds();
            for (r = 0; r < repeats; ++r) {
                joints[1] += 1e-12;
                parloco_stance_forward_displacement(model, joints, sensed, sides, NULL, 1e-6, poses, joints_out,
                                                    feet_out, residuals, stable, &n, &total, &closest, pose_index,
                                                    &n_poses, &consistent);
                checksum += joints_out[1] + n;
            }
            us = (now_seconds() - start) * 1e6 / (double)repeats;
            best_solve = us < best_solve ? us : best_solve;
        }
        printf("%.4f %.4f %.4f %.6g\n", best_polynomial, best_roots, best_solve, checksum);
        return 0;
    }
    if (argc == 78) { /* trajectory: cold and warm passes, alternately */
        parloco_stance_fk_warm_start warm;
        double best_cold = 1e30, best_warm = 1e30, best_polynomial = 1e30, best_roots = 1e30;
        long count, found_cold = 0, found_warm = 0;
        if (scanf("%ld", &count) != 1 || count < 1 || count > 4096) {
            return 2;
        }
        for (r = 0; r < 9 * count; ++r) {
            if (scanf("%lf", &trajectory[r]) != 1) {
                return 2;
            }
        }
        for (trial = 0; trial < 5; ++trial) {
            const double cold = trajectory_pass(model, count, sides, NULL, &found_cold);
            const double hot = trajectory_pass(model, count, sides, &warm, &found_warm);
            double polynomial, roots;
            trajectory_stages(model, count, sides, &polynomial, &roots, &checksum);
            best_cold = cold < best_cold ? cold : best_cold;
            best_warm = hot < best_warm ? hot : best_warm;
            best_polynomial = polynomial < best_polynomial ? polynomial : best_polynomial;
            best_roots = roots < best_roots ? roots : best_roots;
        }
        printf("%.4f %.4f %ld %ld %.4f %.4f %.6g\n", best_cold, best_warm, found_cold, found_warm, best_polynomial,
               best_roots, checksum);
        return 0;
    }
    for (trial = 0; trial < 5; ++trial) {
        const double start = now_seconds();
        for (r = 0; r < repeats; ++r) {
            joints[1] += 1e-12; /* defeat any hoisting */
            parloco_stance_forward_displacement(model, joints, sensed, sides, NULL, 1e-6, poses, joints_out, feet_out,
                                                residuals, stable, &n, &total, &closest, pose_index, &n_poses,
                                                &consistent);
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
