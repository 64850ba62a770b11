#pragma once
// The parts of a `cadinspect batch`: a manifest file (CSV or YAML), one row per part, each
// naming the serial number, the scan, the CAD model, the tolerance specification and
// optionally a scan setup file. Paths are relative to the manifest's folder unless absolute.
//
// CSV: a header naming the columns (any order; `setup` optional), then one row per part;
// blank lines and lines starting with '#' are skipped; fields may be quoted RFC 4180 style.
//     serial,scan,cad,tolerances,setup
//     SN-0001,scans/0001.ply,part.igs,tolerances.yaml,
// YAML: `parts:` a list of maps with the same keys.
//     parts:
//       - {serial: SN-0001, scan: scans/0001.ply, cad: part.igs, tolerances: tolerances.yaml}
//
// A scan setup file (YAML) says how that scan was taken: `units` (mm, cm, m, in; the scan
// file's coordinates), `cad_units` (of a mesh CAD file), `aligned` (true: the scan is already
// in the CAD frame) and `seed` (the registration's seed). Absent keys keep the defaults.

#include <cstdint>
#include <string>
#include <vector>

#include "common/status.h"
#include "common/units.h"

namespace cadinspect {

struct ScanSetup {
  LengthUnit scan_units = LengthUnit::kMillimetre;  // unit of the scan file's coordinates
  LengthUnit cad_units = LengthUnit::kMillimetre;   // unit of a mesh CAD file (STL/PLY/OBJ)
  bool aligned = false;   // the scan is in the CAD frame: registration is skipped
  uint64_t seed = 1;      // seed of the registration's random choices
};

struct ManifestRow {
  int line = 0;       // 1-based line of the row in the manifest
  int index = 0;      // 0-based position among the manifest's part rows (good or bad): shards split on it
  std::string serial;
  std::string scan_path, cad_path, tolerance_path, setup_path;  // resolved ("" setup: defaults)
};

// A row that cannot be run, with its line.
struct ManifestProblem {
  int line = 0;
  int index = -1;  // the row's index, -1 when the problem is not one row's (the header)
  std::string message;
};

// Reads the manifest: good rows into *rows, bad ones (missing fields, an unusable or
// duplicate serial) into *problems naming the line. A non-ok Status when the file as a whole
// is unusable (unreadable, no header, YAML syntax).
Status ReadManifest(const std::string& path, std::vector<ManifestRow>* rows, std::vector<ManifestProblem>* problems);

// Reads a scan setup file. kInvalidInput naming the file, line and key.
Status LoadScanSetup(const std::string& path, ScanSetup* setup);

// True when serial can name a result folder: not empty, no '/', '\\' or control characters,
// not "." or "..".
bool IsUsableSerial(const std::string& serial);

}  // namespace cadinspect
