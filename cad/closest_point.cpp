#include "cad/closest_point.h"

#include <embree3/rtcore.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <string>
#include <utility>

#include "common/logging.h"
#include "common/spatial_order.h"

namespace cadinspect {

Eigen::Vector3d ClosestPointOnTriangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                                       const Eigen::Vector3d& b, const Eigen::Vector3d& c,
                                       Eigen::Vector3d* barycentric) {
  // Ericson, Real-Time Collision Detection §5.1.5: Voronoi regions of vertices, edges, face.
  const Eigen::Vector3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0.0 && d2 <= 0.0) {
    *barycentric = {1.0, 0.0, 0.0};
    return a;
  }
  const Eigen::Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0.0 && d4 <= d3) {
    *barycentric = {0.0, 1.0, 0.0};
    return b;
  }
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) {
    const double v = d1 / (d1 - d3);
    *barycentric = {1.0 - v, v, 0.0};
    return a + v * ab;
  }
  const Eigen::Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0.0 && d5 <= d6) {
    *barycentric = {0.0, 0.0, 1.0};
    return c;
  }
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) {
    const double w = d2 / (d2 - d6);
    *barycentric = {1.0 - w, 0.0, w};
    return a + w * ac;
  }
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0) {
    const double w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
    *barycentric = {0.0, 1.0 - w, w};
    return b + w * (c - b);
  }
  const double denom = va + vb + vc;
  if (!(denom > 0.0)) {  // degenerate (zero-area) triangle that passed the edge tests
    *barycentric = {1.0, 0.0, 0.0};
    return a;
  }
  const double v = vb / denom, w = vc / denom;
  *barycentric = {1.0 - v - w, v, w};
  return a + v * ab + w * ac;
}

namespace {

// A triangle's vertices, packed for the point-query callback (one cache-friendly read
// instead of three indirect vertex loads).
struct PackedTriangle {
  PackedTriangle() {}  // user-provided: vector::resize leaves it for Build's parallel fill
  Eigen::Vector3d a, b, c;
  int face_id;
};

// A slab disc that contains a triangle, for a cheap lower bound on its distance: the
// triangle lies within height_mm of the plane through centre with unit normal, and within
// radius of centre along the plane. One cache line, read before the vertices.
struct alignas(64) TriangleBound {
  TriangleBound() {}  // as PackedTriangle's
  Eigen::Vector3d centre;
  Eigen::Vector3d normal;  // zero for a (near-)degenerate triangle: the bound is a sphere
  double radius;           // mm, grown by the rounding margin
  double height_mm;        // half thickness of the slab, mm, grown by the rounding margin
};

// The Embree scene and our double-precision mesh (named outside MeshIndex so the point-query
// callbacks below can use it).
struct EmbreeIndex {
  const Mesh& mesh;
  std::vector<PackedTriangle> packed;
  std::vector<TriangleBound> bounds;
  // First search radius of an unbounded Closest(): twice the median edge length. Points near
  // the surface (the usual query) are answered by this small search; the rest searches again
  // without a bound.
  double first_radius_mm = 0.0;
  RTCDevice device = nullptr;
  RTCScene scene = nullptr;
  // Embree stores float vertices relative to this centre (halves the float rounding error of
  // parts far from the origin); our distances are computed in double on mesh.vertices.
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  double radius_mm = 0.0;  // largest vertex distance from centre

