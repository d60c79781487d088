/*
 * parloco_roots.c: complex roots of real polynomials of degree <= 16 (Aberth-Ehrlich)
 *
 * Runtime C that no derivation produces: `make derive` copies runtime/parloco_roots.c
 * byte for byte into generated/ and into every robot folder: edit runtime/parloco_roots.c,
 * never a copy (tests/test_roots.py checks that the copies match).
 */

/* parloco_roots.c -- complex roots of a real polynomial of degree <= 16.
 *
 * Method: simultaneous Aberth-Ehrlich iteration (L. W. Ehrlich, CACM 10,
 * 1967; O. Aberth, Math. Comp. 27, 1973), Gauss-Seidel style, with the
 * practical choices of D. A. Bini, "Numerical computation of polynomial zeros
 * by means of Aberth's method", Numer. Algorithms 13 (1996):
 *     z_i <- z_i - N_i / (1 - N_i S_i),   N_i = p(z_i)/p'(z_i),
 *     S_i = sum_{j != i} 1/(z_i - z_j).
 *
 * Conjugate-symmetric phase (this file's main speed-up).  For a real
 * polynomial the Aberth map preserves a conjugate-symmetric set of
 * approximations: a real approximation stays real, and a pair (y, conj y)
 * stays a pair.  So the iteration is run on r real approximations and c
 * upper-half-plane representatives (r + 2c = n): a pair costs one complex
 * evaluation instead of two, a real approximation one real (cheap) one.
 * r and the real starting points come from the signs of p on a geometric grid
 * on either side of 0 (one real in each grid interval where p changes sign:
 * sample_reals), a lower bound of the real count with its parity; a pair that
 * falls onto the real axis where p proves two real roots is split into two
 * reals (split_fallen_pairs).  This replaced a floating-point Sturm sequence
 * at the Newton-polygon annulus boundaries, which cost a third of a degree-16
 * solve.  It is only a guess: if it is wrong, or a real approximation and a
 * pair have ended up in each other's place, some approximations stall.  After SYM_SWEEPS_MIN
 * sweeps with at most n/4 approximations left (or SYM_SWEEPS_MAX sweeps in
 * any case) the symmetric constraint is dropped: the unconverged
 * approximations are perturbed off the symmetric configuration and the
 * ordinary (unconstrained) Aberth iteration continues; converged ones stay.
 *
 * Details
 *   - Initial approximations: Newton polygon (upper convex hull of
 *     (k, log|a_k|)) gives circle radii u = (|a_k1|/|a_k2|)^(1/(k2-k1)) with
 *     k2-k1 roots each (Bini 1996).  Reals at the sign changes of p (above);
 *     pairs are put on their circle as the upper half of an equally spaced
 *     pattern whose real points sit where the annulus has real roots, rotated
 *     by 0.02 rad (see symmetric_start).
 *   - Evaluation: Horner for p and p' together; for |z| > 1 the reversed
 *     polynomial q(w) = w^n p(1/w), w = 1/z, with p/p' = z q / (n q - w q').
 *     Two approximations are evaluated interleaved (independent recurrences,
 *     instruction-level parallelism); the update order is still exactly
 *     Gauss-Seidel.
 *   - Stopping rule per approximation: (a) backward error
 *     |p(z)| <= g S(|z|), S(r) = sum |a_k| r^k, g = 4 n u (u = DBL_EPSILON/2):
 *     z is an exact root of a polynomial within the Horner rounding-error
 *     bound of p; or (b) correction-based: the correction c_k satisfies
 *     |c_k|^3 <= CSTOP eps |z| |c_{k-1}|^2 (next error below eps |z| even for
 *     merely quadratic convergence).  The correction computed in the stopping
 *     sweep is applied (final Newton/Aberth polishing step); the root is then
 *     frozen (still used in the S_j of the others).
 *   - Iteration cap PARLOCO_ROOTS_MAX_ITER sweeps per phase: always returns.
 *   - Post-processing: real/complex classification, exact conjugate pairs,
 *     one real Newton step for real roots that came from complex
 *     approximations, deterministic order.
 *   - Safety net: the result is checked against two Vieta relations (sum of
 *     the roots and of their reciprocals); on failure the whole solve is
 *     redone with the plain unconstrained Aberth iteration from Bini's start.
 *   - Warm start (parloco_poly_roots_warm): the roots of a nearby polynomial
 *     (a trajectory's previous step, or parloco_poly_roots_predict's
 *     extrapolation of its last two) are first polished by plain Newton, each
 *     on its own (reals in real arithmetic, one member per pair), with the
 *     Aberth updates' stopping rules, at most WARM_NEWTON_SWEEPS sweeps.  What
 *     Aberth's repulsion gives for free is then certified (newton_certified):
 *     every approximation converged, none fell onto the real axis, and the
 *     n Newton inclusion discs (2 (n + 1) err around each) pairwise disjoint,
 *     so that each holds exactly one of the n roots; then the Vieta check as
 *     always.  On any doubt the start goes to the symmetric Aberth phase as
 *     the cold start does, and everything after it (sweeps, stopping rules,
 *     fallback, safety net) is the same.  A Newton sweep costs one evaluation
 *     per approximation and no sums: on bench/bench_strider_fk.py's 500-step
 *     path (1 kHz) from the extrapolated starts 2.4 sweeps per pair and 2.6
 *     per real, Newton's result taken at 488 of 499 warm steps (the 11 others:
 *     a real root through t = infinity, which reorders the roots, and a pair
 *     event near step 244), 0 of 78 and 1 of 38 on
 *     test_warm_start_along_a_trajectory_gives_the_cold_solutions' two legs;
 *     the root finder went from 19.0k to 14.8k instructions per warm solve,
 *     14.4k since its status checks count without a branch per item (plus
 *     1.6k for the prediction; callgrind, gcc -O2).
 *   - parloco_poly_roots_warm_near_axis (the 2-2-2 solve's warm call): the same, except that
 *     a pair whose inclusion disc after a Newton step lies wholly beyond a window around the
 *     real axis is taken then, unpolished (the disc from that step's evaluation, as at a
 *     stopping sweep: aberth_update's window).  The 2-2-2 solve back-substitutes only the
 *     roots near the axis, and a far pair's 1e-10 instead of 1e-16 does not change the next
 *     step's extrapolation from a 1e-5 prediction error.  On that path the pairs went from
 *     1.94 to 1.0 Newton updates each and newton_from from 10.9k to 8.7k instructions per
 *     solve (the solve 45.6k -> 43.4k, callgrind, gcc -O2; 5.04 -> 4.78 us at -O2 and 4.67 ->
 *     4.49 us with the extension's flags, best of alternated runs); Newton's result is taken
 *     at the same 488 of 499 steps.  The roots of a step after a fallback differ in their
 *     last bits (Aberth's sums see the unpolished pairs), and so every later step's (the
 *     bench path's joints and poses by at most 4e-14 relative).
 * Warm-start variants measured on that path, not taken:
 *   - plain Newton from the previous step's roots (no extrapolation): 4-6 sweeps (the roots move
 *     by up to 5e-3 relative per step: 18.38 -> 18.47), Newton's result taken at 409 of 499 steps;
 *     no faster than the warm Aberth iteration's 3 sweeps (Aberth converges cubically);
 *   - extrapolation with each root matched to the nearest of the step before on the Riemann sphere
 *     (chordal distance, 4 times nearer than the second, claimed once): 4.2k instructions per
 *     prediction, Newton's result taken at 477 of 499 (the cluster of reals 0.011 apart is
 *     ambiguous, so unextrapolated); matching by index in this file's order: 1.6k, 488 of 499;
 *   - quadratic extrapolation from the last three steps (index-wise, in 1/t past |t| = 1): 2 sweeps
 *     at 415 of 499 steps (linear: 3 sweeps, the third for one or two approximations, at 449), but
 *     Newton's result taken at 485 and the root finder only 5% cheaper over the path (7.10M against
 *     7.46M instructions): not worth a third stored set of roots in the callers' warm state;
 *   - the prediction's pairs extrapolated once and mirrored (instead of both members): no cheaper
 *     (the test for an exact pair costs what the second extrapolation saves);
 *   - the Newton sweep's evaluations four at a time (the sweep has no sums, so nothing orders
 *     them): a four-lane complex Horner took 390-440 ns against 280-325 ns for two horner2
 *     calls (gcc -O2 and the extension's flags, degree 16, alternated loops; the lanes spill),
 *     and a four-lane real one 355 ns against 145 ns at -O2 (110 against 155 with the flags).
 *
 * Complex numbers are pairs of doubles.  Divisions use a conj(b)/|b|^2 fast
 * path when |b|^2 is safely representable and Smith's algorithm (R. L. Smith,
 * CACM 5, 1962) otherwise.  No malloc, no static mutable state, no I/O.
 *
 * Alternatives measured against this solver on Table 3.4's 2-2-2 polynomial
 * (6 real roots, 3 of them within 0.011 of one another; callgrind, gcc -O2;
 * this solver: 49k instructions for all 16 roots), none of them faster:
 *   - the real roots first (one per sign change of the grid, Newton kept in
 *     the interval), divided out (composite deflation), the symmetric
 *     iteration on the quotient only: 50k (the degree-12 quotient, holding
 *     two of the cluster's roots, still needs 9 sweeps);
 *   - real roots only, by the derivative cascade (the real roots of p^(k+1)
 *     bracket those of p^(k), k = 15 .. 0): 61k (494 evaluations for the 45
 *     real roots of the 16 levels);
 *   - real roots only, by Descartes' rule of signs in the Bernstein basis
 *     (de Casteljau bisection of [-1, 1] for p and for its reversal, a
 *     rounding bound per interval, a fresh conversion where the bisections'
 *     absolute error swamps the values near the cluster): 45k (14 bisections,
 *     3 conversions, 6 refinements; each O(n^2) pass is about 7 instructions
 *     per element in scalar C).
 * The last two give no complex roots, which the 2-2-2 solve uses (a pair near
 * the real axis as two Newton starts, the cluster test, the warm start).
 * Measured next (same polynomial, 8 sweeps; -O2 and the Python extension's flags, -O3 with
 * AVX2 target clones, where this file takes 49k and 55k instructions), none of them faster:
 *   - a sweep's Horner evaluations first, four points at a time in lanes (p(z_i) depends on
 *     z_i alone: bit for bit this file's roots, checked on 20,000 random polynomials in both
 *     builds): 57k at -O2 (padding, the split by direction, the copies; SSE2 already packs
 *     horner2's two lanes), 52k with the clones, and no faster in wall time either (the
 *     evaluations' latency chains no longer overlap the sums' divisions);
 *   - horner2 as two explicit scalar chains (gcc -O3 leaves its two-lane loop scalar: 13k
 *     instructions against 8k at -O2): -O3 unchanged, -O2 as slow as -O3 (the two lanes'
 *     coefficients come from two arrays, so the loads are not packed);
 *   - the sums of a sweep from the positions at its start (Jacobi order, which lanes over the
 *     approximations need): 9 sweeps instead of 8, and 6% more on random polynomials;
 *   - the real roots exact from the start (an oracle, the bound of any better real start):
 *     6 sweeps instead of 8; the pairs' start on the Newton-polygon circles sets the count;
 *   - the circles from the Newton polygon of the Graeffe-squared polynomial (G = 1..4 root
 *     squarings, radii closer to the root moduli): 8, 13, 18, 9 sweeps for G = 1..4, since
 *     its circles hold one root each and the pair placement above wants circles of several.
 * Measured after that, in wall time (bench/c_bench_strider_fk.c's "stages", best of many
 * alternated runs, this file alone 4.60 us at -O2 and 4.82 us with the extension's flags; the
 * start finds 4 of the 6 reals, the cluster's other two come from a pair that falls onto the
 * axis in sweep 5, sweeps 0-3 move all 10 approximations), none of them faster:
 *   - the build: -O3 with the AVX2 target clones costs 55k instructions against 49k, yet the
 *     same wall time as -O2 when the two run alternately (the 1.5-1.7x gaps seen between bench
 *     runs are the shared host's drift); all of parloco_gen built with -mavx2 is no faster
 *     either (4.8-5.0 against 4.6-4.8 us): the sweeps are bound by dependency chains, not width;
 *   - two sum terms over one division in ysum2 ((a1 D2 + a2 D1) / (D1 D2)): 58k instructions,
 *     5.26 us: the divisions do not bound a sweep;
 *   - second-order Horner (p = E(z^2) + z O(z^2), two chains of half the length per point):
 *     56k instructions, 5.00 us (the two points of horner2 are no longer packed);
 *   - the sums from the positions at the sweep's start (Jacobi order, as lanes over the
 *     approximations need), scalar: 53k instructions, 4.75 us; so removing the Gauss-Seidel
 *     chain between updates gains nothing to pay for lanes with;
 *   - a looser correction-based stop (PARLOCO_ROOTS_CSTOP 1e3, 1e6, 1e9 for 0.5, since the
 *     2-2-2 solve polishes by Newton anyway): 47.8k, 47.5k, 46.7k instructions (-2 to -5%),
 *     at the price of less accurate roots for every caller: not taken.
 */
