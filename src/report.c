/* camboost: the full study of a design: settings, the studies in turn, and
 * every study's files (see camboost/report.h; index.html: report_html.c). */
#include "camboost/report.h"

#include <ctype.h>
#include <math.h>
#include <omp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "camboost/cam.h"
#include "camboost/datadir.h"
#include "camboost/units.h"
#include "csv.h"
#include "fields_impl.h"
#include "ini.h"
#include "output_impl.h"
#include "report_impl.h"

/* Angular step of the kinematics summary (as `camboost design`). */
#define SUMMARY_STEP (0.1 * CB_DEG)
/* Block speed of kinematics.csv (as `camboost kinematics`). */
#define KINEMATICS_RPM 500.0

/* ---- the design as the report shows it (design.json) --------------------- */

static const char *cam_law_text(const void *r)
{
    return cb_cam_law_by_id(((const cb_report *)r)->design.cam_law)->name;
}

/* The curvature margin and its pitch radius mean nothing where the cam is
 * never convex toward the roller. */
static int convex(const cb_report *r) { return r->summary.min_curvature_margin < CB_MARGIN_NONE; }
static double margin(const void *r)
{
    return convex(r) ? ((const cb_report *)r)->summary.min_curvature_margin : NAN;
}
static double pitch_radius_mm(const void *r)
{
    return convex(r) ? ((const cb_report *)r)->summary.min_pitch_radius / CB_MM : NAN;
}

#define D_REAL(member, nm, un, sc, fmt, desc) CB_F_REAL(cb_report, member, nm, un, sc, fmt, 0u, desc)

static const cb_field design_fields[] = {
    CB_F_TEXT(cb_report, design.name, "design", 0u, "name of the design"),
    CB_F_INT(cb_report, design.pistons, "pistons", 0u, "N_P"),
    CB_F_INT(cb_report, design.lobes, "lobes", 0u, "N_L"),
    {.name = "cam_law", .unit = "", .description = "cam law", .type = CB_FIELD_TEXT, .text = cam_law_text},
    D_REAL(summary.stroke, "stroke_mm", "mm", CB_MM, "%.3f", "max - min of the roller-centre radius"),
    D_REAL(design.head_diameter, "head_diameter_mm", "mm", CB_MM, "%.3f", "piston head diameter"),
    D_REAL(design.foot_diameter, "foot_diameter_mm", "mm", CB_MM, "%.3f", "piston foot diameter"),
    D_REAL(summary.motor_displacement, "motor_displacement_cc", "cc/rev", CB_CC, "%.3f", "D_M (eq. 3)"),
    D_REAL(summary.pump_displacement, "pump_displacement_cc", "cc/rev", CB_CC, "%.3f", "D_P (eq. 4)"),
    D_REAL(summary.ratio_theoretical, "ratio_theoretical", "", 1.0, "%.4f", "r = D_M / D_P (eq. 5)"),
    D_REAL(summary.max_pressure_angle, "max_pressure_angle_deg", "deg", CB_DEG, "%.2f", "largest pressure angle"),
    {.name = "min_curvature_margin", .unit = "", .type = CB_FIELD_REAL, .get = margin, .format = "%.2f",
     .description = "smallest |pitch radius| / roller radius where the cam is convex toward the roller (none if never)"},
    {.name = "min_pitch_radius_mm", .unit = "mm", .type = CB_FIELD_REAL, .get = pitch_radius_mm, .format = "%.1f",
     .description = "signed pitch-curve radius where that margin is"},
    D_REAL(summary.ideal_ripple_pump, "ideal_ripple_pump_pct", "%", 1.0, "%.3f", "kinematic pump flow ripple, +- of the mean"),
    D_REAL(summary.ideal_ripple_motor, "ideal_ripple_motor_pct", "%", 1.0, "%.3f", "kinematic motor flow ripple"),
    D_REAL(design.head_dead_volume, "head_dead_volume_cc", "cc", CB_CC, "%.3f", "head chamber dead volume"),
    D_REAL(design.foot_dead_volume, "foot_dead_volume_cc", "cc", CB_CC, "%.3f", "foot chamber dead volume"),
};

const cb_field_table cb_report_design_fields = {
    .name = "report_design",
    .description = "the design's derived quantities in a report (design.json, camboost design --json)",
    .fields = design_fields,
    .n = CB_F_COUNT(design_fields),
    .record_size = sizeof(cb_report),
};

