#include "hw/sim/camera/cpu_features.h"

#include <gtest/gtest.h>

namespace autochair::hw::sim {
namespace {

TEST(CpuFeaturesTest, CapLowersTheLevelAndLiftingItRestoresTheCpusBest) {
  const SimdLevel best = ActiveSimdLevel();
  CapSimdLevel(SimdLevel::kBaseline);
  EXPECT_EQ(ActiveSimdLevel(), SimdLevel::kBaseline);
  EXPECT_FALSE(UseAvx2());
  // A cap above what the CPU has gives the CPU's best, never more.
  CapSimdLevel(SimdLevel::kAvx2);
  EXPECT_EQ(ActiveSimdLevel(), best);
  EXPECT_EQ(UseAvx2(), best == SimdLevel::kAvx2);
}

}  // namespace
}  // namespace autochair::hw::sim
