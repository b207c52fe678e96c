/* camboost: the chamber-resolved time-domain model (docs/model.md §13).
 *
 * Where the quasi-static model (camboost/point.h) puts every chamber at its
 * port pressure minus the channel drops, this model integrates the pressure
 * of every chamber (head and foot of each piston), of the three port lines
 * and the speed of a free rotor through the valve-plate timing:
 *
 *   chamber   dp/dt = K(p)/V(theta) (sum Q_in - dV/dt)
 *             V = dead volume + A (rho - rho_base), dV/dt = A rho' omega;
 *             K(p) = K0 + m p, the tangent modulus of the design's oil
 *             (camboost/fluid.h), falling to zero below the cavitation
 *             pressure (the chamber then holds vapour/air instead of
 *             pulling the oil below it);
 *   valve     the valve-plate timing of the design (the [distributor] slot
 *             edge keys, lands, relief notch; the same geometry as the
 *             quasi-static port table): the port at each angle and its open
 *             area; no open area = a trapped chamber, precompressed or
 *             decompressed by its piston;
 *             flow through the valve and the block drilling in series by the
 *             orifice law with laminar-turbulent transition
 *             (cb_orifice_flow), from the channel pressure: the port
 *             pressure less the groove-network drop of the quasi-static
 *             model (evaluated at the kinematic flows);
 *   leakage   eq. 12 rings at the instantaneous chamber pressures: head ring
 *             head chamber -> case (P3), foot ring foot -> head chamber;
 *             valve-face lands between the port lines;
 *   rotor     J domega/dt = sum of the piston torques of the eq. 6 force
 *             balance with friction at the chamber pressures
 *             (camboost/forces.h) - SKF bearing moment at the instantaneous
 *             radial and axial loads;
 *   P1 line   a volume fed by the flow source Q1 (or held at p1);
 *   P2 line   a volume ending in a load orifice to tank (or held at p2);
 *   P3 line   a volume (with the case) fed from the pressure source p3
 *             through a linear supply resistance (or held at p3).
 *
 * The block angle is the independent variable (the machine's geometry is
 * periodic in it), integrated with SUNDIALS CVODES (BDF, dense Newton, the
 * energy and mean integrals as quadratures), restarted at every valve
 * switch. The periodic steady state is found by Newton shooting on the
 * one-lobe-period map of the line pressures and the speed (the chamber
 * pressures forget their start within a commutation), started from the
 * quasi-static point, with the load orifice area (or the held p2) as a
 * further unknown set by the mean condition of the form. One more lobe
 * period is then integrated and recorded; the periodic state repeats it
 * every lobe period (each piston meets the same cam, valve and groove drop
 * at the same lobe phase), so the recorded revolution is that period laid
 * N_L times. `settled` says whether the shooting converged and the recorded
 * period changed the state by less than the tolerance; the shooting
 * Jacobian also gives the stability of that periodic state.
 *
 * Assumptions and limits:
 *  - groove-network drops at the kinematic flows (the quasi-static model's
 *    table), averaged over the pistons at each lobe phase; valve interface
 *    and block drilling at the instantaneous chamber flow;
 *  - lines are capacitances (no inertance), rigid unless line_stiffness;
 *    P3 through a linear supply resistance (0.14 bar at 14 L/min);
 *  - isothermal; density and viscosity at p3, leakage (eq. 12) at that
 *    viscosity too, as in the quasi-static model; cavitation as a modulus that falls to
 *    zero within a few tenths of a bar below the cavitation pressure;
 *  - the block angle is the independent variable: a rotor that stops ends
 *    the run (CB_ERR_NOT_CONVERGED, "the rotor stalls"); the transients
 *    (below) integrate in time instead and start from rest.
 * Against the quasi-static point of the same conditions (bench form) the
 * cycle means differ by the commutations: a chamber reaches its new port's
 * pressure through the opening valve over a few degrees instead of at the
 * switch, which costs the motor part of its torque early in each stroke
 * (p1 +0.2 % at 20 L/min, +0.5 % at 60 L/min on the reference). The
 * periodic state need not attract: where the roller/bushing friction falls
 * with speed (Stribeck), the rotor hunts against the P1 line's compliance
 * (about 37 Hz on the reference); `floquet_multiplier` > 1 says so (about 2
 * per lobe period at 20 L/min and 550 bar; below 1 from 40 L/min); at
 * 5-10 L/min and high p2 the growth stalls the rotor within a shooting span.
 *
 * Gauge pressures and SI units throughout. */
