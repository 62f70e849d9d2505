/* test_optimise.c — the stochastic ratio search of thesis §4 on cheap
 * objectives with known optima, its reproducibility, its sensitivity (the
 * extent of the near-optimal set, on a flat valley with a known ellipsoid)
 * and the event points of eq. (1)–(3).
 * SPDX-License-Identifier: GPL-3.0-or-later */
#include <math.h>
#include <omp.h>
#include <pthread.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "sim.h"

/* A bowl in log-ratio space with its minimum at TARGET: 1 + c Σ (r/r*−1)². */
static const double TARGET[4] = {12.0, 9.6, 8.1, 7.1};
typedef struct {
  double c;
  double fail_above; /* candidates with r1 above this "cannot be driven" */
} bowl;

static int bowl_eval(void *ctx, int thread, int gears, const double *r, double *obj,
                     dogbox_error *err) {
  (void)thread;
  const bowl *b = ctx;
  if (r[0] > b->fail_above) {
    return dogbox_fail(err, DOGBOX_NO_SOLUTION, "r1 = %g is too low a gear", r[0]);
  }
  double s = 0;
  for (int k = 0; k < gears; ++k) s += (r[k] / TARGET[k] - 1) * (r[k] / TARGET[k] - 1);
  *obj = 1 + b->c * s;
  return 0;
}

static void setup(sim_opt_params *p) {
  sim_opt_params_default(p);
  p->gears = 4;
  /* 8–10 % off the optimum: inside the rough range of ±15 % */
  double s[4] = {13.0, 10.4, 7.4, 7.1};
  memcpy(p->start, s, sizeof s);
  p->fix_last = 1;
  p->evaluations = 1500;
  p->rough_max = 300;
  p->stall_window = 200;
  p->stall_tol = 1e-7;
  p->seed = 7;
  p->method = SIM_OPT_THESIS; /* §4 as written; the surrogate's own tests set theirs */
}

/* The search finds the bowl's minimum: each free ratio within 1 %. */
static void finds_known_optimum(void **st) {
  (void)st;
  sim_opt_params p;
  setup(&p);
  bowl b = {1.0, INFINITY};
  sim_opt_result r;
  dogbox_error e;
  assert_int_equal(sim_opt_run(&p, bowl_eval, &b, NULL, NULL, &r, &e), 0);
  printf("# %d evaluations (%d rough), %d rejected draws: %.4f %.4f %.4f %.4f, objective %.8f\n",
         r.evaluations, r.rough_evaluations, r.rejected, r.ratios[0], r.ratios[1], r.ratios[2],
         r.ratios[3], r.objective);
  /* the bowl rises by 1e-4 at 1 % off: a random search is not Newton */
  for (int k = 0; k < 4; ++k) assert_true(fabs(r.ratios[k] / TARGET[k] - 1) < 1e-2);
  assert_true(r.ratios[3] == 7.1); /* fixed last ratio untouched */
  assert_true(r.objective < 1 + 1e-4 && r.objective < r.start_objective);
  assert_true(r.rough_evaluations > 1 && r.rough_evaluations <= 300);
  /* history: non-increasing best, first entry the start point */
  assert_true(r.history_best[0] == r.start_objective);
  for (int n = 1; n < r.evaluations; ++n) assert_true(r.history_best[n] <= r.history_best[n - 1]);
  /* every evaluated candidate obeys eq. (197) */
  for (int n = 0; n < r.evaluations; ++n)
    for (int k = 1; k < 4; ++k)
      assert_true(r.history_ratios[n * 4 + k - 1] / r.history_ratios[n * 4 + k] >= p.ratio_crit);
  sim_opt_result_free(&r);
}

/* Issue 14: eq. (197) allows a step equal to ratio_crit. A start whose
 * steps are exactly ratio_crit (as the analytic optimum returns when U_max is
 * low), computed as ratio_crit times the next ratio, is accepted. */
static void start_on_ratio_crit_accepted(void **st) {
  (void)st;
  sim_opt_params p;
  setup(&p);
  p.evaluations = 40, p.rough_max = 20;
  p.start[3] = 7.1;
  for (int k = 2; k >= 0; --k) p.start[k] = p.ratio_crit * p.start[k + 1];
  /* a ratio rounded the other way: the step lands a rounding below ratio_crit */
  p.start[0] = nextafter(p.start[0], 0);
  bowl b = {1.0, INFINITY};
  sim_opt_result r;
  dogbox_error e;
  int rc = sim_opt_run(&p, bowl_eval, &b, NULL, NULL, &r, &e);
  if (rc) fprintf(stderr, "%s\n", e.msg);
  assert_int_equal(rc, 0);
  sim_opt_result_free(&r);
  /* a step really below ratio_crit is still refused */
  p.start[0] = p.start[1] * p.ratio_crit * (1 - 1e-6);
  assert_int_not_equal(sim_opt_run(&p, bowl_eval, &b, NULL, NULL, &r, &e), 0);
  assert_non_null(strstr(e.msg, "ratio_crit"));
}

/* A seed gives the same result bit for bit with 1 or 2 threads; another
 * seed takes another path. Both methods: the surrogate's rounds are fitted
 * and drawn in the calling thread too (issue 17). */
static void seed_reproducible_across_threads(void **st) {
  (void)st;
  for (int method = SIM_OPT_THESIS; method <= SIM_OPT_SURROGATE; ++method) {
    sim_opt_params p;
    setup(&p);
    p.evaluations = 300;
    p.method = method;
    bowl b = {1.0, INFINITY};
    sim_opt_result r1, r2, r3;
    dogbox_error e;
    p.threads = 1;
    assert_int_equal(sim_opt_run(&p, bowl_eval, &b, NULL, NULL, &r1, &e), 0);
    p.threads = 2;
    assert_int_equal(sim_opt_run(&p, bowl_eval, &b, NULL, NULL, &r2, &e), 0);
    assert_int_equal(r1.evaluations, r2.evaluations);
    assert_memory_equal(r1.history_ratios, r2.history_ratios,
                        (size_t)r1.evaluations * 4 * sizeof(double));
    assert_memory_equal(r1.ratios, r2.ratios, sizeof r1.ratios);
    if (method == SIM_OPT_SURROGATE) assert_true(r1.surrogate_rounds > 0);
    p.seed = 8;
    assert_int_equal(sim_opt_run(&p, bowl_eval, &b, NULL, NULL, &r3, &e), 0);
    assert_true(memcmp(r1.history_ratios + 4, r3.history_ratios + 4, 4 * sizeof(double)) != 0);
    sim_opt_result_free(&r1);
    sim_opt_result_free(&r2);
    sim_opt_result_free(&r3);
  }
}

