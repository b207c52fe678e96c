/* camboost: the map's files (see cb_map_write in camboost/study.h): map.csv
 * through the "map" field table, map.dat for gnuplot, and the pictures of
 * paper figs. 13–16 (efficiency, pressure ratio, outlet flow, operating
 * regions with the minimum-p3 contours); and the map's JSON summary
 * through the "map_summary" and "map_best" field tables. */
#include "camboost/study.h"

#include <math.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "camboost/hdf5.h"
#include "camboost/output.h"
#include "camboost/units.h"
#include "fields_impl.h"
#include "output_impl.h"
#include "plot.h"

/* ---- field tables ---------------------------------------------------------- */

static const char *status_text(const void *r)
{
    return cb_point_status_name(((const cb_point *)r)->status);
}

static const char *region_text(const void *r) { return cb_region_name(cb_point_region(r)); }

static const char *point_status_name(int s) { return cb_point_status_name((cb_point_status)s); }

/* A map row has a value in every column at every status (the solver's
 * standstill values where the machine does not run: efficiency 0 where
 * inoperable, paper fig. 13), so `when` is 0 throughout. */
#define MREAL(member, nm, un, sc, fmt, desc)                                     \
    {.name = nm, .unit = un, .description = desc, .type = CB_FIELD_REAL,         \
     .offset = offsetof(cb_point, member), .scale = sc, .format = fmt}
#define MLOSS(member, nm, desc) MREAL(losses.member, nm, "W", 1.0, "%.4f", desc)

static const cb_field map_fields[] = {
    MREAL(p1, "p1_bar", "bar", CB_BAR, "%.4f", "inlet pressure p1 of the grid point, gauge"),
    MREAL(q1, "q1_lpm", "L/min", CB_LPM, "%.4f", "inlet flow Q1 of the grid point"),
    MREAL(p3, "p3_bar", "bar", CB_BAR, "%.4f", "low-pressure port P3 and case, gauge"),
    {.name = "temp_c", .unit = "°C", .description = "oil temperature", .type = CB_FIELD_REAL,
     .offset = offsetof(cb_point, temp), .shift = -CB_ZERO_CELSIUS_K, .format = "%.2f"},
    {.name = "status", .unit = "", .type = CB_FIELD_TEXT, .text = status_text,
     .description = "ok, counterproductive, inoperable, cavitating or not_converged"},
    MREAL(p2, "p2_bar", "bar", CB_BAR, "%.4f", "outlet pressure p2 (p3 where inoperable)"),
    MREAL(q2, "q2_lpm", "L/min", CB_LPM, "%.5f", "outlet flow Q2 (0 where inoperable)"),
    MREAL(q3, "q3_lpm", "L/min", CB_LPM, "%.5f", "net flow out of P3 (negative: P3 supplies)"),
    MREAL(speed_rpm, "speed_rpm", "rpm", 1.0, "%.3f", "block speed (0 where inoperable)"),
    MREAL(pressure_ratio, "pressure_ratio", "", 1.0, "%.6f", "p2 / p1 (paper fig. 14)"),
    MREAL(flow_ratio, "flow_ratio", "", 1.0, "%.6f", "Q2 / Q1"),
    MREAL(efficiency, "efficiency", "", 1.0, "%.6f",
          "p2 Q2 / (p1 Q1) (paper eq. 14, fig. 13); 0 where inoperable"),
    MREAL(q2_ripple_pct, "q2_ripple_pct", "%", 1.0, "%.4f",
          "P2 flow ripple, 100 (max - min) / (2 mean)"),
    MREAL(min_p3, "min_p3_bar", "bar", CB_BAR, "%.4f",
          "lowest p3 that keeps every filling chamber above the cavitation pressure (fig. 16)"),
    {.name = "t2_c", .unit = "°C", .type = CB_FIELD_REAL, .offset = offsetof(cb_point, t2),
     .shift = -CB_ZERO_CELSIUS_K, .format = "%.3f",
     .description = "oil temperature at the outlet P2, heated by the losses (docs/model.md §7.6); the inlet temperature where the machine does not run"},
    {.name = "t3_c", .unit = "°C", .type = CB_FIELD_REAL, .offset = offsetof(cb_point, t3),
     .shift = -CB_ZERO_CELSIUS_K, .format = "%.3f",
     .description = "oil temperature at P3 (the case oil), heated by the losses; the inlet temperature where the machine does not run"},
    MLOSS(throttle_p1, "throttle_p1_w", "throttling in the P1 channels and valve"),
    MLOSS(throttle_p2, "throttle_p2_w", "throttling in the P2 channels and valve"),
    MLOSS(throttle_p3, "throttle_p3_w", "throttling in the P3 channels and valve"),
    MLOSS(leak_13, "leak_13_w", "leakage P1 -> P3 (dp Q)"),
    MLOSS(leak_23, "leak_23_w", "leakage P2 -> P3"),
    MLOSS(leak_21, "leak_21_w", "leakage P2 -> P1"),
    MLOSS(friction_rb, "friction_roller_bushing_w", "roller/bushing friction"),
    MLOSS(friction_pb, "friction_piston_bore_w", "piston/bore friction"),
    MLOSS(bearing, "bearing_w", "rotor bearing (SKF frictional moment x speed)"),
    MLOSS(compress_head, "compress_head_w",
          "compressibility of the head dead volumes (paper eq. 13)"),
    MLOSS(compress_foot, "compress_foot_w", "compressibility of the foot dead volumes"),
    MREAL(power_in, "power_in_w", "W", 1.0, "%.3f", "sum of p Q over the ports where flow enters"),
    MREAL(power_out, "power_out_w", "W", 1.0, "%.3f", "sum of p Q over the ports where flow leaves"),
    {.name = "warnings", .unit = "", .type = CB_FIELD_INT, .offset = offsetof(cb_point, warning_count),
     .description = "number of warnings: where the point leaves the fitted ranges (camboost point --json "
                    "names them; docs/model.md §9.9)"},
    {.name = "region", .unit = "", .type = CB_FIELD_TEXT, .text = region_text,
     .description = "operating region (cb_point_region): valid, counter-productive, "
                    "inoperable, cavitating or not converged"},
};

const cb_field_table cb_map_fields = {
    .name = "map",
    .description = "one grid point of a map (map.csv rows, p1 varying fastest)",
    .fields = map_fields,
    .n = CB_F_COUNT(map_fields),
    .record_size = sizeof(cb_point),
    .has_status = 1,
    .status_offset = offsetof(cb_point, status),
    .status_name = point_status_name,
};

