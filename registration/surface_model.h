#pragma once
// SurfaceModel: what ICP registers against — the closest point and unit normal on a surface.
// Two real implementations: the CAD tessellation (MeshIndex, fast, chord error ~0.005 mm)
// and the exact NURBS (CadProjector, for the final refinement).

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <limits>
#include <memory>
#include <vector>

namespace cadinspect {

class CadProjector;
class MeshIndex;

struct SurfacePoint {
  Eigen::Vector3d point = Eigen::Vector3d::Zero();    // closest point on the surface, mm
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();  // unit normal there (sign irrelevant)
  double distance_mm = std::numeric_limits<double>::infinity();  // unsigned
  bool found = false;  // false when nothing lies within the search distance
  // The point lies on a face's trimming boundary (exact surface only): the query point is
  // beside the face rather than over it, as clutter touching the part is.
  bool on_boundary = false;
  // 1-based CAD face of the closest point (0: the surface has no faces).
  int face_id = 0;
};

// Which CAD faces take part in a fit: mask[face_id] != 0 (empty: every face; a face id beyond
// the mask, and 0 for a surface without faces, takes part).
using FaceMask = std::vector<uint8_t>;
inline bool FaceTakesPart(const FaceMask& mask, int face_id) {
  return mask.empty() || face_id <= 0 || static_cast<size_t>(face_id) >= mask.size() || mask[face_id] != 0;
}

class SurfaceModel {
 public:
  virtual ~SurfaceModel() = default;
  // Closest surface point of every query point within max_distance_mm (parallel);
  // out is resized to points.size().
  virtual void Closest(const std::vector<Eigen::Vector3d>& points, double max_distance_mm,
                       std::vector<SurfacePoint>* out) const = 0;
  // Axis-aligned bounds of the surface, mm.
  virtual Eigen::AlignedBox3d BoundingBox() const = 0;
  // Points spread over the surface, mm (for the coarse alignment's principal axes):
  // at least `count` of them, area-weighted.
  virtual std::vector<Eigen::Vector3d> SamplePoints(size_t count, uint64_t seed) const = 0;
  // Largest face id a SurfacePoint can carry (0: the surface has no faces).
  virtual int NumFaces() const = 0;
};

// Area-weighted random points on a mesh's triangles (count of them; empty for a mesh without
// area), from seed; *triangles (optional) receives the triangle of each point.
struct Mesh;
std::vector<Eigen::Vector3d> SampleMeshSurface(const Mesh& mesh, size_t count, uint64_t seed,
                                               std::vector<size_t>* triangles = nullptr);

// The tessellation behind index; normals are the triangles' normals. index must outlive it.
std::unique_ptr<SurfaceModel> MakeMeshSurface(const MeshIndex& index);
// The exact NURBS behind projector; normals from the surface derivatives. Points the
// projector cannot project exactly fall back to its tessellation hit.
std::unique_ptr<SurfaceModel> MakeExactSurface(const CadProjector& projector);

}  // namespace cadinspect
