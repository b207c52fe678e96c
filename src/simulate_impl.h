/* camboost private: the chamber-resolved model behind cb_simulate_run
 * (set-up in simulate_setup.c, right-hand side in simulate_rhs.c, driver,
 * shooting and results in simulate.c). */
#ifndef CAMBOOST_SIMULATE_IMPL_H
#define CAMBOOST_SIMULATE_IMPL_H

#include "camboost/cam.h"
#include "camboost/simulate.h"
#include "model_impl.h"

#define SIM_MAX_PISTONS 32
#define SIM_VALVE_NODES 1024 /* valve table nodes per stroke span */
#define SIM_VALVE_EDGES 4    /* closed-phase edges kept per stroke table */

/* Integrals carried as CVODES quadratures (outside the Newton system and
 * the error test): energies in J and time integrals of pressures (Pa s)
 * and flows (m3). In the driver's arrays they follow the physical states
 * from index iacc on. */
enum {
    SIM_ACC_SRC1 = 0, SIM_ACC_SRC3, SIM_ACC_LOAD,
    SIM_ACC_THR1, SIM_ACC_THR2, SIM_ACC_THR3, SIM_ACC_SUPPLY3,
    SIM_ACC_LEAK, SIM_ACC_RB, SIM_ACC_PB, SIM_ACC_BEARING,
    SIM_ACC_COMP_CH, SIM_ACC_COMP_LINE, SIM_ACC_KIN_PISTON,
    SIM_ACC_P1, SIM_ACC_P2, SIM_ACC_P3,
    SIM_ACC_Q1, SIM_ACC_QLOAD, SIM_ACC_Q3, SIM_ACC_QPORT2,
    SIM_ACC_TIME,
    SIM_ACC_COUNT
};

/* Valve opening over one stroke span of one chamber: port and tabulated
 * area, hydraulic diameter and loss coefficient at u = k span / (N - 1)
 * (the port can change within a span when the timing keys move a switch
 * off the dead centre: between two nodes of different ports the earlier
 * node's values hold up to the later node). */
typedef struct sim_valve {
    int port[SIM_VALVE_NODES];
    double span;
    double area[SIM_VALVE_NODES], dh[SIM_VALVE_NODES], xi[SIM_VALVE_NODES];
} sim_valve;

typedef struct sim_friction {
    const cb_friction_family *family;
    double mu, scale;
} sim_friction;

typedef struct sim_model {
    const cb_model *m;
    cb_simulate_settings s;
    const cb_cam_law_type *law;
    void *law_state;
    int np, nl;
    double period;                 /* lobe period, rad */
    double phase[SIM_MAX_PISTONS]; /* piston i axis: theta + phase[i] */
    double psi0;                   /* lobe phase where the outward span
                                      starts (inner dead centre - advance) */
    double out_span;
    sim_valve valve[2][2];         /* [chamber][0 outward, 1 inward] */
    double area_full[2];           /* valve fully open (orifice + notch) */
    double area[2], area_head, area_drill[2], xi_drill;
    double v0[2], base;
    double rho, nu, mu, leak_nu, p_cav, re_crit;
    double k0, kslope;             /* oil K = k0 + kslope p (bulk_scale in) */
    double line_k;                 /* line K factor (line_stiffness) */
    double drho_max;               /* max |rho'|, m/rad */
    double g_lossless[2];          /* without throttling: the valve as a
                                      linear conductance, m3/s/Pa, fully
                                      open (scaled by the open area) */
    double load_xi;
    double inertia;
    cb_piston_geometry geom;
    sim_friction frb, fpb;
    cb_piston_friction fr;
    int friction, leakage, throttling, bearing;
    double alpha_head, alpha_foot, alpha13, alpha23, alpha21; /* x nu^x */
    /* boundary: which line pressures are held, and the tunables */
    int held[4];       /* [1..3] */
    double hold[4];    /* held values */
    double load_area;  /* m2 (orifice load) */
    double w_floor;    /* rad/s: below it the rotor has stalled */
    double w_rest;     /* rad/s: a rotor at exactly omega = 0 meets its
                          piston friction as at this speed (forward, at
                          the boundary coefficient: the breakaway); 0 for
                          the periodic state, which never is at rest */
    /* symmetry: after `shift` of block angle piston i stands where piston
     * perm[i] stood (shift = period / N_P when the pistons' lobe phases are
     * evenly spaced, else the period, perm the identity) */
    double shift;
    int perm[SIM_MAX_PISTONS];
    /* groove drop coefficient per lobe-phase step of the piston [c][k],
     * averaged over the pistons (so that the symmetry is exact), or NULL:
     * the quasi-static table per block step and piston */
    double *groove_sym[2];
    /* state layout */
    int ih, ifo, ip1, ip2, ip3, iw, nphys, iacc, n;
} sim_model;

