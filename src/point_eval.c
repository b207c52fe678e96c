/* camboost: one pass of the operating-point solver over the lobe period at
 * a trial state (see src/point_impl.h): oil properties, leakage (eq. 12),
 * compression (eq. 13), the speed the known flow gives, and per angle and
 * piston the chamber drops (eqs. 7-8), the force balance with friction
 * (eqs. 6, 9-11), the torque, the rotor load and the bearing moment. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "camboost/compress.h"
#include "camboost/leakage.h"
#include "camboost/units.h"
#include "forces_impl.h"
#include "point_impl.h"

cb_status point_eval_init(point_eval *e, const cb_model *m, const cb_conditions *c)
{
    memset(e, 0, sizeof *e);
    e->step = malloc((size_t)m->steps * sizeof *e->step);
    if (!e->step)
        return CB_ERR_NOMEM;
    e->m = m;
    e->c = c;
    e->losses = c->losses;
    e->dir = c->reverse ? 1 : 0;
    e->sign = c->reverse ? -1.0 : 1.0;
    e->geom = m->geom;
    if (!(e->losses & CB_LOSS_INERTIA))
        e->geom.mass_kg = 0.0;
    const double tk = c->temp;
    e->rho = cb_fluid_density(&m->fluid, tk, c->p3);
    e->nu = cb_fluid_kinematic_viscosity(&m->fluid, tk, c->p3);
    e->mu = cb_fluid_dynamic_viscosity(&m->fluid, tk, c->p3);
    /* the ring leakage (eq. 12) at the same oil as every other sub-model:
     * the temperature of the conditions and p3 (docs/model.md §8.5) */
    e->nu_factor = cb_leak_ring(1.0, 1.0, e->nu, m->d.leak_exponent);
    e->p_cav = cb_fluid_cavitation_pressure(&m->fluid);
    if (e->losses & CB_LOSS_FRICTION) {
        e->frb = (point_friction){.family = &m->rb, .p_work = point_friction_work_load(&m->rb)};
        e->fpb = (point_friction){.family = &m->pb, .p_work = point_friction_work_load(&m->pb)};
        e->fp = (cb_piston_friction_prep){&m->rb_prep, &m->pb_prep, &m->rb, &m->pb,
                                          e->mu, m->d.rb_scale, m->d.pb_scale, CB_COF_MAX};
    }
    return CB_OK;
}

void point_eval_free(point_eval *e)
{
    free(e->step);
    e->step = NULL;
}

double point_ring(const point_eval *e, double alpha, double dp)
{
    return alpha * dp * e->nu_factor; /* = cb_leak_ring(alpha, dp, nu, x) */
}

/* Mean leakage of every path at the trial pressures (eq. 12) and the leak
 * terms of the P1 and P2 flow equations. */
static void leaks(point_eval *e)
{
    const cb_design *d = &e->m->d;
    cb_leak_paths l = {0.0, 0.0, 0.0};
    if (e->losses & CB_LOSS_LEAKAGE) {
        const cb_leak_rings r = {d->head_ring_alpha, d->foot_ring_alpha,
                                 d->dist_alpha_13, d->dist_alpha_23,
                                 d->dist_alpha_21, d->leak_exponent};
        cb_leak_paths_mean(&r, e->m->share, e->m->np, e->p, e->nu, &l);
    }
    e->q13 = l.q13;
    e->q23 = l.q23;
    e->q21 = l.q21;
    /* each path's flow is a volume at its first-named port (P1 for 1->3,
     * P2 for 2->3 and 2->1); where it arrives it has that mass at the
     * arrival port's density (ratios 1 with incompressible oil) */
    const double *r = e->rho_p;
    e->l1 = e->q13 - e->q21 * r[2] / r[1];
    e->l2 = e->q23 + e->q21;
    e->l3 = -(e->q13 * r[1] + e->q23 * r[2]) / r[3];
}

/* eq. 13: per switch into port k the dead volume changes by V dp/beta;
 * N_P N_L switches of each kind per revolution. Per unit |omega|. */
static void compression(point_eval *e)
{
    const cb_model *m = e->m;
    memset(e->comp, 0, sizeof e->comp);
    if (!(e->losses & CB_LOSS_COMPRESSIBILITY))
        return;
    for (int s = 0; s < 4; s++) {
        const cb_switch *w = &m->sw[e->dir][s];
        if (!w->weight)
            continue;
        e->comp[w->to] += m->np * point_switch_volume(e, w) / m->t->period;
    }
}

