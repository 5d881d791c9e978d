#pragma once

#include <atomic>
#include <memory>

#include "nav/core/camera_model.h"
#include "nav/core/rgbd_frame.h"
#include "nav/core/status.h"
#include "nav/core/time.h"
#include "nav/perception/depth_rays.h"
#include "nav/perception/laser_scan.h"
#include "nav/perception/perception_options.h"
#include "nav/perception/perception_types.h"

namespace autochair::nav::perception {

// The fast low-level pipeline: one depth frame in, labelled cloud, 2D obstacle / drop-off /
// ground cells and a laser scan out. Order of work (each step is a free function of its own):
//   DepthToCloud -> EstimateSurfaces (normals, denoising) -> Segment (ground, obstacles, drop-offs)
//   -> VoxelFilter
//   -> ProjectToCells and ScanProjector::Project.
// Segmentation runs on the organised image before the voxel filter: image neighbours make
// normals and region growing cheap at full resolution, and the voxel filter then only sizes
// the output for the 3D memory (keeping the most dangerous label per voxel).
//
// Failures are typed and no frame is returned with them, so a consumer can never mistake
// missing data for "no obstacles": "invalid_config", "bad_mount" (non-finite camera pose),
// "frame_size_mismatch", "intrinsics_mismatch", "stale_frame" (older than max_frame_age_s, or
// as far in the future), "no_valid_depth".
class PerceptionPipeline {
 public:
  // Precomputes the per-pixel rays and the scan's visible-floor extents.
  PerceptionPipeline(PerceptionOptions options, CameraIntrinsics intrinsics, CameraMount mount);

  // Safe to call from several threads at once; a frame stream on one thread reuses the
  // pipeline's scratch buffers and allocates only the returned frame.
  Result<PerceptionFrame> Process(const RgbdFrame& frame, Time now) const;

  // Ok, or why every Process call will fail (bad options, intrinsics or mount).
  const Status& status() const { return status_; }
  const PerceptionOptions& options() const { return options_; }
  // Whether frames with intrinsics `k` are the ones the rays were made for (size and
  // calibration), i.e. Process will not refuse them as "frame_size_mismatch" or
  // "intrinsics_mismatch".
  bool MadeFor(const CameraIntrinsics& k) const;
  const DepthRays& rays() const { return rays_; }
  const ScanProjector& scan_projector() const { return scan_; }
  double min_range() const { return min_range_; }  // effective depth limits, m: the tighter
  double max_range() const { return max_range_; }  // of the options' and the camera's

 private:
  Status CheckFrame(const RgbdFrame& frame, Time now) const;

  // Intermediate images and tables of one Process call, kept between calls: scratch, not state
  // (a copied pipeline starts with its own, empty). A call that finds it in use by another
  // thread works in a temporary one instead.
  struct Workspace;
  class WorkspaceSlot {
   public:
    WorkspaceSlot();
    WorkspaceSlot(const WorkspaceSlot&);
    WorkspaceSlot& operator=(const WorkspaceSlot&) { return *this; }
    ~WorkspaceSlot();

    // The slot's workspace, or nullptr when another call holds it; Release it after use.
    Workspace* TryAcquire();
    void Release() { busy_.store(false, std::memory_order_release); }

   private:
    std::unique_ptr<Workspace> workspace_;
    std::atomic<bool> busy_{false};
  };

  PerceptionOptions options_;
  CameraIntrinsics intrinsics_;
  CameraMount mount_;
  Status status_;
  double min_range_ = 0.0;
  double max_range_ = 0.0;
  DepthRays rays_;
  ScanProjector scan_;
  mutable WorkspaceSlot workspace_;
};

}  // namespace autochair::nav::perception
