/* Driver of tests/test_leg_ik_batch.py: reads one R-perp-R-par-R leg (poe 21, model 25,
 * limits 6 numbers), a count n and n targets (x y z) from standard input, and prints every
 * output of parloco_leg_rprr_ik_batch over the n targets, then of n single calls
 * parloco_leg_rprr_ik, one line per item (doubles in %a, so that the test compares bits). */
#include <stdio.h>
#include <stdlib.h>

#include "parloco_leg.h"

static void print_item(const double joints[12], const double residual[4], const int branch_status[4],
                       const int within[4], int status)
{
    int k;
    for (k = 0; k < 12; ++k) {
        printf("%a ", joints[k]);
    }
    for (k = 0; k < 4; ++k) {
        printf("%a ", residual[k]);
    }
    for (k = 0; k < 4; ++k) {
        printf("%d %d ", branch_status[k], within[k]);
    }
    printf("%d\n", status);
}

int main(void)
{
    double leg[52], *feet, *joints, *residual;
    int *branch_status, *within, *status;
    size_t n, k;
    for (k = 0; k < 52; ++k) {
        if (scanf("%lf", &leg[k]) != 1) {
            return 1;
        }
    }
    if (scanf("%zu", &n) != 1 || n == 0 || n > 100000) {
        return 1;
    }
    feet = malloc(3 * n * sizeof *feet);
    joints = malloc(12 * n * sizeof *joints);
    residual = malloc(4 * n * sizeof *residual);
    branch_status = malloc(4 * n * sizeof *branch_status);
    within = malloc(4 * n * sizeof *within);
    status = malloc(n * sizeof *status);
    if (feet == NULL || joints == NULL || residual == NULL || branch_status == NULL || within == NULL
        || status == NULL) {
        return 1;
    }
    for (k = 0; k < 3 * n; ++k) {
        if (scanf("%lf", &feet[k]) != 1) {
            return 1;
        }
    }
    parloco_leg_rprr_ik_batch(n, leg, leg + 21, leg + 46, feet, joints, residual, branch_status, within, status);
    for (k = 0; k < n; ++k) {
        print_item(joints + 12 * k, residual + 4 * k, branch_status + 4 * k, within + 4 * k, status[k]);
    }
    for (k = 0; k < n; ++k) {
        double one_joints[12], one_residual[4];
        int one_status[4], one_within[4];
        const int result = parloco_leg_rprr_ik(leg, leg + 21, leg + 46, feet + 3 * k, one_joints, one_residual,
                                               one_status, one_within);
        print_item(one_joints, one_residual, one_status, one_within, result);
    }
    free(feet);
    free(joints);
    free(residual);
    free(branch_status);
    free(within);
    free(status);
    return 0;
}
