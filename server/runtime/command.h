#pragma once

#include <optional>
#include <string>
#include <variant>
#include <vector>

#include <memory>

#include "nav/core/grid.h"
#include "nav/core/pose2.h"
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

using Command = std::variant<StopCommand, ResumeCommand, GoalCommand, CancelCommand, SetMapCommand,
                             SetZonesCommand>;

}  // namespace autochair::server
