/* rings.c — the separate dog rings as shop files (io_rings.h).
 * SPDX-License-Identifier: GPL-3.0-or-later */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "cad_out.h"
#include "io_rings.h"

#define MM 1e3

int io_ring_faces(const design_drum_slider *sl) { return design_ring_faces(sl); }

double io_ring_volume(const design_car *car, const design_drum_slider *sl,
                      const geartooth_outline *o) {
  return geartooth_outline_volume(o, car->shiftdrum.ring_width, car->gear_body.dog_height,
                                  io_ring_faces(sl), tan(car->gear_body.dog_backcut));
}

/* the data block on the layer DATA, as the gears carry their data sheet */
static size_t ring_lines(const design_car *car, const design_arrangement_result *a, size_t s,
                         const geartooth_outline *o, char lines[8][96]) {
  const design_drum_slider *sl = &a->sliders[s];
  char name[32], eng[48] = "";
  design_ring_name(sl, name, sizeof name);
  for (size_t k = 0, q = 0; k < sl->engages_len && q < sizeof eng - 8; ++k)
    q += (size_t)snprintf(eng + q, sizeof eng - q, "%s%d", k ? ", " : "", sl->engages[k]);
  size_t n = 0;
  snprintf(lines[n++], 96, "DOG RING %s (thesis 7.2), %s shaft", name, sl->shaft ? "output" : "input");
  snprintf(lines[n++], 96, "between gears %d and %d, engages gear %s", sl->between[0],
           sl->between[1], eng);
  int f = io_ring_faces(sl);
  snprintf(lines[n++], 96, "outer d %.3f mm, width %.2f mm (dogs %.2f mm towards %s)",
           2 * a->ring_outer * MM, car->shiftdrum.ring_width * MM, car->gear_body.dog_height * MM,
           f == 3 ? "both gears" : f == 2 ? "the left gear" : "the right gear");
  snprintf(lines[n++], 96, "%d dogs of %.1f deg, band r %.2f..%.2f mm, corners %.1f mm",
           car->gear_body.feature_count, car->gear_body.feature_angle * 180 / M_PI,
           o->feature_r_in * MM, o->feature_r_out * MM, car->gear_body.corner_radius * MM);
  snprintf(lines[n++], 96, "back-cut %.1f deg on the dog flanks",
           car->gear_body.dog_backcut * 180 / M_PI);
  return n;
}

dogbox_status io_rings_write(const design_result *d, io_outdir *od, dogbox_error *err) {
  const design_car *car = &d->car;
  const design_arrangement_result *a = &d->arrangement;
  for (size_t s = 0; a->found && s < a->n_sliders; ++s) {
    if (!a->sliders[s].ring) continue;
    geartooth_outline o;
    dogbox_status st = design_ring_outline(car, a, s, &o, err);
    if (st) return st;
    char name[32], fn[48], dxf[1400], stl[1400];
    design_ring_name(&a->sliders[s], name, sizeof name);
    snprintf(fn, sizeof fn, "%s.dxf", name);
    const char *pd = io_outdir_file(od, fn, dxf, sizeof dxf);
    snprintf(fn, sizeof fn, "%s.stl", name);
    const char *ps = io_outdir_file(od, fn, stl, sizeof stl);
    if (!pd || !ps) {
      geartooth_outline_free(&o);
      return dogbox_fail(err, DOGBOX_IO, "too many files in the output folder");
    }
    char lines[8][96];
    const char *lp[8];
    size_t nl = ring_lines(car, a, s, &o, lines);
    for (size_t l = 0; l < nl; ++l) lp[l] = lines[l];
    cad_fit_stats fs;
    cad_mesh_stats ms;
    st = cad_dxf_write_sheet(pd, &o, car->gears.dxf_tolerance, lp, nl, &fs, err);
    if (!st)
      st = cad_mesh_write_dog_faces(ps, "stlb", &o, car->shiftdrum.ring_width, car->gear_body.dog_height,
                               io_ring_faces(&a->sliders[s]), car->gear_body.dog_backcut,
                               car->gears.dxf_tolerance, &ms, err);
    if (!st) { /* and the same ring as one STEP solid */
      char step[1400], product[64];
      snprintf(fn, sizeof fn, "%s.step", name);
      snprintf(product, sizeof product, "dogbox dog %s", name);
      const char *pp = io_outdir_file(od, fn, step, sizeof step);
      cad_step_info made;
      st = pp ? cad_body_step(pp, product, &o, car->shiftdrum.ring_width, car->gear_body.dog_height,
                              io_ring_faces(&a->sliders[s]), car->gear_body.dog_backcut,
                              car->gears.dxf_tolerance, &made, err)
              : dogbox_fail(err, DOGBOX_IO, "too many files in the output folder");
    }
    geartooth_outline_free(&o);
    if (st) return dogbox_error_within(err, "%s", name);
  }
  return DOGBOX_OK;
}

