#include "tests/segmentation/labelling_figures.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>

#include "common/knn_index.h"

namespace cadinspect::testing {
namespace {

// Boundary edges are sampled this finely, mm: the nearest sample is at most half of it
// farther than the nearest edge point.
constexpr double kBoundarySampleMm = 0.1;
// Tessellation vertices closer than this are one vertex (seams and poles repeat a vertex with
// another (u, v)), mm.
constexpr double kWeldMm = 1e-4;

double Median(std::vector<double> v) {
  if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

// Samples (every kBoundarySampleMm) of the edges used by exactly one triangle of `triangles`.
std::vector<Eigen::Vector3d> BoundarySamples(const Mesh& mesh, const std::vector<int>& triangles) {
  std::map<std::array<int64_t, 3>, int> welded;
  std::vector<Eigen::Vector3d> position;
  auto weld = [&](int v) {
    const Eigen::Vector3d& p = mesh.vertices[static_cast<size_t>(v)];
    const std::array<int64_t, 3> key{std::llround(p.x() / kWeldMm), std::llround(p.y() / kWeldMm),
                                     std::llround(p.z() / kWeldMm)};
    const auto [it, inserted] = welded.emplace(key, static_cast<int>(position.size()));
    if (inserted) position.push_back(p);
    return it->second;
  };
  std::map<std::pair<int, int>, int> uses;
  for (int t : triangles) {
    const Eigen::Vector3i& tri = mesh.triangles[static_cast<size_t>(t)];
    const int a = weld(tri[0]), b = weld(tri[1]), c = weld(tri[2]);
    if (a == b || b == c || c == a) continue;  // collapsed at a pole
    for (const auto& [u, v] : {std::pair{a, b}, std::pair{b, c}, std::pair{c, a}}) {
      ++uses[{std::min(u, v), std::max(u, v)}];
    }
  }
  std::vector<Eigen::Vector3d> samples;
  for (const auto& [edge, count] : uses) {
    if (count != 1) continue;
    const Eigen::Vector3d& a = position[static_cast<size_t>(edge.first)];
    const Eigen::Vector3d& b = position[static_cast<size_t>(edge.second)];
    const int n = std::max(1, static_cast<int>(std::ceil((b - a).norm() / kBoundarySampleMm)));
    for (int j = 0; j <= n; ++j) samples.push_back(a + (b - a) * (static_cast<double>(j) / n));
  }
  return samples;
}

}  // namespace

std::vector<double> FaceBoundaryDistances(const Mesh& mesh, const std::vector<int>& face_ids,
                                          const std::vector<Eigen::Vector3d>& feet) {
  std::vector<double> out(feet.size(), std::numeric_limits<double>::infinity());
  std::map<int, std::vector<size_t>> points_of_face;
  for (size_t i = 0; i < feet.size(); ++i) {
    if (face_ids[i] > 0) points_of_face[face_ids[i]].push_back(i);
  }
  std::map<int, std::vector<int>> triangles_of_face;
  for (size_t t = 0; t < mesh.triangle_face_id.size(); ++t) {
    const int f = mesh.triangle_face_id[t];
    if (points_of_face.count(f)) triangles_of_face[f].push_back(static_cast<int>(t));
  }
  for (const auto& [face, points] : points_of_face) {
    const std::vector<Eigen::Vector3d> samples = BoundarySamples(mesh, triangles_of_face[face]);
    if (samples.empty()) continue;  // a closed face (whole sphere, torus): no boundary
    const KnnIndex knn(samples);
    tbb::parallel_for(tbb::blocked_range<size_t>(0, points.size(), 512), [&](const tbb::blocked_range<size_t>& r) {
      std::vector<uint32_t> indices;
      std::vector<float> sq;
      for (size_t j = r.begin(); j < r.end(); ++j) {
        const size_t i = points[j];
        if (knn.Nearest(feet[i], 1, &indices, &sq) == 0) continue;
        out[i] = std::max(0.0, std::sqrt(static_cast<double>(sq[0])) - 0.5 * kBoundarySampleMm);
      }
    });
  }
  return out;
}

LabellingFigures MeasureLabelling(const CadModel& model, const ScanTruth& truth,
                                  const Labelling& labelling, double interior_mm,
                                  std::vector<double>* boundary_distance_mm) {
  std::vector<int> face_ids;
  std::vector<Eigen::Vector3d> feet;
  for (const PointTruth& t : truth.points) {
    face_ids.push_back(t.face_id);
    feet.push_back(t.face_id > 0 ? t.foot_in_cad : Eigen::Vector3d::Zero());
  }
  std::vector<double> boundary = FaceBoundaryDistances(model.mesh, face_ids, feet);
  LabellingFigures f;
  int interior_ok = 0, all_ok = 0, wrong = 0, rejected = 0;
  for (size_t i = 0; i < truth.points.size(); ++i) {
    const int face = labelling.labels[i].face_id;
    const int truth_face = truth.points[i].face_id;
    if (truth_face == 0) {
      ++f.outliers;
      rejected += face == 0;
      continue;
    }
    ++f.surface;
    all_ok += face == truth_face;
    wrong += face != 0 && face != truth_face;
    if (boundary[i] > interior_mm) {
      ++f.interior;
      interior_ok += face == truth_face;
    }
  }
  f.interior_correct = static_cast<double>(interior_ok) / std::max(1, f.interior);
  f.all_correct = static_cast<double>(all_ok) / std::max(1, f.surface);
  f.mislabelled = static_cast<double>(wrong) / std::max(1, f.surface);
  f.outliers_rejected = f.outliers ? static_cast<double>(rejected) / f.outliers : 1.0;
  if (boundary_distance_mm) *boundary_distance_mm = std::move(boundary);
  return f;
}

void ReportLabelling(const std::string& name, const LabellingFigures& f) {
  std::printf("%s: interior %.4f (%d), all %.4f (%d), mislabelled %.4f, outliers rejected %.4f (%d)\n",
              name.c_str(), f.interior_correct, f.interior, f.all_correct, f.surface, f.mislabelled,
              f.outliers_rejected, f.outliers);
}

void ReportLabellingErrors(const CadModel& model, const ScanTruth& truth, const Labelling& labelling,
                           const std::vector<double>& boundary_distance_mm, double interior_mm,
                           int max_rows) {
  struct Group {
    int count = 0, interior = 0;
    std::vector<double> boundary, neighbours;
  };
  // Key: (true face, outcome), outcome a wrong face id (> 0) or -(1 + reason) when unlabelled.
  std::map<std::pair<int, int>, Group> groups;
  std::map<int, int> surface_points;
  for (size_t i = 0; i < truth.points.size(); ++i) {
    const int t = truth.points[i].face_id;
    if (t == 0) continue;
    ++surface_points[t];
    const PointLabel& l = labelling.labels[i];
    if (l.face_id == t) continue;
    Group& g = groups[{t, l.face_id > 0 ? l.face_id : -1 - static_cast<int>(l.reason)}];
    ++g.count;
    g.interior += boundary_distance_mm[i] > interior_mm;
    g.boundary.push_back(boundary_distance_mm[i]);
    g.neighbours.push_back(l.neighbours_used);
  }
  std::vector<std::pair<std::pair<int, int>, Group>> sorted(groups.begin(), groups.end());
  std::stable_sort(sorted.begin(), sorted.end(),
                   [](const auto& a, const auto& b) { return a.second.count > b.second.count; });
  std::printf("  true face (type, points) -> outcome: points (interior), median mm to boundary, median neighbours\n");
  for (size_t k = 0; k < sorted.size() && static_cast<int>(k) < max_rows; ++k) {
    const auto& [key, g] = sorted[k];
    const std::string outcome =
        key.second > 0 ? "face " + std::to_string(key.second) + " (" + ToString(model.face(key.second).type) + ")"
                       : std::string(ToString(static_cast<LabelReason>(-1 - key.second)));
    std::printf("  %4d (%s, %d) -> %s: %d (%d), %.2f, %.0f\n", key.first, ToString(model.face(key.first).type),
                surface_points[key.first], outcome.c_str(), g.count, g.interior, Median(g.boundary),
                Median(g.neighbours));
  }
}

double MedianNeighbourhoodRadiusMm(const std::vector<Eigen::Vector3d>& points, const ScanTruth& truth,
                                   int k, size_t sample) {
  std::vector<size_t> surface;
  for (size_t i = 0; i < truth.points.size(); ++i) {
    if (truth.points[i].face_id > 0) surface.push_back(i);
  }
  if (surface.empty() || k < 1) return std::numeric_limits<double>::quiet_NaN();
  const KnnIndex knn(points);
  const size_t stride = std::max<size_t>(1, surface.size() / std::max<size_t>(1, sample));
  std::vector<double> radius;
  std::vector<uint32_t> indices;
  std::vector<float> sq;
  for (size_t j = 0; j < surface.size(); j += stride) {
    if (knn.Nearest(points[surface[j]], static_cast<size_t>(k), &indices, &sq) == 0) continue;
    radius.push_back(std::sqrt(static_cast<double>(sq.back())));
  }
  return Median(std::move(radius));
}

}  // namespace cadinspect::testing