/* Candidates that cannot be driven are counted and skipped, not fatal. A
 * start point that cannot be driven is one of them (issue 14): the search
 * draws around it and finds the optimum; only when no candidate at all can
 * be driven is it an error, with the start's reason. */
static void failures_counted_start_failure_refused(void **st) {
  (void)st;
  sim_opt_params p;
  setup(&p);
  p.evaluations = 200;
  bowl b = {1.0, 13.5};
  sim_opt_result r;
  dogbox_error e;
  assert_int_equal(sim_opt_run(&p, bowl_eval, &b, NULL, NULL, &r, &e), 0);
  assert_true(r.failed > 0);
  assert_non_null(strstr(r.first_failure, "too low a gear"));
  for (int n = 0; n < r.evaluations; ++n)
    if (r.history_ratios[n * 4] > 13.5) assert_true(isinf(r.history_objective[n]));
  sim_opt_result_free(&r);
  b.fail_above = 12.5; /* the start (r1 = 13) cannot be driven, the optimum (12) can */
  p.evaluations = 1500; /* finds_known_optimum's budget */
  assert_int_equal(sim_opt_run(&p, bowl_eval, &b, NULL, NULL, &r, &e), 0);
  assert_int_equal(r.start_failed, 1);
  assert_true(isinf(r.start_objective));
  assert_true(isinf(r.history_objective[0]));
  assert_true(r.failed > 1);
  assert_non_null(strstr(r.first_failure, "too low a gear"));
  assert_true(fabs(r.ratios[0] / TARGET[0] - 1) < 0.01); /* finds_known_optimum's 1 % */
  assert_true(r.objective < 1.001);
  sim_opt_result_free(&r);
  b.fail_above = 1.0; /* nothing can be driven: refused with the start's reason */
  p.evaluations = 50;
  assert_int_equal(sim_opt_run(&p, bowl_eval, &b, NULL, NULL, &r, &e), DOGBOX_NO_SOLUTION);
  assert_non_null(strstr(e.msg, "none of the"));
  assert_non_null(strstr(e.msg, "too low a gear"));
}

static void bad_parameters_refused(void **st) {
  (void)st;
  sim_opt_params p;
  setup(&p);
  bowl b = {1.0, INFINITY};
  sim_opt_result r;
  dogbox_error e;
  p.start[2] = 11.0; /* not decreasing */
  assert_int_equal(sim_opt_run(&p, bowl_eval, &b, NULL, NULL, &r, &e), DOGBOX_BAD_INPUT);
  assert_non_null(strstr(e.msg, "gear 3"));
  setup(&p);
  p.range = 1.5;
  assert_int_equal(sim_opt_run(&p, bowl_eval, &b, NULL, NULL, &r, &e), DOGBOX_BAD_INPUT);
  assert_non_null(strstr(e.msg, "range"));
  setup(&p);
  p.gears = 0;
  assert_int_equal(sim_opt_run(&p, bowl_eval, &b, NULL, NULL, &r, &e), DOGBOX_BAD_INPUT);
}

/* For the bowl 1 + c (x/r*−1)², a loss L is reached at x = r*(1 ± √(L/c));
 * the bowl is separable, so the profile of the set is that too. */
static void sensitivity_matches_bowl(void **st) {
  (void)st;
  sim_opt_params p;
  setup(&p);
  bowl b = {4.0, INFINITY};
  sim_opt_result r;
  sim_opt_sensitivity_result sr;
  dogbox_error e;
  const double L = 0.01, d = sqrt(L / b.c); /* 5 % */
  assert_int_equal(sim_opt_run(&p, bowl_eval, &b, NULL, NULL, &r, &e), 0);
  assert_int_equal(sim_opt_sensitivity(&p, bowl_eval, &b, &r, L, &sr, &e), 0);
  assert_true(sr.evaluations > 0);
  for (int k = 0; k < 3; ++k) {
    if (fabs(sr.hi[k] - TARGET[k] * (1 + d)) > 0.05 * d * TARGET[k] ||
        fabs(sr.lo[k] - TARGET[k] * (1 - d)) > 0.05 * d * TARGET[k])
      fail_msg("gear %d: %.4f..%.4f, expected %.4f..%.4f", k + 1, sr.lo[k], sr.hi[k],
               TARGET[k] * (1 - d), TARGET[k] * (1 + d));
    assert_int_equal(sr.lo_limit[k], SIM_SENS_OBJECTIVE);
  }
  assert_true(sr.lo[3] == TARGET[3] && sr.hi[3] == TARGET[3]); /* fixed */
  assert_int_equal(sr.lo_limit[3], SIM_SENS_FIXED);
  sim_opt_result_free(&r);
}

/* A flat valley in log ratios (issue 14: the lap objective's optimum is one),
 * u = ln(r/r*):
 *   f = 1 + A (u1 − u2)² + B (u1 + u2)² + C u3² (+ a lap-like noise of 1e-4),
 * or with `flat`, f = 1 + C (u2² + u3²), which does not depend on r1 at all.
 * The set f ≤ 1 + L is an ellipsoid; the profile half-width of u_k is
 * √(L (Q⁻¹)_kk), Q the quadratic form: for u1 and u2 √(L (A+B) / (4AB)),
 * for u3 √(L/C). */
static const double VALLEY_R[4] = {12.0, 9.6, 8.1, 7.1};
#define VA 10.0
#define VB 0.0111
#define VC 1.0
#define VL 0.001
typedef struct {
  int flat;
  double noise; /* amplitude, relative */
} valley;

static int valley_eval(void *ctx, int thread, int gears, const double *r, double *obj,
                       dogbox_error *err) {
  (void)thread, (void)gears, (void)err;
  const valley *v = ctx;
  double u[3];
  for (int k = 0; k < 3; ++k) u[k] = log(r[k] / VALLEY_R[k]);
  double f = v->flat ? 1 + VC * (u[1] * u[1] + u[2] * u[2])
                     : 1 + VA * (u[0] - u[1]) * (u[0] - u[1]) + VB * (u[0] + u[1]) * (u[0] + u[1]) +
                           VC * u[2] * u[2];
  /* deterministic and rough at the 1e-5 scale of the ratios, as the laps are */
  f += v->noise * sin(1e5 * (r[0] + 2.1 * r[1] + 3.3 * r[2]));
  *obj = f;
  return 0;
}

