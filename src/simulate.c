/* camboost: the chamber-resolved time-domain model (camboost/simulate.h):
 * settings, the CVODE integration between the valve switches, Newton
 * shooting on the lobe-period map, the recorded revolution and its cycle
 * averages, ripple and energy balance. */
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

void cb_simulate_settings_default(cb_simulate_settings *s)
{
    memset(s, 0, sizeof *s);
    s->form = CB_SIMULATE_Q1_P2;
    s->q1 = 20.0 * CB_LPM;
    s->p1 = 200.0 * CB_BAR;
    s->p2 = 550.0 * CB_BAR;
    s->p3 = CB_CONDITIONS_P3_DEFAULT_BAR * CB_BAR;
    s->temp = CB_CONDITIONS_TEMP_DEFAULT_C + CB_ZERO_CELSIUS_K;
    s->losses = CB_LOSS_ALL;
    s->load = CB_SIMULATE_LOAD_ORIFICE;
    for (int k = 0; k < 3; k++)
        s->line_volume[k] = CB_SIMULATE_LINE_VOLUME_DEFAULT;
    s->line_stiffness = 1.0;
    s->load_cd = 0.7;
    s->p3_resistance = 0.01 * CB_BAR / CB_LPM;
    s->inertia = 0.0;
    s->bulk_scale = 1.0;
    s->revolutions = 40;
    s->samples = 3600;
    s->rtol = 1e-7;
    s->atol = 300.0;
    s->settle_tol = 1e-3;
}

/* A value out of its range: the parameter's name (simulate.KEY_UNIT, or
 * the design's section.key), its value in that unit and the bounds. */
static cb_status out_of_range(cb_error *err, const char *param, double value,
                              double min, double max, const char *unit,
                              const char *note)
{
    return cb_error_set_range(err, CB_ERR_RANGE, param, value, min, max,
                              "%s %g%s%s is out of range [%g, %g]%s%s%s", param, value,
                              *unit ? " " : "", unit, min, max, *unit ? " " : "", unit, note);
}

#define CHECK(cond, param, value, min, max, unit, note)                        \
    do {                                                                       \
        if (!(cond))                                                           \
            return out_of_range(err, param, value, min, max, unit, note);      \
    } while (0)

cb_status cb_simulate_settings_check(const cb_model *m,
                                     const cb_simulate_settings *s,
                                     cb_error *err)
{
    const cb_design *d = cb_model_design(m);
    if (s->form != CB_SIMULATE_Q1_P2 && s->form != CB_SIMULATE_P1_Q1)
        return cb_error_set_param(err, CB_ERR_RANGE, "simulate.form",
                                  "simulate.form %d is not Q1_P2 (0) or P1_Q1 (1)", (int)s->form);
    if (s->load != CB_SIMULATE_LOAD_ORIFICE && s->load != CB_SIMULATE_LOAD_PRESSURE)
        return cb_error_set_param(err, CB_ERR_RANGE, "simulate.load",
                                  "simulate.load %d is not orifice (0) or pressure (1)", (int)s->load);
    const double p3 = s->p3 / CB_BAR;
    CHECK(isfinite(p3) && p3 >= 0.0 && p3 <= 1000.0, "simulate.p3_bar", p3, 0.0, 1000.0, "bar", "");
    const double q1 = s->q1 / CB_LPM;
    CHECK(isfinite(q1) && q1 > 0.0 && q1 <= 2000.0, "simulate.q1_lpm", q1, 0.0, 2000.0, "L/min",
          " (above 0)");
    if (s->form == CB_SIMULATE_Q1_P2) {
        const double p2 = s->p2 / CB_BAR;
        CHECK(isfinite(p2) && p2 > p3 && p2 <= 3000.0, "simulate.p2_bar", p2, p3, 3000.0, "bar",
              " (above p3)");
    } else {
        const double p1 = s->p1 / CB_BAR;
        CHECK(isfinite(p1) && p1 > p3 && p1 <= 3000.0, "simulate.p1_bar", p1, p3, 3000.0, "bar",
              " (above p3)");
    }
    if (cb_fluid_check_temperature(&m->fluid, s->temp, NULL) != CB_OK || !isfinite(s->temp)) {
        const double t = s->temp - CB_ZERO_CELSIUS_K;
        return out_of_range(err, "simulate.temp_c", t, m->fluid.p.t_min_k - CB_ZERO_CELSIUS_K,
                            m->fluid.p.t_max_k - CB_ZERO_CELSIUS_K, "degC",
                            " (the fluid model's range)");
    }
    if ((s->losses & ~(unsigned)CB_LOSS_ALL) != 0)
        return cb_error_set_param(err, CB_ERR_RANGE, "simulate.losses",
                                  "simulate.losses 0x%x has bits outside CB_LOSS_ALL 0x%x", s->losses,
                                  (unsigned)CB_LOSS_ALL);
    static const char *const line[3] = {"simulate.line_volume_p1_l", "simulate.line_volume_p2_l",
                                        "simulate.line_volume_p3_l"};
    for (int k = 0; k < 3; k++) {
        const double v = s->line_volume[k] / CB_LITRE;
        CHECK(isfinite(v) && v >= 1e-3 && v <= 1000.0, line[k], v, 1e-3, 1000.0, "L", "");
    }
    CHECK(isfinite(s->line_stiffness) && s->line_stiffness >= 0.01 && s->line_stiffness <= 1.0,
          "simulate.line_stiffness", s->line_stiffness, 0.01, 1.0, "", "");
    CHECK(isfinite(s->load_cd) && s->load_cd >= 0.1 && s->load_cd <= 1.0, "simulate.load_cd",
          s->load_cd, 0.1, 1.0, "", "");
    const double r3 = s->p3_resistance / (CB_BAR / CB_LPM);
    CHECK(isfinite(r3) && r3 >= 0.0 && r3 <= 100.0, "simulate.p3_resistance_bar_per_lpm", r3, 0.0,
          100.0, "bar/(L/min)", " (0 holds P3)");
    CHECK(isfinite(s->inertia) && s->inertia >= 0.0 && s->inertia <= 1e3, "simulate.inertia_kgm2",
          s->inertia, 0.0, 1e3, "kg m2", " (0: the estimate)");
    CHECK(isfinite(s->bulk_scale) && s->bulk_scale >= 0.01 && s->bulk_scale <= 1e4,
          "simulate.bulk_scale", s->bulk_scale, 0.01, 1e4, "", "");
    CHECK(s->revolutions >= 2 && s->revolutions <= 10000, "simulate.revolutions", s->revolutions, 2,
          10000, "", "");
    CHECK(s->samples >= 16 && s->samples <= 1000000, "simulate.samples", s->samples, 16, 1000000, "",
          "");
    CHECK(isfinite(s->rtol) && s->rtol >= 1e-10 && s->rtol <= 1e-2, "simulate.rtol", s->rtol, 1e-10,
          1e-2, "", "");
    CHECK(isfinite(s->atol) && s->atol > 0.0 && s->atol <= 1e5, "simulate.atol_pa", s->atol, 0.0, 1e5,
          "Pa", " (above 0)");
    CHECK(isfinite(s->settle_tol) && s->settle_tol >= 1e-9 && s->settle_tol <= 0.1,
          "simulate.settle_tol", s->settle_tol, 1e-9, 0.1, "", "");
    CHECK(d->head_dead_volume > 0.0, "piston.head_dead_volume_cc", d->head_dead_volume / CB_CC, 0.0,
          1000.0, "cc", " (above 0 for the dynamic model: a chamber needs a volume)");
    CHECK(d->foot_dead_volume > 0.0, "piston.foot_dead_volume_cc", d->foot_dead_volume / CB_CC, 0.0,
          1000.0, "cc", " (above 0 for the dynamic model: a chamber needs a volume)");
    CHECK(d->pistons <= SIM_MAX_PISTONS, "machine.pistons", d->pistons, 1, SIM_MAX_PISTONS, "",
          " (the dynamic model's capacity)");
    return CB_OK;
}

