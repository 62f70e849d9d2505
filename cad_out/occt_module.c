/* occt_module.c — cad_out.h's OpenCASCADE entry points (cad_drum_*,
 * cad_step_read_info, cad_body_step)
 * through the OpenCASCADE module dogbox-occt.so, loaded on the first call.
 *
 * Why a module: linked into libdogbox, OpenCASCADE's 16 libraries (bound at
 * load, BIND_NOW) cost every process 145 M of the dynamic loader's 194 M
 * instructions before main (callgrind of an empty program linked with
 * libdogbox's libraries), while only the drum's STEP and STL need them.
 *
 * Where it is looked for, first found wins: beside the object that holds this
 * code (libdogbox.so in LIBDIR: LIBDIR/dogbox/; a program linked with
 * libdogbox.a in BINDIR: BINDIR/<BINDIR to LIBDIR>/dogbox/), so that a moved
 * prefix finds its own module; the build tree's modules folder; the install
 * prefix's LIBDIR/dogbox. The loaded module lives as long as the process (one
 * per process, loaded once under pthread_once: the only process-wide state of
 * cad_out, as a shared library's own would be).
 * SPDX-License-Identifier: GPL-3.0-or-later */
#define _GNU_SOURCE /* dladdr */
#include <dlfcn.h>
#include <limits.h>
#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "cad_out.h"
#include "occt_module.h"

#ifndef DOGBOX_MODULE_BUILD_DIR
#define DOGBOX_MODULE_BUILD_DIR "modules"
#endif
#ifndef DOGBOX_MODULE_INSTALL_DIR
#define DOGBOX_MODULE_INSTALL_DIR "/usr/local/lib/dogbox"
#endif
#ifndef DOGBOX_MODULE_FROM_BIN
#define DOGBOX_MODULE_FROM_BIN "../lib/dogbox"
#endif

static pthread_once_t load_once = PTHREAD_ONCE_INIT;
static const cad_occt_api *occt;
static char load_error[DOGBOX_MSG_MAX];

/* the candidate cand, if it is a file: its canonical path in buf (no "..") */
static int found(const char *cand, char *buf) {
  struct stat st;
  return stat(cand, &st) == 0 && S_ISREG(st.st_mode) && realpath(cand, buf);
}

/* the module's path: the first candidate that exists (buf, PATH_MAX), or 0 */
static int find_module(char *buf) {
  char cand[PATH_MAX + 64];
  Dl_info info;
  if (dladdr((void *)find_module, &info) && info.dli_fname) {
    const char *slash = strrchr(info.dli_fname, '/');
    if (slash) {
      int dir = (int)(slash - info.dli_fname);
      const char *rel = strstr(slash, "libdogbox") ? "dogbox" : DOGBOX_MODULE_FROM_BIN;
      snprintf(cand, sizeof cand, "%.*s/%s/%s", dir, info.dli_fname, rel, CAD_OCCT_MODULE_FILE);
      if (found(cand, buf)) return 1;
    }
  }
  snprintf(cand, sizeof cand, "%s/%s", DOGBOX_MODULE_BUILD_DIR, CAD_OCCT_MODULE_FILE);
  if (found(cand, buf)) return 1;
  snprintf(cand, sizeof cand, "%s/%s", DOGBOX_MODULE_INSTALL_DIR, CAD_OCCT_MODULE_FILE);
  return found(cand, buf);
}

