/* camboost: the operating-point solver (paper §3.5, fig. 12): the operating
 * conditions (defaults and validation), the names of statuses and losses,
 * and cb_point_solve, which sets up the search for the unknown pressure,
 * classifies the point and fills its outputs. The model and the split of the
 * solver over src/point_eval.c (one pass at a trial state), src/point_root.c
 * (the root search) and src/point_record.c (the angle record) are described
 * in src/point_impl.h. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "camboost/compress.h"
#include "camboost/units.h"
#include "point_impl.h"

/* ---- operating conditions (cb_conditions_default, cb_conditions_check) --
 * and the names of statuses and losses; cb_conditions_check is also called
 * by cb_map_run on every grid point before any is solved. */
void cb_conditions_default(cb_conditions *c)
{
    memset(c, 0, sizeof *c);
    c->form = CB_FORM_P1_Q1;
    c->p3 = CB_CONDITIONS_P3_DEFAULT_BAR * CB_BAR;
    c->temp = CB_CONDITIONS_TEMP_DEFAULT_C + CB_ZERO_CELSIUS_K;
    c->losses = CB_LOSS_ALL;
}

static const char *const status_names[] = {"ok", "counterproductive",
                                           "inoperable", "cavitating",
                                           "not_converged"};

const char *cb_point_status_name(cb_point_status s)
{
    return (unsigned)s < 5 ? status_names[s] : "unknown";
}

static const char *const loss_names[CB_LOSS_COUNT] = {
    "throttle_p1", "throttle_p2", "throttle_p3", "leak_13", "leak_23",
    "leak_21", "friction_roller_bushing", "friction_piston_bore", "bearing",
    "compress_head", "compress_foot"};

const char *cb_loss_name(int i)
{
    return i >= 0 && i < CB_LOSS_COUNT ? loss_names[i] : NULL;
}

double cb_loss_value(const cb_losses *l, int i)
{
    const double v[CB_LOSS_COUNT] = {
        l->throttle_p1, l->throttle_p2, l->throttle_p3, l->leak_13,
        l->leak_23, l->leak_21, l->friction_rb, l->friction_pb, l->bearing,
        l->compress_head, l->compress_foot};
    return i >= 0 && i < CB_LOSS_COUNT ? v[i] : 0.0;
}

double cb_losses_total(const cb_losses *l)
{
    double s = 0.0;
    for (int i = 0; i < CB_LOSS_COUNT; i++)
        s += cb_loss_value(l, i);
    return s;
}

