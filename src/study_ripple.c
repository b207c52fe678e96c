/* camboost: the flow-stability study and its tools (see ripple.h; paper
 * §4.3, fig. 17; p-V loops of fig. 11). */
#include "camboost/camboost.h"
#include "camboost/ripple.h"
#include "camboost/simulate.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "model_impl.h"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_fft_real.h>

void cb_ripple_stats_eval(const double *x, size_t n, cb_ripple_stats *s)
{
    memset(s, 0, sizeof *s);
    if (n == 0)
        return;
    double lo = x[0], hi = x[0], sum = 0.0;
    for (size_t i = 0; i < n; i++) {
        lo = fmin(lo, x[i]);
        hi = fmax(hi, x[i]);
        sum += x[i];
    }
    s->mean = sum / (double)n;
    s->min = lo;
    s->max = hi;
    s->peak_to_peak = hi - lo;
    const double am = fabs(s->mean);
    if (am > 1e-300) {
        s->ripple_pct = 100.0 * (hi - lo) / (2.0 * am);
        s->dip_pct = 100.0 * (lo - s->mean) / am;
        s->rise_pct = 100.0 * (hi - s->mean) / am;
    }
}

cb_status cb_harmonics(const double *x, size_t n, int kmax, double *amplitude,
                       double *mean, cb_error *err)
{
    if (n < 2)
        return cb_error_set(err, CB_ERR_RANGE,
                            "harmonics: %zu samples per period, need at least 2", n);
    if (kmax < 1 || (size_t)kmax > n / 2)
        return cb_error_set(err, CB_ERR_RANGE,
                            "harmonics: order %d is out of range [1, %zu] for %zu samples per period",
                            kmax, n / 2, n);
    cb_library_init();
    double *data = malloc(n * sizeof *data);
    gsl_fft_real_wavetable *wt = gsl_fft_real_wavetable_alloc(n);
    gsl_fft_real_workspace *ws = gsl_fft_real_workspace_alloc(n);
    cb_status st = CB_OK;
    if (!data || !wt || !ws) {
        st = cb_error_set(err, CB_ERR_NOMEM, "harmonics: out of memory (%zu samples)", n);
        goto done;
    }
    memcpy(data, x, n * sizeof *data);
    if (gsl_fft_real_transform(data, 1, n, wt, ws) != GSL_SUCCESS) {
        st = cb_error_set(err, CB_ERR_NUMERIC, "harmonics: FFT of %zu samples failed", n);
        goto done;
    }
    /* GSL half-complex layout: data[0] = X_0; Re X_k = data[2k-1] and
     * Im X_k = data[2k] for 0 < k < n/2 (for n odd, k <= (n-1)/2 = n/2 in
     * integer division, and 2k <= n-1); for n even, X_{n/2} = data[n-1]
     * (real). */
    if (mean)
        *mean = data[0] / (double)n;
    amplitude[0] = 0.0;
    for (int k = 1; k <= kmax; k++) {
        const size_t kk = (size_t)k;
        if (n % 2 == 0 && kk == n / 2)
            amplitude[k] = fabs(data[n - 1]) / (double)n;
        else
            amplitude[k] = 2.0 * hypot(data[2 * kk - 1], data[2 * kk]) / (double)n;
    }
done:
    free(data);
    if (wt)
        gsl_fft_real_wavetable_free(wt);
    if (ws)
        gsl_fft_real_workspace_free(ws);
    return st;
}

double cb_line_capacitance(double volume, double beta)
{
    return volume / beta;
}

double cb_pulsation_amplitude(double q_amplitude, double frequency,
                              double capacitance)
{
    if (!(frequency > 0.0) || !(capacitance > 0.0))
        return 0.0;
    return q_amplitude / (2.0 * M_PI * frequency * capacitance);
}

