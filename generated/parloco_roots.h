/*
 * parloco_roots.h: complex roots of real polynomials of degree <= 16 (Aberth-Ehrlich)
 *
 * Runtime C that no derivation produces: `make derive` copies runtime/parloco_roots.h
 * byte for byte into generated/ and into every robot folder: edit runtime/parloco_roots.h,
 * never a copy (tests/test_roots.py checks that the copies match).
 */

/* parloco_roots.h -- complex roots of real-coefficient polynomials, degree <= 16.
 *
 * Simultaneous Aberth-Ehrlich iteration (Ehrlich 1967, Aberth 1973) with
 * Newton-polygon initial approximations and a backward-error stopping rule
 * (Bini 1996, "Numerical computation of polynomial zeros by means of Aberth's
 * method", Numer. Algorithms 13), run first on a conjugate-symmetric set of
 * approximations (real ones + upper-half-plane pair representatives, layout
 * guessed from the signs of p on the real axis), then unconstrained if that
 * stalls.
 * No malloc, no static mutable state, no I/O: reentrant.  All work arrays
 * live on the stack (about 5.5 KB in total at -O2, gcc -fstack-usage).
 *
 * Output convention (both entry points):
 *   - Roots classified as real have roots_im[k] == 0.0 exactly; the others come
 *     in exact conjugate pairs (same real part, opposite imaginary parts).
 *   - Order: real roots first, ascending by value; then the non-real roots
 *     ascending by real part, then by |imaginary part|, and within a conjugate
 *     pair the one with negative imaginary part first (pairs are adjacent).
 *   - Output arrays must have room for `degree` entries.
 */
#ifndef PARLOCO_ROOTS_H
#define PARLOCO_ROOTS_H

/* The highest degree the root finders take (the 2-2-2 forward displacement's, Sec. 2.3.5):
 * the size of their work arrays. */
#define PARLOCO_ROOTS_MAX_DEGREE 16

/* Relative size below which a leading coefficient is treated as zero:
 * |coeffs[d]| <= PARLOCO_ROOTS_LEAD_TOL * max_k |coeffs[k]| drops degree d
 * (the corresponding root went to infinity, e.g. t = tan(theta/2) -> inf). */
#define PARLOCO_ROOTS_LEAD_TOL 1e-14

/* coeffs[0..degree], coeffs[k] multiplies t^k (ascending order). Leading zeros
   (|coeffs[degree]| <= 0 exactly, or <= PARLOCO_ROOTS_LEAD_TOL * max|coeffs|)
   reduce the effective degree; *n_roots receives the number of roots returned.
   Exact zero roots (coeffs[0] == 0, ...) are deflated exactly and returned as 0.
   Returns PARLOCO_OK, PARLOCO_BAD_INPUT (NaN/inf coefficient, degree out of
   range 1..16, all-zero polynomial, NULL pointers; *n_roots = 0 then), or
   PARLOCO_NO_CONVERGENCE (iteration cap hit, or the a-posteriori Vieta check
   failed, or the coefficients' dynamic range exceeds ~1e292 so that the
   rounding-error bounds underflow; the current approximations are still
   returned, converged[] tells which ones met the stopping rule).
   A nonzero constant (effective degree 0) gives PARLOCO_OK, *n_roots = 0. */
int parloco_poly_roots(int degree, const double coeffs[], double roots_re[], double roots_im[],
                       int *n_roots);

/* Same, plus optional outputs (each may be NULL):
 *   root_error[k]: a-posteriori error estimate for root k (absolute, in t).
 *     Converged roots: first-order rounding-limited estimate
 *       (|p(z)| + g*S(|z|)) / |p'(z)|,  S(r) = sum |a_k| r^k,  g = 4*n*u
 *     (u = DBL_EPSILON/2), i.e. about 4n * (condition number) * u * |z|,
 *     evaluated just before the final polishing step; for a double root it
 *     is of the order of the actual sqrt(eps)-level error.  (In the tests it
 *     was never smaller than the actual error.)
 *     Not converged: the Newton inclusion radius n*|p(z)/p'(z)| (a disc of that
 *     radius around z contains at least one exact root).
 *   converged[k]: 1 if root k met the stopping rule, else 0.
 *   iterations: number of Aberth sweeps performed. */
int parloco_poly_roots_ex(int degree, const double coeffs[], double roots_re[], double roots_im[],
                          int *n_roots, double root_error[], int converged[], int *iterations);

