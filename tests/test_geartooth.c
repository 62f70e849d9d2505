/* test_geartooth.c — spur pair geometry against the ISO 21771 formulas, the
 * inverse problems, the undercut limit, the generated fillet, the outline
 * and its area, and the bad inputs.
 * SPDX-License-Identifier: GPL-3.0-or-later */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <gsl/gsl_errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "geartooth.h"

#define DEG (M_PI / 180.0)
static const geartooth_rack ISO53A = {20 * DEG, 1.0, 1.25, 0.38};

static geartooth_limits limits(double m) {
  geartooth_limits l = {0.25 * m, 1.2, 0.1 * m, 0.125e-3, 0.03e-3};
  return l;
}

static geartooth_pair make(double m, int z1, int z2, double x1, double x2, double a,
                           const geartooth_rack *rk) {
  geartooth_pair_params p = {m, {z1, z2}, {x1, x2}, *rk, a, {0, 0}};
  geartooth_pair out;
  dogbox_error err;
  geartooth_limits l = limits(m);
  if (geartooth_pair_make(&p, &l, &out, &err) != 0) fail_msg("%s", err.msg);
  return out;
}

static void inv_and_its_inverse(void **state) {
  (void)state;
  for (double a = 1 * DEG; a < 60 * DEG; a += 3.7 * DEG)
    assert_true(fabs(geartooth_inv_inverse(geartooth_inv(a)) - a) < 1e-13);
  assert_true(fabs(geartooth_inv(20 * DEG) - 0.014904383867336) < 1e-14); /* tables: inv 20° */
}

/* ISO 21771: d = m z, d_b = d cos α, p_b equal on both gears, s = m(π/2 + 2x tan α). */
static void iso21771_basics(void **state) {
  (void)state;
  const struct {
    double m, x1, x2, alpha;
    int z1, z2;
  } cases[] = {{2.5e-3, 0.2, -0.2, 20, 14, 36}, {3e-3, 0.5, 0.1, 20, 17, 40},
               {2e-3, 0.3, 0.25, 25, 12, 28}, {1.75e-3, -0.1, 0.4, 17.5, 30, 31}};
  for (size_t k = 0; k < sizeof cases / sizeof *cases; ++k) {
    geartooth_rack rk = ISO53A;
    rk.alpha = cases[k].alpha * DEG;
    if (cases[k].alpha > 22) rk.rho_f = 0.25; /* 0.38 does not fit a 25° tool tip */
    geartooth_pair p = make(cases[k].m, cases[k].z1, cases[k].z2, cases[k].x1, cases[k].x2, 0, &rk);
    for (int i = 0; i < 2; ++i) {
      const geartooth_gear *g = &p.g[i];
      assert_true(fabs(g->d - cases[k].m * g->z) < 1e-15);
      assert_true(fabs(g->db - g->d * cos(rk.alpha)) < 1e-15);
      /* base pitch on the base circle = π d_b / z, the same on both gears */
      assert_true(fabs(M_PI * g->db / g->z - p.pb) < 1e-15);
      double s_ref = cases[k].m * (M_PI / 2 + 2 * g->x * tan(rk.alpha));
      assert_true(fabs(geartooth_thickness_at(g, g->d) - s_ref) < 1e-15);
      /* thickness at the operating pitch circles fills the pitch exactly (no backlash) */
    }
    double sw = geartooth_thickness_at(&p.g[0], p.g[0].dw) + geartooth_thickness_at(&p.g[1], p.g[1].dw);
    assert_true(fabs(sw - M_PI * p.g[0].dw / p.g[0].z) < 1e-12);
    /* the operating pitch circles roll: dw1 + dw2 = 2a */
    assert_true(fabs(p.g[0].dw + p.g[1].dw - 2 * p.a) < 1e-14);
    /* ε_α from the line of action, written out here from the tip points */
    double ra1 = p.g[0].da / 2, ra2 = p.g[1].da / 2, rb1 = p.g[0].db / 2, rb2 = p.g[1].db / 2;
    double T1T2 = p.a * sin(p.alpha_wt);
    double A = T1T2 - sqrt(ra2 * ra2 - rb2 * rb2), E = sqrt(ra1 * ra1 - rb1 * rb1);
    assert_true(fabs((E - A) / p.pb - p.eps_alpha) < 1e-12);
    /* and dNf1 is the point A on the line of action */
    assert_true(fabs(p.g[0].dNf / 2 - hypot(rb1, A)) < 1e-15);
  }
}

