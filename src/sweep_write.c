/* camboost: the files and the summary of a sweep (camboost/sweep.h):
 * sweep.csv, the main effects and first-order sensitivity indices, the
 * main-effects picture, the JSON summary. Every number goes through a
 * field table: "evaluation" for the metrics, a table built here at run time
 * for the varied keys (named like the keys), and "sweep_effect" /
 * "sweep_sensitivity". */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "camboost/hdf5.h"
#include "camboost/output.h"
#include "camboost/sweep.h"
#include "fields_impl.h"
#include "output_impl.h"
#include "params.h"
#include "plot.h"
#include "sweep_impl.h"

/* ---- sweep.csv -------------------------------------------------------------------- */

typedef struct row_head {
    int index;
    double value[CB_SWEEP_KEYS_MAX];
} row_head;

/* The record: a row_head, then the evaluation at eval_offset. */
typedef struct row_table {
    cb_field fields[CB_SWEEP_KEYS_MAX + 2];
    char units[CB_SWEEP_KEYS_MAX][16];
    cb_field_table t;
    size_t eval_offset, size;
} row_table;

static void row_table_build(row_table *rt, const cb_sweep_result *r, int with_eval)
{
    memset(rt, 0, sizeof *rt);
    size_t n = 0;
    rt->fields[n++] = (cb_field)CB_F_INT(row_head, index, "index", 0,
                                         "the design's index in the sweep (0, 1, ...)");
    for (int k = 0; k < r->nkeys; k++) {
        const cb_param_def *p = cb_param_def_lookup(r->key[k], NULL);
        snprintf(rt->units[k], sizeof rt->units[k], "%s", p ? p->unit : "");
        rt->fields[n++] = (cb_field){.name = r->key[k], .unit = rt->units[k],
                                     .description = "a varied design key (its file unit)",
                                     .type = CB_FIELD_REAL,
                                     .offset = offsetof(row_head, value) + (size_t)k * sizeof(double),
                                     .scale = 1.0, .format = "%.10g"};
    }
    rt->eval_offset = (sizeof(row_head) + 15) / 16 * 16;
    rt->size = rt->eval_offset + cb_sweep_eval_size();
    if (with_eval)
        rt->fields[n++] = (cb_field){.name = "evaluation", .unit = "", .type = CB_FIELD_OBJECT,
                                     .description = "the design's evaluation",
                                     .offset = rt->eval_offset, .sub = &cb_evaluation_fields};
    rt->t = (cb_field_table){.name = "sweep", .description = "one design of a sweep",
                             .fields = rt->fields, .n = n, .record_size = rt->size};
}

static void row_fill(const row_table *rt, const cb_sweep_result *r, size_t i, unsigned char *rec)
{
    row_head h;
    memset(&h, 0, sizeof h);
    h.index = (int)i;
    memcpy(h.value, r->values + i * (size_t)r->nkeys, (size_t)r->nkeys * sizeof(double));
    memcpy(rec, &h, sizeof h);
    memcpy(rec + rt->eval_offset, r->evals + i * cb_sweep_eval_size(), cb_sweep_eval_size());
}

static cb_status write_rows(const cb_sweep_result *r, const char *dir, cb_write_report *rep,
                            cb_error *err)
{
    row_table *rt = malloc(sizeof *rt);
    if (!rt)
        return cb_error_set(err, CB_ERR_NOMEM, "sweep: out of memory");
    row_table_build(rt, r, 1);
    unsigned char *rec = malloc(rt->size);
    char path[CB_PATH_MAX + 64];
    cb_status st = rec ? cb_path_join(path, sizeof path, dir, "sweep.csv", err)
                       : cb_error_set(err, CB_ERR_NOMEM, "sweep: out of memory");
    cb_file f;
    if (st == CB_OK && (st = cb_file_open(&f, path, err)) == CB_OK) {
        st = cb_csv_write_header(f.f, &rt->t, err);
        for (size_t i = 0; st == CB_OK && i < r->n; i++) {
            row_fill(rt, r, i, rec);
            st = cb_csv_write_row(f.f, &rt->t, rec, err);
        }
        if (st == CB_OK)
            st = cb_file_commit(&f, err);
        else
            cb_file_abort(&f);
        if (st == CB_OK)
            cb_write_report_add(rep, "sweep.csv");
    }
    free(rec);
    free(rt);
    return st;
}

