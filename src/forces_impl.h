/* camboost private: the force balance without its input checks.
 *
 * cb_piston_force_balance validates the geometry and the state on every
 * call (about 15 % of a map's time). The point solver checks the geometry
 * once per model and its states are finite by construction, so it calls
 * the trusted entry; everything else uses the checked one. */
#ifndef CAMBOOST_FORCES_IMPL_H
#define CAMBOOST_FORCES_IMPL_H

#include "camboost/forces.h"
#include "friction_impl.h"

/* The checks of cb_piston_force_balance alone (fills *out on failure). */
cb_status cb_piston_check(const cb_piston_geometry *g,
                          const cb_piston_input *in, cb_piston_forces *out,
                          cb_error *err);

/* The balance alone: g and in must have passed cb_piston_check. */
cb_status cb_piston_force_balance_trusted(const cb_piston_geometry *g,
                                          const cb_piston_input *in,
                                          const cb_piston_friction *fr,
                                          cb_piston_forces *out, cb_error *err);

/* The kinematic constants of one cam step for the balance (they depend on
 * the cam and the geometry only: built once per model). */
typedef struct cb_piston_step {
    double rho, drho, ddrho;
    double s;          /* sqrt(rho^2 + rho'^2) */
    double cphi, sphi; /* cos, sin of the pressure angle */
    double lh, lf;     /* lever arms roller centre -> guide edges */
    double srb;        /* s / r_r + 1: bushing sliding speed per r_pin |omega| */
} cb_piston_step;

void cb_piston_step_init(cb_piston_step *k, const cb_piston_geometry *g,
                         double rho, double drho, double ddrho);

/* The operating-point solver's friction: prepared families at the oil's
 * dynamic viscosity mu, scaled and capped at cap. */
typedef struct cb_piston_friction_prep {
    const friction_prep *rb, *pb;
    const cb_friction_family *rb_family, *pb_family;
    double mu, rb_scale, pb_scale, cap;
} cb_piston_friction_prep;

/* cb_piston_force_balance_trusted at step k (one fixed-point friction
 * pass, fp NULL: none), the same numbers, without the callbacks and the
 * per-call kinematics. */
cb_status cb_piston_force_balance_step(const cb_piston_geometry *g,
                                       const cb_piston_step *k, double omega,
                                       double p_head, double p_foot, double p_case,
                                       const cb_piston_friction_prep *fp,
                                       cb_piston_forces *out);

#endif
