/* camboost: the (p1, Q1) map study (paper §4.1–4.2, figs. 13–16; see
 * camboost/study.h). */
#include "camboost/units.h"
#include "camboost/params.h"
#include "camboost/study.h"

#include <errno.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <omp.h>


double cb_grid_value(const cb_grid *g, int i)
{
    if (g->n <= 1 || i <= 0)
        return g->from;
    if (i >= g->n - 1)
        return g->to; /* the last value is `to` exactly, not to +- round-off */
    return g->from + (g->to - g->from) * (double)i / (double)(g->n - 1);
}

cb_status cb_grid_check(const cb_grid *g, const char *what, cb_error *err)
{
    if (!g)
        return cb_error_set(err, CB_ERR_INPUT, "%s grid: missing", what);
    if (g->n < 1 || g->n > CB_GRID_MAX)
        return cb_error_set(err, CB_ERR_INPUT, "%s grid: %d points is out of range [1, %d]",
                            what, g->n, CB_GRID_MAX);
    if (!isfinite(g->from) || !isfinite(g->to))
        return cb_error_set(err, CB_ERR_INPUT, "%s grid: the ends must be finite numbers", what);
    if (g->n == 1 && g->to != g->from)
        return cb_error_set(err, CB_ERR_INPUT,
                            "%s grid: a single point needs from == to (got %g and %g)",
                            what, g->from, g->to);
    if (g->n > 1 && !(g->to > g->from))
        return cb_error_set(err, CB_ERR_INPUT,
                            "%s grid: 'to' (%g) must be above 'from' (%g) for %d points",
                            what, g->to, g->from, g->n);
    return CB_OK;
}

/* One number of a FROM:TO:N text: [start, start + len), by the one number
 * rule (camboost/params.h); *why says why not. */
static int grid_number(const char *start, size_t len, double *v, const char **why)
{
    char part[64];
    *why = "not a number";
    if (len == 0 || len >= sizeof part)
        return 0;
    memcpy(part, start, len);
    part[len] = '\0';
    return cb_parse_real(part, v, why) == CB_OK;
}

cb_status cb_grid_parse(const char *text, double scale, cb_grid *g, cb_error *err)
{
    if (!text || !g)
        return cb_error_set(err, CB_ERR_INPUT, "grid: missing text or output");
    if (!(scale > 0.0) || !isfinite(scale))
        return cb_error_set(err, CB_ERR_INPUT, "grid '%s': scale %g must be a positive number",
                            text, scale);
    const char *c1 = strchr(text, ':');
    const char *c2 = c1 ? strchr(c1 + 1, ':') : NULL;
    if (!c1 || !c2 || strchr(c2 + 1, ':'))
        return cb_error_set(err, CB_ERR_INPUT,
                            "grid '%s': expected FROM:TO:N, three numbers separated by ':'", text);
    const char *start[3] = {text, c1 + 1, c2 + 1};
    const size_t len[3] = {(size_t)(c1 - text), (size_t)(c2 - c1 - 1), strlen(c2 + 1)};
    static const char *const part[3] = {"FROM", "TO", "N"};
    double v[3];
    for (int k = 0; k < 3; k++) {
        const char *why;
        if (!grid_number(start[k], len[k], &v[k], &why))
            return cb_error_set(err, CB_ERR_INPUT, "grid '%s': %s '%.*s' is %s", text, part[k],
                                (int)(len[k] < 60 ? len[k] : 60), start[k], why);
    }
    if (v[2] != floor(v[2]) || v[2] < 1)
        return cb_error_set(err, CB_ERR_INPUT, "grid '%s': N = %g must be a whole number >= 1",
                            text, v[2]);
    if (v[2] > CB_GRID_MAX)
        return cb_error_set(err, CB_ERR_INPUT, "grid '%s': N = %g is above %d", text, v[2],
                            CB_GRID_MAX);
    const int n = (int)v[2];
    if (n == 1 && v[1] != v[0])
        return cb_error_set(err, CB_ERR_INPUT,
                            "grid '%s': a single point (N = 1) needs FROM = TO", text);
    if (n > 1 && !(v[1] > v[0]))
        return cb_error_set(err, CB_ERR_INPUT, "grid '%s': TO must be above FROM", text);
    const cb_grid r = {v[0] * scale, v[1] * scale, n};
    cb_error e;
    if (cb_grid_check(&r, "scaled", &e) != CB_OK) /* an end beyond the double range */
        return cb_error_set(err, CB_ERR_INPUT, "grid '%s': %s", text, e.message);
    *g = r;
    return CB_OK;
}

