/* camboost: tests of the HDF5 writer (src/output_hdf5.c, camboost/hdf5.h).
 *
 * The HDF5 file is another view of the same field table as the CSV: a map
 * written by cb_map_write with o.hdf5 is read back here with the HDF5 C API
 * (no h5dump needed) and every numeric column must equal map.csv's to the
 * precision of the CSV's own format (half a unit of its last printed digit),
 * the statuses and regions must be those of the map, and the units and
 * descriptions those of the field table. Where a field has no value at a
 * record's status (the point table's SOLVED-only fields at an inoperable
 * point) the file holds the documented fill value, a _valid mask says so
 * and the CSV is empty there; no NaN or infinity is ever stored. Bad
 * arguments are refused and leave no file. Built without HDF5, the writer
 * says so and writes nothing. */
#include "camboost/hdf5.h"

#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cmocka.h>

#include "camboost/camboost.h"
#include "camboost/output.h"
#include "camboost/study.h"
#include "camboost/sweep.h"
#include "camboost/units.h"
#include "csv.h"
#include "fields_impl.h"

static char tmpdir[256];

static int setup(void **state)
{
    (void)state;
    cb_library_init();
    snprintf(tmpdir, sizeof tmpdir, "%s/test_hdf5_%ld", CB_BINARY_DIR, (long)getpid());
    cb_error err;
    return cb_mkdir(tmpdir, &err) == CB_OK ? 0 : -1;
}

static int teardown(void **state)
{
    (void)state;
    char cmd[600];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", tmpdir);
    return system(cmd) == 0 ? 0 : -1;
}

static int exists(const char *path)
{
    struct stat st;
    return stat(path, &st) == 0;
}

#ifndef CAMBOOST_HAVE_HDF5

/* Built without HDF5: the writer says so (CB_ERR_INPUT) and writes nothing;
 * cb_map_write refuses o.hdf5 before writing any file. */
static void test_without_hdf5(void **state)
{
    (void)state;
    assert_int_equal(cb_hdf5_available(), 0);
    char path[400];
    snprintf(path, sizeof path, "%s/none.h5", tmpdir);
    cb_hdf5 *h = (cb_hdf5 *)&h;
    cb_error err;
    assert_int_equal(cb_hdf5_create(path, &h, &err), CB_ERR_INPUT);
    assert_null(h);
    assert_non_null(strstr(err.message, "without HDF5"));
    assert_false(exists(path));
}

int main(void)
{
    const struct CMUnitTest tests[] = {cmocka_unit_test(test_without_hdf5)};
    return cmocka_run_group_tests(tests, setup, teardown);
}

#else

#include <hdf5.h>

/* ---- reading back ------------------------------------------------------------- */

/* Dataset name of group g as doubles (converted by HDF5), its element count
 * in *n (and dims when given). Caller frees. */
static double *read_doubles(hid_t g, const char *name, size_t *n, hsize_t *dims, int *rank)
{
    hid_t d = H5Dopen2(g, name, H5P_DEFAULT);
    if (d < 0)
        fail_msg("no dataset %s", name);
    hid_t sp = H5Dget_space(d);
    hsize_t dd[8];
    const int r = H5Sget_simple_extent_dims(sp, dd, NULL);
    size_t count = 1;
    for (int k = 0; k < r; k++)
        count *= (size_t)dd[k];
    double *v = malloc((count ? count : 1) * sizeof *v);
    assert_non_null(v);
    assert_true(H5Dread(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v) >= 0);
    if (dims)
        memcpy(dims, dd, (size_t)r * sizeof dd[0]);
    if (rank)
        *rank = r;
    *n = count;
    H5Sclose(sp);
    H5Dclose(d);
    return v;
}

/* A variable-length string attribute of object name in g (caller frees). */
static char *read_attr_text(hid_t g, const char *obj, const char *key)
{
    hid_t a = H5Aopen_by_name(g, obj, key, H5P_DEFAULT, H5P_DEFAULT);
    if (a < 0)
        fail_msg("no attribute %s of %s", key, obj);
    hid_t s = H5Tcopy(H5T_C_S1);
    H5Tset_size(s, H5T_VARIABLE);
    H5Tset_cset(s, H5T_CSET_UTF8);
    char *v = NULL;
    assert_true(H5Aread(a, s, &v) >= 0);
    char *copy = strdup(v ? v : "");
    H5free_memory(v);
    H5Tclose(s);
    H5Aclose(a);
    return copy;
}

