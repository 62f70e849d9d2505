/* test_config.c — the car file: the default car in SI, every kind of bad
 * input (with key, file, line, column and expectation), --set overrides, and
 * the generated reference in docs/config.md.
 * SPDX-License-Identifier: GPL-3.0-or-later */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "test_util.h"

#include "io_car.h"

#define RPM SIM_RPM_TO_RAD_S


/* Writes the default car with the first `from` replaced by `to` to a
 * temporary file; returns its path (static buffer) and the 1-based line of
 * the replacement in *line. */
static const char *variant(const char *from, const char *to, int *line) {
  static char path[600];
  char *text = test_slurp(io_car_default_path());
  assert_non_null(text);
  char *at = strstr(text, from);
  if (!at) fail_msg("'%s' not in the default car", from);
  if (line) {
    *line = 1;
    for (char *c = text; c < at; ++c) *line += *c == '\n';
  }
  const char *dir = test_own_dir("config");
  assert_non_null(dir);
  snprintf(path, sizeof path, "%s/car-XXXXXX", dir);
  int fd = mkstemp(path);
  assert_true(fd >= 0);
  FILE *f = fdopen(fd, "w");
  fwrite(text, 1, (size_t)(at - text), f);
  fputs(to, f);
  fputs(at + strlen(from), f);
  fclose(f);
  free(text);
  return path;
}

/* Loads path and expects failure with every needle in one error line. */
static void expect_error(const char *path, const io_override *ov, int nov, const char *n1,
                         const char *n2, const char *n3) {
  design_car car;
  io_car_errors errs;
  /* a file that cannot be read is an i/o error, everything else bad input */
  dogbox_status st = io_car_load(path, ov, nov, &car, NULL, &errs);
  assert_int_equal(st, strstr(n1, "cannot open") ? DOGBOX_IO : DOGBOX_BAD_INPUT);
  assert_true(errs.count > 0);
  for (int k = 0; k < errs.count; ++k)
    if (strstr(errs.lines[k], n1) && (!n2 || strstr(errs.lines[k], n2)) &&
        (!n3 || strstr(errs.lines[k], n3)))
      return;
  for (int k = 0; k < errs.count; ++k) fprintf(stderr, "  got: %s\n", errs.lines[k]);
  fail_msg("no error line holds '%s' '%s' '%s'", n1, n2 ? n2 : "", n3 ? n3 : "");
}

static void default_car_in_si(void **state) {
  (void)state;
  design_car car;
  io_car_errors errs;
  if (io_car_load(NULL, NULL, 0, &car, NULL, &errs) != 0) fail_msg("%s", errs.lines[0]);
  assert_true(car.vehicle.mass == 250);
  assert_true(fabs(car.engine.w_max - 9500 * RPM) < 1e-9);
  assert_true(fabs(car.vehicle.front_spring_rate - 72000) < 1e-9);       /* N/mm → N/m */
  assert_true(fabs(car.vehicle.front_roll_bar - 400 * 180 / SIM_PI) < 1e-6); /* /deg → /rad */
  assert_true(fabs(car.analytic.u_max - 100 / 3.6) < 1e-12);
  assert_true(isnan(car.analytic.wheel_torque_max)); /* auto */
  assert_true(fabs(car.vehicle.primary_ratio - 76.0 / 32.0) < 1e-12);
  assert_true(car.engine.source == SIM_TORQUE_POLYNOMIAL);
  /* Table 6 in ascending powers: t0 is the constant term */
  assert_true(fabs(car.engine.poly[0] + 5.47925706182441) < 1e-14);
  assert_true(car.engine.table_len == 8);
  assert_true(fabs(car.gearbox.centre_distance - 0.0625) < 1e-12);
  /* the echo carries the file's units */
  json_t *j = io_car_json(&car);
  assert_true(fabs(json_real_value(json_object_get(json_object_get(j, "engine"), "n_max_rpm")) - 9500) < 1e-9);
  assert_string_equal(json_string_value(json_object_get(json_object_get(j, "analytic"), "wheel_torque_max_Nm")), "auto");
  json_decref(j);
}

