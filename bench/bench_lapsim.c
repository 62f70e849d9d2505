/* bench_lapsim.c — speed of the full-car simulator: the acceleration event
 * and a 4-lap endurance run on each shipped track, with the default car and
 * its lap.ratios. Prints wall and CPU time and simulated distance per CPU
 * second, over all tracks and over the Formula Student layouts alone. Not a
 * test: it asserts nothing about time. Suzuka runs with its crossing allowed
 * (a bridge).
 *
 *   build/bench/bench_lapsim [car=FILE.yaml] [digits=1] [TRACK ...]
 *                                            (default: every shipped loop)
 *
 * car= runs another car file than the shipped default; digits=1 adds one
 * line per run with every result at 17 significant digits (a `DIGITS` line:
 * lap times, objective, speeds, deviation, shifts, gear shares, energy
 * account, steps), for comparing two builds' results beyond the CLI's 10
 * digits (issue 17: results unchanged to 1e-9 relative).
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

static const char *DEFAULT[] = {
    "FSG", "FSI", "FSG_centerline", "FSI_centerline", "gen_endurance_1", "gen_endurance_2",
    "gen_endurance_3", "Austin", "BrandsHatch", "Budapest",
    "Catalunya", "Hockenheim", "IMS", "Melbourne", "MexicoCity", "Montreal", "Monza",
    "MoscowRaceway", "Norisring", "Nuerburgring", "Oschersleben", "Sakhir", "SaoPaulo", "Sepang",
    "Shanghai", "Silverstone", "Sochi", "Spa", "Spielberg", "Suzuka", "YasMarina", "Zandvoort",
    "skidpad"};

/* every result of a run at 17 digits, one line (digits=1) */
static void print_digits(const char *name, const sim_lap_result *r) {
  printf("DIGITS %s laps", name);
  for (int k = 0; k < r->laps; ++k) printf(" %.17g", r->lap_time[k]);
  printf(" obj %.17g top %.17g low %.17g dev %.17g shifts %d gears", r->objective, r->top_speed,
         r->min_speed, r->max_deviation, r->shifts);
  for (int k = 0; k < r->gears; ++k) printf(" %.17g %.17g", r->gear_distance[k], r->gear_time[k]);
  printf(" dist %.17g time %.17g retries %d steps %ld work %.17g %.17g %.17g %.17g %.17g %.17g "
         "final %.17g %d\n",
         r->distance, r->time, r->brake_retries, r->steps, r->work_traction, r->work_drag,
         r->work_brake, r->work_tyre_slip, r->shift_loss, r->kinetic_change, r->final_speed,
         r->final_gear);
}

