/* C-level checks of the IMPASS part of generated/ (run by `make c-check` under ASan/UBSan):
 * Eq. 9.12 and Eq. 9.33 through the public C API, the reduced IK of Eqs. 9.27-9.28, batches
 * against single calls, and bad inputs returning statuses. */
#include <math.h>
#include <stdio.h>

#include "parloco_impass.h"

#include "check.h"

/* Table 9.1 */
static const double GEOMETRY[PARLOCO_IMPASS_GEOMETRY_SIZE] = {16.0, 0.0, -35.0, 14.0, 21.0, 23.5};
static const double PRINTED = 0.0005 + 1e-12; /* half a unit of the 3 printed decimals */

static void test_eq_9_12(void)
{
    /* Eq. 9.12 with its two errata (h21 = 0.0925 printed 0.093, h34 = 10.7626 printed
     * 10.762), and the tangent points of Sec. 9.3.1. */
    const double joints[3] = {0.5, 14.0, 10.0};
    const double expected[12] = {0.970, -0.116, -0.213, 5.336, 0.092, 0.989, -0.119, 4.438,
                                 0.224, 0.095, 0.970, 10.763};
    const double tangent[6] = {-4.709, -37.004, -6.367, 3.637, -15.124, 19.720};
    double pose[32], tail[6], virtual_joints[6], tips[6];
    int k, status = parloco_impass_forward_kinematics(GEOMETRY, PARLOCO_IMPASS_PARALLEL, joints,
                                                      pose, tail, virtual_joints, tips);
    CHECK(status == PARLOCO_OK, "Eq. 9.12 status %s", parloco_status_name(status));
    for (k = 0; k < 12; ++k) {
        CHECK(fabs(pose[k] - expected[k]) <= PRINTED, "Eq. 9.12 entry %d: %.6f vs %.3f", k,
              pose[k], expected[k]);
    }
    for (k = 0; k < 6; ++k) {
        CHECK(fabs(tail[k] - tangent[k]) <= PRINTED, "tangent point coordinate %d: %.6f", k, tail[k]);
    }
    CHECK(fabs(virtual_joints[1] - 12.0) < 1e-12 && fabs(virtual_joints[2] - 0.5) < 1e-15,
          "virtual D2, gamma: %g %g", virtual_joints[1], virtual_joints[2]);
}

static void test_eq_9_33(void)
{
    const double joints[3] = {0.1, 10.0, 10.0};
    const double printed[12] = {0.848, -0.483, -0.218, 9.434, 0.467, 0.876, -0.126, -4.109,
                                0.251, 0.005, 0.968, 7.623};
    double pose[32], tail[6], virtual_joints[6];
    int k, status = parloco_impass_forward_kinematics(GEOMETRY, PARLOCO_IMPASS_SKEW, joints, pose,
                                                      tail, virtual_joints, NULL);
    CHECK(status == PARLOCO_OK, "Eq. 9.33 status %s", parloco_status_name(status));
    for (k = 0; k < 12; ++k) {
        CHECK(fabs(pose[k] - printed[k]) <= PRINTED, "Eq. 9.33 entry %d: %.6f vs %.3f", k,
              pose[k], printed[k]);
    }
}

static void test_eqs_9_27_9_28(void)
{
    /* B_x, B_y of Eq. 9.12 (unrounded): four branches; the feasible one is Eq. 9.28.2. */
    const double joints[3] = {0.5, 14.0, 10.0};
    double pose[32], tail[6], virtual_joints[6], targets[2];
    double out_virtual[24], out_joints[24], out_pose[128], out_tail[24];
    int flags[8], count = -1, k, feasible = 0, status;
    parloco_impass_forward_kinematics(GEOMETRY, PARLOCO_IMPASS_PARALLEL, joints, pose, tail,
                                      virtual_joints, NULL);
    targets[0] = pose[3];
    targets[1] = pose[7];
    status = parloco_impass_inverse_kinematics(GEOMETRY, PARLOCO_IMPASS_PARALLEL, 4.0,
                                               PARLOCO_IMPASS_H14_H24, targets, out_virtual,
                                               out_joints, out_pose, out_tail, flags, &count);
    CHECK(status == PARLOCO_OK && count == 4, "Eq. 9.27: status %d, count %d", status, count);
    for (k = 0; k < count; ++k) {
        CHECK(fabs(out_virtual[3 * k + 1] - 12.0) < 1e-12, "Eq. 9.27.1 D2 = %.15g", out_virtual[3 * k + 1]);
        if (flags[k] == PARLOCO_IMPASS_FEASIBLE) {
            ++feasible;
            CHECK(fabs(out_joints[3 * k] - 0.5) < 1e-12 && fabs(out_joints[3 * k + 1] - 14.0) < 1e-12
                      && fabs(out_joints[3 * k + 2] - 10.0) < 1e-12,
                  "Eq. 9.28 joints %.15g %.15g %.15g", out_joints[3 * k], out_joints[3 * k + 1],
                  out_joints[3 * k + 2]);
            CHECK(fabs(out_virtual[3 * k] + 0.391) <= PRINTED, "Theta1 = %.6f", out_virtual[3 * k]);
        }
    }
    CHECK(feasible == 1, "%d feasible branches (Eq. 9.28: one)", feasible);
}

