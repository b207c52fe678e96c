/* camboost: friction-coefficient sub-model (see camboost/friction.h).
 *
 * Stribeck curves in S = mu V / p* [paper §3.3.2, eq. 9]: a parametric law
 * [Armstrong-Helouvry] and a tabulated law with Steffen's monotone
 * interpolation [M. Steffen, A&A 239, 443 (1990)], gathered in families
 * indexed by the load p*, and the reader of a family from a CSV file.
 * Evaluation is pure and allocates nothing; nothing here prints. */
#include "camboost/friction.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "csv.h"
#include "friction_impl.h"

/* ---------------------------------------------------------------------
 * Helpers
 * --------------------------------------------------------------------- */

/* Shortest %g form of v that reads back as v (so messages show "0.1", not
 * "0.10000000000000001", and "10", not "1e+01", yet never hide a difference
 * such as 1.0000001). */
static const char *fmt_num(char buf[32], double v)
{
    char cand[32];
    snprintf(buf, 32, "%.17g", v); /* NaN: "nan" */
    for (int prec = 1; prec <= 17; ++prec) {
        snprintf(cand, sizeof cand, "%.*g", prec, v);
        if (strtod(cand, NULL) == v && strlen(cand) < strlen(buf))
            memcpy(buf, cand, sizeof cand);
    }
    return buf;
}

static int in_unit_interval(double v) { return v >= 0.0 && v <= 1.0; }

/* ---------------------------------------------------------------------
 * Parametric law
 * --------------------------------------------------------------------- */

/* x^delta; the common shapes delta = 0.5 and 1 avoid pow(), which is the
 * hot spot of a map (every piston, angle and solver pass evaluates this). */
static double stribeck_power(double x, double delta)
{
    if (delta == 0.5)
        return sqrt(x);
    if (delta == 1.0)
        return x;
    return pow(x, delta);
}

static double parametric_eval(const void *data, double s)
{
    const cb_stribeck_params *p = data;
    s = fabs(s);
    if (isnan(s))
        return NAN;
    /* mu_c + (mu_s - mu_c) exp(-(S/S_s)^delta) + k S */
    double mu = p->mu_coulomb + (p->mu_static - p->mu_coulomb) *
                                    exp(-stribeck_power(s / p->s_stribeck, p->delta));
    if (p->k_viscous != 0.0) /* k = 0 with S = inf must not give 0 * inf */
        mu += p->k_viscous * s;
    return mu;
}

static const cb_friction_law_type parametric_type = {"parametric",
                                                     parametric_eval};
const cb_friction_law_type *const cb_friction_parametric = &parametric_type;

cb_status cb_friction_curve_parametric(cb_friction_curve *c,
                                       const cb_stribeck_params *p,
                                       cb_error *err)
{
    char b[32];
    if (!c || !p)
        return cb_error_set(err, CB_ERR_INPUT,
                            "friction parametric: NULL curve or parameters");
    if (!in_unit_interval(p->mu_coulomb))
        return cb_error_set(err, CB_ERR_RANGE,
                            "friction parametric: mu_coulomb %s must be in "
                            "[0, 1]",
                            fmt_num(b, p->mu_coulomb));
    if (!in_unit_interval(p->mu_static))
        return cb_error_set(err, CB_ERR_RANGE,
                            "friction parametric: mu_static %s must be in "
                            "[0, 1]",
                            fmt_num(b, p->mu_static));
    if (!(p->s_stribeck > 0.0 && isfinite(p->s_stribeck)))
        return cb_error_set(err, CB_ERR_RANGE,
                            "friction parametric: s_stribeck %s must be "
                            "finite and > 0",
                            fmt_num(b, p->s_stribeck));
    if (!(p->delta > 0.0 && isfinite(p->delta)))
        return cb_error_set(err, CB_ERR_RANGE,
                            "friction parametric: delta %s must be finite "
                            "and > 0",
                            fmt_num(b, p->delta));
    if (!(p->k_viscous >= 0.0 && isfinite(p->k_viscous)))
        return cb_error_set(err, CB_ERR_RANGE,
                            "friction parametric: k_viscous %s must be "
                            "finite and >= 0",
                            fmt_num(b, p->k_viscous));
    cb_friction_curve out;
    memset(&out, 0, sizeof out);
    out.type = cb_friction_parametric;
    out.data.parametric = *p;
    *c = out;
    return CB_OK;
}

