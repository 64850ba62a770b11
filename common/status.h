#pragma once
// Status: the outcome of a reader or stage that can fail on bad input.

#include <string>
#include <utility>

namespace cadinspect {

// What went wrong; each code maps to one process exit code of the CLI (DESIGN.md).
enum class StatusCode {
  kOk,
  kInvalidArgument,  // bad option or usage (exit 2)
  kInvalidInput,     // unreadable, malformed or unusable input file or data (exit 3)
  kInternal,         // a bug or an unexpected library failure (exit 4)
  kCancelled,        // the user cancelled through the progress callback (exit 4)
};

const char* ToString(StatusCode code);

// A code plus a message that names the file and where in it ("scan.ply: byte 1024: ...").
class Status {
 public:
  Status() = default;
  Status(StatusCode code, std::string message) : code_(code), message_(std::move(message)) {}

  static Status Ok() { return {}; }
  static Status InvalidArgument(std::string m) { return {StatusCode::kInvalidArgument, std::move(m)}; }
  static Status InvalidInput(std::string m) { return {StatusCode::kInvalidInput, std::move(m)}; }
  static Status Internal(std::string m) { return {StatusCode::kInternal, std::move(m)}; }
  static Status Cancelled(std::string m) { return {StatusCode::kCancelled, std::move(m)}; }

  bool ok() const { return code_ == StatusCode::kOk; }
  StatusCode code() const { return code_; }
  const std::string& message() const { return message_; }
  // "invalid input: scan.ply: line 3: ..."
  std::string ToString() const;

 private:
  StatusCode code_ = StatusCode::kOk;
  std::string message_;
};

// Process exit code for a status: 0 ok, 2 usage, 3 input, 4 internal/cancelled.
int ExitCodeFor(const Status& status);

}  // namespace cadinspect