/* The JSON summary: a record built from the map by cb_map_summary_add. */
typedef struct map_axis {
    double from, to;
    int n;
} map_axis;

typedef struct map_summary {
    double temp, p3; /* K, Pa */
    struct {
        map_axis p1, q1;
        int points;
    } grid;
    int counts[CB_POINT_STATUS_COUNT];
} map_summary;

#define AXIS_TABLE(var, unit_name, sc, un, what)                                  \
    static const cb_field var##_fields[] = {                                      \
        {.name = "from_" unit_name, .unit = un, .type = CB_FIELD_REAL,            \
         .offset = offsetof(map_axis, from), .scale = sc,                         \
         .description = "first grid value of " what},                             \
        {.name = "to_" unit_name, .unit = un, .type = CB_FIELD_REAL,              \
         .offset = offsetof(map_axis, to), .scale = sc,                           \
         .description = "last grid value of " what " (included)"},                \
        CB_F_INT(map_axis, n, "n", 0, "number of grid values of " what),          \
    };                                                                            \
    static const cb_field_table var = {.name = #var, .description = "grid of " what, \
                                       .fields = var##_fields,                    \
                                       .n = CB_F_COUNT(var##_fields),             \
                                       .record_size = sizeof(map_axis)}

AXIS_TABLE(map_axis_p1, "bar", CB_BAR, "bar", "p1");
AXIS_TABLE(map_axis_q1, "lpm", CB_LPM, "L/min", "Q1");

static const cb_field map_grid_fields[] = {
    {.name = "p1", .unit = "", .type = CB_FIELD_OBJECT, .sub = &map_axis_p1,
     .offset = offsetof(map_summary, grid.p1) - offsetof(map_summary, grid),
     .description = "inlet pressure grid"},
    {.name = "q1", .unit = "", .type = CB_FIELD_OBJECT, .sub = &map_axis_q1,
     .offset = offsetof(map_summary, grid.q1) - offsetof(map_summary, grid),
     .description = "inlet flow grid"},
    {.name = "points", .unit = "", .type = CB_FIELD_INT,
     .offset = offsetof(map_summary, grid.points) - offsetof(map_summary, grid),
     .description = "grid points, n of p1 times n of Q1"},
};

static const cb_field_table map_grid = {.name = "map_grid", .description = "the map's grid",
                                        .fields = map_grid_fields,
                                        .n = CB_F_COUNT(map_grid_fields)};

/* fields of the counts[] array, offsets from its start */
#define COUNT(st, nm)                                                            \
    {.name = nm, .unit = "", .type = CB_FIELD_INT, .offset = (st) * sizeof(int), \
     .description = "points of status " nm}
static const cb_field map_count_fields[] = {
    COUNT(CB_POINT_OK, "ok"),
    COUNT(CB_POINT_COUNTERPRODUCTIVE, "counterproductive"),
    COUNT(CB_POINT_INOPERABLE, "inoperable"),
    COUNT(CB_POINT_CAVITATING, "cavitating"),
    COUNT(CB_POINT_NOT_CONVERGED, "not_converged"),
};

static const cb_field_table map_counts = {.name = "map_counts",
                                          .description = "points per solver status",
                                          .fields = map_count_fields,
                                          .n = CB_F_COUNT(map_count_fields)};

static const cb_field map_summary_fields[] = {
    {.name = "temp_c", .unit = "°C", .type = CB_FIELD_REAL, .offset = offsetof(map_summary, temp),
     .shift = -CB_ZERO_CELSIUS_K, .description = "oil temperature"},
    CB_F_REAL(map_summary, p3, "p3_bar", "bar", CB_BAR, NULL, 0, "low-pressure port P3 and case"),
    {.name = "grid", .unit = "", .type = CB_FIELD_OBJECT, .sub = &map_grid,
     .offset = offsetof(map_summary, grid), .description = "the grid solved"},
    {.name = "counts", .unit = "", .type = CB_FIELD_OBJECT, .sub = &map_counts,
     .offset = offsetof(map_summary, counts), .description = "points per solver status"},
};

const cb_field_table cb_map_summary_fields = {
    .name = "map_summary",
    .description = "summary of a map (map --json; with design, best, files and plots)",
    .fields = map_summary_fields,
    .n = CB_F_COUNT(map_summary_fields),
    .record_size = sizeof(map_summary),
};

static const cb_field map_best_fields[] = {
    MREAL(efficiency, "efficiency", "", 1.0, "%.6f", "its transformation efficiency"),
    MREAL(p1, "p1_bar", "bar", CB_BAR, "%.4f", "its inlet pressure"),
    MREAL(q1, "q1_lpm", "L/min", CB_LPM, "%.4f", "its inlet flow"),
    MREAL(p2, "p2_bar", "bar", CB_BAR, "%.4f", "its outlet pressure"),
    MREAL(q2, "q2_lpm", "L/min", CB_LPM, "%.5f", "its outlet flow"),
    {.name = "status", .unit = "", .type = CB_FIELD_TEXT, .text = status_text,
     .description = "its status (ok: the best point is a valid one)"},
};

const cb_field_table cb_map_best_fields = {
    .name = "map_best",
    .description = "the best point of a map: the most efficient valid one (map --json \"best\", "
                   "null when no point is valid)",
    .fields = map_best_fields,
    .n = CB_F_COUNT(map_best_fields),
    .record_size = sizeof(cb_point),
    .has_status = 1,
    .status_offset = offsetof(cb_point, status),
    .status_name = point_status_name,
};

cb_status cb_map_summary_add(cb_json *j, const cb_map *map, const cb_model *m, cb_error *err)
{
    if (!j || !map || !map->points || map->n_p1 < 1 || map->n_q1 < 1 || !m)
        return cb_error_set(err, CB_ERR_INPUT, "map summary: no document, map or model");
    map_summary s;
    memset(&s, 0, sizeof s);
    s.temp = map->points[0].temp; /* every point has the map's p3 and temperature */
    s.p3 = map->points[0].p3;
    s.grid.p1 = (map_axis){map->p1[0], map->p1[map->n_p1 - 1], map->n_p1};
    s.grid.q1 = (map_axis){map->q1[0], map->q1[map->n_q1 - 1], map->n_q1};
    s.grid.points = map->n_p1 * map->n_q1;
    for (int k = 0; k < CB_POINT_STATUS_COUNT; k++)
        s.counts[k] = (int)map->status_count[k];
    cb_status st = cb_json_add_text(j, "design", cb_model_design(m)->name);
    if (st == CB_OK)
        st = cb_json_add_record(j, NULL, &cb_map_summary_fields, &s, err);
    if (st == CB_OK)
        st = map->best >= 0 ? cb_json_add_record(j, "best", &cb_map_best_fields,
                                                 &map->points[map->best], err)
                            : cb_json_add_text(j, "best", NULL);
    return st == CB_OK ? CB_OK : cb_error_set(err, st, "map summary: out of memory");
}

/* ---- map.dat ----------------------------------------------------------------- */

/* The picture colour of each region (fig. 16). */
static const char *const region_color[CB_REGION_COUNT] = {"#f3f8f1", "#a6a6a6", "#d62728",
                                                          "#f0a030", "#303030"};

/* Whether the machine runs at p (its outputs are a state of the machine,
 * not the standstill values of an inoperable or unsolved point). */
static int runs(const cb_point *p)
{
    const cb_region r = cb_point_region(p);
    return r != CB_REGION_INOPERABLE && r != CB_REGION_NOT_CONVERGED;
}

typedef double (*point_value)(const cb_point *p);

/* Value of fn at (i, j), or where the machine does not run there, at the
 * nearest point along the Q1 row (then the p1 column) where it does: only
 * ever used to colour under the inoperable overlay of the pictures. */
static double fill_value(const cb_map *map, int i, int j, point_value fn)
{
    if (runs(cb_map_at(map, i, j)))
        return fn(cb_map_at(map, i, j));
    for (int d = 1; d < map->n_p1 || d < map->n_q1; d++) {
        if (i + d < map->n_p1 && runs(cb_map_at(map, i + d, j)))
            return fn(cb_map_at(map, i + d, j));
        if (i - d >= 0 && runs(cb_map_at(map, i - d, j)))
            return fn(cb_map_at(map, i - d, j));
        if (j - d >= 0 && runs(cb_map_at(map, i, j - d)))
            return fn(cb_map_at(map, i, j - d));
        if (j + d < map->n_q1 && runs(cb_map_at(map, i, j + d)))
            return fn(cb_map_at(map, i, j + d));
    }
    return 0.0;
}

static double v_eff(const cb_point *p) { return p->efficiency; }
static double v_ratio(const cb_point *p) { return p->pressure_ratio; }
static double v_q2(const cb_point *p) { return p->q2 / CB_LPM; }
static double v_minp3(const cb_point *p) { return p->min_p3 / CB_BAR; }

static void put_num(FILE *f, const char *fmt, double v)
{
    char buf[64];
    cb_format_number(buf, sizeof buf, fmt, v);
    fputs(buf, f);
}

/* The map's temperature (degC) and p3 (bar), from its first point. */
static double map_temp_c(const cb_map *map) { return map->points[0].temp - CB_ZERO_CELSIUS_K; }
static double map_p3_bar(const cb_map *map) { return map->points[0].p3 / CB_BAR; }

/* map.dat: gnuplot's grid format, one block per Q1 (blank line between).
 * Columns 4-8 are '-' (gnuplot: missing) where the machine does not run
 * (inoperable, not converged), so that no iso-line is drawn through the jump
 * to the zero of that region; columns 9-11 repeat 4-6 with those holes
 * filled from the nearest running point, only to colour the background under
 * the pictures' inoperable overlay. map.csv has the solver's own values
 * (efficiency 0 where inoperable, paper fig. 13). */
static void write_dat(FILE *f, const cb_map *map, const cb_model *m)
{
    fprintf(f, "# camboost map, design %s, %g degC, p3 = %g bar\n"
               "# 1 p1_bar 2 q1_lpm 3 region 4 efficiency 5 pressure_ratio 6 q2_lpm "
               "7 min_p3_bar 8 p2_bar 9 efficiency_fill 10 pressure_ratio_fill 11 q2_lpm_fill\n"
               "# region: 0 valid, 1 counter-productive, 2 inoperable, 3 cavitating, "
               "4 not converged; '-' = no value (the machine does not run there);\n"
               "# *_fill: the nearest running point's value there (picture background only)\n",
            cb_model_design(m)->name, map_temp_c(map), map_p3_bar(map));
    for (int j = 0; j < map->n_q1; j++) {
        if (j > 0)
            fputc('\n', f);
        for (int i = 0; i < map->n_p1; i++) {
            const cb_point *p = cb_map_at(map, i, j);
            put_num(f, "%.4f", map->p1[i] / CB_BAR);
            fputc(' ', f);
            put_num(f, "%.4f", map->q1[j] / CB_LPM);
            fprintf(f, " %d ", (int)cb_point_region(p));
            if (runs(p)) {
                put_num(f, "%.6f", p->efficiency);
                fputc(' ', f);
                put_num(f, "%.6f", p->pressure_ratio);
                fputc(' ', f);
                put_num(f, "%.5f", p->q2 / CB_LPM);
                fputc(' ', f);
                put_num(f, "%.4f", p->min_p3 / CB_BAR);
                fputc(' ', f);
                put_num(f, "%.4f", p->p2 / CB_BAR);
            } else {
                fputs("- - - - -", f);
            }
            fputc(' ', f);
            put_num(f, "%.6f", fill_value(map, i, j, v_eff));
            fputc(' ', f);
            put_num(f, "%.6f", fill_value(map, i, j, v_ratio));
            fputc(' ', f);
            put_num(f, "%.5f", fill_value(map, i, j, v_q2));
            fputc('\n', f);
        }
    }
}

/* ---- map.combi.txt ------------------------------------------------------------ */

/* The tables of map.combi.txt: name, value of a point (SI), what it is. */
typedef struct combi_table {
    const char *name;
    double (*fn)(const cb_point *p);
    const char *what;
} combi_table;

static double c_eff(const cb_point *p) { return p->efficiency; }
static double c_ratio(const cb_point *p) { return p->pressure_ratio; }
static double c_p2(const cb_point *p) { return p->p2; }
static double c_q2(const cb_point *p) { return p->q2; }

static const combi_table combi_tables[] = {
    {"efficiency", c_eff, "transformation efficiency p2 Q2 / (p1 Q1) [1] (0 where inoperable)"},
    {"pressure_ratio", c_ratio, "pressure increase ratio p2 / p1 [1]"},
    {"p2", c_p2, "outlet pressure p2 [Pa], gauge (p3 where inoperable)"},
    {"q2", c_q2, "outlet flow Q2 [m3/s] (0 where inoperable)"},
};

/* map.combi.txt: Modelica's CombiTable2D text format ("#1", then per table
 * `double NAME(n_p1 + 1, n_q1 + 1)`: the first row is the Q1 grid after a
 * 0, the first column the p1 grid), in SI units, for system models that
 * look the booster up by (u1 = p1, u2 = Q1). */
static void write_combi(FILE *f, const cb_map *map, const cb_model *m)
{
    fprintf(f, "#1\n# camboost map, design %s, %.10g degC, p3 = %.10g Pa (gauge)\n"
               "# Modelica.Blocks.Tables.CombiTable2Ds(tableOnFile = true, fileName = ..., "
               "tableName = ...)\n"
               "# u1 = inlet pressure p1 [Pa] (gauge, first column), u2 = inlet flow Q1 "
               "[m3/s] (first row)\n",
            cb_model_design(m)->name, map_temp_c(map), map->points[0].p3);
    for (size_t t = 0; t < sizeof combi_tables / sizeof combi_tables[0]; t++) {
        const combi_table *ct = &combi_tables[t];
        fprintf(f, "\n# %s\ndouble %s(%d,%d)\n0", ct->what, ct->name, map->n_p1 + 1, map->n_q1 + 1);
        for (int j = 0; j < map->n_q1; j++)
            fprintf(f, " %.10g", map->q1[j]);
        fputc('\n', f);
        for (int i = 0; i < map->n_p1; i++) {
            fprintf(f, "%.10g", map->p1[i]);
            for (int j = 0; j < map->n_q1; j++) {
                const double v = ct->fn(cb_map_at(map, i, j));
                fprintf(f, " %.10g", v == 0.0 ? 0.0 : v); /* no -0 */
            }
            fputc('\n', f);
        }
    }
}

/* ---- pictures ------------------------------------------------------------- */

/* A gnuplot single-quoted string for enhanced text: ' doubled, the
 * enhanced-mode specials escaped. */
static void gp_text(char *buf, size_t len, const char *s)
{
    size_t k = 0;
    for (; *s && k + 4 < len; s++) {
        if (*s == '\'') {
            buf[k++] = '\'';
            buf[k++] = '\'';
        } else if (strchr("_^@&~{}\\", *s)) {
            buf[k++] = '\\';
            buf[k++] = *s;
        } else {
            buf[k++] = *s;
        }
    }
    buf[k] = '\0';
}

/* Contour levels: round numbers strictly inside (lo, hi), about `want` of
 * them, the step 1, 2, 2.5 or 5 x 10^k. Returns the count (<= max). */
static int nice_levels(double lo, double hi, int want, double *lv, int max, double *step_out)
{
    if (!(hi > lo))
        return 0;
    const double raw = (hi - lo) / want;
    const double mag = pow(10.0, floor(log10(raw)));
    const double steps[] = {1.0, 2.0, 2.5, 5.0, 10.0};
    double step = 10.0 * mag;
    for (int k = 0; k < 5; k++)
        if (steps[k] * mag >= raw) {
            step = steps[k] * mag;
            break;
        }
    int n = 0;
    for (double v = ceil(lo / step) * step; v < hi - 1e-9 * step && n < max; v += step) {
        const double r = round(v / step) * step; /* no 0.30000000000000004 */
        if (r > lo + 1e-9 * step)
            lv[n++] = fabs(r) < 1e-12 * step ? 0.0 : r;
    }
    *step_out = step;
    return n;
}

/* Range of fn over the points where the machine runs. */
static int value_range(const cb_map *map, point_value fn, double *lo, double *hi)
{
    int any = 0;
    for (size_t k = 0; k < (size_t)map->n_p1 * (size_t)map->n_q1; k++) {
        const cb_point *p = &map->points[k];
        if (!runs(p))
            continue;
        const double v = fn(p);
        if (!any || v < *lo)
            *lo = v;
        if (!any || v > *hi)
            *hi = v;
        any = 1;
    }
    return any;
}

/* Common frame of every map picture. */
static void gp_frame(FILE *g, const cb_map *map, const char *title, const char *conds)
{
    const double x0 = map->p1[0] / CB_BAR, x1 = map->p1[map->n_p1 - 1] / CB_BAR;
    const double y0 = map->q1[0] / CB_LPM, y1 = map->q1[map->n_q1 - 1] / CB_LPM;
    fprintf(g, "set datafile missing '-'\n"
               "set title '%s — %s' font ',13'\n"
               "set xlabel 'inlet pressure p_1 [bar]'\n"
               "set ylabel 'inlet flow Q_1 [L/min]'\n"
               "set xrange [%.10g:%.10g]\nset yrange [%.10g:%.10g]\n"
               "set tics out nomirror\nset mxtics 2\nset mytics 2\n"
               "set grid front lc rgb '#808080' lw 0.5 dt 3\n"
               "set style textbox opaque fc rgb 'white' noborder margins 1.5,0.5\n",
            title, conds, x0, x1 > x0 ? x1 : x0 + 1, y0, y1 > y0 ? y1 : y0 + 1);
}

/* Label spacing along an iso-line: one label every `every` points of a
 * segment (a segment has of the order of one point per grid line it
 * crosses), the first at `first` + a level-dependent stagger of up to
 * 2 (every / 3) points. */
static void label_spacing(const cb_map *map, int *every, int *first)
{
    *every = (map->n_p1 + map->n_q1) / 2;
    if (*every < 8)
        *every = 8;
    *first = *every / 8 > 1 ? *every / 8 : 1;
}

/* The size of a label's box in pixels (font ',9' with the textbox margins
 * of gp_frame, measured on the PNG and the SVG, with some room): half width
 * LABEL_PX_CHAR per character + LABEL_PX_PAD, half height LABEL_PX_HALF_H.
 * The plot area of a 1000 x 750 map picture is at least PLOT_PX_W x
 * PLOT_PX_H pixels (about 700 x 500 beside the colour box and above the
 * key, 900 x 615 for the regions), which turns pixels into axis units. */
#define LABEL_PX_CHAR 3.2
#define LABEL_PX_PAD 6.0
#define LABEL_PX_HALF_H 8.0
#define PLOT_PX_W 680.0
#define PLOT_PX_H 480.0

/* printf to g with every '@' of the result replaced by prefix (the gnuplot
 * names of one contour table: "@_t" is "iso_t"). */
static void gp_emit(FILE *g, const char *prefix, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));