double point_switch_volume(const point_eval *e, const cb_switch *w)
{
    /* into a high port: the oil that brings the chamber up to it, as a
     * volume at that port (eq. 13 with the secant modulus) */
    if (w->to != 3)
        return cb_compress_volume(w->volume, e->p[w->to] - e->p[w->from], e->beta[w->to]);
    /* into P3: the chamber's oil expands from p_from and what it no longer
     * holds leaves, a volume at p3: V (rho_from / rho_3 - 1) out of the
     * machine. Mass is conserved switch by switch. */
    return -w->volume * (e->rho_p[w->from] / e->rho_p[3] - 1.0);
}

/* Drop from the port to the chamber for chamber inflow q. */
static double chamber_drop(const point_eval *e, int c, int k, double q)
{
    const cb_model *m = e->m;
    if (!(e->losses & CB_LOSS_THROTTLING) || q == 0.0)
        return 0.0;
    const double groove = e->rho * e->omega * fabs(e->omega) * m->groove_k[c][k];
    const double drill = cb_minor_loss_dp(q, m->drill_area[c], m->d.xi_drilling, e->rho);
    const double valve = cb_orifice_dp(q, m->area[c][k], m->dh[c][k], m->xi[c][k],
                                       e->rho, e->nu, m->d.critical_reynolds);
    return groove + drill + valve;
}

/* One lobe phase k of a pass: a piston there has the same chamber drops
 * and force balance whichever piston and block step it is (the groove
 * drops depend on the phase alone, model.c), so a pass evaluates each of
 * the n phases once and the N_P pistons read them. Fills e->step[k];
 * the per-phase extremes (filling pressures, P3 drop) are kept here. */
static void phase_eval(point_eval *e, int k, double *throttle)
{
    const cb_model *m = e->m;
    const cb_tables *t = m->t;
    const double area[2] = {t->area_annulus, t->area_foot};
    const double w = e->omega;
    point_step *s = &e->step[k];
    const cb_kin *kin = &t->kin[k];
    for (int c = 0; c < 2; c++) {
        const int port = m->port[c][k];
        const double q = area[c] * kin->drho * w;
        const double dp = chamber_drop(e, c, k, q);
        s->q[c] = q;
        s->pch[c] = e->p[port] - dp;
        throttle[port] += dp * q;
        if (q > 0.0) {
            e->min_fill = fmin(e->min_fill, s->pch[c]);
            e->min_fill_port[port] = fmin(e->min_fill_port[port], s->pch[c]);
            if (port == 3)
                e->max_drop3 = fmax(e->max_drop3, dp);
        }
    }
    cb_piston_forces *f = &s->f;
    const int friction = (e->losses & CB_LOSS_FRICTION) != 0;
    /* geometry checked at model build, states finite by construction; the
     * trusted force balance with the friction families prepared (e->fp:
     * each family's coefficient at the contact's Sommerfeld number and
     * load, scaled, capped at CB_COF_MAX) */
    const cb_status st = cb_piston_force_balance_step(&e->geom, &m->fstep[k], w, s->pch[CB_HEAD],
                                                      s->pch[CB_FOOT], e->p[3],
                                                      friction ? &e->fp : NULL, f);
    s->state = POINT_STEP_LOADED;
    if (st != CB_OK) {
        /* a lock with almost no net load is an unloaded piston at a load
         * reversal, not self-locking: like lift-off, it transmits nothing
         * at that angle */
        if (f->regime == CB_PISTON_LIFTOFF ||
            (f->regime == CB_PISTON_LOCKED && fabs(f->hydraulic_force_n) < CB_UNLOADED_LOCK_SHARE * e->load_scale)) {
            s->state = POINT_STEP_UNLOADED;
            memset(f, 0, sizeof *f);
        } else {
            s->state = POINT_STEP_LOCKED;
        }
    }
    s->qh = s->qf = 0.0;
    if (e->q_in[1] && (e->losses & CB_LOSS_LEAKAGE)) {
        /* instantaneous ring leakage (eq. 12), into the machine from the
         * higher-pressure side */
        const int hp = m->port[CB_HEAD][k], fp = m->port[CB_FOOT][k];
        s->qh = point_ring(e, m->d.head_ring_alpha, e->p[hp] - e->p[3]);
        s->qf = point_ring(e, m->d.foot_ring_alpha, e->p[fp] - e->p[hp]);
    }
}

