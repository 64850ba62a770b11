#include "app/inspection_outputs.h"

#include <chrono>
#include <iostream>
#include <sstream>

#include "history/history_store.h"
#include "inspect/inspection_files.h"
#include "reports/pdf_report.h"
#include "reports/report_images.h"
#include "reports/result_files.h"

namespace cadinspect {

Status ParseReportList(const std::string& text, InspectionOutputs* outputs) {
  std::stringstream in(text);
  std::string item;
  outputs->pdf = false;
  while (std::getline(in, item, ',')) {
    if (item == "pdf") outputs->pdf = true;
    else if (item != "csv" && item != "json" && item != "qif") {
      return Status::InvalidArgument("--report '" + text + "': items must be pdf, csv, json or qif");
    }
  }
  return Status::Ok();
}

Status WriteInspectionOutputs(const std::string& out_dir, const InspectionResult& result, const CadModel& model,
                              const InspectionOutputs& outputs, bool verbose, double* write_seconds) {
  const auto start = std::chrono::steady_clock::now();
  if (Status st = WriteResultFiles(out_dir, result); !st.ok()) return st;
  if (write_seconds) *write_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (!outputs.pdf) return Status::Ok();
  PdfReportOptions pdf_options;
  pdf_options.creation_time_utc = InspectionTimeUtc();
  ReportImages images;
  const PdfReportSummary pdf = WritePdfReport(result, &model.mesh, pdf_options, out_dir + "/report.pdf", &images);
  if (!pdf.ok()) return Status::InvalidInput(out_dir + "/report.pdf: " + pdf.message);
  if (Status st = WriteReportImages(images, out_dir); !st.ok()) return st;
  if (verbose) std::cerr << pdf.BriefReport() << "\n";
  return Status::Ok();
}

Status StoreInspection(HistoryStore* store, const InspectionResult& result, const std::string& serial,
                       const std::string& out_dir, std::string* message) {
  InspectionRecord record;
  if (Status s = MakeInspectionRecord(result, serial, out_dir, &record); !s.ok()) return s;
  StoreOutcome outcome;
  if (Status s = store->Store(record, &outcome); !s.ok()) return s;
  if (message) *message = std::string("history: ") + ToString(outcome) + " " + serial + " in " + store->location();
  return Status::Ok();
}

}  // namespace cadinspect
