/* camboost: comparison of two designs (camboost/diff.h). The parameters
 * that differ come from the parameter table; key numbers from the design
 * summary, the space claim and one solved point per design; the maps from
 * cb_map_run on one grid, their pictures on shared colour scales drawn by
 * the gnuplot scripts written here. */
#include "camboost/diff.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "camboost/params.h"
#include "camboost/sizing.h"
#include "camboost/units.h"
#include "fields_impl.h"
#include "output_impl.h"
#include "plot.h"

void cb_diff_settings_default(cb_diff_settings *s)
{
    memset(s, 0, sizeof *s);
    cb_conditions_default(&s->rated);
    s->rated.p1 = 0.0;
    s->rated.q1 = 0.0;
    s->maps = 0;
    cb_map_settings_default(&s->map);
    s->step = 1.0 * CB_DEG;
}

void cb_diff_free(cb_diff *d)
{
    if (!d)
        return;
    free(d->params);
    free(d->cells);
    for (int k = 0; k < 2; k++) {
        cb_map_free(&d->map[k]);
        cb_model_free(d->model[k]);
    }
    memset(d, 0, sizeof *d);
    d->map[0].best = d->map[1].best = -1;
}

static cb_status differing_params(const cb_design *a, const cb_design *b, cb_diff *out,
                                  cb_error *err)
{
    const size_t n = cb_param_count();
    out->params = calloc(n ? n : 1, sizeof *out->params);
    if (!out->params)
        return cb_error_set(err, CB_ERR_NOMEM, "out of memory");
    for (size_t i = 0; i < n; i++) {
        cb_param_info info;
        cb_param_info_at(i, &info);
        char ta[CB_PATH_MAX + 8], tb[CB_PATH_MAX + 8];
        cb_status st = cb_design_get_text(a, info.name, ta, sizeof ta, err);
        if (st == CB_OK)
            st = cb_design_get_text(b, info.name, tb, sizeof tb, err);
        if (st != CB_OK)
            return st;
        if (strcmp(ta, tb) == 0)
            continue;
        cb_diff_param *p = &out->params[out->nparams++];
        snprintf(p->param, sizeof p->param, "%s", info.name);
        snprintf(p->unit, sizeof p->unit, "%s", info.unit);
        snprintf(p->a, sizeof p->a, "%s", ta);
        snprintf(p->b, sizeof p->b, "%s", tb);
    }
    return CB_OK;
}

/* Design k's model, key numbers and point at c. */
static cb_status key_numbers(const cb_design *d, const cb_diff_settings *s, const cb_conditions *c,
                             cb_model **m, cb_diff_design *out, cb_error *err)
{
    snprintf(out->name, sizeof out->name, "%s", d->name);
    cb_design_summary sum;
    cb_space sp;
    cb_status st = cb_model_create(d, s->step, m, err);
    if (st == CB_OK)
        st = cb_design_summarize(d, 0.1 * CB_DEG, &sum, err);
    if (st == CB_OK)
        st = cb_space_compute(d, &sp, err);
    if (st != CB_OK)
        return st;
    out->motor_displacement = sum.motor_displacement;
    out->pump_displacement = sum.pump_displacement;
    out->ratio = sum.ratio_theoretical;
    out->outer_diameter = sp.outer_diameter;
    out->length = sp.length;
    out->mass = sp.mass;
    out->power_density = sp.power_density;
    out->p1 = c->p1;
    out->q1 = c->q1;
    cb_point p;
    if ((st = cb_point_solve(*m, c, &p, NULL, err)) != CB_OK)
        return st;
    out->status = (int)p.status;
    out->p2 = p.p2;
    out->q2 = p.q2;
    out->efficiency = p.efficiency;
    return CB_OK;
}

static double map_eff(const cb_map *m, size_t i)
{
    const cb_point *p = &m->points[i];
    return p->status == CB_POINT_OK && isfinite(p->efficiency) ? p->efficiency : NAN;
}