#undef CHECK

/* ---------------------------------------------------------------------- */
/* CVODE set-up                                                            */

typedef struct sim_run {
    sim_model *sm;
    SUNContext ctx;
    void *cv;
    N_Vector y, yq, atol;
    double *scratch; /* nphys */
    SUNMatrix a;
    SUNLinearSolver ls;
    double brk[4 * SIM_VALVE_EDGES * SIM_MAX_PISTONS];
    int nbrk;
    double angle;   /* rad integrated in all */
    long steps, rhs_calls, jac_evals, err_fails, conv_fails;
    long rhs_full, rhs_hyd; /* Jacobian evaluations of either kind */
    int means_only; /* quadratures: the time means only (sim_rhs_means) */
    int rhs_fail;
} sim_run;

static int cv_rhs(sunrealtype t, N_Vector y, N_Vector dy, void *ud)
{
    sim_run *r = ud;
    return sim_rhs(r->sm, t, N_VGetArrayPointer(y), N_VGetArrayPointer(dy), NULL, NULL);
}

static int cv_quad(sunrealtype t, N_Vector y, N_Vector dq, void *ud)
{
    sim_run *r = ud;
    if (r->means_only)
        return sim_rhs_means(r->sm, t, N_VGetArrayPointer(y), r->scratch, N_VGetArrayPointer(dq));
    return sim_rhs(r->sm, t, N_VGetArrayPointer(y), r->scratch, N_VGetArrayPointer(dq), NULL);
}

/* Dense difference-quotient Jacobian for the Newton matrix (steps scaled
 * to pressures and the speed). The pressure columns come from the
 * hydraulic rows alone (sim_rhs_hydraulic: a quarter of a right-hand side,
 * without the force balance, friction and bearing): the stiff part is the
 * chambers' coupling to their ports and lines; the torque's dependence on
 * the pressures (the speed row) is left out of them, a non-stiff coupling
 * (the rotor-line mode is tens of Hz) that only slows the corrector a
 * little. The speed column is the full right-hand side's. */
static int cv_jac(sunrealtype t, N_Vector y, N_Vector fy, SUNMatrix jac,
                  void *ud, N_Vector t1, N_Vector t2, N_Vector t3)
{
    sim_run *r = ud;
    const sim_model *sm = r->sm;
    const int n = sm->nphys;
    const double *yd = N_VGetArrayPointer(y), *fd = N_VGetArrayPointer(fy);
    double *yp = N_VGetArrayPointer(t1), *fp = N_VGetArrayPointer(t2);
    double *fh = N_VGetArrayPointer(t3);
    memcpy(yp, yd, (size_t)n * sizeof *yp);
    if (sim_rhs_hydraulic(sm, t, yd, fh) != 0)
        return 1;
    r->rhs_hyd++;
    for (int j = 0; j < n; j++) {
        double *col = SUNDenseMatrix_Column(jac, j);
        const int full = j == sm->iw;
        const double typ = full ? 1.0 : 1e5;
        const double h = 1e-7 * fmax(fabs(yd[j]), typ);
        yp[j] = yd[j] + h;
        const int rc = full ? sim_rhs(sm, t, yp, fp, NULL, NULL) : sim_rhs_hydraulic(sm, t, yp, fp);
        yp[j] = yd[j];
        if (rc != 0)
            return 1;
        const double *f0 = full ? fd : fh;
        for (int i = 0; i < n; i++)
            col[i] = (fp[i] - f0[i]) / h;
        if (full)
            r->rhs_full++;
        else
            r->rhs_hyd++;
    }
    return 0;
}

static void cv_silent(int code, const char *module, const char *function,
                      char *msg, void *ud)
{
    (void)code, (void)module, (void)function, (void)msg, (void)ud;
}

static void run_free(sim_run *r)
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
    free(r->scratch);
    if (r->atol)
        N_VDestroy(r->atol);
    if (r->ctx)
        SUNContext_Free(&r->ctx);
}


static cb_status run_create(sim_run *r, sim_model *sm, double omega, cb_error *err)
{
    memset(r, 0, sizeof *r);
    r->sm = sm;
    const int n = sm->nphys;
    const cb_simulate_settings *s = &sm->s;
    int ok = SUNContext_Create(NULL, &r->ctx) == 0 &&
             (r->scratch = calloc((size_t)n, sizeof *r->scratch)) != NULL;
    if (ok)
        ok = (r->y = N_VNew_Serial(n, r->ctx)) != NULL && (r->atol = N_VNew_Serial(n, r->ctx)) != NULL &&
             (r->yq = N_VNew_Serial(SIM_ACC_COUNT, r->ctx)) != NULL;
    if (ok) {
        N_VConst(0.0, r->y);
        N_VConst(0.0, r->yq);
        double *at = N_VGetArrayPointer(r->atol);
        for (int i = 0; i < n; i++)
            at[i] = s->atol;
        at[sm->iw] = 1e-7 * fmax(omega, 1.0);
        ok = (r->cv = CVodeCreate(CV_BDF, r->ctx)) != NULL;
    }
    if (ok)
        ok = CVodeInit(r->cv, cv_rhs, 0.0, r->y) == CV_SUCCESS &&
             CVodeSVtolerances(r->cv, s->rtol, r->atol) == CV_SUCCESS &&
             CVodeSetUserData(r->cv, r) == CV_SUCCESS &&
             CVodeSetErrHandlerFn(r->cv, cv_silent, NULL) == CV_SUCCESS &&
             CVodeSetMaxNumSteps(r->cv, 500000) == CV_SUCCESS &&
             /* resolve a port opening: at most a degree per step */
             CVodeSetMaxStep(r->cv, 1.0 * CB_DEG) == CV_SUCCESS &&
             CVodeQuadInit(r->cv, cv_quad, r->yq) == CV_SUCCESS &&
             CVodeSetQuadErrCon(r->cv, SUNFALSE) == CV_SUCCESS;
    if (ok)
        ok = (r->a = SUNDenseMatrix(n, n, r->ctx)) != NULL &&
             (r->ls = SUNLinSol_Dense(r->y, r->a, r->ctx)) != NULL &&
             CVodeSetLinearSolver(r->cv, r->ls, r->a) == CV_SUCCESS &&
             CVodeSetJacFn(r->cv, cv_jac) == CV_SUCCESS;
    if (!ok) {
        run_free(r);
        return cb_error_set(err, CB_ERR_NOMEM, "simulate: CVODE set-up failed");
    }
    /* restart points: the valve switches and the edges of every trapped
     * phase (a BDF step straddling a closing can miss the change of the
     * dynamics: the derivative vanishes at a dead centre on both sides) */
    r->nbrk = sim_switch_angles(sm, r->brk);
    return CB_OK;
}

