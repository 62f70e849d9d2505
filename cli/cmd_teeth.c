/* cmd_teeth.c — see cmd_teeth.h.
 * SPDX-License-Identifier: GPL-3.0-or-later */
#include "cli_value.h"
#include "input_error.h"
#include "results.h"
#include "cmd_teeth.h"

#include <errno.h>
#include <jansson.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>


#define bad(...) cli_input_error("dogbox ratios teeth", __VA_ARGS__)

static void print(const design_teeth_result *s, FILE *out) {
  const geartooth_teeth_params *p = &s->params;
  const geartooth_teeth_result *r = &s->result;
  fprintf(out, "Tooth counts (thesis §5.6, Table 14): primary %d:%d, final drive %d:%d (%.4f)\n",
          s->primary[0], s->primary[1], r->z_front, r->z_rear, (double)r->z_rear / r->z_front);
  fprintf(out, "  gearbox teeth %d..%d, sprockets %d..%d / %d..%d, module %.3g..%.3g mm at a = "
          "%.4g mm, step >= %g (eq. 197)\n", p->z_min, p->z_max, p->front_min, p->front_max,
          p->rear_min, p->rear_max, p->module_min * 1e3, p->module_max * 1e3,
          p->centre_distance * 1e3, p->step_min);
  fprintf(out, "  %ld distinct gearbox ratios admitted", r->pairs_admitted);
  if (s->opt.pair_check)
    fprintf(out, ", %ld pairs refused by the §7.3 geometry checks", r->pairs_filtered);
  fprintf(out, "; %ld final drives examined\n", r->final_drives);
  if (s->opt.launch_gear) {
    if (s->launch_added)
      fprintf(out, "  gear 1 is the launch gear of eq. (208): total ratio %.4f\n", s->launch_ratio);
    else
      fprintf(out, "  launch gear (eq. 208) %.4f: the first gear already reaches it, none added\n",
              s->launch_ratio);
  }
  fprintf(out, "  gear  target   z1:z2  module_mm  total ratio    error  error %%   step\n");
  for (int k = 0; k < r->gears; ++k) {
    char step[16] = "     -";
    if (k) snprintf(step, sizeof step, "%6.4f", r->ratio[k - 1] / r->ratio[k]);
    fprintf(out, "  %4d %7.4f  %3d:%-3d %9.4f  %11.4f %8.4f %7.2f  %s%s\n", k + 1, s->target[k],
            r->z[k][0], r->z[k][1], r->module[k] * 1e3, r->ratio[k], r->error[k],
            100 * r->error[k] / s->target[k], step,
            k == p->fixed_gear ? "  (stock pair, §7.1)" : "");
  }
  fprintf(out, "  sum |i_possible - i| = %.4f\n", r->sum_abs_error);
}

int cmd_ratios_teeth(int argc, char **argv) {
  const char *car_path = NULL, *ratios_text = NULL;
  int json = 0, launch = 0, free_first = 0, no_check = 0;
  io_override sets[MAX_SETS] = {{NULL}};
  int n_sets = 0, q;
  for (int k = 0; k < argc; ++k) {
    const char *s = argv[k];
    if (!strcmp(s, "--ratios")) {
      if (k + 1 >= argc) return bad("--ratios needs r1,r2,...");
      ratios_text = argv[++k];
    } else if ((q = cli_shared_arg("dogbox ratios teeth", argc, argv, &k, &car_path, sets,
                                   &n_sets, MAX_SETS))) {
      if (q == 2) return q;
    } else if (!strcmp(s, "--json")) {
      json = 1;
    } else if (!strcmp(s, "--launch-gear")) {
      launch = 1;
    } else if (!strcmp(s, "--free-first")) {
      free_first = 1;
    } else if (!strcmp(s, "--no-pair-check")) {
      no_check = 1;
    } else { /* cli_shared_arg took every argument that is not an option */
      return bad("unknown option %s", s);
    }
  }
  design_car car;
  int rc = io_car_load_or_report(car_path, sets, n_sets, &car, NULL, stderr);
  if (rc) return rc;
  double r[GEARTOOTH_TEETH_MAX_GEARS + 1];
  int n = 0;
  if (ratios_text) {
    /* the order is checked by the search, which names the offending gear */
    if ((rc = cli_list("dogbox ratios teeth", "--ratios", ratios_text, CLI_RATIO, 1,
                       GEARTOOTH_TEETH_MAX_GEARS, r, &n)))
      return rc;
  } else {
    /* the car file's gearbox, as `dogbox lap` uses it */
    for (size_t k = 0; k < car.lap_ratios_len && k < GEARTOOTH_TEETH_MAX_GEARS; ++k)
      r[n++] = car.lap_ratios[k];
  }
  dogbox_ctx ctx;
  dogbox_ctx_init(&ctx);
  design_teeth_in o = {r, n, launch, free_first, !no_check};
  design_teeth_result st;
  if (design_teeth(&ctx, &car, &o, &st) != 0) {
    char err[DOGBOX_PLACE_MAX + DOGBOX_MSG_MAX];
    dogbox_error_text(&ctx.error, err, sizeof err);
    /* the launch gear's own computation failed; every other refusal is of
     * the ratios or the car's ranges */
    if (!strcmp(ctx.error.place, "the launch gear (eq. 208)")) {
      fprintf(stderr, "dogbox ratios teeth: %s\n", err);
      return 1;
    }
    return bad("%s", err);
  }
  if ((rc = cli_json("dogbox ratios teeth", io_json_teeth(&st), 0, json))) return rc;
  if (!json) print(&st, stdout);
  return 0;
}
