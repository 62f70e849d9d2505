/* life.c — life factors and S-N curves (ISO 6336-2 Table 2, ISO 6336-3 life factor table), Miner's
 * sum over a load spectrum (ISO 6336-6), face-width sizing and the profile
 * shift for strength. Roots and minima by GSL (Brent).
 * SPDX-License-Identifier: GPL-3.0-or-later */
#include <gsl/gsl_errno.h>
#include <gsl/gsl_min.h>
#include <gsl/gsl_roots.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "strength.h"

/* The tabulated points (N, factor) of the life-factor line, in order. */
static int life_points(const strength_material *m, char c, double N[4], double f[4]) {
  double f10 = m->life_factor_1e10 > 0 ? m->life_factor_1e10 : 0.85;
  if (c == 'H') {
    /* ISO 6336-2 Table 2, life factor Z_NT (table number cited alike by an
     * independent implementation; edition not verified) */
    /* St, V, Eh (and GGG, GTS, IF) with some pitting permitted */
    if (m->family != STRENGTH_FAMILY_NT && m->pitting_permitted) {
      N[0] = 6e5, f[0] = 1.6, N[1] = 1e7, f[1] = 1.3, N[2] = 1e9, f[2] = 1.0, N[3] = 1e10, f[3] = f10;
      return 4;
    }
    if (m->family == STRENGTH_FAMILY_NT) {
      N[0] = 1e5, f[0] = 1.3, N[1] = 2e6, f[1] = 1.0, N[2] = 1e10, f[2] = f10;
      return 3;
    }
    N[0] = 1e5, f[0] = 1.6, N[1] = 5e7, f[1] = 1.0, N[2] = 1e10, f[2] = f10;
    return 3;
  }
  /* ISO 6336-3 life factor Y_NT table (table number not verified) */
  if (m->family == STRENGTH_FAMILY_V || m->family == STRENGTH_FAMILY_ST) N[0] = 1e4, f[0] = 2.5;
  else if (m->family == STRENGTH_FAMILY_EH) N[0] = 1e3, f[0] = 2.5;
  else N[0] = 1e3, f[0] = 1.6; /* NT, NV (and GG, GGG ferritic) */
  N[1] = 3e6, f[1] = 1.0, N[2] = 1e10, f[2] = f10;
  return 3;
}

/* log-log interpolation between the points; flat outside */
static double loglog(const double *N, const double *f, int n, double x) {
  if (x <= N[0]) return f[0];
  for (int k = 0; k + 1 < n; ++k)
    if (x <= N[k + 1]) {
      double t = log(x / N[k]) / log(N[k + 1] / N[k]);
      return exp(log(f[k]) + t * (log(f[k + 1]) - log(f[k])));
    }
  return f[n - 1];
}

double strength_life_factor(const strength_material *m, char c, double N) {
  double Np[4], f[4];
  int n = life_points(m, c, Np, f);
  return loglog(Np, f, n, N);
}

double strength_sigma_G(const strength_input *in, const strength_result *r, int i, char c,
                        double N) {
  const strength_material *m = &in->mat[i];
  double Np[4], f[4];
  int n = life_points(m, c, Np, f);
  int kref = 0;
  while (kref < n && f[kref] > 1.0) ++kref; /* the knee: factor 1 */
  double Xs, Xr, lim;
  if (c == 'H') {
    lim = m->sigma_Hlim;
    Xr = r->Z_L * r->Z_v * r->Z_R * r->Z_W[i] * r->Z_X[i];
    /* static: Z_L Z_v Z_R = 1 and Z_X = 1, Z_W kept (ISO 6336-2 life factor
     * table note; clause not verified) */
    Xs = r->Z_W[i];
  } else {
    lim = m->sigma_Flim;
    double Yd_st;
    /* ISO 6336-3:2006 static relative notch sensitivity Y_δrelT (clause not verified) */
    double ys = r->Y_S[i];
    if (m->family == STRENGTH_FAMILY_EH) Yd_st = 0.44 * ys + 0.12;
    else if (m->family == STRENGTH_FAMILY_NT) Yd_st = 0.20 * ys + 0.60;
    else {
      double y02 = (m->yield > 0 ? m->yield : 800e6) * 1e-6;
      double k = m->family == STRENGTH_FAMILY_ST ? 0.93 * pow(200.0 / y02, 0.25) : 0.82 * pow(300.0 / y02, 0.25);
      Yd_st = (1.0 + k * (ys - 1.0)) / (1.0 + k);
    }
    Xr = r->Y_ST * r->Y_deltarelT[i] * r->Y_RrelT[i] * r->Y_X[i];
    Xs = r->Y_ST * Yd_st; /* static: Y_RrelT = Y_X = 1 */
  }
  double X;
  if (N <= Np[0]) X = Xs;
  else if (N >= Np[kref]) X = Xr;
  else {
    double t = log(N / Np[0]) / log(Np[kref] / Np[0]);
    X = exp(log(Xs) + t * (log(Xr) - log(Xs)));
  }
  return lim * loglog(Np, f, n, N) * X;
}

