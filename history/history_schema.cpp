#include "history/history_schema.h"

#include <charconv>

namespace cadinspect {
namespace {

// Column types that differ between the dialects: {key} = SQLite text / PostgreSQL text.
std::string Substitute(std::string sql, SqlDialect dialect) {
  const bool pg = dialect == SqlDialect::kPostgres;
  const std::pair<const char*, const char*> kTypes[] = {
      {"{id}", pg ? "BIGSERIAL PRIMARY KEY" : "INTEGER PRIMARY KEY AUTOINCREMENT"},
      {"{real}", pg ? "DOUBLE PRECISION" : "REAL"},
      {"{int}", pg ? "BIGINT" : "INTEGER"}};
  for (const auto& [key, type] : kTypes) {
    for (size_t pos; (pos = sql.find(key)) != std::string::npos;) sql.replace(pos, std::string(key).size(), type);
  }
  return sql;
}

std::string Version1(SqlDialect dialect) {
  return Substitute(R"(
CREATE TABLE inspections (
  id {id},
  serial TEXT NOT NULL,
  scan_sha256 TEXT NOT NULL,
  cad_sha256 TEXT NOT NULL,
  tolerance_sha256 TEXT NOT NULL,
  cad_path TEXT NOT NULL,
  scan_path TEXT NOT NULL,
  tolerance_path TEXT NOT NULL,
  spec_name TEXT NOT NULL,
  date_utc TEXT NOT NULL,
  program_version TEXT NOT NULL,
  verdict TEXT NOT NULL,
  reasons TEXT NOT NULL,
  registration_reliable INTEGER NOT NULL,
  cad_from_scan TEXT NOT NULL,
  inlier_fraction {real},
  rms_residual_mm {real},
  scan_points {int} NOT NULL,
  result_dir TEXT NOT NULL,
  face_count INTEGER NOT NULL,
  UNIQUE (serial, scan_sha256));
CREATE INDEX inspections_by_date ON inspections (date_utc, id);
CREATE TABLE face_results (
  inspection_id {int} NOT NULL REFERENCES inspections (id) ON DELETE CASCADE,
  face_id INTEGER NOT NULL,
  name TEXT NOT NULL,
  type TEXT NOT NULL,
  verdict TEXT NOT NULL,
  inspected INTEGER NOT NULL,
  points {int} NOT NULL,
  outliers {int} NOT NULL,
  non_outliers {int} NOT NULL,
  below_band {int} NOT NULL,
  above_band {int} NOT NULL,
  mean_mm {real}, sigma_mm {real}, min_mm {real}, max_mm {real}, median_mm {real}, rms_mm {real},
  p1_mm {real}, p99_mm {real}, percent_in_band {real}, coverage {real},
  lower_mm {real}, upper_mm {real}, form_error_mm {real},
  PRIMARY KEY (inspection_id, face_id));
CREATE INDEX face_results_by_face ON face_results (face_id, inspection_id);
)",
                    dialect);
}

}  // namespace

const std::vector<Migration>& HistoryMigrations() {
  static const std::vector<Migration> kMigrations = {
      {1, "inspections and per-face results", &Version1},
  };
  return kMigrations;
}

Status MigrateSchema(SqlDatabase* db, const std::vector<Migration>& migrations, int* version) {
  const int target = migrations.empty() ? 0 : migrations.back().version;
  for (;;) {
    if (Status s = db->Begin(); !s.ok()) return s;
    auto fail = [&](const Status& s) {
      db->Rollback();
      return s;
    };
    if (Status s = db->LockForMigration(); !s.ok()) return fail(s);
    if (Status s = db->Execute("CREATE TABLE IF NOT EXISTS schema_migrations (version INTEGER PRIMARY KEY, "
                               "description TEXT NOT NULL)");
        !s.ok()) {
      return fail(s);
    }
    std::vector<SqlRow> rows;
    if (Status s = db->Query("SELECT MAX(version) FROM schema_migrations", {}, &rows); !s.ok()) return fail(s);
    int current = 0;
    if (!rows.empty() && rows[0][0]) std::from_chars(rows[0][0]->data(), rows[0][0]->data() + rows[0][0]->size(), current);
    if (current > target) {
      return fail(Status::InvalidInput(db->location() + ": history schema version " + std::to_string(current) +
                                       " is newer than this program's " + std::to_string(target) +
                                       ": use a newer cadinspect"));
    }
    if (current == target) {
      *version = current;
      return db->Commit();
    }
    const Migration& next = migrations[static_cast<size_t>(current)];
    if (next.version != current + 1) return fail(Status::Internal("history migrations are not numbered 1, 2, ..."));
    if (Status s = db->Execute(next.sql(db->dialect())); !s.ok()) return fail(s);
    if (Status s = db->Query("INSERT INTO schema_migrations (version, description) VALUES (?, ?)",
                             {int64_t{next.version}, std::string(next.description)}, nullptr);
        !s.ok()) {
      return fail(s);
    }
    if (Status s = db->Commit(); !s.ok()) return fail(s);
  }
}

}  // namespace cadinspect