#include "parloco_roots.h"
#include "parloco_common.h"

#include <float.h>
#include <math.h>
#include <stddef.h>

#define NMAX PARLOCO_ROOTS_MAX_DEGREE

#ifndef PARLOCO_ROOTS_MAX_ITER
#define PARLOCO_ROOTS_MAX_ITER 100
#endif
#ifndef PARLOCO_ROOTS_CSTOP
#define PARLOCO_ROOTS_CSTOP 0.5
#endif
/* the correction-based rule is used only once the previous correction was
   already a small relative move (local, asymptotic regime) */
#ifndef CSTOP_LOCAL
#define CSTOP_LOCAL 1e-2
#endif
#ifndef SYM_SWEEPS_MIN
#define SYM_SWEEPS_MIN 10
#endif
#ifndef SYM_SWEEPS_MAX
#define SYM_SWEEPS_MAX 20
#endif

/* cos(2 pi / m), sin(2 pi / m), m = 1..32 (index 0 unused). */
static const double ROT[33][2] = {{1.0, 0.0},
                                  {1.0, 0.0},
                                  {-1.0, 0.0},
                                  {-0.5, 8.66025403784438597e-01},
                                  {0.0, 1.0},
                                  {3.09016994374947451e-01, 9.51056516295153531e-01},
                                  {0.5, 8.66025403784438597e-01},
                                  {6.23489801858733483e-01, 7.81831482468029804e-01},
                                  {7.07106781186547573e-01, 7.07106781186547573e-01},
                                  {7.66044443118978013e-01, 6.42787609686539363e-01},
                                  {8.09016994374947451e-01, 5.87785252292473137e-01},
                                  {8.41253532831181206e-01, 5.40640817455597555e-01},
                                  {8.66025403784438597e-01, 0.5},
                                  {8.85456025653209911e-01, 4.64723172043768562e-01},
                                  {9.00968867902419146e-01, 4.33883739117558120e-01},
                                  {9.13545457642600867e-01, 4.06736643075800208e-01},
                                  {9.23879532511286738e-01, 3.82683432365089782e-01},
                                  {9.32472229404355812e-01, 3.61241666187152921e-01},
                                  {9.39692620785908428e-01, 3.42020143325668713e-01},
                                  {9.45817241700634637e-01, 3.24699469204683511e-01},
                                  {9.51056516295153531e-01, 3.09016994374947451e-01},
                                  {9.55572805786140678e-01, 2.94755174410904208e-01},
                                  {9.59492973614497369e-01, 2.81732556841429671e-01},
                                  {9.62917287347799244e-01, 2.69796771157024273e-01},
                                  {9.65925826289068312e-01, 2.58819045102520739e-01},
                                  {9.68583161128631076e-01, 2.48689887164854795e-01},
                                  {9.70941817426052012e-01, 2.39315664287557767e-01},
                                  {9.73044870579823806e-01, 2.30615870742440165e-01},
                                  {9.74927912181823619e-01, 2.22520933956314393e-01},
                                  {9.76620555710086657e-01, 2.14970440211024072e-01},
                                  {9.78147600733805689e-01, 2.07911690817759343e-01},
                                  {9.79529941252494485e-01, 2.01298520088660088e-01},
                                  {9.80785280403230431e-01, 1.95090322016128276e-01}};

/* Phase offsets: cos, sin of 0.7 (Bini's sigma, general phase) and of 0.02
 * (pairs in the symmetric phase: breaks the symmetry z -> -conj(z), which
 * even/odd polynomials would otherwise preserve). */
#define SIGMA_C 0.76484218728448845
#define SIGMA_S 0.64421768723769102
#define DELTA_C 9.99800006666577756e-01
#define DELTA_S 1.99986666933330802e-02

/* |d|^2 range in which 1/d = conj(d)/|d|^2 is safe (no overflow/underflow). */
#define D2_MIN 1e-290
#define D2_MAX 1e290
/* range for the shared-division trick 1/a = b/(ab), 1/b = a/(ab) */
#define PR_MIN 1e-290
#define PR_MAX 1e290

typedef struct {
    int n;               /* degree (a[n] != 0, a[0] != 0) */
    double a[NMAX + 1];  /* coefficients scaled by a power of 2, ascending */
    double ad[NMAX + 1]; /* the same, descending: ad[k] = a[n - k] */
    double g[NMAX + 1];  /* g |a_k|: rounding-error bound weights, ascending */
    double gd[NMAX + 1]; /* descending */
} poly_t;

/* Per-approximation iteration state. */
typedef struct {
    double re[NMAX], im[NMAX]; /* position */
    double err[NMAX];          /* error estimate once converged */
    double cprev[NMAX];        /* size of the previous correction */
    int conv[NMAX];
    int sym[NMAX];             /* 1: from the symmetric phase, still exact
                                  (a real, or a member of an exact pair) */
} approx_t;

/* ------------------------------------------------------------------------ */
/* small helpers                                                            */

static double dmax(double x, double y)
{
    return (x > y) ? x : y;
}

static int is_finite2(double x, double y)
{
    return isfinite(x) && isfinite(y);
}

/* q = a / b, b != 0. */
static void cdiv(double ar, double ai, double br, double bi, double *qr, double *qi)
{
    double r, t;
    const double d2 = br * br + bi * bi;
    if (d2 > D2_MIN && d2 < D2_MAX) {
        t = 1.0 / d2;
        *qr = (ar * br + ai * bi) * t;
        *qi = (ai * br - ar * bi) * t;
    } else if (fabs(br) >= fabs(bi)) {
        r = bi / br;
        t = 1.0 / (br + bi * r);
        *qr = (ar + ai * r) * t;
        *qi = (ai - ar * r) * t;
    } else {
        r = br / bi;
        t = 1.0 / (bi + br * r);
        *qr = (ar * r + ai) * t;
        *qi = (ai * r - ar) * t;
    }
}

/* |x + i y| without hypot() in the common range. */
static double cabs2(double x, double y)
{
    const double m = dmax(fabs(x), fabs(y));
    if (m > 1e-150 && m < 1e150)
        return sqrt(x * x + y * y);
    return hypot(x, y);
}

/* s += 1/d, guarded (skips d == 0 and non-representable results). */
static void add_inv(double dr, double di, double *sr, double *si)
{
    const double d2 = dr * dr + di * di;
    double ur, ui;
    if (d2 > D2_MIN && d2 < D2_MAX) {
        const double t = 1.0 / d2;
        *sr += dr * t;
        *si -= di * t;
    } else if (dr != 0.0 || di != 0.0) {
        cdiv(1.0, 0.0, dr, di, &ur, &ui);
        if (is_finite2(ur, ui)) {
            *sr += ur;
            *si += ui;
        }
    }
}

/* s += 1/d1 + 1/d2 with one division when safe. */
static void add_inv_2(double d1r, double d1i, double d2r, double d2i, double *sr, double *si)
{
    const double m1 = d1r * d1r + d1i * d1i, m2 = d2r * d2r + d2i * d2i, m = m1 * m2;
    if (m > PR_MIN && m < PR_MAX) {
        const double t = 1.0 / m, t1 = m2 * t, t2 = m1 * t;
        *sr += d1r * t1 + d2r * t2;
        *si -= d1i * t1 + d2i * t2;
    } else {
        add_inv(d1r, d1i, sr, si);
        add_inv(d2r, d2i, sr, si);
    }
}

/* Geometric-mean root modulus, used only to scale the rare nudge. */
static double root_scale(const poly_t *P)
{
    const double s = pow(fabs(P->a[0] / P->a[P->n]), 1.0 / (double)P->n);
    return (s > 0.0 && isfinite(s)) ? s : 1.0;
}

/* ------------------------------------------------------------------------ */
/* evaluation                                                               */

/* One pending evaluation: Horner on c[0..n] (leading first) at x.
 * Direct (|z| <= 1): c = ad, x = z.  Reversed (|z| > 1): c = a, x = w = 1/z,
 * which evaluates q(w) = w^n p(1/w). */
typedef struct {
    const double *c, *g;
    double xr, xi, r;         /* evaluation point and its modulus */
    double pr, pi, dr, di, s; /* Horner results: value, derivative, bound */
    int rev;
} eval_t;

static void eval_prep(const poly_t *P, double zr, double zi, eval_t *E)
{
    const double m2 = zr * zr + zi * zi;
    if (m2 <= 1.0) {
        E->c = P->ad;
        E->g = P->gd;
        E->xr = zr;
        E->xi = zi;
        E->r = sqrt(m2);
        E->rev = 0;
    } else {
        E->c = P->a;
        E->g = P->g;
        if (m2 < D2_MAX) {
            const double t = 1.0 / m2;
            E->xr = zr * t;
            E->xi = -zi * t;
            E->r = sqrt(t);
        } else {
            cdiv(1.0, 0.0, zr, zi, &E->xr, &E->xi);
            E->r = 1.0 / hypot(zr, zi);
        }
        E->rev = 1;
    }
}

