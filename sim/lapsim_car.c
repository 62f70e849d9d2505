/* lapsim_car.c — the car in one time step (eq. 36–118, 129–134, 159–189):
 * wheel loads, slip, tyre forces, the Salisbury differential, the driver's
 * pedals and the PID steering, integrated by semi-implicit Euler.
 * SPDX-License-Identifier: GPL-3.0-or-later */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "lapsim_internal.h"

/* Slip ratios and forces of the rear axle for a total drive torque T_in
 * (N·m at the wheels) plus brake force per wheel Fb (N, ≥ 0), eq. (96)–(99),
 * (110): first locked, and if the torque difference would exceed the bias
 * torque, slipping with eq. (99). */
/* The slipping state of eq. (99) with sg = sign(ω4 − ω3); returns 1 when
 * the wheel speeds it gives diverge in that sense (the state is consistent). */
static int diff_slipping(sim_lap *w, car_state *c, double T_in, double Fb, double bias, double sg,
                         const double *vl, const sim_mf *mf, int *saturated) {
  double R = w->R;
  double T3 = 0.5 * (T_in + sg * bias), T4 = 0.5 * (T_in - sg * bias);
  if (T_in == 0) T3 = T4 = 0;
  int s3, s4;
  double f3 = T3 / R - Fb, f4 = T4 / R - Fb;
  {
    double F[2] = {f3, f4};
    int s[2];
    sim_mf_slip_for_force2(&mf[2], &mf[3], &c->ta[2], F, &c->K[2], s, &c->Fy[2]);
    s3 = s[0], s4 = s[1];
  }
  /* the demanded forces, as for the front brakes; a saturated tyre gives
   * what it can */
  c->Fx[2] = f3, c->Fx[3] = f4;
  if (s3 || !(c->Fz[2] > 0)) c->Fx[2] = sim_mf_fx(&mf[2], c->K[2], c->ta[2]);
  if (s4 || !(c->Fz[3] > 0)) c->Fx[3] = sim_mf_fx(&mf[3], c->K[3], c->ta[3]);
  double w3 = (1 + c->K[2]) * vl[2] / R, w4 = (1 + c->K[3]) * vl[3] / R; /* eq. (72) */
  c->w_rear = 0.5 * (w3 + w4); /* eq. (96) */
  if (saturated) *saturated = s3 || s4;
  return (w4 - w3) * sg > 0;
}

/* Whether the slipping state diff_slipping just found (consistent, no tyre
 * saturated) rules the locked state out, so that the locked solve, which
 * would be tried first, must fail: then its Newton iterations (2.4 on
 * average) need not run on the steps that keep slipping, a little over half
 * of a lap's. The locked state needs a common ω with F3 + F4 = Ftot and
 * |F3 − F4| R <= bias, i.e. both forces inside [Fmin, Fmax], the two forces
 * the slipping state demands. Its "fast" wheel (the one given Fmin) reached
 * Fmin at ω_fast, its "slow" wheel Fmax at ω_slow < ω_fast (consistency). At
 * a slip angle F_x is unimodal on either side of K = 0: it rises with K from
 * the negative peak to the positive one, falls beyond the positive one
 * towards F∞ = F_z D_x sin(C π/2) (eq. 79: arctan u → π/2), and rises again
 * from the negative peak towards K = −1 (a wheel at rest). So:
 *   - below ω_fast the fast wheel gives less than Fmin if it does at K = −1;
 *   - from ω_fast on, the slow wheel's force stays above the smaller of its
 *     value at ω_fast and F∞, so above Fmax if both are.
 * No ω is left for the locked state. When a test fails the locked solve runs
 * as before: the decision is the locked-first one of §3.1 either way (a
 * locked state with one tyre beyond its peak, which the slipping state's
 * consistency alone cannot see, is still found). Two force evaluations. */
static int locked_ruled_out(const sim_lap *w, const car_state *c, double T_in, double Fb,
                            double bias, double sg, const double *vl, const sim_mf *mf,
                            int before) {
  double R = w->R;
  double f3 = 0.5 * (T_in + sg * bias) / R - Fb, f4 = 0.5 * (T_in - sg * bias) / R - Fb;
  int slow = f3 > f4 ? 2 : 3, fast = 5 - slow;
  double Fmax = slow == 2 ? f3 : f4, Fmin = slow == 2 ? f4 : f3;
  if (!(mf[slow].Fz > 0.0) || !(mf[fast].Fz > 0.0) || !(mf[slow].Ex < 1.0)) return 0;
  if (before) { /* the test that needs no slipping state, before it is solved for */
    double Cx = mf[slow].Cx;
    double Finf = mf[slow].Fz * mf[slow].Dx * (Cx == 1.5 ? sqrt(0.5) : sin(0.5 * SIM_PI * Cx));
    return Finf > Fmax;
  }
  /* below ω_fast: the fast wheel's force, unimodal on K in [−1, K_fast], stays
   * below Fmin if its end value at K = −1 (a wheel at rest) does */
  if (!(sim_mf_fx(&mf[fast], -1.0, c->ta[fast]) < Fmin)) return 0;
  /* consistency with a margin: the slip search matches the forces to 0.3 %
   * (sim_mf_slip_for_force), so the slipping state's slip ratios, and its
   * wheel speeds, are uncertain by about 0.3 % of K; a gap inside 2 % of K
   * (dT within ~0.3 % of the bias) is left to the locked solve */
  double w_fast = (1 + c->K[fast]) * vl[fast] / R, w_slow = (1 + c->K[slow]) * vl[slow] / R;
  double margin = 0.02 * (fabs(c->K[fast]) * vl[fast] + fabs(c->K[slow]) * vl[slow]) / R + 1e-4;
  if (!(w_fast - w_slow > margin)) return 0;
  return sim_mf_fx(&mf[slow], R * w_fast / vl[slow] - 1, c->ta[slow]) > Fmax;
}

