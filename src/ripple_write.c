/* camboost: the ripple study's outputs (see ripple.h): the field tables of
 * its summary ("ripple", with the nested intensifier and the "harmonic"
 * arrays), of its time series ("ripple_sample") and p-V rows ("ripple_pv"),
 * the CSV files written through them and the gnuplot pictures ripple
 * (paper fig. 17), harmonics and pv (fig. 11). */
#include "camboost/ripple.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "camboost/output.h"
#include "camboost/units.h"
#include "fields_impl.h"
#include "output_impl.h"
#include "plot.h"

/* ---- field tables ------------------------------------------------------------ */

static const cb_field harmonic_fields[] = {
    CB_F_INT(cb_harmonic, order, "order", 0, "multiple of the fundamental frequency"),
    CB_F_REAL(cb_harmonic, frequency, "frequency_hz", "Hz", 1.0, "%.6f", 0, "frequency of the order"),
    CB_F_REAL(cb_harmonic, q_amplitude, "q_amplitude_lpm", "L/min", CB_LPM, "%.6e", 0,
              "flow amplitude (single-sided peak)"),
    CB_F_REAL(cb_harmonic, p_amplitude, "p_amplitude_bar", "bar", CB_BAR, "%.6e", 0,
              "outlet-pressure pulsation Q_k / (2 pi f_k C) into the line capacitance"),
};

const cb_field_table cb_harmonic_fields = {
    .name = "harmonic",
    .description = "one harmonic of a delivered flow and its pressure pulsation (harmonics.csv)",
    .fields = harmonic_fields,
    .n = CB_F_COUNT(harmonic_fields),
    .record_size = sizeof(cb_harmonic),
};

static const char *ratio_source_text(const void *rec)
{
    switch (((const cb_ripple_intensifier *)rec)->ratio_source) {
    case CB_INTENSIFIER_RATIO_POINT:
        return "point";
    case CB_INTENSIFIER_RATIO_GIVEN:
        return "given";
    default:
        return "ideal";
    }
}

#define RI(member, nm, un, sc, desc) CB_F_REAL(cb_ripple_intensifier, member, nm, un, sc, NULL, 0, desc)

static const cb_field intensifier_fields[] = {
    RI(machine.ratio, "ratio", "", 1.0, "area ratio i = A_L / A_H"),
    {.name = "ratio_source", .unit = "", .type = CB_FIELD_TEXT, .text = ratio_source_text,
     .description = "ideal (the booster's D_M / D_P), point ((p2 - p3)/(p1 - p3) of the point) or given"},
    RI(machine.plunger_diameter, "plunger_diameter_mm", "mm", CB_MM, "HP plunger diameter d_H"),
    RI(drive_diameter, "drive_diameter_mm", "mm", CB_MM, "drive piston diameter, sqrt(i) d_H"),
    RI(machine.stroke, "stroke_mm", "mm", CB_MM, "stroke s"),
    RI(machine.dead_volume, "dead_volume_cc", "cc", CB_CC, "HP dead volume V_0 (chamber, check valves, drillings)"),
    RI(machine.reversal_time, "reversal_ms", "ms", CB_MS, "reversal dead time"),
    RI(op.p_fill, "fill_pressure_bar", "bar", CB_BAR, "HP chamber pressure before precompression, gauge"),
    RI(op.p_out, "outlet_pressure_bar", "bar", CB_BAR, "outlet pressure, gauge"),
    RI(op.bulk_modulus, "bulk_modulus_mpa", "MPa", CB_MPA, "bulk modulus of the precompression"),
    RI(cycle.frequency, "frequency_hz", "Hz", 1.0, "cycle frequency f = Q_P / (2 A_L s)"),
    RI(cycle.half_period, "stroke_time_ms", "ms", CB_MS, "one stroke, T/2 = A_L s / Q_P"),
    RI(cycle.speed, "speed_m_s", "m/s", 1.0, "rod speed while it moves"),
    RI(cycle.x_compress, "precompression_mm", "mm", CB_MM, "stroke spent precompressing"),
    RI(cycle.t_compress, "precompression_ms", "ms", CB_MS, "time spent precompressing"),
    RI(cycle.t_deliver, "delivery_ms", "ms", CB_MS, "time delivering, per stroke"),
    RI(cycle.q_peak, "peak_flow_lpm", "L/min", CB_LPM, "outlet flow while delivering, A_H v"),
    {.name = "harmonics", .unit = "", .type = CB_FIELD_ARRAY, .sub = &cb_harmonic_fields,
     .offset = offsetof(cb_ripple_intensifier, harmonics),
     .count_offset = offsetof(cb_ripple_intensifier, n_harmonics),
     .description = "harmonics of its outlet flow, orders of the stroke frequency 2 f"},
};