cb_status cb_conditions_check(const cb_model *m, const cb_conditions *c,
                              cb_error *err)
{
    const double bar = CB_BAR, lpm = CB_LPM;
    if (c->form < CB_FORM_P1_Q1 || c->form > CB_FORM_Q2_P1)
        return cb_error_set(err, CB_ERR_INPUT, "unknown operating-point form %d", (int)c->form);
    cb_error e;
    if (cb_fluid_check_temperature(&m->fluid, c->temp, &e) != CB_OK)
        return cb_error_set_range(err, CB_ERR_RANGE, "conditions.temp_c", c->temp - CB_ZERO_CELSIUS_K,
                                  m->fluid.p.t_min_k - CB_ZERO_CELSIUS_K,
                                  m->fluid.p.t_max_k - CB_ZERO_CELSIUS_K, "conditions.temp_c: %s", e.message);
    /* A booster needs D_M / D_P = A_annulus / A_foot >= 1: below 1 the
     * lossless machine lowers the pressure (p2 - p3 = r (p1 - p3)) and the
     * eq. 14 efficiency, which counts the P3 feed as free, exceeds 1. The
     * same design turned the other way (a reducer: P2 feeds, P1 delivers)
     * raises the pressure and is a valid machine. The bound on the foot
     * diameter: A_foot <= A_head / 2, d_foot <= d_head / sqrt 2. */
    const double ratio = m->t->area_annulus / m->t->area_foot;
    if (!c->reverse && !(ratio >= 1.0)) {
        const double dmax = m->d.head_diameter / sqrt(2.0);
        return cb_error_set_range(err, CB_ERR_GEOMETRY, "piston.foot_diameter_mm",
                                  m->d.foot_diameter / CB_MM, 0.0, dmax / CB_MM,
                                  "displacement ratio D_M/D_P = %.4g is below 1: used as a booster the machine would lower the pressure (p2 - p3 = %.4g (p1 - p3)); [piston] foot_diameter_mm = %g must be at most %.4g mm (head_diameter_mm %g / sqrt 2) for a booster, or run the machine reversed as a reducer",
                                  ratio, ratio, m->d.foot_diameter / CB_MM, dmax / CB_MM,
                                  m->d.head_diameter / CB_MM);
    }
    if (!(c->p3 >= 0.0 && c->p3 <= 1000e5))
        return cb_error_set_range(err, CB_ERR_RANGE, "conditions.p3_bar", c->p3 / bar, 0.0, 1000.0,
                                  "conditions.p3_bar %g bar is out of range [0, 1000] bar", c->p3 / bar);
    const int p1_known = c->form == CB_FORM_P1_Q1 || c->form == CB_FORM_Q2_P1;
    const int q1_known = c->form == CB_FORM_P1_Q1 || c->form == CB_FORM_Q1_P2;
    const double p = p1_known ? c->p1 : c->p2;
    const char *pfield = p1_known ? "conditions.p1_bar" : "conditions.p2_bar";
    if (!isfinite(p) || p > 3000e5)
        return cb_error_set_range(err, CB_ERR_RANGE, pfield, p / bar, c->p3 / bar, 3000.0,
                                  "%s %g bar is out of range (p3, 3000] bar", pfield, p / bar);
    if (!(p > c->p3))
        return cb_error_set_range(err, CB_ERR_RANGE, pfield, p / bar, c->p3 / bar, 3000.0,
                                  "%s %g bar must be above p3 = %g bar", pfield, p / bar, c->p3 / bar);
    const double q = q1_known ? c->q1 : c->q2;
    const char *qfield = q1_known ? "conditions.q1_lpm" : "conditions.q2_lpm";
    if (!(q > 0.0) || !isfinite(q) || q > 2000 * lpm)
        return cb_error_set_range(err, CB_ERR_RANGE, qfield, q / lpm, 0.0, 2000.0,
                                  "%s %g L/min is out of range (0, 2000] L/min", qfield, q / lpm);
    return CB_OK;
}

/* ---------------------------------------------------------------------- */

/* The outputs of a solved point from the state of the accepted iterate:
 * port flows from the flow equations (kinematic + compression + leakage),
 * powers, losses, torques, ratios and efficiencies, cavitation margin. */
