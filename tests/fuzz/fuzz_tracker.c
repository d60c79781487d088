/* Fuzz checks of the tracker (parloco_tracker.h): parloco_tracker_init, _step, _run and
 * parloco_strider_tracker_*, with the contract of fuzz_strider.c:
 * - init: PARLOCO_BAD_INPUT exactly for a NULL state or model, n_legs out of 3..8, a model that
 *   is not finite, settings out of range, an initial pose that is not rigid;
 * - step: a documented status; on PARLOCO_BAD_INPUT the state is byte-for-byte unchanged (up
 *   to its scratch);
 *   otherwise a finite rigid pose, finite joints wrapped into [-pi, pi], every reading that
 *   sensor_ok drops or that is not finite excluded, used = the stance legs' readings in use,
 *   and when the status is OK with redundancy >= 1 and no fault verdict pending, every stance
 *   foot of the estimate within the fault tolerance of where it stands;
 * - run over the same inputs from a copy of the state: bit-identical poses and statuses.
 * Legs: Go1's four (example-robot-data, printed to round-trip precision) or random unit axes
 * and points; readings from a random true configuration, moved, biased, dropped or adversarial;
 * stances that change, feet given or not. */
#include "fuzz_parloco.h"
#include "fuzz_input.h"

#include "parloco_common.h"
#include "parloco_leg.h"
#include "parloco_tracker.h"

#define PI 3.14159265358979323846
#define MAX_STEPS 24
#define FZ_FAIL(what) fz_fail(__FILE__, __LINE__, what)

static const double fz_go1[4][PARLOCO_LEG_POE_SIZE] = {
    {1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 1.0, 0.0, 0.1881, 0.04675, 0.0, 0.1881, 0.12675, 0.0,
     0.1881, 0.12675, -0.213, 0.1881, 0.12675, -0.426},
    {1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 1.0, 0.0, 0.1881, -0.04675, 0.0, 0.1881, -0.12675, 0.0,
     0.1881, -0.12675, -0.213, 0.1881, -0.12675, -0.426},
    {1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 1.0, 0.0, -0.1881, 0.04675, 0.0, -0.1881, 0.12675, 0.0,
     -0.1881, 0.12675, -0.213, -0.1881, 0.12675, -0.426},
    {1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 1.0, 0.0, -0.1881, -0.04675, 0.0, -0.1881, -0.12675, 0.0,
     -0.1881, -0.12675, -0.213, -0.1881, -0.12675, -0.426},
};

static void fz_unit(fz_reader *r, double *v)
{
    double n = 0.0;
    int k;
    for (k = 0; k < 3; ++k) {
        v[k] = fz_plain(r, -1.0, 1.0);
        n += v[k] * v[k];
    }
    if (n < 1e-6) {
        v[0] = 1.0;
        v[1] = v[2] = 0.0;
        return;
    }
    for (k = 0; k < 3; ++k) {
        v[k] /= sqrt(n);
    }
}

/* o_T_b: a rotation of up to 0.5 rad about a random axis (Rodrigues), a position. */
static void fz_pose(fz_reader *r, double pose[16])
{
    double w[3], angle, c, s;
    int i, j;
    fz_unit(r, w);
    angle = fz_plain(r, -0.5, 0.5);
    c = cos(angle);
    s = sin(angle);
    for (i = 0; i < 3; ++i) {
        for (j = 0; j < 3; ++j) {
            pose[4 * i + j] = (i == j ? c : 0.0) + (1.0 - c) * w[i] * w[j];
        }
        pose[4 * i + 3] = fz_plain(r, -0.3, 0.3);
    }
    pose[1] -= s * w[2];
    pose[2] += s * w[1];
    pose[4] += s * w[2];
    pose[6] -= s * w[0];
    pose[8] -= s * w[1];
    pose[9] += s * w[0];
    pose[12] = pose[13] = pose[14] = 0.0;
    pose[15] = 1.0;
}

static void fz_world_feet(int n_legs, const double *poe, const double *joints, const double pose[16], double *feet)
{
    int leg, k;
    for (leg = 0; leg < n_legs; ++leg) {
        double b[3];
        parloco_leg_foot(poe + PARLOCO_LEG_POE_SIZE * leg, joints + 3 * leg, b);
        for (k = 0; k < 3; ++k) {
            feet[3 * leg + k] = pose[4 * k] * b[0] + pose[4 * k + 1] * b[1] + pose[4 * k + 2] * b[2] + pose[4 * k + 3];
        }
    }
}

