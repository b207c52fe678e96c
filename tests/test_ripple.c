/* camboost: tests of the flow-stability tools (src/study_ripple.c) and of
 * the booster's delivered-flow ripple from the angle-resolved solution
 * (paper §4.3 fig. 17).
 *
 * Each test is named for the fact it checks. DFT tolerances: a mixed-radix
 * FFT of n points computes each coefficient with an error of order
 * eps log2(n) times the signal's largest value (Higham, Accuracy and
 * Stability of Numerical Algorithms, ch. 24); 64 eps log2(n) max|x| is
 * used, a wide margin that still fails on any real leakage between orders. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "camboost/units.h"
#include "camboost/camboost.h"
#include "camboost/point.h"
#include "camboost/ripple.h"

#define EPS DBL_EPSILON

static void assert_near(double got, double want, double tol, const char *what)
{
    if (!(fabs(got - want) <= tol))
        fail_msg("%s: got %.17g, want %.17g (tolerance %g, off by %g)", what,
                 got, want, tol, fabs(got - want));
}

static double fft_tol(size_t n, double scale)
{
    return 64.0 * EPS * log2((double)n + 1.0) * scale;
}

/* Grid lengths: powers of two, highly composite, prime, odd. */
static const size_t lengths[] = {256, 360, 97, 1000, 1081, 45};
#define NLENGTHS (sizeof lengths / sizeof lengths[0])

/* x_j = m + A cos(2 pi k j / n + phi) has amplitude A at order k and 0 at
 * every other order; the mean m is reported apart (DC is not a harmonic:
 * amplitude[0] = 0). For every grid length, every order up to n/2 - 1. */
static void pure_sinusoid_gives_its_amplitude_at_its_order(void **state)
{
    (void)state;
    for (size_t g = 0; g < NLENGTHS; g++) {
        const size_t n = lengths[g];
        const int kmax = (int)(n / 2);
        double *x = malloc(n * sizeof *x), *amp = malloc((n / 2 + 1) * sizeof *amp);
        assert_non_null(x);
        assert_non_null(amp);
        const int orders[] = {1, 2, 3, 7, 12, kmax - 1};
        for (size_t o = 0; o < sizeof orders / sizeof orders[0]; o++) {
            const int k = orders[o];
            if (k < 1 || k >= (int)((n + 1) / 2))
                continue;
            const double m = 5.7, a = 0.35, phi = 0.3 + 0.1 * k;
            for (size_t j = 0; j < n; j++)
                x[j] = m + a * cos(2.0 * M_PI * k * (double)j / (double)n + phi);
            double mean = 0.0;
            cb_error err;
            assert_int_equal(cb_harmonics(x, n, kmax, amp, &mean, &err), CB_OK);
            const double tol = fft_tol(n, m + a);
            assert_near(mean, m, tol, "mean (DC)");
            assert_true(amp[0] == 0.0);
            for (int q = 1; q <= kmax; q++) {
                char what[80];
                snprintf(what, sizeof what, "n %zu, order %d of a pure order %d", n, q, k);
                assert_near(amp[q], q == k ? a : 0.0, tol, what);
            }
        }
        free(x);
        free(amp);
    }
}

/* For n even the Nyquist order n/2 is a real coefficient: A (-1)^j has
 * amplitude A there (|X| / n, not 2 |X| / n). */
static void nyquist_order_is_not_doubled(void **state)
{
    (void)state;
    const size_t n = 360;
    double x[360], amp[181];
    for (size_t j = 0; j < n; j++)
        x[j] = 2.0 + ((j % 2) ? -0.5 : 0.5);
    cb_error err;
    assert_int_equal(cb_harmonics(x, n, 180, amp, NULL, &err), CB_OK);
    assert_near(amp[180], 0.5, fft_tol(n, 2.5), "Nyquist amplitude");
    for (int k = 1; k < 180; k++)
        assert_near(amp[k], 0.0, fft_tol(n, 2.5), "other orders");
}

/* Deterministic pseudo-random samples (64-bit LCG, Knuth MMIX constants). */
static double lcg(uint64_t *s)
{
    *s = *s * 6364136223846793005ULL + 1442695040888963407ULL;
    return (double)(*s >> 11) / 9007199254740992.0;
}

/* Parseval: the variance of the samples equals the power of the harmonics,
 * sum_{0<k<n/2} A_k^2 / 2 + A_{n/2}^2 (n even). Relative tolerance: both
 * sides are sums of n positive terms, each with a relative error of a few
 * eps log n: 1e-12. */
