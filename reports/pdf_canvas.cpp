#include "reports/pdf_canvas.h"

#include <hpdf.h>

#include <cstdio>
#include <filesystem>
#include <vector>

#include "common/atomic_file.h"

namespace cadinspect {

struct PdfCanvas::Impl {
  HPDF_Doc doc = nullptr;
  HPDF_Font regular = nullptr;
  HPDF_Font bold = nullptr;
  HPDF_Encoder utf8 = nullptr;
  PdfCanvasOptions options;
  std::vector<HPDF_Page> pages;
  HPDF_Page page = nullptr;
  // First libharu error seen (0 = none); drawing continues, Save() reports it.
  HPDF_STATUS error = 0;
  HPDF_STATUS error_detail = 0;

  HPDF_Font FontOf(PdfFont f) const { return f == PdfFont::kBold ? bold : regular; }
  double Y(double y_from_top) const { return HPDF_Page_GetHeight(page) - y_from_top; }
  void Fill(Rgb c) { HPDF_Page_SetRGBFill(page, c.r / 255.0f, c.g / 255.0f, c.b / 255.0f); }
  void Stroke(Rgb c) { HPDF_Page_SetRGBStroke(page, c.r / 255.0f, c.g / 255.0f, c.b / 255.0f); }
};

namespace {

std::string HexCode(HPDF_STATUS s) {
  char buf[16];
  std::snprintf(buf, sizeof(buf), "0x%04X", static_cast<unsigned>(s));
  return buf;
}

// Length of the UTF-8 sequence starting with byte c.
size_t Utf8Length(unsigned char c) {
  if (c < 0x80) return 1;
  if ((c >> 5) == 0x6) return 2;
  if ((c >> 4) == 0xE) return 3;
  if ((c >> 3) == 0x1E) return 4;
  return 1;
}

}  // namespace

const char* ToString(PaperSize paper) { return paper == PaperSize::kLetter ? "letter" : "a4"; }

bool FromString(const std::string& text, PaperSize* paper) {
  if (text == "a4" || text == "A4") {
    *paper = PaperSize::kA4;
  } else if (text == "letter" || text == "Letter") {
    *paper = PaperSize::kLetter;
  } else {
    return false;
  }
  return true;
}

PdfCanvas::PdfCanvas(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}

PdfCanvas::~PdfCanvas() {
  if (impl_ && impl_->doc) HPDF_Free(impl_->doc);
}

Status PdfCanvas::Create(const PdfCanvasOptions& options, std::unique_ptr<PdfCanvas>* canvas) {
  for (const std::string& font : {options.regular_font_path, options.bold_font_path}) {
    std::error_code ec;
    if (!std::filesystem::is_regular_file(font, ec))
      return Status::InvalidInput(font + ": font file not found (Debian package fonts-dejavu-core)");
  }
  auto impl = std::make_unique<Impl>();
  impl->options = options;
  // Records the first libharu error; a captureless lambda here may name the private Impl.
  auto on_error = [](HPDF_STATUS error, HPDF_STATUS detail, void* user) {
    auto* state = static_cast<Impl*>(user);
    if (state->error == 0) {
      state->error = error;
      state->error_detail = detail;
    }
  };
  impl->doc = HPDF_New(on_error, impl.get());
  if (!impl->doc) return Status::Internal("libharu: HPDF_New failed");
  HPDF_SetCompressionMode(impl->doc, HPDF_COMP_ALL);
  HPDF_UseUTFEncodings(impl->doc);
  HPDF_SetCurrentEncoder(impl->doc, "UTF-8");
  const char* regular = HPDF_LoadTTFontFromFile(impl->doc, options.regular_font_path.c_str(), HPDF_TRUE);
  const char* bold = HPDF_LoadTTFontFromFile(impl->doc, options.bold_font_path.c_str(), HPDF_TRUE);
  if (!regular || !bold || impl->error != 0)
    return Status::InvalidInput(options.regular_font_path + " / " + options.bold_font_path +
                                ": libharu could not load the TrueType font (error " + HexCode(impl->error) + ")");
  impl->regular = HPDF_GetFont(impl->doc, regular, "UTF-8");
  impl->bold = HPDF_GetFont(impl->doc, bold, "UTF-8");
  impl->utf8 = HPDF_GetEncoder(impl->doc, "UTF-8");
  if (!options.title.empty()) HPDF_SetInfoAttr(impl->doc, HPDF_INFO_TITLE, options.title.c_str());
  if (!options.subject.empty()) HPDF_SetInfoAttr(impl->doc, HPDF_INFO_SUBJECT, options.subject.c_str());
  if (!options.creator.empty()) HPDF_SetInfoAttr(impl->doc, HPDF_INFO_CREATOR, options.creator.c_str());
  std::tm tm{};
  gmtime_r(&options.creation_time_utc, &tm);
  HPDF_Date date{tm.tm_year + 1900, tm.tm_mon + 1, tm.tm_mday, tm.tm_hour, tm.tm_min, tm.tm_sec, 'Z', 0, 0};
  HPDF_SetInfoDateAttr(impl->doc, HPDF_INFO_CREATION_DATE, date);
  HPDF_SetPageMode(impl->doc, HPDF_PAGE_MODE_USE_OUTLINE);
  if (impl->error != 0) return Status::Internal("libharu: document setup failed (error " + HexCode(impl->error) + ")");
  canvas->reset(new PdfCanvas(std::move(impl)));
  return Status::Ok();
}

int PdfCanvas::AddPage() {
  Impl& m = *impl_;
  m.page = HPDF_AddPage(m.doc);
  HPDF_Page_SetSize(m.page, m.options.paper == PaperSize::kLetter ? HPDF_PAGE_SIZE_LETTER : HPDF_PAGE_SIZE_A4,
                    HPDF_PAGE_PORTRAIT);
  m.pages.push_back(m.page);
  return static_cast<int>(m.pages.size()) - 1;
}

void PdfCanvas::SelectPage(int index) { impl_->page = impl_->pages.at(static_cast<size_t>(index)); }
int PdfCanvas::page_count() const { return static_cast<int>(impl_->pages.size()); }
double PdfCanvas::page_width() const { return impl_->options.paper == PaperSize::kLetter ? 612.0 : 595.276; }
double PdfCanvas::page_height() const { return impl_->options.paper == PaperSize::kLetter ? 792.0 : 841.89; }

void PdfCanvas::AddBookmark(const std::string& title) {
  Impl& m = *impl_;
  HPDF_Outline outline = HPDF_CreateOutline(m.doc, nullptr, title.c_str(), m.utf8);
  HPDF_Destination dest = HPDF_Page_CreateDestination(m.page);  // whole page ("/Fit")
  HPDF_Outline_SetDestination(outline, dest);
}

void PdfCanvas::Text(double x, double y, const std::string& s, PdfFont font, double size, Rgb colour) {
  if (s.empty()) return;
  Impl& m = *impl_;
  m.Fill(colour);
  HPDF_Page_BeginText(m.page);
  HPDF_Page_SetFontAndSize(m.page, m.FontOf(font), static_cast<HPDF_REAL>(size));
  HPDF_Page_TextOut(m.page, static_cast<HPDF_REAL>(x), static_cast<HPDF_REAL>(m.Y(y)), s.c_str());
  HPDF_Page_EndText(m.page);
}

void PdfCanvas::TextRight(double x, double y, const std::string& s, PdfFont font, double size, Rgb colour) {
  Text(x - TextWidth(s, font, size), y, s, font, size, colour);
}

void PdfCanvas::TextCentred(double x, double y, const std::string& s, PdfFont font, double size, Rgb colour) {
  Text(x - 0.5 * TextWidth(s, font, size), y, s, font, size, colour);
}

double PdfCanvas::TextWidth(const std::string& s, PdfFont font, double size) const {
  if (s.empty()) return 0.0;
  const HPDF_TextWidth w = HPDF_Font_TextWidth(impl_->FontOf(font), reinterpret_cast<const HPDF_BYTE*>(s.c_str()),
                                               static_cast<HPDF_UINT>(s.size()));
  return w.width * size / 1000.0;
}

std::string PdfCanvas::Fit(const std::string& s, PdfFont font, double size, double max_width) const {
  if (TextWidth(s, font, size) <= max_width) return s;
  std::vector<size_t> starts;  // code point starts
  for (size_t i = 0; i < s.size(); i += Utf8Length(static_cast<unsigned char>(s[i]))) starts.push_back(i);
  for (size_t n = starts.size(); n-- > 0;) {
    const std::string candidate = s.substr(0, starts[n]) + "…";
    if (TextWidth(candidate, font, size) <= max_width) return candidate;
  }
  return "…";
}

std::vector<std::string> PdfCanvas::WrapLines(double width, const std::string& s, PdfFont font, double size) const {
  std::vector<std::string> lines;
  std::string line;
  size_t i = 0;
  while (i <= s.size()) {
    const size_t space = s.find_first_of(" \n", i);
    const size_t end = space == std::string::npos ? s.size() : space;
    const std::string word = s.substr(i, end - i);
    const std::string candidate = line.empty() ? word : line + " " + word;
    if (!line.empty() && TextWidth(candidate, font, size) > width) {
      lines.push_back(line);
      line = Fit(word, font, size, width);
    } else {
      line = TextWidth(candidate, font, size) > width ? Fit(candidate, font, size, width) : candidate;
    }
    if (end < s.size() && s[end] == '\n') {
      lines.push_back(line);
      line.clear();
    }
    if (space == std::string::npos) break;
    i = end + 1;
  }
  if (!line.empty()) lines.push_back(line);
  return lines;
}

double PdfCanvas::Paragraph(double x, double y, double width, const std::string& s, PdfFont font, double size,
                            double leading, Rgb colour) {
  for (const std::string& line : WrapLines(width, s, font, size)) {
    Text(x, y, line, font, size, colour);
    y += leading;
  }
  return y;
}

int PdfCanvas::ParagraphLines(double width, const std::string& s, PdfFont font, double size) const {
  return static_cast<int>(WrapLines(width, s, font, size).size());
}

void PdfCanvas::FillRect(double x, double y, double w, double h, Rgb colour) {
  Impl& m = *impl_;
  m.Fill(colour);
  HPDF_Page_Rectangle(m.page, static_cast<HPDF_REAL>(x), static_cast<HPDF_REAL>(m.Y(y + h)),
                      static_cast<HPDF_REAL>(w), static_cast<HPDF_REAL>(h));
  HPDF_Page_Fill(m.page);
}

void PdfCanvas::StrokeRect(double x, double y, double w, double h, double line_width, Rgb colour) {
  Impl& m = *impl_;
  m.Stroke(colour);
  HPDF_Page_SetLineWidth(m.page, static_cast<HPDF_REAL>(line_width));
  HPDF_Page_Rectangle(m.page, static_cast<HPDF_REAL>(x), static_cast<HPDF_REAL>(m.Y(y + h)),
                      static_cast<HPDF_REAL>(w), static_cast<HPDF_REAL>(h));
  HPDF_Page_Stroke(m.page);
}

void PdfCanvas::Line(double x0, double y0, double x1, double y1, double line_width, Rgb colour, bool dashed) {
  Impl& m = *impl_;
  m.Stroke(colour);
  HPDF_Page_SetLineWidth(m.page, static_cast<HPDF_REAL>(line_width));
  if (dashed) {
    const HPDF_UINT16 pattern[2] = {3, 2};
    HPDF_Page_SetDash(m.page, pattern, 2, 0);
  }
  HPDF_Page_MoveTo(m.page, static_cast<HPDF_REAL>(x0), static_cast<HPDF_REAL>(m.Y(y0)));
  HPDF_Page_LineTo(m.page, static_cast<HPDF_REAL>(x1), static_cast<HPDF_REAL>(m.Y(y1)));
  HPDF_Page_Stroke(m.page);
  if (dashed) HPDF_Page_SetDash(m.page, nullptr, 0, 0);
}

void PdfCanvas::Image(const RgbImage& image, double x, double y, double w, double h) {
  if (image.empty()) return;
  Impl& m = *impl_;
  HPDF_Image img = HPDF_LoadRawImageFromMem(m.doc, image.pixels.data(), static_cast<HPDF_UINT>(image.width),
                                            static_cast<HPDF_UINT>(image.height), HPDF_CS_DEVICE_RGB, 8);
  if (!img) return;  // the error handler recorded why
  HPDF_Page_DrawImage(m.page, img, static_cast<HPDF_REAL>(x), static_cast<HPDF_REAL>(m.Y(y + h)),
                      static_cast<HPDF_REAL>(w), static_cast<HPDF_REAL>(h));
}

Status PdfCanvas::Save(const std::string& path) {
  Impl& m = *impl_;
  if (m.error != 0)
    return Status::Internal("libharu error " + HexCode(m.error) + " (detail " + std::to_string(m.error_detail) +
                            ") while drawing " + path);
  const std::string temp = TemporaryNameFor(path);
  if (HPDF_SaveToFile(m.doc, temp.c_str()) != HPDF_OK || m.error != 0) {
    std::error_code ec;
    std::filesystem::remove(temp, ec);
    return Status::InvalidInput(path + ": could not write the PDF (libharu error " + HexCode(m.error) + ")");
  }
  return CommitTemporary(temp, path);
}

}  // namespace cadinspect
