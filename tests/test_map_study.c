/* camboost: tests of the map study behind the C API (src/study_map.c,
 * src/map_write.c): the one region rule (cb_point_region), the best point
 * (cb_points_best), the counts a map carries, the FROM:TO:N grid text, the
 * JSON summary and the files cb_map_write makes: map.csv read back equals
 * the map, and a failure leaves no partially written file. */
#include "camboost/units.h"
#include "camboost/study.h"

#include <dirent.h>
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cmocka.h>
#include <jansson.h>

#include "camboost/camboost.h"
#include "camboost/output.h"
#include "csv.h"
#include "testkit.h"

static cb_model *model;

static int setup(void **state)
{
    (void)state;
    return testkit_reference_model(CB_DEG, &model);
}

static int teardown(void **state)
{
    (void)state;
    cb_model_free(model);
    return 0;
}

/* A map of the reference design at p3 20 bar, 50 degC. */
static void run_map(double p1_from, double p1_to, int np, double q1_from, double q1_to, int nq,
                    cb_map *map)
{
    cb_map_settings s;
    cb_map_settings_default(&s);
    s.p1 = (cb_grid){p1_from * CB_BAR, p1_to * CB_BAR, np};
    s.q1 = (cb_grid){q1_from * CB_LPM, q1_to * CB_LPM, nq};
    s.threads = 2;
    cb_error err;
    if (cb_map_run(model, &s, map, &err) != CB_OK)
        fail_msg("cb_map_run: %s", err.message);
}

static cb_point solve(double p1_bar, double q1_lpm, double p3_bar)
{
    cb_conditions c;
    cb_conditions_default(&c);
    c.p1 = p1_bar * CB_BAR;
    c.q1 = q1_lpm * CB_LPM;
    c.p3 = p3_bar * CB_BAR;
    cb_point p;
    cb_error err;
    if (cb_point_solve(model, &c, &p, NULL, &err) != CB_OK)
        fail_msg("cb_point_solve: %s", err.message);
    return p;
}

/* ---- scratch directories ---------------------------------------------------- */

/* Names in dir, sorted, joined by ' ' into buf. */
static void list_dir(const char *dir, char *buf, size_t n)
{
    struct dirent **names;
    buf[0] = '\0';
    const int k = scandir(dir, &names, NULL, alphasort);
    for (int i = 0; i < k; i++) {
        if (names[i]->d_name[0] != '.') {
            strncat(buf, buf[0] ? " " : "", n - strlen(buf) - 1);
            strncat(buf, names[i]->d_name, n - strlen(buf) - 1);
        }
        free(names[i]);
    }
    if (k >= 0)
        free(names);
}

/* ---- regions ---------------------------------------------------------------------- */

static cb_point synthetic(cb_point_status st, double p1, double p2, double q1, double q2)
{
    cb_point p;
    memset(&p, 0, sizeof p);
    p.status = st;
    p.p1 = p1 * CB_BAR;
    p.p2 = p2 * CB_BAR;
    p.q1 = q1 * CB_LPM;
    p.q2 = q2 * CB_LPM;
    return p;
}

/* Each status is its own region; a cavitating point that loses pressure
 * (booster p2 < p1) or flow (reducer Q1 < Q2) is counter-productive. */
