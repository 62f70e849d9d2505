/* test_cad_out.c — the shop files, each read back by something we did not
 * write: the DXF by python3-ezdxf (tests/check_dxf.py, which also measures
 * the distance from an independently computed exact profile), the STL by
 * assimp's importer (closed, oriented, volume = area × width), the SVG by
 * Python's XML parser.
 * SPDX-License-Identifier: GPL-3.0-or-later */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <assimp/cimport.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <gsl/gsl_errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

#include "cad_out.h"
#include "geartooth.h"
#include "test_util.h"

#define DEG (M_PI / 180.0)

typedef struct {
  const char *name;
  double a, x1, alpha, ha, hf, rho;
  int z1, z2;
  geartooth_body_params body[2];
} gear_case;

static const gear_case CASES[] = {
    {"stock first pair, pockets in the wheel", 62.5e-3, 0.2011, 20, 1.0, 1.25, 0.38, 14, 36,
     {{20e-3, 0, 0, 0, 4e-3, 4e-3, GEARTOOTH_BODY_NONE, 0, 0, 4e-3, 0, 0, 0, 0},
      {20e-3, 0, 0, 0, 4e-3, 4e-3, GEARTOOTH_BODY_POCKETS, 5, 36 * DEG, 4e-3, 0, 0, -1, 0}}},
    {"25 degrees, short rack, spline bore, dogs", 62.5e-3, 0.35, 25, 0.9, 1.2, 0.25, 17, 32,
     {{16e-3, 6, 20e-3, 4e-3, 3e-3, 4e-3, GEARTOOTH_BODY_NONE, 0, 0, 4e-3, 0, 0, 0, 0},
      {22e-3, 8, 26e-3, 4e-3, 4e-3, 4e-3, GEARTOOTH_BODY_DOGS, 4, 30 * DEG, 4e-3, 0, 0, 1, 0}}},
    {"negative pinion shift, fillets meeting in the space", 60e-3, -0.1, 20, 1.0, 1.4, 0.39, 30,
     31, {{20e-3, 0, 0, 0, 4e-3, 4e-3, GEARTOOTH_BODY_NONE, 0, 0, 4e-3, 0, 0, 0, 0},
          {20e-3, 0, 0, 0, 4e-3, 4e-3, GEARTOOTH_BODY_POCKETS, 6, 30 * DEG, 4e-3, 0, 0, -1, 0}}},
};

/* this program's scratch folder (test_util.h), for the files it writes */
static const char *scratch(void) {
  const char *d = test_own_dir("cad_out");
  assert_non_null(d);
  return d;
}

