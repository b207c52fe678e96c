/* camboost: simulated against measured bench points (paper §4.4, figs. 18–20,
 * table 1, eq. 15).
 *
 * A bench point is what the test bench of fig. 18 records: the inlet
 * conditions (p1, Q1, p3, oil temperature) and the outlet the machine
 * produced (p2, Q2). Following the paper, each point is simulated "with its
 * measured inputs": the forward form CB_FORM_P1_Q1 at the measured p1, Q1,
 * p3 and temperature gives a simulated p2 and Q2, and each is compared with
 * the measured one by eq. 15,
 *
 *     error% = 100 (x_sim - x_exp) / x_exp,
 *
 * then summarised by min / max / mean over the points, as table 1.
 * Points the model cannot operate (inoperable) or did not converge on are
 * kept in the result with their status and reason but excluded from the
 * statistics: they have no simulated outlet to compare. Gauge pressures and
 * SI units throughout. */
#ifndef CAMBOOST_COMPARE_H
#define CAMBOOST_COMPARE_H

#include "camboost/export.h"

#include <stddef.h>

#include "camboost/design.h"
#include "camboost/output.h"
#include "camboost/point.h"
#include "camboost/status.h"

CB_BEGIN_DECLS

/* Defaults for the optional CSV columns (paper §4: p3 = 20 bar, 50 degC). */
#define CB_BENCH_P3_DEFAULT_BAR CB_CONDITIONS_P3_DEFAULT_BAR
#define CB_BENCH_TEMP_DEFAULT_C CB_CONDITIONS_TEMP_DEFAULT_C

typedef struct cb_bench_point {
    int line;               /* source line in the CSV file (0: not from a file) */
    double p1, q1, p3, temp;/* measured inputs: Pa gauge, m3/s, Pa gauge, K */
    double p2, q2;          /* measured outputs: Pa gauge, m3/s */
} cb_bench_point;

/* A row left out of the comparison (cb_bench_load with skip_bad). */
typedef struct cb_bench_skip {
    int line;               /* 0 if the line could not be recovered */
    char message[512];      /* "FILE:LINE: what is wrong" */
} cb_bench_skip;

typedef struct cb_bench {
    char path[CB_PATH_MAX]; /* the file read */
    size_t n;
    cb_bench_point *points; /* in file order */
    size_t nskipped;
    cb_bench_skip *skipped; /* in line order */
} cb_bench;

/* Read bench points from a CSV file with a header row. Columns by name, in
 * any order, other columns ignored, '#' lines and empty lines skipped:
 *   p1_bar, q1_lpm, p2_bar, q2_lpm   required
 *   p3_bar                           optional (default 20 bar; also for an
 *                                    empty field)
 *   temp_c                           optional (default 50 degC; idem)
 * Each row is also range-checked against the model (cb_bench_check_point).
 * A malformed row (non-numeric or missing value) or an out-of-range one is
 * an error "FILE:LINE: ..." naming the first bad row in file order, unless
 * skip_bad is set: then every bad row is listed in b->skipped and the rest
 * is returned. A file with no usable row is an error (CB_ERR_INPUT) even
 * with skip_bad. On failure *b is empty. */
cb_status cb_bench_load(const cb_model *m, const char *path, int skip_bad,
                        cb_bench *b, cb_error *err);

/* Range checks of one point, message in the CSV's terms and units (without
 * a FILE:LINE prefix), e.g. "q1_lpm -3 must be above 0 L/min":
 * p3_bar in [0, 1000]; p1_bar in (p3_bar, 3000]; q1_lpm in (0, 2000];
 * temp_c inside the fluid model's range of the design; measured p2_bar in
 * (0, 3000] and q2_lpm in (0, 2000] (eq. 15 divides by them). */
cb_status cb_bench_check_point(const cb_model *m, const cb_bench_point *pt,
                               cb_error *err);

void cb_bench_free(cb_bench *b);

typedef struct cb_compare_point {
    cb_bench_point measured;
    cb_point_status status;     /* of the simulation at the measured inputs */
    char reason[200];
    int included;               /* 1: counted in the statistics (status ok,
                                   counterproductive or cavitating) */
    double p2_sim, q2_sim;      /* Pa, m3/s; NaN when not included */
    double speed_rpm;           /* simulated block speed; NaN when not included */
    double pressure_error_pct;  /* eq. 15 on p2; NaN when not included */
    double flow_error_pct;      /* eq. 15 on Q2; NaN when not included */
    unsigned warnings;          /* the simulation's CB_WARN_* bits */
    int warned;                 /* 1: warnings != 0 (the compare.csv flag) */
    char warning_names[160];    /* cb_point.warning_names */
} cb_compare_point;

