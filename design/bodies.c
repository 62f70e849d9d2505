/* bodies.c — the finite-element check of the gear bodies (thesis §7.4): the
 * torque each gear carries at the engine's largest torque, the material's
 * E, ν and yield strength, the model of fea.h; see design_parts.h.
 * SPDX-License-Identifier: GPL-3.0-or-later */
#include <math.h>
#include <omp.h>
#include <stdatomic.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "internal.h"
#include "parallel.h"

static void design_body_free_parts(design_body_model *g);

/* One more load case of a body solved into (m, r): the body's times become
 * every solve's (the report's solve column, results.json), and the body keeps
 * the model and result of the worse case, freeing the other. Returns 1 when
 * case k is now the body's worst. */
static int keep_the_worse_case(design_body_model *g, fea_gear_model *m, fea_result *r, int k) {
  m->mesh_s += g->model.mesh_s, g->model.mesh_s = m->mesh_s;
  r->assemble_s += g->result.assemble_s, g->result.assemble_s = r->assemble_s;
  r->solve_s += g->result.solve_s, g->result.solve_s = r->solve_s;
  if (r->max_von_mises > g->cases[g->worst_case].max_von_mises) {
    fea_result_free(&g->result), fea_gear_model_free(&g->model);
    g->result = *r, g->model = *m, g->worst_case = k;
    return 1;
  }
  fea_result_free(r), fea_gear_model_free(m);
  return 0;
}

/* the body's figures from its solved model, and its last step */
static dogbox_status body_done_solving(dogbox_ctx *ctx, design_body_model *g, double t0) {
  g->body_max = fea_gear_body_max(&g->model, &g->result, NULL);
  g->safety_factor = g->yield / g->result.max_von_mises;
  g->have = 1;
  dogbox_progress(ctx, "body", 2, 2, "%zu dofs, %.0f MPa, %.2f s", g->result.dofs,
                  g->result.max_von_mises / 1e6, design_now() - t0);
  return DOGBOX_OK;
}

