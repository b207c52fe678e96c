/* camboost: the time-domain model's outputs (camboost/simulate.h): the
 * field tables of its summary ("simulate", `simulate --json`), of its time
 * series ("simulate_sample", simulate.csv), of its chambers
 * ("simulate_chamber", chambers.csv, one row per sample and piston) and of
 * the spectrum of its P2 line ("simulate_harmonic", spectrum.csv), the CSV
 * files written through them and the gnuplot pictures chambers (pressures
 * against angle with the port timing), outlet (P2 port and load flow, line
 * pressure), pv (the dynamic p-V loops, paper fig. 11) and spectrum. */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "camboost/output.h"
#include "camboost/ripple.h"
#include "camboost/simulate.h"
#include "camboost/units.h"
#include "fields_impl.h"
#include "output_impl.h"
#include "plot.h"

typedef cb_simulate_result SR;

#define R(member, nm, un, sc, fmt, desc) CB_F_REAL(SR, member, nm, un, sc, fmt, 0, desc)
#define E(member, nm, desc)                                                      \
    {.name = nm, .unit = "J", .description = desc, .type = CB_FIELD_REAL,        \
     .offset = offsetof(SR, energy.member), .format = "%.6g", .group = "energy_j_per_rev"}
#define B(member, nm, desc)                                                      \
    {.name = nm, .unit = "", .description = desc, .type = CB_FIELD_BOOL,         \
     .offset = offsetof(SR, member)}

static double steps_of(const void *r) { return (double)((const SR *)r)->steps; }
static double load_area_of(const void *r)
{
    const SR *x = r;
    return x->p2_held > 0.0 ? NAN : x->load_area;
}
static double p2_held_of(const void *r)
{
    const SR *x = r;
    return x->p2_held > 0.0 ? x->p2_held : NAN;
}
static double rhs_of(const void *r) { return (double)((const SR *)r)->rhs_calls; }

