#include "reports/result_files.h"

#include <tbb/task_group.h>

#include <charconv>
#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "common/atomic_file.h"
#include "common/file_read.h"
#include "common/json_text.h"
#include "common/logging.h"
#include "common/number_format.h"
#include "common/text_parse.h"
#include "reports/qif_results.h"
#include "registration/registration_json.h"

namespace cadinspect {
namespace {

using Json = nlohmann::ordered_json;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// ----- number formatting (locale-free, fixed) ------------------------------------------------

void AppendNumber(std::string* out, double v, std::chars_format format, int precision) {
  if (std::isnan(v)) {
    out->append("nan");
    return;
  }
  if (std::isinf(v)) {
    out->append(v > 0 ? "inf" : "-inf");
    return;
  }
  if (v == 0.0) v = 0.0;  // no "-0.000000"
  char buf[64];
  const auto res = std::to_chars(buf, buf + sizeof(buf), v, format, precision);
  out->append(buf, res.ptr);
}
void AppendMm(std::string* out, double v) {
  if (!std::isfinite(v) || v == 0.0) return AppendNumber(out, v, std::chars_format::fixed, 6);
  AppendFixed(out, v, 6);
}
void AppendG(std::string* out, double v) {
  if (!std::isfinite(v) || v == 0.0) return AppendNumber(out, v, std::chars_format::general, 9);
  AppendGeneral(out, v, 9);  // to_chars' text, faster
}
void AppendInt(std::string* out, int64_t v) {
  char buf[24];
  out->append(buf, std::to_chars(buf, buf + sizeof(buf), v).ptr);
}

// Serialises any nlohmann json with floats as %.12g (null when not finite) and fixed key order;
// texts through DumpJson (*replaced set when one was not UTF-8).
template <class J>
void WriteJson(const J& j, int depth, std::string* out, bool* replaced) {
  const std::string pad(2 * (depth + 1), ' '), close_pad(2 * depth, ' ');
  if (j.is_object()) {
    if (j.empty()) return out->append("{}"), void();
    out->append("{\n");
    bool first = true;
    for (auto it = j.begin(); it != j.end(); ++it) {
      if (!first) out->append(",\n");
      first = false;
      out->append(pad).append(DumpJson(nlohmann::json(it.key()), -1, replaced)).append(": ");
      WriteJson(it.value(), depth + 1, out, replaced);
    }
    out->append("\n").append(close_pad).append("}");
  } else if (j.is_array()) {
    if (j.empty()) return out->append("[]"), void();
    const bool flat = std::all_of(j.begin(), j.end(), [](const J& e) { return e.is_primitive(); });
    out->append(flat ? "[" : "[\n");
    for (size_t i = 0; i < j.size(); ++i) {
      if (i) out->append(flat ? ", " : ",\n");
      if (!flat) out->append(pad);
      WriteJson(j[i], depth + 1, out, replaced);
    }
    if (!flat) out->append("\n").append(close_pad);
    out->append("]");
  } else if (j.is_number_float()) {
    const double v = j.template get<double>();
    if (std::isfinite(v)) AppendNumber(out, v, std::chars_format::general, 12);
    else out->append("null");
  } else {
    out->append(DumpJson(j, -1, replaced));
  }
}

// ----- field tables shared by the writer and the reader ---------------------------------------

struct DoubleField { const char* key; double DeviationStatistics::*member; };
const DoubleField kStatDoubles[] = {
    {"mean_mm", &DeviationStatistics::mean_mm}, {"variance_mm2", &DeviationStatistics::variance_mm2},
    {"sigma_mm", &DeviationStatistics::sigma_mm}, {"min_mm", &DeviationStatistics::min_mm},
    {"max_mm", &DeviationStatistics::max_mm}, {"median_mm", &DeviationStatistics::median_mm},
    {"rms_mm", &DeviationStatistics::rms_mm}, {"p0_1_mm", &DeviationStatistics::p0_1_mm},
    {"p1_mm", &DeviationStatistics::p1_mm}, {"p5_mm", &DeviationStatistics::p5_mm},
    {"p95_mm", &DeviationStatistics::p95_mm}, {"p99_mm", &DeviationStatistics::p99_mm},
    {"p99_9_mm", &DeviationStatistics::p99_9_mm}, {"percent_in_band", &DeviationStatistics::percent_in_band},
    {"cp", &DeviationStatistics::cp}, {"cpk", &DeviationStatistics::cpk},
    {"mean_excess_mm", &DeviationStatistics::mean_excess_mm},
    {"excess_volume_mm3", &DeviationStatistics::excess_volume_mm3},
    {"area_mm2", &DeviationStatistics::area_mm2}, {"coverage", &DeviationStatistics::coverage}};
struct CountField { const char* key; int64_t DeviationStatistics::*member; };
const CountField kStatCounts[] = {{"points", &DeviationStatistics::points},
                                  {"outliers", &DeviationStatistics::outliers},
                                  {"non_outliers", &DeviationStatistics::non_outliers},
                                  {"below_band", &DeviationStatistics::below_band},
                                  {"above_band", &DeviationStatistics::above_band}};
struct FormField { const char* key; double FormFitResult::*member; };
const FormField kFormDoubles[] = {
    {"robust_scale_mm", &FormFitResult::robust_scale_mm}, {"least_squares_rms_mm", &FormFitResult::least_squares_rms_mm},
    {"rms_mm", &FormFitResult::rms_mm}, {"form_error_mm", &FormFitResult::form_error_mm},
    {"min_residual_mm", &FormFitResult::min_residual_mm}, {"max_residual_mm", &FormFitResult::max_residual_mm},
    {"minimum_zone_mm", &FormFitResult::minimum_zone_mm}, {"radius_mm", &FormFitResult::radius_mm},
    {"half_angle_rad", &FormFitResult::half_angle_rad}, {"axis_angle_deg", &FormFitResult::axis_angle_deg},
    {"position_mm", &FormFitResult::position_mm}, {"nominal_radius_mm", &FormFitResult::nominal_radius_mm},
    {"radius_deviation_mm", &FormFitResult::radius_deviation_mm},
    {"half_angle_deviation_deg", &FormFitResult::half_angle_deviation_deg},
    {"size_excess_mm", &FormFitResult::size_excess_mm}, {"outward_sign", &FormFitResult::outward_sign}};
struct SegField { const char* key; int SegmentationSummary::*member; };
const SegField kSegCounts[] = {{"points", &SegmentationSummary::points}, {"invalid_points", &SegmentationSummary::invalid_points},
                               {"labelled", &SegmentationSummary::labelled}, {"outliers", &SegmentationSummary::outliers},
                               {"spikes", &SegmentationSummary::spikes}, {"ambiguous", &SegmentationSummary::ambiguous},
                               {"disagrees", &SegmentationSummary::disagrees},
                               {"unreliable_fits", &SegmentationSummary::unreliable_fits}};

Json Vec(const Eigen::Vector3d& v) { return Json::array({v.x(), v.y(), v.z()}); }
Eigen::Vector3d ToVec(const Json& j) {
  auto num = [](const Json& e) { return e.is_number() ? e.get<double>() : kNaN; };
  return {num(j.at(0)), num(j.at(1)), num(j.at(2))};
}
double Num(const Json& j, const char* key) {
  const auto it = j.find(key);
  return it != j.end() && it->is_number() ? it->get<double>() : kNaN;
}

Json ExtremeJson(const DeviationExtreme& e) {
  if (!e.valid) return nullptr;
  return Json{{"deviation_mm", e.deviation_mm}, {"point_index", e.point_index}, {"point_in_cad", Vec(e.point_in_cad)}};
}
DeviationExtreme ReadExtreme(const Json& j) {
  DeviationExtreme e;
  if (!j.is_object()) return e;
  e.valid = true;
  e.deviation_mm = Num(j, "deviation_mm");
  e.point_index = j.at("point_index").get<size_t>();
  e.point_in_cad = ToVec(j.at("point_in_cad"));
  return e;
}

void StatsToJson(const DeviationStatistics& s, Json* j) {
  for (const CountField& f : kStatCounts) (*j)[f.key] = s.*f.member;
  for (const DoubleField& f : kStatDoubles) (*j)[f.key] = s.*f.member;
  (*j)["worst_excess"] = ExtremeJson(s.worst_excess);
  (*j)["worst_deficit"] = ExtremeJson(s.worst_deficit);
}
void StatsFromJson(const Json& j, DeviationStatistics* s) {
  for (const CountField& f : kStatCounts) s->*f.member = j.at(f.key).get<int64_t>();
  for (const DoubleField& f : kStatDoubles) s->*f.member = Num(j, f.key);
  s->worst_excess = ReadExtreme(j.at("worst_excess"));
  s->worst_deficit = ReadExtreme(j.at("worst_deficit"));
}

Json ReasonJson(const VerdictReason& r) {
  return Json{{"verdict", ToString(r.verdict)}, {"face_id", r.face_id}, {"code", ToString(r.code)}, {"text", r.text}};
}
// The reason in j; false (with *unknown the code's text) when its code is not one this build knows.
bool ReadReason(const Json& j, VerdictReason* r, std::string* unknown) {
  FromString(j.at("verdict").get<std::string>(), &r->verdict);
  r->face_id = j.value("face_id", 0);
  *unknown = j.at("code").get<std::string>();
  if (!FromString(*unknown, &r->code)) return false;
  r->text = j.at("text").get<std::string>();
  return true;
}

const std::pair<const char*, std::optional<double> FormTolerances::*> kFormTolerances[] = {
    {"flatness_mm", &FormTolerances::flatness_mm}, {"cylindricity_mm", &FormTolerances::cylindricity_mm},
    {"circularity_mm", &FormTolerances::circularity_mm}, {"sphericity_mm", &FormTolerances::sphericity_mm},
    {"profile_mm", &FormTolerances::profile_mm}};

Json ToleranceJson(const FaceTolerance& t) {
  Json j{{"lower_mm", t.lower_mm}, {"upper_mm", t.upper_mm}, {"inspect", t.inspect}, {"required", t.required},
         {"min_coverage", t.min_coverage}, {"min_points", t.min_points},
         {"max_out_of_band_fraction", t.max_out_of_band_fraction}};
  for (const auto& [key, member] : kFormTolerances) {
    if (t.form.*member) j[key] = *(t.form.*member);
  }
  if (t.size) {
    j["size"] = Json{{"nominal_mm", t.size->nominal_mm ? Json(*t.size->nominal_mm) : Json(nullptr)},
                     {"lower_mm", t.size->lower_mm}, {"upper_mm", t.size->upper_mm}};
  }
  return j;
}
FaceTolerance ReadTolerance(const Json& j) {
  FaceTolerance t;
  t.lower_mm = Num(j, "lower_mm");
  t.upper_mm = Num(j, "upper_mm");
  t.inspect = j.at("inspect").get<bool>();
  t.required = j.at("required").get<bool>();
  t.min_coverage = Num(j, "min_coverage");
  t.min_points = j.at("min_points").get<int>();
  t.max_out_of_band_fraction = Num(j, "max_out_of_band_fraction");
  for (const auto& [key, member] : kFormTolerances) {
    if (j.contains(key)) t.form.*member = Num(j, key);
  }
  if (j.contains("size")) {
    const Json& s = j.at("size");
    SizeTolerance size{std::nullopt, Num(s, "lower_mm"), Num(s, "upper_mm")};
    if (s.at("nominal_mm").is_number()) size.nominal_mm = Num(s, "nominal_mm");
    t.size = size;
  }
  return t;
}

Json FormJson(const FormFitResult& f) {
  Json j{{"fitted", f.fitted}, {"message", f.message}, {"type", ToString(f.type)}, {"loss", ToString(f.loss)},
         {"points", f.points}, {"inliers", f.inliers}, {"has_nominal", f.has_nominal}};
  for (const FormField& k : kFormDoubles) j[k.key] = f.*k.member;
  j["point"] = Vec(f.point);
  j["axis"] = Vec(f.axis);
  return j;
}
FormFitResult ReadForm(const Json& j) {
  FormFitResult f;
  f.fitted = j.at("fitted").get<bool>();
  f.message = j.at("message").get<std::string>();
  FromString(j.at("type").get<std::string>(), &f.type);
  FromString(j.at("loss").get<std::string>(), &f.loss);
  f.points = j.at("points").get<int>();
  f.inliers = j.at("inliers").get<int>();
  f.has_nominal = j.at("has_nominal").get<bool>();
  for (const FormField& k : kFormDoubles) f.*k.member = Num(j, k.key);
  f.point = ToVec(j.at("point"));
  f.axis = ToVec(j.at("axis"));
  return f;
}

Json FaceJson(const FaceResult& f) {
  Json j{{"id", f.id}, {"name", f.name}, {"type", ToString(f.type)}, {"verdict", FaceVerdictString(f)},
         {"inspected", f.inspected}, {"not_inspected_reason", f.not_inspected_reason},
         {"tolerance", ToleranceJson(f.tolerance)}};
  StatsToJson(f.stats, &j);
  j["form"] = f.form ? FormJson(*f.form) : Json(nullptr);
  Json reasons = Json::array();
  for (const VerdictReason& r : f.reasons) reasons.push_back(ReasonJson(r));
  j["reasons"] = reasons;
  return j;
}

// ----- CSV ----------------------------------------------------------------------------------

std::string CsvField(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

const char* kPointsHeader =
    "index,x_mm,y_mm,z_mm,face_id,nearest_face_id,reason,status,deviation_mm,foot_x_mm,foot_y_mm,foot_z_mm,"
    "normal_angle_deg,point_k_per_mm2,point_h_per_mm,surface_k_per_mm2,surface_h_per_mm,registration_inlier\n";

void AppendPointRow(size_t i, const PointRecord& r, std::string* out) {
  AppendInt(out, static_cast<int64_t>(i));
  out->push_back(',');
  for (int k = 0; k < 3; ++k) AppendMm(out, r.p_in_cad(k)), out->push_back(',');
  AppendInt(out, r.face_id);
  out->push_back(',');
  AppendInt(out, r.nearest_face_id);
  out->push_back(',');
  out->append(ToString(r.reason)).push_back(',');
  out->append(ToString(r.status)).push_back(',');
  AppendMm(out, r.deviation_mm);
  for (int k = 0; k < 3; ++k) out->push_back(','), AppendMm(out, r.foot_in_cad(k));
  for (double v : {r.normal_angle_deg, r.point_gaussian_curvature, r.point_mean_curvature,
                   r.surface_gaussian_curvature, r.surface_mean_curvature}) {
    out->push_back(',');
    AppendG(out, v);
  }
  out->append(r.registration_inlier ? ",1\n" : ",0\n");
}

void AppendFaceRow(const std::string& id, const std::string& name, const std::string& type, const std::string& verdict,
                   const std::string& flags, const DeviationStatistics& s, const FormFitResult* form,
                   const std::string& reasons, std::string* out) {
  out->append(id + "," + CsvField(name) + "," + type + "," + verdict + "," + flags);
  for (const CountField& f : kStatCounts) out->append("," + std::to_string(s.*f.member));
  for (const DoubleField& f : kStatDoubles) out->push_back(','), AppendG(out, s.*f.member);
  for (const DeviationExtreme* e : {&s.worst_excess, &s.worst_deficit}) {
    out->push_back(',');
    AppendMm(out, e->valid ? e->deviation_mm : kNaN);
    for (int k = 0; k < 3; ++k) out->push_back(','), AppendMm(out, e->valid ? e->point_in_cad(k) : kNaN);
  }
  for (double v : {form ? form->form_error_mm : kNaN, form ? form->minimum_zone_mm : kNaN,
                   form ? form->radius_mm : kNaN, form ? form->radius_deviation_mm : kNaN,
                   form ? form->axis_angle_deg : kNaN, form ? form->position_mm : kNaN}) {
    out->push_back(',');
    AppendG(out, v);
  }
  out->append("," + CsvField(reasons) + "\n");
}

bool ParseDouble(std::string_view s, double* v) {
  if (s == "nan") return *v = kNaN, true;
  const auto res = std::from_chars(s.data(), s.data() + s.size(), *v);
  return res.ec == std::errc() && res.ptr == s.data() + s.size();
}

Status ReadPointsCsv(const std::string& path, std::vector<PointRecord>* points) {
  std::string text;
  Status st = ReadFileBytes(path, &text);
  if (!st.ok()) return st;
  const std::string_view header(kPointsHeader);
  if (text.compare(0, header.size(), header) != 0) {
    return ErrorAtLine(path, text, 0, "header is not the points.csv header of schema " + std::to_string(kResultSchemaVersion));
  }
  points->clear();
  size_t pos = header.size();
  std::vector<std::string_view> cells;
  while (pos < text.size()) {
    const size_t end = std::min(text.find('\n', pos), text.size());
    const std::string_view line(text.data() + pos, end - pos);
    cells.clear();
    for (size_t a = 0; a <= line.size();) {
      const size_t b = std::min(line.find(',', a), line.size());
      cells.push_back(line.substr(a, b - a));
      a = b + 1;
    }
    if (cells.size() != 18) return ErrorAtLine(path, text, pos, std::to_string(cells.size()) + " columns, expected 18");
    PointRecord r;
    double v[14];
    const int numeric[] = {1, 2, 3, 8, 9, 10, 11, 12, 13, 14, 15, 16};
    for (int k = 0; k < 12; ++k) {
      if (!ParseDouble(cells[numeric[k]], &v[k])) return ErrorAtLine(path, text, pos, "bad number in column " + std::to_string(numeric[k] + 1));
    }
    r.p_in_cad = {v[0], v[1], v[2]};
    r.deviation_mm = v[3];
    r.foot_in_cad = {v[4], v[5], v[6]};
    r.normal_angle_deg = v[7];
    r.point_gaussian_curvature = v[8];
    r.point_mean_curvature = v[9];
    r.surface_gaussian_curvature = v[10];
    r.surface_mean_curvature = v[11];
    if (std::from_chars(cells[4].data(), cells[4].data() + cells[4].size(), r.face_id).ec != std::errc() ||
        std::from_chars(cells[5].data(), cells[5].data() + cells[5].size(), r.nearest_face_id).ec != std::errc() ||
        !FromString(std::string(cells[6]), &r.reason) || !FromString(std::string(cells[7]), &r.status)) {
      return ErrorAtLine(path, text, pos, "bad face id, reason or status");
    }
    r.registration_inlier = cells[17] == "1";
    points->push_back(r);
    pos = end + 1;
  }
  return Status::Ok();
}

}  // namespace

bool ResultFileOptions::Check(std::string* error) const {
  if (!write_json && !write_faces_csv && !write_points_csv && !write_qif) {
    if (error) *error = "ResultFileOptions: every file is switched off";
    return false;
  }
  return true;
}

std::string ResultJsonText(const InspectionResult& result) {
  Json j;
  j["schema_version"] = kResultSchemaVersion;
  j["verdict"] = ToString(result.verdict);
  j["exit_code"] = ExitCodeFor(result.verdict);
  Json reasons = Json::array(), details = Json::array();
  for (const VerdictReason& r : result.reasons) {
    reasons.push_back(r.text);
    details.push_back(ReasonJson(r));
  }
  j["reasons"] = reasons;
  j["reason_details"] = details;
  const InspectionInputs& in = result.inputs;
  j["inputs"] = Json{{"cad_path", in.cad_path}, {"scan_path", in.scan_path}, {"tolerance_path", in.tolerance_path},
                     {"spec_name", in.spec_name}, {"scan_points", in.scan_points}, {"cad_faces", in.cad_faces},
                     {"date_utc", in.date_utc}, {"program_version", in.program_version}, {"seed", in.seed}};
  if (!in.serial.empty()) j["inputs"]["serial"] = in.serial;
  nlohmann::json reg;
  ToJson(result.registration, &reg);
  bool replaced = false;
  j["registration"] = Json::parse(DumpJson(reg, -1, &replaced));
  const SegmentationSummary& seg = result.segmentation;
  Json sj{{"termination", ToString(seg.termination)}, {"message", seg.message}};
  for (const SegField& f : kSegCounts) sj[f.key] = seg.*f.member;
  sj["median_distance_mm"] = seg.median_distance_mm;
  sj["organised"] = seg.organised;
  j["segmentation"] = sj;
  Json part;
  StatsToJson(result.part, &part);
  j["part"] = part;
  Json faces = Json::array();
  for (const FaceResult& f : result.faces) faces.push_back(FaceJson(f));
  j["faces"] = faces;
  std::string out;
  WriteJson(j, 0, &out, &replaced);
  if (replaced) {
    CI_LOG(kWarning) << kResultJsonName << ": some text (a file name, a CAD face or tolerance name) is not UTF-8; "
                                           "its invalid bytes are written as U+FFFD";
  }
  return out + "\n";
}

std::string FacesCsvText(const InspectionResult& result) {
  std::string out = "id,name,type,verdict,inspected,required";
  for (const CountField& f : kStatCounts) out += std::string(",") + f.key;
  for (const DoubleField& f : kStatDoubles) out += std::string(",") + f.key;
  out += ",worst_excess_mm,worst_excess_x_mm,worst_excess_y_mm,worst_excess_z_mm,worst_deficit_mm,"
         "worst_deficit_x_mm,worst_deficit_y_mm,worst_deficit_z_mm,form_error_mm,minimum_zone_mm,fit_radius_mm,"
         "radius_deviation_mm,axis_angle_deg,position_mm,reasons\n";
  for (const FaceResult& f : result.faces) {
    std::string reasons;
    for (const VerdictReason& r : f.reasons) reasons += (reasons.empty() ? "" : "; ") + std::string(ToString(r.code));
    const std::string flags = std::string(f.inspected ? "true" : "false") + (f.tolerance.required ? ",true" : ",false");
    AppendFaceRow(std::to_string(f.id), f.name, ToString(f.type), FaceVerdictString(f), flags, f.stats,
                  f.form && f.form->fitted ? &*f.form : nullptr, reasons, &out);
  }
  std::string part_reasons;
  for (const VerdictReason& r : result.reasons) {
    if (r.face_id == 0) part_reasons += (part_reasons.empty() ? "" : "; ") + std::string(ToString(r.code));
  }
  AppendFaceRow("part", "", "", ToString(result.verdict), ",", result.part, nullptr, part_reasons, &out);
  return out;
}

std::string PointsCsvText(const InspectionResult& result) {
  std::string out = kPointsHeader;
  for (size_t i = 0; i < result.points.size(); ++i) AppendPointRow(i, result.points[i], &out);
  return out;
}

Status WriteResultFiles(const std::string& dir, const InspectionResult& result, const ResultFileOptions& options) {
  std::string error;
  if (!options.Check(&error)) return Status::InvalidArgument(error);
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec || !std::filesystem::is_directory(dir)) return Status::InvalidInput(dir + ": cannot create the output directory");
  // result.json's text (one core's work, proportional to the faces) is built on a TBB worker
  // while faces.csv and points.csv are written.
  std::string json_text;
  tbb::task_group json_task;
  if (options.write_json) json_task.run([&] { json_text = ResultJsonText(result); });
  struct Join {
    tbb::task_group& task;
    ~Join() { task.wait(); }  // also on an early return: the task reads result and writes json_text
  } join{json_task};
  Status st;
  if (options.write_faces_csv && !(st = WriteFileAtomically(dir + "/" + kFacesCsvName, FacesCsvText(result))).ok()) return st;
  if (options.write_points_csv) {
    AtomicFile file(dir + "/" + kPointsCsvName, true);
    if (!file.is_open()) return Status::InvalidInput(dir + "/" + kPointsCsvName + ": cannot create file");
    file.stream() << kPointsHeader;
    // Rows formatted in parallel blocks, written in order while the next blocks are
    // formatted: the same bytes as PointsCsvText.
    const std::vector<PointRecord>& points = result.points;
    st = WriteRowsInParallel(file.stream(), points.size(), ParallelRowsOptions(), nullptr,
                             [&](size_t first, size_t last, std::string* text) {
                               for (size_t i = first; i < last; ++i) AppendPointRow(i, points[i], text);
                             });
    if (!st.ok()) return st;
    if (!(st = file.Commit()).ok()) return st;
  }
  if (options.write_qif && !(st = WriteFileAtomically(dir + "/" + kResultQifName, QifResultsText(result))).ok()) return st;
  // result.json last: its presence marks a complete result directory.
  json_task.wait();
  if (options.write_json && !(st = WriteFileAtomically(dir + "/" + kResultJsonName, json_text)).ok()) return st;
  return Status::Ok();
}

Status ReadResultFiles(const std::string& dir, InspectionResult* result) {
  const std::string path = dir + "/" + kResultJsonName;
  std::string text;
  Status st = ReadFileBytes(path, &text);
  if (!st.ok()) return st;
  InspectionResult out;
  try {
    const Json j = Json::parse(text);
    const int version = j.at("schema_version").get<int>();
    if (version < 1 || version > kResultSchemaVersion) {
      return Status::InvalidInput(path + ": schema_version " + std::to_string(version) + " is not supported (this build reads 1.." +
                                  std::to_string(kResultSchemaVersion) + ")");
    }
    if (!FromString(j.at("verdict").get<std::string>(), &out.verdict)) {
      return Status::InvalidInput(path + ": verdict '" + j.at("verdict").get<std::string>() + "' is unknown");
    }
    std::string code;
    auto unknown_code = [&] { return Status::InvalidInput(path + ": reason code '" + code + "' is unknown"); };
    for (const Json& rj : j.at("reason_details")) {
      if (!ReadReason(rj, &out.reasons.emplace_back(), &code)) return unknown_code();
    }
    const Json& in = j.at("inputs");
    out.inputs = {in.at("cad_path").get<std::string>(), in.at("scan_path").get<std::string>(),
                  in.at("tolerance_path").get<std::string>(), in.at("spec_name").get<std::string>(),
                  in.at("scan_points").get<int64_t>(), in.at("cad_faces").get<int>(),
                  in.at("date_utc").get<std::string>(), in.at("program_version").get<std::string>(),
                  in.at("seed").get<uint64_t>(), in.value("serial", std::string())};
    const Json& reg = j.at("registration");
    RegistrationSummary& r = out.registration;
    FromString(reg.at("termination").get<std::string>(), &r.termination);
    r.message = reg.at("message").get<std::string>();
    for (const Json& f : reg.at("flags")) {
      RegistrationFlag flag;
      if (FromString(f.get<std::string>(), &flag)) r.flags.push_back(flag);
    }
    Eigen::Matrix4d m;
    for (int row = 0; row < 4; ++row) {
      for (int c = 0; c < 4; ++c) m(row, c) = reg.at("cad_from_scan").at(row).at(c).get<double>();
    }
    r.cad_from_scan = RigidTransform::FromMatrix(m);
    r.inlier_fraction = Num(reg, "inlier_fraction");
    r.num_inliers = reg.at("num_inliers").get<size_t>();
    r.num_points = reg.at("num_points").get<size_t>();
    r.num_finite_points = reg.at("num_finite_points").get<size_t>();
    r.median_residual_mm = Num(reg, "median_residual_mm");
    r.rms_residual_mm = Num(reg, "rms_residual_mm");
    r.robust_scale_mm = Num(reg, "robust_scale_mm");
    r.rotation_sigma_deg = Num(reg, "rotation_sigma_deg");
    r.translation_sigma_mm = Num(reg, "translation_sigma_mm");
    r.iterations = reg.at("iterations").get<int>();
    r.exact_surface = reg.at("exact_surface").get<bool>();
    const Json& seg = j.at("segmentation");
    FromString(seg.at("termination").get<std::string>(), &out.segmentation.termination);
    out.segmentation.message = seg.at("message").get<std::string>();
    for (const SegField& f : kSegCounts) out.segmentation.*f.member = seg.at(f.key).get<int>();
    out.segmentation.median_distance_mm = Num(seg, "median_distance_mm");
    out.segmentation.organised = seg.at("organised").get<bool>();
    StatsFromJson(j.at("part"), &out.part);
    for (const Json& fj : j.at("faces")) {
      FaceResult f;
      f.id = fj.at("id").get<int>();
      f.name = fj.at("name").get<std::string>();
      FromString(fj.at("type").get<std::string>(), &f.type);
      f.inspected = fj.at("inspected").get<bool>();
      f.not_inspected_reason = fj.at("not_inspected_reason").get<std::string>();
      if (f.inspected) FromString(fj.at("verdict").get<std::string>(), &f.verdict);
      f.tolerance = ReadTolerance(fj.at("tolerance"));
      f.tolerance.id = f.id;
      f.tolerance.name = f.name;
      StatsFromJson(fj, &f.stats);
      if (fj.at("form").is_object()) f.form = ReadForm(fj.at("form"));
      for (const Json& rj : fj.at("reasons")) {
        if (!ReadReason(rj, &f.reasons.emplace_back(), &code)) return unknown_code();
      }
      out.faces.push_back(std::move(f));
    }
  } catch (const nlohmann::json::exception& e) {
    return Status::InvalidInput(path + ": " + e.what());
  }
  const std::string points_path = dir + "/" + kPointsCsvName;
  if (std::filesystem::exists(points_path)) {
    if (!(st = ReadPointsCsv(points_path, &out.points)).ok()) return st;
  }
  *result = std::move(out);
  return Status::Ok();
}

}  // namespace cadinspect
