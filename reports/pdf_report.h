#pragma once
// The PDF conformance report of an inspection, written with libharu:
//  page 1  part / CAD file, scan file and point count, inspection date, software version,
//          tolerance spec, the verdict in large coloured type with its reasons, the
//          registration summary (inlier %, residual, pose uncertainty), faces needing
//          attention, and an iso colour-map view;
//  page 2  top and front colour-map views;
//  then    the face table (id, name, type, band, points, mean, sigma, min, max, % in band,
//          form error, verdict) and the part row;
//  then    one page per inspected face: close-up colour map on its worst point with
//          whiskers, histogram with the band limits, the statistics block of Fig. 7 of
//          "Visual system for fast and automated inspection of 3D parts" and the form-fit results.
// Page numbers "page i of n", an embedded DejaVu Sans font, A4 or Letter, bookmarks.
// Two runs on the same result give the same bytes except the info dictionary's CreationDate.

#include <cstdint>
#include <string>

#include "cad/mesh.h"
#include "inspect/inspection_result.h"
#include "reports/pdf_canvas.h"
#include "reports/report_images.h"

namespace cadinspect {

struct PdfReportOptions {
  // Paper size of every page.
  PaperSize paper = PaperSize::kA4;
  // TrueType fonts embedded in the PDF (Debian fonts-dejavu-core).
  std::string regular_font_path = PdfCanvasOptions().regular_font_path;
  std::string bold_font_path = PdfCanvasOptions().bold_font_path;
  // Creation date of the PDF info dictionary, UTC seconds since the epoch; < 0: now.
  int64_t creation_time_utc = -1;
  // Optional organisation line in every page header (e.g. the inspection lab), UTF-8.
  std::string organisation;
  // One page per inspected face after the table.
  bool face_sections = true;
  // Images (sizes, point budget, whiskers, colour steps, histogram bins).
  ReportImageOptions images;

  bool Check(std::string* error) const;
};

enum class PdfReportTermination {
  kNotRun,
  kWritten,         // the PDF is complete at its final path
  kInvalidOptions,  // options or fonts unusable: nothing written
  kFailed,          // rendering or writing failed: nothing left at the final path
};
const char* ToString(PdfReportTermination termination);  // "not_run", "written", ...
bool FromString(const std::string& text, PdfReportTermination* termination);

struct PdfReportSummary {
  PdfReportTermination termination = PdfReportTermination::kNotRun;
  std::string message;
  std::string path;
  int pages = 0;
  int face_sections = 0;
  size_t points = 0;               // points in the result
  size_t overview_points_drawn = 0;  // in the iso view (after subsampling and hiding)
  double render_seconds = 0.0;     // images
  double pdf_seconds = 0.0;        // layout and writing
  double total_seconds = 0.0;
  bool ok() const { return termination == PdfReportTermination::kWritten; }
  std::string BriefReport() const;
  std::string FullReport() const;
};

// Writes the report of result to path (atomically). cad_mesh: the CAD tessellation with face
// ids in the CAD frame, or null (points only). When images is not null it receives the
// rendered images (for WriteReportImages) so they are not rendered twice.
PdfReportSummary WritePdfReport(const InspectionResult& result, const Mesh* cad_mesh, const PdfReportOptions& options,
                                const std::string& path, ReportImages* images = nullptr);

}  // namespace cadinspect
