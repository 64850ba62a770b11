#pragma once
// The CAD's outside surface as oriented points: area-weighted samples of the tessellation
// kept where a ray leaving the surface escapes the part (inner cavities and faces turned
// towards the inside are never seen by a sensor), voxel-averaged to one point per step_mm.
// A side of an open shell (a non-solid model) that is visible from outside is kept with the
// normal turned towards it, so a sheet seen from both sides yields both orientations.

#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace cadinspect {

class MeshIndex;

// Points with unit normals, #P each, mm.
struct OrientedPoints {
  std::vector<Eigen::Vector3d> points;
  std::vector<Eigen::Vector3d> normals;
  size_t size() const { return points.size(); }
};

// Oriented points of the outside surface of index's mesh, one per occupied step_mm voxel
// (centroid of its samples, mean of their normals on that side). seed: the samples.
OrientedPoints SampleOutsideSurface(const MeshIndex& index, double step_mm, uint64_t seed);

}  // namespace cadinspect