/* ---- main effects and sensitivity ----------------------------------------------------- */

typedef struct cb_sweep_effect {
    int status; /* 0: a mean; 1: no design of the bin has the metric */
    char key[CB_PARAM_NAME_MAX];
    char metric[48];
    int bin;
    double from, to;
    int designs;
    double mean;
} cb_sweep_effect;

typedef struct cb_sweep_sensitivity {
    int status; /* 0: an index; 1: fewer than two values or no variance */
    char key[CB_PARAM_NAME_MAX];
    char metric[48];
    int bins, designs;
    double index;
} cb_sweep_sensitivity;

static const char *defined_name(int s) { return s == 0 ? "defined" : "undefined"; }

static const cb_field effect_rows[] = {
    CB_F_TEXT(cb_sweep_effect, key, "key", 0, "the varied design key"),
    CB_F_TEXT(cb_sweep_effect, metric, "metric", 0, "the evaluation field averaged"),
    CB_F_INT(cb_sweep_effect, bin, "bin", 0, "the level or quantile bin of the key (0, 1, ...)"),
    CB_F_REAL(cb_sweep_effect, from, "from", "", 1.0, "%.10g", 0,
              "lowest value of the key in the bin (the key's unit)"),
    CB_F_REAL(cb_sweep_effect, to, "to", "", 1.0, "%.10g", 0,
              "highest value of the key in the bin (the key's unit)"),
    CB_F_INT(cb_sweep_effect, designs, "designs", 0, "designs of the bin where the metric has a value"),
    CB_F_REAL(cb_sweep_effect, mean, "mean", "", 1.0, "%.6g", CB_WHEN(0),
              "mean of the metric over those designs (the metric's unit)"),
};
const cb_field_table cb_sweep_effect_fields = {
    .name = "sweep_effect",
    .description = "a main effect of a sweep: the mean of a metric over the designs whose key lies in one bin (effects.csv)",
    .fields = effect_rows, .n = CB_F_COUNT(effect_rows), .record_size = sizeof(cb_sweep_effect),
    .has_status = 1, .status_offset = offsetof(cb_sweep_effect, status), .status_name = defined_name,
};

static const cb_field sensitivity_rows[] = {
    CB_F_TEXT(cb_sweep_sensitivity, key, "key", 0, "the varied design key"),
    CB_F_TEXT(cb_sweep_sensitivity, metric, "metric", 0, "the evaluation field"),
    CB_F_INT(cb_sweep_sensitivity, bins, "bins", 0, "levels or quantile bins of the key"),
    CB_F_INT(cb_sweep_sensitivity, designs, "designs", 0, "designs where the metric has a value"),
    CB_F_REAL(cb_sweep_sensitivity, index, "first_order_index", "", 1.0, "%.6g", CB_WHEN(0),
              "first-order sensitivity index: the correlation ratio, variance of the binned "
              "conditional means over the total variance (0..1)"),
};
const cb_field_table cb_sweep_sensitivity_fields = {
    .name = "sweep_sensitivity",
    .description = "a first-order sensitivity index of a sweep (sensitivity.csv, the JSON summary)",
    .fields = sensitivity_rows, .n = CB_F_COUNT(sensitivity_rows),
    .record_size = sizeof(cb_sweep_sensitivity), .has_status = 1,
    .status_offset = offsetof(cb_sweep_sensitivity, status), .status_name = defined_name,
};

/* The metrics of the main effects (evaluation fields). */
static const char *const metrics[] = {
    "efficiency",  "efficiency_min", "ratio_min",  "ratio_max",
    "q2_ripple_max_pct", "p3_margin_min_bar", "speed_max_rpm", "max_pressure_angle_deg",
    "curvature_margin", "outer_diameter_mm", "length_mm", "mass_kg", "power_density_kw_per_kg"};