static void load(void) {
  char path[PATH_MAX];
  if (!find_module(path)) {
    snprintf(load_error, sizeof load_error,
             "the OpenCASCADE module %s is not installed (looked beside libdogbox, in %s and "
             "in %s)",
             CAD_OCCT_MODULE_FILE, DOGBOX_MODULE_BUILD_DIR, DOGBOX_MODULE_INSTALL_DIR);
    return;
  }
  void *h = dlopen(path, RTLD_NOW | RTLD_LOCAL);
  if (!h) {
    const char *e = dlerror();
    snprintf(load_error, sizeof load_error, "cannot load the OpenCASCADE module %.200s: %.250s", path,
             e ? e : "unknown error");
    return;
  }
  cad_occt_module_fn get;
  void *sym = dlsym(h, CAD_OCCT_MODULE_SYMBOL);
  memcpy(&get, &sym, sizeof get); /* ISO C has no object-to-function pointer cast */
  const cad_occt_api *api = sym ? get() : NULL;
  if (!api || api->abi != CAD_OCCT_ABI || api->size != sizeof *api) {
    snprintf(load_error, sizeof load_error,
             "the OpenCASCADE module %.300s is not this version's (ABI %d expected)", path,
             CAD_OCCT_ABI);
    dlclose(h);
    return;
  }
  occt = api;
}

/* the module's table, or NULL (unavailable() says why) */
static const cad_occt_api *module(void) {
  pthread_once(&load_once, load);
  return occt;
}

/* a module that cannot be found or loaded is a file that cannot be read */
static dogbox_status unavailable(dogbox_error *err) {
  return dogbox_fail(err, DOGBOX_IO, "%s", load_error);
}

dogbox_status cad_drum_build(const shiftdrum_design *d, cad_drum **out, dogbox_error *err) {
  *out = NULL;
  const cad_occt_api *m = module();
  return m ? m->drum_build(d, out, err) : unavailable(err);
}

void cad_drum_free(cad_drum **d) {
  if (!d || !*d) return;
  module()->drum_free(d); /* a drum exists: the module that made it is loaded */
}

double cad_drum_volume(const cad_drum *d) { return module()->drum_volume(d); }

dogbox_status cad_drum_write_step(const cad_drum *d, const char *path, dogbox_error *err) {
  const cad_occt_api *m = module();
  return m ? m->drum_write_step(d, path, err) : unavailable(err);
}

dogbox_status cad_drum_triangulate(const cad_drum *d, double deflection, cad_trimesh *out,
                                   dogbox_error *err) {
  memset(out, 0, sizeof *out);
  const cad_occt_api *m = module();
  return m ? m->drum_triangulate(d, deflection, out, err) : unavailable(err);
}

dogbox_status cad_step_read_info(const char *path, cad_step_info *info, dogbox_error *err) {
  memset(info, 0, sizeof *info);
  const cad_occt_api *m = module();
  return m ? m->step_read_info(path, info, err) : unavailable(err);
}

/* The outline's exact edges for the module: lines and arcs as they are,
 * each tooth curve as one of the body's curves turned into place. Curves of
 * the same kind, profile, parameter range and side are one curve (a gear's
 * teeth share four), sampled here at CURVE_SAMPLES points; the module keeps
 * as few as hold its B-spline within tol (body_occt.cpp). */
#define CURVE_SAMPLES 129
typedef struct {
  const geartooth_seg *proto[64];
  cad_body_curve curve[64];
  size_t n;
} curve_set;

static void curves_free(curve_set *cs) {
  for (size_t k = 0; k < cs->n; ++k) free((void *)cs->curve[k].xy);
}

/* the index of s's curve in cs (added if new), or -1 (no memory, too many) */
static int curve_of(curve_set *cs, const geartooth_seg *s) {
  for (size_t k = 0; k < cs->n; ++k) {
    const geartooth_seg *p = cs->proto[k];
    if (p->kind == s->kind && p->profile == s->profile && p->t0 == s->t0 && p->t1 == s->t1 &&
        p->side == s->side)
      return (int)k;
  }
  if (cs->n == sizeof cs->proto / sizeof *cs->proto) return -1;
  double *xy = malloc(2 * CURVE_SAMPLES * sizeof *xy);
  if (!xy) return -1;
  cad_body_curve *c = &cs->curve[cs->n];
  for (int i = 0; i < CURVE_SAMPLES; ++i)
    geartooth_seg_eval(s, (double)i / (CURVE_SAMPLES - 1), xy + 2 * i,
                       i == 0 ? c->t0 : i == CURVE_SAMPLES - 1 ? c->t1 : NULL);
  c->xy = xy, c->n = CURVE_SAMPLES;
  cs->proto[cs->n] = s;
  return (int)cs->n++;
}

