/* camboost: tests of the ripple study on the library API (cb_ripple_run,
 * cb_ripple_write; paper §4.3 fig. 17).
 *
 * The reference design at the paper's point (200 bar, 20 L/min, p3 20 bar,
 * 50 degC). Expected values are computed here from the inputs, not read
 * back from the study: the booster's point from its own solve, the
 * intensifier's mean flow from its geometry and the oil law, the time
 * series' mean by integration of the samples. */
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
#include <unistd.h>

#include "camboost/camboost.h"
#include "camboost/output.h"
#include "camboost/simulate.h"
#include "camboost/units.h"

static void assert_near(double got, double want, double tol, const char *what)
{
    if (!(fabs(got - want) <= tol))
        fail_msg("%s: got %.17g, want %.17g (tolerance %g, off by %g)", what, got, want, tol,
                 fabs(got - want));
}

typedef struct fixture {
    cb_design d;
    cb_model *m;
    cb_ripple_settings s;
} fixture;

static int setup(void **state)
{
    fixture *f = calloc(1, sizeof *f);
    cb_design_reference(&f->d);
    cb_error err;
    if (cb_model_create(&f->d, 1.0 * CB_DEG, &f->m, &err) != CB_OK)
        fail_msg("model: %s", err.message);
    cb_ripple_settings_default(&f->s, &f->d);
    *state = f;
    return 0;
}

static int teardown(void **state)
{
    fixture *f = *state;
    cb_model_free(f->m);
    free(f);
    return 0;
}

static void run_ok(const fixture *f, const cb_ripple_settings *s, cb_ripple_result *r)
{
    cb_error err;
    if (cb_ripple_run(f->m, s, r, &err) != CB_OK)
        fail_msg("cb_ripple_run: %s", err.message);
}

/* The booster's delivered flow over the revolution obeys the machine's
 * volume bounds: below the pump's swept flow D_P n at the speed the study
 * reports (leakage and compression only take away from it), and below the
 * lossless transformer's Q1 D_P / D_M (leakage also slows the block for the
 * same feed); the ripple swings about the mean, and the rotation frequency
 * is the speed's. */
static void booster_flow_is_within_the_displacement_bounds(void **state)
{
    fixture *f = *state;
    cb_error err;
    cb_ripple_result r;
    run_ok(f, &f->s, &r);
    cb_design_summary sum;
    assert_int_equal(cb_design_summarize(&f->d, 1.0 * CB_DEG, &sum, &err), CB_OK);
    const double n = r.point.speed_rpm / 60.0; /* rev/s */
    assert_true(r.booster.mean > 0.0);
    if (!(r.booster.mean < sum.pump_displacement * n))
        fail_msg("mean Q2 %.6g L/min not below D_P n = %.6g L/min", r.booster.mean / CB_LPM,
                 sum.pump_displacement * n / CB_LPM);
    const double lossless = f->s.point.q1 * sum.pump_displacement / sum.motor_displacement;
    if (!(r.booster.mean < lossless))
        fail_msg("mean Q2 %.6g L/min not below the lossless Q1 D_P / D_M = %.6g L/min",
                 r.booster.mean / CB_LPM, lossless / CB_LPM);
    /* the losses are those of a working machine: tens of per cent at most */
    assert_true(r.booster.mean > 0.5 * lossless);
    /* the paper's machine turns about 570 rpm here */
    assert_near(r.rotation_hz, n, 1e-12 * r.rotation_hz, "rotation frequency");
    assert_true(r.booster.min < r.booster.mean && r.booster.mean < r.booster.max);
    cb_ripple_free(&r);
}

/* The intensifier's mean flow from its inputs alone: supply Q_P = Q1 of the
 * point, i = D_M / D_P of the design, A_H from the plunger, f = Q_P /
 * (2 A_L s); every stroke loses the compression of one full chamber
 * V = V_0 + A_H s from p3 to p3 + i (p1 - p3): 2 f V dp / beta with the
 * oil's secant modulus. The study's time series (its strokes, reversals
 * and compression phases, sampled) must carry that volume once integrated
 * over whole strokes: volume conservation of the stroke model. */
