/* camboost: tests of the operating-point solver (src/point.c, src/model.c;
 * paper §3.5 and §4).
 *
 * Each test names the physical fact it checks. Tolerance classes:
 *  - TOL_IDEAL = 1e-9 relative: identities that hold exactly in the model
 *    (lossless transformer law, flow continuity, means of recorded arrays).
 *    They are round-off of sums over a few hundred grid steps; where the
 *    unknown pressure comes from the root finder, the torque residual is
 *    linear in it for the cases checked (lossless, volumetric losses only),
 *    so the secant step lands on the root. 1e-9 is tight enough that a
 *    wrong factor, sign or port could not hide under it.
 *  - TOL_ROOT = 1e-6 relative: quantities that carry the root finder's
 *    stopping tolerance (10 Pa + 1e-7 relative on the unknown pressure,
 *    CB_ROOT_ATOL_PA and CB_ROOT_RTOL of src/point_impl.h: ~1.2e-7 at
 *    hundreds of bar) when the losses make the torque
 *    residual non-linear. The power balance is an identity of the model
 *    up to that tolerance (worst seen over the maps: 8e-8 of power_in), so
 *    it is checked to TOL_ROOT, far tighter than the 0.5 % a designer would
 *    accept: any missing or double-counted loss (the smallest, leak_21, is
 *    ~1e-3 of power_in) fails it.
 *  - TOL_INVERSE = 1e-4 relative: a point solved one way and then back
 *    another way (two root tolerances carried through the losses).
 *  - expected magnitudes are bands a factor 2-5 wide: they say
 *    what a designer expects, not a calibrated value.
 * Models: the reference design at 1 deg (the resolution the CLI uses) for
 * everything; a 2 deg and a 0.5 deg model only where grid dependence is the
 * point. A solve takes well under a millisecond, the whole file well under
 * a second in a normal build. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "camboost/units.h"
#include "camboost/camboost.h"
#include "camboost/fluid.h"
#include "camboost/point.h"

#define TOL_IDEAL 1e-9
#define TOL_INVERSE 1e-4
#define TOL_ROOT 1e-6

/* ---- helpers ------------------------------------------------------------ */

static cb_design ref_design;
static cb_model *ref_model; /* reference design, 1 deg */

static void assert_rel_msg(double got, double want, double rel_tol, const char *what)
{
    const double scale = fabs(want) > 0.0 ? fabs(want) : 1.0;
    if (!(fabs(got - want) <= rel_tol * scale))
        fail_msg("%s: got %.15g, want %.15g (relative tolerance %g, off by %g)",
                 what, got, want, rel_tol, fabs(got - want) / scale);
}
#define assert_rel(got, want, tol) assert_rel_msg((got), (want), (tol), #got)

static void assert_contains(const char *haystack, const char *needle)
{
    if (!strstr(haystack, needle))
        fail_msg("message \"%s\" does not contain \"%s\"", haystack, needle);
}

/* r = A_a / A_f = D_M / D_P, from the design's diameters */
static double area_ratio(const cb_design *d)
{
    const double af = M_PI * d->foot_diameter * d->foot_diameter / 4.0;
    const double ah = M_PI * d->head_diameter * d->head_diameter / 4.0;
    return (ah - af) / af;
}

static double cavitation_pressure(const cb_design *d)
{
    return d->vapour_pressure - CB_FLUID_P_ATM_PA;
}

/* The reference oil's density at the point's temperature and a pressure. */
static double oil_density(const cb_point *p, double pa)
{
    cb_fluid f;
    cb_error err;
    assert_int_equal(cb_fluid_from_design(&f, &ref_design, &err), CB_OK);
    return cb_fluid_density(&f, p->temp, pa);
}

/* Isothermal flow work from p_a to p_b, integral dp / rho, J/kg, by the
 * composite Simpson rule on 2000 intervals of the reference oil's density
 * (independent of the library's quadrature; error ~1e-16 relative for this
 * smooth integrand). */
static double flow_work(const cb_point *p, double pa, double pb)
{
    const int n = 2000;
    const double h = (pb - pa) / n;
    double s = 1.0 / oil_density(p, pa) + 1.0 / oil_density(p, pb);
    for (int i = 1; i < n; i++)
        s += (i % 2 ? 4.0 : 2.0) / oil_density(p, pa + i * h);
    return s * h / 3.0;
}

/* Booster point: p1 [bar], Q1 [L/min] known. */
static cb_conditions booster(double p1_bar, double q1_lpm, double p3_bar)
{
    cb_conditions c;
    cb_conditions_default(&c);
    c.form = CB_FORM_P1_Q1;
    c.p1 = p1_bar * CB_BAR;
    c.q1 = q1_lpm * CB_LPM;
    c.p3 = p3_bar * CB_BAR;
    return c;
}

/* Reducer point (block turned the other way): P2 feeds at p2 with Q2. */
static cb_conditions reducer(double p2_bar, double q2_lpm, double p3_bar)
{
    cb_conditions c;
    cb_conditions_default(&c);
    c.form = CB_FORM_P2_Q2;
    c.reverse = 1;
    c.p2 = p2_bar * CB_BAR;
    c.q2 = q2_lpm * CB_LPM;
    c.p3 = p3_bar * CB_BAR;
    return c;
}

static cb_point solve_with(const cb_model *m, const cb_conditions *c,
                           cb_point_angles *a)
{
    cb_point p;
    cb_error err = {0};
    const cb_status st = cb_point_solve(m, c, &p, a, &err);
    if (st != CB_OK)
        fail_msg("cb_point_solve(p1 %g, p2 %g bar, Q1 %g, Q2 %g L/min, p3 %g bar, form %d, "
                 "reverse %d) failed: %s", c->p1 / CB_BAR, c->p2 / CB_BAR, c->q1 / CB_LPM,
                 c->q2 / CB_LPM, c->p3 / CB_BAR, (int)c->form, c->reverse, err.message);
    return p;
}
static cb_point solve(const cb_conditions *c) { return solve_with(ref_model, c, NULL); }

static void describe(const cb_point *p, char *buf, size_t n)
{
    snprintf(buf, n, "%s (p1 %.2f, p2 %.2f bar, Q1 %.3f, Q2 %.3f L/min, p3 %.2f bar%s%s)",
             cb_point_status_name(p->status), p->p1 / CB_BAR, p->p2 / CB_BAR,
             p->q1 / CB_LPM, p->q2 / CB_LPM, p->p3 / CB_BAR, p->reason[0] ? ": " : "",
             p->reason);
}

static void assert_status(const cb_point *p, cb_point_status want)
{
    if (p->status != want) {
        char buf[400];
        describe(p, buf, sizeof buf);
        fail_msg("status %s, want %s", buf, cb_point_status_name(want));
    }
}

/* Every double of the result, by name, for the finiteness check. */
static void assert_point_finite(const cb_point *p)
{
    const struct {
        const char *name;
        double v;
    } f[] = {
        {"p1", p->p1}, {"p2", p->p2}, {"p3", p->p3}, {"q1", p->q1}, {"q2", p->q2},
        {"q3", p->q3}, {"omega", p->omega}, {"speed_rpm", p->speed_rpm},
        {"pressure_ratio", p->pressure_ratio}, {"flow_ratio", p->flow_ratio},
        {"efficiency", p->efficiency}, {"efficiency_ideal", p->efficiency_ideal},
        {"q2_ripple_pct", p->q2_ripple_pct}, {"q1_ripple_pct", p->q1_ripple_pct},
        {"min_p3", p->min_p3}, {"min_chamber_pressure", p->min_chamber_pressure},
        {"power_in", p->power_in}, {"power_out", p->power_out},
        {"balance_error", p->balance_error}, {"q_leak_13", p->q_leak_13},
        {"q_leak_23", p->q_leak_23}, {"q_leak_21", p->q_leak_21},
        {"q_comp_head", p->q_comp_head}, {"q_comp_foot", p->q_comp_foot},
        {"torque_pistons", p->torque_pistons}, {"torque_bearing", p->torque_bearing},
        {"bearing_radial_load", p->bearing_radial_load},
        {"bearing_axial_load", p->bearing_axial_load}, {"viscosity", p->viscosity},
        {"density", p->density},
    };
    char buf[400];
    for (size_t i = 0; i < sizeof f / sizeof *f; i++)
        if (!isfinite(f[i].v)) {
            describe(p, buf, sizeof buf);
            fail_msg("%s = %g is not finite at %s", f[i].name, f[i].v, buf);
        }
    for (int i = 0; i < CB_LOSS_COUNT; i++)
        if (!isfinite(cb_loss_value(&p->losses, i))) {
            describe(p, buf, sizeof buf);
            fail_msg("loss %s = %g is not finite at %s", cb_loss_name(i),
                     cb_loss_value(&p->losses, i), buf);
        }
}

static void assert_losses_nonnegative(const cb_point *p)
{
    for (int i = 0; i < CB_LOSS_COUNT; i++)
        if (!(cb_loss_value(&p->losses, i) >= 0.0)) {
            char buf[400];
            describe(p, buf, sizeof buf);
            fail_msg("loss %s = %g W < 0 at %s", cb_loss_name(i),
                     cb_loss_value(&p->losses, i), buf);
        }
}

static int setup(void **state)
{
    (void)state;
    cb_library_init();
    cb_design_reference(&ref_design);
    cb_error err = {0};
    if (cb_model_create(&ref_design, 1.0 * CB_DEG, &ref_model, &err) != CB_OK) {
        fprintf(stderr, "reference model: %s\n", err.message);
        return -1;
    }
    return 0;
}

static int teardown(void **state)
{
    (void)state;
    cb_model_free(ref_model);
    return 0;
}

/* ---- the lossless machine ------------------------------------------------- */

/* With every loss off the machine is the ideal transformer: zero mean torque
 * gives (p1 - p3) D_M = (p2 - p3) D_P, so p2 = p3 + r (p1 - p3); continuity
 * gives Q2 = Q1 / r and Q3 = Q1 - Q2 (P3 delivers D_M - D_P per rev); eq. 14
 * gives eta = (p3/r + (p1 - p3))/p1 = eta_ideal < 1 (P3 carries power away);
 * the speed is Q1 / D_M. r = A_a/A_f = 3.2627 for the reference. Checked at
 * 200 points over p1 50..400 bar, Q1 2..60 L/min, p3 0..40 bar, to
 * TOL_IDEAL: the law is exact in the discrete model (D_M and D_P are sums
 * of the same rho' over the same grid). */
static void test_lossless_booster_is_the_ideal_transformer(void **state)
{
    (void)state;
    const double r = area_ratio(&ref_design);
    cb_design_summary s;
    cb_error err;
    assert_int_equal(cb_design_summarize(&ref_design, 1.0 * CB_DEG, &s, &err), CB_OK);
    assert_rel(s.motor_displacement / s.pump_displacement, r, TOL_IDEAL);
    const double p1s[] = {50, 100, 150, 200, 250, 300, 350, 400};
    const double q1s[] = {2, 8, 20, 40, 60};
    const double p3s[] = {0, 10, 20, 30, 40};
    for (size_t i = 0; i < 8; i++)
        for (size_t j = 0; j < 5; j++)
            for (size_t k = 0; k < 5; k++) {
                cb_conditions c = booster(p1s[i], q1s[j], p3s[k]);
                c.losses = 0;
                const cb_point p = solve(&c);
                assert_status(&p, CB_POINT_OK);
                const double p2 = c.p3 + r * (c.p1 - c.p3);
                const double eta = (c.p3 / r + (c.p1 - c.p3)) / c.p1;
                assert_rel(p.p2, p2, TOL_IDEAL);
                assert_rel(p.q1, c.q1, TOL_IDEAL);
                assert_rel(p.q2, c.q1 / r, TOL_IDEAL);
                assert_rel(p.q3, c.q1 - c.q1 / r, TOL_IDEAL);
                assert_rel(p.efficiency, eta, TOL_IDEAL);
                assert_rel(p.efficiency_ideal, eta, TOL_IDEAL);
                assert_rel(p.efficiency_total, 1.0, TOL_IDEAL);
                assert_rel(p.pressure_ratio, p2 / c.p1, TOL_IDEAL);
                assert_rel(p.flow_ratio, 1.0 / r, TOL_IDEAL);
                assert_rel(p.speed_rpm, c.q1 / s.motor_displacement * 60.0, TOL_IDEAL);
                assert_true(p.omega > 0.0);
                assert_true(cb_losses_total(&p.losses) == 0.0);
                assert_true(fabs(p.balance_error) < 1e-12);
            }
}