typedef struct {
  const strength_input *in;
  const strength_result *r;
  int i;
  char c;
  double ls;
} sn_ctx;

static double sn_f(double lN, void *p) {
  const sn_ctx *s = p;
  return log(strength_sigma_G(s->in, s->r, s->i, s->c, exp(lN))) - s->ls;
}

/* The S-N curve of gear i and criterion c under one rating, as
 * strength_sigma_G gives it. Between two tabulated points both of its
 * factors (the life factor's log-log line and X, interpolated in log N from
 * the static value to the reference one at the knee, a tabulated point) are
 * linear in log N in the log, so log σ_G is one straight line per segment
 * through its values at the points, and flat outside them: N for a stress
 * is read off in closed form. Kept per bin (bin_rating) so that the safety's
 * bisection, ~45 damage sums, inverts it without a root search per bin and
 * step (issue 17: that search was most of the pairs stage). A curve that does
 * not fall strictly from point to point keeps the root search. */
typedef struct {
  int n, falling;
  double lN[4], ls[4]; /* log N and log σ_G at the tabulated points */
  double s_first, s_last; /* σ_G there: the static strength and the endurance level */
} sn_curve;

static void sn_curve_of(const strength_input *in, const strength_result *r, int i, char c,
                        sn_curve *cv) {
  double Np[4], f[4];
  cv->n = life_points(&in->mat[i], c, Np, f);
  cv->falling = 1;
  for (int k = 0; k < cv->n; ++k) {
    double s = strength_sigma_G(in, r, i, c, Np[k]);
    if (k == 0) cv->s_first = s;
    if (k == cv->n - 1) cv->s_last = s;
    cv->lN[k] = log(Np[k]), cv->ls[k] = log(s);
    if (k && !(cv->ls[k] < cv->ls[k - 1])) cv->falling = 0;
  }
}

/* the root search of sigma_G(N) = sigma in [N_first, N_last] (GSL Brent) */
static double cycles_by_search(const strength_input *in, const strength_result *r, int i, char c,
                               const sn_curve *cv, double sigma) {
  sn_ctx s = {in, r, i, c, log(sigma)};
  gsl_function F = {sn_f, &s};
  gsl_root_fsolver *sv = gsl_root_fsolver_alloc(gsl_root_fsolver_brent);
  if (!sv) return NAN;
  int gs = gsl_root_fsolver_set(sv, &F, cv->lN[0], cv->lN[cv->n - 1]);
  double x = cv->lN[0];
  for (int it = 0; it < 200 && gs == GSL_SUCCESS; ++it) {
    if ((gs = gsl_root_fsolver_iterate(sv)) != GSL_SUCCESS) break;
    x = gsl_root_fsolver_root(sv);
    if (gsl_root_test_interval(gsl_root_fsolver_x_lower(sv), gsl_root_fsolver_x_upper(sv), 0, 1e-12) == GSL_SUCCESS) break;
  }
  gsl_root_fsolver_free(sv);
  return gs == GSL_SUCCESS ? exp(x) : NAN; /* the life check refuses a NaN */
}

static double cycles_on(const strength_input *in, const strength_result *r, int i, char c,
                        const sn_curve *cv, double sigma) {
  if (!(sigma > 0)) return INFINITY;
  if (sigma < cv->s_last) return INFINITY;
  if (sigma >= cv->s_first) return 1.0; /* beyond the static strength */
  if (!cv->falling) return cycles_by_search(in, r, i, c, cv, sigma);
  double l = log(sigma);
  int k = 0;
  while (k + 2 < cv->n && l < cv->ls[k + 1]) ++k; /* the segment ls[k] > l >= ls[k + 1] */
  double t = (l - cv->ls[k]) / (cv->ls[k + 1] - cv->ls[k]);
  return exp(cv->lN[k] + t * (cv->lN[k + 1] - cv->lN[k]));
}

