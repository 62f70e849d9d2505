// occt_util.hxx — what the OpenCASCADE files of cad_out share: messages,
// silencing OpenCASCADE's stdout, counting sub-shapes and writing one solid
// as STEP AP214 in mm, whole or not at all. C++ inside cad_out only.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef DOGBOX_CAD_OCCT_UTIL_HXX
#define DOGBOX_CAD_OCCT_UTIL_HXX

#include <BRepCheck_Analyzer.hxx>
#include <BRepGProp.hxx>
#include <BRep_Tool.hxx>
#include <Geom_CylindricalSurface.hxx>
#include <Geom_Plane.hxx>
#include <Geom_RectangularTrimmedSurface.hxx>
#include <Geom_SurfaceOfLinearExtrusion.hxx>
#include <TopoDS.hxx>
#include <GProp_GProps.hxx>
#include <IFSelect_ReturnStatus.hxx>
#include <Interface_Static.hxx>
#include <Message.hxx>
#include <Message_Messenger.hxx>
#include <Message_Printer.hxx>
#include <STEPControl_Writer.hxx>
#include <StepBasic_Product.hxx>
#include <StepData_StepModel.hxx>
#include <TCollection_HAsciiString.hxx>
#include <TopExp_Explorer.hxx>
#include <TopoDS_Shape.hxx>

#include <cstdio>
#include <cstring>
#include <mutex>
#include <string>
#include <unistd.h>

#include "cad_out.h"