cb_status cb_ripple_spectrum(const double *q, size_t n, double fundamental,
                             double capacitance, int kmax, cb_harmonic *h,
                             int *dominant, cb_error *err)
{
    if (!(isfinite(fundamental) && fundamental > 0.0))
        return cb_error_set(err, CB_ERR_RANGE,
                            "ripple spectrum: fundamental frequency %g Hz must be > 0", fundamental);
    if (!(isfinite(capacitance) && capacitance > 0.0))
        return cb_error_set(err, CB_ERR_RANGE,
                            "ripple spectrum: line capacitance %g m3/Pa must be > 0", capacitance);
    if (kmax < 1 || (size_t)kmax > n / 2)
        return cb_error_set(err, CB_ERR_RANGE,
                            "harmonics: order %d is out of range [1, %zu] for %zu samples per period",
                            kmax, n / 2, n);
    double *amp = malloc(((size_t)kmax + 1) * sizeof *amp);
    if (!amp)
        return cb_error_set(err, CB_ERR_NOMEM, "ripple spectrum: out of memory");
    double mean = 0.0;
    cb_status st = cb_harmonics(q, n, kmax, amp, &mean, err);
    if (st != CB_OK) {
        free(amp);
        return st;
    }
    int best = 0;
    double top = 0.0;
    for (int k = 1; k <= kmax; k++) {
        h[k - 1].order = k;
        h[k - 1].frequency = k * fundamental;
        h[k - 1].q_amplitude = amp[k];
        h[k - 1].p_amplitude = cb_pulsation_amplitude(amp[k], k * fundamental, capacitance);
        if (amp[k] > top) {
            top = amp[k];
            best = k;
        }
    }
    free(amp);
    if (dominant)
        *dominant = top > 1e-9 * fabs(mean) ? best : 0;
    return CB_OK;
}

cb_status cb_periodic_sample(const double *x, size_t n, double period,
                             double t0, double dt, size_t m, double *out,
                             cb_error *err)
{
    if (n < 1 || !(isfinite(period) && period > 0.0) || !isfinite(t0) || !isfinite(dt))
        return cb_error_set(err, CB_ERR_RANGE,
                            "periodic sample: %zu samples, period %g s, t0 %g s, dt %g s",
                            n, period, t0, dt);
    for (size_t i = 0; i < m; i++) {
        double u = (t0 + (double)i * dt) / period;
        u = (u - floor(u)) * (double)n; /* in [0, n] */
        const double r = nearbyint(u);
        if (fabs(u - r) < 1e-9) /* on a sample, up to round-off */
            u = r;
        size_t j = (size_t)floor(u);
        const double w = u - (double)j;
        j %= n;
        const size_t j1 = (j + 1) % n;
        out[i] = w == 0.0 ? x[j] : (1.0 - w) * x[j] + w * x[j1];
    }
    return CB_OK;
}

/* ---- the study ------------------------------------------------------------- */

void cb_ripple_settings_default(cb_ripple_settings *s, const cb_design *d)
{
    memset(s, 0, sizeof *s);
    cb_conditions_default(&s->point);
    s->point.form = CB_FORM_P1_Q1;
    s->point.p1 = 200.0 * CB_BAR;
    s->point.q1 = 20.0 * CB_LPM;
    s->line_volume = CB_RIPPLE_LINE_VOLUME_DEFAULT;
    cb_design ref;
    if (!d) {
        cb_design_reference(&ref);
        d = &ref;
    }
    s->intensifier = d->intensifier;
    s->dynamic = 1;
}

void cb_ripple_free(cb_ripple_result *r)
{
    if (!r)
        return;
    free(r->harmonics);
    free(r->intensifier.harmonics);
    free(r->samples);
    free(r->q_revolution);
    if (r->angles.theta)
        cb_point_angles_free(&r->angles);
    memset(r, 0, sizeof *r);
}

