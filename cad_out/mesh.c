/* mesh.c — closed triangle meshes through assimp's C API (STL, OBJ, PLY,
 * 3MF, glTF ...): any cad_trimesh (the drum's, from OpenCASCADE's BRepMesh),
 * and the gear body, whose caps come from CGAL's constrained Delaunay
 * triangulation (fea_mesh2d) and walls from the outline polylines, so it is
 * watertight by construction: every boundary edge of a cap is the edge of
 * exactly one wall quad.
 * Per design.md: the aiScene is built with calloc and freed here (never
 * aiReleaseImport), vertices are shared (AI_SCENE_FLAGS_NON_VERBOSE_FORMAT,
 * else STL normals come out wrong), the mesh hangs on a child of the root.
 * SPDX-License-Identifier: GPL-3.0-or-later */
#include <assimp/cexport.h>
#include <assimp/cimport.h>
#include <assimp/scene.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "cad_out.h"
#include "fea.h"
#include "lazylib.h"

/* assimp, opened on the first mesh file (core/lazylib.h: linked, it costs
 * every process's loader some 6 M instructions, issue 17) */
#ifndef DOGBOX_ASSIMP_SONAME
#define DOGBOX_ASSIMP_SONAME "libassimp.so.5"
#endif
static const char *const AI_NAMES[] = {"aiExportSceneToBlob", "aiReleaseExportBlob",
                                       "aiGetErrorString"};
typedef struct {
  __typeof__(&aiExportSceneToBlob) export_blob;
  __typeof__(&aiReleaseExportBlob) release_blob;
  __typeof__(&aiGetErrorString) error_string;
} ai_api;
DOGBOX_LAZYLIB_DEFINE(ai_lib, ai_api, DOGBOX_ASSIMP_SONAME, 0, AI_NAMES);
#define AI (&ai_lib_fns.f)

void cad_trimesh_free(cad_trimesh *m) {
  if (!m) return;
  free(m->xyz);
  free(m->tri);
  memset(m, 0, sizeof *m);
}

double cad_trimesh_volume(const cad_trimesh *m) {
  /* Σ det(a, b, c) / 6 over the faces (divergence theorem) */
  double v = 0;
  for (size_t t = 0; t < m->n_triangles; ++t) {
    const double *a = m->xyz + 3 * m->tri[3 * t], *b = m->xyz + 3 * m->tri[3 * t + 1];
    const double *c = m->xyz + 3 * m->tri[3 * t + 2];
    v += a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0]) +
         a[2] * (b[0] * c[1] - b[1] * c[0]);
  }
  return v / 6;
}

static void identity(struct aiMatrix4x4 *m) {
  memset(m, 0, sizeof *m);
  m->a1 = m->b2 = m->c3 = m->d4 = 1;
}

static void free_scene(struct aiScene *sc) {
  if (!sc) return;
  if (sc->mMeshes && sc->mMeshes[0]) {
    struct aiMesh *me = sc->mMeshes[0];
    if (me->mFaces)
      for (unsigned k = 0; k < me->mNumFaces; ++k) free(me->mFaces[k].mIndices);
    free(me->mFaces);
    free(me->mVertices);
    free(me);
  }
  free(sc->mMeshes);
  if (sc->mMaterials) free(sc->mMaterials[0]);
  free(sc->mMaterials);
  if (sc->mRootNode) {
    if (sc->mRootNode->mChildren && sc->mRootNode->mChildren[0]) {
      free(sc->mRootNode->mChildren[0]->mMeshes);
      free(sc->mRootNode->mChildren[0]);
    }
    free(sc->mRootNode->mChildren);
    free(sc->mRootNode);
  }
  free(sc);
}

/* The blobs of an export: the first is the file itself, any others are its
 * companions (OBJ's material library, named by its extension), written
 * beside it; the file names them "$blobfile.EXT", which becomes the stem. */
