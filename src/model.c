/* camboost: the per-design model (everything independent of the operating
 * point), built once and shared read-only by every point solve. */
#include "camboost/camboost.h"
#include "forces_impl.h"
#include "model_impl.h"
#include "valve_timing.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* Relative margin of the bushing radius inside the roller radius. */
#define CB_PIN_INSIDE 1e-9
/* Round-off guard (in lobe periods) on the lobe a piston axis is over. */
#define CB_LOBE_ROUND 1e-9

static double wrap(double x, double period)
{
    double r = fmod(x, period);
    return r < 0.0 ? r + period : r;
}

void cb_model_free(cb_model *m)
{
    if (!m)
        return;
    for (int c = 0; c < 2; c++) {
        free(m->port[c]);
        free(m->area[c]);
        free(m->dh[c]);
        free(m->xi[c]);
        free(m->groove_drop[c]);
        free(m->groove_k[c]);
    }
    for (int r = 0; r < 2; r++)
        for (int s = 0; s < 4; s++) {
            free(m->sw[r][s].weight);
            free(m->sw[r][s].fraction);
        }
    free(m->fstep);
    cb_tables_free(m->t);
    free(m);
}

const cb_design *cb_model_design(const cb_model *m) { return &m->d; }
int cb_model_steps(const cb_model *m) { return m->steps; }

static cb_status setup_fluid(cb_model *m, cb_error *err)
{
    return cb_fluid_from_design(&m->fluid, &m->d, err);
}

static cb_status setup_friction(cb_model *m, cb_error *err)
{
    const cb_design *d = &m->d;
    if (d->rb_file[0]) {
        cb_status st = cb_friction_family_read_csv(d->rb_file, &m->rb, err);
        if (st != CB_OK)
            return st;
    } else {
        cb_friction_default_roller_bushing(&m->rb);
    }
    if (d->pb_file[0]) {
        cb_status st = cb_friction_family_read_csv(d->pb_file, &m->pb, err);
        if (st != CB_OK)
            return st;
    } else {
        cb_friction_default_piston_bore(&m->pb);
    }
    friction_prep_init(&m->rb_prep, &m->rb);
    friction_prep_init(&m->pb_prep, &m->pb);
    return CB_OK;
}

static cb_status setup_bearing(cb_model *m, cb_error *err)
{
    return cb_bearing_params_from_design(&m->bearing, &m->d, err);
}

static void setup_geometry(cb_model *m)
{
    const cb_design *d = &m->d;
    cb_piston_geometry *g = &m->geom;
    g->area_annulus_m2 = m->t->area_annulus;
    g->area_foot_m2 = m->t->area_foot;
    g->area_head_m2 = m->t->area_head;
    g->head_diameter_m = d->head_diameter;
    g->foot_diameter_m = d->foot_diameter;
    g->mass_kg = d->piston_mass;
    g->roller_radius_m = d->roller_radius;
    g->roller_length_m = d->roller_length;
    /* The forces model needs r_pin < r_r; a roller sliding in its cradle at
     * its own radius is the limit, kept CB_PIN_INSIDE (relative) inside:
     * far above round-off, far below any effect on the friction circle. */
    g->pin_radius_m = fmin(d->bushing_radius, d->roller_radius * (1.0 - CB_PIN_INSIDE));
    g->guide_head_radius_m = d->guide_head_radius;
    g->guide_foot_radius_m = d->guide_foot_radius;
    g->guide_head_length_m = d->guide_head_length;
    g->guide_foot_length_m = d->guide_foot_length;
}

static cb_status setup_grooves(cb_model *m, cb_error *err)
{
    const cb_design *d = &m->d;
    for (int p = 0; p < 3; p++) {
        const cb_port_network *n = &d->port[p];
        cb_groove *g = &m->groove[p];
        g->n_channels = (p == 2 ? 2 : 1) * d->lobes;
        g->inlet_position = fmod(n->inlet_position, g->n_channels);
        g->xi_port = n->xi_port;
        g->area_port = M_PI * n->port_diameter * n->port_diameter / 4.0;
        g->xi_segment = n->xi_groove_segment;
        g->area_groove = M_PI * n->groove_diameter * n->groove_diameter / 4.0;
        g->xi_channel = n->xi_channel;
        g->area_channel = M_PI * n->channel_diameter * n->channel_diameter / 4.0;
        cb_error e;
        if (cb_groove_check(g, &e) != CB_OK)
            return cb_error_set(err, CB_ERR_RANGE, "[port_p%d] %s", p + 1,
                                e.message);
    }
    return CB_OK;
}

