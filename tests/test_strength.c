/* test_strength.c — ISO 6336 method B against the worked example 1 of
 * ISO/TR 6336-30:2017 (single-helical carburised pair, m_n 8, z 17/103) and
 * KISSsoft's published ISO 6336:2006 reports of the NREL 5 MW gearbox (a
 * spur and a helical pair, every bending factor), the
 * ISO 6336-3 root (G/H/ϑ iteration) against the 30° tangent found directly on
 * geartooth's trochoid, the materials, the life factors, Miner's sum,
 * sizing, and the bad inputs.
 * SPDX-License-Identifier: GPL-3.0-or-later */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "geartooth.h"
#include "strength.h"

#define DEG (M_PI / 180.0)
#define RPM (M_PI / 30.0)

static void near_rel(const char *what, double got, double want, double rel) {
  if (!(fabs(got - want) <= rel * fabs(want)))
    fail_msg("%s: got %.8g, want %.8g (tolerance %.2g relative)", what, got, want, rel);
}

static strength_material eh_1500(void) {
  strength_material m = {0};
  snprintf(m.name, sizeof m.name, "case-hardened MQ");
  m.family = STRENGTH_FAMILY_EH;
  m.sigma_Hlim = 1500e6, m.sigma_Flim = 500e6, m.E = 206e9, m.nu = 0.3, m.yield = 900e6;
  m.hardness_HV = 700, m.life_factor_1e10 = 0.85;
  return m;
}

/* ISO/TR 6336-30:2017 example 1 input: m_n 8 mm, α_n 20°, β 15.8°, z 17/103,
 * x 0.145/0, b 100 mm, a 500 mm, basic rack h_fP* 1.4 (C_B = 0.9), accuracy
 * grade 5, tip relief C_a 70 µm, R_a 1 µm, ν40 320 mm²/s, T_1 9000 N·m at 360 rpm, K_A 1, 50 000 h.
 * Tips: d_a = d + 2 m_n (1 + x) (k = 0). */
static strength_input tr30_example1(void) {
  strength_input in;
  memset(&in, 0, sizeof in);
  in.m_n = 8e-3, in.alpha_n = 20 * DEG, in.beta = 15.8 * DEG;
  in.z[0] = 17, in.z[1] = 103, in.x[0] = 0.145, in.x[1] = 0.0;
  in.a = 0.5, in.b = 0.1, in.hf_P = 1.4, in.rho_fP = 0.39;
  for (int i = 0; i < 2; ++i) {
    double d = in.z[i] * in.m_n / cos(in.beta);
    in.da[i] = d + 2 * in.m_n * (1.0 + in.x[i]);
    in.df[i] = d - 2 * in.m_n * (in.hf_P - in.x[i]);
    in.bore_ratio[i] = 0.5;
    in.Ra_flank[i] = 1e-6, in.Rz_root[i] = 10e-6;
    in.mat[i] = eh_1500();
  }
  in.accuracy_grade = 5, in.tip_relief = 70e-6, in.nu40 = 320e-6; /* C_a 70 µm */
  in.K_A = 1.0, in.torque = 9000, in.speed = 360 * RPM, in.f_ma = -1;
  in.S_Hmin = 1.0, in.S_Fmin = 1.0;
  /* the example's K_Hβ comes from its own shaft and bearing data, which this
   * module does not model: taken as given */
  in.K_Hbeta_given = 1.16;
  return in;
}

/* Reference values of ISO/TR 6336-30:2017 Annex A, example 1, as transcribed
 * with their printed digits in gfsReboucas/Drivetrain MATISO_6336.m
 * (example_01); the tolerance is half a unit of the last printed digit
 * unless a line says otherwise. */
static void tr30_example1_pitting(void **state) {
  (void)state;
  strength_input in = tr30_example1();
  double NL[2] = {360.0 * 60 * 50000, 360.0 * 60 * 50000 * 17.0 / 103.0};
  strength_result r;
  dogbox_error err;
  if (strength_rate(&in, NL, &r, &err)) fail_msg("%s", err.msg);
  near_rel("F_t (127352 N)", r.F_t, 127352.0, 0.5 / 127352.0);
  near_rel("v (2.664 m/s)", r.v, 2.664, 0.0005 / 2.664);
  near_rel("z_n1 (18.905)", r.z_n[0], 18.905, 0.0005 / 18.905);
  near_rel("z_n2 (114.543)", r.z_n[1], 114.543, 0.0005 / 114.543);
  near_rel("N_L2 (1.783e8)", r.N_L[1], 1.783e8, 0.0005 / 1.783);
  /* c'_th, c', c_γ: to 5 significant digits (the example's ε_α comes from
   * its tip diameters, which it does not print; ours agrees to 2e-4) */
  near_rel("c'_th (17.85584 N/(mm µm))", r.c_prime_th * 1e-9, 17.85584, 1e-4);
  near_rel("c' (12.37047)", r.c_prime * 1e-9, 12.37047, 1e-4);
  near_rel("c_gamma_alpha (17.46485)", r.c_gamma_alpha * 1e-9, 17.46485, 2e-4);
  near_rel("c_gamma_beta (14.84512)", r.c_gamma_beta * 1e-9, 14.84512, 2e-4);
  near_rel("K_v (1.003)", r.K_v, 1.003, 0.0005 / 1.003);
  /* K_Fβ = K_Hβ^N_F depends on the tooth depth h, which the example does not
   * print; h = 2.4 m_n of the rack gives 1.12837 (3e-4 off) */
  near_rel("K_Fbeta (1.12803)", r.K_Fbeta, 1.12803, 4e-4);
  near_rel("K_Halpha (1.0)", r.K_Halpha, 1.0, 1e-12);
  near_rel("K_Falpha (1.0)", r.K_Falpha, 1.0, 1e-12);
  near_rel("Z_H (2.39533)", r.Z_H, 2.39533, 0.000005 / 2.395);
  near_rel("Z_E (189.8117)", r.Z_E * 1e-3, 189.8117, 0.00005 / 189.8);
  near_rel("Z_eps (0.803)", r.Z_eps, 0.803, 0.0005 / 0.803);
  near_rel("Z_beta (1.01944)", r.Z_beta, 1.01944, 0.000005 / 1.019);
  near_rel("Z_B (1.0)", r.Z_BD[0], 1.0, 1e-12);
  near_rel("Z_D (1.0)", r.Z_BD[1], 1.0, 1e-12);
  near_rel("Z_L (1.04739)", r.Z_L, 1.04739, 0.00003 / 1.047);
  near_rel("Z_v (0.96911)", r.Z_v, 0.96911, 0.000005 / 0.969);
  near_rel("Z_R (0.96599)", r.Z_R, 0.96599, 0.00005 / 0.966);
  near_rel("Z_W1 (1.0)", r.Z_W[0], 1.0, 1e-12);
  near_rel("Z_W2 (1.0)", r.Z_W[1], 1.0, 1e-12);
  /* case-hardened, m_n 8 mm: the class line 1.05 − 0.005 m_n = 1.01 is
   * capped at 1, as the example prints */
  near_rel("Z_X1 (1.0)", r.Z_X[0], 1.0, 1e-12);
  near_rel("Z_X2 (1.0)", r.Z_X[1], 1.0, 1e-12);
  near_rel("Z_NT1 (0.91)", r.Z_NT[0], 0.91, 0.005 / 0.91);
  near_rel("Z_NT2 (0.962)", r.Z_NT[1], 0.962, 0.0005 / 0.962);
  near_rel("sigma_H0 (1206.58207 MPa)", r.sigma_H0 * 1e-6, 1206.58207, 1e-4);
  near_rel("sigma_H (1301.35343 MPa)", r.sigma_H[0] * 1e-6, 1301.35343, 2e-4);
  near_rel("sigma_HP1 (1338.48050 MPa)", r.sigma_HP[0] * 1e-6, 1338.48050, 1e-6);
  near_rel("sigma_HP2 (1414.52551 MPa)", r.sigma_HP[1] * 1e-6, 1414.52551, 1e-6);
  /* S_H = σ_HP/σ_H: as close as σ_H */
  near_rel("S_H1 (1.02853)", r.S_H[0], 1.02853, 2e-4);
  near_rel("S_H2 (1.08696)", r.S_H[1], 1.08696, 2e-4);
}

/* ---------------------------------------------- KISSsoft reports, NREL 5 MW
 * Published calculations with every input and every factor printed: the
 * KISSsoft 03/2017 reports (academic licence, NTNU) of the NREL 5 MW
 * reference gearbox in gfsReboucas/Drivetrain, @NREL_5MW/stage_03.rtf and
 * stage_01.rtf (commit 2a41bf1c), "ISO 6336:2006 Method B". They are the
 * commercial program the thesis used, so they stand for the KISSsoft step
 * dogbox replaces. A value is checked to half a unit of its last printed
 * digit (`printed`) unless a line says why not. */

/* |got − printed| <= half a unit of the printed digit (and a hair for the
 * binary representation of the printed value). */