static const cb_field simulate_fields[] = {
    R(p1, "p1_bar", "bar", CB_BAR, "%.4f", "P1 line pressure at the port, cycle mean, gauge"),
    R(p2, "p2_bar", "bar", CB_BAR, "%.4f", "P2 line pressure at the port, cycle mean, gauge"),
    R(p3, "p3_bar", "bar", CB_BAR, "%.4f", "P3 line pressure at the port (and case), cycle mean"),
    R(q1, "q1_lpm", "L/min", CB_LPM, "%.5f", "flow from the P1 source, cycle mean"),
    R(q2, "q2_lpm", "L/min", CB_LPM, "%.5f", "flow into the load (= out of the P2 port), cycle mean"),
    R(q3, "q3_lpm", "L/min", CB_LPM, "%.5f", "flow out of the machine into the P3 line, cycle mean"),
    R(speed_rpm, "speed_rpm", "rpm", 1.0, "%.3f", "block speed, cycle mean (2 pi / revolution time)"),
    R(efficiency, "efficiency", "", 1.0, "%.5f", "eq. 14 from cycle powers, mean(p2 Q_load) / mean(p1 Q1)"),
    R(q2_port_ripple_pct, "q2_port_ripple_pct", "%", 1.0, "%.3f",
      "flow leaving the P2 port, 100 (max - min) / (2 mean)"),
    R(q2_line_ripple_pct, "q2_line_ripple_pct", "%", 1.0, "%.5f",
      "flow into the load after the P2 line, 100 (max - min) / (2 mean)"),
    R(p2_ripple, "p2_ripple_bar", "bar", CB_BAR, "%.4f", "P2 line pressure, peak to peak"),
    R(speed_ripple_pct, "speed_ripple_pct", "%", 1.0, "%.3f", "block speed, 100 (max - min) / (2 mean)"),
    R(max_chamber_pressure, "max_chamber_pressure_bar", "bar", CB_BAR, "%.3f",
      "highest chamber pressure over the revolution (overshoot of trapped phases)"),
    R(min_chamber_pressure, "min_chamber_pressure_bar", "bar", CB_BAR, "%.3f",
      "lowest chamber pressure over the revolution (cavitation of trapped phases)"),
    R(energy_balance_error_pct, "energy_balance_error_pct", "%", 1.0, "%.4f",
      "100 (in - out - losses - stored) / in over the revolution, from independent terms"),
    R(revolutions, "revolutions", "", 1.0, "%.3f", "revolutions integrated in all (shooting included)"),
    B(settled, "settled", "the shooting converged and the recorded span changed the state by less than the tolerance"),
    R(cycle_change, "cycle_change", "", 1.0, "%.3e",
      "relative change of the line pressures and speed over the recorded span"),
    B(stable, "stable", "the periodic state attracts (Floquet multiplier below 1)"),
    R(floquet_multiplier, "floquet_multiplier", "", 1.0, "%.4f",
      "largest |eigenvalue| of the lobe-period map: a disturbance grows by it every lobe period"),
    CB_F_INT(SR, newton_iterations, "newton_iterations", 0, "Newton steps of the shooting"),
    {.name = "steps", .unit = "", .description = "CVODE steps in all", .type = CB_FIELD_REAL,
     .get = steps_of, .format = "%.0f"},
    {.name = "rhs_evaluations", .unit = "", .description = "right-hand-side evaluations in all (Jacobians included)",
     .type = CB_FIELD_REAL, .get = rhs_of, .format = "%.0f"},
    {.name = "load_area_mm2", .unit = "mm2", .type = CB_FIELD_REAL, .get = load_area_of, .scale = CB_MM2,
     .format = "%.5f", .description = "load orifice area found (orifice load, Cd as set; none when p2 is held)"},
    {.name = "p2_held_bar", .unit = "bar", .type = CB_FIELD_REAL, .get = p2_held_of, .scale = CB_BAR,
     .format = "%.4f", .description = "P2 held at the port (pressure load; none with the orifice)"},
    R(inertia, "inertia_kgm2", "kg m2", 1.0, "%.5g", "rotor inertia used"),
    E(source_p1, "source_p1", "p1 Q1 from the P1 source"),
    E(source_p3, "source_p3", "p3 Q3 from the P3 source (negative: the machine returns oil to it)"),
    E(load, "load", "p2 Q_load taken by the load"),
    E(throttle[0], "throttle_p1", "P1 groove, valve and drilling drops times the chamber flows"),
    E(throttle[1], "throttle_p2", "the same at P2 (commutation backflow included)"),
    E(throttle[2], "throttle_p3", "the same at P3"),
    E(supply_p3, "supply_p3", "P3 supply resistance"),
    E(leakage, "leakage", "rings and valve-face lands, dp Q"),
    E(friction_rb, "friction_roller_bushing", "roller/bushing friction"),
    E(friction_pb, "friction_piston_bore", "piston/bore friction"),
    E(bearing, "bearing", "bearing moment times speed"),
    E(compression_chambers, "compression_chambers",
      "sum of p V/K dp over the chambers: the elastic energy of the oil pumped from p3 to p2"),
    E(compression_lines, "compression_lines", "the same over the line volumes (their stored energy's change)"),
    E(kinetic, "kinetic", "change of the rotor's and pistons' kinetic energy"),
    E(residual, "residual", "in - out - losses - stored"),
    B(start_dead_centre_timing, "start_dead_centre_timing",
      "the design's timing traps a chamber (a lock for the quasi-static model): the start is the point of the design with the ports switching at the dead centres"),
    {.name = "quasi_static", .unit = "", .type = CB_FIELD_OBJECT, .sub = &cb_point_fields,
     .offset = offsetof(SR, start), .flags = CB_FIELD_NO_CSV | CB_FIELD_NO_TEXT,
     .description = "the quasi-static point of the same conditions it started from (camboost point)"},
};

const cb_field_table cb_simulate_fields = {
    .name = "simulate",
    .description = "the time-domain model's periodic steady state (camboost simulate --json)",
    .fields = simulate_fields,
    .n = CB_F_COUNT(simulate_fields),
    .record_size = sizeof(SR),
};

/* ---- time series ------------------------------------------------------------ */

typedef struct sample_row {
    double time, angle, p1, p2, p3, q_port1, q_port2, q_port3, q_source1, q_load, speed, torque;
} sample_row;

#define S(member, nm, un, sc, fmt, desc) CB_F_REAL(sample_row, member, nm, un, sc, fmt, 0, desc)

