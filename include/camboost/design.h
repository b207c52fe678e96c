/* camboost: the machine description.
 *
 * A cb_design holds one booster, validated and in SI units. It is a plain
 * value (no heap pointers): copy it with `=`, share it read-only between
 * threads. Every field has a row in the parameter table (camboost/params.h)
 * that gives its INI section/key, engineering unit, reference value, allowed
 * range, description and origin; the reference values are the built-in
 * reference design (designs/reference.ini). */
#ifndef CAMBOOST_DESIGN_H
#define CAMBOOST_DESIGN_H

#include "camboost/export.h"

#include <stddef.h>
#include <stdio.h>

#include "camboost/status.h"

CB_BEGIN_DECLS

#define CB_PATH_MAX 1024
#define CB_NAME_MAX 32
#define CB_DESIGN_KEYS_MAX 192 /* room for the parameter table's rows */

typedef enum cb_cam_law_id {
    CB_CAM_TRAPEZOIDAL = 0, /* constant-acceleration velocity ramps */
    CB_CAM_COSINE = 1,      /* cosine-blended trapezoid */
    CB_CAM_TABLE = 2        /* tabulated rho(theta), periodic spline */
} cb_cam_law_id;

/* Shape of the relief notches at the slots' opening edges. */
typedef enum cb_notch_shape {
    CB_NOTCH_V = 0, /* triangular groove: width and depth grow from the tip */
    CB_NOTCH_U = 1  /* constant section: width x depth */
} cb_notch_shape;

/* One hydraulic port's channel network (paper fig. 6, xi1..xi3). */
typedef struct cb_port_network {
    double port_diameter;     /* m, port bore at the housing (xi1 reference) */
    double xi_port;           /* xi1: port inlet loss coefficient */
    double groove_diameter;   /* m, equivalent diameter of the groove section */
    double xi_groove_segment; /* xi2: per groove segment between channels */
    double channel_diameter;  /* m, valve channel (xi3 reference) */
    double xi_channel;        /* xi3: valve channel loss coefficient */
    double inlet_position;    /* inlet location, in channel spacings */
    double distributor_area;  /* m2, differential groove area feeding F_dist */
} cb_port_network;

/* [intensifier]: the double-acting oscillating intensifier the ripple study
 * sets beside the booster (paper §4.3, camboost/intensifier.h). Values
 * marked auto are derived from the solved booster point by the ripple study:
 * ratio from the design (ideal D_M/D_P) or the point ((p2 - p3)/(p1 - p3)),
 * fill pressure p3, outlet pressure the frictionless p_fill + i (p1 - p_fill),
 * bulk modulus the oil's secant modulus from fill to outlet pressure. */
typedef enum cb_intensifier_ratio_mode {
    CB_INTENSIFIER_RATIO_IDEAL = 0, /* the booster's D_M / D_P */
    CB_INTENSIFIER_RATIO_POINT = 1, /* (p2 - p3)/(p1 - p3) of the solved point */
    CB_INTENSIFIER_RATIO_GIVEN = 2  /* `ratio` */
} cb_intensifier_ratio_mode;

typedef struct cb_intensifier_spec {
    int ratio_mode;           /* cb_intensifier_ratio_mode */
    double ratio;             /* A_L / A_H when CB_INTENSIFIER_RATIO_GIVEN */
    double plunger_diameter;  /* d_H, m */
    double stroke;            /* s, m */
    double dead_volume;       /* V_0, m3 */
    double reversal_time;     /* t_rev, s */
    int fill_auto;            /* 1: fill pressure = p3 of the point */
    double fill_pressure;     /* Pa gauge, when !fill_auto */
    int outlet_auto;          /* 1: frictionless outlet pressure */
    double outlet_pressure;   /* Pa gauge, when !outlet_auto */
    int bulk_modulus_auto;    /* 1: secant modulus of the design's oil */
    double bulk_modulus;      /* Pa, when !bulk_modulus_auto */
} cb_intensifier_spec;

