#pragma once
// Reading IGES/STEP files in a child process, so that a crash of OpenCASCADE on a malformed file
// (an access violation deep in its parser leaves its state undefined) or a hang (its edge
// mesher looping on a corrupt curve, which no signal reports) ends in a refusal naming the
// file, never in the death or the freeze of the calling program (the CLI, the viewer).
//
// The child is the small executable cadinspect-read-cad (cad/read_cad_main.cpp, which calls
// RunCadReadChild). It reads the file with ReadOcctFile, OpenCASCADE's signal handlers
// installed, and sends progress and the model back through a pipe, the model in the model
// cache's encoding (cad/model_cache.h): the model is bit for bit the one an in-process read
// gives. The parent kills it when the time limit (CadReadIsolationOptions) passes or when the
// caller cancels through its Progress; the child also ends itself when the parent dies.

#include <cstdint>
#include <string>

#include "cad/cad_model.h"
#include "cad/cad_reader.h"
#include "cad/occt_reader.h"
#include "common/progress.h"
#include "common/status.h"

namespace cadinspect {

// The child's time limit for a file of file_bytes, seconds (0: none): $CADINSPECT_CAD_TIME_LIMIT
// when set to a number >= 0, else base_seconds + seconds_per_mb * file_bytes / 2^20.
double CadReadTimeLimitSeconds(const CadReadIsolationOptions& isolation, uintmax_t file_bytes);

// The helper executable options.helper_path names, else $CADINSPECT_CAD_READER, else
// cadinspect-read-cad next to the running executable; "" when none is executable.
std::string CadReadHelperPath(const CadReadIsolationOptions& isolation);

// ReadOcctFile, in a child process when options.isolation.child_process and the helper
// exists, otherwise in this process with OpenCASCADE's signal handlers installed while it
// reads (restored afterwards). A crash, a time-out or a child that ends without an answer is
// kInvalidInput naming the file and what happened; cancellation through progress kills the
// child (kCancelled).
Status ReadOcctFileIsolated(const std::string& path, OcctFormat format, const CadReadOptions& options,
                            CadModel* model, CadReadSummary* summary, Progress* progress = nullptr);

// The child side: argv = {program, "--fd", N, "--format", iges|step, "--chord", X, "--angle",
// Y, "--log", LEVEL, "--parent", PID, "--time-limit", S, PATH}. Writes its records to fd N and
// returns the process exit code (0 when an answer was sent, also for an unreadable file; 2 for
// bad arguments).
int RunCadReadChild(int argc, char** argv);

}  // namespace cadinspect