static void test_batches_match_single_calls(void)
{
    enum { M = 6 };
    double joints[3 * M], poses[32 * M], tails[6 * M], virtuals[6 * M], targets[2 * M];
    double out_virtual[24 * M], out_joints[24 * M], out_pose[128 * M], out_tail[24 * M];
    int status[M], flags[8 * M], counts[M], k, j;
    for (k = 0; k < M; ++k) {
        joints[3 * k] = -0.6 + 0.25 * k;
        joints[3 * k + 1] = 9.0 + k;
        joints[3 * k + 2] = 7.0 + 0.5 * k;
    }
    joints[3 * 2 + 1] = NAN;
    CHECK(parloco_impass_forward_kinematics_batch(M, GEOMETRY, PARLOCO_IMPASS_SKEW, joints, 3, poses,
                                                  tails, virtuals, status) == PARLOCO_OK, "FK batch");
    CHECK(status[2] == PARLOCO_BAD_INPUT && isnan(poses[32 * 2]), "NaN item: status %d", status[2]);
    for (k = 0; k < M; ++k) {
        double pose[32], tail[6], virtual_joints[6];
        const int single = parloco_impass_forward_kinematics(GEOMETRY, PARLOCO_IMPASS_SKEW, joints + 3 * k,
                                                             pose, tail, virtual_joints, NULL);
        CHECK(single == status[k], "FK item %d: status %d vs %d", k, status[k], single);
        for (j = 0; j < 32 && single == PARLOCO_OK; ++j) {
            CHECK(pose[j] == poses[32 * k + j], "FK item %d entry %d differs", k, j);
        }
        targets[2 * k] = poses[32 * k + 5];
        targets[2 * k + 1] = poses[32 * k + 9];
    }
    CHECK(parloco_impass_inverse_kinematics_batch(M, GEOMETRY, PARLOCO_IMPASS_SKEW, 20.0,
                                                  PARLOCO_IMPASS_H22_H32, targets, 2, out_virtual,
                                                  out_joints, out_pose, out_tail, flags, counts,
                                                  status) == PARLOCO_OK, "IK batch");
    for (k = 0; k < M; ++k) {
        double v[24], q[24], p[128], t[24];
        int f[8], n = -1;
        const int single = parloco_impass_inverse_kinematics(GEOMETRY, PARLOCO_IMPASS_SKEW, 20.0,
                                                             PARLOCO_IMPASS_H22_H32, targets + 2 * k,
                                                             v, q, p, t, f, &n);
        CHECK(single == status[k] && n == counts[k], "IK item %d: %d/%d vs %d/%d", k, status[k],
              counts[k], single, n);
        for (j = 0; j < 3 * n; ++j) {
            CHECK(q[j] == out_joints[24 * k + j], "IK item %d joint %d differs", k, j);
        }
    }
    CHECK(status[2] == PARLOCO_BAD_INPUT && counts[2] == 0, "NaN targets: status %d", status[2]);
}

