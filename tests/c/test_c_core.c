/* C-level checks of generated/ (run by `make c-check` under ASan/UBSan): the thesis's
 * Table 3.3 through the public C API, round trips, and bad inputs returning statuses. */
#include <math.h>
#include <stdio.h>

#include "parloco_strider.h"
#include "parloco_strider_fk.h"

#include "check.h"

static const double DEG = PARLOCO_PI / 180.0;

static void prototype_geometry(double geometry[PARLOCO_STRIDER_GEOMETRY_SIZE])
{
    int leg;
    for (leg = 0; leg < 3; ++leg) {
        double *g = geometry + 7 * leg;
        g[0] = 0.0935; g[1] = 0.0; g[2] = 0.0935; g[3] = 0.5; g[4] = 1.3; g[5] = 0.0;
        g[6] = 120.0 * DEG * leg;
    }
}

static void prototype_model(double model[PARLOCO_STRIDER_MODEL_SIZE])
{
    double geometry[PARLOCO_STRIDER_GEOMETRY_SIZE];
    prototype_geometry(geometry);
    CHECK(parloco_strider_model_init(geometry, model) == PARLOCO_OK, "prototype geometry rejected");
}

static void test_table_3_3(void)
{
    /* Tables 3.1 and 3.2 in, Table 3.3 (elbow down) out, printed to 0.001 deg. */
    const double position[3] = {0.0, 0.0, 1.6};
    const double feet[9] = {0.716, 0.0, 0.0, -0.358, 0.620, 0.0, -0.358, -0.620, 0.0};
    const double table_3_3[9] = {-10.0, 59.628, -49.243, 0.802, 34.781, -38.275,
                                 9.817, 61.252, -49.877};
    const int knee[3] = {PARLOCO_STRIDER_KNEE_DOWN, PARLOCO_STRIDER_KNEE_DOWN, PARLOCO_STRIDER_KNEE_DOWN};
    const int rotator[3] = {PARLOCO_STRIDER_ROTATOR_NORMAL, PARLOCO_STRIDER_ROTATOR_NORMAL,
                            PARLOCO_STRIDER_ROTATOR_NORMAL};
    double model[PARLOCO_STRIDER_MODEL_SIZE], pose[16], joints[9], back[9];
    int leg_status[3], k, status;
    prototype_model(model);
    parloco_strider_body_pose(10.0 * DEG, 5.0 * DEG, 0.0, position, pose);
    status = parloco_strider_inverse_displacement(model, pose, feet, knee, rotator, joints, leg_status);
    CHECK(status == PARLOCO_OK, "Table 3.3 status %s", parloco_status_name(status));
    for (k = 0; k < 9; ++k) {
        CHECK(fabs(joints[k] / DEG - table_3_3[k]) <= 0.0005 + 1e-9,
              "Table 3.3 entry %d: %.6f deg, printed %.3f", k, joints[k] / DEG, table_3_3[k]);
    }
    status = parloco_strider_feet_from_joints(model, pose, joints, back);
    CHECK(status == PARLOCO_OK, "feet_from_joints status %d", status);
    for (k = 0; k < 9; ++k) {
        CHECK(fabs(back[k] - feet[k]) < 1e-12, "round trip foot coordinate %d off by %g", k, back[k] - feet[k]);
    }
}

