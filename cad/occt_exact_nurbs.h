#pragma once
// The exact NURBS form of a face's OpenCASCADE surface over the face's parameter range, with the
// map from the face's parameters to the NURBS's, or why there is none.

#include <string>

#include "cad/nurbs_surface.h"
#include "cad/occt_uv_map.h"

class Geom_Surface;  // OpenCASCADE; the headers stay out of ours
namespace opencascade {
template <class T>
class handle;
}

namespace cadinspect {

// A conversion counts as exact when it reproduces OpenCASCADE's surface to this, mm: the closed
// forms leave rounding (~1e-12 of a part's size), and a measured distance is asked to agree to
// 1e-6 mm.
inline constexpr double kExactConversionMm = 1e-7;

// The surface a face's Geom surface stands for, evaluating alike: rectangular trims removed (a
// face is bounded by its own pcurves), so are the trims of a revolved or extruded curve, and an
// offset of a plane, cylinder, cone, sphere or torus replaced by the equivalent surface
// OpenCASCADE computes for it.
opencascade::handle<Geom_Surface> CanonicalSurface(const opencascade::handle<Geom_Surface>& surface);

// The exact NURBS of surface over the face's range [u1, u2] x [v1, v2] into *nurbs and the map
// from the face's parameters to the NURBS's into *map. B-spline faces are copied (periodic ones
// cut to the range, pcurves reaching past the knots met by continuing the end spans); elementary
// surfaces, Bezier surfaces and revolutions / extrusions of lines, conics, Bezier and B-spline
// curves are converted by GeomConvert and checked against surface. False with *why (a sentence
// fragment: "an offset of a Geom_BSplineSurface has no exact NURBS form") when there is none
// that reproduces surface to kExactConversionMm; nothing is thrown.
bool ToExactNurbs(const opencascade::handle<Geom_Surface>& surface, double u1, double u2, double v1,
                  double v2, NurbsSurface* nurbs, UvMap* map, std::string* why);

}  // namespace cadinspect
