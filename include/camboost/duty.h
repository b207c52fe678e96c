/* camboost: duty cycles, design variants and the evaluation of a design
 * over its duty (the figures of merit a sweep or an optimiser compares).
 *
 * A duty cycle is a short list of operating points, each an inlet pressure
 * and flow (the bench form of the paper: p1 and Q1 set, p2 found) with its
 * p3, oil temperature and a weight (the share of the time spent there).
 * Evaluating a design over its duty builds its model once, solves every
 * duty point and reports one record of figures (cb_evaluation): the
 * duty-weighted efficiency, the range of pressure ratios, the worst outlet
 * ripple, the cavitation margin, the speed, the kinematic limits and the
 * space claim. Every sweep row and every optimiser candidate is one
 * evaluation, so both report the same numbers under the same names (field
 * table "evaluation").
 *
 * Study files declare a duty as sections [duty] or [duty-NAME] (one point
 * each), keys in the parameter table's section "duty":
 *
 *   [duty-rated]
 *   p1_bar = 200      ; inlet pressure, required
 *   q1_lpm = 20       ; inlet flow, required
 *   p3_bar = 20       ; low-pressure port (default 20 bar)
 *   temp_c = 50       ; oil temperature (default 50 degC)
 *   weight = 0.5      ; share of the duty (default 1; normalised)
 */
#ifndef CAMBOOST_DUTY_H
#define CAMBOOST_DUTY_H

#include "camboost/export.h"

#include <stddef.h>

#include "camboost/design.h"
#include "camboost/params.h"
#include "camboost/point.h"
#include "camboost/status.h"

CB_BEGIN_DECLS

#define CB_DUTY_MAX 32
#define CB_DUTY_NAME_MAX 32

typedef struct cb_duty_point {
    char name[CB_DUTY_NAME_MAX]; /* "rated", or "1", "2", ... */
    double p1, q1;   /* Pa gauge, m3/s */
    double p3;       /* Pa gauge */
    double temp;     /* K */
    double weight;   /* >= 0; the weights of a duty sum to more than 0 */
} cb_duty_point;

typedef struct cb_duty {
    int n;
    cb_duty_point point[CB_DUTY_MAX];
} cb_duty;

/* The default duty of a design: its rated point (machine.rated_pressure_bar,
 * rated_flow_lpm) with weight 0.5, half the rated pressure at the rated flow
 * (0.25) and the rated pressure at half the rated flow (0.25), at p3 20 bar
 * and 50 degC: the full load and the two part loads a booster spends its
 * time in (an assumption, documented in docs/model.md §14). */
void cb_duty_default(cb_duty *duty, const cb_design *d);

/* Read the [duty] / [duty-NAME] sections of a file (other sections are
 * skipped: the study's own reader checks them). CB_ERR_INPUT if there is
 * none; a key error names the file, line, key, value and range as a design
 * file's does. *duty is changed only on success. */
cb_status cb_duty_load(const char *path, cb_duty *duty, cb_error *err);

/* Validate: 1..CB_DUTY_MAX points, each within the parameter table's ranges
 * and p1 > p3, weights >= 0 summing to more than 0. */
cb_status cb_duty_check(const cb_duty *duty, cb_error *err);

/* ---- design variants ----------------------------------------------------- */

/* The values a study gives a numeric design parameter. */
#define CB_RANGE_LEVELS_MAX 64
typedef struct cb_param_range {
    char name[CB_PARAM_NAME_MAX]; /* "section.key" */
    int integer;     /* an integer key (machine.pistons): whole values only */
    double lo, hi;   /* engineering units of the key, lo <= hi */
    int nlevels;     /* 0: the interval [lo, hi]; else the values level[] */
    double level[CB_RANGE_LEVELS_MAX];
} cb_param_range;

/* Parse the values of design parameter `name` (a numeric key of the
 * parameter table, looked up with a "did you mean" on a typo):
 *   FROM:TO      the interval (an integer key: every whole value in it,
 *                at most CB_RANGE_LEVELS_MAX)
 *   FROM:TO:N    N evenly spaced levels, both ends included (N >= 2)
 *   A,B,C        the listed values (at least one)
 * Every value must lie in the key's allowed range and FROM < TO.
 * CB_ERR_UNKNOWN_KEY, CB_ERR_SYNTAX or CB_ERR_RANGE naming the parameter,
 * the text and the allowed range; *r is written only on success. */
cb_status cb_param_range_parse(const char *name, const char *text, cb_param_range *r,
                               cb_error *err);

/* A variant of `base`: each parameter names[i] ("section.key", numeric) set
 * to values[i] in its engineering unit (marked given), then the dependent
 * geometry derived (camboost/sizing.h: keys the base did not give follow
 * their rules) and the result validated. A variant that breaks a rule or a
 * range is refused with the key, its value and the range (CB_ERR_RANGE,
 * CB_ERR_GEOMETRY); *out is written only on success. */
cb_status cb_design_variant(const cb_design *base, size_t n,
                            const char *const *names, const double *values,
                            cb_design *out, cb_error *err);

/* ---- evaluation ------------------------------------------------------------ */

typedef enum cb_evaluation_status {
    CB_EVAL_OK = 0,       /* the design was built and its duty points solved */
    CB_EVAL_NO_SOLUTION,  /* built, but no duty point runs (all inoperable or
                             not converged): efficiency 0, ratios absent */
    CB_EVAL_INFEASIBLE    /* the design (or its model) was refused: see reason */
} cb_evaluation_status;

typedef struct cb_evaluation {
    cb_evaluation_status status;
    char reason[512];           /* infeasible: the refusal, one line */
    int points;                 /* duty points solved */
    int count[5];               /* duty points per region (camboost/study.h
                                   cb_region: valid, counter-productive,
                                   inoperable, cavitating, not converged) */
    double efficiency;          /* duty-weighted eq. 14 efficiency: sum of
                                   w_i eta_i / sum of w_i, eta_i = 0 at a
                                   point without a solution (inoperable, not
                                   converged) */
    double efficiency_min;      /* lowest efficiency over the duty points */
    double ratio_min, ratio_max;/* pressure ratio p2/p1 over the solved points */
    double ratio_theoretical;   /* D_M/D_P (eq. 5) */
    double q2_ripple_max_pct;   /* worst P2 flow ripple of the quasi-static
                                   model over the duty points, +-% */
    double p3_margin_min;       /* Pa: lowest p3 - min_p3 over the solved
                                   points (< 0: a point cavitates) */
    double speed_max_rpm;       /* highest block speed over the duty points */
    double max_pressure_angle;  /* rad, of the cam (kinematics) */
    double curvature_margin;    /* min |R_p| / r_roller (> 1: no undercut) */
    double outer_diameter, length; /* m, envelope (camboost/sizing.h) */
    double mass;                /* kg */
    double power_density;       /* W/kg at the rated point */
    cb_point point[CB_DUTY_MAX];/* the solved duty points, in duty order */
} cb_evaluation;

/* Evaluate design d (validated here) over duty at the angular step
 * step_rad (0: 1 deg, as the CLI). CB_OK whenever a record was filled,
 * including an infeasible design (e->status, e->reason); a failure status
 * only for invalid arguments (a duty that fails cb_duty_check, NULL).
 * Deterministic: the same inputs give bitwise the same record, in any
 * thread (no shared state). */
cb_status cb_design_evaluate(const cb_design *d, const cb_duty *duty, double step_rad,
                             cb_evaluation *e, cb_error *err);

/* "ok", "no_solution", "infeasible". */
const char *cb_evaluation_status_name(cb_evaluation_status s);

CB_END_DECLS

#endif
