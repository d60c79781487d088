/* Fuzz checks of every public C entry point of the STriDER modules (parloco_strider*.h),
 * the shared helpers (parloco_common.h) and the root finder (parloco_roots.h).
 *
 * The contract checked, for every call (thesis-independent; docs/architecture.md, convention 4):
 * - no crash, no sanitizer report, no hang (libFuzzer's -timeout catches those);
 * - the status is one of the documented ones for that function;
 * - a non-OK status leaves the outputs NaN or untouched, as each header documents;
 * - an OK output is finite and, where it is cheap to verify, right: IK feet reproduce the
 *   target, FK solutions reproduce the sensed joints and the base sides, a batch gives
 *   bit-identical results to single calls, a pose is rigid.
 * A failed check aborts with the line (libFuzzer then saves the input as a crash). */
#include "fuzz_parloco.h"
#include "fuzz_input.h"

#include "parloco_common.h"
#include "parloco_roots.h"
#include "parloco_strider.h"
#include "parloco_strider_fk.h"
#include "parloco_strider_jacobian.h"

#define PI 3.14159265358979323846

/* Inputs at most this large count as "in range": a finite in-range input must give a
 * finite OK output or an explicit status. Beyond it only "no crash, documented status,
 * no NaN without a status" is required (overflow to inf must then be flagged). */
#define FZ_RANGE 1e6

static int fz_in_angle_range(double a)
{
    return a > -PI && a <= PI;
}

static int fz_status_in(int status, unsigned allowed)
{
    return status >= 0 && status < 16 && ((allowed >> status) & 1u);
}

#define S(x) (1u << (x))

/* ---- inputs ---- */

static void fz_geometry(fz_reader *r, double geometry[PARLOCO_STRIDER_GEOMETRY_SIZE])
{
    const int mode = fz_int(r, 8);
    int leg, k;
    for (leg = 0; leg < 3; ++leg) {
        double *g = geometry + 7 * leg;
        g[0] = 0.0935; g[1] = 0.0; g[2] = 0.0935; g[3] = 0.5; g[4] = 1.3; g[5] = 0.0;
        g[6] = 2.0 * PI / 3.0 * leg;
    }
    if (mode == 0) {
        return; /* the thesis prototype */
    }
    if (mode <= 4) { /* a different robot of the family: realistic positive lengths */
        for (leg = 0; leg < 3; ++leg) {
            double *g = geometry + 7 * leg;
            for (k = 0; k < 5; ++k) {
                g[k] = fz_plain(r, k == 1 ? 0.0 : 0.01, k >= 3 ? 2.0 : 0.3);
            }
            g[5] = fz_plain(r, -0.5, 0.5);
            g[6] = 2.0 * PI / 3.0 * leg + fz_plain(r, -0.5, 0.5);
        }
        if (mode == 4) { /* L3 = L4: the foot can reach the flexure joint */
            for (leg = 0; leg < 3; ++leg) {
                geometry[7 * leg + 4] = geometry[7 * leg + 3];
            }
        }
        return;
    }
    for (k = 0; k < PARLOCO_STRIDER_GEOMETRY_SIZE; ++k) { /* adversarial: any value */
        if (mode == 5 || fz_int(r, 4) == 0) {
            geometry[k] = fz_double(r, -0.5, 2.0);
        }
    }
}

static void fz_pose(fz_reader *r, double pose[16])
{
    const int mode = fz_int(r, 8);
    double position[3];
    int k;
    if (mode == 0) { /* any 16 numbers: almost never rigid */
        for (k = 0; k < 16; ++k) {
            pose[k] = fz_double(r, -2.0, 2.0);
        }
        return;
    }
    for (k = 0; k < 3; ++k) {
        position[k] = mode == 1 ? fz_double(r, -2.0, 2.0) : fz_plain(r, -1.0, 1.0) + (k == 2 ? 1.2 : 0.0);
    }
    {
        const double roll = mode == 1 ? fz_double(r, -PI, PI) : fz_plain(r, -0.6, 0.6);
        const double pitch = mode == 1 ? fz_double(r, -PI, PI) : fz_plain(r, -0.6, 0.6);
        const double yaw = mode == 1 ? fz_double(r, -PI, PI) : fz_plain(r, -PI, PI);
        parloco_strider_body_pose(roll, pitch, yaw, position, pose);
    }
    if (mode == 2) { /* one entry disturbed */
        pose[fz_int(r, 16)] += fz_double(r, -1e-9, 1e-9);
    }
}

static void fz_joints(fz_reader *r, double joints[9])
{
    const int mode = fz_int(r, 6);
    int k;
    for (k = 0; k < 9; ++k) {
        if (mode == 0) {
            joints[k] = fz_double(r, -PI, PI);
        } else if (k % 3 == 2) { /* knee near the prototype's working range */
            joints[k] = fz_plain(r, -2.0, -0.2);
        } else {
            joints[k] = fz_plain(r, k % 3 == 0 ? -1.0 : 0.2, k % 3 == 0 ? 1.0 : 1.2);
        }
    }
    if (mode == 2) { /* exact singular values: theta4 = 0 or pi, theta3 multiple of pi/2 */
        joints[3 * fz_int(r, 3) + 2] = fz_int(r, 2) ? PI : 0.0;
        joints[3 * fz_int(r, 3) + 1] = 0.5 * PI * (double)(fz_int(r, 5) - 2);
    }
    if (mode == 3) { /* one reading anything */
        joints[fz_int(r, 9)] = fz_double(r, -PI, PI);
    }
}

/* ---- shared helpers ---- */

static void fuzz_common(fz_reader *r)
{
    double pose[16], y, x, a;
    int k;
    FZ_CHECK(parloco_status_name((int)fz_byte(r) - 2) != NULL);
    y = fz_double(r, -2.0, 2.0);
    x = fz_double(r, -2.0, 2.0);
    a = parloco_atan2(y, x);
    {
        const double e = atan2(y, x);
        if (isnan(e)) {
            FZ_CHECK(isnan(a));
        } else {
            /* documented: within 2 ulp of the exact value; libm is within 1 of it */
            const double ulp = nextafter(fabs(e), INFINITY) - fabs(e);
            FZ_CHECK(fabs(a - e) <= 3.0 * ulp);
            FZ_CHECK(a >= -PI - 1e-15 && a <= PI + 1e-15);
        }
    }
    x = fz_double(r, -10.0, 10.0);
    a = parloco_wrap_angle(x);
    if (isfinite(x)) {
        FZ_CHECK(fz_in_angle_range(a));
    } else {
        FZ_CHECK(isnan(a));
    }
    for (k = 0; k < 16; ++k) {
        pose[k] = fz_double(r, -1.0, 1.0);
    }
    k = parloco_check_rigid_transform(pose);
    FZ_CHECK(k == PARLOCO_OK || k == PARLOCO_BAD_INPUT);
    if (k == PARLOCO_OK) {
        FZ_CHECK(fz_finite(pose, 16));
    }
}