static void gp_emit(FILE *g, const char *prefix, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    char *buf = NULL;
    size_t len = 0;
    FILE *m = open_memstream(&buf, &len);
    if (m) {
        vfprintf(m, fmt, ap);
        fclose(m);
    }
    va_end(ap);
    for (const char *c = buf; c && *c; c++)
        if (*c == '@')
            fputs(prefix, g);
        else
            fputc(*c, g);
    free(buf);
}

/* Contour table of column `col` at the given levels into datablock name,
 * "x y z flag", each segment its own data set (two blank lines, so that
 * splot draws it as a line, not as the rows of a mesh). With a label format
 * (label_fmt, not NULL), flag 1 marks where the labels go (gp_labels):
 *   - every `every` points along a segment (label_spacing), staggered by
 *     level so that the labels of neighbouring lines do not sit side by
 *     side, where the label's whole box is inside the axes and overlaps no
 *     label placed before it;
 *   - on a segment that got none that way (one along the border), and
 *     first of all on the segments too short to be sure of a periodic
 *     place (so that those take their place before the long ones), the
 *     point nearest its middle whose label fits inside without
 *     overlap; else the one nearest its middle whose label, moved inside,
 *     overlaps none; else, unless a label of its level sits close by (the
 *     pieces of one iso-line cut by the inoperable corner), the one nearest
 *     its middle that fits inside, else its middle: every iso-line carries
 *     its value.
 * gp_labels keeps every box inside the axes: a label of the last kind is
 * moved in by less than its half size, so it still touches its line. */
