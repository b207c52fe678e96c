/* camboost: tests of the chamber-resolved time-domain model
 * (src/simulate*.c; docs/model.md §13).
 *
 * Each test names the physical fact it checks:
 *  - a line volume fed by a flow source through an orifice: the RC
 *    response of the laminar branch, the eq. 7 pressure of the turbulent one;
 *  - a trapped chamber (lands wider than the orifice, no notch) compressed
 *    or expanded by its piston alone follows the bulk-modulus law of the
 *    oil, (K0 + m p) V^m = const for K = K0 + m p;
 *  - the valve timing keys: at their defaults the reference results are
 *    today's; the edge keys and land_overlap_deg describe one valve plate;
 *    a P2 slot that opens after the dead centre precompresses the foot
 *    chamber by the bulk-modulus law; precompression and a V notch lower
 *    the P2 port flow ripple;
 *  - the precompression study: a later P2 opening raises the overshoot and
 *    lowers the port ripple; bad cases are refused before any run;
 *  (the transients are tests/test_transient.c)
 *  - the lossless machine with very stiff oil is the ideal transformer
 *    (p2 = p3 + r (p1 - p3), Q2 = Q1 / r) and delivers without kinematic
 *    ripple;
 *  - at its periodic steady state the model's cycle averages agree with the
 *    quasi-static point of the bench form (Q1 and p2 given) within 2 % on
 *    p1, Q2 and speed and 0.02 on efficiency: the quasi-static model is the
 *    cycle average of this one with the same loss models;
 *  - the energy over a cycle balances from independent terms within 1 %;
 *  - the two forms and the two loads describe one operating point;
 *  - bad settings are refused with the parameter's name;
 *  - the written spectrum of the P2 line (spectrum.csv) is that of a
 *    capacitance V/K fed by the port and drained by a turbulent orifice:
 *    at every commutation harmonic the port flow amplitude is
 *    2 pi f_k (V/K) p_k and the load flow's is Q_load p_k / (2 p2).
 * Tolerances are stated where they are used, each with its reason. A run
 * takes about 0.1 s (the shooting needs about one revolution of
 * integration); the file runs in a few seconds. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "camboost/camboost.h"
#include "camboost/fluid.h"
#include "camboost/simulate.h"
#include "camboost/units.h"
#include "simulate_impl.h"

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

static cb_model *model_from(const char *ini)
{
    cb_design d;
    cb_error err;
    if (cb_design_load_string(ini, "test", &d, &err) != CB_OK) {
        print_error("%s\n", err.message);
        fail();
    }
    cb_model *m = NULL;
    if (cb_model_create(&d, 1.0 * CB_DEG, &m, &err) != CB_OK) {
        print_error("%s\n", err.message);
        fail();
    }
    return m;
}

static void run(const cb_model *m, const cb_simulate_settings *s, cb_simulate_result *r)
{
    cb_error err;
    const cb_status st = cb_simulate_run(m, s, r, &err);
    if (st != CB_OK) {
        print_error("simulate: %s\n", err.message);
        fail();
    }
}

/* ---- line node ---------------------------------------------------------- */

/* Laminar branch: q = G p with G = 2 A D_h / (rho xi Re_cr nu) (the linear
 * asymptote of the orifice with transition, camboost/distributor.h), so a
 * volume V of constant modulus K charged by q_in rises as
 * p = (q_in / G)(1 - exp(-t / tau)), tau = V / (K G). Kept at 2 % of the
 * transition pressure, where the law is linear within (p/p_cr)^2/4 = 1e-4. */
