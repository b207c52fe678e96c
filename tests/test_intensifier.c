/* camboost: tests of the double-acting oscillating intensifier model
 * (src/intensifier.c; paper §4.3 fig. 17, docs/model.md §10).
 *
 * Each test is named for the physical fact it checks. The model is closed
 * form, so most checks compare against the same physics written out by hand
 * here (areas, drive-flow conservation, eq. 13), to a few ulps: every
 * quantity is a handful of multiplications and divisions, each rounding by
 * at most half an ulp, hence the 1e-14 relative tolerances (~50 ulps, loose
 * for ~10 operations). Checks on sampled flows carry a bound from the
 * sample spacing, derived beside them. */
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
#include "camboost/compress.h"
#include "camboost/intensifier.h"
#include "camboost/ripple.h"

#define REL 1e-14

static void assert_near(double got, double want, double tol, const char *what)
{
    if (!(fabs(got - want) <= tol))
        fail_msg("%s: got %.17g, want %.17g (tolerance %g, off by %g)", what,
                 got, want, tol, fabs(got - want));
}

static void assert_rel(double got, double want, double rel, const char *what)
{
    assert_near(got, want, rel * fabs(want), what);
}

/* The paper's ripple-study feed: 20 L/min at 200 bar, refill at p3 = 20 bar,
 * ratio 3.2627 (the reference booster's D_M/D_P), outlet at the
 * frictionless p3 + i (p1 - p3), beta 1.77 GPa (the reference oil's secant
 * modulus over that step). */
static void paper_case(cb_intensifier *x, cb_intensifier_op *op)
{
    cb_intensifier_default(x, 3.2627);
    op->q_supply = 20.0 * CB_LPM;
    op->p_fill = 20.0 * CB_BAR;
    op->p_out = cb_intensifier_ideal_outlet(x->ratio, 200.0 * CB_BAR, op->p_fill);
    op->bulk_modulus = 1.77e9;
}

static void eval_ok(const cb_intensifier *x, const cb_intensifier_op *op,
                    cb_intensifier_cycle *c)
{
    cb_error err;
    cb_status st = cb_intensifier_eval(x, op, c, &err);
    if (st != CB_OK)
        fail_msg("cb_intensifier_eval: %s", err.message);
}

/* Force balance on the rod with the return and the refilling plunger at
 * p_fill: p_out = p_fill + i (p_in - p_fill); with i = r and p_fill = p3 it
 * is the booster's ideal law (607 bar for the paper's 200 bar feed). */
static void frictionless_outlet_is_the_booster_ideal_law(void **state)
{
    (void)state;
    const double r = 34.9 / 10.7;
    const double p = cb_intensifier_ideal_outlet(r, 200.0 * CB_BAR, 20.0 * CB_BAR);
    assert_rel(p, 20.0 * CB_BAR + r * 180.0 * CB_BAR, REL, "p_out");
    assert_near(p / CB_BAR, 607.1, 0.1, "paper's ideal p2 (docs/model.md §2)");
}

/* Drive flow is conserved: one stroke takes A_L s of drive oil, so the
 * cycle frequency is Q_P / (2 A_L s), whatever the reversal time. */
static void cycle_frequency_is_supply_over_twice_the_drive_volume(void **state)
{
    (void)state;
    cb_intensifier x;
    cb_intensifier_op op;
    paper_case(&x, &op);
    const double trev[] = {0.0, 5.0 * CB_MS, 20.0 * CB_MS};
    for (size_t k = 0; k < 3; k++) {
        x.reversal_time = trev[k];
        cb_intensifier_cycle c;
        eval_ok(&x, &op, &c);
        const double ah = M_PI * x.plunger_diameter * x.plunger_diameter / 4.0;
        const double al = x.ratio * ah;
        assert_rel(c.frequency, op.q_supply / (2.0 * al * x.stroke), REL, "f = Q_P/(2 A_L s)");
        /* mean rod speed over a stroke is Q_P / A_L; without reversal the
         * rod moves at exactly that */
        assert_rel(c.speed * (c.half_period - c.t_reverse) / c.half_period, op.q_supply / al, REL,
                   "mean rod speed Q_P/A_L");
    }
    /* the defaults cycle at a few Hz at the paper's 20 L/min */
    cb_intensifier_cycle c;
    x.reversal_time = 5.0 * CB_MS;
    eval_ok(&x, &op, &c);
    assert_true(c.frequency > 2.0 && c.frequency < 6.0);
}

/* Mean delivered flow = Q_P / i minus the eq.-13 compressibility loss of one
 * full HP chamber (V_0 + A_H s) per stroke, 2 f V (p_out - p_fill) / beta,
 * written out by hand; and the precompression stroke x_c is that volume
 * over A_H (dp/dt = beta A_H v / V integrated at constant V). */
