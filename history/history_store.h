#pragma once
// The history database of inspections: SQLite by default (a file beside the results),
// PostgreSQL for a plant (`--db postgresql://...`). Every Store is one transaction: a killed
// process leaves the previous state, never half an inspection. Storing the same serial and
// scan again replaces the earlier record (re-running a batch is idempotent).

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "common/status.h"
#include "history/inspection_record.h"
#include "history/sql_database.h"

namespace cadinspect {

struct HistoryStoreOptions {
  // SQLite: how long a writer waits for another process's write transaction, ms (> 0).
  // Storing an inspection holds the lock a few ms; 60 s covers many queued batch processes.
  int busy_timeout_ms = 60000;
  bool Check(std::string* error) const;
};

enum class StoreOutcome {
  kInserted,  // a new serial and scan
  kReplaced,  // the same serial and scan were stored before: that record was replaced
};
const char* ToString(StoreOutcome outcome);  // "inserted", "replaced"
bool FromString(const std::string& text, StoreOutcome* outcome);

// One stored inspection, as listed.
struct StoredInspection {
  int64_t id = 0;
  std::string serial, scan_sha256, date_utc, program_version, verdict, result_dir;
  int64_t face_count = 0;    // faces the inspection had
  int64_t face_rows = 0;     // face rows stored (== face_count in a consistent database)
};

// One value of a characteristic for one inspection, oldest first.
struct SeriesPoint {
  int64_t inspection_id = 0;
  std::string serial, date_utc;
  double value = 0.0;
  double lower_mm = 0.0, upper_mm = 0.0;  // the band the value was inspected against
};

class HistoryStore {
 public:
  // Opens location ("postgresql://..." / "postgres://...", else an SQLite file path, created
  // when missing) and brings its schema up to date.
  static Status Open(const std::string& location, const HistoryStoreOptions& options,
                     std::unique_ptr<HistoryStore>* store);

  // Stores record (serial, scan digest and faces must be set) in one transaction.
  Status Store(const InspectionRecord& record, StoreOutcome* outcome = nullptr);
  // Every inspection, oldest first (date, then storage order).
  Status ListInspections(std::vector<StoredInspection>* inspections);
  // The statistic (a FaceStatisticColumns() name) of face_id over the inspections that have a
  // value for it, oldest first; the last last_n only when last_n > 0.
  Status FaceSeries(int face_id, const std::string& statistic, int last_n, std::vector<SeriesPoint>* points);

  int schema_version() const { return schema_version_; }
  const std::string& location() const { return db_->location(); }

 private:
  explicit HistoryStore(std::unique_ptr<SqlDatabase> db) : db_(std::move(db)) {}
  Status StoreInTransaction(const InspectionRecord& record, StoreOutcome* outcome);

  std::unique_ptr<SqlDatabase> db_;
  int schema_version_ = 0;
};

}  // namespace cadinspect
