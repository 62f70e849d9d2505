/* outline.c — the gear body as closed contours of exact segments: the toothed
 * rim (fillet trochoids, involute flanks, tip and root arcs), the bore or a
 * straight-sided internal spline, and the dog pockets or dogs (annular
 * sectors with rounded corners). The area is integrated exactly (closed forms
 * for lines, arcs and involutes; GSL quadrature for the trochoid).
 * SPDX-License-Identifier: GPL-3.0-or-later */
#include <gsl/gsl_errno.h>
#include <gsl/gsl_integration.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "geartooth.h"
#include "internal.h"

/* ---------------------------------------------------------- evaluation */

/* Construction-frame point (tooth on +y, flank at x > 0) to the drawing:
 * turn by θ − π/2; side +1 mirrors first (the other flank of the tooth). */
static void place(const geartooth_seg *s, const double q[2], double out[2]) {
  double X = s->side > 0 ? -q[0] : q[0], Y = q[1];
  double g = s->theta - M_PI / 2, c = cos(g), sn = sin(g);
  out[0] = c * X - sn * Y;
  out[1] = sn * X + c * Y;
}

static void curve_xy(const geartooth_seg *s, double t, double p[2], double d[2]) {
  const geartooth_profile *pr = s->profile;
  if (s->kind == GEARTOOTH_SEG_INVOLUTE) {
    double r = t, psi = geartooth_flank_psi(pr, r);
    double ar = acos(pr->rb / r), dpsi = -tan(ar) / r; /* dψ/dr = −tan α_r / r */
    p[0] = r * sin(psi), p[1] = r * cos(psi);
    d[0] = sin(psi) + r * cos(psi) * dpsi;
    d[1] = cos(psi) - r * sin(psi) * dpsi;
  } else {
    geartooth_fillet_xy(pr, t, p, d);
  }
}

/* An arc's start angle about its centre (in *a0) and its signed sweep. */
static double arc_sweep(const geartooth_seg *s, double *a0) {
  *a0 = atan2(s->p0[1] - s->c[1], s->p0[0] - s->c[0]);
  double a1 = atan2(s->p1[1] - s->c[1], s->p1[0] - s->c[0]);
  double sw = a1 - *a0;
  if (s->ccw && sw <= 0) sw += 2 * M_PI;
  if (!s->ccw && sw >= 0) sw -= 2 * M_PI;
  return sw;
}

void geartooth_seg_eval(const geartooth_seg *s, double u, double p[2], double tangent[2]) {
  double d[2];
  if (s->kind == GEARTOOTH_SEG_LINE) {
    p[0] = s->p0[0] + u * (s->p1[0] - s->p0[0]);
    p[1] = s->p0[1] + u * (s->p1[1] - s->p0[1]);
    d[0] = s->p1[0] - s->p0[0], d[1] = s->p1[1] - s->p0[1];
  } else if (s->kind == GEARTOOTH_SEG_ARC) {
    double a0, sweep = arc_sweep(s, &a0);
    double a = a0 + u * sweep;
    p[0] = s->c[0] + s->radius * cos(a), p[1] = s->c[1] + s->radius * sin(a);
    d[0] = -sin(a) * sweep, d[1] = cos(a) * sweep;
  } else {
    double q[2], dq[2], t = s->t0 + u * (s->t1 - s->t0);
    curve_xy(s, t, q, dq);
    place(s, q, p);
    double v[2] = {dq[0] * (s->t1 - s->t0), dq[1] * (s->t1 - s->t0)};
    if (s->side > 0) v[0] = -v[0];
    double g = s->theta - M_PI / 2, c = cos(g), sn = sin(g);
    d[0] = c * v[0] - sn * v[1];
    d[1] = sn * v[0] + c * v[1];
  }
  if (tangent) {
    double n = hypot(d[0], d[1]);
    tangent[0] = n > 0 ? d[0] / n : 1.0, tangent[1] = n > 0 ? d[1] / n : 0.0;
  }
  if (u == 0.0) p[0] = s->p0[0], p[1] = s->p0[1]; /* end points are exact and shared */
  if (u == 1.0) p[0] = s->p1[0], p[1] = s->p1[1];
}

/* -------------------------------------------------------------- building */

typedef struct {
  geartooth_seg *seg;
  size_t n, cap;
} segbuf;

static int push(segbuf *b, geartooth_seg s) {
  if (b->n == b->cap) {
    size_t cap = b->cap ? 2 * b->cap : 64;
    geartooth_seg *g = realloc(b->seg, cap * sizeof *g);
    if (!g) return -1;
    b->seg = g, b->cap = cap;
  }
  b->seg[b->n++] = s;
  return 0;
}

