/* camboost: the warnings of an operating point (cb_point.warnings): the
 * one rule that says where a solved point leaves the range in which the
 * model's empirical parts were fitted or the model was built and checked.
 * The point keeps its status; every front-end only reports the result
 * (point JSON and text, the CLI's stderr, map.csv, compare.csv). The bounds
 * and their sources are docs/model.md §9.9:
 *
 *   pressure   highest port pressure above that of the lossless machine at
 *              twice the rated inlet pressure (p3 20 bar): the envelope of
 *              camboost's reference maps (50..400 bar at the paper's
 *              200 bar rated point), over which the power balance, the
 *              statuses and the regions are checked
 *   speed      block speed above 4 x the rated point's (rated Q1 / D_M):
 *              the maps' 80 L/min at the 20 L/min rating
 *   friction   the roller/bushing and piston/bore curves: p* above the
 *              family's top load node (where the top curve is used
 *              unchanged; below the lowest node, the lowest curve: not
 *              warned, the reference maps' 50 bar column sits there), S at a working
 *              load above the curve's data (a table's last S; for the
 *              parametric defaults the top of the band they were set for,
 *              1e-7 m roller/bushing, 1e-6 m piston/bore: docs/model.md
 *              §6.5). Low S is the boundary plateau, measured: no warning.
 *
 * Not warned: the oil temperature (outside the fluid model's range it is
 * refused, cb_conditions_check), the leakage fit (eq. 12 has no published
 * range: the pressure bound covers it), the SKF bearing model (valid at
 * any speed and load, docs/model.md §6.6.4). */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "camboost/units.h"
#include "point_impl.h"

/* Envelope of the reference maps around the rated point (docs/model.md
 * §9.9): inlet pressure 2 x, flow (speed) 4 x the rated point's. */
#define CB_WARN_PRESSURE_FACTOR 2.0
#define CB_WARN_SPEED_FACTOR 4.0

/* Top of the S band the parametric default curves were set for, m
 * (camboost/friction.h, docs/model.md §6.5). */
#define CB_WARN_RB_S_MAX 1.0e-7
#define CB_WARN_PB_S_MAX 1.0e-6

/* The smallest specific load of a working contact, Pa, for a family of one
 * curve (no load nodes to go by): the piston/bore's 0.1 MPa, the low end of
 * its operating range (camboost/friction.h); below it a contact carries
 * almost nothing and its S says nothing about the friction force. */
#define CB_WARN_P_WORK_PA 1.0e5

static const char *const warning_names[CB_WARN_COUNT] = {
    "pressure", "speed", "roller_bushing_load", "roller_bushing_sommerfeld",
    "piston_bore_load", "piston_bore_sommerfeld", "multiple_solutions"};

const char *cb_point_warning_name(int i)
{
    return i >= 0 && i < CB_WARN_COUNT ? warning_names[i] : NULL;
}

double point_friction_work_load(const cb_friction_family *f)
{
    return f->n >= 2 ? f->p_star_pa[0] : CB_WARN_P_WORK_PA;
}

void point_friction_track_reset(point_friction *f)
{
    f->p_max = 0.0;
    f->s_max = 0.0;
}

/* The largest S a family's curves have data for: a table's last point
 * (the largest over the family), a parametric curve's band top s_band. */
static double family_s_max(const cb_friction_family *f, double s_band)
{
    double s = 0.0;
    for (size_t i = 0; i < f->n; i++) {
        const cb_friction_curve *c = &f->curve[i];
        if (c->type == cb_friction_table && c->data.table.n > 0)
            s = fmax(s, pow(10.0, c->data.table.log_s[c->data.table.n - 1]));
        else
            s = fmax(s, s_band);
    }
    return s;
}

/* A value and its bound with the fewest significant digits (3 or more) that
 * tell them apart: "60.1 above 60", never "60 above 60". */
static void pair(double v, double bound, char *sv, char *sb, size_t n)
{
    const double big = fmax(fabs(v), fabs(bound));
    const int whole = big >= 1.0 ? (int)floor(log10(big)) + 1 : 1; /* no exponent */
    for (int d = whole > 3 ? whole : 3; d <= 12; d++) {
        snprintf(sv, n, "%.*g", d, v);
        snprintf(sb, n, "%.*g", d, bound);
        if (strcmp(sv, sb) != 0)
            return;
    }
}

typedef struct warn_text {
    cb_point *p;
    size_t used;
} warn_text;

