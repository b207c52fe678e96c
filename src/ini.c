/* camboost: the one INI reader (see ini.h). */
#include "ini.h"

#include <errno.h>
#include <fcntl.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

/* ---- a set of names with the line that introduced each ---------------- */

typedef struct name_slot {
    const char *name; /* NULL: empty slot */
    size_t group;     /* section index for keys, 0 for sections */
    int line;
} name_slot;

typedef struct name_set {
    name_slot *slot;
    size_t cap, n; /* cap a power of two, n < cap / 2 */
} name_set;

static size_t name_hash(const char *s, size_t group)
{
    uint64_t h = 1469598103934665603u ^ (uint64_t)group; /* FNV-1a */
    for (; *s; s++) {
        h ^= (unsigned char)*s;
        h *= 1099511628211u;
    }
    return (size_t)h;
}

static int name_set_grow(name_set *h)
{
    const size_t cap = h->cap ? 2 * h->cap : 64;
    name_slot *slot = calloc(cap, sizeof *slot);
    if (!slot)
        return 0;
    for (size_t i = 0; i < h->cap; i++) {
        if (!h->slot[i].name)
            continue;
        size_t j = name_hash(h->slot[i].name, h->slot[i].group) & (cap - 1);
        while (slot[j].name)
            j = (j + 1) & (cap - 1);
        slot[j] = h->slot[i];
    }
    free(h->slot);
    h->slot = slot;
    h->cap = cap;
    return 1;
}

/* Add (group, name) first seen on line. 1: added; 0: already there (*first
 * = its line); -1: out of memory. */
static int name_set_add(name_set *h, size_t group, const char *name, int line,
                        int *first)
{
    if (2 * (h->n + 1) > h->cap && !name_set_grow(h))
        return -1;
    size_t j = name_hash(name, group) & (h->cap - 1);
    for (; h->slot[j].name; j = (j + 1) & (h->cap - 1)) {
        if (h->slot[j].group == group && strcmp(h->slot[j].name, name) == 0) {
            *first = h->slot[j].line;
            return 0;
        }
    }
    h->slot[j] = (name_slot){name, group, line};
    h->n++;
    return 1;
}

/* ---- text checks ------------------------------------------------------- */

static int line_at(const char *buf, size_t pos)
{
    int line = 1;
    for (size_t i = 0; i < pos; i++)
        line += buf[i] == '\n';
    return line;
}

/* Length of the valid UTF-8 sequence at s (n bytes left), 0 if invalid
 * (overlong forms, surrogates and code points above U+10FFFF are invalid). */
static size_t utf8_length(const unsigned char *s, size_t n)
{
    const unsigned c = s[0];
    if (c < 0x80)
        return 1;
    size_t len;
    unsigned lo = 0x80, hi = 0xBF; /* range of the second byte */
    if (c >= 0xC2 && c <= 0xDF)
        len = 2;
    else if (c >= 0xE0 && c <= 0xEF) {
        len = 3;
        if (c == 0xE0)
            lo = 0xA0; /* overlong */
        if (c == 0xED)
            hi = 0x9F; /* surrogates */
    } else if (c >= 0xF0 && c <= 0xF4) {
        len = 4;
        if (c == 0xF0)
            lo = 0x90; /* overlong */
        if (c == 0xF4)
            hi = 0x8F; /* above U+10FFFF */
    } else
        return 0;
    if (n < len || s[1] < lo || s[1] > hi)
        return 0;
    for (size_t k = 2; k < len; k++)
        if (s[k] < 0x80 || s[k] > 0xBF)
            return 0;
    return len;
}

