#pragma once

#include <memory>

#include "nav/core/camera_model.h"
#include "nav/core/options.h"
#include "nav/core/rgbd_frame.h"
#include "nav/core/status.h"
#include "nav/perception/perception_options.h"
#include "nav/perception/perception_types.h"

namespace autochair::nav::perception {

// Settings the paper left to PCL's defaults or did not state; the rest is PerceptionOptions.
struct ReferencePipelineOptions {
  double normal_radius = 0.125;     // neighbourhood of a normal, m (2.5 voxels: ~20 neighbours
                                    // on a floor, so one noisy point does not tip a normal)
  double cluster_tolerance = 0.10;  // horizontal points closer than this form one surface, m
                                    // (2 voxels: voxel centroids of touching voxels can be this
                                    // far apart)

  template <class V>
  void VisitFields(V& v) {
    v.Field("normal_radius", normal_radius, "normal estimation radius, m", Range{0.01, 1.0});
    v.Field("cluster_tolerance", cluster_tolerance, "surface clustering distance, m",
            Range{0.01, 1.0});
  }
};

// The paper's low-level pipeline rebuilt from stock PCL classes, as the comparison baseline for
// the benchmark (speed and label agreement). Per frame:
//   1. the decimated pixels (StridesFor(decimation), as our pipeline) back-projected into the
//   optical frame;
//   2. pcl::PassThrough on depth (optical z) to [min_range, max_range];
//   3. into the base frame, pcl::VoxelGrid with leaf voxel_size;
//   4. pcl::PassThrough on height: points above max_obstacle_height are kIgnored;
//   5. pcl::NormalEstimation (kd-tree radius search, normals turned towards the camera);
//      a normal further than normal_threshold_deg from up makes the point an obstacle;
//   6. the remaining horizontal points are split into surfaces by pcl::EuclideanClusterExtraction;
//      a surface whose centroid lies below ground_centroid_max is ground, any other an obstacle
//      (a point without a normal, too few neighbours, is a one-point surface);
//   7. obstacle and ground points projected into cell_size cells, and a scan
//      (pointcloud_to_laserscan style) from the obstacle points.
// No drop-off detection: the paper had none, so dropoff_cells stays empty.
class ReferencePipeline {
 public:
  ReferencePipeline(const CameraIntrinsics& intrinsics, const CameraMount& mount,
                    const PerceptionOptions& options,
                    const ReferencePipelineOptions& reference = {});
  ~ReferencePipeline();
  ReferencePipeline(ReferencePipeline&&) noexcept;
  ReferencePipeline& operator=(ReferencePipeline&&) noexcept;
  ReferencePipeline(const ReferencePipeline&) = delete;
  ReferencePipeline& operator=(const ReferencePipeline&) = delete;

  // Fails with "invalid_frame" when the frame's size disagrees with itself or the intrinsics.
  // Not const: it reuses its PCL objects and buffers between frames.
  Result<PerceptionFrame> Process(const RgbdFrame& frame);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace autochair::nav::perception
