#include "cad/cad_read_child.h"

#include <OSD.hxx>
#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <mutex>
#include <vector>

#include "cad/model_cache.h"
#include "common/byte_codec.h"
#include "common/logging.h"
#include "common/stopwatch.h"

extern char** environ;

namespace cadinspect {
namespace {

namespace fs = std::filesystem;

// Records on the pipe: a type byte, a uint64 payload length, the payload.
constexpr char kProgressRecord = 'p';  // double fraction, text stage
constexpr char kAnswerRecord = 'r';    // see WriteAnswer
constexpr int kChildFd = 3;            // the pipe's write end in the child

bool WriteAll(int fd, const char* data, size_t size) {
  while (size > 0) {
    const ssize_t n = ::write(fd, data, size);
    if (n < 0) {
      if (errno == EINTR) continue;
      return false;
    }
    data += n;
    size -= static_cast<size_t>(n);
  }
  return true;
}

bool WriteRecord(int fd, char type, const std::string& payload) {
  ByteWriter head;
  head.Put(type);
  head.Put<uint64_t>(payload.size());
  return WriteAll(fd, head.bytes().data(), head.bytes().size()) && WriteAll(fd, payload.data(), payload.size());
}

// The child's progress: every update goes to the parent.
class PipeProgress : public Progress {
 public:
  explicit PipeProgress(int fd) : fd_(fd) {}
  void Update(const std::string& stage, double fraction) override {
    ByteWriter w;
    w.Put(fraction);
    w.PutText(stage);
    WriteRecord(fd_, kProgressRecord, w.bytes());
  }

 private:
  int fd_;
};

// The answer: status, timings, then the model (a usable one) or the failed read's summary.
std::string EncodeAnswer(const Status& status, const CadModel& model, const CadReadSummary& s) {
  ByteWriter w;
  w.Put<int32_t>(static_cast<int32_t>(status.code()));
  w.PutText(status.message());
  for (double seconds : {s.read_seconds, s.tessellate_seconds, s.convert_seconds}) w.Put(seconds);
  const bool usable = status.ok();
  w.Put<uint8_t>(usable);
  if (usable) {
    w.mutable_bytes() += EncodeCadModel(model, s);
    return std::move(w.mutable_bytes());
  }
  w.Put<int32_t>(static_cast<int32_t>(s.termination));
  w.PutText(s.message);
  w.PutText(s.format);
  w.Put<int32_t>(s.num_faces);
  w.Put<int32_t>(s.unsupported_faces);
  w.Put<uint64_t>(s.warnings.size());
  for (const std::string& text : s.warnings) w.PutText(text);
  return std::move(w.mutable_bytes());
}

bool DecodeAnswer(std::string_view bytes, Status* status, CadModel* model, CadReadSummary* s, std::string* why) {
  ByteReader r(bytes);
  const auto code = r.Get<int32_t>();
  std::string message = r.GetText();
  const double read = r.Get<double>(), tessellate = r.Get<double>(), convert = r.Get<double>();
  const bool usable = r.Get<uint8_t>() != 0;
  if (!r.ok() || code < 0 || code > static_cast<int32_t>(StatusCode::kCancelled)) {
    *why = "a malformed answer";
    return false;
  }
  if (usable) {
    if (!DecodeCadModel(r.rest(), model, s, why)) return false;
  } else {
    const auto termination = r.Get<int32_t>();
    s->termination = termination >= 0 && termination <= static_cast<int32_t>(CadReadTermination::kCancelled)
                         ? static_cast<CadReadTermination>(termination)
                         : CadReadTermination::kFailed;
    s->message = r.GetText();
    s->format = r.GetText();
    s->num_faces = r.Get<int32_t>();
    s->unsupported_faces = r.Get<int32_t>();
    const auto warnings = r.Get<uint64_t>();
    for (uint64_t k = 0; k < warnings && r.ok(); ++k) s->warnings.push_back(r.GetText());
    if (!r.ok() || !r.at_end()) {
      *why = "a malformed answer";
      return false;
    }
  }
  s->read_seconds = read;
  s->tessellate_seconds = tessellate;
  s->convert_seconds = convert;
  *status = Status(static_cast<StatusCode>(code), std::move(message));
  return true;
}

// Exact text of a double for the child's arguments (shortest round trip).
std::string DoubleText(double v) {
  char buf[64];
  return std::string(buf, std::to_chars(buf, buf + sizeof(buf), v).ptr);
}

// OpenCASCADE's handlers for the fault signals while it reads in this process: an access
// violation on the reading thread then becomes a Standard_Failure (OCC_CATCH_SIGNALS in
// occt_reader.cpp). Interrupt and hang-up keep the program's own handlers.
class ScopedOcctSignals {
 public:
  ScopedOcctSignals() {
    for (size_t k = 0; k < kSignals.size(); ++k) sigaction(kSignals[k], nullptr, &saved_[k]);
    OSD::SetSignal(OSD_SignalMode_Set, /*theFloatingSignal=*/false);
    for (size_t k = 0; k < kSignals.size(); ++k) {
      if (kSignals[k] == SIGINT || kSignals[k] == SIGHUP || kSignals[k] == SIGQUIT) sigaction(kSignals[k], &saved_[k], nullptr);
    }
  }
  ~ScopedOcctSignals() {
    for (size_t k = 0; k < kSignals.size(); ++k) sigaction(kSignals[k], &saved_[k], nullptr);
  }