static void intensifier_mean_is_ideal_flow_less_precompression(void **state)
{
    fixture *f = *state;
    cb_ripple_result r;
    run_ok(f, &f->s, &r);
    cb_error err;
    cb_fluid fl;
    assert_int_equal(cb_fluid_from_design(&fl, &f->d, &err), CB_OK);
    const double qp = f->s.point.q1, p1 = f->s.point.p1, p3 = f->s.point.p3;
    /* D_M / D_P = annulus / foot area (both swept over the same stroke) */
    const double dhd = f->d.head_diameter, dfd = f->d.foot_diameter;
    const double i = (dhd * dhd - dfd * dfd) / (dfd * dfd);
    const double dh = 22.0 * CB_MM, stroke = 40.0 * CB_MM, v0 = 3.0 * CB_CC; /* the defaults */
    const double ah = M_PI * dh * dh / 4.0, al = i * ah;
    const double freq = qp / (2.0 * al * stroke);
    const double pout = p3 + i * (p1 - p3);
    const double beta = cb_fluid_secant_bulk_modulus(&fl, f->s.point.temp, p3, pout);
    const double loss = 2.0 * freq * (v0 + ah * stroke) * (pout - p3) / beta;
    const double want = qp / i - loss;
    const cb_intensifier_cycle *c = &r.intensifier.cycle;
    /* a few per cent of the flow: the loss is real but small */
    assert_true(loss > 0.01 * want && loss < 0.1 * want);
    /* the series: trapezoid over the 3 default cycles (6 strokes); each of
     * the 12 flow edges is resolved to one sample step */
    double integral = 0.0;
    for (size_t k = 1; k < r.n_samples; k++)
        integral += 0.5 * (r.samples[k].q_intensifier + r.samples[k - 1].q_intensifier) *
                    (r.samples[k].time - r.samples[k - 1].time);
    const double span = r.samples[r.n_samples - 1].time;
    assert_near(integral / span, want, 12.0 * c->q_peak * r.dt / span, "series mean");
    cb_ripple_free(&r);
}

/* N_P pistons on N_L lobes commute N_P N_L times per revolution: the
 * booster's ripple sits at multiples of that order. */
static void dominant_harmonic_is_a_multiple_of_the_commutations(void **state)
{
    fixture *f = *state;
    cb_ripple_result r;
    run_ok(f, &f->s, &r);
    const int npnl = f->d.pistons * f->d.lobes;
    assert_int_equal(r.pistons_times_lobes, npnl);
    assert_true(r.dominant > 0);
    assert_int_equal(r.dominant % npnl, 0);
    assert_int_equal(r.orders, 4 * npnl); /* the default */
    const cb_harmonic *h = &r.harmonics[r.dominant - 1];
    assert_int_equal(h->order, r.dominant);
    assert_near(h->frequency, r.dominant * r.rotation_hz, 1e-12 * h->frequency, "f_k = k n");
    /* a peak-to-peak swing of 2A is at least the largest harmonic's */
    assert_true(2.0 * h->q_amplitude <= r.booster.peak_to_peak);
    cb_ripple_free(&r);
}

/* Lossless, the trapezoidal ramps of the reference deliver a constant flow:
 * no ripple, no dominant order, Q2 = Q1 / r. */
static void lossless_booster_has_no_ripple(void **state)
{
    fixture *f = *state;
    cb_ripple_settings s = f->s;
    s.point.losses = 0;
    cb_ripple_result r;
    run_ok(f, &s, &r);
    assert_true(r.booster.ripple_pct < 1e-9);
    assert_int_equal(r.dominant, 0);
    cb_error err;
    cb_design_summary sum;
    assert_int_equal(cb_design_summarize(&f->d, 1.0 * CB_DEG, &sum, &err), CB_OK);
    const double want = s.point.q1 * sum.pump_displacement / sum.motor_displacement;
    assert_near(r.booster.mean, want, 1e-9 * want, "lossless Q2 = Q1 / r");
    cb_ripple_free(&r);
}

