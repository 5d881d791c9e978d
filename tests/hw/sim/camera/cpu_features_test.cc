#include "hw/sim/camera/cpu_features.h"

#include <gtest/gtest.h>

namespace autochair::hw::sim {
namespace {

TEST(CpuFeaturesTest, CapLowersTheLevelAndLiftingItRestoresTheCpusBest) {
  const SimdLevel best = ActiveSimdLevel();
  CapSimdLevel(SimdLevel::kBaseline);
  EXPECT_EQ(ActiveSimdLevel(), SimdLevel::kBaseline);
  EXPECT_FALSE(UseAvx2());
  EXPECT_FALSE(UseAvx512());
  // A cap gives the lower of it and the CPU's best; each level includes the ones below.
  CapSimdLevel(SimdLevel::kAvx2);
  EXPECT_EQ(ActiveSimdLevel(), best == SimdLevel::kBaseline ? best : SimdLevel::kAvx2);
  EXPECT_EQ(UseAvx2(), best != SimdLevel::kBaseline);
  EXPECT_FALSE(UseAvx512());
  // A cap above what the CPU has gives the CPU's best, never more.
  CapSimdLevel(SimdLevel::kAvx512);
  EXPECT_EQ(ActiveSimdLevel(), best);
  EXPECT_EQ(UseAvx512(), best == SimdLevel::kAvx512);
  EXPECT_EQ(UseAvx2(), best != SimdLevel::kBaseline);
}

}  // namespace
}  // namespace autochair::hw::sim