/* Samples of the recorded revolution. */
typedef struct sim_record {
    cb_simulate_result *res;
    double theta0, dtheta;
    int next, count;
    double *dy; /* scratch */
} sim_record;

static void record_sample(const sim_model *sm, sim_record *rec, double theta,
                          const double *y)
{
    sim_out o;
    sim_rhs(sm, theta, y, rec->dy, NULL, &o);
    cb_simulate_result *r = rec->res;
    const int k = rec->next++, np = sm->np;
    r->time[k] = y[sm->iacc + SIM_ACC_TIME];
    r->angle[k] = theta - rec->theta0;
    for (int i = 0; i < np; i++) {
        const int o2 = k * np + i;
        r->p_head[o2] = y[sm->ih + i];
        r->p_foot[o2] = y[sm->ifo + i];
        r->v_head[o2] = o.vol[CB_HEAD][i];
        r->v_foot[o2] = o.vol[CB_FOOT][i];
        r->q_head[o2] = o.q_valve[CB_HEAD][i];
        r->q_foot[o2] = o.q_valve[CB_FOOT][i];
        r->port_head[o2] = o.port[CB_HEAD][i];
        r->port_foot[o2] = o.port[CB_FOOT][i];
    }
    r->p_line1[k] = y[sm->ip1];
    r->p_line2[k] = y[sm->ip2];
    r->p_line3[k] = y[sm->ip3];
    r->q_port1[k] = o.q_port[1];
    r->q_port2[k] = o.q_port[2];
    r->q_port3[k] = o.q_port[3];
    r->q_source1[k] = o.q_src1;
    r->q_load[k] = o.q_load;
    r->speed[k] = y[sm->iw];
    r->torque[k] = o.torque;
}

/* Integrate y from block angle a to b, restarting at every valve switch;
 * samples into rec (may be NULL). */
static cb_status integrate(sim_run *r, double *y, double a, double b,
                           sim_record *rec, cb_error *err)
{
    sim_model *sm = r->sm;
    const double P = sm->period;
    double *yv = N_VGetArrayPointer(r->y), *yq = N_VGetArrayPointer(r->yq);
    double ta = a;
    long k = (long)floor(a / P);
    int ib = 0;
    /* first breakpoint after a */
    while (k * P + r->brk[ib] <= a + 1e-12) {
        if (++ib == r->nbrk) {
            ib = 0;
            k++;
        }
    }
    while (ta < b - 1e-12) {
        double tb = k * P + r->brk[ib];
        if (tb > b - 1e-12)
            tb = b;
        else if (++ib == r->nbrk) {
            ib = 0;
            k++;
        }
        memcpy(yv, y, (size_t)sm->nphys * sizeof *y);
        memcpy(yq, y + sm->iacc, SIM_ACC_COUNT * sizeof *y);
        if (CVodeReInit(r->cv, ta, r->y) != CV_SUCCESS || CVodeQuadReInit(r->cv, r->yq) != CV_SUCCESS ||
            CVodeSetStopTime(r->cv, tb) != CV_SUCCESS)
            return cb_error_set(err, CB_ERR_NUMERIC, "simulate: CVODE restart failed");
        double tret = ta;
        int flag = 0;
        if (rec) {
            while (rec->next < rec->count) {
                const double ts = rec->theta0 + rec->next * rec->dtheta;
                if (ts >= tb - 1e-12)
                    break;
                if (ts > ta + 1e-12) {
                    flag = CVode(r->cv, ts, r->y, &tret, CV_NORMAL);
                    if (flag < 0)
                        goto fail;
                    double tq;
                    CVodeGetQuad(r->cv, &tq, r->yq);
                    memcpy(y, yv, (size_t)sm->nphys * sizeof *y);
                    memcpy(y + sm->iacc, yq, SIM_ACC_COUNT * sizeof *y);
                    record_sample(sm, rec, ts, y);
                } else {
                    record_sample(sm, rec, ts, y);
                }
            }
        }
        {
            flag = CVode(r->cv, tb, r->y, &tret, CV_NORMAL);
            if (flag < 0)
                goto fail;
        }
        long ns = 0, nf = 0, nje = 0, netf = 0, nncf = 0;
        CVodeGetNumSteps(r->cv, &ns);
        CVodeGetNumRhsEvals(r->cv, &nf);
        CVodeGetNumJacEvals(r->cv, &nje);
        CVodeGetNumErrTestFails(r->cv, &netf);
        CVodeGetNumNonlinSolvConvFails(r->cv, &nncf);
        r->steps += ns;
        r->rhs_calls += nf;
        r->jac_evals += nje;
        r->err_fails += netf;
        r->conv_fails += nncf;
        double tq;
        CVodeGetQuad(r->cv, &tq, r->yq);
        memcpy(y, yv, (size_t)sm->nphys * sizeof *y);
        memcpy(y + sm->iacc, yq, SIM_ACC_COUNT * sizeof *y);
        r->angle += tb - ta;
        ta = tb;
        continue;
    fail:
        return cb_error_set(err, CB_ERR_NOT_CONVERGED,
                            "simulate: the integration failed at block angle %.3f deg (start: speed %.1f rpm, p1 %.1f bar, p2 %.1f bar): %s",
                            tret / CB_DEG, y[sm->iw] / CB_RPM, y[sm->ip1] / CB_BAR,
                            y[sm->ip2] / CB_BAR,
                            yv[sm->iw] < 2.0 * sm->w_floor ? "the rotor stalls" : CVodeGetReturnFlagName(flag));
    }
    return CB_OK;
}

/* ---------------------------------------------------------------------- */
/* Periodic steady state: Newton shooting on the lobe-period map           */

#define SIM_NZ_MAX 6

typedef struct shoot {
    sim_run *run;
    sim_model *sm;
    int nz;
    int idx[SIM_NZ_MAX];   /* state index, or -1 for the tunable */
    double scale[SIM_NZ_MAX];
    int tune;              /* 0 none, 1 load area, 2 held p2 */
    int target;            /* 0 none, 1 mean p2, 2 mean q1 */
    int carry3;            /* p3 carried like the chambers, not an unknown */
    double target_value;
    double *y0, *y1;       /* base start (chambers carried) and end */
    double multiplier;     /* largest |eigenvalue| of the map */
    double span;           /* block angle of the map: the symmetry shift,
                              or the lobe period */
} shoot;

