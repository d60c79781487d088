/* C side of bench/bench_python_overhead.py: times each C entry point behind a public Python
 * function of parloco_gen.strider / parloco_gen.impass / parloco_gen.Robot in a C loop, on the
 * inputs the Python side measured with (written by it as raw float64 files; the Robot rows
 * also get the legs' models the Robot passes to C: product of exponentials, canonical model,
 * limits).
 *
 * Protocol, one request per line on stdin: "<case> <calls> <items> <path>"; the reply on stdout
 * is "<case> <ns per item>" (best of five runs of <calls> calls; a batched case's call covers
 * <items> items). Outputs are allocated once per request and reused, as a C caller would.
 * Geometries: the thesis defaults (STriDER prototype, IMPASS Table 9.1), as in the Python runs.
 */
#define _POSIX_C_SOURCE 199309L
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "parloco_impass.h"
#include "parloco_impass_topology.h"
#include "parloco_leg.h"
#include "parloco_stance.h"
#include "parloco_stance_fit.h"
#include "parloco_stance_jacobian.h"
#include "parloco_strider.h"
#include "parloco_strider_jacobian.h"
#include "parloco_tracker.h"

#include "_python_calls.h" /* src/parloco_gen: the Python layer's own entry points */

static double strider_model[PARLOCO_STRIDER_MODEL_SIZE];
/* STriDER's three legs as the general stance kernels take them (strider.jacobians, .joint_rates,
 * .body_twist, .conditioning call parloco_stance_* on its robot's stance model, scales L3 + L4:
 * src/parloco_gen/_strider_robot.py) */
static double strider_poe[3 * PARLOCO_LEG_POE_SIZE];
static double strider_stance[PARLOCO_STANCE_JACOBIAN_MODEL_SIZE];
static const double IMPASS[PARLOCO_IMPASS_GEOMETRY_SIZE] = {16.0, 0.0, -35.0, 14.0, 21.0, 23.5};
static const int KNEE[3] = {PARLOCO_STRIDER_KNEE_DOWN, PARLOCO_STRIDER_KNEE_DOWN,
                            PARLOCO_STRIDER_KNEE_DOWN};
static const int ROTATOR[3] = {PARLOCO_STRIDER_ROTATOR_NORMAL, PARLOCO_STRIDER_ROTATOR_NORMAL,
                               PARLOCO_STRIDER_ROTATOR_NORMAL};

/* Doubles (d) and ints (n) of output per item; a case's inputs `in` are laid out as its
 * comment says (the Python case writes them in that order). */
typedef struct {
    double *d;
    int *n;
} Outputs;

typedef void (*Runner)(const double *in, size_t items, Outputs out);

static void ints_from(const double *in, int *out, int n)
{
    int k;
    for (k = 0; k < n; ++k) {
        out[k] = (int)in[k];
    }
}

/* ---- STriDER ---- */

/* roll, pitch, yaw, position[3] */
static void body_pose(const double *in, size_t items, Outputs out)
{
    (void)items;
    parloco_strider_body_pose(in[0], in[1], in[2], in + 3, out.d);
}

/* angles[3 N], positions[3 N] */
static void body_pose_batch(const double *in, size_t items, Outputs out)
{
    parloco_strider_body_pose_batch(items, in, in + 3 * items, out.d, out.n);
}

/* pose[16], joints[9] */
static void feet_from_joints(const double *in, size_t items, Outputs out)
{
    (void)items;
    parloco_strider_feet_from_joints(strider_model, in, in + 16, out.d);
}

/* pose[16] (broadcast), joints[9 N] */
static void feet_from_joints_batch(const double *in, size_t items, Outputs out)
{
    parloco_strider_feet_from_joints_batch(items, strider_model, in, 0, in + 16, 9, out.d, out.n);
}

/* pose[16], feet[9]; knee down, rotator normal */
static void inverse_displacement(const double *in, size_t items, Outputs out)
{
    (void)items;
    parloco_strider_inverse_displacement(strider_model, in, in + 16, KNEE, ROTATOR, out.d, NULL);
}

/* feet[9] (broadcast), poses[16 N] */
static void inverse_displacement_batch(const double *in, size_t items, Outputs out)
{
    parloco_strider_inverse_displacement_batch(items, strider_model, in + 9, 16, in, 0, KNEE,
                                               ROTATOR, out.d, out.n);
}

