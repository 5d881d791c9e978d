#include "nav/doors/door_edges.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <vector>

namespace autochair::nav::doors {
namespace {

// Columns of `rows` points every `spacing` m, the outermost `phase` inside an edge at 0,
// running toward -t; with Gaussian noise of `sigma` along t.
std::vector<float> ColumnRun(float spacing, float phase, int rows, float sigma, std::mt19937& rng) {
  std::normal_distribution<float> noise(0.0f, sigma);
  std::vector<float> t;
  for (int c = 0; c < 60; ++c) {
    for (int r = 0; r < rows; ++r) t.push_back(-phase - c * spacing + noise(rng));
  }
  std::sort(t.begin(), t.end());
  return t;
}

TEST(DoorEdgesTest, EstimateIsUnbiasedOverColumnPhases) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> phase(0.0f, 1.0f);
  for (const float spacing : {0.007f, 0.014f}) {
    double sum = 0.0;
    for (int i = 0; i < 200; ++i) {
      const std::vector<float> t = ColumnRun(spacing, phase(rng) * spacing, 30, 0.0f, rng);
      const EdgeEstimate e = EstimateEnd(t, +1, DoorOptions{});
      EXPECT_LT(std::abs(e.t), spacing);
      sum += e.t;
    }
    EXPECT_LT(std::abs(sum / 200), 0.25 * spacing) << spacing;
  }
}

TEST(DoorEdgesTest, NoiseDoesNotPushTheEdgeOut) {
  std::mt19937 rng(4);
  const std::vector<float> t = ColumnRun(0.01f, 0.005f, 40, 0.006f, rng);
  EXPECT_GT(t.back(), 0.005f);  // the extreme point lies well outside the edge
  EXPECT_NEAR(EstimateEnd(t, +1, DoorOptions{}).t, 0.0f, 0.004f);
}

TEST(DoorEdgesTest, LowEndMirrorsHighEnd) {
  std::mt19937 rng(5);
  std::vector<float> t = ColumnRun(0.01f, 0.003f, 20, 0.002f, rng);
  for (float& v : t) v = -v;
  std::reverse(t.begin(), t.end());
  EXPECT_NEAR(EstimateEnd(t, -1, DoorOptions{}).t, 0.0f, 0.004f);
}

TEST(DoorEdgesTest, ZeroSlabTakesTheExtreme) {
  DoorOptions options;
  options.edge_slab = 0.0;
  const std::vector<float> t{-0.3f, -0.2f, -0.1f, 0.05f};
  EXPECT_FLOAT_EQ(EstimateEnd(t, +1, options).t, 0.05f);
  EXPECT_FLOAT_EQ(EstimateEnd(t, -1, options).t, -0.3f);
  EXPECT_EQ(EstimateEnd({}, +1, options).support, 0);
}

}  // namespace
}  // namespace autochair::nav::doors
