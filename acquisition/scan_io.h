#pragma once
// Scan files: PLY (ascii, binary le/be; float/double; extra properties kept), PCD (ascii,
// binary), XYZ/ASC/CSV (space, tab, comma or semicolon; optional header; optional normals).

#include <string>

#include "acquisition/scan.h"
#include "common/status.h"
#include "common/units.h"

namespace cadinspect {

struct ScanReadOptions {
  LengthUnit units = LengthUnit::kMillimetre;  // unit of the file's coordinates (XYZ/PLY/PCD carry none)
};

// format is "ply-ascii", "ply-binary-le", "ply-binary-be", "pcd-ascii", "pcd-binary", "xyz".
struct ScanReadInfo {
  std::string format;
  size_t dropped_non_finite = 0;  // unorganised points dropped for NaN/Inf coordinates
  size_t bytes = 0;
};

// Reads a scan; format detected from content and extension. Errors name the file and the line
// or byte offset (StatusCode::kInvalidInput); a header promising more data than the file
// holds is an error before anything is allocated.
Status ReadScan(const std::string& path, const ScanReadOptions& options, Scan* scan,
                ScanReadInfo* info);

enum class ScanFormat { kPlyBinary, kPlyAscii, kPcdBinary, kPcdAscii, kXyz };
// Writes points, normals and extra properties (extra: PLY/PCD properties or CSV columns),
// atomically.
Status WriteScan(const std::string& path, const Scan& scan, ScanFormat format);
// Format from the file name's extension (.ply binary, .pcd binary, .xyz/.asc/.csv/.txt xyz).
bool ScanFormatFromPath(const std::string& path, ScanFormat* format);

}  // namespace cadinspect
