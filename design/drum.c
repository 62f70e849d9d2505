/* drum.c — the shift drum of thesis §7.2 from the car and its built pairs;
 * see design_parts.h.
 * SPDX-License-Identifier: GPL-3.0-or-later */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "internal.h"

dogbox_status design_drum(dogbox_ctx *ctx, const design_car *car, const design_drum_in *in,
                          design_drum_result *out) {
  memset(out, 0, sizeof *out);
  dogbox_error *err = &ctx->error;
  dogbox_status st = design_check_cancel(ctx, "the shift drum");
  if (st) return st;
  const design_pair *gp = in->pairs->pair;
  size_t n = in->pairs->n;
  shiftdrum_params p;
  memset(&p, 0, sizeof p);
  if (car->shiftdrum.order_len != n) {
    dogbox_fail(err, DOGBOX_BAD_INPUT,
                "shiftdrum.order lists %zu gears but gears.pairs has %zu: list each gear 1..%zu "
                "once",
                car->shiftdrum.order_len, n, n);
    return err->status;
  }
  double T, speed;
  if ((st = design_max_load(car, &T, &speed, err))) return st;
  p.n_gears = (int)n;
  for (size_t k = 0; k < n; ++k) {
    p.order[k] = car->shiftdrum.order[k];
    const geartooth_pair *pr = &gp[k].pair;
    for (int h = 0; h < 2; ++h) p.tip_diameter[k][h] = pr->g[h].da, p.root_diameter[k][h] = pr->g[h].df;
    p.face_width[k] = gp[k].face_width;
    p.tooth_force[k] = T / (0.5 * pr->g[0].dw); /* F_t at the pinion's operating pitch circle */
  }
  p.n_sliders = (int)car->shiftdrum.n_sliders;
  for (size_t s = 0; s < car->shiftdrum.n_sliders; ++s) {
    const design_drum_slider *sl = &car->shiftdrum.sliders[s];
    p.slider[s].gear = sl->gear;
    p.slider[s].shaft = sl->shaft ? SHIFTDRUM_OUTPUT : SHIFTDRUM_INPUT;
    p.slider[s].engages[0] = sl->engages[0];
    p.slider[s].engages[1] = sl->engages_len > 1 ? sl->engages[1] : 0;
    p.slider[s].ring = sl->ring;
    p.slider[s].between[0] = sl->between[0], p.slider[s].between[1] = sl->between[1];
  }
  p.ring_width = car->shiftdrum.ring_width;
  p.centre_distance = car->gearbox.centre_distance;
  /* the least tip/root clearance the gear step allows, at the smallest module */
  double m_min = HUGE_VAL;
  for (size_t k = 0; k < n; ++k) m_min = fmin(m_min, gp[k].pair.p.m);
  p.clearance_min = car->gears.clearance_min_module * m_min;
  /* eq. (209)'s dog length: the dogs' height, the one key of both (io/car.c) */
  p.dog_length = car->gear_body.dog_height, p.initial_clearance = car->shiftdrum.initial_clearance;
  p.final_clearance = car->shiftdrum.final_clearance, p.shift_clearance = car->shiftdrum.shift_clearance;
  p.gear_gap = car->shiftdrum.gear_gap, p.angle_per_shift = car->shiftdrum.angle_per_shift;
  p.drum_diameter = car->shiftdrum.drum_diameter, p.follower_diameter = car->shiftdrum.follower_diameter;
  p.groove_depth = car->shiftdrum.groove_depth, p.groove_radius_min = car->shiftdrum.groove_radius_min;
  p.pressure_angle_max = car->shiftdrum.pressure_angle_max, p.wall_min = car->shiftdrum.wall_min;
  p.end_wall = car->shiftdrum.end_wall;
  if ((st = shiftdrum_design_make(&p, &out->d, err))) {
    /* the slider the rule is about, else the sliders and the order: keys
     * io/ can give file positions */
    if (err->index >= 0 && (size_t)err->index < car->shiftdrum.n_sliders)
      dogbox_error_at(err, err->index, "shiftdrum.sliders[%d]", err->index);
    else
      dogbox_error_at(err, -1, "shiftdrum.sliders");
    return st;
  }
  return DOGBOX_OK;
}
