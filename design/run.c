/* run.c — the whole design in the order of the flow; see design.h.
 * SPDX-License-Identifier: GPL-3.0-or-later */
#include <stdio.h>
#include <string.h>
#include <sys/resource.h>

#include "internal.h"

/* CPU time of the process (user + system, every thread), s */
static double cpu_now(void) {
  struct rusage u;
  if (getrusage(RUSAGE_SELF, &u)) return 0;
  return (double)u.ru_utime.tv_sec + 1e-6 * (double)u.ru_utime.tv_usec +
         (double)u.ru_stime.tv_sec + 1e-6 * (double)u.ru_stime.tv_usec;
}

design_stage_clock design_stage_start(void) {
  design_stage_clock c = {design_now(), cpu_now()};
  return c;
}

design_stage_time design_stage_since(const char *stage, design_stage_clock c) {
  design_stage_time t = {stage, design_now() - c.wall, cpu_now() - c.cpu};
  return t;
}

void design_stage_end(design_result *r, const char *stage, design_stage_clock c) {
  if (r->n_times < DESIGN_MAX_STAGE_TIMES) r->times[r->n_times++] = design_stage_since(stage, c);
}

/* the search, teeth and usage of thesis §5.4–5.6 on the design's car */
static dogbox_status optimum(dogbox_ctx *ctx, const design_run_in *in, design_result *r) {
  dogbox_error *err = &ctx->error;
  design_car *car = &r->car;
  dogbox_status st;
  r->failed = "optimiser";
  design_stage_clock c = design_stage_start();
  /* the search starts at the analytic optimum of its size, which the
   * analytic stage has just found (the same solve with the same inputs:
   * design_optimise would repeat it) */
  int m = car->optimiser.gears;
  const double *start = m >= r->analytic.gears_min && m <= r->analytic.gears_max
                            ? r->analytic.result[m].best.ratio
                            : NULL;
  design_optimise_in oi = {in->tracks, DESIGN_TARGET_ALL, m, start, 1, 1};
  if ((st = design_optimise(ctx, car, &oi, &r->optimiser)))
    return dogbox_error_within(err, "optimiser");
  design_stage_end(r, "optimiser", c);
  /* ratios → teeth (§5.6): the stock first pair on the lowest gear (§7.1),
   * with the eq. (208) launch gear below the optimum when asked and needed */
  r->failed = "teeth";
  c = design_stage_start();
  design_teeth_in ti = {r->optimiser.search.ratios, r->optimiser.gears,
                        car->optimiser.launch_gear, 0, 1};
  if ((st = design_teeth(ctx, car, &ti, &r->teeth)))
    return dogbox_error_within(err, "tooth counts");
  /* the final gearbox goes on to the later steps */
  if ((st = design_teeth_rows(ctx, car, &r->teeth))) return st;
  if (r->teeth.body_changes[0])
    dogbox_progress(ctx, "teeth", 0, 0, "design: %s", r->teeth.body_changes);
  design_teeth_adopt(&r->teeth, car);
  design_stage_end(r, "teeth", c);
  r->failed = "usage";
  c = design_stage_start();
  design_usage_in ui = {in->tracks, r->teeth.result.gears, car->lap_ratios};
  if ((st = design_usage(ctx, car, &ui, &r->usage))) return st;
  design_stage_end(r, "usage", c);
  r->optimised = 1;
  return DOGBOX_OK;
}

