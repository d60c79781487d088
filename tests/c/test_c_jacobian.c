/* C-level checks of parloco_strider_jacobian (run by `make c-check` under ASan/UBSan, built
 * from generated/ alone): screw reciprocity, the J_q closed forms, twist <-> rate round trips
 * in both frames, the conditioning check at a known singularity (Fig. 5.23), statuses for
 * singular and bad inputs, and batches equal to single calls. */
#include <math.h>
#include <stdio.h>

#include "parloco_strider.h"
#include "parloco_strider_jacobian.h"

#include "check.h"

static const double DEG = PARLOCO_PI / 180.0;
static const int ALL[9] = {1, 1, 1, 1, 1, 1, 1, 1, 1};
static const int FLEXURE_AND_KNEE[9] = {0, 1, 1, 0, 1, 1, 0, 1, 1};
static const double GENERIC[9] = {0.1, 0.6, -0.8, -0.2, 0.5, -0.7, 0.3, 0.7, -0.9};
/* Fig. 5.23: every rotator at 0, so the three leg planes share the body z axis. */
static const double STANCE[9] = {0.0, 1.1, -1.8, 0.0, 0.9, -1.7, 0.0, 1.0, -1.6};

static void model_with(double l3, double l4, double model[PARLOCO_STRIDER_MODEL_SIZE])
{
    double geometry[PARLOCO_STRIDER_GEOMETRY_SIZE];
    int leg;
    for (leg = 0; leg < 3; ++leg) {
        double *g = geometry + 7 * leg;
        g[0] = 0.0935; g[1] = 0.0; g[2] = 0.0935; g[3] = l3; g[4] = l4; g[5] = 0.0;
        g[6] = 120.0 * DEG * leg;
    }
    CHECK(parloco_strider_model_init(geometry, model) == PARLOCO_OK, "geometry rejected");
}

static double dot6(const double *a, const double *b)
{
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3] + a[4] * b[4] + a[5] * b[5];
}

static void test_reciprocity_and_closed_forms(void)
{
    double model[PARLOCO_STRIDER_MODEL_SIZE], J_x[54], J_q[9], screws[36];
    int leg, k, j;
    model_with(0.5, 1.3, model);
    CHECK(parloco_strider_jacobians(model, GENERIC, J_x, J_q) == PARLOCO_OK, "jacobians");
    for (leg = 0; leg < 3; ++leg) {
        const double th3 = GENERIC[3 * leg + 1], th4 = GENERIC[3 * leg + 2];
        const double closed[3] = {-0.5 * cos(th3) - 1.3 * cos(th3 + th4), 0.5 * sin(th4),
                                  -0.5 * 1.3 * sin(th4) / sqrt(0.25 + 1.69 + 1.3 * cos(th4))};
        parloco_strider_jacobian_leg_joint_screws(model + PARLOCO_STRIDER_LEG_MODEL_SIZE * leg,
                                                  GENERIC + 3 * leg, screws);
        for (k = 0; k < 3; ++k) {
            CHECK(fabs(J_q[3 * leg + k] - closed[k]) < 1e-14, "leg %d J_q[%d] = %.17g vs %.17g",
                  leg + 1, k, J_q[3 * leg + k], closed[k]);
            for (j = 0; j < 6; ++j) {
                const double product = dot6(J_x + 6 * (3 * leg + k), screws + 6 * j);
                const double expected = j == k ? J_q[3 * leg + k] : 0.0;
                CHECK(fabs(product - expected) < 1e-12, "leg %d: $r%d . $%d = %g", leg + 1, k + 1,
                      j + 1, product);
            }
        }
    }
}

static void test_round_trips(void)
{
    const double twist[6] = {0.1, -0.2, 0.05, 0.3, 0.1, -0.2};
    const double position[3] = {0.1, -0.05, 1.4};
    double model[PARLOCO_STRIDER_MODEL_SIZE], rates[9], foot[9], back[6], pose[16], residual;
    int j;
    model_with(0.5, 1.3, model);
    CHECK(parloco_strider_joint_rates(model, GENERIC, twist, NULL, rates, foot) == PARLOCO_OK, "rates");
    CHECK(parloco_strider_body_twist(model, GENERIC, ALL, rates, NULL, back, &residual) == PARLOCO_OK,
          "twist from nine rates");
    for (j = 0; j < 6; ++j) {
        CHECK(fabs(back[j] - twist[j]) < 1e-12, "nine-rate twist[%d] off by %g", j, back[j] - twist[j]);
    }
    CHECK(residual < 1e-12, "consistent rates gave residual %g", residual);
    rates[0] = NAN; /* an inactive entry is not read */
    CHECK(parloco_strider_body_twist(model, GENERIC, FLEXURE_AND_KNEE, rates, NULL, back, NULL)
          == PARLOCO_OK, "twist from six rates");
    for (j = 0; j < 6; ++j) {
        CHECK(fabs(back[j] - twist[j]) < 1e-12, "six-rate twist[%d] off by %g", j, back[j] - twist[j]);
    }
    parloco_strider_body_pose(0.2, -0.1, 0.7, position, pose);
    CHECK(parloco_strider_joint_rates(model, GENERIC, twist, pose, rates, NULL) == PARLOCO_OK,
          "global rates");
    CHECK(parloco_strider_body_twist(model, GENERIC, ALL, rates, pose, back, NULL) == PARLOCO_OK,
          "global twist");
    for (j = 0; j < 6; ++j) {
        CHECK(fabs(back[j] - twist[j]) < 1e-12, "global twist[%d] off by %g", j, back[j] - twist[j]);
    }
}

