/* design_ratios.h — the ratio steps of the design pipeline: the analytical
 * optimum (thesis §2.2), the stochastic optimum on the tracks (§4, eq.
 * 196–206) with its sensitivity and the comparison with the baseline gearbox
 * on every event (Table 16, eq. 1–3), §4's whole procedure, the tooth counts
 * (§5.6, Table 14, §7.1) and the gear-usage spectrum of a gearbox (§5.5) that
 * ISO 6336-6 rates.
 *
 * Every step has the shape
 *   dogbox_status design_X(dogbox_ctx *ctx, const design_car *car,
 *                          const design_X_in *in, design_X_result *out);
 * it returns DOGBOX_OK or a status with ctx->error filled (ctx may not be
 * NULL), reports progress through ctx, and writes no file. A result that owns
 * memory has a design_X_free (accepts a zeroed or freed result).
 * SPDX-License-Identifier: GPL-3.0-or-later */
#ifndef DOGBOX_DESIGN_RATIOS_H
#define DOGBOX_DESIGN_RATIOS_H

#include "design_car.h"
#include "strength.h"

DOGBOX_BEGIN_DECLS

/* ------------------------------------------------------------ the tracks */

/* A track a step drives on: a sim track built with the car's track.*
 * settings (closed), and the name the car or the caller gives it. io_track.h
 * loads them from the shipped tracks or from files. */
typedef struct {
  const char *name;
  const sim_track *track;
} design_track;

typedef struct {
  int n;
  design_track track[DESIGN_MAX_TRACKS];
  const sim_track *accel; /* the straight of the acceleration event (open) */
} design_tracks;

/* ------------------------------------------------- the analytical optimum */

typedef struct {
  int gears_min, gears_max; /* gearbox sizes; 0, 0: the car's analytic.gears_min..max */
} design_analytic_in;

typedef struct {
  sim_engine *engine;          /* the car's engine, owned (read-only) */
  sim_analytic_params params;
  int wheel_torque_from_eq207; /* 0: T_r,max given in the car */
  double launch_first_gear_ratio; /* eq. (208) */
  int gears_min, gears_max;
  sim_analytic_result result[SIM_MAX_GEARS + 1]; /* index = gear count */
  double rolling_radius;       /* R_e, m */
  double seconds;              /* wall time of the optimisation */
} design_analytic_result;

/* The optimum of eq. (21) (or launch + eq. 21, analytic.objective) for every
 * size, T_r,max from the car or eq. (207), the eq. (208) first gear. */
dogbox_status design_analytic(dogbox_ctx *ctx, const design_car *car,
                              const design_analytic_in *in, design_analytic_result *out);
void design_analytic_free(design_analytic_result *r);

/* ------------------------------------------------ the stochastic optimum */

/* What a search evaluates: the acceleration event, one track (its index in
 * the tracks), or every track combined by eq. (196). */
typedef enum { DESIGN_TARGET_ACCEL = -2, DESIGN_TARGET_ALL = -1 } design_target;

/* One gearbox judged on every event (thesis Table 16). */
typedef struct {
  double accel_s;                          /* 75 m time */
  double accel_top_kmh;
  double lap_s[DESIGN_MAX_TRACKS];         /* mean of laps 2..N */
  double first_lap_s[DESIGN_MAX_TRACKS];   /* lap 1 from standstill: the autocross run */
  int double_shift[DESIGN_MAX_TRACKS];     /* eq. (123) rule used: 1 = 2·Δt_shift */
  double downshift_rpm[DESIGN_MAX_TRACKS][SIM_MAX_GEARS]; /* n_1,k, k = 2..m (index k-1; [0] = 0) */
  double combined_s;                       /* geometric mean of lap_s: eq. (196) */
  double points_accel, points_autocross, points_endurance; /* eq. (1)–(3), summed over tracks */
  /* an event the gearbox cannot be driven in (issue 14): its times are NaN,
   * it is left out of combined_s and the points, and the message says why
   * ("" when it was driven) */
  char accel_failed[DESIGN_FAILED_MAX];
  char lap_failed[DESIGN_MAX_TRACKS][DESIGN_FAILED_MAX];
  int n_failed;
} design_judgement;

