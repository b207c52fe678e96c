/* Outputs are never clobbered, never half-written, never silently lost:
 * what cb_file may replace (a regular file, through a symbolic link) and
 * what it refuses (a directory, device, FIFO, socket, a dangling link),
 * the removal of temporary files on a signal, the output directory lock
 * between processes, and pictures that are complete or absent. */
#include <errno.h>
#include <pthread.h>
#include <fcntl.h>
#include <setjmp.h>
#include <signal.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <dirent.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <cmocka.h>

#include "camboost/output.h"
#include "plot.h"

static char dir[64];

static int setup(void **state)
{
    (void)state;
    snprintf(dir, sizeof dir, "/tmp/cb_safety_XXXXXX");
    return mkdtemp(dir) ? 0 : -1;
}

static int teardown(void **state)
{
    (void)state;
    char cmd[128];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
    return system(cmd) == 0 ? 0 : -1;
}

static void in_dir(char *buf, size_t n, const char *name)
{
    snprintf(buf, n, "%s/%s", dir, name);
}

/* Entries of a directory whose name contains part (NULL: every entry but
 * . and ..). */
static int count(const char *d, const char *part)
{
    DIR *h = opendir(d);
    assert_non_null(h);
    int n = 0;
    struct dirent *e;
    while ((e = readdir(h)))
        if (strcmp(e->d_name, ".") && strcmp(e->d_name, "..") &&
            (!part || strstr(e->d_name, part)))
            n++;
    closedir(h);
    return n;
}

static void slurp(const char *path, char *buf, size_t n)
{
    FILE *f = fopen(path, "r");
    assert_non_null(f);
    const size_t k = fread(buf, 1, n - 1, f);
    buf[k] = '\0';
    fclose(f);
}

static void write_file(const char *path, const char *text)
{
    cb_file o;
    cb_error err;
    assert_int_equal(cb_file_open(&o, path, &err), CB_OK);
    fputs(text, o.f);
    assert_int_equal(cb_file_commit(&o, &err), CB_OK);
}

/* A symbolic link is written through: the file it names gets the new
 * content, the link stays a link, and the temporary file is made beside the
 * file replaced (another directory here), not beside the link. */
static void test_symlink_written_through(void **state)
{
    (void)state;
    char sub[128], real[160], link[128], buf[64];
    in_dir(sub, sizeof sub, "elsewhere");
    assert_int_equal(mkdir(sub, 0777), 0);
    snprintf(real, sizeof real, "%s/real.csv", sub);
    in_dir(link, sizeof link, "link.csv");
    FILE *f = fopen(real, "w");
    fputs("old\n", f);
    fclose(f);
    assert_int_equal(symlink("elsewhere/real.csv", link), 0);

    cb_file o;
    cb_error err;
    assert_int_equal(cb_file_open(&o, link, &err), CB_OK);
    assert_int_equal(count(sub, ".partial-"), 1); /* beside the target */
    assert_int_equal(count(dir, ".partial-"), 0);
    fputs("new\n", o.f);
    assert_int_equal(cb_file_commit(&o, &err), CB_OK);

    struct stat st;
    assert_int_equal(lstat(link, &st), 0);
    assert_true(S_ISLNK(st.st_mode));
    slurp(real, buf, sizeof buf);
    assert_string_equal(buf, "new\n");
    assert_int_equal(count(sub, ".partial-"), 0);
}

/* A link to a missing file is refused (it names the link and the target),
 * and nothing is created at either end. */
static void test_dangling_symlink_refused(void **state)
{
    (void)state;
    char link[128];
    in_dir(link, sizeof link, "dangling.csv");
    assert_int_equal(symlink("nowhere/missing.csv", link), 0);
    cb_file o;
    cb_error err;
    assert_int_equal(cb_file_open(&o, link, &err), CB_ERR_FILE);
    assert_non_null(strstr(err.message, link));
    assert_non_null(strstr(err.message, "missing"));
    assert_int_equal(count(dir, NULL), 1);
    cb_file_abort(&o); /* safe after a failed open */
}

/* Expect cb_file_open(path) refused with a message naming path and kind,
 * the object there left as it was. */