static const cb_field sample_fields[] = {
    S(time, "time_ms", "ms", CB_MS, "%.6f", "time from the start of the revolution"),
    S(angle, "angle_deg", "deg", CB_DEG, "%.4f", "block angle"),
    S(p1, "p1_bar", "bar", CB_BAR, "%.5f", "P1 line pressure"),
    S(p2, "p2_bar", "bar", CB_BAR, "%.5f", "P2 line pressure"),
    S(p3, "p3_bar", "bar", CB_BAR, "%.5f", "P3 line pressure"),
    S(q_port1, "q_port1_lpm", "L/min", CB_LPM, "%.6f", "flow into the machine at P1"),
    S(q_port2, "q_port2_lpm", "L/min", CB_LPM, "%.6f", "flow out of the machine at P2 (port flow)"),
    S(q_port3, "q_port3_lpm", "L/min", CB_LPM, "%.6f", "flow out of the machine at P3 (case included)"),
    S(q_source1, "q_source1_lpm", "L/min", CB_LPM, "%.6f", "flow from the P1 source"),
    S(q_load, "q_load_lpm", "L/min", CB_LPM, "%.6f", "flow into the load after the P2 line"),
    S(speed, "speed_rpm", "rpm", CB_RPM, "%.5f", "block speed"),
    S(torque, "torque_nm", "N m", 1.0, "%.5f", "sum of the piston torques on the block"),
};

const cb_field_table cb_simulate_sample_fields = {
    .name = "simulate_sample",
    .description = "the time-domain model over one revolution (simulate.csv)",
    .fields = sample_fields,
    .n = CB_F_COUNT(sample_fields),
    .record_size = sizeof(sample_row),
};

typedef struct chamber_row {
    double time, angle;
    int piston, port_head, port_foot;
    double p_head, p_foot, v_head, v_foot, q_head, q_foot;
} chamber_row;

#define C(member, nm, un, sc, fmt, desc) CB_F_REAL(chamber_row, member, nm, un, sc, fmt, 0, desc)

static const cb_field chamber_fields[] = {
    C(time, "time_ms", "ms", CB_MS, "%.6f", "time from the start of the revolution"),
    C(angle, "angle_deg", "deg", CB_DEG, "%.4f", "block angle"),
    CB_F_INT(chamber_row, piston, "piston", 0, "piston 1..N_P"),
    C(p_head, "p_head_bar", "bar", CB_BAR, "%.5f", "head (annulus) chamber pressure"),
    C(p_foot, "p_foot_bar", "bar", CB_BAR, "%.5f", "foot chamber pressure"),
    C(v_head, "v_head_cc", "cc", CB_CC, "%.6f", "head chamber volume"),
    C(v_foot, "v_foot_cc", "cc", CB_CC, "%.6f", "foot chamber volume"),
    C(q_head, "q_head_lpm", "L/min", CB_LPM, "%.6f", "valve flow into the head chamber"),
    C(q_foot, "q_foot_lpm", "L/min", CB_LPM, "%.6f", "valve flow into the foot chamber"),
    CB_F_INT(chamber_row, port_head, "port_head", 0, "port the head chamber is open to (1..3), 0 closed"),
    CB_F_INT(chamber_row, port_foot, "port_foot", 0, "port the foot chamber is open to (1..3), 0 closed"),
};

const cb_field_table cb_simulate_chamber_fields = {
    .name = "simulate_chamber",
    .description = "every chamber of the time-domain model over one revolution (chambers.csv)",
    .fields = chamber_fields,
    .n = CB_F_COUNT(chamber_fields),
    .record_size = sizeof(chamber_row),
};

/* ---- spectrum of the P2 line ------------------------------------------------- */

typedef struct harmonic_row {
    int order;
    double frequency, p2, q_port2, q_load;
} harmonic_row;

#define H(member, nm, un, sc, fmt, desc) CB_F_REAL(harmonic_row, member, nm, un, sc, fmt, 0, desc)

static const cb_field harmonic_fields[] = {
    CB_F_INT(harmonic_row, order, "order", 0, "multiple of the rotation frequency"),
    H(frequency, "frequency_hz", "Hz", 1.0, "%.5f", "frequency of the order"),
    H(p2, "p2_amplitude_bar", "bar", CB_BAR, "%.6e", "P2 line pressure, single-sided peak amplitude"),
    H(q_port2, "q_port2_amplitude_lpm", "L/min", CB_LPM, "%.6e", "flow out of the P2 port, amplitude"),
    H(q_load, "q_load_amplitude_lpm", "L/min", CB_LPM, "%.6e", "flow into the load after the P2 line, amplitude"),
};

const cb_field_table cb_simulate_harmonic_fields = {
    .name = "simulate_harmonic",
    .description = "harmonics of the time-domain model's P2 line over the recorded revolution (spectrum.csv)",
    .fields = harmonic_fields,
    .n = CB_F_COUNT(harmonic_fields),
    .record_size = sizeof(harmonic_row),
};