typedef struct cb_design {
    char name[CB_NAME_MAX];

    /* [machine] */
    int pistons; /* N_P */
    int lobes;   /* N_L */

    /* [cam] */
    cb_cam_law_id cam_law;
    double stroke;            /* h, m */
    double base_radius;       /* rho at the inner dead centre, m */
    double accel_fraction;    /* share of each ramp spent accelerating */
    double dwell_outer;       /* rad of block rotation at the outer dead centre */
    double dwell_inner;       /* rad at the inner dead centre */
    double max_pressure_angle;    /* rad, design limit on phi */
    double min_curvature_margin;  /* required |R_p|/r_r on the convex side */
    char profile_file[CB_PATH_MAX]; /* CSV theta_deg,rho_mm (law = table) */

    /* [piston] */
    double head_diameter;     /* D_Ph, m */
    double foot_diameter;     /* D_Pf, m */
    double piston_mass;       /* piston + roller, kg */
    double head_length;       /* roller centre to the end of the head land, m */
    double guide_head_radius; /* block radius of the head bore mouth, m */
    double guide_foot_radius; /* block radius of the foot bore mouth, m */
    double guide_head_length; /* m, bearing length of the head guide */
    double guide_foot_length; /* m, bearing length of the foot guide */
    double head_dead_volume;  /* V_0,H, m3 */
    double foot_dead_volume;  /* V_0,F, m3 */

    /* [roller] */
    double roller_radius;  /* R_r, m */
    double roller_length;  /* m */
    double bushing_radius; /* radius at which the bushing slides, m */

    /* [distributor] */
    double head_track_radius;     /* m, pitch radius of the head-stage orifices */
    double foot_track_radius;     /* m */
    double head_orifice_diameter; /* m, block orifice on the valve face */
    double foot_orifice_diameter; /* m */
    double land_overlap;          /* rad: land wider (+) / narrower (-) than the orifice */
    double timing_advance;        /* rad: ports switch this much before the dead centre */
    double xi_interface;          /* xi at the valving interface, fully open */
    double xi_interface_closing;  /* rise of xi(theta) as the opening closes */
    double notch_area;            /* m2, passage open at every angle */
    /* valve timing (docs/model.md §5): lobe phase of the orifice centre
     * where each slot starts to open (from the dead centre starting the
     * stroke) and has closed (from the dead centre ending it), rad */
    double valve_p1_head_open, valve_p1_head_close;
    double valve_p3_head_open, valve_p3_head_close;
    double valve_p3_foot_open, valve_p3_foot_close;
    double valve_p2_foot_open, valve_p2_foot_close;
    int notch_shape;              /* cb_notch_shape */
    double notch_length;          /* rad into the land before each slot (0: none) */
    double notch_width, notch_depth; /* m, at the slot end */
    double xi_drilling;           /* block drilling (cross-bore + elbow) */
    double critical_reynolds;     /* laminar/turbulent transition of orifices */
    cb_port_network port[3];      /* P1, P2, P3 */

    /* [bearing] */
    char bearing_series[16];
    double bearing_bore, bearing_outer, bearing_width, bearing_y;
    int bearing_lubrication; /* cb_lubrication */
    double bearing_mu_boundary, bearing_mu_ehl;

    /* [fluid] */
    double nu40, nu100;       /* m2/s at 40 and 100 degC */
    double density15;         /* kg/m3 at 15 degC */
    double thermal_expansion; /* 1/K */
    double bulk_modulus0;     /* Pa, tangent at 0 bar gauge */
    double bulk_modulus_slope;/* dK/dp */
    double barus_alpha;       /* 1/Pa */
    double vapour_pressure;   /* Pa absolute */
    double temp_min, temp_max;/* K, validity of the fluid model */
    double specific_heat;     /* J/(kg K), c_p (oil heating, outlet temperatures) */

    /* [thermal] oil heating by the losses (docs/model.md §7.6) */
    double heat_transfer;     /* W/K, housing to ambient (0: adiabatic) */
    double ambient_temp;      /* K */

    /* [seals] eq. 12: Q = alpha * dp * nu^exponent */
    double head_ring_alpha;   /* head ring (head chamber -> case), SI: m3/s/Pa/(m2/s)^x */
    double foot_ring_alpha;   /* foot ring (foot chamber -> head chamber) */
    double dist_alpha_13, dist_alpha_23, dist_alpha_21; /* distributor face paths */
    double leak_exponent;     /* 0.4 in the paper */

    /* [friction] */
    double rb_scale;          /* multiplier on the roller/bushing curves */
    double pb_scale;          /* multiplier on the piston/bore curve */
    double pb_mu_static, pb_mu_coulomb, pb_s_stribeck, pb_delta;
    char rb_file[CB_PATH_MAX];/* optional CSV family p_star_mpa,s,cof */
    char pb_file[CB_PATH_MAX];

    /* [intensifier] (ripple study only; no effect on the booster) */
    cb_intensifier_spec intensifier;

    /* [machine] sizing targets (camboost/sizing.h) and the rated point */
    int displacement_given;     /* 1: motor_displacement_target holds D_M */
    double motor_displacement_target; /* m3/rev, when given */
    int ratio_given;            /* 1: ratio_target holds r = D_M/D_P */
    double ratio_target;
    double rated_pressure;      /* Pa gauge, p1 of the rated point */
    double rated_flow;          /* m3/s, Q1 of the rated point */

    /* Which keys were given explicitly (a design file, an overlay,
     * cb_design_set_*), by parameter-table index (cb_param_info_at): a key
     * not given follows its sizing rule in cb_design_derive. The built-in
     * reference gives every key (a complete design); the loaders start from
     * it with none given (cb_design_forget_given). */
    unsigned char given[CB_DESIGN_KEYS_MAX];
} cb_design;