/* The inverse problem: x1 + x2 from a centre distance, and back. */
static void profile_shift_sum_and_centre_distance(void **state) {
  (void)state;
  const double xs[] = {-0.4, 0.0, 0.25, 0.8};
  for (size_t k = 0; k < 4; ++k) {
    double a = geartooth_a_from_x_sum(2.5e-3, 17, 32, 20 * DEG, xs[k]);
    assert_true(fabs(geartooth_x_sum_from_a(2.5e-3, 17, 32, 20 * DEG, a) - xs[k]) < 1e-12);
    geartooth_pair p = make(2.5e-3, 17, 32, 0.3, 0.0, a, &ISO53A); /* a given: x2 follows */
    assert_true(fabs(p.g[1].x - (xs[k] - 0.3)) < 1e-12);
    assert_true(fabs(p.a - a) < 1e-16);
  }
  /* a known case (DIN 3992 style): z 20/40, m 3, x1+x2 = 0.5 → a = 91.4514... */
  double a = geartooth_a_from_x_sum(3e-3, 20, 40, 20 * DEG, 0.5);
  double awt = acos(90e-3 * cos(20 * DEG) / a);
  assert_true(fabs(geartooth_inv(awt) - (geartooth_inv(20 * DEG) + 2 * tan(20 * DEG) * 0.5 / 60)) < 1e-15);
  assert_true(a > 91.40e-3 && a < 91.50e-3);
  /* positive shift sum with a given: tip shortening k = x1 + x2 − y >= 0 */
  geartooth_pair p = make(3e-3, 20, 40, 0.25, 0.25, 0, &ISO53A);
  assert_true(p.k > 0 && fabs(p.k - (0.5 - (p.a - 90e-3) / 3e-3)) < 1e-12);
}

/* ISO 21771 undercut limit x_min = h_aP0* − ρ_aP0*(1 − sin α) − (z/2) sin² α,
 * and the root form circle reaching the base circle exactly there. */
static void undercut_limit(void **state) {
  (void)state;
  for (int z = 8; z <= 20; z += 3) {
    double xmin = 1.25 - 0.38 * (1 - sin(20 * DEG)) - 0.5 * z * pow(sin(20 * DEG), 2);
    geartooth_pair p = make(2e-3, z, 40, xmin + 1e-9, 0, 0, &ISO53A);
    assert_true(fabs(p.g[0].x_min - xmin) < 1e-14);
    assert_true(p.checks[GEARTOOTH_CHECK_UNDERCUT].pass);
    assert_true(fabs(p.g[0].dFf - p.g[0].db) < 1e-6 * p.g[0].db); /* form circle at the base circle */
    geartooth_pair q = make(2e-3, z, 40, xmin - 0.05, 0, 0, &ISO53A);
    assert_false(q.checks[GEARTOOTH_CHECK_UNDERCUT].pass);
    assert_false(q.all_pass);
  }
}

/* The trochoid starts on the root circle with the tangent of the root circle
 * and ends on the involute at d_Ff with the involute's tangent. */
static void fillet_joins_root_and_flank(void **state) {
  (void)state;
  const double xs[] = {0.2, 0.5, -0.3};
  const int zs[] = {14, 17, 40};
  for (int k = 0; k < 3; ++k) {
    geartooth_pair p = make(2.5e-3, zs[k], 45, xs[k], 0, 0, &ISO53A);
    geartooth_profile pr;
    dogbox_error err;
    assert_int_equal(geartooth_profile_make(&p, 0, &pr, &err), 0);
    double r, psi;
    geartooth_fillet_point(&pr, pr.t_root, &r, &psi);
    assert_true(fabs(r - p.g[0].df / 2) < 1e-15);
    geartooth_fillet_point(&pr, pr.t_form, &r, &psi);
    assert_true(fabs(r - p.g[0].dFf / 2) < 1e-13);
    assert_true(fabs(psi - geartooth_flank_psi(&pr, r)) < 1e-12);
    /* tangents through segments: compare directions numerically */
    geartooth_outline o;
    geartooth_body_params b = {10e-3, 0, 0, 0, 2e-3, 4e-3, GEARTOOTH_BODY_NONE, 0, 0, 4e-3, 0, 0, 0, 0};
    if (geartooth_outline_make(&p, 0, &b, &o, &err) != 0) fail_msg("%s", err.msg);
    const geartooth_contour *c = &o.contour[0];
    int corners = 0;
    for (size_t i = 0; i < c->n; ++i) {
      const geartooth_seg *s0 = &c->seg[i], *s1 = &c->seg[(i + 1) % c->n];
      double p0[2], t0[2], p1[2], t1[2];
      geartooth_seg_eval(s0, 1.0, p0, t0);
      geartooth_seg_eval(s1, 0.0, p1, t1);
      assert_true(p0[0] == p1[0] && p0[1] == p1[1]); /* shared end points */
      double ang = fabs(atan2(t0[0] * t1[1] - t0[1] * t1[0], t0[0] * t1[0] + t0[1] * t1[1]));
      if (ang > 1e-7) ++corners;
    }
    assert_int_equal(corners, 2 * zs[k]); /* only the tip corners */
    /* fillet radius at least the tool tip radius (a generated fillet is flatter) */
    assert_true(p.g[0].fillet_radius_min >= 0.38 * 2.5e-3 * (1 - 1e-3));
    geartooth_outline_free(&o);
  }
}