static double read_attr_real(hid_t g, const char *obj, const char *key)
{
    hid_t a = H5Aopen_by_name(g, obj, key, H5P_DEFAULT, H5P_DEFAULT);
    if (a < 0)
        fail_msg("no attribute %s of %s", key, obj);
    double v = NAN;
    assert_true(H5Aread(a, H5T_NATIVE_DOUBLE, &v) >= 0);
    H5Aclose(a);
    return v;
}

/* n variable-length strings of dataset name (caller frees each and the array). */
static char **read_texts(hid_t g, const char *name, size_t n)
{
    hid_t d = H5Dopen2(g, name, H5P_DEFAULT);
    if (d < 0)
        fail_msg("no dataset %s", name);
    hid_t s = H5Tcopy(H5T_C_S1);
    H5Tset_size(s, H5T_VARIABLE);
    H5Tset_cset(s, H5T_CSET_UTF8);
    char **v = calloc(n ? n : 1, sizeof *v);
    assert_non_null(v);
    assert_true(H5Dread(d, s, H5S_ALL, H5S_ALL, H5P_DEFAULT, v) >= 0);
    for (size_t i = 0; i < n; i++) {
        char *c = strdup(v[i] ? v[i] : "");
        H5free_memory(v[i]);
        v[i] = c;
    }
    H5Tclose(s);
    H5Dclose(d);
    return v;
}

static void free_texts(char **v, size_t n)
{
    for (size_t i = 0; i < n; i++)
        free(v[i]);
    free(v);
}

/* The status enum dataset: its values and the name of each. */
static int *read_status(hid_t g, size_t n, char names[][32])
{
    hid_t d = H5Dopen2(g, "status", H5P_DEFAULT);
    assert_true(d >= 0);
    hid_t ft = H5Dget_type(d);
    assert_int_equal(H5Tget_class(ft), H5T_ENUM);
    int *v = malloc((n ? n : 1) * sizeof *v);
    assert_non_null(v);
    hid_t mt = H5Tget_native_type(ft, H5T_DIR_ASCEND);
    assert_true(H5Dread(d, mt, H5S_ALL, H5S_ALL, H5P_DEFAULT, v) >= 0);
    for (size_t i = 0; i < n; i++)
        assert_true(H5Tenum_nameof(mt, &v[i], names[i], 32) >= 0);
    H5Tclose(mt);
    H5Tclose(ft);
    H5Dclose(d);
    return v;
}

/* Decimals printed by a format such as "%.4f" (-1 for %g or none). */
static int decimals(const char *fmt)
{
    const char *dot = fmt ? strchr(fmt, '.') : NULL;
    if (!dot || fmt[strlen(fmt) - 1] != 'f')
        return -1;
    return atoi(dot + 1);
}

/* Every double in the file is finite (H5Ovisit over the datasets). */
static herr_t check_finite(hid_t o, const char *name, const H5O_info_t *info, void *data)
{
    (void)data;
    if (info->type != H5O_TYPE_DATASET)
        return 0;
    hid_t d = H5Dopen2(o, name, H5P_DEFAULT);
    hid_t t = H5Dget_type(d);
    if (H5Tget_class(t) == H5T_FLOAT) {
        size_t n;
        double *v = read_doubles(o, name, &n, NULL, NULL);
        for (size_t i = 0; i < n; i++)
            if (!isfinite(v[i]))
                fail_msg("%s[%zu] is not finite", name, i);
        free(v);
    }
    H5Tclose(t);
    H5Dclose(d);
    return 0;
}

static void assert_all_finite(hid_t f)
{
    assert_true(H5Ovisit(f, H5_INDEX_NAME, H5_ITER_NATIVE, check_finite, NULL) >= 0);
}

/* ---- a map against its CSV ------------------------------------------------------- */