static void fill_outputs(point_eval *e, cb_point *p)
{
    const cb_model *m = e->m;
    const double w = e->omega, aw = fabs(w);
    double qin[4];
    qin[1] = m->k_port[0] * w + e->comp[1] * aw + e->l1;
    qin[2] = m->k_port[1] * w + e->comp[2] * aw + e->l2;
    qin[3] = m->k_port[2] * w + e->comp[3] * aw + e->l3;
    p->p1 = e->p[1];
    p->p2 = e->p[2];
    p->p3 = e->p[3];
    p->omega = w;
    p->speed_rpm = aw / CB_RPM;
    if (e->dir == 0) {
        p->q1 = qin[1];
        p->q2 = -qin[2];
    } else {
        p->q1 = -qin[1];
        p->q2 = qin[2];
    }
    p->q3 = -qin[3];
    p->power_in = p->power_out = 0.0;
    for (int k = 1; k <= 3; k++) {
        if (qin[k] > 0.0)
            p->power_in += e->p[k] * qin[k];
        else
            p->power_out -= e->p[k] * qin[k];
    }
    cb_losses *l = &p->losses;
    l->throttle_p1 = e->throttle[1];
    l->throttle_p2 = e->throttle[2];
    l->throttle_p3 = e->throttle[3];
    /* the isothermal flow work from p3 to each port, J/kg: (p_k - p3)/rho
     * for incompressible oil */
    const int comp = (e->losses & CB_LOSS_COMPRESSIBILITY) != 0;
    const double tk = e->c->temp;
    double fw[4] = {0.0, 0.0, 0.0, 0.0};
    for (int k = 1; k <= 2; k++)
        fw[k] = comp ? cb_compress_flow_work(&m->fluid, tk, e->p[3], e->p[k])
                     : (e->p[k] - e->p[3]) / e->rho;
    const double *rp = e->rho_p;
    /* each path's mass flow times its drop in flow work (dp q for
     * incompressible oil); q13 at P1, q23 and q21 at P2 */
    l->leak_13 = rp[1] * e->q13 * fw[1];
    l->leak_23 = rp[2] * e->q23 * fw[2];
    l->leak_21 = rp[2] * e->q21 * (fw[2] - fw[1]);
    l->friction_rb = e->fric_rb;
    l->friction_pb = e->fric_pb;
    l->bearing = e->bearing_moment * aw;
    /* the energy each commutation throws away (eq. 13's switches), N_P per
     * lobe period of each */
    l->compress_head = l->compress_foot = 0.0;
    if (comp)
        for (int s = 0; s < 4; s++) {
            const cb_switch *sw = &m->sw[e->dir][s];
            if (!sw->weight)
                continue;
            const double j = cb_compress_switch_loss(&m->fluid, tk, sw->volume, e->p[sw->from], e->p[sw->to]);
            *(sw->chamber == CB_HEAD ? &l->compress_head : &l->compress_foot) += m->np * j / m->t->period * aw;
        }
    /* net hydraulic power in: mass flow times flow work (datum p3: with
     * mass conserved the datum drops out) */
    p->power_net = rp[1] * qin[1] * fw[1] + rp[2] * qin[2] * fw[2];
    p->balance_error = p->power_in > 0.0 ? (p->power_net - cb_losses_total(l)) / p->power_in : 0.0;
    p->q_leak_13 = e->q13;
    p->q_leak_23 = e->q23;
    p->q_leak_21 = e->q21;
    p->q_comp_head = e->comp[1] * aw;
    p->q_comp_foot = e->comp[2] * aw;
    p->torque_pistons = e->torque;
    p->torque_bearing = e->bearing_moment;
    p->bearing_radial_load = e->fr_mean;
    p->bearing_axial_load = e->fa;
    p->pressure_ratio = p->p2 / p->p1;
    p->flow_ratio = p->q1 > 0.0 ? p->q2 / p->q1 : 0.0;
    const double r = m->t->area_annulus / m->t->area_foot;
    /* eq. 14 in the machine's direction: the delivered port's p Q over the
     * feeding port's (P3 not counted, so below 1 for the booster even
     * without losses, and above 1 for a lossless reducer, whose P3
     * supplies Q1 - Q2); the total efficiency counts every port. The
     * lossless eq. 14 at the same p1, p3 follows from (p1 - p3) D_M =
     * (p2 - p3) D_P: booster (p3/r + p1 - p3)/p1, reducer the inverse. */
    const double ideal_boost = (p->p3 / r + (p->p1 - p->p3)) / p->p1;
    if (e->dir == 0) {
        p->efficiency = p->p2 * p->q2 / (p->p1 * p->q1);
        p->efficiency_ideal = ideal_boost;
    } else {
        p->efficiency = p->p2 * p->q2 > 0.0 ? p->p1 * p->q1 / (p->p2 * p->q2) : 0.0;
        p->efficiency_ideal = 1.0 / ideal_boost;
    }
    p->efficiency_total = p->power_in > 0.0 ? p->power_out / p->power_in : 0.0;
    /* below the cavitation pressure the quasi-static value is the suction
     * the flow would need, not a pressure the oil can hold */
    p->min_chamber_pressure = isfinite(e->min_fill) ? fmax(e->min_fill, e->p_cav) : p->p3;
    p->min_p3 = e->p_cav + e->max_drop3;
    p->liftoff_steps = e->liftoff;
}

/* Two pressures in bar with the fewest decimals (2 to 6) that tell them
 * apart, so that "x below y" never reads "-0.81 below -0.81". */
static void two_pressures(double a, double b, char *sa, char *sb, size_t n)
{
    for (int d = 2; d <= 6; d++) {
        snprintf(sa, n, "%.*f", d, a / CB_BAR);
        snprintf(sb, n, "%.*f", d, b / CB_BAR);
        if (strcmp(sa, sb) != 0)
            return;
    }
}

/* Why a point cavitates and what helps, from the lowest pressure of the
 * chambers filling from each port (the quasi-static value, which below
 * p_cav is the suction the flow would need). A chamber filling from P3
 * sits at p3 minus its drop: raising p3 to min_p3 helps, and min_p3 is
 * then above p3. A chamber filling from the feed port P1 (P2 reversed)
 * sits at the feed pressure minus the drop of the feed passages: p3 does
 * not enter, and what helps is less flow (speed) or wider passages. The
 * worst port is named first; P3 is advised too whenever it cavitates. */