/* Turned the other way the same machine reduces pressure and multiplies
 * flow (paper §2.2): P2 feeds at p2 with Q2 and P1 delivers p1 = p3 +
 * (p2 - p3)/r at Q1 = r Q2, P3 supplying the difference (Q3 = -(r - 1) Q2).
 * The total efficiency over all ports, p1 Q1 / (p2 Q2 + p3 Q3_supplied), is
 * then exactly 1 (energy conservation); eq. 14 in the reducer's direction,
 * p1 Q1 / (p2 Q2) = r p1 / p2, is above 1 by the P3 power it leaves out and
 * is the inverse of the booster's lossless eq. 14 at the same p1, p3; the
 * block turns backwards (omega < 0). Grid: p2 100..900 bar, Q2 1..15 L/min,
 * p3 0..40 bar, TOL_IDEAL. */
static void test_lossless_reducer_is_the_ideal_transformer_backwards(void **state)
{
    (void)state;
    const double r = area_ratio(&ref_design);
    const double p2s[] = {100, 250, 400, 600, 900};
    const double q2s[] = {1, 4, 9, 15};
    const double p3s[] = {0, 20, 40};
    for (size_t i = 0; i < 5; i++)
        for (size_t j = 0; j < 4; j++)
            for (size_t k = 0; k < 3; k++) {
                cb_conditions c = reducer(p2s[i], q2s[j], p3s[k]);
                c.losses = 0;
                const cb_point p = solve(&c);
                assert_status(&p, CB_POINT_OK);
                assert_rel(p.p1, c.p3 + (c.p2 - c.p3) / r, TOL_IDEAL);
                assert_rel(p.q2, c.q2, TOL_IDEAL);
                assert_rel(p.q1, r * c.q2, TOL_IDEAL);
                assert_rel(p.q3, -(r - 1.0) * c.q2, TOL_IDEAL);
                const double p1 = c.p3 + (c.p2 - c.p3) / r;
                assert_rel(p.efficiency, r * p1 / c.p2, TOL_IDEAL);
                assert_rel(p.efficiency_ideal, p1 / (c.p3 / r + p1 - c.p3), TOL_IDEAL);
                assert_rel(p.efficiency_total, 1.0, TOL_IDEAL);
                assert_rel(p.power_in, p.power_out, TOL_IDEAL);
                assert_true(p.omega < 0.0);
                assert_int_equal(p.reverse, 1);
            }
}

/* A booster and a reducer at mirrored points: the booster fed at (p1, Q1)
 * delivers (p2, Q2); the reducer fed at that (p2, Q2) delivers (p1', Q1').
 * Without losses the round trip gives back (p1, Q1), so the product of the
 * two eq. 14 efficiencies, p1' Q1' / (p1 Q1), is 1 and each total efficiency
 * is 1. With every loss both passes lose: p1' < p1 and Q1' < Q1, the
 * product and each total efficiency are below 1, each eq. 14 below its
 * lossless value. Points: p1 100..300 bar x Q1 10..40 L/min. */
static void test_booster_and_reducer_at_mirrored_points(void **state)
{
    (void)state;
    const double p1s[] = {100, 200, 300}, q1s[] = {10, 20, 40};
    for (int lossy = 0; lossy <= 1; lossy++)
        for (size_t i = 0; i < 3; i++)
            for (size_t j = 0; j < 3; j++) {
                cb_conditions cb = booster(p1s[i], q1s[j], 20);
                cb.losses = lossy ? CB_LOSS_ALL : 0u;
                const cb_point b = solve(&cb);
                assert_status(&b, CB_POINT_OK);
                cb_conditions cr = reducer(b.p2 / CB_BAR, b.q2 / CB_LPM, 20);
                cr.losses = cb.losses;
                const cb_point rd = solve(&cr);
                assert_status(&rd, CB_POINT_OK);
                const double trip = b.efficiency * rd.efficiency;
                if (!lossy) {
                    assert_rel(rd.p1, b.p1, TOL_IDEAL);
                    assert_rel(rd.q1, b.q1, TOL_IDEAL);
                    assert_rel(trip, 1.0, TOL_IDEAL);
                    assert_rel(b.efficiency_total, 1.0, TOL_IDEAL);
                    assert_rel(rd.efficiency_total, 1.0, TOL_IDEAL);
                    continue;
                }
                assert_true(rd.p1 < b.p1 && rd.q1 < b.q1 && trip < 1.0);
                const cb_point *pts[2] = {&b, &rd};
                for (int k = 0; k < 2; k++) {
                    const cb_point *p = pts[k];
                    assert_true(p->efficiency_total > 0.0 && p->efficiency_total < 1.0);
                    assert_true(p->efficiency < p->efficiency_ideal);
                }
            }
}

/* ---- energy accounting --------------------------------------------------- */

/* Check one solved point's power bookkeeping: power_in/out are the sums of
 * p Q over the ports where oil enters/leaves (booster: P1 in, P2 and P3 out;
 * reducer: P2 and P3 in, P1 out) to round-off; the net hydraulic power is
 * each port's mass flow rho_k Q_k times the flow work from p3 (computed
 * here from the oil's density, not taken from the library), and it equals
 * the sum of the losses to `tol` (the first law at periodic steady state:
 * with compressible oil, p Q alone does not balance, since the oil carries
 * elastic energy in and out); balance_error is (net - losses)/in. */
static void check_balance(const cb_point *p, int reverse, double tol)
{
    char buf[400];
    describe(p, buf, sizeof buf);
    if (!reverse) {
        assert_true(p->q3 > 0.0); /* P3 delivers D_M - D_P */
    } else {
        assert_true(p->q3 < 0.0); /* P3 supplies Q1 - Q2 */
    }
    const double losses = cb_losses_total(&p->losses);
    /* flows into the machine */
    const double s = reverse ? -1.0 : 1.0;
    const double q1in = s * p->q1, q2in = -s * p->q2;
    const double net = oil_density(p, p->p1) * q1in * flow_work(p, p->p3, p->p1) +
                       oil_density(p, p->p2) * q2in * flow_work(p, p->p3, p->p2);
    assert_rel_msg(p->power_net, net, 1e-9, buf);
    const double residual = (net - losses) / p->power_in;
    if (!(fabs(residual - p->balance_error) <= 1e-9))
        fail_msg("balance_error %g but (net - losses)/in = %g at %s",
                 p->balance_error, residual, buf);
    if (!(fabs(residual) <= tol))
        fail_msg("power balance off by %.3g %% of power_in (in %.1f W, out %.1f W, "
                 "losses %.1f W) at %s", 100.0 * residual, p->power_in, p->power_out,
                 losses, buf);
    assert_true(losses > 0.0 || tol == 0.0);
}

/* p1 Q1 = p2 Q2 + p3 Q3 + throttling + leakage + friction + bearing +
 * compressibility, at every `ok` point of the booster map p1 50..400 bar x
 * Q1 2..60 L/min (225 points, 50 degC, p3 20 bar), to TOL_ROOT: the mean
 * piston work is sum (p_k - p3) K_k omega - throttling, zero mean torque
 * turns it into friction + bearing, leakage and compression are dp Q by
 * construction, and the inertia's grid mean is zero. At every point of any
 * status no output is NaN or infinite and no loss is negative. The map must
 * hold at least 150 ok points so that the check cannot pass vacuously. */
static void test_power_balance_closes_over_the_booster_map(void **state)
{
    (void)state;
    int ok = 0;
    for (double p1 = 50; p1 <= 400; p1 += 25)
        for (double q1 = 2; q1 <= 60; q1 += 4) {
            const cb_conditions c = booster(p1, q1, 20);
            const cb_point p = solve(&c);
            assert_point_finite(&p);
            assert_losses_nonnegative(&p);
            if (p.status != CB_POINT_OK)
                continue;
            ok++;
            check_balance(&p, 0, TOL_ROOT);
        }
    if (ok < 150)
        fail_msg("only %d of 225 booster map points are ok", ok);
}

/* The same accounting for the reducer (P2 and P3 feed, P1 delivers) over
 * p2 100..900 bar x Q2 1..13 L/min (the speed per L/min is r = 3.3 times the
 * booster's: 13 L/min is ~1200 rpm). At least 90 % ok. */
static void test_power_balance_closes_over_the_reducer_map(void **state)
{
    (void)state;
    int ok = 0, all = 0;
    for (double p2 = 100; p2 <= 900; p2 += 50)
        for (double q2 = 1; q2 <= 13; q2 += 2) {
            const cb_conditions c = reducer(p2, q2, 20);
            const cb_point p = solve(&c);
            all++;
            assert_point_finite(&p);
            assert_losses_nonnegative(&p);
            if (p.status != CB_POINT_OK)
                continue;
            ok++;
            check_balance(&p, 1, TOL_ROOT);
        }
    if (ok < 0.9 * all)
        fail_msg("only %d of %d reducer map points are ok", ok, all);
}

/* ---- oil heating ----------------------------------------------------------- */

/* Heat carried off by the oil leaving the machine, W: c_p sum over the
 * outlet ports of rho_k Q_k (T_k - T_in), each density at its port's
 * pressure (booster: P2 and P3 out; reducer: P1 out, P3 supplies). */
static double heat_carried(const cb_point *p, const cb_design *d)
{
    const double cp = d->specific_heat, tin = p->temp;
    double h = 0.0;
    if (!p->reverse)
        h += oil_density(p, p->p2) * p->q2 * (p->t2 - tin);
    else
        h += oil_density(p, p->p1) * p->q1 * (p->t1 - tin);
    if (p->q3 > 0.0)
        h += oil_density(p, p->p3) * p->q3 * (p->t3 - tin);
    return cp * h;
}

/* Adiabatic (the default, thermal.heat_transfer_w_per_k = 0), the first
 * law at steady state: the oil leaving carries off exactly the loss power,
 * c_p sum rho_k Q_k (T_k - T_in) = losses, whatever the split between the
 * delivery and the case oil (1e-9: round-off). The outlets are warmer than
 * the inlet, ports where oil enters are at the inlet temperature, and the
 * mean oil temperature lies between the inlet and the hottest outlet.
 * Points: booster over 100..400 bar x 5..60 L/min and the reducer. The
 * scale a designer expects: at the reference point the 1.68 kW of losses
 * in 0.29 kg/s of oil, c_p 1.9 kJ/(kg K), warm the mixed outlet by ~3 K. */
static void test_adiabatic_heating_carries_off_the_losses(void **state)
{
    (void)state;
    const cb_conditions cs[] = {booster(200, 20, 20), booster(100, 60, 20), booster(400, 5, 20),
                                booster(300, 40, 10), reducer(600, 6, 20), reducer(300, 10, 20)};
    for (size_t i = 0; i < sizeof cs / sizeof *cs; i++) {
        const cb_point p = solve(&cs[i]);
        assert_status(&p, CB_POINT_OK);
        const double losses = cb_losses_total(&p.losses);
        assert_rel(heat_carried(&p, &ref_design), losses, 1e-9);
        assert_true(p.heat_ambient == 0.0);
        const double tin = p.temp, hot = fmax(p.t1, fmax(p.t2, p.t3));
        if (!p.reverse)
            assert_true(p.t1 == tin && p.t2 > tin && p.t3 > tin);
        else
            assert_true(p.t2 == tin && p.t3 == tin && p.t1 > tin);
        assert_true(p.t_oil > tin && p.t_oil < hot);
    }
    const cb_point r = solve(&cs[0]);
    const double mixed = (r.t2 * r.q2 * oil_density(&r, r.p2) + r.t3 * r.q3 * oil_density(&r, r.p3)) /
                         (r.q2 * oil_density(&r, r.p2) + r.q3 * oil_density(&r, r.p3));
    assert_true(mixed - r.temp > 2.0 && mixed - r.temp < 5.0);
}

/* Without losses nothing heats the oil: every port at the inlet
 * temperature exactly (compression heating, T alpha dp / (rho c_p), is not
 * modelled: it is reversible and the model is isothermal, docs/model.md
 * §7.6). Booster and reducer. */
static void test_lossless_machine_does_not_heat_the_oil(void **state)
{
    (void)state;
    cb_conditions cs[] = {booster(200, 20, 20), reducer(600, 6, 20)};
    for (size_t i = 0; i < 2; i++) {
        cs[i].losses = 0;
        const cb_point p = solve(&cs[i]);
        assert_status(&p, CB_POINT_OK);
        assert_true(p.t1 == p.temp && p.t2 == p.temp && p.t3 == p.temp && p.t_oil == p.temp);
    }
}

/* A housing that gives heat to a cooler ambient (UA = 20 W/K, 20 degC):
 * what the oil carries off is the losses less that heat,
 * UA (T_case - T_amb) with the case oil at t3 (booster), to 1e-9; the
 * outlets are cooler than adiabatic and still warmer than the inlet at
 * 50 degC (the reference point's ~1.7 kW against ~600 W to the ambient). */
