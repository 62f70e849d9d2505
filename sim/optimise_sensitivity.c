/* optimise_sensitivity.c — the sensitivity of an optimum as the extent of
 * the whole near-optimal set (issue 14): for each ratio, the lowest and the
 * highest value it takes over every gearbox that satisfies eq. (197) and
 * whose objective is within `loss` of the best, the other ratios free (a
 * profile). See sim_optimise.h.
 *
 * Why not the old rule (each ratio moved alone from the optimum): the lap
 * objective is a flat valley. Two seeds stop at different points of it
 * (61.89897 s against 61.89877 s, first gears 12.45 and 11.35 on the default
 * car) and the one-at-a-time intervals around each point differ by up to 41 %
 * of their width. The set itself does not depend on where a seed stopped.
 *
 * Method, chosen for its cost (one default-car evaluation is ~1.4 s of CPU):
 * each of the 2 × (free gears) ends is a walk along one ratio, t = ln r_k,
 * out from the member of the set (so far) farthest in that direction. At each
 * t the other ratios are put at the floor of the valley as a surrogate sees
 * it: a quadratic in the log ratios, fitted by weighted least squares (GSL
 * gsl_multifit_wlinear) to every evaluation near the walk — the optimiser's
 * own history first, then the walk's. The floor is the surrogate's minimum
 * under eq. (197) and the box, a small convex QP (below). The real objective
 * is then evaluated there and alone decides: a point within the limit
 * extends the interval (and is its witness), one above it brackets the end,
 * which is then closed by regula falsi on the objective (kept to the
 * bracket's middle 60 %) to SENS_TOL, or SENS_TOL_REL of the end's distance
 * from the optimum when that is wider (the seeds' agreement sought is 10 %
 * of the width). No end is ever taken from the surrogate.
 *
 * A surrogate that misplaces the floor can only make an end too short (the
 * real objective off the floor is higher). Near an end the set is a thin
 * tube, and on a curved valley a quadratic fitted across the bend misplaces
 * the floor by more than the tube is wide (the banana of test_optimise: the
 * old walks stopped 11–37 % of the width short). So each end is the end of
 * the profile p(t) = min over the other gears of f at y_k = t: before a
 * point above the limit counts as outside, the other gears are searched on
 * the real objective at that t (newton_across: probes either way along the
 * surrogate's eigen-directions, a parabola each), up to SENS_INNER steps,
 * until inside, or a step finds the floor in place or gains less than a
 * quarter of a loss. The first guess at a new t follows the ridge: the
 * secant of the walk's last two members (a continuation), the surrogate's
 * floor until there are two. Why not a bisection on t with a full inner
 * minimisation at every t: the inner search is what costs (2 nf − 1
 * evaluations a step), and a doubling walk then regula falsi needs it only
 * at points found outside; an inside point is a member whatever the others
 * are. Until 00791e3 the Newton step was made at most SENS_POLISH = 2 times a
 * walk and later points outside were taken on the surrogate's word: on a
 * long, flat, curved ridge (test_optimise sensitivity_same_along_a_long_ridge,
 * as on the default car, where two seeds' first gears ended at 14.6 and the
 * box 19.3) each seed's walks then stopped where its own surrogate
 * misplaced the floor, 44 % of the width apart; with the profile 4.2 %. The
 * box (SENS_BOX around the start and the optimum, independent of the seed)
 * bounds a ratio the objective does not: a first gear used only off the laps
 * that count.
 *
 * The set can be in pieces: on the default car the line between two seeds'
 * lowest third gears rises ~1 loss above the limit in the middle (sens5),
 * and a walk, which follows the floor from one member, never leaves its
 * piece; one seed's walks found a low third gear with a high first and
 * second that the other's never reached (intervals 37–57 % of the width
 * apart). So before the walks, anchors from the search's archive (points
 * near the limit beyond the members' extent and away from them, the start
 * among them when it qualifies) are descended into the set by Newton steps
 * on the real objective (pick_anchors, descend), and each walk starts from
 * the farthest member of any piece. An interval is then the hull of every
 * piece found (a gap can lie inside it); anchors_in says how many anchors
 * reached the set. On test_optimise's two-basin set, seeds 1–6 agree within
 * 5.1 % of the hull's width (50.9 % without the anchors).
 *
 * Cost (test_optimise, evaluations per sensitivity): the anchors add 7–14
 * each, ~15–20 in all on the valley; the profile's inner search raised the
 * valley from 92/91 to 157/135 (seeds 1/2), the split set from 86 to 131 and
 * the long ridge from 130 to 224 a seed (00791e3 against this method). On
 * the default car 106/108 → 181/157 (seeds 1/2); gear 1 and 3's ends then
 * agree within 0.9 % of the width (46.8 % before), gear 2's high end not
 * (43.5 %: seed 2's walk stops inside the limit next to eq. 197, r1 = 1.015
 * r2, a local minimum of the inner search; seed 1 reached r2 = 13.29 with
 * r1 = 14.76). On 2e84d60 (the lap simulator since changed) gear 2's high
 * end was 13.569 against the box 15.428 (29.8 %) on the same branch (r1 =
 * 17.5 / 18.6, r3 = 9.91 / 9.92); seed 1's points at r2 = 15.428 had r3 =
 * 10.13–10.25 (2.5–3.7 losses) and its walk spent its evaluations there.
 * With the recheck of a point outside and the open bracket walked on
 * (below), seeds 1 and 2 cost 256 / 209 evaluations (195 / 170 on
 * 2e84d60) and agree at every end within 0.7 % of the joint width (gear 2's
 * high end the box for both, seed 1's witnessed at r3 = 9.664, 0.79 loss).
 * Walks from every other start (the optimum, the anchors, the other ends'
 * witnesses; commit 2ff1cf0 had them behind -DSENS_STARTS=1) moved no end
 * there and cost 332 / 261, so they were removed.
 *
 * Every end is a real member of the set, so an interval is a lower bound of
 * the set's extent: a piece whose neighbourhood (3 losses) the search never
 * drew is still missed.
 *
 * The ends run in parallel on the optimiser's team; each walk uses only the
 * history and its own evaluations, so the result does not depend on the
 * number of threads.
 * SPDX-License-Identifier: GPL-3.0-or-later */
#include <gsl/gsl_eigen.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_linalg.h>
#include <math.h>
#include <omp.h>
#include <stdlib.h>
#include <string.h>

#include "internal.h"
#include "parallel.h"
#include "sim.h"

