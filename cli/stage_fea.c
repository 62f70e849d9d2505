/* stage_fea.c — see stage_fea.h.
 * SPDX-License-Identifier: GPL-3.0-or-later */
#include "stage_fea.h"

#include <math.h>
#include <plplot.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "stage_strength.h"

int stage_fea_run(const cli_car *car, const stage_gear_pair *sp, int pair, int gear,
                  stage_fea_gear *g, char *err, size_t len) {
  memset(g, 0, sizeof *g);
  g->pair = pair, g->gear = gear;
  double Tp, wp;
  if (stage_strength_max_load(car, &Tp, &wp, err, len) != 0) return -1;
  const geartooth_pair *p = &sp->pair;
  g->torque = gear == 0 ? Tp : Tp * p->g[1].z / p->g[0].z;
  /* a gear with pockets or dogs is engaged through them (it turns freely on
   * its shaft); the others are fixed to the shaft and take the torque at the
   * bore */
  int feature = pair < (int)car->gears.n_pairs ? car->gears.pairs[pair].body[gear] : GEARTOOTH_BODY_NONE;
  g->drive = feature == GEARTOOTH_BODY_POCKETS ? FEA_DRIVE_POCKETS
             : feature == GEARTOOTH_BODY_DOGS  ? FEA_DRIVE_DOGS
                                               : FEA_DRIVE_BORE;
  stage_material_db *db = malloc(sizeof *db);
  if (!db) return snprintf(err, len, "out of memory"), -1;
  strength_material mat;
  char notes[400];
  const char *name = stage_strength_material_name(car);
  if (stage_materials_load(db, err, len) != 0 ||
      stage_material_resolve(db, name, car->strength.hardness_policy, car->strength.sigma_Hlim,
                             car->strength.sigma_Flim, &mat, notes, sizeof notes, err, len) != 0) {
    free(db);
    return -1;
  }
  free(db);
  snprintf(g->material, sizeof g->material, "%s", name);
  g->yield = mat.yield;
  g->elastic.E = mat.E, g->elastic.nu = mat.nu;
  fea_gear_params fp = {sp->face_width, car->fea.mesh_size, car->fea.root_size, car->fea.layers,
                        car->fea.quadratic ? FEA_TET10 : FEA_TET4, g->torque, g->drive,
                        {mat.E, mat.nu}, car->gear_body.dog_height};
  fea_solve_options so = {car->fea.solver_pcg ? FEA_SOLVER_PCG : FEA_SOLVER_DIRECT, 1e-10, 500,
                          0 /* threads: OpenMP's default */};
  fea_error fe;
  if (fea_gear_model_build(p, gear, &sp->outline[gear], &fp, &g->model, &fe) != 0 ||
      fea_solve_with(&g->model.mesh, &fp.material, &g->model.loads, &so, &g->result, &fe) != 0) {
    fea_gear_model_free(&g->model);
    snprintf(err, len, "gear %d of pair %d: %s", gear + 1, pair + 1, fe.msg);
    return -1;
  }
  g->body_max = fea_gear_body_max(&g->model, &g->result, NULL);
  g->safety_factor = g->yield / g->result.max_von_mises;
  g->have = 1;
  return 0;
}

void stage_fea_free(stage_fea_gear *g) {
  if (!g->have) return;
  fea_result_free(&g->result);
  fea_gear_model_free(&g->model);
  g->have = 0;
}

json_t *stage_fea_json(const stage_fea_gear *g) {
  const fea_result *r = &g->result;
  json_t *o = json_object();
  json_object_set_new(o, "nodes", json_integer((json_int_t)g->model.mesh.n_nodes));
  json_object_set_new(o, "elements", json_integer((json_int_t)g->model.mesh.n_elements));
  json_object_set_new(o, "dofs", json_integer((json_int_t)r->dofs));
  json_object_set_new(o, "max_von_mises_MPa", json_real(r->max_von_mises / 1e6));
  json_object_set_new(o, "max_displacement_mm", json_real(r->max_displacement * 1e3));
  json_object_set_new(o, "safety_factor", json_real(g->safety_factor));
  json_object_set_new(o, "mesh_s", json_real(g->model.mesh_s));
  json_object_set_new(o, "assemble_s", json_real(r->assemble_s));
  json_object_set_new(o, "solve_s", json_real(r->solve_s));
  return o;
}

