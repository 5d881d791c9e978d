#pragma once

#include <optional>
#include <string>
#include <variant>
#include <vector>

#include <memory>

#include "nav/core/grid.h"
#include "nav/core/pose2.h"
#include "nav/core/twist.h"
#include "nav/costmap/zone_layer.h"

namespace autochair::server {

// Commands from the server threads into the stack, applied at the start of the next tick.
// Later modules add their own alternatives (goals, map edits, mode changes, ...).

// Latches the e-stop: the drive output is zero until a ResumeCommand.
struct StopCommand {
  std::string reason;  // shown to the rider, e.g. "STOP pressed on the tablet"
  std::string source;  // who asked (account name or subsystem)
};

// Releases a latched e-stop.
struct ResumeCommand {
  std::string source;
};

// One stop of a mission: a map pose, or the name of a destination ("kitchen").
struct GoalSpec {
  std::optional<nav::Pose2> pose;
  std::string destination;
};

// Starts a mission through the goals (the last is where the rider wants to be).
struct GoalCommand {
  std::vector<GoalSpec> goals;
  std::string source;
};

// Ends the running mission; the chair stops and the rider has control.
struct CancelCommand {
  std::string reason;
  std::string source;
};

// Replaces the map the stack navigates on (a corrected floor plan); a running mission replans.
struct SetMapCommand {
  std::shared_ptr<const nav::Grid> grid;
  std::uint64_t version = 0;  // must differ from the current map's
  std::string source;
};

// Replaces the keep-out and slow zones; a running mission replans.
struct SetZonesCommand {
  std::vector<nav::costmap::Zone> zones;
  std::string source;
};

// Switches what the stack is for: "idle" (no missions), "localization" (navigate on a stored
// map) or "mapping" (build a map while guided). The API refuses "mapping" until SLAM lands.
struct ModeCommand {
  std::string mode;
  std::string source;
};

// Where the chair is, told by a person (the localization may start from it).
struct InitialPoseCommand {
  nav::Pose2 map_T_base;
  double sigma_xy = 0.5;   // standard deviation of the position, m
  double sigma_yaw = 0.5;  // standard deviation of the heading, rad
  std::string source;
};

// One message of a teleop stream (guided mapping): drive at this velocity until the next
// message, or stop once the stream has been silent for the dead-man timeout. It passes the
// safety gate like the navigator's requests.
struct TeleopCommand {
  nav::Twist twist;  // base frame: m/s, rad/s
  std::string source;
};

// "Go through the door ahead". The API refuses it until door traversal lands in the stack.
struct DoorCommand {
  std::string source;
};

using Command =
    std::variant<StopCommand, ResumeCommand, GoalCommand, CancelCommand, SetMapCommand,
                 SetZonesCommand, ModeCommand, InitialPoseCommand, TeleopCommand, DoorCommand>;

}  // namespace autochair::server