/* ---------------------------------------------------------------------
 * Tabulated law: Steffen (1990) monotone cubic Hermite in x = log10(S)
 *
 * Why not GSL's gsl_interp_steffen (which gives the same values: the test
 * table_matches_gsl_steffen_on_random_data compares them): a gsl_interp is
 * a heap object (gsl_interp_alloc/init/free) that keeps only the
 * coefficients and needs the caller's x and y arrays at every evaluation,
 * while a cb_friction_curve is a public plain value -- copied with `=`,
 * valid zero-initialised, built on the stack by the CSV reader, embedded by
 * value in cb_friction_family and in the model shared by the solver's
 * threads. Wrapping GSL would make every curve and family an owned
 * resource with create/free and deep copies, for the 20 lines below. GSL's
 * Steffen also needs at least 3 points, and a table here may have 1
 * (constant) or 2 (linear). The price, measured (20 points, random S,
 * log10 included): GSL's gsl_interp_eval takes ~24 ns a call and this code
 * 30-33 ns (each interval's cubic precomputed, as GSL does); a point
 * whose design supplies both curve files makes ~4000
 * evaluations, so ~30 us of its ~0.5 ms. The default curves are parametric
 * and do not pay it.
 * --------------------------------------------------------------------- */

static double table_eval(const void *data, double s)
{
    const cb_friction_table_data *t = data;
    const size_t n = t->n;
    if (isnan(s) || n == 0)
        return NAN;
    if (n == 1 || !(s > 0.0))
        return t->mu[0];
    const double x = log10(s);
    if (x <= t->log_s[0])
        return t->mu[0];
    if (x >= t->log_s[n - 1])
        return t->mu[n - 1];

    /* interval i with log_s[i] <= x < log_s[i+1] */
    size_t lo = 0, hi = n - 1;
    while (hi - lo > 1) {
        size_t mid = lo + (hi - lo) / 2;
        if (t->log_s[mid] <= x)
            lo = mid;
        else
            hi = mid;
    }
    const size_t i = lo;
    const double dx = x - t->log_s[i];
    const double y0 = t->mu[i], y1 = t->mu[i + 1];
    /* Cubic Hermite, coefficients precomputed (as GSL does) so that an
     * evaluation has no division */
    double y = y0 + dx * (t->slope[i] + dx * (t->c2[i] + dx * t->c3[i]));
    /* Steffen's slopes make each cubic monotone between y0 and y1; the clamp
     * only removes rounding (an ulp) so "never overshoots" holds exactly. */
    const double ymin = y0 < y1 ? y0 : y1, ymax = y0 < y1 ? y1 : y0;
    if (y < ymin)
        y = ymin;
    if (y > ymax)
        y = ymax;
    return y;
}

static const cb_friction_law_type table_type = {"table", table_eval};
const cb_friction_law_type *const cb_friction_table = &table_type;

/* Steffen's slopes [M. Steffen, A&A 239, 443 (1990)]: at an interior point,
 * with secants s_{i-1}, s_i over widths h_{i-1}, h_i and the parabola slope
 * p_i = (s_{i-1} h_i + s_i h_{i-1}) / (h_{i-1} + h_i),
 *     y'_i = (sign s_{i-1} + sign s_i) * min(|s_{i-1}|, |s_i|, |p_i| / 2),
 * i.e. 0 at a local extremum of the data and never more than twice the
 * smaller secant, which keeps every interval's cubic monotone.  End slopes:
 * the adjacent secant (the paper's simplest boundary choice; GSL's
 * gsl_interp_steffen makes the same one, which tests/test_friction.c
 * checks value for value). */
