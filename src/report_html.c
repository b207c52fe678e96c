/* camboost: index.html of the full study (see camboost/report.h): every
 * picture with a line of explanation and the key numbers, read from the
 * result structs through their field tables. Every text that comes from
 * the user (design name, file paths, messages) is HTML-escaped. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "camboost/camboost.h"
#include "camboost/fields.h"
#include "camboost/report.h"
#include "report_impl.h"

/* ---- values through the field tables ------------------------------------ */

/* The value of `name` ("a" or "object.field") of a record (NaN: none). */
static double value(const char *table, const void *rec, const char *name)
{
    const cb_field_table *t = cb_field_table_find(table);
    const char *dot = strchr(name, '.');
    if (t && dot) {
        char head[64];
        snprintf(head, sizeof head, "%.*s", (int)(dot - name), name);
        const cb_field *f = cb_field_find(t, head);
        if (!f || f->type != CB_FIELD_OBJECT)
            return NAN;
        t = f->sub;
        rec = (const char *)rec + f->offset;
        name = dot + 1;
    }
    const cb_field *f = t ? cb_field_find(t, name) : NULL;
    return f ? cb_field_value(t, f, rec) : NAN;
}

static const char *text(const char *table, const void *rec, const char *name)
{
    const cb_field_table *t = cb_field_table_find(table);
    const cb_field *f = t ? cb_field_find(t, name) : NULL;
    return f ? cb_field_text(t, f, rec) : "";
}

/* A number for the page: "n/a" when there is none, never NaN. */
static const char *num(char *buf, size_t n, const char *fmt, double v)
{
    if (isfinite(v))
        snprintf(buf, n, fmt, v);
    else
        snprintf(buf, n, "n/a");
    return buf;
}

#define V(buf, fmt, table, rec, name) num(buf, sizeof buf, fmt, value(table, rec, name))

/* ---- HTML ------------------------------------------------------------------ */

static void esc(FILE *f, const char *s)
{
    for (; s && *s; s++) {
        switch (*s) {
        case '&': fputs("&amp;", f); break;
        case '<': fputs("&lt;", f); break;
        case '>': fputs("&gt;", f); break;
        case '"': fputs("&quot;", f); break;
        case '\'': fputs("&#39;", f); break;
        default: fputc(*s, f);
        }
    }
}

static int listed(const cb_write_report *rep, const char *name)
{
    for (size_t i = 0; rep && i < rep->nfiles; i++)
        if (strcmp(rep->files[i], name) == 0)
            return 1;
    return 0;
}

/* A picture of folder `sub` (its write report), title and caption are the
 * page's own HTML. */
static void figure(FILE *f, const char *sub, const cb_write_report *rep, const char *name,
                   const char *title, const char *caption)
{
    char png[96], svg[96], gp[96];
    snprintf(png, sizeof png, "%s.png", name);
    snprintf(svg, sizeof svg, "%s.svg", name);
    snprintf(gp, sizeof gp, "%s.gp", name);
    fprintf(f, "<figure><h3>%s</h3>", title);
    if (listed(rep, png))
        fprintf(f, "<a href=\"%s/%s\"><img src=\"%s/%s\" alt=\"%s\"></a>", sub,
                listed(rep, svg) ? svg : png, sub, png, title);
    else if (listed(rep, gp))
        fprintf(f, "<p class=\"missing\">(no picture: %s/%s was not drawn; data and the gnuplot script are beside it)</p>",
                sub, png);
    else
        fprintf(f, "<p class=\"missing\">(no picture: this report was made without pictures)</p>");
    fprintf(f, "<figcaption>%s</figcaption></figure>\n", caption);
}

static void failed(FILE *f, const cb_report *r, cb_report_study k, const char *what)
{
    fprintf(f, "<p class=\"missing\">%s: ", what);
    esc(f, r->message[k]);
    fputs("</p>\n", f);
}

/* Plain words for the losses of the point field table (group losses_w). */
static const char *loss_words(const char *name)
{
    static const char *const words[][2] = {
        {"throttle_p1_w", "throttling in the P1 channels and valve (inlet)"},
        {"throttle_p2_w", "throttling in the P2 channels and valve (outlet)"},
        {"throttle_p3_w", "throttling in the P3 channels and valve (low pressure)"},
        {"leak_13_w", "leakage P1 &rarr; P3 (rings, valve face)"},
        {"leak_23_w", "leakage P2 &rarr; P3"},
        {"leak_21_w", "leakage P2 &rarr; P1"},
        {"friction_rb_w", "friction roller / bushing"},
        {"friction_pb_w", "friction piston / bore"},
        {"bearing_w", "tapered roller bearing (SKF model)"},
        {"compress_head_w", "compressibility, head (motor) dead volumes"},
        {"compress_foot_w", "compressibility, foot (pump) dead volumes"},
    };
    for (size_t i = 0; i < sizeof words / sizeof words[0]; i++)
        if (strcmp(words[i][0], name) == 0)
            return words[i][1];
    return NULL;
}

