/* analytic.c — the analytical gear-ratio optimum of thesis §2.2 (eq. 4–30),
 * the launch of §2.2/§5.4 and the launch-ability first gear of eq. (208).
 *
 * Engine speeds are crankshaft angular speeds w (rad/s). With w = (π/30) n
 * every equation of the thesis keeps its form; eq. (7) becomes
 *   f(w) = dw/dt = [ i² T(w) / R² − c R w² / i ] / m,  c = ½ ρ C_D A,
 * which is eq. (7) multiplied by π/30 on both sides, so ∫ dw / f = ∫ dn / f.
 * SPDX-License-Identifier: GPL-3.0-or-later */
#include "sim.h"

#include <IpStdCInterface.h>
#include "internal.h"
#include "lazylib.h"
#include <gsl/gsl_errno.h>
#include <gsl/gsl_integration.h>
#include <gsl/gsl_multimin.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#define QUAD_LIMIT 200
/* Grid used to find the first sign change of eq. (14)'s residual and to check
 * that f stays positive: fine enough for any dynamometer curve (19 rpm steps
 * at 9500 rpm), cheap next to the quadrature. */
#define SCAN_POINTS 500

static double drag_c(const sim_vehicle_params *v) { return 0.5 * v->air_density * v->drag_area; }

double sim_analytic_f(const sim_engine *e, const sim_vehicle_params *v, double i, double w) {
  double R = v->tyre.rolling_radius;
  /* eq. (7) */
  return (i * i * sim_engine_torque(e, w) / (R * R) - drag_c(v) * R * w * w / i) / v->mass;
}

double sim_analytic_df_di(const sim_engine *e, const sim_vehicle_params *v, double i, double w) {
  double R = v->tyre.rolling_radius;
  /* eq. (24) */
  return (2.0 * i * sim_engine_torque(e, w) / (R * R) + drag_c(v) * R * w * w / (i * i)) /
         v->mass;
}

double sim_analytic_last_ratio(const sim_engine *e, const sim_vehicle_params *v,
                               const sim_analytic_params *p) {
  /* eq. (30): U_max = w_max R / i_m */
  return sim_engine_params_of(e)->w_max * v->tyre.rolling_radius / p->u_max;
}

/* ---------------------------------------------------------------- helpers */

typedef struct {
  const sim_engine *e;
  const sim_vehicle_params *v;
  double i;
  int squared; /* 0: 1/f ; 1: (∂f/∂i) / f² */
} integrand_ctx;

static double integrand(double w, void *vp) {
  const integrand_ctx *c = vp;
  double f = sim_analytic_f(c->e, c->v, c->i, w);
  if (!c->squared) return 1.0 / f;
  return sim_analytic_df_di(c->e, c->v, c->i, w) / (f * f);
}

/* ∫_a^b of the integrand, GSL adaptive Gauss–Kronrod (QAG, 21 points): the
 * integrand is smooth but for the kink of the linear low-speed segment. */
static int quad(gsl_integration_workspace *ws, const sim_engine *e, const sim_vehicle_params *v,
                double i, int squared, double a, double b, double *out) {
  if (b <= a) {
    *out = 0.0;
    return 0;
  }
  integrand_ctx c = {e, v, i, squared};
  gsl_function fn = {integrand, &c};
  double abserr;
  int s = gsl_integration_qag(&fn, a, b, 0.0, 1e-11, QUAD_LIMIT, GSL_INTEG_GAUSS21, ws, out,
                              &abserr);
  if (s == GSL_EROUND) s = GSL_SUCCESS; /* accuracy at the limit of doubles */
  return s == GSL_SUCCESS ? 0 : -1;
}

/* f must stay positive over [a, b], else the gear cannot accelerate there;
 * the same samples give the largest wheel torque in the gear. */
static int check_positive(const sim_engine *e, const sim_vehicle_params *v, double i, double a,
                          double b, int gear, double *torque_peak, dogbox_error *err) {
  *torque_peak = 0.0;
  for (int k = 0; k <= 64; ++k) {
    double w = a + (b - a) * k / 64.0;
    *torque_peak = fmax(*torque_peak, i * sim_engine_torque(e, w));
    if (!(sim_analytic_f(e, v, i, w) > 0.0)) {
      double u = w * v->tyre.rolling_radius / i * 3.6;
      return dogbox_fail(err, DOGBOX_BAD_INPUT,
                         "gear %d (total ratio %.4g) cannot accelerate at %.0f rpm (%.1f km/h): "
                         "drag is not below drive there, so U_max is out of reach with these "
                         "ratios",
                         gear, i, w / SIM_RPM_TO_RAD_S, u);
    }
  }
  return 0;
}

typedef struct {
  const sim_engine *e;
  double target; /* N·m */
  double r;      /* eq. (14) step ratio */
} root_ctx;

static double start_residual(double w, void *vp) {
  const root_ctx *c = vp;
  return sim_engine_torque(c->e, w) - c->target;
}

/* eq. (14): T(w) − r T(r w) */
static double upshift_residual(double w, void *vp) {
  const root_ctx *c = vp;
  return sim_engine_torque(c->e, w) - c->r * sim_engine_torque(c->e, c->r * w);
}

/* The torque curve above its peak: the least torque there, and whether it
 * falls all the way (the thesis's launch of §2.2 supposes it does). A curve
 * that rises again before n_max (RGP007's YFZ450 table: 32.27 N·m at 8500
 * rpm, 32.40 at 9500) makes eq. (27) two-rooted for T_r,max/i_1 between the
 * two; scanned at SCAN_POINTS speeds, as eq. (14)'s root. */