static dogbox_status write_blobs(const char *path, const struct aiExportDataBlob *blob,
                                 dogbox_error *err) {
  char stem[1100];
  const char *dot = strrchr(path, '.'), *slash = strrchr(path, '/');
  if (dot && (!slash || dot > slash)) snprintf(stem, sizeof stem, "%.*s", (int)(dot - path), path);
  else snprintf(stem, sizeof stem, "%s", path);
  const char *base = strrchr(stem, '/') ? strrchr(stem, '/') + 1 : stem;
  const char *magic = "$blobfile";
  size_t ml = strlen(magic), bl = strlen(base);
  for (const struct aiExportDataBlob *b = blob->next; b; b = b->next) {
    char aux[2200];
    snprintf(aux, sizeof aux, "%s.%s", stem, b->name.data);
    dogbox_status rc = dogbox_file_write(aux, b->data, b->size, err);
    if (rc) return rc;
  }
  if (!blob->next) return dogbox_file_write(path, blob->data, blob->size, err);
  /* the file refers to its companions by the blob's magic name */
  const char *d = blob->data;
  size_t n = blob->size, cap = n + 16 * bl + 1, len = 0;
  char *out = malloc(cap);
  if (!out) return dogbox_fail(err, DOGBOX_NO_MEMORY, "out of memory writing %s", path);
  for (size_t k = 0; k < n;) {
    if (k + ml <= n && !memcmp(d + k, magic, ml)) {
      if (len + bl >= cap) {
        char *g = realloc(out, cap = 2 * cap + bl);
        if (!g) {
          free(out);
          return dogbox_fail(err, DOGBOX_NO_MEMORY, "out of memory writing %s", path);
        }
        out = g;
      }
      memcpy(out + len, base, bl), len += bl, k += ml;
    } else {
      if (len + 1 >= cap) {
        char *g = realloc(out, cap *= 2);
        if (!g) {
          free(out);
          return dogbox_fail(err, DOGBOX_NO_MEMORY, "out of memory writing %s", path);
        }
        out = g;
      }
      out[len++] = d[k++];
    }
  }
  dogbox_status rc = dogbox_file_write(path, out, len, err);
  free(out);
  return rc;
}

dogbox_status cad_trimesh_write(const char *path, const char *format, const cad_trimesh *m,
                                cad_mesh_stats *st, dogbox_error *err) {
  memset(st, 0, sizeof *st);
  dogbox_status lst = dogbox_lazylib_get(&ai_lib, "mesh files (assimp)", err);
  if (lst) return lst;
  struct aiScene *sc = calloc(1, sizeof *sc);
  if (!sc) goto oom;
  sc->mFlags = AI_SCENE_FLAGS_NON_VERBOSE_FORMAT;
  sc->mRootNode = calloc(1, sizeof *sc->mRootNode);
  sc->mMeshes = calloc(1, sizeof *sc->mMeshes);
  sc->mMaterials = calloc(1, sizeof *sc->mMaterials);
  if (!sc->mRootNode || !sc->mMeshes || !sc->mMaterials) goto oom;
  sc->mMaterials[0] = calloc(1, sizeof *sc->mMaterials[0]);
  sc->mMeshes[0] = calloc(1, sizeof *sc->mMeshes[0]);
  sc->mRootNode->mChildren = calloc(1, sizeof *sc->mRootNode->mChildren);
  if (!sc->mMaterials[0] || !sc->mMeshes[0] || !sc->mRootNode->mChildren) goto oom;
  sc->mNumMaterials = sc->mNumMeshes = 1;
  identity(&sc->mRootNode->mTransformation);
  struct aiNode *child = sc->mRootNode->mChildren[0] = calloc(1, sizeof *child);
  if (!child) goto oom;
  sc->mRootNode->mNumChildren = 1;
  identity(&child->mTransformation);
  child->mParent = sc->mRootNode;
  child->mMeshes = calloc(1, sizeof *child->mMeshes);
  if (!child->mMeshes) goto oom;
  child->mNumMeshes = 1;
  struct aiMesh *me = sc->mMeshes[0];
  me->mPrimitiveTypes = aiPrimitiveType_TRIANGLE;
  me->mVertices = calloc(m->n_vertices, sizeof *me->mVertices);
  me->mFaces = calloc(m->n_triangles, sizeof *me->mFaces);
  if (!me->mVertices || !me->mFaces) goto oom;
  me->mNumVertices = (unsigned)m->n_vertices;
  for (size_t i = 0; i < m->n_vertices; ++i) /* mm, the unit a CAD user expects in STL */
    me->mVertices[i] = (struct aiVector3D){(float)(m->xyz[3 * i] * 1e3), (float)(m->xyz[3 * i + 1] * 1e3),
                                           (float)(m->xyz[3 * i + 2] * 1e3)};
  for (size_t t = 0; t < m->n_triangles; ++t) {
    me->mFaces[t].mIndices = malloc(3 * sizeof(unsigned));
    if (!me->mFaces[t].mIndices) goto oom;
    me->mNumFaces = (unsigned)t + 1; /* so that free_scene sees every face */
    me->mFaces[t].mNumIndices = 3;
    memcpy(me->mFaces[t].mIndices, m->tri + 3 * t, 3 * sizeof(unsigned));
  }
  /* into memory, then written by dogbox_file_write: assimp's own file
   * writer ignores a short write (a full disk, a file-size limit) and still
   * reports success */
  const struct aiExportDataBlob *blob = AI->export_blob(sc, format, 0);
  free_scene(sc);
  if (!blob)
    return dogbox_fail(err, DOGBOX_IO, "assimp could not export %s as '%s': %s", path, format,
                       AI->error_string());
  dogbox_status rc = write_blobs(path, blob, err);
  AI->release_blob(blob);
  if (rc) return rc;
  st->vertices = m->n_vertices, st->triangles = m->n_triangles, st->volume = cad_trimesh_volume(m);
  return 0;
oom:
  free_scene(sc);
  return dogbox_fail(err, DOGBOX_NO_MEMORY, "mesh: out of memory writing %s", path);
}

