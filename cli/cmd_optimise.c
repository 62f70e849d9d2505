/* cmd_optimise.c — `dogbox ratios optimise` and `dogbox ratios procedure`:
 * the stochastic search of thesis §4 on lap simulations (design_ratios.h).
 * SPDX-License-Identifier: GPL-3.0-or-later */
#include "cli_value.h"
#include "input_error.h"
#include "results.h"
#include "cli_table.h"
#include "cmd_optimise.h"
#include "progress.h"

#include <errno.h>
#include <jansson.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>


#define bad(...) cli_input_error("dogbox", __VA_ARGS__)

/* "a,b,c" → names (pointers into buf) */
static int split_tracks(const char *s, char *buf, size_t len, const char **names, int *n) {
  snprintf(buf, len, "%s", s);
  *n = 0;
  char *save = NULL;
  for (char *t = strtok_r(buf, ",", &save); t; t = strtok_r(NULL, ",", &save)) {
    if (*n >= DESIGN_MAX_TRACKS) return bad("--tracks: at most %d tracks", DESIGN_MAX_TRACKS);
    names[(*n)++] = t;
  }
  if (!*n) return bad("--tracks needs track names separated by commas (got '%s')", s);
  return 0;
}

/* Table 16: the optimum against the car file's baseline gearbox */
static void print_comparison(const design_optimise_result *env, int g1, const double *r1,
                             const design_judgement *j1, int g0, const double *r0,
                             const design_judgement *j0) {
  printf("\n%-28s %14s %14s\n", "event", "baseline", "optimised");
  printf("%-28s %14d %14d\n", "gears", g0, g1);
  printf("%-28s", "ratios");
  for (int pass = 0; pass < 2; ++pass) {
    char b[128] = "";
    size_t q = 0;
    int n = pass ? g1 : g0;
    const double *r = pass ? r1 : r0;
    for (int k = 0; k < n && q + 8 < sizeof b; ++k)
      q += (size_t)snprintf(b + q, sizeof b - q, "%s%.2f", k ? "/" : "", r[k]);
    printf(" %s", b);
  }
  printf("\n%-28s %14.3f %14.3f\n", "acceleration 75 m [s]", j0->accel_s, j1->accel_s);
  for (int j = 0; j < env->n_tracks; ++j) {
    char l[80];
    snprintf(l, sizeof l, "%.14s laps 2-N [s]", env->track_name[j]);
    printf("%-28s %14.3f %14.3f\n", l, j0->lap_s[j], j1->lap_s[j]);
    snprintf(l, sizeof l, "%.14s lap 1 [s]", env->track_name[j]);
    printf("%-28s %14.3f %14.3f\n", l, j0->first_lap_s[j], j1->first_lap_s[j]);
  }
  printf("%-28s %14.3f %14.3f\n", "eq. (196) geometric mean [s]", j0->combined_s, j1->combined_s);
  printf("%-28s %14.2f %14.2f\n", "points accel eq. (1)", j0->points_accel, j1->points_accel);
  printf("%-28s %14.2f %14.2f\n", "points autocross eq. (2)", j0->points_autocross,
         j1->points_autocross);
  printf("%-28s %14.2f %14.2f\n", "points endurance eq. (3)", j0->points_endurance,
         j1->points_endurance);
}

