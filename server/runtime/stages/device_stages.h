#pragma once

#include <memory>

#include "hw/driver/encoder_monitor.h"
#include "hw/driver/frame_monitor.h"
#include "hw/driver/wheel_odometry.h"
#include "hw/driver/wheelchair_driver.h"
#include "server/runtime/devices.h"
#include "server/runtime/stage.h"

namespace autochair::server {

// First stage of a tick: moves the simulated world to the tick's time.
class SimulatorStage final : public Stage {
 public:
  explicit SimulatorStage(std::shared_ptr<Devices> devices) : devices_(std::move(devices)) {}
  std::string_view name() const override { return "simulator"; }
  void Step(const TickContext& tick, RuntimeState& state) override;

 private:
  std::shared_ptr<Devices> devices_;
};

// Reads the camera and the encoders: the newest frame and the wheel odometry. A frame that is
// not new data (a frozen driver's repeat) is refused, so the newest frame ages and the gate
// stops the chair; encoders that freeze while driven, or jump, add a drive fault.
class SensorStage final : public Stage {
 public:
  SensorStage(std::shared_ptr<Devices> devices, const nav::ChairModel& chair)
      : devices_(std::move(devices)), odometry_(chair), encoders_(chair) {}
  std::string_view name() const override { return "sensors"; }
  void Step(const TickContext& tick, RuntimeState& state) override;
  double left_speed() const { return odometry_.left_speed(); }
  double right_speed() const { return odometry_.right_speed(); }

 private:
  std::shared_ptr<Devices> devices_;
  hw::WheelOdometry odometry_;
  hw::FrameMonitor frames_;
  hw::EncoderMonitor encoders_;
};

// Last stage of a tick: turns the gated velocity command into joystick deflections and sends
// them. A latched e-stop or an active drive fault sends zero.
class DriveStage final : public Stage {
 public:
  DriveStage(std::shared_ptr<Devices> devices, const SensorStage& sensors,
             const nav::ChairModel& chair, const hw::DriverOptions& options)
      : devices_(std::move(devices)), sensors_(sensors), driver_(chair, options) {}
  std::string_view name() const override { return "drive"; }
  void Step(const TickContext& tick, RuntimeState& state) override;

 private:
  std::shared_ptr<Devices> devices_;
  const SensorStage& sensors_;
  hw::WheelchairDriver driver_;
};

}  // namespace autochair::server