/* Dead centres: the ramp laws put the inner one at psi = 0 and the outer one
 * half a lobe later; a tabulated profile has them where rho is extreme. */
static void find_dead_centres(cb_model *m)
{
    const cb_tables *t = m->t;
    if (m->d.cam_law != CB_CAM_TABLE) {
        m->psi_idc = 0.0;
        m->psi_odc = 0.5 * t->period;
        return;
    }
    int lo = 0, hi = 0;
    for (int k = 1; k < t->steps; k++) {
        if (t->kin[k].rho < t->kin[lo].rho)
            lo = k;
        if (t->kin[k].rho > t->kin[hi].rho)
            hi = k;
    }
    m->psi_idc = lo * t->dpsi;
    m->psi_odc = hi * t->dpsi;
}

/* Valve interface of one chamber at lobe phase psi: which port, and the
 * open area with its perimeter, from the valve-plate timing shared with the
 * dynamic model (valve_timing.h). With the default timing each track has
 * 2 N_L slots separated by lands centred on the dead centres; a land is the
 * orifice diameter plus `land_overlap` wide, so with zero overlap the
 * orifice starts to uncover the next port exactly at the dead centre. */
static void valve_at(const cb_model *m, int chamber, double psi, int *port,
                     double *area, double *perimeter)
{
    const double period = m->t->period;
    const double out_span = wrap(m->psi_odc - m->psi_idc, period);
    const double u0 = wrap(psi + m->d.timing_advance - m->psi_idc, period);
    const int outward = u0 < out_span;
    cb_valve_geometry(&m->d, period, out_span, chamber, outward ? 0 : 1,
                      outward ? u0 : u0 - out_span, port, area, perimeter);
}

static cb_status setup_valves(cb_model *m)
{
    const cb_design *d = &m->d;
    const int n = m->steps;
    for (int c = 0; c < 2; c++) {
        m->port[c] = malloc((size_t)n * sizeof *m->port[c]);
        m->area[c] = malloc((size_t)n * sizeof *m->area[c]);
        m->dh[c] = malloc((size_t)n * sizeof *m->dh[c]);
        m->xi[c] = malloc((size_t)n * sizeof *m->xi[c]);
        if (!m->port[c] || !m->area[c] || !m->dh[c] || !m->xi[c])
            return CB_ERR_NOMEM;
        const double r = 0.5 * (c == CB_HEAD ? d->head_orifice_diameter : d->foot_orifice_diameter);
        m->drill_area[c] = M_PI * r * r;
        m->area_full[c] = M_PI * r * r + d->notch_area;
        for (int k = 0; k < n; k++) {
            double area, per;
            valve_at(m, c, k * m->t->dpsi, &m->port[c][k], &area, &per);
            m->area[c][k] = area;
            m->dh[c][k] = cb_hydraulic_diameter(area, per);
            /* eq. 8: xi(theta) rises as the opening closes */
            m->xi[c][k] = d->xi_interface *
                          (1.0 + d->xi_interface_closing * fmax(0.0, 1.0 - area / m->area_full[c]));
        }
    }
    return CB_OK;
}

/* Groove drops per unit rho*omega|omega|, averaged over the N_L channel
 * positions a piston visits in one revolution (the lobe-period grid sees
 * each piston at one channel; the pattern shifts by one channel a lobe). */
