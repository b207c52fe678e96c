/* camboost: design optimisation (camboost optimize) with NLopt.
 *
 * A study file names the free parameters (any numeric design key with its
 * bounds), integer choices enumerated one combination at a time (pistons,
 * lobes), the duty points with their weights (camboost/duty.h), an
 * objective and constraints. Every candidate is one evaluation of a design
 * variant over the duty (cb_design_variant + cb_design_evaluate): the
 * optimiser compares the same numbers a sweep reports.
 *
 * For each choice combination: a global stage (an NLopt global algorithm,
 * GN_ISRES by default, which takes the nonlinear constraints) then a local
 * constrained stage (LN_COBYLA by default) started from the best point of
 * the global stage. The variables are the free keys scaled to [0, 1]
 * between their bounds. A candidate that is refused (the variant breaks a
 * rule, no duty point runs) is given a finite penalty and a violated
 * constraint, is recorded with its reason and never stops the run; NLopt
 * never sees a NaN or an infinity. The best feasible candidate over every
 * combination is kept. The random generator is seeded (nlopt_srand) before
 * each stage from the study's seed, so a run is reproducible bit for bit.
 * NLopt's generator is global: run one optimisation at a time per process.
 *
 * Study file (docs: README "Optimisation"):
 *
 *   [optimize]
 *   design = my.ini        ; base design (default: the built-in reference)
 *   objective = efficiency ; efficiency | mass | envelope | ripple | weighted
 *   w_efficiency = 1       ; weighted: the weights of the normalised terms
 *   w_mass = 0
 *   w_envelope = 0
 *   w_ripple = 0
 *   global = GN_ISRES      ; NLopt algorithm name, or none
 *   local = LN_COBYLA      ; NLopt algorithm name, or none
 *   budget_global = 200    ; evaluations per combination
 *   budget_local = 100
 *   seed = 1
 *   step_deg = 1           ; model angle step
 *   pareto = none          ; none | mass | ripple: efficiency against it
 *   pareto_points = 5
 *   [free]
 *   cam.stroke_mm = 6:10
 *   [choices]
 *   machine.lobes = 4,6
 *   [constraints]
 *   ratio_target = 3.0     ; default: the base design's ratio at its duty
 *   ratio_tolerance = 0.05 ; every running duty point within +-5 %
 *   max_mass_kg = 20
 *   [duty-rated]
 *   p1_bar = 200
 *   q1_lpm = 20
 */
#ifndef CAMBOOST_OPTIMIZE_H
#define CAMBOOST_OPTIMIZE_H

#include "camboost/export.h"

#include <stddef.h>

#include "camboost/design.h"
#include "camboost/duty.h"
#include "camboost/output.h"
#include "camboost/status.h"
#include "camboost/study.h"

CB_BEGIN_DECLS

#define CB_OPT_FREE_MAX 16    /* free (continuous) parameters */
#define CB_OPT_CHOICE_MAX 4   /* integer choice parameters */
#define CB_OPT_COMBOS_MAX 64  /* choice combinations */
#define CB_OPT_ALG_MAX 32     /* NLopt algorithm name */
#define CB_OPT_PARETO_MAX 20  /* points of a Pareto front */

typedef enum cb_optimize_objective {
    CB_OPT_OBJ_EFFICIENCY = 0, /* maximise the duty-weighted efficiency */
    CB_OPT_OBJ_MASS,           /* minimise the mass */
    CB_OPT_OBJ_ENVELOPE,       /* minimise the envelope volume pi D^2 L / 4 */
    CB_OPT_OBJ_RIPPLE,         /* minimise the worst P2 flow ripple */
    CB_OPT_OBJ_WEIGHTED        /* minimise a weighted sum of the normalised terms */
} cb_optimize_objective;

typedef enum cb_optimize_pareto {
    CB_OPT_PARETO_NONE = 0,
    CB_OPT_PARETO_MASS,   /* efficiency against mass */
    CB_OPT_PARETO_RIPPLE  /* efficiency against the outlet ripple */
} cb_optimize_pareto;

