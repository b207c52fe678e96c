/* camboost: robustness over random designs and conditions.
 *
 * Promise of the product: no NaN or infinity ever reaches an output, every
 * point gets a status, the power balance closes at every ok point and the
 * efficiency of an ok point lies in [0, 1]. Checked over a deterministic
 * pseudo-random sample (fixed seed, so a failure is reproducible) of valid
 * designs -- 1 to 9 pistons, 2 to 8 lobes, both ramp laws, strokes, base
 * radii, dead volumes, land overlaps, notches, masses -- and of conditions
 * in all four forms, both directions, 0-110 degC, p3 0-40 bar. The balance
 * tolerance is the product requirement (0.5 %); the model closes it far
 * tighter (the solver tests check 1e-6 on the reference design). */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include <cmocka.h>

#include "camboost/camboost.h"

static uint64_t rng = 0x9e3779b97f4a7c15ull;

static double uniform(double a, double b)
{
    /* xorshift64*: deterministic across platforms */
    rng ^= rng >> 12;
    rng ^= rng << 25;
    rng ^= rng >> 27;
    const uint64_t x = rng * 0x2545f4914f6cdd1dull;
    return a + (b - a) * (double)(x >> 11) / 9007199254740992.0;
}

static void test_random_designs_never_give_non_finite_results(void **state)
{
    (void)state;
    int designs = 0, points = 0, counts[5] = {0};
    for (int t = 0; t < 250 && designs < 120; t++) {
        cb_design d;
        cb_design_reference(&d);
        d.pistons = 1 + (int)uniform(0, 9);
        d.lobes = 2 + (int)uniform(0, 7);
        d.cam_law = uniform(0, 1) < 0.5 ? CB_CAM_TRAPEZOIDAL : CB_CAM_COSINE;
        d.stroke = uniform(4, 10) * 1e-3;
        d.base_radius = uniform(35, 60) * 1e-3;
        d.accel_fraction = uniform(0.15, 0.5);
        d.piston_mass = uniform(0, 0.3);
        d.guide_head_radius = d.base_radius - 4e-3;
        d.guide_foot_radius = d.guide_head_radius - 20e-3;
        d.head_length = d.base_radius + d.stroke - d.guide_head_radius + d.guide_head_length + 2e-3;
        d.foot_dead_volume = uniform(0.1, 2) * 1e-6;
        d.head_dead_volume = uniform(0.1, 2) * 1e-6;
        d.land_overlap = uniform(-2, 2) * M_PI / 180;
        d.notch_area = uniform(0, 2) * 1e-6;
        cb_error e;
        if (cb_design_validate(&d, &e) != CB_OK)
            continue; /* the sample keeps buildable machines only */
        cb_model *m;
        assert_int_equal(cb_model_create(&d, uniform(0.5, 3) * M_PI / 180, &m, &e), CB_OK);
        designs++;
        for (int k = 0; k < 8; k++) {
            cb_conditions c;
            cb_conditions_default(&c);
            c.reverse = uniform(0, 1) < 0.25;
            c.form = (cb_point_form)(int)uniform(0, 4);
            c.p3 = uniform(0, 40) * 1e5;
            c.temp = uniform(0, 110) + CB_ZERO_CELSIUS_K;
            c.p1 = c.p3 + uniform(1, 400) * 1e5;
            c.p2 = c.p3 + uniform(1, 900) * 1e5;
            c.q1 = uniform(0.5, 80) * 1e-3 / 60;
            c.q2 = uniform(0.2, 30) * 1e-3 / 60;
            cb_point p;
            assert_int_equal(cb_point_solve(m, &c, &p, NULL, &e), CB_OK);
            points++;
            assert_true(p.status >= CB_POINT_OK && p.status <= CB_POINT_NOT_CONVERGED);
            counts[p.status]++;
            const double v[] = {p.p1, p.p2, p.p3, p.q1, p.q2, p.q3, p.omega, p.speed_rpm,
                                p.pressure_ratio, p.flow_ratio, p.efficiency,
                                p.efficiency_ideal, p.efficiency_total, p.q1_ripple_pct, p.q2_ripple_pct,
                                p.min_p3, p.min_chamber_pressure, p.power_in, p.power_out,
                                p.balance_error, cb_losses_total(&p.losses),
                                p.bearing_radial_load, p.bearing_axial_load};
            for (size_t i = 0; i < sizeof v / sizeof *v; i++)
                if (!isfinite(v[i]))
                    fail_msg("non-finite output %zu at design %d point %d (status %s)", i,
                             designs, k, cb_point_status_name(p.status));
            if (p.status != CB_POINT_OK)
                continue;
            assert_true(fabs(p.balance_error) < 5e-3);
            /* eq. 14 is bounded by its lossless value (above 1 for a reducer,
             * whose P3 supply it does not count); the total efficiency by 1 */
            if (!(p.efficiency >= 0.0 && p.efficiency <= p.efficiency_ideal * (1.0 + 1e-9) &&
                  p.efficiency_total >= 0.0 && p.efficiency_total <= 1.0))
                fail_msg("efficiency %g (ideal %g, total %g) at an ok point: np %d nl %d form %d rev %d p1 %g p2 %g p3 %g q1 %g q2 %g bar/Lpm, power in %g out %g", p.efficiency, p.efficiency_ideal, p.efficiency_total, d.pistons, d.lobes, (int)c.form, c.reverse, p.p1 / 1e5, p.p2 / 1e5, p.p3 / 1e5, p.q1 * 6e4, p.q2 * 6e4, p.power_in, p.power_out);
            for (int i = 0; i < CB_LOSS_COUNT; i++)
                assert_true(cb_loss_value(&p.losses, i) >= 0.0);
        }
        cb_model_free(m);
    }
    print_message("  %d designs, %d points: ok %d, counterproductive %d, inoperable %d, "
                  "cavitating %d, not converged %d\n",
                  designs, points, counts[0], counts[1], counts[2], counts[3], counts[4]);
    assert_true(designs >= 60);
    assert_true(counts[CB_POINT_OK] > points / 2);
}

