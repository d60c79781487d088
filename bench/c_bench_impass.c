/* C-loop benchmark of IMPASS forward kinematics and the reduced inverse kinematics, built by
 * bench/bench_impass.py against generated/. Prints, per line: what, ns per call. */
#define _POSIX_C_SOURCE 199309L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include "parloco_impass.h"

enum { CONFIGS = 256, PAIRS = 6 };

static const double GEOMETRY[PARLOCO_IMPASS_GEOMETRY_SIZE] = {16.0, 0.0, -35.0, 14.0, 21.0, 23.5};
/* Index of h_ij in a row-major 4x4 pose, per target pair. */
static const int ENTRY[PAIRS][2] = {{3, 7}, {3, 11}, {7, 11}, {1, 5}, {1, 9}, {5, 9}};

static double now_seconds(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

static double checksum = 0.0;

static void bench(int contact, long repeats)
{
    static double joints[CONFIGS][3], targets[PAIRS][CONFIGS][2], topology[CONFIGS];
    double pose[32], tail[6], virtual_joints[6], tips[6];
    double v[24], q[24], p[128], t[24];
    int flags[8], count, k, pair, trial;
    double best_fk = 1e30, best_ik[PAIRS];
    const char *name = contact == PARLOCO_IMPASS_PARALLEL ? "parallel" : "skew";
    for (k = 0; k < CONFIGS; ++k) {
        joints[k][0] = -0.8 + 1.6 * k / CONFIGS;
        joints[k][1] = 14.0 + 0.01 * k;
        joints[k][2] = contact == PARLOCO_IMPASS_PARALLEL ? joints[k][1] - 4.0 : 10.0 - 0.005 * k;
        if (parloco_impass_forward_kinematics(GEOMETRY, contact, joints[k], pose, tail, virtual_joints,
                                              tips) != PARLOCO_OK) {
            exit(1);
        }
        topology[k] = contact == PARLOCO_IMPASS_PARALLEL
            ? joints[k][1] - joints[k][2]
            : sqrt((tips[0] - tips[3]) * (tips[0] - tips[3]) + (tips[1] - tips[4]) * (tips[1] - tips[4])
                   + (tips[2] - tips[5]) * (tips[2] - tips[5]));
        for (pair = 0; pair < PAIRS; ++pair) {
            targets[pair][k][0] = pose[ENTRY[pair][0]];
            targets[pair][k][1] = pose[ENTRY[pair][1]];
        }
    }
    for (pair = 0; pair < PAIRS; ++pair) {
        best_ik[pair] = 1e30;
    }
    for (trial = 0; trial < 5; ++trial) {
        long r;
        double start = now_seconds(), ns;
        for (r = 0; r < repeats; ++r) {
            for (k = 0; k < CONFIGS; ++k) {
                parloco_impass_forward_kinematics(GEOMETRY, contact, joints[k], pose, tail, virtual_joints, NULL);
                checksum += pose[3];
            }
        }
        ns = (now_seconds() - start) * 1e9 / ((double)repeats * CONFIGS);
        best_fk = ns < best_fk ? ns : best_fk;
        for (pair = 0; pair < PAIRS; ++pair) {
            start = now_seconds();
            for (r = 0; r < repeats; ++r) {
                for (k = 0; k < CONFIGS; ++k) {
                    parloco_impass_inverse_kinematics(GEOMETRY, contact, topology[k], pair, targets[pair][k],
                                                      v, q, p, t, flags, &count);
                    checksum += q[0] + count;
                }
            }
            ns = (now_seconds() - start) * 1e9 / ((double)repeats * CONFIGS);
            best_ik[pair] = ns < best_ik[pair] ? ns : best_ik[pair];
        }
    }
    printf("fk %s %.3f\n", name, best_fk);
    for (pair = 0; pair < PAIRS; ++pair) {
        printf("ik %s %d %.3f\n", name, pair, best_ik[pair]);
    }
}

int main(int argc, char **argv)
{
    const long repeats = argc > 1 ? atol(argv[1]) : 200;
    bench(PARLOCO_IMPASS_PARALLEL, repeats);
    bench(PARLOCO_IMPASS_SKEW, repeats);
    fprintf(stderr, "checksum %.6g\n", checksum);
    return 0;
}