static void unreadable_yaml(void **state) {
  (void)state;
  int line;
  const char *p = variant("  mass_kg: 250", "  mass_kg: [250", &line);
  expect_error(p, NULL, 0, "not valid YAML", p, NULL);
  unlink(p);
  expect_error("/nonexistent/car.yaml", NULL, 0, "cannot open the car file", "/nonexistent/car.yaml",
               NULL);
  p = variant("vehicle:", "vehicle: [\n", NULL);
  expect_error(p, NULL, 0, "not valid YAML", NULL, NULL);
  unlink(p);
}

static void empty_and_wrong_root(void **state) {
  (void)state;
  char path[600];
  assert_non_null(test_own_dir("config"));
  snprintf(path, sizeof path, "%s/empty-XXXXXX", test_own_dir("config"));
  int fd = mkstemp(path);
  close(fd);
  expect_error(path, NULL, 0, "the file is empty", NULL, NULL);
  FILE *f = fopen(path, "w");
  fputs("- vehicle\n- engine\n", f);
  fclose(f);
  expect_error(path, NULL, 0, "must be a mapping of sections", ":1:1", NULL);
  unlink(path);
}

static void missing_key(void **state) {
  (void)state;
  int line;
  char at[32];
  const char *p = variant("  mass_kg: 250                           # total, including driver\n", "", &line);
  snprintf(at, sizeof at, ":%d:1:", line - 1); /* the 'vehicle:' mapping that lacks it */
  expect_error(p, NULL, 0, "missing key vehicle.mass_kg", "expected a number in kg", at);
  unlink(p);
}

static void unknown_key(void **state) {
  (void)state;
  int line;
  char at[32];
  const char *p = variant("  mass_kg: 250", "  mas_kg: 250", &line);
  snprintf(at, sizeof at, ":%d:3:", line);
  expect_error(p, NULL, 0, "unknown key vehicle.mas_kg", "did you mean vehicle.mass_kg?", at);
  expect_error(p, NULL, 0, "missing key vehicle.mass_kg", NULL, NULL);
  unlink(p);
  p = variant("aero:", "aerodynamics:\n  x: 1\naero:", NULL);
  expect_error(p, NULL, 0, "unknown key aerodynamics", NULL, NULL);
  unlink(p);
}

static void wrong_type(void **state) {
  (void)state;
  int line;
  char at[32];
  const char *p = variant("  mass_kg: 250", "  mass_kg: heavy", &line);
  snprintf(at, sizeof at, ":%d:12:", line);
  expect_error(p, NULL, 0, "vehicle.mass_kg must be a number in kg (got heavy)", at, NULL);
  unlink(p);
  p = variant("  primary_driving_teeth: 32", "  primary_driving_teeth: 32.5", NULL);
  expect_error(p, NULL, 0, "driveline.primary_driving_teeth must be an integer (got 32.5)", NULL, NULL);
  unlink(p);
  p = variant("  torque_source: polynomial", "  torque_source: spline", NULL);
  expect_error(p, NULL, 0, "engine.torque_source must be one of polynomial|table (got spline)", NULL, NULL);
  unlink(p);
  p = variant("  wheel_torque_max_Nm: auto", "  wheel_torque_max_Nm: maybe", NULL);
  expect_error(p, NULL, 0, "analytic.wheel_torque_max_Nm must be a number or auto", NULL, NULL);
  unlink(p);
  p = variant("  pDx1: 2.626", "  pDx1: [2.626]", NULL);
  expect_error(p, NULL, 0, "tyre.pDx1 must be a number", "got a list", NULL);
  unlink(p);
  p = variant("shifting:\n  shift_time_s: 0.2", "shifting: 0.2", NULL);
  expect_error(p, NULL, 0, "shifting must be a mapping", NULL, NULL);
  unlink(p);
  p = variant("  first_pair_teeth: [14, 36]", "  first_pair_teeth: [14, 36, 40]", NULL);
  expect_error(p, NULL, 0, "gearbox.first_pair_teeth must have exactly 2 entries (got 3)", NULL, NULL);
  unlink(p);
}

