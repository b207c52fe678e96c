/* camboost CLI: `calibrate`, fit design coefficients to bench data by
 * bounded nonlinear least squares on the eq. 15 errors (camboost/calibrate.h). */
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "camboost/camboost.h"
#include "cli.h"

static const char calibrate_help[] =
    "usage: camboost calibrate --measured FILE.csv --fit SECTION.KEY[,SECTION.KEY...]\n"
    "                          [-d FILE] [-o DIR] [--json] [--quiet] [--threads N]\n"
    "                          [--loo refit|linear|none] [--max-iter N] [--step DEG]\n"
    "                          [--skip-bad] [--no-plots]\n\n"
    "Fit numeric design keys (friction scales, ring and valve-face leakage\n"
    "constants, bearing constants, loss coefficients) to bench points by bounded\n"
    "nonlinear least squares (GSL multifit_nlinear, trust region) on the eq. 15\n"
    "errors of the outlet pressure p2 and flow Q2, as relative errors so that\n"
    "both count alike. Each key stays inside its range of the parameter table.\n"
    "Every evaluation rebuilds the model with the trial values and simulates\n"
    "every bench point at its measured inputs (as `camboost compare`). Prints the\n"
    "fitted values with standard errors, table 1 before and after and the\n"
    "leave-one-out errors; writes DIR/calibrate_params.csv,\n"
    "calibrate_correlation.csv, calibrate_table1.csv, calibrate_loo.csv,\n"
    "calibrated.ini (the design with the fitted values, for `-d`), and\n"
    "DIR/before/, DIR/after/ with compare.csv and the pictures of figs. 19-20.\n\n"
    "  --measured FILE.csv  bench points (the format of `camboost compare`)\n"
    "  --fit KEYS           comma-separated design keys to fit, e.g.\n"
    "                       seals.head_ring_alpha_lpm_per_bar,friction.roller_bushing_scale\n"
    "  -d, --design FILE    design file, the starting values (default: the built-in\n"
    "                       reference)\n"
    "  -o, --output DIR     output directory (default out/calibrate)\n"
    "  --json               JSON on stdout instead of the tables\n"
    "  --quiet              no progress, no file list\n"
    "  --threads N          threads of each bench comparison (default 0: every core);\n"
    "                       the result does not depend on it\n"
    "  --loo refit|linear|none  leave-one-out: refit (default: a full refit\n"
    "                       without each point), linear (one Gauss-Newton step\n"
    "                       from the fit without the point, no model evaluation)\n"
    "                       or none\n"
    "  --max-iter N         iterations of each fit (default 50)\n"
    "  --step DEG           angular resolution of the model (default 1)\n"
    "  --skip-bad           leave malformed or out-of-range bench rows out\n"
    "  --no-plots           no pictures\n\n"
    "The fit uses the bench points the model operates at with the starting values;\n"
    "it needs one more of them than keys to fit. Exit 0 done (also when the fit\n"
    "stops at the iteration limit: the status says so); 1 an output failed;\n"
    "2 bad input.\n";

typedef struct calibrate_opts {
    const char *measured, *fit, *design, *out, *loo;
    int json, quiet, threads, max_iter, skip_bad, no_plots;
    double step_deg;
} calibrate_opts;

static int parse_calibrate(int argc, char **argv, calibrate_opts *o, cb_calibrate_settings *s)
{
    memset(o, 0, sizeof *o);
    o->out = "out/calibrate";
    o->step_deg = 1.0;
    o->max_iter = 50;
    o->loo = "refit";
    const cli_opt opts[] = {
        {"--measured", NULL, CLI_TEXT, &o->measured},
        {"--fit", NULL, CLI_TEXT, &o->fit},
        {"--design", "-d", CLI_TEXT, &o->design},
        {"--output", "-o", CLI_TEXT, &o->out},
        {"--threads", NULL, CLI_INT, &o->threads, 0, 4096},
        {"--loo", NULL, CLI_TEXT, &o->loo},
        {"--max-iter", NULL, CLI_INT, &o->max_iter, 1, 100000},
        {"--step", NULL, CLI_REAL, &o->step_deg, 0.01, 10.0},
        {"--skip-bad", NULL, CLI_FLAG, &o->skip_bad},
        {"--no-plots", NULL, CLI_FLAG, &o->no_plots},
        {"--json", NULL, CLI_FLAG, &o->json},
        {"--quiet", NULL, CLI_FLAG, &o->quiet},
    };
    int rc = cli_parse("calibrate", argc, argv, opts, sizeof opts / sizeof opts[0]);
    if (rc != CLI_OK)
        return rc;
    if (!o->measured)
        return cli_fail(CLI_USAGE, "calibrate: --measured FILE.csv is required (see camboost calibrate --help)");
    if (!o->fit)
        return cli_fail(CLI_USAGE, "calibrate: --fit SECTION.KEY[,...] is required (see camboost calibrate --help)");
    if (!o->out[0])
        return cli_fail(CLI_USAGE, "calibrate: -o needs a directory");
    cb_calibrate_settings_default(s);
    if (strcmp(o->loo, "refit") == 0)
        s->loo = CB_CALIBRATE_LOO_REFIT;
    else if (strcmp(o->loo, "linear") == 0)
        s->loo = CB_CALIBRATE_LOO_LINEAR;
    else if (strcmp(o->loo, "none") == 0)
        s->loo = CB_CALIBRATE_LOO_NONE;
    else
        return cli_fail(CLI_USAGE, "--loo '%s': not refit, linear or none", o->loo);
    s->measured = o->measured;
    s->fit = o->fit;
    s->threads = o->threads;
    s->max_iterations = o->max_iter;
    s->step = o->step_deg * CB_DEG;
    s->skip_bad = o->skip_bad;
    return CLI_OK;
}