/* Orders and window as asked; the series holds one sample per booster grid
 * step, or at most CB_RIPPLE_MAX_SAMPLES over a long window. */
static void orders_and_window_settings_are_respected(void **state)
{
    fixture *f = *state;
    cb_ripple_settings s = f->s;
    s.orders = 20;
    s.window = 0.1;
    cb_ripple_result r;
    run_ok(f, &s, &r);
    assert_int_equal(r.orders, 20);
    assert_int_equal(r.harmonics[19].order, 20);
    assert_near(r.window, 0.1, 0.0, "window");
    assert_near(r.dt, r.rotation_period / r.angles.steps, 0.0, "one sample per grid step");
    assert_near(r.samples[0].time, 0.0, 0.0, "series starts at 0");
    const double last = r.samples[r.n_samples - 1].time;
    assert_true(last <= 0.1 + 1e-12 && last > 0.1 - r.dt);
    /* on the grid, the series is the record itself */
    assert_near(r.samples[7].q_booster, r.angles.q_port2[7], 1e-12 * r.angles.q_port2[7], "sample 7");
    cb_ripple_free(&r);

    s.orders = 0;
    s.window = 100.0;
    run_ok(f, &s, &r);
    assert_true(r.n_samples <= CB_RIPPLE_MAX_SAMPLES);
    assert_near(r.samples[r.n_samples - 1].time, 100.0, 1e-6, "long window covered");
    /* the default window: 3 intensifier cycles */
    cb_ripple_free(&r);
    s.window = 0.0;
    run_ok(f, &s, &r);
    assert_near(r.window, 3.0 / r.intensifier.cycle.frequency, 0.0, "default window");
    cb_ripple_free(&r);
}

/* ratio = point: the intensifier takes the booster's solved pressure ratio,
 * so its frictionless outlet pressure is the booster's p2. */
static void point_ratio_gives_the_boosters_outlet_pressure(void **state)
{
    fixture *f = *state;
    cb_ripple_settings s = f->s;
    s.intensifier.ratio_mode = CB_INTENSIFIER_RATIO_POINT;
    cb_ripple_result r;
    run_ok(f, &s, &r);
    assert_int_equal(r.intensifier.ratio_source, CB_INTENSIFIER_RATIO_POINT);
    assert_near(r.intensifier.op.p_out, r.point.p2, 1e-9 * r.point.p2, "outlet = p2");
    cb_ripple_free(&r);
    /* given values replace the auto ones */
    s.intensifier.ratio_mode = CB_INTENSIFIER_RATIO_GIVEN;
    s.intensifier.ratio = 4.0;
    s.intensifier.outlet_auto = 0;
    s.intensifier.outlet_pressure = 500.0 * CB_BAR;
    s.intensifier.fill_auto = 0;
    s.intensifier.fill_pressure = 10.0 * CB_BAR;
    run_ok(f, &s, &r);
    assert_near(r.intensifier.machine.ratio, 4.0, 0.0, "given ratio");
    assert_near(r.intensifier.op.p_out, 500.0 * CB_BAR, 0.0, "given outlet");
    assert_near(r.intensifier.op.p_fill, 10.0 * CB_BAR, 0.0, "given fill");
    cb_ripple_free(&r);
}

static cb_error expect_range(const fixture *f, const cb_ripple_settings *s, const char *param,
                             const char *value)
{
    cb_ripple_result r;
    memset(&r, 0xff, sizeof r);
    cb_error err;
    assert_int_equal(cb_ripple_run(f->m, s, &r, &err), CB_ERR_RANGE);
    assert_string_equal(err.param, param); /* the parameter as a field, too */
    assert_true(err.has_value);
    if (!strstr(err.message, param) || !strstr(err.message, value))
        fail_msg("message lacks '%s' or '%s': %s", param, value, err.message);
    assert_null(strstr(err.message, "--")); /* no command-line option */
    assert_null(r.samples); /* left empty */
    assert_null(r.harmonics);
    cb_ripple_free(&r);
    return err;
}