static void test_point_region_each_status(void **state)
{
    (void)state;
    cb_point p = synthetic(CB_POINT_OK, 200, 450, 20, 7);
    assert_int_equal(cb_point_region(&p), CB_REGION_VALID);
    p = synthetic(CB_POINT_COUNTERPRODUCTIVE, 60, 50, 60, 20);
    assert_int_equal(cb_point_region(&p), CB_REGION_COUNTERPRODUCTIVE);
    p = synthetic(CB_POINT_INOPERABLE, 50, 20, 80, 0);
    assert_int_equal(cb_point_region(&p), CB_REGION_INOPERABLE);
    p = synthetic(CB_POINT_NOT_CONVERGED, 200, 0, 20, 0);
    assert_int_equal(cb_point_region(&p), CB_REGION_NOT_CONVERGED);
    p.status = (cb_point_status)42; /* not a status: nothing trustworthy */
    assert_int_equal(cb_point_region(&p), CB_REGION_NOT_CONVERGED);
    assert_int_equal(cb_point_region(NULL), CB_REGION_NOT_CONVERGED);

    /* booster, cavitating: boosting or not */
    p = synthetic(CB_POINT_CAVITATING, 100, 240, 40, 14);
    assert_int_equal(cb_point_region(&p), CB_REGION_CAVITATING);
    p = synthetic(CB_POINT_CAVITATING, 100, 90, 40, 30);
    assert_int_equal(cb_point_region(&p), CB_REGION_COUNTERPRODUCTIVE);
    /* reducer (P2 feeds, P1 delivers, p1 < p2 as always): its loss is flow */
    p = synthetic(CB_POINT_CAVITATING, 100, 240, 30, 14);
    p.reverse = 1;
    assert_int_equal(cb_point_region(&p), CB_REGION_CAVITATING);
    p = synthetic(CB_POINT_CAVITATING, 100, 240, 10, 14);
    p.reverse = 1;
    assert_int_equal(cb_point_region(&p), CB_REGION_COUNTERPRODUCTIVE);

    const char *want[] = {"valid", "counter-productive", "inoperable", "cavitating",
                          "not converged"};
    for (int r = 0; r < CB_REGION_COUNT; r++)
        assert_string_equal(cb_region_name((cb_region)r), want[r]);
    assert_string_equal(cb_region_name(CB_REGION_COUNT), "unknown");
}

/* Solved points of the reference design land where paper fig. 16 puts
 * them: 200 bar / 20 L/min boosts, 40 bar / 80 L/min cannot turn (friction
 * takes more than p1 drives), and at p3 = 2 bar a high inlet flow starves
 * the filling chambers below the cavitation pressure. */
static void test_point_region_of_solved_points(void **state)
{
    (void)state;
    cb_point p = solve(200, 20, 20);
    assert_int_equal(cb_point_region(&p), CB_REGION_VALID);
    p = solve(40, 80, 20);
    assert_int_equal(cb_point_region(&p), CB_REGION_INOPERABLE);
    p = solve(300, 60, 2);
    assert_int_equal(p.status, CB_POINT_CAVITATING);
    assert_true(p.p2 > p.p1);
    assert_int_equal(cb_point_region(&p), CB_REGION_CAVITATING);
    assert_true(p.min_p3 > 2 * CB_BAR); /* it asks for more p3 than it has */
}

/* ---- best point ---------------------------------------------------------------------- */

static void test_points_best(void **state)
{
    (void)state;
    cb_point pts[8];
    pts[0] = synthetic(CB_POINT_INOPERABLE, 50, 20, 80, 0);
    pts[1] = synthetic(CB_POINT_COUNTERPRODUCTIVE, 60, 50, 60, 20);
    pts[2] = synthetic(CB_POINT_OK, 100, 240, 20, 7);
    pts[3] = synthetic(CB_POINT_CAVITATING, 300, 700, 60, 20);
    pts[4] = synthetic(CB_POINT_OK, 200, 450, 20, 7);
    pts[5] = synthetic(CB_POINT_OK, 250, 560, 20, 7);
    pts[6] = synthetic(CB_POINT_NOT_CONVERGED, 200, 0, 20, 0);
    pts[7] = synthetic(CB_POINT_OK, 300, 650, 10, 3);
    const double eff[8] = {0.99, 0.95, 0.50, 0.90, 0.68, 0.68, 0.97, 0.60};
    for (int k = 0; k < 8; k++)
        pts[k].efficiency = eff[k];
    /* the most efficient valid point, the first of a tie; the more
     * efficient inoperable, counter-productive, cavitating and unsolved
     * points do not count */
    assert_int_equal(cb_points_best(pts, 8, sizeof pts[0]), 4);
    assert_int_equal(cb_points_best(pts, 8, 0), 4);
    assert_int_equal(cb_points_best(pts, 4, 0), 2);
    /* none valid */
    assert_int_equal(cb_points_best(pts, 2, 0), -1);
    assert_int_equal(cb_points_best(pts + 6, 1, 0), -1);
    assert_int_equal(cb_points_best(pts, 0, 0), -1);
    assert_int_equal(cb_points_best(NULL, 8, 0), -1);

    /* in place inside larger records */
    struct rec {
        char tag[40];
        cb_point p;
    } *recs = calloc(8, sizeof *recs);
    assert_non_null(recs);
    for (int k = 0; k < 8; k++)
        recs[k].p = pts[k];
    assert_int_equal(cb_points_best(&recs[0].p, 8, sizeof recs[0]), 4);
    free(recs);
}

