#pragma once
// The result directory of an inspection (docs/result_schema.md): result.json (versioned
// schema), faces.csv (one row per CAD face plus the part row), points.csv (one row per scan
// point) and result.qif (QIF 3.0 Results, reports/qif_results.h). Byte-deterministic:
// numbers use fixed formats (lengths %.6f mm, curvatures and ratios %.9g, NaN as "nan" in CSV
// and null in JSON), keys in a fixed order, LF line ends.
// Every file is written atomically (common/atomic_file.h).

#include <string>

#include "common/status.h"
#include "inspect/inspection_result.h"

namespace cadinspect {

// Version of the result.json / faces.csv / points.csv layout. Readers accept every version
// up to this one; a change that removes or renames a field increments it.
inline constexpr int kResultSchemaVersion = 1;

// The file names inside a result directory.
inline constexpr const char* kResultJsonName = "result.json";
inline constexpr const char* kFacesCsvName = "faces.csv";
inline constexpr const char* kPointsCsvName = "points.csv";

// result.json as text (2-space indent, trailing newline).
std::string ResultJsonText(const InspectionResult& result);
// faces.csv as text: header then one row per face, then a row with id "part".
std::string FacesCsvText(const InspectionResult& result);
// points.csv as text: header `index,x_mm,y_mm,z_mm,face_id,reason,status,deviation_mm,...`.
std::string PointsCsvText(const InspectionResult& result);

struct ResultFileOptions {
  bool write_json = true;
  bool write_faces_csv = true;
  bool write_points_csv = true;
  bool write_qif = true;  // result.qif, QIF 3.0 Results (reports/qif_results.h)
  bool Check(std::string* error) const;
};

// Creates dir when missing and writes the selected files atomically. kInvalidInput naming the
// path when the directory cannot be created or a file cannot be written.
Status WriteResultFiles(const std::string& dir, const InspectionResult& result,
                        const ResultFileOptions& options = {});

// Reads a result directory back (for `cadinspect report`): result.json is required;
// points.csv is read when present (result->points stays empty otherwise). Fields not stored
// in the files (the registration's inlier mask, segmentation timings) stay default.
// kInvalidInput naming the file, line and key on malformed content or a newer schema.
Status ReadResultFiles(const std::string& dir, InspectionResult* result);

}  // namespace cadinspect
