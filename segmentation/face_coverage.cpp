#include "segmentation/face_coverage.h"

#include <tbb/parallel_for.h>
#include <tbb/parallel_sort.h>

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace cadinspect {
namespace {

// Voxel of side cell_mm: face id plus three 21-bit cell coordinates from the mesh's corner.
struct VoxelKey {
  int face = 0;
  uint64_t cell = 0;
  bool operator<(const VoxelKey& o) const { return face < o.face || (face == o.face && cell < o.cell); }
  bool operator==(const VoxelKey& o) const { return face == o.face && cell == o.cell; }
};

constexpr int64_t kCellMask = (int64_t{1} << 21) - 1;

uint64_t Pack(int64_t x, int64_t y, int64_t z) {
  return (static_cast<uint64_t>(x & kCellMask) << 42) | (static_cast<uint64_t>(y & kCellMask) << 21) |
         static_cast<uint64_t>(z & kCellMask);
}

// A triangle of the longest-edge bisection of a mesh triangle.
struct Piece {
  Eigen::Vector3d a, b, c;
  int depth = 0;
};
// Bisections of one mesh triangle at most (2^kMaxDepth pieces): a bound for huge triangles.
constexpr int kMaxDepth = 24;

// The first index in [from, last) of sorted keys whose key is >= key: doubling steps from
// `from`, then a bisection of the last step.
size_t GallopLowerBound(const std::vector<uint64_t>& keys, size_t from, size_t last, uint64_t key) {
  if (from >= last || keys[from] >= key) return from;
  size_t step = 1;  // keys[from + step / 2] < key throughout
  while (step < last - from && keys[from + step] < key) step *= 2;
  const size_t lo = from + step / 2 + 1, hi = std::min(last, from + step + 1);
  return static_cast<size_t>(std::lower_bound(keys.begin() + lo, keys.begin() + hi, key) - keys.begin());
}

}  // namespace

FaceCoverage ComputeFaceCoverage(const Mesh& mesh, int num_faces,
                                 const std::vector<Eigen::Vector3d>& feet,
                                 const std::vector<int>& face_ids, double cell_mm) {
  FaceCoverage out;
  out.area_mm2.assign(static_cast<size_t>(std::max(0, num_faces)), 0.0);
  out.coverage.assign(out.area_mm2.size(), 0.0);
  if (num_faces <= 0 || mesh.triangle_face_id.size() != mesh.triangles.size() || !(cell_mm > 0.0)) {
    return out;
  }
  const Eigen::Vector3d corner = mesh.BoundingBox().min() - Eigen::Vector3d::Constant(2.0 * cell_mm);
  const double inv_cell = 1.0 / cell_mm;
  auto cell_of = [&](const Eigen::Vector3d& p, int64_t* x, int64_t* y, int64_t* z) {
    const Eigen::Vector3d c = ((p - corner) * inv_cell).array().floor();
    *x = static_cast<int64_t>(c.x());
    *y = static_cast<int64_t>(c.y());
    *z = static_cast<int64_t>(c.z());
  };

  // Labelled feet sorted by voxel.
  struct Entry {
    VoxelKey key;
    uint32_t point;
  };
  std::vector<Entry> entries;
  entries.reserve(feet.size());
  for (size_t i = 0; i < feet.size(); ++i) {
    if (face_ids[i] < 1 || face_ids[i] > num_faces || !feet[i].allFinite()) continue;
    int64_t x, y, z;
    cell_of(feet[i], &x, &y, &z);
    entries.push_back({{face_ids[i], Pack(x, y, z)}, static_cast<uint32_t>(i)});
  }
  tbb::parallel_sort(entries.begin(), entries.end(),
                     [](const Entry& a, const Entry& b) { return a.key < b.key; });
  // Cell keys of the distinct voxels, face by face (each face's run sorted by cell).
  std::vector<uint64_t> voxels;
  std::vector<uint32_t> starts;
  // Voxels of face f: [face_first[f], face_first[f + 1]) (faces without points: empty).
  std::vector<uint32_t> face_first(static_cast<size_t>(num_faces) + 2, 0);
  for (size_t i = 0; i < entries.size(); ++i) {
    if (i == 0 || !(entries[i].key == entries[i - 1].key)) {
      voxels.push_back(entries[i].key.cell);
      starts.push_back(static_cast<uint32_t>(i));
      ++face_first[static_cast<size_t>(entries[i].key.face) + 1];
    }
  }
  starts.push_back(static_cast<uint32_t>(entries.size()));
  for (size_t f = 1; f < face_first.size(); ++f) face_first[f] += face_first[f - 1];

  // The sample's own voxel column first: on a covered face it almost always holds a foot
  // within cell_mm, so the other columns are searched only near the coverage's edge. Whether
  // a sample is covered does not depend on the order in which its 27 voxels are searched.
  // hint: the foot that covered the previous sample of the triangle, tried first (the next
  // sample lies a fraction of a cell away, so it usually covers that one too).
  auto covered = [&](int face, const Eigen::Vector3d& s, const Eigen::Vector3d** hint) {
    const double r2 = cell_mm * cell_mm;
    if (*hint && (**hint - s).squaredNorm() <= r2) return true;
    int64_t x, y, z;
    cell_of(s, &x, &y, &z);
    const size_t first = face_first[static_cast<size_t>(face)];
    const size_t last = face_first[static_cast<size_t>(face) + 1];
    // Cells z - 1, z, z + 1 of one (x, y) column have consecutive keys (z is the low field,
    // and the mesh's corner margin keeps z - 1 >= 0): one search from `from`, then a walk.
    auto column = [&](int64_t cx, int64_t cy, size_t* from) {
      const uint64_t low = Pack(cx, cy, z - 1), high = low + 2;
      size_t v = GallopLowerBound(voxels, *from, last, low);
      *from = v;
      for (; v < last && voxels[v] <= high; ++v) {
        for (uint32_t e = starts[v]; e < starts[v + 1]; ++e) {
          if ((feet[entries[e].point] - s).squaredNorm() <= r2) {
            *hint = &feet[entries[e].point];
            return true;
          }
        }
      }
      return false;
    };
    size_t from = first;
    if (column(x, y, &from)) return true;
    // The other eight columns in increasing key order, each search starting where the
    // previous one ended (their keys are close: a short gallop, not a full bisection).
    from = first;
    for (int dx = -1; dx <= 1; ++dx) {
      for (int dy = -1; dy <= 1; ++dy) {
        if ((dx != 0 || dy != 0) && column(x + dx, y + dy, &from)) return true;
      }
    }
    return false;
  };

  std::vector<double> covered_area(out.area_mm2.size(), 0.0);
  std::vector<double> area(out.area_mm2.size(), 0.0);
  // Per triangle (parallel), summed per face afterwards in triangle order: deterministic.
  std::vector<double> tri_area(mesh.triangles.size(), 0.0), tri_covered(mesh.triangles.size(), 0.0);
  tbb::parallel_for(size_t{0}, mesh.triangles.size(), [&](size_t t) {
    const int face = mesh.triangle_face_id[t];
    if (face < 1 || face > num_faces) return;
    const Eigen::Vector3i& tri = mesh.triangles[t];
    const Eigen::Vector3d a = mesh.vertices[tri(0)], b = mesh.vertices[tri(1)], c = mesh.vertices[tri(2)];
    const double whole = mesh.TriangleArea(t);
    tri_area[t] = whole;
    if (!(whole > 0.0) || face_first[face] == face_first[face + 1]) return;  // no point on the face
    // Longest-edge bisection until no edge exceeds cell_mm; each piece counts with its area
    // when its centroid is covered. The pieces stay well shaped, so a sliver (a long thin
    // cylinder strip) costs as many samples as its area is worth, not its length squared.
    thread_local std::vector<Piece> stack;
    stack.assign(1, Piece{a, b, c, 0});
    double hit = 0.0;
    const Eigen::Vector3d* hint = nullptr;
    while (!stack.empty()) {
      const Piece q = stack.back();
      stack.pop_back();
      const double ab = (q.b - q.a).squaredNorm(), bc = (q.c - q.b).squaredNorm(), ca = (q.a - q.c).squaredNorm();
      const double longest = std::max({ab, bc, ca});
      if (longest <= cell_mm * cell_mm || q.depth >= kMaxDepth) {
        if (covered(face, (q.a + q.b + q.c) / 3.0, &hint)) hit += 0.5 * (q.b - q.a).cross(q.c - q.a).norm();
        continue;
      }
      // Rotate so that the longest edge is a-b, split it at its midpoint.
      const Piece r = longest == ab ? q : (longest == bc ? Piece{q.b, q.c, q.a, q.depth} : Piece{q.c, q.a, q.b, q.depth});
      const Eigen::Vector3d m = 0.5 * (r.a + r.b);
      stack.push_back({m, r.b, r.c, r.depth + 1});
      stack.push_back({r.a, m, r.c, r.depth + 1});
    }
    tri_covered[t] = hit;
  });
  for (size_t t = 0; t < mesh.triangles.size(); ++t) {
    const int face = mesh.triangle_face_id[t];
    if (face < 1 || face > num_faces) continue;
    area[face - 1] += tri_area[t];
    covered_area[face - 1] += tri_covered[t];
  }
  for (size_t f = 0; f < area.size(); ++f) {
    out.area_mm2[f] = area[f];
    out.coverage[f] = area[f] > 0.0 ? std::min(1.0, covered_area[f] / area[f]) : 0.0;
  }
  return out;
}

}  // namespace cadinspect
