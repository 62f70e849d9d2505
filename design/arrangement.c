/* arrangement.c — which gear is engaged by what (thesis §7.2): every free
 * gear is engaged by a sliding gear next to it on its shaft or by a separate
 * dog ring in the gap beside it, and a ring of dogs and its mate ring of
 * pockets share one radial band that must lie between hub and rim of every
 * part that carries them. The car file's arrangement is checked first; when
 * it leaves a gear unengageable every other one is searched (the car's gear
 * order first, then every order) and the one with the fewest forks, then the
 * fewest separate rings (the thesis kept sliding gears: rings are extra
 * parts), whose drum can be built, is taken; see design_parts.h.
 * SPDX-License-Identifier: GPL-3.0-or-later */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "internal.h"

#define MM 1e3
#define DEGREES (180.0 / M_PI)

/* engagers of a free gear, relative to its position */
enum { SL_LEFT = 0, SL_RIGHT = 1, RING_LEFT = 2, RING_RIGHT = 3 };

typedef struct {
  const design_car *car;
  const design_pairs_result *pairs;
  int n;
  double band[DESIGN_MAX_PAIRS][2][2]; /* per gear and shaft: r_in, r_out between hub and rim */
  double ring_band[2];                 /* of a separate ring on either shaft */
  int stock[DESIGN_MAX_PAIRS];
  double beta_dog, beta_pocket, rc;
  int count;
} arr_ctx;

/* the band the dogs of a ring and its mates may share: the intersection */
static void intersect(double b[2], const double c[2]) {
  b[0] = fmax(b[0], c[0]), b[1] = fmin(b[1], c[1]);
}

static int band_fits(const arr_ctx *c, const double b[2]) {
  return geartooth_features_fit(b[0], b[1], c->count, c->beta_dog, c->rc) &&
         geartooth_features_fit(b[0], b[1], c->count, c->beta_pocket, c->rc);
}

static void band_text(const arr_ctx *c, const double b[2], char *t, size_t len) {
  snprintf(t, len,
           "%d pockets of %.1f° around dogs of %.1f° with %.1f mm corners need more than "
           "%.2f mm of band and room at r %.2f mm; the band is r %.2f..%.2f mm (%.2f mm)",
           c->count, c->beta_pocket * DEGREES, c->beta_dog * DEGREES, c->rc * MM, 2 * c->rc * MM,
           b[0] * MM, b[0] * MM, b[1] * MM, (b[1] - b[0]) * MM);
}

/* The bands of o's sliders: each slider's (gear or ring) ∩ every gear it
 * engages, and the features they give: dogs on a sliding gear, pockets on
 * the gears engaged. need_fit: 0 if a band does not fit (else placed anyway,
 * for the files of a refused arrangement). */
static int place_rings(const arr_ctx *c, design_arrangement_result *o, int need_fit) {
  for (int k = 0; k < c->n; ++k) o->feature[k][0] = o->feature[k][1] = GEARTOOTH_BODY_NONE;
  for (size_t s = 0; s < o->n_sliders; ++s) {
    const design_drum_slider *sl = &o->sliders[s];
    double b[2];
    if (sl->ring) b[0] = c->ring_band[0], b[1] = c->ring_band[1];
    else b[0] = c->band[sl->gear - 1][sl->shaft][0], b[1] = c->band[sl->gear - 1][sl->shaft][1];
    for (size_t e = 0; e < sl->engages_len; ++e) intersect(b, c->band[sl->engages[e] - 1][sl->shaft]);
    if (need_fit && !band_fits(c, b)) return 0;
    o->slider_band[s][0] = b[0], o->slider_band[s][1] = b[1];
    if (!sl->ring) {
      o->feature[sl->gear - 1][sl->shaft] = GEARTOOTH_BODY_DOGS;
      o->band[sl->gear - 1][sl->shaft][0] = b[0], o->band[sl->gear - 1][sl->shaft][1] = b[1];
    }
    for (size_t e = 0; e < sl->engages_len; ++e) {
      int g = sl->engages[e] - 1;
      o->feature[g][sl->shaft] = GEARTOOTH_BODY_POCKETS;
      o->band[g][sl->shaft][0] = b[0], o->band[g][sl->shaft][1] = b[1];
    }
  }
  return 1;
}

