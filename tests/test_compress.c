/* camboost: tests of the dead-volume compressibility sub-model
 * (src/compress.c, paper §3.4 eq. 13 and fig. 11).
 *
 * eq. 13: a dead volume V0 switched through dp takes (or gives back)
 * dV = V0 dp / beta; the throttled switch dissipates V0 dp^2 / (2 beta); the
 * ideal p-V loops are quadrilaterals whose cut corners are those losses.
 * Each is checked against an independent computation: the oil's law
 * dp = -K dV/V integrated numerically, an energy balance, the loop's
 * shoelace area. Closed-form identities hold to round-off: TOL_RO = 1e-12 relative is ~5000 ulps, well above the error of
 * the expression chains (including the shoelace sums below, whose terms are
 * ~1e3 times the result) and far below any modelling difference. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include <math.h>

#include "camboost/compress.h"
#include "camboost/fluid.h"
#include "camboost/units.h"

#define TOL_RO 1e-12
#define PI 3.14159265358979323846

static void assert_rel(double got, double want, double rel_tol)
{
    const double scale = fabs(want) > 0.0 ? fabs(want) : 1.0;
    if (!(fabs(got - want) <= rel_tol * scale))
        fail_msg("got %.17g, want %.17g (relative tolerance %g, off by %g)", got,
                 want, rel_tol, fabs(got - want) / scale);
}

/* Reference design: D_f = 11.9 mm, h = 8 mm, 3 pistons,
 * 4 lobes; V_D,F = V_0,F + A_f h. */
static const double foot_diameter = 11.9e-3, stroke = 8e-3;
static double foot_area(void) { return PI * foot_diameter * foot_diameter / 4.0; }

/* Signed shoelace area of a closed polygon in the (V, p) plane, V on the
 * horizontal axis: positive when the vertices run counter-clockwise. For a
 * closed loop it equals -(closed integral of p dV), i.e. the net work done
 * ON the oil by the piston per cycle. */
static double shoelace(const double v[5], const double p[5])
{
    double a = 0.0;
    for (int i = 0; i < 4; i++)
        a += v[i] * p[i + 1] - v[i + 1] * p[i];
    return 0.5 * a;
}

/* closed integral of p dV along the polygon (trapezoid rule, exact on
 * straight edges): the work the oil does on the piston per cycle */
static double work_by_oil(const double v[5], const double p[5])
{
    double w = 0.0;
    for (int i = 0; i < 4; i++)
        w += 0.5 * (p[i] + p[i + 1]) * (v[i + 1] - v[i]);
    return w;
}

/* ---- eq. 13 ---------------------------------------------------------------- */

/* The oil of a fixed mass obeys dp = -K(p) dV/V, K the tangent modulus
 * (the reference oil's K = K0 + m p). Integrated numerically (RK4 in p,
 * 2000 steps) from p_a to p_b, the volume it gives up, V0 - V(p_b), is what
 * eq. 13 takes at the switch with the secant modulus between the two
 * pressures, cb_compress_volume(V0, p_b - p_a, K_s(p_a, p_b)) -- the way the
 * solver uses it. Compression and expansion (p_b < p_a: the volume comes
 * back, negative), across 20..600 bar. Tolerance 1e-9 relative: RK4's error
 * is h^4 times the fifth derivative of V, ~1e-14 here; the secant modulus's
 * log1p/expm1 round-off ~1e-15 of dV. And the linear limit: with a
 * constant modulus (m = 0) eq. 13 overestimates the exact
 * V0 (1 - exp(-dp/K)) by dp/(2K) to first order (430 bar at 1.5 GPa:
 * 1.43 %), within 5 % of that excess. Finally the scale of the design
 * notes' example: 1 cc at 1.5 GPa through 430 bar takes 0.028667 cc. */
static double dvdp(double v, double p, double k0, double m) { return -v / (k0 + m * p); }

