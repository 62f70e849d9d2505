/* test_tyre.c — the Magic Formula tyre of thesis §2.3.4 (eq. 72–94) with
 * Table 7 coefficients and λ = 0.75 (§5.1): pure-slip peaks equal F_z·D
 * (eq. 91, 92), combined slip inside the pure-slip envelope, the slopes at
 * zero slip are K_x and K_y (eq. 85, 90), λ scales the peaks, and the slip
 * search inverts the force.
 * SPDX-License-Identifier: GPL-3.0-or-later */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>

#include "car_fixture.h"
#include "internal.h" /* sim_mf, sim_mf_fx, sim_mf_fx_eval, sim_mf_fx_dk */
#include "sim.h"

static const double LOADS[] = {150, 400, 780, 1100, 1500}; /* N: around F_z0 = 780 */

/* D from Table 7 written out here, independently of tyre.c */
static double Dx(const sim_tyre_params *t, double Fz) {
  return t->lambda_x * (2.626 - 0.3063 * (Fz - 780) / 780);
}
static double Dy(const sim_tyre_params *t, double Fz) {
  return t->lambda_y * (2.472 - 0.5544 * (Fz - 780) / 780);
}

static double fx(const sim_tyre_params *t, double Fz, double K, double a) {
  double x, y;
  sim_tyre_forces(t, Fz, K, a, &x, &y);
  return x;
}
static double fy(const sim_tyre_params *t, double Fz, double K, double a) {
  double x, y;
  sim_tyre_forces(t, Fz, K, a, &x, &y);
  return y;
}

/* maximum of f on [lo, hi]: fine grid, then golden section */
static double peak(double (*f)(const sim_tyre_params *, double, double), const sim_tyre_params *t,
                   double Fz, double lo, double hi) {
  int N = 4000;
  double bx = lo, bv = -HUGE_VAL;
  for (int k = 0; k <= N; ++k) {
    double x = lo + (hi - lo) * k / N, v = f(t, Fz, x);
    if (v > bv) bv = v, bx = x;
  }
  double h = (hi - lo) / N, a = fmax(lo, bx - h), b = fmin(hi, bx + h);
  for (int it = 0; it < 100; ++it) {
    double x1 = b - 0.618034 * (b - a), x2 = a + 0.618034 * (b - a);
    if (f(t, Fz, x1) > f(t, Fz, x2)) b = x2;
    else a = x1;
  }
  return f(t, Fz, 0.5 * (a + b));
}
static double fx_pure(const sim_tyre_params *t, double Fz, double K) { return fx(t, Fz, K, 0); }
static double fx_brake(const sim_tyre_params *t, double Fz, double K) { return -fx(t, Fz, -K, 0); }
static double fy_pure(const sim_tyre_params *t, double Fz, double a) { return fy(t, Fz, 0, a); }

/* eq. (91), (92): the fit was made so that the pure-slip peak is F_z·D */
static void pure_slip_peaks_are_Fz_D(void **state) {
  (void)state;
  sim_vehicle_params v = fixture_vehicle();
  for (size_t k = 0; k < sizeof LOADS / sizeof LOADS[0]; ++k) {
    double Fz = LOADS[k];
    double px = peak(fx_pure, &v.tyre, Fz, 0.0, 1.0);
    double pb = peak(fx_brake, &v.tyre, Fz, 0.0, 0.9);
    double py = peak(fy_pure, &v.tyre, Fz, 0.0, 1.3);
    assert_float_equal(px / (Fz * Dx(&v.tyre, Fz)), 1.0, 1e-9);
    assert_float_equal(pb / (Fz * Dx(&v.tyre, Fz)), 1.0, 1e-9);
    assert_float_equal(py / (Fz * Dy(&v.tyre, Fz)), 1.0, 1e-9);
    /* Φ of eq. (93), (94) is the same D */
    assert_float_equal(sim_tyre_friction_x(&v.tyre, Fz), Dx(&v.tyre, Fz), 1e-12);
    assert_float_equal(sim_tyre_friction_y(&v.tyre, Fz), Dy(&v.tyre, Fz), 1e-12);
  }
}

/* similarity method: every combined state lies inside the ellipse spanned by
 * the pure-slip peaks, and each component below its own pure-slip peak */
