/* camboost CLI: `simulate`, the chamber-resolved time-domain model to its
 * periodic steady state: options, cb_simulate_run, cb_simulate_write, the
 * "simulate" field table as a table or JSON. The model, its files and its
 * field tables live in the library (camboost/simulate.h). */
#include <stddef.h>
#include <stdio.h>
#include <string.h>

#include "camboost/camboost.h"
#include "camboost/output.h"
#include "camboost/simulate.h"
#include "camboost/units.h"
#include "cli.h"

static const char simulate_help[] =
    "usage: camboost simulate (--q1 LPM --p2 BAR | --p1 BAR --q1 LPM) [--p3 BAR]\n"
    "                         [--temp C] [-d FILE] [--line-volume L]\n"
    "                         [--load orifice|pressure] [--revolutions N]\n"
    "                         [--lossless] [--step DEG] [-o DIR] [--json] [--no-plots]\n"
    "       camboost simulate --precompression [--vary KEY=V1,V2,...] [--q1 LPM --p2 BAR]\n"
    "                         [options above]\n"
    "       camboost simulate --transient startup|load-step [--duration S]\n"
    "                         [--load-factor F] [--start-speed RPM] [--q1 LPM --p2 BAR]\n"
    "                         [options above]\n\n"
    "The chamber-resolved time-domain model: the pressure of every chamber, of the\n"
    "three port lines and the speed of the free rotor integrated through the valve\n"
    "timing (SUNDIALS CVODES), to the periodic steady state (Newton shooting from\n"
    "the quasi-static point). Cycle averages, the P2 port and line ripple, chamber\n"
    "pressure extremes, the energy balance and the stability of the periodic state.\n\n"
    "  --q1 LPM --p2 BAR   test bench: a flow source feeds the P1 line, the load\n"
    "                      orifice is set so that the mean p2 is the one given\n"
    "  --p1 BAR --q1 LPM   P1 held at p1, the load set so that the mean Q1 is q1\n"
    "  --p3 BAR            P3 source (and case) (default 20)\n"
    "  --temp C            oil temperature (default 50)\n"
    "  -d, --design FILE   design file (default: the built-in reference)\n"
    "  --line-volume L     P2 line volume before the load (default 0.5)\n"
    "  --load orifice|pressure  load orifice after the line (default), or p2\n"
    "                      held stiff at the port\n"
    "  --revolutions N     cap on the revolutions integrated (default 40)\n"
    "  --lossless          every loss off\n"
    "  --step DEG          angular resolution of the quasi-static tables (default 1)\n"
    "  -o, --output DIR    output directory (default out/simulate): simulate.csv,\n"
    "                      chambers.csv over one revolution, spectrum.csv, and the\n"
    "                      pictures chambers, outlet, pv, spectrum (.gp, .png, .svg)\n"
    "  --json              JSON summary on stdout instead of a table\n"
    "  --no-plots          no pictures (CSV files only)\n"
    "  --precompression    the precompression study: the point (default --q1 20\n"
    "                      --p2 550) on a list of valve timings (built-in: the\n"
    "                      design, no constant notch, P2 opening 2/4/6 deg late,\n"
    "                      with a V notch, with foot decompression, wider lands)\n"
    "                      against the P2 port and line ripple, overshoot and\n"
    "                      lowest chamber pressure; -o default out/precompression:\n"
    "                      precompression.csv and the picture precompression\n"
    "  --vary KEY=V1,V2,.. with --precompression: sweep one design key instead\n"
    "                      ([distributor] unless KEY is section.key), on top of\n"
    "                      the design file\n"
    "  --transient startup|load-step  integrate in time instead: start-up from\n"
    "                      rest under a Q1 step (every pressure at p3; the rotor\n"
    "                      held until the torque exceeds its breakaway), or a\n"
    "                      step of the load orifice area from the periodic\n"
    "                      state; -o default out/transient: transient.csv and\n"
    "                      the picture transient (speed and p2 against time);\n"
    "                      the summary gives the time to 90 % of the running\n"
    "                      speed, the breakaway, the peak p1 and p2 and the\n"
    "                      energy balance over the run\n"
    "  --duration S        transient length, seconds (default 1)\n"
    "  --load-factor F     load step: new / old load orifice area (default 0.9)\n"
    "  --start-speed RPM   start-up: block speed at t = 0 (default 0: from rest;\n"
    "                      above 0 a flying start)\n\n"
    "Pressures are gauge. Exit 0 on success, 1 if the model does not run or a file\n"
    "cannot be written, 2 bad input.\n";

