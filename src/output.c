/* camboost: writers driven by the field tables, and atomic output files
 * (see camboost/output.h). */
#include "camboost/output.h"

#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <pthread.h>
#include <signal.h>
#include <stdarg.h>
#include <stdatomic.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <jansson.h>

#include "output_impl.h"

/* ---- numbers ---------------------------------------------------------------- */

void cb_format_number(char *buf, size_t n, const char *fmt, double v)
{
    snprintf(buf, n, fmt ? fmt : "%.10g", v);
    /* "-0.000" is a round-off's sign, not a value */
    if (buf[0] == '-' && strspn(buf + 1, "0.") == strlen(buf + 1))
        memmove(buf, buf + 1, strlen(buf));
}

static const void *at(const void *record, size_t offset)
{
    return (const char *)record + offset;
}

static int visible(const cb_field *f, unsigned hide)
{
    return (f->flags & hide) == 0;
}

/* Text of one scalar field for CSV/text ("" when it has no value). */
static void scalar_text(const cb_field_table *t, const cb_field *f, const void *rec,
                        char *buf, size_t n)
{
    buf[0] = '\0';
    if (!cb_field_has_value(t, f, rec))
        return;
    switch (f->type) {
    case CB_FIELD_REAL:
        cb_format_number(buf, n, f->format, cb_field_value(t, f, rec));
        break;
    case CB_FIELD_INT:
        snprintf(buf, n, "%d", (int)cb_field_value(t, f, rec));
        break;
    case CB_FIELD_BOOL:
        snprintf(buf, n, "%s", cb_field_value(t, f, rec) != 0.0 ? "true" : "false");
        break;
    case CB_FIELD_TEXT:
        snprintf(buf, n, "%s", cb_field_text(t, f, rec));
        break;
    default:
        break;
    }
}

static cb_status io_fail(FILE *f, cb_error *err)
{
    (void)f;
    return cb_error_set(err, CB_ERR_FILE, "write failed: %s", strerror(errno ? errno : EIO));
}

/* ---- CSV ---------------------------------------------------------------- */

/* A CSV cell: quoted when it holds a separator, quote or newline. */
static void csv_cell(FILE *f, const char *s)
{
    if (strpbrk(s, ",\"\n\r") == NULL) {
        fputs(s, f);
        return;
    }
    fputc('"', f);
    for (; *s; s++) {
        if (*s == '"')
            fputc('"', f);
        fputc(*s, f);
    }
    fputc('"', f);
}

static void csv_header_fields(FILE *f, const cb_field_table *t, int *first)
{
    for (size_t i = 0; i < t->n; i++) {
        const cb_field *fd = &t->fields[i];
        if (!visible(fd, CB_FIELD_NO_CSV) || fd->type == CB_FIELD_ARRAY)
            continue;
        if (fd->type == CB_FIELD_OBJECT) {
            csv_header_fields(f, fd->sub, first);
            continue;
        }
        if (!*first)
            fputc(',', f);
        *first = 0;
        fputs(fd->name, f);
    }
}

cb_status cb_csv_write_header(FILE *f, const cb_field_table *t, cb_error *err)
{
    int first = 1;
    csv_header_fields(f, t, &first);
    fputc('\n', f);
    return ferror(f) ? io_fail(f, err) : CB_OK;
}

static void csv_row_fields(FILE *f, const cb_field_table *t, const void *rec, int *first)
{
    char buf[512];
    for (size_t i = 0; i < t->n; i++) {
        const cb_field *fd = &t->fields[i];
        if (!visible(fd, CB_FIELD_NO_CSV) || fd->type == CB_FIELD_ARRAY)
            continue;
        if (fd->type == CB_FIELD_OBJECT) {
            csv_row_fields(f, fd->sub, at(rec, fd->offset), first);
            continue;
        }
        if (!*first)
            fputc(',', f);
        *first = 0;
        scalar_text(t, fd, rec, buf, sizeof buf);
        csv_cell(f, buf);
    }
}

cb_status cb_csv_write_row(FILE *f, const cb_field_table *t, const void *record, cb_error *err)
{
    int first = 1;
    csv_row_fields(f, t, record, &first);
    fputc('\n', f);
    return ferror(f) ? io_fail(f, err) : CB_OK;
}

