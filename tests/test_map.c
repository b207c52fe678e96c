/* camboost: tests of the (p1, Q1) map study (src/study_map.c, paper
 * §4.1–4.2, figs. 13–16).
 *
 * The map is nothing but cb_point_solve over a grid, in parallel: so every
 * point of it must be bitwise the point solved alone, whatever the thread
 * count (the CLI's CSV is byte-identical for any --threads), the grid must
 * hold both of its ends exactly, and the inoperable corner of paper fig. 16
 * (high inlet flow, low inlet pressure) must come out as such. Comparisons
 * are bitwise (tolerance zero): the same arithmetic on the same inputs. */
#include "camboost/units.h"
#include "camboost/study.h"

#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include <cmocka.h>

#include "camboost/camboost.h"
#include "camboost/design.h"
#include "camboost/point.h"
#include "testkit.h"


static cb_model *model;

static int setup(void **state)
{
    (void)state;
    return testkit_reference_model(M_PI / 180.0, &model);
}

static int teardown(void **state)
{
    (void)state;
    cb_model_free(model);
    return 0;
}

static cb_conditions base_conditions(void)
{
    cb_conditions c;
    cb_conditions_default(&c); /* p3 = 20 bar, 50 degC, all losses */
    return c;
}

/* Bitwise equality of two doubles (NaN-safe, -0 != +0). */
static int same_bits(double a, double b) { return memcmp(&a, &b, sizeof a) == 0; }

#define CHECK(field)                                                                        \
    do {                                                                                    \
        if (!same_bits(a->field, b->field))                                                 \
            fail_msg("%s: %s = %.17g vs %.17g (p1 %g bar, Q1 %g L/min)", what, #field,      \
                     a->field, b->field, a->p1 / CB_BAR, a->q1 / CB_LPM);                         \
    } while (0)

/* Every output of two points bitwise equal. */
static void assert_same_point(const cb_point *a, const cb_point *b, const char *what)
{
    assert_int_equal(a->status, b->status);
    assert_string_equal(a->reason, b->reason);
    assert_int_equal(a->reverse, b->reverse);
    assert_int_equal(a->liftoff_steps, b->liftoff_steps);
    assert_int_equal(a->iterations, b->iterations);
    CHECK(p1); CHECK(p2); CHECK(p3); CHECK(q1); CHECK(q2); CHECK(q3);
    CHECK(omega); CHECK(speed_rpm); CHECK(pressure_ratio); CHECK(flow_ratio);
    CHECK(efficiency); CHECK(efficiency_ideal); CHECK(q2_ripple_pct); CHECK(q1_ripple_pct);
    CHECK(min_p3); CHECK(min_chamber_pressure); CHECK(power_in); CHECK(power_out);
    CHECK(balance_error); CHECK(q_leak_13); CHECK(q_leak_23); CHECK(q_leak_21);
    CHECK(q_comp_head); CHECK(q_comp_foot); CHECK(torque_pistons); CHECK(torque_bearing);
    CHECK(bearing_radial_load); CHECK(bearing_axial_load); CHECK(viscosity); CHECK(density);
    for (int i = 0; i < CB_LOSS_COUNT; i++)
        if (!same_bits(cb_loss_value(&a->losses, i), cb_loss_value(&b->losses, i)))
            fail_msg("%s: loss %s differs", what, cb_loss_name(i));
}

static void run_map(const cb_grid *gp, const cb_grid *gq, int threads, cb_map *out)
{
    const cb_conditions c = base_conditions();
    cb_error err;
    cb_status st = cb_map_run(model, &(cb_map_settings){.base = c, .p1 = *gp, .q1 = *gq, .threads = threads}, out, &err);
    if (st != CB_OK)
        fail_msg("cb_map_run: %s", err.message);
}

/* Each point of a 4 x 3 map is bitwise the point solved on its own with the
 * map's documented first guess (cb_map_guess_row from its left neighbours): the
 * map adds nothing else (no shared state between points). And the warm
 * start changes nothing physical: a cold solve agrees to the solver's
 * tolerance (1e-7 relative on the pressure; 1e-6 allowed). */
