// Door traversal in lockstep simulation, no map: the camera, perception, detector, traversal
// and safety gate all real, judged by the simulator's truth (the doors suite's trial runner).
#include "tests/bench/door_trials.h"

#include <gtest/gtest.h>

#include "hw/sim/bundled_worlds.h"

namespace autochair::bench {
namespace {

class DoorTrialsTest : public ::testing::TestWithParam<int> {};

// Straight-on starts 1 m from the plain 0.90 m opening and the 0.86 m one with jambs, both
// sides: the chair backs up to see the frame whole, then drives through and stops beyond.
TEST_P(DoorTrialsTest, GoesStraightThroughFromInFront) {
  auto world = hw::sim::LoadWorld("doors");
  ASSERT_TRUE(world.ok()) << world.status().message();
  server::Config config;
  int skipped = 0;
  const auto trials = DoorTrials(*world, config.chair, 1, &skipped);
  ASSERT_GT(trials.size(), 4u);
  const DoorTrial& trial = trials[static_cast<std::size_t>(GetParam())];
  const DoorTrialResult r = RunDoorTrial(config, "doors", *world, trial, 1);
  const double true_width = world->doors[static_cast<std::size_t>(trial.door_index)].width();
  EXPECT_TRUE(r.traversed) << trial.door << ": " << r.outcome;
  EXPECT_FALSE(r.contact);
  EXPECT_TRUE(r.detected);
  EXPECT_NEAR(r.perceived_width_m, true_width, 0.05);
  EXPECT_GT(r.min_side_clearance_m, 0.0);
}

// Trials 0-3: D01 and D02, a start on each side.
INSTANTIATE_TEST_SUITE_P(FirstTwoDoors, DoorTrialsTest, ::testing::Values(0, 1, 2, 3));

TEST(DoorTrialListTest, GeneratesTheSpecsStarts) {
  auto world = hw::sim::LoadWorld("doors");
  ASSERT_TRUE(world.ok());
  int skipped = 0;
  const auto trials = DoorTrials(*world, nav::ChairModel{}, 5, &skipped);
  EXPECT_EQ(trials.size() + static_cast<std::size_t>(skipped), world->doors.size() * 10);
  // The first start of a door's first side: 1.0 m out along its normal, facing it.
  const auto& d = world->doors[static_cast<std::size_t>(trials.front().door_index)];
  EXPECT_NEAR((trials.front().start.translation() - d.center()).norm(), 1.0, 1e-9);
}

}  // namespace
}  // namespace autochair::bench
