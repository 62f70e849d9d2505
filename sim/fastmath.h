/* fastmath.h — arctangent and sine inline for the lap step's tyre and
 * steering arithmetic (issue 17). Internal to sim/.
 *
 * Why hand-written: the lap step calls atan ~11 times and sin ~4 times per
 * 1 ms step (the Magic Formula's shape, eq. 79/80, inside the slip searches,
 * and the steering's β_e, eq. 166/167). glibc's atan and sin are
 * correctly-rounded-style implementations that save and restore the rounding
 * mode on every call (a fifth of atan's instructions) and cost a call each
 * through the PLT; together they were 17 % of a 4-lap run's instructions.
 * These are Sun's fdlibm algorithms (s_atan.c, k_sin.c, k_cos.c, the
 * Cody–Waite step of e_rem_pio2.c; "Developed at SunPro, a Sun Microsystems,
 * Inc. business. Permission to use, copy, modify, and distribute this
 * software is freely granted, provided that this notice is preserved."), the
 * same coefficients, error below 1 ulp, inline: no call, no rounding-mode
 * switch. They are not bit-identical to glibc's: they differ from it by one
 * ulp at a small fraction of arguments (test_tyre measures both: every value
 * within 1 ulp of glibc, and its share of exact agreement).
 *
 * sim_sin covers |x| <= 3π/4 (sin(C arctan u) with C <= 1.5, and the step's
 * angles); beyond that it calls libm.
 * SPDX-License-Identifier: GPL-3.0-or-later */
#ifndef DOGBOX_SIM_FASTMATH_H
#define DOGBOX_SIM_FASTMATH_H

#include <math.h>
#include <stdint.h>
#include <string.h>

static inline uint32_t sim_fm_high_word(double x) {
  uint64_t b;
  memcpy(&b, &x, sizeof b);
  return (uint32_t)(b >> 32);
}

/* fdlibm s_atan.c: atan(x) for every x, error < 1 ulp */
static inline double sim_atan(double x) {
  static const double atanhi[4] = {4.63647609000806093515e-01, 7.85398163397448278999e-01,
                                   9.82793723247329054082e-01, 1.57079632679489655800e+00};
  static const double atanlo[4] = {2.26987774529616870924e-17, 3.06161699786838301793e-17,
                                   1.39033110312309984516e-17, 6.12323399573676603587e-17};
  static const double aT[11] = {3.33333333333329318027e-01,  -1.99999999998764832476e-01,
                                1.42857142725034663711e-01,  -1.11111104054623557880e-01,
                                9.09088713343650656196e-02,  -7.69187620504482999495e-02,
                                6.66107313738753120669e-02,  -5.83357013379057348645e-02,
                                4.97687799461593236017e-02,  -3.65315727442169155270e-02,
                                1.62858201153657823623e-02};
  uint32_t hx = sim_fm_high_word(x), ix = hx & 0x7fffffffu;
  int id;
  if (ix >= 0x44100000u) { /* |x| >= 2^66, inf, NaN */
    if (isnan(x)) return x + x;
    return (hx >> 31) ? -atanhi[3] - atanlo[3] : atanhi[3] + atanlo[3];
  }
  if (ix < 0x3fdc0000u) {               /* |x| < 0.4375 */
    if (ix < 0x3e400000u) return x;     /* |x| < 2^-27 */
    id = -1;
  } else {
    x = fabs(x);
    if (ix < 0x3ff30000u) {            /* |x| < 1.1875 */
      if (ix < 0x3fe60000u) id = 0, x = (2.0 * x - 1.0) / (2.0 + x); /* 7/16 <= |x| < 11/16 */
      else id = 1, x = (x - 1.0) / (x + 1.0);                         /* 11/16 <= |x| < 19/16 */
    } else {
      if (ix < 0x40038000u) id = 2, x = (x - 1.5) / (1.0 + 1.5 * x); /* |x| < 2.4375 */
      else id = 3, x = -1.0 / x;
    }
  }
  double z = x * x, w = z * z;
  double s1 = z * (aT[0] + w * (aT[2] + w * (aT[4] + w * (aT[6] + w * (aT[8] + w * aT[10])))));
  double s2 = w * (aT[1] + w * (aT[3] + w * (aT[5] + w * (aT[7] + w * aT[9]))));
  if (id < 0) return x - x * (s1 + s2);
  z = atanhi[id] - ((x * (s1 + s2) - atanlo[id]) - x);
  return (hx >> 31) ? -z : z;
}

