#pragma once
// The SQL connection the history store runs on: one small interface, two implementations —
// SQLite (embedded, one file, WAL) and PostgreSQL (libpq). The store's SQL is shared; the
// few dialect differences are asked of the connection. No sqlite3.h / libpq-fe.h here.

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "common/status.h"

namespace cadinspect {

// A bound parameter or a cell to insert: NULL, integer, real (NaN is stored as NULL) or text.
using SqlValue = std::variant<std::monostate, int64_t, double, std::string>;
// A result cell as text (reals with 17 significant digits); nullopt for NULL.
using SqlCell = std::optional<std::string>;
using SqlRow = std::vector<SqlCell>;

enum class SqlDialect { kSqlite, kPostgres };
const char* ToString(SqlDialect dialect);  // "sqlite", "postgresql"

class SqlDatabase {
 public:
  virtual ~SqlDatabase() = default;
  virtual SqlDialect dialect() const = 0;
  // Runs sql (one or more statements, no parameters).
  virtual Status Execute(const std::string& sql) = 0;
  // Runs one statement with parameters written as '?' in sql; rows (may be null) receives the
  // result rows.
  virtual Status Query(const std::string& sql, const std::vector<SqlValue>& params, std::vector<SqlRow>* rows) = 0;
  // Inserts rows into table (columns in order) inside the current transaction, the fastest
  // way the engine has (a prepared statement, COPY).
  virtual Status InsertRows(const std::string& table, const std::vector<std::string>& columns,
                            const std::vector<std::vector<SqlValue>>& rows) = 0;
  // Starts a transaction that writes (SQLite: BEGIN IMMEDIATE, so that concurrent writers
  // queue instead of failing on upgrade); Commit / Rollback end it.
  virtual Status Begin() = 0;
  virtual Status Commit() = 0;
  virtual Status Rollback() = 0;
  // Inside a transaction: waits until no other connection is migrating the schema (PostgreSQL:
  // a transaction-level advisory lock; SQLite: BEGIN IMMEDIATE already serialises writers).
  virtual Status LockForMigration() = 0;
  // Where the database is, for messages (file path, or the URL without password).
  virtual const std::string& location() const = 0;
};

// Opens (creating when missing) the SQLite database file at path in WAL mode, foreign keys on,
// waiting up to busy_timeout_ms for other writers. kInvalidInput naming the path on failure.
Status OpenSqliteDatabase(const std::string& path, int busy_timeout_ms, std::unique_ptr<SqlDatabase>* db);
// Connects to a PostgreSQL server with a libpq connection URI ("postgresql://user@host:port/db")
// or key=value string. kInvalidInput with the server's message on failure.
Status OpenPostgresDatabase(const std::string& conninfo, std::unique_ptr<SqlDatabase>* db);

// True for "postgresql://..." and "postgres://..." locations.
bool IsPostgresLocation(const std::string& location);
// location with any password in the URL replaced by "***".
std::string RedactedLocation(const std::string& location);

}  // namespace cadinspect
