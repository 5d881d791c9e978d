#include "server/runtime/stages/localization_stage.h"

namespace autochair::server {

LocalizationStage::LocalizationStage(std::shared_ptr<Devices> devices,
                                     const LocalizationOptions& options,
                                     const nav::Pose2& map_T_start)
    : devices_(std::move(devices)), options_(options), map_T_start_(map_T_start) {}

void LocalizationStage::Step(const TickContext& tick, RuntimeState& state) {
  if (!state.odometry) return;
  const nav::Pose2& odom_T_base = state.odometry->value.odom_T_base;
  if (options_.source == "odometry") {
    // The odometry starts at the identity where the chair was switched on: at map_T_start.
    if (!state.map_T_odom) state.map_T_odom = nav::MakeStamped(tick.now, map_T_start_);
    state.map_T_odom->stamp = tick.now;  // dead reckoning is as fresh as the odometry
  } else if (devices_->simulator) {
    const double period = 1.0 / options_.update_hz;
    if (!last_update_ || nav::ToSeconds(tick.now - *last_update_) >= period - 1e-9) {
      // The world frame of the simulator is the map frame of its ground-truth map.
      const nav::Pose2 map_T_base = devices_->simulator->true_pose();
      state.map_T_odom = nav::MakeStamped(tick.now, map_T_base * odom_T_base.inverse());
      last_update_ = tick.now;
    }
  }
  if (!state.map_T_odom) return;
  state.map_T_base = nav::MakeStamped(state.odometry->stamp, state.map_T_odom->value * odom_T_base);
}

}  // namespace autochair::server
