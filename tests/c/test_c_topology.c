/* C-level checks of generated/parloco_impass_topology (run by `make c-check` under ASan/UBSan):
 * the thesis's statements of Sec. 7.2.2 and 8.4 through the public C API, round trips, the
 * piece counts of Figs. 7.10-7.11, and bad inputs returning statuses (never a silent NaN). */
#include <math.h>
#include <stdio.h>

#include "parloco_impass_topology.h"

#include "check.h"

static const double DEG = PARLOCO_PI / 180.0;

static void test_two_two_parallel_equal(void)
{
    const double c = 10.0;
    double lengths[4], circle[6], constraint[3], out[5], phi, residual;
    int k, status;
    /* Fig. 7.9(b): l1 = l2 = c at phi = 0; the longest spoke 2c/sqrt 3 at +-60 deg. */
    CHECK(parloco_impass_lengths_from_phi(0.0, c, lengths) == PARLOCO_OK, "phi = 0");
    CHECK(fabs(lengths[0] - c) < 1e-14 && fabs(lengths[1] - c) < 1e-14, "l(0) = %g, %g",
          lengths[0], lengths[1]);
    CHECK(parloco_impass_lengths_from_phi(60.0 * DEG, c, lengths) == PARLOCO_OK, "phi = 60");
    CHECK(fabs(lengths[0] - 2.0 * c / sqrt(3.0)) < 1e-13, "l1(60 deg) = %g", lengths[0]);
    /* Fig. 7.8: r = c / sqrt 3, a = c / (2 sqrt 3). */
    parloco_impass_axle_circle(c, 0.3, circle);
    CHECK(fabs(circle[0] - c / sqrt(3.0)) < 1e-14 && fabs(circle[1] - c / (2.0 * sqrt(3.0))) < 1e-14,
          "r = %g, a = %g", circle[0], circle[1]);
    /* Round trips through Eq. 7.13 and Eq. 7.12 along the arc. */
    for (k = -119; k <= 119; k += 7) {
        const double angle = k * DEG;
        CHECK(parloco_impass_lengths_from_phi(angle, c, lengths) == PARLOCO_OK, "phi = %d deg", k);
        parloco_impass_two_spoke_constraint(lengths[0], lengths[1], c, constraint);
        CHECK(fabs(constraint[0]) < 1e-12 * c * c, "Eq. 7.12 residual %g at %d deg", constraint[0], k);
        status = parloco_impass_phi_from_lengths(lengths[0], lengths[1], c, 1e-9, &phi, &residual);
        CHECK(status == PARLOCO_OK && fabs(phi - angle) < 1e-12, "phi round trip at %d deg: %g", k,
              phi / DEG);
    }
    /* Eq. 7.14's singularities. */
    parloco_impass_lengths_from_phi(60.0 * DEG, c, lengths);
    status = parloco_impass_phi_rate(lengths[0], lengths[1], 0.0, 1.0, c, 1e-9, out);
    CHECK(status == PARLOCO_SINGULAR && !isnan(out[1]), "phi = 60 deg: status %s",
          parloco_status_name(status));
    parloco_impass_lengths_from_phi(10.0 * DEG, c, lengths);
    status = parloco_impass_phi_rate(lengths[0], lengths[1], lengths[2], lengths[3], c, 1e-9, out);
    CHECK(status == PARLOCO_OK && fabs(out[1] - 1.0) < 1e-12, "phi-dot = %g for dl/dphi rates", out[1]);
}

static void test_phi_range_counts(void)
{
    /* c = 10: 2c/sqrt 3 = 11.547; the three-piece threshold at l_max = 11 is 2.459. */
    const double cases[][4] = {{0.0, 30.0, 1, 0}, {0.0, 11.0, 3, 0}, {5.0, 11.0, 1, 0},
                               {0.0, 9.9, 0, 0}, {10.1, 12.0, 0, 0}, {10.0, 10.0, 1, 0}};
    double intervals[6], bounds[3];
    int n, k;
    for (k = 0; k < (int)(sizeof cases / sizeof cases[0]); ++k) {
        CHECK(parloco_impass_phi_range(10.0, cases[k][0], cases[k][1], intervals, &n) == PARLOCO_OK,
              "phi_range status, case %d", k);
        CHECK(n == (int)cases[k][2], "case %d: %d pieces, expected %d", k, n, (int)cases[k][2]);
    }
    CHECK(parloco_impass_phi_range_bounds(10.0, 11.0, bounds) == PARLOCO_OK, "bounds status");
    CHECK(fabs(bounds[2] - 0.5 * (11.0 - sqrt(37.0))) < 1e-13, "threshold %g", bounds[2]);
    CHECK(parloco_impass_phi_range_bounds(10.0, 12.0, bounds) == PARLOCO_OK && bounds[2] == -HUGE_VAL,
          "no threshold above 2c/sqrt 3");
}

