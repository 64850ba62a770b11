#pragma once
// Ground truth of a simulated scan and its files: truth.json (pose, counts, what was simulated)
// plus a companion CSV with one row per scan point.
//
// Output contract: truth.json holds "cad_from_scan" (4x4, row-major, as 4 rows of 4
// numbers) and "points_csv" naming the companion CSV (relative to the JSON's folder), whose
// header starts `index,face_id,true_deviation_mm`, `index` being the 0-based position of the
// point in the scan file. Per-point truth goes to the CSV, not to PLY properties, so that the
// scan file is what a real sensor would write and any scan reader can be tested on it.
//
// CSV columns: index, face_id (0 = outlier or fixture clutter), true_deviation_mm (the
// defect at the point, no noise), measured_deviation_mm (signed distance of the written,
// noisy point from the nominal face), kind (surface|speckle|multipath|clutter), foot_x_mm,
// foot_y_mm, foot_z_mm (true foot point on the nominal CAD, CAD frame), view. Values that do
// not exist for outliers are written as "nan".

#include <Eigen/Core>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "common/rigid_transform.h"
#include "common/status.h"

namespace cadinspect {

enum class PointKind {
  kSurface,    // a genuine return from the part
  kSpeckle,    // speckle spike: displaced along the laser ray
  kMultipath,  // the detector saw a secondary reflection off a concave neighbour
  kClutter,    // a return from the fixture (table, clamps)
};
const char* ToString(PointKind kind);  // "surface", "speckle", "multipath", "clutter"
bool FromString(const std::string& text, PointKind* kind);

struct PointTruth {
  int face_id = 0;  // true CAD face (1-based); 0 for every non-surface point
  PointKind kind = PointKind::kSurface;
  // True signed deviation of the real (defective) surface at the point, no noise, mm.
  double true_deviation_mm = std::numeric_limits<double>::quiet_NaN();
  // Signed distance of the written (noisy) point from the nominal face it was measured on
  // (exact NURBS projection; tangent plane on mesh faces), mm.
  double measured_deviation_mm = std::numeric_limits<double>::quiet_NaN();
  // Foot point on the nominal CAD face, CAD frame, mm (NaN for non-surface points).
  Eigen::Vector3d foot_in_cad = Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
  int view = 0;  // rotary-table view the point was measured in
};

struct ScanTruth {
  RigidTransform cad_from_scan;  // maps scan (sensor) coordinates onto the CAD
  uint64_t seed = 0;
  std::string cad_path;          // the CAD model simulated (informational)
  std::string defects_yaml;      // the DefectSpec as YAML ("" when none)
  std::string sensor_yaml;       // the SensorOptions as YAML ("" when unknown)
  std::vector<PointTruth> points;  // #P, parallel to Scan::points

  size_t CountKind(PointKind kind) const;
  double OutlierFraction() const;  // non-surface points / all points (0 when empty)
};

// Writes json_path and, next to it, the companion CSV (json_path with its extension replaced
// by ".csv"), both atomically; deterministic text (no times, shortest round-trip doubles for
// the pose, 6 decimals = 1 nm for per-point values).
Status WriteScanTruth(const std::string& json_path, const ScanTruth& truth);
// The companion CSV path WriteScanTruth uses for json_path.
std::string TruthCsvPathFor(const std::string& json_path);
// Reads truth.json and its CSV (points). "cad_from_scan" may be 4 rows or 16 numbers.
// kInvalidInput naming the file and line on any error.
Status ReadScanTruth(const std::string& json_path, ScanTruth* truth);

}  // namespace cadinspect
