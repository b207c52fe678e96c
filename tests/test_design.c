/* camboost: tests of the design-file loader and the validator (src/design.c
 * over the parameter table of src/params.c; paper §2.2, docs/model.md §2,
 * §12). The table's public API, saving and settings files: test_params.c;
 * the INI reader's rules: test_ini.c.
 *
 * Each test is named for the fact it checks. Errors are checked by status
 * and by the one-line message: it must name the file and line where known,
 * the key, the value and the bound. Unit conversions are a single multiply
 * (or the degC offset): exact to 2 ulps of the SI value. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "camboost/units.h"
#include "camboost/camboost.h"

#ifndef CB_SOURCE_DIR
#define CB_SOURCE_DIR "."
#endif


static void assert_rel(double got, double want, double rel, const char *what)
{
    const double scale = fabs(want) > 0 ? fabs(want) : 1.0;
    if (!(fabs(got - want) <= rel * scale))
        fail_msg("%s: got %.17g, want %.17g (relative tolerance %g)", what,
                 got, want, rel);
}

static void assert_contains(const char *text, const char *part)
{
    if (!strstr(text, part))
        fail_msg("message \"%s\" does not contain \"%s\"", text, part);
}

/* a and b hold the same value for every parameter (by its text, which
 * reads back exactly), except the one named `except` (NULL: none). */
static void assert_same_parameters(const cb_design *a, const cb_design *b,
                                   const char *except, const char *hint)
{
    for (size_t i = 0; i < cb_param_count(); i++) {
        cb_param_info p;
        assert_int_equal(cb_param_info_at(i, &p), CB_OK);
        if (except && strcmp(p.name, except) == 0)
            continue;
        char ta[CB_PATH_MAX], tb[CB_PATH_MAX];
        assert_int_equal(cb_design_get_text(a, p.name, ta, sizeof ta, NULL), CB_OK);
        assert_int_equal(cb_design_get_text(b, p.name, tb, sizeof tb, NULL), CB_OK);
        if (strcmp(ta, tb) != 0)
            fail_msg("%s: '%s' != '%s'%s", p.name, ta, tb, hint);
    }
}

/* Load `text` as design file "bad.ini"; expect `status` and a message
 * containing each of the NULL-terminated parts; the output design must be
 * left untouched. */
static void expect_load_error(const char *text, cb_status status, ...)
{
    cb_design d, before;
    memset(&d, 0x5a, sizeof d);
    before = d;
    cb_error err = CB_ERROR_INIT;
    cb_status st = cb_design_load_string(text, "bad.ini", &d, &err);
    if (st != status)
        fail_msg("status %d (%s), want %d (%s); message \"%s\"", (int)st,
                 cb_status_text(st), (int)status, cb_status_text(status),
                 err.message);
    assert_int_equal(err.status, status);
    if (strchr(err.message, '\n'))
        fail_msg("message is not one line: \"%s\"", err.message);
    va_list ap;
    va_start(ap, status);
    for (const char *part; (part = va_arg(ap, const char *));)
        assert_contains(err.message, part);
    va_end(ap);
    assert_memory_equal(&d, &before, sizeof d);
}

/* ---- the parameter table and the reference ---------------------------- */

/* The built-in reference is valid, and a machine one could build (docs/model.md
 * §2, §12): pressure angle within its 30 deg limit, a convex-side curvature
 * margin above 2 roller radii, dead volumes of the order of 1 cc (0.3-3 cc),
 * the roller inside the piston head (diameter and length below D_h), the
 * foot step smaller than the head, the head land still guided at the outer
 * dead centre. */
static void builtin_reference_is_a_buildable_machine(void **state)
{
    (void)state;
    cb_design d;
    cb_design_reference(&d);
    assert_string_equal(d.name, "reference");
    cb_error err = CB_ERROR_INIT;
    if (cb_design_validate(&d, &err) != CB_OK)
        fail_msg("reference invalid: %s", err.message);
    cb_design_summary s;
    assert_int_equal(cb_design_summarize(&d, 0.1 * CB_DEG, &s, &err), CB_OK);
    assert_true(s.max_pressure_angle <= 30.0 * CB_DEG);
    assert_true(s.max_pressure_angle <= d.max_pressure_angle);
    assert_true(s.min_curvature_margin >= 2.0);
    assert_true(s.min_curvature_margin >= d.min_curvature_margin);
    assert_true(d.head_dead_volume >= 0.3e-6 && d.head_dead_volume <= 3e-6);
    assert_true(d.foot_dead_volume >= 0.3e-6 && d.foot_dead_volume <= 3e-6);
    assert_true(2.0 * d.roller_radius < d.head_diameter);
    assert_true(d.roller_length < d.head_diameter);
    assert_true(d.foot_diameter < d.head_diameter);
    assert_true(d.base_radius + d.stroke - d.guide_head_radius < d.head_length);
}

