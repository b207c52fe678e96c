/* camboost: the operating-point solver's root search (see src/point_impl.h).
 *
 * The unknown pressure x makes the net driving torque g(x) vanish (zero mean
 * torque on the shaftless rotor). g is smooth and close to linear in x (the
 * losses change slowly with pressure), and each evaluation is a full pass
 * over the lobe, so the search is a safeguarded secant: two starting points
 * (the first guess, and a Newton step from it on the lossless slope), then
 * secant steps, with regula falsi / bisection on the bracket found so far
 * whenever a step leaves it, and geometric steps outward until a sign change
 * is found.
 *
 * Not Brent's method (GSL's gsl_root_fsolver_brent), measured before the
 * speed work: Brent needs a bracket before it starts, and from the same
 * two starting points and the same tolerance it takes more passes over the
 * lobe. Over the 41 x 41 reference map (50..400 bar x 2..80 L/min, 1 deg):
 * 3.54 passes a point with this search and map-neighbour guesses, 5.02
 * with Brent on the bracket this search finds (4.11 with Brent stopped on
 * its step instead of its bracket width); points solved alone 4.11
 * against 5.35 (4.96). Since then the second point's slope carries the
 * first pass's friction (friction_slope_factor), the map's guess comes
 * from two neighbours: 3.03 passes a map point, 3.95 alone. Each pass
 * is the whole cost of a point, so Brent would be slower still, for
 * the same results within the tolerance. */
#include <math.h>

#include "point_impl.h"

/* g at x: the net driving torque signed by r->orient; a trial pressure at
 * which the feed cannot turn the block counts as not driving. Records
 * whether any trial turned (or stalled) the block and stops on a lock. */
static double g_eval(point_root *r, double x)
{
    double v = point_residual(r->e, x, &r->out);
    if (!r->out.no_speed)
        r->any_speed = 1;
    else
        r->any_stall = 1;
    if (r->out.locked)
        r->failed = 1;
    if (r->out.no_speed)
        v = CB_STALL_TORQUE_NM; /* the feed cannot turn the block: not driving */
    return r->orient * v;
}

/* The share of the lossless slope dg/dx that the friction of the state
 * just evaluated at x adds (unknown delivered pressure) or takes away
 * (unknown feed): friction and bearing torque T_f grow with the loads, and
 * about half of their growth comes with the unknown pressure, so
 *   dg/dx ~ K (1 + CB_ROOT_FRICTION_SLOPE T_f / (K |x - p3|))
 * (K the lossless slope, its sign by direction). Measured over the
 * reference maps: the true slope is 1.08-1.41 times K for a delivered
 * pressure, 0.65-0.92 times for a feed; this estimate is within a few per
 * cent of it, against 10-40 % for K alone, so the second point lands an
 * order of magnitude closer to the root. 1 when the state turned nothing. */
static double friction_slope_factor(const point_root *r, double x, double slope)
{
    const point_eval *e = r->e;
    const double lever = fabs(slope) * fabs(x - e->p[3]); /* N m per unit share */
    const double w = fabs(e->omega);
    if (r->out.no_speed || r->out.locked || !(w > 0.0) || !(lever > 0.0))
        return 1.0;
    const double tf = (e->fric_rb + e->fric_pb) / w + e->bearing_moment;
    const double f = 1.0 - r->orient * CB_ROOT_FRICTION_SLOPE * tf / lever;
    return f > CB_ROOT_SLOPE_MIN ? (f < 1.0 / CB_ROOT_SLOPE_MIN ? f : 1.0 / CB_ROOT_SLOPE_MIN)
                                 : CB_ROOT_SLOPE_MIN;
}

/* Safeguarded secant on g(x) = 0 for x in [x_min, x_max]: secant steps from
 * two starting points, regula falsi (or bisection) on the bracket found so
 * far whenever a step leaves it, geometric steps outward while every g has
 * one sign. On POINT_ROOT_OK the eval holds the state of the accepted
 * iterate (its last pass recorded everything). */
