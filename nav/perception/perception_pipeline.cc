#include "nav/perception/perception_pipeline.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>

#include "nav/perception/depth_to_cloud.h"
#include "nav/perception/normals.h"
#include "nav/perception/projection.h"
#include "nav/perception/segmentation.h"
#include "nav/perception/speckle_filter.h"
#include "nav/perception/voxel_filter.h"

namespace autochair::nav::perception {
namespace {

bool AllFinite(std::initializer_list<double> values) {
  return std::all_of(values.begin(), values.end(), [](double v) { return std::isfinite(v); });
}

Status CheckOptions(const PerceptionOptions& o) {
  const bool finite =
      AllFinite({o.voxel_size, o.min_range, o.max_range, o.normal_threshold_deg,
                 o.ground_centroid_max, o.max_obstacle_height, o.max_step_down, o.cell_size,
                 o.scan_angle_increment_deg, o.scan_range_max, o.max_frame_age_s});
  if (!finite) return Status::Error("invalid_config", "perception options hold a non-finite value");
  if (o.decimation != 1 && o.decimation != 2 && o.decimation != 4) {
    return Status::Error("invalid_config", "perception.decimation must be 1, 2 or 4");
  }
  if (!(o.voxel_size > 0.0) || !(o.cell_size > 0.0) || !(o.scan_angle_increment_deg > 0.0)) {
    return Status::Error(
        "invalid_config",
        "perception voxel_size, cell_size and scan_angle_increment_deg must be > 0");
  }
  return o.Validate();
}

Status CheckIntrinsics(const CameraIntrinsics& c) {
  if (!AllFinite({c.fx, c.fy, c.cx, c.cy, c.min_range, c.max_range}) || c.width <= 0 ||
      c.height <= 0 || !(c.fx > 0.0) || !(c.fy > 0.0)) {
    return Status::Error("invalid_config", "camera intrinsics are not finite and positive");
  }
  return c.Validate();
}

bool SameIntrinsics(const CameraIntrinsics& a, const CameraIntrinsics& b) {
  constexpr double kTolerance = 1e-6;
  auto near = [](double x, double y) { return std::abs(x - y) <= kTolerance; };  // NaN: false
  return near(a.fx, b.fx) && near(a.fy, b.fy) && near(a.cx, b.cx) && near(a.cy, b.cy);
}

}  // namespace

bool PerceptionPipeline::MadeFor(const CameraIntrinsics& k) const {
  return k.width == intrinsics_.width && k.height == intrinsics_.height &&
         SameIntrinsics(k, intrinsics_);
}

PerceptionPipeline::PerceptionPipeline(PerceptionOptions options, CameraIntrinsics intrinsics,
                                       CameraMount mount)
    : options_(std::move(options)), intrinsics_(intrinsics), mount_(mount) {
  status_ = CheckOptions(options_);
  if (status_.ok()) status_ = CheckIntrinsics(intrinsics_);
  if (status_.ok() && !AllFinite({mount_.x, mount_.y, mount_.z, mount_.pitch_deg, mount_.roll_deg,
                                  mount_.yaw_deg})) {
    status_ = Status::Error("bad_mount", "camera mount holds a non-finite value");
  }
  if (!status_.ok()) return;
  min_range_ = std::max(options_.min_range, intrinsics_.min_range);
  max_range_ = std::min(options_.max_range, intrinsics_.max_range);
  if (min_range_ >= max_range_) {
    status_ = Status::Error("invalid_config",
                            "perception range limits do not overlap the camera's range");
    return;
  }
  rays_ = DepthRays(intrinsics_, mount_.base_T_camera(), options_.decimation);
  scan_ = ScanProjector(rays_, options_, static_cast<float>(min_range_),
                        static_cast<float>(max_range_));
}

Status PerceptionPipeline::CheckFrame(const RgbdFrame& frame, Time now) const {
  const double age = ToSeconds(now - frame.stamp);
  if (age > options_.max_frame_age_s) {
    return Status::Error("stale_frame", "depth frame is " + std::to_string(age) + " s old, limit " +
                                            std::to_string(options_.max_frame_age_s) + " s");
  }
  if (age < -options_.max_frame_age_s) {
    return Status::Error("stale_frame",
                         "depth frame is stamped " + std::to_string(-age) + " s in the future");
  }
  if (frame.intrinsics.width != intrinsics_.width ||
      frame.intrinsics.height != intrinsics_.height || !frame.HasConsistentSize()) {
    return Status::Error(
        "frame_size_mismatch",
        "frame is " + std::to_string(frame.intrinsics.width) + "x" +
            std::to_string(frame.intrinsics.height) + " with " +
            std::to_string(frame.depth_mm.size()) + " depth pixels; the pipeline expects " +
            std::to_string(intrinsics_.width) + "x" + std::to_string(intrinsics_.height));
  }
  if (!SameIntrinsics(frame.intrinsics, intrinsics_)) {
    return Status::Error("intrinsics_mismatch",
                         "frame intrinsics differ from the calibrated ones the rays were made for");
  }
  return Status::Ok();
}

struct PerceptionPipeline::Workspace {
  OrganizedCloud cloud;
  SurfaceEstimator estimator;
  LocalSurfaces surfaces;
  Segmenter segmenter;
  Segmentation segmentation;
  LabeledCloud labelled;
  SpeckleFilter speckles;
  VoxelGrid voxels;
};

PerceptionPipeline::WorkspaceSlot::WorkspaceSlot() : workspace_(std::make_unique<Workspace>()) {}
PerceptionPipeline::WorkspaceSlot::WorkspaceSlot(const WorkspaceSlot&) : WorkspaceSlot() {}
PerceptionPipeline::WorkspaceSlot::~WorkspaceSlot() = default;

PerceptionPipeline::Workspace* PerceptionPipeline::WorkspaceSlot::TryAcquire() {
  if (busy_.exchange(true, std::memory_order_acquire)) return nullptr;
  return workspace_.get();
}

Result<PerceptionFrame> PerceptionPipeline::Process(const RgbdFrame& frame, Time now) const {
  if (!status_.ok()) return status_;
  if (Status s = CheckFrame(frame, now); !s.ok()) return s;
  Workspace* shared = workspace_.TryAcquire();
  std::unique_ptr<Workspace> temporary;
  if (shared == nullptr) temporary = std::make_unique<Workspace>();
  Workspace& ws = shared != nullptr ? *shared : *temporary;
  struct Releaser {
    WorkspaceSlot& slot;
    bool held;
    ~Releaser() {
      if (held) slot.Release();
    }
  } releaser{workspace_, shared != nullptr};

  OrganizedCloud& cloud = ws.cloud;
  if (Status s = DepthToCloud(frame, rays_, min_range_, max_range_, cloud); !s.ok()) return s;
  ws.estimator.Estimate(cloud, rays_, kDefaultNormalWindow, ws.surfaces);
  // Denoised: every later step sees less noise. Swapped, so both buffers live on.
  std::swap(cloud.points, ws.surfaces.points);
  ws.segmenter.Run(cloud, ws.surfaces.normals, rays_, options_, ws.segmentation);
  PerceptionFrame out;
  out.stamp = frame.stamp;
  ToLabeledCloud(cloud, ws.segmentation, ws.labelled);
  ws.speckles.Remove(ws.labelled, options_.cell_size, options_.min_obstacle_support);
  ws.voxels.Filter(ws.labelled, options_.voxel_size, out.cloud);
  ProjectedCells cells = ProjectToCells(out.cloud, options_.cell_size);
  out.obstacle_cells = std::move(cells.obstacle);
  out.dropoff_cells = std::move(cells.dropoff);
  out.ground_cells = std::move(cells.ground);
  out.cell_size = static_cast<float>(options_.cell_size);
  out.scan = scan_.Project(out.cloud, frame.stamp);
  return out;
}

}  // namespace autochair::nav::perception
