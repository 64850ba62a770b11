#include "registration/registration_json.h"

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "common/atomic_file.h"
#include "common/json_text.h"

namespace cadinspect {
namespace {

// JSON has no infinity: unobservable uncertainties are written as null.
nlohmann::json Number(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

nlohmann::json MatrixJson(const RigidTransform& t) {
  const Eigen::Matrix4d m = t.Matrix();
  nlohmann::json matrix = nlohmann::json::array();
  for (int r = 0; r < 4; ++r) matrix.push_back({m(r, 0), m(r, 1), m(r, 2), m(r, 3)});
  return matrix;
}

nlohmann::json FacesJson(const std::vector<FaceOffset>& faces) {
  nlohmann::json out = nlohmann::json::array();
  for (const FaceOffset& f : faces) {
    out.push_back({{"face_id", f.face_id}, {"offset_mm", f.offset_mm}, {"points", f.points}, {"share", f.share}});
  }
  return out;
}

}  // namespace

void ToJson(const RegistrationSummary& s, nlohmann::json* out) {
  nlohmann::json& j = *out;
  j = nlohmann::json::object();
  j["cad_from_scan"] = MatrixJson(s.cad_from_scan);
  j["reliable"] = s.reliable();
  nlohmann::json flags = nlohmann::json::array();
  for (RegistrationFlag f : s.flags) flags.push_back(ToString(f));
  j["flags"] = flags;
  j["termination"] = ToString(s.termination);
  j["message"] = s.message;
  j["inlier_fraction"] = s.inlier_fraction;
  j["num_inliers"] = s.num_inliers;
  j["num_points"] = s.num_points;
  j["num_finite_points"] = s.num_finite_points;
  j["median_residual_mm"] = s.median_residual_mm;
  j["rms_residual_mm"] = s.rms_residual_mm;
  j["robust_scale_mm"] = Number(s.robust_scale_mm);
  j["lmeds_median_mm"] = Number(s.lmeds_median_mm);
  j["lmeds_trials"] = s.lmeds_trials;
  j["high_breakdown_subsets"] = s.high_breakdown_subsets;
  j["high_breakdown_median_mm"] = Number(s.high_breakdown_median_mm);
  j["outlier_free_sample_probability"] = s.outlier_free_sample_probability;
  j["outlier_free_trial_probability"] = s.outlier_free_trial_probability;
  j["iterations"] = s.iterations;
  j["coarse_alignment_run"] = s.coarse_alignment_run;
  j["exact_surface"] = s.exact_surface;
  j["rotation_sigma_deg"] = Number(s.rotation_sigma_deg);
  j["translation_sigma_mm"] = Number(s.translation_sigma_mm);
  j["covariance_centre_in_cad"] = {s.covariance_centre_in_cad.x(), s.covariance_centre_in_cad.y(),
                                   s.covariance_centre_in_cad.z()};
  nlohmann::json cov = nlohmann::json::array();
  for (int r = 0; r < 6; ++r) {
    nlohmann::json row = nlohmann::json::array();
    for (int c = 0; c < 6; ++c) row.push_back(Number(s.covariance(r, c)));
    cov.push_back(row);
  }
  j["covariance"] = cov;  // x = (omega rad, tau mm) about covariance_centre_in_cad
  nlohmann::json ev = nlohmann::json::array();
  for (int k = 0; k < 6; ++k) ev.push_back(s.relative_eigenvalues(k));
  j["relative_eigenvalues"] = ev;
  j["alignment_faces"] = s.alignment_face_ids;
  j["excluded_from_alignment"] = FacesJson(s.excluded_faces);
  j["alternative"] = s.has_alternative ? nlohmann::json{{"cad_from_scan", MatrixJson(s.alternative_cad_from_scan)},
                                                        {"excluded_from_alignment",
                                                         FacesJson(s.alternative_excluded_faces)}}
                                       : nlohmann::json(nullptr);
  j["scan_extent_mm"] = s.scan_extent_mm;
  j["cad_extent_mm"] = s.cad_extent_mm;
}

namespace {

nlohmann::json Vec(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

}  // namespace

void ToJson(const SceneRegistrationSummary& s, const std::vector<SceneReason>& reasons, nlohmann::json* out) {
  ToJson(s.registration, out);
  nlohmann::json& j = *out;
  const ScenePreprocessingSummary& sc = s.scene;
  if (!reasons.empty()) {
    nlohmann::json scene = nlohmann::json::object();
    scene["termination"] = ToString(sc.termination);
    scene["message"] = sc.message;
    scene["scene"] = sc.scene;
    scene["points"] = sc.num_points;
    scene["kept"] = sc.num_kept;
    const SceneReasonCounts counts = CountSceneReasons(reasons);
    nlohmann::json removed = nlohmann::json::object();
    for (int k = 1; k < kNumSceneReasons; ++k) removed[ToString(static_cast<SceneReason>(k))] = counts[static_cast<size_t>(k)];
    scene["removed"] = removed;
    scene["scan_extent_mm"] = sc.scan_extent_mm;
    scene["cad_extent_mm"] = sc.cad_extent_mm;
    scene["sigma_mm"] = sc.sigma_mm;
    scene["spacing_mm"] = sc.noise.ok ? nlohmann::json(sc.noise.spacing_mm) : nlohmann::json(nullptr);
    scene["search_voxel_mm"] = sc.search_voxel_mm;
    scene["search_points"] = sc.search_points;
    nlohmann::json steps = nlohmann::json::array();
    for (const SceneStepLog& step : sc.steps) {
      steps.push_back({{"step", step.step}, {"reason", ToString(step.reason)}, {"removed", step.removed}, {"detail", step.detail}});
    }
    scene["steps"] = steps;
    nlohmann::json planes = nlohmann::json::array();
    for (const SupportPlane& p : sc.planes) {
      planes.push_back({{"normal", Vec(p.normal)}, {"offset_mm", p.offset_mm}, {"threshold_mm", p.threshold_mm},
                        {"span_mm", {p.span_mm[0], p.span_mm[1]}}, {"support", p.support}});
    }
    scene["planes"] = planes;
    nlohmann::json clusters = nlohmann::json::array();
    for (const SceneCluster& c : sc.clusters) {
      if (clusters.size() == 8) break;
      clusters.push_back({{"points", c.points}, {"extent_mm", c.extent_mm}, {"extent_ratio", c.extent_ratio},
                          {"centroid_mm", Vec(c.centroid)}, {"kept", c.kept}});
    }
    scene["clusters"] = clusters;
    scene["facing_samples"] = s.facing_samples;
    scene["visible_coverage"] = s.visible_coverage;
    j["scene"] = scene;
  }
}

Status WriteRegistrationJson(const std::string& path, const SceneRegistrationSummary& summary,
                             const std::vector<SceneReason>& reasons) {
  nlohmann::json j;
  ToJson(summary, reasons, &j);
  return WriteFileAtomically(path, j.dump(2) + "\n");
}

Status WriteRegistrationJson(const std::string& path, const RegistrationSummary& summary) {
  nlohmann::json j;
  ToJson(summary, &j);
  return WriteFileAtomically(path, DumpJson(j, 2) + "\n");
}

Status ReadRegistrationJson(const std::string& path, RigidTransform* cad_from_scan, bool* reliable) {
  std::ifstream in(path);
  if (!in) return Status::InvalidInput(path + ": cannot open");
  try {
    const nlohmann::json j = nlohmann::json::parse(in);
    const nlohmann::json& m = j.at("cad_from_scan");
    if (!m.is_array() || m.size() != 4) return Status::InvalidInput(path + ": cad_from_scan must be 4 rows");
    Eigen::Matrix4d matrix;
    for (int r = 0; r < 4; ++r) {
      if (!m[r].is_array() || m[r].size() != 4) {
        return Status::InvalidInput(path + ": cad_from_scan row " + std::to_string(r) + " must hold 4 numbers");
      }
      for (int c = 0; c < 4; ++c) matrix(r, c) = m[r][c].get<double>();
    }
    if (!matrix.allFinite()) return Status::InvalidInput(path + ": cad_from_scan is not finite");
    *cad_from_scan = RigidTransform::FromMatrix(matrix);
    if (reliable) *reliable = j.at("reliable").get<bool>();
  } catch (const std::exception& e) {
    return Status::InvalidInput(path + ": " + e.what());
  }
  return Status::Ok();
}

}  // namespace cadinspect
