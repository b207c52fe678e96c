/* camboost: struct sizes and member places for foreign callers
 * (camboost/abi.h), one table per struct. */
#include <stddef.h>
#include <string.h>

#include "camboost/abi.h"
#include "camboost/calc.h"
#include "camboost/calibrate.h"
#include "camboost/compare.h"
#include "camboost/diff.h"
#include "camboost/duty.h"
#include "camboost/fields.h"
#include "camboost/optimize.h"
#include "camboost/output.h"
#include "camboost/ripple.h"
#include "camboost/simulate.h"
#include "camboost/study.h"
#include "camboost/sweep.h"

typedef struct abi_member {
    const char *name;
    size_t offset;
    char kind;
    size_t count;
} abi_member;

typedef struct abi_type {
    const char *name;
    size_t size;
    const abi_member *members;
    size_t n;
} abi_type;

/* the kind of a scalar member from its type */
#define KIND(x) _Generic((x), double: 'd', int: 'i', unsigned: 'u', long: 'l', default: 'p')
/* a scalar member, its kind from its type */
#define M(T, m) {#m, offsetof(T, m), KIND(((T *)0)->m), 1}
/* a member of an embedded struct, named with its path */
#define MN(T, name, m) {name, offsetof(T, m), KIND(((T *)0)->m), 1}
/* size_t, and arrays: kind given */
#define MZ(T, m) {#m, offsetof(T, m), 'z', sizeof(((T *)0)->m) / sizeof(size_t)}
#define MC(T, m) {#m, offsetof(T, m), 'c', sizeof(((T *)0)->m)}
#define MD(T, m) {#m, offsetof(T, m), 'd', sizeof(((T *)0)->m) / sizeof(double)}
#define MCN(T, name, m) {name, offsetof(T, m), 'c', sizeof(((T *)0)->m)}
/* an array of strings (char m[N][L]): its count is one string's bytes, L */
#define MCS(T, m) {#m, offsetof(T, m), 'c', sizeof(((T *)0)->m[0])}
/* an embedded struct (kind 's', count 1) or an array of them (count N) */
#define MS(T, m) {#m, offsetof(T, m), 's', sizeof(((T *)0)->m) / sizeof(((T *)0)->m[0])}
#define MS1(T, name, m) {name, offsetof(T, m), 's', 1}
#define MSN(T, name, m) {name, offsetof(T, m), 's', sizeof(((T *)0)->m) / sizeof(((T *)0)->m[0])}
#define TYPE(T, arr) {#T, sizeof(T), arr, sizeof arr / sizeof arr[0]}

static const abi_member error_members[] = {
    M(cb_error, status), MC(cb_error, message), MC(cb_error, param), M(cb_error, value),
    M(cb_error, min),    M(cb_error, max),      M(cb_error, has_value), M(cb_error, has_range),
};

static const abi_member design_members[] = {MC(cb_design, name)};

#define CONDITIONS(T, pre, path)                                                           \
    MN(T, pre "form", path form), MN(T, pre "p1", path p1), MN(T, pre "p2", path p2),      \
    MN(T, pre "q1", path q1), MN(T, pre "q2", path q2), MN(T, pre "p3", path p3),          \
    MN(T, pre "temp", path temp), MN(T, pre "reverse", path reverse),                      \
    MN(T, pre "losses", path losses), MN(T, pre "guess", path guess)

static const abi_member conditions_members[] = {CONDITIONS(cb_conditions, "", )};

static const abi_member point_members[] = {
    M(cb_point, status), MC(cb_point, reason), M(cb_point, reverse),
    M(cb_point, p1),     M(cb_point, p2),      M(cb_point, q1),
    M(cb_point, q2),     M(cb_point, efficiency),
};

static const abi_member map_settings_members[] = {
    CONDITIONS(cb_map_settings, "base.", base.),
    MN(cb_map_settings, "p1.from", p1.from), MN(cb_map_settings, "p1.to", p1.to),
    MN(cb_map_settings, "p1.n", p1.n),       MN(cb_map_settings, "q1.from", q1.from),
    MN(cb_map_settings, "q1.to", q1.to),     MN(cb_map_settings, "q1.n", q1.n),
    M(cb_map_settings, threads),
};

