/* camboost: tests of the design optimiser (src/optimize.c, camboost/optimize.h).
 *
 * What the optimiser must do, checked against quantities it does not
 * compute itself: with a small budget it finds a design whose duty-weighted
 * efficiency beats the reference's while every running duty point's solved
 * pressure ratio (read from the point records, not from the optimiser's
 * margins) stays within the tolerance of the target; the best design saved
 * as INI loads back and evaluates to the same efficiency bit for bit (the
 * file is complete); the same seed repeats the run bit for bit and another
 * seed explores other candidates; candidates the sizing rules refuse are
 * recorded with the key and never stop the run; a constraint no design can
 * meet ends with "no feasible design" naming it; bad study files name the
 * file, the line and the key. Budgets are tens of evaluations at a 3 degree
 * model step, so each case runs in a fraction of a second. */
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

static cb_optimize_settings *small_study(void)
{
    cb_optimize_settings *s = malloc(sizeof *s);
    assert_non_null(s);
    cb_optimize_settings_default(s);
    s->budget_global = 30;
    s->budget_local = 20;
    s->step = 3.0 * CB_DEG;
    cb_error err = CB_ERROR_INIT;
    const char *keys[3][2] = {{"cam.stroke_mm", "6:10"},
                              {"cam.base_radius_mm", "32:48"},
                              {"distributor.head_orifice_diameter_mm", "4:8"}};
    for (int i = 0; i < 3; i++)
        if (cb_param_range_parse(keys[i][0], keys[i][1], &s->free[s->nfree++], &err) != CB_OK)
            fail_msg("%s", err.message);
    s->on[CB_OPT_C_RATIO] = 1;
    s->limit[CB_OPT_C_RATIO] = 0.05;
    return s;
}

static cb_optimize_result *run_ok(const cb_optimize_settings *s)
{
    cb_optimize_result *r = malloc(sizeof *r);
    assert_non_null(r);
    cb_error err = CB_ERROR_INIT;
    if (cb_optimize_run(s, r, &err) != CB_OK)
        fail_msg("optimize: %s", err.message);
    return r;
}

static void finish(cb_optimize_result *r)
{
    cb_optimize_free(r);
    free(r);
}

/* the solved points of an evaluation: each ratio within tol of target */
static void ratios_within(const cb_evaluation *e, const cb_duty *duty, double target, double tol)
{
    int running = 0;
    for (int i = 0; i < duty->n; i++) {
        const cb_point *p = &e->point[i];
        if (p->status != CB_POINT_OK && p->status != CB_POINT_COUNTERPRODUCTIVE &&
            p->status != CB_POINT_CAVITATING)
            continue;
        running++;
        const double dev = fabs(p->pressure_ratio / target - 1.0);
        if (!(dev <= tol + 1e-9))
            fail_msg("duty point %d: p2/p1 %.6g is %.4g from the target %.6g (tolerance %g)", i,
                     p->pressure_ratio, dev, target, tol);
    }
    assert_true(running > 0);
}

static void improves_duty_efficiency_under_a_ratio_constraint(void **state)
{
    (void)state;
    cb_optimize_settings *s = small_study();
    cb_optimize_result *r = run_ok(s);
    assert_true(r->found);
    assert_true(r->reference_feasible);
    /* strictly better than the reference (which is a candidate too) */
    assert_true(r->best_value > r->reference_value);
    ratios_within(&r->best_eval, &s->duty, r->settings.ratio_target, 0.05);
    assert_true(r->nconstraints == 1 && r->constraints[0].satisfied);
    /* within the budget: the reference, then at most 30 + 20 */
    assert_true(r->nhistory >= 2 && r->nhistory <= 51);

    /* best.ini is complete: it loads and evaluates to the same efficiency */
    char path[64];
    snprintf(path, sizeof path, "/tmp/camboost-opt-XXXXXX");
    int fd = mkstemp(path);
    assert_true(fd >= 0);
    close(fd);
    cb_error err = CB_ERROR_INIT;
    cb_design *d = malloc(sizeof *d);
    cb_evaluation *e = malloc(sizeof *e);
    if (cb_design_save(&r->best, path, &err) != CB_OK || cb_design_load(path, d, &err) != CB_OK)
        fail_msg("best design: %s", err.message);
    unlink(path);
    assert_int_equal(cb_design_evaluate(d, &s->duty, s->step, e, &err), CB_OK);
    assert_true(e->efficiency == r->best_value);
    free(e);
    free(d);
    finish(r);
    free(s);
}

/* A problem whose optimum is known: the mass grows with the cam's base
 * radius (every part of the envelope scales with it, docs/model.md §2.5),
 * so the lightest machine has the smallest base radius of the bounds; the
 * optimiser must end on that bound, and its mass must be the one a design
 * file with that radius has. */
