/* camboost: duty cycles, design variants and the evaluation of a design over
 * its duty (camboost/duty.h). */
#include "camboost/duty.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "camboost/sizing.h"
#include "camboost/study.h"
#include "camboost/units.h"
#include "fields_impl.h"
#include "model_impl.h"
#include "params.h"
#include "study_file.h"

/* ---- duty points ------------------------------------------------------------ */

void cb_duty_default(cb_duty *duty, const cb_design *d)
{
    static const struct { const char *name; double p, q, w; } part[] = {
        {"rated", 1.0, 1.0, 0.5}, {"half-pressure", 0.5, 1.0, 0.25}, {"half-flow", 1.0, 0.5, 0.25}};
    memset(duty, 0, sizeof *duty);
    for (size_t i = 0; i < sizeof part / sizeof part[0]; i++) {
        cb_duty_point *p = &duty->point[duty->n++];
        snprintf(p->name, sizeof p->name, "%s", part[i].name);
        p->p1 = part[i].p * d->rated_pressure;
        p->q1 = part[i].q * d->rated_flow;
        p->p3 = CB_CONDITIONS_P3_DEFAULT_BAR * CB_BAR;
        p->temp = CB_CONDITIONS_TEMP_DEFAULT_C + CB_ZERO_CELSIUS_K;
        p->weight = part[i].w;
    }
}

/* The keys of a [duty] section: the study rows of one cb_duty_point. */
#define DR(k_, u_, field_, scale_, shift_, ref, lo, hi, desc)                            \
    {.section = "duty", .key = k_, .unit = u_, .kind = CB_PARAM_REAL,                  \
     .target = CB_TARGET_STUDY, .offset = offsetof(cb_duty_point, field_),             \
     .scale = scale_, .shift = shift_, .reference = ref, .min = lo, .max = hi,         \
     .description = desc, .origin = "[assumption] the paper's test conditions (§4)"}
static const cb_param_def duty_rows[] = {
    DR("p1_bar", "bar", p1, CB_BAR, 0.0, 200.0, 1.0, 3000.0, "inlet pressure p1 (required)"),
    DR("q1_lpm", "L/min", q1, CB_LPM, 0.0, 20.0, 0.01, 10000.0, "inlet flow Q1 (required)"),
    DR("p3_bar", "bar", p3, CB_BAR, 0.0, CB_CONDITIONS_P3_DEFAULT_BAR, 0.0, 1000.0,
       "low-pressure port p3"),
    DR("temp_c", "degC", temp, 1.0, CB_ZERO_CELSIUS_K, CB_CONDITIONS_TEMP_DEFAULT_C, -40.0,
       200.0, "oil temperature"),
    DR("weight", "", weight, 1.0, 0.0, 1.0, 0.0, 1e6, "share of the duty (normalised)"),
};
#define NDUTY (sizeof duty_rows / sizeof duty_rows[0])

static cb_status duty_item(void *user, const cb_ini_item *it, const char *dir, cb_error *err)
{
    cb_duty_reader *r = user;
    if (!it->key) {
        if (r->duty.n >= CB_DUTY_MAX)
            return cb_error_set(err, CB_ERR_RANGE, "[%s]: more than %d duty points", it->section,
                                CB_DUTY_MAX);
        cb_duty_point *p = &r->duty.point[r->duty.n];
        const char *dash = strchr(it->section, '-');
        snprintf(p->name, sizeof p->name, "%s", dash ? dash + 1 : "");
        if (!p->name[0])
            snprintf(p->name, sizeof p->name, "%d", r->duty.n + 1);
        for (size_t i = 0; i < NDUTY; i++) /* the defaults */
            cb_param_set_number(p, &duty_rows[i], duty_rows[i].reference, NULL);
        r->line[r->duty.n] = it->line;
        r->seen[r->duty.n] = 0;
        r->duty.n++;
        return CB_OK;
    }
    cb_duty_point *p = &r->duty.point[r->duty.n - 1];
    const cb_param_def *row = cb_study_row_find(duty_rows, NDUTY, it->section, it->key, err);
    if (!row)
        return CB_ERR_UNKNOWN_KEY;
    cb_status st = cb_param_set_text(p, row, it->value, dir, err);
    if (st == CB_OK)
        r->seen[r->duty.n - 1] |= 1u << (row - duty_rows);
    return st;
}

