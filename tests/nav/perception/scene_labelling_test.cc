// Each synthetic scene of the perception issue, labelled by the full pipeline and scored
// against the renderer's truth (5 cm cells, one-cell tolerance, within 4 m).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "tests/nav/perception/pipeline_test_helpers.h"

namespace autochair::nav::perception::testing {
namespace {

int CountIn(const std::vector<Eigen::Vector2f>& cells, float x_min, float x_max, float y_min,
            float y_max) {
  return static_cast<int>(std::count_if(cells.begin(), cells.end(), [&](const Eigen::Vector2f& c) {
    return c.x() >= x_min && c.x() <= x_max && c.y() >= y_min && c.y() <= y_max;
  }));
}

float NearestX(const std::vector<Eigen::Vector2f>& cells, float y_half_width) {
  float best = 1e9f;
  for (const Eigen::Vector2f& c : cells) {
    if (std::abs(c.y()) <= y_half_width) best = std::min(best, c.x());
  }
  return best;
}

TEST(SceneLabelling, FlatFloorIsGround) {
  const SceneRun run = RunScene(FlatFloor());
  EXPECT_TRUE(run.frame.obstacle_cells.empty());
  EXPECT_TRUE(run.frame.dropoff_cells.empty());
  const CellScore ground = ScoreCells(run.frame.ground_cells, run.Truth(PointLabel::kGround), 0.05);
  EXPECT_GT(ground.truth, 1000);
  EXPECT_GE(ground.recall, 0.95);
  EXPECT_GE(ground.precision, 0.99);
  const PixelRun pixels = RunPixels(FlatFloor());
  EXPECT_GE(pixels.Fraction(PointLabel::kGround, PointLabel::kGround), 0.999);
}

TEST(SceneLabelling, NoisyFlatFloorHasFewFalseObstacles) {
  for (std::uint32_t seed : {1u, 2u, 3u, 4u, 5u}) {
    const SceneRun run = RunScene(FlatFloor(), OptionsWith(), /*noise=*/true, seed);
    EXPECT_LE(run.FalseObstacleRate(), 0.01) << "seed " << seed;
    // A noisy floor must not look like a hole either.
    const CellScore ground =
        ScoreCells(run.frame.ground_cells, run.Truth(PointLabel::kGround), 0.05);
    EXPECT_LE(static_cast<double>(run.frame.dropoff_cells.size()), 0.01 * ground.truth)
        << "seed " << seed;
    EXPECT_GE(ground.recall, 0.95) << "seed " << seed;
  }
}

TEST(SceneLabelling, WallIsObstacleAtItsDistance) {
  const SceneRun run = RunScene(WallAhead(2.5));
  const CellScore score =
      ScoreCells(run.frame.obstacle_cells, run.Truth(PointLabel::kObstacle), 0.05);
  EXPECT_GT(score.truth, 20);
  EXPECT_GE(score.recall, 0.95);
  EXPECT_GE(score.precision, 0.95);
  for (const Eigen::Vector2f& c : run.frame.obstacle_cells) {
    EXPECT_NEAR(c.x(), 2.525, 0.051) << c.transpose();
  }
  EXPECT_LE(run.FalseObstacleRate(), 0.01);
  const PixelRun pixels = RunPixels(WallAhead(2.5));
  EXPECT_GE(pixels.Fraction(PointLabel::kObstacle, PointLabel::kObstacle, 0.1f, 1.5f), 0.98);
  // A farther wall rises above the chair's height in view: that part is ignored.
  const PixelRun far = RunPixels(WallAhead(4.0));
  EXPECT_GE(far.Fraction(PointLabel::kIgnored, PointLabel::kIgnored), 0.99);
  EXPECT_GE(far.Fraction(PointLabel::kObstacle, PointLabel::kObstacle, 0.1f, 1.5f), 0.98);
}

TEST(SceneLabelling, StepUpIsObstacle) {
  for (double height : {0.10, 0.15}) {
    const SceneRun run = RunScene(StepUp(height, 2.0));
    const CellScore score =
        ScoreCells(run.frame.obstacle_cells, run.Truth(PointLabel::kObstacle), 0.05);
    EXPECT_GE(score.recall, 0.95) << height;
    EXPECT_GE(score.precision, 0.95) << height;
    EXPECT_NEAR(NearestX(run.frame.obstacle_cells, 0.5f), 2.025, 0.051) << height;
    EXPECT_EQ(CountIn(run.frame.obstacle_cells, 0.0f, 1.95f, -5.0f, 5.0f), 0) << height;
    EXPECT_LE(run.FalseObstacleRate(), 0.01) << height;
    // The step top is a surface, not drivable floor; only the riser's bottom few centimetres,
    // level with the floor within the step tolerance, may read as ground.
    const PixelRun pixels = RunPixels(StepUp(height, 2.0));
    EXPECT_GE(pixels.Fraction(PointLabel::kObstacle, PointLabel::kObstacle, 0.05f, 1.5f), 0.999)
        << height;
  }
}

TEST(SceneLabelling, StepDownMarksDropOffAtTheEdge) {
  for (double height : {0.15, 0.30}) {
    const SceneRun run = RunScene(StepDown(height, 2.0));
    const CellScore score =
        ScoreCells(run.frame.dropoff_cells, run.Truth(PointLabel::kDropOff), 0.05);
    EXPECT_GT(score.truth, 20);
    EXPECT_GE(score.recall, 0.9) << height;
    EXPECT_GE(score.precision, 0.95) << height;
    // The drop-off starts at the edge, and nothing before the edge is blocked.
    EXPECT_NEAR(NearestX(run.frame.dropoff_cells, 0.5f), 2.025, 0.051) << height;
    EXPECT_EQ(CountIn(run.frame.dropoff_cells, 0.0f, 1.95f, -5.0f, 5.0f), 0) << height;
    EXPECT_EQ(CountIn(run.frame.obstacle_cells, 0.0f, 1.95f, -5.0f, 5.0f), 0) << height;
    EXPECT_GT(CountIn(run.frame.ground_cells, 1.2f, 1.95f, -0.3f, 0.3f), 50) << height;
  }
}

TEST(SceneLabelling, NoisyStepDownStillFound) {
  for (std::uint32_t seed : {1u, 2u, 3u}) {
    const SceneRun run = RunScene(StepDown(0.15, 2.0), OptionsWith(), true, seed);
    const CellScore score =
        ScoreCells(run.frame.dropoff_cells, run.Truth(PointLabel::kDropOff), 0.05);
    EXPECT_GE(score.recall, 0.9) << seed;
    EXPECT_GE(score.precision, 0.95) << seed;
    EXPECT_LE(run.FalseObstacleRate(), 0.01) << seed;
  }
}

TEST(SceneLabelling, GentleRampIsGroundEvenAboveTenCentimetres) {
  const SceneRun run = RunScene(RampUp(10.0, 1.5));
  EXPECT_LE(run.FalseObstacleRate(), 0.01);
  EXPECT_EQ(CountIn(run.frame.obstacle_cells, 0.0f, 4.0f, -5.0f, 5.0f), 0);
  int high_ground = 0;
  for (std::size_t i = 0; i < run.frame.cloud.points.size(); ++i) {
    if (run.frame.cloud.labels[i] == PointLabel::kGround && run.frame.cloud.points[i].z() > 0.15f) {
      ++high_ground;
    }
  }
  EXPECT_GT(high_ground, 100);
  const PixelRun pixels = RunPixels(RampUp(10.0, 1.5));
  EXPECT_GE(pixels.Fraction(PointLabel::kGround, PointLabel::kGround), 0.99);
  const PixelRun noisy = RunPixels(RampUp(10.0, 1.5), OptionsWith(), true, 7);
  EXPECT_GE(noisy.Fraction(PointLabel::kGround, PointLabel::kGround), 0.98);
}

TEST(SceneLabelling, SteepRampIsObstacle) {
  const SceneRun run = RunScene(RampUp(25.0, 2.0));
  const CellScore score =
      ScoreCells(run.frame.obstacle_cells, run.Truth(PointLabel::kObstacle), 0.05);
  EXPECT_GE(score.recall, 0.95);
  EXPECT_GE(score.precision, 0.95);
  // It starts where the ramp has risen out of the floor's step tolerance (3-4 cm).
  EXPECT_NEAR(NearestX(run.frame.obstacle_cells, 0.5f), 2.075, 0.051);
  EXPECT_EQ(CountIn(run.frame.obstacle_cells, 0.0f, 1.95f, -5.0f, 5.0f), 0);
  const PixelRun pixels = RunPixels(RampUp(25.0, 2.0));
  EXPECT_GE(pixels.Fraction(PointLabel::kObstacle, PointLabel::kObstacle, 0.06f, 1.5f), 0.97);
}

TEST(SceneLabelling, TableOverhangBlocksTheCellsUnderItsTop) {
  const SceneRun run = RunScene(TableAhead(1.8, 0.72));
  const CellScore score =
      ScoreCells(run.frame.obstacle_cells, run.Truth(PointLabel::kObstacle), 0.05);
  EXPECT_GE(score.recall, 0.95);
  EXPECT_GE(score.precision, 0.95);
  // The whole footprint of the top (1.8..2.6 x -0.6..0.6) is blocked, though the only things
  // touching the floor are four 3 cm legs: at decimation 4 the top's rows land about every
  // other cell, so within one cell; at decimation 1 directly.
  std::vector<Eigen::Vector2f> footprint;
  for (float x = 1.825f; x < 2.6f; x += 0.05f) {
    for (float y = -0.575f; y < 0.6f; y += 0.05f) footprint.emplace_back(x, y);
  }
  EXPECT_EQ(ScoreCells(run.frame.obstacle_cells, footprint, 0.05).recall, 1.0);
  const SceneRun full = RunScene(TableAhead(1.8, 0.72), OptionsWith(1, 0.05));
  EXPECT_GE(ScoreCells(full.frame.obstacle_cells, footprint, 0.05, 4.0, 0).recall, 0.98);
  EXPECT_EQ(CountIn(run.frame.obstacle_cells, 0.0f, 1.75f, -5.0f, 5.0f), 0);
  EXPECT_LE(run.FalseObstacleRate(), 0.01);
}

TEST(SceneLabelling, ThinPoleIsObstacle) {
  for (int decimation : {1, 2, 4}) {
    const SceneRun run = RunScene(PoleAt(2.0, 0.3, 0.03), OptionsWith(decimation));
    ASSERT_FALSE(run.frame.obstacle_cells.empty()) << decimation;
    for (const Eigen::Vector2f& c : run.frame.obstacle_cells) {
      EXPECT_LE((c - Eigen::Vector2f(2.0f, 0.3f)).cwiseAbs().maxCoeff(), 0.075f)
          << decimation << ": " << c.transpose();
    }
    const CellScore score =
        ScoreCells(run.frame.obstacle_cells, run.Truth(PointLabel::kObstacle), 0.05);
    EXPECT_EQ(score.recall, 1.0) << decimation;
    EXPECT_LE(run.FalseObstacleRate(), 0.01) << decimation;
  }
}

TEST(SceneLabelling, NoisyThinPoleIsObstacle) {
  for (std::uint32_t seed : {1u, 2u, 3u}) {
    const SceneRun run = RunScene(PoleAt(2.5, -0.2, 0.03), OptionsWith(), true, seed);
    const CellScore score =
        ScoreCells(run.frame.obstacle_cells, run.Truth(PointLabel::kObstacle), 0.05);
    EXPECT_EQ(score.recall, 1.0) << seed;
    EXPECT_LE(run.FalseObstacleRate(), 0.01) << seed;
  }
}

TEST(SceneLabelling, HoleIsDropOffFromItsNearEdge) {
  const SceneRun run = RunScene(HoleAhead(1.8, 2.4, 0.4, 0.3));
  const CellScore score =
      ScoreCells(run.frame.dropoff_cells, run.Truth(PointLabel::kDropOff), 0.05);
  EXPECT_GE(score.recall, 0.9);
  EXPECT_GE(score.precision, 0.95);
  EXPECT_NEAR(NearestX(run.frame.dropoff_cells, 0.3f), 1.825, 0.051);
  EXPECT_EQ(CountIn(run.frame.dropoff_cells, 0.0f, 1.75f, -5.0f, 5.0f), 0);
  EXPECT_EQ(CountIn(run.frame.dropoff_cells, 0.0f, 5.0f, 0.5f, 5.0f), 0);  // beside the hole
  EXPECT_LE(run.FalseObstacleRate(), 0.01);
}

TEST(SceneLabelling, DeepStairwellBeyondRangeIsStillADropOff) {
  // The lower floor is 3 m down: its returns lie beyond max_range, only their rays tell.
  const SceneRun run = RunScene(StepDown(3.0, 2.0));
  EXPECT_NEAR(NearestX(run.frame.dropoff_cells, 0.5f), 2.025, 0.051);
  EXPECT_EQ(CountIn(run.frame.dropoff_cells, 0.0f, 1.95f, -5.0f, 5.0f), 0);
}

TEST(SceneLabelling, DecimationsAgree) {
  std::vector<float> wall_x;
  for (int decimation : {1, 2, 4}) {
    for (double voxel : {0.025, 0.05}) {
      const SceneRun run = RunScene(WallAhead(2.2), OptionsWith(decimation, voxel));
      const CellScore score =
          ScoreCells(run.frame.obstacle_cells, run.Truth(PointLabel::kObstacle), 0.05);
      EXPECT_GE(score.recall, 0.95) << decimation << " " << voxel;
      EXPECT_GE(score.precision, 0.95) << decimation << " " << voxel;
      EXPECT_LE(run.FalseObstacleRate(), 0.01) << decimation << " " << voxel;
      wall_x.push_back(NearestX(run.frame.obstacle_cells, 0.5f));
      const SceneRun step = RunScene(StepDown(0.15, 2.0), OptionsWith(decimation, voxel));
      EXPECT_NEAR(NearestX(step.frame.dropoff_cells, 0.5f), 2.025, 0.051)
          << decimation << " " << voxel;
    }
  }
  for (float x : wall_x) EXPECT_FLOAT_EQ(x, wall_x.front());
}

}  // namespace
}  // namespace autochair::nav::perception::testing
