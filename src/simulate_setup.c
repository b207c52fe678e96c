/* camboost: set-up of the chamber-resolved model (simulate_impl.h): the
 * valve openings over each stroke, the oil, friction and leakage constants
 * at the operating temperature, the rotor inertia and the state layout. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "camboost/distributor.h"
#include "camboost/fluid.h"
#include "camboost/leakage.h"
#include "camboost/units.h"
#include "simulate_impl.h"
#include "valve_timing.h"

static double wrap(double x, double period)
{
    double r = fmod(x, period);
    return r < 0.0 ? r + period : r;
}

/* The opening of one chamber over one stroke span (0 outward, 1 inward):
 * the valve-plate timing the quasi-static model uses (valve_timing.h),
 * tabulated. */
static void fill_valve(sim_valve *v, const cb_model *m, int chamber, int stroke, double span,
                       double out_span)
{
    const cb_design *d = &m->d;
    const double r = 0.5 * (chamber == CB_HEAD ? d->head_orifice_diameter : d->foot_orifice_diameter);
    const double full = M_PI * r * r + d->notch_area;
    v->span = span;
    for (int k = 0; k < SIM_VALVE_NODES; k++) {
        const double u = span * k / (SIM_VALVE_NODES - 1);
        double a, per;
        cb_valve_geometry(d, m->t->period, out_span, chamber, stroke, u, &v->port[k], &a, &per);
        v->area[k] = a;
        v->dh[k] = cb_hydraulic_diameter(a, per);
        v->xi[k] = d->xi_interface * (1.0 + d->xi_interface_closing * fmax(0.0, 1.0 - a / full));
    }
}

void sim_valve_at(const sim_model *sm, int c, double psi, int *port,
                  double *area, double *dh, double *xi)
{
    double u = wrap(psi - sm->psi0, sm->period);
    const sim_valve *v;
    if (u < sm->out_span) {
        v = &sm->valve[c][0];
    } else {
        v = &sm->valve[c][1];
        u -= sm->out_span;
    }
    double x = u / v->span * (SIM_VALVE_NODES - 1);
    int k = (int)x;
    if (k >= SIM_VALVE_NODES - 1)
        k = SIM_VALVE_NODES - 2;
    if (k < 0)
        k = 0;
    double f = x - k;
    if (v->port[k + 1] != v->port[k])
        f = 0.0; /* a switch at node k + 1 */
    *port = v->port[k];
    *area = v->area[k] + f * (v->area[k + 1] - v->area[k]);
    *dh = v->dh[k] + f * (v->dh[k + 1] - v->dh[k]);
    *xi = v->xi[k] + f * (v->xi[k + 1] - v->xi[k]);
}

/* Friction coefficient of a loaded contact, capped at the boundary ceiling
 * like the quasi-static model's (point.c): an almost unloaded contact stays
 * unloaded instead of skidding. */
#define SIM_COF_MAX 0.5

static double cof(void *ctx, double speed, double load)
{
    const sim_friction *f = ctx;
    const double s = cb_friction_sommerfeld(f->mu, speed, load);
    return fmin(SIM_COF_MAX, f->scale * cb_friction_family_eval(f->family, s, load));
}

double cb_simulate_inertia_estimate(const cb_model *m)
{
    const cb_design *d = cb_model_design(m);
    const double steel = 7850.0; /* kg/m3 */
    const double r = d->guide_head_radius, len = 2.0 * d->head_diameter;
    const double block = 0.5 * steel * M_PI * r * r * len * r * r;
    const double rho_mean = d->base_radius + 0.5 * d->stroke;
    return block + d->pistons * d->piston_mass * rho_mean * rho_mean;
}