static cb_status compare_maps(cb_diff *out, const cb_diff_settings *s, cb_error *err)
{
    for (int k = 0; k < 2; k++) {
        cb_status st = cb_map_run(out->model[k], &s->map, &out->map[k], err);
        if (st != CB_OK) {
            cb_error_prefix(err, "design %s: ", out->design[k].name);
            return st;
        }
    }
    out->has_maps = 1;
    const cb_map *a = &out->map[0], *b = &out->map[1];
    out->ncells = (size_t)a->n_p1 * (size_t)a->n_q1;
    out->cells = calloc(out->ncells ? out->ncells : 1, sizeof *out->cells);
    if (!out->cells)
        return cb_error_set(err, CB_ERR_NOMEM, "out of memory");
    double sum = 0.0;
    out->diff_min = NAN;
    out->diff_max = NAN;
    for (size_t i = 0; i < out->ncells; i++) {
        cb_diff_cell *c = &out->cells[i];
        c->p1 = a->points[i].p1;
        c->q1 = a->points[i].q1;
        c->efficiency_a = map_eff(a, i);
        c->efficiency_b = map_eff(b, i);
        c->efficiency_diff = c->efficiency_b - c->efficiency_a;
        if (isfinite(c->efficiency_diff)) {
            out->points_both++;
            sum += c->efficiency_diff;
            out->diff_min = out->points_both == 1 ? c->efficiency_diff
                                                  : fmin(out->diff_min, c->efficiency_diff);
            out->diff_max = out->points_both == 1 ? c->efficiency_diff
                                                  : fmax(out->diff_max, c->efficiency_diff);
        }
    }
    out->diff_mean = out->points_both ? sum / out->points_both : NAN;
    return CB_OK;
}

cb_status cb_diff_run(const cb_design *a, const cb_design *b, const cb_diff_settings *s,
                      cb_diff *out, cb_error *err)
{
    if (!a || !b || !out)
        return cb_error_set(err, CB_ERR_INPUT, "cb_diff_run: NULL argument");
    cb_diff_settings def;
    if (!s) {
        cb_diff_settings_default(&def);
        s = &def;
    }
    memset(out, 0, sizeof *out);
    out->map[0].best = out->map[1].best = -1;
    cb_conditions c = s->rated;
    if (!(c.p1 > 0.0) || !(c.q1 > 0.0)) {
        c.p1 = a->rated_pressure;
        c.q1 = a->rated_flow;
    }
    cb_status st = differing_params(a, b, out, err);
    for (int k = 0; st == CB_OK && k < 2; k++) {
        const cb_design *d = k ? b : a;
        st = key_numbers(d, s, &c, &out->model[k], &out->design[k], err);
        if (st != CB_OK)
            cb_error_prefix(err, "design %s: ", d->name);
    }
    if (st == CB_OK && s->maps)
        st = compare_maps(out, s, err);
    if (st != CB_OK)
        cb_diff_free(out);
    return st;
}

/* ---- field tables ------------------------------------------------------------ */

static const cb_field param_rows[] = {
    CB_F_TEXT(cb_diff_param, param, "param", 0, "the parameter, section.key"),
    CB_F_TEXT(cb_diff_param, unit, "unit", 0, "its unit"),
    CB_F_TEXT(cb_diff_param, a, "a", 0, "design A's value, as a design file holds it"),
    CB_F_TEXT(cb_diff_param, b, "b", 0, "design B's value"),
};

const cb_field_table cb_diff_param_fields = {
    .name = "diff_param",
    .description = "a parameter whose value differs between two designs (camboost diff)",
    .fields = param_rows,
    .n = CB_F_COUNT(param_rows),
    .record_size = sizeof(cb_diff_param),
};

static const char *point_status_name(int s) { return cb_point_status_name((cb_point_status)s); }

static const char *design_status_text(const void *record)
{
    return point_status_name(((const cb_diff_design *)record)->status);
}

