#include "hw/sim/camera/pixel_random.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <set>

namespace autochair::hw::sim {
namespace {

TEST(PixelRandomTest, DrawsArePureFunctionsOfTheirCounters) {
  const PixelRandom a(1, 2);
  const PixelRandom b(1, 2);
  EXPECT_EQ(a.Bits(100, PixelStream::kNoise), b.Bits(100, PixelStream::kNoise));
  // Any change of seed, sequence, pixel or stream changes the draw.
  std::set<std::uint64_t> draws{a.Bits(100, PixelStream::kNoise),
                                PixelRandom(2, 2).Bits(100, PixelStream::kNoise),
                                PixelRandom(1, 3).Bits(100, PixelStream::kNoise),
                                a.Bits(101, PixelStream::kNoise),
                                a.Bits(100, PixelStream::kFlying),
                                a.Bits(100, PixelStream::kMaterial)};
  EXPECT_EQ(draws.size(), 6u);
}

TEST(PixelRandomTest, UniformsAreUniformAndIndependent) {
  const PixelRandom r(99, 0);
  const int n = 200000;
  double sum_hi = 0, sum_lo = 0, sum_prod = 0;
  int bins[10] = {};
  for (int i = 0; i < n; ++i) {
    const std::uint64_t bits = r.Bits(i, PixelStream::kMaterial);
    const double hi = UniformFromBits(bits);
    const double lo = UniformLowFromBits(bits);
    ASSERT_GE(hi, 0.0);
    ASSERT_LT(hi, 1.0);
    sum_hi += hi;
    sum_lo += lo;
    sum_prod += (hi - 0.5) * (lo - 0.5);
    ++bins[static_cast<int>(hi * 10)];
  }
  EXPECT_NEAR(sum_hi / n, 0.5, 0.005);
  EXPECT_NEAR(sum_lo / n, 0.5, 0.005);
  EXPECT_NEAR(sum_prod / n, 0.0, 0.002);  // uncorrelated halves
  for (int b : bins) EXPECT_NEAR(b, n / 10, 600);
}

TEST(PixelRandomTest, NormalHasUnitVarianceAndBoundedTails) {
  const PixelRandom r(5, 7);
  const int n = 400000;
  double sum = 0, sum2 = 0, max_abs = 0;
  int within_one = 0;
  for (int i = 0; i < n; ++i) {
    const double x = StandardNormalFromBits(r.Bits(i, PixelStream::kNoise));
    sum += x;
    sum2 += x * x;
    max_abs = std::max(max_abs, std::abs(x));
    within_one += std::abs(x) < 1.0;
  }
  EXPECT_NEAR(sum / n, 0.0, 0.01);
  EXPECT_NEAR(sum2 / n, 1.0, 0.01);
  EXPECT_LE(max_abs, 3.85);  // tails cut at the 1/16384 quantiles
  EXPECT_GT(max_abs, 3.3);
  EXPECT_NEAR(static_cast<double>(within_one) / n, 0.6827, 0.003);  // shaped as a Gaussian
}

// The depth noise's normals, two per 64-bit draw: the same shape as above, and the two pixels
// of a pair (and neighbouring pairs) uncorrelated.
TEST(PixelRandomTest, PairedNoiseNormalsAreGaussianAndIndependent) {
  const PixelRandom r(5, 7);
  const float* table = NormalQuantileTable();
  const int n = 400000;
  double sum = 0, sum2 = 0, pair = 0, next = 0, max_abs = 0;
  int within_one = 0;
  double previous = 0;
  for (int i = 0; i < n; ++i) {
    const double x = NoiseNormal(r, static_cast<std::uint32_t>(i), table);
    sum += x;
    sum2 += x * x;
    (i % 2 == 1 ? pair : next) += x * previous;
    previous = x;
    max_abs = std::max(max_abs, std::abs(x));
    within_one += std::abs(x) < 1.0;
  }
  EXPECT_NEAR(sum / n, 0.0, 0.01);
  EXPECT_NEAR(sum2 / n, 1.0, 0.01);
  EXPECT_NEAR(pair / (n / 2), 0.0, 0.01);  // pixels 2k, 2k + 1: one draw
  EXPECT_NEAR(next / (n / 2), 0.0, 0.01);  // pixels 2k + 1, 2k + 2: two draws
  EXPECT_LE(max_abs, 3.85);
  EXPECT_GT(max_abs, 3.3);
  EXPECT_NEAR(static_cast<double>(within_one) / n, 0.6827, 0.003);
  // A pure function of the pixel: the row loop's stepping gives the same draws.
  EXPECT_EQ(NoiseNormal(r, 12345, table), NoiseNormal(PixelRandom(5, 7), 12345, table));
}

}  // namespace
}  // namespace autochair::hw::sim