static void set_tunable(shoot *sh, double v)
{
    if (sh->tune == 1)
        sh->sm->load_area = v;
    else if (sh->tune == 2)
        sh->sm->hold[2] = v;
}

static double get_tunable(const shoot *sh)
{
    return sh->tune == 1 ? sh->sm->load_area : sh->tune == 2 ? sh->sm->hold[2] : 0.0;
}

/* Residual of the lobe-period map at unknowns z (scaled). The start state
 * is y0 with the unknowns set; the end is left in y1. */
static cb_status residual(shoot *sh, const double *z, double *res, cb_error *err)
{
    sim_model *sm = sh->sm;
    const int n = sm->n;
    memcpy(sh->y1, sh->y0, (size_t)n * sizeof *sh->y1);
    for (int j = 0; j < sh->nz; j++) {
        const double v = z[j] * sh->scale[j];
        if (sh->idx[j] >= 0)
            sh->y1[sh->idx[j]] = v;
        else
            set_tunable(sh, v);
    }
    if (sm->held[2])
        sh->y1[sm->ip2] = sm->hold[2];
    for (int i = sm->iacc; i < n; i++)
        sh->y1[i] = 0.0;
    double start[SIM_NZ_MAX];
    for (int j = 0; j < sh->nz; j++)
        start[j] = sh->idx[j] >= 0 ? sh->y1[sh->idx[j]] : 0.0;
    /* the map needs the time means of p2 and Q1 only, not the energies */
    sh->run->means_only = 1;
    cb_status st = integrate(sh->run, sh->y1, 0.0, sh->span, NULL, err);
    sh->run->means_only = 0;
    if (st != CB_OK)
        return st;
    if (sh->span < sm->period) {
        /* relabel: piston i now stands where perm[i] stood at the start */
        double ch[2 * SIM_MAX_PISTONS];
        memcpy(ch, sh->y1, (size_t)(2 * sm->np) * sizeof *ch);
        for (int i = 0; i < sm->np; i++) {
            sh->y1[sm->ih + sm->perm[i]] = ch[sm->ih + i];
            sh->y1[sm->ifo + sm->perm[i]] = ch[sm->ifo + i];
        }
    }
    for (int j = 0; j < sh->nz; j++) {
        if (sh->idx[j] >= 0) {
            res[j] = (sh->y1[sh->idx[j]] - start[j]) / sh->scale[j];
        } else {
            const double t = sh->y1[sm->iacc + SIM_ACC_TIME];
            const double mean = sh->target == 1 ? sh->y1[sm->iacc + SIM_ACC_P2] / t
                                                : sh->y1[sm->iacc + SIM_ACC_Q1] / t;
            res[j] = (mean - sh->target_value) / sh->target_value;
        }
    }
    return CB_OK;
}

static double norm_inf(const double *v, int n)
{
    double m = 0.0;
    for (int i = 0; i < n; i++)
        m = fmax(m, fabs(v[i]));
    return m;
}

/* Solve a x = b (n <= SIM_NZ_MAX) by Gaussian elimination with partial
 * pivoting; a and b are overwritten. Returns 0 if singular. */
static int solve_small(int n, double a[SIM_NZ_MAX][SIM_NZ_MAX], double *b, double *x)
{
    for (int c = 0; c < n; c++) {
        int p = c;
        for (int r = c + 1; r < n; r++)
            if (fabs(a[r][c]) > fabs(a[p][c]))
                p = r;
        if (!(fabs(a[p][c]) > 1e-300))
            return 0;
        if (p != c) {
            for (int k = 0; k < n; k++) {
                const double t = a[c][k];
                a[c][k] = a[p][k];
                a[p][k] = t;
            }
            const double t = b[c];
            b[c] = b[p];
            b[p] = t;
        }
        for (int r = c + 1; r < n; r++) {
            const double f = a[r][c] / a[c][c];
            for (int k = c; k < n; k++)
                a[r][k] -= f * a[c][k];
            b[r] -= f * b[c];
        }
    }
    for (int r = n - 1; r >= 0; r--) {
        double s = b[r];
        for (int k = r + 1; k < n; k++)
            s -= a[r][k] * x[k];
        x[r] = s / a[r][r];
    }
    return 1;
}

static cb_status fd_jacobian(shoot *sh, const double *z, const double *res,
                             double jac[SIM_NZ_MAX][SIM_NZ_MAX], cb_error *err)
{
    const int nz = sh->nz;
    for (int j = 0; j < nz; j++) {
        /* well above the map's noise (the adaptive steps move with the
         * start), well inside its linear range */
        const double h = 1e-3 * fmax(fabs(z[j]), 1e-3);
        double zp[SIM_NZ_MAX], rp[SIM_NZ_MAX];
        memcpy(zp, z, sizeof zp);
        zp[j] += h;
        cb_status st = residual(sh, zp, rp, err);
        if (st != CB_OK)
            return st;
        for (int i = 0; i < nz; i++)
            jac[i][j] = (rp[i] - res[i]) / h;
    }
    return CB_OK;
}

/* Largest |eigenvalue| of the period map of the states, I + d(res)/dz on
 * the state unknowns, by Gelfand's formula (||M^64||^(1/64)). */
static double spectral_radius(const shoot *sh, double jac[SIM_NZ_MAX][SIM_NZ_MAX])
{
    int ns = 0;
    for (int j = 0; j < sh->nz; j++)
        ns += sh->idx[j] >= 0;
    double b[SIM_NZ_MAX][SIM_NZ_MAX], c[SIM_NZ_MAX][SIM_NZ_MAX];
    for (int i = 0; i < ns; i++)
        for (int j = 0; j < ns; j++)
            b[i][j] = jac[i][j] + (i == j);
    double logs = 0.0;
    for (int k = 0; k < 6; k++) {
        double nrm = 0.0;
        for (int i = 0; i < ns; i++)
            for (int j = 0; j < ns; j++) {
                double v = 0.0;
                for (int l = 0; l < ns; l++)
                    v += b[i][l] * b[l][j];
                c[i][j] = v;
                nrm = fmax(nrm, fabs(v));
            }
        if (!(nrm > 0.0))
            return 0.0;
        for (int i = 0; i < ns; i++)
            for (int j = 0; j < ns; j++)
                b[i][j] = c[i][j] / nrm;
        logs = 2.0 * logs + log(nrm);
    }
    return exp(logs / 64.0);
}

/* Newton on z with a difference-quotient Jacobian, refreshed whenever a
 * step does not halve the residual (Broyden updates in between). The
 * chamber pressures of y0 are replaced by those at the end of each base
 * evaluation. Returns the iterations; *conv set when ||res|| < tol. */