static cb_status check_settings(const cb_ripple_settings *s, cb_error *err)
{
    if (s->point.reverse)
        return cb_error_set(err, CB_ERR_INPUT,
                            "ripple: point.reverse = 1: the study sets a booster (forward) beside "
                            "the intensifier");
    const double lv = s->line_volume / CB_LITRE, wms = s->window / CB_MS;
    if (!(isfinite(s->line_volume) && s->line_volume >= CB_RIPPLE_LINE_VOLUME_MIN &&
          s->line_volume <= CB_RIPPLE_LINE_VOLUME_MAX))
        return cb_error_set_range(err, CB_ERR_RANGE, "ripple.line_volume_l", lv, CB_RIPPLE_LINE_VOLUME_MIN / CB_LITRE,
                                  CB_RIPPLE_LINE_VOLUME_MAX / CB_LITRE,
                                  "ripple.line_volume_l %g L is out of range [%g, %g] L", lv,
                                  CB_RIPPLE_LINE_VOLUME_MIN / CB_LITRE, CB_RIPPLE_LINE_VOLUME_MAX / CB_LITRE);
    if (!(isfinite(s->window) && (s->window == 0.0 || (s->window >= CB_RIPPLE_WINDOW_MIN &&
                                                       s->window <= CB_RIPPLE_WINDOW_MAX))))
        return cb_error_set_range(err, CB_ERR_RANGE, "ripple.window_ms", wms, CB_RIPPLE_WINDOW_MIN / CB_MS,
                                  CB_RIPPLE_WINDOW_MAX / CB_MS,
                                  "ripple.window_ms %g ms is out of range [%g, %g] ms (0: 3 intensifier cycles)",
                                  wms, CB_RIPPLE_WINDOW_MIN / CB_MS, CB_RIPPLE_WINDOW_MAX / CB_MS);
    if (s->orders < 0)
        return cb_error_set_value(err, CB_ERR_RANGE, "ripple.orders", s->orders,
                                  "ripple.orders %d is out of range [1, half the samples per revolution] "
                                  "(0: 4 N_P N_L)", s->orders);
    const cb_intensifier_spec *x = &s->intensifier;
    if (x->ratio_mode < CB_INTENSIFIER_RATIO_IDEAL || x->ratio_mode > CB_INTENSIFIER_RATIO_GIVEN)
        return cb_error_set_param(err, CB_ERR_INPUT, "intensifier.ratio", "intensifier.ratio: unknown ratio mode %d",
                                  x->ratio_mode);
    return CB_OK;
}

/* The load orifice of the line model: Cd 0.7 (as the dynamic model's
 * default load), hydraulic diameter of a round hole. */
#define LINE_LOAD_XI (1.0 / (0.7 * 0.7))

typedef struct line_model {
    double volume, modulus, area, rho, nu, re_crit;
} line_model;

static double load_flow(const line_model *l, double p)
{
    return cb_orifice_flow(p, l->area, sqrt(4.0 * l->area / M_PI), LINE_LOAD_XI, l->rho, l->nu,
                           l->re_crit);
}

/* The periodic steady state of a line volume fed by the periodic flow q
 * (n samples over `period`, uniform) and drained by the load orifice:
 * V/K dp/dt = q - Q_load(p), trapezoidal in time, repeated period after
 * period until it repeats itself. q_load and p (n each) at the samples;
 * stats of both. */
static void line_periodic(const line_model *l, const double *q, size_t n, double period,
                          double *q_load, double *p)
{
    const double dt = period / (double)n, c = 0.5 * dt * l->modulus / l->volume;
    double mean = 0.0;
    for (size_t i = 0; i < n; i++)
        mean += q[i] / (double)n;
    /* start at the pressure that passes the mean flow */
    double x = 0.5 * l->rho * LINE_LOAD_XI * pow(fmax(mean, 0.0) / l->area, 2.0);
    for (int it = 0; it < 5000; it++) {
        const double x0 = x;
        double g = load_flow(l, x);
        for (size_t i = 0; i < n; i++) {
            p[i] = x;
            q_load[i] = g;
            const double qa = q[i], qb = q[(i + 1) % n];
            double y = x;
            for (int k = 0; k < 30; k++) {
                const double h = 1e-7 * fabs(y) + 1.0;
                const double gy = load_flow(l, y), gh = load_flow(l, y + h);
                const double f = y - x - c * (qa - g + qb - gy);
                const double df = 1.0 + c * (gh - gy) / h;
                const double step = f / df;
                y -= step;
                if (y < 0.0)
                    y = 0.0;
                if (fabs(step) < 1e-9 * fabs(y) + 1e-6)
                    break;
            }
            x = y;
            g = load_flow(l, x);
        }
        if (fabs(x - x0) < 1e-9 * fabs(x) + 1e-3)
            break;
    }
}

/* The booster's port flow over one revolution from the dynamic model's
 * periodic state, resampled uniformly in time. */
