/* camboost: tests of the sealing-ring leakage sub-model (src/leakage.c,
 * paper §3.4 eq. 12).
 *
 * eq. 12: Q = alpha_r * dp * nu^x per ring, nu in cSt (x = 0.4 as published:
 * leakage grows with viscosity), summed into the paths P1->P3, P2->P3,
 * P2->P1. Every function here is a handful of products and sums, so the
 * identities below are exact in real arithmetic; the "round-off" tolerance
 * TOL_RO = 1e-13 relative is ~500 ulps, far above the error of a dozen
 * multiply-adds and many orders below any modelling difference (a swapped
 * coefficient or a wrong sign changes the result by O(1)). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include <math.h>
#include <string.h>

#include "camboost/leakage.h"
#include "camboost/units.h"

#define TOL_RO 1e-13
/* (L/min)/bar in SI (m3/s)/Pa, the design-file unit of alpha_r */

static void assert_rel(double got, double want, double rel_tol)
{
    const double scale = fabs(want) > 0.0 ? fabs(want) : 1.0;
    if (!(fabs(got - want) <= rel_tol * scale))
        fail_msg("got %.17g, want %.17g (relative tolerance %g, off by %g)", got,
                 want, rel_tol, fabs(got - want) / scale);
}

/* xorshift64*: reproducible random states */
static uint64_t rng = 0x2545F4914F6CDD1Dull;
static double urand(void)
{
    rng ^= rng >> 12;
    rng ^= rng << 25;
    rng ^= rng >> 27;
    return (double)((rng * 2685821657736338717ull) >> 11) * 0x1.0p-53;
}
static double uniform(double a, double b) { return a + (b - a) * urand(); }

/* Distinct ring and land coefficients (reference-design magnitudes, each a
 * different value so that a swapped coefficient cannot go unnoticed). */
static cb_leak_rings test_rings(double exponent)
{
    const cb_leak_rings r = {1.0e-4 * CB_LPM / CB_BAR, 3.0e-5 * CB_LPM / CB_BAR,
                             1.1e-5 * CB_LPM / CB_BAR, 1.3e-5 * CB_LPM / CB_BAR,
                             1.7e-5 * CB_LPM / CB_BAR, exponent};
    return r;
}

/* ---- eq. 12, one ring ----------------------------------------------------- */

/* eq. 12 is linear in the pressure difference: doubling dp doubles Q, the flow
 * of a sum of differences is the sum of the flows, and reversing dp reverses
 * the flow (a ring leaks from the high side whichever side that is).
 * Doubling is exact in binary floating point (a power-of-two scaling), so the
 * first identity is checked to 1 ulp; additivity to TOL_RO. */
static void test_ring_flow_is_linear_and_odd_in_dp(void **state)
{
    (void)state;
    const double alpha = 1e-4 * CB_LPM / CB_BAR, nu = 20.3 * CB_CST, x = 0.4;
    for (int i = 0; i < 1000; i++) {
        const double a = uniform(-600 * CB_BAR, 600 * CB_BAR), b = uniform(-600 * CB_BAR, 600 * CB_BAR);
        const double qa = cb_leak_ring(alpha, a, nu, x);
        assert_rel(cb_leak_ring(alpha, 2.0 * a, nu, x), 2.0 * qa, 0x1p-52);
        assert_rel(cb_leak_ring(alpha, -a, nu, x), -qa, 0x1p-52);
        assert_rel(cb_leak_ring(alpha, a + b, nu, x),
                   qa + cb_leak_ring(alpha, b, nu, x),
                   TOL_RO * (fabs(a) + fabs(b)) / fmax(fabs(a + b), 1.0));
        /* the flow runs from the high side: sign of Q is the sign of dp */
        assert_true((qa > 0.0) == (a > 0.0));
    }
}

/* No pressure difference, no leakage: exactly zero at any viscosity and any
 * exponent (there is no offset term in eq. 12). */