  explicit EmbreeIndex(const Mesh& m) : mesh(m) {}
  ~EmbreeIndex() {
    if (scene) rtcReleaseScene(scene);
    if (device) rtcReleaseDevice(device);
  }
  // Added to every radius handed back to Embree, so that its float bounds can never cull a
  // triangle whose double distance is the true minimum: 16 float ulps of the coordinates.
  double Slack(const Eigen::Vector3d& p) const {
    return 16.0 * FLT_EPSILON * (radius_mm + (p - centre).norm());
  }
  RTCPointQuery MakeQuery(const Eigen::Vector3d& p, double radius) const {
    const Eigen::Vector3f q = (p - centre).cast<float>();
    RTCPointQuery query;
    query.x = q.x();
    query.y = q.y();
    query.z = q.z();
    query.time = 0.0f;
    query.radius = std::isfinite(radius) ? static_cast<float>(radius + Slack(p))
                                         : std::numeric_limits<float>::infinity();
    return query;
  }
  // True when triangle prim is certainly farther from p than limit: the distance from p to
  // its slab disc, sqrt(max(0, |h| - height)^2 + max(0, in-plane offset - radius)^2), is a
  // lower bound of the triangle's distance. This test rounds by a few ulps of the
  // coordinates and of the distance: covered by the margins grown into radius and height_mm
  // (1e-12 of the coordinates' magnitude) and by 1e-12 of limit, so that a triangle that
  // could win is never refused.
  bool FartherThan(unsigned int prim, const Eigen::Vector3d& p, double limit) const {
    const TriangleBound& t = bounds[prim];
    const Eigen::Vector3d pc = p - t.centre;
    const double h = t.normal.dot(pc);
    const double over = std::max(0.0, std::abs(h) - t.height_mm);
    const double limit2 = (1.0 + 1e-12) * (1.0 + 1e-12) * limit * limit;
    if (over * over > limit2) return true;  // the slab alone, without a square root
    const double offset2 = (pc - h * t.normal).squaredNorm();
    if (offset2 <= t.radius * t.radius) return false;
    const double along = std::sqrt(offset2) - t.radius;
    return over * over + along * along > limit2;
  }
  ClosestPointHit HitOn(unsigned int prim, const Eigen::Vector3d& p) const {
    const PackedTriangle& t = packed[prim];
    ClosestPointHit hit;
    hit.triangle = static_cast<int>(prim);
    hit.face_id = t.face_id;
    hit.point = ClosestPointOnTriangle(p, t.a, t.b, t.c, &hit.barycentric);
    hit.distance = (hit.point - p).norm();
    return hit;
  }
};

// A nearest-point search: the answer is the triangle of least squared distance (in double),
// the lowest triangle index on an exact tie, so that it depends neither on the traversal
// order nor on the hint. Candidates are compared by squared distance; the square root is
// taken only when one wins.
struct ClosestQuery {
  const EmbreeIndex* impl;
  Eigen::Vector3d p;
  double slack_mm;         // EmbreeIndex::Slack(p)
  double max_distance_mm;  // candidates farther than this are refused
  ClosestPointHit best;
  double best_distance2 = std::numeric_limits<double>::infinity();

  bool Offer(unsigned int prim) {
    const PackedTriangle& t = impl->packed[prim];
    Eigen::Vector3d barycentric;
    const Eigen::Vector3d x = ClosestPointOnTriangle(p, t.a, t.b, t.c, &barycentric);
    const double d2 = (x - p).squaredNorm();
    if (!(d2 < best_distance2 || (d2 == best_distance2 && static_cast<int>(prim) < best.triangle))) return false;
    const double d = std::sqrt(d2);
    if (d > max_distance_mm) return false;
    best = {static_cast<int>(prim), t.face_id, x, barycentric, d};
    best_distance2 = d2;
    return true;
  }
};

bool ClosestCallback(RTCPointQueryFunctionArguments* args) {
  auto* q = static_cast<ClosestQuery*>(args->userPtr);
  if (static_cast<int>(args->primID) == q->best.triangle) return false;  // the hint, already tried
  if (q->impl->FartherThan(args->primID, q->p, std::min(q->best.distance, q->max_distance_mm))) return false;
  if (!q->Offer(args->primID)) return false;
  const float radius = static_cast<float>(q->best.distance + q->slack_mm);
  if (radius < args->query->radius) {
    args->query->radius = radius;
    return true;
  }
  return false;
}

struct PerFaceQuery {
  const EmbreeIndex* impl;
  Eigen::Vector3d p;
  double radius_mm;
  std::vector<ClosestPointHit>* hits;
};

bool PerFaceCallback(RTCPointQueryFunctionArguments* args) {
  auto* q = static_cast<PerFaceQuery*>(args->userPtr);
  // The face's best so far bounds the search for it: a triangle farther than that cannot win.
  const int face_id = q->impl->packed[args->primID].face_id;
  ClosestPointHit* same = nullptr;
  for (ClosestPointHit& h : *q->hits) {
    if (h.face_id == face_id) {
      same = &h;
      break;
    }
  }
  const double limit = same ? std::min(q->radius_mm, same->distance) : q->radius_mm;
  if (q->impl->FartherThan(args->primID, q->p, limit)) return false;
  const ClosestPointHit hit = q->impl->HitOn(args->primID, q->p);
  if (hit.distance > q->radius_mm) return false;
  if (same) {
    if (hit.distance < same->distance) *same = hit;
  } else {
    q->hits->push_back(hit);
  }
  return false;
}

}  // namespace

