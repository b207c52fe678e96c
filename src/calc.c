/* camboost: the sub-model calculators (see camboost/calc.h).
 *
 * Each calculator is an input table, a result record with its field table
 * and a compute function; the registry at the end lists them. The compute
 * functions only convert units and call the sub-models: every number comes
 * from the model's own functions (fluid.c, bearing.c, distributor.c,
 * leakage.c). */
#include "camboost/calc.h"
#include "camboost/params.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "camboost/bearing.h"
#include "camboost/distributor.h"
#include "camboost/fluid.h"
#include "camboost/leakage.h"
#include "camboost/point.h"
#include "camboost/units.h"
#include "fields_impl.h"

/* N mm in N m (the SKF catalogue's moment unit). */
#define CB_NMM 1e-3
/* Ring leakage coefficient: design-file unit (L/min)/bar at 1 cSt in SI
 * (m3/s)/Pa (eq. 12, as the parameter table converts it). */
#define LPM_PER_BAR (CB_LPM / CB_BAR)

/* ---- inputs ------------------------------------------------------------------ */

/* How a message names input i: the front-end's spelling, else its name. */
static const char *spell(const cb_calc_inputs *in, size_t i)
{
    const cb_calc_input *x = &in->calc->inputs[i];
    const char *s = in->spell ? in->spell(x, in->spell_ctx) : NULL;
    return s ? s : x->name;
}

static double val(const cb_calc_inputs *in, size_t i) { return in->value[i]; }
static int given(const cb_calc_inputs *in, size_t i) { return in->given[i]; }

/* Input i in SI. */
static double si(const cb_calc_inputs *in, size_t i)
{
    const cb_calc_input *x = &in->calc->inputs[i];
    return in->value[i] * (x->scale != 0.0 ? x->scale : 1.0) + x->shift;
}

/* The library's number rule: a decimal number and nothing else (no blanks,
 * no hexadecimal, no inf/nan, no trailing text, no overflow).
 * Local until the library's cb_parse_real lands: then call it instead. */
/* The one number rule of every reader (camboost/params.h); *why says why not. */
static int parse_number(const char *text, double *out, const char **why)
{
    *why = "no value";
    return text && cb_parse_real(text, out, why) == CB_OK;
}

/* "a, b, c" into buf (truncated to fit). */
static void join(char *buf, size_t n, const char *(*at)(size_t i))
{
    size_t used = 0;
    buf[0] = '\0';
    for (size_t i = 0; at && used < n; i++) {
        const char *w = at(i);
        if (!w)
            break;
        const int k = snprintf(buf + used, n - used, "%s%s", i ? ", " : "", w);
        if (k < 0)
            break;
        used += (size_t)k;
    }
}

const cb_calc_input *cb_calc_input_find(const cb_calc *c, const char *name, size_t *index)
{
    for (size_t i = 0; c && name && i < c->n_inputs; i++)
        if (strcmp(c->inputs[i].name, name) == 0 ||
            (c->inputs[i].short_name && strcmp(c->inputs[i].short_name, name) == 0)) {
            if (index)
                *index = i;
            return &c->inputs[i];
        }
    return NULL;
}

static cb_status find_input(const cb_calc_inputs *in, const char *name, size_t *i,
                            cb_error *err)
{
    if (!in || !in->calc)
        return cb_error_set(err, CB_ERR_INPUT, "calculator inputs not initialised (cb_calc_inputs_init)");
    if (cb_calc_input_find(in->calc, name, i))
        return CB_OK;
    char known[400];
    size_t used = 0;
    known[0] = '\0';
    for (size_t k = 0; k < in->calc->n_inputs && used < sizeof known; k++) {
        const int w = snprintf(known + used, sizeof known - used, "%s%s", k ? ", " : "",
                               in->calc->inputs[k].name);
        if (w < 0)
            break;
        used += (size_t)w;
    }
    return cb_error_set(err, CB_ERR_UNKNOWN_KEY, "calc %s: unknown input '%.60s' (inputs: %s)",
                        in->calc->name, name ? name : "(null)", known);
}

void cb_calc_inputs_init(cb_calc_inputs *in, const cb_calc *c)
{
    memset(in, 0, sizeof *in);
    in->calc = c;
    for (size_t i = 0; i < CB_CALC_MAX_INPUTS; i++)
        in->value[i] = NAN;
    if (!c)
        return;
    cb_conditions point;
    cb_conditions_default(&point);
    for (size_t i = 0; i < c->n_inputs && i < CB_CALC_MAX_INPUTS; i++) {
        const cb_calc_input *x = &c->inputs[i];
        if (x->type != CB_CALC_REAL || (x->flags & (CB_CALC_REQUIRED | CB_CALC_DEFAULT_DESIGN)))
            continue;
        if (x->flags & CB_CALC_DEFAULT_OIL_TEMP)
            in->value[i] = (point.temp - x->shift) / (x->scale != 0.0 ? x->scale : 1.0);
        else if (!x->default_text)
            in->value[i] = x->default_value;
    }
}

