/* camboost: calibration of design coefficients to bench data (see
 * camboost/calibrate.h). */
#include "camboost/calibrate.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_errno.h>
#include <gsl/gsl_linalg.h>
#include <gsl/gsl_matrix.h>
#include <gsl/gsl_multifit_nlinear.h>
#include <gsl/gsl_permutation.h>
#include <gsl/gsl_vector.h>

#include "camboost/model.h"
#include "camboost/units.h"
#include "compare_impl.h"

/* Residual of a point that does not operate at a trial value, or of every
 * point of a trial design the model refuses: 100 % (see calibrate.h). */
#define PENALTY 1.0
/* A value on a bound of its range starts this share of the range inside;
 * a fitted value this close to a bound is reported at_bound. */
#define BOUND_MARGIN 1e-6
/* Columns of J^T J whose pivot falls below this share of the largest are
 * taken as not determined by the data (gsl_multifit_nlinear_covar). */
#define COVAR_EPSREL 1e-10

const char *cb_calibrate_loo_name(int mode)
{
    switch (mode) {
    case CB_CALIBRATE_LOO_REFIT: return "refit";
    case CB_CALIBRATE_LOO_LINEAR: return "linear";
    case CB_CALIBRATE_LOO_NONE: return "none";
    default: return NULL;
    }
}

void cb_calibrate_settings_default(cb_calibrate_settings *s)
{
    memset(s, 0, sizeof *s);
    s->step = 1.0 * CB_DEG;
    s->losses = CB_LOSS_ALL;
    s->max_iterations = 50;
    s->xtol = 1e-8;
    s->gtol = 1e-8;
    s->ftol = 1e-10;
    s->fd_step = 1e-3;
    s->loo = CB_CALIBRATE_LOO_REFIT;
}

void cb_calibrate_free(cb_calibrate *r)
{
    if (!r)
        return;
    free(r->params);
    free(r->corr);
    free(r->loo);
    free(r->table1);
    cb_compare_free(&r->before);
    cb_compare_free(&r->after);
    memset(r, 0, sizeof *r);
}

/* ---- the parameters and their logistic map -------------------------------- */

typedef struct fit_param {
    char name[CB_PARAM_NAME_MAX];
    double min, max;
} fit_param;

static double to_value(const fit_param *p, double u)
{
    return p->min + (p->max - p->min) / (1.0 + exp(-u));
}

static double to_u(const fit_param *p, double x)
{
    const double s = (x - p->min) / (p->max - p->min);
    return log(s / (1.0 - s));
}

/* dx/du */
static double slope(const fit_param *p, double u)
{
    const double s = 1.0 / (1.0 + exp(-u));
    return (p->max - p->min) * s * (1.0 - s);
}