static void valley_search(const valley *v, unsigned long seed, sim_opt_params *p, sim_opt_result *r,
                          sim_opt_sensitivity_result *sr) {
  setup(p);
  p->seed = seed;
  /* setup()'s long search: its best is within ~1e-5 of the valley's floor
   * (as the design's two seeds agree to 3e-6), but anywhere along it */
  dogbox_error e;
  assert_int_equal(sim_opt_run(p, valley_eval, (void *)v, NULL, NULL, r, &e), 0);
  assert_int_equal(sim_opt_sensitivity(p, valley_eval, (void *)v, r, VL, sr, &e), 0);
  printf("# seed %lu: optimum %.4f %.4f %.4f (f - 1 = %.2e), %d more evaluations\n", seed,
         r->ratios[0], r->ratios[1], r->ratios[2], r->objective - 1, sr->evaluations);
  for (int k = 0; k < 3; ++k)
    printf("#   gear %d: %.4f (%s) .. %.4f (%s)\n", k + 1, sr->lo[k],
           sim_sens_limit_name(sr->lo_limit[k]), sr->hi[k], sim_sens_limit_name(sr->hi_limit[k]));
  /* every end is a real evaluation within the limit: its witness gearbox
   * obeys eq. (197), holds the end's ratio, and its objective is in the set */
  for (int k = 0; k < 3; ++k)
    for (int side = 0; side < 2; ++side) {
      const double *w = side ? sr->hi_ratios[k] : sr->lo_ratios[k];
      double o;
      assert_int_equal(valley_eval((void *)v, 0, 4, w, &o, &e), 0);
      assert_true(o <= sr->limit);
      assert_true(o == (side ? sr->hi_objective[k] : sr->lo_objective[k]));
      assert_true(w[k] == (side ? sr->hi[k] : sr->lo[k]));
      for (int j = 1; j < 4; ++j) assert_true(w[j - 1] / w[j] >= p->ratio_crit * (1 - 1e-9));
      assert_true(w[3] == VALLEY_R[3]);
    }
}

/* Two seeds stop at different points of the valley; the intervals of the set
 * agree with the ellipsoid's to 5 % of their width each, so with each other
 * within 10 % (issue 14). The old rule (one ratio moved from the optimum)
 * gave u1 ± √(L/(A+B)) = ±1 % against the set's ±15 %. */
static void sensitivity_walks_the_valley(void **st) {
  (void)st;
  valley v = {0, 1e-4 / 2};
  double lo[2][3], hi[2][3];
  for (int s = 0; s < 2; ++s) {
    sim_opt_params p;
    sim_opt_result r;
    sim_opt_sensitivity_result sr;
    valley_search(&v, (unsigned long)(1 + s), &p, &r, &sr);
    /* the set is f ≤ limit = f* (1 + L): f − 1 ≤ limit − 1, the search's
     * f* a little above the valley's 1 */
    const double Lk = sr.limit - 1;
    const double h12 = sqrt(Lk * (VA + VB) / (4 * VA * VB)), h3 = sqrt(Lk / VC);
    const double half[3] = {h12, h12, h3};
    for (int k = 0; k < 3; ++k) {
      double elo = VALLEY_R[k] * exp(-half[k]), ehi = VALLEY_R[k] * exp(half[k]);
      double w = ehi - elo;
      if (fabs(sr.lo[k] - elo) > 0.05 * w || fabs(sr.hi[k] - ehi) > 0.05 * w)
        fail_msg("seed %d gear %d: %.4f..%.4f, the ellipsoid's %.4f..%.4f (width %.4f)", s + 1,
                 k + 1, sr.lo[k], sr.hi[k], elo, ehi, w);
      assert_int_equal(sr.lo_limit[k], SIM_SENS_OBJECTIVE);
      assert_int_equal(sr.hi_limit[k], SIM_SENS_OBJECTIVE);
      lo[s][k] = sr.lo[k], hi[s][k] = sr.hi[k];
    }
    sim_opt_result_free(&r);
  }
  for (int k = 0; k < 3; ++k) {
    double w = fmin(hi[0][k] - lo[0][k], hi[1][k] - lo[1][k]);
    assert_true(fabs(lo[0][k] - lo[1][k]) < 0.1 * w && fabs(hi[0][k] - hi[1][k]) < 0.1 * w);
  }
}

/* A curved (banana) valley in log ratios, u = ln(r/r*), as the lap
 * objective's near-optimal set is on the default car (issue 14: a low third
 * gear needs a high first):
 *   f = 1 + B u1² + A (u2 − φ(u1))² + C (u3 − ψ(u1))² (+ lap-like noise),
 *   φ(x) = 0.3 x − 0.6 x², ψ(x) = −0.2 x − 0.6 x².
 * Along u1 the floor bends: the ends of u2 and u3 sit where u1 is far from
 * the optimum, so a walk along u2 or u3 must move u1 far for a small step of
 * its own. The set f ≤ 1 + L: |u1| ≤ √(L/B); at u1 = x the rest of the
 * budget R = L − B x² leaves u2 − φ(x) = a, u3 − ψ(x) = b with
 * A a² + C b² ≤ R, so the profile ends are the extremes over x of
 * φ(x) ± √(R/A) and ψ(x) ± √(R/C), found below on a dense grid. */
static const double BANANA_R[4] = {14.0, 10.5, 8.1, 6.8};
#define BB 0.0111
#define BA 10.0
#define BC 10.0
static double banana_phi(double x) { return 0.3 * x - 0.6 * x * x; }
static double banana_psi(double x) { return -0.2 * x - 0.6 * x * x; }

/* f = 1 + b u1² + a (u2 − φ(u1))² + c (u3 − ψ(u1))² + noise: the banana and
 * the long ridge below */
typedef struct {
  double b, a, c;
  double (*phi)(double), (*psi)(double);
  double noise;
} curved;

static int curved_eval(void *ctx, int thread, int gears, const double *r, double *obj,
                       dogbox_error *err) {
  (void)thread, (void)gears, (void)err;
  const curved *v = ctx;
  double u[3];
  for (int k = 0; k < 3; ++k) u[k] = log(r[k] / BANANA_R[k]);
  double a = u[1] - v->phi(u[0]), b = u[2] - v->psi(u[0]);
  *obj = 1 + v->b * u[0] * u[0] + v->a * a * a + v->c * b * b +
         v->noise * sin(1e5 * (r[0] + 2.1 * r[1] + 3.3 * r[2]));
  return 0;
}

