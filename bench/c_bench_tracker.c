/* C timing of the tracker (parloco_tracker_step), built by bench/bench_tracker.py against
 * generated/. argv[1]: a raw input file written by the bench: int32 n_legs, int32 T, then
 * n_legs x 21 float64 leg models, T x 3 n_legs float64 readings, T x 3 n_legs int32 sensor_ok,
 * T x n_legs int32 stance, T x 3 n_legs float64 feet. Runs the log three times, each step timed
 * with clock_gettime, and prints for the run with the smallest median: median, 99.9th
 * percentile and maximum ns per step, the largest over the steps that did the most work (a fault
 * detected or a complete solve: isolation's candidate fits), the number of steps that fell back
 * to the complete solve and a checksum of the poses (so that nothing is optimised away). With
 * argv[2], the first run's ns per step are written there (float64, for examples/tracking.py). */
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

int main(int argc, char **argv)
{
    FILE *file;
    int header[2], n_legs, run;
    size_t cycles, k, n3;
    double *poe, *readings, *feet, *times, best_median = 1e300, best[4] = {0, 0, 0, 0}, checksum = 0.0;
    int *ok, *stance, fallbacks = 0;
    static parloco_tracker_state state;
    parloco_tracker_estimate estimate;
    if (argc < 2 || (file = fopen(argv[1], "rb")) == NULL || !read_all(file, header, sizeof(int), 2)) {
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
        if (run == 0 && argc > 2) {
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
    printf("%.1f %.1f %.1f %.1f %d %.17g\n", best[0], best[1], best[2], best[3], fallbacks, checksum);
    free(poe);
    free(readings);
    free(ok);
    free(stance);
    free(feet);
    free(times);
    return 0;
}