struct MeshIndex::Impl : EmbreeIndex {
  using EmbreeIndex::EmbreeIndex;
};

MeshIndex::MeshIndex(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
MeshIndex::~MeshIndex() = default;

std::unique_ptr<MeshIndex> MeshIndex::Build(const Mesh& mesh, Status* status) {
  *status = Status::Ok();
  if (mesh.triangles.empty()) {
    *status = Status::InvalidInput("MeshIndex: the mesh has no triangles");
    return nullptr;
  }
  if (!mesh.triangle_face_id.empty() && mesh.triangle_face_id.size() != mesh.triangles.size()) {
    *status = Status::InvalidInput("MeshIndex: triangle_face_id has " +
                                   std::to_string(mesh.triangle_face_id.size()) + " entries for " +
                                   std::to_string(mesh.triangles.size()) + " triangles");
    return nullptr;
  }
  const int num_vertices = static_cast<int>(mesh.vertices.size());
  for (size_t t = 0; t < mesh.triangles.size(); ++t) {
    const Eigen::Vector3i& tri = mesh.triangles[t];
    if (tri.minCoeff() < 0 || tri.maxCoeff() >= num_vertices) {
      *status = Status::InvalidInput("MeshIndex: triangle " + std::to_string(t) +
                                     " refers to a vertex outside [0, " + std::to_string(num_vertices) + ")");
      return nullptr;
    }
  }
  for (size_t v = 0; v < mesh.vertices.size(); ++v) {
    if (!mesh.vertices[v].allFinite()) {
      *status = Status::InvalidInput("MeshIndex: vertex " + std::to_string(v) + " is not finite");
      return nullptr;
    }
  }
  auto impl = std::make_unique<Impl>(mesh);
  impl->centre = mesh.BoundingBox().center();
  for (const Eigen::Vector3d& v : mesh.vertices)
    impl->radius_mm = std::max(impl->radius_mm, (v - impl->centre).norm());
  // Not zeroed (the constructors do nothing): the parallel fill below writes every field of
  // these 144 bytes per triangle.
  impl->packed.resize(mesh.triangles.size());
  impl->bounds.resize(mesh.triangles.size());
  // Rounding margin of the distance bounds: 1e-12 of the coordinates' magnitude (the part's
  // size plus its offset from the origin), some 4000 ulps, far above the few ulps the bounds'
  // arithmetic can be off by.
  const double margin_mm = 1e-12 * (impl->radius_mm + impl->centre.norm());
  std::vector<double> edges(mesh.triangles.size());
  tbb::parallel_for(tbb::blocked_range<size_t>(0, mesh.triangles.size(), 4096), [&](const tbb::blocked_range<size_t>& r) {
    for (size_t t = r.begin(); t != r.end(); ++t) {
      const Eigen::Vector3i& tri = mesh.triangles[t];
      PackedTriangle& pt = impl->packed[t];
      pt.a = mesh.vertices[tri[0]];
      pt.b = mesh.vertices[tri[1]];
      pt.c = mesh.vertices[tri[2]];
      pt.face_id = mesh.triangle_face_id.empty() ? 0 : mesh.triangle_face_id[t];
      TriangleBound& bound = impl->bounds[t];
      bound.centre = (pt.a + pt.b + pt.c) / 3.0;
      const double radius =
          std::max({(pt.a - bound.centre).norm(), (pt.b - bound.centre).norm(), (pt.c - bound.centre).norm()});
      bound.radius = radius * (1.0 + 1e-12) + margin_mm;
      // The slab's normal is that of the triangle's plane, unless the triangle is so thin that
      // its normal is ill-conditioned (height over the longest edge below 1e-6 of that edge):
      // then a sphere. The slab is as thick as the computed vertices are off the computed
      // plane (twice), plus the margin.
      const Eigen::Vector3d cross = (pt.b - pt.a).cross(pt.c - pt.a);
      const double longest = std::max({(pt.b - pt.a).norm(), (pt.c - pt.a).norm(), (pt.c - pt.b).norm()});
      bound.normal = Eigen::Vector3d::Zero();
      bound.height_mm = 0.0;
      if (cross.norm() > 1e-6 * longest * longest) {
        bound.normal = cross.normalized();
        for (const Eigen::Vector3d* v : {&pt.a, &pt.b, &pt.c})
          bound.height_mm = std::max(bound.height_mm, std::abs(bound.normal.dot(*v - bound.centre)));
      }
      bound.height_mm = 2.0 * bound.height_mm + margin_mm;
      edges[t] = (pt.b - pt.a).norm();
    }
  });
  std::nth_element(edges.begin(), edges.begin() + edges.size() / 2, edges.end());
  impl->first_radius_mm = 2.0 * edges[edges.size() / 2];

  impl->device = rtcNewDevice(nullptr);
  if (!impl->device) {
    *status = Status::Internal("MeshIndex: Embree device creation failed (error " +
                               std::to_string(static_cast<int>(rtcGetDeviceError(nullptr))) + ")");
    return nullptr;
  }
  impl->scene = rtcNewScene(impl->device);
  rtcSetSceneBuildQuality(impl->scene, RTC_BUILD_QUALITY_HIGH);
  RTCGeometry geometry = rtcNewGeometry(impl->device, RTC_GEOMETRY_TYPE_TRIANGLE);
  auto* vertices = static_cast<float*>(rtcSetNewGeometryBuffer(
      geometry, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), mesh.vertices.size()));
  auto* indices = static_cast<unsigned int*>(rtcSetNewGeometryBuffer(
      geometry, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(unsigned int), mesh.triangles.size()));
  if (!vertices || !indices) {
    rtcReleaseGeometry(geometry);
    *status = Status::Internal("MeshIndex: Embree buffer allocation failed");
    return nullptr;
  }
  for (size_t v = 0; v < mesh.vertices.size(); ++v) {
    const Eigen::Vector3f f = (mesh.vertices[v] - impl->centre).cast<float>();
    vertices[3 * v] = f.x();
    vertices[3 * v + 1] = f.y();
    vertices[3 * v + 2] = f.z();
  }
  for (size_t t = 0; t < mesh.triangles.size(); ++t)
    for (int k = 0; k < 3; ++k) indices[3 * t + k] = static_cast<unsigned int>(mesh.triangles[t][k]);
  rtcCommitGeometry(geometry);
  rtcAttachGeometry(impl->scene, geometry);
  rtcReleaseGeometry(geometry);
  rtcCommitScene(impl->scene);
  const RTCError error = rtcGetDeviceError(impl->device);
  if (error != RTC_ERROR_NONE) {
    *status = Status::Internal("MeshIndex: Embree scene build failed (error " +
                               std::to_string(static_cast<int>(error)) + ")");
    return nullptr;
  }
  CI_LOG(kDebug) << "MeshIndex: " << mesh.triangles.size() << " triangles indexed";
  return std::unique_ptr<MeshIndex>(new MeshIndex(std::move(impl)));
}

