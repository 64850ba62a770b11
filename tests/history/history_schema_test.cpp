// Migrations: applied once, in order, recorded; a database newer than the program is refused.
#include "history/history_schema.h"

#include "tests/testing/testing.h"

namespace cadinspect {
namespace {

std::string Extra(SqlDialect) { return "CREATE TABLE extra (x INTEGER)"; }

TEST(HistorySchema, MigratesOnceAndRecordsTheVersion) {
  const std::string path = testing::MakeTempDir() + "/h.sqlite";
  std::unique_ptr<SqlDatabase> db;
  ASSERT_TRUE(OpenSqliteDatabase(path, 1000, &db).ok());
  int version = 0;
  ASSERT_TRUE(MigrateSchema(db.get(), HistoryMigrations(), &version).ok());
  EXPECT_EQ(version, HistoryMigrations().back().version);
  // Again: nothing to do, the same version.
  ASSERT_TRUE(MigrateSchema(db.get(), HistoryMigrations(), &version).ok());
  EXPECT_EQ(version, HistoryMigrations().back().version);
  // A later program's migration is applied on top of the existing tables.
  std::vector<Migration> later = HistoryMigrations();
  later.push_back({version + 1, "an extra table", &Extra});
  ASSERT_TRUE(MigrateSchema(db.get(), later, &version).ok());
  EXPECT_EQ(version, later.back().version);
  std::vector<SqlRow> rows;
  ASSERT_TRUE(db->Query("SELECT version, description FROM schema_migrations ORDER BY version", {}, &rows).ok());
  ASSERT_EQ(rows.size(), later.size());
  EXPECT_EQ(*rows.back()[1], "an extra table");
  ASSERT_TRUE(db->Query("SELECT COUNT(*) FROM extra", {}, &rows).ok());
  // This program's migrations on the newer database: refused, nothing changed.
  const Status s = MigrateSchema(db.get(), HistoryMigrations(), &version);
  EXPECT_EQ(s.code(), StatusCode::kInvalidInput);
  EXPECT_THAT(s.message(), ::testing::HasSubstr("newer than this program's"));
  EXPECT_THAT(s.message(), ::testing::HasSubstr(path));
}

TEST(HistorySchema, PostgresLocations) {
  EXPECT_TRUE(IsPostgresLocation("postgresql://u@h/db"));
  EXPECT_TRUE(IsPostgresLocation("postgres://h/db"));
  EXPECT_FALSE(IsPostgresLocation("results/history.sqlite"));
  EXPECT_EQ(RedactedLocation("postgresql://inspector:secret@db.plant:5432/qa"), "postgresql://inspector:***@db.plant:5432/qa");
  EXPECT_EQ(RedactedLocation("postgresql://inspector@db.plant/qa"), "postgresql://inspector@db.plant/qa");
}

}  // namespace
}  // namespace cadinspect