/* designs/reference.ini is the built-in reference written out: loading it
 * gives the same design, every table row bit for bit, the texts and the
 * name too (the loader names a design after its file). */
static void reference_ini_file_is_the_builtin_reference(void **state)
{
    (void)state;
    cb_design ref, file;
    cb_design_reference(&ref);
    cb_error err = CB_ERROR_INIT;
    cb_status st = cb_design_load(CB_SOURCE_DIR "/designs/reference.ini", &file, &err);
    if (st != CB_OK)
        fail_msg("designs/reference.ini: %s", err.message);
    assert_same_parameters(&ref, &file, NULL,
                           " (built-in vs designs/reference.ini: the table changed; regenerate the"
                           " file with camboost design --ini, keeping its header)");
    assert_string_equal(file.name, ref.name);
    assert_string_equal(file.bearing_series, ref.bearing_series);
    assert_string_equal(file.profile_file, "");
    assert_int_equal(file.cam_law, ref.cam_law);
    assert_int_equal(file.bearing_lubrication, ref.bearing_lubrication);
    /* no field outside the table differs either */
    assert_memory_equal(&file, &ref, sizeof ref);
}

/* A design file overrides only what it names: one key changed, every other
 * row stays at its reference value. */
static void design_file_overriding_one_key_keeps_the_others(void **state)
{
    (void)state;
    cb_design ref, d;
    cb_design_reference(&ref);
    cb_error err = CB_ERROR_INIT;
    cb_status st = cb_design_load_string("# one change\n[piston]\nhead_dead_volume_cc = 1.5\n",
                                         "one.ini", &d, &err);
    if (st != CB_OK)
        fail_msg("%s", err.message);
    assert_rel(d.head_dead_volume, 1.5e-6, 2 * DBL_EPSILON, "head dead volume m3");
    assert_same_parameters(&ref, &d, "piston.head_dead_volume_cc", "");
    /* an empty file is the reference */
    assert_int_equal(cb_design_load_string("", "empty.ini", &d, &err), CB_OK);
    assert_same_parameters(&ref, &d, NULL, "");
}

/* Values are in the units named by their keys and stored in SI: mm -> m,
 * deg -> rad, cc -> m3, g -> kg, bar -> Pa, degC -> K (offset), cSt ->
 * m2/s, 1/GPa -> 1/Pa, mm2 -> m2, (L/min)/bar -> (m3/s)/Pa. Tolerance: one
 * rounding of the product and one of the decimal literal, 2 ulps. */