static void head(FILE *f, const cb_report *r)
{
    char b1[64], b2[64];
    fputs("<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n<title>camboost study: design ", f);
    esc(f, r->design.name);
    fputs("</title>\n<style>\n"
          "body{font-family:DejaVu Sans,Helvetica,Arial,sans-serif;max-width:1100px;margin:2em auto;padding:0 1em;color:#222}\n"
          "h1{font-size:1.6em}h2{border-bottom:2px solid #0072b2;padding-bottom:.2em;margin-top:2em}\n"
          "table{border-collapse:collapse;margin:1em 0}td,th{border:1px solid #ccc;padding:.3em .7em;text-align:right}\n"
          "th{background:#eef4fa}td.l,th.l{text-align:left}figure{margin:1.5em 0}img{max-width:100%;border:1px solid #ddd}\n"
          "figcaption{color:#444;font-size:.95em;margin-top:.3em}.missing{color:#a00}code{background:#f4f4f4;padding:0 .2em}\n"
          "</style></head><body>\n<h1>camboost study of design <code>",
          f);
    esc(f, r->design.name);
    fputs("</code></h1>\n", f);
    if (r->design_path[0]) {
        fputs("<p>Design file <code>", f);
        esc(f, r->design_path);
        fputs("</code>.</p>\n", f);
    }
    fprintf(f, "<p>Radial-piston cam-lobe pressure booster: %.0f pistons, %.0f lobes, ",
            value("report_design", r, "pistons"), value("report_design", r, "lobes"));
    esc(f, text("report_design", r, "cam_law"));
    fprintf(f, " cam. Model of Bernard &amp; Langlois (Poclain Hydraulics) with every loss of the paper; "
               "%s&nbsp;&deg;C oil, p<sub>3</sub> = %s&nbsp;bar unless said. "
               "Every picture links to its SVG; the data (CSV) and gnuplot scripts are in the same folders.</p>\n",
            V(b1, "%g", "point", &r->point, "temp_c"), V(b2, "%g", "point", &r->point, "p3_bar"));
}

