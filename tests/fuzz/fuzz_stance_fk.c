/* Fuzz checks of parloco_stance_forward_displacement and its _warm and _batch variants
 * (parloco_stance.h: any three legs of revolute joints and point feet in stance, every
 * sensing case), with the contract of fuzz_strider.c:
 * - a documented status; PARLOCO_BAD_INPUT exactly when the input breaks a documented rule
 *   (NULL, NaN, non-unit axes, a mask outside the cases, both or neither of the feet's
 *   descriptions, distances against the triangle inequality, coincident or collinear world
 *   feet), and then nothing but the counts (0) and closest (HUGE_VAL) written;
 * - every solution: finite, a rigid pose, joints wrapped into (-pi, pi] that reproduce the
 *   sensed readings, feet = pose * foot(joints) (the harness's own parloco_leg_foot) to 1e-9 of
 *   the scale, feet at the given distances (within the residual of a fitted case or the
 *   tolerance), on the feet's plane, stable as documented where the margin is clear;
 * - pose_index numbered in order of first appearance, one index per distinct pose;
 * - slots beyond n_solutions untouched or NaN; the batch bit-identical to single calls; the
 *   warm call from an empty state bit-identical to the cold call, and from any state valid.
 * The legs: random unit axes and points (generic, or on the coordinate axes and a grid so that
 * axes meet, are parallel or perpendicular), and the product-of-exponentials models of real
 * robots below; the readings and feet from a random true configuration and pose, exact,
 * noisy or adversarial. */
#include "fuzz_parloco.h"
#include "fuzz_input.h"

#include "parloco_common.h"
#include "parloco_leg.h"
#include "parloco_stance.h"

#define PI 3.14159265358979323846
#define S(x) (1u << (x))
#define FK_SOLUTIONS PARLOCO_STANCE_MAX_FK_SOLUTIONS
#define FK_STATUSES (S(PARLOCO_OK) | S(PARLOCO_NO_SOLUTION) | S(PARLOCO_BAD_INPUT) | S(PARLOCO_SINGULAR) \
                     | S(PARLOCO_NO_CONVERGENCE))
#define INT_CANARY (-77)

/* Leg models (parloco_leg.h layout: w_1..3, q_1..3, p0) of real robots, from
 * Robot.from_urdf / Robot.from_description (parloco_gen), printed to round-trip precision. */
#define FZ_REAL_LEGS 14
static const double fz_real_legs[FZ_REAL_LEGS][PARLOCO_LEG_POE_SIZE] = {
    /* go1 (example-robot-data) */
    {1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 1.0, 0.0, 0.1881, 0.04675, 0.0, 0.1881, 0.12675, 0.0,
     0.1881, 0.12675, -0.213, 0.1881, 0.12675, -0.426},
    {1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 1.0, 0.0, 0.1881, -0.04675, 0.0, 0.1881, -0.12675, 0.0,
     0.1881, -0.12675, -0.213, 0.1881, -0.12675, -0.426},
    {1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 1.0, 0.0, -0.1881, 0.04675, 0.0, -0.1881, 0.12675, 0.0,
     -0.1881, 0.12675, -0.213, -0.1881, 0.12675, -0.426},
    {1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 1.0, 0.0, -0.1881, -0.04675, 0.0, -0.1881, -0.12675, 0.0,
     -0.1881, -0.12675, -0.213, -0.1881, -0.12675, -0.426},
    /* anymal_c (example-robot-data) */
    {1.0, 0.0, 0.0, 4.8965888601467475e-12, 1.0, -1.1978584490041664e-17,
     4.8965888601467475e-12, 1.0, -1.1978584490041664e-17, 0.2999, 0.104, 0.0,
     0.3598, 0.18780999999999998, -1.003925166110392e-18, 0.3598, 0.28811, -0.285,
     0.44775, 0.30116, -0.62297},
    {1.0, -2.0682310711021444e-13, 0.0, 4.924297902410041e-12, 1.0, -1.1978584996405526e-17,
     4.924297902410041e-12, 1.0, -1.1978584996405526e-17, -0.2999, 0.104, 0.0,
     -0.3597999999999977, 0.18781000000000164, 6.193348132800844e-15,
     -0.3598000000000244, 0.28811000000000164, -0.28499999999999376,
     -0.44775000000005893, 0.3011600000000041, -0.6229699999999847},
    {1.0, 0.0, 0.0, -4.8965888601467475e-12, 1.0, 1.1978584490041664e-17,
     -4.8965888601467475e-12, 1.0, 1.1978584490041664e-17, 0.2999, -0.104, 0.0,
     0.3598, -0.18780999999999998, -1.003925166110392e-18, 0.3598, -0.28811, -0.285,
     0.44775, -0.30116, -0.62297},
    {1.0, -2.0682310711021444e-13, 0.0, -4.868879817883454e-12, 1.0, 1.1978583983677803e-17,
     -4.868879817883454e-12, 1.0, 1.1978583983677803e-17, -0.2999, -0.104, 0.0,
     -0.35980000000000234, -0.1878099999999983, -6.195355983133065e-15,
     -0.35979999999997564, -0.2881099999999983, -0.2850000000000062,
     -0.44774999999994103, -0.3011599999999959, -0.6229700000000153},
    /* strider (robots/strider.toml) */
    {1.0, -6.123233995736766e-17, 6.123233995736766e-17, 0.0, -1.0, -6.123233995736766e-17,
     0.0, -1.0, -6.123233995736766e-17, 0.0935, 0.0, 0.0,
     0.187, -5.725223786013876e-18, 5.725223786013876e-18,
     0.18700000000000003, 2.4890946192669954e-17, -0.5, 0.1870000000000001, 1.0449298813724792e-16, -1.8},
    {-0.4999999999999998, 0.8660254037844388, 6.123233995736767e-17,
     0.8660254037844388, 0.49999999999999983, -6.123233995736767e-17,
     0.8660254037844388, 0.49999999999999983, -6.123233995736767e-17,
     -0.04674999999999998, 0.08097337525384501, 0.0,
     -0.09349999999999994, 0.16194675050769003, 5.725223786013876e-18,
     -0.09349999999999999, 0.16194675050769003, -0.5, -0.0935000000000001, 0.16194675050769006, -1.8},
    {-0.5000000000000004, -0.8660254037844384, 6.123233995736766e-17,
     -0.8660254037844384, 0.5000000000000004, -6.123233995736766e-17,
     -0.8660254037844384, 0.5000000000000004, -6.123233995736766e-17,
     -0.04675000000000004, -0.08097337525384499, 0.0,
     -0.09350000000000008, -0.16194675050768997, 5.725223786013876e-18,
     -0.09350000000000007, -0.16194675050769003, -0.5, -0.09350000000000004, -0.16194675050769014, -1.8},
    /* general3r (tests/robots/general3r.urdf) */
    {-0.2997199201077675, -0.5118149412913827, 0.8051170320900508,
     0.6634576639672379, 0.2620712919166003, 0.7008156434300677,
     -0.4221234310620473, -0.03401090176800312, -0.9059001421289944, 0.1266, 0.0876, -0.1016,
     0.16511473460869575, 0.019697204741785337, -0.10141128290296447,
     0.13484541463985228, -0.025263489826394446, 0.01543508722709401,
     -0.008435410575003743, 0.0911827025595495, 0.145579466301127},
    {-0.8179739624369908, -0.4724369507398565, 0.3282101831917388,
     -0.4836089217485845, -0.7007590431366538, 0.524460841500462,
     -0.5526239804793663, -0.18331041839145593, -0.8130215413556336, -0.0548, -0.0197, -0.0683,
     -0.12700534553639153, -0.11001344529677011, -0.1805850376256677,
     -0.06991585365520572, -0.1907456195072412, -0.1567580368912453,
     -0.06618637719079745, -0.09916567186609686, -0.06536758774393735},
    {0.19947471451049592, 0.08182479376037807, -0.9764806917686738,
     0.11118259884744092, 0.9574984451093557, -0.2661487503759794,
     0.5544699006652072, -0.4748222135176794, 0.6834522622732963, -0.032, -0.1378, -0.1124,
     -0.21874104479189294, 0.04151157053809196, -0.2623641719251472,
     -0.14196440869207222, 0.1165852108954897, -0.24281150784365158,
     -0.2649389269178878, 0.13116666605937954, -0.13404612257594783},
};
#define FZ_REAL_ROBOTS 4
/* first leg and number of legs of each robot in fz_real_legs */
static const int fz_real_robots[FZ_REAL_ROBOTS][2] = {{0, 4}, {4, 4}, {8, 3}, {11, 3}};

