/* camboost: the layout of the public structs, for callers that are not C.
 *
 * A front-end in another language (the Python package, python/camboost,
 * through ctypes) allocates the library's records itself and reads and
 * writes a few of their members, without a copy of the C declarations that
 * could drift from them: it asks the library for the size of a struct and
 * for where a member lies and what it is.
 *
 * Types: "cb_error", "cb_design", "cb_conditions", "cb_point",
 * "cb_map_settings", "cb_map", "cb_ripple_settings", "cb_ripple_result",
 * "cb_simulate_settings", "cb_simulate_result",
 * "cb_calc", "cb_calc_input", "cb_calc_inputs", "cb_calc_result",
 * "cb_write_options", "cb_write_report", "cb_dir_lock", "cb_duty_point",
 * "cb_duty", "cb_evaluation", "cb_param_range", "cb_sweep_settings",
 * "cb_sweep_result", "cb_optimize_settings", "cb_optimize_eval",
 * "cb_optimize_pareto_point", "cb_optimize_result",
 * "cb_calibrate_settings", "cb_calibrate", "cb_compare_settings",
 * "cb_compare", "cb_diff_settings", "cb_diff",
 * "cb_field", "cb_field_table".
 *
 * Members are named as in the C struct, with '.' into an embedded struct
 * ("base.p3" of cb_map_settings, "p1.from", "point.temp" of
 * cb_ripple_settings). Kinds: 'd' double, 'i' int (an enum included),
 * 'u' unsigned, 'l' long, 'z' size_t, 'p' a pointer, 'c' a char array,
 * 's' an embedded struct (its size: cb_abi_sizeof of its type, or the
 * record size of the field table that reads it); count is the number of
 * elements of an array member (1 otherwise). An array of strings
 * (char m[N][L], the "files" of cb_write_report, the "key" of
 * cb_sweep_result) is a 'c' member whose count is one string's bytes L:
 * string k lies k * L bytes after the first. */
#ifndef CAMBOOST_ABI_H
#define CAMBOOST_ABI_H

#include "camboost/export.h"

#include <stddef.h>

#include "camboost/status.h"

CB_BEGIN_DECLS

/* sizeof the struct named `type`; 0 for a name not listed above. */
size_t cb_abi_sizeof(const char *type);

/* Where member `member` of struct `type` lies: its byte offset, its kind
 * and its element count (each output may be NULL). CB_ERR_UNKNOWN_KEY for
 * an unknown type or member. */
cb_status cb_abi_member(const char *type, const char *member, size_t *offset,
                        char *kind, size_t *count, cb_error *err);

CB_END_DECLS

#endif
