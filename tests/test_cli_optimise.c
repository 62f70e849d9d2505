/* test_cli_optimise.c — end-to-end tests of `dogbox ratios optimise` and
 * `dogbox ratios procedure`: the JSON keys, the history CSV, reproducibility
 * for a seed whatever the threads, and the refusals of bad input. Small
 * budgets on the short FSI layout keep it quick; the search itself is tested
 * in test_optimise.
 * SPDX-License-Identifier: GPL-3.0-or-later */
#include <jansson.h>
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <string.h>

#include <cmocka.h>

#include "cli_harness.h"

static int dogbox(const char *args) { return dogbox_run("", args); }

static void optimise_json_has_exactly_its_keys(void **st) {
  (void)st;
  char args[512];
  snprintf(args, sizeof args,
           "ratios optimise --json --evals 12 --tracks FSI --seed 3 --history %s/h.csv", tmp);
  assert_int_equal(dogbox(args), 0);
  json_t *j = out_json();
  assert_non_null(j);
  const char *keys[] = {"ratios", "objective_s", "lap_times_s", "downshift_rpm", "evaluations",
                        "seed", "method", "history_csv"};
  assert_int_equal(json_object_size(j), 8);
  for (size_t k = 0; k < 8; ++k) assert_non_null(json_object_get(j, keys[k]));
  assert_string_equal(json_string_value(json_object_get(j, "method")), "thesis"); /* the default */
  json_t *r = json_object_get(j, "ratios");
  assert_int_equal(json_array_size(r), 4); /* optimiser.gears of the default car */
  for (size_t k = 1; k < 4; ++k)
    assert_true(json_real_value(json_array_get(r, k)) < json_real_value(json_array_get(r, k - 1)));
  double obj = json_real_value(json_object_get(j, "objective_s"));
  /* one track: the objective is its mean lap */
  assert_true(fabs(obj - json_real_value(json_object_get(json_object_get(j, "lap_times_s"), "FSI"))) <
              1e-9);
  assert_int_equal(json_array_size(json_object_get(json_object_get(j, "downshift_rpm"), "FSI")), 3);
  assert_int_equal(json_integer_value(json_object_get(j, "evaluations")), 12);
  assert_int_equal(json_integer_value(json_object_get(j, "seed")), 3);
  char want[640];
  snprintf(want, sizeof want, "%s/h.csv", tmp);
  assert_string_equal(json_string_value(json_object_get(j, "history_csv")), want);
  /* the path it wrote is on stderr */
  char *e = out_text("err");
  snprintf(want, sizeof want, "wrote %s/h.csv", tmp);
  assert_non_null(strstr(e, want));
  free(e);
  /* the history: a header and one row per evaluation, best non-increasing,
   * ending at the objective */
  char p[640];
  snprintf(p, sizeof p, "%s/h.csv", tmp);
  char *csv = test_slurp(p);
  assert_non_null(csv);
  assert_true(strncmp(csv, "evaluation,best_objective_s,objective_s,ratio_1,ratio_2,ratio_3,ratio_4\n",
                      72) == 0);
  int rows = 0;
  double prev = INFINITY, best = NAN;
  for (char *l = strchr(csv, '\n') + 1; *l; l = strchr(l, '\n') + 1) {
    int n;
    assert_int_equal(sscanf(l, "%d,%lf", &n, &best), 2);
    assert_int_equal(n, ++rows);
    assert_true(best <= prev);
    prev = best;
  }
  assert_int_equal(rows, 12);
  assert_true(fabs(best - obj) < 1e-5);
  free(csv);
  json_decref(j);
}

/* Without --history nothing is written, in the current folder or anywhere:
 * history_csv is null. */
static void no_history_without_the_option(void **st) {
  (void)st;
  char args[512];
  snprintf(args, sizeof args, "cd %s && mkdir -p cwd && cd cwd && %s ratios optimise --json --evals 2 "
           "--tracks FSI > ../nh.json 2>/dev/null && ls -A | wc -l > ../nh.count", tmp, DOGBOX_BIN);
  assert_int_equal(system(args), 0);
  char p[640];
  snprintf(p, sizeof p, "%s/nh.count", tmp);
  char *count = test_slurp(p);
  assert_int_equal(atoi(count), 0);
  free(count);
  snprintf(p, sizeof p, "%s/nh.json", tmp);
  json_error_t e;
  json_t *j = json_load_file(p, 0, &e);
  assert_non_null(j);
  assert_true(json_is_null(json_object_get(j, "history_csv")));
  json_decref(j);
}

/* The same seed gives the same gearbox on one thread and on two. */
static void seed_reproducible(void **st) {
  (void)st;
  char args[512];
  char *a = NULL, *b = NULL;
  for (int t = 1; t <= 2; ++t) {
    snprintf(args, sizeof args,
             "ratios optimise --json --evals 10 --tracks FSI --seed 5 --threads %d --history %s/h%d.csv",
             t, tmp, t);
    assert_int_equal(dogbox(args), 0);
    json_t *j = out_json();
    assert_non_null(j);
    char *s = json_dumps(json_object_get(j, "ratios"), JSON_REAL_PRECISION(17));
    if (t == 1) a = s;
    else b = s;
    json_decref(j);
  }
  assert_string_equal(a, b);
  free(a), free(b);
}

