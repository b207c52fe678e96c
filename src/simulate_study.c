/* camboost: studies on the chamber-resolved model (camboost/simulate.h):
 * the precompression study (valve timings and notches against the P2
 * ripple, the overshoot and the lowest chamber pressure). */
#include <ctype.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "camboost/camboost.h"
#include "camboost/simulate.h"
#include "camboost/units.h"
#include "fields_impl.h"
#include "output_impl.h"
#include "plot.h"

/* ---- settings --------------------------------------------------------------- */

static const char *const default_cases[] = {
    "",
    "notch_area_mm2=0",
    "notch_area_mm2=0 p2_foot_open_deg=2",
    "notch_area_mm2=0 p2_foot_open_deg=4",
    "notch_area_mm2=0 p2_foot_open_deg=6",
    "notch_area_mm2=0 p2_foot_open_deg=4 notch_length_deg=4",
    "notch_area_mm2=0 p2_foot_open_deg=4 p3_foot_open_deg=4 notch_length_deg=4",
    "notch_area_mm2=0 land_overlap_deg=2",
};

void cb_precompression_settings_default(cb_precompression_settings *s)
{
    memset(s, 0, sizeof *s);
    cb_simulate_settings_default(&s->sim);
    s->step = 1.0 * CB_DEG;
    s->ncases = (int)(sizeof default_cases / sizeof default_cases[0]);
    for (int k = 0; k < s->ncases; k++)
        snprintf(s->cases[k], sizeof s->cases[k], "%s", default_cases[k]);
}

cb_status cb_precompression_sweep(cb_precompression_settings *s, const char *key,
                                  const char *values, const char *base, cb_error *err)
{
    if (!key || !*key || !values || !*values)
        return cb_error_set(err, CB_ERR_INPUT, "precompression: a sweep needs a key and values");
    int n = 0;
    const char *p = values;
    while (*p) {
        const char *e = strchr(p, ',');
        const size_t len = e ? (size_t)(e - p) : strlen(p);
        if (n >= CB_PRECOMPRESSION_MAX_CASES)
            return cb_error_set_range(err, CB_ERR_RANGE, "precompression.cases", n + 1.0, 1.0,
                                      CB_PRECOMPRESSION_MAX_CASES,
                                      "precompression: more than %d values to sweep",
                                      CB_PRECOMPRESSION_MAX_CASES);
        const int k = snprintf(s->cases[n], sizeof s->cases[n], "%s%s%s=%.*s", base ? base : "",
                               base && *base ? " " : "", key, (int)len, p);
        if (k < 0 || (size_t)k >= sizeof s->cases[n])
            return cb_error_set(err, CB_ERR_RANGE, "precompression: case %d is longer than %d characters",
                                n + 1, CB_PRECOMPRESSION_CASE_MAX - 1);
        n++;
        p += len;
        if (*p == ',')
            p++;
    }
    s->ncases = n;
    return CB_OK;
}

/* Apply the assignments of one case to d. */
static cb_status apply_case(cb_design *d, const char *text, int index, cb_error *err)
{
    char buf[CB_PRECOMPRESSION_CASE_MAX];
    snprintf(buf, sizeof buf, "%s", text);
    char *save = NULL;
    for (char *tok = strtok_r(buf, " \t", &save); tok; tok = strtok_r(NULL, " \t", &save)) {
        char *eq = strchr(tok, '=');
        if (!eq || eq == tok || !eq[1])
            return cb_error_set(err, CB_ERR_INPUT,
                                "precompression case %d \"%s\": \"%s\" is not key=value", index, text, tok);
        *eq = '\0';
        char name[128];
        snprintf(name, sizeof name, "%s%s", strchr(tok, '.') ? "" : "distributor.", tok);
        cb_error e;
        const cb_status st = cb_design_set_text(d, name, eq + 1, &e);
        if (st != CB_OK) {
            if (err) {
                *err = e;
                if (snprintf(err->message, sizeof err->message, "precompression case %d: %s", index,
                             e.message) < 0)
                    err->message[0] = '\0';
            }
            return st;
        }
    }
    cb_error e;
    const cb_status st = cb_design_validate(d, &e);
    if (st != CB_OK && err) {
        *err = e;
        if (snprintf(err->message, sizeof err->message, "precompression case %d (\"%s\"): %s", index,
                     text, e.message) < 0)
            err->message[0] = '\0';
    }
    return st;
}