static void test_map_equals_point_by_point(void **state)
{
    (void)state;
    const cb_grid gp = {60 * CB_BAR, 300 * CB_BAR, 4}, gq = {5 * CB_LPM, 50 * CB_LPM, 3};
    cb_map map;
    run_map(&gp, &gq, 2, &map);
    assert_int_equal(map.n_p1, 4);
    assert_int_equal(map.n_q1, 3);
    cb_conditions c = base_conditions();
    for (int j = 0; j < map.n_q1; j++)
        for (int i = 0; i < map.n_p1; i++) {
            c.form = CB_FORM_P1_Q1;
            c.p1 = map.p1[i];
            c.q1 = map.q1[j];
            c.guess = cb_map_guess_row(i > 1 ? cb_map_at(&map, i - 2, j) : NULL,
                                       i > 0 ? cb_map_at(&map, i - 1, j) : NULL, c.p1, c.p3);
            cb_point alone, cold;
            cb_error err;
            assert_int_equal(cb_point_solve(model, &c, &alone, NULL, &err), CB_OK);
            cb_conditions cc = c;
            cc.guess = 0.0;
            assert_int_equal(cb_point_solve(model, &cc, &cold, NULL, &err), CB_OK);
            assert_int_equal(cold.status, alone.status);
            assert_true(fabs(cold.p2 - alone.p2) <= 1e-6 * alone.p2);
            assert_true(fabs(cold.efficiency - alone.efficiency) <= 1e-6 * fmax(alone.efficiency, 1e-3));
            const cb_point *p = cb_map_at(&map, i, j);
            /* the layout is [i_q1 * n_p1 + i_p1] */
            assert_ptr_equal(p, &map.points[j * map.n_p1 + i]);
            /* the known pressure is carried through; the point's q1 is the
             * solver's own account of the feed, equal to round-off */
            assert_true(same_bits(p->p1, map.p1[i]));
            assert_true(fabs(p->q1 - map.q1[j]) <= 1e-12 * map.q1[j]);
            assert_same_point(p, &alone, "map vs cb_point_solve");
        }
    cb_map_free(&map);
}

/* 1, 2 and "all cores" threads give bitwise the same map. */
static void test_map_independent_of_thread_count(void **state)
{
    (void)state;
    const cb_grid gp = {50 * CB_BAR, 400 * CB_BAR, 5}, gq = {2 * CB_LPM, 60 * CB_LPM, 4};
    cb_map m1, m2, m0;
    run_map(&gp, &gq, 1, &m1);
    run_map(&gp, &gq, 2, &m2);
    run_map(&gp, &gq, 0, &m0);
    for (int k = 0; k < 20; k++) {
        assert_same_point(&m1.points[k], &m2.points[k], "1 vs 2 threads");
        assert_same_point(&m1.points[k], &m0.points[k], "1 vs all threads");
    }
    cb_map_free(&m1);
    cb_map_free(&m2);
    cb_map_free(&m0);
}

/* Both ends of a grid are in it exactly (not from + (n-1)*step with its
 * round-off), evenly spaced between; n = 1 is the single value. */
static void test_grid_values_inclusive(void **state)
{
    (void)state;
    const cb_grid g = {0.1, 0.7, 7}; /* 0.1 + 6 * 0.1 != 0.7 in binary */
    assert_true(cb_grid_value(&g, 0) == 0.1);
    assert_true(cb_grid_value(&g, 6) == 0.7);
    for (int i = 1; i < 6; i++)
        assert_true(fabs(cb_grid_value(&g, i) - (0.1 + 0.1 * i)) < 1e-15);
    const cb_grid one = {5.0, 5.0, 1};
    assert_true(cb_grid_value(&one, 0) == 5.0);

    const cb_grid gp = {50 * CB_BAR, 400 * CB_BAR, 3}, gq = {2 * CB_LPM, 60 * CB_LPM, 2};
    cb_map map;
    run_map(&gp, &gq, 2, &map);
    assert_true(map.p1[0] == 50 * CB_BAR && map.p1[2] == 400 * CB_BAR);
    assert_true(map.p1[1] == 225 * CB_BAR);
    assert_true(map.q1[0] == 2 * CB_LPM && map.q1[1] == 60 * CB_LPM);
    cb_map_free(&map);
}

