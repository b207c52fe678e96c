/* camboost: tests of the bench comparison as a study and of its files
 * (cb_compare_study, cb_compare_write, field tables "compare_point" and
 * "compare"; paper §4.4, figs. 19-20, table 1).
 *
 * The bench files are made from the solver's own outputs at the same
 * inputs with known perturbations, so the errors compare.csv must hold are
 * known without the comparison code: e% on p2 when p2_exp = p2_sim / (1 +
 * e/100). The CSV writes errors with 4 decimals, hence the 1e-4 %
 * tolerance. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include <ctype.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "camboost/camboost.h"
#include "camboost/compare.h"
#include "camboost/fields.h"
#include "camboost/output.h"
#include "camboost/units.h"
#include "testkit.h"

static cb_model *model;
static char tmpdir[256];

typedef struct cond {
    double p1_bar, q1_lpm, ep, eq; /* inputs and the errors to get, % */
} cond;

static const cond conds[] = {
    {150, 20, 2.0, 0.5},
    {180, 35, -3.0, -1.0},
    {120, 10, 1.5, 0.0},
};
#define NCONDS ((int)(sizeof conds / sizeof conds[0]))

static int setup(void **state)
{
    (void)state;
    if (testkit_reference_model(2.0 * CB_DEG, &model) != 0)
        return -1;
    return testkit_scratch(tmpdir, sizeof tmpdir, "cb_test_compare_write");
}

static int teardown(void **state)
{
    (void)state;
    cb_model_free(model);
    testkit_remove_tree(tmpdir);
    return 0;
}

/* The bench file: header on line 1, the three solver points perturbed
 * (lines 2-4), a malformed row (line 5) and an inoperable point (line 6,
 * 400 bar at 0.1 L/min: leakage takes the whole feed). */
static void write_bench(const char *path)
{
    FILE *f = fopen(path, "w");
    assert_non_null(f);
    fprintf(f, "p1_bar,q1_lpm,p2_bar,q2_lpm\n");
    for (int i = 0; i < NCONDS; i++) {
        cb_conditions c;
        cb_conditions_default(&c);
        c.p1 = conds[i].p1_bar * CB_BAR;
        c.q1 = conds[i].q1_lpm * CB_LPM;
        cb_point p;
        assert_int_equal(cb_point_solve(model, &c, &p, NULL, NULL), CB_OK);
        assert_int_equal(p.status, CB_POINT_OK);
        fprintf(f, "%.17g,%.17g,%.17g,%.17g\n", conds[i].p1_bar, conds[i].q1_lpm,
                p.p2 / CB_BAR / (1.0 + conds[i].ep / 100.0),
                p.q2 / CB_LPM / (1.0 + conds[i].eq / 100.0));
    }
    fprintf(f, "150,twenty,340,5.9\n400,0.1,800,0.05\n");
    assert_int_equal(fclose(f), 0);
}

static void study(const char *bench, int threads, cb_compare *r)
{
    cb_compare_settings s;
    cb_compare_settings_default(&s);
    s.measured = bench;
    s.skip_bad = 1;
    s.threads = threads;
    cb_error err;
    if (cb_compare_study(model, &s, NULL, r, &err) != CB_OK)
        fail_msg("study: %s", err.message);
}

/* Field i (0-based) of a CSV line, into buf. */
static void csv_field(const char *line, int i, char *buf, size_t n)
{
    for (; i > 0 && line; i--) {
        line = strchr(line, ',');
        if (line)
            line++;
    }
    assert_non_null(line);
    size_t len = strcspn(line, ",\n");
    assert_true(len < n);
    memcpy(buf, line, len);
    buf[len] = '\0';
}

static int column(const char *header, const char *name)
{
    char buf[64];
    for (int i = 0; i < 40; i++) {
        csv_field(header, i, buf, sizeof buf);
        if (strcmp(buf, name) == 0)
            return i;
    }
    fail_msg("no column %s in %s", name, header);
    return -1;
}

/* compare.csv: the documented header, one row per bench point in file
 * order with its line, the known errors, and empty simulated fields with
 * the status for the point the model cannot operate. Without pictures
 * only compare.csv is written and reported. */
