#include "hw/sim/camera/cpu_features.h"

#include <atomic>

namespace autochair::hw::sim {
namespace {

SimdLevel Detect() {
#if defined(__x86_64__) || defined(__i386__)
  if (__builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512dq") &&
      __builtin_cpu_supports("avx512bw") && __builtin_cpu_supports("avx512vl")) {
    return SimdLevel::kAvx512;
  }
  if (__builtin_cpu_supports("avx2")) return SimdLevel::kAvx2;
#endif
  return SimdLevel::kBaseline;
}

std::atomic<SimdLevel>& Level() {
  static std::atomic<SimdLevel> level{Detect()};
  return level;
}

}  // namespace

SimdLevel ActiveSimdLevel() { return Level().load(std::memory_order_relaxed); }

void CapSimdLevel(SimdLevel max) {
  const SimdLevel best = Detect();
  Level().store(static_cast<int>(max) < static_cast<int>(best) ? max : best,
                std::memory_order_relaxed);
}

}  // namespace autochair::hw::sim