#ifndef CAMBOOST_SIMULATE_H
#define CAMBOOST_SIMULATE_H

#include "camboost/export.h"

#include "camboost/output.h"
#include "camboost/point.h"
#include "camboost/status.h"

CB_BEGIN_DECLS

/* Which port quantities are given (booster direction). */
typedef enum cb_simulate_form {
    /* the test bench (paper fig. 18): a flow source Q1 feeds the P1 line;
     * the load is set so that the mean P2 line pressure is p2 */
    CB_SIMULATE_Q1_P2 = 0,
    /* P1 held at p1; the load is set so that the mean P1 flow is q1 */
    CB_SIMULATE_P1_Q1 = 1
} cb_simulate_form;

typedef enum cb_simulate_load {
    CB_SIMULATE_LOAD_ORIFICE = 0, /* P2 line -> load orifice -> tank (0 bar) */
    CB_SIMULATE_LOAD_PRESSURE = 1 /* P2 held stiff at the port */
} cb_simulate_load;

/* Default line volume, m3 (0.5 L), for each of the three lines. */
#define CB_SIMULATE_LINE_VOLUME_DEFAULT 0.5e-3

typedef struct cb_simulate_settings {
    cb_simulate_form form;
    double q1;   /* m3/s: Q1_P2 the source flow; P1_Q1 the mean P1 flow sought */
    double p1;   /* Pa gauge: P1 held (form P1_Q1) */
    double p2;   /* Pa gauge: the mean P2 line pressure sought (form Q1_P2) */
    double p3;   /* Pa gauge: the P3 source (and case) */
    double temp; /* K, oil temperature (isothermal model) */
    unsigned losses; /* CB_LOSS_* of camboost/point.h; without
                        CB_LOSS_THROTTLING each valve is a linear
                        conductance, scaled by its open area, that passes
                        the peak kinematic flow at 0.01 bar (a flow needs a
                        drop), and the groove drops are off */
    cb_simulate_load load;
    double line_volume[3];  /* m3, P1, P2, P3 lines (default 0.5 L each) */
    double line_stiffness;  /* K_eff/K_oil of the lines (wall compliance;
                               1 = rigid steel tube, hoses 0.2-0.5) */
    double load_cd;         /* discharge coefficient of the load orifice (0.7) */
    double p3_resistance;   /* Pa s/m3, P3 source to the P3 line (default
                               0.01 bar per L/min); 0 holds P3 stiff */
    double inertia;         /* kg m2, rotor; 0 = the estimate (see
                               cb_simulate_inertia_estimate) */
    double bulk_scale;      /* multiplier on the oil's bulk modulus (1;
                               checks of the stiff-oil limit) */
    int revolutions;        /* cap on the revolutions integrated (40) */
    int samples;            /* samples of the recorded revolution (3600) */
    double rtol;            /* CVODE relative tolerance (1e-7) */
    double atol;            /* CVODE absolute tolerance on pressures, Pa (300) */
    double settle_tol;      /* relative change of the line pressures and
                               the speed over the recorded revolution
                               below which it counts as settled (1e-3) */
} cb_simulate_settings;

/* Defaults: form Q1_P2, Q1 20 L/min (the paper's ripple point) and p2
 * 550 bar (p1 then about 232 bar on the reference design), p1 200 bar for
 * the other form, p3 20 bar, 50 degC, all losses, orifice load (Cd 0.7),
 * 0.5 L lines, P3 supply 0.01 bar/(L/min), the inertia estimate, 40
 * revolutions at most, 3600 samples, rtol 1e-7 with 300 Pa absolute,
 * settled below 1e-3. */
void cb_simulate_settings_default(cb_simulate_settings *s);