static cb_status set_value(cb_calc_inputs *in, size_t i, double v, cb_error *err)
{
    const cb_calc_input *x = &in->calc->inputs[i];
    if (x->type != CB_CALC_REAL)
        return cb_error_set(err, CB_ERR_INPUT, "%s takes a word, not a number", spell(in, i));
    const int open = (x->flags & CB_CALC_MIN_OPEN) != 0;
    if (!((open ? v > x->min : v >= x->min) && v <= x->max))
        return cb_error_set(err, CB_ERR_RANGE, "%s %g is out of range %c%g, %g]", spell(in, i), v,
                            open ? '(' : '[', x->min, x->max);
    in->value[i] = v;
    in->given[i] = 1;
    return CB_OK;
}

cb_status cb_calc_inputs_set(cb_calc_inputs *in, const char *name, const char *text,
                             cb_error *err)
{
    size_t i;
    cb_status st = find_input(in, name, &i, err);
    if (st != CB_OK)
        return st;
    const cb_calc_input *x = &in->calc->inputs[i];
    if (!text)
        return cb_error_set(err, CB_ERR_INPUT, "%s: no value", spell(in, i));
    if (x->type == CB_CALC_WORD) {
        const char *w = x->word_find ? x->word_find(text) : NULL;
        if (!w) {
            char known[400];
            join(known, sizeof known, x->word_at);
            return cb_error_set(err, CB_ERR_RANGE, "%s '%.60s' is unknown (known: %s)",
                                spell(in, i), text, known);
        }
        in->word[i] = w;
        in->given[i] = 1;
        return CB_OK;
    }
    double v;
    const char *why;
    if (!parse_number(text, &v, &why))
        return cb_error_set(err, CB_ERR_SYNTAX, "%s '%.60s': %s", spell(in, i), text, why);
    return set_value(in, i, v, err);
}

cb_status cb_calc_inputs_set_real(cb_calc_inputs *in, const char *name, double value,
                                  cb_error *err)
{
    size_t i;
    cb_status st = find_input(in, name, &i, err);
    return st != CB_OK ? st : set_value(in, i, value, err);
}

void cb_calc_input_describe(const cb_calc *c, size_t i, char *buf, size_t n)
{
    if (!buf || n == 0)
        return;
    buf[0] = '\0';
    if (!c || i >= c->n_inputs)
        return;
    const cb_calc_input *x = &c->inputs[i];
    cb_calc_inputs in;
    cb_calc_inputs_init(&in, c);
    char def[160], range[420];
    if (x->flags & CB_CALC_REQUIRED)
        snprintf(def, sizeof def, "required");
    else if (x->default_text)
        snprintf(def, sizeof def, "default: %s", x->default_text);
    else
        snprintf(def, sizeof def, "default %g", in.value[i]);
    if (x->type == CB_CALC_WORD) {
        char words[400];
        join(words, sizeof words, x->word_at);
        snprintf(range, sizeof range, "one of %s", words);
    } else {
        snprintf(range, sizeof range, "%s%g %s %g%s%s", x->flags & CB_CALC_MIN_OPEN ? "above " : "",
                 x->min, x->flags & CB_CALC_MIN_OPEN ? "up to" : "to", x->max, x->unit[0] ? " " : "",
                 x->unit);
    }
    snprintf(buf, n, "%s; %s; %s", x->description, def, range);
}

/* ---- shared pieces -------------------------------------------------------------- */

/* Oil temperature input (degC, range of any thermometer; the fluid model's
 * own range is checked at run time, see oil_at). */
#define TEMP_INPUT(fl)                                                           \
    {.name = "temp_c", .short_name = "temp", .unit = "°C",                        \
     .description = "oil temperature, inside the fluid model's range",           \
     .type = CB_CALC_REAL, .flags = fl, .min = -CB_ZERO_CELSIUS_K, .max = 1000.0, \
     .scale = 1.0, .shift = CB_ZERO_CELSIUS_K}
#define REAL_IN(nm, sh, un, fl, lo, hi, sc, desc)                                \
    {.name = nm, .short_name = sh, .unit = un, .description = desc,              \
     .type = CB_CALC_REAL, .flags = fl, .min = lo, .max = hi, .scale = sc}
#define FROM_DESIGN(nm, sh, un, lo, hi, sc, key, desc)                           \
    {.name = nm, .short_name = sh, .unit = un, .description = desc,              \
     .type = CB_CALC_REAL, .flags = CB_CALC_DEFAULT_DESIGN | CB_CALC_MIN_OPEN,    \
     .min = lo, .max = hi, .scale = sc, .default_text = "the design's " key}
/* The pressure the oil's viscosity and density are taken at: the machine
 * model takes them at p3 (docs/model.md §8.5), so the default is the
 * default conditions' p3 and a calculator agrees with what a point uses. */
#define OIL_P_INPUT                                                              \
    {.name = "p_bar", .short_name = "p", .unit = "bar",                           \
     .description = "oil pressure (gauge) for the viscosity and density; the machine model takes p3", \
     .type = CB_CALC_REAL, .min = 0.0, .max = 10000.0, .scale = CB_BAR,           \
     .default_value = CB_CONDITIONS_P3_DEFAULT_BAR}
