/* camboost: the field table of an operating point (cb_point), the one
 * description behind `point --json`, map.csv rows, the text table and the
 * README's field reference. */
#include <stddef.h>
#include <stdio.h>
#include <string.h>

#include "camboost/output.h"
#include "camboost/point.h"
#include "camboost/units.h"
#include "fields_impl.h"
#include "output_impl.h"

/* Statuses at which the solver settled on a state of the machine: every
 * computed value means something. At inoperable and not_converged points
 * only the given quantities, the standstill outputs (no speed, no delivery,
 * p3 on the delivering side) and the oil properties are reported. */
#define SOLVED                                                                   \
    (CB_WHEN(CB_POINT_OK) | CB_WHEN(CB_POINT_COUNTERPRODUCTIVE) |                \
     CB_WHEN(CB_POINT_CAVITATING))
#define ALL 0u

static const char *status_text(const void *r)
{
    return cb_point_status_name(((const cb_point *)r)->status);
}

static const char *point_status_name(int s) { return cb_point_status_name((cb_point_status)s); }

static const char *mode_text(const void *r)
{
    return ((const cb_point *)r)->reverse ? "reducer" : "booster";
}

static double temp_c(const void *r) { return ((const cb_point *)r)->temp - CB_ZERO_CELSIUS_K; }
static double losses_total(const void *r) { return cb_losses_total(&((const cb_point *)r)->losses); }
static double balance_pct(const void *r) { return 100.0 * ((const cb_point *)r)->balance_error; }
static double viscosity_cst(const void *r) { return ((const cb_point *)r)->viscosity / CB_CST; }

#define LOSS(member, nm, key, desc)                                              \
    {.name = nm, .unit = "W", .description = desc, .type = CB_FIELD_REAL,        \
     .offset = offsetof(cb_point, losses.member), .format = "%.4f", .when = SOLVED, \
     .group = "losses_w", .json_key = key}
#define FLOW(member, nm, key, desc)                                              \
    {.name = nm, .unit = "L/min", .description = desc, .type = CB_FIELD_REAL,    \
     .offset = offsetof(cb_point, member), .scale = CB_LPM, .format = "%.5f",    \
     .when = SOLVED, .group = "volumetric_lpm", .json_key = key}

/* a temperature in K as degC, at solved points */
#define TEMP(member, nm, desc)                                                   \
    {.name = nm, .unit = "°C", .description = desc, .type = CB_FIELD_REAL,      \
     .offset = offsetof(cb_point, member), .shift = -CB_ZERO_CELSIUS_K,         \
     .format = "%.3f", .when = SOLVED}

