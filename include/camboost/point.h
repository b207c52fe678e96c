/* camboost: the operating point (paper §3.5, fig. 12).
 *
 * A point is given by one known pressure and one known flow (see
 * cb_point_form), plus p3 and the oil temperature, and solved with the model
 * of a design (camboost/model.h). The solver finds the block speed and the
 * unknown pressure so that the known port's flow continuity holds and the
 * mean torque on the rotor is zero, with every loss of paper §3.3–3.4: the
 * known flow fixes the speed at a trial pressure, and the torque balance is
 * a 1-D root in that pressure, found by a safeguarded secant search started
 * from a first guess (the caller's, or a share of the ideal pressure rise)
 * and a Newton step on the lossless slope; each trial pressure costs one
 * pass over the lobe. Gauge pressures and SI units throughout. */
#ifndef CAMBOOST_POINT_H
#define CAMBOOST_POINT_H

#include "camboost/export.h"

#include <stddef.h>
#include <stdio.h>

#include "camboost/design.h"
#include "camboost/model.h"
#include "camboost/status.h"

CB_BEGIN_DECLS

/* Which pair of port quantities is known. Forward (booster): P1 feeds,
 * P2 delivers. Reverse (reducer, block turned the other way): P2 feeds,
 * P1 delivers. Flows are the magnitudes the user sees: the feed flow into
 * the feeding port, the delivered flow out of the delivering one. */
typedef enum cb_point_form {
    CB_FORM_P1_Q1 = 0, /* p1, Q1 known -> p2, Q2, speed */
    CB_FORM_P2_Q2,     /* p2, Q2 known -> p1, Q1, speed */
    CB_FORM_Q1_P2,     /* Q1, p2 known -> p1 (test bench: inlet flow set,
                          outlet pressure set by an orifice) */
    CB_FORM_Q2_P1      /* Q2, p1 known -> p2 */
} cb_point_form;

/* Loss switches (all on by default). */
enum {
    CB_LOSS_THROTTLING = 1 << 0,
    CB_LOSS_FRICTION = 1 << 1,   /* roller/bushing and piston/bore */
    CB_LOSS_BEARING = 1 << 2,
    CB_LOSS_LEAKAGE = 1 << 3,
    CB_LOSS_COMPRESSIBILITY = 1 << 4,
    CB_LOSS_INERTIA = 1 << 5,    /* piston inertia (not a loss; zero mean) */
    CB_LOSS_ALL = (1 << 6) - 1
};

typedef struct cb_conditions {
    cb_point_form form;
    double p1, p2;  /* Pa gauge, the known one(s) */
    double q1, q2;  /* m3/s, the known one */
    double p3;      /* Pa gauge, low-pressure port (and case) */
    double temp;    /* K, oil temperature (isothermal model) */
    int reverse;    /* 1: reducer (P2 feeds, P1 delivers) */
    unsigned losses;/* CB_LOSS_* mask; 0 = lossless ideal transformer */
    double guess;   /* Pa: optional first guess of the unknown pressure
                       (e.g. a neighbouring map point's); 0 = none */
    int thermal;    /* 1: the oil properties at the mean oil temperature the
                       losses give (t_oil of cb_point), iterated to a fixed
                       point (CB_THERMAL_TOL_K, at most CB_THERMAL_MAX_ITER
                       solves; not_converged with a reason otherwise); 0:
                       at `temp` (the outlet temperatures are reported
                       either way) */
} cb_conditions;

/* The thermal coupling's fixed point: settled when the mean oil
 * temperature moves by less than CB_THERMAL_TOL_K between two solves (the
 * temperatures are reported to 0.01 degC; 0.01 K moves a VG 46 viscosity
 * by ~4e-4 at 50 degC), within CB_THERMAL_MAX_ITER solves (each moves the
 * temperature error by the small factor d(Delta T)/dT: a few solves). */
#define CB_THERMAL_TOL_K 0.01
#define CB_THERMAL_MAX_ITER 30

/* Defaults: form P1_Q1, p3 = 20 bar, 50 degC, all losses (paper §4). */
void cb_conditions_default(cb_conditions *c);

/* The paper's test conditions (§4), the defaults wherever conditions are not
 * given (points, studies, bench rows without these columns). */
#define CB_CONDITIONS_P3_DEFAULT_BAR 20.0
#define CB_CONDITIONS_TEMP_DEFAULT_C 50.0

/* Validate conditions against the model (p1 > p3, flows > 0, temperature
 * in the fluid's range, ...). CB_ERR_RANGE/CB_ERR_INPUT with a message
 * naming the quantity, its value and the bound. */
cb_status cb_conditions_check(const cb_model *m, const cb_conditions *c,
                              cb_error *err);

