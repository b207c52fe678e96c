/* camboost: the map's files for other tools and for comparison: the
 * CombiTable2D text file read back against the map's values, and fixed
 * colour ranges (two maps of different conditions share one colour scale;
 * a range that is not min < max is refused before anything is written). */
#include "camboost/camboost.h"
#include "camboost/output.h"
#include "camboost/study.h"
#include "camboost/units.h"
#include "testkit.h"

#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <cmocka.h>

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

static void run_map(int np, int nq, double temp_c, cb_map *map)
{
    cb_map_settings s;
    cb_map_settings_default(&s);
    s.p1 = (cb_grid){60 * CB_BAR, 380 * CB_BAR, np};
    s.q1 = (cb_grid){4 * CB_LPM, 70 * CB_LPM, nq};
    s.base.temp = temp_c + CB_ZERO_CELSIUS_K;
    s.threads = 2;
    cb_error err;
    if (cb_map_run(model, &s, map, &err) != CB_OK)
        fail_msg("cb_map_run: %s", err.message);
}

/* ---- a reader of the CombiTable2D text format ("#1"; "double NAME(R,C)"
 * then R rows of C numbers; '#' lines are comments) ------------------------ */

typedef struct combi {
    char name[64];
    int rows, cols;
    double *v; /* rows x cols, row-major */
} combi;

/* Read every table of path into t[0..max-1]; returns the count, -1 on a
 * format error (reported through cmocka). */
static int combi_read(const char *path, combi *t, int max)
{
    FILE *f = fopen(path, "r");
    assert_non_null(f);
    char line[65536];
    assert_non_null(fgets(line, sizeof line, f));
    assert_string_equal(line, "#1\n"); /* the format's version line, first */
    int n = 0;
    while (fgets(line, sizeof line, f)) {
        if (line[0] == '#' || line[0] == '\n')
            continue;
        assert_true(n < max);
        combi *c = &t[n];
        assert_int_equal(sscanf(line, "double %63[A-Za-z0-9_](%d,%d)", c->name, &c->rows, &c->cols), 3);
        assert_true(c->rows >= 2 && c->cols >= 2);
        c->v = calloc((size_t)c->rows * (size_t)c->cols, sizeof *c->v);
        assert_non_null(c->v);
        for (int k = 0; k < c->rows * c->cols; k++)
            assert_int_equal(fscanf(f, "%lf", &c->v[k]), 1);
        n++;
    }
    fclose(f);
    return n;
}

static const combi *combi_find(const combi *t, int n, const char *name)
{
    for (int k = 0; k < n; k++)
        if (!strcmp(t[k].name, name))
            return &t[k];
    fail_msg("no table '%s' in map.combi.txt", name);
    return NULL;
}

static void assert_close(double got, double want, double rel)
{
    if (!(fabs(got - want) <= rel * fmax(fabs(want), 1e-12)))
        fail_msg("%.12g != %.12g (relative tolerance %g)", got, want, rel);
}

/* map.combi.txt read back: the grid axes in SI in the first row (Q1) and
 * column (p1), corner 0, and every table's value the map's at that point. */
static void test_combi_round_trip(void **state)
{
    (void)state;
    cb_map map;
    run_map(6, 5, 50.0, &map);
    char dir[256], path[400];
    assert_int_equal(testkit_scratch(dir, sizeof dir, "cb_map_pictures"), 0);
    cb_write_options o;
    cb_write_options_default(&o);
    o.plots = 0;
    cb_write_report rep;
    cb_error err;
    assert_int_equal(cb_map_write(&map, model, dir, &o, &rep, &err), CB_OK);
    snprintf(path, sizeof path, "%s/map.combi.txt", dir);
    combi t[8];
    const int n = combi_read(path, t, 8);
    assert_int_equal(n, 4);
    const char *const names[4] = {"efficiency", "pressure_ratio", "p2", "q2"};
    for (int k = 0; k < 4; k++) {
        const combi *c = combi_find(t, n, names[k]);
        assert_int_equal(c->rows, map.n_p1 + 1);
        assert_int_equal(c->cols, map.n_q1 + 1);
        assert_true(c->v[0] == 0.0);
        for (int j = 0; j < map.n_q1; j++) /* first row: Q1 in m3/s, rising */
            assert_close(c->v[1 + j], map.q1[j], 1e-9);
        for (int i = 0; i < map.n_p1; i++) { /* first column: p1 in Pa, rising */
            assert_close(c->v[(i + 1) * c->cols], map.p1[i], 1e-9);
            if (i > 0)
                assert_true(c->v[(i + 1) * c->cols] > c->v[i * c->cols]);
        }
        for (int i = 0; i < map.n_p1; i++)
            for (int j = 0; j < map.n_q1; j++) {
                const cb_point *p = cb_map_at(&map, i, j);
                const double want = k == 0 ? p->efficiency : k == 1 ? p->pressure_ratio
                                    : k == 2 ? p->p2 : p->q2;
                assert_close(c->v[(i + 1) * c->cols + 1 + j], want, 1e-9);
            }
    }
    /* the tables are in SI: the efficiency is the power ratio of the p2 and
     * q2 tables over the grid axes, wherever the machine delivers */
    const combi *e = combi_find(t, n, "efficiency"), *p2 = combi_find(t, n, "p2"),
                *q2 = combi_find(t, n, "q2");
    for (int i = 0; i < map.n_p1; i++)
        for (int j = 0; j < map.n_q1; j++) {
            const int at = (i + 1) * e->cols + 1 + j;
            if (q2->v[at] > 0.0)
                assert_close(e->v[at], p2->v[at] * q2->v[at] / (e->v[(i + 1) * e->cols] * e->v[1 + j]),
                             1e-6);
        }
    for (int k = 0; k < n; k++)
        free(t[k].v);
    testkit_remove_tree(dir);
    cb_map_free(&map);
}

