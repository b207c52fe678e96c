/* camboost: calibration of a design's empirical coefficients to bench data
 * (paper §3.3.2, §3.4, §4.4: eq. 15, table 1, figs. 19-20).
 *
 * The model's friction curves, ring leakage constants, bearing constants
 * and loss coefficients are semi-empirical. Calibration fits any numeric
 * design keys (cb_design_set_value names, "seals.head_ring_alpha_lpm_per_bar",
 * "friction.roller_bushing_scale", ...) to bench points (camboost/compare.h)
 * by bounded nonlinear least squares:
 *
 *   residuals   for every bench point i in the fit, the eq. 15 errors of
 *               p2 and Q2 as fractions, (x_sim - x_exp) / x_exp: relative
 *               errors, so that pressure and flow count alike;
 *   cost        sum of their squares (both before and after the fit);
 *   bounds      each parameter stays inside its range of the parameter
 *               table through a logistic map x = min + (max - min) / (1 +
 *               exp(-u)); the fit is unconstrained in u;
 *   solver      GSL gsl_multifit_nlinear, trust region (Levenberg-Marquardt),
 *               forward-difference Jacobian in u with the step `fd_step`;
 *   evaluation  every residual vector rebuilds the model (cb_model_create)
 *               from the design with the trial values and runs the bench
 *               comparison (cb_compare_run) on `threads` threads.
 *
 * The fit uses the bench points the comparison counts at the starting
 * values (ok, counterproductive, cavitating); a point that stops operating
 * at a trial value, or a trial design the model refuses, counts its
 * residuals as 1 (100 %), so that the solver steps back.
 *
 * Standard errors come from the covariance at the solution,
 * gsl_multifit_nlinear_covar (J^T J)^-1 in u, mapped to the parameters by
 * dx/du and scaled by the residual variance cost / (m - p) (m residuals,
 * p parameters); the correlation matrix from the same covariance.
 *
 * Leave-one-out: for each bench point of the fit, the parameters without it
 * and the prediction of that point by them (eq. 15 errors of the
 * prediction). CB_CALIBRATE_LOO_REFIT refits from the fitted values without
 * the point (a full refit, m - 2 residuals); CB_CALIBRATE_LOO_LINEAR
 * ("linear") takes one Gauss-Newton step from the fitted values without the point,
 * with the Jacobian at the solution (no model evaluation: u_-i = u -
 * (J^T J - J_i^T J_i)^-1 (J^T r - J_i^T r_i), the point predicted by the
 * linearisation r_i + J_i (u_-i - u)). */
#ifndef CAMBOOST_CALIBRATE_H
#define CAMBOOST_CALIBRATE_H

#include "camboost/export.h"

#include <stddef.h>

#include "camboost/compare.h"
#include "camboost/design.h"
#include "camboost/output.h"
#include "camboost/params.h"
#include "camboost/status.h"

CB_BEGIN_DECLS

#define CB_CALIBRATE_PARAMS_MAX 16

typedef enum cb_calibrate_loo_mode {
    CB_CALIBRATE_LOO_REFIT = 0,    /* a full refit without each point */
    CB_CALIBRATE_LOO_LINEAR = 1, /* one Gauss-Newton step (see above) */
    CB_CALIBRATE_LOO_NONE = 2      /* no leave-one-out */
} cb_calibrate_loo_mode;

/* "refit", "linear", "none" (NULL for another value). */
const char *cb_calibrate_loo_name(int mode);

/* Called after every model evaluation (one residual vector), from the
 * calling thread; `evaluations` counts them from 1. */
typedef void (*cb_calibrate_tick)(void *ctx, int evaluations);

typedef struct cb_calibrate_settings {
    const char *measured;     /* bench CSV file (camboost/compare.h format) */
    const cb_bench *bench;    /* or the bench points themselves (measured is
                                 then only a name); one of them is required */
    const char *fit;          /* "SECTION.KEY[,SECTION.KEY...]", required:
                                 numeric design keys, each once, at most
                                 CB_CALIBRATE_PARAMS_MAX */
    int skip_bad;             /* cb_bench_load's skip_bad */
    double step;              /* rad, the model's angular step (default 1 deg) */
    unsigned losses;          /* CB_LOSS_* mask (default every loss) */
    int threads;              /* of the comparison; <= 0: OpenMP's default */
    int max_iterations;       /* per fit (default 50) */
    double xtol, gtol, ftol;  /* GSL driver tolerances (1e-8, 1e-8, 1e-10) */
    double fd_step;           /* forward-difference step in u (default 1e-3) */
    int loo;                  /* cb_calibrate_loo_mode (default refit) */
    cb_calibrate_tick tick;   /* may be NULL */
    void *tick_ctx;
} cb_calibrate_settings;

/* measured, bench, fit NULL; skip_bad 0; step 1 deg; every loss; threads
 * 0; 50 iterations; tolerances as above; fd_step 1e-3; refit; no tick. */
void cb_calibrate_settings_default(cb_calibrate_settings *s);

/* One fitted parameter, in the engineering unit of its key (the unit of
 * cb_design_get). */