/* Malformed grids and conditions are refused up front with a message naming
 * the quantity, and leave the output empty. */
static void test_bad_input_rejected(void **state)
{
    (void)state;
    const cb_conditions c = base_conditions();
    const cb_grid ok = {50 * CB_BAR, 100 * CB_BAR, 2};
    const cb_grid bad[] = {
        {50 * CB_BAR, 100 * CB_BAR, 0},      /* n < 1 */
        {100 * CB_BAR, 50 * CB_BAR, 3},      /* to below from */
        {50 * CB_BAR, 100 * CB_BAR, 1},      /* one point, two values */
        {NAN, 100 * CB_BAR, 3},           /* not a number */
        {50 * CB_BAR, 100 * CB_BAR, CB_GRID_MAX + 1},
    };
    cb_map map;
    cb_error err;
    for (size_t k = 0; k < sizeof bad / sizeof bad[0]; k++) {
        memset(&map, 0xff, sizeof map);
        assert_int_equal(cb_map_run(model, &(cb_map_settings){.base = c, .p1 = bad[k], .q1 = ok, .threads = 1}, &map, &err),
                         CB_ERR_INPUT);
        assert_non_null(strstr(err.message, "p1 grid"));
        assert_null(map.points);
        assert_int_equal(map.n_p1, 0);
    }
    /* p1 not above p3 (20 bar): the solver's own check, naming p1 */
    const cb_grid low = {10 * CB_BAR, 100 * CB_BAR, 3}, gq = {5 * CB_LPM, 10 * CB_LPM, 2};
    assert_int_equal(cb_map_run(model, &(cb_map_settings){.base = c, .p1 = low, .q1 = gq, .threads = 1}, &map, &err), CB_ERR_RANGE);
    assert_non_null(strstr(err.message, "p1"));
    assert_null(map.points);
    /* a flow of zero */
    const cb_grid zero = {0.0, 10 * CB_LPM, 3};
    assert_int_equal(cb_map_run(model, &(cb_map_settings){.base = c, .p1 = ok, .q1 = zero, .threads = 1}, &map, &err), CB_ERR_RANGE);
    assert_non_null(strstr(err.message, "q1"));
    cb_map_free(&map); /* on a zeroed map: harmless */
    cb_map_free(NULL);
}

/* A map that fails leaves *out empty: every field zero (no grid arrays, no
 * points, no counts) and no best point (-1), whatever it held before. */
static void assert_map_empty(const cb_map *map)
{
    cb_map empty;
    memset(&empty, 0, sizeof empty);
    empty.best = -1;
    assert_memory_equal(map, &empty, sizeof empty);
}

/* The failure path: bad base conditions (a temperature outside the oil's
 * range, p3 negative or not a number), a bad Q1 grid, a Q1 grid with
 * negative flows, and missing arguments each fail with a status and a
 * message naming the quantity, before any point is solved, leaving *out
 * empty even when it held garbage; a failed run does not stop the next good
 * one on the same model. */
