/* camboost: fluid compressibility at the commutations (paper §3.4, eq. 13,
 * figs. 10-11).
 *
 * Each chamber switches between a low and a high port twice per lobe; the
 * oil it holds is compressed or expanded by dV = V0 dp / beta (eq. 13):
 * N_L N_P switches of each kind per revolution. The head chamber switches
 * P3 -> P1 at the inner dead centre with its dead volume V_0,H and P1 -> P3
 * at the outer one with V_D,H = V_0,H + A_a h; the foot switches P3 -> P2
 * at the outer dead centre with V_D,F and P2 -> P3 at the inner one with
 * V_0,F (both chambers grow on the outward stroke). */
#ifndef CAMBOOST_COMPRESS_H
#define CAMBOOST_COMPRESS_H

#include "camboost/export.h"

#include <stddef.h>

#include "camboost/fluid.h"

CB_BEGIN_DECLS

/* eq. 13: volume taken to bring V0 from one pressure to another across a
 * pressure step dp with (secant) bulk modulus beta. Signed like dp. */
double cb_compress_volume(double v0, double dp, double beta);

/* Energy dissipated when V0 is switched suddenly through dp (throttled
 * compression or expansion): V0 dp^2 / (2 beta), J. The constant-modulus
 * limit of cb_compress_switch_loss. */
double cb_compress_energy(double v0, double dp, double beta);

/* Isothermal flow work per unit mass between two pressures at temperature
 * t_k: the integral of dp / rho(t_k, p) from p_a to p_b, J/kg (signed like
 * p_b - p_a). A mass flow m' entering at p_k carries m' times this from a
 * datum p_a: the p Q of incompressible oil, plus the elastic energy of the
 * compressed oil. Gauss-Legendre quadrature of the fluid's density law
 * (exact to round-off for the smooth laws of camboost/fluid.h). */
double cb_compress_flow_work(const cb_fluid *f, double t_k, double p_a,
                             double p_b);

/* Energy, J (>= 0), thrown away when a chamber holding volume v at p_from is
 * connected suddenly to a port at p_to and brought to p_to at constant
 * volume through the throttling valve (the stored elastic energy of the
 * switch, the cut corner of the p-V loop):
 *   v [(p_to - p_from) - rho(p_from) (w(p_to) - w(p_from))],
 * w the flow work of cb_compress_flow_work. Compression (p_to > p_from):
 * the port pushes in oil at p_to and the chamber stores less than it gets;
 * expansion: the oil's stored energy above p_to is throttled away. For a
 * constant modulus K both are v dp^2 / (2 K) to first order in dp/K. */
double cb_compress_switch_loss(const cb_fluid *f, double t_k, double v,
                               double p_from, double p_to);

/* Mean flow, m3/s, of n_switches per revolution at speed n (rev/s). */
double cb_compress_flow(double v0, double dp, double beta, int n_switches,
                        double rev_per_s);

/* The idealised p-V loop of one chamber (paper fig. 11) as a closed
 * polygon of 5 points (first repeated last): fill at p_low from V0 to VD,
 * compression to p_high taking dV = VD dp / beta, delivery at p_high to
 * V0, expansion to p_low giving back V0 dp / beta. `pump` = 1 for the
 * pump cycle (counter-clockwise in the p-V plane: the chamber is filled at
 * low pressure and emptied at high), 0 for the motor (clockwise). */
void cb_pv_loop_ideal(double v0, double vd, double p_low, double p_high,
                      double beta, int pump, double volume[5],
                      double pressure[5]);

CB_END_DECLS

#endif