/* Bad settings are refused naming the parameter and its value; the library
 * never names a command-line option. */
static void bad_settings_name_the_parameter(void **state)
{
    fixture *f = *state;
    cb_ripple_settings s = f->s;
    s.orders = 181; /* 360 samples per revolution at 1 deg */
    cb_error e = expect_range(f, &s, "ripple.orders", "181");
    assert_true(e.has_range && e.min == 1.0 && e.max == 180.0);
    s = f->s;
    s.intensifier.outlet_auto = 0;
    s.intensifier.outlet_pressure = 15.0 * CB_BAR; /* below the fill at p3 = 20 bar */
    e = expect_range(f, &s, "intensifier.outlet_pressure_bar", "15");
    assert_near(e.value, 15.0, 1e-12, "value in bar");
    assert_near(e.min, 20.0, 1e-12, "bound: the fill pressure p3");
    s = f->s;
    s.intensifier.reversal_time = 0.5; /* longer than a 149 ms stroke */
    expect_range(f, &s, "intensifier.reversal_ms", "500");
    s = f->s;
    s.intensifier.stroke = 1.0 * CB_MM;
    expect_range(f, &s, "intensifier.stroke_mm", "1");
    s = f->s;
    s.line_volume = 0.0;
    expect_range(f, &s, "ripple.line_volume_l", "0");
    s = f->s;
    s.window = -1.0;
    expect_range(f, &s, "ripple.window_ms", "-1000");
    s = f->s;
    s.intensifier.ratio_mode = CB_INTENSIFIER_RATIO_GIVEN;
    s.intensifier.ratio = 0.9;
    expect_range(f, &s, "intensifier.ratio", "0.9");
}

/* The files: CSV tables with their headers and one row per record, the
 * report listing them; no pictures asked, none written. */
/* The booster's outlet from the time-domain model. At 40 L/min its
 * periodic state is stable and the study takes it: the port flow is the
 * dynamic model's, and the study's own line model (the port flow into a
 * line volume and a load orifice) gives the load flow and line pressure
 * the full model integrates with its P2 line (the line's reaction on the
 * port flow is the small difference). At the paper's 20 L/min the periodic
 * state is unstable: the study still finishes, says so, and takes the
 * labelled quasi-static estimate. */
static void booster_outlet_comes_from_the_dynamic_model(void **state)
{
    const fixture *f = *state;
    cb_ripple_settings s = f->s;
    s.point.q1 = 40.0 * CB_LPM;
    cb_ripple_result r;
    run_ok(f, &s, &r);
    assert_int_equal(r.booster_source, CB_RIPPLE_SOURCE_DYNAMIC);
    assert_int_equal(r.dynamic_status, CB_RIPPLE_DYNAMIC_OK);
    assert_true(r.floquet_multiplier < 1.0);
    cb_simulate_settings ss;
    cb_simulate_settings_default(&ss);
    ss.form = CB_SIMULATE_P1_Q1;
    ss.p1 = s.point.p1;
    ss.q1 = s.point.q1;
    cb_simulate_result sr;
    cb_error err;
    assert_int_equal(cb_simulate_run(f->m, &ss, &sr, &err), CB_OK);
    assert_near(r.booster.ripple_pct, sr.q2_port_ripple_pct, 0.02 * sr.q2_port_ripple_pct, "port ripple");
    assert_near(r.booster.mean, sr.q2, 2e-3 * sr.q2, "mean delivery");
    assert_near(r.booster_line.ripple_pct, sr.q2_line_ripple_pct, 0.05 * sr.q2_line_ripple_pct,
                "load-flow ripple after the line");
    assert_near(r.booster_line_p2_ripple, sr.p2_ripple, 0.05 * sr.p2_ripple, "line pressure p-p");
    assert_near(r.booster_line_p2, sr.p2, 2e-3 * sr.p2, "line pressure");
    /* the estimate is kept, labelled, beside it */
    assert_true(r.booster_estimate.ripple_pct > 0.0 && r.booster_estimate.ripple_pct < r.booster.ripple_pct);
    cb_simulate_free(&sr);
    cb_ripple_free(&r);

    run_ok(f, &f->s, &r);
    assert_int_equal(r.booster_source, CB_RIPPLE_SOURCE_ESTIMATE);
    assert_int_equal(r.dynamic_status, CB_RIPPLE_DYNAMIC_UNSTABLE);
    assert_true(r.floquet_multiplier > 1.0);
    assert_non_null(strstr(r.dynamic_reason, "unstable"));
    assert_near(r.booster.ripple_pct, r.booster_estimate.ripple_pct, 1e-12, "the estimate is used");
    /* the same line and load for both machines: the intensifier's
     * delivery gaps reach the load far more than the booster's */
    assert_true(r.intensifier_line.ripple_pct > 10.0 * r.booster_line.ripple_pct);
    cb_ripple_free(&r);
}

