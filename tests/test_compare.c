/* camboost: tests of the bench comparison (src/compare.c; paper §4.4,
 * table 1, eq. 15).
 *
 * Each test is named for the fact it checks. The synthetic bench files are
 * made from the solver's own outputs at the same inputs, so the comparison
 * is exact up to the decimal round trip of the CSV (%.17g: 1 ulp, 1e-14 %);
 * the tolerance 1e-6 % is far above that and far below any error a real
 * bench would show. Reading errors are checked by status and by the
 * message, which must name the file's line. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include <math.h>
#include <omp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "camboost/units.h"
#include "camboost/camboost.h"
#include "camboost/compare.h"
#include "camboost/fluid.h"
#include "camboost/point.h"
#include "testkit.h"

#define TOL_PCT 1e-6

static cb_model *model;

static int setup(void **state)
{
    (void)state;
    return testkit_reference_model(1.0 * CB_DEG, &model);
}

static int teardown(void **state)
{
    (void)state;
    cb_model_free(model);
    return 0;
}

static void assert_abs(double got, double want, double tol, const char *what)
{
    if (!(fabs(got - want) <= tol))
        fail_msg("%s: got %.17g, want %.17g (absolute tolerance %g)", what, got, want, tol);
}

static void assert_contains(const char *text, const char *part)
{
    if (!strstr(text, part))
        fail_msg("'%s' does not contain '%s'", text, part);
}

/* A temporary file holding text; the path is returned in path (caller
 * removes it). */
static void write_temp(char *path, size_t n, const char *text)
{
    snprintf(path, n, "%s/cb_test_compare_XXXXXX", getenv("TMPDIR") ? getenv("TMPDIR") : "/tmp");
    int fd = mkstemp(path);
    assert_true(fd >= 0);
    FILE *f = fdopen(fd, "w");
    assert_non_null(f);
    fputs(text, f);
    assert_int_equal(fclose(f), 0);
}

typedef struct cond {
    double p1_bar, q1_lpm, p3_bar, temp_c;
} cond;

/* A spread of bench conditions: different p1, Q1, p3 and temperatures. */
static const cond conds[] = {
    {100, 5, 20, 50}, {150, 20, 20, 50}, {180, 35, 20, 50},
    {120, 12, 15, 40}, {160, 25, 25, 60}, {140, 8, 20, 30},
};
#define NCONDS (sizeof conds / sizeof conds[0])

static void solve(const cond *c, cb_point *p)
{
    cb_conditions k;
    cb_conditions_default(&k);
    k.form = CB_FORM_P1_Q1;
    k.p1 = c->p1_bar * CB_BAR;
    k.q1 = c->q1_lpm * CB_LPM;
    k.p3 = c->p3_bar * CB_BAR;
    k.temp = (c->temp_c + CB_ZERO_CELSIUS_K);
    cb_error err;
    assert_int_equal(cb_point_solve(model, &k, p, NULL, &err), CB_OK);
    assert_int_equal(p->status, CB_POINT_OK);
}

/* A bench file whose "measured" outlet is the solver's at the same inputs,
 * divided by (1 + e/100) so that eq. 15 gives exactly e. */
static void bench_text(char *text, size_t n, const double *ep, const double *eq)
{
    size_t len = (size_t)snprintf(text, n,
                                  "# synthetic bench file (test_compare.c)\n"
                                  "p1_bar,q1_lpm,p3_bar,temp_c,p2_bar,q2_lpm\n");
    for (size_t i = 0; i < NCONDS; i++) {
        cb_point p;
        solve(&conds[i], &p);
        const double fp = 1.0 + (ep ? ep[i] : 0.0) / 100.0;
        const double fq = 1.0 + (eq ? eq[i] : 0.0) / 100.0;
        len += (size_t)snprintf(text + len, n - len, "%.17g,%.17g,%.17g,%.17g,%.17g,%.17g\n",
                                conds[i].p1_bar, conds[i].q1_lpm, conds[i].p3_bar, conds[i].temp_c,
                                p.p2 / CB_BAR / fp, p.q2 / CB_LPM / fq);
    }
}

static void write_bench(char *path, size_t n, const double *ep, const double *eq)
{
    char text[8192];
    bench_text(text, sizeof text, ep, eq);
    write_temp(path, n, text);
}