 private:
  static constexpr std::array<int, 7> kSignals = {SIGFPE, SIGHUP, SIGINT, SIGQUIT, SIGILL, SIGBUS, SIGSEGV};
  std::array<struct sigaction, 7> saved_{};
};

std::string SignalText(int signal) {
  const char* name = strsignal(signal);
  return "signal " + std::to_string(signal) + (name ? std::string(", ") + name : std::string());
}

Status Refuse(CadReadSummary* s, Status status) {
  s->termination = status.code() == StatusCode::kCancelled ? CadReadTermination::kCancelled : CadReadTermination::kFailed;
  s->message = status.message();
  return status;
}

// Runs the helper on path and collects its answer.
Status ReadInChild(const std::string& helper, const std::string& path, OcctFormat format, const CadReadOptions& options,
                   CadModel* model, CadReadSummary* s, Progress& progress) {
  const char* kind = format == OcctFormat::kIges ? "IGES" : "STEP";
  std::error_code ec;
  const uintmax_t bytes = fs::file_size(path, ec);
  const double limit_s = CadReadTimeLimitSeconds(options.isolation, ec ? 0 : bytes);
  int fds[2];
  if (::pipe2(fds, O_CLOEXEC) != 0) return Status::Internal(path + ": cannot create a pipe: " + std::strerror(errno));
  // The write end above the standard descriptors, so that dup2 onto kChildFd clears close-on-exec.
  const int write_fd = ::fcntl(fds[1], F_DUPFD_CLOEXEC, 10);
  ::close(fds[1]);
  const int read_fd = fds[0];
  std::vector<std::string> words = {helper, "--fd", std::to_string(kChildFd),
                                    "--format", format == OcctFormat::kIges ? "iges" : "step",
                                    "--chord", DoubleText(options.chord_tolerance_mm),
                                    "--angle", DoubleText(options.angular_tolerance_deg),
                                    "--log", ToString(GetLogLevel()),
                                    "--parent", std::to_string(::getpid()),
                                    "--time-limit", DoubleText(limit_s),
                                    path};
  std::vector<char*> argv;
  for (std::string& w : words) argv.push_back(w.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, write_fd, kChildFd);
  posix_spawn_file_actions_adddup2(&actions, STDERR_FILENO, STDOUT_FILENO);  // the parent's stdout stays ours
  pid_t pid = -1;
  const int spawned = write_fd < 0 ? errno : posix_spawn(&pid, helper.c_str(), &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (write_fd >= 0) ::close(write_fd);
  if (spawned != 0) {
    ::close(read_fd);
    return Status::Internal(path + ": cannot start the CAD reader " + helper + ": " + std::strerror(spawned));
  }

  const SteadyTime start = SteadyNow();
  std::string buffer, answer;
  bool have_answer = false, timed_out = false, cancelled = false, broken = false;
  char chunk[1 << 16];
  while (true) {
    if (progress.IsCancelled()) {
      cancelled = true;
      break;
    }
    const double elapsed = SecondsSince(start);
    if (limit_s > 0.0 && elapsed > limit_s) {
      timed_out = true;
      break;
    }
    pollfd p{read_fd, POLLIN, 0};
    const int ready = ::poll(&p, 1, 50);  // short ticks: cancellation and the limit are checked between them
    if (ready < 0 && errno != EINTR) {
      broken = true;
      break;
    }
    if (ready <= 0) continue;
    const ssize_t n = ::read(read_fd, chunk, sizeof(chunk));
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) broken = true;
    if (n <= 0) break;  // end of file: the child is done (or dead)
    buffer.append(chunk, static_cast<size_t>(n));
    // Complete records at the front of the buffer.
    size_t used = 0;
    while (buffer.size() - used >= 9) {
      ByteReader head(std::string_view(buffer).substr(used, 9));
      const char type = head.Get<char>();
      const auto length = head.Get<uint64_t>();
      if (buffer.size() - used - 9 < length) break;
      const std::string_view payload = std::string_view(buffer).substr(used + 9, length);
      if (type == kProgressRecord) {
        ByteReader r(payload);
        const double fraction = r.Get<double>();
        const std::string stage = r.GetText();
        if (r.ok()) progress.Update(stage, fraction);
      } else if (type == kAnswerRecord) {
        answer.assign(payload);
        have_answer = true;
      }
      used += 9 + length;
    }
    buffer.erase(0, used);
  }
  if (timed_out || cancelled || broken) ::kill(pid, SIGKILL);
  ::close(read_fd);
  int wait_status = 0;
  pid_t waited;
  do {
    waited = ::waitpid(pid, &wait_status, 0);
  } while (waited < 0 && errno == EINTR);

  if (cancelled) return Refuse(s, Status::Cancelled(path + ": cancelled"));
  char limit_text[32];
  std::snprintf(limit_text, sizeof(limit_text), "%.0f", limit_s);
  if (timed_out) {
    return Refuse(s, Status::InvalidInput(
                         path + ": reading the " + kind + " file did not finish within its time limit of " + limit_text +
                         " s (" + DoubleText(options.isolation.base_seconds) + " s + " +
                         DoubleText(options.isolation.seconds_per_mb) +
                         " s per MiB; CADINSPECT_CAD_TIME_LIMIT=SECONDS changes it) and was stopped: OpenCASCADE "
                         "may be stuck on a malformed entity"));
  }
  if (have_answer) {
    Status status;
    std::string why;
    if (DecodeAnswer(answer, &status, model, s, &why)) {
      if (status.ok()) model->path = path;
      return status;
    }
    return Refuse(s, Status::Internal(path + ": the CAD reader " + helper + " sent " + why));
  }
  std::string how = "ended without an answer";
  if (waited == pid && WIFSIGNALED(wait_status)) how = "crashed (" + SignalText(WTERMSIG(wait_status)) + ")";
  else if (waited == pid && WIFEXITED(wait_status)) how = "ended with exit code " + std::to_string(WEXITSTATUS(wait_status)) + " without an answer";
  return Refuse(s, Status::InvalidInput(path + ": OpenCASCADE " + how + " reading the " + kind +
                                        " file: the file is malformed or corrupt (nothing was read)"));
}

}  // namespace

double CadReadTimeLimitSeconds(const CadReadIsolationOptions& isolation, uintmax_t file_bytes) {
  if (const char* env = std::getenv("CADINSPECT_CAD_TIME_LIMIT"); env && *env) {
    char* end = nullptr;
    const double v = std::strtod(env, &end);
    if (end && *end == '\0' && std::isfinite(v) && v >= 0.0) return v;
    CI_LOG(kWarning) << "CADINSPECT_CAD_TIME_LIMIT='" << env << "' is not a number of seconds >= 0: ignored";
  }
  return isolation.base_seconds + isolation.seconds_per_mb * static_cast<double>(file_bytes) / (1 << 20);
}

std::string CadReadHelperPath(const CadReadIsolationOptions& isolation) {
  std::string path = isolation.helper_path;
  if (path.empty()) {
    if (const char* env = std::getenv("CADINSPECT_CAD_READER"); env && *env) path = env;
  }
  if (path.empty()) {
    std::error_code ec;
    const fs::path self = fs::read_symlink("/proc/self/exe", ec);
    if (!ec) path = (self.parent_path() / "cadinspect-read-cad").string();
  }
  return !path.empty() && ::access(path.c_str(), X_OK) == 0 ? path : std::string();
}

Status ReadOcctFileIsolated(const std::string& path, OcctFormat format, const CadReadOptions& options,
                            CadModel* model, CadReadSummary* summary, Progress* progress) {
  CadReadSummary local;
  CadReadSummary& s = summary ? *summary : local;
  Progress& p = progress ? *progress : NullProgress();
  if (options.isolation.child_process) {
    const std::string helper = CadReadHelperPath(options.isolation);
    if (!helper.empty()) {
      s = CadReadSummary{};
      *model = CadModel{};
      s.format = format == OcctFormat::kIges ? "iges" : "step";
      std::error_code ec;
      if (!fs::is_regular_file(path, ec)) return Refuse(&s, Status::InvalidInput(path + ": no such file"));
      return ReadInChild(helper, path, format, options, model, &s, p);
    }
    static std::once_flag warned;
    std::call_once(warned, [] {
      CI_LOG(kWarning) << "the CAD reader executable cadinspect-read-cad was not found (set CADINSPECT_CAD_READER): "
                          "IGES/STEP files are read in this process, where a crash of OpenCASCADE ends the program";
    });
  }
  ScopedOcctSignals signals;
  return ReadOcctFile(path, format, options, model, &s, &p);
}

int RunCadReadChild(int argc, char** argv) {
  int fd = -1;
  long parent = 0;
  double time_limit_s = 0.0;
  OcctFormat format = OcctFormat::kIges;
  CadReadOptions options;
  options.isolation.child_process = false;
  std::string path;
  bool ok = true;
  auto number = [&ok](const char* text) {
    char* end = nullptr;
    const double v = std::strtod(text, &end);
    ok = ok && end && *end == '\0' && std::isfinite(v);
    return v;
  };
  for (int i = 1; i < argc && ok; ++i) {
    const std::string key = argv[i];
    if (key.empty() || key[0] != '-') {
      ok = path.empty() && i + 1 == argc;
      path = key;
      continue;
    }
    if (i + 1 >= argc) {
      ok = false;
      break;
    }
    const char* value = argv[++i];
    if (key == "--fd") fd = static_cast<int>(number(value));
    else if (key == "--parent") parent = static_cast<long>(number(value));
    else if (key == "--time-limit") time_limit_s = number(value);
    else if (key == "--chord") options.chord_tolerance_mm = number(value);
    else if (key == "--angle") options.angular_tolerance_deg = number(value);
    else if (key == "--format" && (std::string(value) == "iges" || std::string(value) == "step"))
      format = std::string(value) == "iges" ? OcctFormat::kIges : OcctFormat::kStep;
    else if (LogLevel level; key == "--log" && FromString(value, &level)) SetLogLevel(level);
    else ok = false;
  }
  if (!ok || fd < 0 || path.empty()) {
    std::fprintf(stderr, "cadinspect-read-cad: reads one IGES/STEP file for cadinspect (cad/cad_read_child.h); "
                         "not meant to be run by hand\n");
    return 2;
  }
  // Never outlive the reader that waits for the answer, nor hang past its limit.
  ::prctl(PR_SET_PDEATHSIG, SIGKILL);
  if (parent > 0 && ::getppid() != parent) std::_Exit(1);
  if (time_limit_s > 0.0) ::alarm(static_cast<unsigned>(std::min(time_limit_s + 10.0, 1e9)));
  OSD::SetSignal(OSD_SignalMode_Set, /*theFloatingSignal=*/false);
  ::signal(SIGINT, SIG_DFL);  // Ctrl-C on the terminal ends the child with its parent
  PipeProgress progress(fd);
  CadModel model;
  CadReadSummary summary;
  const Status status = ReadOcctFile(path, format, options, &model, &summary, &progress);
  WriteRecord(fd, kAnswerRecord, EncodeAnswer(status, model, summary));
  // No static destructors: after a fault OpenCASCADE's global state is not to be trusted.
  std::_Exit(0);
}

}  // namespace cadinspect
