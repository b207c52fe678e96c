/* camboost: sweeps (camboost/sweep.h): the sweep file, the designs of
 * experiments, the run over OpenMP threads and the resume journal. The MPI
 * distribution is in sweep_mpi.c, the files in sweep_write.c. */
#include "camboost/study.h"
#include "camboost/sweep.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_qrng.h>
#include <gsl/gsl_randist.h>
#include <gsl/gsl_rng.h>
#include <omp.h>

#include "camboost/units.h"
#include "camboost/camboost.h"
#include "fields_impl.h"
#include "ini.h"
#include "output_impl.h"
#include "params.h"
#include "study_file.h"
#include "sweep_impl.h"

/* ---- settings ------------------------------------------------------------------ */

void cb_sweep_settings_default(cb_sweep_settings *s)
{
    memset(s, 0, sizeof *s);
    cb_design_reference(&s->base);
    cb_design_forget_given(&s->base);
    s->method = CB_SWEEP_FACTORIAL;
    s->samples = 32;
    s->seed = 1;
    s->step = 1.0 * CB_DEG;
    cb_duty_default(&s->duty, &s->base);
    s->threads = 0;
}

/* [sweep]: the study rows of cb_sweep_settings. */
static const cb_param_word method_words[] = {
    {"factorial", CB_SWEEP_FACTORIAL}, {"lhs", CB_SWEEP_LHS}, {"sobol", CB_SWEEP_SOBOL}};
#define SR(k_, kind_, field_, sc, ref, lo, hi, desc)                                      \
    {.section = "sweep", .key = k_, .unit = "", .kind = kind_, .target = CB_TARGET_STUDY,  \
     .offset = offsetof(cb_sweep_settings, field_), .scale = sc, .reference = ref,        \
     .min = lo, .max = hi, .description = desc, .origin = "[setting]"}
static const cb_param_def sweep_rows[] = {
    {.section = "sweep", .key = "design", .unit = "", .kind = CB_PARAM_PATH,
     .target = CB_TARGET_STUDY, .offset = offsetof(cb_sweep_settings, design_path),
     .size = CB_PATH_MAX, .reference_text = "",
     .description = "base design file (default: the built-in reference)", .origin = "[setting]"},
    {.section = "sweep", .key = "method", .unit = "", .kind = CB_PARAM_WORD,
     .target = CB_TARGET_STUDY, .offset = offsetof(cb_sweep_settings, method),
     .reference_text = "factorial", .words = method_words, .nwords = 3,
     .description = "design of experiments: factorial, lhs or sobol", .origin = "[setting]"},
    SR("samples", CB_PARAM_INT, samples, 1.0, 32, 1, CB_SWEEP_DESIGNS_MAX, "designs of lhs / sobol"),
    SR("seed", CB_PARAM_INT, seed, 1.0, 1, 0, 2147483647.0, "random seed of lhs"),
    {.section = "sweep", .key = "step_deg", .unit = "deg", .kind = CB_PARAM_REAL,
     .target = CB_TARGET_STUDY, .offset = offsetof(cb_sweep_settings, step), .scale = CB_DEG,
     .reference = 1.0, .min = 0.05, .max = 10.0,
     .description = "angular step of each design's model", .origin = "[setting]"},
};
#define NSWEEP (sizeof sweep_rows / sizeof sweep_rows[0])

typedef struct sweep_reader {
    cb_sweep_settings *s;
    int design_line;
    int vary_seen;
} sweep_reader;

static cb_status sweep_item(void *user, const cb_ini_item *it, const char *dir, cb_error *err)
{
    sweep_reader *r = user;
    if (!it->key)
        return CB_OK;
    const cb_param_def *p = cb_study_row_find(sweep_rows, NSWEEP, it->section, it->key, err);
    if (!p)
        return CB_ERR_UNKNOWN_KEY;
    if (p == &sweep_rows[0])
        r->design_line = it->line;
    return cb_param_set_text(r->s, p, it->value, dir, err);
}

