/* camboost: the sub-model calculators, one general mechanism.
 *
 * A calculator evaluates one sub-model of the library on its own (the oil,
 * the rotor bearing, an orifice, the valving-interface overlap, a sealing
 * ring), so that it can be held against a supplier's data sheet or a hand
 * calculation without building the whole machine. Every calculator is
 * described by data: a name, a one-line summary, a table of inputs (name
 * with its unit, range, default, description; words where the input is a
 * choice), a result record with its field table (camboost/fields.h) and a
 * compute function. A front-end therefore needs no code per calculator:
 *
 *     const cb_calc *c = cb_calc_find("oil");
 *     cb_calc_inputs in;
 *     cb_calc_inputs_init(&in, c);
 *     cb_calc_inputs_set(&in, "temp_c", "40", &err);   // or "temp"
 *     cb_calc_result r;
 *     if (cb_calc_run(c, &in, design_or_NULL, &r, &err) == CB_OK)
 *         cb_text_write(stdout, c->result, &r, 2, &err);  // or cb_json_add_record
 *
 * Input values are held in the input's unit (the one in its name: temp_c in
 * °C); results are SI in the record and converted by the field table. */
#ifndef CAMBOOST_CALC_H
#define CAMBOOST_CALC_H

#include "camboost/export.h"

#include <stddef.h>

#include "camboost/design.h"
#include "camboost/fields.h"
#include "camboost/status.h"

CB_BEGIN_DECLS

/* ---- inputs --------------------------------------------------------------- */

typedef enum cb_calc_input_type {
    CB_CALC_REAL = 0, /* a number in the input's unit */
    CB_CALC_WORD      /* one of a list of words (a bearing series, a lubrication) */
} cb_calc_input_type;

/* Input flags. */
enum {
    CB_CALC_REQUIRED = 1u << 0,       /* no default: the caller must give it */
    CB_CALC_MIN_OPEN = 1u << 1,       /* REAL: min itself is excluded, (min, max] */
    CB_CALC_DEFAULT_DESIGN = 1u << 2, /* default: the design's value (default_text says which) */
    CB_CALC_DEFAULT_OIL_TEMP = 1u << 3 /* default: the oil temperature of the default
                                          operating conditions (cb_conditions_default) */
};

/* One input of a calculator. An input that is neither required nor given
 * takes, in this order: the design's value (CB_CALC_DEFAULT_DESIGN), the
 * default operating conditions' oil temperature (CB_CALC_DEFAULT_OIL_TEMP),
 * the rule in default_text (an absent input that means something, e.g. "no slot"), or
 * default_value. */
typedef struct cb_calc_input {
    const char *name;        /* "temp_c": the unit in the name, as in the results */
    const char *short_name;  /* "temp": the name without its unit, as front-ends spell
                                it (the command line writes it --temp, '_' as '-') */
    const char *unit;        /* printable unit, "" when dimensionless or a word */
    const char *description; /* one line */
    cb_calc_input_type type;
    unsigned flags;          /* CB_CALC_* above */
    double min, max;         /* REAL: allowed range in the unit, [min, max] or (min, max] */
    double scale, shift;     /* REAL: SI value = value * scale + shift (scale 0 means 1) */
    double default_value;    /* REAL: the plain default (see above) */
    const char *default_text;/* how the default is chosen when it is not default_value
                                ("the design's [bearing] series"); NULL: default_value */
    /* WORD: the accepted words (i = 0, 1, ... until NULL) and the canonical
     * word for a text ("320X" -> "320 X"), NULL when it is not one of them. */
    const char *(*word_at)(size_t i);
    const char *(*word_find)(const char *text);
} cb_calc_input;

#define CB_CALC_MAX_INPUTS 16

typedef struct cb_calc cb_calc;

/* How messages name an input: a front-end's own spelling ("--temp" on the
 * command line); NULL or a NULL return: the input's name. */
typedef const char *(*cb_calc_spell_fn)(const cb_calc_input *input, void *ctx);

/* The values of one calculator's inputs (by index into calc->inputs). */
typedef struct cb_calc_inputs {
    const cb_calc *calc;                     /* set by cb_calc_inputs_init */
    double value[CB_CALC_MAX_INPUTS];        /* REAL, in the input's unit; NaN: none */
    const char *word[CB_CALC_MAX_INPUTS];    /* WORD, canonical (static) word; NULL: none */
    int given[CB_CALC_MAX_INPUTS];           /* 1: set by the caller */
    cb_calc_spell_fn spell;                  /* optional, see cb_calc_spell_fn */
    void *spell_ctx;
} cb_calc_inputs;

/* ---- results ----------------------------------------------------------------- */

/* Every result record starts with this. */
typedef struct cb_calc_result_head {
    char calc[16];            /* the calculator's name */
    char design[CB_NAME_MAX]; /* the design's name, "unnamed" when it has none */
} cb_calc_result_head;

/* Result records, SI (the field tables convert: temp_c = temp - 273.15, ...). */
typedef struct cb_calc_oil_result {   /* table "calc_oil" */
    cb_calc_result_head head;
    double temp, p;                   /* K; Pa gauge */
    double nu, mu, rho, bulk;         /* m2/s, Pa s, kg/m3, tangent bulk modulus Pa */
    double p_cavitation;              /* Pa gauge */
    double temp_min, temp_max;        /* K, validity of the fluid model */
} cb_calc_oil_result;