static void printed(const char *what, double got, double value, int decimals) {
  double half = 0.5 * pow(10.0, -decimals) * (1.0 + 1e-9);
  if (!(fabs(got - value) <= half))
    fail_msg("%s: got %.*f, KISSsoft prints %.*f", what, decimals + 3, got, decimals, value);
}

static strength_material kisssoft_18CrNiMo7_6(void) {
  strength_material m = {0};
  snprintf(m.name, sizeof m.name, "18CrNiMo7-6 case-carburised MQ");
  m.family = STRENGTH_FAMILY_EH;
  m.sigma_Hlim = 1500e6, m.sigma_Flim = 430e6, m.E = 206e9, m.nu = 0.3, m.yield = 850e6;
  m.hardness_HV = 720; /* HRC 61 */
  m.life_factor_1e10 = 0.85; /* "Normal (life factors Z_NT and Y_NT >= 0.85)" */
  return m;
}

/* Stage 3, the parallel helical stage: m_n 14, α_n 20°, β 10°, z 24/95,
 * x 0.48/0.6691, a 861 (tip alteration k m_n = −0.938 mm, so the tips are
 * taken as printed), b 360, basic rack 1.25/0.38/1.0, grade 6, R_z 4.8 µm
 * flank and 20 µm root, C_a 2 µm, ν40 220 mm²/s, T_1 40953 N·m at
 * 1165.9 rpm, K_A 1.25, K_Hβ 1.15 given, 175 200 h, S_Fmin 1.56, S_Hmin
 * 1.25. The blank: bores 179.10/1193.32 mm, C_R from b_s/b 0.25 and
 * s_R/m_n 5 as the report's "gear body coefficient" line. */
static strength_input kisssoft_stage3(void) {
  strength_input in;
  memset(&in, 0, sizeof in);
  in.m_n = 14e-3, in.alpha_n = 20 * DEG, in.beta = 10 * DEG;
  in.z[0] = 24, in.z[1] = 95, in.x[0] = 0.48, in.x[1] = 0.6691;
  in.a = 0.861, in.b = 0.360, in.hf_P = 1.25, in.rho_fP = 0.38;
  const double da[2] = {380.747e-3, 1395.376e-3}, df[2] = {319.623e-3, 1334.252e-3};
  const double di[2] = {179.10e-3, 1193.32e-3};
  for (int i = 0; i < 2; ++i) {
    in.da[i] = da[i], in.df[i] = df[i];
    in.bore_ratio[i] = di[i] / (0.5 * (da[i] + df[i]));
    in.web_ratio[i] = 0.25, in.rim_thickness[i] = 5.0 * in.m_n;
    in.Ra_flank[i] = 0.6e-6, in.Rz_flank[i] = 4.8e-6, in.Rz_root[i] = 20e-6;
    in.mat[i] = kisssoft_18CrNiMo7_6();
  }
  in.accuracy_grade = 6, in.tip_relief = 2e-6, in.nu40 = 220e-6, in.f_ma = -1;
  in.K_A = 1.25, in.torque = 40953.0, in.speed = 1165.9 * RPM, in.K_Hbeta_given = 1.15;
  in.S_Hmin = 1.25, in.S_Fmin = 1.56;
  return in;
}

static void kisssoft_nrel5mw_stage3_helical(void **state) {
  (void)state;
  strength_input in = kisssoft_stage3();
  double NL[2] = {12255.788e6, 3096.199e6}; /* as printed */
  strength_result r;
  dogbox_error err;
  if (strength_rate(&in, NL, &r, &err)) fail_msg("%s", err.msg);
  /* geometry the rating uses */
  printed("eps_alpha", r.eps_alpha, 1.463, 3);
  printed("eps_beta", r.eps_beta, 1.421, 3);
  printed("z_n1", r.z_n[0], 25.037, 3);
  printed("z_n2", r.z_n[1], 99.104, 3);
  printed("v [m/s]", r.v, 20.83, 2);
  /* the report's load is 5000 kW at 1165.9 rpm; its torque is printed to
   * 0.1 N·m (1.2e-6 relative), so F_t = 2T/d_1 is checked to 2e-6 */
  near_rel("F_t [N]", r.F_t, 240064.4, 2e-6);
  /* ISO 6336-1 */
  printed("C_R", r.C_R, 0.898, 3);
  printed("c' [N/(mm um)]", r.c_prime * 1e-9, 13.832, 3);
  printed("c_gamma_alpha", r.c_gamma_alpha * 1e-9, 18.632, 3);
  printed("c_gamma_beta", r.c_gamma_beta * 1e-9, 15.837, 3);
  printed("resonance ratio N", r.N_res, 0.410, 3);
  printed("f_pb2 [um] (ISO 1328 table)", r.f_pb * 1e6, 15.90, 1);
  printed("f_falpha2 [um] (ISO 1328 table)", r.f_falpha * 1e6, 22.00, 2);
  printed("y_alpha [um]", r.y_alpha * 1e6, 1.2, 1);
  printed("K_v", r.K_v, 1.092, 3);
  printed("K_Hbeta (given)", r.K_Hbeta, 1.150, 3);
  /* K_Fβ = K_Hβ^N_F from b/h with the report's h = 30.562 mm gives 1.13653,
   * half a unit above the printed 1.136 (a depth of 30.7 mm, e.g. with the
   * tip and root allowances, gives 1.1364): checked to 1e-3 */
  near_rel("K_Fbeta", r.K_Fbeta, 1.136, 1e-3);
  printed("K_Halpha", r.K_Halpha, 1.069, 3);
  printed("K_Falpha", r.K_Falpha, 1.069, 3);
  /* ISO 6336-3, method B. KISSsoft's α_Fen and h_Fe differ from ISO
   * 6336-3's γ_e = (π/2 + 2x tan α_n)/z_n + inv α_n − inv α_en in one place:
   * they are reproduced to the printed digits, for both gears, when z_n in
   * the first term is z/cos³β (25.128) instead of the z/(cos²β_b cos β)
   * (25.037) that the same report prints and uses for d_en, s_Fn and ρ_F.
   * For a spur gear the two are equal (stage 1 below matches every digit).
   * Here that moves α_Fen by 0.016°/0.004°, h_Fe by 0.16 %/0.13 %, Y_S by
   * 0.06 % and σ_F0 by 0.09 %: those are checked to 0.02°, 0.2 %, 0.3 % and
   * 0.1 %. */
  const double YF[2] = {1.18, 1.24}, YS[2] = {2.28, 2.35}, aFen[2] = {23.89, 22.20};
  const double hF[2] = {14.06, 16.11}, sFn[2] = {31.18, 32.75}, rF[2] = {5.95, 5.39};
  const double qs[2] = {2.620, 3.036}, sF0[2] = {117.92, 127.69}, sF[2] = {195.64, 211.85};
  const double Yd[2] = {1.001, 1.005}, YNT[2] = {0.850, 0.870}, sFP[2] = {408.43, 419.69};
  const double SF[2] = {3.26, 3.09};
  for (int i = 0; i < 2; ++i) {
    printed("Y_F", r.Y_F[i], YF[i], 2);
    printed("s_Fn [mm]", r.s_Fn[i] * 1e3, sFn[i], 2);
    printed("rho_F [mm]", r.rho_F[i] * 1e3, rF[i], 2);
    printed("q_s", r.q_s[i], qs[i], 3);
    if (fabs(r.alpha_Fen[i] / DEG - aFen[i]) > 0.02)
      fail_msg("gear %d: alpha_Fen %.4f deg, KISSsoft %.2f", i, r.alpha_Fen[i] / DEG, aFen[i]);
    near_rel("h_Fe (KISSsoft's gamma_e)", r.h_Fe[i] * 1e3, hF[i], 2e-3);
    near_rel("Y_S (KISSsoft's gamma_e)", r.Y_S[i], YS[i], 3e-3);
    near_rel("sigma_F0 (KISSsoft's gamma_e)", r.sigma_F0[i] * 1e-6, sF0[i], 1e-3);
    near_rel("sigma_F (KISSsoft's gamma_e)", r.sigma_F[i] * 1e-6, sF[i], 1e-3);
    printed("Y_deltarelT", r.Y_deltarelT[i], Yd[i], 3);
    printed("Y_RrelT", r.Y_RrelT[i], 0.957, 3);
    printed("Y_X", r.Y_X[i], 0.910, 3);
    printed("Y_NT", r.Y_NT[i], YNT[i], 3);
    printed("sigma_FP [MPa]", r.sigma_FP[i] * 1e-6, sFP[i], 2);
    printed("S_F", r.S_F[i], SF[i], 2);
    printed("Y_B", r.Y_B[i], 1.00, 2);
  }
  printed("Y_beta", r.Y_beta, 0.917, 3);
  printed("Y_DT", r.Y_DT, 1.000, 3);
  printed("Y_ST", r.Y_ST, 2.00, 2);
  /* ISO 6336-2 */
  printed("Z_H", r.Z_H, 2.307, 3);
  printed("Z_E", r.Z_E * 1e-3, 189.812, 3);
  printed("Z_eps", r.Z_eps, 0.827, 3);
  printed("Z_beta", r.Z_beta, 1.008, 3);
  printed("sigma_H0 [MPa]", r.sigma_H0 * 1e-6, 570.79, 2);
  /* σ_H carries K_v·K_Hα, which agree to their 4 printed digits only */
  near_rel("sigma_H [MPa]", r.sigma_H[0] * 1e-6, 739.61, 2e-4);
  printed("Z_L", r.Z_L, 1.020, 3);
  printed("Z_v", r.Z_v, 1.022, 3);
  printed("Z_R", r.Z_R, 1.007, 3);
  const double ZNT[2] = {0.850, 0.881}, sHP[2] = {1070.64, 1109.85}, SH[2] = {1.81, 1.88};
  for (int i = 0; i < 2; ++i) {
    printed("Z_B/Z_D", r.Z_BD[i], 1.00, 2);
    printed("Z_W", r.Z_W[i], 1.000, 3);
    printed("Z_X", r.Z_X[i], 1.000, 3);
    printed("Z_NT", r.Z_NT[i], ZNT[i], 3);
    /* the wheel's σ_HP comes out 0.006 MPa (6e-6 relative) below the
     * printed 1109.85 while the pinion's, with the same Z_L·Z_v·Z_R, is
     * within its digit: checked to 1e-5 */
    near_rel("sigma_HP [MPa]", r.sigma_HP[i] * 1e-6, sHP[i], 1e-5);
    printed("S_H", r.S_H[i], SH[i], 2);
  }
}

