/* camboost: design optimisation with NLopt (camboost/optimize.h): the study
 * file, the scaled problem NLopt sees, the global and local stages per
 * choice combination, the Pareto front by epsilon constraints. */
#include "camboost/optimize.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <nlopt.h>

#include "camboost/sizing.h"
#include "camboost/units.h"
#include "params.h"
#include "study_file.h"

/* A refused candidate's merit: worse than any design that runs (a merit is
 * a sum of terms that are 1 at the reference), finite for NLopt. */
#define OPT_PENALTY 1e3
/* A refused candidate's normalised constraint margins (violated). */
#define OPT_PENALTY_MARGIN 1.0
/* Margins up to this count as satisfied (NLopt's constraint tolerance). */
#define OPT_FEAS_TOL 1e-9
/* Penalty mode (an algorithm without constraints): merit + this * violation. */
#define OPT_PENALTY_WEIGHT 10.0
/* Initial step of a local stage, in the scaled variables [0, 1]. */
#define OPT_LOCAL_STEP 0.1

static const struct {
    const char *name, *unit;
    double scale; /* SI per unit */
} cinfo[CB_OPT_C_COUNT] = {
    {"ratio", "", 1.0},
    {"max_pressure_angle_deg", "deg", CB_DEG},
    {"min_curvature_margin", "", 1.0},
    {"min_p3_margin_bar", "bar", CB_BAR},
    {"max_speed_rpm", "rpm", CB_RPM},
    {"max_outer_diameter_mm", "mm", CB_MM},
    {"max_mass_kg", "kg", 1.0},
};

const char *cb_optimize_constraint_name(cb_optimize_constraint c)
{
    return (int)c >= 0 && c < CB_OPT_C_COUNT ? cinfo[c].name : "unknown";
}

static const char *const objective_names[] = {"efficiency", "mass", "envelope", "ripple",
                                              "weighted"};

const char *cb_optimize_objective_name(int objective)
{
    return objective >= 0 && objective <= CB_OPT_OBJ_WEIGHTED ? objective_names[objective]
                                                              : "unknown";
}

void cb_optimize_settings_default(cb_optimize_settings *s)
{
    memset(s, 0, sizeof *s);
    cb_design_reference(&s->base);
    cb_design_forget_given(&s->base);
    cb_duty_default(&s->duty, &s->base);
    s->objective = CB_OPT_OBJ_EFFICIENCY;
    s->w_efficiency = 1.0;
    snprintf(s->global, sizeof s->global, "GN_ISRES");
    snprintf(s->local, sizeof s->local, "LN_COBYLA");
    s->budget_global = 200;
    s->budget_local = 100;
    s->seed = 1;
    s->step = 1.0 * CB_DEG;
    s->pareto = CB_OPT_PARETO_NONE;
    s->pareto_points = 5;
    s->limit[CB_OPT_C_RATIO] = 0.05;
}

/* ---- the study file -------------------------------------------------------------- */

static int alg_known(const char *name, char *list, size_t n)
{
    if (strcmp(name, "none") == 0)
        return 1;
    int a = (int)nlopt_algorithm_from_string(name);
    if (a >= 0 && name[0] && name[1] != 'D')
        return 1;
    snprintf(list, n, "a derivative-free NLopt algorithm such as GN_ISRES, GN_DIRECT_L, "
                      "GN_CRS2_LM, LN_COBYLA, LN_BOBYQA, LN_NELDERMEAD, or none");
    return 0;
}

static const cb_param_word objective_words[] = {
    {"efficiency", CB_OPT_OBJ_EFFICIENCY}, {"mass", CB_OPT_OBJ_MASS},
    {"envelope", CB_OPT_OBJ_ENVELOPE},     {"ripple", CB_OPT_OBJ_RIPPLE},
    {"weighted", CB_OPT_OBJ_WEIGHTED}};
static const cb_param_word pareto_words[] = {
    {"none", CB_OPT_PARETO_NONE}, {"mass", CB_OPT_PARETO_MASS}, {"ripple", CB_OPT_PARETO_RIPPLE}};

#define ORIGIN "[assumption] camboost optimize default (README: Optimisation)"
#define OROW(sec, k_, u_, kind_, field_) \
    .section = sec, .key = k_, .unit = u_, .kind = kind_, .target = CB_TARGET_STUDY, \
    .offset = offsetof(cb_optimize_settings, field_), .origin = ORIGIN
#define OREAL(sec, k_, u_, field_, sc, ref, lo, hi, desc) \
    {OROW(sec, k_, u_, CB_PARAM_REAL, field_), .scale = sc, .reference = ref, .min = lo, \
     .max = hi, .description = desc}
#define OINT(sec, k_, field_, ref, lo, hi, desc) \
    {OROW(sec, k_, "", CB_PARAM_INT, field_), .scale = 1.0, .reference = ref, .min = lo, \
     .max = hi, .description = desc}