#define REQ CB_CALC_REQUIRED
#define OPEN CB_CALC_MIN_OPEN

/* The design's oil at temperature input ti: the fluid model's range is the
 * bound reported ("temp_c 180: temperature 180 °C is outside ..."). */
static cb_status oil_at(const cb_calc_inputs *in, size_t ti, const cb_design *d, cb_fluid *f,
                        double *t_k, cb_error *err)
{
    cb_status st = cb_fluid_from_design(f, d, err);
    if (st != CB_OK)
        return st;
    *t_k = si(in, ti);
    cb_error e;
    if (cb_fluid_check_temperature(f, *t_k, &e) != CB_OK)
        return cb_error_set(err, CB_ERR_RANGE, "%s %g: %.400s", spell(in, ti), val(in, ti), e.message);
    return CB_OK;
}

/* Result fields: the calculator and design names; reals at 6 significant
 * digits in text (JSON carries 10). */
#define F_CALC(T)                                                                \
    {.name = "calc", .unit = "", .description = "the calculator", .type = CB_FIELD_TEXT, \
     .offset = offsetof(T, head.calc), .flags = CB_FIELD_NO_TEXT}
#define F_DESIGN(T)                                                              \
    {.name = "design", .unit = "", .description = "the design the oil and defaults come from", \
     .type = CB_FIELD_TEXT, .offset = offsetof(T, head.design)}
#define F_R(T, member, nm, un, sc, desc) CB_F_REAL(T, member, nm, un, sc, "%.6g", 0u, desc)
#define F_TEMP(T, member, nm, desc)                                              \
    {.name = nm, .unit = "°C", .description = desc, .type = CB_FIELD_REAL,        \
     .offset = offsetof(T, member), .shift = -CB_ZERO_CELSIUS_K, .format = "%.6g"}
#define TABLE(var, nm, T, desc, arr)                                             \
    const cb_field_table var = {.name = nm, .description = desc, .fields = arr,   \
                                .n = CB_F_COUNT(arr), .record_size = sizeof(T)}

/* ---- oil ------------------------------------------------------------------------ */

enum { OIL_TEMP, OIL_P };
static const cb_calc_input oil_inputs[] = {
    TEMP_INPUT(REQ),
    {.name = "p_bar", .short_name = "p", .unit = "bar", .description = "gauge pressure",
     .type = CB_CALC_REAL, .min = -CB_FLUID_P_ATM_PA / CB_BAR, .max = 10000.0, .scale = CB_BAR,
     .default_value = 0.0},
};

static cb_status oil_compute(const cb_calc_inputs *in, const cb_design *d, void *out, cb_error *err)
{
    cb_calc_oil_result *r = out;
    cb_fluid f;
    double t_k;
    cb_status st = oil_at(in, OIL_TEMP, d, &f, &t_k, err);
    if (st != CB_OK)
        return st;
    cb_fluid_state s;
    cb_fluid_state_at(&f, t_k, si(in, OIL_P), &s);
    r->temp = t_k;
    r->p = s.p_pa;
    r->nu = s.nu_m2s;
    r->mu = s.mu_pas;
    r->rho = s.rho_kgm3;
    r->bulk = s.bulk_pa;
    r->p_cavitation = cb_fluid_cavitation_pressure(&f);
    r->temp_min = f.p.t_min_k;
    r->temp_max = f.p.t_max_k;
    return CB_OK;
}

#define OIL cb_calc_oil_result
static const cb_field oil_fields[] = {
    F_CALC(OIL),
    F_DESIGN(OIL),
    F_TEMP(OIL, temp, "temp_c", "oil temperature"),
    F_R(OIL, p, "p_bar", "bar", CB_BAR, "gauge pressure"),
    F_R(OIL, nu, "viscosity_cst", "cSt", CB_CST, "kinematic viscosity (Walther, ASTM D341, with the Barus pressure effect)"),
    F_R(OIL, mu, "dynamic_viscosity_mpas", "mPa s", 1e-3, "dynamic viscosity"),
    F_R(OIL, rho, "density_kgm3", "kg/m3", 1.0, "density"),
    F_R(OIL, bulk, "bulk_modulus_mpa", "MPa", CB_MPA, "tangent bulk modulus K0 + m p"),
    F_R(OIL, p_cavitation, "cavitation_p_bar", "bar", CB_BAR, "cavitation limit, gauge"),
    F_TEMP(OIL, temp_min, "temp_min_c", "fluid model valid from"),
    F_TEMP(OIL, temp_max, "temp_max_c", "fluid model valid to"),
};
TABLE(cb_calc_oil_fields, "calc_oil", OIL, "calc oil: the design's oil at one temperature and pressure", oil_fields);

/* ---- bearing ---------------------------------------------------------------------- */

static const char *series_at(size_t i)
{
    const cb_bearing_series *s = cb_bearing_series_at(i);
    return s ? s->name : NULL;
}