/* Lobes N_L from the record: the head chamber of piston 1 opens to P1 once
 * per lobe (runs of port 1, counted cyclically). */
static int lobes_of(const SR *r)
{
    const int n = r->samples, np = r->pistons;
    int runs = 0;
    for (int k = 0; k < n; k++) {
        const int prev = r->port_head[(size_t)((k + n - 1) % n) * (size_t)np];
        if (r->port_head[(size_t)k * (size_t)np] == 1 && prev != 1)
            runs++;
    }
    return runs > 0 ? runs : 1;
}

/* x over the revolution (at the record's times, period T) on n uniform times
 * j T / n, linear between samples, wrapped periodically. */
static void resample_time(const SR *r, const double *x, double period, double *out)
{
    const int n = r->samples;
    int k = 0;
    for (int j = 0; j < n; j++) {
        const double t = period * j / n;
        while (k + 1 < n && r->time[k + 1] <= t)
            k++;
        const double t0 = r->time[k], x0 = x[k];
        const double t1 = k + 1 < n ? r->time[k + 1] : period + r->time[0];
        const double x1 = k + 1 < n ? x[k + 1] : x[0];
        out[j] = t1 > t0 ? x0 + (x1 - x0) * (t - t0) / (t1 - t0) : x0;
    }
}

/* The harmonics of p2, the P2 port flow and the load flow (orders 1..*kmax
 * of the rotation frequency, uniform in time). rows has room for n/2. */
static cb_status spectrum(const SR *r, int kmax, harmonic_row *rows, cb_error *err)
{
    const int n = r->samples;
    const double period = 2.0 * M_PI / r->omega;
    double *x = malloc((size_t)n * sizeof *x), *a = malloc((size_t)(kmax + 1) * sizeof *a);
    cb_status st = x && a ? CB_OK : cb_error_set(err, CB_ERR_NOMEM, "simulate: out of memory");
    const double *series[3] = {r->p_line2, r->q_port2, r->q_load};
    for (int q = 0; q < 3 && st == CB_OK; q++) {
        resample_time(r, series[q], period, x);
        if ((st = cb_harmonics(x, (size_t)n, kmax, a, NULL, err)) != CB_OK)
            break;
        for (int k = 1; k <= kmax; k++) {
            harmonic_row *h = &rows[k - 1];
            h->order = k;
            h->frequency = k / period;
            double *dst = q == 0 ? &h->p2 : q == 1 ? &h->q_port2 : &h->q_load;
            *dst = a[k];
        }
    }
    free(x);
    free(a);
    return st;
}

/* ---- pictures ---------------------------------------------------------------- */

/* A growing gnuplot body. */
typedef struct sbuf {
    char *s;
    size_t len, cap;
    int oom;
} sbuf;

#if defined(__GNUC__)
__attribute__((format(printf, 2, 3)))
#endif
static void sb_printf(sbuf *b, const char *fmt, ...)
{
    if (b->oom)
        return;
    for (;;) {
        va_list ap;
        va_start(ap, fmt);
        const int k = vsnprintf(b->s ? b->s + b->len : NULL, b->s ? b->cap - b->len : 0, fmt, ap);
        va_end(ap);
        if (k < 0) {
            b->oom = 1;
            return;
        }
        if (b->s && b->len + (size_t)k < b->cap) {
            b->len += (size_t)k;
            return;
        }
        const size_t cap = 2 * (b->cap + (size_t)k + 1024);
        char *t = realloc(b->s, cap);
        if (!t) {
            b->oom = 1;
            return;
        }
        b->s = t;
        b->cap = cap;
    }
}

static cb_status render(const char *dir, const char *name, int w, int h, sbuf *b,
                        cb_write_report *rep, cb_error *err)
{
    if (b->oom) {
        free(b->s);
        return cb_error_set(err, CB_ERR_NOMEM, "simulate: out of memory");
    }
    const cb_status st = plot_render_report(dir, name, w, h, b->s, "simulate", rep, err);
    free(b->s);
    memset(b, 0, sizeof *b);
    return st;
}

