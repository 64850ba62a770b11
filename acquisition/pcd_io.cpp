// PCD (Point Cloud Library) point files, v0.6/0.7 headers, DATA ascii and binary.
#include <cmath>
#include <iterator>

#include "acquisition/scan_io_internal.h"
#include "common/atomic_file.h"
#include "common/text_parse.h"

namespace cadinspect::scan_io_internal {
namespace {

// PCD TYPE letter + SIZE to a scalar type.
bool PcdType(char type, uint64_t size, ScalarType* out) {
  if (type == 'I' && size == 1) *out = ScalarType::kInt8;
  else if (type == 'U' && size == 1) *out = ScalarType::kUint8;
  else if (type == 'I' && size == 2) *out = ScalarType::kInt16;
  else if (type == 'U' && size == 2) *out = ScalarType::kUint16;
  else if (type == 'I' && size == 4) *out = ScalarType::kInt32;
  else if (type == 'U' && size == 4) *out = ScalarType::kUint32;
  else if (type == 'F' && size == 4) *out = ScalarType::kFloat32;
  else if (type == 'F' && size == 8) *out = ScalarType::kFloat64;
  else return false;
  return true;
}

struct PcdHeader {
  std::vector<std::string> fields;
  std::vector<uint64_t> sizes;
  std::vector<std::string> types;
  std::vector<uint64_t> counts;
  uint64_t width = 0;
  uint64_t height = 1;
  uint64_t points = 0;
  bool have_width = false;
  bool have_points = false;
  double viewpoint[7] = {0, 0, 0, 1, 0, 0, 0};
  std::string data;
  size_t data_offset = 0;
  size_t points_line_offset = 0;  // for messages about the point count
  size_t fields_line_offset = 0;  // ... about the fields
  size_t count_line_offset = 0;   // ... about the COUNT line (the FIELDS line when there is none)
};

constexpr const char* kPcdKeys[] = {"VERSION", "FIELDS", "SIZE", "TYPE", "COUNT", "WIDTH", "HEIGHT", "VIEWPOINT", "POINTS", "DATA"};

Status ParsePcdHeader(const std::string& path, std::string_view file, PcdHeader* h) {
  size_t pos = 0;
  bool have_data = false;
  size_t seen_at[std::size(kPcdKeys)] = {};  // line of each key, 0: not seen
  while (pos < file.size() && !have_data) {
    const size_t line_start = pos;
    const std::string_view line = Trim(NextLine(file, &pos));
    if (line.empty() || line[0] == '#') continue;
    auto error = [&](const std::string& m) { return ErrorAtLine(path, file, line_start, m); };
    size_t p = 0;
    const std::string key(NextToken(line, &p));
    for (size_t k = 0; k < std::size(kPcdKeys); ++k) {
      if (key != kPcdKeys[k]) continue;
      if (seen_at[k] > 0) return error("a second " + key + " line (the first is line " + std::to_string(seen_at[k]) + ")");
      seen_at[k] = LineNumberAt(file, line_start);
    }
    std::vector<std::string_view> values;
    for (std::string_view t = NextToken(line, &p); !t.empty(); t = NextToken(line, &p)) values.push_back(t);
    auto uints = [&](std::vector<uint64_t>* out) {
      for (std::string_view v : values) {
        uint64_t u = 0;
        if (!ParseUint64Token(v, &u)) return false;
        out->push_back(u);
      }
      return true;
    };
    auto one_uint = [&](uint64_t* out) { return values.size() == 1 && ParseUint64Token(values[0], out); };
    if (key == "VERSION") {
    } else if (key == "FIELDS") {
      for (std::string_view v : values) h->fields.emplace_back(v);
      h->fields_line_offset = line_start;
    } else if (key == "SIZE") {
      if (!uints(&h->sizes)) return error("malformed SIZE line");
    } else if (key == "TYPE") {
      for (std::string_view v : values) h->types.emplace_back(v);
    } else if (key == "COUNT") {
      if (!uints(&h->counts)) return error("malformed COUNT line");
      h->count_line_offset = line_start;
    } else if (key == "WIDTH") {
      if (!one_uint(&h->width)) return error("malformed WIDTH line");
      h->have_width = true;
    } else if (key == "HEIGHT") {
      if (!one_uint(&h->height)) return error("malformed HEIGHT line");
    } else if (key == "POINTS") {
      if (!one_uint(&h->points)) return error("malformed POINTS line");
      h->have_points = true;
      h->points_line_offset = line_start;
    } else if (key == "VIEWPOINT") {
      if (values.size() != 7) return error("VIEWPOINT needs 7 numbers (tx ty tz qw qx qy qz)");
      for (int k = 0; k < 7; ++k) {
        if (!ParseDoubleToken(values[static_cast<size_t>(k)], &h->viewpoint[k])) return error("malformed VIEWPOINT line");
      }
    } else if (key == "DATA") {
      if (values.size() != 1) return error("malformed DATA line");
      h->data = std::string(values[0]);
      have_data = true;
    } else {
      return error("not a PCD header line: " + DescribeTokenAt(line, 0) +
                   " (expected VERSION, FIELDS, SIZE, TYPE, COUNT, WIDTH, HEIGHT, VIEWPOINT, POINTS or DATA)");
    }
  }
  if (!have_data) return ErrorAtLine(path, file, file.size(), "PCD header has no DATA line");
  h->data_offset = pos;
  const size_t n = h->fields.size();
  if (n == 0) return ErrorAtLine(path, file, 0, "PCD header has no FIELDS line");
  if (h->counts.empty()) {
    h->counts.assign(n, 1);
    h->count_line_offset = h->fields_line_offset;
  }
  if (h->sizes.size() != n || h->types.size() != n || h->counts.size() != n) {
    return ErrorAtLine(path, file, 0, "PCD FIELDS, SIZE, TYPE and COUNT list different numbers of fields");
  }
  if (!h->have_width) return ErrorAtLine(path, file, 0, "PCD header has no WIDTH line");
  uint64_t cells = 0;
  if (!CheckedMul(h->width, h->height, &cells)) return ErrorAtLine(path, file, 0, "PCD WIDTH * HEIGHT overflows");
  if (!h->have_points) h->points = cells;
  if (h->points != cells) {
    return ErrorAtLine(path, file, h->points_line_offset,
                       "POINTS " + std::to_string(h->points) + " differs from WIDTH * HEIGHT = " + std::to_string(cells));
  }
  return Status::Ok();
}

}  // namespace

Status ReadPcd(const std::string& path, std::string_view file, const ScanReadOptions& options,
               Scan* scan, ScanReadInfo* info) {
  PcdHeader h;
  Status status = ParsePcdHeader(path, file, &h);
  if (!status.ok()) return status;
  if (h.data == "binary_compressed") {
    return ErrorAtLine(path, file, h.data_offset - 1,
                       "PCD DATA binary_compressed is not supported; convert it to binary first "
                       "(pcl_convert_pcd_ascii_binary IN OUT 1)");
  }
  if (h.data != "ascii" && h.data != "binary") {
    return ErrorAtLine(path, file, h.data_offset - 1, "unknown PCD DATA '" + h.data + "' (expected ascii or binary)");
  }
  const bool binary = h.data == "binary";
  if (const int repeated = RepeatedField(h.fields, [](const std::string& name) { return name == "_"; }); repeated >= 0) {
    return ErrorAtLine(path, file, h.fields_line_offset, "PCD FIELDS: " + RepeatedFieldMessage(h.fields, repeated));
  }
  // Values per point and bytes per record, checked against the file before the per-value table
  // is built: COUNT 1111111111 would otherwise allocate gigabytes.
  uint64_t values_per_point = 0, record_bytes = 0;
  for (size_t f = 0; f < h.fields.size(); ++f) {
    uint64_t bytes = 0;
    if (__builtin_add_overflow(values_per_point, h.counts[f], &values_per_point) ||
        !CheckedMul(h.counts[f], h.sizes[f], &bytes) || __builtin_add_overflow(record_bytes, bytes, &record_bytes)) {
      return ErrorAtLine(path, file, h.count_line_offset, "PCD field '" + h.fields[f] + "': COUNT " +
                                                              std::to_string(h.counts[f]) + " overflows the record size");
    }
  }
  const uint64_t available = file.size() - h.data_offset;
  const uint64_t per_point = binary ? record_bytes : values_per_point;
  if (h.points > 0 && per_point > available) {
    return ErrorAtLine(path, file, h.count_line_offset,
                       "one point has " + std::to_string(values_per_point) + " values (" + std::to_string(record_bytes) +
                           " bytes, the sum of COUNT x SIZE), more than the " + std::to_string(available) +
                           " bytes that follow the header (a corrupt COUNT or SIZE)");
  }
  size_t data_end = h.data_offset;
  SkipWhitespace(file, &data_end);
  if (h.points == 0) {
    if (data_end < file.size()) {
      return ErrorAtLine(path, file, h.points_line_offset,
                         "the header declares 0 points (WIDTH " + std::to_string(h.width) + ", HEIGHT " + std::to_string(h.height) +
                             ") but " + std::to_string(file.size() - h.data_offset) + " bytes of data follow it");
    }
    *scan = Scan();
    info->format = binary ? "pcd-binary" : "pcd-ascii";
    return Status::Ok();
  }
  // Each field value: its offset in a binary record and its type.
  struct Value {
    std::string name;
    size_t offset;
    ScalarType type;
  };
  std::vector<Value> values;
  size_t stride = 0;
  for (size_t f = 0; f < h.fields.size(); ++f) {
    ScalarType type;
    if (h.types[f].size() != 1 || !PcdType(h.types[f][0], h.sizes[f], &type)) {
      return ErrorAtLine(path, file, 0, "PCD field '" + h.fields[f] + "' has unsupported TYPE " + h.types[f] +
                                            " SIZE " + std::to_string(h.sizes[f]));
    }
    for (uint64_t k = 0; k < h.counts[f]; ++k) {
      values.push_back({h.counts[f] == 1 ? h.fields[f] : h.fields[f] + "_" + std::to_string(k), stride, type});
      stride += ScalarSize(type);
    }
  }
  // Checked against the file size before allocating: a header may declare 10^12 points.
  uint64_t needed = 0;
  if (!CheckedMul(h.points, binary ? stride : values.size(), &needed) || needed > available) {
    return ErrorAtLine(path, file, h.points_line_offset,
                       "header declares " + std::to_string(h.points) + " points of at least " +
                           std::to_string(binary ? stride : values.size()) + (binary ? " bytes" : " values") +
                           " each, but only " + std::to_string(available) + " bytes follow the header (truncated or corrupt file)");
  }
  const double mm = MillimetresPer(options.units);
  ScanBuilder builder(scan, h.points, mm, options.keep_extra_properties);
  std::vector<ScanBuilder::Target> targets;
  for (const Value& v : values) targets.push_back(v.name == "_" ? ScanBuilder::Target{} : builder.Add(v.name));
  if (!builder.HasXyz()) {
    *scan = Scan();
    return ErrorAtLine(path, file, 0, "PCD FIELDS lack one of x, y, z");
  }
  if (binary) {
    std::vector<BinaryColumn> columns;
    for (size_t j = 0; j < values.size(); ++j) {
      if (targets[j].out) columns.push_back({values[j].offset, values[j].type, targets[j].out, targets[j].stride, targets[j].scale});
    }
    if (needed != available) {
      *scan = Scan();
      return ErrorAtByte(path, h.data_offset + needed,
                         std::to_string(available - needed) + " bytes of data follow the " + std::to_string(h.points) +
                             " points the header declares (a wrong WIDTH/HEIGHT/POINTS, or bytes inserted)");
    }
    DecodeBinaryColumns(file.data() + h.data_offset, h.points, stride, !HostIsLittleEndian(), columns);
  } else {
    size_t pos = h.data_offset;
    for (uint64_t i = 0; i < h.points; ++i) {
      for (size_t j = 0; j < values.size(); ++j) {
        SkipWhitespace(file, &pos);
        double value = 0.0;
        if (!ParseDouble(file, &pos, &value)) {
          *scan = Scan();
          return ErrorAtLine(path, file, pos, "point " + std::to_string(i) + ", field '" + values[j].name +
                                                  "': expected a number, found " + DescribeTokenAt(file, pos));
        }
        if (targets[j].out) targets[j].out[i * targets[j].stride] = value * targets[j].scale;
      }
    }
    SkipWhitespace(file, &pos);
    if (pos < file.size()) {
      *scan = Scan();
      return ErrorAtLine(path, file, pos, "data after the " + std::to_string(h.points) + " points the header declares: " +
                                              DescribeTokenAt(file, pos) + " (a wrong WIDTH/HEIGHT/POINTS, or rows inserted)");
    }
  }
  const Eigen::Vector3d viewpoint(h.viewpoint[0], h.viewpoint[1], h.viewpoint[2]);
  if (scan->sensor_origins.empty() && viewpoint != Eigen::Vector3d::Zero()) {
    scan->sensor_origins.assign(h.points, viewpoint * mm);
  }
  info->format = binary ? "pcd-binary" : "pcd-ascii";
  builder.Finish(path, h.height > 1 ? static_cast<int64_t>(h.height) : 0, static_cast<int64_t>(h.width), info);
  return Status::Ok();
}

Status WritePcd(const std::string& path, const Scan& scan, bool binary, const ScanWriteOptions& options) {
  const auto columns = ScanWriteColumns(scan, true);
  std::vector<ScalarType> types;
  std::string fields = "FIELDS", sizes = "SIZE", type_letters = "TYPE", counts = "COUNT";
  for (const WriteColumn& c : columns) {
    types.push_back(WriteType(c, options));
    fields += " " + c.name;
    sizes += " " + std::to_string(ScalarSize(types.back()));
    type_letters += " F";
    counts += " 1";
  }
  const size_t width = scan.organised() ? static_cast<size_t>(scan.cols) : scan.size();
  const size_t height = scan.organised() ? static_cast<size_t>(scan.rows) : 1;
  AtomicFile out(path, binary);
  if (!out.is_open()) return Status::InvalidInput(path + ": cannot create file");
  out.stream() << "# .PCD v0.7 - Point Cloud Data file format (written by cadinspect; mm)\nVERSION 0.7\n"
               << fields << "\n" << sizes << "\n" << type_letters << "\n" << counts << "\nWIDTH " << width
               << "\nHEIGHT " << height << "\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS " << scan.size() << "\nDATA "
               << (binary ? "binary" : "ascii") << "\n";
  if (binary) {
    WriteBinaryRecords(out.stream(), columns, types, scan.size(), !HostIsLittleEndian());
  } else {
    WriteTextRecords(out.stream(), columns, scan.size(), ' ');
  }
  return out.Commit();
}

}  // namespace cadinspect::scan_io_internal
