/* geartooth.h — exact spur-gear geometry (ISO 21771 / DIN 3960 terms): a gear
 * pair from module, tooth counts, profile shifts, the basic rack and the
 * centre distance; the free-module design of thesis eq. (211)–(212); the
 * checks that decide whether a pair can be cut and run; the tooth profile as
 * exact curves (involute flank, and the trochoid the rack's tip radius
 * generates); and the whole gear body as closed outlines of exact segments.
 *
 * SI units throughout (m, rad). Spur gears only (β = 0), external teeth.
 * Functions that can fail return a dogbox_status (core.h; DOGBOX_BAD_INPUT for
 * a pair that cannot be made, DOGBOX_NO_SOLUTION when no tooth counts meet the
 * ranges) and write a sentence into err->msg.
 * SPDX-License-Identifier: GPL-3.0-or-later */
#ifndef DOGBOX_GEARTOOTH_H
#define DOGBOX_GEARTOOTH_H

#include <stddef.h>

#include "core.h"

DOGBOX_BEGIN_DECLS

/* Basic rack profile (ISO 53): pressure angle and coefficients of the module.
 * The generating tool is its counterpart: tool addendum h_aP0* = h_fP*, tool
 * tip radius ρ_aP0* = ρ_fP*. ISO 53 profile A: α 20°, 1.0, 1.25, 0.38. */
typedef struct {
  double alpha; /* α_P, rad */
  double ha;    /* h_aP* */
  double hf;    /* h_fP* */
  double rho_f; /* ρ_fP* */
} geartooth_rack;

typedef struct {
  double m;    /* module, m */
  int z[2];    /* pinion, wheel */
  double x[2]; /* profile shift coefficients; x[1] ignored when a > 0 */
  geartooth_rack rack;
  /* Centre distance, m. 0: it follows from x1 + x2 (zero backlash). > 0: the
   * sum x1 + x2 follows from it (the inverse problem) and x2 = sum − x1. */
  double a;
  /* Extra tip shortening per gear, m off the tip radius (>= 0): a wire-EDM
   * gear may have any tip circle (thesis §7.3, "for spatial reasons"). */
  double tip_reduction[2];
} geartooth_pair_params;

/* Limits for the checks. */
typedef struct {
  double s_a_min;       /* smallest tip thickness, m */
  double eps_alpha_min; /* smallest transverse contact ratio */
  double clearance_min; /* smallest tip/root clearance, m */
  double wire_radius;   /* EDM wire radius, m */
  double spark_gap;     /* EDM spark gap (overcut), m */
} geartooth_limits;

typedef struct {
  int z;
  double x;
  double d, db, da, df; /* reference, base, tip, root diameters, m */
  double dw;            /* operating pitch diameter, m */
  double dFf;           /* root form diameter (end of the generated involute), m */
  double dNf;           /* active root diameter (mate's tip reaches it), m */
  double s;             /* tooth thickness at d, m */
  double s_a;           /* tooth thickness at da, m */
  double x_min;         /* undercut limit of the rack, ISO 21771 */
  double fillet_radius_min; /* smallest radius of curvature of the fillet, m */
} geartooth_gear;

typedef enum {
  GEARTOOTH_CHECK_UNDERCUT,
  GEARTOOTH_CHECK_TIP_THICKNESS,
  GEARTOOTH_CHECK_CONTACT_RATIO,
  GEARTOOTH_CHECK_INTERFERENCE, /* d_Nf >= d_Ff on both gears */
  GEARTOOTH_CHECK_CLEARANCE,    /* tip/root clearance both ways */
  GEARTOOTH_CHECK_FILLET_WIRE,  /* fillet radius >= wire radius + spark gap */
  GEARTOOTH_N_CHECKS
} geartooth_check_id;

typedef struct {
  const char *name; /* "undercut", "tip_thickness", ... */
  int pass;
  double value, limit; /* the worse gear's value and the limit, SI */
  char text[200];      /* one line for a person */
} geartooth_check;

typedef struct {
  geartooth_pair_params p; /* as used: x[1] and a filled in */
  double a_d;       /* reference centre distance m (z1 + z2) / 2, m */
  double a;         /* operating centre distance, m */
  double alpha_wt;  /* operating pressure angle, rad */
  double k;         /* tip shortening coefficient (k·m off each tip), >= 0 */
  double pb;        /* base pitch, m (equal on both gears) */
  double eps_alpha; /* transverse contact ratio */
  double clearance[2]; /* tip of gear i to root of the mate, m */
  geartooth_gear g[2];
  geartooth_check checks[GEARTOOTH_N_CHECKS];
  int all_pass;
} geartooth_pair;

