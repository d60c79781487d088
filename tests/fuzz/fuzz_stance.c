/* Fuzz checks of the public C entry points of parloco_stance_fit.h, with the contract of
 * fuzz_strider.c: a documented status, NaN outputs on failure, finite and verified outputs on
 * success (a rigid pose whose residuals are the harness's own |R b + t - w|, no worse than the
 * centroid-aligned identity, exact for an exactly rigid motion; a re-solved joint no farther
 * from the target than its reading; batches bit-identical to single calls). */
#include "fuzz_parloco.h"
#include "fuzz_input.h"

#include "parloco_common.h"
#include "parloco_leg.h"
#include "parloco_stance_fit.h"

#define PI 3.14159265358979323846
#define S(x) (1u << (x))
#define MAX_POINTS 10

static int fz_status_in(int status, unsigned allowed)
{
    return status >= 0 && status < 16 && ((allowed >> status) & 1u);
}

/* A unit axis, or (rarely) anything. */
static void fz_axis(fz_reader *r, double w[3])
{
    double norm;
    int k;
    for (k = 0; k < 3; ++k) {
        w[k] = fz_int(r, 16) == 0 ? fz_double(r, -2.0, 2.0) : fz_plain(r, -1.0, 1.0);
    }
    norm = sqrt(w[0] * w[0] + w[1] * w[1] + w[2] * w[2]);
    if (norm > 1e-3 && norm < 1e3 && fz_int(r, 8) != 0) {
        for (k = 0; k < 3; ++k) {
            w[k] /= norm;
        }
    }
}

/* 1 when the model's three axes are unit vectors (a leg of rotations). */
static int fz_unit_axes(const double poe[PARLOCO_LEG_POE_SIZE])
{
    int k;
    for (k = 0; k < 3; ++k) {
        const double n = poe[3 * k] * poe[3 * k] + poe[3 * k + 1] * poe[3 * k + 1] + poe[3 * k + 2] * poe[3 * k + 2];
        if (!(fabs(n - 1.0) <= 1e-12)) {
            return 0;
        }
    }
    return 1;
}

static void fz_leg_model(fz_reader *r, double poe[PARLOCO_LEG_POE_SIZE])
{
    int k;
    for (k = 0; k < 3; ++k) {
        fz_axis(r, poe + 3 * k);
    }
    for (k = 9; k < PARLOCO_LEG_POE_SIZE; ++k) {
        poe[k] = fz_int(r, 16) == 0 ? fz_double(r, -1.0, 1.0) : fz_plain(r, -0.5, 0.5);
    }
}

/* A rotation from a quaternion drawn from the input. */
static void fz_rotation(fz_reader *r, double rotation[9])
{
    double q[4], n = 0.0;
    int k;
    for (k = 0; k < 4; ++k) {
        q[k] = fz_plain(r, -1.0, 1.0);
        n += q[k] * q[k];
    }
    if (!(n > 1e-6)) {
        q[0] = 1.0;
        n = 1.0;
    }
    rotation[0] = (q[0] * q[0] + q[1] * q[1] - q[2] * q[2] - q[3] * q[3]) / n;
    rotation[1] = 2.0 * (q[1] * q[2] - q[0] * q[3]) / n;
    rotation[2] = 2.0 * (q[1] * q[3] + q[0] * q[2]) / n;
    rotation[3] = 2.0 * (q[1] * q[2] + q[0] * q[3]) / n;
    rotation[4] = (q[0] * q[0] - q[1] * q[1] + q[2] * q[2] - q[3] * q[3]) / n;
    rotation[5] = 2.0 * (q[2] * q[3] - q[0] * q[1]) / n;
    rotation[6] = 2.0 * (q[1] * q[3] - q[0] * q[2]) / n;
    rotation[7] = 2.0 * (q[2] * q[3] + q[0] * q[1]) / n;
    rotation[8] = (q[0] * q[0] - q[1] * q[1] - q[2] * q[2] + q[3] * q[3]) / n;
}

/* World points: a rigid motion of the body points (exact, or with noise), or anything. */
static int fz_world(fz_reader *r, size_t n, const double *body, double *world)
{
    const int mode = fz_int(r, 4);
    double rotation[9], t[3];
    size_t i;
    int k;
    fz_rotation(r, rotation);
    for (k = 0; k < 3; ++k) {
        t[k] = fz_plain(r, -5.0, 5.0);
    }
    for (i = 0; i < n; ++i) {
        for (k = 0; k < 3; ++k) {
            world[3 * i + k] = rotation[3 * k] * body[3 * i] + rotation[3 * k + 1] * body[3 * i + 1]
                             + rotation[3 * k + 2] * body[3 * i + 2] + t[k];
            if (mode == 1) {
                world[3 * i + k] += fz_plain(r, -1e-3, 1e-3);
            } else if (mode == 2 && fz_int(r, 8) == 0) {
                world[3 * i + k] = fz_double(r, -10.0, 10.0);
            }
        }
    }
    return mode == 0;
}

