/* camboost CLI: `sweep`, a design of experiments over design keys, each
 * design evaluated over its duty points (camboost/sweep.h). The library
 * reads the sweep file, runs (OpenMP threads, MPI ranks under mpirun),
 * journals, writes and summarises; this file parses the options, shows a
 * progress bar and prints. */
#include <stdio.h>
#include <string.h>

#include "camboost/camboost.h"
#include "camboost/output.h"
#include "camboost/sweep.h"
#include "cli.h"
#include "progress.h"

static const char sweep_help[] =
    "usage: camboost sweep -c SWEEP.ini [-o DIR] [--threads N] [--resume] [--hdf5]\n"
    "                      [--no-plots] [--quiet] [--json]\n\n"
    "Evaluate a design of experiments over design keys (full factorial, Latin\n"
    "hypercube or Sobol sequence), each design over its duty points, and write, in DIR:\n"
    "  sweep.csv        one row per design in index order: index, the varied keys,\n"
    "                   status and reason, duty-weighted efficiency, ratio range,\n"
    "                   ripple, p3 margin, speed, cam limits, envelope, mass\n"
    "  sweep.h5         with --hdf5: sweep.csv, effects and sensitivity as HDF5\n"
    "                   datasets (groups /sweep, /effects, /sensitivity)\n"
    "  effects.csv      main effects: the mean of each metric per level or quantile\n"
    "                   bin of each key\n"
    "  sensitivity.csv  first-order sensitivity indices (correlation ratio)\n"
    "  effects.*        main effects on the efficiency (.gp, .png, .svg)\n\n"
    "  -c, --config FILE  the sweep file: [sweep] design, method, samples, seed,\n"
    "                     step_deg; [vary] SECTION.KEY = FROM:TO | FROM:TO:N | A,B,C\n"
    "                     (e.g. cam.stroke_mm = 6:10:3); optional [duty-NAME]\n"
    "                     points (see the README, \"Sweeps\")\n"
    "  -o, --output DIR   output directory (default out/sweep)\n"
    "  --threads N        worker threads, 0 = every core (default 0); the files do\n"
    "                     not depend on it, nor on the number of MPI ranks\n"
    "  --resume           go on from DIR/sweep.journal, the designs a stopped run of\n"
    "                     the same sweep file completed (another study is refused)\n"
    "  --hdf5             also write sweep.h5 (needs a camboost built with HDF5)\n"
    "  --no-plots         data only, no gnuplot script or picture\n"
    "  --quiet            no progress bar\n"
    "  --json             summary as JSON on stdout\n\n"
    "On a cluster: mpirun -n N camboost sweep -c FILE -o DIR (rank 0 hands out the\n"
    "designs and writes the files). While running, every completed design is added\n"
    "to DIR/sweep.journal; sweep.csv is written at the end and the journal removed.\n"
    "Exit 0 success, 1 computation or output failed, 2 bad input.\n";

typedef struct sweep_opts {
    const char *config, *outdir;
    int threads, resume, no_plots, quiet, json, hdf5;
} sweep_opts;

static void on_progress(void *ctx, size_t n) { progress_add(ctx, n); }

static int print_json(const sweep_opts *o, const cb_sweep_result *r,
                      const cb_write_report *rep)
{
    char paths[CB_WRITE_MAX_FILES][1200];
    const char *files[CB_WRITE_MAX_FILES];
    for (size_t k = 0; k < rep->nfiles; k++) {
        snprintf(paths[k], sizeof paths[k], "%s/%s", o->outdir, rep->files[k]);
        files[k] = paths[k];
    }
    cb_error err;
    cb_json *j = cb_json_new();
    cb_status st = j ? cb_sweep_summary_add(j, r, &err) : CB_ERR_NOMEM;
    if (st == CB_OK)
        st = cb_json_add_texts(j, "files", files, rep->nfiles);
    if (st == CB_OK && rep->warning[0])
        st = cb_json_add_text(j, "plots_note", rep->warning);
    if (st == CB_OK)
        st = cb_json_write(stdout, j, &err);
    cb_json_free(j);
    return st == CB_OK ? CLI_OK : cli_fail(CLI_FAIL, "sweep: JSON summary: %s", cb_status_text(st));
}

