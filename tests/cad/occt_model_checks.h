#pragma once
// Checks of a CadModel read by OpenCASCADE against the shape it came from, shared by the reader
// tests: outward normals, tessellation vertices on the exact surfaces, and the whole check of a
// real model of ../shared/realdata.

#include <TopoDS_Shape.hxx>

#include <string>

#include "cad/cad_model.h"
#include "cad/occt_reader.h"

namespace cadinspect::testing {

// Every face's outward normal leaves the solid: p + e n is outside, p - e n inside, at the
// centroid of the face's largest triangle. e = 1 µm: far above the classifier's 1e-7 mm
// tolerance, far below any wall thickness of the parts. Faces outside the solids (AP242 files'
// free shells of supplemental geometry) bound nothing and are left out.
void ExpectNormalsPointOutOfTheSolid(const TopoDS_Shape& solid, const CadModel& model);

// Every interior tessellation vertex lies on its face's exact surface (NURBS or OpenCASCADE's)
// at its (u, v), to 1e-9 of size_mm. Interior nodes are evaluated on the OpenCASCADE surface
// (boundary nodes lie on the edge curves, off the surface by the file's edge tolerance, so they
// count only with exact_edges, for shapes built in memory), so only the reader's parameter map
// and conversion can move them: the closed-form maps are exact, leaving rounding (1e-12 of the
// size).
void ExpectVerticesOnExactSurface(const CadModel& model, double size_mm, bool exact_edges = false);

// A model of ../shared (path relative to it) with its known face count; solid: it bounds
// solids whose normals can be checked.
struct RealModel {
  const char* path;
  OcctFormat format;
  size_t faces;
  bool solid;
};

// Reads the model (skipping the test when ../shared lacks it): its face count, every face on
// our NURBS with a source id and an area, vertices on the surfaces, and, for solids, outward
// normals.
void CheckRealModel(const RealModel& m);

// The test name of a real model ("NistCtc02", ...).
std::string RealModelName(const RealModel& m);

}  // namespace cadinspect::testing
