#include "nav/slam/probability_grid.h"

#include <gtest/gtest.h>

#include "nav/slam/submap.h"

namespace autochair::nav::slam {
namespace {

TEST(ProbabilityGridTest, StartsEmptyAndGrowsKeepingItsCells) {
  ProbabilityGrid grid(0.05);
  EXPECT_TRUE(grid.empty());
  grid.GrowToInclude({0, 0}, {1, 1});
  ASSERT_FALSE(grid.empty());
  const auto table = ProbabilityGrid::OddsTable(0.7, 0.1, 0.9);
  const CellIndex c = grid.geometry().WorldToCellUnchecked({0.52, 0.33});
  grid.ApplyOnce(c, table);
  grid.FinishUpdate();
  EXPECT_NEAR(grid.Probability(c), 0.7, 1e-4);
  const int width = grid.width();
  grid.GrowToInclude({-20, -3}, {0.5, 30});
  EXPECT_GT(grid.width(), width);
  const CellIndex moved = grid.geometry().WorldToCellUnchecked({0.52, 0.33});
  EXPECT_NEAR(grid.Probability(moved), 0.7, 1e-4);
  EXPECT_TRUE(grid.IsKnown(moved));
  EXPECT_FALSE(grid.IsKnown(grid.geometry().WorldToCellUnchecked({-10, 10})));
  EXPECT_EQ(grid.Probability({-5, -5}), 0.0);  // outside reads as unknown
}

TEST(ProbabilityGridTest, OddsMultiplyAndClamp) {
  const auto hit = ProbabilityGrid::OddsTable(0.6, 0.12, 0.97);
  ProbabilityGrid grid(0.1);
  grid.GrowToInclude({0, 0}, {1, 1});
  const CellIndex c{3, 3};
  double expected_odds = 1.0;
  for (int i = 0; i < 3; ++i) {
    grid.ApplyOnce(c, hit);
    grid.ApplyOnce(c, hit);  // once per update only
    grid.FinishUpdate();
    expected_odds *= 1.5;
  }
  EXPECT_NEAR(grid.Probability(c), expected_odds / (1 + expected_odds), 1e-3);
  for (int i = 0; i < 50; ++i) {
    grid.ApplyOnce(c, hit);
    grid.FinishUpdate();
  }
  EXPECT_NEAR(grid.Probability(c), 0.97, 1e-4);
}

TEST(ProbabilityGridTest, InterpolationIsBilinearWithTheRightGradient) {
  ProbabilityGrid grid(0.1);
  grid.GrowToInclude({0, 0}, {1, 1});
  const auto table = ProbabilityGrid::OddsTable(0.9, 0.1, 0.95);
  const CellIndex c = grid.geometry().WorldToCellUnchecked({0.55, 0.55});
  grid.ApplyOnce(c, table);
  grid.FinishUpdate();
  const Eigen::Vector2d centre = grid.geometry().CellCenter(c);
  EXPECT_NEAR(grid.Interpolate(centre), 0.9, 1e-4);
  // Halfway to the (unknown) neighbour on the right: half the value.
  EXPECT_NEAR(grid.Interpolate(centre + Eigen::Vector2d(0.05, 0)), 0.45, 1e-4);
  const Eigen::Vector2d p = centre + Eigen::Vector2d(0.03, -0.02);
  Eigen::Vector2d g;
  grid.Interpolate(p, &g);
  const double h = 1e-6;
  EXPECT_NEAR(g.x(), (grid.Interpolate(p + Eigen::Vector2d(h, 0)) - grid.Interpolate(p)) / h, 1e-3);
  EXPECT_NEAR(g.y(), (grid.Interpolate(p + Eigen::Vector2d(0, h)) - grid.Interpolate(p)) / h, 1e-3);
}

TEST(RangeInserterTest, HitsMarkTheirCellAndRaysClearTheWay) {
  SubmapOptions options;
  ProbabilityGrid grid(0.05);
  RangeInserter inserter(options);
  inserter.Insert({0, 0}, {{2.0, 0.02}, {2.0, 0.07}}, grid);
  const GridGeometry& g = grid.geometry();
  EXPECT_NEAR(grid.Probability(g.WorldToCellUnchecked({2.0, 0.02})), options.hit_probability, 1e-3);
  EXPECT_NEAR(grid.Probability(g.WorldToCellUnchecked({1.0, 0.02})), options.miss_probability,
              1e-3);
  EXPECT_FALSE(grid.IsKnown(g.WorldToCellUnchecked({-1.0, 0.0})));
  EXPECT_FALSE(grid.IsKnown(g.WorldToCellUnchecked({2.5, 0.02})));  // behind the wall
}

TEST(SubmapOptionsTest, Validates) {
  EXPECT_TRUE(SubmapOptions{}.Validate().ok());
  SubmapOptions bad;
  bad.min_probability = 0.47;  // above the miss probability
  EXPECT_FALSE(bad.Validate().ok());
  bad = {};
  bad.resolution = 0;
  EXPECT_NE(bad.Validate().message().find("resolution"), std::string::npos);
}

}  // namespace
}  // namespace autochair::nav::slam
