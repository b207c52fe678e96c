/* camboost CLI: `optimize` - design optimisation with NLopt (camboost/optimize.h). */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "camboost/camboost.h"
#include "camboost/output.h"
#include "cli.h"
#include "progress.h"

static const char optimize_help[] =
    "usage: camboost optimize -c STUDY.ini [-o DIR] [--json] [--threads N] [--quiet]\n"
    "                         [--no-plots] [--p1 FROM:TO:N] [--q1 FROM:TO:N]\n\n"
    "Optimise a design over its duty cycle: the free keys of the study file within\n"
    "their bounds, every combination of its integer choices, an objective\n"
    "(duty-weighted efficiency, mass, envelope, outlet ripple or a weighted sum) and\n"
    "constraints (ratio, pressure angle, undercut, cavitation, speed, outer\n"
    "diameter, mass), by an NLopt global stage then a local constrained stage,\n"
    "reproducible from the study's seed. With -o: best.ini (ready for\n"
    "camboost point -d), history.csv (every evaluation), summary.csv,\n"
    "constraints.csv, duty.csv, free.csv, evaluations.csv, the convergence\n"
    "picture, pareto.csv and its picture (pareto = mass or ripple), and compare/\n"
    "(the reference and best designs side by side: camboost diff).\n"
    "The study file's keys are in the README (Optimisation).\n\n"
    "  -c, --config FILE  the study file (required)\n"
    "  -o, --output DIR   write the results into DIR\n"
    "  --json             print the result as JSON\n"
    "  --threads N        map worker threads of the side-by-side maps (default: every core)\n"
    "  --quiet            no progress bar\n"
    "  --no-plots         with -o: data only, no gnuplot scripts or pictures\n"
    "  --p1 FROM:TO:N     side-by-side maps: inlet pressure grid in bar (default 50:400:41)\n"
    "  --q1 FROM:TO:N     side-by-side maps: inlet flow grid in L/min (default 2:80:41)\n";

static void on_progress(void *ctx, size_t n) { progress_add(ctx, n); }

/* --p1 in bar, --q1 in L/min, FROM:TO:N (as `map`). */
static int parse_grid(const char *opt, const char *text, void *target)
{
    cb_error err;
    if (cb_grid_parse(text, strcmp(opt, "--p1") == 0 ? CB_BAR : CB_LPM, target, &err) != CB_OK)
        return cli_fail(CLI_USAGE, "optimize: %s %s", opt, err.message);
    if (((cb_grid *)target)->n > 1000)
        return cli_fail(CLI_USAGE, "optimize: %s '%s': N is above 1000", opt, text);
    return CLI_OK;
}

static void print_text(const cb_optimize_result *r, const char *best_path,
                       const cb_write_report *rep, const char *outdir)
{
    const cb_field_table *t = cb_field_table_find("optimize_summary");
    const cb_field *u = cb_field_find(t, "objective_unit");
    const char *unit = cb_field_text(t, u, r);
    printf("optimize: objective %s, %d evaluations, %d combination%s\n",
           cb_field_text(t, cb_field_find(t, "objective"), r), r->evaluations, r->ncombos,
           r->ncombos == 1 ? "" : "s");
    printf("  reference %.6g%s%s%s\n", r->reference_value, unit[0] ? " " : "", unit,
           r->reference_feasible ? "" : " (does not meet the constraints)");
    if (!r->found) {
        printf("  %s\n", r->message);
        return;
    }
    printf("  best      %.6g%s%s (evaluation %d)\n", r->best_value, unit[0] ? " " : "", unit,
           r->best_index);
    const cb_field_table *c = cb_field_table_find("optimize_constraint");
    for (int k = 0; k < r->nconstraints; k++) {
        const cb_optimize_constraint_row *row = &r->constraints[k];
        printf("  constraint %-24s %12.6g (limit %.6g%s%s) %s\n", row->name,
               cb_field_value(c, cb_field_find(c, "value"), row),
               cb_field_value(c, cb_field_find(c, "limit"), row), row->unit[0] ? " " : "", row->unit,
               row->satisfied ? "ok" : "BROKEN");
    }
    if (best_path)
        printf("  best design: %s\n", best_path);
    if (outdir) {
        printf("  wrote in %s:", outdir);
        for (size_t k = 0; k < rep->nfiles; k++)
            printf(" %s", rep->files[k]);
        printf("\n");
    }
}

