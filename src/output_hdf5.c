/* camboost: HDF5 output driven by the field tables (see camboost/hdf5.h).
 * Built with CAMBOOST_HAVE_HDF5 (CMake option CAMBOOST_HDF5) against the
 * HDF5 C library; without it every writer says so. HDF5's own error
 * printing is switched off around each call (the library never prints) and
 * its innermost message goes into the cb_error. The HDF5 library is not
 * thread-safe as Debian builds it: one thread at a time writes HDF5. */
#include "camboost/hdf5.h"

#include <stdlib.h>

#include "camboost/output.h"

#ifndef CAMBOOST_HAVE_HDF5

static cb_status without(cb_error *err)
{
    return cb_error_set(err, CB_ERR_INPUT,
                        "HDF5 output: this camboost was built without HDF5 (libhdf5-dev)");
}

int cb_hdf5_available(void) { return 0; }

cb_status cb_hdf5_create(const char *path, cb_hdf5 **out, cb_error *err)
{
    (void)path;
    if (out)
        *out = NULL;
    return without(err);
}

cb_status cb_hdf5_write_table(cb_hdf5 *h, const char *group, const cb_field_table *t,
                              const void *records, size_t n, const size_t *dims, int rank,
                              cb_error *err)
{
    (void)h, (void)group, (void)t, (void)records, (void)n, (void)dims, (void)rank;
    return without(err);
}

cb_status cb_hdf5_set_text(cb_hdf5 *h, const char *group, const char *key, const char *value,
                           cb_error *err)
{
    (void)h, (void)group, (void)key, (void)value;
    return without(err);
}

cb_status cb_hdf5_set_real(cb_hdf5 *h, const char *group, const char *key, double value,
                           cb_error *err)
{
    (void)h, (void)group, (void)key, (void)value;
    return without(err);
}

cb_status cb_hdf5_commit(cb_hdf5 *h, cb_error *err)
{
    (void)h;
    return without(err);
}

void cb_hdf5_abort(cb_hdf5 *h) { (void)h; }

cb_status cb_hdf5_write_file(const char *path, const char *group, const cb_field_table *t,
                             const void *records, size_t n, const size_t *dims, int rank,
                             cb_error *err)
{
    (void)path, (void)group, (void)t, (void)records, (void)n, (void)dims, (void)rank;
    return without(err);
}

#else /* CAMBOOST_HAVE_HDF5 */

#include <math.h>
#include <stdio.h>
#include <string.h>

#include <hdf5.h>

#include "output_impl.h"

struct cb_hdf5 {
    cb_file file; /* the temporary file HDF5 writes by name */
    hid_t fid;
};

int cb_hdf5_available(void) { return 1; }

/* ---- errors ------------------------------------------------------------------- */

typedef struct quiet {
    H5E_auto2_t fn;
    void *data;
} quiet;

static void quiet_on(quiet *q)
{
    H5Eget_auto2(H5E_DEFAULT, &q->fn, &q->data);
    H5Eset_auto2(H5E_DEFAULT, NULL, NULL);
}

static void quiet_off(const quiet *q)
{
    H5Eclear2(H5E_DEFAULT);
    H5Eset_auto2(H5E_DEFAULT, q->fn, q->data);
}

/* The innermost message of the HDF5 error stack (where the error was found). */
static herr_t first_desc(unsigned n, const H5E_error2_t *e, void *data)
{
    char *buf = data;
    if (n == 0 && e && e->desc)
        snprintf(buf, 200, "%s", e->desc);
    return 0;
}

static cb_status h5_fail(cb_error *err, const char *what, const char *name)
{
    char why[200] = "";
    H5Ewalk2(H5E_DEFAULT, H5E_WALK_UPWARD, first_desc, why);
    return cb_error_set(err, CB_ERR_FILE, "HDF5 output: cannot %s %s%s%s", what, name,
                        why[0] ? ": " : "", why);
}

/* ---- types and attributes ------------------------------------------------------- */

static hid_t text_type(void) /* variable-length UTF-8 string; caller closes */
{
    hid_t s = H5Tcopy(H5T_C_S1);
    if (s >= 0 && (H5Tset_size(s, H5T_VARIABLE) < 0 || H5Tset_cset(s, H5T_CSET_UTF8) < 0)) {
        H5Tclose(s);
        return -1;
    }
    return s;
}