/* ---- the map's counts and best point ------------------------------------------------- */

/* A grid from the inoperable corner (40 bar, 80 L/min) to the running
 * interior: every point is counted once in a region and once in a status,
 * the corner among the inoperable ones, and the best point is a valid one
 * with an efficiency below the lossless one. */
static void test_map_counts_and_best(void **state)
{
    (void)state;
    cb_map map;
    run_map(40, 300, 5, 5, 80, 4, &map);
    const size_t total = (size_t)map.n_p1 * (size_t)map.n_q1;
    size_t sum = 0, sum_status = 0;
    for (int r = 0; r < CB_REGION_COUNT; r++)
        sum += map.count[r];
    for (int s = 0; s < CB_POINT_STATUS_COUNT; s++)
        sum_status += map.status_count[s];
    assert_int_equal(sum, total);
    assert_int_equal(sum_status, total);
    assert_int_equal(cb_map_at(&map, 0, 3)->status, CB_POINT_INOPERABLE);
    assert_true(map.count[CB_REGION_INOPERABLE] >= 1);
    assert_true(map.count[CB_REGION_VALID] >= 1);
    assert_true(map.best >= 0 && (size_t)map.best < total);
    const cb_point *b = &map.points[map.best];
    assert_int_equal(cb_point_region(b), CB_REGION_VALID);
    assert_true(b->efficiency > 0.5 && b->efficiency < b->efficiency_ideal);
    for (size_t k = 0; k < total; k++)
        if (cb_point_region(&map.points[k]) == CB_REGION_VALID)
            assert_true(map.points[k].efficiency <= b->efficiency);
    cb_map_free(&map);
    assert_int_equal(map.best, -1);
    assert_null(map.points);
}

/* ---- grid text ------------------------------------------------------------------ */

static void test_grid_parse(void **state)
{
    (void)state;
    cb_grid g;
    cb_error err;
    assert_int_equal(cb_grid_parse("50:400:41", CB_BAR, &g, &err), CB_OK);
    assert_true(g.from == 50 * CB_BAR && g.to == 400 * CB_BAR && g.n == 41);
    assert_int_equal(cb_grid_parse("2:80:41", CB_LPM, &g, &err), CB_OK);
    assert_true(g.from == 2 * CB_LPM && g.to == 80 * CB_LPM && g.n == 41);
    assert_int_equal(cb_grid_parse("100:100:1", CB_BAR, &g, &err), CB_OK);
    assert_true(g.from == g.to && g.n == 1);
    assert_int_equal(cb_grid_parse("1e2:2.5e2:3", 1.0, &g, &err), CB_OK);
    assert_true(g.from == 100.0 && g.to == 250.0 && g.n == 3);

    const char *bad[] = {"", "50:400", "50:400:41:3", "a:400:41", "50::41", "50:400:",
                         "50:400:0", "50:400:-3", "50:400:2.5", "400:50:5", "100:200:1",
                         "50:400:1e9", "1e400:2:3", "50:400:41x", "nan:400:3", "50:inf:3"};
    for (size_t k = 0; k < sizeof bad / sizeof bad[0]; k++) {
        cb_grid sentinel = {-1.0, -2.0, -3};
        g = sentinel;
        cb_error_clear(&err);
        if (cb_grid_parse(bad[k], CB_BAR, &g, &err) != CB_ERR_INPUT)
            fail_msg("'%s' accepted", bad[k]);
        assert_true(g.from == -1.0 && g.to == -2.0 && g.n == -3); /* untouched */
        assert_non_null(strstr(err.message, "grid"));
    }
    /* the ends beyond the double range once scaled */
    assert_int_equal(cb_grid_parse("1e300:2e300:3", 1e10, &g, &err), CB_ERR_INPUT);
    assert_int_equal(cb_grid_parse("1:2:3", 0.0, &g, &err), CB_ERR_INPUT);
    assert_int_equal(cb_grid_parse(NULL, 1.0, &g, &err), CB_ERR_INPUT);
}

