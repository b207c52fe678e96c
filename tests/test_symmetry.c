/* camboost: the rotational symmetry the quasi-static pass rests on
 * (src/model.c, setup_groove_drops; src/point_eval.c, phase_eval).
 *
 * A block rotation of 2 pi / N_P moves every piston onto the next one's
 * axis; the pistons' lobe phases are then the same set, and the channel
 * each piston's groove flow uses moves by the same number of lobes for all
 * of them. Averaged over the N_L channel positions, the groove network's
 * drop of a piston therefore depends on its lobe phase alone, not on which
 * piston it is or at which block step: the pass evaluates each phase once.
 * The drops come from the distributor's groove network (flows summed over
 * every piston sharing a channel, src/distributor.c), so this is a property
 * of the network and the kinematics, checked here on machines with
 * N_P and N_L coprime, with common factors, and with N_P > N_L and < N_L. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include <math.h>
#include <stdio.h>

#include "camboost/camboost.h"
#include "model_impl.h"

static void check_design(const char *text, int pistons, int lobes)
{
    cb_design d;
    cb_error err = CB_ERROR_INIT;
    if (text) {
        if (cb_design_load_string(text, "t.ini", &d, &err) != CB_OK)
            fail_msg("load: %s", err.message);
    } else {
        cb_design_reference(&d);
    }
    cb_model *m = NULL;
    if (cb_model_create(&d, CB_DEG, &m, &err) != CB_OK)
        fail_msg("model: %s", err.message);
    assert_int_equal(m->np, pistons);
    assert_int_equal(d.lobes, lobes);
    const int n = m->steps, np = m->np;
    for (int c = 0; c < 2; c++) {
        double largest = 0.0;
        for (int o = 0; o < n * np; o++)
            largest = fmax(largest, fabs(m->groove_drop[c][o]));
        /* the grooves carry flow: a drop that is zero everywhere would
         * make the check empty */
        assert_true(largest > 0.0);
        double worst = 0.0;
        int seen = 0;
        for (int j = 0; j < n; j++)
            for (int i = 0; i < np; i++) {
                const int k = cb_tables_index(m->t, i, j);
                /* piston i at step j against piston 0 at the step where it
                 * has the same phase */
                const int j0 = (k - m->t->piston_offset[0] + n) % n;
                worst = fmax(worst, fabs(m->groove_drop[c][j * np + i] - m->groove_drop[c][j0 * np]));
                worst = fmax(worst, fabs(m->groove_drop[c][j * np + i] - m->groove_k[c][k]));
                seen += i != 0;
            }
        assert_true(seen > 0);
        if (!(worst <= 1e-12 * largest))
            fail_msg("%d pistons / %d lobes, chamber %d: groove drops of one phase differ by %g of %g",
                     pistons, lobes, c, worst, largest);
    }
    cb_model_free(m);
}

static void variant(int pistons, int lobes)
{
    char text[256];
    snprintf(text, sizeof text,
             "[machine]\npistons = %d\nlobes = %d\nmotor_displacement_cc = 34.9\nratio = 3.27\n",
             pistons, lobes);
    check_design(text, pistons, lobes);
}

static void reference_3_pistons_4_lobes(void **state)
{
    (void)state;
    check_design(NULL, 3, 4);
}

static void coprime_5_pistons_6_lobes(void **state)
{
    (void)state;
    variant(5, 6);
}

static void common_factor_6_pistons_4_lobes(void **state)
{
    (void)state;
    variant(6, 4); /* pistons 0 and 3 share a phase */
}

static void more_pistons_than_lobes_7_5_and_fewer_4_6(void **state)
{
    (void)state;
    variant(7, 5);
    variant(4, 6);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(reference_3_pistons_4_lobes),
        cmocka_unit_test(coprime_5_pistons_6_lobes),
        cmocka_unit_test(common_factor_6_pistons_4_lobes),
        cmocka_unit_test(more_pistons_than_lobes_7_5_and_fewer_4_6),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