static void expect_refused(const char *path, const char *kind, mode_t type)
{
    cb_file o;
    cb_error err;
    assert_int_equal(cb_file_open(&o, path, &err), CB_ERR_FILE);
    assert_non_null(strstr(err.message, path));
    assert_non_null(strstr(err.message, kind));
    struct stat st;
    assert_int_equal(lstat(path, &st), 0);
    assert_int_equal(st.st_mode & S_IFMT, type);
}

/* A directory, a FIFO, a character device and a socket are never replaced
 * by a regular file (the temporary-file-and-rename path replaced a device
 * node when pointed at one); a link to a FIFO is refused as a FIFO. */
static void test_special_targets_refused(void **state)
{
    (void)state;
    char p[128], link[128];
    in_dir(p, sizeof p, "adir");
    assert_int_equal(mkdir(p, 0777), 0);
    expect_refused(p, "a directory", S_IFDIR);

    in_dir(p, sizeof p, "fifo");
    assert_int_equal(mkfifo(p, 0666), 0);
    expect_refused(p, "a FIFO", S_IFIFO);
    in_dir(link, sizeof link, "to_fifo");
    assert_int_equal(symlink("fifo", link), 0);
    {
        cb_file o;
        cb_error err;
        assert_int_equal(cb_file_open(&o, link, &err), CB_ERR_FILE);
        assert_non_null(strstr(err.message, "a FIFO"));
    }

    expect_refused("/dev/null", "a character device", S_IFCHR);
    assert_int_equal(count("/dev", "null.partial-"), 0);

    char sp[96]; /* fits sun_path */
    in_dir(sp, sizeof sp, "sock");
    const int s = socket(AF_UNIX, SOCK_STREAM, 0);
    assert_true(s >= 0);
    struct sockaddr_un a = {.sun_family = AF_UNIX};
    memcpy(a.sun_path, sp, strlen(sp) + 1);
    assert_int_equal(bind(s, (struct sockaddr *)&a, sizeof a), 0);
    expect_refused(sp, "a socket", S_IFSOCK);
    close(s);

    /* nothing but the objects made here */
    assert_int_equal(count(dir, ".partial-"), 0);
}

/* An empty path is bad input, not a file error. */
static void test_empty_path(void **state)
{
    (void)state;
    cb_file o;
    cb_error err;
    assert_int_equal(cb_file_open(&o, "", &err), CB_ERR_INPUT);
}

/* A file replaced keeps its permissions (mkstemp's 0600 is not what the
 * user gave it); a new one gets 0666 less the umask. */
static void test_permissions_kept(void **state)
{
    (void)state;
    char p[128];
    in_dir(p, sizeof p, "kept.csv");
    write_file(p, "one\n");
    assert_int_equal(chmod(p, 0640), 0);
    write_file(p, "two\n");
    struct stat st;
    assert_int_equal(stat(p, &st), 0);
    assert_int_equal(st.st_mode & 07777, 0640);

    const mode_t mask = umask(022);
    in_dir(p, sizeof p, "new.csv");
    write_file(p, "x\n");
    umask(mask);
    assert_int_equal(stat(p, &st), 0);
    assert_int_equal(st.st_mode & 07777, 0644);
}

/* Two writers of one target (two runs into one directory) get different
 * temporary names, and the target is one writer's whole text, never a mix. */
static void test_two_writers_never_mix(void **state)
{
    (void)state;
    char p[128], buf[256];
    in_dir(p, sizeof p, "shared.csv");
    cb_file a, b;
    cb_error err;
    assert_int_equal(cb_file_open(&a, p, &err), CB_OK);
    assert_int_equal(cb_file_open(&b, p, &err), CB_OK);
    assert_string_not_equal(a.tmp, b.tmp);
    for (int i = 0; i < 10; i++) {
        fputs("a,a,a\n", a.f);
        fputs("b,b,b\n", b.f);
    }
    assert_int_equal(cb_file_commit(&a, &err), CB_OK);
    assert_int_equal(cb_file_commit(&b, &err), CB_OK);
    slurp(p, buf, sizeof buf);
    assert_null(strchr(buf, 'a'));
    assert_int_equal(strlen(buf), 60);
    assert_int_equal(count(dir, ".partial-"), 0);
}

