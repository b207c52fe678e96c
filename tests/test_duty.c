/* camboost: tests of duty cycles, design variants and the evaluation of a
 * design over its duty (src/duty.c, src/study_file.c).
 *
 * The evaluation is checked against physics it cannot impose: the pressure
 * ratio never exceeds the ideal transformer's, the efficiency stays within
 * (0, 1), more flow at a fixed pressure turns the block faster; against the
 * meaning of a weight (scaling every weight changes nothing, a point that
 * does not run pulls the duty efficiency down by its share); and on bad
 * input (ranges, files, infeasible variants) every message names the key. */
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

static cb_design *reference(void)
{
    cb_design *d = malloc(sizeof *d);
    assert_non_null(d);
    cb_design_reference(d);
    return d;
}

static void evaluate_ok(const cb_design *d, const cb_duty *duty, cb_evaluation *e)
{
    cb_error err = CB_ERROR_INIT;
    if (cb_design_evaluate(d, duty, 0.0, e, &err) != CB_OK)
        fail_msg("evaluate: %s", err.message);
}

static void reference_duty_obeys_the_ideal_transformer_bound(void **state)
{
    (void)state;
    cb_design *d = reference();
    cb_duty duty;
    cb_duty_default(&duty, d);
    assert_int_equal(duty.n, 3);
    cb_evaluation *e = malloc(sizeof *e);
    evaluate_ok(d, &duty, e);
    assert_int_equal(e->status, CB_EVAL_OK);
    assert_int_equal(e->points, 3);
    assert_true(e->efficiency > 0.5 && e->efficiency < 1.0);
    assert_true(e->efficiency_min <= e->efficiency);
    double r = e->ratio_theoretical;
    assert_true(r > 1.0);
    for (int i = 0; i < duty.n; i++) {
        const cb_duty_point *p = &duty.point[i];
        const cb_point *pt = &e->point[i];
        /* lossless: p2 = p3 + r (p1 - p3); every loss lowers it */
        double ideal = (p->p3 + r * (p->p1 - p->p3)) / p->p1;
        if (!(pt->pressure_ratio < ideal))
            fail_msg("point %s: ratio %.6g not below the ideal %.6g", p->name,
                     pt->pressure_ratio, ideal);
        assert_true(pt->pressure_ratio <= e->ratio_max && pt->pressure_ratio >= e->ratio_min);
    }
    /* half the flow at the rated pressure turns the block slower */
    assert_true(e->point[2].speed_rpm < e->point[0].speed_rpm);
    assert_true(e->speed_max_rpm >= e->point[0].speed_rpm);
    assert_true(e->mass > 1.0 && e->outer_diameter > 0.05);
    free(e);
    free(d);
}

static void weights_are_shares(void **state)
{
    (void)state;
    cb_design *d = reference();
    cb_duty duty, scaled;
    cb_duty_default(&duty, d);
    scaled = duty;
    for (int i = 0; i < scaled.n; i++)
        scaled.point[i].weight *= 7.0;
    cb_evaluation *a = malloc(sizeof *a), *b = malloc(sizeof *b);
    evaluate_ok(d, &duty, a);
    evaluate_ok(d, &scaled, b);
    assert_true(fabs(a->efficiency - b->efficiency) <= 1e-15);
    /* the same inputs give bitwise the same record */
    evaluate_ok(d, &duty, b);
    assert_memory_equal(a, b, sizeof *a);

    /* the duty efficiency is the weighted mean of the points' eq. 14
     * efficiencies, each solved on its own here */
    cb_model *m = NULL;
    cb_error err = CB_ERROR_INIT;
    if (cb_model_create(d, CB_DEG, &m, &err) != CB_OK)
        fail_msg("model: %s", err.message);
    double sum = 0.0, wsum = 0.0, lo = INFINITY, hi = -INFINITY;
    for (int i = 0; i < duty.n; i++) {
        cb_conditions c;
        cb_conditions_default(&c);
        c.p1 = duty.point[i].p1;
        c.q1 = duty.point[i].q1;
        c.p3 = duty.point[i].p3;
        c.temp = duty.point[i].temp;
        cb_point pt;
        if (cb_point_solve(m, &c, &pt, NULL, &err) != CB_OK)
            fail_msg("point %d: %s", i, err.message);
        assert_int_equal(pt.status, CB_POINT_OK);
        sum += duty.point[i].weight * pt.efficiency;
        wsum += duty.point[i].weight;
        lo = fmin(lo, pt.efficiency);
        hi = fmax(hi, pt.efficiency);
    }
    cb_model_free(m);
    if (!(fabs(a->efficiency - sum / wsum) <= 1e-9 * a->efficiency))
        fail_msg("duty efficiency %.12g, weighted mean of the points solved alone %.12g",
                 a->efficiency, sum / wsum);
    assert_true(a->efficiency > lo && a->efficiency < hi);

    /* add a point the feed cannot drive (200 bar, 0.01 L/min: the ring
     * leakage at 200 bar is several times that flow), with the weight of
     * all the others: it delivers nothing (efficiency 0), so the duty
     * efficiency halves */
    cb_duty more = duty;
    cb_duty_point *p = &more.point[more.n++];
    *p = duty.point[0];
    snprintf(p->name, sizeof p->name, "idle");
    p->p1 = 200.0 * CB_BAR;
    p->q1 = 0.01 * CB_LPM;
    p->weight = 1.0;
    evaluate_ok(d, &more, b);
    assert_int_equal(b->points, 4);
    assert_int_equal(b->count[CB_REGION_INOPERABLE], 1);
    assert_true(fabs(b->efficiency - a->efficiency / 2.0) <= 1e-12);
    assert_true(b->efficiency_min == 0.0);
    free(a);
    free(b);
    free(d);
}