typedef struct {
    double poe[3 * PARLOCO_LEG_POE_SIZE], joints[9], distances[3], world[9], tolerance;
    int sensed[9];
    int has_distances, has_world;
} fk_input;

typedef struct {
    double poses[16 * FK_SOLUTIONS], joints[9 * FK_SOLUTIONS], feet[9 * FK_SOLUTIONS], residuals[FK_SOLUTIONS];
    double closest;
    int stable[FK_SOLUTIONS], pose_index[FK_SOLUTIONS], n, total, n_poses, consistent, status;
} fk_output;

static int fz_status_in(int status, unsigned allowed)
{
    return status >= 0 && status < 16 && ((allowed >> status) & 1u);
}

static double fz_dot3(const double *a, const double *b)
{
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

static void fz_cross3(const double *a, const double *b, double out[3])
{
    out[0] = a[1] * b[2] - a[2] * b[1];
    out[1] = a[2] * b[0] - a[0] * b[2];
    out[2] = a[0] * b[1] - a[1] * b[0];
}

static void fz_sub3(const double *a, const double *b, double out[3])
{
    out[0] = a[0] - b[0];
    out[1] = a[1] - b[1];
    out[2] = a[2] - b[2];
}

static double fz_distance3(const double *a, const double *b)
{
    double d[3];
    fz_sub3(a, b, d);
    return sqrt(fz_dot3(d, d));
}

static void fz_clear(fk_output *o)
{
    int k;
    fz_fill(o->poses, 16 * FK_SOLUTIONS);
    fz_fill(o->joints, 9 * FK_SOLUTIONS);
    fz_fill(o->feet, 9 * FK_SOLUTIONS);
    fz_fill(o->residuals, FK_SOLUTIONS);
    o->closest = FZ_CANARY;
    for (k = 0; k < FK_SOLUTIONS; ++k) {
        o->stable[k] = o->pose_index[k] = INT_CANARY;
    }
    o->n = o->total = o->n_poses = o->consistent = o->status = INT_CANARY;
}

/* ---- inputs ---- */

/* The 127 sensing masks of the cases (>= 6 sensed, >= 1 per leg). */
static int fk_mask_valid(const int sensed[9])
{
    int leg, k, total = 0;
    for (leg = 0; leg < 3; ++leg) {
        int n = 0;
        for (k = 0; k < 3; ++k) {
            n += sensed[3 * leg + k] != 0;
        }
        if (n == 0) {
            return 0;
        }
        total += n;
    }
    return total >= 6;
}

static void fk_mask(fz_reader *r, int sensed[9])
{
    /* sensed joints per leg of each case: 3-3-3, 3-3-2, 3-3-1, 3-2-2, 3-2-1, 2-2-2 */
    static const int cases[6][3] = {{3, 3, 3}, {3, 3, 2}, {3, 3, 1}, {3, 2, 2}, {3, 2, 1}, {2, 2, 2}};
    const int *counts = cases[fz_int(r, 6)];
    const int first = fz_int(r, 3), reversed = fz_int(r, 2);
    int leg, k;
    if (fz_int(r, 16) == 15) { /* any mask, valid or not, with any nonzero value as "sensed" */
        const unsigned bits = fz_u16(r);
        for (k = 0; k < 9; ++k) {
            sensed[k] = (bits >> k) & 1u ? (fz_int(r, 8) == 0 ? (int)fz_byte(r) - 128 : 1) : 0;
        }
        return;
    }
    for (leg = 0; leg < 3; ++leg) { /* the case's counts in any leg order, any joints unsensed */
        const int n = counts[(first + (reversed ? 3 - leg : leg)) % 3];
        const int skip = fz_int(r, 3), skip2 = (skip + 1 + fz_int(r, 2)) % 3;
        for (k = 0; k < 3; ++k) {
            sensed[3 * leg + k] = n == 3 || (k != skip && (n == 2 || k != skip2));
        }
    }
}

/* A leg: generic (random unit axes, points in a 1 m box) or structured (axes along the
 * coordinate axes, points on a 0.1 m grid: axes that meet, are parallel or perpendicular). */
static void fk_random_leg(fz_reader *r, double poe[PARLOCO_LEG_POE_SIZE])
{
    const int structured = fz_int(r, 3) == 0;
    int j, k;
    for (j = 0; j < 3; ++j) {
        double *w = poe + 3 * j, norm;
        if (structured) {
            w[0] = w[1] = w[2] = 0.0;
            w[fz_int(r, 3)] = fz_int(r, 2) ? 1.0 : -1.0;
            continue;
        }
        for (k = 0; k < 3; ++k) {
            w[k] = fz_plain(r, -1.0, 1.0);
        }
        norm = sqrt(fz_dot3(w, w));
        if (!(norm > 1e-3)) {
            w[0] = 0.0; w[1] = 0.0; w[2] = 1.0;
            norm = 1.0;
        }
        for (k = 0; k < 3; ++k) {
            w[k] /= norm;
        }
    }
    for (k = 9; k < PARLOCO_LEG_POE_SIZE; ++k) {
        poe[k] = structured ? 0.1 * (double)(fz_int(r, 7) - 3) : fz_plain(r, -0.5, 0.5);
    }
}

static void fk_legs(fz_reader *r, double poe[3 * PARLOCO_LEG_POE_SIZE])
{
    const int mode = fz_int(r, 8);
    int leg, k;
    if (mode <= 3) { /* three distinct legs of a real robot, in any order */
        const int robot = fz_int(r, FZ_REAL_ROBOTS);
        const int first = fz_real_robots[robot][0], n = fz_real_robots[robot][1];
        int chosen[3], others[8], n_others = 0;
        chosen[0] = fz_int(r, n);
        chosen[1] = (chosen[0] + 1 + fz_int(r, n - 1)) % n;
        for (k = 0; k < n; ++k) {
            if (k != chosen[0] && k != chosen[1]) {
                others[n_others++] = k;
            }
        }
        chosen[2] = others[fz_int(r, n_others)];
        for (leg = 0; leg < 3; ++leg) {
            for (k = 0; k < PARLOCO_LEG_POE_SIZE; ++k) {
                poe[PARLOCO_LEG_POE_SIZE * leg + k] = fz_real_legs[first + chosen[leg]][k];
            }
        }
    } else {
        for (leg = 0; leg < 3; ++leg) {
            fk_random_leg(r, poe + PARLOCO_LEG_POE_SIZE * leg);
        }
    }
    if (mode == 7 || fz_int(r, 32) == 31) { /* adversarial entries: NaN, inf, huge, an axis off unit */
        const int n = 1 + fz_int(r, 3);
        for (k = 0; k < n; ++k) {
            const int at = fz_int(r, 3 * PARLOCO_LEG_POE_SIZE);
            poe[at] = fz_int(r, 2) ? fz_double(r, -2.0, 2.0) : poe[at] * (1.0 + fz_double(r, -1e-8, 1e-8));
        }
    }
}

static void fk_rotation(fz_reader *r, double rotation[9])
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

/* Classification of a model against the solver's rule (finite, |x| <= PARLOCO_LEG_MAX_LENGTH,
 * |w.w - 1| <= 1e-9): 1 surely valid, -1 surely invalid, 0 too close to the threshold to say. */
static int fk_model_class(const double poe[3 * PARLOCO_LEG_POE_SIZE])
{
    int leg, k, verdict = 1;
    for (k = 0; k < 3 * PARLOCO_LEG_POE_SIZE; ++k) {
        if (!(fabs(poe[k]) <= PARLOCO_LEG_MAX_LENGTH)) {
            return -1;
        }
    }
    for (leg = 0; leg < 3; ++leg) {
        for (k = 0; k < 3; ++k) {
            const double *w = poe + PARLOCO_LEG_POE_SIZE * leg + 3 * k;
            const double off = fabs(fz_dot3(w, w) - 1.0);
            if (!(off <= 2e-9)) {
                return -1;
            }
            if (!(off < 0.5e-9)) {
                verdict = 0;
            }
        }
    }
    return verdict;
}

/* Length scale of the legs and the feet: the tolerance of the closure checks is 1e-9 of it. */
static double fk_scale(const fk_input *in)
{
    double scale = 1.0;
    int leg;
    for (leg = 0; leg < 3; ++leg) {
        scale += 12.0 * fz_max_abs(in->poe + PARLOCO_LEG_POE_SIZE * leg + 9, 12);
    }
    if (in->has_world) {
        scale += fz_max_abs(in->world, 9);
    }
    if (in->has_distances) {
        scale += fz_max_abs(in->distances, 3);
    }
    if (in->has_world) { /* the sides, which scale the solver's pose comparison */
        for (leg = 0; leg < 3; ++leg) {
            scale += fz_distance3(in->world + 3 * leg, in->world + 3 * ((leg + 1) % 3));
        }
    }
    return scale;
}

/* The sensing case's bound on leg configurations (parloco_stance.h: n_total). */
/* 1 for the 2-2-2 case (no least-squares fit: the loop equations are square). */
static int fk_is_222(const int sensed[9])
{
    int leg, k;
    for (leg = 0; leg < 3; ++leg) {
        int n = 0;
        for (k = 0; k < 3; ++k) {
            n += sensed[3 * leg + k] != 0;
        }
        if (n != 2) {
            return 0;
        }
    }
    return 1;
}

/* An R-perp-R-par-R leg whose plane contains its first axis (derive/stance/fk.py torus_leg,
 * PARLOCO_STANCE_TORUS_TOLERANCE): its surface over joints 1 and 3 is Sec. 2.3.4's torus. */
static int fk_torus_leg(const double *poe)
{
    const double *w1 = poe, *w2 = poe + 3, *w3 = poe + 6, *q1 = poe + 9, *p0 = poe + 18;
    const double cross[3] = {w2[1] * w3[2] - w2[2] * w3[1], w2[2] * w3[0] - w2[0] * w3[2],
                             w2[0] * w3[1] - w2[1] * w3[0]};
    const double offset[3] = {p0[0] - q1[0], p0[1] - q1[1], p0[2] - q1[2]};
    const double tolerance = PARLOCO_STANCE_TORUS_TOLERANCE;
    return fabs(fz_dot3(w1, w2)) <= tolerance && sqrt(fz_dot3(cross, cross)) <= tolerance
        && fabs(fz_dot3(w2, offset)) <= tolerance * sqrt(fz_dot3(offset, offset));
}

/* The case's bound on leg configurations (parloco_stance.h n_total): 3-3-1 and 3-2-1 count 8
 * and 16 when the one-sensor leg senses its joint 2 and sweeps a torus. */
static int fk_case_total(const fk_input *in)
{
    const int *sensed = in->sensed;
    int per_leg[3], leg, k, t, torus = 0;
    for (leg = 0; leg < 3; ++leg) {
        per_leg[leg] = 0;
        for (k = 0; k < 3; ++k) {
            per_leg[leg] += sensed[3 * leg + k] != 0;
        }
    }
    for (leg = 0; leg < 3; ++leg) {
        if (per_leg[leg] == 1 && sensed[3 * leg + 1] && fk_torus_leg(in->poe + PARLOCO_LEG_POE_SIZE * leg)) {
            torus = 1;
        }
    }
    for (leg = 0; leg < 2; ++leg) { /* descending */
        for (k = 0; k < 2 - leg; ++k) {
            if (per_leg[k] < per_leg[k + 1]) {
                t = per_leg[k];
                per_leg[k] = per_leg[k + 1];
                per_leg[k + 1] = t;
            }
        }
    }
    t = 100 * per_leg[0] + 10 * per_leg[1] + per_leg[2];
    return t == 333 ? 1 : t == 332 ? 2 : t == 331 ? (torus ? 8 : 4) : t == 322 ? 4 : t == 321 ? (torus ? 16 : 8)
         : t == 222 ? 16 : -1;
}

static int fk_n_sensed(const int sensed[9])
{
    int k, n = 0;
    for (k = 0; k < 9; ++k) {
        n += sensed[k] != 0;
    }
    return n;
}

/* The feet's frame of Eqs. 2.9-2.11 is defined (the solver's measure: |P1 - centroid| and the
 * distance of P2 - centroid from the X axis): 1 clearly, -1 clearly not, 0 near the threshold. */
static int fk_world_class(const double world[9])
{
    /* the solver's rule (fk_triangle_ok): |(P2 - P1) x (P3 - P1)| > 1e-6 * longest side^2;
       clearly valid above 1e-4, clearly degenerate below 1e-8, either in between */
    double e1[3], e2[3], e3[3], c[3], longest, area;
    if (!fz_finite(world, 9)) {
        return -1;
    }
    if (fz_max_abs(world, 9) > PARLOCO_LEG_MAX_LENGTH) {
        return 0;
    }
    fz_sub3(world + 3, world, e1);
    fz_sub3(world + 6, world, e2);
    fz_sub3(world + 6, world + 3, e3);
    longest = fz_dot3(e1, e1);
    longest = fz_dot3(e2, e2) > longest ? fz_dot3(e2, e2) : longest;
    longest = fz_dot3(e3, e3) > longest ? fz_dot3(e3, e3) : longest;
    fz_cross3(e1, e2, c);
    area = sqrt(fz_dot3(c, c));
    if (!(longest > 0.0) || area <= 1e-8 * longest) {
        return -1;
    }
    return area > 1e-4 * longest ? 1 : 0;
}

/* Expected status class of an input: 1 a valid input (not PARLOCO_BAD_INPUT), -1 a broken rule
 * (PARLOCO_BAD_INPUT), 0 near a threshold (either). */
static int fk_input_class(const fk_input *in)
{
    int k, model = fk_model_class(in->poe), verdict = 1;
    if (model < 0 || !fk_mask_valid(in->sensed) || !(in->tolerance >= 0.0) || !isfinite(in->tolerance)) {
        return -1;
    }
    for (k = 0; k < 9; ++k) {
        if (in->sensed[k] && !(fabs(in->joints[k]) <= PARLOCO_STANCE_MAX_READING)) {
            return -1;
        }
    }
    if (in->has_distances && in->has_world) {
        return -1;
    }
    if (!in->has_distances && !in->has_world && fk_n_sensed(in->sensed) != 9) {
        return -1;
    }
    if (in->has_distances) {
        for (k = 0; k < 3; ++k) {
            const double d = in->distances[k], rest = in->distances[(k + 1) % 3] + in->distances[(k + 2) % 3];
            if (!(d > 0.0) || !isfinite(d) || !(d < rest)) {
                return -1;
            }
            if (!(d < rest * (1.0 - 1e-12)) || d < 1e-300) {
                verdict = 0;
            }
        }
    }
    if (in->has_world) {
        const int world = fk_world_class(in->world);
        if (world < 0) {
            return -1;
        }
        verdict = world == 0 ? 0 : verdict;
    }
    return model == 0 ? 0 : verdict;
}

static int fk_call(const fk_input *in, fk_output *o, int null_arg, parloco_stance_fk_warm_start *warm)
{
    fz_clear(o);
    o->status = parloco_stance_forward_displacement_warm(
        null_arg == 0 ? NULL : in->poe, null_arg == 1 ? NULL : in->joints, null_arg == 2 ? NULL : in->sensed,
        in->has_distances ? in->distances : NULL, in->has_world ? in->world : NULL, in->tolerance,
        null_arg == 3 ? NULL : o->poses, null_arg == 4 ? NULL : o->joints, null_arg == 5 ? NULL : o->feet,
        null_arg == 6 ? NULL : o->residuals, null_arg == 7 ? NULL : o->stable, null_arg == 8 ? NULL : &o->n,
        null_arg == 9 ? NULL : &o->total, null_arg == 10 ? NULL : &o->closest,
        null_arg == 11 ? NULL : o->pose_index, null_arg == 12 ? NULL : &o->n_poses,
        null_arg == 13 ? NULL : &o->consistent, warm);
    return o->status;
}

/* ---- the contract of one result ---- */

static void fk_check_bad_input(const fk_output *o, int null_output)
{
    int k;
    FZ_CHECK(fz_untouched(o->poses, 16 * FK_SOLUTIONS) && fz_untouched(o->joints, 9 * FK_SOLUTIONS)
             && fz_untouched(o->feet, 9 * FK_SOLUTIONS) && fz_untouched(o->residuals, FK_SOLUTIONS));
    for (k = 0; k < FK_SOLUTIONS; ++k) {
        FZ_CHECK(o->stable[k] == INT_CANARY && o->pose_index[k] == INT_CANARY);
    }
    if (null_output) { /* refused before anything is written */
        FZ_CHECK((o->n == INT_CANARY || o->n == 0) && (o->total == INT_CANARY || o->total == 0));
        FZ_CHECK(o->closest == FZ_CANARY || o->closest == HUGE_VAL);
    } else {
        FZ_CHECK(o->n == 0 && o->total == 0 && o->n_poses == 0 && o->consistent == 0 && o->closest == HUGE_VAL);
    }
}

/* Whether the body at p is "stable" over the feet f (the frame of the poses) with `up` as up:
 * above the feet's plane and projecting along its normal inside their triangle. 1 / 0, or -1
 * when the body or the up direction is within rounding of a boundary. */
static int fk_expected_stable(const double f[9], const double p[3], const double up[3], double scale)
{
    double e1[3], e2[3], n[3], d[3], norm, height, side;
    int k;
    fz_sub3(f + 3, f, e1);
    fz_sub3(f + 6, f, e2);
    fz_cross3(e1, e2, n);
    norm = sqrt(fz_dot3(n, n));
    if (!(norm > 1e-6 * scale * scale) || !(fabs(fz_dot3(n, up)) > 1e-6 * norm)) {
        return -1;
    }
    fz_sub3(p, f, d);
    height = fz_dot3(d, n) / norm * (fz_dot3(n, up) > 0.0 ? 1.0 : -1.0);
    if (!(fabs(height) > 1e-9 * scale)) {
        return -1;
    }
    if (height < 0.0) {
        return 0;
    }
    for (k = 0; k < 3; ++k) { /* each edge's side of the projected body, against the winding n */
        double edge[3], c[3];
        fz_sub3(f + 3 * ((k + 1) % 3), f + 3 * k, edge);
        fz_sub3(p, f + 3 * k, d);
        fz_cross3(edge, d, c);
        side = fz_dot3(c, n) / norm;
        if (!(fabs(side) > 1e-9 * scale * scale)) {
            return -1;
        }
        if (side < 0.0) {
            return 0;
        }
    }
    return 1;
}

static void fk_check(const fk_input *in, const fk_output *o)
{
    const int fitted = (in->has_distances || in->has_world) && !fk_is_222(in->sensed);
    const double scale = fk_scale(in), same = 1e-7; /* FK_SAME_POSE of the solver */
    double sides[3], normal[3] = {0.0, 0.0, 1.0}, up[3] = {0.0, 0.0, 1.0};
    int s, k, leg;
    FZ_CHECK(fz_status_in(o->status, FK_STATUSES));
    if (o->status == PARLOCO_BAD_INPUT) {
        fk_check_bad_input(o, 0);
        return;
    }
    FZ_CHECK(o->n >= 0 && o->n <= FK_SOLUTIONS);
    FZ_CHECK(o->status != PARLOCO_OK || o->n >= 1);
    FZ_CHECK(o->status != PARLOCO_NO_SOLUTION || o->n == 0);
    FZ_CHECK(o->total == fk_case_total(in)); /* also for a singular 2-2-2 */
    /* near-duplicate best fits merged; a continuum (an unsensed joint that does not move the
       foot) is SINGULAR */
    FZ_CHECK(o->status == PARLOCO_SINGULAR || o->n <= o->total);
    FZ_CHECK(!(o->closest < 0.0) && !isnan(o->closest));
    FZ_CHECK(o->consistent == (o->n > 0 && o->closest <= in->tolerance));
    FZ_CHECK(o->n_poses >= (o->n > 0) && o->n_poses <= o->n);
    for (s = o->n; s < FK_SOLUTIONS; ++s) { /* beyond n: untouched, or NaN slot by slot */
        FZ_CHECK(o->pose_index[s] == -1);
        FZ_CHECK(fz_untouched(o->poses + 16 * s, 16) || fz_all_nan(o->poses + 16 * s, 16));
        FZ_CHECK(fz_untouched(o->joints + 9 * s, 9) || fz_all_nan(o->joints + 9 * s, 9));
        FZ_CHECK(fz_untouched(o->feet + 9 * s, 9) || fz_all_nan(o->feet + 9 * s, 9));
    }
    for (k = 0; k < 3; ++k) {
        sides[k] = in->has_world ? fz_distance3(in->world + 3 * k, in->world + 3 * ((k + 1) % 3))
                                 : in->distances[k];
    }
    if (in->has_world) {
        double e1[3], e2[3], norm;
        fz_sub3(in->world + 3, in->world, e1);
        fz_sub3(in->world + 6, in->world, e2);
        fz_cross3(e1, e2, normal);
        norm = sqrt(fz_dot3(normal, normal));
        for (k = 0; k < 3; ++k) {
            normal[k] /= norm;
        }
    }
    for (s = 0; s < o->n; ++s) {
        const double *q = o->joints + 9 * s, *pose = o->poses + 16 * s, *f = o->feet + 9 * s;
        const int index = o->pose_index[s];
        int seen = -1, j;
        /* pose indices: numbered in order of first appearance, one per distinct pose */
        for (j = 0; j < s; ++j) {
            seen = o->pose_index[j] > seen ? o->pose_index[j] : seen;
        }
        FZ_CHECK(index >= 0 && index <= seen + 1 && index < o->n_poses);
        for (j = 0; j < s; ++j) {
            if (o->pose_index[j] == index) { /* the first of its index: the same pose */
                const double *other = o->poses + 16 * j;
                double rotation = 0.0, position = 0.0;
                for (k = 0; k < 12; ++k) {
                    const double d = fabs(pose[k] - other[k]);
                    if (k % 4 == 3) {
                        position = d > position ? d : position;
                    } else {
                        rotation = d > rotation ? d : rotation;
                    }
                }
                FZ_CHECK(rotation <= 3.0 * same && position <= 3.0 * same * scale);
                break;
            }
        }
        if (index == seen + 1 && !in->has_world) { /* a new pose: unlike each earlier index's first */
            for (j = 0; j < s; ++j) {
                const double *other = o->poses + 16 * j;
                double gap = 0.0;
                int i, first = 1;
                for (i = 0; i < j; ++i) {
                    first = first && o->pose_index[i] != o->pose_index[j];
                }
                if (!first) {
                    continue;
                }
                for (k = 0; k < 12; ++k) {
                    gap = fabs(pose[k] - other[k]) > gap ? fabs(pose[k] - other[k]) : gap;
                }
                FZ_CHECK(gap > same);
            }
        }
        FZ_CHECK(fz_finite(pose, 16) && fz_finite(q, 9) && fz_finite(f, 9) && isfinite(o->residuals[s]));
        /* open: collinear world feet whose first foot is near their centroid pass the solver's
         * degeneracy test and give a frame built from rounding */
        FZ_CHECK(parloco_check_rigid_transform(pose) == PARLOCO_OK);
        FZ_CHECK(o->stable[s] == 0 || o->stable[s] == 1);
        FZ_CHECK(o->residuals[s] >= 0.0 && (fitted || o->residuals[s] <= in->tolerance));
        for (k = 0; k < 9; ++k) {
            FZ_CHECK(q[k] > -PI && q[k] <= PI);
            if (in->sensed[k]) { /* a solution reproduces every sensed reading */
                FZ_CHECK(fabs(parloco_wrap_angle(parloco_wrap_angle(in->joints[k]) - q[k])) <= 1e-9);
            }
        }
        /* its feet, from its joints, through the pose: the reported feet */
        for (leg = 0; leg < 3; ++leg) {
            double body[3];
            parloco_leg_foot(in->poe + PARLOCO_LEG_POE_SIZE * leg, q + 3 * leg, body);
            for (j = 0; j < 3; ++j) {
                const double mapped = pose[4 * j] * body[0] + pose[4 * j + 1] * body[1] + pose[4 * j + 2] * body[2]
                                    + pose[4 * j + 3];
                FZ_CHECK(fabs(mapped - f[3 * leg + j]) <= 1e-9 * scale);
            }
        }
        /* ... at the given distances, on the feet's plane */
        for (k = 0; k < 3; ++k) {
            if (in->has_distances || in->has_world) {
                FZ_CHECK(fabs(fz_distance3(f + 3 * k, f + 3 * ((k + 1) % 3)) - sides[k])
                         <= (fitted ? o->residuals[s] : in->tolerance) + 1e-9 * scale);
            }
            if (!in->has_world) { /* the frame of Eqs. 2.9-2.11: the feet at z = 0 */
                FZ_CHECK(fabs(f[3 * k + 2]) <= 1e-9 * scale);
            } else if (fk_world_class(in->world) == 1) {
                double d[3];
                fz_sub3(f + 3 * k, in->world, d);
                FZ_CHECK(fabs(fz_dot3(d, normal)) <= 1e-9 * scale);
            }
        }
        if (!in->has_world && !in->has_distances) { /* 3-3-3 alone: centroid at 0, P1 on +X */
            FZ_CHECK(fabs(f[0] + f[3] + f[6]) <= 1e-9 * scale && fabs(f[1] + f[4] + f[7]) <= 1e-9 * scale);
            FZ_CHECK(fabs(f[1]) <= 1e-9 * scale && f[0] >= -1e-9 * scale);
        }
        {
            const double p[3] = {pose[3], pose[7], pose[11]};
            const int expected = fk_expected_stable(f, p, up, scale);
            FZ_CHECK(expected < 0 || o->stable[s] == expected);
        }
    }
}

/* ---- the target ---- */

static int fk_same_output(const fk_output *a, const fk_output *b)
{
    int k;
    if (a->status != b->status || a->n != b->n || a->total != b->total || a->n_poses != b->n_poses
        || a->consistent != b->consistent || !fz_same(&a->closest, &b->closest, 1)) {
        return 0;
    }
    if (a->status == PARLOCO_BAD_INPUT) {
        return 1;
    }
    for (k = 0; k < a->n; ++k) {
        if (a->stable[k] != b->stable[k] || a->pose_index[k] != b->pose_index[k]) {
            return 0;
        }
    }
    return fz_same(a->poses, b->poses, (size_t)(16 * a->n)) && fz_same(a->joints, b->joints, (size_t)(9 * a->n))
           && fz_same(a->feet, b->feet, (size_t)(9 * a->n)) && fz_same(a->residuals, b->residuals, (size_t)a->n);
}

/* The batch over two items (the input, and a perturbed copy), each item against a single call. */
static void fk_batch(fz_reader *r, const fk_input *in, const fk_output *single)
{
    static double poses[2 * 16 * FK_SOLUTIONS], joints_out[2 * 9 * FK_SOLUTIONS], feet[2 * 9 * FK_SOLUTIONS];
    static fk_input items[2];
    static fk_output again;
    double joints[18], distances[6], world[18], residuals[2 * FK_SOLUTIONS], closest[2];
    int stable[2 * FK_SOLUTIONS], pose_index[2 * FK_SOLUTIONS], n[2], total[2], status[2], n_poses[2];
    int consistent[2], item, k, result, expect;
    const size_t count = (size_t)fz_int(r, 3);
    const int null_output = fz_int(r, 16) == 15;
    items[0] = *in;
    items[1] = *in;
    items[1].joints[fz_int(r, 9)] += fz_double(r, -0.1, 0.1);
    if (in->has_distances) {
        items[1].distances[fz_int(r, 3)] *= 1.0 + fz_plain(r, -1e-3, 1e-3);
    }
    if (in->has_world) {
        items[1].world[fz_int(r, 9)] += fz_plain(r, -1e-3, 1e-3);
    }
    for (item = 0; item < 2; ++item) {
        for (k = 0; k < 9; ++k) {
            joints[9 * item + k] = items[item].joints[k];
            world[9 * item + k] = items[item].world[k];
        }
        for (k = 0; k < 3; ++k) {
            distances[3 * item + k] = items[item].distances[k];
        }
    }
    fz_fill(poses, 2 * 16 * FK_SOLUTIONS);
    fz_fill(joints_out, 2 * 9 * FK_SOLUTIONS);
    fz_fill(feet, 2 * 9 * FK_SOLUTIONS);
    fz_fill(residuals, 2 * FK_SOLUTIONS);
    for (k = 0; k < 2 * FK_SOLUTIONS; ++k) {
        stable[k] = pose_index[k] = INT_CANARY;
    }
    for (k = 0; k < 2; ++k) {
        n[k] = total[k] = status[k] = n_poses[k] = consistent[k] = INT_CANARY;
        closest[k] = FZ_CANARY;
    }
    result = parloco_stance_forward_displacement_batch(
        count, in->poe, joints, in->sensed, in->has_distances ? distances : NULL, in->has_world ? world : NULL,
        in->tolerance, poses, joints_out, feet, residuals, stable, n, total, closest,
        null_output ? NULL : status, pose_index, n_poses, consistent);
    FZ_CHECK(result == PARLOCO_OK || result == PARLOCO_BAD_INPUT);
    /* the batch refuses what all items share: NULL, the model, both feet's descriptions or
     * neither with an unsensed joint */
    expect = fk_model_class(in->poe);
    if (null_output || expect < 0 || (in->has_distances && in->has_world)
        || (!in->has_distances && !in->has_world && fk_n_sensed(in->sensed) != 9)) {
        expect = -1;
    }
    FZ_CHECK(expect == 0 || (result == PARLOCO_BAD_INPUT) == (expect < 0));
    if (result == PARLOCO_BAD_INPUT) {
        FZ_CHECK(fz_untouched(poses, 2 * 16 * FK_SOLUTIONS) && fz_untouched(joints_out, 2 * 9 * FK_SOLUTIONS)
                 && fz_untouched(feet, 2 * 9 * FK_SOLUTIONS) && fz_untouched(residuals, 2 * FK_SOLUTIONS));
        FZ_CHECK(n[0] == INT_CANARY && status[0] == INT_CANARY);
        return;
    }
    for (item = 0; item < (int)count; ++item) { /* each item: the single call, bit for bit */
        static fk_output gathered;
        gathered.status = status[item];
        gathered.n = n[item];
        gathered.total = total[item];
        gathered.closest = closest[item];
        gathered.n_poses = n_poses[item];
        gathered.consistent = consistent[item];
        for (k = 0; k < 16 * FK_SOLUTIONS; ++k) {
            gathered.poses[k] = poses[16 * FK_SOLUTIONS * item + k];
        }
        for (k = 0; k < 9 * FK_SOLUTIONS; ++k) {
            gathered.joints[k] = joints_out[9 * FK_SOLUTIONS * item + k];
            gathered.feet[k] = feet[9 * FK_SOLUTIONS * item + k];
        }
        for (k = 0; k < FK_SOLUTIONS; ++k) {
            gathered.residuals[k] = residuals[FK_SOLUTIONS * item + k];
            gathered.stable[k] = stable[FK_SOLUTIONS * item + k];
            gathered.pose_index[k] = pose_index[FK_SOLUTIONS * item + k];
        }
        if (item == 0) {
            FZ_CHECK(fk_same_output(&gathered, single));
        } else {
            fk_call(&items[1], &again, -1, NULL);
            FZ_CHECK(fk_same_output(&gathered, &again));
            fk_check(&items[1], &again);
        }
    }
    for (item = (int)count; item < 2; ++item) { /* beyond count: nothing written */
        FZ_CHECK(n[item] == INT_CANARY && status[item] == INT_CANARY);
        FZ_CHECK(fz_untouched(poses + 16 * FK_SOLUTIONS * item, 16 * FK_SOLUTIONS));
    }
}

/* The warm-started call: from an empty state the cold call bit for bit; then along a perturbed
 * reading, or from a state the library did not write, a result that keeps the contract. */
static void fk_warm(fz_reader *r, const fk_input *in, const fk_output *cold)
{
    static fk_output warm_out;
    static fk_input moved;
    parloco_stance_fk_warm_start warm;
    int k;
    memset(&warm, 0, sizeof warm);
    fk_call(in, &warm_out, -1, &warm);
    FZ_CHECK(fk_same_output(&warm_out, cold));
    FZ_CHECK(warm.n_roots >= 0 && warm.n_roots <= 16);
    moved = *in;
    moved.joints[fz_int(r, 9)] += fz_double(r, -0.01, 0.01);
    if (fz_int(r, 3) == 2) { /* a state the library did not write */
        warm.n_roots = fz_int(r, 40) - 10;
        warm.shift = fz_int(r, 2) ? 0.0 : fz_double(r, -4.0, 4.0);
        for (k = 0; k < 3; ++k) {
            warm.unsensed[k] = fz_int(r, 4) == 0 ? (int)fz_byte(r) - 128 : fz_int(r, 3);
        }
        for (k = 0; k < 16; ++k) {
            warm.re[k] = fz_int(r, 8) == 0 ? NAN : fz_double(r, -1e6, 1e6);
            warm.im[k] = fz_int(r, 2) ? 0.0 : fz_double(r, -1e3, 1e3);
        }
    }
    fk_call(&moved, &warm_out, -1, &warm);
    fk_check(&moved, &warm_out);
}

void parloco_fuzz_stance_fk(const uint8_t *data, size_t size)
{
    static fk_input in;
    static fk_output cold;
    fz_reader reader = {data, size, 0};
    fz_reader *r = &reader;
    double truth[9], rotation[9], translation[3], body[9];
    int k, leg, feet_mode, perturbation, null_arg, expect;
    fk_legs(r, in.poe);
    fk_mask(r, in.sensed);
    for (k = 0; k < 9; ++k) {
        truth[k] = fz_int(r, 64) == 63 ? fz_double(r, -10.0, 10.0) : fz_plain(r, -PI, PI);
        in.joints[k] = truth[k];
        if (!in.sensed[k] && fz_int(r, 4) == 3) {
            in.joints[k] = fz_int(r, 2) ? NAN : fz_double(r, -1e9, 1e9); /* unsensed: never read */
        }
    }
    fk_rotation(r, rotation);
    for (k = 0; k < 3; ++k) {
        translation[k] = fz_plain(r, -2.0, 2.0);
    }
    for (leg = 0; leg < 3; ++leg) { /* the true feet, where the model and angles allow */
        double q[3];
        for (k = 0; k < 3; ++k) {
            q[k] = isfinite(truth[3 * leg + k]) && fabs(truth[3 * leg + k]) <= 1e6 ? truth[3 * leg + k] : 0.0;
        }
        if (fk_model_class(in.poe) >= 0) {
            parloco_leg_foot(in.poe + PARLOCO_LEG_POE_SIZE * leg, q, body + 3 * leg);
        } else {
            body[3 * leg] = body[3 * leg + 1] = body[3 * leg + 2] = 0.5 * (double)leg;
        }
        for (k = 0; k < 3; ++k) {
            in.world[3 * leg + k] = rotation[3 * k] * body[3 * leg] + rotation[3 * k + 1] * body[3 * leg + 1]
                                  + rotation[3 * k + 2] * body[3 * leg + 2] + translation[k];
        }
    }
    for (k = 0; k < 3; ++k) {
        in.distances[k] = fz_distance3(in.world + 3 * k, in.world + 3 * ((k + 1) % 3));
    }
    feet_mode = fz_int(r, 16); /* distances, world feet, neither (14), both (15) */
    in.has_distances = feet_mode <= 6 || feet_mode == 15;
    in.has_world = (feet_mode >= 7 && feet_mode <= 13) || feet_mode == 15;
    perturbation = fz_int(r, 8);
    if (perturbation == 1) { /* inconsistent feet */
        in.distances[fz_int(r, 3)] *= 1.0 + fz_plain(r, -1e-3, 1e-3);
        in.world[fz_int(r, 9)] += fz_plain(r, -1e-3, 1e-3);
    } else if (perturbation == 2) { /* adversarial values */
        in.distances[fz_int(r, 3)] = fz_double(r, 0.0, 3.0);
        in.world[fz_int(r, 9)] = fz_double(r, -3.0, 3.0);
    } else if (perturbation == 3) { /* coincident or collinear world feet */
        const double t = fz_plain(r, -2.0, 2.0);
        for (k = 0; k < 3; ++k) {
            in.world[6 + k] = fz_int(r, 2) ? in.world[k] : in.world[k] + t * (in.world[3 + k] - in.world[k]);
        }
    } else if (perturbation == 4) { /* noisy readings */
        for (k = 0; k < 9; ++k) {
            in.joints[k] += in.sensed[k] ? fz_plain(r, -1e-3, 1e-3) : 0.0;
        }
    }
    in.tolerance = fz_int(r, 8) == 7 ? fz_double(r, 0.0, 1e-3) : 1e-6;
    null_arg = fz_byte(r) == 0x5a ? fz_int(r, 14) : -1;

    fk_call(&in, &cold, null_arg, NULL);
    FZ_CHECK(fz_status_in(cold.status, FK_STATUSES));
    if (null_arg >= 0) {
        FZ_CHECK(cold.status == PARLOCO_BAD_INPUT);
        fk_check_bad_input(&cold, null_arg >= 3);
        return;
    }
    expect = fk_input_class(&in);
    FZ_CHECK(expect == 0 || (cold.status == PARLOCO_BAD_INPUT) == (expect < 0));
    fk_check(&in, &cold);
    if (fz_int(r, 3) == 0) {
        fk_batch(r, &in, &cold);
    }
    if (cold.status != PARLOCO_BAD_INPUT && fz_int(r, 3) == 0) {
        fk_warm(r, &in, &cold);
    }
}
