#include "hw/driver/frame_monitor.h"

#include <gtest/gtest.h>

namespace autochair::hw {
namespace {

nav::RgbdFrame Frame(double t, std::uint16_t first_pixel) {
  nav::RgbdFrame f;
  f.stamp = nav::TimeFromSeconds(t);
  f.intrinsics.width = 4;
  f.intrinsics.height = 2;
  f.depth_mm = {first_pixel, 1000, 1000, 1000, 1200, 1200, 1200, 1200};
  return f;
}

TEST(FrameMonitorTest, NewFramesAreAccepted) {
  FrameMonitor m;
  const nav::RgbdFrame a = Frame(0.0, 1000), b = Frame(0.1, 1001);
  EXPECT_TRUE(m.Accept(a, nullptr));
  EXPECT_TRUE(m.Accept(b, &a));
  EXPECT_TRUE(m.problem().empty());
  EXPECT_EQ(m.refused(), 0u);
}

TEST(FrameMonitorTest, TheSameFrameAgainIsRefused) {
  FrameMonitor m;
  const nav::RgbdFrame a = Frame(0.5, 1000);
  ASSERT_TRUE(m.Accept(a, nullptr));
  EXPECT_FALSE(m.Accept(a, &a));
  EXPECT_FALSE(m.Accept(Frame(0.4, 1003), &a));  // older: out of order
  EXPECT_NE(m.problem().find("stamp not newer"), std::string::npos) << m.problem();
  EXPECT_EQ(m.refused(), 2u);
}

TEST(FrameMonitorTest, TheSameImageWithNewStampsIsRefusedUntilTheImageChanges) {
  FrameMonitor m;
  const nav::RgbdFrame a = Frame(0.0, 1000);
  ASSERT_TRUE(m.Accept(a, nullptr));
  for (int i = 1; i <= 3; ++i) EXPECT_FALSE(m.Accept(Frame(0.1 * i, 1000), &a));
  EXPECT_NE(m.problem().find("same image"), std::string::npos) << m.problem();
  EXPECT_NE(m.problem().find("3 frames"), std::string::npos) << m.problem();
  EXPECT_TRUE(m.Accept(Frame(0.4, 1002), &a));
  EXPECT_TRUE(m.problem().empty());
}

}  // namespace
}  // namespace autochair::hw