cb_status cb_csv_write(FILE *f, const cb_field_table *t, const void *records, size_t n,
                       cb_error *err)
{
    cb_status st = cb_csv_write_header(f, t, err);
    for (size_t i = 0; st == CB_OK && i < n; i++)
        st = cb_csv_write_row(f, t, at(records, i * t->record_size), err);
    return st;
}

/* ---- JSON --------------------------------------------------------------- */

struct cb_json {
    json_t *root;
};

json_t *cb_json_real_value(double v)
{
    return isfinite(v) ? json_real(v) : json_null();
}

static json_t *record_json(const cb_field_table *t, const void *rec);

static json_t *field_json(const cb_field_table *t, const cb_field *f, const void *rec)
{
    switch (f->type) {
    case CB_FIELD_REAL:
        return cb_json_real_value(cb_field_value(t, f, rec));
    case CB_FIELD_INT:
        return cb_field_has_value(t, f, rec) ? json_integer((json_int_t)cb_field_value(t, f, rec))
                                             : json_null();
    case CB_FIELD_BOOL:
        return cb_field_has_value(t, f, rec) ? json_boolean(cb_field_value(t, f, rec) != 0.0)
                                             : json_null();
    case CB_FIELD_TEXT:
        return cb_field_has_value(t, f, rec) ? json_string(cb_field_text(t, f, rec)) : json_null();
    case CB_FIELD_OBJECT:
        return record_json(f->sub, at(rec, f->offset));
    case CB_FIELD_ARRAY: {
        json_t *a = json_array();
        const void *items;
        int count;
        memcpy(&items, at(rec, f->offset), sizeof items);
        memcpy(&count, at(rec, f->count_offset), sizeof count);
        for (int k = 0; items && k < count; k++)
            json_array_append_new(a, record_json(f->sub, at(items, (size_t)k * f->sub->record_size)));
        return a;
    }
    }
    return json_null();
}

static json_t *record_json(const cb_field_table *t, const void *rec)
{
    json_t *o = json_object();
    for (size_t i = 0; i < t->n; i++) {
        const cb_field *f = &t->fields[i];
        if (!visible(f, CB_FIELD_NO_JSON))
            continue;
        if ((f->flags & CB_FIELD_OMIT_EMPTY) && f->type == CB_FIELD_TEXT &&
            cb_field_text(t, f, rec)[0] == '\0')
            continue;
        json_t *target = o;
        if (f->group) {
            target = json_object_get(o, f->group);
            if (!target) {
                target = json_object();
                json_object_set_new(o, f->group, target);
            }
        }
        json_object_set_new(target, f->json_key ? f->json_key : f->name, field_json(t, f, rec));
    }
    return o;
}

json_t *cb_json_record_value(const cb_field_table *t, const void *record)
{
    return record_json(t, record);
}

cb_json *cb_json_new(void)
{
    cb_json *j = malloc(sizeof *j);
    if (!j)
        return NULL;
    j->root = json_object();
    if (!j->root) {
        free(j);
        return NULL;
    }
    return j;
}

void cb_json_free(cb_json *j)
{
    if (!j)
        return;
    json_decref(j->root);
    free(j);
}

json_t *cb_json_root(cb_json *j) { return j ? j->root : NULL; }

static cb_status put(cb_json *j, const char *key, json_t *v)
{
    if (!j || !key || !v || json_object_set_new(j->root, key, v) != 0)
        return CB_ERR_NOMEM;
    return CB_OK;
}

cb_status cb_json_add_record(cb_json *j, const char *key, const cb_field_table *t,
                             const void *record, cb_error *err)
{
    json_t *o = record_json(t, record);
    if (!o)
        return cb_error_set(err, CB_ERR_NOMEM, "out of memory");
    if (key)
        return put(j, key, o) == CB_OK ? CB_OK : cb_error_set(err, CB_ERR_NOMEM, "out of memory");
    if (json_object_update(j->root, o) != 0) {
        json_decref(o);
        return cb_error_set(err, CB_ERR_NOMEM, "out of memory");
    }
    json_decref(o);
    return CB_OK;
}

cb_status cb_json_add_records(cb_json *j, const char *key, const cb_field_table *t,
                              const void *records, size_t n, cb_error *err)
{
    json_t *a = json_array();
    for (size_t i = 0; a && i < n; i++)
        json_array_append_new(a, record_json(t, at(records, i * t->record_size)));
    if (!a || put(j, key, a) != CB_OK)
        return cb_error_set(err, CB_ERR_NOMEM, "out of memory");
    return CB_OK;
}

