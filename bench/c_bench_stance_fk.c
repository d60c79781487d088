/* C-loop benchmark of the stance forward displacement (parloco_stance_forward_displacement),
 * beside STriDER's parloco_strider_forward_displacement and the 4-leg least-squares pose
 * (parloco_stance_least_squares_pose), built by bench/bench_stance_fk.py against generated/.
 *
 * stdin: a count of jobs, then each job as "kind repeats" and its numbers:
 *   kind 0, stance:  63 poe (three legs), 9 joints, 9 sensed flags, has_distances + 3 distances,
 *                    has_world + 9 world feet (an absent argument is passed as NULL);
 *   kind 1, STriDER: 21 geometry (parloco_strider_model_init), 9 joints, 9 sensed flags,
 *                    3 base sides;
 *   kind 2, 4-leg least squares: 84 poe (four legs), 12 joints, 12 world feet.
 * Five trials; in each, every job in turn is solved `repeats` times (interleaved, so that the
 * shared host's drift hits every job alike). Prints one line per job: the best us per call
 * over the trials, the status and the number of real solutions of the last call; then a
 * checksum line (so that the calls are not optimised away). */
#define _POSIX_C_SOURCE 199309L
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include "parloco_stance.h"
#include "parloco_stance_fit.h"
#include "parloco_strider_fk.h"

enum { MAX_JOBS = 512, TRIALS = 5, KIND_STANCE = 0, KIND_STRIDER = 1, KIND_FIT = 2 };

typedef struct {
    int kind;
    long repeats;
    double model[4 * PARLOCO_LEG_POE_SIZE]; /* poe (kinds 0 and 2) or STriDER's model (kind 1) */
    double joints[12];
    int sensed[9];
    int has_distances, has_world;
    double distances[3];
    double world[12];
    double best_us;
    int status, n_solutions;
} job;

static job jobs[MAX_JOBS];

static double now_seconds(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

static int read_doubles(double *values, int n)
{
    int k;
    for (k = 0; k < n; ++k) {
        if (scanf("%lf", &values[k]) != 1) {
            return 0;
        }
    }
    return 1;
}

static int read_ints(int *values, int n)
{
    int k;
    for (k = 0; k < n; ++k) {
        if (scanf("%d", &values[k]) != 1) {
            return 0;
        }
    }
    return 1;
}

static int read_job(job *j)
{
    if (scanf("%d %ld", &j->kind, &j->repeats) != 2 || j->repeats < 1) {
        return 0;
    }
    if (j->kind == KIND_STANCE) {
        return read_doubles(j->model, 3 * PARLOCO_LEG_POE_SIZE) && read_doubles(j->joints, 9)
               && read_ints(j->sensed, 9) && read_ints(&j->has_distances, 1) && read_doubles(j->distances, 3)
               && read_ints(&j->has_world, 1) && read_doubles(j->world, 9);
    }
    if (j->kind == KIND_STRIDER) {
        double geometry[PARLOCO_STRIDER_GEOMETRY_SIZE];
        return read_doubles(geometry, PARLOCO_STRIDER_GEOMETRY_SIZE) && read_doubles(j->joints, 9)
               && read_ints(j->sensed, 9) && read_doubles(j->distances, 3)
               && parloco_strider_model_init(geometry, j->model) == PARLOCO_OK;
    }
    if (j->kind == KIND_FIT) {
        return read_doubles(j->model, 4 * PARLOCO_LEG_POE_SIZE) && read_doubles(j->joints, 12)
               && read_doubles(j->world, 12);
    }
    return 0;
}

/* One trial of one job: `repeats` calls; returns us per call. */
static double run_job(job *j, double *checksum)
{
    static double poses[256], solution_joints[144], feet[144];
    double residuals[16], closest = 0.0;
    int stable[16], pose_index[16], n = 0, total, n_poses, consistent, status = 0;
    long r;
    const double start = now_seconds();
    for (r = 0; r < j->repeats; ++r) {
        if (j->kind == KIND_STANCE) {
            status = parloco_stance_forward_displacement(
                j->model, j->joints, j->sensed, j->has_distances ? j->distances : NULL,
                j->has_world ? j->world : NULL, 1e-6, poses, solution_joints, feet, residuals, stable, &n, &total,
                &closest, pose_index, &n_poses, &consistent);
        } else if (j->kind == KIND_STRIDER) {
            status = parloco_strider_forward_displacement(j->model, j->joints, j->sensed, j->distances, 1e-6, poses,
                                                          solution_joints, feet, residuals, stable, &n, &total,
                                                          &closest, pose_index, &n_poses, &consistent);
        } else {
            status = parloco_stance_least_squares_pose(4, j->model, j->joints, j->world, poses, residuals);
            n = status == PARLOCO_OK;
        }
        *checksum += poses[3] + (double)n;
    }
    j->status = status;
    j->n_solutions = n;
    return (now_seconds() - start) * 1e6 / (double)j->repeats;
}

int main(void)
{
    double checksum = 0.0;
    int count, k, trial;
    if (scanf("%d", &count) != 1 || count < 1 || count > MAX_JOBS) {
        return 2;
    }
    for (k = 0; k < count; ++k) {
        if (!read_job(&jobs[k])) {
            fprintf(stderr, "c_bench_stance_fk: job %d unreadable\n", k);
            return 2;
        }
        jobs[k].best_us = 1e30;
    }
    for (trial = 0; trial < TRIALS; ++trial) {
        for (k = 0; k < count; ++k) {
            const double us = run_job(&jobs[k], &checksum);
            jobs[k].best_us = us < jobs[k].best_us ? us : jobs[k].best_us;
        }
    }
    for (k = 0; k < count; ++k) {
        printf("%.4f %d %d\n", jobs[k].best_us, jobs[k].status, jobs[k].n_solutions);
    }
    printf("checksum %g\n", checksum);
    return 0;
}