static void test_zero_dp_gives_zero_flow(void **state)
{
    (void)state;
    const double nus[] = {2.0 * CB_CST, 20.3 * CB_CST, 46.0 * CB_CST, 500.0 * CB_CST};
    const double xs[] = {0.0, 0.4, 1.0, -1.0};
    for (size_t i = 0; i < 4; i++)
        for (size_t j = 0; j < 4; j++)
            assert_true(cb_leak_ring(1e-4 * CB_LPM / CB_BAR, 0.0, nus[i], xs[j]) == 0.0);
}

/* alpha_r is defined with nu in cSt (the paper's fit): at nu = 1 cSt the
 * viscosity factor is exactly 1, so Q = alpha dp whatever the exponent. A
 * model that raised nu in m2/s to the power 0.4 would be off by
 * (1e-6)^0.4 = 4e-3 here. Round-off only (pow(1, x) = 1 exactly). */
static void test_alpha_is_the_flow_per_pascal_at_one_cst(void **state)
{
    (void)state;
    const double alpha = 1e-4 * CB_LPM / CB_BAR, dp = 200 * CB_BAR;
    assert_rel(cb_leak_ring(alpha, dp, 1.0 * CB_CST, 0.4), alpha * dp, TOL_RO);
    assert_rel(cb_leak_ring(alpha, dp, 1.0 * CB_CST, 1.7), alpha * dp, TOL_RO);
    /* and the magnitude: 1e-4 (L/min)/bar at 200 bar, 1 cSt: 0.02 L/min */
    assert_rel(cb_leak_ring(alpha, dp, 1.0 * CB_CST, 0.4) / CB_LPM, 0.02, TOL_RO);
}

/* Q is proportional to nu^x: the ratio of flows at two viscosities is
 * (nu2/nu1)^x, independent of alpha and dp. With the paper's positive
 * exponent the thicker oil leaks MORE (46 cSt vs 10 cSt at x = 0.4: factor
 * 4.6^0.4 = 1.8412); with x = 0 viscosity has no effect. Tolerance: two pow
 * calls and a division, TOL_RO. */
static void test_ring_flow_scales_as_viscosity_to_the_exponent(void **state)
{
    (void)state;
    const double alpha = 3e-5 * CB_LPM / CB_BAR, dp = 350 * CB_BAR;
    const double q10 = cb_leak_ring(alpha, dp, 10.0 * CB_CST, 0.4);
    const double q46 = cb_leak_ring(alpha, dp, 46.0 * CB_CST, 0.4);
    assert_rel(q46 / q10, pow(4.6, 0.4), TOL_RO);
    assert_rel(q46 / q10, 1.8412, 1e-4); /* 4.6^0.4 to 5 digits */
    assert_true(q46 > q10); /* the published sign: grows with viscosity */
    for (int i = 0; i < 200; i++) {
        const double n1 = uniform(2.0, 300.0) * CB_CST, n2 = uniform(2.0, 300.0) * CB_CST;
        const double x = uniform(-1.0, 1.0);
        assert_rel(cb_leak_ring(alpha, dp, n2, x) / cb_leak_ring(alpha, dp, n1, x),
                   pow(n2 / n1, x), TOL_RO);
    }
    assert_rel(cb_leak_ring(alpha, dp, 46.0 * CB_CST, 0.0),
               cb_leak_ring(alpha, dp, 10.0 * CB_CST, 0.0), TOL_RO);
}

/* ---- path bookkeeping ------------------------------------------------------ */

/* cb_leak_paths_add keeps three paths named 1->3, 2->3, 2->1 and normalises
 * every flow onto them: a flow 3->1 is a negative q13, 3->2 a negative q23,
 * 1->2 a negative q21; a "flow" from a port to itself changes nothing. Each
 * case is checked alone (exact: one addition to zero) and then all together
 * (exact sums of small integers). */