/* inv α = tan α − α, and its inverse (Newton from Cheng's start; the
 * inverse has no closed form). */
double geartooth_inv(double alpha);
double geartooth_inv_inverse(double inv_value);

/* Computes the pair and runs the checks. Fails on bad input (z < 5, m <= 0,
 * a centre distance the tip circles cannot fit or the involutes cannot
 * reach) with the quantity named. */
dogbox_status geartooth_pair_make(const geartooth_pair_params *p, const geartooth_limits *lim,
                                  geartooth_pair *out, dogbox_error *err);

/* Free-module design, thesis eq. (211)–(212): m = 2a / (z1 + z2), x2 = −x1. */
dogbox_status geartooth_free_module(double a, int z1, int z2, double x1, const geartooth_rack *rack,
                                    const geartooth_limits *lim, geartooth_pair *out,
                                    dogbox_error *err);

/* The profile shift 0.02 above the rack's undercut limit for z teeth, or 0
 * where z has no undercut at x = 0. */
double geartooth_auto_x1(const geartooth_rack *rack, int z);

/* Room the design must respect (0: none), and the pressure-angle range it
 * may move in (alpha_min = alpha_max: keep the rack's α). */
typedef struct {
  double da_max[2]; /* largest tip diameter of each gear, m */
  double alpha_min, alpha_max; /* rad */
} geartooth_design_room;

/* The free-module design procedure of thesis §7.3: m by eq. (211), x2 = −x1
 * (eq. 212) with x1 given or NaN for geartooth_auto_x1; the tip of a gear is
 * shortened where da_max needs it ("addendum changed for spatial reasons");
 * if a check still fails (undercut, low contact ratio, pointed tip, ...) the
 * pressure angle is moved in 0.5° steps, nearest first, within
 * [alpha_min, alpha_max] ("pressure angle changed if undercutting or low
 * contact ratio occur"), with the tool tip radius reduced where the larger α
 * leaves it no room. The first variant that passes every check is kept; if
 * none does, the variant at the rack's own α is returned with its failing
 * checks. changes receives one line per adjustment made ("" if none). */
dogbox_status geartooth_free_module_design(double a, int z1, int z2, double x1,
                                           const geartooth_rack *rack, const geartooth_limits *lim,
                                           const geartooth_design_room *room, geartooth_pair *out,
                                           char *changes, size_t changes_len, dogbox_error *err);

/* Tooth thickness (arc) at diameter dy of gear g, m; NaN below the base circle. */
double geartooth_thickness_at(const geartooth_gear *g, double dy);

/* Profile-shift sum for zero backlash at centre distance a (the inverse
 * problem) and the centre distance of a sum (ISO 21771 5.x). */
double geartooth_x_sum_from_a(double m, int z1, int z2, double alpha, double a);
double geartooth_a_from_x_sum(double m, int z1, int z2, double alpha, double x_sum);

/* ---------------------------------------------- tolerances and inspection */

/* Tooth thickness allowances of DIN 3967:1978: a designation is a deviation
 * series (a, ab, b, bc, c, cd, d, e, f, g, h: the upper allowance A_sne) and a
 * tolerance series (21..30: T_sn, so A_sni = A_sne − T_sn), both tabulated
 * over the reference diameter (Tables 1 and 2). Designation k (0 ..
 * GEARTOOTH_DIN3967_N − 1) is named "a21" .. "h30" (KISSsoft's spelling,
 * "cd25"); geartooth_din3967_parse also takes DIN's "25cd" and returns the
 * index or −1. geartooth_din3967 gives the normal allowances (m, <= 0) at
 * reference diameter d (m); it refuses k outside and d beyond 10 m. */
#define GEARTOOTH_DIN3967_N 110
const char *geartooth_din3967_name(int k);
int geartooth_din3967_parse(const char *designation);
dogbox_status geartooth_din3967(int k, double d, double *upper, double *lower, dogbox_error *err);

/* The ISO 1328-1:1995 tolerances of accuracy grade Q (1..12) for a gear of
 * reference diameter d, module m and face width b (m): the standard's
 * formulas at the geometric mean of the table range each value falls in,
 * times 2^((Q−5)/2), rounded as its tables are. All in m. */
