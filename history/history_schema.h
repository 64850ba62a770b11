#pragma once
// The history database's schema as numbered migrations. A database records the migrations
// applied in schema_migrations; opening one applies the missing ones in order, each in its own
// transaction, under a lock so that concurrent processes migrate once. A database newer than
// this program is refused rather than written to.
//
// Version 1: inspections (one row per serial and scan) and face_results (one row per CAD face
// of an inspection). GD&T results get their own table in a later migration
// (gdt_results: inspection_id, characteristic id, type, nominal, measured, status), so
// version-1 databases upgrade in place.

#include <string>
#include <vector>

#include "common/status.h"
#include "history/sql_database.h"

namespace cadinspect {

struct Migration {
  int version = 0;           // 1, 2, ... consecutive
  const char* description;   // one line, stored with the version
  // The migration's statements in the database's dialect.
  std::string (*sql)(SqlDialect dialect);
};

// This program's migrations, oldest first.
const std::vector<Migration>& HistoryMigrations();

// Brings db to the last of migrations; *version receives the schema version after it.
// kInvalidInput when the database records a version newer than the last migration.
Status MigrateSchema(SqlDatabase* db, const std::vector<Migration>& migrations, int* version);

}  // namespace cadinspect