static void test_csv_holds_known_errors_and_excluded_point(void **state)
{
    (void)state;
    char bench[400], dir[400], path[500];
    snprintf(bench, sizeof bench, "%s/bench1.csv", tmpdir);
    snprintf(dir, sizeof dir, "%s/out1/sub", tmpdir);
    write_bench(bench);
    cb_compare r;
    study(bench, 0, &r);
    assert_int_equal(r.n, NCONDS + 1);
    cb_write_options o;
    cb_write_options_default(&o);
    o.plots = 0;
    cb_write_report rep;
    cb_error err;
    assert_int_equal(cb_compare_write(&r, dir, &o, &rep, &err), CB_OK);
    assert_int_equal(rep.nfiles, 1);
    assert_string_equal(rep.files[0], "compare.csv");
    assert_false(testkit_exists(dir, "compare_pressure.gp"));
    snprintf(path, sizeof path, "%s/compare.csv", dir);
    char *csv = testkit_slurp(NULL, path);
    assert_non_null(csv);
    assert_null(strstr(csv, "nan"));
    assert_null(strstr(csv, "inf"));
    const char *want = "line,p1_bar,q1_lpm,p3_bar,temp_c,p2_measured_bar,q2_measured_lpm,"
                       "p2_simulated_bar,q2_simulated_lpm,pressure_error_pct,flow_error_pct,"
                       "speed_rpm,status,outside_fit_range\n";
    assert_memory_equal(csv, want, strlen(want));
    const int cl = column(csv, "line"), cp = column(csv, "pressure_error_pct"),
              cq = column(csv, "flow_error_pct"), cs = column(csv, "status"),
              c2 = column(csv, "p2_simulated_bar"), ct = column(csv, "temp_c");
    const char *row = strchr(csv, '\n') + 1;
    char buf[64];
    for (int i = 0; i < NCONDS + 1; i++, row = strchr(row, '\n') + 1) {
        assert_true(row[0] != '\0');
        csv_field(row, cl, buf, sizeof buf);
        assert_int_equal(atoi(buf), i < NCONDS ? i + 2 : 6); /* line 5 was skipped */
        csv_field(row, ct, buf, sizeof buf);
        assert_string_equal(buf, "50"); /* the default oil temperature */
        csv_field(row, cs, buf, sizeof buf);
        if (i < NCONDS) {
            assert_string_equal(buf, "ok");
            csv_field(row, cp, buf, sizeof buf);
            if (!(fabs(atof(buf) - conds[i].ep) <= 1e-4))
                fail_msg("row %d: pressure error %s, want %g", i, buf, conds[i].ep);
            csv_field(row, cq, buf, sizeof buf);
            if (!(fabs(atof(buf) - conds[i].eq) <= 1e-4))
                fail_msg("row %d: flow error %s, want %g", i, buf, conds[i].eq);
        } else {
            assert_string_equal(buf, "inoperable");
            csv_field(row, c2, buf, sizeof buf);
            assert_string_equal(buf, "");
            csv_field(row, cp, buf, sizeof buf);
            assert_string_equal(buf, "");
        }
    }
    assert_int_equal(row[0], '\0');
    free(csv);
    cb_compare_free(&r);
}

/* The study names its bench file and design, keeps the skipped row with
 * its line, and the "compare" field table gives today's JSON summary:
 * counts, table 1 and every point, an excluded point with its reason. */