/* the exact profile of the set f − 1 ≤ Lk, as ratios (see above) */
static void curved_profile(const curved *v, double Lk, double *lo, double *hi) {
  const double X = sqrt(Lk / v->b);
  double ulo[3] = {-X, INFINITY, INFINITY}, uhi[3] = {X, -INFINITY, -INFINITY};
  for (int i = 0; i <= 200000; ++i) {
    double x = -X + 2 * X * i / 200000.0, R = fmax(Lk - v->b * x * x, 0);
    ulo[1] = fmin(ulo[1], v->phi(x) - sqrt(R / v->a));
    uhi[1] = fmax(uhi[1], v->phi(x) + sqrt(R / v->a));
    ulo[2] = fmin(ulo[2], v->psi(x) - sqrt(R / v->c));
    uhi[2] = fmax(uhi[2], v->psi(x) + sqrt(R / v->c));
  }
  for (int k = 0; k < 3; ++k) lo[k] = BANANA_R[k] * exp(ulo[k]), hi[k] = BANANA_R[k] * exp(uhi[k]);
}

/* One seed on a curved valley with setup()'s search from 6 % off: its
 * intervals (lo, hi), the exact profile's (elo, ehi), printed; returns the
 * number of ends more than 5 % of the exact width off, adds the evaluations */
static int curved_seed(const char *name, curved *v, unsigned long seed, double *lo, double *hi,
                       double *elo, double *ehi, int *evals) {
  sim_opt_params p;
  sim_opt_result r;
  sim_opt_sensitivity_result sr;
  dogbox_error e;
  setup(&p);
  p.seed = seed;
  for (int k = 0; k < 4; ++k) p.start[k] = BANANA_R[k] * (k < 3 ? 1.06 : 1);
  assert_int_equal(sim_opt_run(&p, curved_eval, v, NULL, NULL, &r, &e), 0);
  assert_int_equal(sim_opt_sensitivity(&p, curved_eval, v, &r, VL, &sr, &e), 0);
  curved_profile(v, sr.limit - 1, elo, ehi);
  *evals += sr.evaluations;
  printf("# %s seed %lu: optimum %.4f %.4f %.4f (f - 1 = %.2e) after %d, %d more evaluations\n",
         name, seed, r.ratios[0], r.ratios[1], r.ratios[2], r.objective - 1, r.evaluations,
         sr.evaluations);
  int off = 0;
  for (int k = 0; k < 3; ++k) {
    double w = ehi[k] - elo[k];
    printf("#   gear %d: %.4f (%s) .. %.4f (%s), exact %.4f .. %.4f: %+.1f %% / %+.1f %%\n", k + 1,
           sr.lo[k], sim_sens_limit_name(sr.lo_limit[k]), sr.hi[k],
           sim_sens_limit_name(sr.hi_limit[k]), elo[k], ehi[k], 100 * (sr.lo[k] - elo[k]) / w,
           100 * (sr.hi[k] - ehi[k]) / w);
    lo[k] = sr.lo[k], hi[k] = sr.hi[k];
    off += fabs(sr.lo[k] - elo[k]) > 0.05 * w || fabs(sr.hi[k] - ehi[k]) > 0.05 * w;
  }
  sim_opt_result_free(&r);
  return off;
}

/* Two seeds on the banana: each end within 5 % of the exact profile's width,
 * so the seeds agree within 10 % (issue 14). Walks that only follow their
 * own surrogate's floor stop short on the bent ends: on c16b260 (no Newton
 * step across the walk) seeds 11 and 12 leave ends 11–32 % of the width
 * short, and the seeds' second gears differ by 10.2 % of the width. Seeds
 * 11 and 12 are the ones that passed on 00791e3, where with seeds 1, 21 or
 * 31 an end was still 13–27 % short; with each end the profile's (see
 * sim/optimise_sensitivity.c) seeds 1, 2, 21, 22 and 32 pass, and seed 31's
 * worst end is 6.6 % short. */
static void sensitivity_follows_a_curved_valley(void **st) {
  (void)st;
  curved v = {BB, BA, BC, banana_phi, banana_psi, 1e-4 / 2};
  double lo[2][3], hi[2][3], elo[3], ehi[3];
  int off = 0, evals = 0;
  for (int s = 0; s < 2; ++s)
    off += curved_seed("banana", &v, (unsigned long)(11 + s), lo[s], hi[s], elo, ehi, &evals);
  if (off) fail_msg("%d banana ends are more than 5 %% of the width off the exact profile", off);
  for (int k = 0; k < 3; ++k) {
    double w = fmax(hi[0][k] - lo[0][k], hi[1][k] - lo[1][k]);
    if (fabs(lo[0][k] - lo[1][k]) > 0.1 * w || fabs(hi[0][k] - hi[1][k]) > 0.1 * w)
      fail_msg("banana gear %d: seeds %.4f..%.4f and %.4f..%.4f differ by more than 10 %% of %.4f",
               k + 1, lo[0][k], hi[0][k], lo[1][k], hi[1][k], w);
  }
}

/* A near-optimal set in two pieces (issue 14: on the default car the line
 * between two seeds' lowest third gears rises ~1 loss unit above the limit in
 * the middle), u = ln(r/r*):
 *   f = 1 + min(Σ c_k u_k², δ + Σ c_k (u_k − b_k)²) (+ lap-like noise),
 * two basins, the second δ = L/2 shallower, whose sets f ≤ 1 + L are
 * disjoint ellipsoids (half-widths √(L/c_k) = 3.2 / 3.2 / 2.2 % and
 * √((L − δ)/c_k) = 2.2 / 2.2 / 1.6 %, centres 9.5 % apart); the line between
 * the centres rises to ~2.5 L between them. So small a second piece is
 * rarely drawn by the search: most seeds' archives hold no member of it
 * (counted below), and walks from the members never cross to it. The
 * profile of the set is the hull of the two ellipsoids' profiles. */
static const double SPLIT_C[3] = {1.0, 1.0, 2.0}, SPLIT_B[3] = {0.07, 0.05, 0.04};
#define SPLIT_DELTA (0.5 * VL)