typedef enum cb_point_status {
    CB_POINT_OK = 0,
    CB_POINT_COUNTERPRODUCTIVE, /* booster: p2 < p1; reducer: Q1 < Q2 */
    CB_POINT_INOPERABLE,        /* losses exceed what the feed can drive */
    CB_POINT_CAVITATING,        /* a filling chamber falls below p_cav */
    CB_POINT_NOT_CONVERGED      /* see reason; no made-up numbers */
} cb_point_status;

const char *cb_point_status_name(cb_point_status s); /* "ok", ... */

/* Losses in W, each >= 0 (paper §3.3–3.4). */
typedef struct cb_losses {
    double throttle_p1, throttle_p2, throttle_p3; /* channel + valve drops */
    double leak_13, leak_23, leak_21;             /* dp * Q_leak per path */
    double friction_rb, friction_pb;              /* roller/bushing, piston/bore */
    double bearing;                               /* SKF moment * omega */
    double compress_head, compress_foot;          /* dead-volume switching */
} cb_losses;

#define CB_LOSS_COUNT 11
/* Names ("throttle_p1", ...) and values in a fixed order, for tables. */
const char *cb_loss_name(int i);
double cb_loss_value(const cb_losses *l, int i);
double cb_losses_total(const cb_losses *l);

/* Warnings: the point keeps its status, but lies where a sub-model is an
 * extrapolation (beyond the data an empirical curve was fitted to, or the
 * envelope the model was built and checked for). Bits of cb_point.warnings;
 * the rule and its bounds: docs/model.md §9.9 ("Fit ranges and warnings"). */
enum {
    CB_WARN_PRESSURE = 1 << 0,         /* highest port pressure above twice
                                          the rated point's */
    CB_WARN_SPEED = 1 << 1,            /* block speed above 4 x the rated
                                          point's */
    CB_WARN_RB_LOAD = 1 << 2,          /* roller/bushing p* beyond the
                                          family's load nodes */
    CB_WARN_RB_SOMMERFELD = 1 << 3,    /* roller/bushing S above the curve's
                                          range */
    CB_WARN_PB_LOAD = 1 << 4,          /* piston/bore p* beyond its nodes */
    CB_WARN_PB_SOMMERFELD = 1 << 5,    /* piston/bore S above the range */
    CB_WARN_MULTIPLE_SOLUTIONS = 1 << 6 /* inverse form: the forward relation
                                          is not monotonic, more than one
                                          pressure balances the torque */
};
#define CB_WARN_COUNT 7

/* Name of warning bit i (0..CB_WARN_COUNT-1: "pressure", "speed",
 * "roller_bushing_load", "roller_bushing_sommerfeld", "piston_bore_load",
 * "piston_bore_sommerfeld", "multiple_solutions"); NULL outside. */
const char *cb_point_warning_name(int i);

typedef struct cb_point {
    cb_point_status status;
    char reason[200];          /* why, for not_converged/inoperable/cavitating
                                  /counterproductive; and, at any solved status
                                  of an inverse form, the other solutions */
    int reverse;
    double p1, p2, p3;         /* Pa gauge */
    double temp;               /* K, the oil temperature of the conditions */
    double q1, q2, q3;         /* m3/s: q1 at P1, q2 at P2 (delivered or fed,
                                  as the user sees them, >= 0), q3 net out
                                  of P3 (< 0: P3 supplies) */
    double omega;              /* rad/s, signed */
    double speed_rpm;          /* |omega| in rpm */
    double pressure_ratio;     /* p2/p1 */
    double flow_ratio;         /* q2/q1 */
    double efficiency;         /* transformation efficiency, paper eq. 14 in
                                  the machine's direction: booster
                                  p2 Q2 / (p1 Q1), reducer p1 Q1 / (p2 Q2)
                                  (P3's flow not counted; a reducer's can
                                  exceed 1); 0 when inoperable */
    double efficiency_ideal;   /* lossless eq. 14 at the same p1, p3:
                                  booster (p3/r + p1 - p3)/p1, reducer its
                                  inverse */
    double efficiency_total;   /* power_out / power_in over all ports (P3
                                  included); 1 when lossless, both ways */
    double q2_ripple_pct;      /* P2 flow ripple, +-% of the mean */
    double q1_ripple_pct;      /* P1 flow ripple (the delivery of a reducer) */
    double min_p3;             /* Pa: lowest p3 keeping filling chambers above p_cav */
    double min_chamber_pressure; /* Pa, lowest filling-chamber pressure */
    double power_in, power_out;/* W: sum p Q over ports where flow enters/leaves */
    double power_net;          /* W: net hydraulic power into the machine,
                                  sum of mass flow x flow work from p3
                                  (cb_compress_flow_work): power_in -
                                  power_out for incompressible oil; with
                                  compressible oil it also counts the
                                  elastic energy the oil carries */
    cb_losses losses;
    double balance_error;      /* (power_net - losses)/power_in */
    /* flows behind the losses, m3/s (signed along the path name) */
    double q_leak_13, q_leak_23, q_leak_21, q_comp_head, q_comp_foot;
    /* mean torques on the rotor, N m (motoring positive) */
    double torque_pistons, torque_bearing;
    double bearing_radial_load, bearing_axial_load; /* N, mean */
    double viscosity, density; /* oil at the point: m2/s, kg/m3 */
    /* oil heating (docs/model.md §7.6), K: the temperature at each port
     * (the inlet temperature `temp` where oil enters; where it leaves,
     * heated by the losses: the delivered oil takes its port's throttling
     * and its chambers' commutation losses, the case oil every other loss
     * less what the housing gives the ambient), the mean oil temperature
     * (inlet + flow-weighted outlet) / 2, and the heat to the ambient, W */
    double t1, t2, t3, t_oil;
    double heat_ambient;
    int thermal_iterations;    /* solves of the thermal coupling (0 without) */
    int liftoff_steps;         /* grid steps where a roller left the cam */
    int iterations;            /* passes over the lobe the solve took */
    /* outside the fitted ranges (CB_WARN_*; set at ok, counterproductive
     * and cavitating points, 0 otherwise) */
    unsigned warnings;         /* CB_WARN_* bits */
    int warning_count;         /* bits set */
    char warning_names[160];   /* their names, comma-separated, "" for none */
    char warning_text[400];    /* one clause per warning with the value and
                                  the bound, "; "-separated */
} cb_point;