static const cb_field_table ripple_intensifier_table = {
    .name = "ripple_intensifier",
    .description = "the oscillating intensifier of the ripple study",
    .fields = intensifier_fields,
    .n = CB_F_COUNT(intensifier_fields),
    .record_size = sizeof(cb_ripple_intensifier),
};

typedef cb_ripple_result RR;

static const char *source_text(const void *r)
{
    return ((const RR *)r)->booster_source == CB_RIPPLE_SOURCE_DYNAMIC ? "dynamic" : "estimate";
}

static const char *dynamic_text(const void *r)
{
    static const char *const names[] = {"ok", "unstable", "failed", "off"};
    const int k = ((const RR *)r)->dynamic_status;
    return k >= 0 && k < 4 ? names[k] : "off";
}

static const char *status_text(const void *r)
{
    return cb_point_status_name(((const RR *)r)->point.status);
}

/* The dominant harmonic's values: none without a dominant order. */
static const cb_harmonic *dominant(const void *rec)
{
    const RR *r = rec;
    return r->dominant > 0 && r->dominant <= r->orders ? &r->harmonics[r->dominant - 1] : NULL;
}
static double dom_hz(const void *r) { return dominant(r) ? dominant(r)->frequency : NAN; }
static double dom_q(const void *r) { return dominant(r) ? dominant(r)->q_amplitude : NAN; }
static double dom_p(const void *r) { return dominant(r) ? dominant(r)->p_amplitude : NAN; }

#define R(member, nm, un, sc, desc) CB_F_REAL(RR, member, nm, un, sc, NULL, 0, desc)
#define RG(fn, nm, un, sc, desc)                                                 \
    {.name = nm, .unit = un, .description = desc, .type = CB_FIELD_REAL, .get = fn, .scale = sc}