static const cb_param_def optimize_rows[] = {
    {OROW("optimize", "design", "", CB_PARAM_PATH, design_path), .size = CB_PATH_MAX,
     .scale = 1.0, .reference_text = "",
     .description = "base design file (relative to the study file); empty: the built-in reference"},
    {OROW("optimize", "objective", "", CB_PARAM_WORD, objective), .scale = 1.0,
     .reference_text = "efficiency", .words = objective_words, .nwords = 5,
     .description = "what is optimised"},
    OREAL("optimize", "w_efficiency", "", w_efficiency, 1.0, 1.0, 0.0, 1e6,
          "weighted: weight of (1 - efficiency) / (1 - reference efficiency)"),
    OREAL("optimize", "w_mass", "", w_mass, 1.0, 0.0, 0.0, 1e6,
          "weighted: weight of mass / reference mass"),
    OREAL("optimize", "w_envelope", "", w_envelope, 1.0, 0.0, 0.0, 1e6,
          "weighted: weight of envelope volume / reference volume"),
    OREAL("optimize", "w_ripple", "", w_ripple, 1.0, 0.0, 0.0, 1e6,
          "weighted: weight of ripple / reference ripple"),
    {OROW("optimize", "global", "", CB_PARAM_NAME, global), .size = CB_OPT_ALG_MAX,
     .scale = 1.0, .reference_text = "GN_ISRES", .name_known = alg_known,
     .description = "NLopt algorithm of the global stage, or none"},
    {OROW("optimize", "local", "", CB_PARAM_NAME, local), .size = CB_OPT_ALG_MAX,
     .scale = 1.0, .reference_text = "LN_COBYLA", .name_known = alg_known,
     .description = "NLopt algorithm of the local stage, or none"},
    OINT("optimize", "budget_global", budget_global, 200, 0, 1000000,
         "evaluations of the global stage, per choice combination"),
    OINT("optimize", "budget_local", budget_local, 100, 0, 1000000,
         "evaluations of the local stage, per choice combination and Pareto point"),
    OINT("optimize", "seed", seed, 1, 0, 2147483647, "seed of NLopt's random generator"),
    OREAL("optimize", "step_deg", "deg", step, CB_DEG, 1.0, 0.1, 10.0,
          "angle step of each candidate's model"),
    {OROW("optimize", "pareto", "", CB_PARAM_WORD, pareto), .scale = 1.0,
     .reference_text = "none", .words = pareto_words, .nwords = 3,
     .description = "Pareto front of efficiency against mass or ripple, or none"},
    OINT("optimize", "pareto_points", pareto_points, 5, 2, CB_OPT_PARETO_MAX,
         "points of the Pareto front"),
};
#define NOPT (sizeof optimize_rows / sizeof optimize_rows[0])

/* [constraints]: row i switches constraint ckind[i] on. */
static const cb_param_def constraint_rows[] = {
    OREAL("constraints", "ratio_target", "", ratio_target, 1.0, 0.0, 1.0, 40.0,
          "target pressure ratio p2/p1 (default: the base design's at its duty)"),
    OREAL("constraints", "ratio_tolerance", "", limit[CB_OPT_C_RATIO], 1.0, 0.05, 1e-4, 1.0,
          "every running duty point's p2/p1 within this fraction of the target"),
    OREAL("constraints", "max_pressure_angle_deg", "deg", limit[CB_OPT_C_PRESSURE_ANGLE],
          CB_DEG, 30.0, 1.0, 89.0, "largest pressure angle of the cam"),
    OREAL("constraints", "min_curvature_margin", "", limit[CB_OPT_C_CURVATURE], 1.0, 2.0,
          0.0, 1000.0, "smallest pitch-curve radius / roller radius (undercut)"),
    OREAL("constraints", "min_p3_margin_bar", "bar", limit[CB_OPT_C_P3_MARGIN], CB_BAR, 0.0,
          -1000.0, 1000.0, "smallest p3 - min_p3 over the running duty points (cavitation)"),
    OREAL("constraints", "max_speed_rpm", "rpm", limit[CB_OPT_C_SPEED], CB_RPM, 3000.0, 1.0,
          1e6, "highest block speed over the duty points"),
    OREAL("constraints", "max_outer_diameter_mm", "mm", limit[CB_OPT_C_OUTER_DIAMETER], CB_MM,
          300.0, 1.0, 1e5, "housing outer diameter"),
    OREAL("constraints", "max_mass_kg", "kg", limit[CB_OPT_C_MASS], 1.0, 50.0, 1e-3, 1e6,
          "estimated mass"),
};
static const int ckind[] = {CB_OPT_C_RATIO, CB_OPT_C_RATIO, CB_OPT_C_PRESSURE_ANGLE,
                            CB_OPT_C_CURVATURE, CB_OPT_C_P3_MARGIN, CB_OPT_C_SPEED,
                            CB_OPT_C_OUTER_DIAMETER, CB_OPT_C_MASS};
#define NCON (sizeof constraint_rows / sizeof constraint_rows[0])

static cb_status constraints_item(void *user, const cb_ini_item *it, const char *dir,
                                  cb_error *err)
{
    cb_optimize_settings *s = user;
    if (!it->key)
        return CB_OK;
    const cb_param_def *row = cb_study_row_find(constraint_rows, NCON, it->section, it->key, err);
    if (!row)
        return CB_ERR_UNKNOWN_KEY;
    cb_status st = cb_param_set_text(s, row, it->value, dir, err);
    if (st == CB_OK)
        s->on[ckind[row - constraint_rows]] = 1;
    return st;
}

static int range_listed(const cb_optimize_settings *s, const char *name)
{
    for (int i = 0; i < s->nfree; i++)
        if (strcmp(s->free[i].name, name) == 0)
            return 1;
    for (int i = 0; i < s->nchoices; i++)
        if (strcmp(s->choice[i].name, name) == 0)
            return 1;
    return 0;
}

static cb_status free_item(void *user, const cb_ini_item *it, const char *dir, cb_error *err)
{
    (void)dir;
    cb_optimize_settings *s = user;
    if (!it->key)
        return CB_OK;
    cb_param_range r;
    cb_status st = cb_param_range_parse(it->key, it->value, &r, err);
    if (st != CB_OK)
        return cb_error_prefix(err, "[free] ");
    if (range_listed(s, r.name))
        return cb_error_set_param(err, CB_ERR_INPUT, r.name, "[free] %s: listed twice", r.name);
    if (r.integer)
        return cb_error_set_param(err, CB_ERR_INPUT, r.name,
                                  "[free] %s is a whole number: list its values in [choices]",
                                  r.name);
    if (r.nlevels > 0)
        return cb_error_set_param(err, CB_ERR_SYNTAX, r.name,
                                  "[free] %s = %s: a free key takes an interval FROM:TO (listed "
                                  "values go in [choices])",
                                  r.name, it->value);
    if (s->nfree >= CB_OPT_FREE_MAX)
        return cb_error_set_param(err, CB_ERR_RANGE, r.name, "[free]: more than %d keys",
                                  CB_OPT_FREE_MAX);
    s->free[s->nfree++] = r;
    return CB_OK;
}