#define SOLVED (CB_WHEN(CB_POINT_OK) | CB_WHEN(CB_POINT_COUNTERPRODUCTIVE))
#define DR(member, nm, un, sc, wh, desc) CB_F_REAL(cb_diff_design, member, nm, un, sc, "%.6g", wh, desc)
static const cb_field design_rows[] = {
    CB_F_TEXT(cb_diff_design, name, "design", 0, "the design's name"),
    DR(motor_displacement, "motor_displacement_cc", "cc", 1e-6, 0, "D_M, eq. 3"),
    DR(pump_displacement, "pump_displacement_cc", "cc", 1e-6, 0, "D_P, eq. 4"),
    DR(ratio, "ratio_theoretical", "", 1.0, 0, "r = D_M/D_P, eq. 5"),
    DR(outer_diameter, "outer_diameter_mm", "mm", 1e-3, 0, "envelope outer diameter (docs/model.md §2.5)"),
    DR(length, "length_mm", "mm", 1e-3, 0, "envelope length"),
    DR(mass, "mass_kg", "kg", 1.0, 0, "estimated mass"),
    DR(power_density, "power_density_kw_per_kg", "kW/kg", 1e3, 0, "rated power / mass"),
    DR(p1, "p1_bar", "bar", CB_BAR, 0, "inlet pressure of the comparison point"),
    DR(q1, "q1_lpm", "L/min", CB_LPM, 0, "inlet flow of the comparison point"),
    {.name = "status", .unit = "", .description = "solver status at the comparison point",
     .type = CB_FIELD_TEXT, .text = design_status_text},
    DR(p2, "p2_bar", "bar", CB_BAR, SOLVED, "outlet pressure there"),
    DR(q2, "q2_lpm", "L/min", CB_LPM, SOLVED, "outlet flow there"),
    DR(efficiency, "efficiency", "", 1.0, SOLVED, "efficiency there, eq. 14"),
};

const cb_field_table cb_diff_design_fields = {
    .name = "diff_design",
    .description = "one design's key numbers in a comparison (camboost diff)",
    .fields = design_rows,
    .n = CB_F_COUNT(design_rows),
    .record_size = sizeof(cb_diff_design),
    .has_status = 1,
    .status_offset = offsetof(cb_diff_design, status),
    .status_name = point_status_name,
};

#define CR(member, nm, desc) CB_F_REAL(cb_diff_cell, member, nm, "", 1.0, "%.6f", 0, desc)
static const cb_field cell_rows[] = {
    CB_F_REAL(cb_diff_cell, p1, "p1_bar", "bar", CB_BAR, "%.4g", 0, "inlet pressure"),
    CB_F_REAL(cb_diff_cell, q1, "q1_lpm", "L/min", CB_LPM, "%.4g", 0, "inlet flow"),
    CR(efficiency_a, "efficiency_a", "design A's efficiency (empty: not ok)"),
    CR(efficiency_b, "efficiency_b", "design B's efficiency (empty: not ok)"),
    CR(efficiency_diff, "efficiency_diff", "B - A (empty unless both are ok)"),
};

const cb_field_table cb_diff_map_fields = {
    .name = "diff_map",
    .description = "one grid point of two designs' maps and their efficiency difference (camboost diff)",
    .fields = cell_rows,
    .n = CB_F_COUNT(cell_rows),
    .record_size = sizeof(cb_diff_cell),
};

static const cb_field summary_rows[] = {
    CB_F_INT(cb_diff, points_both, "points_both", 0, "grid points where both designs are ok"),
    CB_F_REAL(cb_diff, diff_mean, "efficiency_diff_mean", "", 1.0, "%.6f", 0, "mean of B - A over those points"),
    CB_F_REAL(cb_diff, diff_min, "efficiency_diff_min", "", 1.0, "%.6f", 0, "smallest B - A"),
    CB_F_REAL(cb_diff, diff_max, "efficiency_diff_max", "", 1.0, "%.6f", 0, "largest B - A"),
};

const cb_field_table cb_diff_summary_fields = {
    .name = "diff_summary",
    .description = "the efficiency difference of two designs' maps (camboost diff)",
    .fields = summary_rows,
    .n = CB_F_COUNT(summary_rows),
    .record_size = sizeof(cb_diff),
};

/* ---- writing ------------------------------------------------------------------ */