static const cb_field ripple_fields[] = {
    {.name = "status", .unit = "", .type = CB_FIELD_TEXT, .text = status_text,
     .description = "the booster point's status (ok, counterproductive or cavitating)"},
    {.name = "reason", .unit = "", .type = CB_FIELD_TEXT, .offset = offsetof(RR, point.reason),
     .flags = CB_FIELD_NO_CSV | CB_FIELD_OMIT_EMPTY, .description = "why, for a status other than ok"},
    R(point.p1, "p1_bar", "bar", CB_BAR, "booster inlet pressure, gauge"),
    R(point.q1, "q1_lpm", "L/min", CB_LPM, "booster inlet flow, also the intensifier's supply"),
    R(point.p2, "p2_bar", "bar", CB_BAR, "booster outlet pressure, gauge"),
    R(point.p3, "p3_bar", "bar", CB_BAR, "low-pressure port P3, gauge"),
    R(point.speed_rpm, "speed_rpm", "rpm", 1.0, "block speed"),
    R(rotation_hz, "rotation_hz", "Hz", 1.0, "rotation frequency n, the fundamental of the harmonics"),
    {.name = "booster_source", .unit = "", .type = CB_FIELD_TEXT, .text = source_text,
     .description = "where the booster's port flow comes from: dynamic (the time-domain model's periodic state) or estimate (the quasi-static commutation relaxation, when the dynamic state is unstable, failed or off)"},
    {.name = "dynamic_status", .unit = "", .type = CB_FIELD_TEXT, .text = dynamic_text,
     .description = "the time-domain model at the point: ok, unstable, failed or off"},
    {.name = "dynamic_reason", .unit = "", .type = CB_FIELD_TEXT, .offset = offsetof(RR, dynamic_reason),
     .flags = CB_FIELD_NO_CSV | CB_FIELD_OMIT_EMPTY, .description = "why the dynamic model's outlet is not used"},
    R(floquet_multiplier, "floquet_multiplier", "", 1.0,
      "largest multiplier of the dynamic periodic state per lobe period (> 1 unstable)"),
    R(booster.mean, "booster_mean_lpm", "L/min", CB_LPM, "booster Q2, mean over the revolution"),
    R(booster.min, "booster_min_lpm", "L/min", CB_LPM, "booster Q2, least"),
    R(booster.max, "booster_max_lpm", "L/min", CB_LPM, "booster Q2, most"),
    R(booster.ripple_pct, "booster_ripple_pct", "%", 1.0, "booster Q2 ripple, 100 (max - min) / (2 mean)"),
    R(booster.peak_to_peak, "booster_peak_to_peak_lpm", "L/min", CB_LPM, "booster Q2, max - min"),
    R(booster.dip_pct, "booster_dip_pct", "%", 1.0, "booster Q2, 100 (min - mean) / mean"),
    R(booster.rise_pct, "booster_rise_pct", "%", 1.0, "booster Q2, 100 (max - mean) / mean"),
    R(booster_dynamic.ripple_pct, "booster_dynamic_ripple_pct", "%", 1.0,
      "flow leaving the P2 port in the dynamic model's periodic state (whether used or not)"),
    R(booster_estimate.ripple_pct, "booster_estimate_ripple_pct", "%", 1.0,
      "LABELLED ESTIMATE: the quasi-static point's port flow, compression spread by an assumed relaxation over each opening"),
    R(booster_line.ripple_pct, "booster_line_ripple_pct", "%", 1.0,
      "booster flow into the load after the P2 line (line_volume_l into the load orifice)"),
    R(booster_line_p2_ripple, "booster_line_p2_ripple_bar", "bar", CB_BAR, "booster P2 line pressure, peak to peak"),
    R(booster_line_p2, "booster_line_p2_bar", "bar", CB_BAR, "booster P2 line pressure, mean"),
    R(intensifier_line.ripple_pct, "intensifier_line_ripple_pct", "%", 1.0,
      "intensifier flow into the same load after the same line"),
    R(intensifier_line_p2_ripple, "intensifier_line_p2_ripple_bar", "bar", CB_BAR,
      "intensifier line pressure, peak to peak"),
    R(intensifier_line_p2, "intensifier_line_p2_bar", "bar", CB_BAR, "intensifier line pressure, mean"),
    R(load_area, "load_area_mm2", "mm2", CB_MM2, "the load orifice of both lines (passes the booster's mean flow at its mean p2)"),
    R(intensifier.cycle.q_mean, "intensifier_mean_lpm", "L/min", CB_LPM,
      "intensifier outlet flow, mean: Q_P / i less the compressibility loss"),
    R(intensifier.cycle.q_ideal, "intensifier_ideal_mean_lpm", "L/min", CB_LPM, "intensifier Q_P / i"),
    R(intensifier.cycle.q_compress_loss, "intensifier_compression_loss_lpm", "L/min", CB_LPM,
      "intensifier precompression loss 2 f V (p_out - p_fill) / beta"),
    R(intensifier.cycle.ripple_pct, "intensifier_ripple_pct", "%", 1.0,
      "intensifier outlet flow ripple, 100 (max - min) / (2 mean)"),
    R(intensifier.cycle.peak_to_peak, "intensifier_peak_to_peak_lpm", "L/min", CB_LPM,
      "intensifier outlet flow, max - min (min 0)"),
    R(intensifier.cycle.dip_pct, "intensifier_dip_pct", "%", 1.0, "intensifier, 100 (min - mean) / mean = -100"),
    R(intensifier.cycle.rise_pct, "intensifier_rise_pct", "%", 1.0, "intensifier, 100 (max - mean) / mean"),
    {.name = "intensifier", .unit = "", .type = CB_FIELD_OBJECT, .sub = &ripple_intensifier_table,
     .offset = offsetof(RR, intensifier), .description = "the oscillating intensifier as resolved at the point"},
    CB_F_INT(RR, dominant, "dominant_harmonic_order", 0,
             "order of the booster's largest harmonic, 0: every one below 1e-9 of the mean (no ripple)"),
    RG(dom_hz, "dominant_harmonic_hz", "Hz", 1.0, "its frequency (none without a dominant order)"),
    RG(dom_q, "dominant_q_amplitude_lpm", "L/min", CB_LPM, "its flow amplitude"),
    RG(dom_p, "dominant_p_amplitude_bar", "bar", CB_BAR, "its pressure pulsation in the line"),
    CB_F_INT(RR, pistons_times_lobes, "pistons_times_lobes", 0, "N_P N_L, commutations per revolution"),
    R(line_volume, "line_volume_l", "L", CB_LITRE, "outlet line volume of the pulsation estimate"),
    R(line_bulk_modulus, "line_bulk_modulus_mpa", "MPa", CB_MPA, "oil tangent bulk modulus at p2 in the line"),
    {.name = "harmonics", .unit = "", .type = CB_FIELD_ARRAY, .sub = &cb_harmonic_fields,
     .offset = offsetof(RR, harmonics), .count_offset = offsetof(RR, orders),
     .description = "harmonics of the booster's port flow Q2, orders of the rotation frequency"},
    R(window, "window_ms", "ms", CB_MS, "time span of ripple.csv"),
};

