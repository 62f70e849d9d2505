/* tyre_mf.h — the Magic Formula forces of one tyre at one load (eq. 76–80),
 * inline: the lap simulation evaluates them some 13 times per 1 ms step
 * (the slip searches, the locked differential), and as calls they cost the
 * call, the argument shuffling and the lost overlap of two wheels' division
 * and square-root chains. The same operations in the same order as the
 * functions they were: bit for bit the same forces. Internal to sim/
 * (included by internal.h).
 * SPDX-License-Identifier: GPL-3.0-or-later */
#ifndef DOGBOX_SIM_TYRE_MF_H
#define DOGBOX_SIM_TYRE_MF_H

#include <math.h>

#include "sim_tyre.h"

/* Magic Formula coefficients of one tyre at one load (eq. 81–90), so that a
 * time step evaluates the load-dependent terms once per wheel. */
typedef struct {
  double Fz, Bx, Cx, Dx, Ex, By, Cy, Dy, Ey;
} sim_mf;

/* The load-dependent coefficients, inline for the lap step's four wheels (as
 * calls, with their argument shuffling and the exp's call, they were 6 % of a
 * lap). sim_mf_init (tyre.c) is sim_mf_init_lateral followed by
 * sim_mf_init_bx. */

/* (Fz − Fz0)/Fz0, the load change of eq. (82), (85), (87), as Fz (1/Fz0) − 1:
 * the division by the constant Fz0 runs beside the step's chain instead of in
 * it (the load of this step, the friction, B_x, the slip search: issue 17) */
static inline double sim_mf_dfz(const sim_tyre_params *t, double Fz) { return Fz * (1.0 / t->Fz0) - 1.0; }

/* eq. (82)/(93) and (87)/(94): the friction coefficients D_x, D_y from dfz */
static inline double sim_mf_friction_x(const sim_tyre_params *t, double dfz) {
  return t->lambda_x * (t->pDx1 + t->pDx2 * dfz);
}
static inline double sim_mf_friction_y(const sim_tyre_params *t, double dfz) {
  return t->lambda_y * (t->pDy1 + t->pDy2 * dfz);
}

/* eq. (90), K_y = pKy1 Fz0 sin(2 arctan(Fz / (pKy2 Fz0))), written with the
 * identity sin(2 arctan q) = 2q / (1 + q²): the same value to rounding, and
 * no atan and sin for each of the four wheels at every step */
static inline double sim_mf_cornering_stiffness(const sim_tyre_params *t, double Fz) {
  double q = Fz / (t->pKy2 * t->Fz0);
  return t->pKy1 * t->Fz0 * (2.0 * q / (1.0 + q * q));
}

/* every coefficient but B_x (a tyre that carries no longitudinal force this
 * step: B_x costs an exp), which is left NaN */
static inline void sim_mf_init_lateral_inline(const sim_tyre_params *t, double Fz, sim_mf *c) {
  if (!(Fz > 0.0)) {
    c->Fz = 0.0;
    return;
  }
  c->Fz = Fz;
  double dfz = sim_mf_dfz(t, Fz);
  c->Cx = t->pCx1;                              /* eq. (81) */
  c->Dx = sim_mf_friction_x(t, dfz);            /* eq. (82) */
  c->Ex = t->pEx1;                              /* eq. (83) */
  c->Bx = NAN; /* not computed: a longitudinal force from it would show */
  c->Cy = t->pCy1;                              /* eq. (86) */
  c->Dy = sim_mf_friction_y(t, dfz);            /* eq. (87) */
  c->Ey = t->pEy1;                              /* eq. (88) */
  /* eq. (89), (90): B_y = K_y/(C_y D_y F_z) with K_y = 2 pKy1 Fz0 q/(1 + q²),
   * q = Fz/(pKy2 Fz0) (sim_mf_cornering_stiffness), so that F_z cancels:
   * B_y = (2 pKy1/pKy2)/((1 + q²) C_y D_y), one division on the load's chain
   * instead of three */
  double q = Fz * (1.0 / (t->pKy2 * t->Fz0));
  c->By = (2.0 * t->pKy1 / t->pKy2) / ((1.0 + q * q) * (c->Cy * c->Dy));
}

/* B_x of a tyre whose other coefficients sim_mf_init_lateral_inline set */
static inline void sim_mf_init_bx(const sim_tyre_params *t, sim_mf *c) {
  if (!(c->Fz > 0.0)) return;
  double dfz = sim_mf_dfz(t, c->Fz);
  /* eq. (84), (85): B_x = K_x/(C_x D_x F_z), K_x = pKx1 F_z exp(pKx3 dfz):
   * F_z cancels */
  c->Bx = t->pKx1 * exp(t->pKx3 * dfz) / (c->Cx * c->Dx);
}