/* The bench file text (a temporary file, removed), loaded and compared. */
static void run_text(const char *text, cb_bench *b, cb_compare *r)
{
    char path[256];
    write_temp(path, sizeof path, text);
    cb_error err;
    cb_status st = cb_bench_load(model, path, 0, b, &err);
    remove(path);
    if (st != CB_OK)
        fail_msg("load: %s", err.message);
    st = cb_compare_run(model, b, CB_LOSS_ALL, NULL, NULL, r, &err);
    if (st != CB_OK)
        fail_msg("run: %s", err.message);
}

/* write_bench's file with the errors ep, eq (NULL: none), loaded and
 * compared. */
static void run_bench(const double *ep, const double *eq, cb_bench *b, cb_compare *r)
{
    char text[8192];
    bench_text(text, sizeof text, ep, eq);
    run_text(text, b, r);
}

/* The solver's own outputs, fed back as measurements, compare at 0 % for
 * pressure and flow: the comparison simulates each point at its measured
 * inputs with the forward form (p1, Q1 -> p2, Q2), as the paper does. */
static void test_solver_outputs_compare_at_zero_error(void **state)
{
    (void)state;
    cb_bench b;
    cb_compare r;
    run_bench(NULL, NULL, &b, &r);
    assert_int_equal(b.n, NCONDS);
    assert_int_equal(r.nincluded, NCONDS);
    for (int i = 0; i < r.n; i++) {
        assert_true(r.points[i].included);
        assert_int_equal(r.points[i].measured.line, i + 3); /* comment + header */
        assert_abs(r.points[i].pressure_error_pct, 0.0, TOL_PCT, "pressure error");
        assert_abs(r.points[i].flow_error_pct, 0.0, TOL_PCT, "flow error");
    }
    assert_abs(r.pressure.min, 0.0, TOL_PCT, "pressure min");
    assert_abs(r.pressure.max, 0.0, TOL_PCT, "pressure max");
    assert_abs(r.pressure.mean, 0.0, TOL_PCT, "pressure mean");
    assert_abs(r.flow.mean, 0.0, TOL_PCT, "flow mean");
    cb_compare_free(&r);
    cb_bench_free(&b);
}

/* Measured p2 made 2 % lower than the simulated one (p2_exp = p2_sim/1.02)
 * gives exactly +2 % by eq. 15 at every point, and the flow stays at 0. */
static void test_known_perturbation_gives_exact_error(void **state)
{
    (void)state;
    double ep[NCONDS], eq[NCONDS];
    for (size_t i = 0; i < NCONDS; i++) {
        ep[i] = 2.0;
        eq[i] = 0.0;
    }
    cb_bench b;
    cb_compare r;
    run_bench(ep, eq, &b, &r);
    for (int i = 0; i < r.n; i++) {
        assert_abs(r.points[i].pressure_error_pct, 2.0, TOL_PCT, "pressure error");
        assert_abs(r.points[i].flow_error_pct, 0.0, TOL_PCT, "flow error");
    }
    assert_abs(r.pressure.min, 2.0, TOL_PCT, "min");
    assert_abs(r.pressure.max, 2.0, TOL_PCT, "max");
    assert_abs(r.pressure.mean, 2.0, TOL_PCT, "mean");
    cb_compare_free(&r);
    cb_bench_free(&b);
}

/* Table 1's rows: min, max and the arithmetic mean of the signed errors
 * (both signs, so the mean is not the mean magnitude). */
