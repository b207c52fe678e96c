/* camboost: right-hand side of the chamber-resolved model, d/dt of the
 * state at block angle theta divided by `wd` (omega: d/dtheta for the
 * periodic state; 1: d/dt for the transients) (simulate_impl.h; the
 * equations are in camboost/simulate.h).
 *
 * Energy bookkeeping (what the accumulators integrate, and why it closes).
 * Multiply every node's continuity equation V/K dp/dt = sum Q_in - dV/dt
 * by its pressure and add them: each internal passage carrying q from a
 * node at p_a to one at p_b contributes -(p_a - p_b) q (its throttling or
 * leakage power), the boundary flows their p Q, and the moving walls
 * -sum_i F_i rho'_i omega (chambers and the case: F = p_h A_a + p_f A_f -
 * p_3 A_h). The force balance turns F rho' omega into T omega + P_rb +
 * P_pb + m rho' omega^3 (rho'' + rho), and the rotor equation sum T omega
 * into d(J omega^2/2)/dt + M |omega|. Hence
 *   p1 Q1 + p3s Q3s - p2 Q_load = throttling + supply + leakage + friction
 *       + bearing + sum p V/K dp/dt + kinetic,
 * every term integrated from its own expression. */
#include <math.h>
#include <string.h>

#include "camboost/distributor.h"
#include "camboost/units.h"
#include "forces_impl.h"
#include "simulate_impl.h"

static inline double wrap(double x, double period)
{
    double r = fmod(x, period);
    return r < 0.0 ? r + period : r;
}

/* width of the cavitation knee of the modulus, Pa */
#define SIM_CAV_WIDTH 0.1e5

double sim_chamber_modulus(const sim_model *sm, double p)
{
    const double k = sm->k0 + sm->kslope * fmax(p, sm->p_cav);
    const double x = (p - sm->p_cav) / SIM_CAV_WIDTH - 3.0;
    return x > 18.0 ? k : k * 0.5 * (1.0 + tanh(x));
}

static inline double line_modulus(const sim_model *sm, double p)
{
    return sm->line_k * (sm->k0 + sm->kslope * fmax(p, 0.0));
}

/* groove drop coefficient of chamber c of piston i at block phase theta
 * (per unit rho omega |omega|), from the quasi-static table on the lobe
 * grid, interpolated between nodes on the same port */
static double groove_coefficient(const sim_model *sm, int c, int i, int port,
                                 double phase, double psi)
{
    const cb_model *m = sm->m;
    const cb_tables *t = m->t;
    const int n = t->steps;
    if (sm->groove_sym[c]) {
        /* per lobe phase of the piston, on the same port */
        const double x = psi / t->dpsi;
        int k0 = (int)x;
        if (k0 >= n)
            k0 = n - 1;
        const int k1 = (k0 + 1) % n;
        const double f = x - k0;
        const int on0 = m->port[c][k0] == port, on1 = m->port[c][k1] == port;
        const double g0 = sm->groove_sym[c][k0], g1 = sm->groove_sym[c][k1];
        return on0 && on1 ? g0 + f * (g1 - g0) : on0 ? g0 : on1 ? g1 : 0.0;
    }
    const double x = phase / t->dpsi;
    int j0 = (int)x;
    if (j0 >= n)
        j0 = n - 1;
    const int j1 = (j0 + 1) % n;
    const double f = x - j0;
    const int k0 = cb_tables_index(t, i, j0), k1 = cb_tables_index(t, i, j1);
    const double g0 = m->groove_drop[c][j0 * sm->np + i];
    const double g1 = m->groove_drop[c][j1 * sm->np + i];
    const int on0 = m->port[c][k0] == port, on1 = m->port[c][k1] == port;
    if (on0 && on1)
        return g0 + f * (g1 - g0);
    if (on0)
        return g0;
    if (on1)
        return g1;
    return 0.0;
}

/* The right-hand side; without `mech` the hydraulic rows only (chambers
 * and lines: no force balance, friction or bearing; dy[iw] = 0). */
static int rhs_eval(const sim_model *sm, double theta, const double *y, double *dy,
                    double *acc, sim_out *out, int mech)
{
    const double w = y[sm->iw];
    if (!(w > sm->w_floor) || !isfinite(w))
        return 1; /* a trial state of the corrector, or a stall */
    return sim_rhs_core(sm, theta, y, w, mech, dy, acc, out);
}

