/* camboost: tests of the transients of the chamber-resolved model
 * (src/simulate_time.c; docs/model.md §13.12), integrated in time with the
 * block angle a state, so that the rotor can stand still.
 *
 * Each test names the physical fact it checks:
 *  - a rotor at rest whose torque stays below its breakaway (the boundary
 *    friction of the contacts and the bearing's zero-speed moment) does not
 *    move: the feed fills the P1 line, whose oil balance is the source's
 *    volume = the line's compression by the bulk-modulus law + what flows
 *    into the machine (chamber compression and leakage, nothing pumped: p2
 *    stays at or below p3); without friction and bearing the same feed
 *    turns it at once;
 *  - a start-up from rest under a Q1 step breaks away, runs up and ends at
 *    the speed and p2 of the periodic state of the same point; the energy
 *    over the run balances (sources = load + losses + kinetic and stored
 *    energy) within 1 %;
 *  - a small load step is the first-order lag C / G of the P2 node.
 * Tolerances are stated where they are used. The file runs in a few
 * seconds (a start-up of 1.2 s takes about 1 s). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "camboost/camboost.h"
#include "camboost/fluid.h"
#include "camboost/simulate.h"
#include "camboost/units.h"

static cb_model *ref_model;

static int setup(void **state)
{
    (void)state;
    cb_design d;
    cb_design_reference(&d);
    cb_error err;
    return cb_model_create(&d, 1.0 * CB_DEG, &ref_model, &err) == CB_OK ? 0 : -1;
}

static int teardown(void **state)
{
    (void)state;
    cb_model_free(ref_model);
    return 0;
}

static void assert_near(double got, double want, double tol, const char *what)
{
    if (!(fabs(got - want) <= tol)) {
        print_error("%s: got %.9g, want %.9g (tolerance %.3g)\n", what, got, want, tol);
        fail();
    }
}

static void transient(const cb_transient_settings *ts, cb_transient_result *r)
{
    cb_error err;
    if (cb_transient_run(ref_model, ts, r, &err) != CB_OK) {
        print_error("transient: %s\n", err.message);
        fail();
    }
}

/* oil volume taken up by a rigid line of volume v from p0 to p1 with the
 * tangent modulus K0 + m p: v ln((K0 + m p1)/(K0 + m p0)) / m */
static double line_compression(double v, double p0, double p1)
{
    cb_design d;
    cb_design_reference(&d);
    cb_fluid fl;
    cb_error err;
    assert_int_equal(cb_fluid_from_design(&fl, &d, &err), CB_OK);
    const double k0 = fl.p.bulk_modulus0_pa, m = fl.p.bulk_modulus_slope;
    return v * log((k0 + m * p1) / (k0 + m * p0)) / m;
}

static void test_rotor_below_breakaway_stays_at_rest_and_the_feed_fills_the_p1_line(void **state)
{
    (void)state;
    /* 0.02 L/min (below what leakage takes: the point has no periodic
     * state) for 1 s: p1 rises by about 8 bar, short of the breakaway at
     * this angle */
    cb_transient_settings ts;
    cb_transient_settings_default(&ts);
    ts.kind = CB_TRANSIENT_STARTUP;
    ts.sim.q1 = 0.02 * CB_LPM;
    ts.sim.p2 = 400.0 * CB_BAR;
    ts.duration = 1.0;
    ts.samples = 50;
    cb_transient_result r;
    transient(&ts, &r);
    assert_true(isnan(r.breakaway_time));
    assert_true(r.angle_end == 0.0);
    for (int k = 0; k < r.n; k++)
        assert_true(r.speed[k] == 0.0);
    const double p1e = r.p1[r.n - 1];
    assert_true(p1e > ts.sim.p3 + 5.0 * CB_BAR);
    /* the source's oil: the line's compression plus what enters the
     * machine; 1e-3 of the feed: the integration tolerance */
    const double vq = ts.sim.q1 * ts.duration;
    assert_near(r.v_source1, vq, 1e-9 * vq, "source volume");
    const double v1 = line_compression(ts.sim.line_volume[0], ts.sim.p3, p1e);
    assert_near(r.v_source1, v1 + r.v_port1, 1e-3 * vq, "P1 line balance");
    /* the machine takes the rest (its chambers' compression and the
     * leakage) and pumps nothing: p2 stays at or below p3, drained by the
     * load orifice and fed by the valve-face lands only */
    assert_true(r.v_port1 > 0.0 && r.v_port1 < vq);
    for (int k = 0; k < r.n; k++)
        assert_true(r.p2[k] <= ts.sim.p3 + 1.0);
    cb_transient_free(&r);

    /* the same feed without contact friction and bearing: nothing holds
     * the rotor, it turns as soon as the torque is positive (over the
     * first 5 ms: at 33 ms it comes to rest under a backward torque,
     * which ends the run) */
    ts.sim.losses = CB_LOSS_ALL & ~(unsigned)(CB_LOSS_FRICTION | CB_LOSS_BEARING);
    ts.duration = 0.005;
    transient(&ts, &r);
    assert_true(r.breakaway_time < 1e-3);
    assert_true(r.angle_end > 0.0);
    cb_transient_free(&r);
}

