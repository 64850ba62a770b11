// libFuzzer target: the sensor file parser and the scan plan it leads to. Any input must end
// in options that pass their Check and a plan within its work limits (or a refusal of the plan
// naming the keys), or in a kInvalidInput naming the source; the options' YAML reads back.
#include <string>

#include "acquisition/scan_plan.h"
#include "acquisition/sensor_options.h"
#include "cad/analytic_faces.h"
#include "fuzz/fuzz_check.h"
#include "fuzz/fuzz_input_file.h"

extern "C" int LLVMFuzzerInitialize(int*, char***) { return cadinspect::fuzz::Quiet(); }

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace cadinspect;
  static const CadModel box = MakeBoxModel(Eigen::Vector3d(40, 30, 20), 1);
  const std::string text(reinterpret_cast<const char*>(data), size);
  SensorOptions sensor;
  const Status status = ParseSensorOptions(text, "fuzz.yaml", &sensor);
  if (!status.ok()) {
    fuzz::CheckRefusal("fuzz.yaml", status, StatusCode::kInvalidInput);
    return 0;
  }
  std::string error;
  if (!sensor.Check(&error)) fuzz::Broken("parsed options fail their Check: " + error);
  // Small limits keep every accepted plan cheap to lay out here; the check is the same.
  ScanPlanLimits limits;
  limits.max_profiles = 20000;
  limits.max_rays = 2'000'000;
  const Status sized = CheckScanPlanSize(sensor, box.mesh, RigidTransform(), limits);
  if (!sized.ok()) {
    if (sized.code() != StatusCode::kInvalidInput) fuzz::Broken("a refused plan: " + sized.ToString());
  } else {
    // Without the models of sensor.objects: a sensor file naming some gets a refusal instead.
    Status placed;
    const ScanPlan plan = BuildScanPlan(sensor, box.mesh, RigidTransform(), {}, &placed);
    if (placed.ok() && (static_cast<int64_t>(plan.jobs.size()) > limits.max_profiles ||
                        static_cast<int64_t>(plan.jobs.size()) * plan.points_per_profile > limits.max_rays)) {
      fuzz::Broken("a plan beyond its limits: " + std::to_string(plan.jobs.size()) + " profiles");
    }
  }
  SensorOptions back;
  const Status reread = ParseSensorOptions(SensorOptionsToYaml(sensor), "again.yaml", &back);
  if (!reread.ok()) fuzz::Broken("the options' own YAML does not read back: " + reread.message());
  return 0;
}