static void cavitation_reason(const point_eval *e, double min_p3, char *buf, size_t n)
{
    int worst = 0;
    for (int k = 1; k <= 3; k++)
        if (e->min_fill_port[k] < e->p_cav && (!worst || e->min_fill_port[k] < e->min_fill_port[worst]))
            worst = k;
    char text[512], sa[32], sb[32];
    if (!worst) { /* not reached: min_fill < p_cav is the minimum over the ports */
        snprintf(text, sizeof text, "a filling chamber falls below the cavitation pressure");
    } else {
        two_pressures(e->min_fill_port[worst], e->p_cav, sa, sb, sizeof sa);
        const double p3 = e->p[3];
        /* the advised p3 rounded up at the printed precision: "at least" holds */
        const double advise = ceil(min_p3 / CB_BAR * 100.0) / 100.0;
        const int p3_helps = e->min_fill_port[3] < e->p_cav && advise * CB_BAR > p3;
        char more[64] = "";
        if (p3_helps)
            snprintf(more, sizeof more, "%s %.2f bar", worst == 3 ? "; raise p3 to at least" : "; P3 chambers need p3 >=", advise);
        if (worst == 3)
            snprintf(text, sizeof text, "a chamber filling from P3 would need %s bar, below the cavitation pressure %s bar%s",
                     sa, sb, more);
        else
            snprintf(text, sizeof text, "a chamber filling from P%d would need %s bar (cavitation at %s bar): the P%d passages drop %.1f bar; less flow or wider passages help, p3 does not%s",
                     worst, sa, sb, worst, (e->p[worst] - e->min_fill_port[worst]) / CB_BAR, more);
    }
    const size_t len = strlen(text) < n ? strlen(text) : n - 1;
    memcpy(buf, text, len);
    buf[len] = '\0';
}

/* A point the model cannot run (inoperable) or could not settle
 * (not_converged): the given quantities echoed, the unknown ones zero (an
 * inoperable machine delivers nothing at p3), volumes balanced, no trial
 * state passed off as a result. */
static void report_unsolved(cb_point *p, const cb_conditions *c,
                            double p_cav, int unknown_p2)
{
    const cb_point_status status = p->status;
    char reason[sizeof p->reason];
    memcpy(reason, p->reason, sizeof reason);
    const double nu = p->viscosity, rho = p->density;
    const int iters = p->iterations;
    memset(p, 0, sizeof *p);
    p->status = status;
    memcpy(p->reason, reason, sizeof reason);
    p->reverse = c->reverse;
    p->viscosity = nu;
    p->density = rho;
    p->iterations = iters;
    p->p3 = c->p3;
    const int p1_known = c->form == CB_FORM_P1_Q1 || c->form == CB_FORM_Q2_P1;
    const int q1_known = c->form == CB_FORM_P1_Q1 || c->form == CB_FORM_Q1_P2;
    p->p1 = p1_known ? c->p1 : 0.0;
    p->p2 = p1_known ? 0.0 : c->p2;
    if (status == CB_POINT_INOPERABLE) {
        /* the delivered side gets no pressure rise */
        if (unknown_p2)
            p->p2 = c->p3;
        else
            p->p1 = c->p3;
    }
    p->q1 = q1_known ? c->q1 : 0.0;
    p->q2 = q1_known ? 0.0 : c->q2;
    /* q3, net out of P3: booster Q1 = Q2 + Q3, reducer Q2 + (-Q3) = Q1 */
    p->q3 = c->reverse ? p->q2 - p->q1 : p->q1 - p->q2;
    if (p->p1 > 0.0)
        p->pressure_ratio = p->p2 / p->p1;
    p->min_p3 = p_cav;
    p->min_chamber_pressure = c->p3;
    /* ports as given: what enters and what leaves at which pressure */
    const double qin[4] = {0.0, c->reverse ? -p->q1 : p->q1, c->reverse ? p->q2 : -p->q2, -p->q3};
    const double pk[4] = {0.0, p->p1, p->p2, p->p3};
    for (int k = 1; k <= 3; k++) {
        if (qin[k] > 0.0)
            p->power_in += pk[k] * qin[k];
        else
            p->power_out -= pk[k] * qin[k];
    }
}