/* ---- JSON summary ---------------------------------------------------------------- */

static json_t *summary_json(const cb_map *map)
{
    cb_json *j = cb_json_new();
    cb_error err;
    assert_non_null(j);
    assert_int_equal(cb_map_summary_add(j, map, model, &err), CB_OK);
    char *text = cb_json_dumps(j);
    cb_json_free(j);
    assert_non_null(text);
    json_error_t je;
    json_t *root = json_loads(text, 0, &je);
    free(text);
    assert_non_null(root);
    return root;
}

static double jnum(json_t *root, const char *a, const char *b, const char *c)
{
    json_t *v = json_object_get(root, a);
    if (b)
        v = json_object_get(v, b);
    if (c)
        v = json_object_get(v, c);
    if (!json_is_number(v))
        fail_msg("%s.%s.%s is not a number", a, b ? b : "", c ? c : "");
    return json_number_value(v);
}

/* The keys of `map --json` (read by `run`): the grid, the count per solver
 * status and the best point, null when no point is valid. */
static void test_summary_json(void **state)
{
    (void)state;
    cb_map map;
    run_map(40, 300, 5, 5, 80, 4, &map);
    json_t *root = summary_json(&map);
    assert_string_equal(json_string_value(json_object_get(root, "design")), "reference");
    assert_true(fabs(jnum(root, "temp_c", NULL, NULL) - 50.0) < 1e-9);
    assert_true(fabs(jnum(root, "p3_bar", NULL, NULL) - 20.0) < 1e-9);
    assert_true(fabs(jnum(root, "grid", "p1", "from_bar") - 40.0) < 1e-9);
    assert_true(fabs(jnum(root, "grid", "p1", "to_bar") - 300.0) < 1e-9);
    assert_true(json_is_integer(json_object_get(json_object_get(json_object_get(root, "grid"), "p1"), "n")));
    assert_true(jnum(root, "grid", "p1", "n") == 5);
    assert_true(fabs(jnum(root, "grid", "q1", "from_lpm") - 5.0) < 1e-9);
    assert_true(fabs(jnum(root, "grid", "q1", "to_lpm") - 80.0) < 1e-9);
    assert_true(jnum(root, "grid", "q1", "n") == 4);
    assert_true(jnum(root, "grid", "points", NULL) == 20);
    const char *statuses[] = {"ok", "counterproductive", "inoperable", "cavitating",
                              "not_converged"};
    double sum = 0;
    for (int s = 0; s < 5; s++) {
        assert_true(json_is_integer(json_object_get(json_object_get(root, "counts"), statuses[s])));
        sum += jnum(root, "counts", statuses[s], NULL);
    }
    assert_true(sum == 20);
    assert_true(jnum(root, "counts", "inoperable", NULL) >= 1);
    const cb_point *b = &map.points[map.best];
    assert_true(fabs(jnum(root, "best", "efficiency", NULL) - b->efficiency) < 1e-9);
    assert_true(fabs(jnum(root, "best", "p1_bar", NULL) - b->p1 / CB_BAR) < 1e-6);
    assert_true(fabs(jnum(root, "best", "q1_lpm", NULL) - b->q1 / CB_LPM) < 1e-6);
    assert_true(fabs(jnum(root, "best", "p2_bar", NULL) - b->p2 / CB_BAR) < 1e-6);
    assert_true(fabs(jnum(root, "best", "q2_lpm", NULL) - b->q2 / CB_LPM) < 1e-6);
    assert_string_equal(json_string_value(json_object_get(json_object_get(root, "best"), "status")),
                        "ok");
    json_decref(root);
    cb_map_free(&map);

    /* deep in the inoperable corner: nothing runs, no best point */
    run_map(40, 45, 2, 75, 80, 2, &map);
    assert_int_equal(map.count[CB_REGION_INOPERABLE], 4);
    assert_int_equal(map.best, -1);
    root = summary_json(&map);
    assert_true(json_is_null(json_object_get(root, "best")));
    json_decref(root);
    cb_map_free(&map);
}

