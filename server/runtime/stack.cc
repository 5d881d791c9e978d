#include "server/runtime/stack.h"

#include "hw/sim/bundled_worlds.h"
#include "hw/sim/world_map.h"
#include "server/runtime/stages/device_stages.h"
#include "server/runtime/stages/localization_stage.h"
#include "server/runtime/stages/nav_stage.h"
#include "server/runtime/stages/perception_stage.h"
#include "server/runtime/teleop_stage.h"

namespace autochair::server {

nav::Result<std::shared_ptr<Devices>> BuildStack(const Config& config, Runtime& runtime,
                                                 nav::Time start_time) {
  auto devices = OpenDevices(config, start_time);
  if (!devices.ok()) return devices.status();
  // Tick order: the world moves, sensors are read, localization, perception, navigation and
  // its safety gate, and the drive command goes out last. Localization reads only the
  // odometry and the simulator, perception only the odometry and the frame: neither reads
  // what the other writes, so their order changes no result.
  if ((*devices)->simulator) runtime.AddStage(std::make_unique<SimulatorStage>(*devices));
  auto sensors = std::make_unique<SensorStage>(*devices, config.chair);
  const SensorStage& sensors_ref = *sensors;
  runtime.AddStage(std::move(sensors));
  // The map: the simulated world's ground truth (SLAM and the map store replace it later).
  std::optional<NavMap> map;
  nav::Pose2 map_T_start;
  if (const auto& sim = (*devices)->simulator) {
    map_T_start = sim->true_pose();
    const hw::sim::World* map_world = &sim->world();
    nav::Result<hw::sim::World> other = hw::sim::World{};
    if (!config.nav.map_world.empty()) {
      other = hw::sim::LoadWorld(config.nav.map_world);
      if (!other.ok()) return other.status();
      map_world = &*other;
    }
    if (config.nav.use_map) {
      map = NavMap{hw::sim::WorldOccupancyGrid(*map_world, config.chair), 1, {}};
      for (const auto& goal : map_world->goals) {
        map->destinations.push_back({goal.name, goal.pose});
      }
    }
  }
  runtime.AddStage(
      std::make_unique<LocalizationStage>(*devices, config.nav.localization, map_T_start));
  // The pose is known now: the early sample (pose and status for clients) goes out before
  // perception and navigation, the tick's long part.
  runtime.MarkSamplePoint();
  // The camera's calibration: the simulated camera's model (real cameras add theirs here).
  runtime.AddStage(std::make_unique<PerceptionStage>(config.perception, config.obstacle_memory,
                                                     config.sim.camera.intrinsics,
                                                     config.sim.camera.mount));
  runtime.AddStage(std::make_unique<NavStage>(config.nav, config.chair, std::move(map)));
  const TeleopOptions teleop{config.server.api.teleop_timeout_s, config.server.api.teleop_max_speed,
                             config.server.api.teleop_max_turn_rate};
  runtime.AddStage(std::make_unique<TeleopStage>(teleop, config.nav.safety, config.chair));
  runtime.AddStage(
      std::make_unique<DriveStage>(*devices, sensors_ref, config.chair, config.driver));
  return devices;
}

}  // namespace autochair::server
