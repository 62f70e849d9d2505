// drum_occt.cpp — the shift drum as a true B-rep solid through OpenCASCADE
// (design.md: assimp's STEP is a triangle soup; a CAD user needs a solid to
// edit). The only C++ file of cad_out; everything is behind the extern "C"
// API of cad_out.h and no C++ exception crosses it (each entry point catches
// everything and turns it into a message).
//
// Construction. The cylinder of the drum, less one swept tool per groove. A
// groove's centre curve is exact in the parameter plane of the cylindrical
// surface (U = φ, V = z): eq. (210) maps the developed plane (u, x) to it by
// U = u / (D/2), V = x, an affine map, so every Bézier segment of shiftdrum
// stays a Bézier there. The segments are joined into one C1 B-spline pcurve,
// put on the surface as an edge (its 3D curve approximated to 0.1 µm by
// BRepLib), and a rectangle (follower diameter × groove depth, reaching
// 1 mm outside the drum) is swept along it with the cylinder as the spine
// support, so the rectangle's depth stays radial: the groove walls are the
// offset of the curve by the follower radius on the surface, as §7.2 says
// ("the resulting surface is then being offset evenly to both directions").
// Lengths are mm inside OpenCASCADE (the STEP unit), m at the API.
//
// This file and body_occt.cpp are built into the module dogbox-occt.so,
// which cad_out loads (occt_module.c) only when a drum or a STEP solid is
// built or a STEP file read: the OpenCASCADE libraries are 3/4 of the
// dynamic loader's work at the start of every process (145 M of 194 M
// instructions), and most commands never touch them. The module exports one
// symbol, dogbox_occt_module.
// SPDX-License-Identifier: GPL-3.0-or-later
#include <BRepAlgoAPI_Cut.hxx>
#include <BRepBuilderAPI_MakeEdge.hxx>
#include <BRepBuilderAPI_MakeFace.hxx>
#include <BRepBuilderAPI_MakePolygon.hxx>
#include <BRepBuilderAPI_MakeWire.hxx>
#include <BRepCheck_Analyzer.hxx>
#include <BRepGProp.hxx>
#include <BRepLib.hxx>
#include <BRepMesh_IncrementalMesh.hxx>
#include <BRepOffsetAPI_MakePipeShell.hxx>
#include <BRepPrimAPI_MakeCylinder.hxx>
#include <BRep_Tool.hxx>
#include <GProp_GProps.hxx>
#include <Geom2dConvert_CompCurveToBSplineCurve.hxx>
#include <Geom2d_BSplineCurve.hxx>
#include <Geom2d_BezierCurve.hxx>
#include <Geom_CylindricalSurface.hxx>
#include <IFSelect_ReturnStatus.hxx>
#include <Interface_Static.hxx>
#include <Message.hxx>
#include <Message_Messenger.hxx>
#include <Poly_Triangulation.hxx>
#include <STEPControl_Reader.hxx>
#include <STEPControl_Writer.hxx>
#include <Standard_Failure.hxx>
#include <TColgp_Array1OfPnt2d.hxx>
#include <TopExp_Explorer.hxx>
#include <TopoDS.hxx>
#include <TopoDS_Face.hxx>
#include <TopoDS_Solid.hxx>
#include <gp_Ax3.hxx>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <exception>
#include <unordered_map>
#include <string>
#include <vector>
#include <unistd.h>

#include "cad_out.h"
#include "occt_module.h"
#include "occt_util.hxx"

using namespace cad_occt;

struct cad_drum {
  TopoDS_Shape shape;
};

