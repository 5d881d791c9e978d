// The WebSocket topics' JSON, from hand-made snapshots.
#include "server/api/telemetry.h"

#include <gtest/gtest.h>

namespace autochair::server::api {
namespace {

TEST(TelemetryTest, ObstaclesAreDiscsWithVelocityAndThinnedPoints) {
  Snapshot snap;
  nav::MovingObstacle person;
  person.position = {1.234, -2.346};
  person.velocity = {0.5, -0.254};
  person.radius = 0.3;
  person.stamp = nav::Time(std::chrono::milliseconds(1500));
  snap.state.nav.moving_obstacles = {person};
  auto points = std::make_shared<std::vector<Eigen::Vector2d>>();
  for (int i = 0; i < 5000; ++i) points->emplace_back(0.001 * i, 2.0);
  snap.state.nav.obstacle_points = points;

  const nlohmann::json j = ObstaclesMessage(snap);
  ASSERT_EQ(j["moving"].size(), 1u);
  const auto& m = j["moving"][0];
  EXPECT_DOUBLE_EQ(m["x"].get<double>(), 1.23);
  EXPECT_DOUBLE_EQ(m["y"].get<double>(), -2.35);
  EXPECT_DOUBLE_EQ(m["vx"].get<double>(), 0.5);
  EXPECT_DOUBLE_EQ(m["vy"].get<double>(), -0.25);
  EXPECT_DOUBLE_EQ(m["radius"].get<double>(), 0.3);
  EXPECT_DOUBLE_EQ(m["stamp"].get<double>(), 1.5);
  // 5000 points, every third sent: the whole extent, never more than the cap.
  EXPECT_EQ(j["points_total"], 5000);
  EXPECT_LE(j["points"].size(), kMaxObstaclePoints);
  EXPECT_GE(j["points"].size(), kMaxObstaclePoints / 2);
  EXPECT_DOUBLE_EQ(j["points"][0][0].get<double>(), 0.0);
  EXPECT_GT(j["points"].back()[0].get<double>(), 4.9);
  EXPECT_DOUBLE_EQ(j["points"][0][1].get<double>(), 2.0);
}

TEST(TelemetryTest, NoObstaclesIsEmptyListsNotNull) {
  const nlohmann::json j = ObstaclesMessage(Snapshot{});
  EXPECT_TRUE(j["moving"].is_array() && j["moving"].empty());
  EXPECT_TRUE(j["points"].is_array() && j["points"].empty());
  EXPECT_EQ(j["points_total"], 0);
  EXPECT_TRUE(j.contains("t"));
}

TEST(TelemetryTest, DoorHasBothPostsAndItsWidth) {
  Snapshot snap;
  EXPECT_TRUE(DoorMessage(snap)["door"].is_null());
  DoorStatus& d = snap.state.nav.door;
  d.phase = "aligning";
  d.found = true;
  d.left = {2.0, 1.45};
  d.right = {2.0, 0.55};
  d.width_m = 0.9;
  const nlohmann::json j = DoorMessage(snap);
  EXPECT_EQ(j["phase"], "aligning");
  EXPECT_EQ(j["door"]["left"], nlohmann::json({2.0, 1.45}));
  EXPECT_EQ(j["door"]["right"], nlohmann::json({2.0, 0.55}));
  EXPECT_DOUBLE_EQ(j["door"]["width_m"].get<double>(), 0.9);
}

}  // namespace
}  // namespace autochair::server::api
