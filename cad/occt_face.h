#pragma once
// One OpenCASCADE face as a CADInspect Face: exact NURBS, primitive, trimming loops, area, box.

#include <string>
#include <vector>

#include "cad/cad_model.h"
#include "cad/occt_uv_map.h"

class TopoDS_Face;  // OpenCASCADE; the header stays out of ours

namespace cadinspect {

// Converts one face (with its orientation as met in the shape) into *out: type, exact surface,
// primitive, reversed flag, UV domain and trimming loops in the surface's parameters (outer
// loop first; each loop an implicitly closed polyline, sampled so that its 3D chord error is
// below trim_chord_mm) and area (exact, BRepGProp). The exact surface is the face's NURBS
// (ToExactNurbs) where one reproduces OpenCASCADE's surface, else OpenCASCADE's surface itself
// (out->occt_surface, with a warning saying why); only a face OpenCASCADE cannot evaluate gets
// no surface and an unsupported_reason. Degenerate faces (zero area) keep their surface but get
// an unsupported_reason too. id, source_id, name and bbox are left to the caller. Thread-safe
// for distinct faces. Never throws. Warnings carry no face label (the caller prefixes it).
// uv_map receives the map from OpenCASCADE parameters to the NURBS parameters.
void ConvertFace(const TopoDS_Face& face, double trim_chord_mm, Face* out, UvMap* uv_map,
                 std::vector<std::string>* warnings);

}  // namespace cadinspect
