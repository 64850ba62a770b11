// `cadinspect spc --db LOCATION --characteristic face:ID`: statistical process control of one
// characteristic over the inspections in the history database (history/spc.h): mean, sigma,
// Cp/Cpk against the face's band, I-MR and X-bar/R control limits, the Western Electric rules
// and the trend rule. Prints the figures and alarms; writes OUT/<name>_imr.png,
// <name>_xbar_r.png, <name>.csv and <name>.pdf. Exit 0 when computed (alarms or not), 2 usage,
// 3 an unusable database or too few values.

#include <CLI/CLI.hpp>

#include <filesystem>
#include <iostream>

#include "app/command_line.h"
#include "app/commands.h"
#include "history/history_store.h"
#include "history/spc.h"
#include "history/spc_charts.h"
#include "inspect/inspection_files.h"

namespace cadinspect {
namespace {

constexpr const char* kName = "spc";

// Statistics that are deviations against the face's band: capability applies to them.
bool IsDeviation(const std::string& statistic) {
  for (const char* s : {"mean_mm", "median_mm", "min_mm", "max_mm", "p1_mm", "p99_mm"}) {
    if (statistic == s) return true;
  }
  return false;
}

}  // namespace

int RunSpcCommand(const std::vector<std::string>& args) {
  CLI::App app("Statistical process control of a characteristic over the inspected parts: mean, sigma, Cp/Cpk, "
               "I-MR and X-bar/R charts with control limits, Western Electric and trend alarms (PNG, PDF, CSV)",
               kName);
  std::string db, characteristic, statistic = "mean_mm", out_dir = "spc";
  int last = 0;
  SpcOptions options;
  app.add_option("--db", db, "history database: an SQLite file or postgresql://...")->required();
  app.add_option("--characteristic", characteristic, "face:ID (a CAD face's statistic) or gdt:ID")->required();
  app.add_option("--statistic", statistic, "the face statistic charted: mean_mm, sigma_mm, min_mm, max_mm, median_mm, "
                                           "rms_mm, p1_mm, p99_mm, percent_in_band, coverage, form_error_mm");
  app.add_option("--last", last, "only the newest N parts (0: all)");
  app.add_option("--baseline", options.baseline_points, "control limits from the first N of the charted parts (0: all)");
  app.add_option("--subgroup", options.subgroup_size, "parts per X-bar/R subgroup, 2..10");
  app.add_option("--trend", options.trend_points, "points in a row rising or falling that raise a trend alarm");
  app.add_option("--out", out_dir, "folder for the charts, CSV and PDF (created when missing)");
  int exit_code = 0;
  if (!ParseCommandLine(app, args, &exit_code)) return exit_code;

  std::string error;
  if (!options.Check(&error)) return FailCommand(kName, Status::InvalidArgument(error));
  if (last < 0) return FailCommand(kName, Status::InvalidArgument("--last " + std::to_string(last) + ": must be >= 0"));
  int id = 0;
  const size_t colon = characteristic.find(':');
  const std::string kind = characteristic.substr(0, colon);
  try {
    size_t used = 0;
    if (colon == std::string::npos) throw std::invalid_argument("no id");
    id = std::stoi(characteristic.substr(colon + 1), &used);
    if (used != characteristic.size() - colon - 1 || id < 1) throw std::invalid_argument("bad id");
  } catch (const std::exception&) {
    return FailCommand(kName, Status::InvalidArgument("--characteristic " + characteristic + ": must be face:ID or gdt:ID (ID >= 1)"));
  }
  if (kind != "face" && kind != "gdt") {
    return FailCommand(kName, Status::InvalidArgument("--characteristic " + characteristic + ": must be face:ID or gdt:ID"));
  }
  std::unique_ptr<HistoryStore> store;
  if (Status s = HistoryStore::Open(db, {}, &store); !s.ok()) return FailCommand(kName, s);
  if (kind == "gdt") {
    return FailCommand(kName, Status::InvalidInput(store->location() + ": schema version " +
                                                   std::to_string(store->schema_version()) +
                                                   " stores no GD&T results yet; chart a face:ID"));
  }
  std::vector<SeriesPoint> points;
  if (Status s = store->FaceSeries(id, statistic, last, &points); !s.ok()) return FailCommand(kName, s);
  if (points.empty()) {
    return FailCommand(kName, Status::InvalidInput(store->location() + ": no inspection has a " + statistic + " for face " +
                                                   std::to_string(id)));
  }
  std::vector<double> values;
  for (const SeriesPoint& p : points) values.push_back(p.value);
  const bool band = IsDeviation(statistic);
  const SpcSummary summary = RunSpc(options, values, band ? points.back().lower_mm : SpcSummary::kNaN,
                                    band ? points.back().upper_mm : SpcSummary::kNaN);
  if (!summary.ok()) return FailCommand(kName, Status::InvalidInput(store->location() + ": " + summary.BriefReport()));

  std::error_code ec;
  std::filesystem::create_directories(out_dir, ec);
  if (!std::filesystem::is_directory(out_dir)) {
    return FailCommand(kName, Status::InvalidInput("--out " + out_dir + ": cannot create the folder"));
  }
  SpcChartInfo info;
  info.characteristic = characteristic + " " + statistic;
  info.unit = statistic.size() > 3 && statistic.compare(statistic.size() - 3, 3, "_mm") == 0 ? "mm"
              : statistic == "percent_in_band"                                               ? "%"
                                                                                             : "";
  info.database = store->location();
  const std::string prefix = out_dir + "/face" + std::to_string(id) + "_" + statistic;
  if (Status s = WriteSpcOutputs(prefix, summary, points, info, InspectionTimeUtc()); !s.ok()) return FailCommand(kName, s);
  std::cout << info.characteristic << " over " << points.size() << " parts (" << points.front().serial << " .. "
            << points.back().serial << ")\n"
            << summary.FullReport() << "wrote " << prefix << "_imr.png, "
            << (summary.subgroup_means.empty() ? "" : prefix + "_xbar_r.png, ") << prefix << ".csv, " << prefix << ".pdf\n";
  return 0;
}

}  // namespace cadinspect