/* a candidate: per gear the shaft its free gear is on and what engages it */
typedef struct {
  int order[DESIGN_MAX_PAIRS];
  int free[DESIGN_MAX_PAIRS];    /* by position */
  int engager[DESIGN_MAX_PAIRS]; /* by position */
  int forks, rings;
} candidate;

/* Turns a candidate into sliders; 0 if a band does not fit. */
static int sliders_of(const arr_ctx *c, const candidate *cd, design_arrangement_result *o) {
  int n = c->n;
  o->n_sliders = 0;
  o->order_len = (size_t)n;
  for (int p = 0; p < n; ++p) o->order[p] = cd->order[p];
  /* a gear slider per (position, shaft) used, a ring per (gap, shaft) used */
  int slider_at[DESIGN_MAX_PAIRS][2], ring_at[DESIGN_MAX_PAIRS][2];
  memset(slider_at, -1, sizeof slider_at);
  memset(ring_at, -1, sizeof ring_at);
  for (int p = 0; p < n; ++p) {
    int h = cd->free[p], e = cd->engager[p], g = cd->order[p];
    int q = e == SL_LEFT ? p - 1 : e == SL_RIGHT ? p + 1 : -1;
    int gap = e == RING_LEFT ? p - 1 : e == RING_RIGHT ? p : -1; /* gap i: between i and i+1 */
    int *slot = q >= 0 ? &slider_at[q][h] : &ring_at[gap][h];
    if (*slot < 0) {
      *slot = (int)o->n_sliders++;
      design_drum_slider *s = &o->sliders[*slot];
      memset(s, 0, sizeof *s);
      s->shaft = h;
      if (q >= 0) {
        s->gear = cd->order[q];
      } else {
        s->ring = 1, s->between[0] = cd->order[gap], s->between[1] = cd->order[gap + 1];
        s->between_len = 2;
      }
    }
    design_drum_slider *s = &o->sliders[*slot];
    s->engages[s->engages_len++] = g;
  }
  return place_rings(c, o, 1);
}

/* the best candidates so far, cheapest first */
#define KEEP 48
typedef struct {
  candidate c[KEEP];
  int n;
  long examined;
} best_list;

static int cheaper(const candidate *a, const candidate *b) {
  return a->forks < b->forks || (a->forks == b->forks && a->rings < b->rings);
}

static void keep(best_list *bl, const candidate *cd) {
  int i = bl->n < KEEP ? bl->n++ : KEEP - 1;
  if (i == KEEP - 1 && bl->n == KEEP && !cheaper(cd, &bl->c[i])) return;
  bl->c[i] = *cd;
  for (; i > 0 && cheaper(&bl->c[i], &bl->c[i - 1]); --i) {
    candidate t = bl->c[i];
    bl->c[i] = bl->c[i - 1], bl->c[i - 1] = t;
  }
}