cb_study_section cb_duty_section(cb_duty_reader *r)
{
    return (cb_study_section){.name = "duty", .prefix = 1, .handler = duty_item, .user = r};
}

cb_status cb_duty_reader_finish(const cb_duty_reader *r, const char *path, cb_duty *out,
                                cb_error *err)
{
    if (r->duty.n == 0)
        return CB_OK;
    for (int i = 0; i < r->duty.n; i++)
        for (int k = 0; k < 2; k++) /* p1_bar, q1_lpm */
            if (!(r->seen[i] & (1u << k)))
                return cb_error_set_param(err, CB_ERR_INPUT, duty_rows[k].key,
                                          "%s:%d: duty point '%s' has no %s (required)", path,
                                          r->line[i], r->duty.point[i].name, duty_rows[k].key);
    cb_status st = cb_duty_check(&r->duty, err);
    if (st != CB_OK)
        return st;
    *out = r->duty;
    return CB_OK;
}

cb_status cb_duty_load(const char *path, cb_duty *duty, cb_error *err)
{
    if (!path || !duty)
        return cb_error_set(err, CB_ERR_INPUT, "cb_duty_load: NULL argument");
    cb_duty_reader *r = calloc(1, sizeof *r);
    if (!r)
        return cb_error_set(err, CB_ERR_NOMEM, "out of memory");
    cb_study_section secs[2] = {cb_duty_section(r), {.name = NULL}};
    cb_status st = cb_study_file_read(path, secs, 2, err);
    if (st == CB_OK && r->duty.n == 0)
        st = cb_error_set(err, CB_ERR_INPUT, "%s: no [duty] or [duty-NAME] section", path);
    if (st == CB_OK)
        st = cb_duty_reader_finish(r, path, duty, err);
    free(r);
    return st;
}

cb_status cb_duty_check(const cb_duty *duty, cb_error *err)
{
    if (!duty)
        return cb_error_set(err, CB_ERR_INPUT, "duty: NULL");
    if (duty->n < 1 || duty->n > CB_DUTY_MAX)
        return cb_error_set_range(err, CB_ERR_RANGE, "duty", duty->n, 1, CB_DUTY_MAX,
                                  "a duty has %d points (allowed 1 to %d)", duty->n,
                                  CB_DUTY_MAX);
    double wsum = 0.0;
    for (int i = 0; i < duty->n; i++) {
        const cb_duty_point *p = &duty->point[i];
        for (size_t k = 0; k < NDUTY; k++) {
            if (cb_param_check(p, &duty_rows[k], err) != CB_OK)
                return cb_error_prefix(err, "duty point '%s': ", p->name);
        }
        if (!(p->p1 > p->p3))
            return cb_error_set_value(err, CB_ERR_RANGE, "p1_bar", p->p1 / CB_BAR,
                                      "duty point '%s': p1 %g bar must be above p3 %g bar",
                                      p->name, p->p1 / CB_BAR, p->p3 / CB_BAR);
        wsum += p->weight;
    }
    if (!(wsum > 0.0))
        return cb_error_set_param(err, CB_ERR_RANGE, "weight",
                                  "the duty's weights sum to 0 (at least one must be > 0)");
    return CB_OK;
}

/* ---- ranges and variants ----------------------------------------------------- */

static cb_status range_value(const cb_param_def *p, const char *name, const char *text,
                             const char *part, double *v, cb_error *err)
{
    const char *why;
    if (cb_parse_real(part, v, &why) != CB_OK)
        return cb_error_set_param(err, CB_ERR_SYNTAX, name,
                                  "%s = %s: '%s' is %s (write FROM:TO, FROM:TO:N or A,B,C)",
                                  name, text, part, why);
    if (p->kind == CB_PARAM_INT && *v != floor(*v))
        return cb_error_set_value(err, CB_ERR_RANGE, name, *v,
                                  "%s = %s: %g is not a whole number", name, text, *v);
    if (*v < p->min || *v > p->max)
        return cb_error_set_range(err, CB_ERR_RANGE, name, *v, p->min, p->max,
                                  "%s = %s: %g%s%s is outside the allowed range %g to %g%s%s",
                                  name, text, *v, p->unit[0] ? " " : "", p->unit, p->min,
                                  p->max, p->unit[0] ? " " : "", p->unit);
    return CB_OK;
}