static geartooth_seg curve_seg(geartooth_seg_kind k, const geartooth_profile *pr, double t0,
                               double t1, double theta, int side) {
  geartooth_seg s = {0};
  s.kind = k, s.profile = pr, s.t0 = t0, s.t1 = t1, s.theta = theta, s.side = side;
  double q[2], d[2];
  curve_xy(&s, t0, q, d);
  place(&s, q, s.p0);
  curve_xy(&s, t1, q, d);
  place(&s, q, s.p1);
  return s;
}

static geartooth_seg arc_seg(const double c[2], double R, const double p0[2], const double p1[2],
                             int ccw) {
  geartooth_seg s = {0};
  s.kind = GEARTOOTH_SEG_ARC;
  s.c[0] = c[0], s.c[1] = c[1], s.radius = R, s.ccw = ccw;
  s.p0[0] = p0[0], s.p0[1] = p0[1], s.p1[0] = p1[0], s.p1[1] = p1[1];
  return s;
}

static geartooth_seg line_seg(const double p0[2], const double p1[2]) {
  geartooth_seg s = {0};
  s.kind = GEARTOOTH_SEG_LINE;
  s.p0[0] = p0[0], s.p0[1] = p0[1], s.p1[0] = p1[0], s.p1[1] = p1[1];
  return s;
}

static void polar(double r, double a, double p[2]) { p[0] = r * cos(a), p[1] = r * sin(a); }

/* Makes each segment start exactly where the previous one ends. */
static void close_chain(segbuf *b) {
  for (size_t k = 0; k < b->n; ++k) {
    geartooth_seg *next = &b->seg[(k + 1) % b->n];
    next->p0[0] = b->seg[k].p1[0], next->p0[1] = b->seg[k].p1[1];
  }
}

static void reverse(segbuf *b) {
  for (size_t i = 0, j = b->n ? b->n - 1 : 0; i < j; ++i, --j) {
    geartooth_seg t = b->seg[i];
    b->seg[i] = b->seg[j];
    b->seg[j] = t;
  }
  for (size_t k = 0; k < b->n; ++k) {
    geartooth_seg *s = &b->seg[k];
    double p[2] = {s->p0[0], s->p0[1]}, t = s->t0;
    s->p0[0] = s->p1[0], s->p0[1] = s->p1[1], s->p1[0] = p[0], s->p1[1] = p[1];
    s->t0 = s->t1, s->t1 = t;
    if (s->kind == GEARTOOTH_SEG_ARC) s->ccw = !s->ccw;
  }
}

static int add_contour(geartooth_outline *o, const char *layer, segbuf *b, int hole) {
  geartooth_contour *c = realloc(o->contour, (o->n + 1) * sizeof *c);
  if (!c) return -1;
  o->contour = c;
  geartooth_contour *k = &o->contour[o->n++];
  memset(k, 0, sizeof *k);
  snprintf(k->layer, sizeof k->layer, "%s", layer);
  k->seg = b->seg, k->n = b->n, k->hole = hole;
  b->seg = NULL, b->n = b->cap = 0;
  return 0;
}

/* Rack travel where the fillet reaches half-thickness angle psi (it falls
 * monotonically from t_root to t_form). */
static double fillet_t_at_psi(const geartooth_profile *pr, double psi) {
  double lo = pr->t_root, hi = pr->t_form;
  for (int it = 0; it < 200; ++it) {
    double mid = 0.5 * (lo + hi), r, p;
    geartooth_fillet_point(pr, mid, &r, &p);
    if (p > psi) lo = mid;
    else hi = mid;
  }
  return 0.5 * (lo + hi);
}

static int teeth(const geartooth_profile *pr, int z, segbuf *b) {
  double rr, psi_b;
  geartooth_fillet_point(pr, pr->t_root, &rr, &psi_b);
  double t_start = pr->t_root, psi_root = psi_b;
  if (psi_b >= pr->psi_space) { /* the two fillets of a space meet: no root arc */
    t_start = fillet_t_at_psi(pr, pr->psi_space);
    psi_root = pr->psi_space;
  }
  double psi_a = geartooth_flank_psi(pr, pr->ra);
  const double O[2] = {0, 0};
  for (int k = 0; k < z; ++k) {
    double th = 2 * M_PI * k / z, p0[2], p1[2];
    if (push(b, curve_seg(GEARTOOTH_SEG_TROCHOID, pr, t_start, pr->t_form, th, -1)) ||
        push(b, curve_seg(GEARTOOTH_SEG_INVOLUTE, pr, pr->rFf, pr->ra, th, -1)))
      return -1;
    polar(pr->ra, th - psi_a, p0);
    polar(pr->ra, th + psi_a, p1);
    if (push(b, arc_seg(O, pr->ra, p0, p1, 1)) ||
        push(b, curve_seg(GEARTOOTH_SEG_INVOLUTE, pr, pr->ra, pr->rFf, th, +1)) ||
        push(b, curve_seg(GEARTOOTH_SEG_TROCHOID, pr, pr->t_form, t_start, th, +1)))
      return -1;
    if (psi_root < pr->psi_space - 1e-15) {
      polar(pr->rf, th + psi_root, p0);
      polar(pr->rf, th + 2 * M_PI / z - psi_root, p1);
      if (push(b, arc_seg(O, pr->rf, p0, p1, 1))) return -1;
    }
  }
  close_chain(b);
  return 0;
}

