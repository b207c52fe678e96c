/* camboost CLI: `map`, the (p1, Q1) maps of paper §4.1–4.2 (figs. 13–16).
 * The library solves, classifies and writes the map (cb_map_run,
 * cb_map_write, cb_map_summary_add); this file parses the options, shows a
 * progress bar and prints the summary. */
#include <stdio.h>
#include <string.h>

#include "camboost/camboost.h"
#include "camboost/output.h"
#include "camboost/study.h"
#include "camboost/units.h"
#include "cli.h"
#include "progress.h"

/* Per axis: a map from the command line stays within a million points. */
#define GRID_N_MAX 1000

static const char map_help[] =
    "usage: camboost map [-d FILE] [--p1 FROM:TO:N] [--q1 FROM:TO:N] [--p3 BAR] [--temp C]\n"
    "                    [--thermal] [-o DIR] [--threads N] [--step DEG] [--range NAME=MIN:MAX]...\n"
    "                    [--hdf5] [--no-plots] [--quiet] [--json]\n\n"
    "Solve the booster over a grid of inlet pressure p1 and inlet flow Q1 (paper\n"
    "§4.1-4.2, figs. 13-16) and write, in DIR:\n"
    "  map.csv              one row per point: status, p2, Q2, Q3, speed, ratios,\n"
    "                       efficiency, ripple, minimum p3, every loss in W, powers,\n"
    "                       operating region\n"
    "  map.combi.txt        efficiency, pressure ratio, p2 and Q2 tables for\n"
    "                       Modelica's CombiTable2D (SI units)\n"
    "  map.h5               with --hdf5: map.csv's columns as HDF5 datasets\n"
    "                       (n_Q1 x n_p1) with their units\n"
    "  map.dat              the same grid for gnuplot (blank line between Q1 rows)\n"
    "  map_efficiency.*     transformation efficiency p2 Q2 / (p1 Q1)  (fig. 13)\n"
    "  map_pressure_ratio.* pressure increase ratio p2/p1              (fig. 14)\n"
    "  map_q2.*             outlet flow Q2                             (fig. 15)\n"
    "  map_regions.*        inoperable / counter-productive / valid, with the\n"
    "                       minimum-p3 cavitation contours             (fig. 16)\n"
    "  (.gp gnuplot script, .png and .svg for each picture)\n\n"
    "  --p1 FROM:TO:N     inlet pressure grid in bar, ends included (default 50:400:41)\n"
    "  --q1 FROM:TO:N     inlet flow grid in L/min, ends included (default 2:80:41)\n"
    "                     N from 1 to 1000; N = 1 needs FROM = TO\n"
    "  --p3 BAR           low-pressure port and case (default 20)\n"
    "  --temp C           oil temperature (default 50)\n"
    "  --thermal          oil properties at the mean oil temperature the losses give\n"
    "                     (iterated per point; the outlet temperatures t2_c, t3_c are\n"
    "                     in map.csv either way)\n"
    "  -d, --design FILE  design file (default: the built-in reference)\n"
    "  -o, --output DIR   output directory (default out/map)\n"
    "  --threads N        worker threads, 0 = every core (default 0); the results\n"
    "                     do not depend on it\n"
    "  --step DEG         angular resolution of the model (default 1)\n"
    "  --range NAME=MIN:MAX  fixed colour range of a picture, the same for two designs\n"
    "                     set side by side: efficiency (0..1), pressure_ratio, q2\n"
    "                     (L/min); repeat for each picture (default: the data range)\n"
    "  --hdf5             also write map.h5 (needs a camboost built with HDF5)\n"
    "  --no-plots         data only, no gnuplot scripts or pictures\n"
    "  --quiet            no progress bar\n"
    "  --json             summary as JSON on stdout\n\n"
    "Pressures are gauge. Without gnuplot the data and scripts are still written and a\n"
    "warning says why there are no pictures. The best point is the most efficient ok one.\n"
    "Exit 0 success, 1 computation or output failed, 2 bad input.\n";

typedef struct map_opts {
    const char *design, *outdir;
    cb_map_settings s;
    cb_write_options wo;
    double step_deg;
    int no_plots, quiet, json, hdf5;
} map_opts;