static cb_status newton(shoot *sh, double tol, double budget_angle, int *iters,
                        int *conv, cb_error *err)
{
    sim_model *sm = sh->sm;
    const int nz = sh->nz, n = sm->n;
    double z[SIM_NZ_MAX] = {0}, res[SIM_NZ_MAX] = {0}, jac[SIM_NZ_MAX][SIM_NZ_MAX] = {{0}};
    /* the last difference-quotient Jacobian, before Broyden updates (they
     * are right along the steps only): the stability comes from it */
    double jac_fd[SIM_NZ_MAX][SIM_NZ_MAX] = {{0}};
    double *yend = malloc((size_t)n * sizeof *yend);
    if (!yend)
        return cb_error_set(err, CB_ERR_NOMEM, "out of memory");
    for (int j = 0; j < nz; j++)
        z[j] = (sh->idx[j] >= 0 ? sh->y0[sh->idx[j]] : get_tunable(sh)) / sh->scale[j];
    *conv = 0;
    *iters = 0;
    /* a warm-up map settles the chambers from their port-pressure start */
    cb_status st = residual(sh, z, res, err);
    if (st == CB_OK) {
        for (int i = 0; i < sm->nphys; i++)
            if (i < sm->ip1 || (sh->carry3 && i == sm->ip3))
                sh->y0[i] = sh->y1[i];
        st = residual(sh, z, res, err);
    }
    int have_jac = 0, ever_jac = 0;
    double rn = norm_inf(res, nz);
    while (st == CB_OK && !(rn < tol)) {
        if (sh->run->angle + (have_jac ? 1 : nz + 1) * sh->span > budget_angle)
            break;
        memcpy(yend, sh->y1, (size_t)n * sizeof *yend);
        if (!have_jac) {
            st = fd_jacobian(sh, z, res, jac, err);
            if (st != CB_OK)
                break;
            memcpy(jac_fd, jac, sizeof jac_fd);
            have_jac = ever_jac = 1;
        }
        double a[SIM_NZ_MAX][SIM_NZ_MAX], b[SIM_NZ_MAX], dz[SIM_NZ_MAX];
        memcpy(a, jac, sizeof a);
        for (int i = 0; i < nz; i++)
            b[i] = -res[i];
        if (!solve_small(nz, a, b, dz)) {
            st = cb_error_set(err, CB_ERR_NOT_CONVERGED,
                              "simulate: the periodic-state Jacobian is singular");
            break;
        }
        /* keep the step inside the physical range (at most 10 % of each
         * unknown at once), and cut it back while the period it starts
         * fails (the rotor stalls) or the residual more than doubles */
        double lim = 1.0;
        for (int j = 0; j < nz; j++)
            if (fabs(dz[j]) > 0.1 * fabs(z[j]) && z[j] != 0.0)
                lim = fmin(lim, 0.1 * fabs(z[j]) / fabs(dz[j]));
        for (int j = 0; j < nz; j++)
            dz[j] *= lim;
        /* the chambers start where the last base period ended */
        for (int i = 0; i < sm->nphys; i++)
            sh->y0[i] = yend[i];
        double rnew[SIM_NZ_MAX], zt[SIM_NZ_MAX];
        int tries = 0;
        for (;;) {
            for (int j = 0; j < nz; j++)
                zt[j] = z[j] + dz[j];
            st = residual(sh, zt, rnew, err);
            if (st == CB_OK && norm_inf(rnew, nz) < 2.0 * rn)
                break;
            if (++tries == 5 || sh->run->angle + sh->span > budget_angle)
                break;
            for (int j = 0; j < nz; j++)
                dz[j] *= 0.25;
        }
        if (st != CB_OK)
            break;
        memcpy(z, zt, sizeof z);
        (*iters)++;
        const double rn_new = norm_inf(rnew, nz);
        if (rn_new < 0.5 * rn) {
            /* Broyden update of the Jacobian */
            double jdz[SIM_NZ_MAX], dd = 0.0;
            for (int i = 0; i < nz; i++) {
                jdz[i] = 0.0;
                for (int k = 0; k < nz; k++)
                    jdz[i] += jac[i][k] * dz[k];
                dd += dz[i] * dz[i];
            }
            if (dd > 0.0)
                for (int i = 0; i < nz; i++)
                    for (int k = 0; k < nz; k++)
                        jac[i][k] += (rnew[i] - res[i] - jdz[i]) * dz[k] / dd;
        } else {
            have_jac = 0;
        }
        memcpy(res, rnew, sizeof res);
        rn = rn_new;
    }
    if (st == CB_OK && !ever_jac && sh->run->angle + nz * sh->span <= budget_angle) {
        /* converged at the start: the Jacobian once, for the stability */
        memcpy(yend, sh->y1, (size_t)n * sizeof *yend);
        st = fd_jacobian(sh, z, res, jac_fd, err);
        memcpy(sh->y1, yend, (size_t)n * sizeof *yend);
        ever_jac = st == CB_OK;
    }
    sh->multiplier = ever_jac ? pow(spectral_radius(sh, jac_fd), sm->period / sh->span) : NAN;
    if (st == CB_OK) {
        /* leave y0 as the best start: the unknowns at z, the chambers at the
         * end of the last base period */
        for (int i = 0; i < sm->nphys; i++)
            sh->y0[i] = sh->y1[i];
        for (int j = 0; j < nz; j++) {
            if (sh->idx[j] >= 0)
                sh->y0[sh->idx[j]] = z[j] * sh->scale[j];
            else
                set_tunable(sh, z[j] * sh->scale[j]);
        }
        *conv = rn < tol;
    }
    free(yend);
    return st;
}

/* ---------------------------------------------------------------------- */
/* Results                                                                 */

void cb_simulate_free(cb_simulate_result *r)
{
    if (!r)
        return;
    double *all[] = {r->time, r->angle, r->p_head, r->p_foot, r->v_head, r->v_foot,
                     r->q_head, r->q_foot, r->p_line1, r->p_line2, r->p_line3,
                     r->q_port1, r->q_port2, r->q_port3, r->q_source1, r->q_load,
                     r->speed, r->torque};
    for (size_t i = 0; i < sizeof all / sizeof *all; i++)
        free(all[i]);
    free(r->port_head);
    free(r->port_foot);
    memset(r, 0, sizeof *r);
}

static cb_status alloc_series(cb_simulate_result *r, int samples, int np)
{
    r->samples = samples;
    r->pistons = np;
    const size_t ns = (size_t)samples, nc = ns * (size_t)np;
    double **per_sample[] = {&r->time, &r->angle, &r->p_line1, &r->p_line2, &r->p_line3,
                             &r->q_port1, &r->q_port2, &r->q_port3, &r->q_source1,
                             &r->q_load, &r->speed, &r->torque};
    double **per_chamber[] = {&r->p_head, &r->p_foot, &r->v_head, &r->v_foot,
                              &r->q_head, &r->q_foot};
    int ok = 1;
    for (size_t i = 0; i < sizeof per_sample / sizeof *per_sample; i++)
        ok &= (*per_sample[i] = calloc(ns, sizeof(double))) != NULL;
    for (size_t i = 0; i < sizeof per_chamber / sizeof *per_chamber; i++)
        ok &= (*per_chamber[i] = calloc(nc, sizeof(double))) != NULL;
    ok &= (r->port_head = calloc(nc, sizeof(int))) != NULL;
    ok &= (r->port_foot = calloc(nc, sizeof(int))) != NULL;
    return ok ? CB_OK : CB_ERR_NOMEM;
}

