#include "registration/scene_registration.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "acquisition/scan.h"
#include "cad/cad_model.h"
#include "cad/closest_point.h"
#include "common/logging.h"
#include "registration/outside_surface.h"
#include "registration/visible_coverage.h"
#include "common/knn_index.h"

namespace cadinspect {
namespace {

// The scan's points with the given indices (points only: registration needs no more).
Scan Subset(const Scan& scan, const std::vector<size_t>& index) {
  Scan out;
  out.points.reserve(index.size());
  for (size_t i : index) out.points.push_back(scan.points[i]);
  return out;
}

// A registration of Subset(scan, index) expressed over the whole scan: the inlier mask is
// spread back; num_points is the scan's, num_finite_points the registered points'.
RegistrationSummary OverWholeScan(RegistrationSummary r, const std::vector<size_t>& index, size_t scan_size) {
  std::vector<uint8_t> mask(scan_size, 0);
  for (size_t k = 0; k < index.size() && k < r.inlier_mask.size(); ++k) mask[index[k]] = r.inlier_mask[k];
  r.inlier_mask.swap(mask);
  r.num_points = scan_size;
  return r;
}

std::vector<size_t> KeptFinite(const Scan& scan, const SceneData& data) {
  std::vector<size_t> kept;
  for (size_t i = 0; i < scan.size(); ++i) {
    if (data.kept(i) && scan.points[i].allFinite()) kept.push_back(i);
  }
  return kept;
}


// The CAD-frame crop at the found pose, then the registration again from it.
void ApplyCadCrop(const SceneRegistrationOptions& o, const CadModel& model, const MeshIndex& index,
                  const CadProjector* projector, const Scan& scan, RegistrationOptions* ro, SceneData* data,
                  SceneRegistrationSummary* out, Progress* progress) {
  using ST = ScenePreprocessingSummary::Termination;
  RegistrationSummary& reg = out->registration;
  const CropOptions& crop = o.scene.crop;
  if (data->reasons.empty()) data->reasons.assign(scan.size(), SceneReason::kKept);
  std::vector<uint8_t> outside(scan.size(), 0);
  for (size_t i = 0; i < scan.size(); ++i) {
    outside[i] = scan.points[i].allFinite() && !InsideCrop(crop, reg.cad_from_scan * scan.points[i]);
  }
  if (out->scene.termination == ST::kSkipped) out->scene.termination = ST::kSuccess;
  RemoveKeptPoints("cad_crop", SceneReason::kCadCrop, outside, 0.0, Describe(crop) + " at the found pose", data, &out->scene);
  if (!out->scene.ok()) {
    reg = RegistrationSummary();
    reg.termination = RegistrationSummary::Termination::kBadInput;
    reg.message = "scene: " + out->scene.message;
    reg.num_points = scan.size();
    reg.inlier_mask.assign(scan.size(), 0);
    return;
  }
  const std::vector<size_t> kept = KeptFinite(scan, *data);
  ro->coarse_alignment = CoarseAlignmentMode::kNever;
  const RigidTransform pose = reg.cad_from_scan;
  reg = OverWholeScan(RunRegistration(*ro, model, index, projector, Subset(scan, kept), progress, pose), kept, scan.size());
}

// The share of the CAD's sensor-facing surface the scan explains at the found pose: every
// finite point near the CAD counts (the table's and small clusters' too: they are real
// surface), the user's crop excepted. Too little: no pose found.
void GateOnVisibleCoverage(const SceneRegistrationOptions& o, const MeshIndex& index, const CadModel& model,
                           const Scan& scan, const SceneData& data, double sigma_mm, SceneRegistrationSummary* out) {
  RegistrationSummary& reg = out->registration;
  const double voxel = out->scene.search_voxel_mm;
  const RigidTransform& pose = reg.cad_from_scan;
  const Eigen::AlignedBox3d cad_box = model.BoundingBox();
  const double across = o.explained_sigmas * sigma_mm + model.chord_tolerance_mm;
  const double margin = voxel + across;
  const Eigen::AlignedBox3d wide_box(cad_box.min().array() - margin, cad_box.max().array() + margin);
  std::vector<Eigen::Vector3d> pool;
  for (size_t i = 0; i < scan.size(); ++i) {
    if (!scan.points[i].allFinite() || (!data.reasons.empty() && data.reasons[i] == SceneReason::kCrop)) continue;
    if (wide_box.contains(pose * scan.points[i])) pool.push_back(scan.points[i]);
  }
  Eigen::Vector3d eye = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& v : data.viewpoints) eye += v;
  eye /= static_cast<double>(std::max<size_t>(1, data.viewpoints.size()));
  if (!pool.empty()) {
    const OrientedPoints samples = SampleOutsideSurface(index, voxel, o.seed);
    const KnnIndex pool_index(pool);
    const VisibleCoverage c =
        MeasureVisibleCoverage(samples, index, pose, eye, pool, pool_index, 1.5 * out->scene.noise.spacing_mm, across);
    out->visible_coverage = c.fraction();
    out->facing_samples = c.facing;
  }
  std::ostringstream m;
  m.precision(3);
  m << 100.0 * out->visible_coverage << " % of the CAD's sensor-facing surface (" << out->facing_samples
    << " samples) explained within " << o.explained_sigmas << " sigma (" << sigma_mm << " mm)";
  if (out->visible_coverage >= o.min_visible_coverage) {
    // The registration's own search compares starting poses on the kept points, clutter
    // included; nothing has yet compared this pose with the others the clutter allows, so it
    // is not trusted.
    reg.message += "; " + m.str();
    reg.flags.push_back(RegistrationFlag::kAmbiguousPose);
    reg.message += "; unreliable: a scene's pose is not compared with the other poses its clutter allows";
    return;
  }
  reg.termination = RegistrationSummary::Termination::kNoPoseFound;
  reg.message = "no pose found: the best pose leaves the CAD unexplained: " + m.str() + ", " +
                std::to_string(static_cast<int>(std::lround(100.0 * o.min_visible_coverage))) + " % needed";
  reg.flags.clear();
  reg.inlier_mask.assign(scan.size(), 0);
  reg.num_inliers = 0;
  CI_LOG(kInfo) << reg.BriefReport();
}

}  // namespace