/* Complex Horner: value, derivative and bound S(r) = sum g_k r^k. */
static void horner1(int n, eval_t *A)
{
    const double *c = A->c, *g = A->g;
    const double xr = A->xr, xi = A->xi, r = A->r;
    double pr = c[0], pi = 0.0, dr = 0.0, di = 0.0, s = g[0], t;
    int k;
    for (k = 1; k <= n; ++k) {
        t = dr * xr - di * xi + pr;
        di = dr * xi + di * xr + pi;
        dr = t;
        t = pr * xr - pi * xi + c[k];
        pi = pr * xi + pi * xr;
        pr = t;
        s = s * r + g[k];
    }
    A->pr = pr;
    A->pi = pi;
    A->dr = dr;
    A->di = di;
    A->s = s;
}

/* Two complex Horner evaluations interleaved.  Written lane-wise (index l)
 * so that compilers can pack the two independent recurrences into SIMD
 * registers (gcc -O2 does); each lane performs exactly the scalar
 * operations of horner1, so results are identical. */
static void horner2(int n, eval_t *A, eval_t *B)
{
    const double *c[2], *g[2];
    double xr[2], xi[2], r[2], pr[2], pi[2], dr[2], di[2], s[2], t[2], u[2], ck[2], gk[2];
    int k, l;
    c[0] = A->c;
    c[1] = B->c;
    g[0] = A->g;
    g[1] = B->g;
    xr[0] = A->xr;
    xr[1] = B->xr;
    xi[0] = A->xi;
    xi[1] = B->xi;
    r[0] = A->r;
    r[1] = B->r;
    for (l = 0; l < 2; ++l) {
        pr[l] = c[l][0];
        pi[l] = 0.0;
        dr[l] = 0.0;
        di[l] = 0.0;
        s[l] = g[l][0];
    }
    for (k = 1; k <= n; ++k) {
        ck[0] = c[0][k];
        ck[1] = c[1][k];
        gk[0] = g[0][k];
        gk[1] = g[1][k];
        for (l = 0; l < 2; ++l) {
            t[l] = dr[l] * xr[l] - di[l] * xi[l] + pr[l];
            u[l] = dr[l] * xi[l] + di[l] * xr[l] + pi[l];
            dr[l] = t[l];
            di[l] = u[l];
            t[l] = pr[l] * xr[l] - pi[l] * xi[l] + ck[l];
            u[l] = pr[l] * xi[l] + pi[l] * xr[l];
            pr[l] = t[l];
            pi[l] = u[l];
            s[l] = s[l] * r[l] + gk[l];
        }
    }
    A->pr = pr[0];
    A->pi = pi[0];
    A->dr = dr[0];
    A->di = di[0];
    A->s = s[0];
    B->pr = pr[1];
    B->pi = pi[1];
    B->dr = dr[1];
    B->di = di[1];
    B->s = s[1];
}

/* Real Horner (xi = 0) for one point. */
static void rhorner1(int n, eval_t *A)
{
    const double *c = A->c, *g = A->g;
    const double x = A->xr, r = A->r;
    double p = c[0], d = 0.0, s = g[0];
    int k;
    for (k = 1; k <= n; ++k) {
        d = d * x + p;
        p = p * x + c[k];
        s = s * r + g[k];
    }
    A->pr = p;
    A->pi = 0.0;
    A->dr = d;
    A->di = 0.0;
    A->s = s;
}

/* Real Horner for two points, lane-wise (SIMD-friendly, see horner2). */
static void rhorner2(int n, eval_t *A, eval_t *B)
{
    const double *c[2], *g[2];
    double x[2], r[2], p[2], d[2], s[2], ck[2], gk[2];
    int k, l;
    c[0] = A->c;
    c[1] = B->c;
    g[0] = A->g;
    g[1] = B->g;
    x[0] = A->xr;
    x[1] = B->xr;
    r[0] = A->r;
    r[1] = B->r;
    for (l = 0; l < 2; ++l) {
        p[l] = c[l][0];
        d[l] = 0.0;
        s[l] = g[l][0];
    }
    for (k = 1; k <= n; ++k) {
        ck[0] = c[0][k];
        ck[1] = c[1][k];
        gk[0] = g[0][k];
        gk[1] = g[1][k];
        for (l = 0; l < 2; ++l) {
            d[l] = d[l] * x[l] + p[l];
            p[l] = p[l] * x[l] + ck[l];
            s[l] = s[l] * r[l] + gk[l];
        }
    }
    A->pr = p[0];
    A->pi = 0.0;
    A->dr = d[0];
    A->di = 0.0;
    A->s = s[0];
    B->pr = p[1];
    B->pi = 0.0;
    B->dr = d[1];
    B->di = 0.0;
    B->s = s[1];
}

/* From the Horner results at z form (num, den) with num/den = p(z)/p'(z):
 *   direct:   num = p(z),   den = p'(z)
 *   reversed: num = z q(w), den = n q(w) - w q'(w)   (w = 1/z)
 * *bnd: rounding-error bound scaled like num (g S(|z|), resp. g S_q(|w|)|z|).
 * Returns 1 if the backward-error rule |p(z)| <= g S(|z|) holds (reversed:
 * |q(w)| <= g S_q(|w|), the same test since q(w) = w^n p(z)). */
static int eval_finish(int n, double zr, double zi, const eval_t *E, double *nr, double *ni,
                       double *dnr, double *dni, double *bnd)
{
    const int conv = (fabs(E->pr) + fabs(E->pi) <= E->s);
    if (!E->rev) {
        *nr = E->pr;
        *ni = E->pi;
        *dnr = E->dr;
        *dni = E->di;
        *bnd = E->s;
    } else {
        *nr = zr * E->pr - zi * E->pi;
        *ni = zr * E->pi + zi * E->pr;
        *dnr = (double)n * E->pr - (E->xr * E->dr - E->xi * E->di);
        *dni = (double)n * E->pi - (E->xr * E->di + E->xi * E->dr);
        *bnd = E->s / E->r;
    }
    return conv;
}

/* Inclusion radius of a converged approximation, in units of its error estimate err:
 * err >= |p(z0)/p'(z0)| at the point z0 of the stopping sweep (|p| plus its rounding
 * bound), a disc of radius n |p(z0)/p'(z0)| around z0 holds a root (the Newton inclusion
 * theorem), and the final step moved z0 by |p/p'| <= err: a disc of (n + 1) err around
 * the returned point holds a root.  Doubled for the rounding of p'. */
#define WARM_INCLUSION(n) (2.0 * (double)((n) + 1))

/* Apply the Aberth correction num / (den - num S) to approximation i of Z
 * (E: its evaluation, S = S_i).  upper != 0: the approximation represents a
 * conjugate pair and is reflected back into the upper half plane (the pair
 * as a set is unchanged).  Applies the stopping rules; returns 1 when the
 * approximation has converged (its err is then set).  window > 0 (a pair in the warm
 * start's Newton phase, parloco_poly_roots_warm_near_axis): the pair is also taken as
 * converged after this step when the disc of WARM_INCLUSION err around it (err from this
 * evaluation, as at a stopping sweep) lies wholly in Im z > window (1 + |Re z|): it holds a
 * root there, and the step's own error (about the square of the start's) is not polished. */
static int aberth_update(const poly_t *P, approx_t *Z, int i, const eval_t *E, double Sr,
                         double Si, int upper, double window)
{
    double nr, ni, dr, di, bnd, br, bi, cr = 0.0, ci = 0.0, xr, xi;
    int cv = eval_finish(P->n, Z->re[i], Z->im[i], E, &nr, &ni, &dr, &di, &bnd), stepped = 1;
    br = dr - (nr * Sr - ni * Si);
    bi = di - (nr * Si + ni * Sr);
    {
        const double b2 = br * br + bi * bi;
        if (b2 > D2_MIN && b2 < D2_MAX) { /* inline fast path of cdiv */
            const double t = 1.0 / b2;
            cr = (nr * br + ni * bi) * t;
            ci = (ni * br - nr * bi) * t;
        } else if (br != 0.0 || bi != 0.0) {
            cdiv(nr, ni, br, bi, &cr, &ci);
        } else {
            cr = ci = HUGE_VAL;
        }
        xr = Z->re[i] - cr;
        xi = Z->im[i] - ci;
    }
    if (!is_finite2(xr, xi)) {
        /* deterministic nudge off a critical point / coincident points */
        const double sc = root_scale(P);
        xr = Z->re[i] * 1.0007 - Z->im[i] * 7e-4 + 1e-3 * sc;
        xi = Z->im[i] * 1.0007 + Z->re[i] * 7e-4 + 7e-4 * sc;
        cv = 0;
        stepped = 0;
        Z->cprev[i] = 0.0;
    } else if (!cv) {
        const double cm = fabs(cr) + fabs(ci), cp = Z->cprev[i], zm = fabs(xr) + fabs(xi);
        if (cp <= CSTOP_LOCAL * zm &&
            cm * cm * cm <= PARLOCO_ROOTS_CSTOP * DBL_EPSILON * zm * cp * cp)
            cv = 1;
        Z->cprev[i] = cm;
    }
    if (upper && !(xi > 0.0)) {
        Z->sym[i] = 1; /* fell onto or across the real axis (split_fallen_pairs) */
        xi = -xi;
        if (xi == 0.0)
            xi = DBL_EPSILON * fabs(xr) + DBL_MIN;
    }
    Z->re[i] = xr;
    Z->im[i] = xi;
    if (cv || (window > 0.0 && stepped && !Z->sym[i])) {
        /* first-order rounding-limited error estimate (|p| + g S) / |p'|; a pair in the window's
           Newton phase is taken when the disc of WARM_INCLUSION err around it lies beyond the
           window (false for an infinite radius) */
        const double dm = cabs2(dr, di), err = (dm > 0.0) ? (cabs2(nr, ni) + bnd) / dm : HUGE_VAL;
        const double radius = WARM_INCLUSION(P->n) * err;
        cv = cv || xi - radius > window * (1.0 + fabs(xr) + radius);
        if (cv) {
            Z->err[i] = err;
            Z->conv[i] = 1;
        }
    }
    return cv;
}

/* Same for a real approximation (all quantities real). */
static int real_update(const poly_t *P, approx_t *X, int i, const eval_t *E, double S)
{
    const int n = P->n;
    const double x = X->re[i];
    double num, den, bnd, b, c = 0.0, xn;
    int cv = (fabs(E->pr) <= E->s);
    if (!E->rev) {
        num = E->pr;
        den = E->dr;
        bnd = E->s;
    } else {
        num = x * E->pr;
        den = (double)n * E->pr - E->xr * E->dr;
        bnd = E->s / E->r;
    }
    b = den - num * S;
    xn = HUGE_VAL;
    if (b != 0.0) {
        c = num / b;
        xn = x - c;
    }
    if (!isfinite(xn)) {
        xn = x * 1.0007 + 1e-3 * root_scale(P);
        cv = 0;
        X->cprev[i] = 0.0;
    } else if (!cv) {
        const double cm = fabs(c), cp = X->cprev[i];
        if (cp <= CSTOP_LOCAL * fabs(xn) &&
            cm * cm * cm <= PARLOCO_ROOTS_CSTOP * DBL_EPSILON * fabs(xn) * cp * cp)
            cv = 1;
        X->cprev[i] = cm;
    }
    X->re[i] = xn;
    if (cv) {
        X->err[i] = (den != 0.0) ? (fabs(num) + bnd) / fabs(den) : HUGE_VAL;
        X->conv[i] = 1;
    }
    return cv;
}