static double series_min(const double *x, size_t n)
{
    double m = INFINITY;
    for (size_t i = 0; i < n; i++)
        m = fmin(m, x[i]);
    return m;
}

static double series_max(const double *x, size_t n)
{
    double m = -INFINITY;
    for (size_t i = 0; i < n; i++)
        m = fmax(m, x[i]);
    return m;
}

/* Lay the recorded map span (the first per_tile samples) over the
 * revolution: after k spans piston i stands where perm^k[i] stood, so its
 * series there is that piston's over the first span. */
static void tile_series(cb_simulate_result *r, const sim_model *sm, int per_tile,
                        int tiles, double span, double span_time)
{
    const int np = r->pistons;
    int src[SIM_MAX_PISTONS];
    for (int p = 0; p < np; p++)
        src[p] = p;
    for (int c = 1; c < tiles; c++) {
        for (int p = 0; p < np; p++)
            src[p] = sm->perm[src[p]];
        for (int k = 0; k < per_tile; k++) {
            const int d = c * per_tile + k;
            r->time[d] = r->time[k] + c * span_time;
            r->angle[d] = r->angle[k] + c * span;
            double *ser[] = {r->p_line1, r->p_line2, r->p_line3, r->q_port1, r->q_port2,
                             r->q_port3, r->q_source1, r->q_load, r->speed, r->torque};
            for (size_t i = 0; i < sizeof ser / sizeof *ser; i++)
                ser[i][d] = ser[i][k];
            double *per[] = {r->p_head, r->p_foot, r->v_head, r->v_foot, r->q_head, r->q_foot};
            for (size_t i = 0; i < sizeof per / sizeof *per; i++)
                for (int p = 0; p < np; p++)
                    per[i][d * np + p] = per[i][k * np + src[p]];
            for (int p = 0; p < np; p++) {
                r->port_head[d * np + p] = r->port_head[k * np + src[p]];
                r->port_foot[d * np + p] = r->port_foot[k * np + src[p]];
            }
        }
    }
}

static void fill_results(const sim_model *sm, cb_simulate_result *r,
                         const double *ystart, const double *y, double span)
{
    const double *acc = y + sm->iacc;
    const double t = acc[SIM_ACC_TIME];
    /* the span's means are the revolution's */
    r->p1 = acc[SIM_ACC_P1] / t;
    r->p2 = acc[SIM_ACC_P2] / t;
    r->p3 = acc[SIM_ACC_P3] / t;
    r->q1 = acc[SIM_ACC_Q1] / t;
    r->q2 = acc[SIM_ACC_QLOAD] / t;
    r->q3 = acc[SIM_ACC_Q3] / t;
    r->omega = span / t;
    r->speed_rpm = r->omega / CB_RPM;
    r->efficiency = acc[SIM_ACC_SRC1] > 0.0 ? acc[SIM_ACC_LOAD] / acc[SIM_ACC_SRC1] : 0.0;
    const size_t ns = (size_t)r->samples, nc = ns * (size_t)r->pistons;
    r->q2_port_ripple_pct = cb_ripple_pct(r->q_port2, ns);
    r->q2_line_ripple_pct = cb_ripple_pct(r->q_load, ns);
    r->p2_ripple = series_max(r->p_line2, ns) - series_min(r->p_line2, ns);
    r->speed_ripple_pct = cb_ripple_pct(r->speed, ns);
    r->max_chamber_pressure = fmax(series_max(r->p_head, nc), series_max(r->p_foot, nc));
    r->min_chamber_pressure = fmin(series_min(r->p_head, nc), series_min(r->p_foot, nc));

    /* per revolution: 2 pi / span recorded spans */
    const double nl = 2.0 * M_PI / span;
    double a[SIM_ACC_COUNT];
    for (int k = 0; k < SIM_ACC_COUNT; k++)
        a[k] = nl * acc[k];
    acc = a;
    cb_simulate_energy *e = &r->energy;
    e->source_p1 = acc[SIM_ACC_SRC1];
    e->source_p3 = acc[SIM_ACC_SRC3];
    e->load = acc[SIM_ACC_LOAD];
    e->throttle[0] = acc[SIM_ACC_THR1];
    e->throttle[1] = acc[SIM_ACC_THR2];
    e->throttle[2] = acc[SIM_ACC_THR3];
    e->supply_p3 = acc[SIM_ACC_SUPPLY3];
    e->leakage = acc[SIM_ACC_LEAK];
    e->friction_rb = acc[SIM_ACC_RB];
    e->friction_pb = acc[SIM_ACC_PB];
    e->bearing = acc[SIM_ACC_BEARING];
    e->compression_chambers = acc[SIM_ACC_COMP_CH];
    e->compression_lines = acc[SIM_ACC_COMP_LINE];
    const double w0 = ystart[sm->iw], w1 = y[sm->iw];
    e->kinetic = nl * 0.5 * sm->inertia * (w1 * w1 - w0 * w0) + acc[SIM_ACC_KIN_PISTON];
    const double losses = e->throttle[0] + e->throttle[1] + e->throttle[2] + e->supply_p3 +
                          e->leakage + e->friction_rb + e->friction_pb + e->bearing;
    e->residual = e->source_p1 + e->source_p3 - e->load - losses -
                  (e->compression_chambers + e->compression_lines + e->kinetic);
    const double in = e->source_p1 + fmax(e->source_p3, 0.0);
    r->energy_balance_error_pct = in > 0.0 ? 100.0 * e->residual / in : 0.0;
    r->load_area = sm->load_area;
    r->p2_held = sm->held[2] ? sm->hold[2] : 0.0;
    r->inertia = sm->inertia;
}

static int finite_results(const cb_simulate_result *r)
{
    const double v[] = {r->p1, r->p2, r->p3, r->q1, r->q2, r->q3, r->omega, r->efficiency,
                        r->q2_port_ripple_pct, r->q2_line_ripple_pct, r->p2_ripple,
                        r->max_chamber_pressure, r->min_chamber_pressure,
                        r->energy_balance_error_pct, r->cycle_change};
    for (size_t i = 0; i < sizeof v / sizeof *v; i++)
        if (!isfinite(v[i]))
            return 0;
    return 1;
}

/* The valve timing keys at their dead-centre defaults, with a passage open
 * at every angle (a quasi-static model can solve it)? Otherwise set them so
 * and return 0. */
