/* camboost: tests of the SKF frictional moment of the tapered roller bearing
 * (src/bearing.c, docs/model.md §6).
 *
 * The reference numbers are computed here, independently of bearing.c, from
 * the catalogue formulas in catalogue units (mm, N, r/min, mm^2/s -> N*mm)
 * with the series constants typed in from docs/model.md §6. */
#include "camboost/bearing.h"

#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include <cmocka.h>

/* Relative comparison of doubles (cmocka's assert_float_equal goes through
 * float). */
#define assert_rel(actual, expected, rel)                                                  \
    do {                                                                                   \
        const double a_ = (actual), e_ = (expected), r_ = (rel);                           \
        if (!(fabs(a_ - e_) <= r_ * fabs(e_)))                                             \
            fail_msg("%s = %.17g, expected %.17g (rel. tol. %g)", #actual, a_, e_, r_);    \
    } while (0)

#define assert_contains(haystack, needle)                                                  \
    do {                                                                                   \
        if (!strstr((haystack), (needle)))                                                 \
            fail_msg("message \"%s\" lacks \"%s\"", (haystack), (needle));                 \
    } while (0)

/* The 32006 X of the defaults, in catalogue units. */
static const double D_IN = 30.0, D_OUT = 55.0, WIDTH = 17.0, Y_FAC = 1.4;
/* Series 320 X constants (docs/model.md §6). */
static const double R1 = 2.38e-6, R2 = 10.9, S1 = 0.014, S2 = 2.0;

static cb_bearing_moment eval_ok(const cb_bearing_params *p, double fr, double fa, double n,
                                 double nu_mm2s)
{
    cb_bearing_moment m;
    cb_error err = {0};
    cb_status st = cb_bearing_moment_eval(p, fr, fa, n, nu_mm2s * 1e-6, &m, &err);
    if (st != CB_OK)
        fail_msg("cb_bearing_moment_eval failed: %s", err.message);
    return m;
}

/* The defaults pass their own check. */
static void test_defaults_are_32006X_and_valid(void **state)
{
    (void)state;
    cb_bearing_params p;
    cb_bearing_params_default(&p);
    cb_error err = {0};
    assert_int_equal(cb_bearing_params_check(&p, &err), CB_OK);
    assert_string_equal(p.series, "320 X");
}

/* Every catalogue series is in the table with the SKF constants of docs/model.md §6 and is
 * found by its name, with or without the space and in either case (exact
 * comparison: the constants are literals). */
static void test_every_series_found_with_its_constants(void **state)
{
    (void)state;
    static const struct {
        const char *name, *alias;
        double r1, r2, s1;
    } expect[] = {
        {"302", "302", 1.76e-6, 10.9, 0.017},     {"303", "303", 1.69e-6, 10.9, 0.017},
        {"313", "313", 1.84e-6, 10.9, 0.048},     {"320 X", "320X", 2.38e-6, 10.9, 0.014},
        {"322", "322", 2.27e-6, 10.9, 0.018},     {"322 B", "322b", 2.38e-6, 10.9, 0.026},
        {"323", "323", 2.38e-6, 10.9, 0.019},     {"323 B", "323B", 2.79e-6, 10.9, 0.030},
        {"329", "329", 2.31e-6, 10.9, 0.009},     {"330", "330", 2.71e-6, 11.3, 0.010},
        {"331", "331", 2.71e-6, 10.9, 0.015},     {"332", "332", 2.71e-6, 10.9, 0.018},
        {"other", "others", 2.31e-6, 10.9, 0.019},
    };
    const size_t n = sizeof expect / sizeof expect[0];
    assert_int_equal(cb_bearing_series_count(), n);
    assert_null(cb_bearing_series_at(n));
    for (size_t i = 0; i < n; i++) {
        const cb_bearing_series *s = cb_bearing_series_find(expect[i].name);
        assert_non_null(s);
        assert_ptr_equal(s, cb_bearing_series_at(i));
        assert_ptr_equal(s, cb_bearing_series_find(expect[i].alias));
        assert_string_equal(s->name, expect[i].name);
        assert_true(s->r1 == expect[i].r1 && s->r2 == expect[i].r2 && s->s1 == expect[i].s1);
        assert_true(s->s2 == 2.0);

        cb_bearing_params p;
        cb_bearing_params_default(&p);
        strcpy(p.series, expect[i].alias);
        assert_int_equal(cb_bearing_params_check(&p, NULL), CB_OK);
    }
    assert_ptr_equal(cb_bearing_series_find("320 x"), cb_bearing_series_find("320 X"));
}

/* An unknown series is rejected, and the message names it and the known
 * series. */
static void test_unknown_series_rejected_with_message(void **state)
{
    (void)state;
    assert_null(cb_bearing_series_find("999"));
    assert_null(cb_bearing_series_find("320 Y"));
    assert_null(cb_bearing_series_find(""));
    assert_null(cb_bearing_series_find(NULL));

    cb_bearing_params p;
    cb_bearing_params_default(&p);
    strcpy(p.series, "999");
    cb_error err = {0};
    assert_int_equal(cb_bearing_params_check(&p, &err), CB_ERR_RANGE);
    assert_int_equal(err.status, CB_ERR_RANGE);
    assert_contains(err.message, "series '999' is unknown");
    assert_contains(err.message, "302");
    assert_contains(err.message, "320 X");
    assert_contains(err.message, "other");

    cb_bearing_moment m;
    assert_int_equal(cb_bearing_moment_eval(&p, 1000.0, 0.0, 500.0, 30e-6, &m, NULL),
                     CB_ERR_RANGE);
    assert_true(m.total_nm == 0.0); /* output zeroed on failure */
}

/* Lubrication names round-trip; an unknown name is rejected with a message
 * that names it. */
static void test_lubrication_names_parse_and_reject(void **state)
{
    (void)state;
    const char *names[] = {"oil-bath", "oil-jet", "grease", "oil-air"};
    for (int i = 0; i < 4; i++) {
        cb_lubrication l;
        assert_int_equal(cb_lubrication_parse(names[i], &l, NULL), CB_OK);
        assert_int_equal(l, i);
        assert_string_equal(cb_lubrication_name(l), names[i]);
    }
    cb_lubrication l;
    assert_int_equal(cb_lubrication_parse("Oil-Bath", &l, NULL), CB_OK);
    assert_int_equal(l, CB_LUB_OIL_BATH);
    cb_error err = {0};
    assert_int_equal(cb_lubrication_parse("oil-mist", &l, &err), CB_ERR_RANGE);
    assert_contains(err.message, "oil-mist");
    assert_contains(err.message, "oil-bath");
    assert_int_equal(cb_lubrication_parse(NULL, &l, NULL), CB_ERR_INPUT);
    assert_string_equal(cb_lubrication_name((cb_lubrication)7), "unknown");
}

/* Each term for a 32006 X at Fr = 2000 N, Fa = 1000 N, n = 573 rpm (the
 * paper's ripple-study speed), nu = 30 mm^2/s (VG 46 near 50 degC), oil
 * bath, fully submerged, computed here from the catalogue formulas.
 * Tolerance 1e-12 relative: same formulas, only the m -> mm and m^2/s ->
 * mm^2/s conversions round differently (a few ulp amplified by exponents
 * <= 2.38).  The literal values (an independent hand/calculator evaluation,
 * 4 significant digits) are checked at 1e-3. */
static void test_hand_computed_terms_32006X(void **state)
{
    (void)state;
    const double fr = 2000.0, fa = 1000.0, n = 573.0, nu = 30.0;
    const double dm = 0.5 * (D_IN + D_OUT);

    const double g_rr = R1 * pow(dm, 2.38) * pow(fr + R2 * Y_FAC * fa, 0.31);
    const double g_sl = S1 * pow(dm, 0.82) * (fr + S2 * Y_FAC * fa);
    const double m_rr = g_rr * pow(nu * n, 0.6);
    const double phi_ish = 1.0 / (1.0 + 1.84e-9 * pow(n * dm, 1.28) * pow(nu, 0.64));
    const double phi_rs =
        exp(-3e-8 * nu * n * (D_IN + D_OUT) * sqrt(6.0 / (2.0 * (D_OUT - D_IN))));
    const double phi_bl = exp(-2.6e-8 * pow(n * nu, 1.4) * dm);
    const double mu_sl = phi_bl * 0.15 + (1.0 - phi_bl) * 0.002;
    const double k_roll = 0.7 * 6.0 * (D_IN + D_OUT) / (D_OUT - D_IN) * 1e-12;
    const double vm = cb_bearing_drag_factor_vm(1.2); /* the fit is tested separately */
    const double m_drag = 10.0 * vm * k_roll * WIDTH * pow(dm, 4.0) * n * n;

    cb_bearing_params p;
    cb_bearing_params_default(&p);
    const cb_bearing_moment m = eval_ok(&p, fr, fa, n, nu);

    assert_rel(m.g_rr, g_rr, 1e-12);
    assert_rel(m.g_sl, g_sl, 1e-12);
    assert_rel(m.phi_ish, phi_ish, 1e-12);
    assert_rel(m.phi_rs, phi_rs, 1e-12);
    assert_rel(m.phi_bl, phi_bl, 1e-12);
    assert_rel(m.mu_sl, mu_sl, 1e-12);
    assert_rel(m.rolling_nm, phi_ish * phi_rs * m_rr * 1e-3, 1e-12);
    assert_rel(m.sliding_nm, g_sl * mu_sl * 1e-3, 1e-12);
    assert_rel(m.drag_nm, m_drag * 1e-3, 1e-12);
    assert_true(m.seal_nm == 0.0);
    assert_rel(m.total_nm, m.rolling_nm + m.sliding_nm + m.drag_nm + m.seal_nm, 1e-15);

    /* Literal values (N*mm): G_rr 0.3678, G_sl 1454, M_rr 127.9, phi_ish
     * 0.9934, phi_rs 0.9849, phi_bl 0.3909, rolling 125.1, sliding 87.05,
     * drag 3.641, total 215.8. */
    assert_rel(m.g_rr, 0.3678, 1e-3);
    assert_rel(m.g_sl, 1454.3, 1e-3);
    assert_rel(m.phi_ish, 0.9934, 1e-3);
    assert_rel(m.phi_rs, 0.9849, 1e-3);
    assert_rel(m.phi_bl, 0.3909, 1e-3);
    assert_rel(m.rolling_nm, 0.1251, 1e-3);
    assert_rel(m.sliding_nm, 0.08705, 1e-3);
    assert_rel(m.drag_nm, 0.003641, 1e-3);
    assert_rel(m.total_nm, 0.2158, 1e-3);
}

/* Grease and oil-air use K_rs = 6e-8 (twice the oil value), so ln(phi_rs)
 * doubles; they have no oil-bath drag term; oil jet has the oil K_rs and no
 * drag either.  Tolerance 1e-12: identical formulas. */
static void test_lubrication_selects_krs_and_drag(void **state)
{
    (void)state;
    cb_bearing_params p;
    cb_bearing_params_default(&p);
    const cb_bearing_moment bath = eval_ok(&p, 2000.0, 500.0, 1500.0, 20.0);
    p.lubrication = CB_LUB_OIL_JET;
    const cb_bearing_moment jet = eval_ok(&p, 2000.0, 500.0, 1500.0, 20.0);
    p.lubrication = CB_LUB_GREASE;
    const cb_bearing_moment grease = eval_ok(&p, 2000.0, 500.0, 1500.0, 20.0);
    p.lubrication = CB_LUB_OIL_AIR;
    const cb_bearing_moment oil_air = eval_ok(&p, 2000.0, 500.0, 1500.0, 20.0);

    assert_true(bath.drag_nm > 0.0);
    assert_true(jet.drag_nm == 0.0 && grease.drag_nm == 0.0 && oil_air.drag_nm == 0.0);
    assert_rel(jet.phi_rs, bath.phi_rs, 1e-12);
    assert_rel(log(grease.phi_rs), 2.0 * log(bath.phi_rs), 1e-12);
    assert_rel(oil_air.phi_rs, grease.phi_rs, 1e-12);
    assert_true(grease.rolling_nm < bath.rolling_nm);
}

/* phi_ish, phi_rs, phi_bl lie in (0, 1], equal 1 at n = 0, and fall
 * strictly as speed or viscosity rises (their exponents are positive).
 * Exact comparisons: strict monotonicity of the evaluated values. */
static void test_phi_factors_in_unit_interval_and_falling(void **state)
{
    (void)state;
    cb_bearing_params p;
    cb_bearing_params_default(&p);
    const double speeds[] = {10.0, 100.0, 573.0, 1500.0, 3000.0};
    const double nus[] = {5.0, 10.0, 30.0, 100.0, 460.0};
    const size_t ns = sizeof speeds / sizeof speeds[0], nn = sizeof nus / sizeof nus[0];

    for (size_t j = 0; j < nn; j++) {
        const cb_bearing_moment m0 = eval_ok(&p, 2000.0, 500.0, 0.0, nus[j]);
        assert_true(m0.phi_ish == 1.0 && m0.phi_rs == 1.0 && m0.phi_bl == 1.0);
    }
    for (size_t i = 0; i < ns; i++) {
        for (size_t j = 0; j < nn; j++) {
            const cb_bearing_moment m = eval_ok(&p, 2000.0, 500.0, speeds[i], nus[j]);
            assert_true(m.phi_ish > 0.0 && m.phi_ish <= 1.0);
            assert_true(m.phi_rs > 0.0 && m.phi_rs <= 1.0);
            assert_true(m.phi_bl > 0.0 && m.phi_bl <= 1.0);
            assert_true(m.mu_sl >= p.mu_ehl && m.mu_sl <= p.mu_boundary);
            if (i + 1 < ns) {
                const cb_bearing_moment f = eval_ok(&p, 2000.0, 500.0, speeds[i + 1], nus[j]);
                assert_true(f.phi_ish < m.phi_ish);
                assert_true(f.phi_rs < m.phi_rs);
                assert_true(f.phi_bl < m.phi_bl || f.phi_bl == 0.0);
            }
            if (j + 1 < nn) {
                const cb_bearing_moment f = eval_ok(&p, 2000.0, 500.0, speeds[i], nus[j + 1]);
                assert_true(f.phi_ish < m.phi_ish);
                assert_true(f.phi_rs < m.phi_rs);
                assert_true(f.phi_bl < m.phi_bl || f.phi_bl == 0.0);
            }
        }
    }
}

/* Order-of-magnitude check against the catalogue rule of thumb
 * M = 0.5 mu P d with mu = 0.0018 for tapered roller bearings (Roymech,
 * SKF).  The rule holds for P ~ 0.1 C with good lubrication, so the loads
 * are radial-dominated near 0.1 C (C ~ 37 kN for a 30 x 55 x 17 bearing) and
 * Fa/Fr <= e = 0.43, where P = Fr; speeds 300-1500 rpm and nu 10-46 mm^2/s
 * (moderate, full-film to mixed).  The rule ignores speed and viscosity
 * while the detailed model's rolling term grows as (nu n)^0.6 and its
 * sliding term keeps a boundary share at these nu*n, so agreement within a
 * factor 3 either way is what can be asked; the detailed model comes out
 * 1.3-2.5 times the rule here, on the high side as expected. */
static void test_rule_of_thumb_cross_check(void **state)
{
    (void)state;
    cb_bearing_params p;
    cb_bearing_params_default(&p);
    const double loads[][2] = {{3750.0, 0.0}, {4000.0, 500.0}};
    const double speeds[] = {300.0, 573.0, 1000.0, 1500.0};
    const double nus[] = {10.0, 20.0, 30.0, 46.0};
    for (size_t k = 0; k < 2; k++) {
        for (size_t i = 0; i < 4; i++) {
            for (size_t j = 0; j < 4; j++) {
                const double fr = loads[k][0], fa = loads[k][1];
                assert_true(fa / fr <= 0.43);
                const double rule = 0.5 * 0.0018 * fr * p.bore_m;
                const cb_bearing_moment m = eval_ok(&p, fr, fa, speeds[i], nus[j]);
                const double ratio = m.total_nm / rule;
                if (!(ratio > 1.0 / 3.0 && ratio < 3.0))
                    fail_msg("Fr %g Fa %g n %g nu %g: M %g N*m vs rule %g N*m (x%.2f)", fr,
                             fa, speeds[i], nus[j], m.total_nm, rule, ratio);
            }
        }
    }
}

/* More load gives more moment: the rolling and sliding variables rise with
 * Fr and with Fa (positive exponents).  Exact comparisons. */
static void test_more_load_more_moment(void **state)
{
    (void)state;
    cb_bearing_params p;
    cb_bearing_params_default(&p);
    double prev = 0.0;
    for (double fr = 0.0; fr <= 20000.0; fr += 2500.0) {
        const cb_bearing_moment m = eval_ok(&p, fr, 300.0, 573.0, 30.0);
        assert_true(m.total_nm > prev);
        prev = m.total_nm;
    }
    prev = 0.0;
    for (double fa = 0.0; fa <= 10000.0; fa += 1250.0) {
        const cb_bearing_moment m = eval_ok(&p, 1000.0, fa, 573.0, 30.0);
        assert_true(m.total_nm > prev);
        prev = m.total_nm;
    }
}

/* At n = 0 only the boundary sliding moment (mu_sl = mu_bl) and the seal
 * remain; the sign of the speed does not matter (|n|).  Tolerance 1e-12
 * for the sliding value (same formula), exact for the zeros. */
static void test_zero_speed_only_boundary_sliding(void **state)
{
    (void)state;
    cb_bearing_params p;
    cb_bearing_params_default(&p);
    p.seal_moment_nm = 0.05;
    const double fr = 3000.0, fa = 800.0;
    const cb_bearing_moment m = eval_ok(&p, fr, fa, 0.0, 30.0);
    const double dm = 0.5 * (D_IN + D_OUT);
    const double g_sl = S1 * pow(dm, 0.82) * (fr + S2 * Y_FAC * fa);
    assert_true(m.rolling_nm == 0.0);
    assert_true(m.drag_nm == 0.0);
    assert_true(m.mu_sl == p.mu_boundary);
    assert_rel(m.sliding_nm, g_sl * 0.15 * 1e-3, 1e-12);
    assert_rel(m.seal_nm, 0.05, 0.0);
    assert_rel(m.total_nm, m.sliding_nm + 0.05, 1e-15);

    const cb_bearing_moment fwd = eval_ok(&p, fr, fa, 800.0, 30.0);
    const cb_bearing_moment rev = eval_ok(&p, fr, fa, -800.0, 30.0);
    assert_true(fwd.total_nm == rev.total_nm);
    assert_true(fwd.total_nm > m.seal_nm);
}

/* The V_M fit: 0 with no oil, strictly rising up to full submersion
 * (H/dm = 1.2), flat beyond; passes its diagram anchors within the reading
 * accuracy (10 %).  M_drag scales as n^2 (tolerance 1e-12, same formula),
 * does not depend on the direction, and is NaN for impossible geometry. */
static void test_drag_factor_fit_and_drag_scaling(void **state)
{
    (void)state;
    assert_true(cb_bearing_drag_factor_vm(0.0) == 0.0);
    assert_true(cb_bearing_drag_factor_vm(-1.0) == 0.0);
    assert_true(cb_bearing_drag_factor_vm(NAN) == 0.0);
    double prev = 0.0;
    for (double h = 0.05; h <= 1.2 + 1e-9; h += 0.05) {
        const double v = cb_bearing_drag_factor_vm(h);
        assert_true(v > prev);
        prev = v;
    }
    assert_rel(cb_bearing_drag_factor_vm(1.2), 1.4e-3, 1e-12);
    assert_true(cb_bearing_drag_factor_vm(3.0) == cb_bearing_drag_factor_vm(1.2));
    assert_rel(cb_bearing_drag_factor_vm(0.1), 3.6e-4, 0.1);
    assert_rel(cb_bearing_drag_factor_vm(0.5), 1.1e-3, 0.1);
    assert_rel(cb_bearing_drag_factor_vm(1.0), 1.36e-3, 0.1);

    const double m1 = cb_bearing_drag_moment_nmm(30.0, 55.0, 17.0, 1000.0, 20.0, 1.2);
    const double m2 = cb_bearing_drag_moment_nmm(30.0, 55.0, 17.0, 2000.0, 20.0, 1.2);
    const double mr = cb_bearing_drag_moment_nmm(30.0, 55.0, 17.0, -1000.0, 20.0, 1.2);
    assert_true(m1 > 0.0);
    assert_rel(m2, 4.0 * m1, 1e-12);
    assert_true(mr == m1);
    assert_true(cb_bearing_drag_moment_nmm(30.0, 55.0, 17.0, 1000.0, 20.0, 0.0) == 0.0);
    assert_true(isnan(cb_bearing_drag_moment_nmm(55.0, 30.0, 17.0, 1000.0, 20.0, 1.2)));

    /* Lower oil level, less drag, through the full evaluation. */
    cb_bearing_params p;
    cb_bearing_params_default(&p);
    const cb_bearing_moment full = eval_ok(&p, 2000.0, 0.0, 1500.0, 20.0);
    p.oil_level_ratio = 0.2;
    const cb_bearing_moment low = eval_ok(&p, 2000.0, 0.0, 1500.0, 20.0);
    assert_true(low.drag_nm < full.drag_nm && low.drag_nm > 0.0);
    assert_rel(full.drag_nm, m1 * 1e-3 * 2.25, 1e-12);
}

/* A seal moment adds to the total unchanged (tolerance 1e-15: one sum). */
static void test_seal_moment_adds_to_total(void **state)
{
    (void)state;
    cb_bearing_params p;
    cb_bearing_params_default(&p);
    const cb_bearing_moment open = eval_ok(&p, 2000.0, 500.0, 573.0, 30.0);
    p.seal_moment_nm = 0.1;
    const cb_bearing_moment sealed = eval_ok(&p, 2000.0, 500.0, 573.0, 30.0);
    assert_rel(sealed.total_nm - open.total_nm, 0.1, 1e-12);
    assert_true(sealed.seal_nm == 0.1);
}

static cb_status check_with(cb_bearing_params p, cb_error *err)
{
    cb_error_clear(err);
    return cb_bearing_params_check(&p, err);
}

/* Impossible geometry (D <= d) is CB_ERR_GEOMETRY; out-of-range values are
 * CB_ERR_RANGE; each message names the parameter and its value in
 * engineering units. */
static void test_bad_geometry_and_ranges_rejected(void **state)
{
    (void)state;
    cb_bearing_params p0;
    cb_bearing_params_default(&p0);
    cb_bearing_params p;
    cb_error err = {0};

    p = p0;
    p.outer_m = 0.020;
    assert_int_equal(check_with(p, &err), CB_ERR_GEOMETRY);
    assert_contains(err.message, "outer diameter D 20 mm must exceed bore d 30 mm");
    p.outer_m = p.bore_m;
    assert_int_equal(check_with(p, &err), CB_ERR_GEOMETRY);

    p = p0;
    p.bore_m = 0.0;
    assert_int_equal(check_with(p, &err), CB_ERR_RANGE);
    assert_contains(err.message, "bore d 0 mm");
    p.bore_m = NAN;
    assert_int_equal(check_with(p, &err), CB_ERR_RANGE);
    assert_contains(err.message, "bore d");
    p.bore_m = 30.0; /* mm passed as m */
    assert_int_equal(check_with(p, &err), CB_ERR_RANGE);
    assert_contains(err.message, "bore d 30000 mm");

    p = p0;
    p.width_m = -0.017;
    assert_int_equal(check_with(p, &err), CB_ERR_RANGE);
    assert_contains(err.message, "width B -17 mm");

    p = p0;
    p.axial_factor_y = 0.0;
    assert_int_equal(check_with(p, &err), CB_ERR_RANGE);
    assert_contains(err.message, "axial load factor Y 0");

    p = p0;
    p.mu_boundary = -0.1;
    assert_int_equal(check_with(p, &err), CB_ERR_RANGE);
    assert_contains(err.message, "mu_bl -0.1");

    p = p0;
    p.oil_level_ratio = -0.5;
    assert_int_equal(check_with(p, &err), CB_ERR_RANGE);
    assert_contains(err.message, "oil level H/dm -0.5");

    p = p0;
    p.seal_moment_nm = -1.0;
    assert_int_equal(check_with(p, &err), CB_ERR_RANGE);
    assert_contains(err.message, "seal moment -1 N*m");

    p = p0;
    p.lubrication = (cb_lubrication)9;
    assert_int_equal(check_with(p, &err), CB_ERR_INPUT);
    assert_contains(err.message, "lubrication 9");

    p = p0;
    memset(p.series, 'X', sizeof p.series);
    assert_int_equal(check_with(p, &err), CB_ERR_INPUT);
    assert_contains(err.message, "not terminated");

    assert_int_equal(cb_bearing_params_check(NULL, &err), CB_ERR_INPUT);
}

/* Negative loads and non-positive viscosity are CB_ERR_RANGE with the
 * parameter named; the function works without an error struct. */
static void test_bad_operating_point_rejected(void **state)
{
    (void)state;
    cb_bearing_params p;
    cb_bearing_params_default(&p);
    cb_bearing_moment m;
    cb_error err = {0};

    assert_int_equal(cb_bearing_moment_eval(&p, -100.0, 0.0, 500.0, 30e-6, &m, &err),
                     CB_ERR_RANGE);
    assert_contains(err.message, "radial load Fr -100 N");
    assert_int_equal(cb_bearing_moment_eval(&p, 100.0, -5.0, 500.0, 30e-6, &m, &err),
                     CB_ERR_RANGE);
    assert_contains(err.message, "axial load Fa -5 N");
    assert_int_equal(cb_bearing_moment_eval(&p, 100.0, 0.0, 500.0, -30e-6, &m, &err),
                     CB_ERR_RANGE);
    assert_contains(err.message, "viscosity nu -30 mm^2/s");
    assert_int_equal(cb_bearing_moment_eval(&p, 100.0, 0.0, 500.0, 0.0, &m, &err),
                     CB_ERR_RANGE);
    assert_contains(err.message, "viscosity nu 0 mm^2/s");
    assert_int_equal(cb_bearing_moment_eval(&p, 100.0, 0.0, 500.0, 30.0, &m, &err),
                     CB_ERR_RANGE); /* mm^2/s passed as m^2/s */
    assert_contains(err.message, "viscosity");
    assert_int_equal(cb_bearing_moment_eval(&p, 100.0, 0.0, INFINITY, 30e-6, &m, &err),
                     CB_ERR_RANGE);
    assert_contains(err.message, "speed n");
    assert_int_equal(cb_bearing_moment_eval(&p, NAN, 0.0, 500.0, 30e-6, &m, NULL),
                     CB_ERR_RANGE);
    assert_int_equal(cb_bearing_moment_eval(&p, 100.0, 0.0, 500.0, 30e-6, NULL, &err),
                     CB_ERR_INPUT);

    p.outer_m = 0.025;
    assert_int_equal(cb_bearing_moment_eval(&p, 100.0, 0.0, 500.0, 30e-6, &m, &err),
                     CB_ERR_GEOMETRY);
    assert_contains(err.message, "outer diameter D 25 mm");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_defaults_are_32006X_and_valid),
        cmocka_unit_test(test_every_series_found_with_its_constants),
        cmocka_unit_test(test_unknown_series_rejected_with_message),
        cmocka_unit_test(test_lubrication_names_parse_and_reject),
        cmocka_unit_test(test_hand_computed_terms_32006X),
        cmocka_unit_test(test_lubrication_selects_krs_and_drag),
        cmocka_unit_test(test_phi_factors_in_unit_interval_and_falling),
        cmocka_unit_test(test_rule_of_thumb_cross_check),
        cmocka_unit_test(test_more_load_more_moment),
        cmocka_unit_test(test_zero_speed_only_boundary_sliding),
        cmocka_unit_test(test_drag_factor_fit_and_drag_scaling),
        cmocka_unit_test(test_seal_moment_adds_to_total),
        cmocka_unit_test(test_bad_geometry_and_ranges_rejected),
        cmocka_unit_test(test_bad_operating_point_rejected),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