static cb_status vary_item(void *user, const cb_ini_item *it, const char *dir, cb_error *err)
{
    (void)dir;
    sweep_reader *r = user;
    if (!it->key) {
        r->vary_seen = it->line;
        return CB_OK;
    }
    cb_sweep_settings *s = r->s;
    if (s->nkeys >= CB_SWEEP_KEYS_MAX)
        return cb_error_set_param(err, CB_ERR_RANGE, it->key, "[vary] %s: more than %d varied keys",
                                  it->key, CB_SWEEP_KEYS_MAX);
    cb_status st = cb_param_range_parse(it->key, it->value, &s->range[s->nkeys], err);
    if (st != CB_OK)
        return cb_error_prefix(err, "[vary] ");
    s->range_line[s->nkeys++] = it->line;
    return CB_OK;
}

static uint64_t fnv(uint64_t h, const void *p, size_t n)
{
    const unsigned char *b = p;
    for (size_t i = 0; i < n; i++) {
        h ^= b[i];
        h *= 1099511628211ull;
    }
    return h;
}
#define FNV0 14695981039346656037ull

static cb_status hash_file(const char *path, uint64_t *h, cb_error *err)
{
    char *buf = NULL;
    size_t len = 0;
    cb_status st = cb_text_read_file(path, CB_INI_MAX_BYTES, "a study file", &buf, &len, err);
    if (st != CB_OK)
        return st;
    *h = fnv(*h, buf, len);
    free(buf);
    return CB_OK;
}

cb_status cb_sweep_load(const char *path, cb_sweep_settings *out, cb_error *err)
{
    if (!path || !out)
        return cb_error_set(err, CB_ERR_INPUT, "cb_sweep_load: NULL argument");
    cb_sweep_settings *s = malloc(sizeof *s);
    cb_duty_reader *dr = calloc(1, sizeof *dr);
    if (!s || !dr) {
        free(s);
        free(dr);
        return cb_error_set(err, CB_ERR_NOMEM, "out of memory");
    }
    cb_sweep_settings_default(s);
    s->threads = out->threads;
    s->progress = out->progress;
    s->progress_ctx = out->progress_ctx;
    sweep_reader rd = {s, 0, 0};
    cb_study_section secs[] = {
        {.name = "sweep", .handler = sweep_item, .user = &rd},
        {.name = "vary", .handler = vary_item, .user = &rd},
        cb_duty_section(dr),
    };
    cb_status st = cb_study_file_read(path, secs, sizeof secs / sizeof secs[0], err);
    if (st == CB_OK && s->design_path[0]) {
        st = cb_design_load(s->design_path, &s->base, err);
        if (st != CB_OK)
            cb_error_prefix(err, "%s:%d: [sweep] design: ", path, rd.design_line);
    }
    if (st == CB_OK) {
        cb_duty_default(&s->duty, &s->base);
        st = cb_duty_reader_finish(dr, path, &s->duty, err);
    }
    if (st == CB_OK && s->nkeys == 0)
        st = cb_error_set_param(err, CB_ERR_INPUT, "vary",
                                "%s: no key to vary (a [vary] section with SECTION.KEY = RANGE lines)",
                                path);
    for (int k = 0; st == CB_OK && k < s->nkeys; k++) {
        if (s->method == CB_SWEEP_FACTORIAL && s->range[k].nlevels == 0)
            st = cb_error_set_param(err, CB_ERR_INPUT, s->range[k].name,
                                    "%s:%d: %s: a factorial sweep needs levels "
                                    "(FROM:TO:N or A,B,C), not the interval %g:%g",
                                    path, s->range_line[k], s->range[k].name, s->range[k].lo,
                                    s->range[k].hi);
        for (int j = 0; st == CB_OK && j < k; j++)
            if (strcmp(s->range[j].name, s->range[k].name) == 0)
                st = cb_error_set_param(err, CB_ERR_INPUT, s->range[k].name,
                                        "%s:%d: %s is varied twice", path,
                                        s->range_line[k], s->range[k].name);
    }
    if (st == CB_OK)
        snprintf(s->path, sizeof s->path, "%s", path);
    uint64_t h = FNV0;
    if (st == CB_OK)
        st = hash_file(path, &h, err);
    if (st == CB_OK && s->design_path[0])
        st = hash_file(s->design_path, &h, err);
    if (st == CB_OK) {
        s->text_hash = h;
        cb_error e2;
        if (cb_sweep_count(s, &e2) == 0)
            st = cb_error_set(err, e2.status, "%s: %s", path, e2.message);
    }
    if (st == CB_OK)
        *out = *s;
    free(s);
    free(dr);
    return st;
}