typedef struct {
  int grade;
  double f_pt;     /* single pitch deviation */
  double F_p;      /* total cumulative pitch deviation */
  double F_alpha;  /* total profile deviation */
  double f_falpha; /* profile form deviation */
  double f_Halpha; /* profile slope deviation */
  double F_beta;   /* total helix deviation */
  double f_Hbeta;  /* helix slope deviation */
} geartooth_iso1328_tolerances;
void geartooth_iso1328(double d, double m, double b, int Q, geartooth_iso1328_tolerances *t);

/* One gear as the inspection formulas need it (helix allowed, so that the
 * published helical reports can be checked; dogbox's gears are spur):
 * normal module, normal pressure angle, helix angle at d (rad), teeth,
 * profile shift of the nominal tooth. */
typedef struct {
  double m_n, alpha_n, beta;
  int z;
  double x;
} geartooth_measure_gear;
/* Gear `gear` of a pair in those terms. */
geartooth_measure_gear geartooth_measure_of(const geartooth_pair *p, int gear);

/* Span measurement (base tangent length, DIN 3960 / ISO 21771): the number
 * of teeth k spanned so that the anvils touch near d + 2 x m_n, and W_k over
 * k teeth with the normal thickness allowance A_sn (m, 0: the nominal tooth;
 * W_k moves by A_sn cos α_n). NAN / 0 on a gear out of range. */
int geartooth_span_teeth(const geartooth_measure_gear *g);
double geartooth_span(const geartooth_measure_gear *g, int k, double A_sn);

/* Dimension over two balls M_dK (ISO 21771; for spur gears the same over
 * two pins): the ball of diameter D_M in two spaces opposite (half a pitch
 * off for an odd count), with the normal allowance A_sn; contact_diameter
 * (may be NULL) receives the diameter the ball touches the flanks on. The
 * theoretical ball touches on d + 2 x m_n (geartooth_ball_diameter); a
 * shop takes the next ball it has. NAN on a gear out of range. */
double geartooth_ball_diameter(const geartooth_measure_gear *g);
double geartooth_over_balls(const geartooth_measure_gear *g, double D_M, double A_sn,
                            double *contact_diameter);

/* Backlash on the operating pitch circle from the allowances (DIN 3967):
 * A_sn[gear][0] upper, [1] lower (normal, m, <= 0); A_a[0] upper, [1] lower
 * centre-distance allowance (m). jt: circumferential (transverse) backlash,
 * jn = jt cos α_n cos β the normal backlash, each [0] least (the thickest
 * teeth at the shortest centre distance) and [1] most. */
typedef struct {
  double jt[2], jn[2];
} geartooth_backlash;
void geartooth_backlash_of(double alpha_n, double beta, double alpha_t, double alpha_wt,
                           const double A_sn[2][2], const double A_a[2], geartooth_backlash *out);
/* The same for a spur pair of geartooth. */
void geartooth_pair_backlash(const geartooth_pair *p, const double A_sn[2][2], const double A_a[2],
                             geartooth_backlash *out);

/* The pair as it is cut with normal thickness allowances A_sn[gear] (<= 0):
 * each tooth generated at x_E = x + A_sn / (2 m tan α), so thinner by
 * |A_sn| at d with its root and fillet deeper, its tip circle unchanged; the
 * checks and operating data stay the nominal pair's (ISO 6336 rates the
 * nominal tooth). Profiles and outlines made from it are the cut gear. */
dogbox_status geartooth_pair_thinned(const geartooth_pair *nominal, const double A_sn[2],
                                     geartooth_pair *cut, dogbox_error *err);

/* ---------------------------------------------------------- tooth profile */

/* The half profile of one tooth in polar form around its centre line:
 * ψ(r) is the half-thickness angle at radius r. The flank is the involute for
 * r in [r_Ff, r_a]; the fillet is the trochoid that the tool tip radius
 * generates, parametrised by the rack travel t in [t_root, t_form]: at t_root
 * it touches the root circle, at t_form it meets the involute at r_Ff with a
 * common tangent. */
typedef struct {
  double m, alpha, x, rho, h_tool; /* module, α, x, tool tip radius and addendum (m) */
  double r, rb, ra, rf, rFf;       /* reference, base, tip, root, form radii */
  double psi0;                     /* s/d + inv α: ψ(r) = psi0 − inv α_r on the flank */
  double t_root, t_form;           /* trochoid parameter range (rack travel, m) */
  double psi_space;                /* π / z: half the angular pitch */
} geartooth_profile;

