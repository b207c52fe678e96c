/* camboost: sweeps, a design of experiments over design keys, each design
 * evaluated over its duty (camboost/duty.h), on one machine (OpenMP) or on
 * a cluster (Open MPI), resumable.
 *
 * A sweep file (one study file, read by the parameter engine's rules):
 *
 *   [sweep]
 *   design = base.ini    ; the base design (default: the built-in reference,
 *                        ; none of its keys given, so dependent geometry
 *                        ; follows the varied keys; a key a design file
 *                        ; lists is fixed)
 *   method = lhs         ; factorial | lhs | sobol (default factorial)
 *   samples = 20         ; designs of lhs / sobol (default 32)
 *   seed = 1             ; lhs random seed (default 1)
 *   step_deg = 2         ; angular step of each model (default 1)
 *
 *   [vary-cam]                    ; keys of the design section [cam]:
 *   stroke_mm = 10:14:3           ; cam.stroke_mm, cb_param_range_parse:
 *   [vary-machine]                ; FROM:TO, FROM:TO:N or A,B,C (any
 *   pistons = 4,5,6               ; numeric design key)
 *
 *   [duty-rated]                  ; optional (default: cb_duty_default of
 *   p1_bar = 200                  ; the base design)
 *   q1_lpm = 20
 *
 * Designs, in index order 0..n-1:
 *   factorial  every combination of the keys' levels (every key needs
 *              levels: FROM:TO:N, a list, or an integer key's FROM:TO),
 *              the last key of the file varying fastest;
 *   lhs        Latin hypercube: per key a random permutation of the n
 *              strata (gsl_rng_mt19937 seeded with `seed`), a uniform
 *              point in the stratum;
 *   sobol      the first n points of gsl_qrng_sobol (dimension <= 40).
 * With lhs and sobol, a point u in [0,1) maps to lo + u (hi - lo) for an
 * interval key, and to level floor(u n_levels) for a key with levels (an
 * integer key, a list, FROM:TO:N).
 *
 * Each design is cb_design_variant(base, keys, values) (an infeasible
 * variant is a row with its reason, never dropped), then
 * cb_design_evaluate. The rows are stored by index, so the result (and
 * every file written from it) is the same for any thread count and any
 * number of MPI ranks. */
#ifndef CAMBOOST_SWEEP_H
#define CAMBOOST_SWEEP_H

#include "camboost/export.h"

#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#include "camboost/design.h"
#include "camboost/duty.h"
#include "camboost/output.h"
#include "camboost/status.h"
#include "camboost/study.h"

CB_BEGIN_DECLS

#define CB_SWEEP_KEYS_MAX 40          /* gsl_qrng_sobol's dimension limit */
#define CB_SWEEP_DESIGNS_MAX 100000000 /* per sweep */

typedef enum cb_sweep_method {
    CB_SWEEP_FACTORIAL = 0,
    CB_SWEEP_LHS,
    CB_SWEEP_SOBOL
} cb_sweep_method;

typedef struct cb_sweep_settings {
    cb_design base;           /* the base design */
    char design_path[CB_PATH_MAX]; /* its file, "" for the reference */
    int method;               /* cb_sweep_method */
    int samples;              /* designs of lhs / sobol */
    int seed;                 /* lhs */
    double step;              /* rad, angular step of each model */
    int nkeys;
    cb_param_range range[CB_SWEEP_KEYS_MAX];
    int range_line[CB_SWEEP_KEYS_MAX]; /* line in the study file, 0 if set in code */
    cb_duty duty;
    char path[CB_PATH_MAX];   /* the study file ("" when set up in code) */
    uint64_t text_hash;       /* FNV-1a of the study and design files' text */
    /* running */
    int threads;              /* OpenMP threads; <= 0: one per core */
    cb_progress_fn progress;  /* designs done (resumed ones at the start) */
    void *progress_ctx;
    /* resume: "" none; else the journal file (e.g. DIR/sweep.journal):
     * every completed design is appended to it while running */
    char journal[CB_PATH_MAX];
    int resume;               /* 1: read the journal and skip its designs */
} cb_sweep_settings;

/* The reference base (no key given), factorial, 32 samples, seed 1, 1 deg,
 * no keys, the base's default duty, every core, no journal. */
void cb_sweep_settings_default(cb_sweep_settings *s);