static void finds_the_known_optimum_of_a_monotonic_objective(void **state)
{
    (void)state;
    cb_optimize_settings *s = malloc(sizeof *s);
    assert_non_null(s);
    cb_optimize_settings_default(s);
    s->objective = CB_OPT_OBJ_MASS;
    s->budget_global = 20;
    s->budget_local = 30;
    s->step = 3.0 * CB_DEG;
    cb_error err = CB_ERROR_INIT;
    if (cb_param_range_parse("cam.base_radius_mm", "32:48", &s->free[s->nfree++], &err) != CB_OK)
        fail_msg("%s", err.message);
    cb_optimize_result *r = run_ok(s);
    assert_true(r->found);
    double radius = NAN;
    assert_int_equal(cb_design_get(&r->best, "cam.base_radius_mm", &radius, NULL), CB_OK);
    if (!(fabs(radius - 32.0) <= 0.05))
        fail_msg("best base radius %.4f mm, the lower bound 32 mm is the lightest", radius);
    cb_design d;
    if (cb_design_load_string("[cam]\nbase_radius_mm = 32\n", "t.ini", &d, &err) != CB_OK)
        fail_msg("%s", err.message);
    cb_space sp;
    assert_int_equal(cb_space_compute(&d, &sp, &err), CB_OK);
    if (!(fabs(r->best_value - sp.mass) <= 2e-3 * sp.mass))
        fail_msg("best mass %.6g kg, a 32 mm design weighs %.6g kg", r->best_value, sp.mass);
    assert_true(r->best_value < 0.8 * r->reference_value); /* 40 mm: 9.0 kg, 32 mm: 5.6 kg */
    finish(r);
    free(s);
}

static void the_seed_makes_a_run_reproducible(void **state)
{
    (void)state;
    cb_optimize_settings *s = small_study();
    s->seed = 7;
    cb_optimize_result *a = run_ok(s), *b = run_ok(s);
    assert_true(a->found && b->found);
    assert_memory_equal(&a->best_value, &b->best_value, sizeof(double));
    assert_int_equal(a->nhistory, b->nhistory);
    for (size_t i = 0; i < a->nhistory; i++)
        assert_memory_equal(a->history[i].x, b->history[i].x, sizeof a->history[i].x);
    /* another seed: the global stage samples other candidates */
    s->seed = 8;
    cb_optimize_result *c = run_ok(s);
    int differ = 0;
    for (size_t i = 1; i < a->nhistory && i < c->nhistory; i++)
        differ |= memcmp(a->history[i].x, c->history[i].x, sizeof a->history[i].x) != 0;
    assert_true(differ);
    finish(a);
    finish(b);
    finish(c);
    free(s);
}

static void refused_candidates_never_stop_the_run(void **state)
{
    (void)state;
    cb_optimize_settings *s = small_study();
    /* long strokes break the 30 degree pressure-angle limit of the cam: the
     * sizing rules refuse those variants */
    cb_error err = CB_ERROR_INIT;
    assert_int_equal(cb_param_range_parse("cam.stroke_mm", "6:30", &s->free[0], &err), CB_OK);
    s->budget_global = 40;
    cb_optimize_result *r = run_ok(s);
    size_t refused = 0;
    for (size_t i = 0; i < r->nhistory; i++) {
        const cb_optimize_eval *h = &r->history[i];
        if (h->status == CB_EVAL_INFEASIBLE) {
            refused++;
            assert_false(h->feasible);
            assert_true(h->reason[0] != '\0');
            assert_true(isfinite(h->merit)); /* what NLopt saw */
        }
    }
    assert_true(refused > 0);
    assert_true(r->nhistory > refused + 1);
    assert_true(r->found);
    /* the best design is one the rules accept */
    assert_int_equal(cb_design_validate(&r->best, &err), CB_OK);
    finish(r);
    free(s);
}

static void an_impossible_constraint_ends_with_no_feasible_design(void **state)
{
    (void)state;
    cb_optimize_settings *s = small_study();
    s->budget_global = 10;
    s->budget_local = 5;
    s->on[CB_OPT_C_MASS] = 1;
    s->limit[CB_OPT_C_MASS] = 0.5; /* kg: below any machine of these bounds */
    cb_optimize_result *r = run_ok(s);
    assert_false(r->found);
    assert_false(r->reference_feasible);
    assert_non_null(strstr(r->message, "no feasible design"));
    assert_non_null(strstr(r->message, "max_mass_kg"));
    for (size_t i = 0; i < r->nhistory; i++)
        assert_false(r->history[i].feasible);
    finish(r);
    free(s);
}

static char *write_tmp(const char *text)
{
    static char path[64];
    snprintf(path, sizeof path, "/tmp/camboost-opt-XXXXXX");
    int fd = mkstemp(path);
    assert_true(fd >= 0);
    assert_int_equal(write(fd, text, strlen(text)), (ssize_t)strlen(text));
    close(fd);
    return path;
}