static const abi_member map_members[] = {
    M(cb_map, n_p1), M(cb_map, n_q1), M(cb_map, p1), M(cb_map, q1), M(cb_map, points),
    MZ(cb_map, count), MZ(cb_map, status_count), M(cb_map, best),
};

static const abi_member ripple_settings_members[] = {
    CONDITIONS(cb_ripple_settings, "point.", point.),
    M(cb_ripple_settings, orders), M(cb_ripple_settings, line_volume),
    M(cb_ripple_settings, window),
};

static const abi_member ripple_result_members[] = {
    MN(cb_ripple_result, "point.status", point.status), M(cb_ripple_result, orders),
    M(cb_ripple_result, harmonics), MZ(cb_ripple_result, n_samples),
    M(cb_ripple_result, samples),
};

static const abi_member simulate_settings_members[] = {
    M(cb_simulate_settings, form), M(cb_simulate_settings, q1),     M(cb_simulate_settings, p1),
    M(cb_simulate_settings, p2),   M(cb_simulate_settings, p3),     M(cb_simulate_settings, temp),
    M(cb_simulate_settings, losses), M(cb_simulate_settings, load), MD(cb_simulate_settings, line_volume),
    M(cb_simulate_settings, revolutions),
};

static const abi_member simulate_result_members[] = {
    M(cb_simulate_result, samples), M(cb_simulate_result, pistons), M(cb_simulate_result, time),
    M(cb_simulate_result, angle),   M(cb_simulate_result, p_line1), M(cb_simulate_result, p_line2),
    M(cb_simulate_result, p_line3), M(cb_simulate_result, q_port1), M(cb_simulate_result, q_port2),
    M(cb_simulate_result, q_port3), M(cb_simulate_result, q_source1), M(cb_simulate_result, q_load),
    M(cb_simulate_result, speed),   M(cb_simulate_result, torque),
};

static const abi_member calc_members[] = {
    M(cb_calc, name),   M(cb_calc, summary),   M(cb_calc, description), M(cb_calc, inputs),
    MZ(cb_calc, n_inputs), M(cb_calc, result), M(cb_calc, uses_design),
};

static const abi_member calc_input_members[] = {
    M(cb_calc_input, name),        M(cb_calc_input, short_name), M(cb_calc_input, unit),
    M(cb_calc_input, description), M(cb_calc_input, type),       M(cb_calc_input, flags),
    M(cb_calc_input, min),         M(cb_calc_input, max),        M(cb_calc_input, default_value),
    M(cb_calc_input, default_text),
};

static const abi_member calc_inputs_members[] = {M(cb_calc_inputs, calc)};

static const abi_member calc_result_members[] = {
    MCN(cb_calc_result, "head.calc", head.calc), MCN(cb_calc_result, "head.design", head.design),
};

/* ---- the design studies: duty, sweep, optimize, calibrate, compare, diff ---- */

static const abi_member write_options_members[] = {M(cb_write_options, plots),
                                                   M(cb_write_options, hdf5)};

static const abi_member write_report_members[] = {
    MZ(cb_write_report, nfiles), MCS(cb_write_report, files), M(cb_write_report, images),
    MC(cb_write_report, warning),
};

static const abi_member dir_lock_members[] = {M(cb_dir_lock, slot)};

static const abi_member duty_point_members[] = {
    MC(cb_duty_point, name), M(cb_duty_point, p1),   M(cb_duty_point, q1),
    M(cb_duty_point, p3),    M(cb_duty_point, temp), M(cb_duty_point, weight),
};

static const abi_member duty_members[] = {M(cb_duty, n), MS(cb_duty, point)};

static const abi_member evaluation_members[] = {
    M(cb_evaluation, status), M(cb_evaluation, points), MS(cb_evaluation, point),
};

static const abi_member param_range_members[] = {
    MC(cb_param_range, name), M(cb_param_range, integer), M(cb_param_range, lo),
    M(cb_param_range, hi),    M(cb_param_range, nlevels),
};

static const abi_member sweep_settings_members[] = {
    M(cb_sweep_settings, nkeys), MS1(cb_sweep_settings, "duty", duty),
    M(cb_sweep_settings, threads), M(cb_sweep_settings, resume), MC(cb_sweep_settings, journal),
};