/* Depth-first over the engager of each position, with the free shafts fixed. */
static void engagers(const arr_ctx *c, candidate *cd, int p, best_list *bl,
                     design_arrangement_result *scratch) {
  int n = c->n;
  if (bl->examined > 4000000) return; /* a bound on the work; reported */
  if (p == n) {
    ++bl->examined;
    /* count forks and rings, refuse crossings of the same gap */
    int used_slider[DESIGN_MAX_PAIRS][2] = {{0}}, used_ring[DESIGN_MAX_PAIRS][2] = {{0}};
    int gap_use[DESIGN_MAX_PAIRS][2] = {{0}}; /* 1 slider engagement, 2 ring */
    cd->forks = cd->rings = 0;
    for (int q = 0; q < n; ++q) {
      int h = cd->free[q], e = cd->engager[q];
      int gap = e == SL_LEFT || e == RING_LEFT ? q - 1 : q;
      int kind = e >= RING_LEFT ? 2 : 1;
      if (gap_use[gap][h] && gap_use[gap][h] != kind) return;
      gap_use[gap][h] = kind;
      if (kind == 1) {
        int s = e == SL_LEFT ? q - 1 : q + 1;
        if (!used_slider[s][h]++) ++cd->forks;
      } else if (!used_ring[gap][h]++) {
        ++cd->forks, ++cd->rings;
      }
    }
    /* a ring needs its gap to itself: nothing crosses it on the other shaft */
    for (int g = 0; g + 1 < n; ++g)
      for (int h = 0; h < 2; ++h)
        if (gap_use[g][h] == 2 && gap_use[g][1 - h]) return;
    if (bl->n == KEEP && !cheaper(cd, &bl->c[KEEP - 1])) return;
    if (!sliders_of(c, cd, scratch)) return;
    keep(bl, cd);
    return;
  }
  int h = cd->free[p];
  for (int e = 0; e < 4; ++e) {
    int q = e == SL_LEFT ? p - 1 : e == SL_RIGHT ? p + 1 : -2;
    if (e == RING_LEFT && p == 0) continue;
    if (e == RING_RIGHT && p == n - 1) continue;
    if (q != -2) {
      if (q < 0 || q >= n) continue;
      int j = cd->order[q] - 1;
      /* the neighbour's gear on this shaft slides: its own free gear is on
       * the other shaft, and it is not the stock pair */
      if (cd->free[q] == h || c->stock[j]) continue;
      double b[2] = {c->band[j][h][0], c->band[j][h][1]};
      intersect(b, c->band[cd->order[p] - 1][h]);
      if (!band_fits(c, b)) continue;
    } else {
      double b[2] = {c->ring_band[0], c->ring_band[1]};
      intersect(b, c->band[cd->order[p] - 1][h]);
      if (!band_fits(c, b)) continue;
    }
    cd->engager[p] = e;
    engagers(c, cd, p + 1, bl, scratch);
  }
}

static void search_order(const arr_ctx *c, const int *order, best_list *bl,
                         design_arrangement_result *scratch) {
  candidate cd;
  memset(&cd, 0, sizeof cd);
  int n = c->n;
  for (int p = 0; p < n; ++p) cd.order[p] = order[p];
  for (unsigned mask = 0; mask < (1u << n); ++mask) {
    int ok = 1;
    for (int p = 0; p < n && ok; ++p) {
      cd.free[p] = (mask >> p) & 1;
      /* a stock gear that is part of its shaft (the pinion, §7.1) cannot turn free */
      if (c->stock[order[p] - 1] && cd.free[p] == SHIFTDRUM_INPUT) ok = 0;
    }
    if (ok) engagers(c, &cd, 0, bl, scratch);
  }
}

/* next permutation (lexicographic); 0 after the last */
static int next_perm(int *a, int n) {
  int i = n - 2;
  while (i >= 0 && a[i] >= a[i + 1]) --i;
  if (i < 0) return 0;
  int j = n - 1;
  while (a[j] <= a[i]) --j;
  int t = a[i];
  a[i] = a[j], a[j] = t;
  for (int l = i + 1, r = n - 1; l < r; ++l, --r) t = a[l], a[l] = a[r], a[r] = t;
  return 1;
}