static double shoelace(const double *pts, long n) {
  double A = 0;
  for (long i = 0; i < n; ++i) {
    long j = (i + 1) % n;
    A += 0.5 * (pts[2 * i] * pts[2 * j + 1] - pts[2 * j] * pts[2 * i + 1]);
  }
  return A;
}

/* The exact area (closed forms and quadrature) against ever finer polylines,
 * and against the annulus a toothless body would have. */
static void outline_area(void **state) {
  (void)state;
  geartooth_pair p = make(2.5e-3, 36, 14, -0.2, 0.2, 0, &ISO53A);
  geartooth_body_params b = {20e-3, 6, 26e-3, 5e-3, 4e-3, 4e-3, GEARTOOTH_BODY_POCKETS, 5, 36 * DEG, 4e-3, 0, 0, -1, 0};
  geartooth_outline o;
  dogbox_error err;
  if (geartooth_outline_make(&p, 0, &b, &o, &err) != 0) fail_msg("%s", err.msg);
  assert_int_equal(o.n, 1 + 1 + 5);
  size_t cap = 4000000;
  double *pts = malloc(2 * cap * sizeof *pts), prev = HUGE_VAL;
  for (double tol = 1e-6; tol >= 1e-8; tol /= 10) {
    double A = 0;
    for (size_t k = 0; k < o.n; ++k) {
      long n = geartooth_contour_polyline(&o.contour[k], tol, pts, cap);
      assert_true(n > 0);
      double Ak = shoelace(pts, n);
      assert_true(o.contour[k].hole ? Ak < 0 : Ak > 0);
      A += Ak;
    }
    double e = fabs(A - o.area);
    assert_true(e < prev); /* converges on the exact value */
    prev = e;
  }
  assert_true(prev / o.area < 1e-7);
  /* the rim: teeth add roughly the tooth area; the area lies between the root and tip discs */
  double hole = M_PI * 0.01 * 0.01;
  assert_true(o.area < M_PI * pow(p.g[0].da / 2, 2) - hole);
  assert_true(o.area > M_PI * pow(p.g[0].df / 2, 2) - hole - 5 * 400e-6); /* pockets < 400 mm² each */
  assert_true(o.rim >= 4e-3 - 1e-12);
  free(pts);
  geartooth_outline_free(&o);
}

static void bad_inputs(void **state) {
  (void)state;
  geartooth_pair_params p = {2.5e-3, {4, 36}, {0, 0}, ISO53A, 0, {0, 0}};
  geartooth_pair out;
  dogbox_error err;
  geartooth_limits l = limits(2.5e-3);
  assert_int_equal(geartooth_pair_make(&p, &l, &out, &err), DOGBOX_BAD_INPUT);
  assert_non_null(strstr(err.msg, "at least 5"));
  p.z[0] = 14, p.m = -1e-3;
  assert_int_equal(geartooth_pair_make(&p, &l, &out, &err), DOGBOX_BAD_INPUT);
  assert_non_null(strstr(err.msg, "module must be > 0"));
  p.m = 2.5e-3, p.a = 50e-3; /* base circles (a_d cos α = 58.7 mm) overlap */
  assert_int_equal(geartooth_pair_make(&p, &l, &out, &err), DOGBOX_BAD_INPUT);
  assert_non_null(strstr(err.msg, "too small"));
  /* just above the base-circle limit the pair still exists (tip shortening
   * keeps the clearance), but with x1 + x2 = −0.93 it fails its checks */
  p.a = 59.0e-3;
  assert_int_equal(geartooth_pair_make(&p, &l, &out, &err), 0);
  assert_false(out.all_pass);
  assert_false(out.checks[GEARTOOTH_CHECK_UNDERCUT].pass);
  /* a rack whose tip radius does not fit its tooth */
  p.a = 0, p.rack.rho_f = 0.6;
  assert_int_equal(geartooth_pair_make(&p, &l, &out, &err), DOGBOX_BAD_INPUT);
  assert_non_null(strstr(err.msg, "rho_fP* is too large"));
  p.rack = ISO53A;
  /* an undercut pinion has no outline */
  geartooth_pair q = make(2.5e-3, 10, 36, 0.0, 0, 0, &ISO53A);
  geartooth_outline o;
  geartooth_body_params b = {8e-3, 0, 0, 0, 2e-3, 4e-3, GEARTOOTH_BODY_NONE, 0, 0, 4e-3, 0, 0, 0, 0};
  assert_int_equal(geartooth_outline_make(&q, 0, &b, &o, &err), DOGBOX_BAD_INPUT);
  assert_non_null(strstr(err.msg, "undercut"));
  /* a pointed tip */
  q = make(2.5e-3, 10, 36, 0.9, 0, 0, &ISO53A);
  assert_false(q.checks[GEARTOOTH_CHECK_TIP_THICKNESS].pass);
  /* pockets that do not fit under a small gear */
  q = make(2.5e-3, 14, 36, 0.2, -0.2, 0, &ISO53A);
  geartooth_body_params bp = {20e-3, 0, 0, 0, 4e-3, 4e-3, GEARTOOTH_BODY_POCKETS, 5, 36 * DEG, 4e-3, 0, 0, -1, 0};
  assert_int_equal(geartooth_outline_make(&q, 0, &bp, &o, &err), DOGBOX_BAD_INPUT);
  assert_non_null(strstr(err.msg, "do not fit"));
  /* a bore larger than the root circle */
  bp.feature = GEARTOOTH_BODY_NONE, bp.bore_diameter = 40e-3;
  assert_int_equal(geartooth_outline_make(&q, 0, &bp, &o, &err), DOGBOX_BAD_INPUT);
  assert_non_null(strstr(err.msg, "does not fit inside the root circle"));
}

