/* dxf.c — DXF R12 ASCII writer for wire-EDM contours. Hand-written: Debian
 * has no C DXF library. R12 with closed POLYLINEs carrying bulges is what EDM
 * CAM systems read most reliably (design.md); no SPLINE entities.
 * SPDX-License-Identifier: GPL-3.0-or-later */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "internal.h"

static const struct {
  const char *name;
  int colour;
} LAYERS[] = {{"TEETH", 7}, {"BORE", 1}, {"POCKETS", 3}, {"DOGS", 5}, {"DATA", 2}, {"OUTER", 4},
                {"DRIVE", 6}};
#define N_LAYERS (sizeof LAYERS / sizeof LAYERS[0])

static void pair_s(FILE *f, int code, const char *v) { fprintf(f, "%3d\n%s\n", code, v); }
static void pair_i(FILE *f, int code, int v) { fprintf(f, "%3d\n%6d\n", code, v); }
/* mm with 10 decimals: 0.1 nm, far below the 1 µm tolerance */
static void pair_d(FILE *f, int code, double v) { fprintf(f, "%3d\n%.10f\n", code, v); }

dogbox_status cad_dxf_write(const char *path, const geartooth_outline *o, double tol,
                            cad_fit_stats *st, dogbox_error *err) {
  return cad_dxf_write_sheet(path, o, tol, NULL, 0, st, err);
}

dogbox_status cad_dxf_write_sheet(const char *path, const geartooth_outline *o, double tol,
                                  const char *const *lines, size_t n_lines, cad_fit_stats *st,
                                  dogbox_error *err) {
  memset(st, 0, sizeof *st);
  char tmp[1200];
  FILE *f = cad_open_tmp(path, tmp, sizeof tmp, err);
  if (!f) return DOGBOX_IO;
  double R = o->profile.ra * 1e3;
  pair_s(f, 0, "SECTION");
  pair_s(f, 2, "HEADER");
  pair_s(f, 9, "$ACADVER");
  pair_s(f, 1, "AC1009");
  pair_s(f, 9, "$INSUNITS");
  pair_i(f, 70, 4); /* millimetres */
  pair_s(f, 9, "$EXTMIN");
  pair_d(f, 10, -R), pair_d(f, 20, -R), pair_d(f, 30, 0);
  pair_s(f, 9, "$EXTMAX");
  pair_d(f, 10, R), pair_d(f, 20, R), pair_d(f, 30, 0);
  pair_s(f, 0, "ENDSEC");
  pair_s(f, 0, "SECTION");
  pair_s(f, 2, "TABLES");
  pair_s(f, 0, "TABLE"), pair_s(f, 2, "LTYPE"), pair_i(f, 70, 1);
  pair_s(f, 0, "LTYPE"), pair_s(f, 2, "CONTINUOUS"), pair_i(f, 70, 0), pair_s(f, 3, "Solid line");
  pair_i(f, 72, 65), pair_i(f, 73, 0), pair_d(f, 40, 0.0);
  pair_s(f, 0, "ENDTAB");
  pair_s(f, 0, "TABLE"), pair_s(f, 2, "LAYER"), pair_i(f, 70, (int)N_LAYERS);
  for (size_t k = 0; k < N_LAYERS; ++k) {
    pair_s(f, 0, "LAYER"), pair_s(f, 2, LAYERS[k].name), pair_i(f, 70, 0);
    pair_i(f, 62, LAYERS[k].colour), pair_s(f, 6, "CONTINUOUS");
  }
  pair_s(f, 0, "ENDTAB");
  pair_s(f, 0, "ENDSEC");
  pair_s(f, 0, "SECTION");
  pair_s(f, 2, "ENTITIES");
  for (size_t k = 0; k < o->n; ++k) {
    const geartooth_contour *c = &o->contour[k];
    cad_arcpath ap;
    dogbox_status fs = cad_fit_arcs(c, tol, &ap, st, err);
    if (fs) {
      cad_abort_tmp(f, tmp);
      return fs;
    }
    pair_s(f, 0, "POLYLINE");
    pair_s(f, 8, c->layer);
    pair_i(f, 66, 1); /* vertices follow */
    pair_d(f, 10, 0), pair_d(f, 20, 0), pair_d(f, 30, 0);
    pair_i(f, 70, 1); /* closed */
    for (size_t i = 0; i < ap.n; ++i) {
      pair_s(f, 0, "VERTEX");
      pair_s(f, 8, c->layer);
      pair_d(f, 10, ap.x[i] * 1e3), pair_d(f, 20, ap.y[i] * 1e3), pair_d(f, 30, 0);
      if (ap.bulge[i] != 0.0) pair_d(f, 42, ap.bulge[i]);
    }
    pair_s(f, 0, "SEQEND");
    pair_s(f, 8, c->layer);
    cad_arcpath_free(&ap);
  }
  /* the drive flank of each dog or pocket (the one its back-cut undercuts,
   * geartooth_contour.drive) again as a LINE on the layer DRIVE, where the
   * contour has it: which flanks a CAM programmer tilts */
  for (size_t k = 0; k < o->n; ++k)
    for (size_t i = 0; i < o->contour[k].n; ++i) {
      const geartooth_seg *g = &o->contour[k].seg[i];
      if (!g->drive) continue;
      pair_s(f, 0, "LINE");
      pair_s(f, 8, "DRIVE");
      pair_d(f, 10, g->p0[0] * 1e3), pair_d(f, 20, g->p0[1] * 1e3), pair_d(f, 30, 0);
      pair_d(f, 11, g->p1[0] * 1e3), pair_d(f, 21, g->p1[1] * 1e3), pair_d(f, 31, 0);
    }
  /* the data sheet: one TEXT per line beside the gear, on its own layer (a
   * CAM system that cuts TEETH, BORE and POCKETS ignores it) */
  double h = fmax(0.02 * R, 1.0), x0 = R + 4 * h;
  for (size_t i = 0; i < n_lines; ++i) {
    char t[256];
    size_t q = 0;
    for (const char *c = lines[i]; *c && q + 1 < sizeof t; ++c) /* R12 text: printable ASCII */
      t[q++] = (*c >= 32 && *c < 127) ? *c : '?';
    t[q] = 0;
    pair_s(f, 0, "TEXT");
    pair_s(f, 8, "DATA");
    pair_d(f, 10, x0), pair_d(f, 20, R - 1.6 * h * (double)(i + 1)), pair_d(f, 30, 0);
    pair_d(f, 40, h);
    pair_s(f, 1, t);
  }
  pair_s(f, 0, "ENDSEC");
  pair_s(f, 0, "EOF");
  return cad_commit_tmp(f, tmp, path, err);
}
