#include "maps/database.h"

#include <sqlite3.h>

#include "maps/sqlite_statement.h"

namespace autochair::maps {

Database::~Database() {
  if (db_) sqlite3_close_v2(db_);
}

nav::Result<std::unique_ptr<Database>> Database::Open(const std::string& path,
                                                      const std::vector<Migration>& migrations) {
  sqlite3* raw = nullptr;
  const int rc =
      sqlite3_open_v2(path.c_str(), &raw,
                      SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE | SQLITE_OPEN_FULLMUTEX, nullptr);
  std::unique_ptr<Database> db(new Database(raw, path));
  if (rc != SQLITE_OK) {
    return nav::Status::Error("storage_error", "cannot open database '" + path + "': " +
                                                   (raw ? sqlite3_errmsg(raw) : "no memory"));
  }
  sqlite3_busy_timeout(raw, 5000);
  if (auto s = db->Exec("PRAGMA foreign_keys = ON", "enable foreign keys"); !s.ok()) return s;

  auto app_id = db->QueryInt("PRAGMA application_id");
  if (!app_id.ok()) return app_id.status();
  auto tables = db->QueryInt("SELECT count(*) FROM sqlite_schema");
  if (!tables.ok()) return tables.status();
  if (*app_id != kApplicationId && (*app_id != 0 || *tables != 0)) {
    return nav::Status::Error("storage_error",
                              "'" + path + "' is not an autochair database (application_id " +
                                  std::to_string(*app_id) + ")");
  }
  auto version = db->QueryInt("PRAGMA user_version");
  if (!version.ok()) return version.status();
  const int latest = migrations.empty() ? 0 : migrations.back().version;
  if (*version > latest) {
    return nav::Status::Error(
        "storage_error", "database '" + path + "' has schema version " + std::to_string(*version) +
                             ", newer than this autochaird understands (" + std::to_string(latest) +
                             "); install a newer autochaird or restore a backup");
  }
  if (auto s = db->Exec("PRAGMA journal_mode = WAL", "switch to WAL"); !s.ok()) return s;
  if (auto s = db->Migrate(migrations); !s.ok()) return s;
  return db;
}

nav::Status Database::Exec(const std::string& sql, const std::string& what) {
  char* err = nullptr;
  if (sqlite3_exec(db_, sql.c_str(), nullptr, nullptr, &err) != SQLITE_OK) {
    sqlite3_free(err);
    nav::Status s = StorageError(db_, what);
    // A full or read-only disk already names the file; other errors get it in front.
    if (s.code() != "storage_error") return s;
    return nav::Status::Error("storage_error", path_ + ": " + s.message());
  }
  return nav::Status::Ok();
}

nav::Result<long long> Database::QueryInt(const std::string& sql) const {
  sqlite3_stmt* stmt = nullptr;
  if (sqlite3_prepare_v2(db_, sql.c_str(), -1, &stmt, nullptr) != SQLITE_OK) {
    return nav::Status::Error("storage_error", path_ + ": " + sqlite3_errmsg(db_));
  }
  long long value = 0;
  const int rc = sqlite3_step(stmt);
  if (rc == SQLITE_ROW) value = sqlite3_column_int64(stmt, 0);
  sqlite3_finalize(stmt);
  if (rc != SQLITE_ROW && rc != SQLITE_DONE) {
    return nav::Status::Error("storage_error", path_ + ": " + sqlite3_errmsg(db_));
  }
  return value;
}

int Database::schema_version() const {
  auto v = QueryInt("PRAGMA user_version");
  return v.ok() ? static_cast<int>(*v) : -1;
}

nav::Status Database::Migrate(const std::vector<Migration>& migrations) {
  auto current = QueryInt("PRAGMA user_version");
  if (!current.ok()) return current.status();
  for (const Migration& m : migrations) {
    if (m.version <= *current) continue;
    // BEGIN IMMEDIATE takes the write lock up front; the version bump commits with the schema.
    const std::string sql = "BEGIN IMMEDIATE;\n" + m.sql +
                            "\nPRAGMA application_id = " + std::to_string(kApplicationId) +
                            ";\nPRAGMA user_version = " + std::to_string(m.version) + ";\nCOMMIT;";
    if (auto s = Exec(sql, "apply migration " + m.name); !s.ok()) {
      (void)Exec("ROLLBACK", "roll back");
      return s;
    }
  }
  return nav::Status::Ok();
}

}  // namespace autochair::maps