/* sin(1.5 arctan u) by square roots (Table 7: pCx1 = 1.5). With θ =
 * arctan u and q = √(1 + u²) = 1/cos θ: tan(θ/2) = u/(1 + q), 1 + tan²(θ/2)
 * = 2q/(1 + q), and sin 3x = tan x (3 − tan² x)/(1 + tan² x)^{3/2} at x = θ/2
 * gives, with u² = q² − 1,
 *   sin(3θ/2) = u (q + 2) / (q r),   r = √(2 q (1 + q)).
 * An identity, equal to sin(1.5 atan u) to a few ulps, with no cancellation
 * (every term is positive for u >= 0). Two square roots and one division in
 * a chain: the lap step evaluates it ~6 times per 1 ms step inside the slip
 * searches, where each long-latency operation is on the critical path (the
 * form before this, c = 1/q, h = cos(θ/2) = √((1 + c)/2), s (h + c/(2h)),
 * had two divisions there; issue 17's time profile put a third of the slip
 * search's time on it). */
static inline double sim_mf_sin_three_halves_atan_qr(double u, double *q, double *r) {
  *q = sqrt(1.0 + u * u);
  *r = sqrt(2.0 * *q * (1.0 + *q));
  return u * (*q + 2.0) / (*q * *r);
}
static inline double sim_mf_sin_three_halves_atan(double u) {
  double q, r;
  return sim_mf_sin_three_halves_atan_qr(u, &q, &r);
}

/* sin[C arctan((1 − E) B σ + E arctan(B σ))], the shape of eq. (79)/(80) */
static inline double sim_mf_shape(double B, double C, double E, double sigma) {
  double Bs = B * sigma;
  double u = E == 0.0 ? Bs : (1.0 - E) * Bs + E * atan(Bs); /* Table 7: pEy1 = 0 */
  if (C == 1.5) return sim_mf_sin_three_halves_atan(u);
  return sin(C * atan(u));
}

/* The combined-slip quantities of eq. (76)–(78) shared by both forces. */
static inline int sim_mf_similarity(double K, double tan_alpha, double *sx, double *sy, double *sg) {
  double a1 = fabs(1.0 + K);
  if (a1 < 1e-9) a1 = 1e-9; /* K = −1 is a locked wheel: σ is then very large */
  *sx = K / a1;          /* eq. (76) */
  *sy = tan_alpha / a1; /* eq. (77) */
  /* eq. (78); sqrt of the sum of squares rather than hypot(): within an ulp
   * of it, and σ (|K| < 2, |tan α| < 10^3 here) cannot overflow, which is
   * what hypot's slow care is for */
  *sg = sqrt(*sx * *sx + *sy * *sy);
  return *sg >= 1e-15;
}

/* sim_mf_fx with what its slope ∂F_x/∂K (at constant slip angle) needs, kept
 * so that a Newton solve pays for the slope only on the iterations that use
 * it (sim_mf_fx_dk): a finite difference cost a second force, an arctan, per
 * iteration, and its 1e-6 step put a relative error of ~1e-6 on the slope. */
typedef struct {
  int kind;                 /* 0: F_x = 0 at any slip (no load); 1: no σ (K = tan α = 0); 2: */
  double sx, sy, sg, a1, s1; /* eq. (76)–(78), |1 + K| and sign(1 + K) (0 where floored) */
  double Bs, u, q, r, th, S; /* the shape: B σ, u, q = 1/cos θ, r = √(2q(1 + q)), θ, S(σ) */
} sim_mf_fx_point;

/* F_x of eq. (79), bit for bit sim_mf_fx's (the same operations in the same
 * order), and its intermediate values in *p */
