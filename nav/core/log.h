#pragma once

#include <sstream>
#include <string>
#include <string_view>

namespace autochair::nav {

enum class LogLevel { kDebug = 0, kInfo = 1, kWarning = 2, kError = 3 };

// Parses "debug", "info", "warning" or "error".
bool ParseLogLevel(std::string_view name, LogLevel* level);
std::string_view LogLevelName(LogLevel level);

// Logs go to stderr, one line per event: "<time> <level> <module>: <message>". Under systemd
// (JOURNAL_STREAM set) the line starts with the syslog priority "<N>" instead of the time, which
// journald turns into the entry's priority. Safe to call from any thread.
void SetMinLogLevel(LogLevel level);
LogLevel MinLogLevel();
void Log(LogLevel level, std::string_view module, std::string_view message);
// Formats a line without writing it (for tests and for the sink).
std::string FormatLogLine(LogLevel level, std::string_view module, std::string_view message,
                          bool journal);

// Streams a message: LOG_INFO("runtime") << "started at " << hz << " Hz";
class LogMessage {
 public:
  LogMessage(LogLevel level, std::string_view module) : level_(level), module_(module) {}
  ~LogMessage() { Log(level_, module_, stream_.str()); }
  LogMessage(const LogMessage&) = delete;
  LogMessage& operator=(const LogMessage&) = delete;
  template <typename T>
  LogMessage& operator<<(const T& v) {
    stream_ << v;
    return *this;
  }

 private:
  LogLevel level_;
  std::string_view module_;
  std::ostringstream stream_;
};

// Lets the macro's two branches both have type void.
struct LogVoidify {
  void operator&(const LogMessage&) {}
};

}  // namespace autochair::nav

// Skips formatting when the level is off; safe inside an unbraced if/else (glog's idiom).
#define AUTOCHAIR_LOG(level, module)          \
  (::autochair::nav::MinLogLevel() > (level)) \
      ? (void)0                               \
      : ::autochair::nav::LogVoidify() & ::autochair::nav::LogMessage((level), (module))
#define LOG_DEBUG(module) AUTOCHAIR_LOG(::autochair::nav::LogLevel::kDebug, module)
#define LOG_INFO(module) AUTOCHAIR_LOG(::autochair::nav::LogLevel::kInfo, module)
#define LOG_WARNING(module) AUTOCHAIR_LOG(::autochair::nav::LogLevel::kWarning, module)
#define LOG_ERROR(module) AUTOCHAIR_LOG(::autochair::nav::LogLevel::kError, module)