static void test_heat_to_ambient_leaves_the_oil_cooler(void **state)
{
    (void)state;
    cb_design d = ref_design;
    d.heat_transfer = 20.0;
    d.ambient_temp = 20.0 + CB_ZERO_CELSIUS_K;
    cb_model *m;
    cb_error err;
    assert_int_equal(cb_model_create(&d, 1.0 * CB_DEG, &m, &err), CB_OK);
    const cb_conditions c = booster(200, 20, 20);
    const cb_point a = solve(&c), b = solve_with(m, &c, NULL);
    assert_status(&b, CB_POINT_OK);
    assert_rel(b.heat_ambient, 20.0 * (b.t3 - d.ambient_temp), 1e-12);
    assert_rel(heat_carried(&b, &d), cb_losses_total(&b.losses) - b.heat_ambient, 1e-9);
    assert_true(b.t2 < a.t2 && b.t3 < a.t3 && b.t3 > b.temp && b.heat_ambient > 0.0);
    cb_model_free(m);
}

/* --thermal at a hot point (400 bar, 3 L/min: ~1.2 kW of losses in
 * 0.04 kg/s of oil, a mean ~7 K above the 50 degC inlet): the oil
 * properties are those of the mean oil temperature the losses give (the
 * reported viscosity is the fluid's at t_oil and p3, to the fixed point's
 * 0.01 K: 4e-4 relative), reached in a few solves; the viscosity is lower
 * than at the inlet temperature, and the leakage follows it by eq. 12's
 * law at the same p1 - p3: (nu_thermal / nu)^x. With the paper's x = +0.4
 * that is less leakage; with a laminar-gap law (x = -1, leakage ~ 1/nu)
 * the hot oil leaks more. */
static void test_thermal_coupling_thins_the_oil_at_a_hot_point(void **state)
{
    (void)state;
    cb_fluid f;
    cb_error err;
    assert_int_equal(cb_fluid_from_design(&f, &ref_design, &err), CB_OK);
    const double xs[] = {0.4, -1.0};
    for (size_t i = 0; i < 2; i++) {
        cb_design d = ref_design;
        d.leak_exponent = xs[i];
        cb_model *m;
        assert_int_equal(cb_model_create(&d, 1.0 * CB_DEG, &m, &err), CB_OK);
        cb_conditions c = booster(400, 3, 20);
        const cb_point cold = solve_with(m, &c, NULL);
        c.thermal = 1;
        const cb_point hot = solve_with(m, &c, NULL);
        assert_status(&cold, CB_POINT_OK);
        assert_status(&hot, CB_POINT_OK);
        assert_true(cold.thermal_iterations == 0);
        assert_true(hot.thermal_iterations >= 2 && hot.thermal_iterations <= 6);
        assert_true(hot.t_oil - hot.temp > 4.0 && hot.temp == cold.temp);
        assert_rel(hot.viscosity, cb_fluid_kinematic_viscosity(&f, hot.t_oil, hot.p3), 4e-4);
        assert_true(hot.viscosity < 0.9 * cold.viscosity);
        assert_rel(hot.q_leak_13 / cold.q_leak_13, pow(hot.viscosity / cold.viscosity, xs[i]), 1e-9);
        if (xs[i] > 0.0)
            assert_true(hot.q_leak_13 < cold.q_leak_13);
        else
            assert_true(hot.q_leak_13 > cold.q_leak_13);
        cb_model_free(m);
    }
}

/* The thermal coupling has no fixed point where the losses would heat the
 * oil beyond the fluid model's range: oil fed at 118 degC (the model holds
 * to 120) at the hot point above. The point is not_converged with a reason
 * naming the coupling, the given quantities echoed; the same point without
 * the coupling is solved. */
static void test_thermal_coupling_out_of_the_fluid_range_is_not_converged(void **state)
{
    (void)state;
    cb_conditions c = booster(400, 3, 20);
    c.temp = 118.0 + CB_ZERO_CELSIUS_K;
    const cb_point a = solve(&c);
    assert_status(&a, CB_POINT_OK);
    c.thermal = 1;
    const cb_point p = solve(&c);
    assert_status(&p, CB_POINT_NOT_CONVERGED);
    assert_non_null(strstr(p.reason, "thermal coupling"));
    assert_true(p.p1 == c.p1 && p.q1 == c.q1 && p.temp == c.temp && p.efficiency == 0.0);
}

/* ---- what a designer expects (paper §4) ---------------------------------- */

/* Doubling both friction curves (roller/bushing and piston/bore scales
 * 1 -> 2) costs pressure: the extra friction torque comes straight off the
 * pumping torque, so the pressure ratio and the efficiency fall, at every
 * point tried. (Monotone facts: no tolerance.) */
static void test_more_friction_lowers_pressure_ratio_and_efficiency(void **state)
{
    (void)state;
    cb_design d = ref_design;
    d.rb_scale = 2.0;
    d.pb_scale = 2.0;
    cb_model *m;
    cb_error err;
    assert_int_equal(cb_model_create(&d, 1.0 * CB_DEG, &m, &err), CB_OK);
    const double pts[][2] = {{200, 20}, {300, 10}, {120, 30}, {380, 50}};
    for (size_t i = 0; i < 4; i++) {
        const cb_conditions c = booster(pts[i][0], pts[i][1], 20);
        const cb_point a = solve(&c), b = solve_with(m, &c, NULL);
        assert_status(&a, CB_POINT_OK);
        assert_true(b.status == CB_POINT_OK || b.status == CB_POINT_COUNTERPRODUCTIVE);
        assert_true(b.pressure_ratio < a.pressure_ratio);
        assert_true(b.efficiency < a.efficiency);
        assert_true(b.losses.friction_rb + b.losses.friction_pb >
                    a.losses.friction_rb + a.losses.friction_pb);
    }
    cb_model_free(m);
}

/* Raising p3 lifts every filling chamber with it: the lowest filling
 * pressure (P3 side, port drop subtracted) rises by dp3, and the p3 needed
 * to avoid cavitation (set by the drop) hardly moves. p3 10 -> 30 bar at
 * 20 and 60 L/min: the drop depends on p3 only through the oil density and
 * viscosity at p3 (~0.1 % per 20 bar) and the slight speed change, so the
 * rise matches dp3 to 1 % (0.2 bar) and min_p3 moves by < 0.1 bar. */
static void test_higher_p3_raises_min_chamber_pressure_by_dp3(void **state)
{
    (void)state;
    const double q1s[] = {20, 60};
    for (size_t i = 0; i < 2; i++) {
        const cb_conditions lo = booster(200, q1s[i], 10), hi = booster(200, q1s[i], 30);
        const cb_point a = solve(&lo), b = solve(&hi);
        assert_rel(b.min_chamber_pressure - a.min_chamber_pressure, 20 * CB_BAR, 0.01);
        assert_true(fabs(b.min_p3 - a.min_p3) < 0.1 * CB_BAR);
        assert_true(a.min_chamber_pressure < a.p3); /* filling costs a drop */
    }
}

/* Three times the ring and land coefficients (eq. 12) triple every leakage
 * path at given port pressures, so less of the same feed reaches P2: Q2
 * falls. Each path is alpha-weighted times its own dp (head ring P1->P3,
 * foot ring P2->P3 or P2->P1, lands), so the new path flows are exactly 3 x
 * the old ones x (new dp / old dp), p2 having moved slightly: TOL_IDEAL. */
static void test_more_leakage_lowers_delivered_flow(void **state)
{
    (void)state;
    cb_design d = ref_design;
    d.head_ring_alpha *= 3.0;
    d.foot_ring_alpha *= 3.0;
    d.dist_alpha_13 *= 3.0;
    d.dist_alpha_23 *= 3.0;
    d.dist_alpha_21 *= 3.0;
    cb_model *m;
    cb_error err;
    assert_int_equal(cb_model_create(&d, 1.0 * CB_DEG, &m, &err), CB_OK);
    const double pts[][2] = {{200, 20}, {350, 5}, {100, 40}};
    for (size_t i = 0; i < 3; i++) {
        const cb_conditions c = booster(pts[i][0], pts[i][1], 20);
        const cb_point a = solve(&c), b = solve_with(m, &c, NULL);
        assert_status(&b, CB_POINT_OK);
        assert_true(b.q2 < a.q2);
        assert_rel(b.q_leak_13, 3.0 * a.q_leak_13 * (b.p1 - b.p3) / (a.p1 - a.p3), TOL_IDEAL);
        assert_rel(b.q_leak_23, 3.0 * a.q_leak_23 * (b.p2 - b.p3) / (a.p2 - a.p3), TOL_IDEAL);
        assert_rel(b.q_leak_21, 3.0 * a.q_leak_21 * (b.p2 - b.p1) / (a.p2 - a.p1), TOL_IDEAL);
    }
    cb_model_free(m);
}

/* The rings and lands leak through the same oil as every other sub-model:
 * the viscosity the point reports (at the temperature and p3, docs/model.md
 * §8.5). The P1 -> P3 path carries only p1 - p3 (head ring on P1, foot ring
 * from a head on P1 to a foot on P3, land), fixed in the (p1, Q1) form, so
 * changing the Barus coefficient (0 -> 50 1/GPa) scales it by exactly the
 * ratio of the reported viscosities to the eq. 12 exponent: e^(0.4 * 50e-9
 * * p3) = 1.083 at p3 = 40 bar, and 1 at p3 = 0, where Barus does nothing.
 * (A leakage at the 0 bar viscosity would not move at all at 40 bar.)
 * TOL_IDEAL: the path flow at given port pressures involves no root. */
static void test_leakage_sees_the_viscosity_of_the_point(void **state)
{
    (void)state;
    cb_design d0 = ref_design, d50 = ref_design;
    d0.barus_alpha = 0.0;
    d50.barus_alpha = 50e-9;
    cb_model *m0, *m50;
    cb_error err;
    assert_int_equal(cb_model_create(&d0, 1.0 * CB_DEG, &m0, &err), CB_OK);
    assert_int_equal(cb_model_create(&d50, 1.0 * CB_DEG, &m50, &err), CB_OK);
    const double p3s[] = {0.0, 40.0};
    for (size_t i = 0; i < 2; i++) {
        const cb_conditions c = booster(200, 20, p3s[i]);
        const cb_point a = solve_with(m0, &c, NULL), b = solve_with(m50, &c, NULL);
        /* at p3 = 0 the filling chambers cavitate: solved all the same */
        assert_status(&a, p3s[i] == 0.0 ? CB_POINT_CAVITATING : CB_POINT_OK);
        assert_status(&b, p3s[i] == 0.0 ? CB_POINT_CAVITATING : CB_POINT_OK);
        const double ratio = pow(b.viscosity / a.viscosity, ref_design.leak_exponent);
        assert_rel(b.q_leak_13 / a.q_leak_13, ratio, TOL_IDEAL);
        if (p3s[i] == 0.0)
            assert_rel(ratio, 1.0, 1e-12);
        else
            assert_rel(ratio, exp(0.4 * 50e-9 * 40e5), 1e-3);
    }
    cb_model_free(m0);
    cb_model_free(m50);
}

/* Hotter oil is thinner (Walther, ASTM D341): the viscosity reported at
 * the point falls strictly from 30 to 50 to 80 degC (VG 46: ~78, ~31, ~12
 * cSt). With the paper's positive eq. 12 exponent, thinner oil also leaks
 * less through the rings. */
static void test_higher_temperature_lowers_viscosity(void **state)
{
    (void)state;
    const double t_c[] = {30.0, 50.0, 80.0};
    cb_point p[3];
    for (int i = 0; i < 3; i++) {
        cb_conditions c = booster(200, 20, 20);
        c.temp = t_c[i] + CB_ZERO_CELSIUS_K;
        p[i] = solve(&c);
        assert_status(&p[i], CB_POINT_OK);
    }
    assert_true(p[0].viscosity > p[1].viscosity && p[1].viscosity > p[2].viscosity);
    assert_true(p[1].viscosity > 15e-6 && p[1].viscosity < 40e-6); /* VG 46 at 50 degC */
    assert_true(p[0].q_leak_13 > p[1].q_leak_13 && p[1].q_leak_13 > p[2].q_leak_13);
}

/* Each loss alone, against the lossless machine at 200 bar, 20 L/min:
 * mechanical losses (throttling, friction, bearing) cost pressure and leave
 * the flows ideal (Q2 = Q1/r exactly: nothing leaks); volumetric losses
 * (leakage, compressibility) cost flow and leave the pressure ideal (the
 * torque balance does not see them; TOL_ROOT). Piston inertia is no loss:
 * its torque has zero mean over the lobe (the grid mean is exactly zero
 * with the mean of the one-sided rho'' limits at the ramp joints), so alone
 * it leaves p2, Q2 and the power balance ideal. */