/* Parse the comma-separated list into params (validated against d). */
static cb_status parse_fit(const cb_design *d, const char *fit, fit_param *fp, double *initial,
                           char units[][32], int *np, cb_error *err)
{
    *np = 0;
    if (!fit || !fit[0])
        return cb_error_set_param(err, CB_ERR_INPUT, "calibrate.fit",
                                  "calibrate.fit: no parameter to fit given (SECTION.KEY[,SECTION.KEY...])");
    const char *s = fit;
    for (;;) {
        const char *end = strchr(s, ',');
        const size_t len = end ? (size_t)(end - s) : strlen(s);
        char name[CB_PARAM_NAME_MAX * 2];
        if (len == 0)
            return cb_error_set_param(err, CB_ERR_INPUT, "calibrate.fit",
                                      "calibrate.fit '%.200s': an empty name in the list", fit);
        if (len >= sizeof name)
            return cb_error_set_param(err, CB_ERR_UNKNOWN_KEY, "calibrate.fit",
                                      "calibrate.fit: unknown parameter '%.60s...'", s);
        memcpy(name, s, len);
        name[len] = '\0';
        cb_param_info info;
        cb_error e;
        if (cb_param_lookup(name, &info, &e) != CB_OK)
            return cb_error_set_param(err, e.status, "calibrate.fit", "calibrate.fit: %s", e.message);
        if (strcmp(info.target, "design") != 0)
            return cb_error_set_param(err, CB_ERR_INPUT, "calibrate.fit",
                                      "calibrate.fit: %s is not a design key", info.name);
        if (info.kind != CB_PARAM_REAL && info.kind != CB_PARAM_REAL_OR_WORD)
            return cb_error_set_param(err, CB_ERR_INPUT, "calibrate.fit",
                                      "calibrate.fit: %s is not a real number (%s); only numeric "
                                      "coefficients can be fitted",
                                      info.name,
                                      info.kind == CB_PARAM_INT ? "a whole number" :
                                      info.kind == CB_PARAM_PATH ? "a file path" :
                                      info.kind == CB_PARAM_NAME ? "a name" : "a word");
        for (int i = 0; i < *np; i++)
            if (strcmp(fp[i].name, info.name) == 0)
                return cb_error_set_param(err, CB_ERR_INPUT, "calibrate.fit",
                                          "calibrate.fit: %s is listed twice", info.name);
        if (*np >= CB_CALIBRATE_PARAMS_MAX)
            return cb_error_set_param(err, CB_ERR_INPUT, "calibrate.fit",
                                      "calibrate.fit: more than %d parameters", CB_CALIBRATE_PARAMS_MAX);
        double x;
        if (cb_design_get(d, info.name, &x, &e) != CB_OK)
            return cb_error_set_param(err, CB_ERR_INPUT, "calibrate.fit",
                                      "calibrate.fit: %s holds no number in the design (%s)",
                                      info.name, e.message);
        if (!(info.max > info.min) || !isfinite(info.max - info.min))
            return cb_error_set_param(err, CB_ERR_INPUT, "calibrate.fit",
                                      "calibrate.fit: %s has no range to fit in (%g..%g)", info.name,
                                      info.min, info.max);
        fit_param *p = &fp[*np];
        snprintf(p->name, sizeof p->name, "%s", info.name);
        p->min = info.min;
        p->max = info.max;
        const double margin = BOUND_MARGIN * (p->max - p->min);
        initial[*np] = fmin(fmax(x, p->min + margin), p->max - margin);
        snprintf(units[*np], 32, "%s", info.unit);
        (*np)++;
        if (!end)
            break;
        s = end + 1;
    }
    return CB_OK;
}

/* ---- one evaluation ------------------------------------------------------- */

typedef struct fit_ctx {
    const cb_design *base;
    const cb_calibrate_settings *s;
    const fit_param *fp;
    int np;
    const cb_bench *bench; /* the points of the current fit */
    int evaluations;
    cb_status fatal;       /* out of memory: stop */
    cb_error fatal_err;
    /* the last residuals computed by f (the Jacobian reuses them) */
    double *cache_u, *cache_f;
    int cache_valid;
    double *work;          /* n residuals */
} fit_ctx;

/* The design at u (values through the logistic map). */
static cb_status design_at(const fit_ctx *c, const double *u, cb_design *d, cb_error *err)
{
    *d = *c->base;
    for (int j = 0; j < c->np; j++) {
        cb_status st = cb_design_set_value(d, c->fp[j].name, to_value(&c->fp[j], u[j]), err);
        if (st != CB_OK)
            return st;
    }
    return CB_OK;
}

/* Residuals of bench b at u into f[0..2 b->n - 1]; cmp_out (may be NULL)
 * receives the comparison. Returns CB_OK, or CB_ERR_NOMEM (fatal). */
static cb_status evaluate(fit_ctx *c, const double *u, const cb_bench *b, double *f,
                          cb_compare *cmp_out)
{
    cb_design d;
    cb_model *m = NULL;
    cb_compare cmp;
    cb_error e;
    memset(&cmp, 0, sizeof cmp);
    cb_status st = design_at(c, u, &d, &e);
    if (st == CB_OK)
        st = cb_model_create(&d, c->s->step, &m, &e);
    if (st == CB_OK)
        st = cb_compare_run_threads(m, b, c->s->losses, c->s->threads, NULL, NULL, &cmp, &e);
    cb_model_free(m);
    c->evaluations++;
    if (c->s->tick)
        c->s->tick(c->s->tick_ctx, c->evaluations);
    if (st == CB_ERR_NOMEM) {
        c->fatal = st;
        c->fatal_err = e;
        return st;
    }
    for (size_t i = 0; i < b->n; i++) {
        const cb_compare_point *p = st == CB_OK ? &cmp.points[i] : NULL;
        const int ok = p && p->included;
        f[2 * i] = ok ? p->pressure_error_pct / 100.0 : PENALTY;
        f[2 * i + 1] = ok ? p->flow_error_pct / 100.0 : PENALTY;
    }
    if (cmp_out)
        *cmp_out = cmp;
    else
        cb_compare_free(&cmp);
    return CB_OK;
}