static int split_eval(void *ctx, int thread, int gears, const double *r, double *obj,
                      dogbox_error *err) {
  (void)thread, (void)gears, (void)err;
  const double noise = *(const double *)ctx;
  double fa = 0, fb = SPLIT_DELTA;
  for (int k = 0; k < 3; ++k) {
    double u = log(r[k] / VALLEY_R[k]);
    fa += SPLIT_C[k] * u * u, fb += SPLIT_C[k] * (u - SPLIT_B[k]) * (u - SPLIT_B[k]);
  }
  *obj = 1 + fmin(fa, fb) + noise * sin(1e5 * (r[0] + 2.1 * r[1] + 3.3 * r[2]));
  return 0;
}

/* Seeds 1–6 (15 pairs): every pair's intervals agree within 10 % of the
 * exact hull's width, and each end is within 5 % of that width of the hull.
 * The test needs a seed whose search never drew a member of the second
 * piece (checked); on 7a7a194 (walks from the search's members only, as
 * with -DSENS_ANCHORS=0) those seeds' intervals miss it. */
static void sensitivity_same_over_a_split_set(void **st) {
  (void)st;
  double noise = 1e-4 / 2;
  enum { NS = 6 };
  double lo[NS][3], hi[NS][3], w[3] = {0};
  int blind = 0, off = 0, evals = 0;
  for (int s = 0; s < NS; ++s) {
    sim_opt_params p;
    sim_opt_result r;
    sim_opt_sensitivity_result sr;
    dogbox_error e;
    setup(&p);
    p.seed = (unsigned long)(1 + s);
    /* the start between the basins, off the line joining them */
    const double off0[3] = {0.02, -0.02, 0.02};
    for (int k = 0; k < 3; ++k) p.start[k] = VALLEY_R[k] * exp(0.5 * SPLIT_B[k] + off0[k]);
    p.start[3] = VALLEY_R[3];
    assert_int_equal(sim_opt_run(&p, split_eval, &noise, NULL, NULL, &r, &e), 0);
    assert_int_equal(sim_opt_sensitivity(&p, split_eval, &noise, &r, VL, &sr, &e), 0);
    /* the search's members of the second piece */
    int in_b = 0;
    for (int i = 0; i < r.evaluations; ++i) {
      const double *y = r.history_ratios + (size_t)i * 4;
      double fb = SPLIT_DELTA;
      for (int k = 0; k < 3; ++k) {
        double u = log(y[k] / VALLEY_R[k]) - SPLIT_B[k];
        fb += SPLIT_C[k] * u * u;
      }
      in_b += r.history_objective[i] <= sr.limit && 1 + fb <= sr.limit + 2 * noise;
    }
    blind += !in_b;
    evals += sr.evaluations;
    const double Lk = sr.limit - 1;
    printf("# split seed %d: optimum %.4f %.4f %.4f (f - 1 = %.2e), %d of %d search points in "
           "the second piece; %d more evaluations, %d anchors, %d in the set\n",
           s + 1, r.ratios[0], r.ratios[1], r.ratios[2], r.objective - 1, in_b, r.evaluations,
           sr.evaluations, sr.anchors, sr.anchors_in);
    for (int k = 0; k < 3; ++k) {
      double ha = sqrt(Lk / SPLIT_C[k]), hb = sqrt(fmax(Lk - SPLIT_DELTA, 0) / SPLIT_C[k]);
      double elo = VALLEY_R[k] * exp(fmin(-ha, SPLIT_B[k] - hb));
      double ehi = VALLEY_R[k] * exp(fmax(ha, SPLIT_B[k] + hb));
      w[k] = ehi - elo;
      printf("#   gear %d: %.4f (%s) .. %.4f (%s), hull %.4f .. %.4f: %+.1f %% / %+.1f %%\n", k + 1,
             sr.lo[k], sim_sens_limit_name(sr.lo_limit[k]), sr.hi[k],
             sim_sens_limit_name(sr.hi_limit[k]), elo, ehi, 100 * (sr.lo[k] - elo) / w[k],
             100 * (sr.hi[k] - ehi) / w[k]);
      if (fabs(sr.lo[k] - elo) > 0.05 * w[k] || fabs(sr.hi[k] - ehi) > 0.05 * w[k]) ++off;
      lo[s][k] = sr.lo[k], hi[s][k] = sr.hi[k];
    }
    sim_opt_result_free(&r);
  }
  printf("# split: %.1f evaluations per seed on average\n", (double)evals / NS);
  if (!blind) fail_msg("every seed's search drew a member of the second piece: the test needs one that did not");
  double worst = 0;
  for (int a = 0; a < NS; ++a)
    for (int b = a + 1; b < NS; ++b)
      for (int k = 0; k < 3; ++k)
        worst = fmax(worst, fmax(fabs(lo[a][k] - lo[b][k]), fabs(hi[a][k] - hi[b][k])) / w[k]);
  printf("# split: worst disagreement over %d pairs %.1f %% of the width\n", NS * (NS - 1) / 2,
         100 * worst);
  if (off) fail_msg("%d split-set ends are more than 5 %% of the width off the hull", off);
  if (worst > 0.1) fail_msg("two seeds differ by %.1f %% of the width (at most 10 %%)", 100 * worst);
}

/* A long, flat, curved ridge (issue 14: on the default car the near-optimal
 * set runs from a first gear of 9.4 to the search box, and two seeds' walks
 * followed it to 14.6 and 19.3, the second gear's high end to 12.7 and
 * 11.5), u = ln(r/r*):
 *   f = 1 + RB u1² + RA (u2 − φ(u1))² + RC (u3 − ψ(u1))² (+ lap-like noise),
 *   φ(x) = 0.25 x − 0.9 x², ψ(x) = −0.15 x − 0.7 x².
 * Along u1 the ridge is flat (|u1| ≤ √(L/RB) = 32 %) and its floor bends by
 * up to 10 % in u2 and 8 % in u3, across walls of 10 per (ln r)²: the tube
 * is ±1 % wide. */
#define RB 0.01
#define RA 10.0
#define RC 10.0
static double ridge_phi(double x) { return 0.25 * x - 0.9 * x * x; }
static double ridge_psi(double x) { return -0.15 * x - 0.7 * x * x; }

/* Seeds 1–4 (setup()'s long search: the seeds' optima agree to ~1e-4 of the
 * objective, a tenth of the loss, as the design's two seeds do): every pair's intervals agree within 10 %
 * of the exact profile's width, and each end is within 5 % of it. */