#define NMETRICS (sizeof metrics / sizeof metrics[0])

#define BINS_MAX 64

typedef struct sort_item {
    double v;
    size_t i;
} sort_item;

static int by_value(const void *a, const void *b)
{
    const sort_item *x = a, *y = b;
    if (x->v != y->v)
        return x->v < y->v ? -1 : 1;
    return x->i < y->i ? -1 : x->i > y->i;
}

/* The bin of every design for key k: its level (a key with levels: the
 * distinct values, at most BINS_MAX), else equal-count quantile bins of
 * the designs sorted by value (ties by index), min(10, max(2, sqrt n))
 * bins. Returns the number of bins. */
static int key_bins(const cb_sweep_result *r, int k, int *bin, sort_item *tmp)
{
    const size_t n = r->n;
    for (size_t i = 0; i < n; i++)
        tmp[i] = (sort_item){r->values[i * (size_t)r->nkeys + (size_t)k], i};
    qsort(tmp, n, sizeof *tmp, by_value);
    int distinct = 0;
    for (size_t j = 0; j < n; j++)
        if (j == 0 || tmp[j].v != tmp[j - 1].v)
            distinct++;
    if (r->key_levels[k] > 0 && distinct <= BINS_MAX) {
        int b = -1;
        for (size_t j = 0; j < n; j++) {
            if (j == 0 || tmp[j].v != tmp[j - 1].v)
                b++;
            bin[tmp[j].i] = b;
        }
        return distinct;
    }
    int nb = (int)floor(sqrt((double)n));
    nb = nb < 2 ? 2 : nb > 10 ? 10 : nb;
    if ((size_t)nb > n)
        nb = (int)n;
    for (size_t j = 0; j < n; j++)
        bin[tmp[j].i] = (int)(j * (size_t)nb / n);
    return nb;
}

typedef struct effects {
    cb_sweep_effect *e;
    size_t ne;
    cb_sweep_sensitivity *s;
    size_t ns;
} effects;

static void effects_free(effects *x)
{
    free(x->e);
    free(x->s);
}

static cb_status effects_compute(const cb_sweep_result *r, effects *x, cb_error *err)
{
    memset(x, 0, sizeof *x);
    const size_t n = r->n;
    const cb_field_table *t = &cb_evaluation_fields;
    int *bin = malloc(n * sizeof *bin);
    sort_item *tmp = malloc(n * sizeof *tmp);
    x->e = calloc((size_t)r->nkeys * NMETRICS * BINS_MAX, sizeof *x->e);
    x->s = calloc((size_t)r->nkeys * NMETRICS, sizeof *x->s);
    if (!bin || !tmp || !x->e || !x->s) {
        free(bin);
        free(tmp);
        effects_free(x);
        return cb_error_set(err, CB_ERR_NOMEM, "sweep: out of memory for the effects");
    }
    for (int k = 0; k < r->nkeys; k++) {
        const int nb = key_bins(r, k, bin, tmp);
        double from[BINS_MAX], to[BINS_MAX];
        for (int b = 0; b < nb; b++) {
            from[b] = INFINITY;
            to[b] = -INFINITY;
        }
        for (size_t i = 0; i < n; i++) {
            const double v = r->values[i * (size_t)r->nkeys + (size_t)k];
            from[bin[i]] = fmin(from[bin[i]], v);
            to[bin[i]] = fmax(to[bin[i]], v);
        }
        for (size_t m = 0; m < NMETRICS; m++) {
            const cb_field *f = cb_field_find(t, metrics[m]);
            if (!f)
                continue;
            double sum[BINS_MAX] = {0}, total = 0.0;
            int cnt[BINS_MAX] = {0}, all = 0;
            for (size_t i = 0; i < n; i++) {
                const cb_evaluation *e = cb_sweep_evaluation(r, i);
                if (!cb_field_has_value(t, f, e))
                    continue;
                const double y = cb_field_value(t, f, e);
                sum[bin[i]] += y;
                cnt[bin[i]]++;
                total += y;
                all++;
            }
            const double mean = all ? total / all : 0.0;
            double ss_tot = 0.0, ss_between = 0.0;
            for (size_t i = 0; i < n; i++) {
                const cb_evaluation *e = cb_sweep_evaluation(r, i);
                if (!cb_field_has_value(t, f, e))
                    continue;
                const double y = cb_field_value(t, f, e);
                ss_tot += (y - mean) * (y - mean);
            }
            for (int b = 0; b < nb; b++) {
                cb_sweep_effect *ef = &x->e[x->ne++];
                snprintf(ef->key, sizeof ef->key, "%s", r->key[k]);
                snprintf(ef->metric, sizeof ef->metric, "%s", metrics[m]);
                ef->bin = b;
                ef->from = from[b];
                ef->to = to[b];
                ef->designs = cnt[b];
                ef->status = cnt[b] ? 0 : 1;
                ef->mean = cnt[b] ? sum[b] / cnt[b] : 0.0;
                if (cnt[b])
                    ss_between += cnt[b] * (ef->mean - mean) * (ef->mean - mean);
            }
            cb_sweep_sensitivity *sv = &x->s[x->ns++];
            snprintf(sv->key, sizeof sv->key, "%s", r->key[k]);
            snprintf(sv->metric, sizeof sv->metric, "%s", metrics[m]);
            sv->bins = nb;
            sv->designs = all;
            /* a spread below rounding of the mean is no variance */
            const int varies = all >= 2 && ss_tot > 1e-24 * (mean * mean + 1e-300) * all;
            sv->status = varies ? 0 : 1;
            sv->index = varies ? fmin(1.0, ss_between / ss_tot) : 0.0;
        }
    }
    free(bin);
    free(tmp);
    return CB_OK;
}