/* cb_output_cleanup (what the CLI's signal handler calls) removes every
 * temporary file still open and nothing else; the writers can still be
 * aborted afterwards, and no new temporary file is made (the process is
 * ending). In a child process, since the cleanup is for good; its checks
 * are its exit code (the step that failed). */
static int cleanup_child(void)
{
    char p1[128], p2[128], p3[128], done[128];
    in_dir(p1, sizeof p1, "one.csv");
    in_dir(p2, sizeof p2, "two.csv");
    in_dir(p3, sizeof p3, "three.csv");
    in_dir(done, sizeof done, "done.csv");
    cb_file a, b, c, d;
    cb_error err;
    if (cb_file_open(&d, done, &err) != CB_OK || fputs("complete\n", d.f) < 0 ||
        cb_file_commit(&d, &err) != CB_OK)
        return 1;
    if (cb_file_open(&a, p1, &err) != CB_OK || cb_file_open(&b, p2, &err) != CB_OK)
        return 2;
    fputs("half", a.f);
    fflush(a.f);
    if (count(dir, ".partial-") != 2)
        return 3;
    cb_output_cleanup();
    if (count(dir, ".partial-") != 0 || count(dir, NULL) != 1) /* done.csv stays */
        return 4;
    cb_file_abort(&a);
    cb_file_abort(&b);
    if (count(dir, NULL) != 1)
        return 5;
    if (cb_file_open(&c, p3, &err) != CB_ERR_FILE || !strstr(err.message, "ending"))
        return 6;
    if (count(dir, NULL) != 1)
        return 7;
    return 0;
}

static void test_cleanup_removes_open_temporaries(void **state)
{
    (void)state;
    const pid_t pid = fork();
    assert_true(pid >= 0);
    if (pid == 0)
        _exit(cleanup_child());
    int status;
    assert_int_equal(waitpid(pid, &status, 0), pid);
    assert_true(WIFEXITED(status));
    if (WEXITSTATUS(status) != 0)
        fail_msg("cleanup child failed at step %d", WEXITSTATUS(status));
}

/* A signal handled in another thread (an OpenMP worker, or where valgrind
 * delivers it) while a writer thread keeps making temporary files: every
 * file made before the cleanup is removed by it, and none is made after
 * (the writer's next cb_file_open fails), so nothing is left however the
 * two interleave. The writer opens files and keeps them open, as a run
 * interrupted mid-write does; 20 rounds, each in a child process, with
 * the cleanup at a different moment of the writer's loop. */
typedef struct writer_arg {
    int made, refused;
} writer_arg;

static void *writer(void *p)
{
    writer_arg *w = p;
    static cb_file f[400];
    for (int i = 0; i < 400; i++) {
        char path[128], name[32];
        snprintf(name, sizeof name, "w%d.csv", i);
        in_dir(path, sizeof path, name);
        cb_error err;
        if (cb_file_open(&f[i], path, &err) != CB_OK) {
            w->refused = 1;
            break;
        }
        w->made++;
    }
    return NULL;
}

static void test_cleanup_from_another_thread(void **state)
{
    (void)state;
    for (int round = 0; round < 20; round++) {
        const pid_t pid = fork();
        assert_true(pid >= 0);
        if (pid == 0) {
            writer_arg w = {0, 0};
            pthread_t t;
            if (pthread_create(&t, NULL, writer, &w) != 0)
                _exit(2);
            nanosleep(&(struct timespec){0, 20000L * round}, NULL);
            cb_output_cleanup();
            pthread_join(t, NULL);
            _exit(count(dir, ".partial-") == 0 ? 0 : 1);
        }
        int status;
        assert_int_equal(waitpid(pid, &status, 0), pid);
        assert_true(WIFEXITED(status));
        if (WEXITSTATUS(status) != 0)
            fail_msg("round %d: %d temporary files left (%s)", round, count(dir, ".partial-"),
                     WEXITSTATUS(status) == 1 ? "made after or missed by the cleanup" : "no thread");
        char cmd[128];
        snprintf(cmd, sizeof cmd, "rm -f '%s'/*", dir);
        assert_int_equal(system(cmd), 0);
    }
}

