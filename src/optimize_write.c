/* camboost: the files and JSON of an optimisation (camboost/optimize.h):
 * best.ini, history.csv, the convergence picture, the Pareto front, the
 * reference and best designs side by side (camboost/diff.h). */
#include "camboost/optimize.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "camboost/diff.h"
#include "camboost/params.h"
#include "camboost/units.h"
#include "fields_impl.h"
#include "output_impl.h"
#include "plot.h"

/* ---- field tables ------------------------------------------------------------- */

static const char *stage_text(const void *r)
{
    static const char *const names[] = {"reference", "global", "local", "pareto"};
    const int s = ((const cb_optimize_eval *)r)->stage;
    return s >= 0 && s <= 3 ? names[s] : "unknown";
}

static const char *eval_status_text(const void *r)
{
    return cb_evaluation_status_name((cb_evaluation_status)((const cb_optimize_eval *)r)->status);
}

static const char *eval_status_name(int s) { return cb_evaluation_status_name((cb_evaluation_status)s); }

#define RAN CB_WHEN(CB_EVAL_OK)
#define HR(member, nm, un, sc, desc) CB_F_REAL(cb_optimize_eval, member, nm, un, sc, "%.10g", RAN, desc)
/* The fixed columns; history.csv inserts the choice and free keys after
 * "combo" (columns named by their keys, in their units). */
static const cb_field history_rows[] = {
    CB_F_INT(cb_optimize_eval, index, "index", 0, "evaluation number, from 1"),
    {.name = "stage", .unit = "", .type = CB_FIELD_TEXT, .text = stage_text,
     .description = "reference (the base design), global, local or pareto (a point of the front)"},
    CB_F_INT(cb_optimize_eval, combo, "combo", 0, "choice combination, from 0 (the last [choices] key fastest)"),
    HR(objective, "objective", "", 1.0, "the objective in its unit (efficiency; kg; L; %; the weighted sum)"),
    CB_F_REAL(cb_optimize_eval, merit, "merit", "", 1.0, "%.10g", 0,
              "what NLopt minimised: the normalised objective (1 at the reference), 1000 for a refused candidate"),
    HR(efficiency, "efficiency", "", 1.0, "duty-weighted efficiency"),
    HR(mass, "mass_kg", "kg", 1.0, "estimated mass"),
    HR(envelope, "envelope_l", "L", CB_LITRE, "envelope volume pi D^2 L / 4"),
    HR(ripple, "q2_ripple_max_pct", "%", 1.0, "worst P2 flow ripple over the duty"),
    HR(value[CB_OPT_C_RATIO], "ratio_deviation", "", 1.0,
       "largest |p2/p1 / target - 1| over the running duty points"),
    HR(value[CB_OPT_C_PRESSURE_ANGLE], "max_pressure_angle_deg", "deg", CB_DEG, "largest pressure angle"),
    HR(value[CB_OPT_C_CURVATURE], "curvature_margin", "", 1.0, "smallest curvature margin"),
    HR(value[CB_OPT_C_P3_MARGIN], "p3_margin_min_bar", "bar", CB_BAR, "lowest p3 - min_p3"),
    HR(value[CB_OPT_C_SPEED], "speed_max_rpm", "rpm", CB_RPM, "highest block speed"),
    HR(value[CB_OPT_C_OUTER_DIAMETER], "outer_diameter_mm", "mm", CB_MM, "housing outer diameter"),
    HR(value[CB_OPT_C_MASS], "constraint_mass_kg", "kg", 1.0, "mass, as constrained"),
    {.name = "feasible", .unit = "", .type = CB_FIELD_BOOL, .offset = offsetof(cb_optimize_eval, feasible),
     .description = "ran and every applied constraint (and a Pareto bound) is satisfied"},
    {.name = "status", .unit = "", .type = CB_FIELD_TEXT, .text = eval_status_text,
     .description = "the evaluation: ok, no_solution or infeasible"},
    CB_F_REAL(cb_optimize_eval, best_so_far, "best_so_far", "", 1.0, "%.10g", 0,
              "best feasible objective up to this evaluation (empty: none yet)"),
    CB_F_TEXT(cb_optimize_eval, reason, "reason", 0, "why refused, or the first constraint broken"),
};

