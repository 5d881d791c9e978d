#include "nav/core/stamped.h"

#include <gtest/gtest.h>

#include "nav/core/twist.h"

namespace autochair::nav {
namespace {

TEST(StampedTest, AgeIsMeasuredFromTheCaptureTime) {
  const auto s = MakeStamped(TimeFromSeconds(10.0), Twist{0.5, 0.1});
  EXPECT_EQ(s.Age(TimeFromSeconds(10.25)), std::chrono::milliseconds(250));
  EXPECT_FALSE(s.IsOlderThan(TimeFromSeconds(10.2), std::chrono::milliseconds(200)));
  EXPECT_TRUE(s.IsOlderThan(TimeFromSeconds(10.3), std::chrono::milliseconds(200)));
  EXPECT_EQ(s.value, (Twist{0.5, 0.1}));
}

}  // namespace
}  // namespace autochair::nav