static void values_are_read_in_the_units_of_their_keys(void **state)
{
    (void)state;
    cb_design d;
    cb_error err = CB_ERROR_INIT;
    const char *text =
        "[cam]\nstroke_mm = 9\ndwell_outer_deg = 10\nlaw = cosine\n"
        "[piston]\nfoot_dead_volume_cc = 0.5\nmass_g = 120\n"
        "[fluid]\nbulk_modulus_bar = 16000\ntemp_min_c = 0\n"
        "viscosity_40c_cst = 32\nbarus_per_gpa = 18\n"
        "[port_p1]\ndistributor_area_mm2 = 100\n"
        "[seals]\nhead_ring_alpha_lpm_per_bar = 0.0006\n"
        "[machine]\nlobes = 4 ; inline comment\n";
    cb_status st = cb_design_load_string(text, "units.ini", &d, &err);
    if (st != CB_OK)
        fail_msg("%s", err.message);
    const double e = 2 * DBL_EPSILON;
    assert_rel(d.stroke, 0.009, e, "stroke_mm = 9");
    assert_rel(d.dwell_outer, 10.0 * M_PI / 180.0, e, "dwell_outer_deg = 10");
    assert_int_equal(d.cam_law, CB_CAM_COSINE);
    assert_rel(d.foot_dead_volume, 0.5e-6, e, "foot_dead_volume_cc");
    assert_rel(d.piston_mass, 0.120, e, "mass_g");
    assert_rel(d.bulk_modulus0, 1.6e9, e, "bulk_modulus_bar");
    assert_rel(d.temp_min, 273.15, e, "temp_min_c = 0");
    assert_rel(d.nu40, 32e-6, e, "viscosity_40c_cst");
    assert_rel(d.barus_alpha, 18e-9, e, "barus_per_gpa");
    assert_rel(d.port[0].distributor_area, 100e-6, e, "distributor_area_mm2");
    assert_rel(d.head_ring_alpha, 0.0006 * 1e-3 / 60.0 / 1e5, 4 * DBL_EPSILON, "(L/min)/bar");
    assert_int_equal(d.lobes, 4);
    /* and back: cb_design_get gives the engineering value */
    double v;
    assert_int_equal(cb_design_get(&d, "cam.stroke_mm", &v, &err), CB_OK);
    assert_rel(v, 9.0, e, "get stroke");
    assert_int_equal(cb_design_get(&d, "fluid.temp_min_c", &v, &err), CB_OK);
    assert_rel(v, 0.0, e, "get degC");
    /* cb_design_set_text reads the same units */
    assert_int_equal(cb_design_set_text(&d, "cam.stroke_mm", "7.5", &err), CB_OK);
    assert_rel(d.stroke, 7.5e-3, e, "set stroke_mm = 7.5");
    assert_int_equal(cb_design_set_text(&d, "fluid.temp_max_c", "100", &err), CB_OK);
    assert_rel(d.temp_max, 373.15, e, "set temp_max_c = 100");
}

/* A relative profile path is relative to the design file's directory, an
 * absolute one is kept (cb_design_load). */
static void profile_path_is_relative_to_the_design_file(void **state)
{
    (void)state;
    cb_design d;
    cb_error err = CB_ERROR_INIT;
    assert_int_equal(cb_design_load(CB_SOURCE_DIR "/tests/data/table_cosine.ini", &d, &err),
                     CB_OK);
    assert_string_equal(d.profile_file, CB_SOURCE_DIR "/tests/data/profile_cosine_4lobes.csv");
    assert_string_equal(d.name, "table_cosine");
}

/* ---- load errors, by class -------------------------------------------- */

static void unknown_key_names_file_line_key_and_section(void **state)
{
    (void)state;
    cb_design d;
    cb_error err;
    cb_design_reference(&d);
    assert_int_equal(cb_design_load_string("[piston]\nhead_dead_volume_cc = 1\nx = 3\n",
                                           "bad.ini", &d, &err),
                     CB_ERR_UNKNOWN_KEY);
    assert_string_equal(err.message,
                        "bad.ini:3: unknown key 'x' in [piston] (keys: head_diameter_mm, "
                        "foot_diameter_mm, mass_g, head_length_mm, guide_head_radius_mm, "
                        "guide_foot_radius_mm, guide_head_length_mm, guide_foot_length_mm, "
                        "head_dead_volume_cc, foot_dead_volume_cc)");
}

static void unknown_section_names_file_line_and_section(void **state)
{
    (void)state;
    expect_load_error("[machine]\npistons = 3\n[nosuch]\nkey = 1\n",
                      CB_ERR_UNKNOWN_KEY, "bad.ini:3: unknown section [nosuch] (sections: machine, cam",
                      "intensifier)", NULL);
    /* an empty unknown section too */
    expect_load_error("[machine]\n[nosuch]\n", CB_ERR_UNKNOWN_KEY, "bad.ini:2: unknown section",
                      NULL);
}

/* A line that is neither [section], key = value nor a comment. The first
 * error in the file is the one reported, with its own line, whether it is a
 * syntax error or a key error (regression: a syntax error before a key
 * error used to be reported with the key error's text at the syntax
 * error's line). */
static void syntax_error_names_file_and_line(void **state)
{
    (void)state;
    expect_load_error("[cam]\nstroke_mm 9\n", CB_ERR_SYNTAX,
                      "bad.ini:2: syntax error", NULL);
    expect_load_error("[cam\nstroke_mm = 9\n", CB_ERR_SYNTAX,
                      "bad.ini:1: syntax error", NULL);
    expect_load_error("[piston]\nfoo\nhead_dead_volume_cc = 1\nbogus = 2\n",
                      CB_ERR_SYNTAX, "bad.ini:2: syntax error", NULL);
    expect_load_error("[piston]\nbogus = 2\nfoo\n", CB_ERR_UNKNOWN_KEY,
                      "bad.ini:2: unknown key 'bogus' in [piston]", NULL);
}