cb_status cb_json_add_text(cb_json *j, const char *key, const char *value)
{
    return put(j, key, value ? json_string(value) : json_null());
}

cb_status cb_json_add_real(cb_json *j, const char *key, double value)
{
    return put(j, key, cb_json_real_value(value));
}

cb_status cb_json_add_int(cb_json *j, const char *key, long long value)
{
    return put(j, key, json_integer((json_int_t)value));
}

cb_status cb_json_add_bool(cb_json *j, const char *key, int value)
{
    return put(j, key, json_boolean(value));
}

cb_status cb_json_add_texts(cb_json *j, const char *key, const char *const *values, size_t n)
{
    json_t *a = json_array();
    for (size_t i = 0; a && i < n; i++)
        json_array_append_new(a, json_string(values[i]));
    return put(j, key, a);
}

#define JSON_FLAGS (JSON_INDENT(2) | JSON_PRESERVE_ORDER | JSON_REAL_PRECISION(10))

char *cb_json_dumps(const cb_json *j)
{
    return j ? json_dumps(j->root, JSON_FLAGS) : NULL;
}

cb_status cb_json_write(FILE *f, const cb_json *j, cb_error *err)
{
    char *s = cb_json_dumps(j);
    if (!s)
        return cb_error_set(err, CB_ERR_NOMEM, "JSON encoding failed");
    errno = 0;
    const int bad = fputs(s, f) < 0 || fputc('\n', f) == EOF || fflush(f) != 0;
    free(s);
    return bad ? io_fail(f, err) : CB_OK;
}

/* ---- text --------------------------------------------------------------- */

static void text_fields(FILE *f, const cb_field_table *t, const void *rec, int indent)
{
    char buf[512];
    for (size_t i = 0; i < t->n; i++) {
        const cb_field *fd = &t->fields[i];
        if (!visible(fd, CB_FIELD_NO_TEXT))
            continue;
        if (fd->type == CB_FIELD_OBJECT) {
            fprintf(f, "%*s%s\n", indent, "", fd->name);
            text_fields(f, fd->sub, at(rec, fd->offset), indent + 2);
            continue;
        }
        if (fd->type == CB_FIELD_ARRAY) {
            const void *items;
            int count;
            memcpy(&items, at(rec, fd->offset), sizeof items);
            memcpy(&count, at(rec, fd->count_offset), sizeof count);
            fprintf(f, "%*s%s (%d)\n", indent, "", fd->name, count);
            for (int k = 0; items && k < count; k++) {
                const void *r = at(items, (size_t)k * fd->sub->record_size);
                fprintf(f, "%*s", indent + 2, "");
                for (size_t c = 0; c < fd->sub->n; c++) {
                    const cb_field *sf = &fd->sub->fields[c];
                    if (sf->type == CB_FIELD_ARRAY || sf->type == CB_FIELD_OBJECT ||
                        !visible(sf, CB_FIELD_NO_TEXT))
                        continue;
                    scalar_text(fd->sub, sf, r, buf, sizeof buf);
                    fprintf(f, "%s%s %s", c ? "  " : "", sf->name, buf[0] ? buf : "-");
                }
                fputc('\n', f);
            }
            continue;
        }
        if ((fd->flags & CB_FIELD_OMIT_EMPTY) && fd->type == CB_FIELD_TEXT &&
            cb_field_text(t, fd, rec)[0] == '\0')
            continue;
        scalar_text(t, fd, rec, buf, sizeof buf);
        const int pad = 28 - indent > 8 ? 28 - indent : 8;
        fprintf(f, "%*s%-*s %14s %s\n", indent, "", pad, fd->name, buf[0] ? buf : "-",
                buf[0] ? fd->unit : "");
    }
}

cb_status cb_text_write(FILE *f, const cb_field_table *t, const void *record, int indent,
                        cb_error *err)
{
    errno = 0;
    text_fields(f, t, record, indent);
    return ferror(f) ? io_fail(f, err) : CB_OK;
}

static void md_cell(FILE *f, const char *s)
{
    for (; s && *s; s++) {
        if (*s == '|')
            fputc('\\', f);
        fputc(*s, f);
    }
}