static int gsl_f(const gsl_vector *u, void *params, gsl_vector *f)
{
    fit_ctx *c = params;
    double uu[CB_CALIBRATE_PARAMS_MAX];
    for (int j = 0; j < c->np; j++)
        uu[j] = gsl_vector_get(u, (size_t)j);
    if (evaluate(c, uu, c->bench, c->work, NULL) != CB_OK)
        return GSL_ENOMEM;
    for (size_t i = 0; i < f->size; i++)
        gsl_vector_set(f, i, c->work[i]);
    memcpy(c->cache_u, uu, (size_t)c->np * sizeof *uu);
    memcpy(c->cache_f, c->work, f->size * sizeof *c->work);
    c->cache_valid = 1;
    return GSL_SUCCESS;
}

/* Forward differences of step fd_step in u, from the residuals at u
 * (those gsl_f computed last when they were at u). */
static int gsl_df(const gsl_vector *u, void *params, gsl_matrix *J)
{
    fit_ctx *c = params;
    const size_t n = J->size1;
    double uu[CB_CALIBRATE_PARAMS_MAX];
    for (int j = 0; j < c->np; j++)
        uu[j] = gsl_vector_get(u, (size_t)j);
    int cached = c->cache_valid;
    for (int j = 0; j < c->np && cached; j++)
        cached = c->cache_u[j] == uu[j];
    double *f0 = malloc(n * sizeof *f0);
    if (!f0)
        return GSL_ENOMEM;
    if (cached)
        memcpy(f0, c->cache_f, n * sizeof *f0);
    else if (evaluate(c, uu, c->bench, f0, NULL) != CB_OK) {
        free(f0);
        return GSL_ENOMEM;
    }
    const double h = c->s->fd_step;
    for (int j = 0; j < c->np; j++) {
        const double keep = uu[j];
        uu[j] = keep + h;
        if (evaluate(c, uu, c->bench, c->work, NULL) != CB_OK) {
            free(f0);
            return GSL_ENOMEM;
        }
        uu[j] = keep;
        for (size_t i = 0; i < n; i++)
            gsl_matrix_set(J, i, (size_t)j, (c->work[i] - f0[i]) / h);
    }
    free(f0);
    return GSL_SUCCESS;
}

/* ---- one fit ---------------------------------------------------------------- */

typedef struct fit_out {
    int iterations;
    int converged;
    char status[64];
    double cost;
    gsl_matrix *J;      /* n x p at the solution (when asked) */
    gsl_vector *f;      /* n residuals at the solution (when asked) */
} fit_out;