/* ---- designs ------------------------------------------------------------------- */

size_t cb_sweep_count(const cb_sweep_settings *s, cb_error *err)
{
    if (!s) {
        cb_error_set(err, CB_ERR_INPUT, "sweep: NULL settings");
        return 0;
    }
    if (s->nkeys < 1 || s->nkeys > CB_SWEEP_KEYS_MAX) {
        cb_error_set_range(err, CB_ERR_RANGE, "vary", s->nkeys, 1, CB_SWEEP_KEYS_MAX,
                           "a sweep varies %d keys (allowed 1 to %d)", s->nkeys,
                           CB_SWEEP_KEYS_MAX);
        return 0;
    }
    if (s->method == CB_SWEEP_FACTORIAL) {
        double n = 1.0;
        for (int k = 0; k < s->nkeys; k++) {
            if (s->range[k].nlevels < 1) {
                cb_error_set_param(err, CB_ERR_INPUT, s->range[k].name,
                                   "%s: a factorial sweep needs levels (FROM:TO:N or A,B,C)",
                                   s->range[k].name);
                return 0;
            }
            n *= s->range[k].nlevels;
        }
        if (n > CB_SWEEP_DESIGNS_MAX) {
            cb_error_set_range(err, CB_ERR_RANGE, "vary", n, 1, CB_SWEEP_DESIGNS_MAX,
                               "the factorial has %.0f designs (at most %d)", n,
                               CB_SWEEP_DESIGNS_MAX);
            return 0;
        }
        return (size_t)n;
    }
    if (s->method != CB_SWEEP_LHS && s->method != CB_SWEEP_SOBOL) {
        cb_error_set_value(err, CB_ERR_INPUT, "method", s->method, "sweep: unknown method %d",
                           s->method);
        return 0;
    }
    if (s->samples < 1 || s->samples > CB_SWEEP_DESIGNS_MAX) {
        cb_error_set_range(err, CB_ERR_RANGE, "samples", s->samples, 1, CB_SWEEP_DESIGNS_MAX,
                           "samples = %d is outside the allowed range 1 to %d", s->samples,
                           CB_SWEEP_DESIGNS_MAX);
        return 0;
    }
    return (size_t)s->samples;
}

/* u in [0, 1) onto the key's values. */
static double map_unit(const cb_param_range *r, double u)
{
    if (r->nlevels > 0) {
        int j = (int)floor(u * r->nlevels);
        if (j < 0)
            j = 0;
        if (j >= r->nlevels)
            j = r->nlevels - 1;
        return r->level[j];
    }
    double v = r->lo + u * (r->hi - r->lo);
    return fmin(fmax(v, r->lo), r->hi);
}

