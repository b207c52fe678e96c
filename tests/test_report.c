/* camboost: tests of the full study (cb_report_run, cb_report_write; what
 * `camboost run` makes).
 *
 * The reference design at a coarse step (4 degrees) with a 3 x 3 map keeps
 * each run short. The page's numbers are checked against an independent
 * cb_point_solve at the same conditions, formatted as the page formats
 * them; the bench file rules against the files written; every text the
 * user gives reaches the page HTML-escaped. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "camboost/camboost.h"
#include "camboost/report.h"
#include "camboost/units.h"
#include "testkit.h"

#define STEP (4.0 * CB_DEG)

static char tmpdir[256];
static char cwd[1024];

static int setup(void **state)
{
    (void)state;
    cb_library_init();
    if (testkit_scratch(tmpdir, sizeof tmpdir, "cb_test_report") != 0 || !getcwd(cwd, sizeof cwd))
        return -1;
    return 0;
}

static int teardown(void **state)
{
    (void)state;
    if (chdir(cwd) != 0)
        return -1;
    testkit_remove_tree(tmpdir);
    return 0;
}

/* The reference design (named `name`; NULL: its own name), its model, and
 * small and quick settings: a 3 x 3 map, data files only. */
static cb_model *reference(cb_design *d, const char *name, cb_report_settings *s)
{
    cb_design_reference(d);
    if (name)
        snprintf(d->name, sizeof d->name, "%s", name);
    cb_model *m;
    cb_error err;
    if (cb_model_create(d, STEP, &m, &err) != CB_OK)
        fail_msg("model: %s", err.message);
    cb_report_settings_default(s, d);
    s->map.p1 = (cb_grid){100.0 * CB_BAR, 300.0 * CB_BAR, 3};
    s->map.q1 = (cb_grid){10.0 * CB_LPM, 30.0 * CB_LPM, 3};
    s->write.plots = 0;
    return m;
}

/* The study, which must run. */
static void run(cb_model *m, const cb_report_settings *s, cb_report *r)
{
    cb_error err;
    if (cb_report_run(m, s, r, &err) != CB_OK)
        fail_msg("run: %s", err.message);
}

static void assert_has(const char *text, const char *part)
{
    if (!strstr(text, part))
        fail_msg("index.html lacks \"%s\"", part);
}

static int listed(const cb_write_report *rep, const char *name)
{
    for (size_t i = 0; i < rep->nfiles; i++)
        if (strcmp(rep->files[i], name) == 0)
            return 1;
    return 0;
}

/* The reference design without a bench file: compared with the file
 * shipped with it (found in the data directory, here the source tree),
 * which says it is generated for illustration; every study's files; the
 * page shows the point's numbers as an independent solve gives them. */
static void test_reference_report_key_numbers_and_files(void **state)
{
    (void)state;
    cb_design d;
    cb_report_settings s;
    cb_model *m = reference(&d, NULL, &s);
    cb_report r;
    run(m, &s, &r);
    cb_error err;
    assert_int_equal(r.failed, 0);
    assert_int_equal(r.bench, CB_REPORT_BENCH_REFERENCE);
    const size_t nm = strlen(r.measured), nb = strlen(CB_REPORT_REFERENCE_BENCH);
    assert_true(nm >= nb && strcmp(r.measured + nm - nb, CB_REPORT_REFERENCE_BENCH) == 0);
    assert_true(r.illustration);
    assert_true(r.compare.n >= 20 && r.compare.nincluded == r.compare.n);

    char dir[400];
    snprintf(dir, sizeof dir, "%s/ref/out", tmpdir);
    cb_write_report rep;
    if (cb_report_write(&r, dir, &rep, &err) != CB_OK)
        fail_msg("write: %s", err.message);
    assert_string_equal(rep.files[0], "index.html");
    const char *files[] = {"index.html", "design.json", "design.txt", "design.ini", "kinematics.csv",
                           "point/point.json", "point/angles.csv", "map/map.csv", "map/summary.json",
                           "ripple/ripple.csv", "ripple/harmonics.csv", "ripple/pv.csv",
                           "ripple/summary.json", "compare/compare.csv", "compare/summary.json"};
    for (size_t i = 0; i < sizeof files / sizeof files[0]; i++)
        if (!testkit_exists(dir, files[i]))
            fail_msg("%s not written", files[i]);
    assert_true(listed(&rep, "compare/"));

    /* the same point solved on its own */
    cb_point p;
    assert_int_equal(cb_point_solve(m, &s.point, &p, NULL, &err), CB_OK);
    assert_int_equal(p.status, CB_POINT_OK);
    char *html = testkit_slurp(dir, "index.html");
    assert_non_null(html);
    char want[CB_PATH_MAX + 200];
    snprintf(want, sizeof want, "p<sub>2</sub> %.1f bar, Q<sub>2</sub> %.2f L/min, %.0f rpm, &eta; %.3f",
             p.p2 / CB_BAR, p.q2 / CB_LPM, p.speed_rpm, p.efficiency);
    assert_has(html, want);
    assert_has(html, "at 200 bar, 20 L/min in (ok)");
    snprintf(want, sizeof want, "<td>pressure %+.2f %%, flow %+.2f %%</td>", r.compare.pressure.mean,
             r.compare.flow.mean);
    assert_has(html, want);
    snprintf(want, sizeof want, "<code>%s</code> (generated for illustration, not measurements)", r.measured);
    assert_has(html, want);
    assert_has(html, "Where the power goes");
    assert_has(html, "friction roller / bushing");
    assert_has(html, "href=\"compare/compare.csv\"");
    assert_null(strstr(html, "nan"));
    assert_null(strstr(html, "inf"));
    assert_null(strstr(html, "n/a"));
    free(html);
    /* design.ini is a design file that loads back to the same design */
    char ini[600];
    snprintf(ini, sizeof ini, "%s/design.ini", dir);
    cb_design back;
    if (cb_design_load(ini, &back, &err) != CB_OK)
        fail_msg("design.ini: %s", err.message);
    assert_true(back.pistons == d.pistons && back.lobes == d.lobes && back.base_radius == d.base_radius);
    cb_report_free(&r);
    cb_model_free(m);
}

