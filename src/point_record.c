/* camboost: the operating-point solver's angle-resolved record (paper
 * §3.5: "every quantity as a function of theta"; see src/point_impl.h) and
 * the per-step port flows behind the ripple. The last pass over the lobe
 * writes the per-piston pressures, forces and torques (point_eval.rec); this
 * file adds the kinematics, valve areas and ports, the commutation ramp of
 * the chamber pressures and the port flows, and repeats the lobe period
 * over the revolution. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "point_impl.h"

/* The double arrays of a record, [steps][pistons] and [steps], in one list
 * (X-macros) so that create, free and the check cannot disagree. */
#define ANGLES_PER_PISTON(X)                                                   \
    X(rho) X(speed) X(pressure_angle) X(p_head) X(p_foot) X(v_head) X(v_foot) \
    X(r_cam) X(r_pbh) X(r_pbf) X(cof_rb) X(cof_pb) X(area_head) X(area_foot)  \
    X(q_head) X(q_foot) X(torque)
#define ANGLES_PER_STEP(X) X(theta) X(q_port1) X(q_port2) X(q_port3) X(torque_total)
#define ANGLES_ADDRESS(f) &a->f,
#define ANGLES_VALUE(f) a->f,

void point_port_flows(point_eval *e, double *q[4])
{
    const cb_model *m = e->m;
    const int n = m->steps, np = m->np;
    const double aw = fabs(e->omega);
    if (e->losses & CB_LOSS_LEAKAGE) {
        /* the valve-face lands leak steadily */
        const cb_design *d = &m->d;
        const double q13 = point_ring(e, d->dist_alpha_13, e->p[1] - e->p[3]);
        const double q23 = point_ring(e, d->dist_alpha_23, e->p[2] - e->p[3]);
        const double q21 = point_ring(e, d->dist_alpha_21, e->p[2] - e->p[1]);
        const double *r = e->rho_p; /* mass conserved, as in leaks() */
        for (int j = 0; j < n; j++) {
            q[1][j] += q13 - q21 * r[2] / r[1];
            q[2][j] += q23 + q21;
            q[3][j] -= (q13 * r[1] + q23 * r[2]) / r[3];
        }
    }
    if (e->losses & CB_LOSS_COMPRESSIBILITY) {
        for (int s = 0; s < 4; s++) {
            const cb_switch *w = &m->sw[e->dir][s];
            const double dv = point_switch_volume(e, w);
            for (int j = 0; j < n; j++)
                for (int i = 0; i < np; i++) {
                    const int k = cb_tables_index(m->t, i, j);
                    q[w->to][j] += dv * w->weight[k] * aw / m->t->dpsi;
                }
        }
    }
}

cb_status cb_point_angles_create(const cb_model *m, cb_point_angles *a,
                                 cb_error *err)
{
    memset(a, 0, sizeof *a);
    a->steps = m->steps * m->d.lobes;
    a->pistons = m->np;
    const size_t nr = (size_t)a->steps, np = (size_t)m->np;
    double **per_piston[] = {ANGLES_PER_PISTON(ANGLES_ADDRESS)};
    double **per_step[] = {ANGLES_PER_STEP(ANGLES_ADDRESS)};
    int ok = 1;
    for (size_t i = 0; i < sizeof per_piston / sizeof *per_piston; i++)
        ok &= (*per_piston[i] = calloc(nr * np, sizeof(double))) != NULL;
    for (size_t i = 0; i < sizeof per_step / sizeof *per_step; i++)
        ok &= (*per_step[i] = calloc(nr, sizeof(double))) != NULL;
    ok &= (a->port_head = calloc(nr * np, sizeof(int))) != NULL;
    ok &= (a->port_foot = calloc(nr * np, sizeof(int))) != NULL;
    if (!ok) {
        cb_point_angles_free(a);
        return cb_error_set(err, CB_ERR_NOMEM, "out of memory");
    }
    return CB_OK;
}

