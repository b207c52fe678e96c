/* camboost: the calibration's field tables, files and JSON (see
 * camboost/calibrate.h). */
#include <stddef.h>
#include <stdio.h>
#include <string.h>

#include "camboost/calibrate.h"
#include "camboost/output.h"
#include "camboost/units.h"
#include "compare_impl.h"
#include "fields_impl.h"
#include "output_impl.h"

/* ---- field tables --------------------------------------------------------- */

static const cb_field param_fields[] = {
    {.name = "name", .unit = "", .description = "the design key, SECTION.KEY (the key of `fitted` in JSON)",
     .type = CB_FIELD_TEXT, .offset = offsetof(cb_calibrate_param, name), .flags = CB_FIELD_NO_JSON},
    CB_F_REAL(cb_calibrate_param, value, "value", "", 1.0, "%.8g", 0u,
              "fitted value, in the unit of the key (unit)"),
    CB_F_REAL(cb_calibrate_param, std_error, "std_error", "", 1.0, "%.4g", 0u,
              "standard error: covariance at the solution scaled by the residual variance, unit of the key"),
    CB_F_REAL(cb_calibrate_param, initial, "initial", "", 1.0, "%.8g", 0u,
              "starting value: the design's (moved inside the range by 1e-6 of it if on a bound)"),
    CB_F_TEXT(cb_calibrate_param, unit, "unit", 0u, "unit of the key (as in the design file)"),
    CB_F_REAL(cb_calibrate_param, min, "min", "", 1.0, "%.8g", 0u, "lower bound: the parameter table's range"),
    CB_F_REAL(cb_calibrate_param, max, "max", "", 1.0, "%.8g", 0u, "upper bound: the parameter table's range"),
    {.name = "at_bound", .unit = "", .description = "the fit ends within 1e-6 of the range of a bound",
     .type = CB_FIELD_BOOL, .offset = offsetof(cb_calibrate_param, at_bound)},
};

const cb_field_table cb_calibrate_param_fields = {
    .name = "calibrate_param",
    .description = "one fitted design key (calibrate_params.csv; calibrate --json `fitted`)",
    .fields = param_fields,
    .n = CB_F_COUNT(param_fields),
    .record_size = sizeof(cb_calibrate_param),
};

static const cb_field corr_fields[] = {
    CB_F_TEXT(cb_calibrate_corr, a, "param_a", 0u, "first design key"),
    CB_F_TEXT(cb_calibrate_corr, b, "param_b", 0u, "second design key"),
    CB_F_REAL(cb_calibrate_corr, r, "correlation", "", 1.0, "%.6f", 0u,
              "correlation of the two fitted values (from the covariance at the solution)"),
};

const cb_field_table cb_calibrate_corr_fields = {
    .name = "calibrate_corr",
    .description = "one entry of the correlation matrix of the fitted values (calibrate_correlation.csv)",
    .fields = corr_fields,
    .n = CB_F_COUNT(corr_fields),
    .record_size = sizeof(cb_calibrate_corr),
};

static const cb_field table1_fields[] = {
    CB_F_TEXT(cb_calibrate_table1, stage, "stage", 0u, "before or after the fit"),
    CB_F_TEXT(cb_calibrate_table1, quantity, "quantity", 0u, "pressure (p2) or flow (Q2)"),
    CB_F_REAL(cb_calibrate_table1, stats.min, "min_pct", "%", 1.0, "%.4f", 0u, "smallest signed error (eq. 15)"),
    CB_F_REAL(cb_calibrate_table1, stats.max, "max_pct", "%", 1.0, "%.4f", 0u, "largest signed error"),
    CB_F_REAL(cb_calibrate_table1, stats.mean, "mean_pct", "%", 1.0, "%.4f", 0u, "mean signed error"),
    CB_F_INT(cb_calibrate_table1, stats.n, "points", 0u, "bench points in the statistics"),
};

const cb_field_table cb_calibrate_table1_fields = {
    .name = "calibrate_table1",
    .description = "table 1 (eq. 15 statistics) before and after the fit (calibrate_table1.csv)",
    .fields = table1_fields,
    .n = CB_F_COUNT(table1_fields),
    .record_size = sizeof(cb_calibrate_table1),
};