/* The built-in reference design (paper §2.2 + documented assumptions),
 * every key marked given. */
void cb_design_reference(cb_design *d);

/* Mark no key as given: cb_design_derive then applies every sizing rule
 * (camboost/sizing.h); cb_design_set_* marks the keys it sets. On the
 * reference this is what a design file starts from. */
void cb_design_forget_given(cb_design *d);

/* Load a design file: starts from the reference values and overrides them
 * (the INI rules: src/ini.h; every section and key of the parameter table,
 * [intensifier] included); the keys the file does not give follow their
 * sizing rules (cb_design_derive, camboost/sizing.h). Errors: CB_ERR_FILE (missing, not a regular
 * file, over 4 MiB), CB_ERR_SYNTAX, CB_ERR_UNKNOWN_KEY, CB_ERR_RANGE,
 * CB_ERR_GEOMETRY; message "FILE:LINE: ..." where a line is known, with the
 * parameter in err's fields. Relative paths in the file are relative to its
 * directory. The design is named after the file and validated
 * (cb_design_validate); *d is changed only on success. */
cb_status cb_design_load(const char *path, cb_design *d, cb_error *err);

/* Parse INI text held in memory (same rules; `origin` names it in messages;
 * relative paths are kept as written). */
cb_status cb_design_load_string(const char *text, const char *origin,
                                cb_design *d, cb_error *err);

/* Overlay a settings file on *d: only the sections listed in `sections`
 * (NULL-terminated, e.g. {"intensifier", NULL}) are applied; another
 * section of the parameter table is refused (it would be ignored
 * otherwise); a section the table does not know is skipped; the whole file
 * must still be valid INI. At least one listed section must appear
 * ("FILE: no [intensifier] section", CB_ERR_INPUT). The result is
 * validated; *d is changed only on success. Precedence of a study's
 * settings: load the design, overlay the settings file, then
 * cb_design_set_text for each option. */
cb_status cb_design_overlay(cb_design *d, const char *path,
                            const char *const *sections, cb_error *err);
cb_status cb_design_overlay_string(cb_design *d, const char *text,
                                   const char *origin,
                                   const char *const *sections, cb_error *err);

