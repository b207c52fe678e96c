/* camboost: studies over many operating points (paper §4).
 *
 * The map (paper §4.1–4.2, figs. 13–16): every point of a rectangular grid
 * of inlet pressure p1 and inlet flow Q1 solved with the same model, p3 and
 * temperature, in parallel (OpenMP, one Q1 row per task). A row is solved
 * in order of rising p1, each point started from its left neighbours'
 * solutions (cb_map_guess_row), so a point's result is bitwise the one
 * cb_point_solve gives alone with that guess and does not depend on the
 * thread count or the schedule. The map
 * result holds the points, their operating regions (cb_point_region) counted
 * and the best point (cb_points_best); cb_map_write writes its data files
 * and pictures. */
#ifndef CAMBOOST_STUDY_H
#define CAMBOOST_STUDY_H

#include "camboost/export.h"

#include <stddef.h>

#include "camboost/output.h"
#include "camboost/point.h"
#include "camboost/status.h"

CB_BEGIN_DECLS

/* An inclusive, evenly spaced grid: n values from `from` to `to`, both
 * ends included exactly (value i = from + (to - from) * i / (n - 1), the
 * last one is `to` itself). n >= 1; with n == 1 the grid is the single
 * value `from` and `to` must equal it; with n > 1, to > from. SI units. */
typedef struct cb_grid {
    double from, to;
    int n;
} cb_grid;

/* Value i of the grid (0 <= i < g->n), as cb_map_run uses it. */
double cb_grid_value(const cb_grid *g, int i);

/* CB_OK, or CB_ERR_INPUT naming `what` ("p1", ...) if the grid is not one
 * of the above, or if n > CB_GRID_MAX. */
#define CB_GRID_MAX 100000
cb_status cb_grid_check(const cb_grid *g, const char *what, cb_error *err);

/* Parse an inclusive grid written FROM:TO:N (e.g. "50:400:41"): two real
 * ends and an integer count, the ends multiplied by `scale` (e.g. CB_BAR)
 * into SI. CB_ERR_INPUT, with a message quoting the text and saying what is
 * wrong, if it is not three ':'-separated numbers or the grid fails
 * cb_grid_check; *g is only written on success. */
cb_status cb_grid_parse(const char *text, double scale, cb_grid *g, cb_error *err);

/* ---- operating regions (paper §4.2, fig. 16) ---------------------------- */

typedef enum cb_region {
    CB_REGION_VALID = 0,         /* status ok: the machine boosts */
    CB_REGION_COUNTERPRODUCTIVE, /* it runs but loses pressure (booster: p2 < p1;
                                    reducer: delivers less flow than it takes) */
    CB_REGION_INOPERABLE,        /* the losses exceed what the feed can drive */
    CB_REGION_CAVITATING,        /* runs and boosts, but a filling chamber falls
                                    below the cavitation pressure at this p3 */
    CB_REGION_NOT_CONVERGED,     /* the solver found no state (or an unknown status) */
    CB_REGION_COUNT
} cb_region;

/* The region of a solved point, the one rule used by the map, the bench
 * comparison and the report. It is the point's status, except that a
 * cavitating point which is also counter-productive (booster: p2 < p1;
 * reducer: Q1 < Q2) is counter-productive: the regions are about what the
 * pressures and flows do, the cavitation is what the minimum-p3 contours
 * of the map show. */
cb_region cb_point_region(const cb_point *p);

/* "valid", "counter-productive", "inoperable", "cavitating", "not converged";
 * "unknown" for a value outside the enum. */
const char *cb_region_name(cb_region r);

/* Index of the best point of pts[0..n-1]: the highest efficiency among the
 * points of region CB_REGION_VALID (the first one on a tie); -1 if none is
 * valid. Point k is at (const char *)pts + k * stride; stride 0 means
 * sizeof(cb_point) (so a cb_point field of a larger record can be
 * scanned in place). */
long cb_points_best(const cb_point *pts, size_t n, size_t stride);

/* ---- the map study --------------------------------------------------------- */

/* Progress: called with the number of points finished since the last call.
 * Called from the worker threads, but never concurrently (the library
 * serialises the calls), so it need not be thread-safe itself; it must not
 * call back into the map. */
typedef void (*cb_progress_fn)(void *ctx, size_t done_increment);

typedef struct cb_map_settings {
    cb_conditions base;      /* p3, temperature, direction (reverse) and loss
                                mask of every point; its form, p1, q1 and
                                guess are replaced per grid point */
    cb_grid p1, q1;          /* Pa, m3/s */
    int threads;             /* worker threads; <= 0: one per available core */
    cb_progress_fn progress; /* may be NULL */
    void *progress_ctx;
} cb_map_settings;

/* Defaults (paper §4): cb_conditions_default (p3 = 20 bar, 50 degC, every
 * loss, booster), p1 50..400 bar and Q1 2..80 L/min in 41 points each,
 * every core, no progress callback. */
void cb_map_settings_default(cb_map_settings *s);

#define CB_POINT_STATUS_COUNT (CB_POINT_NOT_CONVERGED + 1)

typedef struct cb_map {
    int n_p1, n_q1;
    double *p1, *q1;   /* [n_p1], [n_q1]: the grid values, Pa and m3/s */
    cb_point *points;  /* [i_q1 * n_p1 + i_p1] */
    size_t count[CB_REGION_COUNT];             /* points per cb_point_region */
    size_t status_count[CB_POINT_STATUS_COUNT]; /* points per solver status */
    long best;         /* index into points of cb_points_best, -1: none valid */
} cb_map;