static double fz_sum_of_squares(size_t n, const double *body, const double *world, const double pose[16])
{
    double sum = 0.0;
    size_t i;
    int k;
    for (i = 0; i < n; ++i) {
        for (k = 0; k < 3; ++k) {
            const double e = pose[4 * k] * body[3 * i] + pose[4 * k + 1] * body[3 * i + 1]
                           + pose[4 * k + 2] * body[3 * i + 2] + pose[4 * k + 3] - world[3 * i + k];
            sum += e * e;
        }
    }
    return sum;
}

/* The contract of parloco_stance_fit_points's outputs for a given status. */
static void fz_check_fit(int status, size_t n, const double *body, const double *world, const double pose[16],
                         const double *residuals, int exact)
{
    FZ_CHECK(fz_status_in(status, S(PARLOCO_OK) | S(PARLOCO_BAD_INPUT) | S(PARLOCO_SINGULAR)
                                      | S(PARLOCO_NO_CONVERGENCE)));
    if (status != PARLOCO_OK) {
        FZ_CHECK(fz_all_nan(pose, 16));
        /* residuals of a count above the cap are not written (their size is not trusted) */
        FZ_CHECK(n > PARLOCO_STANCE_MAX_LEGS ? fz_untouched(residuals, n) : fz_all_nan(residuals, n));
        return;
    }
    {
        double centred[16] = {1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0};
        double scale = 1.0, fit, identity;
        size_t i;
        int k;
        FZ_CHECK(fz_finite(pose, 16) && fz_finite(residuals, n));
        FZ_CHECK(parloco_check_rigid_transform(pose) == PARLOCO_OK);
        for (i = 0; i < n; ++i) {
            double e[3];
            for (k = 0; k < 3; ++k) {
                e[k] = pose[4 * k] * body[3 * i] + pose[4 * k + 1] * body[3 * i + 1]
                     + pose[4 * k + 2] * body[3 * i + 2] + pose[4 * k + 3] - world[3 * i + k];
                centred[4 * k + 3] += (world[3 * i + k] - body[3 * i + k]) / (double)n;
                scale += fabs(body[3 * i + k]) + fabs(world[3 * i + k]);
            }
            FZ_CHECK(residuals[i] >= 0.0
                     && fabs(residuals[i] - sqrt(e[0] * e[0] + e[1] * e[1] + e[2] * e[2])) <= 1e-9 * scale);
        }
        fit = fz_sum_of_squares(n, body, world, pose);
        identity = fz_sum_of_squares(n, body, world, centred);
        FZ_CHECK(fit <= identity + 1e-9 * scale * scale);
        if (exact) {
            FZ_CHECK(fz_max_abs(residuals, n) <= 1e-8 * scale);
        }
    }
}