static const cb_field point_fields[] = {
    CB_F_REAL(cb_point, p1, "p1_bar", "bar", CB_BAR, "%.4f", ALL, "pressure at port P1 (booster inlet), gauge"),
    CB_F_REAL(cb_point, q1, "q1_lpm", "L/min", CB_LPM, "%.4f", ALL, "flow at P1 (booster: fed in)"),
    CB_F_REAL(cb_point, p3, "p3_bar", "bar", CB_BAR, "%.4f", ALL, "low-pressure port P3 and case, gauge"),
    {.name = "temp_c", .unit = "°C", .description = "oil temperature at the inlet (the conditions')", .type = CB_FIELD_REAL,
     .get = temp_c, .format = "%.2f"},
    {.name = "status", .unit = "", .description = "ok, counterproductive, inoperable, cavitating or not_converged",
     .type = CB_FIELD_TEXT, .text = status_text},
    {.name = "reason", .unit = "", .description = "why, for a status other than ok",
     .type = CB_FIELD_TEXT, .offset = offsetof(cb_point, reason), .flags = CB_FIELD_NO_CSV | CB_FIELD_OMIT_EMPTY},
    {.name = "mode", .unit = "", .description = "booster (P1 feeds) or reducer (P2 feeds)",
     .type = CB_FIELD_TEXT, .text = mode_text, .flags = CB_FIELD_NO_CSV},
    CB_F_REAL(cb_point, p2, "p2_bar", "bar", CB_BAR, "%.4f", ALL, "pressure at port P2 (booster outlet), gauge"),
    CB_F_REAL(cb_point, q2, "q2_lpm", "L/min", CB_LPM, "%.5f", ALL, "flow at P2 (booster: delivered)"),
    CB_F_REAL(cb_point, q3, "q3_lpm", "L/min", CB_LPM, "%.5f", ALL, "net flow out of P3 (negative: P3 supplies)"),
    CB_F_REAL(cb_point, speed_rpm, "speed_rpm", "rpm", 1.0, "%.3f", ALL, "block speed (0 when inoperable)"),
    CB_F_REAL(cb_point, pressure_ratio, "pressure_ratio", "", 1.0, "%.6f", SOLVED, "p2 / p1"),
    CB_F_REAL(cb_point, flow_ratio, "flow_ratio", "", 1.0, "%.6f", SOLVED, "q2 / q1"),
    CB_F_REAL(cb_point, efficiency, "efficiency", "", 1.0, "%.6f", ALL,
              "transformation efficiency (paper eq. 14) in the machine's direction: booster p2 Q2 / (p1 Q1), "
              "reducer p1 Q1 / (p2 Q2); P3 not counted (a reducer's can exceed 1); 0 when inoperable"),
    CB_F_REAL(cb_point, efficiency_ideal, "efficiency_ideal", "", 1.0, "%.6f", SOLVED,
              "lossless eq. 14 at the same p1 and p3: booster (p3/r + p1 - p3) / p1, reducer its inverse (r = D_M / D_P)"),
    CB_F_REAL(cb_point, efficiency_total, "efficiency_total", "", 1.0, "%.6f", ALL,
              "total power efficiency over all ports, power_out / power_in (P3 included); 1 when lossless; 0 when inoperable"),
    CB_F_REAL(cb_point, q2_ripple_pct, "q2_ripple_pct", "%", 1.0, "%.4f", SOLVED,
              "P2 flow ripple, 100 (max - min) / (2 mean)"),
    CB_F_REAL(cb_point, q1_ripple_pct, "q1_ripple_pct", "%", 1.0, "%.4f", SOLVED,
              "P1 flow ripple (the delivery of a reducer)"),
    CB_F_REAL(cb_point, min_p3, "min_p3_bar", "bar", CB_BAR, "%.4f", SOLVED,
              "lowest p3 that keeps every filling chamber above the cavitation pressure"),
    CB_F_REAL(cb_point, min_chamber_pressure, "min_chamber_pressure_bar", "bar", CB_BAR, "%.4f", SOLVED,
              "lowest filling-chamber pressure over the revolution"),
    LOSS(throttle_p1, "throttle_p1_w", "throttle_p1", "throttling in the P1 channels and valve"),
    LOSS(throttle_p2, "throttle_p2_w", "throttle_p2", "throttling in the P2 channels and valve"),
    LOSS(throttle_p3, "throttle_p3_w", "throttle_p3", "throttling in the P3 channels and valve"),
    LOSS(leak_13, "leak_13_w", "leak_13", "leakage P1 -> P3 (mass flow x drop in flow work; dp Q for incompressible oil)"),
    LOSS(leak_23, "leak_23_w", "leak_23", "leakage P2 -> P3"),
    LOSS(leak_21, "leak_21_w", "leak_21", "leakage P2 -> P1"),
    LOSS(friction_rb, "friction_rb_w", "friction_rb", "roller/bushing friction"),
    LOSS(friction_pb, "friction_pb_w", "friction_pb", "piston/bore friction"),
    LOSS(bearing, "bearing_w", "bearing", "rotor bearing (SKF frictional moment x speed)"),
    LOSS(compress_head, "compress_head_w", "compress_head",
         "energy thrown away by the head chambers' sudden switches (paper eq. 13; V dp^2 / (2 K) per switch)"),
    LOSS(compress_foot, "compress_foot_w", "compress_foot", "the same for the foot chambers"),
    {.name = "losses_total_w", .unit = "W", .description = "sum of the losses", .type = CB_FIELD_REAL,
     .get = losses_total, .format = "%.4f", .when = SOLVED},
    CB_F_REAL(cb_point, power_in, "power_in_w", "W", 1.0, "%.3f", ALL, "sum of p Q over the ports where flow enters"),
    CB_F_REAL(cb_point, power_out, "power_out_w", "W", 1.0, "%.3f", ALL, "sum of p Q over the ports where flow leaves"),
    CB_F_REAL(cb_point, power_net, "power_net_w", "W", 1.0, "%.3f", SOLVED,
              "net hydraulic power into the machine: each port's mass flow times the flow work from p3, "
              "integral dp / rho (power in - power out for incompressible oil; with compressible oil it also "
              "counts the elastic energy the compressed oil carries)"),
    {.name = "power_balance_error_pct", .unit = "%", .type = CB_FIELD_REAL, .get = balance_pct,
     .format = "%.6f", .when = CB_WHEN(CB_POINT_OK) | CB_WHEN(CB_POINT_COUNTERPRODUCTIVE),
     .description = "100 (power net - losses) / power in; absent at a cavitating point, whose "
                    "solved state has a filling chamber below the cavitation pressure (a state the "
                    "oil cannot take, so its losses do not account for the input)"},
    FLOW(q_leak_13, "leak_13_lpm", "leak_13_lpm", "leakage flow P1 -> P3"),
    FLOW(q_leak_23, "leak_23_lpm", "leak_23_lpm", "leakage flow P2 -> P3"),
    FLOW(q_leak_21, "leak_21_lpm", "leak_21_lpm", "leakage flow P2 -> P1"),
    FLOW(q_comp_head, "compress_head_lpm", "compress_head_lpm", "flow lost to compressing the head dead volumes"),
    FLOW(q_comp_foot, "compress_foot_lpm", "compress_foot_lpm", "flow lost to compressing the foot dead volumes"),
    CB_F_REAL(cb_point, bearing_radial_load, "bearing_radial_load_n", "N", 1.0, "%.1f", SOLVED, "mean radial load on the rotor bearing"),
    CB_F_REAL(cb_point, bearing_axial_load, "bearing_axial_load_n", "N", 1.0, "%.1f", SOLVED, "mean axial load on the rotor bearing"),
    CB_F_REAL(cb_point, torque_bearing, "bearing_moment_nm", "N m", 1.0, "%.4f", SOLVED, "bearing frictional moment"),
    {.name = "oil_viscosity_cst", .unit = "cSt", .description = "kinematic viscosity of the oil at the point",
     .type = CB_FIELD_REAL, .get = viscosity_cst, .format = "%.4f"},
    CB_F_REAL(cb_point, density, "oil_density_kgm3", "kg/m3", 1.0, "%.3f", ALL, "oil density at the point"),
    CB_F_INT(cb_point, liftoff_steps, "liftoff_steps", SOLVED, "grid steps where a roller left the cam"),
    TEMP(t1, "t1_c", "oil temperature at P1: the inlet temperature where oil enters (booster), heated by the losses where it leaves (reducer)"),
    TEMP(t2, "t2_c", "oil temperature at P2: the booster's delivery, heated by its own passage's losses on top of the case oil's temperature"),
    TEMP(t3, "t3_c", "oil temperature at P3: the case oil, heated by every other loss, where it leaves (booster); the inlet temperature where P3 supplies"),
    TEMP(t_oil, "t_oil_c", "mean oil temperature, (inlet + flow-weighted outlet) / 2; with --thermal the oil properties are taken at it"),
    CB_F_REAL(cb_point, heat_ambient, "heat_ambient_w", "W", 1.0, "%.3f", SOLVED,
              "heat from the housing to the ambient (0: adiabatic, thermal.heat_transfer_w_per_k = 0)"),
    {.name = "warnings", .unit = "", .type = CB_FIELD_TEXT, .offset = offsetof(cb_point, warning_names),
     .flags = CB_FIELD_NO_CSV,
     .description = "where the point leaves the fitted ranges (pressure, speed, roller_bushing_load, "
                    "roller_bushing_sommerfeld, piston_bore_load, piston_bore_sommerfeld, "
                    "multiple_solutions), comma-separated; empty: none (docs/model.md §9.9)"},
    {.name = "warning_text", .unit = "", .type = CB_FIELD_TEXT, .offset = offsetof(cb_point, warning_text),
     .flags = CB_FIELD_NO_CSV | CB_FIELD_OMIT_EMPTY,
     .description = "each warning with its value and bound, \"; \"-separated"},
};