static void gp_contour_table(FILE *g, const cb_map *map, const char *name, int col,
                             const double *lv, int nlv, double step, const char *label_fmt)
{
    const char *n = name + 1; /* "$iso": the names iso_t, iso_lab, ... */
    fprintf(g, "set contour base\nunset surface\nset cntrparam linear\n"
               "set cntrparam levels discrete ");
    for (int k = 0; k < nlv; k++)
        fprintf(g, "%s%.10g", k ? "," : "", lv[k]);
    gp_emit(g, n,
            "\nset table $@_t\nsplot 'map.dat' using 1:2:%d with lines notitle\nunset table\n"
            "unset contour\nset surface\n"
            "@_n = |$@_t|\narray @_lab[@_n + 1]\ndo for [i = 1:@_n + 1] { @_lab[i] = 0 }\n",
            col);
    if (label_fmt && nlv > 0) {
        int every, first;
        label_spacing(map, &every, &first);
        /* a segment of fewer points may miss every periodic place */
        const int longseg = first + 2 * (every / 3) + 1;
        const double x0 = map->p1[0] / CB_BAR, x1 = map->p1[map->n_p1 - 1] / CB_BAR;
        const double y0 = map->q1[0] / CB_LPM, y1 = map->q1[map->n_q1 - 1] / CB_LPM;
        const double xs = (x1 - x0) / PLOT_PX_W, ys = (y1 - y0) / PLOT_PX_H;
        gp_emit(g, n,
                "# labels: the half width (axis units) of the label of level z, inside the axes\n"
                "@_hw(z) = (%g * strlen(sprintf('%s', z)) + %g) * %.10g\n"
                "@_hh = %g * %.10g\n"
                "@_in(x, y, z) = x >= %.10g + @_hw(z) && x <= %.10g - @_hw(z) && "
                "y >= %.10g + @_hh && y <= %.10g - @_hh\n"
                "@_cx(x, z) = x < %.10g + @_hw(z) ? %.10g + @_hw(z) : "
                "(x > %.10g - @_hw(z) ? %.10g - @_hw(z) : x)\n"
                "@_cy(y) = y < %.10g + @_hh ? %.10g + @_hh : (y > %.10g - @_hh ? %.10g - @_hh : y)\n",
                LABEL_PX_CHAR, label_fmt, LABEL_PX_PAD, xs, LABEL_PX_HALF_H, ys, x0, x1, y0, y1,
                x0, x0, x1, x1, y0, y0, y1, y1);
        gp_emit(g, n,
                "# the labels placed (centres, half widths); table line jj's x y z; free: no overlap\n"
                "array @_px[@_n + 1]\narray @_py[@_n + 1]\narray @_pw[@_n + 1]\narray @_pz[@_n + 1]\n"
                "@_np = 0\n"
                "@_XYZ = \"x = real(word($@_t[jj], 1)); y = real(word($@_t[jj], 2)); "
                "z = real(word($@_t[jj], 3))\"\n"
                "@_FREE = \"@_fr = 1; do for [q = 1:@_np] { if (abs(@_cx(x, z) - @_px[q]) < @_hw(z) + "
                "@_pw[q] && abs(@_cy(y) - @_py[q]) < 2 * @_hh) { @_fr = 0 } }\"\n"
                "@_PLACE = \"@_lab[jj] = 1; @_np = @_np + 1; @_px[@_np] = @_cx(x, z); "
                "@_py[@_np] = @_cy(y); @_pw[@_np] = @_hw(z); @_pz[@_np] = z\"\n"
                "# the label of a segment (lines @_s.. of @_k points) that has none yet\n"
                "@_FALLBACK = \"@_mid = @_s + int((@_k - 1) / 2); @_best = -1; @_bd = 1e9; @_fb = -1; "
                "@_fd = 1e9; @_any = -1; @_ad = 1e9; "
                "do for [j = @_s:@_s + @_k - 1] { jj = j; eval @_XYZ; eval @_FREE; @_d = abs(j - @_mid); "
                "if (@_in(x, y, z) && @_d < @_ad) { @_any = j; @_ad = @_d }; "
                "if (@_fr && @_d < @_fd) { @_fb = j; @_fd = @_d }; "
                "if (@_in(x, y, z) && @_fr && @_d < @_bd) { @_best = j; @_bd = @_d } }; "
                "@_near = 0; if (@_best < 0 && @_fb < 0) { jj = @_s; eval @_XYZ; "
                "do for [q = 1:@_np] { if (abs(@_pz[q] - z) <= 1e-9 * abs(z) + 1e-12 && "
                "abs(@_cx(x, z) - @_px[q]) < 8 * @_pw[q] && abs(@_cy(y) - @_py[q]) < 16 * @_hh) "
                "{ @_near = 1 } } }; "
                "if (@_best < 0) { @_best = @_fb >= 0 ? @_fb : (@_any >= 0 ? @_any : @_mid) }; "
                "if (@_near == 0) { jj = @_best; eval @_XYZ; eval @_PLACE }\"\n"
                "# pass 1: the segments too short for a periodic label get theirs first\n"
                "array @_len[@_n + 1]\n"
                "@_k = 0\n@_s = 0\n"
                "do for [i = 1:@_n + 1] {\n"
                "  line = ''\n"
                "  if (i <= @_n) { line = $@_t[i] }\n"
                "  if (words(line) > 0 && line[1:1] ne '#') {\n"
                "    if (@_k == 0) { @_s = i }\n"
                "    @_k = @_k + 1\n"
                "  } else { if (words(line) == 0 && @_k > 0) {\n"
                "    @_len[@_s] = @_k\n"
                "    if (@_k < %d) { eval @_FALLBACK }\n"
                "    @_k = 0\n"
                "  } }\n"
                "}\n"
                "# pass 2: periodic labels along the longer ones, the fallback where none fits\n"
                "@_k = 0\n@_s = 0\n@_has = 0\n"
                "do for [i = 1:@_n + 1] {\n"
                "  line = ''\n"
                "  if (i <= @_n) { line = $@_t[i] }\n"
                "  if (words(line) > 0 && line[1:1] ne '#') {\n"
                "    if (@_k == 0) { @_s = i }\n"
                "    if (@_len[@_s] >= %d) {\n"
                "      jj = i\n      eval @_XYZ\n"
                "      if (@_k %% %d == %d + %d * (int(floor((z - (%.10g)) / %.10g + 0.5)) %% 3) && "
                "@_in(x, y, z)) {\n"
                "        eval @_FREE\n"
                "        if (@_fr) { eval @_PLACE; @_has = 1 }\n"
                "      }\n"
                "    }\n"
                "    @_k = @_k + 1\n"
                "  } else { if (words(line) == 0 && @_k > 0) {\n"
                "    if (@_has == 0 && @_len[@_s] >= %d) { eval @_FALLBACK }\n"
                "    @_k = 0; @_has = 0\n"
                "  } }\n"
                "}\n",
                longseg, longseg, every, first, every / 3, lv[0], step > 0.0 ? step : 1.0,
                longseg);
    }
    gp_emit(g, n,
            "set print $@\n"
            "do for [i = 1:@_n] {\n"
            "  line = $@_t[i]\n"
            "  if (words(line) == 0) { print ''; print '' } else {\n"
            "    if (line[1:1] eq '#') { print line } else { print sprintf('%%s %%d', line, @_lab[i]) } }\n"
            "}\n"
            "set print\n");
}