/* Port colours: 0 trapped, P1, P2, P3 (strong for lines, light for shading). */
static const char *const port_strong[4] = {"#555555", "#0072b2", "#d55e00", "#009e73"};
static const char *const port_light[4] = {"#bdbdbd", "#9ecae1", "#fdae6b", "#a1d99b"};
static const char *const port_name[4] = {"trapped (no port open)", "open to P1", "open to P2", "open to P3"};
static const char *const piston_colour[8] = {"#000000", "#cc79a7", "#e69f00", "#56b4e9",
                                             "#7f3c8d", "#3969ac", "#a5aa99", "#80ba5a"};

/* Legend entries for the ports of a chamber (c 0 head: P1, P3; 1 foot: P2,
 * P3) and its trapped phases. */
static void port_legend(sbuf *b, int c, int strong)
{
    for (int p = 1; p <= 4; p++) {
        const int q = p % 4; /* P1, P2, P3, trapped */
        if ((c == 0 && q == 2) || (c == 1 && q == 1))
            continue;
        sb_printf(b, ", NaN with boxes fs solid 1.0 noborder lc rgb '%s' title '%s'",
                  strong ? port_strong[q] : port_light[q], port_name[q]);
    }
}

static cb_status plot_chambers(const char *dir, const SR *r, int lobes, cb_write_report *rep, cb_error *err)
{
    const int n = r->samples, np = r->pistons;
    sbuf b = {0};
    sb_printf(&b,
              "set datafile separator ','\n"
              "set multiplot layout 2,1 title \"Chamber pressures over one revolution (%.0f rpm, %.1f ms): "
              "p_1 = %.1f, p_2 = %.1f, p_3 = %.1f bar; bars: the port each chamber is open to\" font ',13'\n"
              "set xlabel 'block angle [deg]'\n"
              "set ylabel 'chamber pressure [bar]'\n"
              "set xrange [0:360]\n"
              "set xtics %g\n"
              "set key outside right center vertical box opaque samplen 2 spacing 1.1 font ',10'\n",
              r->speed_rpm, 2.0 * M_PI / r->omega / CB_MS, r->p1 / CB_BAR, r->p2 / CB_BAR, r->p3 / CB_BAR,
              180.0 / lobes);
    int obj = 1;
    for (int c = 0; c < 2; c++) {
        const double *pc = c == 0 ? r->p_head : r->p_foot;
        const int *port = c == 0 ? r->port_head : r->port_foot;
        double lo = INFINITY, hi = -INFINITY;
        for (size_t q = 0; q < (size_t)n * (size_t)np; q++) {
            lo = fmin(lo, pc[q]);
            hi = fmax(hi, pc[q]);
        }
        const double pad = 0.05 * fmax(hi - lo, 1e5);
        const double y0 = (lo - pad) / CB_BAR, y1 = (hi + pad) / CB_BAR;
        const double top = y0 + (y1 - y0) / 0.76; /* the port bars above the curves */
        sb_printf(&b, "set title '%s'\nset yrange [%.6g:%.6g]\n",
                  c == 0 ? "head (annulus) chambers: the motor side, filled from P1, emptied to P3"
                         : "foot chambers: the pump side, filled from P3, delivering to P2",
                  y0, top);
        const double band = 0.22 / np;
        for (int i = 0; i < np; i++) {
            const double g0 = 0.77 + band * (np - 1 - i) + 0.1 * band, g1 = g0 + 0.8 * band;
            int k0 = 0;
            for (int k = 1; k <= n; k++) {
                const int pk0 = port[(size_t)k0 * (size_t)np + (size_t)i];
                if (k < n && port[(size_t)k * (size_t)np + (size_t)i] == pk0)
                    continue;
                const double a0 = r->angle[k0] / CB_DEG, a1 = k < n ? r->angle[k] / CB_DEG : 360.0;
                const int pc_ = pk0 >= 0 && pk0 <= 3 ? pk0 : 0;
                sb_printf(&b, "set object %d rect from first %.5g, graph %.4f to first %.5g, graph %.4f "
                              "fc rgb '%s' fs solid 1.0 noborder behind\n",
                          obj++, a0, g0, a1, g1, port_light[pc_]);
                k0 = k;
            }
            sb_printf(&b, "set label %d 'piston %d' at graph 1.01, graph %.4f left textcolor rgb '%s' font ',10'\n",
                      obj++, i + 1, 0.5 * (g0 + g1), piston_colour[i % 8]);
        }
        sb_printf(&b, "plot ");
        for (int i = 0; i < np; i++)
            sb_printf(&b, "%s'chambers.csv' skip 1 every %d::%d using 2:%d with lines lw %.1f lc rgb '%s' "
                          "title 'piston %d'",
                      i ? ", " : "", np, i, c == 0 ? 4 : 5, i == 0 ? 2.2 : 1.4, piston_colour[i % 8], i + 1);
        sb_printf(&b, ", %.6g with lines dt 2 lc rgb '%s' lw 1 title 'mean p_%d', %.6g with lines dt 2 lc rgb '%s' "
                      "lw 1 title 'mean p_3'",
                  (c == 0 ? r->p1 : r->p2) / CB_BAR, port_strong[c == 0 ? 1 : 2], c == 0 ? 1 : 2, r->p3 / CB_BAR,
                  port_strong[3]);
        port_legend(&b, c, 0);
        sb_printf(&b, "\nunset object\nunset label\n");
    }
    sb_printf(&b, "unset multiplot\n");
    return render(dir, "chambers", 1300, 950, &b, rep, err);
}