static int circle(double R, segbuf *b) {
  const double O[2] = {0, 0};
  double a[2] = {R, 0}, c[2] = {-R, 0};
  if (push(b, arc_seg(O, R, a, c, 1)) || push(b, arc_seg(O, R, c, a, 1))) return -1;
  return 0;
}

/* Straight-sided spline spaces of width w cut outwards from radius Ri to Ro. */
static int spline(int n, double Ri, double Ro, double w, segbuf *b) {
  const double O[2] = {0, 0};
  double bi = asin(0.5 * w / Ri), bo = asin(0.5 * w / Ro);
  for (int j = 0; j < n; ++j) {
    double ph = 2 * M_PI * j / n, prev = ph - 2 * M_PI / n, p0[2], p1[2], q0[2], q1[2];
    polar(Ri, prev + bi, p0);
    polar(Ri, ph - bi, p1);
    polar(Ro, ph - bo, q0);
    polar(Ro, ph + bo, q1);
    if (push(b, arc_seg(O, Ri, p0, p1, 1)) || push(b, line_seg(p1, q0)) ||
        push(b, arc_seg(O, Ro, q0, q1, 1)))
      return -1;
    double r1[2];
    polar(Ri, ph + bi, r1);
    if (push(b, line_seg(q1, r1))) return -1;
  }
  close_chain(b);
  return 0;
}

/* One side of a rounded sector: the side line parallel to the radial line
 * at angle A, moved by d along its outward normal n (the sector's width
 * grows by d there), and the two corner circles of radius rc tangent to it
 * and to the arcs R2 (inside) and R1 (outside). sgn +1: the side at
 * phi + beta/2 (n = (−sin A, cos A)), −1 the side at phi − beta/2. Each
 * corner centre is rc inside the line, at radius R2 − rc or R1 + rc. */
typedef struct {
  double c_o[2], c_i[2];   /* corner centres */
  double t_o[2], t_i[2];   /* tangent points on the side line */
  double a_o[2], a_i[2];   /* tangent points on the outer and inner arcs */
} sector_side;

static sector_side side_of(double R1, double R2, double A, int sgn, double d, double rc) {
  sector_side q;
  double n[2] = {-sgn * sin(A), sgn * cos(A)};
  double to = A + sgn * asin((d - rc) / (R2 - rc)), ti = A + sgn * asin((d - rc) / (R1 + rc));
  polar(R2 - rc, to, q.c_o);
  polar(R1 + rc, ti, q.c_i);
  polar(R2, to, q.a_o);
  polar(R1, ti, q.a_i);
  for (int k = 0; k < 2; ++k) q.t_o[k] = q.c_o[k] + rc * n[k], q.t_i[k] = q.c_i[k] + rc * n[k];
  return q;
}

/* Annular sector R1..R2 of angular width beta centred on phi, corners rounded
 * by rc; counter-clockwise around its own interior. Each corner circle is
 * tangent to the radial side and to the arc: its centre sits at radius
 * R2 − rc (outer) or R1 + rc (inner), rc away from the side.
 * drive (+1: the side at phi + beta/2, −1 the other, 0 none) marks that side's
 * line as the drive flank and moves it out by widen, parallel to itself
 * (the section of a back-cut flank, see geartooth_feature_section). */
static int sector_cut(double R1, double R2, double phi, double beta, double rc, int drive,
                      double widen, segbuf *b) {
  const double O[2] = {0, 0};
  sector_side l = side_of(R1, R2, phi + beta / 2, +1, drive > 0 ? widen : 0, rc);
  sector_side r = side_of(R1, R2, phi - beta / 2, -1, drive < 0 ? widen : 0, rc);
  geartooth_seg ll = line_seg(l.t_o, l.t_i), rl = line_seg(r.t_i, r.t_o);
  ll.drive = drive > 0, rl.drive = drive < 0;
  if (push(b, arc_seg(O, R2, r.a_o, l.a_o, 1)) || push(b, arc_seg(l.c_o, rc, l.a_o, l.t_o, 1)) ||
      push(b, ll) || push(b, arc_seg(l.c_i, rc, l.t_i, l.a_i, 1)) ||
      push(b, arc_seg(O, R1, l.a_i, r.a_i, 0)) || push(b, arc_seg(r.c_i, rc, r.a_i, r.t_i, 1)) ||
      push(b, rl) || push(b, arc_seg(r.c_o, rc, r.t_o, r.a_o, 1)))
    return -1;
  close_chain(b);
  return 0;
}

static int sector(double R1, double R2, double phi, double beta, double rc, int drive, segbuf *b) {
  return sector_cut(R1, R2, phi, beta, rc, drive, 0.0, b);
}

