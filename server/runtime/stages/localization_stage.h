#pragma once

#include <memory>

#include "server/runtime/devices.h"
#include "server/runtime/localization_options.h"
#include "server/runtime/stage.h"

namespace autochair::server {

// Publishes map_T_odom and map_T_base. With real devices and no SLAM there is no map pose, and
// the navigator and the safety gate treat that as lost localization.
class LocalizationStage final : public Stage {
 public:
  LocalizationStage(std::shared_ptr<Devices> devices, const LocalizationOptions& options,
                    const nav::Pose2& map_T_start);
  std::string_view name() const override { return "localization"; }
  void Step(const TickContext& tick, RuntimeState& state) override;

 private:
  std::shared_ptr<Devices> devices_;
  LocalizationOptions options_;
  nav::Pose2 map_T_start_;
  std::optional<nav::Time> last_update_;
};

}  // namespace autochair::server