cb_status sim_setup(sim_model *sm, const cb_model *m,
                    const cb_simulate_settings *s, cb_error *err)
{
    memset(sm, 0, sizeof *sm);
    const cb_design *d = &m->d;
    const cb_tables *t = m->t;
    sm->m = m;
    sm->s = *s;
    sm->np = d->pistons;
    sm->nl = d->lobes;
    if (sm->np > SIM_MAX_PISTONS)
        return cb_error_set(err, CB_ERR_RANGE,
                            "[machine] pistons = %d: the dynamic model takes at most %d",
                            sm->np, SIM_MAX_PISTONS);
    sm->period = t->period;
    for (int i = 0; i < sm->np; i++)
        sm->phase[i] = 2.0 * M_PI * i / sm->np;
    sm->law = cb_cam_law_by_id(d->cam_law);
    if (!sm->law)
        return cb_error_set(err, CB_ERR_INPUT, "unknown cam law %d", (int)d->cam_law);
    cb_status st = sm->law->init(d, &sm->law_state, err);
    if (st != CB_OK)
        return st;

    /* valve timing: the quasi-static model's (model.c valve_at) */
    sm->psi0 = wrap(m->psi_idc - d->timing_advance, sm->period);
    sm->out_span = wrap(m->psi_odc - m->psi_idc, sm->period);
    const double in_span = sm->period - sm->out_span;
    for (int c = 0; c < 2; c++) {
        fill_valve(&sm->valve[c][0], m, c, 0, sm->out_span, sm->out_span);
        fill_valve(&sm->valve[c][1], m, c, 1, in_span, sm->out_span);
    }

    sm->area[CB_HEAD] = t->area_annulus;
    sm->area[CB_FOOT] = t->area_foot;
    sm->area_head = t->area_head;
    sm->area_drill[CB_HEAD] = m->drill_area[CB_HEAD];
    sm->area_drill[CB_FOOT] = m->drill_area[CB_FOOT];
    sm->xi_drill = d->xi_drilling;
    sm->v0[CB_HEAD] = d->head_dead_volume;
    sm->v0[CB_FOOT] = d->foot_dead_volume;
    sm->base = d->base_radius;

    /* the oil at the operating point, as the quasi-static model takes it:
     * density, viscosity and friction viscosity at p3; leakage at the
     * viscosity the quasi-static model's eq. 12 uses (0 bar) */
    const cb_fluid *fl = &m->fluid;
    const double tk = s->temp;
    sm->rho = cb_fluid_density(fl, tk, s->p3);
    sm->nu = cb_fluid_kinematic_viscosity(fl, tk, s->p3);
    sm->mu = cb_fluid_dynamic_viscosity(fl, tk, s->p3);
    /* eq. 12 at the viscosity every other sub-model uses (temperature and
     * p3), as the quasi-static model */
    sm->leak_nu = cb_leak_ring(1.0, 1.0, sm->nu, d->leak_exponent);
    sm->p_cav = cb_fluid_cavitation_pressure(fl);
    sm->re_crit = d->critical_reynolds;
    sm->k0 = s->bulk_scale * fl->p.bulk_modulus0_pa;
    sm->kslope = s->bulk_scale * fl->p.bulk_modulus_slope;
    sm->line_k = s->line_stiffness;

    const unsigned losses = s->losses;
    sm->throttling = (losses & CB_LOSS_THROTTLING) != 0;
    sm->friction = (losses & CB_LOSS_FRICTION) != 0;
    sm->leakage = (losses & CB_LOSS_LEAKAGE) != 0;
    sm->bearing = (losses & CB_LOSS_BEARING) != 0;
    for (int c = 0; c < 2; c++) {
        const double r = 0.5 * (c == CB_HEAD ? d->head_orifice_diameter : d->foot_orifice_diameter);
        sm->area_full[c] = M_PI * r * r + d->notch_area;
    }
    sm->drho_max = 0.0;
    for (int k = 0; k < 3600; k++) {
        double kin[3];
        sm->law->eval(d, sm->law_state, sm->period * k / 3600.0, kin);
        sm->drho_max = fmax(sm->drho_max, fabs(kin[1]));
    }
    sm->load_xi = 1.0 / (s->load_cd * s->load_cd);
    sm->inertia = s->inertia > 0.0 ? s->inertia : cb_simulate_inertia_estimate(m);
    sm->geom = m->geom;
    if (!(losses & CB_LOSS_INERTIA))
        sm->geom.mass_kg = 0.0;
    sm->frb = (sim_friction){&m->rb, sm->mu, d->rb_scale};
    sm->fpb = (sim_friction){&m->pb, sm->mu, d->pb_scale};
    /* one fixed-point pass on cof(load), as the quasi-static model */
    sm->fr = (cb_piston_friction){cof, cof, &sm->frb, &sm->fpb, 1};
    if (sm->leakage) {
        sm->alpha_head = d->head_ring_alpha * sm->leak_nu;
        sm->alpha_foot = d->foot_ring_alpha * sm->leak_nu;
        sm->alpha13 = d->dist_alpha_13 * sm->leak_nu;
        sm->alpha23 = d->dist_alpha_23 * sm->leak_nu;
        sm->alpha21 = d->dist_alpha_21 * sm->leak_nu;
    }

    sm->held[1] = s->form == CB_SIMULATE_P1_Q1;
    sm->hold[1] = s->p1;
    sm->held[2] = s->load == CB_SIMULATE_LOAD_PRESSURE;
    sm->hold[2] = s->p2;
    sm->held[3] = !(s->p3_resistance > 0.0);
    sm->hold[3] = s->p3;

    /* the pistons' symmetry and the groove drops it needs */
    sm->shift = sm->period;
    for (int i = 0; i < sm->np; i++)
        sm->perm[i] = i;
    /* the shortest shift period / k (k = N_P down to 2) after which the
     * pistons' lobe phases are a relabelling of themselves */
    int ok = 0;
    double delta = sm->period;
    for (int k = sm->np; k >= 2 && !ok; k--) {
        delta = sm->period / k;
        int used[SIM_MAX_PISTONS] = {0};
        ok = 1;
        for (int i = 0; i < sm->np && ok; i++) {
            const double want = wrap(sm->phase[i] + delta, sm->period);
            int found = -1;
            for (int j = 0; j < sm->np && found < 0; j++) {
                double dd = fabs(wrap(sm->phase[j], sm->period) - want);
                dd = fmin(dd, sm->period - dd);
                if (dd < 1e-9 && !used[j])
                    found = j;
            }
            ok = found >= 0;
            if (ok) {
                used[found] = 1;
                sm->perm[i] = found;
            }
        }
    }
    if (sm->np > 1) {
        if (ok) {
            sm->shift = delta;
            const int n = t->steps;
            for (int c = 0; c < 2; c++) {
                sm->groove_sym[c] = calloc((size_t)n, sizeof *sm->groove_sym[c]);
                int *count = calloc((size_t)n, sizeof *count);
                if (!sm->groove_sym[c] || !count) {
                    free(count);
                    return cb_error_set(err, CB_ERR_NOMEM, "out of memory");
                }
                for (int j = 0; j < n; j++)
                    for (int i = 0; i < sm->np; i++) {
                        const int k = cb_tables_index(t, i, j);
                        sm->groove_sym[c][k] += m->groove_drop[c][j * sm->np + i];
                        count[k]++;
                    }
                for (int k = 0; k < n; k++)
                    if (count[k])
                        sm->groove_sym[c][k] /= count[k];
                free(count);
            }
        } else {
            for (int i = 0; i < sm->np; i++)
                sm->perm[i] = i;
        }
    }

    sm->ih = 0;
    sm->ifo = sm->np;
    sm->ip1 = 2 * sm->np;
    sm->ip2 = sm->ip1 + 1;
    sm->ip3 = sm->ip1 + 2;
    sm->iw = sm->ip1 + 3;
    sm->nphys = sm->iw + 1;
    sm->iacc = sm->nphys;
    sm->n = sm->nphys + SIM_ACC_COUNT;
    return CB_OK;
}