static void mark_feature(geartooth_contour *c, double R1, double R2, double phi, double beta,
                         double rc, double pitch, int drive) {
  c->feature = 1;
  c->r_in = R1, c->r_out = R2, c->phi = phi, c->beta = beta, c->rc = rc, c->pitch = pitch;
  c->drive = drive;
}

/* ------------------------------------------------------------------ area */

typedef struct {
  const geartooth_seg *s;
} area_ctx;

static double trochoid_cross(double t, void *vp) {
  const geartooth_seg *s = ((const area_ctx *)vp)->s;
  double p[2], d[2];
  geartooth_fillet_xy(s->profile, t, p, d);
  return p[0] * d[1] - p[1] * d[0];
}

/* ½ ∮ (x dy − y dx) of one segment. */
static double seg_area(const geartooth_seg *s, gsl_integration_workspace *ws) {
  switch (s->kind) {
  case GEARTOOTH_SEG_LINE: return 0.5 * (s->p0[0] * s->p1[1] - s->p1[0] * s->p0[1]);
  case GEARTOOTH_SEG_ARC: {
    double a0 = atan2(s->p0[1] - s->c[1], s->p0[0] - s->c[0]);
    double a1 = atan2(s->p1[1] - s->c[1], s->p1[0] - s->c[0]);
    double sw = a1 - a0;
    if (s->ccw && sw <= 0) sw += 2 * M_PI;
    if (!s->ccw && sw >= 0) sw -= 2 * M_PI;
    return 0.5 * (s->radius * s->radius * sw + s->c[0] * (s->p1[1] - s->p0[1]) -
                  s->c[1] * (s->p1[0] - s->p0[0]));
  }
  case GEARTOOTH_SEG_INVOLUTE: {
    /* In polar form ½∫r² dφ with φ = θ + side·ψ(r) and r² dψ/dr = −r tan α_r,
     * so ½∫ r² dψ = −(r² − r_b²)^{3/2} / (6 r_b). */
    double rb = s->profile->rb;
    double F1 = -pow(s->t1 * s->t1 - rb * rb, 1.5) / (6 * rb);
    double F0 = -pow(s->t0 * s->t0 - rb * rb, 1.5) / (6 * rb);
    return s->side * (F1 - F0);
  }
  case GEARTOOTH_SEG_TROCHOID: {
    /* ½∫ r² dφ = −side · ½∫ (x y' − y x') dt in the construction frame */
    area_ctx c = {s};
    gsl_function fn = {trochoid_cross, &c};
    double v = 0, e;
    /* a failed quadrature (no convergence, a NaN integrand) is no area */
    if (gsl_integration_qag(&fn, s->t0, s->t1, 0, 1e-12, 200, GSL_INTEG_GAUSS21, ws, &v, &e) !=
        GSL_SUCCESS)
      return NAN;
    return -s->side * 0.5 * v;
  }
  }
  return 0;
}

double geartooth_contour_area(const geartooth_contour *c) {
  gsl_integration_workspace *ws = gsl_integration_workspace_alloc(200);
  if (!ws) return NAN;
  double A = 0;
  for (size_t k = 0; k < c->n; ++k) A += seg_area(&c->seg[k], ws);
  gsl_integration_workspace_free(ws);
  return A;
}

/* -------------------------------------------------------------- polyline */

static double seg_param_deviation(const geartooth_seg *s, double u0, double u1) {
  double a[2], b[2], m[2];
  geartooth_seg_eval(s, u0, a, NULL);
  geartooth_seg_eval(s, u1, b, NULL);
  double worst = 0;
  for (int q = 1; q < 4; ++q) {
    geartooth_seg_eval(s, u0 + (u1 - u0) * q / 4.0, m, NULL);
    double dx = b[0] - a[0], dy = b[1] - a[1], L = hypot(dx, dy);
    double d = L > 0 ? fabs((m[0] - a[0]) * dy - (m[1] - a[1]) * dx) / L : hypot(m[0] - a[0], m[1] - a[1]);
    worst = fmax(worst, d);
  }
  return worst;
}

static double chord(const geartooth_seg *s, double u0, double u1) {
  double a[2], b[2];
  geartooth_seg_eval(s, u0, a, NULL);
  geartooth_seg_eval(s, u1, b, NULL);
  return hypot(b[0] - a[0], b[1] - a[1]);
}

static long emit(const geartooth_seg *s, double u0, double u1, double tol, double max_len,
                 double *pts, size_t cap, long n, int depth) {
  if (n < 0) return n;
  if (depth < 40 && (seg_param_deviation(s, u0, u1) > tol || chord(s, u0, u1) > max_len)) {
    n = emit(s, u0, 0.5 * (u0 + u1), tol, max_len, pts, cap, n, depth + 1);
    return emit(s, 0.5 * (u0 + u1), u1, tol, max_len, pts, cap, n, depth + 1);
  }
  if ((size_t)n >= cap) return -1;
  geartooth_seg_eval(s, u0, pts + 2 * n, NULL);
  return n + 1;
}

