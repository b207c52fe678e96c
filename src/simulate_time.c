/* camboost: the transients of the chamber-resolved model (camboost/simulate.h,
 * docs/model.md §13.12), integrated with time as the independent variable.
 *
 * The state is the model's (chamber and line pressures, speed) and the block
 * angle theta, dtheta/dt = omega; the right-hand side is sim_rhs_core at
 * scale 1 (time derivatives: nothing divides by omega), so the rotor can
 * stand still. Two modes:
 *  - sliding: domega/dt = (T - M)/J; CVODE's root finding stops at the next
 *    valve switch angle (theta - theta_next crossing 0: the integration
 *    restarts there, as the periodic-state driver restarts at the same
 *    angles) and where omega falls to 0;
 *  - stuck (at rest): omega = 0 and theta held; the root is the net
 *    breakaway torque T - M at rest (T from the force balance with the
 *    friction of a forward start, sim_model.w_rest) rising through 0.
 * Energies and volumes are CVODE quadratures in time (J and m3). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cvodes/cvodes.h>
#include <nvector/nvector_serial.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include "camboost/units.h"
#include "simulate_impl.h"

void cb_transient_settings_default(cb_transient_settings *s)
{
    memset(s, 0, sizeof *s);
    cb_simulate_settings_default(&s->sim);
    s->sim.q1 = 40.0 * CB_LPM;
    s->sim.p2 = 400.0 * CB_BAR;
    s->kind = CB_TRANSIENT_STARTUP;
    s->duration = 1.0;
    s->load_factor = 0.9;
    s->start_speed = 0.0;
    s->samples = 1000;
}

void cb_transient_free(cb_transient_result *r)
{
    if (!r)
        return;
    free(r->time);
    free(r->speed);
    free(r->p1);
    free(r->p2);
    free(r->p3);
    free(r->q_load);
    free(r->q_source1);
    memset(r, 0, sizeof *r);
}

static cb_status transient_check(const cb_model *m, const cb_transient_settings *s, cb_error *err)
{
    cb_status st = cb_simulate_settings_check(m, &s->sim, err);
    if (st != CB_OK)
        return st;
    if (s->kind != CB_TRANSIENT_STARTUP && s->kind != CB_TRANSIENT_LOAD_STEP)
        return cb_error_set_param(err, CB_ERR_INPUT, "transient.kind", "transient: unknown kind %d", s->kind);
    if (!(isfinite(s->duration) && s->duration >= 1e-3 && s->duration <= 60.0))
        return cb_error_set_range(err, CB_ERR_RANGE, "transient.duration_s", s->duration, 1e-3, 60.0,
                                  "transient.duration_s %g s is out of range [0.001, 60]", s->duration);
    if (!(isfinite(s->load_factor) && s->load_factor >= 0.2 && s->load_factor <= 5.0))
        return cb_error_set_range(err, CB_ERR_RANGE, "transient.load_factor", s->load_factor, 0.2, 5.0,
                                  "transient.load_factor %g is out of range [0.2, 5]", s->load_factor);
    if (s->samples < 10 || s->samples > 1000000)
        return cb_error_set_range(err, CB_ERR_RANGE, "transient.samples", s->samples, 10, 1000000,
                                  "transient.samples %d is out of range [10, 1000000]", s->samples);
    if (!(isfinite(s->start_speed) && s->start_speed >= 0.0 && s->start_speed <= 1e5 * CB_RPM))
        return cb_error_set_range(err, CB_ERR_RANGE, "transient.start_speed_rpm", s->start_speed / CB_RPM, 0.0,
                                  1e5, "transient.start_speed_rpm %g is out of range [0, 1e+05] rpm "
                                  "(0: from rest)", s->start_speed / CB_RPM);
    if (s->sim.load != CB_SIMULATE_LOAD_ORIFICE)
        return cb_error_set_param(err, CB_ERR_INPUT, "simulate.load",
                                  "transient: the load must be the orifice (a held p2 has no transient)");
    if (s->kind == CB_TRANSIENT_STARTUP && s->sim.form != CB_SIMULATE_Q1_P2)
        return cb_error_set_param(err, CB_ERR_INPUT, "simulate.form",
                                  "transient start-up: give the bench form (--q1 --p2): a Q1 step");
    return CB_OK;
}

/* ---------------------------------------------------------------------- */
/* Integration in time                                                     */