/* The labels of gp_contour_table's datablock `name` (flag $4), each box
 * inside the axes. */
static void gp_labels(FILE *g, const char *name, const char *fmt, const char *color, int three_d)
{
    gp_emit(g, name + 1,
            "$@ using ($4 > 0 ? @_cx($1, $3) : NaN):(@_cy($2)):%s(sprintf('%s', $3)) "
            "with labels boxed font ',9' tc rgb '%s' notitle",
            three_d ? "3:" : "", fmt, color);
}

/* gnuplot functions rgb(c), R(c), G(c), B(c): the colour of region c. */
static void gp_region_colors(FILE *g)
{
    fprintf(g, "rgb(c) = ");
    for (int r = 0; r < CB_REGION_COUNT; r++) {
        const unsigned v = (unsigned)strtoul(region_color[r] + 1, NULL, 16);
        if (r < CB_REGION_COUNT - 1)
            fprintf(g, "c == %d ? %u : ", r, v);
        else
            fprintf(g, "%u\n", v);
    }
    fprintf(g, "R(c) = (rgb(c) >> 16) & 255\nG(c) = (rgb(c) >> 8) & 255\nB(c) = rgb(c) & 255\n");
}

/* One filled contour map (figs. 13–15). */
typedef struct filled_spec {
    const char *name;      /* picture name */
    int col, fill_col;     /* columns of map.dat: iso-lines, colour */
    point_value fn;        /* the same value from a point */
    const char *title, *cblabel, *label_fmt;
    int want;              /* about this many iso-lines */
    double force_lo;       /* colour scale starts at or below this */
    int extra_top;         /* one more iso-line half a step above the top one */
    double mark;           /* a highlighted iso-line (NAN: none) */
    const char *mark_title, *overlay_title;
} filled_spec;