static void test_paths_add_normalises_direction(void **state)
{
    (void)state;
    const struct {
        int from, to;
        double q13, q23, q21;
    } cases[] = {
        {1, 3, 1.0, 0.0, 0.0},  {3, 1, -1.0, 0.0, 0.0}, {2, 3, 0.0, 1.0, 0.0},
        {3, 2, 0.0, -1.0, 0.0}, {2, 1, 0.0, 0.0, 1.0},  {1, 2, 0.0, 0.0, -1.0},
        {1, 1, 0.0, 0.0, 0.0},  {2, 2, 0.0, 0.0, 0.0},  {3, 3, 0.0, 0.0, 0.0},
    };
    for (size_t i = 0; i < sizeof cases / sizeof *cases; i++) {
        cb_leak_paths l = {0.0, 0.0, 0.0};
        cb_leak_paths_add(&l, cases[i].from, cases[i].to, 1.0);
        if (l.q13 != cases[i].q13 || l.q23 != cases[i].q23 || l.q21 != cases[i].q21)
            fail_msg("flow 1 from P%d to P%d gave q13 %g q23 %g q21 %g, want %g %g %g",
                     cases[i].from, cases[i].to, l.q13, l.q23, l.q21,
                     cases[i].q13, cases[i].q23, cases[i].q21);
    }
    /* accumulation: 5 along 1->3, 2 back 3->1, 7 along 2->3, 3 along 2->1,
     * 4 along 1->2, 9 from P2 to itself */
    cb_leak_paths l = {0.5, 0.25, 0.125};
    cb_leak_paths_add(&l, 1, 3, 5.0);
    cb_leak_paths_add(&l, 3, 1, 2.0);
    cb_leak_paths_add(&l, 2, 3, 7.0);
    cb_leak_paths_add(&l, 2, 1, 3.0);
    cb_leak_paths_add(&l, 1, 2, 4.0);
    cb_leak_paths_add(&l, 2, 2, 9.0);
    assert_true(l.q13 == 0.5 + 5.0 - 2.0);
    assert_true(l.q23 == 0.25 + 7.0);
    assert_true(l.q21 == 0.125 + 3.0 - 4.0);
}

/* The mean over a hand-made share table equals the hand sum of the rings:
 * head ring between the head chamber and the case (P3), foot ring between
 * the foot and head chambers, scaled by share * N_P, plus the three lands.
 * Table: motoring stroke (head P1, foot P3) 0.4, pumping stroke (head P3,
 * foot P2) 0.4, a timing overlap (head P1, foot P2) 0.1 and both chambers
 * at P3 0.1. Hand sum with f = nu^x (cSt), s = share * N_P:
 *   (1,3): head ring 1->3: s ha (p1-p3); foot ring P3 foot <- P1 head, i.e.
 *          1->3: s fa (p1-p3)
 *   (3,2): head ring no dp; foot ring 2->3: s fa (p2-p3)
 *   (1,2): head ring 1->3: s ha (p1-p3); foot ring 2->1: s fa (p2-p1)
 *   (3,3): nothing
 *   lands: d13 (p1-p3), d23 (p2-p3), d21 (p2-p1).
 * Tolerance: a dozen products and sums, TOL_RO. */
static void test_paths_mean_equals_hand_sum_for_a_share_table(void **state)
{
    (void)state;
    const cb_leak_rings r = test_rings(0.4);
    const double share[4][4] = {[1][3] = 0.4, [3][2] = 0.4, [1][2] = 0.1, [3][3] = 0.1};
    const double p[4] = {0.0, 200 * CB_BAR, 600 * CB_BAR, 20 * CB_BAR};
    const double nu = 20.3 * CB_CST, f = pow(20.3, 0.4);
    const int np = 3;
    cb_leak_paths l;
    cb_leak_paths_mean(&r, share, np, p, nu, &l);
    const double s13 = 0.4 * np, s32 = 0.4 * np, s12 = 0.1 * np;
    const double d13 = p[1] - p[3], d23 = p[2] - p[3], d21 = p[2] - p[1];
    const double q13 = f * (s13 * (r.head_alpha + r.foot_alpha) * d13 +
                            s12 * r.head_alpha * d13 + r.dist_13 * d13);
    const double q23 = f * (s32 * r.foot_alpha * d23 + r.dist_23 * d23);
    const double q21 = f * (s12 * r.foot_alpha * d21 + r.dist_21 * d21);
    assert_rel(l.q13, q13, TOL_RO);
    assert_rel(l.q23, q23, TOL_RO);
    assert_rel(l.q21, q21, TOL_RO);
    /* the same state with cb_leak_ring per ring: one viscosity convention */
    const double q23_ring = 0.4 * np * cb_leak_ring(r.foot_alpha, d23, nu, 0.4) +
                            cb_leak_ring(r.dist_23, d23, nu, 0.4);
    assert_rel(l.q23, q23_ring, TOL_RO);
    /* magnitude at the reference design's alphas (expected: a few % of
     * Q2 = 5.7 L/min): P2->P3 some 0.1 L/min */
    assert_true(l.q23 / CB_LPM > 0.03 && l.q23 / CB_LPM < 0.3);
}

