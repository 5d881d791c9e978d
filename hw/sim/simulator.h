#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "hw/drive_types.h"
#include "hw/sim/camera/depth_camera.h"
#include "hw/sim/chair_dynamics.h"
#include "hw/sim/collision.h"
#include "hw/sim/scene.h"
#include "hw/sim/world.h"
#include "nav/core/chair_model.h"
#include "nav/core/time.h"

namespace autochair::hw::sim {

struct SimulatorOptions {
  std::string world = "office";    // a bundled world's name, or the path of a world JSON file
  std::string start;               // name of the world's start pose; empty = the first one
  std::vector<double> start_pose;  // [x, y, yaw] (m, m, rad): overrides `start` (door trials)
  int seed = 1;                    // fixes every random draw of the simulator
  double physics_hz = 100.0;       // dynamics and collision substeps, Hz
  double camera_hz = 10.0;         // depth frames, Hz (the paper's rate)
  FactoryControllerOptions controller;
  DepthCameraOptions camera;

  template <class V>
  void VisitFields(V& v) {
    v.Field("world", world, "bundled world name or world file path");
    v.Field("start", start, "name of the start pose in the world (empty = first)");
    v.Field("start_pose", start_pose, "start pose [x, y, yaw] overriding start (empty = by name)");
    v.Field("seed", seed, "random seed of the simulator", nav::Range{0, 2147483647});
    v.Field("physics_hz", physics_hz, "physics substep rate, Hz", nav::Range{20, 2000});
    v.Field("camera_hz", camera_hz, "depth camera frame rate, Hz", nav::Range{1, 60});
    v.Section("controller", controller, "the chair's factory controller");
    v.Section("camera", camera, "the simulated depth camera");
  }
};

// A recorded contact between the footprint and the world.
struct Contact {
  double time_s = 0.0;    // simulated time since the start, s
  Eigen::Vector2d point;  // world frame, m
  std::string what;
  HitClass hit_class = HitClass::kNothing;
};

// The simulated chair in its world: dynamics stepped at physics_hz, people walking, contacts
// recorded (a contact stops the chair where it was), and the depth camera rendering a frame at
// every camera period. Time is the stack's clock; the simulation starts at `start_time`.
class Simulator {
 public:
  Simulator(World world, const SimulatorOptions& options, const nav::ChairModel& chair,
            const nav::Pose2& start_pose, nav::Time start_time);

  // Steps the physics up to `now` (no-op when now is not later than the last step).
  void AdvanceTo(nav::Time now);
  // The joystick the chair receives at `now`; acts after the controller's latency.
  void SetJoystick(const JoystickCommand& command, nav::Time now);

  WheelTicks ticks() const;
  // The newest camera frame due since the last call, rendered at its capture time's pose.
  std::optional<SimCameraFrame> TakeFrame();

  nav::Time now() const;
  double elapsed_s() const { return dynamics_.time(); }
  const nav::Pose2& true_pose() const { return dynamics_.pose(); }
  double true_speed() const { return dynamics_.linear_speed(); }
  const std::vector<Contact>& contacts() const { return contacts_; }
  const World& world() const { return world_; }
  const Scene& scene() const { return scene_; }
  const nav::ChairModel& chair() const { return chair_; }
  const DepthCamera& camera() const { return *camera_; }
  std::vector<SolidCylinder> PeopleAt(double t_s) const;

  // Fault injection for lockstep tests (not thread-safe against an AsyncSimCamera):
  // the factory controller's latency changes to `latency_s` for the commands sent from now on;
  double controller_latency_s() const { return dynamics_.latency_s(); }
  void SetControllerLatency(double latency_s) { dynamics_.set_latency_s(latency_s); }
  // person `index` of the world (in its order) starts walking at `start_s` (simulated s since
  // the start) instead of the world's start_s. Moving a start that has not come yet keeps the
  // person's past unchanged: they stood at the first vertex.
  void SetPersonStart(std::size_t index, double start_s) {
    world_.people.at(index).start_s = start_s;
  }
  // Wall time spent rendering frames, for the benchmark (ms per frame, in render order).
  const std::vector<double>& render_ms() const { return render_ms_; }

 private:
  void PhysicsStep(double dt);

  World world_;
  Scene scene_;
  SimulatorOptions options_;
  nav::ChairModel chair_;
  nav::Time start_time_;
  ChairDynamics dynamics_;
  std::unique_ptr<DepthCamera> camera_;
  std::vector<Contact> contacts_;
  double last_contact_s_ = -1e9;
  std::uint64_t frame_sequence_ = 0;
  // The latest camera capture due but not yet rendered: its time and the chair pose then.
  struct Capture {
    double t_s;
    nav::Pose2 pose;
  };
  std::optional<Capture> due_capture_;
  std::int64_t next_capture_ = 0;  // index of the next capture (0 is at the start)
  std::vector<double> render_ms_;
};

// Loads the world named in options (bundled name or file) and the start pose named there
// (or the first start, or the origin when the world has none); errors name the problem.
nav::Result<std::unique_ptr<Simulator>> MakeSimulator(const SimulatorOptions& options,
                                                      const nav::ChairModel& chair,
                                                      nav::Time start_time);

}  // namespace autochair::hw::sim
