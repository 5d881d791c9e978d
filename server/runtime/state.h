#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "hw/camera_interface.h"
#include "hw/drive_types.h"
#include "nav/core/moving_obstacle.h"
#include "nav/core/odometry.h"
#include "nav/core/pose2.h"
#include "nav/core/rgbd_frame.h"
#include "nav/core/stamped.h"
#include "nav/core/time.h"
#include "nav/core/twist.h"
#include "nav/costmap/costmap.h"
#include "nav/executive/navigator.h"
#include "nav/perception/obstacle_memory.h"
#include "nav/perception/obstacle_tracker.h"
#include "nav/perception/perception_types.h"
#include "server/runtime/stages/door_mission.h"

namespace autochair::server {

// What the simulator knows and the stack must not: for tests, benchmarks and the live view.
struct SimTruth {
  nav::Pose2 world_T_base;
  double speed = 0.0;  // m/s
  int contacts = 0;
  std::string last_contact;
};

// What the navigation stack is doing, for the UI, telemetry, tests and the benchmark.
struct NavStatus {
  nav::executive::MissionState mission = nav::executive::MissionState::kIdle;
  std::optional<nav::executive::NavGoal> goal;  // the waypoint being driven to
  std::size_t waypoints_left = 0;               // including the current one
  nav::Status failure;                          // why the last mission failed (ok if it did not)
  std::shared_ptr<const std::vector<nav::Pose2>> path;  // the global path being followed
  std::string control_status = "no_path";               // the local controller's, e.g. "following"
  std::string gate_reason = "ok";                       // the safety gate's last verdict code
  std::string gate_message;                             // for the rider; empty when ok
  double control_ms = 0.0;                              // wall time of the last controller step
  double plan_ms = 0.0;                                 // wall time of the last global plan
  std::int64_t plans = 0;                               // global plans made so far
  bool costmaps_current = false;  // false: some layer is stale (the chair stops)
  // The newest navigator events, oldest first (bounded), and how many there were in all.
  std::vector<nav::executive::NavigatorEvent> events;
  std::int64_t events_total = 0;
  std::shared_ptr<const nav::costmap::Costmap> local_costmap;
  std::shared_ptr<const nav::costmap::Costmap> global_costmap;
  DoorStatus door;  // the door traversal's, when one ran
  // People walking, as the tracker follows them (what the controller avoids), and the newest
  // frame's obstacle points that the map does not explain (map frame, m; new each frame).
  std::vector<nav::MovingObstacle> moving_obstacles;
  std::shared_ptr<const std::vector<Eigen::Vector2d>> obstacle_points;
};

// Everything the stack knows, owned by the tick thread. Stages read and write it in order during
// a tick; nothing outside the tick thread touches it (others read Snapshots).
struct RuntimeState {
  std::int64_t tick = 0;  // ticks completed before this one
  nav::Time now{};        // time of the current tick

  bool estop_latched = false;
  std::string estop_reason;

  // Devices.
  std::shared_ptr<const nav::RgbdFrame> frame;  // newest camera frame (stamp inside)
  hw::CameraStatus camera_status;
  std::optional<nav::Stamped<nav::Odometry>> odometry;  // wheel odometry in odom
  hw::DriveStatus drive_status;

  // Perception: the newest processed frame (base frame, stamped with its capture time), why the
  // latest camera frame was refused (ok when it was not), and the 3D memory's occupied columns
  // (map frame) as of memory_stamp.
  std::shared_ptr<const nav::perception::PerceptionFrame> perception;
  nav::Status perception_status;
  std::shared_ptr<const nav::perception::Cells2D> memory_cells;
  nav::Time memory_stamp{};
  // Where people the navigation stage tracks have walked and left (map frame): the perception
  // stage makes the memory forget them on its next step, then empties this.
  std::vector<nav::perception::VacatedDisc> vacated;

  // Localization: the latest correction of the odometry into the map (stamped when it was
  // made) and the chair's map pose (stamped with the odometry it was computed from).
  std::optional<nav::Stamped<nav::Pose2>> map_T_odom;
  std::optional<nav::Stamped<nav::Pose2>> map_T_base;

  NavStatus nav;

  // The velocity the navigation stack asks for (after the safety gate), and what the driver
  // sent to the chair for it this tick.
  std::optional<nav::Stamped<nav::Twist>> cmd_vel;
  hw::JoystickCommand joystick;

  std::optional<SimTruth> sim;

  // What the stack is for: "idle", "localization" or "mapping" (ModeCommand).
  std::string mode = "localization";
  // The latest initial pose a person gave, stamped when it was applied (InitialPoseCommand).
  std::optional<nav::Stamped<nav::Pose2>> initial_pose;
  // Teleop (guided mapping): driving from a dead-man stream; `last_message` is the tick time
  // the newest message was applied at.
  bool teleop_active = false;
  std::optional<nav::Time> teleop_last_message;
};

}  // namespace autochair::server