/* ---- settings ------------------------------------------------------------- */

const char *cb_report_study_name(cb_report_study s)
{
    static const char *const names[CB_REPORT_STUDIES] = {"point", "ripple", "map", "compare"};
    return s >= 0 && s < CB_REPORT_STUDIES ? names[s] : "unknown";
}

void cb_report_settings_default(cb_report_settings *s, const cb_design *d)
{
    memset(s, 0, sizeof *s);
    cb_conditions_default(&s->point);
    s->point.form = CB_FORM_P1_Q1;
    s->point.p1 = 200.0 * CB_BAR;
    s->point.q1 = 20.0 * CB_LPM;
    cb_map_settings_default(&s->map);
    cb_ripple_settings_default(&s->ripple, d);
    cb_write_options_default(&s->write);
}

void cb_report_free(cb_report *r)
{
    if (!r)
        return;
    cb_point_angles_free(&r->angles);
    cb_map_free(&r->map);
    cb_ripple_free(&r->ripple);
    cb_compare_free(&r->compare);
    memset(r, 0, sizeof *r);
    r->map.best = -1;
}

/* ---- the studies ---------------------------------------------------------- */

/* Progress from the comparison's threads, serialised. */
typedef struct ticker {
    cb_progress_fn fn;
    void *ctx;
    omp_lock_t lock;
} ticker;

static void tick(void *c)
{
    ticker *t = c;
    omp_set_lock(&t->lock);
    t->fn(t->ctx, 1);
    omp_unset_lock(&t->lock);
}

static void stage(const cb_report_settings *s, cb_report_study k, int finished)
{
    if (s->stage)
        s->stage(s->progress_ctx, k, finished);
}

static void progress1(const cb_report_settings *s)
{
    if (s->progress)
        s->progress(s->progress_ctx, 1);
}

/* A study that gives no result for this design, as opposed to bad input. */
static int no_result(cb_status st) { return st == CB_ERR_NOT_CONVERGED || st == CB_ERR_NUMERIC; }

static void record(cb_report *r, cb_report_study k, cb_status st, const char *msg)
{
    r->status[k] = st;
    snprintf(r->message[k], sizeof r->message[k], "%s", msg);
    r->failed++;
}

/* The first line of the bench file says it was generated for illustration.
 * Read through the bounded reader like every user file (a FIFO, a device
 * or an endless file is refused there, never waited on); a file it
 * refuses is no illustration, and the bench reader reports why. */
static int illustration(const char *path)
{
    char *text;
    size_t len;
    if (!path[0] || cb_text_read_file(path, CB_CSV_MAX_BYTES, "a CSV file", &text, &len, NULL) != CB_OK)
        return 0;
    int yes = 0;
    if (text[0] == '#') {
        const size_t n = strcspn(text, "\n");
        text[n] = '\0';
        for (char *c = text; *c; c++)
            *c = (char)tolower((unsigned char)*c);
        yes = strstr(text, "generated for illustration") != NULL;
    }
    free(text);
    return yes;
}

/* Which bench file, if any (see report.h). */
static cb_status choose_bench(const cb_design *d, const cb_report_settings *s, cb_report *r,
                              cb_error *err)
{
    const char *path = s->measured;
    char found[CB_PATH_MAX];
    if (path) {
        r->bench = CB_REPORT_BENCH_GIVEN;
    } else {
        cb_design ref;
        cb_design_reference(&ref);
        const int reference = !s->design_path && memcmp(&ref, d, sizeof ref) == 0;
        r->bench = reference ? CB_REPORT_BENCH_REFERENCE : CB_REPORT_BENCH_NONE;
        path = reference ? CB_REPORT_REFERENCE_BENCH : "";
        cb_error e;
        if (reference && cb_data_path(CB_REPORT_REFERENCE_BENCH, found, sizeof found, &e) == CB_OK) {
            path = found;
        } else if (reference) {
            r->bench = CB_REPORT_BENCH_NOT_FOUND;
            snprintf(r->message[CB_REPORT_COMPARE], sizeof r->message[0], "%s", e.message);
        }
    }
    if (strlen(path) >= sizeof r->measured)
        return cb_error_set_param(err, CB_ERR_INPUT, "report.measured",
                                  "report.measured: path longer than %zu characters: %.200s",
                                  sizeof r->measured - 1, path);
    snprintf(r->measured, sizeof r->measured, "%s", path);
    r->illustration = r->bench <= CB_REPORT_BENCH_REFERENCE && illustration(path);
    return CB_OK;
}

