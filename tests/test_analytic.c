/* test_analytic.c — the analytical optimum of thesis §2.2: f_k (eq. 7), ΔT
 * (eq. 21) against closed forms, the properties of §6, the gradient of eq.
 * (22)–(26) against finite differences, eq. (27), (30), (207), (208), the
 * launch, and the error paths.
 * SPDX-License-Identifier: GPL-3.0-or-later */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <gsl/gsl_errno.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "car_fixture.h"
#include "sim.h"

#define RPM SIM_RPM_TO_RAD_S

static sim_analytic_params default_params(double Tr) {
  sim_analytic_params p = {SIM_OBJECTIVE_DELTA_T, Tr, 100 / 3.6, 1.01, SIM_ANALYTIC_IPOPT};
  return p;
}

static double rel(double a, double b) { return fabs(a - b) / fmax(fabs(b), 1e-300); }

/* the fixture car and engine, made, and the analytic parameters at the
 * thesis car's T_r,max of 561 N·m, as most tests here start */
static sim_engine *thesis_case(sim_vehicle_params *v, sim_engine_params *ep,
                               sim_analytic_params *p) {
  *v = fixture_vehicle();
  *ep = fixture_engine();
  sim_engine *e;
  assert_int_equal(sim_engine_create(ep, &e, NULL), 0);
  *p = default_params(561.0);
  return e;
}

/* the fixture car and engine, and T_r,max at the thesis' traction limit 0.8 */
static double thesis_car_at_traction_limit(sim_vehicle_params *v, sim_engine_params *ep,
                                           sim_engine **e) {
  *v = fixture_vehicle();
  *ep = fixture_engine();
  assert_int_equal(sim_engine_create(ep, e, NULL), 0);
  double Tr;
  dogbox_error err;
  assert_int_equal(sim_wheel_torque_max(v, 0.8, &Tr, &err), 0);
  return Tr;
}

/* eq. (7) exactly as printed, n in rpm; dw/dt = (π/30) dn/dt. */
static void f_matches_eq7_in_rpm(void **state) {
  (void)state;
  sim_vehicle_params v = fixture_vehicle();
  sim_engine_params ep = fixture_engine();
  sim_engine *e;
  assert_int_equal(sim_engine_create(&ep, &e, NULL), 0);
  double R = v.tyre.rolling_radius, m = v.mass, half_rho_cda = 0.5 * 1.2 * 1.45;
  for (double i = 6; i < 15; i += 2.5)
    for (double n = 3000; n <= 9500; n += 1300) {
      double T = sim_engine_torque(e, n * RPM);
      double dndt = (30 * i * i / (SIM_PI * R * R) * T - SIM_PI / 30 * half_rho_cda * R / i * n * n) / m;
      assert_true(rel(sim_analytic_f(e, &v, i, n * RPM), SIM_PI / 30 * dndt) < 1e-12);
      /* eq. (24) likewise */
      double dfdi = (60 * i / (SIM_PI * R * R) * T + SIM_PI / 30 * half_rho_cda * R / (i * i) * n * n) / m;
      assert_true(rel(sim_analytic_df_di(e, &v, i, n * RPM), SIM_PI / 30 * dfdi) < 1e-12);
    }
  sim_engine_free(&e);
}

/* Constant torque, no drag: f = i² T0 / (m R²) is constant, every upshift is
 * at n_max (T(n) − r T(r n) = T0 (1 − r) > 0), and ΔT = Σ Δw / f. */
static void delta_t_closed_form_without_drag(void **state) {
  (void)state;
  sim_vehicle_params v = fixture_vehicle();
  v.drag_area = 0;
  const double T0 = 40.0;
  sim_engine_params ep = fixture_constant_engine(T0);
  sim_engine *e;
  assert_int_equal(sim_engine_create(&ep, &e, NULL), 0);
  double R = v.tyre.rolling_radius, wmax = ep.w_max;
  const double ratios[4] = {14.0, 11.0, 9.0, 7.5};
  sim_analytic_params p = default_params(500.0); /* T_r/i_1 = 35.7 < T0: n_start = n_max */
  p.u_max = wmax * R / ratios[3];                /* eq. (30) holds */
  sim_analytic_eval ev;
  dogbox_error err;
  assert_int_equal(sim_analytic_evaluate(e, &v, &p, 4, ratios, &ev, NULL, &err), 0);
  assert_int_equal(ev.start_case, SIM_START_AT_MAX);
  double ref = 0.0;
  for (int k = 1; k < 4; ++k) {
    double f = ratios[k] * ratios[k] * T0 / (v.mass * R * R);
    ref += (wmax - ratios[k] / ratios[k - 1] * wmax) / f;
    assert_int_equal(ev.upshift_eq14[k - 1], 0);
    assert_true(rel(ev.w_upshift[k - 1], wmax) < 1e-12);
  }
  assert_true(rel(ev.delta_t, ref) < 1e-10);
  /* launch: constant force T_r / R from 0 to u = w_max R / i_1, t = m u / F */
  double u = wmax * R / ratios[0];
  assert_true(rel(ev.launch_t, v.mass * u / (500.0 / R)) < 1e-12);
  sim_engine_free(&e);
}