const cb_field_table cb_ripple_fields = {
    .name = "ripple",
    .description = "the ripple study: booster against an oscillating intensifier (camboost ripple --json)",
    .fields = ripple_fields,
    .n = CB_F_COUNT(ripple_fields),
    .record_size = sizeof(cb_ripple_result),
};

static const cb_field sample_fields[] = {
    CB_F_REAL(cb_ripple_sample, time, "time_ms", "ms", CB_MS, "%.5f", 0, "time"),
    CB_F_REAL(cb_ripple_sample, q_booster, "booster_q2_lpm", "L/min", CB_LPM, "%.6f", 0, "booster outlet flow Q2"),
    CB_F_REAL(cb_ripple_sample, q_intensifier, "intensifier_q_lpm", "L/min", CB_LPM, "%.6f", 0,
              "intensifier outlet flow"),
    CB_F_REAL(cb_ripple_sample, q_booster_estimate, "booster_estimate_q2_lpm", "L/min", CB_LPM, "%.6f", 0,
              "booster port flow, the quasi-static estimate (labelled)"),
    CB_F_REAL(cb_ripple_sample, q_booster_line, "booster_line_q_lpm", "L/min", CB_LPM, "%.6f", 0,
              "booster flow into the load after the P2 line"),
    CB_F_REAL(cb_ripple_sample, q_intensifier_line, "intensifier_line_q_lpm", "L/min", CB_LPM, "%.6f", 0,
              "intensifier flow into the same load after the same line"),
};

const cb_field_table cb_ripple_sample_fields = {
    .name = "ripple_sample",
    .description = "both outlet flows over time (ripple.csv)",
    .fields = sample_fields,
    .n = CB_F_COUNT(sample_fields),
    .record_size = sizeof(cb_ripple_sample),
};

/* A row of pv.csv. */
typedef struct pv_row {
    char loop[20];
    int piston;
    double theta, volume, pressure;
} pv_row;

static const cb_field pv_fields[] = {
    CB_F_TEXT(pv_row, loop, "loop", 0,
              "motor_head_sim / pump_foot_sim (simulated) or motor_head_ideal / pump_foot_ideal"),
    CB_F_INT(pv_row, piston, "piston", 0, "piston 1..N_P, 0 for the ideal loops"),
    CB_F_REAL(pv_row, theta, "theta_deg", "deg", CB_DEG, "%.4f", 0,
              "block angle (ideal corners: at piston 1's dead centres)"),
    CB_F_REAL(pv_row, volume, "volume_cc", "cc", CB_CC, "%.6f", 0, "chamber volume"),
    CB_F_REAL(pv_row, pressure, "pressure_bar", "bar", CB_BAR, "%.5f", 0, "chamber pressure, gauge"),
};

const cb_field_table cb_ripple_pv_fields = {
    .name = "ripple_pv",
    .description = "p-V loops of the head (motor) and foot (pump) chambers (pv.csv)",
    .fields = pv_fields,
    .n = CB_F_COUNT(pv_fields),
    .record_size = sizeof(pv_row),
};