static void plot_filled(FILE *g, const filled_spec *sp, const cb_map *map, const char *conds,
                        const cb_plot_range *range)
{
    const size_t *count = map->count;
    double lo = 0.0, hi = 1.0, step = 0.1, lv[66];
    const int fixed = range && isfinite(range->min) && isfinite(range->max) && range->max > range->min;
    if (fixed) { /* the caller's scale: the same colours for every design */
        lo = range->min;
        hi = range->max;
    } else {
        if (!value_range(map, sp->fn, &lo, &hi))
            lo = 0.0, hi = 1.0;
        if (sp->force_lo < lo)
            lo = sp->force_lo;
    }
    if (!(hi > lo))
        hi = lo + 1.0;
    int nl = nice_levels(lo, hi, sp->want, lv, 64, &step);
    if (sp->extra_top && nl > 0 && lv[nl - 1] + 0.5 * step < hi) {
        lv[nl] = lv[nl - 1] + 0.5 * step;
        nl++;
    }
    /* colour range on the level grid, so colour bands and lines agree */
    const double cb0 = fixed ? lo : floor(lo / step + 1e-9) * step;
    const double cb1 = fixed ? hi : ceil(hi / step - 1e-9) * step;
    const int mark = isfinite(sp->mark) && sp->mark > lo && sp->mark < hi;
    if (mark) /* the marked line replaces the plain one at its level */
        for (int k = 0; k < nl; k++)
            if (fabs(lv[k] - sp->mark) < 1e-9 * step) {
                memmove(lv + k, lv + k + 1, (size_t)(nl - k - 1) * sizeof lv[0]);
                nl--;
                break;
            }
    const int overlay = count[CB_REGION_INOPERABLE] + count[CB_REGION_NOT_CONVERGED] > 0;
    gp_frame(g, map, sp->title, conds);
    gp_region_colors(g);
    fprintf(g, "set cblabel '%s'\n", sp->cblabel);
    if (nl > 0)
        gp_contour_table(g, map, "$iso", sp->col, lv, nl, step, sp->label_fmt);
    if (mark)
        gp_contour_table(g, map, "$mark", sp->col, &sp->mark, 1, step, NULL);
    fprintf(g,
            "set view map\n"
            "# the same smooth colour in the PNG and the SVG: 3 x 3 polygons per grid cell\n"
            "set pm3d interpolate 3,3\n"
            "set pm3d explicit at b corners2color mean\n"
            "set palette defined (0 '#30123b', 0.1 '#4145ab', 0.2 '#4675ed', 0.3 '#39a2fc', "
            "0.4 '#1bcfd4', 0.5 '#24eca6', 0.6 '#61fc6c', 0.7 '#a4fc3b', 0.8 '#d1e834', "
            "0.9 '#f3c63a', 1 '#fe9b2d')\n"
            "set cbrange [%.10g:%.10g]\nset cbtics %.10g\n"
            "set colorbox vertical\n",
            cb0, cb1 > cb0 ? cb1 : cb0 + step, step);
    if (mark || overlay)
        fprintf(g, "set bmargin 5.5\nset key at screen 0.45, screen 0.05 center center horizontal maxrows 1 box width 1 samplen 3\n");
    else
        fprintf(g, "set key off\n");
    fprintf(g, "splot 'map.dat' using 1:2:%d with pm3d notitle", sp->fill_col);
    if (overlay) /* pixels: one rectangle per cell, not a bitmap an SVG viewer blurs */
        fprintf(g, ", \\\n      'map.dat' using 1:2:(0):(R($3)):(G($3)):(B($3)):"
                   "($3 == %d || $3 == %d ? 255 : 0) with rgbalpha pixels notitle",
                CB_REGION_INOPERABLE, CB_REGION_NOT_CONVERGED);
    if (nl > 0) {
        fprintf(g, ", \\\n      $iso using 1:2:3 with lines lc rgb 'black' lw 1.2 notitle, \\\n      ");
        gp_labels(g, "$iso", sp->label_fmt, "black", 1);
    }
    if (mark)
        fprintf(g, ", \\\n      $mark using 1:2:3 with lines lc rgb 'black' lw 3 dt (8,4) title '%s'",
                sp->mark_title);
    if (count[CB_REGION_INOPERABLE] > 0)
        fprintf(g, ", \\\n      keyentry with boxes fs solid 1.0 lc rgb '%s' title '%s'",
                region_color[CB_REGION_INOPERABLE], sp->overlay_title);
    if (count[CB_REGION_NOT_CONVERGED] > 0)
        fprintf(g, ", \\\n      keyentry with boxes fs solid 1.0 lc rgb '%s' title '%s'",
                region_color[CB_REGION_NOT_CONVERGED], cb_region_name(CB_REGION_NOT_CONVERGED));
    fputc('\n', g);
}

