/* camboost private: a small numeric CSV reader with named columns.
 *
 * A header row names the columns; the caller asks for columns by name, in
 * any order, other columns are ignored. Empty lines and lines starting with
 * '#' are skipped. A malformed row (non-numeric or missing required field,
 * non-finite value) is an error "FILE:LINE: ..." unless skip_bad is set,
 * in which case it is recorded in `bad` for the caller to report. */
#ifndef CAMBOOST_CSV_H
#define CAMBOOST_CSV_H

#include <stddef.h>

#include "camboost/status.h"

/* The largest CSV file a reader takes (cb_text_read_file's limit). */
#define CB_CSV_MAX_BYTES ((size_t)64 << 20) /* 64 MiB */

typedef struct cb_csv_column {
    const char *name;
    int required;    /* 1: must be present in the header and every row */
    double fallback; /* used when an optional column or field is absent */
} cb_csv_column;

typedef struct cb_csv_table {
    size_t nrows, ncols;
    double *data;     /* nrows x ncols, row-major, in the order asked */
    size_t *line;     /* source line of each row */
    size_t nbad;      /* rows skipped (skip_bad) */
    char (*bad)[256]; /* their messages, "FILE:LINE: ..." */
} cb_csv_table;

cb_status cb_csv_read_columns(const char *path, const cb_csv_column *cols,
                              size_t ncols, int skip_bad, cb_csv_table *out,
                              cb_error *err);
void cb_csv_table_free(cb_csv_table *t);

/* Two required columns into freshly allocated arrays (caller frees), with
 * the source line of each row when `line` is non-NULL. */
cb_status cb_csv_read_two(const char *path, const char *name_x,
                          const char *name_y, double **x, double **y,
                          size_t **line, size_t *n, cb_error *err);

#endif
