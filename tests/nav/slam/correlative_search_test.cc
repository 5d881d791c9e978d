#include "nav/slam/correlative_search.h"

#include <gtest/gtest.h>

#include "nav/core/angle.h"
#include "tests/nav/slam/room_fixture.h"

namespace autochair::nav::slam {
namespace {

using testing::AnalyticRoom;
using testing::RoomGrid;
using testing::SimulateScan;

TEST(CorrelativeSearchTest, RecoversAKnownOffsetInTheRoom) {
  const ProbabilityGrid grid = RoomGrid();
  const Pose2 truth(3.3, 2.2, 0.4);
  const auto points = ScanToPoints(SimulateScan(AnalyticRoom(), truth, 180), 0.1, 20);
  // The prediction is 12 cm, -9 cm and 4 deg off.
  const Pose2 prediction = truth * Pose2(0.12, -0.09, DegToRad(4));
  SearchWindow window;
  window.linear_m = 0.25;
  window.angular_rad = DegToRad(8);
  const CorrelativeMatch m = CorrelativeSearch(grid, points, prediction, window);
  // Within a cell and an angular step (about 0.4 deg at 7 m).
  EXPECT_TRUE(IsNear(m.pose, truth, 0.05, DegToRad(0.6))) << m.pose << " vs " << truth;
  EXPECT_GT(m.score, 0.5);
  // The prediction itself scores far lower.
  const CorrelativeMatch at_prediction =
      CorrelativeSearch(grid, points, prediction, SearchWindow{0, 0, 0.01});
  EXPECT_LT(at_prediction.score, 0.5 * m.score);
  EXPECT_EQ(at_prediction.candidates, 1);
}

TEST(CorrelativeSearchTest, AngularStepMovesTheFarthestPointByACell) {
  const std::vector<Eigen::Vector2f> points = {{1, 0}, {0, 10}};
  const double step = AngularStepFor(points, 0.05);
  EXPECT_NEAR(10 * step, 0.05, 1e-4);
}

TEST(CorrelativeSearchTest, NothingToMatchLeavesThePrediction) {
  const Pose2 prediction(1, 2, 3);
  EXPECT_EQ(CorrelativeSearch(ProbabilityGrid(0.05), {{1, 0}}, prediction, {}).pose, prediction);
  EXPECT_EQ(CorrelativeSearch(RoomGrid(), {}, prediction, {}).pose, prediction);
}

TEST(CorrelativeSearchTest, PointsNearTheGridEdgeAreSafe) {
  // A prediction far outside the room: every candidate reads outside the grid.
  const ProbabilityGrid grid = RoomGrid();
  const auto points = ScanToPoints(SimulateScan(AnalyticRoom(), Pose2(4, 3, 0), 180), 0.1, 20);
  const CorrelativeMatch m = CorrelativeSearch(grid, points, Pose2(60, -40, 0), {0.3, 0.1});
  EXPECT_EQ(m.score, 0.0);
}

}  // namespace
}  // namespace autochair::nav::slam