dogbox_status geartooth_profile_make(const geartooth_pair *pair, int gear, geartooth_profile *out,
                                     dogbox_error *err);
/* Flank: half-thickness angle at radius r (involute). */
double geartooth_flank_psi(const geartooth_profile *pr, double r);
/* Fillet: radius and half-thickness angle at rack travel t (trochoid). */
void geartooth_fillet_point(const geartooth_profile *pr, double t, double *r, double *psi);

/* --------------------------------------------------------------- outlines */

typedef enum {
  GEARTOOTH_SEG_LINE,
  GEARTOOTH_SEG_ARC,      /* centre c, radius, from p0 to p1, ccw or cw */
  GEARTOOTH_SEG_INVOLUTE, /* flank: t = radius from t0 to t1 */
  GEARTOOTH_SEG_TROCHOID  /* fillet: t = rack travel from t0 to t1 */
} geartooth_seg_kind;

typedef struct {
  geartooth_seg_kind kind;
  double p0[2], p1[2]; /* exact end points, shared with the neighbours */
  double c[2], radius; /* arcs */
  int ccw;             /* arcs: 1 counter-clockwise */
  /* curves: the point at parameter t is at polar angle theta + side·ψ(t) */
  double t0, t1, theta;
  int side;
  const geartooth_profile *profile;
  int drive; /* a line: 1 if it is the drive flank of a dog or pocket */
} geartooth_seg;

typedef struct {
  char layer[32]; /* TEETH (a ring: OUTER), BORE, POCKETS, DOGS */
  geartooth_seg *seg;
  size_t n;
  int hole; /* 1: material outside (clockwise) */
  /* a pocket or dog (layer POCKETS, DOGS): its rounded sector r_in..r_out of
   * angular width beta centred on phi, corners rc (m, rad), and the side
   * whose line drives (the segment marked drive): +1 the side at
   * phi + beta/2, −1 the one at phi − beta/2, 0 none marked */
  int feature;
  double r_in, r_out, phi, beta, rc, pitch; /* pitch: 2π / features */
  int drive;
} geartooth_contour;

/* The gear body around the teeth, from the car file (lengths in m). */
typedef enum { GEARTOOTH_BODY_NONE = 0, GEARTOOTH_BODY_POCKETS = 1, GEARTOOTH_BODY_DOGS = 2 } geartooth_feature;
/* "none", "pockets", "dogs" (the car file's and results.json's names); NULL outside */
#define GEARTOOTH_N_FEATURES 3
const char *geartooth_feature_name(geartooth_feature f);

typedef struct {
  double bore_diameter;        /* plain bore, or the spline's minor diameter */
  int spline_teeth;            /* 0: plain bore; else straight-sided internal spline */
  double spline_major_diameter;
  double spline_width;         /* width of each spline tooth space, m */
  double hub_min;              /* material between the spline and the pockets, m */
  double rim_min;              /* material between the pockets and the root circle (>= 4 mm) */
  geartooth_feature feature;
  int feature_count;           /* pockets or dogs around the gear */
  double feature_angle;        /* angular width of one pocket/dog, rad */
  double corner_radius;        /* pocket/dog corner radius (>= 4 mm) */
  /* the radial band of the pockets or dogs (a ring and its mate share one),
   * m; 0: from hub_min and rim_min. It must lie within those. */
  double feature_r_in, feature_r_out;
  /* which flank of each dog or pocket drives (carries the torque under
   * power; the one that gets the back-cut): +1 the flank that faces +φ
   * (counter-clockwise) seen from the face z = width, where the dogs stand
   * and the pockets are engaged; −1 the one facing −φ; 0 none marked. A
   * dog's flank faces out of the dog, a pocket's wall out of the material. */
  int drive_side;
  /* the faces a body with dogs carries them on: bit 1 z = width, bit 2 z = 0
   * (a sliding gear that engages gears on both sides, thesis §7.2: 3); 0:
   * the face z = width alone. The same dogs, drive flank and drive_side on
   * both faces: one part turns one way under power, whichever gear it
   * engages. Ignored for pockets. */
  int dog_faces;
} geartooth_body_params;