static cb_status choices_item(void *user, const cb_ini_item *it, const char *dir, cb_error *err)
{
    (void)dir;
    cb_optimize_settings *s = user;
    if (!it->key)
        return CB_OK;
    cb_param_range r;
    cb_status st = cb_param_range_parse(it->key, it->value, &r, err);
    if (st != CB_OK)
        return cb_error_prefix(err, "[choices] ");
    if (range_listed(s, r.name))
        return cb_error_set_param(err, CB_ERR_INPUT, r.name, "[choices] %s: listed twice",
                                  r.name);
    if (r.nlevels == 0)
        return cb_error_set_param(err, CB_ERR_SYNTAX, r.name,
                                  "[choices] %s = %s: list the values (A,B,C, FROM:TO:N, or "
                                  "FROM:TO of a whole number); an interval goes in [free]",
                                  r.name, it->value);
    if (s->nchoices >= CB_OPT_CHOICE_MAX)
        return cb_error_set_param(err, CB_ERR_RANGE, r.name, "[choices]: more than %d keys",
                                  CB_OPT_CHOICE_MAX);
    s->choice[s->nchoices++] = r;
    return CB_OK;
}

static int combos_of(const cb_optimize_settings *s)
{
    long n = 1;
    for (int i = 0; i < s->nchoices; i++) {
        n *= s->choice[i].nlevels;
        if (n > CB_OPT_COMBOS_MAX)
            return CB_OPT_COMBOS_MAX + 1;
    }
    return (int)n;
}

cb_status cb_optimize_check(const cb_optimize_settings *s, cb_error *err)
{
    if (!s)
        return cb_error_set(err, CB_ERR_INPUT, "cb_optimize_check: NULL settings");
    char list[256];
    for (int k = 0; k < 2; k++) {
        const char *a = k ? s->local : s->global;
        if (!alg_known(a, list, sizeof list))
            return cb_error_set_param(err, CB_ERR_RANGE, k ? "optimize.local" : "optimize.global",
                                      "[optimize] %s = '%s' is unknown (%s)",
                                      k ? "local" : "global", a, list);
    }
    const int g = strcmp(s->global, "none") != 0 && s->budget_global > 0;
    const int l = strcmp(s->local, "none") != 0 && s->budget_local > 0;
    if (!g && !l)
        return cb_error_set_param(err, CB_ERR_INPUT, "optimize.budget_global",
                                  "[optimize]: neither stage runs (global and local are none or "
                                  "have budget 0)");
    if (s->nfree < 1 || s->nfree > CB_OPT_FREE_MAX)
        return cb_error_set_range(err, CB_ERR_INPUT, "free", s->nfree, 1, CB_OPT_FREE_MAX,
                                  "a study needs 1 to %d [free] keys (it has %d)",
                                  CB_OPT_FREE_MAX, s->nfree);
    if (s->nchoices < 0 || s->nchoices > CB_OPT_CHOICE_MAX)
        return cb_error_set(err, CB_ERR_INPUT, "more than %d [choices] keys", CB_OPT_CHOICE_MAX);
    if (combos_of(s) > CB_OPT_COMBOS_MAX)
        return cb_error_set_param(err, CB_ERR_RANGE, "choices",
                                  "[choices]: more than %d combinations", CB_OPT_COMBOS_MAX);
    for (int i = 0; i < s->nfree; i++)
        if (!(s->free[i].hi > s->free[i].lo))
            return cb_error_set_param(err, CB_ERR_RANGE, s->free[i].name,
                                      "[free] %s: TO must be above FROM", s->free[i].name);
    if (s->objective < 0 || s->objective > CB_OPT_OBJ_WEIGHTED)
        return cb_error_set(err, CB_ERR_RANGE, "objective %d unknown", s->objective);
    if (s->objective == CB_OPT_OBJ_WEIGHTED &&
        !(s->w_efficiency + s->w_mass + s->w_envelope + s->w_ripple > 0.0))
        return cb_error_set_param(err, CB_ERR_RANGE, "optimize.w_efficiency",
                                  "objective = weighted: every weight is 0");
    if (s->pareto < CB_OPT_PARETO_NONE || s->pareto > CB_OPT_PARETO_RIPPLE ||
        (s->pareto && (s->pareto_points < 2 || s->pareto_points > CB_OPT_PARETO_MAX)))
        return cb_error_set_range(err, CB_ERR_RANGE, "optimize.pareto_points", s->pareto_points,
                                  2, CB_OPT_PARETO_MAX, "pareto_points %d (allowed 2 to %d)",
                                  s->pareto_points, CB_OPT_PARETO_MAX);
    if (!(s->step >= 0.1 * CB_DEG && s->step <= 10.0 * CB_DEG))
        return cb_error_set_range(err, CB_ERR_RANGE, "optimize.step_deg", s->step / CB_DEG, 0.1,
                                  10.0, "step_deg %g (allowed 0.1 to 10)", s->step / CB_DEG);
    return cb_duty_check(&s->duty, err);
}

cb_status cb_optimize_load(const char *path, cb_optimize_settings *out, cb_error *err)
{
    if (!path || !out)
        return cb_error_set(err, CB_ERR_INPUT, "cb_optimize_load: NULL argument");
    cb_optimize_settings *s = malloc(sizeof *s);
    cb_duty_reader *dr = calloc(1, sizeof *dr);
    cb_status st = CB_OK;
    if (!s || !dr) {
        free(s);
        free(dr);
        return cb_error_set(err, CB_ERR_NOMEM, "out of memory");
    }
    cb_optimize_settings_default(s);
    cb_study_section secs[] = {
        {.name = "optimize", .rows = optimize_rows, .nrows = NOPT, .base = s},
        {.name = "free", .handler = free_item, .user = s},
        {.name = "choices", .handler = choices_item, .user = s},
        {.name = "constraints", .handler = constraints_item, .user = s},
        cb_duty_section(dr),
    };
    st = cb_study_file_read(path, secs, sizeof secs / sizeof secs[0], err);
    if (st == CB_OK && s->design_path[0]) {
        st = cb_design_load(s->design_path, &s->base, err);
        if (st != CB_OK)
            cb_error_prefix(err, "%s: [optimize] design: ", path);
    }
    if (st == CB_OK) {
        cb_duty_default(&s->duty, &s->base);
        st = cb_duty_reader_finish(dr, path, &s->duty, err);
    }
    if (st == CB_OK && s->nfree == 0)
        st = cb_error_set_param(err, CB_ERR_INPUT, "free",
                                "%s: no [free] keys (write KEY = FROM:TO, e.g. cam.stroke_mm = "
                                "6:10)",
                                path);
    if (st == CB_OK) {
        st = cb_optimize_check(s, err);
        if (st != CB_OK)
            cb_error_prefix(err, "%s: ", path);
    }
    if (st == CB_OK) {
        s->progress = out->progress;
        s->progress_ctx = out->progress_ctx;
        s->threads = out->threads;
        s->map_p1 = out->map_p1;
        s->map_q1 = out->map_q1;
        *out = *s;
    }
    free(s);
    free(dr);
    return st;
}