static int valve_timing_default(cb_design *d)
{
    double *edge[8] = {&d->valve_p1_head_open, &d->valve_p1_head_close, &d->valve_p3_head_open,
                       &d->valve_p3_head_close, &d->valve_p3_foot_open, &d->valve_p3_foot_close,
                       &d->valve_p2_foot_open, &d->valve_p2_foot_close};
    int plain = d->land_overlap == 0.0 && d->notch_area >= 0.5 * CB_MM2 && d->notch_length == 0.0;
    for (int k = 0; k < 8; k++) {
        plain = plain && *edge[k] == 0.0;
        *edge[k] = 0.0;
    }
    d->land_overlap = 0.0;
    d->notch_area = fmax(d->notch_area, 0.5 * CB_MM2);
    d->notch_length = 0.0;
    return plain;
}

/* The quasi-static point of the settings' conditions on model m, and the
 * mean of the rotor's excess energy over its torque record (for the start
 * speed). */
static cb_status quasi_static_start(const cb_model *m, const cb_simulate_settings *s,
                                    cb_point *start, double *e_mean, cb_error *err)
{
    cb_status st;
    cb_conditions c;
    cb_conditions_default(&c);
    c.form = s->form == CB_SIMULATE_Q1_P2 ? CB_FORM_Q1_P2 : CB_FORM_P1_Q1;
    c.q1 = s->q1;
    c.p1 = s->p1;
    c.p2 = s->p2;
    c.p3 = s->p3;
    c.temp = s->temp;
    c.losses = s->losses;
    cb_point_angles ang;
    st = cb_point_angles_create(m, &ang, err);
    if (st != CB_OK)
        return st;
    st = cb_point_solve(m, &c, start, &ang, err);
    /* the speed at angle 0 on the quasi-static torque record: the rotor
     * trades (T - mean T) against kinetic energy, so with E(theta) the
     * integral of that excess from 0, 1/2 J w(0)^2 = 1/2 J w0^2 - mean E
     * puts the start on the cycle's mean speed */
    *e_mean = 0.0;
    if (st == CB_OK && ang.steps > 0) {
        double tmean = 0.0, e = 0.0;
        for (int j = 0; j < ang.steps; j++)
            tmean += ang.torque_total[j] / ang.steps;
        const double dth = 2.0 * M_PI / ang.steps;
        for (int j = 0; j < ang.steps; j++) {
            *e_mean += e / ang.steps;
            e += (ang.torque_total[j] - tmean) * dth;
        }
    }
    cb_point_angles_free(&ang);
    return st;
}

cb_status cb_simulate_run(const cb_model *m, const cb_simulate_settings *s,
                          cb_simulate_result *r, cb_error *err)
{
    memset(r, 0, sizeof *r);
    cb_status st = cb_simulate_settings_check(m, s, err);
    if (st != CB_OK)
        return st;

    /* the quasi-static point it starts from: the design's own, or, where
     * its timing traps a chamber (a hydraulic lock for the incompressible
     * quasi-static model), that of the design with the ports switching at
     * the dead centres and the reference notch */
    double e_mean = 0.0;
    st = quasi_static_start(m, s, &r->start, &e_mean, err);
    if (st != CB_OK)
        return st;
    if (r->start.status == CB_POINT_INOPERABLE || r->start.status == CB_POINT_NOT_CONVERGED) {
        cb_design d = *cb_model_design(m);
        if (!valve_timing_default(&d)) {
            cb_model *m0 = NULL;
            cb_point p0;
            double e0 = 0.0;
            if (cb_model_create(&d, m->t->dpsi, &m0, NULL) == CB_OK &&
                quasi_static_start(m0, s, &p0, &e0, NULL) == CB_OK &&
                p0.status != CB_POINT_INOPERABLE && p0.status != CB_POINT_NOT_CONVERGED) {
                r->start = p0;
                e_mean = e0;
                r->start_dead_centre_timing = 1;
            }
            cb_model_free(m0);
        }
    }
    if (r->start.status == CB_POINT_INOPERABLE || r->start.status == CB_POINT_NOT_CONVERGED)
        return cb_error_set(err, CB_ERR_NOT_CONVERGED,
                            "simulate: the quasi-static point to start from is %s: %s",
                            cb_point_status_name(r->start.status), r->start.reason);

    sim_model *sm = calloc(1, sizeof *sm);
    if (!sm)
        return cb_error_set(err, CB_ERR_NOMEM, "out of memory");
    st = sim_setup(sm, m, s, err);
    if (st != CB_OK) {
        free(sm);
        return st;
    }
    const cb_point *q = &r->start;
    /* the load orifice that passes the quasi-static Q2 at p2 (turbulent) */
    sm->load_area = q->q2 / sqrt(2.0 * q->p2 / (sm->rho * sm->load_xi));
    if (s->form == CB_SIMULATE_P1_Q1 && sm->held[2])
        sm->hold[2] = q->p2;

    const int n = sm->n;
    double *y0 = calloc((size_t)n, sizeof *y0), *y1 = calloc((size_t)n, sizeof *y1);
    double *ystart = calloc((size_t)n, sizeof *ystart), *dy = calloc((size_t)n, sizeof *dy);
    sim_run run;
    memset(&run, 0, sizeof run);
    if (!y0 || !y1 || !ystart || !dy) {
        st = cb_error_set(err, CB_ERR_NOMEM, "out of memory");
        goto done;
    }
    sm->w_floor = 0.02 * q->omega;
    /* without throttling the valves pass the peak kinematic flow at a drop
     * of 0.01 bar (a linear conductance: a flow needs a drop) */
    for (int ch = 0; ch < 2; ch++)
        sm->g_lossless[ch] = sm->area[ch] * sm->drho_max * q->omega / (0.01 * CB_BAR);
    st = run_create(&run, sm, q->omega, err);
    if (st != CB_OK)
        goto done;

    /* start: lines and speed of the quasi-static point, every chamber at
     * the pressure of the port it is open to */
    y0[sm->ip1] = q->p1;
    y0[sm->ip2] = sm->held[2] ? sm->hold[2] : q->p2;
    y0[sm->ip3] = s->p3;
    {
        const double w2 = q->omega * q->omega - 2.0 * e_mean / sm->inertia;
        y0[sm->iw] = w2 > 0.25 * q->omega * q->omega ? sqrt(w2) : 0.5 * q->omega;
    }
    for (int i = 0; i < sm->np; i++)
        for (int ch = 0; ch < 2; ch++) {
            int port;
            double a, dh, xi;
            sim_valve_at(sm, ch, fmod(sm->phase[i], sm->period), &port, &a, &dh, &xi);
            y0[(ch == CB_HEAD ? sm->ih : sm->ifo) + i] = y0[sm->ip1 + port - 1];
        }

    shoot sh;
    memset(&sh, 0, sizeof sh);
    sh.run = &run;
    sh.sm = sm;
    sh.y0 = y0;
    sh.y1 = y1;
    sh.span = sm->shift;
    const double pscale = fmax(fmax(q->p1, q->p2), CB_BAR);
    const int line_idx[3] = {sm->ip1, sm->ip2, sm->ip3};
    /* a P3 line whose supply resistance relaxes it within a hundredth of
     * the map (R3 V3 / K: 15 us on the reference, the map 9 ms) forgets
     * its start like a chamber: carried, not an unknown (one Jacobian
     * column fewer) */
    if (!sm->held[3]) {
        const double k3 = sm->line_k * (sm->k0 + sm->kslope * fmax(s->p3, 0.0));
        const double tau3 = s->p3_resistance * s->line_volume[2] / k3;
        sh.carry3 = tau3 < 0.01 * sh.span / q->omega;
    }
    for (int k = 0; k < 3; k++)
        if (!sm->held[k + 1] && !(k == 2 && sh.carry3)) {
            sh.idx[sh.nz] = line_idx[k];
            sh.scale[sh.nz++] = pscale;
        }
    sh.idx[sh.nz] = sm->iw;
    sh.scale[sh.nz++] = q->omega;
    if (s->form == CB_SIMULATE_Q1_P2 && !sm->held[2]) {
        sh.tune = 1;
        sh.target = 1;
        sh.target_value = s->p2;
    } else if (s->form == CB_SIMULATE_P1_Q1) {
        sh.tune = sm->held[2] ? 2 : 1;
        sh.target = 2;
        sh.target_value = s->q1;
    }
    if (sh.tune) {
        sh.idx[sh.nz] = -1;
        sh.scale[sh.nz++] = get_tunable(&sh);
    }
    /* the budget leaves one revolution for the record */
    const double budget = 2.0 * M_PI * (s->revolutions - 1);
    int conv = 0;
    st = newton(&sh, 0.2 * s->settle_tol, budget, &r->newton_iterations, &conv, err);
    if (st != CB_OK)
        goto done;

    /* the recorded span of the map; the periodic state repeats it (with
     * the pistons relabelled) over the revolution */
    const int tiles = (int)lround(2.0 * M_PI / sh.span);
    const int per_tile = s->samples / tiles > 0 ? s->samples / tiles : 1;
    st = alloc_series(r, per_tile * tiles, sm->np);
    if (st != CB_OK) {
        st = cb_error_set(err, CB_ERR_NOMEM, "out of memory");
        goto done;
    }
    for (int i = sm->iacc; i < n; i++)
        y0[i] = 0.0;
    if (sm->held[2])
        y0[sm->ip2] = sm->hold[2];
    memcpy(ystart, y0, (size_t)n * sizeof *ystart);
    sim_record rec = {r, 0.0, sh.span / per_tile, 0, per_tile, dy};
    st = integrate(&run, y0, 0.0, sh.span, &rec, err);
    if (st != CB_OK)
        goto done;
    tile_series(r, sm, per_tile, tiles, sh.span, y0[sm->iacc + SIM_ACC_TIME]);
    double change = 0.0;
    for (int j = 0; j < sh.nz; j++)
        if (sh.idx[j] >= 0)
            change = fmax(change, fabs(y0[sh.idx[j]] - ystart[sh.idx[j]]) / sh.scale[j]);
    r->cycle_change = change;
    r->settled = conv && change < s->settle_tol;
    r->floquet_multiplier = sh.multiplier;
    r->stable = sh.multiplier < 1.0;
    r->revolutions = run.angle / (2.0 * M_PI);
    r->steps = run.steps;
    r->rhs_calls = run.rhs_calls + run.rhs_full + run.rhs_hyd;
    fill_results(sm, r, ystart, y0, sh.span);
    if (!finite_results(r))
        st = cb_error_set(err, CB_ERR_NUMERIC, "simulate: a result is not finite");

done:
    run_free(&run);
    sim_teardown(sm);
    free(sm);
    free(y0);
    free(y1);
    free(ystart);
    free(dy);
    if (st != CB_OK) {
        cb_simulate_free(r);
    }
    return st;
}

