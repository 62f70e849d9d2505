/* cad_out.h — the files a shop and a CAD user take: wire-EDM DXF of each gear
 * (closed contours of tangent-continuous arcs), an SVG drawing of a pair in
 * mesh, and STL through assimp.
 *
 * Every writer writes to PATH.tmp and renames, so a failed run never leaves a
 * file that looks complete. Lengths in m inside; the files are in mm.
 * Returns a dogbox_status (core.h: DOGBOX_IO for a file that cannot be
 * written) with the sentence in err->msg.
 * SPDX-License-Identifier: GPL-3.0-or-later */
#ifndef DOGBOX_CAD_OUT_H
#define DOGBOX_CAD_OUT_H

#include <stddef.h>

#include "fea.h"
#include "geartooth.h"
#include "shiftdrum.h"

DOGBOX_BEGIN_DECLS

/* A closed contour as a polyline with bulges (the DXF R12 POLYLINE form):
 * vertex k runs to vertex k+1 (the last to the first) on an arc of included
 * angle 4·atan(bulge), counter-clockwise for bulge > 0; 0 is a straight line. */
typedef struct {
  double *x, *y, *bulge; /* m */
  size_t n;
} cad_arcpath;

typedef struct {
  size_t arcs;        /* arcs written over all contours */
  size_t lines;
  double max_deviation; /* largest distance found between the arcs and the exact curves, m */
} cad_fit_stats;

/* Fits contour c with arcs: exact arcs and lines are kept, the involute and
 * trochoid segments become biarcs (two arcs sharing a tangent at their joint,
 * tangent to the curve at both ends), split in half until no sampled point
 * of the curve lies farther than tol from them. End points are the exact
 * segment end points, so consecutive arcs share them bit for bit. */
dogbox_status cad_fit_arcs(const geartooth_contour *c, double tol, cad_arcpath *out,
                           cad_fit_stats *st, dogbox_error *err);
void cad_arcpath_free(cad_arcpath *p);

/* DXF R12 ASCII for wire EDM: $INSUNITS = 4 (mm), one closed POLYLINE with
 * bulges per contour, on the contour's layer (TEETH, BORE, POCKETS, DOGS;
 * DATA holds the data sheet when one is given), and each marked drive flank
 * of a pocket or dog (geartooth_contour.drive: the flank the back-cut
 * undercuts) as a LINE on the layer DRIVE, over the contour's segment.
 * tol is the chordal tolerance of the arc fit (1 µm by default). */
dogbox_status cad_dxf_write(const char *path, const geartooth_outline *o, double tol,
                            cad_fit_stats *st, dogbox_error *err);
/* The same with the gear's data sheet: n_lines lines of text (printable
 * ASCII; others become '?') as TEXT entities beside the gear on the layer
 * DATA. */
dogbox_status cad_dxf_write_sheet(const char *path, const geartooth_outline *o, double tol,
                                  const char *const *lines, size_t n_lines, cad_fit_stats *st,
                                  dogbox_error *err);

/* SVG drawing of the pair in mesh: gear 1 at the origin, gear 2 at the
 * centre distance, turned so that the teeth engage on the line of centres;
 * operating pitch circles dashed. */
dogbox_status cad_svg_pair(const char *path, const geartooth_pair *pair,
                           const geartooth_outline *o1, const geartooth_outline *o2,
                           dogbox_error *err);

typedef struct {
  size_t vertices, triangles;
  double volume; /* of the written mesh (divergence theorem over its closed shells), m³ */
} cad_mesh_stats;

/* The gear body (TEETH minus BORE and POCKETS) extruded to width (no dogs), as a
 * closed triangle mesh through assimp's exporter; format is an assimp
 * export id ("stl", "stlb", "obj", "ply", "3mf", ...). The outline is
 * sampled within tol; the caps are triangulated by CGAL (fea_mesh2d). */
dogbox_status cad_mesh_write(const char *path, const char *format, const geartooth_outline *o,
                             double width, double tol, cad_mesh_stats *st, dogbox_error *err);
/* The same with the dogs (layer DOGS) standing dog_height proud of the face
 * z = width, each a closed solid on it (0: no dogs, as cad_mesh_write).
 * backcut (rad, the hook angle; 0: prisms): every dog's and pocket's marked
 * drive flank (geartooth_contour.drive) is undercut by it, a plane leaning
 * over by the angle from the face z = width: a dog wider at its tip by
 * dog_height·tan, a pocket wider at z = 0 than at its mouth by width·tan
 * (geartooth_feature_section), the corners following; the walls between
 * the two sections are ruled. */
dogbox_status cad_mesh_write_dogs(const char *path, const char *format, const geartooth_outline *o,
                                  double width, double dog_height, double backcut, double tol,
                                  cad_mesh_stats *st, dogbox_error *err);
/* A body with dogs on the faces in faces (bit 1: z = width, bit 2: z = 0):
 * a dog ring (geartooth_ring_outline_make), which carries dogs towards each
 * gear it engages, or a sliding gear that engages gears on both sides
 * (geartooth_outline.dog_faces 3). Its body 0..width and the dogs standing
 * dog_height proud of those faces, back-cut as above from each face. */
dogbox_status cad_mesh_write_dog_faces(const char *path, const char *format, const geartooth_outline *o,
                                       double width, double dog_height, int faces, double backcut,
                                       double tol, cad_mesh_stats *st, dogbox_error *err);