/* The constraints, in this order in every record (names: cb_optimize_constraint_name). */
typedef enum cb_optimize_constraint {
    CB_OPT_C_RATIO = 0,       /* every running duty point |p2/p1 / target - 1| <= tolerance */
    CB_OPT_C_PRESSURE_ANGLE,  /* max pressure angle <= limit */
    CB_OPT_C_CURVATURE,       /* curvature (undercut) margin >= limit */
    CB_OPT_C_P3_MARGIN,       /* lowest p3 - min_p3 >= limit */
    CB_OPT_C_SPEED,           /* highest block speed <= limit */
    CB_OPT_C_OUTER_DIAMETER,  /* outer diameter <= limit */
    CB_OPT_C_MASS,            /* mass <= limit */
    CB_OPT_C_COUNT
} cb_optimize_constraint;

/* Study rows apply the file's values to these members: engineering units
 * where the key says so (documented per key in the README). */
typedef struct cb_optimize_settings {
    cb_design base;                 /* the design the free keys vary */
    char design_path[CB_PATH_MAX];  /* its file, "" for the built-in reference */
    cb_duty duty;                   /* default: cb_duty_default(base) */
    int objective;                  /* cb_optimize_objective */
    double w_efficiency, w_mass, w_envelope, w_ripple; /* weighted */
    char global[CB_OPT_ALG_MAX];    /* NLopt name ("GN_ISRES") or "none" */
    char local[CB_OPT_ALG_MAX];     /* "LN_COBYLA" or "none" */
    int budget_global, budget_local;/* evaluations per combination and stage */
    int seed;
    double step;                    /* rad, model angle step */
    int pareto;                     /* cb_optimize_pareto */
    int pareto_points;
    int nfree;
    cb_param_range free[CB_OPT_FREE_MAX];
    int nchoices;
    cb_param_range choice[CB_OPT_CHOICE_MAX];
    /* constraints: on[k] 1 when applied; limit[k] in SI (the ratio: the
     * tolerance, a fraction; its target in ratio_target, 0 = the base
     * design's ratio at its duty: the mean of its lowest and highest) */
    int on[CB_OPT_C_COUNT];
    double limit[CB_OPT_C_COUNT];
    double ratio_target;
    int threads;                    /* the diff maps' threads (0: every core) */
    cb_grid map_p1, map_q1;         /* grid of the side-by-side maps (n 0: the
                                       map defaults, cb_map_settings_default) */
    /* progress: called after each evaluation with 1 (optional) */
    void (*progress)(void *ctx, size_t n);
    void *progress_ctx;
} cb_optimize_settings;

/* Defaults: the built-in reference as base (keys not given: dependent
 * geometry follows the free keys), its default duty, objective efficiency
 * (weights 1, 0, 0, 0), GN_ISRES then LN_COBYLA, budgets 200 and 100,
 * seed 1, step 1 deg, no Pareto front (5 points when asked), no free keys,
 * no choices, no constraints. */
void cb_optimize_settings_default(cb_optimize_settings *s);

/* Read the study file at path into *s (defaults first): sections
 * [optimize], [free], [choices], [constraints], [duty] / [duty-NAME]; any
 * other section, an unknown key (with a "did you mean"), a bad value or a
 * range is refused with "FILE:LINE: ..." and the key. At least one [free]
 * key is required. *s is changed only on success. */
cb_status cb_optimize_load(const char *path, cb_optimize_settings *s, cb_error *err);

/* Check the settings (algorithms known, budgets, bounds, keys). */
cb_status cb_optimize_check(const cb_optimize_settings *s, cb_error *err);