cb_status cb_diff_json_add(cb_json *j, const cb_diff *d, cb_error *err)
{
    if (!j || !d)
        return cb_error_set(err, CB_ERR_INPUT, "cb_diff_json_add: NULL argument");
    cb_status st = cb_json_add_records(j, "params", &cb_diff_param_fields, d->params, d->nparams,
                                       err);
    json_t *designs = json_object();
    if (!designs)
        return cb_error_set(err, CB_ERR_NOMEM, "out of memory");
    json_object_set_new(designs, "a", cb_json_record_value(&cb_diff_design_fields, &d->design[0]));
    json_object_set_new(designs, "b", cb_json_record_value(&cb_diff_design_fields, &d->design[1]));
    json_object_set_new(cb_json_root(j), "designs", designs);
    if (st == CB_OK && d->has_maps)
        st = cb_json_add_record(j, "map", &cb_diff_summary_fields, d, err);
    return st;
}

/* diff.dat: p1_bar q1_lpm eta_a eta_b d_eta pratio_a pratio_b, one block per
 * Q1, '?' where a value is missing. */
static void write_dat(FILE *f, const cb_diff *d)
{
    const cb_map *a = &d->map[0], *b = &d->map[1];
    fprintf(f, "# p1_bar q1_lpm efficiency_a efficiency_b efficiency_diff pressure_ratio_a pressure_ratio_b\n");
    for (int iq = 0; iq < a->n_q1; iq++) {
        if (iq)
            fputc('\n', f);
        for (int ip = 0; ip < a->n_p1; ip++) {
            const size_t i = (size_t)iq * (size_t)a->n_p1 + (size_t)ip;
            const cb_diff_cell *c = &d->cells[i];
            const double v[5] = {c->efficiency_a, c->efficiency_b, c->efficiency_diff,
                                 isfinite(c->efficiency_a) ? a->points[i].pressure_ratio : NAN,
                                 isfinite(c->efficiency_b) ? b->points[i].pressure_ratio : NAN};
            fprintf(f, "%.6g %.6g", c->p1 / CB_BAR, c->q1 / CB_LPM);
            for (int k = 0; k < 5; k++) {
                if (isfinite(v[k]))
                    fprintf(f, " %.8g", v[k]);
                else
                    fputs(" ?", f);
            }
            fputc('\n', f);
        }
    }
}

/* the range of column values over both designs (col 0: efficiency, 1: ratio) */
static int shared_range(const cb_diff *d, int what, double *lo, double *hi)
{
    int any = 0;
    for (size_t i = 0; i < d->ncells; i++)
        for (int k = 0; k < 2; k++) {
            const double e = k ? d->cells[i].efficiency_b : d->cells[i].efficiency_a;
            if (!isfinite(e))
                continue;
            const double v = what == 0 ? e : d->map[k].points[i].pressure_ratio;
            if (!isfinite(v))
                continue;
            *lo = any ? fmin(*lo, v) : v;
            *hi = any ? fmax(*hi, v) : v;
            any = 1;
        }
    return any;
}

static int picture(const char *dir, const char *name, const char *title, const char *cblabel,
                   int col, double lo, double hi, int diverging, char *why, int why_len)
{
    char body[4096];
    if (!(hi > lo)) {
        lo -= 0.5;
        hi += 0.5;
    }
    snprintf(body, sizeof body,
             "%s"
             "set datafile missing '?'\n"
             "set title \"%s\"\n"
             "set xlabel 'p_1 [bar]'\nset ylabel 'Q_1 [L/min]'\nset cblabel '%s'\n"
             "set view map\nset pm3d map explicit corners2color mean\n"
             "%s\n"
             "set cbrange [%.10g:%.10g]\nset colorbox vertical\nset key off\n"
             "splot 'diff.dat' using 1:2:%d with pm3d notitle\n",
             plot_style, title, cblabel,
             diverging ? "set palette defined (0 '#2166ac', 0.5 '#f7f7f7', 1 '#b2182b')"
                       : "set palette defined (0 '#30123b', 0.2 '#4675ed', 0.4 '#1bcfd4', "
                         "0.6 '#61fc6c', 0.8 '#d1e834', 1 '#fe9b2d')",
             lo, hi, col);
    return plot_render(dir, name, 900, 700, body, why, why_len);
}