/* The back-cut section (geartooth_feature_section): for a dog whose flank
 * facing +φ drives and for a pocket whose wall facing −φ does, the marked
 * drive line moves out parallel to itself by exactly the widening, the
 * other flank's line stays where it was, the contour stays closed, and the
 * area grows by the widening times the flank length to first order. A
 * widening that reaches the next feature is refused. */
static void backcut_section(void **state) {
  (void)state;
  dogbox_error err;
  geartooth_pair q = make(2.5e-3, 30, 36, 0.0, 0, 0, &ISO53A);
  const struct {
    geartooth_feature f;
    int side;
  } rows[] = {{GEARTOOTH_BODY_DOGS, 1}, {GEARTOOTH_BODY_DOGS, -1}, {GEARTOOTH_BODY_POCKETS, -1},
              {GEARTOOTH_BODY_POCKETS, 1}};
  for (size_t r = 0; r < sizeof rows / sizeof *rows; ++r) {
    geartooth_body_params b = {20e-3, 0, 0, 0, 4e-3, 4e-3, rows[r].f, 5, 36 * DEG, 4e-3, 0, 0,
                               rows[r].side, 0};
    geartooth_outline o;
    if (geartooth_outline_make(&q, 0, &b, &o, &err)) fail_msg("%s", err.msg);
    assert_int_equal(geartooth_outline_drive_facing(&o), rows[r].side);
    const geartooth_contour *c = &o.contour[2]; /* after TEETH and BORE */
    assert_true(c->feature && c->drive != 0);
    const double d = 0.7e-3;
    geartooth_contour f;
    if (geartooth_feature_section(c, d, &f, &err)) fail_msg("%s", err.msg);
    assert_int_equal(f.n, c->n);
    int drives = 0;
    for (size_t i = 0; i < c->n; ++i) {
      const geartooth_seg *a = &c->seg[i], *g = &f.seg[i];
      const geartooth_seg *next = &f.seg[(i + 1) % f.n];
      assert_true(hypot(g->p1[0] - next->p0[0], g->p1[1] - next->p0[1]) < 1e-15); /* closed */
      assert_int_equal(a->kind, g->kind);
      if (a->kind != GEARTOOTH_SEG_LINE) continue;
      double ux = a->p1[0] - a->p0[0], uy = a->p1[1] - a->p0[1], L = hypot(ux, uy);
      /* signed distance of the new line's ends from the old line */
      double e0 = ((g->p0[0] - a->p0[0]) * uy - (g->p0[1] - a->p0[1]) * ux) / L;
      double e1 = ((g->p1[0] - a->p0[0]) * uy - (g->p1[1] - a->p0[1]) * ux) / L;
      if (a->drive) {
        ++drives;
        assert_true(fabs(fabs(e0) - d) < 1e-15 && fabs(e1 - e0) < 1e-15);
      } else {
        assert_true(fabs(e0) < 1e-15 && fabs(e1) < 1e-15);
      }
    }
    assert_int_equal(drives, 1);
    /* the area grows by the strip the side sweeps between the band's arcs,
     * d (r_out − r_in) to first order (the corners move with the line) */
    double L = c->r_out - c->r_in;
    double dA = fabs(geartooth_contour_area(&f)) - fabs(geartooth_contour_area(c));
    if (!(fabs(dA - d * L) < 0.01 * d * L))
      fail_msg("row %zu: area +%.6g mm², d (r_out - r_in) %.6g mm²", r, dA * 1e6, d * L * 1e6);
    /* the volume of a prism when nothing is cut, more when it is */
    double A0 = geartooth_contour_area(c), h = 5e-3;
    assert_true(fabs(geartooth_feature_volume(c, h, 0) - A0 * h) < 1e-18);
    assert_true(fabs(geartooth_feature_volume(c, h, tan(6 * DEG))) > fabs(A0) * h);
    free(f.seg);
    /* a widening that reaches the next one */
    assert_int_equal(geartooth_feature_section(c, 30e-3, &f, &err), DOGBOX_BAD_INPUT);
    assert_non_null(strstr(err.msg, "gear_body.dog_backcut_deg"));
    geartooth_outline_free(&o);
  }
}