static void rear_axle(sim_lap *w, car_state *c, double T_in, double Fb, const double *vl,
                      const sim_mf *mf) {
  double R = w->R, Ftot = T_in / R - 2 * Fb;
  double lut = T_in >= 0 ? w->v.diff_lut_drive : w->v.diff_lut_overrun;
  double bias = w->v.diff_preload + fabs(T_in) * lut; /* eq. (97) */
  /* A differential that slipped last step is asked first whether it still
   * slips the same way, and the locked solve is skipped when that slipping
   * state rules the locked state out (locked_ruled_out): the same decision
   * as the locked-first one below, without the locked solve's Newton
   * iterations on most of the steps that slip. Not with T_in = 0, where
   * eq. (99)'s split is not ±bias. */
  if (c->diff_sg != 0 && T_in != 0 && locked_ruled_out(w, c, T_in, Fb, bias, c->diff_sg, vl, mf, 1)) {
    double keep[9] = {c->K[2], c->K[3], c->Fx[2], c->Fx[3], c->Fy[2], c->Fy[3], c->w_rear};
    int sat;
    if (diff_slipping(w, c, T_in, Fb, bias, c->diff_sg, vl, mf, &sat) && !sat &&
        locked_ruled_out(w, c, T_in, Fb, bias, c->diff_sg, vl, mf, 0))
      return;
    c->K[2] = keep[0], c->K[3] = keep[1], c->Fx[2] = keep[2], c->Fx[3] = keep[3];
    c->Fy[2] = keep[4], c->Fy[3] = keep[5], c->w_rear = keep[6];
  }
  /* otherwise each step asks first whether the locked state holds (§3.1):
   * the quasi-static wheels have no speed history that could keep a slip
   * going */
  /* locked: common wheel speed ω so that Fx3 + Fx4 = Ftot (eq. 110) */
  /* warm start from last step's slip ratios, which change far less from
   * one step to the next than the wheel speed does */
  double om = c->w_rear > 0 ? 0.5 * ((1 + c->K[2]) * vl[2] + (1 + c->K[3]) * vl[3]) / R : vl[2] / R;
  double K3 = 0, K4 = 0, F3 = 0, F4 = 0;
  int ok = 0;
  /* Newton on ω with last step's slope dF/dω first (a secant thereafter);
   * the analytic slope (sim_mf_fx_dk, eq. 72: Σ ∂F_x/∂K · R/v_l) when that
   * is unusable or stale (the last step slipped). Hand-written: the warm
   * start converges in one or two force evaluations per wheel, where a GSL
   * bracketing solver would need a bracket and ten. */
  double slope = c->diff_sg == 0 ? c->dF_dw : NAN, om_prev = NAN, g_prev = NAN;
  for (int it = 0; it < 30; ++it) {
    K3 = R * om / vl[2] - 1, K4 = R * om / vl[3] - 1; /* eq. (72), (74) */
    sim_mf_fx_point p3, p4;
    F3 = sim_mf_fx_eval(&mf[2], K3, c->ta[2], &p3), F4 = sim_mf_fx_eval(&mf[3], K4, c->ta[3], &p4);
    double g = F3 + F4 - Ftot;
    if (isfinite(g_prev) && om != om_prev) {
      double sec = (g - g_prev) / (om - om_prev);
      if (sec > 0) slope = sec;
    }
    if (fabs(g) < 1e-3 * fabs(Ftot) + 1.0) {
      /* accepted: one more Newton step with the analytic slope, applied to
       * ω and, to first order, to the two forces (no further evaluation).
       * Returning the accepted iterate as it was made the state sticky: the
       * warm start was kept while the residual stayed inside the tolerance,
       * then jumped, so the slip ratios and lateral forces, and the
       * locked/slipping decision read from them, moved in steps of up to
       * the tolerance (issue 14: runs 1e-4 of a ratio apart took the
       * switch at the bias torque on different steps and parted by ms).
       * With the step the result is a smooth function of the state, its
       * error of second order in the residual. */
      double d3 = sim_mf_fx_dk(&mf[2], &p3) * R / vl[2], d4 = sim_mf_fx_dk(&mf[3], &p4) * R / vl[3];
      double dg = d3 + d4;
      if (dg > 0 && isfinite(dg)) {
        double step = -g / dg, lim = 0.05 * lap_fmax(om, 1.0);
        step = lap_fmin(lap_fmax(step, -lim), lim);
        om += step, F3 += d3 * step, F4 += d4 * step;
        K3 = R * om / vl[2] - 1, K4 = R * om / vl[3] - 1;
      }
      ok = 1;
      break;
    }
    double dg = slope;
    if (!(dg > 0) || it >= 3) { /* no usable slope, or slow: the analytic one */
      dg = sim_mf_fx_dk(&mf[2], &p3) * R / vl[2] + sim_mf_fx_dk(&mf[3], &p4) * R / vl[3];
      if (!isfinite(dg)) { /* no σ on a wheel (K = tan α = 0): a finite difference */
        double h = 1e-6 * lap_fmax(om, 1.0);
        double F3h = sim_mf_fx(&mf[2], R * (om + h) / vl[2] - 1, c->ta[2]);
        double F4h = sim_mf_fx(&mf[3], R * (om + h) / vl[3] - 1, c->ta[3]);
        dg = (F3h + F4h - F3 - F4) / h;
      }
    }
    if (!(dg > 0)) break;
    om_prev = om, g_prev = g;
    double step = -g / dg, lim = 0.05 * lap_fmax(om, 1.0);
    if (step > lim) step = lim;
    if (step < -lim) step = -lim;
    om += step;
  }
  double dT = fabs(F3 - F4) * R; /* torque difference the locked state needs */
  if (ok && slope > 0) c->dF_dw = slope;
  if (ok && dT <= bias) {
    c->w_rear = om;
    c->K[2] = K3, c->K[3] = K4;
    c->Fx[2] = F3, c->Fx[3] = F4;
    c->Fy[2] = sim_mf_fy(&mf[2], K3, c->ta[2]), c->Fy[3] = sim_mf_fy(&mf[3], K4, c->ta[3]);
    c->diff_sg = 0;
    return;
  }
  /* slipping, eq. (99): the wheel that needed more torque to stay locked
   * falls behind (it is the slower output) and receives the larger share */
  double sg = (F3 > F4) ? 1.0 : -1.0; /* sign(ω4 − ω3) */
#ifdef SIM_LAP_TRACE
  if (getenv("DOGBOX_TRACE_P"))
    fprintf(stderr, "SLIP t=%.4f ok=%d dT=%.4f bias=%.4f Ftot=%.3f F3=%.3f F4=%.3f slope=%.4g\n", c->t, ok, dT, bias, Ftot, F3, F4, slope);
#endif
  diff_slipping(w, c, T_in, Fb, bias, sg, vl, mf, NULL);
  c->diff_sg = sg;
}