static void steffen_coefficients(cb_friction_table_data *t)
{
    const size_t n = t->n;
    if (n < 2) {
        t->slope[0] = t->c2[0] = t->c3[0] = 0.0;
        return;
    }
    double sec_prev = (t->mu[1] - t->mu[0]) / (t->log_s[1] - t->log_s[0]);
    double h_prev = t->log_s[1] - t->log_s[0];
    t->slope[0] = sec_prev;
    for (size_t i = 1; i + 1 < n; ++i) {
        const double h = t->log_s[i + 1] - t->log_s[i];
        const double sec = (t->mu[i + 1] - t->mu[i]) / h;
        const double p = (sec_prev * h + sec * h_prev) / (h_prev + h);
        double m = fabs(sec_prev);
        if (fabs(sec) < m)
            m = fabs(sec);
        if (0.5 * fabs(p) < m)
            m = 0.5 * fabs(p);
        t->slope[i] = (copysign(1.0, sec_prev) + copysign(1.0, sec)) * m;
        sec_prev = sec;
        h_prev = h;
    }
    t->slope[n - 1] = sec_prev;
    /* the cubic of each interval, y0 + dx (y'_0 + dx (c2 + dx c3)), with
     * GSL's arithmetic (steffen.c) */
    for (size_t i = 0; i + 1 < n; ++i) {
        const double h = t->log_s[i + 1] - t->log_s[i];
        const double sec = (t->mu[i + 1] - t->mu[i]) / h;
        t->c3[i] = (t->slope[i] + t->slope[i + 1] - 2.0 * sec) / h / h;
        t->c2[i] = (3.0 * sec - 2.0 * t->slope[i] - t->slope[i + 1]) / h;
    }
}

cb_status cb_friction_curve_table(cb_friction_curve *c, const double *s,
                                  const double *mu, size_t n, cb_error *err)
{
    char b1[32], b2[32];
    if (!c || !s || !mu)
        return cb_error_set(err, CB_ERR_INPUT,
                            "friction table: NULL curve or point arrays");
    if (n < 1 || n > CB_FRICTION_TABLE_MAX)
        return cb_error_set(err, CB_ERR_RANGE,
                            "friction table: n %zu points must be in [1, %d]",
                            n, CB_FRICTION_TABLE_MAX);
    cb_friction_curve out;
    memset(&out, 0, sizeof out);
    out.type = cb_friction_table;
    cb_friction_table_data *t = &out.data.table;
    t->n = n;
    for (size_t i = 0; i < n; ++i) {
        if (!(s[i] > 0.0 && isfinite(s[i])))
            return cb_error_set(err, CB_ERR_RANGE,
                                "friction table: s[%zu] %s must be finite "
                                "and > 0",
                                i, fmt_num(b1, s[i]));
        if (!in_unit_interval(mu[i]))
            return cb_error_set(err, CB_ERR_RANGE,
                                "friction table: cof[%zu] %s must be in "
                                "[0, 1]",
                                i, fmt_num(b1, mu[i]));
        t->log_s[i] = log10(s[i]);
        t->mu[i] = mu[i];
        if (i > 0 && !(s[i] > s[i - 1] && t->log_s[i] > t->log_s[i - 1]))
            return cb_error_set(err, CB_ERR_RANGE,
                                "friction table: s[%zu] %s must be > "
                                "s[%zu] %s (strictly increasing, also in "
                                "log10)",
                                i, fmt_num(b1, s[i]), i - 1,
                                fmt_num(b2, s[i - 1]));
    }
    steffen_coefficients(t);
    *c = out;
    return CB_OK;
}

/* ---------------------------------------------------------------------
 * Law registry, curve evaluation
 * --------------------------------------------------------------------- */

const cb_friction_law_type *const cb_friction_law_types[] = {
    &parametric_type, &table_type, NULL};

const cb_friction_law_type *cb_friction_law_find(const char *name)
{
    if (!name)
        return NULL;
    for (size_t i = 0; cb_friction_law_types[i]; ++i)
        if (strcmp(cb_friction_law_types[i]->name, name) == 0)
            return cb_friction_law_types[i];
    return NULL;
}

double cb_friction_curve_eval(const cb_friction_curve *c, double s)
{
    if (!c || !c->type)
        return NAN;
    return c->type->eval(&c->data, s);
}

/* ---------------------------------------------------------------------
 * Families
 * --------------------------------------------------------------------- */

void cb_friction_family_clear(cb_friction_family *f)
{
    if (f)
        f->n = 0;
}

