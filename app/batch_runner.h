#pragma once
// The parts of a batch, one at a time: each part's scan setup, its CAD model (read once per
// batch per model and reused), the inspect pipeline (inspect/inspection_files.h), the result
// files into OUT/<serial>/ and the record in the history database. A part that cannot be
// inspected is reported and the batch goes on.

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "app/batch_manifest.h"
#include "app/inspection_outputs.h"
#include "cad/cad_model.h"
#include "cad/cad_reader.h"
#include "common/status.h"
#include "inspect/verdict.h"

namespace cadinspect {

class HistoryStore;

struct BatchOptions {
  std::string out_dir;            // results go to out_dir/<serial>/
  InspectionOutputs outputs;      // which files each part writes
  double chord_tolerance_mm = 0;  // tessellation chord tolerance, mm (0: automatic)
  bool verbose = false;           // print each part's stage reports
  bool Check(std::string* error) const;
};

// How one part ended.
struct PartOutcome {
  int line = 0;                 // manifest line (0 in watch mode)
  std::string serial;
  Status status;                // not ok: the part could not be inspected or stored
  Verdict verdict = Verdict::kInconclusive;  // meaningful when status.ok()
  std::string out_dir;
  double seconds = 0.0;         // wall time of the part
  std::string stored;           // what the history database did ("" when not stored)
};

class BatchRunner {
 public:
  // store may be null (no history database).
  BatchRunner(const BatchOptions& options, HistoryStore* store) : options_(options), store_(store) {}
  PartOutcome Run(const ManifestRow& row);

 private:
  // The model of cad_path read with options, read on first use; null with *status on failure.
  const CadModel* Model(const std::string& cad_path, const CadReadOptions& options, Status* status);

  BatchOptions options_;
  HistoryStore* store_;
  struct CachedModel {
    Status status;
    std::unique_ptr<CadModel> model;
  };
  std::map<std::string, CachedModel> models_;
};

// The batch's exit code: an error's code (2, 3, 4; the highest) when any part could not be
// inspected, else the worst verdict's (FAIL 20 > INCONCLUSIVE 30 > REWORK 10 > PASS 0, the
// part verdict's own precedence); 0 for no part.
int BatchExitCode(const std::vector<PartOutcome>& parts);

// The summary printed at the end: counts per verdict and the failed parts with their lines.
std::string BatchSummaryText(const std::vector<PartOutcome>& parts, const std::string& manifest);

}  // namespace cadinspect