static const char *series_find(const char *text)
{
    const cb_bearing_series *s = cb_bearing_series_find(text);
    return s && strlen(text) < sizeof ((cb_bearing_params *)0)->series ? s->name : NULL;
}

static const char *lubrication_at(size_t i)
{
    return i < CB_LUB_COUNT ? cb_lubrication_name((cb_lubrication)i) : NULL;
}

static const char *lubrication_find(const char *text)
{
    cb_lubrication l;
    return cb_lubrication_parse(text, &l, NULL) == CB_OK ? cb_lubrication_name(l) : NULL;
}

enum { BR_FR, BR_FA, BR_RPM, BR_NU, BR_SERIES, BR_BORE, BR_OUTER, BR_WIDTH, BR_Y, BR_LUB };
static const cb_calc_input bearing_inputs[] = {
    REAL_IN("fr_n", "fr", "N", REQ, 0.0, 1e7, 1.0, "radial load"),
    REAL_IN("fa_n", "fa", "N", REQ, 0.0, 1e7, 1.0, "axial load"),
    REAL_IN("speed_rpm", "rpm", "r/min", REQ, -1e5, 1e5, CB_RPM, "speed, either sign"),
    REAL_IN("nu_cst", "nu", "cSt", REQ | OPEN, 0.0, 1e5, CB_CST, "operating viscosity of the oil"),
    {.name = "series", .short_name = "series", .unit = "", .type = CB_CALC_WORD,
     .description = "tapered roller bearing series (320X = \"320 X\")",
     .flags = CB_CALC_DEFAULT_DESIGN, .default_text = "the design's [bearing] series",
     .word_at = series_at, .word_find = series_find},
    FROM_DESIGN("d_mm", "d", "mm", 0.0, 2000.0, CB_MM, "[bearing] bore_mm", "bore diameter"),
    FROM_DESIGN("D_mm", "D", "mm", 0.0, 3000.0, CB_MM, "[bearing] outer_mm", "outside diameter"),
    FROM_DESIGN("B_mm", "B", "mm", 0.0, 1000.0, CB_MM, "[bearing] width_mm",
                "width (total width T of a tapered bearing)"),
    FROM_DESIGN("y", "Y", "", 0.0, 10.0, 1.0, "[bearing] axial_factor_y", "axial load factor of the bearing"),
    {.name = "lubrication", .short_name = "lubrication", .unit = "", .type = CB_CALC_WORD,
     .description = "lubrication (oil-bath: drag term on)",
     .flags = CB_CALC_DEFAULT_DESIGN, .default_text = "the design's [bearing] lubrication",
     .word_at = lubrication_at, .word_find = lubrication_find},
};

static cb_status bearing_compute(const cb_calc_inputs *in, const cb_design *d, void *out,
                                 cb_error *err)
{
    cb_calc_bearing_result *r = out;
    /* the design's bearing as the model sets it up, then the inputs on top */
    cb_bearing_params p;
    cb_status st = cb_bearing_params_from_design(&p, d, err);
    if (st != CB_OK)
        return st;
    if (given(in, BR_SERIES))
        snprintf(p.series, sizeof p.series, "%s", in->word[BR_SERIES]);
    if (given(in, BR_LUB) && (st = cb_lubrication_parse(in->word[BR_LUB], &p.lubrication, err)) != CB_OK)
        return st;
    if (given(in, BR_BORE))
        p.bore_m = si(in, BR_BORE);
    if (given(in, BR_OUTER))
        p.outer_m = si(in, BR_OUTER);
    if (given(in, BR_WIDTH))
        p.width_m = si(in, BR_WIDTH);
    if (given(in, BR_Y))
        p.axial_factor_y = val(in, BR_Y);
    cb_bearing_moment m;
    if ((st = cb_bearing_moment_eval(&p, val(in, BR_FR), val(in, BR_FA), val(in, BR_RPM),
                                     si(in, BR_NU), &m, err)) != CB_OK)
        return st;
    snprintf(r->series, sizeof r->series, "%s", cb_bearing_series_find(p.series)->name);
    snprintf(r->lubrication, sizeof r->lubrication, "%s", cb_lubrication_name(p.lubrication));
    r->bore = p.bore_m;
    r->outer = p.outer_m;
    r->width = p.width_m;
    r->axial_factor_y = p.axial_factor_y;
    r->radial_load = val(in, BR_FR);
    r->axial_load = val(in, BR_FA);
    r->speed = si(in, BR_RPM);
    r->nu = si(in, BR_NU);
    r->rolling = m.rolling_nm;
    r->sliding = m.sliding_nm;
    r->drag = m.drag_nm;
    r->seal = m.seal_nm;
    r->total = m.total_nm;
    r->phi_ish = m.phi_ish;
    r->phi_rs = m.phi_rs;
    r->phi_bl = m.phi_bl;
    r->mu_sl = m.mu_sl;
    r->g_rr = m.g_rr;
    r->g_sl = m.g_sl;
    return CB_OK;
}