typedef struct {
  geartooth_profile profile; /* the curves the tooth segments point to */
  geartooth_contour *contour;
  size_t n;
  double area; /* exact area of the material, m² */
  double dogs_area; /* exact area of all its dogs (layer DOGS), m² */
  double feature_r_in, feature_r_out; /* radial extent of pockets or dogs, m */
  double rim, hub;                    /* as built, m */
  /* the faces its dogs stand on, as geartooth_body_params.dog_faces (1 or 3;
   * 0 without dogs): what the STL, the STEP, the volume and the FE take */
  int dog_faces;
} geartooth_outline;

/* The band between hub and rim that pockets or dogs of gear `gear` may use
 * (m): r_in = bore or spline radius + hub_min, r_out = root radius − rim_min. */
void geartooth_feature_band(const geartooth_pair *pair, int gear, const geartooth_body_params *b,
                            double *r_in, double *r_out);
/* 1 if n pockets or dogs of angular width beta with corner radius rc fit in
 * the band r_in..r_out (the corners 2 rc radially, each side straight). */
int geartooth_features_fit(double r_in, double r_out, int n, double beta, double rc);

/* Builds the closed outlines of gear `gear` of the pair: the toothed
 * contour (counter-clockwise), the bore or spline and the pockets (clockwise
 * holes), dogs on their own layer. Fails if the fillet undercuts the flank, the
 * tooth is pointed, or the body features do not fit between hub and rim.
 * The curve segments point at out->profile: use the outline where it was
 * made (do not copy the struct); free it with geartooth_outline_free. */
dogbox_status geartooth_outline_make(const geartooth_pair *pair, int gear,
                                     const geartooth_body_params *b, geartooth_outline *out,
                                     dogbox_error *err);
void geartooth_outline_free(geartooth_outline *o);
/* A separate dog ring (thesis §7.2): the circle r_outer (layer OUTER), the
 * spline or bore of bp (BORE, a hole) and bp->feature_count dogs of
 * bp->feature_angle in the band bp->feature_r_in..feature_r_out (DOGS; a
 * ring carries them on both faces). Fails if the dogs do not fit between
 * hub_min and rim_min. area: the ring's, without the dogs. */
dogbox_status geartooth_ring_outline_make(double r_outer, const geartooth_body_params *bp,
                                          geartooth_outline *out, dogbox_error *err);

/* The section of a pocket or dog (a contour with feature set) whose drive
 * flank is moved out by widen >= 0 parallel to itself, the corners kept
 * tangent: at the distance ζ from the face where the dogs stand or the
 * pockets are engaged, a back-cut (hook) angle h undercuts the drive flank by
 * widen = ζ·tan h (the dog is wider at its tip, the pocket behind its
 * mouth). The same segments in the same order as c (free out->seg). A contour
 * without a marked drive flank comes back as it is. Fails (bad input) when
 * the widened flank would reach the next feature at the band's inner radius
 * (asin(widen / r_in) >= pitch − beta). */
dogbox_status geartooth_feature_section(const geartooth_contour *c, double widen,
                                        geartooth_contour *out, dogbox_error *err);
/* Which way the marked drive flanks of o's dogs or pockets face: +1 +φ
 * (counter-clockwise seen from z = width; a dog's flank out of the dog, a
 * pocket's wall out of the material), −1 −φ, 0 none marked. */
int geartooth_outline_drive_facing(const geartooth_outline *o);
/* The exact area of a closed contour (m², counter-clockwise positive). */
double geartooth_contour_area(const geartooth_contour *c);
/* The volume of a pocket or dog whose drive flank is back-cut by the hook
 * angle with tangent tan_hook over the length (m³): the ruled solid between
 * the contour and its section at widen = length·tan_hook, segment joined to
 * segment (uniform along lines, in angle along arcs) as a taper-cutting wire
 * and the STEP's and STL's walls join them; in closed form from the two
 * areas and their mixed area. Negative for a pocket. */
double geartooth_feature_volume(const geartooth_contour *c, double length, double tan_hook);
/* The volume of a body of outline o (m³): extruded to width, its pockets
 * back-cut through the width from the face z = width, its dogs dog_height
 * proud of the faces dog_faces names (bit 1: z = width, bit 2: z = 0),
 * back-cut from their root. tan_hook 0: prisms (area·width + dogs_area·h). */
double geartooth_outline_volume(const geartooth_outline *o, double width, double dog_height,
                                int dog_faces, double tan_hook);

/* Point and unit tangent (direction of travel) of a segment at fraction u in [0, 1]. */
void geartooth_seg_eval(const geartooth_seg *s, double u, double p[2], double tangent[2]);

