#include "server/runtime/stages/device_stages.h"

namespace autochair::server {

void SimulatorStage::Step(const TickContext& tick, RuntimeState& state) {
  auto& sim = *devices_->simulator;
  sim.AdvanceTo(tick.now);
  SimTruth truth;
  truth.world_T_base = sim.true_pose();
  truth.speed = sim.true_speed();
  truth.contacts = static_cast<int>(sim.contacts().size());
  if (!sim.contacts().empty()) truth.last_contact = sim.contacts().back().what;
  state.sim = truth;
}

void SensorStage::Step(const TickContext& tick, RuntimeState& state) {
  if (auto frame = devices_->camera->Poll(tick.now)) {
    if (frames_.Accept(*frame, state.frame.get())) {
      state.frame = std::make_shared<const nav::RgbdFrame>(std::move(*frame));
    }
  }
  state.camera_status = devices_->camera->status();
  if (!frames_.problem().empty()) state.camera_status.detail = frames_.problem();
  const std::optional<hw::WheelTicks> ticks = devices_->drive->PollTicks(tick.now);
  const int jumps = odometry_.jumps();
  if (ticks && odometry_.Update(*ticks)) state.odometry = odometry_.odometry();
  // state.joystick is what the drive stage sent last tick: the deflection in force now.
  encoders_.Update(tick.now, state.joystick, ticks, odometry_.jumps() > jumps);
  state.drive_status = devices_->drive->status(tick.now);
  encoders_.AddFaults(state.drive_status);
}

void DriveStage::Step(const TickContext& tick, RuntimeState& state) {
  hw::JoystickCommand command;
  if (!state.estop_latched && state.drive_status.faults.empty()) {
    command =
        driver_.Update(state.cmd_vel, sensors_.left_speed(), sensors_.right_speed(), tick.now);
  } else {
    // Clear the driver's loop memory so motion resumes from zero after the stop.
    (void)driver_.Update(std::nullopt, 0.0, 0.0, tick.now);
  }
  state.joystick = command;
  devices_->drive->Send(command, tick.now);
}

}  // namespace autochair::server