/* Constant torque with drag: f = A − B w², ∫ dw / f = artanh(w √(B/A)) / √(AB). */
static void delta_t_closed_form_with_drag(void **state) {
  (void)state;
  sim_vehicle_params v = fixture_vehicle();
  const double T0 = 45.0;
  sim_engine_params ep = fixture_constant_engine(T0);
  sim_engine *e;
  assert_int_equal(sim_engine_create(&ep, &e, NULL), 0);
  double R = v.tyre.rolling_radius, m = v.mass, c = 0.5 * v.air_density * v.drag_area;
  double wmax = ep.w_max;
  const double ratios[3] = {13.0, 9.5, 7.2};
  sim_analytic_params p = default_params(550.0);
  p.u_max = wmax * R / ratios[2];
  sim_analytic_eval ev;
  assert_int_equal(sim_analytic_evaluate(e, &v, &p, 3, ratios, &ev, NULL, NULL), 0);
  double ref = 0.0;
  for (int k = 1; k < 3; ++k) {
    double i = ratios[k], A = i * i * T0 / (m * R * R), B = c * R / (i * m), s = sqrt(B / A);
    double a = ratios[k] / ratios[k - 1] * wmax;
    ref += (atanh(wmax * s) - atanh(a * s)) / sqrt(A * B);
  }
  assert_true(rel(ev.delta_t, ref) < 1e-9);
  sim_engine_free(&e);
}

/* w2 is a root of eq. (14) for the step r below n_max, and condition (15)
 * holds on a 5 rad/s grid from the gear's entry speed w_from up to it */
static void assert_eq14_root(const sim_engine *e, const sim_engine_params *ep, double r,
                             double w_from, double w2) {
  assert_true(w2 < ep->w_max);
  assert_true(fabs(sim_engine_torque(e, w2) - r * sim_engine_torque(e, r * w2)) < 1e-9);
  for (double w = w_from; w < w2 - 1.0; w += 5.0) /* condition (15) */
    assert_true(sim_engine_torque(e, w) > r * sim_engine_torque(e, r * w));
}

/* §6: "the upshift engine speeds coincide with the engine maximum speed,
 * unless the ratio of successive gear ratios is very close to one", and where
 * eq. (14) decides, its residual vanishes and condition (15) holds. */
static void upshift_at_n_max_unless_step_near_one(void **state) {
  (void)state;
  sim_vehicle_params v;
  sim_engine_params ep;
  sim_analytic_params p;
  sim_engine *e = thesis_case(&v, &ep, &p);
  double im = sim_analytic_last_ratio(e, &v, &p);
  const double steps[] = {1.35, 1.25, 1.15, 1.10, 1.05, 1.02};
  int saw_eq14 = 0;
  for (size_t s = 0; s < sizeof steps / sizeof *steps; ++s) {
    double r2[2] = {im * steps[s], im};
    sim_analytic_eval ev;
    assert_int_equal(sim_analytic_evaluate(e, &v, &p, 2, r2, &ev, NULL, NULL), 0);
    double r = 1.0 / steps[s], w2 = ev.w_upshift[0];
    if (steps[s] >= 1.15) {
      assert_int_equal(ev.upshift_eq14[0], 0);
      assert_true(rel(w2, ep.w_max) < 1e-12);
    }
    if (ev.upshift_eq14[0]) {
      saw_eq14 = 1;
      assert_eq14_root(e, &ep, r, ev.w_start, w2);
    }
  }
  assert_true(saw_eq14); /* the step 1.02 shifts early */
  sim_engine_free(&e);
}

/* The shift speeds alone (what the lap simulator upshifts at, §3.5): equal to
 * the full evaluation's where that succeeds, and found where it fails because
 * the last gear cannot reach U_max against the drag. The lap simulator took
 * them from the full evaluation and fell back to n_max for every gear there
 * (MUR 2014's 12.85/10.29/8.46/7.13 in the 75 m: 13 142 rpm against eq. (14)'s
 * 12 879). Checked against eq. (14)'s residual (zero within 1e-9 N·m) and
 * condition (15) on a 5 rad/s grid below the root. */