typedef struct cb_calibrate_param {
    char name[CB_PARAM_NAME_MAX]; /* "section.key" */
    char unit[32];
    double initial;           /* the design's value (nudged inside the range
                                 by 1e-6 of it when it sat on a bound) */
    double value;             /* fitted */
    double std_error;         /* NaN when the covariance is singular */
    double min, max;          /* the parameter table's range (the bounds) */
    int at_bound;             /* 1: the fit ends within 1e-6 of the range of
                                 a bound (the standard error then means
                                 little) */
} cb_calibrate_param;

/* One entry of the correlation matrix (p x p, row-major, diagonal 1). */
typedef struct cb_calibrate_corr {
    char a[CB_PARAM_NAME_MAX], b[CB_PARAM_NAME_MAX];
    double r;                 /* NaN when the covariance is singular */
} cb_calibrate_corr;

/* Table 1 (eq. 15 statistics) of one stage: before or after, pressure or
 * flow. */
typedef struct cb_calibrate_table1 {
    char stage[8];            /* "before", "after" */
    char quantity[12];        /* "pressure", "flow" */
    cb_compare_stats stats;   /* percent */
} cb_calibrate_table1;

/* One bench point left out and predicted. */
typedef struct cb_calibrate_loo {
    int line;                 /* of the bench file */
    double p1, q1;            /* measured inputs, Pa, m3/s */
    double p2, q2;            /* measured outlet, Pa, m3/s */
    double pressure_error_pct, flow_error_pct; /* eq. 15 of the calibrated
                                                  model, the point in the fit */
    double loo_pressure_error_pct, loo_flow_error_pct; /* eq. 15 of the
                                  prediction without the point; NaN when the
                                  refit failed or the point does not operate */
    int iterations;           /* of the refit (0 for linear) */
} cb_calibrate_loo;

/* Field tables (camboost/fields.h): "calibrate_param" (calibrate_params.csv,
 * the JSON `fitted` values), "calibrate_corr" (calibrate_correlation.csv),
 * "calibrate_table1" (calibrate_table1.csv), "calibrate_loo"
 * (calibrate_loo.csv) and "calibrate" (the JSON summary). */
typedef struct cb_calibrate {
    char measured[CB_PATH_MAX];  /* the bench file */
    char design_name[CB_NAME_MAX];
    int nparams;
    cb_calibrate_param *params;
    int ncorr;                   /* nparams * nparams */
    cb_calibrate_corr *corr;
    int npoints;                 /* bench points in the fit */
    int nresiduals;              /* 2 npoints */
    int iterations, evaluations; /* of the fit; evaluations counts every
                                    model evaluation of the run (leave-one-out
                                    included) */
    double cost_before, cost_after; /* sum of squared relative errors */
    double rms_before_pct, rms_after_pct; /* 100 sqrt(cost / m) */
    double sigma_pct;            /* 100 sqrt(cost_after / (m - p)) */
    int converged;               /* 1: a GSL convergence test was met */
    char status[64];             /* "converged (small step)", "converged
                                    (small gradient)", "converged (small
                                    cost change)", "iteration limit", "no
                                    progress" */
    int ntable1;                 /* 4 */
    cb_calibrate_table1 *table1; /* before pressure, before flow, after
                                    pressure, after flow */
    cb_compare before, after;    /* the comparisons at the start and the
                                    fitted values (every bench point) */
    int loo_mode;
    int nloo;
    cb_calibrate_loo *loo;       /* one per point in the fit, bench order */
    cb_compare_stats loo_pressure, loo_flow; /* of the leave-one-out errors */
    cb_design design;            /* the calibrated design (the input design
                                    with the fitted values set) */
} cb_calibrate;

/* Fit s->fit of design d to the bench (s->bench, or read from s->measured
 * with the model of d at s->step). Errors (CB_ERR_INPUT unless said): no
 * bench, no fit list, an empty name in it; a key the parameter table does
 * not know (CB_ERR_UNKNOWN_KEY, with "did you mean"); a key that is not a
 * number (a path, a word, an integer count; or a real-or-word key holding
 * a word); a key twice; more than CB_CALIBRATE_PARAMS_MAX keys; a range
 * without room (min = max); fewer bench points in the fit than parameters
 * plus one (CB_ERR_RANGE); the design itself (cb_model_create) and the
 * bench (cb_bench_load). A fit that reaches the iteration limit is not an
 * error (status says so). On failure *r is empty. */
cb_status cb_calibrate_run(const cb_design *d, const cb_calibrate_settings *s,
                           cb_calibrate *r, cb_error *err);

void cb_calibrate_free(cb_calibrate *r);

/* DIR/calibrate_params.csv, calibrate_correlation.csv, calibrate_table1.csv,
 * calibrate_loo.csv (unless the mode was none), calibrated.ini (the design,
 * cb_design_save), and DIR/before/ and DIR/after/ with compare.csv and the
 * pictures of figs. 19-20 (cb_compare_write, with o->plots). Creates DIR.
 * o and rep may be NULL; files are listed in rep relative to DIR. */
cb_status cb_calibrate_write(const cb_calibrate *r, const char *dir,
                             const cb_write_options *o, cb_write_report *rep,
                             cb_error *err);

/* The result as JSON into j: `fitted` as {"SECTION.KEY": {"value": ...,
 * "std_error": ..., ...}} (field table "calibrate_param"), then the
 * "calibrate" table (statistics, table 1, correlation, leave-one-out). */
cb_status cb_calibrate_json(const cb_calibrate *r, cb_json *j, cb_error *err);

CB_END_DECLS

#endif
