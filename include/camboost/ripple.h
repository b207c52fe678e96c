/* camboost: the flow-stability study (paper §4.3, fig. 17; docs/model.md §10.2).
 *
 * Tools for a periodic delivered flow: ripple statistics, the harmonics of
 * one period (DFT, any length: GSL mixed-radix real FFT), a periodic
 * resampler to put the booster's angle-resolved Q2(theta) on a time axis
 * (t = theta / omega), and the outlet-pressure pulsation implied by each
 * flow harmonic into a downstream line compliance.
 *
 * Pressure pulsation, a documented simplification: the outlet line is one
 * lumped hydraulic capacitance C = V_line / beta (beta the oil's tangent
 * bulk modulus at the outlet pressure), with nothing else attached at the
 * ripple frequencies. A flow harmonic Q_k sin(2 pi f_k t) into it gives
 *     dp_k = Q_k / (2 pi f_k C)
 * (continuity, C dp/dt = dQ). It neglects the load's resistance R (valid
 * when 2 pi f_k R C >> 1, true for a throttled load at the booster's
 * multiples of N_P N_L n), wave effects in long lines (valid when the line
 * is short against the wavelength a / f_k, ~10 m at 120 Hz) and the
 * harmonics' phases (the per-harmonic amplitudes do not add to a peak). */
#ifndef CAMBOOST_RIPPLE_H
#define CAMBOOST_RIPPLE_H

#include "camboost/export.h"

#include <stddef.h>

#include "camboost/design.h"
#include "camboost/intensifier.h"
#include "camboost/output.h"
#include "camboost/point.h"
#include "camboost/status.h"

CB_BEGIN_DECLS

/* Default outlet line volume for the pulsation estimate, m3 (0.5 L: a few
 * metres of 12-16 mm hose) [assumption]. */
#define CB_RIPPLE_LINE_VOLUME_DEFAULT 0.5e-3

typedef struct cb_ripple_stats {
    double mean, min, max;   /* of the samples */
    double ripple_pct;       /* 100 (max - min) / (2 |mean|); 0 if mean 0 */
    double peak_to_peak;     /* max - min */
    double dip_pct;          /* 100 (min - mean) / |mean|, <= 0 */
    double rise_pct;         /* 100 (max - mean) / |mean|, >= 0 */
} cb_ripple_stats;

/* Statistics of n >= 1 samples (all zero for n == 0). */
void cb_ripple_stats_eval(const double *x, size_t n, cb_ripple_stats *s);

/* Harmonics of x[0..n-1], n uniform samples of exactly one period (the
 * sample after the last would be x[0] again). amplitude[k], k = 0..kmax,
 * is the single-sided peak amplitude of order k (the k-th multiple of the
 * fundamental): x(t) = mean + sum_k amplitude[k] cos(k w t + phase_k).
 * The DC term is not a ripple harmonic: amplitude[0] = 0 and the mean goes
 * to *mean (may be NULL). For 0 < k < n/2, amplitude[k] = 2 |X_k| / n; for
 * k = n/2 (n even) it is |X_k| / n. Parseval: the variance of x equals
 * sum_{0<k<n/2} amplitude[k]^2 / 2 + amplitude[n/2]^2 (n even) when kmax
 * reaches n/2. Requires n >= 2 and 1 <= kmax <= n/2 (CB_ERR_RANGE).
 * Any n (gsl_fft_real_transform, mixed radix). */
cb_status cb_harmonics(const double *x, size_t n, int kmax, double *amplitude,
                       double *mean, cb_error *err);

/* C = V / beta, m3/Pa. */
double cb_line_capacitance(double volume, double beta);

/* dp_k = Q_k / (2 pi f_k C), Pa (0 when f_k or C is not positive). */
double cb_pulsation_amplitude(double q_amplitude, double frequency,
                              double capacitance);