static void non_numeric_value_names_key_and_value(void **state)
{
    (void)state;
    expect_load_error("[cam]\nstroke_mm = abc\n", CB_ERR_SYNTAX,
                      "bad.ini:2: [cam] stroke_mm = 'abc' is not a number", NULL);
    expect_load_error("[cam]\nstroke_mm = 9mm\n", CB_ERR_SYNTAX,
                      "[cam] stroke_mm = '9mm' is not a number", NULL);
    expect_load_error("[cam]\nstroke_mm =\n", CB_ERR_SYNTAX,
                      "[cam] stroke_mm = '' is not a number", NULL);
    expect_load_error("[cam]\nstroke_mm = nan\n", CB_ERR_SYNTAX, "is not a number", NULL);
    expect_load_error("[cam]\nstroke_mm = inf\n", CB_ERR_SYNTAX, "is not a number", NULL);
    expect_load_error("[cam]\nstroke_mm = 0x1p3\n", CB_ERR_SYNTAX,
                      "[cam] stroke_mm = '0x1p3' is not a decimal number", NULL);
    expect_load_error("[cam]\nstroke_mm = 1e999\n", CB_ERR_RANGE,
                      "[cam] stroke_mm = '1e999' is too large", NULL);
    expect_load_error("[cam]\nstroke_mm = 1e-320\n", CB_ERR_RANGE,
                      "[cam] stroke_mm = '1e-320' is too small", NULL);
}

static void out_of_range_value_names_key_value_and_range(void **state)
{
    (void)state;
    expect_load_error("[cam]\nstroke_mm = 200\n", CB_ERR_RANGE,
                      "bad.ini:2: [cam] stroke_mm = 200 is out of range [0.5, 100] mm", NULL);
    expect_load_error("[machine]\npistons = 0\n", CB_ERR_RANGE,
                      "bad.ini:2: [machine] pistons = 0 is out of range [1, 32]", NULL);
    expect_load_error("[fluid]\ntemp_min_c = -100\n", CB_ERR_RANGE,
                      "[fluid] temp_min_c = -100 is out of range [-60, 200] degC", NULL);
    expect_load_error("[cam]\nlaw = spiral\n", CB_ERR_RANGE,
                      "bad.ini:2: [cam] law = 'spiral' is unknown", NULL);
    expect_load_error("[bearing]\nseries = 999\n", CB_ERR_RANGE,
                      "[bearing] series = '999' is unknown", NULL);
    expect_load_error("[bearing]\nlubrication = honey\n", CB_ERR_RANGE,
                      "[bearing] lubrication = 'honey' is unknown", NULL);
}

static void non_integer_count_is_rejected(void **state)
{
    (void)state;
    expect_load_error("[machine]\npistons = 2.5\n", CB_ERR_RANGE,
                      "bad.ini:2: [machine] pistons = 2.5 must be an integer", NULL);
    expect_load_error("[machine]\nlobes = 4.0001\n", CB_ERR_RANGE,
                      "[machine] lobes = 4.0001 must be an integer", NULL);
}

/* The stepped piston needs a foot smaller than its head (A_a > 0). */
static void foot_diameter_not_below_head_diameter_is_rejected(void **state)
{
    (void)state;
    expect_load_error("[piston]\nfoot_diameter_mm = 30\n", CB_ERR_GEOMETRY,
                      "bad.ini: [piston] foot_diameter_mm = 30 must be smaller than head_diameter_mm = 24.6",
                      NULL);
    expect_load_error("[piston]\nfoot_diameter_mm = 24.6\n", CB_ERR_GEOMETRY,
                      "foot_diameter_mm = 24.6 must be smaller", NULL);
}

/* A 20 mm stroke on the 40 mm base radius, 4 lobes, gives rho' = 38 mm/rad
 * and phi ~ 37 deg > 30. */
static void stroke_larger_than_the_cam_allows_is_rejected(void **state)
{
    (void)state;
    expect_load_error("[cam]\nstroke_mm = 20\n", CB_ERR_GEOMETRY,
                      "bad.ini: [cam] stroke_mm = 20 is larger than the cam allows",
                      "exceeds max_pressure_angle_deg = 30", NULL);
}