void point_friction_track_pass(point_eval *e)
{
    point_friction_track_reset(&e->frb);
    point_friction_track_reset(&e->fpb);
    if (!(e->losses & CB_LOSS_FRICTION))
        return;
    /* what the balance asked of the curves at each phase: the converged
     * loads and speeds */
    for (int k = 0; k < e->m->steps; k++) {
        const point_step *s = &e->step[k];
        if (s->state != POINT_STEP_LOADED)
            continue;
        const cb_piston_forces *f = &s->f;
        point_friction_track(&e->frb, cb_friction_sommerfeld(e->mu, f->speed_rb_ms, f->pstar_rb_pa),
                             f->pstar_rb_pa);
        point_friction_track(&e->fpb, cb_friction_sommerfeld(e->mu, f->speed_pb_ms, f->pstar_pbh_pa),
                             f->pstar_pbh_pa);
        point_friction_track(&e->fpb, cb_friction_sommerfeld(e->mu, f->speed_pb_ms, f->pstar_pbf_pa),
                             f->pstar_pbf_pa);
    }
}

/* One pass over the lobe period at the current state. Returns 0 on a
 * locked piston (e->why set). */
static int sweep(point_eval *e)
{
    const cb_model *m = e->m;
    const cb_tables *t = m->t;
    const int n = m->steps, np = m->np;
    const double w = e->omega;
    double torque = 0.0, rb = 0.0, pb = 0.0, fr_sum = 0.0;
    double throttle[4] = {0};
    e->min_fill = INFINITY;
    for (int k = 0; k < 4; k++)
        e->min_fill_port[k] = INFINITY;
    e->max_drop3 = 0.0;
    e->liftoff = 0;
    e->locked = 0;
    e->sweeps++;
    for (int k = 1; k <= 3; k++)
        if (e->q_in[k])
            memset(e->q_in[k], 0, (size_t)n * sizeof *e->q_in[k]);
    for (int k = 0; k < n; k++)
        phase_eval(e, k, throttle);
    /* every phase is visited by each of the N_P pistons once a period */
    for (int k = 1; k <= 3; k++)
        throttle[k] *= np;
    for (int j = 0; j < n; j++) {
        double load_x = 0.0, load_y = 0.0;
        for (int i = 0; i < np; i++) {
            const int k = cb_tables_index(t, i, j);
            const point_step *s = &e->step[k];
            if (s->state == POINT_STEP_LOCKED) {
                e->locked = 1;
                e->locked_step = k;
                snprintf(e->why, sizeof e->why,
                         "piston %d self-locks at %.1f deg (pressure angle + friction too large; chambers %.0f / %.0f bar)",
                         i + 1, k * t->dpsi * 180.0 / M_PI, s->pch[0] / CB_BAR, s->pch[1] / CB_BAR);
                return 0;
            }
            e->liftoff += s->state == POINT_STEP_UNLOADED;
            const cb_piston_forces *f = &s->f;
            torque += f->torque_nm;
            rb += f->power_rb_w;
            pb += f->power_pb_w;
            /* rotor load in the block frame (piston axis at 2 pi i / N_P) */
            const double ca = m->axis_cos[i], sa = m->axis_sin[i];
            load_x += f->force_radial_n * ca - f->force_tangential_n * sa;
            load_y += f->force_radial_n * sa + f->force_tangential_n * ca;
            if (e->q_in[1]) {
                const int hp = m->port[CB_HEAD][k], fp = m->port[CB_FOOT][k];
                e->q_in[hp][j] += s->q[CB_HEAD];
                e->q_in[fp][j] += s->q[CB_FOOT];
                if (e->losses & CB_LOSS_LEAKAGE) {
                    /* a volume at its path's first-named port (see
                     * leaks()), the same mass where it arrives */
                    const double *rp = e->rho_p;
                    const int ref = fp == 3 ? hp : hp == 3 ? fp : 2;
                    e->q_in[hp][j] += s->qh;
                    e->q_in[3][j] -= s->qh * rp[hp] / rp[3];
                    e->q_in[fp][j] += s->qf * rp[ref] / rp[fp];
                    e->q_in[hp][j] -= s->qf * rp[ref] / rp[hp];
                }
            }
            if (e->rec) {
                cb_point_angles *r = e->rec;
                for (int jr = j; jr < r->steps; jr += n) {
                    const int o = jr * np + i;
                    r->p_head[o] = s->pch[0];
                    r->p_foot[o] = s->pch[1];
                    r->r_cam[o] = f->r_cam_n;
                    r->r_pbh[o] = f->r_pbh_n;
                    r->r_pbf[o] = f->r_pbf_n;
                    r->cof_rb[o] = f->cof_rb;
                    r->cof_pb[o] = 0.5 * (f->cof_pbh + f->cof_pbf);
                    r->torque[o] = f->torque_nm;
                }
            }
        }
        fr_sum += sqrt(load_x * load_x + load_y * load_y); /* kN scale: no overflow */
    }
    e->torque = torque / n;
    e->fric_rb = rb / n;
    e->fric_pb = pb / n;
    for (int k = 1; k <= 3; k++)
        e->throttle[k] = throttle[k] / n;
    e->fr_mean = fr_sum / n;
    /* distributor axial force, fig. 5 */
    e->fa = 0.0;
    for (int k = 1; k <= 3; k++)
        e->fa += e->p[k] * m->d.port[k - 1].distributor_area;
    e->fa = fmax(0.0, e->fa);
    e->bearing_moment = 0.0;
    if ((e->losses & CB_LOSS_BEARING) && w != 0.0) {
        cb_bearing_moment bm;
        if (cb_bearing_moment_eval(&m->bearing, e->fr_mean, e->fa, w / CB_RPM,
                                   e->nu, &bm, NULL) == CB_OK)
            e->bearing_moment = bm.total_nm;
    }
    return 1;
}

