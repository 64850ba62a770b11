#include "common/progress.h"

#include <unistd.h>

#include <algorithm>

namespace cadinspect {

Progress& NullProgress() {
  static Progress progress;
  return progress;
}

TerminalProgress::TerminalProgress(std::FILE* stream)
    : stream_(stream), tty_(isatty(fileno(stream)) != 0) {}

TerminalProgress::~TerminalProgress() {
  if (tty_ && !stage_.empty()) std::fputc('\n', stream_);
}

void TerminalProgress::Update(const std::string& stage, double fraction) {
  const int percent = static_cast<int>(std::clamp(fraction, 0.0, 1.0) * 100.0);
  const bool new_stage = stage != stage_;
  if (tty_) {
    const auto now = std::chrono::steady_clock::now();
    if (!new_stage && percent == last_percent_) return;
    if (!new_stage && percent < 100 && now - last_draw_ < std::chrono::milliseconds(100)) return;
    last_draw_ = now;
    if (new_stage && !stage_.empty()) std::fputc('\n', stream_);
    constexpr int kWidth = 30;
    const int filled = percent * kWidth / 100;
    std::fprintf(stream_, "\r%-14s [%s%s] %3d%%", stage.c_str(), std::string(filled, '#').c_str(),
                 std::string(kWidth - filled, ' ').c_str(), percent);
    std::fflush(stream_);
  } else {
    if (!new_stage && percent / 25 == last_percent_ / 25) return;
    std::fprintf(stream_, "%s: %d%%\n", stage.c_str(), percent);
  }
  stage_ = stage;
  last_percent_ = percent;
}

}  // namespace cadinspect