static const char *const params[][2] = {
    {"simulate.q1_lpm", "--q1"},   {"simulate.p1_bar", "--p1"},
    {"simulate.p2_bar", "--p2"},   {"simulate.p3_bar", "--p3"},
    {"simulate.temp_c", "--temp"}, {"simulate.line_volume_p2_l", "--line-volume"},
    {"simulate.revolutions", "--revolutions"},
};
#define N_PARAMS (sizeof params / sizeof params[0])

static const char *const transient_params[][2] = {
    {"transient.duration_s", "--duration"}, {"transient.load_factor", "--load-factor"},
    {"transient.start_speed_rpm", "--start-speed"},
    {"simulate.q1_lpm", "--q1"},            {"simulate.p2_bar", "--p2"},
    {"simulate.p1_bar", "--p1"},            {"simulate.form", "--p1"},
    {"simulate.load", "--load"},
};
#define N_TPARAMS (sizeof transient_params / sizeof transient_params[0])

static int fail(const cb_error *err)
{
    const int usage = err->status == CB_ERR_RANGE || err->status == CB_ERR_INPUT ||
                      err->status == CB_ERR_UNKNOWN_KEY;
    return cli_fail_err_map(usage ? CLI_USAGE : CLI_FAIL, err, params, N_PARAMS);
}

static int parse_transient(const char *opt, const char *text, void *target)
{
    int *k = target;
    if (strcmp(text, "startup") == 0)
        *k = 1 + CB_TRANSIENT_STARTUP;
    else if (strcmp(text, "load-step") == 0)
        *k = 1 + CB_TRANSIENT_LOAD_STEP;
    else
        return cli_fail(CLI_USAGE, "%s %s: not startup or load-step", opt, text);
    return CLI_OK;
}

static int parse_load(const char *opt, const char *text, void *target)
{
    cb_simulate_load *l = target;
    if (strcmp(text, "orifice") == 0)
        *l = CB_SIMULATE_LOAD_ORIFICE;
    else if (strcmp(text, "pressure") == 0)
        *l = CB_SIMULATE_LOAD_PRESSURE;
    else
        return cli_fail(CLI_USAGE, "%s %s: not orifice or pressure", opt, text);
    return CLI_OK;
}

typedef struct simulate_opts {
    const char *design, *outdir, *vary;
    int have_p1, have_p2, have_q1, have_outdir, json, no_plots, lossless, precompression;
    int transient, have_duration, have_factor, have_start_speed;
    double duration, load_factor, start_speed;
    double step_deg;
    cb_simulate_settings s;
} simulate_opts;