/* The point before solving: the conditions as given, every output zero. */
static void zero_point(cb_point *p, const cb_conditions *c)
{
    memset(p, 0, sizeof *p);
    p->reverse = c->reverse;
    p->p1 = c->p1;
    p->p2 = c->p2;
    p->p3 = c->p3;
    p->q1 = c->q1;
    p->q2 = c->q2;
}

/* Oil heating of a solved point (docs/model.md §7.6): at steady state all
 * the loss power heats the oil, less what the housing gives the ambient.
 * The delivered oil takes the losses of its own passage (the delivering
 * port's throttling, the delivering chambers' commutations and, in a
 * reducer, the P2 -> P1 land leak that joins it); every other loss (the
 * feed's throttling and commutations, whose oil the motor chambers exhaust
 * into the case, friction and the bearing in the case oil, the leaks that
 * end in the case, P3's throttling) heats the case oil, one mixed volume
 * with P3, from which the pump chambers draw and the rest leaves at P3.
 * Mass flows at the port densities; c_p constant. */
static void heating(const cb_model *m, const point_eval *e, double t_in, cb_point *p)
{
    const cb_losses *l = &p->losses;
    const double total = cb_losses_total(l);
    const double own = e->dir == 0 ? l->throttle_p2 + l->compress_foot
                                   : l->throttle_p1 + l->compress_head + l->leak_21;
    const double md = e->dir == 0 ? e->rho_p[2] * p->q2 : e->rho_p[1] * p->q1;
    const double m3 = p->q3 > 0.0 ? e->rho_p[3] * p->q3 : 0.0;
    const double cp = m->d.specific_heat, ua = m->d.heat_transfer, ta = m->d.ambient_temp;
    const double case_t = (total - own + cp * (md + m3) * t_in + ua * ta) / (cp * (md + m3) + ua);
    const double out_t = case_t + own / (cp * md);
    p->t1 = e->dir == 0 ? t_in : out_t;
    p->t2 = e->dir == 0 ? out_t : t_in;
    p->t3 = m3 > 0.0 ? case_t : t_in;
    p->heat_ambient = ua * (case_t - ta);
    p->t_oil = 0.5 * (t_in + (md * out_t + m3 * case_t) / (md + m3));
}

static cb_status solve_once(const cb_model *m, const cb_conditions *c, double t_in,
                            cb_point *p, cb_point_angles *angles, cb_error *err);

static int point_solved(const cb_point *p)
{
    return p->status == CB_POINT_OK || p->status == CB_POINT_COUNTERPRODUCTIVE ||
           p->status == CB_POINT_CAVITATING;
}

/* The search for the unknown pressure of conditions c (checked) on e
 * (initialised for c, its arrays set): bounds, first guess, lossless slope,
 * the root search. */
typedef struct point_search {
    int unknown_p2, unknown_delivered;
    double x_min, x_max, span;
    point_root rc;
    point_root_result rr;
} point_search;

static void search(const cb_model *m, const cb_conditions *c, point_eval *e, point_search *s)
{
    /* Which pressure is unknown, and is it the delivered one? */
    s->unknown_p2 = c->form == CB_FORM_P1_Q1 || c->form == CB_FORM_Q2_P1;
    s->unknown_delivered = s->unknown_p2 != (e->dir == 1);
    const int unknown_p2 = s->unknown_p2, unknown_delivered = s->unknown_delivered;
    const double r = m->t->area_annulus / m->t->area_foot;
    const double known = unknown_p2 ? c->p1 : c->p2;
    /* ideal value of the unknown pressure: zero mean torque of the lossless
     * machine, (p1 - p3) D_M = (p2 - p3) D_P with D_M / D_P = r */
    const double ideal = unknown_p2 ? c->p3 + r * (known - c->p3)
                                    : c->p3 + (known - c->p3) / r;
    const double span = fmax(ideal - c->p3, CB_SPAN_MIN_PA);
    /* losses lower a delivered pressure and raise a needed feed pressure */
    const double g0 = unknown_delivered ? CB_GUESS_DELIVERED : CB_GUESS_FEED;
    /* lossless slope of the mean torque in the unknown pressure: the
     * port's kinematic coefficient (dT/dp_k = K_k, the case term cancels) */
    const double slope = (unknown_delivered ? -1.0 : 1.0) * e->sign *
                         m->k_port[unknown_p2 ? 1 : 0];
    s->rc = (point_root){e, unknown_delivered ? -1.0 : 1.0, {0, 0}, 0, 0, 0};
    s->x_min = c->p3;
    s->span = span;
    s->x_max = c->p3 + CB_SEARCH_SPANS * span + CB_SEARCH_MARGIN_PA;
    const double x0 = c->guess > c->p3 && c->guess < s->x_max ? c->guess : c->p3 + g0 * span;
    s->rr = point_find_root(&s->rc, s->x_min, s->x_max, x0, slope);
}