/* CB_ERR_RANGE with err->param naming the parameter ("simulate.q1_lpm",
 * "simulate.line_volume_p2_l", ..., or the design key a dynamic model
 * needs, "piston.foot_dead_volume_cc"), its value in that unit and its
 * bounds. */
cb_status cb_simulate_settings_check(const cb_model *m,
                                     const cb_simulate_settings *s,
                                     cb_error *err);

/* The rotor inertia estimate, kg m2: the block as a solid steel cylinder
 * (7850 kg/m3) of the head guides' radius and twice the head diameter long
 * (1/2 m R^2), plus every piston with its roller at its mean radius
 * (m rho^2: the force balance carries the pistons' angular momentum only
 * at constant speed). */
double cb_simulate_inertia_estimate(const cb_model *m);

/* Energy per revolution of the recorded cycle, J (each term from its own
 * instantaneous expression, integrated with the state). */
typedef struct cb_simulate_energy {
    double source_p1;   /* p1 Q1 delivered by the P1 source (in) */
    double source_p3;   /* p3 Q3 delivered by the P3 source (in; < 0 when
                           the machine returns oil to it) */
    double load;        /* p2 Q_load taken by the load (out) */
    double throttle[3]; /* P1, P2, P3: groove, valve and drilling drops times
                           the chamber flows */
    double supply_p3;   /* P3 supply resistance */
    double leakage;     /* rings and valve-face lands: dp Q */
    double friction_rb, friction_pb; /* roller/bushing, piston/bore */
    double bearing;     /* M omega */
    double compression_chambers; /* sum p V/K dp over the chambers: the
                           pressure work of compressing their oil (net over
                           a cycle: the elastic energy of the oil pumped
                           from p3 to p2, which a volume-flow model does not
                           carry downstream) */
    double compression_lines; /* the same over the line volumes (their
                           stored elastic energy's change) */
    double kinetic;     /* change of the rotor's and pistons' kinetic energy */
    double residual;    /* in - out - losses - stored */
} cb_simulate_energy;

typedef struct cb_simulate_result {
    int settled;          /* the recorded revolution changed the state by
                             less than settle_tol */
    double cycle_change;  /* that relative change */
    int stable;           /* the periodic state attracts: floquet < 1 */
    double floquet_multiplier; /* largest |eigenvalue| of the lobe-period map
                             of the line pressures and the speed (from the
                             shooting Jacobian; NaN if the budget left no
                             room to compute it). Above 1 the periodic
                             state is unstable: a disturbance grows by that
                             factor every lobe period (e.g. the rotor
                             hunting against the P1 line when the friction
                             falls with speed) */
    double revolutions;   /* revolutions integrated in all (shooting
                             included) */
    int newton_iterations;
    long steps, rhs_calls; /* CVODE steps and right-hand-side evaluations
                              (difference-quotient Jacobians included) */
    /* cycle averages over the recorded revolution (time means) */
    double p1, p2, p3;    /* Pa, line pressures at the ports */
    double q1;            /* m3/s into P1 (from its source) */
    double q2;            /* m3/s into the load (= out of the P2 port) */
    double q3;            /* m3/s out of the machine into the P3 line */
    double omega, speed_rpm;
    double efficiency;    /* eq. 14 from cycle powers: mean(p2 Q_load) /
                             mean(p1 Q1) */
    double q2_port_ripple_pct; /* flow leaving the P2 port, 100 (max - min)
                                  / (2 mean) */
    double q2_line_ripple_pct; /* flow into the load after the line */
    double p2_ripple;     /* Pa, peak-to-peak P2 line pressure */
    double speed_ripple_pct;
    double max_chamber_pressure, min_chamber_pressure; /* Pa */
    double energy_balance_error_pct; /* 100 residual / (energy in) */
    cb_simulate_energy energy;
    double load_area;     /* m2, the load orifice found (orifice load) */
    double p2_held;       /* Pa, the held P2 (pressure load) */
    double inertia;       /* kg m2, used */
    cb_point start;       /* the quasi-static point it started from */
    int start_dead_centre_timing; /* 1: the design's timing traps a chamber,
                             which locks the (incompressible) quasi-static
                             model; it started from the point of the design
                             with the ports switching at the dead centres
                             and the reference notch instead */
    /* time series over the recorded revolution, `samples` points from
     * angle 0 (included) to 2 pi (excluded); per piston arrays are
     * [sample * pistons + piston] */
    int samples, pistons;
    double *time;         /* s from the start of the revolution */
    double *angle;        /* rad, block angle */
    double *p_head, *p_foot;   /* chamber pressures, Pa */
    double *v_head, *v_foot;   /* chamber volumes, m3 */
    double *q_head, *q_foot;   /* valve flows into the chambers, m3/s */
    int *port_head, *port_foot;/* port connected (1..3), 0 trapped */
    double *p_line1, *p_line2, *p_line3; /* Pa */
    double *q_port1;      /* m3/s into the P1 port (machine inflow) */
    double *q_port2;      /* m3/s out of the P2 port (delivery) */
    double *q_port3;      /* m3/s out of the P3 port (with the case) */
    double *q_source1;    /* m3/s from the P1 source */
    double *q_load;       /* m3/s through the load */
    double *speed;        /* rad/s */
    double *torque;       /* N m, sum of the piston torques */
} cb_simulate_result;

