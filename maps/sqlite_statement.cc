#include "maps/sqlite_statement.h"

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <ctime>

namespace autochair::maps {

Statement::Statement(sqlite3* db, const char* sql, std::string what)
    : db_(db), what_(std::move(what)) {
  if (sqlite3_prepare_v2(db_, sql, -1, &stmt_, nullptr) != SQLITE_OK) Fail();
}

Statement::~Statement() { sqlite3_finalize(stmt_); }

void Statement::Fail() {
  if (!status_.ok()) return;
  const int code = sqlite3_extended_errcode(db_);
  constraint_ = (code & 0xff) == SQLITE_CONSTRAINT;
  status_ = StorageError(db_, what_);
}

Statement& Statement::Bind(int i, std::int64_t v) {
  if (stmt_ && sqlite3_bind_int64(stmt_, i, v) != SQLITE_OK) Fail();
  return *this;
}
Statement& Statement::Bind(int i, double v) {
  if (stmt_ && sqlite3_bind_double(stmt_, i, v) != SQLITE_OK) Fail();
  return *this;
}
Statement& Statement::Bind(int i, std::string_view v) {
  if (stmt_ && sqlite3_bind_text(stmt_, i, v.data(), static_cast<int>(v.size()),
                                 SQLITE_TRANSIENT) != SQLITE_OK) {
    Fail();
  }
  return *this;
}
Statement& Statement::BindBlob(int i, std::string_view bytes) {
  if (stmt_ && sqlite3_bind_blob(stmt_, i, bytes.data(), static_cast<int>(bytes.size()),
                                 SQLITE_TRANSIENT) != SQLITE_OK) {
    Fail();
  }
  return *this;
}
Statement& Statement::BindNull(int i) {
  if (stmt_ && sqlite3_bind_null(stmt_, i) != SQLITE_OK) Fail();
  return *this;
}

bool Statement::Step() {
  if (!stmt_ || !status_.ok()) return false;
  const int rc = sqlite3_step(stmt_);
  if (rc == SQLITE_ROW) return true;
  if (rc != SQLITE_DONE) Fail();
  return false;
}

nav::Status Statement::Exec() {
  while (Step()) {
  }
  return status_;
}

std::string Statement::Text(int col) const {
  const auto* p = sqlite3_column_text(stmt_, col);
  return p ? std::string(reinterpret_cast<const char*>(p),
                         static_cast<std::size_t>(sqlite3_column_bytes(stmt_, col)))
           : std::string();
}
std::optional<std::string> Statement::OptText(int col) const {
  if (IsNull(col)) return std::nullopt;
  return Text(col);
}
std::optional<std::int64_t> Statement::OptInt(int col) const {
  if (IsNull(col)) return std::nullopt;
  return Int(col);
}
std::string Statement::Blob(int col) const {
  const void* p = sqlite3_column_blob(stmt_, col);
  const int n = sqlite3_column_bytes(stmt_, col);
  return p ? std::string(static_cast<const char*>(p), static_cast<std::size_t>(n)) : std::string();
}

namespace {

// The OS error behind the last failed I/O: the WAL's (or rollback journal's) own record, then
// the database file's, then SQLite's. sqlite3_system_errno alone is not enough: it reads errno
// after SQLite has made other calls (unlocking), so it has often been overwritten.
int LastIoErrno(sqlite3* db) {
  int e = 0;
  sqlite3_file* journal = nullptr;
  if (sqlite3_file_control(db, "main", SQLITE_FCNTL_JOURNAL_POINTER, &journal) == SQLITE_OK &&
      journal && journal->pMethods &&
      journal->pMethods->xFileControl(journal, SQLITE_FCNTL_LAST_ERRNO, &e) == SQLITE_OK && e) {
    return e;
  }
  if (sqlite3_file_control(db, "main", SQLITE_FCNTL_LAST_ERRNO, &e) == SQLITE_OK && e) return e;
  return sqlite3_system_errno(db);
}

}  // namespace

nav::Status StorageError(sqlite3* db, const std::string& what) {
  const int code = sqlite3_extended_errcode(db);
  const std::string message = sqlite3_errmsg(db);
  const char* file = sqlite3_db_filename(db, "main");
  const std::string where = file && *file ? file : "the database";
  // The OS error counts only for I/O failures: after any other error it may be stale.
  const int primary = code & 0xff;
  const bool io = primary == SQLITE_IOERR || primary == SQLITE_CANTOPEN;
  const int os_errno = io ? LastIoErrno(db) : 0;
  if (primary == SQLITE_FULL || os_errno == ENOSPC || os_errno == EDQUOT || os_errno == EFBIG) {
    return nav::Status::Error(
        "storage_full",
        "disk full: cannot " + what + ": no space left for '" + where + "' (" + message + ")");
  }
  if (primary == SQLITE_READONLY || os_errno == EROFS || os_errno == EACCES || os_errno == EPERM) {
    return nav::Status::Error("storage_read_only", "data folder is read-only: cannot " + what +
                                                       ": '" + where + "' cannot be written (" +
                                                       message + ")");
  }
  return nav::Status::Error("storage_error", "cannot " + what + ": " + message);
}

std::string NowUtc() {
  const auto now = std::chrono::system_clock::now();
  const std::time_t t = std::chrono::system_clock::to_time_t(now);
  const int ms = static_cast<int>(
      std::chrono::duration_cast<std::chrono::milliseconds>(now.time_since_epoch()).count() % 1000);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[40];
  std::snprintf(buf, sizeof buf, "%04d-%02d-%02dT%02d:%02d:%02d.%03dZ", tm.tm_year + 1900,
                tm.tm_mon + 1, tm.tm_mday, tm.tm_hour, tm.tm_min, tm.tm_sec, ms);
  return buf;
}

}  // namespace autochair::maps