/* ---- one parameter by its name "section.key" ("cam.stroke_mm") ----------
 * Values in the engineering unit of the key (mm, bar, degC ...). The set
 * functions check the parameter's own range (CB_ERR_RANGE with err->param,
 * value, min, max filled) and leave *d unchanged on error; they do not
 * check the design as a whole: call cb_design_validate after the last one.
 * The set functions mark the key given (cb_design.given): cb_design_derive
 * (camboost/sizing.h) never overwrites it.
 * Unknown names: CB_ERR_UNKNOWN_KEY. */

/* A numeric parameter's value. CB_ERR_INPUT for a text parameter, or for a
 * real-or-word parameter holding a word ("intensifier.ratio" = ideal). */
cb_status cb_design_get(const cb_design *d, const char *name, double *value,
                        cb_error *err);

/* Any parameter's value as the text a design file would hold (a number
 * that reads back exactly, a word, a path, a name). CB_ERR_RANGE when it
 * does not fit in size bytes. */
cb_status cb_design_get_text(const cb_design *d, const char *name, char *buf,
                             size_t size, cb_error *err);

/* Set a numeric parameter (a real-or-word parameter then holds the
 * number). CB_ERR_INPUT for a text parameter. */
cb_status cb_design_set_value(cb_design *d, const char *name, double value,
                              cb_error *err);

/* Set any parameter from text, as in a design file: a number, or one of the
 * parameter's words ("ideal", "auto", "cosine"), a path (kept as given), a
 * name. */
cb_status cb_design_set_text(cb_design *d, const char *name, const char *text,
                             cb_error *err);

/* ---- writing ------------------------------------------------------------
 * A design as INI: every section and key of the table with its value, each
 * key after a comment giving its meaning, range and origin. Loading it back
 * gives the same design (every value read back exactly). Paths are written
 * as stored. CB_ERR_INPUT for a path or name an INI value cannot hold
 * (leading or trailing spaces, " ;", " #", a line break). */
cb_status cb_design_write_ini(const cb_design *d, FILE *f, cb_error *err);

/* Save to path through PATH.partial, renamed over path when complete (a
 * failure leaves no partial file). Relative paths in the design are written
 * relative to the new file's directory when they lie under it, else made
 * absolute, so that loading the file finds the same files; a design loaded
 * from a file in the same directory, saved under its own name, loads back
 * byte for byte. */
cb_status cb_design_save(const cb_design *d, const char *path, cb_error *err);

/* Everything a model of the design needs, so that every command refuses
 * the same designs: the range of every parameter, geometric consistency
 * (foot < head diameter, stroke the cam allows, no undercut, pressure angle
 * limit, guides, valve tracks), the cam profile file (law = table), the
 * fluid model (its fit and validity range), the bearing, the friction
 * curve files. */
cb_status cb_design_validate(const cb_design *d, cb_error *err);

/* Derived per-design quantities (cheap; from the cam law). */
typedef struct cb_design_summary {
    double area_annulus, area_foot, area_head; /* m2 */
    double motor_displacement;  /* D_M, m3/rev, eq. 3 (numerical) */
    double pump_displacement;   /* D_P, m3/rev, eq. 4 */
    double ratio_theoretical;   /* r = D_M/D_P, eq. 5 */
    double stroke;              /* m, max - min of rho */
    double max_pressure_angle;  /* rad */
    double min_curvature_margin;/* min |R_p|/r_r where convex toward roller */
    double min_pitch_radius;    /* m, signed pitch-curve radius where the margin is */
    double ideal_ripple_pump;   /* +-% of mean, 100 (max-min)/(2 mean) */
    double ideal_ripple_motor;
} cb_design_summary;

/* The design's derived quantities, from its angle tables at `step` (rad; built
 * and freed inside; src/kinematics.c). */
cb_status cb_design_summarize(const cb_design *d, double step,
                              cb_design_summary *s, cb_error *err);

CB_END_DECLS

#endif