static int compares(const cb_report *r)
{
    return r->bench == CB_REPORT_BENCH_GIVEN || r->bench == CB_REPORT_BENCH_REFERENCE;
}

static cb_status run_point(const cb_model *m, const cb_report_settings *s, cb_report *r,
                           cb_error *err)
{
    cb_status st = cb_point_angles_create(m, &r->angles, err);
    if (st == CB_OK)
        st = cb_point_solve(m, &s->point, &r->point, &r->angles, err);
    if (st != CB_OK)
        return st;
    if (r->point.status == CB_POINT_INOPERABLE || r->point.status == CB_POINT_NOT_CONVERGED)
        cb_point_angles_free(&r->angles); /* no state of the machine to record */
    if (r->point.status == CB_POINT_NOT_CONVERGED) {
        char msg[512];
        snprintf(msg, sizeof msg, "the point did not converge: %.400s", r->point.reason);
        record(r, CB_REPORT_POINT, CB_ERR_NOT_CONVERGED, msg);
    }
    return CB_OK;
}

static cb_status run_compare(const cb_model *m, const cb_report_settings *s, cb_report *r,
                             cb_error *err)
{
    cb_compare_settings cs;
    cb_compare_settings_default(&cs);
    cs.measured = r->measured;
    cs.losses = s->point.losses;
    cs.threads = s->threads;
    ticker t = {.fn = s->progress, .ctx = s->progress_ctx};
    if (s->progress) {
        omp_init_lock(&t.lock);
        cs.tick = tick;
        cs.tick_ctx = &t;
    }
    cb_status st = cb_compare_study(m, &cs, NULL, &r->compare, err);
    if (s->progress)
        omp_destroy_lock(&t.lock);
    if (st == CB_OK && r->compare.nincluded == 0)
        record(r, CB_REPORT_COMPARE, CB_ERR_NOT_CONVERGED,
               "no bench point could be simulated (every point inoperable or not converged)");
    return st;
}

cb_status cb_report_run(const cb_model *m, const cb_report_settings *s, cb_report *r,
                        cb_error *err)
{
    memset(r, 0, sizeof *r);
    r->map.best = -1;
    const cb_design *d = cb_model_design(m);
    r->design = *d;
    r->write = s->write;
    r->step = 2.0 * M_PI / d->lobes / cb_model_steps(m);
    if (s->design_path && strlen(s->design_path) >= sizeof r->design_path)
        return cb_error_set_param(err, CB_ERR_INPUT, "report.design_path",
                                  "report.design_path: longer than %zu characters", sizeof r->design_path - 1);
    snprintf(r->design_path, sizeof r->design_path, "%s", s->design_path ? s->design_path : "");
    cb_status st = cb_design_summarize(d, SUMMARY_STEP, &r->summary, err);
    if (st == CB_OK)
        st = choose_bench(d, s, r, err);
    /* Up front: the bench file (the comparison runs last). */
    if (st == CB_OK && compares(r)) {
        cb_bench b;
        st = cb_bench_load(m, r->measured, 0, &b, err);
        cb_bench_free(&b);
        if (st != CB_OK && err) /* about the bench file setting */
            snprintf(err->param, sizeof err->param, "report.measured");
    }
    if (st == CB_OK) {
        stage(s, CB_REPORT_POINT, 0);
        st = run_point(m, s, r, err);
        progress1(s);
        if (st == CB_OK)
            stage(s, CB_REPORT_POINT, 1);
    }
    /* the ripple study (its settings are checked there) before the long map */
    if (st == CB_OK) {
        stage(s, CB_REPORT_RIPPLE, 0);
        cb_error e;
        st = cb_ripple_run(m, &s->ripple, &r->ripple, &e);
        if (no_result(st))
            record(r, CB_REPORT_RIPPLE, st, e.message);
        else if (st != CB_OK && err)
            *err = e;
        st = no_result(st) ? CB_OK : st;
        progress1(s);
        if (st == CB_OK)
            stage(s, CB_REPORT_RIPPLE, 1);
    }
    if (st == CB_OK) {
        stage(s, CB_REPORT_MAP, 0);
        cb_map_settings ms = s->map;
        ms.threads = s->threads;
        ms.progress = s->progress;
        ms.progress_ctx = s->progress_ctx;
        cb_error e;
        st = cb_map_run(m, &ms, &r->map, &e);
        if (no_result(st))
            record(r, CB_REPORT_MAP, st, e.message);
        else if (st != CB_OK && err)
            *err = e;
        st = no_result(st) ? CB_OK : st;
        if (st == CB_OK)
            stage(s, CB_REPORT_MAP, 1);
    }
    if (st == CB_OK && compares(r)) {
        stage(s, CB_REPORT_COMPARE, 0);
        st = run_compare(m, s, r, err);
        if (st == CB_OK)
            stage(s, CB_REPORT_COMPARE, 1);
    }
    if (st != CB_OK)
        cb_report_free(r);
    return st;
}