const cb_field_table cb_optimize_history_fields = {
    .name = "optimize_history",
    .description = "one candidate of camboost optimize (history.csv; the choice and free keys' columns follow combo)",
    .fields = history_rows,
    .n = CB_F_COUNT(history_rows),
    .record_size = sizeof(cb_optimize_eval),
    .has_status = 1,
    .status_offset = offsetof(cb_optimize_eval, status),
    .status_name = eval_status_name,
};

static const cb_field constraint_rows[] = {
    CB_F_TEXT(cb_optimize_constraint_row, name, "name", 0,
              "ratio (deviation from the target), max_pressure_angle_deg, min_curvature_margin, "
              "min_p3_margin_bar, max_speed_rpm, max_outer_diameter_mm, max_mass_kg"),
    CB_F_TEXT(cb_optimize_constraint_row, unit, "unit", 0, "unit of value and limit"),
    CB_F_REAL(cb_optimize_constraint_row, value, "value", "", 1.0, "%.10g", 0,
              "the value at the best design (the reference when none is feasible)"),
    CB_F_REAL(cb_optimize_constraint_row, limit, "limit", "", 1.0, "%.10g", 0, "the limit"),
    {.name = "satisfied", .unit = "", .type = CB_FIELD_BOOL,
     .offset = offsetof(cb_optimize_constraint_row, satisfied), .description = "within the limit"},
};

const cb_field_table cb_optimize_constraint_fields = {
    .name = "optimize_constraint",
    .description = "one constraint of camboost optimize at the best design (constraints.csv)",
    .fields = constraint_rows,
    .n = CB_F_COUNT(constraint_rows),
    .record_size = sizeof(cb_optimize_constraint_row),
};

static const cb_field pareto_rows[] = {
    CB_F_INT(cb_optimize_pareto_point, index, "index", 0, "point of the front, from 0"),
    CB_F_REAL(cb_optimize_pareto_point, bound, "bound", "", 1.0, "%.10g", 0,
              "the epsilon bound on the second objective (kg or %)"),
    {.name = "feasible", .unit = "", .type = CB_FIELD_BOOL,
     .offset = offsetof(cb_optimize_pareto_point, feasible), .description = "a design within the bound was found"},
    CB_F_REAL(cb_optimize_pareto_point, efficiency, "efficiency", "", 1.0, "%.10g", 0, "duty-weighted efficiency"),
    CB_F_REAL(cb_optimize_pareto_point, mass, "mass_kg", "kg", 1.0, "%.10g", 0, "estimated mass"),
    CB_F_REAL(cb_optimize_pareto_point, ripple, "q2_ripple_max_pct", "%", 1.0, "%.10g", 0, "worst P2 flow ripple"),
};

const cb_field_table cb_optimize_pareto_fields = {
    .name = "optimize_pareto",
    .description = "one point of the Pareto front of camboost optimize (pareto.csv; the free keys' columns follow)",
    .fields = pareto_rows,
    .n = CB_F_COUNT(pareto_rows),
    .record_size = sizeof(cb_optimize_pareto_point),
};

static const char *objective_text(const void *r)
{
    return cb_optimize_objective_name(((const cb_optimize_result *)r)->settings.objective);
}

static const char *objective_unit(const void *r)
{
    static const char *const u[] = {"", "kg", "L", "%", ""};
    const int o = ((const cb_optimize_result *)r)->settings.objective;
    return o >= 0 && o <= CB_OPT_OBJ_WEIGHTED ? u[o] : "";
}

static const cb_field summary_rows[] = {
    {.name = "objective", .unit = "", .type = CB_FIELD_TEXT, .text = objective_text,
     .description = "efficiency (maximised), mass, envelope, ripple (minimised) or weighted (minimised)"},
    {.name = "objective_unit", .unit = "", .type = CB_FIELD_TEXT, .text = objective_unit,
     .description = "unit of reference_value and best_value"},
    {.name = "found", .unit = "", .type = CB_FIELD_BOOL, .offset = offsetof(cb_optimize_result, found),
     .description = "a feasible design was found"},
    CB_F_TEXT(cb_optimize_result, message, "message", 0, "without a feasible design: why"),
    CB_F_REAL(cb_optimize_result, reference_value, "reference_value", "", 1.0, "%.10g", 0,
              "the objective of the base design"),
    {.name = "reference_feasible", .unit = "", .type = CB_FIELD_BOOL,
     .offset = offsetof(cb_optimize_result, reference_feasible),
     .description = "the base design satisfies every constraint"},
    CB_F_REAL(cb_optimize_result, best_value, "best_value", "", 1.0, "%.10g", 0,
              "the objective of the best feasible design"),
    CB_F_INT(cb_optimize_result, best_index, "best_index", 0, "its evaluation number in history.csv"),
    CB_F_INT(cb_optimize_result, evaluations, "evaluations", 0, "evaluations, the reference included"),
    CB_F_INT(cb_optimize_result, ncombos, "combinations", 0, "choice combinations optimised"),
    CB_F_REAL(cb_optimize_result, settings.ratio_target, "ratio_target", "", 1.0, "%.10g", 0,
              "the ratio constraint's target p2/p1 (0: no ratio constraint)"),
};

