/* camboost private: the one INI reader (design files, settings files).
 *
 * Strict and line based. The whole file is read at once (regular files
 * only, at most CB_INI_MAX_BYTES) and checked before any line is handed
 * over: no NUL byte, UTF-8 text (a UTF-8 byte order mark at the start is
 * skipped; UTF-16/32 are refused), LF or CRLF line ends (a CR alone is
 * refused). Then, line by line, in file order:
 *
 *   [section]            a section header, at the start of its line, alone
 *                        (a comment may follow after whitespace); names are
 *                        letters, digits, '_' and '-'
 *   key = value          a key of the current section; the key is letters,
 *                        digits, '_', '-' and '.' (a study file's design
 *                        keys are "section.key"); the value runs to the end of
 *                        the line or to a ';' or '#' preceded by whitespace
 *                        (an inline comment); surrounding whitespace is
 *                        dropped, nothing else (no quotes, no escapes)
 *   ; comment  # comment whole-line comments (may be indented)
 *   blank lines
 *
 * Refused, with "ORIGIN:LINE: ..." naming the line: a key on a section
 * header line, an indented line that is not a key (no continuation lines),
 * a line without '=', a key before any section, the same key twice in a
 * section and the same section twice (both name the first line). Lines have
 * no length limit. The handler sees each section header (key == NULL) and
 * each key in file order; the first error, the parser's or the handler's,
 * stops the parse and is returned with its line. */
#ifndef CAMBOOST_INI_H
#define CAMBOOST_INI_H

#include <stddef.h>

#include "camboost/status.h"

#define CB_INI_MAX_BYTES ((size_t)4 << 20) /* 4 MiB */

typedef struct cb_ini_item {
    const char *section; /* the current section */
    int section_line;    /* its header's line */
    const char *key;     /* NULL: the section header itself */
    const char *value;   /* "" for a header */
    int line;
} cb_ini_item;

/* Return CB_OK to go on; an error status (with err filled, without file
 * and line: the parser puts "ORIGIN:LINE: " before it) to stop. */
typedef cb_status (*cb_ini_handler)(void *user, const cb_ini_item *item,
                                    cb_error *err);

/* Parse the file at path. CB_ERR_FILE: cannot open or read, not a regular
 * file, larger than CB_INI_MAX_BYTES; CB_ERR_SYNTAX: the text; CB_ERR_NOMEM;
 * or the handler's status. */
cb_status cb_ini_parse_file(const char *path, cb_ini_handler handler,
                            void *user, cb_error *err);

/* Parse len bytes of text (NUL bytes included in len are refused); origin
 * names it in messages. */
cb_status cb_ini_parse_text(const char *text, size_t len, const char *origin,
                            cb_ini_handler handler, void *user, cb_error *err);

/* ---- the text rules, for every text file camboost reads ------------------
 * (INI and CSV alike.) */

/* Read a whole regular file of at most max bytes into *buf (malloc'd, NUL
 * terminated after len bytes; the caller frees it). CB_ERR_FILE naming path:
 * cannot open or read, "a directory, not a regular file" (a device, FIFO,
 * socket: never read, so /dev/zero cannot hang a read), larger than max
 * ("more than the N MiB WHAT may have"). */
cb_status cb_text_read_file(const char *path, size_t max, const char *what, char **buf,
                            size_t *len, cb_error *err);

/* The whole-text checks: no NUL byte, UTF-8 (UTF-16/32 byte order marks
 * named), no CR without LF. CB_ERR_SYNTAX "ORIGIN:LINE: ...". */
cb_status cb_text_check(const char *buf, size_t len, const char *origin, cb_error *err);

#endif