static void combined_slip_inside_pure_envelope(void **state) {
  (void)state;
  sim_vehicle_params v = fixture_vehicle();
  for (size_t k = 0; k < sizeof LOADS / sizeof LOADS[0]; ++k) {
    double Fz = LOADS[k], X = Fz * Dx(&v.tyre, Fz), Y = Fz * Dy(&v.tyre, Fz);
    int inside_strictly = 0;
    for (double K = -0.9; K <= 1.0; K += 0.01)
      for (double a = -1.2; a <= 1.2; a += 0.01) {
        double x, y;
        sim_tyre_forces(&v.tyre, Fz, K, a, &x, &y);
        assert_true(fabs(x) <= X * (1 + 1e-12));
        assert_true(fabs(y) <= Y * (1 + 1e-12));
        double e = (x / X) * (x / X) + (y / Y) * (y / Y);
        assert_true(e <= 1 + 1e-12);
        /* with both slips present, the longitudinal force is below its
         * pure-slip value at the same K (the lateral slip takes a share) */
        if (fabs(K) > 0.02 && fabs(a) > 0.02) {
          double xp = fx(&v.tyre, Fz, K, 0.0);
          assert_true(fabs(x) < fabs(xp) + 1e-9);
          inside_strictly += fabs(x) < fabs(xp) * 0.999;
        }
      }
    assert_true(inside_strictly > 1000);
  }
}

/* eq. (85), (90): slopes at zero slip */
static void slopes_at_zero_are_Kx_Ky(void **state) {
  (void)state;
  sim_vehicle_params v = fixture_vehicle();
  for (size_t k = 0; k < sizeof LOADS / sizeof LOADS[0]; ++k) {
    double Fz = LOADS[k], h = 1e-7;
    double Kx = 47 * Fz * exp(-0.4 * (Fz - 780) / 780);
    double Ky = 45 * 780 * sin(2 * atan(Fz / (1.5 * 780)));
    assert_float_equal(fx(&v.tyre, Fz, h, 0) / h / Kx, 1.0, 1e-5);
    assert_float_equal(fy(&v.tyre, Fz, 0, h) / h / Ky, 1.0, 1e-5);
    assert_float_equal(sim_tyre_slip_stiffness(&v.tyre, Fz), Kx, 1e-9 * Kx);
    assert_float_equal(sim_tyre_cornering_stiffness(&v.tyre, Fz), Ky, 1e-9 * Ky);
  }
}

/* λ scales the peak and leaves the slope (eq. 82, 84, 87, 89) */
static void friction_scaling(void **state) {
  (void)state;
  sim_vehicle_params v = fixture_vehicle(), w = v;
  w.tyre.lambda_x = w.tyre.lambda_y = 2.0 / 3.0; /* §5.1: well-paved road */
  double Fz = 780;
  double r = peak(fy_pure, &w.tyre, Fz, 0, 1.3) / peak(fy_pure, &v.tyre, Fz, 0, 1.3);
  assert_float_equal(r, (2.0 / 3.0) / 0.75, 1e-9);
  assert_float_equal(fy(&w.tyre, Fz, 0, 1e-7) / fy(&v.tyre, Fz, 0, 1e-7), 1.0, 1e-6);
}

static void lifted_wheel_has_no_force(void **state) {
  (void)state;
  sim_vehicle_params v = fixture_vehicle();
  double x = 1, y = 1;
  sim_tyre_forces(&v.tyre, 0.0, 0.1, 0.1, &x, &y);
  assert_true(x == 0.0 && y == 0.0);
  sim_tyre_forces(&v.tyre, -10.0, 0.1, 0.1, &x, &y);
  assert_true(x == 0.0 && y == 0.0);
}

/* the slip search inverts eq. (79) at a given slip angle, and reports a
 * force beyond the peak as saturated */
static void slip_for_force_inverts(void **state) {
  (void)state;
  sim_vehicle_params v = fixture_vehicle();
  const double Fz = 900, alphas[] = {0, 0.02, -0.05, 0.1};
  for (size_t j = 0; j < 4; ++j)
    for (double share = -0.95; share <= 0.95; share += 0.1) {
      double a = alphas[j];
      double top = peak(share > 0 ? fx_pure : fx_brake, &v.tyre, Fz, 0, 0.9);
      /* at a slip angle the reachable force is smaller: aim inside it */
      double target = share * top * (a == 0 ? 1.0 : 0.6);
      int sat;
      double K = sim_tyre_slip_for_force(&v.tyre, Fz, a, target, 0.0, &sat);
      assert_int_equal(sat, 0);
      assert_true(fabs(fx(&v.tyre, Fz, K, a) - target) <= 3e-3 * fabs(target) + 0.5);
    }
  int sat;
  double Kp = sim_tyre_slip_for_force(&v.tyre, Fz, 0.0, 10 * Fz, 0.0, &sat);
  assert_int_equal(sat, 1);
  assert_float_equal(fx(&v.tyre, Fz, Kp, 0) / (Fz * Dx(&v.tyre, Fz)), 1.0, 1e-6);
}