long geartooth_contour_polyline(const geartooth_contour *c, double tol, double *pts, size_t cap) {
  return geartooth_contour_polyline_max(c, tol, HUGE_VAL, pts, cap);
}

long geartooth_contour_polyline_max(const geartooth_contour *c, double tol, double max_len,
                                    double *pts, size_t cap) {
  long n = 0;
  for (size_t k = 0; k < c->n && n >= 0; ++k) {
    const geartooth_seg *s = &c->seg[k];
    if (s->kind == GEARTOOTH_SEG_LINE) {
      double L = hypot(s->p1[0] - s->p0[0], s->p1[1] - s->p0[1]);
      int m = isfinite(max_len) ? (int)ceil(L / max_len) : 1;
      if (m < 1) m = 1;
      for (int j = 0; j < m; ++j) {
        if ((size_t)n >= cap) return -1;
        geartooth_seg_eval(s, (double)j / m, pts + 2 * n, NULL);
        ++n;
      }
      continue;
    }
    if (s->kind == GEARTOOTH_SEG_ARC) { /* sagitta: R (1 − cos(Δ/2)) <= tol */
      double a0 = atan2(s->p0[1] - s->c[1], s->p0[0] - s->c[0]);
      double a1 = atan2(s->p1[1] - s->c[1], s->p1[0] - s->c[0]);
      double sw = fabs(a1 - a0);
      if (s->ccw == (a1 - a0 <= 0)) sw = 2 * M_PI - sw;
      double step = 2 * acos(fmax(-1.0, 1 - tol / s->radius));
      if (isfinite(max_len)) step = fmin(step, max_len / s->radius);
      int m = (int)ceil(sw / step);
      if (m < 1) m = 1;
      for (int j = 0; j < m; ++j) {
        if ((size_t)n >= cap) return -1;
        geartooth_seg_eval(s, (double)j / m, pts + 2 * n, NULL);
        ++n;
      }
      continue;
    }
    n = emit(s, 0.0, 1.0, tol, max_len, pts, cap, n, 0);
  }
  return n;
}

/* ------------------------------------------------------------- back-cut */

dogbox_status geartooth_feature_section(const geartooth_contour *c, double widen,
                                        geartooth_contour *out, dogbox_error *err) {
  *out = *c;
  out->seg = NULL;
  if (!(widen >= 0) ||
      (c->feature && c->drive && !(widen < c->r_in && asin(widen / c->r_in) < c->pitch - c->beta)))
    return dogbox_fail(err, DOGBOX_BAD_INPUT,
                       "a back-cut undercutting the %s' drive flanks by %.3f mm reaches the next "
                       "one at r %.2f mm (%.1f deg between them); lower gear_body.dog_backcut_deg "
                       "or the face width",
                       strcmp(c->layer, "DOGS") ? "pockets" : "dogs", widen * 1e3, c->r_in * 1e3,
                       (c->pitch - c->beta) * 180 / M_PI);
  segbuf b = {0};
  if (c->feature && c->drive) {
    if (sector_cut(c->r_in, c->r_out, c->phi, c->beta, c->rc, c->drive, widen, &b)) goto oom;
    if (c->hole) reverse(&b);
    if (b.n != c->n) {
      free(b.seg);
      return dogbox_fail(err, DOGBOX_NUMERICAL, "the back-cut section has other segments");
    }
    out->seg = b.seg;
    return DOGBOX_OK;
  }
  out->seg = malloc((c->n ? c->n : 1) * sizeof *out->seg);
  if (!out->seg) goto oom;
  memcpy(out->seg, c->seg, c->n * sizeof *c->seg);
  return DOGBOX_OK;
oom:
  return dogbox_fail(err, DOGBOX_NO_MEMORY, "out of memory");
}

/* Point and derivative in u of a line or arc at u in [0, 1] (the
 * parameter the files' ruled walls join the two sections by: uniform along a
 * line, in angle along an arc). */
static void line_arc_at(const geartooth_seg *s, double u, double p[2], double d[2]) {
  if (s->kind == GEARTOOTH_SEG_ARC) {
    double a0, sw = arc_sweep(s, &a0);
    double a = a0 + u * sw;
    p[0] = s->c[0] + s->radius * cos(a), p[1] = s->c[1] + s->radius * sin(a);
    d[0] = -s->radius * sw * sin(a), d[1] = s->radius * sw * cos(a);
  } else {
    d[0] = s->p1[0] - s->p0[0], d[1] = s->p1[1] - s->p0[1];
    p[0] = s->p0[0] + u * d[0], p[1] = s->p0[1] + u * d[1];
  }
}