/* Status names of a `when` mask. */
static void when_text(const cb_field_table *t, const cb_field *f, char *buf, size_t n)
{
    if (!f->when || !t->has_status) {
        snprintf(buf, n, "all");
        return;
    }
    buf[0] = '\0';
    size_t len = 0;
    for (int s = 0; s < 32; s++)
        if (f->when & (1u << s)) {
            const char *name = t->status_name ? t->status_name(s) : "?";
            int w = snprintf(buf + len, n - len, "%s%s", len ? ", " : "", name);
            if (w < 0 || (size_t)w >= n - len)
                break;
            len += (size_t)w;
        }
}

static void md_rows(FILE *f, const cb_field_table *t, const char *prefix)
{
    char when[256];
    for (size_t i = 0; i < t->n; i++) {
        const cb_field *fd = &t->fields[i];
        if (fd->type == CB_FIELD_OBJECT || fd->type == CB_FIELD_ARRAY) {
            char p[128];
            snprintf(p, sizeof p, "%s%s%s", prefix, fd->name, fd->type == CB_FIELD_ARRAY ? "[]." : ".");
            fprintf(f, "| `%s%s` | | all | ", prefix, fd->name);
            md_cell(f, fd->description);
            fputs(" |\n", f);
            md_rows(f, fd->sub, p);
            continue;
        }
        when_text(t, fd, when, sizeof when);
        const char *key = fd->json_key && fd->group ? fd->json_key : fd->name;
        fprintf(f, "| `%s%s%s%s` | ", prefix, fd->group ? fd->group : "", fd->group ? "." : "",
                fd->group ? key : fd->name);
        md_cell(f, fd->unit);
        fprintf(f, " | %s | ", when);
        md_cell(f, fd->description);
        fputs(" |\n", f);
    }
}

cb_status cb_fields_write_markdown(FILE *f, const cb_field_table *t, cb_error *err)
{
    errno = 0;
    fputs("| field | unit | statuses with a value | description |\n|---|---|---|---|\n", f);
    md_rows(f, t, "");
    return ferror(f) ? io_fail(f, err) : CB_OK;
}

/* ---- temporary files of this process ----------------------------------------
 * A fixed table, so that a signal handler can walk it: a slot is claimed
 * (FREE -> BUSY) by compare-and-swap, its path written, then published
 * (ACTIVE). cb_output_cleanup unlinks the ACTIVE paths, which only needs
 * atomic loads and unlink(2). A path is unregistered after its rename or
 * removal, so a signal between the two finds a name that is gone. With
 * every slot taken a file is still written, only not removed on a signal. */

#define TEMP_SLOTS 128
#define SLOT_FREE 0
#define SLOT_BUSY 1
#define SLOT_ACTIVE 2

typedef struct temp_slot {
    atomic_int state;
    pid_t pid; /* the process that made it (a forked child leaves it alone) */
    char path[CB_FILE_TARGET_MAX + 32];
} temp_slot;

static temp_slot temps[TEMP_SLOTS];
static atomic_int gnuplot_child; /* pid of a running renderer, 0 when none */

/* The signals are held only in the thread that makes a temporary file, so
 * the handler can run meanwhile in another thread of the process (an
 * OpenMP worker, or wherever valgrind delivers it) and miss a file made
 * but not yet registered; and the thread that made it runs on while the
 * handler cleans up, and could make another after the walk. So: a thread
 * makes a temporary file or starts a renderer only inside
 * cb_output_enter/leave, and cb_output_cleanup first closes the door
 * (`dying`: no new one) then waits for the threads inside (`creating`) to
 * register theirs. Sequentially consistent atomics: an entering thread
 * either sees `dying` or is seen by the cleanup as `creating`. */
static atomic_int dying;
static atomic_int creating;

int cb_output_enter(void)
{
    atomic_fetch_add(&creating, 1);
    if (atomic_load(&dying)) {
        atomic_fetch_sub(&creating, 1);
        return 0;
    }
    return 1;
}

void cb_output_leave(void) { atomic_fetch_sub(&creating, 1); }

int cb_temp_register(const char *path)
{
    for (int i = 0; i < TEMP_SLOTS; i++) {
        int expect = SLOT_FREE;
        if (atomic_compare_exchange_strong(&temps[i].state, &expect, SLOT_BUSY)) {
            snprintf(temps[i].path, sizeof temps[i].path, "%s", path);
            temps[i].pid = getpid();
            atomic_store(&temps[i].state, SLOT_ACTIVE);
            return i;
        }
    }
    return -1;
}

