/* io_plot.h — line plots as PNG through PLplot's cairo driver, white
 * background, labelled axes with units. PLplot keeps process-wide state, so
 * plots are made one at a time (the writers of io/ are not for several
 * threads at once).
 * SPDX-License-Identifier: GPL-3.0-or-later */
#ifndef DOGBOX_IO_PLOT_H
#define DOGBOX_IO_PLOT_H

#include "design.h"

DOGBOX_BEGIN_DECLS

#define IO_PLOT_MAX_SERIES 16

typedef struct {
  const double *x, *y;
  int n;
  const char *label; /* legend text, NULL for none */
  int right_axis;    /* 1: drawn against the right-hand y axis */
  int points;        /* 1: markers instead of a line */
} io_plot_series;

typedef struct {
  const char *title;
  const char *x_label, *y_label, *y2_label; /* y2: right axis, NULL if unused */
  io_plot_series series[IO_PLOT_MAX_SERIES];
  int n_series;
  double y_lo, y_hi; /* left-axis range when y_hi > y_lo (room for the legend); else from the data */
} io_plot_spec;

/* The axis range of spec's series: x (axis_x 1) or the left/right y axis
 * (right 0/1), finite values only, y padded by 5 %. Values equal to 1e-9 of
 * their size (or none) get mean ± max(1, 5 % of it): PLplot cannot tick a
 * span of a few ulps. */
void io_plot_range(const io_plot_spec *spec, int right, double *lo, double *hi, int axis_x);

/* Writes spec as a 1000×650 PNG to path. Returns 0, or -1 if PLplot could not
 * open the file. */
int io_plot_png(const io_plot_spec *spec, const char *path);

/* The design's plots (PNG). Each returns 0, or -1 when the file cannot be
 * written (err says which, where there is one). */
int io_plot_engine(const design_analytic_result *a, const char *path);
/* speed–time and rpm–speed of every size, and the steps of thesis fig. 22 */
int io_plot_analytic(const design_car *car, const design_analytic_result *a, const char *p_time,
                     const char *p_rpm, const char *p_steps, dogbox_error *err);
int io_plot_history(const sim_opt_result *r, const char *path);
/* fork travel against drum angle, detents marked */
int io_plot_drum_travel(const shiftdrum_design *d, const char *path);
/* the gear's outline shaded by von Mises (largest through the face width) */
int io_plot_body(const design_body_summary *b, const char *path);
/* speed and gear over distance, and the racing line of lap 2 by speed */
int io_plot_laps(const design_laps_result *l, const sim_track *t, const char *p_speed,
                 const char *p_gear, const char *p_track);

DOGBOX_END_DECLS

#endif
