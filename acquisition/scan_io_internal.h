#pragma once
// Internals shared by the scan readers/writers (scan_io.cpp PLY, pcd_io.cpp, xyz_io.cpp).
// Not part of the acquisition interface: include acquisition/scan_io.h instead.

#include <ostream>
#include <string>
#include <string_view>
#include <vector>

#include "acquisition/scan_io.h"
#include "common/binary_scalars.h"

namespace cadinspect::scan_io_internal {

// Fills a Scan from named per-point fields: Add(name) says where a field's values go, the
// format decoder writes them there, Finish() applies the NaN/Inf policy of scan_io.h.
class ScanBuilder {
 public:
  struct Target {
    double* out = nullptr;  // nullptr: the field is ignored
    size_t stride = 1;
    double scale = 1.0;
  };
  // capacity: points the decoder may write (an upper bound for XYZ, exact otherwise).
  ScanBuilder(Scan* scan, size_t capacity, double mm_per_unit, bool keep_extra);
  // Where field `name` (x, nx, normal_x, intensity, sensor_x, other) goes; a repeated name is
  // ignored (readers refuse them first, RepeatedField).
  Target Add(const std::string& name);
  bool HasXyz() const { return have_[0] && have_[1] && have_[2]; }
  // Keeps the first n points of the capacity (XYZ, whose point count is known at the end).
  void Truncate(size_t n);
  // Intensity to float; an organised grid (rows * cols == #P) keeps NaN cells, otherwise
  // non-finite points are dropped and counted in info->dropped_non_finite (and logged).
  void Finish(const std::string& path, int64_t rows, int64_t cols, ScanReadInfo* info);

 private:
  Scan* scan_;
  size_t n_;
  double scale_;
  bool keep_extra_;
  bool have_[10] = {};  // x y z nx ny nz intensity sx sy sz
  std::vector<double> intensity_;
};

// Index of the first of names that repeats an earlier one (the same name, or another name of
// the same field: nx and normal_x), or -1. Skipped: names for which skip(name) is true.
int RepeatedField(const std::vector<std::string>& names, bool (*skip)(const std::string&) = nullptr);
// "'y' (line 3) is the same field as 'normal_y'"-style text for a repeated field of a reader.
std::string RepeatedFieldMessage(const std::vector<std::string>& names, int repeated);

// A column of a scan to write: values src[i * stride] (double) or src_f[i] (float).
struct WriteColumn {
  std::string name;
  bool is_geometry = false;  // points, normals, sensor origins: float32 under single_precision
  const double* src = nullptr;
  const float* src_f = nullptr;
  size_t stride = 1;
  double Value(size_t i) const { return src ? src[i * stride] : static_cast<double>(src_f[i]); }
};
// float32 for float sources and, under single_precision, geometry; float64 otherwise.
inline ScalarType WriteType(const WriteColumn& c, const ScanWriteOptions& options) {
  return c.src_f || (c.is_geometry && options.single_precision) ? ScalarType::kFloat32 : ScalarType::kFloat64;
}
// Columns of scan in order x y z, normals, intensity, sensor origins, extras; names in PLY
// style (nx, sensor_x) or PCD style (normal_x) when pcd_names.
std::vector<WriteColumn> ScanWriteColumns(const Scan& scan, bool pcd_names);
// Appends records i in [0, n) to out: binary (each column as types[c]) or text (values
// separated by sep, one record per line). Writes in chunks so memory stays bounded.
void WriteBinaryRecords(std::ostream& out, const std::vector<WriteColumn>& columns,
                        const std::vector<ScalarType>& types, size_t n, bool swap_bytes);
void WriteTextRecords(std::ostream& out, const std::vector<WriteColumn>& columns, size_t n, char sep);
// kInvalidArgument when the scan's arrays disagree in size or an extra name is not a word.
Status CheckScanForWriting(const std::string& path, const Scan& scan);

Status ReadPcd(const std::string& path, std::string_view file, const ScanReadOptions& options,
               Scan* scan, ScanReadInfo* info);
Status WritePcd(const std::string& path, const Scan& scan, bool binary, const ScanWriteOptions& options);
Status ReadXyz(const std::string& path, std::string_view file, const ScanReadOptions& options,
               Scan* scan, ScanReadInfo* info);
Status WriteXyz(const std::string& path, const Scan& scan);

}  // namespace cadinspect::scan_io_internal