/* Every design's values, n * nkeys. */
static cb_status values_table(const cb_sweep_settings *s, size_t n, double *out, cb_error *err)
{
    const int nk = s->nkeys;
    if (s->method == CB_SWEEP_FACTORIAL) {
        for (size_t i = 0; i < n; i++) {
            size_t q = i;
            for (int k = nk - 1; k >= 0; k--) {
                const cb_param_range *r = &s->range[k];
                out[i * (size_t)nk + (size_t)k] = r->level[q % (size_t)r->nlevels];
                q /= (size_t)r->nlevels;
            }
        }
        return CB_OK;
    }
    if (s->method == CB_SWEEP_SOBOL) {
        gsl_qrng *q = gsl_qrng_alloc(gsl_qrng_sobol, (unsigned)nk);
        if (!q)
            return cb_error_set(err, CB_ERR_NOMEM, "sweep: cannot set up the Sobol sequence");
        double u[CB_SWEEP_KEYS_MAX];
        for (size_t i = 0; i < n; i++) {
            gsl_qrng_get(q, u);
            for (int k = 0; k < nk; k++)
                out[i * (size_t)nk + (size_t)k] = map_unit(&s->range[k], u[k]);
        }
        gsl_qrng_free(q);
        return CB_OK;
    }
    /* Latin hypercube: per key, the strata 0..n-1 permuted, then a uniform
     * point within each stratum (the draws in this order: permutation of
     * key 0, its n jitters, key 1, ...). */
    gsl_rng *g = gsl_rng_alloc(gsl_rng_mt19937);
    size_t *perm = malloc(n * sizeof *perm);
    if (!g || !perm) {
        if (g)
            gsl_rng_free(g);
        free(perm);
        return cb_error_set(err, CB_ERR_NOMEM, "sweep: out of memory for %zu samples", n);
    }
    gsl_rng_set(g, (unsigned long)s->seed);
    for (int k = 0; k < nk; k++) {
        for (size_t i = 0; i < n; i++)
            perm[i] = i;
        gsl_ran_shuffle(g, perm, n, sizeof *perm);
        for (size_t i = 0; i < n; i++) {
            double u = ((double)perm[i] + gsl_rng_uniform(g)) / (double)n;
            out[i * (size_t)nk + (size_t)k] = map_unit(&s->range[k], u);
        }
    }
    free(perm);
    gsl_rng_free(g);
    return CB_OK;
}

cb_status cb_sweep_design_values(const cb_sweep_settings *s, size_t index, double *values,
                                 cb_error *err)
{
    if (!s || !values)
        return cb_error_set(err, CB_ERR_INPUT, "cb_sweep_design_values: NULL argument");
    size_t n = cb_sweep_count(s, err);
    if (n == 0)
        return err ? err->status : CB_ERR_INPUT;
    if (index >= n)
        return cb_error_set_range(err, CB_ERR_RANGE, "index", (double)index, 0, (double)n - 1,
                                  "design %zu: the sweep has %zu designs", index, n);
    double *t = malloc(n * (size_t)s->nkeys * sizeof *t);
    if (!t)
        return cb_error_set(err, CB_ERR_NOMEM, "sweep: out of memory");
    cb_status st = values_table(s, n, t, err);
    if (st == CB_OK)
        memcpy(values, t + index * (size_t)s->nkeys, (size_t)s->nkeys * sizeof *values);
    free(t);
    return st;
}

/* ---- one design ------------------------------------------------------------------ */

size_t cb_sweep_eval_size(void) { return offsetof(cb_evaluation, point); }

const cb_evaluation *cb_sweep_evaluation(const cb_sweep_result *r, size_t i)
{
    if (!r || !r->evals || i >= r->n)
        return NULL;
    return (const cb_evaluation *)(const void *)(r->evals + i * cb_sweep_eval_size());
}

static void one_line(char *s)
{
    for (; *s; s++)
        if (*s == '\n' || *s == '\r' || *s == '\t')
            *s = ' ';
}

