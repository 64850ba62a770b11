// Speed of the geometric inner loop: closest point on the tessellation, exact
// point-to-NURBS projection after the seed, index build, the same projection on faces left to
// OpenCASCADE's evaluation (no exact NURBS form), side by side with OpenCASCADE's
// GeomAPI_ProjectPointOnSurf (default and tree/MIN) and ShapeAnalysis_Surface::NextValueOfUV
// (hinted with our seed) on the same points and the same NURBS surfaces, and the closest
// point on the tessellation side by side with Open3D's RaycastingScene when built with it.
//
// Model: NIST CTC-02 (664 faces) from ../shared/realdata when ReadCadModel reads it, else a
// 58-face part built from exact analytic and B-spline faces, tessellated to ~150 k triangles.
// Points: 1 M, on random tessellation triangles (area-weighted) moved up to 1 mm along the
// triangle normal. OpenCASCADE runs single-threaded on a subset (it is not thread-safe per
// object and is much slower); ours runs on all cores (TBB).

#include <GeomAPI_ProjectPointOnSurf.hxx>
#include <Geom_OffsetSurface.hxx>
#include <ShapeAnalysis_Surface.hxx>
#include <Standard_Failure.hxx>
#include <benchmark/benchmark.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <time.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <iostream>

#ifdef CADINSPECT_HAVE_OPEN3D
#include <open3d/core/Tensor.h>
#include <open3d/t/geometry/RaycastingScene.h>
#endif

#include "cad/analytic_faces.h"
#include "cad/cad_reader.h"
#include "cad/projection.h"
#include "common/rng.h"
#include "common/spatial_order.h"
#include "tests/cad/nurbs_test_surfaces.h"  // NurbsSurface -> Geom_BSplineSurface, random B-splines

namespace cadinspect {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr size_t kNumPoints = 1000000;

// 6 plate faces, 16 bosses (cylinder) with spherical caps, 16 tori, 4 cones, 8 B-spline
// patches: 58 faces.
CadModel BuildSyntheticPart(int cells_per_side) {
  Rng rng(7);
  CadModel model = MakeBoxModel({200, 200, 20}, 1);
  model.format = "analytic";
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 4; ++j) {
      AnalyticFrame f;
      f.origin = {-75.0 + 50 * i, -75.0 + 50 * j, 10};
      AddFace(&model, MakeCylinderFace(f, 8, {0, 2 * kPi}, {0, 15}));
      f.origin.z() += 15;
      AddFace(&model, MakeSphereFace(f, 8, {0, 2 * kPi}, {0, kPi / 2}));
      f.origin = {-75.0 + 50 * i, -75.0 + 50 * j, -10};
      AddFace(&model, MakeTorusFace(f, 14, 3, {0, 2 * kPi}, {kPi, 2 * kPi}));
    }
  }
  for (int k = 0; k < 4; ++k) {
    AnalyticFrame f;
    f.origin = {-50.0 + 33 * k, 0, 40};
    AddFace(&model, MakeConeFace(f, 0.35, {0, 2 * kPi}, {5, 25}));
  }
  for (int k = 0; k < 8; ++k) {
    Face face;
    face.type = SurfaceType::kBSpline;
    face.surface = testing::RandomSurface(rng, 3, 3, 8, 8, k % 2 == 1, false, 5.0);
    face.uv_domain = Eigen::AlignedBox2d(Eigen::Vector2d(face.surface->u_min(), face.surface->v_min()),
                                         Eigen::Vector2d(face.surface->u_max(), face.surface->v_max()));
    AddFace(&model, std::move(face));
  }
  TessellateUntrimmedFaces(&model, cells_per_side);
  return model;
}

struct BenchData {
  CadModel model;
  std::string source;
  double read_seconds = 0.0, tessellate_seconds = 0.0;
  std::vector<Eigen::Vector3d> points;
  std::unique_ptr<CadProjector> projector;
  std::vector<ClosestPointHit> seeds;
  std::vector<std::unique_ptr<PreparedFace>> prepared;
  std::vector<Handle(Geom_BSplineSurface)> occt;  // null where the conversion failed
};

