#pragma once
// Progress reporting and cancellation for long stages.

#include <atomic>
#include <chrono>
#include <cstdio>
#include <string>

namespace cadinspect {

// What a long stage is handed: it reports fractions and polls for cancellation.
// The default implementation does nothing and never cancels.
class Progress {
 public:
  virtual ~Progress() = default;
  // fraction in [0, 1] of the current stage; stage is a short label ("registration").
  virtual void Update(const std::string& stage, double fraction) {}
  // True when the user asked to stop; a stage then ends with Termination::kCancelled.
  virtual bool IsCancelled() const { return cancelled_; }
  void Cancel() { cancelled_ = true; }

 private:
  std::atomic<bool> cancelled_{false};
};

// A Progress that never reports; use where the caller passes nullptr.
Progress& NullProgress();

// Renders progress on a stream (stderr): a redrawn bar on a TTY, otherwise a plain line
// each time a stage advances by at least 25 % or a stage starts.
class TerminalProgress : public Progress {
 public:
  explicit TerminalProgress(std::FILE* stream = stderr);
  ~TerminalProgress() override;
  void Update(const std::string& stage, double fraction) override;

 private:
  std::FILE* stream_;
  bool tty_;
  std::string stage_;
  int last_percent_ = -1;
  std::chrono::steady_clock::time_point last_draw_;
};

}  // namespace cadinspect