static void fuzz_roots(fz_reader *r)
{
    double coeffs[18], re[17], im[17], err[17];
    int converged[17], n = -7, iterations = -7, degree, k, status;
    const int mode = fz_int(r, 4);
    degree = mode == 0 ? (int)fz_byte(r) - 2 : 1 + fz_int(r, PARLOCO_ROOTS_MAX_DEGREE);
    for (k = 0; k < 18; ++k) {
        coeffs[k] = mode <= 1 ? fz_double(r, -10.0, 10.0) : fz_plain(r, -10.0, 10.0);
    }
    if (mode == 3 && degree >= 2) { /* a (near-)double root: (t - a)^2 (t - b) ... */
        const double a0 = fz_plain(r, -3.0, 3.0), eps = fz_double(r, 0.0, 1e-7);
        for (k = 0; k <= degree; ++k) {
            coeffs[k] = 0.0;
        }
        coeffs[0] = a0 * (a0 + eps);
        coeffs[1] = -(2.0 * a0 + eps);
        coeffs[2] = 1.0;
        degree = 2;
    }
    fz_fill(re, 17);
    status = parloco_poly_roots(degree, coeffs, re, im, &n);
    FZ_CHECK(fz_status_in(status, S(PARLOCO_OK) | S(PARLOCO_BAD_INPUT) | S(PARLOCO_NO_CONVERGENCE)));
    if (status == PARLOCO_BAD_INPUT) {
        FZ_CHECK(n == 0);
        FZ_CHECK(fz_untouched(re, 17));
        FZ_CHECK(degree < 1 || degree > PARLOCO_ROOTS_MAX_DEGREE || !fz_finite(coeffs, (size_t)degree + 1)
                 || fz_max_abs(coeffs, (size_t)degree + 1) == 0.0);
        return;
    }
    FZ_CHECK(degree >= 1 && degree <= PARLOCO_ROOTS_MAX_DEGREE);
    FZ_CHECK(n >= 0 && n <= degree);
    if (status == PARLOCO_OK) {
        FZ_CHECK(fz_finite(re, (size_t)n) && fz_finite(im, (size_t)n));
    }
    for (k = 0; k + 1 < n; ++k) { /* real roots first, ascending */
        if (im[k + 1] == 0.0) {
            FZ_CHECK(im[k] == 0.0 && re[k] <= re[k + 1]);
        }
    }
    status = parloco_poly_roots_ex(degree, coeffs, re, im, &n, err, converged, &iterations);
    FZ_CHECK(fz_status_in(status, S(PARLOCO_OK) | S(PARLOCO_NO_CONVERGENCE)));
    FZ_CHECK(iterations >= 0);
    for (k = 0; k < n; ++k) {
        FZ_CHECK(converged[k] == 0 || converged[k] == 1);
        FZ_CHECK(!(err[k] < 0.0)); /* may be +inf for a root at a vanishing derivative */
        if (!isfinite(re[k]) || !isfinite(im[k])) {
            /* only as an unconverged approximation, with the status saying so (coefficients
             * in the denormal range beside O(1) ones can do this) */
            FZ_CHECK(status == PARLOCO_NO_CONVERGENCE && converged[k] == 0);
        }
        if (status == PARLOCO_OK) {
            FZ_CHECK(converged[k] == 1);
        }
    }
    /* warm start from these roots, perturbed (or garbage: the start must only be a start) */
    {
        double sre[16], sim[16], wre[17], wim[17];
        int wn = -1, witer = -1, m = n, wstatus;
        for (k = 0; k < n; ++k) {
            sre[k] = re[k] * (1.0 + fz_double(r, -1e-3, 1e-3));
            sim[k] = im[k];
        }
        if (n > 0 && fz_int(r, 4) == 0) { /* hostile: any values, any count */
            sre[fz_int(r, n)] = fz_int(r, 2) ? NAN : fz_double(r, -1e300, 1e300);
            sim[fz_int(r, n)] = fz_double(r, -1.0, 1.0);
            m = fz_int(r, n + 1);
        }
        fz_fill(wre, 17);
        wstatus = parloco_poly_roots_warm(degree, coeffs, m, sre, sim, wre, wim, &wn, NULL, NULL, &witer);
        FZ_CHECK(fz_status_in(wstatus, S(PARLOCO_OK) | S(PARLOCO_NO_CONVERGENCE)));
        FZ_CHECK(wn == n && witer >= 0);
        if (wstatus == PARLOCO_OK) {
            FZ_CHECK(fz_finite(wre, (size_t)wn) && fz_finite(wim, (size_t)wn));
        }
        for (k = 0; k + 1 < wn; ++k) {
            if (wim[k + 1] == 0.0) {
                FZ_CHECK(wim[k] == 0.0 && wre[k] <= wre[k + 1]);
            }
        }
        FZ_CHECK(parloco_poly_roots_warm(degree, coeffs, -1, sre, sim, wre, wim, &wn, NULL, NULL, NULL)
                 == PARLOCO_BAD_INPUT && wn == 0);
    }
}

/* ---- STriDER: model, IK, feet ---- */

static void check_model(const double geometry[21], int status, const double model[34])
{
    int leg, valid = 1;
    FZ_CHECK(status == PARLOCO_OK || status == PARLOCO_BAD_INPUT);
    for (leg = 0; leg < 3; ++leg) {
        const double *g = geometry + 7 * leg;
        valid = valid && fz_finite(g, 7) && g[0] >= 0.0 && g[1] >= 0.0 && g[2] >= 0.0 && g[3] > 0.0
                && g[4] > 0.0 && fz_max_abs(g, 5) <= PARLOCO_STRIDER_MAX_LENGTH;
    }
    if (status == PARLOCO_OK) {
        FZ_CHECK(valid);
        FZ_CHECK(fz_finite(model, PARLOCO_STRIDER_MODEL_SIZE)); /* no inf/NaN constant inside */
        FZ_CHECK(model[PARLOCO_STRIDER_MODEL_SIZE - 1] == PARLOCO_STRIDER_MODEL_TAG);
    } else {
        FZ_CHECK(fz_all_nan(model, PARLOCO_STRIDER_MODEL_SIZE));
    }
}

/* Largest length of the robot: the scale of position errors. */
static double fz_robot_size(const double geometry[21])
{
    double size = 0.0;
    int leg;
    for (leg = 0; leg < 3; ++leg) {
        const double *g = geometry + 7 * leg;
        const double s = g[0] + g[1] + g[2] + g[3] + g[4];
        size = s > size ? s : size;
    }
    return size;
}

/* Knee folded (theta4 within 1e-6 of pi) on a leg with L3 within 1e-4 of L4: the foot sits
 * (nearly) on the flexure joint, |r_4 - r_2| = |L3 - L4| is formed by cancellation and the
 * directions that depend on it lose up to sqrt(eps) of accuracy. Not a reachable posture of
 * the real robot; the checks accept the conditioning-limited error there. */