static void test_turning(void)
{
    double turn[3], general[6], ratio[2];
    /* Eq. 8.4 with j = 1 is Eq. 8.2, and Eq. 8.2 inverted gives k back. */
    CHECK(parloco_impass_turning_step(12.0, 1.2, 16.0, turn) == PARLOCO_OK, "turning_step");
    CHECK(parloco_impass_turning_step_general(12.0, 1.2, 1.0, 16.0, general) == PARLOCO_OK, "general");
    CHECK(fabs(turn[2] - general[5]) < 1e-15 && fabs(turn[1] - general[3]) < 1e-12,
          "j = 1: %g vs %g", turn[2], general[5]);
    CHECK(fabs(turn[2] - acos((2.0 * turn[1] * turn[1] - 144.0) / (2.0 * turn[1] * turn[1]))) < 1e-12,
          "Eq. 8.2 as printed: %g", turn[2]);
    CHECK(parloco_impass_turning_ratio(12.0, turn[2], 16.0, ratio) == PARLOCO_OK
              && fabs(ratio[0] - 1.2) < 1e-12, "ratio %g", ratio[0]);
    CHECK(parloco_impass_turning_ratio(12.0, 61.0 * DEG, 16.0, ratio) == PARLOCO_UNREACHABLE
              && isnan(ratio[0]), "61 deg per step");
}

static void test_bad_input(void)
{
    double out[6], value;
    int n;
    CHECK(parloco_impass_lengths_from_phi(NAN, 1.0, out) == PARLOCO_BAD_INPUT && isnan(out[0]), "NaN phi");
    CHECK(parloco_impass_lengths_from_phi(0.0, 0.0, out) == PARLOCO_BAD_INPUT, "c = 0");
    CHECK(parloco_impass_lengths_from_phi(2.2, 1.0, out) == PARLOCO_UNREACHABLE && isnan(out[1]),
          "phi beyond the arc");
    CHECK(parloco_impass_lengths_from_phi(0.0, 1.0, NULL) == PARLOCO_BAD_INPUT, "NULL lengths");
    CHECK(parloco_impass_phi_from_lengths(1.0, 1.5, 1.0, 1e-9, &value, NULL) == PARLOCO_NO_SOLUTION
              && isnan(value), "inconsistent lengths");
    CHECK(parloco_impass_phi_from_lengths(-1.0, 1.0, 1.0, 1e-9, &value, NULL) == PARLOCO_BAD_INPUT,
          "negative length");
    CHECK(parloco_impass_phi_rate(1.0, 1.0, INFINITY, 0.0, 1.0, 1e-9, out) == PARLOCO_BAD_INPUT
              && isnan(out[0]), "inf rate");
    CHECK(parloco_impass_phi_range(1.0, 2.0, 1.0, out, &n) == PARLOCO_BAD_INPUT && n == 0, "l_max < l_min");
    CHECK(parloco_impass_phi_range(1.0, 0.0, 2.0, NULL, &n) == PARLOCO_BAD_INPUT, "NULL intervals");
    CHECK(parloco_impass_skew_chord(10.0, 16.0, &value) == PARLOCO_NO_SOLUTION && isnan(value), "e < l_a");
    CHECK(parloco_impass_turning_step(12.0, 1.0, 16.0, out) == PARLOCO_BAD_INPUT && isnan(out[2]), "k = 1");
    CHECK(parloco_impass_turning_step_general(12.0, 1.2, 0.0, 16.0, out) == PARLOCO_BAD_INPUT, "j = 0");
    CHECK(parloco_impass_turning_ratio(12.0, NAN, 16.0, out) == PARLOCO_BAD_INPUT, "NaN step");
}

int main(void)
{
    test_two_two_parallel_equal();
    test_phi_range_counts();
    test_turning();
    test_bad_input();
    if (failures) {
        printf("test_c_topology: %d failure(s)\n", failures);
        return 1;
    }
    printf("test_c_topology: all checks passed\n");
    return 0;
}