static void test_line_laminar_orifice_is_a_first_order_lag(void **state)
{
    (void)state;
    cb_fluid_params fp;
    cb_fluid_params_default(&fp);
    fp.bulk_modulus_slope = 0.0;
    cb_fluid fl;
    assert_int_equal(cb_fluid_init(&fl, &fp, NULL), CB_OK);
    const double temp = 50.0 + CB_ZERO_CELSIUS_K;
    const double rho = cb_fluid_density(&fl, temp, 0.0), nu = cb_fluid_kinematic_viscosity(&fl, temp, 0.0);
    const double v = 1.0 * CB_LITRE, area = 1.0 * CB_MM2, xi = 2.0, re = 2000.0;
    const double dh = sqrt(4.0 * area / M_PI);
    const double p_cr = cb_orifice_transition_dp(dh, xi, rho, nu, re);
    const double g = 2.0 * area * dh / (rho * xi * re * nu);
    const double p_end = 0.02 * p_cr, q_in = g * p_end;
    const double tau = v / (fp.bulk_modulus0_pa * g);
    enum { N = 51 };
    double p[N];
    cb_error err;
    assert_int_equal(sim_line_response(&fl, temp, v, q_in, area, xi, re, 0.0, 5.0 * tau, N, p, &err), CB_OK);
    for (int k = 0; k < N; k++) {
        const double t = 5.0 * tau * k / (N - 1);
        /* 0.1 % of the final pressure: the 1e-4 non-linearity and the
         * integration tolerance, far below the 2 % a lag of the wrong time
         * constant (a factor in G or V/K) would make at t = tau */
        assert_near(p[k], p_end * (1.0 - exp(-t / tau)), 1e-3 * p_end, "laminar lag");
    }
}

/* Turbulent branch: the steady pressure is eq. 7, p = 1/2 rho xi (q/A)^2,
 * whatever the volume and modulus (pressure-dependent here). */
static void test_line_turbulent_orifice_settles_at_eq7_pressure(void **state)
{
    (void)state;
    const cb_design *d = cb_model_design(ref_model);
    cb_fluid fl;
    assert_int_equal(cb_fluid_from_design(&fl, d, NULL), CB_OK);
    const double temp = 50.0 + CB_ZERO_CELSIUS_K;
    const double rho = cb_fluid_density(&fl, temp, 0.0);
    const double area = 2.0 * CB_MM2, xi = 2.0, q = 10.0 * CB_LPM;
    const double want = 0.5 * rho * xi * (q / area) * (q / area);
    enum { N = 11 };
    double p[N];
    assert_int_equal(sim_line_response(&fl, temp, 0.5 * CB_LITRE, q, area, xi, 12.0, 0.0, 2.0, N, p, NULL),
                     CB_OK);
    /* 0.1 %: at Re / Re_cr ~ 1000 the transition adds 1e-12 to eq. 7 */
    assert_near(p[N - 1], want, 1e-3 * want, "steady turbulent pressure");
    /* and it rose monotonically to it (first order, no overshoot) */
    for (int k = 1; k < N; k++)
        assert_true(p[k] >= p[k - 1] - 1.0 && p[k] <= want * (1.0 + 1e-3));
}

/* ---- trapped chamber ---------------------------------------------------- */

static void check_trapped(const cb_simulate_result *r, const double *p, const double *v,
                          const int *port, double k0, double m, int *runs, double *swing)
{
    const int np = r->pistons, n = r->samples;
    for (int i = 0; i < np; i++) {
        int k = 0;
        while (k < n) {
            if (port[k * np + i] != 0) {
                k++;
                continue;
            }
            int e = k;
            while (e < n && port[e * np + i] == 0)
                e++;
            if (e - k >= 5) {
                (*runs)++;
                const double p0 = p[k * np + i], v0 = v[k * np + i];
                for (int j = k; j < e; j++) {
                    const double pj = p[j * np + i], vj = v[j * np + i];
                    const double want = ((k0 + m * p0) * pow(v0 / vj, m) - k0) / m;
                    *swing = fmax(*swing, fabs(want - p0));
                    /* 0.2 % of the swing + 0.05 bar: the integration
                     * tolerance (300 Pa per step) over the trapped phase */
                    assert_near(pj, want, 2e-3 * fabs(want - p0) + 0.05 * CB_BAR, "trapped chamber");
                }
            }
            k = e;
        }
    }
}

static void test_trapped_chamber_follows_the_bulk_modulus_law(void **state)
{
    (void)state;
    /* lands 2 deg wider than the orifices and no relief notch: every
     * chamber is closed for 2 deg around each dead centre */
    cb_model *m = model_from("[distributor]\nland_overlap_deg = 2\nnotch_area_mm2 = 0\n");
    cb_simulate_settings s;
    cb_simulate_settings_default(&s);
    s.losses = 0; /* no ring leakage out of the closed chamber */
    s.samples = 7200;
    cb_simulate_result r;
    run(m, &s, &r);
    cb_fluid fl;
    assert_int_equal(cb_fluid_from_design(&fl, cb_model_design(m), NULL), CB_OK);
    int runs = 0;
    double swing = 0.0;
    check_trapped(&r, r.p_head, r.v_head, r.port_head, fl.p.bulk_modulus0_pa, fl.p.bulk_modulus_slope,
                  &runs, &swing);
    check_trapped(&r, r.p_foot, r.v_foot, r.port_foot, fl.p.bulk_modulus0_pa, fl.p.bulk_modulus_slope,
                  &runs, &swing);
    /* every chamber closes twice a lobe: 2 x 2 x N_P x N_L phases, and the
     * piston moves them by tens of bar */
    assert_true(runs >= 2 * 2 * 3 * 4 - 4);
    assert_true(swing > 10.0 * CB_BAR);
    cb_simulate_free(&r);
    cb_model_free(m);
}

