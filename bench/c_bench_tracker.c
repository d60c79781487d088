/* C timing of the tracker (parloco_tracker_step), built by bench/bench_tracker.py against
 * generated/. argv[1]: a raw input file written by the bench: int32 n_legs, int32 T, then
 * n_legs x 21 float64 leg models, T x 3 n_legs float64 readings, T x 3 n_legs int32 sensor_ok,
 * T x n_legs int32 stance, T x 3 n_legs float64 feet. argv[2] (optional, "-" for none): where
 * the first run's ns per step are written (float64, for examples/tracking.py). argv[3]
 * (optional): REPEATS, default 5.
 *
 * Raw times: the log run three times, each step timed with clock_gettime; for the run with the
 * smallest median, line 1 prints median, 99.9th percentile and maximum ns per step, the largest
 * over the steps that did the most work (a fault detected or a complete solve), the number of
 * steps that fell back to the complete solve and a checksum of the poses (so that nothing is
 * optimised away).
 *
 * The algorithm's own time, apart from OS interruptions (a kernel tick, another process): the
 * step is deterministic in (state, inputs), so each step is run REPEATS times from a copy of the
 * state before it and the fastest is kept (an interruption would have to hit every repeat).
 * Line 2: median, 99.9th percentile and maximum of those per-step minima, the worst step's kind
 * (a sum of the KIND_ bits below) and its cycle. Line 3: the most work any step did
 * (parloco_tracker_work: fits, Newton iterations, loop evaluations, isolation candidates,
 * complete solves). Line 4: the slowest per-step minimum of each kind, in the order of the bits
 * (0 when no step was of that kind). */
#define _POSIX_C_SOURCE 199309L
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "parloco_tracker.h"

static double now_ns(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return 1e9 * (double)t.tv_sec + (double)t.tv_nsec;
}

