/* camboost private: study files (the settings of sweep, optimize, ...).
 *
 * One INI file read by the one reader (src/ini.h), its sections dispatched
 * to the study's readers: a section with fixed keys is applied through
 * parameter rows of the study's own (cb_param_def rows of target
 * CB_TARGET_STUDY, the engine of src/params.h: the same units, ranges and
 * messages as a design file); a section with free keys (design keys to
 * vary, say) goes to a handler. A section no reader takes is refused with
 * the sections the file may hold and a "did you mean". */
#ifndef CAMBOOST_STUDY_FILE_H
#define CAMBOOST_STUDY_FILE_H

#include <stddef.h>

#include "camboost/duty.h"
#include "camboost/status.h"
#include "ini.h"
#include "params.h"

/* An item handler; dir is the file's directory (relative paths). */
typedef cb_status (*cb_study_handler)(void *user, const cb_ini_item *it, const char *dir,
                                      cb_error *err);

typedef struct cb_study_section {
    const char *name; /* "sweep"; NULL: any other section, skipped */
    int prefix;       /* 1: also [name-SUFFIX], each a record of its own */
    /* fixed keys: rows[0..nrows-1] applied to base (set by `handler` on a
     * header, for prefix sections, when each has its own record) ... */
    const cb_param_def *rows;
    size_t nrows;
    void *base;
    /* ... and/or a handler that sees every item (headers: key == NULL);
     * with rows, it is called for the headers only and may set base. */
    cb_study_handler handler;
    void *user;
} cb_study_section;

/* Read the study file at path. Every section must be one of secs (or is
 * refused); a section listed may appear once (the reader refuses a repeat),
 * a prefix section once per suffix. */
cb_status cb_study_file_read(const char *path, cb_study_section *secs, size_t n,
                             cb_error *err);

/* ---- the duty points of a study file ([duty], [duty-NAME]; camboost/duty.h) */
typedef struct cb_duty_reader {
    cb_duty duty;
    int line[CB_DUTY_MAX];      /* header line of each point */
    unsigned seen[CB_DUTY_MAX]; /* keys given, bit per row */
} cb_duty_reader;

/* The section entry reading duty points into *r (zero it first). */
cb_study_section cb_duty_section(cb_duty_reader *r);

/* After the read: when the file had duty points (r->duty.n > 0), check the
 * required keys and the duty, and copy it to *out; when it had none, *out is
 * left as it is (the caller's default). */
cb_status cb_duty_reader_finish(const cb_duty_reader *r, const char *path, cb_duty *out,
                                cb_error *err);

/* The row of `key` among rows, or NULL with CB_ERR_UNKNOWN_KEY "unknown key
 * 'k' in [section]: did you mean 'x'? (keys: ...)". */
const cb_param_def *cb_study_row_find(const cb_param_def *rows, size_t nrows,
                                      const char *section, const char *key, cb_error *err);

/* The directory part of path into dir ("" for none). */
cb_status cb_study_dir_of(const char *path, char *dir, size_t n, cb_error *err);

#endif
