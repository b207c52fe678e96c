/* camboost CLI: `compare`, bench measurements against the simulation
 * (paper §4.4, figs. 19–20, table 1, eq. 15). */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "camboost/camboost.h"
#include "cli.h"
#include "progress.h"

static const char compare_help[] =
    "usage: camboost compare --measured FILE.csv [-d FILE] [-o DIR] [--skip-bad]\n"
    "                        [--no-plots] [--json] [--quiet] [--step DEG]\n\n"
    "Simulate every bench point at its measured inlet conditions (p1, Q1, p3,\n"
    "temperature; the forward form, as --p1 --q1 of `camboost point`) and compare\n"
    "the simulated outlet pressure p2 and flow Q2 with the measured ones, by\n"
    "eq. 15 of the paper: error % = 100 (x_sim - x_exp) / x_exp. Prints table 1\n"
    "(min / max / average of the errors) and a per-point table; writes\n"
    "DIR/compare.csv and the pictures of figs. 19-20 (DIR/compare_pressure.png,\n"
    "DIR/compare_flow.png, with .svg and the gnuplot .gp scripts).\n\n"
    "  --measured FILE.csv  bench points: a header row, then one row per point.\n"
    "                       Columns by name, any order, others ignored, '#' lines\n"
    "                       skipped: p1_bar, q1_lpm (measured inlet), p2_bar,\n"
    "                       q2_lpm (measured outlet); optional p3_bar (default 20)\n"
    "                       and temp_c (default 50; also for an empty field)\n"
    "  -d, --design FILE    design file (default: the built-in reference)\n"
    "  -o, --output DIR     output directory (default out/compare)\n"
    "  --skip-bad           leave malformed or out-of-range rows out (each is\n"
    "                       reported with its line) instead of failing\n"
    "  --no-plots           no pictures\n"
    "  --json               JSON on stdout instead of the tables\n"
    "  --quiet              no progress bar, no per-point table, no file list\n"
    "  --step DEG           angular resolution of the model (default 1)\n\n"
    "Points the model finds inoperable or does not converge on are listed and\n"
    "left out of the statistics (ok, counterproductive and cavitating points are\n"
    "counted). A bad row fails the command (exit 2) before anything is written.\n"
    "Exit 0 done; 1 no point could be simulated, or an output failed; 2 bad input.\n";

typedef struct compare_opts {
    const char *measured, *design, *out;
    int skip_bad, no_plots, json, quiet;
    double step_deg;
} compare_opts;

static int parse_compare(int argc, char **argv, compare_opts *o)
{
    memset(o, 0, sizeof *o);
    o->out = "out/compare";
    o->step_deg = 1.0;
    const cli_opt opts[] = {
        {"--measured", NULL, CLI_TEXT, &o->measured},
        {"--design", "-d", CLI_TEXT, &o->design},
        {"--output", "-o", CLI_TEXT, &o->out},
        {"--step", NULL, CLI_REAL, &o->step_deg, 0.01, 10.0},
        {"--skip-bad", NULL, CLI_FLAG, &o->skip_bad},
        {"--no-plots", NULL, CLI_FLAG, &o->no_plots},
        {"--json", NULL, CLI_FLAG, &o->json},
        {"--quiet", NULL, CLI_FLAG, &o->quiet},
    };
    int rc = cli_parse("compare", argc, argv, opts, sizeof opts / sizeof opts[0]);
    if (rc != CLI_OK)
        return rc;
    if (!o->measured)
        return cli_fail(CLI_USAGE, "compare: --measured FILE.csv is required (see camboost compare --help)");
    if (!o->out[0])
        return cli_fail(CLI_USAGE, "compare: -o needs a directory");
    return CLI_OK;
}

static void tick(void *ctx) { progress_add(ctx, 1); }

static double val(const cb_compare_point *p, const char *name)
{
    const cb_field_table *t = cb_field_table_find("compare_point");
    return cb_field_value(t, cb_field_find(t, name), p); /* output units */
}