/* ---- the problem NLopt sees ---------------------------------------------------- */

typedef struct opt_ctx {
    const cb_optimize_settings *s;
    cb_optimize_result *r;
    size_t cap;
    int nnames;
    const char *names[CB_OPT_CHOICE_MAX + CB_OPT_FREE_MAX];
    double choice[CB_OPT_CHOICE_MAX];
    int combo, stage, pareto_index;
    /* normalisers: the reference's terms */
    double n_loss, n_mass, n_env, n_ripple;
    /* the epsilon bound of a Pareto point: 0 none, else CB_OPT_PARETO_* */
    int bound_kind;
    double bound;
    int penalty_mode;
    /* the last candidate (objective and constraints come at the same x) */
    int have_last;
    double last_x[CB_OPT_FREE_MAX];
    size_t last;
    /* the best of the current stage */
    int stage_feasible;
    double stage_best_merit, stage_best_x[CB_OPT_FREE_MAX];
    double stage_any_merit, stage_any_x[CB_OPT_FREE_MAX];
    int stage_any;
    /* the best overall */
    int best_found;
    double best_merit;
    cb_evaluation *ev;
    cb_design *d;
    nlopt_opt opt;
    cb_status fail;
    cb_error fail_err;
} opt_ctx;

static double term_envelope(const cb_evaluation *e)
{
    return CB_PI / 4.0 * e->outer_diameter * e->outer_diameter * e->length;
}

/* The objective in natural units (efficiency, kg, L, %, the weighted sum)
 * and the merit NLopt minimises. */
static void objective_of(const opt_ctx *c, const cb_evaluation *e, double *natural,
                         double *merit)
{
    const double t_loss = (1.0 - e->efficiency) / c->n_loss, t_mass = e->mass / c->n_mass,
                 t_env = term_envelope(e) / c->n_env, t_rip = e->q2_ripple_max_pct / c->n_ripple;
    const cb_optimize_settings *s = c->s;
    switch (s->objective) {
    case CB_OPT_OBJ_MASS: *natural = e->mass; *merit = t_mass; break;
    case CB_OPT_OBJ_ENVELOPE: *natural = term_envelope(e) / CB_LITRE; *merit = t_env; break;
    case CB_OPT_OBJ_RIPPLE: *natural = e->q2_ripple_max_pct; *merit = t_rip; break;
    case CB_OPT_OBJ_WEIGHTED:
        *merit = s->w_efficiency * t_loss + s->w_mass * t_mass + s->w_envelope * t_env +
                 s->w_ripple * t_rip;
        *natural = *merit;
        break;
    default: *natural = e->efficiency; *merit = t_loss; break;
    }
}

/* Constraint values (SI) and normalised margins of an evaluation that ran. */
static void margins_of(const opt_ctx *c, const cb_evaluation *e, double *value, double *margin)
{
    const cb_optimize_settings *s = c->s;
    const double t = s->ratio_target;
    /* without a target (no ratio constraint) the deviation is not defined */
    const double worst = t > 0.0 ? fmax(fabs(e->ratio_min / t - 1.0), fabs(e->ratio_max / t - 1.0))
                                 : NAN;
    value[CB_OPT_C_RATIO] = worst;
    margin[CB_OPT_C_RATIO] = (worst - s->limit[CB_OPT_C_RATIO]) / s->limit[CB_OPT_C_RATIO];
    value[CB_OPT_C_PRESSURE_ANGLE] = e->max_pressure_angle;
    margin[CB_OPT_C_PRESSURE_ANGLE] = e->max_pressure_angle / s->limit[CB_OPT_C_PRESSURE_ANGLE] - 1.0;
    value[CB_OPT_C_CURVATURE] = e->curvature_margin;
    margin[CB_OPT_C_CURVATURE] = s->limit[CB_OPT_C_CURVATURE] > 0.0
                                     ? 1.0 - e->curvature_margin / s->limit[CB_OPT_C_CURVATURE]
                                     : -e->curvature_margin;
    value[CB_OPT_C_P3_MARGIN] = e->p3_margin_min;
    margin[CB_OPT_C_P3_MARGIN] = (s->limit[CB_OPT_C_P3_MARGIN] - e->p3_margin_min) /
                                 fmax(fabs(s->limit[CB_OPT_C_P3_MARGIN]), CB_BAR);
    value[CB_OPT_C_SPEED] = e->speed_max_rpm * CB_RPM;
    margin[CB_OPT_C_SPEED] = value[CB_OPT_C_SPEED] / s->limit[CB_OPT_C_SPEED] - 1.0;
    value[CB_OPT_C_OUTER_DIAMETER] = e->outer_diameter;
    margin[CB_OPT_C_OUTER_DIAMETER] = e->outer_diameter / s->limit[CB_OPT_C_OUTER_DIAMETER] - 1.0;
    value[CB_OPT_C_MASS] = e->mass;
    margin[CB_OPT_C_MASS] = e->mass / s->limit[CB_OPT_C_MASS] - 1.0;
    for (int k = 0; k < CB_OPT_C_COUNT; k++)
        if (!isfinite(margin[k]))
            margin[k] = OPT_PENALTY_MARGIN;
}

