/* camboost CLI: shared helpers (see cli.h). */
#include "cli.h"

#include "camboost/output.h"
#include "camboost/params.h"

#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

int cli_fail(int code, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    fputs("camboost: ", stderr);
    vfprintf(stderr, fmt, ap);
    fputc('\n', stderr);
    va_end(ap);
    return code;
}

int cli_load_design(const char *path, cb_design *d)
{
    if (!path) {
        cb_design_reference(d);
        return CLI_OK;
    }
    cb_error err;
    cb_status st = cb_design_load(path, d, &err);
    if (st != CB_OK)
        return cli_fail(CLI_USAGE, "%s", err.message);
    return CLI_OK;
}

int cli_load_model(const char *path, double step_deg, cb_design *d, cb_model **m)
{
    int rc = cli_load_design(path, d);
    if (rc != CLI_OK)
        return rc;
    cb_error err;
    if (cb_model_create(d, step_deg * 3.14159265358979323846 / 180.0, m, &err) != CB_OK)
        return cli_fail(CLI_USAGE, "%s", err.message);
    return CLI_OK;
}

int cli_parse_real(const char *opt, const char *text, double lo, double hi,
                   double *out)
{
    double v;
    const char *why;
    if (cb_parse_real(text, &v, &why) != CB_OK)
        return cli_fail(CLI_USAGE, "%s '%s': %s", opt, text, why);
    if (v < lo || v > hi)
        return cli_fail(CLI_USAGE, "%s %g is out of range [%g, %g]", opt, v,
                        lo, hi);
    *out = v;
    return CLI_OK;
}

int cli_parse_int(const char *opt, const char *text, int lo, int hi, int *out)
{
    double v;
    int rc = cli_parse_real(opt, text, lo, hi, &v);
    if (rc != CLI_OK)
        return rc;
    if (v != floor(v))
        return cli_fail(CLI_USAGE, "%s %g must be an integer", opt, v);
    *out = (int)v;
    return CLI_OK;
}

int cli_out_open(cli_out *o, const char *path)
{
    cb_error err;
    o->f = NULL;
    if (cb_file_open(&o->file, path, &err) != CB_OK)
        return cli_fail_err(err.status == CB_ERR_INPUT ? CLI_USAGE : CLI_FAIL, &err);
    o->f = o->file.f;
    return CLI_OK;
}

int cli_out_commit(cli_out *o)
{
    cb_error err;
    o->f = NULL;
    return cb_file_commit(&o->file, &err) == CB_OK ? CLI_OK : cli_fail_err(CLI_FAIL, &err);
}

void cli_out_abort(cli_out *o)
{
    o->f = NULL;
    cb_file_abort(&o->file);
}

json_t *cli_json_real(double v)
{
    return isfinite(v) ? json_real(v) : json_null();
}

int cli_json_print(json_t *root)
{
    char *s = json_dumps(root, JSON_INDENT(2) | JSON_PRESERVE_ORDER |
                                   JSON_REAL_PRECISION(10));
    json_decref(root);
    if (!s)
        return cli_fail(CLI_FAIL, "JSON encoding failed");
    const int bad = puts(s) == EOF || fflush(stdout) != 0;
    const int e = errno;
    free(s);
    return bad ? cli_fail(CLI_FAIL, "standard output: write failed: %s", strerror(e)) : CLI_OK;
}

int cli_wants_help(int argc, char **argv)
{
    for (int i = 1; i < argc; i++)
        if (strcmp(argv[i], "--help") == 0 || strcmp(argv[i], "-h") == 0)
            return 1;
    return 0;
}

int cli_help(int argc, char **argv, const char *help)
{
    if (!cli_wants_help(argc, argv))
        return 0;
    fputs(help, stdout);
    return 1;
}

/* The directories this run holds (released when the process ends). */
#define CLI_LOCKS 16
static cb_dir_lock held[CLI_LOCKS];
static int nheld;

int cli_lock_dir(const char *dir)
{
    if (!dir || !dir[0])
        return cli_fail(CLI_USAGE, "an output directory must be named");
    if (nheld >= CLI_LOCKS)
        return cli_fail(CLI_FAIL, "cannot lock %s: too many output directories", dir);
    cb_error err;
    if (cb_output_lock(dir, &held[nheld], &err) != CB_OK)
        return cli_fail_err(err.status == CB_ERR_INPUT ? CLI_USAGE : CLI_FAIL, &err);
    nheld++;
    return CLI_OK;
}

void cli_unlock_dirs(void)
{
    while (nheld > 0)
        cb_output_unlock(&held[--nheld]);
}

int cli_mkdir(const char *dir)
{
    return cli_lock_dir(dir);
}

static const cli_opt *find_opt(const cli_opt *opts, size_t n, const char *a)
{
    for (size_t k = 0; k < n; k++)
        if (strcmp(a, opts[k].name) == 0 || (opts[k].alias && strcmp(a, opts[k].alias) == 0))
            return &opts[k];
    return NULL;
}

/* The option of the table nearest to a misspelt one (edit distance, at most
 * a third of it wrong), for "did you mean"; NULL when none is that close. */