static void out_of_range(void **state) {
  (void)state;
  int line;
  char at[32];
  const char *p = variant("  mass_kg: 250", "  mass_kg: -250", &line);
  snprintf(at, sizeof at, ":%d:12:", line);
  expect_error(p, NULL, 0, "vehicle.mass_kg must be > 0 kg (got -250)", at, NULL);
  unlink(p);
  p = variant("  rear_weight_fraction: 0.53", "  rear_weight_fraction: 1.3", NULL);
  expect_error(p, NULL, 0, "vehicle.rear_weight_fraction must be > 0 and < 1", NULL, NULL);
  unlink(p);
  p = variant("  n_max_rpm: 9500", "  n_max_rpm: 1500", NULL);
  expect_error(p, NULL, 0, "engine.n_max_rpm must be above engine.n_min_rpm", NULL, NULL);
  unlink(p);
  p = variant("  gears_max: 6", "  gears_max: 2", NULL);
  expect_error(p, NULL, 0, "analytic.gears_max (2) must not be below analytic.gears_min (3)", NULL, NULL);
  unlink(p);
}

static void torque_table_checks(void **state) {
  (void)state;
  io_override tab = {"engine.torque_source=table"};
  int line;
  char at[32];
  const char *p = variant("rpm: [3000, 4000, 5000, 6000,", "rpm: [3000, 4000, 5000, 4500,", &line);
  snprintf(at, sizeof at, ":%d:29:", line); /* the column of the offending entry */
  expect_error(p, &tab, 1, "engine.torque_table.rpm[3] must increase strictly: 4500 follows 5000", at, NULL);
  unlink(p);
  p = variant("9000, 9500]", "9000]", NULL);
  expect_error(p, &tab, 1, "torque_Nm has 8 entries, rpm has 7", NULL, NULL);
  unlink(p);
  io_override short_table[2] = {{"engine.torque_source=table"},
                                    {"engine.torque_table={rpm: [3000, 9000], torque_Nm: [14, 41]}"}};
  expect_error(NULL, short_table, 2, "must reach n_max_rpm (9500)", NULL, NULL);
  /* the table is needed only when it is used */
  p = variant("    rpm: [3000, 4000, 5000, 6000, 7000, 8000, 9000, 9500]\n", "", NULL);
  expect_error(p, &tab, 1, "missing key engine.torque_table.rpm", "needed because engine.torque_source is table", NULL);
  unlink(p);
}

static void duplicate_key(void **state) {
  (void)state;
  const char *p = variant("  mass_kg: 250", "  mass_kg: 250\n  mass_kg: 260", NULL);
  expect_error(p, NULL, 0, "key 'mass_kg' appears twice", NULL, NULL);
  unlink(p);
}

static void overrides(void **state) {
  (void)state;
  design_car car;
  io_car_errors errs;
  io_override ov[3] = {{"vehicle.mass_kg=240"},
                           {"engine.torque_source=table"},
                           {"engine.torque_table.torque_Nm=[15, 28, 39, 46, 48, 46, 41, 38]"}};
  if (io_car_load(NULL, ov, 3, &car, NULL, &errs) != 0) fail_msg("%s", errs.lines[0]);
  assert_true(car.vehicle.mass == 240);
  assert_true(car.engine.source == SIM_TORQUE_TABLE);
  assert_true(car.engine.table_T[7] == 38);
  io_override bad[] = {{"vehicle.mass=240"}};
  expect_error(NULL, bad, 1, "--set vehicle.mass=240: unknown key vehicle.mass", "did you mean vehicle.mass_kg?", NULL);
  io_override badv[] = {{"vehicle.mass_kg=abc"}};
  expect_error(NULL, badv, 1, "--set vehicle.mass_kg=abc: vehicle.mass_kg must be a number", NULL, NULL);
  io_override noeq[] = {{"vehicle.mass_kg"}};
  expect_error(NULL, noeq, 1, "expected path.to.key=value", NULL, NULL);
  io_override neg[] = {{"aero.drag_area_m2=-1"}};
  expect_error(NULL, neg, 1, "aero.drag_area_m2 must be >= 0 and <= 10 m² (got -1)", NULL, NULL);
  /* issue 15: eq. (209)'s dog length is gear_body.dog_height_mm; the old key
   * shiftdrum.dog_length_mm is taken when it agrees and refused, naming
   * both keys and where they are, when it does not */
  io_override dl_same[] = {{"shiftdrum.dog_length_mm=4"}};
  if (io_car_load(NULL, dl_same, 1, &car, NULL, &errs) != 0) fail_msg("%s", errs.lines[0]);
  assert_true(fabs(car.shiftdrum.dog_length - 4e-3) < 1e-15);
  io_override dh[] = {{"gear_body.dog_height_mm=4.5"}};
  if (io_car_load(NULL, dh, 1, &car, NULL, &errs) != 0) fail_msg("%s", errs.lines[0]);
  assert_true(fabs(car.shiftdrum.dog_length - 4.5e-3) < 1e-15); /* the drum follows the dogs */
  io_override dl_conflict[] = {{"shiftdrum.dog_length_mm=5"}};
  expect_error(NULL, dl_conflict, 1, "shiftdrum.dog_length_mm (5 mm) and gear_body.dog_height_mm (4 mm, ",
               "prom2019.yaml:", "give gear_body.dog_height_mm only");
}