dogbox_status design_body(dogbox_ctx *ctx, const design_car *car, const design_pair *sp,
                          const design_material *material, int pair, int gear,
                          design_body_model *g) {
  memset(g, 0, sizeof *g);
  dogbox_error *err = &ctx->error;
  if (pair < 0 || gear < 0 || gear > 1)
    return dogbox_fail(err, DOGBOX_BAD_INPUT, "gear %d of pair %d does not exist", gear + 1,
                       pair + 1);
  g->pair = pair, g->gear = gear;
  double Tp, wp;
  dogbox_status st = design_max_load(car, &Tp, &wp, err);
  if (st) return st;
  const geartooth_pair *p = &sp->pair;
  g->torque = gear == 0 ? Tp : Tp * p->g[1].z / p->g[0].z;
  /* a gear with pockets or dogs is engaged through them (it turns freely on
   * its shaft); the others are fixed to the shaft and take the torque at the
   * bore */
  int feature = pair < (int)car->gears.n_pairs ? car->gears.pairs[pair].body[gear]
                                               : GEARTOOTH_BODY_NONE;
  g->drive = feature == GEARTOOTH_BODY_POCKETS ? FEA_DRIVE_POCKETS
             : feature == GEARTOOTH_BODY_DOGS  ? FEA_DRIVE_DOGS
                                               : FEA_DRIVE_BORE;
  /* A sliding gear's dogs carry the torque of the gear they engage, not its
   * own pair's (in first gear the slider next to gear 1 on the output shaft
   * carries gear 1's wheel torque), and they hand it to the spline: its own
   * teeth idle then, their mate turning freely on the other shaft (no mesh
   * force, no bearing reaction; fea.h teeth_idle). Each engagement is a load
   * case: its torque on the dogs of the face towards that gear. The model
   * holds the dogs of one face, loaded; the engagement through the other
   * face of a gear with dogs on both (design_dog_faces) is its mirror image
   * z → width − z, which maps the bore's shear and the dogs' tangential
   * pressure onto themselves (the back-cut's pull onto its mirror). So one
   * solve at the largest engagement torque gives every engagement, the
   * model being linear: σ_e = σ · T_e / T_max. When its own pair's ratio is
   * selected (a slider on the other shaft engages its mate), its teeth carry
   * its pair's torque into the spline while its dogs idle: a second solve,
   * FEA_DRIVE_BORE at that torque on the same body, dogs meshed unloaded. */
  g->engaged = 0;
  double T_own = g->torque, T_eng = 0;
  int own_selected = 0;
  for (size_t s = 0; g->drive == FEA_DRIVE_DOGS && s < car->shiftdrum.n_sliders; ++s) {
    const design_drum_slider *sl = &car->shiftdrum.sliders[s];
    if (sl->shaft != gear)
      for (size_t e = 0; e < sl->engages_len; ++e) own_selected |= sl->engages[e] == pair + 1;
    if (sl->ring || sl->gear != pair + 1 || sl->shaft != gear) continue;
    for (size_t e = 0; e < sl->engages_len && g->n_cases < 2; ++e) {
      int t = sl->engages[e] - 1;
      if (t < 0 || (size_t)t >= car->gears.n_pairs) continue;
      const int *zt = car->gears.pairs[t].teeth;
      double Tt = gear == 0 ? Tp : Tp * zt[1] / zt[0];
      design_engagement_case *c = &g->cases[g->n_cases++];
      c->gear = t + 1, c->torque = Tt, c->face = 0, c->own = 0;
      for (int f = 1; f <= 2 && !c->face; ++f) {
        int right;
        if (design_dog_face_gear(car, pair, gear, f, &right) == t + 1) c->face = f;
      }
      if (!g->engaged || Tt > T_eng) T_eng = Tt, g->engaged = t + 1;
    }
  }
  int n_eng = g->n_cases;
  if (n_eng && own_selected) {
    design_engagement_case *c = &g->cases[g->n_cases++];
    c->gear = pair + 1, c->torque = T_own, c->face = 0, c->own = 1;
  }
  if (n_eng) g->torque = T_eng;
  const strength_material *mat = &material->mat;
  snprintf(g->material, sizeof g->material, "%s", mat->name);
  g->yield = mat->yield;
  g->elastic.E = mat->E, g->elastic.nu = mat->nu;
  fea_gear_params fp = {sp->face_width, car->fea.mesh_size, car->fea.root_size, car->fea.layers,
                        car->fea.quadratic ? FEA_TET10 : FEA_TET4, g->torque, g->drive,
                        {mat->E, mat->nu}, car->gear_body.dog_height, car->gear_body.dog_backcut,
                        n_eng > 0, 0};
  /* the context's threads (0: OpenMP's default, OMP_NUM_THREADS or one per
   * core); the answer is the same for any count (fea.h) */
  fea_solve_options so = {car->fea.solver_pcg ? FEA_SOLVER_PCG : FEA_SOLVER_DIRECT, 1e-10, 500,
                          ctx->threads};
  /* the steps of the model through the context ("body", 0..2 of 2) */
  dogbox_progress(ctx, "body", 0, 2, "gear body: pair %d gear %d (z %d), meshing", pair + 1,
                  gear + 1, p->g[gear].z);
  double t0 = design_now();
  st = fea_gear_model_build(p, gear, &sp->outline[gear], &fp, &g->model, err);
  if (!st) {
    dogbox_progress(ctx, "body", 1, 2, "gear body: pair %d gear %d, %zu nodes: assembling and "
                    "solving", pair + 1, gear + 1, g->model.mesh.n_nodes);
    st = fea_solve_with(&g->model.mesh, &fp.material, &g->model.loads, &so, &g->result, err);
  }
  if (st) {
    fea_gear_model_free(&g->model);
    return dogbox_error_within(err, "gear %d of pair %d", gear + 1, pair + 1);
  }
  for (int c = 0; c < n_eng; ++c) /* linear: each engagement scales the solved one */
    g->cases[c].max_von_mises = g->result.max_von_mises * g->cases[c].torque / g->torque;
  g->worst_case = 0;
  for (int c = 1; c < n_eng; ++c)
    if (g->cases[c].max_von_mises > g->cases[g->worst_case].max_von_mises) g->worst_case = c;
  if (g->n_cases > n_eng) { /* the own pair's case: teeth loaded, reacted on the spline */
    fea_gear_model own;
    fea_result ro;
    fp.torque = T_own, fp.drive = FEA_DRIVE_BORE, fp.teeth_idle = 0, fp.idle_dogs = 1;
    dogbox_progress(ctx, "body", 1, 2, "gear body: pair %d gear %d, its own pair's case",
                    pair + 1, gear + 1);
    st = fea_gear_model_build(p, gear, &sp->outline[gear], &fp, &own, err);
    if (!st) {
      st = fea_solve_with(&own.mesh, &fp.material, &own.loads, &so, &ro, err);
      if (st) fea_gear_model_free(&own);
    }
    if (st) {
      design_body_free_parts(g);
      return dogbox_error_within(err, "gear %d of pair %d, its own pair's case", gear + 1,
                                 pair + 1);
    }
    g->cases[n_eng].max_von_mises = ro.max_von_mises;
    if (keep_the_worse_case(g, &own, &ro, n_eng)) g->torque = T_own;
  }
  return body_done_solving(ctx, g, t0);
}