static void test_bad_inputs(void)
{
    double joints[3] = {0.5, 14.0, 10.0}, geometry[PARLOCO_IMPASS_GEOMETRY_SIZE];
    double pose[32], tail[6], virtual_joints[6], targets[2] = {5.336, 4.438};
    double out_virtual[24], out_joints[24], out_pose[128], out_tail[24], single_pose[16];
    int flags[8], count = -1, k, status;
    for (k = 0; k < PARLOCO_IMPASS_GEOMETRY_SIZE; ++k) {
        geometry[k] = GEOMETRY[k];
    }

    joints[0] = NAN;
    status = parloco_impass_forward_kinematics(GEOMETRY, PARLOCO_IMPASS_PARALLEL, joints, pose, tail,
                                               virtual_joints, NULL);
    CHECK(status == PARLOCO_BAD_INPUT && isnan(pose[0]) && isnan(tail[0]), "NaN theta gave %d", status);
    joints[0] = 1.95; /* the line P1P2 through the tail sphere */
    joints[1] = joints[2] = 37.7;
    status = parloco_impass_forward_kinematics(GEOMETRY, PARLOCO_IMPASS_PARALLEL, joints, pose, tail,
                                               virtual_joints, NULL);
    CHECK(status == PARLOCO_UNREACHABLE && isnan(pose[0]), "line through the sphere gave %d", status);
    status = parloco_impass_forward_kinematics(GEOMETRY, 2, joints, pose, tail, virtual_joints, NULL);
    CHECK(status == PARLOCO_BAD_INPUT, "contact 2 gave %d", status);
    status = parloco_impass_forward_kinematics(GEOMETRY, PARLOCO_IMPASS_PARALLEL, NULL, pose, tail,
                                               virtual_joints, NULL);
    CHECK(status == PARLOCO_BAD_INPUT, "NULL joints gave %d", status);
    geometry[4] = -21.0;
    CHECK(parloco_impass_check_geometry(geometry) == PARLOCO_BAD_INPUT, "negative radius accepted");
    status = parloco_impass_forward_kinematics(geometry, PARLOCO_IMPASS_PARALLEL, joints, pose, tail,
                                               virtual_joints, NULL);
    CHECK(status == PARLOCO_BAD_INPUT, "bad geometry gave %d", status);

#define IK(contact, topology, pair, t) \
    parloco_impass_inverse_kinematics(GEOMETRY, contact, topology, pair, t, out_virtual, out_joints, \
                                      out_pose, out_tail, flags, &count)
    status = IK(PARLOCO_IMPASS_PARALLEL, 4.0, 6, targets);
    CHECK(status == PARLOCO_BAD_INPUT && count == 0, "pair 6 gave %d", status);
    status = IK(PARLOCO_IMPASS_SKEW, 16.0, PARLOCO_IMPASS_H14_H24, targets);
    CHECK(status == PARLOCO_BAD_INPUT, "skew with e = l_a gave %d", status);
    status = IK(PARLOCO_IMPASS_PARALLEL, NAN, PARLOCO_IMPASS_H14_H24, targets);
    CHECK(status == PARLOCO_BAD_INPUT, "NaN spoke difference gave %d", status);
    targets[0] = 500.0;
    status = IK(PARLOCO_IMPASS_PARALLEL, 4.0, PARLOCO_IMPASS_H14_H24, targets);
    CHECK(status == PARLOCO_UNREACHABLE && count == 0, "far target gave %d, count %d", status, count);
    targets[0] = 8.0; /* = l_a/2: with equal spokes h14 is this constant (Eq. 9.13**) */
    status = IK(PARLOCO_IMPASS_PARALLEL, 0.0, PARLOCO_IMPASS_H14_H24, targets);
    CHECK(status == PARLOCO_SINGULAR && count == 0, "equal spokes, h14 = l_a/2 gave %d", status);
    targets[0] = INFINITY;
    status = IK(PARLOCO_IMPASS_PARALLEL, 4.0, PARLOCO_IMPASS_H14_H24, targets);
    CHECK(status == PARLOCO_BAD_INPUT, "infinite target gave %d", status);
    status = parloco_impass_inverse_kinematics(GEOMETRY, PARLOCO_IMPASS_PARALLEL, 4.0,
                                               PARLOCO_IMPASS_H14_H24, targets, out_virtual,
                                               out_joints, out_pose, out_tail, flags, NULL);
    CHECK(status == PARLOCO_BAD_INPUT, "NULL count gave %d", status);
#undef IK

    virtual_joints[0] = 0.1;
    virtual_joints[1] = 0.2;
    virtual_joints[2] = NAN;
    status = parloco_impass_virtual_serial_pose(GEOMETRY, PARLOCO_IMPASS_SKEW, 20.0, virtual_joints,
                                                single_pose);
    CHECK(status == PARLOCO_BAD_INPUT && isnan(single_pose[0]), "NaN virtual joint gave %d", status);
    single_pose[0] = 2.0; /* not a rotation */
    status = parloco_impass_joints_from_pose(GEOMETRY, PARLOCO_IMPASS_PARALLEL, 4.0, single_pose, joints);
    CHECK(status == PARLOCO_BAD_INPUT && isnan(joints[0]), "non-rigid pose gave %d", status);
}

int main(void)
{
    test_eq_9_12();
    test_eq_9_33();
    test_eqs_9_27_9_28();
    test_batches_match_single_calls();
    test_bad_inputs();
    if (failures) {
        printf("test_c_impass: %d failure(s)\n", failures);
        return 1;
    }
    printf("test_c_impass: all checks passed\n");
    return 0;
}