/* Every refusal of a --set value and of the car's cross-key checks that
 * the cases above leave out (issue 18: cover every error path of the
 * reader), one row each: the overrides on the default car and the words
 * the error line must hold. The messages are the schema's own
 * (io/car.c: the key, its type and range). */
static void override_refusals(void **state) {
  (void)state;
  static const struct {
    const char *ov[3];
    const char *n1, *n2;
  } CASES[] = {
      {{"shiftdrum.order=5"}, "shiftdrum.order must be", "like [1, 2] (got 5)"},
      {{"shiftdrum.order={a: 1}"}, "shiftdrum.order must be", "(got a mapping)"},
      {{"shiftdrum.order=[]"}, "shiftdrum.order must have 1 to", "(got 0)"},
      {{"shiftdrum.order=[1.5, 2, 3, 4]"}, "shiftdrum.order[0] must be", "(got 1.5)"},
      {{"lap.ratios=[3, x, 1]"}, "lap.ratios[1] must be", "(got x)"},
      {{"gears.pairs=5"}, "gears.pairs must be a list of mappings, one per row", NULL},
      {{"gears.pairs=[]"}, "gears.pairs must have 1 to", "(got 0)"},
      {{"gears.pairs=[5]"}, "gears.pairs[0] must be a mapping of teeth", NULL},
      {{"gears.pairs=[{teeth: [14, 36], colour: red, x1: 0, face_width_mm: 12, body1: none, "
        "body2: none}]"},
       "unknown key gears.pairs[0].colour", "(a row takes"},
      {{"gears.pairs=[{teeth: [14, 36]}]"}, "missing key gears.pairs[0].", NULL},
      /* the override's walk through the file's tree: a section the value
       * made a scalar, a key the section lacks, a section the file lacks */
      {{"engine.torque_table=5", "engine.torque_table.rpm=[3000, 9500]"},
       "--set engine.torque_table.rpm=[3000, 9500]: torque_table is not a section", NULL},
      {{"vehicle={}", "vehicle.mass_kg=250"}, "missing key vehicle.", NULL},
      {{"engine={}", "engine.torque_table.rpm=[3000, 9500]"}, "missing key engine.", NULL},
      {{"vehicle.mass_kg=[1"}, "--set vehicle.mass_kg=[1: the value is not valid YAML", NULL},
      {{"no_such_section.key=1"}, "unknown key no_such_section.key", NULL},
      {{"gears.pressure_angle_min_deg=22"},
       "gears.pressure_angle_min_deg <= gears.pressure_angle_deg <= ", NULL},
      {{"analytic.launch_disengaged_rpm=2900"},
       "analytic.launch_disengaged_rpm must be above engine.idle_rpm", NULL},
      {{"engine.torque_source=table", "engine.torque_table.rpm=[2000, 5000, 9500]",
        "engine.torque_table.torque_Nm=[20, 40, 30]"},
       "engine.torque_table.rpm must start above n_min_rpm", NULL},
      /* the dog rings of issue 15 (shiftdrum.sliders[].ring, .between): a
       * ring names the two gears it sits between and no gear of its own; a
       * slider that is not a ring names its gear */
      {{"shiftdrum.sliders=[{gear: 5, shaft: output, engages: [2]}, {shaft: input, engages: [5, 4], "
        "ring: yes}, {gear: 4, shaft: output, engages: [3, 1]}]"},
       "shiftdrum.sliders[1] is a dog ring: give `between: [a, b]`", NULL},
      {{"shiftdrum.sliders=[{gear: 5, shaft: output, engages: [2]}, {gear: 3, shaft: input, "
        "engages: [5, 4], ring: yes, between: [5, 4]}, {gear: 4, shaft: output, engages: [3, 1]}]"},
       "shiftdrum.sliders[1] is a dog ring: it has no `gear`", NULL},
      {{"shiftdrum.sliders=[{gear: 5, shaft: output, engages: [2]}, {shaft: input, engages: [5, 4]}, "
        "{gear: 4, shaft: output, engages: [3, 1]}]"},
       "missing key shiftdrum.sliders[1].gear (a sliding gear; or `ring: yes` with `between`)", NULL},
      /* an enumeration of more than 12 names is summed up, first .. last */
      {{"gears.thickness_tolerance=zz99"}, "gears.thickness_tolerance must be one of", " names)"},
  };
  for (size_t k = 0; k < sizeof CASES / sizeof *CASES; ++k) {
    io_override ov[3];
    int n = 0;
    for (; n < 3 && CASES[k].ov[n]; ++n) ov[n].assignment = CASES[k].ov[n];
    expect_error(NULL, ov, n, CASES[k].n1, CASES[k].n2, NULL);
  }
  /* a polynomial engine without its fit range, in the file */
  const char *p = variant("  torque_polynomial_from_rpm: 3000", "", NULL);
  expect_error(p, NULL, 0, "missing key engine.torque_polynomial_from_rpm",
               "(needed because engine.torque_source is polynomial)", NULL);
  unlink(p);
  /* a text over the size limit, through the text entry (the file reader
   * refuses it before: core/file.c) */
  size_t len = (size_t)IO_CAR_MAX_BYTES + 1;
  char *big = malloc(len + 1);
  assert_non_null(big);
  memset(big, ' ', len);
  big[len] = '\0';
  design_car car;
  io_car_errors errs;
  assert_int_equal(io_car_load_text("big.yaml", big, len, NULL, 0, &car, NULL, &errs), DOGBOX_BAD_INPUT);
  assert_true(errs.count > 0);
  assert_non_null(strstr(errs.lines[0], "big.yaml: the car file is larger than the limit of 1048576 bytes"));
  free(big);
}

