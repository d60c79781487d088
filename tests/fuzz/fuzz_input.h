/* Decoding fuzz bytes into the arguments of parloco_gen's C entry points.
 *
 * Every value is drawn through a one-byte "kind" selector so that the fuzzer reaches both
 * the adversarial corners (NaN, +-inf, +-0, denormals, 1e300, DBL_MAX, raw bit patterns,
 * exact multiples of pi/2 where the kinematics is singular) and the realistic interior
 * (a 16-bit value scaled into a range that fits the argument). Exhausted input reads as
 * zeros, so every byte string is a valid test case. */
#ifndef PARLOCO_FUZZ_INPUT_H
#define PARLOCO_FUZZ_INPUT_H

#include <float.h>
#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef struct {
    const uint8_t *data;
    size_t size, pos;
} fz_reader;

static uint8_t fz_byte(fz_reader *r)
{
    return r->pos < r->size ? r->data[r->pos++] : 0u;
}

static unsigned fz_u16(fz_reader *r)
{
    const unsigned hi = fz_byte(r);
    return (hi << 8) | fz_byte(r);
}

/* An integer in [0, n). */
static int fz_int(fz_reader *r, int n)
{
    return (int)(fz_byte(r) % (unsigned)n);
}

static double fz_raw(fz_reader *r)
{
    uint8_t bytes[8];
    double value;
    int k;
    for (k = 0; k < 8; ++k) {
        bytes[k] = fz_byte(r);
    }
    memcpy(&value, bytes, sizeof value);
    return value;
}

/* A double: one of the special values (about one draw in four) or lo + (hi - lo) u. */
static double fz_double(fz_reader *r, double lo, double hi)
{
    const unsigned kind = fz_byte(r) % 48u;
    const double u = (double)fz_u16(r) / 65535.0;
    switch (kind) {
    case 0: return NAN;
    case 1: return INFINITY;
    case 2: return -INFINITY;
    case 3: return 0.0;
    case 4: return -0.0;
    case 5: return 4.9406564584124654e-324; /* smallest denormal */
    case 6: return DBL_MIN * u;             /* a denormal */
    case 7: return 1e300;
    case 8: return -1e300;
    case 9: return DBL_MAX;
    case 10: return fz_raw(r);
    case 11: return 0.5 * 3.14159265358979323846 * (double)((int)(u * 8.0) - 4); /* k pi / 2 */
    case 12: return 1e-12 * (2.0 * u - 1.0); /* just off zero */
    case 13: return 3.14159265358979323846 * (1.0 - 1e-12 * u); /* just below pi */
    default: return lo + (hi - lo) * u;
    }
}

/* Same, but finite and realistic only (for arguments whose valid range the check needs). */
static double fz_plain(fz_reader *r, double lo, double hi)
{
    return lo + (hi - lo) * (double)fz_u16(r) / 65535.0;
}

/* A pointer or NULL (one draw in 32). */
#define FZ_MAYBE_NULL(r, p) (fz_byte(r) == 0x5a ? NULL : (p))

/* Set FZ_KEEP_GOING=1 (standalone driver) to report each failing check once and go on. */
static void fz_fail(const char *file, int line, const char *what)
{
    static int reported[4096];
    if (getenv("FZ_KEEP_GOING") != NULL) {
        if (line >= 0 && line < 4096 && !reported[line]) {
            reported[line] = 1;
            fprintf(stderr, "FUZZ CHECK FAILED %s:%d: %s\n", file, line, what);
        }
        return;
    }
    fprintf(stderr, "FUZZ CHECK FAILED %s:%d: %s\n", file, line, what);
    abort();
}

#define FZ_CHECK(cond)                                 \
    do {                                               \
        if (!(cond)) {                                 \
            fz_fail(__FILE__, __LINE__, #cond);        \
        }                                              \
    } while (0)

static int fz_all_nan(const double *values, size_t n)
{
    size_t k;
    for (k = 0; k < n; ++k) {
        if (!isnan(values[k])) {
            return 0;
        }
    }
    return 1;
}

static int fz_finite(const double *values, size_t n)
{
    size_t k;
    for (k = 0; k < n; ++k) {
        if (!isfinite(values[k])) {
            return 0;
        }
    }
    return 1;
}

/* Bitwise equality with all NaNs equal (batched vs single calls must agree exactly). */
static int fz_same(const double *a, const double *b, size_t n)
{
    size_t k;
    for (k = 0; k < n; ++k) {
        if (!((isnan(a[k]) && isnan(b[k])) || memcmp(a + k, b + k, sizeof(double)) == 0)) {
            return 0;
        }
    }
    return 1;
}

static double fz_max_abs(const double *values, size_t n)
{
    double m = 0.0;
    size_t k;
    for (k = 0; k < n; ++k) {
        m = fabs(values[k]) > m ? fabs(values[k]) : m;
    }
    return m;
}

/* Canary filling, to check that outputs documented as untouched are untouched. */
#define FZ_CANARY (-7.25e77)
static void fz_fill(double *values, size_t n)
{
    size_t k;
    for (k = 0; k < n; ++k) {
        values[k] = FZ_CANARY;
    }
}

static int fz_untouched(const double *values, size_t n)
{
    size_t k;
    for (k = 0; k < n; ++k) {
        if (values[k] != FZ_CANARY) {
            return 0;
        }
    }
    return 1;
}

#endif /* PARLOCO_FUZZ_INPUT_H */