namespace cad_occt {

constexpr double MM = 1e3;

// dogbox_fail for the messages built as std::string here
inline dogbox_status fail(dogbox_error *err, dogbox_status st, const std::string &what) {
  return dogbox_fail(err, st, "%s", what.c_str());
}

// OpenCASCADE prints progress and warnings to stdout through its default
// messenger; the CLI's stdout carries JSON, so it is silenced once per call.
// Solids may be built on several threads at once (io/write.c's gear solids):
// the messenger is process-wide, so its printers are removed under a lock.
inline void quiet() {
  static std::mutex lock;
  std::lock_guard<std::mutex> hold(lock);
  const Handle(Message_Messenger) &m = Message::DefaultMessenger();
  if (!m.IsNull()) m->RemovePrinters(STANDARD_TYPE(Message_Printer));
}

inline int count(const TopoDS_Shape &s, TopAbs_ShapeEnum t) {
  int n = 0;
  for (TopExp_Explorer e(s, t); e.More(); e.Next()) ++n;
  return n;
}

// 1 if every face of s is a plane, a cylinder or a curve extruded along a
// line (a gear body's outline extruded): BRepGProp's fixed Gauss rule
// integrates those to ~1e-6 of the volume, where its adaptive rule misses
// the B-spline flanks' volume by up to 2e-3 (a 14-tooth gear: Gauss 8217.48,
// adaptive 8218.70 and 8215.31 with the spans, the 1 µm STL 8217.47 mm³)
inline bool extruded_only(const TopoDS_Shape &s) {
  for (TopExp_Explorer e(s, TopAbs_FACE); e.More(); e.Next()) {
    Handle(Geom_Surface) g = BRep_Tool::Surface(TopoDS::Face(e.Current()));
    if (g.IsNull()) return false;
    if (g->IsKind(STANDARD_TYPE(Geom_RectangularTrimmedSurface)))
      g = Handle(Geom_RectangularTrimmedSurface)::DownCast(g)->BasisSurface();
    if (!g->IsKind(STANDARD_TYPE(Geom_Plane)) && !g->IsKind(STANDARD_TYPE(Geom_CylindricalSurface)) &&
        !g->IsKind(STANDARD_TYPE(Geom_SurfaceOfLinearExtrusion)))
      return false;
  }
  return true;
}

// what a shape holds: solids, shells, faces, BRepCheck_Analyzer's verdict
// and its volume (BRepGProp, m³): adaptive to 1e-7 (the drum's swept
// groove walls need it) or by BRepGProp's fixed Gauss rule, exact enough on
// the planes and cylinders of an extruded outline and far cheaper
inline void shape_info(const TopoDS_Shape &s, bool adaptive, cad_step_info *info) {
  info->solids = count(s, TopAbs_SOLID);
  info->shells = count(s, TopAbs_SHELL);
  info->faces = count(s, TopAbs_FACE);
  info->valid = BRepCheck_Analyzer(s).IsValid() ? 1 : 0;
  GProp_GProps g;
  if (adaptive) BRepGProp::VolumeProperties(s, g, 1e-7);
  else BRepGProp::VolumeProperties(s, g);
  info->volume = g.Mass() * 1e-9;
}

// the STEP file ends with END-ISO-10303-21; (and a line break)
inline bool step_whole(const char *p) {
  FILE *f = std::fopen(p, "rb");
  if (!f) return false;
  char tail[64] = {0};
  bool ok = std::fseek(f, -(long)(sizeof tail - 1), SEEK_END) == 0 &&
            std::fread(tail, 1, sizeof tail - 1, f) == sizeof tail - 1;
  std::fclose(f);
  return ok && std::strstr(tail, "END-ISO-10303-21;") != nullptr;
}

// STEP AP214, mm, the shape as one manifold solid, to path.tmp and renamed.
// The writer takes its schema, unit and product name from Interface_Static,
// process-wide settings: one writer at a time, so that solids built side by
// side (io/write.c) each get their own (the geometry before runs unlocked).
// pcurves 0: without the edges' 2D curves on their faces
// (write.surfacecurve.mode 0): a reader rebuilds them from the 3D curves,
// and a gear's B-spline flanks would otherwise be written three times each.
inline dogbox_status write_step(const TopoDS_Shape &shape, const char *path, const char *product,
                                dogbox_error *err, bool pcurves = true) {
  static std::mutex lock;
  std::lock_guard<std::mutex> hold(lock);
  std::string tmp = std::string(path) + ".tmp";
  try {
    quiet();
    STEPControl_Writer w;
    Interface_Static::SetCVal("write.step.schema", "AP214IS");
    Interface_Static::SetCVal("write.step.unit", "MM");
    Interface_Static::SetCVal("write.step.product.name", product);
    Interface_Static::SetIVal("write.surfacecurve.mode", pcurves ? 1 : 0);
    if (w.Transfer(shape, STEPControl_ManifoldSolidBrep) != IFSelect_RetDone)
      return fail(err, DOGBOX_IO, std::string("cannot convert ") + product + " to STEP for " + path);
    /* OpenCASCADE appends a process-wide transfer counter to the product's
     * id and name ("dogbox gear 2-1 7"), in the order the lock is taken, so
     * the same design gave different files from run to run: name it as asked */
    Handle(TCollection_HAsciiString) name = new TCollection_HAsciiString(product);
    const Handle(StepData_StepModel) &model = w.Model();
    for (Standard_Integer i = 1; i <= model->NbEntities(); ++i) {
      Handle(StepBasic_Product) p = Handle(StepBasic_Product)::DownCast(model->Value(i));
      if (p.IsNull()) continue;
      p->SetId(name);
      p->SetName(name);
    }
    if (w.Write(tmp.c_str()) != IFSelect_RetDone) {
      unlink(tmp.c_str());
      return fail(err, DOGBOX_IO, std::string("cannot write ") + path);
    }
    /* OpenCASCADE does not see a short write: a whole file ends with the
     * exchange structure's last line (ISO 10303-21 clause 5) */
    if (!step_whole(tmp.c_str()) || dogbox_file_sync(tmp.c_str(), NULL) != DOGBOX_OK) {
      unlink(tmp.c_str());
      return fail(err, DOGBOX_IO, std::string("cannot write ") + path + " (the file was cut short)");
    }
    if (std::rename(tmp.c_str(), path) != 0) {
      unlink(tmp.c_str());
      return fail(err, DOGBOX_IO, std::string("cannot write ") + path);
    }
    return DOGBOX_OK;
  } catch (...) {
    unlink(tmp.c_str());
    return fail(err, DOGBOX_IO, std::string("OpenCASCADE failed writing ") + path);
  }
}

}  // namespace cad_occt

#endif
