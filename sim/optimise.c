/* optimise.c — the stochastic gear-ratio search of thesis §4 (eq. 196–206),
 * and the event points (the sensitivity: optimise_sensitivity.c) of eq. (1)–(3).
 *
 * The random numbers are GSL's (gsl_rng_mt19937, gsl_ran_beta); the
 * parallel evaluation is OpenMP. Nothing here knows what the objective is:
 * the caller's sim_opt_eval_fn runs lap or acceleration simulations.
 * SPDX-License-Identifier: GPL-3.0-or-later */
#include <gsl/gsl_randist.h>
#include <gsl/gsl_rng.h>
#include <math.h>
#include <omp.h>
#include <stdlib.h>
#include <string.h>

#include "internal.h"
#include "parallel.h"
#include "sim.h"

void sim_opt_params_default(sim_opt_params *p) {
  memset(p, 0, sizeof *p);
  p->ratio_crit = 1.01;
  p->range = 0.15;
  p->exponent_rough = 1.0;
  p->exponent_precise = 2.0;
  p->evaluations = 400;
  p->rough_max = 120;
  p->stall_window = 48;
  p->stall_tol = 2e-4;
  p->batch = 8;
  p->seed = 1;
}

/* eq. (197) allows a step equal to ratio_crit: the comparison leaves 1e-9
 * for the rounding of a ratio computed as ratio_crit times the next (the
 * analytic optimum's steps sit exactly on it when U_max is low) */
#define CRIT_TOL (1 - 1e-9)

dogbox_status sim_opt_check_params(const sim_opt_params *p, dogbox_error *err) {
  if (p->gears < 1 || p->gears > SIM_MAX_GEARS) {
    return dogbox_fail(err, DOGBOX_BAD_INPUT, "the optimiser needs 1 to %d gears (got %d)",
                       SIM_MAX_GEARS, p->gears);
  }
  for (int k = 0; k < p->gears; ++k)
    if (!(p->start[k] > 0) || !isfinite(p->start[k]) ||
        (k && !(p->start[k - 1] / p->start[k] >= p->ratio_crit * CRIT_TOL))) {
      return dogbox_fail(err, DOGBOX_BAD_INPUT,
                  "the start ratios must be positive and each at least ratio_crit = %g times "
                  "the next (gear %d: %g)",
                  p->ratio_crit, k + 1, p->start[k]);
    }
  if (!(p->ratio_crit >= 1.0) || !(p->range > 0 && p->range < 1) ||
      !(p->exponent_rough > 0) || !(p->exponent_precise > 0)) {
    return dogbox_fail(err, DOGBOX_BAD_INPUT, "optimiser settings out of range: ratio_crit >= 1, "
                       "0 < range < 1, exponents > 0 are needed");
  }
  if (p->evaluations < 1 || p->rough_max < 1 || p->stall_window < 1 || p->batch < 1 ||
      !(p->stall_tol >= 0) || p->threads < 0) {
    return dogbox_fail(err, DOGBOX_BAD_INPUT, "optimiser settings out of range: evaluations, "
                       "rough_max, stall_window and batch must be >= 1, stall_tol >= 0, "
                       "threads >= 0");
  }
  return 0;
}

/* eq. (197) */
int sim_opt_feasible(const double *r, int gears, double crit) {
  for (int k = 0; k < gears; ++k) {
    if (!(r[k] > 0)) return 0;
    if (k && !(r[k - 1] / r[k] >= crit * CRIT_TOL)) return 0;
  }
  return 1;
}

/* One draw from [lo, hi] with mode at mean: eq. (205)/(206). The thesis
 * writes a with (i_max − i_mean) and β with (i_mean − i_min); the beta
 * density's mode (a−1)/(a+β−2) then sits at the mean's mirror image. Both of
 * its bound rules (199–201, 202–204) are symmetric about the mean, where the
 * two readings coincide; we attach a to (i_mean − i_min) so the mode is the
 * mean for any bounds. */
static double beta_draw(gsl_rng *rng, double lo, double mean, double hi, double expo) {
  if (!(hi > lo)) return mean;
  double a = 1 + 2 * expo * (mean - lo) / (hi - lo);
  double b = 1 + 2 * expo * (hi - mean) / (hi - lo);
  return lo + (hi - lo) * gsl_ran_beta(rng, a, b);
}

/* Bounds of gear k around mean[] in the precise phase, eq. (202)–(204): half
 * the smaller gap to a neighbour (the first and last gear have one). */
static void precise_bounds(const double *mean, int gears, int k, double range, double *lo,
                           double *hi) {
  double h = INFINITY;
  if (k > 0) h = fmin(h, 0.5 * (mean[k - 1] - mean[k]));
  if (k + 1 < gears) h = fmin(h, 0.5 * (mean[k] - mean[k + 1]));
  if (!isfinite(h)) h = 0.5 * range * mean[k]; /* one gear: half the rough range */
  *lo = mean[k] - h;
  *hi = mean[k] + h;
}