/* Solve the map (s NULL: the defaults). Every grid point is validated
 * (cb_conditions_check) before any is solved, so bad input (e.g. a p1 not
 * above p3, a flow <= 0) fails up front with the solver's message. A point
 * whose outputs are not all finite fails the run with CB_ERR_NUMERIC
 * naming the point: a map never holds NaN or inf. On success *out owns
 * its arrays (cb_map_free) and holds the region and status counts and the
 * best point; on failure *out is left empty (all zero, best -1) and err
 * says why. */
cb_status cb_map_run(const cb_model *m, const cb_map_settings *s, cb_map *out,
                     cb_error *err);

/* Frees the arrays and zeroes the struct (best -1). Safe on a zeroed map
 * and NULL. */
void cb_map_free(cb_map *map);

/* Write the map's files into dir (made if missing), each atomically:
 *   map.csv   one row per point, p1 varying fastest ("map" field table)
 *   map.combi.txt  the efficiency, pressure_ratio, p2 [Pa] and q2 [m3/s]
 *             tables in Modelica's CombiTable2D text format ("#1", then
 *             `double NAME(n_p1 + 1, n_q1 + 1)`, first column the p1 grid
 *             [Pa], first row the Q1 grid [m3/s]), SI throughout
 *   map.h5    with o->hdf5: the "map" field table as the HDF5 group /map
 *             (camboost/hdf5.h), each dataset n_q1 x n_p1 (p1 along the
 *             last index), the design, temp_c and p3_bar as attributes
 *             (CB_ERR_INPUT "write.hdf5" when built without HDF5)
 *   map.dat   the grid for gnuplot, a blank line between Q1 rows
 *   map_efficiency, map_pressure_ratio, map_q2, map_regions
 *             (paper figs. 13-16), map_losses (cb_map_losses_plot) as NAME.gp, and NAME.png + NAME.svg
 *             where gnuplot runs; the scripts read map.dat and run from dir
 * o->map_efficiency, map_pressure_ratio and map_q2 fix the colour ranges
 * of those pictures (CB_ERR_RANGE "write.map_..." for a range that is not
 * min < max nor both 0).
 * map.dat and the pictures only with o->plots and a grid of at least 2 x 2
 * points (otherwise rep->warning says so). o NULL: cb_write_options_default.
 * rep (may be NULL) lists the files written, relative to dir; images is 1
 * when every picture was rendered; warning says why not (gnuplot missing
 * or failed, grid too small). A map holding a non-finite value is refused
 * (CB_ERR_NUMERIC) before anything is written; a file that cannot be
 * written is CB_ERR_FILE, and no partially written file is left. */
cb_status cb_map_write(const cb_map *map, const cb_model *m, const char *dir,
                       const cb_write_options *o, cb_write_report *rep,
                       cb_error *err);

/* ---- where every watt goes (src/losses_plot.c) ------------------------------ */

/* The losses of one point as a horizontal bar chart, largest at the top,
 * each in W and as a share of the input power, with the powers in and out
 * in the title: DIR/NAME.gp, and NAME.png + NAME.svg where gnuplot runs
 * (rep gets the files, or a warning why there is no image). CB_ERR_NUMERIC
 * for a non-finite loss, CB_ERR_FILE when the script cannot be written. */
cb_status cb_point_losses_plot(const cb_point *p, const char *dir, const char *name,
                               cb_write_report *rep, cb_error *err);

/* The loss shares of the input power along p1 at the map's middle Q1 row
 * (n_q1 / 2), stacked, with the power out on top: DIR/map_losses.*
 * (cb_map_write draws it with the other pictures). conds: a subtitle
 * (gnuplot enhanced text), may be NULL. Points where the machine does not
 * run are left out. */
cb_status cb_map_losses_plot(const cb_map *map, const char *dir, const char *conds,
                             cb_write_report *rep, cb_error *err);

/* Add the map's summary to a JSON document, through the "map_summary" and
 * "map_best" field tables: design (m's name), temp_c, p3_bar, grid {p1
 * {from_bar, to_bar, n}, q1 {from_lpm, to_lpm, n}, points}, counts (per
 * solver status) and best (the cb_points_best point: efficiency, p1_bar,
 * q1_lpm, p2_bar, q2_lpm, status; null when none). */
cb_status cb_map_summary_add(cb_json *j, const cb_map *map, const cb_model *m,
                             cb_error *err);

/* A first guess (cb_conditions.guess) of a map point from the point before
 * it in its row (NULL: none, 0 returned): the neighbour's pressure rise
 * above p3 scaled to this inlet pressure. */
double cb_map_guess(const cb_point *prev, double p1, double p3);

/* The first guess cb_map_run gives a map point: from the two points before
 * it in its row (prev2 before prev; either may be NULL), the ratio of the
 * pressure rises (p2 - p3) / (p1 - p3) extrapolated linearly in p1. It
 * changes slowly and smoothly along a row, so this guess is an order of
 * magnitude closer than cb_map_guess's constant ratio (on the reference
 * 41 x 41 map: 3.0 passes over the lobe a point instead of 3.2). It is
 * cb_map_guess(prev, p1, p3) when prev2 is NULL or either point has no
 * usable solution. cb_map_run solves each row in order of rising p1 with
 * it, so a map point equals cb_point_solve with this guess. */
double cb_map_guess_row(const cb_point *prev2, const cb_point *prev, double p1, double p3);

/* The point at (i_p1, i_q1). */
static inline const cb_point *cb_map_at(const cb_map *map, int i_p1, int i_q1)
{
    return &map->points[(size_t)i_q1 * (size_t)map->n_p1 + (size_t)i_p1];
}

CB_END_DECLS

#endif
