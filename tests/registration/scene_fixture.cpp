#include "tests/registration/scene_fixture.h"

#include <cmath>
#include <numbers>

#include "cad/cad_reader.h"
#include "common/rng.h"
#include "tests/testing/testing.h"

namespace cadinspect::testing {

const std::vector<std::shared_ptr<const Mesh>>& SceneClutterModels() {
  static const std::vector<std::shared_ptr<const Mesh>> models = [] {
    std::vector<std::shared_ptr<const Mesh>> out;
    for (const char* path : {"realdata/occt-shape-stl-ascii/shape_ascii.stl", "realdata/occt-deflector-iges/occ22470_DEFLETTORE.igs"}) {
      const std::string full = SharedPath(path);
      if (full.empty()) return std::vector<std::shared_ptr<const Mesh>>{};
      CadModel model;
      CadReadSummary summary;
      CadReadOptions options;
      options.chord_tolerance_mm = 0.2;  // clutter: its shape, not its surface, matters
      const Status st = ReadCadModel(full, options, &model, &summary);
      EXPECT_TRUE(st.ok()) << st.ToString();
      if (!st.ok()) return std::vector<std::shared_ptr<const Mesh>>{};
      out.push_back(std::make_shared<const Mesh>(std::move(model.mesh)));
    }
    return out;
  }();
  return models;
}

CadModel ScaledMeshModel(const CadModel& part, double scale) {
  CadModel out;
  out.path = part.path;
  out.mesh = part.mesh;
  out.mesh.vertex_uv.clear();
  for (Eigen::Vector3d& v : out.mesh.vertices) v *= scale;
  for (const Face& f : part.faces) {
    Face g;
    g.id = f.id;
    g.name = f.name;
    g.type = f.type;
    g.area_mm2 = f.area_mm2 * scale * scale;
    out.faces.push_back(g);
  }
  return out;
}

SimulationOptions MakeSceneOptions(const CadModel& part, const std::vector<std::shared_ptr<const Mesh>>& clutter,
                                   double sigma_mm, uint64_t seed, double scale) {
  SimulationOptions o;
  SensorOptions& s = o.sensor;
  s.kind = SensorKind::kCamera;
  s.camera_columns = 200;
  s.camera_rows = 150;
  s.field_of_view_deg = 60.0;
  s.standoff_mm = 340.0 * scale;
  s.camera_tilt_deg = 35.0;  // obliquely, as a workcell camera: a side or two besides the top
  s.camera_frame = true;     // the points in the camera's frame, as a camera writes them
  s.depth_of_field_mm = 600.0 * scale;
  s.baseline_mm = 0.0;
  s.range_sigma_mm = sigma_mm;
  s.max_incidence_deg = 80.0;
  s.outlier_fraction = 0.0;
  s.keep_all_clutter = true;
  s.table = true;
  s.table_size_mm = Eigen::Vector2d(600.0, 450.0) * scale;
  o.seed = seed;
  o.pose_mode = PoseMode::kRandom;
  o.random_max_tilt_deg = 180.0;
  o.random_max_shift_mm = 50.0 * scale;
  // The part's footprint at its pose: clamps against its two x sides.
  const RigidTransform scan_from_cad = SimulationPose(o, part);
  Eigen::AlignedBox3d box;
  for (const Eigen::Vector3d& v : part.mesh.vertices) box.extend(scan_from_cad * v);
  const Eigen::Vector3d size = box.sizes();
  const double part_size = part.BoundingBox().diagonal().norm();
  for (double side : {-1.0, 1.0}) {
    ClampBox clamp;
    clamp.size_mm = Eigen::Vector3d(10.0 * scale, 0.25 * part_size, 0.3 * size.z() + 5.0 * scale);
    clamp.center_mm = Eigen::Vector2d(side * (0.5 * size.x() + 5.0 * scale), 0.0);
    s.clamps.push_back(clamp);
  }
  // Three other models at random directions, one part size or more from the part.
  Rng rng(seed * 7919 + 17);
  for (size_t k = 0; k < 3 && !clutter.empty(); ++k) {
    const Mesh& mesh = *clutter[k % clutter.size()];
    SceneObject object;
    object.path = "clutter " + std::to_string(k);
    object.scale = (0.8 + 0.4 * rng.Uniform()) * part_size / mesh.BoundingBox().diagonal().norm();
    const double angle = (static_cast<double>(k) + 0.6 * rng.Uniform()) * 2.0 * std::numbers::pi / 3.0;
    const double distance = (1.05 + 0.2 * rng.Uniform()) * part_size;
    object.center_mm = distance * Eigen::Vector2d(std::cos(angle), std::sin(angle));
    object.rotation_deg = Eigen::Vector3d(360.0 * rng.Uniform(), 360.0 * rng.Uniform(), 360.0 * rng.Uniform());
    s.objects.push_back(object);
    o.object_meshes.push_back(clutter[k % clutter.size()]);
  }
  return o;
}

}  // namespace cadinspect::testing
