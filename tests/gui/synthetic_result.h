#pragma once
// A small inspection result with known deviations, for the viewer's tests: face 1 is a plane
// patch at z = 0 whose points lie in band, face 2 a patch at x = 30 whose points carry excess
// material; a few outliers and unlabelled points.

#include <string>

#include "cad/mesh.h"
#include "inspect/inspection_result.h"

namespace cadinspect::testing {

// Band of both faces: [-0.1, +0.1] mm. Face 1 deviations cycle over {-0.05, 0, +0.05} mm,
// face 2 deviations are +0.25 mm (above the band), grid x grid points each (40: the small
// result the counts in the tests refer to), spacing 0.5 mm.
InspectionResult MakeSyntheticResult(int grid = 40);
inline constexpr double kFace2DeviationMm = 0.25;

// The two faces' planes as a CAD mesh (face ids 1 and 2), each a square of side `side_mm`
// from the origin cut into cells x cells squares of two triangles.
Mesh MakeSyntheticCad(double side_mm, int cells);

}  // namespace cadinspect::testing
