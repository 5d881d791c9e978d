#include "nav/planning/path_smoothing.h"

#include <gtest/gtest.h>

#include <cmath>

#include "tests/nav/planning/ascii_map.h"

namespace autochair::nav::planning {
namespace {

using costmap::Costmap;

// The largest turn between consecutive segments, rad.
double SharpestTurn(const Polyline& p) {
  double worst = 0;
  for (std::size_t i = 1; i + 1 < p.size(); ++i) {
    const Eigen::Vector2d a = p[i] - p[i - 1], b = p[i + 1] - p[i];
    worst = std::max(worst, std::abs(std::atan2(a.x() * b.y() - a.y() * b.x(), a.dot(b))));
  }
  return worst;
}

TEST(ResampleTest, KeepsVerticesAndSpacing) {
  const Polyline corner = {{0, 0}, {1, 0}, {1, 0.55}};
  const Polyline r = Resample(corner, 0.2);
  ASSERT_GE(r.size(), 9u);
  EXPECT_EQ(r.front(), corner.front());
  EXPECT_EQ(r.back(), corner.back());
  bool has_corner = false;
  for (std::size_t i = 0; i < r.size(); ++i) {
    has_corner |= r[i] == corner[1];
    if (i > 0) {
      EXPECT_LE((r[i] - r[i - 1]).norm(), 0.2 + 1e-12);
    }
  }
  EXPECT_TRUE(has_corner);
  EXPECT_EQ(Resample({{1, 1}}, 0.1).size(), 1u);
}

TEST(SmoothPolylineTest, RoundsCornersAndKeepsEndsAndPins) {
  const Polyline corner = Resample({{0, 0}, {2, 0}, {2, 2}}, 0.1);
  const Polyline smooth = SmoothPolyline(corner, 60, 0.3, 0.1, {});
  EXPECT_EQ(smooth.front(), corner.front());
  EXPECT_EQ(smooth.back(), corner.back());
  EXPECT_NEAR(SharpestTurn(corner), M_PI / 2, 1e-9);
  EXPECT_LT(SharpestTurn(smooth), 0.6);
  std::vector<bool> pinned(corner.size(), false);
  const std::size_t middle = corner.size() / 2;
  pinned[middle] = true;
  EXPECT_EQ(SmoothPolyline(corner, 60, 0.3, 0.1, pinned)[middle], corner[middle]);
  EXPECT_EQ(SmoothPolyline(corner, 0, 0.3, 0.1, {}), corner);
}

TEST(PosesAlongTest, HeadingsAlongTheCurve) {
  const std::vector<Pose2> poses = PosesAlong({{0, 0}, {1, 0}, {2, 1}, {2, 2}}, 0.5, -1.0);
  ASSERT_EQ(poses.size(), 4u);
  EXPECT_DOUBLE_EQ(poses[0].yaw(), 0.5);
  EXPECT_NEAR(poses[1].yaw(), std::atan2(1, 2), 1e-12);
  EXPECT_NEAR(poses[2].yaw(), std::atan2(2, 1), 1e-12);
  EXPECT_DOUBLE_EQ(poses[3].yaw(), -1.0);
}

class ShortcutTest : public ::testing::Test {
 protected:
  // An L-shaped corridor: 1.5 m wide, 0.1 m per character.
  ShortcutTest()
      : map_(testing::InflatedAscii({
            "##############################", "#...............##############",
            "#...............##############", "#...............##############",
            "#...............##############", "#...............##############",
            "#...............##############", "#...............##############",
            "#...............##############", "#...............##############",
            "#...............##############", "#...............##############",
            "#...............##############", "#...............##############",
            "#...............##############", "#............................#",
            "#............................#", "#............................#",
            "#............................#", "#............................#",
            "#............................#", "#............................#",
            "#............................#", "#............................#",
            "#............................#", "#............................#",
            "#............................#", "#............................#",
            "#............................#", "##############################",
        })),
        model_({}, testing::DefaultFootprint(), testing::DefaultProfile()) {
    model_.Reset(map_);
  }

  // A staircase grid path through cell centres from a to b (x first, then y), with its costs.
  void GridPath(CellIndex a, CellIndex b, Polyline* points, std::vector<double>* cost) {
    CellIndex c = a;
    double g = 0;
    points->push_back(map_.CellCenter(c));
    cost->push_back(0);
    while (!(c == b)) {
      if (c.x != b.x) {
        c.x += c.x < b.x ? 1 : -1;
      } else {
        c.y += c.y < b.y ? 1 : -1;
      }
      g += map_.resolution() * model_.MultiplierAt(map_.Index(c));
      points->push_back(map_.CellCenter(c));
      cost->push_back(g);
    }
  }

  Costmap map_;
  CostModel model_;
};

TEST_F(ShortcutTest, StraightRunCollapsesToAFewSegments) {
  Polyline points;
  std::vector<double> cost;
  GridPath({14, 10}, {44, 10}, &points, &cost);  // 1.5 m along the lower corridor
  const Polyline out = ShortcutPath(points, cost, model_, 0.05);
  EXPECT_EQ(out.size(), 2u);
  EXPECT_EQ(out.front(), points.front());
  EXPECT_EQ(out.back(), points.back());
}

TEST_F(ShortcutTest, NeverCutsTheInsideCorner) {
  // From the upper corridor down and along the lower one: the direct line crosses the wall.
  Polyline points;
  std::vector<double> cost;
  GridPath({15, 44}, {15, 12}, &points, &cost);
  Polyline second;
  std::vector<double> second_cost;
  GridPath({15, 12}, {44, 12}, &second, &second_cost);
  for (std::size_t i = 1; i < second.size(); ++i) {
    points.push_back(second[i]);
    cost.push_back(cost.back() + second_cost[i]);
  }
  const Polyline out = ShortcutPath(points, cost, model_, 0.05);
  ASSERT_GE(out.size(), 3u);
  for (std::size_t i = 1; i < out.size(); ++i) {
    EXPECT_TRUE(model_.SegmentCost(out[i - 1], out[i], true).has_value()) << i;
  }
  double total = 0;
  for (std::size_t i = 1; i < out.size(); ++i)
    total += *model_.SegmentCost(out[i - 1], out[i], false);
  EXPECT_LE(total, cost.back() * 1.05 + 1e-9) << "a shortcut never costs much more";
}

}  // namespace
}  // namespace autochair::nav::planning