typedef struct cb_calc_bearing_result { /* table "calc_bearing" */
    cb_calc_result_head head;
    char series[16];                  /* canonical series name */
    double bore, outer, width;        /* d, D, B, m */
    double axial_factor_y;
    char lubrication[16];
    double radial_load, axial_load;   /* N */
    double speed;                     /* rad/s */
    double nu;                        /* m2/s */
    double rolling, sliding, drag, seal, total; /* N m */
    double phi_ish, phi_rs, phi_bl, mu_sl;
    double g_rr, g_sl;                /* catalogue units (N mm based) */
} cb_calc_bearing_result;

typedef struct cb_calc_orifice_result { /* table "calc_orifice" */
    cb_calc_result_head head;
    double q, diameter, temp, p;      /* m3/s, m, K, Pa (gauge: the oil's state) */
    double xi, cd, re_crit;
    double nu, rho, area, velocity, reynolds; /* m2/s, kg/m3, m2, m/s, - */
    char regime[16];                  /* "laminar" or "turbulent" */
    double dp, dp_turbulent, dp_transition; /* Pa */
} cb_calc_orifice_result;

typedef struct cb_calc_overlap_result { /* table "calc_overlap" */
    cb_calc_result_head head;
    char shape[16];                   /* "circle-circle" or "circle-slot" */
    double r1, r2, distance;          /* m */
    double slot_length;               /* m; NaN for two circles */
    double area, perimeter, hydraulic_diameter; /* m2, m, m */
    double open_fraction;             /* area / (pi r1^2) */
} cb_calc_overlap_result;

typedef struct cb_calc_ring_result {  /* table "calc_ring" */
    cb_calc_result_head head;
    double alpha;                     /* (m3/s)/Pa at 1 cSt, as cb_leak_ring takes it */
    double dp, temp, p, nu, exponent; /* Pa, K, Pa (gauge: the oil's state), m2/s, - */
    double leakage;                   /* m3/s */
} cb_calc_ring_result;

/* Room for the result of any calculator. */
typedef union cb_calc_result {
    cb_calc_result_head head;
    cb_calc_oil_result oil;
    cb_calc_bearing_result bearing;
    cb_calc_orifice_result orifice;
    cb_calc_overlap_result overlap;
    cb_calc_ring_result ring;
} cb_calc_result;

/* ---- the calculators ------------------------------------------------------- */

struct cb_calc {
    const char *name;              /* "oil" */
    const char *summary;           /* one line */
    const char *description;       /* a paragraph, lines ending in '\n' */
    const cb_calc_input *inputs;
    size_t n_inputs;               /* <= CB_CALC_MAX_INPUTS */
    const cb_field_table *result;  /* the result record's table; record_size bytes */
    int uses_design;               /* 1: the oil or defaults come from the design */
    /* Called by cb_calc_run once the inputs are checked; not directly. */
    cb_status (*compute)(const cb_calc_inputs *in, const cb_design *d, void *result,
                         cb_error *err);
};

/* The registry: calculators 0..count-1, in a fixed order. */
size_t cb_calc_count(void);
const cb_calc *cb_calc_at(size_t i);                 /* NULL past the end */
const cb_calc *cb_calc_find(const char *name);       /* NULL if unknown */

/* cb_calc_find that says why: CB_ERR_UNKNOWN_KEY "unknown calculator 'x'
 * (known: oil, bearing, ...)". */
cb_status cb_calc_get(const char *name, const cb_calc **out, cb_error *err);

/* An input by its name or short name ("temp_c" or "temp"); NULL if none.
 * *index (optional) receives its index. */
const cb_calc_input *cb_calc_input_find(const cb_calc *c, const char *name,
                                        size_t *index);

/* ---- setting inputs ------------------------------------------------------------ */

/* The inputs of c, none given: plain defaults and the default oil
 * temperature filled in, every other value NaN (word NULL); no spelling. */
void cb_calc_inputs_init(cb_calc_inputs *in, const cb_calc *c);

/* Set an input (by name or short name) from text: a REAL by the library's
 * number rule (a decimal number, nothing else: "1e-4", "-2.5"; not "0x10",
 * "inf", " 1", "1 bar"), then its range; a WORD by word_find.
 * CB_ERR_UNKNOWN_KEY for an unknown input (the message lists them),
 * CB_ERR_SYNTAX "temp_c 'warm': not a number", CB_ERR_RANGE "nu_cst 0 is out
 * of range (0, 100000]" or "series '999' is unknown (known: 302, ...)".
 * On failure the input keeps its value. */
cb_status cb_calc_inputs_set(cb_calc_inputs *in, const char *name, const char *text,
                             cb_error *err);

/* Set a REAL input from a number in its unit (range checked as above). */
cb_status cb_calc_inputs_set_real(cb_calc_inputs *in, const char *name, double value,
                                  cb_error *err);

/* One line describing input i for help texts: its description, then
 * "required", "default 0" or "default: <default_text>", then its range with
 * the unit ("-273.15 to 1000 °C", "above 0 up to 100000 cSt") or its words:
 * "oil temperature; required; -273.15 to 1000 °C". */
void cb_calc_input_describe(const cb_calc *c, size_t i, char *buf, size_t n);

/* ---- running ------------------------------------------------------------------ */

/* Check the inputs (set up for c, every required input given) and compute
 * into result (a record of c->result, e.g. a cb_calc_result). d gives the
 * oil and the defaults of CB_CALC_DEFAULT_DESIGN inputs; NULL: the built-in
 * reference design. Errors name the input (through in->spell), its value and
 * its bound: CB_ERR_INPUT "calc bearing: missing required input fr_n
 * (radial load)", CB_ERR_RANGE "temp_c 180: temperature 180 °C is outside the fluid
 * model's range -20..120 °C", or the sub-model's own message. */
cb_status cb_calc_run(const cb_calc *c, const cb_calc_inputs *in, const cb_design *d,
                      void *result, cb_error *err);

CB_END_DECLS

#endif