static void parseval_variance_equals_harmonic_power(void **state)
{
    (void)state;
    for (size_t g = 0; g < NLENGTHS; g++) {
        const size_t n = lengths[g];
        const int kmax = (int)(n / 2);
        double *x = malloc(n * sizeof *x), *amp = malloc((n / 2 + 1) * sizeof *amp);
        assert_non_null(x);
        assert_non_null(amp);
        uint64_t seed = 12345 + n;
        double sum = 0.0;
        for (size_t j = 0; j < n; j++) {
            x[j] = 6.0 + lcg(&seed) - 0.5;
            sum += x[j];
        }
        const double mean_direct = sum / (double)n;
        double var = 0.0;
        for (size_t j = 0; j < n; j++)
            var += (x[j] - mean_direct) * (x[j] - mean_direct);
        var /= (double)n;
        double mean;
        cb_error err;
        assert_int_equal(cb_harmonics(x, n, kmax, amp, &mean, &err), CB_OK);
        double power = 0.0;
        for (int k = 1; k <= kmax; k++)
            power += (n % 2 == 0 && (size_t)k == n / 2) ? amp[k] * amp[k] : 0.5 * amp[k] * amp[k];
        char what[60];
        snprintf(what, sizeof what, "Parseval, n = %zu", n);
        assert_near(power, var, 1e-12 * var, what);
        assert_near(mean, mean_direct, fft_tol(n, 6.5), "mean");
        free(x);
        free(amp);
    }
}

/* Orders beyond n/2 are not resolved by n samples: refused. */
static void orders_beyond_half_the_samples_are_rejected(void **state)
{
    (void)state;
    double x[10] = {0}, amp[12];
    cb_error err;
    assert_int_equal(cb_harmonics(x, 10, 6, amp, NULL, &err), CB_ERR_RANGE);
    assert_non_null(strstr(err.message, "order 6 is out of range [1, 5]"));
    assert_int_equal(cb_harmonics(x, 10, 0, amp, NULL, &err), CB_ERR_RANGE);
    assert_int_equal(cb_harmonics(x, 1, 1, amp, NULL, &err), CB_ERR_RANGE);
}

/* Ripple statistics of a known sequence: mean 6, min 5, max 8. */
static void ripple_stats_of_a_known_sequence(void **state)
{
    (void)state;
    const double x[] = {5.0, 6.0, 8.0, 5.0, 6.0};
    cb_ripple_stats s;
    cb_ripple_stats_eval(x, 5, &s);
    assert_near(s.mean, 6.0, 4 * EPS * 6.0, "mean");
    assert_true(s.min == 5.0 && s.max == 8.0 && s.peak_to_peak == 3.0);
    assert_near(s.ripple_pct, 25.0, 1e-13, "100 (max-min)/(2 mean)");
    assert_near(s.dip_pct, -100.0 / 6.0, 1e-13, "dip");
    assert_near(s.rise_pct, 200.0 / 6.0, 1e-13, "rise");
}

/* The line compliance: a closed volume V of oil of modulus beta takes a
 * flow Q(t) into its pressure as dp/dt = Q / C with C = V / beta. A
 * harmonic flow Q sin(2 pi f t) integrated over one period here, step by
 * step, swings the pressure by the amplitude the pulsation formula gives;
 * doubling the volume halves it, doubling the frequency halves it. */
static double integrated_amplitude(double q, double f, double v, double beta)
{
    const int n = 20000;
    const double dt = 1.0 / (f * n);
    double p = 0.0, lo = 0.0, hi = 0.0, prev = 0.0;
    for (int k = 1; k <= n; k++) {
        const double now = q * sin(2.0 * M_PI * f * k * dt);
        p += 0.5 * (prev + now) * dt * beta / v; /* dp = dV beta / V */
        prev = now;
        lo = fmin(lo, p);
        hi = fmax(hi, p);
    }
    return 0.5 * (hi - lo);
}

static void pulsation_into_a_line_compliance(void **state)
{
    (void)state;
    const double v = 0.5e-3, beta = 1.8e9, q = 0.35 * CB_LPM, f = 113.0;
    const double dp = cb_pulsation_amplitude(q, f, cb_line_capacitance(v, beta));
    assert_near(dp, integrated_amplitude(q, f, v, beta), 1e-6 * dp, "integrated swing");
    assert_near(cb_pulsation_amplitude(q, f, cb_line_capacitance(2.0 * v, beta)), 0.5 * dp,
                1e-12 * dp, "twice the volume");
    assert_near(cb_pulsation_amplitude(q, 2.0 * f, cb_line_capacitance(v, beta)), 0.5 * dp,
                1e-12 * dp, "twice the frequency");
    /* a few tenths of a bar: 0.35 L/min at 113 Hz into half a litre */
    assert_true(dp > 0.2 * CB_BAR && dp < 0.4 * CB_BAR);
    assert_true(cb_pulsation_amplitude(q, 0.0, cb_line_capacitance(v, beta)) == 0.0);
    assert_true(cb_pulsation_amplitude(q, f, 0.0) == 0.0);
}