#define BRG cb_calc_bearing_result
static const cb_field bearing_fields[] = {
    F_CALC(BRG),
    F_DESIGN(BRG),
    CB_F_TEXT(BRG, series, "series", 0u, "bearing series"),
    F_R(BRG, bore, "d_mm", "mm", CB_MM, "bore diameter d"),
    F_R(BRG, outer, "D_mm", "mm", CB_MM, "outside diameter D"),
    F_R(BRG, width, "B_mm", "mm", CB_MM, "width B (total width T)"),
    F_R(BRG, axial_factor_y, "y", "", 1.0, "axial load factor Y"),
    CB_F_TEXT(BRG, lubrication, "lubrication", 0u, "lubrication"),
    F_R(BRG, radial_load, "fr_n", "N", 1.0, "radial load"),
    F_R(BRG, axial_load, "fa_n", "N", 1.0, "axial load"),
    F_R(BRG, speed, "speed_rpm", "rpm", CB_RPM, "speed"),
    F_R(BRG, nu, "nu_cst", "cSt", CB_CST, "operating viscosity"),
    F_R(BRG, rolling, "rolling_nmm", "N mm", CB_NMM, "rolling moment phi_ish phi_rs M_rr"),
    F_R(BRG, sliding, "sliding_nmm", "N mm", CB_NMM, "sliding moment M_sl"),
    F_R(BRG, drag, "drag_nmm", "N mm", CB_NMM, "drag moment M_drag (oil bath)"),
    F_R(BRG, seal, "seal_nmm", "N mm", CB_NMM, "seal moment M_seal"),
    F_R(BRG, total, "total_nmm", "N mm", CB_NMM, "total frictional moment M"),
    F_R(BRG, phi_ish, "phi_ish", "", 1.0, "inlet shear heating factor"),
    F_R(BRG, phi_rs, "phi_rs", "", 1.0, "replenishment/starvation factor"),
    F_R(BRG, phi_bl, "phi_bl", "", 1.0, "boundary-film weighting factor"),
    F_R(BRG, mu_sl, "mu_sl", "", 1.0, "sliding friction coefficient"),
    F_R(BRG, g_rr, "g_rr", "", 1.0, "G_rr, catalogue units N mm / (mm2/s r/min)^0.6"),
    F_R(BRG, g_sl, "g_sl", "N mm", 1.0, "G_sl, catalogue units"),
};
TABLE(cb_calc_bearing_fields, "calc_bearing", BRG,
      "calc bearing: SKF frictional moment of a tapered roller bearing", bearing_fields);

/* ---- orifice ---------------------------------------------------------------------- */

enum { OR_Q, OR_D, OR_XI, OR_CD, OR_TEMP, OR_RECRIT, OR_P };
static const cb_calc_input orifice_inputs[] = {
    REAL_IN("q_lpm", "q", "L/min", REQ | OPEN, 0.0, 1e5, CB_LPM, "flow"),
    REAL_IN("d_mm", "d", "mm", REQ | OPEN, 0.0, 1000.0, CB_MM,
            "orifice diameter (also its hydraulic diameter)"),
    {.name = "xi", .short_name = "xi", .unit = "", .description = "loss coefficient on the orifice velocity",
     .type = CB_CALC_REAL, .flags = OPEN, .min = 0.0, .max = 1e6,
     .default_text = "sharp-edged thin orifice, Idelchik 1994 diagram 4-14, xi = 2.914"},
    {.name = "cd", .short_name = "cd", .unit = "", .description = "or a discharge coefficient, xi = 1/Cd^2",
     .type = CB_CALC_REAL, .flags = OPEN, .min = 0.0, .max = 1.0,
     .default_text = "from xi, Cd = 1/sqrt(xi) (0.586 for the sharp-edged orifice)"},
    TEMP_INPUT(CB_CALC_DEFAULT_OIL_TEMP),
    {.name = "re_crit", .short_name = "re_crit", .unit = "", .description = "critical Reynolds number",
     .type = CB_CALC_REAL, .flags = CB_CALC_DEFAULT_DESIGN, .min = 1.0, .max = 1e4,
     .default_text = "the design's [distributor] critical_reynolds"},
    OIL_P_INPUT,
};

