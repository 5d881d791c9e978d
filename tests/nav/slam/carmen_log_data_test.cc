// The shared CARMEN logs parse (skipped when ../shared/data is absent).
#include <gtest/gtest.h>

#include <filesystem>

#include "nav/slam/carmen_log.h"
#include "tests/nav/slam/carmen_file.h"

namespace autochair::nav::slam {
namespace {

const std::string kCarmen = std::string(AUTOCHAIR_SHARED_DATA_DIR) + "/carmen/";

TEST(CarmenLogDataTest, TheSharedLogsParse) {
  if (!std::filesystem::exists(kCarmen)) GTEST_SKIP() << "no shared data at " << kCarmen;
  for (const char* name :
       {"intel-corrected.log.gz", "aces-corrected.log.gz", "freiburg-079-corrected.log.gz"}) {
    SCOPED_TRACE(name);
    auto log = testing::LoadCarmenLogFile(kCarmen + name);
    ASSERT_TRUE(log.ok()) << log.status().ToString();
    ASSERT_GT(log->scans.size(), 400u);
    // Intel and ACES: 180 beams; Freiburg 079: 360 (half-degree steps over the same 180 deg).
    const std::size_t beams = log->scans.front().scan.ranges.size();
    EXPECT_TRUE(beams == 180u || beams == 360u) << beams;
    for (const CarmenScan& s : log->scans) ASSERT_EQ(s.scan.ranges.size(), beams);
    // The corrected logs keep the scans in driving order; their clocks may step back a little.
    EXPECT_GT(log->scans.back().scan.stamp_s - log->scans.front().scan.stamp_s, 600.0);
  }
}

TEST(CarmenLogDataTest, AMissingFileIsAnError) {
  auto log = testing::LoadCarmenLogFile("/nonexistent/x.log.gz");
  ASSERT_FALSE(log.ok());
  EXPECT_EQ(log.status().code(), "not_found");
}

}  // namespace
}  // namespace autochair::nav::slam