/* The reference's 20 deg pressure angle breaks a 15 deg limit. */
static void pressure_angle_over_the_limit_is_rejected(void **state)
{
    (void)state;
    expect_load_error("[cam]\nmax_pressure_angle_deg = 15\n", CB_ERR_GEOMETRY,
                      "pressure angle 20.0 deg", "exceeds max_pressure_angle_deg = 15",
                      NULL);
}

/* Undercut: |R_p| at the inner dead centre (87 mm) below twice the roller
 * radius, with a huge roller (50 mm: margin 1.7), or with a small base
 * radius (20 mm: R_p = 400/(20 - 58) = -10.4 mm, margin 1.3; the pressure
 * angle limit raised so the undercut is the first fault). */
static void undercut_is_rejected(void **state)
{
    (void)state;
    expect_load_error("[roller]\nradius_mm = 50\n", CB_ERR_GEOMETRY,
                      "bad.ini: [roller] radius_mm = 50 undercuts the cam",
                      "below min_curvature_margin = 2", NULL);
    expect_load_error("[cam]\nbase_radius_mm = 20\nmax_pressure_angle_deg = 45\n[roller]\nradius_mm = 8\n",
                      CB_ERR_GEOMETRY, "[roller] radius_mm = 8 undercuts the cam",
                      "curvature margin 1.3", NULL);
    /* and the margin is a parameter: 11 roller radii asked, 10.9 available */
    expect_load_error("[cam]\nmin_curvature_margin = 11\n[roller]\nradius_mm = 8\n", CB_ERR_GEOMETRY,
                      "undercuts the cam", "min_curvature_margin = 11", NULL);
}

static void missing_design_file_is_a_file_error(void **state)
{
    (void)state;
    cb_design d;
    cb_error err = CB_ERROR_INIT;
    const char *path = CB_SOURCE_DIR "/tests/data/no_such_design.ini";
    assert_int_equal(cb_design_load(path, &d, &err), CB_ERR_FILE);
    assert_int_equal(err.status, CB_ERR_FILE);
    assert_contains(err.message, path);
    assert_contains(err.message, "cannot open");
}

/* cb_design_set_text: the same classes, the message without file and line,
 * and the design unchanged after an error. */
static void design_set_rejects_each_class_and_leaves_the_design(void **state)
{
    (void)state;
    static const struct {
        const char *name, *value;
        cb_status status;
        const char *message;
    } cases[] = {
        {"piston.x", "1", CB_ERR_UNKNOWN_KEY, "unknown key 'x' in [piston]"},
        {"nosuch.x", "1", CB_ERR_UNKNOWN_KEY, "unknown section [nosuch]"},
        {"cam.stroke_mm", "abc", CB_ERR_SYNTAX, "[cam] stroke_mm = 'abc' is not a number"},
        {"cam.stroke_mm", "200", CB_ERR_RANGE,
         "[cam] stroke_mm = 200 is out of range [0.5, 100] mm"},
        {"machine.pistons", "2.5", CB_ERR_RANGE, "[machine] pistons = 2.5 must be an integer"},
        {"cam.law", "spiral", CB_ERR_RANGE, "[cam] law = 'spiral' is unknown"},
        {"bearing.series", "999", CB_ERR_RANGE, "[bearing] series = '999' is unknown"},
        {"intensifier.outlet_pressure_bar", "-3", CB_ERR_RANGE,
         "[intensifier] outlet_pressure_bar = -3 is out of range [0, 5000] bar"},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        cb_design d, ref;
        cb_design_reference(&d);
        ref = d;
        cb_error err = CB_ERROR_INIT;
        assert_int_equal(cb_design_set_text(&d, cases[i].name, cases[i].value, &err),
                         cases[i].status);
        assert_contains(err.message, cases[i].message);
        /* a key that is not in the table is still named, for a front-end
         * that points at it (the Python package's Error.param) */
        if (cases[i].status == CB_ERR_UNKNOWN_KEY && strcmp(cases[i].name, "piston.x") == 0)
            assert_string_equal(err.param, "piston.x");
        assert_memory_equal(&d, &ref, sizeof d);
    }
    /* set does not validate: geometry is checked by cb_design_validate */
    cb_design d;
    cb_design_reference(&d);
    cb_error err = CB_ERROR_INIT;
    assert_int_equal(cb_design_set_text(&d, "piston.foot_diameter_mm", "30", &err), CB_OK);
    assert_int_equal(cb_design_validate(&d, &err), CB_ERR_GEOMETRY);
    assert_contains(err.message, "foot_diameter_mm = 30 must be smaller");
    /* a NULL error pointer is allowed */
    assert_int_equal(cb_design_set_text(&d, "piston.x", "1", NULL), CB_ERR_UNKNOWN_KEY);
}