/* The evaluation count on a terminal, after a second, ~10 times a second. */
typedef struct counter {
    int enabled, shown;
    double t0, last;
} counter;

static double now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

static void tick(void *ctx, int evaluations)
{
    counter *c = ctx;
    if (!c->enabled)
        return;
    const double t = now();
    if (t - c->t0 > 1.0 && t - c->last > 0.1) {
        c->last = t;
        c->shown = 1;
        fprintf(stderr, "\rcalibrate: %d model evaluations, %.1f s ", evaluations, t - c->t0);
        fflush(stderr);
    }
}

static double val(const char *table, const void *rec, const char *name)
{
    const cb_field_table *t = cb_field_table_find(table);
    return cb_field_value(t, cb_field_find(t, name), rec); /* output units */
}

static void print_tables(const calibrate_opts *o, const cb_calibrate *r, const cb_write_report *rep)
{
    char s[6][32];
    printf("calibrate %s against design %s: %d bench point%s in the fit, %d parameter%s\n",
           r->measured, r->design_name, r->npoints, r->npoints == 1 ? "" : "s", r->nparams,
           r->nparams == 1 ? "" : "s");
    printf("fit: %s after %g iteration%s, %g model evaluations; cost %.6g -> %.6g "
           "(rms error %s %% -> %s %%)\n\n",
           r->status, val("calibrate", r, "iterations"), r->iterations == 1 ? "" : "s",
           val("calibrate", r, "evaluations"), val("calibrate", r, "cost_before"),
           val("calibrate", r, "cost_after"), cli_num(s[0], 32, "%.3f", val("calibrate", r, "rms_error_before_pct")),
           cli_num(s[1], 32, "%.3f", val("calibrate", r, "rms_error_after_pct")));
    printf("%-44s %14s %12s %14s  %s\n", "parameter", "value", "std error", "initial", "unit");
    for (int i = 0; i < r->nparams; i++) {
        const cb_calibrate_param *p = &r->params[i];
        snprintf(s[0], 32, "%.6g", val("calibrate_param", p, "value"));
        const double se = val("calibrate_param", p, "std_error");
        if (isfinite(se))
            snprintf(s[1], 32, "%.3g", se);
        else
            snprintf(s[1], 32, "-");
        snprintf(s[2], 32, "%.6g", val("calibrate_param", p, "initial"));
        printf("%-44s %14s %12s %14s  %s%s\n", p->name, s[0], s[1], s[2], p->unit,
               p->at_bound ? "  (at a bound)" : "");
    }
    if (r->nparams > 1) {
        printf("\ncorrelation:\n");
        for (int i = 0; i < r->nparams; i++) {
            printf("  %-44s", r->params[i].name);
            for (int k = 0; k < r->nparams; k++)
                printf(" %7s", cli_num(s[0], 32, "%+.3f", val("calibrate_corr", &r->corr[i * r->nparams + k], "correlation")));
            printf("\n");
        }
    }
    printf("\nSimulated vs measured value errors (eq. 15), in %%:\n");
    printf("%-10s %9s %9s %9s %9s\n", "", "pressure", "", "flow", "");
    printf("%-10s %9s %9s %9s %9s\n", "", "before", "after", "before", "after");
    static const char *const rows[3][2] = {{"min", "min_pct"}, {"max", "max_pct"}, {"average", "mean_pct"}};
    for (int k = 0; k < 3; k++)
        printf("%-10s %9s %9s %9s %9s\n", rows[k][0],
               cli_num(s[0], 32, "%.2f", val("calibrate_table1", &r->table1[0], rows[k][1])),
               cli_num(s[1], 32, "%.2f", val("calibrate_table1", &r->table1[2], rows[k][1])),
               cli_num(s[2], 32, "%.2f", val("calibrate_table1", &r->table1[1], rows[k][1])),
               cli_num(s[3], 32, "%.2f", val("calibrate_table1", &r->table1[3], rows[k][1])));
    if (r->loo_mode != CB_CALIBRATE_LOO_NONE) {
        printf("\nLeave-one-out prediction errors (%s), in %%:\n",
               r->loo_mode == CB_CALIBRATE_LOO_REFIT ? "a full refit without each point"
                                                     : "one Gauss-Newton step without each point");
        printf("%-10s %9s %9s\n", "", "pressure", "flow");
        static const char *const st[3][2] = {{"min", "min"}, {"max", "max"}, {"average", "mean"}};
        const cb_field_table *t = cb_field_table_find("calibrate");
        const cb_field *fp = cb_field_find(t, "loo_pressure_error_pct"), *fq = cb_field_find(t, "loo_flow_error_pct");
        for (int k = 0; k < 3; k++) {
            const cb_field *sp = cb_field_find(fp->sub, st[k][1]);
            printf("%-10s %9s %9s\n", st[k][0],
                   cli_num(s[0], 32, "%.2f", cb_field_value(fp->sub, sp, &r->loo_pressure)),
                   cli_num(s[1], 32, "%.2f", cb_field_value(fq->sub, sp, &r->loo_flow)));
        }
    }
    if (!o->quiet)
        cli_print_files(o->out, rep);
}

