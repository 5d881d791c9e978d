#pragma once

#include <memory>
#include <optional>

#include "hw/camera_interface.h"
#include "hw/drive_interface.h"
#include "hw/sim/simulator.h"

namespace autochair::hw::sim {

// The simulator's camera behind the interface every camera has. Also keeps the newest frame's
// ground truth (labels, true depth) for scoring.
class SimCamera final : public CameraInterface {
 public:
  explicit SimCamera(Simulator& sim) : sim_(sim) {}
  std::string_view name() const override { return "sim-camera"; }
  std::optional<nav::RgbdFrame> Poll(nav::Time now) override;
  CameraStatus status() const override { return status_; }
  // Fault injection for tests: an unplugged camera delivers nothing (frames still render and
  // are dropped, so the world keeps its timing) and reports itself disconnected.
  void SetUnplugged(bool unplugged);
  // Ground truth of the frame Poll returned last (empty before the first frame).
  const std::shared_ptr<const SimCameraFrame>& last_truth() const { return last_truth_; }

 private:
  Simulator& sim_;
  CameraStatus status_{true, 0, 0, ""};
  std::shared_ptr<const SimCameraFrame> last_truth_;
};

// The simulator's drive: joystick in, encoder ticks out, a contact reported as a fault.
class SimDrive final : public DriveInterface {
 public:
  explicit SimDrive(Simulator& sim) : sim_(sim) {}
  std::string_view name() const override { return "sim-drive"; }
  void Send(const JoystickCommand& command, nav::Time now) override;
  std::optional<WheelTicks> PollTicks(nav::Time now) override;
  DriveStatus status(nav::Time now) const override;

 private:
  Simulator& sim_;
  std::uint64_t sent_ = 0;
};

}  // namespace autochair::hw::sim