/* quadratures beyond the model's accumulators (m3) */
enum { TQ_SOURCE3 = SIM_ACC_COUNT, TQ_PORT1, TQ_COUNT };

/* a rotor at rest meets its friction as at this speed (rad/s): forward,
 * at the Stribeck curves' zero-speed (boundary) coefficient */
#define TR_W_REST 1e-9
/* hysteresis of the stick/slip switches, far below anything physical and
 * far above round-off: the rotor breaks away when its net torque at rest
 * exceeds TR_BREAK_NM, and sticks when its speed falls below -TR_STOP_W
 * (a breakaway at a torque of exactly zero would otherwise chatter
 * between the two modes at the round-off of the speed) */
#define TR_BREAK_NM 1e-6
#define TR_STOP_W 1e-6

typedef struct tr_run {
    sim_model *sm;
    SUNContext ctx;
    void *cv;
    N_Vector y, yq, atol;
    SUNMatrix a;
    SUNLinearSolver ls;
    int n, ith;              /* states: the model's and theta */
    int stuck;               /* 1: the rotor is held at rest */
    double theta_next;       /* sliding: the next switch angle */
    double brk[4 * SIM_VALVE_EDGES * SIM_MAX_PISTONS];
    int nbrk;
    double *scratch, *yw;    /* n each */
} tr_run;

static int tr_eval(const tr_run *r, const double *y, double *dy, double *acc, sim_out *out)
{
    const sim_model *sm = r->sm;
    const int rc = sim_rhs_core(sm, y[r->ith], y, 1.0, 1, dy, acc, out);
    if (rc != 0)
        return rc;
    if (r->stuck) {
        dy[sm->iw] = 0.0;
        dy[r->ith] = 0.0;
    } else {
        dy[r->ith] = y[sm->iw];
    }
    return 0;
}

static int tr_rhs(sunrealtype t, N_Vector y, N_Vector dy, void *ud)
{
    (void)t;
    return tr_eval(ud, N_VGetArrayPointer(y), N_VGetArrayPointer(dy), NULL, NULL);
}

static int tr_quad(sunrealtype t, N_Vector y, N_Vector dq, void *ud)
{
    (void)t;
    tr_run *r = ud;
    double *q = N_VGetArrayPointer(dq);
    sim_out o;
    const int rc = tr_eval(r, N_VGetArrayPointer(y), r->scratch, q, &o);
    if (rc != 0)
        return rc;
    q[TQ_SOURCE3] = o.q_src3;
    q[TQ_PORT1] = o.q_port[1];
    return 0;
}

/* net torque on a rotor at rest, N m: the piston torques with the friction
 * of a start in the direction of dir (+1 forward, -1 backward) less the
 * bearing's moment at zero speed in that direction (dir (T - M dir)
 * > 0: it breaks away that way) */
static int tr_rest_torque(tr_run *r, const double *y, int dir, double *net)
{
    const sim_model *sm = r->sm;
    memcpy(r->yw, y, (size_t)r->n * sizeof *y);
    r->yw[sm->iw] = dir > 0 ? 0.0 : -TR_W_REST;
    sim_out o;
    const int rc = sim_rhs_core(sm, y[r->ith], r->yw, 1.0, 1, r->scratch, NULL, &o);
    *net = o.torque - dir * o.bearing_moment;
    return rc;
}

static int tr_root(sunrealtype t, N_Vector y, sunrealtype *g, void *ud)
{
    (void)t;
    tr_run *r = ud;
    const double *yd = N_VGetArrayPointer(y);
    if (r->stuck) {
        double net;
        if (tr_rest_torque(r, yd, 1, &net) != 0)
            return 1;
        g[0] = net - TR_BREAK_NM;
        g[1] = 1.0;
    } else {
        g[0] = yd[r->ith] - r->theta_next;
        g[1] = yd[r->sm->iw] + TR_STOP_W;
    }
    return 0;
}

/* Dense difference-quotient Jacobian (steps scaled to pressures, the speed
 * and the angle). */
