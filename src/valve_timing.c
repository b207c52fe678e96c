/* camboost: the valve-plate timing (valve_timing.h). */
#include <math.h>

#include "camboost/distributor.h"
#include "model_impl.h"
#include "valve_timing.h"

/* a switch within round-off of its dead centre is at the dead centre */
static double snap(double x)
{
    return fabs(x) < 1e-12 ? 0.0 : x;
}

double cb_valve_notch_section(const cb_design *d, double t)
{
    if (!(d->notch_length > 0.0) || !(t > 0.0))
        return 0.0;
    t = fmin(t, 1.0);
    const double wd = d->notch_width * d->notch_depth;
    return d->notch_shape == CB_NOTCH_U ? wd : 0.5 * wd * t * t;
}

/* the notch in front of a slot whose orifice-centre opening phase is a:
 * it spans the arc [e - L, e] before the slot edge e = R a + r */
static double notch_at(const cb_design *d, double radius, double r, double a, double uu,
                       double *perimeter)
{
    const double len = radius * d->notch_length;
    if (!(len > 0.0) || !(d->notch_width > 0.0) || !(d->notch_depth > 0.0))
        return 0.0;
    const double e = radius * a + r, tip = e - len;
    const double lead = fmin(radius * uu + r, e);
    const double ell = lead - fmax(radius * uu - r, tip);
    if (!(ell > 0.0))
        return 0.0;
    const double t = (lead - tip) / len;
    const double section = cb_valve_notch_section(d, t);
    double plan;
    if (d->notch_shape == CB_NOTCH_U) {
        plan = d->notch_width * ell;
        if (perimeter)
            *perimeter += 2.0 * (d->notch_width + d->notch_depth);
    } else {
        /* the width grows linearly from the tip: integral over the overlap */
        plan = d->notch_width / len * (ell * (lead - tip) - 0.5 * ell * ell);
        if (perimeter) {
            const double w = d->notch_width * t, h = d->notch_depth * t;
            *perimeter += w + 2.0 * hypot(0.5 * w, h);
        }
    }
    return fmin(section, plan);
}

void cb_valve_geometry(const cb_design *d, double period, double out_span,
                       int chamber, int stroke, double u, int *port, double *area,
                       double *perimeter)
{
    const int head = chamber == CB_HEAD;
    const double radius = head ? d->head_track_radius : d->foot_track_radius;
    const double r = 0.5 * (head ? d->head_orifice_diameter : d->foot_orifice_diameter);
    const double half = 0.5 * d->land_overlap;
    const double span[2] = {out_span, period - out_span};
    /* each slot's edge offsets: open from the dead centre starting its
     * stroke, close from the one ending it */
    const double open[2] = {head ? d->valve_p1_head_open : d->valve_p3_foot_open,
                            head ? d->valve_p3_head_open : d->valve_p2_foot_open};
    const double close[2] = {head ? d->valve_p1_head_close : d->valve_p3_foot_close,
                             head ? d->valve_p3_head_close : d->valve_p2_foot_close};
    const double ln = d->notch_length > 0.0 && d->notch_width > 0.0 && d->notch_depth > 0.0
                          ? d->notch_length
                          : 0.0;
    /* the port changes midway between a close and the next opening (its
     * notch tip included): s[0] from the inner, s[1] from the outer dead
     * centre */
    const double s[2] = {snap(0.5 * (close[1] + open[0] - ln)),
                         snap(0.5 * (close[0] + open[1] - ln))};
    /* which slot u (from the dead centre starting `stroke`) is on */
    int slot = stroke;
    double ur = u;
    if (u < s[stroke]) {
        slot = 1 - stroke; /* still on the previous slot */
        ur = u + span[slot];
    } else if (u > span[stroke] + s[1 - stroke]) {
        slot = 1 - stroke; /* already on the next one */
        ur = u - span[stroke];
    }
    if (port)
        *port = head ? (slot == 0 ? 1 : 3) : (slot == 0 ? 3 : 2);
    /* orifice-centre phases where the slot starts to open (a) and has
     * closed (b), from the dead centre starting its stroke */
    const double a = open[slot] + half, b = span[slot] + close[slot] - half;
    const double straight =
        fmax(0.0, radius * span[slot] - (2.0 * r + radius * (d->land_overlap + open[slot] - close[slot])) -
                      2.0 * r);
    const double mid = 0.5 * (a + b);
    double per = 0.0;
    double ar = cb_slot_overlap(r, r, straight, radius * (ur - mid), &per);
    ar += notch_at(d, radius, r, a, ur, &per);
    if (d->notch_area > 0.0) {
        /* the constant notch as a square-ish groove: perimeter 4 sqrt(A) */
        ar += d->notch_area;
        per += 4.0 * sqrt(d->notch_area);
    }
    if (area)
        *area = ar;
    if (perimeter)
        *perimeter = per;
}