static double integrated_volume(double v0, double pa, double pb, double k0, double m)
{
    const int n = 2000;
    const double h = (pb - pa) / n;
    double v = v0, p = pa;
    for (int i = 0; i < n; i++, p = pa + i * h) {
        const double k1 = dvdp(v, p, k0, m), k2 = dvdp(v + 0.5 * h * k1, p + 0.5 * h, k0, m);
        const double k3 = dvdp(v + 0.5 * h * k2, p + 0.5 * h, k0, m);
        const double k4 = dvdp(v + h * k3, p + h, k0, m);
        v += h * (k1 + 2.0 * k2 + 2.0 * k3 + k4) / 6.0;
    }
    return v;
}

static void test_volume_is_the_integrated_compression_of_the_oil(void **state)
{
    (void)state;
    cb_fluid_params fp;
    cb_fluid_params_default(&fp);
    cb_fluid f;
    assert_int_equal(cb_fluid_init(&f, &fp, NULL), CB_OK);
    const double t = 50.0 + CB_ZERO_CELSIUS_K, k0 = fp.bulk_modulus0_pa;
    const double m = fp.bulk_modulus_slope;
    const double pairs[][2] = {{20, 450}, {20, 600}, {200, 220}, {470, 20}, {0, 300}};
    for (size_t i = 0; i < sizeof pairs / sizeof pairs[0]; i++) {
        const double pa = pairs[i][0] * CB_BAR, pb = pairs[i][1] * CB_BAR;
        const double v0 = 1.89 * CB_CC;
        const double exact = v0 - integrated_volume(v0, pa, pb, k0, m);
        const double ks = cb_fluid_secant_bulk_modulus(&f, t, pa, pb);
        assert_rel(cb_compress_volume(v0, pb - pa, ks), exact, 1e-9);
        assert_true((exact > 0.0) == (pb > pa));
    }
    /* constant modulus: eq. 13 is the linearisation of 1 - exp(-dp/K) */
    const double k = 1.5e9, dp = 430 * CB_BAR, v0 = 1.0 * CB_CC;
    const double exact = v0 - integrated_volume(v0, 0.0, dp, k, 0.0);
    assert_rel(exact, v0 * -expm1(-dp / k), 1e-12);
    const double excess = cb_compress_volume(v0, dp, k) / exact - 1.0;
    assert_rel(excess, dp / (2.0 * k), 0.05);
}

/* The design notes quote "0.054 cc per switch, ~6 % of the pump displacement
 * per revolution" for V0 = 1 cc. By eq. 13, 1 cc gives 0.0287 cc;
 * 0.054 cc is the switch of the FOOT chamber at the outer dead centre, whose
 * volume is V_D,F = V_0,F + A_f h = 1 cc + 111.2 mm2 * 8 mm = 1.890 cc:
 * 1.890 * 0.02867 = 0.0542 cc. With N_P N_L = 12 such switches per
 * revolution that is 0.650 cc, 6.1 % of D_P = 12 A_f h = 10.67 cc. So the
 * note's numbers are V_D,F's, not V0's. Tolerances: the note's 0.054 is rounded
 * to two digits (+-0.0005, 1 %); "~6 %" read as 5.5-6.5 %. */
static void test_model_example_scale_is_the_outer_dead_centre_foot_volume(void **state)
{
    (void)state;
    const double af = foot_area(), vd = 1.0 * CB_CC + af * stroke;
    const double dv_d = cb_compress_volume(vd, 430 * CB_BAR, 1.5e9);
    assert_rel(vd / (1.0 * CB_CC), 1.8897, 1e-4);
    assert_rel(dv_d / (1.0 * CB_CC), 0.054, 0.01);
    const double dp_rev = 3 * 4 * af * stroke; /* D_P, m3/rev */
    const double share = 12.0 * dv_d / dp_rev;
    assert_true(share > 0.055 && share < 0.065);
    /* V0 alone would be about half of that: the distinction matters */
    const double share_v0 = 12.0 * cb_compress_volume(1.0 * CB_CC, 430 * CB_BAR, 1.5e9) / dp_rev;
    assert_true(share_v0 < 0.035);
}

/* The mean compressibility flow is dV times the switches per revolution times
 * the speed (paper §3.4: "multiplying dV by N_L x N_P = 12 times the rotation
 * speed"). At 572.7 rpm (the ideal 20 L/min point) with V_D,F and 430 bar:
 * 0.0542 cc * 12 * 9.545 rev/s = 6.21 cc/s = 0.372 L/min (4 digits). The
 * flow is proportional to the switch count (twice the switches, twice the
 * flow; none, none). */