static void test_min_max_mean_of_signed_errors(void **state)
{
    (void)state;
    const double ep[NCONDS] = {-8.64, 6.62, -1.0, 3.0, -2.5, 0.5};
    const double eq[NCONDS] = {-3.13, 1.32, 0.0, -0.5, 0.25, -1.0};
    double mp = 0.0, mq = 0.0;
    for (size_t i = 0; i < NCONDS; i++) {
        mp += ep[i] / NCONDS;
        mq += eq[i] / NCONDS;
    }
    cb_bench b;
    cb_compare r;
    run_bench(ep, eq, &b, &r);
    assert_int_equal(r.pressure.n, NCONDS);
    assert_abs(r.pressure.min, -8.64, TOL_PCT, "pressure min");
    assert_abs(r.pressure.max, 6.62, TOL_PCT, "pressure max");
    assert_abs(r.pressure.mean, mp, TOL_PCT, "pressure mean");
    assert_abs(r.flow.min, -3.13, TOL_PCT, "flow min");
    assert_abs(r.flow.max, 1.32, TOL_PCT, "flow max");
    assert_abs(r.flow.mean, mq, TOL_PCT, "flow mean");
    for (size_t i = 0; i < NCONDS; i++) {
        assert_abs(r.points[i].pressure_error_pct, ep[i], TOL_PCT, "pressure error");
        assert_abs(r.points[i].flow_error_pct, eq[i], TOL_PCT, "flow error");
    }
    cb_compare_free(&r);
    cb_bench_free(&b);

    /* the statistics helper itself: NaN entries are not points */
    const double x[] = {1.0, NAN, -4.0, 6.0};
    cb_compare_stats s;
    cb_compare_stats_compute(x, 4, &s);
    assert_int_equal(s.n, 3);
    assert_abs(s.min, -4.0, 0.0, "min");
    assert_abs(s.max, 6.0, 0.0, "max");
    assert_abs(s.mean, 1.0, 1e-15, "mean");
    cb_compare_stats_compute(x + 1, 1, &s);
    assert_int_equal(s.n, 0);
    assert_true(isnan(s.min) && isnan(s.max) && isnan(s.mean));
    /* eq. 15 by hand: 100 (sim - exp) / exp */
    assert_abs(cb_compare_error_pct(102.0, 100.0), 2.0, 1e-12, "eq. 15");
    assert_abs(cb_compare_error_pct(97.0, 100.0), -3.0, 1e-12, "eq. 15");
    assert_true(isnan(cb_compare_error_pct(1.0, 0.0)));
}

/* Columns are found by name in any order; unknown columns (even text) are
 * ignored; absent p3_bar / temp_c columns and empty fields take the
 * defaults 20 bar and 50 degC (paper §4). */
static void test_columns_any_order_extras_ignored_defaults(void **state)
{
    (void)state;
    const cond c0 = {150, 20, CB_BENCH_P3_DEFAULT_BAR, CB_BENCH_TEMP_DEFAULT_C};
    const cond c1 = {120, 12, 15, CB_BENCH_TEMP_DEFAULT_C};
    const cond c2 = {140, 8, CB_BENCH_P3_DEFAULT_BAR, 30};
    cb_point p0, p1, p2;
    solve(&c0, &p0);
    solve(&c1, &p1);
    solve(&c2, &p2);
    char text[2048];
    /* no p3_bar and no temp_c column at all */
    snprintf(text, sizeof text,
             "q2_lpm,operator,p2_bar,point,q1_lpm,p1_bar\n"
             "%.17g,anne,%.17g,1,20,150\n",
             p0.q2 / CB_LPM, p0.p2 / CB_BAR);
    cb_bench b;
    cb_compare r;
    run_text(text, &b, &r);
    assert_int_equal(b.n, 1);
    assert_abs(b.points[0].p3, 20.0 * CB_BAR, 0.0, "p3 default");
    assert_abs(b.points[0].temp, (50.0 + CB_ZERO_CELSIUS_K), 0.0, "temperature default");
    assert_abs(r.points[0].pressure_error_pct, 0.0, TOL_PCT, "pressure error");
    assert_abs(r.points[0].flow_error_pct, 0.0, TOL_PCT, "flow error");
    cb_compare_free(&r);
    cb_bench_free(&b);

    /* the columns present, some fields empty */
    snprintf(text, sizeof text,
             "temp_c,p2_bar,extra,q1_lpm,p3_bar,p1_bar,q2_lpm\n"
             ",%.17g,9,20,,150,%.17g\n"
             ",%.17g,9,12,15,120,%.17g\n"
             "30,%.17g,9,8,,140,%.17g\n",
             p0.p2 / CB_BAR, p0.q2 / CB_LPM, p1.p2 / CB_BAR, p1.q2 / CB_LPM, p2.p2 / CB_BAR, p2.q2 / CB_LPM);
    run_text(text, &b, &r);
    assert_int_equal(b.n, 3);
    assert_abs(b.points[0].p3, 20.0 * CB_BAR, 0.0, "empty p3 field");
    assert_abs(b.points[0].temp, (50.0 + CB_ZERO_CELSIUS_K), 0.0, "empty temperature field");
    assert_abs(b.points[1].p3, 15.0 * CB_BAR, 0.0, "given p3");
    assert_abs(b.points[2].temp, (30.0 + CB_ZERO_CELSIUS_K), 1e-12, "given temperature");
    for (size_t i = 0; i < 3; i++) {
        assert_abs(r.points[i].pressure_error_pct, 0.0, TOL_PCT, "pressure error");
        assert_abs(r.points[i].flow_error_pct, 0.0, TOL_PCT, "flow error");
    }
    cb_compare_free(&r);
    cb_bench_free(&b);
}

