/* camboost: study files (see study_file.h). */
#include "study_file.h"

#include <stdio.h>
#include <string.h>

#include "suggest.h"

cb_status cb_study_dir_of(const char *path, char *dir, size_t n, cb_error *err)
{
    const char *slash = path ? strrchr(path, '/') : NULL;
    dir[0] = '\0';
    if (!slash)
        return CB_OK;
    if ((size_t)(slash - path) >= n)
        return cb_error_set(err, CB_ERR_FILE, "%s: directory name longer than %zu characters",
                            path, n - 1);
    if (slash == path) {
        snprintf(dir, n, "/");
        return CB_OK;
    }
    memcpy(dir, path, (size_t)(slash - path));
    dir[slash - path] = '\0';
    return CB_OK;
}

const cb_param_def *cb_study_row_find(const cb_param_def *rows, size_t nrows,
                                      const char *section, const char *key, cb_error *err)
{
    for (size_t i = 0; i < nrows; i++)
        if (strcmp(rows[i].key, key) == 0)
            return &rows[i];
    suggest sg;
    suggest_init(&sg, key);
    char list[400] = "", hint[96] = "";
    for (size_t i = 0; i < nrows; i++) {
        suggest_offer(&sg, rows[i].key);
        size_t len = strlen(list);
        if (len + 1 < sizeof list)
            snprintf(list + len, sizeof list - len, "%s%s", len ? ", " : "", rows[i].key);
    }
    if (suggest_best(&sg))
        snprintf(hint, sizeof hint, ": did you mean '%s'?", suggest_best(&sg));
    cb_error_set_param(err, CB_ERR_UNKNOWN_KEY, key, "unknown key '%s' in [%s]%s (keys: %s)",
                       key, section, hint, list);
    return NULL;
}

typedef struct reader {
    cb_study_section *secs;
    size_t n;
    const char *dir;
    cb_study_section *cur; /* the section being read */
} reader;

static int section_matches(const cb_study_section *s, const char *name)
{
    if (!s->name)
        return 1;
    size_t len = strlen(s->name);
    if (strcmp(s->name, name) == 0)
        return 1;
    return s->prefix && strncmp(s->name, name, len) == 0 && name[len] == '-' && name[len + 1];
}

static cb_status unknown_section(const reader *r, const char *name, cb_error *err)
{
    suggest sg;
    suggest_init(&sg, name);
    char list[400] = "", hint[96] = "";
    for (size_t i = 0; i < r->n; i++) {
        const cb_study_section *sc = &r->secs[i];
        if (!sc->name)
            continue;
        suggest_offer(&sg, sc->name);
        size_t len = strlen(list);
        if (len + 1 < sizeof list && sc->prefix)
            snprintf(list + len, sizeof list - len, "%s[%s], [%s-NAME]", len ? ", " : "",
                     sc->name, sc->name);
        else if (len + 1 < sizeof list)
            snprintf(list + len, sizeof list - len, "%s[%s]", len ? ", " : "", sc->name);
    }
    if (suggest_best(&sg))
        snprintf(hint, sizeof hint, ": did you mean [%s]?", suggest_best(&sg));
    return cb_error_set_param(err, CB_ERR_UNKNOWN_KEY, name,
                              "unknown section [%s]%s (a study file has %s)", name, hint, list);
}

static cb_status on_item(void *user, const cb_ini_item *it, cb_error *err)
{
    reader *r = user;
    if (!it->key) {
        r->cur = NULL;
        for (size_t i = 0; i < r->n && !r->cur; i++)
            if (section_matches(&r->secs[i], it->section))
                r->cur = &r->secs[i];
        if (!r->cur)
            return unknown_section(r, it->section, err);
        if (!r->cur->name)
            return CB_OK; /* skipped */
        if (r->cur->handler)
            return r->cur->handler(r->cur->user, it, r->dir, err);
        return CB_OK;
    }
    cb_study_section *s = r->cur;
    if (!s->name)
        return CB_OK;
    if (s->rows) {
        const cb_param_def *p = cb_study_row_find(s->rows, s->nrows, it->section, it->key, err);
        if (!p)
            return CB_ERR_UNKNOWN_KEY;
        return cb_param_set_text(s->base, p, it->value, r->dir, err);
    }
    return s->handler(s->user, it, r->dir, err);
}

cb_status cb_study_file_read(const char *path, cb_study_section *secs, size_t n,
                             cb_error *err)
{
    if (!path || !secs)
        return cb_error_set(err, CB_ERR_INPUT, "study file: NULL path or sections");
    char dir[CB_PATH_MAX];
    cb_status st = cb_study_dir_of(path, dir, sizeof dir, err);
    if (st != CB_OK)
        return st;
    reader r = {secs, n, dir, NULL};
    return cb_ini_parse_file(path, on_item, &r, err);
}
