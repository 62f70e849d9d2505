// body_occt.cpp — a gear body or a dog ring as a B-rep solid through
// OpenCASCADE, for a CAD user (cad_out.h: cad_body_step; built into the
// module dogbox-occt.so, occt_module.c). The outline comes as its exact
// edges (occt_module.c): lines and arcs as they are, and each tooth curve
// (involute flank, trochoid fillet) as one B-spline edge approximating the
// library's samples of the exact curve within half the tolerance
// (GeomAPI_PointsToBSpline). A gear's teeth share their four curves: each is
// approximated once and turned into place, so the teeth are identical and
// the file holds 6 edges a tooth, where the DXF's arc fit needs ~60.
// The face (the outer contour less the bore and pockets) is extruded to the
// width; a pocket with a back-cut is cut from it as the ruled solid between
// its section at the engaging face z = width and at z = 0. Each dog (layer
// DOGS) is a prism or, with a back-cut, the ruled solid between its root
// section and its tip section, on the face z = width and/or z = 0 (a ring);
// all are fused into one solid whose coplanar faces are then merged.
// Lengths are mm inside OpenCASCADE (the STEP unit), m at the API.
// SPDX-License-Identifier: GPL-3.0-or-later
#include <BRepAlgoAPI_Cut.hxx>
#include <BRepAlgoAPI_Fuse.hxx>
#include <BRepBuilderAPI_MakeEdge.hxx>
#include <BRepBuilderAPI_MakeFace.hxx>
#include <BRepBuilderAPI_MakeWire.hxx>
#include <BRepCheck_Analyzer.hxx>
#include <BRepGProp.hxx>
#include <BRepOffsetAPI_ThruSections.hxx>
#include <BRepPrimAPI_MakePrism.hxx>
#include <GC_MakeArcOfCircle.hxx>
#include <GC_MakeSegment.hxx>
#include <GProp_GProps.hxx>
#include <GeomAPI_PointsToBSpline.hxx>
#include <TColgp_Array1OfPnt.hxx>
#include <Geom_BSplineCurve.hxx>
#include <ShapeUpgrade_UnifySameDomain.hxx>
#include <Standard_Failure.hxx>
#include <TopTools_ListOfShape.hxx>
#include <TopoDS.hxx>
#include <TopoDS_Face.hxx>
#include <TopoDS_Wire.hxx>
#include <gp_Circ.hxx>
#include <gp_Pln.hxx>
#include <gp_Trsf.hxx>

#include <cmath>
#include <vector>

#include "occt_module.h"
#include "occt_util.hxx"

using namespace cad_occt;

