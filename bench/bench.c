/* camboost benchmark (make bench): prints, for the reference design at 1 deg
 * angular resolution, the time per operating point, the time of a 41 x 41
 * map on 1 thread and on all threads, and how the time grows with the grid
 * size and with the angular resolution. A benchmark, not a test: the
 * machines are shared and noisy, so it reports medians of repeated runs and
 * the targets beside the figures; nothing here fails a build.
 *
 * Then the time-domain model (camboost/simulate.h) beside the quasi-static
 * point: the time to the periodic steady state of the reference point
 * (20 L/min, 550 bar, the defaults) and the time per revolution integrated.
 *
 * Targets (issue): 41 x 41 map < 0.25 s wall with both cores; per-point
 * time linear in the number of angle steps; 2 threads >= 1.7x faster than
 * 1; the periodic steady state of the reference point <= 0.2 s on one core,
 * one revolution <= 1 ms. */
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


static double now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

static int cmp_double(const void *a, const void *b)
{
    const double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static double median(double *v, int n)
{
    qsort(v, (size_t)n, sizeof *v, cmp_double);
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

/* Median time of one point (s) over `reps` points spread over the range. */
static double point_time(const cb_model *m, int reps)
{
    double *t = malloc((size_t)reps * sizeof *t);
    cb_conditions c;
    cb_conditions_default(&c);
    cb_point p;
    cb_error err;
    for (int i = 0; i < reps; i++) {
        c.p1 = (100.0 + 250.0 * (i % 11) / 10.0) * CB_BAR;
        c.q1 = (5.0 + 35.0 * (i % 7) / 6.0) * CB_LPM;
        const double t0 = now();
        cb_point_solve(m, &c, &p, NULL, &err);
        t[i] = now() - t0;
    }
    const double med = median(t, reps);
    free(t);
    return med;
}

/* Median wall time (s) of an n x n default-range map over `reps` runs. */
static double map_time(const cb_model *m, int n, int threads, int reps)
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
        const double t0 = now();
        if (cb_map_run(m, &(cb_map_settings){.base = base, .p1 = p1, .q1 = q1, .threads = threads}, &map, &err) != CB_OK) {
            fprintf(stderr, "bench: map failed: %s\n", err.message);
            return NAN;
        }
        t[r] = now() - t0;
        cb_map_free(&map);
    }
    return median(t, reps);
}

/* The time-domain model at the reference point: median wall time of `reps`
 * runs to the periodic steady state (quasi-static start, shooting, the
 * recorded revolution), and the run's revolutions, steps and right-hand
 * sides (the same every run). The API integrates from the quasi-static
 * start only, so the time per revolution is the run's time over the
 * revolutions it integrated: the shooting's Jacobian columns and the
 * recording are in it, and so is the quasi-static start (one point, about
 * a millisecond, printed above). */
static void simulate_figures(const cb_model *m, int reps)
{
    cb_simulate_settings s;
    cb_simulate_settings_default(&s);
    double t[16], revs = 0.0;
    long steps = 0, rhs = 0;
    int settled = 0;
    if (reps > 16)
        reps = 16;
    for (int r = 0; r < reps; r++) {
        cb_simulate_result res;
        cb_error err;
        const double t0 = now();
        if (cb_simulate_run(m, &s, &res, &err) != CB_OK) {
            printf("time-domain model: failed: %s\n", err.message);
            return;
        }
        t[r] = now() - t0;
        revs = res.revolutions;
        steps = res.steps;
        rhs = res.rhs_calls;
        settled = res.settled;
        cb_simulate_free(&res);
    }
    const double ts = median(t, reps);
    printf("time-domain model (simulate), reference point: Q1 %.0f L/min, p2 %.0f bar, 1 thread\n",
           s.q1 / CB_LPM, s.p2 / CB_BAR);
    printf("  periodic steady state                   %8.3f ms (median of %d; %s)   target <= 200 ms: %s\n",
           1e3 * ts, reps, settled ? "settled" : "NOT settled", ts <= 0.2 ? "met" : "NOT met");
    printf("  integrated: %.3f revolutions, %ld CVODE steps, %ld right-hand sides\n", revs, steps, rhs);
    if (revs > 0.0) {
        const double tr = ts / revs;
        printf("  per revolution (run time / revolutions) %8.3f ms   target <= 1 ms: %s\n", 1e3 * tr,
               tr <= 1e-3 ? "met" : "NOT met");
        printf("  per CVODE step %8.2f us, per right-hand side %8.2f us (Jacobians included)\n",
               1e6 * ts / (double)steps, 1e6 * ts / (double)rhs);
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
    printf("camboost benchmark: reference design, 1 deg resolution (%d steps per lobe), %d cores\n\n",
           cb_model_steps(m), cores);

    /* model build (per design, not per point) */
    double tb[9];
    for (int i = 0; i < 9; i++) {
        cb_model *x;
        const double t0 = now();
        cb_model_create(&d, 1.0 * CB_DEG, &x, &err);
        tb[i] = now() - t0;
        cb_model_free(x);
    }
    printf("model build (tables, valves, networks)   %8.3f ms (median of 9)\n", 1e3 * median(tb, 9));

    const double tp = point_time(m, 401);
    printf("one operating point                       %8.3f ms (median of 401)\n\n", 1e3 * tp);
    simulate_figures(m, 5);

    const double t1 = map_time(m, 41, 1, 5);
    const double tn = map_time(m, 41, cores, 5);
    printf("41 x 41 map, 1 thread                     %8.3f s\n", t1);
    printf("41 x 41 map, %d threads                    %8.3f s   target < 0.25 s: %s\n", cores, tn,
           tn < 0.25 ? "met" : "NOT met");
    printf("speed-up %d threads / 1                    %8.2f x   target >= 1.7: %s\n\n", cores, t1 / tn,
           t1 / tn >= 1.7 ? "met" : "NOT met");

    printf("grid size (all threads)\n  %6s %8s %10s %12s\n", "n x n", "points", "wall s", "us/point");
    const int sizes[] = {11, 21, 41, 61, 81};
    for (size_t i = 0; i < sizeof sizes / sizeof *sizes; i++) {
        const int n = sizes[i];
        const double t = map_time(m, n, cores, n <= 41 ? 5 : 3);
        printf("  %3dx%-3d %8d %10.3f %12.1f\n", n, n, n * n, t, 1e6 * t / (n * n) * cores);
    }
    printf("  (us/point is per core: wall time x cores / points)\n\n");

    printf("angular resolution (one point, 1 thread)\n  %8s %8s %10s %14s\n", "step deg", "steps", "ms/point", "us/step/point");
    const double steps_deg[] = {4.0, 2.0, 1.0, 0.5, 0.25, 0.1};
    double first = 0.0;
    for (size_t i = 0; i < sizeof steps_deg / sizeof *steps_deg; i++) {
        cb_model *x;
        if (cb_model_create(&d, steps_deg[i] * CB_DEG, &x, &err) != CB_OK)
            continue;
        const int reps = steps_deg[i] < 0.3 ? 41 : 201;
        const double t = point_time(x, reps);
        const int n = cb_model_steps(x);
        if (i == 0)
            first = t / n;
        printf("  %8.2f %8d %10.3f %14.3f   (x%.2f of the 4 deg cost per step)\n", steps_deg[i], n,
               1e3 * t, 1e6 * t / n, t / n / first);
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
        const double tm = median(t, 3);
        printf("  %d thread%s  %8.1f designs/s  %8.2f ms per design (wall)\n", threads[k],
               threads[k] == 1 ? " " : "s", s.samples / tm, 1e3 * tm / s.samples);
    }
}