static int run(int argc, char **argv, int procedure) {
  cli_args a;
  int rc;
  const cli_command *cmd = cli_command_named(procedure ? "ratios procedure" : "ratios optimise");
  if ((rc = cli_parse(cmd, argc, argv, &a)) != CLI_GO) return rc;
  design_car car;
  if ((rc = io_car_load_or_report(a.car, a.sets, a.n_sets, &car, NULL, stderr))) return rc;
  int gears = car.optimiser.gears, accel = 0;
  if (!procedure) gears = (int)cli_arg_number(&a, "--gears", gears);
  car.optimiser.evaluations = (int)cli_arg_number(&a, "--evals", car.optimiser.evaluations);
  car.optimiser.seed = (int)cli_arg_number(&a, "--seed", car.optimiser.seed);
  car.optimiser.threads = (int)cli_arg_number(&a, "--threads", car.optimiser.threads);
  const char *event = procedure ? NULL : cli_text(&a, "--event");
  const char *tracks_text = cli_text(&a, "--tracks");
  if (event) {
    if (strcmp(event, "accel")) return bad("--event must be accel (got %s)", event);
    if (tracks_text) return bad("give either --tracks or --event accel, not both");
    accel = 1;
  }
  const char *names[DESIGN_MAX_TRACKS];
  char buf[4096];
  int nt = 0;
  if (tracks_text) {
    if ((rc = split_tracks(tracks_text, buf, sizeof buf, names, &nt))) return rc;
  } else {
    for (size_t j = 0; j < car.optimiser.n_tracks; ++j) names[nt++] = car.optimiser.tracks[j].name;
  }
  for (int j = 0; j < nt; ++j)
    for (int i = 0; i < j; ++i)
      if (!strcmp(names[i], names[j])) return bad("track %s is given twice", names[j]);
  /* the history only where --history says (checked writable by the parser) */
  const char *history = cli_text(&a, "--history");
  int sensitivity = cli_flag(&a, "--sensitivity");
  char err[DOGBOX_PLACE_MAX + DOGBOX_MSG_MAX + 100];
  dogbox_ctx ctx;
  cli_log log;
  cli_ctx_init(&ctx, &log, 0);
  io_track_set tracks;
  dogbox_status st_tracks = io_tracks_load(&car, accel ? 0 : nt, names, 0, &tracks, &ctx.error);
  if (st_tracks)
    return cli_failure("dogbox", st_tracks, "%s",
                       dogbox_error_text(&ctx.error, err, sizeof err));
  design_procedure_result *proc = procedure ? calloc(1, sizeof *proc) : NULL;
  design_optimise_result own, *res = &own;
  dogbox_status st;
  if (procedure) {
    design_procedure_in pin = {&tracks.tracks};
    st = proc ? design_procedure(&ctx, &car, &pin, sensitivity, proc)
              : dogbox_fail(&ctx.error, DOGBOX_NO_MEMORY, "out of memory");
    res = proc ? &proc->final : res;
  } else {
    int target = accel ? DESIGN_TARGET_ACCEL : nt == 1 ? 0 : DESIGN_TARGET_ALL;
    design_optimise_in in = {&tracks.tracks, target, gears, NULL, sensitivity, 1};
    st = design_optimise(&ctx, &car, &in, res);
  }
  io_tracks_free(&tracks);
  if (st) {
    const char *p = ctx.error.place;
    /* the sensitivity and the judgement are the command's, not the search's */
    int after = !strncmp(p, "sensitivity", 11) || !strncmp(p, "judging", 7);
    fprintf(stderr, "dogbox ratios%s: %s\n",
            after ? "" : procedure ? " procedure" : " optimise",
            dogbox_error_text(&ctx.error, err, sizeof err));
    free(proc);
    return 1;
  }
  gears = res->gears;
  const double *best = res->search.ratios;
  const design_judgement *jb = &res->optimum, *j0 = &res->baseline;
  int g0 = (int)car.baseline_ratios_len;
  if (history && io_history_csv(&res->search, gears, history, &ctx.error)) {
    fprintf(stderr, "dogbox ratios: %s\n", dogbox_error_text(&ctx.error, err, sizeof err));
    design_optimise_free(res);
    free(proc);
    return 1;
  }
  if ((rc = cli_json("dogbox ratios", io_json_optimise(&car, res, proc, history), 0, cli_flag(&a, "--json")))) {
    if (proc) design_procedure_free(proc);
    else design_optimise_free(res);
    free(proc);
    return rc;
  }
  if (history) {
    const char *wrote[1] = {history};
    cli_print_written(procedure ? "dogbox ratios procedure" : "dogbox ratios optimise", wrote, 1);
  }
  if (!cli_flag(&a, "--json")) {
    printf("%s, %d gears: objective %.4f s (start %.4f s), %d evaluations (%d rough, %d "
           "failed), seed %d\n",
           accel ? "acceleration event" : nt == 1 ? names[0] : "tracks by eq. (196)", gears,
           res->search.objective, res->search.start_objective, res->search.evaluations,
           res->search.rough_evaluations, res->search.failed, car.optimiser.seed);
    printf("  gear  ratio");
    if (sensitivity)
      printf("    range over the gearboxes within %.2g %% of the best (ends set by)",
             100 * car.optimiser.sensitivity_loss);
    printf("\n");
    for (int k = 0; k < gears; ++k) {
      printf("  %4d  %6.3f", k + 1, best[k]);
      if (sensitivity)
        printf("    %6.3f .. %6.3f  (-%.1f %% / +%.1f %%; %s / %s)", res->lo[k], res->hi[k],
               100 * (1 - res->lo[k] / best[k]), 100 * (res->hi[k] / best[k] - 1),
               sim_sens_limit_name(res->sens.lo_limit[k]), sim_sens_limit_name(res->sens.hi_limit[k]));
      printf("\n");
    }
    if (sensitivity)
      printf("  (%d more evaluations; the set is every gearbox with an objective of at most "
             "%.4f s: a ratio's interval is its extent over that set, the others free, the hull "
             "of every piece found; %d of %d archive anchors reached the set)\n",
             res->sensitivity_evaluations, res->sens.limit, res->sens.anchors_in,
             res->sens.anchors);
    for (int j = 0; j < res->n_tracks; ++j) {
      printf("  %s: %.3f s, downshift (%s) rpm", res->track_name[j], jb->lap_s[j],
             jb->double_shift[j] ? "2·Δt_shift" : "Δt_shift");
      for (int k = 1; k < gears; ++k) printf(" %.0f", jb->downshift_rpm[j][k]);
      printf("\n");
    }
    print_comparison(res, gears, best, jb, g0, car.baseline_ratios, j0);
  }
  if (proc) design_procedure_free(proc);
  else design_optimise_free(res);
  free(proc);
  return 0;
}

int cmd_ratios_optimise(int argc, char **argv) { return run(argc, argv, 0); }
int cmd_ratios_procedure(int argc, char **argv) { return run(argc, argv, 1); }
