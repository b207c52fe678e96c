/* camboost private: the field tables of the library's results, and helpers
 * to declare them. */
#ifndef CAMBOOST_FIELDS_IMPL_H
#define CAMBOOST_FIELDS_IMPL_H

#include <stddef.h>

#include "camboost/fields.h"

/* Status masks (bit (1u << status)). */
#define CB_WHEN(s) (1u << (s))

/* Row initialisers: REAL at a struct member with a unit scale and format. */
#define CB_F_REAL(T, member, nm, un, sc, fmt, wh, desc)                          \
    {.name = nm, .unit = un, .description = desc, .type = CB_FIELD_REAL,         \
     .offset = offsetof(T, member), .scale = sc, .format = fmt, .when = wh}
#define CB_F_INT(T, member, nm, wh, desc)                                        \
    {.name = nm, .unit = "", .description = desc, .type = CB_FIELD_INT,          \
     .offset = offsetof(T, member), .when = wh}
#define CB_F_TEXT(T, member, nm, wh, desc)                                       \
    {.name = nm, .unit = "", .description = desc, .type = CB_FIELD_TEXT,         \
     .offset = offsetof(T, member), .when = wh}
#define CB_F_COUNT(arr) (sizeof(arr) / sizeof((arr)[0]))

extern const cb_field_table cb_point_fields;  /* cb_point */
extern const cb_field_table cb_map_fields, cb_map_summary_fields, cb_map_best_fields; /* map_write.c */
extern const cb_field_table cb_compare_point_fields; /* cb_compare_point */
extern const cb_field_table cb_compare_fields;       /* cb_compare */
extern const cb_field_table cb_calc_oil_fields;      /* cb_calc_oil_result (src/calc.c) */
extern const cb_field_table cb_calc_bearing_fields;  /* cb_calc_bearing_result */
extern const cb_field_table cb_calc_orifice_fields;  /* cb_calc_orifice_result */
extern const cb_field_table cb_calc_overlap_fields;  /* cb_calc_overlap_result */
extern const cb_field_table cb_calc_ring_fields;     /* cb_calc_ring_result */
extern const cb_field_table cb_kinematics_fields; /* kinematics CSV rows (src/kinematics_write.c) */
extern const cb_field_table cb_report_design_fields; /* cb_report: its design */
extern const cb_field_table cb_ripple_fields, cb_harmonic_fields, cb_ripple_sample_fields, cb_ripple_pv_fields; /* ripple.h */
extern const cb_field_table cb_simulate_fields, cb_simulate_sample_fields, cb_simulate_chamber_fields,
    cb_simulate_harmonic_fields; /* simulate.h */
extern const cb_field_table cb_precompression_fields; /* simulate.h: src/simulate_study.c */
extern const cb_field_table cb_transient_sample_fields; /* simulate.h: src/simulate_study.c */
extern const cb_field_table cb_transient_fields; /* simulate.h: src/simulate_study.c */

extern const cb_field_table cb_space_fields, cb_derived_fields; /* src/space.c: cb_space, cb_derived */

extern const cb_field_table cb_diff_param_fields, cb_diff_design_fields, cb_diff_map_fields, cb_diff_summary_fields; /* src/diff.c */
extern const cb_field_table cb_calibrate_param_fields, cb_calibrate_corr_fields, cb_calibrate_table1_fields, cb_calibrate_loo_fields, cb_calibrate_fields; /* src/calibrate_write.c */

extern const cb_field_table cb_evaluation_fields, cb_duty_point_fields; /* src/duty.c */

extern const cb_field_table cb_optimize_summary_fields, cb_optimize_history_fields, cb_optimize_constraint_fields, cb_optimize_pareto_fields, cb_optimize_free_fields; /* src/optimize_write.c */
extern const cb_field_table cb_sweep_effect_fields, cb_sweep_sensitivity_fields; /* src/sweep_write.c */

#endif