bool SceneRegistrationOptions::Check(std::string* error) const {
  if (!scene.Check(error) || !registration.Check(error)) return false;
  auto fail = [&](const std::string& m) {
    if (error) *error = "SceneRegistrationOptions::" + m;
    return false;
  };
  if (!(explained_sigmas > 0.0)) return fail("explained_sigmas = " + std::to_string(explained_sigmas) + ", must be > 0");
  if (!(min_visible_coverage > 0.0 && min_visible_coverage <= 1.0)) {
    return fail("min_visible_coverage = " + std::to_string(min_visible_coverage) + ", must be in (0, 1]");
  }
  return true;
}

std::string SceneRegistrationSummary::BriefReport() const {
  std::string s = registration.BriefReport();
  if (scene.termination == ScenePreprocessingSummary::Termination::kSuccess) {
    s += '\n';
    s += scene.BriefReport();
  }
  return s;
}

SceneRegistrationSummary RunSceneRegistration(const SceneRegistrationOptions& o, const CadModel& model,
                                              const MeshIndex& index, const CadProjector* projector, const Scan& scan,
                                              SceneData* data, Progress* progress,
                                              const RigidTransform& initial_cad_from_scan) {
  SceneRegistrationSummary out;
  RegistrationSummary& reg = out.registration;
  auto bad = [&](RegistrationSummary::Termination t, const std::string& m) {
    reg.termination = t;
    reg.message = m;
    reg.num_points = scan.size();
    reg.inlier_mask.assign(scan.size(), 0);
    CI_LOG(kInfo) << reg.BriefReport();
    return out;
  };
  std::string error;
  if (!o.Check(&error)) return bad(RegistrationSummary::Termination::kBadInput, error);
  const double cad_extent = model.BoundingBox().diagonal().norm();
  out.scene = RunScenePreprocessing(o.scene, scan, cad_extent, data, progress);
  using ST = ScenePreprocessingSummary::Termination;
  if (out.scene.termination == ST::kCancelled) return bad(RegistrationSummary::Termination::kCancelled, "cancelled");
  if (!out.scene.ok()) return bad(RegistrationSummary::Termination::kBadInput, "scene: " + out.scene.message);
  RegistrationOptions ro = o.registration;
  if (ro.reliability.noise_sigma_mm == 0.0) ro.reliability.noise_sigma_mm = o.scene.sigma_mm > 0.0 ? o.scene.sigma_mm : out.scene.sigma_mm;
  if (data->reasons.empty()) {
    reg = RunRegistration(ro, model, index, projector, scan, progress, initial_cad_from_scan);
  } else {
    const std::vector<size_t> kept = KeptFinite(scan, *data);
    reg = OverWholeScan(RunRegistration(ro, model, index, projector, Subset(scan, kept), progress, initial_cad_from_scan),
                        kept, scan.size());
  }
  const CropOptions& crop = o.scene.crop;
  if (reg.ok() && crop.shape != CropShape::kNone && crop.frame == CropFrame::kCad) {
    ApplyCadCrop(o, model, index, projector, scan, &ro, data, &out, progress);
  }
  if (reg.ok() && out.scene.scene) GateOnVisibleCoverage(o, index, model, scan, *data, ro.reliability.noise_sigma_mm, &out);
  return out;
}

}  // namespace cadinspect
