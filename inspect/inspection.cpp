#include "inspect/inspection.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <cstdio>
#include <sstream>

#include "acquisition/scan.h"
#include "common/logging.h"
#include "common/stopwatch.h"
#include "inspect/face_inspection.h"
#include "inspect/outlier_rules.h"
#include "inspect/part_statistics.h"
#include "inspect/point_records.h"

namespace cadinspect {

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
  const SteadyTime start = SteadyNow();
  result->registration = registration;
  result->segmentation = segmentation;
  result->reasons.clear();
  BuildPointRecords(points_in_cad, labelling, registration, &result->points);
  const std::vector<std::vector<size_t>> by_face = PointsByFace(result->points, model.faces.size());
  // Out-of-band deviations are confirmed against the whole CAD: a nearer other face means a
  // wrong label, not a defect.
  const std::vector<uint8_t> mislabelled =
      projector ? FindMislabelledPoints(result->points, tolerances, spec.outlier_distance_mm,
                                        options.segmentation.ambiguity_margin_mm, *projector)
                : std::vector<uint8_t>();
  prog.Update("inspection", 0.1);

  result->faces.assign(model.faces.size(), FaceResult{});
  std::vector<FaceInspectionFigures> figures(model.faces.size());
  tbb::parallel_for(size_t{0}, model.faces.size(), [&](size_t f) {
    const FaceSegmentationStats* coverage = f < segmentation.faces.size() ? &segmentation.faces[f] : nullptr;
    figures[f] = InspectFace(options, spec.outlier_distance_mm, model.faces[f], tolerances[f], coverage, by_face[f],
                             labelling, mislabelled, &result->points, &result->faces[f]);
  });
  double form_seconds = 0.0;
  size_t isolated = 0;
  for (const FaceInspectionFigures& f : figures) {
    form_seconds += f.form_fit_seconds;
    isolated += f.isolated_points;
  }
  if (isolated > 0) {
    CI_LOG(kInfo) << "inspection: " << isolated << " isolated out-of-band points (no support within "
                  << options.defect_support_radius_mm << " mm): counted as outliers";
  }
  prog.Update("inspection", 0.8);

  result->part = PartStatistics(spec, result->faces, by_face, result->points);
  for (FaceResult& fr : result->faces) DecideFaceVerdict(spec, &fr);
  PartVerdict verdict = DecidePartVerdict(spec, StageOutcomes::Of(*result));
  result->verdict = verdict.verdict;
  result->reasons = std::move(verdict.reasons);
  result->times.form_fit_seconds = form_seconds;
  result->times.statistics_seconds = SecondsSince(start);
  prog.Update("inspection", 1.0);
  return Status::Ok();
}

InspectionSummary RunInspection(const InspectionOptions& options, const CadModel& model, const CadProjector& projector,
                                const Scan& scan, const ToleranceSpec& spec, InspectionResult* result,
                                Progress* progress, const RigidTransform& initial_cad_from_scan) {
  InspectionSummary summary;
  const SteadyTime start = SteadyNow();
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
  const SteadyTime registration_start = SteadyNow();
  if (options.skip_registration) {
    reg.termination = RegistrationSummary::Termination::kConverged;
    reg.cad_from_scan = initial_cad_from_scan;
    reg.num_points = scan.size();
    reg.message = "registration skipped: the initial pose was trusted";
    if (!options.trust_initial_pose_as_reliable) reg.flags.push_back(RegistrationFlag::kUncertainPose);
    CI_LOG(kInfo) << reg.BriefReport();
  } else {
    // The spec's alignment faces restrict the fit (a datum alignment); otherwise every face.
    RegistrationOptions registration = options.registration;
    if (!spec.alignment_face_ids.empty()) registration.alignment_face_ids = spec.alignment_face_ids;
    reg = RunRegistration(registration, model, projector.index(), &projector, scan, &prog, initial_cad_from_scan);
  }
  result->times.registration_seconds = SecondsSince(registration_start);
  if (prog.IsCancelled() || reg.termination == RegistrationSummary::Termination::kCancelled) {
    summary.termination = InspectionSummary::Termination::kCancelled;
    summary.message = "cancelled";
    return summary;
  }

  Labelling labelling;
  SegmentationSummary seg;
  // The scan in the CAD frame (the scan as read when registration found no pose).
  const Scan in_cad = reg.ok() ? TransformScan(scan, reg.cad_from_scan) : Scan();
  const std::vector<Eigen::Vector3d>& points_in_cad = reg.ok() ? in_cad.points : scan.points;
  if (reg.ok()) {
    seg = RunSegmentation(options.segmentation, projector, in_cad, &labelling, &prog);
    result->times.segmentation_seconds = seg.total_seconds;
    if (seg.termination == SegmentationSummary::Termination::kCancelled || prog.IsCancelled()) {
      summary.termination = InspectionSummary::Termination::kCancelled;
      summary.message = "cancelled";
      return summary;
    }
    // A refusal reaches the verdict through result->segmentation (StageOutcomes).
    if (!seg.ok()) summary.termination = InspectionSummary::Termination::kSegmentationFailed;
  } else {
    summary.termination = InspectionSummary::Termination::kRegistrationFailed;
  }
  if (labelling.labels.size() != points_in_cad.size()) labelling.labels.assign(points_in_cad.size(), PointLabel{});

  Status st = InspectLabelledPoints(options, model, spec, points_in_cad, labelling, reg, seg, result, &prog,
                                    reg.ok() ? &projector : nullptr);
  if (!st.ok()) return invalid(st.message());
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
  result->times.total_seconds = SecondsSince(start);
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