/* joints[9] */
static void leg_frames(const double *in, size_t items, Outputs out)
{
    int leg;
    (void)items;
    for (leg = 0; leg < 3; ++leg) {
        parloco_strider_leg_frames(strider_model + PARLOCO_STRIDER_LEG_MODEL_SIZE * leg,
                                   in + 3 * leg, out.d + 80 * leg);
    }
}

/* joints[9], sensed[9] (0/1), base_sides[3]; tolerance 1e-6: the general solve on STriDER's
 * legs, the entry point strider.forward_displacement calls */
static void forward_displacement(const double *in, size_t items, Outputs out)
{
    int sensed[9];
    (void)items;
    ints_from(in + 9, sensed, 9);
    parloco_stance_forward_displacement(strider_poe, in, sensed, in + 18, NULL, 1e-6, out.d,
                                        out.d + 256, out.d + 400, out.d + 544, out.n, out.n + 16,
                                        out.n + 17, out.d + 560, out.n + 18, out.n + 34, out.n + 35);
}

/* sensed[9], base_sides[3], joints[9 N]: the general batch takes each item's base sides (the
 * Python layer tiles them, as here) */
static void forward_displacement_batch(const double *in, size_t items, Outputs out)
{
    int sensed[9];
    double *d = out.d, *sides = malloc(sizeof(double) * 3 * items + sizeof(double));
    int *n = out.n;
    size_t item;
    ints_from(in, sensed, 9);
    if (sides == NULL) {
        return;
    }
    for (item = 0; item < 3 * items; ++item) {
        sides[item] = in[9 + item % 3];
    }
    parloco_stance_forward_displacement_batch(
        items, strider_poe, in + 12, sensed, sides, NULL, 1e-6, d, d + 256 * items, d + 400 * items,
        d + 544 * items, n, n + 16 * items, n + 17 * items, d + 560 * items, n + 18 * items,
        n + 19 * items, n + 35 * items, n + 36 * items);
    free(sides);
}

/* joints[9], unsensed[3], base_sides[3]; offset 0 */
static void fk_polynomial(const double *in, size_t items, Outputs out)
{
    int unsensed[3];
    (void)items;
    ints_from(in + 9, unsensed, 3);
    parloco_stance_fk_polynomial(strider_poe, in, unsensed, in + 12, 0.0, out.d);
}

/* joints[9]: the general kernel on STriDER's legs, the entry point strider.jacobians calls */
static void jacobians(const double *in, size_t items, Outputs out)
{
    (void)items;
    parloco_stance_jacobians(strider_stance, in, out.d, out.d + 54);
}

/* joints[9 N] */
static void jacobians_batch(const double *in, size_t items, Outputs out)
{
    parloco_stance_jacobians_batch(items, strider_stance, in, 9, out.d, out.d + 54 * items, out.n);
}

/* active[9] (0/1), joints[9]; tolerance 1e-9 */
static void conditioning(const double *in, size_t items, Outputs out)
{
    int active[9];
    (void)items;
    ints_from(in, active, 9);
    parloco_stance_conditioning(strider_stance, in + 9, active, 1e-9, out.d);
}

/* active[9], joints[9 N] */
static void conditioning_batch(const double *in, size_t items, Outputs out)
{
    int active[9];
    ints_from(in, active, 9);
    parloco_stance_conditioning_batch(items, strider_stance, in + 9, 9, active, 1e-9, out.d, out.n);
}

/* twist[6], joints[9]; body frame, no foot rates */
static void joint_rates(const double *in, size_t items, Outputs out)
{
    (void)items;
    parloco_stance_joint_rates(strider_stance, in + 6, in, NULL, out.d, NULL);
}

/* twist[6] (broadcast), joints[9 N] */
static void joint_rates_batch(const double *in, size_t items, Outputs out)
{
    parloco_stance_joint_rates_batch(items, strider_stance, in + 6, 9, in, 0, NULL, 0, out.d, NULL, out.n);
}

/* active[9], rates[9], joints[9]; body frame */
static void body_twist(const double *in, size_t items, Outputs out)
{
    int active[9];
    (void)items;
    ints_from(in, active, 9);
    parloco_stance_body_twist(strider_stance, in + 18, active, in + 9, NULL, out.d, out.d + 6);
}

/* active[9], rates[9] (broadcast), joints[9 N] */
static void body_twist_batch(const double *in, size_t items, Outputs out)
{
    int active[9];
    ints_from(in, active, 9);
    parloco_stance_body_twist_batch(items, strider_stance, in + 18, 9, active, in + 9, 0, NULL, 0,
                                    out.d, out.d + 6 * items, out.n);
}