/* fdlibm k_sin.c: sin(x + y) for |x| <= π/4, y the tail of x (iy = 0: none) */
static inline double sim_fm_ksin(double x, double y, int iy) {
  const double S1 = -1.66666666666666324348e-01, S2 = 8.33333333332248946124e-03,
               S3 = -1.98412698298579493134e-04, S4 = 2.75573137070700676789e-06,
               S5 = -2.50507602534068634195e-08, S6 = 1.58969099521155010221e-10;
  double z = x * x, w = z * z;
  double r = S2 + z * (S3 + z * S4) + z * w * (S5 + z * S6);
  double v = z * x;
  if (iy == 0) return x + v * (S1 + z * r);
  return x - ((z * (0.5 * y - v * r) - y) - v * S1);
}

/* fdlibm k_cos.c (musl's form): cos(x + y) for |x| <= π/4 */
static inline double sim_fm_kcos(double x, double y) {
  const double C1 = 4.16666666666666019037e-02, C2 = -1.38888888888741095749e-03,
               C3 = 2.48015872894767294178e-05, C4 = -2.75573143513906633035e-07,
               C5 = 2.08757232129817482790e-09, C6 = -1.13596475577881948265e-11;
  double z = x * x, w = z * z;
  double r = z * (C1 + z * (C2 + z * C3)) + w * w * (C4 + z * (C5 + z * C6));
  double hz = 0.5 * z;
  w = 1.0 - hz;
  return w + (((1.0 - w) - hz) + (z * r - x * y));
}

/* x = n π/2 + (y0 + y1) for π/4 < |x| <= 3π/4, n = ±1 (e_rem_pio2.c's
 * first Cody–Waite step: x − π/2's leading 33 bits is exact by Sterbenz) */
static inline int sim_fm_rem_pio2_1(double x, double *y0, double *y1) {
  const double pio2_1 = 1.57079632673412561417e+00, pio2_1t = 6.07710050650619224932e-11;
  if (x > 0) {
    double r = x - pio2_1;
    *y0 = r - pio2_1t, *y1 = (r - *y0) - pio2_1t;
    return 1;
  }
  double r = x + pio2_1;
  *y0 = r + pio2_1t, *y1 = (r - *y0) + pio2_1t;
  return -1;
}

#define SIM_FM_PIO4 0x1.921fb54442d18p-1
#define SIM_FM_3PIO4 0x1.2d97c7f3321d2p+1

/* sin x, error < 1 ulp; inline for |x| <= 3π/4, libm beyond */
static inline double sim_sin(double x) {
  double ax = fabs(x);
  if (ax <= SIM_FM_PIO4) return ax < 0x1p-27 ? x : sim_fm_ksin(x, 0.0, 0);
  if (!(ax <= SIM_FM_3PIO4)) return sin(x);
  double y0, y1;
  int n = sim_fm_rem_pio2_1(x, &y0, &y1);
  double c = sim_fm_kcos(y0, y1);
  return n > 0 ? c : -c;
}

/* sin x and cos x together, error < 1 ulp each; inline for |x| <= 3π/4 */
static inline void sim_sincos(double x, double *s, double *c) {
  double ax = fabs(x);
  if (ax <= SIM_FM_PIO4) {
    if (ax < 0x1p-27) {
      *s = x, *c = 1.0;
      return;
    }
    *s = sim_fm_ksin(x, 0.0, 0), *c = sim_fm_kcos(x, 0.0);
    return;
  }
  if (!(ax <= SIM_FM_3PIO4)) {
    *s = sin(x), *c = cos(x);
    return;
  }
  double y0, y1;
  int n = sim_fm_rem_pio2_1(x, &y0, &y1);
  double sy = sim_fm_ksin(y0, y1, 1), cy = sim_fm_kcos(y0, y1);
  /* x = ±π/2 + y: sin x = ±cos y, cos x = ∓sin y */
  *s = n > 0 ? cy : -cy;
  *c = n > 0 ? -sy : sy;
}

#endif
