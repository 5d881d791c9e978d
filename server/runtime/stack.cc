#include "server/runtime/stack.h"

#include "server/runtime/stages/device_stages.h"
#include "server/runtime/stages/perception_stage.h"

namespace autochair::server {

nav::Result<std::shared_ptr<Devices>> BuildStack(const Config& config, Runtime& runtime,
                                                 nav::Time start_time) {
  auto devices = OpenDevices(config, start_time);
  if (!devices.ok()) return devices.status();
  // Tick order: the world moves, sensors are read, (navigation modules go here), the drive
  // command goes out last.
  if ((*devices)->simulator) runtime.AddStage(std::make_unique<SimulatorStage>(*devices));
  auto sensors = std::make_unique<SensorStage>(*devices, config.chair);
  const SensorStage& sensors_ref = *sensors;
  runtime.AddStage(std::move(sensors));
  // The camera's calibration: the simulated camera's model (real cameras add theirs here).
  runtime.AddStage(std::make_unique<PerceptionStage>(config.perception, config.obstacle_memory,
                                                     config.sim.camera.intrinsics,
                                                     config.sim.camera.mount));
  runtime.AddStage(
      std::make_unique<DriveStage>(*devices, sensors_ref, config.chair, config.driver));
  return devices;
}

}  // namespace autochair::server
