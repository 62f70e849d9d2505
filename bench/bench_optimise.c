/* bench_optimise.c — the stochastic ratio search (thesis §4) with the car
 * file's settings: a gearbox from the analytic optimum on the given tracks
 * combined by eq. (196), all cores. Prints the evaluations, wall and CPU
 * time, time per evaluation and the result. Not a test: it asserts nothing.
 *
 *   build/bench/bench_optimise [--car F.yaml] [--threads T] [TRACK ...]
 *       one search with the car's optimiser.method
 *   build/bench/bench_optimise [--car F.yaml] [--threads T] --seeds A-B [TRACK ...]
 *       issue 17: for each seed A..B, §4's search (optimiser.method thesis) and
 *       the surrogate's side by side: objective, evaluations, wall time with
 *       the load, and their difference; then the means
 *   (default tracks: the car file's optimiser.tracks)
 * SPDX-License-Identifier: GPL-3.0-or-later */
#include <gsl/gsl_errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "load.h"

#include "io.h"

static double now(clockid_t c) {
  struct timespec t;
  clock_gettime(c, &t);
  return t.tv_sec + 1e-9 * t.tv_nsec;
}

typedef struct {
  double objective, wall, cpu;
  int evaluations, rough;
  double ratios[SIM_MAX_GEARS];
  char load[64];
} run;

static int search(dogbox_ctx *ctx, design_car *car, const design_optimise_in *in, run *out) {
  design_optimise_result res;
  double w0 = now(CLOCK_MONOTONIC), c0 = now(CLOCK_PROCESS_CPUTIME_ID);
  if (design_optimise(ctx, car, in, &res)) {
    char err[DOGBOX_PLACE_MAX + DOGBOX_MSG_MAX];
    fprintf(stderr, "%s\n", dogbox_error_text(&ctx->error, err, sizeof err));
    return 1;
  }
  out->wall = now(CLOCK_MONOTONIC) - w0, out->cpu = now(CLOCK_PROCESS_CPUTIME_ID) - c0;
  out->objective = res.search.objective;
  out->evaluations = res.search.evaluations, out->rough = res.search.rough_evaluations;
  memcpy(out->ratios, res.search.ratios, sizeof out->ratios);
  bench_loadavg(out->load, sizeof out->load);
  design_optimise_free(&res);
  return 0;
}

int main(int argc, char **argv) {
  dogbox_ctx_init(NULL); /* turns GSL's abort handler off */
  static design_car car;
  io_car_errors errs;
  const char *car_path = NULL, *names[DESIGN_MAX_TRACKS];
  int nt = 0, threads = -1, seed_a = 0, seed_b = -1;
  for (int k = 1; k < argc; ++k) {
    if (!strcmp(argv[k], "--threads") && k + 1 < argc) threads = atoi(argv[++k]);
    else if (!strcmp(argv[k], "--car") && k + 1 < argc) car_path = argv[++k];
    else if (!strcmp(argv[k], "--seeds") && k + 1 < argc) {
      if (sscanf(argv[++k], "%d-%d", &seed_a, &seed_b) != 2 || seed_a < 0 || seed_b < seed_a) {
        fprintf(stderr, "--seeds A-B, 0 <= A <= B\n");
        return 2;
      }
    } else if (nt < DESIGN_MAX_TRACKS) names[nt++] = argv[k];
  }
  if (io_car_load(car_path, NULL, 0, &car, NULL, &errs)) {
    fprintf(stderr, "%s\n", errs.lines[0]);
    return 1;
  }
  if (threads >= 0) car.optimiser.threads = threads;
  if (!nt)
    for (size_t j = 0; j < car.optimiser.n_tracks; ++j) names[nt++] = car.optimiser.tracks[j].name;
  char err[DOGBOX_PLACE_MAX + DOGBOX_MSG_MAX];
  dogbox_ctx ctx;
  dogbox_ctx_init(&ctx);
  io_track_set tracks;
  if (io_tracks_load(&car, nt, names, 0, &tracks, &ctx.error)) {
    fprintf(stderr, "%s\n", dogbox_error_text(&ctx.error, err, sizeof err));
    return 1;
  }
  int m = car.optimiser.gears;
  design_optimise_in in = {&tracks.tracks, nt == 1 ? 0 : DESIGN_TARGET_ALL, m, NULL, 0, 0};
  printf("%s: %d-speed on %d track%s (", car_path ? car_path : "default car", m, nt,
         nt == 1 ? "" : "s");
  for (int j = 0; j < nt; ++j) printf("%s%s", j ? ", " : "", names[j]);
  printf("), %d laps each, batch %d, threads %d, budget %d\n", car.lap_laps, car.optimiser.batch,
         car.optimiser.threads, car.optimiser.evaluations);
  int rc = 0;
  if (seed_b < 0) {
    run r;
    if ((rc = search(&ctx, &car, &in, &r))) goto done;
    printf("method %s, seed %d: evaluations %d (rough %d)\n",
           car.optimiser.method == SIM_OPT_THESIS ? "thesis" : "surrogate", car.optimiser.seed,
           r.evaluations, r.rough);
    printf("wall %.1f s, CPU %.1f s, %.3f s wall per evaluation (%.3f s CPU per lap run) "
           "[load %s]\n",
           r.wall, r.cpu, r.wall / r.evaluations, r.cpu / (r.evaluations * (double)nt), r.load);
    printf("objective %.5f s; ratios", r.objective);
    for (int k = 0; k < m; ++k) printf(" %.3f", r.ratios[k]);
    printf("\n");
    goto done;
  }
  /* issue 17: the same seeds with both methods */
  printf("| seed | thesis objective s | evals | wall s [load] | surrogate objective s | evals | "
         "wall s [load] | surrogate − thesis s | ratios (surrogate) |\n|---|---|---|---|---|---|---|---|---|\n");
  double sum[2] = {0, 0};
  int evals[2] = {0, 0}, seeds = 0, not_worse = 0;
  for (int s = seed_a; s <= seed_b; ++s, ++seeds) {
    run r[2];
    car.optimiser.seed = s;
    for (int method = 0; method < 2; ++method) {
      car.optimiser.method = method ? SIM_OPT_SURROGATE : SIM_OPT_THESIS;
      if ((rc = search(&ctx, &car, &in, &r[method]))) goto done;
      sum[method] += r[method].objective, evals[method] += r[method].evaluations;
    }
    not_worse += r[1].objective <= r[0].objective;
    printf("| %d | %.5f | %d | %.0f [%s] | %.5f | %d | %.0f [%s] | %+.5f |", s, r[0].objective,
           r[0].evaluations, r[0].wall, r[0].load, r[1].objective, r[1].evaluations, r[1].wall,
           r[1].load, r[1].objective - r[0].objective);
    for (int k = 0; k < m; ++k) printf(" %.3f", r[1].ratios[k]);
    printf(" |\n");
    fflush(stdout);
  }
  printf("| mean | %.5f | %.1f | | %.5f | %.1f | | %+.5f | |\n", sum[0] / seeds,
         evals[0] / (double)seeds, sum[1] / seeds, evals[1] / (double)seeds,
         (sum[1] - sum[0]) / seeds);
  printf("surrogate at least as good as the thesis on %d of %d seeds\n", not_worse, seeds);
done:
  io_tracks_free(&tracks);
  return rc;
}