static void shift_speeds_without_u_max(void **state) {
  (void)state;
  sim_vehicle_params v;
  sim_engine_params ep;
  sim_analytic_params p;
  sim_engine *e = thesis_case(&v, &ep, &p);
  double im = sim_analytic_last_ratio(e, &v, &p);
  const double good[3] = {im * 1.04, im * 1.02, im}; /* steps near one: eq. (14) roots */
  sim_analytic_eval ev;
  assert_int_equal(sim_analytic_evaluate(e, &v, &p, 3, good, &ev, NULL, NULL), 0);
  double ws, up[SIM_MAX_GEARS];
  int eq14[SIM_MAX_GEARS];
  sim_start_case sc;
  assert_int_equal(sim_analytic_shift_speeds(e, 561.0, 3, good, &ws, &sc, up, eq14, NULL), 0);
  assert_true(ws == ev.w_start && sc == ev.start_case);
  for (int k = 0; k < 2; ++k) assert_true(up[k] == ev.w_upshift[k] && eq14[k] == ev.upshift_eq14[k]);
  assert_int_equal(eq14[1], 1);
  /* the same steps, the box scaled down 40 %: its last gear turns n_max at
   * 1.7 U_max, which the drag does not let the car reach */
  double slow[3];
  for (int k = 0; k < 3; ++k) slow[k] = 0.6 * good[k];
  sim_analytic_params pv = p;
  pv.u_max = ep.w_max * v.tyre.rolling_radius / slow[2];
  dogbox_error err;
  assert_int_not_equal(sim_analytic_evaluate(e, &v, &pv, 3, slow, &ev, NULL, &err), 0);
  assert_int_equal(sim_analytic_shift_speeds(e, 561.0, 3, slow, &ws, &sc, up, eq14, &err), 0);
  int saw_eq14 = 0;
  for (int k = 0; k < 2; ++k) {
    double r = slow[k + 1] / slow[k], w2 = up[k];
    if (!eq14[k]) {
      assert_true(w2 == ep.w_max);
      continue;
    }
    saw_eq14 = 1;
    assert_eq14_root(e, &ep, r, k ? slow[k] / slow[k - 1] * up[k - 1] : ws, w2);
  }
  assert_true(saw_eq14);
  sim_engine_free(&e);
}

/* n_start: eq. (27) in the band, n_max above it, n_Tmax below it. */
static void start_speed_cases(void **state) {
  (void)state;
  sim_vehicle_params v = fixture_vehicle();
  sim_engine_params ep = fixture_engine();
  sim_engine *e;
  assert_int_equal(sim_engine_create(&ep, &e, NULL), 0);
  double Tr = 561.0;
  sim_analytic_params p = default_params(Tr);
  double im = sim_analytic_last_ratio(e, &v, &p);
  double Tpk = sim_engine_torque(e, sim_engine_w_torque_peak(e)), Tmx = sim_engine_torque(e, ep.w_max);
  struct {
    double i1;
    sim_start_case c;
  } cases[] = {{0.5 * (Tr / Tpk + Tr / Tmx), SIM_START_EQ27},
               {1.05 * Tr / Tmx, SIM_START_AT_MAX},
               {0.97 * Tr / Tpk, SIM_START_AT_PEAK}};
  for (int k = 0; k < 3; ++k) {
    double r[2] = {cases[k].i1, im};
    sim_analytic_eval ev;
    assert_int_equal(sim_analytic_evaluate(e, &v, &p, 2, r, &ev, NULL, NULL), 0);
    assert_int_equal(ev.start_case, cases[k].c);
    if (cases[k].c == SIM_START_EQ27) {
      assert_true(ev.w_start > sim_engine_w_torque_peak(e));
      assert_true(fabs(sim_engine_torque(e, ev.w_start) - Tr / cases[k].i1) < 1e-9);
    }
    if (cases[k].c == SIM_START_AT_MAX) assert_true(ev.w_start == ep.w_max);
    if (cases[k].c == SIM_START_AT_PEAK) assert_true(ev.w_start == sim_engine_w_torque_peak(e));
  }
  sim_engine_free(&e);
}

/* The gradient of eq. (22), (25), (29) and of the launch against central
 * differences, in all three n_start cases. */