/* Fit c->bench from u (in/out). keep: copy J and f into out. */
static cb_status fit_run(fit_ctx *c, double *u, int keep, fit_out *out, cb_error *err)
{
    const size_t n = 2 * c->bench->n, p = (size_t)c->np;
    memset(out, 0, sizeof *out);
    free(c->work);
    free(c->cache_f);
    c->work = malloc(n * sizeof *c->work);
    c->cache_f = malloc(n * sizeof *c->cache_f);
    c->cache_valid = 0;
    gsl_multifit_nlinear_parameters params = gsl_multifit_nlinear_default_parameters();
    params.trs = gsl_multifit_nlinear_trs_lm;
    gsl_multifit_nlinear_fdf fdf = {.f = gsl_f, .df = gsl_df, .fvv = NULL, .n = n, .p = p,
                                    .params = c};
    gsl_multifit_nlinear_workspace *w =
        c->work && c->cache_f ? gsl_multifit_nlinear_alloc(gsl_multifit_nlinear_trust, &params, n, p)
                              : NULL;
    gsl_vector *x = gsl_vector_alloc(p);
    if (!w || !x) {
        if (w)
            gsl_multifit_nlinear_free(w);
        if (x)
            gsl_vector_free(x);
        return cb_error_set(err, CB_ERR_NOMEM, "out of memory");
    }
    for (size_t j = 0; j < p; j++)
        gsl_vector_set(x, j, u[j]);
    int info = 0;
    int rc = gsl_multifit_nlinear_init(x, &fdf, w);
    if (rc == GSL_SUCCESS)
        rc = gsl_multifit_nlinear_driver((size_t)c->s->max_iterations, c->s->xtol, c->s->gtol,
                                         c->s->ftol, NULL, NULL, &info, w);
    gsl_vector_free(x);
    if (c->fatal != CB_OK) {
        gsl_multifit_nlinear_free(w);
        if (err)
            *err = c->fatal_err;
        return c->fatal;
    }
    out->iterations = (int)gsl_multifit_nlinear_niter(w);
    if (rc == GSL_SUCCESS) {
        out->converged = 1;
        snprintf(out->status, sizeof out->status, "%s",
                 info == 1 ? "converged (small step)" :
                 info == 2 ? "converged (small gradient)" : "converged (small cost change)");
    } else if (rc == GSL_EMAXITER) {
        snprintf(out->status, sizeof out->status, "iteration limit");
    } else if (rc == GSL_ENOPROG) {
        snprintf(out->status, sizeof out->status, "no progress");
    } else {
        snprintf(out->status, sizeof out->status, "stopped: %.40s", gsl_strerror(rc));
    }
    const gsl_vector *xs = gsl_multifit_nlinear_position(w);
    const gsl_vector *fs = gsl_multifit_nlinear_residual(w);
    for (size_t j = 0; j < p; j++)
        u[j] = gsl_vector_get(xs, j);
    double cost = 0.0;
    for (size_t i = 0; i < n; i++)
        cost += gsl_vector_get(fs, i) * gsl_vector_get(fs, i);
    out->cost = cost;
    if (keep) {
        out->J = gsl_matrix_alloc(n, p);
        out->f = gsl_vector_alloc(n);
        if (!out->J || !out->f) {
            gsl_multifit_nlinear_free(w);
            return cb_error_set(err, CB_ERR_NOMEM, "out of memory");
        }
        gsl_matrix_memcpy(out->J, gsl_multifit_nlinear_jac(w));
        gsl_vector_memcpy(out->f, fs);
    }
    gsl_multifit_nlinear_free(w);
    return CB_OK;
}

static void fit_out_free(fit_out *o)
{
    if (o->J)
        gsl_matrix_free(o->J);
    if (o->f)
        gsl_vector_free(o->f);
    o->J = NULL;
    o->f = NULL;
}

/* ---- leave-one-out -------------------------------------------------------- */

/* One Gauss-Newton step without point k (rows 2k, 2k+1): the predicted
 * residuals of point k into rk[2]. 0 when the reduced J^T J is singular. */
static int one_step(const gsl_matrix *J, const gsl_vector *f, size_t k, double rk[2])
{
    const size_t n = J->size1, p = J->size2;
    gsl_matrix *A = gsl_matrix_calloc(p, p);
    gsl_vector *g = gsl_vector_calloc(p), *du = gsl_vector_alloc(p);
    gsl_permutation *perm = gsl_permutation_alloc(p);
    int ok = A && g && du && perm;
    for (size_t i = 0; ok && i < n; i++) {
        if (i / 2 == k)
            continue;
        for (size_t a = 0; a < p; a++) {
            const double ja = gsl_matrix_get(J, i, a);
            *gsl_vector_ptr(g, a) -= ja * gsl_vector_get(f, i);
            for (size_t b = 0; b < p; b++)
                *gsl_matrix_ptr(A, a, b) += ja * gsl_matrix_get(J, i, b);
        }
    }
    int sign;
    if (ok)
        ok = gsl_linalg_LU_decomp(A, perm, &sign) == GSL_SUCCESS &&
             gsl_linalg_LU_solve(A, perm, g, du) == GSL_SUCCESS;
    for (size_t a = 0; ok && a < p; a++)
        ok = isfinite(gsl_vector_get(du, a));
    for (int r = 0; ok && r < 2; r++) {
        double v = gsl_vector_get(f, 2 * k + (size_t)r);
        for (size_t a = 0; a < p; a++)
            v += gsl_matrix_get(J, 2 * k + (size_t)r, a) * gsl_vector_get(du, a);
        rk[r] = v;
    }
    if (A)
        gsl_matrix_free(A);
    if (g)
        gsl_vector_free(g);
    if (du)
        gsl_vector_free(du);
    if (perm)
        gsl_permutation_free(perm);
    return ok;
}