static int tr_jac(sunrealtype t, N_Vector y, N_Vector fy, SUNMatrix jac, void *ud, N_Vector t1,
                  N_Vector t2, N_Vector t3)
{
    (void)t, (void)t3;
    tr_run *r = ud;
    const sim_model *sm = r->sm;
    const int n = r->n;
    const double *yd = N_VGetArrayPointer(y), *fd = N_VGetArrayPointer(fy);
    double *yp = N_VGetArrayPointer(t1), *fp = N_VGetArrayPointer(t2);
    memcpy(yp, yd, (size_t)n * sizeof *yp);
    for (int j = 0; j < n; j++) {
        double *col = SUNDenseMatrix_Column(jac, j);
        const double typ = j == sm->iw || j == r->ith ? 1.0 : 1e5;
        const double h = 1e-7 * fmax(fabs(yd[j]), typ);
        yp[j] = yd[j] + h;
        const int rc = tr_eval(r, yp, fp, NULL, NULL);
        yp[j] = yd[j];
        if (rc != 0)
            return 1;
        for (int i = 0; i < n; i++)
            col[i] = (fp[i] - fd[i]) / h;
    }
    return 0;
}

static void tr_silent(int code, const char *module, const char *function, char *msg, void *ud)
{
    (void)code, (void)module, (void)function, (void)msg, (void)ud;
}

/* the first switch angle above theta */
static double next_switch(const tr_run *r, double theta)
{
    const double P = r->sm->period;
    const double k = floor(theta / P);
    for (int pass = 0; pass < 2; pass++)
        for (int i = 0; i < r->nbrk; i++) {
            const double th = (k + pass) * P + r->brk[i];
            if (th > theta + 1e-10)
                return th;
        }
    return (k + 2) * P + r->brk[0];
}

static void tr_free(tr_run *r)
{
    if (r->cv)
        CVodeFree(&r->cv);
    if (r->ls)
        SUNLinSolFree(r->ls);
    if (r->a)
        SUNMatDestroy(r->a);
    if (r->y)
        N_VDestroy(r->y);
    if (r->yq)
        N_VDestroy(r->yq);
    if (r->atol)
        N_VDestroy(r->atol);
    free(r->scratch);
    free(r->yw);
    if (r->ctx)
        SUNContext_Free(&r->ctx);
}

static cb_status tr_create(tr_run *r, sim_model *sm, const double *y0, double w_ref, cb_error *err)
{
    memset(r, 0, sizeof *r);
    r->sm = sm;
    r->n = sm->nphys + 1;
    r->ith = sm->nphys;
    const int n = r->n;
    const cb_simulate_settings *s = &sm->s;
    int ok = SUNContext_Create(NULL, &r->ctx) == 0 && (r->scratch = calloc((size_t)n, sizeof *r->scratch)) &&
             (r->yw = calloc((size_t)n, sizeof *r->yw));
    if (ok)
        ok = (r->y = N_VNew_Serial(n, r->ctx)) != NULL && (r->atol = N_VNew_Serial(n, r->ctx)) != NULL &&
             (r->yq = N_VNew_Serial(TQ_COUNT, r->ctx)) != NULL;
    if (ok) {
        memcpy(N_VGetArrayPointer(r->y), y0, (size_t)n * sizeof *y0);
        N_VConst(0.0, r->yq);
        double *at = N_VGetArrayPointer(r->atol);
        for (int i = 0; i < n; i++)
            at[i] = s->atol;
        at[sm->iw] = 1e-7 * fmax(w_ref, 1.0);
        at[r->ith] = 1e-7;
        ok = (r->cv = CVodeCreate(CV_BDF, r->ctx)) != NULL;
    }
    int dir[2] = {+1, -1}; /* torque / angle rising; speed falling */
    if (ok)
        ok = CVodeInit(r->cv, tr_rhs, 0.0, r->y) == CV_SUCCESS &&
             CVodeSVtolerances(r->cv, s->rtol, r->atol) == CV_SUCCESS &&
             CVodeSetUserData(r->cv, r) == CV_SUCCESS &&
             CVodeSetErrHandlerFn(r->cv, tr_silent, NULL) == CV_SUCCESS &&
             CVodeSetMaxNumSteps(r->cv, 500000) == CV_SUCCESS &&
             CVodeRootInit(r->cv, 2, tr_root) == CV_SUCCESS &&
             CVodeSetRootDirection(r->cv, dir) == CV_SUCCESS &&
             CVodeSetNoInactiveRootWarn(r->cv) == CV_SUCCESS &&
             CVodeQuadInit(r->cv, tr_quad, r->yq) == CV_SUCCESS &&
             CVodeSetQuadErrCon(r->cv, SUNFALSE) == CV_SUCCESS;
    if (ok)
        ok = (r->a = SUNDenseMatrix(n, n, r->ctx)) != NULL &&
             (r->ls = SUNLinSol_Dense(r->y, r->a, r->ctx)) != NULL &&
             CVodeSetLinearSolver(r->cv, r->ls, r->a) == CV_SUCCESS &&
             CVodeSetJacFn(r->cv, tr_jac) == CV_SUCCESS;
    if (!ok) {
        tr_free(r);
        return cb_error_set(err, CB_ERR_NOMEM, "transient: CVODE set-up failed");
    }
    r->nbrk = sim_switch_angles(sm, r->brk);
    return CB_OK;
}