const Mesh& MeshIndex::mesh() const { return impl_->mesh; }

ClosestPointHit MeshIndex::Closest(const Eigen::Vector3d& p, double max_distance_mm, int hint_triangle) const {
  if (!p.allFinite() || !(max_distance_mm >= 0.0)) return {};
  ClosestQuery query{impl_.get(), p, impl_->Slack(p), max_distance_mm, {}};
  // The hint's distance is an upper bound of the answer's.
  if (hint_triangle >= 0 && static_cast<size_t>(hint_triangle) < impl_->packed.size())
    query.Offer(static_cast<unsigned int>(hint_triangle));
  const double bound = std::min(max_distance_mm, query.best.distance);
  RTCPointQueryContext context;
  rtcInitPointQueryContext(&context);
  // A small first search when the bound is large: whatever it finds is the global minimum.
  const double first = std::min(bound, impl_->first_radius_mm);
  query.max_distance_mm = first;
  RTCPointQuery rtc_query = impl_->MakeQuery(p, first);
  rtcPointQuery(impl_->scene, &rtc_query, &context, ClosestCallback, &query);
  if (query.best.distance <= first || first >= bound) return query.best;
  query.max_distance_mm = bound;
  rtc_query = impl_->MakeQuery(p, bound);
  rtcPointQuery(impl_->scene, &rtc_query, &context, ClosestCallback, &query);
  return query.best;
}