/* Periodic resampling is exact at the sample times, linear between them
 * and wraps around the period (t = theta / omega for the booster). */
static void periodic_sampling_is_exact_on_the_grid_and_wraps(void **state)
{
    (void)state;
    const double x[4] = {1.0, 3.0, 2.0, 5.0};
    const double period = 0.1;
    double out[12];
    cb_error err;
    assert_int_equal(cb_periodic_sample(x, 4, period, 0.0, period / 4.0, 12, out, &err), CB_OK);
    for (int i = 0; i < 12; i++)
        assert_true(out[i] == x[i % 4]);
    assert_int_equal(cb_periodic_sample(x, 4, period, period / 8.0, period / 4.0, 4, out, &err), CB_OK);
    assert_near(out[0], 2.0, 4 * EPS * 5, "midpoint 0-1");
    assert_near(out[3], 3.0, 4 * EPS * 5, "midpoint 3-0 (wrap)");
    assert_int_equal(cb_periodic_sample(x, 4, -period, 0.0, 0.01, 1, out, &err), CB_ERR_RANGE);
}

/* ---- the booster ------------------------------------------------------ */

typedef struct solved {
    cb_model *m;
    cb_point p;
    cb_point_angles a;
} solved;

/* The reference design (3 pistons, 4 lobes, trapezoidal law) at the paper's
 * ripple point, 200 bar / 20 L/min, p3 20 bar, 50 degC. */
static void solve_reference(solved *s, unsigned losses, double step_deg)
{
    cb_design d;
    cb_design_reference(&d);
    assert_int_equal(d.pistons, 3);
    assert_int_equal(d.lobes, 4);
    assert_int_equal(d.cam_law, CB_CAM_TRAPEZOIDAL);
    cb_error err;
    if (cb_model_create(&d, step_deg * CB_DEG, &s->m, &err) != CB_OK)
        fail_msg("model: %s", err.message);
    cb_conditions c;
    cb_conditions_default(&c);
    c.p1 = 200.0 * CB_BAR;
    c.q1 = 20.0 * CB_LPM;
    c.losses = losses;
    if (cb_point_angles_create(s->m, &s->a, &err) != CB_OK)
        fail_msg("angles: %s", err.message);
    if (cb_point_solve(s->m, &c, &s->p, &s->a, &err) != CB_OK)
        fail_msg("solve: %s", err.message);
    assert_int_equal(s->p.status, CB_POINT_OK);
}

static void solved_free(solved *s)
{
    cb_point_angles_free(&s->a);
    cb_model_free(s->m);
}

/* Lossless, the trapezoidal ramps of 3 pistons phased a third of a lobe
 * apart sum to a constant delivery (the law is designed so): Q2(theta) is flat to
 * round-off, so its ripple is 0 and every harmonic is 0 (bounded by the FFT
 * error on a signal of size Q2), and Q2 is Q1 / r exactly. */
static void lossless_booster_has_no_ripple_and_no_harmonics(void **state)
{
    (void)state;
    solved s;
    solve_reference(&s, 0, 1.0);
    const size_t n = (size_t)s.a.steps;
    cb_ripple_stats st;
    cb_ripple_stats_eval(s.a.q_port2, n, &st);
    /* the sum of 3 flows rounds to a few ulps of the mean */
    assert_near(st.ripple_pct, 0.0, 100.0 * 8 * EPS, "lossless ripple, %");
    /* a sum of n terms: worst-case rounding n eps of the mean */
    assert_near(st.mean, s.p.q2, (double)n * EPS * s.p.q2, "record mean = point Q2");
    const int kmax = (int)(n / 2);
    cb_harmonic *h = calloc((size_t)kmax, sizeof *h);
    assert_non_null(h);
    int dominant = -1;
    cb_error err;
    const double rev_hz = fabs(s.p.omega) / (2.0 * M_PI);
    assert_int_equal(cb_ripple_spectrum(s.a.q_port2, n, rev_hz, 3e-13, kmax, h, &dominant, &err), CB_OK);
    for (int k = 0; k < kmax; k++)
        assert_near(h[k].q_amplitude, 0.0, fft_tol(n, st.max), "lossless harmonic");
    assert_int_equal(dominant, 0);
    free(h);
    solved_free(&s);
}