/* The "set cbrange" line of DIR/NAME.gp into buf. */
static void cbrange_of(const char *dir, const char *name, char *buf, size_t n)
{
    char path[160], line[120];
    snprintf(path, sizeof path, "%s/%s.gp", dir, name);
    FILE *f = fopen(path, "r");
    assert_non_null(f);
    buf[0] = '\0';
    while (fgets(line, sizeof line, f))
        if (!strncmp(line, "set cbrange", 11))
            snprintf(buf, n, "%s", line);
    fclose(f);
    assert_true(buf[0] != '\0');
}

/* Two maps at different temperatures: with fixed ranges their pictures have
 * the same colour scale, the given one; without, each its own. */
static void test_fixed_ranges(void **state)
{
    (void)state;
    cb_map cold, hot;
    run_map(8, 8, 30.0, &cold);
    run_map(8, 8, 90.0, &hot);
    char d1[256], d2[256], r1[400], r2[400];
    assert_int_equal(testkit_scratch(d1, sizeof d1, "cb_map_pictures"), 0);
    assert_int_equal(testkit_scratch(d2, sizeof d2, "cb_map_pictures"), 0);
    cb_write_options o;
    cb_write_options_default(&o);
    cb_error err;
    assert_int_equal(cb_map_write(&cold, model, d1, &o, NULL, &err), CB_OK);
    assert_int_equal(cb_map_write(&hot, model, d2, &o, NULL, &err), CB_OK);
    cbrange_of(d1, "map_pressure_ratio", r1, sizeof r1);
    cbrange_of(d2, "map_pressure_ratio", r2, sizeof r2);
    assert_string_not_equal(r1, r2); /* the data's own ranges differ (thinner oil, more leakage) */

    o.map_efficiency = (cb_plot_range){0.0, 0.8};
    o.map_pressure_ratio = (cb_plot_range){1.0, 3.5};
    o.map_q2 = (cb_plot_range){0.0, 25.0};
    assert_int_equal(cb_map_write(&cold, model, d1, &o, NULL, &err), CB_OK);
    assert_int_equal(cb_map_write(&hot, model, d2, &o, NULL, &err), CB_OK);
    const char *const pics[3] = {"map_efficiency", "map_pressure_ratio", "map_q2"};
    const char *const want[3] = {"set cbrange [0:0.8]\n", "set cbrange [1:3.5]\n", "set cbrange [0:25]\n"};
    for (int k = 0; k < 3; k++) {
        cbrange_of(d1, pics[k], r1, sizeof r1);
        cbrange_of(d2, pics[k], r2, sizeof r2);
        assert_string_equal(r1, want[k]);
        assert_string_equal(r2, want[k]);
    }
    testkit_remove_tree(d1);
    testkit_remove_tree(d2);

    /* min >= max, or not a number: refused, nothing written */
    char d3[256];
    assert_int_equal(testkit_scratch(d3, sizeof d3, "cb_map_pictures"), 0);
    char sub[400];
    snprintf(sub, sizeof sub, "%s/out", d3);
    o.map_q2 = (cb_plot_range){5.0, 5.0};
    assert_int_equal(cb_map_write(&cold, model, sub, &o, NULL, &err), CB_ERR_RANGE);
    assert_string_equal(err.param, "write.map_q2");
    o.map_q2 = (cb_plot_range){0.0, 0.0}; /* both 0: the data's range */
    o.map_efficiency = (cb_plot_range){NAN, 1.0};
    assert_int_equal(cb_map_write(&cold, model, sub, &o, NULL, &err), CB_ERR_RANGE);
    assert_string_equal(err.param, "write.map_efficiency");
    assert_int_equal(access(sub, F_OK), -1);
    testkit_remove_tree(d3);
    cb_map_free(&cold);
    cb_map_free(&hot);
}