static cb_status dynamic_booster(const cb_model *m, const cb_ripple_settings *s, cb_ripple_result *r,
                                 cb_simulate_result *sr)
{
    const cb_point *p = &r->point;
    cb_simulate_settings ss;
    cb_simulate_settings_default(&ss);
    ss.form = CB_SIMULATE_P1_Q1;
    ss.p1 = p->p1;
    ss.q1 = p->q1;
    ss.p3 = p->p3;
    ss.temp = p->temp;
    ss.losses = s->point.losses;
    ss.line_volume[1] = s->line_volume;
    cb_error e;
    cb_status st = cb_simulate_run(m, &ss, sr, &e);
    if (st != CB_OK) {
        r->dynamic_status = CB_RIPPLE_DYNAMIC_FAILED;
        snprintf(r->dynamic_reason, sizeof r->dynamic_reason, "the dynamic model did not run: %.200s",
                 e.message);
        return st == CB_ERR_NOMEM ? st : CB_OK;
    }
    r->floquet_multiplier = sr->floquet_multiplier;
    cb_ripple_stats_eval(sr->q_port2, (size_t)sr->samples, &r->booster_dynamic);
    if (!sr->settled) {
        r->dynamic_status = CB_RIPPLE_DYNAMIC_FAILED;
        snprintf(r->dynamic_reason, sizeof r->dynamic_reason,
                 "the dynamic model did not settle (cycle change %.2g)", sr->cycle_change);
    } else if (!sr->stable) {
        r->dynamic_status = CB_RIPPLE_DYNAMIC_UNSTABLE;
        snprintf(r->dynamic_reason, sizeof r->dynamic_reason,
                 "the dynamic periodic state is unstable (Floquet multiplier %.2f per lobe period: the "
                 "rotor hunts away from it)",
                 sr->floquet_multiplier);
    } else {
        r->dynamic_status = CB_RIPPLE_DYNAMIC_OK;
    }
    return CB_OK;
}

/* Resample the dynamic record (uniform in angle) uniformly in time. */
static cb_status resample_dynamic(const cb_simulate_result *sr, double period, cb_ripple_result *r)
{
    const size_t n = (size_t)sr->samples;
    double *q = malloc(n * sizeof *q);
    if (!q)
        return CB_ERR_NOMEM;
    size_t j = 0;
    for (size_t i = 0; i < n; i++) {
        const double t = period * (double)i / (double)n;
        while (j + 1 < n && sr->time[j + 1] <= t)
            j++;
        const double t0 = sr->time[j], t1 = j + 1 < n ? sr->time[j + 1] : period;
        const double q1 = j + 1 < n ? sr->q_port2[j + 1] : sr->q_port2[0];
        const double w = t1 > t0 ? (t - t0) / (t1 - t0) : 0.0;
        q[i] = (1.0 - w) * sr->q_port2[j] + w * q1;
    }
    free(r->q_revolution);
    r->q_revolution = q;
    r->n_revolution = n;
    return CB_OK;
}

/* The booster: point, record, statistics and spectrum of Q2 (the dynamic
 * model's where it is settled and stable, else the quasi-static estimate),
 * and both machines' flows after the same line into the same load. */