/* VTK XML unstructured grid (.vtu, ASCII) of a tetrahedral mesh with the
 * displacement, the stress tensor and von Mises and largest principal
 * stress at the nodes, for ParaView, in mm and MPa as every other exchange
 * file of dogbox (the CalculiX deck, DXF, STL): said in a comment at the top,
 * in a `units` field and in each array's name (coordinates_mm,
 * displacement_mm, von_mises_MPa, max_principal_MPa, stress_MPa). r may be
 * NULL (mesh only).
 * Hand-written: Debian has no C VTK writer library. */
dogbox_status cad_vtu_write(const char *path, const fea_mesh3d *m, const fea_result *r,
                            dogbox_error *err);

/* The same model as a CalculiX deck (.inp): nodes, C3D4/C3D10 elements,
 * the material, the fixed degrees of freedom and the nodal forces, one
 * static step printing U at the nodes and S at the integration points to
 * the .dat file. The deck is in mm, N and MPa, numbers with 12 significant
 * digits (CalculiX truncates a field after 20 characters). */
dogbox_status cad_ccx_write(const char *path, const fea_mesh3d *m, const fea_material *mat,
                            const fea_loads *ld, dogbox_error *err);

/* ------------------------------------------------------------ shift drum */

/* The drum of thesis §7.2 as a B-rep solid (OpenCASCADE, opaque): the
 * cylinder less each groove swept along its exact Bézier curve (the drum's
 * axis is z, its left face at z = 0, detent N of every groove at angle 0,
 * the drum turning towards +φ through the sequence). Fails with a message if
 * the sweep or the cut fails or the result is not one valid solid. */
typedef struct cad_drum cad_drum;
dogbox_status cad_drum_build(const shiftdrum_design *d, cad_drum **out, dogbox_error *err);
void cad_drum_free(cad_drum **d); /* accepts NULL and *d == NULL */
double cad_drum_volume(const cad_drum *d); /* m³, by BRepGProp */

/* STEP AP214, mm, one manifold solid. */
dogbox_status cad_drum_write_step(const cad_drum *d, const char *path, dogbox_error *err);

/* A triangle mesh (m; counter-clockwise seen from outside). */
typedef struct {
  double *xyz;
  size_t n_vertices;
  unsigned *tri;
  size_t n_triangles;
} cad_trimesh;
void cad_trimesh_free(cad_trimesh *m);

/* BRepMesh triangulation of the solid within deflection (m), the faces'
 * common edge nodes welded: a closed mesh. */
dogbox_status cad_drum_triangulate(const cad_drum *d, double deflection, cad_trimesh *out,
                                   dogbox_error *err);

/* Volume enclosed by a closed mesh (divergence theorem), m³. */
double cad_trimesh_volume(const cad_trimesh *m);

/* The mesh through assimp's exporter (format as cad_mesh_write), in mm. */
dogbox_status cad_trimesh_write(const char *path, const char *format, const cad_trimesh *m,
                                cad_mesh_stats *st, dogbox_error *err);

/* What a STEP file holds, read back with STEPControl_Reader: solids, shells
 * and faces, BRepCheck_Analyzer's verdict and the volume (m³). */
typedef struct {
  int solids, shells, faces, valid;
  double volume;
} cad_step_info;
dogbox_status cad_step_read_info(const char *path, cad_step_info *info, dogbox_error *err);

/* A gear body or a dog ring (an outline of geartooth) as one B-rep solid in
 * STEP AP214, mm: the outline's exact lines and arcs, and each tooth curve
 * (flank, fillet) as one B-spline within tol / 2 of it, extruded
 * to width, the dogs (layer DOGS) dog_height proud of the face z = width
 * (bit 1 of dog_faces; a gear: 1) and of z = 0 (bit 2: a ring's other face, or a
 * sliding gear's that engages gears on both sides: geartooth_outline.dog_faces), fused;
 * the drive flanks back-cut by backcut as cad_mesh_write_dogs has them (the
 * ruled faces between the two sections). Fails unless the
 * result is one solid that BRepCheck_Analyzer accepts; made: its solids,
 * faces, validity and volume (m³) before writing. product names it in the
 * file. */
dogbox_status cad_body_step(const char *path, const char *product, const geartooth_outline *o,
                            double width, double dog_height, int dog_faces, double backcut,
                            double tol, cad_step_info *made, dogbox_error *err);

/* The flat development of every groove (thesis eq. 210: x against the
 * projected length φ·D/2) as one DXF R2000 SPLINE per groove, degree 3 with
 * the exact Bézier control points (knots of multiplicity 3 at the joints),
 * ready for a CAD "wrap" feature; the detent lines and the outline of the
 * developed drum surface; and the 3D groove centre curves wrapped on the
 * drum (3D polylines within tol of the exact curve, drum axis z). mm. */
dogbox_status cad_drum_dxf_write(const char *path, const shiftdrum_design *d, double tol,
                                 dogbox_error *err);

/* The control points as CSV: fork, gears, segment, point, u_mm, angle_deg, x_mm. */
dogbox_status cad_drum_csv_write(const char *path, const shiftdrum_design *d, dogbox_error *err);

DOGBOX_END_DECLS
#endif
