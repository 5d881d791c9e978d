#include "server/runtime/devices.h"

#include "hw/openni2/openni2_camera.h"
#include "hw/replay/replay_camera.h"
#include "hw/rnet/rnet_drive.h"
#include "hw/serial/serial_drive.h"
#include "hw/sim/sim_devices.h"
#include "server/runtime/async_sim_camera.h"

namespace autochair::server {

nav::Result<std::shared_ptr<Devices>> OpenDevices(const Config& config, nav::Time start_time) {
  auto devices = std::make_shared<Devices>();
  const bool needs_sim = config.devices.camera == "sim" || config.devices.drive == "sim";
  if (needs_sim) {
    auto sim = hw::sim::MakeSimulator(config.sim, config.chair, start_time);
    if (!sim.ok()) return sim.status();
    devices->simulator = std::move(sim).value();
  }
  if (config.devices.camera == "sim") {
    devices->camera = std::make_unique<hw::sim::SimCamera>(*devices->simulator);
  } else if (config.devices.camera == "openni2") {
    // A missing device is not an error: the camera keeps retrying and reports why in /readyz.
    auto openni2 = hw::openni2::OpenOpenNi2Camera(config.devices.openni2);
    if (!openni2.ok()) return openni2.status();
    devices->camera = std::move(openni2).value();
  } else {
    auto replay = hw::ReplayCamera::Open(config.devices.replay_dir, config.devices.replay_loop);
    if (!replay.ok()) return replay.status();
    devices->camera = std::move(replay).value();
  }
  if (config.devices.drive == "sim") {
    devices->drive = std::make_unique<hw::sim::SimDrive>(*devices->simulator);
  } else if (config.devices.drive == "rnet") {
    auto rnet = hw::rnet::OpenRnetDrive(config.devices.rnet);
    if (!rnet.ok()) return rnet.status();
    devices->drive = std::move(rnet).value();
  } else {
    auto serial = hw::serial::SerialDrive::Open(config.devices.serial);
    if (!serial.ok()) return serial.status();
    devices->drive = std::move(serial).value();
  }
  return devices;
}

bool UseAsyncSimCamera(Devices& devices, const hw::sim::SimulatorOptions& sim,
                       const ThreadPriority& priority) {
  if (!devices.simulator || !dynamic_cast<hw::sim::SimCamera*>(devices.camera.get())) return false;
  devices.camera = std::make_unique<AsyncSimCamera>(*devices.simulator, sim.camera_hz,
                                                    static_cast<std::uint64_t>(sim.seed), priority);
  return true;
}

}  // namespace autochair::server