dogbox_status design_ring_body(dogbox_ctx *ctx, const design_car *car,
                               const design_pairs_result *pairs,
                               const design_arrangement_result *a, const design_material *material,
                               size_t s, design_body_model *g) {
  memset(g, 0, sizeof *g);
  dogbox_error *err = &ctx->error;
  if (s >= a->n_sliders || !a->sliders[s].ring)
    return dogbox_fail(err, DOGBOX_BAD_INPUT, "slider %zu is not a dog ring", s + 1);
  const design_drum_slider *sl = &a->sliders[s];
  g->pair = g->gear = -1, g->slider = (int)s + 1, g->drive = FEA_DRIVE_DOGS;
  design_ring_name(sl, g->ring, sizeof g->ring);
  double Tp, wp;
  dogbox_status st = design_max_load(car, &Tp, &wp, err);
  if (st) return st;
  /* each gear it engages: that gear's torque (on the ring's shaft, as the
   * dogs' pressure check takes it, verdicts.c), on the face towards it */
  int worst = -1;
  for (size_t e = 0; e < sl->engages_len && g->n_cases < DESIGN_MAX_BODY_CASES; ++e) {
    int t = sl->engages[e] - 1;
    if (t < 0 || (size_t)t >= pairs->n) continue;
    const geartooth_pair *p = &pairs->pair[t].pair;
    design_engagement_case *c = &g->cases[g->n_cases];
    c->gear = t + 1, c->own = 0;
    c->torque = sl->shaft == 0 ? Tp : Tp * p->g[1].z / p->g[0].z;
    c->face = sl->engages[e] == sl->between[0] ? 2 : sl->engages[e] == sl->between[1] ? 1 : 0;
    if (!c->face) continue;
    if (worst < 0 || c->torque > g->cases[worst].torque) worst = g->n_cases;
    ++g->n_cases;
  }
  if (worst < 0)
    return dogbox_fail(err, DOGBOX_BAD_INPUT, "%s engages no gear beside it", g->ring);
  g->worst_case = worst, g->torque = g->cases[worst].torque, g->engaged = g->cases[worst].gear;
  const strength_material *mat = &material->mat;
  snprintf(g->material, sizeof g->material, "%s", mat->name);
  g->yield = mat->yield;
  g->elastic.E = mat->E, g->elastic.nu = mat->nu;
  geartooth_outline o;
  if ((st = design_ring_outline(car, a, s, &o, err))) return dogbox_error_within(err, "%s", g->ring);
  /* element layers as thick as the thinnest gear body's (fea.layers through
   * its face width), not fea.layers through the ring's own few mm: the
   * design's FE stage stays within a few seconds of its gears' (issue 17;
   * bench_ring: 4 layers through the default car's 6 mm ring cost 3.9 s CPU
   * and give 475 MPa, its 3 layers 2.4 s and 459 MPa, a fine mesh 492 MPa) */
  double w_min = 0;
  for (size_t k = 0; k < pairs->n; ++k)
    if (!pairs->pair[k].stock && (w_min == 0 || pairs->pair[k].face_width < w_min))
      w_min = pairs->pair[k].face_width;
  int layers = car->fea.layers;
  if (w_min > 0) layers = (int)ceil(car->fea.layers * car->shiftdrum.ring_width / w_min - 1e-9);
  if (layers < 1) layers = 1;
  fea_ring_params rp = {car->shiftdrum.ring_width, car->fea.mesh_size, car->fea.root_size,
                        layers, car->fea.quadratic ? FEA_TET10 : FEA_TET4, g->torque,
                        {mat->E, mat->nu}, car->gear_body.dog_height, car->gear_body.dog_backcut,
                        g->cases[worst].face};
  fea_solve_options so = {car->fea.solver_pcg ? FEA_SOLVER_PCG : FEA_SOLVER_DIRECT, 1e-10, 500,
                          ctx->threads};
  dogbox_progress(ctx, "body", 0, 2, "dog ring %s: meshing", g->ring);
  double t0 = design_now();
  st = fea_ring_model_build(&o, &rp, &g->model, err);
  if (!st) {
    dogbox_progress(ctx, "body", 1, 2, "dog ring %s, %zu nodes: assembling and solving", g->ring,
                    g->model.mesh.n_nodes);
    st = fea_solve_with(&g->model.mesh, &rp.material, &g->model.loads, &so, &g->result, err);
    if (st) fea_gear_model_free(&g->model);
  }
  if (st) {
    geartooth_outline_free(&o);
    return dogbox_error_within(err, "%s", g->ring);
  }
  g->cases[worst].max_von_mises = g->result.max_von_mises;
  /* The other face's engagement is solved on its own, not scaled from this
   * one. The ring is its mirror image z → width − z in the continuum (the
   * same dogs, drive flanks and back-cut on both faces), but the mesh is
   * not: its prisms split one way (fea_extrude_levels), and the two faces
   * loaded alike differ by 3 % in their largest von Mises stress (test_fea
   * dog_ring_load_path), more than the scaling σ · T_e / T would hide. The
   * body keeps the worse case's model and result (as design_body does). */
  for (int c = 0; c < g->n_cases; ++c) {
    if (c == worst) continue;
    design_engagement_case *ec = &g->cases[c];
    fea_ring_params rc = rp;
    rc.torque = ec->torque, rc.loaded_face = ec->face;
    dogbox_progress(ctx, "body", 1, 2, "dog ring %s: engaging gear %d, the other face", g->ring,
                    ec->gear);
    fea_gear_model other;
    fea_result ro;
    st = fea_ring_model_build(&o, &rc, &other, err);
    if (!st) {
      st = fea_solve_with(&other.mesh, &rc.material, &other.loads, &so, &ro, err);
      if (st) fea_gear_model_free(&other);
    }
    if (st) {
      geartooth_outline_free(&o);
      design_body_free_parts(g);
      return dogbox_error_within(err, "%s, engaging gear %d", g->ring, ec->gear);
    }
    ec->max_von_mises = ro.max_von_mises;
    if (keep_the_worse_case(g, &other, &ro, c)) g->torque = ec->torque, g->engaged = ec->gear;
  }
  geartooth_outline_free(&o);
  return body_done_solving(ctx, g, t0);
}

