#include "acquisition/scan_io.h"

#include <algorithm>
#include <cmath>

#include "acquisition/scan_io_internal.h"
#include "common/atomic_file.h"
#include "common/file_read.h"
#include "common/logging.h"
#include "common/number_format.h"
#include "common/ply_format.h"
#include "common/text_parse.h"

namespace cadinspect {
namespace scan_io_internal {
namespace {

// Index into ScanBuilder::have_ of a recognised field name (case-insensitive), or -1.
int RoleOf(const std::string& name) {
  std::string n = name;
  for (char& c : n) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  static const char* const kNames[][3] = {
      {"x", nullptr, nullptr},          {"y", nullptr, nullptr},          {"z", nullptr, nullptr},
      {"nx", "normal_x", nullptr},      {"ny", "normal_y", nullptr},      {"nz", "normal_z", nullptr},
      {"intensity", "scalar_intensity", "i"},
      {"sensor_x", nullptr, nullptr},   {"sensor_y", nullptr, nullptr},   {"sensor_z", nullptr, nullptr}};
  for (int role = 0; role < 10; ++role) {
    for (const char* alias : kNames[role]) {
      if (alias && n == alias) return role;
    }
  }
  return -1;
}

}  // namespace

int RepeatedField(const std::vector<std::string>& names, bool (*skip)(const std::string&)) {
  for (size_t i = 0; i < names.size(); ++i) {
    if (skip && skip(names[i])) continue;
    const int role = RoleOf(names[i]);
    for (size_t j = 0; j < i; ++j) {
      if (skip && skip(names[j])) continue;
      if (role >= 0 ? RoleOf(names[j]) == role : names[j] == names[i]) return static_cast<int>(i);
    }
  }
  return -1;
}

std::string RepeatedFieldMessage(const std::vector<std::string>& names, int repeated) {
  const int role = RoleOf(names[static_cast<size_t>(repeated)]);
  for (int j = 0; j < repeated; ++j) {
    const std::string& first = names[static_cast<size_t>(j)];
    if (role >= 0 ? RoleOf(first) == role : first == names[static_cast<size_t>(repeated)]) {
      const std::string& name = names[static_cast<size_t>(repeated)];
      return "field '" + name + "' (number " + std::to_string(repeated + 1) + ") repeats " +
             (first == name ? std::string("field ") + std::to_string(j + 1) : "'" + first + "', the same field");
    }
  }
  return "a repeated field";
}

ScanBuilder::ScanBuilder(Scan* scan, size_t capacity, double mm_per_unit, bool keep_extra)
    : scan_(scan), n_(capacity), scale_(mm_per_unit), keep_extra_(keep_extra) {
  *scan_ = Scan();
}

ScanBuilder::Target ScanBuilder::Add(const std::string& name) {
  const int role = RoleOf(name);
  if (role < 0) {
    if (!keep_extra_ || scan_->extra.count(name)) return {};
    std::vector<double>& column = scan_->extra[name];
    column.resize(n_);
    return {column.data(), 1, 1.0};
  }
  if (have_[role]) return {};
  have_[role] = true;
  // Component k of the array's first triple, none when there are no rows (no null + k). The
  // array is left uninitialised (Eigen vectors have a no-op constructor): the decoder writes
  // every value once; Finish() zeroes any component of a triple the file did not have.
  auto allocate = [&](std::vector<Eigen::Vector3d>* v, int k) -> double* {
    if (n_ == 0) return nullptr;
    if (v->empty()) v->resize(n_);
    return v->data()->data() + k;
  };
  if (role < 3) return {allocate(&scan_->points, role), 3, scale_};
  if (role < 6) return {allocate(&scan_->normals, role - 3), 3, 1.0};
  if (role == 6) {
    intensity_.assign(n_, 0.0);
    return {intensity_.data(), 1, 1.0};
  }
  return {allocate(&scan_->sensor_origins, role - 7), 3, scale_};
}

void ScanBuilder::Truncate(size_t n) {
  n_ = std::min(n, n_);
  if (!scan_->points.empty()) scan_->points.resize(n_);
  if (!scan_->normals.empty()) scan_->normals.resize(n_);
  if (!scan_->sensor_origins.empty()) scan_->sensor_origins.resize(n_);
  if (!intensity_.empty()) intensity_.resize(n_);
  for (auto& [name, column] : scan_->extra) column.resize(n_);
}

void ScanBuilder::Finish(const std::string& path, int64_t rows, int64_t cols, ScanReadInfo* info) {
  Scan& s = *scan_;
  if (!intensity_.empty()) s.intensity.assign(intensity_.begin(), intensity_.end());
  for (int first : {3, 7}) {  // a triple with only some components in the file: the rest are 0
    std::vector<Eigen::Vector3d>& v = first == 3 ? s.normals : s.sensor_origins;
    for (int k = 0; k < 3; ++k) {
      if (!v.empty() && !have_[first + k]) {
        for (auto& e : v) e[k] = 0.0;
      }
    }
  }
  // A grid whose missing normals/origins are all-zero is still a grid: only the points decide.
  if (rows > 0 && cols > 0 && static_cast<uint64_t>(rows) * static_cast<uint64_t>(cols) == n_ &&
      rows <= INT32_MAX && cols <= INT32_MAX) {
    s.rows = static_cast<int>(rows);
    s.cols = static_cast<int>(cols);
    return;
  }
  size_t kept = 0;
  for (size_t i = 0; i < n_; ++i) {
    if (!s.points[i].allFinite()) {
      if (info) info->dropped_indices.push_back(i);
      continue;
    }
    if (kept != i) {
      s.points[kept] = s.points[i];
      if (!s.normals.empty()) s.normals[kept] = s.normals[i];
      if (!s.intensity.empty()) s.intensity[kept] = s.intensity[i];
      if (!s.sensor_origins.empty()) s.sensor_origins[kept] = s.sensor_origins[i];
      for (auto& [name, column] : s.extra) column[kept] = column[i];
    }
    ++kept;
  }
  if (info) info->dropped_non_finite = n_ - kept;
  if (kept != n_) {
    CI_LOG(kWarning) << path << ": dropped " << (n_ - kept) << " of " << n_
                     << " points with NaN/Inf coordinates (unorganised cloud)";
    Truncate(kept);
    s.intensity.resize(kept);
  }
}

std::vector<WriteColumn> ScanWriteColumns(const Scan& scan, bool pcd_names) {
  std::vector<WriteColumn> columns;
  auto add3 = [&](const std::vector<Eigen::Vector3d>& v, const char* const names[3], bool geometry) {
    if (v.empty()) return;
    for (int k = 0; k < 3; ++k) columns.push_back({names[k], geometry, v.data()->data() + k, nullptr, 3});
  };
  static const char* const kXyz[3] = {"x", "y", "z"};
  static const char* const kNormals[3] = {"nx", "ny", "nz"};
  static const char* const kPcdNormals[3] = {"normal_x", "normal_y", "normal_z"};
  static const char* const kSensor[3] = {"sensor_x", "sensor_y", "sensor_z"};
  add3(scan.points, kXyz, true);
  add3(scan.normals, pcd_names ? kPcdNormals : kNormals, true);
  if (!scan.intensity.empty()) columns.push_back({"intensity", false, nullptr, scan.intensity.data(), 1});
  add3(scan.sensor_origins, kSensor, true);
  for (const auto& [name, column] : scan.extra) columns.push_back({name, false, column.data(), nullptr, 1});
  return columns;
}

Status CheckScanForWriting(const std::string& path, const Scan& scan) {
  const size_t n = scan.size();
  auto bad = [&](const std::string& what, size_t count) {
    return Status::InvalidArgument(path + ": cannot write scan: " + std::to_string(count) + " " + what +
                                   " for " + std::to_string(n) + " points");
  };
  if (!scan.normals.empty() && scan.normals.size() != n) return bad("normals", scan.normals.size());
  if (!scan.intensity.empty() && scan.intensity.size() != n) return bad("intensities", scan.intensity.size());
  if (!scan.sensor_origins.empty() && scan.sensor_origins.size() != n) return bad("sensor origins", scan.sensor_origins.size());
  if (scan.organised() && static_cast<size_t>(scan.rows) * static_cast<size_t>(scan.cols) != n) {
    return bad("grid cells (rows x cols)", static_cast<size_t>(scan.rows) * static_cast<size_t>(scan.cols));
  }
  for (const auto& [name, column] : scan.extra) {
    if (column.size() != n) return bad("values of extra property '" + name + "'", column.size());
    const bool word = !name.empty() && std::none_of(name.begin(), name.end(), [](char c) {
      return IsSpace(c) || c == ',' || c == ';' || static_cast<unsigned char>(c) < 0x21;
    });
    if (!word || RoleOf(name) >= 0) {
      return Status::InvalidArgument(path + ": cannot write scan: extra property name '" + name +
                                     "' must be one word and not a standard field");
    }
  }
  return Status::Ok();
}

void WriteBinaryRecords(std::ostream& out, const std::vector<WriteColumn>& columns,
                        const std::vector<ScalarType>& types, size_t n, bool swap_bytes) {
  size_t stride = 0;
  for (ScalarType t : types) stride += ScalarSize(t);
  constexpr size_t kChunkRecords = 1 << 15;
  std::string buffer(std::min(n, kChunkRecords) * stride, '\0');
  for (size_t begin = 0; begin < n; begin += kChunkRecords) {
    const size_t end = std::min(n, begin + kChunkRecords);
    char* p = buffer.data();
    for (size_t i = begin; i < end; ++i) {
      for (size_t c = 0; c < columns.size(); ++c) {
        StoreScalar(p, types[c], columns[c].Value(i), swap_bytes);
        p += ScalarSize(types[c]);
      }
    }
    out.write(buffer.data(), static_cast<std::streamsize>(p - buffer.data()));
  }
}

void WriteTextRecords(std::ostream& out, const std::vector<WriteColumn>& columns, size_t n, char sep) {
  constexpr size_t kChunkRecords = 1 << 14;
  std::string buffer;
  for (size_t begin = 0; begin < n; begin += kChunkRecords) {
    const size_t end = std::min(n, begin + kChunkRecords);
    buffer.clear();
    for (size_t i = begin; i < end; ++i) {
      for (size_t c = 0; c < columns.size(); ++c) {
        if (c) buffer.push_back(sep);
        AppendDouble(&buffer, columns[c].Value(i));
      }
      buffer.push_back('\n');
    }
    out.write(buffer.data(), static_cast<std::streamsize>(buffer.size()));
  }
}

}  // namespace scan_io_internal

namespace {

using scan_io_internal::ScanBuilder;

Status ReadPlyScan(const std::string& path, std::string_view file, const ScanReadOptions& options,
                   Scan* scan, ScanReadInfo* info) {
  PlyHeader header;
  Status status = ParsePlyHeader(path, file, &header);
  if (!status.ok()) return status;
  const int v = header.FindElement("vertex");
  if (v < 0) return ErrorAtLine(path, file, 0, "PLY file has no 'vertex' element");
  const PlyElement& element = header.elements[static_cast<size_t>(v)];
  std::vector<std::string> names;
  for (const PlyProperty& p : element.properties) names.push_back(p.name);
  if (const int repeated = scan_io_internal::RepeatedField(names); repeated >= 0) {
    return Status::InvalidInput(path + ": line " + std::to_string(element.header_line) + ": element 'vertex': " +
                                scan_io_internal::RepeatedFieldMessage(names, repeated));
  }
  ScanBuilder builder(scan, element.count, MillimetresPer(options.units), options.keep_extra_properties);
  std::vector<PlyBodyReader::Column> columns;
  for (size_t p = 0; p < element.properties.size(); ++p) {
    if (element.properties[p].is_list) continue;
    const ScanBuilder::Target t = builder.Add(element.properties[p].name);
    if (t.out) columns.push_back({static_cast<int>(p), t.out, t.stride, t.scale});
  }
  if (!builder.HasXyz()) {
    *scan = Scan();
    return Status::InvalidInput(path + ": line " + std::to_string(element.header_line) +
                                ": element 'vertex' lacks one of the properties x, y, z");
  }
  PlyBodyReader reader(path, file, header);
  status = reader.Read(static_cast<size_t>(v), columns);
  if (status.ok()) status = reader.Finish();
  if (!status.ok()) {
    *scan = Scan();
    return status;
  }
  info->format = PlyFormatName(header.encoding);
  builder.Finish(path, header.InfoInteger("num_rows"), header.InfoInteger("num_cols"), info);
  return Status::Ok();
}

Status WritePlyScan(const std::string& path, const Scan& scan, bool binary, const ScanWriteOptions& options) {
  const auto columns = scan_io_internal::ScanWriteColumns(scan, false);
  PlyHeader header;
  header.encoding = !binary ? PlyEncoding::kAscii
                    : options.big_endian ? PlyEncoding::kBinaryBigEndian
                                         : PlyEncoding::kBinaryLittleEndian;
  header.comments.push_back("written by cadinspect; coordinates in mm");
  if (scan.organised()) {
    header.obj_info.push_back("num_rows " + std::to_string(scan.rows));
    header.obj_info.push_back("num_cols " + std::to_string(scan.cols));
  }
  PlyElement vertex{"vertex", scan.size(), {}, 0};
  std::vector<ScalarType> types;
  for (const auto& c : columns) {
    const ScalarType t = scan_io_internal::WriteType(c, options);
    types.push_back(t);
    vertex.properties.push_back({c.name, t, false, ScalarType::kUint8});
  }
  header.elements.push_back(vertex);
  AtomicFile out(path, binary);
  if (!out.is_open()) return Status::InvalidInput(path + ": cannot create file");
  out.stream() << FormatPlyHeader(header);
  const bool swap = options.big_endian == HostIsLittleEndian();
  if (binary) {
    scan_io_internal::WriteBinaryRecords(out.stream(), columns, types, scan.size(), swap);
  } else {
    scan_io_internal::WriteTextRecords(out.stream(), columns, scan.size(), ' ');
  }
  return out.Commit();
}


}  // namespace

const char* ToString(ScanFormat format) {
  switch (format) {
    case ScanFormat::kPlyBinary: return "ply-binary";
    case ScanFormat::kPlyAscii: return "ply-ascii";
    case ScanFormat::kPcdBinary: return "pcd-binary";
    case ScanFormat::kPcdAscii: return "pcd-ascii";
    case ScanFormat::kXyz: return "xyz";
  }
  return "xyz";
}

bool FromString(const std::string& text, ScanFormat* format) {
  for (ScanFormat f : {ScanFormat::kPlyBinary, ScanFormat::kPlyAscii, ScanFormat::kPcdBinary,
                       ScanFormat::kPcdAscii, ScanFormat::kXyz}) {
    if (text == ToString(f)) {
      *format = f;
      return true;
    }
  }
  return false;
}

bool ScanFormatFromPath(const std::string& path, ScanFormat* format) {
  const std::string ext = LowerExtension(path);
  if (ext == "ply") *format = ScanFormat::kPlyBinary;
  else if (ext == "pcd") *format = ScanFormat::kPcdBinary;
  else if (ext == "xyz" || ext == "asc" || ext == "csv" || ext == "txt" || ext == "pts") *format = ScanFormat::kXyz;
  else return false;
  return true;
}

Status ReadScan(const std::string& path, const ScanReadOptions& options, Scan* scan, ScanReadInfo* info) {
  ScanReadInfo local_info;
  if (!info) info = &local_info;
  *info = ScanReadInfo();
  *scan = Scan();
  MappedFile mapped;
  Status status = MapFile(path, &mapped);
  if (!status.ok()) return status;
  info->bytes = mapped.size();
  const std::string_view file = mapped.view();
  ScanFormat claimed;
  const bool has_claim = ScanFormatFromPath(path, &claimed);
  const bool looks_ply = StartsWith(file, "ply\n") || StartsWith(file, "ply\r\n");
  const bool looks_pcd = StartsWith(file, "# .PCD") || StartsWith(file, "VERSION") || StartsWith(file, "FIELDS");
  if (has_claim ? (claimed == ScanFormat::kPlyBinary) : looks_ply) {
    status = ReadPlyScan(path, file, options, scan, info);
  } else if (has_claim ? (claimed == ScanFormat::kPcdBinary) : looks_pcd) {
    status = scan_io_internal::ReadPcd(path, file, options, scan, info);
  } else {
    status = scan_io_internal::ReadXyz(path, file, options, scan, info);
  }
  if (!status.ok()) {
    *scan = Scan();
    return status;
  }
  CI_LOG(kDebug) << path << ": " << info->format << ", " << scan->size() << " points";
  return Status::Ok();
}

Status WriteScan(const std::string& path, const Scan& scan, ScanFormat format, const ScanWriteOptions& options) {
  Status status = scan_io_internal::CheckScanForWriting(path, scan);
  if (!status.ok()) return status;
  switch (format) {
    case ScanFormat::kPlyBinary: return WritePlyScan(path, scan, true, options);
    case ScanFormat::kPlyAscii: return WritePlyScan(path, scan, false, options);
    case ScanFormat::kPcdBinary: return scan_io_internal::WritePcd(path, scan, true, options);
    case ScanFormat::kPcdAscii: return scan_io_internal::WritePcd(path, scan, false, options);
    case ScanFormat::kXyz: return scan_io_internal::WriteXyz(path, scan);
  }
  return Status::InvalidArgument(path + ": unknown scan format");
}

}  // namespace cadinspect