/* The analytic slope ∂F_x/∂K of sim_mf_fx_dk (the lap step's Newton solves)
 * against a central difference of sim_mf_fx (step 1e-6: truncation error
 * ~1e-12 of the slope scale, rounding ~1e-10 N / 1e-6), over drive and brake
 * slip, slip angles of either sign, loads around F_z0, on the Table 7 tyre
 * (C_x = 1.5, the square-root path) and on one with C_x = 1.65, E_x = 0 (the
 * general path); and the force of sim_mf_fx_eval is sim_mf_fx's bit for bit. */
static void fx_slope_is_the_derivative(void **state) {
  (void)state;
  sim_vehicle_params v = fixture_vehicle();
  sim_tyre_params tyres[2] = {v.tyre, v.tyre};
  tyres[1].pCx1 = 1.65, tyres[1].pEx1 = 0.0;
  const double Ks[] = {-0.6, -0.2, -0.05, -0.004, 0.003, 0.04, 0.12, 0.3, 0.9};
  const double tas[] = {0.0, 0.01, -0.03, 0.12};
  int n = 0;
  for (int j = 0; j < 2; ++j)
    for (size_t l = 0; l < sizeof LOADS / sizeof LOADS[0]; ++l) {
      sim_mf c;
      sim_mf_init(&tyres[j], LOADS[l], &c);
      for (size_t a = 0; a < sizeof tas / sizeof tas[0]; ++a)
        for (size_t k = 0; k < sizeof Ks / sizeof Ks[0]; ++k) {
          double K = Ks[k], ta = tas[a], h = 1e-6;
          sim_mf_fx_point p;
          double F = sim_mf_fx_eval(&c, K, ta, &p);
          assert_true(F == sim_mf_fx(&c, K, ta)); /* bit for bit */
          double d = sim_mf_fx_dk(&c, &p);
          double fd = (sim_mf_fx(&c, K + h, ta) - sim_mf_fx(&c, K - h, ta)) / (2 * h);
          assert_true(fabs(d - fd) <= 1e-6 * fabs(fd) + 1e-3);
          ++n;
        }
    }
  assert_int_equal(n, 2 * 5 * 4 * 9);
  /* no load: no force at any slip, so no slope */
  sim_mf c0;
  sim_mf_init(&v.tyre, 0.0, &c0);
  sim_mf_fx_point p0;
  assert_true(sim_mf_fx_eval(&c0, 0.1, 0.02, &p0) == 0.0 && sim_mf_fx_dk(&c0, &p0) == 0.0);
}

/* The lap step's closed forms against the equations they replace (issue 17):
 * sin(1.5 arctan u) as u (q + 2)/(q r) against libm's sin and atan, within
 * 8 ulps of the shape's scale over u in [0, 1e4]; B_x and B_y (eq. 84, 89)
 * with F_z cancelled against K_x/(C_x D_x F_z) and K_y/(C_y D_y F_z) from
 * the written-out K_x, K_y of eq. (85), (90), within 1e-14 relative; and the
 * free-rolling F_y (K = 0) bit for bit the general combined-slip path's
 * (sim_mf_forces), at slip angles of either sign and none. */
