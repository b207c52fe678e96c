/* camboost private: the operating-point solver's internals (paper §3.5,
 * fig. 12), shared by its four files:
 *
 *   src/point.c         cb_point_solve: set-up, the root search's bounds and
 *                       first guess, classification, the outputs; the
 *                       operating conditions (defaults, validation)
 *   src/point_eval.c    one pass over the lobe period at a trial state:
 *                       flows and speed, chamber drops, forces, friction,
 *                       torque, bearing, leakage, compression
 *   src/point_root.c    the search for the unknown pressure (safeguarded
 *                       secant on the net driving torque)
 *   src/point_record.c  the angle-resolved record (cb_point_angles) and the
 *                       per-step port flows behind the ripple
 *
 * Quasi-static model over one lobe period of block rotation (the machine's
 * state repeats every lobe: pistons, cam and valve ports are periodic in
 * 2 pi / N_L). At each angle and piston:
 *   chamber pressure = port pressure - drop(port inlet, groove, channel,
 *                      valve interface A(theta), block drilling)   eqs. 7-8
 *   force balance with Stribeck friction -> torque on the block     eq. 6, 9-11
 * Means over the period give the rotor torque (plus the SKF bearing moment)
 * and the port flows (kinematic + eq. 12 leakage + eq. 13 compressibility).
 * Unknowns: block speed and one port pressure; the known flow fixes the
 * speed for a trial pressure, and the zero-mean-torque condition is a 1-D
 * root in that pressure.
 *
 * Mass accounting: each flow is a volume at its port's conditions, and
 * every exchange conserves mass (kinematic flows, the commutations of
 * eq. 13 with the expansions into P3, the leaks), so rho1 Q1 + rho2 Q2 +
 * rho3 Q3 = 0 into the machine (volume is not conserved: the oil is
 * compressible).
 *
 * Energy accounting (exact in the model, checked by the tests): with the
 * mass flows into the machine m_k and the isothermal flow work
 * w_k = integral_p3^p_k dp / rho (cb_compress_flow_work),
 *   sum_k m_k w_k = throttling + friction + bearing + leakage + compression
 * because the mean piston work is sum_k (p_k - p3) K_k omega - throttling
 * (the case term cancels exactly), zero mean torque turns it into
 * friction + bearing, leakage is m w along each path, and a chamber's two
 * commutations throw away exactly the rest (cb_compress_switch_loss: the
 * work the ports do on the chamber's oil minus what it carries on). With
 * incompressible oil m_k w_k = p_k Q_k - p3 Q_k and the sum is the p Q
 * balance. */
#ifndef CAMBOOST_POINT_IMPL_H
#define CAMBOOST_POINT_IMPL_H

#include "camboost/forces.h"
#include "camboost/friction.h"
#include "camboost/point.h"
#include "model_impl.h"

/* ---- solver constants ---------------------------------------------------- */

/* A friction coefficient is a property of a loaded contact: as the load of
 * a contact vanishes, the Stribeck curve's viscous term k S = k mu V / p*
 * grows without bound while the friction force itself (cof x load) goes to
 * zero. Coefficients are capped at the boundary-lubrication ceiling of
 * steel/polymer contacts (0.5, above the 0.08-0.15 boundary friction of the
 * default curves) so that an almost unloaded piston (net load crossing zero
 * at some angle) stays what it is, unloaded, instead of "skidding". */
#define CB_COF_MAX 0.5

/* A piston the force balance reports locked while its net hydraulic load is
 * below this share of the load scale (the largest port-pressure difference
 * times the annulus area) is a piston at a load reversal, not a self-lock:
 * it transmits nothing at that angle, like a lifted-off roller. A real
 * self-lock (pressure angle plus friction angle too large) happens under
 * load: a working piston carries a port-pressure difference on an area
 * comparable to the annulus, tens of per cent of the scale or more, so 2 %
 * separates the two with a wide margin. A safeguard: with the coefficients
 * capped at CB_COF_MAX, no point of the reference maps (50..400 bar x
 * 2..80 L/min, and 20.5..400 bar x 2..150 L/min) reaches it (they are the
 * same with 0); curves of another design, or a lower cap, can. */
#define CB_UNLOADED_LOCK_SHARE 0.02