double strength_cycles_to_failure(const strength_input *in, const strength_result *r, int i,
                                  char c, double sigma) {
  if (!(sigma > 0)) return INFINITY;
  sn_curve cv;
  sn_curve_of(in, r, i, c, &cv);
  return cycles_on(in, r, i, c, &cv, sigma);
}

/* ------------------------------------------------------------ spectrum */

dogbox_status strength_spectrum_from_time(const strength_time_bin *t, size_t n, double hours,
                                          double ratio, strength_bin *out, size_t *n_out,
                                          dogbox_error *err) {
  *n_out = 0;
  if (n == 0 || !t) {
    return dogbox_fail(err, DOGBOX_BAD_INPUT, "the load spectrum is empty (no time bins)");
  }
  if (!(hours > 0) || !isfinite(hours) || !(ratio > 0) || !isfinite(ratio)) {
    return dogbox_fail(err, DOGBOX_BAD_INPUT,
               "load spectrum: total hours and the ratio to the pinion must be finite and > 0 "
               "(got %g h, ratio %g)", hours, ratio);
  }
  double sum = 0;
  for (size_t k = 0; k < n; ++k) {
    if (!isfinite(t[k].torque) || !isfinite(t[k].speed) || !isfinite(t[k].share) ||
        !(t[k].share >= 0) || (t[k].torque > 0 && t[k].share > 0 && !(t[k].speed > 0))) {
      return dogbox_fail(err, DOGBOX_BAD_INPUT,
                 "load spectrum time bin %zu: share must be >= 0, and speed > 0 where torque > 0 "
                 "(got %g N·m, %g rad/s, share %g)", k + 1, t[k].torque, t[k].speed, t[k].share);
    }
    sum += t[k].share; /* the drive-less bins count for time too */
  }
  double loaded = 0;
  for (size_t k = 0; k < n; ++k)
    if (t[k].torque > 0) loaded += t[k].share;
  if (!(loaded > 0)) {
    return dogbox_fail(err, DOGBOX_BAD_INPUT,
               "load spectrum: no time bin has a positive torque and a positive share");
  }
  for (size_t k = 0; k < n; ++k) {
    if (!(t[k].torque > 0) || !(t[k].share > 0)) continue;
    strength_bin *b = &out[(*n_out)++];
    b->torque = t[k].torque * ratio;
    b->speed = t[k].speed / ratio;
    b->revolutions = t[k].share / sum * hours * 3600.0 * b->speed / (2.0 * M_PI);
  }
  return 0;
}

void strength_bin_cycles(const strength_input *in, const strength_bin *b, double scale,
                         double cycles[2]) {
  cycles[0] = b->revolutions * scale;
  cycles[1] = b->revolutions * scale * in->z[0] / in->z[1];
}

typedef struct {
  strength_input in;
  strength_result r;
  double cycles[2];
  sn_curve curve[2][2]; /* [criterion: 0 pitting, 1 bending][gear] */
} bin_rating;

static dogbox_status rate_bins(const strength_input *in, const strength_bin *bins, size_t n,
                               double scale, bin_rating *br, dogbox_error *err) {
  for (size_t k = 0; k < n; ++k) {
    if (!(bins[k].torque > 0) || !(bins[k].speed > 0) || !(bins[k].revolutions >= 0) ||
        !isfinite(bins[k].revolutions) || !isfinite(bins[k].torque) || !isfinite(bins[k].speed)) {
      return dogbox_fail(err, DOGBOX_BAD_INPUT,
                 "load spectrum bin %zu: torque and speed must be > 0 and revolutions >= 0 "
                 "(got %g N·m, %g rad/s, %g rev)",
                 k + 1, bins[k].torque, bins[k].speed, bins[k].revolutions);
    }
    br[k].in = *in;
    br[k].in.torque = bins[k].torque;
    br[k].in.speed = bins[k].speed;
    dogbox_status st = strength_rate(&br[k].in, NULL, &br[k].r, err);
    if (st) return st;
    strength_bin_cycles(in, &bins[k], scale, br[k].cycles);
    for (int c = 0; c < 2; ++c)
      for (int i = 0; i < 2; ++i) sn_curve_of(&br[k].in, &br[k].r, i, c ? 'F' : 'H', &br[k].curve[c][i]);
  }
  return 0;
}