static int parse_simulate(int argc, char **argv, simulate_opts *o)
{
    memset(o, 0, sizeof *o);
    o->outdir = "out/simulate";
    o->step_deg = 1.0;
    cb_simulate_settings_default(&o->s);
    cb_simulate_settings *s = &o->s;
    const cli_opt opts[] = {
        {"--q1", NULL, CLI_REAL, &s->q1, -1e9, 1e9, CB_LPM, 0, &o->have_q1},
        {"--p1", NULL, CLI_REAL, &s->p1, -1e9, 1e9, CB_BAR, 0, &o->have_p1},
        {"--p2", NULL, CLI_REAL, &s->p2, -1e9, 1e9, CB_BAR, 0, &o->have_p2},
        {"--p3", NULL, CLI_REAL, &s->p3, -1e9, 1e9, CB_BAR},
        {"--temp", NULL, CLI_REAL, &s->temp, -273.0, 1000.0, 1.0, CB_ZERO_CELSIUS_K},
        {"--design", "-d", CLI_TEXT, &o->design},
        {"--output", "-o", CLI_TEXT, &o->outdir, .seen = &o->have_outdir},
        {"--precompression", NULL, CLI_FLAG, &o->precompression},
        {"--vary", NULL, CLI_TEXT, &o->vary},
        {"--transient", NULL, CLI_CUSTOM, &o->transient, .parse = parse_transient},
        {"--duration", NULL, CLI_REAL, &o->duration, -1e9, 1e9, 1.0, 0, &o->have_duration},
        {"--load-factor", NULL, CLI_REAL, &o->load_factor, -1e9, 1e9, 1.0, 0, &o->have_factor},
        {"--start-speed", NULL, CLI_REAL, &o->start_speed, -1e9, 1e9, CB_RPM, 0, &o->have_start_speed},
        {"--line-volume", NULL, CLI_REAL, &s->line_volume[1], -1e9, 1e9, CB_LITRE},
        {"--load", NULL, CLI_CUSTOM, &s->load, .parse = parse_load},
        {"--revolutions", NULL, CLI_INT, &s->revolutions, -1e9, 1e9},
        {"--step", NULL, CLI_REAL, &o->step_deg, 0.01, 10.0},
        {"--lossless", NULL, CLI_FLAG, &o->lossless},
        {"--json", NULL, CLI_FLAG, &o->json},
        {"--no-plots", NULL, CLI_FLAG, &o->no_plots},
    };
    int rc = cli_parse("simulate", argc, argv, opts, sizeof opts / sizeof opts[0]);
    if (rc != CLI_OK)
        return rc;
    if (o->lossless)
        s->losses = 0;
    if (o->vary && !o->precompression)
        return cli_fail(CLI_USAGE, "simulate: --vary goes with --precompression");
    if (o->precompression && !o->have_outdir)
        o->outdir = "out/precompression";
    if (o->transient && o->precompression)
        return cli_fail(CLI_USAGE, "simulate: --transient and --precompression are two studies: give one");
    if ((o->have_duration || o->have_factor || o->have_start_speed) && !o->transient)
        return cli_fail(CLI_USAGE, "simulate: --duration, --load-factor and --start-speed go with --transient");
    if (o->transient && !o->have_outdir)
        o->outdir = "out/transient";
    if (o->transient && !o->have_q1 && !o->have_p1 && !o->have_p2)
        return CLI_OK; /* the default point */
    if (o->precompression && !o->have_q1 && !o->have_p1 && !o->have_p2)
        return CLI_OK; /* the study's default point */
    if (!o->have_q1 || o->have_p1 == o->have_p2)
        return cli_fail(CLI_USAGE, "simulate: give --q1 with --p2 (bench) or with --p1 (P1 held); got %s%s%s",
                        o->have_q1 ? "--q1 " : "", o->have_p1 ? "--p1 " : "", o->have_p2 ? "--p2 " : "");
    s->form = o->have_p2 ? CB_SIMULATE_Q1_P2 : CB_SIMULATE_P1_Q1;
    return CLI_OK;
}

/* Finish the --json summary j (its build status st): the output directory
 * and the files written there, then stdout. Frees j. */
static int json_finish(const simulate_opts *o, cb_json *j, cb_status st, const cb_write_report *rep,
                       cb_error *err)
{
    const char *files[CB_WRITE_MAX_FILES];
    for (size_t i = 0; i < rep->nfiles; i++)
        files[i] = rep->files[i];
    if (st == CB_OK && (cb_json_add_text(j, "output_dir", o->outdir) != CB_OK ||
                        cb_json_add_texts(j, "files", files, rep->nfiles) != CB_OK))
        st = CB_ERR_NOMEM;
    if (st == CB_OK)
        st = cb_json_write(stdout, j, err);
    cb_json_free(j);
    return st == CB_OK ? CLI_OK : cli_fail(CLI_FAIL, "stdout: JSON output failed");
}