static void test_study_summary_through_field_table(void **state)
{
    (void)state;
    char bench[400];
    snprintf(bench, sizeof bench, "%s/bench2.csv", tmpdir);
    write_bench(bench);
    cb_compare r;
    study(bench, 0, &r);
    assert_string_equal(r.measured, bench);
    assert_string_equal(r.design, "reference");
    assert_int_equal(r.nskipped, 1);
    assert_int_equal(r.skipped[0].line, 5);
    assert_int_equal(r.nincluded, NCONDS);
    if (!(fabs(r.pressure.min + 3.0) < 1e-6 && fabs(r.pressure.max - 2.0) < 1e-6 &&
          fabs(r.flow.min + 1.0) < 1e-6 && fabs(r.flow.max - 0.5) < 1e-6))
        fail_msg("table 1: pressure %g..%g, flow %g..%g", r.pressure.min, r.pressure.max,
                 r.flow.min, r.flow.max);
    const cb_field_table *t = cb_field_table_find("compare");
    assert_non_null(t);
    assert_true(cb_field_value(t, cb_field_find(t, "points_read"), &r) == NCONDS + 1);
    assert_true(cb_field_value(t, cb_field_find(t, "points_in_statistics"), &r) == NCONDS);
    cb_json *j = cb_json_new();
    assert_int_equal(cb_json_add_record(j, NULL, t, &r, NULL), CB_OK);
    char *s = cb_json_dumps(j);
    cb_json_free(j);
    assert_non_null(s);
    const char *keys[] = {"\"measured\": ", "\"design\": \"reference\"", "\"error_definition\": ",
                          "\"points_read\": 4,", "\"points_in_statistics\": 3,",
                          "\"pressure_error_pct\": {", "\"flow_error_pct\": {", "\"min\": ",
                          "\"max\": ", "\"mean\": ", "\"points\": 3", "\"status\": \"inoperable\"",
                          "\"reason\": ", "\"included\": false", "\"skipped\": [", "\"line\": 5,"};
    for (size_t i = 0; i < sizeof keys / sizeof keys[0]; i++)
        if (!strstr(s, keys[i]))
            fail_msg("JSON lacks %s:\n%s", keys[i], s);
    assert_null(strstr(s, "nan"));
    free(s);
    cb_compare_free(&r);
}

/* The thread count of the settings does not change a bit of the result. */
static void test_threads_setting_does_not_change_result(void **state)
{
    (void)state;
    char bench[400];
    snprintf(bench, sizeof bench, "%s/bench3.csv", tmpdir);
    write_bench(bench);
    cb_compare r1, r3;
    study(bench, 1, &r1);
    study(bench, 3, &r3);
    assert_int_equal(r1.n, r3.n);
    for (int i = 0; i < r1.n; i++) {
        assert_memory_equal(&r1.points[i].p2_sim, &r3.points[i].p2_sim, sizeof(double));
        assert_memory_equal(&r1.points[i].q2_sim, &r3.points[i].q2_sim, sizeof(double));
    }
    assert_memory_equal(&r1.pressure, &r3.pressure, sizeof r1.pressure);
    cb_compare_free(&r1);
    cb_compare_free(&r3);
}

/* Bad settings: no file, a missing file, a bad row without skip_bad. */
static void test_study_input_errors(void **state)
{
    (void)state;
    cb_compare_settings s;
    cb_compare_settings_default(&s);
    cb_compare r;
    cb_bench b;
    cb_error err;
    assert_int_equal(cb_compare_study(model, &s, &b, &r, &err), CB_ERR_INPUT);
    assert_string_equal(err.param, "compare.measured");
    char path[400];
    snprintf(path, sizeof path, "%s/no_such_bench.csv", tmpdir);
    s.measured = path;
    assert_int_equal(cb_compare_study(model, &s, &b, &r, &err), CB_ERR_FILE);
    assert_non_null(strstr(err.message, path));
    assert_int_equal(r.n, 0);
    assert_int_equal(b.n, 0);
    snprintf(path, sizeof path, "%s/bench4.csv", tmpdir);
    write_bench(path);
    assert_int_equal(cb_compare_study(model, &s, &b, &r, &err), CB_ERR_SYNTAX);
    assert_non_null(strstr(err.message, ":5:"));
    s.skip_bad = 1;
    assert_int_equal(cb_compare_study(model, &s, &b, &r, &err), CB_OK);
    assert_int_equal(b.n, NCONDS + 1);
    assert_string_equal(b.path, path);
    cb_bench_free(&b);
    cb_compare_free(&r);
}