cb_status cb_param_range_parse(const char *name, const char *text, cb_param_range *r,
                               cb_error *err)
{
    if (!name || !text || !r)
        return cb_error_set(err, CB_ERR_INPUT, "cb_param_range_parse: NULL argument");
    const cb_param_def *p = cb_param_def_lookup(name, err);
    if (!p)
        return CB_ERR_UNKNOWN_KEY;
    if (p->kind != CB_PARAM_REAL && p->kind != CB_PARAM_INT && p->kind != CB_PARAM_REAL_OR_WORD)
        return cb_error_set_param(err, CB_ERR_INPUT, name,
                                  "%s is not a numeric parameter (it cannot be varied)", name);
    cb_param_range out;
    memset(&out, 0, sizeof out);
    snprintf(out.name, sizeof out.name, "%s", name);
    out.integer = p->kind == CB_PARAM_INT;
    char buf[512];
    if (strlen(text) >= sizeof buf)
        return cb_error_set_param(err, CB_ERR_SYNTAX, name, "%s: value longer than %zu characters",
                                  name, sizeof buf - 1);
    snprintf(buf, sizeof buf, "%s", text);
    char *parts[CB_RANGE_LEVELS_MAX + 1];
    int np = 0;
    const char sep = strchr(buf, ',') ? ',' : ':';
    for (char *s = buf;; np++) {
        if (np > CB_RANGE_LEVELS_MAX)
            return cb_error_set_param(err, CB_ERR_RANGE, name, "%s = %s: more than %d values",
                                      name, text, CB_RANGE_LEVELS_MAX);
        char *e = strchr(s, sep);
        parts[np] = s;
        /* trim */
        while (*parts[np] == ' ' || *parts[np] == '\t')
            parts[np]++;
        if (e)
            *e = '\0';
        char *end = parts[np] + strlen(parts[np]);
        while (end > parts[np] && (end[-1] == ' ' || end[-1] == '\t'))
            *--end = '\0';
        if (!e) {
            np++;
            break;
        }
        s = e + 1;
    }
    cb_status st;
    if (sep == ',') {
        for (int i = 0; i < np; i++) {
            if ((st = range_value(p, name, text, parts[i], &out.level[i], err)) != CB_OK)
                return st;
            for (int k = 0; k < i; k++)
                if (out.level[k] == out.level[i])
                    return cb_error_set_value(err, CB_ERR_INPUT, name, out.level[i],
                                              "%s = %s: %g is listed twice", name, text,
                                              out.level[i]);
            out.lo = i ? fmin(out.lo, out.level[i]) : out.level[i];
            out.hi = i ? fmax(out.hi, out.level[i]) : out.level[i];
        }
        out.nlevels = np;
    } else {
        if (np != 2 && np != 3)
            return cb_error_set_param(err, CB_ERR_SYNTAX, name,
                                      "%s = %s: write FROM:TO, FROM:TO:N or A,B,C", name, text);
        if ((st = range_value(p, name, text, parts[0], &out.lo, err)) != CB_OK ||
            (st = range_value(p, name, text, parts[1], &out.hi, err)) != CB_OK)
            return st;
        if (!(out.hi > out.lo))
            return cb_error_set_value(err, CB_ERR_RANGE, name, out.hi,
                                      "%s = %s: TO (%g) must be above FROM (%g)", name, text,
                                      out.hi, out.lo);
        if (np == 3) {
            int n;
            const char *why;
            if (cb_parse_int(parts[2], &n, &why) != CB_OK || n < 2 || n > CB_RANGE_LEVELS_MAX)
                return cb_error_set_range(err, CB_ERR_RANGE, name, n, 2, CB_RANGE_LEVELS_MAX,
                                          "%s = %s: N must be a whole number from 2 to %d", name,
                                          text, CB_RANGE_LEVELS_MAX);
            out.nlevels = n;
            for (int i = 0; i < n; i++)
                out.level[i] = i == n - 1 ? out.hi : out.lo + (out.hi - out.lo) * i / (n - 1);
            if (out.integer)
                for (int i = 0; i < n; i++) {
                    out.level[i] = round(out.level[i]);
                    if (i && out.level[i] == out.level[i - 1])
                        return cb_error_set_range(err, CB_ERR_RANGE, name, n, 2,
                                                  out.hi - out.lo + 1,
                                                  "%s = %s: %d levels of a whole number between "
                                                  "%g and %g repeat values",
                                                  name, text, n, out.lo, out.hi);
                }
        } else if (out.integer) {
            if (out.hi - out.lo + 1 > CB_RANGE_LEVELS_MAX)
                return cb_error_set_param(err, CB_ERR_RANGE, name,
                                          "%s = %s: more than %d whole values", name, text,
                                          CB_RANGE_LEVELS_MAX);
            for (double v = out.lo; v <= out.hi; v += 1.0)
                out.level[out.nlevels++] = v;
        }
    }
    *r = out;
    return CB_OK;
}