/* One candidate: the evaluation and the numbers the optimiser saw. */
typedef struct cb_optimize_eval {
    int index;                       /* 1, 2, ... over the run */
    int stage;                       /* 0 reference, 1 global, 2 local, 3 Pareto */
    int combo;                       /* choice combination, 0-based */
    int pareto_index;                /* stage 3: the point of the front, 0-based */
    double choice[CB_OPT_CHOICE_MAX];/* its choice values (engineering units) */
    double x[CB_OPT_FREE_MAX];       /* its free values (engineering units) */
    double objective;                /* natural units: efficiency, kg, L, %, the weighted sum */
    double merit;                    /* what NLopt minimised (normalised, penalties) */
    double value[CB_OPT_C_COUNT];    /* the constrained quantity (SI) */
    double margin[CB_OPT_C_COUNT];   /* normalised: <= 0 satisfied */
    int feasible;                    /* evaluated, every applied constraint satisfied */
    int status;                      /* cb_evaluation_status */
    double efficiency, mass, envelope, ripple; /* the objective terms (SI, ripple %) */
    double best_so_far;              /* best feasible objective until here (NaN: none) */
    char reason[512];                /* refused or the first constraint broken */
} cb_optimize_eval;

/* One constraint at the best design (field table "optimize_constraint"). */
typedef struct cb_optimize_constraint_row {
    char name[32];                   /* "ratio", "max_mass_kg", ... */
    char unit[16];
    double value, limit;             /* engineering units */
    int satisfied;
} cb_optimize_constraint_row;

/* One point of the Pareto front (field table "optimize_pareto"). */
typedef struct cb_optimize_pareto_point {
    int index;
    int feasible;
    double bound;                     /* the epsilon bound on the second objective */
    double efficiency, mass, ripple;  /* at the point (SI, ripple %) */
    double x[CB_OPT_FREE_MAX];
    double choice[CB_OPT_CHOICE_MAX];
} cb_optimize_pareto_point;

typedef struct cb_optimize_result {
    cb_optimize_settings settings;  /* as run (ratio_target resolved) */
    int found;                      /* 1: a feasible design was found */
    char message[256];              /* found == 0: "no feasible design: ..." */
    cb_evaluation reference;        /* the base design over the duty */
    double reference_value;         /* its objective (natural units) */
    int reference_feasible;
    cb_design best;                 /* the best feasible design (found) */
    cb_evaluation best_eval;
    double best_value;
    int best_index;                 /* its history index */
    int ncombos;
    int evaluations;                /* = nhistory */
    size_t nhistory;
    cb_optimize_eval *history;      /* [nhistory] */
    int nconstraints;
    cb_optimize_constraint_row constraints[CB_OPT_C_COUNT]; /* applied ones, at the best */
    int npareto;
    cb_optimize_pareto_point pareto[CB_OPT_PARETO_MAX];
} cb_optimize_result;

/* Run the study. CB_OK when it ran, including "no feasible design" (found
 * 0, message says why: the constraint most often broken); a failure only
 * for invalid settings or an unusable base design. *r owns its history
 * (cb_optimize_free). */
cb_status cb_optimize_run(const cb_optimize_settings *s, cb_optimize_result *r, cb_error *err);

void cb_optimize_free(cb_optimize_result *r);

/* "ratio", "max_pressure_angle_deg", ... */
const char *cb_optimize_constraint_name(cb_optimize_constraint c);
/* "efficiency", "mass", ... */
const char *cb_optimize_objective_name(int objective);

/* Write into dir (made if missing): best.ini (found), history.csv,
 * constraints.csv, duty.csv, convergence.dat + the convergence picture,
 * pareto.csv + picture (a Pareto study), and the reference and best designs
 * side by side in dir/compare (camboost/diff.h: params.csv, designs.csv,
 * both efficiency maps on one colour scale). o NULL: defaults. */
cb_status cb_optimize_write(const cb_optimize_result *r, const char *dir,
                            const cb_write_options *o, cb_write_report *rep, cb_error *err);

/* The result as JSON: objective, reference_value, best_value, best_design
 * (the INI path when written, else null), found, message, duty_points,
 * constraints, evaluations, best (the "evaluation" table), free. */
cb_status cb_optimize_json_add(cb_json *j, const cb_optimize_result *r, const char *best_path,
                               cb_error *err);

CB_END_DECLS

#endif
