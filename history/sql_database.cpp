#include "history/sql_database.h"

namespace cadinspect {

const char* ToString(SqlDialect dialect) { return dialect == SqlDialect::kSqlite ? "sqlite" : "postgresql"; }

bool IsPostgresLocation(const std::string& location) {
  return location.rfind("postgresql://", 0) == 0 || location.rfind("postgres://", 0) == 0;
}

std::string RedactedLocation(const std::string& location) {
  if (!IsPostgresLocation(location)) return location;
  // scheme://user:password@host...: the password is between the first ':' after the scheme
  // and the '@'.
  const size_t start = location.find("://") + 3;
  const size_t at = location.find('@', start);
  if (at == std::string::npos) return location;
  const size_t colon = location.find(':', start);
  if (colon == std::string::npos || colon > at) return location;
  return location.substr(0, colon + 1) + "***" + location.substr(at);
}

}  // namespace cadinspect