/* ---- files --------------------------------------------------------------------- */

/* The value a numeric column of map.csv holds for point p. */
static double column_value(const cb_point *p, const char *name)
{
    if (!strcmp(name, "p1_bar")) return p->p1 / CB_BAR;
    if (!strcmp(name, "q1_lpm")) return p->q1 / CB_LPM;
    if (!strcmp(name, "p3_bar")) return p->p3 / CB_BAR;
    if (!strcmp(name, "temp_c")) return p->temp - CB_ZERO_CELSIUS_K;
    if (!strcmp(name, "p2_bar")) return p->p2 / CB_BAR;
    if (!strcmp(name, "q2_lpm")) return p->q2 / CB_LPM;
    if (!strcmp(name, "q3_lpm")) return p->q3 / CB_LPM;
    if (!strcmp(name, "speed_rpm")) return p->speed_rpm;
    if (!strcmp(name, "pressure_ratio")) return p->pressure_ratio;
    if (!strcmp(name, "flow_ratio")) return p->flow_ratio;
    if (!strcmp(name, "efficiency")) return p->efficiency;
    if (!strcmp(name, "q2_ripple_pct")) return p->q2_ripple_pct;
    if (!strcmp(name, "min_p3_bar")) return p->min_p3 / CB_BAR;
    if (!strcmp(name, "power_in_w")) return p->power_in;
    if (!strcmp(name, "power_out_w")) return p->power_out;
    for (int i = 0; i < CB_LOSS_COUNT; i++) {
        char loss[64];
        snprintf(loss, sizeof loss, "%s_w", cb_loss_name(i));
        if (!strcmp(name, loss))
            return cb_loss_value(&p->losses, i);
    }
    fail_msg("no column %s", name);
    return NAN;
}

/* map.csv read back (src/csv.h) holds the map: one row per point, p1
 * varying fastest, every value to the precision it is printed with, the
 * status and the region in words; nothing else is written without plots. */