/* ---- regions ----------------------------------------------------------------- */

cb_region cb_point_region(const cb_point *p)
{
    if (!p)
        return CB_REGION_NOT_CONVERGED;
    switch (p->status) {
    case CB_POINT_OK:
        return CB_REGION_VALID;
    case CB_POINT_COUNTERPRODUCTIVE:
        return CB_REGION_COUNTERPRODUCTIVE;
    case CB_POINT_INOPERABLE:
        return CB_REGION_INOPERABLE;
    case CB_POINT_CAVITATING:
        /* the solver's counter-productive test, which cavitation overrides */
        return (p->reverse ? p->q1 < p->q2 : p->p2 < p->p1) ? CB_REGION_COUNTERPRODUCTIVE
                                                            : CB_REGION_CAVITATING;
    default:
        return CB_REGION_NOT_CONVERGED;
    }
}

const char *cb_region_name(cb_region r)
{
    static const char *const names[CB_REGION_COUNT] = {
        "valid", "counter-productive", "inoperable", "cavitating", "not converged"};
    return (int)r >= 0 && r < CB_REGION_COUNT ? names[r] : "unknown";
}

long cb_points_best(const cb_point *pts, size_t n, size_t stride)
{
    if (!pts)
        return -1;
    if (stride == 0)
        stride = sizeof(cb_point);
    long best = -1;
    double best_eff = 0.0;
    for (size_t k = 0; k < n; k++) {
        const cb_point *p = (const cb_point *)(const void *)((const char *)pts + k * stride);
        if (cb_point_region(p) != CB_REGION_VALID || !isfinite(p->efficiency))
            continue;
        if (best < 0 || p->efficiency > best_eff) {
            best = (long)k;
            best_eff = p->efficiency;
        }
    }
    return best;
}

/* ---- the map ------------------------------------------------------------------- */

void cb_map_settings_default(cb_map_settings *s)
{
    if (!s)
        return;
    memset(s, 0, sizeof *s);
    cb_conditions_default(&s->base);
    s->p1 = (cb_grid){50.0 * CB_BAR, 400.0 * CB_BAR, 41};
    s->q1 = (cb_grid){2.0 * CB_LPM, 80.0 * CB_LPM, 41};
    s->threads = 0;
}

void cb_map_free(cb_map *map)
{
    if (!map)
        return;
    free(map->p1);
    free(map->q1);
    free(map->points);
    memset(map, 0, sizeof *map);
    map->best = -1;
}

/* Every double of a cb_point, for the "never NaN or inf" guarantee. */
static const struct {
    const char *name;
    size_t off;
} point_fields[] = {
#define F(x) {#x, offsetof(cb_point, x)}
    F(p1), F(p2), F(p3), F(q1), F(q2), F(q3), F(omega), F(speed_rpm),
    F(pressure_ratio), F(flow_ratio), F(efficiency), F(efficiency_ideal), F(efficiency_total),
    F(q2_ripple_pct), F(q1_ripple_pct), F(min_p3), F(min_chamber_pressure),
    F(power_in), F(power_out), F(power_net), F(balance_error), F(q_leak_13), F(q_leak_23),
    F(q_leak_21), F(q_comp_head), F(q_comp_foot), F(torque_pistons),
    F(torque_bearing), F(bearing_radial_load), F(bearing_axial_load),
    F(viscosity), F(density), F(t1), F(t2), F(t3), F(t_oil), F(heat_ambient),
#undef F
};