/* The car file's arrangement against the bands: "" when it fits. */
static void check_car(const arr_ctx *c, const design_car *car, char *why, size_t len) {
  why[0] = 0;
  for (size_t s = 0; s < car->shiftdrum.n_sliders; ++s) {
    const design_drum_slider *sl = &car->shiftdrum.sliders[s];
    double b[2];
    char what[80];
    if (sl->ring) {
      b[0] = c->ring_band[0], b[1] = c->ring_band[1];
      snprintf(what, sizeof what, "the dog ring between gears %d and %d", sl->between[0],
               sl->between[1]);
    } else {
      if (sl->gear < 1 || sl->gear > c->n) continue; /* the drum refuses it */
      b[0] = c->band[sl->gear - 1][sl->shaft][0], b[1] = c->band[sl->gear - 1][sl->shaft][1];
      const geartooth_pair *p = &c->pairs->pair[sl->gear - 1].cut;
      snprintf(what, sizeof what, "sliding gear %d (%d teeth, %s shaft)", sl->gear,
               p->g[sl->shaft].z, shiftdrum_shaft_name(sl->shaft));
      if (c->stock[sl->gear - 1]) {
        snprintf(why, len, "shiftdrum.sliders[%zu]: %s is a stock gear: it cannot carry new dogs",
                 s, what);
        return;
      }
    }
    if (!band_fits(c, b)) {
      char t[300];
      band_text(c, b, t, sizeof t);
      snprintf(why, len, "shiftdrum.sliders[%zu]: %s cannot carry its dogs between hub and rim: %s",
               s, what, t);
      return;
    }
    for (size_t e = 0; e < sl->engages_len; ++e) {
      int g = sl->engages[e];
      if (g < 1 || g > c->n) continue;
      double bb[2] = {b[0], b[1]};
      intersect(bb, c->band[g - 1][sl->shaft]);
      if (!band_fits(c, bb)) {
        char t[300];
        band_text(c, bb, t, sizeof t);
        const geartooth_pair *p = &c->pairs->pair[g - 1].cut;
        snprintf(why, len,
                 "shiftdrum.sliders[%zu]: gear %d (%d teeth, %s shaft) cannot be engaged by %s: "
                 "the mate ring of pockets does not fit: %s",
                 s, g, p->g[sl->shaft].z, shiftdrum_shaft_name(sl->shaft), what, t);
        return;
      }
    }
  }
}

static void fill_from_car(const arr_ctx *c, const design_car *car, design_arrangement_result *o) {
  o->order_len = car->shiftdrum.order_len;
  memcpy(o->order, car->shiftdrum.order, sizeof o->order);
  o->n_sliders = car->shiftdrum.n_sliders;
  memcpy(o->sliders, car->shiftdrum.sliders, sizeof o->sliders);
  place_rings(c, o, 0);
}

void design_arrangement_describe(const design_arrangement_result *a, char *t, size_t len) {
  size_t q = (size_t)snprintf(t, len, "order");
  for (size_t i = 0; i < a->order_len && q < len; ++i)
    q += (size_t)snprintf(t + q, len - q, " %d", a->order[i]);
  for (size_t s = 0; s < a->n_sliders && q < len; ++s) {
    const design_drum_slider *sl = &a->sliders[s];
    if (sl->ring)
      q += (size_t)snprintf(t + q, len - q, "; dog ring (%s shaft, between %d and %d) engages",
                            shiftdrum_shaft_name(sl->shaft), sl->between[0], sl->between[1]);
    else
      q += (size_t)snprintf(t + q, len - q, "; slider %d (%s shaft) engages", sl->gear,
                            shiftdrum_shaft_name(sl->shaft));
    for (size_t e = 0; e < sl->engages_len && q < len; ++e)
      q += (size_t)snprintf(t + q, len - q, "%s %d", e ? "," : "", sl->engages[e]);
  }
}

/* the drum for an arrangement: it must build (no crossing grooves) */
static int drum_builds(dogbox_ctx *ctx, const design_car *car, const design_pairs_result *pairs,
                       const design_arrangement_result *a, char *why, size_t len) {
  design_car *c2 = malloc(sizeof *c2);
  if (!c2) return 0;
  *c2 = *car;
  design_arrangement_adopt(a, c2);
  design_drum_in di = {pairs};
  design_drum_result dr;
  dogbox_error keep_err = ctx->error;
  int ok = design_drum(ctx, c2, &di, &dr) == DOGBOX_OK;
  /* 2: it builds and passes every check of §7.2 (the high-load gears next
   * to the bearings among them); 1: it builds */
  if (ok) {
    ok = 2;
    for (int k = 0; k < SHIFTDRUM_N_CHECKS; ++k)
      if (!dr.d.checks[k].pass) ok = 1;
  }
  if (!ok && why) {
    char t[DOGBOX_PLACE_MAX + DOGBOX_MSG_MAX];
    snprintf(why, len, "%s", dogbox_error_text(&ctx->error, t, sizeof t));
  }
  ctx->error = keep_err;
  free(c2);
  return ok;
}

