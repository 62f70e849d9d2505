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