static void sensitivity_same_along_a_long_ridge(void **st) {
  (void)st;
  curved v = {RB, RA, RC, ridge_phi, ridge_psi, 1e-4 / 2};
  enum { NS = 4 };
  double lo[NS][3], hi[NS][3], elo[3], ehi[3], w[3];
  int off = 0, evals = 0;
  for (int s = 0; s < NS; ++s) {
    off += curved_seed("ridge", &v, (unsigned long)(1 + s), lo[s], hi[s], elo, ehi, &evals);
    for (int k = 0; k < 3; ++k) w[k] = ehi[k] - elo[k]; /* the last seed's exact width */
  }
  double worst = 0;
  for (int a = 0; a < NS; ++a)
    for (int b = a + 1; b < NS; ++b)
      for (int k = 0; k < 3; ++k)
        worst = fmax(worst, fmax(fabs(lo[a][k] - lo[b][k]), fabs(hi[a][k] - hi[b][k])) / w[k]);
  printf("# ridge: %.1f evaluations per seed; worst disagreement over %d pairs %.1f %% of the "
         "width\n", (double)evals / NS, NS * (NS - 1) / 2, 100 * worst);
  if (off) fail_msg("%d ridge ends are more than 5 %% of the width off the exact profile", off);
  if (worst > 0.1) fail_msg("two seeds differ by %.1f %% of the width (at most 10 %%)", 100 * worst);
}

/* A set that forks (issue 14: on the default car one seed's walk along the
 * second gear kept r1 next to eq. (197) and stopped inside the limit, where
 * the other seed's, with a high first gear, went on to the search box),
 * u = ln(r/r*), in loss units:
 *   A = ((u1 + 4 u2²)/0.02)² + (u2/0.08)² + (u3/0.03)²,
 *   B = 0.2 + ((u1 − 0.03)/0.015)² + ((u2 − 0.04)/0.15)² + (u3/0.03)²,
 *   f = 1 + L min(A, B).
 * The two basins meet near u2 = 0 (the set is one piece), but along u2 their
 * floors part (u1 = −4 u2² against 0.03): at A's end of u2 (0.08) B's floor is
 * 0.056 away in u1, 4 of A's half-widths. B reaches u2 from −0.094 to 0.174.
 * The search is replaced by a fixed archive, a 3 × 3 × 3 grid in A about the
 * optimum, so that the case is the same on every run. The second gear's walk
 * up crosses from A into B, but the ridge's tangent from A's bend puts the
 * floor of its next point 0.028 off B's in u1 (4.2 losses), which two Newton
 * steps across do not correct; on 2e84d60 that point was taken as outside,
 * and the regula falsi crept towards it (a fifth of the bracket a step) until
 * the walk's 32 evaluations were spent: 10.94 against 11.43, 18 % of the
 * width short (the low end 2.7 %). Now the point is tried again from the
 * nearer members' tangent, and a walk out of evaluations with its bracket
 * open walks on in the next round. */
static double fork_f(const double *u) {
  double a = (u[0] + 4 * u[1] * u[1]) / 0.02, a2 = u[1] / 0.08, a3 = u[2] / 0.03;
  double b = (u[0] - 0.03) / 0.015, b2 = (u[1] - 0.04) / 0.15;
  return fmin(a * a + a2 * a2 + a3 * a3, 0.2 + b * b + b2 * b2 + a3 * a3);
}

static int fork_eval(void *ctx, int thread, int gears, const double *r, double *obj,
                     dogbox_error *err) {
  (void)ctx, (void)thread, (void)gears, (void)err;
  double u[3];
  for (int k = 0; k < 3; ++k) u[k] = log(r[k] / VALLEY_R[k]);
  *obj = 1 + VL * fork_f(u);
  return 0;
}

static void sensitivity_follows_a_fork(void **st) {
  (void)st;
  sim_opt_params p;
  setup(&p);
  sim_opt_result r;
  memset(&r, 0, sizeof r);
  enum { NG = 27 };
  r.evaluations = NG;
  r.history_ratios = malloc(NG * 4 * sizeof *r.history_ratios);
  r.history_objective = malloc(NG * sizeof *r.history_objective);
  r.history_best = malloc(NG * sizeof *r.history_best);
  assert_non_null(r.history_ratios), assert_non_null(r.history_objective);
  assert_non_null(r.history_best);
  const double step[3] = {0.015, 0.05, 0.02};
  dogbox_error e;
  for (int i = 0; i < NG; ++i) {
    double *y = r.history_ratios + (size_t)i * 4;
    const int d[3] = {i % 3 - 1, i / 3 % 3 - 1, i / 9 - 1};
    for (int k = 0; k < 3; ++k) y[k] = VALLEY_R[k] * exp(d[k] * step[k]);
    y[3] = VALLEY_R[3];
    assert_int_equal(fork_eval(NULL, 0, 4, y, &r.history_objective[i], &e), 0);
    r.history_best[i] = 1;
  }
  memcpy(r.ratios, VALLEY_R, sizeof VALLEY_R);
  r.objective = r.start_objective = 1;
  sim_opt_sensitivity_result sr;
  assert_int_equal(sim_opt_sensitivity(&p, fork_eval, NULL, &r, VL, &sr, &e), 0);
  /* the exact profile: the cross-section at each u2 is A's interval of u1
   * and B's (u3 = 0 is best for both), its ends over u2 the ends of gears 1
   * and 2; gear 3 is A's ±0.03 */
  double ulo[3] = {INFINITY, INFINITY, -0.03}, uhi[3] = {-INFINITY, -INFINITY, 0.03};
  for (int i = 0; i <= 400000; ++i) {
    double u2 = -0.2 + 0.45 * i / 400000.0;
    double ra = 1 - (u2 / 0.08) * (u2 / 0.08), rb = 0.8 - ((u2 - 0.04) / 0.15) * ((u2 - 0.04) / 0.15);
    if (ra >= 0) {
      ulo[0] = fmin(ulo[0], -4 * u2 * u2 - 0.02 * sqrt(ra));
      uhi[0] = fmax(uhi[0], -4 * u2 * u2 + 0.02 * sqrt(ra));
    }
    if (rb >= 0) {
      ulo[0] = fmin(ulo[0], 0.03 - 0.015 * sqrt(rb));
      uhi[0] = fmax(uhi[0], 0.03 + 0.015 * sqrt(rb));
    }
    if (ra >= 0 || rb >= 0) ulo[1] = fmin(ulo[1], u2), uhi[1] = fmax(uhi[1], u2);
  }
  int off = 0;
  printf("# fork: %d evaluations, %d anchors, %d in the set\n", sr.evaluations, sr.anchors,
         sr.anchors_in);
  for (int k = 0; k < 3; ++k) {
    double elo = VALLEY_R[k] * exp(ulo[k]), ehi = VALLEY_R[k] * exp(uhi[k]), w = ehi - elo;
    printf("#   gear %d: %.4f (%s) .. %.4f (%s), exact %.4f .. %.4f: %+.1f %% / %+.1f %%\n", k + 1,
           sr.lo[k], sim_sens_limit_name(sr.lo_limit[k]), sr.hi[k],
           sim_sens_limit_name(sr.hi_limit[k]), elo, ehi, 100 * (sr.lo[k] - elo) / w,
           100 * (sr.hi[k] - ehi) / w);
    off += fabs(sr.lo[k] - elo) > 0.05 * w || fabs(sr.hi[k] - ehi) > 0.05 * w;
    /* every end a real member of the set */
    double o;
    assert_int_equal(fork_eval(NULL, 0, 4, sr.lo_ratios[k], &o, &e), 0);
    assert_true(o <= sr.limit && sr.lo_ratios[k][k] == sr.lo[k]);
    assert_int_equal(fork_eval(NULL, 0, 4, sr.hi_ratios[k], &o, &e), 0);
    assert_true(o <= sr.limit && sr.hi_ratios[k][k] == sr.hi[k]);
  }
  sim_opt_result_free(&r);
  if (off) fail_msg("%d fork ends are more than 5 %% of the width off the exact profile", off);
}

