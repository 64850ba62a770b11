#pragma once
// Point-to-NURBS projection ("Visual system for fast and automated inspection of 3D parts" §5.1,
// docs/references.md): seed (u, v) from the closest tessellation triangle, then Newton iterations
// on min |r - s(u, v)|^2 inside the trimmed face.

#include <Eigen/Core>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "cad/cad_model.h"
#include "cad/closest_point.h"
#include "cad/prepared_face.h"
#include "common/status.h"

namespace cadinspect {

struct ProjectionOptions {
  // Newton iteration cap per point.
  int max_iterations = 12;
  // Stop when the parameter step moves the foot point by less than this, mm.
  double step_tolerance_mm = 1e-10;
  bool Check(std::string* error) const;
};

struct SurfaceProjection {
  int face_id = 0;  // 0 when no face lies within the search distance
  Eigen::Vector2d uv = Eigen::Vector2d::Zero();
  Eigen::Vector3d foot = Eigen::Vector3d::Zero();    // closest point on the face, mm
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ(); // outward unit normal at the foot point
  double signed_distance_mm = std::numeric_limits<double>::quiet_NaN();  // + outside material
  int iterations = 0;
  bool converged = false;
  bool on_boundary = false;  // the foot point lies on the trimming boundary
  bool exact = false;        // false: fell back to the tessellation (STL face, failed Newton)
  bool found() const { return face_id > 0; }
};

// Projects p onto one face starting from uv_seed: Newton on |r - s(u, v)|^2 with the
// second-derivative term (Gauss-Newton / damped steps where the Hessian is not positive
// definite), clamped to the domain (wrapped across a closed seam); a foot outside the trim is
// replaced by the closest point along the trimming boundary (on_boundary). face_id 0 when the
// face has no surface.
SurfaceProjection ProjectOntoFace(const PreparedFace& face, const Eigen::Vector3d& p,
                                  const Eigen::Vector2d& uv_seed, const ProjectionOptions& options);
// Same, preparing the face on the fly (use PreparedFace for many points on one face).
SurfaceProjection ProjectOntoFace(const Face& face, const Eigen::Vector3d& p,
                                  const Eigen::Vector2d& uv_seed, const ProjectionOptions& options);

// Closest point on the exact CAD: tessellation query for the seed, then ProjectOntoFace.
class CadProjector {
 public:
  // The model must outlive the projector.
  static std::unique_ptr<CadProjector> Build(const CadModel& model, const ProjectionOptions& options,
                                             Status* status);
  ~CadProjector();

  // Nearest face within max_distance_mm of p (face_id 0 when none). When the first face's
  // projection ends on its boundary or fails, every face whose tessellation lies within the
  // tessellation distance + 2 chord tolerances is tried and the nearest exact foot wins;
  // faces without a surface (STL regions) give the tessellation hit (exact = false).
  SurfaceProjection Project(const Eigen::Vector3d& p, double max_distance_mm =
                                std::numeric_limits<double>::infinity()) const;
  // Batch form, parallel over all cores; out is resized to points.size().
  void ProjectBatch(const std::vector<Eigen::Vector3d>& points, double max_distance_mm,
                    std::vector<SurfaceProjection>* out) const;
  // Seed (u, v) on the face of a tessellation hit, from the triangle's vertex parameters.
  Eigen::Vector2d SeedUv(const ClosestPointHit& hit) const;

  const MeshIndex& index() const { return *index_; }
  const CadModel& model() const { return model_; }
  // The model's faces made ready for projection: prepared_faces()[id - 1] is face id's.
  const std::vector<PreparedFace>& prepared_faces() const { return prepared_; }

 private:
  CadProjector(const CadModel& model, const ProjectionOptions& options, std::unique_ptr<MeshIndex> index);
  // Projection seeded by one tessellation hit (the hit itself for faces without a surface).
  SurfaceProjection ProjectHit(const ClosestPointHit& hit, const Eigen::Vector3d& p) const;
  const CadModel& model_;
  ProjectionOptions options_;
  std::unique_ptr<MeshIndex> index_;
  std::vector<PreparedFace> prepared_;  // prepared_[id - 1]
  double margin_mm_ = 0.0;              // tessellation-vs-exact distance margin
};

}  // namespace cadinspect
