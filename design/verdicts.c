/* verdicts.c — one PASS or FAIL line per pair and per check of a design,
 * each with its margin: the summary the report opens with, results.json's
 * verdicts, the FAIL lines on stderr and `--strict`'s exit status; see
 * design.h.
 * SPDX-License-Identifier: GPL-3.0-or-later */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

#include "internal.h"

static void add(design_verdicts *v, int pass, const char *what, const char *fmt, ...)
    __attribute__((format(printf, 4, 5)));
static void add(design_verdicts *v, int pass, const char *what, const char *fmt, ...) {
  if (v->n >= DESIGN_MAX_VERDICTS) return;
  design_verdict *d = &v->v[v->n++];
  d->pass = pass;
  snprintf(d->what, sizeof d->what, "%s", what);
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(d->detail, sizeof d->detail, fmt, ap);
  va_end(ap);
  v->failed += !pass;
}

void design_verdicts_of(const design_result *r, design_verdicts *v) {
  memset(v, 0, sizeof *v);
  const design_car *car = &r->car;
  char what[64];
  for (size_t k = 0; k < r->pairs.n; ++k) {
    const design_pair *dp = &r->pairs.pair[k];
    const geartooth_pair *p = &dp->pair;
    /* geometry: every check of geartooth, the smallest margin value/limit */
    int fails = 0;
    char first[200] = "";
    for (int c = 0; c < GEARTOOTH_N_CHECKS; ++c)
      if (!p->checks[c].pass && !fails++)
        snprintf(first, sizeof first, "%s: %s", p->checks[c].name, p->checks[c].text);
    snprintf(what, sizeof what, "pair %zu geometry%s", k + 1, dp->stock ? " (stock)" : "");
    if (fails) add(v, 0, what, "%d check%s fail, %s", fails, fails > 1 ? "s" : "", first);
    else add(v, 1, what, "all %d checks pass, contact ratio %.3f", GEARTOOTH_N_CHECKS, p->eps_alpha);
    for (int i = 0; i < 2; ++i)
      if (!dp->sheet[i].ball_ok) {
        snprintf(what, sizeof what, "pair %zu gear %d inspection", k + 1, i + 1);
        add(v, 0, what, "no ball of %.2f mm measures M_dK between d_Ff and d_a above the tip",
            dp->sheet[i].D_M * 1e3);
      }
    /* ISO 6336 at the width the files have */
    if (k < r->rating.n) {
      const design_rating_pair *rp = &r->rating.pair[k];
      const strength_life *L = &rp->life_car;
      double margin = isfinite(L->life_h) ? L->life_h / L->spectrum_h : INFINITY;
      int at_max = !rp->sized;
      snprintf(what, sizeof what, "pair %zu ISO 6336%s", k + 1, dp->stock ? " (stock)" : "");
      int pass = margin >= 1 - 1e-9 && !at_max;
      char lt[32];
      snprintf(lt, sizeof lt, isfinite(L->life_h) ? "%.3g h" : "endurance", L->life_h);
      add(v, pass, what, "life %s against %.3g h required (× %.3f) at %.1f mm%s; S_H %.3f / %.3f, "
          "S_F %.3f / %.3f (%s)", lt, L->spectrum_h, margin, dp->face_width * 1e3,
          at_max ? (dp->stock ? ", the stock width: wider is not possible"
                              : ", the widest allowed (strength.width_max_mm): not met")
                 : "",
          L->S_H[0], L->S_H[1], L->S_F[0], L->S_F[1], L->limiting);
    }
  }
  add(v, r->width_converged, "widths",
      r->width_converged ? "settled in %d round%s" : "not settled after %d round%s",
      r->width_rounds, r->width_rounds == 1 ? "" : "s");
  if (r->arrangement.found) {
    char t[600];
    design_arrangement_describe(&r->arrangement, t, sizeof t);
    if (r->arrangement.from_car)
      add(v, 1, "dogs: arrangement", "every gear engaged, the car file's arrangement: %s", t);
    else
      add(v, 1, "dogs: arrangement", "every gear engaged by the searched arrangement %s (the car "
          "file's was refused: %s)", t, r->arrangement.car_refusal);
  } else {
    add(v, 0, "dogs: arrangement", "%s", r->arrangement.none_reason);
  }
  for (size_t k = 0; r->have_bodies && k < r->bodies.n; ++k) {
    const design_body_summary *b = &r->bodies.body[k];
    snprintf(what, sizeof what, "FE gear %d-%d", b->pair + 1, b->gear + 1);
    add(v, b->safety_factor >= 1, what, "von Mises %.0f MPa, yield %.0f MPa: safety %.2f",
        b->max_von_mises / 1e6, b->yield / 1e6, b->safety_factor);
  }
  for (int c = 0; c < SHIFTDRUM_N_CHECKS; ++c) {
    const shiftdrum_check *ck = &r->drum.d.checks[c];
    snprintf(what, sizeof what, "drum %s", ck->name ? ck->name : "?");
    add(v, ck->pass, what, "%s", ck->text);
  }
  (void)car;
}
