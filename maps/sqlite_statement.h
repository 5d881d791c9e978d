#pragma once

#include <sqlite3.h>

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "nav/core/status.h"

namespace autochair::maps {

// One prepared statement with positional binding (1-based) and typed column reads; finalized
// on destruction. Errors carry the database's message and the statement's purpose.
class Statement {
 public:
  Statement(sqlite3* db, const char* sql, std::string what);
  ~Statement();
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;

  Statement& Bind(int i, std::int64_t v);
  Statement& Bind(int i, int v) { return Bind(i, static_cast<std::int64_t>(v)); }
  Statement& Bind(int i, double v);
  Statement& Bind(int i, std::string_view v);
  Statement& Bind(int i, const char* v) { return Bind(i, std::string_view(v)); }
  Statement& Bind(int i, const std::string& v) { return Bind(i, std::string_view(v)); }
  Statement& BindBlob(int i, std::string_view bytes);
  Statement& BindNull(int i);
  template <typename T>
  Statement& Bind(int i, const std::optional<T>& v) {
    return v ? Bind(i, *v) : BindNull(i);
  }

  // Steps once: true for a row, false when done; errors land in status().
  bool Step();
  // Steps to completion (INSERT/UPDATE/DELETE) and returns the status.
  nav::Status Exec();

  std::int64_t Int(int col) const { return sqlite3_column_int64(stmt_, col); }
  double Real(int col) const { return sqlite3_column_double(stmt_, col); }
  bool IsNull(int col) const { return sqlite3_column_type(stmt_, col) == SQLITE_NULL; }
  std::string Text(int col) const;
  std::optional<std::string> OptText(int col) const;
  std::optional<std::int64_t> OptInt(int col) const;
  std::string Blob(int col) const;

  const nav::Status& status() const { return status_; }
  // True when the last failure was a UNIQUE, CHECK or foreign-key constraint.
  bool constraint_failed() const { return constraint_; }

 private:
  void Fail();

  sqlite3* db_;
  sqlite3_stmt* stmt_ = nullptr;
  std::string what_;
  nav::Status status_;
  bool constraint_ = false;
};

// The last failure on `db` as a typed error that says what and where:
//   storage_full       "disk full: cannot <what>: no space left for '<db file>' (...)": SQLite's
//                      SQLITE_FULL, or a write that failed with ENOSPC, EDQUOT or EFBIG (the
//                      file size limit);
//   storage_read_only  "data folder is read-only: cannot <what>: '<db file>' cannot be written
//                      (...)": SQLITE_READONLY, or a write or open that failed with EROFS,
//                      EACCES or EPERM;
//   storage_error      "cannot <what>: <SQLite's message>" for anything else.
nav::Status StorageError(sqlite3* db, const std::string& what);

// Current UTC time as ISO 8601 with milliseconds ("2024-05-01T12:00:00.123Z").
std::string NowUtc();

}  // namespace autochair::maps