static void closed_forms_match_the_equations(void **state) {
  (void)state;
  double worst = 0;
  for (int i = 0; i <= 20000; ++i) {
    double u = i < 10000 ? 1e-4 * i : pow(10.0, 4.0 * (i - 10000) / 10000.0);
    double S = sim_mf_sin_three_halves_atan(u), ref = sin(1.5 * atan(u));
    worst = fmax(worst, fabs(S - ref));
  }
  assert_true(worst <= 8 * 0x1p-53); /* |S| <= 1 */
  sim_vehicle_params v = fixture_vehicle();
  const double tas[] = {0.0, 1e-9, 0.01, -0.03, 0.12, -0.4};
  for (size_t l = 0; l < sizeof LOADS / sizeof LOADS[0]; ++l) {
    double Fz = LOADS[l];
    sim_mf c;
    sim_mf_init(&v.tyre, Fz, &c);
    double Kx = 47 * Fz * exp(-0.4 * (Fz - 780) / 780);
    double Ky = 45 * 780 * sin(2 * atan(Fz / (1.5 * 780)));
    assert_float_equal(c.Bx, Kx / (1.5 * Dx(&v.tyre, Fz) * Fz), 1e-14 * c.Bx);
    assert_float_equal(c.By, Ky / (1.4 * Dy(&v.tyre, Fz) * Fz), 1e-14 * c.By);
    for (size_t a = 0; a < sizeof tas / sizeof tas[0]; ++a) {
      double x, y;
      sim_mf_forces(&c, 0.0, tas[a], &x, &y);
      assert_true(sim_mf_fy(&c, 0.0, tas[a]) == y);
      assert_true(sim_mf_fy(&c, -0.0, tas[a]) == y);
    }
  }
}

/* sim_mf_slip_for_force2 (the lap step's two solves of an axle in lockstep,
 * issue 17) against two calls of sim_mf_slip_for_force, bit for bit: slip
 * ratio, lateral force and the saturation flag of each wheel, over pairs of
 * loads (one without load), slip angles of either sign, targets from zero
 * through drive and brake to beyond the peak (the whole search), and warm
 * starts near the answer, of the wrong sign and none, so that every path of
 * the fast Newton (accepted, converged, refused, 4 iterations spent) is met
 * on either wheel while the other takes another. */
static void two_slip_solves_equal_two_calls(void **state) {
  (void)state;
  sim_vehicle_params v = fixture_vehicle();
  const double loads[] = {0.0, 400, 900, 1500};
  const double tas[] = {0.0, 0.02, -0.05, 0.15};
  const double shares[] = {0.0, 0.3, -0.3, 0.8, -0.9, 1.5, -1.5};
  const double guesses[] = {0.0, 0.02, -0.02, 0.1, -0.3, 1.2};
  long n = 0, fast = 0;
  for (size_t l = 0; l < 4; ++l)
    for (size_t a = 0; a < 4; ++a)
      for (size_t f = 0; f < 7; ++f)
        for (size_t g = 0; g < 6; ++g) {
          /* wheel 1 takes the next entries of each table: another path */
          size_t l1 = (l + 1) % 4, a1 = (a + 3) % 4, f1 = (f + 2) % 7, g1 = (g + 5) % 6;
          sim_mf m[2];
          sim_mf_init(&v.tyre, loads[l], &m[0]);
          sim_mf_init(&v.tyre, loads[l1], &m[1]);
          double ta[2] = {tas[a], tas[a1]};
          double F[2] = {shares[f] * 2.0 * loads[l], shares[f1] * 2.0 * loads[l1]};
          double K[2] = {guesses[g], guesses[g1]}, Fy[2];
          int sat[2];
          double K1[2], Fy1[2];
          int sat1[2];
          for (int j = 0; j < 2; ++j)
            K1[j] = sim_mf_slip_for_force(&m[j], ta[j], F[j], K[j], &sat1[j], &Fy1[j]);
          sim_mf_slip_for_force2(&m[0], &m[1], ta, F, K, sat, Fy);
          for (int j = 0; j < 2; ++j) {
            assert_memory_equal(&K[j], &K1[j], sizeof(double));
            assert_memory_equal(&Fy[j], &Fy1[j], sizeof(double));
            assert_int_equal(sat[j], sat1[j]);
            fast += sat1[j] == 0 && F[j] != 0.0;
            ++n;
          }
        }
  assert_true(n == 2 * 4 * 4 * 7 * 6 && fast > n / 4);
}

int main(void) {
  dogbox_ctx_init(NULL); /* turns GSL's abort handler off */
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(pure_slip_peaks_are_Fz_D),
      cmocka_unit_test(combined_slip_inside_pure_envelope),
      cmocka_unit_test(slopes_at_zero_are_Kx_Ky),
      cmocka_unit_test(friction_scaling),
      cmocka_unit_test(lifted_wheel_has_no_force),
      cmocka_unit_test(slip_for_force_inverts),
      cmocka_unit_test(two_slip_solves_equal_two_calls),
      cmocka_unit_test(fx_slope_is_the_derivative),
      cmocka_unit_test(closed_forms_match_the_equations),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