static const abi_member sweep_result_members[] = {
    M(cb_sweep_result, rank),   MZ(cb_sweep_result, n),      M(cb_sweep_result, nkeys),
    MCS(cb_sweep_result, key),  M(cb_sweep_result, values),  M(cb_sweep_result, evals),
    MZ(cb_sweep_result, resumed), M(cb_sweep_result, ranks), MC(cb_sweep_result, journal),
};

static const abi_member optimize_settings_members[] = {
    M(cb_optimize_settings, threads),
    MN(cb_optimize_settings, "map_p1.from", map_p1.from), MN(cb_optimize_settings, "map_p1.to", map_p1.to),
    MN(cb_optimize_settings, "map_p1.n", map_p1.n),       MN(cb_optimize_settings, "map_q1.from", map_q1.from),
    MN(cb_optimize_settings, "map_q1.to", map_q1.to),     MN(cb_optimize_settings, "map_q1.n", map_q1.n),
};

static const abi_member optimize_eval_members[] = {MD(cb_optimize_eval, choice),
                                                   MD(cb_optimize_eval, x)};

static const abi_member optimize_pareto_point_members[] = {MD(cb_optimize_pareto_point, x),
                                                           MD(cb_optimize_pareto_point, choice)};

static const abi_member optimize_result_members[] = {
    MN(cb_optimize_result, "settings.nfree", settings.nfree),
    MSN(cb_optimize_result, "settings.free", settings.free),
    MN(cb_optimize_result, "settings.nchoices", settings.nchoices),
    MSN(cb_optimize_result, "settings.choice", settings.choice),
    MN(cb_optimize_result, "settings.duty.n", settings.duty.n),
    MSN(cb_optimize_result, "settings.duty.point", settings.duty.point),
    M(cb_optimize_result, found),       MC(cb_optimize_result, message),
    MS1(cb_optimize_result, "reference", reference), M(cb_optimize_result, reference_value),
    M(cb_optimize_result, reference_feasible), MS1(cb_optimize_result, "best", best),
    MS1(cb_optimize_result, "best_eval", best_eval), M(cb_optimize_result, best_value),
    M(cb_optimize_result, best_index),  M(cb_optimize_result, ncombos),
    M(cb_optimize_result, evaluations), MZ(cb_optimize_result, nhistory),
    M(cb_optimize_result, history),     M(cb_optimize_result, nconstraints),
    MS(cb_optimize_result, constraints), M(cb_optimize_result, npareto),
    MS(cb_optimize_result, pareto),
};

static const abi_member calibrate_settings_members[] = {
    M(cb_calibrate_settings, measured), M(cb_calibrate_settings, fit),
    M(cb_calibrate_settings, skip_bad), M(cb_calibrate_settings, step),
    M(cb_calibrate_settings, losses),   M(cb_calibrate_settings, threads),
    M(cb_calibrate_settings, max_iterations), M(cb_calibrate_settings, loo),
};

static const abi_member calibrate_members[] = {
    M(cb_calibrate, nparams), M(cb_calibrate, params), M(cb_calibrate, ncorr),
    M(cb_calibrate, corr),    M(cb_calibrate, ntable1), M(cb_calibrate, table1),
    M(cb_calibrate, nloo),    M(cb_calibrate, loo),     MS1(cb_calibrate, "design", design),
};

static const abi_member compare_settings_members[] = {
    M(cb_compare_settings, measured), M(cb_compare_settings, skip_bad),
    M(cb_compare_settings, losses),   M(cb_compare_settings, threads),
};

static const abi_member compare_members[] = {M(cb_compare, n), M(cb_compare, points),
                                             M(cb_compare, nincluded)};

static const abi_member diff_settings_members[] = {
    CONDITIONS(cb_diff_settings, "rated.", rated.),
    M(cb_diff_settings, maps),
    MN(cb_diff_settings, "map.p1.from", map.p1.from), MN(cb_diff_settings, "map.p1.to", map.p1.to),
    MN(cb_diff_settings, "map.p1.n", map.p1.n),       MN(cb_diff_settings, "map.q1.from", map.q1.from),
    MN(cb_diff_settings, "map.q1.to", map.q1.to),     MN(cb_diff_settings, "map.q1.n", map.q1.n),
    MN(cb_diff_settings, "map.threads", map.threads), M(cb_diff_settings, step),
};