/* A random buildable design (the sample of the test above, with the
 * ratio D_M/D_P >= 1 every booster needs); 0 if it fails validation. */
static int random_design(cb_design *d)
{
    cb_design_reference(d);
    d->pistons = 1 + (int)uniform(0, 9);
    d->lobes = 2 + (int)uniform(0, 7);
    d->cam_law = uniform(0, 1) < 0.5 ? CB_CAM_TRAPEZOIDAL : CB_CAM_COSINE;
    d->stroke = uniform(4, 10) * 1e-3;
    d->base_radius = uniform(35, 60) * 1e-3;
    d->accel_fraction = uniform(0.15, 0.5);
    d->piston_mass = uniform(0, 0.3);
    d->guide_head_radius = d->base_radius - 4e-3;
    d->guide_foot_radius = d->guide_head_radius - 20e-3;
    d->head_length = d->base_radius + d->stroke - d->guide_head_radius + d->guide_head_length + 2e-3;
    d->foot_dead_volume = uniform(0.1, 2) * 1e-6;
    d->head_dead_volume = uniform(0.1, 2) * 1e-6;
    d->land_overlap = uniform(-2, 2) * M_PI / 180;
    d->notch_area = uniform(0, 2) * 1e-6;
    d->foot_diameter = d->head_diameter * uniform(0.35, 0.7); /* r = 1.04 .. 7.2 */
    d->rb_scale = uniform(0.2, 3);
    d->pb_scale = uniform(0.2, 3);
    d->port[0].channel_diameter = uniform(1, 6) * 1e-3; /* down to feeds that cavitate */
    cb_error e;
    return cb_design_validate(d, &e) == CB_OK;
}

/* Properties of every solved point (ok, counterproductive, cavitating:
 * the statuses at which they are reported) over random designs and
 * conditions (fixed seed), each a consequence of losses that are >= 0:
 *  - the efficiency is at most the lossless efficiency at the same p1, p3
 *    (efficiency_ideal) and at most 1;
 *  - the delivered pressure is at most the lossless machine's at the same
 *    known pressure and flow, and a needed feed pressure at least the
 *    lossless one (booster: p2 <= lossless p2 at the same p1, Q1), the
 *    lossless point solved by the same solver with every loss off;
 *  - the delivered flow is at most the geometric delivery (booster:
 *    Q2 <= D_P n; reducer: Q1 <= D_M n): leakage and compressibility take
 *    from it, except the land leak P2 <-> P1 where it flows into the
 *    delivering port (a reducer's P1 fed from P2, a counterproductive
 *    booster's P2 from P1), which is added to the bound;
 *  - the power balance closes within the tolerance its documentation
 *    states for it (docs/model.md §9.6: only the root tolerance and the
 *    discrete piston-inertia residual): 1e-3 of the input power, which
 *    the inertia residual of the heaviest sampled pistons stays far under.
 * Tolerances of the comparisons: 1e-6 relative (the root tolerance,
 * 1e-7 of the pressure plus 10 Pa, carried through the losses). */