/* Same as parloco_poly_roots_ex, the iteration started from n_start given
 * approximations (start_re, start_im: e.g. the roots this function or
 * parloco_poly_roots returned for a nearby polynomial of the same degree, as
 * when solving along a trajectory).  The start is used when n_start equals the
 * effective degree (exact zero roots removed), every value is finite and it is
 * conjugate-symmetric as the outputs are (reals with im == 0.0 exactly, as many
 * im > 0 as im < 0); otherwise the cold start is used.  Stopping rules, the
 * Vieta safety net and the accuracy are those of the cold solve: a start only
 * changes how many sweeps are needed (*iterations).  n_start = 0: the cold
 * solve, exactly parloco_poly_roots_ex.  Returns as parloco_poly_roots_ex, and
 * PARLOCO_BAD_INPUT for n_start < 0 or a NULL start with n_start > 0. */
int parloco_poly_roots_warm(int degree, const double coeffs[], int n_start, const double start_re[],
                            const double start_im[], double roots_re[], double roots_im[],
                            int *n_roots, double root_error[], int converged[], int *iterations);

/* Same as parloco_poly_roots_warm, for a caller that needs full accuracy only near the
 * real axis (the 2-2-2 forward displacement, which back-substitutes only real and nearly
 * real roots and keeps the others as the next step's start): in the Newton phase, a pair
 * whose inclusion disc after a step (the disc that parloco_poly_roots_warm certifies, from
 * that step's evaluation) lies wholly in |Im z| > window (1 + |Re z|) is taken after that
 * step, unpolished: accurate to about the square of its start's error (1e-10 from a start
 * 1e-5 off) instead of to rounding; root_error[k] is its error bound (about the start's
 * error), the disc's radius 2 (n + 1) root_error[k].  It is still certified as one of the n roots (disjoint discs, the Vieta check),
 * and it and the exact root lie beyond the window.  When both this call and
 * parloco_poly_roots_warm take the Newton result, every root within the window (every real
 * one among them) has the same bits in both; when this call falls back to Aberth's
 * iteration (a far pair's wider disc may overlap another), it returns what
 * parloco_poly_roots_warm returns on its own fallback from that start.  window = 0:
 * parloco_poly_roots_warm, and so is window = +inf (no disc lies beyond it).
 * PARLOCO_BAD_INPUT also for window < 0 or NaN. */
int parloco_poly_roots_warm_near_axis(int degree, const double coeffs[], int n_start, const double start_re[],
                                      const double start_im[], double window, double roots_re[],
                                      double roots_im[], int *n_roots, double root_error[], int converged[],
                                      int *iterations);

/* Starting points for the next step of a trajectory from the roots of its last two steps
 * (re, im: the last, n of them; before_re, before_im: the step before, n_before of them;
 * both in this file's output order): root k is extrapolated linearly from root k of the step
 * before, in t when |t| <= 1, in 1/t otherwise (a root passing through infinity, theta = pi,
 * moves smoothly in 1/t), when both are of one kind (real, im > 0 or im < 0) and the
 * prediction is finite and of that kind too; otherwise it keeps its last value.  Index k
 * follows a root as long as the order of the roots does not change between the two steps
 * (where it does, e.g. a real root through infinity, the predictions of that step are poor
 * and parloco_poly_roots_warm falls back to its Aberth iteration).  The output is
 * conjugate-symmetric when the inputs are (a pair's members are extrapolated by mirrored
 * operations).  Writes n values to out_re, out_im (the last roots where nothing is
 * predicted); returns the number of roots extrapolated (0 when n_before != n, n is outside
 * 1..16 or a value is not finite). */
int parloco_poly_roots_predict(int n, const double re[], const double im[], int n_before,
                               const double before_re[], const double before_im[], double out_re[],
                               double out_im[]);

/* Real-root test for a caller who wants a stricter or looser rule than the one
 * applied internally.  Returns 1 if |im| <= max(err, rel_tol * |re + i im|).
 * The internal rule, already applied to the outputs (a root classified real
 * has im == 0.0 exactly), is: real if |Im z| <= max(err_z, 8 DBL_EPSILON
 * (|Re z| + |Im z|)), err_z being the internal error estimate (root_error);
 * if that leaves an odd number of non-real roots, the one with the smallest
 * |Im z|/err_z is made real; approximations from the conjugate-symmetric
 * phase are exactly real or exact pairs by construction.  To apply a
 * stricter rule, re-test the complex outputs with this helper. */
int parloco_root_is_real(double re, double im, double err, double rel_tol);

#endif /* PARLOCO_ROOTS_H */