static hid_t bool_type(void) /* enum FALSE = 0, TRUE = 1 of int8 (h5py: bool) */
{
    hid_t b = H5Tenum_create(H5T_NATIVE_SCHAR);
    signed char v0 = 0, v1 = 1;
    if (b >= 0 && (H5Tenum_insert(b, "FALSE", &v0) < 0 || H5Tenum_insert(b, "TRUE", &v1) < 0)) {
        H5Tclose(b);
        return -1;
    }
    return b;
}

/* A scalar attribute key = *value of type (replaced if it exists). */
static herr_t put_attr(hid_t loc, const char *key, hid_t type, const void *value)
{
    if (H5Aexists(loc, key) > 0 && H5Adelete(loc, key) < 0)
        return -1;
    hid_t sp = H5Screate(H5S_SCALAR);
    hid_t a = sp >= 0 ? H5Acreate2(loc, key, type, sp, H5P_DEFAULT, H5P_DEFAULT) : -1;
    herr_t rc = a >= 0 ? H5Awrite(a, type, value) : -1;
    if (a >= 0 && H5Aclose(a) < 0)
        rc = -1;
    if (sp >= 0)
        H5Sclose(sp);
    return rc;
}

static herr_t put_text(hid_t loc, const char *key, const char *value)
{
    hid_t s = text_type();
    const char *v = value ? value : "";
    herr_t rc = s >= 0 ? put_attr(loc, key, s, &v) : -1;
    if (s >= 0)
        H5Tclose(s);
    return rc;
}

static herr_t put_units(hid_t d, const char *units, const char *description)
{
    return put_text(d, "units", units) < 0 || put_text(d, "description", description) < 0 ? -1 : 0;
}

/* ---- datasets ------------------------------------------------------------------ */

/* The records' shape. */
typedef struct shape {
    int rank;
    hsize_t dims[CB_HDF5_RANK_MAX];
    size_t n;
} shape;

/* A dataset `name` of file type ftype holding n values of memory type mtype
 * at buf, chunked and compressed; fill (NULL: none) as its fill value. */
static hid_t make_dataset(hid_t g, const char *name, hid_t ftype, hid_t mtype, size_t elsize,
                          const shape *sh, const void *fill, const void *buf)
{
    hid_t sp = H5Screate_simple(sh->rank, sh->dims, NULL);
    hid_t dcpl = H5Pcreate(H5P_DATASET_CREATE);
    if (sp < 0 || dcpl < 0)
        goto fail;
    if (fill && H5Pset_fill_value(dcpl, mtype, fill) < 0)
        goto fail;
    if (sh->n > 0) {
        /* chunks of at most 256 KiB: the leading dimensions halved */
        hsize_t chunk[CB_HDF5_RANK_MAX];
        size_t bytes = elsize;
        for (int k = 0; k < sh->rank; k++) {
            chunk[k] = sh->dims[k];
            bytes *= (size_t)sh->dims[k];
        }
        for (int k = 0; k < sh->rank && bytes > 262144; k++)
            while (chunk[k] > 1 && bytes > 262144) {
                bytes = bytes / (size_t)chunk[k] * (size_t)((chunk[k] + 1) / 2);
                chunk[k] = (chunk[k] + 1) / 2;
            }
        if (H5Pset_chunk(dcpl, sh->rank, chunk) < 0)
            goto fail;
        unsigned cfg = 0;
        if (H5Zfilter_avail(H5Z_FILTER_DEFLATE) > 0 &&
            H5Zget_filter_info(H5Z_FILTER_DEFLATE, &cfg) >= 0 &&
            (cfg & H5Z_FILTER_CONFIG_ENCODE_ENABLED) &&
            (H5Pset_shuffle(dcpl) < 0 || H5Pset_deflate(dcpl, 4) < 0))
            goto fail;
    }
    hid_t d = H5Dcreate2(g, name, ftype, sp, H5P_DEFAULT, dcpl, H5P_DEFAULT);
    if (d >= 0 && sh->n > 0 && H5Dwrite(d, mtype, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf) < 0) {
        H5Dclose(d);
        d = -1;
    }
    H5Pclose(dcpl);
    H5Sclose(sp);
    return d;
fail:
    if (dcpl >= 0)
        H5Pclose(dcpl);
    if (sp >= 0)
        H5Sclose(sp);
    return -1;
}