static void variant_follows_sizing_rules_or_names_the_key(void **state)
{
    (void)state;
    cb_design *d = reference(), *v = malloc(sizeof *v);
    cb_design_forget_given(d);
    const char *names[] = {"machine.pistons", "machine.lobes"};
    const double values[] = {5, 6};
    cb_error err = CB_ERROR_INIT;
    if (cb_design_variant(d, 2, names, values, v, &err) != CB_OK)
        fail_msg("5/6 variant: %s", err.message);
    assert_int_equal(v->pistons, 5);
    assert_int_equal(v->lobes, 6);
    cb_duty duty;
    cb_duty_default(&duty, v);
    cb_evaluation *e = malloc(sizeof *e);
    evaluate_ok(v, &duty, e);
    assert_int_equal(e->status, CB_EVAL_OK);

    /* a value outside the key's range: refused, naming the key and range */
    const char *bad[] = {"cam.stroke_mm"};
    const double big[] = {1e5};
    cb_design before = *v;
    assert_int_not_equal(cb_design_variant(d, 1, bad, big, v, &err), CB_OK);
    assert_string_equal(err.param, "cam.stroke_mm");
    assert_true(err.has_range);
    assert_memory_equal(&before, v, sizeof before);
    /* an unknown key */
    const char *typo[] = {"cam.strok_mm"};
    assert_int_equal(cb_design_variant(d, 1, typo, values, v, &err), CB_ERR_UNKNOWN_KEY);
    assert_non_null(strstr(err.message, "stroke_mm"));

    /* a design refused by its model is a record, not a failure */
    cb_design broken = *d;
    broken.pistons = 0;
    assert_int_equal(cb_design_evaluate(&broken, &duty, 0.0, e, &err), CB_OK);
    assert_int_equal(e->status, CB_EVAL_INFEASIBLE);
    assert_true(strlen(e->reason) > 0);
    assert_string_equal(cb_evaluation_status_name(e->status), "infeasible");
    free(e);
    free(v);
    free(d);
}

static void ranges_parse_and_refuse(void **state)
{
    (void)state;
    cb_param_range r;
    cb_error err = CB_ERROR_INIT;
    assert_int_equal(cb_param_range_parse("cam.stroke_mm", "4:8", &r, &err), CB_OK);
    assert_true(r.lo == 4.0 && r.hi == 8.0 && r.nlevels == 0 && !r.integer);
    assert_int_equal(cb_param_range_parse("cam.stroke_mm", "4:8:5", &r, &err), CB_OK);
    assert_int_equal(r.nlevels, 5);
    assert_true(r.level[1] == 5.0 && r.level[4] == 8.0);
    assert_int_equal(cb_param_range_parse("machine.pistons", "3, 5,7", &r, &err), CB_OK);
    assert_true(r.integer && r.nlevels == 3 && r.lo == 3 && r.hi == 7);
    assert_int_equal(cb_param_range_parse("machine.pistons", "3:6", &r, &err), CB_OK);
    assert_int_equal(r.nlevels, 4);

    assert_int_equal(cb_param_range_parse("machine.pistons", "2.5:6", &r, &err), CB_ERR_RANGE);
    assert_int_equal(cb_param_range_parse("machine.pistons", "3:90", &r, &err), CB_ERR_RANGE);
    assert_true(err.has_range && err.max == 32);
    assert_string_equal(err.param, "machine.pistons");
    assert_int_equal(cb_param_range_parse("cam.stroke_mm", "8:4", &r, &err), CB_ERR_RANGE);
    assert_int_equal(cb_param_range_parse("cam.stroke_mm", "4:x", &r, &err), CB_ERR_SYNTAX);
    assert_int_equal(cb_param_range_parse("cam.stroke_mm", "4:5:6:7", &r, &err), CB_ERR_SYNTAX);
    assert_int_equal(cb_param_range_parse("cam.stroke_mm", "4,4", &r, &err), CB_ERR_INPUT);
    assert_int_equal(cb_param_range_parse("cam.strok_mm", "4:8", &r, &err), CB_ERR_UNKNOWN_KEY);
    assert_non_null(strstr(err.message, "did you mean"));
    assert_int_equal(cb_param_range_parse("cam.law", "4:8", &r, &err), CB_ERR_INPUT);
}