/* In a child process: try to lock d, write the message to fd, exit 0 when
 * locked, 1 when refused. */
static pid_t lock_in_child(const char *d, int fd)
{
    const pid_t pid = fork();
    if (pid == 0) {
        cb_dir_lock l;
        cb_error err;
        const cb_status st = cb_output_lock(d, &l, &err);
        if (st != CB_OK && write(fd, err.message, strlen(err.message)) < 0)
            _exit(3);
        _exit(st == CB_OK ? 0 : 1);
    }
    return pid;
}

static int child_exit(pid_t pid)
{
    int status;
    assert_int_equal(waitpid(pid, &status, 0), pid);
    assert_true(WIFEXITED(status));
    return WEXITSTATUS(status);
}

/* The output directory lock: made with its directory, it records the pid;
 * another process is refused naming the directory and that pid; the same
 * process may take it again (a study inside a run); the lock file goes with
 * the last unlock and another process can then take it. */
static void test_directory_lock(void **state)
{
    (void)state;
    char d[128], lockfile[160], buf[256];
    in_dir(d, sizeof d, "out/map");
    snprintf(lockfile, sizeof lockfile, "%s/.camboost.lock", d);
    cb_dir_lock l1, l2;
    cb_error err;
    assert_int_equal(cb_output_lock(d, &l1, &err), CB_OK);
    slurp(lockfile, buf, sizeof buf);
    assert_int_equal(atol(buf), (long)getpid());
    assert_int_equal(cb_output_lock(d, &l2, &err), CB_OK); /* counted */

    int fds[2];
    assert_int_equal(pipe(fds), 0);
    assert_int_equal(child_exit(lock_in_child(d, fds[1])), 1);
    const ssize_t k = read(fds[0], buf, sizeof buf - 1);
    assert_true(k > 0);
    buf[k] = '\0';
    char want[256];
    snprintf(want, sizeof want, "%s is in use by another camboost run (pid %ld)", d,
             (long)getpid());
    assert_string_equal(buf, want);

    cb_output_unlock(&l2);
    assert_int_equal(access(lockfile, F_OK), 0); /* still held once */
    assert_int_equal(child_exit(lock_in_child(d, fds[1])), 1);
    cb_output_unlock(&l1);
    assert_int_equal(access(lockfile, F_OK), -1);
    assert_int_equal(child_exit(lock_in_child(d, fds[1])), 0);
    cb_output_unlock(&l1); /* twice is harmless */
    close(fds[0]);
    close(fds[1]);
}

/* A lock on a path that is a file, or whose parent is a file, is an error
 * naming the directory. */
static void test_lock_on_a_file(void **state)
{
    (void)state;
    char p[128], d[160];
    in_dir(p, sizeof p, "plain");
    write_file(p, "x\n");
    snprintf(d, sizeof d, "%s/sub", p);
    cb_dir_lock l;
    cb_error err;
    assert_int_equal(cb_output_lock(p, &l, &err), CB_ERR_FILE);
    assert_non_null(strstr(err.message, p));
    assert_int_equal(cb_output_lock(d, &l, &err), CB_ERR_FILE);
    cb_output_unlock(&l);
}

static const char tiny_plot[] = "set xrange [0:1]\nplot x title 'x'\n";

/* A picture is complete or absent: rendered, both images are there and not
 * empty; when gnuplot fails on the body no image is left at all (gnuplot
 * used to open NAME.png itself and leave it empty). */
