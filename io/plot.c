/* plot.c — see io_plot.h.
 * SPDX-License-Identifier: GPL-3.0-or-later */
#include "io_internal.h"
#include "io_plot.h"
#include "plot_title.h"

#include <math.h>
#include <plplot.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>

/* cmap0: 0 white background, 1 black axes, then the series colours. */
static const PLINT RED[] = {255, 0, 31, 214, 44, 255, 148, 140, 23, 188, 127};
static const PLINT GRN[] = {255, 0, 119, 39, 160, 127, 103, 86, 190, 189, 127};
static const PLINT BLU[] = {255, 0, 180, 40, 44, 14, 189, 75, 207, 34, 127};
#define N_COLOURS ((int)(sizeof RED / sizeof RED[0]))

void io_plot_range(const io_plot_spec *s, int right, double *lo, double *hi, int axis_x) {
  *lo = HUGE_VAL, *hi = -HUGE_VAL;
  for (int k = 0; k < s->n_series; ++k) {
    const io_plot_series *p = &s->series[k];
    if (!axis_x && p->right_axis != right) continue;
    const double *v = axis_x ? p->x : p->y;
    for (int i = 0; i < p->n; ++i)
      if (isfinite(v[i])) *lo = fmin(*lo, v[i]), *hi = fmax(*hi, v[i]);
  }
  /* A span of a few ulps is no span: PLplot picks a tick interval from it,
   * and below half an ulp of the values `tick += step` no longer moves, so
   * c_plaxes loops drawing the same tick until cairo runs out of time
   * (analytic_steps.png of a box whose steps agree to 1e-16). Such a range
   * is drawn as the equal values it is, around their mean. */
  double mid = 0.5 * (*lo + *hi), mag = fmax(fabs(*lo), fabs(*hi));
  if (!(*hi - *lo > 1e-9 * mag)) {
    double half = isfinite(mid) ? fmax(1.0, 0.05 * fabs(mid)) : 1.0;
    if (!isfinite(mid)) mid = 0.0; /* no finite value at all */
    *lo = mid - half, *hi = mid + half;
  }
  double pad = axis_x ? 0.0 : 0.05 * (*hi - *lo);
  *lo -= pad, *hi += pad;
}

int io_plot_finish(const char *tmp, const char *path) {
  /* a PNG ends with its IEND chunk: a file cut short (a full disk, a size
   * limit; cairo does not tell PLplot) is refused */
  static const unsigned char SIG[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  static const unsigned char IEND[12] = {0, 0, 0, 0, 'I', 'E', 'N', 'D', 0xae, 0x42, 0x60, 0x82};
  unsigned char head[8], tail[12];
  FILE *f = fopen(tmp, "rb");
  int ok = f && fread(head, 1, 8, f) == 8 && !memcmp(head, SIG, 8) &&
           fseek(f, -12, SEEK_END) == 0 && fread(tail, 1, 12, f) == 12 && !memcmp(tail, IEND, 12);
  if (f) fclose(f);
  ok = ok && dogbox_file_sync(tmp, NULL) == DOGBOX_OK && rename(tmp, path) == 0;
  if (!ok) unlink(tmp);
  return ok ? 0 : -1;
}

int io_plot_png(const io_plot_spec *s, const char *path) {
  /* PLplot writes the picture to path.tmp, renamed when checked whole */
  char tmp[1100];
  snprintf(tmp, sizeof tmp, "%s.tmp", path);
  FILE *probe = fopen(tmp, "wb"); /* PLplot would exit() on a bad path */
  if (!probe) return -1;
  fclose(probe);

  PLINT strm;
  plmkstrm(&strm);
  plsdev("pngcairo");
  plsfnam(tmp);
  plscmap0(RED, GRN, BLU, N_COLOURS);
  plsetopt("geometry", "1000x650");
  plinit();
  pladv(0);
  plvpor(0.13, s->y2_label ? 0.86 : 0.95, 0.14, 0.88);
  double x0, x1, y0, y1;
  io_plot_range(s, 0, &x0, &x1, 1);
  io_plot_range(s, 0, &y0, &y1, 0);
  if (s->y_hi > s->y_lo) y0 = s->y_lo, y1 = s->y_hi;
  plcol0(1);
  plschr(0.0, 1.1);
  plwind(x0, x1, y0, y1);
  plbox("bcnstg", 0.0, 0, s->y2_label ? "bnstvg" : "bcnstvg", 0.0, 0);
  io_plot_labels(s->x_label, s->y_label, s->title);

  const char *texts[IO_PLOT_MAX_SERIES];
  PLINT opts[IO_PLOT_MAX_SERIES], lcol[IO_PLOT_MAX_SERIES], lsty[IO_PLOT_MAX_SERIES];
  PLINT scol[IO_PLOT_MAX_SERIES], snum[IO_PLOT_MAX_SERIES], tcol[IO_PLOT_MAX_SERIES];
  PLFLT lwid[IO_PLOT_MAX_SERIES], sscale[IO_PLOT_MAX_SERIES];
  const char *syms[IO_PLOT_MAX_SERIES];
  int nleg = 0;
  for (int pass = 0; pass < 2; ++pass) {
    if (pass == 1) {
      if (!s->y2_label) break;
      io_plot_range(s, 1, &y0, &y1, 0);
      plcol0(1);
      plwind(x0, x1, y0, y1);
      plbox("", 0.0, 0, "cmstv", 0.0, 0);
      plmtex("r", 4.0, 0.5, 0.5, s->y2_label);
    }
    for (int k = 0; k < s->n_series; ++k) {
      const io_plot_series *p = &s->series[k];
      if (p->right_axis != pass || p->n <= 0) continue;
      int col = 2 + k % (N_COLOURS - 2);
      plcol0(col);
      plwidth(2.0);
      if (p->points) plpoin(p->n, p->x, p->y, 17);
      else plline(p->n, p->x, p->y);
      plwidth(1.0);
      if (p->label && nleg < IO_PLOT_MAX_SERIES) {
        texts[nleg] = p->label;
        opts[nleg] = p->points ? PL_LEGEND_SYMBOL : PL_LEGEND_LINE;
        lcol[nleg] = col, lsty[nleg] = 1, lwid[nleg] = 2.0;
        scol[nleg] = col, snum[nleg] = 1, sscale[nleg] = 1.0, syms[nleg] = "#(728)";
        tcol[nleg] = 1;
        ++nleg;
      }
    }
  }
  if (nleg > 0) {
    PLFLT w, h;
    plcol0(1);
    pllegend(&w, &h, PL_LEGEND_BACKGROUND | PL_LEGEND_BOUNDING_BOX,
             PL_POSITION_INSIDE | PL_POSITION_BOTTOM | PL_POSITION_RIGHT, 0.02, 0.03, 0.08, 0, 1,
             1, 0, 0, nleg, opts, 1.0, 0.9, 1.8, 0.0, tcol, texts, NULL, NULL, NULL, NULL, lcol,
             lsty, lwid, scol, sscale, snum, syms);
  }
  plend1();
  return io_plot_finish(tmp, path);
}
