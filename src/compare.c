/* camboost: simulated against measured bench points (see compare.h). */
#include "camboost/units.h"
#include "camboost/compare.h"

#include <limits.h>
#include <math.h>
#include <omp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "camboost/design.h"
#include "camboost/fluid.h"
#include "camboost/study.h"
#include "compare_impl.h"
#include "csv.h"

#define K_TO_C(k) ((k) - CB_ZERO_CELSIUS_K)

/* Column order asked from the CSV reader. */
enum { COL_P1, COL_Q1, COL_P3, COL_TEMP, COL_P2, COL_Q2, NCOL };

void cb_bench_free(cb_bench *b)
{
    if (!b)
        return;
    free(b->points);
    free(b->skipped);
    memset(b, 0, sizeof *b);
}

/* The bench point's measured inlet conditions as the forward form (paper
 * §4.4: simulated "with its measured inputs"). */
static void bench_conditions(const cb_bench_point *pt, unsigned losses, cb_conditions *c)
{
    cb_conditions_default(c);
    c->form = CB_FORM_P1_Q1;
    c->p1 = pt->p1;
    c->q1 = pt->q1;
    c->p3 = pt->p3;
    c->temp = pt->temp;
    c->losses = losses;
}

cb_status cb_bench_check_point(const cb_model *m, const cb_bench_point *pt,
                               cb_error *err)
{
    const cb_design *d = cb_model_design(m);
    const double p1 = pt->p1 / CB_BAR, p3 = pt->p3 / CB_BAR, p2 = pt->p2 / CB_BAR;
    const double q1 = pt->q1 / CB_LPM, q2 = pt->q2 / CB_LPM;
    const double t = K_TO_C(pt->temp);
    if (!(p3 >= 0.0 && p3 <= 1000.0))
        return cb_error_set(err, CB_ERR_RANGE, "p3_bar %g is out of range [0, 1000] bar", p3);
    if (!(p1 > p3))
        return cb_error_set(err, CB_ERR_RANGE, "p1_bar %g must be above p3_bar %g", p1, p3);
    if (!(p1 <= 3000.0))
        return cb_error_set(err, CB_ERR_RANGE, "p1_bar %g is out of range (p3, 3000] bar", p1);
    if (!(q1 > 0.0))
        return cb_error_set(err, CB_ERR_RANGE, "q1_lpm %g must be above 0 L/min", q1);
    if (!(q1 <= 2000.0))
        return cb_error_set(err, CB_ERR_RANGE, "q1_lpm %g is out of range (0, 2000] L/min", q1);
    if (!(pt->temp >= d->temp_min && pt->temp <= d->temp_max))
        return cb_error_set(err, CB_ERR_RANGE,
                            "temp_c %g is outside the fluid model's range %g..%g °C",
                            t, K_TO_C(d->temp_min), K_TO_C(d->temp_max));
    if (!(p2 > 0.0 && p2 <= 3000.0))
        return cb_error_set(err, CB_ERR_RANGE,
                            "measured p2_bar %g is out of range (0, 3000] bar (eq. 15 divides by it)", p2);
    if (!(q2 > 0.0 && q2 <= 2000.0))
        return cb_error_set(err, CB_ERR_RANGE,
                            "measured q2_lpm %g is out of range (0, 2000] L/min (eq. 15 divides by it)", q2);
    /* the solver's own checks, as a backstop */
    cb_conditions c;
    bench_conditions(pt, CB_LOSS_ALL, &c);
    cb_error e;
    if (cb_conditions_check(m, &c, &e) != CB_OK)
        return cb_error_set(err, e.status != CB_OK ? e.status : CB_ERR_RANGE, "%s", e.message);
    return CB_OK;
}

/* The CSV reader's messages are "PATH:LINE: ..."; recover LINE. */
static int message_line(const char *path, const char *msg)
{
    const size_t n = strlen(path);
    if (strncmp(msg, path, n) != 0 || msg[n] != ':')
        return 0;
    char *end;
    unsigned long v = strtoul(msg + n + 1, &end, 10);
    return *end == ':' && v <= INT_MAX ? (int)v : 0;
}

static int skip_cmp(const void *a, const void *b)
{
    const cb_bench_skip *x = a, *y = b;
    return (x->line > y->line) - (x->line < y->line);
}