size_t design_ring_bodies(const design_arrangement_result *a) {
  size_t n = 0;
  for (size_t s = 0; a && a->found && s < a->n_sliders; ++s) n += a->sliders[s].ring != 0;
  return n;
}

static void design_body_free_parts(design_body_model *g) {
  fea_result_free(&g->result);
  fea_gear_model_free(&g->model);
}

void design_body_free(design_body_model *g) {
  if (!g->have) return;
  design_body_free_parts(g);
  g->have = 0;
}

/* the figures of a body and its picture's data: the 2D mesh and, per vertex,
 * the largest von Mises stress through the width (and the dogs) */
dogbox_status design_body_summary_of(const design_body_model *g, int z, design_body_summary *s,
                                     dogbox_error *err) {
  memset(s, 0, sizeof *s);
  const fea_result *r = &g->result;
  s->pair = g->pair, s->gear = g->gear, s->z = z, s->slider = g->slider;
  memcpy(s->ring, g->ring, sizeof s->ring);
  s->torque = g->torque, s->drive = g->drive;
  s->engaged = g->engaged;
  s->n_cases = g->n_cases, s->worst_case = g->worst_case;
  memcpy(s->cases, g->cases, sizeof s->cases);
  s->yield = g->yield, s->safety_factor = g->safety_factor;
  s->nodes = g->model.mesh.n_nodes, s->elements = g->model.mesh.n_elements, s->dofs = r->dofs;
  s->max_von_mises = r->max_von_mises, s->body_max = g->body_max;
  s->max_displacement = r->max_displacement;
  s->mesh_s = g->model.mesh_s, s->assemble_s = r->assemble_s, s->solve_s = r->solve_s;
  s->worst_dihedral_deg = g->model.quality.worst_dihedral_deg;
  s->worst_radius_edge = g->model.quality.worst_radius_edge;
  const fea_mesh2d *m2 = &g->model.plane;
  size_t n2 = m2->n_vertices;
  s->plane.xy = malloc((n2 ? n2 : 1) * 2 * sizeof *s->plane.xy);
  s->plane.tri = malloc((m2->n_triangles ? m2->n_triangles : 1) * 3 * sizeof *s->plane.tri);
  s->von_mises_2d = calloc(n2 ? n2 : 1, sizeof *s->von_mises_2d);
  if (!s->plane.xy || !s->plane.tri || !s->von_mises_2d) {
    fea_mesh2d_free(&s->plane);
    free(s->von_mises_2d), s->von_mises_2d = NULL;
    return dogbox_fail(err, DOGBOX_NO_MEMORY, "out of memory");
  }
  memcpy(s->plane.xy, m2->xy, n2 * 2 * sizeof *m2->xy);
  memcpy(s->plane.tri, m2->tri, m2->n_triangles * 3 * sizeof *m2->tri);
  s->plane.n_vertices = n2, s->plane.n_triangles = m2->n_triangles;
  for (size_t k = 0; k < n2; ++k) /* over the corner nodes above vertex k */
    for (int l = 0; l < fea_gear_model_levels(&g->model); ++l) {
      size_t q = fea_gear_model_node(&g->model, l, k);
      if (q == SIZE_MAX) continue;
      double v = r->von_mises[q];
      if (v > s->von_mises_2d[k]) s->von_mises_2d[k] = v;
    }
  return DOGBOX_OK;
}

