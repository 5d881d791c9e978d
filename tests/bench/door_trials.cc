#include "tests/bench/door_trials.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "hw/sim/collision.h"
#include "hw/sim/scene.h"
#include "nav/core/clock.h"
#include "server/runtime/lockstep_runner.h"
#include "server/runtime/runtime.h"
#include "server/runtime/stack.h"

namespace autochair::bench {
namespace {

constexpr double kDistances[] = {1.0, 1.5, 2.0, 2.5, 3.0};  // m
constexpr double kLateral[] = {0.0, 0.4, -0.4, 0.7, -0.7};  // m
constexpr double kHeadingDeg[] = {0.0, 20.0, -20.0, 30.0, -30.0};
constexpr double kTrialS = 90.0;      // simulated time allowed per trial, s
constexpr double kStartupS = 1.0;     // camera, perception and localization start, s
constexpr double kBeyondM = 1.0;      // at rest this far beyond the door line, m
constexpr double kRestSpeed = 0.05;   // m/s
constexpr double kDetectGateM = 0.3;  // a sighting this near the true centre is the door, m
constexpr double kPassingBand = 1.0;  // side clearance is measured within this of the line, m

}  // namespace

std::vector<DoorTrial> DoorTrials(const hw::sim::World& world, const nav::ChairModel& chair,
                                  int per_side, int* skipped) {
  std::vector<DoorTrial> out;
  *skipped = 0;
  auto index_of = [&](const std::string& name) {
    for (std::size_t i = 0; i < world.doors.size(); ++i) {
      if (world.doors[i].name == name) return static_cast<int>(i);
    }
    return -1;
  };
  if (!world.door_trials.empty()) {
    for (const auto& t : world.door_trials) {
      const int i = index_of(t.door);
      if (i < 0) continue;
      const auto& d = world.doors[static_cast<std::size_t>(i)];
      const int side = (t.start.translation() - d.center()).dot(d.normal()) >= 0 ? 1 : -1;
      out.push_back({t.door, i, t.start, side});
    }
    return out;
  }
  const hw::sim::Scene scene = hw::sim::BuildScene(world);
  const int n = std::clamp(per_side, 0, 5);
  for (std::size_t i = 0; i < world.doors.size(); ++i) {
    const auto& d = world.doors[i];
    for (const int side : {1, -1}) {
      for (int k = 0; k < n; ++k) {
        const Eigen::Vector2d p =
            d.center() + side * kDistances[k] * d.normal() + kLateral[k] * d.along();
        const Eigen::Vector2d to_door = d.center() - p;
        const double yaw = std::atan2(to_door.y(), to_door.x()) + kHeadingDeg[k] * M_PI / 180.0;
        const nav::Pose2 start(p.x(), p.y(), yaw);
        if (hw::sim::FootprintCollision(scene, {}, start, chair)) {
          ++*skipped;
          continue;
        }
        out.push_back({d.name, static_cast<int>(i), start, side});
      }
    }
  }
  return out;
}

DoorTrialResult RunDoorTrial(const server::Config& base, const std::string& world_name,
                             const hw::sim::World& world, const DoorTrial& trial, int seed) {
  server::Config config = base;
  config.sim.world = world_name;
  config.sim.start_pose = {trial.start.x(), trial.start.y(), trial.start.yaw()};
  config.sim.seed = seed;
  config.sim.camera.render_rgb = false;  // the stack reads depth only
  config.nav.use_map = false;
  DoorTrialResult r;
  nav::ManualClock clock;
  server::Runtime runtime(config.runtime, clock);
  auto devices = server::BuildStack(config, runtime, clock.Now());
  if (!devices.ok()) {
    r.outcome = devices.status().code() + ": " + devices.status().message();
    return r;
  }
  const hw::sim::Simulator& sim = *(*devices)->simulator;
  server::LockstepRunner runner(runtime, clock);
  const auto& door = world.doors[static_cast<std::size_t>(trial.door_index)];
  // Beyond = the side the chair does not start on.
  const Eigen::Vector2d beyond = -trial.side * door.normal();
  runner.RunFor(nav::FromSeconds(kStartupS));
  runtime.Post(server::DoorCommand{"bench"});
  const nav::Time start = clock.Now();
  double clearance = std::numeric_limits<double>::infinity();
  std::int64_t logged = 0;  // navigator events already in r.log
  const auto done = [&](const server::RuntimeState& st) {
    const nav::Pose2& pose = sim.true_pose();
    const auto& events = st.nav.events;
    const std::int64_t first = st.nav.events_total - static_cast<std::int64_t>(events.size());
    for (std::int64_t i = std::max(logged, first); i < st.nav.events_total; ++i) {
      const auto& e = events[static_cast<std::size_t>(i - first)];
      char line[64];
      std::snprintf(line, sizeof line, "%6.1f s (%.2f %.2f %.2f) ", nav::ToSeconds(e.stamp - start),
                    pose.x(), pose.y(), pose.yaw());
      r.log.push_back(line + e.code + ": " + e.message);
    }
    logged = st.nav.events_total;
    if (std::abs((pose.translation() - door.center()).dot(beyond)) < kPassingBand) {
      const auto rect = hw::sim::FootprintRect(pose, sim.chair());
      clearance = std::min({clearance, hw::sim::RectCircleDistance(rect, door.left, 0.0),
                            hw::sim::RectCircleDistance(rect, door.right, 0.0)});
    }
    const std::string& phase = st.nav.door.phase;
    const bool over = phase == "passed" || phase == "failed" || phase == "cancelled";
    return over || !sim.contacts().empty();
  };
  runner.RunUntil(done, nav::FromSeconds(kTrialS));
  // Let it come to rest (it stops at the end of the run).
  runner.RunUntil([&](const server::RuntimeState&) { return std::abs(sim.true_speed()) < 0.01; },
                  nav::FromSeconds(2.0));
  r.time_s = nav::ToSeconds(clock.Now() - start);
  const auto& status = runtime.state().nav.door;
  r.contact = !sim.contacts().empty();
  for (const auto& c : sim.contacts()) {
    char line[96];
    std::snprintf(line, sizeof line,
                  "contact at (%.2f %.2f), chair at (%.2f %.2f %.2f): ", c.point.x(), c.point.y(),
                  sim.true_pose().x(), sim.true_pose().y(), sim.true_pose().yaw());
    r.log.push_back(line + c.what);
  }
  bool across = true;
  for (const Eigen::Vector2d& corner :
       hw::sim::Corners(hw::sim::FootprintRect(sim.true_pose(), sim.chair()))) {
    if ((corner - door.center()).dot(beyond) <= 0) across = false;
  }
  const double past = (sim.true_pose().translation() - door.center()).dot(beyond);
  r.traversed = across && past >= kBeyondM && std::abs(sim.true_speed()) < kRestSpeed &&
                !r.contact && r.time_s <= kTrialS;
  r.detected =
      status.found && (0.5 * (status.left + status.right) - door.center()).norm() < kDetectGateM;
  r.perceived_width_m = status.width_m;
  r.first_distance_m = status.first_distance_m;
  r.min_side_clearance_m = std::isfinite(clearance) ? clearance : 0.0;
  r.detect_ms = status.detect_ms;
  r.outcome = status.phase + (status.failure.empty() ? "" : ": " + status.failure);
  return r;
}

}  // namespace autochair::bench
