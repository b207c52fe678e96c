/* camboost private: helpers behind the writers (src/output.c) for the
 * library's own study writers. */
#ifndef CAMBOOST_OUTPUT_IMPL_H
#define CAMBOOST_OUTPUT_IMPL_H

#include <stddef.h>
#include <signal.h>
#include <sys/types.h>

#include <jansson.h>

#include "camboost/fields.h"
#include "camboost/output.h"

/* printf v with fmt (NULL: %.10g); "-0.000" becomes "0.000". */
void cb_format_number(char *buf, size_t n, const char *fmt, double v);

/* jansson values: a finite real or null; a record as an object. */
json_t *cb_json_real_value(double v);
json_t *cb_json_record_value(const cb_field_table *t, const void *record);
json_t *cb_json_root(cb_json *j);

/* Append a file name to a write report (ignored past CB_WRITE_MAX_FILES). */
void cb_write_report_add(cb_write_report *r, const char *name);

/* The first warning of a report: printf fmt into r->warning unless it holds
 * one already (an empty result leaves it empty). */
void cb_write_report_warn(cb_write_report *r, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 2, 3)))
#endif
    ;

/* A sub-study written into the directory SUB (its report s) in r: listed as
 * that directory, "SUB/ (N files)", or file by file, "SUB/NAME" (each_file);
 * its warning where r has none. r->images is the caller's. */
void cb_write_report_add_sub(cb_write_report *r, const char *sub, const cb_write_report *s,
                             int each_file);

/* The start of every study writer cb_X_write(result, dir, o, rep, err):
 * *o the options given or, for NULL, the defaults (cb_write_options_default)
 * kept in *w; *rep the report given or, for NULL, w's own; emptied (no
 * files, images 0, no warning). *w must live as long as *o and *rep are
 * used (a local of the writer). */
typedef struct cb_write_frame {
    cb_write_options options;
    cb_write_report report;
} cb_write_frame;

void cb_write_begin(cb_write_frame *w, const cb_write_options **o, cb_write_report **rep);

/* DIR/NAME as a CSV of n records of table t, atomically; added to rep. */
cb_status cb_table_file_write(const char *dir, const char *name, const cb_field_table *t,
                              const void *records, size_t n, cb_write_report *rep,
                              cb_error *err);

/* Where an output at path goes (see camboost/output.h, "Files"): target
 * receives path, or the file its symbolic link names; mode the permissions
 * of the regular file there (0 when there is none). CB_ERR_FILE for a
 * directory, device, FIFO, socket, a link to a missing file, an unwritable
 * file; CB_ERR_INPUT for an empty or too long path. */
cb_status cb_output_target(const char *path, char *target, size_t n, mode_t *mode,
                           cb_error *err);

/* cb_file_open, the temporary file then closed (o->f NULL) for another
 * program to write by name (o->tmp); cb_file_commit renames it. */
cb_status cb_file_open_closed(cb_file *o, const char *path, cb_error *err);

/* Temporary files and the renderer child, for cb_output_cleanup: register
 * a path (returns its slot, -1 when the table is full), unregister a slot
 * (ignores -1); the pid of a running child (0: none). */
int cb_temp_register(const char *path);
void cb_temp_unregister(int slot);
void cb_output_child(long pid);

/* The signals a front-end handles with cb_output_cleanup (SIGINT, SIGTERM,
 * SIGHUP, SIGQUIT, SIGPIPE): blocked while a temporary file is made and
 * registered, and around the renderer's fork. */
void cb_output_signals(sigset_t *set);

/* Around making a temporary file or starting the renderer (with the
 * signals above held in the calling thread): enter returns 0 once
 * cb_output_cleanup has begun (make nothing: the process is ending), else
 * 1, and the cleanup waits for the thread to leave, its file registered. */
int cb_output_enter(void);
void cb_output_leave(void);

#endif