/* One harmonic of a delivered flow and its pressure pulsation. */
typedef struct cb_harmonic {
    int order;          /* multiple of the fundamental (rotation) frequency */
    double frequency;   /* Hz */
    double q_amplitude; /* m3/s */
    double p_amplitude; /* Pa, into the line capacitance */
} cb_harmonic;

/* Spectrum of one period of a delivered flow q[0..n-1] whose period has the
 * frequency `fundamental` (Hz; the rotation frequency for the booster):
 * h[k-1] for orders k = 1..kmax. *dominant (may be NULL) is the order of
 * the largest flow amplitude, or 0 when every amplitude is below 1e-9 of
 * the mean flow (no ripple). Errors as cb_harmonics, and CB_ERR_RANGE for a
 * non-positive fundamental or capacitance, CB_ERR_NOMEM. */
cb_status cb_ripple_spectrum(const double *q, size_t n, double fundamental,
                             double capacitance, int kmax, cb_harmonic *h,
                             int *dominant, cb_error *err);

/* Resample a periodic sequence: x[0..n-1] are the values at times
 * j period / n; out[i] = x at t0 + i dt, linear between samples, wrapped
 * periodically (exact at the sample times). n >= 1, period > 0. */
cb_status cb_periodic_sample(const double *x, size_t n, double period,
                             double t0, double dt, size_t m, double *out,
                             cb_error *err);

/* ---- the study: the booster beside an oscillating intensifier ----------------
 *
 * One booster point solved with its angle-resolved record; its delivered
 * flow Q2(theta) over one revolution, put on a time axis t = theta / omega,
 * set beside the double-acting oscillating intensifier of
 * camboost/intensifier.h fed with the same flow Q1 at the same pressure p1;
 * the harmonics of Q2 and the outlet-pressure pulsation they cause in the
 * line capacitance; the p-V loops of one piston's head (motor) and foot
 * (pump) chambers against their ideal loops (compress.h, paper fig. 11).
 *
 * The intensifier is the design's [intensifier] (cb_intensifier_spec),
 * resolved at the solved point: ratio CB_INTENSIFIER_RATIO_IDEAL is the
 * booster's D_M / D_P = A_a / A_F, _POINT its (p2 - p3)/(p1 - p3); an auto
 * fill pressure is p3, an auto outlet pressure the frictionless
 * p_fill + i (p1 - p_fill), an auto bulk modulus the oil's secant modulus
 * from fill to outlet pressure at the point's temperature.
 *
 * Errors name the parameter: intensifier.<key> for the [intensifier] keys
 * (ratio, plunger_diameter_mm, stroke_mm, dead_volume_cc, reversal_ms,
 * fill_pressure_bar, outlet_pressure_bar, bulk_modulus_mpa) and
 * ripple.orders, ripple.window_ms, ripple.line_volume_l for the settings below
 * (err->param, value and range filled, in the unit the name carries). */

/* Orders of the intensifier's own spectrum reported (of its stroke
 * frequency 2 f). */
#define CB_RIPPLE_INTENSIFIER_ORDERS 4
/* Most samples of the time series: a longer window is sampled coarser. */
#define CB_RIPPLE_MAX_SAMPLES 200000
/* Allowed settings (SI): line volume [1 mL, 1 m3], window 0 or
 * [1 ms, 600 s]. */
#define CB_RIPPLE_LINE_VOLUME_MIN 1e-6
#define CB_RIPPLE_LINE_VOLUME_MAX 1.0
#define CB_RIPPLE_WINDOW_MIN 1e-3
#define CB_RIPPLE_WINDOW_MAX 600.0