static double damage_at(const bin_rating *br, size_t n, int c, int i, double lambda) {
  double D = 0;
  for (size_t k = 0; k < n; ++k) {
    if (br[k].cycles[i] <= 0) continue;
    double s = lambda * (c == 0 ? br[k].r.sigma_H[i] : br[k].r.sigma_F[i]);
    double Nf = cycles_on(&br[k].in, &br[k].r, i, c == 0 ? 'H' : 'F', &br[k].curve[c][i], s);
    /* infinite: no damage; NaN (Brent's search failed, or its solver could
     * not be allocated): no damage can be told, and the caller's finite
     * check refuses it, instead of counting the bin as undamaging */
    if (isnan(Nf)) return NAN;
    if (isfinite(Nf)) D += br[k].cycles[i] / Nf;
  }
  return D;
}

/* the stress factor λ that makes D = 1; the safety is λ */
static double safety_of(const bin_rating *br, size_t n, int c, int i) {
  double lo = 1e-3, hi = 1e3;
  double dhi = damage_at(br, n, c, i, hi), dlo = damage_at(br, n, c, i, lo);
  if (isnan(dhi) || isnan(dlo)) return NAN; /* refused by the caller's finite check */
  if (dhi < 1.0) return hi;
  if (dlo >= 1.0) return lo;
  /* bisection in log λ: D(λ) is monotone but steps where a bin crosses the
   * endurance level, which a bracketing bisection handles and Brent's
   * interpolation gains nothing on */
  for (int it = 0; it < 200 && hi / lo > 1.0 + 1e-12; ++it) {
    double mid = sqrt(lo * hi), d = damage_at(br, n, c, i, mid);
    if (isnan(d)) return NAN;
    if (d < 1.0) lo = mid;
    else hi = mid;
  }
  return sqrt(lo * hi);
}

dogbox_status strength_miner(const strength_input *in, const strength_bin *bins, size_t n,
                             double scale, strength_life *o, dogbox_error *err) {
  memset(o, 0, sizeof *o);
  if (n == 0) {
    return dogbox_fail(err, DOGBOX_BAD_INPUT, "the load spectrum is empty");
  }
  if (!(scale > 0)) {
    return dogbox_fail(err, DOGBOX_BAD_INPUT, "spectrum scale must be > 0 (got %g)", scale);
  }
  bin_rating *br = calloc(n, sizeof *br);
  if (!br) {
    return dogbox_fail(err, DOGBOX_NO_MEMORY, "out of memory");
  }
  dogbox_status st = rate_bins(in, bins, n, scale, br, err);
  if (st) {
    free(br);
    return st;
  }
  for (size_t k = 0; k < n; ++k) o->spectrum_h += bins[k].revolutions * scale / (bins[k].speed / (2 * M_PI)) / 3600.0;
  double Dmax = 0;
  const char *crit[2] = {"pitting", "bending"}, *gear[2] = {"pinion", "wheel"};
  double Smin = INFINITY;
  for (int c = 0; c < 2; ++c)
    for (int i = 0; i < 2; ++i) {
      o->damage[c][i] = damage_at(br, n, c, i, 1.0);
      if (o->damage[c][i] > Dmax) Dmax = o->damage[c][i];
      double S = safety_of(br, n, c, i);
      if (c == 0) o->S_H[i] = S;
      else o->S_F[i] = S;
      double rel = S / (c == 0 ? in->S_Hmin : in->S_Fmin);
      if (rel < Smin) {
        Smin = rel;
        snprintf(o->limiting, sizeof o->limiting, "%s, %s", crit[c], gear[i]);
      }
    }
  o->life_h = Dmax > 0 ? o->spectrum_h / Dmax : INFINITY;
  free(br);
  return 0;
}

/* ---------------------------------------------------------------- sizing */