/* the file is refused; the message holds "PATH:LINE:" and every word of want */
static void refused(const char *text, int line, const char *want1, const char *want2)
{
    char *p = write_tmp(text);
    cb_optimize_settings *s = malloc(sizeof *s);
    cb_optimize_settings_default(s);
    cb_error err = CB_ERROR_INIT;
    const cb_status st = cb_optimize_load(p, s, &err);
    unlink(p);
    free(s);
    if (st == CB_OK)
        fail_msg("accepted: %s", text);
    char where[96];
    if (line > 0)
        snprintf(where, sizeof where, "%s:%d:", p, line);
    else
        snprintf(where, sizeof where, "%s", p);
    if (!strstr(err.message, where) || !strstr(err.message, want1) ||
        (want2 && !strstr(err.message, want2)))
        fail_msg("message '%s' lacks '%s' / '%s' / '%s'", err.message, where, want1,
                 want2 ? want2 : "");
}

static void study_files_are_read_and_bad_ones_named(void **state)
{
    (void)state;
    char *p = write_tmp("[optimize]\nobjective = mass\nglobal = GN_DIRECT_L\nbudget_global = 12\n"
                        "seed = 3\nstep_deg = 2\n\n[free]\ncam.stroke_mm = 6:10\n\n"
                        "[choices]\nmachine.lobes = 4,6\n\n[constraints]\nmax_mass_kg = 12\n"
                        "ratio_tolerance = 0.1\n\n[duty-rated]\np1_bar = 150\nq1_lpm = 10\n");
    cb_optimize_settings *s = malloc(sizeof *s);
    cb_optimize_settings_default(s);
    cb_error err = CB_ERROR_INIT;
    if (cb_optimize_load(p, s, &err) != CB_OK)
        fail_msg("%s", err.message);
    unlink(p);
    assert_int_equal(s->objective, CB_OPT_OBJ_MASS);
    assert_string_equal(s->global, "GN_DIRECT_L");
    assert_int_equal(s->budget_global, 12);
    assert_int_equal(s->seed, 3);
    assert_true(fabs(s->step - 2.0 * CB_DEG) < 1e-15);
    assert_int_equal(s->nfree, 1);
    assert_int_equal(s->nchoices, 1);
    assert_int_equal(s->choice[0].nlevels, 2);
    assert_true(s->on[CB_OPT_C_MASS] && s->on[CB_OPT_C_RATIO] && !s->on[CB_OPT_C_SPEED]);
    assert_true(s->limit[CB_OPT_C_MASS] == 12.0);
    assert_int_equal(s->duty.n, 1);
    assert_true(s->duty.point[0].p1 == 150.0 * CB_BAR);
    free(s);

    refused("[optimize]\nbudget_globl = 3\n[free]\ncam.stroke_mm = 6:10\n", 2, "budget_globl",
            "did you mean 'budget_global'");
    refused("[optimize]\n[free]\ncam.strok_mm = 6:10\n", 3, "strok_mm", "stroke_mm");
    refused("[free]\ncam.stroke_mm = 6:1000\n", 2, "cam.stroke_mm", "100");
    refused("[free]\nmachine.pistons = 3:5\n", 2, "machine.pistons", "[choices]");
    refused("[free]\ncam.stroke_mm = 6,8\n", 2, "cam.stroke_mm", "FROM:TO");
    refused("[optimize]\nglobal = GN_NOPE\n[free]\ncam.stroke_mm = 6:10\n", 2, "GN_NOPE", NULL);
    refused("[optimize]\nglobal = LD_MMA\n[free]\ncam.stroke_mm = 6:10\n", 2, "LD_MMA",
            "derivative-free");
    refused("[optimize]\nbudget_local = -1\n[free]\ncam.stroke_mm = 6:10\n", 2, "budget_local",
            NULL);
    refused("[constraints]\nmax_mass = 3\n[free]\ncam.stroke_mm = 6:10\n", 2, "max_mass",
            "max_mass_kg");
    refused("[optimise]\n[free]\ncam.stroke_mm = 6:10\n", 1, "[optimise]", "[optimize]");
    refused("[optimize]\nseed = 2\n", 0, "no [free] keys", NULL);
    refused("[free]\ncam.stroke_mm = 6:10\n[duty-a]\np1_bar = 100\n", 3, "q1_lpm", NULL);
}

int main(void)
{
    cb_library_init();
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(improves_duty_efficiency_under_a_ratio_constraint),
        cmocka_unit_test(finds_the_known_optimum_of_a_monotonic_objective),
        cmocka_unit_test(the_seed_makes_a_run_reproducible),
        cmocka_unit_test(refused_candidates_never_stop_the_run),
        cmocka_unit_test(an_impossible_constraint_ends_with_no_feasible_design),
        cmocka_unit_test(study_files_are_read_and_bad_ones_named),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
