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

namespace {

// The CAD model, with the reader's summary and warnings logged.
Status ReadModel(const std::string& cad_path, const CadReadOptions& cad_options, CadModel* model,
                 Progress* progress) {
  CadReadSummary cad_summary;
  if (Status s = ReadCadModel(cad_path, cad_options, model, &cad_summary, progress); !s.ok()) return s;
  CI_LOG(kInfo) << cad_path << ": " << cad_summary.BriefReport();
  for (const std::string& w : cad_summary.warnings) CI_LOG(kWarning) << cad_path << ": " << w;
  return Status::Ok();
}

// The scan and the projector on an already read model.
Status ReadScanAndProjector(const std::string& scan_path, LengthUnit scan_units, const ProjectionOptions& projection,
                            const CadModel& model, Scan* scan, std::unique_ptr<CadProjector>* projector) {
  ScanReadInfo scan_info;
  ScanReadOptions scan_options;
  scan_options.units = scan_units;
  if (Status s = ReadScan(scan_path, scan_options, scan, &scan_info); !s.ok()) return s;
  Status status;
  *projector = CadProjector::Build(model, projection, &status);
  if (!*projector) return status.ok() ? Status::Internal("cannot build the CAD projector") : status;
  return Status::Ok();
}

}  // namespace

Status ReadModelAndScan(const std::string& cad_path, const CadReadOptions& cad_options,
                        const std::string& scan_path, LengthUnit scan_units,
                        const ProjectionOptions& projection, CadModel* model, Scan* scan,
                        std::unique_ptr<CadProjector>* projector, Progress* progress) {
  if (Status s = ReadModel(cad_path, cad_options, model, progress); !s.ok()) return s;
  return ReadScanAndProjector(scan_path, scan_units, projection, *model, scan, projector);
}

namespace {

// The checks and the specification: a bad one is a usage error (exit 2) found before anything
// heavy runs.
Status CheckAndLoadSpec(const InspectionFiles& files, const InspectionOptions& options, ToleranceSpec* spec) {
  std::string error;
  if (!options.Check(&error)) return Status::InvalidArgument(error);
  if (!files.cad.Check(&error)) return Status::InvalidArgument(error);
  if (Status s = LoadToleranceSpec(files.tolerance_path, spec); !s.ok()) return s;
  if (!spec->Check(&error)) return Status::InvalidArgument(files.tolerance_path + ": " + error);
  return Status::Ok();
}

// From the read model on: the spec against the model, the scan, the pipeline.
Status InspectOnModel(const InspectionFiles& files, const InspectionOptions& options, const ToleranceSpec& spec,
                      const CadModel& model, std::chrono::steady_clock::time_point start, InspectionResult* result,
                      InspectionSummary* summary, Progress* progress) {
  // Entries naming faces the model does not have are usage errors (exit 2), found before the
  // scan is read.
  std::vector<FaceTolerance> per_face;
  if (Status s = spec.Resolve(model, &per_face); !s.ok()) return s;
  Scan scan;
  std::unique_ptr<CadProjector> projector;
  if (Status s = ReadScanAndProjector(files.scan_path, files.scan_units, ProjectionOptions{}, model, &scan, &projector);
      !s.ok()) {
    return s;
  }
  const double read_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  *summary = RunInspection(options, model, *projector, scan, spec, result, progress);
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

}  // namespace

Status RunInspectionOnFiles(const InspectionFiles& files, const InspectionOptions& options,
                            CadModel* model, InspectionResult* result, InspectionSummary* summary,
                            Progress* progress) {
  ToleranceSpec spec;
  if (Status s = CheckAndLoadSpec(files, options, &spec); !s.ok()) return s;
  const auto start = std::chrono::steady_clock::now();
  if (Status s = ReadModel(files.cad_path, files.cad, model, progress); !s.ok()) return s;
  return InspectOnModel(files, options, spec, *model, start, result, summary, progress);
}

Status RunInspectionOnModel(const InspectionFiles& files, const InspectionOptions& options, const CadModel& model,
                            InspectionResult* result, InspectionSummary* summary, Progress* progress) {
  ToleranceSpec spec;
  if (Status s = CheckAndLoadSpec(files, options, &spec); !s.ok()) return s;
  return InspectOnModel(files, options, spec, model, std::chrono::steady_clock::now(), result, summary, progress);
}

}  // namespace cadinspect
