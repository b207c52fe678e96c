/* camboost tests: the fixtures that several test programs share. A header of
 * static inline functions, not a test_*.c file (CMake makes a program of
 * each of those): the model of the built-in reference design, scratch
 * directories, and reading back the files a writer made. */
#ifndef CAMBOOST_TESTKIT_H
#define CAMBOOST_TESTKIT_H

#include <dirent.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "camboost/camboost.h"

/* For a cmocka group set-up: the library initialised and the model of the
 * built-in reference design at the angular step `step` (rad) in *m. 0, or
 * -1 with the reason on stderr. */
static inline int testkit_reference_model(double step, cb_model **m)
{
    cb_library_init();
    cb_design d;
    cb_design_reference(&d);
    cb_error err;
    if (cb_model_create(&d, step, m, &err) != CB_OK) {
        fprintf(stderr, "reference model: %s\n", err.message);
        return -1;
    }
    return 0;
}

/* A new empty directory $TMPDIR/NAME.XXXXXX (TMPDIR default /tmp), its path
 * in dir. 0, or -1 when it cannot be made. */
static inline int testkit_scratch(char *dir, size_t n, const char *name)
{
    const char *tmp = getenv("TMPDIR");
    const int k = snprintf(dir, n, "%s/%s.XXXXXX", tmp && tmp[0] ? tmp : "/tmp", name);
    return k > 0 && (size_t)k < n && mkdtemp(dir) ? 0 : -1;
}

/* Remove dir and everything in it (a symbolic link is removed, not
 * followed). */
static inline void testkit_remove_tree(const char *dir)
{
    DIR *d = opendir(dir);
    if (!d)
        return;
    struct dirent *e;
    char path[1200];
    while ((e = readdir(d)) != NULL) {
        if (!strcmp(e->d_name, ".") || !strcmp(e->d_name, ".."))
            continue;
        const int k = snprintf(path, sizeof path, "%s/%s", dir, e->d_name);
        if (k > 0 && (size_t)k < sizeof path && remove(path) != 0)
            testkit_remove_tree(path);
    }
    closedir(d);
    rmdir(dir);
}

/* The whole file DIR/NAME (dir NULL: the file NAME), NUL-terminated, for
 * the caller to free(); NULL when it cannot be read. */
static inline char *testkit_slurp(const char *dir, const char *name)
{
    char path[1200];
    snprintf(path, sizeof path, "%s%s%s", dir ? dir : "", dir ? "/" : "", name);
    FILE *f = fopen(path, "rb");
    if (!f)
        return NULL;
    char *s = NULL;
    long n = -1;
    if (fseek(f, 0, SEEK_END) == 0 && (n = ftell(f)) >= 0 && fseek(f, 0, SEEK_SET) == 0 &&
        (s = malloc((size_t)n + 1)) != NULL && fread(s, 1, (size_t)n, f) == (size_t)n)
        s[n] = '\0';
    else {
        free(s);
        s = NULL;
    }
    fclose(f);
    return s;
}

/* 1 if DIR/NAME exists. */
static inline int testkit_exists(const char *dir, const char *name)
{
    char path[1200];
    snprintf(path, sizeof path, "%s/%s", dir, name);
    return access(path, F_OK) == 0;
}

#endif