BenchData* MakeData() {
  auto* data = new BenchData;
  const char* shared = std::getenv("CADINSPECT_SHARED_DIR");
  const std::string nist = std::string(shared ? shared : CADINSPECT_DEFAULT_SHARED_DIR) +
                           "/realdata/nist-ctc02-step/nist_ctc_02_asme1_rc.stp";
  CadReadSummary summary;
  const Status read = std::filesystem::exists(nist)
                          ? ReadCadModel(nist, CadReadOptions(), &data->model, &summary)
                          : Status::InvalidInput(nist + ": not found");
  if (read.ok()) {
    data->source = "NIST CTC-02 (" + summary.BriefReport() + ")";
    data->read_seconds = summary.read_seconds + summary.convert_seconds;
    data->tessellate_seconds = summary.tessellate_seconds;
  } else {
    std::cerr << "bench_cad_queries: " << read.ToString() << "; using the synthetic part\n";
    const auto t0 = std::chrono::steady_clock::now();
    data->model = BuildSyntheticPart(36);
    data->tessellate_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    data->source = "synthetic 58-face part";
  }
  const Mesh& mesh = data->model.mesh;
  // Area-weighted random triangles of faces with a surface, random barycentric point, offset
  // uniformly in [-1, 1] mm along the triangle normal.
  std::vector<double> cumulative;
  std::vector<int> triangles;
  double total = 0.0;
  for (size_t t = 0; t < mesh.num_triangles(); ++t) {
    if (!data->model.face(mesh.triangle_face_id[t]).has_exact_surface()) continue;
    total += mesh.TriangleArea(t);
    cumulative.push_back(total);
    triangles.push_back(static_cast<int>(t));
  }
  Rng rng(20261212);
  data->points.reserve(kNumPoints);
  while (data->points.size() < kNumPoints) {
    const double pick = rng.Uniform(0, total);
    const size_t k = std::lower_bound(cumulative.begin(), cumulative.end(), pick) - cumulative.begin();
    const int t = triangles[std::min(k, triangles.size() - 1)];
    const Eigen::Vector3i& tri = mesh.triangles[t];
    double a = rng.Uniform(), b = rng.Uniform();
    if (a + b > 1) {
      a = 1 - a;
      b = 1 - b;
    }
    const Eigen::Vector3d on = (1 - a - b) * mesh.vertices[tri[0]] + a * mesh.vertices[tri[1]] + b * mesh.vertices[tri[2]];
    data->points.push_back(on + rng.Uniform(-1, 1) * mesh.TriangleNormal(t));
  }
  Status status;
  data->projector = CadProjector::Build(data->model, ProjectionOptions(), &status);
  if (!data->projector) {
    std::cerr << "bench_cad_queries: " << status.ToString() << "\n";
    std::exit(1);
  }
  data->projector->index().ClosestBatch(data->points, kInf, &data->seeds);
  for (const Face& face : data->model.faces) {
    data->prepared.push_back(std::make_unique<PreparedFace>(face));
    Handle(Geom_BSplineSurface) occt;
    if (face.surface) {
      try {
        occt = testing::ToOcct(*face.surface);
      } catch (const Standard_Failure&) {
        occt.Nullify();
      }
    }
    data->occt.push_back(occt);
  }
  std::cerr << "bench_cad_queries: model " << data->source << ": " << data->model.faces.size() << " faces, "
            << mesh.num_triangles() << " triangles, chord " << data->model.chord_tolerance_mm << " mm\n";
  return data;
}

BenchData& Data() {
  static BenchData* data = MakeData();
  return *data;
}

// CPU seconds of the whole process (all threads): the machine is shared, so besides the
// wall-clock rate each benchmark reports items per CPU-second ("per_core"); on an otherwise
// idle 2-core machine the wall-clock rate of a parallel loop approaches 2x that.
double ProcessCpuSeconds() {
  timespec ts;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

void SetPerCore(benchmark::State& state, double cpu_start, double items) {
  state.counters["per_core"] = benchmark::Counter(items / (ProcessCpuSeconds() - cpu_start));
}

void BM_IndexBuild(benchmark::State& state) {
  const BenchData& d = Data();
  const double cpu0 = ProcessCpuSeconds();
  for (auto _ : state) {
    Status status;
    auto index = MeshIndex::Build(d.model.mesh, &status);
    benchmark::DoNotOptimize(index.get());
  }
  state.counters["triangles"] = static_cast<double>(d.model.mesh.num_triangles());
  state.counters["tessellate_s"] = d.tessellate_seconds;
  state.counters["cpu_s"] = (ProcessCpuSeconds() - cpu0) / static_cast<double>(state.iterations());
}
BENCHMARK(BM_IndexBuild)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);

