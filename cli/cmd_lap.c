/* cmd_lap.c — see cmd_lap.h.
 * SPDX-License-Identifier: GPL-3.0-or-later */
#include "cli_value.h"
#include "input_error.h"
#include "results.h"
#include "cli_table.h"
#include "cmd_lap.h"
#include "progress.h"

#include <errno.h>
#include <jansson.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define RPM SIM_RPM_TO_RAD_S

#define bad(...) cli_input_error("dogbox", __VA_ARGS__)

static int load(const cli_args *a, design_car *car) {
  return io_car_load_or_report(a->car, a->sets, a->n_sets, car, NULL, stderr);
}

/* --ratios (parsed, strictly decreasing, by the table), else the car's */
static int get_ratios(const cli_args *a, const double *def, size_t ndef, double *r, int *n) {
  const cli_value *v = cli_get(a, "--ratios");
  if (v->given) {
    for (int k = 0; k < v->n; ++k) r[k] = v->list[k];
    *n = v->n;
    return 0;
  }
  for (size_t k = 0; k < ndef; ++k) r[k] = def[k];
  *n = (int)ndef;
  for (int k = 1; k < *n; ++k)
    if (!(r[k] < r[k - 1])) return bad("the car file's ratios must decrease strictly");
  return 0;
}

/* ---------------------------------------------------------------- common */

typedef struct {
  design_car car;
  sim_engine *engine;
  sim_lap *ws;
  sim_track *track;
  double ratios[SIM_MAX_GEARS];
  int gears;
  char track_path[1024];
} session;

static void session_free(session *s) {
  sim_lap_free(&s->ws);
  sim_engine_free(&s->engine);
  sim_track_free(&s->track);
}

/* loads the car, the track and the gearbox; returns 0 or an exit status */
static int prepare(const cli_args *a, const char *track, int closed, session *s) {
  int rc;
  if ((rc = load(a, &s->car))) return rc;
  /* the car file's gearbox for the event, unless --ratios gives one */
  const double *def = closed ? s->car.lap_ratios : s->car.accel_ratios;
  size_t ndef = closed ? s->car.lap_ratios_len : s->car.accel_ratios_len;
  if ((rc = get_ratios(a, def, ndef, s->ratios, &s->gears))) return rc;
  char err[DOGBOX_PLACE_MAX + DOGBOX_MSG_MAX];
  dogbox_error te;
  dogbox_status st;
  /* a refusal exits 2, a lack of memory 1 */
  if ((st = io_track_load(&s->car, track, closed, &s->track, s->track_path, sizeof s->track_path,
                          &te)))
    return cli_failure("dogbox", st, "%s", dogbox_error_text(&te, err, sizeof err));
  dogbox_error e;
  if ((st = sim_engine_create(&s->car.engine, &s->engine, &e)))
    return cli_failure("dogbox", st, "%s", e.msg);
  if ((st = sim_lap_create(s->engine, &s->car.vehicle, &s->car.driver, &s->car.lap, &s->ws, &e)))
    return cli_failure("dogbox", st, "%s", e.msg);
  if (sim_lap_set_gears(s->ws, s->gears, s->ratios, &e)) {
    fprintf(stderr, "dogbox: cannot set up the gearbox: %s\n", e.msg);
    return 1;
  }
  return 0;
}

/* writes the kept telemetry and its sidecar for `lap` and `accel` alike and frees it;
 * returns 0, or 1 after saying why on stderr */
static int write_telemetry(const char *who, const char *path, io_telemetry *tel, double length_m,
                           int laps, const char *track) {
  char side[1100];
  dogbox_error e;
  io_telemetry_sidecar(path, side, sizeof side);
  dogbox_status st = tel->oom ? dogbox_fail(&e, DOGBOX_NO_MEMORY, "out of memory")
                              : io_telemetry_write(path, side, tel->s, tel->n, length_m, laps,
                                                   track, &e);
  io_telemetry_free(tel);
  if (st) {
    fprintf(stderr, "%s: %s\n", who, e.msg);
    return 1;
  }
  const char *wrote[2] = {path, side};
  cli_print_written(who, wrote, 2);
  return 0;
}

/* ------------------------------------------------------------------ lap */