/* ------------------------------------------------------------------------ */
/* initial approximations                                                   */

/* Newton polygon: circles (start index k1, count m, radius u), ascending u. */
static int newton_polygon(const poly_t *P, int *k1s, int *ms, double *us)
{
    const int n = P->n;
    double la[NMAX + 1];
    int h[NMAX + 1] = {0}, nh = 0, k, e; /* (initialised: cppcheck uninitvar) */
    for (k = 0; k <= n; ++k) /* independent: pipelined */
        la[k] = (P->a[k] != 0.0) ? log(fabs(P->a[k])) : 0.0;
    for (k = 0; k <= n; ++k) {
        if (P->a[k] == 0.0)
            continue;
        /* upper hull, left to right: drop the last vertex while it lies on or
           below the segment from the one before it to k */
        while (nh >= 2) {
            const int k0 = h[nh - 2], kk = h[nh - 1];
            const double c = (double)(kk - k0) * (la[k] - la[k0]) -
                             (la[kk] - la[k0]) * (double)(k - k0);
            if (c < 0.0)
                break;
            --nh;
        }
        h[nh++] = k;
    }
    for (e = 0; e + 1 < nh; ++e) {
        const int m = h[e + 1] - h[e];
        const double q = fabs(P->a[h[e]] / P->a[h[e + 1]]);
        k1s[e] = h[e];
        ms[e] = m;
        /* u = q^(1/m) */
        if (m == 1)
            us[e] = q;
        else if (m == 2)
            us[e] = sqrt(q);
        else if (m == 4)
            us[e] = sqrt(sqrt(q));
        else
            us[e] = exp((la[h[e]] - la[h[e + 1]]) / (double)m);
    }
    return nh - 1;
}

/* Unconstrained start (Bini 1996): m points per circle at angles
 * 2 pi j/m + 2 pi k1/n + 0.7 (not conjugate-symmetric). */
static void general_start(const poly_t *P, approx_t *Z)
{
    int k1s[NMAX], ms[NMAX], nc, e, j, idx = 0, kprev = 0;
    double us[NMAX], pc = SIGMA_C, ps = SIGMA_S, t;
    const int n = P->n;
    nc = newton_polygon(P, k1s, ms, us);
    for (e = 0; e < nc; ++e) {
        const int m = ms[e];
        double cr, ci;
        for (; kprev < k1s[e]; ++kprev) {
            t = pc * ROT[n][0] - ps * ROT[n][1];
            ps = pc * ROT[n][1] + ps * ROT[n][0];
            pc = t;
        }
        cr = us[e] * pc;
        ci = us[e] * ps;
        for (j = 0; j < m; ++j, ++idx) {
            Z->re[idx] = cr;
            Z->im[idx] = ci;
            t = cr * ROT[m][0] - ci * ROT[m][1];
            ci = cr * ROT[m][1] + ci * ROT[m][0];
            cr = t;
        }
    }
}

/* Signs of p(+x) and p(-x), x > 0 (1: negative, an exact 0 counts as positive), from the even
 * and odd parts, p(+-x) = E(x^2) +- x O(x^2); for x > 1 the reversed polynomial at 1/x
 * (sign p(x) = sign(x)^n sign q(1/x)): no overflow. */
static void real_signs(const poly_t *P, double x, int *sp, int *sn)
{
    const int n = P->n, rev = (x > 1.0);
    const double t = rev ? 1.0 / x : x, t2 = t * t;
    const double *c = rev ? P->ad : P->a; /* ascending in t */
    double E = 0.0, O = 0.0;
    int j;
    for (j = n - (n & 1); j >= 0; j -= 2)
        E = E * t2 + c[j];
    for (j = n - 1 + (n & 1); j >= 1; j -= 2)
        O = O * t2 + c[j];
    O *= t;
    *sp = (E + O < 0.0);
    *sn = (E - O < 0.0) ^ (rev & n & 1);
}

#ifndef SPLIT_TRIES
#define SPLIT_TRIES 8
#endif
#ifndef SAMPLE_POINTS
#define SAMPLE_POINTS 32
#endif

/* Real starting points from the signs of p on a geometric grid of SAMPLE_POINTS radii from
 * lo to hi on either side of 0 (and at 0, +-infinity): one real approximation in each grid
 * interval where p changes sign, at its geometric middle (positive ones first in X).  Every
 * such interval holds an odd number of real roots, so this is a lower bound of the real
 * count with its parity; two real roots closer than the grid step look like none, and the
 * symmetric phase splits a pair that falls onto the real axis there (split_fallen_pairs).
 * One Horner evaluation per radius for both signs.  Returns the number of reals. */
static int sample_reals(const poly_t *P, double lo, double hi, approx_t *X)
{
    const int n = P->n;
    const double f = pow(hi / lo, 1.0 / (double)(SAMPLE_POINTS - 1));
    double prev = 0.0, x = lo, xn[NMAX] = {0.0}; /* (initialised: cppcheck uninitvar) */
    int lp = (P->a[0] < 0.0), ln = lp, sp, sn, k, np = 0, nn = 0;
    for (k = 0; k <= SAMPLE_POINTS; ++k) {
        double mid;
        if (k < SAMPLE_POINTS) {
            real_signs(P, x, &sp, &sn);
            mid = (k == 0) ? 0.5 * x : sqrt(prev * x);
        } else { /* +-infinity: the leading coefficient */
            sp = (P->a[n] < 0.0);
            sn = sp ^ (n & 1);
            mid = 2.0 * prev;
        }
        if ((sp ^ lp) && np + nn < n)
            X->re[np++] = mid;
        if ((sn ^ ln) && np + nn < n)
            xn[nn++] = -mid;
        lp = sp;
        ln = sn;
        prev = x;
        x *= f;
    }
    for (k = 0; k < nn; ++k)
        X->re[np + k] = xn[k];
    for (k = 0; k < np + nn; ++k)
        X->im[k] = 0.0;
    return np + nn;
}

/* Conjugate-symmetric start: *nr real approximations in X, *nc pairs in Y. */
static void symmetric_start(const poly_t *P, approx_t *X, int *nr, approx_t *Y, int *ncp)
{
    const int n = P->n;
    int k1s[NMAX], ms[NMAX], pos[NMAX], neg[NMAX], cnt[NMAX], nc, e, j, r0, c0;
    double us[NMAX], b[NMAX + 1];

    nc = newton_polygon(P, k1s, ms, us);
    /* annulus boundaries b[0] = 0 < b[1] < ... < b[nc] = inf */
    b[0] = 0.0;
    for (e = 1; e < nc; ++e)
        b[e] = sqrt(us[e - 1] * us[e]);
    b[nc] = HUGE_VAL;
    /* the reals from the signs of p (sample_reals), binned into the annuli for the pairs */
    *nr = sample_reals(P, 0.5 * us[0], 2.0 * us[nc - 1], X);
    r0 = *nr;
    for (e = 0; e < nc; ++e)
        pos[e] = neg[e] = 0;
    for (j = 0; j < r0; ++j) {
        const double x = fabs(X->re[j]);
        for (e = 0; e + 1 < nc && x > b[e + 1]; ++e)
            ;
        if (X->re[j] > 0.0)
            pos[e]++;
        else
            neg[e]++;
    }
    /* distribute the c0 pairs over the circles by their free slots */
    c0 = (n - r0) / 2;
    {
        int tot = 0;
        for (e = 0; e < nc; ++e) {
            const int fr = ms[e] - pos[e] - neg[e];
            cnt[e] = (fr > 0) ? fr / 2 : 0;
            tot += cnt[e];
        }
        while (tot < c0) { /* add where the most free slots remain */
            int best = 0, bf = -NMAX - 1;
            for (e = 0; e < nc; ++e) {
                const int fr = ms[e] - pos[e] - neg[e] - 2 * cnt[e];
                if (fr > bf) {
                    bf = fr;
                    best = e;
                }
            }
            cnt[best]++;
            ++tot;
        }
        while (tot > c0) { /* remove where the fewest free slots remain */
            int best = -1, bf = NMAX + 1;
            for (e = 0; e < nc; ++e) {
                const int fr = ms[e] - pos[e] - neg[e] - 2 * cnt[e];
                if (cnt[e] > 0 && fr < bf) {
                    bf = fr;
                    best = e;
                }
            }
            if (best < 0) /* cannot happen: tot > c0 >= 0 counts some cnt[e] > 0 */
                break;
            cnt[best]--;
            --tot;
        }
    }
    /* Pairs: as if all m_e points of circle e were equally spaced on the
     * full circle with the real ones sitting on the axis (at angle 0 if the
     * annulus has positive reals, at pi if it has negative ones); the upper
     * half of that pattern, rotated by 0.02. */
    *ncp = 0;
    for (e = 0; e < nc; ++e) {
        const int ce = cnt[e];
        int first, step;
        double cr, ci, t;
        if (ce == 0)
            continue;
        if (pos[e] > 0 && neg[e] > 0) { /* angles 2 pi k / (2c + 2) */
            first = step = 2 * ce + 2;
        } else if (pos[e] > 0) { /* 2 pi k / (2c + 1) */
            first = step = 2 * ce + 1;
        } else if (neg[e] > 0) { /* pi (2k - 1) / (2c + 1) */
            first = 4 * ce + 2;
            step = 2 * ce + 1;
        } else { /* pi (2k - 1) / (2c) */
            first = 4 * ce;
            step = 2 * ce;
        }
        cr = us[e] * (ROT[first][0] * DELTA_C - ROT[first][1] * DELTA_S);
        ci = us[e] * (ROT[first][0] * DELTA_S + ROT[first][1] * DELTA_C);
        for (j = 0; j < ce; ++j, ++*ncp) {
            Y->re[*ncp] = cr;
            Y->im[*ncp] = ci;
            t = cr * ROT[step][0] - ci * ROT[step][1];
            ci = cr * ROT[step][1] + ci * ROT[step][0];
            cr = t;
        }
    }
}

/* ------------------------------------------------------------------------ */
/* Aberth sums                                                              */

/* Unconstrained: S = sum_{k != i} 1/(z_i - z_k). */
static void gsum1(int n, int i, const approx_t *Z, double *Sr, double *Si)
{
    double sr = 0.0, si = 0.0;
    int k;
    for (k = 0; k < n; ++k)
        if (k != i)
            add_inv(Z->re[i] - Z->re[k], Z->im[i] - Z->im[k], &sr, &si);
    *Sr = sr;
    *Si = si;
}

/* Unconstrained, two roots i, j (lanes 0, 1), terms k not in {i, j}.
 * S[0..1]: S_i (re, im), S[2..3]: S_j. */
