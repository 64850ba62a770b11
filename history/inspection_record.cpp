#include "history/inspection_record.h"

#include "history/file_digest.h"

namespace cadinspect {

const std::vector<FaceStatisticColumn>& FaceStatisticColumns() {
  static const std::vector<FaceStatisticColumn> kColumns = {
      {"mean_mm", &FaceRecord::mean_mm},       {"sigma_mm", &FaceRecord::sigma_mm},
      {"min_mm", &FaceRecord::min_mm},         {"max_mm", &FaceRecord::max_mm},
      {"median_mm", &FaceRecord::median_mm},   {"rms_mm", &FaceRecord::rms_mm},
      {"p1_mm", &FaceRecord::p1_mm},           {"p99_mm", &FaceRecord::p99_mm},
      {"percent_in_band", &FaceRecord::percent_in_band}, {"coverage", &FaceRecord::coverage},
      {"lower_mm", &FaceRecord::lower_mm},     {"upper_mm", &FaceRecord::upper_mm},
      {"form_error_mm", &FaceRecord::form_error_mm}};
  return kColumns;
}

Status MakeInspectionRecord(const InspectionResult& result, const std::string& serial,
                            const std::string& result_dir, InspectionRecord* record) {
  if (serial.empty()) return Status::InvalidArgument("an inspection record needs a serial number");
  InspectionRecord& r = *record;
  struct Input {
    const std::string& path;
    std::string* digest;
  } inputs[] = {{result.inputs.scan_path, &r.scan_sha256},
                {result.inputs.cad_path, &r.cad_sha256},
                {result.inputs.tolerance_path, &r.tolerance_sha256}};
  for (const Input& in : inputs) {
    if (!in.digest->empty()) continue;
    if (Status s = Sha256OfFile(in.path, in.digest); !s.ok()) return s;
  }
  r.serial = serial;
  r.cad_path = result.inputs.cad_path;
  r.scan_path = result.inputs.scan_path;
  r.tolerance_path = result.inputs.tolerance_path;
  r.spec_name = result.inputs.spec_name;
  r.date_utc = result.inputs.date_utc;
  r.program_version = result.inputs.program_version;
  r.verdict = ToString(result.verdict);
  r.reasons.clear();
  for (const VerdictReason& reason : result.reasons) {
    if (reason.face_id == 0) r.reasons += std::string(r.reasons.empty() ? "" : "; ") + ToString(reason.code);
  }
  r.registration_reliable = result.registration.reliable();
  const Eigen::Matrix4d m = result.registration.cad_from_scan.Matrix();
  for (int i = 0; i < 16; ++i) r.cad_from_scan[static_cast<size_t>(i)] = m(i / 4, i % 4);
  r.inlier_fraction = result.registration.inlier_fraction;
  r.rms_residual_mm = result.registration.rms_residual_mm;
  r.scan_points = result.inputs.scan_points;
  r.result_dir = result_dir;
  r.faces.clear();
  r.faces.reserve(result.faces.size());
  for (const FaceResult& f : result.faces) {
    FaceRecord fr;
    fr.face_id = f.id;
    fr.name = f.name;
    fr.type = ToString(f.type);
    fr.verdict = FaceVerdictString(f);
    fr.inspected = f.inspected;
    const DeviationStatistics& s = f.stats;
    fr.points = s.points;
    fr.outliers = s.outliers;
    fr.non_outliers = s.non_outliers;
    fr.below_band = s.below_band;
    fr.above_band = s.above_band;
    fr.mean_mm = s.mean_mm;
    fr.sigma_mm = s.sigma_mm;
    fr.min_mm = s.min_mm;
    fr.max_mm = s.max_mm;
    fr.median_mm = s.median_mm;
    fr.rms_mm = s.rms_mm;
    fr.p1_mm = s.p1_mm;
    fr.p99_mm = s.p99_mm;
    fr.percent_in_band = s.percent_in_band;
    fr.coverage = s.coverage;
    fr.lower_mm = f.tolerance.lower_mm;
    fr.upper_mm = f.tolerance.upper_mm;
    if (f.form && f.form->fitted) fr.form_error_mm = f.form->form_error_mm;
    r.faces.push_back(std::move(fr));
  }
  return Status::Ok();
}

}  // namespace cadinspect