static int report(const simulate_opts *o, const cb_simulate_result *r, const cb_design *d,
                  const cb_write_report *rep)
{
    cb_error err;
    const cb_field_table *t = cb_field_table_find("simulate");
    if (o->json) {
        cb_json *j = cb_json_new();
        return json_finish(o, j, j ? cb_json_add_record(j, NULL, t, r, &err) : CB_ERR_NOMEM, rep, &err);
    }
    printf("simulate, design %s: %s, %s; wrote %zu files in %s\n", d->name,
           r->settled ? "settled" : "NOT settled", r->stable ? "stable" : "UNSTABLE periodic state",
           rep->nfiles, o->outdir);
    return cb_text_write(stdout, t, r, 2, &err) == CB_OK && fflush(stdout) == 0
               ? CLI_OK
               : cli_fail(CLI_FAIL, "stdout: write failed");
}

static int transient(const simulate_opts *o)
{
    cb_transient_settings ts;
    cb_transient_settings_default(&ts);
    const cb_simulate_settings point = ts.sim;
    ts.sim = o->s;
    if (!o->have_q1 && !o->have_p1 && !o->have_p2) { /* the transients' default point */
        ts.sim.q1 = point.q1;
        ts.sim.p2 = point.p2;
    }
    ts.kind = o->transient - 1;
    if (o->have_duration)
        ts.duration = o->duration;
    if (o->have_factor)
        ts.load_factor = o->load_factor;
    if (o->have_start_speed)
        ts.start_speed = o->start_speed;
    cb_design d;
    cb_model *m;
    int rc = cli_load_model(o->design, o->step_deg, &d, &m);
    if (rc != CLI_OK)
        return rc;
    cb_error err;
    cb_transient_result r;
    cb_write_options wo = {.plots = !o->no_plots};
    cb_write_report rep;
    memset(&rep, 0, sizeof rep);
    if (cb_transient_run(m, &ts, &r, &err) != CB_OK) {
        cb_model_free(m);
        return err.param[0] ? cli_fail_err_map(CLI_USAGE, &err, transient_params, N_TPARAMS) : fail(&err);
    }
    cb_model_free(m);
    if (r.warning[0])
        fprintf(stderr, "camboost: warning: %s\n", r.warning);
    if ((rc = cli_lock_dir(o->outdir)) != CLI_OK)
        ; /* another run writes there (reported) */
    else if (cb_transient_write(&r, o->outdir, &wo, &rep, &err) != CB_OK)
        rc = fail(&err);
    else
        cli_warn_report(&rep);
    const cb_field_table *t = cb_field_table_find("transient");
    if (rc == CLI_OK && o->json) {
        cb_json *j = cb_json_new();
        rc = json_finish(o, j, j ? cb_json_add_record(j, NULL, t, &r, &err) : CB_ERR_NOMEM, &rep, &err);
    } else if (rc == CLI_OK) {
        printf("transient %s, design %s: wrote %zu files in %s\n",
               ts.kind == CB_TRANSIENT_STARTUP ? "startup" : "load-step", d.name, rep.nfiles, o->outdir);
        if (cb_text_write(stdout, t, &r, 2, &err) != CB_OK || fflush(stdout) != 0)
            rc = cli_fail(CLI_FAIL, "stdout: write failed");
    }
    cb_transient_free(&r);
    return rc;
}

