/* design_car.c — see design_car.h.
 * SPDX-License-Identifier: GPL-3.0-or-later */
#include "design_car.h"

#include <stdio.h>
#include <string.h>

void design_car_derive(design_car *car) {
  car->vehicle.tyre.lambda_y = car->vehicle.tyre.lambda_x;
  car->vehicle.primary_ratio = (double)car->primary_driven_teeth / car->primary_driving_teeth;
  car->lap.downshift_double_shift = car->lap_downshift_times == 2;
  car->lap.fit_n = (int)car->fit_len;
  car->lap.telemetry_dt = 1.0 / car->telemetry_rate;
  car->track.kappa_min = 1.0 / car->turn_radius_max;
  car->track.closed = 1;
  /* eq. (209)'s dog length is the dogs' height (io/car.c: one key) */
  car->shiftdrum.dog_length = car->gear_body.dog_height;
}

geartooth_rack design_car_rack(const design_car *car) {
  geartooth_rack r = {car->gears.alpha, car->gears.ha, car->gears.hf, car->gears.rho_f};
  return r;
}

geartooth_limits design_car_limits(const design_car *car, double m) {
  geartooth_limits l = {car->gears.s_a_min_module * m, car->gears.eps_alpha_min,
                        car->gears.clearance_min_module * m, car->gears.wire_diameter / 2,
                        car->gears.spark_gap};
  return l;
}

geartooth_body_params design_car_body(const design_car *car, int feature) {
  geartooth_body_params b;
  memset(&b, 0, sizeof b);
  b.bore_diameter = car->gear_body.bore_diameter;
  b.spline_teeth = car->gear_body.spline_teeth;
  b.spline_major_diameter = car->gear_body.spline_major_diameter;
  b.spline_width = car->gear_body.spline_width;
  b.hub_min = car->gear_body.hub_min;
  b.rim_min = car->gear_body.rim_min;
  b.feature = (geartooth_feature)feature;
  b.feature_count = car->gear_body.feature_count;
  b.feature_angle = car->gear_body.feature_angle;
  b.corner_radius = car->gear_body.corner_radius;
  return b;
}

/* position of gear g (1-based) along the shafts, -1 if not in the order */
static int position_of(const design_car *car, int g) {
  for (size_t i = 0; i < car->shiftdrum.order_len; ++i)
    if (car->shiftdrum.order[i] == g) return (int)i;
  return -1;
}

/* the sides of a sliding gear at position pos that it engages gears on */
enum { SIDE_LEFT = 1, SIDE_RIGHT = 2 };
static int slider_sides(const design_car *car, const design_drum_slider *sl, int pos) {
  int sides = 0;
  for (size_t e = 0; e < sl->engages_len; ++e) {
    int q = position_of(car, sl->engages[e]);
    if (q >= 0 && q != pos) sides |= q > pos ? SIDE_RIGHT : SIDE_LEFT;
  }
  return sides;
}

/* Which flank of gear g's dogs or pockets drives (geartooth_body_params.
 * drive_side), in the gear's own frame: its dogs or the face it is engaged
 * from are at z = width.
 * The model: the shaft axis points from position 0 to position n−1 (left to
 * right) and the input shaft turns counter-clockwise about it, seen from the
 * right end (ASSUMPTION: the engine's sense; a box turning the other way
 * takes the mirrored parts). Under power a free gear on the output shaft
 * drives its slider and one on the input shaft is driven by it; as the
 * output shaft turns the other way, either way the free gear's loaded flank
 * faces −φ and the slider's (a sliding gear, a dog ring) +φ, about the axis.
 * Seen from its engaging face a part facing left (−x) is mirrored: a free
 * gear with its slider on its right faces +x and keeps −φ (−1), one with the
 * slider on its left +1; a sliding gear engaging to its right +1, to its
 * left −1; one that engages gears on both sides carries dogs on both faces
 * and is drawn unmirrored, its z = width face to the right: +1 on both
 * faces, for the same part turns the same way whichever gear it engages
 * (the free gears on its shaft drive it, or it drives them, either side).
 * 0 when gear g is engaged by no slider of the car's drum. */