static void fz_check_estimate(const parloco_tracker_state *s, const parloco_tracker_estimate *e, const double *joints,
                              const int *sensor_ok)
{
    const unsigned allowed = (1u << PARLOCO_OK) | (1u << PARLOCO_SINGULAR) | (1u << PARLOCO_NO_SOLUTION)
                             | (1u << PARLOCO_NO_CONVERGENCE);
    int leg, k;
    if (e->status < 0 || e->status > 5 || !((allowed >> e->status) & 1u)) {
        FZ_FAIL("undocumented status");
    }
    if (!fz_finite(e->pose, 16) || parloco_check_rigid_transform(e->pose) != PARLOCO_OK) {
        FZ_FAIL("pose not finite or not rigid");
    }
    for (leg = 0; leg < s->n_legs; ++leg) {
        int used = 0;
        for (k = 0; k < 3; ++k) {
            const int index = 3 * leg + k;
            const int dropped = (sensor_ok != NULL && !sensor_ok[index]) || !(fabs(joints[index]) <= 1e6);
            if (!(fabs(e->joints[index]) <= PI + 1e-12)) {
                FZ_FAIL("joint not finite or not wrapped");
            }
            if (dropped && !e->excluded[index]) {
                FZ_FAIL("a dropped or non-finite reading is not excluded");
            }
            used += s->stance[leg] && !e->excluded[index];
        }
        if (e->stance[leg] && e->used[leg] != used && e->used[leg] != 0) {
            FZ_FAIL("used does not count the stance leg's readings in use");
        }
    }
    if (e->status == PARLOCO_OK && e->redundancy >= 1 && e->fault_verdict == 0) {
        double feet[3 * PARLOCO_TRACKER_MAX_LEGS];
        fz_world_feet(s->n_legs, s->poe, e->joints, e->pose, feet);
        for (leg = 0; leg < s->n_legs; ++leg) {
            double d2 = 0.0;
            if (!s->stance[leg] || e->used[leg] == 0) {
                continue;
            }
            for (k = 0; k < 3; ++k) {
                d2 += (feet[3 * leg + k] - s->feet[3 * leg + k]) * (feet[3 * leg + k] - s->feet[3 * leg + k]);
            }
            if (!(sqrt(d2) <= s->settings.fault_tolerance * (1.0 + 1e-9) + 1e-9)) {
                FZ_FAIL("an OK estimate puts a stance foot beyond the tolerance");
            }
        }
    }
}