/* A design built in code skips the loader: validation checks the ranges. */
static void validate_checks_ranges_of_a_design_built_in_code(void **state)
{
    (void)state;
    cb_design d;
    cb_design_reference(&d);
    d.stroke = 0.2; /* 200 mm */
    cb_error err = CB_ERROR_INIT;
    assert_int_equal(cb_design_validate(&d, &err), CB_ERR_RANGE);
    assert_contains(err.message, "[cam] stroke_mm = 200 is out of range [0.5, 100] mm");
    cb_design_reference(&d);
    d.nu40 = NAN;
    assert_int_equal(cb_design_validate(&d, &err), CB_ERR_RANGE);
    assert_contains(err.message, "viscosity_40c_cst");
}

/* The fluid model's own limits are part of validation, so `design` refuses
 * what `point` refuses: a thin oil (1.5 cSt at 40 degC, 0.6 at 100) whose
 * Walther fit falls below the D341 floor of 0.21 cSt before 250 degC. The
 * model refuses the same design with the same status. */
static void validation_refuses_what_the_fluid_model_refuses(void **state)
{
    (void)state;
    const char *text = "[fluid]\nviscosity_40c_cst = 1.5\nviscosity_100c_cst = 0.6\n"
                       "temp_max_c = 250\n";
    expect_load_error(text, CB_ERR_RANGE, "bad.ini: [fluid] temp_max_c:", "too hot", NULL);
    cb_design d;
    cb_error err = CB_ERROR_INIT;
    assert_int_equal(cb_design_load_string(text, "bad.ini", &d, &err), CB_ERR_RANGE);
    assert_string_equal(err.param, "fluid.temp_max_c");
    assert_true(err.has_value && err.value == 250.0);
    /* set the same in code: validate and the model agree */
    cb_design_reference(&d);
    assert_int_equal(cb_design_set_text(&d, "fluid.viscosity_40c_cst", "1.5", NULL), CB_OK);
    assert_int_equal(cb_design_set_text(&d, "fluid.viscosity_100c_cst", "0.6", NULL), CB_OK);
    assert_int_equal(cb_design_set_text(&d, "fluid.temp_max_c", "250", NULL), CB_OK);
    cb_status st = cb_design_validate(&d, &err);
    assert_int_equal(st, CB_ERR_RANGE);
    cb_model *m = NULL;
    assert_int_equal(cb_model_create(&d, 1.0 * CB_DEG, &m, &err), st);
    assert_null(m);
    /* the table's expansion range is the fluid model's: 2e-3 1/K */
    expect_load_error("[fluid]\nthermal_expansion_per_k = 0.005\n", CB_ERR_RANGE,
                      "bad.ini:2: [fluid] thermal_expansion_per_k = 0.005 is out of range [0, 0.002] 1/K",
                      NULL);
    assert_int_equal(cb_design_load_string("[fluid]\nthermal_expansion_per_k = 0.002\n", "ok.ini",
                                           &d, &err), CB_OK);
}

/* A friction curve file is read by validation: a missing one is refused
 * with the key named, a good one accepted (relative to the design file). */
static void friction_files_are_checked_by_validation(void **state)
{
    (void)state;
    expect_load_error("[friction]\npiston_bore_file = no_such_curve.csv\n", CB_ERR_FILE,
                      "bad.ini: [friction] piston_bore_file: no_such_curve.csv: cannot open", NULL);
    cb_design d;
    cb_error err = CB_ERROR_INIT;
    assert_int_equal(cb_design_load_string("[friction]\nroller_bushing_file = nope.csv\n", "b.ini",
                                           &d, &err), CB_ERR_FILE);
    assert_string_equal(err.param, "friction.roller_bushing_file");
    char path[] = "/tmp/cb_design_XXXXXX";
    int fd = mkstemp(path);
    assert_true(fd >= 0);
    FILE *f = fdopen(fd, "w");
    fprintf(f, "[friction]\npiston_bore_file = %s/tests/data/friction_piston_bore.csv\n",
            CB_SOURCE_DIR);
    fclose(f);
    if (cb_design_load(path, &d, &err) != CB_OK)
        fail_msg("%s", err.message);
    unlink(path);
    cb_model *m = NULL;
    if (cb_model_create(&d, 1.0 * CB_DEG, &m, &err) != CB_OK)
        fail_msg("%s", err.message);
    cb_model_free(m);
}

