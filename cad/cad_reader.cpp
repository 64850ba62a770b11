#include "cad/cad_reader.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <sstream>

#include "cad/cad_file_check.h"
#include "cad/cad_read_child.h"
#include "cad/mesh_faces.h"
#include "cad/mesh_io.h"
#include "cad/model_cache.h"
#include "cad/occt_reader.h"
#include "common/file_read.h"
#include "common/logging.h"

namespace cadinspect {

bool CadReadIsolationOptions::Check(std::string* error) const {
  std::ostringstream m;
  if (!(base_seconds >= 0.0 && std::isfinite(base_seconds))) {
    m << "CadReadIsolationOptions::base_seconds = " << base_seconds << ", must be finite and >= 0";
  } else if (!(seconds_per_mb >= 0.0 && std::isfinite(seconds_per_mb))) {
    m << "CadReadIsolationOptions::seconds_per_mb = " << seconds_per_mb << ", must be finite and >= 0";
  }
  if (m.str().empty()) return true;
  if (error) *error = m.str();
  return false;
}

bool CadReadOptions::Check(std::string* error) const {
  std::ostringstream m;
  if (!isolation.Check(error)) return false;
  if (!std::isfinite(chord_tolerance_mm)) {
    m << "CadReadOptions::chord_tolerance_mm = " << chord_tolerance_mm << ", must be finite";
  } else if (!(angular_tolerance_deg > 0.0 && angular_tolerance_deg <= 90.0)) {
    m << "CadReadOptions::angular_tolerance_deg = " << angular_tolerance_deg
      << ", must be in (0, 90]";
  } else if (!(feature_angle_deg > 0.0 && feature_angle_deg < 180.0)) {
    m << "CadReadOptions::feature_angle_deg = " << feature_angle_deg << ", must be in (0, 180)";
  }
  if (m.str().empty()) return true;
  if (error) *error = m.str();
  return false;
}

const char* ToString(CadReadTermination termination) {
  switch (termination) {
    case CadReadTermination::kNotRun: return "not_run";
    case CadReadTermination::kSuccess: return "success";
    case CadReadTermination::kPartial: return "partial";
    case CadReadTermination::kFailed: return "failed";
    case CadReadTermination::kCancelled: return "cancelled";
  }
  return "not_run";
}

bool FromString(const std::string& text, CadReadTermination* termination) {
  for (auto t : {CadReadTermination::kNotRun, CadReadTermination::kSuccess,
                 CadReadTermination::kPartial, CadReadTermination::kFailed,
                 CadReadTermination::kCancelled}) {
    if (text == ToString(t)) {
      *termination = t;
      return true;
    }
  }
  return false;
}

std::string CadReadSummary::BriefReport() const {
  std::ostringstream s;
  s << "CAD read " << ToString(termination) << ": " << format << ", " << num_faces << " faces";
  if (unsupported_faces > 0 || opencascade_faces > 0) {
    s << " (";
    if (unsupported_faces > 0) s << unsupported_faces << " unsupported";
    if (unsupported_faces > 0 && opencascade_faces > 0) s << ", ";
    if (opencascade_faces > 0) s << opencascade_faces << " evaluated by OpenCASCADE";
    s << ")";
  }
  s << ", " << num_triangles << " triangles";
  if (chord_tolerance_mm > 0.0) s << " (chord " << chord_tolerance_mm << " mm)";
  s << ", " << read_seconds + tessellate_seconds + convert_seconds << " s";
  if (from_cache) s << " (from the model cache)";
  if (!warnings.empty()) s << ", " << warnings.size() << " warnings";
  return s.str();
}

std::string CadReadSummary::FullReport() const {
  std::ostringstream s;
  s << "termination: " << ToString(termination) << "\n"
    << "message: " << message << "\n"
    << "format: " << format << "\n"
    << "faces: " << num_faces << "\n"
    << "unsupported_faces: " << unsupported_faces << "\n"
    << "opencascade_faces: " << opencascade_faces << "\n"
    << "triangles: " << num_triangles << "\n"
    << "chord_tolerance_mm: " << chord_tolerance_mm << "\n"
    << "read_seconds: " << read_seconds << "\n"
    << "tessellate_seconds: " << tessellate_seconds << "\n"
    << "convert_seconds: " << convert_seconds << "\n"
    << "from_cache: " << (from_cache ? "true" : "false") << "\n";
  for (const std::string& w : warnings) s << "warning: " << w << "\n";
  return s.str();
}

namespace {

enum class Kind { kIges, kStep, kMesh, kUnknown };

// Content first (a STEP file starts with "ISO-10303-21", an IGES start/global line has 'S' or
// 'G' in column 73), then the extension.
Kind DetectKind(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::string head(256, '\0');
  in.read(head.data(), static_cast<std::streamsize>(head.size()));
  head.resize(static_cast<size_t>(in.gcount()));
  const size_t first = head.find_first_not_of(" \t\r\n");
  if (first != std::string::npos && head.compare(first, 12, "ISO-10303-21") == 0) return Kind::kStep;
  const size_t eol = head.find('\n');
  const std::string line = head.substr(0, eol);
  if (line.size() >= 73 && (line[72] == 'S' || line[72] == 'G') &&
      line.find('\0') == std::string::npos)
    return Kind::kIges;
  const std::string ext = LowerExtension(path);
  if (ext == "igs" || ext == "iges") return Kind::kIges;
  if (ext == "stp" || ext == "step" || ext == "p21") return Kind::kStep;
  if (ext == "stl" || ext == "ply" || ext == "obj") return Kind::kMesh;
  return Kind::kUnknown;
}

Status ReadMeshModel(const std::string& path, const CadReadOptions& options, CadModel* model,
                     CadReadSummary* s) {
  const auto start = std::chrono::steady_clock::now();
  MeshReadOptions read_options;
  read_options.units = options.mesh_units;
  Mesh mesh;
  MeshReadInfo info;
  Status status = ReadMesh(path, read_options, &mesh, &info);
  s->read_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  s->format = info.format;
  if (!status.ok()) {
    s->termination = CadReadTermination::kFailed;
    s->message = status.message();
    return status;
  }
  s->warnings = info.warnings;
  if (info.dropped_non_finite > 0)
    s->warnings.push_back(std::to_string(info.dropped_non_finite) +
                          " triangles with non-finite coordinates dropped");
  MeshFacesOptions face_options;
  face_options.feature_angle_deg = options.feature_angle_deg;
  MeshFacesSummary faces;
  status = MeshToCadModel(std::move(mesh), face_options, model, &faces);
  s->tessellate_seconds = faces.seconds;
  for (const std::string& w : faces.warnings) s->warnings.push_back(w);
  if (!status.ok()) {
    s->termination = CadReadTermination::kFailed;
    s->message = path + ": " + status.message();
    return Status(status.code(), s->message);
  }
  model->path = path;
  model->format = info.format;
  s->num_faces = static_cast<int>(model->faces.size());
  s->num_triangles = model->mesh.num_triangles();
  s->termination = CadReadTermination::kSuccess;
  s->message = faces.BriefReport();
  return Status::Ok();
}

// IGES/STEP: the structure checks of cad/cad_file_check.h, then the read options.isolation
// asks for; the checks' warnings come first in the summary.
Status ReadOcctModel(const std::string& path, OcctFormat format, const CadReadOptions& options, CadModel* model,
                     CadReadSummary* s, Progress* progress) {
  std::vector<std::string> warnings;
  {
    MappedFile file;
    Status status = MapFile(path, &file);
    if (status.ok()) {
      status = format == OcctFormat::kIges ? CheckIgesStructure(path, file.view(), &warnings)
                                           : CheckStepStructure(path, file.view(), &warnings);
    }
    if (!status.ok()) {
      s->format = format == OcctFormat::kIges ? "iges" : "step";
      s->termination = CadReadTermination::kFailed;
      s->message = status.message();
      return status;
    }
  }
  const Status status = ReadOcctFileIsolated(path, format, options, model, s, progress);
  s->warnings.insert(s->warnings.begin(), warnings.begin(), warnings.end());
  return status;
}

}  // namespace

Status ReadCadModel(const std::string& path, const CadReadOptions& options, CadModel* model,
                    CadReadSummary* summary, Progress* progress) {
  CadReadSummary local;
  CadReadSummary& s = summary ? *summary : local;
  s = CadReadSummary{};
  std::string error;
  if (!options.Check(&error)) {
    s.termination = CadReadTermination::kFailed;
    s.message = error;
    return Status::InvalidArgument(error);
  }
  const auto start = std::chrono::steady_clock::now();
  uint64_t key = 0;
  const bool cached = !options.cache_dir.empty() && CadCacheKey(path, options, &key, nullptr);
  if (cached) {
    std::string why;
    if (LoadCachedCadModel(options.cache_dir, key, model, &s, &why)) {
      model->path = path;
      s.from_cache = true;
      s.read_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      return Status::Ok();
    }
    if (!why.empty()) {
      CI_LOG(kWarning) << "CAD model cache: " << why << ": reading " << path << " again";
    }
  }
  Status status;
  switch (DetectKind(path)) {
    case Kind::kIges: status = ReadOcctModel(path, OcctFormat::kIges, options, model, &s, progress); break;
    case Kind::kStep: status = ReadOcctModel(path, OcctFormat::kStep, options, model, &s, progress); break;
    case Kind::kMesh: status = ReadMeshModel(path, options, model, &s); break;
    case Kind::kUnknown:
      s.termination = CadReadTermination::kFailed;
      s.message = path + ": not a CAD model this program reads (IGES .igs/.iges, STEP .stp/.step, "
                         "meshes .stl/.ply/.obj)";
      return Status::InvalidInput(s.message);
  }
  if (status.ok() && cached) {
    if (Status saved = SaveCachedCadModel(options.cache_dir, key, *model, s); !saved.ok()) {
      CI_LOG(kWarning) << "CAD model cache: " << saved.message() << " (the model is read from " << path
                       << " every time)";
    }
  }
  return status;
}

}  // namespace cadinspect
