// SqlDatabase on PostgreSQL through libpq: parameters sent as text ($1, $2, ... from the
// store's '?'), bulk rows through COPY FROM STDIN (one round trip for a 664-face result
// instead of 664), the migration lock as a transaction-level advisory lock.

#include <libpq-fe.h>

#include <cmath>
#include <cstdio>

#include "history/sql_database.h"

namespace cadinspect {
namespace {

// Key of the advisory lock that serialises schema migrations ("CADI" in ASCII).
constexpr long long kMigrationLockKey = 0x43414449;

// Text of a parameter; false for NULL.
bool ParamText(const SqlValue& v, std::string* text) {
  if (std::holds_alternative<int64_t>(v)) return *text = std::to_string(std::get<int64_t>(v)), true;
  if (std::holds_alternative<double>(v)) {
    const double d = std::get<double>(v);
    if (std::isnan(d)) return false;
    char buf[32];
    std::snprintf(buf, sizeof(buf), "%.17g", d);
    *text = buf;
    return true;
  }
  if (std::holds_alternative<std::string>(v)) return *text = std::get<std::string>(v), true;
  return false;
}

// One field of COPY's text format: backslash escapes for the delimiter, newlines and
// backslashes; \N for NULL.
void AppendCopyField(const SqlValue& v, std::string* out) {
  std::string text;
  if (!ParamText(v, &text)) return out->append("\\N"), void();
  for (char c : text) {
    switch (c) {
      case '\\': out->append("\\\\"); break;
      case '\t': out->append("\\t"); break;
      case '\n': out->append("\\n"); break;
      case '\r': out->append("\\r"); break;
      default: out->push_back(c);
    }
  }
}

// sql with its '?' placeholders numbered $1, $2, ... (the store's SQL has no '?' elsewhere).
std::string NumberPlaceholders(const std::string& sql) {
  std::string out;
  int n = 0;
  for (char c : sql) {
    if (c != '?') {
      out.push_back(c);
      continue;
    }
    out.push_back('$');
    out += std::to_string(++n);
  }
  return out;
}

class Result {
 public:
  explicit Result(PGresult* r) : r_(r) {}
  ~Result() { PQclear(r_); }
  Result(const Result&) = delete;
  Result& operator=(const Result&) = delete;
  PGresult* get() const { return r_; }
  ExecStatusType status() const { return PQresultStatus(r_); }

 private:
  PGresult* r_;
};

class PostgresDatabase : public SqlDatabase {
 public:
  PostgresDatabase(PGconn* conn, std::string location) : conn_(conn), location_(std::move(location)) {}
  ~PostgresDatabase() override { PQfinish(conn_); }

  SqlDialect dialect() const override { return SqlDialect::kPostgres; }
  const std::string& location() const override { return location_; }

  Status Execute(const std::string& sql) override {
    Result r(PQexec(conn_, sql.c_str()));
    if (r.status() != PGRES_COMMAND_OK && r.status() != PGRES_TUPLES_OK) return Error();
    return Status::Ok();
  }

  Status Query(const std::string& sql, const std::vector<SqlValue>& params, std::vector<SqlRow>* rows) override {
    std::vector<std::string> texts(params.size());
    std::vector<const char*> values(params.size(), nullptr);
    for (size_t i = 0; i < params.size(); ++i) {
      if (ParamText(params[i], &texts[i])) values[i] = texts[i].c_str();
    }
    Result r(PQexecParams(conn_, NumberPlaceholders(sql).c_str(), static_cast<int>(params.size()), nullptr,
                          values.data(), nullptr, nullptr, 0));
    if (r.status() != PGRES_COMMAND_OK && r.status() != PGRES_TUPLES_OK) return Error();
    if (!rows) return Status::Ok();
    rows->clear();
    const int n = PQntuples(r.get()), columns = PQnfields(r.get());
    rows->reserve(static_cast<size_t>(n));
    for (int i = 0; i < n; ++i) {
      SqlRow row;
      row.reserve(static_cast<size_t>(columns));
      for (int c = 0; c < columns; ++c) {
        if (PQgetisnull(r.get(), i, c)) row.emplace_back(std::nullopt);
        else row.emplace_back(std::string(PQgetvalue(r.get(), i, c), static_cast<size_t>(PQgetlength(r.get(), i, c))));
      }
      rows->push_back(std::move(row));
    }
    return Status::Ok();
  }

  Status InsertRows(const std::string& table, const std::vector<std::string>& columns,
                    const std::vector<std::vector<SqlValue>>& rows) override {
    std::string sql = "COPY " + table + " (";
    for (size_t i = 0; i < columns.size(); ++i) sql += (i ? ", " : "") + columns[i];
    sql += ") FROM STDIN";
    {
      Result r(PQexec(conn_, sql.c_str()));
      if (r.status() != PGRES_COPY_IN) return Error();
    }
    std::string data;
    for (const std::vector<SqlValue>& row : rows) {
      for (size_t i = 0; i < row.size(); ++i) {
        if (i) data.push_back('\t');
        AppendCopyField(row[i], &data);
      }
      data.push_back('\n');
    }
    if (PQputCopyData(conn_, data.data(), static_cast<int>(data.size())) != 1 || PQputCopyEnd(conn_, nullptr) != 1) {
      return Error();
    }
    Status status;
    while (PGresult* raw = PQgetResult(conn_)) {
      Result r(raw);
      if (r.status() != PGRES_COMMAND_OK && status.ok()) status = Error();
    }
    return status;
  }

  Status Begin() override { return Execute("BEGIN"); }
  Status Commit() override { return Execute("COMMIT"); }
  Status Rollback() override { return Execute("ROLLBACK"); }
  Status LockForMigration() override {
    return Execute("SELECT pg_advisory_xact_lock(" + std::to_string(kMigrationLockKey) + ")");
  }

 private:
  Status Error() const {
    std::string message = PQerrorMessage(conn_);
    while (!message.empty() && (message.back() == '\n' || message.back() == ' ')) message.pop_back();
    return Status::InvalidInput(location_ + ": " + message);
  }

  PGconn* conn_;
  std::string location_;
};

}  // namespace

Status OpenPostgresDatabase(const std::string& conninfo, std::unique_ptr<SqlDatabase>* db) {
  PGconn* conn = PQconnectdb(conninfo.c_str());
  const std::string location = RedactedLocation(conninfo);
  if (!conn) return Status::InvalidInput(location + ": out of memory connecting to PostgreSQL");
  if (PQstatus(conn) != CONNECTION_OK) {
    std::string message = PQerrorMessage(conn);
    while (!message.empty() && (message.back() == '\n' || message.back() == ' ')) message.pop_back();
    PQfinish(conn);
    return Status::InvalidInput(location + ": cannot connect to PostgreSQL: " + message);
  }
  auto database = std::make_unique<PostgresDatabase>(conn, location);
  // Warnings of idempotent DDL (CREATE ... IF NOT EXISTS) are not the user's business.
  if (Status s = database->Execute("SET client_min_messages = warning"); !s.ok()) return s;
  *db = std::move(database);
  return Status::Ok();
}

}  // namespace cadinspect