static void mean_flow_is_ideal_minus_compression_loss(void **state)
{
    (void)state;
    cb_intensifier x;
    cb_intensifier_op op;
    paper_case(&x, &op);
    cb_intensifier_cycle c;
    eval_ok(&x, &op, &c);
    const double ah = M_PI * x.plunger_diameter * x.plunger_diameter / 4.0;
    const double al = x.ratio * ah;
    const double f = op.q_supply / (2.0 * al * x.stroke);
    const double v = x.dead_volume + ah * x.stroke;
    const double dp = op.p_out - op.p_fill;
    const double loss = 2.0 * f * v * dp / op.bulk_modulus;
    const double want = op.q_supply / x.ratio - loss;
    assert_rel(c.q_ideal, op.q_supply / x.ratio, REL, "Q_P / i");
    assert_rel(c.q_compress_loss, loss, REL, "compression loss");
    assert_rel(c.q_mean, want, 1e-13, "mean delivered flow"); /* a difference: 1e-13 */
    assert_rel(c.x_compress * ah, cb_compress_volume(v, dp, op.bulk_modulus), REL, "A_H x_c = eq. 13");
    /* dp/dt = beta A_H v / V reaches dp after t_c */
    assert_rel(op.bulk_modulus * ah * c.speed / v * c.t_compress, dp, REL, "dp/dt integrated over t_c");
    /* sizes: ~4 % of the stroke, ~0.24 L/min at the paper's point */
    assert_true(c.x_compress > 0.02 * x.stroke && c.x_compress < 0.06 * x.stroke);
    assert_near(loss / CB_LPM, 0.24, 0.02, "compression loss, L/min");

    /* the time average of Q_out(t) is the same mean: sample one period at
     * n points; each of the two edges misplaces at most one sample of
     * q_peak, so the sampled mean is within 2 q_peak / n */
    const size_t n = 200000;
    double sum = 0.0;
    for (size_t i = 0; i < n; i++)
        sum += cb_intensifier_flow(&c, (i + 0.5) * c.half_period / n);
    assert_near(sum / n, c.q_mean, 2.0 * c.q_peak / n, "time-averaged Q_out");

    /* incompressible limit: no dead volume and a very stiff oil leave only
     * the plunger volume's own compression */
    x.dead_volume = 0.0;
    op.bulk_modulus = 10e9;
    eval_ok(&x, &op, &c);
    assert_rel(c.q_mean, op.q_supply / x.ratio * (1.0 - dp / op.bulk_modulus), 1e-13,
               "Q_P/i (1 - dp/beta) without dead volume");
}

/* Nothing is delivered while the chamber precompresses and while the rod
 * reverses; A_H v while it delivers; both strokes alike (period T/2). */
static void delivery_is_zero_in_precompression_and_dead_time(void **state)
{
    (void)state;
    cb_intensifier x;
    cb_intensifier_op op;
    paper_case(&x, &op);
    cb_intensifier_cycle c;
    eval_ok(&x, &op, &c);
    assert_rel(c.q_peak, c.area_plunger * c.speed, REL, "q_peak = A_H v");
    const double t_end = c.t_compress + c.t_deliver;
    for (int cycle = -2; cycle < 4; cycle++) {
        const double t0 = cycle * c.half_period;
        for (int i = 0; i < 100; i++) {
            const double u = (i + 0.5) / 100.0;
            assert_true(cb_intensifier_flow(&c, t0 + u * c.t_compress) == 0.0);
            assert_true(cb_intensifier_flow(&c, t0 + t_end + u * c.t_reverse) == 0.0);
            assert_true(cb_intensifier_flow(&c, t0 + c.t_compress + u * c.t_deliver) == c.q_peak);
        }
    }
    /* the reversal is the documented few ms, the precompression a few ms */
    assert_true(c.t_reverse == 5.0 * CB_MS);
    assert_true(c.t_compress > 1.0 * CB_MS && c.t_compress < 10.0 * CB_MS);
}

/* The flow falls to zero twice a cycle: its minimum is 0, a dip of -100 %
 * of the mean (docs/model.md §10, "ripple down to -100 %"). On the symmetric
 * +-% metric 100 (max - min) / (2 mean) that is 50 (T/2) / t_d, just over
 * 50 % (max = q_peak = mean (T/2) / t_d), not 100 %: the -100 % is the dip. */
static void flow_drops_to_zero_so_the_dip_is_minus_100_pct(void **state)
{
    (void)state;
    cb_intensifier x;
    cb_intensifier_op op;
    paper_case(&x, &op);
    cb_intensifier_cycle c;
    eval_ok(&x, &op, &c);
    assert_true(c.dip_pct == -100.0);
    assert_rel(c.peak_to_peak, c.q_peak, 0.0, "peak to peak = q_peak - 0");
    assert_rel(c.ripple_pct, 50.0 * c.half_period / c.t_deliver, REL, "+-% ripple");
    assert_true(c.ripple_pct > 50.0 && c.ripple_pct < 60.0);
    /* the same from samples over three cycles (min exactly 0, max exactly
     * q_peak; the mean within 2 q_peak / n per half period as above) */
    const size_t n = 60000;
    double *q = malloc(n * sizeof *q);
    assert_non_null(q);
    const double span = 6.0 * c.half_period;
    for (size_t i = 0; i < n; i++)
        q[i] = cb_intensifier_flow(&c, (i + 0.5) * span / n);
    cb_ripple_stats s;
    cb_ripple_stats_eval(q, n, &s);
    free(q);
    assert_true(s.min == 0.0);
    assert_true(s.max == c.q_peak);
    assert_near(s.dip_pct, -100.0, 0.0, "sampled dip");
    const double mean_tol = 2.0 * c.q_peak / (n / 6.0);
    assert_near(s.mean, c.q_mean, mean_tol, "sampled mean");
    assert_near(s.ripple_pct, c.ripple_pct, c.ripple_pct * mean_tol / (c.q_mean - mean_tol) * 1.01,
                "sampled +-% ripple");
}

