/* camboost: command-line entry point.
 *
 * Two things every command gets here: a signal (SIGINT, SIGTERM, SIGHUP,
 * SIGQUIT, SIGPIPE) removes the temporary files still open and stops a
 * running gnuplot (cb_output_cleanup) before the process dies of it, so no
 * `.partial` file or empty picture is left; and standard output is flushed
 * and closed at the end, a write error there (a full disk, /dev/full) being
 * exit 1 with a message like any other output file. */
#include <errno.h>
#include <signal.h>
#include <stdio.h>
#include <string.h>

#include "camboost/camboost.h"
#include "camboost/output.h"
#include "cli.h"
#include "output_impl.h"

static const cli_command commands[] = {
    {"design", "derived design quantities (displacements, ratio, cam checks)", cmd_design},
    {"kinematics", "angle table of the cam kinematics and chamber flows", cmd_kinematics},
    {"point", "solve one operating point (losses, efficiency, ripple)", cmd_point},
    {"map", "efficiency / ratio / flow maps and operating regions over (p1, Q1)", cmd_map},
    {"ripple", "outlet flow ripple against an oscillating intensifier, harmonics, p-V loops", cmd_ripple},
    {"simulate", "chamber-resolved time-domain model to its periodic steady state", cmd_simulate},
    {"compare", "simulate bench measurements and report the errors (eq. 15, table 1)", cmd_compare},
    {"calibrate", "fit design coefficients to bench measurements (least squares on eq. 15)", cmd_calibrate},
    {"calc", "sub-model calculators: oil, bearing, orifice, overlap, ring", cmd_calc},
    {"diff", "compare two designs: parameters, key numbers, maps on shared scales", cmd_diff},
    {"optimize", "optimise a design over its duty cycle (NLopt): best.ini, history, Pareto front", cmd_optimize},
    {"sweep", "design of experiments over design keys (factorial, LHS, Sobol; OpenMP/MPI)", cmd_sweep},
    {"run", "the full default study of a design into a directory with index.html", cmd_run},
    {"fields", "reference of every reported value (names, units, meaning)", cmd_fields},
};
#define NCOMMANDS (sizeof commands / sizeof commands[0])

static void usage(FILE *f)
{
    fprintf(f,
            "camboost %s: radial-piston cam-lobe hydraulic transformer simulator\n\n"
            "usage: camboost COMMAND [OPTIONS]   (camboost COMMAND --help for its options)\n\n"
            "commands:\n",
            cb_version());
    for (size_t i = 0; i < NCOMMANDS; i++)
        fprintf(f, "  %-12s %s\n", commands[i].name, commands[i].summary);
    fprintf(f, "\noptions:\n  --help       this text\n  --version    print the version\n\n"
               "exit codes: 0 success, 1 computation or output failed, 2 bad input\n");
}

/* Clean up, then die of the signal (the default action, re-raised: the
 * signal is blocked while the handler runs and delivered when it returns). */
static void on_signal(int sig)
{
    cb_output_cleanup();
    signal(sig, SIG_DFL);
    raise(sig);
}

static void catch_signals(void)
{
    sigset_t set;
    cb_output_signals(&set);
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_signal;
    sigfillset(&sa.sa_mask);
    for (int sig = 1; sig < NSIG; sig++) {
        if (sigismember(&set, sig) != 1)
            continue;
        /* a signal ignored by the parent (nohup, a shell's background job)
         * stays ignored */
        struct sigaction was;
        if (sigaction(sig, NULL, &was) == 0 && was.sa_handler == SIG_IGN)
            continue;
        sigaction(sig, &sa, NULL);
    }
}

/* Standard output is an output file too: flushed and closed, a failure is
 * exit 1 (unless the command already failed and said why). */
static int close_stdout(int rc)
{
    errno = 0;
    int bad = fflush(stdout) != 0;
    int e = errno;
    bad |= ferror(stdout) != 0;
    if (fclose(stdout) != 0 && !bad) {
        bad = 1;
        e = errno;
    }
    if (bad && rc == CLI_OK)
        rc = cli_fail(CLI_FAIL, "standard output: write failed: %s",
                      strerror(e ? e : EIO));
    return rc;
}

static int dispatch(int argc, char **argv)
{
    if (argc < 2) {
        usage(stderr);
        return CLI_USAGE;
    }
    if (strcmp(argv[1], "--help") == 0 || strcmp(argv[1], "-h") == 0 ||
        strcmp(argv[1], "help") == 0) {
        usage(stdout);
        return CLI_OK;
    }
    if (strcmp(argv[1], "--version") == 0) {
        printf("camboost %s\n", cb_version());
        return CLI_OK;
    }
    for (size_t i = 0; i < NCOMMANDS; i++)
        if (strcmp(argv[1], commands[i].name) == 0)
            return commands[i].run(argc - 1, argv + 1);
    return cli_fail(CLI_USAGE, "unknown command '%s' (try camboost --help)",
                    argv[1]);
}

int main(int argc, char **argv)
{
    catch_signals();
    cb_library_init();
    const int rc = dispatch(argc, argv);
    cli_unlock_dirs();
    return close_stdout(rc);
}