/* The lowest p3 that keeps the chambers filling from P3 above p_cav, one
 * fixed-point step beyond e's first-order value p_cav + max_drop3: the
 * drops grow with p3 (the oil's density and viscosity at p3), so the point
 * solved again at that p3 gives the threshold to ~(d drop / d p3)^2 of the
 * rise (1e-3 of it over the reference map, where one step moves it by
 * ~0.1 %). The first-order value when that solve does not settle. */
static double min_p3_refined(const cb_model *m, const cb_conditions *c, const point_eval *e)
{
    const double first = e->p_cav + e->max_drop3;
    cb_conditions c2 = *c;
    c2.p3 = first;
    c2.guess = c->form == CB_FORM_P1_Q1 || c->form == CB_FORM_Q2_P1 ? e->p[2] : e->p[1];
    if (cb_conditions_check(m, &c2, NULL) != CB_OK)
        return first;
    point_eval e2;
    if (point_eval_init(&e2, m, &c2) != CB_OK) {
        point_eval_free(&e2);
        return first;
    }
    point_search s;
    search(m, &c2, &e2, &s);
    const double refined = s.rr == POINT_ROOT_OK ? fmax(first, e2.p_cav + e2.max_drop3) : first;
    point_eval_free(&e2);
    return refined;
}

/* An inverse form (the known pressure is not the feed's of a forward
 * point): other pressures that balance the torque at the same conditions
 * (point_root_scan). 0 when none was found; else the clause saying how
 * many, where, and which one x was returned, into buf. */
static int other_solutions(const cb_model *m, const cb_conditions *c, const point_search *s,
                           double x, char *buf, size_t n)
{
    /* lossless, the torque is linear in the unknown pressure (the ideal
     * transformer law): one root */
    if (c->form == CB_FORM_P1_Q1 || c->losses == 0)
        return 0;
    point_eval e2;
    if (point_eval_init(&e2, m, c) != CB_OK) {
        point_eval_free(&e2);
        return 0;
    }
    double others[3];
    const int k = point_root_scan(&e2, s->rc.orient, s->x_min, s->x_max, s->span, x, others, 3);
    point_eval_free(&e2);
    if (k == 0)
        return 0;
    int below = 0;
    for (int i = 0; i < k && i < 3; i++)
        below += others[i] < x;
    const char *name = s->unknown_p2 ? "p2" : "p1";
    char list[96] = "";
    for (int i = 0; i < k && i < 3; i++) {
        const size_t used = strlen(list);
        snprintf(list + used, sizeof list - used, "%s%.1f", i ? ", " : "", others[i] / CB_BAR);
    }
    char rank[48];
    if (below == 0)
        snprintf(rank, sizeof rank, "the lowest");
    else if (below == k)
        snprintf(rank, sizeof rank, "the highest");
    else
        snprintf(rank, sizeof rank, "number %d from the lowest", below + 1);
    snprintf(buf, n, "forward relation not monotonic: %d values of %s balance the torque here; %s = %.2f bar is %s, the other%s near %s%s bar",
             k + 1, name, name, x / CB_BAR, rank, k > 1 ? "s" : "", list, k > 3 ? ", ..." : "");
    return 1;
}