/* a body that is made: gear `gear` of pair `pair` (the stock pair is not
 * made, design_pairs_drawn) */
typedef struct {
  size_t pair;
  int gear;
  int ring; /* a dog ring: 1 + its slider (pair, gear unused) */
} body_ref;

static size_t bodies_made(const design_pairs_result *p, const design_arrangement_result *a,
                          body_ref *ref) {
  size_t n = 0;
  for (size_t k = 0; k < p->n; ++k)
    for (int i = 0; i < 2 && !p->pair[k].stock; ++i) ref[n].pair = k, ref[n].ring = 0, ref[n++].gear = i;
  for (size_t s = 0; design_ring_bodies(a) && s < a->n_sliders; ++s)
    if (a->sliders[s].ring) ref[n].pair = 0, ref[n].gear = 0, ref[n++].ring = (int)s + 1;
  return n;
}

/* one body's model, solve and summary on its own context (its error) */
static dogbox_status one_body(dogbox_ctx *bctx, const design_car *car, const design_bodies_in *in,
                              body_ref r, design_body_summary *s) {
  design_body_model g;
  dogbox_status st =
      r.ring ? design_ring_body(bctx, car, in->pairs, in->arrangement, in->material,
                                (size_t)r.ring - 1, &g)
             : design_body(bctx, car, &in->pairs->pair[r.pair], in->material, (int)r.pair, r.gear,
                           &g);
  if (!st) {
    st = design_body_summary_of(&g, r.ring ? 0 : in->pairs->pair[r.pair].pair.g[r.gear].z, s,
                                &bctx->error);
    design_body_free(&g);
  }
  return st;
}

/* body b is done, the count-th to be reported */
static void body_done(dogbox_ctx *ctx, const design_bodies_result *out, size_t b, size_t count,
                      size_t total, body_ref r) {
  const design_body_summary *s = &out->body[b];
  char which[48];
  if (r.ring) snprintf(which, sizeof which, "dog ring %s", s->ring);
  else snprintf(which, sizeof which, "pair %zu, gear %d", r.pair + 1, r.gear + 1);
  dogbox_progress(ctx, "bodies", (long)count, (long)total,
                  "gear body %zu of %zu (%s): %zu dofs, %.0f MPa, %.2f s", b + 1, total, which,
                  s->dofs, s->max_von_mises / 1e6, s->mesh_s + s->assemble_s + s->solve_s);
}

/* The bodies are independent. With the PCG solver (whose answer is the same
 * for any thread count, fea.h) and more than one thread, they are solved
 * side by side, one thread each: the meshing and the set-up, which run on
 * one thread, overlap too, and no barrier of a solve waits for a thread the
 * other body holds. The direct solver's answer depends on its BLAS threads
 * (to round-off): its bodies run one after the other on every thread, as
 * before. Progress goes out from the calling thread (thread 0 of the team),
 * in the bodies' order; the first failure in that order is the error. */