cb_status cb_design_variant(const cb_design *base, size_t n, const char *const *names,
                            const double *values, cb_design *out, cb_error *err)
{
    if (!base || !out || (n && (!names || !values)))
        return cb_error_set(err, CB_ERR_INPUT, "cb_design_variant: NULL argument");
    cb_design *d = malloc(sizeof *d);
    if (!d)
        return cb_error_set(err, CB_ERR_NOMEM, "out of memory");
    *d = *base;
    cb_status st = CB_OK;
    for (size_t i = 0; i < n && st == CB_OK; i++)
        st = cb_design_set_value(d, names[i], values[i], err);
    if (st == CB_OK)
        st = cb_design_derive(d, NULL, err);
    if (st == CB_OK)
        st = cb_design_validate(d, err);
    if (st == CB_OK)
        *out = *d;
    free(d);
    return st;
}

/* ---- evaluation ------------------------------------------------------------------ */

const char *cb_evaluation_status_name(cb_evaluation_status s)
{
    switch (s) {
    case CB_EVAL_OK: return "ok";
    case CB_EVAL_NO_SOLUTION: return "no_solution";
    case CB_EVAL_INFEASIBLE: return "infeasible";
    }
    return "unknown";
}

static int solved(const cb_point *p)
{
    return p->status == CB_POINT_OK || p->status == CB_POINT_COUNTERPRODUCTIVE ||
           p->status == CB_POINT_CAVITATING;
}