/* The volume between two sections a (z = 0) and b (z = length) of the same
 * segments, joined by ruled walls segment by segment (the wire of a taper
 * cut, OpenCASCADE's ruled ThruSections, mesh.c's walls): the section at
 * t in [0, 1] is c = (1 − t) a + t b, its area (1 − t)² A_a + t² A_b +
 * t (1 − t) B with B = ½ ∮ (a × b' + b × a') du, so the volume is
 * length · (A_a / 3 + A_b / 3 + B / 6); B by 8-point Gauss-Legendre on each
 * segment (lines and arcs: exact to rounding). */
static double ruled_volume(const geartooth_contour *a, const geartooth_contour *b, double length,
                           const gsl_integration_glfixed_table *t) {
  double B = 0;
  for (size_t k = 0; k < a->n; ++k) {
    if (a->seg[k].kind > GEARTOOTH_SEG_ARC) return NAN; /* features are lines and arcs */
    for (size_t i = 0; i < 8; ++i) {
      double u, w, pa[2], da[2], pb[2], db[2];
      gsl_integration_glfixed_point(0, 1, i, &u, &w, t);
      line_arc_at(&a->seg[k], u, pa, da);
      line_arc_at(&b->seg[k], u, pb, db);
      B += w * 0.5 * (pa[0] * db[1] - pa[1] * db[0] + pb[0] * da[1] - pb[1] * da[0]);
    }
  }
  return length * (geartooth_contour_area(a) / 3 + geartooth_contour_area(b) / 3 + B / 6);
}

double geartooth_feature_volume(const geartooth_contour *c, double length, double tan_hook) {
  double A0 = geartooth_contour_area(c);
  if (!(c->feature && c->drive && tan_hook > 0 && length > 0)) return A0 * length;
  gsl_integration_glfixed_table *t = gsl_integration_glfixed_table_alloc(8);
  geartooth_contour f;
  dogbox_error e;
  if (!t || geartooth_feature_section(c, length * tan_hook, &f, &e)) {
    if (t) gsl_integration_glfixed_table_free(t);
    return NAN;
  }
  double v = ruled_volume(c, &f, length, t);
  free(f.seg);
  gsl_integration_glfixed_table_free(t);
  return v;
}

int geartooth_outline_drive_facing(const geartooth_outline *o) {
  for (size_t k = 0; k < o->n; ++k) {
    const geartooth_contour *c = &o->contour[k];
    if (c->feature && c->drive) return c->hole ? -c->drive : c->drive;
  }
  return 0;
}

double geartooth_outline_volume(const geartooth_outline *o, double width, double dog_height,
                                int dog_faces, double tan_hook) {
  int nf = (dog_faces & 1) + ((dog_faces >> 1) & 1);
  double v = 0;
  for (size_t k = 0; k < o->n; ++k) {
    const geartooth_contour *c = &o->contour[k];
    if (strcmp(c->layer, "DOGS") == 0) v += nf * geartooth_feature_volume(c, dog_height, tan_hook);
    else v += geartooth_feature_volume(c, width, tan_hook); /* a pocket's is negative */
  }
  return v;
}

/* ----------------------------------------------------------------- public */

const char *geartooth_feature_name(geartooth_feature f) {
  static const char *const NAME[GEARTOOTH_N_FEATURES] = {"none", "pockets", "dogs"};
  return (int)f >= 0 && (int)f < GEARTOOTH_N_FEATURES ? NAME[f] : NULL;
}

void geartooth_feature_band(const geartooth_pair *pair, int gear, const geartooth_body_params *b,
                            double *r_in, double *r_out) {
  double Rhub = b->spline_teeth > 0 ? b->spline_major_diameter / 2 : b->bore_diameter / 2;
  *r_in = Rhub + b->hub_min;
  *r_out = pair->g[gear].df / 2 - b->rim_min;
}

int geartooth_features_fit(double R1, double R2, int n, double beta, double rc) {
  /* the corner circles need 2 rc radially, and each must fit in the sector
   * at both arcs (sector() below: asin(rc / (R ± rc)) of the half angle) */
  if (!(n > 0 && rc > 0 && R1 > 0)) return 0;
  double pitch = 2 * M_PI / n;
  return R2 - R1 > 2 * rc && beta < pitch && beta / 2 > asin(rc / (R1 + rc)) &&
         (R2 - rc > rc) && beta / 2 > asin(fmin(1.0, rc / (R2 - rc)));
}

/* frees what was built and passes the status of the message on (set first:
 * its arguments may read the outline) */
static dogbox_status fail(geartooth_outline *o, dogbox_status st) {
  geartooth_outline_free(o);
  return st;
}
static dogbox_status oom(geartooth_outline *o, dogbox_error *err) {
  return fail(o, dogbox_fail(err, DOGBOX_NO_MEMORY, "out of memory"));
}