static cb_status booster_setup(const cb_model *m, const cb_ripple_settings *s,
                               cb_ripple_result *r, cb_error *err)
{
    const cb_design *d = cb_model_design(m);
    cb_status st = cb_conditions_check(m, &s->point, err);
    if (st != CB_OK)
        return st;
    if ((st = cb_point_angles_create(m, &r->angles, err)) != CB_OK)
        return st;
    if ((st = cb_point_solve(m, &s->point, &r->point, &r->angles, err)) != CB_OK)
        return st;
    const cb_point *p = &r->point;
    if (p->status == CB_POINT_INOPERABLE || p->status == CB_POINT_NOT_CONVERGED)
        return cb_error_set(err, CB_ERR_NOT_CONVERGED, "ripple: the booster point at %g bar, %g L/min is %s: %s",
                            p->p1 / CB_BAR, p->q1 / CB_LPM, cb_point_status_name(p->status), p->reason);
    double omega = fabs(p->omega);
    if (!(omega > 0.0))
        return cb_error_set(err, CB_ERR_NOT_CONVERGED, "ripple: the booster does not turn at %g bar, %g L/min",
                            p->p1 / CB_BAR, p->q1 / CB_LPM);
    r->pistons = d->pistons;
    r->lobes = d->lobes;
    r->pistons_times_lobes = d->pistons * d->lobes;
    r->floquet_multiplier = NAN;
    /* the quasi-static estimate (constant speed: uniform in time) */
    const size_t ne = (size_t)r->angles.steps;
    cb_ripple_stats_eval(r->angles.q_port2, ne, &r->booster_estimate);
    r->n_revolution = ne;
    r->q_revolution = malloc(ne * sizeof *r->q_revolution);
    if (!r->q_revolution)
        return cb_error_set(err, CB_ERR_NOMEM, "ripple: out of memory");
    memcpy(r->q_revolution, r->angles.q_port2, ne * sizeof *r->q_revolution);
    r->booster_source = CB_RIPPLE_SOURCE_ESTIMATE;
    r->dynamic_status = CB_RIPPLE_DYNAMIC_OFF;
    double p2 = p->p2;
    if (s->dynamic) {
        cb_simulate_result sr;
        memset(&sr, 0, sizeof sr);
        st = dynamic_booster(m, s, r, &sr);
        if (st == CB_OK && r->dynamic_status == CB_RIPPLE_DYNAMIC_OK) {
            omega = sr.omega;
            p2 = sr.p2;
            st = resample_dynamic(&sr, 2.0 * M_PI / omega, r);
            r->booster_source = CB_RIPPLE_SOURCE_DYNAMIC;
        }
        cb_simulate_free(&sr);
        if (st != CB_OK)
            return cb_error_set(err, CB_ERR_NOMEM, "ripple: out of memory");
    }
    r->rotation_period = 2.0 * M_PI / omega;
    r->rotation_hz = 1.0 / r->rotation_period;
    const size_t n = r->n_revolution;
    cb_ripple_stats_eval(r->q_revolution, n, &r->booster);
    const int kdef = 4 * r->pistons_times_lobes;
    const int kmax = (int)(n / 2);
    if (s->orders > kmax)
        return cb_error_set_range(err, CB_ERR_RANGE, "ripple.orders", s->orders, 1, kmax,
                                  "ripple.orders %d is out of range [1, %d] (half the %zu samples per revolution)",
                                  s->orders, kmax, n);
    r->orders = s->orders ? s->orders : (kdef < kmax ? kdef : kmax);
    r->harmonics = calloc((size_t)r->orders, sizeof *r->harmonics);
    if (!r->harmonics)
        return cb_error_set(err, CB_ERR_NOMEM, "ripple: out of memory");
    r->line_volume = s->line_volume;
    r->line_bulk_modulus = cb_fluid_bulk_modulus(&m->fluid, p->temp, p2);
    r->capacitance = cb_line_capacitance(r->line_volume, r->line_bulk_modulus);
    /* the load orifice passing the booster's mean flow at its mean p2 */
    r->load_area = r->booster.mean / sqrt(2.0 * fmax(p2, CB_BAR) /
                                          (cb_fluid_density(&m->fluid, p->temp, p->p3) * LINE_LOAD_XI));
    r->booster_line_p2 = p2;
    return cb_ripple_spectrum(r->q_revolution, n, r->rotation_hz, r->capacitance, r->orders,
                              r->harmonics, &r->dominant, err);
}

static const char *ratio_key = "intensifier.ratio";

