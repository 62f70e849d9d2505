/* tyre.c — Magic Formula 1996 with Pacejka's combined-slip similarity method
 * (thesis §2.3.4, eq. 72–94), camber neglected, friction scaled by λ (§5.1).
 * SPDX-License-Identifier: GPL-3.0-or-later */
#include <math.h>

#include "internal.h"
#include "sim.h"

typedef sim_mf mf_coef;

double sim_tyre_friction_y(const sim_tyre_params *t, double Fz) {
  return sim_mf_friction_y(t, sim_mf_dfz(t, Fz)); /* eq. (87), (94) */
}

double sim_tyre_cornering_stiffness(const sim_tyre_params *t, double Fz) {
  return sim_mf_cornering_stiffness(t, Fz); /* eq. (90) */
}

double sim_tyre_slip_stiffness(const sim_tyre_params *t, double Fz) {
  return t->pKx1 * Fz * exp(t->pKx3 * (Fz - t->Fz0) / t->Fz0); /* eq. (85) */
}

void sim_mf_init(const sim_tyre_params *t, double Fz, sim_mf *c) {
  sim_mf_init_lateral_inline(t, Fz, c);
  sim_mf_init_bx(t, c);
}

void sim_mf_init_lateral(const sim_tyre_params *t, double Fz, sim_mf *c) {
  sim_mf_init_lateral_inline(t, Fz, c);
}

void sim_tyre_forces(const sim_tyre_params *t, double Fz, double K, double alpha, double *Fx,
                     double *Fy) {
  mf_coef c;
  sim_mf_init(t, Fz, &c);
  sim_mf_forces(&c, K, tan(alpha), Fx, Fy);
}

void sim_mf_forces(const sim_mf *cp, double K, double tan_alpha, double *Fx, double *Fy) {
  *Fx = *Fy = 0.0;
  double Fz = cp->Fz;
  if (!(Fz > 0.0)) return;
  const mf_coef c = *cp;
  double sx, sy, sg;
  if (!sim_mf_similarity(K, tan_alpha, &sx, &sy, &sg)) return;
  /* a zero component needs no shape (the lap simulation evaluates many
   * free-rolling front tyres, K = 0) */
  if (sx != 0.0) *Fx = sx / sg * Fz * c.Dx * sim_mf_shape(c.Bx, c.Cx, c.Ex, sg); /* eq. (79) */
  if (sy != 0.0) *Fy = sy / sg * Fz * c.Dy * sim_mf_shape(c.By, c.Cy, c.Ey, sg); /* eq. (80) */
}

static double fx_of(const sim_mf *t, double ta, double K) { return sim_mf_fx(t, K, ta); }

/* g(k) = sgn·F_x(sgn·k) − target, and its point for the slope g'(k) =
 * ∂F_x/∂K at sgn·k (sim_mf_fx_dk) */
static double g_at(const sim_mf *t, double ta, double sgn, double target, double k, sim_mf_fx_point *p) {
  return sgn * sim_mf_fx_eval(t, sgn * k, ta, p) - target;
}

/* Newton from the warm start, safeguarded by a bracket. Hand-written rather
 * than GSL's fdfsolver: it runs four times per 1 ms step, and from last step's
 * slip ratio it converges in one or two iterations; the bracket (the force
 * rises monotonically from K = 0 up to the peak) keeps it from leaving the
 * stable side of the curve. The slope is the analytic one of
 * sim_mf_fx_slope: a finite difference cost a second force per iteration. */
double sim_tyre_slip_for_force(const sim_tyre_params *tp, double Fz, double alpha, double Fx,
                               double K_guess, int *saturated) {
  sim_mf c;
  sim_mf_init(tp, Fz, &c);
  double fy;
  return sim_mf_slip_for_force(&c, tan(alpha), Fx, K_guess, saturated, &fy);
}