static cb_status write_maps(const cb_diff *d, const char *dir, const cb_write_options *o,
                            cb_write_report *rep, cb_error *err)
{
    cb_status st = cb_table_file_write(dir, "diff_map.csv", &cb_diff_map_fields, d->cells,
                                       d->ncells, rep, err);
    if (st != CB_OK)
        return st;
    static const char *const sub[2] = {"a", "b"};
    for (int k = 0; k < 2; k++) {
        char path[1100];
        cb_write_report r;
        memset(&r, 0, sizeof r);
        if ((st = cb_path_join(path, sizeof path, dir, sub[k], err)) != CB_OK ||
            (st = cb_map_write(&d->map[k], d->model[k], path, o, &r, err)) != CB_OK)
            return st;
        cb_write_report_add_sub(rep, sub[k], &r, 0); /* a design's own map files */
    }
    if (!o->plots || d->map[0].n_p1 < 2 || d->map[0].n_q1 < 2)
        return CB_OK;
    char path[1100];
    cb_file f;
    if ((st = cb_path_join(path, sizeof path, dir, "diff.dat", err)) != CB_OK ||
        (st = cb_file_open(&f, path, err)) != CB_OK)
        return st;
    write_dat(f.f, d);
    if ((st = cb_file_commit(&f, err)) != CB_OK)
        return st;
    cb_write_report_add(rep, "diff.dat");
    double elo = 0.0, ehi = 1.0, rlo = 1.0, rhi = 2.0;
    shared_range(d, 0, &elo, &ehi);
    shared_range(d, 1, &rlo, &rhi);
    double m = fmax(fabs(d->diff_min), fabs(d->diff_max));
    if (!(m > 0.0))
        m = 0.01;
    char title[3][256];
    snprintf(title[0], sizeof title[0], "Efficiency of %.31s (scale shared with %.31s)", d->design[0].name,
             d->design[1].name);
    snprintf(title[1], sizeof title[1], "Efficiency of %.31s (scale shared with %.31s)", d->design[1].name,
             d->design[0].name);
    snprintf(title[2], sizeof title[2], "Efficiency difference %.31s - %.31s", d->design[1].name,
             d->design[0].name);
    const struct { const char *name, *title, *label; int col; double lo, hi; int div; } pics[5] = {
        {"diff_efficiency_a", title[0], "η", 3, elo, ehi, 0},
        {"diff_efficiency_b", title[1], "η", 4, elo, ehi, 0},
        {"diff_efficiency_delta", title[2], "Δη", 5, -m, m, 1},
        {"diff_pressure_ratio_a", "Pressure ratio of A (scale shared with B)", "p_2/p_1", 6, rlo, rhi, 0},
        {"diff_pressure_ratio_b", "Pressure ratio of B (scale shared with A)", "p_2/p_1", 7, rlo, rhi, 0},
    };
    rep->images = 1;
    for (int k = 0; k < 5; k++) {
        char why[256] = "";
        const int r = picture(dir, pics[k].name, pics[k].title, pics[k].label, pics[k].col,
                              pics[k].lo, pics[k].hi, pics[k].div, why, sizeof why);
        if (r == 1)
            return cb_error_set(err, CB_ERR_FILE, "%s/%s.gp: cannot write", dir, pics[k].name);
        plot_report(rep, pics[k].name, r, why);
    }
    return CB_OK;
}

cb_status cb_diff_write(const cb_diff *d, const char *dir, const cb_write_options *o,
                        cb_write_report *rep, cb_error *err)
{
    if (!d || !dir)
        return cb_error_set(err, CB_ERR_INPUT, "cb_diff_write: NULL argument");
    cb_write_frame w;
    cb_write_begin(&w, &o, &rep);
    cb_status st = cb_mkdir(dir, err);
    if (st == CB_OK)
        st = cb_table_file_write(dir, "params.csv", &cb_diff_param_fields, d->params, d->nparams,
                                 rep, err);
    if (st == CB_OK)
        st = cb_table_file_write(dir, "designs.csv", &cb_diff_design_fields, d->design, 2, rep,
                                 err);
    if (st == CB_OK && d->has_maps)
        st = write_maps(d, dir, o, rep, err);
    return st;
}
