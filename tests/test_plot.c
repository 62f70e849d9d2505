/* test_plot.c — the axis range of io/plot.c, and a picture of values equal to
 * a few ulps (the analytic_steps.png of RGP007's 4-speed simplex optimum,
 * whose three steps agree to 2 ulps: PLplot spent minutes in c_plaxes on it,
 * drawing one tick over and over). Tolerances: the range rule of io_plot.h.
 * SPDX-License-Identifier: GPL-3.0-or-later */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <sys/stat.h>

#include "io_plot.h"
#include "test_util.h"

/* the three steps i(k-1)/i(k) of `dogbox ratios analytic rgp007_yfz450.yaml
 * --gears 4` before its launch fix, as plwind received them (gdb) */
static const double STEPS[3] = {1.3327114810671508, 1.332711481067151, 1.3327114810671512};
static const double GEAR[3] = {2, 3, 4};

static io_plot_spec steps_spec(const double *y) {
  io_plot_spec s = {.title = "steps", .x_label = "gear k", .y_label = "i(k-1) / i(k)",
                    .n_series = 1};
  s.series[0] = (io_plot_series){GEAR, y, 3, "4 gears", 0, 0};
  return s;
}

typedef struct {
  const char *name;
  double y[3];
  double lo, hi; /* the range expected (to 1e-12 relative) */
} range_case;

/* y ranges by hand from the rule: data ± 5 % of the span; equal to 1e-9 of
 * their size: mean ± max(1, 5 % of the mean), then the 5 % pad */
static const range_case RANGES[] = {
    {"spread", {1.0, 1.5, 2.0}, 0.95, 2.05},
    {"exactly equal", {4.0, 4.0, 4.0}, 2.9, 5.1},
    {"two ulps apart", {1.3327114810671508, 1.332711481067151, 1.3327114810671512},
     1.3327114810671510 - 1.1, 1.3327114810671510 + 1.1},
    {"equal and large", {9500, 9500, 9500}, 9500 - 475 * 1.1, 9500 + 475 * 1.1},
};

static void range_by_hand(void **st) {
  (void)st;
  for (size_t c = 0; c < sizeof RANGES / sizeof RANGES[0]; ++c) {
    const range_case *r = &RANGES[c];
    io_plot_spec s = steps_spec(r->y);
    double lo, hi;
    io_plot_range(&s, 0, &lo, &hi, 0);
    if (fabs(lo - r->lo) > 1e-12 * fabs(r->lo) || fabs(hi - r->hi) > 1e-12 * fabs(r->hi))
      fail_msg("%s: range %.17g..%.17g, expected %.17g..%.17g", r->name, lo, hi, r->lo, r->hi);
    /* the span PLplot is given is far above an ulp of the values */
    assert_true(hi - lo > 1e-6 * fmax(fabs(lo), fabs(hi)));
  }
  /* the x axis of the steps: not padded */
  io_plot_spec s = steps_spec(STEPS);
  double lo, hi;
  io_plot_range(&s, 0, &lo, &hi, 1);
  assert_true(lo == 2.0 && hi == 4.0);
}

/* The picture itself is written (the ctest TIMEOUT fails a hang). */
static void steps_two_ulps_apart_are_drawn(void **st) {
  (void)st;
  const char *dir = test_own_dir("test_plot");
  assert_non_null(dir);
  char path[600];
  snprintf(path, sizeof path, "%s/analytic_steps.png", dir);
  io_plot_spec s = steps_spec(STEPS);
  assert_int_equal(io_plot_png(&s, path), 0);
  struct stat sb;
  assert_int_equal(stat(path, &sb), 0);
  assert_true(sb.st_size > 1000);
  assert_int_equal(test_rm_rf(dir), 0);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(range_by_hand),
      cmocka_unit_test(steps_two_ulps_apart_are_drawn),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
