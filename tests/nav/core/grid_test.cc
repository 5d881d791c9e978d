#include "nav/core/grid.h"

#include <gtest/gtest.h>

#include <limits>

namespace autochair::nav {
namespace {

TEST(GridTest, WorldAndCellRoundTrip) {
  Grid g(Eigen::Vector2d(-1.0, -2.0), 0.05, 40, 20, kCellFree);
  EXPECT_EQ(g.cells().size(), 800u);
  EXPECT_DOUBLE_EQ(g.width_m(), 2.0);
  for (int y = 0; y < g.height(); ++y) {
    for (int x = 0; x < g.width(); ++x) {
      const auto c = g.WorldToCell(g.CellCenter({x, y}));
      ASSERT_TRUE(c.has_value());
      EXPECT_EQ(*c, (CellIndex{x, y}));
    }
  }
}

TEST(GridTest, OriginIsTheLowerLeftCornerOfCellZero) {
  Grid g(Eigen::Vector2d(1.0, 1.0), 0.5, 4, 4);
  EXPECT_EQ(*g.WorldToCell({1.0, 1.0}), (CellIndex{0, 0}));
  EXPECT_EQ(*g.WorldToCell({1.49, 2.51}), (CellIndex{0, 3}));
  EXPECT_FALSE(g.WorldToCell({0.99, 1.0}).has_value());
  EXPECT_FALSE(g.WorldToCell({3.0, 1.0}).has_value());  // right edge is outside
  EXPECT_EQ(g.WorldToCellUnchecked({0.4, 0.9}), (CellIndex{-2, -1}));
}

TEST(GridTest, NonFiniteAndFarPointsAreOutside) {
  Grid g(Eigen::Vector2d::Zero(), 0.05, 10, 10);
  EXPECT_FALSE(g.WorldToCell({std::numeric_limits<double>::quiet_NaN(), 0.1}).has_value());
  EXPECT_FALSE(g.WorldToCell({std::numeric_limits<double>::infinity(), 0.1}).has_value());
  EXPECT_FALSE(g.WorldToCell({1e300, 0.1}).has_value());
}

TEST(GridTest, CellsAreRowMajorFromTheBottomRow) {
  Grid g(Eigen::Vector2d::Zero(), 1.0, 3, 2, kCellUnknown);
  g.at({2, 1}) = kCellOccupied;
  EXPECT_EQ(g.cells()[5], kCellOccupied);
  EXPECT_EQ(g.ValueOr({3, 0}, kCellOccupied), kCellOccupied);
  EXPECT_EQ(g.ValueOr({0, 0}), kCellUnknown);
}

}  // namespace
}  // namespace autochair::nav