static void test_each_loss_alone_lowers_p2_or_q2(void **state)
{
    (void)state;
    const double r = area_ratio(&ref_design);
    cb_conditions c = booster(200, 20, 20);
    c.losses = 0;
    const cb_point ideal = solve(&c);
    const struct {
        unsigned mask;
        int mechanical;
    } cases[] = {{CB_LOSS_THROTTLING, 1}, {CB_LOSS_FRICTION, 1}, {CB_LOSS_BEARING, 1},
                 {CB_LOSS_LEAKAGE, 0}, {CB_LOSS_COMPRESSIBILITY, 0}};
    for (size_t i = 0; i < sizeof cases / sizeof *cases; i++) {
        c.losses = cases[i].mask;
        const cb_point p = solve(&c);
        assert_status(&p, CB_POINT_OK);
        if (cases[i].mechanical) {
            assert_true(p.p2 < ideal.p2);
            assert_rel(p.q2, c.q1 / r, TOL_IDEAL);
        } else {
            assert_true(p.q2 < ideal.q2);
            assert_rel(p.p2, ideal.p2, TOL_ROOT);
        }
        assert_true(p.efficiency < ideal.efficiency);
        assert_true(cb_losses_total(&p.losses) > 0.0);
    }
    c.losses = CB_LOSS_INERTIA;
    const cb_point p = solve(&c);
    assert_status(&p, CB_POINT_OK);
    assert_rel(p.p2, ideal.p2, TOL_ROOT);
    assert_rel(p.q2, ideal.q2, TOL_IDEAL);
    assert_true(fabs(p.balance_error) <= TOL_ROOT);
}

/* Flow continuity (the solver's first condition) sets the
 * speed: the feed is the motor displacement plus what the head dead volume
 * takes at each switch plus what leaks out of P1,
 *   Q1 = D_M n + Q_comp,head + q_leak_13 - q_leak_21,
 * and the delivery is the pump displacement less the foot's compression and
 * the leaks into the machine from P2,
 *   Q2 = D_P n - Q_comp,foot - q_leak_23 - q_leak_21,
 * with D_M, D_P the kinematic displacements of the design summary (summed
 * over the outward strokes of the tables, not the solver's port
 * coefficients: this checks that the head chamber is on P1 exactly while
 * its piston moves out). Exact in the model: TOL_IDEAL (of Q1; the sums
 * cancel little). (Volume conservation is checked angle by angle in
 * test_volume_is_conserved_at_every_angle.) So the speed is roughly Q1/D_M: within
 * [0.9, 1] of it from 2 to 60 L/min at 200 bar, and the fraction rises with
 * Q1 (the leakage, set by the pressures, is a smaller share of a larger
 * flow; compression is a fixed share). */
static void test_feed_flow_continuity_sets_the_speed(void **state)
{
    (void)state;
    cb_design_summary s;
    cb_error err;
    assert_int_equal(cb_design_summarize(&ref_design, 1.0 * CB_DEG, &s, &err), CB_OK);
    const double q1s[] = {2, 5, 10, 20, 40, 60};
    double last = 0.0;
    for (size_t i = 0; i < 6; i++) {
        const cb_conditions c = booster(200, q1s[i], 20);
        const cb_point p = solve(&c);
        assert_status(&p, CB_POINT_OK);
        const double n = p.speed_rpm / 60.0;
        /* the P2 -> P1 leak, a volume at P2, arrives with the same mass */
        const double r21 = oil_density(&p, p.p2) / oil_density(&p, p.p1);
        assert_rel_msg(s.motor_displacement * n + p.q_comp_head + p.q_leak_13 - p.q_leak_21 * r21,
                       p.q1, TOL_IDEAL, "P1 continuity");
        assert_rel_msg(s.pump_displacement * n - p.q_comp_foot - p.q_leak_23 - p.q_leak_21,
                       p.q2, TOL_IDEAL * p.q1 / p.q2, "P2 continuity");
        const double f = s.motor_displacement * n / p.q1;
        if (!(f > 0.9 && f <= 1.0))
            fail_msg("speed %.1f rpm at %g L/min is %.4f of Q1/D_M", p.speed_rpm, q1s[i], f);
        assert_true(f > last);
        last = f;
    }
}

/* ---- operating regions (paper §4.2, fig. 16) ------------------------------ */

/* High flow at low inlet pressure: the losses at 2300 rpm exceed what 40 bar
 * can drive even with no pressure rise: inoperable, with no boosted flow and
 * zero efficiency (paper: "efficiency equal to zero"), the block at rest and
 * a reason given. */
static void test_high_flow_low_pressure_is_inoperable(void **state)
{
    (void)state;
    const cb_conditions c = booster(40, 80, 20);
    const cb_point p = solve(&c);
    assert_status(&p, CB_POINT_INOPERABLE);
    assert_true(p.efficiency == 0.0);
    assert_true(p.q2 == 0.0);
    assert_true(p.speed_rpm == 0.0);
    /* no boosted power: the feed can only leave at p3 (Q3 = Q1) */
    assert_true(p.power_out == p.p3 * p.q3);
    assert_true(p.q3 == p.q1);
    assert_true(strlen(p.reason) > 0);
    assert_point_finite(&p);
}

/* Between inoperable and useful lies the counter-productive band (fig. 16
 * grey): the machine turns and delivers, but p2 < p1. Walking p1 up at
 * Q1 = 60 L/min from 58 bar (inoperable there; the lower corner is
 * test_inoperable_corner_has_no_spurious_not_converged) the statuses run inoperable -> counterproductive -> ok, the
 * counterproductive points having 0 < p2/p1 < 1 with flow and efficiency
 * above zero, and the ok points above p2/p1 >= 1: the ratio crosses 1 where
 * the status changes. The band must be found (>= 2 bar wide). */
static void test_ratio_below_one_is_counterproductive(void **state)
{
    (void)state;
    int phase = 0, n_cp = 0; /* 0 inoperable, 1 counterproductive, 2 ok */
    double last_cp_ratio = 0.0, first_ok_ratio = 0.0;
    for (double p1 = 58; p1 <= 110; p1 += 1) {
        const cb_conditions c = booster(p1, 60, 20);
        const cb_point p = solve(&c);
        char buf[400];
        describe(&p, buf, sizeof buf);
        if (p1 == 58 && p.status != CB_POINT_INOPERABLE)
            fail_msg("the walk should start in the inoperable region: %s", buf);
        if (p.status == CB_POINT_INOPERABLE) {
            if (phase != 0)
                fail_msg("inoperable above a working point: %s", buf);
        } else if (p.status == CB_POINT_COUNTERPRODUCTIVE) {
            if (phase == 2)
                fail_msg("counterproductive above an ok point: %s", buf);
            phase = 1;
            n_cp++;
            if (!(p.pressure_ratio > 0.0 && p.pressure_ratio < 1.0 && p.q2 > 0.0 &&
                  p.efficiency > 0.0))
                fail_msg("counterproductive point with ratio %g, Q2 %g, eta %g: %s",
                         p.pressure_ratio, p.q2, p.efficiency, buf);
            last_cp_ratio = p.pressure_ratio;
        } else if (p.status == CB_POINT_OK) {
            if (phase != 2)
                first_ok_ratio = p.pressure_ratio;
            phase = 2;
            if (!(p.pressure_ratio >= 1.0))
                fail_msg("ok point with p2/p1 = %g: %s", p.pressure_ratio, buf);
        } else {
            fail_msg("unexpected status along p1 at 60 L/min: %s", buf);
        }
    }
    if (n_cp < 2 || phase != 2)
        fail_msg("no counterproductive band found (%d points, final phase %d)", n_cp, phase);
    assert_true(last_cp_ratio < 1.0 && first_ok_ratio >= 1.0);
    assert_true(first_ok_ratio - last_cp_ratio < 0.05); /* crossing within a 1-bar step */
}

/* A displacement ratio D_M/D_P = A_a/A_f below 1 (foot 20 mm in a 24.6 mm
 * head: r = 0.513) cannot boost: the lossless law p2 - p3 = r (p1 - p3)
 * lowers the pressure, and eq. 14 (which counts the P3 feed as free) would
 * report an efficiency above 1. Used as a booster it is refused before any
 * solve, naming the key, its value and the largest foot diameter that gives
 * r >= 1 (d_head / sqrt 2); turned the other way (a reducer: P2 feeds, P1
 * delivers) the same machine raises the pressure, p1 > p2, and is solved. */
static void test_displacement_ratio_below_one_is_refused_as_a_booster(void **state)
{
    (void)state;
    cb_design d;
    cb_design_reference(&d);
    d.foot_diameter = 20.0 * CB_MM;
    cb_error err = {0};
    cb_model *m = NULL;
    assert_int_equal(cb_model_create(&d, 1.0 * CB_DEG, &m, &err), CB_OK);
    const double r = area_ratio(&d);
    assert_true(r < 1.0);
    const cb_conditions c = booster(200, 20, 20);
    cb_point p;
    assert_int_equal(cb_point_solve(m, &c, &p, NULL, &err), CB_ERR_GEOMETRY);
    assert_contains(err.message, "D_M/D_P");
    assert_string_equal(err.param, "piston.foot_diameter_mm");
    assert_true(err.has_value && err.has_range);
    assert_rel(err.value, 20.0, 1e-12);
    assert_rel(err.max, d.head_diameter / CB_MM / sqrt(2.0), 1e-12);
    /* the bound is the right one: at the largest foot diameter r = 1 */
    cb_design edge = d;
    edge.foot_diameter = err.max * CB_MM;
    assert_rel(area_ratio(&edge), 1.0, 1e-12);
    /* the same machine as a reducer boosts from P2 to P1 */
    const cb_conditions rc = reducer(100, 20, 20);
    const cb_point q = solve_with(m, &rc, NULL);
    if (q.status == CB_POINT_OK || q.status == CB_POINT_COUNTERPRODUCTIVE)
        assert_true(q.p1 > q.p2);
    else
        fail_msg("reducer with r = %g: status %s (%s)", r, cb_point_status_name(q.status), q.reason);
    cb_model_free(m);
}

/* With p3 = 0 at 60 L/min (1700 rpm) the drop into the filling chambers
 * takes them below the cavitation pressure (vapour pressure 0.2 bar abs =
 * -0.81 bar gauge): cavitating, min_chamber_pressure reported at p_cav (the
 * oil cannot go lower; the model's suction below it is not a pressure), and the p3
 * that would avoid it, min_p3, is above the p3 given. min_p3 is that
 * threshold: 0.1 bar above it the same point does not cavitate, 0.1 bar
 * below it still does (margin: min_p3 itself drifts < 0.01 bar with p3
 * through the oil properties at p3). */
static void test_low_p3_cavitates_and_min_p3_is_the_threshold(void **state)
{
    (void)state;
    const double p_cav = cavitation_pressure(&ref_design);
    const cb_conditions c = booster(200, 60, 0);
    const cb_point p = solve(&c);
    assert_status(&p, CB_POINT_CAVITATING);
    assert_true(fabs(p.min_chamber_pressure - p_cav) < 1e-9 * fabs(p_cav));
    assert_true(p.min_p3 > p.p3);
    assert_contains(p.reason, "cavitation");
    const cb_conditions above = booster(200, 60, p.min_p3 / CB_BAR + 0.1);
    const cb_conditions below = booster(200, 60, p.min_p3 / CB_BAR - 0.1);
    const cb_point a = solve(&above), b = solve(&below);
    assert_status(&a, CB_POINT_OK);
    assert_true(a.min_chamber_pressure >= p_cav);
    assert_status(&b, CB_POINT_CAVITATING);
}

/* The two numbers of a cavitation reason, "would need A bar" and "... B
 * bar" (the cavitation pressure), and the advised p3 after `advice` (or
 * NAN): parsed from the text, since the text is what the user acts on. */
static void parse_cavitation(const char *reason, double *need, double *cav, const char *advice,
                             double *p3)
{
    const char *a = strstr(reason, "would need ");
    if (!a || sscanf(a, "would need %lf bar", need) != 1)
        fail_msg("no \"would need A bar\" in \"%s\"", reason);
    const char *b = strstr(a, "cavitation");
    b = b ? strpbrk(b, "-0123456789") : NULL;
    if (!b || sscanf(b, "%lf", cav) != 1)
        fail_msg("no cavitation pressure in \"%s\"", reason);
    *p3 = NAN;
    const char *c = advice ? strstr(reason, advice) : NULL;
    if (c && sscanf(c + strlen(advice), "%lf", p3) != 1)
        fail_msg("no p3 after \"%s\" in \"%s\"", advice, reason);
}

/* A cavitation advice never contradicts itself. Chambers filling from P3
 * (p3 = 0, 60 L/min) sit at p3 minus their drop: the reason advises a p3
 * above the given one, and at the advised p3 (as printed) the point no
 * longer cavitates; the chamber's need is printed below the cavitation
 * pressure, with as many digits as it takes to tell them apart (0.001 bar
 * below the threshold, where two decimals would print the same -0.81). A
 * chamber filling from P1 through a 1 mm P1 channel sits at p1 minus the
 * P1 drop: raising p3 does not help (20 -> 60 bar, still cavitating), so
 * the reason advises no p3 and says what does help, less flow (8 L/min
 * no longer cavitates). */