/* --p1 in bar, --q1 in L/min, FROM:TO:N. */
static int parse_grid(const char *opt, const char *text, void *target)
{
    cb_grid *g = target;
    cb_error err;
    if (cb_grid_parse(text, strcmp(opt, "--p1") == 0 ? CB_BAR : CB_LPM, g, &err) != CB_OK)
        return cli_fail(CLI_USAGE, "map: %s %s", opt, err.message);
    if (g->n > GRID_N_MAX)
        return cli_fail(CLI_USAGE, "map: %s '%s': N = %d is above %d", opt, text, g->n,
                        GRID_N_MAX);
    return CLI_OK;
}

/* --range NAME=MIN:MAX into the write options' colour range NAME (cli.h). */
int cli_parse_range(const char *opt, const char *text, void *target)
{
    cb_write_options *wo = target;
    static const char *const names[] = {"efficiency", "pressure_ratio", "q2"};
    cb_plot_range *r[] = {&wo->map_efficiency, &wo->map_pressure_ratio, &wo->map_q2};
    const char *eq = strchr(text, '='), *colon = eq ? strchr(eq, ':') : NULL;
    size_t k = 0;
    while (eq && k < 3 && (strlen(names[k]) != (size_t)(eq - text) || strncmp(text, names[k], (size_t)(eq - text))))
        k++;
    if (!eq || k == 3)
        return cli_fail(CLI_USAGE, "%s '%s': give NAME=MIN:MAX, NAME one of efficiency, "
                        "pressure_ratio, q2", opt, text);
    char lo[64], hi[64];
    double a, b;
    if (!colon || (size_t)(colon - eq - 1) >= sizeof lo || strlen(colon + 1) >= sizeof hi)
        return cli_fail(CLI_USAGE, "%s '%s': give NAME=MIN:MAX", opt, text);
    snprintf(lo, sizeof lo, "%.*s", (int)(colon - eq - 1), eq + 1);
    snprintf(hi, sizeof hi, "%s", colon + 1);
    if (cli_parse_real(opt, lo, -1e12, 1e12, &a) != CLI_OK || cli_parse_real(opt, hi, -1e12, 1e12, &b) != CLI_OK)
        return CLI_USAGE;
    if (!(b > a))
        return cli_fail(CLI_USAGE, "%s '%s': MIN %g is not below MAX %g", opt, text, a, b);
    r[k]->min = a;
    r[k]->max = b;
    return CLI_OK;
}

static int parse_map(int argc, char **argv, map_opts *o)
{
    memset(o, 0, sizeof *o);
    cb_map_settings_default(&o->s);
    cb_write_options_default(&o->wo);
    o->outdir = "out/map";
    o->step_deg = 1.0;
    const cli_opt opts[] = {
        {"--p1", NULL, CLI_CUSTOM, &o->s.p1, .parse = parse_grid},
        {"--q1", NULL, CLI_CUSTOM, &o->s.q1, .parse = parse_grid},
        {"--p3", NULL, CLI_REAL, &o->s.base.p3, 0.0, 1000.0, CB_BAR},
        {"--temp", NULL, CLI_REAL, &o->s.base.temp, -273.0, 1000.0, 1.0, CB_ZERO_CELSIUS_K},
        {"--thermal", NULL, CLI_FLAG, &o->s.base.thermal},
        {"--design", "-d", CLI_TEXT, &o->design},
        {"--output", "-o", CLI_TEXT, &o->outdir},
        {"--threads", NULL, CLI_INT, &o->s.threads, 0, 4096},
        {"--step", NULL, CLI_REAL, &o->step_deg, 0.01, 10.0},
        {"--range", NULL, CLI_CUSTOM, &o->wo, .parse = cli_parse_range},
        {"--hdf5", NULL, CLI_FLAG, &o->hdf5},
        {"--no-plots", NULL, CLI_FLAG, &o->no_plots},
        {"--quiet", NULL, CLI_FLAG, &o->quiet},
        {"--json", NULL, CLI_FLAG, &o->json},
    };
    int rc = cli_parse("map", argc, argv, opts, sizeof opts / sizeof opts[0]);
    if (rc != CLI_OK)
        return rc;
    /* p1 above p3, flows above 0 and the upper limits: cb_map_run checks
     * every grid point (cb_conditions_check) before solving any */
    if (!o->outdir[0])
        return cli_fail(CLI_USAGE, "map: -o needs a directory");
    if (o->hdf5 && !cb_hdf5_available())
        return cli_fail(CLI_USAGE, "map: --hdf5: this camboost was built without HDF5 "
                                   "(libhdf5-dev)");
    return CLI_OK;
}

static void on_progress(void *ctx, size_t n) { progress_add(ctx, n); }