/* ---- files ------------------------------------------------------------------ */

static cb_status write_pv(const char *dir, const RR *r, cb_write_report *rep, cb_error *err)
{
    const cb_point_angles *a = &r->angles;
    const size_t n = 2 * (size_t)a->pistons * ((size_t)a->steps + 1) + 10;
    pv_row *rows = calloc(n, sizeof *rows);
    if (!rows)
        return cb_error_set(err, CB_ERR_NOMEM, "ripple: out of memory");
    size_t k = 0;
    for (int c = 0; c < 2; c++) {
        const char *name = c == 0 ? "motor_head_sim" : "pump_foot_sim";
        const double *v = c == 0 ? a->v_head : a->v_foot;
        const double *p = c == 0 ? a->p_head : a->p_foot;
        for (int i = 0; i < a->pistons; i++)
            for (int j = 0; j <= a->steps; j++) { /* closed: the first step again at 360 deg */
                const int jj = j % a->steps, q = jj * a->pistons + i;
                pv_row *w = &rows[k++];
                snprintf(w->loop, sizeof w->loop, "%s", name);
                w->piston = i + 1;
                w->theta = j == a->steps ? 360.0 * CB_DEG : a->theta[jj];
                w->volume = v[q];
                w->pressure = p[q];
            }
    }
    for (int c = 0; c < 2; c++) {
        const cb_ripple_pv_loop *l = c == 0 ? &r->motor : &r->pump;
        for (int j = 0; j < 5; j++) {
            pv_row *w = &rows[k++];
            snprintf(w->loop, sizeof w->loop, "%s", c == 0 ? "motor_head_ideal" : "pump_foot_ideal");
            w->theta = l->theta[j];
            w->volume = l->volume[j];
            w->pressure = l->pressure[j];
        }
    }
    cb_status st = cb_table_file_write(dir, "pv.csv", &cb_ripple_pv_fields, rows, k, rep, err);
    free(rows);
    return st;
}

/* ---- pictures ---------------------------------------------------------------- */

static cb_status render(const char *dir, const char *name, int w, int h, const char *body,
                        cb_write_report *rep, cb_error *err)
{
    return plot_render_report(dir, name, w, h, body, "ripple", rep, err);
}

static cb_status plot_ripple(const char *dir, const RR *r, cb_write_report *rep, cb_error *err)
{
    const cb_ripple_stats *bs = &r->booster;
    const cb_intensifier_cycle *ic = &r->intensifier.cycle;
    const cb_point *p = &r->point;
    char body[8000];
    const double bm = bs->mean / CB_LPM, im = ic->q_mean / CB_LPM;
    const double ymax = fmax(bs->max, ic->q_peak) / CB_LPM;
    const double lmin = fmin(r->booster_line.min, r->intensifier_line.min) / CB_LPM;
    const double lmax = fmax(r->booster_line.max, r->intensifier_line.max) / CB_LPM;
    const double lpad = fmax(0.1 * (lmax - lmin), 0.002 * lmax);
    const int dyn = r->booster_source == CB_RIPPLE_SOURCE_DYNAMIC;
    char src[200];
    if (dyn)
        snprintf(src, sizeof src, "booster: the time-domain model's port flow");
    else
        snprintf(src, sizeof src, "booster: quasi-static ESTIMATE (time-domain model %s)",
                 r->dynamic_status == CB_RIPPLE_DYNAMIC_UNSTABLE ? "unstable there"
                 : r->dynamic_status == CB_RIPPLE_DYNAMIC_OFF    ? "off"
                                                                 : "failed there");
    const int k = snprintf(
        body, sizeof body,
        "set datafile separator ','\n"
        "set multiplot layout 2,1 title \"Outlet flow, %.0f bar and %.1f L/min inlet, p3 = %.0f bar (paper fig. 17)\" font ',13'\n"
        "set key top right box opaque samplen 2.5 spacing 1.2\n"
        "set xlabel 'time [ms]'\n"
        "set ylabel 'outlet flow [L/min]'\n"
        "set xrange [0:%.6g]\n"
        "set yrange [%.6g:%.6g]\n"
        "set title \"flow leaving each machine (port flow), both fed with the same flow at the same pressure; %s\"\n"
        "plot 'ripple.csv' skip 1 using 1:3 with steps ls 2 lw 1.6 "
        "title \"oscillating intensifier (i = %.2f, %.2f Hz): ±%.1f %%, mean %.3f L/min\", \\\n"
        "     '' skip 1 using 1:2 with lines ls 1 lw 1.4 "
        "title \"RPCLB booster Q_2 (%s): ±%.2f %%, mean %.3f L/min\"\n"
        "set title \"flow into the same load orifice after the same %.2f L line: booster ±%.3f %% (p_2 %.2f bar p-p), "
        "intensifier ±%.2f %% (%.1f bar p-p)\"\n"
        "set yrange [%.6g:%.6g]\n"
        "plot 'ripple.csv' skip 1 using 1:6 with lines ls 2 lw 1.6 title 'intensifier after the line', "
        "'' skip 1 using 1:5 with lines ls 1 lw 2 title 'booster after the line'\n"
        "unset multiplot\n",
        p->p1 / CB_BAR, p->q1 / CB_LPM, p->p3 / CB_BAR, r->window / CB_MS,
        fmin(0.0, bs->min / CB_LPM), 1.25 * ymax, src, r->intensifier.machine.ratio, ic->frequency,
        ic->ripple_pct, im, dyn ? "dynamic" : "estimate", bs->ripple_pct, bm, r->line_volume / CB_LITRE,
        r->booster_line.ripple_pct, r->booster_line_p2_ripple / CB_BAR, r->intensifier_line.ripple_pct,
        r->intensifier_line_p2_ripple / CB_BAR, lmin - lpad, lmax + 3 * lpad);
    if (k < 0 || (size_t)k >= sizeof body)
        return cb_error_set(err, CB_ERR_NOMEM, "ripple: picture script too long");
    return render(dir, "ripple", 1200, 860, body, rep, err);
}