/* Dataset + its units and description (+ _FillValue); closes it. */
static cb_status write_dataset(hid_t g, const char *name, hid_t ftype, hid_t mtype, size_t elsize,
                               const shape *sh, const void *fill, int fill_attr, const void *buf,
                               const char *units, const char *description, cb_error *err)
{
    hid_t d = make_dataset(g, name, ftype, mtype, elsize, sh, fill, buf);
    if (d < 0)
        return h5_fail(err, "write dataset", name);
    herr_t rc = put_units(d, units, description);
    if (rc >= 0 && fill_attr)
        rc = put_attr(d, "_FillValue", mtype, fill);
    if (H5Dclose(d) < 0)
        rc = -1;
    return rc < 0 ? h5_fail(err, "write the attributes of", name) : CB_OK;
}

/* ---- one group ------------------------------------------------------------------ */

typedef struct table_view {
    const cb_field_table *t;
    const char *base; /* record i at base + i * stride */
    size_t stride;
} table_view;

static const void *rec(const table_view *v, size_t i) { return v->base + i * v->stride; }

static int record_status(const table_view *v, size_t i)
{
    int st;
    memcpy(&st, (const char *)rec(v, i) + v->t->status_offset, sizeof st);
    return st;
}

static int is_status_text(const cb_field_table *t, const cb_field *f)
{
    return t->has_status && f->type == CB_FIELD_TEXT && strcmp(f->name, "status") == 0;
}

/* The status enum: the names of statuses 0, 1, ... (up to the first missing,
 * "unknown" or repeated name) and of any other status a record has. */
static cb_status write_status(hid_t g, const table_view *v, const shape *sh, cb_error *err)
{
    const cb_field_table *t = v->t;
    const cb_field *text = NULL;
    for (size_t k = 0; k < t->n; k++)
        if (strcmp(t->fields[k].name, "status") == 0)
            text = &t->fields[k];
    const char *dname = text && !is_status_text(t, text) ? "status_code" : "status";
    int *buf = malloc((sh->n ? sh->n : 1) * sizeof *buf);
    hid_t e = H5Tenum_create(H5T_NATIVE_INT);
    cb_status st = CB_OK;
    if (!buf || e < 0) {
        st = cb_error_set(err, CB_ERR_NOMEM, "HDF5 output: out of memory for %s", dname);
        goto done;
    }
    int members = 0;
    for (int s = 0; s < 32; s++) {
        const char *nm = t->status_name ? t->status_name(s) : NULL;
        if (!nm || !nm[0] || strcmp(nm, "unknown") == 0 || H5Tenum_valueof(e, nm, &(int){0}) >= 0)
            break;
        if (H5Tenum_insert(e, nm, &s) < 0) {
            st = h5_fail(err, "make the status type of", dname);
            goto done;
        }
        members = s + 1;
    }
    for (size_t i = 0; i < sh->n; i++) {
        int s = record_status(v, i);
        buf[i] = s;
        if (s >= 0 && s < members)
            continue;
        char nm[32], have[64];
        if (H5Tenum_nameof(e, &s, have, sizeof have) >= 0)
            continue; /* added already */
        snprintf(nm, sizeof nm, "status_%d", s);
        if (H5Tenum_insert(e, nm, &s) < 0) {
            st = h5_fail(err, "make the status type of", dname);
            goto done;
        }
    }
    H5Eclear2(H5E_DEFAULT);
    if (text) /* the "status" text is the status by name */
        for (size_t i = 0; i < sh->n && is_status_text(t, text); i++) {
            const char *nm = t->status_name ? t->status_name(buf[i]) : NULL;
            if (!nm || strcmp(nm, cb_field_text(t, text, rec(v, i))) != 0) {
                st = cb_error_set(err, CB_ERR_INPUT,
                                  "HDF5 output: table %s: record %zu: status text '%s' is not "
                                  "the name of its status %d", t->name, i,
                                  cb_field_text(t, text, rec(v, i)), buf[i]);
                goto done;
            }
        }
    st = write_dataset(g, dname, e, e, sizeof(int), sh, NULL, 0, buf, "",
                       text && is_status_text(t, text) ? text->description
                                                       : "status of the record (enum)",
                       err);
done:
    if (e >= 0)
        H5Tclose(e);
    free(buf);
    return st;
}

typedef struct types {
    hid_t text, boolean;
} types;