/* The two planetary stages share their sun–planet setup: spur, α_n 20°,
 * rack 1.25/0.38/1.0, grade 6, 18CrNiMo7-6 both, R_a 0.6 / R_z 4.8 µm flank
 * and R_z 20 µm root, C_a 2 µm, ν40 220 mm²/s, the blank of "gear body
 * coefficient C_R 0.862 (b_s/b 0.250)", i.e. s_R/m_n 3.5, K_A 1.25, S_Hmin
 * 1.25, S_Fmin 1.56, the sun torque shared by 3 planets at the sun's speed
 * relative to the carrier, K_v and K_Hβ as the report gives them. The sun is
 * gear 0 as in the report. */
typedef struct {
  double m_n;
  int z[2];
  double x[2], a, b, da[2], df[2];   /* m */
  double sun_torque, n_sun, n_carrier; /* N·m, rpm */
  double K_v, K_Hbeta;
} kisssoft_sun_planet;

static strength_input kisssoft_sun_planet_input(const kisssoft_sun_planet *k) {
  strength_input in;
  memset(&in, 0, sizeof in);
  in.m_n = k->m_n, in.alpha_n = 20 * DEG, in.beta = 0.0;
  in.a = k->a, in.b = k->b, in.hf_P = 1.25, in.rho_fP = 0.38;
  for (int i = 0; i < 2; ++i) {
    in.z[i] = k->z[i], in.x[i] = k->x[i], in.da[i] = k->da[i], in.df[i] = k->df[i];
    in.web_ratio[i] = 0.25, in.rim_thickness[i] = 3.5 * in.m_n;
    in.Ra_flank[i] = 0.6e-6, in.Rz_flank[i] = 4.8e-6, in.Rz_root[i] = 20e-6;
    in.mat[i] = kisssoft_18CrNiMo7_6();
  }
  in.accuracy_grade = 6, in.tip_relief = 2e-6, in.nu40 = 220e-6, in.f_ma = -1;
  in.K_A = 1.25, in.torque = k->sun_torque / 3.0, in.speed = (k->n_sun - k->n_carrier) * RPM;
  in.K_v_given = k->K_v, in.K_Hbeta_given = k->K_Hbeta;
  in.S_Hmin = 1.25, in.S_Fmin = 1.56;
  return in;
}

/* The printed tooth-root block of both gears, each value to its digit;
 * sF0_rel > 0 checks that gear's σ_F0 to that relative tolerance instead. */
typedef struct {
  double YF[2], YS[2], hF[2], aFen[2], sFn[2], rF[2]; /* mm, deg */
  double hFs[2], sFs[2], rFs[2];                      /* /m_n */
  double sF0[2], sF0_rel[2];                          /* MPa */
  double Yd[2], YX, YNT[2];
} kisssoft_root;

static void kisssoft_check_root(const strength_result *r, double m_n, const kisssoft_root *w) {
  for (int i = 0; i < 2; ++i) {
    printed("Y_F", r->Y_F[i], w->YF[i], 2);
    printed("Y_S", r->Y_S[i], w->YS[i], 2);
    printed("h_Fe [mm]", r->h_Fe[i] * 1e3, w->hF[i], 2);
    printed("alpha_Fen [deg]", r->alpha_Fen[i] / DEG, w->aFen[i], 2);
    printed("s_Fn [mm]", r->s_Fn[i] * 1e3, w->sFn[i], 2);
    printed("rho_F [mm]", r->rho_F[i] * 1e3, w->rF[i], 2);
    printed("h_Fe/m_n", r->h_Fe[i] / m_n, w->hFs[i], 3);
    printed("s_Fn/m_n", r->s_Fn[i] / m_n, w->sFs[i], 3);
    printed("rho_F/m_n", r->rho_F[i] / m_n, w->rFs[i], 3);
    if (w->sF0_rel[i] > 0) near_rel("sigma_F0 [MPa]", r->sigma_F0[i] * 1e-6, w->sF0[i], w->sF0_rel[i]);
    else printed("sigma_F0 [MPa]", r->sigma_F0[i] * 1e-6, w->sF0[i], 2);
    printed("Y_deltarelT", r->Y_deltarelT[i], w->Yd[i], 3);
    printed("Y_RrelT", r->Y_RrelT[i], 0.957, 3);
    printed("Y_X", r->Y_X[i], w->YX, 3);
    printed("Y_NT", r->Y_NT[i], w->YNT[i], 3);
    printed("Z_X", r->Z_X[i], 1.000, 3);
  }
}

/* Stage 1, the spur planetary stage: m_n 45, z 19 (sun)/17 (planet),
 * x 0.6170/0.8021, a 863 (tips as printed), b 491; sun torque 999 650.9 N·m,
 * sun 47.8 rpm and carrier 12.1 rpm (35.7 rpm relative), K_v 1.01 and K_Hβ
 * 1.15 given (u = 17/19). The report's σ_F and S_F carry the planetary mesh
 * load factor K_γ and the planet's alternating-bending Y_M, which dogbox's
 * one-mesh pairs do not have; they are not compared. */
static void kisssoft_nrel5mw_stage1_spur(void **state) {
  (void)state;
  const kisssoft_sun_planet k = {45e-3, {19, 17}, {0.6170, 0.8021}, 0.863, 0.491,
                                 {978.808e-3, 905.470e-3}, {798.030e-3, 724.692e-3},
                                 999650.9, 47.8, 12.1, 1.01, 1.15};
  strength_input in = kisssoft_sun_planet_input(&k);
  double NL[2] = {1124.7e6, 419.0e6};
  strength_result r;
  dogbox_error err;
  if (strength_rate(&in, NL, &r, &err)) fail_msg("%s", err.msg);
  printed("eps_alpha", r.eps_alpha, 1.115, 3);
  printed("C_R", r.C_R, 0.862, 3);
  printed("c' [N/(mm um)]", r.c_prime * 1e-9, 12.362, 3);
  printed("c_gamma_alpha", r.c_gamma_alpha * 1e-9, 13.426, 3);
  printed("c_gamma_beta", r.c_gamma_beta * 1e-9, 11.412, 3);
  /* the sun torque is printed to 0.1 N·m (5e-8 relative) */
  near_rel("F_t [N]", r.F_t, 779454.877, 1e-7);
  printed("v [m/s]", r.v, 1.60, 2);
  printed("K_Fbeta", r.K_Fbeta, 1.12, 2);
  printed("K_Halpha", r.K_Halpha, 1.00, 2);
  printed("K_Falpha", r.K_Falpha, 1.00, 2);
  /* the planet's σ_F0 is 108.9466 here: 0.0066 above the printed 108.94, a
   * 6e-5 relative difference left by the printed digits of Y_F·Y_S's
   * inputs; checked to 1e-4 */
  const kisssoft_root w = {{1.56, 1.44}, {2.06, 2.14}, {64.83, 65.24}, {30.75, 33.33},
                           {101.18, 104.13}, {18.12, 17.19}, {1.441, 1.450}, {2.248, 2.314},
                           {0.403, 0.382}, {113.46, 108.94}, {0, 1e-4}, {1.003, 1.005}, 0.800,
                           {0.888, 0.906}};
  kisssoft_check_root(&r, in.m_n, &w);
  for (int i = 0; i < 2; ++i) printed("Y_B", r.Y_B[i], 1.00, 2);
  printed("Y_beta", r.Y_beta, 1.00, 2);
  printed("Z_H", r.Z_H, 2.06, 2);
  printed("Z_E", r.Z_E * 1e-3, 189.81, 2);
  printed("Z_eps", r.Z_eps, 0.981, 3);
  printed("Z_B (sun)", r.Z_BD[0], 1.04, 2);
  printed("Z_D (planet)", r.Z_BD[1], 1.05, 2);
  printed("sigma_H0 [MPa]", r.sigma_H0 * 1e-6, 759.92, 2);
  printed("Z_L", r.Z_L, 1.020, 3);
  printed("Z_v", r.Z_v, 0.961, 3);
  printed("Z_R", r.Z_R, 1.024, 3);
  printed("Z_NT (sun)", r.Z_NT[0], 0.909, 3);
  printed("Z_NT (planet)", r.Z_NT[1], 0.937, 3);
}