/* The pulse train's harmonics (height q_peak, width t_d, period T/2) have
 * the closed form 2 q_peak |sin(pi m t_d / (T/2))| / (pi m); the DFT of n
 * samples of one period agrees within 4 q_peak / n (two edge samples of
 * q_peak each, 2/n per sample in the amplitude, plus a sinc factor
 * pi m / n / sin(pi m / n) - 1 < 1e-8 here). */
static void pulse_train_harmonics_match_the_dft(void **state)
{
    (void)state;
    cb_intensifier x;
    cb_intensifier_op op;
    paper_case(&x, &op);
    cb_intensifier_cycle c;
    eval_ok(&x, &op, &c);
    const size_t n = 100000;
    double *q = malloc(n * sizeof *q);
    assert_non_null(q);
    for (size_t i = 0; i < n; i++)
        q[i] = cb_intensifier_flow(&c, (double)i * c.half_period / n);
    double amp[9], mean;
    cb_error err;
    assert_int_equal(cb_harmonics(q, n, 8, amp, &mean, &err), CB_OK);
    free(q);
    assert_near(mean, c.q_mean, 2.0 * c.q_peak / n, "DC");
    for (int m = 1; m <= 8; m++) {
        char what[40];
        snprintf(what, sizeof what, "harmonic %d", m);
        assert_near(amp[m], cb_intensifier_harmonic(&c, m), 4.0 * c.q_peak / n + 1e-8 * amp[m], what);
    }
    assert_true(cb_intensifier_harmonic(&c, 0) == 0.0);
}

/* Impossible machines are refused with a message naming the quantity:
 * a reversal not shorter than the stroke, a precompression longer than the
 * stroke, parameters out of their ranges. */
static void impossible_machines_are_rejected_naming_the_quantity(void **state)
{
    (void)state;
    cb_intensifier x;
    cb_intensifier_op op;
    cb_intensifier_cycle c;
    cb_error err;

    paper_case(&x, &op);
    x.reversal_time = 0.2; /* the stroke takes 149 ms */
    assert_int_equal(cb_intensifier_eval(&x, &op, &c, &err), CB_ERR_RANGE);
    assert_non_null(strstr(err.message, "reversal time 200 ms"));

    paper_case(&x, &op);
    x.dead_volume = 500.0 * CB_CC; /* 500 cc at 587 bar / 1.77 GPa: 17 cc > 15 cc swept */
    assert_int_equal(cb_intensifier_eval(&x, &op, &c, &err), CB_ERR_RANGE);
    assert_non_null(strstr(err.message, "precompression"));

    paper_case(&x, &op);
    x.ratio = 0.9;
    assert_int_equal(cb_intensifier_eval(&x, &op, &c, &err), CB_ERR_RANGE);
    assert_non_null(strstr(err.message, "ratio 0.9"));

    paper_case(&x, &op);
    op.p_out = op.p_fill;
    assert_int_equal(cb_intensifier_eval(&x, &op, &c, &err), CB_ERR_RANGE);
    assert_non_null(strstr(err.message, "outlet pressure"));

    paper_case(&x, &op);
    op.q_supply = NAN;
    assert_int_equal(cb_intensifier_eval(&x, &op, &c, &err), CB_ERR_RANGE);
    assert_non_null(strstr(err.message, "supply flow"));

    paper_case(&x, &op);
    x.stroke = 1.0 * CB_MM;
    assert_int_equal(cb_intensifier_eval(&x, &op, &c, &err), CB_ERR_RANGE);
    assert_non_null(strstr(err.message, "stroke 1 mm"));
}

int main(void)
{
    cb_library_init();
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(frictionless_outlet_is_the_booster_ideal_law),
        cmocka_unit_test(cycle_frequency_is_supply_over_twice_the_drive_volume),
        cmocka_unit_test(mean_flow_is_ideal_minus_compression_loss),
        cmocka_unit_test(delivery_is_zero_in_precompression_and_dead_time),
        cmocka_unit_test(flow_drops_to_zero_so_the_dip_is_minus_100_pct),
        cmocka_unit_test(pulse_train_harmonics_match_the_dft),
        cmocka_unit_test(impossible_machines_are_rejected_naming_the_quantity),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