static cb_status loo_run(fit_ctx *c, const cb_bench *fitb, const double *ustar, const fit_out *fo,
                         cb_calibrate *r, cb_error *err)
{
    const size_t n = fitb->n;
    r->loo = calloc(n, sizeof *r->loo);
    if (!r->loo)
        return cb_error_set(err, CB_ERR_NOMEM, "out of memory");
    r->nloo = (int)n;
    cb_bench sub = *fitb;
    sub.points = malloc(n * sizeof *sub.points);
    sub.nskipped = 0;
    sub.skipped = NULL;
    if (!sub.points)
        return cb_error_set(err, CB_ERR_NOMEM, "out of memory");
    double *pe = malloc(2 * n * sizeof *pe);
    if (!pe) {
        free(sub.points);
        return cb_error_set(err, CB_ERR_NOMEM, "out of memory");
    }
    cb_status st = CB_OK;
    for (size_t k = 0; k < n && st == CB_OK; k++) {
        cb_calibrate_loo *o = &r->loo[k];
        const cb_bench_point *pt = &fitb->points[k];
        o->line = pt->line;
        o->p1 = pt->p1;
        o->q1 = pt->q1;
        o->p2 = pt->p2;
        o->q2 = pt->q2;
        o->pressure_error_pct = 100.0 * gsl_vector_get(fo->f, 2 * k);
        o->flow_error_pct = 100.0 * gsl_vector_get(fo->f, 2 * k + 1);
        o->loo_pressure_error_pct = o->loo_flow_error_pct = NAN;
        double rk[2];
        if (r->loo_mode == CB_CALIBRATE_LOO_LINEAR) {
            if (one_step(fo->J, fo->f, k, rk)) {
                o->loo_pressure_error_pct = 100.0 * rk[0];
                o->loo_flow_error_pct = 100.0 * rk[1];
            }
        } else {
            sub.n = 0;
            for (size_t i = 0; i < n; i++)
                if (i != k)
                    sub.points[sub.n++] = fitb->points[i];
            double u[CB_CALIBRATE_PARAMS_MAX];
            memcpy(u, ustar, (size_t)c->np * sizeof *u);
            c->bench = &sub;
            fit_out lo;
            st = fit_run(c, u, 0, &lo, err);
            if (st != CB_OK)
                break;
            o->iterations = lo.iterations;
            /* predict point k with the parameters fitted without it */
            cb_bench one = *fitb;
            one.points = &fitb->points[k];
            one.n = 1;
            one.nskipped = 0;
            one.skipped = NULL;
            st = evaluate(c, u, &one, rk, NULL);
            if (st != CB_OK) {
                if (err)
                    *err = c->fatal_err;
                break;
            }
            if (!(rk[0] == PENALTY && rk[1] == PENALTY)) {
                o->loo_pressure_error_pct = 100.0 * rk[0];
                o->loo_flow_error_pct = 100.0 * rk[1];
            }
        }
        pe[k] = o->loo_pressure_error_pct;
        pe[n + k] = o->loo_flow_error_pct;
    }
    c->bench = fitb;
    if (st == CB_OK) {
        cb_compare_stats_compute(pe, n, &r->loo_pressure);
        cb_compare_stats_compute(pe + n, n, &r->loo_flow);
    }
    free(pe);
    free(sub.points);
    return st;
}

/* ---- the study ------------------------------------------------------------ */

static void table1_set(cb_calibrate_table1 *t, const char *stage, const char *q,
                       const cb_compare_stats *s)
{
    snprintf(t->stage, sizeof t->stage, "%s", stage);
    snprintf(t->quantity, sizeof t->quantity, "%s", q);
    t->stats = *s;
}

static cb_status check_settings(const cb_calibrate_settings *s, cb_error *err)
{
    if (!s->bench && (!s->measured || !s->measured[0]))
        return cb_error_set_param(err, CB_ERR_INPUT, "calibrate.measured",
                                  "calibrate.measured: no bench file given");
    if (!(s->step > 0.0 && s->step <= 10.0 * CB_DEG))
        return cb_error_set_range(err, CB_ERR_RANGE, "calibrate.step_deg", s->step / CB_DEG, 0.0, 10.0,
                                  "calibrate.step_deg %g is out of range (0, 10]", s->step / CB_DEG);
    if (s->max_iterations < 1 || s->max_iterations > 100000)
        return cb_error_set_range(err, CB_ERR_RANGE, "calibrate.max_iterations", s->max_iterations,
                                  1, 100000, "calibrate.max_iterations %d is out of range [1, 100000]",
                                  s->max_iterations);
    if (!(s->fd_step > 0.0 && s->fd_step <= 0.5))
        return cb_error_set_range(err, CB_ERR_RANGE, "calibrate.fd_step", s->fd_step, 0.0, 0.5,
                                  "calibrate.fd_step %g is out of range (0, 0.5]", s->fd_step);
    if (!(s->xtol >= 0.0 && s->gtol >= 0.0 && s->ftol >= 0.0))
        return cb_error_set(err, CB_ERR_RANGE, "calibrate: tolerances must be >= 0");
    if (!cb_calibrate_loo_name(s->loo))
        return cb_error_set_value(err, CB_ERR_RANGE, "calibrate.loo", s->loo,
                                  "calibrate.loo %d: not refit, linear or none", s->loo);
    return CB_OK;
}

