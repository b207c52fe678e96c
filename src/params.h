/* camboost private: the parameter table's rows and the engine that reads
 * and writes them (public view: camboost/params.h).
 *
 * One row per key: section and key, kind, where the value lives (a target
 * struct and an offset in it), the unit and the factor to SI, the reference
 * value, the allowed range, the words a key accepts besides a number, the
 * description and the origin. Loading, validation, get/set by name and the
 * INI and Markdown writers read this one table.
 *
 * Targets: a row belongs to one struct, its target. Every row today is a
 * cb_design field; a settings struct of a later study (a [sweep] section,
 * say) gets a target of its own, its rows in the same table, and its files
 * go through the same loader with a base pointer for that target. */
#ifndef CAMBOOST_PARAMS_PRIVATE_H
#define CAMBOOST_PARAMS_PRIVATE_H

#include <stddef.h>

#include "camboost/design.h"
#include "camboost/params.h"
#include "camboost/units.h"

typedef enum cb_param_target {
    CB_TARGET_DESIGN = 0, /* cb_design */
    CB_TARGET_STUDY,      /* a study's settings struct: rows in the study's own
                             table (src/study_file.h), not in this one */
    CB_TARGET_COUNT
} cb_param_target;

/* A word a key accepts, and the mode it stores. */
typedef struct cb_param_word {
    const char *word;
    int mode;
} cb_param_word;

typedef struct cb_param_def {
    const char *section;
    const char *key;        /* unit in the name, e.g. stroke_mm */
    const char *unit;       /* printable unit, "" when dimensionless */
    cb_param_kind kind;
    cb_param_target target;
    size_t offset;          /* of the value in the target struct */
    size_t size;            /* PATH, NAME: size of the char buffer */
    size_t mode_offset;     /* REAL_OR_WORD: the int that holds the mode */
    double scale, shift;    /* SI value = value * scale + shift */
    double reference;       /* engineering units (REAL, INT) */
    const char *reference_text; /* WORD, REAL_OR_WORD (a word), PATH, NAME */
    double min, max;        /* allowed range, engineering units, inclusive */
    const cb_param_word *words; /* WORD, REAL_OR_WORD */
    size_t nwords;
    int number_mode;        /* REAL_OR_WORD: the mode of "a number" */
    /* NAME: 1 if the name is known; else 0 with the known names in list */
    int (*name_known)(const char *name, char *list, size_t n);
    const char *description;
    const char *origin;
} cb_param_def;

size_t cb_param_def_count(void);
const cb_param_def *cb_param_def_at(size_t i);
const cb_param_def *cb_param_def_find(const char *section, const char *key);
/* By "section.key"; NULL with CB_ERR_UNKNOWN_KEY in err. */
const cb_param_def *cb_param_def_lookup(const char *name, cb_error *err);
/* The first row of a section, NULL if none. */
const cb_param_def *cb_param_section_first(const char *section);
/* The row's index in the table (0 <= i < cb_param_def_count()). */
size_t cb_param_def_index(const cb_param_def *p);
/* Whether a design's key was given explicitly (cb_design.given); marking is
 * done by the file loader and cb_design_set_*, never by cb_param_set_*. */
void cb_param_mark_given(void *base, const cb_param_def *p, int given);
int cb_param_is_given(const void *base, const cb_param_def *p);
/* "section.key" into buf. */
void cb_param_def_name(const cb_param_def *p, char *buf, size_t n);

/* ---- values; base is the row's target struct ---------------------------- */

/* Every row of target to its reference value. */
void cb_param_set_references(void *base, cb_param_target target);
/* From text as in a file (dir: relative paths are joined to it; NULL or ""
 * keeps them). Range-checked; base unchanged on error. */
cb_status cb_param_set_text(void *base, const cb_param_def *p, const char *text,
                            const char *dir, cb_error *err);
/* From a number in engineering units (REAL, INT, REAL_OR_WORD). */
cb_status cb_param_set_number(void *base, const cb_param_def *p, double v,
                              cb_error *err);
/* A numeric value in engineering units; CB_ERR_INPUT for a text or a word. */
cb_status cb_param_get_number(const void *base, const cb_param_def *p, double *v,
                              cb_error *err);
/* The value as text that reads back to exactly the stored value. */
cb_status cb_param_get_text(const void *base, const cb_param_def *p, char *buf,
                            size_t n, cb_error *err);
/* The stored value within the row's range (a struct filled in code). */
cb_status cb_param_check(const void *base, const cb_param_def *p, cb_error *err);

/* ---- files ----------------------------------------------------------------
 * Apply an INI file (or text) to the target structs in base[] (NULL: that
 * target is not read). sections NULL: every section of a target with a base
 * may appear, any other is an error. sections non-NULL (a NULL-terminated
 * list): only those are applied; another section of the table is refused;
 * a section unknown to the table is skipped (notes, other tools). *found
 * (optional): whether an applied section appeared. The structs may be
 * partly changed on error: the caller works on copies. */
cb_status cb_param_apply_file(const char *path, void *const base[CB_TARGET_COUNT],
                              const char *const *sections, int *found,
                              cb_error *err);
cb_status cb_param_apply_text(const char *text, const char *origin, const char *dir,
                              void *const base[CB_TARGET_COUNT],
                              const char *const *sections, int *found,
                              cb_error *err);

#endif