/* Stage 2, the second spur planetary stage: m_n 21, z 18 (sun)/36 (planet),
 * x 0.3890/0.5039, a 584 (tips as printed), b 550, sun torque 162 105.5 N·m,
 * sun 294.5 rpm and carrier 47.8 rpm (246.7 rpm relative). K_v and K_Hβ are
 * the report's (1.06, 2.06 for this mesh) but only the factors that do not
 * depend on them are compared; σ_F, S_F again carry K_γ and Y_M. */
static void kisssoft_nrel5mw_stage2_spur(void **state) {
  (void)state;
  const kisssoft_sun_planet k = {21e-3, {18, 36}, {0.3890, 0.5039}, 0.584, 0.550,
                                 {432.838e-3, 815.663e-3}, {341.838e-3, 724.663e-3},
                                 162105.5, 294.5, 47.8, 1.06, 2.06};
  strength_input in = kisssoft_sun_planet_input(&k);
  double NL[2] = {7782.3e6, 1297.1e6};
  strength_result r;
  dogbox_error err;
  if (strength_rate(&in, NL, &r, &err)) fail_msg("%s", err.msg);
  printed("eps_alpha", r.eps_alpha, 1.370, 3);
  near_rel("F_t [N]", r.F_t, 285900.438, 1e-6); /* torque printed to 0.1 N·m */
  printed("v [m/s]", r.v, 4.88, 2);
  printed("C_R", r.C_R, 0.862, 3);
  /* s_R/m_n 3.5 is inferred from the printed C_R 0.862; c' comes out
   * 12.2405, 4e-5 above the printed 12.240 (stage 1, same blank, is within
   * its digit): the stiffnesses are checked to 1e-4 */
  near_rel("c' [N/(mm um)]", r.c_prime * 1e-9, 12.240, 1e-4);
  near_rel("c_gamma_alpha", r.c_gamma_alpha * 1e-9, 15.640, 1e-4);
  near_rel("c_gamma_beta", r.c_gamma_beta * 1e-9, 13.294, 1e-4);
  printed("K_Fbeta", r.K_Fbeta, 1.94, 2);
  const kisssoft_root w = {{1.47, 1.38}, {2.04, 2.18}, {24.33, 25.73}, {25.74, 24.68},
                           {44.78, 47.70}, {9.52, 8.69}, {1.159, 1.225}, {2.132, 2.271},
                           {0.453, 0.414}, {73.95, 74.21}, {0, 0}, {0.999, 1.002}, 0.840,
                           {0.854, 0.886}};
  kisssoft_check_root(&r, in.m_n, &w);
  const double ZNT[2] = {0.857, 0.905};
  for (int i = 0; i < 2; ++i) printed("Z_NT", r.Z_NT[i], ZNT[i], 3);
  printed("Z_H", r.Z_H, 2.25, 2);
  printed("Z_E", r.Z_E * 1e-3, 189.81, 2);
  printed("Z_eps", r.Z_eps, 0.936, 3);
  printed("Z_B (sun)", r.Z_BD[0], 1.08, 2);
  printed("Z_D (planet)", r.Z_BD[1], 1.00, 2);
  /* 573.3946: 0.0004 MPa below the lowest value that prints as 573.40;
   * checked to 1e-5 of the printed value */
  near_rel("sigma_H0 [MPa]", r.sigma_H0 * 1e-6, 573.40, 1e-5);
  printed("Z_L", r.Z_L, 1.020, 3);
  printed("Z_v", r.Z_v, 0.982, 3);
  printed("Z_R", r.Z_R, 1.007, 3);
}

/* A spur pair of geartooth, rated with CALMAX-like through-hardened steel. */
static strength_material calmax(void) {
  strength_material m = {0};
  snprintf(m.name, sizeof m.name, "CALMAX");
  m.family = STRENGTH_FAMILY_V;
  m.sigma_Hlim = 2.213 * 390 * 1e6 + 260e6, m.sigma_Flim = 0.358 * 390 * 1e6 + 231e6;
  m.E = 194e9, m.nu = 0.3, m.yield = 1400e6, m.hardness_HV = 595, m.life_factor_1e10 = 0.85;
  return m;
}

static geartooth_pair spur(double m, int z1, int z2, double x1, double x2, double rho) {
  geartooth_pair_params p = {m, {z1, z2}, {x1, x2}, {20 * DEG, 1.0, 1.25, rho}, 0, {0, 0}};
  geartooth_limits l = {0.2 * m, 1.1, 0.05 * m, 0.1e-3, 0.02e-3};
  geartooth_pair g;
  dogbox_error e;
  if (geartooth_pair_make(&p, &l, &g, &e)) fail_msg("%s", e.msg);
  return g;
}

static strength_input spur_input(const geartooth_pair *g) {
  strength_input in;
  memset(&in, 0, sizeof in);
  strength_input_from_geartooth(g, &in);
  in.b = 12e-3;
  for (int i = 0; i < 2; ++i) {
    in.Ra_flank[i] = 0.4e-6, in.Rz_root[i] = 3e-6;
    in.mat[i] = calmax();
  }
  in.accuracy_grade = 6, in.tip_relief = -1, in.nu40 = 100e-6, in.f_ma = -1;
  in.K_A = 1.25, in.torque = 48.5 * 76.0 / 32.0, in.speed = 6900 * 32.0 / 76.0 * RPM;
  in.S_Hmin = 1.0, in.S_Fmin = 1.4;
  return in;
}

/* ISO's pinion is the gear with fewer teeth, whichever one drives: the same
 * pair rated with its gears in the other order (an overdrive pair such as the
 * default car's 29:26) gives the same pair factors and the per-gear ones
 * swapped. c'_th, the K_Hβ shaft term and Z_W are fitted on the pinion. */
static void rating_independent_of_gear_order(void **state) {
  (void)state;
  geartooth_pair g = spur(2.2727e-3, 26, 29, 0.2, -0.2, 0.38);
  strength_input a = spur_input(&g), b = a;
  a.mat[1].hardness_HV = 420, a.mat[1].family = STRENGTH_FAMILY_V; /* Z_W of a softer wheel */
  a.mat[1].sigma_Hlim = 1000e6;
  b = a;
  for (int i = 0; i < 2; ++i) {
    b.z[i] = a.z[1 - i], b.x[i] = a.x[1 - i], b.da[i] = a.da[1 - i], b.df[i] = a.df[1 - i];
    b.mat[i] = a.mat[1 - i], b.bore_ratio[i] = a.bore_ratio[1 - i];
  }
  b.torque = a.torque * a.z[1] / a.z[0], b.speed = a.speed * a.z[0] / a.z[1];
  double NLa[2] = {1e7, 1e7 * a.z[0] / a.z[1]}, NLb[2] = {NLa[1], NLa[0]};
  strength_result ra, rb;
  dogbox_error e;
  if (strength_rate(&a, NLa, &ra, &e) || strength_rate(&b, NLb, &rb, &e)) fail_msg("%s", e.msg);
  const struct { const char *n; double x, y; } pair[] = {
      {"c'", ra.c_prime, rb.c_prime},   {"K_v", ra.K_v, rb.K_v},
      {"K_Hbeta", ra.K_Hbeta, rb.K_Hbeta}, {"K_Halpha", ra.K_Halpha, rb.K_Halpha},
      {"sigma_H0", ra.sigma_H0, rb.sigma_H0}, {"F_t", ra.F_t, rb.F_t}, {"v", ra.v, rb.v}};
  for (size_t k = 0; k < sizeof pair / sizeof *pair; ++k) near_rel(pair[k].n, pair[k].y, pair[k].x, 1e-12);
  for (int i = 0; i < 2; ++i) {
    near_rel("Z_W", rb.Z_W[1 - i], ra.Z_W[i], 1e-12);
    near_rel("S_H", rb.S_H[1 - i], ra.S_H[i], 1e-12);
    near_rel("S_F", rb.S_F[1 - i], ra.S_F[i], 1e-12);
    near_rel("sigma_F0", rb.sigma_F0[1 - i], ra.sigma_F0[i], 1e-12);
  }
  assert_true(ra.Z_W[1] > 1.0); /* the softer wheel, the larger gear (29 teeth), gains */
}

/* ISO 6336-3 6.2 states the G/H/ϑ iteration IS the 30° tangent of the
 * trochoid that the rack tip radius generates; geartooth builds that trochoid
 * exactly. The chord s_Fn must agree to 1e-9 m and ρ_F to 1e-3 relative
 * (second differences). */