/* A 5 x 4 map over the reference design reaching into the inoperable corner
 * (high Q1 at low p1, fig. 16), written with HDF5: every REAL column of the
 * "map" table in map.h5 equals map.csv's to the CSV's printed precision, the
 * datasets are n_q1 x n_p1 with p1 along the last index, the status enum
 * and the regions are the map's, the attributes carry the units, the
 * descriptions and the conditions. */
static void test_map_against_csv(void **state)
{
    (void)state;
    cb_design d;
    cb_design_reference(&d);
    cb_model *m = NULL;
    cb_error err;
    assert_int_equal(cb_model_create(&d, 2.0 * M_PI / 180.0, &m, &err), CB_OK);
    cb_map_settings s;
    cb_map_settings_default(&s);
    s.p1 = (cb_grid){60.0 * CB_BAR, 300.0 * CB_BAR, 5};
    s.q1 = (cb_grid){5.0 * CB_LPM, 80.0 * CB_LPM, 4};
    s.threads = 1;
    cb_map map;
    assert_int_equal(cb_map_run(m, &s, &map, &err), CB_OK);
    assert_true(map.status_count[CB_POINT_INOPERABLE] > 0); /* statuses to tell apart */
    assert_true(map.status_count[CB_POINT_OK] > 0);

    char dir[400], csv[500], h5[500];
    snprintf(dir, sizeof dir, "%s/map", tmpdir);
    cb_write_options o;
    cb_write_options_default(&o);
    o.plots = 0;
    o.hdf5 = 1;
    cb_write_report rep;
    if (cb_map_write(&map, m, dir, &o, &rep, &err) != CB_OK)
        fail_msg("cb_map_write: %s", err.message);
    int listed = 0;
    for (size_t k = 0; k < rep.nfiles; k++)
        listed |= strcmp(rep.files[k], "map.h5") == 0;
    assert_true(listed);
    snprintf(csv, sizeof csv, "%s/map.csv", dir);
    snprintf(h5, sizeof h5, "%s/map.h5", dir);

    const size_t total = (size_t)map.n_p1 * (size_t)map.n_q1;
    hid_t f = H5Fopen(h5, H5F_ACC_RDONLY, H5P_DEFAULT);
    assert_true(f >= 0);
    hid_t g = H5Gopen2(f, "map", H5P_DEFAULT);
    assert_true(g >= 0);

    /* the group's attributes: the table, the design and the conditions */
    char *tname = read_attr_text(g, ".", "table");
    assert_string_equal(tname, "map");
    free(tname);
    char *design = read_attr_text(g, ".", "design");
    assert_string_equal(design, d.name);
    free(design);
    assert_true(fabs(read_attr_real(g, ".", "p3_bar") - 20.0) < 1e-9);
    assert_true(fabs(read_attr_real(g, ".", "temp_c") - 50.0) < 1e-9);

    size_t ncols = 0;
    for (size_t i = 0; i < cb_map_fields.n; i++)
        ncols += cb_map_fields.fields[i].type == CB_FIELD_REAL;
    cb_csv_column *cols = calloc(ncols, sizeof *cols);
    const cb_field **fields = calloc(ncols, sizeof *fields);
    assert_non_null(cols);
    assert_non_null(fields);
    size_t c = 0;
    for (size_t i = 0; i < cb_map_fields.n; i++)
        if (cb_map_fields.fields[i].type == CB_FIELD_REAL) {
            fields[c] = &cb_map_fields.fields[i];
            cols[c++] = (cb_csv_column){fields[c - 1]->name, 1, 0.0};
        }
    cb_csv_table t;
    if (cb_csv_read_columns(csv, cols, ncols, 0, &t, &err) != CB_OK)
        fail_msg("%s", err.message);
    assert_int_equal(t.nrows, total);

    for (size_t k = 0; k < ncols; k++) {
        size_t n;
        hsize_t dims[8];
        int rank;
        double *v = read_doubles(g, fields[k]->name, &n, dims, &rank);
        assert_int_equal(rank, 2);
        assert_int_equal(dims[0], (hsize_t)map.n_q1);
        assert_int_equal(dims[1], (hsize_t)map.n_p1);
        assert_int_equal(n, total);
        const int dec = decimals(fields[k]->format);
        for (size_t i = 0; i < total; i++) {
            const double want = t.data[i * ncols + k];
            /* half a unit of the CSV's last digit, or 10 significant digits */
            const double tol = dec >= 0 ? 0.5 * pow(10.0, -dec) * (1.0 + 1e-9)
                                        : 5e-10 * fabs(want) + 1e-300;
            if (fabs(v[i] - want) > tol)
                fail_msg("%s[%zu] = %.17g in map.h5, %.17g in map.csv", fields[k]->name, i, v[i],
                         want);
        }
        char *units = read_attr_text(g, fields[k]->name, "units");
        char *desc = read_attr_text(g, fields[k]->name, "description");
        assert_string_equal(units, fields[k]->unit);
        assert_string_equal(desc, fields[k]->description);
        free(units);
        free(desc);
        free(v);
    }
    /* p1 along the last index, Q1 along the first: the grid itself */
    size_t n;
    double *p1 = read_doubles(g, "p1_bar", &n, NULL, NULL);
    double *q1 = read_doubles(g, "q1_lpm", &n, NULL, NULL);
    for (int j = 0; j < map.n_q1; j++)
        for (int i = 0; i < map.n_p1; i++) {
            assert_true(fabs(p1[j * map.n_p1 + i] - map.p1[i] / CB_BAR) < 1e-9);
            assert_true(fabs(q1[j * map.n_p1 + i] - map.q1[j] / CB_LPM) < 1e-9);
        }
    free(p1);
    free(q1);

    /* statuses: an enum named like the CSV's status column; regions as text */
    char (*names)[32] = calloc(total, sizeof *names);
    int *st = read_status(g, total, names);
    char **region = read_texts(g, "region", total);
    for (size_t i = 0; i < total; i++) {
        assert_int_equal(st[i], map.points[i].status);
        assert_string_equal(names[i], cb_point_status_name(map.points[i].status));
        assert_string_equal(region[i], cb_region_name(cb_point_region(&map.points[i])));
    }
    /* every value has a meaning in a map row: no masks */
    assert_true(H5Lexists(g, "efficiency_valid", H5P_DEFAULT) == 0);
    assert_all_finite(f);

    free_texts(region, total);
    free(st);
    free(names);
    H5Gclose(g);
    H5Fclose(f);
    cb_csv_table_free(&t);
    free(cols);
    free(fields);
    cb_map_free(&map);
    cb_model_free(m);
}