cb_status cb_calibrate_run(const cb_design *d, const cb_calibrate_settings *s, cb_calibrate *r,
                           cb_error *err)
{
    memset(r, 0, sizeof *r);
    cb_status st = check_settings(s, err);
    if (st != CB_OK)
        return st;
    fit_param fp[CB_CALIBRATE_PARAMS_MAX];
    double x0[CB_CALIBRATE_PARAMS_MAX], u[CB_CALIBRATE_PARAMS_MAX];
    char units[CB_CALIBRATE_PARAMS_MAX][32];
    int np;
    if ((st = parse_fit(d, s->fit, fp, x0, units, &np, err)) != CB_OK)
        return st;
    cb_model *m;
    if ((st = cb_model_create(d, s->step, &m, err)) != CB_OK)
        return st;
    cb_bench own;
    memset(&own, 0, sizeof own);
    const cb_bench *bench = s->bench;
    if (!bench) {
        if ((st = cb_bench_load(m, s->measured, s->skip_bad, &own, err)) != CB_OK) {
            cb_model_free(m);
            return st;
        }
        bench = &own;
    }
    st = cb_compare_run_threads(m, bench, s->losses, s->threads, NULL, NULL, &r->before, err);
    cb_model_free(m);
    if (st != CB_OK) {
        cb_bench_free(&own);
        return st;
    }
    snprintf(r->measured, sizeof r->measured, "%s", s->bench ? (s->measured ? s->measured : "")
                                                              : bench->path);
    snprintf(r->before.measured, sizeof r->before.measured, "%s", r->measured);
    snprintf(r->design_name, sizeof r->design_name, "%s", d->name);
    /* the points of the fit: those the comparison counts at the start */
    cb_bench fitb = *bench;
    fitb.nskipped = 0;
    fitb.skipped = NULL;
    fitb.n = 0;
    fitb.points = malloc(bench->n * sizeof *fitb.points);
    r->params = calloc((size_t)np, sizeof *r->params);
    r->corr = calloc((size_t)(np * np), sizeof *r->corr);
    r->table1 = calloc(4, sizeof *r->table1);
    gsl_matrix *cov = gsl_matrix_alloc((size_t)np, (size_t)np);
    fit_ctx c = {.base = d, .s = s, .fp = fp, .np = np, .bench = &fitb, .fatal = CB_OK};
    c.cache_u = malloc(CB_CALIBRATE_PARAMS_MAX * sizeof *c.cache_u);
    fit_out fo;
    memset(&fo, 0, sizeof fo);
    if (!fitb.points || !r->params || !r->corr || !r->table1 || !cov || !c.cache_u) {
        st = cb_error_set(err, CB_ERR_NOMEM, "out of memory");
        goto done;
    }
    for (size_t i = 0; i < bench->n; i++)
        if (r->before.points[i].included)
            fitb.points[fitb.n++] = bench->points[i];
    if (fitb.n < (size_t)np + 1) {
        st = cb_error_set_range(err, CB_ERR_RANGE, "calibrate.measured", (double)fitb.n, np + 1,
                                INFINITY,
                                "calibrate: %zu bench point%s the model operates at (of %zu) for %d "
                                "parameter%s: at least %d needed (one more than the parameters)",
                                fitb.n, fitb.n == 1 ? "" : "s", bench->n, np, np == 1 ? "" : "s",
                                np + 1);
        goto done;
    }
    r->nparams = np;
    r->ncorr = np * np;
    r->npoints = (int)fitb.n;
    r->nresiduals = 2 * r->npoints;
    r->loo_mode = s->loo;
    r->cost_before = 0.0;
    for (size_t i = 0; i < bench->n; i++)
        if (r->before.points[i].included) {
            const double a = r->before.points[i].pressure_error_pct / 100.0;
            const double b = r->before.points[i].flow_error_pct / 100.0;
            r->cost_before += a * a + b * b;
        }
    for (int j = 0; j < np; j++)
        u[j] = to_u(&fp[j], x0[j]);
    if ((st = fit_run(&c, u, 1, &fo, err)) != CB_OK)
        goto done;
    r->iterations = fo.iterations;
    r->converged = fo.converged;
    snprintf(r->status, sizeof r->status, "%s", fo.status);
    r->cost_after = fo.cost;
    r->rms_before_pct = 100.0 * sqrt(r->cost_before / r->nresiduals);
    r->rms_after_pct = 100.0 * sqrt(r->cost_after / r->nresiduals);
    const int dof = r->nresiduals - np;
    const double var = r->cost_after / dof;
    r->sigma_pct = 100.0 * sqrt(var);
    /* covariance in u, then in the parameters by dx/du */
    const int covar_ok = gsl_multifit_nlinear_covar(fo.J, COVAR_EPSREL, cov) == GSL_SUCCESS;
    for (int j = 0; j < np; j++) {
        cb_calibrate_param *p = &r->params[j];
        memcpy(p->name, fp[j].name, sizeof p->name);
        snprintf(p->unit, sizeof p->unit, "%s", units[j]);
        p->initial = x0[j];
        p->value = to_value(&fp[j], u[j]);
        p->min = fp[j].min;
        p->max = fp[j].max;
        const double sj = (p->value - p->min) / (p->max - p->min);
        p->at_bound = sj < BOUND_MARGIN || sj > 1.0 - BOUND_MARGIN;
        const double cjj = covar_ok ? gsl_matrix_get(cov, (size_t)j, (size_t)j) : NAN;
        p->std_error = cjj > 0.0 && isfinite(cjj) ? slope(&fp[j], u[j]) * sqrt(cjj * var) : NAN;
    }
    for (int j = 0; j < np; j++)
        for (int k = 0; k < np; k++) {
            cb_calibrate_corr *e = &r->corr[j * np + k];
            memcpy(e->a, fp[j].name, sizeof e->a);
            memcpy(e->b, fp[k].name, sizeof e->b);
            const double cjj = covar_ok ? gsl_matrix_get(cov, (size_t)j, (size_t)j) : NAN;
            const double ckk = covar_ok ? gsl_matrix_get(cov, (size_t)k, (size_t)k) : NAN;
            const double cjk = covar_ok ? gsl_matrix_get(cov, (size_t)j, (size_t)k) : NAN;
            e->r = cjj > 0.0 && ckk > 0.0 && isfinite(cjk) ? (j == k ? 1.0 : cjk / sqrt(cjj * ckk))
                                                           : NAN;
        }
    /* the calibrated design and its comparison over the whole bench */
    if ((st = design_at(&c, u, &r->design, err)) != CB_OK)
        goto done;
    if ((st = cb_model_create(&r->design, s->step, &m, err)) != CB_OK)
        goto done;
    st = cb_compare_run_threads(m, bench, s->losses, s->threads, NULL, NULL, &r->after, err);
    cb_model_free(m);
    if (st != CB_OK)
        goto done;
    snprintf(r->after.measured, sizeof r->after.measured, "%s", r->measured);
    r->ntable1 = 4;
    table1_set(&r->table1[0], "before", "pressure", &r->before.pressure);
    table1_set(&r->table1[1], "before", "flow", &r->before.flow);
    table1_set(&r->table1[2], "after", "pressure", &r->after.pressure);
    table1_set(&r->table1[3], "after", "flow", &r->after.flow);
    if (s->loo != CB_CALIBRATE_LOO_NONE)
        st = loo_run(&c, &fitb, u, &fo, r, err);
    if (s->loo == CB_CALIBRATE_LOO_NONE) {
        r->loo_pressure.min = r->loo_pressure.max = r->loo_pressure.mean = NAN;
        r->loo_flow = r->loo_pressure;
    }
    r->evaluations = c.evaluations;
done:
    fit_out_free(&fo);
    if (cov)
        gsl_matrix_free(cov);
    free(c.cache_u);
    free(c.cache_f);
    free(c.work);
    free(fitb.points);
    cb_bench_free(&own);
    if (st != CB_OK)
        cb_calibrate_free(r);
    return st;
}