/* Algebraic outputs at one state (for the record). */
typedef struct sim_out {
    double q_valve[2][SIM_MAX_PISTONS];
    int port[2][SIM_MAX_PISTONS];
    double vol[2][SIM_MAX_PISTONS];
    double q_port[4];  /* [1] into the machine from the P1 line, [2] out of
                          it into the P2 line, [3] out of it into the P3
                          line (chambers, lands, rings and case) */
    double q_case;     /* into the P3 line from the case (displacement + head rings) */
    double q_src1, q_src3, q_load;
    double torque, bearing_moment;
} sim_out;

cb_status sim_setup(sim_model *sm, const cb_model *m,
                    const cb_simulate_settings *s, cb_error *err);
void sim_teardown(sim_model *sm);

/* dy/dtheta of the physical states at block angle theta, and (when acc is
 * not NULL) d/dtheta of the SIM_ACC_COUNT integrals. Returns 0; 1 for
 * CVODE (recoverable) when the speed is below w_floor (a wild trial state
 * of the corrector, or a stall, after which the block angle cannot be the
 * independent variable: CVODE then gives up); -1 (unrecoverable) when a
 * piston locks under load. `out` may be NULL. */
int sim_rhs(const sim_model *sm, double theta, const double *y, double *dy,
            double *acc, sim_out *out);

/* The same divided by wd = d(independent variable)/dt: omega gives
 * d/dtheta (what sim_rhs passes), 1 gives d/dt, defined at any speed
 * (omega = 0 included: the transients, simulate_time.c); no speed floor.
 * The accumulators are divided the same way. mech 0: the hydraulic rows
 * only (see sim_rhs_hydraulic). */
int sim_rhs_core(const sim_model *sm, double theta, const double *y, double wd, int mech,
                 double *dy, double *acc, sim_out *out);

/* The chamber and line rows of sim_rhs alone (dy[iw] set to 0): the same
 * hydraulics without the force balance, friction and bearing, for the
 * Newton matrix of the integrator. */
int sim_rhs_hydraulic(const sim_model *sm, double theta, const double *y, double *dy);

/* The integrals of sim_rhs from the hydraulic rows alone: the time, the
 * means of the line pressures and flows (SIM_ACC_P1 .. SIM_ACC_TIME) and
 * the throttling, leakage, source and load powers are those of sim_rhs;
 * the friction, bearing and piston kinetic terms are 0. */
int sim_rhs_means(const sim_model *sm, double theta, const double *y, double *dy, double *acc);

/* The block angles in [0, period) where a valve switches or a trapped
 * phase begins or ends, for every piston, sorted and without repeats, into
 * brk (room for 4 SIM_VALVE_EDGES SIM_MAX_PISTONS); returns how many. The
 * restart points of both drivers (simulate.c, simulate_time.c). */
int sim_switch_angles(const sim_model *sm, double *brk);

/* Valve of chamber c of piston i at lobe phase psi. */
void sim_valve_at(const sim_model *sm, int c, double psi, int *port,
                  double *area, double *dh, double *xi);

/* Tangent bulk modulus of a chamber's contents at p (zero below the
 * cavitation pressure). */
double sim_chamber_modulus(const sim_model *sm, double p);

/* One lumped line node on its own (the building block of the port lines):
 * volume v, flow source q_in, orifice (area, xi) to a tank at 0 bar; its
 * pressure integrated with the same CVODE set-up as the machine from p0
 * over `duration` seconds, sampled at n times t_k = k duration/(n-1).
 * For the checks of the line model against its analytic response. */
cb_status sim_line_response(const cb_fluid *fluid, double temp, double v,
                            double q_in, double area, double xi,
                            double re_crit, double p0, double duration,
                            int n, double *p, cb_error *err);

#endif