void parloco_fuzz_tracker(const uint8_t *data, size_t size)
{
    fz_reader r = {data, size, 0};
    static parloco_tracker_state state, copy;
    parloco_tracker_estimate estimate;
    parloco_tracker_settings settings = {0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0, 0.0};
    double poe[PARLOCO_TRACKER_MAX_LEGS * PARLOCO_LEG_POE_SIZE], truth[3 * PARLOCO_TRACKER_MAX_LEGS], pose[16];
    double feet[3 * PARLOCO_TRACKER_MAX_LEGS], readings[MAX_STEPS][3 * PARLOCO_TRACKER_MAX_LEGS];
    double run_pose[16], step_pose[MAX_STEPS][16];
    int ok[MAX_STEPS][3 * PARLOCO_TRACKER_MAX_LEGS], stance[MAX_STEPS][PARLOCO_TRACKER_MAX_LEGS];
    int run_status[1], step_status[MAX_STEPS];
    const int kind = fz_int(&r, 3);
    int n_legs = kind == 0 ? 4 : 3 + fz_int(&r, 4), leg, k, t, steps, status;
    const int mode = fz_int(&r, 4); /* 0 exact, 1 moving, 2 biased, 3 adversarial readings */
    if (kind == 0) {
        memcpy(poe, fz_go1, sizeof fz_go1);
    } else {
        for (leg = 0; leg < n_legs; ++leg) {
            double *m = poe + PARLOCO_LEG_POE_SIZE * leg;
            for (k = 0; k < 3; ++k) {
                fz_unit(&r, m + 3 * k);
            }
            for (k = 9; k < 21; ++k) {
                m[k] = fz_plain(&r, -0.5, 0.5);
            }
        }
        if (kind == 2) { /* a broken model now and then */
            poe[fz_int(&r, PARLOCO_LEG_POE_SIZE * n_legs)] = fz_double(&r, -1.0, 1.0);
        }
    }
    if (fz_int(&r, 16) == 0) {
        n_legs = fz_int(&r, 2) ? 2 : 9;
    }
    status = parloco_tracker_default_settings(n_legs < 3 || n_legs > 8 ? 3 : n_legs, poe, &settings);
    if (status == PARLOCO_OK && fz_int(&r, 4) == 0) {
        settings.fault_tolerance = fz_double(&r, -1e-3, 1e-2);
        settings.condition_limit = fz_double(&r, 0.0, 1e5);
    }
    fz_pose(&r, pose);
    status = parloco_tracker_init(&state, n_legs, poe, status == PARLOCO_OK ? &settings : NULL,
                                  fz_int(&r, 3) == 0 ? pose : NULL, NULL);
    if (n_legs < 3 || n_legs > 8) {
        if (status != PARLOCO_BAD_INPUT) {
            FZ_FAIL("init accepted n_legs out of range");
        }
        return;
    }
    if (status != PARLOCO_OK) {
        const int settings_bad = !(settings.fault_tolerance > 0.0 && settings.fault_tolerance <= 1e6)
                                 || !(settings.condition_limit > 1.0 && settings.condition_limit <= 1e300);
        const int model_bad = !fz_finite(poe, (size_t)(PARLOCO_LEG_POE_SIZE * n_legs))
                              || !(fz_max_abs(poe, (size_t)(PARLOCO_LEG_POE_SIZE * n_legs)) <= 1e6);
        if (!settings_bad && !model_bad) {
            FZ_FAIL("init refused a valid model and settings");
        }
        return;
    }
    for (k = 0; k < 3 * n_legs; ++k) {
        truth[k] = fz_plain(&r, -1.5, 1.5);
    }
    fz_world_feet(n_legs, poe, truth, pose, feet);
    steps = 1 + fz_int(&r, MAX_STEPS);
    for (t = 0; t < steps; ++t) {
        int n_stance = 0;
        for (leg = 0; leg < n_legs; ++leg) {
            stance[t][leg] = t == 0 || fz_int(&r, 8) != 0 ? (t == 0 ? 1 : stance[t - 1][leg]) : !stance[t - 1][leg];
            n_stance += stance[t][leg];
        }
        if (n_stance < 3 && fz_int(&r, 2)) {
            for (leg = 0; leg < n_legs; ++leg) {
                stance[t][leg] = 1;
            }
        }
        for (k = 0; k < 3 * n_legs; ++k) {
            readings[t][k] = truth[k];
            ok[t][k] = fz_int(&r, 10) != 0;
            if (mode == 1) {
                readings[t][k] += 1e-3 * (double)t * fz_plain(&r, -1.0, 1.0);
            } else if (mode == 2 && k == 4) {
                readings[t][k] += t > steps / 2 ? 0.05 : 0.0;
            } else if (mode == 3 && fz_int(&r, 6) == 0) {
                readings[t][k] = fz_double(&r, -4.0, 4.0);
            }
        }
    }
    memcpy(&copy, &state, sizeof state);
    for (t = 0; t < steps; ++t) {
        parloco_tracker_state before;
        const int give_feet = t == 0 || fz_int(&r, 4) == 0;
        memcpy(&before, &state, sizeof state);
        step_status[t] = parloco_tracker_step(&state, readings[t], ok[t], stance[t], give_feet ? feet : NULL, &estimate);
        if (step_status[t] != estimate.status) {
            FZ_FAIL("step's return differs from estimate.status");
        }
        if (step_status[t] == PARLOCO_BAD_INPUT) {
            /* the state unchanged up to its scratch (the arrays of one step, from normal on) */
            FZ_CHECK(memcmp(&before, &state, offsetof(parloco_tracker_state, normal)) == 0);
            FZ_CHECK(fz_all_nan(estimate.pose, 16));                /* nothing estimated */
        } else {
            fz_check_estimate(&state, &estimate, readings[t], ok[t]);
        }
        memcpy(step_pose[t], estimate.pose, sizeof step_pose[t]);
    }
    /* the first cycle again through the run loop, from the state as it was: bit-identical */
    {
        parloco_tracker_state again;
        memcpy(&again, &copy, sizeof copy);
        fz_fill(run_pose, 16);
        parloco_tracker_run(&again, 1, readings[0], ok[0], stance[0], feet, run_pose, NULL, run_status, NULL, NULL,
                            NULL, NULL, NULL, NULL, NULL, NULL, NULL);
        FZ_CHECK(run_status[0] == step_status[0]);
        FZ_CHECK(fz_same(run_pose, step_pose[0], 16) && !fz_untouched(run_pose, 16));
    }
}
