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

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_random_designs_never_give_non_finite_results),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
