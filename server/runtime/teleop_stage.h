#pragma once

#include <optional>

#include "nav/core/chair_model.h"
#include "nav/costmap/footprint.h"
#include "nav/costmap/zone_layer.h"
#include "nav/executive/safety_gate.h"
#include "server/runtime/stage.h"

namespace autochair::server {

struct TeleopOptions {
  double timeout_s = 0.3;      // dead-man: silent this long and the chair stops, s
  double max_speed = 0.5;      // m/s
  double max_turn_rate = 0.8;  // rad/s
};

// Teleop for guided mapping. Runs after the nav stage and before the drive stage: while a
// teleop stream is live (a message within timeout_s) and no mission is active, the stream's
// velocity, capped, goes through the same safety gate (same options, same local costmap, same
// input ages, slow zones) and replaces cmd_vel, which the drive stage sends. When the stream
// goes silent the request is zero, so the chair stops; a mission always takes precedence, and
// a latched e-stop zeroes the drive as for any command.
class TeleopStage final : public Stage {
 public:
  TeleopStage(const TeleopOptions& options, const nav::executive::SafetyGateOptions& safety,
              const nav::ChairModel& chair);
  std::string_view name() const override { return "teleop"; }
  void OnCommand(const Command& command, RuntimeState& state) override;
  void Step(const TickContext& tick, RuntimeState& state) override;

 private:
  TeleopOptions options_;
  nav::executive::SafetyGateOptions safety_;
  nav::costmap::Footprint footprint_;
  nav::costmap::ZoneLayer zones_;
  nav::Twist requested_;
};

}  // namespace autochair::server
