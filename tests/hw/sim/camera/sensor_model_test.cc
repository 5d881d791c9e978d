#include "hw/sim/camera/sensor_model.h"

#include <gtest/gtest.h>

namespace autochair::hw::sim {
namespace {

TEST(SensorModelTest, AxialNoiseFollowsTheSpec) {
  EXPECT_DOUBLE_EQ(AxialNoiseSigma(0.4), 0.0012);
  EXPECT_NEAR(AxialNoiseSigma(1.0), 0.0012 + 0.0019 * 0.36, 1e-12);
  EXPECT_NEAR(AxialNoiseSigma(4.5), 0.0012 + 0.0019 * 16.81, 1e-12);
}

TEST(SensorModelTest, BlackDropoutRisesLinearlyFromOneToFourMetres) {
  EXPECT_DOUBLE_EQ(BlackDropoutProbability(0.5), 0.0);
  EXPECT_DOUBLE_EQ(BlackDropoutProbability(1.0), 0.0);
  EXPECT_NEAR(BlackDropoutProbability(2.5), 0.4, 1e-12);
  EXPECT_NEAR(BlackDropoutProbability(4.0), 0.8, 1e-12);
  EXPECT_DOUBLE_EQ(BlackDropoutProbability(6.0), 0.8);
}

TEST(SensorModelTest, MaterialEffectFractions) {
  const PixelRandom r(3, 4);
  const int n = 200000;
  int metal_drop = 0, metal_far = 0, paint_drop = 0, glass_pass = 0;
  for (int i = 0; i < n; ++i) {
    const std::uint64_t bits = r.Bits(i, PixelStream::kMaterial);
    const MaterialReturn m = MaterialEffect(Material::kMetal, 2.0, bits);
    if (!m.returned) {
      ++metal_drop;
    } else if (m.extra_range_m > 0) {
      ++metal_far;
      ASSERT_GE(m.extra_range_m, 0.1);
      ASSERT_LE(m.extra_range_m, 1.0);
    }
    const MaterialReturn p = MaterialEffect(Material::kPaint, 4.0, bits);
    paint_drop += !p.returned || p.extra_range_m != 0;
    glass_pass += GlassPassesThrough(r.Bits(i, PixelStream::kGlass));
  }
  EXPECT_NEAR(static_cast<double>(metal_drop) / n, 0.30, 0.005);
  EXPECT_NEAR(static_cast<double>(metal_far) / n, 0.05, 0.002);
  EXPECT_EQ(paint_drop, 0);
  EXPECT_NEAR(static_cast<double>(glass_pass) / n, 0.95, 0.002);
}

TEST(SensorModelTest, FlyingPixelsMixOnlyAcrossEdges) {
  const FlyingPixelModel model;  // 0.15 m, 50%
  const PixelRandom r(8, 9);
  int mixed = 0;
  const int n = 20000;
  for (int i = 0; i < n; ++i) {
    const std::uint64_t bits = r.Bits(i, PixelStream::kFlying);
    EXPECT_EQ(FlyingPixelDepth(model, 2.0, 2.1, bits), 2.0);  // not an edge
    EXPECT_EQ(FlyingPixelDepth(model, 2.0, 0.0, bits), 2.0);  // no neighbour
    const double z = FlyingPixelDepth(model, 2.0, 3.0, bits);
    if (z != 2.0) {
      ++mixed;
      ASSERT_GT(z, 2.0);
      ASSERT_LT(z, 3.0);
    }
    const double w = FlyingPixelDepth(model, 3.0, 2.0, bits);  // the background side
    ASSERT_LE(w, 3.0);
    ASSERT_GT(w, 2.0);
  }
  EXPECT_NEAR(static_cast<double>(mixed) / n, 0.5, 0.02);
}

}  // namespace
}  // namespace autochair::hw::sim
