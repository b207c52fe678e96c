/* camboost: pictures through gnuplot (see plot.h). */
#include "plot.h"

#include <errno.h>
#include <fcntl.h>
#include <pthread.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "output_impl.h"

const char plot_style[] =
    "set encoding utf8\n"
    "set grid lc rgb '#d0d0d0' lw 1\n"
    "set border lw 1.2\n"
    "set key box opaque\n"
    "set style line 1 lc rgb '#0072b2' lw 2\n"
    "set style line 2 lc rgb '#d55e00' lw 2\n"
    "set style line 3 lc rgb '#009e73' lw 2\n"
    "set style line 4 lc rgb '#cc79a7' lw 2\n"
    "set style line 5 lc rgb '#e69f00' lw 2\n"
    "set style line 6 lc rgb '#56b4e9' lw 2\n";

int cb_plot_available(void)
{
    const char *path = getenv("PATH");
    if (!path)
        return 0;
    char buf[4096];
    while (*path) {
        size_t n = strcspn(path, ":");
        if (n > 0 && n < sizeof buf - 16) {
            memcpy(buf, path, n);
            strcpy(buf + n, "/gnuplot");
            if (access(buf, X_OK) == 0)
                return 1;
        }
        path += n;
        if (*path == ':')
            path++;
    }
    return 0;
}

/* Run gnuplot in dir on script with -e expr; 0 on success. Its stderr goes
 * to DIR/gnuplot.log, its stdout nowhere. The files are opened before the
 * fork and the signals of cb_output_cleanup are held across it, so the
 * child only calls async-signal-safe functions before exec and a signal
 * in the parent always finds the child registered; a handler in another
 * thread waits for that (cb_output_enter/leave). */
static int run_gnuplot(const char *dir, const char *script, const char *expr)
{
    char log_path[2048];
    snprintf(log_path, sizeof log_path, "%s/gnuplot.log", dir);
    /* O_NONBLOCK: a FIFO there must not stop the run; a log that cannot be
     * opened is dropped (gnuplot's messages go nowhere) */
    const int null = open("/dev/null", O_RDWR | O_CLOEXEC);
    if (null < 0)
        return -1;
    int log = open(log_path, O_WRONLY | O_APPEND | O_CREAT | O_CLOEXEC | O_NOCTTY | O_NONBLOCK,
                   0666);
    if (log < 0)
        log = fcntl(null, F_DUPFD_CLOEXEC, 0);
    if (log < 0) {
        close(null);
        return -1;
    }
    sigset_t held, old;
    cb_output_signals(&held);
    pthread_sigmask(SIG_BLOCK, &held, &old);
    /* no renderer once the cleanup has begun (it would write its file by
     * name after the cleanup removed it) */
    if (!cb_output_enter()) {
        pthread_sigmask(SIG_SETMASK, &old, NULL);
        close(log);
        close(null);
        return -1;
    }
    const pid_t pid = fork();
    if (pid == 0) {
        for (int sig = 1; sig < NSIG; sig++)
            if (sigismember(&held, sig) == 1)
                signal(sig, SIG_DFL);
        pthread_sigmask(SIG_SETMASK, &old, NULL);
        if (chdir(dir) != 0 || dup2(null, STDIN_FILENO) < 0 || dup2(null, STDOUT_FILENO) < 0 ||
            dup2(log, STDERR_FILENO) < 0)
            _exit(127);
        execlp("gnuplot", "gnuplot", "-e", expr, script, (char *)NULL);
        _exit(127);
    }
    if (pid > 0)
        cb_output_child(pid);
    cb_output_leave();
    pthread_sigmask(SIG_SETMASK, &old, NULL);
    close(log);
    close(null);
    if (pid < 0)
        return -1;
    int status;
    pid_t r;
    while ((r = waitpid(pid, &status, 0)) < 0 && errno == EINTR)
        ;
    cb_output_child(0);
    return r == pid && WIFEXITED(status) && WEXITSTATUS(status) == 0 ? 0 : -1;
}

/* Render DIR/NAME.EXT (term 'png' or 'svg') into a temporary file beside
 * it, renamed over it when gnuplot succeeded and wrote something: a picture
 * is complete or absent. 0 on success, else why says why. */