/* Free module (eq. 211–212): the module fills the given centre distance. */
static void free_module(void **state) {
  (void)state;
  geartooth_pair p;
  dogbox_error err;
  geartooth_limits l = limits(2.5e-3);
  assert_int_equal(geartooth_free_module(62.5e-3, 19, 32, 0.15, &ISO53A, &l, &p, &err), 0);
  assert_true(fabs(p.p.m - 2 * 62.5e-3 / 51) < 1e-18);
  assert_true(fabs(p.g[1].x + 0.15) < 1e-16);
  assert_true(fabs(p.a - 62.5e-3) < 1e-15);
  assert_true(fabs(p.alpha_wt - 20 * DEG) < 1e-12);
  assert_true(p.k == 0.0);
}

/* The §7.3 procedure: a fixed x1 that undercuts moves the pressure angle; a
 * tip without room is cut down; when nothing helps the checks say so. */
static void free_module_design_procedure(void **state) {
  (void)state;
  geartooth_limits l = limits(2.5e-3);
  geartooth_design_room room = {{0, 0}, 17.5 * DEG, 25 * DEG};
  geartooth_pair p;
  dogbox_error err;
  char ch[400];
  /* x1 = 0 on 14 teeth undercuts at 20° */
  assert_int_equal(geartooth_free_module_design(62.5e-3, 14, 36, 0.0, &ISO53A, &l, &room, &p, ch, sizeof ch, &err), 0);
  assert_true(p.all_pass);
  assert_true(p.p.rack.alpha > 20 * DEG);
  assert_non_null(strstr(ch, "pressure angle 20.0°"));
  /* one step less would undercut: the procedure took the nearest α that works */
  geartooth_rack rk = p.p.rack;
  rk.alpha -= 0.5 * DEG;
  double xmin = rk.hf - fmin(rk.rho_f, 0.98 * (M_PI / 4 - rk.hf * tan(rk.alpha)) / tan(M_PI / 4 - rk.alpha / 2)) *
                            (1 - sin(rk.alpha)) - 7 * pow(sin(rk.alpha), 2);
  assert_true(xmin > 0.0);
  /* auto x1 at 20° passes as it is: nothing changed */
  assert_int_equal(geartooth_free_module_design(62.5e-3, 14, 36, NAN, &ISO53A, &l, &room, &p, ch, sizeof ch, &err), 0);
  assert_true(p.all_pass && p.p.rack.alpha == 20 * DEG && ch[0] == 0);
  /* room for the wheel's tip: cut to exactly da_max */
  room.da_max[1] = 92e-3;
  assert_int_equal(geartooth_free_module_design(62.5e-3, 14, 36, NAN, &ISO53A, &l, &room, &p, ch, sizeof ch, &err), 0);
  assert_true(fabs(p.g[1].da - 92e-3) < 1e-15);
  assert_non_null(strstr(ch, "tip of gear 2 cut to d_a 92.000 mm"));
  assert_true(p.eps_alpha < 1.55);
  /* nothing in range helps x1 = −0.5 on 14 teeth: the 20° pair comes back failing */
  geartooth_design_room narrow = {{0, 0}, 19 * DEG, 21 * DEG};
  assert_int_equal(geartooth_free_module_design(62.5e-3, 14, 36, -0.5, &ISO53A, &l, &narrow, &p, ch, sizeof ch, &err), 0);
  assert_false(p.all_pass);
  assert_true(p.p.rack.alpha == 20 * DEG);
  assert_non_null(strstr(ch, "no pressure angle"));
}


/* ------------------------------------------------ tolerances, inspection
 * KISSsoft 03/2017 reports of the NREL 5 MW gearbox (gfsReboucas/Drivetrain
 * at commit 2a41bf1c, @NREL_5MW/stage_01.rtf .. stage_03.rtf, section 6
 * "Measurements for tooth thickness" and 7 "Gear accuracy"); the profile
 * shifts to all their digits from the projects beside them (stage_0N.Z01x,
 * ZR[i].x.nul), as the reports print four. Stage 1 and 2 are the spur
 * sun-planet meshes, stage 3 the helical parallel stage (β 10°). Every value
 * is checked to its printed digit: |got − printed| <= half a unit of the
 * last digit. */