void sweep_eval_one(const sweep_ctx *c, size_t i, unsigned char *rec)
{
    const cb_sweep_settings *s = c->s;
    const char *names[CB_SWEEP_KEYS_MAX];
    for (int k = 0; k < s->nkeys; k++)
        names[k] = s->range[k].name;
    cb_evaluation *e = malloc(sizeof *e);
    cb_design *d = malloc(sizeof *d);
    if (!e || !d) {
        cb_evaluation small;
        memset(&small, 0, offsetof(cb_evaluation, point));
        small.status = CB_EVAL_INFEASIBLE;
        snprintf(small.reason, sizeof small.reason, "out of memory");
        memcpy(rec, &small, cb_sweep_eval_size());
        free(e);
        free(d);
        return;
    }
    cb_error err = CB_ERROR_INIT;
    const double *v = c->r->values + i * (size_t)s->nkeys;
    cb_status st = cb_design_variant(&s->base, (size_t)s->nkeys, names, v, d, &err);
    if (st == CB_OK)
        st = cb_design_evaluate(d, &s->duty, s->step, e, &err);
    if (st != CB_OK) {
        memset(e, 0, offsetof(cb_evaluation, point));
        e->status = CB_EVAL_INFEASIBLE;
        snprintf(e->reason, sizeof e->reason, "%s", err.message);
    }
    one_line(e->reason);
    memcpy(rec, e, cb_sweep_eval_size());
    free(e);
    free(d);
}

/* ---- the journal ------------------------------------------------------------------
 * Line 1: "camboost-sweep-journal 1 hash=H designs=N keys=K"; then one line
 * per completed design, in completion order: the index, the status, every
 * REAL (as a C99 hexadecimal float: read back exactly) and INT value of the
 * "evaluation" table at its offset, then its TEXT values; tab-separated.
 * A line without its newline (a run stopped while writing) is not used. */

#define JOURNAL_MAGIC "camboost-sweep-journal 1"

static void journal_row(FILE *f, size_t i, const unsigned char *rec)
{
    const cb_field_table *t = &cb_evaluation_fields;
    fprintf(f, "%zu\t%d", i, *(const int *)(const void *)(rec + t->status_offset));
    for (size_t k = 0; k < t->n; k++) {
        const cb_field *fd = &t->fields[k];
        if (fd->type == CB_FIELD_REAL && !fd->get)
            fprintf(f, "\t%a", *(const double *)(const void *)(rec + fd->offset));
        else if (fd->type == CB_FIELD_INT)
            fprintf(f, "\t%d", *(const int *)(const void *)(rec + fd->offset));
    }
    for (size_t k = 0; k < t->n; k++) {
        const cb_field *fd = &t->fields[k];
        if (fd->type == CB_FIELD_TEXT && !fd->text)
            fprintf(f, "\t%s", (const char *)(rec + fd->offset));
    }
    fputc('\n', f);
}

/* One journal line into rec; 0 if it is not a complete valid line. */
static int journal_parse(char *line, size_t n, size_t *index, unsigned char *rec)
{
    const cb_field_table *t = &cb_evaluation_fields;
    memset(rec, 0, cb_sweep_eval_size());
    char *save = NULL, *tok = strtok_r(line, "\t", &save);
    char *end;
    if (!tok)
        return 0;
    errno = 0;
    unsigned long long i = strtoull(tok, &end, 10);
    if (*end || errno || i >= n)
        return 0;
    *index = (size_t)i;
    if (!(tok = strtok_r(NULL, "\t", &save)))
        return 0;
    long stv = strtol(tok, &end, 10);
    if (*end || stv < CB_EVAL_OK || stv > CB_EVAL_INFEASIBLE)
        return 0;
    *(int *)(void *)(rec + t->status_offset) = (int)stv;
    for (size_t k = 0; k < t->n; k++) {
        const cb_field *fd = &t->fields[k];
        int real = fd->type == CB_FIELD_REAL && !fd->get;
        if (!real && fd->type != CB_FIELD_INT)
            continue;
        if (!(tok = strtok_r(NULL, "\t", &save)))
            return 0;
        if (real) {
            double v = strtod(tok, &end);
            if (*end)
                return 0;
            memcpy(rec + fd->offset, &v, sizeof v);
        } else {
            long v = strtol(tok, &end, 10);
            if (*end)
                return 0;
            int iv = (int)v;
            memcpy(rec + fd->offset, &iv, sizeof iv);
        }
    }
    /* TEXT values: the rest, in order (the last may be empty) */
    for (size_t k = 0; k < t->n; k++) {
        const cb_field *fd = &t->fields[k];
        if (fd->type != CB_FIELD_TEXT || fd->text)
            continue;
        tok = strtok_r(NULL, "\t", &save);
        if (tok)
            snprintf((char *)(rec + fd->offset), sizeof ((cb_evaluation *)0)->reason, "%s", tok);
    }
    return 1;
}