static cb_status setup_groove_drops(cb_model *m)
{
    const cb_design *d = &m->d;
    const cb_tables *t = m->t;
    const int n = m->steps, np = m->np, nl = d->lobes;
    const double area[2] = {t->area_annulus, t->area_foot};
    double flow[3][CB_MODEL_SLOTS], drop[3][CB_MODEL_SLOTS];
    if (2 * nl > CB_MODEL_SLOTS)
        return CB_ERR_RANGE;
    for (int c = 0; c < 2; c++) {
        m->groove_drop[c] = calloc((size_t)n * np, sizeof *m->groove_drop[c]);
        if (!m->groove_drop[c])
            return CB_ERR_NOMEM;
    }
    for (int j = 0; j < n; j++) {
        const double theta = j * t->dpsi;
        for (int shift = 0; shift < nl; shift++) {
            memset(flow, 0, sizeof flow);
            int chan[CB_MODEL_SLOTS][2];
            for (int i = 0; i < np; i++) {
                const int k = cb_tables_index(t, i, j);
                const double axis = theta + 2.0 * M_PI * i / np;
                /* the lobe the piston axis is over; pistons sit on lobe
                 * boundaries exactly, so round-off must not drop them into
                 * the lobe before */
                const int lobe = ((int)floor(axis / t->period + CB_LOBE_ROUND) + shift) % nl;
                for (int c = 0; c < 2; c++) {
                    const int port = m->port[c][k];
                    const int ch = port == 3 ? 2 * lobe + c : lobe;
                    chan[i][c] = ch;
                    flow[port - 1][ch] += area[c] * t->kin[k].drho;
                }
            }
            for (int p = 0; p < 3; p++)
                cb_groove_drops(&m->groove[p], flow[p], 1.0, drop[p]);
            for (int i = 0; i < np; i++) {
                const int k = cb_tables_index(t, i, j);
                for (int c = 0; c < 2; c++)
                    m->groove_drop[c][j * np + i] +=
                        drop[m->port[c][k] - 1][chan[i][c]] / nl;
            }
        }
    }
    /* Per lobe phase. The machine is symmetric under a block rotation of
     * 2 pi / N_P that moves every piston to the next one's axis: the set of
     * lobe phases at block step j is the set at the step 2 pi / N_P later,
     * and every piston's lobe index moves by the same whole number of
     * lobes, which the average over the N_L channel shifts above takes out.
     * So the drop of piston i at step j depends on its phase k alone (the
     * N_P values of one k agree to ~1e-16 of the largest; checked by
     * tests/test_point.c on several piston/lobe numbers). */
    for (int c = 0; c < 2; c++) {
        m->groove_k[c] = calloc((size_t)n, sizeof *m->groove_k[c]);
        if (!m->groove_k[c])
            return CB_ERR_NOMEM;
        for (int j = 0; j < n; j++)
            for (int i = 0; i < np; i++)
                m->groove_k[c][cb_tables_index(t, i, j)] += m->groove_drop[c][j * np + i] / np;
    }
    return CB_OK;
}

static void setup_shares(cb_model *m)
{
    const cb_tables *t = m->t;
    const int n = m->steps;
    const double area[2] = {t->area_annulus, t->area_foot};
    memset(m->k_port, 0, sizeof m->k_port);
    memset(m->share, 0, sizeof m->share);
    for (int k = 0; k < n; k++) {
        m->share[m->port[CB_HEAD][k]][m->port[CB_FOOT][k]] += 1.0 / n;
        for (int c = 0; c < 2; c++)
            m->k_port[m->port[c][k] - 1] += m->np * area[c] * t->kin[k].drho / n;
    }
}

/* Commutation windows (eq. 13 in time). When a chamber enters a port, its
 * oil is brought to the port pressure by flow through the opening valve:
 * a relaxation dV/dtheta = k A(theta) (dV_total - V), the conductance
 * growing with the open area A. Then the exchanged share is
 * F(theta) = 1 - exp(-k I(theta)), I the integral of A since the switch,
 * normalised to 1 when the orifice is fully open (k I_end = ln 100: 99 % of
 * the compression done by then). The flow is largest early in the opening
 * and fades smoothly (no step at the end of the window), and the share per
 * grid step converges as the step shrinks. */
#define CB_SWITCH_DECADES 4.605170185988091 /* ln 100 */
/* The window ends where the orifice is this share of fully open (the
 * notch and the straight part of the slot then add nothing more). */
#define CB_SWITCH_OPEN 0.99