void cb_temp_unregister(int slot)
{
    if (slot >= 0 && slot < TEMP_SLOTS)
        atomic_store(&temps[slot].state, SLOT_FREE);
}

void cb_output_child(long pid) { atomic_store(&gnuplot_child, (int)pid); }

void cb_output_signals(sigset_t *set)
{
    sigemptyset(set);
    sigaddset(set, SIGINT);
    sigaddset(set, SIGTERM);
    sigaddset(set, SIGHUP);
    sigaddset(set, SIGQUIT);
    sigaddset(set, SIGPIPE);
}

/* ---- locks held by this process ---------------------------------------------- */

#define LOCK_SLOTS 16
#define LOCK_FILE ".camboost.lock"

typedef struct lock_slot {
    atomic_int state; /* as temp slots */
    pid_t pid;        /* the holder (a forked child does not hold it) */
    int fd, refs;
    dev_t dev;
    ino_t ino;
    char path[1200];
} lock_slot;

static lock_slot locks[LOCK_SLOTS];
static pthread_mutex_t locks_mutex = PTHREAD_MUTEX_INITIALIZER;

void cb_output_cleanup(void)
{
    atomic_store(&dying, 1);
    /* a thread between making a file and registering it finishes within
     * microseconds; 2 s bounds the wait should one hang in the file
     * system (nanosleep is async-signal-safe) */
    for (int i = 0; i < 2000 && atomic_load(&creating) > 0; i++)
        nanosleep(&(struct timespec){0, 1000000}, NULL);
    const pid_t child = (pid_t)atomic_load(&gnuplot_child);
    if (child > 0) {
        kill(child, SIGKILL);
        while (waitpid(child, NULL, 0) < 0 && errno == EINTR)
            ;
    }
    const pid_t self = getpid();
    for (int i = 0; i < TEMP_SLOTS; i++)
        if (atomic_load(&temps[i].state) == SLOT_ACTIVE && temps[i].pid == self)
            unlink(temps[i].path);
    /* the locks are still held (the fds stay open until the process ends),
     * so removing their files here is safe: a process waiting on the old
     * file sees it gone and starts over */
    for (int i = 0; i < LOCK_SLOTS; i++)
        if (atomic_load(&locks[i].state) == SLOT_ACTIVE && locks[i].pid == self)
            unlink(locks[i].path);
}

/* ---- files -------------------------------------------------------------- */

static const char *file_kind(mode_t m)
{
    if (S_ISDIR(m))
        return "a directory";
    if (S_ISCHR(m))
        return "a character device";
    if (S_ISBLK(m))
        return "a block device";
    if (S_ISFIFO(m))
        return "a FIFO";
    if (S_ISSOCK(m))
        return "a socket";
    return "not a regular file";
}

cb_status cb_output_target(const char *path, char *target, size_t n, mode_t *mode,
                           cb_error *err)
{
    *mode = 0;
    if (!path || !path[0])
        return cb_error_set(err, CB_ERR_INPUT, "output path is empty");
    struct stat st;
    if (lstat(path, &st) != 0) {
        if (errno != ENOENT)
            return cb_error_set(err, CB_ERR_FILE, "cannot write %s: %s", path, strerror(errno));
        /* a new file */
        if (snprintf(target, n, "%s", path) >= (int)n)
            return cb_error_set(err, CB_ERR_INPUT, "output path too long: %s", path);
        return CB_OK;
    }
    if (S_ISLNK(st.st_mode)) {
        char *real = realpath(path, NULL);
        if (!real) {
            const int e = errno;
            char to[1024];
            const ssize_t k = readlink(path, to, sizeof to - 1);
            to[k > 0 ? k : 0] = '\0';
            if (e == ENOENT)
                return cb_error_set(err, CB_ERR_FILE,
                                    "cannot write %s: a symbolic link to a missing file (%s)",
                                    path, to);
            return cb_error_set(err, CB_ERR_FILE, "cannot write %s: symbolic link to %s: %s",
                                path, to, strerror(e));
        }
        const int fits = snprintf(target, n, "%s", real) < (int)n;
        free(real);
        if (!fits)
            return cb_error_set(err, CB_ERR_INPUT, "output path too long: %s", path);
        if (stat(target, &st) != 0)
            return cb_error_set(err, CB_ERR_FILE, "cannot write %s: %s", path, strerror(errno));
    } else if (snprintf(target, n, "%s", path) >= (int)n) {
        return cb_error_set(err, CB_ERR_INPUT, "output path too long: %s", path);
    }
    if (!S_ISREG(st.st_mode))
        return cb_error_set(err, CB_ERR_FILE, "cannot write %s: %s, not a regular file", path,
                            file_kind(st.st_mode));
    if (access(target, W_OK) != 0)
        return cb_error_set(err, CB_ERR_FILE, "cannot write %s: %s", path, strerror(errno));
    *mode = st.st_mode & 07777;
    return CB_OK;
}