/* ---- valve timing keys -------------------------------------------------- */

static void test_default_timing_keeps_the_reference_results(void **state)
{
    (void)state;
    /* The default timing switches every chamber at its dead centres, and the
     * constant relief notch keeps each passage open through the switch, so
     * no chamber is trapped: nothing precompresses, and the delivering
     * chamber only rises above the P2 line by the drop that pushes its oil
     * out (a bar or two at 20 L/min, under 1 % of 550 bar). At each of the
     * N_P N_L commutations a foot chamber comes to P2 at p3 and takes oil
     * back from the line until it is up to pressure: the port flow falls to
     * zero or reverses there, so its ripple 100 (max - min) / (2 mean) is at
     * least 50 %, while the 0.5 L line smooths what reaches the load. */
    cb_simulate_settings s;
    cb_simulate_settings_default(&s);
    cb_simulate_result r;
    run(ref_model, &s, &r);
    assert_int_equal(r.start_dead_centre_timing, 0);
    assert_true(r.settled);
    const double p2 = r.p2;
    if (!(r.max_chamber_pressure > p2 && r.max_chamber_pressure < 1.01 * p2))
        fail_msg("max chamber pressure %.2f bar against the line's %.2f bar", r.max_chamber_pressure / CB_BAR,
                 p2 / CB_BAR);
    if (!(r.q2_port_ripple_pct >= 50.0))
        fail_msg("P2 port ripple %.2f %%: the port flow should dip to zero at each commutation",
                 r.q2_port_ripple_pct);
    assert_true(r.q2_line_ripple_pct < 0.1 * r.q2_port_ripple_pct);
    /* filling chambers at p3 draw through their passages: below p3, yet
     * above 0 bar gauge (far from cavitation) at this flow */
    assert_true(r.min_chamber_pressure < s.p3 && r.min_chamber_pressure > 0.0);
    cb_simulate_free(&r);
}

static void test_edge_keys_describe_the_land_overlap(void **state)
{
    (void)state;
    /* lands 2 deg wider than the orifice, said once by land_overlap_deg and
     * once edge by edge (every slot opens 1 deg late and closes 1 deg
     * early): one valve plate, so one port table and one periodic state */
    cb_model *a = model_from("[distributor]\nland_overlap_deg = 2\nnotch_area_mm2 = 0\n");
    cb_model *b = model_from("[distributor]\nnotch_area_mm2 = 0\n"
                             "p1_head_open_deg = 1\np1_head_close_deg = -1\n"
                             "p3_head_open_deg = 1\np3_head_close_deg = -1\n"
                             "p3_foot_open_deg = 1\np3_foot_close_deg = -1\n"
                             "p2_foot_open_deg = 1\np2_foot_close_deg = -1\n");
    int trapped = 0;
    for (int c = 0; c < 2; c++)
        for (int k = 0; k < a->steps; k++) {
            assert_int_equal(a->port[c][k], b->port[c][k]);
            assert_near(b->area[c][k], a->area[c][k], 1e-12 * CB_MM2, "open area");
            trapped += a->area[c][k] == 0.0;
        }
    assert_true(trapped >= 4); /* 2 deg closed around each dead centre */
    cb_simulate_settings s;
    cb_simulate_settings_default(&s);
    s.losses = 0;
    cb_simulate_result ra, rb;
    run(a, &s, &ra);
    run(b, &s, &rb);
    assert_near(rb.p1, ra.p1, 1e-6 * ra.p1, "p1");
    assert_near(rb.max_chamber_pressure, ra.max_chamber_pressure, 1e-5 * ra.max_chamber_pressure,
                "overshoot");
    cb_simulate_free(&ra);
    cb_simulate_free(&rb);
    cb_model_free(a);
    cb_model_free(b);
}

