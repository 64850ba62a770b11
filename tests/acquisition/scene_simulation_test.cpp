// The simulator's scene support: a camera-like sensor (one ray per pixel) over a bounded
// table, other models standing on it, mixed pixels, output in the camera frame.
#include <cmath>

#include "acquisition/simulator.h"
#include "tests/testing/testing.h"

namespace cadinspect {
namespace {

// A cube mesh of edge size_mm on z = 0 (outward normals).
std::shared_ptr<Mesh> Cube(double size_mm) {
  auto mesh = std::make_shared<Mesh>();
  for (int k = 0; k < 8; ++k) {
    mesh->vertices.emplace_back(k & 1 ? size_mm : 0.0, k & 2 ? size_mm : 0.0, k & 4 ? size_mm : 0.0);
  }
  const int faces[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& f : faces) {
    mesh->triangles.emplace_back(f[0], f[1], f[2]);
    mesh->triangles.emplace_back(f[0], f[2], f[3]);
  }
  return mesh;
}

// The part: a 40 mm cube centred on the machine origin (one mesh face).
CadModel CubePart() {
  CadModel m;
  m.mesh = *Cube(40.0);
  for (Eigen::Vector3d& v : m.mesh.vertices) v -= Eigen::Vector3d(20.0, 20.0, 0.0);
  m.faces.resize(1);
  m.faces[0].id = 1;
  m.mesh.triangle_face_id.assign(m.mesh.num_triangles(), 1);
  return m;
}

SimulationOptions CameraOptions() {
  SimulationOptions o;
  SensorOptions& s = o.sensor;
  s.kind = SensorKind::kCamera;
  s.camera_columns = 120;
  s.camera_rows = 90;
  s.field_of_view_deg = 50.0;
  s.standoff_mm = 300.0;
  s.depth_of_field_mm = 400.0;
  s.baseline_mm = 0.0;
  s.range_sigma_mm = 0.5;
  s.table = true;
  s.table_size_mm = Eigen::Vector2d(200.0, 150.0);
  s.keep_all_clutter = true;
  return o;
}

TEST(SceneSimulation, CameraSeesTablePartAndObject) {
  const CadModel part = CubePart();
  SimulationOptions o = CameraOptions();
  SceneObject cube;
  cube.path = "cube";
  cube.center_mm = Eigen::Vector2d(60.0, 0.0);  // footprint centre: x in [45, 75]
  o.sensor.objects.push_back(cube);
  o.object_meshes.push_back(Cube(30.0));
  Scan scan;
  ScanTruth truth;
  const SimulationSummary s = RunSimulation(o, part, &scan, &truth);
  ASSERT_TRUE(s.ok()) << s.message;
  // Every ray of the 120 x 90 grid hits: part, table or cube (the table fills the view).
  EXPECT_LE(scan.size(), 120u * 90u);
  size_t table = 0, cube_top = 0, part_points = 0;
  for (size_t i = 0; i < scan.size(); ++i) {
    const Eigen::Vector3d& p = scan.points[i];
    if (truth.points[i].kind == PointKind::kSurface) {
      ++part_points;
      // On the cube's top (z = 40; the identity pose) within 5 sigma of the range noise.
      const Eigen::Vector3d q = truth.cad_from_scan * p;
      if (q.z() > 35.0) EXPECT_NEAR(q.z(), 40.0, 5 * 0.5 * 1.2);
      continue;
    }
    ASSERT_EQ(truth.points[i].kind, PointKind::kClutter);
    // The table at the cube's foot (z = 0), or the other cube's top 30 mm above it.
    if (std::abs(p.z()) < 3.0) ++table;
    if (std::abs(p.z() - 30.0) < 3.0 && p.x() > 40.0 && p.x() < 80.0) ++cube_top;
    EXPECT_LE(std::abs(p.x()), 100.0 + 5.0);
    EXPECT_LE(std::abs(p.y()), 75.0 + 5.0);
  }
  EXPECT_GT(part_points, 300u);  // the 40 mm top alone spans ~17 x 17 pixels
  EXPECT_GT(table, 2000u);
  EXPECT_GT(cube_top, 100u);
}

// The camera frame is the machine frame moved by the camera's pose: the same points, and a
// truth pose that still maps them onto the part.
TEST(SceneSimulation, CameraFrameOutputIsTheSameScene) {
  const CadModel part = CubePart();
  SimulationOptions o = CameraOptions();
  o.sensor.camera_tilt_deg = 20.0;
  Scan machine, camera;
  ScanTruth tm, tc;
  ASSERT_TRUE(RunSimulation(o, part, &machine, &tm).ok());
  o.sensor.camera_frame = true;
  ASSERT_TRUE(RunSimulation(o, part, &camera, &tc).ok());
  ASSERT_EQ(machine.size(), camera.size());
  for (size_t i = 0; i < machine.size(); ++i) {
    EXPECT_THAT(tc.cad_from_scan * camera.points[i], EigenNear(tm.cad_from_scan * machine.points[i], 1e-9));
  }
  // The camera looks along +z of its frame: every point has positive depth.
  for (const Eigen::Vector3d& p : camera.points) EXPECT_GT(p.z(), 0.0);
}

// Mixed pixels appear only beside depth jumps (the cube's top edges), as speckle.
TEST(SceneSimulation, MixedPixelsLieBesideEdges) {
  const CadModel part = CubePart();
  SimulationOptions o = CameraOptions();
  o.sensor.range_sigma_mm = 0.05;
  o.sensor.mixed_pixel_probability = 1.0;
  Scan scan;
  ScanTruth truth;
  ASSERT_TRUE(RunSimulation(o, part, &scan, &truth).ok());
  size_t mixed = 0;
  for (size_t i = 0; i < scan.size(); ++i) {
    if (truth.points[i].kind != PointKind::kSpeckle) continue;
    ++mixed;
    const Eigen::Vector3d p = truth.cad_from_scan * scan.points[i];
    // Between the cube's top (z = 40) and the table (z = 0), outside the top's interior.
    EXPECT_GT(p.z(), 1.0);
    EXPECT_LT(p.z(), 39.0);
    EXPECT_GT(std::max(std::abs(p.x()), std::abs(p.y())), 15.0);
  }
  EXPECT_GT(mixed, 20u);
}

TEST(SceneSimulation, ObjectsWithoutModelsAreInvalid) {
  SimulationOptions o = CameraOptions();
  o.sensor.objects.push_back(SceneObject{});
  Scan scan;
  ScanTruth truth;
  const SimulationSummary s = RunSimulation(o, CubePart(), &scan, &truth);
  EXPECT_EQ(s.termination, SimulationSummary::Termination::kInvalidInput);
  EXPECT_TRUE(scan.points.empty());
}

TEST(SceneSimulation, SensorYamlRoundTripsTheSceneKeys) {
  SensorOptions s;
  ASSERT_TRUE(ParseSensorOptions("kind: camera\ncamera_columns: 64\ncamera_rows: 48\ntable_size_mm: [500, 400]\n"
                                 "keep_all_clutter: true\nmixed_pixel_probability: 0.2\n"
                                 "objects: [{path: a.stl, center_mm: [100, 0], rotation_deg: [0, 0, 45], scale: 0.5}]\n",
                                 "s.yaml", &s)
                  .ok());
  EXPECT_EQ(s.kind, SensorKind::kCamera);
  EXPECT_EQ(s.camera_columns, 64);
  ASSERT_EQ(s.objects.size(), 1u);
  EXPECT_EQ(s.objects[0].path, "a.stl");
  EXPECT_EQ(s.objects[0].scale, 0.5);
  SensorOptions back;
  ASSERT_TRUE(ParseSensorOptions(SensorOptionsToYaml(s), "back", &back).ok());
  EXPECT_EQ(back.table_size_mm, s.table_size_mm);
  EXPECT_EQ(back.objects[0].rotation_deg, s.objects[0].rotation_deg);
  EXPECT_TRUE(back.keep_all_clutter);
  SensorOptions bad;
  EXPECT_FALSE(ParseSensorOptions("kind: camera\nviews: [{rotation_deg: 90}]\n", "s.yaml", &bad).ok());
}

}  // namespace
}  // namespace cadinspect