/* A design of the user's (here the reference renamed) and no bench file:
 * no comparison, the page says that no bench file was given and no compare
 * files are written; the design's name and file are HTML-escaped. */
static void test_user_design_no_bench_and_escaped_name(void **state)
{
    (void)state;
    cb_design d;
    cb_report_settings s;
    cb_model *m = reference(&d, "<b>&x", &s);
    s.design_path = "designs/<i>\"q\".ini";
    cb_report r;
    run(m, &s, &r);
    cb_error err;
    assert_int_equal(r.bench, CB_REPORT_BENCH_NONE);
    assert_int_equal(r.compare.n, 0);
    char dir[400];
    snprintf(dir, sizeof dir, "%s/user", tmpdir);
    cb_write_report rep;
    if (cb_report_write(&r, dir, &rep, &err) != CB_OK)
        fail_msg("write: %s", err.message);
    assert_false(testkit_exists(dir, "compare"));
    assert_false(listed(&rep, "compare/"));
    assert_true(testkit_exists(dir, "map/map.csv"));
    char *html = testkit_slurp(dir, "index.html");
    assert_non_null(html);
    assert_has(html, "&lt;b&gt;&amp;x");
    assert_null(strstr(html, "<b>&x"));
    assert_has(html, "designs/&lt;i&gt;&quot;q&quot;.ini");
    assert_null(strstr(html, "<i>"));
    assert_has(html, "No bench file was given");
    assert_null(strstr(html, "compare/compare.csv"));
    free(html);
    cb_report_free(&r);

    /* the same design with the reference's bench file named explicitly is
     * compared with it */
    char bench[1200];
    snprintf(bench, sizeof bench, "%s/" CB_REPORT_REFERENCE_BENCH, CB_SOURCE_DIR);
    s.measured = bench;
    run(m, &s, &r);
    assert_int_equal(r.bench, CB_REPORT_BENCH_GIVEN);
    assert_true(r.compare.n > 0);
    cb_report_free(&r);
    cb_model_free(m);
}

/* A bench file that is not there is an error naming it, before any study
 * runs; the reference design's own file is found from any working
 * directory. */
static void test_missing_bench_file(void **state)
{
    (void)state;
    assert_int_equal(chdir(tmpdir), 0);
    cb_design d;
    cb_report_settings s;
    cb_model *m = reference(&d, NULL, &s);
    char missing[400];
    snprintf(missing, sizeof missing, "%s/no_such_bench.csv", tmpdir);
    s.measured = missing;
    cb_report r;
    cb_error err;
    assert_int_equal(cb_report_run(m, &s, &r, &err), CB_ERR_FILE);
    assert_non_null(strstr(err.message, missing));
    assert_string_equal(err.param, "report.measured");
    assert_int_equal(r.compare.n, 0);
    assert_int_equal(r.map.n_p1, 0);
    assert_int_equal(r.angles.steps, 0);

    s.measured = NULL; /* the shipped file, from the temporary directory */
    run(m, &s, &r);
    assert_int_equal(r.bench, CB_REPORT_BENCH_REFERENCE);
    assert_true(r.compare.n > 0);
    cb_report_free(&r);
    cb_model_free(m);
}

/* A study that cannot give a result for the design (the ripple point is
 * inoperable: 400 bar at 0.1 L/min, leakage takes the whole feed) is
 * recorded and said on the page; the other studies still run and write. */
static void test_failed_study_recorded_others_written(void **state)
{
    (void)state;
    assert_int_equal(chdir(tmpdir), 0);
    cb_design d;
    cb_report_settings s;
    cb_model *m = reference(&d, NULL, &s);
    s.ripple.point.p1 = 400.0 * CB_BAR;
    s.ripple.point.q1 = 0.1 * CB_LPM;
    cb_report r;
    run(m, &s, &r);
    cb_error err;
    assert_int_equal(r.failed, 1);
    assert_int_not_equal(r.status[CB_REPORT_RIPPLE], CB_OK);
    assert_true(r.message[CB_REPORT_RIPPLE][0] != '\0');
    assert_int_equal(r.status[CB_REPORT_MAP], CB_OK);
    char dir[400];
    snprintf(dir, sizeof dir, "%s/failed", tmpdir);
    assert_int_equal(cb_report_write(&r, dir, NULL, &err), CB_OK);
    assert_false(testkit_exists(dir, "ripple/ripple.csv"));
    assert_true(testkit_exists(dir, "map/map.csv"));
    char *html = testkit_slurp(dir, "index.html");
    assert_non_null(html);
    assert_has(html, "The ripple study could not be made");
    free(html);
    cb_report_free(&r);
    cb_model_free(m);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_reference_report_key_numbers_and_files),
        cmocka_unit_test(test_user_design_no_bench_and_escaped_name),
        cmocka_unit_test(test_missing_bench_file),
        cmocka_unit_test(test_failed_study_recorded_others_written),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