static int run_sweep(int argc, char **argv)
{
    sweep_opts o;
    memset(&o, 0, sizeof o);
    o.outdir = "out/sweep";
    const cli_opt opts[] = {
        {"--config", "-c", CLI_TEXT, &o.config},
        {"--output", "-o", CLI_TEXT, &o.outdir},
        {"--threads", NULL, CLI_INT, &o.threads, 0, 4096},
        {"--resume", NULL, CLI_FLAG, &o.resume},
        {"--hdf5", NULL, CLI_FLAG, &o.hdf5},
        {"--no-plots", NULL, CLI_FLAG, &o.no_plots},
        {"--quiet", NULL, CLI_FLAG, &o.quiet},
        {"--json", NULL, CLI_FLAG, &o.json},
    };
    int rc = cli_parse("sweep", argc, argv, opts, sizeof opts / sizeof opts[0]);
    if (rc != CLI_OK)
        return rc;
    if (!o.config)
        return cli_fail(CLI_USAGE, "sweep: -c SWEEP.ini is required (see camboost sweep --help)");
    if (!o.outdir[0])
        return cli_fail(CLI_USAGE, "sweep: -o needs a directory");
    if (o.hdf5 && !cb_hdf5_available())
        return cli_fail(CLI_USAGE, "sweep: --hdf5: this camboost was built without HDF5 "
                                   "(libhdf5-dev)");

    static cb_sweep_settings s; /* large: not on the stack */
    cb_error err;
    cb_sweep_settings_default(&s);
    if (cb_sweep_load(o.config, &s, &err) != CB_OK)
        return cli_fail_err(CLI_USAGE, &err);
    s.threads = o.threads;
    s.resume = o.resume;
    const int root = cb_sweep_mpi_rank() == 0;
    if (root) {
        /* the other ranks wait in cb_sweep_run for this one: a failure here
         * stops them all */
        if ((rc = cli_lock_dir(o.outdir)) != CLI_OK) {
            cb_sweep_mpi_abort(rc);
            return rc;
        }
        if (cb_path_join(s.journal, sizeof s.journal, o.outdir, "sweep.journal", &err) != CB_OK) {
            rc = cli_fail_err(CLI_USAGE, &err);
            cb_sweep_mpi_abort(rc);
            return rc;
        }
    }
    const size_t n = cb_sweep_count(&s, &err);
    progress *bar = root ? progress_start("sweep", n, o.quiet) : NULL;
    s.progress = bar ? on_progress : NULL;
    s.progress_ctx = bar;
    cb_sweep_result r;
    cb_status st = cb_sweep_run(&s, &r, &err);
    progress_end(bar);
    if (st != CB_OK)
        return cli_fail_err(st == CB_ERR_INPUT || st == CB_ERR_RANGE ? CLI_USAGE : CLI_FAIL, &err);
    if (r.rank != 0) { /* an MPI worker: rank 0 writes */
        cb_sweep_free(&r);
        return CLI_OK;
    }
    cb_write_options wo;
    cb_write_options_default(&wo);
    wo.plots = !o.no_plots;
    wo.hdf5 = o.hdf5;
    cb_write_report rep;
    if (cb_sweep_write(&r, o.outdir, &wo, &rep, &err) != CB_OK) {
        rc = cli_fail_err(CLI_FAIL, &err);
    } else {
        if (rep.warning[0])
            fprintf(stderr, "camboost: warning: sweep: %s\n", rep.warning);
        if (o.json) {
            rc = print_json(&o, &r, &rep);
        } else if (cb_sweep_text_write(stdout, &r, &err) != CB_OK) {
            rc = cli_fail_err(CLI_FAIL, &err);
        } else {
            printf("  wrote in %s:", o.outdir);
            for (size_t k = 0; k < rep.nfiles; k++)
                printf(" %s", rep.files[k]);
            printf("\n");
        }
    }
    cb_sweep_free(&r);
    return rc;
}

int cmd_sweep(int argc, char **argv)
{
    if (cli_wants_help(argc, argv)) {
        fputs(sweep_help, stdout);
        return CLI_OK;
    }
    /* under mpirun: MPI for the run (a plain process is left alone) */
    const int mpi = cb_sweep_mpi_init(NULL, NULL);
    const int rc = run_sweep(argc, argv);
    if (mpi) {
        fflush(stdout);
        cb_sweep_mpi_finalize();
    }
    return rc;
}
