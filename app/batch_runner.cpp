#include "app/batch_runner.h"

#include <chrono>
#include <filesystem>
#include <iostream>
#include <sstream>

#include "cad/model_cache.h"
#include "common/logging.h"
#include "common/staged_directory.h"
#include "inspect/inspection_files.h"
#include "reports/result_files.h"

namespace cadinspect {

bool BatchOptions::Check(std::string* error) const {
  if (out_dir.empty()) {
    *error = "BatchOptions::out_dir is empty, must name the results folder";
    return false;
  }
  if (!(chord_tolerance_mm >= 0.0)) {
    *error = "BatchOptions::chord_tolerance_mm = " + std::to_string(chord_tolerance_mm) + ", must be >= 0";
    return false;
  }
  return true;
}

const CadModel* BatchRunner::Model(const std::string& cad_path, const CadReadOptions& options, Status* status) {
  const std::string key = cad_path + '\n' + ToString(options.mesh_units) + '\n' + std::to_string(options.chord_tolerance_mm);
  auto it = models_.find(key);
  if (it == models_.end()) {
    CachedModel cached;
    cached.model = std::make_unique<CadModel>();
    CadReadSummary summary;
    cached.status = ReadCadModel(cad_path, options, cached.model.get(), &summary);
    if (cached.status.ok()) {
      CI_LOG(kInfo) << cad_path << ": " << summary.BriefReport();
    }
    it = models_.emplace(key, std::move(cached)).first;
  }
  *status = it->second.status;
  return status->ok() ? it->second.model.get() : nullptr;
}

PartOutcome BatchRunner::Run(const ManifestRow& row) {
  const auto start = std::chrono::steady_clock::now();
  PartOutcome out;
  out.line = row.line;
  out.serial = row.serial;
  out.out_dir = (std::filesystem::path(options_.out_dir) / row.serial).string();
  auto finish = [&](Status status) {
    out.status = std::move(status);
    out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return out;
  };
  ScanSetup setup;
  if (!row.setup_path.empty()) {
    if (Status s = LoadScanSetup(row.setup_path, &setup); !s.ok()) return finish(s);
  }
  InspectionFiles files;
  files.cad_path = row.cad_path;
  files.scan_path = row.scan_path;
  files.tolerance_path = row.tolerance_path;
  files.scan_units = setup.scan_units;
  files.cad.mesh_units = setup.cad_units;
  files.cad.chord_tolerance_mm = options_.chord_tolerance_mm;
  files.cad.cache_dir = DefaultCadCacheDirectory();
  InspectionOptions options;
  options.registration.seed = setup.seed;
  options.skip_registration = setup.aligned;
  Status status;
  const CadModel* model = Model(files.cad_path, files.cad, &status);
  if (!model) return finish(status);
  InspectionResult result;
  InspectionSummary summary;
  if (Status s = RunInspectionOnModel(files, options, *model, &result, &summary); !s.ok()) return finish(s);
  result.inputs.serial = row.serial;
  out.verdict = result.verdict;
  // As in `inspect`: the part's files appear all together or not at all.
  std::unique_ptr<StagedDirectory> staged;
  if (Status s = StagedDirectory::Open(out.out_dir, &staged); !s.ok()) return finish(s);
  if (Status s = WriteInspectionOutputs(staged->path(), result, *model, options_.outputs, options_.verbose); !s.ok()) {
    return finish(s);
  }
  if (Status s = staged->Commit({kResultJsonName}); !s.ok()) return finish(s);
  if (store_) {
    if (Status s = StoreInspection(store_, result, row.serial, out.out_dir, &out.stored); !s.ok()) return finish(s);
  }
  return finish(Status::Ok());
}

int BatchExitCode(const std::vector<PartOutcome>& parts) {
  int error = 0;
  int worst_rank = -1;
  Verdict worst = Verdict::kPass;
  auto rank = [](Verdict v) { return v == Verdict::kFail ? 3 : v == Verdict::kInconclusive ? 2 : v == Verdict::kRework ? 1 : 0; };
  for (const PartOutcome& p : parts) {
    if (!p.status.ok()) error = std::max(error, ExitCodeFor(p.status));
    else if (rank(p.verdict) > worst_rank) worst_rank = rank(p.verdict), worst = p.verdict;
  }
  if (error) return error;
  return worst_rank < 0 ? 0 : ExitCodeFor(worst);
}

std::string BatchSummaryText(const std::vector<PartOutcome>& parts, const std::string& manifest) {
  int counts[4] = {0, 0, 0, 0}, errors = 0;
  for (const PartOutcome& p : parts) {
    if (!p.status.ok()) ++errors;
    else ++counts[static_cast<int>(p.verdict)];
  }
  std::ostringstream s;
  s << "batch: " << parts.size() << (parts.size() == 1 ? " part: " : " parts: ") << counts[0] << " PASS, " << counts[1] << " REWORK, " << counts[2]
    << " FAIL, " << counts[3] << " INCONCLUSIVE, " << errors << " not inspected\n";
  for (const PartOutcome& p : parts) {
    if (p.status.ok()) continue;
    s << "  not inspected: ";
    if (!p.serial.empty()) s << (p.line > 0 ? manifest + ": line " + std::to_string(p.line) + ": " : "") << p.serial << ": ";
    s << p.status.message() << "\n";
  }
  return s.str();
}

}  // namespace cadinspect