/* The net driving torque reported for a trial pressure at which the known
 * flow cannot turn the block (leakage takes it all), N m. Only its sign
 * matters to the bracket (the feed does not drive: the trial pressure is on
 * the non-driving side); it is 10 times the hydraulic torque scale of the
 * reference point (p1 D_M / 2 pi ~ 110 N m at 200 bar), so that a secant
 * or regula falsi step through such a point moves well towards the other
 * end of the bracket rather than stalling next to it. */
#define CB_STALL_TORQUE_NM (-1e3)

/* Stopping tolerance on the unknown pressure: CB_ROOT_RTOL x |p| +
 * CB_ROOT_ATOL_PA. 1e-7 of the pressure (0.05 mbar at 500 bar) plus 10 Pa
 * is two orders below the 0.01 bar resolution of the reported pressures and
 * of a bench gauge, so the reported results do not depend on it; the power
 * balance then closes to ~1e-7 of the input power. Tighter would cost a pass
 * over the lobe at most points (the secant gains several digits a pass from
 * its lossless-slope start) and buy nothing a user can see. */
#define CB_ROOT_RTOL 1e-7
#define CB_ROOT_ATOL_PA 10.0

/* Converged also when the correction the next secant step would make is
 * below this share of the tolerance: the pass it would cost cannot move the
 * result by more than a tenth of the tolerance. (Measured: 0.3 would save
 * 0.25 pass a point alone, 1.0 about 0.5, with the worst power-balance
 * residual over the reference maps at 3.9e-7 and 1.2e-6 of the input power
 * instead of 1.4e-7; kept at 0.1, because the time-domain model's lossless
 * checks (tests/test_simulate.c) depend on the last bits of the
 * quasi-static point they start from, see CB_GUESS_DELIVERED.) */
#define CB_ROOT_PREDICT_SHARE 0.1

/* Iteration cap of the root search (passes over the lobe, two of them
 * spent on the starting points). Bisection from the widest bracket
 * (x_max - p3 ~ 4e8 Pa) to the 10 Pa tolerance takes log2(4e7) ~ 26 steps;
 * 60 leaves room for the expanding steps of an unbracketed start and for
 * regula falsi steps that shrink the bracket by less than half. A typical
 * point takes 3-5. */
#define CB_ROOT_MAX_ITER 60

/* Without a bracket yet, each new trial moves at least this many times the
 * last step beyond the trials so far (the secant step is kept if it goes
 * further): a geometric search that reaches either bound from a ~1 bar
 * step in ~12 steps. */
#define CB_ROOT_EXPAND 2.0

/* The friction correction of the lossless slope for the second starting
 * point (src/point_root.c, friction_slope_factor): the share of the
 * friction and bearing torque of the first pass that grows with the
 * unknown pressure. Fitted over the reference maps (forward, inverse and
 * reverse forms: 0.45-0.6 for most points, 0.3-0.78 at the corners);
 * the factor it gives is held within [CB_ROOT_SLOPE_MIN, 1 /
 * CB_ROOT_SLOPE_MIN], a guard for designs far from the reference. Only the
 * number of passes depends on it (and the root within the tolerance). */
#define CB_ROOT_FRICTION_SLOPE 0.55
#define CB_ROOT_SLOPE_MIN 0.5

/* Second starting point when the Newton step from the first is degenerate
 * (not finite, or no move): x0 (1 + CB_ROOT_NUDGE_REL) + CB_ROOT_NUDGE_PA,
 * far above the residual's round-off, small against any working pressure. */
#define CB_ROOT_NUDGE_REL 1e-3
#define CB_ROOT_NUDGE_PA 1e3

/* First guess of the unknown pressure when the caller gives none, as a
 * share of the ideal pressure rise above p3: losses lower a delivered
 * pressure (the efficiency is 0.6-0.8 over the reference map, so 0.8 of the
 * ideal rise) and raise a needed feed pressure (1.25 = 1 / 0.8). (Measured:
 * 0.75 and 1 / 0.75 would save 0.2 pass a point solved alone, but any
 * change of the search's path moves a point in its last bits, and the
 * shooting of the time-domain model's lossless checks, nearly neutral
 * without damping, turns a 1e-16 change of its quasi-static start into a
 * different periodic state that fails them: kept.) */
#define CB_GUESS_DELIVERED 0.8
#define CB_GUESS_FEED 1.25