static void root_method_b_equals_trochoid(void **state) {
  (void)state;
  const struct {
    double m, x1, x2, rho;
    int z1, z2;
  } c[] = {{2.5e-3, 0.0, 0.0, 0.38, 20, 40}, {2.2e-3, 0.3, -0.3, 0.38, 14, 36},
           {2.0e-3, -0.2, 0.2, 0.25, 25, 30}, {3e-3, 0.5, 0.1, 0.38, 17, 60}};
  for (size_t k = 0; k < sizeof c / sizeof *c; ++k) {
    geartooth_pair g = spur(c[k].m, c[k].z1, c[k].z2, c[k].x1, c[k].x2, c[k].rho);
    strength_input in = spur_input(&g);
    for (int i = 0; i < 2; ++i) {
      double sFn, hFe, rF, aF, sT, rT;
      dogbox_error e;
      if (strength_root_method_b(&in, i, &sFn, &hFe, &rF, &aF, &e)) fail_msg("%s", e.msg);
      if (strength_root_on_trochoid(&g, i, &sT, &rT, &e)) fail_msg("%s", e.msg);
      if (fabs(sFn - sT) > 1e-9)
        fail_msg("case %zu gear %d: s_Fn method B %.9g m, trochoid %.9g m", k, i, sFn, sT);
      near_rel("rho_F method B vs trochoid", rF, rT, 1e-3);
      assert_true(hFe > 0 && hFe < 2.25 * c[k].m);
    }
  }
}

/* s_Fn and ρ_F of the DIN 3990-3 / ISO 6336-3 method B root (same G/H/ϑ
 * construction) against an independent implementation: hanslhansl/din3990,
 * tests/test_1.py, which prints for m_n 4, z 19/104, x 0.5/0.15, rack
 * h_fP 1.25, ρ_fP 0.25: s_Fn 8.748743355951145 / 9.239504610725831 mm,
 * ρ_F 1.3161477577049423 / 1.325999192893118 mm. Not a published worked
 * example: a second program's output. Its ϑ (48.10260415904784° for the
 * pinion) is the 5th fixed-point iterate, 3.6e-4° short of the fixed point
 * (ours is iterated to 1e-14 rad), which moves s_Fn by 5e-5 relative; so the
 * tolerance is 1e-4. */
static void root_against_din3990_program(void **state) {
  (void)state;
  geartooth_pair_params p = {4e-3, {19, 104}, {0.5, 0.15}, {20 * DEG, 1.0, 1.25, 0.25}, 0, {0, 0}};
  geartooth_limits l = {0.1e-3, 1.0, 0.0, 0.0, 0.0};
  geartooth_pair g;
  dogbox_error ge;
  if (geartooth_pair_make(&p, &l, &g, &ge)) fail_msg("%s", ge.msg);
  strength_input in = spur_input(&g);
  const double sFn_ref[2] = {8.748743355951145e-3, 9.239504610725831e-3};
  const double rF_ref[2] = {1.3161477577049423e-3, 1.325999192893118e-3};
  for (int i = 0; i < 2; ++i) {
    double sFn, hFe, rF, aF;
    dogbox_error e;
    if (strength_root_method_b(&in, i, &sFn, &hFe, &rF, &aF, &e)) fail_msg("%s", e.msg);
    near_rel("s_Fn (din3990 program)", sFn, sFn_ref[i], 1e-4);
    near_rel("rho_F (din3990 program)", rF, rF_ref[i], 1e-4);
  }
}

/* h_Fe and α_Fen are geometry too: the load at the outer point of single
 * contact acts along the involute's normal (tangent to the base circle); where
 * that line meets the tooth centre line, its height above the chord of the
 * 30° tangent points is h_Fe, and its angle to the normal of the centre line
 * is α_Fen. Built here from geartooth's flank and trochoid, with no ISO 6336
 * formula, to 1e-9 m and 1e-9 rad. */
static void bending_arm_from_geometry(void **state) {
  (void)state;
  const struct {
    double m, x1, x2;
    int z1, z2;
  } c[] = {{2.5e-3, 0.0, 0.0, 20, 40}, {2.2e-3, 0.3, -0.3, 14, 36}, {3e-3, 0.5, 0.1, 17, 60}};
  for (size_t k = 0; k < sizeof c / sizeof *c; ++k) {
    geartooth_pair g = spur(c[k].m, c[k].z1, c[k].z2, c[k].x1, c[k].x2, 0.38);
    strength_input in = spur_input(&g);
    for (int i = 0; i < 2; ++i) {
      double sFn, hFe, rF, aF, sT, rT;
      dogbox_error e;
      if (strength_root_method_b(&in, i, &sFn, &hFe, &rF, &aF, &e)) fail_msg("%s", e.msg);
      if (strength_root_on_trochoid(&g, i, &sT, &rT, &e)) fail_msg("%s", e.msg);
      geartooth_profile pr;
      dogbox_error ge;
      if (geartooth_profile_make(&g, i, &pr, &ge)) fail_msg("%s", ge.msg);
      /* outer point of single contact: one base pitch inside the mate's
       * first contact, from the tip of this gear along the line of action */
      double rb = g.g[i].db / 2, ra = g.g[i].da / 2;
      double L = sqrt(ra * ra - rb * rb) - g.pb * (g.eps_alpha - 1.0);
      double ren = hypot(rb, L), aen = acos(rb / ren);
      double psiP = geartooth_flank_psi(&pr, ren);
      double xP = ren * sin(psiP), yP = ren * cos(psiP);
      /* the normal at P touches the base circle at ψ_T = ψ_P − α_en */
      double psiT = psiP - aen, xT = rb * sin(psiT), yT = rb * cos(psiT);
      double yI = yP - xP * (yT - yP) / (xT - xP); /* meets x = 0 */
      double aload = atan2(fabs(yT - yP), fabs(xT - xP));
      /* the chord's height: the 30° point on the fillet */
      double lo = pr.t_root, hi = pr.t_form, r, psi;
      geartooth_fillet_point(&pr, lo, &r, &psi);
      double wlo = 2 * r * sin(psi) - sT;
      for (int it = 0; it < 200; ++it) { /* bisection on the chord half-width */
        double mid = 0.5 * (lo + hi);
        geartooth_fillet_point(&pr, mid, &r, &psi);
        if ((2 * r * sin(psi) - sT) * wlo > 0) lo = mid; else hi = mid;
      }
      geartooth_fillet_point(&pr, 0.5 * (lo + hi), &r, &psi);
      double yC = r * cos(psi);
      if (fabs((yI - yC) - hFe) > 1e-9)
        fail_msg("case %zu gear %d: h_Fe method B %.9g m, geometry %.9g m", k, i, hFe, yI - yC);
      if (fabs(aload - aF) > 1e-9)
        fail_msg("case %zu gear %d: alpha_Fen method B %.9g rad, geometry %.9g rad", k, i, aF, aload);
    }
  }
}

/* Y_F, Y_S of a standard 20° spur gear lie where ISO 6336-3 Figure 2/3 charts
 * put them; the ratio Y_F·Y_S falls with x (a thicker root). */
static void bending_factors_plausible(void **state) {
  (void)state;
  geartooth_pair g = spur(2.5e-3, 20, 40, 0.0, 0.0, 0.38);
  strength_input in = spur_input(&g);
  strength_result r;
  dogbox_error e;
  if (strength_rate(&in, NULL, &r, &e)) fail_msg("%s", e.msg);
  assert_true(r.Y_F[0] > 1.1 && r.Y_F[0] < 1.8);
  assert_true(r.Y_S[0] > 1.7 && r.Y_S[0] < 2.3);
  assert_true(r.q_s[0] >= 1.0 && r.q_s[0] < 8.0);
  geartooth_pair g2 = spur(2.5e-3, 20, 40, 0.4, -0.4, 0.38);
  strength_input in2 = spur_input(&g2);
  strength_result r2;
  if (strength_rate(&in2, NULL, &r2, &e)) fail_msg("%s", e.msg);
  assert_true(r2.Y_F[0] * r2.Y_S[0] < r.Y_F[0] * r.Y_S[0]);
  assert_true(r2.Y_F[1] * r2.Y_S[1] > r.Y_F[1] * r.Y_S[1]);
}

/* σ_F0 = F_t/(b m_n) Y_F Y_S ...: with the same F_t and a geometry scaled by
 * k (Y_F, Y_S unchanged), σ_F0·b·m_n stays constant to rounding. */
static void sigma_F0_scales_with_b_m(void **state) {
  (void)state;
  geartooth_pair g = spur(2.5e-3, 19, 32, 0.2, -0.2, 0.38);
  strength_input in = spur_input(&g);
  strength_result r0, r1;
  dogbox_error e;
  if (strength_rate(&in, NULL, &r0, &e)) fail_msg("%s", e.msg);
  const double ks[] = {0.6, 1.7, 3.0}, kb[] = {2.0, 0.5, 1.3};
  for (int j = 0; j < 3; ++j) {
    strength_input s = in;
    double k = ks[j];
    s.m_n *= k, s.a *= k, s.da[0] *= k, s.da[1] *= k, s.df[0] *= k, s.df[1] *= k;
    s.b *= kb[j];
    s.torque *= k; /* F_t = 2T/d1 unchanged */
    if (strength_rate(&s, NULL, &r1, &e)) fail_msg("%s", e.msg);
    for (int i = 0; i < 2; ++i)
      near_rel("sigma_F0 b m", r1.sigma_F0[i] * s.b * s.m_n, r0.sigma_F0[i] * in.b * in.m_n, 1e-12);
  }
}