static void gsum2(int n, int i, int j, const approx_t *Z, double *S)
{
    double xr[2], xi[2], sr[2] = {0.0, 0.0}, si[2] = {0.0, 0.0};
    int k, l;
    xr[0] = Z->re[i];
    xr[1] = Z->re[j];
    xi[0] = Z->im[i];
    xi[1] = Z->im[j];
    for (k = 0; k < n; ++k) {
        double dr[2], di[2], m[2], t[2];
        if (k == i || k == j)
            continue;
        for (l = 0; l < 2; ++l) {
            dr[l] = xr[l] - Z->re[k];
            di[l] = xi[l] - Z->im[k];
            m[l] = dr[l] * dr[l] + di[l] * di[l];
        }
        if (m[0] > D2_MIN && m[0] < D2_MAX && m[1] > D2_MIN && m[1] < D2_MAX) {
            for (l = 0; l < 2; ++l) {
                t[l] = 1.0 / m[l];
                sr[l] += dr[l] * t[l];
                si[l] -= di[l] * t[l];
            }
        } else {
            add_inv(dr[0], di[0], &sr[0], &si[0]);
            add_inv(dr[1], di[1], &sr[1], &si[1]);
        }
    }
    S[0] = sr[0];
    S[1] = si[0];
    S[2] = sr[1];
    S[3] = si[1];
}

/* Symmetric phase, two pair representatives y_i, y_j (lanes 0, 1): terms of
 * the reals, of both members of the other pairs (not i, j), and of the own
 * conjugate, 1/(y - conj y) = -i/(2 Im y).  For a pair (c +- i d):
 * 1/(y - c - i d) + 1/(y - c + i d) = (u (m1 + m2) - i (p1 m2 + p2 m1))/(m1 m2),
 * u = Re y - c, p1 = Im y - d, p2 = Im y + d, m1 = u^2 + p1^2, m2 = u^2 + p2^2. */
static void ysum2(const approx_t *X, int nr, const approx_t *Y, int nc, int i, int j,
                  double *S)
{
    double a[2], b[2], sr[2] = {0.0, 0.0}, si[2] = {0.0, 0.0};
    int k, l;
    a[0] = Y->re[i];
    a[1] = Y->re[j];
    b[0] = Y->im[i];
    b[1] = Y->im[j];
    for (k = 0; k < nr; ++k) {
        double u[2], m[2], t[2];
        for (l = 0; l < 2; ++l) {
            u[l] = a[l] - X->re[k];
            m[l] = u[l] * u[l] + b[l] * b[l];
        }
        if (m[0] > D2_MIN && m[0] < D2_MAX && m[1] > D2_MIN && m[1] < D2_MAX) {
            for (l = 0; l < 2; ++l) {
                t[l] = 1.0 / m[l];
                sr[l] += u[l] * t[l];
                si[l] -= b[l] * t[l];
            }
        } else {
            add_inv(u[0], b[0], &sr[0], &si[0]);
            add_inv(u[1], b[1], &sr[1], &si[1]);
        }
    }
    for (k = 0; k < nc; ++k) {
        double u[2], p1[2], p2[2], m1[2], m2[2], m[2], t[2];
        if (k == i || k == j)
            continue;
        for (l = 0; l < 2; ++l) {
            u[l] = a[l] - Y->re[k];
            p1[l] = b[l] - Y->im[k];
            p2[l] = b[l] + Y->im[k];
            m1[l] = u[l] * u[l] + p1[l] * p1[l];
            m2[l] = u[l] * u[l] + p2[l] * p2[l];
            m[l] = m1[l] * m2[l];
        }
        if (m[0] > PR_MIN && m[0] < PR_MAX && m[1] > PR_MIN && m[1] < PR_MAX) {
            for (l = 0; l < 2; ++l) {
                t[l] = 1.0 / m[l];
                sr[l] += u[l] * (m1[l] + m2[l]) * t[l];
                si[l] -= (p1[l] * m2[l] + p2[l] * m1[l]) * t[l];
            }
        } else {
            for (l = 0; l < 2; ++l)
                add_inv_2(u[l], p1[l], u[l], p2[l], &sr[l], &si[l]);
        }
    }
    for (l = 0; l < 2; ++l)
        si[l] -= 0.5 / b[l];
    S[0] = sr[0];
    S[1] = si[0];
    S[2] = sr[1];
    S[3] = si[1];
}

/* Symmetric phase, two reals x_i, x_j (lanes 0, 1): other reals (not i, j)
 * and pairs, 1/(x - y) + 1/(x - conj y) = 2 (x - Re y) / |x - y|^2. */
static void xsum2(const approx_t *X, int nr, const approx_t *Y, int nc, int i, int j,
                  double *S)
{
    double x[2], s[2] = {0.0, 0.0};
    int k, l;
    x[0] = X->re[i];
    x[1] = X->re[j];
    for (k = 0; k < nr; ++k) {
        double d[2];
        if (k == i || k == j)
            continue;
        for (l = 0; l < 2; ++l)
            d[l] = x[l] - X->re[k];
        if (fabs(d[0]) > 1e-300 && fabs(d[1]) > 1e-300) {
            for (l = 0; l < 2; ++l)
                s[l] += 1.0 / d[l];
        } else {
            for (l = 0; l < 2; ++l)
                if (fabs(d[l]) > 1e-300)
                    s[l] += 1.0 / d[l];
        }
    }
    for (k = 0; k < nc; ++k) {
        double d[2], m[2];
        for (l = 0; l < 2; ++l) {
            d[l] = x[l] - Y->re[k];
            m[l] = d[l] * d[l] + Y->im[k] * Y->im[k];
        }
        if (m[0] > D2_MIN && m[0] < D2_MAX && m[1] > D2_MIN && m[1] < D2_MAX) {
            for (l = 0; l < 2; ++l)
                s[l] += 2.0 * d[l] / m[l];
        } else {
            for (l = 0; l < 2; ++l)
                if (m[l] > D2_MIN && m[l] < D2_MAX)
                    s[l] += 2.0 * d[l] / m[l];
        }
    }
    S[0] = s[0];
    S[1] = s[1];
}

/* Symmetric phase, pair representative y = Y_i: contributions of the reals,
 * of the other pairs (both members, skipping pair `skip`), and of conj(y). */
static void ysum(const approx_t *X, int nr, const approx_t *Y, int nc, int i, int skip,
                 double *Sr, double *Si)
{
    const double yr = Y->re[i], yi = Y->im[i];
    double sr = 0.0, si = 0.0;
    int k;
    for (k = 0; k < nr; ++k)
        add_inv(yr - X->re[k], yi, &sr, &si);
    for (k = 0; k < nc; ++k) {
        if (k == i || k == skip)
            continue;
        add_inv_2(yr - Y->re[k], yi - Y->im[k], yr - Y->re[k], yi + Y->im[k], &sr, &si);
    }
    si -= 0.5 / yi; /* 1/(y - conj y) = -i / (2 Im y) */
    *Sr = sr;
    *Si = si;
}

/* cross term between pair representatives y_i and y_j (both members of j),
 * same formula as in ysum2 */
static void ysum_cross(const approx_t *Y, int i, int j, double *Sr, double *Si)
{
    const double u = Y->re[i] - Y->re[j], p1 = Y->im[i] - Y->im[j], p2 = Y->im[i] + Y->im[j];
    const double m1 = u * u + p1 * p1, m2 = u * u + p2 * p2, m = m1 * m2;
    if (m > PR_MIN && m < PR_MAX) {
        const double t = 1.0 / m;
        *Sr += u * (m1 + m2) * t;
        *Si -= (p1 * m2 + p2 * m1) * t;
    } else {
        add_inv_2(u, p1, u, p2, Sr, Si);
    }
}

/* Symmetric phase, real x = X_i: other reals (skipping `skip`) and pairs,
 * 1/(x - y) + 1/(x - conj y) = 2 (x - Re y) / |x - y|^2. */
static double xsum(const approx_t *X, int nr, const approx_t *Y, int nc, int i, int skip)
{
    const double x = X->re[i];
    double s = 0.0;
    int k;
    for (k = 0; k < nr; ++k) {
        double d;
        if (k == i || k == skip)
            continue;
        d = x - X->re[k];
        if (fabs(d) > 1e-300)
            s += 1.0 / d;
    }
    for (k = 0; k < nc; ++k) {
        const double d = x - Y->re[k];
        const double m = d * d + Y->im[k] * Y->im[k];
        if (m > D2_MIN && m < D2_MAX)
            s += 2.0 * d / m;
    }
    return s;
}

/* ------------------------------------------------------------------------ */
/* sweeps                                                                   */

/* One Gauss-Seidel sweep of the unconstrained iteration over Z[0..n-1].
 * Active approximations are taken two at a time: their evaluations are
 * independent and interleaved; z_i is updated before S_j uses it. */
static void general_sweep(const poly_t *P, approx_t *Z, int n)
{
    int i = 0, j;
    for (;;) {
        eval_t A, B;
        double S[4];
        while (i < n && Z->conv[i])
            ++i;
        if (i >= n)
            break;
        j = i + 1;
        while (j < n && Z->conv[j])
            ++j;
        eval_prep(P, Z->re[i], Z->im[i], &A);
        if (j >= n) {
            horner1(n, &A);
            gsum1(n, i, Z, &S[0], &S[1]);
            (void)aberth_update(P, Z, i, &A, S[0], S[1], 0, 0.0);
            break;
        }
        eval_prep(P, Z->re[j], Z->im[j], &B);
        horner2(n, &A, &B);
        gsum2(n, i, j, Z, S);
        add_inv(Z->re[i] - Z->re[j], Z->im[i] - Z->im[j], &S[0], &S[1]);
        (void)aberth_update(P, Z, i, &A, S[0], S[1], 0, 0.0);
        add_inv(Z->re[j] - Z->re[i], Z->im[j] - Z->im[i], &S[2], &S[3]);
        (void)aberth_update(P, Z, j, &B, S[2], S[3], 0, 0.0);
        i = j + 1;
    }
}

/* One sweep of the conjugate-symmetric iteration over the active reals of X, then the active
 * pair representatives of Y, two at a time (their evaluations independent and interleaved;
 * x_i is updated before S_j uses it: Gauss-Seidel).  sums != 0: Aberth's update with the sums
 * S_i; sums == 0: plain Newton (the warm start's phase, newton_from), each approximation on
 * its own: the same update with S = 0, whose z - N/(1 - N S) divides by exactly 1, and the
 * same stopping rules and error estimates.  Returns 0 when, in Newton mode, a pair
 * representative fell onto or across the real axis (the real count may have changed: only
 * Aberth's iteration can settle that; the sweep stops there), else 1.  Always inlined, so that
 * each of its two callers gets it with `sums` a constant (as a shared function the flag cost the
 * cold Table 3.4 solve 0.45k and the warm one 0.26k instructions, callgrind -O2; worst stack
 * unchanged, make cross). */