cb_status cb_file_open(cb_file *o, const char *path, cb_error *err)
{
    memset(o, 0, sizeof *o);
    o->slot = -1;
    if (!path || snprintf(o->path, sizeof o->path, "%s", path) >= (int)sizeof o->path)
        return cb_error_set(err, CB_ERR_INPUT, "output path too long: %s", path ? path : "");
    mode_t mode;
    cb_status st = cb_output_target(path, o->target, sizeof o->target, &mode, err);
    if (st != CB_OK)
        return st;
    snprintf(o->tmp, sizeof o->tmp, "%s.partial-XXXXXX", o->target);
    /* signals held while the name is made and registered: a handler never
     * misses a temporary file */
    sigset_t all, old;
    cb_output_signals(&all);
    pthread_sigmask(SIG_BLOCK, &all, &old);
    if (!cb_output_enter()) {
        pthread_sigmask(SIG_SETMASK, &old, NULL);
        o->tmp[0] = '\0';
        return cb_error_set(err, CB_ERR_FILE, "cannot write %s: the process is ending (signal)", path);
    }
    int fd = mkstemp(o->tmp);
    const int e = errno;
    if (fd >= 0)
        o->slot = cb_temp_register(o->tmp);
    cb_output_leave();
    pthread_sigmask(SIG_SETMASK, &old, NULL);
    if (fd < 0) {
        o->tmp[0] = '\0';
        return cb_error_set(err, CB_ERR_FILE, "cannot write %s: %s", path, strerror(e));
    }
    /* mkstemp makes 0600: a new output file is as readable as any other,
     * a replaced one keeps its permissions */
    if (!mode) {
        mode = umask(0);
        umask(mode);
        mode = 0666 & ~mode;
    }
    (void)fchmod(fd, mode);
    o->f = fdopen(fd, "w");
    if (!o->f) {
        const int e2 = errno;
        close(fd);
        remove(o->tmp);
        cb_temp_unregister(o->slot);
        o->slot = -1;
        o->tmp[0] = '\0';
        return cb_error_set(err, CB_ERR_FILE, "cannot write %s: %s", path, strerror(e2));
    }
    return CB_OK;
}

cb_status cb_file_open_closed(cb_file *o, const char *path, cb_error *err)
{
    cb_status st = cb_file_open(o, path, err);
    if (st == CB_OK && fclose(o->f) != 0) {
        const int e = errno;
        o->f = NULL;
        cb_file_abort(o);
        return cb_error_set(err, CB_ERR_FILE, "cannot write %s: %s", path, strerror(e));
    }
    o->f = NULL;
    return st;
}

cb_status cb_file_commit(cb_file *o, cb_error *err)
{
    if (!o->tmp[0])
        return cb_error_set(err, CB_ERR_FILE, "cannot write %s: not open", o->path);
    int bad = 0, e = 0;
    if (o->f) {
        errno = 0;
        bad = ferror(o->f) || fflush(o->f) != 0;
        e = errno;
        if (fclose(o->f) != 0 && !bad) {
            bad = 1;
            e = errno;
        }
        o->f = NULL;
    }
    if (!bad && rename(o->tmp, o->target) != 0) {
        bad = 1;
        e = errno;
    }
    if (bad)
        remove(o->tmp);
    cb_temp_unregister(o->slot);
    o->slot = -1;
    o->tmp[0] = '\0';
    if (bad)
        return cb_error_set(err, CB_ERR_FILE, "cannot write %s: %s", o->path,
                            strerror(e ? e : EIO));
    return CB_OK;
}

void cb_file_abort(cb_file *o)
{
    if (o->f) {
        fclose(o->f);
        o->f = NULL;
    }
    if (o->tmp[0]) {
        remove(o->tmp);
        cb_temp_unregister(o->slot);
        o->slot = -1;
        o->tmp[0] = '\0';
    }
}