/* With every loss on, the ripple is a few per cent (paper: about +-3 %;
 * expected: "a few per cent") and its dominant order is N_P N_L = 12 of the
 * rotation frequency, the commutation frequency (12 switches into P2 a
 * revolution), carrying a good share of the peak-to-peak; each harmonic
 * sits at k times the rotation frequency. Checked at two grid resolutions.
 * (Not checked: that the orders other than the multiples of 12 are zero.
 * The solver works on one lobe period with identical pistons on the grid,
 * so the record repeats every lobe and every third of it by construction;
 * those zeros would only test the FFT, which the sinusoid tests above do.) */
static void lossy_booster_ripple_is_dominated_by_the_commutation_order(void **state)
{
    (void)state;
    const double steps[] = {1.0, 0.5};
    for (size_t g = 0; g < 2; g++) {
        solved s;
        solve_reference(&s, CB_LOSS_ALL, steps[g]);
        const size_t n = (size_t)s.a.steps;
        cb_ripple_stats st;
        cb_ripple_stats_eval(s.a.q_port2, n, &st);
        assert_true(st.ripple_pct > 0.5 && st.ripple_pct < 15.0);
        const int kmax = 96;
        cb_harmonic h[96];
        int dominant = -1;
        cb_error err;
        const double rev_hz = fabs(s.p.omega) / (2.0 * M_PI);
        assert_int_equal(cb_ripple_spectrum(s.a.q_port2, n, rev_hz, 3e-13, kmax, h, &dominant, &err),
                         CB_OK);
        const int npnl = 12;
        assert_int_equal(dominant, npnl);
        double top = 0.0;
        for (int k = 1; k <= kmax; k++)
            top = fmax(top, h[k - 1].q_amplitude);
        for (int k = 1; k <= kmax; k++) {
            assert_true(h[k - 1].order == k);
            assert_near(h[k - 1].frequency, k * rev_hz, 4 * EPS * k * rev_hz, "f_k = k n");
        }
        assert_true(h[npnl - 1].q_amplitude == top);
        /* the fundamental carries a good share of the ripple */
        assert_true(2.0 * h[npnl - 1].q_amplitude > 0.25 * st.peak_to_peak);
        solved_free(&s);
    }
}

/* The ripple converges with the angle step at first order: its dips are
 * the commutation flows, spread over the valve-opening windows on the grid,
 * and a window's edges are resolved to a step. So halving the step (1,
 * 0.5, 0.25 deg) halves the change: successive differences shrink by a
 * factor in [1.5, 2.5] (first order: 2), and the 1 deg value is within 10 %
 * of the Richardson limit r(0.25) + (r(0.25) - r(0.5)). A ripple that did
 * not converge (a grid artefact, a window not resolved) fails. */
static void ripple_converges_at_first_order_in_the_step(void **state)
{
    (void)state;
    const double steps[] = {1.0, 0.5, 0.25};
    double r[3];
    for (size_t g = 0; g < 3; g++) {
        solved s;
        solve_reference(&s, CB_LOSS_ALL, steps[g]);
        r[g] = s.p.q2_ripple_pct;
        solved_free(&s);
    }
    const double d1 = r[1] - r[0], d2 = r[2] - r[1];
    const double limit = r[2] + d2;
    print_message("  Q2 ripple %.4f / %.4f / %.4f %% at 1 / 0.5 / 0.25 deg, limit %.4f %%\n",
                  r[0], r[1], r[2], limit);
    if (!(d1 / d2 >= 1.5 && d1 / d2 <= 2.5))
        fail_msg("differences %.4g then %.4g %%: ratio %.3g, not first order", d1, d2, d1 / d2);
    assert_true(fabs(r[0] - limit) < 0.1 * limit);
}

int main(void)
{
    cb_library_init();
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(pure_sinusoid_gives_its_amplitude_at_its_order),
        cmocka_unit_test(nyquist_order_is_not_doubled),
        cmocka_unit_test(parseval_variance_equals_harmonic_power),
        cmocka_unit_test(orders_beyond_half_the_samples_are_rejected),
        cmocka_unit_test(ripple_stats_of_a_known_sequence),
        cmocka_unit_test(pulsation_into_a_line_compliance),
        cmocka_unit_test(periodic_sampling_is_exact_on_the_grid_and_wraps),
        cmocka_unit_test(lossless_booster_has_no_ripple_and_no_harmonics),
        cmocka_unit_test(lossy_booster_ripple_is_dominated_by_the_commutation_order),
        cmocka_unit_test(ripple_converges_at_first_order_in_the_step),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
