/* camboost: writers of results, one per format, driven by the field tables
 * (camboost/fields.h), and the output files they go to.
 *
 * CSV: a header row of field names, one row per record, numbers in each
 * field's format ("-0.000" is written "0.000"), an empty field where a value
 * has none. JSON: one object per record, nested groups and arrays as the
 * table says, null where a value has none, numbers with 10 significant
 * digits. Text: one aligned line per value, "name  value unit", for people.
 *
 * Files: cb_file writes to a unique temporary name beside the target and
 * renames it over the target on commit, so a file is complete or absent;
 * any write error is reported at commit. What may be replaced: a missing
 * file or a regular file (its permissions are kept). A symbolic link is
 * written through: the file it names is replaced, the link stays (a link
 * to a missing file is refused). A directory, device, FIFO or socket is
 * refused, never replaced by a regular file. Output directories are locked
 * for a run (cb_output_lock), and the temporary files of a process can be
 * removed from a signal handler (cb_output_cleanup). */
#ifndef CAMBOOST_OUTPUT_H
#define CAMBOOST_OUTPUT_H

#include "camboost/export.h"

#include <stddef.h>
#include <stdio.h>

#include "camboost/fields.h"
#include "camboost/status.h"

CB_BEGIN_DECLS

/* ---- CSV ---------------------------------------------------------------- */

/* Header row: the names of the table's CSV fields (OBJECT fields flattened,
 * ARRAY fields left out), comma-separated, newline-terminated. */
cb_status cb_csv_write_header(FILE *f, const cb_field_table *t, cb_error *err);

/* One row of a record. */
cb_status cb_csv_write_row(FILE *f, const cb_field_table *t, const void *record,
                           cb_error *err);

/* Header and n records spaced by t->record_size. */
cb_status cb_csv_write(FILE *f, const cb_field_table *t, const void *records,
                       size_t n, cb_error *err);

/* ---- JSON --------------------------------------------------------------- */

/* A JSON document being built: an object to which records and extra keys
 * are added, then written. Opaque; cb_json_free releases it. */
typedef struct cb_json cb_json;

cb_json *cb_json_new(void);
void cb_json_free(cb_json *j);

/* Add every JSON field of the record at the top level (key = NULL) or as
 * the object `key`. */
cb_status cb_json_add_record(cb_json *j, const char *key,
                             const cb_field_table *t, const void *record,
                             cb_error *err);

/* Add n records as the array `key`. */
cb_status cb_json_add_records(cb_json *j, const char *key,
                              const cb_field_table *t, const void *records,
                              size_t n, cb_error *err);

/* Extra top-level keys (a non-finite number becomes null). */
cb_status cb_json_add_text(cb_json *j, const char *key, const char *value);
cb_status cb_json_add_real(cb_json *j, const char *key, double value);
cb_status cb_json_add_int(cb_json *j, const char *key, long long value);
cb_status cb_json_add_bool(cb_json *j, const char *key, int value);
cb_status cb_json_add_texts(cb_json *j, const char *key,
                            const char *const *values, size_t n);

/* Pretty-printed (2-space indent, keys in insertion order), newline
 * terminated. CB_ERR_FILE when the write fails. */
cb_status cb_json_write(FILE *f, const cb_json *j, cb_error *err);

/* The same as a string the caller frees with free(); NULL on failure. */
char *cb_json_dumps(const cb_json *j);

/* ---- text --------------------------------------------------------------- */

/* One line per TEXT-visible field: indent, name padded, value, unit.
 * OBJECT fields are written with their name as a heading, ARRAY fields as
 * one line per element. */
cb_status cb_text_write(FILE *f, const cb_field_table *t, const void *record,
                        int indent, cb_error *err);

/* The field reference of a table as a Markdown table (name, unit, statuses
 * with a value, description), for the README and `camboost fields`. */
cb_status cb_fields_write_markdown(FILE *f, const cb_field_table *t,
                                   cb_error *err);

/* ---- files -------------------------------------------------------------- */

#define CB_FILE_TARGET_MAX 4096

typedef struct cb_file {
    FILE *f;                 /* write here between open and commit */
    char path[1100];         /* the path given (named in messages) */
    char target[CB_FILE_TARGET_MAX]; /* the file replaced: path, or the file
                                        its symbolic link names */
    char tmp[CB_FILE_TARGET_MAX + 32]; /* beside target */
    int slot;                /* private: its entry among the temporary files */
} cb_file;

