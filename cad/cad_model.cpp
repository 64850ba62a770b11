#include "cad/cad_model.h"

namespace cadinspect {

const char* ToString(SurfaceType type) {
  switch (type) {
    case SurfaceType::kPlane: return "plane";
    case SurfaceType::kCylinder: return "cylinder";
    case SurfaceType::kCone: return "cone";
    case SurfaceType::kSphere: return "sphere";
    case SurfaceType::kTorus: return "torus";
    case SurfaceType::kRevolution: return "revolution";
    case SurfaceType::kExtrusion: return "extrusion";
    case SurfaceType::kBSpline: return "bspline";
    case SurfaceType::kBezier: return "bezier";
    case SurfaceType::kOffset: return "offset";
    case SurfaceType::kFreeform: return "freeform";
    case SurfaceType::kOther: return "other";
  }
  return "other";
}

bool FromString(const std::string& text, SurfaceType* type) {
  for (SurfaceType t :
       {SurfaceType::kPlane, SurfaceType::kCylinder, SurfaceType::kCone, SurfaceType::kSphere,
        SurfaceType::kTorus, SurfaceType::kRevolution, SurfaceType::kExtrusion,
        SurfaceType::kBSpline, SurfaceType::kBezier, SurfaceType::kOffset,
        SurfaceType::kFreeform, SurfaceType::kOther}) {
    if (text == ToString(t)) {
      *type = t;
      return true;
    }
  }
  return false;
}

}  // namespace cadinspect