static const cb_field loo_fields[] = {
    CB_F_INT(cb_calibrate_loo, line, "line", 0u, "line of the bench file"),
    CB_F_REAL(cb_calibrate_loo, p1, "p1_bar", "bar", CB_BAR, "%.6g", 0u, "measured inlet pressure, gauge"),
    CB_F_REAL(cb_calibrate_loo, q1, "q1_lpm", "L/min", CB_LPM, "%.6g", 0u, "measured inlet flow"),
    CB_F_REAL(cb_calibrate_loo, p2, "p2_measured_bar", "bar", CB_BAR, "%.6g", 0u, "measured outlet pressure"),
    CB_F_REAL(cb_calibrate_loo, q2, "q2_measured_lpm", "L/min", CB_LPM, "%.6g", 0u, "measured outlet flow"),
    CB_F_REAL(cb_calibrate_loo, pressure_error_pct, "pressure_error_pct", "%", 1.0, "%.4f", 0u,
              "eq. 15 on p2 of the calibrated model (the point in the fit)"),
    CB_F_REAL(cb_calibrate_loo, flow_error_pct, "flow_error_pct", "%", 1.0, "%.4f", 0u,
              "eq. 15 on Q2 of the calibrated model"),
    CB_F_REAL(cb_calibrate_loo, loo_pressure_error_pct, "loo_pressure_error_pct", "%", 1.0, "%.4f", 0u,
              "eq. 15 on p2 predicted by the fit without the point (empty: the refit failed or the point does not operate)"),
    CB_F_REAL(cb_calibrate_loo, loo_flow_error_pct, "loo_flow_error_pct", "%", 1.0, "%.4f", 0u,
              "eq. 15 on Q2 predicted by the fit without the point"),
    CB_F_INT(cb_calibrate_loo, iterations, "iterations", 0u, "iterations of the refit (0: the linear one-step approximation)"),
};

const cb_field_table cb_calibrate_loo_fields = {
    .name = "calibrate_loo",
    .description = "one bench point left out of the fit and predicted (calibrate_loo.csv)",
    .fields = loo_fields,
    .n = CB_F_COUNT(loo_fields),
    .record_size = sizeof(cb_calibrate_loo),
};

static const char *loo_mode_text(const void *r)
{
    const char *s = cb_calibrate_loo_name(((const cb_calibrate *)r)->loo_mode);
    return s ? s : "";
}

static const char *residual_definition(const void *r)
{
    (void)r;
    return "(sim - exp) / exp of p2 and Q2 per bench point (eq. 15 / 100)";
}

static const cb_field calibrate_fields[] = {
    CB_F_TEXT(cb_calibrate, measured, "measured", 0u, "the bench file"),
    CB_F_TEXT(cb_calibrate, design_name, "design", 0u, "name of the design calibrated"),
    CB_F_TEXT(cb_calibrate, status, "status", 0u,
              "how the fit ended: converged (small step / small gradient / small cost change), iteration limit, no progress"),
    {.name = "converged", .unit = "", .description = "a convergence test of the GSL driver was met",
     .type = CB_FIELD_BOOL, .offset = offsetof(cb_calibrate, converged)},
    CB_F_INT(cb_calibrate, iterations, "iterations", 0u, "trust-region iterations of the fit"),
    CB_F_INT(cb_calibrate, evaluations, "evaluations", 0u,
             "model evaluations of the whole run (a model build and the bench comparison each; leave-one-out included)"),
    CB_F_INT(cb_calibrate, npoints, "points_fitted", 0u, "bench points in the fit (those the model operates at at the start)"),
    CB_F_INT(cb_calibrate, nresiduals, "residuals", 0u, "residuals: 2 per bench point"),
    CB_F_INT(cb_calibrate, nparams, "parameters", 0u, "parameters fitted"),
    {.name = "residual_definition", .unit = "", .description = "what a residual is",
     .type = CB_FIELD_TEXT, .text = residual_definition},
    CB_F_REAL(cb_calibrate, cost_before, "cost_before", "", 1.0, "%.6g", 0u,
              "sum of squared residuals at the starting values"),
    CB_F_REAL(cb_calibrate, cost_after, "cost_after", "", 1.0, "%.6g", 0u, "sum of squared residuals at the fitted values"),
    CB_F_REAL(cb_calibrate, rms_before_pct, "rms_error_before_pct", "%", 1.0, "%.4f", 0u,
              "root mean square of the eq. 15 errors at the start"),
    CB_F_REAL(cb_calibrate, rms_after_pct, "rms_error_after_pct", "%", 1.0, "%.4f", 0u,
              "root mean square of the eq. 15 errors after the fit"),
    CB_F_REAL(cb_calibrate, sigma_pct, "residual_sigma_pct", "%", 1.0, "%.4f", 0u,
              "100 sqrt(cost_after / (residuals - parameters)): the residual scale of the standard errors"),
    {.name = "table1", .unit = "", .description = "table 1 before and after (calibrate_table1)",
     .type = CB_FIELD_ARRAY, .offset = offsetof(cb_calibrate, table1), .sub = &cb_calibrate_table1_fields,
     .count_offset = offsetof(cb_calibrate, ntable1), .flags = CB_FIELD_NO_TEXT},
    {.name = "correlation", .unit = "", .description = "correlation matrix of the fitted values, row by row (calibrate_corr)",
     .type = CB_FIELD_ARRAY, .offset = offsetof(cb_calibrate, corr), .sub = &cb_calibrate_corr_fields,
     .count_offset = offsetof(cb_calibrate, ncorr), .flags = CB_FIELD_NO_TEXT},
    {.name = "loo_mode", .unit = "", .description = "leave-one-out: refit (a full refit without each point), linear (one Gauss-Newton step from the fit, linearised) or none",
     .type = CB_FIELD_TEXT, .text = loo_mode_text},
    {.name = "loo_pressure_error_pct", .unit = "%", .description = "statistics of the leave-one-out errors on p2",
     .type = CB_FIELD_OBJECT, .offset = offsetof(cb_calibrate, loo_pressure), .sub = &cb_compare_stats_fields},
    {.name = "loo_flow_error_pct", .unit = "%", .description = "statistics of the leave-one-out errors on Q2",
     .type = CB_FIELD_OBJECT, .offset = offsetof(cb_calibrate, loo_flow), .sub = &cb_compare_stats_fields},
    {.name = "loo", .unit = "", .description = "every bench point of the fit left out and predicted (calibrate_loo)",
     .type = CB_FIELD_ARRAY, .offset = offsetof(cb_calibrate, loo), .sub = &cb_calibrate_loo_fields,
     .count_offset = offsetof(cb_calibrate, nloo), .flags = CB_FIELD_NO_TEXT},
};