/* Name of the first non-finite output of p, or NULL if all are finite. */
static const char *first_nonfinite(const cb_point *p, char *buf, size_t len)
{
    for (size_t k = 0; k < sizeof point_fields / sizeof point_fields[0]; k++) {
        double v;
        memcpy(&v, (const char *)p + point_fields[k].off, sizeof v);
        if (!isfinite(v))
            return point_fields[k].name;
    }
    for (int i = 0; i < CB_LOSS_COUNT; i++)
        if (!isfinite(cb_loss_value(&p->losses, i))) {
            snprintf(buf, len, "loss %s", cb_loss_name(i));
            return buf;
        }
    return NULL;
}

double cb_map_guess(const cb_point *prev, double p1, double p3)
{
    if (!prev || prev->reverse)
        return 0.0;
    if (prev->status != CB_POINT_OK && prev->status != CB_POINT_COUNTERPRODUCTIVE &&
        prev->status != CB_POINT_CAVITATING)
        return 0.0;
    if (!(prev->p1 > p3) || !(prev->p2 > p3) || !(p1 > p3))
        return 0.0;
    /* the pressure rise scales with the inlet's above p3 */
    return p3 + (prev->p2 - prev->p3) * (p1 - p3) / (prev->p1 - prev->p3);
}

double cb_map_guess_row(const cb_point *prev2, const cb_point *prev, double p1, double p3)
{
    const double g1 = cb_map_guess(prev, p1, p3);
    if (!(g1 > 0.0) || !prev2 || !(cb_map_guess(prev2, p1, p3) > 0.0) || !(prev->p1 > prev2->p1))
        return g1;
    /* the ratio of the pressure rises, linear in p1 through both points */
    const double r1 = (prev->p2 - prev->p3) / (prev->p1 - prev->p3);
    const double r0 = (prev2->p2 - prev2->p3) / (prev2->p1 - prev2->p3);
    const double r = r1 + (r1 - r0) * (p1 - prev->p1) / (prev->p1 - prev2->p1);
    return r > 0.0 && isfinite(r) ? p3 + r * (p1 - p3) : g1;
}

