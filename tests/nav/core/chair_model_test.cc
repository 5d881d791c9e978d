#include "nav/core/chair_model.h"

#include <gtest/gtest.h>

#include <cmath>

namespace autochair::nav {
namespace {

TEST(ChairModelTest, MidWheelDriveRadii) {
  ChairModel c;
  EXPECT_DOUBLE_EQ(c.InscribedRadius(), 0.33);
  EXPECT_DOUBLE_EQ(c.CircumscribedRadius(), std::hypot(0.535, 0.33));
  EXPECT_NEAR(c.metres_per_tick() * 4096, 2 * M_PI * 0.17, 1e-12);
}

TEST(ChairModelTest, RearWheelDriveSwingsWider) {
  ChairModel c;
  c.footprint_center_x = 0.35;
  EXPECT_NEAR(c.InscribedRadius(), 0.185, 1e-12);  // the rear edge is 0.185 m behind the axle
  EXPECT_NEAR(c.CircumscribedRadius(), std::hypot(0.885, 0.33), 1e-12);
  const auto corners = c.FootprintCorners();
  EXPECT_NEAR(corners[0].x(), 0.885, 1e-12);
  EXPECT_NEAR(corners[1].x(), -0.185, 1e-12);
}

}  // namespace
}  // namespace autochair::nav