namespace {

// A tooth curve as one B-spline in the plane z = 0 (mm): GeomAPI_PointsToBSpline
// through its first and last samples and within tol / 2 of every other one,
// C2, of the lowest degree from 3 to 8 that does it (a flank or fillet comes
// out as one or two spans of degree 5 to 7, 6 to 13 poles). Few spans matter:
// BRepGProp's Gauss rule integrates such a face to ~1e-6 of its volume, and
// to ~1e-4 the 16-span cubic that interpolating every 8th sample needs.
Handle(Geom_BSplineCurve) bspline(const cad_body_curve &cv, double tol) {
  if (cv.n < 2) throw Standard_Failure("a tooth curve with fewer than 2 samples");
  TColgp_Array1OfPnt pts(1, (int)cv.n);
  for (size_t i = 0; i < cv.n; ++i) pts.SetValue((int)i + 1, gp_Pnt(cv.xy[2 * i] * MM, cv.xy[2 * i + 1] * MM, 0));
  GeomAPI_PointsToBSpline ap(pts, 3, 8, GeomAbs_C2, 0.5 * tol * MM);
  if (!ap.IsDone()) throw Standard_Failure("a tooth curve cannot be approximated");
  Handle(Geom_BSplineCurve) c = ap.Curve();
  return c;
}

gp_Pnt at(const double p[2], double z) { return gp_Pnt(p[0] * MM, p[1] * MM, z); }

// The contour's edges as a closed wire at z (mm); curves[k] are the body's
// B-splines in the plane z = 0.
TopoDS_Wire contour_wire(const cad_body_edge *e, size_t n, double z,
                         const std::vector<Handle(Geom_BSplineCurve)> &curves) {
  BRepBuilderAPI_MakeWire mw;
  for (size_t i = 0; i < n; ++i) {
    const cad_body_edge &g = e[i];
    gp_Pnt p = at(g.p0, z), q = at(g.p1, z);
    Handle(Geom_Curve) c;
    if (g.kind == CAD_EDGE_LINE) {
      c = GC_MakeSegment(p, q).Value();
    } else if (g.kind == CAD_EDGE_ARC) {
      gp_Pnt o = at(g.c, z);
      gp_Circ circ(gp_Ax2(o, gp_Dir(0, 0, g.ccw ? 1 : -1)), o.Distance(p));
      c = GC_MakeArcOfCircle(circ, p, q, Standard_True).Value();
    } else {
      if (g.curve < 0 || (size_t)g.curve >= curves.size())
        throw Standard_Failure("an edge names a curve the body does not have");
      gp_Trsf t, up;
      t.SetRotation(gp_Ax1(gp_Pnt(0, 0, 0), gp_Dir(0, 0, 1)), g.rot);
      up.SetTranslation(gp_Vec(0, 0, z));
      c = Handle(Geom_Curve)::DownCast(curves[(size_t)g.curve]->Transformed(up * t));
    }
    BRepBuilderAPI_MakeEdge me(c);
    if (!me.IsDone()) throw Standard_Failure("an edge of the outline cannot be made");
    mw.Add(me.Edge());
    if (!mw.IsDone()) throw Standard_Failure("the outline's edges do not join");
  }
  return mw.Wire();
}

TopoDS_Shape prism(const TopoDS_Face &f, double h) {
  BRepPrimAPI_MakePrism mp(f, gp_Vec(0, 0, h));
  if (!mp.IsDone()) throw Standard_Failure("the extrusion failed");
  return mp.Shape();
}

// the ruled solid between two sections of one feature, edge by edge
TopoDS_Shape ruled(const TopoDS_Wire &a, const TopoDS_Wire &b) {
  BRepOffsetAPI_ThruSections ts(Standard_True, Standard_True, 1e-6);
  ts.AddWire(a);
  ts.AddWire(b);
  ts.CheckCompatibility(Standard_False); // the sections' edges correspond one to one
  ts.Build();
  if (!ts.IsDone()) throw Standard_Failure("the back-cut of a dog or pocket cannot be made");
  return ts.Shape();
}

// a dog standing on the face z = z0 towards z0 + h (h < 0: downwards)
TopoDS_Shape dog(const cad_body_contour &k, double z0, double h,
                 const std::vector<Handle(Geom_BSplineCurve)> &curves) {
  if (k.far) return ruled(contour_wire(k.e, k.n, z0, curves), contour_wire(k.far, k.n, z0 + h, curves));
  double lo = std::fmin(z0, z0 + h); // the face below, extruded upwards
  BRepBuilderAPI_MakeFace f(gp_Pln(gp_Pnt(0, 0, lo), gp_Dir(0, 0, 1)), contour_wire(k.e, k.n, lo, curves));
  return prism(f.Face(), std::fabs(h));
}

// the Boolean op of the body with the tools, all at once
TopoDS_Shape boolean(BRepAlgoAPI_BooleanOperation &op, const TopoDS_Shape &body,
                     const TopTools_ListOfShape &tools, const char *failed) {
  TopTools_ListOfShape args;
  args.Append(body);
  op.SetArguments(args);
  op.SetTools(tools);
  op.Build();
  if (!op.IsDone()) throw Standard_Failure(failed);
  return op.Shape();
}

}  // namespace

