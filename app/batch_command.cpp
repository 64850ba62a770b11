// `cadinspect batch MANIFEST` and `cadinspect batch --watch DIR`: many parts, one result
// folder each (OUT/<serial>/, the files of `cadinspect inspect`), every inspection stored in
// the history database (default OUT/history.sqlite; --db postgresql://... for a plant), a
// summary at the end. A part that cannot be inspected, or a bad manifest row, is reported with
// its line and the batch goes on. Exit code: the highest error code (2, 3, 4) when any part
// could not be inspected, else the worst verdict (FAIL 20 > INCONCLUSIVE 30 > REWORK 10 >
// PASS 0).
//
// --shard i/N runs the manifest rows whose 0-based position p has p mod N == i, so N
// processes (a Slurm job array, a Kubernetes Indexed Job: docs/deploy/) split one manifest
// with no coordination but the shared database.
//
// --watch DIR inspects scans as they appear in DIR (closed after writing, or renamed into it),
// and those already there, against one --cad and --tolerances; the serial is the file name
// without its extension. It stops after --max-parts parts, after --idle-exit seconds without a
// new scan, or on SIGINT / SIGTERM (after the current part).

#include <CLI/CLI.hpp>
#include <poll.h>
#include <sys/inotify.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <filesystem>
#include <iostream>
#include <set>

#include "app/batch_manifest.h"
#include "app/batch_runner.h"
#include "app/command_line.h"
#include "app/commands.h"
#include "history/history_store.h"

