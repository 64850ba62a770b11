#pragma once
// Scan files: PLY (ascii, binary le/be; float/double; extra properties kept), PCD (ascii,
// binary), XYZ/ASC/CSV (space, tab, comma or semicolon; optional header; optional normals).
//
// Per-point fields by name (PLY properties, PCD fields, XYZ/CSV header columns):
//   x y z                         -> Scan::points (scaled by the units option)
//   nx ny nz | normal_x normal_y normal_z  -> Scan::normals
//   intensity | scalar_intensity  -> Scan::intensity
//   sensor_x sensor_y sensor_z    -> Scan::sensor_origins (scaled by the units option)
//   anything else (scalar)        -> Scan::extra[name] (unitless, as in the file)
// XYZ without a header line: 3 columns x y z; 4: x y z intensity; 6: x y z nx ny nz;
// 7: x y z nx ny nz intensity; any other count >= 3: x y z then extra "column_4", ...
// Lines starting with '#' or '//' are comments; a comment line right before the first data
// line whose words match the column count is taken as the header ("//X,Y,Z,Nx,Ny,Nz").
//
// NaN/Inf coordinates. An unorganised cloud drops every point with a non-finite coordinate
// and reports the count and their file positions in ScanReadInfo (and logs it). An organised grid
// (PCD HEIGHT > 1, or a PLY with "obj_info num_rows R" and "obj_info num_cols C" where
// R * C == vertex count) keeps them as invalid cells, so rows * cols == #P still holds.
// Non-numeric tokens are an error naming the line.
//
// PCD: DATA ascii and binary are read; binary_compressed is refused with a message. A
// VIEWPOINT with a non-zero translation (and no sensor_x/y/z fields) becomes the sensor
// origin of every point.

#include <string>
#include <vector>

#include "acquisition/scan.h"
#include "common/status.h"
#include "common/units.h"

namespace cadinspect {

struct ScanReadOptions {
  LengthUnit units = LengthUnit::kMillimetre;  // unit of the file's coordinates (XYZ/PLY/PCD carry none)
  bool keep_extra_properties = true;           // keep unrecognised properties in Scan::extra
  bool Check(std::string* error) const { return true; }
};

// format is "ply-ascii", "ply-binary-le", "ply-binary-be", "pcd-ascii", "pcd-binary", "xyz".
struct ScanReadInfo {
  std::string format;
  size_t dropped_non_finite = 0;  // unorganised points dropped for NaN/Inf coordinates
  // Their positions in the file (0-based, ascending): the file's point i is the scan's point
  // i - (number of entries < i) when i is not listed.
  std::vector<size_t> dropped_indices;
  size_t bytes = 0;               // file size
};

// Reads a scan. The format comes from the extension (.ply, .pcd, .xyz/.asc/.csv/.txt/.pts)
// and the content must agree with it (a .ply that is not PLY is an error); an unknown
// extension is detected from the content. Errors (StatusCode::kInvalidInput) name the file
// and the line or byte offset; a header promising more data than the file holds is an error
// before anything is allocated. On error *scan is left empty.
Status ReadScan(const std::string& path, const ScanReadOptions& options, Scan* scan,
                ScanReadInfo* info);

enum class ScanFormat { kPlyBinary, kPlyAscii, kPcdBinary, kPcdAscii, kXyz };
const char* ToString(ScanFormat format);  // "ply-binary", "ply-ascii", "pcd-binary", "pcd-ascii", "xyz"
bool FromString(const std::string& text, ScanFormat* format);

struct ScanWriteOptions {
  bool single_precision = false;  // binary PLY/PCD coordinates as float32 (default float64: exact round trip)
  bool big_endian = false;        // binary PLY only: binary_big_endian
};

// Writes points, normals, intensity, sensor origins and extra properties (PLY properties, PCD
// fields, XYZ/CSV columns with a header line when there is more than x y z), atomically
// (temporary name, then rename: never a partial file). Numbers in text formats are the
// shortest decimal that reads back exactly. An organised scan keeps its grid in PLY
// (obj_info num_rows/num_cols) and PCD (WIDTH/HEIGHT); XYZ has no grid. XYZ uses commas for
// a .csv path, spaces otherwise.
Status WriteScan(const std::string& path, const Scan& scan, ScanFormat format,
                 const ScanWriteOptions& options = {});
// Format from the file name's extension (.ply binary, .pcd binary, .xyz/.asc/.csv/.txt/.pts xyz).
bool ScanFormatFromPath(const std::string& path, ScanFormat* format);

}  // namespace cadinspect