typedef struct {
  double r[SIM_MAX_GEARS];
  double obj;
  int ok;
  dogbox_error e;
} candidate;

/* One round on the threads: an evaluation (0.05–0.5 s of laps) pays for
 * the round's barrier many times over, and candidates are handed out one at
 * a time as threads come free, so a thread slowed by another process takes
 * fewer. The team is never larger than the round (the start point alone
 * runs on the calling thread), and par_threads() keeps it to one inside a
 * caller's parallel region. No BLAS is called here. */
static void evaluate_round(candidate *c, int n, int gears, sim_opt_eval_fn f, void *ctx,
                           int threads) {
  int nt = par_threads(threads, n);
#pragma omp parallel for schedule(dynamic, 1) num_threads(nt) if (nt > 1)
  for (int j = 0; j < n; ++j) {
    dogbox_error_clear(&c[j].e);
    double o = INFINITY;
    c[j].ok = f(ctx, omp_get_thread_num(), gears, c[j].r, &o, &c[j].e) == 0 && isfinite(o);
    if (c[j].ok == 0 && !c[j].e.msg[0])
      dogbox_fail(&c[j].e, DOGBOX_NUMERICAL, "the objective is not a finite number");
    c[j].obj = c[j].ok ? o : INFINITY;
  }
}

void sim_opt_result_free(sim_opt_result *r) {
  if (!r) return;
  free(r->history_best);
  free(r->history_objective);
  free(r->history_ratios);
  r->history_best = r->history_objective = r->history_ratios = NULL;
}