typedef struct cb_ripple_settings {
    cb_conditions point;  /* the booster point (forward); default P1_Q1
                             200 bar, 20 L/min, p3 20 bar, 50 degC, every loss */
    int orders;           /* harmonics of the rotation frequency reported;
                             0: 4 N_P N_L, capped at half the samples per
                             revolution (a larger value is an error) */
    double line_volume;   /* m3, outlet line for the pulsation estimate,
                             default CB_RIPPLE_LINE_VOLUME_DEFAULT */
    double window;        /* s, time span of the series; 0: 3 intensifier cycles */
    cb_intensifier_spec intensifier; /* copied from the design by the defaults */
    int dynamic;          /* 1 (default): the booster's outlet from the
                             time-domain model (cb_simulate_run at the point,
                             P1 held, the P2 line of line_volume into a load
                             orifice); 0: the quasi-static estimate only */
} cb_ripple_settings;

/* Where the booster's outlet flow of the study comes from. */
typedef enum cb_ripple_source {
    CB_RIPPLE_SOURCE_DYNAMIC = 0,  /* the dynamic model's periodic state */
    CB_RIPPLE_SOURCE_ESTIMATE = 1  /* the quasi-static point's commutation
                                      relaxation (a labelled estimate) */
} cb_ripple_source;

/* How the dynamic model fared at the point. */
typedef enum cb_ripple_dynamic_status {
    CB_RIPPLE_DYNAMIC_OK = 0,       /* settled and stable: used */
    CB_RIPPLE_DYNAMIC_UNSTABLE = 1, /* a periodic state, but unstable (Floquet
                                       multiplier > 1): a real machine hunts
                                       away from it; the estimate is used */
    CB_RIPPLE_DYNAMIC_FAILED = 2,   /* did not run (a stall) or did not
                                       settle: the estimate is used */
    CB_RIPPLE_DYNAMIC_OFF = 3       /* settings.dynamic = 0 */
} cb_ripple_dynamic_status;

/* Defaults as above; the intensifier from d (NULL: the reference design). */
void cb_ripple_settings_default(cb_ripple_settings *s, const cb_design *d);

/* One sample of the time series. */
typedef struct cb_ripple_sample {
    double time;          /* s; 0 is booster angle 0 and the start of an
                             intensifier stroke's precompression */
    double q_booster;     /* booster Q2, m3/s (linear between grid angles) */
    double q_intensifier; /* intensifier outlet flow, m3/s */
    double q_booster_estimate; /* the quasi-static estimate of the booster's
                             port flow, m3/s */
    double q_booster_line;     /* booster flow into the load after the line */
    double q_intensifier_line; /* intensifier flow into the same load after
                                  the same line, m3/s */
} cb_ripple_sample;

/* The intensifier as resolved at the point. */
typedef struct cb_ripple_intensifier {
    cb_intensifier machine;   /* with the resolved ratio */
    cb_intensifier_op op;     /* supply Q1, fill, outlet pressure, modulus */
    cb_intensifier_cycle cycle;
    int ratio_source;         /* cb_intensifier_ratio_mode the ratio came from */
    double drive_diameter;    /* m, sqrt(4 A_L / pi) */
    int n_harmonics;          /* CB_RIPPLE_INTENSIFIER_ORDERS */
    cb_harmonic *harmonics;   /* [n_harmonics]: orders m = 1.. of the stroke
                                 frequency 2 f (cb_intensifier_harmonic), the
                                 pulsation into the same line */
} cb_ripple_intensifier;

/* An ideal p-V loop (cb_pv_loop_ideal) and where its corners sit. */
typedef struct cb_ripple_pv_loop {
    double volume[5], pressure[5]; /* m3, Pa: the closed polygon */
    double theta[5];               /* rad: the dead centre of each corner */
    double bulk_modulus;           /* Pa, secant from p3 to the high pressure */
} cb_ripple_pv_loop;

