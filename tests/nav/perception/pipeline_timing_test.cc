// Timings of the pipeline on a synthetic frame, printed for the record and never asserted:
// tests check behaviour, the benchmark measures speed, and a slow machine must not fail here.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <vector>

#include "nav/perception/projection.h"
#include "nav/perception/voxel_filter.h"
#include "tests/nav/perception/pipeline_test_helpers.h"

namespace autochair::nav::perception::testing {
namespace {

double MedianMs(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

template <typename F>
double TimeMs(F&& f) {
  const auto start = std::chrono::steady_clock::now();
  f();
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
      .count();
}

void PrintTimings(int decimation, double voxel, int repetitions) {
  // A busy scene: floor, a table, a pole and a step down, with noise.
  Scene scene = TableAhead(1.6, 0.72);
  const Scene pole = PoleAt(2.8, -0.6, 0.03);
  scene.cylinders.push_back(pole.cylinders[0]);
  const RenderedFrame rendered = RenderScene(scene, /*noise=*/true, 3);
  const PerceptionOptions options = OptionsWith(decimation, voxel);
  const PerceptionPipeline pipeline(options, CameraIntrinsics{}, CameraMount{});
  std::vector<double> total, cloud_ms, normals_ms, segment_ms, voxel_ms, project_ms;
  std::size_t points = 0;
  for (int r = 0; r < repetitions; ++r) {
    total.push_back(TimeMs([&] {
      Result<PerceptionFrame> f = pipeline.Process(rendered.frame, rendered.frame.stamp);
      ASSERT_TRUE(f.ok());
      points = f->cloud.points.size();
    }));
    Result<OrganizedCloud> cloud = Status::Error("unset", "");
    cloud_ms.push_back(TimeMs([&] {
      cloud =
          DepthToCloud(rendered.frame, pipeline.rays(), pipeline.min_range(), pipeline.max_range());
    }));
    LocalSurfaces surfaces;
    normals_ms.push_back(TimeMs([&] {
      surfaces = EstimateSurfaces(*cloud, pipeline.rays());
      cloud->points = std::move(surfaces.points);
    }));
    Segmentation seg;
    segment_ms.push_back(
        TimeMs([&] { seg = Segment(*cloud, surfaces.normals, pipeline.rays(), options); }));
    LabeledCloud voxels;
    voxel_ms.push_back(
        TimeMs([&] { voxels = VoxelFilter(ToLabeledCloud(*cloud, seg), options.voxel_size); }));
    project_ms.push_back(TimeMs([&] {
      const ProjectedCells cells = ProjectToCells(voxels, options.cell_size);
      const LaserScan scan = pipeline.scan_projector().Project(voxels, rendered.frame.stamp);
      EXPECT_FALSE(scan.ranges.empty());
    }));
  }
  std::printf(
      "[perception timing] decimation %d, voxel %.3f m: median_ms %.3f (cloud %.3f, normals "
      "%.3f, segment %.3f, voxel %.3f, project+scan %.3f), %zu output points, %d runs\n",
      decimation, voxel, MedianMs(total), MedianMs(cloud_ms), MedianMs(normals_ms),
      MedianMs(segment_ms), MedianMs(voxel_ms), MedianMs(project_ms), points, repetitions);
}

TEST(PipelineTiming, PrintDecimation4Voxel5cm) { PrintTimings(4, 0.05, 60); }
TEST(PipelineTiming, PrintDecimation1Voxel25mm) { PrintTimings(1, 0.025, 15); }

}  // namespace
}  // namespace autochair::nav::perception::testing
