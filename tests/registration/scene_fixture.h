#pragma once
// Simulated scenes for the scene-registration tests: a camera-like sensor (noise from a
// metrology scanner's 0.025 mm to a time-of-flight camera's 3 mm) looking at a table with the
// part in a random pose, two clamps against it and other models around it.

#include <memory>
#include <vector>

#include "acquisition/simulator.h"
#include "cad/cad_model.h"

namespace cadinspect::testing {

// The other models of the scenes: ../shared/realdata's ASCII STL shape and deflector (empty
// when ../shared is absent), each read once per test binary.
const std::vector<std::shared_ptr<const Mesh>>& SceneClutterModels();

// part scaled by scale (mesh faces only: its exact surfaces stay behind), for scenes of a
// larger part seen by a coarser sensor.
CadModel ScaledMeshModel(const CadModel& part, double scale);

// A scene of part (any orientation, resting on the table, shifted up to 50 mm) seen by a
// 200 x 150 pixel camera 340 mm from the table, looking 35 deg from vertical (60 deg wide:
// about 400 x 350 mm of table, the demo part a few percent of the points), with range noise sigma_mm at the table, two clamps
// against the part's sides and three other models (from clutter, scaled to the part's size)
// around it; everything random from seed.
// scale multiplies every length of the scene (camera distance, table, clamps): with the part
// scaled alike, the same scene for a part that many times larger.
SimulationOptions MakeSceneOptions(const CadModel& part, const std::vector<std::shared_ptr<const Mesh>>& clutter,
                                   double sigma_mm, uint64_t seed, double scale = 1.0);

}  // namespace cadinspect::testing
