#pragma once

#include <cstdlib>
#include <fstream>
#include <iostream>
#include <memory>
#include <string>

#include <gtest/gtest.h>

#include "hw/sim/sim_devices.h"
#include "nav/core/clock.h"
#include "server/runtime/lockstep_runner.h"
#include "server/runtime/runtime.h"
#include "server/runtime/stack.h"

namespace autochair::server::testing {

// Writes a world file for the running test (one per test: ctest runs tests in parallel).
inline std::string WriteWorld(const std::string& tag, const std::string& json) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const std::string path = ::testing::TempDir() + "/" + info->test_suite_name() + "_" +
                           info->name() + "_" + tag + ".json";
  std::ofstream(path) << json;
  return path;
}

// The whole default stack (simulated chair, perception, localization, navigation, safety
// gate, driver) in lockstep in one world. AUTOCHAIR_TRACE=1 prints a line per second.
class NavScenario {
 public:
  explicit NavScenario(const std::string& world, Config config = {})
      : cfg_(std::move(config)), runtime_(cfg_.runtime, clock_), runner_(runtime_, clock_) {
    cfg_.sim.world = world;
    cfg_.sim.camera.render_rgb = false;  // the stack reads depth only: half the render time
    auto d = BuildStack(cfg_, runtime_, clock_.Now());
    EXPECT_TRUE(d.ok()) << d.status().ToString();
    if (d.ok()) devices_ = *d;
    trace_ = std::getenv("AUTOCHAIR_TRACE") != nullptr;
  }

  bool ok() const { return devices_ != nullptr; }
  Runtime& runtime() { return runtime_; }
  const RuntimeState& state() const { return runtime_.state(); }
  const hw::sim::Simulator& sim() const { return *devices_->simulator; }
  hw::sim::SimCamera& camera() { return dynamic_cast<hw::sim::SimCamera&>(*devices_->camera); }
  // The devices the stages read each tick: a test may wrap one in a fault injector.
  Devices& devices() { return *devices_; }
  hw::sim::Simulator& mutable_sim() { return *devices_->simulator; }
  nav::Time now() const { return clock_.Now(); }

  void Post(Command c) { runtime_.Post(std::move(c)); }
  void GoTo(const nav::Pose2& goal) { Post(GoalCommand{{{goal, ""}}, "test"}); }
  void GoTo(const std::string& destination) {
    Post(GoalCommand{{{std::nullopt, destination}}, "test"});
  }

  // Ticks for `seconds` of simulated time, or until `done` holds.
  bool RunUntil(const std::function<bool(const RuntimeState&)>& done, double seconds) {
    return runner_.RunUntil(
        [&](const RuntimeState& s) {
          Trace(s);
          return done(s);
        },
        nav::FromSeconds(seconds));
  }
  void RunFor(double seconds) {
    RunUntil([](const RuntimeState&) { return false; }, seconds);
  }
  // Ticks until the mission ends (arrived, failed, cancelled, stopped).
  bool RunUntilMissionEnds(double seconds) {
    const std::int64_t events = state().nav.events_total;
    return RunUntil(
        [&](const RuntimeState& s) {
          return s.nav.events_total > events && !nav::executive::IsActive(s.nav.mission);
        },
        seconds);
  }
  int contacts() const { return static_cast<int>(sim().contacts().size()); }
  std::string last_contact() const {
    return sim().contacts().empty() ? "" : sim().contacts().back().what;
  }

 private:
  void Trace(const RuntimeState& s) {
    if (!trace_ || s.tick % 10 != 0) return;
    const auto& t = sim().true_pose();
    std::cerr << "t=" << nav::ToSeconds(s.now) << " truth=" << t << " v=" << sim().true_speed()
              << " mission=" << nav::executive::ToString(s.nav.mission)
              << " ctl=" << s.nav.control_status << " gate=" << s.nav.gate_reason
              << " cmd=" << (s.cmd_vel ? s.cmd_vel->value.linear : 0.0) << ","
              << (s.cmd_vel ? s.cmd_vel->value.angular : 0.0)
              << " path=" << (s.nav.path ? s.nav.path->size() : 0) << " contacts=" << contacts()
              << " " << last_contact() << "\n";
    for (std::size_t i = printed_events_; i < static_cast<std::size_t>(s.nav.events_total); ++i) {
      const std::size_t back = static_cast<std::size_t>(s.nav.events_total) - i;
      if (back <= s.nav.events.size()) {
        const auto& e = s.nav.events[s.nav.events.size() - back];
        std::cerr << "  event " << e.code << ": " << e.message << "\n";
      }
    }
    printed_events_ = static_cast<std::size_t>(s.nav.events_total);
  }

  Config cfg_;
  nav::ManualClock clock_;
  Runtime runtime_;
  LockstepRunner runner_;
  std::shared_ptr<Devices> devices_;
  bool trace_ = false;
  std::size_t printed_events_ = 0;
};

}  // namespace autochair::server::testing