dogbox_status design_arrangement(dogbox_ctx *ctx, const design_car *car,
                                 const design_arrangement_in *in, design_arrangement_result *o) {
  memset(o, 0, sizeof *o);
  dogbox_status st = design_check_cancel(ctx, "the arrangement");
  if (st) return st;
  const design_pairs_result *pr = in->pairs;
  arr_ctx *c = calloc(1, sizeof *c);
  design_arrangement_result *scratch = malloc(sizeof *scratch);
  best_list *bl = calloc(1, sizeof *bl);
  if (!c || !scratch || !bl) {
    free(c), free(scratch), free(bl);
    return dogbox_fail(&ctx->error, DOGBOX_NO_MEMORY, "out of memory");
  }
  c->car = car, c->pairs = pr, c->n = (int)pr->n;
  c->count = car->gear_body.feature_count;
  c->beta_dog = car->gear_body.feature_angle;
  c->beta_pocket = car->gear_body.feature_angle + car->gear_body.engagement_window;
  c->rc = car->gear_body.corner_radius;
  geartooth_body_params bp = design_car_body(car, GEARTOOTH_BODY_POCKETS);
  double m_min = HUGE_VAL;
  for (int k = 0; k < c->n; ++k) {
    c->stock[k] = pr->pair[k].stock;
    for (int h = 0; h < 2; ++h)
      geartooth_feature_band(&pr->pair[k].cut, h, &bp, &c->band[k][h][0], &c->band[k][h][1]);
    m_min = fmin(m_min, pr->pair[k].pair.p.m);
  }
  /* a ring's outer radius clears the other shaft (its spline or bore) by the
   * least tip clearance; its dogs keep the rim from it */
  double r_hub = car->gear_body.spline_teeth > 0 ? car->gear_body.spline_major_diameter / 2
                                                 : car->gear_body.bore_diameter / 2;
  o->ring_outer = car->gearbox.centre_distance - r_hub - car->gears.clearance_min_module * m_min;
  c->ring_band[0] = r_hub + car->gear_body.hub_min;
  c->ring_band[1] = o->ring_outer - car->gear_body.rim_min;
  /* An arrangement the drum's rules refuse (a gear no slider engages, a
   * slider that is not next to its gear, ...) is bad input: the car file is
   * wrong, not short of room, and the design stops there (exit 2). Only one
   * that is valid but whose rings do not fit or whose grooves cross is
   * replaced by the search's. */
  if (car->shiftdrum.order_len != pr->n) {
    /* the optimiser chose another gear count than the car file's drum is
     * for (issue 14): the car's arrangement cannot apply; search one */
    snprintf(o->car_refusal, sizeof o->car_refusal,
             "shiftdrum.order lists %zu gears but the optimised gearbox has %zu pairs",
             car->shiftdrum.order_len, pr->n);
  } else {
    design_drum_in di = {pr};
    design_drum_result dr;
    dogbox_status ds = design_drum(ctx, car, &di, &dr);
    if (ds == DOGBOX_BAD_INPUT || ds == DOGBOX_CANCELLED) {
      free(c), free(scratch), free(bl);
      return ds;
    }
    dogbox_error_clear(&ctx->error);
  }
  /* the car file's arrangement, when every ring of it fits */
  if (!o->car_refusal[0]) check_car(c, car, o->car_refusal, sizeof o->car_refusal);
  if (!o->car_refusal[0] && car->shiftdrum.order_len == pr->n) {
    fill_from_car(c, car, o);
    char why[600];
    if (drum_builds(ctx, car, pr, o, why, sizeof why)) {
      o->found = o->from_car = 1;
      goto done;
    }
    snprintf(o->car_refusal, sizeof o->car_refusal, "its drum cannot be made: %s", why);
  }
  /* search: the car's order first, then every order */
  int order[DESIGN_MAX_PAIRS];
  for (int pass = 0; pass < 2 && !o->found; ++pass) {
    bl->n = 0;
    if (pass == 0) {
      if (car->shiftdrum.order_len != pr->n) continue;
      for (int p = 0; p < c->n; ++p) order[p] = car->shiftdrum.order[p];
      search_order(c, order, bl, scratch);
    } else {
      for (int p = 0; p < c->n; ++p) order[p] = p + 1;
      do search_order(c, order, bl, scratch);
      while (next_perm(order, c->n) && bl->examined <= 4000000);
    }
    o->candidates += bl->examined;
    /* the best-ranked candidate whose drum passes every check, else the
     * best-ranked whose drum builds (its failing check is then reported) */
    int first = -1;
    for (int i = 0; i < bl->n && !o->found; ++i) {
      sliders_of(c, &bl->c[i], o);
      int b = drum_builds(ctx, car, pr, o, NULL, 0);
      if (b == 2) o->found = 1;
      else if (b == 1 && first < 0) first = i;
    }
    if (!o->found && first >= 0) {
      sliders_of(c, &bl->c[first], o);
      o->found = 1;
    }
  }
  if (!o->found) {
    memset(o->sliders, 0, sizeof o->sliders);
    o->n_sliders = 0;
    /* why: the gears that cannot be engaged at all */
    size_t q = (size_t)snprintf(o->none_reason, sizeof o->none_reason,
                                "no arrangement of sliding gears and dog rings engages every "
                                "gear (%ld examined)", o->candidates);
    for (int k = 0; k < c->n && q < sizeof o->none_reason; ++k) {
      int any = 0;
      for (int h = 0; h < 2; ++h) {
        double b[2] = {c->ring_band[0], c->ring_band[1]};
        intersect(b, c->band[k][h]);
        any |= band_fits(c, b) && !(c->stock[k] && h == SHIFTDRUM_INPUT);
      }
      if (!any) {
        char t[300];
        double b[2] = {c->band[k][1][0], c->band[k][1][1]};
        band_text(c, b, t, sizeof t);
        q += (size_t)snprintf(o->none_reason + q, sizeof o->none_reason - q,
                              "; gear %d has room for pockets on neither gear (wheel: %s)", k + 1,
                              t);
      }
    }
    /* the files still show the car's, when it is for this gear count */
    if (car->shiftdrum.order_len == pr->n) fill_from_car(c, car, o);
  }
done:
  free(c), free(scratch), free(bl);
  return DOGBOX_OK;
}