static const char *nearest_opt(const cli_opt *opts, size_t n, const char *a)
{
    const char *best = NULL;
    size_t bestd = (size_t)-1, la = strlen(a);
    for (size_t k = 0; k < n && la < 64; k++) {
        const char *c = opts[k].name;
        size_t lc = strlen(c), row[65], j;
        for (j = 0; j <= lc && j <= 64; j++)
            row[j] = j;
        for (size_t i = 1; i <= la && lc <= 64; i++) {
            size_t diag = row[0];
            row[0] = i;
            for (j = 1; j <= lc; j++) {
                size_t up = row[j], v = diag + (a[i - 1] != c[j - 1]);
                v = up + 1 < v ? up + 1 : v;
                row[j] = row[j - 1] + 1 < v ? row[j - 1] + 1 : v;
                diag = up;
            }
        }
        const int prefix = la >= 4 && strncmp(c, a, la) == 0; /* "--out" of "--output" */
        if (lc <= 64 && row[lc] < bestd && (prefix || row[lc] * 3 <= (la > lc ? la : lc))) {
            bestd = row[lc];
            best = c;
        }
    }
    return best;
}

int cli_parse(const char *cmd, int argc, char **argv, const cli_opt *opts, size_t n)
{
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        const cli_opt *o = find_opt(opts, n, a);
        const char *near = o ? NULL : nearest_opt(opts, n, a);
        if (!o)
            return cli_fail(CLI_USAGE, "%s: unknown option '%s'%s%s%s (see camboost %s --help)", cmd, a,
                            near ? ": did you mean '" : "", near ? near : "", near ? "'?" : "", cmd);
        if (o->kind != CLI_FLAG && i + 1 >= argc)
            return cli_fail(CLI_USAGE, "%s: option '%s' needs a value (see camboost %s --help)", cmd, a, cmd);
        int rc = CLI_OK;
        double v;
        switch (o->kind) {
        case CLI_REAL:
            rc = cli_parse_real(a, argv[++i], o->lo, o->hi, &v);
            if (rc == CLI_OK)
                *(double *)o->target = v * (o->scale != 0.0 ? o->scale : 1.0) + o->shift;
            break;
        case CLI_INT:
            rc = cli_parse_int(a, argv[++i], (int)o->lo, (int)o->hi, (int *)o->target);
            break;
        case CLI_TEXT:
            *(const char **)o->target = argv[++i];
            break;
        case CLI_FLAG:
            *(int *)o->target = o->set ? o->set : 1;
            break;
        case CLI_CUSTOM:
            rc = o->parse(a, argv[++i], o->target);
            break;
        }
        if (rc != CLI_OK)
            return rc;
        if (o->seen)
            *o->seen = 1;
    }
    return CLI_OK;
}

/* The library names parameters ("conditions.p1_bar"); the CLI shows the
 * options that set them. Shared by every command that takes conditions. */
static const char *const condition_options[][2] = {
    {"conditions.p1_bar", "--p1"}, {"conditions.p2_bar", "--p2"},
    {"conditions.q1_lpm", "--q1"}, {"conditions.q2_lpm", "--q2"},
    {"conditions.p3_bar", "--p3"}, {"conditions.temp_c", "--temp"},
};

static const char *option_of(const char *s, const char *const (*extra)[2], size_t n,
                             size_t *len)
{
    for (size_t k = 0; k < n; k++)
        if (strncmp(s, extra[k][0], *len = strlen(extra[k][0])) == 0)
            return extra[k][1];
    const size_t nc = sizeof condition_options / sizeof condition_options[0];
    for (size_t k = 0; k < nc; k++)
        if (strncmp(s, condition_options[k][0], *len = strlen(condition_options[k][0])) == 0)
            return condition_options[k][1];
    return NULL;
}

int cli_fail_err_map(int code, const cb_error *err, const char *const (*extra)[2], size_t n)
{
    const char *msg = err->message[0] ? err->message : cb_status_text(err->status);
    char out[sizeof err->message + 256];
    size_t o = 0;
    while (*msg && o + 32 < sizeof out) {
        size_t len = 0;
        const char *opt = option_of(msg, extra, n, &len);
        if (opt) {
            o += (size_t)snprintf(out + o, sizeof out - o, "%s", opt);
            msg += len;
        } else {
            out[o++] = *msg++;
        }
    }
    out[o] = '\0';
    return cli_fail(code, "%s", out);
}

int cli_fail_err(int code, const cb_error *err)
{
    return cli_fail_err_map(code, err, NULL, 0);
}

void cli_warn_report(const cb_write_report *rep)
{
    if (rep && rep->warning[0])
        fprintf(stderr, "camboost: warning: %s\n", rep->warning);
}

int cli_written(cb_status st, const cb_error *err, const cb_write_report *rep)
{
    if (st != CB_OK)
        return cli_fail_err(CLI_FAIL, err);
    cli_warn_report(rep);
    return CLI_OK;
}

cb_status cli_json_add_files(cb_json *j, const char *dir, const cb_write_report *rep)
{
    char paths[CB_WRITE_MAX_FILES][1200];
    const char *files[CB_WRITE_MAX_FILES];
    for (size_t i = 0; i < rep->nfiles; i++) {
        snprintf(paths[i], sizeof paths[i], "%s/%s", dir, rep->files[i]);
        files[i] = paths[i];
    }
    return cb_json_add_texts(j, "files", files, rep->nfiles);
}

void cli_print_files(const char *dir, const cb_write_report *rep)
{
    printf("\nwrote:");
    for (size_t i = 0; i < rep->nfiles; i++)
        printf(" %s/%s", dir, rep->files[i]);
    printf("\n");
}

const char *cli_num(char *buf, size_t n, const char *fmt, double v)
{
    snprintf(buf, n, "-");
    if (isfinite(v))
        snprintf(buf, n, fmt, fabs(v) < 0.005 ? 0.0 : v);
    return buf;
}