cb_status cb_mkdir(const char *dir, cb_error *err)
{
    char buf[1024];
    if (!dir || !dir[0])
        return cb_error_set(err, CB_ERR_INPUT, "directory path is empty");
    if (snprintf(buf, sizeof buf, "%s", dir) >= (int)sizeof buf)
        return cb_error_set(err, CB_ERR_INPUT, "directory path too long: %s", dir);
    for (char *p = buf + 1; *p; p++) {
        if (*p != '/')
            continue;
        *p = '\0';
        if (mkdir(buf, 0777) != 0 && errno != EEXIST)
            return cb_error_set(err, CB_ERR_FILE, "cannot create %s: %s", buf, strerror(errno));
        *p = '/';
    }
    if (mkdir(buf, 0777) != 0 && errno != EEXIST)
        return cb_error_set(err, CB_ERR_FILE, "cannot create %s: %s", buf, strerror(errno));
    struct stat st;
    if (stat(buf, &st) != 0 || !S_ISDIR(st.st_mode))
        return cb_error_set(err, CB_ERR_FILE, "cannot create %s: not a directory", buf);
    return CB_OK;
}

/* ---- output directory locks ------------------------------------------------- */

/* The pid recorded in an open lock file, 0 if none. */
static long lock_owner(int fd)
{
    char buf[32];
    const ssize_t k = pread(fd, buf, sizeof buf - 1, 0);
    if (k <= 0)
        return 0;
    buf[k] = '\0';
    char *end;
    const long pid = strtol(buf, &end, 10);
    return pid > 0 && (*end == '\n' || *end == '\0') ? pid : 0;
}

cb_status cb_output_lock(const char *dir, cb_dir_lock *lock, cb_error *err)
{
    lock->slot = -1;
    cb_status st = cb_mkdir(dir, err);
    if (st != CB_OK)
        return st;
    char path[1200];
    if (snprintf(path, sizeof path, "%s/" LOCK_FILE, dir) >= (int)sizeof path)
        return cb_error_set(err, CB_ERR_INPUT, "directory path too long: %s", dir);
    for (int attempt = 0; attempt < 100; attempt++) {
        int fd = open(path, O_RDWR | O_CREAT | O_CLOEXEC | O_NOFOLLOW | O_NOCTTY, 0666);
        if (fd < 0 && errno == EACCES)
            fd = open(path, O_RDONLY | O_CLOEXEC | O_NOFOLLOW | O_NOCTTY);
        if (fd < 0)
            return cb_error_set(err, CB_ERR_FILE, "cannot lock %s: %s: %s", dir, path,
                                strerror(errno));
        struct stat sb;
        if (fstat(fd, &sb) != 0 || !S_ISREG(sb.st_mode)) {
            close(fd);
            return cb_error_set(err, CB_ERR_FILE, "cannot lock %s: %s is not a regular file",
                                dir, path);
        }
        /* held by this process already: count it */
        pthread_mutex_lock(&locks_mutex);
        for (int i = 0; i < LOCK_SLOTS; i++)
            if (atomic_load(&locks[i].state) == SLOT_ACTIVE && locks[i].pid == getpid() &&
                locks[i].dev == sb.st_dev && locks[i].ino == sb.st_ino) {
                locks[i].refs++;
                pthread_mutex_unlock(&locks_mutex);
                close(fd);
                lock->slot = i;
                return CB_OK;
            }
        pthread_mutex_unlock(&locks_mutex);
        if (flock(fd, LOCK_EX | LOCK_NB) != 0) {
            const int e = errno;
            const long owner = e == EWOULDBLOCK ? lock_owner(fd) : 0;
            close(fd);
            if (e != EWOULDBLOCK)
                return cb_error_set(err, CB_ERR_FILE, "cannot lock %s: %s", dir, strerror(e));
            if (owner)
                return cb_error_set(err, CB_ERR_FILE,
                                    "%s is in use by another camboost run (pid %ld)", dir, owner);
            return cb_error_set(err, CB_ERR_FILE, "%s is in use by another camboost run", dir);
        }
        /* the file may have been removed by its last holder between our
         * open and our lock: then lock the new one */
        struct stat now;
        if (stat(path, &now) != 0 || now.st_dev != sb.st_dev || now.st_ino != sb.st_ino) {
            close(fd);
            continue;
        }
        if (ftruncate(fd, 0) == 0) {
            char pid[32];
            const int k = snprintf(pid, sizeof pid, "%ld\n", (long)getpid());
            (void)!pwrite(fd, pid, (size_t)k, 0);
        }
        pthread_mutex_lock(&locks_mutex);
        int slot = -1;
        for (int i = 0; i < LOCK_SLOTS && slot < 0; i++) {
            int expect = SLOT_FREE;
            if (atomic_compare_exchange_strong(&locks[i].state, &expect, SLOT_BUSY))
                slot = i;
        }
        if (slot < 0) {
            pthread_mutex_unlock(&locks_mutex);
            unlink(path);
            close(fd);
            return cb_error_set(err, CB_ERR_FILE, "cannot lock %s: more than %d directories "
                                "locked at once", dir, LOCK_SLOTS);
        }
        lock_slot *l = &locks[slot];
        l->fd = fd;
        l->pid = getpid();
        l->refs = 1;
        l->dev = sb.st_dev;
        l->ino = sb.st_ino;
        snprintf(l->path, sizeof l->path, "%s", path);
        atomic_store(&l->state, SLOT_ACTIVE);
        pthread_mutex_unlock(&locks_mutex);
        lock->slot = slot;
        return CB_OK;
    }
    return cb_error_set(err, CB_ERR_FILE, "cannot lock %s: its lock file keeps changing", dir);
}