/* Angle-resolved solution over one revolution (paper §3.5: "every quantity
 * as a function of theta"). Arrays are [steps_rev] or [steps_rev][pistons]
 * (piston-major inner index: a[j * pistons + i]). */
typedef struct cb_point_angles {
    int steps, pistons;     /* steps over one revolution */
    double *theta;          /* rad */
    double *rho, *speed, *pressure_angle;         /* m, m/s, rad */
    double *p_head, *p_foot;                      /* chamber pressures, Pa:
                                                     port -/+ drops, with the
                                                     commutation ramp (the
                                                     force balance uses the
                                                     value without it) and
                                                     never below p_cav */
    double *v_head, *v_foot;                      /* chamber volumes, m3 */
    double *r_cam, *r_pbh, *r_pbf;                /* N */
    double *cof_rb, *cof_pb;                      /* friction coefficients */
    double *area_head, *area_foot;                /* valve areas, m2 */
    double *q_head, *q_foot;                      /* chamber inflows, m3/s */
    double *torque;                               /* N m per piston */
    int *port_head, *port_foot;                   /* 1, 2, 3 */
    double *q_port1, *q_port2, *q_port3;          /* [steps] port flows, m3/s,
                                                     as the user sees them */
    double *torque_total;                         /* [steps] N m */
} cb_point_angles;

/* Allocate a record for m: steps = cb_model_steps(m) x lobes, pistons = N_P,
 * every array zeroed. A record fits the models of the same steps and
 * pistons only (cb_point_solve checks). Free with cb_point_angles_free. */
cb_status cb_point_angles_create(const cb_model *m, cb_point_angles *a,
                                 cb_error *err);

/* Frees the arrays and zeroes the struct (NULL and a zeroed record are
 * harmless). */
void cb_point_angles_free(cb_point_angles *a);

/* Solve one operating point. Returns CB_OK whenever the point was
 * classified (including not_converged/inoperable, see p->status) and a
 * failure status only for invalid input: conditions that fail
 * cb_conditions_check, or an angle record that is not one of
 * cb_point_angles_create for a model of m's steps and pistons (or has no
 * arrays): CB_ERR_INPUT, nothing written. `angles` may be NULL; it is
 * filled when the point has a solution (ok, counterproductive,
 * cavitating), and its contents are unspecified otherwise. */
cb_status cb_point_solve(const cb_model *m, const cb_conditions *c,
                         cb_point *p, cb_point_angles *angles, cb_error *err);

/* ---- the angle-resolved record of a point (cb_point_angles) --------------- */

/* CSV, one row per angle step over one revolution: theta_deg, then per
 * piston i the columns `p{i}_rho_mm`, `p{i}_speed_m_s`, ..., `p{i}_torque_nm`,
 * then the machine's q1_lpm, q2_lpm, q3_lpm, torque_total_nm. */
cb_status cb_point_angles_write_csv(const cb_point_angles *a, FILE *f,
                                    cb_error *err);
/* The same into a file, atomically. */
cb_status cb_point_angles_save(const cb_point_angles *a, const char *path,
                               cb_error *err);

CB_END_DECLS

#endif