static cb_status plot_harmonics(const char *dir, const RR *r, cb_write_report *rep, cb_error *err)
{
    const cb_harmonic *h = r->harmonics;
    double qmax = 0.0, pmax = 0.0;
    for (int k = 0; k < r->orders; k++) {
        qmax = fmax(qmax, h[k].q_amplitude / CB_LPM);
        pmax = fmax(pmax, h[k].p_amplitude / CB_BAR);
    }
    /* a lossless machine has nothing to show: keep the axes sane */
    qmax = fmax(1.15 * qmax, 1e-3);
    pmax = fmax(1.15 * pmax, 1e-3);
    const int npnl = r->pistons_times_lobes;
    char dom[200];
    if (r->dominant > 0)
        snprintf(dom, sizeof dom, "dominant: order %d (%.1f Hz), %.4f L/min, %.3f bar",
                 r->dominant, h[r->dominant - 1].frequency,
                 h[r->dominant - 1].q_amplitude / CB_LPM, h[r->dominant - 1].p_amplitude / CB_BAR);
    else
        snprintf(dom, sizeof dom, "no ripple: every harmonic below 1e-9 of the mean flow");
    /* tick labels: order and frequency at the multiples of N_P N_L */
    char tics[1500] = "set xtics add (";
    size_t used = strlen(tics);
    int first = 1;
    for (int k = npnl; k <= r->orders && used + 64 < sizeof tics; k += npnl) {
        used += (size_t)snprintf(tics + used, sizeof tics - used, "%s\"%d\\n%.0f Hz\" %d",
                                 first ? "" : ", ", k, k * r->rotation_hz, k);
        first = 0;
    }
    snprintf(tics + used, sizeof tics - used, ")\n");
    if (first)
        tics[0] = '\0';
    char body[7000];
    snprintf(body, sizeof body,
             "set datafile separator ','\n"
             "set multiplot layout 2,1 title \"RPCLB booster outlet: harmonics of the rotation frequency (%.2f Hz), N_P N_L = %d\" font ',13'\n"
             "set style fill solid 0.85 border -1\n"
             "set boxwidth 0.7\n"
             "unset key\n"
             "set xrange [0.3:%d.7]\n"
             "set xtics %d format ''\n"
             "%s"
             "set mxtics %d\n"
             "set grid xtics mxtics ytics\n"
             "set title \"flow Q_2: mean %.3f L/min, ripple ±%.2f %%; %s\"\n"
             "set label 1 \"%s\" at graph 0.01, graph 0.92 left front\n"
             "set xlabel 'order k (multiple of the rotation frequency)' offset 0,-0.9\n"
             "set bmargin 5\n"
             "set ylabel 'flow amplitude [L/min]'\n"
             "set yrange [0:%.6g]\n"
             "plot 'harmonics.csv' skip 1 using 1:3 with boxes lc rgb '#0072b2'\n"
             "unset label 1\n"
             "set title \"outlet pressure pulsation dp_k = Q_k / (2 π f_k C), line %.2f L, C = V/β, β = %.0f MPa\"\n"
             "set ylabel 'pressure amplitude [bar]'\n"
             "set yrange [0:%.6g]\n"
             "plot 'harmonics.csv' skip 1 using 1:4 with boxes lc rgb '#d55e00'\n"
             "unset multiplot\n",
             r->rotation_hz, npnl, r->orders, npnl, tics, npnl, r->booster.mean / CB_LPM, r->booster.ripple_pct,
             r->dominant > 0 ? "amplitudes are peak values" : "", dom, qmax,
             r->line_volume / CB_LITRE, r->line_bulk_modulus / CB_MPA, pmax);
    return render(dir, "harmonics", 1100, 820, body, rep, err);
}