const cb_field_table cb_optimize_summary_fields = {
    .name = "optimize_summary",
    .description = "the outcome of camboost optimize (summary.csv, the JSON's top level)",
    .fields = summary_rows,
    .n = CB_F_COUNT(summary_rows),
    .record_size = sizeof(cb_optimize_result),
};

/* One free or choice key: its bounds, the reference's and the best value. */
typedef struct free_row {
    char name[CB_PARAM_NAME_MAX];
    char unit[16];
    char kind[8];
    double lo, hi, reference, best;
} free_row;

static const cb_field free_rows[] = {
    CB_F_TEXT(free_row, name, "name", 0, "the design key"),
    CB_F_TEXT(free_row, unit, "unit", 0, "its unit"),
    CB_F_TEXT(free_row, kind, "kind", 0, "free (an interval) or choice (listed values)"),
    CB_F_REAL(free_row, lo, "lo", "", 1.0, "%.10g", 0, "lower bound (lowest choice)"),
    CB_F_REAL(free_row, hi, "hi", "", 1.0, "%.10g", 0, "upper bound (highest choice)"),
    CB_F_REAL(free_row, reference, "reference", "", 1.0, "%.10g", 0, "the base design's value"),
    CB_F_REAL(free_row, best, "best", "", 1.0, "%.10g", 0, "the best design's value (empty: none found)"),
};

const cb_field_table cb_optimize_free_fields = {
    .name = "optimize_free",
    .description = "a free or choice key of camboost optimize (free.csv, JSON free)",
    .fields = free_rows,
    .n = CB_F_COUNT(free_rows),
    .record_size = sizeof(free_row),
};

/* ---- the tables with the keys' columns ------------------------------------------- */

typedef struct key_table {
    cb_field_table t;
    cb_field *fields;
    char (*names)[CB_PARAM_NAME_MAX];
} key_table;

static void key_table_free(key_table *k)
{
    free(k->fields);
    free(k->names);
}

/* base's rows with one REAL column per choice key (choice_off) and free key
 * (x_off) inserted after row `after`. */
static cb_status key_table_make(key_table *k, const cb_field_table *base, size_t after,
                                const cb_optimize_settings *s, size_t choice_off, size_t x_off,
                                cb_error *err)
{
    const size_t nk = (size_t)(s->nchoices + s->nfree);
    memset(k, 0, sizeof *k);
    k->fields = calloc(base->n + nk, sizeof *k->fields);
    k->names = calloc(nk ? nk : 1, sizeof *k->names);
    if (!k->fields || !k->names) {
        key_table_free(k);
        return cb_error_set(err, CB_ERR_NOMEM, "out of memory");
    }
    size_t j = 0;
    for (size_t i = 0; i < base->n; i++) {
        k->fields[j++] = base->fields[i];
        if (i != after)
            continue;
        for (size_t q = 0; q < nk; q++) {
            const int choice = q < (size_t)s->nchoices;
            const cb_param_range *r = choice ? &s->choice[q] : &s->free[q - (size_t)s->nchoices];
            snprintf(k->names[q], sizeof k->names[q], "%s", r->name);
            cb_param_info info;
            const int known = cb_param_lookup(r->name, &info, NULL) == CB_OK;
            cb_field *f = &k->fields[j++];
            memset(f, 0, sizeof *f);
            f->name = k->names[q];
            f->unit = known ? info.unit : "";
            f->description = choice ? "choice key value" : "free key value";
            f->type = CB_FIELD_REAL;
            f->offset = choice ? choice_off + q * sizeof(double)
                               : x_off + (q - (size_t)s->nchoices) * sizeof(double);
            f->scale = 1.0;
            f->format = "%.10g";
        }
    }
    k->t = *base;
    k->t.fields = k->fields;
    k->t.n = base->n + nk;
    return CB_OK;
}

