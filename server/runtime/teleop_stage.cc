#include "server/runtime/teleop_stage.h"

#include <algorithm>

namespace autochair::server {

TeleopStage::TeleopStage(const TeleopOptions& options,
                         const nav::executive::SafetyGateOptions& safety,
                         const nav::ChairModel& chair)
    : options_(options), safety_(safety), footprint_(nav::costmap::Footprint::FromChair(chair)) {}

void TeleopStage::OnCommand(const Command& command, RuntimeState& state) {
  if (const auto* teleop = std::get_if<TeleopCommand>(&command)) {
    requested_.linear = std::clamp(teleop->twist.linear, -options_.max_speed, options_.max_speed);
    requested_.angular =
        std::clamp(teleop->twist.angular, -options_.max_turn_rate, options_.max_turn_rate);
    state.teleop_last_message = state.now;
  } else if (const auto* zones = std::get_if<SetZonesCommand>(&command)) {
    zones_.SetZones(zones->zones);
  } else if (std::holds_alternative<StopCommand>(command) ||
             std::holds_alternative<GoalCommand>(command)) {
    // A stop or a new mission ends the stream: it must be started again on purpose.
    state.teleop_last_message.reset();
  }
}

void TeleopStage::Step(const TickContext& tick, RuntimeState& state) {
  const bool live = state.teleop_last_message &&
                    nav::ToSeconds(tick.now - *state.teleop_last_message) <= options_.timeout_s;
  if (!state.teleop_last_message || nav::executive::IsActive(state.nav.mission)) {
    state.teleop_active = false;
    state.teleop_last_message.reset();
    return;  // the navigator's gated command stands
  }
  state.teleop_active = live;
  nav::executive::SafetyInput gate;
  gate.command = live ? requested_ : nav::Twist{};
  gate.now = tick.now;
  gate.estop_latched = state.estop_latched;
  if (state.perception) gate.camera_stamp = state.perception->stamp;
  if (state.odometry) {
    gate.odometry_stamp = state.odometry->stamp;
    gate.velocity = state.odometry->value.velocity;
  }
  if (state.map_T_odom) gate.localization_stamp = state.map_T_odom->stamp;
  if (state.map_T_base && state.nav.local_costmap) {
    gate.map_T_base = state.map_T_base->value;
    gate.local_costmap = state.nav.local_costmap.get();
    gate.zone_speed_limit = zones_.SpeedLimitAt(gate.map_T_base.translation());
  }
  gate.footprint = footprint_;
  const nav::executive::SafetyVerdict verdict = nav::executive::Gate(gate, safety_);
  state.cmd_vel = nav::MakeStamped(tick.now, verdict.command);
  state.nav.gate_reason = std::string(verdict.code());
  state.nav.gate_message = verdict.message;
  // Once silent and stopped, the stream is over.
  if (!live) state.teleop_last_message.reset();
}

}  // namespace autochair::server