/* min / max / mean of the signed errors of the included points (table 1).
 * n = 0: all three NaN. */
typedef struct cb_compare_stats {
    int n;
    double min, max, mean;
} cb_compare_stats;

/* Field tables (camboost/fields.h): "compare_point" describes one
 * cb_compare_point (the rows of compare.csv), "compare" one cb_compare
 * (the JSON summary: bench file, design, counts, table 1, points, skipped
 * rows). Counts are int so that the field tables can read them. */
typedef struct cb_compare {
    int n;
    cb_compare_point *points;   /* one per bench point, same order */
    int nincluded;
    cb_compare_stats pressure, flow;
    char measured[CB_PATH_MAX]; /* the bench file (cb_bench.path) */
    char design[CB_NAME_MAX];   /* name of the model's design */
    int nskipped;               /* rows the bench left out (skip_bad) */
    cb_bench_skip *skipped;     /* a copy of the bench's, in line order */
} cb_compare;

/* Called once per solved point, possibly from several threads at once. */
typedef void (*cb_compare_tick)(void *ctx);

/* Simulate every bench point at its measured inputs (in parallel over the
 * points, OpenMP, default thread count) with the given CB_LOSS_* mask and
 * compare. The result does not depend on the number of threads; it names
 * the bench file (b->path) and the design and holds a copy of the bench's
 * skipped rows. Fails only on invalid input (a point that does not pass
 * cb_bench_check_point, an empty bench) or memory; then *r is empty.
 * `tick` may be NULL. */
cb_status cb_compare_run(const cb_model *m, const cb_bench *b, unsigned losses,
                         cb_compare_tick tick, void *ctx, cb_compare *r,
                         cb_error *err);

void cb_compare_free(cb_compare *r);

/* The comparison as one study (settings with defaults, as the other
 * studies): read the bench file, simulate every point, compare. */
typedef struct cb_compare_settings {
    const char *measured;  /* bench CSV file (required) */
    int skip_bad;          /* 1: leave bad rows out (listed in skipped) */
    unsigned losses;       /* CB_LOSS_* mask, default CB_LOSS_ALL */
    int threads;           /* <= 0: OpenMP's default */
    cb_compare_tick tick;  /* may be NULL */
    void *tick_ctx;
} cb_compare_settings;

/* measured NULL, skip_bad 0, every loss, threads 0, no tick. */
void cb_compare_settings_default(cb_compare_settings *s);

/* cb_bench_load(s->measured, s->skip_bad) then cb_compare_run on
 * s->threads threads with s->losses and s->tick. bench_out may be NULL;
 * otherwise it receives the bench (cb_bench_free).
 * Errors: those of cb_bench_load (CB_ERR_FILE for a missing file,
 * CB_ERR_SYNTAX naming the first bad row, ...) and of cb_compare_run; a
 * NULL s->measured is CB_ERR_INPUT. On failure *out and *bench_out are
 * empty. */
cb_status cb_compare_study(const cb_model *m, const cb_compare_settings *s,
                           cb_bench *bench_out, cb_compare *out, cb_error *err);

/* DIR/compare.csv (field table "compare_point", one row per bench point)
 * and, with o->plots, the pictures of figs. 19-20: compare_pressure and
 * compare_flow (.gp, and .png/.svg where gnuplot runs), simulated against
 * measured outlet pressure and flow on y = x with a +-5 % band, coloured
 * by p1, table 1's statistics in a label. Creates DIR. o may be NULL
 * (defaults); rep may be NULL. Files are listed in rep in the order
 * compare.csv, then per picture .png, .svg (when rendered), .gp. A
 * picture gnuplot could not render is a warning in rep, not an error. */
cb_status cb_compare_write(const cb_compare *r, const char *dir,
                           const cb_write_options *o, cb_write_report *rep,
                           cb_error *err);

/* Eq. 15: 100 (sim - exp) / exp. NaN if exp is zero or either is not finite. */
double cb_compare_error_pct(double sim, double exp);

/* min / max / mean of the finite values among x[0..n-1] (NaN are skipped). */
void cb_compare_stats_compute(const double *x, size_t n, cb_compare_stats *s);

CB_END_DECLS

#endif
