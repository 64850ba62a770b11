#include "common/logging.h"

#include <atomic>
#include <cstdio>
#include <mutex>

namespace cadinspect {
namespace {
std::atomic<LogLevel> g_level{LogLevel::kInfo};
std::mutex g_mutex;
}  // namespace

const char* ToString(LogLevel level) {
  switch (level) {
    case LogLevel::kDebug: return "debug";
    case LogLevel::kInfo: return "info";
    case LogLevel::kWarning: return "warning";
    case LogLevel::kError: return "error";
    case LogLevel::kOff: return "off";
  }
  return "info";
}

bool FromString(const std::string& text, LogLevel* level) {
  for (LogLevel l : {LogLevel::kDebug, LogLevel::kInfo, LogLevel::kWarning, LogLevel::kError,
                     LogLevel::kOff}) {
    if (text == ToString(l)) {
      *level = l;
      return true;
    }
  }
  return false;
}

void SetLogLevel(LogLevel level) { g_level = level; }
LogLevel GetLogLevel() { return g_level; }

void Log(LogLevel level, const std::string& message) {
  if (level < g_level || level == LogLevel::kOff) return;
  static const char kTag[] = {'D', 'I', 'W', 'E'};
  std::lock_guard<std::mutex> lock(g_mutex);
  std::fprintf(stderr, "[%c] %s\n", kTag[static_cast<int>(level)], message.c_str());
}

}  // namespace cadinspect