/* Range errors of a file carry the parameter as fields. */
static void load_errors_carry_the_parameter(void **state)
{
    (void)state;
    cb_design d;
    cb_error err = CB_ERROR_INIT;
    assert_int_equal(cb_design_load_string("[cam]\nstroke_mm = 200\n", "bad.ini", &d, &err),
                     CB_ERR_RANGE);
    assert_string_equal(err.param, "cam.stroke_mm");
    assert_true(err.has_value && err.has_range);
    assert_true(err.value == 200.0 && err.min == 0.5 && err.max == 100.0);
    assert_int_equal(cb_design_load_string("[cam]\nstroke_mm = 20\n", "bad.ini", &d, &err),
                     CB_ERR_GEOMETRY);
    assert_string_equal(err.param, "cam.stroke_mm");
    assert_true(err.has_value && err.value == 20.0);
}

/* [intensifier] is a design section: a design file may set it. */
static void intensifier_section_is_part_of_a_design_file(void **state)
{
    (void)state;
    cb_design d;
    cb_error err = CB_ERROR_INIT;
    if (cb_design_load_string("[machine]\npistons = 3\n[intensifier]\nstroke_mm = 50\n"
                              "ratio = 3\nbulk_modulus_mpa = 1500\n", "d.ini", &d, &err) != CB_OK)
        fail_msg("%s", err.message);
    assert_rel(d.intensifier.stroke, 0.05, 2 * DBL_EPSILON, "intensifier stroke");
    assert_int_equal(d.intensifier.ratio_mode, CB_INTENSIFIER_RATIO_GIVEN);
    assert_int_equal(d.intensifier.bulk_modulus_auto, 0);
    assert_rel(d.intensifier.bulk_modulus, 1.5e9, 2 * DBL_EPSILON, "bulk modulus");
    expect_load_error("[intensifier]\nfrobnicate = 1\n", CB_ERR_UNKNOWN_KEY,
                      "bad.ini:2: unknown key 'frobnicate' in [intensifier] (keys: ratio,", NULL);
}

int main(void)
{
    cb_library_init();
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(builtin_reference_is_a_buildable_machine),
        cmocka_unit_test(reference_ini_file_is_the_builtin_reference),
        cmocka_unit_test(design_file_overriding_one_key_keeps_the_others),
        cmocka_unit_test(values_are_read_in_the_units_of_their_keys),
        cmocka_unit_test(profile_path_is_relative_to_the_design_file),
        cmocka_unit_test(unknown_key_names_file_line_key_and_section),
        cmocka_unit_test(unknown_section_names_file_line_and_section),
        cmocka_unit_test(syntax_error_names_file_and_line),
        cmocka_unit_test(non_numeric_value_names_key_and_value),
        cmocka_unit_test(out_of_range_value_names_key_value_and_range),
        cmocka_unit_test(non_integer_count_is_rejected),
        cmocka_unit_test(foot_diameter_not_below_head_diameter_is_rejected),
        cmocka_unit_test(stroke_larger_than_the_cam_allows_is_rejected),
        cmocka_unit_test(pressure_angle_over_the_limit_is_rejected),
        cmocka_unit_test(undercut_is_rejected),
        cmocka_unit_test(missing_design_file_is_a_file_error),
        cmocka_unit_test(design_set_rejects_each_class_and_leaves_the_design),
        cmocka_unit_test(validate_checks_ranges_of_a_design_built_in_code),
        cmocka_unit_test(validation_refuses_what_the_fluid_model_refuses),
        cmocka_unit_test(friction_files_are_checked_by_validation),
        cmocka_unit_test(load_errors_carry_the_parameter),
        cmocka_unit_test(intensifier_section_is_part_of_a_design_file),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