static void printed(const char *what, int stage, int gear, double got, double value,
                    int decimals) {
  double half = 0.5 * pow(10.0, -decimals);
  if (!(fabs(got - value) <= half * (1 + 1e-9)))
    fail_msg("stage %d gear %d %s: got %.*f, KISSsoft prints %.*f", stage, gear, what,
             decimals + 3, got, decimals, value);
}

typedef struct {
  int stage, gear;
  double m_n, beta_deg;
  int z;
  double x, d_mm, b_mm;
  const char *din;                 /* the report's tooth thickness deviation */
  double A_e, A_i;                 /* mm, printed */
  int k;
  double W, We, Wi;                /* mm */
  double DM_theory, DM;            /* mm: theoretical and effective ball */
  double M, Me, Mi;                /* mm */
  double fpt, Fa, Fb, Fp, ffa, fHa, fHb; /* µm */
} kiss_gear;

static const kiss_gear KISS[] = {
    {1, 1, 45, 0, 19, 0.617, 855.0, 491, "cd25", -0.175, -0.255, 3, 363.082, 362.917, 362.842,
     94.950, 95, 1050.690, 1050.390, 1050.253, 33, 42, 30, 81, 33, 27, 21},
    {1, 2, 45, 0, 17, 0.8021342559, 765.0, 491, "cd25", -0.175, -0.255, 3, 367.520, 367.356,
     367.281, 106.193, 110, 1008.755, 1008.484, 1008.360, 33, 42, 30, 81, 33, 27, 21},
    {2, 1, 21, 0, 18, 0.389, 378.0, 550, "cd25", -0.130, -0.190, 3, 165.869, 165.747, 165.690,
     41.072, 45, 466.306, 466.079, 465.974, 18, 27, 29, 54, 21, 17, 21},
    {2, 2, 21, 0, 36, 0.5038693136, 756.0, 550, "cd25", -0.175, -0.255, 5, 296.803, 296.638,
     296.563, 38.726, 40, 836.492, 836.128, 835.961, 19, 30, 30, 67, 23, 19, 21},
    {3, 1, 14, 10, 24, 0.48, 341.183, 360, "cd25", -0.130, -0.190, 4, 154.167, 154.045, 153.989,
     NAN, 28, 397.284, 397.035, 396.921, 14, 23, 25, 50, 18, 15, 18},
    {3, 2, 14, 10, 95, 0.6690873067, 1350.517, 360, "cd25", -0.240, -0.340, 13, 542.490, 542.264,
     542.171, NAN, 25, 1404.574, 1403.997, 1403.756, 17, 28, 27, 78, 22, 18, 19},
};

static void din3967_allowances(void **state) {
  (void)state;
  dogbox_error err;
  for (size_t c = 0; c < sizeof KISS / sizeof *KISS; ++c) {
    const kiss_gear *g = &KISS[c];
    int k = geartooth_din3967_parse(g->din);
    assert_true(k >= 0);
    assert_string_equal(geartooth_din3967_name(k), g->din);
    double up, lo;
    assert_int_equal(geartooth_din3967(k, g->d_mm * 1e-3, &up, &lo, &err), DOGBOX_OK);
    printed("A_sne", g->stage, g->gear, up * 1e3, g->A_e, 3);
    printed("A_sni", g->stage, g->gear, lo * 1e3, g->A_i, 3);
  }
  /* the ring gears of stages 1 and 2 (d 2520 and 1953 mm), also cd25 */
  double up, lo;
  int cd25 = geartooth_din3967_parse("25cd");
  assert_int_equal(cd25, geartooth_din3967_parse("cd25"));
  assert_int_equal(geartooth_din3967(cd25, 2.520, &up, &lo, &err), DOGBOX_OK);
  printed("A_sne (ring)", 1, 3, up * 1e3, -0.430, 3);
  printed("A_sni (ring)", 1, 3, lo * 1e3, -0.590, 3);
  assert_int_equal(geartooth_din3967(cd25, 1.953, &up, &lo, &err), DOGBOX_OK);
  printed("A_sne (ring)", 2, 3, up * 1e3, -0.320, 3);
  printed("A_sni (ring)", 2, 3, lo * 1e3, -0.450, 3);
  /* DIN 3967 3.4's own example: 27cd at d = 100 mm is −70 / −170 µm */
  assert_int_equal(geartooth_din3967(geartooth_din3967_parse("27cd"), 0.1, &up, &lo, &err), 0);
  assert_true(fabs(up + 70e-6) < 1e-12 && fabs(lo + 170e-6) < 1e-12);
  /* a diameter on a range limit belongs to the lower range (50 mm: cd −54) */
  assert_int_equal(geartooth_din3967(cd25, 0.050, &up, &lo, &err), 0);
  assert_true(fabs(up + 54e-6) < 1e-12 && fabs(lo + 84e-6) < 1e-12);
  /* refusals */
  assert_int_equal(geartooth_din3967_parse("cd31"), -1);
  assert_int_equal(geartooth_din3967_parse("k25"), -1);
  assert_int_equal(geartooth_din3967_parse("cd2"), -1);
  assert_int_equal(geartooth_din3967(cd25, 11.0, &up, &lo, &err), DOGBOX_BAD_INPUT);
  assert_int_equal(geartooth_din3967(GEARTOOTH_DIN3967_N, 0.1, &up, &lo, &err), DOGBOX_BAD_INPUT);
}

