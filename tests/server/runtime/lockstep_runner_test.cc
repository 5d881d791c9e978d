#include "server/runtime/lockstep_runner.h"

#include <gtest/gtest.h>

namespace autochair::server {
namespace {

// A stage whose output depends on the time it sees: a stand-in for a simulated plant.
class IntegratorStage : public Stage {
 public:
  std::string_view name() const override { return "integrator"; }
  void Step(const TickContext& tick, RuntimeState& state) override {
    sum_ += nav::ToSeconds(tick.now) * 0.5;
    times_.push_back(nav::ToSeconds(state.now));
  }
  double sum_ = 0;
  std::vector<double> times_;
};

TEST(LockstepRunnerTest, AdvancesExactlyOnePeriodPerTick) {
  nav::ManualClock clock;
  Runtime rt(RuntimeOptions{}, clock);
  auto stage = std::make_unique<IntegratorStage>();
  auto* s = stage.get();
  rt.AddStage(std::move(stage));
  LockstepRunner runner(rt, clock);
  runner.RunFor(std::chrono::seconds(2));
  ASSERT_EQ(s->times_.size(), 20u);
  EXPECT_DOUBLE_EQ(s->times_.front(), 0.1);
  EXPECT_DOUBLE_EQ(s->times_.back(), 2.0);
}

TEST(LockstepRunnerTest, RunsAreRepeatable) {
  auto run = [] {
    nav::ManualClock clock;
    Runtime rt(RuntimeOptions{}, clock);
    auto stage = std::make_unique<IntegratorStage>();
    auto* s = stage.get();
    rt.AddStage(std::move(stage));
    LockstepRunner(rt, clock).RunTicks(1000);
    return s->sum_;
  };
  EXPECT_EQ(run(), run());
}

TEST(LockstepRunnerTest, RunUntilStopsOnTheConditionOrTimeout) {
  nav::ManualClock clock;
  Runtime rt(RuntimeOptions{}, clock);
  LockstepRunner runner(rt, clock);
  EXPECT_TRUE(
      runner.RunUntil([](const RuntimeState& s) { return s.tick >= 5; }, std::chrono::seconds(10)));
  EXPECT_EQ(rt.state().tick, 5);
  EXPECT_FALSE(runner.RunUntil([](const RuntimeState&) { return false; }, std::chrono::seconds(1)));
  EXPECT_EQ(rt.state().tick, 15);
}

}  // namespace
}  // namespace autochair::server