cb_status cb_design_evaluate(const cb_design *d, const cb_duty *duty, double step_rad,
                             cb_evaluation *e, cb_error *err)
{
    if (!d || !e)
        return cb_error_set(err, CB_ERR_INPUT, "cb_design_evaluate: NULL argument");
    cb_status st = cb_duty_check(duty, err);
    if (st != CB_OK)
        return st;
    if (!(step_rad >= 0.0))
        return cb_error_set_value(err, CB_ERR_RANGE, "step", step_rad,
                                  "angular step %g rad must be >= 0", step_rad);
    memset(e, 0, sizeof *e);
    cb_model *m = NULL;
    cb_error me;
    if (cb_model_create(d, step_rad > 0.0 ? step_rad : CB_DEG, &m, &me) != CB_OK) {
        e->status = CB_EVAL_INFEASIBLE;
        snprintf(e->reason, sizeof e->reason, "%s", me.message);
        return CB_OK;
    }
    cb_design_summary sum;
    cb_tables_summary(m->t, &sum);
    e->ratio_theoretical = sum.ratio_theoretical;
    e->max_pressure_angle = sum.max_pressure_angle;
    e->curvature_margin = sum.min_curvature_margin;
    cb_space sp;
    if (cb_space_compute(d, &sp, &me) != CB_OK) {
        cb_model_free(m);
        e->status = CB_EVAL_INFEASIBLE;
        snprintf(e->reason, sizeof e->reason, "%s", me.message);
        return CB_OK;
    }
    e->outer_diameter = sp.outer_diameter;
    e->length = sp.length;
    e->mass = sp.mass;
    e->power_density = sp.power_density;

    double wsum = 0.0, weta = 0.0;
    int nsolved = 0;
    e->efficiency_min = 1.0;
    for (int i = 0; i < duty->n; i++) {
        const cb_duty_point *dp = &duty->point[i];
        cb_conditions c;
        cb_conditions_default(&c);
        c.form = CB_FORM_P1_Q1;
        c.p1 = dp->p1;
        c.q1 = dp->q1;
        c.p3 = dp->p3;
        c.temp = dp->temp;
        cb_point *p = &e->point[i];
        if (cb_point_solve(m, &c, p, NULL, &me) != CB_OK) {
            cb_model_free(m);
            memset(e->point, 0, sizeof e->point);
            e->status = CB_EVAL_INFEASIBLE;
            snprintf(e->reason, sizeof e->reason, "duty point '%.31s': %.200s", dp->name,
                     me.message);
            return CB_OK;
        }
        e->points++;
        cb_region r = cb_point_region(p);
        if ((int)r >= 0 && r < CB_REGION_COUNT)
            e->count[r]++;
        double eta = solved(p) ? p->efficiency : 0.0;
        weta += dp->weight * eta;
        wsum += dp->weight;
        e->efficiency_min = fmin(e->efficiency_min, eta);
        if (!solved(p))
            continue;
        double margin = p->p3 - p->min_p3;
        if (nsolved == 0) {
            e->ratio_min = e->ratio_max = p->pressure_ratio;
            e->q2_ripple_max_pct = p->q2_ripple_pct;
            e->p3_margin_min = margin;
            e->speed_max_rpm = p->speed_rpm;
        } else {
            e->ratio_min = fmin(e->ratio_min, p->pressure_ratio);
            e->ratio_max = fmax(e->ratio_max, p->pressure_ratio);
            e->q2_ripple_max_pct = fmax(e->q2_ripple_max_pct, p->q2_ripple_pct);
            e->p3_margin_min = fmin(e->p3_margin_min, margin);
            e->speed_max_rpm = fmax(e->speed_max_rpm, p->speed_rpm);
        }
        nsolved++;
    }
    cb_model_free(m);
    e->efficiency = weta / wsum;
    if (nsolved == 0) {
        e->status = CB_EVAL_NO_SOLUTION;
        snprintf(e->reason, sizeof e->reason, "no duty point has a solution (%s)",
                 e->point[0].reason[0] ? e->point[0].reason : "inoperable");
    }
    return CB_OK;
}

/* ---- field tables ------------------------------------------------------------------ */

static const char *status_text(const void *r)
{
    return cb_evaluation_status_name(((const cb_evaluation *)r)->status);
}