/* The intensifier resolved at the solved point. */
static cb_status intensifier_setup(const cb_model *m, const cb_ripple_settings *s,
                                   cb_ripple_result *r, cb_error *err)
{
    const cb_intensifier_spec *x = &s->intensifier;
    const cb_point *p = &r->point;
    cb_ripple_intensifier *ri = &r->intensifier;
    cb_design_summary sum;
    cb_tables_summary(m->t, &sum);
    double ratio = sum.area_annulus / sum.area_foot;
    ri->ratio_source = x->ratio_mode;
    if (x->ratio_mode == CB_INTENSIFIER_RATIO_POINT) {
        ratio = (p->p2 - p->p3) / (p->p1 - p->p3);
        if (!(ratio >= CB_INTENSIFIER_RATIO_MIN && ratio <= CB_INTENSIFIER_RATIO_MAX))
            return cb_error_set_range(err, CB_ERR_RANGE, ratio_key, ratio, CB_INTENSIFIER_RATIO_MIN,
                                      CB_INTENSIFIER_RATIO_MAX,
                                      "%s point: the booster's (p2 - p3)/(p1 - p3) = %g is out of range [%g, %g]",
                                      ratio_key, ratio, CB_INTENSIFIER_RATIO_MIN, CB_INTENSIFIER_RATIO_MAX);
    } else if (x->ratio_mode == CB_INTENSIFIER_RATIO_GIVEN) {
        ratio = x->ratio;
    }
    cb_intensifier *ix = &ri->machine;
    cb_intensifier_default(ix, ratio);
    ix->plunger_diameter = x->plunger_diameter;
    ix->stroke = x->stroke;
    ix->dead_volume = x->dead_volume;
    ix->reversal_time = x->reversal_time;
    cb_intensifier_op *op = &ri->op;
    op->q_supply = p->q1;
    op->p_fill = x->fill_auto ? p->p3 : x->fill_pressure;
    op->p_out = x->outlet_auto ? cb_intensifier_ideal_outlet(ratio, p->p1, op->p_fill) : x->outlet_pressure;
    if (!(op->p_out > op->p_fill))
        return cb_error_set_range(err, CB_ERR_RANGE, "intensifier.outlet_pressure_bar", op->p_out / CB_BAR,
                                  op->p_fill / CB_BAR, 5000.0,
                                  "intensifier outlet pressure %g bar (intensifier.outlet_pressure_bar) must be "
                                  "above its fill pressure %g bar (intensifier.fill_pressure_bar)",
                                  op->p_out / CB_BAR, op->p_fill / CB_BAR);
    op->bulk_modulus = x->bulk_modulus_auto
                           ? cb_fluid_secant_bulk_modulus(&m->fluid, p->temp, op->p_fill, op->p_out)
                           : x->bulk_modulus;
    cb_status st = cb_intensifier_eval(ix, op, &ri->cycle, err);
    if (st != CB_OK)
        return st;
    const cb_intensifier_cycle *c = &ri->cycle;
    ri->drive_diameter = sqrt(4.0 * c->area_drive / M_PI);
    ri->n_harmonics = CB_RIPPLE_INTENSIFIER_ORDERS;
    ri->harmonics = calloc(CB_RIPPLE_INTENSIFIER_ORDERS, sizeof *ri->harmonics);
    if (!ri->harmonics)
        return cb_error_set(err, CB_ERR_NOMEM, "ripple: out of memory");
    for (int k = 1; k <= CB_RIPPLE_INTENSIFIER_ORDERS; k++) {
        cb_harmonic *h = &ri->harmonics[k - 1];
        h->order = k;
        h->frequency = 2.0 * k * c->frequency;
        h->q_amplitude = cb_intensifier_harmonic(c, k);
        h->p_amplitude = cb_pulsation_amplitude(h->q_amplitude, h->frequency, r->capacitance);
    }
    return CB_OK;
}

/* Both machines' flows after the line, each at its periodic state. */
static cb_status line_setup(const cb_model *m, cb_ripple_result *r, double **qb_line,
                            double **qi_line, double **qi_port, size_t *ni, cb_error *err)
{
    const cb_point *p = &r->point;
    const line_model l = {r->line_volume, r->line_bulk_modulus, r->load_area,
                          cb_fluid_density(&m->fluid, p->temp, p->p3),
                          cb_fluid_kinematic_viscosity(&m->fluid, p->temp, p->p3),
                          cb_model_design(m)->critical_reynolds};
    const size_t nb = r->n_revolution;
    const double ti = 1.0 / r->intensifier.cycle.frequency;
    *ni = 4000;
    double *pb = malloc(nb * sizeof *pb), *pi = malloc(*ni * sizeof *pi);
    *qb_line = malloc(nb * sizeof **qb_line);
    *qi_line = malloc(*ni * sizeof **qi_line);
    *qi_port = malloc(*ni * sizeof **qi_port);
    if (!pb || !pi || !*qb_line || !*qi_line || !*qi_port) {
        free(pb);
        free(pi);
        return cb_error_set(err, CB_ERR_NOMEM, "ripple: out of memory");
    }
    line_periodic(&l, r->q_revolution, nb, r->rotation_period, *qb_line, pb);
    for (size_t i = 0; i < *ni; i++)
        (*qi_port)[i] = cb_intensifier_flow(&r->intensifier.cycle, ti * (double)i / (double)*ni);
    line_periodic(&l, *qi_port, *ni, ti, *qi_line, pi);
    cb_ripple_stats_eval(*qb_line, nb, &r->booster_line);
    cb_ripple_stats_eval(*qi_line, *ni, &r->intensifier_line);
    cb_ripple_stats ps;
    cb_ripple_stats_eval(pb, nb, &ps);
    r->booster_line_p2 = ps.mean;
    r->booster_line_p2_ripple = ps.peak_to_peak;
    cb_ripple_stats_eval(pi, *ni, &ps);
    r->intensifier_line_p2 = ps.mean;
    r->intensifier_line_p2_ripple = ps.peak_to_peak;
    free(pb);
    free(pi);
    return CB_OK;
}

