#pragma once
// A thin drawing surface over libharu for the PDF reports: pages of one paper size, an
// embedded TrueType font (regular + bold, UTF-8 text), lines, rectangles, RGB images, page
// bookmarks, and an atomic, deterministic save. libharu stays inside pdf_canvas.cpp.
// Coordinates are PDF points (1/72 in) measured from the TOP-LEFT corner of the page, y down.

#include <ctime>
#include <memory>
#include <string>
#include <vector>

#include "common/status.h"
#include "reports/colour_scale.h"
#include "reports/render.h"

namespace cadinspect {

enum class PaperSize { kA4, kLetter };
const char* ToString(PaperSize paper);  // "a4", "letter"
bool FromString(const std::string& text, PaperSize* paper);

enum class PdfFont { kRegular, kBold };

struct PdfCanvasOptions {
  PaperSize paper = PaperSize::kA4;
  // TrueType files embedded in the document (Debian fonts-dejavu-core).
  std::string regular_font_path = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";
  std::string bold_font_path = "/usr/share/fonts/truetype/dejavu/DejaVuSans-Bold.ttf";
  // Document information dictionary (UTF-8).
  std::string title;
  std::string subject;
  std::string creator;
  // The only field that may differ between two runs on the same input: the creation date
  // written to the info dictionary (UTC, seconds since the epoch).
  std::time_t creation_time_utc = 0;
};

class PdfCanvas {
 public:
  // Creates a document and loads the fonts; InvalidInput naming the font file when one is
  // missing or unreadable.
  static Status Create(const PdfCanvasOptions& options, std::unique_ptr<PdfCanvas>* canvas);
  ~PdfCanvas();
  PdfCanvas(const PdfCanvas&) = delete;
  PdfCanvas& operator=(const PdfCanvas&) = delete;

  // Appends a page and makes it current; returns its 0-based index.
  int AddPage();
  // Makes an existing page current (to add page numbers at the end).
  void SelectPage(int index);
  int page_count() const;
  double page_width() const;   // pt
  double page_height() const;  // pt
  // A bookmark (outline entry) to the top of the current page.
  void AddBookmark(const std::string& title_utf8);

  // Text whose baseline is at (x, y).
  void Text(double x, double y, const std::string& utf8, PdfFont font, double size_pt, Rgb colour = {20, 20, 20});
  // Same, right-aligned at x / centred on x.
  void TextRight(double x, double y, const std::string& utf8, PdfFont font, double size_pt, Rgb colour = {20, 20, 20});
  void TextCentred(double x, double y, const std::string& utf8, PdfFont font, double size_pt,
                   Rgb colour = {20, 20, 20});
  double TextWidth(const std::string& utf8, PdfFont font, double size_pt) const;
  // utf8 shortened with "…" until it fits in max_width_pt.
  std::string Fit(const std::string& utf8, PdfFont font, double size_pt, double max_width_pt) const;
  // Word-wrapped text from the baseline of its first line at (x, y); returns the y of the
  // baseline after the last line.
  double Paragraph(double x, double y, double width_pt, const std::string& utf8, PdfFont font, double size_pt,
                   double leading_pt, Rgb colour = {20, 20, 20});
  // Lines Paragraph would use, without drawing.
  int ParagraphLines(double width_pt, const std::string& utf8, PdfFont font, double size_pt) const;

  void FillRect(double x, double y, double w, double h, Rgb colour);
  void StrokeRect(double x, double y, double w, double h, double line_width_pt, Rgb colour);
  void Line(double x0, double y0, double x1, double y1, double line_width_pt, Rgb colour, bool dashed = false);
  // Draws image into the rectangle (x, y, w, h), pixels scaled to fit it exactly.
  void Image(const RgbImage& image, double x, double y, double w, double h);

  // Writes the document to path atomically; any libharu error recorded while drawing is
  // returned here (Internal, with libharu's error code).
  Status Save(const std::string& path);

 private:
  // Word-wraps utf8 into lines of at most width_pt.
  std::vector<std::string> WrapLines(double width_pt, const std::string& utf8, PdfFont font, double size_pt) const;
  struct Impl;
  explicit PdfCanvas(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace cadinspect
