/* camboost: compressibility at the commutations (paper §3.4, eq. 13). */
#include "camboost/compress.h"

double cb_compress_volume(double v0, double dp, double beta)
{
    return v0 * dp / beta;
}

double cb_compress_energy(double v0, double dp, double beta)
{
    /* Filling V0 from a source at constant pressure p_high through a
     * throttle: the source gives p_high dV, the oil stores
     * int p dV = V0 (p_low dp + dp^2/2)/beta; the difference is lost. */
    return 0.5 * v0 * dp * dp / beta;
}

/* 8-point Gauss-Legendre nodes and weights on [-1, 1] (Abramowitz and
 * Stegun, table 25.4). The integrand 1/rho is analytic far outside the
 * interval for any pressure the fluid model holds (its nearest singularity,
 * K0 + m p = 0, lies at -K0/m, ~ -1900 bar), so 8 points are at round-off. */
static const double gl_x[4] = {0.1834346424956498, 0.5255324099163290,
                               0.7966664774136267, 0.9602898564975363};
static const double gl_w[4] = {0.3626837833783620, 0.3137066458778873,
                               0.2223810344533745, 0.1012285362903763};

double cb_compress_flow_work(const cb_fluid *f, double t_k, double p_a,
                             double p_b)
{
    const double mid = 0.5 * (p_a + p_b), half = 0.5 * (p_b - p_a);
    if (half == 0.0)
        return 0.0;
    double s = 0.0;
    for (int i = 0; i < 4; i++)
        s += gl_w[i] * (1.0 / cb_fluid_density(f, t_k, mid - half * gl_x[i]) +
                        1.0 / cb_fluid_density(f, t_k, mid + half * gl_x[i]));
    return half * s;
}

double cb_compress_switch_loss(const cb_fluid *f, double t_k, double v,
                               double p_from, double p_to)
{
    /* from the first law at constant volume: the chamber's oil (mass
     * rho_from v) and the oil exchanged with the port end at p_to; the
     * loss is the work the port does minus the elastic energy stored
     * (compression), or the stored energy above p_to (expansion) */
    const double w = cb_compress_flow_work(f, t_k, p_from, p_to);
    const double loss = v * ((p_to - p_from) - cb_fluid_density(f, t_k, p_from) * w);
    return loss > 0.0 ? loss : 0.0; /* round-off at dp -> 0 */
}

double cb_compress_flow(double v0, double dp, double beta, int n_switches,
                        double rev_per_s)
{
    return cb_compress_volume(v0, dp, beta) * n_switches * rev_per_s;
}

void cb_pv_loop_ideal(double v0, double vd, double p_low, double p_high,
                      double beta, int pump, double volume[5],
                      double pressure[5])
{
    const double dp = p_high - p_low;
    const double dv_d = cb_compress_volume(vd, dp, beta);
    const double dv_0 = cb_compress_volume(v0, dp, beta);
    if (pump) {
        /* fill at p_low (V0+dv0 -> VD), compress (VD -> VD-dvd), deliver
         * (-> V0), expand (V0 -> V0+dv0) */
        const double v[5] = {v0 + dv_0, vd, vd - dv_d, v0, v0 + dv_0};
        const double p[5] = {p_low, p_low, p_high, p_high, p_low};
        for (int i = 0; i < 5; i++) {
            volume[i] = v[i];
            pressure[i] = p[i];
        }
    } else {
        /* motor: pressurised at the inner dead centre while the piston
         * starts out (V0 -> V0 + dv0), filled at p_high to VD, relieved at
         * the outer dead centre while it starts in (VD -> VD - dvd),
         * emptied at p_low; clockwise */
        const double v[5] = {v0, v0 + dv_0, vd, vd - dv_d, v0};
        const double p[5] = {p_low, p_high, p_high, p_low, p_low};
        for (int i = 0; i < 5; i++) {
            volume[i] = v[i];
            pressure[i] = p[i];
        }
    }
}