point_root_result point_find_root(point_root *r, double x_min, double x_max,
                                  double x0, double slope)
{
    double lo = NAN, hi = NAN, g_lo = 0.0, g_hi = 0.0;
    double xa = x0, ga = g_eval(r, xa);
    if (r->failed)
        return POINT_ROOT_LOCKED;
    /* second point: a Newton step with the lossless slope dg/dx corrected
     * for the friction the first pass found (the losses change the slope
     * by their share only; friction, which grows with the loads, by most) */
    double xb = x0 - ga / (slope * friction_slope_factor(r, x0, slope)), gb;
    if (!isfinite(xb) || xb == x0)
        xb = x0 * (1.0 + CB_ROOT_NUDGE_REL) + CB_ROOT_NUDGE_PA;
    xb = fmax(x_min, fmin(x_max, xb));
    int checked_min = 0;
    for (int it = 0; it < CB_ROOT_MAX_ITER; it++) {
        if (ga < 0.0 && (isnan(lo) || xa > lo)) {
            lo = xa;
            g_lo = ga;
        }
        if (ga > 0.0 && (isnan(hi) || xa < hi)) {
            hi = xa;
            g_hi = ga;
        }
        if (ga == 0.0)
            return POINT_ROOT_OK;
        gb = g_eval(r, xb);
        if (r->failed)
            return POINT_ROOT_LOCKED;
        if (gb < 0.0 && (isnan(lo) || xb > lo)) {
            lo = xb;
            g_lo = gb;
        }
        if (gb > 0.0 && (isnan(hi) || xb < hi)) {
            hi = xb;
            g_hi = gb;
        }
        /* converged: the iterate just evaluated moved less than the
         * tolerance, or the bracket is that narrow */
        const double tol = CB_ROOT_RTOL * fabs(xb) + CB_ROOT_ATOL_PA;
        /* or the correction the next secant step would make is that small */
        const double sec = xb != xa ? (gb - ga) / (xb - xa) : slope;
        if (gb == 0.0 || fabs(xb - xa) < tol ||
            (sec != 0.0 && fabs(gb / sec) < CB_ROOT_PREDICT_SHARE * tol) ||
            (!isnan(lo) && !isnan(hi) && hi - lo < tol)) {
            if (!(fabs(gb) <= fabs(ga) || gb == 0.0)) {
                /* the previous iterate was the better one: one more pass
                 * there, so that the state (and the record) is its own */
                ga = g_eval(r, xa);
                return r->failed ? POINT_ROOT_LOCKED : POINT_ROOT_OK;
            }
            return POINT_ROOT_OK;
        }
        double xn = gb != ga ? xb - gb * (xb - xa) / (gb - ga) : NAN;
        if (!isnan(lo) && !isnan(hi)) {
            if (!(xn > lo && xn < hi)) {
                /* the secant left the bracket: regula falsi on it, or
                 * bisection if that falls outside too (round-off) */
                xn = lo - g_lo * (hi - lo) / (g_hi - g_lo);
                if (!(xn > lo && xn < hi))
                    xn = 0.5 * (lo + hi);
            }
        } else if (isnan(lo)) {
            /* every g so far > 0: the root lies lower */
            if (!(xn < fmin(xa, xb)))
                xn = fmin(xa, xb) - CB_ROOT_EXPAND * fabs(xb - xa);
            if (xn <= x_min) {
                if (checked_min)
                    return POINT_ROOT_BELOW_BOUND;
                checked_min = 1;
                xn = x_min;
            }
        } else {
            /* every g so far < 0: the root lies higher */
            if (!(xn > fmax(xa, xb)))
                xn = fmax(xa, xb) + CB_ROOT_EXPAND * fabs(xb - xa);
            if (xn > x_max) {
                if (fmax(xa, xb) >= x_max)
                    return POINT_ROOT_NO_BRACKET;
                xn = x_max;
            }
        }
        if (checked_min && xb == x_min && gb > 0.0)
            return POINT_ROOT_BELOW_BOUND;
        xa = xb;
        ga = gb;
        xb = xn;
    }
    return POINT_ROOT_NO_CONVERGENCE;
}

/* ---- more than one root (inverse forms) ------------------------------------
 *
 * The root search returns one root of g. Where the forward relation is not
 * monotonic (friction that grows faster with pressure than the drive: p2
 * rises with p1, peaks and falls), a known delivered pressure is reached at
 * two or more feed pressures, and the root found depends on the first
 * guess. The scan evaluates g on a grid over the search range: steps of
 * half the ideal rise up to 8 rises (where working points lie, and where
 * two roots are closest), then steps growing by 1.5 to x_max: 16 + ~6
 * passes (a solve takes 3-5). A sign change between two grid points where the block turns
 * is a root (a change across a point where the feed cannot turn the block
 * is the stall boundary, not a balance); each is refined by Illinois steps
 * to a thousandth of its cell. Two roots closer than the grid step can be
 * missed: the scan proves non-monotonic where it reports it, not monotonic
 * where it does not. */

#define CB_SCAN_FINE_STEP 0.5    /* grid step up to CB_SCAN_FINE_SPANS, in ideal rises */
#define CB_SCAN_FINE_SPANS 8.0
#define CB_SCAN_GROWTH 1.5       /* beyond: each step this much longer */
#define CB_SCAN_REFINE 12        /* Illinois steps per root found */

static int scan_eval(point_eval *e, double orient, double x, double *g)
{
    point_residual_flags f;
    const double v = point_residual(e, x, &f);
    *g = orient * v;
    return !f.no_speed && !f.locked;
}

/* A root of g in [a, b] (g(a) g(b) < 0, both valid): Illinois steps. */
static double refine(point_eval *e, double orient, double a, double ga, double b, double gb)
{
    int side = 0;
    for (int i = 0; i < CB_SCAN_REFINE; i++) {
        const double x = (a * gb - b * ga) / (gb - ga);
        double g;
        if (!scan_eval(e, orient, x, &g))
            return x;
        if (g == 0.0)
            return x;
        if ((g < 0.0) == (ga < 0.0)) {
            a = x;
            ga = g;
            if (side == -1)
                gb *= 0.5;
            side = -1;
        } else {
            b = x;
            gb = g;
            if (side == 1)
                ga *= 0.5;
            side = 1;
        }
    }
    return (a * gb - b * ga) / (gb - ga);
}

int point_root_scan(point_eval *e, double orient, double x_min, double x_max, double span,
                    double root, double *others, int max_others)
{
    int n = 0;
    double xa = x_min, ga = 0.0;
    int va = scan_eval(e, orient, xa, &ga);
    double t = 0.0, step = CB_SCAN_FINE_STEP;
    while (xa < x_max) {
        t += step;
        if (t > CB_SCAN_FINE_SPANS)
            step *= CB_SCAN_GROWTH;
        const double xb = fmin(x_max, x_min + t * span);
        double gb;
        const int vb = scan_eval(e, orient, xb, &gb);
        if (va && vb && ((ga < 0.0 && gb > 0.0) || (ga > 0.0 && gb < 0.0) || gb == 0.0)) {
            /* a root in (xa, xb]: another one unless it is the one found */
            if (!(root >= xa && root <= xb)) {
                const double x = gb == 0.0 ? xb : refine(e, orient, xa, ga, xb, gb);
                if (n < max_others)
                    others[n] = x;
                n++;
            }
        }
        xa = xb;
        ga = gb;
        va = vb;
    }
    return n;
}