/* A malformed row (non-numeric, missing required value) is an error naming
 * the file's line; with skip_bad it is left out and listed with its line,
 * and the other rows are compared. */
static void test_malformed_row_named_by_line_or_skipped(void **state)
{
    (void)state;
    char path[256];
    write_temp(path, sizeof path,
               "# bench\n"
               "p1_bar,q1_lpm,p2_bar,q2_lpm\n"
               "150,20,340,5.9\n"
               "150,abc,340,5.9\n"
               "\n"
               "150,20,,5.9\n"
               "120,10,270,2.9\n");
    cb_bench b;
    cb_error err;
    assert_int_equal(cb_bench_load(model, path, 0, &b, &err), CB_ERR_SYNTAX);
    char want[300];
    snprintf(want, sizeof want, "%s:4:", path);
    assert_contains(err.message, want);
    assert_contains(err.message, "abc");
    assert_contains(err.message, "q1_lpm");
    assert_contains(err.message, "1 more bad row");
    assert_int_equal(b.n, 0);
    assert_null(b.points);

    assert_int_equal(cb_bench_load(model, path, 1, &b, &err), CB_OK);
    assert_int_equal(b.n, 2);
    assert_int_equal(b.points[0].line, 3);
    assert_int_equal(b.points[1].line, 7);
    assert_int_equal(b.nskipped, 2);
    assert_int_equal(b.skipped[0].line, 4);
    assert_int_equal(b.skipped[1].line, 6);
    assert_contains(b.skipped[1].message, "p2_bar");
    snprintf(want, sizeof want, "%s:6:", path);
    assert_contains(b.skipped[1].message, want);
    cb_bench_free(&b);
    remove(path);
}

/* Values out of range are reported like malformed rows, with the line and
 * the column in the CSV's units: negative flow, p1 <= p3, a temperature
 * outside the fluid model's range, a non-positive measured outlet (eq. 15
 * divides by it). Without skip_bad the first bad row in file order is the
 * one named, whether malformed or out of range. */
static void test_out_of_range_rows_named_by_line(void **state)
{
    (void)state;
    char path[256];
    write_temp(path, sizeof path,
               "p1_bar,q1_lpm,p3_bar,temp_c,p2_bar,q2_lpm\n"
               "150,20,20,50,340,5.9\n"
               "150,-3,20,50,340,5.9\n"
               "18,10,20,50,340,5.9\n"
               "150,x,20,50,340,5.9\n"
               "150,20,20,200,340,5.9\n"
               "150,20,20,50,0,5.9\n");
    cb_bench b;
    cb_error err;
    assert_int_equal(cb_bench_load(model, path, 0, &b, &err), CB_ERR_SYNTAX);
    char want[300];
    snprintf(want, sizeof want, "%s:3: q1_lpm -3", path);
    assert_contains(err.message, want);

    assert_int_equal(cb_bench_load(model, path, 1, &b, &err), CB_OK);
    assert_int_equal(b.n, 1);
    assert_int_equal(b.nskipped, 5);
    const char *parts[5] = {"q1_lpm -3", "p1_bar 18 must be above p3_bar 20", "'x'",
                            "temp_c 200 is outside the fluid model's range", "p2_bar 0"};
    for (size_t i = 0; i < 5; i++) {
        assert_int_equal(b.skipped[i].line, i + 3);
        snprintf(want, sizeof want, "%s:%zu:", path, i + 3);
        assert_contains(b.skipped[i].message, want);
        assert_contains(b.skipped[i].message, parts[i]);
    }
    cb_bench_free(&b);
    remove(path);

    /* every row bad: an error even with skip_bad */
    write_temp(path, sizeof path, "p1_bar,q1_lpm,p2_bar,q2_lpm\n150,-1,340,5\n");
    assert_int_equal(cb_bench_load(model, path, 1, &b, &err), CB_ERR_INPUT);
    assert_contains(err.message, "no bench point");
    remove(path);
    /* a required column missing from the header */
    write_temp(path, sizeof path, "p1_bar,q1_lpm,p2_bar\n150,20,340\n");
    assert_int_not_equal(cb_bench_load(model, path, 1, &b, &err), CB_OK);
    assert_contains(err.message, "q2_lpm");
    remove(path);
}

