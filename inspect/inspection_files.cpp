#include "inspect/inspection_files.h"

#include <chrono>
#include <cstdlib>
#include <ctime>

#include "acquisition/scan_io.h"
#include "common/logging.h"
#include "common/version.h"
#include "inspect/tolerance_spec.h"

namespace cadinspect {

int64_t InspectionTimeUtc() {
  if (const char* env = std::getenv("SOURCE_DATE_EPOCH")) {
    char* end = nullptr;
    const long long v = std::strtoll(env, &end, 10);
    if (end != env && *end == '\0' && v >= 0) return v;
  }
  return static_cast<int64_t>(std::time(nullptr));
}

std::string IsoDateUtc(int64_t seconds) {
  const std::time_t t = static_cast<std::time_t>(seconds);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof(buf), "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

Status RunInspectionOnFiles(const InspectionFiles& files, const InspectionOptions& options,
                            CadModel* model, InspectionResult* result, InspectionSummary* summary,
                            Progress* progress) {
  std::string error;
  if (!options.Check(&error)) return Status::InvalidArgument(error);
  if (!files.cad.Check(&error)) return Status::InvalidArgument(error);
  // The spec first: a bad spec is a usage error (exit 2) and nothing heavy should run.
  ToleranceSpec spec;
  if (Status s = LoadToleranceSpec(files.tolerance_path, &spec); !s.ok()) return s;
  if (!spec.Check(&error)) return Status::InvalidArgument(files.tolerance_path + ": " + error);
  const auto start = std::chrono::steady_clock::now();
  CadReadSummary cad_summary;
  if (Status s = ReadCadModel(files.cad_path, files.cad, model, &cad_summary, progress); !s.ok()) return s;
  for (const std::string& w : cad_summary.warnings) CI_LOG(kWarning) << files.cad_path << ": " << w;
  std::vector<FaceTolerance> per_face;
  if (Status s = spec.Resolve(*model, &per_face); !s.ok()) return s;
  Scan scan;
  ScanReadInfo scan_info;
  ScanReadOptions scan_options;
  scan_options.units = files.scan_units;
  if (Status s = ReadScan(files.scan_path, scan_options, &scan, &scan_info); !s.ok()) return s;
  Status status;
  const auto projector = CadProjector::Build(*model, ProjectionOptions{}, &status);
  if (!projector) return status.ok() ? Status::Internal("cannot build the CAD projector") : status;
  const double read_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  *summary = RunInspection(options, *model, *projector, scan, spec, result, progress);
  if (!summary->has_verdict()) {
    return summary->termination == InspectionSummary::Termination::kCancelled
               ? Status::Cancelled(summary->message)
               : Status::InvalidInput(files.scan_path + ": " + summary->message);
  }
  result->inputs.cad_path = files.cad_path;
  result->inputs.scan_path = files.scan_path;
  result->inputs.tolerance_path = files.tolerance_path;
  result->inputs.date_utc = IsoDateUtc(InspectionTimeUtc());
  result->inputs.program_version = CADINSPECT_VERSION;
  result->times.read_seconds = read_seconds;
  summary->times.read_seconds = read_seconds;
  return Status::Ok();
}

}  // namespace cadinspect