dogbox_status geartooth_outline_make(const geartooth_pair *pair, int gear,
                                     const geartooth_body_params *bp, geartooth_outline *o,
                                     dogbox_error *err) {
  memset(o, 0, sizeof *o);
  const geartooth_gear *g = &pair->g[gear];
  dogbox_status st = geartooth_profile_make(pair, gear, &o->profile, err);
  if (st) return st;
  const geartooth_profile *pr = &o->profile;
  if (g->dFf < g->db * (1 + 1e-12) && g->x < g->x_min) {
    return fail(o, dogbox_fail(err, DOGBOX_BAD_INPUT,
             "gear %d (z = %d) is undercut (x = %.3f < x_min = %.3f): the fillet cuts into the "
             "flank; raise x1, the pressure angle or the tooth count",
             gear + 1, g->z, g->x, g->x_min));
  }
  if (!(geartooth_flank_psi(pr, pr->ra) > 0)) {
    return fail(o, dogbox_fail(err, DOGBOX_BAD_INPUT,
                               "gear %d (z = %d) has a pointed tooth: the flanks meet below the "
                               "tip circle; lower x or h_aP*", gear + 1, g->z));
  }
  segbuf b = {0};
  if (teeth(pr, g->z, &b) || add_contour(o, "TEETH", &b, 0)) return oom(o, err);

  double Rb = bp->bore_diameter / 2, Rhub = Rb;
  if (!(Rb > 0) || Rb >= pr->rf) {
    return fail(o, dogbox_fail(err, DOGBOX_BAD_INPUT,
                               "bore diameter %.3f mm does not fit inside the root circle "
                               "(%.3f mm)", bp->bore_diameter * 1e3, g->df * 1e3));
  }
  if (bp->spline_teeth > 0) {
    double Ro = bp->spline_major_diameter / 2;
    if (!(Ro > Rb) || !(bp->spline_width > 0) || bp->spline_width >= 2 * Rb ||
        bp->spline_teeth * 2 * asin(0.5 * bp->spline_width / Rb) >= 2 * M_PI * 0.9) {
      return fail(o, dogbox_fail(err, DOGBOX_BAD_INPUT,
                                 "spline: %d spaces %.3f mm wide between %.3f and %.3f mm do not "
                                 "fit", bp->spline_teeth, bp->spline_width * 1e3,
                                 bp->bore_diameter * 1e3, bp->spline_major_diameter * 1e3));
    }
    if (spline(bp->spline_teeth, Rb, Ro, bp->spline_width, &b)) return oom(o, err);
    Rhub = Ro;
  } else if (circle(Rb, &b)) {
    return oom(o, err);
  }
  reverse(&b);
  if (add_contour(o, "BORE", &b, 1)) return oom(o, err);

  o->hub = pr->rf - Rhub; /* without features: the whole web */
  o->rim = pr->rf - Rhub;
  if (bp->feature != GEARTOOTH_BODY_NONE && bp->feature_count > 0) {
    double R1 = Rhub + bp->hub_min, R2 = pr->rf - bp->rim_min, rc = bp->corner_radius;
    if (bp->feature_r_in > 0 || bp->feature_r_out > 0) { /* a band shared with the mate */
      if (bp->feature_r_in < R1 * (1 - 1e-12) || bp->feature_r_out > R2 * (1 + 1e-12)) {
        return fail(o, dogbox_fail(err, DOGBOX_BAD_INPUT,
                 "gear %d (z = %d): the %s band r %.2f..%.2f mm is not between the hub (r %.2f mm) "
                 "and the rim (r %.2f mm)", gear + 1, g->z, geartooth_feature_name(bp->feature),
                 bp->feature_r_in * 1e3, bp->feature_r_out * 1e3, R1 * 1e3, R2 * 1e3));
      }
      R1 = bp->feature_r_in, R2 = bp->feature_r_out;
    }
    o->feature_r_in = R1, o->feature_r_out = R2;
    double beta = bp->feature_angle, pitch = 2 * M_PI / bp->feature_count;
    int fits = geartooth_features_fit(R1, R2, bp->feature_count, beta, rc);
    if (!fits) {
      return fail(o, dogbox_fail(err, DOGBOX_BAD_INPUT,
               "gear %d (z = %d): %d %s of %.1f deg with %.1f mm corners do not fit between the "
               "hub (r %.2f mm + %.1f mm) and the rim (root r %.2f mm − %.1f mm)",
               gear + 1, g->z, bp->feature_count,
               geartooth_feature_name(bp->feature), beta * 180 / M_PI,
               rc * 1e3, Rhub * 1e3, bp->hub_min * 1e3, pr->rf * 1e3, bp->rim_min * 1e3));
    }
    int pocket = bp->feature == GEARTOOTH_BODY_POCKETS;
    /* a dog's flank facing +φ is the side at phi + beta/2, a pocket's wall
     * facing +φ (out of the material) the side at phi − beta/2 */
    int drive = bp->drive_side == 0 ? 0 : (pocket ? -bp->drive_side : bp->drive_side) > 0 ? 1 : -1;
    for (int j = 0; j < bp->feature_count; ++j) {
      double phi = pitch * (j + 0.5);
      if (sector(R1, R2, phi, beta, rc, drive, &b)) return oom(o, err);
      if (pocket) reverse(&b);
      if (add_contour(o, pocket ? "POCKETS" : "DOGS", &b, pocket)) return oom(o, err);
      mark_feature(&o->contour[o->n - 1], R1, R2, phi, beta, rc, pitch, drive);
    }
    o->rim = pr->rf - R2;
    o->hub = R1 - Rhub;
    if (!pocket) o->dog_faces = bp->dog_faces & 3 ? bp->dog_faces & 3 : 1;
  }
  o->area = 0;
  for (size_t k = 0; k < o->n; ++k)
    if (strcmp(o->contour[k].layer, "DOGS") != 0) o->area += geartooth_contour_area(&o->contour[k]);
    else o->dogs_area += geartooth_contour_area(&o->contour[k]);
  if (!isfinite(o->area)) {
    geartooth_outline_free(o);
    return dogbox_fail(err, DOGBOX_NUMERICAL,
                       "the area of the gear outline is not a finite number (its quadrature "
                       "failed)");
  }
  return 0;
}

