/* camboost private: the valve-plate timing, one geometry for the
 * quasi-static port table (model.c) and the dynamic model
 * (simulate_setup.c); docs/model.md §5 and §13.
 *
 * Each track (head, foot) carries 2 N_L slots per revolution: over one lobe
 * period an outward slot (head: P1, foot: P3) and an inward slot (head: P3,
 * foot: P2). A slot is given by the lobe phases of the block orifice's
 * centre where the orifice starts to uncover it ("open", from the dead
 * centre that starts the stroke) and where it has left it ("close", from
 * the dead centre that ends it): the [distributor] keys
 * <port>_<chamber>_open_deg / _close_deg (0 = at the dead centre, positive
 * later), less half of land_overlap_deg at every edge, all shifted earlier
 * by timing_advance_deg. Between the close of one slot and the open of the
 * next (the notch tip included) the chamber is trapped; where they overlap
 * (negative lands) the chamber changes port at the midpoint (no
 * cross-porting). Every slot's opening edge may carry a relief notch (V or
 * U, notch_length_deg long into the land, notch_width_mm wide and
 * notch_depth_mm deep at the slot end); the passage it adds is the smaller
 * of its cross-section at the orifice's leading edge and the plan area it
 * exposes under the orifice. notch_area_mm2 is open at every angle. */
#ifndef CAMBOOST_VALVE_TIMING_H
#define CAMBOOST_VALVE_TIMING_H

#include "camboost/design.h"

/* Chamber c (CB_HEAD, CB_FOOT) at lobe phase u from the dead centre that
 * starts `stroke` (0: the outward stroke, from the inner dead centre less
 * the timing advance; 1: the inward one, from the outer dead centre less
 * the advance), u in [0, that stroke's span), out_span the lobe phase from
 * the inner to the outer dead centre: the port it is assigned (1..3), the
 * open area (slot overlap + notch + notch_area) and its perimeter (any
 * pointer may be NULL). */
void cb_valve_geometry(const cb_design *d, double period, double out_span,
                       int chamber, int stroke, double u, int *port, double *area,
                       double *perimeter);

/* Area of the shaped relief notch alone at reach t in [0, 1] of its length
 * (the cross-section law: V 1/2 w d t^2, U w d). */
double cb_valve_notch_section(const cb_design *d, double t);

#endif