int sim_rhs_core(const sim_model *sm, double theta, const double *y, double wd, int mech,
                 double *dy, double *acc, sim_out *out)
{
    const double w = y[sm->iw];
    const int np = sm->np;
    const double p1 = y[sm->ip1], p2 = y[sm->ip2], p3 = y[sm->ip3];
    const double pport[4] = {0.0, p1, p2, p3};
    double qport[4] = {0.0, 0.0, 0.0, 0.0};
    double thr[4] = {0.0, 0.0, 0.0, 0.0};
    double qcase = 0.0, torque = 0.0, prb = 0.0, ppb = 0.0, pkin = 0.0;
    double lx = 0.0, ly = 0.0, leak = 0.0, comp_ch = 0.0;
    const double gscale = sm->rho * w * fabs(w);
    const double block_phase = wrap(theta, sm->period);
    const cb_design *d = &sm->m->d;

    for (int i = 0; i < np; i++) {
        const double psi = wrap(theta + sm->phase[i], sm->period);
        double kin[3];
        sm->law->eval(d, sm->law_state, psi, kin);
        const double lift = kin[0] - sm->base;
        const double pc[2] = {y[sm->ih + i], y[sm->ifo + i]};
        double q[2], vol[2], dv[2];
        for (int c = 0; c < 2; c++) {
            vol[c] = fmax(sm->v0[c] + sm->area[c] * lift, 0.05 * sm->v0[c]);
            dv[c] = sm->area[c] * kin[1] * w;
            int port;
            double a, dh, xi;
            sim_valve_at(sm, c, psi, &port, &a, &dh, &xi);
            q[c] = 0.0;
            if (a > 0.0) {
                if (sm->throttling) {
                    const double pchan =
                        pport[port] - gscale * groove_coefficient(sm, c, i, port, block_phase, psi);
                    const double ra = a / sm->area_drill[c];
                    const double xe = xi + sm->xi_drill * ra * ra;
                    q[c] = cb_orifice_flow(pchan - pc[c], a, dh, xe, sm->rho, sm->nu, sm->re_crit);
                } else {
                    q[c] = sm->g_lossless[c] * a / sm->area_full[c] * (pport[port] - pc[c]);
                }
                qport[port] += q[c];
                thr[port] += (pport[port] - pc[c]) * q[c];
            } else {
                port = 0;
            }
            if (out) {
                out->q_valve[c][i] = q[c];
                out->port[c][i] = port;
                out->vol[c][i] = vol[c];
            }
        }
        /* rings: head chamber -> case, foot chamber -> head chamber */
        const double qh = sm->alpha_head * (pc[0] - p3);
        const double qf = sm->alpha_foot * (pc[1] - pc[0]);
        leak += qh * (pc[0] - p3) + qf * (pc[1] - pc[0]);
        const double net_h = q[0] - qh + qf - dv[0];
        const double net_f = q[1] - qf - dv[1];
        dy[sm->ih + i] = sim_chamber_modulus(sm, pc[0]) / vol[0] * net_h / wd;
        dy[sm->ifo + i] = sim_chamber_modulus(sm, pc[1]) / vol[1] * net_f / wd;
        comp_ch += pc[0] * net_h + pc[1] * net_f;
        /* the case (part of the P3 node) gives up what the pistons sweep */
        qcase += qh + sm->area_head * kin[1] * w;

        if (!mech)
            continue;
        const cb_piston_input in = {kin[0], kin[1], kin[2], w != 0.0 ? w : sm->w_rest, pc[0], pc[1], p3};
        cb_piston_forces f;
        if (cb_piston_force_balance_trusted(&sm->geom, &in, sm->friction ? &sm->fr : NULL,
                                            &f, NULL) != CB_OK) {
            /* lift-off, or locking with next to no load (a load reversal):
             * the piston transmits nothing at this instant (as the
             * quasi-static model); real locking under load stops the run */
            const double scale = fmax(fabs(p1 - p3), fabs(p2 - p3)) * sm->area[CB_HEAD];
            if (!(f.regime == CB_PISTON_LIFTOFF ||
                  (f.regime == CB_PISTON_LOCKED && fabs(f.hydraulic_force_n) < 0.02 * scale)))
                return -1;
            memset(&f, 0, sizeof f);
        }
        torque += f.torque_nm;
        prb += f.power_rb_w;
        ppb += f.power_pb_w;
        pkin += sm->geom.mass_kg * kin[1] * w * w * w * (kin[2] + kin[0]);
        const double ca = sm->m->axis_cos[i], sa = sm->m->axis_sin[i];
        lx += f.force_radial_n * ca - f.force_tangential_n * sa;
        ly += f.force_radial_n * sa + f.force_tangential_n * ca;
    }

    /* valve-face lands */
    const double q13 = sm->alpha13 * (p1 - p3);
    const double q23 = sm->alpha23 * (p2 - p3);
    const double q21 = sm->alpha21 * (p2 - p1);
    leak += q13 * (p1 - p3) + q23 * (p2 - p3) + q21 * (p2 - p1);

    /* bearing at the instantaneous loads (fig. 5 axial force) */
    double moment = 0.0;
    if (sm->bearing && mech) {
        double fa = 0.0;
        for (int k = 1; k <= 3; k++)
            fa += pport[k] * d->port[k - 1].distributor_area;
        cb_bearing_moment bm;
        if (cb_bearing_moment_eval(&sm->m->bearing, sqrt(lx * lx + ly * ly), fmax(0.0, fa),
                                   w / CB_RPM, sm->nu, &bm, NULL) == CB_OK)
            moment = bm.total_nm;
    }
    dy[sm->iw] = mech ? (torque - moment) / sm->inertia / wd : 0.0;

    /* lines: net inflow from the machine side, then the boundary */
    const double net1 = -qport[1] - q13 + q21;
    const double net2 = -qport[2] - q23 - q21;
    const double net3 = -qport[3] + q13 + q23 + qcase;
    const cb_simulate_settings *s = &sm->s;
    double qsrc1, qload, qsrc3, comp_line = 0.0, supply = 0.0, p3s;
    if (sm->held[1]) {
        qsrc1 = -net1;
        dy[sm->ip1] = 0.0;
    } else {
        qsrc1 = s->q1;
        const double r = qsrc1 + net1;
        dy[sm->ip1] = line_modulus(sm, p1) / s->line_volume[0] * r / wd;
        comp_line += p1 * r;
    }
    if (sm->held[2]) {
        qload = net2;
        dy[sm->ip2] = 0.0;
    } else {
        const double a = sm->load_area;
        qload = cb_orifice_flow(p2, a, sqrt(4.0 * a / M_PI), sm->load_xi, sm->rho, sm->nu,
                                sm->re_crit);
        const double r = net2 - qload;
        dy[sm->ip2] = line_modulus(sm, p2) / s->line_volume[1] * r / wd;
        comp_line += p2 * r;
    }
    if (sm->held[3]) {
        qsrc3 = -net3;
        p3s = p3;
        dy[sm->ip3] = 0.0;
    } else {
        p3s = sm->hold[3];
        qsrc3 = (p3s - p3) / s->p3_resistance;
        supply = (p3s - p3) * qsrc3;
        const double r = qsrc3 + net3;
        dy[sm->ip3] = line_modulus(sm, p3) / s->line_volume[2] * r / wd;
        comp_line += p3 * r;
    }

    const double iw = 1.0 / wd;
    if (acc) {
        acc[SIM_ACC_SRC1] = p1 * qsrc1 * iw;
        acc[SIM_ACC_SRC3] = p3s * qsrc3 * iw;
        acc[SIM_ACC_LOAD] = p2 * qload * iw;
        acc[SIM_ACC_THR1] = thr[1] * iw;
        acc[SIM_ACC_THR2] = thr[2] * iw;
        acc[SIM_ACC_THR3] = thr[3] * iw;
        acc[SIM_ACC_SUPPLY3] = supply * iw;
        acc[SIM_ACC_LEAK] = leak * iw;
        acc[SIM_ACC_RB] = prb * iw;
        acc[SIM_ACC_PB] = ppb * iw;
        acc[SIM_ACC_BEARING] = moment * w * iw;
        acc[SIM_ACC_COMP_CH] = comp_ch * iw;
        acc[SIM_ACC_COMP_LINE] = comp_line * iw;
        acc[SIM_ACC_KIN_PISTON] = pkin * iw;
        acc[SIM_ACC_P1] = p1 * iw;
        acc[SIM_ACC_P2] = p2 * iw;
        acc[SIM_ACC_P3] = p3 * iw;
        acc[SIM_ACC_Q1] = qsrc1 * iw;
        acc[SIM_ACC_QLOAD] = qload * iw;
        acc[SIM_ACC_Q3] = net3 * iw;
        acc[SIM_ACC_QPORT2] = net2 * iw;
        acc[SIM_ACC_TIME] = iw;
    }

    if (out) {
        out->q_port[0] = 0.0;
        out->q_port[1] = -net1; /* into the machine from P1 */
        out->q_port[2] = net2;  /* out of the machine into P2 */
        out->q_port[3] = net3;  /* out of the machine into P3 */
        out->q_case = qcase;
        out->q_src1 = qsrc1;
        out->q_src3 = qsrc3;
        out->q_load = qload;
        out->torque = torque;
        out->bearing_moment = moment;
    }
    return 0;
}

int sim_rhs(const sim_model *sm, double theta, const double *y, double *dy,
            double *acc, sim_out *out)
{
    return rhs_eval(sm, theta, y, dy, acc, out, 1);
}

int sim_rhs_hydraulic(const sim_model *sm, double theta, const double *y, double *dy)
{
    return rhs_eval(sm, theta, y, dy, NULL, NULL, 0);
}

int sim_rhs_means(const sim_model *sm, double theta, const double *y, double *dy, double *acc)
{
    return rhs_eval(sm, theta, y, dy, acc, NULL, 0);
}