static void test_flow_is_volume_times_switches_times_speed(void **state)
{
    (void)state;
    const double vd = 1.0 * CB_CC + foot_area() * stroke, n = 572.7 / 60.0;
    const double q = cb_compress_flow(vd, 430 * CB_BAR, 1.5e9, 12, n);
    assert_rel(q / CB_LPM, 0.3723, 1e-3);
    assert_true(cb_compress_flow(vd, 430 * CB_BAR, 1.5e9, 0, n) == 0.0);
    assert_rel(cb_compress_flow(vd, 430 * CB_BAR, 1.5e9, 24, n), 2.0 * q, TOL_RO);
}

/* ---- energy ---------------------------------------------------------------- */

/* Switching V0 suddenly through dp dissipates V0 dp^2 / (2 beta), checked
 * against an independent energy balance: filling from a source at p_high,
 * the source gives p_high dV while the oil (linear compressibility, p
 * rising from p_low to p_high over dV) stores the integral of p dV =
 * dV (p_low + p_high) / 2 (midpoint rule over 1000 steps: exact for a linear
 * integrand up to round-off); the difference is the throttling loss. The loss
 * does not depend on p_low, is even in dp (expansion loses as much) and is
 * >= 0. Example: 1 cc, 430 bar, 1.5 GPa: 0.6163 J. Tolerance 1e-9: the
 * difference p_high dV - stored cancels ~p_high/dp of the digits (up to 100
 * here), on top of the 1000-term sum's round-off.
 * And the limit it is: for the real oil (dp = -K dV/V, K = K0 + m p) the
 * loss of the sudden switch is p_high (V0 - V(p_high)) minus the work
 * stored along the compression, integrated numerically (RK4 in p); eq. 13's
 * energy with the secant modulus approaches it as dp/K -> 0, low by
 * (1 + m) dp / (6 K(p_low)) to first order (0.25 % at 25 bar, 1.5 x dp/K
 * for m = 8): checked within [0.8, 1] of that (the second-order terms lower
 * it, by 12 % at 400 bar), shrinking with dp: 400, 100, 25 bar from 20 bar. */
