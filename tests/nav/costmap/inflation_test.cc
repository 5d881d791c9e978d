#include "nav/costmap/inflation.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "tests/nav/costmap/ascii_grid.h"

namespace autochair::nav::costmap {
namespace {

using test::AsciiCostmap;
using test::ToAscii;

// A map with scattered lethal and unknown cells, fixed seed.
Costmap RandomMap(int width, int height, double lethal_fraction, double unknown_fraction,
                  unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Costmap map({-1.0, 2.0}, 0.05, width, height, kFreeCost);
  for (Cost& c : map.costs()) {
    const double r = u(rng);
    c = r < lethal_fraction                      ? kLethalCost
        : r < lethal_fraction + unknown_fraction ? kNoInformation
                                                 : kFreeCost;
  }
  return map;
}

// Squared cell distance to the nearest lethal cell by looking at every cell.
std::int64_t BruteForceSquaredCells(const Costmap& map, CellIndex c) {
  std::int64_t best = -1;
  for (int y = 0; y < map.height(); ++y) {
    for (int x = 0; x < map.width(); ++x) {
      if (map.at({x, y}) != kLethalCost) continue;
      const std::int64_t d2 = std::int64_t{x - c.x} * (x - c.x) + std::int64_t{y - c.y} * (y - c.y);
      if (best < 0 || d2 < best) best = d2;
    }
  }
  return best;
}

TEST(InflationTest, ProfileHasTheDocumentedShape) {
  const InflationProfile p(InflationOptions{}, Footprint::FromChair(ChairModel{}), 0.05);
  EXPECT_EQ(p.CostAtDistance(0.0), kLethalCost);
  EXPECT_EQ(p.CostAtDistance(0.05), kInscribedCost);
  EXPECT_EQ(p.CostAtDistance(0.33), kInscribedCost);
  EXPECT_EQ(p.CostAtDistance(0.3301), kMaxGradedCost);
  EXPECT_EQ(p.CostAtDistance(0.8), 1);
  EXPECT_EQ(p.CostAtDistance(0.8001), kFreeCost);
  // Smooth: non-increasing, and no step larger than the exponential's slope allows.
  Cost previous = p.CostAtDistance(0.331);
  for (double d = 0.332; d <= 0.8; d += 0.001) {
    const Cost c = p.CostAtDistance(d);
    EXPECT_LE(c, previous) << d;
    EXPECT_LE(previous - c, 3) << d;
    previous = c;
  }
  // The exponential: halfway along the band the cost is well below the linear midpoint.
  EXPECT_LT(p.CostAtDistance(0.565), 126);
  EXPECT_GT(p.CostAtDistance(0.565), 40);
}

TEST(InflationTest, DistanceFieldAndCostsMatchBruteForce) {
  const InflationOptions options;
  const Footprint footprint = Footprint::FromChair(ChairModel{});
  for (unsigned seed : {1u, 2u, 3u}) {
    const Costmap map = RandomMap(57, 43, seed == 3 ? 0.002 : 0.02, 0.05, seed);
    const InflationProfile profile(options, footprint, map.resolution());
    const DistanceField field = ComputeDistanceField(map);
    const DistanceField bounded = ComputeDistanceField(map, 0.42);  // exact up to 9 cells
    const Costmap inflated = Inflated(map, footprint, options);
    ASSERT_TRUE(inflated.SameGeometry(map));
    for (int y = 0; y < map.height(); ++y) {
      for (int x = 0; x < map.width(); ++x) {
        const std::int64_t d2 = BruteForceSquaredCells(map, {x, y});
        ASSERT_EQ(field.SquaredCells({x, y}), d2 < 0 ? DistanceField::kFar : d2)
            << "seed " << seed << " at " << x << "," << y;
        ASSERT_EQ(bounded.SquaredCells({x, y}), d2 >= 0 && d2 <= 81 ? d2 : DistanceField::kFar)
            << "seed " << seed << " at " << x << "," << y;
        const Cost expected = CombineInflated(
            map.at({x, y}),
            d2 < 0 ? kFreeCost : profile.CostAtDistance(std::sqrt(double(d2)) * 0.05), false);
        ASSERT_EQ(inflated.at({x, y}), expected) << "seed " << seed << " at " << x << "," << y;
      }
    }
  }
}

TEST(InflationTest, EmptyMapHasNoDistancesAndNoCost) {
  const Costmap map({0, 0}, 0.05, 10, 7, kFreeCost);
  const DistanceField field = ComputeDistanceField(map);
  EXPECT_EQ(field.SquaredCells({3, 3}), DistanceField::kFar);
  EXPECT_TRUE(std::isinf(field.Distance({3, 3})));
  EXPECT_EQ(Inflated(map, Footprint{}), map);
}

TEST(InflationTest, CorridorCostIsLowestOnTheCentreLine) {
  // A 1.2 m wide corridor (24 free rows between walls) at 5 cm.
  std::string picture;
  const std::string wall(60, '#'), free(60, '.');
  picture += wall + "\n";
  for (int i = 0; i < 24; ++i) picture += free + "\n";
  picture += wall + "\n";
  const Costmap inflated = Inflated(AsciiCostmap(picture), Footprint::FromChair(ChairModel{}));
  // Rows 1..24 are free; the centre line runs between rows 12 and 13. Costs fall towards it
  // (strictly, once outside the flat inscribed band).
  for (int x = 0; x < 60; ++x) {
    for (int y = 1; y < 12; ++y) {
      const Cost below = inflated.at({x, y}), above = inflated.at({x, y + 1});
      EXPECT_GE(below, above) << x << "," << y << "\n" << ToAscii(inflated);
      if (below < kInscribedCost) {
        EXPECT_GT(below, above) << x << "," << y;
      }
      EXPECT_EQ(inflated.at({x, 25 - y}), below);  // symmetric
    }
    EXPECT_EQ(inflated.at({x, 12}), inflated.at({x, 13}));
    EXPECT_GT(inflated.at({x, 12}), kFreeCost);  // narrower than two inflation radii
    EXPECT_LT(inflated.at({x, 12}), 80);         // 0.6 m from each wall: 68
  }
}

TEST(InflationTest, DoorwayCostIsLowestInTheMiddle) {
  // A 0.9 m doorway (18 cells) in a wall: along the wall line the cheapest cells are central.
  const Costmap inflated = Inflated(AsciiCostmap("....................................\n"
                                                 "....................................\n"
                                                 "#########..................#########\n"
                                                 "....................................\n"
                                                 "....................................\n"),
                                    Footprint::FromChair(ChairModel{}));
  const int y = 2;
  for (int x = 9; x < 17; ++x) {
    const Cost here = inflated.at({x, y}), next = inflated.at({x + 1, y});
    EXPECT_GE(here, next) << x;
    if (here < kInscribedCost) {
      EXPECT_GT(here, next) << x;
    }
    EXPECT_EQ(inflated.at({35 - x, y}), here) << x;  // symmetric about the middle
  }
  EXPECT_EQ(inflated.at({17, y}), inflated.at({18, y}));
  EXPECT_LT(inflated.at({17, y}), kInscribedCost);  // 0.45 m from each jamb: passable
}

TEST(InflationTest, RearWheelDriveUsesItsSmallerInscribedRadius) {
  ChairModel rear;
  rear.footprint_center_x = 0.35;  // inscribed 0.185 m (axle to the back edge)
  Costmap map({0, 0}, 0.05, 40, 40, kFreeCost);
  map.at({20, 20}) = kLethalCost;
  const Costmap mid = Inflated(map, Footprint::FromChair(ChairModel{}));
  const Costmap rwd = Inflated(map, Footprint::FromChair(rear));
  // 0.25 m away: inside the mid-wheel chair's 0.33 m circle, outside the rear-wheel one's.
  EXPECT_EQ(mid.at({25, 20}), kInscribedCost);
  EXPECT_LT(rwd.at({25, 20}), kInscribedCost);
  EXPECT_GT(rwd.at({25, 20}), 150);
  EXPECT_EQ(rwd.at({23, 20}), kInscribedCost);  // 0.15 m
  EXPECT_EQ(rwd.at({20, 20}), kLethalCost);
}

TEST(InflationTest, CellsBelowTheCircumscribedCostAreSafeForAnyHeading) {
  // The claim planners rely on to skip footprint checks, checked on random obstacles.
  InflationOptions options;
  options.inflation_radius = 1.2;  // beyond the rear-wheel-drive chair's 0.94 m reach
  for (double center_x : {0.0, 0.35}) {
    ChairModel chair;
    chair.footprint_center_x = center_x;
    const Footprint footprint = Footprint::FromChair(chair);
    const InflationProfile profile(options, footprint, 0.05);
    ASSERT_TRUE(profile.circumscribed_within_inflation());
    ASSERT_GT(profile.circumscribed_cost(), 1);
    ASSERT_LT(profile.circumscribed_cost(), kInscribedCost);
    const Costmap map = RandomMap(160, 160, 0.0003, 0.0, 7);
    Costmap inflated;
    Inflate(map, profile, inflated);
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    int checked = 0, needed = 0;
    for (int i = 0; i < 4000; ++i) {
      const Pose2 pose(map.origin().x() + 8.0 * u(rng), map.origin().y() + 8.0 * u(rng),
                       (2 * u(rng) - 1) * std::numbers::pi);
      const Cost c = inflated.at(*inflated.WorldToCell(pose.translation()));
      if (profile.NeedsFootprintCheck(c)) {
        ++needed;
        continue;
      }
      ++checked;
      ASSERT_FALSE(FootprintInCollision(map, pose, footprint)) << pose;
    }
    EXPECT_GT(checked, 100);  // the shortcut applies somewhere
    EXPECT_GT(needed, 100);
  }
  // Too small a radius for the rear-wheel chair's reach: every cell needs the check.
  ChairModel rear;
  rear.footprint_center_x = 0.35;
  const InflationProfile small(InflationOptions{}, Footprint::FromChair(rear), 0.05);
  EXPECT_FALSE(small.circumscribed_within_inflation());
  EXPECT_TRUE(small.NeedsFootprintCheck(kFreeCost));
}

TEST(InflationTest, UnknownCellsStayUnknownUnlessInscribed) {
  Costmap map({0, 0}, 0.05, 40, 1, kNoInformation);
  map.at({0, 0}) = kLethalCost;
  InflationOptions options;
  const Footprint footprint = Footprint::FromChair(ChairModel{});
  const Costmap plain = Inflated(map, footprint, options);
  EXPECT_EQ(plain.at({3, 0}), kInscribedCost);   // 0.15 m
  EXPECT_EQ(plain.at({10, 0}), kNoInformation);  // 0.5 m: graded, but unknown wins
  EXPECT_EQ(plain.at({30, 0}), kNoInformation);
  options.inflate_unknown = true;
  const Costmap eager = Inflated(map, footprint, options);
  EXPECT_GT(eager.at({10, 0}), kFreeCost);
  EXPECT_LT(eager.at({10, 0}), kInscribedCost);
  EXPECT_EQ(eager.at({30, 0}), kNoInformation);  // beyond the radius: still unknown
}

TEST(InflationTest, HigherInputCostsSurvive) {
  Costmap map({0, 0}, 0.05, 40, 1, kFreeCost);
  map.at({0, 0}) = kLethalCost;
  map.at({12, 0}) = 200;  // e.g. a slow zone
  const Costmap inflated = Inflated(map, Footprint::FromChair(ChairModel{}));
  EXPECT_EQ(inflated.at({12, 0}), 200);
  EXPECT_LT(inflated.at({13, 0}), 200);
}

TEST(InflationTest, WindowUpdateMatchesFullInflation) {
  const Footprint footprint = Footprint::FromChair(ChairModel{});
  const InflationProfile profile(InflationOptions{}, footprint, 0.05);
  const Costmap before = RandomMap(90, 70, 0.01, 0.03, 5);
  Costmap after = before;
  // Change obstacles in a box of cells [30, 45) x [20, 32).
  std::mt19937 rng(9);
  for (int y = 20; y < 32; ++y) {
    for (int x = 30; x < 45; ++x) after.at({x, y}) = rng() % 13 == 0 ? kLethalCost : kFreeCost;
  }
  // As the layered costmap does: reset the changed box grown by the radius, then inflate it.
  Costmap master = Inflated(before, footprint);
  const int m = profile.radius_cells();
  const CellWindow window{30 - m, 20 - m, 45 + m, 32 + m};
  for (int y = window.y0; y < window.y1; ++y) {
    for (int x = window.x0; x < window.x1; ++x) master.at({x, y}) = after.at({x, y});
  }
  InflationScratch scratch;
  InflateWindow(master, window, profile, scratch);
  EXPECT_EQ(master, Inflated(after, footprint));
}

TEST(InflationTest, FootprintClearanceMeasuresTheRectangle) {
  Costmap map({-2, -2}, 0.05, 80, 80, kFreeCost);
  map.at(*map.WorldToCell({1.025, 0.025})) = kLethalCost;  // a cell centred at (1.025, 0.025)
  const DistanceField field = ComputeDistanceField(map);
  const Footprint footprint = Footprint::FromChair(ChairModel{});
  // The front edge is at x = 0.535: 0.49 m from the obstacle, within half a cell.
  EXPECT_NEAR(FootprintClearance(field, Pose2(0, 0, 0), footprint), 0.49, 0.036);
  // Side-on, the obstacle is 1.025 - 0.33 m from the side.
  EXPECT_NEAR(FootprintClearance(field, Pose2(0, 0, std::numbers::pi / 2), footprint), 0.695, 0.04);
  EXPECT_EQ(FootprintClearance(field, Pose2(0.9, 0, 0), footprint), 0.0);
  // Off the map: as asked.
  EXPECT_EQ(FootprintClearance(field, Pose2(-1.8, 0, 0), footprint), 0.0);
  EXPECT_GT(FootprintClearance(field, Pose2(-1.8, 0, 0), footprint, 5.0), 1.0);
}

TEST(InflationTest, OptionsValidate) {
  InflationOptions options;
  EXPECT_TRUE(options.Validate().ok());
  options.inflation_radius = -1;
  EXPECT_FALSE(options.Validate().ok());
}

}  // namespace
}  // namespace autochair::nav::costmap
