#pragma once
// InspectionRecord: what the history database keeps of one inspection — who (serial), what
// (input digests and paths), when and with which program, the verdict and pose, and one row
// of statistics per CAD face. Built from an InspectionResult (inspect/) so that `batch`,
// `inspect --db` and the tests store the same thing.

#include <array>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "common/status.h"
#include "inspect/inspection_result.h"

namespace cadinspect {

// One CAD face's figures as stored (mm; NaN where the face had no data: stored as NULL).
struct FaceRecord {
  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  int face_id = 0;
  std::string name;
  std::string type;     // SurfaceType text ("plane", ...)
  std::string verdict;  // FaceVerdictString: PASS / REWORK / FAIL / INCONCLUSIVE / NOT_INSPECTED
  bool inspected = false;
  int64_t points = 0, outliers = 0, non_outliers = 0, below_band = 0, above_band = 0;
  double mean_mm = kNaN, sigma_mm = kNaN, min_mm = kNaN, max_mm = kNaN, median_mm = kNaN, rms_mm = kNaN;
  double p1_mm = kNaN, p99_mm = kNaN;
  double percent_in_band = kNaN;  // %
  double coverage = kNaN;         // fraction of the face's area
  double lower_mm = kNaN, upper_mm = kNaN;  // the face's band
  double form_error_mm = kNaN;    // robust form fit's peak-to-valley, when fitted
};

struct InspectionRecord {
  std::string serial;            // the part's serial number: with scan_sha256 the record's key
  std::string scan_sha256;       // lower-case hex digests of the input files
  std::string cad_sha256;
  std::string tolerance_sha256;
  std::string cad_path, scan_path, tolerance_path, spec_name;
  std::string date_utc;          // ISO 8601 of the inspection
  std::string program_version;
  std::string verdict;           // PASS / REWORK / FAIL / INCONCLUSIVE
  std::string reasons;           // reason codes joined by "; "
  bool registration_reliable = false;
  std::array<double, 16> cad_from_scan{};  // row-major 4x4, p_in_cad = M p_in_scan
  double inlier_fraction = FaceRecord::kNaN;
  double rms_residual_mm = FaceRecord::kNaN;
  int64_t scan_points = 0;
  std::string result_dir;        // where the result files of this inspection are
  std::vector<FaceRecord> faces;
};

// The record of result (its inputs.*_path files are hashed here unless the digests are
// already set in *record). serial must not be empty. kInvalidInput naming the file when an
// input cannot be read for hashing.
Status MakeInspectionRecord(const InspectionResult& result, const std::string& serial,
                            const std::string& result_dir, InspectionRecord* record);

// The numeric columns of a face row that SPC can chart ("mean_mm", ...), in storage order,
// with the member they read.
struct FaceStatisticColumn {
  const char* name;
  double FaceRecord::*member;
};
const std::vector<FaceStatisticColumn>& FaceStatisticColumns();

}  // namespace cadinspect