/* Floor on the ideal pressure rise used to scale the first guess and the
 * search range, Pa: 1 bar keeps them finite when the known pressure hardly
 * exceeds p3. */
#define CB_SPAN_MIN_PA 1e5

/* Upper bound of the search for the unknown pressure: p3 + CB_SEARCH_SPANS
 * ideal rises + CB_SEARCH_MARGIN_PA. Friction that grows with pressure can
 * make the needed feed pressure a few times the ideal one; 40 times it plus
 * 2000 bar is beyond any pressure the machine could hold, so a point without
 * a root below it has none. */
#define CB_SEARCH_SPANS 40.0
#define CB_SEARCH_MARGIN_PA 2000e5

/* ---- one evaluation at a trial state -------------------------------------- */

typedef struct point_friction {
    const cb_friction_family *family;
    /* what the last pass asked of the curves (src/point_warn.c): the
     * largest p*, and the largest S at a working load (p* >= p_work) */
    double p_work, p_max, s_max;
} point_friction;

/* One lobe phase of a pass (src/point_eval.c): what a piston there does. */
typedef enum point_step_state {
    POINT_STEP_LOADED,   /* the force balance holds */
    POINT_STEP_UNLOADED, /* lifted off, or locked with almost no load:
                            transmits nothing */
    POINT_STEP_LOCKED    /* self-locks under load: the pass fails */
} point_step_state;

typedef struct point_step {
    double q[2];      /* chamber inflow [head, foot], m3/s */
    double pch[2];    /* chamber pressures, Pa */
    double qh, qf;    /* ring leaks of the instantaneous record (eq. 12) */
    cb_piston_forces f;
    point_step_state state;
} point_step;

/* Everything one pass at a trial state needs and produces. Built by
 * point_eval_init; owns its per-phase scratch: do not copy. */
typedef struct point_eval {
    const cb_model *m;
    const cb_conditions *c;
    unsigned losses;
    int dir;             /* 0 forward, 1 reverse */
    double sign;         /* +1 forward, -1 reverse */
    double rho, nu, mu, nu_factor, beta[4], p_cav;
    double load_scale;   /* N: largest port pressure difference x A_annulus */
    cb_piston_geometry geom;
    point_friction frb, fpb;     /* what the solved pass asked of the curves */
    cb_piston_friction_prep fp;  /* the friction of the force balance */
    /* state */
    double p[4];         /* [1..3] */
    double omega;
    /* results */
    double rho_p[4];     /* kg/m3 at the port pressures [1..3] (all at
                            p3's when the compressibility is off) */
    double l1, l2, l3;   /* leak terms of the flow equations, volumes into
                            the machine at each port's conditions */
    double q13, q23, q21;
    double comp[4];      /* commutation coefficient c_k, m3/rad, per port:
                            into the machine at its conditions (P3's < 0:
                            the expansions) */
    double torque, throttle[4], fric_rb, fric_pb;
    double bearing_moment, fr_mean, fa;
    double min_fill, max_drop3;
    double min_fill_port[4]; /* [1..3] lowest filling-chamber pressure per port */
    int liftoff, locked, locked_step;
    char why[160];
    double *q_in[4];     /* optional per-step port flows (lobe period) */
    cb_point_angles *rec;
    int sweeps;
    point_step *step;    /* per lobe phase [m->steps], owned */
} point_eval;

/* Zero e and set it up for conditions c on model m (oil properties at p3
 * and the temperature, friction curves, loss mask, direction). CB_ERR_NOMEM
 * when its per-phase scratch cannot be had; free with point_eval_free. */
cb_status point_eval_init(point_eval *e, const cb_model *m, const cb_conditions *c);

/* Free what point_eval_init allocated (e may be zeroed or half-built). */
void point_eval_free(point_eval *e);

/* eq. 12, one ring or land of coefficient alpha across dp, at the oil's
 * viscosity at p3 (= cb_leak_ring(alpha, dp, nu, x)). */
double point_ring(const point_eval *e, double alpha, double dp);

/* Volume exchanged at a switch, into the machine from port `to`, at that
 * port's conditions: a compression takes V dp / beta from the high port;
 * an expansion gives P3 the volume the expanding oil no longer fits in,
 * V (rho_from / rho_3 - 1), so that mass (not volume) is conserved:
 * rho1 Q1 + rho2 Q2 + rho3 Q3 = 0 into the machine. */
double point_switch_volume(const point_eval *e, const cb_switch *w);