// Arg: search radius in mm, 0 = unlimited.
void BM_ClosestPointBatch(benchmark::State& state) {
  const BenchData& d = Data();
  const double radius = state.range(0) > 0 ? static_cast<double>(state.range(0)) : kInf;
  std::vector<ClosestPointHit> hits;
  const double cpu0 = ProcessCpuSeconds();
  for (auto _ : state) d.projector->index().ClosestBatch(d.points, radius, &hits);
  state.SetItemsProcessed(state.iterations() * d.points.size());
  SetPerCore(state, cpu0, static_cast<double>(state.iterations() * d.points.size()));
}
BENCHMARK(BM_ClosestPointBatch)->Arg(0)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(10);

// The Morton sort every batch query starts with (part of BM_ClosestPointBatch's time).
void BM_SpatialOrder(benchmark::State& state) {
  const BenchData& d = Data();
  const double cpu0 = ProcessCpuSeconds();
  for (auto _ : state) benchmark::DoNotOptimize(SpatialOrder(d.points).data());
  state.SetItemsProcessed(state.iterations() * d.points.size());
  SetPerCore(state, cpu0, static_cast<double>(state.iterations() * d.points.size()));
}
BENCHMARK(BM_SpatialOrder)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(10);

#ifdef CADINSPECT_HAVE_OPEN3D
// Open3D's RaycastingScene::ComputeClosestPoints (Embree 3 point queries in float32, all
// cores) on the same triangles and points as BM_ClosestPointBatch/0; Arg 1: the points
// handed over in our SpatialOrder (its cache locality, sort not timed). Counters: its scene
// build (first query included, where it commits the BVH), the largest difference of its
// distances from ours and the share of points where that exceeds 1 um (float32 arithmetic
// on long thin facets, e.g. the 300 mm cylinder strips of NIST CTC-02).
void BM_Open3dClosestPoints(benchmark::State& state) {
  namespace o3c = open3d::core;
  const BenchData& d = Data();
  const Mesh& mesh = d.model.mesh;
  std::vector<float> vertices, queries;
  std::vector<uint32_t> triangles;
  for (const Eigen::Vector3d& v : mesh.vertices)
    for (int k = 0; k < 3; ++k) vertices.push_back(static_cast<float>(v[k]));
  for (const Eigen::Vector3i& t : mesh.triangles)
    for (int k = 0; k < 3; ++k) triangles.push_back(static_cast<uint32_t>(t[k]));
  const std::vector<uint32_t> order = state.range(0) ? SpatialOrder(d.points) : std::vector<uint32_t>();
  for (size_t j = 0; j < d.points.size(); ++j)
    for (int k = 0; k < 3; ++k) queries.push_back(static_cast<float>(d.points[order.empty() ? j : order[j]][k]));
  const o3c::Tensor vertex_tensor(vertices, {static_cast<int64_t>(mesh.vertices.size()), 3}, o3c::Float32);
  const o3c::Tensor triangle_tensor(triangles, {static_cast<int64_t>(mesh.triangles.size()), 3}, o3c::UInt32);
  const o3c::Tensor query_tensor(queries, {static_cast<int64_t>(d.points.size()), 3}, o3c::Float32);
  const auto t0 = std::chrono::steady_clock::now();
  open3d::t::geometry::RaycastingScene scene;
  scene.AddTriangles(vertex_tensor, triangle_tensor);
  scene.ComputeClosestPoints(query_tensor.Slice(0, 0, 1));
  const double build_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::unordered_map<std::string, o3c::Tensor> result;
  const double cpu0 = ProcessCpuSeconds();
  for (auto _ : state) result = scene.ComputeClosestPoints(query_tensor);
  state.SetItemsProcessed(state.iterations() * d.points.size());
  SetPerCore(state, cpu0, static_cast<double>(state.iterations() * d.points.size()));
  // d.seeds holds our answers for these points (BenchData).
  const float* feet = result["points"].Contiguous().GetDataPtr<float>();
  double max_diff = 0.0;
  size_t off = 0;
  for (size_t j = 0; j < d.points.size(); ++j) {
    const size_t k = order.empty() ? j : order[j];
    const Eigen::Vector3d foot(feet[3 * j], feet[3 * j + 1], feet[3 * j + 2]);
    const double diff = std::abs((foot - d.points[k]).norm() - d.seeds[k].distance);
    max_diff = std::max(max_diff, diff);
    off += diff > 1e-3;
  }
  state.counters["build_s"] = build_s;
  state.counters["max_|d-ours|_mm"] = max_diff;
  state.counters["off_by_1um_%"] = 100.0 * static_cast<double>(off) / static_cast<double>(d.points.size());
}
BENCHMARK(BM_Open3dClosestPoints)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(5);
#endif