cb_status cb_precompression_run(const cb_design *d, const cb_precompression_settings *s,
                                cb_precompression_result *r, cb_error *err)
{
    memset(r, 0, sizeof *r);
    if (s->ncases < 1 || s->ncases > CB_PRECOMPRESSION_MAX_CASES)
        return cb_error_set_range(err, CB_ERR_RANGE, "precompression.cases", s->ncases, 1.0,
                                  CB_PRECOMPRESSION_MAX_CASES,
                                  "precompression: %d cases, give 1 to %d", s->ncases,
                                  CB_PRECOMPRESSION_MAX_CASES);
    cb_design *dc = malloc((size_t)s->ncases * sizeof *dc);
    if (!dc)
        return cb_error_set(err, CB_ERR_NOMEM, "out of memory");
    cb_status st = CB_OK;
    /* every case checked before the first run */
    for (int k = 0; k < s->ncases && st == CB_OK; k++) {
        dc[k] = *d;
        st = apply_case(&dc[k], s->cases[k], k + 1, err);
    }
    if (st == CB_OK) {
        cb_model *m = NULL;
        st = cb_model_create(d, s->step, &m, err);
        if (st == CB_OK)
            st = cb_simulate_settings_check(m, &s->sim, err);
        cb_model_free(m);
    }
    if (st == CB_OK && !(r->rows = calloc((size_t)s->ncases, sizeof *r->rows)))
        st = cb_error_set(err, CB_ERR_NOMEM, "out of memory");
    if (st != CB_OK) {
        free(dc);
        return st;
    }
    r->n = s->ncases;
    r->sim = s->sim;
    for (int k = 0; k < s->ncases; k++) {
        cb_precompression_row *w = &r->rows[k];
        w->index = k + 1;
        snprintf(w->label, sizeof w->label, "%s", s->cases[k][0] ? s->cases[k] : "design");
        cb_model *m = NULL;
        cb_error e;
        cb_simulate_result sr;
        memset(&sr, 0, sizeof sr);
        cb_status rs = cb_model_create(&dc[k], s->step, &m, &e);
        if (rs == CB_OK)
            rs = cb_simulate_run(m, &s->sim, &sr, &e);
        cb_model_free(m);
        if (rs == CB_ERR_NOMEM) {
            free(dc);
            cb_precompression_free(r);
            return cb_error_set(err, CB_ERR_NOMEM, "out of memory");
        }
        if (rs != CB_OK) {
            w->status = CB_PRECOMPRESSION_FAILED;
            if (snprintf(w->reason, sizeof w->reason, "%s", e.message) < 0)
                w->reason[0] = '\0';
            continue;
        }
        w->status = CB_PRECOMPRESSION_OK;
        w->settled = sr.settled;
        w->stable = sr.stable;
        w->start_dead_centre_timing = sr.start_dead_centre_timing;
        w->p1 = sr.p1;
        w->q2 = sr.q2;
        w->speed_rpm = sr.speed_rpm;
        w->efficiency = sr.efficiency;
        w->q2_port_ripple_pct = sr.q2_port_ripple_pct;
        w->q2_line_ripple_pct = sr.q2_line_ripple_pct;
        w->p2_ripple = sr.p2_ripple;
        w->max_chamber_pressure = sr.max_chamber_pressure;
        w->min_chamber_pressure = sr.min_chamber_pressure;
        w->floquet_multiplier = sr.floquet_multiplier;
        cb_simulate_free(&sr);
    }
    free(dc);
    return CB_OK;
}

