/*
 * example_embed.c: embedding generated/ in a C program (see docs/c_api.md).
 *
 *   make -C generated
 *   cc -std=c99 -Igenerated docs/example_embed.c generated/libparloco.a -lm -o example_embed
 *   ./example_embed
 *
 * 1. STriDER: validate the prototype's geometry into a model (parloco_strider_model_init).
 * 2. Inverse displacement for the body pose of Table 3.1 and the feet of Table 3.2: the
 *    joint angles of Table 3.3 (knee down).
 * 3. Forward displacement, sensing case 2-2-2 (theta21, theta32, theta43 unsensed), from
 *    those joints and the base triangle: the six real solutions of Table 3.4 (16 complex),
 *    in the solver's order; two are stable, one of them the pose of step 2.
 * 4. IMPASS forward kinematics of Eq. 9.12 (parallel contact, theta = 0.5, d1 = 14, d2 = 10 in).
 *
 * Exits 0 when every step returned PARLOCO_OK and the numbers are the thesis's.
 */
#include <math.h>
#include <stdio.h>

#include "parloco_impass.h"
#include "parloco_strider.h"
#include "parloco_strider_fk.h"

#define DEG(x) ((x) * 180.0 / PARLOCO_PI)
#define RAD(x) ((x) * PARLOCO_PI / 180.0)