void parloco_fuzz_stance(const uint8_t *data, size_t size)
{
    fz_reader reader = {data, size, 0};
    fz_reader *r = &reader;
    const int which = fz_int(r, 3);
    const size_t n = (size_t)fz_int(r, MAX_POINTS + 1);
    double body[3 * MAX_POINTS], world[3 * MAX_POINTS], pose[16], residuals[MAX_POINTS];
    double poe[PARLOCO_LEG_POE_SIZE * MAX_POINTS], joints[3 * MAX_POINTS];
    size_t i;
    int k, status;
    fz_fill(pose, 16);
    fz_fill(residuals, MAX_POINTS);
    if (which == 0) {
        int exact;
        for (i = 0; i < 3 * n; ++i) {
            body[i] = fz_int(r, 16) == 0 ? fz_double(r, -2.0, 2.0) : fz_plain(r, -1.0, 1.0);
        }
        if (n > 0 && fz_int(r, 6) == 0) {  /* collinear or coincident */
            for (i = 1; i < n; ++i) {
                for (k = 0; k < 3; ++k) {
                    body[3 * i + k] = body[k] + (double)i * (fz_int(r, 2) ? body[3 + k] - body[k] : 0.0);
                }
            }
        }
        exact = fz_world(r, n, body, world);
        status = parloco_stance_fit_points(n, FZ_MAYBE_NULL(r, body), world, pose, residuals);
        fz_check_fit(status, n, body, world, pose, residuals, exact && fz_finite(body, 3 * n)
                     && fz_max_abs(body, 3 * n) <= 1e3);
    } else if (which == 1) {
        double batch_pose[32], batch_residuals[2 * MAX_POINTS], batch_joints[6 * MAX_POINTS];
        double batch_world[6 * MAX_POINTS];
        int batch_status[2];
        for (i = 0; i < n; ++i) {
            fz_leg_model(r, poe + PARLOCO_LEG_POE_SIZE * i);
            for (k = 0; k < 3; ++k) {
                joints[3 * i + k] = fz_int(r, 16) == 0 ? fz_double(r, -10.0, 10.0) : fz_plain(r, -PI, PI);
            }
            if (n <= PARLOCO_STANCE_MAX_LEGS && fz_finite(joints + 3 * i, 3)
                && fz_max_abs(joints + 3 * i, 3) <= PARLOCO_LEG_MAX_ANGLE) {
                parloco_leg_foot(poe + PARLOCO_LEG_POE_SIZE * i, joints + 3 * i, body + 3 * i);
            } else {
                body[3 * i] = body[3 * i + 1] = body[3 * i + 2] = 0.0;
            }
        }
        fz_world(r, n, body, world);
        status = parloco_stance_least_squares_pose(n, poe, joints, world, pose, residuals);
        FZ_CHECK(fz_status_in(status, S(PARLOCO_OK) | S(PARLOCO_BAD_INPUT) | S(PARLOCO_SINGULAR)
                                          | S(PARLOCO_NO_CONVERGENCE)));
        if (status == PARLOCO_OK) {
            fz_check_fit(status, n, body, world, pose, residuals, 0);
        } else {
            FZ_CHECK(fz_all_nan(pose, 16) && (n > PARLOCO_STANCE_MAX_LEGS || fz_all_nan(residuals, n)));
        }
        if (n <= MAX_POINTS) {
            for (i = 0; i < 3 * n; ++i) {
                batch_joints[i] = batch_joints[3 * n + i] = joints[i];
                batch_world[i] = batch_world[3 * n + i] = world[i];
            }
            parloco_stance_least_squares_pose_batch(2, n, poe, batch_joints, batch_world, batch_pose,
                                                    batch_residuals, batch_status);
            FZ_CHECK(batch_status[0] == status && batch_status[1] == status);
            FZ_CHECK(fz_same(batch_pose, pose, 16) && fz_same(batch_pose + 16, pose, 16));
            FZ_CHECK(n > PARLOCO_STANCE_MAX_LEGS
                     || (fz_same(batch_residuals, residuals, n) && fz_same(batch_residuals + n, residuals, n)));
        }
    } else {
        const int joint = fz_int(r, 8) == 0 ? fz_int(r, 7) - 2 : fz_int(r, 3);
        double target[3], angle = FZ_CANARY, distance = FZ_CANARY, q[3];
        fz_leg_model(r, poe);
        for (k = 0; k < 3; ++k) {
            joints[k] = fz_int(r, 16) == 0 ? fz_double(r, -10.0, 10.0) : fz_plain(r, -PI, PI);
            target[k] = fz_int(r, 16) == 0 ? fz_double(r, -2.0, 2.0) : fz_plain(r, -1.0, 1.0);
        }
        status = parloco_stance_refit_joint(FZ_MAYBE_NULL(r, poe), joints, joint, target, &angle, &distance);
        FZ_CHECK(fz_status_in(status, S(PARLOCO_OK) | S(PARLOCO_BAD_INPUT) | S(PARLOCO_SINGULAR)));
        if (status != PARLOCO_OK) {
            FZ_CHECK(isnan(angle) && isnan(distance));
            return;
        }
        FZ_CHECK(angle >= -PI && angle <= PI && distance >= 0.0 && isfinite(distance));
        if (fz_unit_axes(poe) && fz_max_abs(poe + 9, 12) <= 10.0 && fz_max_abs(joints, 3) <= 1e3
            && fz_max_abs(target, 3) <= 10.0) {
            double foot[3], reading;
            for (k = 0; k < 3; ++k) {
                q[k] = joints[k];
            }
            parloco_leg_foot(poe, q, foot);
            reading = sqrt((foot[0] - target[0]) * (foot[0] - target[0]) + (foot[1] - target[1]) * (foot[1] - target[1])
                           + (foot[2] - target[2]) * (foot[2] - target[2]));
            FZ_CHECK(!isfinite(reading) || distance <= reading + 1e-9);  /* joints[joint] is not read */
        }
    }
}