static void falling_branch(const sim_engine *e, double *t_min, double *w_min, int *monotone) {
  const sim_engine_params *ep = sim_engine_params_of(e);
  double w_peak = sim_engine_w_torque_peak(e), prev = sim_engine_torque(e, w_peak);
  *t_min = prev, *w_min = w_peak, *monotone = 1;
  for (int k = 1; k <= SCAN_POINTS; ++k) {
    double w = w_peak + (ep->w_max - w_peak) * k / SCAN_POINTS, T = sim_engine_torque(e, w);
    if (T > prev) *monotone = 0;
    if (T < *t_min) *t_min = T, *w_min = w;
    prev = T;
  }
}

/* n_start of eq. (27) on the falling side of the torque curve, with the two
 * edge cases of §2.2; the slope dT/dw there feeds eq. (28). With a curve that
 * rises again before n_max, n_start is the first speed above the peak where
 * i_1 T(n) falls to T_r,max (the launch holds the engine there: above it the
 * tyres would be asked for more than T_r,max), and n_max only when i_1 T(n)
 * exceeds T_r,max everywhere above the peak. Taking n_max as soon as
 * T(n_max) ≥ T_r,max/i_1, as before, made n_start jump by 1000 rpm at
 * i_1 = T_r,max/T(n_max) and eq. (21) with it: Ipopt's "restoration failed"
 * for RGP007 at 4 gears, whose optimum sat on that jump. */
static int start_speed(const sim_engine *e, double Tr, double i1, double *w_start,
                       sim_start_case *sc) {
  const sim_engine_params *ep = sim_engine_params_of(e);
  double w_peak = sim_engine_w_torque_peak(e), target = Tr / i1;
  double t_min, w_min;
  int monotone;
  falling_branch(e, &t_min, &w_min, &monotone);
  if (target <= (monotone ? sim_engine_torque(e, ep->w_max) : t_min)) {
    *w_start = ep->w_max;
    *sc = SIM_START_AT_MAX;
    return 0;
  }
  if (target >= sim_engine_torque(e, w_peak)) {
    *w_start = w_peak;
    *sc = SIM_START_AT_PEAK;
    return 0;
  }
  root_ctx c = {e, target, 0.0};
  *sc = SIM_START_EQ27;
  if (monotone) return sim_brent(start_residual, &c, w_peak, ep->w_max, 1e-13, w_start);
  /* the first scanned speed at or below the target brackets the first root */
  double a = w_peak;
  for (int k = 1; k <= SCAN_POINTS; ++k) {
    double b = w_peak + (ep->w_max - w_peak) * k / SCAN_POINTS;
    if (start_residual(b, &c) <= 0) {
      if (start_residual(b, &c) == 0) return *w_start = b, 0;
      return sim_brent(start_residual, &c, a, b, 1e-13, w_start);
    }
    a = b;
  }
  return -1; /* not reached: target > t_min */
}

/* Upshift speed n_2,k from eq. (14): the first speed above the gear's entry
 * speed where T(w) − r T(r w) turns from positive to negative; condition (15)
 * asks it to be positive everywhere below. Otherwise n_max. */
static int upshift_speed(const sim_engine *e, double r, double w_lo, double *w2, int *eq14) {
  const sim_engine_params *ep = sim_engine_params_of(e);
  root_ctx c = {e, 0.0, r};
  double a = w_lo, ga = upshift_residual(a, &c);
  *w2 = ep->w_max;
  *eq14 = 0;
  if (!(ga > 0.0) || w_lo >= ep->w_max) return 0;
  for (int k = 1; k <= SCAN_POINTS; ++k) {
    double b = w_lo + (ep->w_max - w_lo) * k / SCAN_POINTS, gb = upshift_residual(b, &c);
    if (gb <= 0.0) {
      if (k == SCAN_POINTS && gb == 0.0) return 0; /* the root is n_max itself */
      if (sim_brent(upshift_residual, &c, a, b, 1e-13, w2) != 0) return -1;
      *eq14 = 1;
      return 0;
    }
    a = b;
  }
  return 0;
}

dogbox_status sim_analytic_shift_speeds(const sim_engine *e, double wheel_torque_max, int gears,
                                        const double *ratio, double *w_start,
                                        sim_start_case *start_case, double *w_upshift,
                                        int *upshift_eq14, dogbox_error *err) {
  if (gears < 1 || gears > SIM_MAX_GEARS) {
    return dogbox_fail(err, DOGBOX_BAD_INPUT, "gears must be 1 to %d (got %d)", SIM_MAX_GEARS, gears);
  }
  sim_start_case sc;
  if (start_speed(e, wheel_torque_max, ratio[0], w_start, &sc) != 0) {
    return dogbox_fail(err, DOGBOX_NUMERICAL, "eq. (27): cannot solve for n_start");
  }
  if (start_case) *start_case = sc;
  double lo = *w_start;
  for (int k = 0; k < gears - 1; ++k) {
    double r = ratio[k + 1] / ratio[k];
    int eq14;
    if (upshift_speed(e, r, lo, &w_upshift[k], &eq14) != 0) {
      return dogbox_fail(err, DOGBOX_NUMERICAL, "eq. (14): root solver failed in gear %d", k + 1);
    }
    if (upshift_eq14) upshift_eq14[k] = eq14;
    lo = r * w_upshift[k]; /* eq. (11) */
  }
  return 0;
}

/* Launch: constant rear-wheel torque (the clutch slips with the engine held
 * at n_start) from standstill to the speed where the engine turns at n_start
 * in first gear. Rotating inertias are neglected, as in eq. (4). With
 * F − c u² the net force, t = m / √(F c) · artanh(u √(c/F)). */