/* ---- fill values and masks ------------------------------------------------------- */

/* Two points of the "point" table, one ok and one inoperable (Q1 far above
 * what a low p1 drives): a field the table gives only at solved statuses
 * (pressure_ratio, liftoff_steps) holds its value at the ok point and the
 * fill value at the inoperable one, with its _valid mask TRUE / FALSE and
 * the CSV's cell empty there; a field with a value at every status
 * (p2_bar) has no mask. The text "reason", left out of CSV but in JSON, is
 * in the file. */
static void test_point_masks(void **state)
{
    (void)state;
    cb_design d;
    cb_design_reference(&d);
    cb_model *m = NULL;
    cb_error err;
    assert_int_equal(cb_model_create(&d, 2.0 * M_PI / 180.0, &m, &err), CB_OK);
    cb_point pts[2];
    cb_conditions c;
    cb_conditions_default(&c);
    c.p1 = 200.0 * CB_BAR;
    c.q1 = 20.0 * CB_LPM;
    assert_int_equal(cb_point_solve(m, &c, &pts[0], NULL, &err), CB_OK);
    c.p1 = 40.0 * CB_BAR;
    c.q1 = 120.0 * CB_LPM;
    assert_int_equal(cb_point_solve(m, &c, &pts[1], NULL, &err), CB_OK);
    assert_int_equal(pts[0].status, CB_POINT_OK);
    assert_int_equal(pts[1].status, CB_POINT_INOPERABLE);

    char path[400], csvpath[400];
    snprintf(path, sizeof path, "%s/points.h5", tmpdir);
    snprintf(csvpath, sizeof csvpath, "%s/points.csv", tmpdir);
    if (cb_hdf5_write_file(path, "points", &cb_point_fields, pts, 2, NULL, 0, &err) != CB_OK)
        fail_msg("%s", err.message);
    FILE *cf = fopen(csvpath, "w");
    assert_non_null(cf);
    assert_int_equal(cb_csv_write(cf, &cb_point_fields, pts, 2, &err), CB_OK);
    fclose(cf);

    /* the CSV: empty where the field has no value (read as the fallback) */
    const cb_csv_column cols[] = {{"pressure_ratio", 0, -1.0}, {"liftoff_steps", 0, -1.0},
                                  {"p2_bar", 1, 0.0}};
    cb_csv_table t;
    assert_int_equal(cb_csv_read_columns(csvpath, cols, 3, 0, &t, &err), CB_OK);
    assert_int_equal(t.nrows, 2);
    assert_true(t.data[0 * 3 + 0] > 1.0);   /* a booster at the ok point */
    assert_true(t.data[1 * 3 + 0] == -1.0); /* empty at the inoperable one */
    assert_true(t.data[1 * 3 + 1] == -1.0);

    hid_t f = H5Fopen(path, H5F_ACC_RDONLY, H5P_DEFAULT);
    assert_true(f >= 0);
    hid_t g = H5Gopen2(f, "points", H5P_DEFAULT);
    assert_true(g >= 0);
    size_t n;
    double *ratio = read_doubles(g, "pressure_ratio", &n, NULL, NULL);
    double *lift = read_doubles(g, "liftoff_steps", &n, NULL, NULL);
    double *rvalid = read_doubles(g, "pressure_ratio_valid", &n, NULL, NULL);
    double *lvalid = read_doubles(g, "liftoff_steps_valid", &n, NULL, NULL);
    double *p2 = read_doubles(g, "p2_bar", &n, NULL, NULL);
    assert_int_equal(n, 2);
    assert_true(fabs(ratio[0] - t.data[0]) <= 0.5e-6 * (1 + 1e-9));
    assert_true(ratio[1] == CB_HDF5_FILL_REAL);
    assert_true(lift[0] == t.data[1]);
    assert_true(lift[1] == (double)CB_HDF5_FILL_INT);
    assert_true(rvalid[0] == 1.0 && rvalid[1] == 0.0);
    assert_true(lvalid[0] == 1.0 && lvalid[1] == 0.0);
    assert_true(fabs(p2[1] - t.data[1 * 3 + 2]) <= 0.5e-4 * (1 + 1e-9));
    assert_true(H5Lexists(g, "p2_bar_valid", H5P_DEFAULT) == 0);
    assert_true(read_attr_real(g, "pressure_ratio", "_FillValue") == CB_HDF5_FILL_REAL);
    char **reason = read_texts(g, "reason", 2);
    assert_string_equal(reason[0], pts[0].reason);
    assert_string_equal(reason[1], pts[1].reason);
    assert_true(strlen(reason[1]) > 0); /* an inoperable point says why */
    free_texts(reason, 2);
    char *units = read_attr_text(g, "temp_c", "units");
    assert_string_equal(units, "°C");
    free(units);
    assert_all_finite(f);
    free(ratio), free(lift), free(rvalid), free(lvalid), free(p2);
    H5Gclose(g);
    H5Fclose(f);
    cb_csv_table_free(&t);
    cb_model_free(m);
}