cb_status cb_friction_family_add(cb_friction_family *f, double p_star_pa,
                                 const cb_friction_curve *c, cb_error *err)
{
    char b[32];
    if (!f || !c)
        return cb_error_set(err, CB_ERR_INPUT,
                            "friction family: NULL family or curve");
    if (!c->type)
        return cb_error_set(err, CB_ERR_INPUT,
                            "friction family: curve is not initialised");
    if (!(p_star_pa > 0.0 && isfinite(p_star_pa)))
        return cb_error_set(err, CB_ERR_RANGE,
                            "friction family: p_star_pa %s must be finite "
                            "and > 0",
                            fmt_num(b, p_star_pa));
    if (f->n >= CB_FRICTION_FAMILY_MAX)
        return cb_error_set(err, CB_ERR_RANGE,
                            "friction family: cannot add p_star_pa %s, "
                            "already %zu curves (capacity %d)",
                            fmt_num(b, p_star_pa), f->n,
                            CB_FRICTION_FAMILY_MAX);
    size_t pos = 0;
    while (pos < f->n && f->p_star_pa[pos] < p_star_pa)
        ++pos;
    if (pos < f->n && f->p_star_pa[pos] == p_star_pa)
        return cb_error_set(err, CB_ERR_RANGE,
                            "friction family: p_star_pa %s already has a "
                            "curve (nodes must be distinct)",
                            fmt_num(b, p_star_pa));
    const cb_friction_curve copy = *c; /* c may alias a node being moved */
    for (size_t i = f->n; i > pos; --i) {
        f->p_star_pa[i] = f->p_star_pa[i - 1];
        f->curve[i] = f->curve[i - 1];
    }
    f->p_star_pa[pos] = p_star_pa;
    f->curve[pos] = copy;
    f->n++;
    return CB_OK;
}

double cb_friction_family_eval(const cb_friction_family *f, double s,
                               double p_star_pa)
{
    if (!f || f->n == 0 || f->n > CB_FRICTION_FAMILY_MAX || isnan(s) ||
        isnan(p_star_pa))
        return NAN;
    const size_t n = f->n;
    if (n == 1 || !(p_star_pa > f->p_star_pa[0]))
        return cb_friction_curve_eval(&f->curve[0], s);
    if (p_star_pa >= f->p_star_pa[n - 1])
        return cb_friction_curve_eval(&f->curve[n - 1], s);
    size_t k = 0; /* p_k <= p* < p_{k+1} */
    while (k + 2 < n && f->p_star_pa[k + 1] <= p_star_pa)
        ++k;
    const cb_friction_curve *c0 = &f->curve[k], *c1 = &f->curve[k + 1];
    if (p_star_pa == f->p_star_pa[k])
        return cb_friction_curve_eval(c0, s);
    double mu0, mu1;
    if (c0->type == cb_friction_parametric && c1->type == cb_friction_parametric &&
        c0->data.parametric.s_stribeck == c1->data.parametric.s_stribeck &&
        c0->data.parametric.delta == c1->data.parametric.delta) {
        /* two parametric curves with the same transition (the default
         * roller/bushing family): their exp term is the same number, so
         * it is evaluated once -- the same values, bit for bit, at half
         * the cost of the hot spot of a map */
        const cb_stribeck_params *a = &c0->data.parametric, *b = &c1->data.parametric;
        const double as = fabs(s);
        const double e = exp(-stribeck_power(as / a->s_stribeck, a->delta));
        mu0 = a->mu_coulomb + (a->mu_static - a->mu_coulomb) * e;
        if (a->k_viscous != 0.0)
            mu0 += a->k_viscous * as;
        mu1 = b->mu_coulomb + (b->mu_static - b->mu_coulomb) * e;
        if (b->k_viscous != 0.0)
            mu1 += b->k_viscous * as;
    } else {
        mu0 = cb_friction_curve_eval(c0, s);
        mu1 = cb_friction_curve_eval(c1, s);
    }
    /* linear in log10(p*) */
    const double w = log(p_star_pa / f->p_star_pa[k]) /
                     log(f->p_star_pa[k + 1] / f->p_star_pa[k]);
    return mu0 + w * (mu1 - mu0);
}

void friction_prep_init(friction_prep *p, const cb_friction_family *f)
{
    memset(p, 0, sizeof *p);
    if (!f || f->n == 0 || f->n > CB_FRICTION_FAMILY_MAX)
        return;
    const size_t n = f->n;
    for (size_t i = 0; i < n; i++) {
        const cb_friction_curve *c = &f->curve[i];
        if (c->type != cb_friction_parametric ||
            c->data.parametric.s_stribeck != f->curve[0].data.parametric.s_stribeck ||
            c->data.parametric.delta != f->curve[0].data.parametric.delta)
            return;
    }
    p->n = n;
    p->inv_s_stribeck = 1.0 / f->curve[0].data.parametric.s_stribeck;
    p->delta = f->curve[0].data.parametric.delta;
    for (size_t i = 0; i < n; i++) {
        const cb_stribeck_params *c = &f->curve[i].data.parametric;
        p->p_star[i] = f->p_star_pa[i];
        p->log_p[i] = log(f->p_star_pa[i]);
        p->inv_log_step[i] = i + 1 < n ? 1.0 / log(f->p_star_pa[i + 1] / f->p_star_pa[i]) : 0.0;
        p->mu_c[i] = c->mu_coulomb;
        p->amp[i] = c->mu_static - c->mu_coulomb;
        p->k[i] = c->k_viscous;
    }
    p->fast = 1;
}