static void write_gives_the_three_tables(void **state)
{
    fixture *f = *state;
    cb_ripple_result r;
    run_ok(f, &f->s, &r);
    char dir[256];
    snprintf(dir, sizeof dir, "%s/test_ripple_study.%ld", CB_BINARY_DIR, (long)getpid());
    cb_write_options o = {.plots = 0};
    cb_write_report rep;
    cb_error err;
    if (cb_ripple_write(&r, dir, &o, &rep, &err) != CB_OK)
        fail_msg("write: %s", err.message);
    assert_int_equal(rep.nfiles, 3);
    assert_string_equal(rep.files[0], "ripple.csv");
    assert_string_equal(rep.files[1], "harmonics.csv");
    assert_string_equal(rep.files[2], "pv.csv");
    const char *head[3] = {"time_ms,booster_q2_lpm,intensifier_q_lpm,booster_estimate_q2_lpm,booster_line_q_lpm,intensifier_line_q_lpm",
                           "order,frequency_hz,q_amplitude_lpm,p_amplitude_bar",
                           "loop,piston,theta_deg,volume_cc,pressure_bar"};
    const size_t rows[3] = {r.n_samples, (size_t)r.orders,
                            2 * (size_t)r.pistons * ((size_t)r.angles.steps + 1) + 10};
    for (int k = 0; k < 3; k++) {
        char path[512], line[256];
        snprintf(path, sizeof path, "%s/%s", dir, rep.files[k]);
        FILE *fp = fopen(path, "r");
        assert_non_null(fp);
        assert_non_null(fgets(line, sizeof line, fp));
        line[strcspn(line, "\n")] = '\0';
        assert_string_equal(line, head[k]);
        size_t n = 0;
        while (fgets(line, sizeof line, fp))
            n++;
        fclose(fp);
        assert_int_equal(n, rows[k]);
        remove(path);
    }
    rmdir(dir);
    /* the summary through its field table: the nested intensifier and both
     * harmonic arrays */
    cb_json *j = cb_json_new();
    assert_int_equal(cb_json_add_record(j, NULL, cb_field_table_find("ripple"), &r, &err), CB_OK);
    char *text = cb_json_dumps(j);
    assert_non_null(strstr(text, "\"intensifier\": {"));
    assert_non_null(strstr(text, "\"ratio_source\": \"ideal\""));
    assert_non_null(strstr(text, "\"dominant_harmonic_order\": 12"));
    free(text);
    cb_json_free(j);
    cb_ripple_free(&r);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(booster_flow_is_within_the_displacement_bounds),
        cmocka_unit_test(intensifier_mean_is_ideal_flow_less_precompression),
        cmocka_unit_test(dominant_harmonic_is_a_multiple_of_the_commutations),
        cmocka_unit_test(lossless_booster_has_no_ripple),
        cmocka_unit_test(orders_and_window_settings_are_respected),
        cmocka_unit_test(point_ratio_gives_the_boosters_outlet_pressure),
        cmocka_unit_test(bad_settings_name_the_parameter),
        cmocka_unit_test(booster_outlet_comes_from_the_dynamic_model),
        cmocka_unit_test(write_gives_the_three_tables),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