static void journal_header(FILE *f, const cb_sweep_result *r)
{
    fprintf(f, "%s hash=%016llx designs=%zu keys=%d\n", JOURNAL_MAGIC,
            (unsigned long long)r->hash, r->n, r->nkeys);
}

/* Read the journal (resume): mark and store its designs, then write it
 * again with only its complete lines (atomically), and open it to append. */
static cb_status journal_open(sweep_ctx *c, cb_error *err)
{
    const cb_sweep_settings *s = c->s;
    cb_sweep_result *r = c->r;
    const size_t esz = cb_sweep_eval_size();
    if (s->resume) {
        char *buf = NULL;
        size_t len = 0;
        FILE *probe = fopen(s->journal, "rb");
        if (probe) {
            fclose(probe);
            cb_status st = cb_text_read_file(s->journal, (size_t)1 << 40, "a sweep journal",
                                             &buf, &len, err);
            if (st != CB_OK)
                return st;
            char want[128];
            snprintf(want, sizeof want, "%s hash=%016llx designs=%zu keys=%d\n", JOURNAL_MAGIC,
                     (unsigned long long)r->hash, r->n, r->nkeys);
            if (len < strlen(want) || strncmp(buf, want, strlen(want)) != 0) {
                char *nl = strchr(buf, '\n');
                if (nl)
                    *nl = '\0';
                cb_status e = cb_error_set(
                    err, CB_ERR_INPUT,
                    "cannot resume: %s was written by another study or settings (its header "
                    "'%.120s', this study's hash %016llx): remove it, or run without resume "
                    "to start again",
                    s->journal, buf, (unsigned long long)r->hash);
                free(buf);
                return e;
            }
            unsigned char *rec = malloc(esz);
            if (!rec) {
                free(buf);
                return cb_error_set(err, CB_ERR_NOMEM, "out of memory");
            }
            char *p = buf + strlen(want);
            while (*p) {
                char *nl = strchr(p, '\n');
                if (!nl)
                    break; /* torn last line */
                *nl = '\0';
                size_t i;
                if (journal_parse(p, r->n, &i, rec) && !c->done[i]) {
                    memcpy(r->evals + i * esz, rec, esz);
                    c->done[i] = 1;
                    r->resumed++;
                }
                p = nl + 1;
            }
            free(rec);
            free(buf);
        }
    }
    /* the journal from scratch, with the designs kept */
    cb_file jf;
    cb_status st = cb_file_open(&jf, s->journal, err);
    if (st != CB_OK)
        return st;
    journal_header(jf.f, r);
    for (size_t i = 0; i < r->n; i++)
        if (c->done[i])
            journal_row(jf.f, i, r->evals + i * esz);
    if ((st = cb_file_commit(&jf, err)) != CB_OK)
        return st;
    c->journal = fopen(s->journal, "a");
    if (!c->journal)
        return cb_error_set(err, CB_ERR_FILE, "cannot append to %s: %s", s->journal,
                            strerror(errno));
    return CB_OK;
}

void sweep_store(sweep_ctx *c, size_t i, const unsigned char *rec)
{
    const size_t esz = cb_sweep_eval_size();
    memcpy(c->r->evals + i * esz, rec, esz);
    c->done[i] = 1;
    if (c->journal && !c->journal_failed) {
        errno = 0;
        journal_row(c->journal, i, rec);
        if (fflush(c->journal) != 0 || ferror(c->journal))
            c->journal_failed = errno ? errno : EIO;
    }
    if (c->s->progress)
        c->s->progress(c->s->progress_ctx, 1);
}

