/* camboost: tests of the sweep's designs of experiments and its rows
 * (src/sweep.c, src/sweep_write.c).
 *
 * The designs are checked against the properties that define them, not the
 * code's arithmetic: a Latin hypercube puts exactly one sample in each of
 * the n strata of every key; the Sobol designs follow the GSL sequence in
 * order and, as a (t, m, s)-net in base 2 (with the origin GSL leaves out),
 * fill a 4 x 4 grid of two keys one point per cell; a full factorial has the product of
 * the level counts, every combination once; an infeasible variant is a row
 * with its reason, never dropped; a bad sweep file names its file, line and
 * key. */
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

#include <gsl/gsl_qrng.h>

#include "camboost/camboost.h"

static cb_sweep_settings *settings(int method, int samples)
{
    cb_sweep_settings *s = malloc(sizeof *s);
    assert_non_null(s);
    cb_sweep_settings_default(s);
    s->method = method;
    s->samples = samples;
    s->step = 4.0 * CB_DEG;
    return s;
}

static void add_range(cb_sweep_settings *s, const char *name, const char *text)
{
    cb_error err = CB_ERROR_INIT;
    if (cb_param_range_parse(name, text, &s->range[s->nkeys], &err) != CB_OK)
        fail_msg("%s = %s: %s", name, text, err.message);
    s->nkeys++;
}

static double *all_values(const cb_sweep_settings *s, size_t n)
{
    double *v = malloc(n * (size_t)s->nkeys * sizeof *v);
    assert_non_null(v);
    cb_error err = CB_ERROR_INIT;
    for (size_t i = 0; i < n; i++)
        if (cb_sweep_design_values(s, i, v + i * (size_t)s->nkeys, &err) != CB_OK)
            fail_msg("design %zu: %s", i, err.message);
    return v;
}

/* LHS: n samples, n equal strata per key, each stratum hit exactly once. */
static void lhs_has_one_sample_per_stratum(void **state)
{
    (void)state;
    const int n = 23;
    cb_sweep_settings *s = settings(CB_SWEEP_LHS, n);
    add_range(s, "cam.stroke_mm", "6:10");
    add_range(s, "piston.head_diameter_mm", "20:28");
    add_range(s, "cam.base_radius_mm", "40:60");
    assert_int_equal(cb_sweep_count(s, NULL), (size_t)n);
    double *v = all_values(s, (size_t)n);
    for (int k = 0; k < s->nkeys; k++) {
        int hits[64] = {0};
        const cb_param_range *r = &s->range[k];
        for (int i = 0; i < n; i++) {
            const double x = v[i * s->nkeys + k];
            assert_true(x >= r->lo && x <= r->hi);
            int b = (int)floor((x - r->lo) / (r->hi - r->lo) * n);
            hits[b < n ? b : n - 1]++;
        }
        for (int b = 0; b < n; b++)
            if (hits[b] != 1)
                fail_msg("key %s: stratum %d holds %d samples", r->name, b, hits[b]);
    }
    /* another seed, another design; the same seed, the same design */
    s->seed = 2;
    double *w = all_values(s, (size_t)n);
    assert_true(memcmp(v, w, (size_t)n * 3 * sizeof *v) != 0);
    s->seed = 1;
    double *u = all_values(s, (size_t)n);
    assert_memory_equal(v, u, (size_t)n * 3 * sizeof *v);
    free(u);
    free(w);
    free(v);
    free(s);
}

