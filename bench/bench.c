/* camboost benchmark (make bench): for the reference design at 1 deg
 * angular resolution, each figure beside its target with "met" or "NOT
 * met": one operating point, a 41 x 41 map (the default range) on 1 and on
 * 2 threads, one design evaluation (model build + 3 duty points), and the
 * time-domain model's periodic steady state and cost per revolution; then
 * how the time grows with the grid size and with the angular resolution.
 * A benchmark, not a test: nothing here fails a build.
 *
 * The machines are shared (up to 8 sessions on 2 cores): each figure is the
 * MINIMUM of repeated runs (the run least disturbed by the others; a median
 * would measure the load), and the load average is printed beside them.
 *
 * Targets (issues "Speed that makes it practical" and "Outlet dynamics"):
 * one point <= 100 us; the 41 x 41 map <= 0.1 s wall on this 2-core
 * machine; the periodic steady state of the reference point <= 0.2 s on
 * one core and one revolution <= 1 ms. */
#include <math.h>
#include <omp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "camboost/units.h"
#include "camboost/camboost.h"
#include "camboost/point.h"
#include "camboost/simulate.h"
#include "camboost/study.h"


static double clock_s(clockid_t id)
{
    struct timespec ts;
    clock_gettime(id, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

/* Wall time, and the CPU time of the calling thread: on a machine shared
 * by more runnable processes than cores a single-threaded run is
 * descheduled for most of its wall time, so the single-threaded figures
 * are its own CPU time (what it costs when it has a core), the 2-thread
 * map's the wall time (and the process's CPU time beside it). */
static double now(void) { return clock_s(CLOCK_MONOTONIC); }
static double cpu(void) { return clock_s(CLOCK_THREAD_CPUTIME_ID); }
static double cpu_all(void) { return clock_s(CLOCK_PROCESS_CPUTIME_ID); }

static double minimum(const double *v, int n)
{
    double m = v[0];
    for (int i = 1; i < n; i++)
        m = v[i] < m ? v[i] : m;
    return m;
}

static const char *met(int ok) { return ok ? "met" : "NOT met"; }

/* Time of one point (s): the minimum over `rounds` rounds of the mean
 * over `reps` points spread over the map's range (the same points every
 * round). *passes: passes over the lobe per point. */
static double point_time(const cb_model *m, int reps, int rounds, double *passes)
{
    cb_conditions c;
    cb_conditions_default(&c);
    cb_point p;
    cb_error err;
    double best = INFINITY;
    long it = 0;
    for (int r = 0; r < rounds; r++) {
        it = 0;
        const double t0 = cpu();
        for (int i = 0; i < reps; i++) {
            c.p1 = (100.0 + 250.0 * (i % 11) / 10.0) * CB_BAR;
            c.q1 = (5.0 + 35.0 * (i % 7) / 6.0) * CB_LPM;
            cb_point_solve(m, &c, &p, NULL, &err);
            it += p.iterations;
        }
        const double t = (cpu() - t0) / reps;
        best = t < best ? t : best;
    }
    if (passes)
        *passes = (double)it / reps;
    return best;
}

/* One design evaluation (s): the model built from the design and three
 * duty points solved (20 L/min at 100, 200 and 300 bar), the unit of a
 * sweep or an optimisation; the minimum of `reps`. */
static double design_time(const cb_design *d, int reps)
{
    double best = INFINITY;
    for (int r = 0; r < reps; r++) {
        const double t0 = cpu();
        cb_model *x;
        cb_error err;
        if (cb_model_create(d, 1.0 * CB_DEG, &x, &err) != CB_OK)
            return NAN;
        cb_conditions c;
        cb_conditions_default(&c);
        c.q1 = 20.0 * CB_LPM;
        for (int k = 0; k < 3; k++) {
            cb_point p;
            c.p1 = (100.0 + 100.0 * k) * CB_BAR;
            cb_point_solve(x, &c, &p, NULL, &err);
        }
        cb_model_free(x);
        const double t = cpu() - t0;
        best = t < best ? t : best;
    }
    return best;
}

/* Minimum wall time (s) of an n x n default-range map over `reps` runs;
 * *passes: passes over the lobe per point. */
static double map_cpu_all; /* process CPU time of the last map_time's best run */

static double map_time(const cb_model *m, int n, int threads, int reps, double *passes)
{
    const cb_grid p1 = {50 * CB_BAR, 400 * CB_BAR, n}, q1 = {2 * CB_LPM, 80 * CB_LPM, n};
    cb_conditions base;
    cb_conditions_default(&base);
    double t[16];
    if (reps > 16)
        reps = 16;
    for (int r = 0; r < reps; r++) {
        cb_map map;
        cb_error err;
        const double t0 = threads == 1 ? cpu() : now(), c0 = cpu_all();
        if (cb_map_run(m, &(cb_map_settings){.base = base, .p1 = p1, .q1 = q1, .threads = threads}, &map, &err) != CB_OK) {
            fprintf(stderr, "bench: map failed: %s\n", err.message);
            return NAN;
        }
        t[r] = (threads == 1 ? cpu() : now()) - t0;
        if (r == 0 || t[r] < minimum(t, r))
            map_cpu_all = cpu_all() - c0;
        if (passes) {
            long it = 0;
            for (int k = 0; k < map.n_p1 * map.n_q1; k++)
                it += map.points[k].iterations;
            *passes = (double)it / (map.n_p1 * map.n_q1);
        }
        cb_map_free(&map);
    }
    return minimum(t, reps);
}

/* The time-domain model at the reference point: the minimum wall time of
 * `reps` runs to the periodic steady state (quasi-static start, shooting,
 * the recorded revolution), and the run's revolutions, steps and
 * right-hand sides (the same every run). The API integrates from the
 * quasi-static start only, so the time per revolution is the run's time
 * over the revolutions it integrated: the shooting's Jacobian columns and
 * the recording are in it, and so is the quasi-static start (one point). */
static void simulate_figures(const cb_model *m, int reps)
{
    cb_simulate_settings s;
    cb_simulate_settings_default(&s);
    double t[16], revs = 0.0;
    long steps = 0, rhs = 0;
    int settled = 0, newton = 0;
    if (reps > 16)
        reps = 16;
    for (int r = 0; r < reps; r++) {
        cb_simulate_result res;
        cb_error err;
        const double t0 = cpu();
        if (cb_simulate_run(m, &s, &res, &err) != CB_OK) {
            printf("time-domain model: failed: %s\n", err.message);
            return;
        }
        t[r] = cpu() - t0;
        revs = res.revolutions;
        steps = res.steps;
        rhs = res.rhs_calls;
        settled = res.settled;
        newton = res.newton_iterations;
        cb_simulate_free(&res);
    }
    const double ts = minimum(t, reps);
    printf("time-domain model (simulate), reference point: Q1 %.0f L/min, p2 %.0f bar, 1 thread\n",
           s.q1 / CB_LPM, s.p2 / CB_BAR);
    printf("  periodic steady state             %9.2f ms  (%s)      target <= 200 ms: %s\n",
           1e3 * ts, settled ? "settled" : "NOT settled", met(ts <= 0.2));
    if (revs > 0.0) {
        const double tr = ts / revs;
        printf("  per revolution integrated         %9.2f ms               target <=   1 ms: %s\n",
               1e3 * tr, met(tr <= 1e-3));
        printf("    (%.3f revolutions in all: shooting with %d Newton steps, its Jacobian columns, the record;\n"
               "     %ld CVODE steps = %.0f a revolution, %ld right-hand-side evaluations (full, or the\n"
               "     hydraulic rows of the Newton matrix), %.2f us a step)\n",
               revs, newton, steps, steps / revs, rhs, 1e6 * ts / (double)steps);
    }
    printf("\n");
}

static void sweep_throughput(void); /* the sweep helper's figures, at the end */

int main(void)
{
    cb_library_init();
    cb_design d;
    cb_design_reference(&d);
    cb_error err;
    cb_model *m;
    if (cb_model_create(&d, 1.0 * CB_DEG, &m, &err) != CB_OK) {
        fprintf(stderr, "bench: %s\n", err.message);
        return 1;
    }
    const int cores = omp_get_num_procs();
    double load[3] = {0.0, 0.0, 0.0};
    FILE *la = fopen("/proc/loadavg", "r");
    if (la) {
        if (fscanf(la, "%lf %lf %lf", &load[0], &load[1], &load[2]) != 3)
            load[0] = load[1] = load[2] = 0.0;
        fclose(la);
    }
    printf("camboost benchmark: reference design, 1 deg resolution (%d steps per lobe), %d cores\n"
           "load average %.2f %.2f %.2f (above %d the machine is shared: figures are minima of repeats)\n\n",
           cb_model_steps(m), cores, load[0], load[1], load[2], cores);

    /* model build (per design, not per point) */
    double tb[9];
    for (int i = 0; i < 9; i++) {
        cb_model *x;
        const double t0 = cpu();
        cb_model_create(&d, 1.0 * CB_DEG, &x, &err);
        tb[i] = cpu() - t0;
        cb_model_free(x);
    }
    printf("single-threaded figures: CPU time of the thread (minimum of repeats)\n");
    printf("model build (tables, valves, networks) %9.3f ms\n", 1e3 * minimum(tb, 9));

    double passes = 0.0;
    const double tp = point_time(m, 77, 15, &passes);
    printf("one operating point                    %9.1f us  (%.2f passes)   target <= 100 us: %s\n",
           1e6 * tp, passes, met(tp <= 100e-6));
    const double td = design_time(&d, 15);
    printf("one design evaluation                  %9.3f ms  (model build + 3 duty points; no target)\n\n",
           1e3 * td);

    double mp = 0.0;
    const double t1 = map_time(m, 41, 1, 7, &mp);
    const double t2 = map_time(m, 41, 2, 9, NULL);
    const double c2 = map_cpu_all;
    printf("41 x 41 map, 1 thread (CPU)            %9.3f s   (%.2f passes a point)\n", t1, mp);
    printf("41 x 41 map, 2 threads (wall)          %9.3f s   (CPU %.3f s)    target <= 0.1 s: %s\n", t2,
           c2, met(t2 <= 0.1));
    printf("speed-up 2 threads / 1                 %9.2f x\n\n", t1 / t2);

    simulate_figures(m, 7);

    printf("grid size (all threads)\n  %6s %8s %10s %12s\n", "n x n", "points", "wall s", "us/point");
    const int sizes[] = {11, 21, 41, 61, 81};
    for (size_t i = 0; i < sizeof sizes / sizeof *sizes; i++) {
        const int n = sizes[i];
        const double t = map_time(m, n, cores, n <= 41 ? 5 : 3, NULL);
        printf("  %3dx%-3d %8d %10.3f %12.1f\n", n, n, n * n, t, 1e6 * t / (n * n) * cores);
    }
    printf("  (us/point is per core: wall time x cores / points)\n\n");

    printf("angular resolution (one point, 1 thread)\n  %8s %8s %10s %14s\n", "step deg", "steps", "us/point", "ns/step/point");
    const double steps_deg[] = {4.0, 2.0, 1.0, 0.5, 0.25, 0.1};
    double first = 0.0;
    for (size_t i = 0; i < sizeof steps_deg / sizeof *steps_deg; i++) {
        cb_model *x;
        if (cb_model_create(&d, steps_deg[i] * CB_DEG, &x, &err) != CB_OK)
            continue;
        const int rounds = steps_deg[i] < 0.3 ? 2 : 5;
        const double t = point_time(x, 77, rounds, NULL);
        const int n = cb_model_steps(x);
        if (i == 0)
            first = t / n;
        printf("  %8.2f %8d %10.1f %14.1f   (x%.2f of the 4 deg cost per step)\n", steps_deg[i], n,
               1e6 * t, 1e9 * t / n, t / n / first);
        cb_model_free(x);
    }
    printf("  linear growth means a constant cost per step\n");
    sweep_throughput();
    cb_model_free(m);
    return 0;
}

/* Sweep throughput (camboost/sweep.h): a 24-design Latin hypercube over the
 * stroke and the head diameter at 1 deg, each design over the default duty
 * (3 points): the cost of one design (variant + model build + duty points)
 * and designs per second on 1 and on every core. */
static void sweep_throughput(void)
{
    static cb_sweep_settings s;
    cb_sweep_settings_default(&s);
    s.method = CB_SWEEP_LHS;
    s.samples = 24;
    cb_error err;
    if (cb_param_range_parse("cam.stroke_mm", "6:10", &s.range[0], &err) != CB_OK ||
        cb_param_range_parse("piston.head_diameter_mm", "22:27", &s.range[1], &err) != CB_OK) {
        fprintf(stderr, "bench: sweep: %s\n", err.message);
        return;
    }
    s.nkeys = 2;
    const int cores = omp_get_num_procs();
    const int threads[2] = {1, cores > 1 ? 2 : 1};
    printf("\nsweep (24-design LHS, 1 deg, 3 duty points per design)\n");
    for (int k = 0; k < 2; k++) {
        s.threads = threads[k];
        double t[3];
        for (int rep = 0; rep < 3; rep++) {
            cb_sweep_result r;
            const double t0 = now();
            if (cb_sweep_run(&s, &r, &err) != CB_OK) {
                fprintf(stderr, "bench: sweep: %s\n", err.message);
                return;
            }
            t[rep] = now() - t0;
            cb_sweep_free(&r);
        }
        const double tm = minimum(t, 3);
        printf("  %d thread%s  %8.1f designs/s  %8.2f ms per design (wall)\n", threads[k],
               threads[k] == 1 ? " " : "s", s.samples / tm, 1e3 * tm / s.samples);
    }
}