/* The rows of the inline datablock `name` of a script: the numbers of each
 * line between "NAME << EOD" and "EOD" (quoted labels skipped) into v, up
 * to cols a row; returns the row count. */
static int datablock(const char *path, const char *name, double *v, int cols, int max_rows)
{
    FILE *f = fopen(path, "r");
    assert_non_null(f);
    char line[1024], start[64];
    snprintf(start, sizeof start, "%s << EOD\n", name);
    int in = 0, rows = 0;
    while (fgets(line, sizeof line, f)) {
        if (!in) {
            in = !strcmp(line, start);
            continue;
        }
        if (!strcmp(line, "EOD\n"))
            break;
        if (line[0] == '#')
            continue;
        assert_true(rows < max_rows);
        char *s = line;
        if (*s == '"') /* a label */
            s = strchr(s + 1, '"') + 1;
        for (int c = 0; c < cols; c++) {
            char *end;
            v[rows * cols + c] = strtod(s, &end);
            assert_true(end != s);
            s = end;
        }
        rows++;
    }
    fclose(f);
    assert_true(in);
    return rows;
}

/* Where every watt goes: the bar chart of a point holds each of its losses
 * once, and their sum is the point's total loss; along the map's middle Q1
 * row the stacked shares of the losses and the power out add up to the
 * power in (the energy balance, to the solver's balance error). */
static void test_losses_pictures(void **state)
{
    (void)state;
    cb_map map;
    run_map(9, 5, 50.0, &map);
    char dir[256], path[400];
    assert_int_equal(testkit_scratch(dir, sizeof dir, "cb_map_pictures"), 0);
    const cb_point *p = cb_map_at(&map, 4, 2);
    assert_int_equal(p->status, CB_POINT_OK);
    cb_write_report rep;
    memset(&rep, 0, sizeof rep);
    cb_error err;
    assert_int_equal(cb_point_losses_plot(p, dir, "losses", &rep, &err), CB_OK);
    assert_string_equal(rep.files[0], "losses.gp");
    snprintf(path, sizeof path, "%s/losses.gp", dir);
    double bars[CB_LOSS_COUNT * 2];
    assert_int_equal(datablock(path, "$losses", bars, 2, CB_LOSS_COUNT), CB_LOSS_COUNT);
    double sum = 0.0;
    for (int k = 0; k < CB_LOSS_COUNT; k++) {
        sum += bars[2 * k];
        if (k > 0) /* largest at the top: ascending along y */
            assert_true(bars[2 * k] >= bars[2 * (k - 1)]);
    }
    assert_close(sum, cb_losses_total(&p->losses), 1e-4);

    cb_write_options o;
    cb_write_options_default(&o);
    memset(&rep, 0, sizeof rep);
    assert_int_equal(cb_map_write(&map, model, dir, &o, &rep, &err), CB_OK);
    /* the SVGs are drawn, not bitmaps scaled up (which viewers blur) */
    static const char *const svgs[] = {"map_efficiency", "map_pressure_ratio", "map_q2",
                                       "map_regions", "map_losses"};
    for (size_t k = 0; rep.images && k < sizeof svgs / sizeof svgs[0]; k++) {
        snprintf(path, sizeof path, "%s/%s.svg", dir, svgs[k]);
        FILE *f = fopen(path, "r");
        assert_non_null(f);
        char line[4096];
        while (fgets(line, sizeof line, f))
            if (strstr(line, "<image"))
                fail_msg("%s.svg holds a bitmap", svgs[k]);
        fclose(f);
    }
    snprintf(path, sizeof path, "%s/map_losses.gp", dir);
    enum { COLS = CB_LOSS_COUNT + 3 };
    double rows[16 * COLS];
    const int n = datablock(path, "$shares", rows, COLS, 16);
    int running = 0;
    for (int i = 0; i < map.n_p1; i++) {
        const cb_region r = cb_point_region(cb_map_at(&map, i, map.n_q1 / 2));
        running += r != CB_REGION_INOPERABLE && r != CB_REGION_NOT_CONVERGED;
    }
    assert_int_equal(n, running);
    assert_true(n >= 2);
    for (int i = 0; i < n; i++) {
        const double *row = &rows[i * COLS];
        for (int c = 2; c < COLS; c++) /* stacked: never going down */
            assert_true(row[c] >= row[c - 1] - 1e-9);
        if (fabs(row[COLS - 1] - 100.0) > 0.5)
            fail_msg("p1 %g bar: losses + power out = %g %% of the power in", row[0], row[COLS - 1]);
    }
    testkit_remove_tree(dir);
    cb_map_free(&map);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_combi_round_trip),
        cmocka_unit_test(test_fixed_ranges),
        cmocka_unit_test(test_losses_pictures),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