static void span_and_balls_against_kisssoft(void **state) {
  (void)state;
  for (size_t c = 0; c < sizeof KISS / sizeof *KISS; ++c) {
    const kiss_gear *g = &KISS[c];
    geartooth_measure_gear mg = {g->m_n * 1e-3, 20 * DEG, g->beta_deg * DEG, g->z, g->x};
    int k = geartooth_span_teeth(&mg);
    if (k != g->k) fail_msg("stage %d gear %d: k = %d, KISSsoft %d", g->stage, g->gear, k, g->k);
    printed("W_k", g->stage, g->gear, geartooth_span(&mg, k, 0) * 1e3, g->W, 3);
    printed("W_k.e", g->stage, g->gear, geartooth_span(&mg, k, g->A_e * 1e-3) * 1e3, g->We, 3);
    printed("W_k.i", g->stage, g->gear, geartooth_span(&mg, k, g->A_i * 1e-3) * 1e3, g->Wi, 3);
    if (!isnan(g->DM_theory)) /* spur: the ball touching on d + 2 x m */
      printed("D_M theoretical", g->stage, g->gear, geartooth_ball_diameter(&mg) * 1e3,
              g->DM_theory, 3);
    double D = g->DM * 1e-3, dc;
    printed("M_dK", g->stage, g->gear, geartooth_over_balls(&mg, D, 0, &dc) * 1e3, g->M, 3);
    printed("M_dK.e", g->stage, g->gear, geartooth_over_balls(&mg, D, g->A_e * 1e-3, NULL) * 1e3,
            g->Me, 3);
    printed("M_dK.i", g->stage, g->gear, geartooth_over_balls(&mg, D, g->A_i * 1e-3, NULL) * 1e3,
            g->Mi, 3);
    /* the theoretical ball touches where it was made to touch */
    if (!isnan(g->DM_theory)) {
      double dy = (g->z * g->m_n + 2 * g->x * g->m_n) * 1e-3, dct;
      geartooth_over_balls(&mg, geartooth_ball_diameter(&mg), 0, &dct);
      assert_true(fabs(dct - dy) < 1e-9 * dy);
    }
  }
}

static void iso1328_against_kisssoft(void **state) {
  (void)state;
  for (size_t c = 0; c < sizeof KISS / sizeof *KISS; ++c) {
    const kiss_gear *g = &KISS[c];
    geartooth_iso1328_tolerances t;
    geartooth_iso1328(g->d_mm * 1e-3, g->m_n * 1e-3, g->b_mm * 1e-3, 6, &t);
    printed("f_pt", g->stage, g->gear, t.f_pt * 1e6, g->fpt, 0);
    printed("F_alpha", g->stage, g->gear, t.F_alpha * 1e6, g->Fa, 0);
    printed("F_beta", g->stage, g->gear, t.F_beta * 1e6, g->Fb, 0);
    printed("F_p", g->stage, g->gear, t.F_p * 1e6, g->Fp, 0);
    printed("f_falpha", g->stage, g->gear, t.f_falpha * 1e6, g->ffa, 0);
    printed("f_Halpha", g->stage, g->gear, t.f_Halpha * 1e6, g->fHa, 0);
    printed("f_Hbeta", g->stage, g->gear, t.f_Hbeta * 1e6, g->fHb, 0);
  }
}

/* Backlash from the allowances and the centre-distance allowance, by hand
 * (the formula with the numbers) and against the three printed meshes. */