/* ---- files ---------------------------------------------------------------- */

/* DIR/SUB/NAME (sub NULL: DIR/NAME; name "": DIR/SUB) into buf. */
static cb_status sub_path(char *buf, size_t n, const char *dir, const char *sub,
                          const char *name, cb_error *err)
{
    const int w = !sub      ? snprintf(buf, n, "%s/%s", dir, name)
                  : name[0] ? snprintf(buf, n, "%s/%s/%s", dir, sub, name)
                            : snprintf(buf, n, "%s/%s", dir, sub);
    if (w < 0 || (size_t)w >= n)
        return cb_error_set(err, CB_ERR_INPUT, "output path too long: %.200s/%s", dir, name);
    return CB_OK;
}

/* A JSON document into a file, atomically. */
static cb_status json_save(const cb_json *j, const char *path, cb_error *err)
{
    cb_file f;
    cb_status st = cb_file_open(&f, path, err);
    if (st != CB_OK)
        return st;
    if ((st = cb_json_write(f.f, j, err)) != CB_OK) {
        cb_file_abort(&f);
        return st;
    }
    return cb_file_commit(&f, err);
}

/* The files of a study's write report as "DIR/SUB/NAME" into a JSON array. */
static cb_status add_files(cb_json *j, const cb_write_report *rep, const char *dir,
                           const char *sub, int relative)
{
    char paths[CB_WRITE_MAX_FILES][1200];
    const char *files[CB_WRITE_MAX_FILES];
    for (size_t i = 0; i < rep->nfiles; i++) {
        if (relative)
            snprintf(paths[i], sizeof paths[i], "%s", rep->files[i]);
        else
            snprintf(paths[i], sizeof paths[i], "%s/%s/%s", dir, sub, rep->files[i]);
        files[i] = paths[i];
    }
    return cb_json_add_texts(j, "files", files, rep->nfiles);
}

/* DIR[/SUB]/NAME as JSON: `fill` adds the keys. */
typedef cb_status (*summary_fn)(cb_json *j, const cb_report *r, const cb_model *m,
                                const cb_write_report *rep, const char *dir, cb_error *err);

static cb_status write_json(const cb_report *r, const cb_model *m, const char *dir,
                            const char *sub, const char *name, const cb_write_report *rep,
                            summary_fn fill, cb_error *err)
{
    char path[1200];
    cb_status st = sub_path(path, sizeof path, dir, sub, name, err);
    if (st != CB_OK)
        return st;
    cb_json *j = cb_json_new();
    if (!j)
        return cb_error_set(err, CB_ERR_NOMEM, "out of memory");
    st = fill(j, r, m, rep, dir, err);
    if (st == CB_OK)
        st = json_save(j, path, err);
    cb_json_free(j);
    return st;
}

static cb_status map_summary(cb_json *j, const cb_report *r, const cb_model *m,
                             const cb_write_report *rep, const char *dir, cb_error *err)
{
    int scripts = 0;
    for (size_t k = 0; k < rep->nfiles; k++)
        scripts |= strstr(rep->files[k], ".gp") != NULL;
    const char *plots = !r->write.plots || !scripts ? "skipped" : rep->images ? "rendered" : "scripts only";
    cb_status st = cb_map_summary_add(j, &r->map, m, err);
    if (st == CB_OK && (add_files(j, rep, dir, "map", 0) != CB_OK ||
                        cb_json_add_text(j, "plots", plots) != CB_OK ||
                        (rep->warning[0] && cb_json_add_text(j, "plots_note", rep->warning) != CB_OK)))
        st = cb_error_set(err, CB_ERR_NOMEM, "out of memory");
    return st;
}