#define MAXG SIM_MAX_GEARS
#define SENS_BOX 1.5        /* ratios searched within start/1.5 .. 1.5·start */
#define SENS_TOL 1e-3       /* an end is located to 0.1 % of its ratio (ln r), or */
#define SENS_TOL_REL 0.02   /* to this share of its distance from the optimum (ln r) */
#define SENS_STEP0 0.0025   /* the walk's first step, ln r; doubled while inside */
#define SENS_MAX_EVALS 32   /* real evaluations per end and round at most */
#define SENS_AGAIN 3.0      /* an end walks again when a member lies this many tolerances beyond */
#define SENS_ROUNDS 3       /* rounds of walks at most (see sim_opt_sensitivity) */
#define SENS_TRUST 0.15     /* the surrogate is trusted this far (ln r) per step */
/* the QP's pull to the last good point, loss units per (ln r)²: weak
 * beside a valley's walls (~1e4 on the default car), there to keep a
 * direction the fit finds flat (or concave) where the walk has been */
#define SENS_RIDGE 20.0
#define SENS_INNER 2         /* Newton steps across the walk per point outside, at most */
#ifndef SENS_TANGENT
#define SENS_TANGENT 1
#endif
#define SENS_PROBE_RISE 0.5  /* a probe's predicted rise, loss units */
#define SENS_PROBE_MIN 1e-3  /* a probe's step, ln r, at least */
#define SENS_PROBE_MAX 0.03  /* and at most */
#ifndef SENS_ANCHORS /* -DSENS_ANCHORS=0: the walks alone, as on 7a7a194 */
#define SENS_ANCHORS 3       /* archive anchors descended at most (see pick_anchors) */
#endif
#define SENS_ANCHOR_LEVEL 3.0 /* an anchor's objective: at most f* (1 + this · loss) */
#define SENS_ANCHOR_SEP 0.02 /* ln r (largest over the free gears) from every member and anchor */
#define SENS_DESCENTS 2      /* Newton steps per anchor at most */
#define SENS_MERGE 0.01      /* ln r: how far the tangent may move a point outside's floor (a recheck) */
#define SENS_RECHECKS 2      /* points outside tried again from a nearer tangent, a walk */

typedef struct {
  double y[MAXG]; /* ln r of every gear */
  double f;       /* objective, INFINITY when it could not be driven */
} point;

typedef struct {
  point *v;
  int n, cap;
} pool;

typedef struct {
  const sim_opt_params *p;
  sim_opt_eval_fn f;
  void *ctx;
  int m, nf;              /* gears, free gears (the first nf) */
  double c;               /* ln ratio_crit, eq. (197) as y_j − y_j+1 ≥ c */
  double blo[MAXG], bhi[MAXG];
  double yfix[MAXG];      /* the optimum's ln r (a fixed gear keeps it) */
  double rfix[MAXG];      /* the optimum's ratios */
  double fstar, limit;    /* best objective, f* (1 + loss) */
  double loss;
} setup;

static int pool_add(pool *P, const point *q) {
  if (P->n == P->cap) {
    int cap = P->cap ? 2 * P->cap : 64;
    point *v = realloc(P->v, (size_t)cap * sizeof *v);
    if (!v) return -1;
    P->v = v, P->cap = cap;
  }
  P->v[P->n++] = *q;
  return 0;
}

static void ratios_of(const setup *s, const double *y, double *r);

/* eq. (197) with the optimiser's rounding allowance, and the box */
static int admissible(const setup *s, const double *y) {
  double r[MAXG];
  ratios_of(s, y, r);
  if (!sim_opt_feasible(r, s->m, s->p->ratio_crit)) return 0;
  for (int j = 0; j < s->nf; ++j)
    if (y[j] < s->blo[j] - 1e-12 || y[j] > s->bhi[j] + 1e-12) return 0;
  return 1;
}

/* ------------------------------------------------------------ surrogate */