/* Restart at t from y (and the quadratures q): the step is capped at a
 * degree of rotation at the current speed (a port opening resolved), at
 * least at 5 % of the running speed. At rest the pressure tolerance is
 * TR_ATOL_REST of the settings' one: each open chamber then sits within a
 * few pascals of its line, and its valve flow (the line's mass balance)
 * is that small difference times the open valve's conductance. */
#define TR_ATOL_REST 1e-3

static cb_status tr_restart(tr_run *r, double t, const double *y, const double *q, double w_ref,
                            cb_error *err)
{
    const sim_model *sm = r->sm;
    memcpy(N_VGetArrayPointer(r->y), y, (size_t)r->n * sizeof *y);
    memcpy(N_VGetArrayPointer(r->yq), q, TQ_COUNT * sizeof *q);
    double *at = N_VGetArrayPointer(r->atol);
    for (int i = 0; i < sm->nphys; i++)
        if (i != sm->iw)
            at[i] = sm->s.atol * (r->stuck ? TR_ATOL_REST : 1.0);
    const double w = fmax(fabs(y[sm->iw]), 0.05 * w_ref);
    if (CVodeReInit(r->cv, t, r->y) != CV_SUCCESS || CVodeQuadReInit(r->cv, r->yq) != CV_SUCCESS ||
        CVodeSVtolerances(r->cv, sm->s.rtol, r->atol) != CV_SUCCESS ||
        CVodeSetMaxStep(r->cv, 1.0 * CB_DEG / w) != CV_SUCCESS)
        return cb_error_set(err, CB_ERR_NUMERIC, "transient: CVODE restart failed");
    return CB_OK;
}

static void transient_record(tr_run *tr, cb_transient_result *r, double t, const double *y)
{
    const sim_model *sm = tr->sm;
    sim_out o;
    memset(&o, 0, sizeof o);
    const int k = r->n++;
    r->time[k] = t;
    r->speed[k] = y[sm->iw];
    r->p1[k] = y[sm->ip1];
    r->p2[k] = y[sm->ip2];
    r->p3[k] = y[sm->ip3];
    if (tr_eval(tr, y, tr->scratch, NULL, &o) == 0) {
        r->q_load[k] = o.q_load;
        r->q_source1[k] = o.q_src1;
    } else {
        r->q_load[k] = k ? r->q_load[k - 1] : 0.0;
        r->q_source1[k] = k ? r->q_source1[k - 1] : 0.0;
    }
}

static void transient_energy(const sim_model *sm, cb_transient_result *r, const double *q, double w0,
                             double w1)
{
    cb_simulate_energy *e = &r->energy;
    e->source_p1 = q[SIM_ACC_SRC1];
    e->source_p3 = q[SIM_ACC_SRC3];
    e->load = q[SIM_ACC_LOAD];
    e->throttle[0] = q[SIM_ACC_THR1];
    e->throttle[1] = q[SIM_ACC_THR2];
    e->throttle[2] = q[SIM_ACC_THR3];
    e->supply_p3 = q[SIM_ACC_SUPPLY3];
    e->leakage = q[SIM_ACC_LEAK];
    e->friction_rb = q[SIM_ACC_RB];
    e->friction_pb = q[SIM_ACC_PB];
    e->bearing = q[SIM_ACC_BEARING];
    e->compression_chambers = q[SIM_ACC_COMP_CH];
    e->compression_lines = q[SIM_ACC_COMP_LINE];
    e->kinetic = 0.5 * sm->inertia * (w1 * w1 - w0 * w0) + q[SIM_ACC_KIN_PISTON];
    const double losses = e->throttle[0] + e->throttle[1] + e->throttle[2] + e->supply_p3 + e->leakage +
                          e->friction_rb + e->friction_pb + e->bearing;
    e->residual = e->source_p1 + e->source_p3 - e->load - losses -
                  (e->compression_chambers + e->compression_lines + e->kinetic);
    const double in = e->source_p1 + fmax(e->source_p3, 0.0);
    r->energy_balance_error_pct = in > 0.0 ? 100.0 * e->residual / in : 0.0;
    if (fabs(r->energy_balance_error_pct) > 1.0)
        snprintf(r->warning, sizeof r->warning,
                 "the energy balance misses %.1f %% of the input: pistons lifted off the cam or chambers "
                 "cavitated (a piston then transmits nothing while its chambers follow the cam): the run is "
                 "outside the model's validity",
                 fabs(r->energy_balance_error_pct));
    r->v_source1 = q[SIM_ACC_Q1];
    r->v_source3 = q[TQ_SOURCE3];
    r->v_load = q[SIM_ACC_QLOAD];
    r->v_port1 = q[TQ_PORT1];
}

