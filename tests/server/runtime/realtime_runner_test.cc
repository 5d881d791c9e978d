#include "server/runtime/realtime_runner.h"

#include <gtest/gtest.h>

#include <thread>

#include "nav/core/clock.h"

namespace autochair::server {
namespace {

TEST(RealtimeRunnerTest, TicksOnTheWallClockAndStopsPromptly) {
  nav::WallClock clock;
  RuntimeOptions options;
  options.control_hz = 50;
  Runtime rt(options, clock);
  RealtimeRunner runner(rt);
  std::atomic<int> ticks{0};
  runner.set_after_tick([&] { ++ticks; });
  runner.Start();
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  const auto stop_started = std::chrono::steady_clock::now();
  runner.Stop();
  const auto stop_took = std::chrono::steady_clock::now() - stop_started;
  EXPECT_FALSE(runner.running());
  // 300 ms at 50 Hz is 15 ticks; a loaded machine may lose some, never gain many.
  EXPECT_GE(ticks.load(), 3);
  EXPECT_LE(ticks.load(), 17);
  EXPECT_LT(stop_took, std::chrono::milliseconds(200));
  EXPECT_EQ(rt.snapshot()->state.tick, ticks.load());
}

TEST(RealtimeRunnerTest, OverrunsAreCounted) {
  nav::WallClock clock;
  RuntimeOptions options;
  options.control_hz = 100;  // 10 ms slots
  Runtime rt(options, clock);
  struct SlowStage : Stage {
    std::string_view name() const override { return "slow"; }
    void Step(const TickContext&, RuntimeState&) override {
      std::this_thread::sleep_for(std::chrono::milliseconds(15));
    }
  };
  rt.AddStage(std::make_unique<SlowStage>());
  RealtimeRunner runner(rt);
  runner.Start();
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  runner.Stop();
  EXPECT_GE(rt.snapshot()->loop.overruns, 1);
  EXPECT_GE(rt.snapshot()->loop.max_tick_ms, 15.0);
}

}  // namespace
}  // namespace autochair::server
