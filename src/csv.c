/* camboost: numeric CSV reader (see csv.h). */
#include "csv.h"

#include "camboost/params.h"
#include "ini.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define CB_CSV_LINE_MAX 4096
#define CB_CSV_FIELDS_MAX 64

static char *trim(char *s)
{
    while (isspace((unsigned char)*s))
        s++;
    char *e = s + strlen(s);
    while (e > s && isspace((unsigned char)e[-1]))
        *--e = '\0';
    /* tolerate quoted header names */
    if (e - s >= 2 && *s == '"' && e[-1] == '"') {
        e[-1] = '\0';
        s++;
    }
    return s;
}

/* Split a line in place at commas; returns the field count. */
static int split(char *line, char **field, int max)
{
    int n = 0;
    char *p = line;
    while (n < max) {
        char *c = strchr(p, ',');
        if (c)
            *c = '\0';
        field[n++] = trim(p);
        if (!c)
            break;
        p = c + 1;
    }
    return n;
}

static int blank_or_comment(const char *s)
{
    while (isspace((unsigned char)*s))
        s++;
    return *s == '\0' || *s == '#';
}

void cb_csv_table_free(cb_csv_table *t)
{
    if (!t)
        return;
    free(t->data);
    free(t->line);
    free(t->bad);
    memset(t, 0, sizeof *t);
}

static int grow(cb_csv_table *t, size_t *cap)
{
    if (t->nrows < *cap)
        return 1;
    size_t nc = *cap ? 2 * *cap : 64;
    double *d = realloc(t->data, nc * t->ncols * sizeof *d);
    if (!d)
        return 0;
    t->data = d;
    size_t *l = realloc(t->line, nc * sizeof *l);
    if (!l)
        return 0;
    t->line = l;
    *cap = nc;
    return 1;
}

static int add_bad(cb_csv_table *t, const char *msg)
{
    char(*b)[256] = realloc(t->bad, (t->nbad + 1) * sizeof *b);
    if (!b)
        return 0;
    t->bad = b;
    snprintf(t->bad[t->nbad++], 256, "%s", msg);
    return 1;
}