int cmd_optimize(int argc, char **argv)
{
    if (cli_wants_help(argc, argv)) {
        fputs(optimize_help, stdout);
        return CLI_OK;
    }
    const char *config = NULL, *outdir = NULL;
    int json = 0, quiet = 0, no_plots = 0, threads = 0;
    cb_grid p1 = {0.0, 0.0, 0}, q1 = {0.0, 0.0, 0};
    const cli_opt opts[] = {
        {"--config", "-c", CLI_TEXT, &config},
        {"--output", "-o", CLI_TEXT, &outdir},
        {"--threads", NULL, CLI_INT, &threads, 0, 4096},
        {"--json", NULL, CLI_FLAG, &json},
        {"--quiet", NULL, CLI_FLAG, &quiet},
        {"--no-plots", NULL, CLI_FLAG, &no_plots},
        {"--p1", NULL, CLI_CUSTOM, &p1, .parse = parse_grid},
        {"--q1", NULL, CLI_CUSTOM, &q1, .parse = parse_grid},
    };
    int rc = cli_parse("optimize", argc, argv, opts, sizeof opts / sizeof opts[0]);
    if (rc != CLI_OK)
        return rc;
    if (!config || !config[0])
        return cli_fail(CLI_USAGE, "optimize: give the study file with -c STUDY.ini "
                                   "(see camboost optimize --help)");
    if (outdir && !outdir[0])
        return cli_fail(CLI_USAGE, "optimize: -o needs a directory");
    cb_optimize_settings *s = calloc(1, sizeof *s);
    cb_optimize_result *r = calloc(1, sizeof *r);
    if (!s || !r) {
        free(s);
        free(r);
        return cli_fail(CLI_FAIL, "optimize: out of memory");
    }
    cb_error err;
    s->threads = threads;
    s->map_p1 = p1;
    s->map_q1 = q1;
    if (cb_optimize_load(config, s, &err) != CB_OK) {
        free(s);
        free(r);
        return cli_fail_err(CLI_USAGE, &err);
    }
    if (outdir && (rc = cli_lock_dir(outdir)) != CLI_OK) {
        free(s);
        free(r);
        return rc;
    }
    size_t combos = 1;
    for (int i = 0; i < s->nchoices; i++)
        combos *= (size_t)s->choice[i].nlevels;
    const size_t total = 1 + combos * (size_t)(s->budget_global + s->budget_local) +
                         (s->pareto ? (size_t)s->pareto_points * (size_t)s->budget_local : 0);
    progress *bar = progress_start("optimize", total, quiet || json);
    s->progress = bar ? on_progress : NULL;
    s->progress_ctx = bar;
    cb_status st = cb_optimize_run(s, r, &err);
    progress_end(bar);
    free(s);
    if (st != CB_OK) {
        free(r);
        return cli_fail_err(CLI_FAIL, &err);
    }
    cb_write_report rep;
    memset(&rep, 0, sizeof rep);
    char best_path[1100] = "";
    if (outdir) {
        cb_write_options wo;
        cb_write_options_default(&wo);
        wo.plots = !no_plots;
        if (cb_optimize_write(r, outdir, &wo, &rep, &err) != CB_OK) {
            cb_optimize_free(r);
            free(r);
            return cli_fail_err(CLI_FAIL, &err);
        }
        cli_warn_report(&rep);
        if (r->found)
            cb_path_join(best_path, sizeof best_path, outdir, "best.ini", NULL);
    }
    if (json) {
        cb_json *j = cb_json_new();
        st = j ? cb_optimize_json_add(j, r, best_path[0] ? best_path : NULL, &err) : CB_ERR_NOMEM;
        if (st == CB_OK)
            st = cb_json_write(stdout, j, &err);
        cb_json_free(j);
        rc = st == CB_OK ? CLI_OK : cli_fail(CLI_FAIL, "optimize: JSON: %s", cb_status_text(st));
    } else {
        print_text(r, best_path[0] ? best_path : NULL, &rep, outdir);
    }
    /* no feasible design is a result, said clearly, but not a success */
    if (rc == CLI_OK && !r->found) {
        fprintf(stderr, "camboost: optimize: %s\n", r->message);
        rc = CLI_FAIL;
    }
    cb_optimize_free(r);
    free(r);
    return rc;
}