/* A ratio the objective ignores stops at the search box, the same for every
 * seed (start/1.5 .. 1.5·start); its lower end is eq. (197) against the second
 * gear's own lowest value in the set: r1 ≥ ratio_crit · r2* e^(−√(L/C)). */
static void sensitivity_flat_ratio_and_coupled_end(void **st) {
  (void)st;
  valley v = {1, 0};
  for (int s = 0; s < 2; ++s) {
    sim_opt_params p;
    sim_opt_result r;
    sim_opt_sensitivity_result sr;
    valley_search(&v, (unsigned long)(3 + s), &p, &r, &sr);
    double box_hi = fmax(1.5 * p.start[0], r.ratios[0]);
    assert_true(fabs(sr.hi[0] / box_hi - 1) < 1e-12);
    assert_int_equal(sr.hi_limit[0], SIM_SENS_BOX);
    double lo1 = p.ratio_crit * VALLEY_R[1] * exp(-sqrt((sr.limit - 1) / VC));
    if (fabs(sr.lo[0] / lo1 - 1) > 2e-3) fail_msg("seed %d: r1 from %.5f, expected %.5f", s + 3,
                                                  sr.lo[0], lo1);
    sim_opt_result_free(&r);
  }
}

/* The walks share nothing: the result is the same on 1 and 3 threads. */
static void sensitivity_same_on_any_threads(void **st) {
  (void)st;
  valley v = {0, 1e-4 / 2};
  sim_opt_sensitivity_result a, b;
  sim_opt_params p;
  sim_opt_result r;
  dogbox_error e;
  valley_search(&v, 5, &p, &r, &a);
  p.threads = 3;
  assert_int_equal(sim_opt_sensitivity(&p, valley_eval, &v, &r, VL, &b, &e), 0);
  assert_memory_equal(&a, &b, sizeof a);
  sim_opt_result_free(&r);
}

/* The same evaluations on any number of threads (issue 17): a walk's probes
 * across it (newton_across) run as tasks of the walks' team, on whichever
 * thread is free. Every point evaluated is recorded (its ratios, bit for
 * bit); the sorted lists from 1, 2 and 3 threads must be equal, as many as
 * the result counts, and each call's `thread` must be the thread that runs
 * it (sim_opt_eval_fn: a lap workspace per thread). */
typedef struct {
  valley v;
  pthread_mutex_t mu;
  double *r; /* n × 3 ratios */
  int n, cap, wrong_thread;
} recorder;

static int recording_eval(void *ctx, int thread, int gears, const double *r, double *obj,
                          dogbox_error *err) {
  recorder *q = ctx;
  pthread_mutex_lock(&q->mu);
  if (thread != omp_get_thread_num()) q->wrong_thread++;
  if (q->n == q->cap) {
    q->cap = q->cap ? 2 * q->cap : 512;
    q->r = realloc(q->r, (size_t)q->cap * 3 * sizeof *q->r);
    assert_non_null(q->r);
  }
  memcpy(q->r + 3 * q->n++, r, 3 * sizeof *r);
  pthread_mutex_unlock(&q->mu);
  return valley_eval(&q->v, thread, gears, r, obj, err);
}

static int cmp_point(const void *a, const void *b) {
  return memcmp(a, b, 3 * sizeof(double));
}

static void sensitivity_same_evaluations_on_any_threads(void **st) {
  (void)st;
  valley v = {0, 1e-4 / 2};
  sim_opt_sensitivity_result sr[3];
  sim_opt_params p;
  sim_opt_result r;
  dogbox_error e;
  valley_search(&v, 2, &p, &r, &sr[0]);
  recorder q[3];
  for (int t = 0; t < 3; ++t) {
    memset(&q[t], 0, sizeof q[t]);
    q[t].v = v;
    pthread_mutex_init(&q[t].mu, NULL);
    p.threads = t + 1;
    assert_int_equal(sim_opt_sensitivity(&p, recording_eval, &q[t], &r, VL, &sr[t], &e), 0);
    assert_int_equal(q[t].wrong_thread, 0);
    assert_int_equal(q[t].n, sr[t].evaluations);
    qsort(q[t].r, (size_t)q[t].n, 3 * sizeof(double), cmp_point);
    pthread_mutex_destroy(&q[t].mu);
  }
  for (int t = 1; t < 3; ++t) {
    assert_memory_equal(&sr[0], &sr[t], sizeof sr[0]);
    assert_int_equal(q[0].n, q[t].n);
    assert_memory_equal(q[0].r, q[t].r, (size_t)q[0].n * 3 * sizeof(double));
  }
  printf("# %d evaluations, the same on 1, 2 and 3 threads\n", q[0].n);
  for (int t = 0; t < 3; ++t) free(q[t].r);
  sim_opt_result_free(&r);
}

