/* optimise_quadratic.c — the local quadratic surrogate of the ratio search's
 * precise phase (sim_opt_run, method SIM_OPT_SURROGATE): a weighted
 * least-squares quadratic in the log ratios (GSL gsl_multifit_wlinear) and
 * its minimum under eq. (197) and a trust region (the small active-set QP of
 * optimise_sensitivity.c, sim_opt_qp). See internal.h.
 * SPDX-License-Identifier: GPL-3.0-or-later */
#include <gsl/gsl_eigen.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_multifit.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "internal.h"

#define MAXG SIM_MAX_GEARS
#define NCOEF_MAX (1 + MAXG + MAXG * (MAXG + 1) / 2)

int sim_opt_quad_coefs(int nf) { return 1 + nf + nf * (nf + 1) / 2; }

int sim_opt_quad_fit(int n, int nf, const double *z, const double *f, const double *w,
                     double *q0, double *g, double *H, double *rms) {
  const int nc = sim_opt_quad_coefs(nf);
  int used = 0;
  for (int i = 0; i < n; ++i) used += w[i] > 0 && isfinite(f[i]);
  if (nf < 1 || used < nc + 1) return -1;
  gsl_matrix *X = gsl_matrix_alloc((size_t)used, (size_t)nc),
             *cov = gsl_matrix_alloc((size_t)nc, (size_t)nc);
  gsl_vector *yv = gsl_vector_alloc((size_t)used), *wv = gsl_vector_alloc((size_t)used),
             *cf = gsl_vector_alloc((size_t)nc);
  gsl_multifit_linear_workspace *ws = gsl_multifit_linear_alloc((size_t)used, (size_t)nc);
  int rc = -1;
  if (!X || !cov || !yv || !wv || !cf || !ws) goto done;
  double sw = 0, sw2 = 0;
  for (int i = 0, r = 0; i < n; ++i) {
    if (!(w[i] > 0) || !isfinite(f[i])) continue;
    const double *zi = z + (size_t)i * (size_t)nf;
    int q = 0;
    gsl_matrix_set(X, (size_t)r, (size_t)q++, 1);
    for (int a = 0; a < nf; ++a) gsl_matrix_set(X, (size_t)r, (size_t)q++, zi[a]);
    for (int a = 0; a < nf; ++a)
      for (int b = a; b < nf; ++b) gsl_matrix_set(X, (size_t)r, (size_t)q++, zi[a] * zi[b]);
    gsl_vector_set(yv, (size_t)r, f[i]);
    gsl_vector_set(wv, (size_t)r, w[i]);
    sw += w[i], sw2 += w[i] * w[i];
    ++r;
  }
  double chisq;
  gsl_error_handler_t *old = gsl_set_error_handler_off();
  int st = gsl_multifit_wlinear(X, wv, yv, cf, cov, &chisq, ws);
  gsl_set_error_handler(old);
  if (st || !isfinite(chisq)) goto done;
  int q = 0;
  *q0 = gsl_vector_get(cf, (size_t)q++);
  for (int a = 0; a < nf; ++a) g[a] = gsl_vector_get(cf, (size_t)q++);
  for (int a = 0; a < nf; ++a)
    for (int b = a; b < nf; ++b) {
      double c = gsl_vector_get(cf, (size_t)q++);
      H[a * nf + b] = H[b * nf + a] = a == b ? 2 * c : c;
    }
  /* the weighted rms residual, for the effective number of points
   * (Σw)²/Σw² less the coefficients: the noise the fit cannot explain */
  double neff = sw * sw / sw2, dof = neff - nc;
  *rms = sqrt(chisq / sw * neff / (dof > 1 ? dof : 1));
  rc = isfinite(*q0) && isfinite(*rms) ? 0 : -1;
  for (int a = 0; a < nf * nf; ++a) rc |= isfinite(H[a]) ? 0 : -1;
done:
  if (X) gsl_matrix_free(X);
  if (cov) gsl_matrix_free(cov);
  if (yv) gsl_vector_free(yv);
  if (wv) gsl_vector_free(wv);
  if (cf) gsl_vector_free(cf);
  if (ws) gsl_multifit_linear_free(ws);
  return rc;
}

int sim_opt_quad_min(int nf, int m, const double *y0, double c, const double *g,
                     const double *H, double delta, double *u, double *gain) {
  memset(u, 0, (size_t)nf * sizeof *u);
  *gain = 0;
  if (nf < 1) return -1;
  /* G = H shifted to be positive definite: the model is minimised within
   * the trust region along a direction of negative curvature too */
  gsl_matrix *M = gsl_matrix_alloc((size_t)nf, (size_t)nf);
  gsl_vector *ev = gsl_vector_alloc((size_t)nf);
  gsl_eigen_symm_workspace *ew = gsl_eigen_symm_alloc((size_t)nf);
  if (!M || !ev || !ew) {
    if (M) gsl_matrix_free(M);
    if (ev) gsl_vector_free(ev);
    if (ew) gsl_eigen_symm_free(ew);
    return -1;
  }
  for (int a = 0; a < nf; ++a)
    for (int b = 0; b < nf; ++b) gsl_matrix_set(M, (size_t)a, (size_t)b, H[a * nf + b]);
  gsl_eigen_symm(M, ev, ew);
  double lmin = gsl_vector_min(ev), lmax = fmax(fabs(gsl_vector_max(ev)), fabs(lmin));
  gsl_matrix_free(M), gsl_vector_free(ev), gsl_eigen_symm_free(ew);
  double eps = 1e-6 * lmax + 1e-300, shift = lmin < eps ? eps - lmin : 0;
  double G[MAXG * MAXG];
  for (int a = 0; a < nf; ++a)
    for (int b = 0; b < nf; ++b) G[a * nf + b] = H[a * nf + b] + (a == b ? shift : 0);
  /* rows A u ≥ b: eq. (197) in ln r between consecutive gears (a fixed gear
   * past the free ones is a constant), then the box |u_a| ≤ delta */
  double A[(MAXG + 2 * MAXG) * MAXG], bb[MAXG + 2 * MAXG];
  int rows = 0;
  const double cc = c + 1e-12;
  for (int j = 0; j + 1 < m && j < nf; ++j) {
    double *row = A + rows * nf;
    memset(row, 0, (size_t)nf * sizeof *row);
    row[j] = 1;
    if (j + 1 < nf) row[j + 1] = -1;
    bb[rows++] = cc - (y0[j] - y0[j + 1]);
  }
  for (int a = 0; a < nf; ++a) {
    double *row = A + rows * nf;
    memset(row, 0, (size_t)nf * sizeof *row);
    row[a] = 1, bb[rows++] = -delta;
    row = A + rows * nf;
    memset(row, 0, (size_t)nf * sizeof *row);
    row[a] = -1, bb[rows++] = -delta;
  }
  /* u = 0 (the centre, which satisfies eq. 197) is the feasible start; a row
   * of eq. (197) the centre meets only to its rounding allowance is moved
   * onto it, so that the QP starts feasible */
  for (int r = 0; r < rows; ++r)
    if (bb[r] > 0) bb[r] = 0;
  if (sim_opt_qp(nf, G, g, rows, A, bb, u)) {
    memset(u, 0, (size_t)nf * sizeof *u);
    return -1;
  }
  /* the model's own gain (H, not the shifted G) */
  double q = 0;
  for (int a = 0; a < nf; ++a) {
    q += g[a] * u[a];
    for (int b = 0; b < nf; ++b) q += 0.5 * u[a] * H[a * nf + b] * u[b];
  }
  *gain = -q;
  return 0;
}