dogbox_status geartooth_ring_outline_make(double r_outer, const geartooth_body_params *bp,
                                          geartooth_outline *o, dogbox_error *err) {
  memset(o, 0, sizeof *o);
  double Rb = bp->bore_diameter / 2, Rhub = bp->spline_teeth > 0 ? bp->spline_major_diameter / 2 : Rb;
  if (!(Rb > 0) || !(r_outer > Rhub))
    return dogbox_fail(err, DOGBOX_BAD_INPUT,
                       "dog ring: its outer radius %.3f mm is not outside its spline or bore "
                       "(r %.3f mm)", r_outer * 1e3, Rhub * 1e3);
  o->profile.ra = o->profile.rf = r_outer; /* the extent the DXF writer takes */
  segbuf b = {0};
  if (circle(r_outer, &b) || add_contour(o, "OUTER", &b, 0)) return oom(o, err);
  if (bp->spline_teeth > 0 ? spline(bp->spline_teeth, Rb, Rhub, bp->spline_width, &b)
                           : circle(Rb, &b))
    return oom(o, err);
  reverse(&b);
  if (add_contour(o, "BORE", &b, 1)) return oom(o, err);
  double R1 = bp->feature_r_in, R2 = bp->feature_r_out, beta = bp->feature_angle;
  if (!(R1 >= Rhub + bp->hub_min * (1 - 1e-12)) || !(R2 <= (r_outer - bp->rim_min) * (1 + 1e-12)) ||
      !geartooth_features_fit(R1, R2, bp->feature_count, beta, bp->corner_radius))
    return fail(o, dogbox_fail(err, DOGBOX_BAD_INPUT,
                               "dog ring: %d dogs of %.1f deg in r %.2f..%.2f mm do not fit between "
                               "its hub (r %.2f mm + %.1f mm) and rim (r %.2f mm − %.1f mm)",
                               bp->feature_count, beta * 180 / M_PI, R1 * 1e3, R2 * 1e3, Rhub * 1e3,
                               bp->hub_min * 1e3, r_outer * 1e3, bp->rim_min * 1e3));
  double pitch = 2 * M_PI / bp->feature_count;
  for (int j = 0; j < bp->feature_count; ++j) {
    int drive = bp->drive_side > 0 ? 1 : bp->drive_side < 0 ? -1 : 0;
    if (sector(R1, R2, pitch * (j + 0.5), beta, bp->corner_radius, drive, &b)) return oom(o, err);
    if (add_contour(o, "DOGS", &b, 0)) return oom(o, err);
    mark_feature(&o->contour[o->n - 1], R1, R2, pitch * (j + 0.5), beta, bp->corner_radius, pitch,
                 drive);
  }
  o->feature_r_in = R1, o->feature_r_out = R2;
  o->hub = R1 - Rhub, o->rim = r_outer - R2;
  o->dog_faces = bp->dog_faces & 3 ? bp->dog_faces & 3 : 3;
  for (size_t k = 0; k < o->n; ++k)
    if (strcmp(o->contour[k].layer, "DOGS") != 0) o->area += geartooth_contour_area(&o->contour[k]);
    else o->dogs_area += geartooth_contour_area(&o->contour[k]);
  if (!isfinite(o->area)) {
    geartooth_outline_free(o);
    return dogbox_fail(err, DOGBOX_NUMERICAL, "the area of the dog ring is not a finite number");
  }
  return DOGBOX_OK;
}

void geartooth_outline_free(geartooth_outline *o) {
  if (!o) return;
  for (size_t k = 0; k < o->n; ++k) free(o->contour[k].seg);
  free(o->contour);
  o->contour = NULL;
  o->n = 0;
}