static void test_failure_leaves_the_map_empty(void **state)
{
    (void)state;
    const cb_grid gp = {60 * CB_BAR, 200 * CB_BAR, 3}, gq = {5 * CB_LPM, 20 * CB_LPM, 2};
    cb_map_settings ok = {.base = base_conditions(), .p1 = gp, .q1 = gq, .threads = 2};
    cb_map_settings hot = ok, neg = ok, nan3 = ok, bad_q = ok, neg_q = ok;
    hot.base.temp = 200.0 + CB_ZERO_CELSIUS_K;
    neg.base.p3 = -1 * CB_BAR;
    nan3.base.p3 = NAN;
    bad_q.q1 = (cb_grid){20 * CB_LPM, 5 * CB_LPM, 2};
    neg_q.q1 = (cb_grid){-5 * CB_LPM, 5 * CB_LPM, 3};
    const struct {
        const cb_map_settings *s;
        cb_status status;
        const char *phrase;
    } cases[] = {
        {&hot, CB_ERR_RANGE, "temp"},
        {&neg, CB_ERR_RANGE, "p3"},
        {&nan3, CB_ERR_RANGE, "p3"},
        {&bad_q, CB_ERR_INPUT, "q1 grid"},
        {&neg_q, CB_ERR_RANGE, "q1"},
    };
    cb_map map;
    for (size_t k = 0; k < sizeof cases / sizeof cases[0]; k++) {
        memset(&map, 0xa5, sizeof map);
        cb_error err = {0};
        const cb_status st = cb_map_run(model, cases[k].s, &map, &err);
        if (st != cases[k].status || !strstr(err.message, cases[k].phrase))
            fail_msg("case %zu: status %d, message \"%s\"; want %d naming \"%s\"", k, (int)st,
                     err.message, (int)cases[k].status, cases[k].phrase);
        assert_map_empty(&map);
    }
    cb_error err = {0};
    memset(&map, 0xa5, sizeof map);
    assert_int_equal(cb_map_run(NULL, &ok, &map, &err), CB_ERR_INPUT);
    assert_map_empty(&map);
    assert_int_equal(cb_map_run(model, &ok, NULL, &err), CB_ERR_INPUT);
    /* and the model is still good */
    assert_int_equal(cb_map_run(model, &ok, &map, &err), CB_OK);
    assert_int_equal(map.n_p1 * map.n_q1, 6);
    cb_map_free(&map);
    assert_map_empty(&map);
}

/* The corner of high inlet flow and low inlet pressure is inoperable (paper
 * §4.2, fig. 16: friction takes more than p1 can drive): reported as such,
 * with efficiency 0 (fig. 13), no delivery and no speed; the opposite corner
 * (high pressure, low flow) runs. 40 bar and 80 L/min is well inside that
 * region for the reference design (it starts near 50 bar at 53 L/min). */
static void test_inoperable_corner_reported(void **state)
{
    (void)state;
    const cb_grid gp = {40 * CB_BAR, 200 * CB_BAR, 3}, gq = {5 * CB_LPM, 80 * CB_LPM, 3};
    cb_map map;
    run_map(&gp, &gq, 2, &map);
    const cb_point *corner = cb_map_at(&map, 0, 2);
    assert_true(map.p1[0] == 40 * CB_BAR && map.q1[2] == 80 * CB_LPM);
    assert_int_equal(corner->status, CB_POINT_INOPERABLE);
    assert_true(corner->efficiency == 0.0);
    assert_true(corner->q2 == 0.0);
    assert_true(corner->speed_rpm == 0.0);
    const cb_point *good = cb_map_at(&map, 2, 0);
    assert_int_equal(good->status, CB_POINT_OK);
    assert_true(good->efficiency > 0.3 && good->efficiency < good->efficiency_ideal);
    assert_true(good->pressure_ratio > 1.0);
    cb_map_free(&map);
}

static void count_progress(void *ctx, size_t n) { *(size_t *)ctx += n; }

/* The progress callback accounts for every point exactly once. */
static void test_progress_counts_every_point(void **state)
{
    (void)state;
    const cb_conditions c = base_conditions();
    const cb_grid gp = {60 * CB_BAR, 300 * CB_BAR, 3}, gq = {5 * CB_LPM, 50 * CB_LPM, 3};
    size_t done = 0;
    cb_map map;
    cb_error err;
    assert_int_equal(cb_map_run(model, &(cb_map_settings){.base = c, .p1 = gp, .q1 = gq, .threads = 2, .progress = count_progress, .progress_ctx = &done}, &map, &err),
                     CB_OK);
    assert_int_equal(done, 9);
    cb_map_free(&map);
    assert_null(map.points);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_map_equals_point_by_point),
        cmocka_unit_test(test_map_independent_of_thread_count),
        cmocka_unit_test(test_grid_values_inclusive),
        cmocka_unit_test(test_bad_input_rejected),
        cmocka_unit_test(test_failure_leaves_the_map_empty),
        cmocka_unit_test(test_inoperable_corner_reported),
        cmocka_unit_test(test_progress_counts_every_point),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
