#pragma once
// The inspection from file names: read the tolerance specification, the CAD model and the
// scan, build the projector and run the pipeline. One place for `cadinspect inspect` and the
// viewer, so both read inputs and fill InspectionInputs the same way.

#include <cstdint>
#include <memory>
#include <string>

#include "cad/cad_model.h"
#include "acquisition/scan.h"
#include "cad/cad_reader.h"
#include "cad/projection.h"
#include "common/progress.h"
#include "common/status.h"
#include "common/units.h"
#include "inspect/inspection.h"

namespace cadinspect {

struct InspectionFiles {
  std::string cad_path;
  std::string scan_path;
  std::string tolerance_path;
  LengthUnit scan_units = LengthUnit::kMillimetre;  // the scan file's unit (formats carry none)
  CadReadOptions cad;
};

// The CAD model, the scan and the projector on the model: what every stage from registration
// on starts from. Warnings of the CAD reader are logged. The first failing input's Status.
Status ReadModelAndScan(const std::string& cad_path, const CadReadOptions& cad_options,
                        const std::string& scan_path, LengthUnit scan_units,
                        const ProjectionOptions& projection, CadModel* model, Scan* scan,
                        std::unique_ptr<CadProjector>* projector, Progress* progress = nullptr);

// Reads the inputs and runs RunInspection. The specification is read and checked first, and
// against the CAD model before the scan is read, so a bad spec runs nothing. A non-ok Status means an
// input could not be used (its code gives the exit class: kInvalidArgument for a bad spec,
// kInvalidInput for an unreadable file, kCancelled); a pipeline that ran but gave no verdict
// is kInvalidInput naming the scan. model receives the CAD model, result the inspection with
// its inputs filled (paths, counts, date, version).
Status RunInspectionOnFiles(const InspectionFiles& files, const InspectionOptions& options,
                            CadModel* model, InspectionResult* result, InspectionSummary* summary,
                            Progress* progress = nullptr);

// RunInspectionOnFiles on a model already read from files.cad_path with files.cad (a batch
// reads each model once): the same checks, spec and scan reading, pipeline and result.
Status RunInspectionOnModel(const InspectionFiles& files, const InspectionOptions& options, const CadModel& model,
                            InspectionResult* result, InspectionSummary* summary, Progress* progress = nullptr);

// Seconds since the epoch (UTC) of an inspection or report: SOURCE_DATE_EPOCH (the
// reproducible-builds convention) when set, so the same inputs give byte-identical files;
// otherwise now.
int64_t InspectionTimeUtc();
// "2026-12-12T09:00:00Z".
std::string IsoDateUtc(int64_t seconds);

}  // namespace cadinspect
