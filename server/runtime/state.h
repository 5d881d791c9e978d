#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "hw/camera_interface.h"
#include "hw/drive_types.h"
#include "nav/core/odometry.h"
#include "nav/core/pose2.h"
#include "nav/core/rgbd_frame.h"
#include "nav/core/stamped.h"
#include "nav/core/time.h"
#include "nav/core/twist.h"
#include "nav/perception/obstacle_memory.h"
#include "nav/perception/perception_types.h"

namespace autochair::server {

// What the simulator knows and the stack must not: for tests, benchmarks and the live view.
struct SimTruth {
  nav::Pose2 world_T_base;
  double speed = 0.0;  // m/s
  int contacts = 0;
  std::string last_contact;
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
  // (odom frame) as of memory_stamp.
  std::shared_ptr<const nav::perception::PerceptionFrame> perception;
  nav::Status perception_status;
  std::shared_ptr<const nav::perception::Cells2D> memory_cells;
  nav::Time memory_stamp{};

  // Localization: the latest correction of the odometry into the map (stamped when it was
  // made) and the chair's map pose (stamped with the odometry it was computed from).
  std::optional<nav::Stamped<nav::Pose2>> map_T_odom;
  std::optional<nav::Stamped<nav::Pose2>> map_T_base;

  // The velocity the navigation stack asks for (after the safety gate), and what the driver
  // sent to the chair for it this tick.
  std::optional<nav::Stamped<nav::Twist>> cmd_vel;
  hw::JoystickCommand joystick;

  std::optional<SimTruth> sim;
};

}  // namespace autochair::server