/* The known flow fixes omega at the trial pressures. Returns 0 when the
 * feed cannot turn the machine (leakage takes it all). */
static int speed_from_flow(point_eval *e)
{
    const cb_model *m = e->m;
    const cb_conditions *c = e->c;
    const int port = (c->form == CB_FORM_P1_Q1 || c->form == CB_FORM_Q1_P2) ? 1 : 2;
    const double known = port == 1 ? c->q1 : c->q2;
    /* into the machine: the feeding port's flow enters, the delivering
     * port's leaves. Forward P1 feeds; reverse P2 feeds. */
    const int feeding = (port == 1) != (e->dir == 1);
    const double q_in = feeding ? known : -known;
    const double l = port == 1 ? e->l1 : e->l2;
    const double k = m->k_port[port - 1] + e->sign * e->comp[port];
    if (k == 0.0)
        return 0;
    e->omega = (q_in - l) / k;
    return e->omega * e->sign > 0.0;
}

/* The trial state's port pressures: the known ones and x for the unknown. */
static void set_unknown(point_eval *e, double x)
{
    const cb_conditions *c = e->c;
    e->p[3] = c->p3;
    switch (c->form) {
    case CB_FORM_P1_Q1: /* p1 known: the unknown is p2 */
    case CB_FORM_Q2_P1:
        e->p[1] = c->p1;
        e->p[2] = x;
        break;
    default:            /* p2 known: the unknown is p1 */
        e->p[1] = x;
        e->p[2] = c->p2;
        break;
    }
}

/* Secant bulk moduli from p3 to each port pressure (eq. 13 at the trial
 * pressures); P3's switches use the mean of the two stages'. */
static void fluid_at(point_eval *e)
{
    const cb_model *m = e->m;
    const double tk = e->c->temp;
    for (int k = 1; k <= 2; k++)
        e->beta[k] = cb_fluid_secant_bulk_modulus(&m->fluid, tk, e->p[3], e->p[k]);
    e->beta[3] = 0.5 * (e->beta[1] + e->beta[2]);
    /* densities at the port pressures for the mass balance; with the
     * compressibility off the oil is incompressible (all at p3's) */
    const int comp = (e->losses & CB_LOSS_COMPRESSIBILITY) != 0;
    for (int k = 1; k <= 3; k++)
        e->rho_p[k] = comp ? cb_fluid_density(&m->fluid, tk, e->p[k]) : e->rho;
}

double point_residual(point_eval *e, double x, point_residual_flags *o)
{
    set_unknown(e, x);
    e->load_scale = fmax(fabs(e->p[1] - e->p[3]), fabs(e->p[2] - e->p[3])) * e->m->t->area_annulus;
    fluid_at(e);
    leaks(e);
    compression(e);
    o->no_speed = o->locked = 0;
    if (!speed_from_flow(e)) {
        o->no_speed = 1;
        return 0.0;
    }
    if (!sweep(e)) {
        o->locked = 1;
        return 0.0;
    }
    return e->sign * e->torque - e->bearing_moment;
}