/* optimiser.downshift=best runs each track with both eq. (123) rules and
 * keeps the faster: never slower than the car file's rule alone. One
 * evaluation is the start point itself, the same gearbox in both runs. */
static void downshift_best_never_slower(void **st) {
  (void)st;
  char args[512];
  double obj[2];
  const char *rule[2] = {"car", "best"};
  for (int k = 0; k < 2; ++k) {
    snprintf(args, sizeof args,
             "ratios optimise --json --evals 1 --tracks FSI --set optimiser.downshift=%s "
             "--set lap.downshift_shift_times=1 --history %s/d.csv", rule[k], tmp);
    assert_int_equal(dogbox(args), 0);
    json_t *j = out_json();
    assert_non_null(j);
    obj[k] = json_real_value(json_object_get(j, "objective_s"));
    json_decref(j);
  }
  assert_true(obj[1] <= obj[0]);
}

/* The acceleration event as the objective. */
static void accel_event(void **st) {
  (void)st;
  char args[512];
  snprintf(args, sizeof args, "ratios optimise --event accel --gears 3 --evals 8 --json --history %s/a.csv",
           tmp);
  assert_int_equal(dogbox(args), 0);
  json_t *j = out_json();
  assert_non_null(j);
  assert_int_equal(json_array_size(json_object_get(j, "ratios")), 3);
  assert_int_equal(json_object_size(json_object_get(j, "lap_times_s")), 0);
  double t = json_real_value(json_object_get(j, "objective_s"));
  assert_true(t > 3 && t < 8); /* a 75 m run of this car */
  json_decref(j);
}

/* §4's procedure: accel, each track, the merge, the combination. */
static void procedure_steps(void **st) {
  (void)st;
  char args[512];
  snprintf(args, sizeof args, "ratios procedure --tracks FSI --evals 6 --json --history %s/p.csv", tmp);
  assert_int_equal(dogbox(args), 0);
  json_t *j = out_json();
  assert_non_null(j);
  json_t *steps = json_object_get(j, "steps");
  assert_int_equal(json_array_size(steps), 4);
  const char *want[] = {"accel", "track", "merge", "combined"};
  for (size_t k = 0; k < 4; ++k)
    assert_string_equal(json_string_value(json_object_get(json_array_get(steps, k), "step")), want[k]);
  json_decref(j);
}

static void bad_input_refused(void **st) {
  (void)st;
  const char *bad[] = {
      "ratios optimise --tracks nosuchtrack",
      "ratios optimise --gears 0",
      "ratios optimise --gears 13",
      "ratios optimise --evals abc",
      "ratios optimise --event skidpad",
      "ratios optimise --event accel --tracks FSI",
      "ratios optimise --tracks FSI,FSI",
      "ratios optimise --history /nonexistent-dir/h.csv",
      "ratios optimise --frobnicate",
      "ratios optimise --set optimiser.range=1.5",
      "ratios optimise --set \"optimiser.tracks=[{name: 'a b', reference_lap_s: 10}]\"",
  };
  const char *says[] = {"nosuchtrack", "--gears", "--gears", "--evals", "--event", "not both",
                        "twice", "/nonexistent-dir/h.csv", "--frobnicate", "optimiser.range",
                        "optimiser.tracks[0].name"};
  for (size_t k = 0; k < sizeof bad / sizeof *bad; ++k) {
    assert_int_equal(dogbox(bad[k]), 2);
    char *e = out_text("err");
    if (!strstr(e, says[k])) fprintf(stderr, "%s: %s\n", bad[k], e);
    assert_non_null(strstr(e, says[k]));
    free(e);
  }
}

/* A track the car cannot drive (a 1.5 m radius circle, tighter than the
 * steering allows): every candidate fails, the start among them (issue 14:
 * an undrivable start is a failed candidate, not the end of the search);
 * reported with the track, exit 1, no history. */
static void undrivable_track_reported(void **st) {
  (void)st;
  char p[640], args[1024];
  snprintf(p, sizeof p, "%s/tiny.csv", tmp);
  FILE *f = fopen(p, "w");
  assert_non_null(f);
  for (int i = 0; i < 40; ++i)
    fprintf(f, "%.4f,%.4f,1.5,1.5\n", 1.5 * cos(2 * M_PI * i / 40), 1.5 * sin(2 * M_PI * i / 40));
  fclose(f);
  snprintf(args, sizeof args, "ratios optimise --tracks %s --evals 4 --history %s/u.csv", p, tmp);
  assert_int_equal(dogbox(args), 1);
  char *e = out_text("err");
  assert_non_null(strstr(e, "none of the 4 candidates could be driven"));
  assert_non_null(strstr(e, "tiny.csv"));
  free(e);
  snprintf(p, sizeof p, "%s/u.csv", tmp);
  assert_null(fopen(p, "r"));
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(optimise_json_has_exactly_its_keys),
    cmocka_unit_test(no_history_without_the_option),
      cmocka_unit_test(seed_reproducible),
      cmocka_unit_test(downshift_best_never_slower),
      cmocka_unit_test(accel_event),
      cmocka_unit_test(procedure_steps),
      cmocka_unit_test(bad_input_refused),
      cmocka_unit_test(undrivable_track_reported),
  };
  return cmocka_run_group_tests(tests, setup, teardown);
}