static void test_cavitation_advice_is_true(void **state)
{
    (void)state;
    double need, cav, p3;
    const cb_conditions c0 = booster(200, 60, 0);
    const cb_point p = solve(&c0);
    assert_status(&p, CB_POINT_CAVITATING);
    parse_cavitation(p.reason, &need, &cav, "raise p3 to at least ", &p3);
    assert_true(need < cav);
    assert_true(p3 > c0.p3 / CB_BAR);
    const cb_conditions c1 = booster(200, 60, p3);
    const cb_point q = solve(&c1);
    if (q.status == CB_POINT_CAVITATING)
        fail_msg("at the advised p3 = %g bar the point still cavitates: %s", p3, q.reason);
    /* just below the threshold: the need and the cavitation pressure differ as printed */
    const cb_conditions c2 = booster(200, 60, p.min_p3 / CB_BAR - 0.001);
    const cb_point r = solve(&c2);
    assert_status(&r, CB_POINT_CAVITATING);
    parse_cavitation(r.reason, &need, &cav, "raise p3 to at least ", &p3);
    if (!(need < cav))
        fail_msg("\"%s\" does not read as below", r.reason);
    assert_true(p3 > c2.p3 / CB_BAR);

    cb_design d = ref_design;
    d.port[0].channel_diameter = 1.0 * CB_MM;
    cb_model *m = NULL;
    cb_error err = {0};
    assert_int_equal(cb_model_create(&d, 1.0 * CB_DEG, &m, &err), CB_OK);
    const double p3s[2] = {20.0, 60.0};
    for (int i = 0; i < 2; i++) {
        const cb_conditions c = booster(200, 20, p3s[i]);
        const cb_point s = solve_with(m, &c, NULL);
        assert_status(&s, CB_POINT_CAVITATING);
        assert_contains(s.reason, "filling from P1");
        assert_contains(s.reason, "p3 does not");
        if (strstr(s.reason, "raise p3"))
            fail_msg("p3 %g bar: \"%s\" advises raising p3", p3s[i], s.reason);
        parse_cavitation(s.reason, &need, &cav, NULL, &p3);
        assert_true(need < cav);
    }
    const cb_conditions less = booster(200, 8, 20);
    const cb_point t = solve_with(m, &less, NULL);
    if (t.status == CB_POINT_CAVITATING)
        fail_msg("less flow should help: %s", t.reason);
    cb_model_free(m);
}

/* The number after `key` in a warning clause (the value), and the one
 * after "above " that follows it (the bound). */
static void parse_clause(const char *text, const char *key, double *value, double *bound)
{
    const char *a = strstr(text, key);
    if (!a || sscanf(a + strlen(key), "%lf", value) != 1)
        fail_msg("no \"%s<number>\" in \"%s\"", key, text);
    const char *b = strstr(a, "above ");
    b = b ? strpbrk(b, "0123456789") : NULL;
    if (!b || sscanf(b, "%lf", bound) != 1)
        fail_msg("no bound after \"%s\" in \"%s\"", key, text);
}

/* A piston/bore friction file with one curve up to S = s_top (m). */
static void write_pb_file(const char *path, double s_top)
{
    FILE *f = fopen(path, "w");
    assert_non_null(f);
    fprintf(f, "p_star_mpa,s,cof\n1,1e-13,0.12\n1,1e-12,0.10\n1,%g,0.06\n", s_top);
    assert_int_equal(fclose(f), 0);
}

/* Points outside the ranges the sub-models were fitted or checked for keep
 * their status and carry warnings, each clause with a value on the far
 * side of its bound (as printed):
 *  - the reference point (200 bar, 20 L/min) and the 80 L/min corner at
 *    200 bar: none;
 *  - p1 2000 bar: p2 above the lossless machine's highest port pressure at
 *    twice the rated 200 bar (20 + r (400 - 20) = 1260 bar), and the
 *    roller/bushing load beyond the 60 MPa top node of its family: still
 *    a solved status, two warnings, names in bit order;
 *  - 100 L/min at 300 bar: the block speed above 4 x the rated 20 L/min's
 *    ideal speed (4 x 572.7 rpm, from D_M of cb_design_summarize);
 *  - a piston/bore curve whose data end at S = 1e-10 m (the piston's
 *    working S reaches ~1e-8 m at 20 L/min): its S warning; the same curve
 *    extended to 1e-3 m: none;
 *  - an inoperable point (50 bar, 80 L/min): none (nothing was solved). */
static void test_warnings_mark_points_outside_the_fitted_ranges(void **state)
{
    (void)state;
    double v, b;
    const cb_conditions c_ref = booster(200, 20, 20), c_corner = booster(200, 80, 20);
    const cb_point ref = solve(&c_ref), corner = solve(&c_corner);
    assert_int_equal(ref.warnings, 0);
    assert_int_equal(ref.warning_count, 0);
    assert_string_equal(ref.warning_names, "");
    assert_string_equal(ref.warning_text, "");
    assert_int_equal(corner.warnings, 0);

    const cb_conditions c_hi = booster(2000, 20, 20);
    const cb_point hi = solve(&c_hi);
    assert_true(hi.status == CB_POINT_OK || hi.status == CB_POINT_COUNTERPRODUCTIVE ||
                hi.status == CB_POINT_CAVITATING);
    assert_int_equal(hi.warnings, CB_WARN_PRESSURE | CB_WARN_RB_LOAD);
    assert_int_equal(hi.warning_count, 2);
    assert_string_equal(hi.warning_names, "pressure,roller_bushing_load");
    parse_clause(hi.warning_text, "p2 ", &v, &b);
    const double r = area_ratio(&ref_design), pr = 2.0 * ref_design.rated_pressure / CB_BAR;
    assert_rel(b, 20.0 + r * (pr - 20.0), 1e-3);
    assert_rel(v, hi.p2 / CB_BAR, 1e-3);
    assert_true(v > b);
    parse_clause(hi.warning_text, "p* up to ", &v, &b);
    assert_true(v > b && b == 60.0);

    cb_design_summary sum;
    cb_error err = {0};
    assert_int_equal(cb_design_summarize(&ref_design, 1.0 * CB_DEG, &sum, &err), CB_OK);
    const double n_max = 4.0 * ref_design.rated_flow / sum.motor_displacement * 60.0; /* rpm */
    const cb_conditions c_fast = booster(300, 100, 20);
    const cb_point fast = solve(&c_fast);
    assert_true(fast.speed_rpm > n_max);
    assert_true(fast.warnings & CB_WARN_SPEED);
    parse_clause(fast.warning_text, "block speed ", &v, &b);
    assert_rel(b, n_max, 1e-3);
    assert_true(v > b);

    char path[] = "/tmp/cb_test_point_pb_XXXXXX";
    const int fd = mkstemp(path);
    assert_true(fd >= 0);
    close(fd);
    const double tops[2] = {1e-10, 1e-3};
    for (int i = 0; i < 2; i++) {
        write_pb_file(path, tops[i]);
        cb_design d = ref_design;
        assert_int_equal(cb_design_set_text(&d, "friction.piston_bore_file", path, &err), CB_OK);
        cb_model *m = NULL;
        if (cb_model_create(&d, 1.0 * CB_DEG, &m, &err) != CB_OK)
            fail_msg("model with %s: %s", path, err.message);
        const cb_point q = solve_with(m, &c_ref, NULL);
        if (i == 0) {
            if (!(q.warnings & CB_WARN_PB_SOMMERFELD))
                fail_msg("S beyond 1e-10 m not warned: \"%s\"", q.warning_text);
            parse_clause(q.warning_text, "S up to ", &v, &b);
            assert_true(v > b);
            assert_rel(b, 1e-10, 1e-6);
        } else {
            assert_int_equal(q.warnings & CB_WARN_PB_SOMMERFELD, 0);
        }
        cb_model_free(m);
    }
    remove(path);

    const cb_conditions c_dead = booster(50, 80, 20);
    const cb_point dead = solve(&c_dead);
    assert_status(&dead, CB_POINT_INOPERABLE);
    assert_int_equal(dead.warnings, 0);
    assert_string_equal(dead.warning_names, "");
    for (int i = 0; i < CB_WARN_COUNT; i++)
        assert_non_null(cb_point_warning_name(i));
    assert_null(cb_point_warning_name(CB_WARN_COUNT));
}

/* Where the forward relation is not monotonic, an inverse form says so and
 * which solution it returned. Constructed case: both friction curves x 6
 * (friction that outgrows the drive): at Q1 = 20 L/min the forward p2(p1)
 * rises to ~254 bar near p1 = 500 bar and falls beyond (p2 220 bar at
 * 700 bar), so p2 = 200 bar is delivered at two feed pressures. The
 * bench form (Q1, p2 known) returns one, names the others, and each named
 * one is a solution: the forward point at that p1 gives p2 = 200 bar
 * (0.1 bar: the root is refined to ~1e-3 of its scan cell, ~15 bar).
 * The reference design at the same form is monotonic: no such note. */
static void test_inverse_forms_report_several_solutions(void **state)
{
    (void)state;
    cb_design d = ref_design;
    d.rb_scale = 6.0;
    d.pb_scale = 6.0;
    cb_model *m = NULL;
    cb_error err = {0};
    assert_int_equal(cb_model_create(&d, 1.0 * CB_DEG, &m, &err), CB_OK);
    cb_conditions c;
    cb_conditions_default(&c);
    c.form = CB_FORM_Q1_P2;
    c.q1 = 20.0 * CB_LPM;
    c.p2 = 200.0 * CB_BAR;
    const cb_point p = solve_with(m, &c, NULL);
    assert_true(p.status == CB_POINT_OK || p.status == CB_POINT_COUNTERPRODUCTIVE);
    if (!(p.warnings & CB_WARN_MULTIPLE_SOLUTIONS))
        fail_msg("no multiple-solutions warning: p1 %g bar, \"%s\"", p.p1 / CB_BAR, p.reason);
    assert_contains(p.reason, "not monotonic");
    assert_contains(p.warning_text, "not monotonic");
    int k = 0;
    double returned = 0.0, other = 0.0;
    const char *t = strstr(p.reason, "not monotonic: ");
    assert_non_null(t);
    assert_int_equal(sscanf(t, "not monotonic: %d values of p1 balance the torque here; p1 = %lf", &k, &returned), 2);
    assert_int_equal(k, 2);
    assert_rel(returned, p.p1 / CB_BAR, 1e-4);
    const char *o = strstr(t, " near ");
    assert_non_null(o);
    assert_int_equal(sscanf(o, " near %lf", &other), 1);
    assert_true(fabs(other - returned) > 50.0);
    /* which one: the text says lowest or highest, and it is */
    assert_contains(p.reason, other > returned ? "is the lowest" : "is the highest");
    const double p1s[2] = {returned, other};
    for (int i = 0; i < 2; i++) {
        const cb_conditions f = booster(p1s[i], 20, 20);
        const cb_point q = solve_with(m, &f, NULL);
        if (!(fabs(q.p2 / CB_BAR - 200.0) < 0.1))
            fail_msg("p1 %g bar named as a solution gives p2 %g bar, not 200", p1s[i], q.p2 / CB_BAR);
    }
    cb_model_free(m);
    /* monotonic: the reference at 20 L/min, 450 bar delivered */
    c.p2 = 450.0 * CB_BAR;
    const cb_point r = solve(&c);
    assert_status(&r, CB_POINT_OK);
    assert_int_equal(r.warnings & CB_WARN_MULTIPLE_SOLUTIONS, 0);
    assert_null(strstr(r.reason, "monotonic"));
}

/* The paper's test point (§4: 200 bar, 20 L/min, p3 20 bar, 50 degC) is a
 * working point, and its numbers are what a designer expects:
 * pressure ratio below the ideal 3.036 and above 1.5; efficiency below the
 * ideal 0.9306 and above 0.4; Q2 ripple between 0.5 and 15 % (paper: about
 * +-3 %); total internal leakage 1-10 % of Q2; compressibility flow 1-10 %
 * of D_P n. */
static void test_reference_point_magnitudes(void **state)
{
    (void)state;
    const double r = area_ratio(&ref_design);
    const cb_conditions c = booster(200, 20, 20);
    const cb_point p = solve(&c);
    assert_status(&p, CB_POINT_OK);
    const double ideal_ratio = (c.p3 + r * (c.p1 - c.p3)) / c.p1;
    assert_rel(ideal_ratio, 3.0364, 1e-4);
    assert_true(p.pressure_ratio < ideal_ratio && p.pressure_ratio > 1.5);
    assert_rel(p.efficiency_ideal, 0.93064, 1e-4);
    assert_true(p.efficiency < p.efficiency_ideal && p.efficiency > 0.4);
    assert_true(p.q2_ripple_pct > 0.5 && p.q2_ripple_pct < 15.0);
    const double leak = p.q_leak_13 + p.q_leak_23 + p.q_leak_21;
    assert_true(leak / p.q2 > 0.01 && leak / p.q2 < 0.10);
    cb_design_summary s;
    cb_error err;
    assert_int_equal(cb_design_summarize(&ref_design, 1.0 * CB_DEG, &s, &err), CB_OK);
    const double dpn = s.pump_displacement * p.speed_rpm / 60.0;
    const double comp = p.q_comp_head + p.q_comp_foot;
    assert_true(comp / dpn > 0.01 && comp / dpn < 0.10);
}