// Exact projection from the tessellation seed (seed query excluded), all cores.
void BM_ProjectAfterSeed(benchmark::State& state) {
  const BenchData& d = Data();
  std::vector<SurfaceProjection> out(d.points.size());
  const ProjectionOptions options;
  const double cpu0 = ProcessCpuSeconds();
  for (auto _ : state) {
    tbb::parallel_for(tbb::blocked_range<size_t>(0, d.points.size(), 256), [&](const tbb::blocked_range<size_t>& r) {
      for (size_t k = r.begin(); k != r.end(); ++k) {
        const ClosestPointHit& hit = d.seeds[k];
        out[k] = ProjectOntoFace(*d.prepared[hit.face_id - 1], d.points[k], d.projector->SeedUv(hit), options);
      }
    });
  }
  size_t converged = 0, iterations = 0;
  for (const SurfaceProjection& p : out) {
    converged += p.converged;
    iterations += p.iterations;
  }
  state.SetItemsProcessed(state.iterations() * d.points.size());
  SetPerCore(state, cpu0, static_cast<double>(state.iterations() * d.points.size()));
  state.counters["converged_%"] = 100.0 * converged / out.size();
  state.counters["mean_iter"] = static_cast<double>(iterations) / out.size();
}
BENCHMARK(BM_ProjectAfterSeed)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);

// Seed query + projection + neighbour-face fallback: CadProjector::ProjectBatch.
void BM_ProjectEndToEnd(benchmark::State& state) {
  const BenchData& d = Data();
  std::vector<SurfaceProjection> out;
  const double cpu0 = ProcessCpuSeconds();
  for (auto _ : state) d.projector->ProjectBatch(d.points, kInf, &out);
  size_t boundary = 0;
  for (const SurfaceProjection& p : out) boundary += p.on_boundary;
  state.SetItemsProcessed(state.iterations() * d.points.size());
  SetPerCore(state, cpu0, static_cast<double>(state.iterations() * d.points.size()));
  state.counters["on_boundary_%"] = 100.0 * boundary / out.size();
}
BENCHMARK(BM_ProjectEndToEnd)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);

// The model with every NURBS face left to OpenCASCADE's evaluation instead, as the reader does
// for a face with no exact NURBS form: the same surface and parameters as a Geom_BSplineSurface
// (kind 0), or an offset by 0 mm of it (kind 1: what an offset face costs, the basis's third
// derivatives and the normal's; the geometry stays the same, so do the points and seeds).
struct OcctPathData {
  CadModel model;
  std::vector<std::unique_ptr<PreparedFace>> prepared;
  std::unique_ptr<CadProjector> projector;
};

OcctPathData& OcctPath(int kind) {
  static OcctPathData* data[2] = {nullptr, nullptr};
  if (data[kind]) return *data[kind];
  const BenchData& d = Data();
  data[kind] = new OcctPathData;
  OcctPathData& o = *data[kind];
  o.model = d.model;
  for (size_t k = 0; k < o.model.faces.size(); ++k) {
    Face& face = o.model.faces[k];
    if (!face.surface || d.occt[k].IsNull()) continue;
    Handle(Geom_Surface) surface(d.occt[k].get());
    if (kind == 1) surface = new Geom_OffsetSurface(d.occt[k], 0.0, /*isNotCheckC0=*/true);
    face.occt_surface.emplace(surface);
    face.surface.reset();
  }
  for (const Face& face : o.model.faces) o.prepared.push_back(std::make_unique<PreparedFace>(face));
  Status status;
  o.projector = CadProjector::Build(o.model, ProjectionOptions(), &status);
  return o;
}