double cb_friction_sommerfeld(double mu_pas, double speed_ms, double p_star_pa)
{
    if (isnan(mu_pas) || isnan(speed_ms) || isnan(p_star_pa))
        return NAN;
    const double p = p_star_pa > CB_FRICTION_P_STAR_FLOOR_PA
                         ? p_star_pa
                         : CB_FRICTION_P_STAR_FLOOR_PA;
    return mu_pas * fabs(speed_ms) / p;
}

/* ---------------------------------------------------------------------
 * Defaults (values and reasoning in camboost/friction.h)
 * --------------------------------------------------------------------- */

void cb_friction_default_roller_bushing(cb_friction_family *f)
{
    if (!f)
        return;
    static const double p_star[CB_FRICTION_RB_COUNT] = {
        CB_FRICTION_RB_P_STAR_PA_0, CB_FRICTION_RB_P_STAR_PA_1,
        CB_FRICTION_RB_P_STAR_PA_2};
    static const double mu_s[CB_FRICTION_RB_COUNT] = {
        CB_FRICTION_RB_MU_STATIC_0, CB_FRICTION_RB_MU_STATIC_1,
        CB_FRICTION_RB_MU_STATIC_2};
    static const double mu_c[CB_FRICTION_RB_COUNT] = {
        CB_FRICTION_RB_MU_COULOMB_0, CB_FRICTION_RB_MU_COULOMB_1,
        CB_FRICTION_RB_MU_COULOMB_2};
    f->n = 0;
    for (size_t i = 0; i < CB_FRICTION_RB_COUNT; ++i) {
        const cb_stribeck_params p = {mu_c[i], mu_s[i],
                                      CB_FRICTION_RB_S_STRIBECK,
                                      CB_FRICTION_RB_DELTA,
                                      CB_FRICTION_RB_K_VISCOUS};
        cb_friction_curve c;
        /* constants are valid (checked by tests/test_friction.c) */
        (void)cb_friction_curve_parametric(&c, &p, NULL);
        (void)cb_friction_family_add(f, p_star[i], &c, NULL);
    }
}

void cb_friction_default_piston_bore(cb_friction_family *f)
{
    if (!f)
        return;
    const cb_stribeck_params p = {
        CB_FRICTION_PB_MU_COULOMB, CB_FRICTION_PB_MU_STATIC,
        CB_FRICTION_PB_S_STRIBECK, CB_FRICTION_PB_DELTA,
        CB_FRICTION_PB_K_VISCOUS};
    cb_friction_curve c;
    f->n = 0;
    (void)cb_friction_curve_parametric(&c, &p, NULL);
    (void)cb_friction_family_add(f, CB_FRICTION_PB_P_STAR_PA, &c, NULL);
}

/* ---------------------------------------------------------------------
 * CSV reader (the library's one CSV reader, src/csv.h, for the syntax; the
 * family's rules here)
 * --------------------------------------------------------------------- */

/* The group being read (one p* value, consecutive rows). */
typedef struct csv_group {
    double p_star_mpa;
    size_t first_line;
    size_t n;
    double s[CB_FRICTION_TABLE_MAX];
    double cof[CB_FRICTION_TABLE_MAX];
} csv_group;

static cb_status flush_group(const csv_group *g, const char *path,
                             cb_friction_family *fam, cb_error *err)
{
    cb_friction_curve c;
    cb_error e;
    cb_error_clear(&e);
    cb_status st = cb_friction_curve_table(&c, g->s, g->cof, g->n, &e);
    if (st == CB_OK)
        st = cb_friction_family_add(fam, g->p_star_mpa * 1.0e6, &c, &e);
    if (st != CB_OK)
        return cb_error_set(err, st, "%s:%zu: %s", path, g->first_line,
                            e.message);
    return CB_OK;
}

/* The rows of a read table into a family (checked row by row, so that the
 * message names the first offending line). */