/* Operating regions with the minimum-p3 contours (fig. 16). */
static void plot_regions(FILE *g, const cb_map *map, const char *conds)
{
    const size_t *count = map->count;
    double lo = 0.0, hi = 0.0, step = 1.0, lv[64];
    int nl = 0;
    if (value_range(map, v_minp3, &lo, &hi))
        nl = nice_levels(lo, hi, 10, lv, 64, &step);
    gp_frame(g, map, "Operating regions, minimum p_3 against cavitation", conds);
    if (nl > 0) {
        gp_contour_table(g, map, "$p3", 7, lv, nl, step, "%g bar");
    }
    gp_region_colors(g);
    fprintf(g, "set key inside right bottom opaque box width 1 spacing 1.2\n"
               "plot 'map.dat' using 1:2:(R($3)):(G($3)):(B($3)) with rgbimage pixels notitle");
    if (nl > 0) {
        fprintf(g, ", \\\n     $p3 using 1:2 with lines lc rgb '#1f3a93' lw 1.5 notitle, \\\n     ");
        gp_labels(g, "$p3", "%g bar", "#1f3a93", 0);
    }
    for (int r = 0; r < CB_REGION_COUNT; r++)
        if (count[r] > 0 || r <= CB_REGION_INOPERABLE)
            fprintf(g, ", \\\n     keyentry with boxes fs solid 1.0 border lc rgb '#606060' "
                       "fc rgb '%s' title '%s (%zu point%s)'",
                    region_color[r], cb_region_name((cb_region)r), count[r],
                    count[r] == 1 ? "" : "s");
    fprintf(g, ", \\\n     keyentry with lines lc rgb '#1f3a93' lw 1.5 title "
               "'minimum p_3 against cavitation%s'\n",
            nl > 0 ? "" : " (none)");
}

#define NPICTURES 4

/* Picture k (0..3) into a script body; returns 0 or -1 (out of memory). */
static int picture_body(int k, const cb_map *map, const char *conds, const cb_write_options *o,
                        char **body)
{
    const cb_plot_range *range[3] = {&o->map_efficiency, &o->map_pressure_ratio, &o->map_q2};
    static const filled_spec spec[3] = {
        {"map_efficiency", 4, 9, v_eff, "Transformation efficiency η = p_2·Q_2/(p_1·Q_1)",
         "efficiency η", "%.2g", 8, 0.0, 1, NAN, NULL, "inoperable (η = 0)"},
        {"map_pressure_ratio", 5, 10, v_ratio, "Pressure increase ratio p_2/p_1", "p_2/p_1",
         "%.3g", 10, 1e300, 0, 1.0, "p_2 = p_1", "inoperable"},
        {"map_q2", 6, 11, v_q2, "Outlet flow Q_2 [L/min]", "Q_2 [L/min]", "%.3g", 10, 0.0, 0,
         NAN, NULL, "inoperable (Q_2 = 0)"}};
    size_t len = 0;
    FILE *g = open_memstream(body, &len);
    if (!g)
        return -1;
    if (k < 3)
        plot_filled(g, &spec[k], map, conds, range[k]);
    else
        plot_regions(g, map, conds);
    if (fclose(g) != 0) {
        free(*body);
        *body = NULL;
        return -1;
    }
    return 0;
}

static const char *const picture[NPICTURES] = {"map_efficiency", "map_pressure_ratio", "map_q2",
                                               "map_regions"};

/* ---- the files ---------------------------------------------------------------- */

