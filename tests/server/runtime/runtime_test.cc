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

// Writes what it is and the tick it ran in: `field` names the part of the state it owns.
class WritingStage : public Stage {
 public:
  WritingStage(std::string name, std::string RuntimeState::*field) : name_(name), field_(field) {}
  std::string_view name() const override { return name_; }
  void Step(const TickContext& tick, RuntimeState& state) override {
    state.*field_ = name_ + std::to_string(tick.tick);
  }

 private:
  std::string name_;
  std::string RuntimeState::*field_;
};

TEST(RuntimeTest, TheEarlySampleShowsTheStagesBeforeTheSamplePoint) {
  nav::ManualClock clock;
  Runtime rt(RuntimeOptions{}, clock);
  rt.AddStage(std::make_unique<WritingStage>("pose", &RuntimeState::mode));
  rt.MarkSamplePoint();
  rt.AddStage(std::make_unique<WritingStage>("nav", &RuntimeState::estop_reason));
  std::vector<std::shared_ptr<const Snapshot>> samples;
  std::vector<double> sample_ms;
  rt.set_sample_listener([&](std::shared_ptr<const Snapshot> sample, double ms) {
    // Mid-tick: the end-of-tick snapshot is still the previous tick's.
    EXPECT_EQ(rt.snapshot()->state.tick, sample->state.tick - 1);
    samples.push_back(std::move(sample));
    sample_ms.push_back(ms);
  });
  rt.Tick();
  clock.Advance(rt.period());
  rt.Tick();
  ASSERT_EQ(samples.size(), 2u);
  const Snapshot& second = *samples[1];
  // Numbered as its tick's snapshot, stamped with the tick's clock.
  EXPECT_EQ(second.state.tick, rt.snapshot()->state.tick);
  EXPECT_EQ(second.state.now, rt.snapshot()->state.now);
  // This tick's stages before the point, the previous tick's after it.
  EXPECT_EQ(second.state.mode, "pose1");
  EXPECT_EQ(second.state.estop_reason, "nav0");
  EXPECT_EQ(rt.snapshot()->state.estop_reason, "nav1");
  EXPECT_GE(sample_ms[1], 0.0);
}

TEST(RuntimeTest, ASamplePointAfterEveryStageSamplesTheWholeTick) {
  nav::ManualClock clock;
  Runtime rt(RuntimeOptions{}, clock);
  rt.AddStage(std::make_unique<WritingStage>("pose", &RuntimeState::mode));
  rt.MarkSamplePoint();
  std::shared_ptr<const Snapshot> sample;
  rt.set_sample_listener([&](std::shared_ptr<const Snapshot> s, double) { sample = s; });
  rt.Tick();
  ASSERT_TRUE(sample);
  EXPECT_EQ(sample->state.mode, "pose0");
}

TEST(RuntimeTest, NoSampleWithoutASamplePoint) {
  nav::ManualClock clock;
  Runtime rt(RuntimeOptions{}, clock);
  rt.AddStage(std::make_unique<WritingStage>("pose", &RuntimeState::mode));
  int samples = 0;
  rt.set_sample_listener([&](std::shared_ptr<const Snapshot>, double) { ++samples; });
  rt.Tick();
  EXPECT_EQ(samples, 0);
  EXPECT_EQ(rt.snapshot()->state.mode, "pose0");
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