void cb_precompression_free(cb_precompression_result *r)
{
    if (!r)
        return;
    free(r->rows);
    memset(r, 0, sizeof *r);
}

/* ---- field table -------------------------------------------------------------- */

typedef cb_precompression_row PR;

static const char *pr_status_name(int s) { return s == CB_PRECOMPRESSION_OK ? "ok" : "failed"; }
static const char *pr_status_text(const void *r) { return pr_status_name(((const PR *)r)->status); }

#define OKW CB_WHEN(CB_PRECOMPRESSION_OK)
#define PR_REAL(member, nm, un, sc, fmt, desc) CB_F_REAL(PR, member, nm, un, sc, fmt, OKW, desc)
#define PR_BOOL(member, nm, desc)                                                  \
    {.name = nm, .unit = "", .description = desc, .type = CB_FIELD_BOOL,           \
     .offset = offsetof(PR, member), .when = OKW}

static const cb_field precompression_fields[] = {
    CB_F_INT(PR, index, "case", 0u, "case number (the picture's x axis)"),
    CB_F_TEXT(PR, label, "timing", 0u,
              "the design keys set on top of the design (\"design\": as given)"),
    {.name = "status", .unit = "", .description = "ok, or failed (the dynamic model did not run: reason)",
     .type = CB_FIELD_TEXT, .text = pr_status_text},
    PR_REAL(q2_port_ripple_pct, "q2_port_ripple_pct", "%", 1.0, "%.3f",
            "flow leaving the P2 port, 100 (max - min) / (2 mean)"),
    PR_REAL(q2_line_ripple_pct, "q2_line_ripple_pct", "%", 1.0, "%.5f",
            "flow into the load after the P2 line, 100 (max - min) / (2 mean)"),
    PR_REAL(p2_ripple, "p2_ripple_bar", "bar", CB_BAR, "%.4f", "P2 line pressure, peak to peak"),
    PR_REAL(max_chamber_pressure, "max_chamber_pressure_bar", "bar", CB_BAR, "%.3f",
            "highest chamber pressure over the cycle (overshoot of a precompression)"),
    PR_REAL(min_chamber_pressure, "min_chamber_pressure_bar", "bar", CB_BAR, "%.3f",
            "lowest chamber pressure over the cycle (a decompression's undershoot, cavitation)"),
    PR_REAL(p1, "p1_bar", "bar", CB_BAR, "%.4f", "P1 line pressure, cycle mean"),
    PR_REAL(q2, "q2_lpm", "L/min", CB_LPM, "%.5f", "flow into the load, cycle mean"),
    PR_REAL(speed_rpm, "speed_rpm", "rpm", 1.0, "%.3f", "block speed, cycle mean"),
    PR_REAL(efficiency, "efficiency", "", 1.0, "%.5f", "eq. 14 from cycle powers"),
    PR_BOOL(settled, "settled", "the periodic state was found"),
    PR_REAL(floquet_multiplier, "floquet_multiplier", "", 1.0, "%.4f",
            "largest multiplier of the lobe-period map (> 1: unstable periodic state)"),
    PR_BOOL(start_dead_centre_timing, "start_dead_centre_timing",
            "started from the quasi-static point of the dead-centre timing (the case traps a chamber)"),
    {.name = "reason", .unit = "", .description = "why a case failed",
     .type = CB_FIELD_TEXT, .offset = offsetof(PR, reason), .flags = CB_FIELD_OMIT_EMPTY},
};

const cb_field_table cb_precompression_fields = {
    .name = "precompression_case",
    .description = "one valve timing of the precompression study (precompression.csv rows, "
                   "camboost simulate --precompression)",
    .fields = precompression_fields,
    .n = CB_F_COUNT(precompression_fields),
    .record_size = sizeof(PR),
    .has_status = 1,
    .status_offset = offsetof(PR, status),
    .status_name = pr_status_name,
};