static PARLOCO_KERNEL_INLINE int symmetric_sweep(const poly_t *P, approx_t *X, int nr, approx_t *Y, int nc, int sums,
                                                 double window)
{
    const int n = P->n;
    int i = 0, j;
    for (;;) {
        eval_t A, B;
        double d, S2[2] = {0.0, 0.0};
        while (i < nr && X->conv[i])
            ++i;
        if (i >= nr)
            break;
        j = i + 1;
        while (j < nr && X->conv[j])
            ++j;
        eval_prep(P, X->re[i], 0.0, &A);
        if (j >= nr) {
            rhorner1(n, &A);
            (void)real_update(P, X, i, &A, sums ? xsum(X, nr, Y, nc, i, -1) : 0.0);
            break;
        }
        eval_prep(P, X->re[j], 0.0, &B);
        rhorner2(n, &A, &B);
        if (sums) {
            xsum2(X, nr, Y, nc, i, j, S2);
            d = X->re[i] - X->re[j];
            if (fabs(d) > 1e-300)
                S2[0] += 1.0 / d;
        }
        (void)real_update(P, X, i, &A, S2[0]);
        if (sums) {
            d = X->re[j] - X->re[i];
            if (fabs(d) > 1e-300)
                S2[1] += 1.0 / d;
        }
        (void)real_update(P, X, j, &B, S2[1]);
        i = j + 1;
    }
    i = 0;
    for (;;) {
        eval_t A, B;
        double Sr = 0.0, Si = 0.0, S4[4] = {0.0, 0.0, 0.0, 0.0};
        while (i < nc && Y->conv[i])
            ++i;
        if (i >= nc)
            break;
        j = i + 1;
        while (j < nc && Y->conv[j])
            ++j;
        eval_prep(P, Y->re[i], Y->im[i], &A);
        if (j >= nc) {
            horner1(n, &A);
            if (sums)
                ysum(X, nr, Y, nc, i, -1, &Sr, &Si);
            (void)aberth_update(P, Y, i, &A, Sr, Si, 1, window);
            return sums || !Y->sym[i];
        }
        eval_prep(P, Y->re[j], Y->im[j], &B);
        horner2(n, &A, &B);
        if (sums) {
            ysum2(X, nr, Y, nc, i, j, S4);
            ysum_cross(Y, i, j, &S4[0], &S4[1]);
        }
        (void)aberth_update(P, Y, i, &A, S4[0], S4[1], 1, window);
        if (sums)
            ysum_cross(Y, j, i, &S4[2], &S4[3]);
        (void)aberth_update(P, Y, j, &B, S4[2], S4[3], 1, window);
        if (!sums && (Y->sym[i] || Y->sym[j]))
            return 0;
        i = j + 1;
    }
    return 1;
}

static int count_active(const approx_t *Z, int m)
{
    int k, a = 0;
    for (k = 0; k < m; ++k)
        a += !Z->conv[k];
    return a;
}

/* Sign of p(x) at real x: -1, 0 or 1 (reversed polynomial for |x| > 1: no overflow). */
static int real_sign(const poly_t *P, double x)
{
    const int n = P->n, rev = (fabs(x) > 1.0);
    const double *c = rev ? P->a : P->ad, t = rev ? 1.0 / x : x; /* descending in t */
    double v = c[0];
    int k;
    for (k = 1; k <= n; ++k)
        v = v * t + c[k];
    if (rev && x < 0.0 && (n & 1))
        v = -v;
    return (v > 0.0) - (v < 0.0);
}

/* A pair representative y whose update fell onto or across the real axis (marked in Y->sym
 * by aberth_update) may stand for two real roots that the parity start did not count (two
 * real roots in one annulus look like none to a sign test).  It becomes two reals at
 * Re y -+ d when p proves two real roots there: p(Re y) of the opposite sign to p(Re y - d)
 * and p(Re y + d) (a root on either side), tried for d = 2^k Im y, k < SPLIT_TRIES, with no real
 * approximation already inside.  A pair left as it is (no proof) just goes on; should it
 * stall, the symmetric constraint is dropped as for any wrong layout. */
static void split_fallen_pairs(const poly_t *P, approx_t *X, int *nr, approx_t *Y, int *nc)
{
    int k = 0, j, split;
    while (k < *nc) {
        const double c = Y->re[k];
        double d = dmax(Y->im[k], 1e-8 * fabs(c) + 1e-300);
        split = 0;
        if (Y->sym[k] && !Y->conv[k]) {
            const int s0 = real_sign(P, c);
            int tries;
            for (tries = 0; tries < SPLIT_TRIES && !split && s0 != 0; ++tries, d *= 2.0) {
                split = (real_sign(P, c - d) == -s0) && (real_sign(P, c + d) == -s0);
                for (j = 0; j < *nr && split; ++j)
                    split = !(fabs(X->re[j] - c) < d);
            }
            d *= 0.5;
        }
        Y->sym[k] = 0;
        if (!split) {
            ++k;
            continue;
        }
        for (j = 0; j < 2; ++j) {
            X->re[*nr + j] = j ? c + d : c - d;
            X->im[*nr + j] = 0.0;
            X->err[*nr + j] = 0.0;
            X->cprev[*nr + j] = 0.0;
            X->conv[*nr + j] = 0;
        }
        *nr += 2;
        for (j = k + 1; j < *nc; ++j) {
            Y->re[j - 1] = Y->re[j];
            Y->im[j - 1] = Y->im[j];
            Y->err[j - 1] = Y->err[j];
            Y->cprev[j - 1] = Y->cprev[j];
            Y->conv[j - 1] = Y->conv[j];
            Y->sym[j - 1] = Y->sym[j];
        }
        --*nc;
    }
}

/* Every approximation unconverged, with no correction or error yet (before a phase's sweeps). */
static void start_iteration(approx_t *X, int nr, approx_t *Y, int nc)
{
    int k;
    for (k = 0; k < nr; ++k) {
        X->conv[k] = 0;
        X->cprev[k] = 0.0;
        X->err[k] = 0.0;
    }
    for (k = 0; k < nc; ++k) {
        Y->conv[k] = 0;
        Y->cprev[k] = 0.0;
        Y->err[k] = 0.0;
        Y->sym[k] = 0;
    }
}

/* Driver from a conjugate-symmetric start (nr reals in X, nc upper-half-plane
 * pair representatives in Y, nr + 2 nc = n): symmetric phase, then (if
 * needed) the unconstrained one.  On return Z holds all n approximations.
 * Returns the number of sweeps. */
static int aberth_from(const poly_t *P, approx_t *X, int nr, approx_t *Y, int nc, approx_t *Z)
{
    const int n = P->n;
    int k, it = 0, act;

    start_iteration(X, nr, Y, nc);
    for (;;) {
        act = count_active(X, nr) + 2 * count_active(Y, nc);
        if (act == 0 || it >= PARLOCO_ROOTS_MAX_ITER)
            break;
        if ((it >= SYM_SWEEPS_MIN && 4 * act <= n) || it >= SYM_SWEEPS_MAX)
            break;
        (void)symmetric_sweep(P, X, nr, Y, nc, 1, 0.0);
        split_fallen_pairs(P, X, &nr, Y, &nc);
        ++it;
    }
    /* expand to the full list: reals, then y, conj y */
    for (k = 0; k < nr; ++k) {
        Z->re[k] = X->re[k];
        Z->im[k] = 0.0;
        Z->err[k] = X->err[k];
        Z->cprev[k] = X->cprev[k];
        Z->conv[k] = X->conv[k];
        Z->sym[k] = 1;
    }
    for (k = 0; k < nc; ++k) {
        const int a = nr + 2 * k, b = a + 1;
        Z->re[a] = Z->re[b] = Y->re[k];
        Z->im[a] = Y->im[k];
        Z->im[b] = -Y->im[k];
        Z->err[a] = Z->err[b] = Y->err[k];
        Z->cprev[a] = Z->cprev[b] = Y->cprev[k];
        Z->conv[a] = Z->conv[b] = Y->conv[k];
        Z->sym[a] = Z->sym[b] = 1;
    }
    if (act > 0 && it < PARLOCO_ROOTS_MAX_ITER) {
        /* stalled: leave the symmetric configuration (deterministic,
           index-dependent perturbation of relative size ~1e-3) */
        for (k = 0; k < n; ++k) {
            if (!Z->conv[k]) {
                const double m = fabs(Z->re[k]) + fabs(Z->im[k]);
                Z->sym[k] = 0;
                const double fr = 1e-3 * ROT[k + 3][0], fi = 1e-3 * ROT[k + 3][1];
                const double xr = Z->re[k], xi = Z->im[k];
                Z->re[k] = xr + xr * fr - xi * fi;
                Z->im[k] = xi + xr * fi + xi * fr + ((k & 1) ? 1e-3 : -7e-4) * m;
                Z->cprev[k] = 0.0;
            }
        }
        while (it < PARLOCO_ROOTS_MAX_ITER && count_active(Z, n) > 0) {
            general_sweep(P, Z, n);
            ++it;
        }
    }
    /* not converged: Newton inclusion radius n |p/p'| at the final point */
    for (k = 0; k < n; ++k) {
        if (!Z->conv[k]) {
            eval_t A;
            double nr_, ni_, dr, di, bnd, dm;
            int cv;
            eval_prep(P, Z->re[k], Z->im[k], &A);
            horner1(n, &A);
            cv = eval_finish(n, Z->re[k], Z->im[k], &A, &nr_, &ni_, &dr, &di, &bnd);
            dm = cabs2(dr, di);
            if (!(dm > 0.0))
                Z->err[k] = HUGE_VAL;
            else if (cv)
                Z->err[k] = (cabs2(nr_, ni_) + bnd) / dm;
            else
                Z->err[k] = (double)n * cabs2(nr_, ni_) / dm;
            Z->conv[k] = cv;
        }
    }
    return it;
}

/* Warm start from m given approximations (the roots of a nearby polynomial,
 * e.g. the previous solve's) into X (the reals) and Y (the pairs, by their
 * im > 0 members), the symmetric phase's layout.  Returns the number of reals
 * when usable: m == n, all finite, conjugate-symmetric as this file's outputs
 * are (reals with im == 0, as many im > 0 as im < 0); else -1 (start cold). */
static int warm_start(const poly_t *P, int m, const double *sre, const double *sim, approx_t *X,
                      approx_t *Y)
{
    int nr = 0, nc = 0, nlow = 0, k;
    if (m != P->n)
        return -1;
    for (k = 0; k < m; ++k) {
        if (!is_finite2(sre[k], sim[k]))
            return -1;
        if (sim[k] == 0.0) {
            X->re[nr] = sre[k];
            X->im[nr++] = 0.0;
        } else if (sim[k] > 0.0) {
            Y->re[nc] = sre[k];
            Y->im[nc++] = sim[k];
        } else {
            ++nlow;
        }
    }
    return (nlow == nc) ? nr : -1;
}

/* ------------------------------------------------------------------------ */
/* warm start: Newton alone, certified                                      */

/* The Newton phase's result is the set of all n roots: every approximation converged and
 * the n inclusion discs (WARM_INCLUSION err around each real, each pair representative and
 * its conjugate) are pairwise disjoint, so each holds exactly one of the n roots.  (Two
 * approximations that converged to one root, the failure Aberth's repulsion prevents, have
 * overlapping discs.)  Squared distances against squared radii: no square roots. */
