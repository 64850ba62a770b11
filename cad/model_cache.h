#pragma once
// Read CAD models kept in a cache directory: a binary copy of the CadModel (faces with their
// NURBS or OpenCASCADE surface records, trims and primitives, the tessellation) and of its
// CadReadSummary, so that reading the same file again with the same options costs a file read
// instead of OpenCASCADE's parse, meshing and conversion (two orders of magnitude more;
// bench/README.md). ReadCadModel uses it when CadReadOptions::cache_dir is set; the commands set
// it from DefaultCadCacheDirectory().
//
// The key covers the CAD file's bytes, every CadReadOptions field that changes the model, the
// cache format version and the running executable (path, size, modification time): a rebuilt
// or different program never uses a model another build made. An entry that is truncated,
// corrupt or of another key is a miss (the file is read and the entry rewritten). At most
// kMaxCachedModels entries and kMaxCacheBytes are kept; the least recently used go first.

#include <cstdint>
#include <string>
#include <string_view>

#include "cad/cad_model.h"
#include "cad/cad_reader.h"
#include "common/status.h"

namespace cadinspect {

constexpr int kMaxCachedModels = 16;
constexpr uintmax_t kMaxCacheBytes = uintmax_t{1} << 30;  // 1 GiB (NIST CTC-02: 6 MB)

// $CADINSPECT_CACHE_DIR ("off" turns caching off), else $XDG_CACHE_HOME/cadinspect, else
// $HOME/.cache/cadinspect; "" when caching is off or no directory is known.
std::string DefaultCadCacheDirectory();

// Key of the file at path read with options; false with *error naming the file when it cannot
// be read.
bool CadCacheKey(const std::string& path, const CadReadOptions& options, uint64_t* key,
                 std::string* error);

// The entry of key in dir into *model and *summary (path and timings not set); false on a
// miss, with *why saying why when an entry exists but cannot be used.
bool LoadCachedCadModel(const std::string& dir, uint64_t key, CadModel* model,
                        CadReadSummary* summary, std::string* why = nullptr);

// The model and its summary as bytes (an entry's payload; also what the CAD reader's child
// process sends back, cad/cad_read_child.h) and back. Only usable models (summary termination
// kSuccess or kPartial) decode; a truncated or corrupt payload is false with *why saying so.
// Timings and from_cache are not stored.
std::string EncodeCadModel(const CadModel& model, const CadReadSummary& summary);
bool DecodeCadModel(std::string_view bytes, CadModel* model, CadReadSummary* summary,
                    std::string* why = nullptr);

// Writes the entry of key atomically (creating dir), then drops the least recently used
// entries beyond kMaxCachedModels.
Status SaveCachedCadModel(const std::string& dir, uint64_t key, const CadModel& model,
                          const CadReadSummary& summary);

}  // namespace cadinspect