/* joints[9] */
static void joint_screws(const double *in, size_t items, Outputs out)
{
    (void)items;
    parloco_stance_joint_screws(strider_stance, in, out.d);
}

/* ---- IMPASS, Ch. 9 ---- */

/* contact, joints[3] */
static void forward_kinematics(const double *in, size_t items, Outputs out)
{
    (void)items;
    parloco_impass_forward_kinematics(IMPASS, (int)in[0], in + 1, out.d, out.d + 32, out.d + 38,
                                      out.d + 44);
}

/* contact, joints[3 N] */
static void forward_kinematics_batch(const double *in, size_t items, Outputs out)
{
    parloco_impass_forward_kinematics_batch(items, IMPASS, (int)in[0], in + 1, 3, out.d,
                                            out.d + 32 * items, out.d + 38 * items, out.n);
}

/* contact, topology, pair, targets[2] */
static void inverse_kinematics(const double *in, size_t items, Outputs out)
{
    (void)items;
    parloco_impass_inverse_kinematics(IMPASS, (int)in[0], in[1], (int)in[2], in + 3, out.d,
                                      out.d + 24, out.d + 48, out.d + 176, out.n, out.n + 8);
}

/* contact, topology, pair, targets[2 N] */
static void inverse_kinematics_batch(const double *in, size_t items, Outputs out)
{
    double *d = out.d;
    parloco_impass_inverse_kinematics_batch(items, IMPASS, (int)in[0], in[1], (int)in[2], in + 3,
                                            2, d, d + 24 * items, d + 48 * items, d + 176 * items,
                                            out.n, out.n + 8 * items, out.n + 9 * items);
}

/* contact, topology, virtual_joints[3] */
static void virtual_serial_pose(const double *in, size_t items, Outputs out)
{
    (void)items;
    parloco_impass_virtual_serial_pose(IMPASS, (int)in[0], in[1], in + 2, out.d);
}

/* contact, topology, virtual_joints[3 N] */
static void virtual_serial_pose_batch(const double *in, size_t items, Outputs out)
{
    parloco_impass_virtual_serial_pose_batch(items, IMPASS, (int)in[0], in[1], in + 2, 3, out.d,
                                             out.n);
}

/* contact, topology, virtual_joints[3] */
static void actual_joints(const double *in, size_t items, Outputs out)
{
    (void)items;
    parloco_impass_actual_joints(IMPASS, (int)in[0], in[1], in + 2, out.d);
}

/* contact, topology, pose[16] */
static void joints_from_pose(const double *in, size_t items, Outputs out)
{
    (void)items;
    parloco_impass_joints_from_pose(IMPASS, (int)in[0], in[1], in + 2, out.d);
}

/* ---- IMPASS, Ch. 7-8 ---- */

/* l1, l2, c */
static void two_spoke_constraint(const double *in, size_t items, Outputs out)
{
    (void)items;
    parloco_impass_two_spoke_constraint(in[0], in[1], in[2], out.d);
}

/* c, phi */
static void lengths_from_phi(const double *in, size_t items, Outputs out)
{
    (void)items;
    parloco_impass_lengths_from_phi(in[1], in[0], out.d);
}

/* c, phi[N] */
static void lengths_from_phi_batch(const double *in, size_t items, Outputs out)
{
    parloco_impass_lengths_from_phi_batch(items, in + 1, in[0], out.d, out.n);
}

/* c, l1, l2; tolerance 1e-9 */
static void phi_from_lengths(const double *in, size_t items, Outputs out)
{
    (void)items;
    parloco_impass_phi_from_lengths(in[1], in[2], in[0], 1e-9, out.d, NULL);
}

/* c, lengths[2 N]; tolerance 1e-9 */
static void phi_from_lengths_batch(const double *in, size_t items, Outputs out)
{
    parloco_impass_phi_from_lengths_batch(items, in + 1, in[0], 1e-9, out.d, out.n);
}

/* l1, l2, l1_rate, l2_rate, c; tolerance 1e-9 */
static void phi_rate(const double *in, size_t items, Outputs out)
{
    (void)items;
    parloco_impass_phi_rate(in[0], in[1], in[2], in[3], in[4], 1e-9, out.d);
}

/* c, l_min, l_max */
static void phi_range(const double *in, size_t items, Outputs out)
{
    (void)items;
    parloco_impass_phi_range(in[0], in[1], in[2], out.d, out.n);
}

