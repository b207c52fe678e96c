/* camboost: the bench comparison's field tables and files (compare.csv and
 * the pictures of figs. 19-20; see camboost/compare.h). */
#include <math.h>
#include <stddef.h>
#include <stdio.h>
#include <string.h>

#include "camboost/compare.h"
#include "camboost/output.h"
#include "camboost/units.h"
#include "compare_impl.h"
#include "fields_impl.h"
#include "output_impl.h"
#include "plot.h"

/* ---- field tables --------------------------------------------------------- */

/* Statuses at which the point was simulated and compared (cb_compare_point
 * .included: the others have no simulated outlet). */
#define COMPARED                                                                 \
    (CB_WHEN(CB_POINT_OK) | CB_WHEN(CB_POINT_COUNTERPRODUCTIVE) |                \
     CB_WHEN(CB_POINT_CAVITATING))

static const char *cp_status_text(const void *r)
{
    return cb_point_status_name(((const cb_compare_point *)r)->status);
}

static const char *status_name(int s) { return cb_point_status_name((cb_point_status)s); }

#define MEAS(member, nm, un, sc, desc)                                           \
    CB_F_REAL(cb_compare_point, measured.member, nm, un, sc, "%.6g", 0u, desc)

static const cb_field compare_point_fields[] = {
    CB_F_INT(cb_compare_point, measured.line, "line", 0u, "line of the bench file"),
    MEAS(p1, "p1_bar", "bar", CB_BAR, "measured inlet pressure, gauge"),
    MEAS(q1, "q1_lpm", "L/min", CB_LPM, "measured inlet flow"),
    MEAS(p3, "p3_bar", "bar", CB_BAR, "low-pressure port and case, gauge (default 20)"),
    {.name = "temp_c", .unit = "°C", .description = "oil temperature (default 50)",
     .type = CB_FIELD_REAL, .offset = offsetof(cb_compare_point, measured.temp), .scale = 1.0,
     .shift = -CB_ZERO_CELSIUS_K, .format = "%.6g"},
    MEAS(p2, "p2_measured_bar", "bar", CB_BAR, "measured outlet pressure, gauge"),
    MEAS(q2, "q2_measured_lpm", "L/min", CB_LPM, "measured outlet flow"),
    CB_F_REAL(cb_compare_point, p2_sim, "p2_simulated_bar", "bar", CB_BAR, "%.4f", COMPARED,
              "simulated outlet pressure at the measured inputs (forward form p1, Q1)"),
    CB_F_REAL(cb_compare_point, q2_sim, "q2_simulated_lpm", "L/min", CB_LPM, "%.5f", COMPARED,
              "simulated outlet flow"),
    CB_F_REAL(cb_compare_point, pressure_error_pct, "pressure_error_pct", "%", 1.0, "%.4f", COMPARED,
              "eq. 15 on p2: 100 (sim - exp) / exp"),
    CB_F_REAL(cb_compare_point, flow_error_pct, "flow_error_pct", "%", 1.0, "%.4f", COMPARED,
              "eq. 15 on Q2"),
    CB_F_REAL(cb_compare_point, speed_rpm, "speed_rpm", "rpm", 1.0, "%.2f", COMPARED,
              "simulated block speed"),
    {.name = "status", .unit = "", .description = "of the simulation: ok, counterproductive, inoperable, cavitating or not_converged",
     .type = CB_FIELD_TEXT, .text = cp_status_text},
    {.name = "reason", .unit = "", .description = "why, for a status other than ok",
     .type = CB_FIELD_TEXT, .offset = offsetof(cb_compare_point, reason),
     .flags = CB_FIELD_NO_CSV | CB_FIELD_OMIT_EMPTY},
    {.name = "included", .unit = "", .description = "counted in the statistics (ok, counterproductive or cavitating)",
     .type = CB_FIELD_BOOL, .offset = offsetof(cb_compare_point, included), .flags = CB_FIELD_NO_CSV},
    {.name = "outside_fit_range", .unit = "", .type = CB_FIELD_BOOL, .offset = offsetof(cb_compare_point, warned),
     .description = "the simulation carries warnings: it leaves the fitted ranges (docs/model.md §9.9)"},
    {.name = "warnings", .unit = "", .type = CB_FIELD_TEXT, .offset = offsetof(cb_compare_point, warning_names),
     .flags = CB_FIELD_NO_CSV,
     .description = "the simulation's warnings, comma-separated (as in camboost point --json); empty: none"},
};

const cb_field_table cb_compare_point_fields = {
    .name = "compare_point",
    .description = "one bench point against its simulation (compare.csv rows)",
    .fields = compare_point_fields,
    .n = CB_F_COUNT(compare_point_fields),
    .record_size = sizeof(cb_compare_point),
    .has_status = 1,
    .status_offset = offsetof(cb_compare_point, status),
    .status_name = status_name,
};