static cb_status write_fields(hid_t g, const table_view *v, const shape *sh, const types *ty,
                              cb_error *err);

/* One scalar field (and its _valid mask when a record may lack it). */
static cb_status write_field(hid_t g, const table_view *v, const cb_field *f, const shape *sh,
                             const types *ty, cb_error *err)
{
    const cb_field_table *t = v->t;
    const size_t n = sh->n, m = n ? n : 1;
    signed char *valid = malloc(m);
    void *buf = malloc(m * (f->type == CB_FIELD_REAL ? sizeof(double)
                            : f->type == CB_FIELD_TEXT ? sizeof(char *)
                                                       : sizeof(int)));
    cb_status st = CB_OK;
    if (!valid || !buf) {
        st = cb_error_set(err, CB_ERR_NOMEM, "HDF5 output: out of memory for %s", f->name);
        goto done;
    }
    int masked = t->has_status && f->when != 0;
    for (size_t i = 0; i < n; i++) {
        const void *r = rec(v, i);
        int has = cb_field_has_value(t, f, r);
        double x = has && f->type != CB_FIELD_TEXT ? cb_field_value(t, f, r) : 0.0;
        if (!isfinite(x))
            has = 0;
        valid[i] = (signed char)has;
        masked |= !has;
        switch (f->type) {
        case CB_FIELD_REAL:
            ((double *)buf)[i] = has ? x : CB_HDF5_FILL_REAL;
            break;
        case CB_FIELD_INT:
            ((int *)buf)[i] = has ? (int)x : CB_HDF5_FILL_INT;
            break;
        case CB_FIELD_BOOL:
            ((signed char *)buf)[i] = (signed char)(has && x != 0.0);
            break;
        default: /* TEXT */
            ((const char **)buf)[i] = has ? cb_field_text(t, f, r) : "";
            break;
        }
    }
    const double fill_real = CB_HDF5_FILL_REAL;
    const int fill_int = CB_HDF5_FILL_INT;
    const signed char fill_bool = 0;
    const char *fill_text = "";
    switch (f->type) {
    case CB_FIELD_REAL:
        st = write_dataset(g, f->name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, sizeof(double), sh,
                           &fill_real, 1, buf, f->unit, f->description, err);
        break;
    case CB_FIELD_INT:
        st = write_dataset(g, f->name, H5T_STD_I32LE, H5T_NATIVE_INT, sizeof(int), sh, &fill_int,
                           1, buf, f->unit, f->description, err);
        break;
    case CB_FIELD_BOOL:
        st = write_dataset(g, f->name, ty->boolean, ty->boolean, 1, sh, &fill_bool, 0, buf,
                           f->unit, f->description, err);
        break;
    default:
        st = write_dataset(g, f->name, ty->text, ty->text, 16, sh, &fill_text, 0, buf, f->unit,
                           f->description, err);
        break;
    }
    if (st == CB_OK && masked) {
        char name[256], desc[512];
        snprintf(name, sizeof name, "%s_valid", f->name);
        snprintf(desc, sizeof desc,
                 "TRUE where %s has a value; where it has none %s holds its fill value", f->name,
                 f->name);
        st = write_dataset(g, name, ty->boolean, ty->boolean, 1, sh, &fill_bool, 0, valid, "",
                           desc, err);
    }
done:
    free(valid);
    free(buf);
    return st;
}