static void test_energy_is_v0_dp2_over_2beta(void **state)
{
    (void)state;
    const double cases[][4] = {/* v0, p_low, p_high, beta */
                               {1.0 * CB_CC, 20 * CB_BAR, 450 * CB_BAR, 1.5e9},
                               {1.89 * CB_CC, 20 * CB_BAR, 600 * CB_BAR, 1.6e9},
                               {0.5 * CB_CC, 200 * CB_BAR, 220 * CB_BAR, 1.4e9},
                               {3.0 * CB_CC, 0.0, 300 * CB_BAR, 1.8e9}};
    for (size_t c = 0; c < 4; c++) {
        const double v0 = cases[c][0], pl = cases[c][1], ph = cases[c][2], b = cases[c][3];
        const double dp = ph - pl, dv = cb_compress_volume(v0, dp, b);
        double stored = 0.0;
        const int n = 1000;
        for (int i = 0; i < n; i++)
            stored += (pl + dp * (i + 0.5) / n) * dv / n;
        const double loss = ph * dv - stored;
        assert_rel(cb_compress_energy(v0, dp, b), loss, 1e-9);
        assert_rel(cb_compress_energy(v0, -dp, b), cb_compress_energy(v0, dp, b), TOL_RO);
        assert_true(cb_compress_energy(v0, dp, b) > 0.0);
    }
    assert_rel(cb_compress_energy(1.0 * CB_CC, 430 * CB_BAR, 1.5e9), 0.61633, 1e-4);

    cb_fluid_params fp;
    cb_fluid_params_default(&fp);
    cb_fluid f;
    assert_int_equal(cb_fluid_init(&f, &fp, NULL), CB_OK);
    const double t = 50.0 + CB_ZERO_CELSIUS_K, k0 = fp.bulk_modulus0_pa;
    const double m = fp.bulk_modulus_slope, pl = 20 * CB_BAR, v0 = 1.89 * CB_CC;
    const double dps[] = {400 * CB_BAR, 100 * CB_BAR, 25 * CB_BAR};
    double last = INFINITY;
    for (size_t i = 0; i < 3; i++) {
        const double ph = pl + dps[i];
        /* work stored: integral of p (-dV) = integral p V / K dp, RK4 with V */
        const int n = 2000;
        const double h = dps[i] / n;
        double v = v0, stored = 0.0;
        for (int j = 0; j < n; j++) {
            const double p = pl + j * h;
            const double k1 = dvdp(v, p, k0, m), k2 = dvdp(v + 0.5 * h * k1, p + 0.5 * h, k0, m);
            const double k3 = dvdp(v + 0.5 * h * k2, p + 0.5 * h, k0, m);
            const double k4 = dvdp(v + h * k3, p + h, k0, m);
            /* Simpson on p V/K with the RK4 stages' volumes */
            stored += -h * (p * k1 + 2.0 * (p + 0.5 * h) * (k2 + k3) + (p + h) * k4) / 6.0;
            v += h * (k1 + 2.0 * k2 + 2.0 * k3 + k4) / 6.0;
        }
        const double loss = ph * (v0 - v) - stored;
        const double ks = cb_fluid_secant_bulk_modulus(&f, t, pl, ph);
        const double off = fabs(cb_compress_energy(v0, dps[i], ks) / loss - 1.0);
        /* first order: loss = V0 dp^2/(2K) (1 - (1+m) x/3) with x = dp/K(p_low)
         * (V'' = (1+m) V/K^2), eq. 13's = dp dV/2 = V0 dp^2/(2K) (1 - (1+m) x/2) */
        const double first = (1.0 + m) * dps[i] / (6.0 * (k0 + m * pl));
        if (!(off <= first && off >= 0.8 * first && off < last))
            fail_msg("dp %g bar: eq. 13 energy off by %.4g of the exact loss, want "
                     "[0.8, 1] x %.4g (first order), below %.4g (smaller dp)",
                     dps[i] / CB_BAR, off, first, last);
        last = off;
    }
}

/* The energy a sudden switch throws away (cb_compress_switch_loss), against
 * the oil's law integrated independently (RK4 in p, 2000 steps, as above):
 *  - compression of a closed volume V0 at p_low to p_high by oil pushed in
 *    from a port at p_high: the port's work p_high (V0 - V(p_high)) less the
 *    elastic energy the chamber's oil stores, integral p (-dV);
 *  - expansion: a closed volume V_h of oil at p_high relieved to p_low
 *    throws away the energy it stored when it was compressed from p_low,
 *    integral (p - p_low)(-dV) along the same oil's law from its volume at
 *    p_low, V_h rho_h / rho_l.
 * The reference oil (K = K0 + 8 p), 20 -> 25..600 bar, 1e-9 relative (RK4
 * and Simpson errors ~1e-13, the library's 8-point Gauss-Legendre ~1e-16).
 * With a constant modulus (m = 0) the closed forms V0 (dp - K (1 - e^-x))
 * and V_h (K (e^x - 1) - dp), x = dp/K, hold to round-off, and both are
 * V dp^2 / (2K) to first order: within (x/3)(1 + x) of it. A zero step
 * throws nothing away. */
static double stored_energy(double v_start, double pl, double ph, double p_ref,
                            double k0, double m, double *v_end)
{
    const int n = 2000;
    const double h = (ph - pl) / n;
    double v = v_start, e = 0.0;
    for (int j = 0; j < n; j++) {
        const double p = pl + j * h;
        const double k1 = dvdp(v, p, k0, m), k2 = dvdp(v + 0.5 * h * k1, p + 0.5 * h, k0, m);
        const double k3 = dvdp(v + 0.5 * h * k2, p + 0.5 * h, k0, m);
        const double k4 = dvdp(v + h * k3, p + h, k0, m);
        e += -h * ((p - p_ref) * k1 + 2.0 * (p + 0.5 * h - p_ref) * (k2 + k3) + (p + h - p_ref) * k4) / 6.0;
        v += h * (k1 + 2.0 * k2 + 2.0 * k3 + k4) / 6.0;
    }
    *v_end = v;
    return e;
}

