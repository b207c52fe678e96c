/* camboost CLI: `point`, one operating point. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "camboost/units.h"
#include "camboost/camboost.h"
#include "camboost/output.h"
#include "camboost/study.h"
#include "cli.h"


static const char point_help[] =
    "usage: camboost point (--p1 BAR --q1 LPM | --p2 BAR --q2 LPM | --q1 LPM --p2 BAR |\n"
    "                       --q2 LPM --p1 BAR) [--p3 BAR] [--temp C] [-d FILE]\n"
    "                      [--reverse] [--lossless] [--thermal] [--step DEG] [--json]\n"
    "                      [--angles FILE.csv]\n"
    "                      [--plot-losses DIR]\n\n"
    "Solve one operating point: block speed, the unknown pressure and flows,\n"
    "efficiency, every loss in watts, ripple, cavitation margin.\n\n"
    "  --p1 BAR --q1 LPM  inlet pressure and flow known (booster: find p2, Q2)\n"
    "  --p2 BAR --q2 LPM  outlet known (what must I supply? find p1, Q1)\n"
    "  --q1 LPM --p2 BAR  test bench: inlet flow set, outlet pressure set by an orifice\n"
    "  --q2 LPM --p1 BAR  outlet flow wanted at a given inlet pressure\n"
    "  --p3 BAR           low-pressure port and case (default 20)\n"
    "  --temp C           oil temperature (default 50)\n"
    "  -d, --design FILE  design file (default: the built-in reference)\n"
    "  --reverse          block turned the other way: a pressure reducer fed at P2,\n"
    "                     delivering more flow at a lower pressure to P1\n"
    "                     (then --p2/--q2 is the feed, --p1/--q1 the delivery)\n"
    "  --lossless         every loss off: the ideal transformer law\n"
    "  --thermal          oil properties at the mean oil temperature the losses give\n"
    "                     (iterated to a fixed point; the outlet temperatures t1_c..t3_c\n"
    "                     are reported either way)\n"
    "  --step DEG         angular resolution of the model (default 1)\n"
    "  --json             JSON instead of a table\n"
    "  --angles FILE.csv  write the angle-resolved solution over one revolution\n"
    "  --plot-losses DIR  picture of where every watt goes: DIR/losses.gp, and .png\n"
    "                     and .svg where gnuplot runs\n\n"
    "Pressures are gauge. Exit 0 when solved (any status), 1 if not converged, 2 bad input.\n";

typedef struct point_opts {
    const char *design, *angles, *plot_dir;
    int have_p1, have_p2, have_q1, have_q2, json, lossless;
    cb_conditions c;
    double step_deg;
} point_opts;

static int parse_point(int argc, char **argv, point_opts *o)
{
    memset(o, 0, sizeof *o);
    cb_conditions_default(&o->c);
    o->step_deg = 1.0;
    const cli_opt opts[] = {
        {"--p1", NULL, CLI_REAL, &o->c.p1, -1e9, 1e9, CB_BAR, 0, &o->have_p1},
        {"--p2", NULL, CLI_REAL, &o->c.p2, -1e9, 1e9, CB_BAR, 0, &o->have_p2},
        {"--q1", NULL, CLI_REAL, &o->c.q1, -1e9, 1e9, CB_LPM, 0, &o->have_q1},
        {"--q2", NULL, CLI_REAL, &o->c.q2, -1e9, 1e9, CB_LPM, 0, &o->have_q2},
        {"--p3", NULL, CLI_REAL, &o->c.p3, 0.0, 1000.0, CB_BAR},
        {"--temp", NULL, CLI_REAL, &o->c.temp, -273.0, 1000.0, 1.0, CB_ZERO_CELSIUS_K},
        {"--design", "-d", CLI_TEXT, &o->design},
        {"--angles", NULL, CLI_TEXT, &o->angles},
        {"--plot-losses", NULL, CLI_TEXT, &o->plot_dir},
        {"--step", NULL, CLI_REAL, &o->step_deg, 0.01, 10.0},
        {"--reverse", NULL, CLI_FLAG, &o->c.reverse},
        {"--lossless", NULL, CLI_FLAG, &o->lossless},
        {"--thermal", NULL, CLI_FLAG, &o->c.thermal},
        {"--json", NULL, CLI_FLAG, &o->json},
    };
    int rc = cli_parse("point", argc, argv, opts, sizeof opts / sizeof opts[0]);
    if (rc != CLI_OK)
        return rc;
    if (o->lossless)
        o->c.losses = 0;
    const int n = o->have_p1 + o->have_p2 + o->have_q1 + o->have_q2;
    if (n != 2 || (o->have_p1 && o->have_p2) || (o->have_q1 && o->have_q2))
        return cli_fail(CLI_USAGE, "point: give exactly one pressure and one flow (--p1 --q1, --p2 --q2, --q1 --p2 or --q2 --p1); got %s%s%s%s",
                        o->have_p1 ? "--p1 " : "", o->have_p2 ? "--p2 " : "",
                        o->have_q1 ? "--q1 " : "", o->have_q2 ? "--q2 " : "");
    o->c.form = o->have_p1 && o->have_q1 ? CB_FORM_P1_Q1
                : o->have_p2 && o->have_q2 ? CB_FORM_P2_Q2
                : o->have_q1               ? CB_FORM_Q1_P2
                                           : CB_FORM_Q2_P1;
    return CLI_OK;
}

static int report(const point_opts *o, const cb_point *p, const cb_design *d)
{
    cb_error err;
    const cb_field_table *t = cb_field_table_find("point");
    if (o->json) {
        cb_json *j = cb_json_new();
        cb_status st = j ? cb_json_add_record(j, NULL, t, p, &err) : CB_ERR_NOMEM;
        if (st == CB_OK)
            st = cb_json_write(stdout, j, &err);
        cb_json_free(j);
        return st == CB_OK ? CLI_OK : cli_fail(CLI_FAIL, "stdout: %s", err.message);
    }
    printf("%s, design %s\n", p->reverse ? "reducer" : "booster", d->name);
    return cb_text_write(stdout, t, p, 2, &err) == CB_OK && fflush(stdout) == 0
               ? CLI_OK
               : cli_fail(CLI_FAIL, "stdout: write failed");
}

int cmd_point(int argc, char **argv)
{
    if (cli_help(argc, argv, point_help))
        return CLI_OK;
    point_opts o;
    int rc = parse_point(argc, argv, &o);
    if (rc != CLI_OK)
        return rc;
    cb_design d;
    cb_model *m;
    if ((rc = cli_load_model(o.design, o.step_deg, &d, &m)) != CLI_OK)
        return rc;
    cb_error err;
    cb_point p;
    cb_point_angles a, *ap = NULL;
    if (o.angles) {
        if (cb_point_angles_create(m, &a, &err) != CB_OK) {
            cb_model_free(m);
            return cli_fail_err(CLI_FAIL, &err);
        }
        ap = &a;
    }
    if (cb_point_solve(m, &o.c, &p, ap, &err) != CB_OK)
        rc = cli_fail_err(CLI_USAGE, &err);
    else if (ap && p.status != CB_POINT_INOPERABLE && p.status != CB_POINT_NOT_CONVERGED &&
             cb_point_angles_save(ap, o.angles, &err) != CB_OK)
        rc = cli_fail_err(CLI_FAIL, &err);
    if (rc == CLI_OK && o.plot_dir && p.status != CB_POINT_INOPERABLE &&
        p.status != CB_POINT_NOT_CONVERGED) {
        cb_write_report rep;
        memset(&rep, 0, sizeof rep);
        if ((rc = cli_lock_dir(o.plot_dir)) == CLI_OK) /* else another run writes there (reported) */
            rc = cli_written(cb_point_losses_plot(&p, o.plot_dir, "losses", &rep, &err), &err, &rep);
    } else if (rc == CLI_OK && o.plot_dir) {
        fprintf(stderr, "camboost: warning: point is %s: no losses picture\n", cb_point_status_name(p.status));
    }
    if (rc == CLI_OK && p.warnings)
        fprintf(stderr, "camboost: warning: %s\n", p.warning_text);
    if (rc == CLI_OK)
        rc = report(&o, &p, &d);
    if (ap)
        cb_point_angles_free(ap);
    cb_model_free(m);
    if (rc == CLI_OK && p.status == CB_POINT_NOT_CONVERGED)
        rc = CLI_FAIL;
    return rc;
}