static void key_numbers(FILE *f, const cb_report *r, const report_files *fl)
{
    char b1[64], b2[64], b3[64], b4[64], b5[64], b6[64], b7[64];
    const char *d = "report_design";
    fprintf(f, "<h2>Key numbers</h2>\n<table>\n");
    fprintf(f, "<tr><th class=l>motor / pump displacement</th><td>%s / %s cc/rev</td></tr>\n",
            V(b1, "%.2f", d, r, "motor_displacement_cc"), V(b2, "%.2f", d, r, "pump_displacement_cc"));
    fprintf(f, "<tr><th class=l>theoretical ratio D<sub>M</sub>/D<sub>P</sub></th><td>%s</td></tr>\n",
            V(b1, "%.3f", d, r, "ratio_theoretical"));
    fprintf(f, "<tr><th class=l>max pressure angle / undercut margin</th><td>%s&deg; / %s &times; roller radius</td></tr>\n",
            V(b1, "%.1f", d, r, "max_pressure_angle_deg"), V(b2, "%.1f", d, r, "min_curvature_margin"));
    const cb_point *p = &r->point;
    fprintf(f, "<tr><th class=l>at %s bar, %s L/min in (", V(b1, "%g", "point", p, "p1_bar"),
            V(b2, "%g", "point", p, "q1_lpm"));
    esc(f, text("point", p, "status"));
    fprintf(f, ")</th><td>p<sub>2</sub> %s bar, Q<sub>2</sub> %s L/min, %s rpm, &eta; %s (ideal %s)</td></tr>\n",
            V(b1, "%.1f", "point", p, "p2_bar"), V(b2, "%.2f", "point", p, "q2_lpm"),
            V(b3, "%.0f", "point", p, "speed_rpm"), V(b4, "%.3f", "point", p, "efficiency"),
            V(b5, "%.3f", "point", p, "efficiency_ideal"));
    if (fl->have_map && r->map.best >= 0) {
        const cb_point *b = &r->map.points[r->map.best];
        fprintf(f, "<tr><th class=l>best efficiency on the map</th><td>%s at p<sub>1</sub> %s bar, Q<sub>1</sub> %s L/min (p<sub>2</sub> %s bar)</td></tr>\n",
                V(b1, "%.3f", "point", b, "efficiency"), V(b2, "%.0f", "point", b, "p1_bar"),
                V(b3, "%.1f", "point", b, "q1_lpm"), V(b4, "%.0f", "point", b, "p2_bar"));
    } else if (fl->have_map) {
        fprintf(f, "<tr><th class=l>best efficiency on the map</th><td>none: no point of the map boosts</td></tr>\n");
    }
    if (fl->have_ripple) {
        const int dyn = r->ripple.booster_source == CB_RIPPLE_SOURCE_DYNAMIC;
        fprintf(f, "<tr><th class=l>outlet flow ripple at %s bar, %s L/min</th><td>port flow: booster &plusmn;%s %% (%s) against &plusmn;%s %% for an oscillating intensifier; "
                   "into the same load after the same %s L line: &plusmn;%s %% against &plusmn;%s %%</td></tr>\n",
                V(b1, "%g", "ripple", &r->ripple, "p1_bar"), V(b2, "%g", "ripple", &r->ripple, "q1_lpm"),
                V(b3, "%.1f", "ripple", &r->ripple, "booster_ripple_pct"),
                dyn ? "time-domain model" : "quasi-static estimate: the time-domain model's periodic state is not usable there",
                V(b4, "%.1f", "ripple", &r->ripple, "intensifier_ripple_pct"),
                V(b5, "%g", "ripple", &r->ripple, "line_volume_l"),
                V(b6, "%.3f", "ripple", &r->ripple, "booster_line_ripple_pct"),
                V(b7, "%.2f", "ripple", &r->ripple, "intensifier_line_ripple_pct"));
    }
    if (fl->have_compare)
        fprintf(f, "<tr><th class=l>simulation vs bench (mean error)</th><td>pressure %s %%, flow %s %%</td></tr>\n",
                V(b1, "%+.2f", "compare", &r->compare, "pressure_error_pct.mean"),
                V(b2, "%+.2f", "compare", &r->compare, "flow_error_pct.mean"));
    fprintf(f, "</table>\n");
}

static void power(FILE *f, const cb_report *r, const report_files *fl)
{
    char b1[64], b2[64], b3[64];
    const cb_point *p = &r->point;
    fprintf(f, "<h2>Where the power goes (%s bar, %s L/min)</h2>\n", V(b1, "%g", "point", p, "p1_bar"),
            V(b2, "%g", "point", p, "q1_lpm"));
    if (p->status == CB_POINT_INOPERABLE || p->status == CB_POINT_NOT_CONVERGED) {
        fprintf(f, "<p class=\"missing\">The point is %s: ", cb_point_status_name(p->status));
        esc(f, p->reason);
        fputs("</p>\n", f);
        return;
    }
    fprintf(f, "<table><tr><th class=l>loss</th><th>W</th><th>%% of input</th></tr>\n");
    const cb_field_table *t = cb_field_table_find("point");
    const double pin = value("point", p, "power_in_w");
    for (size_t i = 0; i < t->n; i++) {
        const cb_field *fd = &t->fields[i];
        if (!fd->group || strcmp(fd->group, "losses_w") != 0)
            continue;
        const double w = cb_field_value(t, fd, p);
        const char *words = loss_words(fd->name);
        fputs("<tr><td class=l>", f);
        if (words)
            fputs(words, f);
        else
            esc(f, fd->description);
        fprintf(f, "</td><td>%s</td><td>%s</td></tr>\n", num(b1, sizeof b1, "%.1f", w),
                num(b2, sizeof b2, "%.2f", 100.0 * w / pin));
    }
    fprintf(f, "<tr><th class=l>input p<sub>1</sub>Q<sub>1</sub> / output p<sub>2</sub>Q<sub>2</sub> + p<sub>3</sub>Q<sub>3</sub></th><td>%s / %s</td><td>balance error %s %%</td></tr></table>\n",
            num(b1, sizeof b1, "%.0f", pin), V(b2, "%.0f", "point", p, "power_out_w"),
            V(b3, "%.1e", "point", p, "power_balance_error_pct"));
    figure(f, "point", &fl->point, "losses", "Where every watt goes",
           "The losses of this point, largest first, in W and as a share of the input power.");
    if (listed(&fl->point, "angles.csv"))
        fprintf(f, "<p>The angle-resolved solution of this point (per piston: radius, speed, pressure angle, chamber pressures, "
                   "cam and bore reactions, friction coefficients, valve areas, flows, torque) is in <a href=\"point/angles.csv\">point/angles.csv</a>.</p>\n");
}