static void test_delayed_p2_opening_precompresses_the_foot_chamber(void **state)
{
    (void)state;
    /* P2 opens 4 deg after the outer dead centre, no constant notch: the
     * foot chamber, closed to P3 at the dead centre, is squeezed by its
     * piston for 4 deg before it meets p2. */
    cb_model *m = model_from("[distributor]\nnotch_area_mm2 = 0\np2_foot_open_deg = 4\n");
    cb_simulate_settings s;
    cb_simulate_settings_default(&s);
    s.losses = 0; /* no ring leakage out of the closed chamber */
    s.samples = 7200;
    cb_simulate_result r;
    run(m, &s, &r);
    cb_fluid fl;
    assert_int_equal(cb_fluid_from_design(&fl, cb_model_design(m), NULL), CB_OK);
    int runs = 0;
    double swing = 0.0;
    check_trapped(&r, r.p_foot, r.v_foot, r.port_foot, fl.p.bulk_modulus0_pa, fl.p.bulk_modulus_slope,
                  &runs, &swing);
    /* once per foot chamber and lobe, and a compression (the pressure at
     * the end of each trapped phase above the one at its start) */
    assert_true(runs >= 3 * 4 - 1);
    assert_true(swing > 5.0 * CB_BAR);
    int rising = 0;
    const int np = r.pistons;
    for (int k = 1; k < r.samples; k++)
        for (int i = 0; i < np; i++)
            if (r.port_foot[k * np + i] == 2 && r.port_foot[(k - 1) * np + i] == 0)
                rising += r.p_foot[(k - 1) * np + i] > s.p3 + 0.5 * swing;
    assert_true(rising >= 3 * 4 - 1);
    cb_simulate_free(&r);
    cb_model_free(m);
}

static double port_ripple(const char *ini, int *dead_centre_start)
{
    cb_model *m = model_from(ini);
    cb_simulate_settings s;
    cb_simulate_settings_default(&s);
    cb_simulate_result r;
    run(m, &s, &r);
    const double x = r.q2_port_ripple_pct;
    *dead_centre_start = r.start_dead_centre_timing;
    cb_simulate_free(&r);
    cb_model_free(m);
    return x;
}

static void test_precompression_and_a_v_notch_calm_the_p2_port(void **state)
{
    (void)state;
    /* the designer's remedies for the flow reversal at each P2 opening
     * (a foot chamber at p3 meeting p2): precompress before the port opens,
     * then open it through a V notch whose passage grows with the
     * overlap. Each lowers the peak-to-peak P2 port flow (measured 58.8 %,
     * 46.3 %, 34.5 %). */
    int dc[3];
    const double plain = port_ripple("[distributor]\n", &dc[0]);
    const double pre = port_ripple("[distributor]\nnotch_area_mm2 = 0\np2_foot_open_deg = 4\n", &dc[1]);
    const double notch = port_ripple("[distributor]\nnotch_area_mm2 = 0\np2_foot_open_deg = 4\n"
                                     "notch_length_deg = 4\nnotch_shape = v\n", &dc[2]);
    /* a trapped chamber locks the (incompressible) quasi-static model: that
     * run starts from the point of the dead-centre timing */
    assert_int_equal(dc[0], 0);
    assert_int_equal(dc[1], 1);
    assert_true(pre < plain - 5.0);
    assert_true(notch < pre - 5.0);
    /* the V notch's passage grows with the reach: it opens where the
     * notch tip meets the orifice, 4 deg before the slot itself */
    cb_model *m = model_from("[distributor]\nnotch_area_mm2 = 0\np2_foot_open_deg = 4\n"
                             "notch_length_deg = 4\n");
    double prev = 0.0;
    const int k_odc = (int)lround(0.5 * m->t->period / m->t->dpsi);
    for (int k = k_odc + 1; k <= k_odc + 4; k++) {
        assert_int_equal(m->port[CB_FOOT][k], 2);
        assert_true(m->area[CB_FOOT][k] > prev);
        prev = m->area[CB_FOOT][k];
    }
    const double r_o = 0.5 * cb_model_design(m)->foot_orifice_diameter;
    assert_true(prev < 0.1 * M_PI * r_o * r_o); /* a notch, not the orifice */
    cb_model_free(m);
}

/* ---- precompression study ------------------------------------------------ */