static int fz_folded_equal_links(const double leg_geometry[7], double theta4)
{
    return fabs(fabs(theta4) - PI) <= 1e-6
        && fabs(leg_geometry[3] - leg_geometry[4]) <= 1e-4 * (leg_geometry[3] + leg_geometry[4]);
}

static void check_ik_output(const double model[34], const double geometry[21], const double pose[16],
                            const double *target, int leg, int status, const double joints[3])
{
    FZ_CHECK(fz_status_in(status, S(PARLOCO_OK) | S(PARLOCO_UNREACHABLE) | S(PARLOCO_SINGULAR)
                                      | S(PARLOCO_BAD_INPUT)));
    if (status == PARLOCO_OK || status == PARLOCO_SINGULAR) {
        double foot[3], scale = 1.0 + fz_robot_size(geometry) + fz_max_abs(target, 3);
        int k;
        for (k = 0; k < 3; ++k) {
            FZ_CHECK(fz_in_angle_range(joints[k]));
            scale += fabs(pose[4 * k + 3]);
        }
        parloco_strider_leg_foot_in_world(model + PARLOCO_STRIDER_LEG_MODEL_SIZE * leg, pose, joints, foot);
        if (fz_folded_equal_links(geometry + 7 * leg, joints[2])) {
            /* L3 = L4 with the knee folded puts the foot on the flexure axis, where theta3 is
             * ill-conditioned: acos near -1 costs sqrt(eps) of the angle, times L. */
            scale *= 1e2;
        }
        for (k = 0; k < 3; ++k) { /* the joints put the foot on the target */
            FZ_CHECK(fabs(foot[k] - target[k]) <= 1e-9 * scale);
        }
    } else {
        FZ_CHECK(fz_all_nan(joints, 3));
    }
}

/* A target foot for leg `leg`: anywhere, reachable (from joints), or on the rotator axis. */
static void fz_target(fz_reader *r, const double model[34], const double pose[16], int leg, double out[3])
{
    const int mode = fz_int(r, 4);
    double q[3], frames[80];
    int k;
    if (mode == 0) {
        for (k = 0; k < 3; ++k) {
            out[k] = fz_double(r, -2.0, 2.0);
        }
        return;
    }
    q[0] = fz_plain(r, -PI, PI);
    q[1] = fz_plain(r, -PI, PI);
    q[2] = mode == 2 ? (fz_int(r, 2) ? 0.0 : PI) : fz_plain(r, -PI, PI); /* straight or folded knee */
    if (mode == 3) { /* a point on the rotator axis (Eq. 5.1): z of frame 1 through its origin */
        double local[3];
        const double s = fz_plain(r, -2.0, 2.0);
        parloco_strider_leg_frames(model + PARLOCO_STRIDER_LEG_MODEL_SIZE * leg, q, frames);
        for (k = 0; k < 3; ++k) {
            local[k] = frames[16 + 4 * k + 3] + s * frames[16 + 4 * k + 2];
        }
        for (k = 0; k < 3; ++k) {
            out[k] = pose[4 * k] * local[0] + pose[4 * k + 1] * local[1] + pose[4 * k + 2] * local[2]
                   + pose[4 * k + 3];
        }
        return;
    }
    parloco_strider_leg_foot_in_world(model + PARLOCO_STRIDER_LEG_MODEL_SIZE * leg, pose, q, out);
}

static void fuzz_ik(fz_reader *r, const double model[34], const double geometry[21])
{
    double pose[16], feet[9], joints[9], single[9], batch_joints[27], poses[48], many_feet[27];
    int knee[3], rotator[3], leg_status[3], batch_status[3], status, leg, k;
    const int null_arg = fz_byte(r) == 0x5a ? fz_int(r, 6) : -1;
    fz_pose(r, pose);
    for (leg = 0; leg < 3; ++leg) {
        fz_target(r, model, pose, leg, feet + 3 * leg);
        knee[leg] = fz_int(r, 16) == 0 ? (int)fz_byte(r) - 128 : (fz_int(r, 2) ? 1 : -1);
        rotator[leg] = fz_int(r, 16) == 0 ? (int)fz_byte(r) - 128 : (fz_int(r, 2) ? 1 : -1);
    }
    /* one leg */
    leg = fz_int(r, 16) == 0 ? (int)fz_byte(r) - 128 : fz_int(r, 3);
    status = parloco_strider_leg_inverse_displacement(null_arg == 0 ? NULL : model, leg,
                                                      null_arg == 1 ? NULL : pose,
                                                      null_arg == 2 ? NULL : feet + 3 * (leg >= 0 && leg < 3 ? leg : 0),
                                                      knee[0], rotator[0], joints);
    if (null_arg >= 0 && null_arg <= 2) {
        FZ_CHECK(status == PARLOCO_BAD_INPUT);
    }
    if (leg < 0 || leg > 2) {
        FZ_CHECK(status == PARLOCO_BAD_INPUT && fz_all_nan(joints, 3));
    } else {
        check_ik_output(model, geometry, pose, feet + 3 * leg, leg, status, joints);
    }
    /* three legs, with and without per-leg statuses */
    status = parloco_strider_inverse_displacement(null_arg == 0 ? NULL : model, null_arg == 1 ? NULL : pose,
                                                  null_arg == 2 ? NULL : feet, null_arg == 3 ? NULL : knee,
                                                  null_arg == 4 ? NULL : rotator, joints, leg_status);
    if (null_arg >= 0 && null_arg <= 4) {
        FZ_CHECK(status == PARLOCO_BAD_INPUT && fz_all_nan(joints, 9));
        return;
    }
    {
        /* the pose's status: BAD_INPUT, else UNREACHABLE if any leg is, else SINGULAR if any */
        int any_unreachable = 0, any_singular = 0, any_bad = 0;
        for (leg = 0; leg < 3; ++leg) {
            check_ik_output(model, geometry, pose, feet + 3 * leg, leg, leg_status[leg], joints + 3 * leg);
            any_bad |= leg_status[leg] == PARLOCO_BAD_INPUT;
            any_unreachable |= leg_status[leg] == PARLOCO_UNREACHABLE;
            any_singular |= leg_status[leg] == PARLOCO_SINGULAR;
        }
        FZ_CHECK(status == (any_bad ? PARLOCO_BAD_INPUT
                            : any_unreachable ? PARLOCO_UNREACHABLE
                            : any_singular ? PARLOCO_SINGULAR : PARLOCO_OK));
    }
    FZ_CHECK(parloco_strider_inverse_displacement(model, pose, feet, knee, rotator, single, NULL) == status);
    FZ_CHECK(fz_same(single, joints, 9));
    /* batch: a broadcast pose (stride 0) or three poses, against single calls */
    {
        const int broadcast = fz_int(r, 2);
        const size_t count = (size_t)fz_int(r, 4);
        size_t item;
        int rc;
        for (item = 0; item < 3; ++item) {
            for (k = 0; k < 16; ++k) {
                poses[16 * item + k] = pose[k];
            }
            for (k = 0; k < 9; ++k) {
                many_feet[9 * item + k] = feet[k];
            }
            if (item > 0) {
                many_feet[9 * item + fz_int(r, 9)] = fz_double(r, -2.0, 2.0);
            }
        }
        rc = parloco_strider_inverse_displacement_batch(count, model, poses, broadcast ? 0 : 16, many_feet, 9,
                                                        knee, rotator, batch_joints, batch_status);
        if (!(status == PARLOCO_BAD_INPUT && rc == PARLOCO_BAD_INPUT)) {
            FZ_CHECK(rc == PARLOCO_OK || rc == PARLOCO_BAD_INPUT);
        }
        for (item = 0; rc == PARLOCO_OK && item < count; ++item) {
            const int s = parloco_strider_inverse_displacement(model, poses + (broadcast ? 0 : 16 * item),
                                                               many_feet + 9 * item, knee, rotator, single, NULL);
            FZ_CHECK(batch_status[item] == s);
            FZ_CHECK(fz_same(single, batch_joints + 9 * item, 9));
        }
    }
}