static void reference_is_current(void **state) {
  (void)state;
  char *doc = test_slurp(DOGBOX_SOURCE_DIR "/docs/config.md");
  assert_non_null(doc);
  char *gen = NULL;
  size_t len = 0;
  FILE *f = open_memstream(&gen, &len);
  io_car_write_reference(f);
  fclose(f);
  if (strcmp(doc, gen) != 0)
    fail_msg("docs/config.md is stale: run `build/dogbox config --reference > docs/config.md`");
  free(doc);
  free(gen);
}

int main(void) {
  dogbox_ctx_init(NULL); /* turns GSL's abort handler off */
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(default_car_in_si),  cmocka_unit_test(unreadable_yaml),
      cmocka_unit_test(empty_and_wrong_root), cmocka_unit_test(missing_key),
      cmocka_unit_test(unknown_key),        cmocka_unit_test(wrong_type),
      cmocka_unit_test(out_of_range),       cmocka_unit_test(torque_table_checks),
      cmocka_unit_test(duplicate_key),      cmocka_unit_test(overrides), cmocka_unit_test(override_refusals),
      cmocka_unit_test(reference_is_current),
  };
  int rc = cmocka_run_group_tests(tests, NULL, NULL);
  if (rc == 0 && test_own_dir("config")) test_rm_rf(test_own_dir("config"));
  return rc;
}