static void test_pictures_complete_or_absent(void **state)
{
    (void)state;
    if (!cb_plot_available())
        skip();
    char why[512] = "", p[128];
    struct stat st;
    assert_int_equal(plot_render(dir, "good", 200, 150, tiny_plot, why, sizeof why), 0);
    in_dir(p, sizeof p, "good.png");
    assert_int_equal(stat(p, &st), 0);
    assert_true(st.st_size > 0);
    in_dir(p, sizeof p, "good.svg");
    assert_int_equal(stat(p, &st), 0);
    assert_true(st.st_size > 0);

    assert_int_equal(plot_render(dir, "bad", 200, 150, "plot undefined_function(x)\n", why,
                                 sizeof why),
                     2);
    assert_non_null(strstr(why, "bad.gp"));
    in_dir(p, sizeof p, "bad.gp");
    assert_int_equal(access(p, F_OK), 0); /* the script stays, for the user */
    in_dir(p, sizeof p, "bad.png");
    assert_int_equal(access(p, F_OK), -1);
    in_dir(p, sizeof p, "bad.svg");
    assert_int_equal(access(p, F_OK), -1);
    assert_int_equal(count(dir, ".partial-"), 0);
}

/* The script goes through cb_file too: a FIFO where the script would go is
 * refused (return 1), not written into or replaced. */
static void test_plot_script_target_refused(void **state)
{
    (void)state;
    char p[128], why[512] = "";
    in_dir(p, sizeof p, "pic.gp");
    assert_int_equal(mkfifo(p, 0666), 0);
    assert_int_equal(plot_render(dir, "pic", 200, 150, tiny_plot, why, sizeof why), 1);
    assert_non_null(strstr(why, "a FIFO"));
    struct stat st;
    assert_int_equal(lstat(p, &st), 0);
    assert_true(S_ISFIFO(st.st_mode));
}

static void on_signal(int sig)
{
    cb_output_cleanup();
    signal(sig, SIG_DFL);
    raise(sig);
}

/* SIGINT while gnuplot renders (a body that pauses): the handler stops
 * gnuplot and removes the temporary picture; the process dies of SIGINT and
 * leaves no .partial file and no picture. */
static void test_signal_during_render(void **state)
{
    (void)state;
    if (!cb_plot_available())
        skip();
    const pid_t pid = fork();
    assert_true(pid >= 0);
    if (pid == 0) {
        signal(SIGINT, on_signal);
        char why[512];
        plot_render(dir, "slow", 200, 150, "pause 30\nplot x\n", why, sizeof why);
        _exit(0);
    }
    /* wait for the temporary picture to appear */
    const struct timespec tick = {0, 10 * 1000 * 1000};
    int seen = 0;
    for (int i = 0; i < 1000 && !seen; i++) {
        seen = count(dir, "slow.png.partial-") == 1;
        if (!seen)
            nanosleep(&tick, NULL);
    }
    assert_true(seen);
    nanosleep(&tick, NULL);
    assert_int_equal(kill(pid, SIGINT), 0);
    int status;
    assert_int_equal(waitpid(pid, &status, 0), pid);
    assert_true(WIFSIGNALED(status));
    assert_int_equal(WTERMSIG(status), SIGINT);
    assert_int_equal(count(dir, ".partial-"), 0);
    assert_int_equal(count(dir, "slow.png"), 0);
    assert_int_equal(count(dir, "slow.svg"), 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_setup_teardown(test_symlink_written_through, setup, teardown),
        cmocka_unit_test_setup_teardown(test_dangling_symlink_refused, setup, teardown),
        cmocka_unit_test_setup_teardown(test_special_targets_refused, setup, teardown),
        cmocka_unit_test_setup_teardown(test_empty_path, setup, teardown),
        cmocka_unit_test_setup_teardown(test_permissions_kept, setup, teardown),
        cmocka_unit_test_setup_teardown(test_two_writers_never_mix, setup, teardown),
        cmocka_unit_test_setup_teardown(test_cleanup_removes_open_temporaries, setup, teardown),
        cmocka_unit_test_setup_teardown(test_cleanup_from_another_thread, setup, teardown),
        cmocka_unit_test_setup_teardown(test_directory_lock, setup, teardown),
        cmocka_unit_test_setup_teardown(test_lock_on_a_file, setup, teardown),
        cmocka_unit_test_setup_teardown(test_pictures_complete_or_absent, setup, teardown),
        cmocka_unit_test_setup_teardown(test_plot_script_target_refused, setup, teardown),
        cmocka_unit_test_setup_teardown(test_signal_during_render, setup, teardown),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