static cb_status orifice_compute(const cb_calc_inputs *in, const cb_design *d, void *out,
                                 cb_error *err)
{
    cb_calc_orifice_result *r = out;
    if (given(in, OR_XI) && given(in, OR_CD))
        return cb_error_set(err, CB_ERR_INPUT, "calc orifice: give %s or %s, not both", spell(in, OR_XI),
                            spell(in, OR_CD));
    cb_fluid f;
    double t_k;
    cb_status st = oil_at(in, OR_TEMP, d, &f, &t_k, err);
    if (st != CB_OK)
        return st;
    const double xi = given(in, OR_XI)   ? val(in, OR_XI)
                      : given(in, OR_CD) ? cb_xi_from_discharge_coefficient(val(in, OR_CD))
                                         : cb_xi_sharp_orifice(0.0);
    const double re_crit = given(in, OR_RECRIT) ? val(in, OR_RECRIT) : d->critical_reynolds;
    const double q = si(in, OR_Q), dh = si(in, OR_D);
    const double area = CB_PI * dh * dh / 4.0;
    const double p = si(in, OR_P);
    const double rho = cb_fluid_density(&f, t_k, p);
    const double nu = cb_fluid_kinematic_viscosity(&f, t_k, p);
    cb_error e;
    if ((st = cb_orifice_check(area, dh, xi, rho, nu, re_crit, &e)) != CB_OK)
        return cb_error_set(err, st, "calc orifice: %.480s", e.message);
    r->q = q;
    r->diameter = dh;
    r->temp = t_k;
    r->p = p;
    r->xi = xi;
    r->cd = 1.0 / sqrt(xi);
    r->re_crit = re_crit;
    r->nu = nu;
    r->rho = rho;
    r->area = area;
    r->velocity = q / area;
    r->reynolds = cb_reynolds(q, area, dh, nu);
    snprintf(r->regime, sizeof r->regime, "%s", r->reynolds < re_crit ? "laminar" : "turbulent");
    r->dp = cb_orifice_dp(q, area, dh, xi, rho, nu, re_crit);
    r->dp_turbulent = cb_minor_loss_dp(q, area, xi, rho);
    r->dp_transition = cb_orifice_transition_dp(dh, xi, rho, nu, re_crit);
    return CB_OK;
}

#define ORI cb_calc_orifice_result
static const cb_field orifice_fields[] = {
    F_CALC(ORI),
    F_DESIGN(ORI),
    F_R(ORI, q, "q_lpm", "L/min", CB_LPM, "flow"),
    F_R(ORI, diameter, "d_mm", "mm", CB_MM, "orifice diameter"),
    F_TEMP(ORI, temp, "temp_c", "oil temperature"),
    F_R(ORI, p, "p_bar", "bar", CB_BAR, "oil pressure (gauge) of the viscosity and density"),
    F_R(ORI, xi, "xi", "", 1.0, "loss coefficient on the orifice velocity"),
    F_R(ORI, cd, "cd", "", 1.0, "discharge coefficient 1/sqrt(xi)"),
    F_R(ORI, re_crit, "re_crit", "", 1.0, "critical Reynolds number"),
    F_R(ORI, nu, "nu_cst", "cSt", CB_CST, "kinematic viscosity at p_bar"),
    F_R(ORI, rho, "density_kgm3", "kg/m3", 1.0, "density at p_bar"),
    F_R(ORI, area, "area_mm2", "mm2", CB_MM2, "orifice area"),
    F_R(ORI, velocity, "velocity_m_s", "m/s", 1.0, "velocity Q/A"),
    F_R(ORI, reynolds, "reynolds", "", 1.0, "Reynolds number V d / nu"),
    CB_F_TEXT(ORI, regime, "regime", 0u, "laminar (Re < Re_crit) or turbulent"),
    F_R(ORI, dp, "dp_bar", "bar", CB_BAR, "pressure drop with the laminar-turbulent transition"),
    F_R(ORI, dp_turbulent, "dp_turbulent_bar", "bar", CB_BAR, "turbulent drop 1/2 rho xi (Q/A)^2 (eq. 7)"),
    F_R(ORI, dp_transition, "transition_dp_bar", "bar", CB_BAR, "transition drop p_cr"),
};
TABLE(cb_calc_orifice_fields, "calc_orifice", ORI,
      "calc orifice: pressure drop through a round orifice", orifice_fields);

/* ---- overlap ---------------------------------------------------------------------- */

enum { OV_R1, OV_R2, OV_D, OV_SLOT };
static const cb_calc_input overlap_inputs[] = {
    REAL_IN("r1_mm", "r1", "mm", REQ | OPEN, 0.0, 1000.0, CB_MM, "orifice radius"),
    REAL_IN("r2_mm", "r2", "mm", REQ | OPEN, 0.0, 1000.0, CB_MM,
            "second circle's radius, or the slot's half-width"),
    REAL_IN("d_mm", "d", "mm", REQ, -1000.0, 1000.0, CB_MM,
            "centre distance, >= 0 (with a slot: position from its middle, either sign)"),
    {.name = "slot_length_mm", .short_name = "slot_length", .unit = "mm", .type = CB_CALC_REAL,
     .description = "straight length of the slot (between its end-cap centres)",
     .min = 0.0, .max = 1000.0, .scale = CB_MM, .default_text = "none (two circles)"},
};