static cb_status ripple_summary(cb_json *j, const cb_report *r, const cb_model *m,
                                const cb_write_report *rep, const char *dir, cb_error *err)
{
    (void)m;
    char out[1200];
    snprintf(out, sizeof out, "%s/ripple", dir);
    cb_status st = cb_json_add_record(j, NULL, cb_field_table_find("ripple"), &r->ripple, err);
    if (st == CB_OK && (cb_json_add_text(j, "output_dir", out) != CB_OK ||
                        add_files(j, rep, dir, "ripple", 1) != CB_OK ||
                        cb_json_add_bool(j, "images", rep->images) != CB_OK))
        st = cb_error_set(err, CB_ERR_NOMEM, "out of memory");
    return st;
}

static cb_status compare_summary(cb_json *j, const cb_report *r, const cb_model *m,
                                 const cb_write_report *rep, const char *dir, cb_error *err)
{
    (void)m;
    cb_status st = cb_json_add_record(j, NULL, cb_field_table_find("compare"), &r->compare, err);
    if (st == CB_OK && add_files(j, rep, dir, "compare", 0) != CB_OK)
        st = cb_error_set(err, CB_ERR_NOMEM, "out of memory");
    return st;
}

static cb_status point_summary(cb_json *j, const cb_report *r, const cb_model *m,
                               const cb_write_report *rep, const char *dir, cb_error *err)
{
    (void)m, (void)rep, (void)dir;
    return cb_json_add_record(j, NULL, cb_field_table_find("point"), &r->point, err);
}

static cb_status design_json(cb_json *j, const cb_report *r, const cb_model *m,
                             const cb_write_report *rep, const char *dir, cb_error *err)
{
    (void)m, (void)rep, (void)dir;
    return cb_json_add_record(j, NULL, &cb_report_design_fields, r, err);
}

static cb_status design_text(const cb_report *r, const char *path, cb_error *err)
{
    cb_file f;
    cb_status st = cb_file_open(&f, path, err);
    if (st != CB_OK)
        return st;
    fprintf(f.f, "design %s: %d pistons, %d lobes, %s cam\n", r->design.name, r->design.pistons,
            r->design.lobes, cam_law_text(r));
    if ((st = cb_text_write(f.f, &cb_report_design_fields, r, 2, err)) != CB_OK) {
        cb_file_abort(&f);
        return st;
    }
    return cb_file_commit(&f, err);
}

/* Note a study's report in the whole's: pictures and the first warning. */
static void merge(cb_write_report *all, const cb_write_report *rep, int plots)
{
    if (plots && !rep->images)
        all->images = 0;
    if (!all->warning[0] && rep->warning[0])
        snprintf(all->warning, sizeof all->warning, "%s", rep->warning);
}

static cb_status top_files(const cb_report *r, const char *dir, cb_write_report *rep,
                           cb_error *err)
{
    char path[1200];
    cb_status st = write_json(r, NULL, dir, NULL, "design.json", NULL, design_json, err);
    if (st != CB_OK)
        return st;
    cb_write_report_add(rep, "design.json");
    if ((st = sub_path(path, sizeof path, dir, NULL, "design.txt", err)) != CB_OK ||
        (st = design_text(r, path, err)) != CB_OK)
        return st;
    cb_write_report_add(rep, "design.txt");
    if ((st = sub_path(path, sizeof path, dir, NULL, "design.ini", err)) != CB_OK ||
        (st = cb_design_save(&r->design, path, err)) != CB_OK)
        return st;
    cb_write_report_add(rep, "design.ini");
    if ((st = sub_path(path, sizeof path, dir, NULL, "kinematics.csv", err)) != CB_OK ||
        (st = cb_kinematics_save(&r->design, r->step, KINEMATICS_RPM * CB_RPM, path, err)) != CB_OK)
        return st;
    cb_write_report_add(rep, "kinematics.csv");
    return CB_OK;
}