static int launch_time(const sim_engine *e, const sim_vehicle_params *v, double Tr, double i1,
                       double w_start, double *t, dogbox_error *err) {
  double R = v->tyre.rolling_radius, c = drag_c(v);
  double Tw = fmin(Tr, i1 * sim_engine_torque(e, w_start));
  double F = Tw / R, u = w_start * R / i1;
  if (!(F > c * u * u)) {
    return dogbox_fail(err, DOGBOX_BAD_INPUT,
               "launch: wheel torque %.4g N·m cannot overcome drag at %.1f km/h", Tw, u * 3.6);
  }
  *t = c > 0.0 ? v->mass / sqrt(F * c) * atanh(u * sqrt(c / F)) : v->mass * u / F;
  return 0;
}

/* ∂t_launch/∂i_1. The launch depends on i_1 through the end speed
 * u = w_start R / i_1 and, when the engine cannot reach T_r,max (n_start at the
 * torque peak), through the force F = i_1 T(w_start) / R. With
 * t = m ∫_0^u dv / (F − c v²):  ∂t/∂u = m / (F − c u²) and
 * ∂t/∂F = −m [u / (2F (F − c u²)) + t / (2 m F)]. */
static double launch_slope(const sim_engine *e, const sim_vehicle_params *v, double Tr,
                           double i1, const sim_analytic_eval *ev) {
  double R = v->tyre.rolling_radius, c = drag_c(v), ws = ev->w_start;
  double Tw = fmin(Tr, i1 * sim_engine_torque(e, ws)), F = Tw / R, u = ws * R / i1;
  double dws = 0.0;
  if (ev->start_case == SIM_START_EQ27)
    dws = -Tr / (i1 * i1) / sim_engine_torque_slope(e, ws); /* eq. (28) */
  double du = R * dws / i1 - ws * R / (i1 * i1);
  double dt = v->mass / (F - c * u * u) * du;
  if (ev->start_case == SIM_START_AT_PEAK) {
    double dF = sim_engine_torque(e, ws) / R;
    dt += -v->mass * (u / (2.0 * F * (F - c * u * u)) + ev->launch_t / (2.0 * v->mass * F)) * dF;
  }
  return dt;
}

/* ------------------------------------------------------------- evaluation */

static int evaluate_ws(gsl_integration_workspace *ws, const sim_engine *e,
                       const sim_vehicle_params *v, const sim_analytic_params *p, int m,
                       const double *ratio, sim_analytic_eval *out, double *grad,
                       dogbox_error *err) {
  const sim_engine_params *ep = sim_engine_params_of(e);
  double R = v->tyre.rolling_radius;
  if (m < 1 || m > SIM_MAX_GEARS) {
    return dogbox_fail(err, DOGBOX_BAD_INPUT, "gears must be 1 to %d (got %d)", SIM_MAX_GEARS, m);
  }
  for (int k = 0; k < m; ++k) {
    if (!(ratio[k] > 0.0) || (k > 0 && !(ratio[k] < ratio[k - 1]))) {
      return dogbox_fail(err, DOGBOX_BAD_INPUT,
                 "total ratios must be positive and decrease from gear to gear (gear %d: %.6g)",
                 k + 1, ratio[k]);
    }
  }
  memset(out, 0, sizeof *out);
  out->gears = m;
  memcpy(out->ratio, ratio, (size_t)m * sizeof *ratio);

  dogbox_status sst = sim_analytic_shift_speeds(e, p->wheel_torque_max, m, ratio, &out->w_start,
                                                &out->start_case, out->w_upshift,
                                                out->upshift_eq14, err);
  if (sst) return sst;
  double w_top = p->u_max * ratio[m - 1] / R; /* engine speed at U_max in the last gear */
  if (w_top > ep->w_max * (1.0 + 1e-9)) {
    return dogbox_fail(err, DOGBOX_BAD_INPUT,
               "U_max %.1f km/h needs %.0f rpm in the last gear (ratio %.4g), above n_max",
               p->u_max * 3.6, w_top / SIM_RPM_TO_RAD_S, ratio[m - 1]);
  }
  w_top = fmin(w_top, ep->w_max);

  /* Speed range of each gear: lo[k] → hi[k]. */
  double lo[SIM_MAX_GEARS], hi[SIM_MAX_GEARS];
  lo[0] = out->w_start;
  for (int k = 0; k < m - 1; ++k) {
    hi[k] = out->w_upshift[k];
    lo[k + 1] = ratio[k + 1] / ratio[k] * hi[k]; /* eq. (11) */
  }
  hi[m - 1] = w_top;
  if (lo[m - 1] > w_top) {
    return dogbox_fail(err, DOGBOX_BAD_INPUT,
               "U_max %.1f km/h is reached before the last gear: lower u_max_kmh or the ratios",
               p->u_max * 3.6);
  }

  double dT = 0.0;
  for (int k = 0; k < m; ++k) {
    dogbox_status st = check_positive(e, v, ratio[k], lo[k], hi[k], k + 1,
                                      &out->wheel_torque_peak[k], err);
    if (st) return st;
    double I;
    if (quad(ws, e, v, ratio[k], 0, lo[k], hi[k], &I) != 0) {
      return dogbox_fail(err, DOGBOX_NUMERICAL, "eq. (21): quadrature failed in gear %d", k + 1);
    }
    dT += I; /* eq. (21) */
  }
  out->delta_t = dT;
  dogbox_status st = launch_time(e, v, p->wheel_torque_max, ratio[0], out->w_start,
                                 &out->launch_t, err);
  if (st) return st;
  out->accel_t = out->launch_t + out->delta_t;

  if (grad) {
    for (int k = 0; k < m; ++k) {
      double J, fk_lo = sim_analytic_f(e, v, ratio[k], lo[k]);
      if (quad(ws, e, v, ratio[k], 1, lo[k], hi[k], &J) != 0) {
        return dogbox_fail(err, DOGBOX_NUMERICAL, "eq. (22): quadrature failed in gear %d", k + 1);
      }
      double dlo; /* ∂(lower limit of gear k)/∂i_k */
      if (k == 0) {
        /* eq. (28); zero in both edge cases of eq. (27) */
        dlo = 0.0;
        if (out->start_case == SIM_START_EQ27)
          dlo = -p->wheel_torque_max / (ratio[0] * ratio[0]) /
                sim_engine_torque_slope(e, out->w_start);
      } else {
        dlo = out->w_upshift[k - 1] / ratio[k - 1];
      }
      double g = -(dlo / fk_lo + J); /* eq. (22) first bracket, (25), (29) */
      if (k < m - 1) {
        double r = ratio[k + 1] / ratio[k], wn = r * out->w_upshift[k];
        /* eq. (22) last term: gear k+1 starts lower when i_k grows */
        g += ratio[k + 1] / (ratio[k] * ratio[k]) * out->w_upshift[k] /
             sim_analytic_f(e, v, ratio[k + 1], wn);
      } else {
        /* eq. (29) holds the end speed n̄_2,m fixed; here it is the engine
         * speed of U_max, which moves with i_m (zero when eq. 30 holds). */
        double whi_di = p->u_max / R;
        if (w_top < ep->w_max) g += whi_di / sim_analytic_f(e, v, ratio[k], hi[k]);
      }
      grad[k] = g;
    }
    out->dlaunch_di1 = launch_slope(e, v, p->wheel_torque_max, ratio[0], out);
  }
  return 0;
}