void sim_teardown(sim_model *sm)
{
    if (sm->law && sm->law_state)
        sm->law->free(sm->law_state);
    sm->law_state = NULL;
    for (int c = 0; c < 2; c++) {
        free(sm->groove_sym[c]);
        sm->groove_sym[c] = NULL;
    }
}

static int cmp_double(const void *a, const void *b)
{
    const double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* The valve switch angles of the block within a lobe period, sorted: the
 * dead-centre switches of every piston, where the open port changes and
 * the edges of every closed (trapped) phase (the restart points of the
 * periodic-state driver, simulate.c run_create, and of the transients). */
int sim_switch_angles(const sim_model *sm, double *brk)
{
    double edge[4 * SIM_VALVE_EDGES];
    int ne = 0;
    edge[ne++] = 0.0;
    edge[ne++] = sm->out_span;
    for (int c = 0; c < 2; c++)
        for (int e = 0; e < 2; e++) {
            const sim_valve *v = &sm->valve[c][e];
            for (int k = 0; k + 1 < SIM_VALVE_NODES && ne < 4 * SIM_VALVE_EDGES; k++)
                if (v->port[k] != v->port[k + 1] && k + 2 < SIM_VALVE_NODES)
                    edge[ne++] = e * sm->out_span + v->span * (k + 1) / (SIM_VALVE_NODES - 1);
                else if ((v->area[k] > 0.0) != (v->area[k + 1] > 0.0))
                    edge[ne++] = e * sm->out_span +
                                 v->span * (v->area[k] > 0.0 ? k : k + 1) / (SIM_VALVE_NODES - 1);
        }
    int nb = 0;
    for (int i = 0; i < sm->np; i++)
        for (int e = 0; e < ne; e++) {
            double th = fmod(sm->psi0 + edge[e] - sm->phase[i], sm->period);
            if (th < 0.0)
                th += sm->period;
            brk[nb++] = th;
        }
    qsort(brk, (size_t)nb, sizeof *brk, cmp_double);
    int u = 0;
    for (int i = 0; i < nb; i++)
        if (u == 0 || brk[i] - brk[u - 1] > 1e-9)
            brk[u++] = brk[i];
    return u;
}
