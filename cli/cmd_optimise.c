/* cmd_optimise.c — `dogbox ratios optimise` and `dogbox ratios procedure`:
 * the stochastic search of thesis §4 on lap simulations (design_ratios.h).
 * SPDX-License-Identifier: GPL-3.0-or-later */
#include "cli_value.h"
#include "input_error.h"
#include "results.h"
#include "cmd_optimise.h"

#include <errno.h>
#include <jansson.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>


typedef struct {
  const char *car, *gears, *tracks, *event, *evals, *seed, *threads, *history;
  int json, sensitivity;
  io_override sets[MAX_SETS];
  int n_sets;
} opt_args;

#define bad(...) cli_input_error("dogbox", __VA_ARGS__)

static int parse(int argc, char **argv, int procedure, opt_args *a) {
  memset(a, 0, sizeof *a);
  for (int k = 0, q; k < argc; ++k) {
    const char *s = argv[k];
    const char **slot = NULL;
    if (!strcmp(s, "--gears") && !procedure) slot = &a->gears;
    else if (!strcmp(s, "--tracks")) slot = &a->tracks;
    else if (!strcmp(s, "--event") && !procedure) slot = &a->event;
    else if (!strcmp(s, "--evals")) slot = &a->evals;
    else if (!strcmp(s, "--seed")) slot = &a->seed;
    else if (!strcmp(s, "--threads")) slot = &a->threads;
    else if (!strcmp(s, "--history")) slot = &a->history;
    if (slot) {
      if (k + 1 >= argc) return bad("%s needs a value", s);
      *slot = argv[++k];
    } else if ((q = cli_shared_arg("dogbox", argc, argv, &k, &a->car, a->sets, &a->n_sets,
                                   MAX_SETS))) {
      if (q == 2) return q;
    } else if (!strcmp(s, "--json")) {
      a->json = 1;
    } else if (!strcmp(s, "--sensitivity")) {
      a->sensitivity = 1;
    } else { /* cli_shared_arg took every argument that is not an option */
      return bad("unknown option %s for ratios %s", s, procedure ? "procedure" : "optimise");
    }
  }
  return 0;
}

static int parse_int(const char *opt, const char *s, long lo, long hi, int *out) {
  long long v;
  int rc = cli_integer("dogbox", opt, s, lo, hi, &v);
  if (!rc) *out = (int)v;
  return rc;
}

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

/* the search's progress on stderr: a bar on a terminal, else a line per search */
static void progress(void *user, const char *stage, long done, long total, const char *text) {
  FILE *f = user;
  if (strcmp(stage, "search")) return;
  int tty = isatty(fileno(f));
  if (total == 0) fprintf(f, "%s\n", text);
  else if (done > 0 && done < total && tty) {
    int w = 30, n = (int)((long)w * done / total);
    fprintf(f, "\r[%.*s%*s] %ld/%ld  %s", n, "##############################", w - n, "", done,
            total, text);
  } else if (done > 0 && done == total) {
    if (tty) fprintf(f, "\r[##############################] done\n");
    else fprintf(f, "%s\n", text);
  }
  fflush(f);
}