dogbox_status sim_analytic_evaluate(const sim_engine *e, const sim_vehicle_params *v,
                                    const sim_analytic_params *p, int gears, const double *ratios,
                                    sim_analytic_eval *out, double *grad, dogbox_error *err) {
  gsl_integration_workspace *ws = gsl_integration_workspace_alloc(QUAD_LIMIT);
  if (!ws) {
    return dogbox_fail(err, DOGBOX_NO_MEMORY, "out of memory");
  }
  int s = evaluate_ws(ws, e, v, p, gears, ratios, out, grad, err);
  gsl_integration_workspace_free(ws);
  return s;
}

int sim_analytic_trace(const sim_engine *e, const sim_vehicle_params *v,
                       const sim_analytic_params *p, const sim_analytic_eval *ev, int n,
                       double *t, double *u, double *w, dogbox_error *err) {
  int m = ev->gears, per = (n - 2) / (m + 1), q = 0;
  double R = v->tyre.rolling_radius, c = drag_c(v), i1 = ev->ratio[0];
  if (per < 2) {
    dogbox_fail(err, DOGBOX_BAD_INPUT, "trace: need at least %d points", 2 * (m + 1) + 2);
    return -1;
  }
  gsl_integration_workspace *ws = gsl_integration_workspace_alloc(QUAD_LIMIT);
  if (!ws) {
    dogbox_fail(err, DOGBOX_NO_MEMORY, "trace: out of memory");
    return -1;
  }
  /* launch: closed form of launch_time() at intermediate speeds */
  double Tw = fmin(p->wheel_torque_max, i1 * sim_engine_torque(e, ev->w_start)), F = Tw / R;
  double u_s = ev->w_start * R / i1;
  for (int j = 0; j < per; ++j) {
    double uj = u_s * j / (per - 1);
    t[q] = c > 0.0 ? v->mass / sqrt(F * c) * atanh(uj * sqrt(c / F)) : v->mass * uj / F;
    u[q] = uj, w[q] = ev->w_start;
    ++q;
  }
  double t0 = t[q - 1], lo = ev->w_start;
  for (int k = 0; k < m; ++k) {
    double hi = k < m - 1 ? ev->w_upshift[k] : fmin(p->u_max * ev->ratio[k] / R,
                                                      sim_engine_params_of(e)->w_max);
    double prev = lo, tt = t0;
    for (int j = 0; j < per && q < n; ++j) {
      double wj = lo + (hi - lo) * j / (per - 1), I = 0.0;
      if (j > 0 && quad(ws, e, v, ev->ratio[k], 0, prev, wj, &I) != 0) {
        gsl_integration_workspace_free(ws);
        dogbox_fail(err, DOGBOX_NUMERICAL, "trace: quadrature failed");
        return -1;
      }
      tt += I, prev = wj;
      t[q] = tt, u[q] = wj * R / ev->ratio[k], w[q] = wj;
      ++q;
    }
    t0 = tt;
    if (k < m - 1) lo = hi * ev->ratio[k + 1] / ev->ratio[k];
  }
  gsl_integration_workspace_free(ws);
  return q;
}

/* --------------------------------------------------------------- Ipopt NLP */

typedef struct {
  gsl_integration_workspace *ws;
  const sim_engine *e;
  const sim_vehicle_params *v;
  const sim_analytic_params *p;
  int m;
  double i_last;
  int evaluations;
  /* cache: Ipopt asks for f and ∇f at the same x */
  double x[SIM_MAX_GEARS];
  int have;
  int ok;
  sim_analytic_eval ev;
  double grad[SIM_MAX_GEARS];
  int last_iter; /* Ipopt's iteration counter, from the intermediate callback */
} nlp_ctx;

static int nlp_eval(nlp_ctx *c, const Number *x) {
  if (c->have && memcmp(c->x, x, (size_t)(c->m - 1) * sizeof(double)) == 0) return c->ok;
  double r[SIM_MAX_GEARS];
  memcpy(r, x, (size_t)(c->m - 1) * sizeof(double));
  r[c->m - 1] = c->i_last;
  memcpy(c->x, x, (size_t)(c->m - 1) * sizeof(double));
  c->have = 1;
  c->evaluations++;
  c->ok = evaluate_ws(c->ws, c->e, c->v, c->p, c->m, r, &c->ev, c->grad, NULL) == 0;
  return c->ok;
}