static int newton_certified(const poly_t *P, const approx_t *X, int nr, const approx_t *Y, int nc)
{
    const double f = WARM_INCLUSION(P->n);
    double worst = 0.0;
    int i, j;
    for (i = 0; i < nr; ++i) {
        if (!X->conv[i])
            return 0;
        for (j = i + 1; j < nr; ++j) {
            const double r = f * (X->err[i] + X->err[j]);
            if (!(fabs(X->re[i] - X->re[j]) > r))
                return 0;
        }
        worst = (X->err[i] > worst || X->err[i] != X->err[i]) ? X->err[i] : worst; /* (a NaN stays) */
    }
    for (j = 0; j < nc; ++j) { /* the same distance to y and to conj y */
        const double bound = f * (worst + Y->err[j]);
        if (Y->im[j] * Y->im[j] > bound * bound)
            continue; /* every real's test below passes: Im^2 > bound^2 >= r^2 (rounding is monotonic) */
        for (i = 0; i < nr; ++i) {
            const double u = X->re[i] - Y->re[j], r = f * (X->err[i] + Y->err[j]);
            if (!(u * u + Y->im[j] * Y->im[j] > r * r))
                return 0;
        }
    }
    for (i = 0; i < nc; ++i) {
        /* apart from its conjugate (2 Im y > 2 r), and non-real for classify_and_pair's rule */
        if (!Y->conv[i] || !(Y->im[i] > f * Y->err[i])
            || !(Y->im[i] > 8.0 * DBL_EPSILON * (fabs(Y->re[i]) + Y->im[i])))
            return 0;
        for (j = i + 1; j < nc; ++j) { /* y_i against y_j and conj y_j (the nearer: y_j) */
            const double u = Y->re[i] - Y->re[j], v = Y->im[i] - Y->im[j], r = f * (Y->err[i] + Y->err[j]);
            if (!(u * u + v * v > r * r))
                return 0;
        }
    }
    return 1;
}

/* Plain Newton from a warm start (nr reals in X, nc upper-half-plane representatives in
 * Y), at most WARM_NEWTON_SWEEPS sweeps; 1 and all n approximations in Z (reals, then
 * y, conj y, as aberth_from leaves them) when newton_certified, else 0 (X, Y changed).
 * *sweeps: the sweeps run.  Not inlined: its frame stays off aberth_from's deeper path. */
#ifndef WARM_NEWTON_SWEEPS
#define WARM_NEWTON_SWEEPS 6
#endif
PARLOCO_NOINLINE static int newton_from(const poly_t *P, approx_t *X, int nr, approx_t *Y, int nc, approx_t *Z,
                                        int *sweeps, double window)
{
    int k, it = 0;
    start_iteration(X, nr, Y, nc);
    while (it < WARM_NEWTON_SWEEPS && count_active(X, nr) + count_active(Y, nc) > 0) {
        ++it;
        if (!symmetric_sweep(P, X, nr, Y, nc, 0, window)) { /* plain Newton */
            *sweeps = it;
            return 0;
        }
    }
    *sweeps = it;
    if (!newton_certified(P, X, nr, Y, nc))
        return 0;
    for (k = 0; k < nr; ++k) {
        Z->re[k] = X->re[k];
        Z->im[k] = 0.0;
        Z->err[k] = X->err[k];
        Z->cprev[k] = X->cprev[k];
        Z->conv[k] = 1;
        Z->sym[k] = 1;
    }
    for (k = 0; k < nc; ++k) {
        const int a = nr + 2 * k, b = a + 1;
        Z->re[a] = Z->re[b] = Y->re[k];
        Z->im[a] = Y->im[k];
        Z->im[b] = -Y->im[k];
        Z->err[a] = Z->err[b] = Y->err[k];
        Z->cprev[a] = Z->cprev[b] = Y->cprev[k];
        Z->conv[a] = Z->conv[b] = 1;
        Z->sym[a] = Z->sym[b] = 1;
    }
    return 1;
}

static int vieta_ok(const poly_t *P, const approx_t *Z, int n);

/* The solve: from the warm start when it is usable, else from the cold one
 * (Newton polygon circles and the reals at sign changes).  A warm start is first tried by
 * plain Newton (newton_from); its result is taken (*newton = 1, the Vieta check passed)
 * when certified, else the Aberth iteration runs from the same start.  One call of
 * aberth_from, and one call of this function, so that it is inlined with a single X, Y
 * (stack goal). */
static int aberth(const poly_t *P, int m, const double *sre, const double *sim, approx_t *Z, int *newton,
                  double window)
{
    approx_t X, Y;
    int nr = (m > 0) ? warm_start(P, m, sre, sim, &X, &Y) : -1, nc = (P->n - nr) / 2, it = 0;
    *newton = 0;
    if (nr >= 0) {
        if (newton_from(P, &X, nr, &Y, nc, Z, &it, window) && vieta_ok(P, Z, P->n)) {
            *newton = 1;
            return it;
        }
        (void)warm_start(P, m, sre, sim, &X, &Y); /* the start again, for Aberth */
    }
    if (nr < 0)
        symmetric_start(P, &X, &nr, &Y, &nc);
    return it + aberth_from(P, &X, nr, &Y, nc, Z);
}

/* Plain unconstrained iteration from the Bini start: the fallback when the
 * Vieta check fails, and (with -DPARLOCO_ROOTS_NO_SYMMETRY) the whole solver,
 * for comparison. */
static int aberth_general_only(const poly_t *P, approx_t *Z)
{
    const int n = P->n;
    int k, it = 0;
    general_start(P, Z);
    for (k = 0; k < n; ++k) {
        Z->sym[k] = 0;
        Z->conv[k] = 0;
        Z->cprev[k] = 0.0;
        Z->err[k] = 0.0;
    }
    while (it < PARLOCO_ROOTS_MAX_ITER && count_active(Z, n) > 0) {
        general_sweep(P, Z, n);
        ++it;
    }
    for (k = 0; k < n; ++k) {
        if (!Z->conv[k]) {
            eval_t A;
            double nr_, ni_, dr, di, bnd, dm;
            eval_prep(P, Z->re[k], Z->im[k], &A);
            horner1(n, &A);
            (void)eval_finish(n, Z->re[k], Z->im[k], &A, &nr_, &ni_, &dr, &di, &bnd);
            dm = cabs2(dr, di);
            Z->err[k] = (dm > 0.0) ? (double)n * cabs2(nr_, ni_) / dm : HUGE_VAL;
        }
    }
    return it;
}

/* ------------------------------------------------------------------------ */
/* post-processing                                                          */

/* One real Newton step at real x, accepted only if |step| <= maxstep. */
static double real_newton(const poly_t *P, double x, double maxstep)
{
    const int n = P->n;
    const double *a = P->a;
    double p, d, dx;
    int k;
    if (fabs(x) <= 1.0) {
        p = a[n];
        d = 0.0;
        for (k = n - 1; k >= 0; --k) {
            d = d * x + p;
            p = p * x + a[k];
        }
        if (d == 0.0)
            return x;
        dx = p / d;
    } else {
        const double w = 1.0 / x;
        double e;
        p = a[0];
        d = 0.0;
        for (k = 1; k <= n; ++k) {
            d = d * w + p;
            p = p * w + a[k];
        }
        e = (double)n * p - w * d;
        if (e == 0.0)
            return x;
        dx = x * (p / e);
    }
    if (isfinite(dx) && fabs(dx) <= maxstep)
        return x - dx;
    return x;
}

/* Real-root classification and conjugate pairing (real coefficients).
 *  1. z is real if |Im z| <= max(err, 8 eps |z|) (err: per-root estimate).
 *  2. A real polynomial has an even number of non-real roots; if the count is
 *     odd, the non-real root with the smallest |Im z| / err becomes real.
 *  3. Each remaining non-real root is paired with the unpaired one closest to
 *     its conjugate; if they agree within 2 (err_i + err_j) the pair is
 *     replaced by an exact conjugate pair (averaged).  Roots that come from
 *     the symmetric phase are exact reals / exact pairs already.
 *  4. Real roots: imaginary part set to 0; those that were complex
 *     approximations get one real Newton step (step bounded by err). */
static void classify_and_pair(const poly_t *P, approx_t *Z, int n)
{
    int isreal[NMAX], paired[NMAX], i, j, nonreal = 0;
    for (i = 0; i < n; ++i) {
        const double mag = fabs(Z->re[i]) + fabs(Z->im[i]);
        const double tol = dmax(Z->err[i], 8.0 * DBL_EPSILON * mag);
        isreal[i] = (fabs(Z->im[i]) <= tol);
        paired[i] = isreal[i] || Z->sym[i];
        if (!isreal[i])
            ++nonreal;
    }
    if (nonreal & 1) {
        int best = -1;
        double bestq = 0.0;
        for (i = 0; i < n; ++i) {
            double q;
            if (isreal[i])
                continue;
            q = fabs(Z->im[i]) / dmax(Z->err[i], DBL_MIN);
            if (best < 0 || q < bestq) {
                best = i;
                bestq = q;
            }
        }
        if (best < 0) /* cannot happen: an odd count of non-real roots is not zero */
            best = 0;
        isreal[best] = 1;
        paired[best] = 1;
        Z->sym[best] = 0;
        Z->err[best] = dmax(Z->err[best], fabs(Z->im[best]));
    }
    for (i = 0; i < n; ++i) {
        int best = -1;
        double bestd = 0.0;
        if (paired[i])
            continue;
        for (j = 0; j < n; ++j) {
            double dr, di, d;
            if (j == i || paired[j])
                continue;
            dr = Z->re[i] - Z->re[j];
            di = Z->im[i] + Z->im[j];
            d = dr * dr + di * di;
            if (best < 0 || d < bestd) {
                best = j;
                bestd = d;
            }
        }
        if (best >= 0 && sqrt(bestd) <= 2.0 * (Z->err[i] + Z->err[best])) {
            const double re = 0.5 * (Z->re[i] + Z->re[best]);
            const double im = 0.5 * (fabs(Z->im[i]) + fabs(Z->im[best]));
            const double e = dmax(Z->err[i], Z->err[best]) + 0.5 * sqrt(bestd);
            Z->re[i] = re;
            Z->re[best] = re;
            Z->im[i] = (Z->im[i] < 0.0) ? -im : im;
            Z->im[best] = -Z->im[i];
            Z->err[i] = e;
            Z->err[best] = e;
            paired[i] = 1;
            paired[best] = 1;
        }
    }
    for (i = 0; i < n; ++i) {
        if (isreal[i]) {
            if (Z->im[i] != 0.0 || !Z->sym[i])
                Z->re[i] = real_newton(P, Z->re[i], Z->err[i]);
            Z->im[i] = 0.0;
        }
    }
}

/* A-posteriori consistency check with two Vieta relations,
 *   sum z_i = -a_{n-1}/a_n   and   sum 1/z_i = -a_1/a_0,
 * the first sensitive to the large roots, the second to the small ones.
 * A root approximated twice while another one is missed (the failure mode
 * of any simultaneous iteration with a too-early stop) shows up as a
 * discrepancy far above the error estimates.  Tolerances: 4 sum err_i (resp.
 * 4 sum err_i/|z_i|^2) plus a rounding term. */