static double bound_term(int kind, const cb_optimize_eval *h)
{
    return kind == CB_OPT_PARETO_MASS ? h->mass : h->ripple;
}

/* Score evaluation e into history record h (choice, x, stage set). */
static void score(opt_ctx *c, const cb_evaluation *e, const char *refused, cb_optimize_eval *h)
{
    const cb_optimize_settings *s = c->s;
    h->status = refused ? CB_EVAL_INFEASIBLE : (int)e->status;
    for (int k = 0; k < CB_OPT_C_COUNT; k++) {
        h->value[k] = NAN;
        h->margin[k] = OPT_PENALTY_MARGIN;
    }
    h->efficiency = h->mass = h->envelope = h->ripple = NAN;
    h->objective = NAN;
    h->merit = OPT_PENALTY;
    h->feasible = 0;
    if (refused || e->status != CB_EVAL_OK) {
        snprintf(h->reason, sizeof h->reason, "%s", refused ? refused : e->reason);
        if (!h->reason[0])
            snprintf(h->reason, sizeof h->reason, "%s", cb_evaluation_status_name(e->status));
        return;
    }
    h->efficiency = e->efficiency;
    h->mass = e->mass;
    h->envelope = term_envelope(e);
    h->ripple = e->q2_ripple_max_pct;
    double natural, merit;
    objective_of(c, e, &natural, &merit);
    margins_of(c, e, h->value, h->margin);
    h->objective = natural;
    h->merit = isfinite(merit) ? merit : OPT_PENALTY;
    h->feasible = isfinite(natural);
    h->reason[0] = '\0';
    for (int k = 0; k < CB_OPT_C_COUNT; k++) {
        if (!s->on[k] || h->margin[k] <= OPT_FEAS_TOL)
            continue;
        if (h->feasible) {
            const double u = cinfo[k].scale;
            if (k == CB_OPT_C_RATIO)
                snprintf(h->reason, sizeof h->reason,
                         "constraint ratio: p2/p1 %.4g..%.4g is %.3g%% from the target %.4g "
                         "(tolerance %.3g%%)",
                         e->ratio_min, e->ratio_max, 100.0 * h->value[k], s->ratio_target,
                         100.0 * s->limit[k]);
            else
                snprintf(h->reason, sizeof h->reason, "constraint %s: %.6g%s%s (limit %.6g)",
                         cinfo[k].name, h->value[k] / u, cinfo[k].unit[0] ? " " : "",
                         cinfo[k].unit, s->limit[k] / u);
        }
        h->feasible = 0;
    }
    if (c->bound_kind && h->feasible && bound_term(c->bound_kind, h) > c->bound * (1.0 + 1e-12)) {
        h->feasible = 0;
        snprintf(h->reason, sizeof h->reason, "Pareto bound: %s %.6g above %.6g",
                 c->bound_kind == CB_OPT_PARETO_MASS ? "mass_kg" : "ripple_pct",
                 bound_term(c->bound_kind, h), c->bound);
    }
}

static cb_optimize_eval *history_add(opt_ctx *c)
{
    cb_optimize_result *r = c->r;
    if (r->nhistory == c->cap) {
        size_t cap = c->cap ? 2 * c->cap : 256;
        cb_optimize_eval *h = realloc(r->history, cap * sizeof *h);
        if (!h)
            return NULL;
        r->history = h;
        c->cap = cap;
    }
    cb_optimize_eval *h = &r->history[r->nhistory++];
    memset(h, 0, sizeof *h);
    h->index = (int)r->nhistory;
    return h;
}

static void track_best(opt_ctx *c, cb_optimize_eval *h)
{
    cb_optimize_result *r = c->r;
    if (h->feasible && (!c->best_found || h->merit < c->best_merit)) {
        c->best_found = 1;
        c->best_merit = h->merit;
        r->best_index = h->index;
        r->best_value = h->objective;
    }
    h->best_so_far = c->best_found ? r->best_value : NAN;
}

static double violation(const opt_ctx *c, const cb_optimize_eval *h)
{
    double v = 0.0;
    for (int k = 0; k < CB_OPT_C_COUNT; k++)
        if (c->s->on[k])
            v += fmax(0.0, h->margin[k]);
    if (c->bound_kind && isfinite(h->mass))
        v += fmax(0.0, bound_term(c->bound_kind, h) / c->bound - 1.0);
    return v;
}

/* Evaluate the candidate at scaled x (or use the last one). */
static const cb_optimize_eval *candidate(opt_ctx *c, const double *x)
{
    const cb_optimize_settings *s = c->s;
    const int n = s->nfree;
    if (c->have_last && memcmp(x, c->last_x, (size_t)n * sizeof *x) == 0)
        return &c->r->history[c->last];
    cb_optimize_eval *h = history_add(c);
    if (!h) {
        c->fail = cb_error_set(&c->fail_err, CB_ERR_NOMEM, "out of memory");
        return NULL;
    }
    h->stage = c->stage;
    h->combo = c->combo;
    h->pareto_index = c->pareto_index;
    double values[CB_OPT_CHOICE_MAX + CB_OPT_FREE_MAX];
    for (int i = 0; i < s->nchoices; i++)
        values[i] = h->choice[i] = c->choice[i];
    for (int i = 0; i < n; i++) {
        const double u = fmin(1.0, fmax(0.0, x[i]));
        h->x[i] = s->free[i].lo + u * (s->free[i].hi - s->free[i].lo);
        values[s->nchoices + i] = h->x[i];
    }
    cb_error e;
    const char *refused = NULL;
    if (cb_design_variant(&s->base, (size_t)c->nnames, c->names, values, c->d, &e) != CB_OK)
        refused = e.message;
    else if (cb_design_evaluate(c->d, &s->duty, s->step, c->ev, &e) != CB_OK)
        refused = e.message;
    score(c, c->ev, refused, h);
    track_best(c, h);
    c->have_last = 1;
    memcpy(c->last_x, x, (size_t)n * sizeof *x);
    c->last = (size_t)(h - c->r->history);
    /* the stage's best, feasible first */
    const double pm = h->merit + OPT_PENALTY_WEIGHT * violation(c, h);
    if (h->feasible && (!c->stage_feasible || h->merit < c->stage_best_merit)) {
        c->stage_feasible = 1;
        c->stage_best_merit = h->merit;
        memcpy(c->stage_best_x, x, (size_t)n * sizeof *x);
    }
    if (!c->stage_any || pm < c->stage_any_merit) {
        c->stage_any = 1;
        c->stage_any_merit = pm;
        memcpy(c->stage_any_x, x, (size_t)n * sizeof *x);
    }
    if (s->progress)
        s->progress(s->progress_ctx, 1);
    return h;
}