/* The piston rings scale with the number of pistons, the distributor lands
 * do not: q(2 N) - q(N) = q(N) - q(0) = the rings' part, and q(0) is the
 * lands alone. Tolerance TOL_RO of the largest term (differences of sums). */
static void test_rings_scale_with_piston_count_lands_do_not(void **state)
{
    (void)state;
    const cb_leak_rings r = test_rings(0.4);
    const double share[4][4] = {[1][3] = 0.5, [3][2] = 0.5};
    const double p[4] = {0.0, 150 * CB_BAR, 420 * CB_BAR, 25 * CB_BAR};
    cb_leak_paths l0, l3, l6;
    cb_leak_paths_mean(&r, share, 0, p, 30.0 * CB_CST, &l0);
    cb_leak_paths_mean(&r, share, 3, p, 30.0 * CB_CST, &l3);
    cb_leak_paths_mean(&r, share, 6, p, 30.0 * CB_CST, &l6);
    const double f = pow(30.0, 0.4);
    assert_rel(l0.q13, f * r.dist_13 * (p[1] - p[3]), TOL_RO);
    assert_rel(l0.q23, f * r.dist_23 * (p[2] - p[3]), TOL_RO);
    assert_rel(l0.q21, f * r.dist_21 * (p[2] - p[1]), TOL_RO);
    assert_rel(l6.q13 - l3.q13, l3.q13 - l0.q13, TOL_RO * l6.q13 / (l3.q13 - l0.q13));
    assert_rel(l6.q23 - l3.q23, l3.q23 - l0.q23, TOL_RO * l6.q23 / (l3.q23 - l0.q23));
    assert_true(l3.q13 - l0.q13 > 0.0 && l3.q23 - l0.q23 > 0.0);
}

/* The mean is linear in the pressures relative to p3 when all of them are
 * scaled (eq. 12 is linear in every dp): scaling (p - p3) by k scales every
 * path by k; and at equal port pressures nothing leaks. Tolerance TOL_RO. */
static void test_paths_mean_linear_in_pressure_differences(void **state)
{
    (void)state;
    const cb_leak_rings r = test_rings(0.4);
    const double share[4][4] = {[1][3] = 0.45, [3][2] = 0.45, [1][2] = 0.05, [3][3] = 0.05};
    const double p3 = 20 * CB_BAR;
    const double p[4] = {0.0, 200 * CB_BAR, 600 * CB_BAR, p3};
    const double k = 1.75;
    const double pk[4] = {0.0, p3 + k * (p[1] - p3), p3 + k * (p[2] - p3), p3};
    cb_leak_paths a, b, z;
    cb_leak_paths_mean(&r, share, 3, p, 20.0 * CB_CST, &a);
    cb_leak_paths_mean(&r, share, 3, pk, 20.0 * CB_CST, &b);
    assert_rel(b.q13, k * a.q13, TOL_RO);
    assert_rel(b.q23, k * a.q23, TOL_RO);
    assert_rel(b.q21, k * a.q21, TOL_RO);
    const double pe[4] = {0.0, 77 * CB_BAR, 77 * CB_BAR, 77 * CB_BAR};
    cb_leak_paths_mean(&r, share, 3, pe, 20.0 * CB_CST, &z);
    assert_true(z.q13 == 0.0 && z.q23 == 0.0 && z.q21 == 0.0);
}

/* ---- leakage power --------------------------------------------------------- */

/* cb_leak_power = (p1-p3) q13 + (p2-p3) q23 + (p2-p1) q21, and it is the
 * dissipation of the rings and lands: each one passes Q = alpha f dp along
 * its own dp and dissipates alpha f dp^2 >= 0, whatever the pressures. So
 * the power equals the hand sum of s alpha f dp^2 over the rings (an
 * independent expression, not the formula restated) and is >= 0 at booster
 * pressures (p2 > p1 > p3), reducer pressures (p1 < p2 feeding) and even
 * non-physical orderings (p3 above p1). Tolerance TOL_RO (all terms have the
 * same sign, no cancellation). */