/* The compressibility flows are eq. 13 at the documented switch volumes:
 * N_P N_L = 12 switches per revolution into each high-pressure port, the
 * foot switching P3 -> P2 at the outer dead centre with V_D,F = V_0,F +
 * A_f h, the head P3 -> P1 at the inner one with V_0,H, each through
 * p_k - p3 with the secant bulk modulus between p3 and p_k:
 *   Q_comp,foot = 12 n V_D,F (p2 - p3) / beta(p3, p2)
 *   Q_comp,head = 12 n V_0,H (p1 - p3) / beta(p3, p1).
 * With zero timing advance the switches fall on the dead centres of the
 * grid, so this holds to 1e-6 (V_D,F uses the table's lift there: round-off
 * of rho). A wrong switch count, volume or modulus is off by > 5 %. */
static void test_compressibility_flow_is_eq13_at_the_switch_volumes(void **state)
{
    (void)state;
    cb_fluid f;
    cb_error err;
    assert_int_equal(cb_fluid_from_design(&f, &ref_design, &err), CB_OK);
    const double af = M_PI * ref_design.foot_diameter * ref_design.foot_diameter / 4.0;
    const double vdf = ref_design.foot_dead_volume + af * ref_design.stroke;
    const double pts[][2] = {{200, 20}, {350, 8}, {100, 45}};
    for (size_t i = 0; i < 3; i++) {
        const cb_conditions c = booster(pts[i][0], pts[i][1], 20);
        const cb_point p = solve(&c);
        const double n = p.speed_rpm / 60.0, tk = c.temp;
        const double b2 = cb_fluid_secant_bulk_modulus(&f, tk, p.p3, p.p2);
        const double b1 = cb_fluid_secant_bulk_modulus(&f, tk, p.p3, p.p1);
        assert_rel(p.q_comp_foot, 12.0 * n * vdf * (p.p2 - p.p3) / b2, 1e-6);
        assert_rel(p.q_comp_head, 12.0 * n * ref_design.head_dead_volume * (p.p1 - p.p3) / b1,
                   1e-6);
    }
}

/* ---- inverse forms --------------------------------------------------------- */

/* Which of p1, Q1, p2, Q2 each form of cb_conditions takes. */
static const int form_given[4][4] = {
    [CB_FORM_P1_Q1] = {1, 1, 0, 0},
    [CB_FORM_P2_Q2] = {0, 0, 1, 1},
    [CB_FORM_Q1_P2] = {0, 1, 1, 0},
    [CB_FORM_Q2_P1] = {1, 0, 0, 1},
};

/* The point of conditions c solved forward, then in every other form: of
 * the solution {p1, Q1, p2, Q2} (the pair c gives, the pair it found), the
 * two values that form takes are given (the other two zeroed), and the
 * solver must find the other two, status ok, to TOL_INVERSE. */
static void check_inverse_forms(const cb_conditions c)
{
    const cb_point f = solve(&c);
    assert_status(&f, CB_POINT_OK);
    const double in[4] = {c.p1, c.q1, c.p2, c.q2}, out[4] = {f.p1, f.q1, f.p2, f.q2};
    double x[4];
    for (int k = 0; k < 4; k++)
        x[k] = form_given[c.form][k] ? in[k] : out[k];
    static const char *const name[4] = {"p1", "Q1", "p2", "Q2"};
    for (int form = CB_FORM_P1_Q1; form <= CB_FORM_Q2_P1; form++) {
        if (form == (int)c.form)
            continue;
        const int *g = form_given[form];
        cb_conditions b = c;
        b.form = (cb_point_form)form;
        b.p1 = g[0] ? x[0] : 0.0;
        b.q1 = g[1] ? x[1] : 0.0;
        b.p2 = g[2] ? x[2] : 0.0;
        b.q2 = g[3] ? x[3] : 0.0;
        const cb_point p = solve(&b);
        assert_status(&p, CB_POINT_OK);
        const double got[4] = {p.p1, p.q1, p.p2, p.q2};
        for (int k = 0; k < 4; k++)
            if (!g[k])
                assert_rel_msg(got[k], x[k], TOL_INVERSE, name[k]);
    }
}

/* The same equations solved for other known pairs give back the forward
 * solution: from (p1, Q1) -> (p2, Q2), the forms (p2, Q2) -> p1, Q1;
 * (Q1, p2) -> p1, Q2 (the test bench: flow set, orifice sets p2); and
 * (Q2, p1) -> p2, Q1 reproduce it to TOL_INVERSE, at four points across the
 * map, all ok. */
static void test_inverse_forms_reproduce_the_forward_solution(void **state)
{
    (void)state;
    const double pts[][2] = {{200, 20}, {300, 10}, {120, 40}, {380, 5}};
    for (size_t i = 0; i < 4; i++)
        check_inverse_forms(booster(pts[i][0], pts[i][1], 20));
}

/* The reducer likewise: from (p2, Q2) feeding -> (p1, Q1) delivered, the
 * forms (p1, Q1) -> p2, Q2; (Q1, p2) -> p1; (Q2, p1) -> p2 reproduce it to
 * TOL_INVERSE. */
static void test_reducer_inverse_forms_reproduce_the_forward_solution(void **state)
{
    (void)state;
    const double pts[][2] = {{600, 6}, {300, 3}, {850, 10}};
    for (size_t i = 0; i < 3; i++)
        check_inverse_forms(reducer(pts[i][0], pts[i][1], 20));
}

/* ---- the solution itself --------------------------------------------------- */

/* Angle-resolved output (paper §3.5: "flow and pressure values in function of
 * the cylinder-block's angular position") is physical: theta runs 0..2 pi in
 * steps x lobes equal steps; chamber pressures are finite and within [p_cav,
 * p2 + 200 bar] at this ok point; ports are head 1/3, foot 2/3; chamber
 * volumes at least the dead volumes. (That the record's flows carry the
 * means is the volume and mass conservation below.) */
static void test_angle_record_agrees_with_the_means(void **state)
{
    (void)state;
    cb_point_angles a;
    cb_error err;
    assert_int_equal(cb_point_angles_create(ref_model, &a, &err), CB_OK);
    assert_int_equal(a.steps, cb_model_steps(ref_model) * ref_design.lobes);
    assert_int_equal(a.pistons, ref_design.pistons);
    const double p_cav = cavitation_pressure(&ref_design);
    const cb_conditions conds[] = {booster(200, 20, 20), booster(350, 45, 20),
                                   reducer(600, 6, 20)};
    for (size_t ci = 0; ci < 3; ci++) {
        const cb_point p = solve_with(ref_model, &conds[ci], &a);
        assert_status(&p, CB_POINT_OK);
        const int n = a.steps, np = a.pistons;
        for (int j = 0; j < n; j++) {
            assert_rel(a.theta[j], j * 2.0 * M_PI / n, 1e-12);
            for (int i = 0; i < np; i++) {
                const int o = j * np + i;
                if (!(isfinite(a.p_head[o]) && isfinite(a.p_foot[o]) &&
                      a.p_head[o] >= p_cav && a.p_foot[o] >= p_cav &&
                      a.p_head[o] <= p.p2 + 200 * CB_BAR && a.p_foot[o] <= p.p2 + 200 * CB_BAR))
                    fail_msg("chamber pressures %g / %g bar at step %d piston %d",
                             a.p_head[o] / CB_BAR, a.p_foot[o] / CB_BAR, j, i);
                assert_true(a.port_head[o] == 1 || a.port_head[o] == 3);
                assert_true(a.port_foot[o] == 2 || a.port_foot[o] == 3);
                assert_true(a.v_head[o] >= ref_design.head_dead_volume * (1.0 - 1e-12));
                assert_true(a.v_foot[o] >= ref_design.foot_dead_volume * (1.0 - 1e-12));
            }
        }
    }
    cb_point_angles_free(&a);
}

/* Volume is conserved at every angle: with the compressibility off (the only
 * loss that stores oil), what enters the machine through P1, P2 and P3 fills
 * the chambers, sum_ports Q_in(theta) = omega dV/dtheta with V the total
 * chamber volume sum_i (V_head,i + V_foot,i). The port flows of the angle
 * record (kinematic chamber flows routed to their ports, ring and land
 * leakage, each in through one port and out through another) are
 * integrated over the revolution (trapezoid rule in theta, / omega) and
 * compared with the recorded volumes, which come from the lift rho - r_b,
 * not from the flows. Booster at two points and the reducer (omega < 0:
 * the block turns the other way, the same relation). Tolerance: 1e-9 of
 * one piston's swept volume (A_a + A_f) h -- the trapezoid rule is exact
 * where rho' is linear (the ramps' constant accelerations) and the
 * reference's ramp joints fall on grid nodes, so only round-off remains
 * (~1e-15 seen); a flow counted at the wrong sign, a leak counted once, or
 * a chamber left out is off by O(1e-2..1). */
/* Mass is conserved over the ports with the compressibility on: the oil a
 * chamber's compression draws from P1 or P2 (a volume at the high port) is
 * returned to P3 by its expansion as a larger volume at p3 (V_D rho_k /
 * rho_3 - V_D), the kinematic displacement passes at each port's density,
 * and each leak keeps its mass from one port to another. Over a revolution
 * of the angle record, sum_k rho_k Q_k,in = 0 to 1e-9 of rho Q1 (the
 * densities from the fluid model at the port pressures, the flows the
 * record's), and so for the point's mean flows; the volumes do not
 * balance (the oil leaves P2 compressed and P3 expanded: Q1 - Q2 - Q3 is
 * -0.07 L/min at the reference point, above 0.03 L/min at each point
 * here). Reference design with 3 x the ring and land leakage and 2 x the
 * dead volumes, so that neither flow is small; booster at two points and
 * the reducer. */
static void test_mass_is_conserved_over_the_ports_with_compressibility(void **state)
{
    (void)state;
    cb_design d = ref_design;
    d.head_ring_alpha *= 3.0;
    d.foot_ring_alpha *= 3.0;
    d.dist_alpha_13 *= 3.0;
    d.dist_alpha_23 *= 3.0;
    d.dist_alpha_21 *= 3.0;
    d.head_dead_volume *= 2.0;
    d.foot_dead_volume *= 2.0;
    cb_model *m;
    cb_error err;
    assert_int_equal(cb_model_create(&d, 1.0 * CB_DEG, &m, &err), CB_OK);
    cb_point_angles a;
    assert_int_equal(cb_point_angles_create(m, &a, &err), CB_OK);
    const cb_conditions conds[] = {booster(200, 20, 20), booster(350, 45, 20), reducer(600, 6, 20)};
    for (size_t ci = 0; ci < 3; ci++) {
        const cb_point p = solve_with(m, &conds[ci], &a);
        assert_status(&p, CB_POINT_OK);
        const double s1 = conds[ci].reverse ? -1.0 : 1.0;
        const double r1 = oil_density(&p, p.p1), r2 = oil_density(&p, p.p2), r3 = oil_density(&p, p.p3);
        double mass = 0.0;
        for (int j = 0; j < a.steps; j++)
            mass += r1 * s1 * a.q_port1[j] - r2 * s1 * a.q_port2[j] - r3 * a.q_port3[j];
        mass /= a.steps;
        const double scale = r1 * p.q1;
        if (!(fabs(mass) <= 1e-9 * scale))
            fail_msg("record: net mass into the machine %g of rho Q1", mass / scale);
        const double mean = r1 * s1 * p.q1 - r2 * s1 * p.q2 - r3 * p.q3;
        if (!(fabs(mean) <= 1e-9 * scale))
            fail_msg("point: net mass into the machine %g of rho Q1", mean / scale);
        const double volume = s1 * p.q1 - s1 * p.q2 - p.q3;
        if (!(fabs(volume) > 0.03 * CB_LPM))
            fail_msg("volume imbalance %g L/min: the compressibility is not exercised", volume / CB_LPM);
    }
    cb_point_angles_free(&a);
    cb_model_free(m);
}

