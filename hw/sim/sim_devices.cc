#include "hw/sim/sim_devices.h"

namespace autochair::hw::sim {

std::optional<nav::RgbdFrame> SimCamera::Poll(nav::Time /*now*/) {
  auto frame = sim_.TakeFrame();
  if (!frame || !status_.connected) return std::nullopt;
  ++status_.frames;
  nav::RgbdFrame out = std::move(frame->frame);
  frame->frame = nav::RgbdFrame{};
  last_truth_ = std::make_shared<const SimCameraFrame>(std::move(*frame));
  return out;
}

void SimCamera::SetUnplugged(bool unplugged) {
  status_.connected = !unplugged;
  status_.detail = unplugged ? "unplugged (simulated fault)" : "";
}

void SimDrive::Send(const JoystickCommand& command, nav::Time now) {
  ++sent_;
  sim_.SetJoystick(command, now);
}

std::optional<WheelTicks> SimDrive::PollTicks(nav::Time /*now*/) { return sim_.ticks(); }

DriveStatus SimDrive::status(nav::Time /*now*/) const {
  DriveStatus s;
  s.connected = true;
  s.commands_sent = sent_;
  if (!sim_.contacts().empty()) {
    s.faults.push_back(DriveFault::kContact);
    s.detail = "contact with " + sim_.contacts().back().what;
  }
  return s;
}

}  // namespace autochair::hw::sim
