// The pipeline reuses its scratch buffers from frame to frame: a stream of different frames
// through one pipeline must give, frame for frame, what a fresh pipeline gives, and the
// stream-friendly step objects what the one-shot free functions give.
#include <gtest/gtest.h>

#include <cstring>
#include <vector>

#include "nav/perception/speckle_filter.h"
#include "nav/perception/voxel_filter.h"
#include "tests/nav/perception/pipeline_test_helpers.h"

namespace autochair::nav::perception::testing {
namespace {

template <typename T>
bool SameBytes(const std::vector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0;
}

void ExpectSameFrame(const PerceptionFrame& a, const PerceptionFrame& b) {
  EXPECT_TRUE(SameBytes(a.cloud.points, b.cloud.points));
  EXPECT_TRUE(SameBytes(a.cloud.labels, b.cloud.labels));
  EXPECT_TRUE(SameBytes(a.obstacle_cells, b.obstacle_cells));
  EXPECT_TRUE(SameBytes(a.dropoff_cells, b.dropoff_cells));
  EXPECT_TRUE(SameBytes(a.ground_cells, b.ground_cells));
  EXPECT_TRUE(SameBytes(a.scan.ranges, b.scan.ranges));
}

std::vector<RenderedFrame> Frames() {
  std::vector<RenderedFrame> frames;
  frames.push_back(RenderScene(TableAhead(1.6, 0.72), /*noise=*/true, 3));
  frames.push_back(RenderScene(HoleAhead(1.5, 2.5, 0.6, 0.5), /*noise=*/true, 4));
  frames.push_back(RenderScene(WallAhead(0.8), /*noise=*/true, 5));  // fewer valid points
  frames.push_back(RenderScene(StepDown(0.1, 2.0), /*noise=*/true, 6));
  return frames;
}

TEST(PipelineReuse, AStreamGivesWhatFreshPipelinesGive) {
  for (const int decimation : {4, 1}) {
    const PerceptionOptions options = OptionsWith(decimation, decimation == 1 ? 0.025 : 0.05);
    const PerceptionPipeline stream(options, CameraIntrinsics{}, CameraMount{});
    const std::vector<RenderedFrame> frames = Frames();
    for (int pass = 0; pass < 2; ++pass) {
      for (const RenderedFrame& f : frames) {
        const PerceptionPipeline fresh(options, CameraIntrinsics{}, CameraMount{});
        const Result<PerceptionFrame> a = stream.Process(f.frame, f.frame.stamp);
        const Result<PerceptionFrame> b = fresh.Process(f.frame, f.frame.stamp);
        ASSERT_TRUE(a.ok() && b.ok());
        ExpectSameFrame(*a, *b);
      }
    }
  }
}

TEST(PipelineReuse, ACopiedPipelineWorksOnItsOwn) {
  const PerceptionPipeline original(OptionsWith(), CameraIntrinsics{}, CameraMount{});
  const RenderedFrame f = RenderScene(TableAhead(1.6, 0.72), /*noise=*/true, 3);
  const Result<PerceptionFrame> a = original.Process(f.frame, f.frame.stamp);
  const PerceptionPipeline copy = original;
  const Result<PerceptionFrame> b = copy.Process(f.frame, f.frame.stamp);
  ASSERT_TRUE(a.ok() && b.ok());
  ExpectSameFrame(*a, *b);
}

TEST(PipelineReuse, StepObjectsMatchTheFreeFunctions) {
  const PerceptionPipeline pipeline(OptionsWith(), CameraIntrinsics{}, CameraMount{});
  SurfaceEstimator estimator;
  Segmenter segmenter;
  SpeckleFilter speckles;
  VoxelGrid voxels;
  LocalSurfaces surfaces;
  Segmentation segmentation;
  for (const RenderedFrame& f : Frames()) {
    Result<OrganizedCloud> cloud =
        DepthToCloud(f.frame, pipeline.rays(), pipeline.min_range(), pipeline.max_range());
    ASSERT_TRUE(cloud.ok());
    const LocalSurfaces expected_surfaces = EstimateSurfaces(*cloud, pipeline.rays());
    estimator.Estimate(*cloud, pipeline.rays(), kDefaultNormalWindow, surfaces);
    EXPECT_TRUE(SameBytes(surfaces.normals, expected_surfaces.normals));
    EXPECT_TRUE(SameBytes(surfaces.points, expected_surfaces.points));
    cloud->points = expected_surfaces.points;
    const Segmentation expected_segmentation =
        Segment(*cloud, expected_surfaces.normals, pipeline.rays(), OptionsWith());
    segmenter.Run(*cloud, surfaces.normals, pipeline.rays(), OptionsWith(), segmentation);
    EXPECT_TRUE(SameBytes(segmentation.labels, expected_segmentation.labels));
    EXPECT_TRUE(SameBytes(segmentation.dropoff_edges, expected_segmentation.dropoff_edges));
    LabeledCloud expected = ToLabeledCloud(*cloud, expected_segmentation);
    LabeledCloud labelled = expected;
    EXPECT_EQ(speckles.Remove(labelled, 0.05, 3), RemoveObstacleSpeckles(expected, 0.05, 3));
    EXPECT_TRUE(SameBytes(labelled.points, expected.points));
    LabeledCloud filtered;
    voxels.Filter(labelled, 0.05, filtered);
    const LabeledCloud expected_filtered = VoxelFilter(expected, 0.05);
    EXPECT_TRUE(SameBytes(filtered.points, expected_filtered.points));
    EXPECT_TRUE(SameBytes(filtered.labels, expected_filtered.labels));
  }
}

}  // namespace
}  // namespace autochair::nav::perception::testing