int cmd_lap(int argc, char **argv) {
  cli_args a;
  int rc;
  if ((rc = cli_parse(cli_command_named("lap"), argc, argv, &a)) != CLI_GO) return rc;
  const char *track = cli_text(&a, "--track"), *telemetry = cli_text(&a, "--telemetry");
  if (!track) return bad("lap needs --track NAME|FILE");
  int laps = (int)cli_arg_number(&a, "--laps", 0);
  session s = {0};
  if ((rc = prepare(&a, track, 1, &s))) {
    session_free(&s);
    return rc;
  }
  if (!laps) laps = s.car.lap_laps;
  io_telemetry tel = {0};
  sim_lap_result r;
  dogbox_error e;
  if (sim_lap_run(s.ws, s.track, laps, &r, telemetry ? io_telemetry_keep : NULL, &tel, &e)) {
    fprintf(stderr, "dogbox lap: %s (track %s)\n", e.msg, s.track_path);
    io_telemetry_free(&tel);
    session_free(&s);
    return 1;
  }
  if (telemetry && write_telemetry("dogbox lap", telemetry, &tel, sim_track_length(s.track), r.laps,
                                    track)) {
    session_free(&s);
    return 1;
  }
  io_telemetry_free(&tel);
  if ((rc = cli_json("dogbox lap", io_json_lap(&r), 0, cli_flag(&a, "--json")))) {
    session_free(&s);
    return rc;
  }
  if (!cli_flag(&a, "--json")) {
    printf("track %s: racing line %.1f m, %d laps, %d gears\n", s.track_path,
           sim_track_length(s.track), r.laps, r.gears);
    for (int k = 0; k < r.laps; ++k) printf("  lap %d  %8.3f s\n", k + 1, r.lap_time[k]);
    printf("objective (mean of laps 2..%d): %.3f s\n", r.laps, r.objective);
    printf("speed %.1f to %.1f km/h, largest deviation from the racing line %.2f m, %d shifts, "
           "%d braking-point corrections\n",
           r.min_speed * 3.6, r.top_speed * 3.6, r.max_deviation, r.shifts, r.brake_retries);
    printf("  gear  ratio   distance  time\n");
    for (int k = 0; k < r.gears; ++k)
      printf("  %4d  %6.3f  %7.1f%%  %5.1f%%\n", k + 1, s.ratios[k], 100 * r.gear_distance[k],
             100 * r.gear_time[k]);
  }
  session_free(&s);
  return 0;
}

/* ---------------------------------------------------------------- accel */

int cmd_accel(int argc, char **argv) {
  cli_args a;
  int rc;
  if ((rc = cli_parse(cli_command_named("accel"), argc, argv, &a)) != CLI_GO) return rc;
  const char *telemetry = cli_text(&a, "--telemetry");
  session s = {0};
  if ((rc = prepare(&a, "acceleration_75m", 0, &s))) {
    session_free(&s);
    return rc;
  }
  io_telemetry tel = {0};
  sim_lap_result r;
  dogbox_error e;
  if (sim_lap_accel(s.ws, s.track, s.car.accel_distance, &r,
                    telemetry ? io_telemetry_keep : NULL, &tel, &e)) {
    fprintf(stderr, "dogbox accel: %s\n", e.msg);
    io_telemetry_free(&tel);
    session_free(&s);
    return 1;
  }
  /* issue 14: the same columns as `dogbox lap --telemetry` */
  if (telemetry && write_telemetry("dogbox accel", telemetry, &tel, s.car.accel_distance, 1,
                                   s.track_path)) {
    session_free(&s);
    return 1;
  }
  io_telemetry_free(&tel);
  if ((rc = cli_json("dogbox accel", io_json_accel(&r), 0, cli_flag(&a, "--json")))) {
    session_free(&s);
    return rc;
  }
  if (!cli_flag(&a, "--json")) {
    printf("acceleration, %.0f m from standstill, %d gears:\n", s.car.accel_distance, s.gears);
    printf("  time %.3f s, %.1f km/h at the finish in gear %d, %d shifts\n", r.lap_time[0],
           r.top_speed * 3.6, r.final_gear, r.shifts);
  }
  session_free(&s);
  return 0;
}