/* the last revolution's means, the 63 % time of p2, the first-order
 * estimate and the time to 90 % of the running speed */
static void transient_summary(const sim_model *sm, const cb_transient_settings *s,
                              const cb_simulate_result *pr, cb_transient_result *r)
{
    r->speed0 = r->speed[0];
    r->p2_0 = r->p2[0];
    const double t_end = r->time[r->n - 1];
    const double t_rev = 2.0 * M_PI / fmax(r->speed[r->n - 1], 1e-9);
    double sw = 0.0, sp = 0.0;
    int cnt = 0;
    for (int k = 0; k < r->n; k++)
        if (r->time[k] >= t_end - t_rev) {
            sw += r->speed[k];
            sp += r->p2[k];
            cnt++;
        }
    r->speed_end = sw / cnt;
    r->p2_end = sp / cnt;
    r->p2_time_constant = NAN;
    const double target = r->p2_0 + (1.0 - exp(-1.0)) * (r->p2_end - r->p2_0);
    for (int k = 1; k < r->n; k++) {
        const double a = r->p2[k - 1] - target, b = r->p2[k] - target;
        if ((a < 0.0) != (b < 0.0) || b == 0.0) {
            const double f = a == b ? 0.0 : a / (a - b);
            r->p2_time_constant = r->time[k - 1] + f * (r->time[k] - r->time[k - 1]);
            break;
        }
    }
    r->time_to_90pct_speed = NAN;
    if (s->kind == CB_TRANSIENT_STARTUP) {
        const double w90 = 0.9 * r->speed_running;
        for (int k = 1; k < r->n; k++)
            if (r->speed[k - 1] < w90 && r->speed[k] >= w90) {
                const double f = (w90 - r->speed[k - 1]) / (r->speed[k] - r->speed[k - 1]);
                r->time_to_90pct_speed = r->time[k - 1] + f * (r->time[k] - r->time[k - 1]);
                break;
            }
    }
    /* a flow source Q2 into the P2 line (and the P1 line seen through the
     * ratio, unless P1 is held) draining through the load orifice,
     * linearised at the end state: tau = C 2 p2 / Q2 */
    const double ratio = sm->area[CB_HEAD] / sm->area[CB_FOOT];
    const double k2 = sm->line_k * (sm->k0 + sm->kslope * r->p2_end);
    double c = s->sim.line_volume[1] / k2;
    if (!sm->held[1])
        c += s->sim.line_volume[0] / (sm->line_k * (sm->k0 + sm->kslope * r->p1[r->n - 1])) / (ratio * ratio);
    if (s->kind == CB_TRANSIENT_LOAD_STEP && fabs(1.0 - s->load_factor) > 1e-9 && fabs(r->p2_end - r->p2_0) > 0.0) {
        /* the conductance that holds the new p2: the load's and the
         * machine's own delivery slope (eq. 13: Q2 falls as p2 rises), from
         * the step's static gain: at t = 0+ the load passes f Q0, the
         * imbalance (1 - f) Q0 is taken up by dp2 */
        r->p2_tau_linear = c * (r->p2_end - r->p2_0) / ((1.0 - s->load_factor) * pr->q2);
    } else {
        r->p2_tau_linear = c * 2.0 * r->p2_end / pr->q2;
    }
}

static void track_peaks(const sim_model *sm, cb_transient_result *r, const double *y)
{
    r->p1_peak = fmax(r->p1_peak, y[sm->ip1]);
    r->p2_peak = fmax(r->p2_peak, y[sm->ip2]);
}