static void test_singular_statuses(void)
{
    const double straight[9] = {0.1, 0.5, 0.0, -0.2, 0.5, -0.7, 0.3, 0.7, -0.9};
    const double folded[9] = {0.1, 0.5, PARLOCO_PI, -0.2, 0.5, -0.7, 0.3, 0.7, -0.9};
    const double twist[6] = {0.1, 0.0, 0.0, 0.0, 0.2, 0.0};
    int with_rotator[9] = {0, 1, 1, 0, 1, 1, 0, 1, 1};
    double model[PARLOCO_STRIDER_MODEL_SIZE], report[PARLOCO_STRIDER_CONDITIONING_SIZE];
    double rates[9], back[6], J_x[54], J_q[9];
    int status, k;
    model_with(0.5, 1.3, model);
    status = parloco_strider_jacobian_conditioning(model, STANCE, FLEXURE_AND_KNEE,
                                                   PARLOCO_STRIDER_RANK_TOLERANCE, report);
    CHECK(status == PARLOCO_SINGULAR, "Fig. 5.23 conditioning status %d", status);
    CHECK(report[0] < 1e-14 && report[2] < 1e-14, "Fig. 5.23 sigma_min %g", report[0]);
    with_rotator[0] = 1;
    status = parloco_strider_jacobian_conditioning(model, STANCE, with_rotator, 1e-3, report);
    CHECK(status == PARLOCO_OK && report[2] > 1e-3, "one rotator more: status %d, 1/cond %g", status,
          report[2]);
    CHECK(parloco_strider_body_twist(model, STANCE, FLEXURE_AND_KNEE, GENERIC, NULL, back, NULL)
          == PARLOCO_SINGULAR && isnan(back[0]), "forward-singular twist must be NaN with SINGULAR");
    status = parloco_strider_joint_rates(model, straight, twist, NULL, rates, NULL);
    CHECK(status == PARLOCO_SINGULAR, "straight knee rates status %d", status);
    CHECK(isfinite(rates[0]) && isnan(rates[1]) && isnan(rates[2]) && isfinite(rates[3]),
          "only the straight leg's flexure and knee rates are NaN");
    status = parloco_strider_jacobian_conditioning(model, straight, ALL, 1e-9, report);
    CHECK(status == PARLOCO_SINGULAR && report[3] < 1e-15, "straight knee jq_min %g", report[3]);
    model_with(0.9, 0.9, model); /* L3 = L4: theta4 = pi puts the foot on the flexure joint */
    status = parloco_strider_jacobians(model, folded, J_x, J_q);
    CHECK(status == PARLOCO_SINGULAR, "foot at the hip: status %d", status);
    for (k = 0; k < 54; ++k) { /* leg 1's knee row (entries 12-17) alone is undefined */
        CHECK(isfinite(J_x[k]) == !(k >= 12 && k < 18), "J_x entry %d: %g", k, J_x[k]);
    }
}