/* ---- files ---------------------------------------------------------------------- */

cb_status cb_precompression_write(const cb_precompression_result *r, const char *dir,
                                  const cb_write_options *o, cb_write_report *rep,
                                  cb_error *err)
{
    cb_write_frame w;
    cb_write_begin(&w, &o, &rep);
    if (!r || !r->rows || r->n < 1)
        return cb_error_set(err, CB_ERR_INPUT,
                            "precompression: no result to write (run cb_precompression_run first)");
    cb_status st = cb_mkdir(dir, err);
    if (st == CB_OK)
        st = cb_table_file_write(dir, "precompression.csv", &cb_precompression_fields, r->rows,
                                 (size_t)r->n, rep, err);
    if (st != CB_OK || !o->plots)
        return st;
    rep->images = 1;
    /* columns of precompression.csv: 1 case, 4 port ripple, 5 line ripple,
     * 6 p2 ripple, 7 max, 8 min chamber pressure */
    char body[4096];
    const int k = snprintf(
        body, sizeof body,
        "set datafile separator ','\n"
        "set datafile missing ''\n"
        "set multiplot layout 2,2 title \"Precompression study: %d valve timings at Q_1 = %.1f L/min, "
        "p_2 = %.0f bar (cases: precompression.csv)\" font ',13'\n"
        "set xrange [0.4:%d.6]\n"
        "set xtics 1\n"
        "set xlabel 'case'\n"
        "set grid ytics\n"
        "set style fill solid 0.6 noborder\n"
        "set boxwidth 0.7\n"
        "set key top right box opaque\n"
        "set title 'P2 port flow ripple (leaving the port)'\n"
        "set ylabel '± %%'\n"
        "set yrange [0:*]\n"
        "plot 'precompression.csv' skip 1 using 1:4 with boxes lc rgb '#d55e00' title 'port flow'\n"
        "set title 'after the P2 line'\n"
        "set ylabel '± %% (load flow)'\n"
        "set y2label 'p_2 peak to peak [bar]'\n"
        "set y2tics\n"
        "set ytics nomirror\n"
        "set y2range [0:*]\n"
        "set boxwidth 0.34\n"
        "plot 'precompression.csv' skip 1 using ($1-0.17):5 with boxes lc rgb '#0072b2' title 'load flow', "
        "'' skip 1 using ($1+0.17):6 axes x1y2 with boxes lc rgb '#009e73' title 'p_2 peak to peak'\n"
        "unset y2label\n"
        "unset y2tics\n"
        "set ytics mirror\n"
        "set title 'overshoot: highest chamber pressure'\n"
        "set ylabel 'bar'\n"
        "set yrange [*:*]\n"
        "set offsets 0, 0, graph 0.1, graph 0.1\n"
        "plot 'precompression.csv' skip 1 using 1:7 with linespoints pt 7 lw 2 lc rgb '#cc79a7' title 'max chamber', "
        "%.4g with lines dt 2 lc rgb '#555555' title 'p_2'\n"
        "set title 'undershoot: lowest chamber pressure'\n"
        "plot 'precompression.csv' skip 1 using 1:8 with linespoints pt 7 lw 2 lc rgb '#56b4e9' title 'min chamber', "
        "%.4g with lines dt 2 lc rgb '#555555' title 'p_3'\n"
        "unset multiplot\n",
        r->n, r->sim.q1 / CB_LPM, r->sim.p2 / CB_BAR, r->n, r->sim.p2 / CB_BAR, r->sim.p3 / CB_BAR);
    if (k < 0 || (size_t)k >= sizeof body)
        return cb_error_set(err, CB_ERR_NOMEM, "precompression: picture script too long");
    return plot_render_report(dir, "precompression", 1200, 900, body, "precompression", rep, err);
}