/* ---------------------------------------------------------------------- */
/* A line node on its own                                                  */

typedef struct line_ctx {
    double k0, kslope, v, q_in, area, dh, xi, rho, nu, re_crit;
} line_ctx;

static int line_rhs(sunrealtype t, N_Vector y, N_Vector dy, void *ud)
{
    (void)t;
    const line_ctx *c = ud;
    const double p = NV_Ith_S(y, 0);
    const double q = cb_orifice_flow(p, c->area, c->dh, c->xi, c->rho, c->nu, c->re_crit);
    NV_Ith_S(dy, 0) = (c->k0 + c->kslope * fmax(p, 0.0)) / c->v * (c->q_in - q);
    return 0;
}

cb_status sim_line_response(const cb_fluid *fluid, double temp, double v,
                            double q_in, double area, double xi,
                            double re_crit, double p0, double duration,
                            int n, double *p, cb_error *err)
{
    if (!(v > 0.0) || !(area > 0.0) || !(xi > 0.0) || !(duration > 0.0) || n < 2)
        return cb_error_set(err, CB_ERR_RANGE, "line: volume, area, xi and duration must be > 0, n >= 2");
    line_ctx c = {fluid->p.bulk_modulus0_pa, fluid->p.bulk_modulus_slope, v, q_in, area,
                  sqrt(4.0 * area / M_PI), xi, cb_fluid_density(fluid, temp, 0.0),
                  cb_fluid_kinematic_viscosity(fluid, temp, 0.0), re_crit};
    SUNContext ctx = NULL;
    N_Vector y = NULL;
    SUNMatrix a = NULL;
    SUNLinearSolver ls = NULL;
    void *cv = NULL;
    cb_status st = CB_OK;
    int ok = SUNContext_Create(NULL, &ctx) == 0 && (y = N_VNew_Serial(1, ctx)) != NULL;
    if (ok) {
        NV_Ith_S(y, 0) = p0;
        ok = (cv = CVodeCreate(CV_BDF, ctx)) != NULL && CVodeInit(cv, line_rhs, 0.0, y) == CV_SUCCESS &&
             CVodeSStolerances(cv, 1e-9, 1e-3) == CV_SUCCESS && CVodeSetUserData(cv, &c) == CV_SUCCESS &&
             CVodeSetErrHandlerFn(cv, cv_silent, NULL) == CV_SUCCESS &&
             CVodeSetMaxNumSteps(cv, 100000) == CV_SUCCESS &&
             (a = SUNDenseMatrix(1, 1, ctx)) != NULL && (ls = SUNLinSol_Dense(y, a, ctx)) != NULL &&
             CVodeSetLinearSolver(cv, ls, a) == CV_SUCCESS;
    }
    if (!ok)
        st = cb_error_set(err, CB_ERR_NOMEM, "line: CVODE set-up failed");
    p[0] = p0;
    for (int k = 1; k < n && st == CB_OK; k++) {
        double tret;
        if (CVode(cv, duration * k / (n - 1), y, &tret, CV_NORMAL) < 0)
            st = cb_error_set(err, CB_ERR_NOT_CONVERGED, "line: the integration failed at %g s", tret);
        p[k] = NV_Ith_S(y, 0);
    }
    if (cv)
        CVodeFree(&cv);
    if (ls)
        SUNLinSolFree(ls);
    if (a)
        SUNMatDestroy(a);
    if (y)
        N_VDestroy(y);
    if (ctx)
        SUNContext_Free(&ctx);
    return st;
}