static void safeties_fall_with_torque(void **state) {
  (void)state;
  geartooth_pair g = spur(2.2e-3, 14, 36, 0.3, -0.3, 0.38);
  strength_input in = spur_input(&g);
  double prevH = INFINITY, prevF = INFINITY;
  for (double T = 20; T <= 400; T *= 1.5) {
    in.torque = T;
    strength_result r;
    dogbox_error e;
    double NL[2] = {1e7, 1e7 * 14 / 36.0};
    if (strength_rate(&in, NL, &r, &e)) fail_msg("%s", e.msg);
    double sh = fmin(r.S_H[0], r.S_H[1]), sf = fmin(r.S_F[0], r.S_F[1]);
    if (!(sh < prevH && sf < prevF)) fail_msg("T = %g N·m: S_H %g (before %g), S_F %g (before %g)", T, sh, prevH, sf, prevF);
    prevH = sh, prevF = sf;
  }
}

/* A spectrum of one level: Miner's safety is the single-level safety at the
 * same number of cycles, and the damage is N_L over the cycles to failure. */
static void miner_constant_spectrum_is_single_level(void **state) {
  (void)state;
  geartooth_pair g = spur(2.2e-3, 16, 33, 0.25, -0.25, 0.38);
  strength_input in = spur_input(&g);
  const double revs[] = {3e4, 2e6, 4e7, 5e8};
  for (size_t k = 0; k < 4; ++k) {
    strength_bin bin = {in.torque, in.speed, revs[k]};
    strength_life L;
    dogbox_error e;
    if (strength_miner(&in, &bin, 1, 1.0, &L, &e)) fail_msg("%s", e.msg);
    double NL[2] = {revs[k], revs[k] * 16 / 33.0};
    strength_result r;
    if (strength_rate(&in, NL, &r, &e)) fail_msg("%s", e.msg);
    for (int i = 0; i < 2; ++i) {
      near_rel("Miner S_H = single-level S_H", L.S_H[i], r.S_H[i], 1e-9);
      near_rel("Miner S_F = single-level S_F", L.S_F[i], r.S_F[i], 1e-9);
    }
    /* the same spectrum split into 4 equal bins gives the same damage */
    strength_bin four[4] = {bin, bin, bin, bin};
    for (int j = 0; j < 4; ++j) four[j].revolutions = revs[k] / 4;
    strength_life L4;
    if (strength_miner(&in, four, 4, 1.0, &L4, &e)) fail_msg("%s", e.msg);
    for (int c = 0; c < 2; ++c)
      for (int i = 0; i < 2; ++i) near_rel("damage, 1 bin vs 4", L4.damage[c][i], L.damage[c][i], 1e-12);
  }
}

/* The life factor lines pass through the points of ISO 6336-2 Table 2 and
 * ISO 6336-3 Table 3, and S-N inversion returns the cycles it started from. */
static void life_factors_and_sn(void **state) {
  (void)state;
  strength_material v = calmax(), eh = eh_1500();
  near_rel("Z_NT V at 1e5", strength_life_factor(&v, 'H', 1e5), 1.6, 1e-12);
  near_rel("Z_NT V at 5e7", strength_life_factor(&v, 'H', 5e7), 1.0, 1e-12);
  near_rel("Z_NT V at 1e10", strength_life_factor(&v, 'H', 1e10), 0.85, 1e-12);
  near_rel("Y_NT V at 1e4", strength_life_factor(&v, 'F', 1e4), 2.5, 1e-12);
  near_rel("Y_NT V at 3e6", strength_life_factor(&v, 'F', 3e6), 1.0, 1e-12);
  near_rel("Y_NT Eh at 1e3", strength_life_factor(&eh, 'F', 1e3), 2.5, 1e-12);
  v.pitting_permitted = 1;
  near_rel("Z_NT V (pitting permitted) at 1e7", strength_life_factor(&v, 'H', 1e7), 1.3, 1e-12);
  near_rel("Z_NT V (pitting permitted) at 1e9", strength_life_factor(&v, 'H', 1e9), 1.0, 1e-12);
  geartooth_pair g = spur(2.5e-3, 20, 40, 0, 0, 0.38);
  strength_input in = spur_input(&g);
  strength_result r;
  dogbox_error e;
  if (strength_rate(&in, NULL, &r, &e)) fail_msg("%s", e.msg);
  const double Ns[] = {2e5, 3e6, 7e7, 2e9};
  for (int k = 0; k < 4; ++k)
    for (int c = 0; c < 2; ++c) {
      char cr = c ? 'F' : 'H';
      double s = strength_sigma_G(&in, &r, 0, cr, Ns[k]);
      near_rel("S-N inversion", strength_cycles_to_failure(&in, &r, 0, cr, s), Ns[k], 1e-8);
    }
  assert_true(isinf(strength_cycles_to_failure(&in, &r, 0, 'H', 0.5 * strength_sigma_G(&in, &r, 0, 'H', 1e10))));
}

/* ASTM E140-12 Table 1 rows, and the CALMAX hardness (54-56 HRC) outside the
 * ISO 6336-5 ME line for through-hardened alloy steel (HV 200..390). */
static void materials_and_hardness(void **state) {
  (void)state;
  near_rel("HRC 55 -> HV (ASTM E140: 595)", strength_hrc_to_hv(55), 595, 1e-12);
  near_rel("HRC 40 -> HV (392)", strength_hrc_to_hv(40), 392, 1e-12);
  near_rel("HV 513 -> HRC (50)", strength_hv_to_hrc(513), 50, 1e-12);
  assert_true(isnan(strength_hrc_to_hv(70)));
  strength_iso5_line H = {"through_hardened_wrought_alloy", "ME", 'H', 2.213e6, 260e6, 200, 390};
  double s, hv;
  char note[256];
  dogbox_error e;
  assert_int_equal(strength_iso5_limit(&H, 300, STRENGTH_HARDNESS_STRICT, &s, &hv, note, sizeof note, &e), 0);
  near_rel("sigma_Hlim at HV 300", s, 2.213e6 * 300 + 260e6, 1e-12);
  assert_int_equal(strength_iso5_limit(&H, 595, STRENGTH_HARDNESS_DIAGRAM_MAX, &s, &hv, note, sizeof note, &e), 0);
  near_rel("CALMAX: sigma_Hlim at the diagram's highest hardness", s, 2.213e6 * 390 + 260e6, 1e-12);
  assert_true(hv == 390 && strstr(note, "highest") != NULL);
  assert_int_equal(strength_iso5_limit(&H, 595, STRENGTH_HARDNESS_EXTRAPOLATE, &s, &hv, note, sizeof note, &e), 0);
  near_rel("CALMAX: extrapolated", s, 2.213e6 * 595 + 260e6, 1e-12);
  assert_true(strstr(note, "extrapolated") != NULL);
  assert_int_equal(strength_iso5_limit(&H, 595, STRENGTH_HARDNESS_STRICT, &s, &hv, note, sizeof note, &e), DOGBOX_BAD_INPUT);
  assert_non_null(strstr(e.msg, "outside"));
  assert_int_equal(strength_iso5_limit(&H, 150, STRENGTH_HARDNESS_DIAGRAM_MAX, &s, &hv, note, sizeof note, &e), DOGBOX_BAD_INPUT);
}

/* The width found is the smallest meeting the safeties: 1 µm less fails. */
static void width_sizing(void **state) {
  (void)state;
  geartooth_pair g = spur(2.2e-3, 14, 36, 0.3, -0.3, 0.38);
  strength_input in = spur_input(&g);
  in.torque *= 0.5;
  strength_bin bins[3] = {{in.torque, in.speed, 2e6}, {0.6 * in.torque, 0.8 * in.speed, 5e6},
                          {0.3 * in.torque, 0.5 * in.speed, 1e7}};
  double b;
  dogbox_error e;
  if (strength_size_width(&in, bins, 3, 1.5, 2e-3, 60e-3, &b, &e)) fail_msg("%s", e.msg);
  strength_life L;
  in.b = b;
  if (strength_miner(&in, bins, 3, 1.5, &L, &e)) fail_msg("%s", e.msg);
  double s = fmin(fmin(L.S_H[0], L.S_H[1]) / in.S_Hmin, fmin(L.S_F[0], L.S_F[1]) / in.S_Fmin);
  assert_true(s >= 1.0 && s < 1.001);
  in.b = b - 2e-6;
  if (strength_miner(&in, bins, 3, 1.5, &L, &e)) fail_msg("%s", e.msg);
  s = fmin(fmin(L.S_H[0], L.S_H[1]) / in.S_Hmin, fmin(L.S_F[0], L.S_F[1]) / in.S_Fmin);
  assert_true(s < 1.0);
  assert_int_equal(strength_size_width(&in, bins, 3, 1e6, 2e-3, 3e-3, &b, &e), DOGBOX_NO_SOLUTION);
  assert_non_null(strstr(e.msg, "does not reach"));
}