static int vieta_ok(const poly_t *P, const approx_t *Z, int n)
{
    const double *a = P->a;
    double s1r = 0.0, s1i = 0.0, s2r = 0.0, s2i = 0.0, e1 = 0.0, e2 = 0.0, m1 = 0.0, m2 = 0.0;
    double t1, t2;
    int k;
    for (k = 0; k < n; ++k) {
        const double zr = Z->re[k], zi = Z->im[k], m2z = zr * zr + zi * zi;
        double ir, ii;
        s1r += zr;
        s1i += zi;
        e1 += Z->err[k];
        m1 += fabs(zr) + fabs(zi);
        if (m2z > D2_MIN && m2z < D2_MAX) {
            const double t = 1.0 / m2z;
            ir = zr * t;
            ii = -zi * t;
            e2 += Z->err[k] * t;
        } else {
            if (!(zr != 0.0 || zi != 0.0))
                return 0;
            cdiv(1.0, 0.0, zr, zi, &ir, &ii);
            e2 += HUGE_VAL;
        }
        s2r += ir;
        s2i += ii;
        m2 += fabs(ir) + fabs(ii);
    }
    t1 = -a[n - 1] / a[n];
    t2 = -a[1] / a[0];
    m1 = 4.0 * e1 + 8.0 * (double)n * DBL_EPSILON * (m1 + fabs(t1));
    m2 = 4.0 * e2 + 8.0 * (double)n * DBL_EPSILON * (m2 + fabs(t2));
    return (fabs(s1r - t1) + fabs(s1i) <= m1) && (fabs(s2r - t2) + fabs(s2i) <= m2);
}

/* Order: real roots first by value; then non-real ones by real part, then
 * by |imaginary part|, negative imaginary part first (so that conjugate
 * pairs are adjacent even when several pairs share a real part). */
static int root_before(double ar, double ai, double br, double bi)
{
    const int areal = (ai == 0.0), breal = (bi == 0.0);
    if (areal != breal)
        return areal;
    if (ar != br)
        return ar < br;
    if (fabs(ai) != fabs(bi))
        return fabs(ai) < fabs(bi);
    return ai < bi;
}

static void sort_roots(approx_t *Z, int n)
{
    int i, j;
    for (i = 1; i < n; ++i) {
        const double xr = Z->re[i], xi = Z->im[i], xe = Z->err[i];
        const int xc = Z->conv[i];
        for (j = i; j > 0 && root_before(xr, xi, Z->re[j - 1], Z->im[j - 1]); --j) {
            Z->re[j] = Z->re[j - 1];
            Z->im[j] = Z->im[j - 1];
            Z->err[j] = Z->err[j - 1];
            Z->conv[j] = Z->conv[j - 1];
        }
        Z->re[j] = xr;
        Z->im[j] = xi;
        Z->err[j] = xe;
        Z->conv[j] = xc;
    }
}

/* ------------------------------------------------------------------------ */
/* public API                                                               */

int parloco_root_is_real(double re, double im, double err, double rel_tol)
{
    return fabs(im) <= dmax(err, rel_tol * hypot(re, im));
}

int parloco_poly_roots_warm(int degree, const double coeffs[], int m, const double start_re[],
                            const double start_im[], double roots_re[], double roots_im[],
                            int *n_roots, double root_error[], int converged[], int *iterations)
{
    return parloco_poly_roots_warm_near_axis(degree, coeffs, m, start_re, start_im, 0.0, roots_re, roots_im,
                                             n_roots, root_error, converged, iterations);
}

int parloco_poly_roots_warm_near_axis(int degree, const double coeffs[], int m, const double start_re[],
                                      const double start_im[], double window, double roots_re[],
                                      double roots_im[], int *n_roots, double root_error[], int converged[],
                                      int *iterations)
{
    poly_t P;
    approx_t Z;
    double norm = 0.0, gam;
    int k, d, nz, n, e, iters = 0, status = PARLOCO_OK, consistent, newton = 0;

    if (n_roots != NULL)
        *n_roots = 0;
    if (iterations != NULL)
        *iterations = 0;
    if (coeffs == NULL || roots_re == NULL || roots_im == NULL || n_roots == NULL)
        return PARLOCO_BAD_INPUT;
    if (m < 0 || (m > 0 && (start_re == NULL || start_im == NULL)) || !(window >= 0.0))
        return PARLOCO_BAD_INPUT;
    if (degree < 1 || degree > NMAX)
        return PARLOCO_BAD_INPUT;
    for (k = 0; k <= degree; ++k) {
        if (!isfinite(coeffs[k]))
            return PARLOCO_BAD_INPUT;
        norm = dmax(norm, fabs(coeffs[k]));
    }
    if (norm == 0.0)
        return PARLOCO_BAD_INPUT;

    /* effective degree: drop (relatively) zero leading coefficients */
    d = degree;
    while (d > 0 && fabs(coeffs[d]) <= PARLOCO_ROOTS_LEAD_TOL * norm)
        --d;
    if (d == 0)
        return PARLOCO_OK; /* nonzero constant: no roots */

    /* scale by 2^-e (exact) so that max |a_k| is in [0.5, 1) */
    (void)frexp(norm, &e);
    if (e > -1000 && e < 1000) {
        const double f = ldexp(1.0, -e);
        for (k = 0; k <= d; ++k)
            P.a[k] = coeffs[k] * f;
    } else {
        for (k = 0; k <= d; ++k)
            P.a[k] = ldexp(coeffs[k], -e);
    }
    /* dynamic range beyond double precision: the scaled coefficients (max in
       [0.5, 1)) are subnormal, the rounding-error bounds underflow and the
       stopping rule is meaningless.  Still solved, but reported.  (Counted
       without a branch per coefficient, as the checks below.) */
    for (k = 0, nz = 0; k <= d; ++k)
        nz += P.a[k] != 0.0 && fabs(P.a[k]) < DBL_MIN / DBL_EPSILON;
    if (nz > 0)
        status = PARLOCO_NO_CONVERGENCE;
    for (k = d + 1; k <= NMAX; ++k) /* (defined everywhere: gcc -O1 -Wmaybe-uninitialized) */
        P.a[k] = 0.0;
    /* exact zero roots are deflated (P.a[d] != 0 ends the loop) */
    nz = 0;
    while (P.a[nz] == 0.0)
        ++nz;
    n = d - nz;
    P.n = n;
    for (k = 0; nz > 0 && k <= n; ++k)
        P.a[k] = P.a[k + nz];
    gam = 2.0 * (double)(n > 0 ? n : 1) * DBL_EPSILON; /* 4 n u */
    for (k = 0; k <= n; ++k) {
        P.g[k] = gam * fabs(P.a[k]);
        P.ad[n - k] = P.a[k];
        P.gd[n - k] = P.g[k];
    }

    if (n >= 1) {
#ifdef PARLOCO_ROOTS_NO_SYMMETRY
        (void)newton;
        (void)window;
        iters = aberth_general_only(&P, &Z);
        classify_and_pair(&P, &Z, n);
        consistent = vieta_ok(&P, &Z, n);
#else
        iters = aberth(&P, m, start_re, start_im, &Z, &newton, window);
        /* (a certified Newton result is exact reals and pairs, classified and checked already) */
        if (!newton)
            classify_and_pair(&P, &Z, n);
        consistent = newton || vieta_ok(&P, &Z, n);
        if (!consistent) {
            /* safety net: redo with the unconstrained iteration from Bini's
               start (rare; counted in the sweeps) */
            iters += aberth_general_only(&P, &Z);
            classify_and_pair(&P, &Z, n);
            consistent = vieta_ok(&P, &Z, n);
        }
#endif
        {
            int unsound = !consistent; /* (the check of the roots returned, computed once) */
            double finite = 0.0;
            for (k = 0; k < n; ++k) {
                unsound += !Z.conv[k];
                finite += Z.re[k] * 0.0 + Z.im[k] * 0.0; /* NaN for an inf or NaN */
            }
            if (unsound > 0 || finite != 0.0)
                status = PARLOCO_NO_CONVERGENCE;
        }
    }
    for (k = n; k < d; ++k) {
        Z.re[k] = 0.0;
        Z.im[k] = 0.0;
        Z.err[k] = 0.0;
        Z.conv[k] = 1;
    }
    sort_roots(&Z, d);
    for (k = 0; k < d; ++k) {
        roots_re[k] = Z.re[k];
        roots_im[k] = Z.im[k];
    }
    for (k = 0; root_error != NULL && k < d; ++k)
        root_error[k] = Z.err[k];
    for (k = 0; converged != NULL && k < d; ++k)
        converged[k] = Z.conv[k];
    *n_roots = d;
    if (iterations != NULL)
        *iterations = iters;
    return status;
}

/* Linear extrapolation of a root at z, zb the step before: z + (z - zb) when |z| <= 1,
 * else in w = 1/t, 1/(2/z - 1/zb) = z zb / (2 zb - z). */
static void extrapolate(double zr, double zi, double br, double bi, double *pr, double *pi)
{
    if (zr * zr + zi * zi <= 1.0) {
        *pr = 2.0 * zr - br;
        *pi = 2.0 * zi - bi;
    } else if (zi == 0.0 && bi == 0.0) {
        *pr = zr * br / (2.0 * br - zr);
        *pi = 0.0;
    } else {
        cdiv(zr * br - zi * bi, zr * bi + zi * br, 2.0 * br - zr, 2.0 * bi - zi, pr, pi);
    }
}

int parloco_poly_roots_predict(int n, const double re[], const double im[], int n_before,
                               const double before_re[], const double before_im[], double out_re[],
                               double out_im[])
{
    double finite = 0.0;
    int k, moved = 0;
    if (re == NULL || im == NULL || out_re == NULL || out_im == NULL || n < 1 || n > NMAX)
        return 0;
    for (k = 0; k < n; ++k) {
        out_re[k] = re[k];
        out_im[k] = im[k];
    }
    if (n_before != n || before_re == NULL || before_im == NULL)
        return 0;
    for (k = 0; k < n; ++k) /* NaN for an inf or NaN anywhere */
        finite += re[k] * 0.0 + im[k] * 0.0 + before_re[k] * 0.0 + before_im[k] * 0.0;
    if (finite != 0.0)
        return 0;
    /* root k with root k the step before (this file's order), when both are of one kind */
    for (k = 0; k < n; ++k) {
        const int kind = (im[k] > 0.0) - (im[k] < 0.0); /* 0: real, +-1: a pair's member */
        double pr, pi;
        if (kind != (before_im[k] > 0.0) - (before_im[k] < 0.0))
            continue;
        extrapolate(re[k], im[k], before_re[k], before_im[k], &pr, &pi);
        if (!(pr * 0.0 + pi * 0.0 == 0.0) || kind != (pi > 0.0) - (pi < 0.0))
            continue; /* not finite, or the prediction would change the root's kind */
        out_re[k] = pr;
        out_im[k] = pi;
        ++moved;
    }
    return moved;
}

int parloco_poly_roots_ex(int degree, const double coeffs[], double roots_re[], double roots_im[],
                          int *n_roots, double root_error[], int converged[], int *iterations)
{
    return parloco_poly_roots_warm(degree, coeffs, 0, NULL, NULL, roots_re, roots_im, n_roots,
                                   root_error, converged, iterations);
}

int parloco_poly_roots(int degree, const double coeffs[], double roots_re[], double roots_im[],
                       int *n_roots)
{
    return parloco_poly_roots_warm(degree, coeffs, 0, NULL, NULL, roots_re, roots_im, n_roots, NULL,
                                   NULL, NULL);
}