/* ---- the picture ------------------------------------------------------------------------ */

static cb_status plot_effects(const cb_sweep_result *r, const char *dir, cb_write_report *rep,
                              cb_error *err)
{
    const int nk = r->nkeys, cols = nk < 3 ? nk : 3, rows = (nk + cols - 1) / cols;
    size_t cap = 2048 + (size_t)nk * 700;
    char *body = malloc(cap);
    if (!body)
        return cb_error_set(err, CB_ERR_NOMEM, "sweep: out of memory");
    size_t len = (size_t)snprintf(body, cap,
                                  "set datafile separator ','\n"
                                  "set termoption noenhanced\n"
                                  "set multiplot layout %d,%d title \"Main effects on the "
                                  "duty-weighted efficiency (%zu designs)\" font ',13'\n"
                                  "unset key\nset ylabel 'mean efficiency'\n",
                                  rows, cols, r->n);
    for (int k = 0; k < nk && len < cap; k++) {
        const cb_param_def *p = cb_param_def_lookup(r->key[k], NULL);
        const char *unit = p && p->unit[0] ? p->unit : "";
        len += (size_t)snprintf(
            body + len, cap - len,
            "set title \"%s\"\nset xlabel \"%s%s%s%s\"\n"
            "plot 'effects.csv' skip 1 using (strcol(1) eq \"%s\" && strcol(2) eq \"efficiency\" "
            "&& strcol(7) ne \"\" ? ($4 + $5) / 2 : NaN):7 with linespoints ls 1 pt 7\n",
            r->key[k], r->key[k], unit[0] ? " [" : "", unit, unit[0] ? "]" : "", r->key[k]);
    }
    if (len < cap)
        len += (size_t)snprintf(body + len, cap - len, "unset multiplot\n");
    cb_status st = len < cap ? plot_render_report(dir, "effects", 420 * cols, 340 * rows + 60,
                                                  body, "sweep", rep, err)
                             : cb_error_set(err, CB_ERR_INPUT, "sweep: picture script too long");
    free(body);
    return st;
}

/* ---- sweep.h5 ------------------------------------------------------------------------------ */

/* sweep.h5: the rows of sweep.csv as the group /sweep (one record per
 * design, the evaluation as the sub-group /sweep/evaluation), the main
 * effects and sensitivity indices as /effects and /sensitivity. */