/* Sobol: the GSL sequence in order, and a 4 x 4 net of the first 16. */
static void sobol_follows_gsl_and_covers_the_box(void **state)
{
    (void)state;
    const int n = 16;
    cb_sweep_settings *s = settings(CB_SWEEP_SOBOL, n);
    add_range(s, "cam.stroke_mm", "6:10");
    add_range(s, "piston.head_diameter_mm", "20:28");
    double *v = all_values(s, (size_t)n);
    gsl_qrng *q = gsl_qrng_alloc(gsl_qrng_sobol, 2);
    int cell[4][4] = {{0}};
    for (int i = 0; i < n; i++) {
        double u[2];
        gsl_qrng_get(q, u);
        double t[2];
        for (int k = 0; k < 2; k++) {
            const cb_param_range *r = &s->range[k];
            t[k] = (v[i * 2 + k] - r->lo) / (r->hi - r->lo);
            if (fabs(t[k] - u[k]) > 1e-12)
                fail_msg("design %d key %d: unit coordinate %.15g, GSL %.15g", i, k, t[k], u[k]);
        }
        /* the net property of the designs themselves (their stroke and
         * head diameter in their ranges), not of GSL's numbers */
        if (i < 15)
            cell[(int)(t[0] * 4)][(int)(t[1] * 4)]++;
    }
    gsl_qrng_free(q);
    /* GSL's sequence starts after the origin (0, 0): with it, the first 16
     * points are a net, so the first 15 fill every cell of the 4 x 4 grid
     * once except the origin's */
    for (int a = 0; a < 4; a++)
        for (int b = 0; b < 4; b++)
            if (cell[a][b] != (a == 0 && b == 0 ? 0 : 1))
                fail_msg("cell (%d, %d) of the 4 x 4 grid holds %d of the first 15 Sobol points",
                         a, b, cell[a][b]);
    free(v);
    free(s);
}

/* Sobol with an integer key: its values are its levels, each used. */
static void sobol_maps_integer_keys_onto_levels(void **state)
{
    (void)state;
    cb_sweep_settings *s = settings(CB_SWEEP_SOBOL, 12);
    add_range(s, "machine.pistons", "3:5");
    add_range(s, "cam.stroke_mm", "6:10");
    double *v = all_values(s, 12);
    int seen[8] = {0};
    for (int i = 0; i < 12; i++) {
        const double p = v[i * 2];
        assert_true(p == 3.0 || p == 4.0 || p == 5.0);
        seen[(int)p]++;
    }
    assert_true(seen[3] > 0 && seen[4] > 0 && seen[5] > 0);
    free(v);
    free(s);
}

/* Factorial: the product of the levels, every combination exactly once. */
static void factorial_is_every_combination(void **state)
{
    (void)state;
    cb_sweep_settings *s = settings(CB_SWEEP_FACTORIAL, 0);
    add_range(s, "machine.pistons", "3:5");        /* 3 whole values */
    add_range(s, "cam.stroke_mm", "6:10:2");       /* 2 levels */
    add_range(s, "piston.head_diameter_mm", "20,22,24,26"); /* 4 */
    const size_t n = cb_sweep_count(s, NULL);
    assert_int_equal(n, 24);
    double *v = all_values(s, n);
    for (size_t i = 0; i < n; i++)
        for (size_t j = 0; j < i; j++)
            if (memcmp(v + i * 3, v + j * 3, 3 * sizeof *v) == 0)
                fail_msg("designs %zu and %zu are the same combination", j, i);
    free(v);
    /* a factorial key without levels is refused, naming it */
    cb_sweep_settings *t = settings(CB_SWEEP_FACTORIAL, 0);
    add_range(t, "cam.stroke_mm", "6:10");
    cb_error err = CB_ERROR_INIT;
    assert_int_equal(cb_sweep_count(t, &err), 0);
    assert_non_null(strstr(err.message, "cam.stroke_mm"));
    free(t);
    free(s);
}

/* An infeasible variant is a row with its reason, in its place. */
static void infeasible_variant_is_a_row_with_its_reason(void **state)
{
    (void)state;
    cb_sweep_settings *s = settings(CB_SWEEP_FACTORIAL, 0);
    add_range(s, "piston.head_diameter_mm", "10,24.6"); /* 10 mm is below the foot */
    s->threads = 1;
    cb_sweep_result r;
    cb_error err = CB_ERROR_INIT;
    if (cb_sweep_run(s, &r, &err) != CB_OK)
        fail_msg("sweep: %s", err.message);
    assert_int_equal(r.n, 2);
    const cb_evaluation *bad = cb_sweep_evaluation(&r, 0), *good = cb_sweep_evaluation(&r, 1);
    assert_int_equal(bad->status, CB_EVAL_INFEASIBLE);
    if (!strstr(bad->reason, "head_diameter_mm"))
        fail_msg("reason does not name the key: %s", bad->reason);
    assert_int_equal(good->status, CB_EVAL_OK);
    assert_true(good->efficiency > 0.3 && good->efficiency < 1.0);
    assert_int_equal(cb_sweep_best(&r), 1);
    cb_sweep_free(&r);
    free(s);
}

