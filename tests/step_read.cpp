// step_read.cpp — an independent reader of a STEP file for the tests: it
// links OpenCASCADE only (not libdogbox: not cad_out's own reader, so a
// wrong writer cannot hide behind a matching reader of the same code) and
// prints one JSON line: the solids, shells and faces the file holds,
// BRepCheck_Analyzer's verdict, the volume (BRepGProp) in mm³ and the
// bounding box in mm, and the file's name. No Python binding of OpenCASCADE is
// packaged for Debian 12, so this small C++ program is the test's reader.
// usage: step_read FILE.step...   (one line per file; exit 1 if one cannot be read)
// SPDX-License-Identifier: GPL-3.0-or-later
#include <BRepBndLib.hxx>
#include <BRepCheck_Analyzer.hxx>
#include <BRepGProp.hxx>
#include <Bnd_Box.hxx>
#include <GProp_GProps.hxx>
#include <IFSelect_ReturnStatus.hxx>
#include <Message.hxx>
#include <Message_Messenger.hxx>
#include <Message_Printer.hxx>
#include <STEPControl_Reader.hxx>
#include <TopExp_Explorer.hxx>
#include <TopoDS_Shape.hxx>

#include <cstdio>
#include <string>

static int count(const TopoDS_Shape &s, TopAbs_ShapeEnum t) {
  int n = 0;
  for (TopExp_Explorer e(s, t); e.More(); e.Next()) ++n;
  return n;
}

// one file: its JSON line, or 1 if it cannot be read
static int read_one(const char *path) {
  STEPControl_Reader r;
  if (r.ReadFile(path) != IFSelect_RetDone) {
    std::fprintf(stderr, "step_read: cannot read %s\n", path);
    return 1;
  }
  r.TransferRoots();
  TopoDS_Shape s = r.OneShape();
  if (s.IsNull()) {
    std::fprintf(stderr, "step_read: %s holds no shape\n", path);
    return 1;
  }
  GProp_GProps g;
  BRepGProp::VolumeProperties(s, g); // Gauss: exact enough on planes, cylinders and extrusions
  Bnd_Box box;
  BRepBndLib::Add(s, box);
  double x0, y0, z0, x1, y1, z1;
  box.Get(x0, y0, z0, x1, y1, z1);
  std::string file;
  for (const char *c = path; *c; ++c) { // a JSON string
    if (*c == '"' || *c == '\\') file += '\\';
    file += *c;
  }
  std::printf("{\"file\": \"%s\", \"solids\": %d, \"shells\": %d, \"faces\": %d, \"valid\": %s, "
              "\"volume_mm3\": %.6f, \"box_mm\": [%.6f, %.6f, %.6f, %.6f, %.6f, %.6f]}\n",
              file.c_str(), count(s, TopAbs_SOLID), count(s, TopAbs_SHELL), count(s, TopAbs_FACE),
              BRepCheck_Analyzer(s).IsValid() ? "true" : "false", g.Mass(), x0, y0, z0, x1, y1, z1);
  return 0;
}

int main(int argc, char **argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: step_read FILE.step...\n");
    return 2;
  }
  const Handle(Message_Messenger) &m = Message::DefaultMessenger();
  if (!m.IsNull()) m->RemovePrinters(STANDARD_TYPE(Message_Printer));
  int bad = 0;
  for (int k = 1; k < argc; ++k) bad |= read_one(argv[k]);
  return bad;
}