const cb_field_table cb_calibrate_fields = {
    .name = "calibrate",
    .description = "calibration of design keys to bench data (calibrate --json, with `fitted`)",
    .fields = calibrate_fields,
    .n = CB_F_COUNT(calibrate_fields),
    .record_size = sizeof(cb_calibrate),
};

/* ---- files ---------------------------------------------------------------- */

cb_status cb_calibrate_write(const cb_calibrate *r, const char *dir, const cb_write_options *o,
                             cb_write_report *rep, cb_error *err)
{
    cb_write_frame w;
    cb_write_begin(&w, &o, &rep);
    rep->images = o->plots;
    cb_status st = cb_mkdir(dir, err);
    if (st == CB_OK)
        st = cb_table_file_write(dir, "calibrate_params.csv", &cb_calibrate_param_fields, r->params,
                                 (size_t)r->nparams, rep, err);
    if (st == CB_OK)
        st = cb_table_file_write(dir, "calibrate_correlation.csv", &cb_calibrate_corr_fields, r->corr,
                                 (size_t)r->ncorr, rep, err);
    if (st == CB_OK)
        st = cb_table_file_write(dir, "calibrate_table1.csv", &cb_calibrate_table1_fields, r->table1,
                                 (size_t)r->ntable1, rep, err);
    if (st == CB_OK && r->loo_mode != CB_CALIBRATE_LOO_NONE)
        st = cb_table_file_write(dir, "calibrate_loo.csv", &cb_calibrate_loo_fields, r->loo,
                                 (size_t)r->nloo, rep, err);
    char path[CB_PATH_MAX + 64];
    if (st == CB_OK && (st = cb_path_join(path, sizeof path, dir, "calibrated.ini", err)) == CB_OK &&
        (st = cb_design_save(&r->design, path, err)) == CB_OK)
        cb_write_report_add(rep, "calibrated.ini");
    for (int k = 0; k < 2 && st == CB_OK; k++) {
        const char *sub = k ? "after" : "before";
        cb_write_report srep;
        if ((st = cb_path_join(path, sizeof path, dir, sub, err)) != CB_OK)
            break;
        st = cb_compare_write(k ? &r->after : &r->before, path, o, &srep, err);
        if (st == CB_OK) {
            cb_write_report_add_sub(rep, sub, &srep, 1);
            if (!srep.images)
                rep->images = 0;
        }
    }
    return st;
}

cb_status cb_calibrate_json(const cb_calibrate *r, cb_json *j, cb_error *err)
{
    json_t *root = j ? cb_json_root(j) : NULL;
    json_t *fitted = json_object();
    if (!root || !fitted) {
        json_decref(fitted);
        return cb_error_set(err, CB_ERR_NOMEM, "out of memory");
    }
    for (int i = 0; i < r->nparams; i++) {
        json_t *v = cb_json_record_value(&cb_calibrate_param_fields, &r->params[i]);
        if (!v || json_object_set_new(fitted, r->params[i].name, v) != 0) {
            json_decref(fitted);
            return cb_error_set(err, CB_ERR_NOMEM, "out of memory");
        }
    }
    if (json_object_set_new(root, "fitted", fitted) != 0)
        return cb_error_set(err, CB_ERR_NOMEM, "out of memory");
    return cb_json_add_record(j, NULL, &cb_calibrate_fields, r, err);
}
