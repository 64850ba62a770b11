#pragma once
// Levelled logging to stderr. Library code never writes to stdout.

#include <sstream>
#include <string>

namespace cadinspect {

enum class LogLevel { kDebug, kInfo, kWarning, kError, kOff };

const char* ToString(LogLevel level);
bool FromString(const std::string& text, LogLevel* level);

// Messages below this level are dropped (default kInfo; thread-safe).
void SetLogLevel(LogLevel level);
LogLevel GetLogLevel();
// Writes one line "[I] message" to stderr when level passes the threshold.
void Log(LogLevel level, const std::string& message);

namespace internal {
// Collects a streamed message and logs it at destruction.
class LogLine {
 public:
  explicit LogLine(LogLevel level) : level_(level) {}
  ~LogLine() { Log(level_, stream_.str()); }
  std::ostringstream& stream() { return stream_; }

 private:
  LogLevel level_;
  std::ostringstream stream_;
};
}  // namespace internal

}  // namespace cadinspect

// Usage: CI_LOG(kInfo) << "registered " << n << " points";
#define CI_LOG(level)                                                           \
  if (::cadinspect::LogLevel::level < ::cadinspect::GetLogLevel()) {            \
  } else                                                                        \
    ::cadinspect::internal::LogLine(::cadinspect::LogLevel::level).stream()