static cb_status family_from_rows(const cb_csv_table *t, const char *path,
                                  cb_friction_family *out, cb_error *err)
{
    /* The family is built here (about 21 kB on the stack) and copied to
     * *out only when every row is good. */
    struct {
        cb_friction_family fam;
        csv_group g;
        double used_mpa[CB_FRICTION_FAMILY_MAX + 1];
        size_t used_line[CB_FRICTION_FAMILY_MAX + 1];
    } w;
    memset(&w, 0, sizeof w);
    size_t n_used = 0;
    int have_group = 0;
    char b1[32], b2[32];
    for (size_t r = 0; r < t->nrows; ++r) {
        const double *v = t->data + 3 * r;
        const size_t line = t->line[r];
        if (!(v[0] > 0.0))
            return cb_error_set(err, CB_ERR_RANGE,
                                "%s:%zu: p_star_mpa %s must be > 0", path,
                                line, fmt_num(b1, v[0]));
        if (!(v[1] > 0.0))
            return cb_error_set(err, CB_ERR_RANGE, "%s:%zu: s %s must be > 0",
                                path, line, fmt_num(b1, v[1]));
        if (!in_unit_interval(v[2]))
            return cb_error_set(err, CB_ERR_RANGE,
                                "%s:%zu: cof %s must be in [0, 1]", path, line,
                                fmt_num(b1, v[2]));

        if (!have_group || v[0] != w.g.p_star_mpa) {
            /* a new group starts: close the previous one */
            if (have_group) {
                cb_status st = flush_group(&w.g, path, &w.fam, err);
                if (st != CB_OK)
                    return st;
            }
            for (size_t u = 0; u < n_used; ++u)
                if (w.used_mpa[u] == v[0])
                    return cb_error_set(err, CB_ERR_RANGE,
                                        "%s:%zu: p_star_mpa %s already had a "
                                        "group starting at line %zu (rows "
                                        "must be grouped by p_star_mpa)",
                                        path, line, fmt_num(b1, v[0]),
                                        w.used_line[u]);
            if (n_used >= CB_FRICTION_FAMILY_MAX)
                return cb_error_set(err, CB_ERR_RANGE,
                                    "%s:%zu: p_star_mpa %s starts curve %zu, "
                                    "more than the %d a family holds",
                                    path, line, fmt_num(b1, v[0]), n_used + 1,
                                    CB_FRICTION_FAMILY_MAX);
            w.used_mpa[n_used] = v[0];
            w.used_line[n_used] = line;
            ++n_used;
            w.g.p_star_mpa = v[0];
            w.g.first_line = line;
            w.g.n = 0;
            have_group = 1;
        }

        if (w.g.n >= CB_FRICTION_TABLE_MAX)
            return cb_error_set(err, CB_ERR_RANGE,
                                "%s:%zu: p_star_mpa %s has more than %d points",
                                path, line, fmt_num(b1, v[0]),
                                CB_FRICTION_TABLE_MAX);
        if (w.g.n > 0) {
            const double prev = w.g.s[w.g.n - 1];
            if (!(v[1] > prev && log10(v[1]) > log10(prev)))
                return cb_error_set(err, CB_ERR_RANGE,
                                    "%s:%zu: s %s must be > %s of the previous "
                                    "row (strictly increasing within a group)",
                                    path, line, fmt_num(b1, v[1]),
                                    fmt_num(b2, prev));
        }
        w.g.s[w.g.n] = v[1];
        w.g.cof[w.g.n] = v[2];
        w.g.n++;
    }
    if (!have_group)
        return cb_error_set(err, CB_ERR_SYNTAX, "%s: no data rows", path);
    cb_status st = flush_group(&w.g, path, &w.fam, err);
    if (st == CB_OK)
        *out = w.fam;
    return st;
}

cb_status cb_friction_family_read_csv(const char *path, cb_friction_family *f,
                                      cb_error *err)
{
    if (!path || !f)
        return cb_error_set(err, CB_ERR_INPUT,
                            "friction csv: NULL path or family");
    static const cb_csv_column cols[3] = {
        {"p_star_mpa", 1, 0.0}, {"s", 1, 0.0}, {"cof", 1, 0.0}};
    cb_csv_table t;
    cb_status st = cb_csv_read_columns(path, cols, 3, 0, &t, err);
    if (st != CB_OK)
        return st;
    st = family_from_rows(&t, path, f, err);
    cb_csv_table_free(&t);
    return st;
}
