/* camboost CLI: shared helpers. The CLI parses, calls the library, prints.
 *
 * Exit codes: 0 success; 1 the computation or an output file failed;
 * 2 bad input (usage, option value, design file). */
#ifndef CAMBOOST_CLI_H
#define CAMBOOST_CLI_H

#include <stdio.h>

#include <jansson.h>

#include "camboost/design.h"
#include "camboost/output.h"
#include "camboost/point.h"
#include "camboost/status.h"

#define CLI_OK 0
#define CLI_FAIL 1
#define CLI_USAGE 2

typedef struct cli_command {
    const char *name;
    const char *summary;
    int (*run)(int argc, char **argv);
} cli_command;

int cmd_design(int argc, char **argv);
int cmd_kinematics(int argc, char **argv);
int cmd_point(int argc, char **argv);
int cmd_map(int argc, char **argv);
int cmd_ripple(int argc, char **argv);
int cmd_compare(int argc, char **argv);
int cmd_calibrate(int argc, char **argv);
int cmd_calc(int argc, char **argv);
int cmd_run(int argc, char **argv);
int cmd_fields(int argc, char **argv);
int cmd_diff(int argc, char **argv);
int cmd_optimize(int argc, char **argv);
int cmd_simulate(int argc, char **argv);
int cmd_sweep(int argc, char **argv);

/* --range NAME=MIN:MAX (map, run): a picture's fixed colour range into the
 * cb_write_options at target (cmd_map.c). */
int cli_parse_range(const char *opt, const char *text, void *target);


/* mkdir -p and lock the directory for the rest of the run (cb_output_lock:
 * a second camboost writing it is refused, "DIR is in use by another
 * camboost run (pid N)"); reports failures, returns CLI_OK or CLI_FAIL.
 * Every command that writes a directory calls one of them before writing. */
int cli_lock_dir(const char *dir);
int cli_mkdir(const char *dir); /* the same */
void cli_unlock_dirs(void);     /* release them all (main, at the end) */

/* "camboost: " + message on stderr; returns code. */
int cli_fail(int code, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 2, 3)))
#endif
    ;

/* Load the design from path (NULL = built-in reference). Reports errors;
 * returns CLI_OK or CLI_USAGE. */
int cli_load_design(const char *path, cb_design *d);

/* Load the design (NULL = reference) and build its model at step_deg;
 * reports errors; returns CLI_OK or CLI_USAGE. */
int cli_load_model(const char *path, double step_deg, cb_design *d, cb_model **m);

/* Parse a real option value with a range; reports "--opt VALUE: ..." */
int cli_parse_real(const char *opt, const char *text, double lo, double hi,
                   double *out);
int cli_parse_int(const char *opt, const char *text, int lo, int hi, int *out);

/* Atomic output through cb_file (a unique temporary name beside the
 * target, renamed on success, removed on failure or on a signal; a
 * symbolic link written through, a device or FIFO refused). */
typedef struct cli_out {
    FILE *f;      /* write here between open and commit */
    cb_file file;
} cli_out;
int cli_out_open(cli_out *o, const char *path);
int cli_out_commit(cli_out *o); /* returns CLI_OK or CLI_FAIL (reported) */
void cli_out_abort(cli_out *o);

/* JSON numbers: never NaN/inf (the caller checked); json_real rejects them,
 * so a non-finite value becomes null rather than corrupt output. */
json_t *cli_json_real(double v);
int cli_json_print(json_t *root); /* pretty to stdout, frees root */

/* Standard --help handling: prints usage to stdout when asked. */
int cli_wants_help(int argc, char **argv);
/* The same, printing help on stdout: 1 when it was asked for (the command
 * then returns CLI_OK). */
int cli_help(int argc, char **argv, const char *help);

/* ---- table-driven options ---------------------------------------------------
 * One row per option; cli_parse walks argv once, converts each value with the
 * library's number rules and the row's range, and reports the first problem
 * naming the option ("--p3 -5 is out of range [0, 1000]"). */
typedef enum cli_opt_kind {
    CLI_REAL,   /* double *: value * scale (scale 0 = 1) + shift */
    CLI_INT,    /* int * */
    CLI_TEXT,   /* const char ** (points into argv) */
    CLI_FLAG,   /* int *: set to `set` (0 means 1) */
    CLI_CUSTOM  /* parse(opt, text, target) returns CLI_OK or reports */
} cli_opt_kind;

typedef struct cli_opt {
    const char *name;   /* "--p1" */
    const char *alias;  /* "-d", or NULL */
    cli_opt_kind kind;
    void *target;
    double lo, hi;      /* REAL/INT: allowed range of the typed value */
    double scale, shift;/* REAL: stored = typed * scale + shift */
    int *seen;          /* optional: set to 1 when the option is given */
    int (*parse)(const char *opt, const char *text, void *target);
    int set;            /* FLAG: value stored (0: 1) */
} cli_opt;

/* Parse argv[1..argc-1] against opts[0..n-1]. CLI_OK or CLI_USAGE (reported,
 * "CMD: unknown option '--x' (see camboost CMD --help)"). */
int cli_parse(const char *cmd, int argc, char **argv, const cli_opt *opts, size_t n);

/* Report a library error (message on stderr) and return code. Parameter
 * names in the message ("conditions.p1_bar") are shown as the options that
 * set them ("--p1"); cli_fail_err_map adds a command's own pairs
 * {parameter, option}. */
int cli_fail_err(int code, const cb_error *err);

/* A table cell: fmt of v into buf, "-" for a value that is not there
 * (non-finite), and no "-0.00" (|v| < 0.005 prints as 0). Returns buf. */
const char *cli_num(char *buf, size_t n, const char *fmt, double v);
int cli_fail_err_map(int code, const cb_error *err, const char *const (*extra)[2], size_t n);

/* Print the write report's warning (pictures not rendered) once, on stderr. */
struct cb_write_report;
void cli_warn_report(const struct cb_write_report *rep);

/* The end of a study's writing, st what its writer (cb_X_write) returned:
 * a failure reported (err) as CLI_FAIL; else the warning of rep (NULL: not
 * shown) and CLI_OK. */
int cli_written(cb_status st, const cb_error *err, const struct cb_write_report *rep);

/* The files of a write report as DIR/NAME: the JSON array "files"; the
 * line "wrote: DIR/NAME ..." on stdout, after an empty line. */
cb_status cli_json_add_files(cb_json *j, const char *dir, const struct cb_write_report *rep);
void cli_print_files(const char *dir, const struct cb_write_report *rep);

#endif