static cb_status overlap_compute(const cb_calc_inputs *in, const cb_design *d, void *out,
                                 cb_error *err)
{
    (void)d;
    cb_calc_overlap_result *r = out;
    const int slot = given(in, OV_SLOT);
    /* a distance between centres is not signed; a position along a slot is */
    if (!slot && val(in, OV_D) < 0.0)
        return cb_error_set(err, CB_ERR_RANGE,
                            "%s %g is out of range [0, %g] (a centre distance; signed positions need %s)",
                            spell(in, OV_D), val(in, OV_D), in->calc->inputs[OV_D].max,
                            spell(in, OV_SLOT));
    const double r1 = si(in, OV_R1), r2 = si(in, OV_R2), x = si(in, OV_D);
    if (slot) {
        r->slot_length = si(in, OV_SLOT);
        r->area = cb_slot_overlap(r1, r2, r->slot_length, x, &r->perimeter);
    } else {
        r->slot_length = NAN;
        r->area = cb_circle_overlap_area(r1, r2, x);
        r->perimeter = cb_circle_overlap_perimeter(r1, r2, x);
    }
    snprintf(r->shape, sizeof r->shape, "%s", slot ? "circle-slot" : "circle-circle");
    r->r1 = r1;
    r->r2 = r2;
    r->distance = x;
    r->hydraulic_diameter = cb_hydraulic_diameter(r->area, r->perimeter);
    r->open_fraction = r->area / (CB_PI * r1 * r1);
    return CB_OK;
}

#define OVL cb_calc_overlap_result
static const cb_field overlap_fields[] = {
    F_CALC(OVL),
    CB_F_TEXT(OVL, shape, "shape", 0u, "circle-circle (a lens) or circle-slot"),
    F_R(OVL, r1, "r1_mm", "mm", CB_MM, "orifice radius"),
    F_R(OVL, r2, "r2_mm", "mm", CB_MM, "second circle's radius or slot half-width"),
    F_R(OVL, distance, "d_mm", "mm", CB_MM, "centre distance (slot: position)"),
    F_R(OVL, slot_length, "slot_length_mm", "mm", CB_MM, "slot length (none for two circles)"),
    F_R(OVL, area, "area_mm2", "mm2", CB_MM2, "open area"),
    F_R(OVL, perimeter, "perimeter_mm", "mm", CB_MM, "wetted perimeter of the opening"),
    F_R(OVL, hydraulic_diameter, "hydraulic_diameter_mm", "mm", CB_MM, "hydraulic diameter 4A/P"),
    F_R(OVL, open_fraction, "open_fraction", "", 1.0, "area / (pi r1^2)"),
};
TABLE(cb_calc_overlap_fields, "calc_overlap", OVL,
      "calc overlap: open area of the valving interface", overlap_fields);

/* ---- ring ------------------------------------------------------------------------- */

enum { RG_DP, RG_ALPHA, RG_TEMP, RG_EXPONENT, RG_P };
static const cb_calc_input ring_inputs[] = {
    REAL_IN("dp_bar", "dp", "bar", REQ, -10000.0, 10000.0, CB_BAR, "pressure difference across the ring"),
    {.name = "alpha_lpm_per_bar", .short_name = "alpha", .unit = "L/min/bar", .type = CB_CALC_REAL,
     .description = "ring coefficient alpha_r at 1 cSt", .flags = CB_CALC_DEFAULT_DESIGN,
     .min = 0.0, .max = 1.0, .scale = LPM_PER_BAR,
     .default_text = "the design's head ring, [seals] head_ring_alpha_lpm_per_bar"},
    TEMP_INPUT(CB_CALC_DEFAULT_OIL_TEMP),
    {.name = "exponent", .short_name = "exponent", .unit = "", .type = CB_CALC_REAL,
     .description = "viscosity exponent x (0.4 in the paper)", .flags = CB_CALC_DEFAULT_DESIGN,
     .min = -2.0, .max = 2.0, .default_text = "the design's [seals] viscosity_exponent"},
    OIL_P_INPUT,
};

static cb_status ring_compute(const cb_calc_inputs *in, const cb_design *d, void *out, cb_error *err)
{
    cb_calc_ring_result *r = out;
    cb_fluid f;
    double t_k;
    cb_status st = oil_at(in, RG_TEMP, d, &f, &t_k, err);
    if (st != CB_OK)
        return st;
    r->alpha = given(in, RG_ALPHA) ? si(in, RG_ALPHA) : d->head_ring_alpha;
    r->exponent = given(in, RG_EXPONENT) ? val(in, RG_EXPONENT) : d->leak_exponent;
    r->dp = si(in, RG_DP);
    r->temp = t_k;
    r->p = si(in, RG_P);
    r->nu = cb_fluid_kinematic_viscosity(&f, t_k, r->p);
    r->leakage = cb_leak_ring(r->alpha, r->dp, r->nu, r->exponent);
    return CB_OK;
}

#define RNG cb_calc_ring_result
static const cb_field ring_fields[] = {
    F_CALC(RNG),
    F_DESIGN(RNG),
    F_R(RNG, alpha, "alpha_lpm_per_bar", "L/min/bar", LPM_PER_BAR, "ring coefficient alpha_r at 1 cSt"),
    F_R(RNG, dp, "dp_bar", "bar", CB_BAR, "pressure difference across the ring"),
    F_TEMP(RNG, temp, "temp_c", "oil temperature"),
    F_R(RNG, p, "p_bar", "bar", CB_BAR, "oil pressure (gauge) of the viscosity"),
    F_R(RNG, nu, "nu_cst", "cSt", CB_CST, "kinematic viscosity at p_bar"),
    F_R(RNG, exponent, "exponent", "", 1.0, "viscosity exponent x"),
    F_R(RNG, leakage, "leakage_lpm", "L/min", CB_LPM, "leakage Q = alpha dp nu^x (eq. 12)"),
};
TABLE(cb_calc_ring_fields, "calc_ring", RNG, "calc ring: leakage past one sealing ring", ring_fields);

