#pragma once
// Reads any CAD model: IGES and STEP through OpenCASCADE (exact NURBS faces, tessellated),
// STL/PLY/OBJ meshes (faces found by region growing and classified by primitive fits).

#include <string>
#include <vector>

#include "cad/cad_model.h"
#include "common/progress.h"
#include "common/status.h"
#include "common/units.h"

namespace cadinspect {

// How IGES/STEP files are read (cad/cad_read_child.h): in a child process by default, so that a
// crash or a hang inside OpenCASCADE on a malformed file ends in a refusal naming the file.
struct CadReadIsolationOptions {
  // true: read in a child process (the executable cadinspect-read-cad); false: in this process,
  // with OpenCASCADE's signal handlers installed while it reads (an access violation on the
  // reading thread becomes an error; a crash on another thread or a hang is not caught).
  bool child_process = true;
  // The child's time limit is base_seconds + seconds_per_mb * (file size in MiB); the
  // environment variable CADINSPECT_CAD_TIME_LIMIT=SECONDS replaces it (0: no limit).
  // Seconds any file gets, >= 0 (NIST CTC-02, 1.1 MiB, reads in ~1.5 s on an idle core).
  double base_seconds = 60.0;
  // Seconds per MiB of the file on top, >= 0.
  double seconds_per_mb = 30.0;
  // The child executable; "": $CADINSPECT_CAD_READER, else cadinspect-read-cad next to the
  // running executable. When it does not exist the file is read in this process (a warning).
  std::string helper_path;
  bool Check(std::string* error) const;
};

struct CadReadOptions {
  // Tessellation chord deviation, mm; <= 0 means max(0.005 mm, 1e-4 of the bounding-box
  // diagonal) (the rule of cad/tessellation.h, EffectiveChordTolerance).
  double chord_tolerance_mm = 0.0;
  // Angular deflection of the tessellation, degrees; in (0, 90].
  double angular_tolerance_deg = 10.0;
  // Unit of a mesh file's coordinates (IGES/STEP carry their own unit).
  LengthUnit mesh_units = LengthUnit::kMillimetre;
  // STL region growing: neighbouring triangles whose normals differ by more than this start a
  // new face, degrees; in (0, 180).
  double feature_angle_deg = 30.0;
  // Directory of cached read models (cad/model_cache.h): a file read before with the same
  // options is loaded from there. "" (the default): read the file every time. The commands
  // use DefaultCadCacheDirectory().
  std::string cache_dir;
  // IGES/STEP: child process and its time limit.
  CadReadIsolationOptions isolation;
  bool Check(std::string* error) const;
};

enum class CadReadTermination {
  kNotRun,
  kSuccess,   // every face usable
  kPartial,   // model usable, but some faces unsupported (listed in warnings)
  kFailed,    // nothing usable: unreadable, malformed, no faces, every face unsupported
  kCancelled,
};
const char* ToString(CadReadTermination termination);  // "not_run", "success", "partial", ...
bool FromString(const std::string& text, CadReadTermination* termination);

struct CadReadSummary {
  CadReadTermination termination = CadReadTermination::kNotRun;
  std::string message;
  std::string format;                 // as CadModel::format
  int num_faces = 0;
  std::vector<std::string> warnings;  // e.g. "face 12 (IGES DE 245): surface could not be converted to NURBS"
  int unsupported_faces = 0;
  int opencascade_faces = 0;          // measured through OpenCASCADE's evaluation (no exact NURBS)
  double chord_tolerance_mm = 0.0;    // tessellation deflection used (0 for a read mesh)
  size_t num_triangles = 0;
  double read_seconds = 0.0;          // parsing and transfer (IGES/STEP) or mesh reading
  double tessellate_seconds = 0.0;    // meshing (IGES/STEP) or region growing (meshes)
  double convert_seconds = 0.0;       // faces to NURBS, trims, areas (IGES/STEP)
  bool from_cache = false;            // loaded from CadReadOptions::cache_dir (read_seconds: the load)
  // One line: termination, format, faces, unsupported and OpenCASCADE-evaluated faces,
  // triangles, seconds.
  std::string BriefReport() const;
  // Every figure and every warning, one per line.
  std::string FullReport() const;
};

// Dispatches on content/extension (.igs/.iges, .stp/.step, .stl/.ply/.obj). IGES/STEP files
// are first checked for truncation (cad/cad_file_check.h), then read as options.isolation
// says. Exit-code class kInvalidInput (3) when nothing usable remains, when the reader crashed
// or ran out of time; OpenCASCADE exceptions never escape.
Status ReadCadModel(const std::string& path, const CadReadOptions& options, CadModel* model,
                    CadReadSummary* summary, Progress* progress = nullptr);

}  // namespace cadinspect