cb_status cb_bench_load(const cb_model *m, const char *path, int skip_bad,
                        cb_bench *b, cb_error *err)
{
    memset(b, 0, sizeof *b);
    const cb_csv_column cols[NCOL] = {
        [COL_P1] = {"p1_bar", 1, 0.0},
        [COL_Q1] = {"q1_lpm", 1, 0.0},
        [COL_P3] = {"p3_bar", 0, CB_BENCH_P3_DEFAULT_BAR},
        [COL_TEMP] = {"temp_c", 0, CB_BENCH_TEMP_DEFAULT_C},
        [COL_P2] = {"p2_bar", 1, 0.0},
        [COL_Q2] = {"q2_lpm", 1, 0.0},
    };
    /* Always read tolerantly, so that the first bad row in file order is
     * reported whether it is malformed or out of range. */
    cb_csv_table t;
    if (strlen(path) >= sizeof b->path)
        return cb_error_set(err, CB_ERR_INPUT, "bench file path longer than %zu characters: %.200s",
                            sizeof b->path - 1, path);
    cb_status st = cb_csv_read_columns(path, cols, NCOL, 1, &t, err);
    if (st != CB_OK)
        return st;
    snprintf(b->path, sizeof b->path, "%s", path);
    const size_t cap_skip = t.nbad + t.nrows;
    b->points = malloc((t.nrows ? t.nrows : 1) * sizeof *b->points);
    b->skipped = malloc((cap_skip ? cap_skip : 1) * sizeof *b->skipped);
    if (!b->points || !b->skipped) {
        cb_csv_table_free(&t);
        cb_bench_free(b);
        return cb_error_set(err, CB_ERR_NOMEM, "out of memory");
    }
    for (size_t i = 0; i < t.nbad; i++) {
        cb_bench_skip *s = &b->skipped[b->nskipped++];
        s->line = message_line(path, t.bad[i]);
        snprintf(s->message, sizeof s->message, "%s", t.bad[i]);
    }
    for (size_t i = 0; i < t.nrows; i++) {
        const double *row = t.data + i * NCOL;
        cb_bench_point pt = {
            .line = t.line[i] <= INT_MAX ? (int)t.line[i] : 0,
            .p1 = row[COL_P1] * CB_BAR,
            .q1 = row[COL_Q1] * CB_LPM,
            .p3 = row[COL_P3] * CB_BAR,
            .temp = (row[COL_TEMP] + CB_ZERO_CELSIUS_K),
            .p2 = row[COL_P2] * CB_BAR,
            .q2 = row[COL_Q2] * CB_LPM,
        };
        cb_error e;
        if (cb_bench_check_point(m, &pt, &e) != CB_OK) {
            cb_bench_skip *s = &b->skipped[b->nskipped++];
            s->line = pt.line;
            snprintf(s->message, sizeof s->message, "%.300s:%d: %.200s", path, pt.line, e.message);
            continue;
        }
        b->points[b->n++] = pt;
    }
    cb_csv_table_free(&t);
    qsort(b->skipped, b->nskipped, sizeof *b->skipped, skip_cmp);
    if (b->nskipped > 0 && !skip_bad) {
        if (b->nskipped > 1)
            st = cb_error_set(err, CB_ERR_SYNTAX, "%.480s (and %zu more bad row%s)",
                              b->skipped[0].message, b->nskipped - 1, b->nskipped > 2 ? "s" : "");
        else
            st = cb_error_set(err, CB_ERR_SYNTAX, "%s", b->skipped[0].message);
        cb_bench_free(b);
        return st;
    }
    if (b->n == 0) {
        st = cb_error_set(err, CB_ERR_INPUT, "%s: no bench point to compare%s", path,
                          b->nskipped ? " (every row was skipped)" : "");
        cb_bench_free(b);
        return st;
    }
    return CB_OK;
}

double cb_compare_error_pct(double sim, double exp)
{
    if (!isfinite(sim) || !isfinite(exp) || exp == 0.0)
        return NAN;
    return 100.0 * (sim - exp) / exp;
}

void cb_compare_stats_compute(const double *x, size_t n, cb_compare_stats *s)
{
    s->n = 0;
    s->min = s->max = s->mean = NAN;
    double sum = 0.0;
    for (size_t i = 0; i < n; i++) {
        if (!isfinite(x[i]))
            continue;
        if (s->n == 0 || x[i] < s->min)
            s->min = x[i];
        if (s->n == 0 || x[i] > s->max)
            s->max = x[i];
        sum += x[i];
        s->n++;
    }
    if (s->n > 0)
        s->mean = sum / (double)s->n;
}

void cb_compare_free(cb_compare *r)
{
    if (!r)
        return;
    free(r->points);
    free(r->skipped);
    memset(r, 0, sizeof *r);
}

/* A point enters the statistics where the machine runs: the regions valid,
 * counter-productive and cavitating (cb_point_region, the map's rule). */
static int point_included(const cb_point *p)
{
    const cb_region r = cb_point_region(p);
    return r != CB_REGION_INOPERABLE && r != CB_REGION_NOT_CONVERGED;
}