static void test_volume_is_conserved_at_every_angle(void **state)
{
    (void)state;
    cb_point_angles a;
    cb_error err;
    assert_int_equal(cb_point_angles_create(ref_model, &a, &err), CB_OK);
    const cb_conditions conds[] = {booster(200, 20, 20), booster(350, 45, 20),
                                   reducer(600, 6, 20)};
    const double af = M_PI * ref_design.foot_diameter * ref_design.foot_diameter / 4.0;
    const double ah = M_PI * ref_design.head_diameter * ref_design.head_diameter / 4.0;
    const double swept = (ah - af + af) * ref_design.stroke;
    for (size_t ci = 0; ci < 3; ci++) {
        cb_conditions c = conds[ci];
        c.losses = CB_LOSS_ALL & ~CB_LOSS_COMPRESSIBILITY;
        const cb_point p = solve_with(ref_model, &c, &a);
        assert_status(&p, CB_POINT_OK);
        assert_true(p.q_leak_13 > 0.0); /* leakage is on: its routing is checked */
        const int n = a.steps, np = a.pistons;
        const double s1 = c.reverse ? -1.0 : 1.0;
        const double dtheta = 2.0 * M_PI / n;
        double v0 = 0.0, in_prev = 0.0, flowed = 0.0, worst = 0.0;
        for (int jj = 0; jj <= n; jj++) {
            const int j = jj % n;
            /* into the machine: the record gives feed into, delivery out of */
            const double in = s1 * a.q_port1[j] - s1 * a.q_port2[j] - a.q_port3[j];
            double v = 0.0;
            for (int i = 0; i < np; i++)
                v += a.v_head[j * np + i] + a.v_foot[j * np + i];
            if (jj == 0)
                v0 = v;
            else
                flowed += 0.5 * (in + in_prev) * dtheta / p.omega;
            worst = fmax(worst, fabs((v - v0) - flowed));
            in_prev = in;
        }
        if (!(worst <= 1e-9 * swept))
            fail_msg("case %zu: volume through the ports and chamber volume differ by up to "
                     "%.3g of a piston's swept volume", ci, worst / swept);
    }
    cb_point_angles_free(&a);
}

/* Halving the angle step (2 -> 1 -> 0.5 deg) changes p2, Q2 and eta at the
 * reference point by less than 0.1 %: the model is converged in the grid at
 * the CLI's 1 deg (2 -> 1 deg moves p2 by 0.05 %, 1 -> 0.5 deg by 0.01 %). */
static void test_results_converge_with_the_angle_step(void **state)
{
    (void)state;
    const double steps[] = {2.0, 0.5};
    const cb_conditions c = booster(200, 20, 20);
    const cb_point p1 = solve(&c);
    for (size_t i = 0; i < 2; i++) {
        cb_model *m;
        cb_error err;
        assert_int_equal(cb_model_create(&ref_design, steps[i] * CB_DEG, &m, &err), CB_OK);
        const cb_point p = solve_with(m, &c, NULL);
        assert_rel(p.p2, p1.p2, 1e-3);
        assert_rel(p.q2, p1.q2, 1e-3);
        assert_rel(p.efficiency, p1.efficiency, 1e-3);
        cb_model_free(m);
    }
}

/* A model is read-only: solving a point, then others, then the first again
 * gives bit-identical results (no state carried between solves), and a map
 * solved by several threads at once equals the serial one bit for bit. */
static void test_solves_are_reproducible_and_thread_safe(void **state)
{
    (void)state;
    const cb_conditions c = booster(200, 20, 20);
    const cb_point a = solve(&c);
    const cb_conditions o1 = booster(380, 55, 35), o2 = reducer(700, 9, 10);
    (void)solve(&o1);
    (void)solve(&o2);
    const cb_point b = solve(&c);
    assert_true(a.p2 == b.p2 && a.q2 == b.q2 && a.efficiency == b.efficiency &&
                a.q2_ripple_pct == b.q2_ripple_pct);
    enum { N = 64 };
    double serial[N], parallel[N];
    for (int i = 0; i < N; i++) {
        const cb_conditions ci = booster(60 + 5 * i, 2 + (i % 8) * 7, 20);
        serial[i] = solve(&ci).p2;
    }
    int failures = 0;
#pragma omp parallel for schedule(dynamic) reduction(+ : failures)
    for (int i = 0; i < N; i++) {
        const cb_conditions ci = booster(60 + 5 * i, 2 + (i % 8) * 7, 20);
        cb_point p;
        if (cb_point_solve(ref_model, &ci, &p, NULL, NULL) != CB_OK)
            failures++;
        parallel[i] = p.p2;
    }
    assert_int_equal(failures, 0);
    for (int i = 0; i < N; i++)
        if (serial[i] != parallel[i])
            fail_msg("point %d: serial p2 %.17g, parallel %.17g", i, serial[i], parallel[i]);
}

/* ---- bad input --------------------------------------------------------------- */

/* Invalid conditions are refused before any solving, with a status and a
 * message naming the quantity: p1 <= p3 (CB_ERR_RANGE, "p1" and the
 * bound p3), p2 <= p3 in the p2-known forms ("p2"), zero, negative or NaN
 * flow ("q1"/"q2"), temperature outside the fluid's validity range
 * ("temp"), and an unknown form (CB_ERR_INPUT, "form"). cb_point_solve
 * returns the same status and message. */
static void test_bad_input_is_refused_naming_the_quantity(void **state)
{
    (void)state;
    struct {
        cb_conditions c;
        cb_status status;
        const char *names;
    } cases[10];
    int n = 0;
    cases[n].c = booster(20, 20, 20), cases[n].status = CB_ERR_RANGE, cases[n++].names = "p1";
    cases[n].c = booster(15, 20, 20), cases[n].status = CB_ERR_RANGE, cases[n++].names = "p3";
    cases[n].c = booster(200, -5, 20), cases[n].status = CB_ERR_RANGE, cases[n++].names = "q1";
    cases[n].c = booster(200, 0, 20), cases[n].status = CB_ERR_RANGE, cases[n++].names = "q1";
    cases[n].c = booster(200, NAN, 20), cases[n].status = CB_ERR_RANGE, cases[n++].names = "q1";
    cases[n].c = reducer(10, 5, 20), cases[n].status = CB_ERR_RANGE, cases[n++].names = "p2";
    cases[n].c = reducer(600, -1, 20), cases[n].status = CB_ERR_RANGE, cases[n++].names = "q2";
    cases[n].c = booster(200, 20, 20), cases[n].c.temp = 200.0 + CB_ZERO_CELSIUS_K;
    cases[n].status = CB_ERR_RANGE, cases[n++].names = "temp";
    cases[n].c = booster(200, 20, 20), cases[n].c.temp = -50.0 + CB_ZERO_CELSIUS_K;
    cases[n].status = CB_ERR_RANGE, cases[n++].names = "temp";
    cases[n].c = booster(200, 20, 20), cases[n].c.form = (cb_point_form)7;
    cases[n].status = CB_ERR_INPUT, cases[n++].names = "form";
    for (int i = 0; i < n; i++) {
        cb_error e1 = {0}, e2 = {0};
        const cb_status s1 = cb_conditions_check(ref_model, &cases[i].c, &e1);
        if (s1 != cases[i].status)
            fail_msg("case %d (%s): status %d, want %d (%s)", i, cases[i].names, (int)s1,
                     (int)cases[i].status, e1.message);
        assert_contains(e1.message, cases[i].names);
        cb_point p;
        const cb_status s2 = cb_point_solve(ref_model, &cases[i].c, &p, NULL, &e2);
        assert_int_equal(s2, s1);
        assert_string_equal(e2.message, e1.message);
    }
    /* and a valid point passes */
    const cb_conditions ok = booster(200, 20, 20);
    assert_int_equal(cb_conditions_check(ref_model, &ok, NULL), CB_OK);
}

/* ---- regions and statuses at the edges ------------------------------------ */

/* Fig. 16's regions are contiguous: in the inoperable corner of the map
 * (Q1 40..80 L/min, p1 30..140 bar) no point comes back not_converged
 * among inoperable and counter-productive neighbours. The trap it guards:
 * at a trial pressure a piston's net load (hydraulic force minus inertia)
 * passes near zero at some angle, the specific load p* hits its floor, the
 * Stribeck viscous term makes cof_rb large and the force balance reports a
 * lock -- which for an (almost) unloaded piston is no self-lock but a piston
 * that transmits nothing at that angle (CB_COF_MAX, CB_UNLOADED_LOCK_SHARE
 * in src/point_impl.h). */
static void test_inoperable_corner_has_no_spurious_not_converged(void **state)
{
    (void)state;
    char bad[1024] = "";
    int n_bad = 0;
    for (int q1 = 40; q1 <= 80; q1 += 10)
        for (double p1 = 30; p1 <= 140; p1 += 2) {
            const cb_conditions c = booster(p1, q1, 20);
            const cb_point p = solve(&c);
            if (p.status == CB_POINT_NOT_CONVERGED) {
                if (n_bad++ < 4) {
                    char one[240];
                    snprintf(one, sizeof one, " [%g bar %d L/min: %.120s]", p1, q1, p.reason);
                    strncat(bad, one, sizeof bad - strlen(bad) - 1);
                }
            }
        }
    if (n_bad)
        fail_msg("%d points not_converged in the inoperable corner:%s", n_bad, bad);
}

/* Whatever the status, the known port quantities come back as given
 * (TOL_IDEAL), and mass is conserved: forward rho1 Q1 = rho2 Q2 + rho3 Q3,
 * reverse rho2 Q2 = rho1 Q1 - rho3 Q3 (P3 supplying), each density at its
 * port's pressure (at an unsolved point, nothing runs: volumes balance).
 * At a solved point this is the commutation accounting: the compressions
 * draw from P1 and P2, the expansions give P3 what the expanded oil no
 * longer fits in, and the kinematic displacement must match the switch
 * volumes (a Q3 from a volume balance is 0.07 L/min too small at the
 * reference point). What it guards at inoperable points: the
 * reported flows must not be rebuilt from a trial state (a negative trial
 * speed where leakage takes the whole feed would report a feed other than
 * the given one), and zeroing the delivery must zero its share of Q3.
 * Points: the inoperable corner, feeds too small for the leakage, and a
 * normal ok point as control, in both directions and all forms. */
static void test_known_quantities_echoed_and_volume_conserved_at_every_status(void **state)
{
    (void)state;
    cb_conditions cs[12];
    int n = 0;
    cs[n++] = booster(200, 20, 20);
    cs[n++] = booster(40, 80, 20);
    cs[n++] = booster(3000, 0.001, 0);
    cs[n++] = booster(400, 1e-6, 20);
    cs[n++] = reducer(600, 6, 20);
    cs[n++] = reducer(100, 40, 20);
    cs[n++] = reducer(3000, 0.001, 0);
    cs[n] = booster(200, 20, 20), cs[n].form = CB_FORM_Q1_P2, cs[n].p1 = 0.0,
    cs[n++].p2 = 450 * CB_BAR;
    cs[n] = booster(200, 20, 20), cs[n].form = CB_FORM_Q1_P2, cs[n].p1 = 0.0,
    cs[n].q1 = 0.001 * CB_LPM, cs[n++].p2 = 2500 * CB_BAR;
    char bad[2600] = "";
    int n_bad = 0;
    for (int i = 0; i < n; i++) {
        const cb_conditions *c = &cs[i];
        const cb_point p = solve(c);
        assert_point_finite(&p);
        const int p1_known = c->form == CB_FORM_P1_Q1 || c->form == CB_FORM_Q2_P1;
        const int q1_known = c->form == CB_FORM_P1_Q1 || c->form == CB_FORM_Q1_P2;
        const double pk = p1_known ? p.p1 : p.p2, pw = p1_known ? c->p1 : c->p2;
        const double qk = q1_known ? p.q1 : p.q2, qw = q1_known ? c->q1 : c->q2;
        /* a solved point conserves mass (the oil is compressible); an
         * unsolved one reports the given flows with volumes balanced */
        const int solved = p.status == CB_POINT_OK || p.status == CB_POINT_COUNTERPRODUCTIVE ||
                           p.status == CB_POINT_CAVITATING;
        const double r1 = solved ? oil_density(&p, p.p1) / oil_density(&p, p.p3) : 1.0;
        const double r2 = solved ? oil_density(&p, p.p2) / oil_density(&p, p.p3) : 1.0;
        const double q3 = c->reverse ? r2 * p.q2 - r1 * p.q1 : r1 * p.q1 - r2 * p.q2;
        const double scale = fmax(p.q1, p.q2);
        char what[120] = "";
        if (!(fabs(pk - pw) <= TOL_IDEAL * pw))
            snprintf(what, sizeof what, "known p %.6g bar, given %.6g", pk / CB_BAR, pw / CB_BAR);
        else if (!(fabs(qk - qw) <= TOL_IDEAL * qw))
            snprintf(what, sizeof what, "known Q %.6g L/min, given %.6g", qk / CB_LPM, qw / CB_LPM);
        else if (!(fabs(p.q3 - q3) <= TOL_IDEAL * scale))
            snprintf(what, sizeof what, "Q3 %.6g L/min, mass balance wants %.6g",
                     p.q3 / CB_LPM, q3 / CB_LPM);
        if (what[0]) {
            char one[400], buf[300];
            describe(&p, buf, sizeof buf);
            snprintf(one, sizeof one, " [%s at %.200s]", what, buf);
            if (n_bad++ < 6)
                strncat(bad, one, sizeof bad - strlen(bad) - 1);
        }
    }
    if (n_bad)
        fail_msg("%d of %d points:%s", n_bad, n, bad);
}

