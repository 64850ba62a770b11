#pragma once
// Real CAD models for the registration tests: read with their projector, registered from a
// start near a random truth.

#include <memory>
#include <string>

#include "cad/cad_model.h"
#include "cad/projection.h"
#include "registration/registration.h"

namespace cadinspect::testing {

// A CAD file read with its projector (nullptr after a failed EXPECT naming the error).
struct Part {
  CadModel model;
  std::unique_ptr<CadProjector> projector;
};
std::unique_ptr<Part> LoadPart(const std::string& path);

// Registers scan_in_cad seen from a random pose, starting 10 deg / 5 mm off the truth; returns
// the pose error at the CAD bounding box's centre.
PoseError RegisterNear(const Part& part, const Scan& scan_in_cad, const RegistrationOptions& options,
                       RegistrationSummary* out);

}  // namespace cadinspect::testing
