#pragma once
// The contract every reader keeps on any input, checked by the libFuzzer targets: either a
// usable result whose arrays agree, or a kInvalidInput (or kInvalidArgument for a spec) whose
// message names the file, with the output left empty. A broken contract aborts, which
// libFuzzer reports as a finding with the input that caused it.

#include <cstdio>
#include <cstdlib>
#include <string>

#include "acquisition/scan.h"
#include "cad/mesh.h"
#include "common/status.h"

namespace cadinspect::fuzz {

[[noreturn]] inline void Broken(const std::string& what) {
  std::fprintf(stderr, "contract broken: %s\n", what.c_str());
  std::abort();
}

// A failed read: the expected code and a message that names the source.
inline void CheckRefusal(const std::string& source, const Status& status, StatusCode expected) {
  if (status.code() != expected) Broken("status " + status.ToString() + ", expected code " + ToString(expected));
  if (status.message().rfind(source, 0) != 0) Broken("the message does not name " + source + ": " + status.message());
}

inline void CheckScanRead(const std::string& path, const Status& status, const Scan& scan) {
  if (!status.ok()) {
    CheckRefusal(path, status, StatusCode::kInvalidInput);
    if (scan.size() != 0) Broken("a refused scan kept " + std::to_string(scan.size()) + " points");
    return;
  }
  const size_t n = scan.size();
  if ((!scan.normals.empty() && scan.normals.size() != n) || (!scan.intensity.empty() && scan.intensity.size() != n) ||
      (!scan.sensor_origins.empty() && scan.sensor_origins.size() != n)) {
    Broken("per-point arrays disagree with the " + std::to_string(n) + " points");
  }
  for (const auto& [name, column] : scan.extra) {
    if (column.size() != n) Broken("extra '" + name + "' has " + std::to_string(column.size()) + " values");
  }
  if (scan.organised()) {
    if (static_cast<size_t>(scan.rows) * static_cast<size_t>(scan.cols) != n) Broken("rows x cols != points");
  } else {
    for (const Eigen::Vector3d& p : scan.points) {
      if (!p.allFinite()) Broken("a non-finite point in an unorganised scan");
    }
  }
}

inline void CheckMeshRead(const std::string& path, const Status& status, const Mesh& mesh) {
  if (!status.ok()) {
    CheckRefusal(path, status, StatusCode::kInvalidInput);
    if (!mesh.triangles.empty() || !mesh.vertices.empty()) Broken("a refused mesh kept its arrays");
    return;
  }
  if (mesh.triangles.empty()) Broken("a mesh without triangles was accepted");
  for (const Eigen::Vector3d& v : mesh.vertices) {
    if (!v.allFinite()) Broken("a non-finite vertex");
  }
  for (const Eigen::Vector3i& t : mesh.triangles) {
    for (int k = 0; k < 3; ++k) {
      if (t[k] < 0 || static_cast<size_t>(t[k]) >= mesh.vertices.size()) Broken("a vertex index out of range");
    }
  }
  if (!mesh.triangle_face_id.empty() && mesh.triangle_face_id.size() != mesh.triangles.size()) Broken("face ids disagree");
  if (!mesh.vertex_uv.empty() && mesh.vertex_uv.size() != mesh.vertices.size()) Broken("uv disagree");
}

}  // namespace cadinspect::fuzz
