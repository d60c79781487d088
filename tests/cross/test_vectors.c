/* The C test vectors of tests/cross/vectors.py, recomputed on the target and compared with
 * the x86-64 results: every status equal, every value within PV_TOLERANCE * max(1, |x86|)
 * (NaN where x86 had NaN). Built by `make cross` for each cross compiler and run under
 * qemu-user; prints the number of values compared and the worst deviation. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "parloco_common.h"
#include "parloco_impass.h"
#include "parloco_roots.h"
#include "parloco_strider.h"
#include "parloco_stance.h"
#include "parloco_strider_jacobian.h"
#include "parloco_vectors.h"

#define PV_TOLERANCE 1e-12

static long compared = 0;
static int failures = 0;
static double worst = 0.0;
static const char *worst_where = "-";

static void same_status(const char *what, int index, int got, int want)
{
    if (got != want) {
        printf("FAIL %s[%d]: status %d, x86 %d\n", what, index, got, want);
        ++failures;
    }
}

static void close_values(const char *what, int index, const double *got, const double *want, int n)
{
    int k;
    for (k = 0; k < n; ++k) {
        double deviation;
        ++compared;
        if (isnan(want[k]) || isnan(got[k])) {
            if (!(isnan(want[k]) && isnan(got[k]))) {
                printf("FAIL %s[%d][%d]: %.17g, x86 %.17g\n", what, index, k, got[k], want[k]);
                ++failures;
            }
            continue;
        }
        deviation = fabs(got[k] - want[k]) / (fabs(want[k]) > 1.0 ? fabs(want[k]) : 1.0);
        if (deviation > worst) {
            worst = deviation;
            worst_where = what;
        }
        if (!(deviation <= PV_TOLERANCE)) {
            printf("FAIL %s[%d][%d]: %.17g, x86 %.17g (deviation %.2e)\n", what, index, k, got[k], want[k],
                   deviation);
            ++failures;
        }
    }
}

static void check_models(void)
{
    double model[PARLOCO_STRIDER_MODEL_SIZE];
    int g;
    for (g = 0; g < PV_GEOMETRIES; ++g) {
        same_status("model_init", g, parloco_strider_model_init(pv_geometry + 21 * g, model), PARLOCO_OK);
        close_values("model", g, model, pv_model + 34 * g, 34);
    }
}

static void check_poses_ik_feet(void)
{
    double out[80], joints[9];
    int k, legs[3];
    for (k = 0; k < PV_POSES; ++k) {
        parloco_strider_body_pose(pv_rpy[3 * k], pv_rpy[3 * k + 1], pv_rpy[3 * k + 2], pv_position + 3 * k, out);
        close_values("body_pose", k, out, pv_body_pose + 16 * k, 16);
    }
    for (k = 0; k < PV_IK; ++k) {
        const int status = parloco_strider_inverse_displacement(
            pv_model + 34 * pv_ik_model[k], pv_ik_pose + 16 * k, pv_ik_feet + 9 * k, pv_ik_knee + 3 * k,
            pv_ik_rotator + 3 * k, joints, legs);
        same_status("inverse_displacement", k, status, pv_ik_status[k]);
        same_status("inverse_displacement leg 1", k, legs[0], pv_ik_leg_status[3 * k]);
        same_status("inverse_displacement leg 2", k, legs[1], pv_ik_leg_status[3 * k + 1]);
        same_status("inverse_displacement leg 3", k, legs[2], pv_ik_leg_status[3 * k + 2]);
        close_values("inverse_displacement", k, joints, pv_ik_joints + 9 * k, 9);
    }
    for (k = 0; k < PV_FJ; ++k) {
        int leg;
        same_status("feet_from_joints", k,
                    parloco_strider_feet_from_joints(pv_model + 34, pv_fj_pose + 16 * k, pv_fj_joints + 9 * k, out),
                    PARLOCO_OK);
        close_values("feet_from_joints", k, out, pv_fj_feet + 9 * k, 9);
        for (leg = 0; leg < 3; ++leg) {
            parloco_strider_leg_frames(pv_model + 34 + PARLOCO_STRIDER_LEG_MODEL_SIZE * leg,
                                       pv_fj_joints + 9 * k + 3 * leg, out);
            close_values("leg_frames", 3 * k + leg, out, pv_frames + 240 * k + 80 * leg, 80);
        }
    }
}

static void check_fk(void)
{
    static double poses[256], solutions[144], feet[144];
    double residuals[16], closest;
    int stable[16], pose_index[16], n, total, n_poses, consistent, k;
    for (k = 0; k < PV_FK; ++k) {
        const int status = parloco_stance_forward_displacement(
            pv_fk_poe, pv_fk_joints + 9 * k, pv_fk_mask + 9 * k, pv_fk_sides + 3 * k, NULL, 1e-6, poses,
            solutions, feet, residuals, stable, &n, &total, &closest, pose_index, &n_poses, &consistent);
        int s;
        same_status("forward_displacement", k, status, pv_fk_status[k]);
        same_status("forward_displacement n", k, n, pv_fk_n[k]);
        same_status("forward_displacement total", k, total, pv_fk_total[k]);
        if (n != pv_fk_n[k]) {
            continue;
        }
        close_values("fk poses", k, poses, pv_fk_poses + 256 * k, 16 * n);
        close_values("fk joints", k, solutions, pv_fk_solutions + 144 * k, 9 * n);
        close_values("fk feet", k, feet, pv_fk_feet + 144 * k, 9 * n);
        for (s = 0; s < n; ++s) {
            same_status("fk stable", 16 * k + s, stable[s], pv_fk_stable[16 * k + s]);
        }
        /* rounding-level values (1e-16 m): close_values compares them absolutely */
        close_values("fk residuals", k, residuals, pv_fk_residuals + 16 * k, n);
    }
    {
        const int unsensed[3] = {0, 1, 2};
        double coefficients[17], scale = 0.0, scaled[17], want[17];
        same_status("fk_polynomial", 0,
                    parloco_stance_fk_polynomial(pv_fk_poe, pv_poly_joints, unsensed, pv_poly_sides, 0.3,
                                                 coefficients),
                    PARLOCO_OK);
        for (k = 0; k < 17; ++k) {
            scale = fabs(pv_poly[k]) > scale ? fabs(pv_poly[k]) : scale;
        }
        for (k = 0; k < 17; ++k) { /* relative to the largest coefficient */
            scaled[k] = coefficients[k] / scale;
            want[k] = pv_poly[k] / scale;
        }
        close_values("fk_polynomial", 0, scaled, want, 17);
    }
}