static void test_precompression_study_trades_ripple_for_overshoot(void **state)
{
    (void)state;
    cb_precompression_settings ps;
    cb_precompression_settings_default(&ps);
    assert_true(ps.ncases >= 6);
    assert_int_equal(cb_precompression_sweep(&ps, "p2_foot_open_deg", "0,3,6", "notch_area_mm2=0", NULL),
                     CB_OK);
    assert_int_equal(ps.ncases, 3);
    cb_design d;
    cb_design_reference(&d);
    cb_precompression_result r;
    cb_error err;
    assert_int_equal(cb_precompression_run(&d, &ps, &r, &err), CB_OK);
    assert_int_equal(r.n, 3);
    for (int k = 0; k < 3; k++)
        assert_int_equal(r.rows[k].status, CB_PRECOMPRESSION_OK);
    /* the later P2 opens, the higher the foot chamber is squeezed before
     * it (the overshoot above p2 grows) and the smaller the backflow into
     * the chamber at the opening (the port-flow ripple falls) */
    assert_true(r.rows[1].max_chamber_pressure > r.rows[0].max_chamber_pressure + 3.0 * CB_BAR);
    assert_true(r.rows[2].max_chamber_pressure > r.rows[1].max_chamber_pressure + 3.0 * CB_BAR);
    assert_true(r.rows[1].q2_port_ripple_pct < r.rows[0].q2_port_ripple_pct);
    assert_true(r.rows[2].q2_port_ripple_pct < r.rows[1].q2_port_ripple_pct - 5.0);
    /* the overshoot is the foot chamber's: above p2 (550 bar) */
    assert_true(r.rows[2].max_chamber_pressure > ps.sim.p2);
    char dir[] = "/tmp/camboost-precompression-XXXXXX";
    assert_non_null(mkdtemp(dir));
    cb_write_options wo;
    cb_write_options_default(&wo);
    wo.plots = 0;
    assert_int_equal(cb_precompression_write(&r, dir, &wo, NULL, &err), CB_OK);
    char path[256];
    snprintf(path, sizeof path, "%s/precompression.csv", dir);
    FILE *f = fopen(path, "r");
    assert_non_null(f);
    int lines = 0;
    char line[2048];
    while (fgets(line, sizeof line, f))
        lines++;
    fclose(f);
    assert_int_equal(lines, 1 + 3);
    remove(path);
    rmdir(dir);
    cb_precompression_free(&r);

    /* a key the table does not know fails the study before any run, naming
     * the case */
    cb_precompression_settings_default(&ps);
    snprintf(ps.cases[1], sizeof ps.cases[1], "p2_foot_opens_deg=4");
    assert_int_equal(cb_precompression_run(&d, &ps, &r, &err), CB_ERR_UNKNOWN_KEY);
    assert_non_null(strstr(err.message, "case 2"));
    assert_null(r.rows);
    snprintf(ps.cases[1], sizeof ps.cases[1], "p2_foot_open_deg=40");
    assert_int_equal(cb_precompression_run(&d, &ps, &r, &err), CB_ERR_RANGE);
    assert_string_equal(err.param, "distributor.p2_foot_open_deg");
}

/* ---- lossless limit ----------------------------------------------------- */

static void test_lossless_stiff_machine_is_the_ideal_transformer(void **state)
{
    (void)state;
    cb_simulate_settings s;
    cb_simulate_settings_default(&s);
    s.losses = 0;
    s.bulk_scale = 1000.0;  /* compression volumes 1/1000 of the oil's */
    s.p3_resistance = 0.0;  /* P3 held: the law's p3 is exact */
    cb_simulate_result r;
    run(ref_model, &s, &r);
    const cb_design *d = cb_model_design(ref_model);
    const double af = M_PI * d->foot_diameter * d->foot_diameter / 4.0;
    const double aa = M_PI * d->head_diameter * d->head_diameter / 4.0 - af;
    const double ratio = aa / af;
    /* 0.1 %: what is left is the 0.01 bar of the valves and 1/1000 of the
     * eq. 13 compression volume (4 % of Q2 with the real oil) */
    assert_near(r.p2, s.p2, 1e-3 * s.p2, "mean p2 (the load found)");
    assert_near(r.p1, r.p3 + (r.p2 - r.p3) / ratio, 1e-3 * r.p1, "p2 = p3 + r (p1 - p3)");
    assert_near(r.q2, r.q1 / ratio, 1e-3 * r.q2, "Q2 = Q1 / r");
    assert_near(r.efficiency, (r.p3 / ratio + r.p1 - r.p3) / r.p1, 2e-3, "ideal efficiency");
    /* zero kinematic ripple: between the commutations the P2 port flow is
     * the mean flow to 0.1 %. At each commutation the chamber's pressure
     * is switched through the (nearly lossless) valve in a flash: a tiny
     * volume at a huge rate, that a sample catches now and then; those are
     * at most a few per cent of the samples. (With the real oil the flow
     * departs from its mean by more than 1 % at every sample.) */
    int off = 0;
    for (int k = 0; k < r.samples; k++)
        off += fabs(r.q_port2[k] - r.q2) > 1e-3 * r.q2;
    assert_true(off < 0.05 * r.samples);
    assert_true(r.settled);
    cb_simulate_free(&r);
}

