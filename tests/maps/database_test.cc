#include "maps/database.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sqlite3.h>

#include <filesystem>

namespace autochair::maps {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

class DatabaseTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ =
        fs::path(::testing::TempDir()) /
        ("db_test_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    path_ = (dir_ / "autochair.db").string();
  }
  void TearDown() override { fs::remove_all(dir_); }

  static long long Query(Database& db, const char* sql) {
    sqlite3_stmt* stmt = nullptr;
    EXPECT_EQ(sqlite3_prepare_v2(db.handle(), sql, -1, &stmt, nullptr), SQLITE_OK);
    long long v = -1;
    if (sqlite3_step(stmt) == SQLITE_ROW) v = sqlite3_column_int64(stmt, 0);
    sqlite3_finalize(stmt);
    return v;
  }

  fs::path dir_;
  std::string path_;
};

const std::vector<Migration> kTwo = {
    {1, "0001_a.sql", "CREATE TABLE a (id INTEGER PRIMARY KEY);"},
    {2, "0002_b.sql",
     "CREATE TABLE b (id INTEGER PRIMARY KEY, a_id INTEGER NOT NULL REFERENCES a(id));"},
};

TEST_F(DatabaseTest, NewDatabaseIsMigratedToTheLatestVersion) {
  auto db = Database::Open(path_, BundledMigrations());
  ASSERT_TRUE(db.ok()) << db.status().ToString();
  EXPECT_EQ((*db)->schema_version(), BundledMigrations().back().version);
  EXPECT_EQ(Query(**db, "PRAGMA application_id"), kApplicationId);
  EXPECT_EQ(Query(**db, "PRAGMA foreign_keys"), 1);
  sqlite3_stmt* stmt = nullptr;
  sqlite3_prepare_v2((*db)->handle(), "PRAGMA journal_mode", -1, &stmt, nullptr);
  ASSERT_EQ(sqlite3_step(stmt), SQLITE_ROW);
  EXPECT_STREQ(reinterpret_cast<const char*>(sqlite3_column_text(stmt, 0)), "wal");
  sqlite3_finalize(stmt);
}

TEST_F(DatabaseTest, OlderDatabasesMigrateForward) {
  {
    auto db = Database::Open(path_, {kTwo[0]});
    ASSERT_TRUE(db.ok());
    ASSERT_TRUE((*db)->Exec("INSERT INTO a (id) VALUES (7)", "insert").ok());
    EXPECT_EQ((*db)->schema_version(), 1);
  }
  auto db = Database::Open(path_, kTwo);
  ASSERT_TRUE(db.ok()) << db.status().ToString();
  EXPECT_EQ((*db)->schema_version(), 2);
  EXPECT_EQ(Query(**db, "SELECT count(*) FROM a"), 1);  // data kept
  // Foreign keys are enforced.
  EXPECT_FALSE((*db)->Exec("INSERT INTO b (a_id) VALUES (99)", "insert").ok());
}

TEST_F(DatabaseTest, AFailingMigrationLeavesTheOldVersion) {
  { ASSERT_TRUE(Database::Open(path_, {kTwo[0]}).ok()); }
  const std::vector<Migration> broken = {
      kTwo[0], {2, "0002_bad.sql", "CREATE TABLE c (x); SELEC nonsense;"}};
  auto db = Database::Open(path_, broken);
  ASSERT_FALSE(db.ok());
  EXPECT_THAT(db.status().message(), HasSubstr("apply migration 0002_bad.sql"));
  auto again = Database::Open(path_, {kTwo[0]});
  ASSERT_TRUE(again.ok());
  EXPECT_EQ((*again)->schema_version(), 1);
  EXPECT_EQ(Query(**again, "SELECT count(*) FROM sqlite_schema WHERE name = 'c'"), 0);
}

TEST_F(DatabaseTest, ANewerDatabaseRefusesToOpen) {
  { ASSERT_TRUE(Database::Open(path_, kTwo).ok()); }
  auto db = Database::Open(path_, {kTwo[0]});
  ASSERT_FALSE(db.ok());
  EXPECT_THAT(db.status().message(), HasSubstr("schema version 2, newer than this autochaird"));
}

TEST_F(DatabaseTest, AForeignDatabaseRefusesToOpen) {
  sqlite3* raw = nullptr;
  ASSERT_EQ(sqlite3_open(path_.c_str(), &raw), SQLITE_OK);
  sqlite3_exec(raw, "CREATE TABLE other (x)", nullptr, nullptr, nullptr);
  sqlite3_close(raw);
  auto db = Database::Open(path_, kTwo);
  ASSERT_FALSE(db.ok());
  EXPECT_THAT(db.status().message(), HasSubstr("is not an autochair database"));
}

}  // namespace
}  // namespace autochair::maps