/* Appends the closed solid between the rings lo at z0 and hi at z1 to tm
 * (material on the left of each ring): caps from CGAL's constrained Delaunay
 * triangulation (fea_mesh2d), walls joining point i of a ring in lo to point
 * i of the same ring in hi (the same counts: a ruled wall, a straight one
 * where they are the same points). hi NULL: a prism of lo. */
static dogbox_status loft(const double *lo, const double *hi, const size_t *starts, size_t rings,
                          double z0, double z1, cad_trimesh *tm, dogbox_error *err) {
  size_t n = starts[rings];
  fea_mesh2d cdt[2];
  dogbox_error fe;
  int two = hi != NULL;
  if (fea_mesh2d_build(lo, starts, rings, 0, 0, &cdt[0], &fe) != 0) return dogbox_error_copy(err, &fe);
  if (two && fea_mesh2d_build(hi, starts, rings, 0, 0, &cdt[1], &fe) != 0) {
    fea_mesh2d_free(&cdt[0]);
    return dogbox_error_copy(err, &fe);
  }
  const fea_mesh2d *top = &cdt[two];
  size_t V0 = cdt[0].n_vertices, V1 = top->n_vertices;
  size_t nf = cdt[0].n_triangles + top->n_triangles + 2 * n, v0 = tm->n_vertices, q = tm->n_triangles;
  double *nx = realloc(tm->xyz, (v0 + V0 + V1) * 3 * sizeof(double));
  if (nx) tm->xyz = nx;
  unsigned *nt = nx ? realloc(tm->tri, (q + nf) * 3 * sizeof(unsigned)) : NULL;
  if (nt) tm->tri = nt;
  if (!nx || !nt) {
    fea_mesh2d_free(&cdt[0]);
    if (two) fea_mesh2d_free(&cdt[1]);
    return dogbox_fail(err, DOGBOX_NO_MEMORY, "mesh: out of memory");
  }
  for (size_t i = 0; i < V0; ++i) {
    double *p = tm->xyz + 3 * (v0 + i);
    p[0] = cdt[0].xy[2 * i], p[1] = cdt[0].xy[2 * i + 1], p[2] = z0;
  }
  for (size_t i = 0; i < V1; ++i) {
    double *p = tm->xyz + 3 * (v0 + V0 + i);
    p[0] = top->xy[2 * i], p[1] = top->xy[2 * i + 1], p[2] = z1;
  }
  for (size_t t = 0; t < cdt[0].n_triangles; ++t) { /* −z */
    const size_t *c = cdt[0].tri + 3 * t;
    unsigned bottom[3] = {(unsigned)(v0 + c[0]), (unsigned)(v0 + c[2]), (unsigned)(v0 + c[1])};
    memcpy(tm->tri + 3 * q++, bottom, sizeof bottom);
  }
  for (size_t t = 0; t < top->n_triangles; ++t) {
    const size_t *c = top->tri + 3 * t;
    unsigned up[3] = {(unsigned)(v0 + V0 + c[0]), (unsigned)(v0 + V0 + c[1]), (unsigned)(v0 + V0 + c[2])};
    memcpy(tm->tri + 3 * q++, up, sizeof up);
  }
  /* the ring points are each CDT's first vertices, in order (fea_mesh2d keeps them) */
  size_t u0 = v0, u1 = v0 + V0;
  for (size_t r = 0; r < rings; ++r)
    for (size_t i = starts[r]; i < starts[r + 1]; ++i) {
      size_t j = i + 1 < starts[r + 1] ? i + 1 : starts[r];
      /* outward normal on the right of the ring direction (material on the left) */
      unsigned w1[3] = {(unsigned)(u0 + i), (unsigned)(u0 + j), (unsigned)(u1 + j)};
      unsigned w2[3] = {(unsigned)(u0 + i), (unsigned)(u1 + j), (unsigned)(u1 + i)};
      memcpy(tm->tri + 3 * q++, w1, sizeof w1);
      memcpy(tm->tri + 3 * q++, w2, sizeof w2);
    }
  tm->n_vertices = v0 + V0 + V1, tm->n_triangles = q;
  fea_mesh2d_free(&cdt[0]);
  if (two) fea_mesh2d_free(&cdt[1]);
  return DOGBOX_OK;
}