void design_arrangement_adopt(const design_arrangement_result *a, design_car *car) {
  if (!a->n_sliders) return;
  car->shiftdrum.order_len = a->order_len;
  memcpy(car->shiftdrum.order, a->order, sizeof car->shiftdrum.order);
  car->shiftdrum.n_sliders = a->n_sliders;
  memcpy(car->shiftdrum.sliders, a->sliders, sizeof car->shiftdrum.sliders);
  for (size_t k = 0; k < a->order_len && k < car->gears.n_pairs; ++k)
    for (int h = 0; h < 2; ++h) {
      car->gears.pairs[k].body[h] = a->feature[k][h];
      car->gears.pairs[k].band[h][0] = a->band[k][h][0];
      car->gears.pairs[k].band[h][1] = a->band[k][h][1];
    }
}

dogbox_status design_ring_outline(const design_car *car, const design_arrangement_result *a,
                                  size_t s, geartooth_outline *out, dogbox_error *err) {
  if (s >= a->n_sliders || !a->sliders[s].ring)
    return dogbox_fail(err, DOGBOX_BAD_INPUT, "slider %zu is not a dog ring", s + 1);
  geartooth_body_params bp = design_car_body(car, GEARTOOTH_BODY_DOGS);
  bp.feature_r_in = a->slider_band[s][0], bp.feature_r_out = a->slider_band[s][1];
  /* a ring's loaded flanks face +φ on both faces (design_drive_side's model:
   * the ring's own frame is the shafts', its z = width face to the right) */
  bp.drive_side = 1;
  bp.dog_faces = design_ring_faces(&a->sliders[s]);
  return geartooth_ring_outline_make(a->ring_outer, &bp, out, err);
}

int design_ring_faces(const design_drum_slider *sl) {
  int f = 0;
  for (size_t k = 0; k < sl->engages_len; ++k)
    f |= sl->engages[k] == sl->between[0] ? 2 : sl->engages[k] == sl->between[1] ? 1 : 0;
  return f;
}

void design_ring_name(const design_drum_slider *sl, char *name, size_t len) {
  snprintf(name, len, "ring%d-%d", sl->between[0], sl->between[1]);
}
