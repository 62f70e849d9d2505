/* internal.h — helpers shared by the sim sources; not part of the public API.
 * SPDX-License-Identifier: GPL-3.0-or-later */
#ifndef DOGBOX_SIM_INTERNAL_H
#define DOGBOX_SIM_INTERNAL_H

/* Root of fn in [lo, hi] (fn(lo), fn(hi) of opposite sign) by GSL's Brent
 * solver to relative tolerance rel. Returns 0, or -1 if GSL refuses the
 * bracket or does not converge in 200 iterations. */
int sim_brent(double (*fn)(double, void *), void *ctx, double lo, double hi, double rel,
              double *root);

#include "sim.h"

/* optimise.c: the optimiser's parameter check, and eq. (197) with its
 * rounding allowance (each ratio positive, at least crit·(1 − 1e-9) times
 * the next), shared with the sensitivity (optimise_sensitivity.c) */
dogbox_status sim_opt_check_params(const sim_opt_params *p, dogbox_error *err);
int sim_opt_feasible(const double *r, int gears, double crit);

/* optimise_sensitivity.c: min ½ xᵀGx + dᵀx subject to A x ≥ b (nc rows of
 * n), G positive definite, from a feasible x (overwritten with the
 * solution); the primal active-set method of Nocedal & Wright Alg. 16.3, at
 * most SIM_MAX_GEARS variables and 4·SIM_MAX_GEARS active rows. 0, or -1. */
int sim_opt_qp(int n, const double *G, const double *dvec, int nc, const double *A,
               const double *b, double *x);

/* optimise_quadratic.c: the search's local quadratic surrogate.
 * sim_opt_quad_coefs: its coefficients for nf variables (1 + nf + nf(nf+1)/2).
 * sim_opt_quad_fit: q(z) = q0 + gᵀz + ½ zᵀHz fitted to n points z (n × nf,
 * row-major) with objectives f and weights w (a point of weight 0 or a
 * non-finite f is left out) by GSL's weighted least squares; rms is the
 * weighted rms residual corrected for the coefficients fitted. 0, or -1
 * (too few points, GSL failed). */
int sim_opt_quad_coefs(int nf);
int sim_opt_quad_fit(int n, int nf, const double *z, const double *f, const double *w,
                     double *q0, double *g, double *H, double *rms);
/* The step u (nf entries) minimising gᵀu + ½ uᵀHu (H shifted to be positive
 * definite where it is not) from the centre y0 (ln r of all m gears, the
 * gears past nf fixed) under eq. (197) in ln r (y_j − y_j+1 ≥ c, c = ln
 * ratio_crit) and |u_a| ≤ delta; gain is the model's decrease q(0) − q(u).
 * 0, or -1 (u = 0). */
int sim_opt_quad_min(int nf, int m, const double *y0, double c, const double *g,
                     const double *H, double delta, double *u, double *gain);

#include "tyre_mf.h" /* sim_mf, sim_mf_fx, sim_mf_fy */
void sim_mf_init(const sim_tyre_params *t, double Fz, sim_mf *c);
/* the same for a tyre that carries no longitudinal force this step (a free
 * rolling front wheel): B_x, which costs an exp, is left NaN */
void sim_mf_init_lateral(const sim_tyre_params *t, double Fz, sim_mf *c);
/* as sim_tyre_forces and sim_tyre_slip_for_force, with tan(alpha) for alpha;
 * the slip search also returns the lateral force at the slip ratio found */
void sim_mf_forces(const sim_mf *c, double K, double tan_alpha, double *Fx, double *Fy);
/* sim_mf_fx, sim_mf_fy (tyre_mf.h): the longitudinal and the lateral force
 * of sim_mf_forces alone, bit for bit the same values */
double sim_mf_slip_for_force(const sim_mf *c, double tan_alpha, double Fx, double K_guess,
                             int *saturated, double *Fy);
/* two solves of sim_mf_slip_for_force at once, for wheels 0 and 1 of the
 * arrays (ta, F, K, sat, Fy; K holds the warm starts on entry, the slip
 * ratios on return): the same results bit for bit, their Newton iterations
 * in lockstep so that the two latency chains overlap (tyre.c) */
void sim_mf_slip_for_force2(const sim_mf *m0, const sim_mf *m1, const double *ta, const double *F,
                            double *K, int *sat, double *Fy);

/* Steering PID gains of eq. (189) (λ = 1) for the linear bicycle model
 * ω̇ + Aω = Bδ (eq. 175–177), desired rate τ (capped at A) and damping ζ,
 * steer ratio ksteer = δ_steer/δ; kps is the look-ahead gain of eq. (188). */
void sim_steer_gains(double A, double B, double tau, double zeta, int smaller_root, double ksteer,
                     double *kp, double *ki, double *kd, double *kps);

struct sim_track;
/* Lateral room from the racing line to the left and right edge less half the
 * car width, m, at each racing-line sample (see sim_track_line). */
void sim_track_room(const struct sim_track *t, const double **left, const double **right);

#endif