/* A failed evaluation (a gear that cannot accelerate, non-decreasing ratios
 * inside a line search) returns FALSE: Ipopt then shortens its step. */
static Bool cb_f(Index n, Number *x, Bool new_x, Number *obj, UserDataPtr u) {
  (void)n, (void)new_x;
  nlp_ctx *c = u;
  if (!nlp_eval(c, x)) return FALSE;
  *obj = c->p->objective == SIM_OBJECTIVE_DELTA_T ? c->ev.delta_t : c->ev.accel_t;
  return TRUE;
}

static Bool cb_grad(Index n, Number *x, Bool new_x, Number *g, UserDataPtr u) {
  (void)new_x;
  nlp_ctx *c = u;
  if (!nlp_eval(c, x)) return FALSE;
  memcpy(g, c->grad, (size_t)n * sizeof(double));
  if (c->p->objective != SIM_OBJECTIVE_DELTA_T) g[0] += c->ev.dlaunch_di1;
  return TRUE;
}

/* eq. (198): g_k = i_k − ratio_crit i_k+1 >= 0, k = 1..m−1, i_m fixed. */
static Bool cb_g(Index n, Number *x, Bool new_x, Index mc, Number *g, UserDataPtr u) {
  (void)n, (void)new_x;
  nlp_ctx *c = u;
  for (Index k = 0; k < mc; ++k) {
    double next = (k + 1 < n) ? x[k + 1] : c->i_last;
    g[k] = x[k] - c->p->ratio_crit * next;
  }
  return TRUE;
}

static Bool cb_jac(Index n, Number *x, Bool new_x, Index mc, Index nele, Index *iRow,
                   Index *jCol, Number *values, UserDataPtr u) {
  (void)x, (void)new_x, (void)nele;
  nlp_ctx *c = u;
  Index q = 0;
  for (Index k = 0; k < mc; ++k) {
    if (values) {
      values[q] = 1.0;
      if (k + 1 < n) values[q + 1] = -c->p->ratio_crit;
    } else {
      iRow[q] = k, jCol[q] = k;
      if (k + 1 < n) iRow[q + 1] = k, jCol[q + 1] = k + 1;
    }
    q += (k + 1 < n) ? 2 : 1;
  }
  return TRUE;
}

/* Ipopt 3.11 refuses a NULL Hessian callback even with limited-memory
 * quasi-Newton (design.md); this one declines every request. */
static Bool cb_h(Index n, Number *x, Bool new_x, Number obj_factor, Index mc, Number *lambda,
                 Bool new_lambda, Index nele, Index *iRow, Index *jCol, Number *values,
                 UserDataPtr u) {
  (void)n, (void)x, (void)new_x, (void)obj_factor, (void)mc, (void)lambda, (void)new_lambda;
  (void)nele, (void)iRow, (void)jCol, (void)values, (void)u;
  return FALSE;
}

static Bool cb_iter(Index alg_mod, Index iter_count, Number obj_value, Number inf_pr,
                    Number inf_du, Number mu, Number d_norm, Number regularization_size,
                    Number alpha_du, Number alpha_pr, Index ls_trials, UserDataPtr u) {
  (void)alg_mod, (void)obj_value, (void)inf_pr, (void)inf_du, (void)mu, (void)d_norm;
  (void)regularization_size, (void)alpha_du, (void)alpha_pr, (void)ls_trials;
  ((nlp_ctx *)u)->last_iter = iter_count;
  return TRUE;
}

/* Ipopt's C interface, opened on the first optimum (core/lazylib.h: linked,
 * Ipopt and its MUMPS, LAPACK and BLAS cost every process's loader far more
 * than a command that never optimises would spend on anything else). */
#ifndef DOGBOX_IPOPT_SONAME
#define DOGBOX_IPOPT_SONAME "libipopt.so.1"
#endif
static const char *const IPOPT_NAMES[] = {"CreateIpoptProblem", "AddIpoptStrOption",
                                          "AddIpoptIntOption",  "AddIpoptNumOption",
                                          "SetIntermediateCallback", "IpoptSolve",
                                          "FreeIpoptProblem"};
typedef struct {
  __typeof__(&CreateIpoptProblem) create;
  __typeof__(&AddIpoptStrOption) str;
  __typeof__(&AddIpoptIntOption) integer;
  __typeof__(&AddIpoptNumOption) num;
  __typeof__(&SetIntermediateCallback) intermediate;
  __typeof__(&IpoptSolve) solve;
  __typeof__(&FreeIpoptProblem) free_problem;
} ipopt_api;
DOGBOX_LAZYLIB_DEFINE(ipopt_lib, ipopt_api, DOGBOX_IPOPT_SONAME, 0, IPOPT_NAMES);
#define IP (&ipopt_lib_fns.f)

/* One Ipopt problem per gearbox size, solved from several starts: the
 * application (its option registry and MUMPS) is built once, which is most of
 * Ipopt's cost on a problem this small. */
static IpoptProblem make_problem(nlp_ctx *c, double lo, double hi, double i1_lo, double i1_hi) {
  int n = c->m - 1, mc = c->m - 1;
  Number xl[SIM_MAX_GEARS], xu[SIM_MAX_GEARS], gl[SIM_MAX_GEARS], gu[SIM_MAX_GEARS];
  for (int k = 0; k < n; ++k) xl[k] = lo, xu[k] = hi;
  xl[0] = i1_lo, xu[0] = i1_hi;
  for (int k = 0; k < mc; ++k) gl[k] = 0.0, gu[k] = 2e19; /* 2e19: Ipopt's +infinity */
  int nele = 2 * mc - 1;
  IpoptProblem nlp = IP->create(n, xl, xu, mc, gl, gu, nele, 0, 0, cb_f, cb_g, cb_grad,
                                        cb_jac, cb_h);
  if (!nlp) return NULL;
  /* no ipopt.opt from the working folder may change the result */
  IP->str(nlp, "option_file_name", "");
  IP->str(nlp, "hessian_approximation", "limited-memory");
  IP->str(nlp, "sb", "yes"); /* no banner on stdout */
  IP->integer(nlp, "print_level", 0);
  IP->num(nlp, "tol", 1e-8);
  IP->num(nlp, "acceptable_tol", 1e-7);
  IP->integer(nlp, "max_iter", 500);
  IP->str(nlp, "jac_c_constant", "yes");
  IP->intermediate(nlp, cb_iter);
  return nlp;
}