json_t *io_json_rings(const design_result *d) {
  const design_car *car = &d->car;
  const design_arrangement_result *a = &d->arrangement;
  json_t *arr = json_array();
  for (size_t s = 0; a->found && s < a->n_sliders; ++s) {
    const design_drum_slider *sl = &a->sliders[s];
    if (!sl->ring) continue;
    geartooth_outline o;
    dogbox_error e;
    if (design_ring_outline(car, a, s, &o, &e)) continue; /* written above: it was made */
    char name[32], fn[48];
    design_ring_name(sl, name, sizeof name);
    json_t *r = json_object(), *eng = json_array(), *files = json_array();
    for (size_t k = 0; k < sl->engages_len; ++k) json_array_append_new(eng, json_integer(sl->engages[k]));
    json_object_set_new(r, "name", json_string(name));
    json_object_set_new(r, "between", json_pack("[ii]", sl->between[0], sl->between[1]));
    json_object_set_new(r, "shaft", json_string(sl->shaft ? "output" : "input"));
    json_object_set_new(r, "engages", eng);
    json_object_set_new(r, "outer_diameter_mm", json_real(2 * a->ring_outer * MM));
    json_object_set_new(r, "bore_diameter_mm", json_real(car->gear_body.bore_diameter * MM));
    json_object_set_new(r, "dog_band_mm", json_pack("[ff]", o.feature_r_in * MM, o.feature_r_out * MM));
    json_object_set_new(r, "dogs", json_integer(car->gear_body.feature_count));
    json_object_set_new(r, "width_mm", json_real(car->shiftdrum.ring_width * MM));
    json_object_set_new(r, "dog_height_mm", json_real(car->gear_body.dog_height * MM));
    int faces = io_ring_faces(sl);
    json_object_set_new(r, "dog_faces", json_pack("{s:b,s:b}", "towards_first", (faces & 2) != 0,
                                                  "towards_second", (faces & 1) != 0));
    json_object_set_new(r, "area_mm2", json_real(o.area * 1e6));
    json_object_set_new(r, "dogs_area_mm2", json_real(o.dogs_area * 1e6));
    json_object_set_new(r, "volume_mm3", json_real(io_ring_volume(car, sl, &o) * 1e9));
    json_object_set_new(r, "drive_flank_faces", json_integer(geartooth_outline_drive_facing(&o)));
    static const char *const EXT[] = {"dxf", "stl", "step"};
    for (size_t k = 0; k < sizeof EXT / sizeof *EXT; ++k) {
      snprintf(fn, sizeof fn, "%s.%s", name, EXT[k]);
      json_array_append_new(files, json_string(fn));
    }
    json_object_set_new(r, "files", files);
    json_array_append_new(arr, r);
    geartooth_outline_free(&o);
  }
  return arr;
}

void io_report_rings(FILE *f, const design_result *d) {
  const design_car *car = &d->car;
  const design_arrangement_result *a = &d->arrangement;
  int any = 0;
  for (size_t s = 0; a->found && s < a->n_sliders; ++s) {
    const design_drum_slider *sl = &a->sliders[s];
    if (!sl->ring) continue;
    geartooth_outline o;
    dogbox_error e;
    if (design_ring_outline(car, a, s, &o, &e)) continue;
    char name[32];
    design_ring_name(sl, name, sizeof name);
    if (!any++)
      fprintf(f, "\n### Dog rings\n\nEach separate dog ring is a part the shop cuts, like the "
                 "gears (its dogs stand on the faces towards the gears it engages).\n\n| ring | shaft | engages | outer d [mm] | "
                 "dogs' band r [mm] | width [mm] | volume [mm³] | files |\n|---|---|---|---|---|---|---|---|\n");
    char eng[48] = "";
    for (size_t k = 0, q = 0; k < sl->engages_len && q < sizeof eng - 8; ++k)
      q += (size_t)snprintf(eng + q, sizeof eng - q, "%s%d", k ? ", " : "", sl->engages[k]);
    fprintf(f, "| %s | %s | %s | %.3f | %.2f … %.2f | %.2f + %d × %.2f | %.0f | `%s.dxf`, `%s.stl`, `%s.step` |\n",
            name, sl->shaft ? "output" : "input", eng, 2 * a->ring_outer * MM, o.feature_r_in * MM, o.feature_r_out * MM,
            car->shiftdrum.ring_width * MM, (io_ring_faces(sl) & 1) + (io_ring_faces(sl) >> 1),
            car->gear_body.dog_height * MM, io_ring_volume(car, sl, &o) * 1e9, name, name, name);
    geartooth_outline_free(&o);
  }
}