static void test_leak_power_is_sum_of_dp_times_q_and_nonnegative(void **state)
{
    (void)state;
    const cb_leak_rings r = test_rings(0.4);
    const double share[4][4] = {[1][3] = 0.4, [3][2] = 0.4, [1][2] = 0.1, [3][3] = 0.1};
    const int np = 3;
    for (int i = 0; i < 2000; i++) {
        double p[4] = {0.0, uniform(0.0, 500 * CB_BAR), uniform(0.0, 1000 * CB_BAR),
                       uniform(0.0, 60 * CB_BAR)};
        if (i < 1000) { /* physical booster pressures: p2 > p1 > p3 */
            p[1] = p[3] + uniform(1 * CB_BAR, 400 * CB_BAR);
            p[2] = p[1] + uniform(1 * CB_BAR, 600 * CB_BAR);
        }
        const double nu = uniform(5.0, 200.0) * CB_CST, f = pow(nu / CB_CST, 0.4);
        cb_leak_paths l;
        cb_leak_paths_mean(&r, share, np, p, nu, &l);
        const double w = cb_leak_power(&l, p);
        const double d13 = p[1] - p[3], d23 = p[2] - p[3], d21 = p[2] - p[1];
        const double hand =
            f * (0.4 * np * (r.head_alpha * d13 * d13 + r.foot_alpha * d13 * d13) +
                 0.4 * np * r.foot_alpha * d23 * d23 +
                 0.1 * np * (r.head_alpha * d13 * d13 + r.foot_alpha * d21 * d21) +
                 r.dist_13 * d13 * d13 + r.dist_23 * d23 * d23 + r.dist_21 * d21 * d21);
        assert_rel(w, hand, TOL_RO);
        assert_true(w >= 0.0);
        if (i < 1000)
            assert_true(l.q13 > 0.0 && l.q23 > 0.0 && l.q21 > 0.0);
    }
}

/* Magnitude at the paper's reference point (200 bar in, ~470 bar out, 20
 * bar p3, 50 degC oil ~ 26 cSt): the reference alphas give a total leakage
 * power of tens of watts, about 1-3 % of the ~6.7 kW input (expected:
 * leakage a few % of Q2). Bounds a factor ~3 either side: this is a sanity
 * check on the units of alpha, which were it off by 1e5 (per Pa vs per bar)
 * or 60 (per s vs per min) would leave the band. */
static void test_reference_leak_power_is_a_few_percent_of_input(void **state)
{
    (void)state;
    const cb_leak_rings r = test_rings(0.4);
    const double share[4][4] = {[1][3] = 0.5, [3][2] = 0.5};
    const double p[4] = {0.0, 200 * CB_BAR, 470 * CB_BAR, 20 * CB_BAR};
    cb_leak_paths l;
    cb_leak_paths_mean(&r, share, 3, p, 26.0 * CB_CST, &l);
    const double w = cb_leak_power(&l, p), p_in = 200 * CB_BAR * 20 * CB_LPM;
    assert_true(w / p_in > 0.005 && w / p_in < 0.06);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_ring_flow_is_linear_and_odd_in_dp),
        cmocka_unit_test(test_zero_dp_gives_zero_flow),
        cmocka_unit_test(test_alpha_is_the_flow_per_pascal_at_one_cst),
        cmocka_unit_test(test_ring_flow_scales_as_viscosity_to_the_exponent),
        cmocka_unit_test(test_paths_add_normalises_direction),
        cmocka_unit_test(test_paths_mean_equals_hand_sum_for_a_share_table),
        cmocka_unit_test(test_rings_scale_with_piston_count_lands_do_not),
        cmocka_unit_test(test_paths_mean_linear_in_pressure_differences),
        cmocka_unit_test(test_leak_power_is_sum_of_dp_times_q_and_nonnegative),
        cmocka_unit_test(test_reference_leak_power_is_a_few_percent_of_input),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