static void solve_from(IpoptProblem nlp, nlp_ctx *c, const double *x0, double *x_out,
                       int *status_out, int *iters_out) {
  int n = c->m - 1;
  Number x[SIM_MAX_GEARS], obj;
  memcpy(x, x0, (size_t)n * sizeof *x);
  c->last_iter = 0;
  enum ApplicationReturnStatus st = IP->solve(nlp, x, NULL, &obj, NULL, NULL, NULL, c);
  memcpy(x_out, x, (size_t)n * sizeof *x);
  *status_out = (int)st;
  *iters_out = c->last_iter;
}

const char *sim_ipopt_status_text(int st) {
  switch (st) {
  case Solve_Succeeded: return "solved";
  case Solved_To_Acceptable_Level: return "solved to acceptable level";
  case Infeasible_Problem_Detected: return "infeasible";
  case Search_Direction_Becomes_Too_Small: return "search direction too small";
  case Diverging_Iterates: return "diverging iterates";
  case User_Requested_Stop: return "stopped by user";
  case Feasible_Point_Found: return "feasible point found";
  case Maximum_Iterations_Exceeded: return "maximum iterations exceeded";
  case Restoration_Failed: return "restoration failed";
  case Error_In_Step_Computation: return "error in step computation";
  case Maximum_CpuTime_Exceeded: return "maximum CPU time exceeded";
  case Not_Enough_Degrees_Of_Freedom: return "not enough degrees of freedom";
  case Invalid_Problem_Definition: return "invalid problem definition";
  case Invalid_Option: return "invalid option";
  case Invalid_Number_Detected: return "invalid number detected";
  default: return "internal error";
  }
}

/* The simplex fallback's objective: eq. (21) (or launch + eq. 21) at x, with
 * the bounds and eq. (198) as a penalty (a point outside them, or one the
 * car cannot drive, is worth 1e3 s plus its distance from the box). */
typedef struct {
  nlp_ctx *c;
  double lo, hi, i1_lo, i1_hi;
} simplex_ctx;

static double simplex_f(const gsl_vector *xv, void *pp) {
  simplex_ctx *s = pp;
  nlp_ctx *c = s->c;
  int n = c->m - 1;
  double x[SIM_MAX_GEARS], pen = 0;
  for (int k = 0; k < n; ++k) {
    x[k] = exp(gsl_vector_get(xv, (size_t)k)); /* log-ratio coordinates */
    double lo = k == 0 ? s->i1_lo : s->lo, hi = k == 0 ? s->i1_hi : s->hi;
    if (x[k] < lo) pen += lo - x[k];
    if (x[k] > hi) pen += x[k] - hi;
    double next = k + 1 < n ? x[k + 1] : c->i_last;
    if (x[k] < c->p->ratio_crit * next) pen += c->p->ratio_crit * next - x[k];
  }
  if (pen > 0) return 1e3 + pen;
  if (!nlp_eval(c, x)) return 1e3;
  return c->p->objective == SIM_OBJECTIVE_DELTA_T ? c->ev.delta_t : c->ev.accel_t;
}

/* GSL's Nelder-Mead simplex (nmsimplex2) from x0 (n ratios); returns 0 and
 * the point in x when it found a drivable one. Derivative-free: eq. (21) of a
 * tabulated engine curve has kinks (the upshift speeds of eq. 14 jump between
 * table segments) on which Ipopt's line search can fail (restoration failed
 * for the RGP007 YFZ450 table at 4 and 5 gears). */
static int simplex_polish(nlp_ctx *c, const double *x0, double lo, double hi, double i1_lo,
                          double i1_hi, double *x) {
  int n = c->m - 1;
  simplex_ctx s = {c, lo, hi, i1_lo, i1_hi};
  gsl_multimin_function F = {simplex_f, (size_t)n, &s};
  gsl_vector *xv = gsl_vector_alloc((size_t)n), *step = gsl_vector_alloc((size_t)n);
  gsl_multimin_fminimizer *m = gsl_multimin_fminimizer_alloc(gsl_multimin_fminimizer_nmsimplex2, (size_t)n);
  if (!xv || !step || !m) {
    if (xv) gsl_vector_free(xv);
    if (step) gsl_vector_free(step);
    if (m) gsl_multimin_fminimizer_free(m);
    return -1;
  }
  /* nmsimplex2 puts vertex k at x0 + step_k e_k: a start on the upper
   * bound of its band (the first gear's i1_hi start) takes its step inward,
   * so that no initial vertex is a penalty point */
  for (int k = 0; k < n; ++k) {
    double h = k == 0 ? i1_hi : hi;
    gsl_vector_set(xv, (size_t)k, log(x0[k]));
    gsl_vector_set(step, (size_t)k, log(x0[k]) + 0.03 > log(h) ? -0.03 : 0.03);
  }
  int rc = -1;
  if (gsl_multimin_fminimizer_set(m, &F, xv, step) == GSL_SUCCESS) {
    for (int it = 0; it < 2000; ++it) {
      if (gsl_multimin_fminimizer_iterate(m) != GSL_SUCCESS) break;
      if (gsl_multimin_test_size(gsl_multimin_fminimizer_size(m), 1e-7) == GSL_SUCCESS) break;
    }
    if (gsl_multimin_fminimizer_minimum(m) < 1e3) {
      for (int k = 0; k < n; ++k) x[k] = exp(gsl_vector_get(m->x, (size_t)k));
      rc = 0;
    }
  }
  gsl_multimin_fminimizer_free(m);
  gsl_vector_free(xv), gsl_vector_free(step);
  return rc;
}

