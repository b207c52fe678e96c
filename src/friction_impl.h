/* camboost private: friction families prepared for the solver's hot loop.
 *
 * cb_friction_family_eval finds the load interval, takes two logarithms for
 * the weight in log10(p*) and evaluates each curve through its law's
 * function pointer, at every piston, angle and solver pass. A family whose
 * curves are all parametric with one transition (S_s, delta) -- the default
 * families are -- is evaluated here from precomputed node logarithms and
 * reciprocals: one log (none for a single curve), one exp, one square root
 * (delta 0.5) and no division but S's. The same values as
 * cb_friction_sommerfeld + cb_friction_family_eval to round-off (a few
 * ulps: x * (1/y) for x / y, log(p) - log(p_k) for log(p / p_k)); any other
 * family is passed to them unchanged. */
#ifndef CAMBOOST_FRICTION_IMPL_H
#define CAMBOOST_FRICTION_IMPL_H

#include <math.h>

#include "camboost/friction.h"

typedef struct friction_prep {
    int fast;             /* 1: the parametric path below */
    size_t n;
    double inv_s_stribeck, delta;
    double p_star[CB_FRICTION_FAMILY_MAX], log_p[CB_FRICTION_FAMILY_MAX];
    double inv_log_step[CB_FRICTION_FAMILY_MAX]; /* 1 / ln(p_k+1 / p_k) */
    double mu_c[CB_FRICTION_FAMILY_MAX], amp[CB_FRICTION_FAMILY_MAX], k[CB_FRICTION_FAMILY_MAX];
} friction_prep;

/* Prepare family f (a plain copy of what the fast path needs). */
void friction_prep_init(friction_prep *p, const cb_friction_family *f);

/* cof(S, p*) with S = cb_friction_sommerfeld(mu, speed, load), p* = load:
 * the value of cb_friction_family_eval(f, S, load) to round-off; f is the
 * family p was prepared from (used when p is not fast). Inline, so that the
 * force balance's three evaluations overlap. */
static inline double friction_prep_eval(const friction_prep *p, const cb_friction_family *f,
                                        double mu, double speed, double load)
{
    if (!p->fast || isnan(mu) || isnan(speed) || isnan(load))
        return cb_friction_family_eval(f, cb_friction_sommerfeld(mu, speed, load), load);
    /* cb_friction_sommerfeld */
    const double ps = load > CB_FRICTION_P_STAR_FLOOR_PA ? load : CB_FRICTION_P_STAR_FLOOR_PA;
    const double s = fabs(mu * fabs(speed) / ps);
    if (isnan(s))
        return NAN;
    /* the parametric law's exp term, shared by the curves */
    const double x = s * p->inv_s_stribeck;
    const double e = exp(-(p->delta == 0.5 ? sqrt(x) : p->delta == 1.0 ? x : pow(x, p->delta)));
    const size_t n = p->n;
    size_t k = 0;
    if (n > 1 && load > p->p_star[0]) {
        if (load >= p->p_star[n - 1]) {
            k = n - 1;
        } else {
            while (k + 2 < n && p->p_star[k + 1] <= load)
                ++k;
            double mu0 = p->mu_c[k] + p->amp[k] * e;
            if (p->k[k] != 0.0)
                mu0 += p->k[k] * s;
            if (load == p->p_star[k])
                return mu0;
            double mu1 = p->mu_c[k + 1] + p->amp[k + 1] * e;
            if (p->k[k + 1] != 0.0)
                mu1 += p->k[k + 1] * s;
            const double w = (log(load) - p->log_p[k]) * p->inv_log_step[k];
            return mu0 + w * (mu1 - mu0);
        }
    }
    double m0 = p->mu_c[k] + p->amp[k] * e;
    if (p->k[k] != 0.0)
        m0 += p->k[k] * s;
    return m0;
}

#endif
