#include "tests/gui/synthetic_result.h"

namespace cadinspect::testing {

InspectionResult MakeSyntheticResult(int grid) {
  InspectionResult r;
  r.inputs.scan_path = "synthetic.ply";
  r.inputs.spec_name = "synthetic";
  for (int id = 1; id <= 2; ++id) {
    FaceResult f;
    f.id = id;
    f.type = SurfaceType::kPlane;
    f.tolerance.id = id;
    f.tolerance.lower_mm = -0.1;
    f.tolerance.upper_mm = 0.1;
    f.verdict = id == 1 ? Verdict::kPass : Verdict::kRework;
    r.faces.push_back(f);
  }
  const double devs[3] = {-0.05, 0.0, 0.05};
  for (int i = 0; i < grid; ++i) {
    for (int j = 0; j < grid; ++j) {
      PointRecord a;
      a.face_id = a.nearest_face_id = 1;
      a.reason = LabelReason::kLabelled;
      a.deviation_mm = devs[(i + j) % 3];
      a.status = PointStatus::kInBand;
      a.p_in_cad = Eigen::Vector3d(i * 0.5, j * 0.5, a.deviation_mm);
      a.foot_in_cad = Eigen::Vector3d(i * 0.5, j * 0.5, 0.0);
      r.points.push_back(a);
      PointRecord b;
      b.face_id = b.nearest_face_id = 2;
      b.reason = LabelReason::kLabelled;
      b.deviation_mm = kFace2DeviationMm;
      b.status = PointStatus::kAbove;
      b.p_in_cad = Eigen::Vector3d(30.0 + kFace2DeviationMm, i * 0.5, j * 0.5);
      b.foot_in_cad = Eigen::Vector3d(30.0, i * 0.5, j * 0.5);
      r.points.push_back(b);
    }
  }
  for (int k = 0; k < 10; ++k) {
    PointRecord o;
    o.reason = LabelReason::kOutlier;
    o.status = PointStatus::kUnlabelled;
    o.p_in_cad = Eigen::Vector3d(10, 10, 5 + k);
    r.points.push_back(o);
  }
  const int64_t per_face = int64_t{grid} * grid;
  for (FaceResult& f : r.faces) {
    f.stats.points = f.stats.non_outliers = per_face;
  }
  r.part.points = r.part.non_outliers = 2 * per_face;
  r.verdict = Verdict::kRework;
  return r;
}

Mesh MakeSyntheticCad(double side_mm, int cells) {
  Mesh mesh;
  const double h = side_mm / cells;
  for (int face = 1; face <= 2; ++face) {
    const int base = static_cast<int>(mesh.vertices.size());
    for (int i = 0; i <= cells; ++i) {
      for (int j = 0; j <= cells; ++j) {
        // Face 1: z = 0 over (x, y); face 2: x = 30 over (y, z).
        mesh.vertices.push_back(face == 1 ? Eigen::Vector3d(i * h, j * h, 0.0) : Eigen::Vector3d(30.0, i * h, j * h));
      }
    }
    const auto v = [&](int i, int j) { return base + i * (cells + 1) + j; };
    for (int i = 0; i < cells; ++i) {
      for (int j = 0; j < cells; ++j) {
        mesh.triangles.emplace_back(v(i, j), v(i + 1, j), v(i + 1, j + 1));
        mesh.triangles.emplace_back(v(i, j), v(i + 1, j + 1), v(i, j + 1));
        mesh.triangle_face_id.push_back(face);
        mesh.triangle_face_id.push_back(face);
      }
    }
  }
  return mesh;
}

}  // namespace cadinspect::testing