const cb_field_table cb_point_fields = {
    .name = "point",
    .description = "one operating point (camboost point, map.csv rows)",
    .fields = point_fields,
    .n = CB_F_COUNT(point_fields),
    .record_size = sizeof(cb_point),
    .has_status = 1,
    .status_offset = offsetof(cb_point, status),
    .status_name = point_status_name,
};

/* ---- the angle-resolved record as CSV ------------------------------------ */

/* Per-piston columns of cb_point_angles: "p<i>_<name>", value = array / scale. */
typedef struct angle_column {
    const char *name;
    size_t offset;  /* of the double * (or int *) array in cb_point_angles */
    int is_int;
    double scale;
    const char *format;
} angle_column;

#define ACOL(member, nm, sc, fmt) {nm, offsetof(cb_point_angles, member), 0, sc, fmt}
#define ICOL(member, nm) {nm, offsetof(cb_point_angles, member), 1, 1.0, "%d"}

static const angle_column piston_columns[] = {
    ACOL(rho, "rho_mm", CB_MM, "%.5f"),
    ACOL(speed, "speed_m_s", 1.0, "%.5f"),
    ACOL(pressure_angle, "pressure_angle_deg", CB_DEG, "%.4f"),
    ICOL(port_head, "port_head"),
    ICOL(port_foot, "port_foot"),
    ACOL(p_head, "p_head_bar", CB_BAR, "%.4f"),
    ACOL(p_foot, "p_foot_bar", CB_BAR, "%.4f"),
    ACOL(v_head, "v_head_cc", CB_CC, "%.5f"),
    ACOL(v_foot, "v_foot_cc", CB_CC, "%.5f"),
    ACOL(r_cam, "r_cam_n", 1.0, "%.2f"),
    ACOL(r_pbh, "r_pbh_n", 1.0, "%.2f"),
    ACOL(r_pbf, "r_pbf_n", 1.0, "%.2f"),
    ACOL(cof_rb, "cof_rb", 1.0, "%.5f"),
    ACOL(cof_pb, "cof_pb", 1.0, "%.5f"),
    ACOL(area_head, "area_head_mm2", CB_MM2, "%.4f"),
    ACOL(area_foot, "area_foot_mm2", CB_MM2, "%.4f"),
    ACOL(q_head, "q_head_lpm", CB_LPM, "%.5f"),
    ACOL(q_foot, "q_foot_lpm", CB_LPM, "%.5f"),
    ACOL(torque, "torque_nm", 1.0, "%.4f"),
};

