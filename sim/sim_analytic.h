/* sim_analytic.h — the analytical gear-ratio optimum of thesis §2.2
 * (eq. 4–30) and the launch-ability first gear of eq. (208).
 * SPDX-License-Identifier: GPL-3.0-or-later */
#ifndef DOGBOX_SIM_ANALYTIC_H
#define DOGBOX_SIM_ANALYTIC_H

#include "sim_engine.h"
#include "sim_vehicle.h"

DOGBOX_BEGIN_DECLS

/* ------------------------------------------------ the analytical optimum, §2.2 */

/* What the optimiser minimises. Eq. (21) alone starts the straight at
 * n_start in first gear, i.e. at the speed u = w_start R / i_1 that the launch
 * reached: it rewards a small first gear for a head start it does not pay for,
 * and its minimum for few gears is a first gear next to the last. The launch
 * plus eq. (21) is the time from standstill to U_max, which is what the
 * acceleration event measures. */
typedef enum {
  SIM_OBJECTIVE_ACCEL_TIME = 0, /* launch + ΔT: standstill to U_max (default) */
  SIM_OBJECTIVE_DELTA_T = 1     /* ΔT of eq. (21) alone, as the thesis writes it */
} sim_analytic_objective;
/* "accel_time", "delta_t" (the car file's names); NULL outside */
const char *sim_analytic_objective_name(sim_analytic_objective o);

/* How the optimum is searched. Ipopt (default) uses eq. (24)'s exact
 * gradient from three starts, with GSL's Nelder-Mead simplex as the fallback
 * when it converges from none; `simplex` uses the derivative-free simplex
 * alone, from the same starts (for an engine table whose kinks stop Ipopt's
 * line search, and to check one solver against the other). */
typedef enum {
  SIM_ANALYTIC_IPOPT = 0,  /* Ipopt, simplex fallback (default) */
  SIM_ANALYTIC_SIMPLEX = 1 /* GSL nmsimplex2 only */
} sim_analytic_solver;
/* "ipopt", "simplex" (the car file's names); NULL outside */
const char *sim_analytic_solver_name(sim_analytic_solver s);

typedef struct {
  sim_analytic_objective objective;
  double wheel_torque_max; /* T_r,max at the rear wheels, N·m (eq. 207 or given) */
  double u_max;            /* U_max: speed at n_max in the last gear, m/s */
  double ratio_crit;       /* eq. (197): i_k / i_k+1 >= ratio_crit, > 1 */
  sim_analytic_solver solver; /* last, so that {objective, T, U, crit} still reads */
} sim_analytic_params;

typedef enum {
  SIM_START_EQ27 = 0,   /* T(n_start) = T_r,max / i_1 */
  SIM_START_AT_MAX = 1, /* i_1 too large: T_r,max / i_1 < T(n_max) */
  SIM_START_AT_PEAK = 2 /* i_1 too small: T_r,max / i_1 > T(n_Tmax) */
} sim_start_case;
/* "eq. (27)", "n_max", "n_Tmax"; NULL outside */
const char *sim_start_case_name(sim_start_case c);

/* One straight-line acceleration with given total ratios (eq. 21). */
typedef struct {
  int gears;
  double ratio[SIM_MAX_GEARS];     /* total ratios i_k, eq. (100), first gear first */
  double w_start;                  /* n_start, rad/s, eq. (27) */
  sim_start_case start_case;
  double w_upshift[SIM_MAX_GEARS]; /* n_2,k for k < m, rad/s */
  int upshift_eq14[SIM_MAX_GEARS]; /* 1: eq. (14) root with (15); 0: n_max */
  double delta_t;  /* ΔT of eq. (21), s */
  double launch_t; /* clutch launch to n_start in first gear, s */
  double accel_t;  /* launch_t + delta_t: standstill to U_max, s */
  double dlaunch_di1; /* ∂launch_t/∂i_1, s (only when a gradient was asked for) */
  /* Largest wheel torque i_k T(w) over each gear's full-throttle range, N·m.
   * Eq. (4) assumes the tyres carry it; above T_r,max they would not. */
  double wheel_torque_peak[SIM_MAX_GEARS];
} sim_analytic_eval;

/* f_k(w) = dw/dt in gear ratio i at full load, rad/s², eq. (7) in rad/s. */
double sim_analytic_f(const sim_engine *e, const sim_vehicle_params *v, double i, double w);
/* ∂f_k/∂i_k, eq. (24) in rad/s. */
double sim_analytic_df_di(const sim_engine *e, const sim_vehicle_params *v, double i, double w);