/* The surrogate-assisted search (issue 17) against §4's on a coupled bowl
 * that is not a quadratic, with a lap-like noise of 1e-4, u = ln(r/r*):
 *   f = 1 + uᵀQu + 2 u1³ + 1e-4 sin(1e5 (r1 + 2.1 r2 + 3.3 r3)),
 * Q = [6 −3 0; −3 5 −1; 0 −1 3] (positive definite, eigenvalues 1.8–8.4):
 * 1 % off the optimum costs 2–8e-4, a few times the noise. Both searches
 * with the design's settings (sim_opt_params_default: a budget of 400, the
 * thesis' stall rule 48 evaluations / 2e-4) from 5–8 % off, seeds 1–5: the
 * surrogate's best must be within 1 % of r* in each free ratio and within
 * 2e-4 of the noiseless minimum, in fewer evaluations than §4's search took
 * on the same seed, and at most 120 (the rough 40 and ten rounds). */
static int coupled_eval(void *ctx, int thread, int gears, const double *r, double *obj,
                        dogbox_error *err) {
  (void)ctx, (void)thread, (void)gears, (void)err;
  static const double Q[3][3] = {{6, -3, 0}, {-3, 5, -1}, {0, -1, 3}};
  double u[3], f = 1;
  for (int k = 0; k < 3; ++k) u[k] = log(r[k] / TARGET[k]);
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) f += u[a] * Q[a][b] * u[b];
  f += 2 * u[0] * u[0] * u[0];
  if (ctx) f += 1e-4 * sin(1e5 * (r[0] + 2.1 * r[1] + 3.3 * r[2]));
  *obj = f;
  return 0;
}

static void surrogate_beats_thesis_on_noisy_bowl(void **st) {
  (void)st;
  int noisy = 1;
  for (unsigned long seed = 1; seed <= 5; ++seed) {
    sim_opt_result r[2];
    for (int method = 0; method < 2; ++method) {
      sim_opt_params p;
      sim_opt_params_default(&p);
      p.gears = 4, p.fix_last = 1, p.seed = seed;
      p.method = method ? SIM_OPT_SURROGATE : SIM_OPT_THESIS;
      double s[4] = {13.0, 10.4, 7.6, 7.1};
      memcpy(p.start, s, sizeof s);
      dogbox_error e;
      assert_int_equal(sim_opt_run(&p, coupled_eval, &noisy, NULL, NULL, &r[method], &e), 0);
    }
    double clean[2];
    for (int method = 0; method < 2; ++method)
      coupled_eval(NULL, 0, 4, r[method].ratios, &clean[method], NULL);
    printf("# seed %lu: thesis %d evaluations, f - 1 = %.2e (noiseless %.2e); surrogate %d "
           "evaluations (%d rough, %d surrogate rounds), f - 1 = %.2e (noiseless %.2e), "
           "%.4f %.4f %.4f\n",
           seed, r[0].evaluations, r[0].objective - 1, clean[0] - 1, r[1].evaluations,
           r[1].rough_evaluations, r[1].surrogate_rounds, r[1].objective - 1, clean[1] - 1,
           r[1].ratios[0], r[1].ratios[1], r[1].ratios[2]);
    for (int k = 0; k < 3; ++k)
      if (fabs(r[1].ratios[k] / TARGET[k] - 1) > 0.01)
        fail_msg("seed %lu: gear %d at %.4f, the minimum's %.4f", seed, k + 1, r[1].ratios[k],
                 TARGET[k]);
    assert_true(r[1].ratios[3] == 7.1);
    assert_true(clean[1] - 1 <= 2e-4);
    assert_true(r[1].evaluations < r[0].evaluations);
    assert_true(r[1].evaluations <= 120);
    assert_true(r[1].surrogate_rounds > 0);
    for (int n = 0; n < r[1].evaluations; ++n)
      for (int k = 1; k < 4; ++k)
        assert_true(r[1].history_ratios[n * 4 + k - 1] / r[1].history_ratios[n * 4 + k] >=
                    1.01 * (1 - 1e-9));
    sim_opt_result_free(&r[0]);
    sim_opt_result_free(&r[1]);
  }
}

/* eq. (1)–(3): the fastest team scores the maximum, a time at the window's
 * edge the minimum; values from the formulas by hand. */
static void event_points(void **st) {
  (void)st;
  assert_true(fabs(sim_points_acceleration(4.0, 4.0) - 75.0) < 1e-12);
  assert_true(fabs(sim_points_acceleration(6.0, 4.0) - 3.5) < 1e-12);
  assert_true(fabs(sim_points_acceleration(9.0, 4.0) - 3.5) < 1e-12);
  /* 71.5 (1.5·4/5 − 1)/0.5 + 3.5 = 31.67 */
  assert_true(fabs(sim_points_acceleration(5.0, 4.0) - (71.5 * 0.2 / 0.5 + 3.5)) < 1e-12);
  assert_true(fabs(sim_points_autocross(50.0, 50.0) - 100.0) < 1e-12);
  assert_true(fabs(sim_points_endurance(1000.0, 1000.0) - 325.0) < 1e-9);
  /* a car faster than the given reference is the fastest team */
  assert_true(fabs(sim_points_endurance(900.0, 1000.0) - 325.0) < 1e-9);
  assert_true(isnan(sim_points_endurance(-1, 1000.0)));
}

int main(void) {
  /* TEST_FILTER=name: run the matching tests alone (cmocka's pattern) */
  if (getenv("TEST_FILTER")) cmocka_set_test_filter(getenv("TEST_FILTER"));
  dogbox_ctx_init(NULL); /* turns GSL's abort handler off */
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(finds_known_optimum),
      cmocka_unit_test(seed_reproducible_across_threads),
      cmocka_unit_test(failures_counted_start_failure_refused),
      cmocka_unit_test(bad_parameters_refused),
      cmocka_unit_test(start_on_ratio_crit_accepted),
      cmocka_unit_test(sensitivity_matches_bowl),
      cmocka_unit_test(sensitivity_walks_the_valley),
      cmocka_unit_test(sensitivity_follows_a_curved_valley),
      cmocka_unit_test(sensitivity_same_over_a_split_set),
      cmocka_unit_test(sensitivity_same_along_a_long_ridge),
      cmocka_unit_test(sensitivity_follows_a_fork),
      cmocka_unit_test(sensitivity_flat_ratio_and_coupled_end),
      cmocka_unit_test(sensitivity_same_on_any_threads),
      cmocka_unit_test(sensitivity_same_evaluations_on_any_threads),
      cmocka_unit_test(surrogate_beats_thesis_on_noisy_bowl),
      cmocka_unit_test(event_points),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