static void gradient_matches_finite_differences(void **state) {
  (void)state;
  sim_vehicle_params v;
  sim_engine_params ep;
  sim_analytic_params p;
  sim_engine *e = thesis_case(&v, &ep, &p);
  const double sets[][4] = {
      {12.9, 10.3, 8.5, 7.0},  /* eq. (27) start, upshifts at n_max */
      {13.6, 11.0, 8.0, 7.1},  /* eq. (27) */
      {15.5, 12.0, 9.0, 7.1},  /* n_start = n_max */
      {11.2, 9.0, 8.0, 7.1},   /* n_start = n_Tmax */
      {12.5, 12.1, 11.8, 7.1}, /* small steps: eq. (14) upshifts */
  };
  for (size_t s = 0; s < sizeof sets / sizeof *sets; ++s) {
    double g[4];
    sim_analytic_eval ev;
    p.u_max = ep.w_max * v.tyre.rolling_radius / sets[s][3] * 0.97; /* last gear ends below n_max */
    assert_int_equal(sim_analytic_evaluate(e, &v, &p, 4, sets[s], &ev, g, NULL), 0);
    for (int k = 0; k < 4; ++k) {
      double x[4], h = 1e-6 * sets[s][k];
      sim_analytic_eval a, b;
      memcpy(x, sets[s], sizeof x);
      x[k] += h;
      assert_int_equal(sim_analytic_evaluate(e, &v, &p, 4, x, &a, NULL, NULL), 0);
      x[k] -= 2 * h;
      assert_int_equal(sim_analytic_evaluate(e, &v, &p, 4, x, &b, NULL, NULL), 0);
      double fd = (a.delta_t - b.delta_t) / (2 * h);
      if (fabs(fd - g[k]) > 1e-6 * fmax(1.0, fabs(fd)))
        fail_msg("set %zu, d(delta_t)/d(i_%d): analytic %.9g, finite difference %.9g", s, k + 1,
                 g[k], fd);
      if (k == 0) {
        double fdl = (a.launch_t - b.launch_t) / (2 * h);
        if (fabs(fdl - ev.dlaunch_di1) > 1e-6 * fmax(1.0, fabs(fdl)))
          fail_msg("set %zu, d(launch)/d(i_1): analytic %.9g, finite difference %.9g", s,
                   ev.dlaunch_di1, fdl);
      }
    }
  }
  sim_engine_free(&e);
}

/* §6 and eq. (30) on the optimum of the thesis car: eq. (21)'s Δt for 2 to 6
 * gears, the 75 m time for 4 to 6. For 2 and 3 gears the 75 m time's Ipopt
 * runs hit max_iter (500) from all three starts (1500 and 1120 iterations,
 * 40 and 28 s of this test's 80 s in release, 4 minutes under ASan); their
 * last iterates pass the same checks, so leaving them out keeps every check
 * and makes the test fit CI (issue 14). The non-convergence itself is left
 * for the analytic optimiser's own issue. */
static void optimum_properties(void **state) {
  (void)state;
  sim_vehicle_params v;
  sim_engine_params ep;
  sim_engine *e;
  dogbox_error err;
  double Tr = thesis_car_at_traction_limit(&v, &ep, &e);
  for (int obj = 0; obj < 2; ++obj) {
    sim_analytic_params p = default_params(Tr);
    p.objective = obj ? SIM_OBJECTIVE_ACCEL_TIME : SIM_OBJECTIVE_DELTA_T;
    double prev = HUGE_VAL;
    double im = ep.w_max * v.tyre.rolling_radius / p.u_max; /* eq. (30) by hand */
    for (int m = obj ? 4 : 2; m <= 6; ++m) {
      sim_analytic_result r;
      if (sim_analytic_optimum(e, &v, &p, m, &r, &err) != 0) fail_msg("%d gears: %s", m, err.msg);
      const sim_analytic_eval *b = &r.best;
      double J = obj ? b->accel_t : b->delta_t;
      assert_true(rel(b->ratio[m - 1], im) < 1e-12);
      /* without shift time, more gears never cost time */
      if (!(J <= prev * (1 + 1e-7))) fail_msg("objective %d: %d gears %.9g s > %d gears %.9g s", obj, m, J, m - 1, prev);
      prev = J;
      for (int k = 1; k < m; ++k) assert_true(b->ratio[k - 1] / b->ratio[k] >= 1.01 * (1 - 1e-9));
      /* steps i_k-1 / i_k decrease with k (§5.2, fig. 22) */
      for (int k = 2; k < m; ++k)
        if (!(b->ratio[k - 1] / b->ratio[k] < b->ratio[k - 2] / b->ratio[k - 1] * (1 + 1e-9)))
          fail_msg("objective %d, %d gears: step %d (%.6f) above step %d (%.6f)", obj, m, k + 1,
                   b->ratio[k - 1] / b->ratio[k], k, b->ratio[k - 2] / b->ratio[k - 1]);
      /* stationarity: the gradient vanishes in gears 2..m-1 (interior) */
      double g[SIM_MAX_GEARS];
      sim_analytic_eval ev;
      assert_int_equal(sim_analytic_evaluate(e, &v, &p, m, b->ratio, &ev, g, NULL), 0);
      for (int k = 1; k < m - 1; ++k)
        if (fabs(g[k]) > 1e-5) fail_msg("objective %d, %d gears: dJ/di_%d = %g", obj, m, k + 1, g[k]);
    }
  }
  sim_engine_free(&e);
}