static double nl_objective(unsigned n, const double *x, double *grad, void *data)
{
    (void)n;
    (void)grad; /* derivative-free algorithms only */
    opt_ctx *c = data;
    const cb_optimize_eval *h = candidate(c, x);
    if (!h) {
        nlopt_force_stop(c->opt);
        return OPT_PENALTY;
    }
    /* a Pareto point maximises the efficiency within its bound */
    double f = c->bound_kind && h->status == CB_EVAL_OK ? (1.0 - h->efficiency) / c->n_loss
                                                        : h->merit;
    if (c->penalty_mode)
        f += OPT_PENALTY_WEIGHT * violation(c, h);
    return isfinite(f) ? f : OPT_PENALTY;
}

static void nl_constraints(unsigned m, double *result, unsigned n, const double *x,
                           double *grad, void *data)
{
    (void)n;
    (void)grad;
    opt_ctx *c = data;
    const cb_optimize_eval *h = candidate(c, x);
    unsigned j = 0;
    for (int k = 0; k < CB_OPT_C_COUNT && j < m; k++)
        if (c->s->on[k])
            result[j++] = h ? h->margin[k] : OPT_PENALTY_MARGIN;
    if (c->bound_kind && j < m)
        result[j++] = h && isfinite(h->mass) ? bound_term(c->bound_kind, h) / c->bound - 1.0
                                             : OPT_PENALTY_MARGIN;
    for (unsigned i = 0; i < m; i++)
        if (!isfinite(result[i]))
            result[i] = OPT_PENALTY_MARGIN;
    if (!h)
        nlopt_force_stop(c->opt);
}

/* One stage from x (scaled, updated to the stage's best). */
static cb_status run_stage(opt_ctx *c, const char *alg, int budget, int local, double *x,
                           cb_error *err)
{
    const cb_optimize_settings *s = c->s;
    const unsigned n = (unsigned)s->nfree;
    nlopt_opt o = nlopt_create(nlopt_algorithm_from_string(alg), n);
    nlopt_opt sub = nlopt_create(NLOPT_LN_COBYLA, n);
    if (!o || !sub) {
        nlopt_destroy(o);
        nlopt_destroy(sub);
        return cb_error_set(err, CB_ERR_NOMEM, "NLopt: cannot create %s", alg);
    }
    double lb[CB_OPT_FREE_MAX], ub[CB_OPT_FREE_MAX], tol[CB_OPT_C_COUNT + 1];
    for (unsigned i = 0; i < n; i++) {
        lb[i] = 0.0;
        ub[i] = 1.0;
    }
    unsigned m = 0;
    for (int k = 0; k < CB_OPT_C_COUNT; k++)
        m += s->on[k] ? 1u : 0u;
    if (c->bound_kind)
        m++;
    for (unsigned i = 0; i < m; i++)
        tol[i] = OPT_FEAS_TOL;
    nlopt_set_lower_bounds(o, lb);
    nlopt_set_upper_bounds(o, ub);
    nlopt_set_maxeval(o, budget);
    nlopt_set_min_objective(o, nl_objective, c);
    nlopt_set_xtol_rel(o, 1e-6);
    if (local)
        nlopt_set_initial_step1(o, OPT_LOCAL_STEP);
    nlopt_set_lower_bounds(sub, lb);
    nlopt_set_upper_bounds(sub, ub);
    nlopt_set_xtol_rel(sub, 1e-4);
    nlopt_set_maxeval(sub, budget);
    nlopt_set_local_optimizer(o, sub); /* for the algorithms that take one (MLSL) */
    c->penalty_mode = 0;
    if (m > 0 && nlopt_add_inequality_mconstraint(o, m, nl_constraints, c, tol) != NLOPT_SUCCESS)
        c->penalty_mode = 1; /* the algorithm takes no constraints: penalties */
    c->opt = o;
    c->have_last = 0;
    c->stage_feasible = c->stage_any = 0;
    /* reproducible: the generator seeded per stage and combination */
    nlopt_srand((unsigned long)s->seed + 7919ul * (unsigned long)c->combo +
                104729ul * (unsigned long)c->stage + 15485863ul * (unsigned long)c->pareto_index);
    for (unsigned i = 0; i < n; i++)
        x[i] = fmin(1.0, fmax(0.0, x[i]));
    double f = 0.0;
    nlopt_result res = nlopt_optimize(o, x, &f);
    nlopt_destroy(sub);
    nlopt_destroy(o);
    c->opt = NULL;
    if (c->fail != CB_OK) {
        *err = c->fail_err;
        return c->fail;
    }
    if (res == NLOPT_INVALID_ARGS && !c->stage_any)
        return cb_error_set_param(err, CB_ERR_INPUT, local ? "optimize.local" : "optimize.global",
                                  "NLopt %s refused the problem (%d free keys, %u constraints)",
                                  alg, s->nfree, m);
    if (res == NLOPT_OUT_OF_MEMORY)
        return cb_error_set(err, CB_ERR_NOMEM, "NLopt %s: out of memory", alg);
    if (c->stage_feasible)
        memcpy(x, c->stage_best_x, n * sizeof *x);
    else if (c->stage_any)
        memcpy(x, c->stage_any_x, n * sizeof *x);
    return CB_OK;
}