static int cmp_double(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

/* The quadratic q(z) = q0 + gᵀz + ½ zᵀHz, z = y − centre over the free gears,
 * in units of the loss ((f − f*) / (loss f*)), fitted to the pool by weights
 * that fall with the distance from centre (a Gaussian whose width reaches the
 * 3·coefficients nearest points) and, mildly, with the objective (walls far
 * up the valley fit a quadratic badly). Returns 0, or -1 when there are too
 * few points or GSL fails. */
static int fit(const setup *s, const pool *P, const double *centre, double *g, double *H) {
  const int nf = s->nf, nc = sim_opt_quad_coefs(nf);
  int n = 0;
  for (int i = 0; i < P->n; ++i) n += isfinite(P->v[i].f);
  if (n < nc + 2) return -1;
  double *d = malloc((size_t)n * sizeof *d), *ds = malloc((size_t)n * sizeof *ds);
  double *z = malloc((size_t)n * (size_t)nf * sizeof *z), *resp = malloc((size_t)n * sizeof *resp),
         *w = malloc((size_t)n * sizeof *w);
  int *idx = malloc((size_t)n * sizeof *idx);
  int rc = -1;
  if (!d || !ds || !z || !resp || !w || !idx) goto done;
  int q = 0;
  for (int i = 0; i < P->n; ++i) {
    if (!isfinite(P->v[i].f)) continue;
    double s2 = 0;
    for (int j = 0; j < nf; ++j) s2 += (P->v[i].y[j] - centre[j]) * (P->v[i].y[j] - centre[j]);
    d[q] = ds[q] = sqrt(s2), idx[q++] = i;
  }
  qsort(ds, (size_t)n, sizeof *ds, cmp_double);
  int K = 3 * nc < n ? 3 * nc : n - 1;
  double rho = fmax(ds[K], 1e-3);
  int useful = 0;
  for (int r = 0; r < n; ++r) {
    const point *pt = &P->v[idx[r]];
    for (int j = 0; j < nf; ++j) z[(size_t)r * (size_t)nf + j] = pt->y[j] - centre[j];
    resp[r] = (pt->f - s->fstar) / (s->loss * s->fstar);
    double up = resp[r] > 0 ? resp[r] / 20 : 0;
    double wt = exp(-(d[r] / rho) * (d[r] / rho)) / (1 + up * up);
    if (wt > 1e-3) ++useful;
    w[r] = wt + 1e-12;
  }
  if (useful < nc + 1) goto done;
  /* the weighted least squares itself is the search's (optimise_quadratic.c) */
  double q0, rms;
  rc = sim_opt_quad_fit(n, nf, z, resp, w, &q0, g, H, &rms);
done:
  free(d), free(ds), free(z), free(resp), free(w), free(idx);
  return rc;
}

/* ------------------------------------------------------------------ QP */

/* min ½ xᵀGx + dᵀx subject to A x ≥ b (nc rows), G positive definite, from
 * the feasible x (overwritten with the solution): the primal active-set
 * method of Nocedal & Wright (2006) Algorithm 16.3. Hand-written: GSL has no
 * QP, and this one has at most 11 variables and 3·11 rows, solved a few
 * hundred times per sensitivity (Ipopt's set-up alone would cost more).
 * Shared with the search's surrogate phase (internal.h). */
int sim_opt_qp(int n, const double *G, const double *dvec, int nc, const double *A,
               const double *b, double *x) {
  if (n == 0) return 0;
  int W[4 * MAXG], nw = 0, rc = -1;
  const int NMAX = MAXG + 4 * MAXG;
  gsl_matrix *K = gsl_matrix_alloc(NMAX, NMAX);
  gsl_vector *rhs = gsl_vector_alloc(NMAX), *sol = gsl_vector_alloc(NMAX);
  if (!K || !rhs || !sol) goto done;
  for (int it = 0; it < 200; ++it) {
    /* the equality QP on the working set: [G Aᵀ; A 0] [p; −λ] = [−(Gx + d); 0] */
    int dim = n + nw;
    gsl_matrix_view Kv = gsl_matrix_submatrix(K, 0, 0, (size_t)dim, (size_t)dim);
    gsl_vector_view rv = gsl_vector_subvector(rhs, 0, (size_t)dim),
                    sv = gsl_vector_subvector(sol, 0, (size_t)dim);
    gsl_permutation *pv = gsl_permutation_alloc((size_t)dim);
    if (!pv) goto done;
    gsl_matrix_set_zero(&Kv.matrix);
    for (int i = 0; i < n; ++i) {
      double gx = dvec[i];
      for (int j = 0; j < n; ++j) {
        gsl_matrix_set(&Kv.matrix, (size_t)i, (size_t)j, G[i * n + j]);
        gx += G[i * n + j] * x[j];
      }
      gsl_vector_set(&rv.vector, (size_t)i, -gx);
    }
    for (int a = 0; a < nw; ++a) {
      for (int j = 0; j < n; ++j) {
        gsl_matrix_set(&Kv.matrix, (size_t)(n + a), (size_t)j, A[W[a] * n + j]);
        gsl_matrix_set(&Kv.matrix, (size_t)j, (size_t)(n + a), A[W[a] * n + j]);
      }
      gsl_vector_set(&rv.vector, (size_t)(n + a), 0);
    }
    int sg;
    gsl_error_handler_t *old = gsl_set_error_handler_off();
    int bad = gsl_linalg_LU_decomp(&Kv.matrix, pv, &sg) ||
              gsl_linalg_LU_solve(&Kv.matrix, pv, &rv.vector, &sv.vector);
    gsl_set_error_handler(old);
    gsl_permutation_free(pv);
    if (bad) goto done;
    double p[MAXG], pn = 0, xn = 0;
    for (int i = 0; i < n; ++i) p[i] = gsl_vector_get(&sv.vector, (size_t)i);
    for (int i = 0; i < n; ++i) pn = fmax(pn, fabs(p[i])), xn = fmax(xn, fabs(x[i]));
    for (int i = 0; i < dim; ++i)
      if (!isfinite(gsl_vector_get(&sv.vector, (size_t)i))) goto done;
    if (pn <= 1e-12 * (1 + xn)) {
      /* the multipliers: λ = −sol[n + a]; drop the most negative */
      int worst = -1;
      double lw = -1e-12;
      for (int a = 0; a < nw; ++a) {
        double l = -gsl_vector_get(&sv.vector, (size_t)(n + a));
        if (l < lw) lw = l, worst = a;
      }
      if (worst < 0) {
        rc = 0;
        goto done;
      }
      W[worst] = W[--nw];
      continue;
    }
    double alpha = 1;
    int block = -1;
    for (int r = 0; r < nc; ++r) {
      int in = 0;
      for (int a = 0; a < nw; ++a) in |= W[a] == r;
      if (in) continue;
      double ap = 0, ax = 0;
      for (int j = 0; j < n; ++j) ap += A[r * n + j] * p[j], ax += A[r * n + j] * x[j];
      if (ap < -1e-15) {
        double t = (b[r] - ax) / ap;
        if (t < 0) t = 0;
        if (t < alpha) alpha = t, block = r;
      }
    }
    for (int j = 0; j < n; ++j) x[j] += alpha * p[j];
    if (block >= 0) {
      if (nw >= 4 * MAXG) goto done;
      W[nw++] = block;
    }
  }
done:
  if (K) gsl_matrix_free(K);
  if (rhs) gsl_vector_free(rhs);
  if (sol) gsl_vector_free(sol);
  return rc;
}

/* ---------------------------------------------------------------- walks */

/* The range of y_k that eq. (197) and the box leave, the others free; *own
 * is 1 for an end set by gear k's own box (else by another gear's bound). */
static void reach_of(const setup *s, int k, double *tlo, double *thi, int *own_lo, int *own_hi) {
  *tlo = s->blo[k], *thi = s->bhi[k];
  *own_lo = *own_hi = 1;
  for (int j = 0; j < k; ++j) {
    double b = s->bhi[j] - (k - j) * s->c;
    if (b < *thi) *thi = b, *own_hi = 0;
  }
  for (int j = k + 1; j < s->m; ++j) {
    double lo = j < s->nf ? s->blo[j] : s->yfix[j];
    double b = lo + (j - k) * s->c;
    if (b > *tlo) *tlo = b, *own_lo = 0;
  }
}

/* A point with y_k = t and the others as near y0 as eq. (197) allows: the
 * neighbours pushed along the chain (t within reach_of keeps the box). */
static void push(const setup *s, const double *y0, int k, double t, double *y) {
  const double c = s->c + 1e-12;
  memcpy(y, y0, (size_t)s->m * sizeof *y);
  y[k] = t;
  for (int j = k - 1; j >= 0; --j) y[j] = fmin(fmax(y[j], y[j + 1] + c), s->bhi[j]);
  for (int j = k + 1; j < s->nf; ++j) y[j] = fmax(fmin(y[j], y[j - 1] - c), s->blo[j]);
}

/* The valley floor at y_k = t as the surrogate fitted around centre sees it
 * (the other free gears minimise it under eq. (197), the box and a trust
 * region around the pushed point, with a ridge to centre); on any failure of
 * the fit or the QP, the pushed point itself. */
static void floor_at(const setup *s, const pool *P, const double *centre, int k, double t,
                     double *y) {
  push(s, centre, k, t, y);
  const int nf = s->nf;
  double g[MAXG], H[MAXG * MAXG];
  if (nf < 2 || fit(s, P, centre, g, H)) return;
  int o[MAXG], n = 0; /* the other free gears */
  for (int j = 0; j < nf; ++j)
    if (j != k) o[n++] = j;
  /* G = H_oo made positive definite, plus the ridge */
  double G[MAXG * MAXG], ev_min = 0;
  {
    gsl_matrix *M = gsl_matrix_alloc((size_t)n, (size_t)n);
    gsl_vector *ev = gsl_vector_alloc((size_t)n);
    gsl_eigen_symm_workspace *ew = gsl_eigen_symm_alloc((size_t)n);
    if (!M || !ev || !ew) {
      if (M) gsl_matrix_free(M);
      if (ev) gsl_vector_free(ev);
      if (ew) gsl_eigen_symm_free(ew);
      return;
    }
    for (int a = 0; a < n; ++a)
      for (int b = 0; b < n; ++b) gsl_matrix_set(M, (size_t)a, (size_t)b, H[o[a] * nf + o[b]]);
    gsl_eigen_symm(M, ev, ew);
    ev_min = gsl_vector_min(ev);
    gsl_matrix_free(M), gsl_vector_free(ev), gsl_eigen_symm_free(ew);
  }
  double shift = SENS_RIDGE + (ev_min < 0 ? -ev_min : 0);
  /* variables: u_a = y_o[a] − centre; q restricted to y_k = t */
  double zk = t - centre[k], d[MAXG];
  for (int a = 0; a < n; ++a) {
    d[a] = g[o[a]] + H[o[a] * nf + k] * zk;
    for (int b = 0; b < n; ++b) G[a * n + b] = H[o[a] * nf + o[b]] + (a == b ? shift : 0);
  }
  /* rows: eq. (197) between consecutive gears, the box and the trust region */
  double A[4 * MAXG * MAXG], bb[4 * MAXG];
  int nc = 0, pos[MAXG];
  for (int j = 0; j < s->m; ++j) pos[j] = -1;
  for (int a = 0; a < n; ++a) pos[o[a]] = a;
  const double c = s->c + 1e-12;
  for (int j = 0; j + 1 < s->m; ++j) {
    /* y_j − y_j+1 ≥ c, each side a variable or a constant */
    if (pos[j] < 0 && pos[j + 1] < 0) continue;
    double row[MAXG] = {0}, rhs = c;
    if (pos[j] >= 0) row[pos[j]] += 1, rhs -= centre[j];
    else rhs -= j == k ? t : s->yfix[j];
    if (pos[j + 1] >= 0) row[pos[j + 1]] -= 1, rhs += centre[j + 1];
    else rhs += j + 1 == k ? t : s->yfix[j + 1];
    memcpy(A + nc * n, row, (size_t)n * sizeof *row), bb[nc++] = rhs;
  }
  double u[MAXG];
  for (int a = 0; a < n; ++a) {
    int j = o[a];
    u[a] = y[j] - centre[j]; /* the pushed point: feasible */
    double lo = fmax(s->blo[j], y[j] - SENS_TRUST) - centre[j];
    double hi = fmin(s->bhi[j], y[j] + SENS_TRUST) - centre[j];
    double row[MAXG] = {0};
    row[a] = 1;
    memcpy(A + nc * n, row, (size_t)n * sizeof *row), bb[nc++] = lo;
    row[a] = -1;
    memcpy(A + nc * n, row, (size_t)n * sizeof *row), bb[nc++] = -hi;
  }
  if (sim_opt_qp(n, G, d, nc, A, bb, u)) return;
  double yq[MAXG];
  memcpy(yq, y, sizeof yq);
  for (int a = 0; a < n; ++a) yq[o[a]] = centre[o[a]] + u[a];
  if (admissible(s, yq)) memcpy(y, yq, sizeof yq);
}

typedef struct {
  double end, witness[MAXG], f;
  int limit, evals;
  int open; /* the walk ran out of evaluations before its end was closed */
} walk_result;

/* the ratios of y: a fixed gear exactly as the optimum has it */
static void ratios_of(const setup *s, const double *y, double *r) {
  for (int j = 0; j < s->m; ++j) r[j] = j < s->nf ? exp(y[j]) : s->rfix[j];
}

static int eval_at(const setup *s, int thread, const double *y, double *f) {
  double r[MAXG];
  ratios_of(s, y, r);
  double o = INFINITY;
  dogbox_error e;
  dogbox_error_clear(&e);
  int ok = s->f(s->ctx, thread, s->m, r, &o, &e) == 0 && isfinite(o);
  *f = ok ? o : INFINITY;
  return ok;
}

/* how closely an end at y_k = t is located: SENS_TOL, or SENS_TOL_REL of
 * its distance from the optimum if that is wider (the seeds' agreement
 * sought is 10 % of the width) */
static double end_tol(const setup *s, int k, double t) {
  return fmax(SENS_TOL, SENS_TOL_REL * fabs(t - s->yfix[k]));
}

/* One end: gear k in direction dir (+1 up, −1 down). Returns -1 out of memory. */
/* The member of P (within the limit, eq. 197, the box) farthest along gear
 * k in direction dir, the best objective on a tie; -1 if none. */
static int extreme(const setup *s, const pool *P, int k, int dir) {
  int e = -1;
  for (int i = 0; i < P->n; ++i) {
    const point *q = &P->v[i];
    if (!(q->f <= s->limit) || !admissible(s, q->y)) continue;
    if (e < 0 || dir * (q->y[k] - P->v[e].y[k]) > 0 ||
        (q->y[k] == P->v[e].y[k] && q->f < P->v[e].f))
      e = i;
  }
  return e;
}

/* A Newton step on the real objective across the walk, at y's own y_k: the
 * other free gears are probed either way along the eigen-directions of the
 * surrogate's Hessian (fitted around y), each step sized for a predicted rise
 * of SENS_PROBE_RISE loss units (clamped), a parabola through each direction's
 * three values gives its minimum (at most 2 steps out), and the sum of those
 * moves is evaluated too. *y, *fy become the best of them all.
 *
 * Why: near an end the set is a thin tube (the floor's own value is close
 * to the limit), so the other ratios must sit on the floor to a fraction of
 * the valley's width; a walk's own points lie along its path and say nothing
 * across it, and on a curved valley the surrogate, fitted to points along the
 * bend, places the floor off by more than the tube is wide. With the probes
 * a point outside the limit is called outside only when the floor across
 * the walk is too. Every probe is a real evaluation and joins the pool.
 * Costs 2 (nf − 1) + 1 evaluations, the last one left out (and *placed set)
 * when no direction moves by more than a quarter of its probe step. */
static int newton_across(const setup *s, pool *P, int thread, int k, double *y, double *fy,
                         int *evals, int budget, int *placed) {
  const int nf = s->nf;
  if (nf < (k >= 0 ? 2 : 1)) return 0;
  double g[MAXG], H[MAXG * MAXG];
  int o[MAXG], n = 0; /* the gears across the walk: all free ones for k = −1 */
  for (int j = 0; j < nf; ++j)
    if (j != k) o[n++] = j;
  double V[MAXG * MAXG], lam[MAXG];
  int have = !fit(s, P, y, g, H);
  if (have) {
    gsl_matrix *M = gsl_matrix_alloc((size_t)n, (size_t)n), *E = gsl_matrix_alloc((size_t)n, (size_t)n);
    gsl_vector *ev = gsl_vector_alloc((size_t)n);
    gsl_eigen_symmv_workspace *ew = gsl_eigen_symmv_alloc((size_t)n);
    have = M && E && ev && ew;
    if (have) {
      for (int a = 0; a < n; ++a)
        for (int b = 0; b < n; ++b) gsl_matrix_set(M, (size_t)a, (size_t)b, H[o[a] * nf + o[b]]);
      gsl_eigen_symmv(M, ev, E, ew);
      gsl_eigen_symmv_sort(ev, E, GSL_EIGEN_SORT_VAL_DESC); /* a fixed order */
      for (int a = 0; a < n; ++a) {
        lam[a] = gsl_vector_get(ev, (size_t)a);
        for (int b = 0; b < n; ++b) V[a * n + b] = gsl_matrix_get(E, (size_t)b, (size_t)a);
      }
    }
    if (M) gsl_matrix_free(M);
    if (E) gsl_matrix_free(E);
    if (ev) gsl_vector_free(ev);
    if (ew) gsl_eigen_symmv_free(ew);
  }
  const double y0[MAXG] = {0}, f0 = *fy;
  double move[MAXG] = {0}, ybest[MAXG], fbest = *fy;
  memcpy((double *)y0, y, sizeof y0);
  memcpy(ybest, y, sizeof ybest);
  int moved = 0;
  /* The probes first, all from y0: which ones are evaluated depends only on
   * the budget and eq. (197) (each admissible probe costs one evaluation,
   * whatever its value), not on any probe's value, so the 2·n of them are
   * independent. They run as tasks of the walks' team (issue 17: a walk
   * left alone at the end of a round, or an anchor's descent, no longer
   * runs its probes one after the other on one core while the other
   * idles); their values are then taken in the order the sequential loop
   * took them (the pool's order, the best on a tie), so the step, the pool
   * and every later fit are the same to the bit on any number of threads.
   * A task uses the workspaces of the thread that runs it (sim_opt_eval_fn:
   * `thread` is omp_get_thread_num()). */
  double dir_v[MAXG][MAXG], dir_h[MAXG];
  point pq[2 * MAXG];
  int p_of[MAXG][2], np = 0, nd = 0, e = *evals;
  for (int a = 0; a < n && e < budget; ++a, ++nd) {
    double *v = dir_v[a], h = SENS_PROBE_MAX;
    memset(v, 0, sizeof dir_v[a]);
    if (have) {
      for (int b = 0; b < n; ++b) v[o[b]] = V[a * n + b];
      if (lam[a] > 0) h = sqrt(2 * SENS_PROBE_RISE / lam[a]); /* ½ λ h² = rise, loss units */
    } else {
      v[o[a]] = 1;
    }
    dir_h[a] = h = fmin(fmax(h, SENS_PROBE_MIN), SENS_PROBE_MAX);
    for (int sg = 0; sg < 2; ++sg) {
      p_of[a][sg] = -1;
      if (e >= budget) continue;
      point *q = &pq[np];
      memcpy(q->y, y0, sizeof q->y);
      for (int j = 0; j < nf; ++j) q->y[j] += (sg ? h : -h) * v[j];
      if (!admissible(s, q->y)) continue;
      p_of[a][sg] = np++, ++e;
    }
  }
  for (int i = 0; i < np; ++i) {
#pragma omp task default(none) firstprivate(i) shared(pq, s)
    eval_at(s, omp_get_thread_num(), pq[i].y, &pq[i].f);
  }
#pragma omp taskwait
  for (int a = 0; a < nd; ++a) {
    const double *v = dir_v[a], h = dir_h[a];
    double fs[2] = {INFINITY, INFINITY};
    for (int sg = 0; sg < 2; ++sg) {
      if (p_of[a][sg] < 0) continue;
      const point *q = &pq[p_of[a][sg]];
      ++*evals;
      if (pool_add(P, q)) return -1;
      fs[sg] = q->f;
      if (q->f < fbest) fbest = q->f, memcpy(ybest, q->y, sizeof ybest);
    }
    /* the parabola through (−h, f−), (0, f0), (h, f+), in units of h */
    double x = 0;
    if (isfinite(fs[0]) && isfinite(fs[1]) && isfinite(f0)) {
      double c2 = fs[0] - 2 * f0 + fs[1];
      x = c2 > 0 ? 0.5 * (fs[0] - fs[1]) / c2 : (fs[1] < fs[0] ? 2 : -2);
    } else if (isfinite(fs[0]) || isfinite(fs[1])) {
      x = isfinite(fs[1]) && (!isfinite(fs[0]) || fs[1] < fs[0]) ? 1 : -1;
    }
    x = fmin(fmax(x, -2), 2);
    for (int j = 0; j < nf; ++j) move[j] += x * h * v[j];
    /* a move of a quarter probe step or less: the floor was there already */
    moved |= fabs(x) > 0.25;
  }
  *placed = !moved;
  if (moved && *evals < budget) {
    point q;
    for (int j = 0; j < MAXG; ++j) q.y[j] = y0[j] + move[j];
    /* eq. (197) or the box in the way: back towards y0 until admissible */
    for (int h = 0; h < 6 && !admissible(s, q.y); ++h)
      for (int j = 0; j < nf; ++j) q.y[j] = y0[j] + 0.5 * (q.y[j] - y0[j]);
    if (admissible(s, q.y)) {
      eval_at(s, thread, q.y, &q.f), ++*evals;
      if (pool_add(P, &q)) return -1;
      if (q.f < fbest) fbest = q.f, memcpy(ybest, q.y, sizeof ybest);
    }
  }
  memcpy(y, ybest, sizeof ybest), *fy = fbest;
  return 0;
}

/* ------------------------------------------------------------- anchors
 *
 * The near-optimal set need not be one piece: on the default car two seeds'
 * lowest third gears are joined by a line whose middle lies ~1 loss unit
 * above the limit, and a walk, which follows the valley floor from one
 * member, never leaves its piece. So before the walks, other pieces are
 * looked for where the search has already been: its archive's points within
 * SENS_ANCHOR_LEVEL losses of the best that lie beyond the members' extent
 * in some ratio (the only points that can move an end) and away from every
 * member, best first, each at least SENS_ANCHOR_SEP from those before.
 * The search's start is one of them when it qualifies (the first point of
 * the history, the same for every seed). Each such anchor is descended by
 * Newton steps on the real objective (newton_across over every free gear),
 * up to SENS_DESCENTS times, and stops as soon as it is inside the limit; a
 * descent that gains less than a quarter of a loss gives up. Its points join
 * the pool the walks start from, so a walk starts from the member farthest
 * along its ratio whichever piece holds it. The archive depends on the seed,
 * but only through where the rough phase drew: every piece whose
 * neighbourhood (SENS_ANCHOR_LEVEL losses) the rough phase sampled is found
 * by any seed. */

static double dist_free(const setup *s, const double *a, const double *b) {
  double d = 0;
  for (int j = 0; j < s->nf; ++j) d = fmax(d, fabs(a[j] - b[j]));
  return d;
}

/* the anchors' candidates, best first: indices into P, at most SENS_ANCHORS */
static int pick_anchors(const setup *s, const pool *P, int *pick) {
  double mlo[MAXG], mhi[MAXG];
  int members = 0;
  for (int j = 0; j < s->nf; ++j) mlo[j] = INFINITY, mhi[j] = -INFINITY;
  for (int i = 0; i < P->n; ++i) {
    if (!(P->v[i].f <= s->limit) || !admissible(s, P->v[i].y)) continue;
    ++members;
    for (int j = 0; j < s->nf; ++j)
      mlo[j] = fmin(mlo[j], P->v[i].y[j]), mhi[j] = fmax(mhi[j], P->v[i].y[j]);
  }
  if (!members) return 0;
  const double level = s->fstar * (1 + SENS_ANCHOR_LEVEL * s->loss);
  int n = 0;
  for (;;) {
    int best = -1;
    for (int i = 0; i < P->n; ++i) {
      const point *q = &P->v[i];
      if (q->f <= s->limit || !(q->f <= level) || !admissible(s, q->y)) continue;
      if (best >= 0 && !(q->f < P->v[best].f)) continue;
      int beyond = 0;
      for (int j = 0; j < s->nf; ++j)
        beyond |= q->y[j] < mlo[j] - end_tol(s, j, mlo[j]) || q->y[j] > mhi[j] + end_tol(s, j, mhi[j]);
      if (!beyond) continue;
      int near = 0;
      for (int a = 0; a < n && !near; ++a) near = dist_free(s, q->y, P->v[pick[a]].y) < SENS_ANCHOR_SEP;
      for (int r = 0; r < P->n && !near; ++r)
        near = P->v[r].f <= s->limit && dist_free(s, q->y, P->v[r].y) < SENS_ANCHOR_SEP;
      if (!near) best = i;
    }
    if (best < 0 || n == SENS_ANCHORS) break;
    pick[n++] = best;
  }
  return n;
}

/* descends one anchor; its evaluations go into *mine (hist is not changed) */
static int descend(const setup *s, const pool *hist, int thread, const point *a, pool *mine,
                   int *evals) {
  pool P = {0};
  for (int i = 0; i < hist->n; ++i)
    if (pool_add(&P, &hist->v[i])) return free(P.v), -1;
  double y[MAXG], f = a->f;
  memcpy(y, a->y, sizeof y);
  for (int d = 0; d < SENS_DESCENTS && !(f <= s->limit); ++d) {
    double f0 = f;
    int placed = 0;
    if (newton_across(s, &P, thread, -1, y, &f, evals, *evals + 2 * s->nf + 1, &placed))
      return free(P.v), -1;
    if (!(f0 - f > 0.25 * s->loss * s->fstar)) break;
  }
  for (int i = hist->n; i < P.n; ++i)
    if (pool_add(mine, &P.v[i])) return free(P.v), -1;
  free(P.v);
  return 0;
}

/* One end: gear k in direction dir (+1 up, −1 down), from the pool hist;
 * the walk's own evaluations are added to *mine. Returns 0, -1 out of
 * memory, -2 when hist has no member of the set. */
static int walk(const setup *s, const pool *hist, int thread, int k, int dir, int again,
                walk_result *out, pool *mine) {
  const int budget = SENS_MAX_EVALS;
  pool P = {0};
  for (int i = 0; i < hist->n; ++i)
    if (pool_add(&P, &hist->v[i])) return free(P.v), -1;
  /* the start: the member farthest along dir */
  int e = extreme(s, &P, k, dir);
  if (e < 0) return free(P.v), -2;
  double good[MAXG], fgood = P.v[e].f;
  memcpy(good, P.v[e].y, sizeof good);
  double tlo, thi;
  int own_lo, own_hi;
  reach_of(s, k, &tlo, &thi, &own_lo, &own_hi);
  double tlim = dir > 0 ? thi : tlo, tgood = good[k], tbad = NAN, fbad = NAN;
  /* the first step: a quarter of the way the start already is from the
   * optimum (the history's members say the set reaches that far), at least
   * SENS_STEP0; on a walk again, from another walk's member near its end,
   * 4 tolerances; doubled while inside */
  double step = fmax(SENS_STEP0, (again ? 4 * end_tol(s, k, tgood) : 0.25 * fabs(tgood - s->yfix[k])));
  double ybad[MAXG] = {0}; /* where the point outside was searched (its others) */
  int rechecks = 0;
  int own = dir > 0 ? own_hi : own_lo, evals = 0, have_tan = 0;
  double tan[MAXG] = {0}, placed_at = 0;
  out->limit = SIM_SENS_OBJECTIVE;
  while (evals < budget) {
    double t;
    if (isnan(tbad)) {
      if (dir * (tlim - tgood) <= 1e-12) {
        out->limit = own ? SIM_SENS_BOX : SIM_SENS_ORDER;
        break;
      }
      t = tgood + dir * step;
      if (dir * (t - tlim) >= 0) t = tlim;
    } else {
      if (fabs(tbad - tgood) < end_tol(s, k, tgood)) break;
      /* regula falsi on the objective between the last member and the
       * point outside, kept to the bracket's middle 60 % (a noisy or
       * undrivable outside point: its middle) */
      double a = 0.5;
      if (isfinite(fbad) && fbad > fgood) a = fmin(fmax((s->limit - fgood) / (fbad - fgood), 0.2), 0.8);
      t = tgood + a * (tbad - tgood);
    }
    double y[MAXG], f;
    /* the first guess of the floor at t: along the ridge's tangent (the
     * secant of this walk's last two members) once there are two, else the
     * surrogate's floor */
    int tangent = 0;
    if (have_tan && SENS_TANGENT) {
      for (int j = 0; j < s->m; ++j) y[j] = j < s->nf ? good[j] + tan[j] * (t - tgood) : good[j];
      y[k] = t;
      tangent = admissible(s, y);
    }
    if (!tangent) floor_at(s, &P, good, k, t, y);
    eval_at(s, thread, y, &f), ++evals;
    point q;
    memcpy(q.y, y, sizeof q.y), q.f = f;
    if (pool_add(&P, &q)) return free(P.v), -1;
    /* the profile at t: before t counts as outside, the other gears are
     * searched on the real objective (Newton steps across the walk) until
     * inside, or until a step finds the floor in place or gains less than a
     * quarter of a loss */
    int inner = 0, trusted = tangent && fabs(t - tgood) <= placed_at;
    for (; !trusted && inner < SENS_INNER && !(f <= s->limit) && evals < budget;
         ++inner) {
      double f0 = f;
      int placed = 0;
      if (newton_across(s, &P, thread, k, y, &f, &evals, budget, &placed))
        return free(P.v), -1;
      /* the tangent put the floor right this far from the last member: it
       * will nearer too (its error grows as the step squared) */
      if (placed && tangent && inner == 0) placed_at = fmax(placed_at, fabs(t - tgood));
      if (placed || !(f0 - f > 0.25 * s->loss * s->fstar)) break;
    }
    if (f <= s->limit && fabs(t - tgood) > 1e-9) {
      for (int j = 0; j < s->nf; ++j) tan[j] = (y[j] - good[j]) / (t - tgood);
      have_tan = 1;
    }
    if (f <= s->limit) {
      tgood = t, fgood = f;
      memcpy(good, y, sizeof good);
      step *= 2;
      /* The point outside was searched from the guess of a member farther
       * back; the ridge's tangent from this nearer one may place its floor
       * elsewhere (the tangent's error grows as the step squared, and up to
       * SENS_INNER steps across may not cover it). Then the bracket is not
       * trusted: that point is tried again from the new guess (at most
       * SENS_RECHECKS times a walk). Seen on test_optimise's fork, where
       * the regula falsi otherwise crept towards a point outside only for
       * its misplaced floor until the walk's budget ran out. */
      if (!isnan(tbad) && have_tan && rechecks < SENS_RECHECKS) {
        double d = 0;
        for (int j = 0; j < s->nf; ++j)
          if (j != k) d = fmax(d, fabs(y[j] + tan[j] * (tbad - t) - ybad[j]));
        if (d > SENS_MERGE) {
          step = dir * (tbad - t);
          tbad = fbad = NAN;
          ++rechecks;
        }
      }
    } else {
      tbad = t, fbad = f;
      memcpy(ybad, y, sizeof ybad);
    }
  }
  /* out of evaluations before the end was bracketed: the interval reaches at
   * least this far, and says so */
  if (evals >= budget && isnan(tbad) && out->limit == SIM_SENS_OBJECTIVE)
    out->limit = SIM_SENS_BUDGET;
  /* out of evaluations with the bracket still open: a next round walks on */
  out->open = evals >= budget &&
              (isnan(tbad) ? out->limit == SIM_SENS_BUDGET : fabs(tbad - tgood) >= end_tol(s, k, tgood));
  out->end = tgood, out->f = fgood, out->evals = evals;
  memcpy(out->witness, good, sizeof good);
  for (int i = hist->n; i < P.n; ++i)
    if (pool_add(mine, &P.v[i])) return free(P.v), -1;
  free(P.v);
  return 0;
}

/* Round r of the walks over the tasks flagged in run[]: each from `from`,
 * its evaluations into mine[t] (emptied first). */
static int walks(const setup *s, const pool *from, const int *run, int again, walk_result *wr,
                 pool *mine) {
  const int tasks = 2 * s->nf;
  int rc_of[2 * MAXG] = {0};
  int nt = par_threads(s->p->threads, tasks);
#pragma omp parallel for schedule(dynamic, 1) num_threads(nt) if (nt > 1)
  for (int t = 0; t < tasks; ++t) {
    if (!run[t]) continue;
    mine[t].n = 0;
    walk_result w;
    rc_of[t] = walk(s, from, omp_get_thread_num(), t / 2, t % 2 ? 1 : -1, again, &w, &mine[t]);
    int evals = wr[t].evals; /* a second round adds to the first's */
    if (!rc_of[t]) wr[t] = w, wr[t].evals += evals;
  }
  for (int t = 0; t < tasks; ++t)
    if (rc_of[t]) return rc_of[t];
  return 0;
}

/* from + every walk's evaluations, in task order (the same on any threads) */
static int union_of(const pool *from, const pool *mine, int tasks, pool *u) {
  u->n = 0;
  for (int i = 0; i < from->n; ++i)
    if (pool_add(u, &from->v[i])) return -1;
  for (int t = 0; t < tasks; ++t)
    for (int i = 0; i < mine[t].n; ++i)
      if (pool_add(u, &mine[t].v[i])) return -1;
  return 0;
}

const char *sim_sens_limit_name(int limit) {
  switch (limit) {
  case SIM_SENS_OBJECTIVE: return "objective";
  case SIM_SENS_ORDER: return "eq. (197)";
  case SIM_SENS_BOX: return "search box";
  case SIM_SENS_FIXED: return "fixed";
  case SIM_SENS_BUDGET: return "walk budget";
  default: return "?";
  }
}

dogbox_status sim_opt_sensitivity(const sim_opt_params *p, sim_opt_eval_fn f, void *ctx,
                                  const sim_opt_result *search, double loss,
                                  sim_opt_sensitivity_result *out, dogbox_error *err) {
  memset(out, 0, sizeof *out);
  dogbox_status st = sim_opt_check_params(p, err);
  if (st) return st;
  if (!(loss > 0) || !isfinite(search->objective) || search->evaluations < 1)
    return dogbox_fail(err, DOGBOX_BAD_INPUT,
                       "the sensitivity needs a loss > 0 and a search with a finite optimum");
  const int m = p->gears;
  setup s = {p, f, ctx, m, p->fix_last ? m - 1 : m, log(p->ratio_crit), {0}, {0}, {0}, {0},
             search->objective, search->objective * (1 + loss), loss};
  for (int j = 0; j < m; ++j) {
    s.yfix[j] = log(search->ratios[j]), s.rfix[j] = search->ratios[j];
    /* the box: start/1.5 .. 1.5·start, stretched to hold the optimum */
    s.blo[j] = fmin(log(p->start[j] / SENS_BOX), s.yfix[j]);
    s.bhi[j] = fmax(log(p->start[j] * SENS_BOX), s.yfix[j]);
  }
  out->limit = s.limit;
  for (int j = 0; j < m; ++j) out->box_lo[j] = exp(s.blo[j]), out->box_hi[j] = exp(s.bhi[j]);
  /* the history: every evaluation of the search, failed ones as walls */
  pool hist = {0};
  for (int i = 0; i < search->evaluations; ++i) {
    point q;
    int ok = 1;
    for (int j = 0; j < m; ++j) {
      double r = search->history_ratios[(size_t)i * (size_t)m + (size_t)j];
      ok &= r > 0 && isfinite(r);
      q.y[j] = ok ? log(r) : 0;
    }
    /* a point with another fixed last gear is not in this set */
    for (int j = s.nf; j < m && ok; ++j) ok = q.y[j] == s.yfix[j];
    if (!ok) continue;
    q.f = search->history_objective[i];
    if (pool_add(&hist, &q)) {
      free(hist.v);
      return dogbox_fail(err, DOGBOX_NO_MEMORY, "out of memory");
    }
  }
  point best;
  memcpy(best.y, s.yfix, sizeof best.y), best.f = search->objective;
  if (pool_add(&hist, &best)) { /* the optimum, should the history lack it */
    free(hist.v);
    return dogbox_fail(err, DOGBOX_NO_MEMORY, "out of memory");
  }
  /* Round 1: every end from the history. A walk can stop short where its
   * surrogate misplaced the floor, while another walk's points went further
   * along its ratio (seen on the default car: the first gear's walk stopped
   * at 13.21 while the second gear's had a member at 15.35). So a further
   * round (up to SENS_ROUNDS) walks each such end again, from every point so
   * far; and every end is at least the farthest member any walk evaluated. */
  /* other pieces of the set, from the archive (see pick_anchors) */
  {
    int pick[SENS_ANCHORS + 1], na = pick_anchors(&s, &hist, pick), rc_a[SENS_ANCHORS + 1] = {0};
    int ev_a[SENS_ANCHORS + 1] = {0};
    pool got[SENS_ANCHORS + 1];
    memset(got, 0, sizeof got);
    int nt = par_threads(p->threads, 0); /* all: one without an anchor takes tracks */
#pragma omp parallel for schedule(dynamic, 1) num_threads(nt) if (nt > 1)
    for (int a = 0; a < na; ++a)
      rc_a[a] = descend(&s, &hist, omp_get_thread_num(), &hist.v[pick[a]], &got[a], &ev_a[a]);
    int bad = 0;
    out->anchors = na;
    for (int a = 0; a < na; ++a) {
      bad |= rc_a[a];
      out->evaluations += ev_a[a];
      int in = 0;
      for (int i = 0; i < got[a].n && !bad; ++i) {
        in |= got[a].v[i].f <= s.limit && admissible(&s, got[a].v[i].y);
        bad |= pool_add(&hist, &got[a].v[i]);
      }
      out->anchors_in += in;
      free(got[a].v);
    }
    if (bad) {
      free(hist.v);
      return dogbox_fail(err, DOGBOX_NO_MEMORY, "out of memory");
    }
  }
  const int tasks = 2 * s.nf;
  walk_result wr[2 * MAXG];
  memset(wr, 0, sizeof wr);
  pool mine[2 * MAXG], all = {0};
  memset(mine, 0, sizeof mine);
  int run[2 * MAXG], rc = 0;
  for (int t = 0; t < tasks; ++t) run[t] = 1;
  rc = walks(&s, &hist, run, 0, wr, mine);
  if (!rc) rc = union_of(&hist, mine, tasks, &all);
  for (int round = 2; round <= SENS_ROUNDS && !rc; ++round) {
    int again = 0;
    for (int t = 0; t < tasks; ++t) {
      int k = t / 2, dir = t % 2 ? 1 : -1, e = extreme(&s, &all, k, dir);
      run[t] = e >= 0 && (wr[t].open ||
                          dir * (all.v[e].y[k] - wr[t].end) > SENS_AGAIN * end_tol(&s, k, wr[t].end));
      again += run[t];
    }
    if (!again) break;
    pool before = {0};
    rc = union_of(&all, NULL, 0, &before);
    if (!rc) rc = walks(&s, &before, run, 1, wr, mine);
    /* the union again: the earlier rounds' points and this round's walks
     * (mine[t] of a task not run holds points already in before) */
    for (int t = 0; t < tasks && !rc; ++t)
      if (!run[t]) mine[t].n = 0;
    if (!rc) rc = union_of(&before, mine, tasks, &all);
    free(before.v);
  }
  for (int t = 0; t < tasks && !rc; ++t) {
    int k = t / 2, dir = t % 2 ? 1 : -1, e = extreme(&s, &all, k, dir);
    if (e >= 0 && dir * (all.v[e].y[k] - wr[t].end) > 0) {
      /* another walk's member lies farther: it is the end (its own walk's
       * limit is not this one's: the end is known to reach at least it) */
      wr[t].end = all.v[e].y[k], wr[t].f = all.v[e].f;
      memcpy(wr[t].witness, all.v[e].y, sizeof wr[t].witness);
      if (wr[t].limit != SIM_SENS_OBJECTIVE) wr[t].limit = SIM_SENS_BUDGET;
    }
  }
  free(hist.v), free(all.v);
  for (int t = 0; t < tasks; ++t) free(mine[t].v);
  if (rc == -1) return dogbox_fail(err, DOGBOX_NO_MEMORY, "out of memory");
  if (rc)
    return dogbox_fail(err, DOGBOX_NUMERICAL,
                       "no evaluation of the search satisfies eq. (197) within the limit");
  for (int k = 0; k < m; ++k) {
    if (k >= s.nf) {
      out->lo[k] = out->hi[k] = search->ratios[k];
      out->lo_limit[k] = out->hi_limit[k] = SIM_SENS_FIXED;
      for (int j = 0; j < m; ++j) out->lo_ratios[k][j] = out->hi_ratios[k][j] = search->ratios[j];
      out->lo_objective[k] = out->hi_objective[k] = search->objective;
      continue;
    }
    const walk_result *lo = &wr[2 * k], *hi = &wr[2 * k + 1];
    out->lo[k] = exp(lo->end), out->hi[k] = exp(hi->end);
    out->lo_limit[k] = lo->limit, out->hi_limit[k] = hi->limit;
    out->lo_objective[k] = lo->f, out->hi_objective[k] = hi->f;
    ratios_of(&s, lo->witness, out->lo_ratios[k]);
    ratios_of(&s, hi->witness, out->hi_ratios[k]);
    out->evaluations += lo->evals + hi->evals;
  }
  return 0;
}