/* tan α at the peak of a tyre's pure lateral force (eq. 80 with K = 0): the
 * Magic Formula's sine peaks where C atan(u) = π/2, u = (1 − E) B x +
 * E atan(B x). INFINITY when the curve has no peak (C <= 1). Hand-written:
 * closed form for E = 0 (Table 7), three Newton steps otherwise. */
static double peak_tan_alpha(sim_lap *w, const sim_mf *m) {
  if (!(m->Cy > 1.0) || !(m->By > 0.0)) return INFINITY;
  if (m->Cy != w->peak_Cy) w->peak_Cy = m->Cy, w->peak_u = tan(SIM_PI / (2.0 * m->Cy));
  double us = w->peak_u, x = us / m->By;
  for (int it = 0; it < 3 && m->Ey != 0.0; ++it) {
    double bx = m->By * x;
    double g = (1 - m->Ey) * bx + m->Ey * atan(bx) - us;
    double dg = m->By * ((1 - m->Ey) + m->Ey / (1 + bx * bx));
    if (!(dg > 0)) break;
    x -= g / dg;
  }
  return x > 0 ? x : INFINITY;
}

/* One step of dt. Returns 0, 1 when the car left the track, 2 on divergence. */
int lapsim_step(sim_lap *w, car_state *c, step_io *io) {
  const sim_vehicle_params *v = &w->v;
  const double dt = w->st.dt, m = w->m, R = w->R;
  double kap = lerp_at(w, w->lk, c->s);
  io->kappa = kap;
  double U = speed_of(c);
  double FD = 0.5 * v->air_density * v->drag_area * c->ux * c->ux; /* eq. (44) */
  double FL = 0.5 * v->air_density * v->lift_area * c->ux * c->ux; /* eq. (45) */

  /* wheel loads, eq. (42), (46), (64) */
  double Ff = 0.5 * (m * SIM_G * w->b / w->L + FL * w->ba / w->L);
  double Fr = 0.5 * (m * SIM_G * w->a / w->L + FL * w->aa / w->L);
  double rf = 0.5 * w->xi * (w->Bf + w->Br) / w->Bf * c->dFr;
  double rr = 0.5 * (1 - w->xi) * (w->Bf + w->Br) / w->Br * c->dFr;
  /* wheel 1 is front right, on the outside of a left turn: ΔF_z,r > 0 there
   * (the thesis' eq. 64 writes the same with its own sign of ΔF_z,r) */
  c->Fz[0] = lap_fmax(Ff - 0.5 * c->dFp + rf, 0.0);
  c->Fz[1] = lap_fmax(Ff - 0.5 * c->dFp - rf, 0.0);
  c->Fz[2] = lap_fmax(Fr + 0.5 * c->dFp + rr, 0.0);
  c->Fz[3] = lap_fmax(Fr + 0.5 * c->dFp - rr, 0.0);

  /* steering, eq. (160), (161): the wheel angles δ_1,2 = a ± b, a = c1 δ_s +
   * c3 δ_s³, b = c2 δ_s² (the Ackermann share). Their cosines and sines by
   * the angle-sum formulas from one sincos of a and b's short Taylor series
   * (|b| is a few 0.01 rad: c2 = 8.7e-5 °/°² gives 0.018 rad at the 110° stop;
   * the series' next terms are below 1e-19 relative for |b| <= 0.05), instead
   * of a sincos per wheel: the same values to a few ulps. */
  double ds_ = c->steer;
  double sa_ = v->steer_c1 * ds_ + v->steer_c3 * ds_ * ds_ * ds_, sb_ = v->steer_c2 * ds_ * ds_;
  double sin_a, cos_a, sin_b, cos_b;
  sin_a = sin(sa_), cos_a = cos(sa_); /* one sincos call (GCC) */
  if (fabs(sb_) <= 0.05) {
    double b2 = sb_ * sb_;
    sin_b = sb_ * (1 - b2 / 6 * (1 - b2 / 20 * (1 - b2 / 42 * (1 - b2 / 72))));
    cos_b = 1 - b2 / 2 * (1 - b2 / 12 * (1 - b2 / 30 * (1 - b2 / 56)));
  } else
    sin_b = sin(sb_), cos_b = cos(sb_);

  /* wheel-ground velocities and slip angles, eq. (74), (75) */
  double vl[4], cs[4], sn[4];
  /* the rear wheels are not steered: cos 0 = 1 and sin 0 = 0 exactly */
  sn[0] = sin_a * cos_b + cos_a * sin_b, cs[0] = cos_a * cos_b - sin_a * sin_b; /* δ_1 = a + b */
  sn[1] = sin_a * cos_b - cos_a * sin_b, cs[1] = cos_a * cos_b + sin_a * sin_b; /* δ_2 = a − b */
  sn[2] = sn[3] = 0.0, cs[2] = cs[3] = 1.0;
  for (int i = 0; i < 4; ++i) {
    double vx = c->ux - c->r * w->pos_y[i], vy = c->uy + c->r * w->pos_x[i];
    double lon = cs[i] * vx + sn[i] * vy, lat = -sn[i] * vx + cs[i] * vy;
    vl[i] = lap_fmax(lon, U_FLOOR);
    c->ta[i] = -lat / vl[i]; /* tan α, eq. (75) */
  }

  /* friction coefficients, eq. (93), (94) */
  double Px[4], Py[4];
  for (int i = 0; i < 4; ++i) {
    /* sim_tyre_friction_x and _y inline, their shared load change once */
    double dfz = sim_mf_dfz(&v->tyre, lap_fmax(c->Fz[i], 1.0));
    Px[i] = sim_mf_friction_x(&v->tyre, dfz), Py[i] = sim_mf_friction_y(&v->tyre, dfz);
  }
  /* the driver's traction limits, eq. (132)–(134), with the lateral forces of
   * the last step (as the thesis does). Eq. (134) prints min over the two
   * axles, but its own reasoning ("when the two front, or the two rear
   * tires, together reach the limit") is the max: with min, a saturated
   * front axle would not stop the driver accelerating (it does not: the car
   * then ploughs off a constant-radius circle). */
  double tyf = (c->Fy[0] + c->Fy[1]) / (Py[0] * c->Fz[0] + Py[1] * c->Fz[1] + 1e-9);
  double tyr = (c->Fy[2] + c->Fy[3]) / (Py[2] * c->Fz[2] + Py[3] * c->Fz[3] + 1e-9);
  double ty2 = lap_fmax(tyf * tyf, tyr * tyr);
  double q = 1.0 - ty2 / (w->d.traction_y * w->d.traction_y);
  double sq = q > 0 ? sqrt(q) : 0.0;
  double Facc_max = w->traction_x * (Px[2] * c->Fz[2] + Px[3] * c->Fz[3]) * sq;
  double Fbr_max = w->d.traction_x_brake *
                   (Px[0] * c->Fz[0] + Px[1] * c->Fz[1] + Px[2] * c->Fz[2] + Px[3] * c->Fz[3]) * sq;
  /* eq. (116): neither axle above what its tyres carry (ellipse, last F_y) */
  double fxm[4];
  for (int i = 0; i < 4; ++i) {
    double u = c->Fy[i] / (Py[i] * c->Fz[i] + 1e-9);
    fxm[i] = Px[i] * c->Fz[i] * sqrt(lap_fmax(1 - u * u, 0.0));
  }
  double kbf = v->brake_front_fraction;
  double lim116 = lap_fmin(kbf > 0 ? 2 * lap_fmin(fxm[0], fxm[1]) / kbf : INFINITY,
                       kbf < 1 ? 2 * lap_fmin(fxm[2], fxm[3]) / (1 - kbf) : INFINITY);
  Fbr_max = lap_fmin(Fbr_max, lim116);
  /* the tyres' own limit for the drive force, per wheel: through the
   * (nearly) locked differential a drive increment splits about equally
   * between the rear wheels on top of the forces they carry already (in a
   * tight corner the locked axle drives the inner wheel harder while lateral
   * load transfer unloads it), so the drive stops where the first wheel
   * reaches its friction ellipse (eq. 116's fx_max, last F_y):
   *   F_drive <= sum F_x + 2 min_i (fx_max,i - F_x,i) (+ the rotating parts)
   * Without it a heavier car with a high CoG on a narrow track (MUR 2014:
   * 350 kg, 0.35 m, 1.06 m) spun its inner rear wheel at 15-30 % slip out of
   * hairpins, lost the rear and spun: no PID gain of eq. (189) catches a
   * rear axle without lateral force. The axle sum alone allowed that. */
  double Frear_max = fxm[2] + fxm[3];
  if (!w->ideal_drive) {
    double sumx = c->Fx[2] + c->Fx[3];
    double lim = sumx + 2 * lap_fmin(fxm[2] - c->Fx[2], fxm[3] - c->Fx[3]) + m_rot(w, c) * c->ax_prev;
    Frear_max = lap_fmin(Frear_max, lap_fmax(lim, 0.0));
  }

  /* engine and drive force */
  double we = w_engine(w, c), T_full = 0, i = w->ratio[c->gear];
  if (c->mode == MODE_LAUNCH) T_full = sim_engine_torque(w->e, w_start(w)); /* eq. (109) */
  else if (c->mode == MODE_ENGAGED) T_full = sim_engine_torque(w->e, we);
  double F_full = T_full * i / R;
  if (w->ideal_drive) F_full = 2.0 * m * SIM_G; /* more than the tyres can take */

  /* ---- driver: longitudinal, eq. (129)–(133) and the velocity plan */
  double thr_cmd, brk_cmd;
  if (c->drv == DRV_BRAKE) {
    thr_cmd = 0, brk_cmd = 1;
  } else {
    brk_cmd = 0;
    thr_cmd = F_full > 1e-9 ? lap_fmin(1.0, Facc_max / F_full) : 1.0;
    if (c->mode == MODE_UPSHIFT && c->gear + 1 < w->gears) {
      /* the foot stays down through an upshift, where the traction limit
       * will want it in the next gear: a pedal held at 100 % put the whole
       * engine torque on the rear tyres at the re-engagement, above the
       * driver's limit of eq. (132) for the 0.3 s the pedal law takes to
       * close, and a car accelerating out of a corner lost the rear (seen
       * on the FSI start after launch control, and with 0.05 s shifts) */
      double in = w->ratio[c->gear + 1], wn = in * lap_fmax(c->ux, 0.0) / R;
      double F_next = sim_engine_torque(w->e, wn) * in / R;
      thr_cmd = F_next > 1e-9 ? lap_fmin(1.0, Facc_max / F_next) : 1.0;
    }
    if (isfinite(w->u_limit) && U > w->u_limit) thr_cmd = 0;
    /* §3.6: u_max is the most the driver means to do. Where the braking
     * curve meets u_max (a zone's end) but u_max keeps falling, no braking
     * zone marks the fall; a car that accelerates hard (a short first gear)
     * drove into it at full throttle, 40 % above u_max, and left the track
     * (MUR 2014, gen_endurance_2, 276 m). The driver lifts while faster than
     * u_max at the point the pedal acts on, Δt_driver ahead, when that
     * point lies in no braking zone (inside one, the braking point of
     * eq. 152–158 decides; the constant-radius runs have no plan: u_limit
     * holds them). */
    else if (!w->ideal_drive) {
      size_t i0, i1;
      double f, sa = c->s + U * w->d.reaction_time;
      line_at(w, sa, &i0, &i1, &f);
      double ua = w->umax[i0] + f * (w->umax[i1] - w->umax[i0]);
      /* a pedal closed over the first 2 % above u_max instead made the
       * lap time jumpier in the ratios (test_lapsim's scan: 1.9e-4 against
       * 8.1e-5), so the driver lifts at once, as u_limit does */
      if (w->zone_end[i1] == SIZE_MAX && U > ua) thr_cmd = 0;
#ifdef SIM_LAP_TRACE
      int lifting = w->zone_end[i1] == SIZE_MAX && U > ua;
      if (lifting != c->trace_lift)
        fprintf(stderr, "LIFT%s t=%.4f lap=%d s=%.3f U=%.4f ua=%.4f thr=%.4f\n", lifting ? "on" : "off", c->t, c->lap, c->s, U, ua, c->throttle);
      c->trace_lift = lifting;
#endif
    }
  }
  double rate = w->d.throttle_rate_max * dt, tau = w->d.reaction_time;
  /* eq. (129): first-order pedal with the rate limit; a pedal sent to 0 % or
   * 100 % moves at the largest rate (§3.4) */
  double target = thr_cmd, dthr;
  if (target <= 0.0 || target >= 1.0 || tau <= 0) dthr = target - c->throttle;
  else dthr = (target - c->throttle) * dt / tau;
  if (dthr > rate) dthr = rate;
  if (dthr < -rate) dthr = -rate;
  double dbrk = tau > 0 ? (brk_cmd - c->brake) * dt / tau : brk_cmd - c->brake;
  if (brk_cmd >= 1.0 || brk_cmd <= 0.0) dbrk = brk_cmd - c->brake;
  if (dbrk > rate) dbrk = rate;
  if (dbrk < -rate) dbrk = -rate;
  /* a braking attempt that starts inside this step moves the pedals for the
   * rest of the step only: the pedal ramps, and so the lap time, are
   * continuous in the braking point instead of stepping with dt */
  if (c->pedal_frac > 0 && c->pedal_frac < 1) dthr *= c->pedal_frac, dbrk *= c->pedal_frac;
  c->pedal_frac = 1.0;
  c->throttle = lap_fmin(lap_fmax(c->throttle + dthr, 0.0), 1.0);
  c->brake = lap_fmin(lap_fmax(c->brake + dbrk, 0.0), 1.0);

  double F_drive = c->throttle * F_full;
  if (c->launch_ctl && c->mode == MODE_LAUNCH && c->drv == DRV_ACCEL && !w->ideal_drive) {
    /* Launch control, thesis §2.2 (the starting strategy) and §3.3: the
     * throttle is open from the first instant and the engine held at n_start
     * (eq. 27) by the slipping clutch, which passes the torque the rear tyres
     * carry at the event's traction limit (eq. 132 with eq. 207's load
     * transfer as it builds up), at most what the engine gives at n_start.
     * Without it the pedal law of eq. (129) (Table 8: 3/s, 0.3 s) took 1.2 s
     * to open the throttle. The clutch locks when the car reaches the speed of
     * n_start in first gear (lapsim_shifting); the driver model then takes
     * over with the pedal where the clutch left the torque. */
    c->throttle = 1.0;
    F_drive = lap_fmin(F_full, Facc_max);
    c->launch_share = F_full > 0 ? F_drive / F_full : 1.0;
  }
  if (F_drive > Frear_max) F_drive = Frear_max; /* §3.1: force limited by the tyres */
  /* a shift's torque gap (lapsim_shifting), located inside the steps where
   * it begins and ends: the wheels get the drive for the share of the step
   * outside it, so the impulse, and the lap, are continuous in the shift's
   * start instead of stepping with dt */
  if (c->gap_to > c->t && c->gap_from < c->t + dt) {
    double off = lap_fmin(c->gap_to, c->t + dt) - lap_fmax(c->gap_from, c->t);
    F_drive *= lap_fmax(1.0 - off / dt, 0.0);
  }
  double F_brake = c->brake * Fbr_max;
  io->F_drive = F_drive, io->F_brake = F_brake;

  /* ---- longitudinal forces per wheel and their slip ratios */
  const sim_tyre_params *ty = &v->tyre;

  double Fbf = 0.5 * kbf * F_brake, Fbr = 0.5 * (1 - kbf) * F_brake; /* eq. (113) */
  sim_mf mf[4];
  /* unbraked front wheels roll free (K = 0): their B_x is never needed */
  for (int k = 0; k < 4; ++k) {
    sim_mf_init_lateral_inline(ty, c->Fz[k], &mf[k]);
    if (k >= 2 || Fbf != 0.0) sim_mf_init_bx(ty, &mf[k]);
  }
  int sat0 = 0, sat1 = 0;
  {
    double F[2] = {-Fbf, -Fbf};
    int s[2];
    sim_mf_slip_for_force2(&mf[0], &mf[1], c->ta, F, c->K, s, c->Fy);
    sat0 = s[0], sat1 = s[1];
  }
  /* the tyres also accelerate the rotating parts: eq. (107) */
  double mr = m_rot(w, c);
  double T_in = (F_drive - mr * c->ax_prev) * R; /* eq. (102), wheel-referred */
  if (T_in == 0 && Fbr == 0) {
    c->K[2] = c->K[3] = 0, c->w_rear = c->ux / R;
    for (int k = 2; k < 4; ++k) c->Fx[k] = 0.0, c->Fy[k] = sim_mf_fy(&mf[k], 0.0, c->ta[k]);
  } else
    rear_axle(w, c, T_in, Fbr, vl, mf);
#ifdef SIM_LAP_TRACE
  /* D lines (DOGBOX_TRACE_D=1): the rear axle and the driver's drive limit
   * each step; they showed the sticky slip solves at the bias torque */
  if (getenv("DOGBOX_TRACE_D"))
    fprintf(stderr, "D %.4f %d sg=%g Tin=%.3f Fdrv=%.3f Frmax=%.3f Facc=%.3f thr=%.4f F3=%.3f F4=%.3f K3=%.5f K4=%.5f Fy3=%.2f Fy4=%.2f fxm3=%.2f fxm4=%.2f bias=%.3f\n", c->t, c->lap, c->diff_sg, T_in, F_drive, Frear_max, Facc_max, c->throttle, c->Fx[2], c->Fx[3], c->K[2], c->K[3], c->Fy[2], c->Fy[3], fxm[2], fxm[3], w->v.diff_preload + fabs(T_in) * (T_in >= 0 ? w->v.diff_lut_drive : w->v.diff_lut_overrun));
#endif
  for (int k = 0; k < 2; ++k)
    if (c->Fz[k] > 0 && (k ? sat1 : sat0)) /* a saturated tyre gives what it can */
      c->Fx[k] = sim_mf_fx(&mf[k], c->K[k], c->ta[k]);
  /* the front brake forces are the demanded ones (eq. 113); the slip
   * ratios found for them give the lateral forces */
  if (c->Fz[0] > 0 && !sat0) c->Fx[0] = -Fbf;
  if (c->Fz[1] > 0 && !sat1) c->Fx[1] = -Fbf;
  if (!(c->Fz[0] > 0)) c->Fx[0] = 0;
  if (!(c->Fz[1] > 0)) c->Fx[1] = 0;

  /* ---- equations of motion, eq. (36)–(41) */
  double SFx = 0, SFy = 0, Mz = 0;
  double Fxr_eq = F_drive - 2 * Fbr; /* rear force with the inertia moved to the left side */
  for (int k = 0; k < 4; ++k) {
    double fx = k < 2 ? c->Fx[k] : 0.0, fy = c->Fy[k];
    double bx = cs[k] * fx - sn[k] * fy, by = sn[k] * fx + cs[k] * fy;
    SFx += bx, SFy += by;
    Mz += w->pos_x[k] * by - w->pos_y[k] * (k < 2 ? bx : c->Fx[k]);
  }
  double SFx_body = SFx + Fxr_eq - FD; /* eq. (39) */
  double me = m + mr;
  double ax = (SFx_body + m * c->r * c->uy) / me; /* eq. (36) with eq. (106) */
  double ay = SFy / m - c->r * c->ux;             /* eq. (37) */
  double rd = Mz / v->yaw_inertia;                /* eq. (38) */
  /* power of the external forces, for the energy account */
  double P_ext = SFx_body * c->ux + SFy * c->uy + Mz * c->r;
  c->W_trac += F_drive * c->ux * dt;
  c->W_drag += FD * c->ux * dt;
  c->W_brake += F_brake * c->ux * dt;
  c->W_slip += (P_ext - (F_drive - F_brake - FD) * c->ux) * dt;
  (void)io;

  /* ---- roll and pitch, eq. (43), (65), (66), (68)–(71) */
  double SFx_ext = me * ax - m * c->r * c->uy - mr * ax; /* = m(u̇x − ω uy) */
  double SFy_ext = m * (ay + c->r * c->ux);
  double h = v->cog_height;
  double dp_s = h / w->L * SFx_ext + FD * v->cop_height / w->L + FL * (w->aa - w->a) / w->L;
  double dr_s = 2 * h * SFy_ext / (w->Bf + w->Br); /* positive loads the right wheels */
  double dps_d = (dp_s - c->dFp_s_prev) / dt, drs_d = (dr_s - c->dFr_s_prev) / dt;
  c->dFp_s_prev = dp_s, c->dFr_s_prev = dr_s;
  double Ir = v->roll_inertia, Ip = v->pitch_inertia;
  double rdd = (w->c_roll * (drs_d - c->dFr_d) + w->k_roll * (dr_s - c->dFr)) / Ir;   /* eq. (70) */
  double pdd = (w->c_pitch * (dps_d - c->dFp_d) + w->k_pitch * (dp_s - c->dFp)) / Ip; /* eq. (71) */
  c->SFx = SFx_ext, c->SFy = SFy_ext;

  /* ---- integrate (semi-implicit Euler) */
  c->ux += ax * dt, c->uy += ay * dt, c->r += rd * dt;
  c->dFr_d += rdd * dt, c->dFp_d += pdd * dt;
  c->dFr += c->dFr_d * dt, c->dFp += c->dFp_d * dt;
  c->ax_prev = ax;
  if (c->ux < 0) c->ux = 0, c->uy = 0, c->r = 0; /* no reversing */
  double den = 1 - kap * c->sn;
  if (den < 0.05) return 1;
  double sdot = (c->ux * cos(c->beta) - c->uy * sin(c->beta)) / den; /* eq. (31) */
  double sndot = c->ux * sin(c->beta) + c->uy * cos(c->beta);        /* eq. (32) */
  double bdot = c->r - kap * sdot;                                   /* eq. (33) */
  c->s += sdot * dt, c->s_total += sdot * dt;
  c->sn += sndot * dt, c->beta += bdot * dt;
  c->t += dt;

  /* ---- steering, eq. (165)–(168), gains of eq. (189) at this speed */
  {
    double Us = lap_fmax(U, 5.0);
    /* axle cornering stiffness K_y = B C D F_z (eq. 89, 90) of the loads now */
    double Ky[4];
    for (int k = 0; k < 4; ++k) Ky[k] = mf[k].Fz > 0 ? mf[k].By * mf[k].Cy * mf[k].Dy * mf[k].Fz : 0.0;
    double Caf = Ky[0] + Ky[1], Car = Ky[2] + Ky[3];
    double A = (w->a * w->a * Caf + w->b * w->b * Car) / (Us * v->yaw_inertia); /* eq. (176) */
    double B = w->a * Caf / v->yaw_inertia;                                     /* eq. (177) */
    double ksteer = 1.0 / v->steer_c1; /* steer ratio δ_steer/δ near centre */
    double kp, ki, kd, kps;
    sim_steer_gains(A, B, w->st.steer_tau, w->st.steer_zeta, w->st.steer_kps_smaller_root, ksteer,
                    &kp, &ki, &kd, &kps);
    /* eq. (166), (167): β_e = β + ψ + arctan(k_ps s_n / U), ψ = atan2(u_y,
     * u_x) with u_x > 0, so ψ = arctan(u_y / u_x). The two arctangents as one
     * by arctan a + arctan b = arctan((a + b)/(1 − a b)) when the sum lies in
     * (−π/2, π/2), i.e. X − w u_y > 0 (always, but in a spin): the same angle
     * to rounding, with one libm call instead of atan2 and atan on the step's
     * critical path (the steering feeds the next step's wheel angles). */
    double X = lap_fmax(c->ux, 1e-6), wv = kps * c->sn / Us, den_be = X - wv * c->uy;
    double psi_w = den_be > 0 ? atan((c->uy + wv * X) / den_be) : atan2(c->uy, X) + atan(wv);
    double be = c->beta + psi_w;
    double bed = (be - c->be_prev) / dt;
    c->be_prev = be;
    /* eq. (168) integrated once: δ_steer = −(k_i ∫β_e + k_p β_e + k_d β̇_e);
     * equal to the rate law for constant gains, and it needs no second
     * derivative of a sampled signal */
    double I_new = c->I_steer + ki * be * dt;
    double cmd = -(I_new + kp * be + kd * bed);
    /* The driver steers no further than the front tyres' peak slip angle:
     * beyond it each degree of lock loses lateral force, and eq. (168)'s
     * PID, seeing the car drift wide, winds on lock to the stop (FSI's
     * hairpin: 110° for 0.5 s, the front tyres at twice their peak slip, and
     * the time through it chaotic in the braking point). tan α of a front
     * wheel moves with its steer angle 1:1 (eq. 75), the wheel angle with
     * the steering wheel by dδ/dδ_steer of eq. (160), (161). */
    int held = 0;
    {
      double s0 = c->steer, lo = -INFINITY, hi = INFINITY;
      double dd[2] = {v->steer_c1 + 2 * v->steer_c2 * s0 + 3 * v->steer_c3 * s0 * s0,
                      v->steer_c1 - 2 * v->steer_c2 * s0 + 3 * v->steer_c3 * s0 * s0};
      for (int k = 0; k < 2; ++k) {
        double xp = c->Fz[k] > 0 ? peak_tan_alpha(w, &mf[k]) : INFINITY;
        if (!isfinite(xp) || !(fabs(dd[k]) > 1e-6)) continue;
        double a = s0 + (-xp - c->ta[k]) / dd[k], b = s0 + (xp - c->ta[k]) / dd[k];
        lo = lap_fmax(lo, lap_fmin(a, b)), hi = lap_fmin(hi, lap_fmax(a, b));
      }
      if (lo <= hi) {
        if (cmd > hi) cmd = hi, held = 1;
        if (cmd < lo) cmd = lo, held = 1;
      }
    }
    double smax = v->steer_wheel_max, srate = w->d.steering_rate_max * dt;
    double dsd = cmd - c->steer;
    if (dsd > srate) dsd = srate;
    if (dsd < -srate) dsd = -srate;
    double ns = c->steer + dsd;
    if (ns > smax) ns = smax;
    if (ns < -smax) ns = -smax;
    if (!held && (ns == cmd || fabs(ns) < smax)) c->I_steer = I_new; /* no wind-up at a stop */
    c->steer = ns;
  }
  if (!isfinite(c->ux) || !isfinite(c->uy) || !isfinite(c->r) || !isfinite(c->sn)) return 2;
  return 0;
}

/* eq. (188), (189) with λ = 1; τ is capped at A so that λ_max = A/τ >= 1 */
void sim_steer_gains(double A, double B, double tau, double zeta, int smaller_root, double ksteer,
                     double *kp, double *ki, double *kd, double *kps) {
  double t = lap_fmin(tau, A);
  double z2 = 1.0 / (zeta * zeta);
  double disc = sqrt(lap_fmax(4 + z2 * z2 - 8 * z2, 0.0));
  *kps = t * ((2 + z2) + (smaller_root ? -disc : disc)) / 6.0;
  *kd = 3 * t / B * ksteer;
  *ki = A / B * t * t * t / *kps * z2 * ksteer;
  *kp = t / B * (3 * (A - *kps) + t * (2 + z2)) * ksteer;
}
