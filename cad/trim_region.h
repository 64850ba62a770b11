#pragma once
// The trimmed part of a face's parameter plane: point-in-region test (even-odd rule over all
// trim loops) and closest point on the trimming boundary, accelerated by a uniform grid.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <limits>
#include <vector>

#include "cad/cad_model.h"

namespace cadinspect {

class TrimRegion {
 public:
  // One boundary segment of a loop, in (u, v).
  struct Edge {
    Eigen::Vector2d a, b;
    int loop = 0;
  };
  // A point on the boundary: edge index, parameter t in [0, 1] along it, and its distance.
  struct BoundaryPoint {
    Eigen::Vector2d uv = Eigen::Vector2d::Zero();
    int edge = -1;  // -1 when the region has no boundary
    double t = 0.0;
    double distance = std::numeric_limits<double>::infinity();  // in scaled (u, v), see below
  };

  TrimRegion() = default;
  // The face's trim_loops_uv; a face without loops is its uv_domain rectangle.
  explicit TrimRegion(const Face& face);
  // Closed polylines in (u, v) (a repeated closing point is accepted); loops with fewer than
  // three distinct points are ignored. Holes are loops inside loops (even-odd rule), so the
  // orientation of the loops does not matter.
  explicit TrimRegion(const std::vector<std::vector<Eigen::Vector2d>>& loops);

  // True when uv lies inside the region or within tolerance_uv of its boundary.
  bool Contains(const Eigen::Vector2d& uv, double tolerance_uv = 0.0) const;
  // Closest boundary point to uv, distances measured in (scale.x() u, scale.y() v), e.g.
  // scale = (|su|, |sv|) to approximate 3D distances on a surface; scale entries > 0.
  BoundaryPoint ClosestBoundaryPoint(const Eigen::Vector2d& uv,
                                     const Eigen::Vector2d& scale = Eigen::Vector2d::Ones()) const;
  // The edge before / after edge e in its loop (loops are closed).
  int PreviousEdge(int e) const;
  int NextEdge(int e) const;

  const std::vector<Edge>& edges() const { return edges_; }
  // Bounding box of all loops (grown by 1e-9 of its size so boundary points fall inside).
  const Eigen::AlignedBox2d& bounds() const { return bounds_; }
  bool empty() const { return edges_.empty(); }
  // True when the region is one axis-aligned rectangle (Contains is then a box test).
  bool is_rectangle() const { return is_rectangle_; }

 private:
  void Build(const std::vector<std::vector<Eigen::Vector2d>>& loops);
  int CellIndex(int i, int j) const { return j * cells_u_ + i; }
  Eigen::Vector2i CellOf(const Eigen::Vector2d& uv) const;  // clamped into the grid
  bool ContainsStrict(const Eigen::Vector2d& uv) const;

  std::vector<Edge> edges_;
  std::vector<int> loop_begin_;  // first edge of each loop, plus edges_.size() at the end
  Eigen::AlignedBox2d bounds_;
  bool is_rectangle_ = false;
  // Uniform grid over bounds_: cells_u_ x cells_v_ cells; edges touching each cell (CSR) and
  // whether each cell's centre is inside.
  int cells_u_ = 0, cells_v_ = 0;
  Eigen::Vector2d cell_size_ = Eigen::Vector2d::Ones();
  std::vector<int> cell_begin_;
  std::vector<int> cell_edges_;
  std::vector<unsigned char> centre_inside_;
};

}  // namespace cadinspect