int design_drive_side(const design_car *car, int k, int gear) {
  int g = k + 1, shaft = gear; /* gear 0 (pinion) on the input shaft, 1 on the output */
  int pos = position_of(car, g);
  for (size_t s = 0; pos >= 0 && s < car->shiftdrum.n_sliders; ++s) {
    const design_drum_slider *sl = &car->shiftdrum.sliders[s];
    if (sl->shaft != shaft) continue;
    if (!sl->ring && sl->gear == g && sl->engages_len > 0) { /* the sliding gear itself */
      /* one that engages gears on both sides is drawn in the shafts' frame
       * (its z = width face to the right, design_dog_faces): +φ on both faces */
      int sides = slider_sides(car, sl, pos);
      return sides == 0 ? 0 : sides == SIDE_LEFT ? -1 : 1;
    }
    for (size_t i = 0; i < sl->engages_len; ++i) {
      if (sl->engages[i] != g) continue;
      int at; /* where the slider sits: a ring between two gears, a sliding gear at its own */
      if (sl->ring) /* beside the other gear it sits between */
        at = position_of(car, sl->between[sl->between[0] == g ? 1 : 0]);
      else at = position_of(car, sl->gear);
      return at < 0 ? 0 : at > pos ? -1 : 1;
    }
  }
  return 0;
}

int design_dog_faces(const design_car *car, int k, int gear) {
  int g = k + 1, pos = position_of(car, g);
  for (size_t s = 0; pos >= 0 && s < car->shiftdrum.n_sliders; ++s) {
    const design_drum_slider *sl = &car->shiftdrum.sliders[s];
    if (!sl->ring && sl->gear == g && sl->shaft == gear)
      return slider_sides(car, sl, pos) == (SIDE_LEFT | SIDE_RIGHT) ? 3 : 1;
  }
  return 1;
}

int design_dog_face_gear(const design_car *car, int k, int gear, int face, int *right) {
  int g = k + 1, pos = position_of(car, g);
  *right = 0;
  for (size_t s = 0; pos >= 0 && s < car->shiftdrum.n_sliders; ++s) {
    const design_drum_slider *sl = &car->shiftdrum.sliders[s];
    if (sl->ring || sl->gear != g || sl->shaft != gear) continue;
    int two = slider_sides(car, sl, pos) == (SIDE_LEFT | SIDE_RIGHT);
    if (!two && face != 1) return 0;
    for (size_t e = 0; e < sl->engages_len; ++e) {
      int q = position_of(car, sl->engages[e]);
      if (q < 0 || q == pos) continue;
      /* two faces: z = width looks right, z = 0 left; one: z = width looks
       * at its gear, whichever side */
      if (!two || (face == 1) == (q > pos)) return *right = q > pos, sl->engages[e];
    }
  }
  return 0;
}

geartooth_body_params design_car_gear_body(const design_car *car, int k, int gear) {
  const design_gear_pair *gp = &car->gears.pairs[k];
  geartooth_body_params b = design_car_body(car, gp->body[gear]);
  b.drive_side = design_drive_side(car, k, gear);
  if (gp->body[gear] == GEARTOOTH_BODY_DOGS) b.dog_faces = design_dog_faces(car, k, gear);
  b.feature_r_in = gp->band[gear][0], b.feature_r_out = gp->band[gear][1];
  /* pockets are wider than the dogs by the engagement window (§7.2) */
  if (gp->body[gear] == GEARTOOTH_BODY_POCKETS) b.feature_angle += car->gear_body.engagement_window;
  return b;
}

const char *design_material_name(int k) {
  static const char *const NAME[DESIGN_N_MATERIALS] = {"calmax", "42crmo4_qt", "18crnimo7_6"};
  return k >= 0 && k < DESIGN_N_MATERIALS ? NAME[k] : NULL;
}

dogbox_status design_max_load(const design_car *car, double *torque, double *speed,
                              dogbox_error *err) {
  sim_engine *e = NULL;
  dogbox_status st = sim_engine_create(&car->engine, &e, err);
  if (st) return st;
  double w = sim_engine_w_torque_peak(e), T = sim_engine_torque(e, w);
  sim_engine_free(&e);
  double ip = car->vehicle.primary_ratio;
  *torque = T * ip, *speed = w / ip;
  return DOGBOX_OK;
}