/* A point the model cannot operate (400 bar, 0.1 L/min: leakage takes the
 * whole feed) is kept with its status but left out of the statistics,
 * which are those of the other points. */
static void test_inoperable_point_excluded_from_statistics(void **state)
{
    (void)state;
    cb_point p0;
    solve(&conds[1], &p0);
    char text[1024];
    snprintf(text, sizeof text,
             "p1_bar,q1_lpm,p2_bar,q2_lpm\n"
             "%.17g,%.17g,%.17g,%.17g\n"
             "400,0.1,800,0.05\n",
             conds[1].p1_bar, conds[1].q1_lpm, p0.p2 / CB_BAR / 1.03, p0.q2 / CB_LPM / 0.99);
    cb_bench b;
    cb_compare r;
    run_text(text, &b, &r);
    assert_int_equal(r.n, 2);
    assert_int_equal(r.nincluded, 1);
    assert_int_equal(r.points[1].status, CB_POINT_INOPERABLE);
    assert_false(r.points[1].included);
    assert_true(isnan(r.points[1].pressure_error_pct));
    assert_true(r.points[1].reason[0] != '\0');
    assert_int_equal(r.pressure.n, 1);
    assert_abs(r.pressure.mean, 3.0, TOL_PCT, "pressure mean of the included point");
    assert_abs(r.flow.mean, -1.0, TOL_PCT, "flow mean of the included point");
    cb_compare_free(&r);
    cb_bench_free(&b);
}

/* The points are solved in parallel; the result is the same, bit for bit,
 * on one thread and on several (each point is independent). */
static void test_result_independent_of_thread_count(void **state)
{
    (void)state;
    const double ep[NCONDS] = {1, -2, 3, -4, 5, -6};
    char path[256];
    write_bench(path, sizeof path, ep, NULL);
    cb_bench b;
    cb_error err;
    assert_int_equal(cb_bench_load(model, path, 0, &b, &err), CB_OK);
    remove(path);
    cb_compare r1, r4;
    const int saved = omp_get_max_threads();
    omp_set_num_threads(1);
    assert_int_equal(cb_compare_run(model, &b, CB_LOSS_ALL, NULL, NULL, &r1, &err), CB_OK);
    omp_set_num_threads(4);
    assert_int_equal(cb_compare_run(model, &b, CB_LOSS_ALL, NULL, NULL, &r4, &err), CB_OK);
    omp_set_num_threads(saved);
    for (size_t i = 0; i < b.n; i++) {
        assert_true(r1.points[i].p2_sim == r4.points[i].p2_sim);
        assert_true(r1.points[i].q2_sim == r4.points[i].q2_sim);
    }
    assert_true(r1.pressure.mean == r4.pressure.mean);
    cb_compare_free(&r1);
    cb_compare_free(&r4);
    cb_bench_free(&b);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_solver_outputs_compare_at_zero_error),
        cmocka_unit_test(test_known_perturbation_gives_exact_error),
        cmocka_unit_test(test_min_max_mean_of_signed_errors),
        cmocka_unit_test(test_columns_any_order_extras_ignored_defaults),
        cmocka_unit_test(test_malformed_row_named_by_line_or_skipped),
        cmocka_unit_test(test_out_of_range_rows_named_by_line),
        cmocka_unit_test(test_inoperable_point_excluded_from_statistics),
        cmocka_unit_test(test_result_independent_of_thread_count),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