static void backlash_from_allowances(void **state) {
  (void)state;
  const struct {
    int stage;
    double m, beta, a; /* mm, deg, mm (the projects' ZP[0].a) */
    int z1, z2;
    double A[2][2], Aa;  /* mm: [gear][upper, lower]; ± Aa (ISO 286 js) */
    double jt[2], jn[2]; /* printed: most, least */
  } M[] = {
      {1, 45, 0, 863, 19, 17, {{-0.175, -0.255}, {-0.175, -0.255}}, 0.045, {0.591, 0.325}, {0.556, 0.305}},
      {2, 21, 0, 584, 18, 36, {{-0.130, -0.190}, {-0.175, -0.255}}, 0.035, {0.490, 0.283}, {0.460, 0.266}},
      {3, 14, 10, 861, 24, 95, {{-0.130, -0.190}, {-0.240, -0.340}}, 0.028, {0.571, 0.359}, {0.529, 0.332}},
  };
  for (size_t c = 0; c < sizeof M / sizeof *M; ++c) {
    double an = 20 * DEG, b = M[c].beta * DEG, at = atan(tan(an) / cos(b));
    double ad = M[c].m / cos(b) * (M[c].z1 + M[c].z2) / 2, awt = acos(ad * cos(at) / M[c].a);
    double A[2][2], Aa[2] = {M[c].Aa * 1e-3, -M[c].Aa * 1e-3};
    for (int i = 0; i < 2; ++i)
      for (int j = 0; j < 2; ++j) A[i][j] = M[c].A[i][j] * 1e-3;
    geartooth_backlash bl;
    geartooth_backlash_of(an, b, at, awt, A, Aa, &bl);
    printed("j_t max", M[c].stage, 0, bl.jt[1] * 1e3, M[c].jt[0], 3);
    printed("j_t min", M[c].stage, 0, bl.jt[0] * 1e3, M[c].jt[1], 3);
    printed("j_n max", M[c].stage, 0, bl.jn[1] * 1e3, M[c].jn[0], 3);
    printed("j_n min", M[c].stage, 0, bl.jn[0] * 1e3, M[c].jn[1], 3);
  }
  /* by hand, the default car's stock pair: m 2.5, 14:36, a = 62.5 (α_wt = 20°),
   * cd25 on both (d 35 and 90 mm: −54/−84 and −70/−110 µm), ±15 µm: the least
   * backlash is the thickest teeth at the shortest distance */
  geartooth_pair p = make(2.5e-3, 14, 36, 0.25, -0.25, 0, &ISO53A);
  double A[2][2] = {{-54e-6, -84e-6}, {-70e-6, -110e-6}}, Aa[2] = {15e-6, -15e-6};
  geartooth_backlash bl;
  geartooth_pair_backlash(&p, A, Aa, &bl);
  double t20 = tan(20 * DEG);
  assert_true(fabs(bl.jt[0] - (124e-6 - 2 * 15e-6 * t20)) < 1e-12);
  assert_true(fabs(bl.jt[1] - (194e-6 + 2 * 15e-6 * t20)) < 1e-12);
  assert_true(fabs(bl.jn[0] - bl.jt[0] * cos(20 * DEG)) < 1e-15);
}

/* The cut tooth: thinner by |A_sn| on the reference circle, generated deeper
 * (x_E), the tip kept; its W_k and M_dK are the nominal ones with the
 * allowance. */
static void thinned_tooth(void **state) {
  (void)state;
  geartooth_pair p = make(2.5e-3, 14, 36, 0.25, -0.25, 0, &ISO53A), c;
  double A[2] = {-69e-6, -90e-6};
  dogbox_error err;
  assert_int_equal(geartooth_pair_thinned(&p, A, &c, &err), DOGBOX_OK);
  for (int i = 0; i < 2; ++i) {
    assert_true(fabs(c.g[i].s - (p.g[i].s + A[i])) < 1e-12);
    assert_true(fabs(c.g[i].da - p.g[i].da) < 1e-15);
    assert_true(c.g[i].df < p.g[i].df);
    assert_true(fabs((p.g[i].df - c.g[i].df) - (-A[i]) / tan(20 * DEG)) < 1e-12);
    /* the space width of the cut gear is the nominal space + |A_sn| */
    geartooth_measure_gear nm = geartooth_measure_of(&p, i), cm = geartooth_measure_of(&c, i);
    int k = geartooth_span_teeth(&nm);
    assert_true(fabs(geartooth_span(&cm, k, 0) - geartooth_span(&nm, k, A[i])) < 1e-12);
    double D = geartooth_ball_diameter(&nm);
    assert_true(fabs(geartooth_over_balls(&cm, D, 0, NULL) - geartooth_over_balls(&nm, D, A[i], NULL)) <
                1e-12);
  }
  double bad[2] = {10e-6, 0};
  assert_int_equal(geartooth_pair_thinned(&p, bad, &c, &err), DOGBOX_BAD_INPUT);
}

int main(void) {
  dogbox_ctx_init(NULL); /* turns GSL's abort handler off */
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(inv_and_its_inverse),
      cmocka_unit_test(iso21771_basics),
      cmocka_unit_test(profile_shift_sum_and_centre_distance),
      cmocka_unit_test(undercut_limit),
      cmocka_unit_test(fillet_joins_root_and_flank),
      cmocka_unit_test(outline_area),
      cmocka_unit_test(backcut_section),
      cmocka_unit_test(bad_inputs),
      cmocka_unit_test(free_module),
      cmocka_unit_test(free_module_design_procedure),
      cmocka_unit_test(din3967_allowances),
      cmocka_unit_test(span_and_balls_against_kisssoft),
      cmocka_unit_test(iso1328_against_kisssoft),
      cmocka_unit_test(backlash_from_allowances),
      cmocka_unit_test(thinned_tooth),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