static cb_status write_hdf5(const cb_sweep_result *r, const effects *x, const char *dir,
                            cb_write_report *rep, cb_error *err)
{
    row_table *rt = malloc(sizeof *rt);
    if (!rt)
        return cb_error_set(err, CB_ERR_NOMEM, "sweep: out of memory");
    row_table_build(rt, r, 1);
    unsigned char *rec = calloc(r->n ? r->n : 1, rt->size);
    char path[CB_PATH_MAX + 64];
    cb_hdf5 *h = NULL;
    cb_status st = rec ? cb_path_join(path, sizeof path, dir, "sweep.h5", err)
                       : cb_error_set(err, CB_ERR_NOMEM, "sweep: out of memory");
    if (st == CB_OK)
        st = cb_hdf5_create(path, &h, err);
    if (st == CB_OK) {
        for (size_t i = 0; i < r->n; i++)
            row_fill(rt, r, i, rec + i * rt->size);
        st = cb_hdf5_write_table(h, "sweep", &rt->t, rec, r->n, NULL, 0, err);
        if (st == CB_OK)
            st = cb_hdf5_write_table(h, "effects", &cb_sweep_effect_fields, x->e, x->ne, NULL, 0,
                                     err);
        if (st == CB_OK)
            st = cb_hdf5_write_table(h, "sensitivity", &cb_sweep_sensitivity_fields, x->s, x->ns,
                                     NULL, 0, err);
        if (st == CB_OK)
            st = cb_hdf5_commit(h, err);
        else
            cb_hdf5_abort(h);
        if (st == CB_OK)
            cb_write_report_add(rep, "sweep.h5");
    }
    free(rec);
    free(rt);
    return st;
}

/* ---- the files -------------------------------------------------------------------------- */

cb_status cb_sweep_write(const cb_sweep_result *r, const char *dir,
                         const cb_write_options *options, cb_write_report *report, cb_error *err)
{
    cb_write_frame w;
    cb_write_report *rep = report;
    cb_write_begin(&w, &options, &rep);
    rep->images = 1;
    if (!r || !dir || !r->evals || !r->values)
        return cb_error_set(err, CB_ERR_INPUT, "cb_sweep_write: no sweep result or directory");
    if (options->hdf5 && !cb_hdf5_available())
        return cb_error_set_param(err, CB_ERR_INPUT, "write.hdf5",
                                  "sweep.h5: this camboost was built without HDF5 (libhdf5-dev)");
    cb_status st = cb_mkdir(dir, err);
    if (st == CB_OK)
        st = write_rows(r, dir, rep, err);
    effects x;
    if (st == CB_OK && (st = effects_compute(r, &x, err)) == CB_OK) {
        st = cb_table_file_write(dir, "effects.csv", &cb_sweep_effect_fields, x.e, x.ne, rep, err);
        if (st == CB_OK)
            st = cb_table_file_write(dir, "sensitivity.csv", &cb_sweep_sensitivity_fields, x.s,
                                     x.ns, rep, err);
        if (st == CB_OK && options->hdf5)
            st = write_hdf5(r, &x, dir, rep, err);
        effects_free(&x);
    }
    if (st == CB_OK && options->plots)
        st = plot_effects(r, dir, rep, err);
    if (!options->plots)
        rep->images = 0;
    if (st == CB_OK && r->journal[0])
        remove(r->journal); /* the run is complete: sweep.csv holds it */
    return st;
}

/* ---- the summary ------------------------------------------------------------------------ */

/* The designs of each evaluation status (ok, no_solution, infeasible). */
static void status_counts(const cb_sweep_result *r, size_t count[3])
{
    count[0] = count[1] = count[2] = 0;
    for (size_t i = 0; i < r->n; i++) {
        const cb_evaluation *e = cb_sweep_evaluation(r, i);
        if ((int)e->status >= 0 && e->status <= CB_EVAL_INFEASIBLE)
            count[e->status]++;
    }
}

/* sweep.csv's row table without the evaluation's columns, and room for one
 * of its records; both freed with free(). */