void cb_optimize_free(cb_optimize_result *r)
{
    if (!r)
        return;
    free(r->history);
    r->history = NULL;
    r->nhistory = 0;
}

static void set_combo(opt_ctx *c, int k)
{
    const cb_optimize_settings *s = c->s;
    c->combo = k;
    for (int i = s->nchoices - 1; i >= 0; i--) { /* the last key fastest */
        const int nl = s->choice[i].nlevels;
        c->choice[i] = s->choice[i].level[k % nl];
        k /= nl;
    }
}

/* The scaled point of a history record. */
static void scaled_of(const cb_optimize_settings *s, const cb_optimize_eval *h, double *x)
{
    for (int i = 0; i < s->nfree; i++)
        x[i] = (h->x[i] - s->free[i].lo) / (s->free[i].hi - s->free[i].lo);
}

static int combo_of_choices(const cb_optimize_settings *s, const double *choice)
{
    int k = 0;
    for (int i = 0; i < s->nchoices; i++) {
        int j = 0;
        while (j < s->choice[i].nlevels && s->choice[i].level[j] != choice[i])
            j++;
        if (j == s->choice[i].nlevels)
            return -1;
        k = k * s->choice[i].nlevels + j;
    }
    return k;
}

static void no_feasible_message(const opt_ctx *c, cb_optimize_result *r)
{
    const cb_optimize_settings *s = c->s;
    size_t broken[CB_OPT_C_COUNT] = {0}, refused = 0, ran = 0;
    for (size_t i = 0; i < r->nhistory; i++) {
        const cb_optimize_eval *h = &r->history[i];
        if (h->status != CB_EVAL_OK) {
            refused++;
            continue;
        }
        ran++;
        for (int k = 0; k < CB_OPT_C_COUNT; k++)
            if (s->on[k] && h->margin[k] > OPT_FEAS_TOL)
                broken[k]++;
    }
    int worst = -1;
    for (int k = 0; k < CB_OPT_C_COUNT; k++)
        if (s->on[k] && broken[k] && (worst < 0 || broken[k] > broken[worst]))
            worst = k;
    if (worst >= 0)
        snprintf(r->message, sizeof r->message,
                 "no feasible design in %zu evaluations: constraint %s is broken by %zu of the "
                 "%zu that ran (%zu refused)",
                 r->nhistory, cinfo[worst].name, broken[worst], ran, refused);
    else
        snprintf(r->message, sizeof r->message,
                 "no feasible design in %zu evaluations: %zu refused or without a running duty "
                 "point",
                 r->nhistory, refused);
}

static void constraint_rows_at(const cb_optimize_settings *s, const cb_optimize_eval *h,
                               cb_optimize_result *r)
{
    r->nconstraints = 0;
    for (int k = 0; k < CB_OPT_C_COUNT; k++) {
        if (!s->on[k])
            continue;
        cb_optimize_constraint_row *row = &r->constraints[r->nconstraints++];
        memset(row, 0, sizeof *row);
        snprintf(row->name, sizeof row->name, "%s", cinfo[k].name);
        snprintf(row->unit, sizeof row->unit, "%s", cinfo[k].unit);
        row->value = h->value[k] / cinfo[k].scale;
        row->limit = s->limit[k] / cinfo[k].scale;
        row->satisfied = h->status == CB_EVAL_OK && h->margin[k] <= OPT_FEAS_TOL;
    }
}

/* The Pareto front: for each bound eps on the second objective between the
 * lowest and highest among the feasible candidates, the local stage from the
 * best candidate within the bound maximises the efficiency with the extra
 * constraint; the point is the best feasible candidate within the bound. */
static cb_status pareto_front(opt_ctx *c, cb_error *err)
{
    const cb_optimize_settings *s = c->s;
    cb_optimize_result *r = c->r;
    const int kind = s->pareto;
    double lo = 0.0, hi = 0.0;
    int any = 0;
    for (size_t i = 0; i < r->nhistory; i++) {
        const cb_optimize_eval *h = &r->history[i];
        if (!h->feasible)
            continue;
        const double v = bound_term(kind, h);
        lo = any ? fmin(lo, v) : v;
        hi = any ? fmax(hi, v) : v;
        any = 1;
    }
    if (!any)
        return CB_OK;
    const char *alg = strcmp(s->local, "none") != 0 ? s->local : "LN_COBYLA";
    const int budget = s->budget_local > 0 ? s->budget_local : 20;
    for (int k = 0; k < s->pareto_points; k++) {
        const double eps = k == s->pareto_points - 1 ? hi : lo + (hi - lo) * k / (s->pareto_points - 1);
        /* the start: the most efficient feasible candidate within eps */
        const cb_optimize_eval *start = NULL;
        for (size_t i = 0; i < r->nhistory; i++) {
            const cb_optimize_eval *h = &r->history[i];
            if (h->feasible && bound_term(kind, h) <= eps * (1.0 + 1e-12) &&
                (!start || h->efficiency > start->efficiency))
                start = h;
        }
        if (!start)
            continue;
        const int combo = combo_of_choices(s, start->choice);
        double x[CB_OPT_FREE_MAX];
        scaled_of(s, start, x);
        if (combo >= 0) {
            set_combo(c, combo);
            c->stage = 3;
            c->pareto_index = k;
            c->bound_kind = kind;
            c->bound = eps > 0.0 ? eps : 1e-12;
            cb_status st = run_stage(c, alg, budget, 1, x, err);
            c->bound_kind = 0;
            if (st != CB_OK)
                return st;
        }
        cb_optimize_pareto_point *p = &r->pareto[r->npareto++];
        memset(p, 0, sizeof *p);
        p->index = k;
        p->bound = eps;
        const cb_optimize_eval *best = NULL;
        for (size_t i = 0; i < r->nhistory; i++) {
            const cb_optimize_eval *h = &r->history[i];
            if (h->status != CB_EVAL_OK || !isfinite(h->efficiency) ||
                !(bound_term(kind, h) <= eps * (1.0 + 1e-12)))
                continue;
            int ok = 1;
            for (int q = 0; q < CB_OPT_C_COUNT; q++)
                if (s->on[q] && h->margin[q] > OPT_FEAS_TOL)
                    ok = 0;
            if (ok && (!best || h->efficiency > best->efficiency))
                best = h;
        }
        if (best) {
            p->feasible = 1;
            p->efficiency = best->efficiency;
            p->mass = best->mass;
            p->ripple = best->ripple;
            memcpy(p->x, best->x, sizeof p->x);
            memcpy(p->choice, best->choice, sizeof p->choice);
        } else {
            p->efficiency = p->mass = p->ripple = NAN;
        }
    }
    c->pareto_index = 0;
    return CB_OK;
}