static cb_status plot_pv(const char *dir, const RR *r, cb_write_report *rep, cb_error *err)
{
    const double *vh = r->motor.volume, *vf = r->pump.volume;
    /* cut corners of the ideal loops (compress.h vertex order) */
    const double h_d = vh[2] - vh[3], h_0 = vh[1] - vh[0]; /* motor: V_D, V_0 */
    const double f_d = vf[1] - vf[2], f_0 = vf[0] - vf[3]; /* pump */
    const double hx0 = vh[0], hx1 = vh[2], fx0 = vf[3], fx1 = vf[1];
    const double p1 = r->point.p1, p2 = r->point.p2, p3 = r->point.p3;
    char body[8000];
    snprintf(body, sizeof body,
             "set datafile separator ','\n"
             "set multiplot layout 1,2 title \"p–V diagrams of one piston's chambers (paper fig. 11), "
             "%.0f bar / %.1f L/min inlet, p_2 = %.1f bar\" font ',13'\n"
             "set key bottom center box opaque samplen 2.5 spacing 1.2\n"
             "set xlabel 'chamber volume [cc]'\n"
             "set ylabel 'chamber pressure [bar]'\n"
             "sim(name) = (strcol(1) eq name && $2 == 1) ? $4 : NaN\n"
             "ideal(name) = (strcol(1) eq name) ? $4 : NaN\n"
             "set style arrow 1 head filled size screen 0.018,20 lw 2 lc rgb '#333333'\n"
             /* motor: filled at p1 outward (rightward on top), emptied at p3 inward */
             "set title 'motor cycle: head chamber, filled from P1, emptied to P3 (clockwise)'\n"
             "set xrange [%.6g:%.6g]\n"
             "set yrange [%.6g:%.6g]\n"
             "set arrow 1 from %.6g,%.6g to %.6g,%.6g as 1 front\n"
             "set arrow 2 from %.6g,%.6g to %.6g,%.6g as 1 front\n"
             "set label 1 \"cut corners (eq. 13): V_D Δp/β = %.4f cc at the outer,\\nV_0 Δp/β = %.4f cc at the inner dead centre\" "
             "at graph 0.5, graph 0.5 center front\n"
             "plot 'pv.csv' skip 1 using (sim('motor_head_sim')):5 with lines lw 2.6 lc rgb '#e69f00' title 'simulated (piston 1)', \\\n"
             "     '' skip 1 using (ideal('motor_head_ideal')):5 with lines dt 2 lw 2 lc rgb '#222222' "
             "title 'ideal loop with compressibility'\n"
             "unset arrow\n"
             "unset label\n"
             /* pump: filled at p3 outward (rightward at the bottom), delivered at p2 inward */
             "set title 'pump cycle: foot chamber, filled from P3, delivering to P2 (counter-clockwise)'\n"
             "set xrange [%.6g:%.6g]\n"
             "set yrange [%.6g:%.6g]\n"
             "set arrow 1 from %.6g,%.6g to %.6g,%.6g as 1 front\n"
             "set arrow 2 from %.6g,%.6g to %.6g,%.6g as 1 front\n"
             "set label 1 \"cut corners (eq. 13): V_D Δp/β = %.4f cc at the outer,\\nV_0 Δp/β = %.4f cc at the inner dead centre\" "
             "at graph 0.5, graph 0.5 center front\n"
             "plot 'pv.csv' skip 1 using (sim('pump_foot_sim')):5 with lines lw 2.6 lc rgb '#c0392b' title 'simulated (piston 1)', \\\n"
             "     '' skip 1 using (ideal('pump_foot_ideal')):5 with lines dt 2 lw 2 lc rgb '#222222' "
             "title 'ideal loop with compressibility'\n"
             "unset multiplot\n",
             p1 / CB_BAR, r->point.q1 / CB_LPM, p2 / CB_BAR,
             (hx0 - 0.1 * (hx1 - hx0)) / CB_CC, (hx1 + 0.1 * (hx1 - hx0)) / CB_CC, -0.25 * p1 / CB_BAR, 1.12 * p1 / CB_BAR,
             (hx0 + 0.4 * (hx1 - hx0)) / CB_CC, (p1 + 0.04 * (p1 - p3)) / CB_BAR,
             (hx0 + 0.6 * (hx1 - hx0)) / CB_CC, (p1 + 0.04 * (p1 - p3)) / CB_BAR,
             (hx0 + 0.6 * (hx1 - hx0)) / CB_CC, (p3 + 0.06 * (p1 - p3)) / CB_BAR,
             (hx0 + 0.4 * (hx1 - hx0)) / CB_CC, (p3 + 0.06 * (p1 - p3)) / CB_BAR,
             h_d / CB_CC, h_0 / CB_CC,
             (fx0 - 0.1 * (fx1 - fx0)) / CB_CC, (fx1 + 0.1 * (fx1 - fx0)) / CB_CC, -0.25 * p2 / CB_BAR, 1.12 * p2 / CB_BAR,
             (fx0 + 0.4 * (fx1 - fx0)) / CB_CC, (p3 + 0.06 * (p2 - p3)) / CB_BAR,
             (fx0 + 0.6 * (fx1 - fx0)) / CB_CC, (p3 + 0.06 * (p2 - p3)) / CB_BAR,
             (fx0 + 0.6 * (fx1 - fx0)) / CB_CC, (p2 + 0.04 * (p2 - p3)) / CB_BAR,
             (fx0 + 0.4 * (fx1 - fx0)) / CB_CC, (p2 + 0.04 * (p2 - p3)) / CB_BAR,
             f_d / CB_CC, f_0 / CB_CC);
    return render(dir, "pv", 1400, 660, body, rep, err);
}

