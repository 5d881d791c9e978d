#include "server/runtime/stages/perception_stage.h"

namespace autochair::server {
namespace {

constexpr double kOdometryHistoryS = 2.0;       // odometry kept to place older frames, s
constexpr double kOdometryExtrapolateS = 0.15;  // a frame this much newer still fits, s

}  // namespace

PerceptionStage::PerceptionStage(const nav::perception::PerceptionOptions& options,
                                 const nav::perception::ObstacleMemoryOptions& memory,
                                 const nav::CameraIntrinsics& intrinsics,
                                 const nav::CameraMount& mount)
    : pipeline_(options, intrinsics, mount),
      memory_(memory),
      sensor_origin_base_(mount.base_T_camera().translation().cast<float>()),
      odometry_(kOdometryHistoryS, kOdometryExtrapolateS) {}

void PerceptionStage::Step(const TickContext& tick, RuntimeState& state) {
  if (state.odometry)
    odometry_.Add(nav::MakeStamped(state.odometry->stamp, state.odometry->value.odom_T_base));
  if (!state.frame || state.frame == last_frame_) return;
  last_frame_ = state.frame;
  auto result = pipeline_.Process(*state.frame, tick.now);
  state.perception_status = result.status();
  if (!result.ok()) return;
  auto frame = std::make_shared<const nav::perception::PerceptionFrame>(std::move(result).value());
  state.perception = frame;
  // The memory is in the odometry frame: insert the frame where the chair was when it was taken.
  const auto odom_T_base_at_capture = odometry_.At(frame->stamp);
  if (!odom_T_base_at_capture) return;
  const Eigen::Isometry3f odom_T_base = nav::ToIsometry3(*odom_T_base_at_capture).cast<float>();
  memory_.Insert(frame->cloud, odom_T_base, sensor_origin_base_);
  const auto& o = memory_.options();
  state.memory_cells = std::make_shared<const nav::perception::Cells2D>(
      memory_.OccupiedCells2D(static_cast<float>(o.z_min), static_cast<float>(o.z_max)));
  state.memory_stamp = frame->stamp;
}

}  // namespace autochair::server