dogbox_status design_bodies(dogbox_ctx *ctx, const design_car *car, const design_bodies_in *in,
                            design_bodies_result *out) {
  memset(out, 0, sizeof *out);
  body_ref ref[3 * DESIGN_MAX_PAIRS];
  size_t total = bodies_made(in->pairs, in->arrangement, ref);
  int nt = car->fea.solver_pcg ? par_threads(ctx->threads, (long)total) : 1;
  if (nt <= 1) {
    for (size_t b = 0; b < total; ++b) {
      dogbox_status st = design_check_cancel(ctx, "a gear body");
      if (!st) st = one_body(ctx, car, in, ref[b], &out->body[b]);
      if (st) {
        design_bodies_free(out);
        return st;
      }
      out->n = b + 1;
      body_done(ctx, out, b, b + 1, total, ref[b]);
    }
    return DOGBOX_OK;
  }
  dogbox_status st_of[3 * DESIGN_MAX_PAIRS];
  dogbox_error err_of[3 * DESIGN_MAX_PAIRS];
  atomic_int done[3 * DESIGN_MAX_PAIRS];
  for (size_t b = 0; b < total; ++b) atomic_init(&done[b], 0);
  /* the largest bodies first (their volume, for the mesh's size, ~ its
   * degrees of freedom): the last one handed out is then a small one, and
   * the threads finish together (issue 17; the default car's bodies are
   * 53 k to 107 k dofs) */
  size_t order[3 * DESIGN_MAX_PAIRS];
  double vol[3 * DESIGN_MAX_PAIRS];
  for (size_t b = 0; b < total; ++b) {
    const design_pair *sp = &in->pairs->pair[ref[b].pair];
    /* a ring: its annulus out to the outer radius (its dogs are small) */
    vol[b] = ref[b].ring ? M_PI * in->arrangement->ring_outer * in->arrangement->ring_outer *
                               car->shiftdrum.ring_width
                         : sp->outline[ref[b].gear].area * sp->face_width;
    size_t q = b; /* insertion, stable: equal volumes keep the bodies' order */
    while (q > 0 && vol[order[q - 1]] < vol[b]) order[q] = order[q - 1], --q;
    order[q] = b;
  }
  size_t reported = 0;
  int told[3 * DESIGN_MAX_PAIRS] = {0}; /* reported: thread 0's alone */
#pragma omp parallel for schedule(dynamic, 1) num_threads(nt)
  for (size_t q = 0; q < total; ++q) {
    size_t b = order[q];
    dogbox_ctx bctx; /* one thread, quiet: the steps of a body */
    dogbox_ctx_init(&bctx);
    bctx.threads = 1;
    st_of[b] = design_check_cancel(ctx, "a gear body");
    if (!st_of[b]) st_of[b] = one_body(&bctx, car, in, ref[b], &out->body[b]);
    if (st_of[b] && st_of[b] != DOGBOX_CANCELLED) dogbox_error_copy(&err_of[b], &bctx.error);
    else if (st_of[b]) dogbox_error_copy(&err_of[b], &ctx->error);
    atomic_store(&done[b], 1); /* after st_of[b] and the summary: they are published */
    if (omp_get_thread_num() == 0) /* the calling thread: the bodies done so far */
      for (size_t c = 0; c < total; ++c)
        if (!told[c] && atomic_load(&done[c]) && !st_of[c])
          told[c] = 1, body_done(ctx, out, c, ++reported, total, ref[c]);
  }
  for (size_t b = 0; b < total; ++b)
    if (st_of[b]) {
      dogbox_error_copy(&ctx->error, &err_of[b]);
      for (size_t q = 0; q < total; ++q)
        if (!st_of[q]) design_body_summary_free(&out->body[q]);
      memset(out, 0, sizeof *out);
      return st_of[b];
    }
  for (size_t c = 0; c < total; ++c)
    if (!told[c]) told[c] = 1, body_done(ctx, out, c, ++reported, total, ref[c]);
  out->n = total;
  return DOGBOX_OK;
}

void design_body_summary_free(design_body_summary *s) {
  fea_mesh2d_free(&s->plane);
  free(s->von_mises_2d);
  s->von_mises_2d = NULL;
}

size_t design_pairs_drawn(const design_pairs_result *p) {
  size_t n = 0;
  for (size_t k = 0; k < p->n; ++k) n += !p->pair[k].stock;
  return n;
}

void design_bodies_free(design_bodies_result *r) {
  for (size_t k = 0; k < r->n; ++k) design_body_summary_free(&r->body[k]);
  r->n = 0;
}
