#include "history/history_store.h"

#include <algorithm>
#include <charconv>
#include <cstdio>

#include "history/history_schema.h"

namespace cadinspect {
namespace {

const char* const kInspectionColumns[] = {
    "serial", "scan_sha256", "cad_sha256", "tolerance_sha256", "cad_path", "scan_path", "tolerance_path",
    "spec_name", "date_utc", "program_version", "verdict", "reasons", "registration_reliable", "cad_from_scan",
    "inlier_fraction", "rms_residual_mm", "scan_points", "result_dir", "face_count"};

std::vector<SqlValue> InspectionValues(const InspectionRecord& r) {
  std::string pose;
  for (double v : r.cad_from_scan) {
    char buf[32];
    std::snprintf(buf, sizeof(buf), "%s%.17g", pose.empty() ? "" : " ", v);
    pose += buf;
  }
  return {r.serial, r.scan_sha256, r.cad_sha256, r.tolerance_sha256, r.cad_path, r.scan_path, r.tolerance_path,
          r.spec_name, r.date_utc, r.program_version, r.verdict, r.reasons, int64_t{r.registration_reliable}, pose,
          r.inlier_fraction, r.rms_residual_mm, r.scan_points, r.result_dir, static_cast<int64_t>(r.faces.size())};
}

std::vector<std::string> FaceColumns() {
  std::vector<std::string> columns = {"inspection_id", "face_id", "name", "type", "verdict", "inspected", "points",
                                      "outliers", "non_outliers", "below_band", "above_band"};
  for (const FaceStatisticColumn& c : FaceStatisticColumns()) columns.push_back(c.name);
  return columns;
}

std::vector<SqlValue> FaceValues(int64_t inspection_id, const FaceRecord& f) {
  std::vector<SqlValue> v = {inspection_id, int64_t{f.face_id}, f.name, f.type, f.verdict, int64_t{f.inspected},
                             f.points, f.outliers, f.non_outliers, f.below_band, f.above_band};
  for (const FaceStatisticColumn& c : FaceStatisticColumns()) v.emplace_back(f.*c.member);
  return v;
}

int64_t ToInt(const SqlCell& cell) {
  int64_t v = 0;
  if (cell) std::from_chars(cell->data(), cell->data() + cell->size(), v);
  return v;
}
double ToDouble(const SqlCell& cell) {
  double v = std::numeric_limits<double>::quiet_NaN();
  if (cell) std::from_chars(cell->data(), cell->data() + cell->size(), v);
  return v;
}
std::string ToText(const SqlCell& cell) { return cell ? *cell : std::string(); }

}  // namespace

bool HistoryStoreOptions::Check(std::string* error) const {
  if (busy_timeout_ms <= 0) {
    *error = "HistoryStoreOptions::busy_timeout_ms = " + std::to_string(busy_timeout_ms) + ", must be > 0";
    return false;
  }
  return true;
}

const char* ToString(StoreOutcome outcome) { return outcome == StoreOutcome::kInserted ? "inserted" : "replaced"; }

bool FromString(const std::string& text, StoreOutcome* outcome) {
  if (text == "inserted") return *outcome = StoreOutcome::kInserted, true;
  if (text == "replaced") return *outcome = StoreOutcome::kReplaced, true;
  return false;
}

Status HistoryStore::Open(const std::string& location, const HistoryStoreOptions& options,
                          std::unique_ptr<HistoryStore>* store) {
  std::string error;
  if (!options.Check(&error)) return Status::InvalidArgument(error);
  std::unique_ptr<SqlDatabase> db;
  Status s = IsPostgresLocation(location) ? OpenPostgresDatabase(location, &db)
                                          : OpenSqliteDatabase(location, options.busy_timeout_ms, &db);
  if (!s.ok()) return s;
  std::unique_ptr<HistoryStore> opened(new HistoryStore(std::move(db)));
  if (!(s = MigrateSchema(opened->db_.get(), HistoryMigrations(), &opened->schema_version_)).ok()) return s;
  *store = std::move(opened);
  return Status::Ok();
}

Status HistoryStore::Store(const InspectionRecord& record, StoreOutcome* outcome) {
  if (record.serial.empty() || record.scan_sha256.empty()) {
    return Status::InvalidArgument("an inspection record needs a serial number and a scan digest");
  }
  if (Status s = db_->Begin(); !s.ok()) return s;
  StoreOutcome result = StoreOutcome::kInserted;
  if (Status s = StoreInTransaction(record, &result); !s.ok()) {
    db_->Rollback();
    return s;
  }
  if (Status s = db_->Commit(); !s.ok()) {
    db_->Rollback();
    return s;
  }
  if (outcome) *outcome = result;
  return Status::Ok();
}

Status HistoryStore::StoreInTransaction(const InspectionRecord& record, StoreOutcome* outcome) {
  std::vector<SqlRow> rows;
  if (Status s = db_->Query("SELECT id FROM inspections WHERE serial = ? AND scan_sha256 = ?",
                            {record.serial, record.scan_sha256}, &rows);
      !s.ok()) {
    return s;
  }
  *outcome = rows.empty() ? StoreOutcome::kInserted : StoreOutcome::kReplaced;
  // An upsert, not select-then-insert: two processes storing the same serial and scan at
  // once (PostgreSQL, read committed) then both succeed, the later one replacing.
  std::string columns, placeholders, updates;
  for (const char* c : kInspectionColumns) {
    columns += std::string(columns.empty() ? "" : ", ") + c;
    placeholders += placeholders.empty() ? "?" : ", ?";
    if (std::string(c) != "serial" && std::string(c) != "scan_sha256") {
      updates += std::string(updates.empty() ? "" : ", ") + c + " = excluded." + c;
    }
  }
  if (Status s = db_->Query("INSERT INTO inspections (" + columns + ") VALUES (" + placeholders +
                                ") ON CONFLICT (serial, scan_sha256) DO UPDATE SET " + updates + " RETURNING id",
                            InspectionValues(record), &rows);
      !s.ok()) {
    return s;
  }
  if (rows.size() != 1) return Status::Internal(db_->location() + ": the inspection row was not returned");
  const int64_t id = ToInt(rows[0][0]);
  if (Status s = db_->Query("DELETE FROM face_results WHERE inspection_id = ?", {id}, nullptr); !s.ok()) return s;
  std::vector<std::vector<SqlValue>> faces;
  faces.reserve(record.faces.size());
  for (const FaceRecord& f : record.faces) faces.push_back(FaceValues(id, f));
  return db_->InsertRows("face_results", FaceColumns(), faces);
}

Status HistoryStore::ListInspections(std::vector<StoredInspection>* inspections) {
  std::vector<SqlRow> rows;
  if (Status s = db_->Query("SELECT i.id, i.serial, i.scan_sha256, i.date_utc, i.program_version, i.verdict, "
                            "i.result_dir, i.face_count, (SELECT COUNT(*) FROM face_results f WHERE "
                            "f.inspection_id = i.id) FROM inspections i ORDER BY i.date_utc, i.id",
                            {}, &rows);
      !s.ok()) {
    return s;
  }
  inspections->clear();
  for (const SqlRow& r : rows) {
    inspections->push_back({ToInt(r[0]), ToText(r[1]), ToText(r[2]), ToText(r[3]), ToText(r[4]), ToText(r[5]),
                            ToText(r[6]), ToInt(r[7]), ToInt(r[8])});
  }
  return Status::Ok();
}

Status HistoryStore::FaceSeries(int face_id, const std::string& statistic, int last_n,
                                std::vector<SeriesPoint>* points) {
  const auto& columns = FaceStatisticColumns();
  if (std::none_of(columns.begin(), columns.end(), [&](const FaceStatisticColumn& c) { return statistic == c.name; })) {
    std::string names;
    for (const FaceStatisticColumn& c : columns) names += std::string(names.empty() ? "" : ", ") + c.name;
    return Status::InvalidArgument("statistic '" + statistic + "' is not stored; stored are " + names);
  }
  // The newest last_n, read newest first and turned around.
  std::string sql = "SELECT i.id, i.serial, i.date_utc, f." + statistic +
                    ", f.lower_mm, f.upper_mm FROM face_results f JOIN inspections i ON i.id = f.inspection_id "
                    "WHERE f.face_id = ? AND f." + statistic + " IS NOT NULL ORDER BY i.date_utc DESC, i.id DESC";
  std::vector<SqlValue> params = {int64_t{face_id}};
  if (last_n > 0) {
    sql += " LIMIT ?";
    params.emplace_back(int64_t{last_n});
  }
  std::vector<SqlRow> rows;
  if (Status s = db_->Query(sql, params, &rows); !s.ok()) return s;
  points->clear();
  points->reserve(rows.size());
  for (auto it = rows.rbegin(); it != rows.rend(); ++it) {
    const SqlRow& r = *it;
    points->push_back({ToInt(r[0]), ToText(r[1]), ToText(r[2]), ToDouble(r[3]), ToDouble(r[4]), ToDouble(r[5])});
  }
  return Status::Ok();
}

}  // namespace cadinspect