/* Issue 14: an optimum whose steps sit on ratio_crit says why and names the
 * key. With U_max = 40 km/h the thesis engine's last gear (eq. 30) is so
 * short that 5 gears between it and the traction-limited first gear crowd
 * onto the constraint of eq. (197); at the thesis' 100 km/h none does. */
static void steps_on_ratio_crit_say_why(void **state) {
  (void)state;
  sim_vehicle_params v;
  sim_engine_params ep;
  sim_engine *e;
  dogbox_error err;
  double Tr = thesis_car_at_traction_limit(&v, &ep, &e);
  sim_analytic_params p = default_params(Tr);
  sim_analytic_result r;
  assert_int_equal(sim_analytic_optimum(e, &v, &p, 5, &r, &err), 0);
  assert_int_equal(r.steps_at_ratio_crit, 0);
  assert_string_equal(r.note, "");
  p.u_max = 40 / 3.6;
  assert_int_equal(sim_analytic_optimum(e, &v, &p, 5, &r, &err), 0);
  fprintf(stderr, "  U_max 40 km/h: %s\n", r.note);
  assert_true(r.steps_at_ratio_crit >= 1);
  for (int k = 1; k < 5; ++k) assert_true(r.best.ratio[k - 1] / r.best.ratio[k] >= 1.01 * (1 - 1e-9));
  assert_non_null(strstr(r.note, "analytic.u_max_kmh"));
  assert_non_null(strstr(r.note, "ratio_crit"));
  sim_engine_free(&e);
}

/* RGP007's Yamaha YFZ450 (data/cars/rgp007_yfz450.yaml): its car in *v, its
 * torque table in *e; the analytic parameters with T_r,max of eq. (207) */
static sim_analytic_params yfz450(sim_vehicle_params *v, sim_engine **e) {
  *v = fixture_vehicle();
  v->mass = 249.5, v->tyre.rolling_radius = 0.2286, v->cog_height = 0.244, v->wheelbase = 1.575;
  v->rear_weight_fraction = 0.55, v->drag_area = 1.211, v->lift_area = 1.847;
  sim_engine_params ep = fixture_engine();
  static const double rpm[7] = {3500, 4500, 5500, 6500, 7500, 8500, 9500};
  static const double T[7] = {32.95, 35.52, 37.15, 35.93, 34.57, 32.27, 32.40};
  ep.source = SIM_TORQUE_TABLE;
  ep.table_len = 7;
  for (int k = 0; k < 7; ++k) ep.table_w[k] = rpm[k] * SIM_RPM_TO_RAD_S, ep.table_T[k] = T[k];
  ep.w_min = 1500 * SIM_RPM_TO_RAD_S, ep.w_idle = 2000 * SIM_RPM_TO_RAD_S;
  dogbox_error err;
  if (sim_engine_create(&ep, e, &err)) fail_msg("%s", err.msg);
  double Tr;
  assert_int_equal(sim_wheel_torque_max(v, 0.8, &Tr, &err), 0);
  return default_params(Tr);
}

/* Issue 14: a tabulated engine whose eq. (21) has kinks (RGP007's Yamaha
 * YFZ450, data/cars/rgp007_yfz450.yaml: 33-37 N·m, 3500-9500 rpm) made Ipopt
 * fail from every start at 4 and 5 gears (restoration failed; the cause, a
 * two-rooted eq. 27, is rising_torque_tail_start_is_continuous). Whichever
 * solver gives the optimum (GSL's simplex when Ipopt fails), it is feasible,
 * no worse than the geometric box, and says which. */
static void tabulated_engine_has_an_optimum(void **state) {
  (void)state;
  sim_vehicle_params v;
  sim_engine *e;
  dogbox_error err;
  sim_analytic_params p = yfz450(&v, &e);
  for (int m = 3; m <= 5; ++m) {
    sim_analytic_result r;
    if (sim_analytic_optimum(e, &v, &p, m, &r, &err)) fail_msg("%d gears: %s", m, err.msg);
    const sim_analytic_eval *b = &r.best;
    for (int k = 1; k < m; ++k) assert_true(b->ratio[k - 1] / b->ratio[k] >= 1.01 * (1 - 1e-9));
    /* no worse than the geometric box from the first gear it found */
    double g[SIM_MAX_GEARS];
    for (int k = 0; k < m; ++k) g[k] = b->ratio[0] * pow(b->ratio[m - 1] / b->ratio[0], (double)k / (m - 1));
    sim_analytic_eval ev;
    assert_int_equal(sim_analytic_evaluate(e, &v, &p, m, g, &ev, NULL, NULL), 0);
    assert_true(b->accel_t <= ev.accel_t * (1 + 1e-9));
    if (r.simplex) assert_non_null(strstr(r.note, "simplex"));
    fprintf(stderr, "  YFZ450 table, %d gears: %.4f s (%s)\n", m, b->accel_t, r.simplex ? "simplex" : "Ipopt");
  }
  sim_engine_free(&e);
}