static void maps(FILE *f, const cb_report *r, const report_files *fl)
{
    fprintf(f, "<h2>Maps over inlet pressure and flow (paper figs. 13&ndash;16)</h2>\n");
    if (!fl->have_map) {
        failed(f, r, CB_REPORT_MAP, "The map could not be made");
        return;
    }
    const cb_write_report *m = &fl->map;
    figure(f, "map", m, "map_efficiency", "Transformation efficiency",
           "&eta; = p<sub>2</sub>Q<sub>2</sub>/(p<sub>1</sub>Q<sub>1</sub>) (eq. 14). It falls at low flow (boundary friction at low speed) "
           "and at high flow and low pressure (throttling and the bearing); zero where the machine cannot run.");
    figure(f, "map", m, "map_pressure_ratio", "Pressure increase ratio p2/p1",
           "The ideal ratio is p<sub>3</sub>/p<sub>1</sub> + r(1 &minus; p<sub>3</sub>/p<sub>1</sub>); every N&middot;m of friction comes straight off it "
           "because the rotor has no shaft. The dashed line is p<sub>2</sub> = p<sub>1</sub>.");
    figure(f, "map", m, "map_q2", "Outlet flow Q2",
           "Boosted flow in L/min: the inlet flow divided by the ratio, less leakage and the compressibility of the dead volumes.");
    figure(f, "map", m, "map_regions", "Operating regions and the minimum p3",
           "Red: inoperable (the losses exceed what p<sub>1</sub> can drive). Grey: counter-productive (p<sub>2</sub> &lt; p<sub>1</sub>). "
           "Lines: the lowest p<sub>3</sub> that keeps every filling chamber above the cavitation pressure.");
    figure(f, "map", m, "map_losses", "Where every watt goes along p1",
           "At the map's middle inlet flow: each loss as a share of the input power, stacked, with the power "
           "delivered on top: which loss to work on, and where along p<sub>1</sub>.");
}

static void ripple(FILE *f, const cb_report *r, const report_files *fl)
{
    char b1[64], b2[64], b3[64], cap[900];
    fprintf(f, "<h2>Flow ripple (paper fig. 17) and p&ndash;V loops (fig. 11)</h2>\n");
    if (!fl->have_ripple) {
        failed(f, r, CB_REPORT_RIPPLE, "The ripple study could not be made");
        return;
    }
    const void *rr = &r->ripple;
    const cb_write_report *w = &fl->ripple;
    const int dyn = r->ripple.booster_source == CB_RIPPLE_SOURCE_DYNAMIC;
    snprintf(cap, sizeof cap,
             "Same inlet conditions (%s bar, %s L/min), the same outlet line and load. Top: the flow leaving each machine (booster: %s); "
             "the booster's dips come from the foot chambers meeting p2 at each commutation, the intensifier stops delivering at every "
             "stroke reversal. Bottom: the flow into the load after the line.%s",
             V(b1, "%g", "ripple", rr, "p1_bar"), V(b2, "%g", "ripple", rr, "q1_lpm"),
             dyn ? "the time-domain model's periodic state" : "the LABELLED quasi-static estimate",
             dyn ? "" : " The time-domain model's periodic state is unstable or did not run there (summary.json: dynamic_reason).");
    figure(f, "ripple", w, "ripple", "Outlet flow over time against an oscillating intensifier", cap);
    snprintf(cap, sizeof cap,
             "Which multiples of the rotation frequency carry the ripple (N<sub>P</sub>&middot;N<sub>L</sub> commutations per revolution), "
             "and the pressure pulsation they would cause in a %s L outlet line.",
             V(b3, "%g", "ripple", rr, "line_volume_l"));
    figure(f, "ripple", w, "harmonics", "Harmonics of the outlet flow", cap);
    figure(f, "ripple", w, "pv", "p&ndash;V diagrams of the motor and pump cycles",
           "Head (motor, clockwise) and foot (pump, counter-clockwise) chambers over one revolution; the cut corners of the ideal loops "
           "are the compressibility losses of eq. 13.");
}