/* The best x1 beats every point of the 0.01 grid (which strength_best_x1
 * searches only near its coarse 0.1 grid's best) by at least 1e-9 of the
 * safety, lies within one grid step of the grid's best, and passes
 * geartooth's checks; with one load level and with a three-bin spectrum. */
static void best_profile_shift(void **state) {
  (void)state;
  geartooth_pair g = spur(2.2e-3, 16, 33, 0.0, 0.0, 0.38);
  strength_input in = spur_input(&g);
  geartooth_limits lim = {0.2 * 2.2e-3, 1.1, 0.05 * 2.2e-3, 0.1e-3, 0.02e-3};
  strength_bin one = {in.torque, in.speed, 1e7};
  strength_bin three[3] = {{in.torque, in.speed, 2e6}, {0.6 * in.torque, 0.8 * in.speed, 5e6},
                           {0.3 * in.torque, 0.5 * in.speed, 1e7}};
  const struct {
    const char *name;
    const strength_bin *bins;
    size_t n;
  } cases[] = {{"one level", &one, 1}, {"three bins", three, 3}};
  for (size_t c = 0; c < sizeof cases / sizeof *cases; ++c) {
    double x1, s;
    dogbox_error e;
    if (strength_best_x1(&g, &lim, &in, cases[c].bins, cases[c].n, 1.0, -0.5, 0.8, &x1, &s, &e))
      fail_msg("%s: %s", cases[c].name, e.msg);
    double grid_best = -1, grid_x = NAN;
    for (int k = 0; k <= 130; ++k) {
      double x = -0.5 + 0.01 * k;
      geartooth_pair_params p = g.p;
      p.x[0] = x, p.a = g.a;
      geartooth_pair gx;
      dogbox_error ge;
      if (geartooth_pair_make(&p, &lim, &gx, &ge) || !gx.all_pass) continue;
      strength_input ix = in;
      strength_input_from_geartooth(&gx, &ix);
      strength_life L;
      if (strength_miner(&ix, cases[c].bins, cases[c].n, 1.0, &L, &e)) fail_msg("%s", e.msg);
      double sx = fmin(fmin(L.S_H[0], L.S_H[1]) / in.S_Hmin, fmin(L.S_F[0], L.S_F[1]) / in.S_Fmin);
      if (sx > s + 1e-9)
        fail_msg("%s: x1 = %.2f gives %.6f > best %.6f at x1 = %.4f", cases[c].name, x, sx, s, x1);
      if (sx > grid_best) grid_best = sx, grid_x = x;
    }
    if (!(fabs(x1 - grid_x) <= 0.01 + 1e-9))
      fail_msg("%s: best x1 %.4f is not within 0.01 of the grid's best %.2f", cases[c].name, x1,
               grid_x);
  }
}

/* Z_W: 1 for equal through-hardened gears and for the pinion; the HB line
 * for a soft wheel against a case-hardened pinion; the hardness-ratio line
 * for two through-hardened gears (strength_work_hardening's comment gives
 * the formulas and their sources). Hand values: HV 300 → HB 285, Z_W = 1.2 −
 * 155/1700 = 1.108824; HB1/HB2 = 1.5, u = 3: A = 0.00898·1.5 − 0.00829 =
 * 0.00518, Z_W = 1.01036; ratio 2 (> 1.7): A = 0.00698, Z_W = 1.01396. */
static void work_hardening_factor(void **state) {
  (void)state;
  strength_material eh = eh_1500(), v = calmax();
  v.hardness_HV = 300;
  near_rel("equal V gears", strength_work_hardening(&v, &v, 1, 3.0), 1.0, 1e-15);
  near_rel("Eh pinion itself", strength_work_hardening(&eh, &v, 0, 3.0), 1.0, 1e-15);
  near_rel("V wheel against Eh pinion", strength_work_hardening(&v, &eh, 1, 3.0), 1.2 - 155.0 / 1700.0, 1e-12);
  strength_material vh = v;
  vh.hardness_HV = 450;
  near_rel("V pair, ratio 1.5, u 3", strength_work_hardening(&v, &vh, 1, 3.0), 1.01036, 1e-12);
  near_rel("V pair, pinion softer: 1", strength_work_hardening(&vh, &v, 1, 3.0), 1.0, 1e-15);
  vh.hardness_HV = 600;
  near_rel("V pair, ratio 2 (> 1.7)", strength_work_hardening(&v, &vh, 1, 3.0), 1.01396, 1e-12);
  vh.hardness_HV = 330; /* ratio 1.1 < 1.2 */
  near_rel("V pair, ratio 1.1", strength_work_hardening(&v, &vh, 1, 3.0), 1.0, 1e-15);
  strength_material vhard = v;
  vhard.hardness_HV = 520; /* HB 494 > 470 */
  near_rel("hard V wheel against Eh", strength_work_hardening(&vhard, &eh, 1, 3.0), 1.0, 1e-15);
  /* in the rating: the wheel's σ_HP carries Z_W, the pinion's does not */
  geartooth_pair g = spur(2.5e-3, 20, 40, 0, 0, 0.38);
  strength_input in = spur_input(&g);
  in.mat[0] = eh, in.mat[1] = v;
  in.mat[1].sigma_Hlim = 2.213e6 * 300 + 260e6;
  strength_result r;
  dogbox_error e;
  if (strength_rate(&in, NULL, &r, &e)) fail_msg("%s", e.msg);
  near_rel("Z_W1 in the rating", r.Z_W[0], 1.0, 1e-15);
  near_rel("Z_W2 in the rating", r.Z_W[1], 1.2 - 155.0 / 1700.0, 1e-12);
  strength_input in1 = in;
  in1.mat[0] = in1.mat[1]; /* both V now: Z_W2 = 1 */
  in1.mat[0].sigma_Hlim = in.mat[0].sigma_Hlim;
  strength_result r1;
  if (strength_rate(&in1, NULL, &r1, &e)) fail_msg("%s", e.msg);
  near_rel("sigma_HP2 scales with Z_W", r.sigma_HP[1] / r1.sigma_HP[1], r.Z_W[1] / r1.Z_W[1] * r.Z_L / r1.Z_L * r.Z_R / r1.Z_R * r.Z_v / r1.Z_v, 1e-12);
}

/* Size factors by material class and module: Y_X (ISO 6336-3:2006 Table 4
 * lines; 1 up to m_n 5 mm) and Z_X (1 for every class and module, as the
 * KISSsoft ISO 6336:2006 reports print at m_n 14 and 45 mm). */
static void size_factors_by_class(void **state) {
  (void)state;
  strength_material v = calmax(), eh = eh_1500(), nt = eh_1500();
  nt.family = STRENGTH_FAMILY_NT;
  const struct { const strength_material *m; double mn_mm, YX, ZX; } c[] = {
      {&v, 2.5, 1.0, 1.0},   {&v, 10, 0.97, 1.0},   {&v, 30, 0.85, 1.0},  {&v, 40, 0.85, 1.0},
      {&eh, 2.5, 1.0, 1.0},  {&eh, 10, 0.95, 1.0},  {&eh, 20, 0.85, 1.0},  {&eh, 25, 0.80, 1.0},
      {&eh, 40, 0.80, 1.0},  {&nt, 5, 1.0, 1.0},    {&nt, 20, 0.85, 1.0},  {&nt, 40, 0.80, 1.0}};
  for (size_t k = 0; k < sizeof c / sizeof *c; ++k) {
    near_rel("Y_X by class", strength_size_factor_YX(c[k].m, c[k].mn_mm * 1e-3), c[k].YX, 1e-12);
    near_rel("Z_X by class", strength_size_factor_ZX(c[k].m, c[k].mn_mm * 1e-3), c[k].ZX, 1e-12);
  }
}

/* Y_RrelT at the reference roughness R_z = 10 µm: the three ISO 6336-3
 * expressions (V/Eh, St, NT) give 1.00164, 1.00100 and 0.99436 — the
 * values an independent ISO 6336 implementation records as its anchors
 * (README of a Blazor engineering calculator, "every curve is anchored"),
 * not exactly 1. St and NT agree to the printed rounding; for V/Eh the
 * formula 1.674 − 0.529·11^0.1 gives 1.001651, 1.1e-5 above the printed
 * 1.00164 (which looks truncated), so that row's tolerance is 1.2e-5. */