/* ---- nested tables, booleans, several groups ---------------------------------------- */

typedef struct inner {
    double length; /* m */
    int count;
} inner;

typedef struct outer {
    int status; /* 0 "good", 1 "bad" */
    int flag;
    double value;
    inner in;
} outer;

static const char *outer_status_name(int s) { return s == 0 ? "good" : s == 1 ? "bad" : NULL; }

static const cb_field inner_fields[] = {
    CB_F_REAL(inner, length, "length_mm", "mm", CB_MM, "%.3f", 0u, "a length"),
    CB_F_INT(inner, count, "count", 0u, "a count"),
};
static const cb_field_table inner_table = {.name = "inner", .description = "inside",
                                           .fields = inner_fields,
                                           .n = CB_F_COUNT(inner_fields),
                                           .record_size = sizeof(inner)};
static const cb_field outer_fields[] = {
    {.name = "flag", .unit = "", .description = "a flag", .type = CB_FIELD_BOOL,
     .offset = offsetof(outer, flag)},
    CB_F_REAL(outer, value, "value_bar", "bar", CB_BAR, "%.2f", CB_WHEN(0), "only when good"),
    {.name = "in", .unit = "", .description = "the inner record", .type = CB_FIELD_OBJECT,
     .offset = offsetof(outer, in), .sub = &inner_table},
};
static const cb_field_table outer_table = {.name = "outer", .description = "outside",
                                           .fields = outer_fields,
                                           .n = CB_F_COUNT(outer_fields),
                                           .record_size = sizeof(outer), .has_status = 1,
                                           .status_offset = offsetof(outer, status),
                                           .status_name = outer_status_name};