static void fuzz_feet(fz_reader *r, const double model[34], const double geometry[21])
{
    double pose[16], joints[9], feet[9], frames[80], foot[3], batch_feet[27], many[27], angles[9],
        positions[9], poses[48];
    int status, k, leg, batch_status[3];
    const int null_arg = fz_byte(r) == 0x5a ? fz_int(r, 3) : -1;
    fz_pose(r, pose);
    fz_joints(r, joints);
    status = parloco_strider_feet_from_joints(null_arg == 0 ? NULL : model, null_arg == 1 ? NULL : pose,
                                              null_arg == 2 ? NULL : joints, feet);
    FZ_CHECK(status == PARLOCO_OK || status == PARLOCO_BAD_INPUT);
    if (status == PARLOCO_OK) {
        FZ_CHECK(null_arg < 0);
        if (fz_max_abs(joints, 9) <= FZ_RANGE && fz_max_abs(pose, 16) <= FZ_RANGE) {
            FZ_CHECK(fz_finite(feet, 9));
        }
        /* the documented contract: OK outputs are finite whatever the inputs */
        FZ_CHECK(fz_finite(feet, 9));
    } else {
        FZ_CHECK(fz_all_nan(feet, 9));
    }
    if (null_arg >= 0) {
        return;
    }
    /* the per-leg closed forms: finite in-range input, finite output */
    for (leg = 0; leg < 3; ++leg) {
        const double *leg_model = model + PARLOCO_STRIDER_LEG_MODEL_SIZE * leg;
        parloco_strider_leg_frames(leg_model, joints + 3 * leg, frames);
        parloco_strider_leg_foot_in_body(leg_model, joints + 3 * leg, foot);
        if (fz_finite(joints + 3 * leg, 3) && fz_max_abs(joints + 3 * leg, 3) <= FZ_RANGE) {
            FZ_CHECK(fz_finite(frames, 80) && fz_finite(foot, 3));
            for (k = 0; k < 3; ++k) { /* the foot frame's origin is the foot */
                FZ_CHECK(fabs(frames[64 + 4 * k + 3] - foot[k]) <= 1e-12 * (1.0 + fz_robot_size(geometry)));
            }
        }
    }
    /* batch with a broadcast pose or per-item poses */
    {
        const size_t count = (size_t)fz_int(r, 4);
        const size_t pose_stride = fz_int(r, 2) ? 0 : 16;
        size_t item;
        for (item = 0; item < 3; ++item) {
            for (k = 0; k < 16; ++k) {
                poses[16 * item + k] = pose[k];
            }
            for (k = 0; k < 9; ++k) {
                many[9 * item + k] = joints[k];
            }
            many[9 * item + fz_int(r, 9)] = fz_double(r, -PI, PI);
        }
        FZ_CHECK(parloco_strider_feet_from_joints_batch(count, model, poses, pose_stride, many, 9, batch_feet,
                                                        batch_status) == PARLOCO_OK);
        for (item = 0; item < count; ++item) {
            FZ_CHECK(parloco_strider_feet_from_joints(model, poses + pose_stride * item, many + 9 * item, feet)
                     == batch_status[item]);
            FZ_CHECK(fz_same(feet, batch_feet + 9 * item, 9));
        }
    }
    /* body pose batch: NaN/inf flagged, every OK pose rigid */
    {
        const size_t count = (size_t)fz_int(r, 4);
        size_t item;
        for (k = 0; k < 9; ++k) {
            angles[k] = fz_double(r, -PI, PI);
            positions[k] = fz_double(r, -2.0, 2.0);
        }
        FZ_CHECK(parloco_strider_body_pose_batch(count, angles, positions, poses, batch_status) == PARLOCO_OK);
        for (item = 0; item < count; ++item) {
            FZ_CHECK(batch_status[item] == PARLOCO_OK || batch_status[item] == PARLOCO_BAD_INPUT);
            if (batch_status[item] == PARLOCO_OK) {
                FZ_CHECK(fz_finite(poses + 16 * item, 16));
                if (fz_max_abs(angles + 3 * item, 3) <= FZ_RANGE) {
                    FZ_CHECK(parloco_check_rigid_transform(poses + 16 * item) == PARLOCO_OK);
                }
            } else {
                FZ_CHECK(fz_all_nan(poses + 16 * item, 16));
                FZ_CHECK(!fz_finite(angles + 3 * item, 3) || !fz_finite(positions + 3 * item, 3));
            }
        }
    }
    {
        double transform[16];
        const double th = fz_double(r, -PI, PI), d = fz_double(r, -1.0, 1.0), a = fz_double(r, -1.0, 1.0),
                     al = fz_double(r, -PI, PI);
        const double in[4] = {th, d, a, al};
        parloco_strider_dh_transform(th, d, a, al, transform);
        if (fz_finite(in, 4) && fz_max_abs(in, 4) <= FZ_RANGE) {
            FZ_CHECK(parloco_check_rigid_transform(transform) == PARLOCO_OK);
        }
    }
}

/* ---- STriDER: forward displacement ---- */

/* The valid sensing masks (>= 6 sensed, >= 1 per leg): 127 of them. */
static int fz_valid_mask(unsigned bits)
{
    int leg, total = 0;
    for (leg = 0; leg < 3; ++leg) {
        const unsigned row = (bits >> (3 * leg)) & 7u;
        const int n = (int)((row & 1u) + ((row >> 1) & 1u) + ((row >> 2) & 1u));
        if (n == 0) {
            return 0;
        }
        total += n;
    }
    return total >= 6;
}

static unsigned fz_mask_bits(fz_reader *r)
{
    unsigned bits;
    int n = fz_int(r, 127), seen = -1;
    if (fz_int(r, 8) == 0) {
        return fz_u16(r) & 511u; /* any mask, valid or not */
    }
    for (bits = 0; bits < 512u; ++bits) {
        if (fz_valid_mask(bits) && ++seen == n) {
            return bits;
        }
    }
    return 511u;
}

