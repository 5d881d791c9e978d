#include "nav/core/clock.h"

#include <gtest/gtest.h>

#include <thread>

namespace autochair::nav {
namespace {

TEST(ClockTest, ManualClockMovesOnlyWhenTold) {
  ManualClock clock(TimeFromSeconds(5.0));
  EXPECT_DOUBLE_EQ(ToSeconds(clock.Now()), 5.0);
  clock.Advance(std::chrono::milliseconds(100));
  EXPECT_DOUBLE_EQ(ToSeconds(clock.Now()), 5.1);
  clock.Set(TimeFromSeconds(7.0));
  EXPECT_DOUBLE_EQ(ToSeconds(clock.Now()), 7.0);
}

TEST(ClockTest, WallClockIsMonotonic) {
  WallClock clock;
  const Time a = clock.Now();
  std::this_thread::sleep_for(std::chrono::milliseconds(2));
  const Time b = clock.Now();
  EXPECT_GT(b, a);
  EXPECT_GE(b - a, std::chrono::milliseconds(2));
}

TEST(ClockTest, SecondsConversionsRoundTrip) {
  EXPECT_EQ(FromSeconds(0.1), std::chrono::milliseconds(100));
  EXPECT_DOUBLE_EQ(ToSeconds(FromSeconds(1.25)), 1.25);
}

}  // namespace
}  // namespace autochair::nav