static void test_map_write_csv_reads_back(void **state)
{
    (void)state;
    cb_map map;
    run_map(40, 300, 4, 5, 80, 3, &map);
    char dir[256];
    assert_int_equal(testkit_scratch(dir, sizeof dir, "cb_map_study"), 0);
    cb_write_options o;
    cb_write_options_default(&o);
    o.plots = 0;
    cb_write_report rep;
    cb_error err;
    assert_int_equal(cb_map_write(&map, model, dir, &o, &rep, &err), CB_OK);
    assert_int_equal(rep.nfiles, 2); /* the data: map.csv, the CombiTable2D file */
    assert_string_equal(rep.files[0], "map.csv");
    assert_string_equal(rep.files[1], "map.combi.txt");
    assert_int_equal(rep.images, 0);
    assert_string_equal(rep.warning, "");
    char names[512];
    list_dir(dir, names, sizeof names);
    assert_string_equal(names, "map.combi.txt map.csv");

    const char *numeric[] = {"p1_bar", "q1_lpm", "p3_bar", "temp_c", "p2_bar", "q2_lpm",
                             "q3_lpm", "speed_rpm", "pressure_ratio", "flow_ratio", "efficiency",
                             "q2_ripple_pct", "min_p3_bar", "power_in_w", "power_out_w"};
    const double step[] = {1e-4, 1e-4, 1e-4, 1e-2, 1e-4, 1e-5, 1e-5, 1e-3, 1e-6, 1e-6, 1e-6,
                           1e-4, 1e-4, 1e-3, 1e-3};
    enum { NNUM = sizeof numeric / sizeof numeric[0] };
    cb_csv_column cols[NNUM + CB_LOSS_COUNT];
    char loss[CB_LOSS_COUNT][64];
    for (size_t c = 0; c < NNUM; c++)
        cols[c] = (cb_csv_column){numeric[c], 1, 0.0};
    for (int i = 0; i < CB_LOSS_COUNT; i++) {
        snprintf(loss[i], sizeof loss[i], "%s_w", cb_loss_name(i));
        cols[NNUM + i] = (cb_csv_column){loss[i], 1, 0.0};
    }
    char path[400];
    snprintf(path, sizeof path, "%s/map.csv", dir);
    cb_csv_table t;
    assert_int_equal(cb_csv_read_columns(path, cols, NNUM + CB_LOSS_COUNT, 0, &t, &err), CB_OK);
    const size_t total = (size_t)map.n_p1 * (size_t)map.n_q1;
    assert_int_equal(t.nrows, total);
    for (size_t k = 0; k < total; k++) {
        const cb_point *p = cb_map_at(&map, (int)(k % (size_t)map.n_p1), (int)(k / (size_t)map.n_p1));
        for (size_t c = 0; c < NNUM + CB_LOSS_COUNT; c++) {
            const double want = column_value(p, cols[c].name);
            const double tol = 0.5 * (c < NNUM ? step[c] : 1e-4) * (1 + 1e-9) + 1e-12 * fabs(want);
            const double got = t.data[k * t.ncols + c];
            if (!(fabs(got - want) <= tol))
                fail_msg("row %zu %s: %.10g in the file, %.10g in the map", k, cols[c].name, got, want);
        }
    }
    cb_csv_table_free(&t);

    /* the text columns: status (5th) and region (last) */
    FILE *f = fopen(path, "r");
    assert_non_null(f);
    char line[4096];
    assert_non_null(fgets(line, sizeof line, f)); /* header */
    assert_non_null(strstr(line, ",status,"));
    for (size_t k = 0; k < total; k++) {
        assert_non_null(fgets(line, sizeof line, f));
        line[strcspn(line, "\n")] = '\0';
        const cb_point *p = &map.points[k];
        char status[64];
        assert_int_equal(sscanf(line, "%*[^,],%*[^,],%*[^,],%*[^,],%63[^,]", status), 1);
        assert_string_equal(status, cb_point_status_name(p->status));
        assert_string_equal(strrchr(line, ',') + 1, cb_region_name(cb_point_region(p)));
    }
    assert_null(fgets(line, sizeof line, f));
    fclose(f);
    testkit_remove_tree(dir);
    cb_map_free(&map);
}

/* A refused map writes nothing; a file that cannot be written fails the
 * call and leaves the files before it whole and no temporary file. */