static void fz_body_feet(const double model[34], const double joints[9], double feet[9])
{
    int leg;
    for (leg = 0; leg < 3; ++leg) {
        parloco_strider_leg_foot_in_body(model + PARLOCO_STRIDER_LEG_MODEL_SIZE * leg, joints + 3 * leg,
                                         feet + 3 * leg);
    }
}

static double fz_dist(const double *a, const double *b)
{
    return sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) + (a[2] - b[2]) * (a[2] - b[2]));
}

static void fuzz_fk(fz_reader *r, const double model[34], const double geometry[21])
{
    static double poses[256], solution_joints[144], feet[144]; /* static: only to keep the stack small */
    double joints[9], sides[3], truth_feet[9], residuals[16], closest = -1.0, tolerance;
    int sensed[9], stable[16], pose_index[16], n = -1, total = -1, n_poses = -1, consistent = -1, status, k, s;
    int per_leg[3] = {0, 0, 0}, fitted;
    const unsigned bits = fz_mask_bits(r);
    const int side_mode = fz_int(r, 8);
    const int null_arg = fz_byte(r) == 0x5a ? fz_int(r, 14) : -1;
    double *base_sides = sides;
    fz_joints(r, joints);
    for (k = 0; k < 9; ++k) {
        sensed[k] = (int)((bits >> k) & 1u);
        per_leg[k / 3] += sensed[k];
        if (!sensed[k] && fz_int(r, 4) == 0) {
            joints[k] = NAN; /* unsensed entries are ignored: NaN is fine there */
        }
    }
    {
        double q[9];
        for (k = 0; k < 9; ++k) {
            q[k] = isfinite(joints[k]) ? joints[k] : 0.0;
        }
        fz_body_feet(model, q, truth_feet);
    }
    for (k = 0; k < 3; ++k) {
        sides[k] = fz_dist(truth_feet + 3 * k, truth_feet + 3 * ((k + 1) % 3));
    }
    if (side_mode == 1) { /* inconsistent or adversarial sides */
        for (k = 0; k < 3; ++k) {
            sides[k] = fz_double(r, 0.0, 3.0);
        }
    } else if (side_mode == 2) {
        sides[fz_int(r, 3)] *= 1.0 + fz_double(r, -1e-3, 1e-3);
    } else if (side_mode == 3) {
        base_sides = NULL;
    }
    tolerance = fz_int(r, 8) == 0 ? fz_double(r, 0.0, 1e-3) : 1e-6;
    fz_fill(poses, 256);
    fz_fill(solution_joints, 144);
    fz_fill(feet, 144);
    fz_fill(residuals, 16);
    status = parloco_strider_forward_displacement(
        null_arg == 0 ? NULL : model, null_arg == 1 ? NULL : joints, null_arg == 2 ? NULL : sensed, base_sides,
        tolerance, null_arg == 3 ? NULL : poses, null_arg == 4 ? NULL : solution_joints, null_arg == 5 ? NULL : feet,
        null_arg == 6 ? NULL : residuals, null_arg == 7 ? NULL : stable, null_arg == 8 ? NULL : &n,
        null_arg == 9 ? NULL : &total, null_arg == 10 ? NULL : &closest, null_arg == 11 ? NULL : pose_index,
        null_arg == 12 ? NULL : &n_poses, null_arg == 13 ? NULL : &consistent);
    /* every case but 2-2-2, with a base: best fits are returned, consistent or not */
    fitted = base_sides != NULL && !(per_leg[0] == 2 && per_leg[1] == 2 && per_leg[2] == 2);
    FZ_CHECK(fz_status_in(status, S(PARLOCO_OK) | S(PARLOCO_NO_SOLUTION) | S(PARLOCO_BAD_INPUT)
                                      | S(PARLOCO_SINGULAR) | S(PARLOCO_NO_CONVERGENCE)));
    if (null_arg >= 0) {
        FZ_CHECK(status == PARLOCO_BAD_INPUT);
        return;
    }
    if (!fz_valid_mask(bits) || (base_sides == NULL && bits != 511u) || !(tolerance >= 0.0)
        || !isfinite(tolerance)) {
        FZ_CHECK(status == PARLOCO_BAD_INPUT);
    }
    FZ_CHECK(n >= 0 && n <= PARLOCO_STRIDER_MAX_FK_SOLUTIONS);
    if (status == PARLOCO_BAD_INPUT || status == PARLOCO_NO_SOLUTION) {
        FZ_CHECK(n == 0);
    }
    if (status == PARLOCO_OK) {
        FZ_CHECK(n >= 1);
    }
    if (status == PARLOCO_BAD_INPUT) {
        FZ_CHECK(fz_untouched(poses, 256) && fz_untouched(solution_joints, 144) && fz_untouched(feet, 144));
        FZ_CHECK(closest == HUGE_VAL);
    } else {
        FZ_CHECK(!(closest < 0.0) && !isnan(closest));
        FZ_CHECK(total >= 0);
        FZ_CHECK(consistent == (n > 0 && closest <= tolerance));
        FZ_CHECK(n_poses >= (n > 0) && n_poses <= n);
        for (s = 0; s < n; ++s) { /* pose indices numbered in order of first appearance */
            int seen = -1, j;
            for (j = 0; j < s; ++j) {
                seen = pose_index[j] > seen ? pose_index[j] : seen;
            }
            FZ_CHECK(pose_index[s] >= 0 && pose_index[s] <= seen + 1 && pose_index[s] < n_poses);
        }
        for (s = n; s < PARLOCO_STRIDER_MAX_FK_SOLUTIONS; ++s) {
            FZ_CHECK(pose_index[s] == -1);
        }
    }
    /* beyond n: untouched, or NaN where a refined candidate was dropped (slot by slot) */
    for (s = n; s < PARLOCO_STRIDER_MAX_FK_SOLUTIONS; ++s) {
        FZ_CHECK(fz_untouched(poses + 16 * s, 16) || fz_all_nan(poses + 16 * s, 16));
        FZ_CHECK(fz_untouched(solution_joints + 9 * s, 9) || fz_all_nan(solution_joints + 9 * s, 9));
        FZ_CHECK(fz_untouched(feet + 9 * s, 9) || fz_all_nan(feet + 9 * s, 9));
    }
    for (s = 0; s < n; ++s) {
        const double *q = solution_joints + 9 * s, *pose = poses + 16 * s, *f = feet + 9 * s;
        double body_feet[9], scale = 1.0 + fz_robot_size(geometry);
        FZ_CHECK(fz_finite(pose, 16) && fz_finite(q, 9) && fz_finite(f, 9) && isfinite(residuals[s]));
        FZ_CHECK(stable[s] == 0 || stable[s] == 1);
        FZ_CHECK(parloco_check_rigid_transform(pose) == PARLOCO_OK);
        FZ_CHECK(residuals[s] >= 0.0 && (base_sides == NULL || fitted || residuals[s] <= tolerance));
        for (k = 0; k < 9; ++k) {
            FZ_CHECK(fz_in_angle_range(q[k]));
            if (sensed[k]) { /* a solution reproduces every sensed reading */
                FZ_CHECK(fabs(parloco_wrap_angle(parloco_wrap_angle(joints[k]) - q[k])) <= 1e-6);
            }
        }
        /* its feet, from its joints, in the base frame, match the reported feet and the base */
        fz_body_feet(model, q, body_feet);
        for (k = 0; k < 3; ++k) {
            double mapped[3];
            int j;
            for (j = 0; j < 3; ++j) {
                mapped[j] = pose[4 * j] * body_feet[3 * k] + pose[4 * j + 1] * body_feet[3 * k + 1]
                          + pose[4 * j + 2] * body_feet[3 * k + 2] + pose[4 * j + 3];
                FZ_CHECK(fabs(mapped[j] - f[3 * k + j]) <= 1e-9 * scale);
            }
            FZ_CHECK(fabs(f[3 * k + 2]) <= 1e-9 * scale); /* the base plane is z = 0 */
            if (base_sides != NULL) {
                FZ_CHECK(fabs(fz_dist(f + 3 * k, f + 3 * ((k + 1) % 3)) - sides[k])
                         <= (fitted ? residuals[s] : tolerance) + 1e-9 * scale);
            }
        }
    }
    /* the batch with the same mask gives the same result bit for bit (two items) */
    if (status != PARLOCO_BAD_INPUT && fz_int(r, 4) == 0) {
        static double b_poses[512], b_joints[288], b_feet[288];
        double in[18], b_res[32], b_closest[2];
        int b_stable[32], b_n[2], b_total[2], b_status[2], b_index[32], b_poses_n[2], b_consistent[2];
        for (k = 0; k < 9; ++k) {
            in[k] = joints[k];
            in[9 + k] = joints[k];
        }
        in[9 + fz_int(r, 9)] += fz_double(r, -0.1, 0.1);
        FZ_CHECK(parloco_strider_forward_displacement_batch(2, model, in, sensed, base_sides, tolerance, b_poses,
                                                            b_joints, b_feet, b_res, b_stable, b_n, b_total,
                                                            b_closest, b_status, b_index, b_poses_n,
                                                            b_consistent) == PARLOCO_OK);
        FZ_CHECK(b_status[0] == status && b_n[0] == n && b_total[0] == total);
        FZ_CHECK(b_poses_n[0] == n_poses && b_consistent[0] == consistent);
        for (k = 0; k < n; ++k) {
            FZ_CHECK(b_index[k] == pose_index[k]);
        }
        FZ_CHECK(fz_same(b_poses, poses, (size_t)(16 * n)) && fz_same(b_joints, solution_joints, (size_t)(9 * n)));
        FZ_CHECK(fz_same(b_closest, &closest, 1));
        FZ_CHECK(fz_status_in(b_status[1], S(PARLOCO_OK) | S(PARLOCO_NO_SOLUTION) | S(PARLOCO_BAD_INPUT)
                                               | S(PARLOCO_SINGULAR) | S(PARLOCO_NO_CONVERGENCE)));
    }
    /* the warm-started call: from an empty state it is the cold call bit for bit; then along a
     * perturbed reading, or from a garbage state, a valid result */
    if (status != PARLOCO_BAD_INPUT && fz_int(r, 4) == 0) {
        static double w_poses[256], w_joints[144], w_feet[144];
        parloco_strider_fk_warm_start warm;
        double w_res[16], w_closest, in[9];
        int w_stable[16], w_n, w_total, w_status, j, w_pose_index[16], w_n_poses, w_consistent;
        warm.n_roots = 0;
        w_status = parloco_strider_forward_displacement_warm(model, joints, sensed, base_sides, tolerance, w_poses,
                                                             w_joints, w_feet, w_res, w_stable, &w_n, &w_total,
                                                             &w_closest, w_pose_index, &w_n_poses, &w_consistent,
                                                             &warm);
        FZ_CHECK(w_status == status && w_n == n && w_total == total);
        FZ_CHECK(fz_same(w_poses, poses, (size_t)(16 * n)) && fz_same(w_joints, solution_joints, (size_t)(9 * n)));
        FZ_CHECK(warm.n_roots >= 0 && warm.n_roots <= 16);
        for (k = 0; k < 9; ++k) {
            in[k] = joints[k];
        }
        in[fz_int(r, 9)] += fz_double(r, -0.01, 0.01);
        if (fz_int(r, 3) == 0) { /* a state the library did not write */
            warm.n_roots = fz_int(r, 40) - 10;
            warm.shift = fz_int(r, 2) ? 0.0 : fz_double(r, -4.0, 4.0);
            for (j = 0; j < 16; ++j) {
                warm.re[j] = fz_int(r, 8) == 0 ? NAN : fz_double(r, -1e6, 1e6);
                warm.im[j] = fz_int(r, 2) ? 0.0 : fz_double(r, -1e3, 1e3);
            }
        }
        w_status = parloco_strider_forward_displacement_warm(model, in, sensed, base_sides, tolerance, w_poses,
                                                             w_joints, w_feet, w_res, w_stable, &w_n, &w_total,
                                                             &w_closest, w_pose_index, &w_n_poses, &w_consistent,
                                                             &warm);
        FZ_CHECK(fz_status_in(w_status, S(PARLOCO_OK) | S(PARLOCO_NO_SOLUTION) | S(PARLOCO_BAD_INPUT)
                                            | S(PARLOCO_SINGULAR) | S(PARLOCO_NO_CONVERGENCE)));
        FZ_CHECK(w_n >= 0 && w_n <= PARLOCO_STRIDER_MAX_FK_SOLUTIONS);
        for (j = 0; j < w_n; ++j) {
            FZ_CHECK(fz_finite(w_poses + 16 * j, 16) && parloco_check_rigid_transform(w_poses + 16 * j) == PARLOCO_OK);
        }
    }
    /* the 2-2-2 polynomial for any choice of unsensed joints */
    {
        double coefficients[17];
        const int unsensed[3] = {fz_int(r, 16) == 0 ? (int)fz_byte(r) - 128 : fz_int(r, 3), fz_int(r, 3),
                                 fz_int(r, 3)};
        const double offset = fz_int(r, 4) == 0 ? fz_double(r, -PI, PI) : 0.0;
        double readings[9];
        for (k = 0; k < 9; ++k) {
            readings[k] = isfinite(joints[k]) ? joints[k] : (fz_int(r, 2) ? joints[k] : 0.0);
        }
        fz_fill(coefficients, 17);
        status = parloco_strider_fk_polynomial(model, readings, unsensed, sides, offset, coefficients);
        FZ_CHECK(status == PARLOCO_OK || status == PARLOCO_BAD_INPUT);
        if (status == PARLOCO_OK) {
            FZ_CHECK(fz_finite(coefficients, 17));
        } else {
            FZ_CHECK(fz_untouched(coefficients, 17) || fz_all_nan(coefficients, 17));
        }
    }
    /* the two-leg check's circle against a sphere */
    {
        double points[6], angles[2], centre[3];
        int n_points = -9;
        const int leg = fz_int(r, 16) == 0 ? (int)fz_byte(r) - 128 : fz_int(r, 3);
        const int unsensed = fz_int(r, 16) == 0 ? (int)fz_byte(r) - 128 : fz_int(r, 3);
        const double radius = fz_int(r, 4) == 0 ? fz_double(r, 0.0, 3.0) : sides[fz_int(r, 3)];
        for (k = 0; k < 3; ++k) {
            centre[k] = fz_int(r, 4) == 0 ? fz_double(r, -2.0, 2.0) : truth_feet[k];
        }
        status = parloco_strider_fk_circle_sphere_points(model, leg, joints + 3 * (leg >= 0 && leg < 3 ? leg : 0),
                                                         unsensed, centre, radius, points, angles, &n_points);
        FZ_CHECK(status == PARLOCO_OK || status == PARLOCO_BAD_INPUT);
        if (status == PARLOCO_OK) {
            FZ_CHECK(n_points >= -1 && n_points <= 2);
            FZ_CHECK(fz_finite(points, (size_t)(3 * (n_points < 0 ? 1 : n_points))));
            FZ_CHECK(fz_finite(angles, (size_t)(n_points < 0 ? 1 : n_points)));
        } else {
            FZ_CHECK(n_points == 0);
        }
    }
    {
        double body_feet[9], pose[16], degeneracy[2];
        for (k = 0; k < 9; ++k) {
            body_feet[k] = fz_int(r, 8) == 0 ? fz_double(r, -2.0, 2.0) : truth_feet[k];
        }
        parloco_strider_pose_from_feet(body_feet, pose, degeneracy);
        if (fz_finite(body_feet, 9) && fz_max_abs(body_feet, 9) <= FZ_RANGE && degeneracy[0] > 1e-9
            && degeneracy[1] > 1e-9 * degeneracy[0]) {
            FZ_CHECK(fz_finite(pose, 16));
        }
    }
}