static dogbox_status smallest_rel_safety(const strength_input *in, const strength_bin *bins,
                                         size_t n, double scale, double *s, dogbox_error *err) {
  strength_life L;
  dogbox_status st = strength_miner(in, bins, n, scale, &L, err);
  if (st) return st;
  /* fmin would pass over a NaN safety (a failed search) as if it were none */
  for (int i = 0; i < 2; ++i)
    if (isnan(L.S_H[i]) || isnan(L.S_F[i]))
      return dogbox_fail(err, DOGBOX_NUMERICAL, "the safety of the %s is not a finite number",
                         i ? "wheel" : "pinion");
  *s = fmin(fmin(L.S_H[0], L.S_H[1]) / in->S_Hmin, fmin(L.S_F[0], L.S_F[1]) / in->S_Fmin);
  return 0;
}

dogbox_status strength_size_width(const strength_input *in0, const strength_bin *bins, size_t n,
                                  double scale, double b_min, double b_max, double *b,
                                  dogbox_error *err) {
  if (!(b_min > 0) || !(b_max > b_min)) {
    return dogbox_fail(err, DOGBOX_BAD_INPUT,
                       "width range must satisfy 0 < b_min < b_max (got %g, %g m)", b_min, b_max);
  }
  strength_input in = *in0;
  double s;
  in.b = b_max;
  dogbox_status st = smallest_rel_safety(&in, bins, n, scale, &s, err);
  if (st) return st;
  if (s < 1.0) {
    return dogbox_fail(err, DOGBOX_NO_SOLUTION,
               "even a face width of %.1f mm does not reach the required safeties (smallest "
               "safety / required = %.3f)", b_max * 1e3, s);
  }
  in.b = b_min;
  if ((st = smallest_rel_safety(&in, bins, n, scale, &s, err))) return st;
  if (s >= 1.0) {
    *b = b_min;
    return 0;
  }
  /* bisection: the safety rises with b (K_Hβ grows slowly), to 1 µm */
  double lo = b_min, hi = b_max;
  while (hi - lo > 1e-6) {
    in.b = 0.5 * (lo + hi);
    if ((st = smallest_rel_safety(&in, bins, n, scale, &s, err))) return st;
    if (s >= 1.0) hi = in.b;
    else lo = in.b;
  }
  *b = hi;
  return 0;
}

typedef struct {
  const geartooth_pair *base;
  const geartooth_limits *lim;
  const strength_input *in;
  const strength_bin *bins;
  size_t n;
  double scale;
} x_ctx;

/* smallest relative safety at x1, or -1 where the pair fails a check */
static double safety_at_x(double x1, void *p) {
  const x_ctx *c = p;
  geartooth_pair_params pp = c->base->p;
  pp.x[0] = x1;
  pp.a = c->base->a;
  geartooth_pair g;
  dogbox_error ge;
  if (geartooth_pair_make(&pp, c->lim, &g, &ge) != 0 || !g.all_pass) return -1.0;
  strength_input in = *c->in;
  strength_input_from_geartooth(&g, &in);
  double s;
  if (smallest_rel_safety(&in, c->bins, c->n, c->scale, &s, NULL)) return -1.0;
  return s;
}

static double neg_safety(double x, void *p) { return -safety_at_x(x, p); }

/* The grid of strength_best_x1: x_lo, x_lo + step, ... up to x_hi, as a sum
 * of steps (the points the search has always used) */
#define X1_STEP 0.01
#define X1_COARSE 10 /* every 10th point first: a 0.1 grid */