/* Add warning bit `bit` and its clause. */
static void add(warn_text *w, unsigned bit, const char *clause)
{
    cb_point *p = w->p;
    if (p->warnings & bit)
        return;
    p->warnings |= bit;
    p->warning_count++;
    int i = 0;
    while ((1u << i) != bit)
        i++;
    const size_t nn = strlen(p->warning_names);
    snprintf(p->warning_names + nn, sizeof p->warning_names - nn, "%s%s", nn ? "," : "",
             warning_names[i]);
    if (w->used < sizeof p->warning_text) {
        const int k = snprintf(p->warning_text + w->used, sizeof p->warning_text - w->used, "%s%s",
                               w->used ? "; " : "", clause);
        if (k > 0)
            w->used += (size_t)k;
    }
}

static void friction(warn_text *w, const point_friction *f, const char *what, unsigned load_bit,
                     unsigned s_bit, double s_band)
{
    char clause[200], sv[32], sb[32];
    const cb_friction_family *fam = f->family;
    if (!fam || fam->n == 0)
        return;
    const double top = fam->p_star_pa[fam->n - 1];
    if (fam->n >= 2 && f->p_max > top) {
        pair(f->p_max / CB_MPA, top / CB_MPA, sv, sb, sizeof sv);
        snprintf(clause, sizeof clause,
                 "%s load p* up to %s MPa is above the friction curves' top node %s MPa (that curve is used unchanged)",
                 what, sv, sb);
        add(w, load_bit, clause);
    }
    const double s_max = family_s_max(fam, s_band);
    if (f->s_max > s_max) {
        pair(f->s_max, s_max, sv, sb, sizeof sv);
        snprintf(clause, sizeof clause,
                 "%s Sommerfeld number S up to %s m is above the %s m the friction curve was set for",
                 what, sv, sb);
        add(w, s_bit, clause);
    }
}

void point_warnings(const point_eval *e, cb_point *p, unsigned extra, const char *extra_text)
{
    p->warnings = 0;
    p->warning_count = 0;
    p->warning_names[0] = '\0';
    p->warning_text[0] = '\0';
    warn_text w = {p, 0};
    const cb_model *m = e->m;
    const cb_design *d = &m->d;
    char clause[200];

    /* the envelope of the reference maps around the rated point */
    const double p3 = CB_CONDITIONS_P3_DEFAULT_BAR * CB_BAR;
    const double r = m->t->area_annulus / m->t->area_foot;
    const double p_in = CB_WARN_PRESSURE_FACTOR * d->rated_pressure;
    const double p_limit = fmax(p_in, p3 + r * (p_in - p3));
    const double p_hi = fmax(p->p1, p->p2);
    char sv[32], sb[32];
    if (p_hi > p_limit) {
        pair(p_hi / CB_BAR, p_limit / CB_BAR, sv, sb, sizeof sv);
        snprintf(clause, sizeof clause,
                 "%s %s bar is above %s bar, the highest port pressure of the machine at %g x its rated %g bar inlet",
                 p->p2 >= p->p1 ? "p2" : "p1", sv, sb, CB_WARN_PRESSURE_FACTOR, d->rated_pressure / CB_BAR);
        add(&w, CB_WARN_PRESSURE, clause);
    }
    const double n_limit = CB_WARN_SPEED_FACTOR * d->rated_flow / m->k_port[0];
    if (fabs(p->omega) > n_limit) {
        pair(p->speed_rpm, n_limit / CB_RPM, sv, sb, sizeof sv);
        snprintf(clause, sizeof clause,
                 "block speed %s rpm is above %s rpm, %g x the rated point's (%g L/min)",
                 sv, sb, CB_WARN_SPEED_FACTOR, d->rated_flow / CB_LPM);
        add(&w, CB_WARN_SPEED, clause);
    }
    if (e->losses & CB_LOSS_FRICTION) {
        friction(&w, &e->frb, "roller/bushing", CB_WARN_RB_LOAD, CB_WARN_RB_SOMMERFELD, CB_WARN_RB_S_MAX);
        friction(&w, &e->fpb, "piston/bore", CB_WARN_PB_LOAD, CB_WARN_PB_SOMMERFELD, CB_WARN_PB_S_MAX);
    }
    if (extra & CB_WARN_MULTIPLE_SOLUTIONS)
        add(&w, CB_WARN_MULTIPLE_SOLUTIONS, extra_text ? extra_text : "more than one solution");
}
