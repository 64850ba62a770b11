#pragma once
// The SPC outputs: chart images (individuals + moving range, X-bar + R) as PNG, a one-page PDF
// with the charts, the figures and the alarms, and a CSV with one row per part. Drawn with
// the report module's helpers (reports/render.h PNG, reports/pdf_canvas.h PDF).

#include <string>
#include <vector>

#include "common/status.h"
#include "history/history_store.h"
#include "history/spc.h"
#include "reports/render.h"

namespace cadinspect {

// What is charted, for titles and the CSV.
struct SpcChartInfo {
  std::string characteristic;  // "face:12 mean_mm"
  std::string unit;            // "mm", "%", ""
  std::string database;        // where the values came from
};

// The individuals chart above its moving-range chart, width x height pixels: values, centre
// and control limits, the band when the summary has one, alarm points in red.
RgbImage RenderIndividualsChart(const SpcSummary& summary, const std::vector<SeriesPoint>& points,
                                const SpcChartInfo& info, int width_px, int height_px);
// The X-bar chart above its R chart (empty image when there is no complete subgroup).
RgbImage RenderSubgroupChart(const SpcSummary& summary, const SpcChartInfo& info, int width_px, int height_px);

// One row per point: index, inspection id, serial, date, value, moving range, centre, LCL, UCL,
// the rules fired at the point ("trend; beyond_3_sigma").
std::string SpcCsvText(const SpcSummary& summary, const std::vector<SeriesPoint>& points);

// Writes <prefix>_imr.png, <prefix>_xbar_r.png (when there are subgroups), <prefix>.csv and
// <prefix>.pdf, each atomically. creation_time_utc: the PDF's date (seconds since the epoch).
Status WriteSpcOutputs(const std::string& prefix, const SpcSummary& summary, const std::vector<SeriesPoint>& points,
                       const SpcChartInfo& info, long long creation_time_utc);

}  // namespace cadinspect