/* The whole-text checks, before any line is parsed (see ini.h). */
cb_status cb_text_check(const char *buf, size_t len, const char *origin, cb_error *err)
{
    const unsigned char *u = (const unsigned char *)buf;
    if ((len >= 4 && u[0] == 0x00 && u[1] == 0x00 && u[2] == 0xFE && u[3] == 0xFF) ||
        (len >= 4 && u[0] == 0xFF && u[1] == 0xFE && u[2] == 0x00 && u[3] == 0x00))
        return cb_error_set(err, CB_ERR_SYNTAX,
                            "%s:1: UTF-32 text (byte order mark): save the file as UTF-8",
                            origin);
    if (len >= 2 && ((u[0] == 0xFF && u[1] == 0xFE) || (u[0] == 0xFE && u[1] == 0xFF)))
        return cb_error_set(err, CB_ERR_SYNTAX,
                            "%s:1: UTF-16 text (byte order mark): save the file as UTF-8",
                            origin);
    const char *nul = memchr(buf, '\0', len);
    if (nul)
        return cb_error_set(err, CB_ERR_SYNTAX,
                            "%s:%d: NUL byte: not a text file (binary, or UTF-16/32 text?)",
                            origin, line_at(buf, (size_t)(nul - buf)));
    int line = 1;
    size_t column = 1;
    for (size_t i = 0; i < len;) {
        if (u[i] == '\n') {
            line++;
            column = 1;
            i++;
            continue;
        }
        if (u[i] == '\r' && (i + 1 >= len || u[i + 1] != '\n'))
            return cb_error_set(err, CB_ERR_SYNTAX,
                                "%s:%d: carriage return without line feed: CR-only line ends "
                                "are not supported (use LF or CRLF)",
                                origin, line);
        const size_t k = utf8_length(u + i, len - i);
        if (k == 0)
            return cb_error_set(err, CB_ERR_SYNTAX,
                                "%s:%d: not UTF-8 text (byte 0x%02X at column %zu): save the "
                                "file as UTF-8",
                                origin, line, u[i], column);
        i += k;
        column++;
    }
    return CB_OK;
}

/* ---- lines ------------------------------------------------------------- */

static int is_space(char c) { return c == ' ' || c == '\t'; }

static int is_name_char(char c)
{
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') ||
           (c >= '0' && c <= '9') || c == '_' || c == '-';
}

static int is_name(const char *s)
{
    if (!*s)
        return 0;
    for (; *s; s++)
        if (!is_name_char(*s))
            return 0;
    return 1;
}

/* A key may also hold '.': study files name design keys "section.key". */
static int is_key(const char *s)
{
    if (!*s)
        return 0;
    for (; *s; s++)
        if (!is_name_char(*s) && *s != '.')
            return 0;
    return 1;
}

static char *trim(char *s, char *end)
{
    while (s < end && is_space(*s))
        s++;
    while (end > s && is_space(end[-1]))
        end--;
    *end = '\0';
    return s;
}

typedef struct parser {
    const char *origin;
    cb_ini_handler handler;
    void *user;
    name_set sections, keys;
    size_t nsections;   /* sections seen: the group of their keys */
    const char *section;
    int section_line;
} parser;

#define SYNTAX(...) cb_error_set(err, CB_ERR_SYNTAX, __VA_ARGS__)

static cb_status call(parser *ps, const cb_ini_item *item, cb_error *err)
{
    cb_error e;
    cb_error_clear(&e);
    cb_status st = ps->handler(ps->user, item, &e);
    if (st == CB_OK)
        return CB_OK;
    if (err) {
        *err = e;
        err->status = st;
        cb_error_prefix(err, "%s:%d: ", ps->origin, item->line);
    }
    return st;
}

static cb_status header_line(parser *ps, char *s, int line, cb_error *err)
{
    char *close = strchr(s, ']');
    if (!close)
        return SYNTAX("%s:%d: syntax error: '[' without ']' (expected [section] or key = "
                      "value)", ps->origin, line);
    char *rest = close + 1;
    char *name = trim(s + 1, close);
    if (!is_name(name))
        return SYNTAX("%s:%d: syntax error: section name '%s' (letters, digits, '_' and '-')",
                      ps->origin, line, name);
    const int spaced = is_space(*rest);
    while (is_space(*rest))
        rest++;
    if (*rest && !(spaced && (*rest == ';' || *rest == '#'))) {
        if (strchr(rest, '='))
            return SYNTAX("%s:%d: a key on the section header line of [%s]: put '%s' on a "
                          "line of its own", ps->origin, line, name, rest);
        return SYNTAX("%s:%d: syntax error: '%s' after the section header [%s]", ps->origin,
                      line, rest, name);
    }
    int first = 0;
    int added = name_set_add(&ps->sections, 0, name, line, &first);
    if (added < 0)
        return cb_error_set(err, CB_ERR_NOMEM, "%s: out of memory", ps->origin);
    if (added == 0)
        return SYNTAX("%s:%d: duplicate section [%s] (first on line %d)", ps->origin, line,
                      name, first);
    ps->nsections++;
    ps->section = name;
    ps->section_line = line;
    const cb_ini_item item = {name, line, NULL, "", line};
    return call(ps, &item, err);
}