void sweep_eval_many(sweep_ctx *c, const size_t *idx, size_t n, unsigned char *out)
{
    if (n == 0)
        return;
    const size_t esz = cb_sweep_eval_size();
    int nt = c->s->threads > 0 ? c->s->threads : omp_get_num_procs();
    if (nt < 1)
        nt = 1;
    if ((size_t)nt > n)
        nt = (int)n;
    /* A lock of this call (not a named critical section: see study_map.c). */
    omp_lock_t lock;
    omp_init_lock(&lock);
#pragma omp parallel for num_threads(nt) schedule(dynamic, 1) default(none) \
    shared(c, idx, n, out, esz, lock)
    for (size_t k = 0; k < n; k++) {
        if (out) {
            sweep_eval_one(c, idx[k], out + k * esz);
            continue;
        }
        unsigned char *rec = malloc(esz);
        if (!rec)
            continue; /* left undone: reported after the loop */
        sweep_eval_one(c, idx[k], rec);
        omp_set_lock(&lock);
        sweep_store(c, idx[k], rec);
        omp_unset_lock(&lock);
        free(rec);
    }
    omp_destroy_lock(&lock);
}

/* ---- the run ---------------------------------------------------------------------- */

static uint64_t settings_hash(const cb_sweep_settings *s)
{
    uint64_t h = fnv(FNV0, &s->text_hash, sizeof s->text_hash);
    h = fnv(h, cb_version(), strlen(cb_version()));
    char buf[256];
    int n = snprintf(buf, sizeof buf, "m%d s%d r%d st%a k%d", s->method, s->samples, s->seed,
                     s->step, s->nkeys);
    h = fnv(h, buf, (size_t)n);
    for (int k = 0; k < s->nkeys; k++) {
        const cb_param_range *r = &s->range[k];
        n = snprintf(buf, sizeof buf, "|%s %d %a %a %d", r->name, r->integer, r->lo, r->hi,
                     r->nlevels);
        h = fnv(h, buf, (size_t)n);
        for (int j = 0; j < r->nlevels; j++)
            h = fnv(h, &r->level[j], sizeof r->level[j]);
    }
    for (int i = 0; i < s->duty.n; i++) {
        const cb_duty_point *p = &s->duty.point[i];
        n = snprintf(buf, sizeof buf, "|%s %a %a %a %a %a", p->name, p->p1, p->q1, p->p3,
                     p->temp, p->weight);
        h = fnv(h, buf, (size_t)n);
    }
    return h;
}

void cb_sweep_free(cb_sweep_result *r)
{
    if (!r)
        return;
    free(r->values);
    free(r->evals);
    r->values = NULL;
    r->evals = NULL;
    r->n = 0;
}