/* Evaluates eq. (21) and the launch for ratios[0..gears-1] (strictly
 * decreasing, positive). Upshift speeds follow eq. (14) with condition (15),
 * n_start eq. (27) with its two edge cases; the last gear runs to the engine
 * speed of U_max. If grad is not NULL it receives ∂ΔT/∂i_k for k = 1..m
 * (eq. 22, 25, 29) and out->dlaunch_di1 the launch's share. Fails (with the gear named) if the car cannot accelerate
 * over a required speed range, e.g. drag exceeds drive before U_max. */
dogbox_status sim_analytic_evaluate(const sim_engine *e, const sim_vehicle_params *v,
                                    const sim_analytic_params *p, int gears, const double *ratios,
                                    sim_analytic_eval *out, double *grad, dogbox_error *err);

/* The shift speeds alone: n_start of eq. (27) (with its two edge cases) for
 * the wheel torque T_r,max, and the upshift speeds n_2,k of eq. (14) with
 * condition (15) (n_max where it has no root), each searched from the gear's
 * entry speed (n_start, then eq. 11). Eq. (14) holds the wheel force across
 * the shift and involves neither drag nor U_max (§2.2: "the selection of
 * shift speeds becomes independent from the aerodynamic drag"), so these
 * exist for a gearbox whose last gear cannot reach U_max, where
 * sim_analytic_evaluate fails; the lap simulator upshifts at them (§3.5).
 * w_upshift[gears-1] is left alone. */
dogbox_status sim_analytic_shift_speeds(const sim_engine *e, double wheel_torque_max, int gears,
                                        const double *ratios, double *w_start,
                                        sim_start_case *start_case, double *w_upshift,
                                        int *upshift_eq14, dogbox_error *err);

/* The speed–time history of an evaluated run, for plots: n points spread
 * over the launch and each gear (vertical steps at the shifts are implied by
 * consecutive points of equal time). t in s, u in m/s, w engine speed rad/s.
 * Returns the number of points written (at most n), or -1 with err. */
int sim_analytic_trace(const sim_engine *e, const sim_vehicle_params *v,
                       const sim_analytic_params *p, const sim_analytic_eval *ev, int n,
                       double *t, double *u, double *w, dogbox_error *err);

/* Last total ratio from U_max, eq. (30): i_m = w_max R_e / U_max. */
double sim_analytic_last_ratio(const sim_engine *e, const sim_vehicle_params *v,
                               const sim_analytic_params *p);

typedef struct {
  sim_analytic_eval best;
  int ipopt_status;   /* Ipopt's ApplicationReturnStatus of the best start */
  int iterations;     /* Ipopt iterations summed over the starts */
  int evaluations;    /* evaluations of eq. (21) */
  int simplex;        /* 1: the best point is GSL's Nelder-Mead simplex on the same
                       * objective and bounds (asked for, or Ipopt converged from
                       * no start) */
  int steps_at_ratio_crit; /* steps i_k / i_k+1 within 1e-4 of ratio_crit */
  char note[320];     /* why, and the key to change, when steps sit on ratio_crit
                       * (or the simplex was used); empty otherwise */
} sim_analytic_result;

/* Ipopt's name for one of its ApplicationReturnStatus values. */
const char *sim_ipopt_status_text(int status);

/* Ratios i_1..i_m-1 minimising p->objective (launch + ΔT of eq. 21, or ΔT
 * alone) with i_m from eq. (30), subject
 * to i_k / i_k+1 >= ratio_crit (eq. 197/198), solved by Ipopt (C interface)
 * with the analytical gradient. gears = 1 gives i_1 = i_m. Ipopt 3.11 with
 * MUMPS is not known to be re-entrant: call this from one thread at a time. */
dogbox_status sim_analytic_optimum(const sim_engine *e, const sim_vehicle_params *v,
                                   const sim_analytic_params *p, int gears,
                                   sim_analytic_result *out, dogbox_error *err);

/* The first gear that lets a driver pull away without stalling, eq. (208):
 * with the engine at w_disengaged and the clutch engaged against the torque
 * impulse ∫T dt (N·m·s), the coupled speed equals the idle speed. Fails if no
 * ratio reaches idle (impulse and flywheel cannot bring the car to idle). */
dogbox_status sim_launch_first_gear_ratio(const sim_engine *e, const sim_vehicle_params *v,
                                          double w_disengaged, double torque_impulse,
                                          double *i1_out, dogbox_error *err);

DOGBOX_END_DECLS
#endif