static int render(const char *dir, const char *name, const char *term, char *why,
                  int why_len)
{
    char path[2048], script[512];
    snprintf(path, sizeof path, "%s/%s.%s", dir, name, term);
    snprintf(script, sizeof script, "%s.gp", name);
    cb_file o;
    cb_error err;
    if (cb_file_open_closed(&o, path, &err) != CB_OK) {
        snprintf(why, (size_t)why_len, "%s", err.message);
        return -1;
    }
    /* gnuplot runs in dir: it gets the temporary file's absolute name */
    char *abs = realpath(o.tmp, NULL);
    char expr[CB_FILE_TARGET_MAX + 64];
    int ok = abs && !strchr(abs, '\'') &&
             snprintf(expr, sizeof expr, "term='%s'; outfile='%s'", term, abs) < (int)sizeof expr;
    free(abs);
    if (ok)
        ok = run_gnuplot(dir, script, expr) == 0;
    struct stat st;
    if (ok)
        ok = stat(o.tmp, &st) == 0 && S_ISREG(st.st_mode) && st.st_size > 0;
    if (!ok) {
        cb_file_abort(&o);
        snprintf(why, (size_t)why_len, "gnuplot failed on %s/%s.gp (see %s/gnuplot.log)", dir,
                 name, dir);
        return -1;
    }
    if (cb_file_commit(&o, &err) != CB_OK) {
        snprintf(why, (size_t)why_len, "%s", err.message);
        return -1;
    }
    return 0;
}

int plot_render(const char *dir, const char *name, int width, int height,
                const char *body, char *why, int why_len)
{
    char path[2048];
    snprintf(path, sizeof path, "%s/%s.gp", dir, name);
    cb_file f;
    cb_error err;
    if (strchr(name, '\'') || strchr(name, '/')) {
        snprintf(why, (size_t)why_len, "picture name '%s': no quote or slash allowed", name);
        return 1;
    }
    if (cb_file_open(&f, path, &err) != CB_OK) {
        snprintf(why, (size_t)why_len, "%s", err.message);
        return 1;
    }
    fprintf(f.f,
            "# camboost picture '%s'. Run in this directory:\n"
            "#   gnuplot %s.gp                  -> %s.png\n"
            "#   gnuplot -e \"term='svg'\" %s.gp  -> %s.svg\n"
            "# (-e \"outfile='NAME'\" writes another file)\n"
            "if (!exists(\"term\")) term = 'png'\n"
            "if (!exists(\"outfile\")) outfile = '%s.'.term\n"
            "if (term eq 'svg') {\n"
            "  set terminal svg size %d,%d dynamic enhanced font 'DejaVu Sans,12' background rgb 'white'\n"
            "} else {\n"
            "  set terminal pngcairo size %d,%d enhanced font 'DejaVu Sans,11' background rgb 'white'\n"
            "}\n"
            "set output outfile\n%s\n%s\nunset output\n",
            name, name, name, name, name, name, width, height, width, height, plot_style, body);
    if (cb_file_commit(&f, &err) != CB_OK) {
        snprintf(why, (size_t)why_len, "%s", err.message);
        return 1;
    }
    if (!cb_plot_available()) {
        snprintf(why, (size_t)why_len,
                 "gnuplot is not installed (Debian package gnuplot-nox): scripts and data written, no images");
        return 2;
    }
    if (render(dir, name, "png", why, why_len) != 0 || render(dir, name, "svg", why, why_len) != 0)
        return 2;
    return 0;
}

void plot_report(cb_write_report *rep, const char *name, int rc, const char *warning)
{
    char file[80];
    snprintf(file, sizeof file, "%s.gp", name);
    cb_write_report_add(rep, file);
    if (rc != 0) {
        cb_write_report_warn(rep, "%s", warning);
        rep->images = 0;
        return;
    }
    snprintf(file, sizeof file, "%s.png", name);
    cb_write_report_add(rep, file);
    snprintf(file, sizeof file, "%s.svg", name);
    cb_write_report_add(rep, file);
}

cb_status plot_render_report(const char *dir, const char *name, int width, int height,
                             const char *body, const char *what, cb_write_report *rep,
                             cb_error *err)
{
    char why[512], warning[512];
    const int rc = plot_render(dir, name, width, height, body, why, sizeof why);
    if (rc == 1)
        return cb_error_set(err, CB_ERR_FILE, "%s: %s", what, why);
    if (rc == 2)
        snprintf(warning, sizeof warning, "%s: %.480s", what, why);
    plot_report(rep, name, rc, rc == 2 ? warning : "");
    return CB_OK;
}