static int print_json(const cb_calibrate *r, const char *dir, const cb_write_report *rep)
{
    char ini[1200];
    snprintf(ini, sizeof ini, "%s/calibrated.ini", dir);
    cb_json *j = cb_json_new();
    cb_status st = j ? cb_calibrate_json(r, j, NULL) : CB_ERR_NOMEM;
    if (st == CB_OK)
        st = cb_json_add_text(j, "calibrated_design", ini);
    if (st == CB_OK && (st = cli_json_add_files(j, dir, rep)) == CB_OK)
        st = cb_json_write(stdout, j, NULL);
    cb_json_free(j);
    return st == CB_OK ? CLI_OK : cli_fail(CLI_FAIL, "stdout: JSON output failed");
}

int cmd_calibrate(int argc, char **argv)
{
    if (cli_help(argc, argv, calibrate_help))
        return CLI_OK;
    calibrate_opts o;
    cb_calibrate_settings s;
    int rc = parse_calibrate(argc, argv, &o, &s);
    if (rc != CLI_OK)
        return rc;
    cb_design d;
    if ((rc = cli_load_design(o.design, &d)) != CLI_OK)
        return rc;
    counter c = {.enabled = !o.quiet && !o.json && isatty(STDERR_FILENO)};
    c.t0 = c.last = now();
    s.tick = tick;
    s.tick_ctx = &c;
    cb_calibrate r;
    cb_error err;
    cb_status st = cb_calibrate_run(&d, &s, &r, &err);
    if (c.shown)
        fprintf(stderr, "\r%*s\r", 60, "");
    if (st != CB_OK) {
        if (err.status == CB_ERR_SYNTAX && !o.skip_bad)
            return cli_fail(CLI_USAGE, "%s (--skip-bad to leave bad rows out)", err.message);
        static const char *const map[][2] = {{"calibrate.fit", "--fit"}, {"calibrate.measured", "--measured"}};
        return cli_fail_err_map(st == CB_ERR_NOMEM ? CLI_FAIL : CLI_USAGE, &err, map, 2);
    }
    cb_write_options wo;
    cb_write_options_default(&wo);
    wo.plots = !o.no_plots;
    cb_write_report rep;
    if ((rc = cli_lock_dir(o.out)) == CLI_OK) /* else another run writes there (reported) */
        rc = cli_written(cb_calibrate_write(&r, o.out, &wo, &rep, &err), &err, o.quiet ? NULL : &rep);
    if (rc == CLI_OK && o.json)
        rc = print_json(&r, o.out, &rep);
    else if (rc == CLI_OK)
        print_tables(&o, &r, &rep);
    cb_calibrate_free(&r);
    return rc;
}