namespace {

TopoDS_Shape groove_tool(const shiftdrum_design *d, int f, const Handle(Geom_CylindricalSurface) &surf,
                         const TopoDS_Face &support) {
  const shiftdrum_fork *fk = &d->fork[f];
  double R = 0.5 * d->p.drum_diameter * MM, w = d->p.follower_diameter * MM;
  double depth = d->p.groove_depth * MM;
  Geom2dConvert_CompCurveToBSplineCurve join;
  for (int s = 0; s < fk->n_seg; ++s) {
    TColgp_Array1OfPnt2d poles(1, 4);
    for (int i = 0; i < 4; ++i)
      poles.SetValue(i + 1, gp_Pnt2d(fk->seg[s].p[i][0] * MM / R, fk->seg[s].p[i][1] * MM));
    Handle(Geom2d_BezierCurve) b = new Geom2d_BezierCurve(poles);
    if (!join.Add(b, 1e-9, Standard_True))
      throw Standard_Failure("the groove segments do not join");
  }
  Handle(Geom2d_BSplineCurve) pc = join.BSplineCurve();
  BRepBuilderAPI_MakeEdge me(pc, surf, pc->FirstParameter(), pc->LastParameter());
  if (!me.IsDone()) throw Standard_Failure("cannot put the groove curve on the drum surface");
  TopoDS_Edge edge = me.Edge();
  BRepLib::BuildCurves3d(edge, 1e-4, GeomAbs_C2, 14, 400);
  TopoDS_Wire spine = BRepBuilderAPI_MakeWire(edge).Wire();

  // the profile at the start, where the groove runs round the drum (a dwell)
  double U0 = fk->seg[0].p[0][0] * MM / R, V0 = fk->seg[0].p[0][1] * MM;
  gp_Dir rad(std::cos(U0), std::sin(U0), 0), ax(0, 0, 1);
  auto at = [&](double a, double r) {
    return gp_Pnt((R + r) * rad.X(), (R + r) * rad.Y(), V0 + a);
  };
  BRepBuilderAPI_MakePolygon poly(at(-0.5 * w, -depth), at(0.5 * w, -depth), at(0.5 * w, 1.0),
                                  at(-0.5 * w, 1.0), Standard_True);
  TopoDS_Wire profile = poly.Wire();

  BRepOffsetAPI_MakePipeShell pipe(spine);
  if (!pipe.SetMode(support)) pipe.SetMode(gp_Dir(0, 0, 1));
  pipe.Add(profile, Standard_False, Standard_False);
  pipe.Build();
  if (!pipe.IsDone()) throw Standard_Failure("the groove sweep failed");
  if (!pipe.MakeSolid()) throw Standard_Failure("the groove sweep does not close into a solid");
  (void)ax;
  return pipe.Shape();
}

// cad_trimesh_free's work (mesh.c is not in this module)
void trimesh_release(cad_trimesh *m) {
  std::free(m->xyz);
  std::free(m->tri);
  std::memset(m, 0, sizeof *m);
}

}  // namespace

static dogbox_status occt_drum_build(const shiftdrum_design *d, cad_drum **out,
                                        dogbox_error *err) {
  *out = nullptr;
  try {
    quiet();
    double R = 0.5 * d->p.drum_diameter * MM, L = d->length * MM;
    TopoDS_Shape drum = BRepPrimAPI_MakeCylinder(gp_Ax2(gp_Pnt(0, 0, 0), gp_Dir(0, 0, 1)), R, L).Shape();
    Handle(Geom_CylindricalSurface) surf = new Geom_CylindricalSurface(gp_Ax3(gp::XOY()), R);
    double U0 = d->u_start * MM / R - 0.1, U1 = d->u_end * MM / R + 0.1;
    TopoDS_Face support = BRepBuilderAPI_MakeFace(surf, U0, U1, -1.0, L + 1.0, 1e-7).Face();
    for (int f = 0; f < d->n_forks; ++f) {
      TopoDS_Shape tool = groove_tool(d, f, surf, support);
      BRepAlgoAPI_Cut cut(drum, tool);
      if (!cut.IsDone())
        return fail(err, DOGBOX_NUMERICAL,
                    "drum: cutting groove " + std::to_string(f + 1) + " failed");
      drum = cut.Shape();
    }
    int solids = count(drum, TopAbs_SOLID);
    if (solids != 1)
      return fail(err, DOGBOX_NUMERICAL,
                  "drum: the cut drum has " + std::to_string(solids) + " solids (expected one)");
    BRepCheck_Analyzer check(drum);
    if (!check.IsValid())
      return fail(err, DOGBOX_NUMERICAL, "drum: OpenCASCADE finds the drum solid invalid");
    *out = new cad_drum{drum};
    return DOGBOX_OK;
  } catch (const Standard_Failure &e) {
    return fail(err, DOGBOX_NUMERICAL,
                std::string("drum: OpenCASCADE: ") +
                    (e.GetMessageString() ? e.GetMessageString() : "failure"));
  } catch (const std::exception &e) {
    return fail(err, DOGBOX_NUMERICAL, std::string("drum: ") + e.what());
  } catch (...) {
    return fail(err, DOGBOX_NUMERICAL, "drum: unknown OpenCASCADE error");
  }
}

static void occt_drum_free(cad_drum **d) {
  if (!d) return;
  delete *d;
  *d = nullptr;
}

static double occt_drum_volume(const cad_drum *d) {
  try {
    GProp_GProps g;
    // adaptive Gauss integration to 1e-7 per face: the default fixed rule is
    // 0.5 % off on the steep swept groove walls
    BRepGProp::VolumeProperties(d->shape, g, 1e-7);
    return g.Mass() * 1e-9;
  } catch (...) {
    return NAN;
  }
}

static dogbox_status occt_drum_write_step(const cad_drum *d, const char *path,
                                             dogbox_error *err) {
  return write_step(d->shape, path, "dogbox shift drum", err);
}