cb_status cb_transient_run(const cb_model *m, const cb_transient_settings *s, cb_transient_result *r,
                           cb_error *err)
{
    memset(r, 0, sizeof *r);
    cb_status st = transient_check(m, s, err);
    if (st != CB_OK)
        return st;
    /* the periodic state of the point (after the step, for a load step
     * the start): the load orifice, the running speed. A start-up at a
     * point the feed cannot drive (the quasi-static point is inoperable:
     * leakage takes the whole feed) still runs, with the load orifice of
     * the ideal transformer (Q1/r at p2) and no running speed: the rotor
     * is held or creeps. A point whose periodic state stalls is refused */
    cb_simulate_result pr;
    st = cb_simulate_run(m, &s->sim, &pr, err);
    const int periodic = st == CB_OK;
    if (st != CB_OK && !(s->kind == CB_TRANSIENT_STARTUP && st == CB_ERR_NOT_CONVERGED &&
                         pr.start.status == CB_POINT_INOPERABLE))
        return st;
    st = CB_OK;
    sim_model *sm = calloc(1, sizeof *sm);
    const size_t cap = (size_t)s->samples + 2;
    r->time = calloc(cap, sizeof *r->time);
    r->speed = calloc(cap, sizeof *r->speed);
    r->p1 = calloc(cap, sizeof *r->p1);
    r->p2 = calloc(cap, sizeof *r->p2);
    r->p3 = calloc(cap, sizeof *r->p3);
    r->q_load = calloc(cap, sizeof *r->q_load);
    r->q_source1 = calloc(cap, sizeof *r->q_source1);
    double *y = NULL, q[TQ_COUNT] = {0};
    tr_run run;
    memset(&run, 0, sizeof run);
    int have_sm = 0;
    if (!sm || !r->time || !r->speed || !r->p1 || !r->p2 || !r->p3 || !r->q_load || !r->q_source1) {
        st = cb_error_set(err, CB_ERR_NOMEM, "out of memory");
        goto done;
    }
    st = sim_setup(sm, m, &s->sim, err);
    if (st != CB_OK)
        goto done;
    have_sm = 1;
    y = calloc((size_t)sm->nphys + 1, sizeof *y);
    if (!y) {
        st = cb_error_set(err, CB_ERR_NOMEM, "out of memory");
        goto done;
    }
    if (!periodic) {
        const cb_design *d = cb_model_design(m);
        const double ratio = sm->area[CB_HEAD] / sm->area[CB_FOOT];
        pr.q2 = s->sim.q1 / ratio;
        pr.load_area = pr.q2 / (s->sim.load_cd * sqrt(2.0 * s->sim.p2 / sm->rho));
        pr.omega = 2.0 * M_PI * s->sim.q1 / (sm->np * sm->nl * sm->area[CB_HEAD] * d->stroke);
    }
    const double w_ref = pr.omega;
    r->kind = s->kind;
    r->speed_running = periodic ? w_ref : NAN;
    r->load_area0 = pr.load_area;
    r->load_area1 = s->kind == CB_TRANSIENT_LOAD_STEP ? pr.load_area * s->load_factor : pr.load_area;
    sm->load_area = r->load_area1;
    sm->w_floor = 0.0;
    sm->w_rest = TR_W_REST;
    for (int ch = 0; ch < 2; ch++)
        sm->g_lossless[ch] = sm->area[ch] * sm->drho_max * w_ref / (0.01 * CB_BAR);
    const int ith = sm->nphys;
    if (s->kind == CB_TRANSIENT_STARTUP) {
        for (int i = 0; i < sm->np; i++)
            y[sm->ih + i] = y[sm->ifo + i] = s->sim.p3;
        y[sm->ip1] = y[sm->ip2] = y[sm->ip3] = s->sim.p3;
        y[sm->iw] = s->start_speed;
    } else {
        /* the periodic state at block angle 0 (the record's first sample) */
        for (int i = 0; i < sm->np; i++) {
            y[sm->ih + i] = pr.p_head[i];
            y[sm->ifo + i] = pr.p_foot[i];
        }
        y[sm->ip1] = pr.p_line1[0];
        y[sm->ip2] = pr.p_line2[0];
        y[sm->ip3] = pr.p_line3[0];
        y[sm->iw] = pr.speed[0];
    }
    y[ith] = 0.0;
    st = tr_create(&run, sm, y, w_ref, err);
    if (st != CB_OK)
        goto done;
    r->breakaway_time = NAN;
    r->breakaway_p1 = NAN;
    if (y[sm->iw] > 0.0) {
        if (s->kind == CB_TRANSIENT_STARTUP) { /* a flying start */
            r->breakaway_time = 0.0;
            r->breakaway_p1 = y[sm->ip1];
        }
        run.theta_next = next_switch(&run, 0.0);
    } else {
        double net;
        if (tr_rest_torque(&run, y, 1, &net) != 0) {
            st = cb_error_set(err, CB_ERR_NOT_CONVERGED, "transient: a piston locks at rest");
            goto done;
        }
        run.stuck = net <= TR_BREAK_NM;
        if (!run.stuck) {
            r->breakaway_time = 0.0;
            r->breakaway_p1 = y[sm->ip1];
            run.theta_next = next_switch(&run, 0.0);
        }
    }
    st = tr_restart(&run, 0.0, y, q, w_ref, err);
    if (st != CB_OK)
        goto done;
    const double dt_s = s->duration / s->samples;
    const double w0 = y[sm->iw];
    transient_record(&run, r, 0.0, y);
    track_peaks(sm, r, y);
    int k = 1;
    double t = 0.0;
    while (k <= s->samples && (size_t)r->n < cap) {
        const double tout = k == s->samples ? s->duration : k * dt_s;
        const int flag = CVode(run.cv, tout, run.y, &t, CV_NORMAL);
        if (flag < 0) {
            st = cb_error_set(err, CB_ERR_NOT_CONVERGED,
                              "transient: the integration failed at t = %.4f s (speed %.1f rpm, p1 %.1f bar, "
                              "p2 %.1f bar): %s",
                              t, y[sm->iw] / CB_RPM, y[sm->ip1] / CB_BAR, y[sm->ip2] / CB_BAR,
                              CVodeGetReturnFlagName(flag));
            goto done;
        }
        memcpy(y, N_VGetArrayPointer(run.y), (size_t)run.n * sizeof *y);
        double tq;
        CVodeGetQuad(run.cv, &tq, run.yq);
        memcpy(q, N_VGetArrayPointer(run.yq), sizeof q);
        track_peaks(sm, r, y);
        if (flag == CV_ROOT_RETURN) {
            int found[2] = {0, 0};
            CVodeGetRootInfo(run.cv, found);
            if (run.stuck) {
                if (found[0]) { /* the torque breaks the rotor away */
                    run.stuck = 0;
                    if (!isfinite(r->breakaway_time)) {
                        r->breakaway_time = t;
                        r->breakaway_p1 = y[sm->ip1];
                    }
                    run.theta_next = next_switch(&run, y[ith]);
                }
            } else {
                if (found[0]) /* a valve switch */
                    run.theta_next = next_switch(&run, fmax(run.theta_next, y[ith]));
                if (found[1]) { /* the rotor comes to rest */
                    y[sm->iw] = 0.0;
                    double net;
                    if (tr_rest_torque(&run, y, 1, &net) != 0) {
                        st = cb_error_set(err, CB_ERR_NOT_CONVERGED, "transient: a piston locks at rest");
                        goto done;
                    }
                    if (net <= TR_BREAK_NM) {
                        run.stuck = 1;
                        r->stick_events++;
                    }
                }
            }
            st = tr_restart(&run, t, y, q, w_ref, err);
            if (st != CB_OK)
                goto done;
            continue;
        }
        if (run.stuck) {
            /* held at rest: a torque that would drive it backwards past
             * its breakaway is outside the model */
            double back;
            if (tr_rest_torque(&run, y, -1, &back) == 0 && back < 0.0) {
                st = cb_error_set(err, CB_ERR_NOT_CONVERGED,
                                  "transient: the rotor would turn backwards at t = %.4f s (net torque "
                                  "%.1f N m at p1 %.1f bar, p2 %.1f bar): reverse running is not modelled",
                                  t, back, y[sm->ip1] / CB_BAR, y[sm->ip2] / CB_BAR);
                goto done;
            }
        }
        transient_record(&run, r, t, y);
        k++;
    }
    r->angle_end = y[ith];
    transient_energy(sm, r, q, w0, y[sm->iw]);
    transient_summary(sm, s, &pr, r);
done:
    tr_free(&run);
    if (have_sm)
        sim_teardown(sm);
    free(sm);
    free(y);
    cb_simulate_free(&pr);
    if (st != CB_OK)
        cb_transient_free(r);
    return st;
}