/* ---- transients ------------------------------------------------------------------- */

typedef struct transient_row {
    double time, speed, p1, p2, p3, q_load, q_source1;
} transient_row;

#define TR(member, nm, un, sc, fmt, desc) CB_F_REAL(transient_row, member, nm, un, sc, fmt, 0, desc)

static const cb_field transient_fields[] = {
    TR(time, "time_s", "s", 1.0, "%.6f", "time from the step"),
    TR(speed, "speed_rpm", "rpm", CB_RPM, "%.4f", "block speed"),
    TR(p1, "p1_bar", "bar", CB_BAR, "%.4f", "P1 line pressure"),
    TR(p2, "p2_bar", "bar", CB_BAR, "%.4f", "P2 line pressure"),
    TR(p3, "p3_bar", "bar", CB_BAR, "%.4f", "P3 line pressure"),
    TR(q_load, "q_load_lpm", "L/min", CB_LPM, "%.5f", "flow into the load after the P2 line"),
    TR(q_source1, "q_source1_lpm", "L/min", CB_LPM, "%.5f", "flow from the P1 source"),
};

const cb_field_table cb_transient_sample_fields = {
    .name = "transient_sample",
    .description = "one sample of a transient (transient.csv, camboost simulate --transient)",
    .fields = transient_fields,
    .n = CB_F_COUNT(transient_fields),
    .record_size = sizeof(transient_row),
};

/* the summary ("transient", simulate --transient --json) */
typedef cb_transient_result TRR;

#define TS(member, nm, un, sc, fmt, desc) CB_F_REAL(TRR, member, nm, un, sc, fmt, 0, desc)
#define TE(member, nm, desc)                                                     \
    {.name = nm, .unit = "J", .description = desc, .type = CB_FIELD_REAL,        \
     .offset = offsetof(TRR, energy.member), .format = "%.6g", .group = "energy_j"}
#define TV(member, nm, desc)                                                     \
    {.name = nm, .unit = "L", .description = desc, .type = CB_FIELD_REAL,        \
     .offset = offsetof(TRR, member), .scale = CB_LITRE, .format = "%.6g", .group = "volume_l"}

static const char *transient_kind_of(const void *r)
{
    return ((const TRR *)r)->kind == CB_TRANSIENT_STARTUP ? "startup" : "load-step";
}
static double transient_duration_of(const void *r)
{
    const TRR *x = r;
    return x->n > 0 ? x->time[x->n - 1] : NAN;
}
static double transient_revolutions_of(const void *r)
{
    return ((const TRR *)r)->angle_end / (2.0 * M_PI);
}