static const angle_column machine_columns[] = {
    ACOL(q_port1, "q1_lpm", CB_LPM, "%.5f"),
    ACOL(q_port2, "q2_lpm", CB_LPM, "%.5f"),
    ACOL(q_port3, "q3_lpm", CB_LPM, "%.5f"),
    ACOL(torque_total, "torque_total_nm", 1.0, "%.4f"),
};

static void put_column(FILE *f, const cb_point_angles *a, const angle_column *c, size_t k)
{
    char buf[64];
    const char *base = (const char *)a + c->offset;
    if (c->is_int) {
        const int *arr;
        memcpy(&arr, base, sizeof arr);
        fprintf(f, ",%d", arr[k]);
        return;
    }
    const double *arr;
    memcpy(&arr, base, sizeof arr);
    cb_format_number(buf, sizeof buf, c->format, arr[k] / c->scale);
    fprintf(f, ",%s", buf);
}

cb_status cb_point_angles_write_csv(const cb_point_angles *a, FILE *f, cb_error *err)
{
    const size_t np = CB_F_COUNT(piston_columns), nm = CB_F_COUNT(machine_columns);
    fputs("theta_deg", f);
    for (int i = 0; i < a->pistons; i++)
        for (size_t c = 0; c < np; c++)
            fprintf(f, ",p%d_%s", i, piston_columns[c].name);
    for (size_t c = 0; c < nm; c++)
        fprintf(f, ",%s", machine_columns[c].name);
    fputc('\n', f);
    char buf[64];
    for (int j = 0; j < a->steps; j++) {
        cb_format_number(buf, sizeof buf, "%.4f", a->theta[j] / CB_DEG);
        fputs(buf, f);
        for (int i = 0; i < a->pistons; i++)
            for (size_t c = 0; c < np; c++)
                put_column(f, a, &piston_columns[c], (size_t)j * (size_t)a->pistons + (size_t)i);
        for (size_t c = 0; c < nm; c++)
            put_column(f, a, &machine_columns[c], (size_t)j);
        fputc('\n', f);
    }
    return ferror(f) ? cb_error_set(err, CB_ERR_FILE, "write failed") : CB_OK;
}

cb_status cb_point_angles_save(const cb_point_angles *a, const char *path, cb_error *err)
{
    cb_file o;
    cb_status st = cb_file_open(&o, path, err);
    if (st != CB_OK)
        return st;
    if ((st = cb_point_angles_write_csv(a, o.f, err)) != CB_OK) {
        cb_file_abort(&o);
        return st;
    }
    return cb_file_commit(&o, err);
}