static cb_status point_files(const cb_report *r, const char *dir, report_files *out,
                             cb_error *err)
{
    char path[1200];
    cb_status st = sub_path(path, sizeof path, dir, "point", "", err);
    if (st == CB_OK)
        st = cb_mkdir(path, err);
    if (st == CB_OK && (st = write_json(r, NULL, dir, "point", "point.json", NULL, point_summary,
                                        err)) == CB_OK)
        cb_write_report_add(&out->point, "point.json");
    if (st == CB_OK && r->angles.steps > 0) {
        if ((st = sub_path(path, sizeof path, dir, "point", "angles.csv", err)) == CB_OK &&
            (st = cb_point_angles_save(&r->angles, path, err)) == CB_OK)
            cb_write_report_add(&out->point, "angles.csv");
    }
    /* the losses picture, where the machine runs (src/losses_plot.c) */
    if (st == CB_OK && r->write.plots && r->point.status != CB_POINT_INOPERABLE &&
        r->point.status != CB_POINT_NOT_CONVERGED &&
        (st = sub_path(path, sizeof path, dir, "point", "", err)) == CB_OK)
        st = cb_point_losses_plot(&r->point, path, "losses", &out->point, err);
    return st;
}

cb_status cb_report_write(const cb_report *r, const char *dir, cb_write_report *rep,
                          cb_error *err)
{
    cb_write_report local;
    if (!rep)
        rep = &local;
    memset(rep, 0, sizeof *rep);
    rep->images = r->write.plots;
    report_files files;
    memset(&files, 0, sizeof files);
    char path[1200];
    cb_model *m = NULL;
    cb_status st = cb_mkdir(dir, err);
    if (st == CB_OK)
        st = top_files(r, dir, rep, err);
    if (st == CB_OK)
        st = point_files(r, dir, &files, err);
    if (st == CB_OK && r->status[CB_REPORT_MAP] == CB_OK) {
        /* the map's writer takes a model (for the design's name) */
        if ((st = cb_model_create(&r->design, r->step, &m, err)) == CB_OK &&
            (st = sub_path(path, sizeof path, dir, "map", "", err)) == CB_OK &&
            (st = cb_map_write(&r->map, m, path, &r->write, &files.map, err)) == CB_OK)
            st = write_json(r, m, dir, "map", "summary.json", &files.map, map_summary, err);
        merge(rep, &files.map, r->write.plots);
        files.have_map = st == CB_OK;
    }
    if (st == CB_OK && r->status[CB_REPORT_RIPPLE] == CB_OK) {
        if ((st = sub_path(path, sizeof path, dir, "ripple", "", err)) == CB_OK &&
            (st = cb_ripple_write(&r->ripple, path, &r->write, &files.ripple, err)) == CB_OK)
            st = write_json(r, m, dir, "ripple", "summary.json", &files.ripple, ripple_summary, err);
        merge(rep, &files.ripple, r->write.plots);
        files.have_ripple = st == CB_OK;
    }
    if (st == CB_OK && r->compare.n > 0) {
        if ((st = sub_path(path, sizeof path, dir, "compare", "", err)) == CB_OK &&
            (st = cb_compare_write(&r->compare, path, &r->write, &files.compare, err)) == CB_OK)
            st = write_json(r, m, dir, "compare", "summary.json", &files.compare, compare_summary, err);
        merge(rep, &files.compare, r->write.plots);
        files.have_compare = st == CB_OK;
    }
    cb_model_free(m);
    if (st == CB_OK && (st = sub_path(path, sizeof path, dir, NULL, "index.html", err)) == CB_OK)
        st = report_html_save(r, &files, path, err);
    if (st != CB_OK)
        return st;
    /* index.html first, then the top-level files and the study folders */
    cb_write_report top = *rep;
    rep->nfiles = 0;
    cb_write_report_add(rep, "index.html");
    for (size_t i = 0; i < top.nfiles; i++)
        cb_write_report_add(rep, top.files[i]);
    cb_write_report_add(rep, "point/");
    if (files.have_map)
        cb_write_report_add(rep, "map/");
    if (files.have_ripple)
        cb_write_report_add(rep, "ripple/");
    if (files.have_compare)
        cb_write_report_add(rep, "compare/");
    return CB_OK;
}
