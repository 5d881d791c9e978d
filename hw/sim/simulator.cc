#include "hw/sim/simulator.h"

#include <chrono>
#include <cmath>

#include "hw/sim/bundled_worlds.h"

namespace autochair::hw::sim {
namespace {
// Touching the same object again within this time continues the same contact, s.
constexpr double kContactEpisodeS = 1.0;
}  // namespace

Simulator::Simulator(World world, const SimulatorOptions& options, const nav::ChairModel& chair,
                     const nav::Pose2& start_pose, nav::Time start_time)
    : world_(std::move(world)),
      scene_(BuildScene(world_)),
      options_(options),
      chair_(chair),
      start_time_(start_time),
      dynamics_(chair, options.controller, static_cast<std::uint64_t>(options.seed), start_pose),
      camera_(std::make_unique<DepthCamera>(scene_, options.camera)) {}

nav::Time Simulator::now() const { return start_time_ + nav::FromSeconds(dynamics_.time()); }

std::vector<SolidCylinder> Simulator::PeopleAt(double t_s) const {
  return sim::PeopleAt(world_, t_s);
}

void Simulator::SetJoystick(const JoystickCommand& command, nav::Time now) {
  dynamics_.SetJoystick(command, nav::ToSeconds(now - start_time_));
}

void Simulator::AdvanceTo(nav::Time now) {
  const double target = nav::ToSeconds(now - start_time_);
  const double dt = 1.0 / options_.physics_hz;
  // Substeps of at most dt that land exactly on `target` (lockstep ticks stay repeatable).
  while (dynamics_.time() < target - 1e-12) {
    PhysicsStep(std::min(dt, target - dynamics_.time()));
  }
}

void Simulator::PhysicsStep(double dt) {
  const nav::Pose2 before = dynamics_.pose();
  dynamics_.Step(dt);
  const double t = dynamics_.time();
  const auto people = PeopleAt(t);
  if (auto hit = FootprintCollision(scene_, people, dynamics_.pose(), chair_)) {
    // A contact stops the chair where it was. Pushing on against the same thing is the same
    // contact: a new one is recorded for another object or after a second clear of it.
    const bool same = !contacts_.empty() && contacts_.back().what == hit->what &&
                      t - last_contact_s_ < kContactEpisodeS;
    if (!same) contacts_.push_back({t, hit->point, hit->what, hit->hit_class});
    last_contact_s_ = t;
    dynamics_.Halt(FootprintCollision(scene_, people, before, chair_) ? dynamics_.pose() : before);
  }
  // Frames are captured on the camera's schedule; rendering waits until one is taken.
  // Capture k is due at k / camera_hz (computed from k, so rounding never accumulates).
  while (t + 1e-9 >= static_cast<double>(next_capture_) / options_.camera_hz) {
    due_capture_ =
        Capture{static_cast<double>(next_capture_) / options_.camera_hz, dynamics_.pose()};
    ++next_capture_;
  }
}

std::optional<SimCameraFrame> Simulator::TakeFrame() {
  if (!due_capture_) return std::nullopt;
  const Capture c = *due_capture_;
  due_capture_.reset();
  const auto started = std::chrono::steady_clock::now();
  SimCameraFrame frame =
      camera_->Render(c.pose, PeopleAt(c.t_s), start_time_ + nav::FromSeconds(c.t_s),
                      static_cast<std::uint64_t>(options_.seed), frame_sequence_++);
  render_ms_.push_back(
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - started)
          .count());
  return frame;
}

WheelTicks Simulator::ticks() const {
  WheelTicks t = dynamics_.ticks();
  t.stamp = now();
  return t;
}

nav::Result<std::unique_ptr<Simulator>> MakeSimulator(const SimulatorOptions& options,
                                                      const nav::ChairModel& chair,
                                                      nav::Time start_time) {
  auto world = LoadWorld(options.world);
  if (!world.ok()) return world.status();
  nav::Pose2 start;
  if (!options.start_pose.empty()) {
    if (options.start_pose.size() != 3) {
      return nav::Status::Error("invalid_config", "sim.start_pose: expected [x, y, yaw], got " +
                                                      std::to_string(options.start_pose.size()) +
                                                      " numbers");
    }
    start = nav::Pose2(options.start_pose[0], options.start_pose[1], options.start_pose[2]);
  } else if (!options.start.empty()) {
    bool found = false;
    for (const auto& s : world->starts) {
      if (s.name == options.start) start = s.pose, found = true;
    }
    if (!found) {
      return nav::Status::Error(
          "invalid_config",
          "sim.start: world '" + world->name + "' has no start named '" + options.start + "'");
    }
  } else if (!world->starts.empty()) {
    start = world->starts.front().pose;
  }
  return std::make_unique<Simulator>(std::move(world).value(), options, chair, start, start_time);
}

}  // namespace autochair::hw::sim