static void surface_factor_anchor(void **state) {
  (void)state;
  geartooth_pair g = spur(2.5e-3, 20, 40, 0, 0, 0.38);
  strength_input in = spur_input(&g);
  const struct { strength_family f; double want, tol; } c[] = {
      {STRENGTH_FAMILY_V, 1.00164, 1.2e-5}, {STRENGTH_FAMILY_ST, 1.00100, 0.5e-5},
      {STRENGTH_FAMILY_NT, 0.99436, 0.5e-5}};
  for (size_t k = 0; k < 3; ++k) {
    strength_input s = in;
    s.Rz_root[0] = s.Rz_root[1] = 10e-6;
    s.mat[0].family = s.mat[1].family = c[k].f;
    strength_result r;
    dogbox_error e;
    if (strength_rate(&s, NULL, &r, &e)) fail_msg("%s", e.msg);
    if (fabs(r.Y_RrelT[0] - c[k].want) > c[k].tol)
      fail_msg("family %d: Y_RrelT %.6f, want %.5f", (int)c[k].f, r.Y_RrelT[0], c[k].want);
  }
}

/* A spectrum given as time shares + total hours: revolutions are share /
 * Σshare · hours · 3600 · n/(2π) at the pinion speed n = n_engine / ratio,
 * torque T_engine · ratio; overrun bins (T <= 0) are dropped but their time
 * counts; and a one-bin time spectrum rates as the single level. */
static void spectrum_from_time_shares(void **state) {
  (void)state;
  const double ratio = 76.0 / 32.0, H = 120.0;
  strength_time_bin t[4] = {{40.0, 9000 * RPM, 0.5}, {-8.0, 6000 * RPM, 0.25},
                            {25.0, 5000 * RPM, 0.25}, {30.0, 4000 * RPM, 0.0}};
  strength_bin b[4];
  size_t nb;
  dogbox_error e;
  if (strength_spectrum_from_time(t, 4, H, ratio, b, &nb, &e)) fail_msg("%s", e.msg);
  assert_int_equal(nb, 2);
  near_rel("bin 1 torque", b[0].torque, 40.0 * ratio, 1e-15);
  near_rel("bin 1 speed", b[0].speed, 9000 * RPM / ratio, 1e-15);
  near_rel("bin 1 revolutions", b[0].revolutions, 0.5 * H * 60 * 9000 / ratio, 1e-12);
  near_rel("bin 2 revolutions", b[1].revolutions, 0.25 * H * 60 * 5000 / ratio, 1e-12);
  /* shares in seconds instead of fractions: the same bins */
  strength_time_bin ts[4];
  memcpy(ts, t, sizeof t);
  for (int k = 0; k < 4; ++k) ts[k].share *= 3600.0 * H;
  strength_bin bs[4];
  size_t ns;
  if (strength_spectrum_from_time(ts, 4, H, ratio, bs, &ns, &e)) fail_msg("%s", e.msg);
  for (size_t k = 0; k < ns; ++k) near_rel("shares in seconds", bs[k].revolutions, b[k].revolutions, 1e-12);
  /* cycles of each gear */
  geartooth_pair g = spur(2.2e-3, 16, 33, 0.25, -0.25, 0.38);
  strength_input in = spur_input(&g);
  double cyc[2];
  strength_bin_cycles(&in, &b[0], 1.5, cyc);
  near_rel("pinion cycles", cyc[0], 1.5 * b[0].revolutions, 1e-15);
  near_rel("wheel cycles", cyc[1], 1.5 * b[0].revolutions * 16 / 33.0, 1e-15);
  /* one bin for 40 h = the --life-h rating of the same level */
  strength_time_bin one = {in.torque, in.speed, 1.0};
  strength_bin b1;
  size_t n1;
  if (strength_spectrum_from_time(&one, 1, 40.0, 1.0, &b1, &n1, &e)) fail_msg("%s", e.msg);
  strength_life L;
  if (strength_miner(&in, &b1, 1, 1.0, &L, &e)) fail_msg("%s", e.msg);
  near_rel("spectrum hours", L.spectrum_h, 40.0, 1e-12);
  double N = in.speed / (2 * M_PI) * 3600 * 40;
  double NL[2] = {N, N * 16 / 33.0};
  strength_result r;
  if (strength_rate(&in, NL, &r, &e)) fail_msg("%s", e.msg);
  for (int i = 0; i < 2; ++i) {
    near_rel("time spectrum S_H = single level", L.S_H[i], r.S_H[i], 1e-9);
    near_rel("time spectrum S_F = single level", L.S_F[i], r.S_F[i], 1e-9);
  }
  /* refused: negative share, NaN, empty, nothing loaded, bad hours/ratio */
  strength_time_bin bad1[2] = {{40, 9000 * RPM, 0.5}, {30, 5000 * RPM, -0.1}};
  assert_int_equal(strength_spectrum_from_time(bad1, 2, H, ratio, b, &nb, &e), DOGBOX_BAD_INPUT);
  assert_non_null(strstr(e.msg, "time bin 2"));
  strength_time_bin bad2[1] = {{NAN, 9000 * RPM, 0.5}};
  assert_int_equal(strength_spectrum_from_time(bad2, 1, H, ratio, b, &nb, &e), DOGBOX_BAD_INPUT);
  assert_non_null(strstr(e.msg, "time bin 1"));
  assert_int_equal(strength_spectrum_from_time(t, 0, H, ratio, b, &nb, &e), DOGBOX_BAD_INPUT);
  assert_non_null(strstr(e.msg, "empty"));
  strength_time_bin idle[1] = {{-5, 3000 * RPM, 1.0}};
  assert_int_equal(strength_spectrum_from_time(idle, 1, H, ratio, b, &nb, &e), DOGBOX_BAD_INPUT);
  assert_non_null(strstr(e.msg, "positive torque"));
  assert_int_equal(strength_spectrum_from_time(t, 4, 0.0, ratio, b, &nb, &e), DOGBOX_BAD_INPUT);
  assert_int_equal(strength_spectrum_from_time(t, 4, H, NAN, b, &nb, &e), DOGBOX_BAD_INPUT);
  strength_time_bin stopped[1] = {{40, 0.0, 1.0}};
  assert_int_equal(strength_spectrum_from_time(stopped, 1, H, ratio, b, &nb, &e), DOGBOX_BAD_INPUT);
  /* strength_miner itself refuses NaN revolutions and torques */
  strength_bin nanb = {in.torque, in.speed, NAN};
  assert_int_equal(strength_miner(&in, &nanb, 1, 1.0, &L, &e), DOGBOX_BAD_INPUT);
  assert_non_null(strstr(e.msg, "bin 1"));
}

static void bad_inputs(void **state) {
  (void)state;
  geartooth_pair g = spur(2.5e-3, 20, 40, 0, 0, 0.38);
  strength_input in = spur_input(&g);
  strength_result r;
  dogbox_error e;
  strength_input z = in;
  z.b = 0;
  assert_int_equal(strength_rate(&z, NULL, &r, &e), DOGBOX_BAD_INPUT);
  assert_non_null(strstr(e.msg, "face width"));
  z = in, z.torque = -3;
  assert_int_equal(strength_rate(&z, NULL, &r, &e), DOGBOX_BAD_INPUT);
  assert_non_null(strstr(e.msg, "torque"));
  z = in, z.accuracy_grade = 0;
  assert_int_equal(strength_rate(&z, NULL, &r, &e), DOGBOX_BAD_INPUT);
  assert_non_null(strstr(e.msg, "accuracy"));
  z = in, z.mat[1].sigma_Hlim = 0;
  assert_int_equal(strength_rate(&z, NULL, &r, &e), DOGBOX_BAD_INPUT);
  assert_non_null(strstr(e.msg, "sigma_Hlim"));
  strength_bin bins[2] = {{in.torque, in.speed, 1e6}, {in.torque, in.speed, -5}};
  strength_life L;
  assert_int_equal(strength_miner(&in, bins, 2, 1.0, &L, &e), DOGBOX_BAD_INPUT);
  assert_non_null(strstr(e.msg, "bin 2"));
  assert_int_equal(strength_miner(&in, bins, 0, 1.0, &L, &e), DOGBOX_BAD_INPUT);
}

int main(void) {
  dogbox_ctx_init(NULL); /* turns GSL's abort handler off */
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(tr30_example1_pitting),
      cmocka_unit_test(kisssoft_nrel5mw_stage3_helical),
      cmocka_unit_test(kisssoft_nrel5mw_stage1_spur),
      cmocka_unit_test(kisssoft_nrel5mw_stage2_spur),
      cmocka_unit_test(rating_independent_of_gear_order),
      cmocka_unit_test(root_method_b_equals_trochoid),
      cmocka_unit_test(root_against_din3990_program),
      cmocka_unit_test(bending_arm_from_geometry),
      cmocka_unit_test(bending_factors_plausible),
      cmocka_unit_test(sigma_F0_scales_with_b_m),
      cmocka_unit_test(safeties_fall_with_torque),
      cmocka_unit_test(miner_constant_spectrum_is_single_level),
      cmocka_unit_test(life_factors_and_sn),
      cmocka_unit_test(materials_and_hardness),
      cmocka_unit_test(width_sizing),
      cmocka_unit_test(best_profile_shift),
      cmocka_unit_test(work_hardening_factor),
      cmocka_unit_test(size_factors_by_class),
      cmocka_unit_test(surface_factor_anchor),
      cmocka_unit_test(spectrum_from_time_shares),
      cmocka_unit_test(bad_inputs),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
