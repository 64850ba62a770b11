#include "tests/segmentation/test_parts.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "cad/analytic_faces.h"
#include "cad/nurbs_surface.h"

namespace cadinspect::testing {
namespace {
constexpr double kPi = 3.14159265358979323846;
}

void SampleFaces(const CadModel& model, const std::vector<int>& face_ids, double spacing_mm,
                 double sigma_mm, Rng& rng, SampledCloud* cloud, const Displacement& displacement) {
  for (int id : face_ids) {
    const Face& face = model.face(id);
    const NurbsSurface& s = *face.surface;
    const Eigen::AlignedBox2d& dom = face.uv_domain;
    // Largest area element |su x sv| over a grid, for rejection sampling.
    double max_jac = 0.0;
    for (int i = 0; i <= 20; ++i) {
      for (int j = 0; j <= 20; ++j) {
        const double u = dom.min().x() + dom.sizes().x() * i / 20.0;
        const double v = dom.min().y() + dom.sizes().y() * j / 20.0;
        const SurfaceDerivatives d = s.Derivatives(u, v, 1);
        max_jac = std::max(max_jac, d.su.cross(d.sv).norm());
      }
    }
    max_jac *= 1.05;
    const int n = static_cast<int>(std::round(face.area_mm2 / (spacing_mm * spacing_mm)));
    int made = 0;
    while (made < n) {
      const double u = rng.Uniform(dom.min().x(), dom.max().x());
      const double v = rng.Uniform(dom.min().y(), dom.max().y());
      const SurfaceDerivatives d = s.Derivatives(u, v, 1);
      if (rng.Uniform() * max_jac > d.su.cross(d.sv).norm()) continue;
      const Eigen::Vector3d normal = face.OutwardSign() * d.su.cross(d.sv).normalized();
      const double shift = (displacement ? displacement(id, d.p) : 0.0) + rng.Normal(0.0, sigma_mm);
      cloud->points.push_back(d.p + shift * normal);
      cloud->true_face.push_back(id);
      cloud->boundary_distance.push_back(std::numeric_limits<double>::infinity());
      ++made;
    }
  }
}

void AddUniformOutliers(const Eigen::AlignedBox3d& box, double fraction, Rng& rng,
                        SampledCloud* cloud) {
  const size_t surface = cloud->points.size();
  const size_t outliers = static_cast<size_t>(std::round(fraction / (1.0 - fraction) * surface));
  for (size_t i = 0; i < outliers; ++i) {
    const Eigen::Vector3d p(rng.Uniform(box.min().x(), box.max().x()),
                            rng.Uniform(box.min().y(), box.max().y()),
                            rng.Uniform(box.min().z(), box.max().z()));
    cloud->points.push_back(p);
    cloud->true_face.push_back(0);
    cloud->boundary_distance.push_back(std::numeric_limits<double>::infinity());
  }
}

void ComputeBoundaryDistances(const CadProjector& projector, const std::vector<Eigen::Vector3d>& feet,
                              double max_mm, SampledCloud* cloud) {
  const CadModel& model = projector.model();
  for (size_t i = 0; i < feet.size(); ++i) {
    const int own = cloud->true_face[i];
    if (own == 0) continue;
    double best = max_mm;
    for (const Face& face : model.faces) {
      if (face.id == own) continue;
      // Coarse reject by the face's box.
      if (face.bbox.exteriorDistance(feet[i]) > best) continue;
      std::vector<ClosestPointHit> hits;
      projector.index().ClosestPerFace(feet[i], best + model.chord_tolerance_mm, &hits);
      for (const ClosestPointHit& hit : hits) {
        if (hit.face_id != face.id) continue;
        const SurfaceProjection proj =
            ProjectOntoFace(face, feet[i], projector.SeedUv(hit), ProjectionOptions());
        if (proj.found()) best = std::min(best, (proj.foot - feet[i]).norm());
      }
    }
    cloud->boundary_distance[i] = best;
  }
}

CadModel MakeCappedShaft() {
  CadModel model;
  model.format = "analytic";
  AnalyticFrame frame;
  AddFace(&model, MakeCylinderFace(frame, 8.0, {0.0, 2.0 * kPi}, {0.0, 20.0}, true));
  AnalyticFrame top;
  top.origin = Eigen::Vector3d(0.0, 0.0, 20.0);
  AddFace(&model, MakeSphereFace(top, 8.0, {0.0, 2.0 * kPi}, {0.0, 0.5 * kPi}, true));
  TessellateUntrimmedFaces(&model, 48);
  return model;
}

CadModel MakeTrough() {
  CadModel model;
  model.format = "analytic";
  AnalyticFrame frame;
  frame.origin = Eigen::Vector3d(-20.0, 0.0, 0.0);
  frame.axis = Eigen::Vector3d::UnitX();
  frame.x_dir = Eigen::Vector3d::UnitY();  // angle 0 along +y, pi/2 along +z
  AddFace(&model, MakeCylinderFace(frame, 10.0, {kPi, 2.0 * kPi}, {0.0, 40.0}, false));
  // Lands at z = 0 outside |y| = 10, outward +z: x_dir = x, y_dir = y.
  AddFace(&model, MakePlaneFace(Eigen::Vector3d(0.0, 15.0, 0.0), Eigen::Vector3d::UnitX(),
                                Eigen::Vector3d::UnitY(), {-20.0, 20.0}, {-5.0, 5.0}));
  AddFace(&model, MakePlaneFace(Eigen::Vector3d(0.0, -15.0, 0.0), Eigen::Vector3d::UnitX(),
                                Eigen::Vector3d::UnitY(), {-20.0, 20.0}, {-5.0, 5.0}));
  TessellateUntrimmedFaces(&model, 48);
  return model;
}

}  // namespace cadinspect::testing