namespace cadinspect {
namespace {

namespace fs = std::filesystem;
constexpr const char* kName = "batch";

volatile std::sig_atomic_t g_stop = 0;
void OnStopSignal(int) { g_stop = 1; }

// "i/N" with 0 <= i < N.
bool ParseShard(const std::string& text, int* index, int* count) {
  const size_t slash = text.find('/');
  if (slash == std::string::npos) return false;
  try {
    size_t a = 0, b = 0;
    *index = std::stoi(text.substr(0, slash), &a);
    *count = std::stoi(text.substr(slash + 1), &b);
    return a == slash && b == text.size() - slash - 1 && *count >= 1 && *index >= 0 && *index < *count;
  } catch (const std::exception&) {
    return false;
  }
}

void Report(const PartOutcome& p, const std::string& manifest) {
  if (p.status.ok()) {
    std::printf("%-20s %-13s %s  %.2f s\n", p.serial.c_str(), ToString(p.verdict), p.out_dir.c_str(), p.seconds);
    std::fflush(stdout);
  } else {
    // A bad row's message names the manifest and line itself.
    PrintError(kName, p.serial.empty() ? p.status.message()
                                       : (p.line > 0 ? manifest + ": line " + std::to_string(p.line) + ": " : std::string()) +
                                             p.serial + ": " + p.status.message());
  }
}

bool IsScanFile(const fs::path& path) {
  std::string ext = path.extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  const std::string name = path.filename().string();
  // Writers' temporaries (ours are "<name>.tmp-<pid>") and hidden files are not scans yet.
  if (name.empty() || name[0] == '.' || name.find(".tmp") != std::string::npos) return false;
  return ext == ".ply" || ext == ".pcd" || ext == ".xyz" || ext == ".asc" || ext == ".csv";
}

// Watch mode: scans of dir as they appear.
std::vector<PartOutcome> RunWatch(const std::string& dir, const ManifestRow& base, int max_parts, double idle_exit_s,
                                  BatchRunner* runner, Status* error) {
  std::vector<PartOutcome> parts;
  const int fd = inotify_init1(IN_CLOEXEC);
  if (fd < 0 || inotify_add_watch(fd, dir.c_str(), IN_CLOSE_WRITE | IN_MOVED_TO) < 0) {
    if (fd >= 0) close(fd);
    *error = Status::InvalidInput(dir + ": cannot watch the directory");
    return parts;
  }
  std::set<std::string> seen;
  auto inspect = [&](const fs::path& path) {
    if (!IsScanFile(path) || !seen.insert(path.filename().string()).second) return;
    ManifestRow row = base;
    row.serial = path.stem().string();
    row.scan_path = path.string();
    parts.push_back(runner->Run(row));
    Report(parts.back(), dir);
  };
  // Scans already there first, in name order (the watch is set, so none is missed between).
  std::vector<fs::path> existing;
  for (const auto& entry : fs::directory_iterator(dir)) {
    if (entry.is_regular_file()) existing.push_back(entry.path());
  }
  std::sort(existing.begin(), existing.end());
  for (const fs::path& p : existing) {
    if (g_stop || (max_parts > 0 && static_cast<int>(parts.size()) >= max_parts)) break;
    inspect(p);
  }
  auto last = std::chrono::steady_clock::now();
  alignas(inotify_event) char buffer[16384];
  while (!g_stop && !(max_parts > 0 && static_cast<int>(parts.size()) >= max_parts)) {
    int timeout_ms = -1;
    if (idle_exit_s > 0) {
      const double left = idle_exit_s - std::chrono::duration<double>(std::chrono::steady_clock::now() - last).count();
      if (left <= 0) break;
      timeout_ms = static_cast<int>(left * 1000) + 1;
    }
    pollfd pfd{fd, POLLIN, 0};
    if (poll(&pfd, 1, timeout_ms) <= 0) continue;  // a timeout or a signal: the loop decides
    const ssize_t n = read(fd, buffer, sizeof(buffer));
    for (ssize_t off = 0; off < n;) {
      const auto* event = reinterpret_cast<const inotify_event*>(buffer + off);
      off += static_cast<ssize_t>(sizeof(inotify_event) + event->len);
      if (event->len == 0 || g_stop || (max_parts > 0 && static_cast<int>(parts.size()) >= max_parts)) continue;
      inspect(fs::path(dir) / event->name);
      last = std::chrono::steady_clock::now();
    }
  }
  close(fd);
  return parts;
}

}  // namespace

int RunBatchCommand(const std::vector<std::string>& args) {
  CLI::App app("Inspect many parts: a manifest (CSV or YAML rows serial, scan, cad, tolerances[, setup]) or the "
               "scans appearing in a folder (--watch); one result folder per part, every inspection stored in the "
               "history database. Exit code: the worst verdict, or the error code when a part could not be inspected",
               kName);
  std::string manifest, watch_dir, cad_path, tol_path, setup_path, out_dir, db_location, shard_text = "0/1";
  std::string reports = "pdf,csv,json";
  int max_parts = 0;
  double idle_exit_s = 0.0, chord_mm = 0.0;
  bool verbose = false;
  app.add_option("manifest", manifest, "manifest file: .csv, or .yaml/.yml");
  app.add_option("--watch", watch_dir, "inspect the scans that appear in this folder instead of a manifest");
  app.add_option("--cad", cad_path, "--watch: the CAD model of every scan");
  app.add_option("--tolerances", tol_path, "--watch: the tolerance specification of every scan");
  app.add_option("--setup", setup_path, "--watch: the scan setup file of every scan (units, aligned, seed)");
  app.add_option("--max-parts", max_parts, "--watch: stop after this many parts (0: no limit)");
  app.add_option("--idle-exit", idle_exit_s, "--watch: stop after this many seconds without a new scan (0: never)");
  app.add_option("--out", out_dir, "results folder: one sub-folder per serial (created when missing)")->required();
  app.add_option("--db", db_location, "history database: an SQLite file or postgresql://...; 'none' stores nothing "
                                      "(default: OUT/history.sqlite)");
  app.add_option("--shard", shard_text, "i/N: run the rows whose position p (from 0) has p mod N == i");
  app.add_option("--report", reports, "outputs per part: pdf,csv,json,qif (csv, json and qif are always written)");
  app.add_option("--chord-tolerance", chord_mm, "tessellation chord tolerance, mm (0: automatic)");
  app.add_flag("--verbose", verbose, "print each part's report summaries");
  int exit_code = 0;
  if (!ParseCommandLine(app, args, &exit_code)) return exit_code;

  BatchOptions options;
  options.out_dir = out_dir;
  options.chord_tolerance_mm = chord_mm;
  options.verbose = verbose;
  if (Status s = ParseReportList(reports, &options.outputs); !s.ok()) return FailCommand(kName, s);
  std::string error;
  if (!options.Check(&error)) return FailCommand(kName, Status::InvalidArgument(error));
  int shard = 0, shards = 1;
  if (!ParseShard(shard_text, &shard, &shards)) {
    return FailCommand(kName, Status::InvalidArgument("--shard " + shard_text + ": must be i/N with 0 <= i < N"));
  }
  if (manifest.empty() == watch_dir.empty()) {
    return FailCommand(kName, Status::InvalidArgument("give either a manifest or --watch DIR"));
  }
  if (!watch_dir.empty() && (cad_path.empty() || tol_path.empty())) {
    return FailCommand(kName, Status::InvalidArgument("--watch needs --cad and --tolerances"));
  }
  if (!watch_dir.empty() && !fs::is_directory(watch_dir)) {
    return FailCommand(kName, Status::InvalidInput("--watch " + watch_dir + ": not a directory"));
  }
  if (manifest.empty() && shards != 1) return FailCommand(kName, Status::InvalidArgument("--shard needs a manifest"));

  std::vector<ManifestRow> rows;
  std::vector<ManifestProblem> problems;
  if (!manifest.empty()) {
    if (Status s = ReadManifest(manifest, &rows, &problems); !s.ok()) return FailCommand(kName, s);
  }
  std::error_code ec;
  fs::create_directories(out_dir, ec);
  if (!fs::is_directory(out_dir)) return FailCommand(kName, Status::InvalidInput("--out " + out_dir + ": cannot create the folder"));
  if (db_location.empty()) db_location = (fs::path(out_dir) / "history.sqlite").string();
  std::unique_ptr<HistoryStore> store;
  if (db_location != "none") {
    if (Status s = HistoryStore::Open(db_location, {}, &store); !s.ok()) return FailCommand(kName, s);
  }

  std::signal(SIGINT, OnStopSignal);
  std::signal(SIGTERM, OnStopSignal);
  BatchRunner runner(options, store.get());
  std::vector<PartOutcome> parts;
  if (!watch_dir.empty()) {
    ManifestRow base;
    base.cad_path = cad_path;
    base.tolerance_path = tol_path;
    base.setup_path = setup_path;
    Status watch_error;
    parts = RunWatch(watch_dir, base, max_parts, idle_exit_s, &runner, &watch_error);
    if (!watch_error.ok()) return FailCommand(kName, watch_error);
  } else {
    // Rows and problems in manifest order, this shard's only.
    size_t r = 0, q = 0;
    while ((r < rows.size() || q < problems.size()) && !g_stop) {
      const bool take_row = q >= problems.size() || (r < rows.size() && rows[r].line < problems[q].line);
      const int index = take_row ? rows[r].index : problems[q].index;
      if (index % shards != shard) {
        take_row ? ++r : ++q;
        continue;
      }
      if (take_row) {
        parts.push_back(runner.Run(rows[r++]));
      } else {
        PartOutcome bad;
        bad.status = Status::InvalidInput(problems[q++].message);
        parts.push_back(bad);
      }
      Report(parts.back(), manifest);
    }
  }
  std::cout << BatchSummaryText(parts, manifest);
  if (store) std::cout << "history: " << store->location() << "\n";
  return BatchExitCode(parts);
}

}  // namespace cadinspect