static const cb_field stats_fields[] = {
    CB_F_REAL(cb_compare_stats, min, "min", "%", 1.0, "%.4f", 0u, "smallest signed error"),
    CB_F_REAL(cb_compare_stats, max, "max", "%", 1.0, "%.4f", 0u, "largest signed error"),
    CB_F_REAL(cb_compare_stats, mean, "mean", "%", 1.0, "%.4f", 0u, "mean signed error"),
    CB_F_INT(cb_compare_stats, n, "points", 0u, "points in the statistics"),
};

const cb_field_table cb_compare_stats_fields = {
    .name = "compare_stats",
    .description = "min / max / mean of eq. 15 over the included points (table 1)",
    .fields = stats_fields,
    .n = CB_F_COUNT(stats_fields),
    .record_size = sizeof(cb_compare_stats),
};

static const cb_field skip_fields[] = {
    CB_F_INT(cb_bench_skip, line, "line", 0u, "line of the bench file (0: unknown)"),
    CB_F_TEXT(cb_bench_skip, message, "message", 0u, "FILE:LINE: what is wrong"),
};

static const cb_field_table skip_table = {
    .name = "bench_skip",
    .description = "a bench row left out (skip_bad)",
    .fields = skip_fields,
    .n = CB_F_COUNT(skip_fields),
    .record_size = sizeof(cb_bench_skip),
};

static const char *error_definition(const void *r)
{
    (void)r;
    return "100 (sim - exp) / exp (eq. 15)";
}

static const cb_field compare_fields[] = {
    CB_F_TEXT(cb_compare, measured, "measured", 0u, "the bench file"),
    CB_F_TEXT(cb_compare, design, "design", 0u, "name of the design simulated"),
    {.name = "error_definition", .unit = "", .description = "how the errors are defined",
     .type = CB_FIELD_TEXT, .text = error_definition},
    CB_F_INT(cb_compare, n, "points_read", 0u, "bench points compared"),
    CB_F_INT(cb_compare, nincluded, "points_in_statistics", 0u,
             "points simulated and counted (ok, counterproductive or cavitating)"),
    {.name = "pressure_error_pct", .unit = "%", .description = "table 1: errors on the outlet pressure p2",
     .type = CB_FIELD_OBJECT, .offset = offsetof(cb_compare, pressure), .sub = &cb_compare_stats_fields},
    {.name = "flow_error_pct", .unit = "%", .description = "table 1: errors on the outlet flow Q2",
     .type = CB_FIELD_OBJECT, .offset = offsetof(cb_compare, flow), .sub = &cb_compare_stats_fields},
    {.name = "points", .unit = "", .description = "every bench point (compare_point)",
     .type = CB_FIELD_ARRAY, .offset = offsetof(cb_compare, points), .sub = &cb_compare_point_fields,
     .count_offset = offsetof(cb_compare, n), .flags = CB_FIELD_NO_TEXT},
    {.name = "skipped", .unit = "", .description = "rows left out (skip_bad)",
     .type = CB_FIELD_ARRAY, .offset = offsetof(cb_compare, skipped), .sub = &skip_table,
     .count_offset = offsetof(cb_compare, nskipped)},
};

const cb_field_table cb_compare_fields = {
    .name = "compare",
    .description = "simulation against bench measurements (compare --json, table 1)",
    .fields = compare_fields,
    .n = CB_F_COUNT(compare_fields),
    .record_size = sizeof(cb_compare),
};

/* ---- pictures ------------------------------------------------------------- */

/* 1-based column of a field in the table's CSV (0 if it is not there). */
static int csv_column(const cb_field_table *t, const char *name)
{
    int col = 0;
    for (size_t i = 0; i < t->n; i++) {
        const cb_field *f = &t->fields[i];
        if ((f->flags & CB_FIELD_NO_CSV) || f->type == CB_FIELD_ARRAY || f->type == CB_FIELD_OBJECT)
            continue;
        col++;
        if (strcmp(f->name, name) == 0)
            return col;
    }
    return 0;
}

/* The value of a compare_point field in output units (NaN: none). */
static double value(const cb_compare_point *p, const char *name)
{
    const cb_field_table *t = &cb_compare_point_fields;
    return cb_field_value(t, cb_field_find(t, name), p);
}

/* Axis range covering the measured and simulated values, with a margin. */
static void axis_range(const cb_compare *r, const char *meas, const char *sim, double *lo,
                       double *hi)
{
    double a = INFINITY, b = -INFINITY;
    for (int i = 0; i < r->n; i++) {
        const double v[2] = {value(&r->points[i], meas), value(&r->points[i], sim)};
        for (int k = 0; k < 2; k++)
            if (isfinite(v[k])) {
                a = fmin(a, v[k]);
                b = fmax(b, v[k]);
            }
    }
    const double span = b > a ? b - a : fmax(1.0, fabs(a));
    *lo = fmax(0.0, a - 0.08 * span);
    *hi = b + 0.08 * span;
}

/* One scatter picture (flow 0: p2, fig. 19; flow 1: Q2, fig. 20). Returns
 * plot_render's code; why holds the reason for 1 and 2. */
