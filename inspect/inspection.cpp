#include "inspect/inspection.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "cad/closest_point.h"
#include "common/file_parse.h"
#include "common/logging.h"
#include "segmentation/knn_index.h"

namespace cadinspect {
namespace {

double Seconds(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
}

// Every k-th element so that at most max_count remain (deterministic); max_count 0: all.
template <class T>
std::vector<T> Stride(const std::vector<T>& v, int max_count) {
  if (max_count <= 0 || v.size() <= static_cast<size_t>(max_count)) return v;
  const size_t k = (v.size() + max_count - 1) / max_count;
  std::vector<T> out;
  out.reserve(v.size() / k + 1);
  for (size_t i = 0; i < v.size(); i += k) out.push_back(v[i]);
  return out;
}

// The nominal primitive of a face: the CAD's, or one fitted to the foot points (which lie on
// the exact CAD surface) when the reader gave none. nullopt when neither exists.
std::optional<Primitive> NominalPrimitive(const Face& face, const std::vector<Eigen::Vector3d>& feet,
                                          const PrimitiveFitOptions& lm) {
  if (face.primitive) return face.primitive;
  if (feet.size() < 6) return std::nullopt;
  switch (face.type) {
    case SurfaceType::kPlane: {
      const PlaneFit f = FitPlane(feet);
      if (f.ok()) return ToPrimitive(f);
      break;
    }
    case SurfaceType::kSphere: {
      const SphereFit f = FitSphere(feet, nullptr, lm);
      if (f.ok()) return ToPrimitive(f);
      break;
    }
    case SurfaceType::kCylinder: {
      const CylinderFit f = FitCylinder(feet, nullptr, nullptr, lm);
      if (f.ok()) return ToPrimitive(f);
      break;
    }
    case SurfaceType::kCone: {
      const ConeFit f = FitCone(feet, nullptr, nullptr, lm);
      if (f.ok()) return ToPrimitive(f);
      break;
    }
    default: break;
  }
  return std::nullopt;
}

// +1 when the outward CAD normals agree with the primitive's natural direction (plane: axis;
// others: away from the axis / centre), from the surface normals at the foot points.
double OutwardSign(const Face& face, const Primitive& p, const std::vector<Eigen::Vector3d>& feet,
                   const std::vector<Eigen::Vector3d>& normals) {
  double sum = 0.0;
  for (size_t i = 0; i < feet.size(); ++i) {
    Eigen::Vector3d natural = p.axis;
    const Eigen::Vector3d d = feet[i] - p.origin;
    if (face.type == SurfaceType::kSphere) natural = d;
    else if (face.type != SurfaceType::kPlane) natural = d - d.dot(p.axis) * p.axis;
    if (face.type == SurfaceType::kCone) {
      // The cone's outward normal also tilts against the axis; its radial part decides.
      natural = natural.normalized();
    }
    sum += normals[i].dot(natural);
  }
  return sum < 0.0 ? -1.0 : 1.0;
}

PointStatus StatusOf(const PointRecord& r, const FaceTolerance& t, double outlier_distance_mm) {
  if (!(std::abs(r.deviation_mm) <= outlier_distance_mm)) return PointStatus::kOutlier;
  if (r.deviation_mm < t.lower_mm) return PointStatus::kBelow;
  if (r.deviation_mm > t.upper_mm) return PointStatus::kAbove;
  return PointStatus::kInBand;
}

}  // namespace

const char* ToString(InspectionSummary::Termination t) {
  using T = InspectionSummary::Termination;
  switch (t) {
    case T::kNotRun: return "not_run";
    case T::kSuccess: return "success";
    case T::kRegistrationFailed: return "registration_failed";
    case T::kSegmentationFailed: return "segmentation_failed";
    case T::kInvalidInput: return "invalid_input";
    case T::kCancelled: return "cancelled";
  }
  return "not_run";
}

bool FromString(const std::string& text, InspectionSummary::Termination* t) {
  using T = InspectionSummary::Termination;
  for (T v : {T::kNotRun, T::kSuccess, T::kRegistrationFailed, T::kSegmentationFailed, T::kInvalidInput, T::kCancelled}) {
    if (text == ToString(v)) {
      *t = v;
      return true;
    }
  }
  return false;
}

// Marks the out-of-band points of one face that no neighbour on the same side supports
// (InspectionOptions::defect_support_radius_mm): they become outliers of the face (edge = 1,
// deviation NaN). pts / dev / edge: the face's points, #P each. Returns how many were marked.
static size_t MarkIsolatedOutOfBand(const std::vector<Eigen::Vector3d>& pts, const FaceTolerance& band,
                             double outlier_distance_mm, const InspectionOptions& options,
                             std::vector<double>* dev, std::vector<uint8_t>* edge) {
  if (options.defect_min_support == 0 || options.defect_support_radius_mm <= 0.0) return 0;
  // -1 below, +1 above, 0 in band / outlier / already excluded.
  std::vector<int8_t> side(pts.size(), 0);
  std::vector<Eigen::Vector3d> out_points;
  std::vector<size_t> out_index;
  for (size_t k = 0; k < pts.size(); ++k) {
    const double d = (*dev)[k];
    if ((*edge)[k] || !(std::abs(d) <= outlier_distance_mm)) continue;
    side[k] = d > band.upper_mm ? 1 : d < band.lower_mm ? -1 : 0;
    if (side[k] != 0) {
      out_points.push_back(pts[k]);
      out_index.push_back(k);
    }
  }
  if (out_points.empty()) return 0;
  const KnnIndex index(out_points);
  std::vector<uint32_t> near;
  std::vector<size_t> isolated;
  const size_t want = static_cast<size_t>(options.defect_min_support) + 1;  // the point itself too
  for (size_t j = 0; j < out_points.size(); ++j) {
    index.WithinRadius(out_points[j], options.defect_support_radius_mm, 64, &near);
    size_t support = 0;
    for (uint32_t m : near) support += side[out_index[m]] == side[out_index[j]] ? 1 : 0;
    if (support < want) isolated.push_back(out_index[j]);
  }
  for (size_t k : isolated) {
    (*edge)[k] = 1;
    (*dev)[k] = DeviationStatistics::kNaN;
  }
  return isolated.size();
}

bool InspectionOptions::Check(std::string* error) const {
  if (!registration.Check(error) || !segmentation.Check(error) || !form.Check(error)) return false;
  if (min_form_fit_points < 6) {
    if (error) *error = "InspectionOptions::min_form_fit_points = " + std::to_string(min_form_fit_points) + ", must be >= 6";
    return false;
  }
  if (!(max_edge_offset_mm > 0.0)) {
    if (error) *error = "InspectionOptions::max_edge_offset_mm = " + std::to_string(max_edge_offset_mm) + ", must be > 0";
    return false;
  }
  if (!(defect_support_radius_mm >= 0.0) || defect_min_support < 0) {
    if (error) *error = "InspectionOptions::defect_support_radius_mm / defect_min_support must be >= 0";
    return false;
  }
  if (max_form_fit_points < 0) {
    if (error) *error = "InspectionOptions::max_form_fit_points = " + std::to_string(max_form_fit_points) + ", must be >= 0";
    return false;
  }
  return true;
}

std::string InspectionSummary::BriefReport() const {
  std::ostringstream s;
  s << "inspection: " << ToString(termination);
  if (has_verdict()) {
    s << ", verdict " << ToString(verdict) << ", faces inspected " << faces_inspected << " (pass " << faces_pass
      << ", rework " << faces_rework << ", fail " << faces_fail << ", inconclusive " << faces_inconclusive << ")";
  }
  if (!message.empty()) s << ": " << message;
  return s.str();
}

std::string InspectionSummary::FullReport() const {
  std::ostringstream s;
  s << BriefReport() << "\n";
  char buf[256];
  std::snprintf(buf, sizeof(buf),
                "times: read %.3f s, registration %.3f s, segmentation %.3f s, statistics %.3f s, form fits %.3f s, "
                "total %.3f s\n",
                times.read_seconds, times.registration_seconds, times.segmentation_seconds, times.statistics_seconds,
                times.form_fit_seconds, times.total_seconds);
  s << buf;
  return s.str();
}

Status InspectLabelledPoints(const InspectionOptions& options, const CadModel& model, const ToleranceSpec& spec,
                             const std::vector<Eigen::Vector3d>& points_in_cad, const Labelling& labelling,
                             const RegistrationSummary& registration, const SegmentationSummary& segmentation,
                             InspectionResult* result, Progress* progress, const CadProjector* projector) {
  Progress& prog = progress ? *progress : NullProgress();
  if (labelling.labels.size() != points_in_cad.size()) {
    return Status::Internal("inspection: " + std::to_string(labelling.labels.size()) + " labels for " +
                            std::to_string(points_in_cad.size()) + " points");
  }
  std::vector<FaceTolerance> tolerances;
  Status st = spec.Resolve(model, &tolerances);
  if (!st.ok()) return st;
  const auto t0 = std::chrono::steady_clock::now();
  result->registration = registration;
  result->segmentation = segmentation;
  result->reasons.clear();
  const size_t n = points_in_cad.size();
  const bool have_mask = registration.inlier_mask.size() == n;
  // One 120-byte record per point (120 MB per million, on huge pages and first touched from
  // all cores: the page faults of a serial resize took 0.2 s), filled in parallel; the
  // per-face index lists afterwards, in point order.
  result->points.clear();
  ReservePrefaulted(&result->points, n);
  result->points.resize(n);
  tbb::parallel_for(tbb::blocked_range<size_t>(0, n, 4096), [&](const tbb::blocked_range<size_t>& range) {
    for (size_t i = range.begin(); i != range.end(); ++i) {
      const PointLabel& l = labelling.labels[i];
      PointRecord& r = result->points[i];
      r.p_in_cad = points_in_cad[i];
      r.reason = l.reason;
      r.face_id = l.reason == LabelReason::kLabelled ? l.face_id : 0;
      r.nearest_face_id = l.nearest_face_id;
      r.deviation_mm = l.signed_distance_mm;
      r.foot_in_cad = l.foot;
      r.normal_angle_deg = l.angle_deg;
      r.point_gaussian_curvature = l.point_gaussian_curvature;
      r.point_mean_curvature = l.point_mean_curvature;
      r.surface_gaussian_curvature = l.surface_gaussian_curvature;
      r.surface_mean_curvature = l.surface_mean_curvature;
      r.registration_inlier = have_mask && registration.inlier_mask[i] != 0;
      r.status = PointStatus::kUnlabelled;
    }
  });
  std::vector<std::vector<size_t>> by_face(model.faces.size());
  for (size_t i = 0; i < n; ++i) {
    const int id = result->points[i].face_id;
    if (id >= 1 && static_cast<size_t>(id) <= model.faces.size()) by_face[static_cast<size_t>(id - 1)].push_back(i);
  }
  // Out-of-band deviations are confirmed against the whole CAD: a nearer other face means a
  // wrong label, not a defect.
  std::vector<uint8_t> mislabelled(n, 0);
  if (projector) {
    std::vector<size_t> suspects;
    std::vector<Eigen::Vector3d> suspect_points;
    for (size_t i = 0; i < n; ++i) {
      const PointRecord& r = result->points[i];
      if (r.face_id < 1 || static_cast<size_t>(r.face_id) > tolerances.size()) continue;
      const FaceTolerance& t = tolerances[static_cast<size_t>(r.face_id - 1)];
      if (!t.inspect || !(std::abs(r.deviation_mm) <= spec.outlier_distance_mm)) continue;
      if (r.deviation_mm < t.lower_mm || r.deviation_mm > t.upper_mm) {
        suspects.push_back(i);
        suspect_points.push_back(points_in_cad[i]);
      }
    }
    std::vector<SurfaceProjection> nearest;
    projector->ProjectBatch(suspect_points, spec.outlier_distance_mm, &nearest);
    size_t count = 0;
    for (size_t k = 0; k < suspects.size(); ++k) {
      const PointRecord& r = result->points[suspects[k]];
      if (nearest[k].found() && nearest[k].face_id != r.face_id &&
          std::abs(nearest[k].signed_distance_mm) + options.segmentation.ambiguity_margin_mm < std::abs(r.deviation_mm)) {
        mislabelled[suspects[k]] = 1;
        ++count;
      }
    }
    if (count > 0) {
      CI_LOG(kInfo) << "inspection: " << count << " of " << suspects.size()
                    << " out-of-band points lie nearer another face: counted as outliers";
    }
  }
  prog.Update("inspection", 0.1);

  result->faces.assign(model.faces.size(), FaceResult{});
  std::vector<size_t> isolated_counts(model.faces.size(), 0);
  double form_seconds = 0.0;
  std::vector<double> face_form_seconds(model.faces.size(), 0.0);
  tbb::parallel_for(size_t{0}, model.faces.size(), [&](size_t f) {
    const Face& face = model.faces[f];
    FaceResult& fr = result->faces[f];
    fr.id = face.id;
    fr.name = face.name;
    fr.type = face.type;
    fr.tolerance = tolerances[f];
    fr.inspected = fr.tolerance.inspect;
    if (!fr.inspected) fr.not_inspected_reason = "inspect: false in the tolerance specification";
    const std::vector<size_t>& idx = by_face[f];
    std::vector<double> dev(idx.size());
    std::vector<Eigen::Vector3d> pts(idx.size());
    for (size_t k = 0; k < idx.size(); ++k) {
      dev[k] = result->points[idx[k]].deviation_mm;
      pts[k] = points_in_cad[idx[k]];
    }
    double area = face.area_mm2, coverage = 0.0;
    if (f < segmentation.faces.size()) {
      area = segmentation.faces[f].area_mm2 > 0.0 ? segmentation.faces[f].area_mm2 : area;
      coverage = segmentation.faces[f].coverage;
    }
    // Points beyond the face's edge or nearer another face are outliers of the face (NaN:
    // never in band).
    std::vector<uint8_t> edge(idx.size(), 0);
    for (size_t k = 0; k < idx.size(); ++k) {
      const PointLabel& l = labelling.labels[idx[k]];
      const Eigen::Vector3d offset = points_in_cad[idx[k]] - l.foot;
      const Eigen::Vector3d& nrm = l.surface_normal;
      if (mislabelled[idx[k]] || (l.foot.allFinite() && nrm.squaredNorm() > 0.5 &&
                                  (offset - offset.dot(nrm) * nrm).norm() > options.max_edge_offset_mm)) {
        edge[k] = 1;
        dev[k] = DeviationStatistics::kNaN;
      }
    }
    isolated_counts[f] = MarkIsolatedOutOfBand(pts, fr.tolerance, spec.outlier_distance_mm, options, &dev, &edge);
    fr.stats = ComputeDeviationStatistics(dev, pts, idx, fr.tolerance.lower_mm, fr.tolerance.upper_mm,
                                          spec.outlier_distance_mm, area, coverage);
    for (size_t k = 0; k < idx.size(); ++k) {
      PointRecord& r = result->points[idx[k]];
      r.status = !fr.inspected ? PointStatus::kNotInspected
                 : edge[k]     ? PointStatus::kOutlier
                               : StatusOf(r, fr.tolerance, spec.outlier_distance_mm);
    }
    if (!fr.inspected || !options.fit_forms || !IsFormFittable(face.type)) return;
    if (fr.stats.non_outliers < options.min_form_fit_points) {
      FormFitResult none;
      none.type = face.type;
      none.points = static_cast<int>(fr.stats.non_outliers);
      none.message = std::to_string(fr.stats.non_outliers) + " points, fewer than the " +
                     std::to_string(options.min_form_fit_points) + " a form fit needs";
      fr.form = none;
      return;
    }
    const auto tf = std::chrono::steady_clock::now();
    std::vector<size_t> kept;
    for (size_t k = 0; k < idx.size(); ++k) {
      if (std::abs(dev[k]) <= spec.outlier_distance_mm) kept.push_back(idx[k]);  // NaN (edge) excluded
    }
    kept = Stride(kept, options.max_form_fit_points);
    std::vector<Eigen::Vector3d> fit_points, feet, normals;
    for (size_t i : kept) {
      fit_points.push_back(points_in_cad[i]);
      feet.push_back(labelling.labels[i].foot);
      normals.push_back(labelling.labels[i].surface_normal);
    }
    const std::optional<Primitive> nominal = NominalPrimitive(face, feet, options.form.lm);
    const double sign = nominal ? OutwardSign(face, *nominal, feet, normals) : 1.0;
    fr.form = FitForm(face.type, fit_points, nominal ? &*nominal : nullptr, sign, options.form);
    // Residuals/inliers of a subsample are not per scan point: keep the figures only.
    fr.form->residuals_mm.clear();
    fr.form->inlier.clear();
    face_form_seconds[f] = Seconds(tf);
  });
  for (double s : face_form_seconds) form_seconds += s;
  size_t isolated = 0;
  for (size_t c : isolated_counts) isolated += c;
  if (isolated > 0) {
    CI_LOG(kInfo) << "inspection: " << isolated << " isolated out-of-band points (no support within "
                  << options.defect_support_radius_mm << " mm): counted as outliers";
  }
  prog.Update("inspection", 0.8);

  // Whole-part row: every non-outlier point of the inspected faces, each against its own band.
  std::vector<double> all_dev;
  std::vector<Eigen::Vector3d> all_pts;
  std::vector<size_t> all_idx;
  double area = 0.0, covered = 0.0, volume = 0.0;
  int64_t below = 0, above = 0;
  bool same_band = true;
  size_t inspected_points = 0;
  for (const FaceResult& fr : result->faces) inspected_points += fr.inspected ? by_face[static_cast<size_t>(fr.id - 1)].size() : 0;
  ReservePrefaulted(&all_dev, inspected_points);
  ReservePrefaulted(&all_pts, inspected_points);
  ReservePrefaulted(&all_idx, inspected_points);
  for (const FaceResult& fr : result->faces) {
    if (!fr.inspected) continue;
    same_band = same_band && fr.tolerance.lower_mm == spec.defaults.lower_mm && fr.tolerance.upper_mm == spec.defaults.upper_mm;
    area += fr.stats.area_mm2;
    covered += fr.stats.area_mm2 * fr.stats.coverage;
    volume += fr.stats.excess_volume_mm3;
    below += fr.stats.below_band;
    above += fr.stats.above_band;
    for (size_t i : by_face[static_cast<size_t>(fr.id - 1)]) {
      const PointRecord& r = result->points[i];
      all_dev.push_back(r.status == PointStatus::kOutlier ? DeviationStatistics::kNaN : r.deviation_mm);
      all_pts.push_back(points_in_cad[i]);
      all_idx.push_back(i);
    }
  }
  result->part = ComputeDeviationStatistics(all_dev, all_pts, all_idx, spec.defaults.lower_mm, spec.defaults.upper_mm,
                                            spec.outlier_distance_mm, area, area > 0.0 ? covered / area : 0.0);
  DeviationStatistics& part = result->part;
  part.below_band = below;
  part.above_band = above;
  part.excess_volume_mm3 = volume;
  if (part.non_outliers > 0) {
    part.percent_in_band = 100.0 * static_cast<double>(part.non_outliers - below - above) / part.non_outliers;
  }
  if (!same_band) part.cp = part.cpk = DeviationStatistics::kNaN;  // no single band to compare with

  for (FaceResult& fr : result->faces) DecideFaceVerdict(spec, &fr);
  DecidePartVerdict(spec, result);
  result->times.form_fit_seconds = form_seconds;
  result->times.statistics_seconds = Seconds(t0);
  prog.Update("inspection", 1.0);
  return Status::Ok();
}

InspectionSummary RunInspection(const InspectionOptions& options, const CadModel& model, const CadProjector& projector,
                                const Scan& scan, const ToleranceSpec& spec, InspectionResult* result,
                                Progress* progress, const RigidTransform& initial_cad_from_scan) {
  InspectionSummary summary;
  const auto t0 = std::chrono::steady_clock::now();
  auto invalid = [&](const std::string& m) {
    summary.termination = InspectionSummary::Termination::kInvalidInput;
    summary.message = m;
    return summary;
  };
  std::string error;
  if (!options.Check(&error)) return invalid(error);
  if (!spec.Check(&error)) return invalid(spec.source + ": " + error);
  if (scan.points.empty()) return invalid("the scan holds no points");
  Progress& prog = progress ? *progress : NullProgress();
  result->inputs.scan_points = static_cast<int64_t>(scan.size());
  result->inputs.cad_faces = static_cast<int>(model.faces.size());
  result->inputs.spec_name = spec.name;
  result->inputs.seed = options.registration.seed;

  CI_LOG(kInfo) << "inspection: registering " << scan.size() << " points";
  RegistrationSummary reg;
  const auto tr = std::chrono::steady_clock::now();
  if (options.skip_registration) {
    reg.termination = RegistrationTermination::kConverged;
    reg.cad_from_scan = initial_cad_from_scan;
    reg.num_points = scan.size();
    reg.message = "registration skipped: the initial pose was trusted";
    if (!options.trust_initial_pose_as_reliable) reg.flags.push_back(RegistrationFlag::kUncertainPose);
    CI_LOG(kInfo) << reg.BriefReport();
  } else {
    reg = RunRegistration(options.registration, model, projector.index(), &projector, scan, &prog, initial_cad_from_scan);
  }
  result->times.registration_seconds = Seconds(tr);
  if (prog.IsCancelled() || reg.termination == RegistrationTermination::kCancelled) {
    summary.termination = InspectionSummary::Termination::kCancelled;
    summary.message = "cancelled";
    return summary;
  }

  Labelling labelling;
  SegmentationSummary seg;
  // The scan in the CAD frame (the scan as read when registration found no pose).
  const Scan in_cad = reg.has_pose() ? TransformScan(scan, reg.cad_from_scan) : Scan();
  const std::vector<Eigen::Vector3d>& points_in_cad = reg.has_pose() ? in_cad.points : scan.points;
  std::vector<VerdictReason> stage_reasons;
  if (reg.has_pose()) {
    seg = RunSegmentation(options.segmentation, projector, in_cad, &labelling, &prog);
    result->times.segmentation_seconds = seg.total_seconds;
    if (seg.termination == SegmentationSummary::Termination::kCancelled || prog.IsCancelled()) {
      summary.termination = InspectionSummary::Termination::kCancelled;
      summary.message = "cancelled";
      return summary;
    }
    if (!seg.ok()) {
      summary.termination = InspectionSummary::Termination::kSegmentationFailed;
      stage_reasons.push_back({Verdict::kInconclusive, 0, "segmentation_failed",
                               std::string("segmentation refused the registered scan (") + ToString(seg.termination) +
                                   "): " + seg.message});
    }
  } else {
    summary.termination = InspectionSummary::Termination::kRegistrationFailed;
  }
  if (labelling.labels.size() != points_in_cad.size()) labelling.labels.assign(points_in_cad.size(), PointLabel{});

  Status st = InspectLabelledPoints(options, model, spec, points_in_cad, labelling, reg, seg, result, &prog,
                                    reg.has_pose() ? &projector : nullptr);
  if (!st.ok()) return invalid(st.message());
  if (!stage_reasons.empty()) {
    result->reasons.insert(result->reasons.begin(), stage_reasons.begin(), stage_reasons.end());
    DecidePartVerdict(spec, result);
  }
  if (summary.termination == InspectionSummary::Termination::kNotRun) {
    summary.termination = InspectionSummary::Termination::kSuccess;
  }
  summary.verdict = result->verdict;
  for (const FaceResult& f : result->faces) {
    if (!f.inspected) continue;
    ++summary.faces_inspected;
    summary.faces_pass += f.verdict == Verdict::kPass;
    summary.faces_rework += f.verdict == Verdict::kRework;
    summary.faces_fail += f.verdict == Verdict::kFail;
    summary.faces_inconclusive += f.verdict == Verdict::kInconclusive;
  }
  result->times.total_seconds = Seconds(t0);
  summary.times = result->times;
  summary.message = result->reasons.empty() ? "" : result->reasons.front().text;
  CI_LOG(kInfo) << summary.BriefReport();
  return summary;
}

std::string FaceTable(const InspectionResult& result) {
  std::ostringstream out;
  char line[512];
  std::snprintf(line, sizeof(line), "%-5s %-16s %-9s %-13s %8s %6s %9s %8s %9s %9s %7s %6s %9s\n", "face", "name",
                "type", "verdict", "points", "outl", "mean_mm", "sigma_mm", "min_mm", "max_mm", "in_band", "cover",
                "form_mm");
  out << line;
  auto row = [&](const std::string& id, const std::string& name, const std::string& type, const std::string& verdict,
                 const DeviationStatistics& s, double form) {
    std::snprintf(line, sizeof(line), "%-5s %-16.16s %-9.9s %-13s %8lld %6lld %9.4f %8.4f %9.4f %9.4f %6.2f%% %5.0f%% %9.4f\n",
                  id.c_str(), name.c_str(), type.c_str(), verdict.c_str(), static_cast<long long>(s.points),
                  static_cast<long long>(s.outliers), s.mean_mm, s.sigma_mm, s.min_mm, s.max_mm, s.percent_in_band,
                  100.0 * s.coverage, form);
    out << line;
  };
  for (const FaceResult& f : result.faces) {
    const double form = f.form && f.form->fitted ? f.form->form_error_mm : DeviationStatistics::kNaN;
    row(std::to_string(f.id), f.name.empty() ? "-" : f.name, ToString(f.type), FaceVerdictString(f), f.stats, form);
  }
  row("part", "-", "-", ToString(result.verdict), result.part, DeviationStatistics::kNaN);
  return out.str();
}

}  // namespace cadinspect