static void test_bad_inputs(void)
{
    double model[PARLOCO_STRIDER_MODEL_SIZE], bad_model[PARLOCO_STRIDER_MODEL_SIZE] = {0};
    double joints[9], J_x[54], J_q[9], rates[9], twist[6] = {0}, report[4], pose[16];
    int five[9] = {1, 1, 1, 1, 1, 0, 0, 0, 0}, two[9] = {2, 1, 1, 1, 1, 1, 0, 0, 0};
    const double position[3] = {0.0, 0.0, 1.0};
    int k;
    model_with(0.5, 1.3, model);
    for (k = 0; k < 9; ++k) {
        joints[k] = GENERIC[k];
    }
    joints[4] = NAN;
    CHECK(parloco_strider_jacobians(model, joints, J_x, J_q) == PARLOCO_BAD_INPUT, "NaN joints");
    CHECK(isnan(J_x[0]) && isnan(J_q[8]), "NaN joints must give NaN outputs");
    CHECK(parloco_strider_jacobians(bad_model, GENERIC, J_x, J_q) == PARLOCO_BAD_INPUT, "bad model");
    CHECK(parloco_strider_jacobians(NULL, GENERIC, J_x, J_q) == PARLOCO_BAD_INPUT, "NULL model");
    CHECK(parloco_strider_jacobians(model, GENERIC, NULL, J_q) == PARLOCO_BAD_INPUT, "NULL J_x");
    CHECK(parloco_strider_jacobian_conditioning(model, GENERIC, five, 1e-9, report) == PARLOCO_BAD_INPUT,
          "five active joints");
    CHECK(parloco_strider_jacobian_conditioning(model, GENERIC, two, 1e-9, report) == PARLOCO_BAD_INPUT,
          "mask entry 2");
    CHECK(parloco_strider_jacobian_conditioning(model, GENERIC, ALL, -1.0, report) == PARLOCO_BAD_INPUT,
          "negative tolerance");
    CHECK(parloco_strider_body_twist(model, GENERIC, five, GENERIC, NULL, twist, NULL) == PARLOCO_BAD_INPUT,
          "body twist with five active joints");
    twist[2] = INFINITY;
    CHECK(parloco_strider_joint_rates(model, GENERIC, twist, NULL, rates, NULL) == PARLOCO_BAD_INPUT,
          "infinite twist");
    twist[2] = 0.0;
    parloco_strider_body_pose(0.0, 0.0, 0.0, position, pose);
    pose[0] = 2.0;
    CHECK(parloco_strider_joint_rates(model, GENERIC, twist, pose, rates, NULL) == PARLOCO_BAD_INPUT,
          "non-rigid pose");
}

static void test_batches_match_single_calls(void)
{
    enum { N = 5 };
    double model[PARLOCO_STRIDER_MODEL_SIZE], joints[9 * N], J_x[54 * N], J_q[9 * N], one_x[54], one_q[9];
    double twists[6 * N], rates[9 * N], one_rates[9], back[6 * N], residual[N], report[4 * N];
    int status[N], rate_status[N], twist_status[N], report_status[N], k, j;
    model_with(0.5, 1.3, model);
    for (k = 0; k < N; ++k) {
        for (j = 0; j < 9; ++j) {
            joints[9 * k + j] = GENERIC[j] + 0.05 * k * (j % 3 == 0 ? 1.0 : -1.0);
        }
        for (j = 0; j < 6; ++j) {
            twists[6 * k + j] = 0.1 * (j + 1) - 0.03 * k;
        }
    }
    joints[9 * 2 + 5] = NAN;
    CHECK(parloco_strider_jacobians_batch(N, model, joints, 9, J_x, J_q, status) == PARLOCO_OK, "batch");
    CHECK(parloco_strider_joint_rates_batch(N, model, joints, 9, twists, 6, NULL, 0, rates, NULL,
                                            rate_status) == PARLOCO_OK, "rates batch");
    CHECK(parloco_strider_body_twist_batch(N, model, joints, 9, ALL, rates, 9, NULL, 0, back, residual,
                                           twist_status) == PARLOCO_OK, "twist batch");
    CHECK(parloco_strider_jacobian_conditioning_batch(N, model, joints, 9, ALL, 1e-9, report,
                                                      report_status) == PARLOCO_OK, "conditioning batch");
    for (k = 0; k < N; ++k) {
        const int single = parloco_strider_jacobians(model, joints + 9 * k, one_x, one_q);
        CHECK(single == status[k], "item %d status %d vs %d", k, status[k], single);
        if (k == 2) {
            CHECK(status[k] == PARLOCO_BAD_INPUT && rate_status[k] == PARLOCO_BAD_INPUT
                  && twist_status[k] == PARLOCO_BAD_INPUT && report_status[k] == PARLOCO_BAD_INPUT,
                  "the NaN item must be BAD_INPUT everywhere");
            continue;
        }
        for (j = 0; j < 54; ++j) {
            CHECK(one_x[j] == J_x[54 * k + j], "item %d J_x[%d] differs", k, j);
        }
        parloco_strider_joint_rates(model, joints + 9 * k, twists + 6 * k, NULL, one_rates, NULL);
        for (j = 0; j < 9; ++j) {
            CHECK(one_rates[j] == rates[9 * k + j], "item %d rate %d differs", k, j);
        }
        for (j = 0; j < 6; ++j) {
            CHECK(fabs(back[6 * k + j] - twists[6 * k + j]) < 1e-12, "item %d twist %d", k, j);
        }
    }
}

int main(void)
{
    test_reciprocity_and_closed_forms();
    test_round_trips();
    test_singular_statuses();
    test_bad_inputs();
    test_batches_match_single_calls();
    if (failures) {
        printf("test_c_jacobian: %d failure(s)\n", failures);
        return 1;
    }
    printf("test_c_jacobian: all checks passed\n");
    return 0;
}