static cb_status key_line(parser *ps, char *s, int indented, int line,
                          cb_error *err)
{
    char *eq = strchr(s, '=');
    if (!eq) {
        if (indented)
            return SYNTAX("%s:%d: syntax error: indented line without '=': continuation lines "
                          "are not supported (a value ends with its line)", ps->origin, line);
        return SYNTAX("%s:%d: syntax error: no '=' (expected [section] or key = value)",
                      ps->origin, line);
    }
    /* the value ends at an inline comment: ';' or '#' after whitespace */
    char *end = eq + 1;
    for (; *end; end++)
        if ((*end == ';' || *end == '#') && is_space(end[-1]))
            break;
    char *value = trim(eq + 1, end);
    char *key = trim(s, eq);
    if (!key[0])
        return SYNTAX("%s:%d: syntax error: no key before '='", ps->origin, line);
    if (!is_key(key))
        return SYNTAX("%s:%d: syntax error: key '%s' (letters, digits, '_', '-' and '.')",
                      ps->origin, line, key);
    if (!ps->section)
        return SYNTAX("%s:%d: key '%s' before any [section]", ps->origin, line, key);
    int first = 0;
    int added = name_set_add(&ps->keys, ps->nsections, key, line, &first);
    if (added < 0)
        return cb_error_set(err, CB_ERR_NOMEM, "%s: out of memory", ps->origin);
    if (added == 0)
        return SYNTAX("%s:%d: duplicate key '%s' in [%s] (first set on line %d)", ps->origin,
                      line, key, ps->section, first);
    const cb_ini_item item = {ps->section, ps->section_line, key, value, line};
    return call(ps, &item, err);
}

static cb_status parse_lines(parser *ps, char *buf, size_t len, cb_error *err)
{
    size_t pos = 0;
    if (len >= 3 && memcmp(buf, "\xEF\xBB\xBF", 3) == 0)
        pos = 3; /* UTF-8 byte order mark */
    for (int line = 1; pos < len; line++) {
        char *s = buf + pos;
        char *nl = memchr(s, '\n', len - pos);
        char *end = nl ? nl : buf + len;
        pos = (size_t)(end - buf) + 1;
        if (end > s && end[-1] == '\r')
            end--;
        *end = '\0';
        const int indented = is_space(*s);
        s = trim(s, end);
        if (!*s || *s == ';' || *s == '#')
            continue;
        cb_status st;
        if (*s == '[') {
            if (indented)
                return SYNTAX("%s:%d: syntax error: indented section header: continuation lines "
                              "are not supported, and a header starts its line", ps->origin,
                              line);
            st = header_line(ps, s, line, err);
        } else {
            st = key_line(ps, s, indented, line, err);
        }
        if (st != CB_OK)
            return st;
    }
    return CB_OK;
}

/* Parse buf (len bytes, writable, one spare byte at buf[len]). */
static cb_status parse_buffer(char *buf, size_t len, const char *origin,
                              cb_ini_handler handler, void *user, cb_error *err)
{
    buf[len] = '\0';
    cb_status st = cb_text_check(buf, len, origin, err);
    if (st != CB_OK)
        return st;
    parser ps;
    memset(&ps, 0, sizeof ps);
    ps.origin = origin;
    ps.handler = handler;
    ps.user = user;
    st = parse_lines(&ps, buf, len, err);
    free(ps.sections.slot);
    free(ps.keys.slot);
    return st;
}