cb_status cb_point_solve(const cb_model *m, const cb_conditions *c,
                         cb_point *p, cb_point_angles *angles, cb_error *err)
{
    if (!c->thermal)
        return solve_once(m, c, c->temp, p, angles, err);
    /* the thermal coupling: the oil properties at the mean oil temperature
     * the losses give, by fixed-point iteration from the inlet temperature
     * (each solve starts from the last one's unknown pressure) */
    cb_conditions ci = *c;
    ci.thermal = 0;
    const int unknown_p2 = c->form == CB_FORM_P1_Q1 || c->form == CB_FORM_Q2_P1;
    double t = c->temp, change = 0.0;
    for (int it = 1; it <= CB_THERMAL_MAX_ITER; it++) {
        ci.temp = t;
        const cb_status st = solve_once(m, &ci, c->temp, p, angles, err);
        if (st != CB_OK)
            return st;
        p->thermal_iterations = it;
        if (!point_solved(p))
            return CB_OK; /* inoperable or not converged at this temperature: as it is */
        change = p->t_oil - t;
        if (fabs(change) <= CB_THERMAL_TOL_K)
            return CB_OK;
        const double t_lo = m->fluid.p.t_min_k, t_hi = m->fluid.p.t_max_k;
        if (!(p->t_oil >= t_lo && p->t_oil <= t_hi)) {
            const double t_oil = p->t_oil;
            p->status = CB_POINT_NOT_CONVERGED;
            snprintf(p->reason, sizeof p->reason,
                     "thermal coupling: the losses bring the oil to a mean %.1f degC, outside the fluid "
                     "model's range [%.1f, %.1f] degC", t_oil - CB_ZERO_CELSIUS_K,
                     t_lo - CB_ZERO_CELSIUS_K, t_hi - CB_ZERO_CELSIUS_K);
            report_unsolved(p, c, cb_fluid_cavitation_pressure(&m->fluid), unknown_p2);
            p->temp = p->t1 = p->t2 = p->t3 = p->t_oil = c->temp;
            p->thermal_iterations = it;
            return CB_OK;
        }
        ci.guess = unknown_p2 ? p->p2 : p->p1;
        t = p->t_oil;
    }
    p->status = CB_POINT_NOT_CONVERGED;
    snprintf(p->reason, sizeof p->reason,
             "thermal coupling did not settle in %d solves (mean oil temperature %.2f degC, last change %.3g K)",
             CB_THERMAL_MAX_ITER, t - CB_ZERO_CELSIUS_K, change);
    report_unsolved(p, c, cb_fluid_cavitation_pressure(&m->fluid), unknown_p2);
    p->temp = p->t1 = p->t2 = p->t3 = p->t_oil = c->temp;
    p->thermal_iterations = CB_THERMAL_MAX_ITER;
    return CB_OK;
}