static cb_status free_rows_of(const cb_optimize_result *r, free_row *rows, int *n)
{
    const cb_optimize_settings *s = &r->settings;
    *n = 0;
    for (int q = 0; q < s->nchoices + s->nfree; q++) {
        const int choice = q < s->nchoices;
        const cb_param_range *pr = choice ? &s->choice[q] : &s->free[q - s->nchoices];
        free_row *f = &rows[(*n)++];
        memset(f, 0, sizeof *f);
        snprintf(f->name, sizeof f->name, "%s", pr->name);
        cb_param_info info;
        if (cb_param_lookup(pr->name, &info, NULL) == CB_OK)
            snprintf(f->unit, sizeof f->unit, "%s", info.unit);
        snprintf(f->kind, sizeof f->kind, "%s", choice ? "choice" : "free");
        f->lo = pr->lo;
        f->hi = pr->hi;
        f->reference = f->best = NAN;
        cb_design_get(&s->base, pr->name, &f->reference, NULL);
        if (r->found)
            cb_design_get(&r->best, pr->name, &f->best, NULL);
    }
    return CB_OK;
}

/* ---- JSON ------------------------------------------------------------------------ */

cb_status cb_optimize_json_add(cb_json *j, const cb_optimize_result *r, const char *best_path,
                               cb_error *err)
{
    if (!j || !r)
        return cb_error_set(err, CB_ERR_INPUT, "cb_optimize_json_add: NULL argument");
    cb_status st = cb_json_add_record(j, NULL, &cb_optimize_summary_fields, r, err);
    if (st != CB_OK)
        return st;
    if (best_path && r->found)
        st = cb_json_add_text(j, "best_design", best_path);
    else
        json_object_set_new(cb_json_root(j), "best_design", json_null());
    if (st == CB_OK)
        st = cb_json_add_records(j, "duty_points", &cb_duty_point_fields, r->settings.duty.point,
                                 (size_t)r->settings.duty.n, err);
    if (st == CB_OK)
        st = cb_json_add_records(j, "constraints", &cb_optimize_constraint_fields, r->constraints,
                                 (size_t)r->nconstraints, err);
    free_row rows[CB_OPT_FREE_MAX + CB_OPT_CHOICE_MAX];
    int n = 0;
    if (st == CB_OK)
        st = free_rows_of(r, rows, &n);
    if (st == CB_OK)
        st = cb_json_add_records(j, "free", &cb_optimize_free_fields, rows, (size_t)n, err);
    if (st == CB_OK)
        st = cb_json_add_record(j, "reference", &cb_evaluation_fields, &r->reference, err);
    if (st == CB_OK && r->found)
        st = cb_json_add_record(j, "best", &cb_evaluation_fields, &r->best_eval, err);
    if (st == CB_OK && r->npareto > 0)
        st = cb_json_add_records(j, "pareto", &cb_optimize_pareto_fields, r->pareto,
                                 (size_t)r->npareto, err);
    return st;
}

/* ---- files ----------------------------------------------------------------------- */

static cb_status keyed_csv(const char *dir, const char *name, const cb_field_table *base,
                           size_t after, const cb_optimize_settings *s, size_t choice_off,
                           size_t x_off, const void *records, size_t n, cb_write_report *rep,
                           cb_error *err)
{
    key_table k;
    cb_status st = key_table_make(&k, base, after, s, choice_off, x_off, err);
    if (st != CB_OK)
        return st;
    st = cb_table_file_write(dir, name, &k.t, records, n, rep, err);
    key_table_free(&k);
    return st;
}

static cb_status dat_open(cb_file *f, const char *dir, const char *name, cb_error *err)
{
    char path[1100];
    cb_status st = cb_path_join(path, sizeof path, dir, name, err);
    return st == CB_OK ? cb_file_open(f, path, err) : st;
}

/* convergence.dat: index, the candidate's objective (feasible ones, '?'
 * otherwise), the best feasible objective so far ('?' before the first). */