void cb_point_angles_free(cb_point_angles *a)
{
    if (!a)
        return;
    double **per_piston[] = {ANGLES_PER_PISTON(ANGLES_ADDRESS)};
    double **per_step[] = {ANGLES_PER_STEP(ANGLES_ADDRESS)};
    for (size_t i = 0; i < sizeof per_piston / sizeof *per_piston; i++)
        free(*per_piston[i]);
    for (size_t i = 0; i < sizeof per_step / sizeof *per_step; i++)
        free(*per_step[i]);
    free(a->port_head);
    free(a->port_foot);
    memset(a, 0, sizeof *a);
}

cb_status point_angles_check(const cb_model *m, const cb_point_angles *a,
                             cb_error *err)
{
    const int steps = m->steps * m->d.lobes;
    if (a->steps != steps || a->pistons != m->np)
        return cb_error_set(err, CB_ERR_INPUT,
                            "angle record of %d steps x %d pistons does not fit "
                            "this model (%d steps x %d pistons): create it with "
                            "cb_point_angles_create for the model it is solved with",
                            a->steps, a->pistons, steps, m->np);
    const double *const arrays[] = {ANGLES_PER_PISTON(ANGLES_VALUE)
                                        ANGLES_PER_STEP(ANGLES_VALUE)};
    int ok = a->port_head != NULL && a->port_foot != NULL;
    for (size_t i = 0; i < sizeof arrays / sizeof *arrays; i++)
        ok &= arrays[i] != NULL;
    if (!ok)
        return cb_error_set(err, CB_ERR_INPUT,
                            "angle record has no arrays (freed, or not made by "
                            "cb_point_angles_create)");
    return CB_OK;
}

void point_record_angles(point_eval *e, cb_point_angles *a, double *q[4])
{
    const cb_model *m = e->m;
    const cb_tables *t = m->t;
    const int n = m->steps, np = m->np;
    const cb_design *d = &m->d;
    /* the per-piston solution was recorded by the last pass (e->rec) */
    for (int jr = 0; jr < a->steps; jr++) {
        const int j = jr % n;
        a->theta[jr] = jr * t->dpsi;
        double tt = 0.0;
        for (int i = 0; i < np; i++) {
            const int k = cb_tables_index(t, i, j), o = jr * np + i;
            const cb_kin *kin = &t->kin[k];
            const double lift = kin->rho - d->base_radius;
            a->rho[o] = kin->rho;
            a->speed[o] = kin->drho * e->omega;
            a->pressure_angle[o] = kin->pressure_angle;
            a->v_head[o] = d->head_dead_volume + t->area_annulus * lift;
            a->v_foot[o] = d->foot_dead_volume + t->area_foot * lift;
            a->area_head[o] = m->area[CB_HEAD][k];
            a->area_foot[o] = m->area[CB_FOOT][k];
            a->q_head[o] = t->area_annulus * a->speed[o];
            a->q_foot[o] = t->area_foot * a->speed[o];
            a->port_head[o] = m->port[CB_HEAD][k];
            a->port_foot[o] = m->port[CB_FOOT][k];
            /* the commutation: the chamber comes up to (or down to) its
             * new port's pressure as its share F of the eq. 13 volume has
             * flowed (the force balance uses the quasi-static value) */
            if (e->losses & CB_LOSS_COMPRESSIBILITY)
                for (int s = 0; s < 4; s++) {
                    const cb_switch *w = &m->sw[e->dir][s];
                    if (!w->fraction || w->fraction[k] <= 0.0)
                        continue;
                    double *pc = w->chamber == CB_HEAD ? &a->p_head[o] : &a->p_foot[o];
                    *pc += (1.0 - w->fraction[k]) * (e->p[w->from] - e->p[w->to]);
                }
            a->p_head[o] = fmax(a->p_head[o], e->p_cav);
            a->p_foot[o] = fmax(a->p_foot[o], e->p_cav);
            tt += a->torque[o];
        }
        a->torque_total[jr] = tt;
        /* user-facing port flows: feed positive into, delivery out of */
        const double s1 = e->dir == 0 ? 1.0 : -1.0;
        a->q_port1[jr] = s1 * q[1][j];
        a->q_port2[jr] = -s1 * q[2][j];
        a->q_port3[jr] = -q[3][j];
    }
}