#define OK_OR_NONE (CB_WHEN(CB_EVAL_OK) | CB_WHEN(CB_EVAL_NO_SOLUTION))
#define ER(member, nm, un, sc, wh, desc) CB_F_REAL(cb_evaluation, member, nm, un, sc, "%.6g", wh, desc)
#define EC(k, nm, desc) CB_F_INT(cb_evaluation, count[k], nm, OK_OR_NONE, desc)
static const cb_field evaluation_rows[] = {
    {.name = "status", .unit = "", .type = CB_FIELD_TEXT,
     .description = "ok, no_solution (no duty point runs) or infeasible (the design is refused: see reason)",
     .text = status_text},
    CB_F_TEXT(cb_evaluation, reason, "reason", CB_WHEN(CB_EVAL_INFEASIBLE) | CB_WHEN(CB_EVAL_NO_SOLUTION),
              "why the design was refused or no point runs"),
    CB_F_INT(cb_evaluation, points, "points", OK_OR_NONE, "duty points solved"),
    EC(CB_REGION_VALID, "valid_points", "duty points where the machine boosts"),
    EC(CB_REGION_COUNTERPRODUCTIVE, "counterproductive_points", "duty points where it loses pressure"),
    EC(CB_REGION_INOPERABLE, "inoperable_points", "duty points the feed cannot drive"),
    EC(CB_REGION_CAVITATING, "cavitating_points", "duty points where a filling chamber cavitates"),
    EC(CB_REGION_NOT_CONVERGED, "not_converged_points", "duty points without a converged solution"),
    ER(efficiency, "efficiency", "", 1.0, OK_OR_NONE,
       "duty-weighted eq. 14 efficiency, sum w_i eta_i / sum w_i (0 where a point does not run)"),
    ER(efficiency_min, "efficiency_min", "", 1.0, OK_OR_NONE, "lowest efficiency over the duty points"),
    ER(ratio_min, "ratio_min", "", 1.0, CB_WHEN(CB_EVAL_OK), "lowest pressure ratio p2/p1 over the running duty points"),
    ER(ratio_max, "ratio_max", "", 1.0, CB_WHEN(CB_EVAL_OK), "highest pressure ratio p2/p1 over the running duty points"),
    ER(ratio_theoretical, "ratio_theoretical", "", 1.0, OK_OR_NONE, "displacement ratio D_M/D_P (eq. 5)"),
    ER(q2_ripple_max_pct, "q2_ripple_max_pct", "%", 1.0, CB_WHEN(CB_EVAL_OK),
       "worst P2 flow ripple over the running duty points (quasi-static model, +-% of the mean)"),
    ER(p3_margin_min, "p3_margin_min_bar", "bar", CB_BAR, CB_WHEN(CB_EVAL_OK),
       "lowest p3 - min_p3 over the running duty points (< 0: a point cavitates)"),
    ER(speed_max_rpm, "speed_max_rpm", "rpm", 1.0, CB_WHEN(CB_EVAL_OK), "highest block speed over the running duty points"),
    ER(max_pressure_angle, "max_pressure_angle_deg", "deg", CB_DEG, OK_OR_NONE, "largest pressure angle of the cam"),
    ER(curvature_margin, "curvature_margin", "", 1.0, OK_OR_NONE,
       "smallest |pitch-curve radius| / roller radius where the cam is convex toward the roller (> 1: no undercut)"),
    ER(outer_diameter, "outer_diameter_mm", "mm", CB_MM, OK_OR_NONE, "housing outer diameter (envelope)"),
    ER(length, "length_mm", "mm", CB_MM, OK_OR_NONE, "housing axial length (envelope)"),
    ER(mass, "mass_kg", "kg", 1.0, OK_OR_NONE, "estimated mass"),
    ER(power_density, "power_density_kw_per_kg", "kW/kg", 1e3, OK_OR_NONE, "rated power / mass"),
};

static const char *evaluation_status_text(int s) { return cb_evaluation_status_name((cb_evaluation_status)s); }

const cb_field_table cb_evaluation_fields = {
    .name = "evaluation",
    .description = "a design evaluated over its duty points (camboost/duty.h): one sweep row, one optimiser candidate",
    .fields = evaluation_rows,
    .n = CB_F_COUNT(evaluation_rows),
    .record_size = sizeof(cb_evaluation),
    .has_status = 1,
    .status_offset = offsetof(cb_evaluation, status),
    .status_name = evaluation_status_text,
};

#define DF(member, nm, un, sc, sh, desc) \
    {.name = nm, .unit = un, .description = desc, .type = CB_FIELD_REAL, \
     .offset = offsetof(cb_duty_point, member), .scale = sc, .shift = sh, .format = "%.6g"}
static const cb_field duty_point_rows[] = {
    CB_F_TEXT(cb_duty_point, name, "name", 0, "the duty point's name"),
    DF(p1, "p1_bar", "bar", CB_BAR, 0.0, "inlet pressure"),
    DF(q1, "q1_lpm", "L/min", CB_LPM, 0.0, "inlet flow"),
    DF(p3, "p3_bar", "bar", CB_BAR, 0.0, "low-pressure port"),
    DF(temp, "temp_c", "degC", 1.0, -CB_ZERO_CELSIUS_K, "oil temperature"),
    DF(weight, "weight", "", 1.0, 0.0, "share of the duty as given (the evaluation normalises the weights)"),
};

const cb_field_table cb_duty_point_fields = {
    .name = "duty_point",
    .description = "one operating point of a duty cycle (camboost/duty.h)",
    .fields = duty_point_rows,
    .n = CB_F_COUNT(duty_point_rows),
    .record_size = sizeof(cb_duty_point),
};