static cb_status write_convergence(const cb_optimize_result *r, const char *dir,
                                   const cb_write_options *o, cb_write_report *rep,
                                   cb_error *err)
{
    cb_file f;
    cb_status st = dat_open(&f, dir, "convergence.dat", err);
    if (st != CB_OK)
        return st;
    fprintf(f.f, "# index objective_feasible best_so_far\n");
    for (size_t i = 0; i < r->nhistory; i++) {
        const cb_optimize_eval *h = &r->history[i];
        char a[40] = "?", b[40] = "?";
        if (h->feasible && isfinite(h->objective))
            cb_format_number(a, sizeof a, "%.10g", h->objective);
        if (isfinite(h->best_so_far))
            cb_format_number(b, sizeof b, "%.10g", h->best_so_far);
        fprintf(f.f, "%d %s %s\n", h->index, a, b);
    }
    if ((st = cb_file_commit(&f, err)) != CB_OK)
        return st;
    cb_write_report_add(rep, "convergence.dat");
    if (!o->plots)
        return CB_OK;
    char body[2048];
    const char *obj = cb_optimize_objective_name(r->settings.objective);
    snprintf(body, sizeof body,
             "%s"
             "set datafile missing '?'\n"
             "set title \"Convergence: %s (%s then %s)\" noenhanced\n"
             "set xlabel 'evaluation'\nset ylabel '%s'\nset key bottom right\n"
             "plot 'convergence.dat' using 1:2 with points pt 7 ps 0.5 lc rgb '#9999aa' "
             "title 'feasible candidate', \\\n"
             "     '' using 1:3 with steps lw 2 lc rgb '#b2182b' title 'best feasible'\n",
             plot_style, obj, r->settings.global, r->settings.local, obj);
    return plot_render_report(dir, "convergence", 900, 600, body, "convergence picture", rep, err);
}

static cb_status write_pareto(const cb_optimize_result *r, const char *dir,
                              const cb_write_options *o, cb_write_report *rep, cb_error *err)
{
    const cb_optimize_settings *s = &r->settings;
    cb_status st = keyed_csv(dir, "pareto.csv", &cb_optimize_pareto_fields,
                             cb_optimize_pareto_fields.n - 1, s,
                             offsetof(cb_optimize_pareto_point, choice),
                             offsetof(cb_optimize_pareto_point, x), r->pareto,
                             (size_t)r->npareto, rep, err);
    if (st != CB_OK || !o->plots)
        return st;
    const int mass = s->pareto == CB_OPT_PARETO_MASS;
    cb_file f;
    if ((st = dat_open(&f, dir, "pareto.dat", err)) != CB_OK)
        return st;
    /* block 0: the front; block 1: every candidate that ran and meets the constraints */
    fprintf(f.f, "# %s efficiency\n", mass ? "mass_kg" : "q2_ripple_max_pct");
    char a[40], b[40];
    for (int k = 0; k < r->npareto; k++) {
        const cb_optimize_pareto_point *p = &r->pareto[k];
        if (!p->feasible)
            continue;
        cb_format_number(a, sizeof a, "%.10g", mass ? p->mass : p->ripple);
        cb_format_number(b, sizeof b, "%.10g", p->efficiency);
        fprintf(f.f, "%s %s\n", a, b);
    }
    fprintf(f.f, "\n\n");
    for (size_t i = 0; i < r->nhistory; i++) {
        const cb_optimize_eval *h = &r->history[i];
        if (h->status != CB_EVAL_OK || !isfinite(h->efficiency))
            continue;
        int ok = 1;
        for (int q = 0; q < CB_OPT_C_COUNT; q++)
            if (s->on[q] && h->margin[q] > 1e-9)
                ok = 0;
        if (!ok)
            continue;
        cb_format_number(a, sizeof a, "%.10g", mass ? h->mass : h->ripple);
        cb_format_number(b, sizeof b, "%.10g", h->efficiency);
        fprintf(f.f, "%s %s\n", a, b);
    }
    if ((st = cb_file_commit(&f, err)) != CB_OK)
        return st;
    cb_write_report_add(rep, "pareto.dat");
    char body[2048];
    snprintf(body, sizeof body,
             "%s"
             "set title \"Pareto front: efficiency against %s (epsilon constraints)\"\n"
             "set xlabel '%s'\nset ylabel 'duty-weighted efficiency'\nset key bottom right\n"
             "plot 'pareto.dat' index 1 using 1:2 with points pt 7 ps 0.5 lc rgb '#9999aa' "
             "title 'feasible candidates', \\\n"
             "     '' index 0 using 1:2 with linespoints pt 7 lw 2 lc rgb '#b2182b' title 'front'\n",
             plot_style, mass ? "mass" : "outlet ripple",
             mass ? "mass [kg]" : "P2 flow ripple [%]");
    return plot_render_report(dir, "pareto", 900, 600, body, "Pareto picture", rep, err);
}