void MeshIndex::ClosestBatch(const std::vector<Eigen::Vector3d>& points, double max_distance_mm,
                             std::vector<ClosestPointHit>* out) const {
  out->resize(points.size());
  const std::vector<uint32_t> order = SpatialOrder(points);
  // In spatial order the points and their answers are random accesses: gathered and
  // scattered block by block, in tight loops whose cache misses overlap, instead of one miss
  // stalling each query.
  constexpr size_t kBlock = 256;
  tbb::parallel_for(tbb::blocked_range<size_t>(0, points.size(), 4 * kBlock),
                    [&](const tbb::blocked_range<size_t>& range) {
                      Eigen::Vector3d block_points[kBlock];
                      ClosestPointHit block_hits[kBlock];
                      int hint = -1;  // the previous answer: a neighbour's nearest triangle
                      for (size_t begin = range.begin(); begin < range.end(); begin += kBlock) {
                        const size_t count = std::min(kBlock, range.end() - begin);
                        for (size_t k = 0; k < count; ++k) block_points[k] = points[order[begin + k]];
                        for (size_t k = 0; k < count; ++k) {
                          block_hits[k] = Closest(block_points[k], max_distance_mm, hint);
                          if (block_hits[k].found()) hint = block_hits[k].triangle;
                        }
                        for (size_t k = 0; k < count; ++k) (*out)[order[begin + k]] = block_hits[k];
                      }
                    });
}

void MeshIndex::ClosestPerFace(const Eigen::Vector3d& p, double radius_mm,
                               std::vector<ClosestPointHit>* hits) const {
  hits->clear();
  if (!p.allFinite() || !(radius_mm >= 0.0)) return;
  PerFaceQuery query{impl_.get(), p, radius_mm, hits};
  RTCPointQuery rtc_query = impl_->MakeQuery(p, radius_mm);
  RTCPointQueryContext context;
  rtcInitPointQueryContext(&context);
  rtcPointQuery(impl_->scene, &rtc_query, &context, PerFaceCallback, &query);
  std::sort(hits->begin(), hits->end(), [](const ClosestPointHit& a, const ClosestPointHit& b) {
    return a.distance < b.distance || (a.distance == b.distance && a.face_id < b.face_id);
  });
}

RayHit MeshIndex::Intersect(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction,
                            double t_min, double t_max) const {
  RayHit out;
  if (!origin.allFinite() || !direction.allFinite() || !(t_max > t_min)) return out;
  RTCRayHit rh;
  const Eigen::Vector3f o = (origin - impl_->centre).cast<float>();
  const Eigen::Vector3f d = direction.cast<float>();
  rh.ray.org_x = o.x();
  rh.ray.org_y = o.y();
  rh.ray.org_z = o.z();
  rh.ray.dir_x = d.x();
  rh.ray.dir_y = d.y();
  rh.ray.dir_z = d.z();
  rh.ray.tnear = static_cast<float>(std::max(0.0, t_min));
  rh.ray.tfar = std::isfinite(t_max) ? static_cast<float>(t_max) : std::numeric_limits<float>::infinity();
  rh.ray.time = 0.0f;
  rh.ray.mask = 0xFFFFFFFFu;
  rh.ray.id = 0;
  rh.ray.flags = 0;
  rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rh.hit.primID = RTC_INVALID_GEOMETRY_ID;
  rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  rtcIntersect1(impl_->scene, &context, &rh);
  if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return out;

  const unsigned int prim = rh.hit.primID;
  const Mesh& mesh = impl_->mesh;
  const Eigen::Vector3i& tri = mesh.triangles[prim];
  const Eigen::Vector3d& a = mesh.vertices[tri[0]];
  const Eigen::Vector3d& b = mesh.vertices[tri[1]];
  const Eigen::Vector3d& c = mesh.vertices[tri[2]];
  out.triangle = static_cast<int>(prim);
  out.face_id = mesh.triangle_face_id.empty() ? 0 : mesh.triangle_face_id[prim];
  // Refine in double on our own vertices: t from the triangle's plane, barycentrics of the
  // hit point (clamped: a float hit can land a rounding error outside the triangle).
  const Eigen::Vector3d n = (b - a).cross(c - a);
  const double dn = direction.dot(n);
  if (dn != 0.0) {
    out.t = (a - origin).dot(n) / dn;
    const Eigen::Vector3d x = origin + out.t * direction;
    const double area2 = n.squaredNorm();
    Eigen::Vector3d bary((b - x).cross(c - x).dot(n) / area2, (c - x).cross(a - x).dot(n) / area2, 0.0);
    bary[2] = 1.0 - bary[0] - bary[1];
    bary = bary.cwiseMax(0.0);
    out.barycentric = bary / bary.sum();
  } else {  // ray in the triangle's plane: keep Embree's float answer
    out.t = rh.ray.tfar;
    out.barycentric = {1.0 - rh.hit.u - rh.hit.v, rh.hit.u, rh.hit.v};
  }
  return out;
}

}  // namespace cadinspect