cb_status cb_map_run(const cb_model *m, const cb_map_settings *s, cb_map *out,
                     cb_error *err)
{
    if (!out)
        return cb_error_set(err, CB_ERR_INPUT, "map: no output");
    memset(out, 0, sizeof *out);
    out->best = -1;
    if (!m)
        return cb_error_set(err, CB_ERR_INPUT, "map: no model");
    cb_map_settings defaults;
    if (!s) {
        cb_map_settings_default(&defaults);
        s = &defaults;
    }
    const cb_conditions *base = &s->base;
    const cb_grid *p1 = &s->p1, *q1 = &s->q1;
    const int threads = s->threads;
    const cb_progress_fn progress = s->progress;
    void *const ctx = s->progress_ctx;
    cb_status st;
    if ((st = cb_grid_check(p1, "p1", err)) != CB_OK ||
        (st = cb_grid_check(q1, "q1", err)) != CB_OK)
        return st;
    const int np = p1->n, nq = q1->n;
    const size_t total = (size_t)np * (size_t)nq;

    cb_map map = {.n_p1 = np, .n_q1 = nq, .p1 = malloc((size_t)np * sizeof(double)),
                  .q1 = malloc((size_t)nq * sizeof(double)),
                  .points = calloc(total, sizeof(cb_point)), .best = -1};
    if (!map.p1 || !map.q1 || !map.points) {
        cb_map_free(&map);
        return cb_error_set(err, CB_ERR_NOMEM, "map: out of memory for %zu points", total);
    }
    for (int i = 0; i < np; i++)
        map.p1[i] = cb_grid_value(p1, i);
    for (int j = 0; j < nq; j++)
        map.q1[j] = cb_grid_value(q1, j);

    cb_conditions c0 = *base;
    c0.form = CB_FORM_P1_Q1;
    /* validate every point before solving any: all-or-nothing */
    for (int j = 0; j < nq; j++)
        for (int i = 0; i < np; i++) {
            cb_conditions c = c0;
            c.p1 = map.p1[i];
            c.q1 = map.q1[j];
            if ((st = cb_conditions_check(m, &c, err)) != CB_OK) {
                cb_map_free(&map);
                return st;
            }
        }

    int nt = threads > 0 ? threads : omp_get_num_procs();
    if (nt < 1)
        nt = 1;
    if ((size_t)nt > total)
        nt = (int)total;

    /* The first failure by grid index (not by time), so the reported error
     * is the same whatever the thread count. */
    size_t fail_at = SIZE_MAX;
    cb_error fail_err;
    cb_error_clear(&fail_err);
    /* Serialises the first-failure record and the progress calls. A lock of
     * this call rather than a named critical section: a named one is a
     * global lock variable (.gomp_critical_user_NAME) that the shared
     * library would export, and an unnamed one is shared with every other
     * unnamed critical section of the process (a progress callback that
     * used one would deadlock). */
    omp_lock_t lock;
    omp_init_lock(&lock);

    /* One task per Q1 row, its points solved in order of rising p1, each
     * started from its two left neighbours' solutions (cb_map_guess_row): a
     * point then takes about three passes over the lobe instead of four. The
     * result of a point depends only on its row, never on which thread ran
     * it, so the map is the same whatever the thread count. */
#pragma omp parallel for num_threads(nt) schedule(dynamic, 1) default(none) \
    shared(m, c0, map, total, progress, ctx, fail_at, fail_err, lock)
    for (int j = 0; j < map.n_q1; j++) {
        const cb_point *prev = NULL, *prev2 = NULL;
        for (int i = 0; i < map.n_p1; i++) {
            const size_t k = (size_t)j * (size_t)map.n_p1 + (size_t)i;
            size_t failed_at;
#pragma omp atomic read
            failed_at = fail_at;
            const int skip = failed_at < k; /* a lower point failed: stop */
            cb_error e;
            cb_error_clear(&e);
            cb_status s = CB_OK;
            if (!skip) {
                cb_conditions c = c0;
                c.p1 = map.p1[i];
                c.q1 = map.q1[j];
                c.guess = cb_map_guess_row(prev2, prev, c.p1, c.p3);
                cb_point *pt = &map.points[k];
                s = cb_point_solve(m, &c, pt, NULL, &e);
                prev2 = prev;
                prev = pt;
                if (s == CB_OK) {
                    char buf[64];
                    const char *bad = first_nonfinite(pt, buf, sizeof buf);
                    if (bad)
                        s = cb_error_set(&e, CB_ERR_NUMERIC,
                                         "map: the solver returned a non-finite %s at p1 = %g bar, "
                                         "Q1 = %g L/min (status %s)",
                                         bad, c.p1 / CB_BAR, c.q1 / CB_LPM,
                                         cb_point_status_name(pt->status));
                }
            }
            omp_set_lock(&lock);
            if (s != CB_OK && k < fail_at) {
#pragma omp atomic write
                fail_at = k;
                fail_err = e;
            }
            if (progress)
                progress(ctx, 1);
            omp_unset_lock(&lock);
        }
    }

    omp_destroy_lock(&lock);

    if (fail_at != SIZE_MAX) {
        cb_map_free(&map);
        if (err)
            *err = fail_err;
        return fail_err.status != CB_OK ? fail_err.status : CB_ERR_NUMERIC;
    }
    for (size_t k = 0; k < total; k++) {
        const cb_point *p = &map.points[k];
        map.count[cb_point_region(p)]++;
        if ((int)p->status >= 0 && (int)p->status < CB_POINT_STATUS_COUNT)
            map.status_count[p->status]++;
    }
    map.best = cb_points_best(map.points, total, sizeof(cb_point));
    *out = map;
    return CB_OK;
}