static void test_map_write_failure_leaves_no_partial_files(void **state)
{
    (void)state;
    cb_map map;
    run_map(60, 300, 3, 5, 50, 2, &map);
    char dir[256], sub[400], names[512];
    assert_int_equal(testkit_scratch(dir, sizeof dir, "cb_map_study"), 0);
    cb_error err;
    cb_write_report rep;

    /* a non-finite value anywhere: refused before anything is made */
    snprintf(sub, sizeof sub, "%s/out", dir);
    const double keep = map.points[4].efficiency;
    map.points[4].efficiency = NAN;
    assert_int_equal(cb_map_write(&map, model, sub, NULL, &rep, &err), CB_ERR_NUMERIC);
    assert_non_null(strstr(err.message, "efficiency"));
    map.points[4].efficiency = keep;
    list_dir(dir, names, sizeof names);
    assert_string_equal(names, "");

    /* the directory is a plain file */
    snprintf(sub, sizeof sub, "%s/plain", dir);
    FILE *f = fopen(sub, "w");
    assert_non_null(f);
    fclose(f);
    assert_int_equal(cb_map_write(&map, model, sub, NULL, &rep, &err), CB_ERR_FILE);
    list_dir(dir, names, sizeof names);
    assert_string_equal(names, "plain");

    /* map.dat cannot be written (a directory is in its way): the call
     * fails, map.csv before it is complete, no temporary file is left */
    snprintf(sub, sizeof sub, "%s/out", dir);
    assert_int_equal(mkdir(sub, 0777), 0);
    char blocked[600];
    snprintf(blocked, sizeof blocked, "%s/map.dat", sub);
    assert_int_equal(mkdir(blocked, 0777), 0);
    cb_write_options o;
    cb_write_options_default(&o);
    assert_int_equal(cb_map_write(&map, model, sub, &o, &rep, &err), CB_ERR_FILE);
    assert_non_null(strstr(err.message, "map.dat"));
    list_dir(sub, names, sizeof names);
    assert_string_equal(names, "map.combi.txt map.csv map.dat");
    char path[600];
    snprintf(path, sizeof path, "%s/map.csv", sub);
    cb_csv_table t;
    const cb_csv_column cols[] = {{"p1_bar", 1, 0}, {"power_out_w", 1, 0}};
    assert_int_equal(cb_csv_read_columns(path, cols, 2, 0, &t, &err), CB_OK);
    assert_int_equal(t.nrows, 6);
    cb_csv_table_free(&t);
    testkit_remove_tree(dir);
    cb_map_free(&map);
}

/* A grid of one p1 has no picture: the data, and a warning saying why. */
static void test_map_write_single_row_warns(void **state)
{
    (void)state;
    cb_map map;
    run_map(100, 100, 1, 5, 50, 3, &map);
    char dir[256], names[512];
    assert_int_equal(testkit_scratch(dir, sizeof dir, "cb_map_study"), 0);
    cb_write_report rep;
    cb_error err;
    assert_int_equal(cb_map_write(&map, model, dir, NULL, &rep, &err), CB_OK);
    assert_int_equal(rep.nfiles, 2);
    assert_int_equal(rep.images, 0);
    assert_non_null(strstr(rep.warning, "at least 2 points"));
    list_dir(dir, names, sizeof names);
    assert_string_equal(names, "map.combi.txt map.csv");
    testkit_remove_tree(dir);
    cb_map_free(&map);

    cb_map empty;
    memset(&empty, 0, sizeof empty);
    assert_int_equal(cb_map_write(&empty, model, dir, NULL, &rep, &err), CB_ERR_INPUT);
    assert_int_equal(cb_map_write(NULL, model, dir, NULL, NULL, &err), CB_ERR_INPUT);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_point_region_each_status),
        cmocka_unit_test(test_point_region_of_solved_points),
        cmocka_unit_test(test_points_best),
        cmocka_unit_test(test_map_counts_and_best),
        cmocka_unit_test(test_grid_parse),
        cmocka_unit_test(test_summary_json),
        cmocka_unit_test(test_map_write_csv_reads_back),
        cmocka_unit_test(test_map_write_failure_leaves_no_partial_files),
        cmocka_unit_test(test_map_write_single_row_warns),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