static void check_jacobians(void)
{
    double J_x[54], J_q[9], report[4], rates[9], foot[9], twist[6], residual;
    int k;
    for (k = 0; k < PV_JAC; ++k) {
        const double *q = pv_jac_joints + 9 * k;
        same_status("jacobians", k, parloco_strider_jacobians(pv_model, q, J_x, J_q), PARLOCO_OK);
        close_values("J_x", k, J_x, pv_jx + 54 * k, 54);
        close_values("J_q", k, J_q, pv_jq + 9 * k, 9);
        same_status("conditioning", k, parloco_strider_jacobian_conditioning(pv_model, q, pv_active, 1e-9, report),
                    pv_cond_status[k]);
        close_values("conditioning", k, report, pv_cond + 4 * k, 4);
        same_status("joint_rates", k,
                    parloco_strider_joint_rates(pv_model, q, pv_twists + 6 * k, pv_fj_pose, rates, foot),
                    pv_rates_status[k]);
        close_values("joint_rates", k, rates, pv_rates + 9 * k, 9);
        close_values("foot_rates", k, foot, pv_foot_rates + 9 * k, 9);
        {
            double rate_in[9];
            int j;
            for (j = 0; j < 9; ++j) {
                rate_in[j] = isnan(pv_rates[9 * k + j]) ? 0.0 : pv_rates[9 * k + j];
            }
            same_status("body_twist", k,
                        parloco_strider_body_twist(pv_model, q, pv_active, rate_in, NULL, twist, &residual),
                        pv_bt_status[k]);
        }
        close_values("body_twist", k, twist, pv_bt + 6 * k, 6);
        close_values("body_twist residual", k, &residual, pv_bt_residual + k, 1); /* absolute */
    }
}

static void check_roots_atan2(void)
{
    double re[16], im[16], value;
    int k, n;
    for (k = 0; k < PV_ROOTS; ++k) {
        same_status("poly_roots", k, parloco_poly_roots(pv_roots_degree[k], pv_roots_coeffs + 17 * k, re, im, &n),
                    PARLOCO_OK);
        same_status("poly_roots n", k, n, pv_roots_n[k]);
        if (n == pv_roots_n[k]) {
            close_values("roots re", k, re, pv_roots_re + 16 * k, n);
            close_values("roots im", k, im, pv_roots_im + 16 * k, n);
        }
    }
    for (k = 0; k < PV_ATAN2; ++k) {
        value = parloco_atan2(pv_atan2_in[2 * k], pv_atan2_in[2 * k + 1]);
        close_values("atan2", k, &value, pv_atan2_out + k, 1);
    }
}

static void check_impass(void)
{
    static double vj[24], joints[24], poses[128], tails[24];
    double pose[32], tail[6], virtual_joints[6];
    int k, flags[8], count;
    for (k = 0; k < PV_IFK; ++k) {
        same_status("impass fk", k,
                    parloco_impass_forward_kinematics(pv_impass_geometry, pv_ifk_contact[k], pv_ifk_joints + 3 * k,
                                                      pose, tail, virtual_joints, NULL),
                    pv_ifk_status[k]);
        close_values("impass fk pose", k, pose, pv_ifk_pose + 32 * k, 32);
        close_values("impass fk tail", k, tail, pv_ifk_tail + 6 * k, 6);
        close_values("impass fk virtual", k, virtual_joints, pv_ifk_virtual + 6 * k, 6);
    }
    for (k = 0; k < PV_IIK; ++k) {
        same_status("impass ik", k,
                    parloco_impass_inverse_kinematics(pv_impass_geometry, pv_iik_contact[k], pv_iik_topology[k],
                                                      pv_iik_pair[k], pv_iik_targets + 2 * k, vj, joints, poses,
                                                      tails, flags, &count),
                    pv_iik_status[k]);
        same_status("impass ik count", k, count, pv_iik_count[k]);
        if (count == pv_iik_count[k]) {
            close_values("impass ik joints", k, joints, pv_iik_joints + 24 * k, 3 * count);
            close_values("impass ik poses", k, poses, pv_iik_pose + 128 * k, 16 * count);
        }
    }
}

int main(void)
{
    check_models();
    check_poses_ik_feet();
    check_fk();
    check_jacobians();
    check_roots_atan2();
    check_impass();
    printf("test_vectors: %ld values compared with the x86-64 results, worst deviation %.2e (%s), "
           "%d failure(s)\n", compared, worst, worst_where, failures);
    return failures ? 1 : 0;
}