static void stats(const double *x, int n, double *mean, double *lo, double *hi)
{
    double s = 0.0;
    *lo = INFINITY;
    *hi = -INFINITY;
    for (int k = 0; k < n; k++) {
        s += x[k];
        *lo = fmin(*lo, x[k]);
        *hi = fmax(*hi, x[k]);
    }
    *mean = s / n;
}

static cb_status plot_outlet(const char *dir, const SR *r, int lobes, cb_write_report *rep, cb_error *err)
{
    const int n = r->samples;
    double qm, qlo, qhi, lm, llo, lhi, pm, plo, phi;
    stats(r->q_port2, n, &qm, &qlo, &qhi);
    stats(r->q_load, n, &lm, &llo, &lhi);
    stats(r->p_line2, n, &pm, &plo, &phi);
    const double qpad = 0.08 * fmax(qhi - qlo, 1e-9), lpad = 0.1 * fmax(lhi - llo, 1e-6 * fabs(lm) + 1e-12);
    const double ppad = 0.1 * fmax(phi - plo, 1e-6 * fabs(pm) + 1.0);
    sbuf b = {0};
    sb_printf(&b,
              "set datafile separator ','\n"
              "set multiplot layout 3,1 title \"P2 outlet over one revolution (%.0f rpm, %.1f ms), "
              "Q_1 = %.2f L/min, mean p_2 = %.1f bar\" font ',13'\n"
              "set xrange [0:360]\n"
              "set xtics %g\n"
              "set xlabel 'block angle [deg]'\n"
              "set key top right horizontal box opaque samplen 2 spacing 1.1\n"
              "set title \"flow out of the P2 port: ±%.2f %% (%s); flow into the load after the line: ±%.3f %%\"\n"
              "set ylabel 'flow [L/min]'\n"
              "set yrange [%.6g:%.6g]\n"
              "plot 'simulate.csv' skip 1 using 2:7 with lines ls 2 title 'P2 port flow', \\\n"
              "     '' skip 1 using 2:10 with lines ls 1 lw 2.4 title 'load flow (after the line)', \\\n"
              "     0 with lines lc rgb '#555555' lw 1 notitle\n"
              "set title \"flow into the load after the P2 line (zoomed): mean %.4f L/min, ±%.4f %%\"\n"
              "set yrange [%.8g:%.8g]\n"
              "plot 'simulate.csv' skip 1 using 2:10 with lines ls 1 title 'load flow', "
              "%.8g with lines dt 2 lc rgb '#555555' lw 1 title 'mean'\n"
              "set title \"P2 line pressure: mean %.2f bar, %.3f bar peak to peak\"\n"
              "set ylabel 'p_2 [bar]'\n"
              "set yrange [%.8g:%.8g]\n"
              "plot 'simulate.csv' skip 1 using 2:4 with lines ls 3 title 'P2 line pressure', "
              "%.8g with lines dt 2 lc rgb '#555555' lw 1 title 'mean'\n"
              "unset multiplot\n",
              r->speed_rpm, 2.0 * M_PI / r->omega / CB_MS, r->q1 / CB_LPM, r->p2 / CB_BAR, 180.0 / lobes,
              r->q2_port_ripple_pct, qlo < 0.0 ? "it reverses at the commutations" : "no reversal",
              r->q2_line_ripple_pct, (qlo - qpad) / CB_LPM, (qhi + 4 * qpad) / CB_LPM, lm / CB_LPM,
              r->q2_line_ripple_pct, (llo - lpad) / CB_LPM, (lhi + 4 * lpad) / CB_LPM, lm / CB_LPM, pm / CB_BAR,
              (phi - plo) / CB_BAR, (plo - ppad) / CB_BAR, (phi + 4 * ppad) / CB_BAR, pm / CB_BAR);
    return render(dir, "outlet", 1200, 1050, &b, rep, err);
}