/* A table with a BOOL, an OBJECT (a sub-group, converted to its units) and a
 * status without a "status" text field, twice in one file (groups
 * "a/first" and "a/second", with an attribute on the root); statuses past
 * the named ones get a name of their own. Then the bad arguments: an
 * existing group, a shape that does not multiply to n, a record with a
 * NaN where the table gives it a value (the fill value and mask, never the
 * NaN), a path in a missing directory (CB_ERR_FILE, no file left). */
static void test_nested_and_errors(void **state)
{
    (void)state;
    outer recs[4] = {{0, 1, 100.0 * CB_BAR, {0.0125, 3}},
                     {1, 0, 5.0 * CB_BAR, {0.002, -1}},
                     {0, 1, NAN, {0.5, 9}},
                     {7, 0, 1.0 * CB_BAR, {0.001, 0}}};
    char path[400];
    snprintf(path, sizeof path, "%s/nested.h5", tmpdir);
    cb_hdf5 *h = NULL;
    cb_error err;
    assert_int_equal(cb_hdf5_create(path, &h, &err), CB_OK);
    assert_int_equal(cb_hdf5_write_table(h, "a/first", &outer_table, recs, 4, NULL, 0, &err),
                     CB_OK);
    const size_t dims[2] = {1, 2};
    assert_int_equal(cb_hdf5_write_table(h, "a/second", &outer_table, recs, 2, dims, 2, &err),
                     CB_OK);
    assert_int_equal(cb_hdf5_write_table(h, "a/first", &outer_table, recs, 3, NULL, 0, &err),
                     CB_ERR_INPUT);
    assert_non_null(strstr(err.message, "exists"));
    const size_t bad[2] = {2, 2};
    assert_int_equal(cb_hdf5_write_table(h, "a/third", &outer_table, recs, 3, bad, 2, &err),
                     CB_ERR_INPUT);
    assert_int_equal(cb_hdf5_set_text(h, "/", "source", "test_hdf5", &err), CB_OK);
    assert_int_equal(cb_hdf5_set_real(h, "/", "nan", NAN, &err), CB_ERR_NUMERIC);
    assert_false(exists(path)); /* nothing at the target before the commit */
    assert_int_equal(cb_hdf5_commit(h, &err), CB_OK);
    assert_true(exists(path));

    hid_t f = H5Fopen(path, H5F_ACC_RDONLY, H5P_DEFAULT);
    assert_true(f >= 0);
    hid_t g = H5Gopen2(f, "a/first", H5P_DEFAULT);
    assert_true(g >= 0);
    size_t n;
    double *value = read_doubles(g, "value_bar", &n, NULL, NULL);
    double *valid = read_doubles(g, "value_bar_valid", &n, NULL, NULL);
    double *flag = read_doubles(g, "flag", &n, NULL, NULL);
    double *len = read_doubles(g, "in/length_mm", &n, NULL, NULL);
    double *count = read_doubles(g, "in/count", &n, NULL, NULL);
    assert_int_equal(n, 4);
    assert_true(fabs(value[0] - 100.0) < 1e-12);
    for (int i = 1; i < 4; i++) /* bad, NaN, an unnamed status: none has a value */
        assert_true(value[i] == CB_HDF5_FILL_REAL && valid[i] == 0.0);
    assert_true(valid[0] == 1.0);
    assert_true(flag[0] == 1.0 && flag[1] == 0.0 && flag[2] == 1.0 && flag[3] == 0.0);
    assert_true(fabs(len[0] - 12.5) < 1e-12 && fabs(len[2] - 500.0) < 1e-12);
    assert_true(count[1] == -1.0 && count[2] == 9.0);
    char names[4][32];
    int *st = read_status(g, 4, names);
    assert_string_equal(names[0], "good");
    assert_string_equal(names[1], "bad");
    assert_string_equal(names[2], "good");
    assert_string_equal(names[3], "status_7");
    char *unit = read_attr_text(g, "in/length_mm", "units");
    assert_string_equal(unit, "mm");
    free(unit);
    char *src = read_attr_text(f, ".", "source");
    assert_string_equal(src, "test_hdf5");
    free(src);
    hsize_t d2[8];
    int rank;
    double *v2 = read_doubles(f, "a/second/value_bar", &n, d2, &rank);
    assert_int_equal(rank, 2);
    assert_int_equal(d2[0], 1);
    assert_int_equal(d2[1], 2);
    assert_all_finite(f);
    free(v2), free(st), free(value), free(valid), free(flag), free(len), free(count);
    H5Gclose(g);
    H5Fclose(f);

    /* a directory that does not exist: CB_ERR_FILE naming the path, no file */
    char missing[400];
    snprintf(missing, sizeof missing, "%s/no/such/dir/x.h5", tmpdir);
    assert_int_equal(cb_hdf5_write_file(missing, "x", &outer_table, recs, 3, NULL, 0, &err),
                     CB_ERR_FILE);
    assert_non_null(strstr(err.message, missing));
    assert_false(exists(missing));
    /* a failed table leaves no file either */
    snprintf(missing, sizeof missing, "%s/bad_shape.h5", tmpdir);
    assert_int_equal(cb_hdf5_write_file(missing, "x", &outer_table, recs, 3, bad, 2, &err),
                     CB_ERR_INPUT);
    assert_false(exists(missing));
}