static const cb_field transient_summary_fields[] = {
    {.name = "transient", .unit = "", .type = CB_FIELD_TEXT, .text = transient_kind_of,
     .description = "startup (from rest under a Q1 step) or load-step"},
    {.name = "duration_s", .unit = "s", .type = CB_FIELD_REAL, .get = transient_duration_of, .format = "%.4f",
     .description = "time integrated"},
    TS(speed0, "speed_start_rpm", "rpm", CB_RPM, "%.3f", "block speed at t = 0 (0: at rest)"),
    TS(speed_end, "speed_end_rpm", "rpm", CB_RPM, "%.3f", "block speed, mean of the last revolution"),
    TS(speed_running, "speed_running_rpm", "rpm", CB_RPM, "%.3f",
       "block speed of the periodic state of the point (empty: the point has none)"),
    TS(time_to_90pct_speed, "time_to_90pct_speed_ms", "ms", CB_MS, "%.2f",
       "start-up: first time the speed reaches 90 % of the running speed"),
    TS(breakaway_time, "breakaway_ms", "ms", CB_MS, "%.4f",
       "start-up: when the torque broke the rotor away (empty: it never moved)"),
    TS(breakaway_p1, "breakaway_p1_bar", "bar", CB_BAR, "%.3f", "P1 line pressure at the breakaway"),
    TS(p1_peak, "p1_peak_bar", "bar", CB_BAR, "%.3f", "highest P1 line pressure over the run"),
    TS(p2_peak, "p2_peak_bar", "bar", CB_BAR, "%.3f", "highest P2 line pressure over the run"),
    TS(p2_0, "p2_start_bar", "bar", CB_BAR, "%.3f", "P2 line pressure at t = 0"),
    TS(p2_end, "p2_end_bar", "bar", CB_BAR, "%.3f", "P2 line pressure, mean of the last revolution"),
    TS(p2_time_constant, "p2_time_constant_ms", "ms", CB_MS, "%.2f", "time for p2 to cover 63.2 % of its change"),
    TS(p2_tau_linear, "p2_tau_linear_ms", "ms", CB_MS, "%.2f",
       "first-order estimate C / G of the P2 node (docs/model.md §13.12)"),
    TS(load_area0, "load_area_before_mm2", "mm2", CB_MM2, "%.5f", "load orifice area before the step"),
    TS(load_area1, "load_area_after_mm2", "mm2", CB_MM2, "%.5f", "load orifice area after the step"),
    {.name = "revolutions", .unit = "", .type = CB_FIELD_REAL, .get = transient_revolutions_of, .format = "%.3f",
     .description = "revolutions turned over the run"},
    CB_F_INT(TRR, stick_events, "stick_events", 0, "times the rotor came to rest and stuck"),
    TS(energy_balance_error_pct, "energy_balance_error_pct", "%", 1.0, "%.4f",
       "100 residual / energy in, over the run"),
    TE(source_p1, "source_p1", "p1 Q1 delivered by the P1 source"),
    TE(source_p3, "source_p3", "p3 Q3 delivered by the P3 source"),
    TE(load, "load", "p2 Q_load taken by the load"),
    TE(throttle[0], "throttle_p1", "valve, groove and drilling drops on P1"),
    TE(throttle[1], "throttle_p2", "the same on P2"),
    TE(throttle[2], "throttle_p3", "the same on P3"),
    TE(supply_p3, "supply_p3", "P3 supply resistance"),
    TE(leakage, "leakage", "rings and valve-face lands"),
    TE(friction_rb, "friction_rb", "roller/bushing friction"),
    TE(friction_pb, "friction_pb", "piston/bore friction"),
    TE(bearing, "bearing", "bearing moment"),
    TE(compression_chambers, "compression_chambers", "sum of p V/K dp over the chambers"),
    TE(compression_lines, "compression_lines", "the same over the line volumes (their stored energy)"),
    TE(kinetic, "kinetic", "change of the rotor's and pistons' kinetic energy"),
    TE(residual, "residual", "in - out - losses - stored"),
    TV(v_source1, "from_p1_source", "oil from the P1 source"),
    TV(v_source3, "from_p3_source", "oil from the P3 source (< 0: returned to it)"),
    TV(v_load, "into_load", "oil through the load orifice"),
    TV(v_port1, "into_machine_from_p1", "oil into the machine from the P1 line (valves and lands)"),
    CB_F_INT(TRR, n, "samples", 0, "samples in transient.csv"),
    {.name = "warning", .unit = "", .type = CB_FIELD_TEXT, .offset = offsetof(TRR, warning),
     .flags = CB_FIELD_OMIT_EMPTY,
     .description = "why the run is outside the model's validity (the energy balance misses more than 1 %)"},
};

const cb_field_table cb_transient_fields = {
    .name = "transient",
    .description = "a transient's summary (camboost simulate --transient --json)",
    .fields = transient_summary_fields,
    .n = CB_F_COUNT(transient_summary_fields),
    .record_size = sizeof(TRR),
};

