// SqlDatabase on SQLite: one file, WAL journal (readers never block the writer), a busy
// timeout so that concurrent batch processes queue for the write lock, synchronous=FULL so a
// committed inspection survives a crash of the machine, not only of the process.

#include <sqlite3.h>

#include <cmath>
#include <cstdio>

#include "history/sql_database.h"

namespace cadinspect {
namespace {

class Statement {
 public:
  Statement(sqlite3* db, const std::string& sql) { rc_ = sqlite3_prepare_v2(db, sql.c_str(), -1, &stmt_, nullptr); }
  ~Statement() { sqlite3_finalize(stmt_); }
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;
  bool ok() const { return rc_ == SQLITE_OK && stmt_; }
  sqlite3_stmt* get() const { return stmt_; }

 private:
  sqlite3_stmt* stmt_ = nullptr;
  int rc_ = SQLITE_ERROR;
};

int Bind(sqlite3_stmt* stmt, int index, const SqlValue& v) {
  if (std::holds_alternative<int64_t>(v)) return sqlite3_bind_int64(stmt, index, std::get<int64_t>(v));
  if (std::holds_alternative<double>(v)) {
    const double d = std::get<double>(v);
    return std::isnan(d) ? sqlite3_bind_null(stmt, index) : sqlite3_bind_double(stmt, index, d);
  }
  if (std::holds_alternative<std::string>(v)) {
    const std::string& s = std::get<std::string>(v);
    return sqlite3_bind_text(stmt, index, s.data(), static_cast<int>(s.size()), SQLITE_TRANSIENT);
  }
  return sqlite3_bind_null(stmt, index);
}

SqlCell Cell(sqlite3_stmt* stmt, int column) {
  switch (sqlite3_column_type(stmt, column)) {
    case SQLITE_NULL:
      return std::nullopt;
    case SQLITE_FLOAT: {
      char buf[32];
      std::snprintf(buf, sizeof(buf), "%.17g", sqlite3_column_double(stmt, column));
      return std::string(buf);
    }
    default: {
      const unsigned char* text = sqlite3_column_text(stmt, column);
      return std::string(reinterpret_cast<const char*>(text), static_cast<size_t>(sqlite3_column_bytes(stmt, column)));
    }
  }
}

class SqliteDatabase : public SqlDatabase {
 public:
  SqliteDatabase(sqlite3* db, std::string path) : db_(db), path_(std::move(path)) {}
  ~SqliteDatabase() override { sqlite3_close_v2(db_); }

  SqlDialect dialect() const override { return SqlDialect::kSqlite; }
  const std::string& location() const override { return path_; }

  Status Execute(const std::string& sql) override {
    char* message = nullptr;
    if (sqlite3_exec(db_, sql.c_str(), nullptr, nullptr, &message) != SQLITE_OK) {
      const std::string text = message ? message : sqlite3_errmsg(db_);
      sqlite3_free(message);
      return Error(text);
    }
    return Status::Ok();
  }

  Status Query(const std::string& sql, const std::vector<SqlValue>& params, std::vector<SqlRow>* rows) override {
    Statement stmt(db_, sql);
    if (!stmt.ok()) return Error(sqlite3_errmsg(db_));
    for (size_t i = 0; i < params.size(); ++i) {
      if (Bind(stmt.get(), static_cast<int>(i + 1), params[i]) != SQLITE_OK) return Error(sqlite3_errmsg(db_));
    }
    if (rows) rows->clear();
    const int columns = sqlite3_column_count(stmt.get());
    int rc;
    while ((rc = sqlite3_step(stmt.get())) == SQLITE_ROW) {
      if (!rows) continue;
      SqlRow row;
      row.reserve(static_cast<size_t>(columns));
      for (int c = 0; c < columns; ++c) row.push_back(Cell(stmt.get(), c));
      rows->push_back(std::move(row));
    }
    return rc == SQLITE_DONE ? Status::Ok() : Error(sqlite3_errmsg(db_));
  }

  Status InsertRows(const std::string& table, const std::vector<std::string>& columns,
                    const std::vector<std::vector<SqlValue>>& rows) override {
    std::string sql = "INSERT INTO " + table + " (";
    for (size_t i = 0; i < columns.size(); ++i) sql += (i ? ", " : "") + columns[i];
    sql += ") VALUES (";
    for (size_t i = 0; i < columns.size(); ++i) sql += i ? ", ?" : "?";
    sql += ")";
    Statement stmt(db_, sql);
    if (!stmt.ok()) return Error(sqlite3_errmsg(db_));
    for (const std::vector<SqlValue>& row : rows) {
      sqlite3_reset(stmt.get());
      for (size_t i = 0; i < row.size(); ++i) {
        if (Bind(stmt.get(), static_cast<int>(i + 1), row[i]) != SQLITE_OK) return Error(sqlite3_errmsg(db_));
      }
      if (sqlite3_step(stmt.get()) != SQLITE_DONE) return Error(sqlite3_errmsg(db_));
    }
    return Status::Ok();
  }

  Status Begin() override { return Execute("BEGIN IMMEDIATE"); }
  Status Commit() override { return Execute("COMMIT"); }
  Status Rollback() override { return Execute("ROLLBACK"); }
  Status LockForMigration() override { return Status::Ok(); }

 private:
  Status Error(const std::string& message) const { return Status::InvalidInput(path_ + ": " + message); }

  sqlite3* db_;
  std::string path_;
};

}  // namespace

Status OpenSqliteDatabase(const std::string& path, int busy_timeout_ms, std::unique_ptr<SqlDatabase>* db) {
  sqlite3* handle = nullptr;
  const int rc = sqlite3_open_v2(path.c_str(), &handle, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE | SQLITE_OPEN_NOMUTEX,
                                 nullptr);
  if (rc != SQLITE_OK) {
    const std::string message = handle ? sqlite3_errmsg(handle) : sqlite3_errstr(rc);
    sqlite3_close_v2(handle);
    return Status::InvalidInput(path + ": cannot open the history database: " + message);
  }
  sqlite3_busy_timeout(handle, busy_timeout_ms);
  auto database = std::make_unique<SqliteDatabase>(handle, path);
  if (Status s = database->Execute("PRAGMA journal_mode=WAL; PRAGMA synchronous=FULL; PRAGMA foreign_keys=ON;");
      !s.ok()) {
    return Status::InvalidInput(path + ": not a usable SQLite database: " + s.message());
  }
  *db = std::move(database);
  return Status::Ok();
}

}  // namespace cadinspect