static int run(int argc, char **argv, int procedure) {
  opt_args a;
  int rc;
  if ((rc = parse(argc, argv, procedure, &a))) return rc;
  design_car car;
  if ((rc = io_car_load_or_report(a.car, a.sets, a.n_sets, &car, NULL, stderr))) return rc;
  int gears = car.optimiser.gears, accel = 0;
  if (a.gears && (rc = parse_int("--gears", a.gears, 1, SIM_MAX_GEARS, &gears))) return rc;
  if (a.evals && (rc = parse_int("--evals", a.evals, 1, 1000000, &car.optimiser.evaluations)))
    return rc;
  if (a.seed && (rc = parse_int("--seed", a.seed, 0, 2147483647L, &car.optimiser.seed))) return rc;
  if (a.threads && (rc = parse_int("--threads", a.threads, 1, 64, &car.optimiser.threads)))
    return rc;
  if (a.event) {
    if (strcmp(a.event, "accel")) return bad("--event must be accel (got %s)", a.event);
    if (a.tracks) return bad("give either --tracks or --event accel, not both");
    accel = 1;
  }
  const char *names[DESIGN_MAX_TRACKS];
  char buf[4096];
  int nt = 0;
  if (a.tracks) {
    if ((rc = split_tracks(a.tracks, buf, sizeof buf, names, &nt))) return rc;
  } else {
    for (size_t j = 0; j < car.optimiser.n_tracks; ++j) names[nt++] = car.optimiser.tracks[j].name;
  }
  for (int j = 0; j < nt; ++j)
    for (int i = 0; i < j; ++i)
      if (!strcmp(names[i], names[j])) return bad("track %s is given twice", names[j]);
  const char *history = a.history ? a.history : "ratios_history.csv";
  {
    /* refuse an unwritable history path before any work */
    char tmp[1100];
    snprintf(tmp, sizeof tmp, "%s.tmp", history);
    FILE *f = fopen(tmp, "wb");
    if (!f) return bad("--history %s: cannot create the file: %s", history, strerror(errno));
    fclose(f);
    remove(tmp);
  }
  char err[DOGBOX_PLACE_MAX + DOGBOX_MSG_MAX + 100];
  dogbox_ctx ctx;
  dogbox_ctx_init(&ctx);
  ctx.progress = progress, ctx.progress_user = stderr;
  io_track_set tracks;
  if (io_tracks_load(&car, accel ? 0 : nt, names, 0, &tracks, &ctx.error))
    return bad("%s", dogbox_error_text(&ctx.error, err, sizeof err));
  design_procedure_result *proc = procedure ? calloc(1, sizeof *proc) : NULL;
  design_optimise_result own, *res = &own;
  dogbox_status st;
  if (procedure) {
    design_procedure_in pin = {&tracks.tracks};
    st = proc ? design_procedure(&ctx, &car, &pin, a.sensitivity, proc)
              : dogbox_fail(&ctx.error, DOGBOX_NO_MEMORY, "out of memory");
    res = proc ? &proc->final : res;
  } else {
    int target = accel ? DESIGN_TARGET_ACCEL : nt == 1 ? 0 : DESIGN_TARGET_ALL;
    design_optimise_in in = {&tracks.tracks, target, gears, NULL, a.sensitivity, 1};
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
  if (io_history_csv(&res->search, gears, history, &ctx.error)) {
    fprintf(stderr, "dogbox ratios: %s\n", dogbox_error_text(&ctx.error, err, sizeof err));
    design_optimise_free(res);
    free(proc);
    return 1;
  }
  if ((rc = cli_json("dogbox ratios", io_json_optimise(&car, res, proc, history), 0, a.json))) {
    if (proc) design_procedure_free(proc);
    else design_optimise_free(res);
    free(proc);
    return rc;
  }
  if (!a.json) {
    printf("%s, %d gears: objective %.4f s (start %.4f s), %d evaluations (%d rough, %d "
           "failed), seed %d\n",
           accel ? "acceleration event" : nt == 1 ? names[0] : "tracks by eq. (196)", gears,
           res->search.objective, res->search.start_objective, res->search.evaluations,
           res->search.rough_evaluations, res->search.failed, car.optimiser.seed);
    printf("  gear  ratio");
    if (a.sensitivity) printf("    within %.2g %% of the optimum", 100 * car.optimiser.sensitivity_loss);
    printf("\n");
    for (int k = 0; k < gears; ++k) {
      printf("  %4d  %6.3f", k + 1, best[k]);
      if (a.sensitivity)
        printf("    %6.3f .. %6.3f  (-%.1f %% / +%.1f %%)", res->lo[k], res->hi[k],
               100 * (1 - res->lo[k] / best[k]), 100 * (res->hi[k] / best[k] - 1));
      printf("\n");
    }
    if (a.sensitivity)
      printf("  (%d more evaluations; a ratio inside its interval is as good as the optimum to "
             "the lap times' precision)\n",
             res->sensitivity_evaluations);
    for (int j = 0; j < res->n_tracks; ++j) {
      printf("  %s: %.3f s, downshift (%s) rpm", res->track_name[j], jb->lap_s[j],
             jb->double_shift[j] ? "2·Δt_shift" : "Δt_shift");
      for (int k = 1; k < gears; ++k) printf(" %.0f", jb->downshift_rpm[j][k]);
      printf("\n");
    }
    print_comparison(res, gears, best, jb, g0, car.baseline_ratios, j0);
    printf("\nhistory: %s\n", history);
  }
  if (proc) design_procedure_free(proc);
  else design_optimise_free(res);
  free(proc);
  return 0;
}

int cmd_ratios_optimise(int argc, char **argv) { return run(argc, argv, 0); }
int cmd_ratios_procedure(int argc, char **argv) { return run(argc, argv, 1); }