cb_status cb_ini_parse_text(const char *text, size_t len, const char *origin,
                            cb_ini_handler handler, void *user, cb_error *err)
{
    if (!text || !origin || !handler)
        return cb_error_set(err, CB_ERR_INPUT, "INI reader: NULL argument");
    if (len > CB_INI_MAX_BYTES)
        return cb_error_set(err, CB_ERR_FILE, "%s: %zu bytes, more than the %zu MiB a design "
                            "or settings file may have", origin, len, CB_INI_MAX_BYTES >> 20);
    char *buf = malloc(len + 1);
    if (!buf)
        return cb_error_set(err, CB_ERR_NOMEM, "%s: out of memory", origin);
    memcpy(buf, text, len);
    cb_status st = parse_buffer(buf, len, origin, handler, user, err);
    free(buf);
    return st;
}

static const char *file_type(mode_t m)
{
    if (S_ISDIR(m))
        return "a directory";
    if (S_ISFIFO(m))
        return "a FIFO";
    if (S_ISCHR(m) || S_ISBLK(m))
        return "a device";
    if (S_ISSOCK(m))
        return "a socket";
    return "not a regular file";
}

cb_status cb_text_read_file(const char *path, size_t max, const char *what, char **out,
                            size_t *out_len, cb_error *err)
{
    *out = NULL;
    *out_len = 0;
    /* O_NONBLOCK: opening a FIFO must not wait for a writer */
    int fd = open(path, O_RDONLY | O_NONBLOCK | O_NOCTTY | O_CLOEXEC);
    if (fd < 0)
        return cb_error_set(err, CB_ERR_FILE, "%s: cannot open: %s", path, strerror(errno));
    struct stat sb;
    if (fstat(fd, &sb) != 0) {
        const int e = errno;
        close(fd);
        return cb_error_set(err, CB_ERR_FILE, "%s: cannot read: %s", path, strerror(e));
    }
    if (!S_ISREG(sb.st_mode)) {
        close(fd);
        return cb_error_set(err, CB_ERR_FILE, "%s: %s, not a regular file", path,
                            file_type(sb.st_mode));
    }
    if (sb.st_size < 0 || (uintmax_t)sb.st_size > max) {
        close(fd);
        return cb_error_set(err, CB_ERR_FILE, "%s: %jd bytes, more than the %zu MiB %s may have",
                            path, (intmax_t)sb.st_size, max >> 20, what);
    }
    /* read to the end (the file may have grown), at most the limit + 1 */
    size_t cap = (size_t)sb.st_size + 1, len = 0;
    char *buf = malloc(cap + 1);
    if (!buf) {
        close(fd);
        return cb_error_set(err, CB_ERR_NOMEM, "%s: out of memory", path);
    }
    for (;;) {
        if (len == cap) {
            if (cap > max)
                break;
            size_t ncap = 2 * cap > max + 1 ? max + 1 : 2 * cap;
            char *nb = realloc(buf, ncap + 1);
            if (!nb) {
                free(buf);
                close(fd);
                return cb_error_set(err, CB_ERR_NOMEM, "%s: out of memory", path);
            }
            buf = nb;
            cap = ncap;
        }
        ssize_t r = read(fd, buf + len, cap - len);
        if (r < 0 && errno == EINTR)
            continue;
        if (r < 0) {
            const int e = errno;
            free(buf);
            close(fd);
            return cb_error_set(err, CB_ERR_FILE, "%s: cannot read: %s", path, strerror(e));
        }
        if (r == 0)
            break;
        len += (size_t)r;
    }
    close(fd);
    if (len > max) {
        free(buf);
        return cb_error_set(err, CB_ERR_FILE, "%s: more than the %zu MiB %s may have", path,
                            max >> 20, what);
    }
    buf[len] = '\0';
    *out = buf;
    *out_len = len;
    return CB_OK;
}

cb_status cb_ini_parse_file(const char *path, cb_ini_handler handler,
                            void *user, cb_error *err)
{
    if (!path || !handler)
        return cb_error_set(err, CB_ERR_INPUT, "INI reader: NULL argument");
    char *buf;
    size_t len;
    cb_status st = cb_text_read_file(path, CB_INI_MAX_BYTES, "a design or settings file", &buf,
                                     &len, err);
    if (st != CB_OK)
        return st;
    st = parse_buffer(buf, len, path, handler, user, err);
    free(buf);
    return st;
}