/* c, l_max */
static void phi_range_bounds(const double *in, size_t items, Outputs out)
{
    (void)items;
    parloco_impass_phi_range_bounds(in[0], in[1], out.d);
}

/* c, phi */
static void axle_circle(const double *in, size_t items, Outputs out)
{
    (void)items;
    parloco_impass_axle_circle(in[0], in[1], out.d);
}

/* d1, d2, e, axle_length */
static void skew_constraint(const double *in, size_t items, Outputs out)
{
    (void)items;
    parloco_impass_skew_constraint(in[0], in[1], in[2], in[3], out.d);
}

/* e, axle_length */
static void skew_chord(const double *in, size_t items, Outputs out)
{
    (void)items;
    parloco_impass_skew_chord(in[0], in[1], out.d);
}

/* l, k, w */
static void turning_step(const double *in, size_t items, Outputs out)
{
    (void)items;
    parloco_impass_turning_step(in[0], in[1], in[2], out.d);
}

/* l, k, j, w */
static void turning_step_general(const double *in, size_t items, Outputs out)
{
    (void)items;
    parloco_impass_turning_step_general(in[0], in[1], in[2], in[3], out.d);
}

/* l, heading_step, w */
static void turning_ratio(const double *in, size_t items, Outputs out)
{
    (void)items;
    parloco_impass_turning_ratio(in[0], in[1], in[2], out.d);
}

/* ---- parloco_gen.Robot on three legs (robots/strider.toml): the calls robot.py makes ---- */

enum { POE = PARLOCO_LEG_POE_SIZE, RPRR = PARLOCO_LEG_RPRR_MODEL_SIZE, LEG_IK = POE + RPRR + 6 };

/* poe[63], pose[16], joints[9] */
static void robot_feet(const double *in, size_t items, Outputs out)
{
    parloco_leg_feet_batch(items, 3, in, in + 63, 0, in + 79, out.d, out.n);
}

/* poe[21], joints[3] */
static void robot_foot_jacobian(const double *in, size_t items, Outputs out)
{
    parloco_leg_jacobians_batch(items, 1, in, in + POE, out.d, out.n);
}

/* poe[63], joints[9], forces[9] */
static void robot_joint_torques(const double *in, size_t items, Outputs out)
{
    parloco_leg_joint_torques_batch(items, 3, in, in + 63, in + 72, out.d, out.n);
}

/* poe[21], model[23], limits[6], feet[3 N] (the base frame) */
static void robot_leg_ik(const double *in, size_t items, Outputs out)
{
    double *d = out.d;
    int *n = out.n;
    parloco_leg_rprr_ik_batch(items, in, in + POE, in + POE + RPRR, in + LEG_IK, d, d + 12 * items,
                              n, n + 4 * items, n + 8 * items);
}

/* pose[16], feet[9] (world), then per leg poe[21], model[23], limits[6] (the packed leg models,
 * leg after leg): the entry point Robot.inverse_displacement calls (src/parloco_gen/
 * _python_calls.c): the pose's rigidity check, each foot into the base frame, each leg's
 * branches and the one nearest zero angles. */
static void robot_inverse_displacement(const double *in, size_t items, Outputs out)
{
    (void)items;
    parloco_py_robot_inverse_displacement(in + 25, 3, in, in + 16, NULL, out.d);
}

/* poe[63], readings[9] (unsensed 0), sensed[9] (0/1), world feet[9]; tolerance 1e-6 */
static void robot_forward_displacement(const double *in, size_t items, Outputs out)
{
    int sensed[9];
    double *d = out.d;
    int *n = out.n;
    (void)items;
    ints_from(in + 72, sensed, 9);
    parloco_stance_forward_displacement(in, in + 63, sensed, NULL, in + 81, 1e-6, d, d + 256, d + 400,
                                        d + 544, n, n + 16, n + 17, d + 560, n + 18, n + 34, n + 35);
}

/* poe[63], joints[9], world feet[9] */
static void robot_least_squares_pose(const double *in, size_t items, Outputs out)
{
    (void)items;
    parloco_stance_least_squares_pose_batch(1, 3, in, in + 63, in + 72, out.d, out.d + 16, out.n);
}

/* stance Jacobian model[120], joints[9] */
static void robot_jacobians(const double *in, size_t items, Outputs out)
{
    (void)items;
    parloco_stance_jacobians(in, in + PARLOCO_STANCE_JACOBIAN_MODEL_SIZE, out.d, out.d + 54);
}

