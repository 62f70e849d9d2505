/* analytic.c — the analytical optimum step (thesis §2.2); see design_ratios.h.
 * SPDX-License-Identifier: GPL-3.0-or-later */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "design.h"
#include "internal.h"

dogbox_status design_analytic(dogbox_ctx *ctx, const design_car *car,
                              const design_analytic_in *in, design_analytic_result *out) {
  memset(out, 0, sizeof *out);
  dogbox_error *err = &ctx->error;
  int gears_min = in && in->gears_min ? in->gears_min : car->analytic.gears_min;
  int gears_max = in && in->gears_max ? in->gears_max : car->analytic.gears_max;
  out->gears_min = gears_min, out->gears_max = gears_max;
  if (gears_min < 1 || gears_max > SIM_MAX_GEARS || gears_min > gears_max) {
    dogbox_fail(err, DOGBOX_BAD_INPUT,
                "gearbox sizes must be a count or range within 1-%d (got %d-%d)", SIM_MAX_GEARS,
                gears_min, gears_max);
    dogbox_error_at(err, -1, "analytic.gears_min");
    return err->status;
  }
  dogbox_status st = sim_engine_create(&car->engine, &out->engine, err);
  if (st) return st;
  out->params.objective = (sim_analytic_objective)car->analytic.objective;
  out->params.solver = (sim_analytic_solver)car->analytic.solver;
  out->params.u_max = car->analytic.u_max;
  out->rolling_radius = car->vehicle.tyre.rolling_radius;
  out->params.ratio_crit = car->gearbox.ratio_crit;
  if (isnan(car->analytic.wheel_torque_max)) {
    out->wheel_torque_from_eq207 = 1;
    st = sim_wheel_torque_max(&car->vehicle, car->driver.traction_x_accel_event,
                              &out->params.wheel_torque_max, err);
    if (st) goto fail;
  } else {
    out->params.wheel_torque_max = car->analytic.wheel_torque_max;
  }
  st = sim_launch_first_gear_ratio(out->engine, &car->vehicle, car->analytic.w_disengaged,
                                   car->analytic.torque_impulse, &out->launch_first_gear_ratio,
                                   err);
  if (st) goto fail;
  double t0 = design_now();
  for (int m = gears_min; m <= gears_max; ++m) {
    st = sim_analytic_optimum(out->engine, &car->vehicle, &out->params, m, &out->result[m], err);
    if (st) {
      dogbox_error_within(err, "%d gears", m);
      goto fail;
    }
  }
  out->seconds = design_now() - t0;
  return DOGBOX_OK;
fail:
  design_analytic_free(out);
  return st;
}

void design_analytic_free(design_analytic_result *r) { sim_engine_free(&r->engine); }
