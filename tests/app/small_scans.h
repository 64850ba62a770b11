#pragma once
// Small simulated scans of the demo part for the batch, SPC and scale-out tests: the demo's
// sensor (five views, 0.025 mm noise) sampling coarser, so that one inspection takes a
// fraction of a second. The demo model is read once per test process.

#include <string>
#include <vector>

#include "acquisition/defect_spec.h"

namespace cadinspect::testing {

// Writes one scan per entry of defects (an empty spec: the nominal part) to
// dir/<prefix><k>.ply, k = 1, 2, ..., with seeds first_seed, first_seed + 1, ...; the paths.
// Fails the calling test (ADD_FAILURE) and returns fewer paths when a simulation fails.
std::vector<std::string> SimulateDemoScans(const std::string& dir, const std::string& prefix,
                                           const std::vector<DefectSpec>& defects, uint64_t first_seed);

// The demo part's tolerances for these scans (a temporary file, written once per process):
// fixtures/demo/tolerances.yaml with the pad's four side faces (12-15, strips 1.5-4 mm tall)
// not required, since the coarse profiles (3 mm apart) put only a few points on them.
std::string CoarseScanTolerances();

// A CSV manifest of the demo part (with CoarseScanTolerances()): one row per scan, serial =
// the scan's file stem; extra
// lines (already formatted) are appended after the rows. Returns its path.
std::string WriteDemoManifest(const std::string& path, const std::vector<std::string>& scans,
                              const std::vector<std::string>& extra_lines = {});

// An offset of face_id by amount_mm (0: no defect).
DefectSpec FaceOffset(int face_id, double amount_mm);

}  // namespace cadinspect::testing
