// `cadinspect info FILE [--json] [--units mm|cm|m|in]`: what a scan, mesh or CAD file holds.
//
// JSON contract (one object): "file", "kind" ("scan" | "mesh"), "format" (the reader's name:
// "stl-binary", "ply-binary-le", "pcd-binary", "xyz", ...), "units" ("mm": every figure is in
// mm), "file_units" (what --units said the file holds), "bytes", "bbox_mm"
// ([[xmin,ymin,zmin],[xmax,ymax,zmax]] over finite points, null when there are none);
// scans add "points", "organised", "rows", "cols", "normals", "intensity",
// "sensor_origins", "extra_properties", "dropped_non_finite"; meshes add "triangles",
// "vertices", "degenerate_triangles", "dropped_non_finite", "face_ids".
// CAD models (IGES/STEP: "kind" "cad") and meshes both list "faces": [{"id", "type",
// "area_mm2", "source_id", "name", "bbox_mm", "evaluation"}] (meshes: regions grown at 30
// degrees, source_id 0, name ""); "evaluation" is how the face is measured: "nurbs" (exact,
// our NURBS), "opencascade" (exact, OpenCASCADE's evaluation of a surface with no exact NURBS
// form; the warnings say why), "mesh" (the triangles of a mesh file) or "unsupported". CAD
// models add "num_faces", "unsupported_faces", "opencascade_faces", "triangles",
// "chord_tolerance_mm", "warnings", and "unsupported_reason" on the faces that have one.
// A file that cannot be read: message naming the file on stderr, exit 3.

#include <CLI/CLI.hpp>
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>

#include "acquisition/scan_io.h"
#include "app/command_line.h"
#include "app/commands.h"
#include "cad/cad_reader.h"
#include "cad/model_cache.h"
#include "cad/mesh_faces.h"
#include "cad/mesh_io.h"
#include "common/file_read.h"
#include "common/json_text.h"
#include "common/text_parse.h"