typedef struct cb_ripple_result {
    /* the booster */
    cb_point point;             /* solved at settings.point */
    cb_point_angles angles;     /* its record over one revolution */
    int pistons, lobes;         /* N_P, N_L */
    int pistons_times_lobes;    /* N_P N_L: commutations per revolution */
    double rotation_hz;         /* n = |omega| / 2 pi */
    double rotation_period;     /* 1 / n, s */
    cb_ripple_stats booster;    /* of the booster's port flow Q2 over a
                                   revolution, from booster_source */
    int booster_source;         /* cb_ripple_source */
    int dynamic_status;         /* cb_ripple_dynamic_status */
    char dynamic_reason[256];   /* why the dynamic model was not used */
    double floquet_multiplier;  /* of the dynamic periodic state (NaN: none) */
    cb_ripple_stats booster_dynamic;  /* port flow of the dynamic periodic
                                   state, when one was found (used or not) */
    cb_ripple_stats booster_estimate; /* port flow of the quasi-static
                                   commutation relaxation (labelled estimate) */
    /* both machines into the same P2 line (line_volume, rigid, the oil at
     * p2) ending in the same load orifice (sized to pass the booster's mean
     * flow at its mean p2), each at its periodic steady state */
    double load_area;           /* m2 */
    cb_ripple_stats booster_line, intensifier_line; /* flow into the load */
    double booster_line_p2, intensifier_line_p2;    /* Pa, mean line pressure */
    double booster_line_p2_ripple, intensifier_line_p2_ripple; /* Pa p-p */
    /* the booster's port flow over one revolution, uniform in time
     * (n_revolution samples from t = 0), the series the harmonics and the
     * samples are taken from */
    size_t n_revolution;
    double *q_revolution;
    int orders;                 /* harmonics[0..orders-1] = orders 1..orders */
    cb_harmonic *harmonics;     /* of the rotation frequency */
    int dominant;               /* order of the largest, 0: no ripple */
    double line_volume;         /* m3 */
    double line_bulk_modulus;   /* Pa, tangent modulus at p2 */
    double capacitance;         /* m3/Pa, line_volume / line_bulk_modulus */
    /* the intensifier */
    cb_ripple_intensifier intensifier;
    /* the time series: n_samples from t = 0 to window, step dt (one booster
     * grid step, coarser when the window needs more than
     * CB_RIPPLE_MAX_SAMPLES) */
    double window, dt;          /* s */
    size_t n_samples;
    cb_ripple_sample *samples;
    /* p-V: dead centres of piston 1 over the first lobe (from its head
     * volume) and the ideal loops at the point's port pressures */
    double theta_inner, theta_outer; /* rad */
    double stroke;              /* m, h of the cam */
    cb_ripple_pv_loop motor;    /* head chamber, P3 <-> P1 (clockwise) */
    cb_ripple_pv_loop pump;     /* foot chamber, P3 <-> P2 (counter-clockwise) */
} cb_ripple_result;

/* Run the study. CB_ERR_RANGE/CB_ERR_INPUT for bad settings (naming the
 * parameter, its value and bound), CB_ERR_NOT_CONVERGED when the booster
 * point is inoperable or does not converge, CB_ERR_NUMERIC for a non-finite
 * value, CB_ERR_NOMEM. On success *r owns its arrays (cb_ripple_free); on
 * failure *r is left empty. */
cb_status cb_ripple_run(const cb_model *m, const cb_ripple_settings *s,
                        cb_ripple_result *r, cb_error *err);

/* Frees the arrays and zeroes the struct. Safe on a zeroed result and NULL. */
void cb_ripple_free(cb_ripple_result *r);

/* Write into dir (created): ripple.csv (field table "ripple_sample"),
 * harmonics.csv ("harmonic"), pv.csv ("ripple_pv": the simulated loops of
 * every piston, closed at 360 deg, then the two 5-corner ideal loops) and,
 * with o->plots, the pictures ripple (paper fig. 17), harmonics and pv
 * (fig. 11). o may be NULL (defaults); rep (may be NULL) lists the files.
 * Pictures gnuplot could not render are a warning in rep, not an error. */
cb_status cb_ripple_write(const cb_ripple_result *r, const char *dir,
                          const cb_write_options *o, cb_write_report *rep,
                          cb_error *err);

CB_END_DECLS

#endif