/* Open a temporary file beside path's target (see "Files" above).
 * CB_ERR_FILE naming path and why: "cannot write PATH: a FIFO, not a
 * regular file", "cannot write PATH: a symbolic link to a missing file
 * (TARGET)", the system's reason. CB_ERR_INPUT for an empty path. */
cb_status cb_file_open(cb_file *o, const char *path, cb_error *err);

/* Flush, close and rename over path; on any failure remove the temporary
 * file and return CB_ERR_FILE naming path and why. */
cb_status cb_file_commit(cb_file *o, cb_error *err);

/* Close and remove the temporary file (safe after commit or a failed open). */
void cb_file_abort(cb_file *o);

/* mkdir -p. CB_ERR_FILE naming the directory that cannot be made. */
cb_status cb_mkdir(const char *dir, cb_error *err);

/* Remove every temporary file of this process that is still open (cb_file
 * between open and commit/abort, pictures being rendered) and stop a
 * running gnuplot child; remove the lock files of the output directories
 * this process holds. Async-signal-safe: meant for a SIGINT/SIGTERM handler
 * that then re-raises the signal, from any thread: it waits for a thread
 * that is making a temporary file to register it, and from then on no new
 * one is made (cb_file_open fails "the process is ending"; no renderer
 * starts), so nothing made after it survives the process. The cb_file
 * objects are left unusable. */
void cb_output_cleanup(void);

/* ---- output directory locks ------------------------------------------------
 * A run that writes a directory holds an advisory lock (flock) on
 * DIR/.camboost.lock, which records its process id, so that two runs never
 * write one directory at once. A second process is refused; within one
 * process the lock is counted (a study run inside a run may lock its
 * directory again). The lock file is removed on the last unlock and at
 * cb_output_cleanup; the kernel releases the lock when the process ends. */
typedef struct cb_dir_lock {
    int slot; /* private: -1 when not held */
} cb_dir_lock;

/* mkdir -p dir, then lock it. CB_ERR_FILE "DIR is in use by another
 * camboost run (pid N)" when another process holds it, or naming the
 * directory and why it cannot be locked. */
cb_status cb_output_lock(const char *dir, cb_dir_lock *lock, cb_error *err);

/* Release (safe on a lock never taken or already released). */
void cb_output_unlock(cb_dir_lock *lock);

/* dir + "/" + name into buf; CB_ERR_INPUT if it does not fit. */
cb_status cb_path_join(char *buf, size_t n, const char *dir, const char *name,
                       cb_error *err);

/* ---- study files ----------------------------------------------------------- */

/* A fixed colour range of a picture, in the picture's units (efficiency
 * 0..1, pressure ratio, Q2 in L/min); used when max > min, else the
 * picture's own data range. Values outside take the end colours. */
typedef struct cb_plot_range {
    double min, max;
} cb_plot_range;

/* How a study writes its files (cb_map_write, cb_ripple_write, ...). */
typedef struct cb_write_options {
    int plots;        /* 1: gnuplot scripts and, where gnuplot runs, PNG + SVG */
    /* cb_map_write: colour ranges of map_efficiency, map_pressure_ratio and
     * map_q2, the same for two designs set side by side (default: none) */
    cb_plot_range map_efficiency, map_pressure_ratio, map_q2;
    /* cb_map_write: also map.h5, the map as HDF5 (camboost/hdf5.h; needs
     * cb_hdf5_available()). Default 0 */
    int hdf5;
} cb_write_options;

void cb_write_options_default(cb_write_options *o); /* plots on, no ranges, no HDF5 */

#define CB_WRITE_MAX_FILES 32

/* What a study wrote: file names relative to the directory, whether the
 * pictures were rendered, and a warning for the user when they were not
 * (gnuplot missing or failed), empty otherwise. */
typedef struct cb_write_report {
    size_t nfiles;
    char files[CB_WRITE_MAX_FILES][64];
    int images;
    char warning[512];
} cb_write_report;

/* 1 if a gnuplot executable is on PATH. */
int cb_plot_available(void);

CB_END_DECLS

#endif