// Exact projection from the tessellation seed on faces evaluated by OpenCASCADE (Arg 0:
// B-spline, 1: offset), all cores, on the first 200 k points.
void BM_ProjectAfterSeedOcctPath(benchmark::State& state) {
  const BenchData& d = Data();
  const OcctPathData& o = OcctPath(static_cast<int>(state.range(0)));
  const size_t n = 200000;
  std::vector<SurfaceProjection> out(n);
  const ProjectionOptions options;
  const double cpu0 = ProcessCpuSeconds();
  for (auto _ : state) {
    tbb::parallel_for(tbb::blocked_range<size_t>(0, n, 256), [&](const tbb::blocked_range<size_t>& r) {
      for (size_t k = r.begin(); k != r.end(); ++k) {
        const ClosestPointHit& hit = d.seeds[k];
        out[k] = ProjectOntoFace(*o.prepared[hit.face_id - 1], d.points[k], o.projector->SeedUv(hit), options);
      }
    });
  }
  size_t converged = 0, iterations = 0;
  for (const SurfaceProjection& p : out) {
    converged += p.converged;
    iterations += p.iterations;
  }
  state.SetItemsProcessed(state.iterations() * n);
  SetPerCore(state, cpu0, static_cast<double>(state.iterations() * n));
  state.counters["converged_%"] = 100.0 * converged / out.size();
  state.counters["mean_iter"] = static_cast<double>(iterations) / out.size();
}
BENCHMARK(BM_ProjectAfterSeedOcctPath)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);

// CadProjector::ProjectBatch on those faces (seed query, projection, neighbour fallback), with
// the largest difference of the distances from the NURBS path's on the same points.
void BM_ProjectEndToEndOcctPath(benchmark::State& state) {
  const BenchData& d = Data();
  const OcctPathData& o = OcctPath(static_cast<int>(state.range(0)));
  const std::vector<Eigen::Vector3d> points(d.points.begin(), d.points.begin() + 200000);
  std::vector<SurfaceProjection> out, nurbs;
  const double cpu0 = ProcessCpuSeconds();
  for (auto _ : state) o.projector->ProjectBatch(points, kInf, &out);
  state.SetItemsProcessed(state.iterations() * points.size());
  SetPerCore(state, cpu0, static_cast<double>(state.iterations() * points.size()));
  d.projector->ProjectBatch(points, kInf, &nurbs);
  double max_diff = 0.0;
  for (size_t k = 0; k < points.size(); ++k)
    max_diff = std::max(max_diff, std::abs(out[k].signed_distance_mm - nurbs[k].signed_distance_mm));
  state.counters["max_|d-nurbs|_mm"] = max_diff;
}
BENCHMARK(BM_ProjectEndToEndOcctPath)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);

// Ours, one thread, on the same subset the OpenCASCADE benchmarks use.
void BM_ProjectAfterSeedOneThread(benchmark::State& state) {
  const BenchData& d = Data();
  const size_t n = static_cast<size_t>(state.range(0));
  const ProjectionOptions options;
  const double cpu0 = ProcessCpuSeconds();
  for (auto _ : state) {
    for (size_t k = 0; k < n; ++k) {
      const ClosestPointHit& hit = d.seeds[k];
      benchmark::DoNotOptimize(ProjectOntoFace(*d.prepared[hit.face_id - 1], d.points[k], d.projector->SeedUv(hit), options));
    }
  }
  state.SetItemsProcessed(state.iterations() * n);
  SetPerCore(state, cpu0, static_cast<double>(state.iterations() * n));
}
BENCHMARK(BM_ProjectAfterSeedOneThread)->Arg(100000)->Unit(benchmark::kMillisecond)->UseRealTime();

