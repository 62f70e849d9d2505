/* sheet.c — the gear data sheet and the backlash in results.json, report.md
 * and the DXF; see io_sheet.h.
 * SPDX-License-Identifier: GPL-3.0-or-later */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "io_sheet.h"

#define UM 1e6
#define MM 1e3

const char *io_cut_point_text(double c, char *buf, size_t len) {
  if (fabs(c - 0.5) < 1e-12) snprintf(buf, len, "the middle of the thickness band (%.2f)", c);
  else if (c == 0) snprintf(buf, len, "the upper allowance, the thickest tooth (0)");
  else if (c == 1) snprintf(buf, len, "the lower allowance, the thinnest tooth (1)");
  else snprintf(buf, len, "%.2f of the thickness band from its upper allowance", c);
  return buf;
}

/* the backlash of the pair as cut, at the nominal centre distance */
static void at_cut(const design_pair *p, geartooth_backlash *b) {
  double A[2][2] = {{p->sheet[0].A_cut, p->sheet[0].A_cut}, {p->sheet[1].A_cut, p->sheet[1].A_cut}};
  double Aa[2] = {0, 0};
  geartooth_pair_backlash(&p->pair, A, Aa, b);
}

static json_t *num(double v) { return isfinite(v) ? json_real(v) : json_null(); }
static json_t *three(const double v[3], double f) {
  return json_pack("[ooo]", num(v[0] * f), num(v[1] * f), num(v[2] * f));
}

json_t *io_json_sheet(const design_car *car, const design_pair *p) {
  json_t *o = json_object(), *gears = json_array();
  char t[120];
  json_object_set_new(o, "cut_in_band", json_real(car->gears.cut_in_band));
  json_object_set_new(o, "cut_at", json_string(io_cut_point_text(car->gears.cut_in_band, t, sizeof t)));
  json_object_set_new(o, "centre_distance_allowance_um",
                      json_pack("[ff]", p->A_a[0] * UM, p->A_a[1] * UM));
  json_object_set_new(o, "backlash_circumferential_um",
                      json_pack("[ff]", p->backlash.jt[0] * UM, p->backlash.jt[1] * UM));
  json_object_set_new(o, "backlash_normal_um",
                      json_pack("[ff]", p->backlash.jn[0] * UM, p->backlash.jn[1] * UM));
  geartooth_backlash c;
  at_cut(p, &c);
  json_object_set_new(o, "backlash_as_cut_circumferential_um", json_real(c.jt[0] * UM));
  json_object_set_new(o, "backlash_as_cut_normal_um", json_real(c.jn[0] * UM));
  json_object_set_new(o, "x_as_cut", json_pack("[ff]", p->cut.g[0].x, p->cut.g[1].x));
  json_object_set_new(o, "df_as_cut_mm", json_pack("[ff]", p->cut.g[0].df * MM, p->cut.g[1].df * MM));
  for (int i = 0; i < 2; ++i) {
    const design_gear_sheet *s = &p->sheet[i];
    const geartooth_gear *g = &p->pair.g[i];
    json_t *j = json_object();
    json_object_set_new(j, "module_mm", json_real(p->pair.p.m * MM));
    json_object_set_new(j, "teeth", json_integer(g->z));
    json_object_set_new(j, "pressure_angle_deg", json_real(p->pair.p.rack.alpha * 180 / M_PI));
    json_object_set_new(j, "x", json_real(g->x));
    json_object_set_new(j, "d_mm", json_real(g->d * MM));
    json_object_set_new(j, "da_mm", json_real(g->da * MM));
    json_object_set_new(j, "df_mm", json_real(g->df * MM));
    json_object_set_new(j, "db_mm", json_real(g->db * MM));
    json_object_set_new(j, "iso1328_grade", json_integer(s->iso1328.grade));
    json_object_set_new(j, "f_pt_um", json_real(s->iso1328.f_pt * UM));
    json_object_set_new(j, "F_alpha_um", json_real(s->iso1328.F_alpha * UM));
    json_object_set_new(j, "F_beta_um", json_real(s->iso1328.F_beta * UM));
    json_object_set_new(j, "F_p_um", json_real(s->iso1328.F_p * UM));
    json_object_set_new(j, "thickness_allowance_um", json_pack("[ff]", s->A_sn[0] * UM, s->A_sn[1] * UM));
    json_object_set_new(j, "thickness_allowance_source", json_string(s->source));
    json_object_set_new(j, "cut_allowance_um", json_real(s->A_cut * UM));
    json_object_set_new(j, "span_teeth_k", json_integer(s->k));
    json_object_set_new(j, "span_W_k_mm", three(s->W, MM)); /* nominal, upper (largest), lower */
    json_object_set_new(j, "ball_diameter_mm", json_real(s->D_M * MM));
    json_object_set_new(j, "ball_diameter_theoretical_mm", json_real(s->D_M_theory * MM));
    json_object_set_new(j, "over_balls_M_dK_mm", three(s->M, MM));
    json_object_set_new(j, "ball_contact_diameter_mm", num(s->d_contact * MM));
    json_object_set_new(j, "ball_measurable", json_boolean(s->ball_ok));
    json_array_append_new(gears, j);
  }
  json_object_set_new(o, "gears", gears);
  return o;
}