/* ---- STriDER: instantaneous kinematics ---- */

static void fuzz_jacobian(fz_reader *r, const double model[34], const double geometry[21])
{
    double joints[9], J_x[54], J_q[9], b_J_x[162], b_J_q[27], report[4], twist[6], pose[16], rates[9],
        foot_rates[9], out_twist[6], residual, many[27];
    int active[9], status, k, leg, b_status[3];
    const int null_arg = fz_byte(r) == 0x5a ? fz_int(r, 4) : -1;
    fz_joints(r, joints);
    fz_pose(r, pose);
    {
        const unsigned bits = fz_int(r, 4) == 0 ? (fz_u16(r) & 511u) : (511u & ~(1u << fz_int(r, 9))
                                                                         & ~(fz_int(r, 2) ? (1u << fz_int(r, 9)) : 0u));
        for (k = 0; k < 9; ++k) {
            active[k] = (int)((bits >> k) & 1u);
        }
        if (fz_int(r, 32) == 0) {
            active[fz_int(r, 9)] = (int)fz_byte(r) - 128; /* not 0/1 */
        }
    }
    for (k = 0; k < 6; ++k) {
        twist[k] = fz_double(r, -1.0, 1.0);
    }
    /* Jacobians */
    status = parloco_strider_jacobians(null_arg == 0 ? NULL : model, null_arg == 1 ? NULL : joints,
                                       null_arg == 2 ? NULL : J_x, null_arg == 3 ? NULL : J_q);
    FZ_CHECK(fz_status_in(status, S(PARLOCO_OK) | S(PARLOCO_SINGULAR) | S(PARLOCO_BAD_INPUT)));
    if (null_arg >= 0) {
        FZ_CHECK(status == PARLOCO_BAD_INPUT);
        return;
    }
    if (status == PARLOCO_OK) {
        FZ_CHECK(fz_finite(J_x, 54) && fz_finite(J_q, 9));
        for (k = 0; k < 9; ++k) { /* Sr is a unit direction */
            const double *row = J_x + 6 * k + 3;
            FZ_CHECK(fabs(row[0] * row[0] + row[1] * row[1] + row[2] * row[2] - 1.0) <= 1e-9);
        }
    } else if (status == PARLOCO_BAD_INPUT) {
        FZ_CHECK(fz_all_nan(J_x, 54) && fz_all_nan(J_q, 9));
        FZ_CHECK(!fz_finite(joints, 9));
    } else { /* SINGULAR: the knee row of a leg with its foot on the flexure joint is NaN */
        for (leg = 0; leg < 3; ++leg) {
            FZ_CHECK(fz_finite(J_x + 18 * leg, 12) && fz_finite(J_q + 3 * leg, 2));
        }
    }
    {
        const size_t count = (size_t)fz_int(r, 4);
        const size_t stride = fz_int(r, 2) ? 0 : 9;
        size_t item;
        for (item = 0; item < 3; ++item) {
            for (k = 0; k < 9; ++k) {
                many[9 * item + k] = joints[k];
            }
            if (item > 0) {
                many[9 * item + fz_int(r, 9)] = fz_double(r, -PI, PI);
            }
        }
        FZ_CHECK(parloco_strider_jacobians_batch(count, model, many, stride, b_J_x, b_J_q, b_status) == PARLOCO_OK);
        for (item = 0; item < count; ++item) {
            FZ_CHECK(parloco_strider_jacobians(model, many + stride * item, J_x, J_q) == b_status[item]);
            FZ_CHECK(fz_same(J_x, b_J_x + 54 * item, 54) && fz_same(J_q, b_J_q + 9 * item, 9));
        }
    }
    /* conditioning */
    {
        const double tolerance = fz_int(r, 4) == 0 ? fz_double(r, 0.0, 1e-2) : PARLOCO_STRIDER_RANK_TOLERANCE;
        double b_report[12];
        int count_active = 0, mask_ok = 1;
        for (k = 0; k < 9; ++k) {
            mask_ok = mask_ok && (active[k] == 0 || active[k] == 1);
            count_active += active[k] == 1;
        }
        status = parloco_strider_jacobian_conditioning(model, joints, active, tolerance, report);
        FZ_CHECK(fz_status_in(status, S(PARLOCO_OK) | S(PARLOCO_SINGULAR) | S(PARLOCO_BAD_INPUT)));
        if (!mask_ok || count_active < 6 || !(tolerance >= 0.0) || !fz_finite(joints, 9)) {
            FZ_CHECK(status == PARLOCO_BAD_INPUT);
        }
        if (status == PARLOCO_OK) {
            FZ_CHECK(fz_finite(report, 4));
            FZ_CHECK(report[2] > tolerance && report[2] <= 1.0 + 1e-12 && report[3] > tolerance);
        } else if (status == PARLOCO_BAD_INPUT) {
            FZ_CHECK(fz_all_nan(report, 4));
        } else {
            FZ_CHECK(fz_finite(report, 4) || fz_all_nan(report, 4));
        }
        if (status != PARLOCO_BAD_INPUT) {
            FZ_CHECK(parloco_strider_jacobian_conditioning_batch(1, model, joints, 0, active, tolerance, b_report,
                                                                 b_status) == PARLOCO_OK);
            FZ_CHECK(b_status[0] == status && fz_same(b_report, report, 4));
        }
    }
    /* joint rates, body frame or global frame, with and without the foot rates */
    {
        const int global = fz_int(r, 2);
        const int with_feet = fz_int(r, 2);
        const double *o_T_b = global ? pose : NULL;
        double b_rates[9], b_foot[9];
        status = parloco_strider_joint_rates(model, joints, twist, o_T_b, rates, with_feet ? foot_rates : NULL);
        FZ_CHECK(fz_status_in(status, S(PARLOCO_OK) | S(PARLOCO_SINGULAR) | S(PARLOCO_BAD_INPUT)));
        if (status == PARLOCO_OK) {
            FZ_CHECK(fz_finite(rates, 9));
            if (with_feet) {
                FZ_CHECK(fz_finite(foot_rates, 9));
            }
        } else if (status == PARLOCO_BAD_INPUT) {
            FZ_CHECK(fz_all_nan(rates, 9));
            if (with_feet) {
                FZ_CHECK(fz_all_nan(foot_rates, 9));
            }
        } else { /* SINGULAR: NaN where J_q vanishes, finite elsewhere */
            FZ_CHECK(parloco_strider_jacobians(model, joints, J_x, J_q) != PARLOCO_BAD_INPUT);
            for (k = 0; k < 9; ++k) {
                const double *g = geometry + 7 * (k / 3);
                if (fabs(J_q[k]) > PARLOCO_STRIDER_RANK_TOLERANCE * (g[3] + g[4])) {
                    FZ_CHECK(isfinite(rates[k]));
                } else {
                    FZ_CHECK(isnan(rates[k]));
                }
            }
        }
        FZ_CHECK(parloco_strider_joint_rates_batch(1, model, joints, 0, twist, 0, o_T_b, 0, b_rates,
                                                   with_feet ? b_foot : NULL, b_status) == PARLOCO_OK);
        FZ_CHECK(b_status[0] == status && fz_same(b_rates, rates, 9));
        if (with_feet) {
            FZ_CHECK(fz_same(b_foot, foot_rates, 9));
        }
    }
    /* body twist from (some of) those rates */
    {
        const int global = fz_int(r, 2);
        const double *o_T_b = global ? pose : NULL;
        double b_twist[6], b_residual;
        int mask_ok = 1, count_active = 0;
        for (k = 0; k < 9; ++k) {
            if (!isfinite(rates[k]) || fz_int(r, 16) == 0) {
                rates[k] = fz_double(r, -1.0, 1.0);
            }
            mask_ok = mask_ok && (active[k] == 0 || active[k] == 1);
            count_active += active[k] == 1;
        }
        residual = -1.0;
        status = parloco_strider_body_twist(model, joints, active, rates, o_T_b, out_twist,
                                            fz_int(r, 2) ? &residual : NULL);
        FZ_CHECK(fz_status_in(status, S(PARLOCO_OK) | S(PARLOCO_SINGULAR) | S(PARLOCO_BAD_INPUT)));
        if (!mask_ok || count_active < 6) {
            FZ_CHECK(status == PARLOCO_BAD_INPUT);
        }
        if (status == PARLOCO_OK) {
            FZ_CHECK(fz_finite(out_twist, 6));
            FZ_CHECK(residual == -1.0 || (isfinite(residual) && residual >= 0.0));
        } else {
            FZ_CHECK(fz_all_nan(out_twist, 6));
        }
        if (mask_ok && count_active >= 6) {
            FZ_CHECK(parloco_strider_body_twist_batch(1, model, joints, 0, active, rates, 0, o_T_b, 0, b_twist,
                                                      &b_residual, b_status) == PARLOCO_OK);
            FZ_CHECK(b_status[0] == status && fz_same(b_twist, out_twist, 6));
        }
    }
    /* the per-leg closed forms and the twist maps */
    {
        double screws[36], rows[18], jq[3], g[6], b[6];
        for (leg = 0; leg < 3; ++leg) {
            const double *leg_model = model + PARLOCO_STRIDER_LEG_MODEL_SIZE * leg;
            parloco_strider_jacobian_leg_joint_screws(leg_model, joints + 3 * leg, screws);
            parloco_strider_jacobian_leg_rows(leg_model, joints + 3 * leg, rows, jq);
            if (fz_finite(joints + 3 * leg, 3) && fz_max_abs(joints + 3 * leg, 3) <= FZ_RANGE) {
                FZ_CHECK(fz_finite(screws, 36));
            }
        }
        parloco_strider_twist_to_global(pose, twist, g);
        parloco_strider_twist_to_body(pose, g, b);
        if (parloco_check_rigid_transform(pose) == PARLOCO_OK && fz_finite(twist, 6)
            && fz_max_abs(twist, 6) <= FZ_RANGE) {
            for (k = 0; k < 6; ++k) { /* the two maps are inverses for a rotation */
                FZ_CHECK(fabs(b[k] - twist[k]) <= 1e-8 * (1.0 + fz_max_abs(twist, 6)));
            }
        }
    }
}

