#include "cad/trim_region.h"

#include <algorithm>
#include <cmath>
#include <utility>

namespace cadinspect {
namespace {

// Closest point of segment [a, b] to q after scaling both axes by scale; returns the
// parameter t in [0, 1] and the scaled distance.
double ClosestOnSegment(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& q,
                        const Eigen::Vector2d& scale, double* t) {
  const Eigen::Vector2d ab = (b - a).cwiseProduct(scale);
  const Eigen::Vector2d aq = (q - a).cwiseProduct(scale);
  const double len2 = ab.squaredNorm();
  *t = len2 > 0.0 ? std::clamp(aq.dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (aq - *t * ab).norm();
}

// True when segment [a, b] meets the closed box [lo, hi] (its bounding box is known to overlap):
// the box's corners must not all lie strictly on one side of the segment's line.
bool SegmentTouchesBox(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& lo,
                       const Eigen::Vector2d& hi) {
  const Eigen::Vector2d d = b - a;
  int positive = 0, negative = 0;
  for (const Eigen::Vector2d& c : {lo, hi, Eigen::Vector2d(lo.x(), hi.y()), Eigen::Vector2d(hi.x(), lo.y())}) {
    const double side = d.x() * (c.y() - a.y()) - d.y() * (c.x() - a.x());
    if (side > 0.0) ++positive; else if (side < 0.0) ++negative; else return true;
  }
  return positive > 0 && negative > 0;
}

}  // namespace

TrimRegion::TrimRegion(const Face& face) {
  if (!face.trim_loops_uv.empty()) {
    Build(face.trim_loops_uv);
  } else if (!face.uv_domain.isEmpty()) {
    const Eigen::Vector2d lo = face.uv_domain.min(), hi = face.uv_domain.max();
    Build({{lo, Eigen::Vector2d(hi.x(), lo.y()), hi, Eigen::Vector2d(lo.x(), hi.y())}});
  }
}

TrimRegion::TrimRegion(const std::vector<std::vector<Eigen::Vector2d>>& loops) { Build(loops); }

void TrimRegion::Build(const std::vector<std::vector<Eigen::Vector2d>>& loops) {
  for (const auto& raw : loops) {
    std::vector<Eigen::Vector2d> loop;
    for (const Eigen::Vector2d& p : raw) {
      if (!p.allFinite()) continue;
      if (loop.empty() || p != loop.back()) loop.push_back(p);
    }
    while (loop.size() > 1 && loop.front() == loop.back()) loop.pop_back();
    if (loop.size() < 3) continue;
    const int index = static_cast<int>(loop_begin_.size());
    loop_begin_.push_back(static_cast<int>(edges_.size()));
    for (size_t k = 0; k < loop.size(); ++k) {
      edges_.push_back({loop[k], loop[(k + 1) % loop.size()], index});
      bounds_.extend(loop[k]);
    }
  }
  loop_begin_.push_back(static_cast<int>(edges_.size()));
  if (edges_.empty()) return;
  is_rectangle_ = loop_begin_.size() == 2 && edges_.size() == 4 &&
                  std::all_of(edges_.begin(), edges_.end(), [](const Edge& e) {
                    return e.a.x() == e.b.x() || e.a.y() == e.b.y();
                  });

  // Grid of about 4 cells per edge, cells roughly square in (u, v).
  const Eigen::Vector2d extent = bounds_.sizes().cwiseMax(1e-300);
  const double target = std::clamp(4.0 * static_cast<double>(edges_.size()), 16.0, 262144.0);
  cells_u_ = std::clamp(static_cast<int>(std::lround(std::sqrt(target * extent.x() / extent.y()))), 1, 1024);
  cells_v_ = std::clamp(static_cast<int>(std::lround(target / cells_u_)), 1, 1024);
  // A relative margin of 1e-9 keeps boundary points inside the outermost cells.
  const Eigen::Vector2d lo = bounds_.min() - 1e-9 * extent;
  cell_size_ = Eigen::Vector2d(extent.x() * (1.0 + 2e-9) / cells_u_, extent.y() * (1.0 + 2e-9) / cells_v_);
  bounds_ = Eigen::AlignedBox2d(lo, lo + Eigen::Vector2d(cells_u_ * cell_size_.x(), cells_v_ * cell_size_.y()));

  std::vector<std::pair<int, int>> cell_edge;  // (cell, edge)
  for (int e = 0; e < static_cast<int>(edges_.size()); ++e) {
    const Edge& edge = edges_[e];
    const Eigen::Vector2i c0 = CellOf(edge.a.cwiseMin(edge.b)), c1 = CellOf(edge.a.cwiseMax(edge.b));
    for (int j = c0.y(); j <= c1.y(); ++j) {
      for (int i = c0.x(); i <= c1.x(); ++i) {
        const Eigen::Vector2d cell_lo = lo + Eigen::Vector2d(i * cell_size_.x(), j * cell_size_.y());
        if (SegmentTouchesBox(edge.a, edge.b, cell_lo, cell_lo + cell_size_))
          cell_edge.emplace_back(CellIndex(i, j), e);
      }
    }
  }
  std::sort(cell_edge.begin(), cell_edge.end());
  cell_begin_.assign(static_cast<size_t>(cells_u_) * cells_v_ + 1, 0);
  for (const auto& ce : cell_edge) ++cell_begin_[ce.first + 1];
  for (size_t c = 1; c < cell_begin_.size(); ++c) cell_begin_[c] += cell_begin_[c - 1];
  cell_edges_.resize(cell_edge.size());
  for (size_t k = 0; k < cell_edge.size(); ++k) cell_edges_[k] = cell_edge[k].second;

  // Cell centres: even-odd count of the crossings of a ray towards +u, one row at a time.
  centre_inside_.assign(static_cast<size_t>(cells_u_) * cells_v_, 0);
  std::vector<double> crossings;
  for (int j = 0; j < cells_v_; ++j) {
    const double cv = lo.y() + (j + 0.5) * cell_size_.y();
    crossings.clear();
    for (const Edge& e : edges_) {
      if ((e.a.y() > cv) != (e.b.y() > cv))
        crossings.push_back(e.a.x() + (cv - e.a.y()) * (e.b.x() - e.a.x()) / (e.b.y() - e.a.y()));
    }
    std::sort(crossings.begin(), crossings.end());
    for (int i = 0; i < cells_u_; ++i) {
      const double cu = lo.x() + (i + 0.5) * cell_size_.x();
      const auto right = crossings.end() - std::upper_bound(crossings.begin(), crossings.end(), cu);
      centre_inside_[CellIndex(i, j)] = static_cast<unsigned char>(right % 2);
    }
  }
}

Eigen::Vector2i TrimRegion::CellOf(const Eigen::Vector2d& uv) const {
  const Eigen::Vector2d rel = (uv - bounds_.min()).cwiseQuotient(cell_size_);
  return Eigen::Vector2i(std::clamp(static_cast<int>(std::floor(rel.x())), 0, cells_u_ - 1),
                         std::clamp(static_cast<int>(std::floor(rel.y())), 0, cells_v_ - 1));
}

bool TrimRegion::ContainsStrict(const Eigen::Vector2d& q) const {
  if (edges_.empty() || !bounds_.contains(q)) return false;
  if (is_rectangle_) return true;  // bounds_ is the rectangle up to the 1e-9 relative margin
  const Eigen::Vector2i cell = CellOf(q);
  const int c = CellIndex(cell.x(), cell.y());
  bool inside = centre_inside_[c] != 0;
  // Walk from the cell centre to q (first along u, then along v) and flip at every crossing;
  // both legs stay in the cell, so only the cell's edges can cross them.
  const double cu = bounds_.min().x() + (cell.x() + 0.5) * cell_size_.x();
  const double cv = bounds_.min().y() + (cell.y() + 0.5) * cell_size_.y();
  const double u_lo = std::min(cu, q.x()), u_hi = std::max(cu, q.x());
  const double v_lo = std::min(cv, q.y()), v_hi = std::max(cv, q.y());
  for (int k = cell_begin_[c]; k < cell_begin_[c + 1]; ++k) {
    const Edge& e = edges_[cell_edges_[k]];
    if ((e.a.y() > cv) != (e.b.y() > cv)) {
      const double x = e.a.x() + (cv - e.a.y()) * (e.b.x() - e.a.x()) / (e.b.y() - e.a.y());
      if (x >= u_lo && x < u_hi) inside = !inside;
    }
    if ((e.a.x() > q.x()) != (e.b.x() > q.x())) {
      const double y = e.a.y() + (q.x() - e.a.x()) * (e.b.y() - e.a.y()) / (e.b.x() - e.a.x());
      if (y >= v_lo && y < v_hi) inside = !inside;
    }
  }
  return inside;
}

bool TrimRegion::Contains(const Eigen::Vector2d& uv, double tolerance_uv) const {
  if (ContainsStrict(uv)) return true;
  if (!(tolerance_uv > 0.0) || edges_.empty()) return false;
  if (is_rectangle_) {
    const Eigen::Vector2d lo = bounds_.min().array() - tolerance_uv, hi = bounds_.max().array() + tolerance_uv;
    return Eigen::AlignedBox2d(lo, hi).contains(uv);
  }
  return ClosestBoundaryPoint(uv).distance <= tolerance_uv;
}

TrimRegion::BoundaryPoint TrimRegion::ClosestBoundaryPoint(const Eigen::Vector2d& q,
                                                           const Eigen::Vector2d& scale) const {
  BoundaryPoint best;
  if (edges_.empty()) return best;
  const Eigen::Vector2i c = CellOf(q);
  const Eigen::Vector2d lo = bounds_.min();
  auto visit = [&](int i, int j) {
    const int cell = CellIndex(i, j);
    for (int k = cell_begin_[cell]; k < cell_begin_[cell + 1]; ++k) {
      const int e = cell_edges_[k];
      double t = 0.0;
      const double d = ClosestOnSegment(edges_[e].a, edges_[e].b, q, scale, &t);
      if (d < best.distance) best = {edges_[e].a + t * (edges_[e].b - edges_[e].a), e, t, d};
    }
  };
  // Rings of cells around q's cell, until no unvisited cell can hold a closer point.
  for (int r = 0;; ++r) {
    const int i0 = c.x() - r, i1 = c.x() + r, j0 = c.y() - r, j1 = c.y() + r;
    for (int j = std::max(j0, 0); j <= std::min(j1, cells_v_ - 1); ++j) {
      for (int i = std::max(i0, 0); i <= std::min(i1, cells_u_ - 1); ++i) {
        if (i == i0 || i == i1 || j == j0 || j == j1) visit(i, j);
      }
    }
    const bool clip_l = i0 <= 0, clip_r = i1 >= cells_u_ - 1, clip_b = j0 <= 0, clip_t = j1 >= cells_v_ - 1;
    if (clip_l && clip_r && clip_b && clip_t) break;
    // Any unvisited cell lies beyond an unclipped side of the block: at least this far away.
    double bound = std::numeric_limits<double>::infinity();
    if (!clip_l) bound = std::min(bound, (q.x() - (lo.x() + i0 * cell_size_.x())) * scale.x());
    if (!clip_r) bound = std::min(bound, (lo.x() + (i1 + 1) * cell_size_.x() - q.x()) * scale.x());
    if (!clip_b) bound = std::min(bound, (q.y() - (lo.y() + j0 * cell_size_.y())) * scale.y());
    if (!clip_t) bound = std::min(bound, (lo.y() + (j1 + 1) * cell_size_.y() - q.y()) * scale.y());
    if (best.distance <= bound) break;
  }
  return best;
}

int TrimRegion::PreviousEdge(int e) const {
  const int loop = edges_[e].loop;
  return e == loop_begin_[loop] ? loop_begin_[loop + 1] - 1 : e - 1;
}

int TrimRegion::NextEdge(int e) const {
  const int loop = edges_[e].loop;
  return e + 1 == loop_begin_[loop + 1] ? loop_begin_[loop] : e + 1;
}

}  // namespace cadinspect