/* compare/: the reference and the best design side by side (camboost diff:
 * the parameters that differ, key numbers, both maps on one colour scale). */
static cb_status write_compare(const cb_optimize_result *r, const char *dir,
                               const cb_write_options *o, cb_write_report *rep, cb_error *err)
{
    cb_diff_settings ds;
    cb_diff_settings_default(&ds);
    ds.maps = 1;
    ds.step = r->settings.step;
    ds.map.threads = r->settings.threads;
    if (r->settings.map_p1.n > 0)
        ds.map.p1 = r->settings.map_p1;
    if (r->settings.map_q1.n > 0)
        ds.map.q1 = r->settings.map_q1;
    cb_design *a = malloc(sizeof *a);
    if (!a)
        return cb_error_set(err, CB_ERR_NOMEM, "out of memory");
    *a = r->settings.base;
    snprintf(a->name, sizeof a->name, "reference");
    cb_diff d;
    cb_status st = cb_diff_run(a, &r->best, &ds, &d, err);
    free(a);
    if (st != CB_OK)
        return cb_error_prefix(err, "reference and best side by side: ");
    char path[1100];
    cb_write_report sub;
    memset(&sub, 0, sizeof sub);
    st = cb_path_join(path, sizeof path, dir, "compare", err);
    if (st == CB_OK)
        st = cb_diff_write(&d, path, o, &sub, err);
    cb_diff_free(&d);
    if (st == CB_OK)
        cb_write_report_add_sub(rep, "compare", &sub, 0);
    if (st == CB_OK && !sub.images && o->plots)
        rep->images = 0;
    return st;
}

cb_status cb_optimize_write(const cb_optimize_result *r, const char *dir,
                            const cb_write_options *o, cb_write_report *rep, cb_error *err)
{
    if (!r || !dir)
        return cb_error_set(err, CB_ERR_INPUT, "cb_optimize_write: NULL argument");
    cb_write_frame w;
    cb_write_begin(&w, &o, &rep);
    rep->images = o->plots;
    const cb_optimize_settings *s = &r->settings;
    cb_status st = cb_mkdir(dir, err);
    if (st == CB_OK && r->found) {
        char path[1100];
        st = cb_path_join(path, sizeof path, dir, "best.ini", err);
        if (st == CB_OK)
            st = cb_design_save(&r->best, path, err);
        if (st == CB_OK)
            cb_write_report_add(rep, "best.ini");
    }
    if (st == CB_OK)
        st = cb_table_file_write(dir, "summary.csv", &cb_optimize_summary_fields, r, 1, rep, err);
    if (st == CB_OK)
        st = keyed_csv(dir, "history.csv", &cb_optimize_history_fields, 2, s,
                       offsetof(cb_optimize_eval, choice), offsetof(cb_optimize_eval, x),
                       r->history, r->nhistory, rep, err);
    if (st == CB_OK)
        st = cb_table_file_write(dir, "constraints.csv", &cb_optimize_constraint_fields,
                                 r->constraints, (size_t)r->nconstraints, rep, err);
    if (st == CB_OK)
        st = cb_table_file_write(dir, "duty.csv", &cb_duty_point_fields, s->duty.point,
                                 (size_t)s->duty.n, rep, err);
    if (st == CB_OK) {
        free_row rows[CB_OPT_FREE_MAX + CB_OPT_CHOICE_MAX];
        int n = 0;
        free_rows_of(r, rows, &n);
        st = cb_table_file_write(dir, "free.csv", &cb_optimize_free_fields, rows, (size_t)n, rep,
                                 err);
    }
    if (st == CB_OK) {
        cb_evaluation *two = malloc(2 * sizeof *two);
        if (!two)
            return cb_error_set(err, CB_ERR_NOMEM, "out of memory");
        two[0] = r->reference;
        if (r->found)
            two[1] = r->best_eval;
        st = cb_table_file_write(dir, "evaluations.csv", &cb_evaluation_fields, two,
                                 r->found ? 2 : 1, rep, err);
        free(two);
    }
    if (st == CB_OK)
        st = write_convergence(r, dir, o, rep, err);
    if (st == CB_OK && r->npareto > 0)
        st = write_pareto(r, dir, o, rep, err);
    if (st == CB_OK && r->found)
        st = write_compare(r, dir, o, rep, err);
    return st;
}