size_t io_sheet_lines(const design_car *car, const design_pair *p, int i,
                      char L[IO_SHEET_LINES][IO_SHEET_LINE]) {
  const design_gear_sheet *s = &p->sheet[i];
  const geartooth_gear *g = &p->pair.g[i];
  size_t n = 0;
  char t[120];
#define LINE(...) snprintf(L[n++], IO_SHEET_LINE, __VA_ARGS__)
  LINE("GEAR DATA (spur, mm, um)");
  LINE("module m = %.4f", p->pair.p.m * MM);
  LINE("teeth z = %d", g->z);
  LINE("pressure angle alpha = %.2f deg", p->pair.p.rack.alpha * 180 / M_PI);
  LINE("basic rack ha* %.3g hf* %.3g rho* %.3g", car->gears.ha, car->gears.hf, car->gears.rho_f);
  LINE("profile shift x = %+.4f", g->x);
  LINE("reference d = %.4f", g->d * MM);
  LINE("tip d_a = %.4f", g->da * MM);
  LINE("root d_f = %.4f (as cut %.4f)", g->df * MM, p->cut.g[i].df * MM);
  LINE("base d_b = %.4f", g->db * MM);
  LINE("ISO 1328-1 grade %d: f_pt %.1f F_alpha %.1f F_beta %.1f F_p %.1f um", s->iso1328.grade,
       s->iso1328.f_pt * UM, s->iso1328.F_alpha * UM, s->iso1328.F_beta * UM, s->iso1328.F_p * UM);
  LINE("thickness allowance A_sn %+.0f / %+.0f um (%s)", s->A_sn[0] * UM, s->A_sn[1] * UM, s->source);
  LINE("cut at A_sn %+.1f um: %s", s->A_cut * UM, io_cut_point_text(car->gears.cut_in_band, t, sizeof t));
  LINE("span W_k over k = %d: %.4f (max %.4f, min %.4f)", s->k, s->W[0] * MM, s->W[1] * MM, s->W[2] * MM);
  LINE("over balls D_M %.3f: M_dK %.4f (max %.4f, min %.4f)%s", s->D_M * MM, s->M[0] * MM,
       s->M[1] * MM, s->M[2] * MM, s->ball_ok ? "" : " NOT MEASURABLE");
  LINE("mate z = %d, centre distance %.4f (%+.0f / %+.0f um)", p->pair.g[1 - i].z, p->pair.a * MM,
       p->A_a[0] * UM, p->A_a[1] * UM);
  LINE("backlash j_t %.0f..%.0f um, j_n %.0f..%.0f um", p->backlash.jt[0] * UM,
       p->backlash.jt[1] * UM, p->backlash.jn[0] * UM, p->backlash.jn[1] * UM);
  /* the back-cut of the dogs or pockets (cad_out.h: the STL and STEP draw it) */
  int facing = geartooth_outline_drive_facing(&p->outline[i]);
  if (facing && car->gear_body.dog_backcut > 0) {
    int dogs = p->outline[i].dogs_area > 0;
    double h = dogs ? car->gear_body.dog_height : p->face_width;
    LINE("back-cut %.1f deg, drive flanks on DRIVE facing %s: %s +%.3f",
         car->gear_body.dog_backcut * 180 / M_PI, facing > 0 ? "ccw" : "cw",
         dogs ? "dog tip" : "pocket back face", h * tan(car->gear_body.dog_backcut) * MM);
  }
  /* which faces the dogs stand on (the DXF is their plan: both faces' dogs
   * are the DOGS outlines and their drive flanks the DRIVE lines, back-cut
   * each from its own face) */
  if (p->outline[i].dogs_area > 0)
    LINE("dogs %.2f proud of %s", car->gear_body.dog_height * MM,
         p->outline[i].dog_faces == 3 ? "both faces (z = 0 and z = width), same plan"
                                      : "the face z = width");
#undef LINE
  return n;
}