static void write_file(const char *path, const char *text)
{
    FILE *f = fopen(path, "w");
    assert_non_null(f);
    fputs(text, f);
    fclose(f);
}

static void bad_file(const char *text, const char *const *parts)
{
    char path[] = "/tmp/cb_test_sweep_XXXXXX";
    int fd = mkstemp(path);
    assert_true(fd >= 0);
    close(fd);
    write_file(path, text);
    cb_sweep_settings *s = settings(CB_SWEEP_FACTORIAL, 0);
    cb_error err = CB_ERROR_INIT;
    cb_status st = cb_sweep_load(path, s, &err);
    remove(path);
    if (st == CB_OK)
        fail_msg("accepted:\n%s", text);
    for (; *parts; parts++)
        if (!strstr(err.message, *parts))
            fail_msg("message lacks '%s': %s", *parts, err.message);
    assert_non_null(strstr(err.message, "/tmp/cb_test_sweep_"));
    free(s);
}

static void bad_sweep_files_name_file_line_and_key(void **state)
{
    (void)state;
    bad_file("[sweep]\nmethod = lhs\nsampels = 5\n[vary]\ncam.stroke_mm = 6:8\n",
             (const char *const[]){":3:", "sampels", "samples", NULL});
    bad_file("[sweep]\nmethod = lhs\n[vary]\ncam.stroke_mm = 6:800\n",
             (const char *const[]){":4:", "cam.stroke_mm", "800", NULL});
    bad_file("[sweep]\n[vary]\ncam.stroke_mm = 6:8\n",
             (const char *const[]){":3:", "cam.stroke_mm", "levels", NULL});
    bad_file("[sweep]\nmethod = halton\n[vary]\ncam.stroke_mm = 6:8\n",
             (const char *const[]){":2:", "method", "halton", NULL});
    bad_file("[sweep]\n[vary]\nmachine.pistons = 3,x\n",
             (const char *const[]){":3:", "machine.pistons", "'x'", NULL});
    bad_file("[sweep]\nmethod = lhs\n", (const char *const[]){"no key to vary", NULL});
    bad_file("[sweep]\n[vary]\ncam.stroke_mm = 6,8\n[duty-a]\np1_bar = 200\n",
             (const char *const[]){"q1_lpm", NULL});
}

/* A sweep file read through the one reader: keys, levels, duty. */
static void sweep_file_sets_what_it_says(void **state)
{
    (void)state;
    char path[] = "/tmp/cb_test_sweep_XXXXXX";
    int fd = mkstemp(path);
    assert_true(fd >= 0);
    close(fd);
    write_file(path, "[sweep]\nmethod = sobol\nsamples = 9\nstep_deg = 2\n"
                     "[vary]\ncam.stroke_mm = 6:10\nmachine.pistons = 3,5\n"
                     "[duty-full]\np1_bar = 150\nq1_lpm = 12\n");
    cb_sweep_settings *s = settings(CB_SWEEP_FACTORIAL, 0);
    cb_error err = CB_ERROR_INIT;
    if (cb_sweep_load(path, s, &err) != CB_OK)
        fail_msg("%s", err.message);
    remove(path);
    assert_int_equal(s->method, CB_SWEEP_SOBOL);
    assert_int_equal(cb_sweep_count(s, NULL), 9);
    assert_int_equal(s->nkeys, 2);
    assert_string_equal(s->range[1].name, "machine.pistons");
    assert_int_equal(s->range[1].nlevels, 2);
    assert_int_equal(s->duty.n, 1);
    assert_true(fabs(s->duty.point[0].p1 - 150.0 * CB_BAR) < 1e-6);
    assert_true(fabs(s->step - 2.0 * CB_DEG) < 1e-15);
    free(s);
}

int main(void)
{
    cb_library_init();
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(lhs_has_one_sample_per_stratum),
        cmocka_unit_test(sobol_follows_gsl_and_covers_the_box),
        cmocka_unit_test(sobol_maps_integer_keys_onto_levels),
        cmocka_unit_test(factorial_is_every_combination),
        cmocka_unit_test(infeasible_variant_is_a_row_with_its_reason),
        cmocka_unit_test(bad_sweep_files_name_file_line_and_key),
        cmocka_unit_test(sweep_file_sets_what_it_says),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
