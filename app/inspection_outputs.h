#pragma once
// The outputs of one inspection, written the same way by `inspect` and `batch`: the result
// files (result.json, faces.csv, points.csv, result.qif) and, when asked, report.pdf with
// its images and histograms.csv; and the record in the history database.

#include <string>

#include "cad/cad_model.h"
#include "common/status.h"
#include "inspect/inspection_result.h"

namespace cadinspect {

class HistoryStore;

struct InspectionOutputs {
  bool pdf = true;  // report.pdf, its images and histograms.csv
};

// "--report pdf,csv,json[,qif]": csv, json and qif are always written (the output contract);
// pdf adds the report. kInvalidArgument naming the flag for an unknown item.
Status ParseReportList(const std::string& text, InspectionOutputs* outputs);

// Writes result's files into out_dir (created when missing). *write_seconds (optional)
// receives the result files' writing time.
Status WriteInspectionOutputs(const std::string& out_dir, const InspectionResult& result, const CadModel& model,
                              const InspectionOutputs& outputs, bool verbose, double* write_seconds = nullptr);

// Hashes the inputs and stores result as serial's inspection in store; *message (optional)
// says what was stored ("history: inserted SN-1 into results/history.sqlite").
Status StoreInspection(HistoryStore* store, const InspectionResult& result, const std::string& serial,
                       const std::string& out_dir, std::string* message = nullptr);

}  // namespace cadinspect