/* Flags of one evaluation. */
typedef struct point_residual_flags {
    int no_speed; /* the known flow cannot turn the block at this pressure */
    int locked;   /* a piston self-locks (e->why says where) */
} point_residual_flags;

/* Net driving torque, N m (positive drives the block in its direction),
 * at the trial unknown pressure x: fluid, leakage, compression, speed from
 * the known flow, one pass over the lobe. On a flag the value is 0 and
 * meaningless. The pass leaves its state in e (and in e->rec, e->q_in). */
double point_residual(point_eval *e, double x, point_residual_flags *o);

/* ---- warnings (src/point_warn.c) ------------------------------------------ */

/* The load above which a contact counts as working for the S range: the
 * family's lowest load node, or CB_WARN_P_WORK_PA for a one-curve family. */
double point_friction_work_load(const cb_friction_family *f);

/* Reset the pass's record of what it asked of the curves. */
void point_friction_track_reset(point_friction *f);

/* What the last pass of e asked of the friction curves (e->frb, e->fpb),
 * from its per-phase forces: once, for the solved state's warnings, not in
 * every pass of the search. */
void point_friction_track_pass(point_eval *e);

/* Record one coefficient asked of f at p* `load` and Sommerfeld number s. */
static inline void point_friction_track(point_friction *f, double s, double load)
{
    if (load > f->p_max)
        f->p_max = load;
    if (load >= f->p_work && s > f->s_max)
        f->s_max = s;
}

/* Fill p->warnings, warning_count, warning_names and warning_text from the
 * solved state e (the accepted iterate) and p's outputs; `extra` adds bits
 * found by the caller (CB_WARN_MULTIPLE_SOLUTIONS) with their clause. */
void point_warnings(const point_eval *e, cb_point *p, unsigned extra, const char *extra_text);

/* ---- the root search -------------------------------------------------------- */

typedef enum point_root_result {
    POINT_ROOT_OK,            /* e holds the state of the accepted iterate */
    POINT_ROOT_BELOW_BOUND,   /* the root lies below x_min (no pressure rise) */
    POINT_ROOT_NO_BRACKET,    /* no sign change up to x_max */
    POINT_ROOT_LOCKED,        /* a piston self-locked at a trial (e->why) */
    POINT_ROOT_NO_CONVERGENCE /* CB_ROOT_MAX_ITER passes without converging */
} point_root_result;

/* g(x): the net driving torque, signed so that it increases with x (the
 * unknown pressure): driving torque falls as the delivered pressure rises
 * and grows with the feed pressure. */
typedef struct point_root {
    point_eval *e;
    double orient; /* +1 unknown feed pressure, -1 unknown delivered */
    point_residual_flags out;
    int failed;    /* a piston locked: stop */
    int any_speed; /* some trial pressure let the feed turn the block */
    int any_stall; /* some trial pressure did not (leakage took the feed) */
} point_root;

/* Solve g(x) = 0 for x in [x_min, x_max] from the first guess x0, with the
 * lossless slope dg/dx for the second point. */
point_root_result point_find_root(point_root *r, double x_min, double x_max,
                                  double x0, double slope);

/* Scan g (orient as in point_root) over [x_min, x_max] for roots other than
 * `root` (the one the search returned): grid steps scaled by `span` (the
 * ideal rise), each sign change refined. Returns how many were found and
 * puts up to max_others of them, rising, in others. Overwrites e's state:
 * give it an eval of its own (point_eval_init, no arrays). */
int point_root_scan(point_eval *e, double orient, double x_min, double x_max, double span,
                    double root, double *others, int max_others);

/* ---- the angle-resolved record -------------------------------------------- */

/* Complete the per-step port flows the last pass recorded (kinematic and
 * ring leakage) with the steady land leakage and the commutation flows. */
void point_port_flows(point_eval *e, double *q[4]);

/* Fill the angle record from the last pass (which wrote the per-piston
 * pressures, forces and torques) and the per-step port flows q. */
void point_record_angles(point_eval *e, cb_point_angles *a, double *q[4]);

/* CB_OK if a was made by cb_point_angles_create for a model of m's steps
 * and pistons (and still holds its arrays), else CB_ERR_INPUT. */
cb_status point_angles_check(const cb_model *m, const cb_point_angles *a,
                             cb_error *err);

#endif
