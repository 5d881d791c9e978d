#pragma once

#include <memory>

#include "nav/core/options.h"
#include "server/runtime/devices.h"
#include "server/runtime/stage.h"

namespace autochair::server {

struct LocalizationOptions {
  // Where the map pose comes from until SLAM provides it: "sim_truth" corrects the wheel
  // odometry from the simulator's ground truth at update_hz (as a localizer publishing
  // map_T_odom would); "odometry" trusts the wheel odometry from the start pose for ever.
  std::string source = "sim_truth";
  double update_hz = 1.0;  // corrections per second (sim_truth), Hz

  template <class V>
  void VisitFields(V& v) {
    v.OneOf("source", source, "map pose source until SLAM: sim_truth or odometry",
            {"sim_truth", "odometry"});
    v.Field("update_hz", update_hz, "localization corrections per second, Hz",
            nav::Range{0.1, 100});
  }
};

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