/* ---- the study's files -------------------------------------------------------- */

cb_status cb_ripple_write(const cb_ripple_result *r, const char *dir, const cb_write_options *o,
                          cb_write_report *rep, cb_error *err)
{
    cb_write_frame w;
    cb_write_begin(&w, &o, &rep);
    if (!r || !r->samples || !r->harmonics || !r->angles.theta)
        return cb_error_set(err, CB_ERR_INPUT, "ripple: no result to write (run cb_ripple_run first)");
    cb_status st = cb_mkdir(dir, err);
    if (st == CB_OK)
        st = cb_table_file_write(dir, "ripple.csv", &cb_ripple_sample_fields, r->samples, r->n_samples,
                                 rep, err);
    if (st == CB_OK)
        st = cb_table_file_write(dir, "harmonics.csv", &cb_harmonic_fields, r->harmonics,
                                 (size_t)r->orders, rep, err);
    if (st == CB_OK)
        st = write_pv(dir, r, rep, err);
    if (st != CB_OK || !o->plots)
        return st;
    rep->images = 1;
    if ((st = plot_ripple(dir, r, rep, err)) == CB_OK && (st = plot_harmonics(dir, r, rep, err)) == CB_OK)
        st = plot_pv(dir, r, rep, err);
    return st;
}