cb_status cb_csv_read_columns(const char *path, const cb_csv_column *cols,
                              size_t ncols, int skip_bad, cb_csv_table *out,
                              cb_error *err)
{
    memset(out, 0, sizeof *out);
    out->ncols = ncols;
    if (ncols > CB_CSV_FIELDS_MAX)
        return cb_error_set(err, CB_ERR_INPUT, "too many CSV columns asked");
    /* the text rules of every file camboost reads (src/ini.h): a regular
     * file of bounded size, no NUL, UTF-8, LF or CRLF line ends */
    char *text;
    size_t text_len;
    cb_status st = cb_text_read_file(path, CB_CSV_MAX_BYTES, "a CSV file", &text, &text_len, err);
    if (st != CB_OK)
        return st;
    if ((st = cb_text_check(text, text_len, path, err)) != CB_OK) {
        free(text);
        return st;
    }
    char buf[CB_CSV_LINE_MAX];
    char *field[CB_CSV_FIELDS_MAX];
    int where[CB_CSV_FIELDS_MAX]; /* column index of each asked column */
    size_t lineno = 0, cap = 0;
    int header = 0, nheader = 0;
    size_t pos = text_len >= 3 && memcmp(text, "\xEF\xBB\xBF", 3) == 0 ? 3 : 0; /* BOM */

    while (pos < text_len) {
        lineno++;
        const char *nl = memchr(text + pos, '\n', text_len - pos);
        const size_t len = (nl ? (size_t)(nl - text) : text_len) - pos;
        if (len > CB_CSV_LINE_MAX - 2) {
            st = cb_error_set(err, CB_ERR_SYNTAX, "%s:%zu: line longer than %d characters",
                              path, lineno, CB_CSV_LINE_MAX - 2);
            goto done;
        }
        memcpy(buf, text + pos, len);
        buf[len] = '\0';
        pos += len + 1;
        if (blank_or_comment(buf))
            continue;
        if (!header && !strchr(buf, ',') && (strchr(buf, ';') || strchr(buf, '\t'))) {
            st = cb_error_set(err, CB_ERR_INPUT,
                              "%s:%zu: columns are separated by %s: camboost reads "
                              "comma-separated values", path, lineno,
                              strchr(buf, ';') ? "';'" : "tabs");
            goto done;
        }
        int n = split(buf, field, CB_CSV_FIELDS_MAX);
        if (!header) {
            header = 1;
            nheader = n;
            for (size_t c = 0; c < ncols; c++) {
                where[c] = -1;
                for (int k = 0; k < n; k++)
                    if (strcmp(field[k], cols[c].name) == 0)
                        where[c] = k;
                if (where[c] < 0 && cols[c].required) {
                    st = cb_error_set(err, CB_ERR_INPUT,
                                      "%s:%zu: header has no column '%s'",
                                      path, lineno, cols[c].name);
                    goto done;
                }
            }
            continue;
        }
        char msg[256] = "";
        double row[CB_CSV_FIELDS_MAX];
        for (size_t c = 0; c < ncols && !msg[0]; c++) {
            if (where[c] < 0 || where[c] >= n || field[where[c]][0] == '\0') {
                if (cols[c].required)
                    snprintf(msg, sizeof msg, "%s:%zu: missing value for '%s' (%d fields, header has %d)",
                             path, lineno, cols[c].name, n, nheader);
                row[c] = cols[c].fallback;
                continue;
            }
            double v = 0.0;
            const char *why;
            if (cb_parse_real(field[where[c]], &v, &why) != CB_OK)
                snprintf(msg, sizeof msg, "%s:%zu: '%s' is not a finite number for '%s' (%s)",
                         path, lineno, field[where[c]], cols[c].name, why);
            row[c] = v;
        }
        if (msg[0]) {
            if (!skip_bad) {
                st = cb_error_set(err, CB_ERR_SYNTAX, "%s", msg);
                goto done;
            }
            if (!add_bad(out, msg)) {
                st = cb_error_set(err, CB_ERR_NOMEM, "out of memory");
                goto done;
            }
            continue;
        }
        if (!grow(out, &cap)) {
            st = cb_error_set(err, CB_ERR_NOMEM, "out of memory");
            goto done;
        }
        memcpy(out->data + out->nrows * ncols, row, ncols * sizeof *row);
        out->line[out->nrows++] = lineno;
    }
    if (!header)
        st = cb_error_set(err, CB_ERR_INPUT, "%s: no header row", path);
done:
    free(text);
    if (st != CB_OK)
        cb_csv_table_free(out);
    return st;
}

cb_status cb_csv_read_two(const char *path, const char *name_x,
                          const char *name_y, double **x, double **y,
                          size_t **line, size_t *n, cb_error *err)
{
    const cb_csv_column cols[2] = {{name_x, 1, 0.0}, {name_y, 1, 0.0}};
    cb_csv_table t;
    *x = *y = NULL;
    if (line)
        *line = NULL;
    *n = 0;
    cb_status st = cb_csv_read_columns(path, cols, 2, 0, &t, err);
    if (st != CB_OK)
        return st;
    *x = malloc((t.nrows ? t.nrows : 1) * sizeof **x);
    *y = malloc((t.nrows ? t.nrows : 1) * sizeof **y);
    if (!*x || !*y) {
        free(*x);
        free(*y);
        *x = *y = NULL;
        cb_csv_table_free(&t);
        return cb_error_set(err, CB_ERR_NOMEM, "out of memory");
    }
    for (size_t i = 0; i < t.nrows; i++) {
        (*x)[i] = t.data[2 * i];
        (*y)[i] = t.data[2 * i + 1];
    }
    *n = t.nrows;
    if (line) {
        *line = t.line; /* hand the line numbers over */
        t.line = NULL;
    }
    cb_csv_table_free(&t);
    return CB_OK;
}