/* The first non-finite value of the map's rows, by the map table. */
static cb_status check_finite(const cb_map *map, cb_error *err)
{
    const size_t total = (size_t)map->n_p1 * (size_t)map->n_q1;
    for (size_t k = 0; k < total; k++)
        for (size_t i = 0; i < cb_map_fields.n; i++) {
            const cb_field *f = &cb_map_fields.fields[i];
            if (f->type == CB_FIELD_REAL && !cb_field_has_value(&cb_map_fields, f, &map->points[k]))
                return cb_error_set(err, CB_ERR_NUMERIC,
                                    "map: non-finite %s at p1 = %g bar, Q1 = %g L/min", f->name,
                                    map->points[k].p1 / CB_BAR, map->points[k].q1 / CB_LPM);
        }
    for (int i = 0; i < map->n_p1; i++)
        if (!isfinite(map->p1[i]))
            return cb_error_set(err, CB_ERR_NUMERIC, "map: non-finite p1 grid value %d", i);
    for (int j = 0; j < map->n_q1; j++)
        if (!isfinite(map->q1[j]))
            return cb_error_set(err, CB_ERR_NUMERIC, "map: non-finite Q1 grid value %d", j);
    return CB_OK;
}

static cb_status write_pictures(const cb_map *map, const cb_model *m, const char *dir,
                                const cb_write_options *o, cb_write_report *rep, cb_error *err)
{
    char name[CB_NAME_MAX * 2 + 8], conds[256], why[512];
    gp_text(name, sizeof name, cb_model_design(m)->name);
    snprintf(conds, sizeof conds, "design %s, %g °C, p_3 = %g bar", name, map_temp_c(map),
             map_p3_bar(map));
    rep->images = 1;
    for (int k = 0; k < NPICTURES; k++) {
        char *body = NULL;
        if (picture_body(k, map, conds, o, &body) != 0)
            return cb_error_set(err, CB_ERR_NOMEM, "map: out of memory for %s.gp", picture[k]);
        why[0] = '\0';
        const int rc = plot_render(dir, picture[k], 1000, 750, body, why, sizeof why);
        free(body);
        if (rc == 1) /* the script could not be written */
            return cb_error_set(err, CB_ERR_FILE, "map: %s", why);
        plot_report(rep, picture[k], rc, why);
    }
    cb_status st = cb_map_losses_plot(map, dir, conds, rep, err);
    if (st != CB_OK)
        return st;
    if (rep->warning[0]) /* the losses picture was not rendered */
        rep->images = 0;
    return CB_OK;
}

/* map.h5: the "map" table as the group /map, n_q1 x n_p1 (records p1 fastest). */
static cb_status write_hdf5(const cb_map *map, const cb_model *m, const char *dir,
                            cb_write_report *rep, cb_error *err)
{
    char path[1100];
    cb_hdf5 *h = NULL;
    const size_t dims[2] = {(size_t)map->n_q1, (size_t)map->n_p1};
    cb_status st = cb_path_join(path, sizeof path, dir, "map.h5", err);
    if (st == CB_OK)
        st = cb_hdf5_create(path, &h, err);
    if (st != CB_OK)
        return st;
    st = cb_hdf5_write_table(h, "map", &cb_map_fields, map->points, dims[0] * dims[1], dims, 2,
                             err);
    if (st == CB_OK)
        st = cb_hdf5_set_text(h, "map", "design", cb_model_design(m)->name, err);
    if (st == CB_OK)
        st = cb_hdf5_set_real(h, "map", "temp_c", map_temp_c(map), err);
    if (st == CB_OK)
        st = cb_hdf5_set_real(h, "map", "p3_bar", map_p3_bar(map), err);
    if (st != CB_OK) {
        cb_hdf5_abort(h);
        return st;
    }
    if ((st = cb_hdf5_commit(h, err)) == CB_OK)
        cb_write_report_add(rep, "map.h5");
    return st;
}

cb_status cb_map_write(const cb_map *map, const cb_model *m, const char *dir,
                       const cb_write_options *o, cb_write_report *rep, cb_error *err)
{
    cb_write_frame w;
    cb_write_begin(&w, &o, &rep);
    if (!map || !map->points || !map->p1 || !map->q1 || map->n_p1 < 1 || map->n_q1 < 1)
        return cb_error_set(err, CB_ERR_INPUT, "map write: no map (run cb_map_run first)");
    if (!m || !dir || !dir[0])
        return cb_error_set(err, CB_ERR_INPUT, "map write: no model or output directory");
    const cb_plot_range *ranges[3] = {&o->map_efficiency, &o->map_pressure_ratio, &o->map_q2};
    static const char *const range_name[3] = {"write.map_efficiency", "write.map_pressure_ratio",
                                              "write.map_q2"};
    for (int k = 0; k < 3; k++)
        if (!isfinite(ranges[k]->min) || !isfinite(ranges[k]->max) ||
            (ranges[k]->max <= ranges[k]->min && (ranges[k]->min != 0.0 || ranges[k]->max != 0.0)))
            return cb_error_set_param(err, CB_ERR_RANGE, range_name[k],
                                      "%s: colour range %g:%g is not min < max", range_name[k],
                                      ranges[k]->min, ranges[k]->max);
    if (o->hdf5 && !cb_hdf5_available())
        return cb_error_set_param(err, CB_ERR_INPUT, "write.hdf5",
                                  "map: HDF5 output: this camboost was built without HDF5 "
                                  "(libhdf5-dev)");
    cb_status st = check_finite(map, err); /* before anything is written */
    if (st != CB_OK || (st = cb_mkdir(dir, err)) != CB_OK)
        return st;
    const size_t total = (size_t)map->n_p1 * (size_t)map->n_q1;
    if ((st = cb_table_file_write(dir, "map.csv", &cb_map_fields, map->points, total, rep,
                                  err)) != CB_OK)
        return st;
    char path[1100];
    cb_file f;
    if ((st = cb_path_join(path, sizeof path, dir, "map.combi.txt", err)) != CB_OK ||
        (st = cb_file_open(&f, path, err)) != CB_OK)
        return st;
    write_combi(f.f, map, m);
    if ((st = cb_file_commit(&f, err)) != CB_OK)
        return st;
    cb_write_report_add(rep, "map.combi.txt");
    if (o->hdf5 && (st = write_hdf5(map, m, dir, rep, err)) != CB_OK)
        return st;
    if (!o->plots)
        return CB_OK;
    if (map->n_p1 < 2 || map->n_q1 < 2) {
        snprintf(rep->warning, sizeof rep->warning,
                 "a map picture needs at least 2 points along p1 and Q1: data written, no pictures");
        return CB_OK;
    }
    if ((st = cb_path_join(path, sizeof path, dir, "map.dat", err)) != CB_OK ||
        (st = cb_file_open(&f, path, err)) != CB_OK)
        return st;
    write_dat(f.f, map, m);
    if ((st = cb_file_commit(&f, err)) != CB_OK)
        return st;
    cb_write_report_add(rep, "map.dat");
    return write_pictures(map, m, dir, o, rep, err);
}