/* ---- agreement with the quasi-static model ------------------------------ */

static void check_agreement(const cb_model *m, double q1_lpm, double p2_bar)
{
    cb_simulate_settings s;
    cb_simulate_settings_default(&s);
    s.q1 = q1_lpm * CB_LPM;
    s.p2 = p2_bar * CB_BAR;
    cb_simulate_result r;
    run(m, &s, &r);
    const cb_point *q = &r.start; /* cb_point_solve, form Q1_P2, same conditions */
    assert_int_equal(q->status, CB_POINT_OK);
    assert_true(r.settled);
    /* the bounds; measured: p1 +0.2 %, Q2 and speed < 0.1 %,
     * efficiency -0.002 (the commutation throttling, which the
     * quasi-static torque balance does not see) */
    assert_near(r.p1 / q->p1, 1.0, 0.02, "p1");
    assert_near(r.q2 / q->q2, 1.0, 0.02, "Q2");
    assert_near(r.speed_rpm / q->speed_rpm, 1.0, 0.02, "speed");
    assert_near(r.efficiency, q->efficiency, 0.02, "efficiency");
    assert_near(r.p2, s.p2, 1e-3 * s.p2, "mean p2");
    cb_simulate_free(&r);
}

static void test_cycle_averages_agree_with_the_quasi_static_point(void **state)
{
    (void)state;
    check_agreement(ref_model, 20.0, 550.0); /* the paper's ripple point */
    check_agreement(ref_model, 35.0, 400.0);
}

static void test_five_piston_variant_agrees_with_the_quasi_static_point(void **state)
{
    (void)state;
    /* 5 pistons on 4 lobes; accelerations over half the pistons' phase
     * spacing keep the summed delivery constant (as a = c = ramp/3 does
     * for 3 pistons) */
    cb_model *m = model_from("[machine]\npistons = 5\n[cam]\naccel_fraction = 0.2\n");
    check_agreement(m, 20.0, 550.0);
    cb_model_free(m);
}

/* ---- energy ------------------------------------------------------------- */

static void test_energy_balance_closes_over_a_cycle(void **state)
{
    (void)state;
    cb_simulate_settings s;
    cb_simulate_settings_default(&s);
    cb_simulate_result r;
    run(ref_model, &s, &r);
    const cb_simulate_energy *e = &r.energy;
    /* every dissipation is a loss */
    for (int k = 0; k < 3; k++)
        assert_true(e->throttle[k] > 0.0);
    assert_true(e->supply_p3 >= 0.0 && e->leakage > 0.0 && e->friction_rb > 0.0 &&
                e->friction_pb > 0.0 && e->bearing > 0.0);
    /* the machine returns oil to P3: the P3 source takes power */
    assert_true(e->source_p3 < 0.0);
    /* the pumped oil's compression is a few per cent of the input (eq. 13
     * scale: V dp^2 / 2K per switch, MODEL §7) */
    assert_true(e->compression_chambers > 0.0 && e->compression_chambers < 0.05 * e->source_p1);
    assert_true(fabs(r.energy_balance_error_pct) < 1.0);
    /* the cycle-power efficiency (energies over the cycle) against the
     * product of the cycle means: they differ by the correlation of the
     * ripples, small after the 0.5 L lines */
    assert_near(r.efficiency, r.p2 * r.q2 / (r.p1 * r.q1), 2e-3, "efficiency from the means");
    cb_simulate_free(&r);
}

/* ---- forms and loads ---------------------------------------------------- */