static void print_tables(const compare_opts *o, const cb_compare *r, const cb_write_report *rep)
{
    char s[4][32];
    printf("compare %s against design %s: %d bench point%s (%d skipped row%s), %d in the statistics\n",
           r->measured, r->design, r->n, r->n == 1 ? "" : "s", r->nskipped,
           r->nskipped == 1 ? "" : "s", r->nincluded);
    if (!o->quiet) {
        printf("\n line   p1 bar  Q1 L/min  p3 bar  T degC |  p2 meas   p2 sim   err %% | "
               "Q2 meas  Q2 sim   err %% | status\n");
        for (int i = 0; i < r->n; i++) {
            const cb_compare_point *p = &r->points[i];
            printf("%5d %8.2f %9.3f %7.2f %7.1f | %8.2f %8s %7s | %7.3f %7s %7s | %s%s\n",
                   p->measured.line, val(p, "p1_bar"), val(p, "q1_lpm"), val(p, "p3_bar"),
                   val(p, "temp_c"), val(p, "p2_measured_bar"),
                   cli_num(s[0], 32, "%.2f", val(p, "p2_simulated_bar")),
                   cli_num(s[1], 32, "%+.2f", val(p, "pressure_error_pct")), val(p, "q2_measured_lpm"),
                   cli_num(s[2], 32, "%.3f", val(p, "q2_simulated_lpm")),
                   cli_num(s[3], 32, "%+.2f", val(p, "flow_error_pct")),
                   cb_point_status_name(p->status), p->included ? "" : " (excluded)");
        }
    }
    printf("\nSimulated vs measured value errors (eq. 15: 100 (sim - exp) / exp), %d point%s:\n",
           r->nincluded, r->nincluded == 1 ? "" : "s");
    printf("%-12s %9s %9s\n", "error in %", "pressure", "flow");
    printf("%-12s %9s %9s\n", "min", cli_num(s[0], 32, "%.2f", r->pressure.min), cli_num(s[1], 32, "%.2f", r->flow.min));
    printf("%-12s %9s %9s\n", "max", cli_num(s[0], 32, "%.2f", r->pressure.max), cli_num(s[1], 32, "%.2f", r->flow.max));
    printf("%-12s %9s %9s\n", "average", cli_num(s[0], 32, "%.2f", r->pressure.mean), cli_num(s[1], 32, "%.2f", r->flow.mean));
    if (r->n > r->nincluded) {
        printf("\nExcluded from the statistics (%d, no simulated outlet to compare):\n", r->n - r->nincluded);
        for (int i = 0; i < r->n; i++) {
            const cb_compare_point *p = &r->points[i];
            if (!p->included)
                printf("  line %d: %s%s%s\n", p->measured.line, cb_point_status_name(p->status),
                       p->reason[0] ? ": " : "", p->reason);
        }
    }
    if (r->nskipped > 0) {
        printf("\nSkipped rows (%d, --skip-bad):\n", r->nskipped);
        for (int i = 0; i < r->nskipped; i++)
            printf("  %s\n", r->skipped[i].message);
    }
    if (!o->quiet)
        cli_print_files(o->out, rep);
}

/* `compare --json`: the "compare" field table, then the files written. */
static int print_json(const cb_compare *r, const char *dir, const cb_write_report *rep)
{
    cb_json *j = cb_json_new();
    cb_status st = j ? cb_json_add_record(j, NULL, cb_field_table_find("compare"), r, NULL) : CB_ERR_NOMEM;
    if (st == CB_OK && (st = cli_json_add_files(j, dir, rep)) == CB_OK)
        st = cb_json_write(stdout, j, NULL);
    cb_json_free(j);
    return st == CB_OK ? CLI_OK : cli_fail(CLI_FAIL, "stdout: JSON output failed");
}

int cmd_compare(int argc, char **argv)
{
    if (cli_help(argc, argv, compare_help))
        return CLI_OK;
    compare_opts o;
    int rc = parse_compare(argc, argv, &o);
    if (rc != CLI_OK)
        return rc;
    cb_design d;
    cb_model *m;
    if ((rc = cli_load_model(o.design, o.step_deg, &d, &m)) != CLI_OK)
        return rc;
    cb_error err;
    /* Read and check everything before anything is written. */
    cb_bench b;
    if (cb_bench_load(m, o.measured, o.skip_bad, &b, &err) != CB_OK) {
        /* the hint only where it helps: bad rows that --skip-bad leaves out
         * with points to spare, not a file refused as a whole (a missing
         * column, no rows, NUL bytes, not text) */
        cb_bench b2;
        const int rows_only = !o.skip_bad && err.status == CB_ERR_SYNTAX &&
                              cb_bench_load(m, o.measured, 1, &b2, NULL) == CB_OK;
        if (rows_only)
            cb_bench_free(&b2);
        cb_model_free(m);
        if (rows_only)
            return cli_fail(CLI_USAGE, "%s (--skip-bad to leave bad rows out)", err.message);
        return cli_fail_err(err.status == CB_ERR_NOMEM ? CLI_FAIL : CLI_USAGE, &err);
    }
    progress *pg = progress_start("compare", b.n, o.quiet || o.json);
    cb_compare r;
    cb_status st = cb_compare_run(m, &b, CB_LOSS_ALL, tick, pg, &r, &err);
    progress_end(pg);
    cb_model_free(m);
    cb_bench_free(&b);
    if (st != CB_OK)
        return cli_fail_err(st == CB_ERR_NOMEM ? CLI_FAIL : CLI_USAGE, &err);
    cb_write_options wo;
    cb_write_options_default(&wo);
    wo.plots = !o.no_plots;
    cb_write_report rep;
    if ((rc = cli_lock_dir(o.out)) == CLI_OK) /* else another run writes there (reported) */
        rc = cli_written(cb_compare_write(&r, o.out, &wo, &rep, &err), &err, o.quiet ? NULL : &rep);
    if (rc == CLI_OK && o.json)
        rc = print_json(&r, o.out, &rep);
    else if (rc == CLI_OK)
        print_tables(&o, &r, &rep);
    if (rc == CLI_OK && r.nincluded == 0)
        rc = cli_fail(CLI_FAIL, "compare: no bench point could be simulated (every point inoperable or not converged)");
    cb_compare_free(&r);
    return rc;
}