/* Fills pts with a polyline through the contour whose chords stay within tol
 * of the exact curves (end points exact); returns the number of points
 * written (the first point is not repeated at the end), or -1 if cap is too
 * small. */
long geartooth_contour_polyline(const geartooth_contour *c, double tol, double *pts, size_t cap);
/* The same with no chord longer than max_len (a mesher's boundary spacing). */
long geartooth_contour_polyline_max(const geartooth_contour *c, double tol, double max_len,
                                    double *pts, size_t cap);


/* ------------------------------------------------ tooth counts, thesis §5.6 */

/* Gear ratios are rational: the total ratio of gear k is eq. (100)
 *   i_k = i_p · (z2/z1)_k · (z_rear/z_front),
 * the primary drive i_p fixed (KTM 500 EXC: 76/32), the gearbox pair and the
 * final-drive sprockets chosen within Table 14's ranges. The shafts' centre
 * distance a is fixed by the engine case, so with the free module of eq. (211)
 * m = 2a/(z1 + z2) the tooth sum sets the module (§7.1): a large sum gives
 * small teeth that lack bending strength, a small one a low contact ratio;
 * the module range bounds both. */
#define GEARTOOTH_TEETH_MAX_GEARS 12

/* Optional extra test of a candidate pair (e.g. the free-module design and
 * its checks at this pair's module); returns 1 to admit the pair. */
typedef int (*geartooth_pair_filter)(int z1, int z2, void *ctx);

typedef struct {
  int gears;             /* 1..GEARTOOTH_TEETH_MAX_GEARS */
  const double *ratios;  /* desired total ratios i_k, first gear first, strictly decreasing */
  double primary_ratio;  /* i_p = driven / driving teeth of the primary drive, > 0 */
  int z_min, z_max;      /* teeth of either gear of a gearbox pair (Table 14: 14..36) */
  int front_min, front_max; /* final-drive sprocket on the gearbox output (12..14) */
  int rear_min, rear_max;   /* sprocket on the axle (33..40) */
  double centre_distance;   /* a, m (> 0) */
  double module_min, module_max; /* allowed m = 2a/(z1+z2), m */
  /* eq. (197): i_k / i_k+1 >= step_min; 1 asks only for distinct ratios in
   * the order given (a step is always > 1). */
  double step_min;
  int fixed_gear;        /* 0-based gear whose pair is given (the stock first gear, §7.1); -1: none */
  int fixed_z[2];        /* its pinion and wheel */
  geartooth_pair_filter filter; /* NULL: every pair within the ranges */
  void *filter_ctx;
} geartooth_teeth_params;

typedef struct {
  int gears;
  int z_front, z_rear;                      /* final drive */
  int z[GEARTOOTH_TEETH_MAX_GEARS][2];      /* pinion (input shaft), wheel (output shaft) */
  double ratio[GEARTOOTH_TEETH_MAX_GEARS];  /* i_possible,k, total */
  double error[GEARTOOTH_TEETH_MAX_GEARS];  /* i_possible,k − i_k */
  double module[GEARTOOTH_TEETH_MAX_GEARS]; /* m = 2a/(z1+z2), m */
  double sum_abs_error;                     /* Σ_k |i_possible,k − i_k| (§5.6) */
  long pairs_admitted;   /* distinct-ratio pairs that passed ranges, module and filter */
  long pairs_filtered;   /* pairs within ranges and module that the filter refused */
  long final_drives;     /* sprocket combinations examined */
} geartooth_teeth_result;

/* The final drive and one pair per gear that minimise Σ|i_possible,k − i_k|
 * (§5.6, Table 14), exactly: every final drive is examined, and for each a
 * dynamic programme over the gears (options sorted by ratio) finds the best
 * assignment whose total ratios keep the order of the input with
 * i_k / i_k+1 >= step_min. Without that coupling the best pair per gear would
 * be independent; with it, the programme is still exact. Among pairs of equal
 * ratio the smaller tooth sum (larger module, stronger teeth) is taken; among
 * equal sums of errors the first final drive (front, then rear teeth
 * ascending). Refuses, naming the quantity: gears out of range, ratios not
 * finite, not positive or not strictly decreasing, an empty teeth range
 * (min > max), a module range that is empty or not positive, a fixed pair
 * outside the teeth or module range, no pair within the module range, and no
 * assignment that keeps the order. */
dogbox_status geartooth_teeth_select(const geartooth_teeth_params *p, geartooth_teeth_result *out,
                                     dogbox_error *err);

DOGBOX_END_DECLS
#endif
