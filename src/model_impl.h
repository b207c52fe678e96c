/* camboost private: the per-design model behind cb_point_solve (the
 * definition of the opaque cb_model of camboost/model.h). */
#ifndef CAMBOOST_MODEL_IMPL_H
#define CAMBOOST_MODEL_IMPL_H

#include "camboost/bearing.h"
#include "camboost/cam.h"
#include "camboost/distributor.h"
#include "camboost/fluid.h"
#include "camboost/forces.h"
#include "camboost/friction.h"
#include "camboost/point.h"
#include "forces_impl.h"
#include "friction_impl.h"

enum { CB_HEAD = 0, CB_FOOT = 1 };

/* Capacity of the per-piston and per-channel arrays of the model: pistons
 * (the parameter table allows 1..32) and groove channels (2 N_L, lobes
 * 1..32). */
#define CB_MODEL_SLOTS 64

/* A commutation: the chamber enters port `to` from port `from`; its dead
 * volume at that moment is compressed (or expanded) through the opening
 * window `weight` (sums to 1 over the lobe-phase grid). */
typedef struct cb_switch {
    int chamber, from, to;
    double volume;   /* m3, chamber volume at the switch */
    double *weight;  /* [steps] share of the volume exchanged at each step */
    double *fraction;/* [steps] share exchanged by each step (0 outside) */
} cb_switch;

struct cb_model {
    cb_tables *t;
    cb_design d;
    cb_fluid fluid;
    cb_friction_family rb, pb;
    friction_prep rb_prep, pb_prep; /* the same, for the solver's hot loop */
    cb_bearing_params bearing;
    cb_piston_geometry geom;
    cb_groove groove[3]; /* P1, P2, P3 */
    int steps, np;
    double axis_cos[CB_MODEL_SLOTS], axis_sin[CB_MODEL_SLOTS]; /* piston axes, block frame */
    double psi_idc, psi_odc;
    /* per lobe-phase step k */
    cb_piston_step *fstep;   /* the force balance's kinematic constants */
    int *port[2];            /* port (1, 2, 3) of head / foot */
    double *area[2], *dh[2], *xi[2]; /* valve interface */
    double area_full[2];     /* full orifice + notch */
    double drill_area[2];
    /* per block step j and piston i, [j * np + i]: groove drop per unit
     * rho * omega|omega| (averaged over the channel positions) */
    double *groove_drop[2];
    /* the same per lobe-phase step k [k]: the mean of the N_P (j, i) with
     * cb_tables_index(i, j) = k, which agree to round-off (see
     * setup_groove_drops): the quasi-static pass evaluates each phase once */
    double *groove_k[2];
    /* kinematic port-flow coefficients (into the machine, per unit omega,
     * m3/rad) for forward rotation: Q_in = K omega */
    double k_port[3];
    /* share of the lobe period with (head port, foot port) = (a, b) */
    double share[4][4];
    /* commutations per rotation direction [0 forward, 1 reverse] */
    cb_switch sw[2][4];
};

#endif