static int render(const char *dir, int flow, const cb_compare *r, char *why, size_t why_len)
{
    const char *meas = flow ? "q2_measured_lpm" : "p2_measured_bar";
    const char *sim = flow ? "q2_simulated_lpm" : "p2_simulated_bar";
    double lo, hi, cblo = INFINITY, cbhi = -INFINITY;
    axis_range(r, meas, sim, &lo, &hi);
    for (int i = 0; i < r->n; i++) {
        const double p1 = value(&r->points[i], "p1_bar");
        cblo = fmin(cblo, p1);
        cbhi = fmax(cbhi, p1);
    }
    if (!(cbhi > cblo)) {
        cblo -= 1.0;
        cbhi += 1.0;
    }
    const cb_compare_stats *s = flow ? &r->flow : &r->pressure;
    const char *name = flow ? "compare_flow" : "compare_pressure";
    const char *what = flow ? "Outlet flow Q2" : "Outlet pressure p2";
    const char *unit = flow ? "L/min" : "bar";
    const char *sym = flow ? "Q2" : "p2";
    const cb_field_table *t = &cb_compare_point_fields;
    const int cm = csv_column(t, meas), cs = csv_column(t, sim), cp = csv_column(t, "p1_bar");
    char stats[200];
    if (s->n > 0)
        snprintf(stats, sizeof stats, "error (eq. 15), %d points: min %+.2f %%, max %+.2f %%, mean %+.2f %%",
                 s->n, s->min, s->max, s->mean);
    else
        snprintf(stats, sizeof stats, "no simulated point");
    char body[6000];
    snprintf(body, sizeof body,
             "set datafile separator ','\n"
             "set title \"%s: simulated against measured (paper fig. %d)\"\n"
             "set xlabel 'measured %s [%s]'\n"
             "set ylabel '%s [%s]: simulated (dots), measured (x)'\n"
             "set xrange [%.6g:%.6g]\n"
             "set yrange [%.6g:%.6g]\n"
             "set size ratio -1\n"
             "set samples 200\n"
             "set key top left box opaque samplen 2 spacing 1.2\n"
             "set palette defined (0 '#2c1d7a', 1 '#3b528b', 2 '#21918c', 3 '#3fb36e', 4 '#b8a900', 5 '#e0561b')\n"
             "set cbrange [%.6g:%.6g]\n"
             "set cblabel 'p1 [bar]'\n"
             "set colorbox vertical\n"
             "set label 1 \"%s\" at graph 0.98, graph 0.04 right front boxed\n"
             "set style textbox opaque noborder\n"
             "plot '+' using 1:(0.95*$1):(1.05*$1) with filledcurves fc rgb '#e4e4e4' title '±5 %%', \\\n"
             "     x with lines dt 2 lw 1.5 lc rgb '#555555' title 'y = x', \\\n"
             "     'compare.csv' skip 1 using %d:%d:(0):($%d-$%d) with vectors nohead lw 1 lc rgb '#9a9a9a' notitle, \\\n"
             "     '' skip 1 using %d:%d:%d with points pt 7 ps 1.3 lc palette notitle, \\\n"
             "     '' skip 1 using %d:%d:%d with points pt 2 ps 1.6 lw 1.5 lc palette notitle, \\\n"
             "     NaN with points pt 2 ps 1.5 lw 2 lc rgb '#333333' title 'measured (x, on y = x)', \\\n"
             "     NaN with points pt 7 ps 1.2 lc rgb '#333333' title 'simulated (dots, colour = p1)'\n",
             what, flow ? 20 : 19, sym, unit, sym, unit, lo, hi, lo, hi, cblo, cbhi, stats,
             cm, cm, cs, cm, cm, cs, cp, cm, cm, cp);
    return plot_render(dir, name, 900, 820, body, why, (int)why_len);
}

cb_status cb_compare_write(const cb_compare *r, const char *dir, const cb_write_options *o,
                           cb_write_report *rep, cb_error *err)
{
    cb_write_frame w;
    cb_write_begin(&w, &o, &rep);
    cb_status st = cb_mkdir(dir, err);
    if (st != CB_OK)
        return st;
    st = cb_table_file_write(dir, "compare.csv", &cb_compare_point_fields, r->points,
                             (size_t)r->n, rep, err);
    if (st != CB_OK || !o->plots)
        return st;
    rep->images = 1;
    for (int flow = 0; flow < 2; flow++) {
        const char *name = flow ? "compare_flow" : "compare_pressure";
        char why[512], file[64];
        const int rc = render(dir, flow, r, why, sizeof why);
        if (rc == 1)
            return cb_error_set(err, CB_ERR_FILE, "%s", why);
        if (rc == 0) {
            snprintf(file, sizeof file, "%s.png", name);
            cb_write_report_add(rep, file);
            snprintf(file, sizeof file, "%s.svg", name);
            cb_write_report_add(rep, file);
        } else {
            rep->images = 0;
            if (!rep->warning[0])
                snprintf(rep->warning, sizeof rep->warning, "%s", why);
        }
        snprintf(file, sizeof file, "%s.gp", name);
        cb_write_report_add(rep, file);
    }
    return CB_OK;
}