static int print_json(const map_opts *o, const cb_map *map, const cb_model *m,
                      const cb_write_report *rep, const char *plots)
{
    cb_error err;
    cb_json *j = cb_json_new();
    cb_status st = j ? cb_map_summary_add(j, map, m, &err) : CB_ERR_NOMEM;
    if (st == CB_OK)
        st = cli_json_add_files(j, o->outdir, rep);
    if (st == CB_OK)
        st = cb_json_add_text(j, "plots", plots);
    if (st == CB_OK && rep->warning[0])
        st = cb_json_add_text(j, "plots_note", rep->warning);
    if (st == CB_OK)
        st = cb_json_write(stdout, j, &err);
    cb_json_free(j);
    return st == CB_OK ? CLI_OK : cli_fail(CLI_FAIL, "map: JSON summary: %s", cb_status_text(st));
}

static void print_text(const map_opts *o, const cb_map *map, const cb_design *d,
                       const cb_write_report *rep)
{
    const cb_map_settings *s = &o->s;
    printf("map of design %s, %g degC, p3 = %g bar: p1 %g..%g bar (%d) x Q1 %g..%g L/min "
           "(%d) = %zu points\n  ",
           d->name, s->base.temp - CB_ZERO_CELSIUS_K, s->base.p3 / CB_BAR, s->p1.from / CB_BAR,
           s->p1.to / CB_BAR, s->p1.n, s->q1.from / CB_LPM, s->q1.to / CB_LPM, s->q1.n,
           (size_t)map->n_p1 * (size_t)map->n_q1);
    for (int k = 0; k < CB_POINT_STATUS_COUNT; k++)
        printf("%s%s %zu", k ? ", " : "", cb_point_status_name((cb_point_status)k),
               map->status_count[k]);
    putchar('\n');
    const cb_point *b = map->best >= 0 ? &map->points[map->best] : NULL;
    if (b)
        printf("  best efficiency %.4f at p1 = %g bar, Q1 = %g L/min (p2 = %.2f bar, Q2 = %.3f "
               "L/min)\n", b->efficiency, b->p1 / CB_BAR, b->q1 / CB_LPM, b->p2 / CB_BAR,
               b->q2 / CB_LPM);
    printf("  wrote in %s:", o->outdir);
    for (size_t k = 0; k < rep->nfiles; k++)
        printf(" %s", rep->files[k]);
    printf("\n");
}

int cmd_map(int argc, char **argv)
{
    if (cli_help(argc, argv, map_help))
        return CLI_OK;
    map_opts o;
    int rc = parse_map(argc, argv, &o);
    if (rc != CLI_OK)
        return rc;
    cb_design d;
    cb_model *m;
    if ((rc = cli_load_model(o.design, o.step_deg, &d, &m)) != CLI_OK)
        return rc;

    progress *bar = progress_start("map", (size_t)o.s.p1.n * (size_t)o.s.q1.n, o.quiet);
    o.s.progress = bar ? on_progress : NULL;
    o.s.progress_ctx = bar;
    cb_map map;
    cb_error err;
    cb_status st = cb_map_run(m, &o.s, &map, &err);
    progress_end(bar);
    if (st != CB_OK) {
        cb_model_free(m);
        return cli_fail_err(st == CB_ERR_INPUT || st == CB_ERR_RANGE ? CLI_USAGE : CLI_FAIL, &err);
    }

    cb_write_options wo = o.wo;
    wo.plots = !o.no_plots;
    wo.hdf5 = o.hdf5;
    cb_write_report rep;
    if ((rc = cli_lock_dir(o.outdir)) != CLI_OK) {
        /* another run writes there (reported) */
    } else if (cb_map_write(&map, m, o.outdir, &wo, &rep, &err) != CB_OK) {
        rc = cli_fail_err(CLI_FAIL, &err);
    } else {
        if (rep.warning[0])
            fprintf(stderr, "camboost: warning: map: %s\n", rep.warning);
        int scripts = 0;
        for (size_t k = 0; k < rep.nfiles; k++)
            scripts |= strstr(rep.files[k], ".gp") != NULL;
        const char *plots = o.no_plots || !scripts ? "skipped"
                            : rep.images           ? "rendered"
                                                   : "scripts only";
        if (o.json)
            rc = print_json(&o, &map, m, &rep, plots);
        else
            print_text(&o, &map, &d, &rep);
    }
    cb_map_free(&map);
    cb_model_free(m);
    return rc;
}
