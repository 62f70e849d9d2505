/* occt_module.h — the interface between cad_out and its OpenCASCADE module
 * (dogbox-occt.so, built from drum_occt.cpp and body_occt.cpp): one table of
 * the drum's and the STEP solids' entry points of cad_out.h, which
 * occt_module.c loads on first use. Internal: not
 * installed, the module and the library are built together (the ABI number
 * and the table's size are checked all the same, as an old module may sit
 * in an installed prefix).
 * SPDX-License-Identifier: GPL-3.0-or-later */
#ifndef DOGBOX_CAD_OCCT_MODULE_H
#define DOGBOX_CAD_OCCT_MODULE_H

#include <stddef.h>

#include "cad_out.h"

#ifdef __cplusplus
extern "C" {
#endif

#define CAD_OCCT_ABI 3
#define CAD_OCCT_MODULE_FILE "dogbox-occt.so"
#define CAD_OCCT_MODULE_SYMBOL "dogbox_occt_module"

/* One edge of a body's contour, in the plane (m): a line, an arc (centre,
 * sense) or a tooth curve (involute flank or trochoid fillet) given as one of
 * the body's sampled curves turned by rot about the axis (all teeth of a
 * gear share their four curves). End points are the outline's exact ones. */
enum { CAD_EDGE_LINE = 0, CAD_EDGE_ARC = 1, CAD_EDGE_CURVE = 2 };
typedef struct {
  int kind;
  double p0[2], p1[2];
  double c[2]; /* arc: centre */
  int ccw;     /* arc: 1 counter-clockwise */
  int curve;   /* curve: index into the body's curves */
  double rot;  /* curve: rad */
} cad_body_edge;

/* A tooth curve sampled on the library's side (the module holds no gear
 * geometry of its own): n points of the exact curve, the ends its end
 * points, and the unit tangents there; the module approximates them with
 * one B-spline through the ends and within tol / 2 of every sample. */
typedef struct {
  const double *xy; /* 2n, m */
  size_t n;
  double t0[2], t1[2];
} cad_body_curve;

/* One contour of a body's outline and what it bounds. A dog or pocket with
 * a back-cut carries far: the same edges where the drive flank is undercut
 * the most (a dog's tip, a pocket's back face), joined to the contour edge
 * by edge with ruled faces; NULL: a prism. */
typedef struct {
  const cad_body_edge *e;
  size_t n;
  const cad_body_edge *far;
  int hole; /* material outside (clockwise): cut from the body */
  int dog;  /* layer DOGS: a dog, extruded on the faces dog_faces names */
} cad_body_contour;

typedef struct {
  int abi;     /* CAD_OCCT_ABI */
  size_t size; /* sizeof(cad_occt_api) */
  dogbox_status (*drum_build)(const shiftdrum_design *d, cad_drum **out, dogbox_error *err);
  void (*drum_free)(cad_drum **d);
  double (*drum_volume)(const cad_drum *d);
  dogbox_status (*drum_write_step)(const cad_drum *d, const char *path, dogbox_error *err);
  dogbox_status (*drum_triangulate)(const cad_drum *d, double deflection, cad_trimesh *out,
                                    dogbox_error *err);
  dogbox_status (*step_read_info)(const char *path, cad_step_info *info, dogbox_error *err);
  dogbox_status (*body_step)(const char *path, const char *product, const cad_body_contour *c,
                             size_t n, const cad_body_curve *curves, size_t n_curves, double tol,
                             double width, double dog_height, int dog_faces, cad_step_info *made,
                             dogbox_error *err);
} cad_occt_api;

#ifdef __cplusplus
/* body_occt.cpp's entry, put in the table by drum_occt.cpp */
dogbox_status occt_body_step(const char *path, const char *product, const cad_body_contour *c,
                             size_t n, const cad_body_curve *curves, size_t n_curves, double tol,
                             double width, double dog_height, int dog_faces, cad_step_info *made,
                             dogbox_error *err);
#endif

/* the module's one exported function */
typedef const cad_occt_api *(*cad_occt_module_fn)(void);

#ifdef __cplusplus
}
#endif

#endif