// GeomAPI_ProjectPointOnSurf constructed per point (OCCT's default use), one thread.
void BM_OcctProjectDefault(benchmark::State& state) {
  const BenchData& d = Data();
  const size_t n = static_cast<size_t>(state.range(0));
  const double cpu0 = ProcessCpuSeconds();
  for (auto _ : state) {
    for (size_t k = 0; k < n; ++k) {
      const int face = d.seeds[k].face_id;
      const Handle(Geom_BSplineSurface)& s = d.occt[face - 1];
      if (s.IsNull()) continue;
      const Eigen::Vector3d& p = d.points[k];
      const Eigen::AlignedBox2d& box = d.prepared[face - 1]->domain();
      GeomAPI_ProjectPointOnSurf proj(gp_Pnt(p.x(), p.y(), p.z()), s, box.min().x(), box.max().x(), box.min().y(),
                                      box.max().y());
      if (proj.NbPoints() > 0) benchmark::DoNotOptimize(proj.LowerDistance());
    }
  }
  state.SetItemsProcessed(state.iterations() * n);
  SetPerCore(state, cpu0, static_cast<double>(state.iterations() * n));
}
BENCHMARK(BM_OcctProjectDefault)->Arg(20000)->Unit(benchmark::kMillisecond)->UseRealTime();

// GeomAPI_ProjectPointOnSurf initialised once per face with the tree algorithm, MIN only.
void BM_OcctProjectTreeMin(benchmark::State& state) {
  const BenchData& d = Data();
  const size_t n = static_cast<size_t>(state.range(0));
  std::vector<std::unique_ptr<GeomAPI_ProjectPointOnSurf>> per_face(d.model.faces.size());
  const double cpu0 = ProcessCpuSeconds();
  for (auto _ : state) {
    for (size_t k = 0; k < n; ++k) {
      const int face = d.seeds[k].face_id;
      if (d.occt[face - 1].IsNull()) continue;
      auto& proj = per_face[face - 1];
      if (!proj) {
        const Eigen::AlignedBox2d& box = d.prepared[face - 1]->domain();
        proj = std::make_unique<GeomAPI_ProjectPointOnSurf>();
        proj->Init(d.occt[face - 1], box.min().x(), box.max().x(), box.min().y(), box.max().y(), Extrema_ExtAlgo_Tree);
        proj->SetExtremaFlag(Extrema_ExtFlag_MIN);
      }
      const Eigen::Vector3d& p = d.points[k];
      proj->Perform(gp_Pnt(p.x(), p.y(), p.z()));
      if (proj->NbPoints() > 0) benchmark::DoNotOptimize(proj->LowerDistance());
    }
  }
  state.SetItemsProcessed(state.iterations() * n);
  SetPerCore(state, cpu0, static_cast<double>(state.iterations() * n));
}
BENCHMARK(BM_OcctProjectTreeMin)->Arg(100000)->Unit(benchmark::kMillisecond)->UseRealTime();

// ShapeAnalysis_Surface::NextValueOfUV with our tessellation seed as the hint, one thread.
void BM_OcctShapeAnalysisHinted(benchmark::State& state) {
  const BenchData& d = Data();
  const size_t n = static_cast<size_t>(state.range(0));
  std::vector<Handle(ShapeAnalysis_Surface)> per_face(d.model.faces.size());
  const double cpu0 = ProcessCpuSeconds();
  for (auto _ : state) {
    for (size_t k = 0; k < n; ++k) {
      const int face = d.seeds[k].face_id;
      if (d.occt[face - 1].IsNull()) continue;
      if (per_face[face - 1].IsNull()) per_face[face - 1] = new ShapeAnalysis_Surface(d.occt[face - 1]);
      const Eigen::Vector2d seed = d.projector->SeedUv(d.seeds[k]);
      const Eigen::Vector3d& p = d.points[k];
      benchmark::DoNotOptimize(per_face[face - 1]->NextValueOfUV(gp_Pnt2d(seed.x(), seed.y()), gp_Pnt(p.x(), p.y(), p.z()), 1e-7));
    }
  }
  state.SetItemsProcessed(state.iterations() * n);
  SetPerCore(state, cpu0, static_cast<double>(state.iterations() * n));
}
BENCHMARK(BM_OcctShapeAnalysisHinted)->Arg(100000)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace cadinspect
