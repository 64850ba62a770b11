// SimulationOptions checks, enum names and the SimulationSummary reports (simulator.h).
#include <cmath>
#include <iterator>
#include <sstream>

#include "acquisition/simulator.h"

namespace cadinspect {
namespace {

constexpr const char* kTerminationNames[] = {"not_run", "success", "no_points", "invalid_input", "cancelled",
                                             "over_limit"};

}  // namespace

const char* ToString(PoseMode mode) { return mode == PoseMode::kGiven ? "given" : "random"; }

bool FromString(const std::string& text, PoseMode* mode) {
  if (text == "given") *mode = PoseMode::kGiven;
  else if (text == "random") *mode = PoseMode::kRandom;
  else return false;
  return true;
}

bool SimulationOptions::Check(std::string* error) const {
  std::string why;
  auto fail = [&](const std::string& m) {
    if (error) *error = m;
    return false;
  };
  if (!sensor.Check(&why)) return fail(why);
  if (!defects.Check(&why)) return fail(why);
  if (!projection.Check(&why)) return fail(why);
  if (!plan_limits.Check(&why)) return fail("SimulationOptions::plan_limits: " + why);
  if (!(random_max_tilt_deg >= 0.0 && random_max_tilt_deg <= 180.0)) {
    return fail("SimulationOptions::random_max_tilt_deg = " + std::to_string(random_max_tilt_deg) + ", must be in [0, 180]");
  }
  if (!(random_max_shift_mm >= 0.0 && std::isfinite(random_max_shift_mm))) {
    return fail("SimulationOptions::random_max_shift_mm = " + std::to_string(random_max_shift_mm) + ", must be >= 0");
  }
  if (!scan_from_cad.Matrix().allFinite()) return fail("SimulationOptions::scan_from_cad must be finite");
  return true;
}

const char* ToString(SimulationSummary::Termination termination) {
  return kTerminationNames[static_cast<int>(termination)];
}

bool FromString(const std::string& text, SimulationSummary::Termination* termination) {
  for (int i = 0; i < static_cast<int>(std::size(kTerminationNames)); ++i) {
    if (text == kTerminationNames[i]) {
      *termination = static_cast<SimulationSummary::Termination>(i);
      return true;
    }
  }
  return false;
}

std::string SimulationSummary::BriefReport() const {
  std::ostringstream s;
  s << ToString(termination);
  if (termination == Termination::kSuccess) {
    s << ": " << points << " points (" << surface_points << " on " << faces_hit << " faces, outliers "
      << speckle_points << " speckle + " << multipath_points << " multipath + " << clutter_points
      << " clutter = " << std::round(outlier_fraction * 1000.0) / 10.0 << " %) from " << rays << " rays in "
      << seconds << " s";
  } else {
    s << ": " << message;
  }
  return s.str();
}

std::string SimulationSummary::FullReport() const {
  std::ostringstream s;
  s << "Simulation: " << ToString(termination) << " - " << message << "\n"
    << "  views " << views << ", passes " << passes << ", profiles " << profiles << ", rays " << rays << "\n"
    << "  rays lost: missed " << missed << ", outside depth of field " << out_of_depth << ", grazing " << grazing
    << ", occluded " << occluded << ", random dropouts " << random_dropouts << ", refinement failed "
    << refine_failed << ", fixture returns thinned " << clutter_thinned << "\n"
    << "  points " << points << ": surface " << surface_points << ", speckle " << speckle_points << ", multipath "
    << multipath_points << ", clutter " << clutter_points << " (outlier fraction " << outlier_fraction << ")\n"
    << "  range noise sigma " << min_sigma_mm << " .. " << max_sigma_mm << " mm\n"
    << "  faces with points " << faces_hit << " of " << points_per_face.size() << "\n";
  for (size_t i = 0; i < points_per_face.size(); ++i) {
    s << "    face " << i + 1 << ": " << points_per_face[i] << "\n";
  }
  const Eigen::Matrix4d m = cad_from_scan.Matrix();
  s << "  cad_from_scan:\n";
  for (int r = 0; r < 4; ++r) {
    s << "   ";
    for (int k = 0; k < 4; ++k) s << " " << m(r, k);
    s << "\n";
  }
  s << "  time " << seconds << " s\n";
  return s.str();
}

}  // namespace cadinspect