namespace cadinspect {
namespace {

using Json = nlohmann::ordered_json;

// What the file is, which decides the reader.
enum class InfoKind { kScan, kMesh, kCadModel };

// True when a PLY header (in the first bytes of the file) declares a non-empty face element.
bool PlyHasFaces(std::string_view prefix) {
  size_t pos = 0;
  while (pos < prefix.size()) {
    const std::string_view line = NextLine(prefix, &pos);
    size_t p = 0;
    const std::string_view word = NextToken(line, &p);
    if (word == "end_header") break;
    uint64_t count = 0;
    if (word == "element" && NextToken(line, &p) == "face" && ParseUint64Token(NextToken(line, &p), &count)) {
      return count > 0;
    }
  }
  return false;
}

// From the extension; PLY (mesh or cloud) and unknown extensions from the content.
Status DetectKind(const std::string& path, InfoKind* kind) {
  const std::string ext = LowerExtension(path);
  if (ext == "igs" || ext == "iges" || ext == "stp" || ext == "step") {
    *kind = InfoKind::kCadModel;
    return Status::Ok();
  }
  if (ext == "stl" || ext == "obj") {
    *kind = InfoKind::kMesh;
    return Status::Ok();
  }
  std::string prefix;
  size_t size = 0;
  Status status = ReadFilePrefix(path, 1 << 16, &prefix, &size);
  if (!status.ok()) return status;
  ScanFormat scan_format;
  if (ext != "ply" && ScanFormatFromPath(path, &scan_format)) {
    *kind = InfoKind::kScan;
  } else if (prefix.rfind("ply", 0) == 0) {
    *kind = PlyHasFaces(prefix) ? InfoKind::kMesh : InfoKind::kScan;
  } else if (ext == "ply") {
    *kind = InfoKind::kScan;  // not PLY at all: the scan reader says so, naming the file
  } else {
    size_t p = 0;
    const bool stl = IsBinaryStlSize(prefix, size) || NextToken(prefix, &p) == "solid";
    *kind = stl ? InfoKind::kMesh : InfoKind::kScan;
  }
  return Status::Ok();
}

Json BoxJson(const Eigen::AlignedBox3d& box) {
  if (box.isEmpty()) return nullptr;
  return Json::array({{box.min().x(), box.min().y(), box.min().z()}, {box.max().x(), box.max().y(), box.max().z()}});
}

Json FacesJson(const CadModel& model) {
  Json faces = Json::array();
  for (const Face& f : model.faces) {
    Json face = {{"id", f.id}, {"type", ToString(f.type)}, {"area_mm2", f.area_mm2},
                 {"source_id", f.source_id}, {"name", f.name}, {"bbox_mm", BoxJson(f.bbox)},
                 {"evaluation", ToString(EvaluationOf(f))}};
    if (!f.unsupported_reason.empty()) face["unsupported_reason"] = f.unsupported_reason;
    faces.push_back(std::move(face));
  }
  return faces;
}

Status DescribeScan(const std::string& path, LengthUnit units, Json* out) {
  ScanReadOptions options;
  options.units = units;
  Scan scan;
  ScanReadInfo info;
  Status status = ReadScan(path, options, &scan, &info);
  if (!status.ok()) return status;
  Json extra = Json::array();
  for (const auto& [name, values] : scan.extra) extra.push_back(name);
  *out = {{"file", path}, {"kind", "scan"}, {"format", info.format}, {"units", "mm"},
          {"file_units", ToString(units)}, {"bytes", info.bytes}, {"points", scan.size()},
          {"organised", scan.organised()}, {"rows", scan.rows}, {"cols", scan.cols},
          {"normals", !scan.normals.empty()}, {"intensity", !scan.intensity.empty()},
          {"sensor_origins", !scan.sensor_origins.empty()}, {"extra_properties", extra},
          {"dropped_non_finite", info.dropped_non_finite}, {"bbox_mm", BoxJson(scan.BoundingBox())}};
  return Status::Ok();
}

Status DescribeMesh(const std::string& path, LengthUnit units, Json* out) {
  MeshReadOptions options;
  options.units = units;
  Mesh mesh;
  MeshReadInfo info;
  Status status = ReadMesh(path, options, &mesh, &info);
  if (!status.ok()) return status;
  *out = {{"file", path}, {"kind", "mesh"}, {"format", info.format}, {"units", "mm"},
          {"file_units", ToString(units)}, {"bytes", info.bytes}, {"triangles", mesh.num_triangles()},
          {"vertices", mesh.vertices.size()}, {"degenerate_triangles", info.degenerate_triangles},
          {"dropped_non_finite", info.dropped_non_finite}, {"face_ids", !mesh.triangle_face_id.empty()},
          {"bbox_mm", BoxJson(mesh.BoundingBox())}};
  CadModel model;
  MeshFacesSummary faces;
  status = MeshToCadModel(std::move(mesh), MeshFacesOptions{}, &model, &faces);
  if (!status.ok()) return Status(status.code(), path + ": " + status.message());
  (*out)["faces"] = FacesJson(model);
  return Status::Ok();
}

Status DescribeCadModel(const std::string& path, Json* out) {
  CadModel model;
  CadReadSummary summary;
  CadReadOptions options;
  options.cache_dir = DefaultCadCacheDirectory();
  Status status = ReadCadModel(path, options, &model, &summary);
  if (!status.ok()) return status;
  *out = {{"file", path}, {"kind", "cad"}, {"format", model.format}, {"units", "mm"},
          {"num_faces", model.faces.size()}, {"unsupported_faces", summary.unsupported_faces},
          {"opencascade_faces", summary.opencascade_faces},
          {"triangles", model.mesh.num_triangles()}, {"chord_tolerance_mm", model.chord_tolerance_mm},
          {"bbox_mm", BoxJson(model.BoundingBox())}, {"warnings", summary.warnings},
          {"faces", FacesJson(model)}};
  return Status::Ok();
}

std::string FormatNumber(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%.6g", v);
  return buffer;
}

// The readable form of the same object: one "key: value" line per field, bbox with size.
void PrintText(const Json& j) {
  for (const auto& [key, value] : j.items()) {
    if (key == "faces") continue;  // the table below
    std::string text;
    if (key == "bbox_mm" && value.is_array()) {
      const auto& lo = value[0];
      const auto& hi = value[1];
      auto triple = [](double a, double b, double c) {
        return "(" + FormatNumber(a) + ", " + FormatNumber(b) + ", " + FormatNumber(c) + ")";
      };
      text = "min " + triple(lo[0], lo[1], lo[2]) + "  max " + triple(hi[0], hi[1], hi[2]) + "  size " +
             triple(hi[0].get<double>() - lo[0].get<double>(), hi[1].get<double>() - lo[1].get<double>(),
                    hi[2].get<double>() - lo[2].get<double>());
    } else if (value.is_string()) {
      text = value.get<std::string>();
    } else if (value.is_array()) {
      for (const auto& v : value) text += (text.empty() ? "" : ", ") + v.get<std::string>();
      if (text.empty()) text = "none";
    } else if (value.is_boolean()) {
      text = value.get<bool>() ? "yes" : "no";
    } else if (value.is_null()) {
      text = "none";
    } else {
      text = DumpJson(value);
    }
    std::printf("%-22s %s\n", (key + ":").c_str(), text.c_str());
  }
  if (!j.contains("faces")) return;
  std::printf("\n%6s  %-10s %-11s %14s %9s  %-30s  %s\n", "face", "type", "evaluation", "area_mm2", "source",
              "size_mm", "name");
  for (const Json& f : j["faces"]) {
    std::string size = "-";
    if (f["bbox_mm"].is_array()) {
      const auto& lo = f["bbox_mm"][0];
      const auto& hi = f["bbox_mm"][1];
      size = FormatNumber(hi[0].get<double>() - lo[0].get<double>()) + " x " +
             FormatNumber(hi[1].get<double>() - lo[1].get<double>()) + " x " +
             FormatNumber(hi[2].get<double>() - lo[2].get<double>());
    }
    std::string name = f["name"].get<std::string>();
    if (f.contains("unsupported_reason")) name += " [unsupported: " + f["unsupported_reason"].get<std::string>() + "]";
    std::printf("%6d  %-10s %-11s %14s %9d  %-30s  %s\n", f["id"].get<int>(), f["type"].get<std::string>().c_str(),
                f["evaluation"].get<std::string>().c_str(), FormatNumber(f["area_mm2"].get<double>()).c_str(),
                f["source_id"].get<int>(), size.c_str(), name.c_str());
  }
}

}  // namespace

int RunInfoCommand(const std::vector<std::string>& args) {
  CLI::App app("Describe a CAD model, mesh or scan file: format, size, bounding box (mm)", "info");
  std::string path;
  bool json = false;
  std::string units_text = "mm";
  app.add_option("file", path, "CAD model (.igs .iges .stp .step), scan (.ply .pcd .xyz .asc .csv .txt .pts) or mesh (.stl .ply .obj) file")->required();
  app.add_flag("--json", json, "print one JSON object instead of text");
  app.add_option("--units", units_text, "unit of the file's coordinates: mm, cm, m or in (default mm)");
  int exit_code = 0;
  if (!ParseCommandLine(app, args, &exit_code)) return exit_code;
  LengthUnit units;
  if (!FromString(units_text, &units)) {
    PrintError("info", "--units " + units_text + ": must be one of mm, cm, m, in");
    return 2;
  }
  InfoKind kind = InfoKind::kScan;
  Status status = DetectKind(path, &kind);
  Json out;
  if (status.ok()) {
    switch (kind) {
      case InfoKind::kScan: status = DescribeScan(path, units, &out); break;
      case InfoKind::kMesh: status = DescribeMesh(path, units, &out); break;
      case InfoKind::kCadModel: status = DescribeCadModel(path, &out); break;
    }
  }
  if (!status.ok()) {
    PrintError("info", status.message());
    return ExitCodeFor(status);
  }
  if (json) {
    std::cout << DumpJson(out, 2) << "\n";
  } else {
    PrintText(out);
  }
  return 0;
}

}  // namespace cadinspect