/* Figs. 19-20: each script plots the measured value (x) against the
 * simulated one (y) of its quantity, by the columns of compare.csv's
 * header, coloured by p1; scripts are reported, the images where gnuplot
 * runs, or a warning saying why not. */
static void test_pictures_plot_the_named_columns(void **state)
{
    (void)state;
    char bench[400], dir[400], path[500];
    snprintf(bench, sizeof bench, "%s/bench5.csv", tmpdir);
    snprintf(dir, sizeof dir, "%s/out5", tmpdir);
    write_bench(bench);
    cb_compare r;
    study(bench, 0, &r);
    cb_write_report rep;
    cb_error err;
    assert_int_equal(cb_compare_write(&r, dir, NULL, &rep, &err), CB_OK);
    snprintf(path, sizeof path, "%s/compare.csv", dir);
    char *csv = testkit_slurp(NULL, path);
    assert_non_null(csv);
    const char *names[2][2] = {{"p2_measured_bar", "p2_simulated_bar"},
                               {"q2_measured_lpm", "q2_simulated_lpm"}};
    const char *pics[2] = {"compare_pressure", "compare_flow"};
    for (int k = 0; k < 2; k++) {
        snprintf(path, sizeof path, "%s/%s.gp", dir, pics[k]);
        char *gp = testkit_slurp(NULL, path);
        assert_non_null(gp);
        /* simulated dots at (measured, simulated), the measured crosses on
         * y = x, both coloured by p1 */
        const int m = column(csv, names[k][0]) + 1, sim = column(csv, names[k][1]) + 1,
                  p1 = column(csv, "p1_bar") + 1;
        char lc[80];
        snprintf(lc, sizeof lc, "using %d:%d:%d with points pt 7", m, sim, p1);
        if (!strstr(gp, lc))
            fail_msg("%s.gp does not plot '%s'", pics[k], lc);
        snprintf(lc, sizeof lc, "using %d:%d:%d with points pt 2", m, m, p1);
        if (!strstr(gp, lc))
            fail_msg("%s.gp does not plot '%s'", pics[k], lc);
        assert_non_null(strstr(gp, k ? "fig. 20" : "fig. 19"));
        free(gp);
        char name[64];
        snprintf(name, sizeof name, "%s.gp", pics[k]);
        int listed = 0;
        for (size_t i = 0; i < rep.nfiles; i++)
            listed |= strcmp(rep.files[i], name) == 0;
        assert_true(listed);
        snprintf(name, sizeof name, "%s.png", pics[k]);
        assert_int_equal(testkit_exists(dir, name), cb_plot_available());
    }
    assert_string_equal(rep.files[0], "compare.csv");
    if (cb_plot_available()) {
        assert_int_equal(rep.nfiles, 7);
        assert_int_equal(rep.images, 1);
    } else {
        assert_int_equal(rep.nfiles, 3);
        assert_int_equal(rep.images, 0);
        assert_true(rep.warning[0] != '\0');
    }
    free(csv);
    cb_compare_free(&r);
}

/* A directory that cannot be made is CB_ERR_FILE naming it. */
static void test_unwritable_directory_is_an_error(void **state)
{
    (void)state;
    char bench[400], dir[450];
    snprintf(bench, sizeof bench, "%s/bench6.csv", tmpdir);
    write_bench(bench);
    cb_compare r;
    study(bench, 0, &r);
    snprintf(dir, sizeof dir, "%s/sub", bench); /* under a regular file */
    cb_write_report rep;
    cb_error err;
    assert_int_equal(cb_compare_write(&r, dir, NULL, &rep, &err), CB_ERR_FILE);
    assert_non_null(strstr(err.message, bench));
    assert_int_equal(rep.nfiles, 0);
    cb_compare_free(&r);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_csv_holds_known_errors_and_excluded_point),
        cmocka_unit_test(test_study_summary_through_field_table),
        cmocka_unit_test(test_threads_setting_does_not_change_result),
        cmocka_unit_test(test_study_input_errors),
        cmocka_unit_test(test_pictures_plot_the_named_columns),
        cmocka_unit_test(test_unwritable_directory_is_an_error),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