static cb_status solve_once(const cb_model *m, const cb_conditions *c, double t_in,
                            cb_point *p, cb_point_angles *angles, cb_error *err)
{
    cb_status st = cb_conditions_check(m, c, err);
    if (st != CB_OK)
        return st;
    if (angles && (st = point_angles_check(m, angles, err)) != CB_OK)
        return st;
    zero_point(p, c);
    point_eval e;
    if (point_eval_init(&e, m, c) != CB_OK) {
        point_eval_free(&e);
        return cb_error_set(err, CB_ERR_NOMEM, "out of memory");
    }
    p->viscosity = e.nu;
    p->density = e.rho;

    const int n = m->steps;
    double *q[4] = {NULL, NULL, NULL, NULL};
    int ok = 1;
    for (int k = 1; k <= 3; k++)
        ok &= (q[k] = malloc((size_t)n * sizeof(double))) != NULL;
    if (!ok) {
        for (int k = 1; k <= 3; k++)
            free(q[k]);
        point_eval_free(&e);
        return cb_error_set(err, CB_ERR_NOMEM, "out of memory");
    }
    for (int k = 1; k <= 3; k++)
        e.q_in[k] = q[k];
    e.rec = angles;

    point_search srch;
    search(m, c, &e, &srch);
    const point_root rc = srch.rc;
    const point_root_result rr = srch.rr;
    const int unknown_p2 = srch.unknown_p2, unknown_delivered = srch.unknown_delivered;
    const double x_max = srch.x_max;
    p->iterations = e.sweeps;
    cb_status out = CB_OK;
    /* A feed pressure high enough to drive the delivery makes the leakage
     * swallow the feed flow: no feed pressure works. */
    const int starved = rr == POINT_ROOT_NO_BRACKET && !unknown_delivered && rc.any_stall;
    if ((rr == POINT_ROOT_BELOW_BOUND && unknown_delivered) || (rr != POINT_ROOT_OK && !rc.any_speed) || starved) {
        p->status = CB_POINT_INOPERABLE;
        snprintf(p->reason, sizeof p->reason, "%s",
                 !rc.any_speed ? "leakage takes the whole feed flow: the block cannot turn"
                 : starved    ? "the feed flow is below the leakage at the feed pressure this delivery needs"
                              : "losses exceed what the feed can drive even with no pressure rise");
        report_unsolved(p, c, e.p_cav, unknown_p2);
        goto done;
    }
    if (rr != POINT_ROOT_OK) {
        p->status = CB_POINT_NOT_CONVERGED;
        if (rr == POINT_ROOT_LOCKED)
            snprintf(p->reason, sizeof p->reason, "%s", e.why);
        else if (rr == POINT_ROOT_NO_CONVERGENCE)
            snprintf(p->reason, sizeof p->reason,
                     "torque balance did not converge in %d sweeps", e.sweeps);
        else if (!unknown_delivered)
            snprintf(p->reason, sizeof p->reason,
                     "this delivery is out of the machine's reach: no feed pressure between %.1f and %.1f bar balances the rotor torque (friction grows faster than the drive)",
                     c->p3 / CB_BAR, x_max / CB_BAR);
        else
            snprintf(p->reason, sizeof p->reason,
                     "no delivered pressure between %.1f and %.1f bar balances the rotor torque",
                     c->p3 / CB_BAR, x_max / CB_BAR);
        report_unsolved(p, c, e.p_cav, unknown_p2);
        goto done;
    }
    fill_outputs(&e, p);
    if ((e.dir == 0 ? p->q2 : p->q1) <= 0.0) {
        /* the torque balances, but the pump's displacement does not cover
         * its leakage and compressibility: nothing is delivered */
        p->status = CB_POINT_INOPERABLE;
        snprintf(p->reason, sizeof p->reason,
                 "leakage and compressibility exceed the pump's delivery at %.0f bar: no boosted flow",
                 (e.dir == 0 ? p->p2 : p->p1) / CB_BAR);
        report_unsolved(p, c, e.p_cav, unknown_p2);
        goto done;
    }
    /* before the record and the classification: the scan has its own
     * eval, e keeps the accepted iterate's state */
    char multiple[200];
    const int several = other_solutions(m, c, &srch, unknown_p2 ? e.p[2] : e.p[1], multiple, sizeof multiple);
    point_port_flows(&e, q);
    /* the ripple of a flow and of its negative are the same */
    p->q1_ripple_pct = cb_ripple_pct(q[1], (size_t)n);
    p->q2_ripple_pct = cb_ripple_pct(q[2], (size_t)n);
    if (angles)
        point_record_angles(&e, angles, q);
    if (e.min_fill < e.p_cav) {
        p->status = CB_POINT_CAVITATING;
        const double min_p3 = e.min_fill_port[3] < e.p_cav ? min_p3_refined(m, c, &e) : p->min_p3;
        cavitation_reason(&e, min_p3, p->reason, sizeof p->reason);
    } else if (e.dir == 0 ? p->p2 < p->p1 : p->q1 < p->q2) {
        p->status = CB_POINT_COUNTERPRODUCTIVE;
        snprintf(p->reason, sizeof p->reason, "%s",
                 e.dir == 0 ? "outlet pressure p2 is below the inlet pressure p1"
                            : "delivered flow Q1 is below the feed flow Q2");
    } else {
        p->status = CB_POINT_OK;
    }
    heating(m, &e, t_in, p);
    if (several) {
        /* said in the reason too: the point's one answer is one of several */
        char text[sizeof p->reason + sizeof multiple + 2];
        snprintf(text, sizeof text, "%s%s%s", p->reason, p->reason[0] ? "; " : "", multiple);
        const size_t len = strlen(text) < sizeof p->reason ? strlen(text) : sizeof p->reason - 1;
        memcpy(p->reason, text, len);
        p->reason[len] = '\0';
    }
    point_friction_track_pass(&e);
    point_warnings(&e, p, several ? CB_WARN_MULTIPLE_SOLUTIONS : 0u, several ? multiple : NULL);
done:
    p->temp = t_in;
    if (!point_solved(p)) /* nothing runs: the oil stays at the inlet temperature */
        p->t1 = p->t2 = p->t3 = p->t_oil = t_in;
    for (int k = 1; k <= 3; k++)
        free(q[k]);
    point_eval_free(&e);
    return out;
}