void parloco_fuzz_strider(const uint8_t *data, size_t size)
{
    double geometry[PARLOCO_STRIDER_GEOMETRY_SIZE], model[PARLOCO_STRIDER_MODEL_SIZE];
    fz_reader r;
    int status, which;
    r.data = data;
    r.size = size;
    r.pos = 0;
    which = fz_int(&r, 8);
    if (which == 0) {
        fuzz_common(&r);
        fuzz_roots(&r);
        return;
    }
    fz_geometry(&r, geometry);
    status = parloco_strider_model_init(fz_byte(&r) == 0x5a ? NULL : geometry, model);
    check_model(geometry, status, model);
    if (status != PARLOCO_OK) { /* every entry point refuses an invalid model */
        double pose[16], joints[9], feet[9] = {0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0};
        const int knee[3] = {1, 1, 1}, rotator[3] = {1, 1, 1};
        parloco_strider_body_pose(0.0, 0.0, 0.0, feet, pose);
        FZ_CHECK(parloco_strider_inverse_displacement(model, pose, feet, knee, rotator, joints, NULL)
                 == PARLOCO_BAD_INPUT);
        FZ_CHECK(fz_all_nan(joints, 9));
        return;
    }
    switch (which % 4) {
    case 1: fuzz_ik(&r, model, geometry); break;
    case 2: fuzz_fk(&r, model, geometry); break;
    case 3: fuzz_jacobian(&r, model, geometry); break;
    default: fuzz_feet(&r, model, geometry); break;
    }
}