static const abi_member diff_members[] = {
    MZ(cb_diff, nparams), M(cb_diff, params), MS(cb_diff, design), M(cb_diff, has_maps),
    MZ(cb_diff, ncells),  M(cb_diff, cells),
};

static const abi_member field_members[] = {
    M(cb_field, name),   M(cb_field, unit),     M(cb_field, description), M(cb_field, type),
    MZ(cb_field, offset), M(cb_field, scale),   M(cb_field, shift),       M(cb_field, format),
    M(cb_field, when),   M(cb_field, group),    M(cb_field, json_key),    M(cb_field, flags),
    M(cb_field, get),    M(cb_field, text),     M(cb_field, sub),         MZ(cb_field, count_offset),
};

static const abi_member field_table_members[] = {
    M(cb_field_table, name),        M(cb_field_table, description),
    M(cb_field_table, fields),      MZ(cb_field_table, n),
    MZ(cb_field_table, record_size), M(cb_field_table, has_status),
    MZ(cb_field_table, status_offset), M(cb_field_table, status_name),
};

static const abi_type types[] = {
    TYPE(cb_error, error_members),
    TYPE(cb_design, design_members),
    TYPE(cb_conditions, conditions_members),
    TYPE(cb_point, point_members),
    TYPE(cb_map_settings, map_settings_members),
    TYPE(cb_map, map_members),
    TYPE(cb_ripple_settings, ripple_settings_members),
    TYPE(cb_ripple_result, ripple_result_members),
    TYPE(cb_simulate_settings, simulate_settings_members),
    TYPE(cb_simulate_result, simulate_result_members),
    TYPE(cb_calc, calc_members),
    TYPE(cb_calc_input, calc_input_members),
    TYPE(cb_calc_inputs, calc_inputs_members),
    TYPE(cb_calc_result, calc_result_members),
    TYPE(cb_write_options, write_options_members),
    TYPE(cb_write_report, write_report_members),
    TYPE(cb_dir_lock, dir_lock_members),
    TYPE(cb_duty_point, duty_point_members),
    TYPE(cb_duty, duty_members),
    TYPE(cb_evaluation, evaluation_members),
    TYPE(cb_param_range, param_range_members),
    TYPE(cb_sweep_settings, sweep_settings_members),
    TYPE(cb_sweep_result, sweep_result_members),
    TYPE(cb_optimize_settings, optimize_settings_members),
    TYPE(cb_optimize_eval, optimize_eval_members),
    TYPE(cb_optimize_pareto_point, optimize_pareto_point_members),
    TYPE(cb_optimize_result, optimize_result_members),
    TYPE(cb_calibrate_settings, calibrate_settings_members),
    TYPE(cb_calibrate, calibrate_members),
    TYPE(cb_compare_settings, compare_settings_members),
    TYPE(cb_compare, compare_members),
    TYPE(cb_diff_settings, diff_settings_members),
    TYPE(cb_diff, diff_members),
    TYPE(cb_field, field_members),
    TYPE(cb_field_table, field_table_members),
};

static const abi_type *find_type(const char *name)
{
    for (size_t i = 0; name && i < sizeof types / sizeof types[0]; i++)
        if (strcmp(types[i].name, name) == 0)
            return &types[i];
    return NULL;
}

size_t cb_abi_sizeof(const char *type)
{
    const abi_type *t = find_type(type);
    return t ? t->size : 0;
}

cb_status cb_abi_member(const char *type, const char *member, size_t *offset, char *kind,
                        size_t *count, cb_error *err)
{
    const abi_type *t = find_type(type);
    if (!t)
        return cb_error_set(err, CB_ERR_UNKNOWN_KEY, "abi: unknown type '%s'",
                            type ? type : "(null)");
    for (size_t i = 0; member && i < t->n; i++) {
        const abi_member *m = &t->members[i];
        if (strcmp(m->name, member) == 0) {
            if (offset)
                *offset = m->offset;
            if (kind)
                *kind = m->kind;
            if (count)
                *count = m->count;
            return CB_OK;
        }
    }
    return cb_error_set(err, CB_ERR_UNKNOWN_KEY, "abi: %s has no member '%s'", type,
                        member ? member : "(null)");
}