static int compare(const void *a, const void *b)
{
    const double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static int read_all(FILE *file, void *data, size_t size, size_t count)
{
    return fread(data, size, count, file) == count;
}

enum {
    KIND_ISOLATION = 1,    /* isolation candidates fitted */
    KIND_SOLVE = 2,        /* a complete solve (the first step, or a fallback) */
    KIND_DETECTION = 4,    /* a fault detected (with or without isolation) */
    KIND_READMISSION = 8,  /* a reading found faulty taken back */
    KIND_STANCE = 16,      /* the stance changed */
    KIND_COUNT = 5
};

static int step_kind(const parloco_tracker_estimate *e, const parloco_tracker_estimate *before, int n_legs)
{
    int kind = 0, k;
    kind |= e->work.candidates > 0 ? KIND_ISOLATION : 0;
    kind |= e->work.complete_solves > 0 ? KIND_SOLVE : 0;
    kind |= e->fault_detected ? KIND_DETECTION : 0;
    for (k = 0; k < 3 * n_legs; ++k) {
        kind |= (before->faulty[k] && !e->faulty[k]) ? KIND_READMISSION : 0;
    }
    for (k = 0; k < n_legs; ++k) {
        kind |= before->stance[k] != e->stance[k] ? KIND_STANCE : 0;
    }
    return kind;
}

static int bigger(int a, int b)
{
    return a > b ? a : b;
}

int main(int argc, char **argv)
{
    FILE *file;
    int header[2], n_legs, run, repeats = 5, worst_kind = 0, m;
    size_t cycles, k, n3, worst_cycle = 0;
    double *poe, *readings, *feet, *times, best_median = 1e300, best[4] = {0, 0, 0, 0}, checksum = 0.0;
    double kind_worst[KIND_COUNT] = {0, 0, 0, 0, 0}, worst = 0.0;
    int *ok, *stance, fallbacks = 0;
    parloco_tracker_work most = {0, 0, 0, 0, 0};
    static parloco_tracker_state state, saved;
    parloco_tracker_estimate estimate, before;
    if (argc < 2 || (file = fopen(argv[1], "rb")) == NULL || !read_all(file, header, sizeof(int), 2)) {
        return 1;
    }
    if (argc > 3 && (repeats = atoi(argv[3])) < 1) {
        return 1;
    }
    n_legs = header[0];
    cycles = (size_t)header[1];
    n3 = 3 * (size_t)n_legs;
    poe = malloc(sizeof(double) * 21 * (size_t)n_legs);
    readings = malloc(sizeof(double) * n3 * cycles);
    ok = malloc(sizeof(int) * n3 * cycles);
    stance = malloc(sizeof(int) * (size_t)n_legs * cycles);
    feet = malloc(sizeof(double) * n3 * cycles);
    times = malloc(sizeof(double) * cycles);
    if (!poe || !readings || !ok || !stance || !feet || !times || !read_all(file, poe, sizeof(double), 21 * (size_t)n_legs)
        || !read_all(file, readings, sizeof(double), n3 * cycles) || !read_all(file, ok, sizeof(int), n3 * cycles)
        || !read_all(file, stance, sizeof(int), (size_t)n_legs * cycles) || !read_all(file, feet, sizeof(double), n3 * cycles)) {
        return 1;
    }
    fclose(file);
    for (run = 0; run < 3; ++run) {
        int run_fallbacks = 0;
        double heavy = 0.0;
        if (parloco_tracker_init(&state, n_legs, poe, NULL, NULL, NULL) != PARLOCO_OK) {
            return 1;
        }
        for (k = 0; k < cycles; ++k) {
            const double start = now_ns();
            parloco_tracker_step(&state, readings + n3 * k, ok + n3 * k, stance + (size_t)n_legs * k, feet + n3 * k,
                                 &estimate);
            times[k] = now_ns() - start;
            run_fallbacks += estimate.complete_solve;
            if (estimate.fault_detected || estimate.complete_solve) {
                heavy = times[k] > heavy ? times[k] : heavy;
            }
            checksum += estimate.pose[3];
        }
        if (run == 0 && argc > 2 && strcmp(argv[2], "-") != 0) {
            FILE *out = fopen(argv[2], "wb");
            if (out == NULL || fwrite(times, sizeof(double), cycles, out) != cycles) {
                return 1;
            }
            fclose(out);
        }
        qsort(times, cycles, sizeof(double), compare);
        if (times[cycles / 2] < best_median) {
            best_median = times[cycles / 2];
            best[0] = times[cycles / 2];
            best[1] = times[(size_t)(0.999 * (double)(cycles - 1))];
            best[2] = times[cycles - 1];
            best[3] = heavy;
            fallbacks = run_fallbacks;
        }
    }
    /* per-step minima of REPEATS runs of each step from the same state */
    if (parloco_tracker_init(&state, n_legs, poe, NULL, NULL, NULL) != PARLOCO_OK) {
        return 1;
    }
    memset(&before, 0, sizeof before);
    for (k = 0; k < cycles; ++k) {
        double fastest = 1e300;
        int kind;
        saved = state;
        for (run = 0; run < repeats; ++run) {
            double start, elapsed;
            state = saved;
            start = now_ns();
            parloco_tracker_step(&state, readings + n3 * k, ok + n3 * k, stance + (size_t)n_legs * k, feet + n3 * k,
                                 &estimate);
            elapsed = now_ns() - start;
            fastest = elapsed < fastest ? elapsed : fastest;
        }
        times[k] = fastest;
        checksum += estimate.pose[3];
        most.fits = bigger(most.fits, estimate.work.fits);
        most.newton_iterations = bigger(most.newton_iterations, estimate.work.newton_iterations);
        most.loop_evaluations = bigger(most.loop_evaluations, estimate.work.loop_evaluations);
        most.candidates = bigger(most.candidates, estimate.work.candidates);
        most.complete_solves = bigger(most.complete_solves, estimate.work.complete_solves);
        kind = step_kind(&estimate, &before, n_legs);
        for (m = 0; m < KIND_COUNT; ++m) {
            if ((kind >> m) & 1) {
                kind_worst[m] = fastest > kind_worst[m] ? fastest : kind_worst[m];
            }
        }
        if (fastest > worst) {
            worst = fastest;
            worst_kind = kind;
            worst_cycle = k;
        }
        before = estimate;
    }
    qsort(times, cycles, sizeof(double), compare);
    printf("%.1f %.1f %.1f %.1f %d %.17g\n", best[0], best[1], best[2], best[3], fallbacks, checksum);
    printf("%.1f %.1f %.1f %d %zu\n", times[cycles / 2], times[(size_t)(0.999 * (double)(cycles - 1))],
           times[cycles - 1], worst_kind, worst_cycle);
    printf("%d %d %d %d %d\n", most.fits, most.newton_iterations, most.loop_evaluations, most.candidates,
           most.complete_solves);
    printf("%.1f %.1f %.1f %.1f %.1f\n", kind_worst[0], kind_worst[1], kind_worst[2], kind_worst[3], kind_worst[4]);
    free(poe);
    free(readings);
    free(ok);
    free(stance);
    free(feet);
    free(times);
    return 0;
}
