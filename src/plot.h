/* camboost private: pictures through gnuplot.
 *
 * A plot is a gnuplot script NAME.gp written beside its data in the output
 * directory, so a user can restyle and rerun it (`gnuplot NAME.gp` makes
 * NAME.png, `gnuplot -e "term='svg'" NAME.gp` makes NAME.svg). The body is
 * the part after the terminal set-up; data files are referred to by name,
 * relative to the directory. Without gnuplot the scripts and data are still
 * written and plot_render() says why there is no image.
 *
 * Every file is complete or absent: the script goes through cb_file, and
 * gnuplot renders into a temporary file beside the picture (its name given
 * as `outfile`), renamed over NAME.png/.svg only when gnuplot succeeded and
 * wrote something; a signal (cb_output_cleanup) stops gnuplot and removes
 * the temporary file. gnuplot's messages go to DIR/gnuplot.log. */
#ifndef CAMBOOST_PLOT_H
#define CAMBOOST_PLOT_H

/* 1 if a gnuplot executable is on PATH. */
#include "camboost/output.h" /* cb_plot_available */
#define plot_available cb_plot_available

/* Write DIR/NAME.gp (terminal preamble + body) and, when gnuplot is
 * available, render NAME.png and NAME.svg in DIR. Returns 0 on success,
 * 1 if the script could not be written, 2 if gnuplot is missing or failed
 * (then `why` holds a one-line reason). width/height in pixels. */
int plot_render(const char *dir, const char *name, int width, int height,
                const char *body, char *why, int why_len);

/* A palette and style shared by every camboost picture (a gnuplot snippet
 * the bodies may `eval`-free include at their start). */
extern const char plot_style[];

/* Record in rep the picture NAME that plot_render returned rc (0 or 2) for:
 * NAME.gp always, NAME.png and NAME.svg when rendered (rc 0), else
 * rep->images = 0 and, as rep's first warning, `warning`. */
struct cb_write_report;
void plot_report(struct cb_write_report *rep, const char *name, int rc, const char *warning);

/* plot_render, then plot_report with the warning "WHAT: why". CB_ERR_FILE
 * ("WHAT: why") when the script cannot be written. */
cb_status plot_render_report(const char *dir, const char *name, int width, int height,
                             const char *body, const char *what, struct cb_write_report *rep,
                             cb_error *err);

#endif