static int run(const char *cmd, char *out, size_t len) {
  FILE *p = popen(cmd, "r");
  if (!p) return -1;
  size_t n = fread(out, 1, len - 1, p);
  out[n] = 0;
  int st = pclose(p);
  return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

static void make_case(const gear_case *c, geartooth_pair *p, geartooth_outline o[2]) {
  geartooth_rack rk = {c->alpha * DEG, c->ha, c->hf, c->rho};
  double m = 2 * c->a / (c->z1 + c->z2);
  geartooth_limits lim = {0.2 * m, 1.1, 0.05 * m, 0.125e-3, 0.03e-3};
  dogbox_error err;
  if (geartooth_free_module(c->a, c->z1, c->z2, c->x1, &rk, &lim, p, &err) != 0)
    fail_msg("%s: %s", c->name, err.msg);
  for (int i = 0; i < 2; ++i)
    if (geartooth_outline_make(p, i, &c->body[i], &o[i], &err) != 0)
      fail_msg("%s, gear %d: %s", c->name, i + 1, err.msg);
}

static void dxf_read_back_by_ezdxf_within_tolerance(void **state) {
  (void)state;
  const double tols_um[] = {1.0, 0.2};
  for (size_t k = 0; k < sizeof CASES / sizeof *CASES; ++k) {
    geartooth_pair p;
    geartooth_outline o[2];
    make_case(&CASES[k], &p, o);
    for (int i = 0; i < 2; ++i)
      for (int t = 0; t < 2; ++t) {
        char path[640], cmd[1600], out[4096];
        snprintf(path, sizeof path, "%s/%zu-%d.dxf", scratch(), k, i);
        cad_fit_stats st;
        dogbox_error ce;
        assert_int_equal(cad_dxf_write(path, &o[i], tols_um[t] * 1e-6, &st, &ce), 0);
        assert_true(st.max_deviation <= tols_um[t] * 1e-6);
        int pockets = CASES[k].body[i].feature == GEARTOOTH_BODY_POCKETS ? CASES[k].body[i].feature_count : 0;
        snprintf(cmd, sizeof cmd,
                 "/usr/bin/python3 %s/tests/check_dxf.py %s --m %.17g --z %d --x %.17g --alpha %.17g "
                 "--rack %.17g,%.17g,%.17g --da %.17g --df %.17g --tol %g --pockets %d",
                 DOGBOX_SOURCE_DIR, path, p.p.m * 1e3, p.g[i].z, p.g[i].x, CASES[k].alpha,
                 CASES[k].ha, CASES[k].hf, CASES[k].rho, p.g[i].da * 1e3, p.g[i].df * 1e3,
                 tols_um[t], pockets);
        int rc = run(cmd, out, sizeof out);
        if (rc != 0) fail_msg("%s, gear %d, tol %g um: %s", CASES[k].name, i + 1, tols_um[t], out);
        double dev = -1;
        const char *d = strstr(out, "\"max_deviation_um\": ");
        assert_non_null(d);
        sscanf(d + 20, "%lf", &dev);
        assert_true(dev >= 0 && dev <= tols_um[t]);
        if (CASES[k].body[i].feature == GEARTOOTH_BODY_DOGS) assert_non_null(strstr(out, "\"DOGS\": 4"));
        unlink(path);
      }
    geartooth_outline_free(&o[0]);
    geartooth_outline_free(&o[1]);
  }
}

static int cmp(const void *x, const void *y) {
  unsigned long long a = *(const unsigned long long *)x, b = *(const unsigned long long *)y;
  return (a > b) - (a < b);
}

typedef struct {
  float x, y, z;
  unsigned i;
} posv;

static int cmp_pos(const void *p, const void *q) {
  const posv *a = p, *b = q;
  if (a->x != b->x) return a->x < b->x ? -1 : 1;
  if (a->y != b->y) return a->y < b->y ? -1 : 1;
  if (a->z != b->z) return a->z < b->z ? -1 : 1;
  return 0;
}

/* Welds vertices at exactly the same position (assimp's join also compares
 * the per-face STL normals, so it keeps corners apart), then checks that
 * every directed edge appears once and its reverse once: closed, manifold
 * and consistently oriented. */
static int closed_and_oriented(const struct aiMesh *me) {
  unsigned nv = me->mNumVertices;
  posv *pv = malloc(nv * sizeof *pv);
  unsigned *id = malloc(nv * sizeof *id);
  for (unsigned k = 0; k < nv; ++k)
    pv[k] = (posv){me->mVertices[k].x, me->mVertices[k].y, me->mVertices[k].z, k};
  qsort(pv, nv, sizeof *pv, cmp_pos);
  unsigned cur = 0;
  for (unsigned k = 0; k < nv; ++k) {
    if (k > 0 && cmp_pos(&pv[k], &pv[k - 1]) != 0) ++cur;
    id[pv[k].i] = cur;
  }
  size_t nf = me->mNumFaces, ne = 3 * nf;
  unsigned long long *e = malloc(ne * sizeof *e);
  int ok = 1;
  for (size_t f = 0; f < nf; ++f)
    for (int j = 0; j < 3; ++j) {
      unsigned a = id[me->mFaces[f].mIndices[j]], b = id[me->mFaces[f].mIndices[(j + 1) % 3]];
      if (a == b) ok = 0; /* degenerate */
      e[3 * f + j] = ((unsigned long long)a << 32) | b;
    }
  qsort(e, ne, sizeof *e, cmp);
  for (size_t k = 0; k < ne && ok; ++k) {
    if (k + 1 < ne && e[k] == e[k + 1]) ok = 0; /* the same directed edge twice */
    unsigned long long r = ((e[k] & 0xffffffffULL) << 32) | (e[k] >> 32);
    if (!bsearch(&r, e, ne, sizeof *e, cmp)) ok = 0;
  }
  free(e), free(id), free(pv);
  return ok;
}

static double volume(const struct aiMesh *me) {
  double v = 0;
  for (unsigned f = 0; f < me->mNumFaces; ++f) {
    const struct aiVector3D *a = &me->mVertices[me->mFaces[f].mIndices[0]];
    const struct aiVector3D *b = &me->mVertices[me->mFaces[f].mIndices[1]];
    const struct aiVector3D *c = &me->mVertices[me->mFaces[f].mIndices[2]];
    v += (a->x * ((double)b->y * c->z - (double)b->z * c->y) -
          a->y * ((double)b->x * c->z - (double)b->z * c->x) +
          a->z * ((double)b->x * c->y - (double)b->y * c->x)) / 6.0;
  }
  return v;
}

static void stl_reimported_closed_with_the_right_volume(void **state) {
  (void)state;
  const char *formats[] = {"stlb", "stl", "obj", "ply"};
  const char *ext[] = {"stl", "stl", "obj", "ply"};
  for (size_t k = 0; k < sizeof CASES / sizeof *CASES; ++k) {
    geartooth_pair p;
    geartooth_outline o[2];
    make_case(&CASES[k], &p, o);
    for (int i = 0; i < 2; ++i)
      for (size_t f = 0; f < 4; ++f) {
        if (f > 0 && (k > 0 || i > 0)) continue; /* every format once, STL for all */
        char path[640];
        snprintf(path, sizeof path, "%s/%zu-%d.%s", scratch(), k, i, ext[f]);
        cad_mesh_stats ms;
        dogbox_error ce;
        double w = 11e-3, tol = 1e-6;
        if (cad_mesh_write(path, formats[f], &o[i], w, tol, &ms, &ce) != 0) fail_msg("%s", ce.msg);
        const struct aiScene *sc = aiImportFile(path, 0);
        if (!sc) fail_msg("assimp cannot read %s: %s", path, aiGetErrorString());
        assert_true(sc->mNumMeshes == 1);
        const struct aiMesh *me = sc->mMeshes[0];
        assert_int_equal(me->mNumFaces, ms.triangles);
        if (!closed_and_oriented(me)) fail_msg("%s (%s) is not closed and consistently oriented", CASES[k].name, formats[f]);
        double V = volume(me) * 1e-9; /* mm³ → m³ */
        /* float coordinates: ~1e-7 relative; polygon vs exact area: the
         * chordal error over the perimeter, < 1e-4 of the area here */
        assert_true(fabs(V - ms.volume) < 1e-5 * ms.volume);
        double exact = o[i].area * w;
        if (!(fabs(V - exact) < 2e-4 * exact)) fail_msg("volume %.9g m³, exact %.9g m³", V, exact);
        aiReleaseImport(sc);
        unlink(path);
      }
    geartooth_outline_free(&o[0]);
    geartooth_outline_free(&o[1]);
  }
  /* a dog gear's STL has its dogs: 4 dogs of 30° standing 4 mm proud of the
   * face; the volume read back is the body's plus dog height × the dogs'
   * area (their polygons' shoelace area, the same 2e-4 as above) */
  {
    geartooth_pair p;
    geartooth_outline o[2];
    make_case(&CASES[1], &p, o);
    double w = 11e-3, h = 4e-3, tol = 1e-6, dog_area = 0;
    int dogs = 0;
    for (size_t c = 0; c < o[1].n; ++c) {
      if (strcmp(o[1].contour[c].layer, "DOGS") != 0) continue;
      static double xy[2 * 200000];
      long m = geartooth_contour_polyline(&o[1].contour[c], tol, xy, 200000);
      assert_true(m > 3);
      double a = 0;
      for (long i = 0; i < m; ++i) {
        long j = (i + 1) % m;
        a += xy[2 * i] * xy[2 * j + 1] - xy[2 * j] * xy[2 * i + 1];
      }
      dog_area += 0.5 * a, ++dogs;
    }
    assert_int_equal(dogs, 4);
    assert_true(dog_area > 0); /* counter-clockwise: material */
    char path[80];
    snprintf(path, sizeof path, "/tmp/dogbox-cad-dogs-%d.stl", (int)getpid());
    cad_mesh_stats ms;
    dogbox_error ce;
    if (cad_mesh_write_dogs(path, "stlb", &o[1], w, h, 0, tol, &ms, &ce) != 0) fail_msg("%s", ce.msg);
    const struct aiScene *sc = aiImportFile(path, 0);
    if (!sc) fail_msg("assimp cannot read %s: %s", path, aiGetErrorString());
    const struct aiMesh *me = sc->mMeshes[0];
    if (!closed_and_oriented(me)) fail_msg("the dog gear's STL is not closed and oriented");
    double V = volume(me) * 1e-9, exact = o[1].area * w + dog_area * h;
    if (!(fabs(V - exact) < 2e-4 * exact))
      fail_msg("dog gear volume %.9g m³, body + dogs %.9g m³", V, exact);
    assert_true(V - o[1].area * w > 0.99 * dog_area * h);
    aiReleaseImport(sc);
    unlink(path);
    geartooth_outline_free(&o[0]);
    geartooth_outline_free(&o[1]);
  }
  cad_mesh_stats ms;
  dogbox_error ce;
  geartooth_pair p;
  geartooth_outline o[2];
  make_case(&CASES[0], &p, o);
  char never[3][640];
  snprintf(never[0], sizeof never[0], "%s/never.stl", scratch());
  snprintf(never[1], sizeof never[1], "%s/never.xyz", scratch());
  snprintf(never[2], sizeof never[2], "%s/never.xyz.tmp", scratch());
  assert_int_equal(cad_mesh_write(never[0], "stlb", &o[0], -1e-3, 1e-6, &ms, &ce), DOGBOX_BAD_INPUT);
  assert_non_null(strstr(ce.msg, "face width must be > 0"));
  assert_int_equal(access(never[0], F_OK), -1);
  assert_int_equal(cad_mesh_write(never[1], "no-such-format", &o[0], 1e-3, 1e-6, &ms, &ce), DOGBOX_IO);
  assert_non_null(strstr(ce.msg, "assimp could not export"));
  assert_int_equal(access(never[1], F_OK), -1);
  assert_int_equal(access(never[2], F_OK), -1);
  geartooth_outline_free(&o[0]);
  geartooth_outline_free(&o[1]);
}

/* Every case's gears and a dog ring as STEP solids (cad_body_step): each is
 * one solid that BRepCheck_Analyzer accepts, written and read back
 * (cad_step_read_info), its volume the exact outline area × width plus the
 * dogs' exact area × their height (the arc fit is within 1 µm: < 1e-4 of
 * the volume here). The ring's STL (dogs on both faces, or one) holds the
 * same volume (to the 1 µm polygon, 2e-4). tests/check_shop_files.py reads
 * the design's files with a reader that does not link libdogbox. */
/* Writes gear `o` as a STEP solid (dog_faces, back-cut hook), reads it back
 * and requires one valid solid within 1e-4 of the exact volume. */
/* The file names its product as asked, with no transfer counter appended
 * (OpenCASCADE's is process-wide: the same gear gave another name per run). */
static void step_names_its_product(const char *path, const char *product) {
  FILE *f = fopen(path, "rb");
  if (!f) fail_msg("cannot read %s", path);
  char line[512], want[256];
  snprintf(want, sizeof want, "PRODUCT('%s','%s',", product, product);
  int found = 0, products = 0;
  while (fgets(line, sizeof line, f)) {
    if (strstr(line, "= PRODUCT(")) ++products;
    if (strstr(line, want)) ++found;
  }
  fclose(f);
  if (products != 1 || found != 1)
    fail_msg("%s: %d PRODUCT entities, %d named exactly '%s'", path, products, found, product);
}

static void step_one_valid_solid(const char *path, const geartooth_outline *o, double w, double h,
                                 int faces, double hook, double tol, double exact,
                                 const char *name, int gear, const char *what) {
  cad_step_info made, back;
  dogbox_error ce;
  if (cad_body_step(path, "test gear", o, w, h, faces, hook, tol, &made, &ce) != 0)
    fail_msg("%s gear %d, %s: %s", name, gear, what, ce.msg);
  if (cad_step_read_info(path, &back, &ce) != 0) fail_msg("%s", ce.msg);
  step_names_its_product(path, "test gear");
  assert_int_equal(back.solids, 1);
  assert_true(back.valid);
  if (!(fabs(back.volume - exact) < 1e-4 * exact))
    fail_msg("%s gear %d, %s: STEP %.9g m³, exact %.9g m³", name, gear, what, back.volume, exact);
}

static void step_solids_with_the_outline_volume(void **state) {
  (void)state;
  const double w = 11e-3, h = 4e-3, tol = 1e-6;
  char path[96];
  dogbox_error ce;
  for (size_t k = 0; k < sizeof CASES / sizeof *CASES; ++k) {
    geartooth_pair p;
    geartooth_outline o[2];
    make_case(&CASES[k], &p, o);
    for (int i = 0; i < 2; ++i) {
      snprintf(path, sizeof path, "/tmp/dogbox-cad-step-%d-%zu-%d.step", (int)getpid(), k, i);
      cad_step_info made, back;
      if (cad_body_step(path, "test gear", &o[i], w, h, 1, 0, tol, &made, &ce) != 0)
        fail_msg("%s gear %d: %s", CASES[k].name, i + 1, ce.msg);
      if (cad_step_read_info(path, &back, &ce) != 0) fail_msg("%s", ce.msg);
      assert_int_equal(back.solids, 1);
      assert_true(back.valid);
      double exact = o[i].area * w + o[i].dogs_area * h;
      if (!(fabs(back.volume - exact) < 1e-4 * exact))
        fail_msg("%s gear %d: STEP %.9g m³, exact %.9g m³", CASES[k].name, i + 1, back.volume, exact);
      assert_true(fabs(made.volume - back.volume) < 1e-6 * exact);
      /* the same gear with its drive flanks back-cut by 8°: dogs wider at the
       * tip, pockets tapered through the width; the STEP and the STL both
       * hold the ruled solid's exact volume */
      if (CASES[k].body[i].feature != GEARTOOTH_BODY_NONE) {
        double hook = 8 * DEG, ex = geartooth_outline_volume(&o[i], w, h, 1, tan(hook));
        step_one_valid_solid(path, &o[i], w, h, 1, hook, tol, ex, CASES[k].name, i + 1, "back-cut");
        assert_true(fabs(ex - exact) > 1e-3 * exact); /* the back-cut is there */
        char sp[128];
        snprintf(sp, sizeof sp, "%s.stl", path);
        cad_mesh_stats ms;
        if (cad_mesh_write_dogs(sp, "stlb", &o[i], w, h, hook, tol, &ms, &ce) != 0) fail_msg("%s", ce.msg);
        if (!(fabs(ms.volume - ex) < 2e-4 * ex))
          fail_msg("%s gear %d back-cut: STL %.9g m³, exact %.9g m³", CASES[k].name, i + 1, ms.volume, ex);
        unlink(sp);
        /* a sliding gear that engages gears on both sides: the same dogs on
         * z = 0 too, back-cut from that face (one solid; the second face
         * adds exactly the first face's dogs) */
        if (CASES[k].body[i].feature == GEARTOOTH_BODY_DOGS) {
          double ex3 = geartooth_outline_volume(&o[i], w, h, 3, tan(hook));
          assert_true(fabs((ex3 - ex) - (ex - o[i].area * w)) < 1e-12 * ex3);
          step_one_valid_solid(path, &o[i], w, h, 3, hook, tol, ex3, CASES[k].name, i + 1,
                               "dogs on both faces");
          if (cad_mesh_write_dog_faces(sp, "stlb", &o[i], w, h, 3, hook, tol, &ms, &ce) != 0)
            fail_msg("%s", ce.msg);
          const struct aiScene *sc = aiImportFile(sp, 0);
          if (!sc) fail_msg("assimp cannot read %s", sp);
          if (!closed_and_oriented(sc->mMeshes[0]))
            fail_msg("%s gear %d, dogs on both faces: the STL is not closed and oriented",
                     CASES[k].name, i + 1);
          aiReleaseImport(sc);
          if (!(fabs(ms.volume - ex3) < 2e-4 * ex3))
            fail_msg("%s gear %d, dogs on both faces: STL %.9g m³, exact %.9g m³", CASES[k].name,
                     i + 1, ms.volume, ex3);
          unlink(sp);
        }
      }
      assert_true((o[i].dogs_area > 0) == (CASES[k].body[i].feature == GEARTOOTH_BODY_DOGS));
      unlink(path);
    }
    geartooth_outline_free(&o[0]);
    geartooth_outline_free(&o[1]);
  }
  /* a ring of 35 mm radius on a 6-spline shaft, 5 dogs of 36° in r 22..31 mm */
  geartooth_body_params rb = {20e-3, 6, 24e-3, 5e-3, 4e-3, 4e-3, GEARTOOTH_BODY_DOGS, 5, 36 * DEG,
                              3e-3, 22e-3, 31e-3, 1, 0};
  geartooth_outline ring;
  if (geartooth_ring_outline_make(35e-3, &rb, &ring, &ce) != 0) fail_msg("%s", ce.msg);
  /* the dogs' area: 5 rounded sectors, less than the plain sectors */
  double sector = 5 * 0.5 * 36 * DEG * (31e-3 * 31e-3 - 22e-3 * 22e-3);
  assert_true(ring.dogs_area < sector && ring.dogs_area > 0.9 * sector);
  /* prisms (hook 0) and back-cut dogs (10°: the ruled solid of
   * geartooth_outline_volume, its exact volume) */
  for (int cut = 0; cut < 2; ++cut)
  for (int faces = 1; faces <= 3; ++faces) {
    int nf = (faces & 1) + (faces >> 1);
    double hook = cut ? 10 * DEG : 0;
    double exact = cut ? geartooth_outline_volume(&ring, w, h, faces, tan(hook))
                       : ring.area * w + nf * ring.dogs_area * h;
    if (cut) assert_true(exact > ring.area * w + nf * ring.dogs_area * h * 1.01); /* wider at the tips */
    cad_step_info made, back;
    snprintf(path, sizeof path, "/tmp/dogbox-cad-ring-%d-%d.step", (int)getpid(), faces);
    if (cad_body_step(path, "test ring", &ring, w, h, faces, hook, tol, &made, &ce) != 0) fail_msg("%s", ce.msg);
    if (cad_step_read_info(path, &back, &ce) != 0) fail_msg("%s", ce.msg);
    assert_int_equal(back.solids, 1);
    assert_true(back.valid);
    if (!(fabs(back.volume - exact) < 1e-4 * exact))
      fail_msg("ring faces %d: STEP %.9g m³, exact %.9g m³", faces, back.volume, exact);
    unlink(path);
    snprintf(path, sizeof path, "/tmp/dogbox-cad-ring-%d-%d.stl", (int)getpid(), faces);
    cad_mesh_stats ms;
    if (cad_mesh_write_dog_faces(path, "stlb", &ring, w, h, faces, hook, tol, &ms, &ce) != 0) fail_msg("%s", ce.msg);
    const struct aiScene *sc = aiImportFile(path, 0);
    if (!sc) fail_msg("assimp cannot read %s", path);
    const struct aiMesh *me = sc->mMeshes[0];
    if (!closed_and_oriented(me)) fail_msg("the ring's STL is not closed and oriented");
    double V = volume(me) * 1e-9;
    if (!(fabs(V - exact) < 2e-4 * exact)) fail_msg("ring STL %.9g m³, exact %.9g m³", V, exact);
    aiReleaseImport(sc);
    unlink(path);
  }
  /* dogs that do not fit the ring are refused */
  rb.feature_r_out = 34e-3;
  geartooth_outline bad;
  assert_int_equal(geartooth_ring_outline_make(35e-3, &rb, &bad, &ce), DOGBOX_BAD_INPUT);
  assert_non_null(strstr(ce.msg, "do not fit"));
  geartooth_outline_free(&ring);
}

static void svg_is_well_formed(void **state) {
  (void)state;
  geartooth_pair p;
  geartooth_outline o[2];
  make_case(&CASES[0], &p, o);
  char path[640], cmd[1200], out[256];
  snprintf(path, sizeof path, "%s/pair.svg", scratch());
  dogbox_error ce;
  assert_int_equal(cad_svg_pair(path, &p, &o[0], &o[1], &ce), 0);
  snprintf(cmd, sizeof cmd,
           "/usr/bin/python3 -c \"import xml.etree.ElementTree as E; r=E.parse('%s').getroot(); "
           "print(sum(1 for e in r.iter() if e.tag.endswith('path')))\"", path);
  assert_int_equal(run(cmd, out, sizeof out), 0);
  assert_true(atoi(out) >= 3); /* two gears and the line of centres */
  unlink(path);
  geartooth_outline_free(&o[0]);
  geartooth_outline_free(&o[1]);
}

int main(void) {
  dogbox_ctx_init(NULL); /* turns GSL's abort handler off */
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(dxf_read_back_by_ezdxf_within_tolerance),
      cmocka_unit_test(stl_reimported_closed_with_the_right_volume),
      cmocka_unit_test(step_solids_with_the_outline_volume),
      cmocka_unit_test(svg_is_well_formed),
  };
  int rc = cmocka_run_group_tests(tests, NULL, NULL);
  if (rc == 0 && test_own_dir("cad_out")) test_rm_rf(test_own_dir("cad_out"));
  return rc;
}
