#include "nav/slam/carmen_log.h"

#include <gtest/gtest.h>
#include <zlib.h>

#include <cmath>
#include <numbers>

namespace autochair::nav::slam {
namespace {

// A FLASER line with n beams all at `range`.
std::string Flaser(int n, double range, double x, double stamp) {
  std::string s = "FLASER " + std::to_string(n);
  for (int i = 0; i < n; ++i) s += " " + std::to_string(range);
  s += " " + std::to_string(x) + " 2 0.5 " + std::to_string(x + 1) + " 3 -0.25 " +
       std::to_string(stamp) + " pippo " + std::to_string(stamp + 0.001);
  return s;
}

std::string Gzip(const std::string& text) {
  z_stream z{};
  EXPECT_EQ(deflateInit2(&z, 6, Z_DEFLATED, 16 + MAX_WBITS, 8, Z_DEFAULT_STRATEGY), Z_OK);
  std::string out(deflateBound(&z, text.size()) + 32, '\0');
  z.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(text.data()));
  z.avail_in = static_cast<uInt>(text.size());
  z.next_out = reinterpret_cast<Bytef*>(out.data());
  z.avail_out = static_cast<uInt>(out.size());
  EXPECT_EQ(deflate(&z, Z_FINISH), Z_STREAM_END);
  out.resize(z.total_out);
  deflateEnd(&z);
  return out;
}

const std::string kLog =
    "# message formats defined: PARAM SYNC ODOM FLASER\n"
    "PARAM robot_frontlaser_offset 0.0 nohost 0\n"
    "ODOM 0 0 0 0 0 0 0.000246 pippo 0.000246\n" +
    Flaser(180, 1.5, 0.25, 32.5) + "\n" + "NEFF 15\n" + Flaser(180, 2.0, 0.75, 33.5) + "\r\n";

TEST(CarmenLogTest, ParsesFlaserMessagesAndSkipsTheOthers) {
  auto log = ParseCarmenLog(kLog, "test.log");
  ASSERT_TRUE(log.ok()) << log.status().ToString();
  ASSERT_EQ(log->scans.size(), 2u);
  const CarmenScan& s = log->scans[0];
  EXPECT_EQ(s.line, 4);
  ASSERT_EQ(s.scan.ranges.size(), 180u);
  EXPECT_FLOAT_EQ(s.scan.ranges[17], 1.5f);
  EXPECT_NEAR(s.scan.angle_increment, std::numbers::pi / 180, 1e-12);
  // 180 beams one degree apart from -90 deg.
  EXPECT_NEAR(s.scan.angle_min, -std::numbers::pi / 2, 1e-12);
  EXPECT_NEAR(s.pose.x(), 0.25, 1e-9);
  EXPECT_NEAR(s.pose.y(), 2.0, 1e-9);
  EXPECT_NEAR(s.pose.yaw(), 0.5, 1e-9);
  EXPECT_NEAR(s.odom_pose.x(), 1.25, 1e-9);
  EXPECT_NEAR(s.odom_pose.yaw(), -0.25, 1e-9);
  EXPECT_NEAR(s.scan.stamp_s, 32.5, 1e-9);
  EXPECT_EQ(log->scans[1].line, 6);  // a CRLF line ending is fine
  EXPECT_NEAR(log->scans[1].scan.stamp_s, 33.5, 1e-9);
}

TEST(CarmenLogTest, GzipAndPlainGiveTheSameLog) {
  ASSERT_TRUE(IsGzip(Gzip(kLog)));
  ASSERT_FALSE(IsGzip(kLog));
  auto plain = ParseCarmenLog(kLog, "a.log");
  auto packed = ParseCarmenLog(Gzip(kLog), "a.log.gz");
  ASSERT_TRUE(plain.ok() && packed.ok()) << packed.status().ToString();
  ASSERT_EQ(packed->scans.size(), plain->scans.size());
  EXPECT_EQ(packed->scans[1].scan.ranges, plain->scans[1].scan.ranges);
  EXPECT_EQ(packed->scans[1].pose, plain->scans[1].pose);
  // Concatenated gzip members (what `cat a.gz b.gz` makes) read as one log.
  auto twice = ParseCarmenLog(Gzip(kLog) + Gzip(kLog), "twice.log.gz");
  ASSERT_TRUE(twice.ok()) << twice.status().ToString();
  EXPECT_EQ(twice->scans.size(), 4u);
}

TEST(CarmenLogTest, TheOptionalHostAndLoggerTimeMayBeMissing) {
  std::string line = "FLASER 3 1 2 3 0 0 0 0 0 0 12.5";
  auto log = ParseCarmenLog(line, "short.log");
  ASSERT_TRUE(log.ok()) << log.status().ToString();
  EXPECT_NEAR(log->scans[0].scan.stamp_s, 12.5, 1e-12);
}

// Each malformed line is an error naming the file, the line and what is wrong.
struct BadLine {
  std::string line;
  std::string expected;  // part of the message
};

class CarmenBadLineTest : public ::testing::TestWithParam<BadLine> {};

TEST_P(CarmenBadLineTest, IsATypedErrorNamingFileAndLine) {
  const std::string text = Flaser(4, 1.0, 0, 1) + "\nODOM 0 0 0\n" + GetParam().line + "\n";
  auto log = ParseCarmenLog(text, "bad.log");
  ASSERT_FALSE(log.ok());
  EXPECT_EQ(log.status().code(), "bad_log");
  EXPECT_NE(log.status().message().find("bad.log:3: "), std::string::npos)
      << log.status().message();
  EXPECT_NE(log.status().message().find(GetParam().expected), std::string::npos)
      << log.status().message();
}

INSTANTIATE_TEST_SUITE_P(
    Lines, CarmenBadLineTest,
    ::testing::Values(BadLine{"FLASER", "no beam count"},
                      BadLine{"FLASER abc 1 2", "beam count 'abc'"},
                      BadLine{"FLASER -3 1 2", "beam count '-3'"},
                      BadLine{"FLASER 99999999 1", "beam count"},
                      BadLine{"FLASER 3 1 2 3 0 0 0 0 0", "at least 12 fields, the line has 10"},
                      BadLine{"FLASER 3 1 x 3 0 0 0 0 0 0 1 h 1", "range 2 'x'"},
                      BadLine{"FLASER 3 1 -2 3 0 0 0 0 0 0 1 h 1", "range 2 '-2'"},
                      BadLine{"FLASER 3 1 2 3 0 nan 0 0 0 0 1 h 1", "y 'nan'"},
                      BadLine{"FLASER 3 1 2 3 0 0 0 0 0 0 1e999 h 1", "ipc_timestamp"},
                      BadLine{"FLASER 3 1 2 3 0 0 0.5q 0 0 0 1 h 1", "theta '0.5q'"}));

TEST(CarmenLogTest, CorruptOrTruncatedGzipIsAnError) {
  std::string packed = Gzip(kLog);
  auto truncated = ParseCarmenLog(packed.substr(0, packed.size() / 2), "cut.log.gz");
  ASSERT_FALSE(truncated.ok());
  EXPECT_EQ(truncated.status().code(), "bad_log");
  EXPECT_NE(truncated.status().message().find("cut.log.gz"), std::string::npos);
  packed[packed.size() / 2] ^= 0x5a;
  packed[packed.size() / 2 + 1] ^= 0x33;
  EXPECT_FALSE(ParseCarmenLog(packed, "flipped.log.gz").ok());
}

TEST(CarmenLogTest, ALogWithoutScansIsAnError) {
  auto log = ParseCarmenLog("ODOM 0 0 0 0 0 0 1 h 1\n", "odom-only.log");
  ASSERT_FALSE(log.ok());
  EXPECT_NE(log.status().message().find("odom-only.log: no FLASER"), std::string::npos);
  EXPECT_FALSE(ParseCarmenLog("", "empty.log").ok());
}

TEST(CarmenLogTest, OtherMessagesStartingWithFlaserAreSkipped) {
  auto log = ParseCarmenLog("FLASERX 1 2 3\n" + Flaser(2, 1, 0, 1), "x.log");
  ASSERT_TRUE(log.ok()) << log.status().ToString();
  EXPECT_EQ(log->scans.size(), 1u);
}

}  // namespace
}  // namespace autochair::nav::slam
