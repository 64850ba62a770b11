#include "acquisition/truth_io.h"

#include <charconv>
#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "common/atomic_file.h"
#include "common/file_read.h"
#include "common/json_text.h"
#include "common/number_format.h"
#include "common/text_parse.h"

namespace cadinspect {
namespace {

using Json = nlohmann::ordered_json;

constexpr const char* kFormat = "cadinspect-scan-truth";
constexpr int kVersion = 1;
constexpr const char* kCsvHeader =
    "index,face_id,true_deviation_mm,measured_deviation_mm,kind,foot_x_mm,foot_y_mm,foot_z_mm,view";
constexpr int kCsvColumns = 9;

constexpr const char* kKindNames[] = {"surface", "speckle", "multipath", "clutter"};

// Fixed 6 decimals (1 nm): stable text for per-point values; "nan" when not finite.
void AppendFixedOrNan(std::string* out, double v) {
  if (!std::isfinite(v)) {
    out->append("nan");
    return;
  }
  cadinspect::AppendFixed(out, v, 6);
}

Json MatrixRows(const RigidTransform& t) {
  const Eigen::Matrix4d m = t.Matrix();
  Json rows = Json::array();
  for (int r = 0; r < 4; ++r) rows.push_back({m(r, 0), m(r, 1), m(r, 2), m(r, 3)});
  return rows;
}

bool ParseMatrix(const Json& j, Eigen::Matrix4d* m) {
  std::vector<double> values;
  if (!j.is_array()) return false;
  if (j.size() == 4) {
    for (const Json& row : j) {
      if (!row.is_array() || row.size() != 4) return false;
      for (const Json& v : row) {
        if (!v.is_number()) return false;
        values.push_back(v.get<double>());
      }
    }
  } else if (j.size() == 16) {
    for (const Json& v : j) {
      if (!v.is_number()) return false;
      values.push_back(v.get<double>());
    }
  } else {
    return false;
  }
  for (int i = 0; i < 16; ++i) (*m)(i / 4, i % 4) = values[static_cast<size_t>(i)];
  return m->allFinite();
}

std::string CsvText(const ScanTruth& truth) {
  std::string out;
  out.reserve(truth.points.size() * 80 + 128);
  out.append(kCsvHeader).append("\n");
  for (size_t i = 0; i < truth.points.size(); ++i) {
    const PointTruth& p = truth.points[i];
    out.append(std::to_string(i)).append(",").append(std::to_string(p.face_id)).append(",");
    AppendFixedOrNan(&out, p.true_deviation_mm);
    out.append(",");
    AppendFixedOrNan(&out, p.measured_deviation_mm);
    out.append(",").append(ToString(p.kind));
    for (int k = 0; k < 3; ++k) {
      out.append(",");
      AppendFixedOrNan(&out, p.foot_in_cad[k]);
    }
    out.append(",").append(std::to_string(p.view)).append("\n");
  }
  return out;
}

Status ParseCsv(const std::string& path, const std::string& text, std::vector<PointTruth>* points) {
  size_t pos = 0;
  const std::string_view view(text);
  const std::string_view header = Trim(NextLine(view, &pos));
  if (!header.starts_with("index,face_id,true_deviation_mm")) {
    return ErrorAtLine(path, view, 0, "header must start with index,face_id,true_deviation_mm");
  }
  points->clear();
  while (pos < view.size()) {
    const size_t line_start = pos;
    const std::string_view line = Trim(NextLine(view, &pos));
    if (line.empty()) continue;
    std::vector<std::string_view> fields;
    size_t b = 0;
    for (size_t e = 0; e <= line.size(); ++e) {
      if (e == line.size() || line[e] == ',') {
        fields.push_back(line.substr(b, e - b));
        b = e + 1;
      }
    }
    if (fields.size() != static_cast<size_t>(kCsvColumns)) {
      return ErrorAtLine(path, view, line_start, "expected " + std::to_string(kCsvColumns) + " columns, found " +
                                                    std::to_string(fields.size()));
    }
    uint64_t index = 0;
    int64_t face = 0, view_index = 0;
    PointTruth p;
    double foot[3];
    if (!ParseUint64Token(fields[0], &index) || index != points->size()) {
      return ErrorAtLine(path, view, line_start, "index must be " + std::to_string(points->size()));
    }
    if (!ParseInt64Token(fields[1], &face) || face < 0) {
      return ErrorAtLine(path, view, line_start, "face_id must be a whole number >= 0");
    }
    if (!ParseDoubleToken(fields[2], &p.true_deviation_mm) || !ParseDoubleToken(fields[3], &p.measured_deviation_mm) ||
        !ParseDoubleToken(fields[5], &foot[0]) || !ParseDoubleToken(fields[6], &foot[1]) ||
        !ParseDoubleToken(fields[7], &foot[2])) {
      return ErrorAtLine(path, view, line_start, "a deviation or foot coordinate is not a number");
    }
    if (!FromString(std::string(fields[4]), &p.kind)) {
      return ErrorAtLine(path, view, line_start, "kind must be surface, speckle, multipath or clutter");
    }
    if (!ParseInt64Token(fields[8], &view_index) || view_index < 0) {
      return ErrorAtLine(path, view, line_start, "view must be a whole number >= 0");
    }
    p.face_id = static_cast<int>(face);
    p.view = static_cast<int>(view_index);
    p.foot_in_cad = Eigen::Vector3d(foot[0], foot[1], foot[2]);
    points->push_back(p);
  }
  return Status::Ok();
}

}  // namespace

const char* ToString(PointKind kind) { return kKindNames[static_cast<int>(kind)]; }

bool FromString(const std::string& text, PointKind* kind) {
  for (int i = 0; i < 4; ++i) {
    if (text == kKindNames[i]) {
      *kind = static_cast<PointKind>(i);
      return true;
    }
  }
  return false;
}

size_t ScanTruth::CountKind(PointKind kind) const {
  size_t n = 0;
  for (const PointTruth& p : points) n += p.kind == kind ? 1 : 0;
  return n;
}

double ScanTruth::OutlierFraction() const {
  if (points.empty()) return 0.0;
  return 1.0 - static_cast<double>(CountKind(PointKind::kSurface)) / static_cast<double>(points.size());
}

std::string TruthCsvPathFor(const std::string& json_path) {
  return std::filesystem::path(json_path).replace_extension(".csv").string();
}

Status WriteScanTruth(const std::string& json_path, const ScanTruth& truth) {
  const std::string csv_path = TruthCsvPathFor(json_path);
  if (csv_path == json_path) return Status::InvalidArgument(json_path + ": the truth file must not end in .csv");
  Json j;
  j["format"] = kFormat;
  j["version"] = kVersion;
  j["cad_from_scan"] = MatrixRows(truth.cad_from_scan);
  j["scan_from_cad"] = MatrixRows(truth.cad_from_scan.Inverse());
  j["seed"] = truth.seed;
  j["cad"] = truth.cad_path;
  j["points_csv"] = std::filesystem::path(csv_path).filename().string();
  j["csv_columns"] = kCsvHeader;
  j["point_count"] = truth.points.size();
  j["counts"] = {{"surface", truth.CountKind(PointKind::kSurface)},
                 {"speckle", truth.CountKind(PointKind::kSpeckle)},
                 {"multipath", truth.CountKind(PointKind::kMultipath)},
                 {"clutter", truth.CountKind(PointKind::kClutter)}};
  j["outlier_fraction"] = truth.OutlierFraction();
  j["defects_yaml"] = truth.defects_yaml;
  j["sensor_yaml"] = truth.sensor_yaml;

  AtomicFile csv(csv_path);
  if (!csv.is_open()) return Status::InvalidInput(csv_path + ": cannot create file");
  csv.stream() << CsvText(truth);
  AtomicFile json(json_path);
  if (!json.is_open()) return Status::InvalidInput(json_path + ": cannot create file");
  json.stream() << DumpJson(j, 2) << "\n";
  Status st = csv.Commit();
  if (!st.ok()) return st;
  st = json.Commit();
  if (!st.ok()) std::remove(csv_path.c_str());
  return st;
}

Status ReadScanTruth(const std::string& json_path, ScanTruth* truth) {
  std::string text;
  Status st = ReadFileBytes(json_path, &text);
  if (!st.ok()) return st;
  Json j;
  try {
    j = Json::parse(text);
  } catch (const Json::parse_error& e) {
    return Status::InvalidInput(json_path + ": byte " + std::to_string(e.byte) + ": not valid JSON");
  }
  if (!j.is_object()) return Status::InvalidInput(json_path + ": must hold a JSON object");
  ScanTruth result;
  Eigen::Matrix4d m;
  if (!j.contains("cad_from_scan") || !ParseMatrix(j["cad_from_scan"], &m)) {
    return Status::InvalidInput(json_path + ": \"cad_from_scan\" must be a 4x4 matrix (4 rows of 4 numbers or 16 numbers)");
  }
  result.cad_from_scan = RigidTransform::FromMatrix(m);
  try {
    if (j.contains("seed")) result.seed = j["seed"].get<uint64_t>();
    if (j.contains("cad")) result.cad_path = j["cad"].get<std::string>();
    if (j.contains("defects_yaml")) result.defects_yaml = j["defects_yaml"].get<std::string>();
    if (j.contains("sensor_yaml")) result.sensor_yaml = j["sensor_yaml"].get<std::string>();
    if (!j.contains("points_csv")) return Status::InvalidInput(json_path + ": \"points_csv\" is missing");
    const std::string name = j["points_csv"].get<std::string>();
    const std::filesystem::path csv_path = std::filesystem::path(json_path).parent_path() / name;
    std::string csv;
    st = ReadFileBytes(csv_path.string(), &csv);
    if (st.ok()) st = ParseCsv(csv_path.string(), csv, &result.points);
    if (!st.ok()) return st;
    if (j.contains("point_count") && j["point_count"].get<size_t>() != result.points.size()) {
      return Status::InvalidInput(json_path + ": \"point_count\" is " + std::to_string(j["point_count"].get<size_t>()) +
                                  " but " + csv_path.string() + " holds " + std::to_string(result.points.size()) +
                                  " rows");
    }
  } catch (const Json::exception& e) {
    return Status::InvalidInput(json_path + ": " + e.what());
  }
  *truth = std::move(result);
  return Status::Ok();
}

}  // namespace cadinspect
