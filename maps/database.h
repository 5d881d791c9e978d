#pragma once

#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "maps/migration.h"
#include "nav/core/status.h"

struct sqlite3;

namespace autochair::maps {

// PRAGMA application_id of autochair databases ("ACHR").
inline constexpr int kApplicationId = 0x41434852;

// The SQLite database in the data folder: WAL journal, foreign keys on, schema brought to the
// binary's version by applying the numbered migrations in order, each in one transaction.
class Database {
 public:
  ~Database();
  Database(const Database&) = delete;
  Database& operator=(const Database&) = delete;

  // Opens (creating when absent) and migrates. Refuses a database of another application or
  // one whose schema is newer than `migrations` (written by a newer autochaird).
  static nav::Result<std::unique_ptr<Database>> Open(const std::string& path,
                                                     const std::vector<Migration>& migrations);

  sqlite3* handle() const { return db_; }
  // Held by the stores around each of their operations, so statements of one operation never
  // interleave with another thread's on the shared connection.
  std::mutex& mutex() const { return mutex_; }
  const std::string& path() const { return path_; }
  int schema_version() const;

  // Runs SQL without results; errors name the statement's purpose.
  nav::Status Exec(const std::string& sql, const std::string& what);

 private:
  Database(sqlite3* db, std::string path) : db_(db), path_(std::move(path)) {}
  nav::Status Migrate(const std::vector<Migration>& migrations);
  nav::Result<long long> QueryInt(const std::string& sql) const;

  sqlite3* db_ = nullptr;
  std::string path_;
  mutable std::mutex mutex_;
};

}  // namespace autochair::maps