static dogbox_status occt_drum_triangulate(const cad_drum *d, double deflection,
                                              cad_trimesh *out, dogbox_error *err) {
  std::memset(out, 0, sizeof *out);
  try {
    quiet();
    TopoDS_Shape s = d->shape;
    BRepMesh_IncrementalMesh mesher(s, deflection * MM, Standard_False, 0.2, Standard_False);
    if (!mesher.IsDone())
      return fail(err, DOGBOX_NUMERICAL, "drum: BRepMesh could not triangulate the solid");
    // Faces share the discretisation of their common edges, but each face
    // evaluates those nodes through its own surface, so the copies differ by
    // up to the edge tolerance (0.1 µm here): nodes closer than 1 µm, far
    // below the mesh's edge lengths, are welded into one (a grid of 1 µm
    // cells, the 27 around a node searched).
    const double weld = 1e-3; // mm
    std::unordered_map<long long, std::vector<unsigned>> grid;
    auto key = [](long long i, long long j, long long k) {
      return (i & 0x1FFFFF) | (j & 0x1FFFFF) << 21 | (k & 0x1FFFFF) << 42;
    };
    std::vector<double> xyz;
    std::vector<unsigned> tri;
    for (TopExp_Explorer e(s, TopAbs_FACE); e.More(); e.Next()) {
      const TopoDS_Face &face = TopoDS::Face(e.Current());
      TopLoc_Location loc;
      Handle(Poly_Triangulation) t = BRep_Tool::Triangulation(face, loc);
      if (t.IsNull()) return fail(err, DOGBOX_NUMERICAL, "drum: a face has no triangulation");
      std::vector<unsigned> map(t->NbNodes() + 1);
      for (int i = 1; i <= t->NbNodes(); ++i) {
        gp_Pnt p = t->Node(i).Transformed(loc.Transformation());
        long long ci = (long long)std::floor(p.X() / weld), cj = (long long)std::floor(p.Y() / weld),
                  ck = (long long)std::floor(p.Z() / weld);
        long found = -1;
        for (int a = -1; a <= 1 && found < 0; ++a)
          for (int b = -1; b <= 1 && found < 0; ++b)
            for (int c = -1; c <= 1 && found < 0; ++c) {
              auto it = grid.find(key(ci + a, cj + b, ck + c));
              if (it == grid.end()) continue;
              for (unsigned v : it->second) {
                double dx = xyz[3 * v] * MM - p.X(), dy = xyz[3 * v + 1] * MM - p.Y(),
                       dz = xyz[3 * v + 2] * MM - p.Z();
                if (dx * dx + dy * dy + dz * dz < weld * weld) {
                  found = v;
                  break;
                }
              }
            }
        if (found < 0) {
          found = (long)(xyz.size() / 3);
          xyz.insert(xyz.end(), {p.X() / MM, p.Y() / MM, p.Z() / MM});
          grid[key(ci, cj, ck)].push_back((unsigned)found);
        }
        map[i] = (unsigned)found;
      }
      bool rev = face.Orientation() == TopAbs_REVERSED;
      for (int i = 1; i <= t->NbTriangles(); ++i) {
        int a, b, c;
        t->Triangle(i).Get(a, b, c);
        if (rev) std::swap(b, c);
        if (map[a] == map[b] || map[b] == map[c] || map[a] == map[c]) continue; // degenerate
        tri.insert(tri.end(), {map[a], map[b], map[c]});
      }
    }
    out->xyz = static_cast<double *>(std::malloc(xyz.size() * sizeof(double)));
    out->tri = static_cast<unsigned *>(std::malloc(tri.size() * sizeof(unsigned)));
    if (!out->xyz || !out->tri) {
      trimesh_release(out);
      return fail(err, DOGBOX_NO_MEMORY, "drum: out of memory");
    }
    std::memcpy(out->xyz, xyz.data(), xyz.size() * sizeof(double));
    std::memcpy(out->tri, tri.data(), tri.size() * sizeof(unsigned));
    out->n_vertices = xyz.size() / 3, out->n_triangles = tri.size() / 3;
    return DOGBOX_OK;
  } catch (...) {
    trimesh_release(out);
    return fail(err, DOGBOX_NUMERICAL, "drum: OpenCASCADE failed triangulating the solid");
  }
}

static dogbox_status occt_step_read_info(const char *path, cad_step_info *info,
                                            dogbox_error *err) {
  std::memset(info, 0, sizeof *info);
  try {
    quiet();
    STEPControl_Reader r;
    if (r.ReadFile(path) != IFSelect_RetDone)
      return fail(err, DOGBOX_IO, std::string("cannot read STEP file ") + path);
    r.TransferRoots();
    TopoDS_Shape s = r.OneShape();
    if (s.IsNull())
      return fail(err, DOGBOX_IO, std::string("STEP file ") + path + " holds no shape");
    shape_info(s, !extruded_only(s), info); // a drum's swept grooves: adaptive
    return DOGBOX_OK;
  } catch (...) {
    return fail(err, DOGBOX_IO, std::string("OpenCASCADE failed reading ") + path);
  }
}

extern "C" __attribute__((visibility("default"))) const cad_occt_api *dogbox_occt_module(void) {
  static const cad_occt_api api = {CAD_OCCT_ABI,          sizeof(cad_occt_api), occt_drum_build,
                                   occt_drum_free,        occt_drum_volume,     occt_drum_write_step,
                                   occt_drum_triangulate, occt_step_read_info,  occt_body_step};
  return &api;
}
