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

SurfaceDerivatives Face::SurfaceDerivativesAt(double u, double v, int order) const {
  if (surface) return surface->Derivatives(u, v, order);
  if (occt_surface) return occt_surface->Derivatives(u, v, order);
  return {};
}

const char* ToString(FaceEvaluation evaluation) {
  switch (evaluation) {
    case FaceEvaluation::kNurbs: return "nurbs";
    case FaceEvaluation::kOpenCascade: return "opencascade";
    case FaceEvaluation::kMesh: return "mesh";
    case FaceEvaluation::kUnsupported: return "unsupported";
  }
  return "unsupported";
}

bool FromString(const std::string& text, FaceEvaluation* evaluation) {
  for (FaceEvaluation e : {FaceEvaluation::kNurbs, FaceEvaluation::kOpenCascade,
                           FaceEvaluation::kMesh, FaceEvaluation::kUnsupported}) {
    if (text == ToString(e)) {
      *evaluation = e;
      return true;
    }
  }
  return false;
}

FaceEvaluation EvaluationOf(const Face& face) {
  if (!face.unsupported_reason.empty()) return FaceEvaluation::kUnsupported;
  if (face.surface) return FaceEvaluation::kNurbs;
  if (face.occt_surface) return FaceEvaluation::kOpenCascade;
  return FaceEvaluation::kMesh;
}

}  // namespace cadinspect