static void test_forms_and_loads_describe_one_point(void **state)
{
    (void)state;
    cb_simulate_settings s;
    cb_simulate_settings_default(&s);
    cb_simulate_result a, b, c;
    run(ref_model, &s, &a);
    /* P1 held at the pressure the bench form found, Q1 sought: the same
     * outlet pressure comes out */
    cb_simulate_settings t = s;
    t.form = CB_SIMULATE_P1_Q1;
    t.p1 = a.p1;
    run(ref_model, &t, &b);
    /* 0.5 %: p2 moves r = 3.3 times p1's change, and p1 is held here at
     * the mean the other run found while it rippled there */
    assert_near(b.p2, a.p2, 5e-3 * a.p2, "p2, P1 held");
    assert_near(b.q1, s.q1, 1e-3 * s.q1, "mean Q1, P1 held");
    /* p2 held at the port instead of the orifice after the line */
    cb_simulate_settings u = s;
    u.load = CB_SIMULATE_LOAD_PRESSURE;
    run(ref_model, &u, &c);
    assert_near(c.p1, a.p1, 5e-3 * a.p1, "p1, P2 held");
    assert_true(a.q2_line_ripple_pct < 0.1 * a.q2_port_ripple_pct);
    cb_simulate_free(&a);
    cb_simulate_free(&b);
    cb_simulate_free(&c);
}

/* ---- bad settings ------------------------------------------------------- */

static void expect_range(const cb_model *m, const cb_simulate_settings *s, const char *name)
{
    cb_simulate_result r;
    cb_error err;
    cb_error_clear(&err);
    const cb_status st = cb_simulate_run(m, s, &r, &err);
    if (st != CB_ERR_RANGE || strcmp(err.param, name) != 0 || !strstr(err.message, name)) {
        print_error("want CB_ERR_RANGE naming '%s', got %d (%s): %s\n", name, (int)st, err.param,
                    err.message);
        fail();
    }
}

static void test_bad_settings_are_refused_by_name(void **state)
{
    (void)state;
    cb_simulate_settings s0, s;
    cb_simulate_settings_default(&s0);
#define BAD(field, value, name)                                                  \
    do {                                                                         \
        s = s0;                                                                  \
        s.field = value;                                                         \
        expect_range(ref_model, &s, name);                                       \
    } while (0)
    BAD(q1, 0.0, "simulate.q1_lpm");
    BAD(q1, NAN, "simulate.q1_lpm");
    BAD(p2, 10.0 * CB_BAR, "simulate.p2_bar");
    BAD(p3, -1.0, "simulate.p3_bar");
    BAD(temp, 500.0, "simulate.temp_c");
    BAD(line_volume[1], 0.0, "simulate.line_volume_p2_l");
    BAD(line_stiffness, 2.0, "simulate.line_stiffness");
    BAD(load_cd, 0.0, "simulate.load_cd");
    BAD(p3_resistance, -1.0, "simulate.p3_resistance_bar_per_lpm");
    BAD(inertia, -1.0, "simulate.inertia_kgm2");
    BAD(bulk_scale, 0.0, "simulate.bulk_scale");
    BAD(revolutions, 1, "simulate.revolutions");
    BAD(samples, 3, "simulate.samples");
    BAD(rtol, 1.0, "simulate.rtol");
    BAD(atol, 0.0, "simulate.atol_pa");
    BAD(settle_tol, 0.0, "simulate.settle_tol");
    s = s0;
    s.form = CB_SIMULATE_P1_Q1;
    s.p1 = 5.0 * CB_BAR;
    expect_range(ref_model, &s, "simulate.p1_bar");
#undef BAD
    /* a chamber without a dead volume has no pressure law */
    cb_model *m = model_from("[piston]\nfoot_dead_volume_cc = 0\n");
    expect_range(m, &s0, "piston.foot_dead_volume_cc");
    cb_model_free(m);
}

/* ---- the written spectrum of the P2 line ---------------------------------- */

/* The P2 line is a volume V of tangent modulus K (the oil's at p2, rigid
 * tube) between the port and the load orifice: Q_port - Q_load = (V/K)
 * dp2/dt, so at order k (frequency f_k) the phasors obey
 * Q_port,k - Q_load,k = j 2 pi f_k (V/K) p_k; the load flow is two orders
 * smaller, so |Q_port,k| = 2 pi f_k (V/K) p_k within its share (0.5 %) and
 * the variation of K over the ripple (1e-3). The turbulent orifice
 * Q = Cd A sqrt(2 p / rho) linearised: Q_load,k = Q_load p_k / (2 p2), to
 * second order in p_k / p2 (1e-3). Read back from spectrum.csv (the file a
 * user plots), at the first two commutation orders N_P N_L and 2 N_P N_L. */


