// The search's rectangle awareness: the cost model's per-heading stencils agree with
// FootprintInCollision, the coarse heuristic does not lure the search through doorways the
// chair's centre passes but its rectangle does not, and such doorways fail fast.
#include <gtest/gtest.h>

#include <numbers>
#include <random>

#include "nav/planning/global_planner.h"
#include "tests/nav/planning/ascii_map.h"
#include "tests/nav/planning/rectangle_reachability.h"
#include "tests/nav/planning/reference_dijkstra.h"

namespace autochair::nav::planning {
namespace {

using costmap::Costmap;
using testing::DefaultFootprint;
using testing::DefaultProfile;

void FillCells(Costmap& map, int x0, int y0, int x1, int y1) {
  for (int y = std::max(y0, 0); y <= std::min(y1, map.height() - 1); ++y) {
    for (int x = std::max(x0, 0); x <= std::min(x1, map.width() - 1); ++x) {
      map.at({x, y}) = costmap::kLethalCost;
    }
  }
}

// A 12 m × 6 m walled map (0.05 m cells) with a two-cell wall at x = 6 m from the bottom to
// y = 5 m (open above), pierced at y = 1 m by a gap of 13 cells: its middle cell is 0.35 m from
// both jambs, outside the inscribed radius (0.33 m), so the chair's centre and the reference
// Dijkstra pass; but the rectangle grown by FootprintCost's half-cell rim is 0.355 m wide on each
// side, so the chair fits there at no heading.
Costmap PinchedWall(bool open_above = true) {
  Costmap map(Eigen::Vector2d::Zero(), 0.05, 240, 120, costmap::kFreeCost);
  FillCells(map, 0, 0, 239, 1);
  FillCells(map, 0, 118, 239, 119);
  FillCells(map, 0, 0, 1, 119);
  FillCells(map, 238, 0, 239, 119);
  FillCells(map, 120, 0, 121, open_above ? 99 : 119);
  for (int y = 14; y < 27; ++y) map.at({120, y}) = map.at({121, y}) = costmap::kFreeCost;
  costmap::Inflate(map, DefaultProfile(), map);
  return map;
}

TEST(GridSearchTest, StencilChecksAgreeWithTheFootprint) {
  // Clutter near the map's edges too, where the stencil does not fit and the check falls back.
  std::mt19937 rng(17);
  Costmap map(Eigen::Vector2d::Zero(), 0.05, 120, 100, costmap::kFreeCost);
  std::uniform_int_distribution<int> ux(-5, 124), uy(-5, 104), size(0, 8);
  for (int k = 0; k < 40; ++k) {
    const int x = ux(rng), y = uy(rng);
    FillCells(map, x, y, x + size(rng), y + size(rng));
  }
  costmap::Inflate(map, DefaultProfile(), map);
  CostModel model({}, DefaultFootprint(), DefaultProfile());
  model.Reset(map);
  int fits = 0, refused = 0;
  for (std::size_t i = 0; i < map.costs().size(); ++i) {
    if (model.MultiplierAt(i) == CostModel::kBlocked) continue;
    const Eigen::Vector2d c = map.CellCenter(map.IndexToCell(i));
    auto collides = [&](int cls) {
      const double yaw = cls * 2 * std::numbers::pi / CostModel::kHeadingClasses;
      return costmap::FootprintInCollision(map, Pose2(c.x(), c.y(), yaw), DefaultFootprint());
    };
    for (int m = 0; m < 8; ++m) {
      const int heading = model.EntryHeading(i, m);
      if (heading >= 0) {
        ++fits;
        EXPECT_FALSE(collides(heading)) << "cell " << i << " move " << m;
        EXPECT_LE(std::abs((heading - 2 * m + 24) % 16 - 8), 8);
      } else {
        ++refused;
        for (int d : {-1, 0, 1}) {
          EXPECT_TRUE(collides((2 * m + d + 16) % 16)) << "cell " << i;
        }
      }
    }
  }
  EXPECT_GT(fits, 1000);
  EXPECT_GT(refused, 100);
}

TEST(GridSearchTest, ADoorwayOnlyTheCentrePassesFailsAtOnce) {
  const Costmap map = PinchedWall(/*open_above=*/false);
  const Pose2 start(9.0, 3.0, 0.0), goal(3.0, 1.0, 0.0);
  testing::ReferenceDijkstra dijkstra;
  ASSERT_TRUE(
      dijkstra
          .Search(map, *map.WorldToCell(start.translation()), *map.WorldToCell(goal.translation()))
          .found)
      << "the fixture's gap should pass the inscribed circle";
  const testing::RectangleReachability reach(map, DefaultFootprint(), DefaultProfile());
  EXPECT_FALSE(reach.Connected(start, goal));
  GlobalPlanner planner({}, DefaultFootprint(), DefaultProfile());
  const PlanResult r = planner.Plan(map, start, goal);
  EXPECT_EQ(r.status.code(), kNoPath);
  // Without seeing the pinch, the search expands the whole right half (some 15000 cells).
  EXPECT_LT(r.stats.expansions, 1000);
}

TEST(GridSearchTest, ADoorwayOnlyTheCentrePassesDoesNotLureTheSearch) {
  const Costmap map = PinchedWall();
  // Both just below the gap's height: the straight line runs through the pinch; the way round
  // goes over the wall's top end at y = 5 m.
  const Pose2 start(3.0, 1.0, 0.0), goal(9.0, 1.0, 0.0);
  GlobalPlanner planner({}, DefaultFootprint(), DefaultProfile());
  const PlanResult r = planner.Plan(map, start, goal);
  ASSERT_TRUE(r.ok()) << r.status.ToString();
  for (const Pose2& p : r.path.poses) {
    if (std::abs(p.x() - 6.05) < 0.3) {
      EXPECT_GT(p.y(), 5.0) << p;
    }
    EXPECT_FALSE(costmap::FootprintInCollision(map, p, DefaultFootprint())) << p;
  }
  // The way round is some 300 cells long; flooding the left half first would take over 10000.
  EXPECT_LT(r.stats.expansions, 3000);
}

TEST(GridSearchTest, SolvesEveryPairTheRectangleCanDriveInClutter) {
  GlobalPlanner planner({}, DefaultFootprint(), DefaultProfile());
  // The same with the backward flood from the first expansion: it must never refuse a pair.
  GlobalPlannerOptions flood_options;
  flood_options.flood_after_expansions = 0;
  GlobalPlanner flooding(flood_options, DefaultFootprint(), DefaultProfile());
  int flood_refusals = 0;
  testing::ReferenceDijkstra dijkstra;
  int connected = 0, solved = 0, rejected = 0;
  for (std::uint32_t seed : {21u, 22u, 23u}) {
    std::mt19937 rng(seed);
    Costmap map(Eigen::Vector2d::Zero(), 0.05, 200, 160, costmap::kFreeCost);
    std::uniform_int_distribution<int> ux(0, 199), uy(0, 159), size(1, 12);
    for (int k = 0; k < 110; ++k) {
      const int x = ux(rng), y = uy(rng);
      FillCells(map, x, y, x + size(rng), y + size(rng));
    }
    costmap::Inflate(map, DefaultProfile(), map);
    const testing::RectangleReachability reach(map, DefaultFootprint(), DefaultProfile());
    std::uniform_int_distribution<std::size_t> cell(0, map.costs().size() - 1);
    std::uniform_real_distribution<double> yaw(-3.1, 3.1);
    auto random_pose = [&] {
      while (true) {
        const Eigen::Vector2d c = map.CellCenter(map.IndexToCell(cell(rng)));
        const Pose2 p(c.x(), c.y(), yaw(rng));
        if (map.at(*map.WorldToCell(c)) < costmap::kInscribedCost &&
            !costmap::FootprintInCollision(map, p, DefaultFootprint()) && reach.OnLattice(p)) {
          return p;
        }
      }
    };
    for (int pair = 0; pair < 30; ++pair) {
      const Pose2 start = random_pose(), goal = random_pose();
      const PlanResult r = planner.Plan(map, start, goal);
      const PlanResult f = flooding.Plan(map, start, goal);
      EXPECT_EQ(f.status.code(), r.status.code()) << "seed " << seed << " pair " << pair;
      flood_refusals += !f.ok() && f.stats.flood_expansions > 0;
      if (reach.Connected(start, goal)) {
        ++connected;
        EXPECT_TRUE(r.ok()) << "seed " << seed << " pair " << pair << ": " << r.status.ToString();
        solved += r.ok();
      } else if (!r.ok()) {
        ++rejected;
        EXPECT_EQ(r.status.code(), kNoPath);
      }
      if (r.ok()) {
        EXPECT_TRUE(dijkstra
                        .Search(map, *map.WorldToCell(start.translation()),
                                *map.WorldToCell(goal.translation()))
                        .found);
      }
    }
  }
  EXPECT_EQ(solved, connected);
  EXPECT_GE(connected, 15);
  EXPECT_GE(rejected, 5);
  EXPECT_GE(flood_refusals, 1) << "the flood should have proved some refusal itself";
}

}  // namespace
}  // namespace autochair::nav::planning
