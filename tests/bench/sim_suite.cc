// Suite `sim`: how fast the simulator runs the chair, its camera and its world. Drives a
// scripted velocity pattern through the device path (simulator, camera, encoders, odometry,
// driver) in the lockstep runtime, every camera frame rendered (10 Hz), one core.
#include <chrono>
#include <cmath>

#include "hw/sim/bundled_worlds.h"
#include "nav/core/clock.h"
#include "server/runtime/devices.h"
#include "server/runtime/lockstep_runner.h"
#include "server/runtime/runtime.h"
#include "server/runtime/stages/device_stages.h"
#include "tests/bench/bench_suite.h"

namespace autochair::bench {
namespace {

// A velocity pattern that explores: straight runs, arcs both ways, a short reverse.
class ScriptedDriveStage final : public server::Stage {
 public:
  std::string_view name() const override { return "scripted-drive"; }
  void Step(const server::TickContext& tick, server::RuntimeState& state) override {
    struct Leg {
      double v, w, seconds;
    };
    static constexpr Leg kLegs[] = {{0.6, 0.0, 4},  {0.4, 0.5, 3},  {0.6, 0.0, 3},
                                    {0.4, -0.5, 3}, {-0.3, 0.0, 2}, {0.0, 0.8, 2}};
    double total = 0;
    for (const Leg& l : kLegs) total += l.seconds;
    double t = std::fmod(nav::ToSeconds(tick.now), total);
    for (const Leg& l : kLegs) {
      if (t < l.seconds) {
        state.cmd_vel = nav::Stamped<nav::Twist>{tick.now, {l.v, l.w}};
        return;
      }
      t -= l.seconds;
    }
  }
};

nav::Result<BenchReport> RunSimSuite(const BenchContext& ctx) {
  auto seconds = ctx.GetNumber("seconds", 60, 1, 36000);
  if (!seconds.ok()) return seconds.status();
  server::Config config = ctx.config;
  config.sim.world = ctx.Get("world", config.sim.world);
  config.sim.seed = static_cast<int>(ctx.seed);

  nav::ManualClock clock;
  server::Runtime runtime(config.runtime, clock);
  // The device path only (simulator, camera, encoders, odometry, driver): this suite measures
  // the simulator, not the navigation stack.
  auto devices = server::OpenDevices(config, clock.Now());
  if (!devices.ok()) return devices.status();
  runtime.AddStage(std::make_unique<server::SimulatorStage>(*devices));
  auto sensors = std::make_unique<server::SensorStage>(*devices, config.chair);
  const server::SensorStage& sensors_ref = *sensors;
  runtime.AddStage(std::move(sensors));
  runtime.AddStage(std::make_unique<ScriptedDriveStage>());
  runtime.AddStage(
      std::make_unique<server::DriveStage>(*devices, sensors_ref, config.chair, config.driver));
  server::LockstepRunner runner(runtime, clock);

  const auto start = std::chrono::steady_clock::now();
  runner.RunFor(nav::FromSeconds(*seconds));
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  const auto& sim = *(*devices)->simulator;
  BenchReport report;
  report.Add("realtime_factor", sim.elapsed_s() / wall);
  report.Add("camera_frame_ms_median", Median(sim.render_ms()));
  report.Add("camera_frame_ms_p99", Percentile(sim.render_ms(), 99));
  report.Add("frames", static_cast<double>(sim.render_ms().size()));
  report.Add("simulated_s", sim.elapsed_s());
  report.Add("contacts", static_cast<double>(sim.contacts().size()));
  report.cases.push_back(
      {{"world", sim.world().name},
       {"camera", std::to_string(config.sim.camera.intrinsics.width) + "x" +
                      std::to_string(config.sim.camera.intrinsics.height)},
       {"distance_m",
        runtime.state().odometry ? runtime.state().odometry->value.distance_m : 0.0}});
  return report;
}

}  // namespace

SuiteInfo SimSuite() {
  return {"sim",
          "simulator speed: scripted drive, camera at 10 Hz, one core",
          {{"world", "bundled world name or world file (default: the config's, office)"},
           {"seconds", "simulated seconds to run (default 60)"}},
          RunSimSuite};
}

}  // namespace autochair::bench
