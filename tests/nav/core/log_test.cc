#include "nav/core/log.h"

#include <gtest/gtest.h>

#include <regex>

namespace autochair::nav {
namespace {

TEST(LogTest, OneLinePerEventWithLevelAndModule) {
  const std::string line = FormatLogLine(LogLevel::kWarning, "runtime", "tick\noverrun", false);
  EXPECT_TRUE(std::regex_match(
      line,
      std::regex(R"(\d{4}-\d\d-\d\dT\d\d:\d\d:\d\d\.\d{3}Z warning runtime: tick overrun\n)")))
      << line;
}

TEST(LogTest, JournalLinesCarryTheSyslogPriority) {
  EXPECT_EQ(FormatLogLine(LogLevel::kError, "http", "boom", true), "<3>error http: boom\n");
  EXPECT_EQ(FormatLogLine(LogLevel::kInfo, "main", "up", true), "<6>info main: up\n");
}

TEST(LogTest, LevelsParseByName) {
  LogLevel level = LogLevel::kInfo;
  EXPECT_TRUE(ParseLogLevel("debug", &level));
  EXPECT_EQ(level, LogLevel::kDebug);
  EXPECT_FALSE(ParseLogLevel("verbose", &level));
  EXPECT_EQ(level, LogLevel::kDebug);
}

}  // namespace
}  // namespace autochair::nav