static cb_status summary_table(const cb_sweep_result *r, row_table **rt, unsigned char **rec,
                               cb_error *err)
{
    *rt = malloc(sizeof **rt);
    *rec = *rt ? malloc(sizeof(row_head) + 16 + cb_sweep_eval_size()) : NULL;
    if (!*rt || !*rec) {
        free(*rt);
        return cb_error_set(err, CB_ERR_NOMEM, "sweep: out of memory");
    }
    row_table_build(*rt, r, 0);
    return CB_OK;
}

cb_status cb_sweep_summary_add(cb_json *j, const cb_sweep_result *r, cb_error *err)
{
    if (!j || !r || !r->evals)
        return cb_error_set(err, CB_ERR_INPUT, "cb_sweep_summary_add: no sweep result");
    size_t count[3];
    status_counts(r, count);
    cb_status st = cb_json_add_int(j, "designs", (long long)r->n);
    if (st == CB_OK)
        st = cb_json_add_int(j, "feasible",
                             (long long)(count[CB_EVAL_OK] + count[CB_EVAL_NO_SOLUTION]));
    if (st == CB_OK)
        st = cb_json_add_int(j, "ok", (long long)count[CB_EVAL_OK]);
    if (st == CB_OK)
        st = cb_json_add_int(j, "no_solution", (long long)count[CB_EVAL_NO_SOLUTION]);
    if (st == CB_OK)
        st = cb_json_add_int(j, "infeasible", (long long)count[CB_EVAL_INFEASIBLE]);
    if (st == CB_OK)
        st = cb_json_add_int(j, "resumed", (long long)r->resumed);
    if (st == CB_OK)
        st = cb_json_add_int(j, "ranks", r->ranks);
    const long b = cb_sweep_best(r);
    row_table *rt;
    unsigned char *rec;
    const cb_status sm = summary_table(r, &rt, &rec, err);
    if (sm != CB_OK)
        return sm;
    if (st == CB_OK && b >= 0) {
        row_fill(rt, r, (size_t)b, rec);
        st = cb_json_add_record(j, "best", &rt->t, rec, err);
        if (st == CB_OK)
            st = cb_json_add_record(j, "best_evaluation", &cb_evaluation_fields,
                                    rec + rt->eval_offset, err);
    } else if (st == CB_OK) {
        st = cb_json_add_text(j, "best", "none (no design with status ok)");
    }
    free(rec);
    free(rt);
    effects x;
    if (st == CB_OK && (st = effects_compute(r, &x, err)) == CB_OK) {
        st = cb_json_add_records(j, "sensitivity", &cb_sweep_sensitivity_fields, x.s, x.ns, err);
        effects_free(&x);
    }
    return st;
}

cb_status cb_sweep_text_write(FILE *f, const cb_sweep_result *r, cb_error *err)
{
    if (!f || !r || !r->evals)
        return cb_error_set(err, CB_ERR_INPUT, "cb_sweep_text_write: no sweep result");
    size_t count[3];
    status_counts(r, count);
    fprintf(f, "sweep of %zu designs over %d keys (%d rank%s%s): ok %zu, no_solution %zu, "
               "infeasible %zu\n",
            r->n, r->nkeys, r->ranks, r->ranks == 1 ? "" : "s",
            r->resumed ? ", resumed" : "", count[0], count[1], count[2]);
    const long b = cb_sweep_best(r);
    if (b < 0) {
        fprintf(f, "  no design with status ok\n");
        return ferror(f) ? cb_error_set(err, CB_ERR_FILE, "write failed") : CB_OK;
    }
    row_table *rt;
    unsigned char *rec;
    cb_status st = summary_table(r, &rt, &rec, err);
    if (st != CB_OK)
        return st;
    row_fill(rt, r, (size_t)b, rec);
    fprintf(f, "  best design by duty-weighted efficiency:\n");
    st = cb_text_write(f, &rt->t, rec, 4, err);
    if (st == CB_OK)
        st = cb_text_write(f, &cb_evaluation_fields, rec + rt->eval_offset, 4, err);
    free(rec);
    free(rt);
    return st;
}