static char *write_tmp(const char *text)
{
    static char path[64];
    snprintf(path, sizeof path, "/tmp/camboost-duty-XXXXXX");
    int fd = mkstemp(path);
    assert_true(fd >= 0);
    assert_int_equal(write(fd, text, strlen(text)), (ssize_t)strlen(text));
    close(fd);
    return path;
}

static void duty_files(void **state)
{
    (void)state;
    cb_duty duty;
    cb_error err = CB_ERROR_INIT;
    char *p = write_tmp("[sweep]\nanything = 1\n\n[duty-rated]\np1_bar = 200\nq1_lpm = 20\n"
                        "weight = 3\n\n[duty]\np1_bar = 100\nq1_lpm = 10\ntemp_c = 70\n");
    assert_int_equal(cb_duty_load(p, &duty, &err), CB_OK);
    unlink(p);
    assert_int_equal(duty.n, 2);
    assert_string_equal(duty.point[0].name, "rated");
    assert_string_equal(duty.point[1].name, "2");
    assert_true(fabs(duty.point[0].p1 - 200 * CB_BAR) < 1e-6);
    assert_true(fabs(duty.point[1].temp - (70 + CB_ZERO_CELSIUS_K)) < 1e-9);
    assert_true(fabs(duty.point[1].p3 - 20 * CB_BAR) < 1e-6); /* the default */
    assert_true(duty.point[0].weight == 3.0 && duty.point[1].weight == 1.0);

    p = write_tmp("[duty-a]\np1_bar = 200\n");
    assert_int_equal(cb_duty_load(p, &duty, &err), CB_ERR_INPUT);
    unlink(p);
    assert_non_null(strstr(err.message, ":1: duty point 'a' has no q1_lpm"));

    p = write_tmp("[duty-a]\np1_bar = 200\nq1_lmp = 3\n");
    assert_int_equal(cb_duty_load(p, &duty, &err), CB_ERR_UNKNOWN_KEY);
    unlink(p);
    assert_non_null(strstr(err.message, ":3:"));
    assert_non_null(strstr(err.message, "did you mean 'q1_lpm'"));

    p = write_tmp("[duty-a]\np1_bar = 9000\nq1_lpm = 3\n");
    assert_int_equal(cb_duty_load(p, &duty, &err), CB_ERR_RANGE);
    unlink(p);
    assert_true(err.has_range && err.max == 3000.0);

    p = write_tmp("[duty-a]\np1_bar = 10\nq1_lpm = 3\np3_bar = 20\n");
    assert_int_equal(cb_duty_load(p, &duty, &err), CB_ERR_RANGE);
    unlink(p);
    assert_non_null(strstr(err.message, "above p3"));

    p = write_tmp("[duty-a]\np1_bar = 100\nq1_lpm = 3\nweight = 0\n");
    assert_int_equal(cb_duty_load(p, &duty, &err), CB_ERR_RANGE);
    unlink(p);

    p = write_tmp("[sweep]\nx = 1\n");
    assert_int_equal(cb_duty_load(p, &duty, &err), CB_ERR_INPUT);
    unlink(p);
    assert_non_null(strstr(err.message, "no [duty]"));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(reference_duty_obeys_the_ideal_transformer_bound),
        cmocka_unit_test(weights_are_shares),
        cmocka_unit_test(variant_follows_sizing_rules_or_names_the_key),
        cmocka_unit_test(ranges_parse_and_refuse),
        cmocka_unit_test(duty_files),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
