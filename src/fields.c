/* camboost: field tables, the one description of every reported value
 * (see camboost/fields.h). */
#include "camboost/fields.h"

#include <math.h>
#include <string.h>

#include "fields_impl.h"

const cb_field *cb_field_find(const cb_field_table *t, const char *name)
{
    if (!t || !name)
        return NULL;
    for (size_t i = 0; i < t->n; i++)
        if (strcmp(t->fields[i].name, name) == 0)
            return &t->fields[i];
    return NULL;
}

static int status_allows(const cb_field_table *t, const cb_field *f, const void *record)
{
    if (!f->when || !t->has_status)
        return 1;
    int st;
    memcpy(&st, (const char *)record + t->status_offset, sizeof st);
    return st >= 0 && st < 32 && (f->when & (1u << st)) != 0;
}

static double raw_real(const cb_field *f, const void *record)
{
    if (f->get)
        return f->get(record);
    double v;
    memcpy(&v, (const char *)record + f->offset, sizeof v);
    return v;
}

int cb_field_has_value(const cb_field_table *t, const cb_field *f, const void *record)
{
    if (!status_allows(t, f, record))
        return 0;
    if (f->type == CB_FIELD_REAL)
        return isfinite(raw_real(f, record));
    return 1;
}

double cb_field_value(const cb_field_table *t, const cb_field *f, const void *record)
{
    if (!cb_field_has_value(t, f, record))
        return NAN;
    int iv;
    switch (f->type) {
    case CB_FIELD_REAL: {
        const double scale = f->scale != 0.0 ? f->scale : 1.0;
        return raw_real(f, record) / scale + f->shift;
    }
    case CB_FIELD_INT:
    case CB_FIELD_BOOL:
        memcpy(&iv, (const char *)record + f->offset, sizeof iv);
        return (double)iv;
    default:
        return NAN;
    }
}

const char *cb_field_text(const cb_field_table *t, const cb_field *f, const void *record)
{
    if (f->type != CB_FIELD_TEXT || !cb_field_has_value(t, f, record))
        return "";
    if (f->text) {
        const char *s = f->text(record);
        return s ? s : "";
    }
    return (const char *)record + f->offset;
}

const cb_field_table *const *cb_field_tables(size_t *n)
{
    static const cb_field_table *const tables[] = {
        &cb_point_fields,
        &cb_map_fields, &cb_map_summary_fields, &cb_map_best_fields,
        &cb_compare_point_fields,
        &cb_compare_fields,
        &cb_calc_oil_fields,
        &cb_calc_bearing_fields,
        &cb_calc_orifice_fields,
        &cb_calc_overlap_fields,
        &cb_calc_ring_fields,
        &cb_kinematics_fields,
        &cb_report_design_fields,
        &cb_ripple_fields, &cb_harmonic_fields, &cb_ripple_sample_fields, &cb_ripple_pv_fields,
        &cb_space_fields, &cb_derived_fields,
        &cb_diff_param_fields, &cb_diff_design_fields, &cb_diff_map_fields, &cb_diff_summary_fields,
        &cb_simulate_fields, &cb_simulate_sample_fields, &cb_simulate_chamber_fields,
        &cb_simulate_harmonic_fields,
        &cb_evaluation_fields, &cb_duty_point_fields,
        &cb_calibrate_param_fields, &cb_calibrate_corr_fields, &cb_calibrate_table1_fields, &cb_calibrate_loo_fields, &cb_calibrate_fields,
        &cb_optimize_summary_fields, &cb_optimize_history_fields, &cb_optimize_constraint_fields, &cb_optimize_pareto_fields, &cb_optimize_free_fields,
        &cb_sweep_effect_fields, &cb_sweep_sensitivity_fields,
        &cb_precompression_fields,
        &cb_transient_sample_fields,
        &cb_transient_fields,
    };
    if (n)
        *n = sizeof tables / sizeof tables[0];
    return tables;
}

const cb_field_table *cb_field_table_find(const char *name)
{
    size_t n;
    const cb_field_table *const *t = cb_field_tables(&n);
    for (size_t i = 0; name && i < n; i++)
        if (strcmp(t[i]->name, name) == 0)
            return t[i];
    return NULL;
}