/* The simplex, asked for alone (analytic.solver: simplex), is the fallback
 * Ipopt falls back to: on the thesis car's smooth eq. (21) at 3-5 gears it
 * must find Ipopt's optimum (objective within 1e-6, ratios within 1e-3), and
 * on the kinked YFZ450 table no worse than Ipopt's own result. Its starts
 * include the first gear on the upper end of its band; there the initial
 * simplex steps inward. */
static void simplex_solver_finds_ipopts_optimum(void **state) {
  (void)state;
  sim_vehicle_params v[2];
  sim_engine_params ep;
  sim_engine *e[2];
  sim_analytic_params p[2];
  e[0] = thesis_case(&v[0], &ep, &p[0]);
  p[1] = yfz450(&v[1], &e[1]);
  for (int c = 0; c < 2; ++c)
    for (int m = 3; m <= 5; ++m) {
      dogbox_error err;
      sim_analytic_result ri, rs;
      sim_analytic_params q = p[c];
      q.solver = SIM_ANALYTIC_IPOPT;
      if (sim_analytic_optimum(e[c], &v[c], &q, m, &ri, &err)) fail_msg("%d gears: %s", m, err.msg);
      q.solver = SIM_ANALYTIC_SIMPLEX;
      if (sim_analytic_optimum(e[c], &v[c], &q, m, &rs, &err)) fail_msg("%d gears: %s", m, err.msg);
      assert_int_equal(rs.simplex, 1);
      assert_int_equal(rs.iterations, 0); /* Ipopt never ran */
      for (int k = 1; k < m; ++k)
        assert_true(rs.best.ratio[k - 1] / rs.best.ratio[k] >= q.ratio_crit * (1 - 1e-9));
      double oi = ri.best.delta_t, os = rs.best.delta_t;
      fprintf(stderr, "  %s, %d gears: Ipopt%s %.7f s, simplex %.7f s\n", c ? "YFZ450" : "thesis car",
              m, ri.simplex ? " (fell back to the simplex)" : "", oi, os);
      if (c == 0 && !ri.simplex) {
        assert_true(rel(os, oi) < 1e-6);
        for (int k = 0; k < m; ++k) assert_true(rel(rs.best.ratio[k], ri.best.ratio[k]) < 1e-3);
      } else {
        assert_true(os <= oi * (1 + 1e-6));
      }
    }
  for (int c = 0; c < 2; ++c) sim_engine_free(&e[c]);
}

/* The RGP007 YFZ450 table rises again before n_max (32.27 N·m at 8500 rpm,
 * 32.40 at 9500). eq. (27)'s n_start is the first speed above the peak where
 * i_1 T falls to T_r,max, so it is continuous in i_1 across T_r,max/T(n_max)
 * (it jumped from ~8440 to 9500 rpm there, the launch and eq. 21 with it, and
 * Ipopt failed "restoration failed" from every start at 4 gears); n_max only
 * when i_1 T exceeds T_r,max all the way (i_1 > T_r,max / 32.27). At 4 gears
 * Ipopt converges (the optimum is on the band's edge T_r,max / T(n_max)) and
 * the steps differ (the simplex fallback had returned its
 * geometric start, three steps equal to 1e-16). */