/* Run to the periodic steady state. CB_ERR_RANGE for bad settings,
 * CB_ERR_NOT_CONVERGED when the quasi-static start has no solution or the
 * integration fails (message says where); on success the caller frees r
 * with cb_simulate_free. */
cb_status cb_simulate_run(const cb_model *m, const cb_simulate_settings *s,
                          cb_simulate_result *r, cb_error *err);

void cb_simulate_free(cb_simulate_result *r);

/* DIR/simulate.csv (field table "simulate_sample": time, angle, line
 * pressures, port, source and load flows, speed, torque over the recorded
 * revolution), DIR/chambers.csv ("simulate_chamber": one row per sample
 * and piston: chamber pressures, volumes, valve flows and open ports) and
 * DIR/spectrum.csv ("simulate_harmonic": amplitudes of p2, the P2 port flow
 * and the load flow at the orders of the rotation frequency, the series
 * resampled uniformly in time), atomically; DIR is created. With
 * o->plots (o NULL: the defaults) the gnuplot pictures chambers (chamber
 * pressures against angle, bars of the port each chamber is open to),
 * outlet (P2 port flow, load flow, line pressure), pv (piston 1's p-V
 * loops, paper fig. 11) and spectrum; without gnuplot rep->warning says
 * so. The summary is the field table "simulate" (camboost/fields.h). */
cb_status cb_simulate_write(const cb_simulate_result *r, const char *dir,
                            const cb_write_options *o, cb_write_report *rep,
                            cb_error *err);

/* ---- precompression study (docs/model.md §13.11) -------------------------
 * The same operating point run on a list of valve timings: each case a set
 * of design-key assignments on top of the design, "key=value" separated by
 * spaces ("notch_area_mm2=0 p2_foot_open_deg=4"; a key without a section
 * is a [distributor] key, else "section.key"). "" is the design as given.
 * For each: the P2 port-flow ripple, the line-pressure ripple, the
 * overshoot (max chamber pressure) and the lowest chamber pressure. */
#define CB_PRECOMPRESSION_MAX_CASES 32
#define CB_PRECOMPRESSION_CASE_MAX 200

typedef struct cb_precompression_settings {
    cb_simulate_settings sim; /* the operating point and model settings */
    double step;              /* rad, quasi-static tables (1 deg) */
    int ncases;
    char cases[CB_PRECOMPRESSION_MAX_CASES][CB_PRECOMPRESSION_CASE_MAX];
} cb_precompression_settings;

/* The simulate defaults (Q1 20 L/min, p2 550 bar) and the built-in cases
 * on the design's timing: the design; no constant notch; P2 opening 2, 4,
 * 6 deg after the outer dead centre (foot precompression); 4 deg with a
 * 4 deg V notch; the same with the P3 opening of the foot 4 deg after the
 * inner dead centre (decompression too); lands 2 deg wider. */
void cb_precompression_settings_default(cb_precompression_settings *s);

