#pragma once
// One OpenCASCADE face as a CADInspect Face: exact NURBS, primitive, trimming loops, area, box.

#include <string>
#include <vector>

#include "cad/cad_model.h"
#include "cad/occt_uv_map.h"

class TopoDS_Face;  // OpenCASCADE; the header stays out of ours

namespace cadinspect {

// Converts one face (with its orientation as met in the shape) into *out: type, exact NURBS
// (analytic surfaces trimmed to the face's UV bounds and converted exactly; B-splines copied
// and made non-periodic), primitive, reversed flag, UV domain and trimming loops in NURBS
// parameters (outer loop first; each loop an implicitly closed polyline, sampled so that its
// 3D chord error is below trim_chord_mm) and area (exact, BRepGProp). id, source_id, name
// and bbox are left to the caller. Thread-safe for distinct faces. Never throws. A surface
// that cannot be represented exactly (within 1e-4 mm by approximation) leaves out->surface
// empty and sets out->unsupported_reason; degenerate faces (zero area) keep their
// surface but get an unsupported_reason too. Problems short of that are appended to warnings
// (without a face label: the caller prefixes it).
// uv_map receives the map from OpenCASCADE parameters to the NURBS parameters.
void ConvertFace(const TopoDS_Face& face, double trim_chord_mm, Face* out, UvMap* uv_map,
                 std::vector<std::string>* warnings);

}  // namespace cadinspect