// cad_body_step's work, in the module's table (occt_module.h)
dogbox_status occt_body_step(const char *path, const char *product, const cad_body_contour *c,
                             size_t n, const cad_body_curve *cv, size_t n_curves, double tol,
                             double width, double dog_height, int dog_faces, cad_step_info *made,
                             dogbox_error *err) {
  std::memset(made, 0, sizeof *made);
  if (!(width > 0) || !(dog_height >= 0) || !(tol > 0))
    return dogbox_fail(err, DOGBOX_BAD_INPUT,
                       "STEP of %s: width %g mm, dog height %g mm, tolerance %g mm", product,
                       width * 1e3, dog_height * 1e3, tol * 1e3);
  try {
    quiet();
    const double W = width * MM, H = dog_height * MM;
    std::vector<Handle(Geom_BSplineCurve)> curves;
    for (size_t k = 0; k < n_curves; ++k) curves.push_back(bspline(cv[k], tol));
    // the body: the first contour that is not a hole bounds it, every hole
    // that is not a dog is cut from it (a pocket with a back-cut afterwards)
    const cad_body_contour *outer = nullptr;
    for (size_t k = 0; k < n && !outer; ++k)
      if (!c[k].hole && !c[k].dog) outer = &c[k];
    if (!outer) return fail(err, DOGBOX_BAD_INPUT, std::string(product) + ": no outer contour");
    BRepBuilderAPI_MakeFace mf(gp_Pln(gp_Pnt(0, 0, 0), gp_Dir(0, 0, 1)),
                               contour_wire(outer->e, outer->n, 0, curves));
    for (size_t k = 0; k < n; ++k)
      if (c[k].hole && !c[k].far) mf.Add(contour_wire(c[k].e, c[k].n, 0, curves)); // clockwise
    if (!mf.IsDone()) throw Standard_Failure("the face of the outline cannot be made");
    TopoDS_Shape body = prism(mf.Face(), W);
    TopTools_ListOfShape cuts;
    for (size_t k = 0; k < n; ++k)
      if (c[k].hole && c[k].far) // the engaging face z = W, undercut towards z = 0
        cuts.Append(ruled(contour_wire(c[k].e, c[k].n, W, curves),
                          contour_wire(c[k].far, c[k].n, 0, curves)));
    if (!cuts.IsEmpty()) {
      BRepAlgoAPI_Cut cut;
      body = boolean(cut, body, cuts, "cutting the pockets from the body failed");
    }
    TopTools_ListOfShape dogs;
    for (size_t k = 0; H > 0 && k < n; ++k) {
      if (!c[k].dog) continue;
      if (dog_faces & 1) dogs.Append(dog(c[k], W, H, curves));
      if (dog_faces & 2) dogs.Append(dog(c[k], 0, -H, curves));
    }
    TopoDS_Shape solid = body;
    if (!dogs.IsEmpty()) {
      BRepAlgoAPI_Fuse fuse;
      solid = boolean(fuse, body, dogs, "fusing the dogs to the body failed");
    }
    ShapeUpgrade_UnifySameDomain unify(solid, Standard_True, Standard_True, Standard_False);
    unify.Build();
    solid = unify.Shape();
    shape_info(solid, false, made);
    if (made->solids != 1 || !made->valid)
      return fail(err, DOGBOX_NUMERICAL,
                  std::string(product) + ": the solid is not one valid solid (" +
                      std::to_string(made->solids) + " solids, " +
                      (made->valid ? "valid" : "BRepCheck_Analyzer refuses it") + ")");
    return write_step(solid, path, product, err, false);
  } catch (const Standard_Failure &f) {
    return fail(err, DOGBOX_NUMERICAL,
                std::string(product) + ": OpenCASCADE: " + f.GetMessageString());
  } catch (...) {
    return fail(err, DOGBOX_NUMERICAL, std::string(product) + ": OpenCASCADE failed");
  }
}
