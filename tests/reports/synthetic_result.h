#pragma once
// A synthetic inspected part for the report tests and bench/bench_report.cpp: a 200 x 100 x 20
// mm plate whose top is split into nx * ny square plane faces, plus 4 sides and the bottom
// (not inspected). Points with Gaussian noise on the top tiles and sides, 0.5 % gross
// outliers, a +0.3 mm bump on one tile (REWORK) and a -0.3 mm dent on another (FAIL). The
// statistics, form fits and verdicts come from inspect/ (InspectLabelledPoints), so the
// report shows what the pipeline would.

#include <cstdint>

#include "cad/cad_model.h"
#include "inspect/inspection_result.h"

namespace cadinspect::testing {

struct SyntheticPart {
  CadModel model;
  InspectionResult result;
  int bump_face = 0;  // the REWORK tile
  int dent_face = 0;  // the FAIL tile
};

// nx * ny top tiles (faces 1 .. nx*ny), then sides 1 .. 4 and the bottom; num_points points;
// noise sigma_mm. Deterministic for a seed.
SyntheticPart MakeSyntheticPart(int nx, int ny, size_t num_points, double sigma_mm = 0.02, uint64_t seed = 7);

}  // namespace cadinspect::testing