/* Replace the cases by one key swept over comma-separated values
 * ("p2_foot_open_deg", "0,2,4,6"), each on top of `base` (assignments as
 * in a case, may be NULL). CB_ERR_RANGE for more than
 * CB_PRECOMPRESSION_MAX_CASES values or a case longer than its room. */
cb_status cb_precompression_sweep(cb_precompression_settings *s, const char *key,
                                  const char *values, const char *base, cb_error *err);

typedef enum cb_precompression_status {
    CB_PRECOMPRESSION_OK = 0,
    CB_PRECOMPRESSION_FAILED = 1 /* the dynamic model did not run: reason */
} cb_precompression_status;

typedef struct cb_precompression_row {
    int index;            /* 1.. */
    char label[CB_PRECOMPRESSION_CASE_MAX]; /* the case ("design" for "") */
    int status;           /* cb_precompression_status */
    char reason[256];
    int settled, stable, start_dead_centre_timing;
    double p1, q2, speed_rpm, efficiency; /* Pa, m3/s, rpm, - */
    double q2_port_ripple_pct, q2_line_ripple_pct;
    double p2_ripple;     /* Pa peak to peak */
    double max_chamber_pressure, min_chamber_pressure; /* Pa */
    double floquet_multiplier;
} cb_precompression_row;

typedef struct cb_precompression_result {
    int n;
    cb_precompression_row *rows;
    cb_simulate_settings sim; /* the settings used */
} cb_precompression_result;

/* Run every case. A case naming an unknown key or a value out of range, or
 * giving an invalid design, fails the study before any run (the error
 * names the case); a case whose simulation fails is a FAILED row with its
 * reason. The caller frees r with cb_precompression_free. */
cb_status cb_precompression_run(const cb_design *d, const cb_precompression_settings *s,
                                cb_precompression_result *r, cb_error *err);
void cb_precompression_free(cb_precompression_result *r);

/* DIR/precompression.csv (field table "precompression_case"), atomically;
 * with o->plots the picture precompression (the four quantities against
 * the case). */
cb_status cb_precompression_write(const cb_precompression_result *r, const char *dir,
                                  const cb_write_options *o, cb_write_report *rep,
                                  cb_error *err);

/* ---- transients (docs/model.md §13.12) ------------------------------------
 * The same model integrated with TIME as the independent variable (the
 * block angle theta a state, dtheta/dt = omega, every node dp/dt = K/V
 * (sum Q_in - dV/dtheta omega) with no division by omega), so that a rotor
 * at rest is an ordinary state:
 *  - start-up: every chamber and line at p3 and the rotor at rest
 *    (start_speed 0; a positive start_speed is a flying start) when the Q1
 *    source is switched on at t = 0 (form Q1_P2, the load orifice of the
 *    periodic state of the settings' point): p1 rises until the torque
 *    breaks the rotor away, then the machine runs up;
 *  - load step: from the periodic state of the settings' point, the load
 *    orifice area multiplied by load_factor at t = 0.
 * The rotor at rest: J domega/dt = T - M with T the piston torques of the
 * force balance with the friction of a forward start (the Stribeck curves
 * at zero speed: the boundary coefficient, the contacts' breakaway) and M
 * the bearing's moment at zero speed (its sliding and seal parts, the
 * bearing's breakaway). While T - M <= 0 the rotor is held (omega = 0,
 * theta fixed); when T - M rises through 0 it breaks away; a rotor that
 * slows to omega = 0 with T - M <= 0 sticks again. omega is never
 * negative: a rotor held at rest whose torque with the friction reversed
 * would drive it backwards ends the run with CB_ERR_NOT_CONVERGED ("the
 * rotor would turn backwards": reverse running is not modelled). The
 * valve switches are functions of theta, found by CVODE's root finding
 * (the integration restarts at each). */
typedef enum cb_transient_kind {
    CB_TRANSIENT_STARTUP = 0,
    CB_TRANSIENT_LOAD_STEP = 1
} cb_transient_kind;