/* ---- the registry ------------------------------------------------------------------ */

#define INPUTS(a) a, CB_F_COUNT(a)
static const cb_calc calcs[] = {
    {"oil", "oil viscosity, density, bulk modulus, cavitation limit at T, p",
     "Properties of the design's oil ([fluid] section) at one temperature and\n"
     "gauge pressure: Walther (ASTM D341) viscosity with the Barus pressure\n"
     "effect, density, tangent bulk modulus K0 + m p, cavitation limit.\n",
     INPUTS(oil_inputs), &cb_calc_oil_fields, 1, oil_compute},
    {"bearing", "SKF frictional moment of the tapered roller bearing (N mm)",
     "SKF frictional moment of a tapered roller bearing (M = phi_ish phi_rs M_rr\n"
     "+ M_sl + M_seal + M_drag), in N mm as in the SKF catalogue. The design's\n"
     "[bearing] gives what is not set (built-in reference: 320X, 30/55/17 mm,\n"
     "Y 1.4, oil-bath).\n",
     INPUTS(bearing_inputs), &cb_calc_bearing_fields, 1, bearing_compute},
    {"orifice", "orifice pressure drop with the laminar-turbulent transition",
     "Pressure drop through a round orifice with the smooth laminar-turbulent\n"
     "transition of the distributor model (eq. 7 above the critical Reynolds\n"
     "number, linear below), and the pure turbulent value 1/2 rho xi (Q/A)^2.\n",
     INPUTS(orifice_inputs), &cb_calc_orifice_fields, 1, orifice_compute},
    {"overlap", "valving-interface area: circle/circle lens or circle in a slot",
     "Open area of the valving interface. Without a slot length: the lens common\n"
     "to two circles of radii r1, r2 whose centres are d apart. With it: a circular\n"
     "orifice of radius r1 sliding along a round-ended slot of half-width r2 whose\n"
     "end-cap centres are slot-length apart, its centre d from the slot's middle.\n",
     INPUTS(overlap_inputs), &cb_calc_overlap_fields, 0, overlap_compute},
    {"ring", "sealing-ring leakage, eq. 12",
     "Leakage past one sealing ring, eq. 12: Q = alpha dp nu^x, nu in cSt at the\n"
     "oil temperature and --p (default the default p3, where the operating-point\n"
     "model takes the oil).\n",
     INPUTS(ring_inputs), &cb_calc_ring_fields, 1, ring_compute},
};
#define NCALC CB_F_COUNT(calcs)

size_t cb_calc_count(void) { return NCALC; }

const cb_calc *cb_calc_at(size_t i) { return i < NCALC ? &calcs[i] : NULL; }

static const char *calc_name_at(size_t i) { return i < NCALC ? calcs[i].name : NULL; }

const cb_calc *cb_calc_find(const char *name)
{
    for (size_t i = 0; name && i < NCALC; i++)
        if (strcmp(calcs[i].name, name) == 0)
            return &calcs[i];
    return NULL;
}

cb_status cb_calc_get(const char *name, const cb_calc **out, cb_error *err)
{
    const cb_calc *c = cb_calc_find(name);
    if (out)
        *out = c;
    if (c)
        return CB_OK;
    char known[200];
    join(known, sizeof known, calc_name_at);
    return cb_error_set(err, CB_ERR_UNKNOWN_KEY, "unknown calculator '%.60s' (known: %s)",
                        name ? name : "(null)", known);
}

cb_status cb_calc_run(const cb_calc *c, const cb_calc_inputs *in, const cb_design *d,
                      void *result, cb_error *err)
{
    if (!c || !in || !result)
        return cb_error_set(err, CB_ERR_INPUT, "cb_calc_run: calculator, inputs or result is NULL");
    if (in->calc != c)
        return cb_error_set(err, CB_ERR_INPUT, "calc %s: the inputs were set up for %s", c->name,
                            in->calc ? in->calc->name : "no calculator (cb_calc_inputs_init)");
    for (size_t i = 0; i < c->n_inputs; i++)
        if ((c->inputs[i].flags & CB_CALC_REQUIRED) && !in->given[i])
            return cb_error_set(err, CB_ERR_INPUT, "calc %s: missing required input %s (%s)", c->name,
                                spell(in, i), c->inputs[i].description);
    cb_design ref;
    if (!d) {
        cb_design_reference(&ref);
        d = &ref;
    }
    memset(result, 0, c->result->record_size);
    cb_calc_result_head *h = result;
    snprintf(h->calc, sizeof h->calc, "%s", c->name);
    snprintf(h->design, sizeof h->design, "%s", d->name[0] ? d->name : "unnamed");
    cb_error_clear(err);
    return c->compute(in, d, result, err);
}