static void test_bad_inputs(void)
{
    const double position[3] = {0.0, 0.0, 1.6};
    double geometry[PARLOCO_STRIDER_GEOMETRY_SIZE], model[PARLOCO_STRIDER_MODEL_SIZE], pose[16], joints[3];
    double feet[3] = {0.716, 0.0, 0.0};
    int status;
    prototype_geometry(geometry);
    prototype_model(model);
    parloco_strider_body_pose(0.1, 0.2, 0.3, position, pose);

    feet[0] = NAN;
    status = parloco_strider_leg_inverse_displacement(model, 0, pose, feet, -1, 1, joints);
    CHECK(status == PARLOCO_BAD_INPUT, "NaN foot gave %d", status);
    CHECK(isnan(joints[0]), "NaN foot must give NaN joints with the status");

    feet[0] = 5.0;
    status = parloco_strider_leg_inverse_displacement(model, 0, pose, feet, -1, 1, joints);
    CHECK(status == PARLOCO_UNREACHABLE, "foot 5 m away gave %d", status);

    feet[0] = 0.716;
    status = parloco_strider_leg_inverse_displacement(model, 0, pose, feet, 0, 1, joints);
    CHECK(status == PARLOCO_BAD_INPUT, "knee 0 gave %d", status);

    status = parloco_strider_leg_inverse_displacement(NULL, 0, pose, feet, -1, 1, joints);
    CHECK(status == PARLOCO_BAD_INPUT, "NULL model gave %d", status);
    status = parloco_strider_leg_inverse_displacement(model, 3, pose, feet, -1, 1, joints);
    CHECK(status == PARLOCO_BAD_INPUT, "leg index 3 gave %d", status);

    pose[0] = 2.0; /* not a rotation */
    status = parloco_strider_leg_inverse_displacement(model, 0, pose, feet, -1, 1, joints);
    CHECK(status == PARLOCO_BAD_INPUT, "non-rigid pose gave %d", status);

    geometry[3] = 0.0; /* zero thigh */
    CHECK(parloco_strider_model_init(geometry, model) == PARLOCO_BAD_INPUT, "zero L3 accepted");
    CHECK(isnan(model[0]), "a rejected geometry must leave a NaN model");
    pose[0] = 1.0;
    status = parloco_strider_leg_inverse_displacement(model, 0, pose, feet, -1, 1, joints);
    CHECK(status == PARLOCO_BAD_INPUT, "invalid model gave %d", status);
    geometry[3] = INFINITY;
    CHECK(parloco_strider_model_init(geometry, model) == PARLOCO_BAD_INPUT, "infinite L3 accepted");
}

static void test_batch_matches_single(void)
{
    enum { N = 8 };
    const int knee[3] = {1, -1, 1};
    const int rotator[3] = {-1, 1, 1};
    double model[PARLOCO_STRIDER_MODEL_SIZE], poses[16 * N], feet[9 * N], joints[9 * N], single[9];
    int status[N], k, j;
    prototype_model(model);
    for (k = 0; k < N; ++k) {
        const double position[3] = {0.01 * k, -0.02 * k, 1.2 + 0.03 * k};
        const double q[9] = {0.1 * k, 0.6, -0.8, -0.2, 0.5 + 0.01 * k, -0.7, 0.3, 0.7, -0.9};
        parloco_strider_body_pose(0.05 * k, -0.03 * k, 0.2, position, poses + 16 * k);
        parloco_strider_feet_from_joints(model, poses + 16 * k, q, feet + 9 * k);
    }
    feet[9 * 3] = NAN; /* one bad item gets its own status, the others are unaffected */
    CHECK(parloco_strider_inverse_displacement_batch(N, model, poses, 16, feet, 9, knee, rotator,
                                                     joints, status) == PARLOCO_OK, "batch call");
    for (k = 0; k < N; ++k) {
        int single_status = parloco_strider_inverse_displacement(model, poses + 16 * k, feet + 9 * k,
                                                                 knee, rotator, single, NULL);
        CHECK(single_status == status[k], "item %d status %d vs %d", k, status[k], single_status);
        for (j = 0; j < 9 && single_status == PARLOCO_OK; ++j) {
            CHECK(single[j] == joints[9 * k + j], "item %d joint %d differs", k, j);
        }
    }
    CHECK(status[3] == PARLOCO_BAD_INPUT, "NaN item status %d", status[3]);
}