typedef struct cb_transient_settings {
    cb_simulate_settings sim; /* the point (form Q1_P2 for start-up) */
    int kind;                 /* cb_transient_kind */
    double duration;          /* s (1) */
    double load_factor;       /* load step: new / old load area (0.9) */
    double start_speed;       /* rad/s, start-up: 0 = from rest (default),
                                 > 0 a flying start at that speed */
    int samples;              /* samples over the duration (1000) */
} cb_transient_settings;

/* Defaults: the simulate defaults at a stable point, Q1 40 L/min and p2
 * 400 bar (at the simulate default 20 L/min / 550 bar the periodic state
 * is unstable, docs/model.md §13.6), start-up from rest, 1 s, 1000
 * samples, load factor 0.9. */
void cb_transient_settings_default(cb_transient_settings *s);

typedef struct cb_transient_result {
    int kind;
    int n;                    /* samples */
    double *time;             /* s from the step */
    double *speed;            /* rad/s */
    double *p1, *p2, *p3;     /* Pa, line pressures */
    double *q_load;           /* m3/s into the load */
    double *q_source1;        /* m3/s from the P1 source */
    double load_area0, load_area1; /* m2, before and after the step */
    double speed0, speed_end; /* rad/s at the start and the end (means of the
                                 last revolution for the end) */
    double speed_running;     /* rad/s, the periodic state's speed at the
                                 settings' point (after the step); NaN for a
                                 start-up at a point the feed cannot drive
                                 (the quasi-static point is inoperable:
                                 leakage takes the whole feed; the run then
                                 uses the load orifice of the ideal
                                 transformer, Q1/r at p2). A point whose
                                 periodic state stalls is refused as by
                                 cb_simulate_run */
    double p2_0, p2_end;      /* Pa, the same for p2 */
    double p2_time_constant;  /* s, time for p2 to cover 63.2 % of its
                                 change (NaN if it did not) */
    double p2_tau_linear;     /* s, the first-order estimate C / G of the P2
                                 node: C = (V2 + V1/r^2)/K (the P1 line seen
                                 through the ratio r, unless P1 is held), G
                                 for a load step the conductance of the load
                                 and of the machine's delivery together, from
                                 the step's static gain (1 - f) Q0 / dp2;
                                 for start-up the load's alone, Q2 / (2 p2) */
    double time_to_90pct_speed; /* s, start-up: first time the speed reaches
                                 90 % of speed_running (NaN if it did not) */
    double breakaway_time;    /* s, start-up from rest: when the rotor first
                                 moved (NaN if it never did, and for a load
                                 step; 0 for a flying start) */
    double breakaway_p1;      /* Pa, p1 at that instant */
    double p1_peak, p2_peak;  /* Pa, highest line pressures over the run
                                 (the samples and every valve switch) */
    double angle_end;         /* rad, block angle turned over the run */
    int stick_events;         /* times the rotor came to rest and stuck */
    /* volumes over the run, m3: from the P1 source, from the P3 source,
     * into the load, into the machine from the P1 line (valves and
     * valve-face lands) */
    double v_source1, v_source3, v_load, v_port1;
    cb_simulate_energy energy; /* J over the run (kinetic: the change of
                                 the rotor's and the pistons' energy) */
    double energy_balance_error_pct; /* 100 residual / energy in */
    char warning[256];        /* "" or why the run is outside the model's
                                 validity (the energy balance misses more
                                 than 1 %: pistons lifted off the cam or
                                 chambers cavitated, where the model lets a
                                 piston transmit nothing while its chambers
                                 follow the cam) */
} cb_transient_result;

/* Run the transient; the caller frees r with cb_transient_free. */
cb_status cb_transient_run(const cb_model *m, const cb_transient_settings *s,
                           cb_transient_result *r, cb_error *err);
void cb_transient_free(cb_transient_result *r);

/* DIR/transient.csv (field table "transient_sample": time, speed, line
 * pressures, load and source flows) and with o->plots the picture
 * transient (speed and p2 against time). The summary is the field table
 * "transient" (camboost/fields.h). */
cb_status cb_transient_write(const cb_transient_result *r, const char *dir,
                             const cb_write_options *o, cb_write_report *rep,
                             cb_error *err);

CB_END_DECLS

#endif