dogbox_status sim_analytic_optimum(const sim_engine *e, const sim_vehicle_params *v,
                                   const sim_analytic_params *p, int gears,
                                   sim_analytic_result *out, dogbox_error *err) {
  memset(out, 0, sizeof *out);
  if (gears < 1 || gears > SIM_MAX_GEARS) {
    return dogbox_fail(err, DOGBOX_BAD_INPUT, "gears must be 1 to %d (got %d)", SIM_MAX_GEARS,
                       gears);
  }
  if (!(p->ratio_crit > 1.0)) {
    return dogbox_fail(err, DOGBOX_BAD_INPUT, "ratio_crit must be > 1 (got %g)", p->ratio_crit);
  }
  const sim_engine_params *ep = sim_engine_params_of(e);
  double im = sim_analytic_last_ratio(e, v, p);
  if (gears == 1) return sim_analytic_evaluate(e, v, p, 1, &im, &out->best, NULL, err);

  const int use_ipopt = p->solver != SIM_ANALYTIC_SIMPLEX;
  if (use_ipopt) {
    dogbox_status lst = dogbox_lazylib_get(&ipopt_lib, "the analytic optimum (Ipopt)", err);
    if (lst) return lst;
  }
  nlp_ctx c = {0};
  c.ws = gsl_integration_workspace_alloc(QUAD_LIMIT);
  if (!c.ws) {
    return dogbox_fail(err, DOGBOX_NO_MEMORY, "out of memory");
  }
  c.e = e, c.v = v, c.p = p, c.m = gears, c.i_last = im;
  int n = gears - 1;
  /* Bounds. Every gear: no step below ratio_crit, and no spread beyond the
   * one that puts n_max of the last gear at n_min of the first. First gear:
   * the launch strategy of §2.2 "supposes T(n_Tmax) > T_r,max / i_1 >
   * T(n_max)", i.e. T_r,max / T(n_Tmax) <= i_1 <= T_r,max / T(n_max). Outside
   * that band eq. (4) has no traction limit, and the optimum would take a
   * first gear that only launches and a second gear that asks the tyres for
   * more than T_r,max. If the band is empty for this many gears (ratio_crit
   * and i_m leave no room), the general bounds apply. */
  double lo = im * p->ratio_crit, hi = im * ep->w_max / ep->w_min;
  double min_spread = pow(p->ratio_crit, n) * 1.02;
  double Tpk = sim_engine_torque(e, sim_engine_w_torque_peak(e));
  double Tmx = sim_engine_torque(e, ep->w_max);
  double i1_lo = fmax(p->wheel_torque_max / Tpk, im * min_spread);
  double i1_hi = fmin(p->wheel_torque_max / Tmx, hi);
  if (!(i1_hi > i1_lo)) i1_lo = im * min_spread, i1_hi = hi;
  /* Starts: the first gear at both ends of its band and in the middle; the
   * best result is kept (eq. 21 is not convex in the ratios). */
  double i1_starts[3] = {i1_lo, i1_hi, 0.5 * (i1_lo + i1_hi)};
  int found = 0, last_status = 0, any_start = 0;
  double best = HUGE_VAL, best_start[SIM_MAX_GEARS], best_start_obj = HUGE_VAL;
  IpoptProblem nlp = use_ipopt ? make_problem(&c, lo, hi, i1_lo, i1_hi) : NULL;
  if (use_ipopt && !nlp) {
    gsl_integration_workspace_free(c.ws);
    return dogbox_fail(err, DOGBOX_NUMERICAL, "cannot create the Ipopt problem");
  }
  for (int s = 0; s < 3; ++s) {
    double i1 = i1_starts[s];
    double x0[SIM_MAX_GEARS], x[SIM_MAX_GEARS];
    for (int k = 0; k < n; ++k) x0[k] = i1 * pow(im / i1, (double)k / n); /* geometric */
    double r0[SIM_MAX_GEARS];
    memcpy(r0, x0, (size_t)n * sizeof *x0);
    r0[n] = im;
    sim_analytic_eval ev0;
    if (evaluate_ws(c.ws, e, v, p, gears, r0, &ev0, NULL, NULL) == 0) {
      any_start = 1;
      double o0 = p->objective == SIM_OBJECTIVE_DELTA_T ? ev0.delta_t : ev0.accel_t;
      if (o0 < best_start_obj) best_start_obj = o0, memcpy(best_start, x0, (size_t)n * sizeof *x0);
    }
    if (!use_ipopt) {
      /* the simplex alone, from each start */
      c.have = 0;
      if (simplex_polish(&c, x0, lo, hi, i1_lo, i1_hi, x) != 0) continue;
      double r[SIM_MAX_GEARS];
      memcpy(r, x, (size_t)n * sizeof *x);
      r[n] = im;
      sim_analytic_eval ev;
      if (evaluate_ws(c.ws, e, v, p, gears, r, &ev, NULL, NULL) != 0) continue;
      double obj = p->objective == SIM_OBJECTIVE_DELTA_T ? ev.delta_t : ev.accel_t;
      if (obj < best) best = obj, out->best = ev, out->simplex = 1, found = 1;
      continue;
    }
    int st, it;
    solve_from(nlp, &c, x0, x, &st, &it);
    out->iterations += it;
    last_status = st;
    double r[SIM_MAX_GEARS];
    memcpy(r, x, (size_t)n * sizeof *x);
    r[n] = im;
    sim_analytic_eval ev;
    /* Accept converged points and the last iterate of a run that hit the
     * iteration limit or a tiny search direction; refuse the rest. */
    if (!(st == Solve_Succeeded || st == Solved_To_Acceptable_Level ||
          st == Search_Direction_Becomes_Too_Small || st == Maximum_Iterations_Exceeded))
      continue;
    if (evaluate_ws(c.ws, e, v, p, gears, r, &ev, NULL, NULL) != 0) continue;
    double obj = p->objective == SIM_OBJECTIVE_DELTA_T ? ev.delta_t : ev.accel_t;
    if (obj < best) {
      best = obj;
      out->best = ev;
      out->ipopt_status = st;
      found = 1;
    }
  }
  if (!found && any_start && use_ipopt) {
    double x[SIM_MAX_GEARS], r[SIM_MAX_GEARS];
    sim_analytic_eval ev;
    c.have = 0;
    if (simplex_polish(&c, best_start, lo, hi, i1_lo, i1_hi, x) == 0) {
      memcpy(r, x, (size_t)n * sizeof *x);
      r[n] = im;
      if (evaluate_ws(c.ws, e, v, p, gears, r, &ev, NULL, NULL) == 0) {
        out->best = ev, out->ipopt_status = last_status, out->simplex = 1, found = 1;
        snprintf(out->note, sizeof out->note,
                 "Ipopt did not converge from any start (status %d: %s); the optimum is GSL's "
                 "Nelder-Mead simplex on the same objective and bounds",
                 last_status, sim_ipopt_status_text(last_status));
      }
    }
  }
  out->evaluations = c.evaluations;
  if (nlp) IP->free_problem(nlp);
  gsl_integration_workspace_free(c.ws);
  if (!found) {
    if (!any_start)
      return dogbox_fail(err, DOGBOX_NO_SOLUTION,
                         "no feasible %d-gear set: from no start point can the car reach U_max; "
                         "check u_max_kmh, n_max_rpm and the drag area",
                         gears);
    if (!use_ipopt)
      return dogbox_fail(err, DOGBOX_NUMERICAL,
                         "the simplex found no drivable %d-gear set from any start", gears);
    return dogbox_fail(err, DOGBOX_NUMERICAL,
                       "Ipopt did not converge for %d gears from any start (last status %d)",
                       gears, last_status);
  }
  /* Steps on the constraint of eq. (197): the gears want to be closer than
   * ratio_crit allows. With i_m fixed by U_max (eq. 30) that happens when
   * U_max is low for the engine's speed range: the last gear is so short
   * that the box from i_1 (traction, eq. 27) down to i_m has less spread than
   * the gears want, and the steps pile up at ratio_crit. */
  for (int k = 0; k + 1 < gears; ++k)
    if (out->best.ratio[k] / out->best.ratio[k + 1] <= p->ratio_crit * (1 + 1e-4))
      out->steps_at_ratio_crit++;
  if (out->steps_at_ratio_crit) {
    char buf[1024];
    snprintf(buf, sizeof buf,
             "%d of %d steps sit on ratio_crit = %g (eq. 197): U_max = %.0f km/h is too low for "
             "this engine's speed range (n_max %.0f rpm puts the last gear at %.3g, first gear "
             "%.3g): raise analytic.u_max_kmh (or use fewer gears, or lower "
             "gearbox.ratio_crit)%s%s",
             out->steps_at_ratio_crit, gears - 1, p->ratio_crit, p->u_max * 3.6,
             ep->w_max / SIM_RPM_TO_RAD_S, im, out->best.ratio[0], out->note[0] ? "; " : "",
             out->note);
    size_t len = strlen(buf);
    if (len >= sizeof out->note) len = sizeof out->note - 1;
    memcpy(out->note, buf, len);
    out->note[len] = 0;
  }
  return 0;
}