dogbox_status strength_best_x1(const geartooth_pair *base, const geartooth_limits *lim,
                               const strength_input *in, const strength_bin *bins, size_t n,
                               double scale, double x_lo, double x_hi, double *x1, double *smallest,
                               dogbox_error *err) {
  x_ctx c = {base, lim, in, bins, n, scale};
  const double step = X1_STEP;
  int ng = 0;
  for (double x = x_lo; x <= x_hi + 1e-9; x += step) ++ng;
  if (ng < 1) ng = 1;
  double *gx = malloc((size_t)ng * 2 * sizeof *gx);
  if (!gx) return dogbox_fail(err, DOGBOX_NO_MEMORY, "out of memory");
  double *gs = gx + ng;
  {
    int k = 0;
    for (double x = x_lo; x <= x_hi + 1e-9 && k < ng; x += step) gx[k] = x, gs[k++] = NAN;
    ng = k;
  }
  /* The smallest safety is the least of the pinion's and the wheel's
   * pitting and bending safeties; with x2 = -x1 the pinion's bending safety
   * rises with x1 and the wheel's falls, and each geometric check holds on an
   * interval of x1: one feasible interval with one peak. So the 0.1 grid
   * finds the peak's neighbourhood and the 0.01 grid is searched only
   * within 0.1 of the coarse best, with the same answer as the whole 0.01
   * grid (the first largest point) at a fifth of the evaluations. Where the
   * coarse points do not show one interval with one peak, or find no
   * feasible point, the whole grid is searched as before. */
  int coarse_best = -1, feasible_runs = 0, peaks_ok = 1, prev_feasible = 0;
  double prev_s = -INFINITY;
  int falling = 0;
  for (int k = 0; k < ng; k += X1_COARSE) {
    gs[k] = safety_at_x(gx[k], &c);
    int f = gs[k] > 0;
    if (f && !prev_feasible) ++feasible_runs;
    if (f) {
      if (prev_feasible && gs[k] < prev_s) falling = 1;
      else if (prev_feasible && falling && gs[k] > prev_s) peaks_ok = 0; /* rises again */
      if (coarse_best < 0 || gs[k] > gs[coarse_best]) coarse_best = k;
      prev_s = gs[k];
    }
    prev_feasible = f;
  }
  int lo_k = 0, hi_k = ng - 1;
  if (coarse_best >= 0 && feasible_runs == 1 && peaks_ok) {
    lo_k = coarse_best - X1_COARSE > 0 ? coarse_best - X1_COARSE : 0;
    hi_k = coarse_best + X1_COARSE < ng - 1 ? coarse_best + X1_COARSE : ng - 1;
  }
  double best = -1.0, bx = NAN;
  int bk = -1;
  for (int k = lo_k; k <= hi_k; ++k) {
    if (isnan(gs[k])) gs[k] = safety_at_x(gx[k], &c);
    if (gs[k] > best) best = gs[k], bx = gx[k], bk = k;
  }
  if (!(best > 0)) {
    free(gx);
    return dogbox_fail(err, DOGBOX_NO_SOLUTION,
               "no profile shift x1 in [%.2f, %.2f] gives a pair that passes every geometric check",
               x_lo, x_hi);
  }
  /* refine inside the bracket around the best grid point (GSL Brent); the
   * bracket's ends are grid points whose safeties are known when they are
   * the grid's own x */
  double a = fmax(x_lo, bx - step), b = fmin(x_hi, bx + step), sa = -1, sb = -1;
  if (b > a) {
    sa = bk > 0 && gx[bk - 1] == a && !isnan(gs[bk - 1]) ? gs[bk - 1] : safety_at_x(a, &c);
    if (sa > 0 && sa < best)
      sb = bk + 1 < ng && gx[bk + 1] == b && !isnan(gs[bk + 1]) ? gs[bk + 1] : safety_at_x(b, &c);
  }
  free(gx);
  if (b > a && sa > 0 && sb > 0 && sa < best && sb < best) {
    gsl_function F = {neg_safety, &c};
    gsl_min_fminimizer *m = gsl_min_fminimizer_alloc(gsl_min_fminimizer_brent);
    if (!m) return dogbox_fail(err, DOGBOX_NO_MEMORY, "out of memory");
    if (gsl_min_fminimizer_set_with_values(m, &F, bx, -best, a, -sa, b, -sb) == GSL_SUCCESS) {
      for (int it = 0; it < 60; ++it) {
        /* a failed step keeps the grid's best, which is already a result */
        if (gsl_min_fminimizer_iterate(m) != GSL_SUCCESS) break;
        if (gsl_min_test_interval(gsl_min_fminimizer_x_lower(m), gsl_min_fminimizer_x_upper(m), 1e-5, 0) == GSL_SUCCESS) break;
      }
      /* the minimiser keeps f at its best point: -safety there */
      double xm = gsl_min_fminimizer_x_minimum(m), sm = -gsl_min_fminimizer_f_minimum(m);
      if (sm > best) best = sm, bx = xm;
    }
    gsl_min_fminimizer_free(m);
  }
  *x1 = bx;
  *smallest = best;
  return 0;
}