dogbox_status design_run(dogbox_ctx *ctx, const design_car *car_in, const design_run_in *in,
                         design_result *r) {
  memset(r, 0, sizeof *r);
  r->car = *car_in; /* the design's own copy: the optimiser replaces its gearbox */
  design_car *car = &r->car;
  dogbox_status st;
  /* each step starts (done 0 of 1) and ends (1 of 1) through the context;
   * the bodies report body by body */
  r->failed = "analytic";
  design_stage_clock c = design_stage_start();
  design_analytic_in ai = {in->gears_min, in->gears_max};
  dogbox_progress(ctx, "analytic", 0, 1, "analytical ratio optimum, %d-%d gears",
                  ai.gears_min ? ai.gears_min : car->analytic.gears_min,
                  ai.gears_max ? ai.gears_max : car->analytic.gears_max);
  if ((st = design_analytic(ctx, car, &ai, &r->analytic))) return st;
  design_stage_end(r, "analytic", c);
  dogbox_progress(ctx, "analytic", 1, 1, "%.3f s", r->analytic.seconds);
  double t0;
  if (car->optimiser.in_design) {
    dogbox_progress(ctx, "optimiser", 0, 1,
                    "stochastic ratio optimum on %zu tracks (eq. 196), tooth counts, usage "
                    "spectrum",
                    car->optimiser.n_tracks);
    t0 = design_now();
    if ((st = optimum(ctx, in, r))) return st;
    dogbox_progress(ctx, "optimiser", 1, 1, "done in %.1f s", design_now() - t0);
  }
  r->failed = "material";
  c = design_stage_start();
  if ((st = design_material_resolve(ctx, car, in->materials, NULL, &r->material))) return st;
  design_stage_end(r, "material", c);
  /* the ISO 6336 profile shift of every auto pair, on the load just found */
  r->failed = "pairs";
  c = design_stage_start();
  dogbox_progress(ctx, "pairs", 0, 1, "%zu gear pairs: ISO 6336 profile shift, geometry, checks",
                  car->gears.n_pairs);
  t0 = design_now();
  design_pairs_in pi = {&r->material, r->optimised ? &r->usage : NULL, 1};
  if ((st = design_pairs(ctx, car, &pi, &r->pairs))) return st;
  design_stage_end(r, "pairs", c);
  dogbox_progress(ctx, "pairs", 1, 1, "%.3f s", design_now() - t0);
  r->failed = "rating";
  c = design_stage_start();
  dogbox_progress(ctx, "rating", 0, 1, "ISO 6336 strength, width and life per pair");
  t0 = design_now();
  design_rating_in ri = {&r->pairs, &r->material, r->optimised ? &r->usage : NULL};
  if ((st = design_rating(ctx, car, &ri, &r->rating))) return st;
  design_stage_end(r, "rating", c);
  dogbox_progress(ctx, "rating", 1, 1, "%.3f s", design_now() - t0);
  r->failed = "drum";
  c = design_stage_start();
  dogbox_progress(ctx, "drum", 0, 1, "shift drum (§7.2): grooves");
  t0 = design_now();
  design_drum_in di = {&r->pairs};
  if ((st = design_drum(ctx, car, &di, &r->drum))) return st;
  design_stage_end(r, "drum", c);
  dogbox_progress(ctx, "drum", 1, 1, "%.3f s", design_now() - t0);
  if (car->fea.in_design) {
    r->failed = "bodies";
    c = design_stage_start();
    dogbox_progress(ctx, "bodies", 0, (long)(2 * r->pairs.n),
                    "FE check of %zu gear bodies (thesis §7.4)", 2 * r->pairs.n);
    design_bodies_in bi = {&r->pairs, &r->material};
    if ((st = design_bodies(ctx, car, &bi, &r->bodies))) return st;
    design_stage_end(r, "bodies", c);
    r->have_bodies = 1;
  }
  r->failed = "laps";
  c = design_stage_start();
  dogbox_progress(ctx, "laps", 0, 1, "lap simulation: %d laps of %s", car->lap_laps,
                  in->report_track->name);
  design_laps_in li = {in->report_track};
  if ((st = design_laps(ctx, car, &li, &r->laps))) return st;
  design_stage_end(r, "laps", c);
  dogbox_progress(ctx, "laps", 1, 1, "objective %.3f s", r->laps.r.objective);
  r->failed = NULL;
  return DOGBOX_OK;
}

void design_result_free(design_result *r) {
  design_analytic_free(&r->analytic);
  design_optimise_free(&r->optimiser);
  design_pairs_free(&r->pairs);
  design_bodies_free(&r->bodies);
  design_laps_free(&r->laps);
}