/* Both flows on one time axis: one sample per booster record step, so
 * Q2(t) is the record itself, unless the window needs too many. */
static cb_status series_setup(const cb_model *m, const cb_ripple_settings *s, cb_ripple_result *r,
                              cb_error *err)
{
    r->window = s->window > 0.0 ? s->window : 3.0 / r->intensifier.cycle.frequency;
    r->dt = r->rotation_period / (double)r->n_revolution;
    if (r->window / r->dt + 1.0 > CB_RIPPLE_MAX_SAMPLES)
        r->dt = r->window / (CB_RIPPLE_MAX_SAMPLES - 1);
    const size_t ns = (size_t)floor(r->window / r->dt + 1e-9) + 1;
    double *qb_line = NULL, *qi_line = NULL, *qi_port = NULL;
    size_t ni = 0;
    cb_status st = line_setup(m, r, &qb_line, &qi_line, &qi_port, &ni, err);
    double *qb = malloc(ns * sizeof *qb), *qe = malloc(ns * sizeof *qe);
    double *qbl = malloc(ns * sizeof *qbl), *qil = malloc(ns * sizeof *qil);
    r->samples = malloc(ns * sizeof *r->samples);
    if (st == CB_OK && (!qb || !qe || !qbl || !qil || !r->samples))
        st = cb_error_set(err, CB_ERR_NOMEM, "ripple: out of memory (%zu samples)", ns);
    r->n_samples = ns;
    const double ti = 1.0 / r->intensifier.cycle.frequency;
    /* the estimate turns at the quasi-static speed */
    const double te = 2.0 * M_PI / fabs(r->point.omega);
    if (st == CB_OK)
        st = cb_periodic_sample(r->q_revolution, r->n_revolution, r->rotation_period, 0.0, r->dt, ns, qb, err);
    if (st == CB_OK)
        st = cb_periodic_sample(r->angles.q_port2, (size_t)r->angles.steps, te, 0.0, r->dt, ns, qe, err);
    if (st == CB_OK)
        st = cb_periodic_sample(qb_line, r->n_revolution, r->rotation_period, 0.0, r->dt, ns, qbl, err);
    if (st == CB_OK)
        st = cb_periodic_sample(qi_line, ni, ti, 0.0, r->dt, ns, qil, err);
    for (size_t i = 0; st == CB_OK && i < ns; i++) {
        cb_ripple_sample *x = &r->samples[i];
        x->time = (double)i * r->dt;
        x->q_booster = qb[i];
        x->q_intensifier = cb_intensifier_flow(&r->intensifier.cycle, x->time);
        x->q_booster_estimate = qe[i];
        x->q_booster_line = qbl[i];
        x->q_intensifier_line = qil[i];
    }
    free(qb);
    free(qe);
    free(qbl);
    free(qil);
    free(qb_line);
    free(qi_line);
    free(qi_port);
    return st;
}

/* Dead centres from piston 1's head volume over the first lobe; the ideal
 * loops (compress.h) of the head (motor, P3 <-> P1) and foot (pump,
 * P3 <-> P2) chambers at the point's port pressures, their corners drawn at
 * the dead centres. */