typedef struct {
  const design_tracks *tracks;
  int target;          /* design_target or a track index */
  int gears;           /* 0: the car's optimiser.gears */
  const double *start; /* NULL: the analytic optimum of eq. (21) with eq. (30) */
  int sensitivity;     /* 1: each ratio's range over the gearboxes within
                        * optimiser.sensitivity_loss of the best */
  int judge;           /* 1: the optimum and the car's baseline.ratios on every event */
} design_optimise_in;

typedef struct {
  int gears, target, n_tracks;
  int threads; /* the rounds' team: ctx->threads, else optimiser.threads, else OpenMP's
                * default; 1 inside a caller's parallel region (a round of fewer
                * candidates uses as many) */
  char track_name[DESIGN_MAX_TRACKS][DESIGN_NAME_MAX];
  double start[SIM_MAX_GEARS];
  sim_opt_result search;       /* the optimum, its objective and the history */
  int have_sensitivity;
  /* the near-optimal set's extent per ratio (sim_opt_sensitivity): lo/hi and
   * sensitivity_evaluations repeat sens.lo, sens.hi and sens.evaluations */
  double lo[SIM_MAX_GEARS], hi[SIM_MAX_GEARS];
  int sensitivity_evaluations;
  sim_opt_sensitivity_result sens;
  int have_judgement;
  design_judgement optimum, baseline;
} design_optimise_result;

/* One search (sim_opt_run) of the optimiser.* settings on the lap
 * simulations of the tracks. A candidate the car cannot drive counts as
 * failed, the start included (issue 14); DOGBOX_NO_SOLUTION when none can
 * be driven. An event the judged gearboxes (optimum, baseline) cannot be
 * driven in is recorded in their judgement (accel_failed, lap_failed). */
dogbox_status design_optimise(dogbox_ctx *ctx, const design_car *car,
                              const design_optimise_in *in, design_optimise_result *out);
void design_optimise_free(design_optimise_result *r);

/* Thesis §4's procedure: the acceleration event from the analytic optimum
 * (optimiser.accel_gears) → each track alone from that result → the
 * per-track ratios merged (closer than optimiser.merge_tolerance: one gear,
 * the last gear common) → every track by eq. (196). */
#define DESIGN_MAX_STEPS (DESIGN_MAX_TRACKS + 3)
typedef struct {
  const char *what;            /* "accel", "track", "merge", "combined" */
  int track;                   /* "track": the index */
  int gears;
  double start[SIM_MAX_GEARS]; /* not for "merge" */
  double ratios[SIM_MAX_GEARS];
  double start_objective, objective; /* s */
  int evaluations, failed;
} design_procedure_step;

typedef struct {
  const design_tracks *tracks; /* at least one */
} design_procedure_in;

typedef struct {
  int n_steps;
  design_procedure_step step[DESIGN_MAX_STEPS];
  design_optimise_result final; /* the combined search, judged; the sensitivity if asked */
} design_procedure_result;

/* in->tracks; the final step is judged, with the sensitivity when sensitivity is 1. */
dogbox_status design_procedure(dogbox_ctx *ctx, const design_car *car,
                               const design_procedure_in *in, int sensitivity,
                               design_procedure_result *out);
void design_procedure_free(design_procedure_result *r);

/* ------------------------------------------------------- the tooth counts */

typedef struct {
  const double *ratios; /* total ratios, first gear first */
  int n;
  int launch_gear; /* add the eq. (208) gear below the others when they do not reach it */
  int free_first;  /* 0: keep gearbox.first_pair_teeth on the lowest gear (§7.1) */
  int pair_check;  /* 1: each pair must pass the §7.3 free-module design checks */
} design_teeth_in;

typedef struct {
  design_teeth_in opt;                      /* as given (ratios not kept) */
  int gears;
  double target[GEARTOOTH_TEETH_MAX_GEARS]; /* the ratios searched for, launch gear first if added */
  double launch_ratio;                      /* eq. (208), NAN unless asked for */
  int launch_added;
  geartooth_teeth_params params;            /* as used (params.ratios points at target) */
  geartooth_teeth_result result;
  int primary[2];                           /* driving, driven teeth */
  /* design_teeth_rows: the rows for the car and what was changed in them */
  int have_rows;
  design_gear_pair pairs[DESIGN_MAX_PAIRS];
  char body_changes[1500];                  /* "" if no body had to change */
} design_teeth_result;

/* The final drive and one pair per gear nearest the ratios (§5.6, exact
 * search over every final drive), the stock first pair on the lowest gear.
 * Refuses with DOGBOX_BAD_INPUT (ratios not decreasing, empty ranges, a
 * fixed pair outside them) or DOGBOX_NO_SOLUTION (no pair in the module
 * range, no assignment that keeps the order); the launch gear's own failure
 * has the place "the launch gear (eq. 208)". */