static cb_status plot_pv(const char *dir, const SR *r, cb_write_report *rep, cb_error *err)
{
    const int np = r->pistons;
    sbuf b = {0};
    sb_printf(&b,
              "set datafile separator ','\n"
              "set multiplot layout 1,2 title \"p–V loops of piston 1, time-domain model (paper fig. 11): "
              "p_1 = %.1f, p_2 = %.1f, p_3 = %.1f bar, %.0f rpm\" font ',13'\n"
              "set xlabel 'chamber volume [cc]'\n"
              "set ylabel 'chamber pressure [bar]'\n"
              "set key center center box opaque samplen 2 spacing 1.1 font ',10'\n"
              "pc(p) = p == 1 ? 0x%s : p == 2 ? 0x%s : p == 3 ? 0x%s : 0x%s\n"
              "set offsets graph 0.04, graph 0.04, graph 0.06, graph 0.06\n",
              r->p1 / CB_BAR, r->p2 / CB_BAR, r->p3 / CB_BAR, r->speed_rpm, port_strong[1] + 1,
              port_strong[2] + 1, port_strong[3] + 1, port_strong[0] + 1);
    for (int c = 0; c < 2; c++) {
        sb_printf(&b,
                  "set title '%s'\n"
                  "plot 'chambers.csv' skip 1 every %d::0 using %d:%d:(pc($%d)) with lines lw 2.6 lc rgb variable "
                  "notitle, \\\n"
                  "     %.6g with lines dt 2 lw 1 lc rgb '%s' title 'mean p_%d', "
                  "%.6g with lines dt 2 lw 1 lc rgb '%s' title 'mean p_3'",
                  c == 0 ? "head chamber: motor cycle, filled from P1, emptied to P3"
                         : "foot chamber: pump cycle, filled from P3, delivering to P2",
                  np, c == 0 ? 6 : 7, c == 0 ? 4 : 5, c == 0 ? 10 : 11, (c == 0 ? r->p1 : r->p2) / CB_BAR,
                  port_strong[c == 0 ? 1 : 2], c == 0 ? 1 : 2, r->p3 / CB_BAR, port_strong[3]);
        port_legend(&b, c, 1);
        sb_printf(&b, "\n");
    }
    sb_printf(&b, "unset multiplot\n");
    return render(dir, "pv", 1400, 660, &b, rep, err);
}

static cb_status plot_spectrum(const char *dir, const SR *r, int lobes, const harmonic_row *h, int kmax,
                               cb_write_report *rep, cb_error *err)
{
    const int npnl = r->pistons * lobes;
    double pmax = 0.0, qmax = 0.0;
    int dom = 0;
    for (int k = 0; k < kmax; k++) {
        if (h[k].p2 > pmax) {
            pmax = h[k].p2;
            dom = k;
        }
        qmax = fmax(qmax, h[k].q_port2);
    }
    /* orders below 1e-9 of the largest are round-off (the periodic state
     * repeats every commutation): not drawn */
    const double pcut = 1e-9 * pmax, qcut = 1e-9 * qmax;
    const double rot = r->omega / (2.0 * M_PI);
    const double bw = fmax(0.7, 0.25 * npnl);
    sbuf b = {0};
    sb_printf(&b,
              "set datafile separator ','\n"
              "set multiplot layout 2,1 title \"Spectrum of the P2 outlet: orders of the rotation frequency (%.2f Hz), "
              "N_P N_L = %d; single-sided peak amplitudes\" font ',13'\n"
              "set style fill solid 0.85 border -1\n"
              "set xrange [0:%d]\n"
              "set xtics %d\n"
              "set grid xtics ytics\n"
              "set xlabel 'order k (multiple of the rotation frequency); frequency = k × %.2f Hz'\n"
              "set key top right box opaque\n"
              "set title \"P2 line pressure: largest harmonic order %d (%.1f Hz), %.4f bar amplitude; "
              "%.3f bar peak to peak in time\"\n"
              "set ylabel 'pressure amplitude [bar]'\n"
              "set yrange [0:%.6g]\n"
              "set boxwidth %.3g\n"
              "plot 'spectrum.csv' skip 1 using 1:($3 > %.6g ? $3 : NaN) with boxes lc rgb '#009e73' "
              "title 'p_2, line pressure at the port'\n"
              "set title 'flows (log scale): out of the P2 port, and into the load after the line'\n"
              "set ylabel 'flow amplitude [L/min]'\n"
              "set logscale y\n"
              "set format y '10^{%%L}'\n"
              "set yrange [%.6g:%.6g]\n"
              "set boxwidth %.3g\n"
              "plot 'spectrum.csv' skip 1 using ($1-%.3g):($4 > %.6g ? $4 : NaN) with boxes lc rgb '#d55e00' "
              "title 'P2 port flow', \\\n"
              "     '' skip 1 using ($1+%.3g):($5 > %.6g ? $5 : NaN) with boxes lc rgb '#0072b2' "
              "title 'load flow'\n"
              "unset multiplot\n",
              rot, npnl, kmax + npnl / 2 + 1, npnl, rot, h[dom].order, h[dom].frequency, pmax / CB_BAR,
              r->p2_ripple / CB_BAR, fmax(1.2 * pmax / CB_BAR, 1e-6), bw, pcut / CB_BAR,
              fmax(qmax * 1e-5, 1e-300) / CB_LPM, fmax(qmax * 5.0, 1e-290) / CB_LPM, 0.5 * bw, 0.25 * bw,
              qcut / CB_LPM, 0.25 * bw, qcut / CB_LPM);
    return render(dir, "spectrum", 1100, 860, &b, rep, err);
}