cb_status cb_optimize_run(const cb_optimize_settings *in, cb_optimize_result *r, cb_error *err)
{
    if (!in || !r)
        return cb_error_set(err, CB_ERR_INPUT, "cb_optimize_run: NULL argument");
    memset(r, 0, sizeof *r);
    cb_status st = cb_optimize_check(in, err);
    if (st != CB_OK)
        return st;
    r->settings = *in;
    cb_optimize_settings *s = &r->settings;
    opt_ctx *c = calloc(1, sizeof *c);
    if (!c)
        return cb_error_set(err, CB_ERR_NOMEM, "out of memory");
    c->ev = malloc(sizeof *c->ev);
    c->d = malloc(sizeof *c->d);
    if (!c->ev || !c->d) {
        st = cb_error_set(err, CB_ERR_NOMEM, "out of memory");
        goto done;
    }
    c->s = s;
    c->r = r;
    for (int i = 0; i < s->nchoices; i++)
        c->names[c->nnames++] = s->choice[i].name;
    for (int i = 0; i < s->nfree; i++)
        c->names[c->nnames++] = s->free[i].name;

    /* the reference: the base design itself */
    st = cb_design_evaluate(&s->base, &s->duty, s->step, &r->reference, err);
    if (st != CB_OK)
        goto done;
    const cb_evaluation *re = &r->reference;
    if (s->on[CB_OPT_C_RATIO] && !(s->ratio_target > 0.0)) {
        if (re->status != CB_EVAL_OK) {
            st = cb_error_set_param(err, CB_ERR_INPUT, "constraints.ratio_target",
                                    "the base design does not run at its duty (%s): give "
                                    "[constraints] ratio_target",
                                    re->reason);
            goto done;
        }
        s->ratio_target = 0.5 * (re->ratio_min + re->ratio_max);
    }
    const int ref_ok = re->status == CB_EVAL_OK;
    c->n_loss = ref_ok && 1.0 - re->efficiency > 0.01 ? 1.0 - re->efficiency : 0.01;
    c->n_mass = ref_ok && re->mass > 0.0 ? re->mass : 1.0;
    c->n_env = ref_ok && term_envelope(re) > 0.0 ? term_envelope(re) : CB_LITRE;
    c->n_ripple = ref_ok && re->q2_ripple_max_pct > 0.1 ? re->q2_ripple_max_pct : 0.1;
    {
        cb_optimize_eval *h = history_add(c);
        if (!h) {
            st = cb_error_set(err, CB_ERR_NOMEM, "out of memory");
            goto done;
        }
        h->stage = 0;
        for (int i = 0; i < s->nchoices; i++)
            cb_design_get(&s->base, s->choice[i].name, &h->choice[i], NULL);
        for (int i = 0; i < s->nfree; i++)
            cb_design_get(&s->base, s->free[i].name, &h->x[i], NULL);
        score(c, re, NULL, h);
        h->combo = combo_of_choices(s, h->choice);
        r->reference_value = h->objective;
        r->reference_feasible = h->feasible;
        track_best(c, h);
        if (s->progress)
            s->progress(s->progress_ctx, 1);
    }
    double x0[CB_OPT_FREE_MAX];
    scaled_of(s, &r->history[0], x0);
    r->ncombos = combos_of(s);
    for (int k = 0; k < r->ncombos; k++) {
        set_combo(c, k);
        c->pareto_index = 0;
        double x[CB_OPT_FREE_MAX];
        memcpy(x, x0, sizeof x);
        if (strcmp(s->global, "none") != 0 && s->budget_global > 0) {
            c->stage = 1;
            if ((st = run_stage(c, s->global, s->budget_global, 0, x, err)) != CB_OK)
                goto done;
        }
        if (strcmp(s->local, "none") != 0 && s->budget_local > 0) {
            c->stage = 2;
            if ((st = run_stage(c, s->local, s->budget_local, 1, x, err)) != CB_OK)
                goto done;
        }
    }
    if (s->pareto && (st = pareto_front(c, err)) != CB_OK)
        goto done;

    r->evaluations = (int)r->nhistory;
    r->found = c->best_found;
    if (!r->found) {
        no_feasible_message(c, r);
        r->best_value = NAN;
        r->best_index = 0;
        constraint_rows_at(s, &r->history[0], r);
        goto done;
    }
    const cb_optimize_eval *b = &r->history[r->best_index - 1];
    if (b->stage == 0) {
        r->best = s->base;
        r->best_eval = r->reference;
    } else {
        double values[CB_OPT_CHOICE_MAX + CB_OPT_FREE_MAX];
        for (int i = 0; i < s->nchoices; i++)
            values[i] = b->choice[i];
        for (int i = 0; i < s->nfree; i++)
            values[s->nchoices + i] = b->x[i];
        if ((st = cb_design_variant(&s->base, (size_t)c->nnames, c->names, values, &r->best,
                                    err)) != CB_OK ||
            (st = cb_design_evaluate(&r->best, &s->duty, s->step, &r->best_eval, err)) != CB_OK)
            goto done;
    }
    snprintf(r->best.name, sizeof r->best.name, "optimized");
    constraint_rows_at(s, b, r);
done:
    free(c->ev);
    free(c->d);
    free(c);
    if (st != CB_OK)
        cb_optimize_free(r);
    return st;
}