dogbox_status design_teeth(dogbox_ctx *ctx, const design_car *car, const design_teeth_in *in,
                           design_teeth_result *out);

/* The car's gears.pairs rows for the chosen teeth: the file's x1, face width
 * and bodies row by row, the last row's beyond it; a body whose dogs or
 * pockets do not fit the new teeth is checked as a plain web and
 * t->body_changes says so. Fails (the place names the gear) when a gear does
 * not fit even so. */
dogbox_status design_teeth_rows(dogbox_ctx *ctx, const design_car *car, design_teeth_result *t);

/* The car with the teeth adopted: its lap.ratios, gears.pairs (the rows of
 * design_teeth_rows if made, else the file's with the new teeth) and
 * strength.final_drive_teeth are those of t, its strength.usage_share
 * dropped (a spectrum replaces it). */
void design_teeth_adopt(const design_teeth_result *t, design_car *car);

/* ------------------------------------------------- the gear-usage spectrum */

#define DESIGN_USAGE_T_CLASSES 10 /* engine-torque classes from 0 to the curve's peak */
#define DESIGN_USAGE_W_CLASSES 15 /* engine-speed classes from n_min to n_max */

typedef struct {
  const design_tracks *tracks; /* lap.laps laps of each */
  int gears;
  const double *ratios;        /* total ratios, first gear first */
} design_usage_in;

typedef struct {
  int gears;
  double ratios[SIM_MAX_GEARS];
  int n_tracks;
  double distance, time;   /* recorded: laps 1..N of every track, m and s */
  double gear_distance[SIM_MAX_GEARS], gear_time[SIM_MAX_GEARS]; /* shares of the above */
  double T_edges[DESIGN_USAGE_T_CLASSES + 1]; /* N·m, crankshaft (wheel-referred, eq. 95) */
  double w_edges[DESIGN_USAGE_W_CLASSES + 1]; /* rad/s */
  /* [gear][torque class][speed class]: time (s) and crankshaft revolutions
   * under load (T > 0); time without drive torque (upshift cut, braking,
   * coasting) is counted apart */
  double t[SIM_MAX_GEARS][DESIGN_USAGE_T_CLASSES][DESIGN_USAGE_W_CLASSES];
  double rev[SIM_MAX_GEARS][DESIGN_USAGE_T_CLASSES][DESIGN_USAGE_W_CLASSES];
  double t_unloaded[SIM_MAX_GEARS];
  double lap_objective[DESIGN_MAX_TRACKS]; /* s: each track's mean of laps 2..N (NaN: failed) */
  /* a track the gearbox cannot be driven on is left out of the spectrum
   * (issue 14); the message says why ("" when it was driven) */
  char failed[DESIGN_MAX_TRACKS][DESIGN_FAILED_MAX];
  int n_failed;
  /* per track and gear (0-based): downshifts into it in the laps, and 1 when
   * eq. (123) puts its downshift speed below idle (sim_lap_result) */
  int downshifts_into[DESIGN_MAX_TRACKS][SIM_MAX_GEARS];
  int downshift_below_idle[SIM_MAX_GEARS];
  double w_upshift[SIM_MAX_GEARS]; /* the lap's upshift speed out of gear k+1 (eq. 14, 15), rad/s */
} design_usage_result;

/* The laps of every track (all of them, the first with its standing start:
 * the only place most first gears work) recorded at every step: per gear the
 * shares of distance and time and the load spectrum. */
dogbox_status design_usage(dogbox_ctx *ctx, const design_car *car, const design_usage_in *in,
                           design_usage_result *out);
/* Whether the spectrum holds anything (at least one track was driven). */
static inline int design_usage_ok(const design_usage_result *u) { return u->distance > 0; }

/* The ISO 6336-6 spectrum of gear k's pinion (input shaft, behind the primary
 * drive: torque × i_p, speed / i_p) for the car's service distance ×
 * safety: each loaded class at its upper torque edge and its
 * revolution-weighted speed, revolutions scaled from the recorded distance.
 * Returns the number of bins written (at most max). */
size_t design_usage_bins(const design_usage_result *u, const design_car *car, int k,
                         strength_bin *bins, size_t max);

DOGBOX_END_DECLS

#endif
