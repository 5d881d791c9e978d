#include "server/runtime/runtime.h"

#include <gtest/gtest.h>

#include <thread>

#include "nav/core/clock.h"
#include "nav/core/log.h"

namespace autochair::server {
namespace {

// Records what the runtime gives a stage, to check ordering and contexts.
class RecordingStage : public Stage {
 public:
  RecordingStage(std::string name, std::vector<std::string>* log) : name_(name), log_(log) {}
  std::string_view name() const override { return name_; }
  void OnCommand(const Command& c, RuntimeState&) override {
    log_->push_back(name_ + ":cmd" + std::to_string(c.index()));
  }
  void Step(const TickContext& tick, RuntimeState&) override {
    log_->push_back(name_ + ":step" + std::to_string(tick.tick) + (tick.map_update ? "m" : ""));
  }

 private:
  std::string name_;
  std::vector<std::string>* log_;
};

TEST(RuntimeTest, CommandsApplyBeforeStagesRunInOrder) {
  nav::ManualClock clock;
  Runtime rt(RuntimeOptions{}, clock);
  std::vector<std::string> log;
  rt.AddStage(std::make_unique<RecordingStage>("a", &log));
  rt.AddStage(std::make_unique<RecordingStage>("b", &log));
  ASSERT_TRUE(rt.Post(StopCommand{"test", "unit"}));
  rt.Tick();
  rt.Tick();
  EXPECT_EQ(log, (std::vector<std::string>{"a:cmd0", "b:cmd0", "a:step0m", "b:step0m", "a:step1",
                                           "b:step1"}));
}

TEST(RuntimeTest, MapUpdatesRunAtTheirOwnRate) {
  nav::ManualClock clock;
  RuntimeOptions options;
  options.control_hz = 10;
  options.map_update_hz = 2;
  Runtime rt(options, clock);
  std::vector<std::string> log;
  rt.AddStage(std::make_unique<RecordingStage>("s", &log));
  for (int i = 0; i < 11; ++i) rt.Tick();
  int map_ticks = 0;
  for (const auto& e : log) map_ticks += e.back() == 'm';
  EXPECT_EQ(map_ticks, 3);  // ticks 0, 5 and 10
}

TEST(RuntimeTest, StopLatchesUntilResume) {
  nav::ManualClock clock;
  Runtime rt(RuntimeOptions{}, clock);
  rt.Post(StopCommand{"STOP pressed", "rider"});
  rt.Tick();
  EXPECT_TRUE(rt.snapshot()->state.estop_latched);
  EXPECT_EQ(rt.snapshot()->state.estop_reason, "STOP pressed");
  rt.Tick();
  EXPECT_TRUE(rt.snapshot()->state.estop_latched);
  rt.Post(ResumeCommand{"rider"});
  rt.Tick();
  EXPECT_FALSE(rt.snapshot()->state.estop_latched);
}

TEST(RuntimeTest, AFullQueueRefusesCommandsButNeverAStop) {
  nav::ManualClock clock;
  RuntimeOptions options;
  options.command_queue_capacity = 8;
  Runtime rt(options, clock);
  for (int i = 0; i < 8; ++i) ASSERT_TRUE(rt.Post(ResumeCommand{"x"}));
  EXPECT_FALSE(rt.Post(ResumeCommand{"x"}));
  EXPECT_TRUE(rt.Post(StopCommand{"must work", "rider"}));
  rt.Tick();
  EXPECT_TRUE(rt.snapshot()->state.estop_latched);
  EXPECT_EQ(rt.snapshot()->loop.dropped_commands, 1);
}

TEST(RuntimeTest, SnapshotsAreImmutableAndStampedWithTheClock) {
  nav::ManualClock clock(nav::TimeFromSeconds(3.0));
  Runtime rt(RuntimeOptions{}, clock);
  rt.Tick();
  const auto first = rt.snapshot();
  clock.Advance(rt.period());
  rt.Tick();
  EXPECT_EQ(first->state.tick, 1);
  EXPECT_DOUBLE_EQ(nav::ToSeconds(first->state.now), 3.0);
  EXPECT_EQ(rt.snapshot()->state.tick, 2);
  EXPECT_DOUBLE_EQ(nav::ToSeconds(rt.snapshot()->state.now), 3.1);
}

TEST(RuntimeTest, PostAndSnapshotAreSafeFromOtherThreads) {
  nav::ManualClock clock;
  RuntimeOptions options;
  options.command_queue_capacity = 4096;  // room for all: none of the resumes may be dropped
  Runtime rt(options, clock);
  nav::SetMinLogLevel(nav::LogLevel::kError);
  std::atomic<bool> done{false};
  std::thread poster([&] {
    for (int i = 0; i < 2000; ++i) {
      rt.Post(i % 2 ? Command(ResumeCommand{"t"}) : Command(StopCommand{"t", "t"}));
      (void)rt.snapshot()->state.tick;
    }
    done = true;
  });
  while (!done) rt.Tick();
  poster.join();
  rt.Tick();
  EXPECT_FALSE(rt.snapshot()->state.estop_latched);  // the last command was a resume
  EXPECT_EQ(rt.snapshot()->loop.dropped_commands, 0);
  nav::SetMinLogLevel(nav::LogLevel::kInfo);
}

}  // namespace
}  // namespace autochair::server