cb_status cb_transient_write(const cb_transient_result *r, const char *dir,
                             const cb_write_options *o, cb_write_report *rep,
                             cb_error *err)
{
    cb_write_frame frame;
    cb_write_begin(&frame, &o, &rep);
    if (!r || !r->time || r->n < 2)
        return cb_error_set(err, CB_ERR_INPUT, "transient: no result to write (run cb_transient_run first)");
    transient_row *rows = calloc((size_t)r->n, sizeof *rows);
    if (!rows)
        return cb_error_set(err, CB_ERR_NOMEM, "transient: out of memory");
    for (int k = 0; k < r->n; k++)
        rows[k] = (transient_row){r->time[k], r->speed[k], r->p1[k], r->p2[k], r->p3[k], r->q_load[k],
                                  r->q_source1[k]};
    cb_status st = cb_mkdir(dir, err);
    if (st == CB_OK)
        st = cb_table_file_write(dir, "transient.csv", &cb_transient_sample_fields, rows, (size_t)r->n, rep, err);
    free(rows);
    if (st != CB_OK || !o->plots)
        return st;
    rep->images = 1;
    char tau[160] = "", run[200] = "";
    if (isfinite(r->p2_time_constant))
        snprintf(tau, sizeof tau, "p_2 reaches 63 %% of its change in %.1f ms (linearised estimate %.1f ms)",
                 r->p2_time_constant / CB_MS, r->p2_tau_linear / CB_MS);
    if (r->kind == CB_TRANSIENT_STARTUP) {
        if (!isfinite(r->breakaway_time))
            snprintf(run, sizeof run, ". The rotor stays at rest");
        else if (isfinite(r->time_to_90pct_speed))
            snprintf(run, sizeof run, ", breakaway at %.2f ms (p_1 %.1f bar), 90 %% of the speed at %.1f ms",
                     r->breakaway_time / CB_MS, r->breakaway_p1 / CB_BAR, r->time_to_90pct_speed / CB_MS);
        else
            snprintf(run, sizeof run, ", breakaway at %.2f ms (p_1 %.1f bar)", r->breakaway_time / CB_MS,
                     r->breakaway_p1 / CB_BAR);
    }
    char body[3000];
    const int k = snprintf(
        body, sizeof body,
        "set datafile separator ','\n"
        "set multiplot layout 2,1 title \"%s: load orifice %.3f -> %.3f mm^2\" font ',13'\n"
        "set xlabel 'time [s]'\n"
        "set grid\n"
        "set key bottom right box opaque\n"
        "set title \"block speed: %.1f -> %.1f rpm%s\"\n"
        "set ylabel 'speed [rpm]'\n"
        "plot 'transient.csv' skip 1 using 1:2 with lines lw 2 lc rgb '#0072b2' title 'speed'\n"
        "set title \"line pressures: p_2 %.1f -> %.1f bar, peaks p_1 %.1f, p_2 %.1f bar. %s\"\n"
        "set ylabel 'pressure [bar]'\n"
        "plot 'transient.csv' skip 1 using 1:4 with lines lw 2 lc rgb '#d55e00' title 'p_2', "
        "'' skip 1 using 1:3 with lines lw 1.5 lc rgb '#009e73' title 'p_1'\n"
        "unset multiplot\n",
        r->kind != CB_TRANSIENT_STARTUP ? "Load step"
        : r->speed0 > 0.0               ? "Flying start under a Q1 step"
                                        : "Start-up from rest under a Q1 step",
        r->load_area0 / CB_MM2, r->load_area1 / CB_MM2, r->speed0 / CB_RPM, r->speed_end / CB_RPM, run,
        r->p2_0 / CB_BAR, r->p2_end / CB_BAR, r->p1_peak / CB_BAR, r->p2_peak / CB_BAR, tau);
    if (k < 0 || (size_t)k >= sizeof body)
        return cb_error_set(err, CB_ERR_NOMEM, "transient: picture script too long");
    return plot_render_report(dir, "transient", 1100, 850, body, "transient", rep, err);
}