static void test_table_3_4(void)
{
    /* 2-2-2 with theta21, theta32, theta43 unsensed, from the full-precision Table 3.3 angles
     * and the rounded Table 3.2 base: 16 complex solutions, 6 real, 2 stable (Sec. 3.2). */
    const double position[3] = {0.0, 0.0, 1.6};
    const double feet[9] = {0.716, 0.0, 0.0, -0.358, 0.620, 0.0, -0.358, -0.620, 0.0};
    const int knee[3] = {-1, -1, -1}, rotator[3] = {1, 1, 1};
    const int sensed[9] = {0, 1, 1, 1, 0, 1, 1, 1, 0};
    static double poses[256], solutions[144], solution_feet[144];
    double model[PARLOCO_STRIDER_MODEL_SIZE], pose[16], joints[9], sides[3], residuals[16], closest;
    int stable[16], pose_index[16], n = 0, total = 0, n_poses = 0, consistent = 0, k, n_stable = 0, found_pose = 0, status;
    prototype_model(model);
    parloco_strider_body_pose(10.0 * DEG, 5.0 * DEG, 0.0, position, pose);
    parloco_strider_inverse_displacement(model, pose, feet, knee, rotator, joints, NULL);
    for (k = 0; k < 3; ++k) {
        const double *a = feet + 3 * k, *b = feet + 3 * ((k + 1) % 3);
        sides[k] = sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]));
    }
    status = parloco_strider_forward_displacement(model, joints, sensed, sides, 1e-6, poses, solutions,
                                                  solution_feet, residuals, stable, &n, &total, &closest,
                                                  pose_index, &n_poses, &consistent);
    CHECK(status == PARLOCO_OK && n == 6 && total == 16, "Table 3.4: status %d, %d real of %d", status, n, total);
    for (k = 0; k < n; ++k) {
        int j;
        double worst = 0.0;
        n_stable += stable[k];
        CHECK(residuals[k] < 1e-9, "solution %d residual %g", k, residuals[k]);
        for (j = 0; j < 9; ++j) {
            const double d = fabs(solutions[9 * k + j] - joints[j]);
            worst = d > worst ? d : worst;
        }
        found_pose += worst < 1e-9;
    }
    CHECK(n_stable == 2, "Table 3.4: %d stable solutions, printed 2", n_stable);
    CHECK(found_pose == 1, "Table 3.4: solution 5 (the pose) found %d times", found_pose);
    {
        const int five[9] = {1, 1, 0, 1, 1, 0, 1, 0, 0};
        const int none[9] = {1, 1, 1, 1, 1, 1, 0, 0, 0};
        const double bad_sides[3] = {1.0, 1.0, 3.0};
        CHECK(parloco_strider_forward_displacement(model, joints, five, sides, 1e-6, poses, solutions,
                                                   solution_feet, residuals, stable, &n, &total,
                                                   &closest, pose_index, &n_poses, &consistent) == PARLOCO_BAD_INPUT, "five sensed accepted");
        CHECK(parloco_strider_forward_displacement(model, joints, none, sides, 1e-6, poses, solutions,
                                                   solution_feet, residuals, stable, &n, &total,
                                                   &closest, pose_index, &n_poses, &consistent) == PARLOCO_BAD_INPUT, "a leg without sensors accepted");
        CHECK(parloco_strider_forward_displacement(model, joints, sensed, NULL, 1e-6, poses, solutions,
                                                   solution_feet, residuals, stable, &n, &total,
                                                   &closest, pose_index, &n_poses, &consistent) == PARLOCO_BAD_INPUT, "missing base accepted");
        CHECK(parloco_strider_forward_displacement(model, joints, sensed, bad_sides, 1e-6, poses, solutions,
                                                   solution_feet, residuals, stable, &n, &total,
                                                   &closest, pose_index, &n_poses, &consistent) == PARLOCO_BAD_INPUT, "non-triangle base accepted");
    }
}

int main(void)
{
    test_table_3_3();
    test_table_3_4();
    test_bad_inputs();
    test_batch_matches_single();
    if (failures) {
        printf("test_c_core: %d failure(s)\n", failures);
        return 1;
    }
    printf("test_c_core: all checks passed\n");
    return 0;
}
