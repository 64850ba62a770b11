#include "tests/reports/synthetic_result.h"

#include <cmath>

#include "common/rng.h"
#include "inspect/inspection.h"
#include "inspect/tolerance_spec.h"

namespace cadinspect::testing {
namespace {

constexpr double kLength = 200.0, kWidth = 100.0, kHeight = 20.0;

// Adds a quad (counter-clockwise seen from outside) as one plane face.
void AddFace(CadModel* model, const std::string& name, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
             const Eigen::Vector3d& c, const Eigen::Vector3d& d) {
  Face face;
  face.id = static_cast<int>(model->faces.size()) + 1;
  face.name = name;
  face.type = SurfaceType::kPlane;
  face.area_mm2 = (b - a).norm() * (d - a).norm();
  for (const Eigen::Vector3d* p : {&a, &b, &c, &d}) face.bbox.extend(*p);
  Primitive prim;
  prim.origin = a;
  prim.axis = (b - a).cross(d - a).normalized();
  face.primitive = prim;
  model->faces.push_back(face);
  Mesh& m = model->mesh;
  const int base = static_cast<int>(m.vertices.size());
  m.vertices.insert(m.vertices.end(), {a, b, c, d});
  m.triangles.push_back({base, base + 1, base + 2});
  m.triangles.push_back({base, base + 2, base + 3});
  m.triangle_face_id.insert(m.triangle_face_id.end(), {face.id, face.id});
}

}  // namespace

SyntheticPart MakeSyntheticPart(int nx, int ny, size_t num_points, double sigma_mm, uint64_t seed) {
  SyntheticPart part;
  CadModel& model = part.model;
  model.path = "fixtures/synthetic/plate_" + std::to_string(nx * ny) + ".step";
  model.format = "step";
  const double tx = kLength / nx, ty = kWidth / ny;
  for (int j = 0; j < ny; ++j) {
    for (int i = 0; i < nx; ++i) {
      const double x0 = i * tx, y0 = j * ty;
      AddFace(&model, "top tile " + std::to_string(j + 1) + "." + std::to_string(i + 1), {x0, y0, 0},
              {x0 + tx, y0, 0}, {x0 + tx, y0 + ty, 0}, {x0, y0 + ty, 0});
    }
  }
  const double z0 = -kHeight;
  AddFace(&model, "side -y", {0, 0, z0}, {kLength, 0, z0}, {kLength, 0, 0}, {0, 0, 0});
  AddFace(&model, "side +x", {kLength, 0, z0}, {kLength, kWidth, z0}, {kLength, kWidth, 0}, {kLength, 0, 0});
  AddFace(&model, "side +y", {kLength, kWidth, z0}, {0, kWidth, z0}, {0, kWidth, 0}, {kLength, kWidth, 0});
  AddFace(&model, "side -x", {0, kWidth, z0}, {0, 0, z0}, {0, 0, 0}, {0, kWidth, 0});
  AddFace(&model, "bottom", {0, 0, z0}, {0, kWidth, z0}, {kLength, kWidth, z0}, {kLength, 0, z0});
  const int num_tiles = nx * ny;
  const int bottom = num_tiles + 5;
  part.bump_face = std::min(num_tiles, 2 + nx);  // second row, second tile when there is one
  part.dent_face = num_tiles == part.bump_face ? num_tiles - 1 : num_tiles;

  // Points: area-weighted over tiles and sides (the bottom is not seen), one at a time.
  Rng rng(seed);
  std::vector<double> cumulative;
  double total = 0.0;
  for (const Face& f : model.faces) {
    total += f.id == bottom ? 0.0 : f.area_mm2;
    cumulative.push_back(total);
  }
  std::vector<Eigen::Vector3d> points(num_points);
  Labelling labelling;
  labelling.labels.resize(num_points);
  for (size_t k = 0; k < num_points; ++k) {
    const double pick = rng.Uniform() * total;
    const size_t fi = static_cast<size_t>(std::lower_bound(cumulative.begin(), cumulative.end(), pick) -
                                          cumulative.begin());
    const Face& face = model.faces[std::min(fi, model.faces.size() - 1)];
    const Eigen::Vector3i& tri = model.mesh.triangles[2 * (face.id - 1)];
    const Eigen::Vector3d a = model.mesh.vertices[tri[0]], b = model.mesh.vertices[tri[1]],
                          d = model.mesh.vertices[tri[0] + 3];
    const double u = rng.Uniform(), v = rng.Uniform();
    const Eigen::Vector3d foot = a + u * (b - a) + v * (d - a);
    const Eigen::Vector3d n = face.primitive->axis;
    double dev = rng.Normal(0.0, sigma_mm);
    const double r2 = (u - 0.5) * (u - 0.5) + (v - 0.5) * (v - 0.5);
    if (face.id == part.bump_face) dev += 0.3 * std::exp(-r2 / 0.02);
    if (face.id == part.dent_face) dev -= 0.3 * std::exp(-r2 / 0.02);
    if (rng.Uniform() < 0.005) dev = (rng.Uniform() < 0.5 ? -1 : 1) * rng.Uniform(1.5, 3.0);  // gross outlier
    points[k] = foot + dev * n;
    PointLabel& label = labelling.labels[k];
    label.face_id = face.id;
    label.nearest_face_id = face.id;
    label.reason = LabelReason::kLabelled;
    label.foot = foot;
    label.signed_distance_mm = dev;
    label.surface_normal = n;
  }

  ToleranceSpec spec;
  spec.name = "synthetic plate spec rev A";
  spec.source = "fixtures/synthetic/tolerances.yaml";
  FaceTolerance not_inspected;
  not_inspected.id = bottom;
  not_inspected.inspect = false;
  FaceTolerance tight;
  tight.id = 1;
  tight.lower_mm = -0.05;
  tight.upper_mm = 0.08;
  tight.form.flatness_mm = 0.2;
  spec.faces = {tight, not_inspected};

  RegistrationSummary reg;
  reg.termination = RegistrationSummary::Termination::kConverged;
  reg.num_points = reg.num_finite_points = num_points;
  reg.num_inliers = static_cast<size_t>(0.985 * num_points);
  reg.inlier_fraction = 0.985;
  reg.rms_residual_mm = sigma_mm * 1.02;
  reg.median_residual_mm = sigma_mm * 0.67;
  reg.lmeds_median_mm = sigma_mm * 0.68;
  reg.iterations = 23;
  reg.exact_surface = true;
  reg.rotation_sigma_deg = 0.0004;
  reg.translation_sigma_mm = 0.0006;
  reg.outlier_free_trial_probability = 0.9999;
  SegmentationSummary seg;
  seg.termination = SegmentationSummary::Termination::kSuccess;
  seg.points = seg.labelled = static_cast<int>(num_points);
  for (const Face& f : model.faces) {
    FaceSegmentationStats s;
    s.face_id = f.id;
    s.area_mm2 = f.area_mm2;
    s.coverage = f.id == bottom ? 0.0 : 0.93;
    seg.faces.push_back(s);
  }
  InspectionOptions options;
  InspectionResult& result = part.result;
  const Status status = InspectLabelledPoints(options, model, spec, points, labelling, reg, seg, &result);
  (void)status;  // tests check result.faces; a failure shows as an empty result
  result.inputs.cad_path = model.path;
  result.inputs.scan_path = "fixtures/synthetic/scan_" + std::to_string(num_points) + ".ply";
  result.inputs.tolerance_path = spec.source;
  result.inputs.spec_name = spec.name;
  result.inputs.scan_points = static_cast<int64_t>(num_points);
  result.inputs.cad_faces = static_cast<int>(model.faces.size());
  result.inputs.date_utc = "2026-12-12T09:00:00Z";
  result.inputs.program_version = "0.1.0";
  result.inputs.seed = seed;
  return part;
}

}  // namespace cadinspect::testing
