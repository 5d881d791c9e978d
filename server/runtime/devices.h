#pragma once

#include <memory>

#include "hw/camera_interface.h"
#include "hw/drive_interface.h"
#include "hw/sim/simulator.h"
#include "nav/core/status.h"
#include "server/config/config.h"
#include "server/runtime/thread_priority.h"

namespace autochair::server {

// The devices the stack runs on, chosen by the config: the simulated chair by default.
struct Devices {
  std::unique_ptr<hw::sim::Simulator> simulator;  // null with real devices
  std::unique_ptr<hw::CameraInterface> camera;
  std::unique_ptr<hw::DriveInterface> drive;
};

// Opens the configured devices; the simulation (if any) starts at `start_time`. The simulated
// camera renders inside the tick, as lockstep runs need (repeatable bit for bit).
nav::Result<std::shared_ptr<Devices>> OpenDevices(const Config& config, nav::Time start_time);

// For the real-time runner: a simulated camera becomes an AsyncSimCamera, which renders on its
// own thread like a real camera driver, so the tick takes the newest finished frame instead of
// rendering one. Call before the first tick; other cameras are left as they are. Returns
// whether the camera was replaced.
bool UseAsyncSimCamera(Devices& devices, const hw::sim::SimulatorOptions& sim,
                       const ThreadPriority& priority = kCameraPriority);

}  // namespace autochair::server
