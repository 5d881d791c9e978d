#pragma once

#include <memory>

#include "nav/perception/obstacle_memory.h"
#include "nav/perception/perception_pipeline.h"
#include "server/runtime/pose_history.h"
#include "server/runtime/stage.h"

namespace autochair::server {

// Runs the low-level pipeline on every new camera frame and inserts the result into the 3D
// obstacle memory (map frame, at the chair's map pose when the frame was taken; localization
// runs before this stage, and without a map pose nothing is inserted). A frame the pipeline refuses
// leaves the last result in place to age: consumers check its stamp, so missing data reads as
// stale, never as "no obstacles"; the refusal's reason is kept in the state.
// The rays are made for the configured camera model; frames from a device with its own
// calibration (an OpenNI2 camera reports its field of view, a recording its camera.json) make
// the stage rebuild them for that calibration, once per change.
class PerceptionStage final : public Stage {
 public:
  PerceptionStage(const nav::perception::PerceptionOptions& options,
                  const nav::perception::ObstacleMemoryOptions& memory,
                  const nav::CameraIntrinsics& intrinsics, const nav::CameraMount& mount);
  std::string_view name() const override { return "perception"; }
  void Step(const TickContext& tick, RuntimeState& state) override;

 private:
  void ForgetVacated(RuntimeState& state);
  void PublishMemory(RuntimeState& state, nav::Time stamp);

  nav::CameraMount mount_;  // for rays made anew (the options are the pipeline's)
  std::unique_ptr<nav::perception::PerceptionPipeline> pipeline_;
  nav::perception::ObstacleMemory memory_;
  Eigen::Vector3f sensor_origin_base_;
  PoseHistory poses_;  // map_T_base by stamp
  std::shared_ptr<const nav::RgbdFrame> last_frame_;
};

}  // namespace autochair::server