dogbox_status sim_opt_run(const sim_opt_params *p, sim_opt_eval_fn f, void *ctx,
                          sim_opt_progress_fn prog, void *prog_ctx, sim_opt_result *out,
                          dogbox_error *err) {
  memset(out, 0, sizeof *out);
  dogbox_status st = sim_opt_check_params(p, err);
  if (st) return st;
  const int m = p->gears, N = p->evaluations;
  out->history_best = malloc((size_t)N * sizeof(double));
  out->history_objective = malloc((size_t)N * sizeof(double));
  out->history_ratios = malloc((size_t)N * (size_t)m * sizeof(double));
  candidate *c = malloc((size_t)p->batch * sizeof *c);
  gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
  if (!out->history_best || !out->history_objective || !out->history_ratios || !c || !rng) {
    free(c);
    if (rng) gsl_rng_free(rng);
    sim_opt_result_free(out);
    return dogbox_fail(err, DOGBOX_NO_MEMORY, "out of memory");
  }
  gsl_rng_set(rng, p->seed);

  /* the start point first. One the car cannot drive (the simulation found
   * no solution: it left the track, spun, did not finish; or it diverged)
   * is a failed candidate like any other (issue 14): the search draws
   * around it all the same, and fails only when no candidate at all could
   * be driven. Any other failure of the start stops the search. */
  memcpy(c[0].r, p->start, (size_t)m * sizeof(double));
  evaluate_round(c, 1, m, f, ctx, p->threads);
  int start_undrivable = !c[0].ok && (c[0].e.status == DOGBOX_NO_SOLUTION ||
                                      c[0].e.status == DOGBOX_NUMERICAL);
  if (start_undrivable) {
    out->failed = 1;
    dogbox_error_text(&c[0].e, out->first_failure, sizeof out->first_failure);
    out->start_failed = 1;
  }
  if (!c[0].ok && !start_undrivable) {
    /* the start point's own failure, with its place: the search has no
     * point to start from */
    char text[DOGBOX_PLACE_MAX + DOGBOX_MSG_MAX];
    dogbox_error_text(&c[0].e, text, sizeof text);
    st = dogbox_fail(err, c[0].e.status ? c[0].e.status : DOGBOX_NUMERICAL,
                     "the start gearbox cannot be evaluated: %.480s", text);
    free(c);
    gsl_rng_free(rng);
    sim_opt_result_free(out);
    return st;
  }
  double best[SIM_MAX_GEARS], best_obj = c[0].obj;
  memcpy(best, p->start, sizeof best);
  out->start_objective = best_obj;
  int n = 0;
  out->history_best[n] = out->history_objective[n] = best_obj;
  memcpy(out->history_ratios, p->start, (size_t)m * sizeof(double));
  ++n;

  int precise = 0, phase_start = 0; /* index of the phase's first evaluation */
  const double *mean = p->start;    /* eq. (200); in the precise phase eq. (203): the best */
  int free_gears = p->fix_last ? m - 1 : m;
  while (n < N) {
    if (prog && prog(prog_ctx, n, N, best_obj)) {
      free(c);
      gsl_rng_free(rng);
      sim_opt_result_free(out);
      return dogbox_fail(err, DOGBOX_CANCELLED, "the search was cancelled after %d evaluations",
                         n);
    }
    int nb = p->batch < N - n ? p->batch : N - n;
    if (!precise && p->rough_max - n < nb) nb = p->rough_max - n; /* the rough share is exact */
    /* draw the round in the calling thread: the stream does not depend on
     * how the evaluations are spread over threads */
    for (int j = 0; j < nb; ++j) {
      int tries = 0;
      do {
        if (++tries > 10000) {
          dogbox_fail(err, DOGBOX_NO_SOLUTION,
                      "no gearbox satisfying eq. (197) (each ratio at least %g times the "
                      "next) could be drawn around %g..%g in 10000 tries",
                      p->ratio_crit, mean[0], mean[m - 1]);
          free(c);
          gsl_rng_free(rng);
          sim_opt_result_free(out);
          return DOGBOX_NO_SOLUTION;
        }
        for (int k = 0; k < m; ++k) {
          if (k >= free_gears) {
            c[j].r[k] = p->start[k];
            continue;
          }
          double lo, hi;
          if (!precise) {
            lo = (1 - p->range) * mean[k]; /* eq. (199) */
            hi = (1 + p->range) * mean[k]; /* eq. (201) */
          } else {
            precise_bounds(mean, m, k, p->range, &lo, &hi);
          }
          c[j].r[k] = beta_draw(rng, lo, mean[k], hi, precise ? p->exponent_precise
                                                              : p->exponent_rough);
        }
        if (!sim_opt_feasible(c[j].r, m, p->ratio_crit)) ++out->rejected;
      } while (!sim_opt_feasible(c[j].r, m, p->ratio_crit));
    }
    evaluate_round(c, nb, m, f, ctx, p->threads);
    for (int j = 0; j < nb; ++j, ++n) {
      if (!c[j].ok) {
        if (!out->failed++)
          dogbox_error_text(&c[j].e, out->first_failure, sizeof out->first_failure);
      } else if (c[j].obj < best_obj) {
        best_obj = c[j].obj;
        memcpy(best, c[j].r, (size_t)m * sizeof(double));
      }
      out->history_best[n] = best_obj;
      out->history_objective[n] = c[j].obj;
      memcpy(out->history_ratios + (size_t)n * (size_t)m, c[j].r, (size_t)m * sizeof(double));
    }
    if (precise) {
      mean = best; /* eq. (203), renewed every round */
    } else {
      /* the rough phase ends when it stalls or has used its share */
      int done = n - phase_start;
      int stalled = done >= p->stall_window &&
                    out->history_best[n - p->stall_window] - best_obj <=
                        p->stall_tol * fabs(best_obj);
      if (stalled || n >= p->rough_max) {
        precise = 1;
        phase_start = n;
        out->rough_evaluations = n;
        mean = best;
      }
    }
    if (precise && n - phase_start >= p->stall_window &&
        out->history_best[n - p->stall_window] - best_obj <= p->stall_tol * fabs(best_obj))
      break; /* the precise phase stalled too: the search is over */
  }
  if (!precise) out->rough_evaluations = n;
  if (!isfinite(best_obj)) {
    st = dogbox_fail(err, DOGBOX_NO_SOLUTION,
                     "none of the %d candidates could be driven (the start's failure: %.400s)", n,
                     out->first_failure);
    free(c);
    gsl_rng_free(rng);
    sim_opt_result_free(out);
    return st;
  }
  if (prog) (void)prog(prog_ctx, n, N, best_obj); /* the end: nothing left to cancel */
  out->evaluations = n;
  out->objective = best_obj;
  memcpy(out->ratios, best, (size_t)m * sizeof(double));
  free(c);
  gsl_rng_free(rng);
  return 0;
}

/* ----------------------------------------------------------------- points */

/* eq. (1)–(3): score = P (k t_min / t_team − 1) / (k − 1) + P_min, with the
 * rules' floor for a time beyond k × t_min. */
static double points(double t_team, double t_min, double k, double P, double P_min) {
  if (!(t_team > 0) || !(t_min > 0)) return NAN;
  double tm = fmin(t_min, t_team);
  double s = P * (k * tm / t_team - 1) / (k - 1);
  return (s > 0 ? s : 0) + P_min;
}
double sim_points_acceleration(double t, double tmin) { return points(t, tmin, 1.5, 71.5, 3.5); }
double sim_points_autocross(double t, double tmin) { return points(t, tmin, 1.25, 95.5, 4.5); }
double sim_points_endurance(double t, double tmin) { return points(t, tmin, 1.333, 300, 25); }