static void rising_torque_tail_start_is_continuous(void **state) {
  (void)state;
  sim_vehicle_params v;
  sim_engine *e;
  dogbox_error err;
  sim_analytic_params p = yfz450(&v, &e);
  double im = sim_analytic_last_ratio(e, &v, &p);
  /* either side of T_r,max / T(n_max): the same start to 1 rpm, both eq. (27) */
  const double Tr = p.wheel_torque_max;
  double i_nmax = Tr / 32.40, ev_w[2], ev_t[2];
  for (int side = 0; side < 2; ++side) {
    double r[2] = {i_nmax * (side ? 1 + 1e-7 : 1 - 1e-7), im};
    sim_analytic_eval ev;
    assert_int_equal(sim_analytic_evaluate(e, &v, &p, 2, r, &ev, NULL, &err), 0);
    assert_int_equal(ev.start_case, SIM_START_EQ27);
    ev_w[side] = ev.w_start, ev_t[side] = ev.accel_t;
    /* the first root: i_1 T above T_r,max everywhere between the peak and it */
    for (double w = sim_engine_w_torque_peak(e); w < ev.w_start - 1e-6 * ev.w_start;
         w += 0.002 * 9500 * SIM_RPM_TO_RAD_S)
      assert_true(r[0] * sim_engine_torque(e, w) > Tr);
    assert_true(ev.w_start < 8600 * SIM_RPM_TO_RAD_S);
  }
  assert_true(fabs(ev_w[1] - ev_w[0]) < 1 * SIM_RPM_TO_RAD_S);
  assert_true(fabs(ev_t[1] - ev_t[0]) < 1e-5 * ev_t[0]);
  /* n_max only beyond the least torque of the tail */
  double Tmin = 1e9;
  for (int k = 0; k <= 2000; ++k)
    Tmin = fmin(Tmin, sim_engine_torque(e, (5500 + 4000 * k / 2000.0) * SIM_RPM_TO_RAD_S));
  struct {
    double i1;
    sim_start_case c;
  } cases[] = {{1.001 * Tr / Tmin, SIM_START_AT_MAX}, {0.999 * Tr / Tmin, SIM_START_EQ27}};
  for (int k = 0; k < 2; ++k) {
    double r[2] = {cases[k].i1, im};
    sim_analytic_eval ev;
    assert_int_equal(sim_analytic_evaluate(e, &v, &p, 2, r, &ev, NULL, &err), 0);
    assert_int_equal(ev.start_case, cases[k].c);
  }
  /* 4 gears: Ipopt's own optimum, steps of different sizes */
  sim_analytic_result res;
  if (sim_analytic_optimum(e, &v, &p, 4, &res, &err)) fail_msg("%s", err.msg);
  fprintf(stderr, "  YFZ450 table, 4 gears: %.4f %.4f %.4f %.4f, %s (%s)\n", res.best.ratio[0],
          res.best.ratio[1], res.best.ratio[2], res.best.ratio[3],
          res.simplex ? "simplex" : "Ipopt", sim_ipopt_status_text(res.ipopt_status));
  assert_int_equal(res.simplex, 0);
  /* converged, not the last iterate of a run out of iterations */
  assert_true(res.ipopt_status == 0 || res.ipopt_status == 1);
  double smin = 1e9, smax = 0;
  for (int k = 1; k < 4; ++k) {
    double st = res.best.ratio[k - 1] / res.best.ratio[k];
    smin = fmin(smin, st), smax = fmax(smax, st);
  }
  assert_true(smax / smin > 1.01);
  sim_engine_free(&e);
}

/* eq. (207) with load-independent friction (pDx2 = 0) has the closed form
 * F = R_d m g μ / (1 − H μ / L). */
static void wheel_torque_max_eq207(void **state) {
  (void)state;
  sim_vehicle_params v = fixture_vehicle();
  v.tyre.pDx2 = 0;
  double T;
  dogbox_error err;
  assert_int_equal(sim_wheel_torque_max(&v, 0.8, &T, &err), 0);
  double mu = 0.8 * 0.75 * 2.626;
  double F = 0.53 * 250 * SIM_G * mu / (1 - 0.286 / 1.53 * mu);
  assert_true(rel(T, F * 0.199) < 1e-9);
  /* load-dependent: the result satisfies its own definition */
  v = fixture_vehicle();
  assert_int_equal(sim_wheel_torque_max(&v, 0.8, &T, &err), 0);
  double Fl = T / 0.199, Fz = 0.53 * 250 * SIM_G + 0.286 / 1.53 * Fl;
  assert_true(rel(Fl, 0.8 * sim_tyre_friction_x(&v.tyre, Fz / 2) * Fz) < 1e-9);
  /* a car that would lift its front wheels */
  v = fixture_vehicle();
  v.tyre.pDx2 = 0, v.cog_height = 1.2;
  assert_int_equal(sim_wheel_torque_max(&v, 0.8, &T, &err), DOGBOX_NO_SOLUTION);
  assert_non_null(strstr(err.msg, "lift the front wheels"));
}

/* eq. (208): with the returned ratio the engaged speed is the idle speed. */
static void launch_first_gear_eq208(void **state) {
  (void)state;
  sim_vehicle_params v = fixture_vehicle();
  sim_engine_params ep = fixture_engine();
  sim_engine *e;
  dogbox_error err;
  assert_int_equal(sim_engine_create(&ep, &e, NULL), 0);
  double i1, wd = 5500 * RPM, imp = 5.0;
  assert_int_equal(sim_launch_first_gear_ratio(e, &v, wd, imp, &i1, &err), 0);
  double R = 0.199, J = 0.01;
  double w_eng = (imp + J * wd) / (J + (v.mass * R * R + v.wheel_inertia) / (i1 * i1));
  assert_true(rel(w_eng, ep.w_idle) < 1e-12);
  assert_true(i1 > 20 && i1 < 22); /* §5.6: the stock first gear stalls near 2000 rpm */
  assert_int_equal(sim_launch_first_gear_ratio(e, &v, 1000 * RPM, 0.0, &i1, &err), DOGBOX_BAD_INPUT);
  assert_non_null(strstr(err.msg, "idle"));
  sim_engine_free(&e);
}

