#pragma once

#include <gtest/gtest.h>

#include <vector>

#include "nav/perception/depth_to_cloud.h"
#include "nav/perception/normals.h"
#include "nav/perception/perception_options.h"
#include "nav/perception/perception_pipeline.h"
#include "nav/perception/segmentation.h"
#include "tests/nav/perception/scene_metrics.h"
#include "tests/nav/perception/synthetic_frames.h"

// Shared set-up of the pipeline tests: render a scene with the default Kinect v2 camera and
// mount, run the pipeline on it, score the result.
namespace autochair::nav::perception::testing {

inline PerceptionOptions OptionsWith(int decimation = 4, double voxel_size = 0.05) {
  PerceptionOptions o;
  o.decimation = decimation;
  o.voxel_size = voxel_size;
  return o;
}

inline RenderedFrame RenderScene(const Scene& scene, bool noise = false, std::uint32_t seed = 1) {
  RenderOptions r;
  r.noise = noise;
  r.seed = seed;
  r.stamp = TimeFromSeconds(100.0);
  return Render(scene, r);
}

struct SceneRun {
  RenderedFrame rendered;
  PerceptionFrame frame;
  double min_range = 0.0;
  double max_range = 0.0;

  std::vector<Eigen::Vector2f> Truth(PointLabel label) const {
    return TruthCells(rendered, label, frame.cell_size, min_range, max_range);
  }
  // Obstacles and drop-offs: cells the chair must not enter.
  std::vector<Eigen::Vector2f> TruthBlocked() const {
    std::vector<Eigen::Vector2f> out = Truth(PointLabel::kObstacle);
    for (const Eigen::Vector2f& c : Truth(PointLabel::kDropOff)) out.push_back(c);
    return out;
  }
  double FalseObstacleRate() const {
    return GroundFalseObstacleRate(frame.obstacle_cells, Truth(PointLabel::kGround), TruthBlocked(),
                                   frame.cell_size);
  }
};

inline SceneRun RunScene(const Scene& scene, const PerceptionOptions& options = OptionsWith(),
                         bool noise = false, std::uint32_t seed = 1) {
  SceneRun run;
  run.rendered = RenderScene(scene, noise, seed);
  const PerceptionPipeline pipeline(options, CameraIntrinsics{}, CameraMount{});
  EXPECT_TRUE(pipeline.status().ok()) << pipeline.status().ToString();
  run.min_range = pipeline.min_range();
  run.max_range = pipeline.max_range();
  Result<PerceptionFrame> frame = pipeline.Process(run.rendered.frame, run.rendered.frame.stamp);
  EXPECT_TRUE(frame.ok()) << frame.status().ToString();
  if (frame.ok()) run.frame = std::move(frame).value();
  return run;
}

// Per-pixel labels of the decimated image, with the truth of the same pixels.
struct PixelRun {
  RenderedFrame rendered;
  DepthRays rays;
  OrganizedCloud cloud;  // denoised, as the pipeline uses it
  std::vector<Eigen::Vector3f> normals;
  Segmentation segmentation;

  // Fraction of valid pixels whose truth is `truth` (and whose truth height lies in
  // [z_low, z_high]) that were labelled `label`; -1 when there are none.
  double Fraction(PointLabel truth, PointLabel label, float z_low = -10.0f,
                  float z_high = 10.0f) const {
    int total = 0;
    int matching = 0;
    for (int i = 0; i < rays.size(); ++i) {
      if (!cloud.valid(i)) continue;
      const int src = rays.SourceIndex(i);
      if (!rendered.hit[src] || rendered.truth[src] != truth) continue;
      const float z = rendered.truth_point[src].z();
      if (z < z_low || z > z_high) continue;
      ++total;
      matching += segmentation.labels[i] == label ? 1 : 0;
    }
    return total == 0 ? -1.0 : static_cast<double>(matching) / total;
  }
};

inline PixelRun RunPixels(const Scene& scene, const PerceptionOptions& options = OptionsWith(),
                          bool noise = false, std::uint32_t seed = 1) {
  PixelRun run;
  run.rendered = RenderScene(scene, noise, seed);
  const PerceptionPipeline pipeline(options, CameraIntrinsics{}, CameraMount{});
  run.rays = pipeline.rays();
  Result<OrganizedCloud> cloud =
      DepthToCloud(run.rendered.frame, run.rays, pipeline.min_range(), pipeline.max_range());
  EXPECT_TRUE(cloud.ok()) << cloud.status().ToString();
  if (!cloud.ok()) return run;
  run.cloud = std::move(cloud).value();
  LocalSurfaces surfaces = EstimateSurfaces(run.cloud, run.rays);
  run.cloud.points = std::move(surfaces.points);
  run.normals = std::move(surfaces.normals);
  run.segmentation = Segment(run.cloud, run.normals, run.rays, options);
  return run;
}

}  // namespace autochair::nav::perception::testing
