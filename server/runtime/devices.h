#pragma once

#include <memory>

#include "hw/camera_interface.h"
#include "hw/drive_interface.h"
#include "hw/sim/simulator.h"
#include "nav/core/status.h"
#include "server/config/config.h"

namespace autochair::server {

// The devices the stack runs on, chosen by the config: the simulated chair by default.
struct Devices {
  std::unique_ptr<hw::sim::Simulator> simulator;  // null with real devices
  std::unique_ptr<hw::CameraInterface> camera;
  std::unique_ptr<hw::DriveInterface> drive;
};

// Opens the configured devices; the simulation (if any) starts at `start_time`.
nav::Result<std::shared_ptr<Devices>> OpenDevices(const Config& config, nav::Time start_time);

}  // namespace autochair::server