static void bench(FILE *f, const cb_report *r, const report_files *fl)
{
    char b1[64], b2[64];
    fprintf(f, "<h2>Simulation against bench measurements (figs. 19&ndash;20, table 1)</h2>\n");
    if (r->bench == CB_REPORT_BENCH_NONE) {
        fprintf(f, "<p>No bench file was given, so the simulation is not compared with measurements "
                   "(the reference design's example data are not used for another design).</p>\n");
        return;
    }
    if (r->bench == CB_REPORT_BENCH_NOT_FOUND) {
        fprintf(f, "<p class=\"missing\">No comparison: the reference design's bench file <code>");
        esc(f, r->measured);
        fprintf(f, "</code> was not found, and no other bench file was given: ");
        esc(f, r->message[CB_REPORT_COMPARE]);
        fputs("</p>\n", f);
        return;
    }
    if (!fl->have_compare)
        return;
    fputs("<p>Bench file <code>", f);
    esc(f, r->measured);
    fprintf(f, "</code>%s: each point simulated with its measured inlet conditions; "
               "error = 100(x<sub>sim</sub> &minus; x<sub>exp</sub>)/x<sub>exp</sub> (eq. 15).</p>\n",
            r->illustration ? " (generated for illustration, not measurements)" : "");
    if (r->status[CB_REPORT_COMPARE] != CB_OK)
        failed(f, r, CB_REPORT_COMPARE, "No statistics");
    fprintf(f, "<table><tr><th class=l>error in %%</th><th>pressure</th><th>flow</th></tr>\n");
    const char *rows[3][2] = {{"min", "min"}, {"max", "max"}, {"average", "mean"}};
    for (int i = 0; i < 3; i++) {
        char kp[64], kq[64];
        snprintf(kp, sizeof kp, "pressure_error_pct.%s", rows[i][1]);
        snprintf(kq, sizeof kq, "flow_error_pct.%s", rows[i][1]);
        fprintf(f, "<tr><td class=l>%s</td><td>%s</td><td>%s</td></tr>\n", rows[i][0],
                V(b1, "%.2f", "compare", &r->compare, kp), V(b2, "%.2f", "compare", &r->compare, kq));
    }
    fprintf(f, "</table>\n");
    figure(f, "compare", &fl->compare, "compare_pressure", "Outlet pressure: simulated against measured",
           "Coloured by inlet pressure; the band is &plusmn;5 %.");
    figure(f, "compare", &fl->compare, "compare_flow", "Outlet flow: simulated against measured",
           "Coloured by inlet pressure; the band is &plusmn;5 %.");
}

static void files(FILE *f, const report_files *fl)
{
    fprintf(f, "<h2>Files</h2><ul>\n"
               "<li><a href=\"design.json\">design.json</a>, <a href=\"design.ini\">design.ini</a> (the full design with origins), "
               "<a href=\"kinematics.csv\">kinematics.csv</a></li>\n"
               "<li><a href=\"point/point.json\">point/point.json</a>");
    if (listed(&fl->point, "angles.csv"))
        fprintf(f, ", <a href=\"point/angles.csv\">point/angles.csv</a>");
    fprintf(f, "</li>\n");
    if (fl->have_map)
        fprintf(f, "<li><a href=\"map/map.csv\">map/map.csv</a>, <a href=\"map/summary.json\">map/summary.json</a></li>\n");
    if (fl->have_ripple)
        fprintf(f, "<li><a href=\"ripple/ripple.csv\">ripple/ripple.csv</a>, <a href=\"ripple/harmonics.csv\">ripple/harmonics.csv</a>, "
                   "<a href=\"ripple/pv.csv\">ripple/pv.csv</a></li>\n");
    if (fl->have_compare)
        fprintf(f, "<li><a href=\"compare/compare.csv\">compare/compare.csv</a></li>");
    fprintf(f, "</ul>\n<p>Made by camboost %s.</p></body></html>\n", cb_version());
}

cb_status report_html_save(const cb_report *r, const report_files *fl, const char *path,
                           cb_error *err)
{
    cb_file o;
    cb_status st = cb_file_open(&o, path, err);
    if (st != CB_OK)
        return st;
    FILE *f = o.f;
    head(f, r);
    key_numbers(f, r, fl);
    power(f, r, fl);
    maps(f, r, fl);
    ripple(f, r, fl);
    bench(f, r, fl);
    files(f, fl);
    return cb_file_commit(&o, err);
}
