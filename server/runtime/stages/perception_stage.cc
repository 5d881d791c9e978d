#include "server/runtime/stages/perception_stage.h"

#include "nav/core/log.h"

namespace autochair::server {
namespace {

constexpr double kPoseHistoryS = 2.0;       // poses kept to place older frames, s
constexpr double kPoseExtrapolateS = 0.15;  // a frame this much newer still fits, s

}  // namespace

PerceptionStage::PerceptionStage(const nav::perception::PerceptionOptions& options,
                                 const nav::perception::ObstacleMemoryOptions& memory,
                                 const nav::CameraIntrinsics& intrinsics,
                                 const nav::CameraMount& mount)
    : mount_(mount),
      pipeline_(std::make_unique<nav::perception::PerceptionPipeline>(options, intrinsics, mount)),
      memory_(memory),
      sensor_origin_base_(mount.base_T_camera().translation().cast<float>()),
      poses_(kPoseHistoryS, kPoseExtrapolateS) {}

void PerceptionStage::Step(const TickContext& tick, RuntimeState& state) {
  if (state.map_T_base) poses_.Add(*state.map_T_base);
  ForgetVacated(state);
  if (!state.frame || state.frame == last_frame_) return;
  last_frame_ = state.frame;
  if (!pipeline_->MadeFor(state.frame->intrinsics)) {
    // A device with its own calibration: rays for it, unless it is unusable (the old pipeline
    // then refuses the frame with the reason).
    auto adopted = std::make_unique<nav::perception::PerceptionPipeline>(
        pipeline_->options(), state.frame->intrinsics, mount_);
    if (adopted->status().ok()) {
      const nav::CameraIntrinsics& k = state.frame->intrinsics;
      LOG_INFO("perception") << "camera calibration " << k.width << "x" << k.height << " fx "
                             << k.fx << " fy " << k.fy << " cx " << k.cx << " cy " << k.cy
                             << ": depth rays rebuilt for it";
      pipeline_ = std::move(adopted);
    }
  }
  auto result = pipeline_->Process(*state.frame, tick.now);
  state.perception_status = result.status();
  if (!result.ok()) return;
  auto frame = std::make_shared<const nav::perception::PerceptionFrame>(std::move(result).value());
  state.perception = frame;
  // The memory is in the map frame, not odom: wheel odometry misses the yaw the casters cause
  // when they swing round (up to 8 deg over 0.3 m), so frames kept in odom before and after a
  // swing disagree by 5 cm at a door 1 m away, which closes a 0.9 m doorway; the localizer's map
  // pose has that yaw. Insert the frame where the chair was when it was taken.
  const auto map_T_base_at_capture = poses_.At(frame->stamp);
  if (!map_T_base_at_capture) return;
  const Eigen::Isometry3f map_T_base = nav::ToIsometry3(*map_T_base_at_capture).cast<float>();
  memory_.Insert(frame->cloud, map_T_base, sensor_origin_base_);
  PublishMemory(state, frame->stamp);
}

void PerceptionStage::ForgetVacated(RuntimeState& state) {
  if (state.vacated.empty()) return;
  std::size_t freed = 0;
  for (const nav::perception::VacatedDisc& d : state.vacated) {
    freed += memory_.ForgetColumns(d.centre.cast<float>(), static_cast<float>(d.radius));
  }
  state.vacated.clear();
  // Published now, not with the next frame: the chair may be stopped beside that voxel.
  if (freed > 0) PublishMemory(state, state.memory_stamp);
}

void PerceptionStage::PublishMemory(RuntimeState& state, nav::Time stamp) {
  const auto& o = memory_.options();
  state.memory_cells = std::make_shared<const nav::perception::Cells2D>(
      memory_.OccupiedCells2D(static_cast<float>(o.z_min), static_cast<float>(o.z_max)));
  state.memory_stamp = stamp;
}

}  // namespace autochair::server