/* An OBJECT field: a sub-group of its table. */
static cb_status write_object(hid_t g, const table_view *v, const cb_field *f, const shape *sh,
                              const types *ty, cb_error *err)
{
    hid_t sub = H5Gcreate2(g, f->name, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    if (sub < 0)
        return h5_fail(err, "create group", f->name);
    const table_view sv = {f->sub, v->base + f->offset, v->stride};
    cb_status st = put_text(sub, "table", f->sub->name) < 0 ||
                           put_text(sub, "description", f->description) < 0
                       ? h5_fail(err, "write the attributes of", f->name)
                       : write_fields(sub, &sv, sh, ty, err);
    if (H5Gclose(sub) < 0 && st == CB_OK)
        st = h5_fail(err, "close group", f->name);
    return st;
}

static cb_status write_fields(hid_t g, const table_view *v, const shape *sh, const types *ty,
                              cb_error *err)
{
    const cb_field_table *t = v->t;
    cb_status st = CB_OK;
    if (t->has_status)
        st = write_status(g, v, sh, err);
    for (size_t k = 0; st == CB_OK && k < t->n; k++) {
        const cb_field *f = &t->fields[k];
        if ((f->flags & CB_FIELD_NO_CSV) && (f->flags & CB_FIELD_NO_JSON))
            continue;
        if (f->type == CB_FIELD_ARRAY || is_status_text(t, f))
            continue;
        st = f->type == CB_FIELD_OBJECT ? write_object(g, v, f, sh, ty, err)
                                        : write_field(g, v, f, sh, ty, err);
    }
    return st;
}

/* ---- the file -------------------------------------------------------------------- */

cb_status cb_hdf5_create(const char *path, cb_hdf5 **out, cb_error *err)
{
    if (!out)
        return cb_error_set(err, CB_ERR_INPUT, "HDF5 output: no handle to fill");
    *out = NULL;
    cb_hdf5 *h = calloc(1, sizeof *h);
    if (!h)
        return cb_error_set(err, CB_ERR_NOMEM, "HDF5 output: out of memory");
    cb_status st = cb_file_open_closed(&h->file, path, err);
    if (st != CB_OK) {
        free(h);
        return st;
    }
    quiet q;
    quiet_on(&q);
    hid_t fapl = H5Pcreate(H5P_FILE_ACCESS);
    if (fapl >= 0 && H5Pset_fclose_degree(fapl, H5F_CLOSE_STRONG) >= 0)
        h->fid = H5Fcreate(h->file.tmp, H5F_ACC_TRUNC, H5P_DEFAULT, fapl);
    else
        h->fid = -1;
    if (h->fid < 0)
        st = h5_fail(err, "create", path);
    if (fapl >= 0)
        H5Pclose(fapl);
    quiet_off(&q);
    if (st != CB_OK) {
        cb_file_abort(&h->file);
        free(h);
        return st;
    }
    *out = h;
    return CB_OK;
}

static int valid_name(const char *s) { return s && s[0] && strlen(s) < 1024; }

cb_status cb_hdf5_write_table(cb_hdf5 *h, const char *group, const cb_field_table *t,
                              const void *records, size_t n, const size_t *dims, int rank,
                              cb_error *err)
{
    if (!h || !t || (!records && n > 0) || !valid_name(group) || strcmp(group, "/") == 0)
        return cb_error_set(err, CB_ERR_INPUT, "HDF5 output: no file, table, records or group");
    if (t->record_size == 0 && n > 1)
        return cb_error_set(err, CB_ERR_INPUT, "HDF5 output: table %s has no record size",
                            t->name);
    shape sh = {.rank = 1, .dims = {(hsize_t)n}, .n = n};
    if (rank != 0 || dims) {
        if (rank < 1 || rank > CB_HDF5_RANK_MAX || !dims)
            return cb_error_set(err, CB_ERR_INPUT,
                                "HDF5 output: %s: rank %d is not 1 to %d (or 0, 1-D)", group, rank,
                                CB_HDF5_RANK_MAX);
        size_t prod = 1;
        for (int k = 0; k < rank; k++) {
            prod *= dims[k];
            sh.dims[k] = (hsize_t)dims[k];
        }
        if (prod != n)
            return cb_error_set(err, CB_ERR_INPUT,
                                "HDF5 output: %s: shape of %zu values for %zu records", group,
                                prod, n);
        sh.rank = rank;
    }
    quiet q;
    quiet_on(&q);
    cb_status st = CB_OK;
    hid_t lcpl = -1, g = -1;
    types ty = {text_type(), bool_type()};
    if (ty.text < 0 || ty.boolean < 0) {
        st = h5_fail(err, "make the types for", group);
        goto done;
    }
    if (H5Lexists(h->fid, group, H5P_DEFAULT) > 0) {
        st = cb_error_set(err, CB_ERR_INPUT, "HDF5 output: group %s exists already", group);
        goto done;
    }
    H5Eclear2(H5E_DEFAULT);
    lcpl = H5Pcreate(H5P_LINK_CREATE);
    if (lcpl < 0 || H5Pset_create_intermediate_group(lcpl, 1) < 0 ||
        (g = H5Gcreate2(h->fid, group, lcpl, H5P_DEFAULT, H5P_DEFAULT)) < 0) {
        st = h5_fail(err, "create group", group);
        goto done;
    }
    unsigned long long nrec = n;
    if (put_text(g, "table", t->name) < 0 || put_text(g, "description", t->description) < 0 ||
        put_attr(g, "records", H5T_NATIVE_ULLONG, &nrec) < 0) {
        st = h5_fail(err, "write the attributes of", group);
        goto done;
    }
    const table_view v = {t, records, t->record_size};
    st = write_fields(g, &v, &sh, &ty, err);
done:
    if (g >= 0 && H5Gclose(g) < 0 && st == CB_OK)
        st = h5_fail(err, "close group", group);
    if (lcpl >= 0)
        H5Pclose(lcpl);
    if (ty.text >= 0)
        H5Tclose(ty.text);
    if (ty.boolean >= 0)
        H5Tclose(ty.boolean);
    quiet_off(&q);
    return st;
}

/* The group `group`, opened or made. */
static hid_t open_group(hid_t fid, const char *group)
{
    if (strcmp(group, "/") == 0 || H5Lexists(fid, group, H5P_DEFAULT) > 0)
        return H5Gopen2(fid, group, H5P_DEFAULT);
    H5Eclear2(H5E_DEFAULT);
    hid_t lcpl = H5Pcreate(H5P_LINK_CREATE);
    hid_t g = -1;
    if (lcpl >= 0 && H5Pset_create_intermediate_group(lcpl, 1) >= 0)
        g = H5Gcreate2(fid, group, lcpl, H5P_DEFAULT, H5P_DEFAULT);
    if (lcpl >= 0)
        H5Pclose(lcpl);
    return g;
}

static cb_status set_attr(cb_hdf5 *h, const char *group, const char *key, const char *text,
                          const double *real, cb_error *err)
{
    if (!h || !valid_name(group) || !valid_name(key))
        return cb_error_set(err, CB_ERR_INPUT, "HDF5 output: no file, group or attribute name");
    if (real && !isfinite(*real))
        return cb_error_set_param(err, CB_ERR_NUMERIC, key,
                                  "HDF5 output: attribute %s is not finite", key);
    quiet q;
    quiet_on(&q);
    cb_status st = CB_OK;
    hid_t g = open_group(h->fid, group);
    if (g < 0)
        st = h5_fail(err, "open group", group);
    else if ((real ? put_attr(g, key, H5T_NATIVE_DOUBLE, real) : put_text(g, key, text)) < 0)
        st = h5_fail(err, "write attribute", key);
    if (g >= 0 && H5Gclose(g) < 0 && st == CB_OK)
        st = h5_fail(err, "close group", group);
    quiet_off(&q);
    return st;
}

cb_status cb_hdf5_set_text(cb_hdf5 *h, const char *group, const char *key, const char *value,
                           cb_error *err)
{
    return set_attr(h, group, key, value ? value : "", NULL, err);
}

cb_status cb_hdf5_set_real(cb_hdf5 *h, const char *group, const char *key, double value,
                           cb_error *err)
{
    return set_attr(h, group, key, NULL, &value, err);
}

cb_status cb_hdf5_commit(cb_hdf5 *h, cb_error *err)
{
    if (!h)
        return cb_error_set(err, CB_ERR_INPUT, "HDF5 output: no file");
    quiet q;
    quiet_on(&q);
    cb_status st = CB_OK;
    if (H5Fclose(h->fid) < 0)
        st = h5_fail(err, "write", h->file.path);
    quiet_off(&q);
    if (st == CB_OK)
        st = cb_file_commit(&h->file, err);
    else
        cb_file_abort(&h->file);
    free(h);
    return st;
}

void cb_hdf5_abort(cb_hdf5 *h)
{
    if (!h)
        return;
    quiet q;
    quiet_on(&q);
    H5Fclose(h->fid);
    quiet_off(&q);
    cb_file_abort(&h->file);
    free(h);
}

cb_status cb_hdf5_write_file(const char *path, const char *group, const cb_field_table *t,
                             const void *records, size_t n, const size_t *dims, int rank,
                             cb_error *err)
{
    cb_hdf5 *h = NULL;
    cb_status st = cb_hdf5_create(path, &h, err);
    if (st != CB_OK)
        return st;
    if ((st = cb_hdf5_write_table(h, group, t, records, n, dims, rank, err)) != CB_OK) {
        cb_hdf5_abort(h);
        return st;
    }
    return cb_hdf5_commit(h, err);
}

#endif /* CAMBOOST_HAVE_HDF5 */