static int precompression(const simulate_opts *o)
{
    cb_precompression_settings ps;
    cb_precompression_settings_default(&ps);
    ps.sim = o->s;
    ps.step = o->step_deg * CB_DEG;
    cb_error err;
    if (o->vary) {
        const char *eq = strchr(o->vary, '=');
        char key[128];
        if (!eq || eq == o->vary || (size_t)(eq - o->vary) >= sizeof key || !eq[1])
            return cli_fail(CLI_USAGE, "simulate: --vary %s: give KEY=V1,V2,...", o->vary);
        memcpy(key, o->vary, (size_t)(eq - o->vary));
        key[eq - o->vary] = '\0';
        if (cb_precompression_sweep(&ps, key, eq + 1, NULL, &err) != CB_OK)
            return fail(&err);
    }
    cb_design d;
    int rc = cli_load_design(o->design, &d);
    if (rc != CLI_OK)
        return rc;
    cb_precompression_result r;
    cb_write_options wo = {.plots = !o->no_plots};
    cb_write_report rep;
    memset(&rep, 0, sizeof rep);
    if (cb_precompression_run(&d, &ps, &r, &err) != CB_OK)
        return fail(&err);
    if ((rc = cli_lock_dir(o->outdir)) != CLI_OK)
        ; /* another run writes there (reported) */
    else if (cb_precompression_write(&r, o->outdir, &wo, &rep, &err) != CB_OK)
        rc = fail(&err);
    else
        cli_warn_report(&rep);
    const cb_field_table *t = cb_field_table_find("precompression_case");
    if (rc == CLI_OK && o->json) {
        cb_json *j = cb_json_new();
        rc = json_finish(o, j, j ? cb_json_add_records(j, "cases", t, r.rows, (size_t)r.n, &err) : CB_ERR_NOMEM,
                         &rep, &err);
    } else if (rc == CLI_OK) {
        printf("precompression study, design %s, Q1 %.2f L/min, p2 %.1f bar: %d cases; wrote %zu files in %s\n",
               d.name, ps.sim.q1 / CB_LPM, ps.sim.p2 / CB_BAR, r.n, rep.nfiles, o->outdir);
        printf("  case  port ripple %%  line ripple %%  p2 p-p bar  max bar  min bar  timing\n");
        for (int k = 0; k < r.n; k++) {
            const cb_precompression_row *w = &r.rows[k];
            if (w->status == CB_PRECOMPRESSION_OK)
                printf("  %4d  %13.2f  %13.4f  %10.3f  %7.1f  %7.1f  %s%s\n", w->index,
                       w->q2_port_ripple_pct, w->q2_line_ripple_pct, w->p2_ripple / CB_BAR,
                       w->max_chamber_pressure / CB_BAR, w->min_chamber_pressure / CB_BAR, w->label,
                       w->settled ? "" : " (not settled)");
            else
                printf("  %4d  failed: %s  %s\n", w->index, w->reason, w->label);
        }
        if (fflush(stdout) != 0)
            rc = cli_fail(CLI_FAIL, "stdout: write failed");
    }
    cb_precompression_free(&r);
    return rc;
}

int cmd_simulate(int argc, char **argv)
{
    if (cli_wants_help(argc, argv)) {
        fputs(simulate_help, stdout);
        return CLI_OK;
    }
    simulate_opts o;
    int rc = parse_simulate(argc, argv, &o);
    if (rc != CLI_OK)
        return rc;
    if (o.precompression)
        return precompression(&o);
    if (o.transient)
        return transient(&o);
    cb_design d;
    cb_model *m;
    if ((rc = cli_load_model(o.design, o.step_deg, &d, &m)) != CLI_OK)
        return rc;
    cb_error err;
    cb_simulate_result r;
    cb_write_options wo = {.plots = !o.no_plots};
    cb_write_report rep;
    memset(&rep, 0, sizeof rep);
    if (cb_simulate_run(m, &o.s, &r, &err) != CB_OK)
        rc = fail(&err);
    else if ((rc = cli_lock_dir(o.outdir)) != CLI_OK)
        ; /* another run writes there (reported) */
    else if (cb_simulate_write(&r, o.outdir, &wo, &rep, &err) != CB_OK)
        rc = fail(&err);
    else
        cli_warn_report(&rep);
    if (rc == CLI_OK)
        rc = report(&o, &r, &d, &rep);
    cb_simulate_free(&r);
    cb_model_free(m);
    return rc;
}