/* A sweep written with o.hdf5: /sweep holds one record per design (index,
 * the varied keys, the evaluation as /sweep/evaluation with its status
 * enum), equal to the sweep result itself; the effects and sensitivity
 * tables beside it. Four designs, one infeasible (its efficiency masked). */
static void test_sweep_groups(void **state)
{
    (void)state;
    static cb_sweep_settings s;
    cb_sweep_settings_default(&s);
    s.method = CB_SWEEP_FACTORIAL;
    s.step = 4.0 * CB_DEG;
    cb_error err = CB_ERROR_INIT;
    /* a 10 mm head is below the 15 mm foot: that design is refused */
    assert_int_equal(cb_param_range_parse("piston.head_diameter_mm", "10,24", &s.range[0], &err),
                     CB_OK);
    assert_int_equal(cb_param_range_parse("cam.stroke_mm", "6,9", &s.range[1], &err), CB_OK);
    s.nkeys = 2;
    cb_sweep_result r;
    if (cb_sweep_run(&s, &r, &err) != CB_OK)
        fail_msg("sweep: %s", err.message);
    assert_int_equal(r.n, 4);
    char dir[300];
    snprintf(dir, sizeof dir, "%s/sweep", tmpdir);
    cb_write_options o;
    cb_write_options_default(&o);
    o.plots = 0;
    o.hdf5 = 1;
    if (cb_sweep_write(&r, dir, &o, NULL, &err) != CB_OK)
        fail_msg("sweep write: %s", err.message);
    char path[400];
    snprintf(path, sizeof path, "%s/sweep.h5", dir);
    hid_t f = H5Fopen(path, H5F_ACC_RDONLY, H5P_DEFAULT);
    assert_true(f >= 0);
    hid_t g = H5Gopen2(f, "sweep", H5P_DEFAULT), ge = H5Gopen2(f, "sweep/evaluation", H5P_DEFAULT);
    assert_true(g >= 0 && ge >= 0);
    size_t n;
    double *head = read_doubles(g, "piston.head_diameter_mm", &n, NULL, NULL);
    assert_int_equal(n, 4);
    double *eta = read_doubles(ge, "efficiency", &n, NULL, NULL);
    double *valid = read_doubles(ge, "efficiency_valid", &n, NULL, NULL);
    char names[4][32];
    int *status = read_status(ge, 4, names);
    int infeasible = 0;
    for (size_t i = 0; i < 4; i++) {
        const cb_evaluation *e = cb_sweep_evaluation(&r, i);
        assert_true(head[i] == r.values[i * 2]);
        assert_string_equal(names[i], cb_evaluation_status_name(e->status));
        if (e->status == CB_EVAL_INFEASIBLE) {
            infeasible++;
            assert_true(head[i] == 10.0);
            assert_true(valid[i] == 0.0 && eta[i] == CB_HDF5_FILL_REAL);
        } else {
            assert_true(valid[i] == 1.0);
            assert_true(fabs(eta[i] - e->efficiency) <= 1e-15);
            assert_true(eta[i] > 0.3 && eta[i] < 1.0);
        }
    }
    assert_int_equal(infeasible, 2);
    /* the mean efficiency over the designs that have one, for the effects */
    double eta_sum = 0.0;
    int eta_n = 0;
    for (size_t i = 0; i < 4; i++)
        if (valid[i] == 1.0) {
            eta_sum += eta[i];
            eta_n++;
        }
    free(head);
    free(eta);
    free(valid);
    free(status);
    H5Gclose(ge);
    H5Gclose(g);
    hid_t gs = H5Gopen2(f, "sensitivity", H5P_DEFAULT), gf = H5Gopen2(f, "effects", H5P_DEFAULT);
    assert_true(gs >= 0 && gf >= 0);
    /* the main effects read back: for each key, the bins' means weighted by
     * their design counts are the mean over all the designs (the law of
     * total expectation), which the evaluation group gave above */
    size_t ne;
    double *mean = read_doubles(gf, "mean", &ne, NULL, NULL);
    double *designs = read_doubles(gf, "designs", &ne, NULL, NULL);
    char **key = read_texts(gf, "key", ne), **metric = read_texts(gf, "metric", ne);
    assert_true(ne > 0 && eta_n > 0);
    for (int k = 0; k < s.nkeys; k++) {
        double wsum = 0.0, nsum = 0.0;
        for (size_t i = 0; i < ne; i++)
            if (strcmp(key[i], s.range[k].name) == 0 && strcmp(metric[i], "efficiency") == 0 &&
                designs[i] > 0.0) {
                wsum += designs[i] * mean[i];
                nsum += designs[i];
            }
        assert_true(nsum == (double)eta_n);
        if (!(fabs(wsum / nsum - eta_sum / eta_n) <= 1e-9))
            fail_msg("effects of %s: weighted bin mean %.12g, mean over the designs %.12g",
                     s.range[k].name, wsum / nsum, eta_sum / eta_n);
    }
    free_texts(key, ne);
    free_texts(metric, ne);
    free(mean);
    free(designs);
    /* first-order indices are variance shares: within [0, 1] */
    size_t ns;
    double *index = read_doubles(gs, "first_order_index", &ns, NULL, NULL);
    double *index_valid = read_doubles(gs, "first_order_index_valid", &ns, NULL, NULL);
    assert_true(ns > 0);
    for (size_t i = 0; i < ns; i++)
        if (index_valid[i] == 1.0)
            assert_true(index[i] >= 0.0 && index[i] <= 1.0 + 1e-12);
    free(index);
    free(index_valid);
    H5Gclose(gs);
    H5Gclose(gf);
    assert_all_finite(f);
    H5Fclose(f);
    cb_sweep_free(&r);
}

int main(void)
{
    assert_int_equal(cb_hdf5_available(), 1);
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_map_against_csv),
        cmocka_unit_test(test_point_masks),
        cmocka_unit_test(test_nested_and_errors),
        cmocka_unit_test(test_sweep_groups),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}

#endif