cb_status cb_simulate_write(const cb_simulate_result *r, const char *dir,
                            const cb_write_options *o, cb_write_report *rep,
                            cb_error *err)
{
    cb_write_frame w;
    cb_write_begin(&w, &o, &rep);
    if (!r || !r->time || r->samples < 4 || r->pistons <= 0 || !(r->omega > 0.0))
        return cb_error_set(err, CB_ERR_INPUT, "simulate: no result to write (run cb_simulate_run first)");
    const size_t n = (size_t)r->samples, np = (size_t)r->pistons;
    const int lobes = lobes_of(r);
    int kmax = 8 * r->pistons * lobes;
    if (kmax > r->samples / 2)
        kmax = r->samples / 2;
    sample_row *s = calloc(n, sizeof *s);
    chamber_row *c = calloc(n * np, sizeof *c);
    harmonic_row *h = calloc((size_t)kmax, sizeof *h);
    if (!s || !c || !h) {
        free(s);
        free(c);
        free(h);
        return cb_error_set(err, CB_ERR_NOMEM, "simulate: out of memory");
    }
    for (size_t k = 0; k < n; k++) {
        s[k] = (sample_row){r->time[k], r->angle[k], r->p_line1[k], r->p_line2[k], r->p_line3[k],
                            r->q_port1[k], r->q_port2[k], r->q_port3[k], r->q_source1[k],
                            r->q_load[k], r->speed[k], r->torque[k]};
        for (size_t i = 0; i < np; i++) {
            const size_t q = k * np + i;
            c[q] = (chamber_row){r->time[k], r->angle[k], (int)i + 1, r->port_head[q], r->port_foot[q],
                                 r->p_head[q], r->p_foot[q], r->v_head[q], r->v_foot[q],
                                 r->q_head[q], r->q_foot[q]};
        }
    }
    cb_status st = spectrum(r, kmax, h, err);
    if (st == CB_OK)
        st = cb_mkdir(dir, err);
    if (st == CB_OK)
        st = cb_table_file_write(dir, "simulate.csv", &cb_simulate_sample_fields, s, n, rep, err);
    if (st == CB_OK)
        st = cb_table_file_write(dir, "chambers.csv", &cb_simulate_chamber_fields, c, n * np, rep, err);
    if (st == CB_OK)
        st = cb_table_file_write(dir, "spectrum.csv", &cb_simulate_harmonic_fields, h, (size_t)kmax, rep, err);
    if (st == CB_OK && o->plots) {
        rep->images = 1;
        if ((st = plot_chambers(dir, r, lobes, rep, err)) == CB_OK &&
            (st = plot_outlet(dir, r, lobes, rep, err)) == CB_OK && (st = plot_pv(dir, r, rep, err)) == CB_OK)
            st = plot_spectrum(dir, r, lobes, h, kmax, rep, err);
    }
    free(s);
    free(c);
    free(h);
    return st;
}