/* stance Jacobian model[120], joints[9 N] */
static void robot_jacobians_batch(const double *in, size_t items, Outputs out)
{
    parloco_stance_jacobians_batch(items, in, in + PARLOCO_STANCE_JACOBIAN_MODEL_SIZE, 9, out.d, out.d + 54 * items,
                                   out.n);
}

/* poe[63], world feet[9], joints[9]: one step of a tracker of the three legs in stance (its
 * state lives in the outputs; the harness's warm-up call sets it up and takes the first step,
 * the complete solve, so the timed steps are a controller's steady state, as in Python). */
typedef struct {
    parloco_tracker_state state;
    parloco_tracker_estimate estimate;
} TrackerBench;

static void robot_tracker_step(const double *in, size_t items, Outputs out)
{
    static const int STANCE[3] = {1, 1, 1};
    TrackerBench *t = (TrackerBench *)(void *)out.d;
    (void)items;
    if (out.n[0] != 1) {
        out.n[0] = 1;
        if (parloco_tracker_init(&t->state, 3, in, NULL, NULL, NULL) != PARLOCO_OK) {
            return;
        }
        parloco_tracker_step(&t->state, in + 72, NULL, STANCE, in + 63, &t->estimate);
        return;
    }
    parloco_tracker_step(&t->state, in + 72, NULL, STANCE, NULL, &t->estimate);
}

typedef struct {
    const char *name;
    size_t doubles_per_item, ints_per_item;
    Runner run;
} Case;

static const Case CASES[] = {
    {"strider.body_pose", 16, 0, body_pose},
    {"strider.body_pose[batch]", 16, 1, body_pose_batch},
    {"strider.feet_from_joints", 9, 0, feet_from_joints},
    {"strider.feet_from_joints[batch]", 9, 1, feet_from_joints_batch},
    {"strider.inverse_displacement", 9, 0, inverse_displacement},
    {"strider.inverse_displacement[batch]", 9, 1, inverse_displacement_batch},
    {"strider.leg_frames", 240, 0, leg_frames},
    {"strider.forward_displacement", 561, 37, forward_displacement},
    {"strider.forward_displacement[batch]", 561, 37, forward_displacement_batch},
    {"strider.fk_polynomial", 17, 0, fk_polynomial},
    {"strider.jacobians", 63, 0, jacobians},
    {"strider.jacobians[batch]", 63, 1, jacobians_batch},
    {"strider.conditioning", 4, 0, conditioning},
    {"strider.conditioning[batch]", 4, 1, conditioning_batch},
    {"strider.joint_rates", 9, 0, joint_rates},
    {"strider.joint_rates[batch]", 9, 1, joint_rates_batch},
    {"strider.body_twist", 7, 0, body_twist},
    {"strider.body_twist[batch]", 7, 1, body_twist_batch},
    {"strider.joint_screws", 108, 0, joint_screws},
    {"impass.forward_kinematics", 50, 0, forward_kinematics},
    {"impass.forward_kinematics[batch]", 44, 1, forward_kinematics_batch},
    {"impass.inverse_kinematics", 200, 9, inverse_kinematics},
    {"impass.inverse_kinematics[batch]", 200, 10, inverse_kinematics_batch},
    {"impass.virtual_serial_pose", 16, 0, virtual_serial_pose},
    {"impass.virtual_serial_pose[batch]", 16, 1, virtual_serial_pose_batch},
    {"impass.actual_joints", 3, 0, actual_joints},
    {"impass.joints_from_pose", 3, 0, joints_from_pose},
    {"impass.two_spoke_constraint", 3, 0, two_spoke_constraint},
    {"impass.lengths_from_phi", 4, 0, lengths_from_phi},
    {"impass.lengths_from_phi[batch]", 4, 1, lengths_from_phi_batch},
    {"impass.phi_from_lengths", 1, 0, phi_from_lengths},
    {"impass.phi_from_lengths[batch]", 1, 1, phi_from_lengths_batch},
    {"impass.phi_rate", 5, 0, phi_rate},
    {"impass.phi_range", 6, 1, phi_range},
    {"impass.phi_range_bounds", 3, 0, phi_range_bounds},
    {"impass.axle_circle", 6, 0, axle_circle},
    {"impass.skew_constraint", 3, 0, skew_constraint},
    {"impass.skew_chord", 1, 0, skew_chord},
    {"impass.turning_step", 3, 0, turning_step},
    {"impass.turning_step_general", 6, 0, turning_step_general},
    {"impass.turning_ratio", 2, 0, turning_ratio},
    {"Robot.feet_from_joints", 9, 1, robot_feet},
    {"Robot.feet_from_joints[batch]", 9, 1, robot_feet},
    {"Robot.foot_jacobian", 9, 1, robot_foot_jacobian},
    {"Robot.joint_torques", 9, 1, robot_joint_torques},
    {"Robot.leg_inverse_kinematics", 16, 9, robot_leg_ik},
    {"Robot.leg_inverse_kinematics[batch]", 16, 9, robot_leg_ik},
    {"Robot.inverse_displacement", 48, 27, robot_inverse_displacement},
    {"Robot.forward_displacement", 561, 36, robot_forward_displacement},
    {"Robot.least_squares_pose", 19, 1, robot_least_squares_pose},
    {"Robot.jacobians", 63, 0, robot_jacobians},
    {"Robot.jacobians[batch]", 63, 1, robot_jacobians_batch},
    {"Robot.tracker.step", sizeof(TrackerBench) / sizeof(double) + 1, 1, robot_tracker_step},
};