/* The total efficiency is a ratio of output to input power, between 0 and
 * 1 at every point of any status; eq. 14 is between 0 and its lossless
 * value (booster: eta_ideal < 1; reducer: 1 / the booster's, above 1) at
 * a solved point and 0 at any other; and the port flows are magnitudes >= 0 (point.h). What it guards: a
 * point the search could not settle must not be filled from the trial state
 * where it stopped ("no made-up numbers"): e.g. a reducer fed 0.01 bar
 * above p3 = 0 (inoperable: nothing to drive it), or the bench form (Q1,
 * p2 known) with a feed smaller than the leakage at that p2 (0.001 L/min
 * against 2500 bar: inoperable, leakage takes the feed) rather than the
 * trial at the search's upper bound. Points: small pressure differences in
 * both directions, that bench point, and the reference point as control. */
static void test_efficiency_and_flows_physical_at_every_status(void **state)
{
    (void)state;
    cb_conditions cs[7] = {booster(200, 20, 20), booster(1001, 10, 1000),
                           booster(20.5, 0.5, 20), reducer(0.01, 1, 0),
                           reducer(1001, 10, 1000), reducer(600, 6, 20),
                           booster(200, 0.001, 20)};
    cs[6].form = CB_FORM_Q1_P2;
    cs[6].p1 = 0.0;
    cs[6].p2 = 2500 * CB_BAR;
    for (size_t i = 0; i < sizeof cs / sizeof *cs; i++) {
        const cb_point p = solve(&cs[i]);
        const int solved = p.status == CB_POINT_OK || p.status == CB_POINT_COUNTERPRODUCTIVE ||
                           p.status == CB_POINT_CAVITATING;
        const double eta_max = solved ? p.efficiency_ideal : 0.0;
        if (!(p.efficiency >= 0.0 && p.efficiency <= eta_max && p.efficiency_total >= 0.0 &&
              p.efficiency_total <= 1.0 && p.q1 >= 0.0 && p.q2 >= 0.0)) {
            char buf[400];
            describe(&p, buf, sizeof buf);
            fail_msg("efficiency %g, Q1 %g, Q2 %g L/min at %s", p.efficiency, p.q1 / CB_LPM,
                     p.q2 / CB_LPM, buf);
        }
    }
}

/* ---- not_converged, reason by reason ---------------------------------------- */

/* Each way the search can fail to find the unknown pressure comes back
 * not_converged with its own reason, the given quantities echoed, the
 * unknown ones zero and every output finite (no trial state reported):
 *  - a piston self-locks at a trial pressure (pressure angle plus friction
 *    angle too large): both friction curves at 10 times the default (the
 *    parameter table's upper bound) at 0.5 L/min, where the boundary
 *    friction is highest: "piston N self-locks at ... deg";
 *  - no feed pressure balances the torque, friction and throttling growing
 *    faster than the drive: the reducer fed 122 L/min (about 11 000 rpm) to
 *    deliver at 30 bar (form Q2_P1): "out of the machine's reach".
 * Two reasons of src/point.c are not reached, and not tested:
 *  - "no delivered pressure ... balances the rotor torque": the search's
 *    upper bound is p3 + 40 ideal pressure rises + 2000 bar, where the
 *    pump's torque exceeds any drive 40-fold, and a trial at which the feed
 *    cannot turn the block counts as not driving: g changes sign below the
 *    bound whenever the unknown pressure is the delivered one;
 *  - "torque balance did not converge in N sweeps": the torque is smooth in
 *    the unknown pressure and the safeguarded secant stops within 16 passes
 *    (CB_ROOT_MAX_ITER is 60) over every point of scans of all four forms,
 *    both directions, 30..3000 bar, 0.5..200 L/min and friction scales 1 to
 *    10 (2240 points); the cap only guards against a torque that is not
 *    smooth at the tolerance's scale. */
static void test_each_not_converged_reason(void **state)
{
    (void)state;
    cb_design d = ref_design;
    d.rb_scale = d.pb_scale = 10.0;
    cb_model *m;
    cb_error err;
    assert_int_equal(cb_model_create(&d, 1.0 * CB_DEG, &m, &err), CB_OK);
    cb_conditions reach = reducer(100, 122, 20);
    reach.form = CB_FORM_Q2_P1;
    reach.p2 = 0.0;
    reach.p1 = 30 * CB_BAR;
    const struct {
        const cb_model *m;
        cb_conditions c;
        const char *phrase;
    } cases[] = {
        {m, booster(200, 0.5, 20), "self-locks at"},
        {ref_model, reach, "out of the machine's reach"},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        const cb_conditions *c = &cases[i].c;
        const cb_point p = solve_with(cases[i].m, c, NULL);
        assert_status(&p, CB_POINT_NOT_CONVERGED);
        assert_contains(p.reason, cases[i].phrase);
        assert_point_finite(&p);
        assert_true(p.iterations > 0);
        const int p1_known = c->form == CB_FORM_P1_Q1 || c->form == CB_FORM_Q2_P1;
        const int q1_known = c->form == CB_FORM_P1_Q1 || c->form == CB_FORM_Q1_P2;
        assert_true(p1_known ? p.p1 == c->p1 && p.p2 == 0.0 : p.p2 == c->p2 && p.p1 == 0.0);
        assert_true(q1_known ? p.q1 == c->q1 && p.q2 == 0.0 : p.q2 == c->q2 && p.q1 == 0.0);
        assert_true(p.omega == 0.0 && p.efficiency == 0.0);
    }
    cb_model_free(m);
}

/* ---- the angle record belongs to its model ------------------------------------ */

/* A record holds steps x pistons of the model it was made for; solving
 * another model into it would write past its arrays (a 5-piston model has
 * the reference's 360 steps at 1 deg but 5 pistons). cb_point_solve refuses,
 * with CB_ERR_INPUT naming both shapes, before writing anything (the
 * record and the point keep their contents): a 3-piston record with a
 * 5-piston model and the other way round, a record of the 2 deg model with
 * the 1 deg one, a zeroed record, a freed one, one with an array missing.
 * A record of another design with the same steps and pistons fits. */
static void test_angle_record_of_another_model_is_refused(void **state)
{
    (void)state;
    cb_design d5 = ref_design;
    d5.pistons = 5;
    cb_model *m5, *m2, *mf;
    cb_error err;
    assert_int_equal(cb_model_create(&d5, 1.0 * CB_DEG, &m5, &err), CB_OK);
    assert_int_equal(cb_model_create(&ref_design, 2.0 * CB_DEG, &m2, &err), CB_OK);
    cb_design df = ref_design;
    df.rb_scale = 2.0;
    assert_int_equal(cb_model_create(&df, 1.0 * CB_DEG, &mf, &err), CB_OK);
    cb_point_angles a3, a5, a2, af, zero;
    assert_int_equal(cb_point_angles_create(ref_model, &a3, &err), CB_OK);
    assert_int_equal(cb_point_angles_create(m5, &a5, &err), CB_OK);
    assert_int_equal(cb_point_angles_create(m2, &a2, &err), CB_OK);
    assert_int_equal(cb_point_angles_create(mf, &af, &err), CB_OK);
    assert_int_equal(a3.steps, a5.steps); /* only the pistons differ */
    memset(&zero, 0, sizeof zero);
    const cb_conditions c = booster(200, 20, 20);
    const struct {
        const cb_model *m;
        cb_point_angles *a;
        const char *phrase;
    } bad[] = {
        {m5, &a3, "3 pistons"},
        {ref_model, &a5, "5 pistons"},
        {ref_model, &a2, "180 steps"},
        {ref_model, &zero, "0 steps"},
    };
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        if (bad[i].a->theta)
            bad[i].a->theta[0] = 42.0;
        cb_point p;
        memset(&p, 0x5a, sizeof p);
        const cb_point before = p;
        cb_error e = {0};
        assert_int_equal(cb_point_solve(bad[i].m, &c, &p, bad[i].a, &e), CB_ERR_INPUT);
        assert_contains(e.message, bad[i].phrase);
        assert_memory_equal(&p, &before, sizeof p);
        if (bad[i].a->theta)
            assert_true(bad[i].a->theta[0] == 42.0);
    }
    /* an array missing: the shape fits, the record does not */
    double *keep = a3.q_port3;
    a3.q_port3 = NULL;
    cb_point p;
    cb_error e = {0};
    assert_int_equal(cb_point_solve(ref_model, &c, &p, &a3, &e), CB_ERR_INPUT);
    assert_contains(e.message, "no arrays");
    a3.q_port3 = keep;
    /* freed: zeroed by cb_point_angles_free, refused */
    cb_point_angles_free(&a2);
    assert_int_equal(cb_point_solve(ref_model, &c, &p, &a2, &e), CB_ERR_INPUT);
    /* same steps and pistons, another design: fits */
    assert_int_equal(cb_point_solve(ref_model, &c, &p, &af, &e), CB_OK);
    assert_status(&p, CB_POINT_OK);
    assert_int_equal(cb_point_solve(m5, &c, &p, &a5, &e), CB_OK);
    cb_point_angles_free(&a3);
    cb_point_angles_free(&a5);
    cb_point_angles_free(&af);
    cb_point_angles_free(NULL);
    cb_model_free(m5);
    cb_model_free(m2);
    cb_model_free(mf);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_lossless_booster_is_the_ideal_transformer),
        cmocka_unit_test(test_lossless_reducer_is_the_ideal_transformer_backwards),
        cmocka_unit_test(test_power_balance_closes_over_the_booster_map),
        cmocka_unit_test(test_power_balance_closes_over_the_reducer_map),
        cmocka_unit_test(test_booster_and_reducer_at_mirrored_points),
        cmocka_unit_test(test_leakage_sees_the_viscosity_of_the_point),
        cmocka_unit_test(test_mass_is_conserved_over_the_ports_with_compressibility),
        cmocka_unit_test(test_adiabatic_heating_carries_off_the_losses),
        cmocka_unit_test(test_lossless_machine_does_not_heat_the_oil),
        cmocka_unit_test(test_heat_to_ambient_leaves_the_oil_cooler),
        cmocka_unit_test(test_thermal_coupling_thins_the_oil_at_a_hot_point),
        cmocka_unit_test(test_thermal_coupling_out_of_the_fluid_range_is_not_converged),
        cmocka_unit_test(test_more_friction_lowers_pressure_ratio_and_efficiency),
        cmocka_unit_test(test_higher_p3_raises_min_chamber_pressure_by_dp3),
        cmocka_unit_test(test_more_leakage_lowers_delivered_flow),
        cmocka_unit_test(test_higher_temperature_lowers_viscosity),
        cmocka_unit_test(test_each_loss_alone_lowers_p2_or_q2),
        cmocka_unit_test(test_feed_flow_continuity_sets_the_speed),
        cmocka_unit_test(test_high_flow_low_pressure_is_inoperable),
        cmocka_unit_test(test_ratio_below_one_is_counterproductive),
        cmocka_unit_test(test_displacement_ratio_below_one_is_refused_as_a_booster),
        cmocka_unit_test(test_low_p3_cavitates_and_min_p3_is_the_threshold),
        cmocka_unit_test(test_cavitation_advice_is_true),
        cmocka_unit_test(test_warnings_mark_points_outside_the_fitted_ranges),
        cmocka_unit_test(test_inverse_forms_report_several_solutions),
        cmocka_unit_test(test_reference_point_magnitudes),
        cmocka_unit_test(test_compressibility_flow_is_eq13_at_the_switch_volumes),
        cmocka_unit_test(test_inverse_forms_reproduce_the_forward_solution),
        cmocka_unit_test(test_reducer_inverse_forms_reproduce_the_forward_solution),
        cmocka_unit_test(test_angle_record_agrees_with_the_means),
        cmocka_unit_test(test_volume_is_conserved_at_every_angle),
        cmocka_unit_test(test_results_converge_with_the_angle_step),
        cmocka_unit_test(test_solves_are_reproducible_and_thread_safe),
        cmocka_unit_test(test_bad_input_is_refused_naming_the_quantity),
        cmocka_unit_test(test_inoperable_corner_has_no_spurious_not_converged),
        cmocka_unit_test(test_known_quantities_echoed_and_volume_conserved_at_every_status),
        cmocka_unit_test(test_efficiency_and_flows_physical_at_every_status),
        cmocka_unit_test(test_each_not_converged_reason),
        cmocka_unit_test(test_angle_record_of_another_model_is_refused),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