cb_status cb_sweep_run(const cb_sweep_settings *s, cb_sweep_result *out, cb_error *err)
{
    if (!s || !out)
        return cb_error_set(err, CB_ERR_INPUT, "cb_sweep_run: NULL argument");
    memset(out, 0, sizeof *out);
    size_t n = cb_sweep_count(s, err);
    if (n == 0)
        return err ? err->status : CB_ERR_INPUT;
    cb_status st = cb_duty_check(&s->duty, err);
    if (st != CB_OK)
        return st;
    if (!(s->step > 0.0) || s->step > 10.0 * CB_DEG)
        return cb_error_set_range(err, CB_ERR_RANGE, "step_deg", s->step / CB_DEG, 0.05, 10.0,
                                  "step_deg = %g is outside the allowed range 0.05 to 10",
                                  s->step / CB_DEG);
    cb_sweep_result r;
    memset(&r, 0, sizeof r);
    r.n = n;
    r.nkeys = s->nkeys;
    r.ranks = 1;
    r.hash = settings_hash(s);
    snprintf(r.journal, sizeof r.journal, "%s", s->journal);
    for (int k = 0; k < s->nkeys; k++) {
        snprintf(r.key[k], sizeof r.key[k], "%s", s->range[k].name);
        r.key_levels[k] = s->range[k].nlevels;
    }
    const size_t esz = cb_sweep_eval_size();
    r.values = malloc(n * (size_t)s->nkeys * sizeof *r.values);
    r.evals = calloc(n, esz);
    sweep_ctx c = {.s = s, .r = &r, .done = calloc(n, 1), .todo = malloc(n * sizeof(size_t))};
    if (!r.values || !r.evals || !c.done || !c.todo) {
        st = cb_error_set(err, CB_ERR_NOMEM, "sweep: out of memory for %zu designs", n);
        goto done;
    }
    if ((st = values_table(s, n, r.values, err)) != CB_OK)
        goto done;
#ifdef CAMBOOST_HAVE_MPI
    const int mpi = sweep_mpi_active();
    if (mpi) {
        r.rank = sweep_mpi_rank();
        r.ranks = sweep_mpi_size();
    }
#else
    const int mpi = 0;
#endif
    cb_status prep = CB_OK;
    cb_error prep_err = CB_ERROR_INIT;
    if (r.rank == 0 && s->journal[0])
        prep = journal_open(&c, &prep_err);
    if (prep == CB_OK && r.rank == 0) {
        if (s->progress && r.resumed)
            s->progress(s->progress_ctx, r.resumed);
        for (size_t i = 0; i < n; i++)
            if (!c.done[i])
                c.todo[c.ntodo++] = i;
    }
    if (mpi) {
#ifdef CAMBOOST_HAVE_MPI
        /* rank 0 with a failed preparation hands out nothing: the workers stop */
        st = sweep_mpi_run(&c, err);
#endif
    } else if (prep == CB_OK) {
        sweep_eval_many(&c, c.todo, c.ntodo, NULL);
    }
    if (prep != CB_OK) {
        if (err)
            *err = prep_err;
        st = prep;
    }
    if (st == CB_OK && r.rank == 0)
        for (size_t i = 0; i < n; i++)
            if (!c.done[i]) {
                st = cb_error_set(err, CB_ERR_NOMEM, "sweep: design %zu was not evaluated "
                                  "(out of memory)", i);
                break;
            }
    if (st == CB_OK && c.journal_failed)
        st = cb_error_set(err, CB_ERR_FILE, "cannot write %s: %s", s->journal,
                          strerror(c.journal_failed));
done:
    if (c.journal)
        fclose(c.journal);
    free(c.done);
    free(c.todo);
    if (st != CB_OK) {
        cb_sweep_free(&r);
        return st;
    }
    if (r.rank != 0) { /* an MPI worker holds no rows */
        free(r.values);
        free(r.evals);
        r.values = NULL;
        r.evals = NULL;
    }
    *out = r;
    return CB_OK;
}

long cb_sweep_best(const cb_sweep_result *r)
{
    /* a design that boosts at every duty point beats one that does not:
     * eq. 14 is high for a machine that hardly raises the pressure, and a
     * counter-productive one lowers it */
    long best = -1;
    int best_boosts = 0;
    double eta = -1.0;
    for (size_t i = 0; r && r->evals && i < r->n; i++) {
        const cb_evaluation *e = cb_sweep_evaluation(r, i);
        if (e->status != CB_EVAL_OK)
            continue;
        const int boosts = e->count[CB_REGION_VALID] == e->points;
        if (boosts > best_boosts || (boosts == best_boosts && e->efficiency > eta)) {
            eta = e->efficiency;
            best = (long)i;
            best_boosts = boosts;
        }
    }
    return best;
}

/* ---- MPI set-up (sweep_mpi.c when built with it) ------------------------------------- */
#ifndef CAMBOOST_HAVE_MPI
int cb_sweep_mpi_init(int *argc, char ***argv)
{
    (void)argc;
    (void)argv;
    return 0;
}
void cb_sweep_mpi_finalize(void) {}
void cb_sweep_mpi_abort(int code) { (void)code; }
int cb_sweep_mpi_available(void) { return 0; }
int cb_sweep_mpi_rank(void) { return 0; }
#endif