int stage_fea_picture(const stage_fea_gear *g, const char *path, char *err, size_t len) {
  const fea_mesh2d *m2 = &g->model.plane;
  size_t n2 = m2->n_vertices;
  double *vm = calloc(n2 ? n2 : 1, sizeof *vm), vmax = 0;
  if (!vm) return snprintf(err, len, "out of memory"), -1;
  for (size_t k = 0; k < n2; ++k) /* largest through the width (and the dogs), over the corner nodes above k */
    for (int l = 0; l <= g->model.layers + g->model.dog_layers; ++l) {
      size_t q = fea_raised_node(n2, g->model.layers, g->model.n_raised, g->model.raised_vertex, l, k);
      if (q == SIZE_MAX) continue;
      double v = g->result.von_mises[q];
      if (v > vm[k]) vm[k] = v;
    }
  for (size_t k = 0; k < n2; ++k) vmax = fmax(vmax, vm[k]);
  FILE *probe = fopen(path, "wb");
  if (!probe) {
    free(vm);
    return snprintf(err, len, "cannot write %s", path), -1;
  }
  fclose(probe);
  double R = 0;
  for (size_t k = 0; k < n2; ++k) R = fmax(R, hypot(m2->xy[2 * k], m2->xy[2 * k + 1]));
  R *= 1e3;
  PLINT strm;
  plmkstrm(&strm);
  plsdev("pngcairo");
  plsfnam(path);
  plscolbg(255, 255, 255);
  plsetopt("geometry", "1000x800");
  plinit();
  pladv(0);
  plvpas(0.12, 0.82, 0.1, 0.9, 1.0);
  plwind(-R * 1.05, R * 1.05, -R * 1.05, R * 1.05);
  plscol0(1, 0, 0, 0);
  plcol0(1);
  plbox("bcnst", 0, 0, "bcnstv", 0, 0);
  char title[160];
  snprintf(title, sizeof title, "von Mises, pair %d gear %d, %.0f N·m (max %.0f MPa; shown: largest "
           "through the width at the element corners)", g->pair + 1, g->gear + 1, g->torque,
           g->result.max_von_mises / 1e6);
  pllab("x [mm]", "y [mm]", title);
  plspal1("cmap1_blue_red.pal", 1);
  for (size_t t = 0; t < m2->n_triangles; ++t) {
    PLFLT x[3], y[3];
    double v = 0;
    for (int j = 0; j < 3; ++j) {
      size_t k = m2->tri[3 * t + (size_t)j];
      x[j] = m2->xy[2 * k] * 1e3, y[j] = m2->xy[2 * k + 1] * 1e3;
      v += vm[k] / 3;
    }
    plcol1(vmax > 0 ? v / vmax : 0);
    plfill(3, x, y);
  }
  /* colour bar */
  PLFLT cw, ch;
  PLINT opt = PL_COLORBAR_GRADIENT, lab = PL_COLORBAR_LABEL_RIGHT;
  const char *labels[1] = {"von Mises [MPa]"};
  PLINT nv[1] = {2};
  PLFLT vals0[2] = {0, vmax / 1e6};
  const PLFLT *vals[1] = {vals0};
  const char *axis[1] = {"bcvtm"};
  PLFLT tick[1] = {0};
  PLINT sub[1] = {0};
  plcol0(1);
  plcolorbar(&cw, &ch, opt, PL_POSITION_RIGHT, 0.04, 0, 0.04, 0.8, 0, 1, 0, 0, 0, 0, 0, 1, &lab,
             labels, 1, axis, tick, sub, nv, vals);
  plend1();
  free(vm);
  return 0;
}