static void test_switch_loss_is_the_stored_energy_thrown_away(void **state)
{
    (void)state;
    cb_fluid_params fp;
    cb_fluid_params_default(&fp);
    cb_fluid f;
    assert_int_equal(cb_fluid_init(&f, &fp, NULL), CB_OK);
    const double t = 50.0 + CB_ZERO_CELSIUS_K, k0 = fp.bulk_modulus0_pa;
    const double m = fp.bulk_modulus_slope, pl = 20 * CB_BAR;
    const double dps[] = {5 * CB_BAR, 100 * CB_BAR, 450 * CB_BAR, 580 * CB_BAR};
    for (size_t i = 0; i < 4; i++) {
        const double ph = pl + dps[i], v0 = 1.39 * CB_CC, vh = 0.5 * CB_CC;
        double v;
        const double stored = stored_energy(v0, pl, ph, 0.0, k0, m, &v);
        assert_rel(cb_compress_switch_loss(&f, t, v0, pl, ph), ph * (v0 - v) - stored, 1e-9);
        const double vl = vh * cb_fluid_density(&f, t, ph) / cb_fluid_density(&f, t, pl);
        const double e = stored_energy(vl, pl, ph, pl, k0, m, &v);
        assert_rel(v, vh, 1e-12);
        assert_rel(cb_compress_switch_loss(&f, t, vh, ph, pl), e, 1e-9);
    }
    assert_true(cb_compress_switch_loss(&f, t, 1.0 * CB_CC, pl, pl) == 0.0);

    /* constant modulus: the closed forms and the V dp^2 / (2K) limit */
    fp.bulk_modulus_slope = 0.0;
    assert_int_equal(cb_fluid_init(&f, &fp, NULL), CB_OK);
    for (size_t i = 0; i < 4; i++) {
        const double dp = dps[i], x = dp / k0, v = 1.0 * CB_CC, half = v * dp * dp / (2.0 * k0);
        const double comp = cb_compress_switch_loss(&f, t, v, pl, pl + dp);
        const double expa = cb_compress_switch_loss(&f, t, v, pl + dp, pl);
        assert_rel(comp, v * (dp + k0 * expm1(-x)), 1e-9);
        assert_rel(expa, v * (k0 * expm1(x) - dp), 1e-9);
        if (!(fabs(comp / half - 1.0) <= x / 3.0 * (1.0 + x) && fabs(expa / half - 1.0) <= x / 3.0 * (1.0 + x)))
            fail_msg("dp %g bar: %g and %g J against V dp^2/(2K) = %g J", dp / CB_BAR, comp, expa, half);
    }
}

/* The flow work integral dp / rho of the reference oil between two
 * pressures (cb_compress_flow_work), against the closed form of its law
 * rho = rho_0 (1 + m p / K0)^(1/m): K0 / (rho_0 (m - 1)) [(1 + m p / K0)^
 * ((m-1)/m)] between the limits; signed like p_b - p_a; 1e-12 relative. */
static void test_flow_work_is_the_integral_of_the_specific_volume(void **state)
{
    (void)state;
    cb_fluid_params fp;
    cb_fluid_params_default(&fp);
    cb_fluid f;
    assert_int_equal(cb_fluid_init(&f, &fp, NULL), CB_OK);
    const double t = 50.0 + CB_ZERO_CELSIUS_K, k0 = fp.bulk_modulus0_pa;
    const double m = fp.bulk_modulus_slope, rho0 = cb_fluid_density(&f, t, 0.0);
    const double pairs[][2] = {{20e5, 472e5}, {0.0, 200e5}, {300e5, 1000e5}, {200e5, 20e5}};
    for (size_t i = 0; i < 4; i++) {
        const double pa = pairs[i][0], pb = pairs[i][1];
        const double want = k0 / (rho0 * (m - 1.0)) *
                            (pow(1.0 + m * pb / k0, (m - 1.0) / m) - pow(1.0 + m * pa / k0, (m - 1.0) / m));
        assert_rel(cb_compress_flow_work(&f, t, pa, pb), want, 1e-12);
    }
}