/* A pocket's or dog's two sections (the contour c and its back-cut section
 * f: the same segments) as polylines with the same points: each arc split
 * in as many pieces as the longer of the two needs within tol, each line
 * one. Returns the points written to a and b each, or -1 (cap). */
static long twin_polylines(const geartooth_contour *c, const geartooth_contour *f, double tol,
                           double *a, double *b, size_t cap) {
  long n = 0;
  for (size_t k = 0; k < c->n; ++k) {
    int m = 1;
    for (int w = 0; w < 2; ++w) {
      const geartooth_seg *s = w ? &f->seg[k] : &c->seg[k];
      if (s->kind != GEARTOOTH_SEG_ARC) continue;
      double a0 = atan2(s->p0[1] - s->c[1], s->p0[0] - s->c[0]);
      double a1 = atan2(s->p1[1] - s->c[1], s->p1[0] - s->c[0]);
      double sw = fabs(a1 - a0);
      if (s->ccw == (a1 - a0 <= 0)) sw = 2 * M_PI - sw;
      double step = 2 * acos(fmax(-1.0, 1 - tol / s->radius));
      int mk = (int)ceil(sw / step);
      if (mk > m) m = mk;
    }
    for (int j = 0; j < m; ++j) {
      if ((size_t)n >= cap) return -1;
      geartooth_seg_eval(&c->seg[k], (double)j / m, a + 2 * n, NULL);
      geartooth_seg_eval(&f->seg[k], (double)j / m, b + 2 * n, NULL);
      ++n;
    }
  }
  return n;
}

dogbox_status cad_mesh_write(const char *path, const char *format, const geartooth_outline *o,
                             double width, double tol, cad_mesh_stats *st, dogbox_error *err) {
  return cad_mesh_write_dogs(path, format, o, width, 0, 0, tol, st, err);
}

/* faces: bit 1 the dogs on z = width, bit 2 on z = 0 (a dog ring) */
static dogbox_status mesh_dogs(const char *path, const char *format, const geartooth_outline *o,
                               double width, double dog_height, int faces, double backcut,
                               double tol, cad_mesh_stats *st, dogbox_error *err);

dogbox_status cad_mesh_write_dogs(const char *path, const char *format, const geartooth_outline *o,
                                  double width, double dog_height, double backcut, double tol,
                                  cad_mesh_stats *st, dogbox_error *err) {
  return mesh_dogs(path, format, o, width, dog_height, 1, backcut, tol, st, err);
}

dogbox_status cad_mesh_write_dog_faces(const char *path, const char *format, const geartooth_outline *o,
                                       double width, double dog_height, int faces, double backcut,
                                       double tol, cad_mesh_stats *st, dogbox_error *err) {
  return mesh_dogs(path, format, o, width, dog_height, faces, backcut, tol, st, err);
}