static inline double sim_mf_fx_eval(const sim_mf *c, double K, double tan_alpha, sim_mf_fx_point *p) {
  /* the rare early returns fill the whole point (the compiler cannot see
   * that sim_mf_fx_dk reads no more than their kind) */
  if (!(c->Fz > 0.0)) return *p = (sim_mf_fx_point){.kind = 0}, 0.0;
  if (!sim_mf_similarity(K, tan_alpha, &p->sx, &p->sy, &p->sg))
    return *p = (sim_mf_fx_point){.kind = 1}, 0.0;
  p->kind = 2;
  p->a1 = fabs(1.0 + K), p->s1 = 1.0 + K >= 0.0 ? 1.0 : -1.0;
  if (p->a1 < 1e-9) p->a1 = 1e-9, p->s1 = 0.0; /* as sim_mf_similarity */
  /* sim_mf_shape(c->Bx, c->Cx, c->Ex, sg), written out */
  double E = c->Ex;
  p->Bs = c->Bx * p->sg;
  p->u = E == 0.0 ? p->Bs : (1.0 - E) * p->Bs + E * atan(p->Bs);
  if (c->Cx == 1.5) {
    p->S = sim_mf_sin_three_halves_atan_qr(p->u, &p->q, &p->r);
    p->th = 0.0; /* not needed */
  } else {
    p->q = p->r = 0.0; /* not needed */
    p->th = atan(p->u);
    p->S = sin(c->Cx * p->th);
  }
  if (p->sx == 0.0) return 0.0;
  return p->sx / p->sg * c->Fz * c->Dx * p->S; /* eq. (79) */
}

/* ∂F_x/∂K at the point of sim_mf_fx_eval. With ρ = √(K² + tan²α) (so σ =
 * ρ/|1 + K| and σ_x/σ = K/ρ), F_x = F_z D_x (K/ρ) S(σ), and
 *   ∂(K/ρ)/∂K = tan²α/ρ³ = σ_y²/(σ³ |1 + K|),
 *   ∂σ/∂K = (K/ρ − σ sign(1 + K)) / |1 + K|   (0 for the floored locked wheel),
 *   dS/dσ = C cos(C θ) cos²θ du/dσ, du/dσ = B [(1 − E) + E / (1 + (B σ)²)],
 * with cos(3θ/2) cos²θ = (2 − q)(1 + q)/(q³ r) for C = 1.5 (q, r of
 * sim_mf_sin_three_halves_atan_qr: cos θ = 1/q, cos(θ/2) = r/(2q), sin(θ/2) =
 * u/r; no further transcendental). 0 for a wheel without load; NaN where the similarity
 * method has no σ (K = tan α = 0: the caller differences there). */
static inline double sim_mf_fx_dk(const sim_mf *c, const sim_mf_fx_point *p) {
  if (p->kind == 0) return 0.0;
  if (p->kind == 1) return NAN;
  double E = c->Ex, B = c->Bx;
  double du = E == 0.0 ? B : B * ((1.0 - E) + E / (1.0 + p->Bs * p->Bs));
  double dS;
  if (c->Cx == 1.5) dS = 1.5 * (2.0 - p->q) * (1.0 + p->q) * du / (p->q * p->q * p->q * p->r);
  else dS = c->Cx * cos(c->Cx * p->th) / (1.0 + p->u * p->u) * du;
  double q = p->sx / p->sg, dq = p->sy * p->sy / (p->sg * p->sg * p->sg * p->a1);
  double dsg = (q - p->s1 * p->sg) / p->a1;
  return c->Fz * c->Dx * (dq * p->S + q * dS * dsg);
}

/* The two halves of sim_mf_forces, the same operations in the same order
 * (bit for bit equal): the slip searches iterate on F_x alone and need F_y
 * only at the slip ratio they accept, which halves the Magic Formula
 * evaluations of a time step. */
static inline double sim_mf_fx(const sim_mf *c, double K, double tan_alpha) {
  double sx, sy, sg;
  if (!(c->Fz > 0.0) || !sim_mf_similarity(K, tan_alpha, &sx, &sy, &sg) || sx == 0.0) return 0.0;
  return sx / sg * c->Fz * c->Dx * sim_mf_shape(c->Bx, c->Cx, c->Ex, sg); /* eq. (79) */
}

static inline double sim_mf_fy(const sim_mf *c, double K, double tan_alpha) {
  double sx, sy, sg;
  if (K == 0.0) {
    /* a free-rolling wheel (the unbraked front wheels at most steps): the
     * general path's values without its divisions and square root, bit for
     * bit: |1 + K| = 1, σ_y = tan α, σ = √(tan²α) = |tan α| exactly (no
     * underflow above its 1e-15), σ_y/σ = ±1 */
    if (!(c->Fz > 0.0) || !(fabs(tan_alpha) >= 1e-15)) return 0.0;
    return copysign(1.0, tan_alpha) * c->Fz * c->Dy * sim_mf_shape(c->By, c->Cy, c->Ey, fabs(tan_alpha));
  }
  if (!(c->Fz > 0.0) || !sim_mf_similarity(K, tan_alpha, &sx, &sy, &sg) || sy == 0.0) return 0.0;
  return sy / sg * c->Fz * c->Dy * sim_mf_shape(c->By, c->Cy, c->Ey, sg); /* eq. (80) */
}

#endif