void io_report_sheet(FILE *f, const design_car *car, const design_pair *p) {
  char t[120];
  geartooth_backlash c;
  at_cut(p, &c);
  fprintf(f, "\nBacklash (DIN 3967, from the allowances and the centre distance allowance "
             "%+.0f / %+.0f µm): circumferential j_t %.0f … %.0f µm, normal j_n %.0f … %.0f µm "
             "(least … most); as cut at %s and the nominal centre distance, j_t %.0f µm. "
             "ISO 6336 rates the nominal tooth.\n\n",
          p->A_a[0] * UM, p->A_a[1] * UM, p->backlash.jt[0] * UM, p->backlash.jt[1] * UM,
          p->backlash.jn[0] * UM, p->backlash.jn[1] * UM,
          io_cut_point_text(car->gears.cut_in_band, t, sizeof t), c.jt[0] * UM);
  const design_gear_sheet *s = p->sheet;
  const geartooth_gear *g = p->pair.g;
  fprintf(f, "| data sheet | gear 1 | gear 2 |\n|---|---|---|\n");
  fprintf(f, "| m [mm], z, α [°] | %.4f, %d, %.1f | %.4f, %d, %.1f |\n", p->pair.p.m * MM, g[0].z,
          p->pair.p.rack.alpha * 180 / M_PI, p->pair.p.m * MM, g[1].z, p->pair.p.rack.alpha * 180 / M_PI);
  fprintf(f, "| x | %+.4f | %+.4f |\n", g[0].x, g[1].x);
  fprintf(f, "| d, d_a, d_f, d_b [mm] | %.3f, %.3f, %.3f, %.3f | %.3f, %.3f, %.3f, %.3f |\n",
          g[0].d * MM, g[0].da * MM, g[0].df * MM, g[0].db * MM, g[1].d * MM, g[1].da * MM,
          g[1].df * MM, g[1].db * MM);
  fprintf(f, "| ISO 1328-1 grade: f_pt, F_α, F_β, F_p [µm] | %d: %.1f, %.1f, %.1f, %.1f | %d: %.1f, "
             "%.1f, %.1f, %.1f |\n",
          s[0].iso1328.grade, s[0].iso1328.f_pt * UM, s[0].iso1328.F_alpha * UM,
          s[0].iso1328.F_beta * UM, s[0].iso1328.F_p * UM, s[1].iso1328.grade,
          s[1].iso1328.f_pt * UM, s[1].iso1328.F_alpha * UM, s[1].iso1328.F_beta * UM,
          s[1].iso1328.F_p * UM);
  fprintf(f, "| A_sn upper / lower [µm] | %+.0f / %+.0f (%s) | %+.0f / %+.0f (%s) |\n",
          s[0].A_sn[0] * UM, s[0].A_sn[1] * UM, s[0].source, s[1].A_sn[0] * UM, s[1].A_sn[1] * UM,
          s[1].source);
  fprintf(f, "| cut at A_sn [µm] | %+.1f | %+.1f |\n", s[0].A_cut * UM, s[1].A_cut * UM);
  fprintf(f, "| W_k over k [mm] | %.4f over %d (%.4f … %.4f) | %.4f over %d (%.4f … %.4f) |\n",
          s[0].W[0] * MM, s[0].k, s[0].W[2] * MM, s[0].W[1] * MM, s[1].W[0] * MM, s[1].k,
          s[1].W[2] * MM, s[1].W[1] * MM);
  fprintf(f, "| M_dK over balls D_M [mm] | %.4f over %.2f (%.4f … %.4f)%s | %.4f over %.2f (%.4f … "
             "%.4f)%s |\n",
          s[0].M[0] * MM, s[0].D_M * MM, s[0].M[2] * MM, s[0].M[1] * MM,
          s[0].ball_ok ? "" : " **not measurable**", s[1].M[0] * MM, s[1].D_M * MM,
          s[1].M[2] * MM, s[1].M[1] * MM, s[1].ball_ok ? "" : " **not measurable**");
  fprintf(f, "\nThe same data sheet is on the layer DATA of each gear's DXF.\n");
}

json_t *io_json_verdicts(const design_result *d) {
  design_verdicts v;
  design_verdicts_of(d, &v);
  json_t *o = json_object(), *a = json_array();
  json_object_set_new(o, "failed", json_integer(v.failed));
  for (size_t k = 0; k < v.n; ++k)
    json_array_append_new(a, json_pack("{s:s,s:s,s:s}", "what", v.v[k].what, "result",
                                       v.v[k].info ? "INFO" : v.v[k].pass ? "PASS" : "FAIL",
                                       "detail", v.v[k].detail));
  json_object_set_new(o, "checks", a);
  return o;
}