static void test_random_points_never_beat_the_lossless_machine(void **state)
{
    (void)state;
    int designs = 0, points = 0, checked = 0, feed_cavitating = 0;
    double worst_balance = 0.0, worst_open = 0.0;
    for (int t = 0; t < 200 && designs < 60; t++) {
        cb_design d;
        if (!random_design(&d))
            continue;
        cb_model *m;
        cb_error e;
        const double step = uniform(1, 3) * M_PI / 180;
        assert_int_equal(cb_model_create(&d, step, &m, &e), CB_OK);
        cb_design_summary sum; /* D_M, D_P on the model's own angle grid */
        assert_int_equal(cb_design_summarize(&d, step, &sum, &e), CB_OK);
        designs++;
        for (int k = 0; k < 8; k++) {
            cb_conditions c;
            cb_conditions_default(&c);
            c.reverse = uniform(0, 1) < 0.25;
            c.form = (cb_point_form)(int)uniform(0, 4);
            c.p3 = uniform(0, 40) * 1e5;
            c.temp = uniform(10, 100) + CB_ZERO_CELSIUS_K;
            c.p1 = c.p3 + uniform(20, 400) * 1e5;
            c.p2 = c.p3 + uniform(20, 900) * 1e5;
            c.q1 = uniform(0.5, 80) * 1e-3 / 60;
            c.q2 = uniform(0.2, 30) * 1e-3 / 60;
            cb_point p, ideal;
            assert_int_equal(cb_point_solve(m, &c, &p, NULL, &e), CB_OK);
            points++;
            if (p.status != CB_POINT_OK && p.status != CB_POINT_COUNTERPRODUCTIVE &&
                p.status != CB_POINT_CAVITATING)
                continue;
            checked++;
            char where[300];
            snprintf(where, sizeof where,
                     "design %d (np %d nl %d r %.3f) point %d: %s form %d %s, p1 %.3f p2 %.3f p3 %.3f bar, "
                     "Q1 %.4f Q2 %.4f L/min, %.1f rpm",
                     designs, d.pistons, d.lobes, sum.motor_displacement / sum.pump_displacement, k,
                     cb_point_status_name(p.status), (int)c.form, c.reverse ? "reducer" : "booster",
                     p.p1 / 1e5, p.p2 / 1e5, p.p3 / 1e5, p.q1 * 6e4, p.q2 * 6e4, p.speed_rpm);
            /* eq. 14 below its lossless value (a reducer's exceeds 1: it
             * leaves out what P3 supplies), the power efficiency over every
             * port below 1 */
            if (!(p.efficiency <= p.efficiency_ideal * (1 + 1e-6) && p.efficiency_total <= 1.0 + 1e-6))
                fail_msg("efficiency %.9g above the lossless %.9g, or efficiency_total %.9g above 1: %s",
                         p.efficiency, p.efficiency_ideal, p.efficiency_total, where);
            cb_conditions c0 = c;
            c0.losses = 0;
            c0.guess = 0.0;
            assert_int_equal(cb_point_solve(m, &c0, &ideal, NULL, &e), CB_OK);
            assert_int_equal(ideal.status == CB_POINT_OK || ideal.status == CB_POINT_COUNTERPRODUCTIVE ||
                             ideal.status == CB_POINT_CAVITATING, 1);
            const int p1_known = c.form == CB_FORM_P1_Q1 || c.form == CB_FORM_Q2_P1;
            /* the unknown pressure: p2 when p1 is known, else p1; delivered
             * when it is the booster's p2 or the reducer's p1 */
            const double x = p1_known ? p.p2 : p.p1, x0 = p1_known ? ideal.p2 : ideal.p1;
            const int delivered = p1_known != (c.reverse != 0);
            if (delivered ? !(x <= x0 * (1 + 1e-6) + 10.0) : !(x >= x0 * (1 - 1e-6) - 10.0))
                fail_msg("%s pressure %.6f bar beyond the lossless machine's %.6f bar: %s",
                         delivered ? "delivered" : "feed", x / 1e5, x0 / 1e5, where);
            const double n = p.speed_rpm / 60.0;
            const double q_del = c.reverse ? p.q1 : p.q2;
            /* the one path into the delivering port from a higher
             * pressure: the P2 <-> P1 land leak (signed P2 -> P1), feeding
             * a reducer's P1, or a counterproductive booster's P2 */
            const double bypass = c.reverse ? fmax(0.0, p.q_leak_21) : fmax(0.0, -p.q_leak_21);
            const double q_geo = (c.reverse ? sum.motor_displacement : sum.pump_displacement) * n;
            if (!(q_del <= q_geo * (1 + 1e-6) + bypass))
                fail_msg("delivered flow %.6f L/min above the geometric %.6f L/min (+ %.6f leak into it): %s",
                         q_del * 6e4, q_geo * 6e4, bypass * 6e4, where);
            if (p.status == CB_POINT_CAVITATING) {
                /* the balance is not reported at a cavitating point (field
                 * table "point"): its state has a filling chamber below the
                 * cavitation pressure, whose losses do not account for the
                 * input (-335 % with a 1 mm P1 channel at 200 bar, 20 L/min) */
                feed_cavitating++;
                worst_open = fmax(worst_open, fabs(p.balance_error));
                continue;
            }
            worst_balance = fmax(worst_balance, fabs(p.balance_error));
            if (!(fabs(p.balance_error) <= 1e-3))
                fail_msg("power balance off by %.4g %% of the input: %s", 100 * p.balance_error, where);
        }
        cb_model_free(m);
    }
    print_message("  %d designs, %d points, %d solved and checked; worst power balance %.3g of the input\n"
                  "  %d cavitating points, balance not reported (their state's worst %.3g)\n",
                  designs, points, checked, worst_balance, feed_cavitating, worst_open);
    assert_true(designs >= 40);
    assert_true(checked > points / 3);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_random_designs_never_give_non_finite_results),
        cmocka_unit_test(test_random_points_never_beat_the_lossless_machine),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