dogbox_status sim_launch_first_gear_ratio(const sim_engine *e, const sim_vehicle_params *v,
                                          double w_disengaged, double torque_impulse,
                                          double *i1_out, dogbox_error *err) {
  const sim_engine_params *ep = sim_engine_params_of(e);
  double R = v->tyre.rolling_radius, J = ep->inertia;
  double M = v->mass * R * R + v->wheel_inertia; /* car and wheels at the wheel */
  /* eq. (208) solved for i_1 with n_engaged = idle:
   *   (J + M / i_1²) w_idle = ∫T dt + J w_disengaged */
  double q = (torque_impulse + J * w_disengaged) / ep->w_idle - J;
  if (!(q > 0.0)) {
    return dogbox_fail(err, DOGBOX_BAD_INPUT,
               "eq. (208): the flywheel at %.0f rpm plus the torque impulse %.3g N·m·s cannot "
               "keep the engine at idle (%.0f rpm) for any first gear",
               w_disengaged / SIM_RPM_TO_RAD_S, torque_impulse, ep->w_idle / SIM_RPM_TO_RAD_S);
  }
  *i1_out = sqrt(M / q);
  return 0;
}

const char *sim_analytic_objective_name(sim_analytic_objective o) {
  static const char *const NAME[2] = {"accel_time", "delta_t"};
  return (int)o >= 0 && (int)o < 2 ? NAME[o] : NULL;
}

const char *sim_analytic_solver_name(sim_analytic_solver v) {
  static const char *const NAME[2] = {"ipopt", "simplex"};
  return (int)v >= 0 && (int)v < 2 ? NAME[v] : NULL;
}

const char *sim_start_case_name(sim_start_case c) {
  static const char *const NAME[3] = {"eq. (27)", "n_max", "n_Tmax"};
  return (int)c >= 0 && (int)c < 3 ? NAME[c] : NULL;
}
