#pragma once
// Closest-point and ray queries on a tessellation (Embree 3 BVH): the "which face is near,
// where" question every later stage asks.

#include <Eigen/Core>
#include <cstdint>
#include <limits>
#include <memory>
#include <vector>

#include "cad/mesh.h"
#include "common/status.h"

namespace cadinspect {

struct ClosestPointHit {
  int triangle = -1;  // -1 when nothing lies within the search distance
  int face_id = 0;    // mesh.triangle_face_id of the triangle (0 when the mesh has none)
  Eigen::Vector3d point = Eigen::Vector3d::Zero();        // closest point on the triangle, mm
  Eigen::Vector3d barycentric = Eigen::Vector3d::Zero();  // weights of the triangle's vertices
  double distance = std::numeric_limits<double>::infinity();  // mm, unsigned
  bool found() const { return triangle >= 0; }
};

struct RayHit {
  int triangle = -1;
  int face_id = 0;
  double t = std::numeric_limits<double>::infinity();  // distance along the unit direction, mm
  Eigen::Vector3d barycentric = Eigen::Vector3d::Zero();
  bool found() const { return triangle >= 0; }
};

// Closest point of triangle (a, b, c) to p (Ericson, Real-Time Collision Detection §5.1.5),
// in double; barycentric receives the weights of a, b, c.
Eigen::Vector3d ClosestPointOnTriangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                                       const Eigen::Vector3d& b, const Eigen::Vector3d& c,
                                       Eigen::Vector3d* barycentric);

class MeshIndex {
 public:
  // Builds the acceleration structure; the mesh must outlive the index.
  static std::unique_ptr<MeshIndex> Build(const Mesh& mesh, Status* status);
  ~MeshIndex();

  // Closest point on the mesh within max_distance_mm (inf: anywhere). The answer is the
  // triangle of least distance (computed in double), the lowest triangle index on an exact
  // tie, so it depends neither on the traversal order nor on hint_triangle: a triangle likely
  // to be near p (e.g. the previous query's answer for a nearby point, -1: none), whose
  // distance bounds the search and makes it cheaper.
  ClosestPointHit Closest(const Eigen::Vector3d& p,
                          double max_distance_mm = std::numeric_limits<double>::infinity(),
                          int hint_triangle = -1) const;
  // Batch form, parallel over all cores, each query hinted with its predecessor in
  // SpatialOrder; out is resized to points.size(). Same answers as Closest().
  void ClosestBatch(const std::vector<Eigen::Vector3d>& points, double max_distance_mm,
                    std::vector<ClosestPointHit>* out) const;
  // For every face with a triangle within radius_mm of p: that face's closest point
  // (one hit per face, nearest first).
  void ClosestPerFace(const Eigen::Vector3d& p, double radius_mm,
                      std::vector<ClosestPointHit>* hits) const;
  // First hit of the ray origin + t * direction (direction unit), t in (t_min, t_max).
  RayHit Intersect(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction,
                   double t_min = 0.0,
                   double t_max = std::numeric_limits<double>::infinity()) const;

  const Mesh& mesh() const;

 private:
  struct Impl;
  explicit MeshIndex(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace cadinspect