int main(int argc, char **argv) {
  dogbox_ctx_init(NULL); /* turns GSL's abort handler off */
  const char *car_path = NULL;
  int digits = 0;
  const char *tracks[64];
  int n_tracks = 0;
  for (int k = 1; k < argc; ++k) {
    if (!strncmp(argv[k], "car=", 4)) car_path = argv[k] + 4;
    else if (!strncmp(argv[k], "digits=", 7)) digits = atoi(argv[k] + 7);
    else if (n_tracks < 64) tracks[n_tracks++] = argv[k];
  }
  /* the fits of eq. (147) computed, not read from the fit cache (unless
   * DOGBOX_CACHE_DIR says otherwise): bench_lapcmd times the cache */
  setenv("DOGBOX_CACHE_DIR", "", 0);
  design_car car;
  io_car_errors errs;
  if (io_car_load(car_path, NULL, 0, &car, NULL, &errs)) {
    fprintf(stderr, "%s\n", errs.lines[0]);
    return 1;
  }
  sim_engine *e;
  sim_lap *w;
  dogbox_error err;
  double c0 = now(CLOCK_PROCESS_CPUTIME_ID);
  if (sim_engine_create(&car.engine, &e, &err) ||
      sim_lap_create(e, &car.vehicle, &car.driver, &car.lap, &w, &err) ||
      sim_lap_set_gears(w, (int)car.accel_ratios_len, car.accel_ratios, &err)) {
    fprintf(stderr, "%s\n", err.msg);
    return 1;
  }
  char la[64];
  printf("workspace and constant-radius fits (eq. 147): %.3f s CPU (once per workspace) [load %s]\n",
         now(CLOCK_PROCESS_CPUTIME_ID) - c0, bench_loadavg(la, sizeof la));
  printf("%-16s %8s %9s %9s %9s %10s %8s\n", "track", "km", "wall_s", "cpu_s", "sim_s",
         "km/cpu_s", "result");
  char path[1024], msg[1300];
  dogbox_error te;
  /* the acceleration event on each shipped straight: dogbox's 75 m strip,
   * and AMZ's acceleration cone map (68 m of cones: shorter than the event,
   * so it is refused, as `dogbox accel` would) */
  static const char *STRAIGHTS[] = {"acceleration_75m", "acceleration"};
  static const char *LABEL[] = {"accel 75 m", "accel AMZ"};
  for (size_t k = 0; k < 2; ++k) {
    io_track_points tp;
    sim_track *t = NULL;
    sim_track_settings ts = car.track;
    ts.closed = 0;
    sim_lap_result r;
    if (io_track_resolve(STRAIGHTS[k], path, sizeof path, &te) || io_track_read(path, &tp, &te)) {
      fprintf(stderr, "%s\n", dogbox_error_text(&te, msg, sizeof msg));
      return 1;
    }
    int q = io_track_build(&tp, &ts, &t, &te);
    io_track_points_free(&tp);
    if (q) {
      dogbox_error_text(&te, msg, sizeof msg);
      printf("%-16s refused: %s\n", LABEL[k], msg);
      continue;
    }
    double t0 = now(CLOCK_MONOTONIC), p0 = now(CLOCK_PROCESS_CPUTIME_ID);
    int rc = sim_lap_accel(w, t, car.accel_distance, &r, NULL, NULL, &err);
    double wall = now(CLOCK_MONOTONIC) - t0, cpu = now(CLOCK_PROCESS_CPUTIME_ID) - p0;
    if (rc)
      printf("%-16s %s\n", LABEL[k], err.msg);
    else
      printf("%-16s %8.3f %9.4f %9.4f %9.2f %10.1f %.3f s, %.1f km/h, gear %d [load %s]\n",
             LABEL[k], r.distance / 1e3, wall, cpu, r.time, r.distance / 1e3 / cpu,
             r.lap_time[0], r.top_speed * 3.6, r.final_gear, bench_loadavg(la, sizeof la));
    if (!rc && digits) print_digits(LABEL[k], &r);
    sim_track_free(&t);
  }
  if (sim_lap_set_gears(w, (int)car.lap_ratios_len, car.lap_ratios, &err)) {
    fprintf(stderr, "%s\n", err.msg);
    return 1;
  }
  int n = n_tracks ? n_tracks : (int)(sizeof DEFAULT / sizeof DEFAULT[0]);
  double tot_km = 0, tot_cpu = 0, fs_km = 0, fs_cpu = 0;
  for (int k = 0; k < n; ++k) {
    const char *name = n_tracks ? tracks[k] : DEFAULT[k];
    io_track_points tp;
    sim_track *t = NULL;
    if (io_track_resolve(name, path, sizeof path, &te) || io_track_read(path, &tp, &te)) {
      printf("%-16s %s\n", name, dogbox_error_text(&te, msg, sizeof msg));
      continue;
    }
    sim_track_settings ts = car.track;
    /* Suzuka's figure of eight passes over itself on a bridge: a crossing
     * there is real (data/tracks/README.md), so the bench allows it */
    if (!strcmp(name, "Suzuka")) ts.allow_crossing = 1;
    int q = io_track_build(&tp, &ts, &t, &te);
    io_track_points_free(&tp);
    if (q) {
      printf("%-16s refused: %s\n", name, dogbox_error_text(&te, msg, sizeof msg));
      continue;
    }
    sim_lap_result r;
    double t0 = now(CLOCK_MONOTONIC), p0 = now(CLOCK_PROCESS_CPUTIME_ID);
    int rc = sim_lap_run(w, t, 4, &r, NULL, NULL, &err);
    double wall = now(CLOCK_MONOTONIC) - t0, cpu = now(CLOCK_PROCESS_CPUTIME_ID) - p0;
    if (rc) {
      printf("%-16s %8.3f %9.4f %9.4f %9s %10s %s\n", name, 4 * sim_track_length(t) / 1e3, wall,
             cpu, "-", "-", err.msg);
    } else {
      printf("%-16s %8.3f %9.4f %9.4f %9.2f %10.1f laps 2-4 %.3f s (lap 1 %.3f), %d brake "
             "corrections, %.2f steps per simulated step [load %s]\n",
             name, r.distance / 1e3, wall, cpu, r.time, r.distance / 1e3 / cpu, r.objective,
             r.lap_time[0], r.brake_retries, (double)r.steps * car.lap.dt / r.time,
             bench_loadavg(la, sizeof la));
      tot_km += r.distance / 1e3, tot_cpu += cpu;
      if (!strncmp(name, "FS", 2)) fs_km += r.distance / 1e3, fs_cpu += cpu;
      if (digits) print_digits(name, &r);
    }
    sim_track_free(&t);
  }
  if (tot_cpu > 0)
    printf("all finished runs: %.1f km in %.2f s CPU = %.1f km per CPU second; 4 laps of a 1 km "
           "track take %.3f s [load %s]\n",
           tot_km, tot_cpu, tot_km / tot_cpu, 4.0 / (tot_km / tot_cpu), bench_loadavg(la, sizeof la));
  /* Formula Student layouts are slower (more braking, more corrections)
   * than the circuits, so their rate is the honest one for the optimiser */
  if (fs_cpu > 0)
    printf("Formula Student layouts: %.1f km in %.2f s CPU = %.1f km per CPU second; 4 laps of a "
           "1 km FS track take %.3f s [load %s]\n",
           fs_km, fs_cpu, fs_km / fs_cpu, 4.0 / (fs_km / fs_cpu), bench_loadavg(la, sizeof la));
  sim_lap_free(&w);
  sim_engine_free(&e);
  return 0;
}