static double now_seconds(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

static const Case *find(const char *name)
{
    size_t k;
    for (k = 0; k < sizeof CASES / sizeof CASES[0]; ++k) {
        if (strcmp(CASES[k].name, name) == 0) {
            return &CASES[k];
        }
    }
    return NULL;
}

static double *read_doubles(const char *path)
{
    FILE *file = fopen(path, "rb");
    long bytes;
    double *values;
    if (file == NULL || fseek(file, 0, SEEK_END) != 0 || (bytes = ftell(file)) <= 0) {
        return NULL;
    }
    rewind(file);
    values = malloc((size_t)bytes);
    if (values != NULL && fread(values, 1, (size_t)bytes, file) != (size_t)bytes) {
        free(values);
        values = NULL;
    }
    fclose(file);
    return values;
}

int main(void)
{
    double geometry[PARLOCO_STRIDER_GEOMETRY_SIZE], checksum = 0.0;
    char name[128], path[4096];
    long calls;
    unsigned long items;
    int leg;
    for (leg = 0; leg < 3; ++leg) {
        double *g = geometry + 7 * leg;
        g[0] = 0.0935; g[1] = 0.0; g[2] = 0.0935; g[3] = 0.5; g[4] = 1.3; g[5] = 0.0;
        g[6] = 2.0 * PARLOCO_PI / 3.0 * leg;
    }
    if (parloco_strider_model_init(geometry, strider_model) != PARLOCO_OK) {
        return 1;
    }
    for (leg = 0; leg < 3; ++leg) {
        parloco_strider_leg_poe(strider_model + PARLOCO_STRIDER_LEG_MODEL_SIZE * leg,
                                strider_poe + PARLOCO_LEG_POE_SIZE * leg);
    }
    {
        const double thesis_scales[3] = {1.8, 1.8, 1.8}; /* L3 + L4 */
        if (parloco_stance_jacobian_model(strider_poe, thesis_scales, strider_stance) != PARLOCO_OK) {
            return 1;
        }
    }
    while (scanf("%127s %ld %lu %4095s", name, &calls, &items, path) == 4) {
        const Case *c = find(name);
        double *in = read_doubles(path), best = 1e30;
        Outputs out;
        int trial;
        out.d = malloc(sizeof(double) * (c ? c->doubles_per_item : 1) * items + sizeof(double));
        out.n = calloc((c ? c->ints_per_item : 1) * items + 1, sizeof(int)); /* zero: see the tracker */
        if (c == NULL || in == NULL || out.d == NULL || out.n == NULL || calls < 1) {
            fprintf(stderr, "bad request: %s %s\n", name, path);
            return 2;
        }
        c->run(in, items, out); /* warm-up: caches, page faults of the outputs */
        for (trial = 0; trial < 5; ++trial) {
            long r;
            double start = now_seconds(), ns;
            for (r = 0; r < calls; ++r) {
                c->run(in, items, out);
                checksum += out.d[0];
            }
            ns = (now_seconds() - start) * 1e9 / ((double)calls * (double)items);
            best = ns < best ? ns : best;
        }
        printf("%s %.3f\n", name, best);
        fflush(stdout);
        free(in);
        free(out.d);
        free(out.n);
    }
    fprintf(stderr, "checksum %g\n", checksum);
    return 0;
}
