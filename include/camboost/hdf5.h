/* camboost: HDF5 output, driven by the field tables (camboost/fields.h), for
 * large studies (maps, sweeps) beside their CSV files.
 *
 * An HDF5 file is written like every other output (camboost/output.h,
 * "Files"): to a temporary name beside the target, renamed over it on
 * commit, so that the file is complete or absent. One call of
 * cb_hdf5_write_table writes n records of one field table as one group:
 *
 *   GROUP/            attributes: table (the table's name), description,
 *                     records (n)
 *     FIELD           one dataset per field the CSV or the JSON carries, of
 *                     the records' shape (1-D of n, or the dims given);
 *                     attributes: units (the field's printable unit, "" when
 *                     dimensionless) and description. Values in the units
 *                     of the CSV (the field's scale and shift applied):
 *                       REAL  64-bit IEEE float
 *                       INT   32-bit signed integer
 *                       BOOL  enum of 8-bit integers FALSE = 0, TRUE = 1
 *                       TEXT  variable-length UTF-8 strings
 *     FIELD_valid     for a field that may have no value in a record (its
 *                     `when` leaves out a status, or a record lacks it): an
 *                     enum FALSE/TRUE, TRUE where FIELD has a value. Where it
 *                     has none FIELD holds the fill value, which is also its
 *                     attribute _FillValue (the netCDF convention):
 *                     CB_HDF5_FILL_REAL, CB_HDF5_FILL_INT, FALSE, "".
 *                     No NaN or infinity is ever stored.
 *     status          for a table with a status: the records' statuses as an
 *                     enum of 32-bit integers whose members are the status
 *                     names (ok = 0, counterproductive = 1, ...). The table's
 *                     TEXT field "status" (the same status by name) is this
 *                     dataset.
 *     OBJECT/         an OBJECT field: a sub-group, laid out the same way
 *
 * ARRAY fields (a variable number of sub-records per record) are left out,
 * as in CSV. Datasets are chunked and compressed (shuffle + deflate) where
 * the HDF5 library has deflate.
 *
 * Built without HDF5 (CMake option CAMBOOST_HDF5 off, no libhdf5-dev),
 * cb_hdf5_available() is 0 and cb_hdf5_create fails with CB_ERR_INPUT. */
#ifndef CAMBOOST_HDF5_H
#define CAMBOOST_HDF5_H

#include "camboost/export.h"

#include <stddef.h>

#include "camboost/fields.h"
#include "camboost/status.h"

CB_BEGIN_DECLS

/* Fill values where a field has no value (see above). */
#define CB_HDF5_FILL_REAL 9.969209968386869e36 /* netCDF's default for doubles */
#define CB_HDF5_FILL_INT (-2147483647)          /* netCDF's default for ints */

/* Largest rank of the records' shape. */
#define CB_HDF5_RANK_MAX 8

/* 1 if this library was built with HDF5 output. */
int cb_hdf5_available(void);

/* An HDF5 file being written (opaque). */
typedef struct cb_hdf5 cb_hdf5;

/* Create the file for path (its temporary file, see above) into *out.
 * CB_ERR_FILE naming path and why; CB_ERR_INPUT without HDF5. */
cb_status cb_hdf5_create(const char *path, cb_hdf5 **out, cb_error *err);

/* Write n records of table t, spaced by t->record_size, as the group
 * `group` ("map", or a path "sweep/case_1": missing parents are made; the
 * group must not exist yet). dims[0..rank-1]: the records' shape, C order
 * (the last index varies fastest along the records), product n; rank 0
 * (dims NULL): 1-D of n. CB_ERR_INPUT for a bad argument, a shape that
 * does not multiply to n, an existing group, a table whose "status" text is
 * not its status name; CB_ERR_FILE when HDF5 fails; CB_ERR_NOMEM. */
cb_status cb_hdf5_write_table(cb_hdf5 *h, const char *group, const cb_field_table *t,
                              const void *records, size_t n, const size_t *dims, int rank,
                              cb_error *err);

/* A text or real attribute `key` of group `group` (made if missing; "/" the
 * file's root), e.g. the design's name or the study's conditions, the unit
 * in the key ("p3_bar") as in the field names. A non-finite value is
 * refused (CB_ERR_NUMERIC). */
cb_status cb_hdf5_set_text(cb_hdf5 *h, const char *group, const char *key, const char *value,
                           cb_error *err);
cb_status cb_hdf5_set_real(cb_hdf5 *h, const char *group, const char *key, double value,
                           cb_error *err);

/* Close the file and rename it over path; frees h (also on failure, when
 * the temporary file is removed). CB_ERR_FILE naming path and why. */
cb_status cb_hdf5_commit(cb_hdf5 *h, cb_error *err);

/* Close and remove the temporary file; frees h (NULL is ignored). */
void cb_hdf5_abort(cb_hdf5 *h);

/* The whole file in one call: create path, write the table as `group`,
 * commit. */
cb_status cb_hdf5_write_file(const char *path, const char *group, const cb_field_table *t,
                             const void *records, size_t n, const size_t *dims, int rank,
                             cb_error *err);

CB_END_DECLS

#endif