/* contour c's edges into e (c->n of them) */
static int edges_of(const geartooth_contour *c, curve_set *cs, cad_body_edge *e) {
  for (size_t i = 0; i < c->n; ++i) {
    const geartooth_seg *s = &c->seg[i];
    memset(&e[i], 0, sizeof e[i]);
    memcpy(e[i].p0, s->p0, sizeof s->p0);
    memcpy(e[i].p1, s->p1, sizeof s->p1);
    if (s->kind == GEARTOOTH_SEG_LINE) {
      e[i].kind = CAD_EDGE_LINE;
    } else if (s->kind == GEARTOOTH_SEG_ARC) {
      e[i].kind = CAD_EDGE_ARC;
      memcpy(e[i].c, s->c, sizeof s->c);
      e[i].ccw = s->ccw;
    } else {
      int k = curve_of(cs, s);
      if (k < 0) return -1;
      e[i].kind = CAD_EDGE_CURVE, e[i].curve = k, e[i].rot = s->theta - cs->proto[k]->theta;
    }
  }
  return 0;
}

dogbox_status cad_body_step(const char *path, const char *product, const geartooth_outline *o,
                            double width, double dog_height, int dog_faces, double backcut,
                            double tol, cad_step_info *made, dogbox_error *err) {
  memset(made, 0, sizeof *made);
  if (!(backcut >= 0 && backcut < M_PI / 4))
    return dogbox_fail(err, DOGBOX_BAD_INPUT, "STEP of %s: back-cut %g deg is not in [0, 45)",
                       product, backcut * 180 / M_PI);
  const cad_occt_api *m = module();
  if (!m) return unavailable(err);
  size_t ne = 0;
  for (size_t k = 0; k < o->n; ++k) ne += o->contour[k].n;
  ne *= 2; /* and the back-cut sections */
  cad_body_contour *c = calloc(o->n ? o->n : 1, sizeof *c);
  cad_body_edge *e = calloc(ne ? ne : 1, sizeof *e);
  curve_set *cs = calloc(1, sizeof *cs);
  dogbox_status st = DOGBOX_OK;
  if (!c || !e || !cs) {
    st = dogbox_fail(err, DOGBOX_NO_MEMORY, "STEP of %s: out of memory", product);
    goto done;
  }
  for (size_t k = 0, at = 0; k < o->n; at += 2 * o->contour[k++].n) {
    const geartooth_contour *ok = &o->contour[k];
    if (edges_of(ok, cs, e + at)) {
      st = dogbox_fail(err, DOGBOX_NO_MEMORY, "STEP of %s: out of memory (or over %zu curves)",
                       product, sizeof cs->proto / sizeof *cs->proto);
      goto done;
    }
    c[k].e = e + at, c[k].n = ok->n;
    c[k].hole = ok->hole;
    c[k].dog = strcmp(ok->layer, "DOGS") == 0;
    if (ok->feature && ok->drive && backcut > 0 && (!c[k].dog || dog_height > 0)) {
      /* the section where the back-cut undercuts the most: a dog's tip, a
       * pocket's face z = 0 (mesh.c draws the same) */
      geartooth_contour fc;
      if ((st = geartooth_feature_section(ok, (c[k].dog ? dog_height : width) * tan(backcut), &fc,
                                          err)))
        goto done;
      int bad = edges_of(&fc, cs, e + at + ok->n);
      free(fc.seg);
      if (bad) {
        st = dogbox_fail(err, DOGBOX_NO_MEMORY, "STEP of %s: out of memory", product);
        goto done;
      }
      c[k].far = e + at + ok->n;
    }
  }
  st = m->body_step(path, product, c, o->n, cs->curve, cs->n, tol, width, dog_height, dog_faces,
                    made, err);
done:
  if (cs) curves_free(cs);
  free(cs), free(e), free(c);
  return st;
}
