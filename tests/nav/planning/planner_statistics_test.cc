// Randomised checks over fixed seeds (OMPL style): on random maps, every pair the plain
// Dijkstra connects is solved, no path ever puts the chair on an obstacle, and the paths are
// about as short as Dijkstra's.
#include <gtest/gtest.h>

#include <random>

#include "nav/planning/global_planner.h"
#include "tests/nav/planning/ascii_map.h"
#include "tests/nav/planning/reference_dijkstra.h"

namespace autochair::nav::planning {
namespace {

using costmap::Costmap;

void FillBox(Costmap& map, double x0, double y0, double x1, double y1) {
  const CellIndex a = map.WorldToCellUnchecked({x0, y0});
  const CellIndex b = map.WorldToCellUnchecked({x1 - 1e-9, y1 - 1e-9});
  for (int y = std::max(a.y, 0); y <= std::min(b.y, map.height() - 1); ++y) {
    for (int x = std::max(a.x, 0); x <= std::min(b.x, map.width() - 1); ++x) {
      map.at({x, y}) = costmap::kLethalCost;
    }
  }
}

// A 16 m × 12 m walled map of 0.4 m pillars on a 1.6 m lattice (so 1.2 m gaps), some missing,
// some pairs joined by walls: every gap is either wide enough for the chair or closed, so the
// plain Dijkstra's answer is the right one for the rectangle too.
Costmap LatticeMap(std::uint32_t seed) {
  std::mt19937 rng(seed);
  Costmap map(Eigen::Vector2d::Zero(), 0.05, 320, 240, costmap::kFreeCost);
  FillBox(map, 0, 0, 16, 0.1);
  FillBox(map, 0, 11.9, 16, 12);
  FillBox(map, 0, 0, 0.1, 12);
  FillBox(map, 15.9, 0, 16, 12);
  constexpr int kNx = 9, kNy = 6;
  bool present[kNx][kNy];
  for (auto& column : present) {
    for (bool& p : column) p = rng() % 100 < 75;
  }
  for (int i = 0; i < kNx; ++i) {
    for (int j = 0; j < kNy; ++j) {
      if (!present[i][j]) continue;
      const double x = 1.3 + 1.6 * i, y = 1.3 + 1.6 * j;
      FillBox(map, x, y, x + 0.4, y + 0.4);
      if (i + 1 < kNx && present[i + 1][j] && rng() % 100 < 35) FillBox(map, x, y, x + 2, y + 0.4);
      if (j + 1 < kNy && present[i][j + 1] && rng() % 100 < 35) FillBox(map, x, y, x + 0.4, y + 2);
    }
  }
  costmap::Inflate(map, testing::DefaultProfile(), map);
  return map;
}

// A random pose whose cell needs no footprint check (the chair fits there at any heading).
Pose2 RandomOpenPose(const Costmap& map, std::mt19937& rng) {
  const costmap::Cost open_below = testing::DefaultProfile().circumscribed_cost();
  std::uniform_real_distribution<double> ux(0, map.width_m()), uy(0, map.height_m()),
      yaw(-3.14, 3.14);
  while (true) {
    const Eigen::Vector2d p(ux(rng), uy(rng));
    if (map.at(*map.WorldToCell(p)) < open_below) return Pose2(p.x(), p.y(), yaw(rng));
  }
}

void ExpectPathFree(const Costmap& map, const Path& path) {
  for (const Pose2& p : path.poses) {
    ASSERT_FALSE(costmap::IsInCollision(map.at(*map.WorldToCell(p.translation())))) << p;
    ASSERT_FALSE(costmap::FootprintInCollision(map, p, testing::DefaultFootprint())) << p;
  }
}

TEST(PlannerStatisticsTest, SolvesEveryPairDijkstraConnects) {
  testing::ReferenceDijkstra dijkstra;
  GlobalPlanner planner({}, testing::DefaultFootprint(), testing::DefaultProfile());
  int feasible = 0, solved = 0;
  double ratio_sum = 0;
  for (std::uint32_t seed : {11u, 12u}) {
    const Costmap map = LatticeMap(seed);
    std::mt19937 rng(seed * 7919);
    for (int pair = 0; pair < 50; ++pair) {
      const Pose2 start = RandomOpenPose(map, rng), goal = RandomOpenPose(map, rng);
      const auto ref = dijkstra.Search(map, *map.WorldToCell(start.translation()),
                                       *map.WorldToCell(goal.translation()));
      const PlanResult r = planner.Plan(map, start, goal);
      if (!ref.found) {
        EXPECT_EQ(r.status.code(), kNoPath) << "seed " << seed << " pair " << pair;
        continue;
      }
      ++feasible;
      EXPECT_TRUE(r.ok()) << "seed " << seed << " pair " << pair << ": " << r.status.ToString();
      if (!r.ok()) continue;
      ++solved;
      ratio_sum += r.path.length / std::max(ref.length, 0.05);
      ExpectPathFree(map, r.path);
    }
  }
  EXPECT_EQ(solved, feasible);
  EXPECT_GE(feasible, 60) << "the maps should mostly connect";
  EXPECT_LE(ratio_sum / std::max(solved, 1), 1.10);
}

// Clutter: random small boxes, many gaps narrower than the chair. Whatever is solved must be
// collision-free pose by pose, smoothed or not, and nothing Dijkstra cannot connect is solved.
TEST(PlannerStatisticsTest, SmoothingNeverCollidesInClutter) {
  testing::ReferenceDijkstra dijkstra;
  GlobalPlannerOptions raw_options;
  raw_options.smooth = false;
  GlobalPlanner smoothed({}, testing::DefaultFootprint(), testing::DefaultProfile());
  GlobalPlanner raw(raw_options, testing::DefaultFootprint(), testing::DefaultProfile());
  int solved = 0;
  for (std::uint32_t seed : {3u, 4u, 5u}) {
    std::mt19937 rng(seed);
    Costmap map(Eigen::Vector2d::Zero(), 0.05, 200, 160, costmap::kFreeCost);
    std::uniform_real_distribution<double> ux(0, 10), uy(0, 8), size(0.05, 0.5);
    for (int k = 0; k < 45; ++k) {
      const double x = ux(rng), y = uy(rng);
      FillBox(map, x, y, x + size(rng), y + size(rng));
    }
    costmap::Inflate(map, testing::DefaultProfile(), map);
    for (int pair = 0; pair < 20; ++pair) {
      const Pose2 start = RandomOpenPose(map, rng), goal = RandomOpenPose(map, rng);
      const auto ref = dijkstra.Search(map, *map.WorldToCell(start.translation()),
                                       *map.WorldToCell(goal.translation()));
      for (GlobalPlanner* planner : {&smoothed, &raw}) {
        const PlanResult r = planner->Plan(map, start, goal);
        if (!r.ok()) continue;
        EXPECT_TRUE(ref.found);
        ++solved;
        ExpectPathFree(map, r.path);
      }
    }
  }
  EXPECT_GE(solved, 40);
}

}  // namespace
}  // namespace autochair::nav::planning