double sim_mf_slip_for_force(const sim_mf *t, double ta, double Fx, double K_guess,
                             int *saturated, double *Fy) {
  *saturated = 0;
  if (!(t->Fz > 0.0) || Fx == 0.0) {
    *Fy = sim_mf_fy(t, 0.0, ta);
    return 0.0;
  }
  double sgn = Fx > 0 ? 1.0 : -1.0, target = fabs(Fx);
  /* work with g(k) = sgn·Fx(sgn·k) − target on k in [0, k_peak] */
  /* fast path: a few Newton steps from last step's slip ratio, accepted only
   * on the rising side of the curve (positive slope) */
  double k = fabs(K_guess);
  /* the force is matched to 0.3 % (or 0.5 N): it sets the slip ratio, and
   * through it the lateral force; the longitudinal force itself is the
   * demanded one */
  const double tol = 3e-3 * target + 0.5;
  if (K_guess * sgn > 0.0) {
    for (int it = 0; it < 4; ++it) {
      sim_mf_fx_point p;
      double g = g_at(t, ta, sgn, target, k, &p);
      double dg = sim_mf_fx_dk(t, &p);
      if (fabs(g) <= tol) {
        double kp = dg > 0.0 ? k - g / dg : k;
        if (!(kp > 0.0)) kp = k;
        *Fy = sim_mf_fy(t, sgn * kp, ta);
        return sgn * kp;
      }
      if (!(dg > 0.0)) break;
      double kn = k - g / dg;
      if (!(kn > 0.0)) break;
      if (fabs(kn - k) <= 1e-10 + 1e-8 * k) {
        *Fy = sim_mf_fy(t, sgn * kn, ta);
        return sgn * kn;
      }
      k = kn;
    }
  }
  /* bracket from small slip upwards: the peak of the combined force lies
   * near that of pure slip, C arctan(...) = π/2 */
  double lo = 0.0, hi = 0.02, g_hi = sgn * fx_of(t, ta, sgn * hi) - target;
  double prev_f = -target;
  while (g_hi < 0.0) {
    double kmax = sgn > 0 ? 2.0 : 0.95; /* K = −1 is a locked wheel */
    int at_end = hi >= kmax;
    double nh = fmin(hi * 1.6, kmax);
    double gn = sgn * fx_of(t, ta, sgn * nh) - target;
    if (gn <= g_hi || at_end) {
      /* past the peak without reaching the target: saturated */
      *saturated = 1;
      /* refine the peak by golden section on [lo, nh] */
      double a = lo, b = nh;
      const double gr = 0.6180339887498949;
      for (int it = 0; it < 40; ++it) {
        double x1 = b - gr * (b - a), x2 = a + gr * (b - a);
        if (sgn * fx_of(t, ta, sgn * x1) > sgn * fx_of(t, ta, sgn * x2)) b = x2;
        else a = x1;
      }
      *Fy = sim_mf_fy(t, sgn * 0.5 * (a + b), ta);
      return sgn * 0.5 * (a + b);
    }
    lo = hi, prev_f = g_hi;
    hi = nh, g_hi = gn;
  }
  k = fabs(K_guess);
  if (!(k > lo && k < hi)) k = lo + (hi - lo) * (-prev_f) / (g_hi - prev_f);
  for (int it = 0; it < 50; ++it) {
    sim_mf_fx_point p;
    double g = g_at(t, ta, sgn, target, k, &p);
    if (fabs(g) <= tol) {
      double dg = sim_mf_fx_dk(t, &p);
      double kp = dg > 0 ? k - g / dg : k;
      if (kp > lo && kp < hi) k = kp;
      break;
    }
    if (g < 0) lo = k;
    else hi = k;
    double dg = sim_mf_fx_dk(t, &p);
    double kn = dg > 0 ? k - g / dg : 0.5 * (lo + hi);
    if (!(kn > lo && kn < hi)) kn = 0.5 * (lo + hi);
    if (fabs(kn - k) < 1e-13) {
      k = kn;
      break;
    }
    k = kn;
  }
  *Fy = sim_mf_fy(t, sgn * k, ta);
  return sgn * k;
}

/* Two independent slip solves (the front pair, the rear pair of a slipping
 * differential) as sim_mf_slip_for_force each, their warm-started Newton
 * iterations run in lockstep: the step is latency-bound, and one wheel's
 * chain of divisions, square roots and arctangents can then overlap the
 * other's, where two calls ran one after the other. Per wheel the same
 * operations in the same order as sim_mf_slip_for_force's fast path (below),
 * so bit for bit its results; a wheel the fast path does not settle runs the
 * whole search (sim_mf_slip_for_force, which starts again from the warm
 * start). */
void sim_mf_slip_for_force2(const sim_mf *m0, const sim_mf *m1, const double *ta, const double *F,
                            double *K, int *sat, double *Fy) {
  const sim_mf *m[2] = {m0, m1};
  double sgn[2], target[2], tol[2], k[2], kacc[2];
  int state[2]; /* 0: iterating, 1: accepted at kacc, 2: settled, 3: the whole search */
  for (int j = 0; j < 2; ++j) {
    sat[j] = 0;
    if (!(m[j]->Fz > 0.0) || F[j] == 0.0) {
      state[j] = 2, K[j] = 0.0, Fy[j] = sim_mf_fy(m[j], 0.0, ta[j]);
      continue;
    }
    sgn[j] = F[j] > 0 ? 1.0 : -1.0, target[j] = fabs(F[j]);
    k[j] = fabs(K[j]);
    tol[j] = 3e-3 * target[j] + 0.5;
    state[j] = K[j] * sgn[j] > 0.0 ? 0 : 3;
  }
  for (int it = 0; it < 4 && (state[0] == 0 || state[1] == 0); ++it) {
    double g[2] = {0, 0}, dg[2] = {0, 0};
    for (int j = 0; j < 2; ++j) {
      if (state[j] != 0) continue;
      sim_mf_fx_point p;
      g[j] = sgn[j] * sim_mf_fx_eval(m[j], sgn[j] * k[j], ta[j], &p) - target[j];
      dg[j] = sim_mf_fx_dk(m[j], &p);
    }
    for (int j = 0; j < 2; ++j) {
      if (state[j] != 0) continue;
      if (fabs(g[j]) <= tol[j]) {
        double kp = dg[j] > 0.0 ? k[j] - g[j] / dg[j] : k[j];
        if (!(kp > 0.0)) kp = k[j];
        state[j] = 1, kacc[j] = kp;
        continue;
      }
      if (!(dg[j] > 0.0)) { state[j] = 3; continue; }
      double kn = k[j] - g[j] / dg[j];
      if (!(kn > 0.0)) { state[j] = 3; continue; }
      if (fabs(kn - k[j]) <= 1e-10 + 1e-8 * k[j]) { state[j] = 1, kacc[j] = kn; continue; }
      k[j] = kn;
    }
  }
  for (int j = 0; j < 2; ++j) {
    if (state[j] == 1) K[j] = sgn[j] * kacc[j], Fy[j] = sim_mf_fy(m[j], K[j], ta[j]);
    else if (state[j] != 2) K[j] = sim_mf_slip_for_force(m[j], ta[j], F[j], K[j], &sat[j], &Fy[j]);
  }
}