static void pv_setup(const cb_model *m, cb_ripple_result *r)
{
    const cb_point_angles *a = &r->angles;
    const cb_point *p = &r->point;
    const cb_design *d = cb_model_design(m);
    const int per_lobe = a->steps / r->lobes;
    int lo = 0, hi = 0;
    for (int j = 1; j < per_lobe; j++) {
        if (a->v_head[j * a->pistons] < a->v_head[lo * a->pistons])
            lo = j;
        if (a->v_head[j * a->pistons] > a->v_head[hi * a->pistons])
            hi = j;
    }
    const double idc = a->theta[lo], odc = a->theta[hi];
    r->theta_inner = idc;
    r->theta_outer = odc;
    cb_design_summary sum;
    cb_tables_summary(m->t, &sum);
    const double h = sum.stroke;
    r->stroke = h;
    const double v0h = d->head_dead_volume, v0f = d->foot_dead_volume;
    r->motor.bulk_modulus = cb_fluid_secant_bulk_modulus(&m->fluid, p->temp, p->p3, p->p1);
    r->pump.bulk_modulus = cb_fluid_secant_bulk_modulus(&m->fluid, p->temp, p->p3, p->p2);
    cb_pv_loop_ideal(v0h, v0h + sum.area_annulus * h, p->p3, p->p1, r->motor.bulk_modulus, 0,
                     r->motor.volume, r->motor.pressure);
    cb_pv_loop_ideal(v0f, v0f + sum.area_foot * h, p->p3, p->p2, r->pump.bulk_modulus, 1,
                     r->pump.volume, r->pump.pressure);
    const double lobe = 2.0 * M_PI / r->lobes;
    const double ang_motor[5] = {idc, idc, odc, odc, idc + lobe};
    const double ang_pump[5] = {idc, odc, odc, idc + lobe, idc + lobe};
    memcpy(r->motor.theta, ang_motor, sizeof ang_motor);
    memcpy(r->pump.theta, ang_pump, sizeof ang_pump);
}

static int finite_all(const double *v, size_t n, size_t stride)
{
    for (size_t i = 0; i < n; i++)
        if (!isfinite(v[i * stride]))
            return 0;
    return 1;
}

/* Every number that goes out must be finite. */
static int all_finite(const cb_ripple_result *r)
{
    const cb_ripple_intensifier *ri = &r->intensifier;
    const double v[] = {r->booster.mean, r->booster.ripple_pct, r->booster.peak_to_peak,
                        ri->cycle.q_mean, ri->cycle.ripple_pct, ri->cycle.peak_to_peak,
                        ri->cycle.frequency, r->capacitance, r->point.p2, r->rotation_hz};
    if (!finite_all(v, sizeof v / sizeof *v, 1))
        return 0;
    for (int k = 0; k < r->orders; k++)
        if (!isfinite(r->harmonics[k].q_amplitude) || !isfinite(r->harmonics[k].p_amplitude))
            return 0;
    for (size_t i = 0; i < r->n_samples; i++)
        if (!isfinite(r->samples[i].q_booster) || !isfinite(r->samples[i].q_intensifier) ||
            !isfinite(r->samples[i].q_booster_estimate) || !isfinite(r->samples[i].q_booster_line) ||
            !isfinite(r->samples[i].q_intensifier_line))
            return 0;
    const cb_point_angles *a = &r->angles;
    const size_t np = (size_t)a->steps * (size_t)a->pistons;
    return finite_all(a->p_head, np, 1) && finite_all(a->p_foot, np, 1) &&
           finite_all(a->v_head, np, 1) && finite_all(a->v_foot, np, 1) &&
           finite_all(r->motor.volume, 5, 1) && finite_all(r->motor.pressure, 5, 1) &&
           finite_all(r->pump.volume, 5, 1) && finite_all(r->pump.pressure, 5, 1);
}

cb_status cb_ripple_run(const cb_model *m, const cb_ripple_settings *s, cb_ripple_result *r,
                        cb_error *err)
{
    memset(r, 0, sizeof *r);
    cb_status st = check_settings(s, err);
    if (st == CB_OK)
        st = booster_setup(m, s, r, err);
    if (st == CB_OK)
        st = intensifier_setup(m, s, r, err);
    if (st == CB_OK)
        st = series_setup(m, s, r, err);
    if (st == CB_OK) {
        pv_setup(m, r);
        if (!all_finite(r))
            st = cb_error_set(err, CB_ERR_NUMERIC, "ripple: a non-finite value in the results (booster status %s)",
                              cb_point_status_name(r->point.status));
    }
    if (st != CB_OK)
        cb_ripple_free(r);
    return st;
}