/* Read a sweep file into *s (starting from cb_sweep_settings_default).
 * Errors name the file, the line, the key and its value: an unknown section
 * or key (with a suggestion), a range cb_param_range_parse refuses, a
 * factorial key without levels, more than CB_SWEEP_KEYS_MAX keys, no
 * [vary-SECTION] key, a design file that does not load. *s is changed only on success. */
cb_status cb_sweep_load(const char *path, cb_sweep_settings *s, cb_error *err);

/* The number of designs of the settings (0 with err on invalid settings). */
size_t cb_sweep_count(const cb_sweep_settings *s, cb_error *err);

/* The values (engineering units, values[0..nkeys-1]) of design `index`. */
cb_status cb_sweep_design_values(const cb_sweep_settings *s, size_t index, double *values,
                                 cb_error *err);

typedef struct cb_sweep_result {
    int rank;            /* 0: this process holds the rows (the MPI root or
                            the only process); > 0: an MPI worker, no rows */
    size_t n;            /* designs */
    int nkeys;
    char key[CB_SWEEP_KEYS_MAX][CB_PARAM_NAME_MAX];
    int key_levels[CB_SWEEP_KEYS_MAX]; /* levels of each key, 0 for an interval */
    double *values;      /* n * nkeys, engineering units */
    unsigned char *evals;/* n records of cb_sweep_eval_size() bytes */
    size_t resumed;      /* designs taken from the journal */
    int ranks;           /* MPI ranks used (1 without MPI) */
    uint64_t hash;       /* of the study (journal header) */
    char journal[CB_PATH_MAX];
} cb_sweep_result;

/* Bytes kept per design: a cb_evaluation without its point[] array. */
size_t cb_sweep_eval_size(void);

/* Design i's evaluation; its point[] is not kept (do not read it). */
const cb_evaluation *cb_sweep_evaluation(const cb_sweep_result *r, size_t i);

/* Run the sweep. With a journal, completed designs go to it; with resume,
 * a journal of the same study (hash of the files' text and the settings)
 * is read first and its designs are not evaluated again; one of another
 * study is refused (CB_ERR_INPUT "... was written by another study ...").
 * Under MPI (camboost built with CAMBOOST_MPI, MPI initialised, more than
 * one rank), rank 0 hands out chunks of design indices, gathers the
 * records and evaluates designs between messages (result->rank 0); the
 * other ranks evaluate their chunks (result->rank > 0). */
cb_status cb_sweep_run(const cb_sweep_settings *s, cb_sweep_result *result, cb_error *err);

void cb_sweep_free(cb_sweep_result *r);

/* Write in dir: sweep.csv (one row per design: index, the varied keys,
 * the "evaluation" fields), effects.csv (main effects), sensitivity.csv
 * (first-order indices), and with options->plots the main-effects picture
 * (effects.gp, .png, .svg); then remove the journal. Atomic files. */
cb_status cb_sweep_write(const cb_sweep_result *r, const char *dir,
                         const cb_write_options *options, cb_write_report *report,
                         cb_error *err);

/* The summary for --json: designs, status counts, feasible, best design by
 * duty-weighted efficiency (index, values, evaluation), the sensitivity
 * indices. */
cb_status cb_sweep_summary_add(cb_json *j, const cb_sweep_result *r, cb_error *err);

/* The index of the best design, -1 if none: the highest duty-weighted
 * efficiency among the designs of status ok that boost at every duty point
 * (region valid), else among those of status ok. */
long cb_sweep_best(const cb_sweep_result *r);

/* MPI: when camboost is built with CAMBOOST_MPI and the process was started
 * by an MPI launcher (mpirun sets its environment), initialise MPI and
 * return 1; else do nothing and return 0. cb_sweep_mpi_finalize undoes it.
 * Without MPI built in both are no-ops. */
int cb_sweep_mpi_init(int *argc, char ***argv);
void cb_sweep_mpi_finalize(void);
/* Stop every rank (MPI_Abort with code): for a rank that fails while the
 * others are in cb_sweep_run waiting for it. A no-op without MPI running. */
void cb_sweep_mpi_abort(int code);
/* 1 when camboost was built with MPI. */
int cb_sweep_mpi_available(void);
/* This process's rank in MPI_COMM_WORLD when MPI is initialised with more
 * than one rank, else 0 (the process that writes the files). */
int cb_sweep_mpi_rank(void);

/* A few lines for people: the counts, the best design (its index, keys and
 * evaluation, through the field tables). */
cb_status cb_sweep_text_write(FILE *f, const cb_sweep_result *r, cb_error *err);

CB_END_DECLS

#endif