static cb_status compare_run(const cb_model *m, const cb_bench *b, unsigned losses,
                             int threads, cb_compare_tick tick, void *ctx, cb_compare *r,
                             cb_error *err)
{
    memset(r, 0, sizeof *r);
    if (b->n == 0)
        return cb_error_set(err, CB_ERR_INPUT, "no bench point to compare");
    if (b->n > INT_MAX)
        return cb_error_set(err, CB_ERR_RANGE, "bench points %zu: more than %d", b->n, INT_MAX);
    for (size_t i = 0; i < b->n; i++) {
        cb_error e;
        if (cb_bench_check_point(m, &b->points[i], &e) != CB_OK)
            return cb_error_set(err, e.status, "bench point %zu (line %d): %s", i + 1,
                                b->points[i].line, e.message);
    }
    r->points = calloc(b->n, sizeof *r->points);
    cb_status *fail = calloc(b->n, sizeof *fail);
    char(*why)[512] = calloc(b->n, sizeof *why);
    if (!r->points || !fail || !why) {
        free(fail);
        free(why);
        cb_compare_free(r);
        return cb_error_set(err, CB_ERR_NOMEM, "out of memory");
    }
    r->n = (int)b->n;
    snprintf(r->design, sizeof r->design, "%s", cb_model_design(m)->name);
    snprintf(r->measured, sizeof r->measured, "%s", b->path);
    const long n = (long)b->n;
    const int nt = threads > 0 ? threads : omp_get_max_threads();
#pragma omp parallel for num_threads(nt) schedule(dynamic)
    for (long i = 0; i < n; i++) {
        const cb_bench_point *pt = &b->points[i];
        cb_compare_point *o = &r->points[i];
        o->measured = *pt;
        o->p2_sim = o->q2_sim = o->speed_rpm = NAN;
        o->pressure_error_pct = o->flow_error_pct = NAN;
        cb_conditions c;
        bench_conditions(pt, losses, &c);
        cb_point p;
        cb_error e;
        cb_status st = cb_point_solve(m, &c, &p, NULL, &e);
        if (st != CB_OK) {
            fail[i] = st;
            snprintf(why[i], sizeof why[i], "%s", e.message);
        } else {
            o->status = p.status;
            snprintf(o->reason, sizeof o->reason, "%s", p.reason);
            o->warnings = p.warnings;
            o->warned = p.warnings != 0;
            memcpy(o->warning_names, p.warning_names, sizeof o->warning_names);
            if (point_included(&p) && isfinite(p.p2) && isfinite(p.q2)) {
                o->included = 1;
                o->p2_sim = p.p2;
                o->q2_sim = p.q2;
                o->speed_rpm = p.speed_rpm;
                o->pressure_error_pct = cb_compare_error_pct(p.p2, pt->p2);
                o->flow_error_pct = cb_compare_error_pct(p.q2, pt->q2);
            }
        }
        if (tick)
            tick(ctx);
    }
    cb_status st = CB_OK;
    for (size_t i = 0; i < b->n; i++)
        if (fail[i] != CB_OK) {
            st = cb_error_set(err, fail[i], "bench point %zu (line %d): %s", i + 1,
                              b->points[i].line, why[i]);
            break;
        }
    free(fail);
    free(why);
    if (st != CB_OK) {
        cb_compare_free(r);
        return st;
    }
    double *x = malloc(b->n * sizeof *x);
    if (!x) {
        cb_compare_free(r);
        return cb_error_set(err, CB_ERR_NOMEM, "out of memory");
    }
    for (size_t i = 0; i < b->n; i++) {
        x[i] = r->points[i].pressure_error_pct;
        r->nincluded += r->points[i].included;
    }
    cb_compare_stats_compute(x, b->n, &r->pressure);
    for (size_t i = 0; i < b->n; i++)
        x[i] = r->points[i].flow_error_pct;
    cb_compare_stats_compute(x, b->n, &r->flow);
    free(x);
    if (b->nskipped > 0) {
        r->skipped = b->nskipped <= INT_MAX ? malloc(b->nskipped * sizeof *r->skipped) : NULL;
        if (!r->skipped) {
            cb_compare_free(r);
            return cb_error_set(err, CB_ERR_NOMEM, "out of memory");
        }
        memcpy(r->skipped, b->skipped, b->nskipped * sizeof *r->skipped);
        r->nskipped = (int)b->nskipped;
    }
    return CB_OK;
}

cb_status cb_compare_run(const cb_model *m, const cb_bench *b, unsigned losses,
                         cb_compare_tick tick, void *ctx, cb_compare *r,
                         cb_error *err)
{
    return compare_run(m, b, losses, 0, tick, ctx, r, err);
}

cb_status cb_compare_run_threads(const cb_model *m, const cb_bench *b, unsigned losses,
                                 int threads, cb_compare_tick tick, void *ctx,
                                 cb_compare *r, cb_error *err)
{
    return compare_run(m, b, losses, threads, tick, ctx, r, err);
}

void cb_compare_settings_default(cb_compare_settings *s)
{
    memset(s, 0, sizeof *s);
    s->losses = CB_LOSS_ALL;
}

cb_status cb_compare_study(const cb_model *m, const cb_compare_settings *s,
                           cb_bench *bench_out, cb_compare *out, cb_error *err)
{
    memset(out, 0, sizeof *out);
    if (bench_out)
        memset(bench_out, 0, sizeof *bench_out);
    if (!s->measured || !s->measured[0])
        return cb_error_set_param(err, CB_ERR_INPUT, "compare.measured", "compare.measured: no bench file given");
    cb_bench b;
    cb_status st = cb_bench_load(m, s->measured, s->skip_bad, &b, err);
    if (st != CB_OK)
        return st;
    st = compare_run(m, &b, s->losses, s->threads, s->tick, s->tick_ctx, out, err);
    if (st == CB_OK && bench_out)
        *bench_out = b;
    else
        cb_bench_free(&b);
    return st;
}