static dogbox_status mesh_dogs(const char *path, const char *format, const geartooth_outline *o,
                               double width, double dog_height, int faces, double backcut,
                               double tol, cad_mesh_stats *st, dogbox_error *err) {
  memset(st, 0, sizeof *st);
  if (!(width > 0)) {
    return dogbox_fail(err, DOGBOX_BAD_INPUT, "face width must be > 0 (got %g mm)", width * 1e3);
  }
  if (!(dog_height >= 0)) {
    return dogbox_fail(err, DOGBOX_BAD_INPUT, "dog height must be >= 0 (got %g mm)", dog_height * 1e3);
  }
  if (!(backcut >= 0 && backcut < M_PI / 4)) {
    return dogbox_fail(err, DOGBOX_BAD_INPUT, "back-cut must be >= 0 and < 45 deg (got %g deg)",
                       backcut * 180 / M_PI);
  }
  const double th = tan(backcut);
  /* rings: the material boundary of the body (at z = width; far: at z = 0,
   * where the back-cut pockets are widest); each dog its own ring (at its
   * root; far: at its tip) */
  size_t cap = 1 << 20, n = 0, rings = 0, starts[257];
  double *xy = malloc(2 * cap * sizeof *xy), *far = malloc(2 * cap * sizeof *far);
  if (!xy || !far) {
    free(xy), free(far);
    return dogbox_fail(err, DOGBOX_NO_MEMORY, "mesh: out of memory");
  }
  size_t ndogs = 0, dog_at[64];
  int any_cut = 0;
  dogbox_status rc = DOGBOX_OK;
  for (size_t k = 0; k < o->n && rings < 256; ++k) {
    const geartooth_contour *c = &o->contour[k];
    int dog = strcmp(c->layer, "DOGS") == 0;
    if (dog && !(dog_height > 0)) continue;
    if (dog && ndogs >= 64) continue;
    long m;
    if (c->feature && c->drive && th > 0) { /* a back-cut pocket or dog */
      geartooth_contour fc;
      if ((rc = geartooth_feature_section(c, (dog ? dog_height : width) * th, &fc, err))) break;
      m = twin_polylines(c, &fc, tol, xy + 2 * n, far + 2 * n, cap - n);
      free(fc.seg);
      any_cut = 1;
    } else {
      m = geartooth_contour_polyline(c, tol, xy + 2 * n, cap - n);
      if (m > 0) memcpy(far + 2 * n, xy + 2 * n, 2 * (size_t)m * sizeof *xy);
    }
    if (m < 3) {
      rc = dogbox_fail(err, DOGBOX_NUMERICAL, "mesh: contour %s has too many points", c->layer);
      break;
    }
    if (dog) dog_at[ndogs++] = rings; /* the dogs go after the body: reorder below */
    starts[rings++] = n;
    n += (size_t)m;
  }
  starts[rings] = n;
  /* the body's rings (all but the dogs) as one list, at both faces */
  double *bxy = rc ? NULL : malloc(4 * (n ? n : 1) * sizeof *bxy), *bfar = bxy ? bxy + 2 * (n ? n : 1) : NULL;
  size_t bst[257], br = 0, bn = 0;
  if (!rc && !bxy) rc = dogbox_fail(err, DOGBOX_NO_MEMORY, "mesh: out of memory");
  for (size_t r = 0; !rc && r < rings; ++r) {
    int dog = 0;
    for (size_t d = 0; d < ndogs; ++d) dog |= dog_at[d] == r;
    if (dog) continue;
    bst[br++] = bn;
    size_t len = starts[r + 1] - starts[r];
    memcpy(bxy + 2 * bn, xy + 2 * starts[r], 2 * len * sizeof *xy);
    memcpy(bfar + 2 * bn, far + 2 * starts[r], 2 * len * sizeof *xy);
    bn += len;
  }
  bst[br] = bn;
  cad_trimesh tm = {NULL, 0, NULL, 0};
  /* the body: z = 0 (the pockets' far sections) to z = width (their mouths) */
  if (!rc) rc = loft(bfar, any_cut ? bxy : NULL, bst, br, 0.0, width, &tm, err);
  /* each dog a closed solid standing on the face z = width (shells that
   * touch the body's face: the volumes add; a CAD import unites them) */
  for (size_t d = 0; !rc && d < ndogs; ++d) {
    size_t r = dog_at[d], ds[2] = {0, starts[r + 1] - starts[r]};
    const double *root = xy + 2 * starts[r], *tip = far + 2 * starts[r];
    int cut = memcmp(root, tip, 2 * ds[1] * sizeof *xy) != 0;
    if (faces & 1) rc = loft(root, cut ? tip : NULL, ds, 1, width, width + dog_height, &tm, err);
    if (!rc && (faces & 2)) /* and on the face z = 0, the tip below */
      rc = loft(tip, cut ? root : NULL, ds, 1, -dog_height, 0.0, &tm, err);
  }
  if (!rc) rc = cad_trimesh_write(path, format, &tm, st, err);
  cad_trimesh_free(&tm);
  free(bxy);
  free(xy);
  free(far);
  return rc;
}