static cb_status setup_switches(cb_model *m)
{
    const cb_design *d = &m->d;
    const cb_tables *t = m->t;
    const int n = m->steps;
    const double swept[2] = {t->area_annulus * d->stroke, t->area_foot * d->stroke};
    const double v0[2] = {d->head_dead_volume, d->foot_dead_volume};
    int *order = malloc((size_t)n * sizeof *order);
    double *integral = malloc((size_t)n * sizeof *integral);
    if (!order || !integral) {
        free(order);
        free(integral);
        return CB_ERR_NOMEM;
    }
    cb_status st = CB_OK;
    for (int dir = 0; dir < 2 && st == CB_OK; dir++) {
        const int step = dir == 0 ? 1 : -1;
        int s = 0;
        for (int c = 0; c < 2 && st == CB_OK; c++) {
            for (int k = 0; k < n; k++) {
                const int prev = (k - step + n) % n;
                if (m->port[c][k] == m->port[c][prev])
                    continue;
                if (s >= 4) {
                    st = CB_ERR_RANGE;
                    break;
                }
                cb_switch *w = &m->sw[dir][s++];
                w->chamber = c;
                w->from = m->port[c][prev];
                w->to = m->port[c][k];
                /* the dead volume plus what the piston has swept there (V_0
                 * at the inner dead centre, V_D = V_0 + A h at the outer
                 * one): both chambers grow on the outward stroke */
                const double lift = t->kin[dir == 0 ? k : prev].rho - d->base_radius;
                const double frac = fmin(1.0, fmax(0.0, lift / d->stroke));
                w->volume = v0[c] + frac * swept[c];
                w->weight = calloc((size_t)n, sizeof *w->weight);
                w->fraction = calloc((size_t)n, sizeof *w->fraction);
                if (!w->weight || !w->fraction) {
                    st = CB_ERR_NOMEM;
                    break;
                }
                /* the window in time order, with the cumulative open area
                 * (trapezoid rule, in steps) at the end of each step */
                int count = 0;
                double acc = 0.0, a_prev = 0.0;
                for (int q = 0, kk = k; q < n; q++, kk = (kk + step + n) % n) {
                    if (m->port[c][kk] != w->to)
                        break;
                    acc += 0.5 * (a_prev + m->area[c][kk]);
                    a_prev = m->area[c][kk];
                    order[count] = kk;
                    integral[count++] = acc;
                    if (m->area[c][kk] >= CB_SWITCH_OPEN * m->area_full[c])
                        break;
                }
                const double kk_rate = CB_SWITCH_DECADES / integral[count - 1];
                const double norm = 1.0 - exp(-CB_SWITCH_DECADES);
                double f_prev = 0.0;
                for (int q = 0; q < count; q++) {
                    const double f = q == count - 1 ? 1.0 : (1.0 - exp(-kk_rate * integral[q])) / norm;
                    w->weight[order[q]] = f - f_prev;
                    w->fraction[order[q]] = f;
                    f_prev = f;
                }
            }
        }
    }
    free(order);
    free(integral);
    return st;
}

cb_status cb_model_create(const cb_design *d, double step, cb_model **out,
                         cb_error *err)
{
    cb_library_init();
    *out = NULL;
    cb_status st = cb_design_validate(d, err);
    if (st != CB_OK)
        return st;
    cb_model *m = calloc(1, sizeof *m);
    if (!m)
        return cb_error_set(err, CB_ERR_NOMEM, "out of memory");
    m->d = *d;
    st = cb_tables_create(d, step, &m->t, err);
    if (st == CB_OK)
        st = setup_fluid(m, err);
    if (st == CB_OK)
        st = setup_friction(m, err);
    if (st == CB_OK)
        st = setup_bearing(m, err);
    if (st == CB_OK)
        st = setup_grooves(m, err);
    if (st != CB_OK) {
        cb_model_free(m);
        return st;
    }
    m->steps = m->t->steps;
    m->np = d->pistons;
    for (int i = 0; i < m->np && i < CB_MODEL_SLOTS; i++) {
        m->axis_cos[i] = cos(2.0 * M_PI * i / m->np);
        m->axis_sin[i] = sin(2.0 * M_PI * i / m->np);
    }
    setup_geometry(m);
    {
        /* the solver calls the unchecked force balance: check the
         * geometry here once, at the inner dead centre */
        const cb_piston_input in = {m->t->kin[0].rho, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0};
        cb_piston_forces f;
        cb_error e;
        if (cb_piston_check(&m->geom, &in, &f, &e) != CB_OK) {
            cb_model_free(m);
            return cb_error_set(err, CB_ERR_GEOMETRY, "piston geometry: %s", e.message);
        }
    }
    find_dead_centres(m);
    m->fstep = malloc((size_t)m->steps * sizeof *m->fstep);
    if (!m->fstep) {
        cb_model_free(m);
        return cb_error_set(err, CB_ERR_NOMEM, "out of memory");
    }
    for (int k = 0; k < m->steps; k++)
        cb_piston_step_init(&m->fstep[k], &m->geom, m->t->kin[k].rho, m->t->kin[k].drho,
                            m->t->kin[k].ddrho);
    st = setup_valves(m);
    if (st == CB_OK)
        st = setup_groove_drops(m);
    if (st == CB_OK) {
        setup_shares(m);
        st = setup_switches(m);
    }
    if (st != CB_OK) {
        cb_model_free(m);
        return cb_error_set(err, st, "model set-up failed: %s (%d lobes)",
                            cb_status_text(st), d->lobes);
    }
    *out = m;
    return CB_OK;
}