static void test_startup_from_rest_reaches_the_periodic_state(void **state)
{
    (void)state;
    /* the Q1 source switched on with every pressure at p3 and the rotor at
     * rest: p1 rises until the torque breaks it away, the lines fill, the
     * rotor runs up and p2 settles where the periodic state of the same
     * point has it */
    cb_transient_settings ts;
    cb_transient_settings_default(&ts);
    ts.kind = CB_TRANSIENT_STARTUP;
    ts.sim.q1 = 40.0 * CB_LPM;
    ts.sim.p2 = 400.0 * CB_BAR;
    ts.duration = 1.2;
    ts.samples = 300;
    cb_transient_result r;
    transient(&ts, &r);
    assert_true(r.speed0 == 0.0);
    assert_near(r.p2_0, ts.sim.p3, 1.0, "p2 at rest");
    /* it breaks away as p1 rises from p3, within the first millisecond */
    assert_true(r.breakaway_time > 0.0 && r.breakaway_time < 1e-3);
    assert_true(r.breakaway_p1 > ts.sim.p3 && r.breakaway_p1 < ts.sim.p3 + 20.0 * CB_BAR);
    /* the end: the periodic state's speed within 2 % (the end speed is the
     * last revolution's mean; the state rings at the rotor-line mode) and
     * p2 within 1 % */
    cb_simulate_result pr;
    cb_error err;
    assert_int_equal(cb_simulate_run(ref_model, &ts.sim, &pr, &err), CB_OK);
    assert_near(r.speed_running, pr.omega, 1e-9 * pr.omega, "running speed");
    assert_near(r.speed_end, pr.omega, 0.02 * pr.omega, "speed settled");
    assert_near(r.p2_end, pr.p2, 0.01 * pr.p2, "p2 settled");
    cb_simulate_free(&pr);
    /* 90 % of the speed within the run, and the peaks above the end */
    assert_true(r.time_to_90pct_speed > r.breakaway_time && r.time_to_90pct_speed < ts.duration);
    assert_true(r.p1_peak >= r.p1[r.n - 1] && r.p2_peak >= r.p2_end);
    /* energy over the run: p1 Q1 + p3 Q3 = p2 Q_load + throttling +
     * leakage + friction + bearing + the stored (compression) energy + the
     * kinetic energy J w^2 / 2 of the running rotor, each from its own
     * expression; 1 % (the part lost is the pistons' lift-off near p3 in
     * the first milliseconds, where a piston transmits nothing) */
    assert_true(fabs(r.energy_balance_error_pct) < 1.0);
    assert_true(r.energy.kinetic > 0.0);
    /* the time is the samples' own: rising, to the duration */
    for (int k = 1; k < r.n; k++)
        assert_true(r.time[k] > r.time[k - 1]);
    assert_near(r.time[r.n - 1], ts.duration, 1e-12, "duration");
    cb_transient_free(&r);
}

static void test_load_step_is_a_first_order_lag_of_the_p2_line(void **state)
{
    (void)state;
    /* a 2 % smaller load orifice at 40 L/min (a stable periodic state): the
     * machine is a flow source into the P2 line (and the P1 line seen
     * through the ratio) drained by the load orifice, so p2 moves to its
     * new level as a first-order lag of time constant C / G (analytic,
     * linearised at the new state) */
    cb_transient_settings ts;
    cb_transient_settings_default(&ts);
    ts.kind = CB_TRANSIENT_LOAD_STEP;
    ts.sim.q1 = 40.0 * CB_LPM;
    ts.sim.p2 = 400.0 * CB_BAR;
    ts.sim.losses = 0;
    ts.load_factor = 0.98;
    ts.duration = 1.0;
    ts.samples = 400;
    cb_transient_result r;
    transient(&ts, &r);
    assert_near(r.p2_0, ts.sim.p2, 1e-3 * ts.sim.p2, "p2 before the step");
    /* the orifice alone would take p2 to p2 / f^2 (+4.1 %); the machine's
     * delivery falls as p2 rises (the oil's compression, eq. 13): a bit less */
    assert_true(r.p2_end > ts.sim.p2 * 1.03 && r.p2_end < ts.sim.p2 / (0.98 * 0.98));
    assert_true(isfinite(r.p2_time_constant));
    assert_near(r.p2_time_constant, r.p2_tau_linear, 0.05 * r.p2_tau_linear, "p2 time constant");
    /* the speed follows Q1 / D_M: unchanged by the load */
    assert_near(r.speed_end, r.speed0, 5e-3 * r.speed0, "speed");
    /* lossless: the energy balances but for the integration */
    assert_true(fabs(r.energy_balance_error_pct) < 0.1);
    cb_transient_free(&r);
}

static void test_bad_transient_settings_are_refused_by_name(void **state)
{
    (void)state;
    cb_transient_settings ts;
    cb_transient_settings_default(&ts);
    cb_transient_result r;
    cb_error err;
    ts.start_speed = -1.0;
    assert_int_equal(cb_transient_run(ref_model, &ts, &r, &err), CB_ERR_RANGE);
    assert_string_equal(err.param, "transient.start_speed_rpm");
    cb_transient_settings_default(&ts);
    ts.duration = 0.0;
    assert_int_equal(cb_transient_run(ref_model, &ts, &r, &err), CB_ERR_RANGE);
    assert_string_equal(err.param, "transient.duration_s");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_rotor_below_breakaway_stays_at_rest_and_the_feed_fills_the_p1_line),
        cmocka_unit_test(test_startup_from_rest_reaches_the_periodic_state),
        cmocka_unit_test(test_load_step_is_a_first_order_lag_of_the_p2_line),
        cmocka_unit_test(test_bad_transient_settings_are_refused_by_name),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