/* ---- ideal p-V loops (paper fig. 11) ------------------------------------- */

/* The loops are closed polygons: the fifth vertex repeats the first exactly;
 * pressures only take p_low and p_high; the vertices are those the header
 * documents (pump: compression at V_D takes V_D dp/beta, expansion at V0 gives
 * back V0 dp/beta; motor: pressurised at V0 while moving out by V0 dp/beta,
 * relieved at V_D while moving in by V_D dp/beta); volumes stay in
 * [V0, V_D]. Round-off. */
static void test_pv_loops_are_closed_with_documented_vertices(void **state)
{
    (void)state;
    const double v0 = 1.0 * CB_CC, vd = 1.0 * CB_CC + foot_area() * stroke;
    const double pl = 20 * CB_BAR, ph = 470 * CB_BAR, b = 1.6e9;
    /* the switching edges are eq. 13 (checked above) at V0 and V_D */
    const double dv0 = cb_compress_volume(v0, ph - pl, b), dvd = cb_compress_volume(vd, ph - pl, b);
    for (int pump = 0; pump <= 1; pump++) {
        double v[5], p[5];
        cb_pv_loop_ideal(v0, vd, pl, ph, b, pump, v, p);
        assert_true(v[0] == v[4] && p[0] == p[4]);
        for (int i = 0; i < 5; i++) {
            assert_true(p[i] == pl || p[i] == ph);
            assert_true(v[i] >= v0 && v[i] <= vd);
        }
        const double *want_v, *want_p;
        const double pv[5] = {v0 + dv0, vd, vd - dvd, v0, v0 + dv0};
        const double pp[5] = {pl, pl, ph, ph, pl};
        const double mv[5] = {v0, v0 + dv0, vd, vd - dvd, v0};
        const double mp[5] = {pl, ph, ph, pl, pl};
        want_v = pump ? pv : mv;
        want_p = pump ? pp : mp;
        for (int i = 0; i < 5; i++) {
            assert_rel(v[i], want_v[i], TOL_RO);
            assert_true(p[i] == want_p[i]);
        }
    }
}

/* Orientation (paper fig. 11): the pump loop runs
 * counter-clockwise in the (V, p) plane, the motor loop clockwise. Sign
 * convention, carefully: with V horizontal and p vertical the shoelace area
 * is POSITIVE for a counter-clockwise loop, and shoelace = -(closed integral
 * of p dV). So the pump has shoelace > 0 and p dV integral < 0 (the piston
 * does work on the oil: fills at low pressure going out, delivers at high
 * pressure going in), the motor shoelace < 0 and p dV integral > 0 (the oil
 * does work on the piston). The two ways of computing the work must agree
 * (round-off). */
static void test_pump_loop_counter_clockwise_motor_clockwise(void **state)
{
    (void)state;
    const double v0 = 1.0 * CB_CC, vd = 1.0 * CB_CC + foot_area() * stroke;
    double v[5], p[5];
    cb_pv_loop_ideal(v0, vd, 20 * CB_BAR, 470 * CB_BAR, 1.6e9, 1, v, p);
    const double a_pump = shoelace(v, p), w_pump = work_by_oil(v, p);
    assert_true(a_pump > 0.0);
    assert_true(w_pump < 0.0);
    assert_rel(a_pump, -w_pump, TOL_RO);
    cb_pv_loop_ideal(v0, vd, 20 * CB_BAR, 200 * CB_BAR, 1.6e9, 0, v, p);
    const double a_motor = shoelace(v, p), w_motor = work_by_oil(v, p);
    assert_true(a_motor < 0.0);
    assert_true(w_motor > 0.0);
    assert_rel(a_motor, -w_motor, TOL_RO);
}