void cb_output_unlock(cb_dir_lock *lock)
{
    if (!lock || lock->slot < 0 || lock->slot >= LOCK_SLOTS)
        return;
    pthread_mutex_lock(&locks_mutex);
    lock_slot *l = &locks[lock->slot];
    if (atomic_load(&l->state) == SLOT_ACTIVE && l->pid == getpid() && --l->refs == 0) {
        atomic_store(&l->state, SLOT_BUSY);
        /* removed while still held, then released */
        unlink(l->path);
        close(l->fd);
        atomic_store(&l->state, SLOT_FREE);
    }
    pthread_mutex_unlock(&locks_mutex);
    lock->slot = -1;
}

cb_status cb_path_join(char *buf, size_t n, const char *dir, const char *name, cb_error *err)
{
    if (snprintf(buf, n, "%s/%s", dir, name) >= (int)n)
        return cb_error_set(err, CB_ERR_INPUT, "path too long: %s/%s", dir, name);
    return CB_OK;
}

void cb_write_options_default(cb_write_options *o)
{
    memset(o, 0, sizeof *o);
    o->plots = 1;
}

void cb_write_report_add(cb_write_report *r, const char *name)
{
    if (r && r->nfiles < CB_WRITE_MAX_FILES)
        snprintf(r->files[r->nfiles++], sizeof r->files[0], "%s", name);
}

void cb_write_report_warn(cb_write_report *r, const char *fmt, ...)
{
    if (!r || r->warning[0])
        return;
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(r->warning, sizeof r->warning, fmt, ap);
    va_end(ap);
}

void cb_write_report_add_sub(cb_write_report *r, const char *sub, const cb_write_report *s,
                             int each_file)
{
    char name[64];
    if (!each_file) {
        snprintf(name, sizeof name, "%s/ (%zu files)", sub, s->nfiles);
        cb_write_report_add(r, name);
    }
    for (size_t i = 0; each_file && i < s->nfiles; i++) {
        snprintf(name, sizeof name, "%s/%.50s", sub, s->files[i]);
        cb_write_report_add(r, name);
    }
    cb_write_report_warn(r, "%s", s->warning);
}

void cb_write_begin(cb_write_frame *w, const cb_write_options **o, cb_write_report **rep)
{
    if (!*o) {
        cb_write_options_default(&w->options);
        *o = &w->options;
    }
    if (!*rep)
        *rep = &w->report;
    memset(*rep, 0, sizeof **rep);
}

cb_status cb_table_file_write(const char *dir, const char *name, const cb_field_table *t,
                              const void *records, size_t n, cb_write_report *rep,
                              cb_error *err)
{
    char path[1100];
    cb_status st = cb_path_join(path, sizeof path, dir, name, err);
    if (st != CB_OK)
        return st;
    cb_file o;
    if ((st = cb_file_open(&o, path, err)) != CB_OK)
        return st;
    st = cb_csv_write(o.f, t, records, n, err);
    if (st != CB_OK) {
        cb_file_abort(&o);
        return st;
    }
    if ((st = cb_file_commit(&o, err)) == CB_OK)
        cb_write_report_add(rep, name);
    return st;
}
