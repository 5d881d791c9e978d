#pragma once

namespace autochair::hw::sim {

// Which vector instructions the camera's hot loops may use. A loop with an AVX2 (or AVX-512) path
// chooses it at run time when the CPU has it (no FMA: fused products round differently), and
// that path performs the same IEEE operations in the same order as its SSE2 path, so a frame's
// bytes do not depend on the machine. Each level includes the ones below it; kAvx512 means
// AVX-512 F, DQ, BW and VL together.
enum class SimdLevel { kBaseline, kAvx2, kAvx512 };

// The best level this CPU supports, lowered by CapSimdLevel.
SimdLevel ActiveSimdLevel();

// Caps the level for the whole process (tests compare the paths on one machine); not meant to
// be called while frames render on other threads.
void CapSimdLevel(SimdLevel max);

inline bool UseAvx2() {
  return static_cast<int>(ActiveSimdLevel()) >= static_cast<int>(SimdLevel::kAvx2);
}
inline bool UseAvx512() { return ActiveSimdLevel() == SimdLevel::kAvx512; }

}  // namespace autochair::hw::sim