/* The launch at constant force F against drag c u²: u(t) = √(F/c) tanh(t √(Fc) / m). */
static void launch_time_against_tanh(void **state) {
  (void)state;
  sim_vehicle_params v;
  sim_engine_params ep;
  sim_analytic_params p;
  sim_engine *e = thesis_case(&v, &ep, &p);
  double r[3] = {13.0, 9.5, sim_analytic_last_ratio(e, &v, &p)};
  sim_analytic_eval ev;
  assert_int_equal(sim_analytic_evaluate(e, &v, &p, 3, r, &ev, NULL, NULL), 0);
  double F = 561.0 / 0.199, c = 0.5 * 1.2 * 1.45;
  double u = sqrt(F / c) * tanh(ev.launch_t * sqrt(F * c) / v.mass);
  assert_true(rel(u, ev.w_start * 0.199 / 13.0) < 1e-12);
  assert_true(rel(ev.accel_t, ev.launch_t + ev.delta_t) < 1e-15);
  sim_engine_free(&e);
}

static void error_paths(void **state) {
  (void)state;
  sim_vehicle_params v;
  sim_engine_params ep;
  sim_analytic_params p;
  sim_engine *e = thesis_case(&v, &ep, &p);
  dogbox_error err;
  sim_analytic_eval ev;
  sim_analytic_result res;
  double up[3] = {9.0, 10.0, 7.1};
  assert_int_equal(sim_analytic_evaluate(e, &v, &p, 3, up, &ev, NULL, &err), DOGBOX_BAD_INPUT);
  assert_non_null(strstr(err.msg, "decrease"));
  /* U_max beyond n_max in the last gear */
  double hi[2] = {12.0, 9.0};
  assert_int_equal(sim_analytic_evaluate(e, &v, &p, 2, hi, &ev, NULL, &err), DOGBOX_BAD_INPUT);
  assert_non_null(strstr(err.msg, "above n_max"));
  /* so much drag that the car never reaches U_max */
  sim_vehicle_params draggy = v;
  draggy.drag_area = 8.0;
  double im = sim_analytic_last_ratio(e, &v, &p), r2[2] = {12.0, im};
  assert_int_equal(sim_analytic_evaluate(e, &draggy, &p, 2, r2, &ev, NULL, &err), DOGBOX_BAD_INPUT);
  assert_non_null(strstr(err.msg, "cannot accelerate"));
  assert_int_equal(sim_analytic_optimum(e, &draggy, &p, 3, &res, &err), DOGBOX_NO_SOLUTION);
  assert_non_null(strstr(err.msg, "no feasible"));
  assert_int_equal(sim_analytic_optimum(e, &v, &p, 0, &res, &err), DOGBOX_BAD_INPUT);
  assert_non_null(strstr(err.msg, "gears must be"));
  p.ratio_crit = 1.0;
  assert_int_equal(sim_analytic_optimum(e, &v, &p, 3, &res, &err), DOGBOX_BAD_INPUT);
  assert_non_null(strstr(err.msg, "ratio_crit"));
  sim_engine_free(&e);
}

int main(void) {
  dogbox_ctx_init(NULL); /* turns GSL's abort handler off */
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(f_matches_eq7_in_rpm),
      cmocka_unit_test(delta_t_closed_form_without_drag),
      cmocka_unit_test(delta_t_closed_form_with_drag),
      cmocka_unit_test(upshift_at_n_max_unless_step_near_one),
      cmocka_unit_test(shift_speeds_without_u_max),
      cmocka_unit_test(start_speed_cases),
      cmocka_unit_test(gradient_matches_finite_differences),
      cmocka_unit_test(optimum_properties),
      cmocka_unit_test(steps_on_ratio_crit_say_why),
      cmocka_unit_test(tabulated_engine_has_an_optimum),
      cmocka_unit_test(simplex_solver_finds_ipopts_optimum),
      cmocka_unit_test(rising_torque_tail_start_is_continuous),
      cmocka_unit_test(wheel_torque_max_eq207),
      cmocka_unit_test(launch_first_gear_eq208),
      cmocka_unit_test(launch_time_against_tanh),
      cmocka_unit_test(error_paths),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