/* The enclosed area is the net work per cycle: the lossless rectangle
 * (p_high - p_low) * swept volume minus the two cut corners, and each cut
 * corner (a triangle dp x dV / 2) is exactly the switching loss of eq. 13's
 * energy, V dp^2 / (2 beta), at V0 and at V_D. So |area| =
 * dp (V_D - V0) - E(V0) - E(V_D) for both loops. Reference foot chamber at
 * 20 -> 470 bar, 1.6 GPa: the corners cut 4.6 % of the rectangle
 * (dp/beta = 2.8 % times (V0 + V_D) / (2 (V_D - V0)) = 1.62), the same few
 * per cent of D_P expected for compressibility. Round-off tolerance relative to
 * the rectangle (the shoelace sums terms ~V_D p_high, some 10x the area). */
static void test_loop_area_is_rectangle_minus_compression_losses(void **state)
{
    (void)state;
    const double cases[][5] = {/* v0, vd, p_low, p_high, beta */
                               {1.0 * CB_CC, 1.0 * CB_CC + 111.22e-6 * 8e-3, 20 * CB_BAR, 470 * CB_BAR, 1.6e9},
                               {1.0 * CB_CC, 1.0 * CB_CC + 351.7e-6 * 8e-3, 20 * CB_BAR, 200 * CB_BAR, 1.6e9},
                               {0.2 * CB_CC, 3.0 * CB_CC, 0.0, 800 * CB_BAR, 1.4e9}};
    for (size_t c = 0; c < 3; c++) {
        const double v0 = cases[c][0], vd = cases[c][1], pl = cases[c][2], ph = cases[c][3],
                     b = cases[c][4], dp = ph - pl;
        const double rect = dp * (vd - v0);
        const double corners = cb_compress_energy(v0, dp, b) + cb_compress_energy(vd, dp, b);
        for (int pump = 0; pump <= 1; pump++) {
            double v[5], p[5];
            cb_pv_loop_ideal(v0, vd, pl, ph, b, pump, v, p);
            const double area = fabs(shoelace(v, p));
            assert_rel(area, rect - corners, TOL_RO * rect / (rect - corners));
            assert_true(area < rect);
        }
    }
    /* the reference foot loop loses 4.6 % to the corners */
    const double v0 = 1.0 * CB_CC, vd = v0 + foot_area() * stroke, dp = 450 * CB_BAR;
    const double frac = (cb_compress_energy(v0, dp, 1.6e9) +
                         cb_compress_energy(vd, dp, 1.6e9)) / (dp * (vd - v0));
    assert_rel(frac, 0.5 * dp / 1.6e9 * (v0 + vd) / (vd - v0), TOL_RO);
    assert_true(frac > 0.04 && frac < 0.05);
}

/* An incompressible oil (beta -> infinity) has no cut corners: the loop is
 * the rectangle dp * swept, either way round. Tolerance: dp/beta = 4.5e-13
 * at beta = 1e20 Pa, so the area matches the rectangle to ~1e-12. */
static void test_stiff_oil_loop_is_the_rectangle(void **state)
{
    (void)state;
    const double v0 = 1.0 * CB_CC, vd = 1.89 * CB_CC, dp = 450 * CB_BAR;
    for (int pump = 0; pump <= 1; pump++) {
        double v[5], p[5];
        cb_pv_loop_ideal(v0, vd, 20 * CB_BAR, 470 * CB_BAR, 1e20, pump, v, p);
        assert_rel(fabs(shoelace(v, p)), dp * (vd - v0), 1e-11);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_volume_is_the_integrated_compression_of_the_oil),
        cmocka_unit_test(test_model_example_scale_is_the_outer_dead_centre_foot_volume),
        cmocka_unit_test(test_flow_is_volume_times_switches_times_speed),
        cmocka_unit_test(test_energy_is_v0_dp2_over_2beta),
        cmocka_unit_test(test_pv_loops_are_closed_with_documented_vertices),
        cmocka_unit_test(test_switch_loss_is_the_stored_energy_thrown_away),
        cmocka_unit_test(test_flow_work_is_the_integral_of_the_specific_volume),
        cmocka_unit_test(test_pump_loop_counter_clockwise_motor_clockwise),
        cmocka_unit_test(test_loop_area_is_rectangle_minus_compression_losses),
        cmocka_unit_test(test_stiff_oil_loop_is_the_rectangle),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
