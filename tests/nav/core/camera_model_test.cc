#include "nav/core/camera_model.h"

#include <gtest/gtest.h>

#include <cmath>

#include "nav/core/angle.h"

namespace autochair::nav {
namespace {

TEST(CameraModelTest, DefaultMountLooksForwardAndDown) {
  const Eigen::Isometry3d t = CameraMount{}.base_T_camera();
  EXPECT_TRUE(t.translation().isApprox(Eigen::Vector3d(0.30, 0, 1.20)));
  const Eigen::Vector3d view = t.linear() * Eigen::Vector3d::UnitZ();
  EXPECT_NEAR(view.x(), std::cos(DegToRad(25)), 1e-12);
  EXPECT_NEAR(view.z(), -std::sin(DegToRad(25)), 1e-12);
  EXPECT_NEAR(view.y(), 0.0, 1e-12);
  // Image x (right) is the chair's right (-y); image y (down) points down and forward.
  EXPECT_TRUE((t.linear() * Eigen::Vector3d::UnitX()).isApprox(Eigen::Vector3d(0, -1, 0)));
  EXPECT_LT((t.linear() * Eigen::Vector3d::UnitY()).z(), 0.0);
}

TEST(CameraModelTest, TheOpticalAxisMeetsTheFloorWhereGeometrySays) {
  const Eigen::Isometry3d t = CameraMount{}.base_T_camera();
  const Eigen::Vector3d o = t.translation();
  const Eigen::Vector3d d = t.linear() * Eigen::Vector3d::UnitZ();
  const double s = -o.z() / d.z();
  EXPECT_NEAR((o + s * d).x(), 0.30 + 1.20 / std::tan(DegToRad(25)), 1e-9);
}

TEST(CameraModelTest, YawTurnsTheViewLeft) {
  CameraMount m;
  m.pitch_deg = 0;
  m.yaw_deg = 90;
  const Eigen::Vector3d view = m.base_T_camera().linear() * Eigen::Vector3d::UnitZ();
  EXPECT_TRUE(view.isApprox(Eigen::Vector3d(0, 1, 0)));
}

}  // namespace
}  // namespace autochair::nav