/* The port flow reverses within a degree at each commutation: its sampled
 * harmonics converge with the record's resolution (order 12 is 2.5 % high
 * at 0.1 deg, 0.5 % at 0.025 deg, 0.2 % at 0.01 deg), so the check records
 * 36000 samples. */
#define SPECTRUM_SAMPLES 36000
static void test_spectrum_is_a_line_capacitance_into_an_orifice(void **state)
{
    (void)state;
    cb_simulate_settings s;
    cb_simulate_settings_default(&s);
    cb_simulate_result r;
    s.samples = SPECTRUM_SAMPLES;
    run(ref_model, &s, &r);
    char dir[] = "/tmp/camboost-sim-spectrum-XXXXXX";
    assert_non_null(mkdtemp(dir));
    cb_write_options o = {.plots = 0};
    cb_write_report rep;
    cb_error err;
    assert_int_equal(cb_simulate_write(&r, dir, &o, &rep, &err), CB_OK);
    char path[128];
    snprintf(path, sizeof path, "%s/spectrum.csv", dir);
    FILE *f = fopen(path, "r");
    assert_non_null(f);
    char line[512];
    assert_non_null(fgets(line, sizeof line, f));
    assert_int_equal(strncmp(line, "order,frequency_hz,p2_amplitude_bar,q_port2_amplitude_lpm,q_load", 64), 0);
    cb_design d;
    cb_design_reference(&d);
    cb_fluid fl;
    assert_int_equal(cb_fluid_from_design(&fl, &d, &err), CB_OK);
    const double c = s.line_volume[1] / (s.line_stiffness * cb_fluid_bulk_modulus(&fl, s.temp, r.p2));
    const int npnl = 3 * 4; /* reference: 3 pistons, 4 lobes */
    int checked = 0, order;
    double fk, pk, qport, qload;
    while (fscanf(f, "%d,%lf,%lf,%lf,%lf\n", &order, &fk, &pk, &qport, &qload) == 5) {
        if (order != npnl && order != 2 * npnl)
            continue;
        pk *= CB_BAR;
        assert_near(fk, order * r.speed_rpm / 60.0, 1e-3 * fk, "harmonic frequency");
        assert_true(pk > 0.01 * CB_BAR); /* a ripple to speak of */
        assert_near(qport * CB_LPM, 2.0 * M_PI * fk * c * pk, 0.01 * qport * CB_LPM, "port flow amplitude");
        assert_near(qload * CB_LPM, r.q2 * pk / (2.0 * r.p2), 0.005 * qload * CB_LPM, "load flow amplitude");
        checked++;
    }
    fclose(f);
    assert_int_equal(checked, 2);
    for (size_t k = 0; k < rep.nfiles; k++) {
        snprintf(path, sizeof path, "%s/%s", dir, rep.files[k]);
        unlink(path);
    }
    rmdir(dir);
    cb_simulate_free(&r);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_line_laminar_orifice_is_a_first_order_lag),
        cmocka_unit_test(test_line_turbulent_orifice_settles_at_eq7_pressure),
        cmocka_unit_test(test_trapped_chamber_follows_the_bulk_modulus_law),
        cmocka_unit_test(test_default_timing_keeps_the_reference_results),
        cmocka_unit_test(test_edge_keys_describe_the_land_overlap),
        cmocka_unit_test(test_delayed_p2_opening_precompresses_the_foot_chamber),
        cmocka_unit_test(test_precompression_and_a_v_notch_calm_the_p2_port),
        cmocka_unit_test(test_precompression_study_trades_ripple_for_overshoot),
        cmocka_unit_test(test_lossless_stiff_machine_is_the_ideal_transformer),
        cmocka_unit_test(test_cycle_averages_agree_with_the_quasi_static_point),
        cmocka_unit_test(test_five_piston_variant_agrees_with_the_quasi_static_point),
        cmocka_unit_test(test_energy_balance_closes_over_a_cycle),
        cmocka_unit_test(test_forms_and_loads_describe_one_point),
        cmocka_unit_test(test_bad_settings_are_refused_by_name),
        cmocka_unit_test(test_spectrum_is_a_line_capacitance_into_an_orifice),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