int main(void)
{
    /* ---- 1. Geometry -> model (metres, radians); per leg L0, L1, L2, L3, L4, theta1, psi. */
    double geometry[PARLOCO_STRIDER_GEOMETRY_SIZE];
    double model[PARLOCO_STRIDER_MODEL_SIZE];
    int leg, k, status, failures = 0;
    for (leg = 0; leg < PARLOCO_STRIDER_LEGS; ++leg) {
        double *g = geometry + PARLOCO_STRIDER_LEG_GEOMETRY_SIZE * leg;
        g[0] = 0.0935; g[1] = 0.0; g[2] = 0.0935; g[3] = 0.5; g[4] = 1.3; g[5] = 0.0;
        g[6] = RAD(120.0 * leg);
    }
    status = parloco_strider_model_init(geometry, model);
    if (status != PARLOCO_OK) {
        fprintf(stderr, "model_init: %s\n", parloco_status_name(status));
        return 1;
    }

    /* ---- 2. Inverse displacement (Eqs. 2.1-2.8), Tables 3.1 and 3.2 -> Table 3.3. */
    const double position[3] = {0.0, 0.0, 1.6};
    const double feet[9] = {0.716, 0.0, 0.0, -0.358, 0.620, 0.0, -0.358, -0.620, 0.0};
    const double table_3_3[9] = {-10.0, 59.628, -49.243, 0.802, 34.781, -38.275,
                                 9.817, 61.252, -49.877};
    const int knee[3] = {PARLOCO_STRIDER_KNEE_DOWN, PARLOCO_STRIDER_KNEE_DOWN,
                         PARLOCO_STRIDER_KNEE_DOWN};
    const int rotator[3] = {PARLOCO_STRIDER_ROTATOR_NORMAL, PARLOCO_STRIDER_ROTATOR_NORMAL,
                            PARLOCO_STRIDER_ROTATOR_NORMAL};
    double o_T_b[16], joints[9];
    int leg_status[3];
    parloco_strider_body_pose(RAD(10.0), RAD(5.0), 0.0, position, o_T_b);
    status = parloco_strider_inverse_displacement(model, o_T_b, feet, knee, rotator, joints,
                                                  leg_status);
    printf("inverse displacement: %s\n", parloco_status_name(status));
    if (status != PARLOCO_OK) {
        return 1;
    }
    printf("  leg  theta2 [deg]  theta3 [deg]  theta4 [deg]   (Table 3.3)\n");
    for (leg = 0; leg < 3; ++leg) {
        printf("  %d   %12.3f  %12.3f  %12.3f\n", leg + 1, DEG(joints[3 * leg]),
               DEG(joints[3 * leg + 1]), DEG(joints[3 * leg + 2]));
    }
    for (k = 0; k < 9; ++k) {
        if (fabs(DEG(joints[k]) - table_3_3[k]) > 0.0005) {
            fprintf(stderr, "joint %d: %.4f deg, Table 3.3 prints %.3f\n", k, DEG(joints[k]),
                    table_3_3[k]);
            ++failures;
        }
    }

    /* ---- 3. Forward displacement, 2-2-2 (Sec. 2.3.5, Eqs. 2.12-2.17) -> Table 3.4. */
    const int sensed[9] = {0, 1, 1, 1, 0, 1, 1, 1, 0};
    double base_sides[3];
    for (leg = 0; leg < 3; ++leg) {
        const double *a = feet + 3 * leg, *b = feet + 3 * ((leg + 1) % 3);
        base_sides[leg] = sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) +
                               (a[2] - b[2]) * (a[2] - b[2]));
    }
    double poses[16 * PARLOCO_STRIDER_MAX_FK_SOLUTIONS];
    double solution_joints[9 * PARLOCO_STRIDER_MAX_FK_SOLUTIONS];
    double solution_feet[9 * PARLOCO_STRIDER_MAX_FK_SOLUTIONS];
    double residuals[PARLOCO_STRIDER_MAX_FK_SOLUTIONS];
    int stable[PARLOCO_STRIDER_MAX_FK_SOLUTIONS];
    int pose_index[PARLOCO_STRIDER_MAX_FK_SOLUTIONS];
    int n_solutions = 0, n_total = 0, n_poses = 0, consistent = 0;
    double closest = 0.0;
    /* The thesis-form solver (Sec. 2.3 on the Table 1.2 model). strider.forward_displacement runs
     * the general parloco_stance_forward_displacement on STriDER's product-of-exponentials legs,
     * which the tests hold equal to this one; either builds from this folder. */
    status = parloco_strider_forward_displacement(model, joints, sensed, base_sides, 1e-6, poses,
                                                  solution_joints, solution_feet, residuals,
                                                  stable, &n_solutions, &n_total, &closest, pose_index,
                                                  &n_poses, &consistent);
    printf("forward displacement 2-2-2: %s, %d real of %d solutions\n",
           parloco_status_name(status), n_solutions, n_total);
    if (status != PARLOCO_OK) {
        return 1;
    }
    printf("  sol  theta21 [deg]  theta32 [deg]  theta43 [deg]  stable  residual [m]\n");
    for (k = 0; k < n_solutions; ++k) {
        const double *q = solution_joints + 9 * k;
        printf("  %d   %13.3f  %13.3f  %13.3f  %6s  %.1e\n", k + 1, DEG(q[0]), DEG(q[4]),
               DEG(q[8]), stable[k] ? "yes" : "no", residuals[k]);
    }
    if (n_solutions != 6 || n_total != 16) {
        fprintf(stderr, "Table 3.4 has 6 real solutions of 16\n");
        ++failures;
    }

    /* ---- 4. IMPASS forward kinematics (Eqs. 9.1-9.8) -> Eq. 9.12 (inches, radians). */
    const double impass_geometry[PARLOCO_IMPASS_GEOMETRY_SIZE] = {16.0, 0.0, -35.0, 14.0, 21.0,
                                                                  23.5};
    const double impass_joints[3] = {0.5, 14.0, 10.0};
    double impass_pose[32], tail_contact[6], virtual_joints[6];
    status = parloco_impass_forward_kinematics(impass_geometry, PARLOCO_IMPASS_PARALLEL,
                                               impass_joints, impass_pose, tail_contact,
                                               virtual_joints, NULL);
    printf("IMPASS forward kinematics: %s\n  H_O^B (Eq. 9.12) =\n", parloco_status_name(status));
    if (status != PARLOCO_OK) {
        return 1;
    }
    for (k = 0; k < 3; ++k) {
        printf("  %8.3f %8.3f %8.3f %8.3f\n", impass_pose[4 * k], impass_pose[4 * k + 1],
               impass_pose[4 * k + 2], impass_pose[4 * k + 3]);
    }
    printf("  tail contact P3 in the body frame: (%.3f, %.3f, %.3f)\n", tail_contact[0],
           tail_contact[1], tail_contact[2]);
    if (fabs(impass_pose[3] - 5.336) > 0.0005 || fabs(impass_pose[7] - 4.438) > 0.0005) {
        fprintf(stderr, "Eq. 9.12 prints B = (5.336, 4.438, ...)\n");
        ++failures;
    }
    return failures == 0 ? 0 : 1;
}
