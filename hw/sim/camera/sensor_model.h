#pragma once

#include <cstdint>

#include "hw/sim/camera/pixel_random.h"
#include "hw/sim/world.h"

namespace autochair::hw::sim {

// The Kinect v2 depth errors of ../shared/specs/world-format.md, as pure functions of the
// geometry and one random draw, so they can be tested on their own.

// Standard deviation of the axial (optical z) noise at depth z, m.
inline double AxialNoiseSigma(double z) {
  const double e = z - 0.4;
  return 0.0012 + 0.0019 * e * e;
}

// Material constants of the spec.
constexpr double kMetalDropout = 0.30;           // fraction of metal pixels with no return
constexpr double kMetalMultipath = 0.05;         // fraction returned too far
constexpr double kMultipathMinExtra = 0.1;       // m
constexpr double kMultipathMaxExtra = 1.0;       // m
constexpr double kGlassPassThrough = 0.95;       // fraction of rays that ignore a glass pane
constexpr double kBlackDropoutStartRange = 1.0;  // m, dropout 0 here
constexpr double kBlackDropoutFullRange = 4.0;   // m, dropout kBlackDropoutMax from here on
constexpr double kBlackDropoutMax = 0.80;

// Probability that a black surface at `range_m` (along the ray) returns nothing.
inline double BlackDropoutProbability(double range_m) {
  const double f =
      (range_m - kBlackDropoutStartRange) / (kBlackDropoutFullRange - kBlackDropoutStartRange);
  return kBlackDropoutMax * (f <= 0 ? 0.0 : f >= 1 ? 1.0 : f);
}

// What a surface sends back to the depth sensor.
struct MaterialReturn {
  bool returned = true;
  double extra_range_m = 0;  // multipath: the return comes from this much farther (along the ray)
};

// Metal drops out or returns too far, black drops out with range, the others return normally.
// `bits` is the pixel's kMaterial draw. Glass is decided by GlassPassesThrough, not here.
inline MaterialReturn MaterialEffect(Material material, double range_m, std::uint64_t bits) {
  const double u = UniformFromBits(bits);
  if (material == Material::kMetal) {
    if (u < kMetalDropout) return {false, 0};
    if (u < kMetalDropout + kMetalMultipath) {
      const double w = UniformLowFromBits(bits);
      return {true, kMultipathMinExtra + w * (kMultipathMaxExtra - kMultipathMinExtra)};
    }
    return {};
  }
  if (material == Material::kBlack && u < BlackDropoutProbability(range_m)) return {false, 0};
  return {};
}

// Does this ray pass through a glass pane as if nothing were there? `bits`: its kGlass draw.
inline bool GlassPassesThrough(std::uint64_t bits) {
  return UniformFromBits(bits) < kGlassPassThrough;
}

// Flying pixels: at a depth edge the sensor mixes the returns of both sides, so a pixel next to
// a jump of more than `min_jump_m` returns, with `probability`, a depth between its own and the
// neighbour's.
struct FlyingPixelModel {
  double min_jump_m = 0.15;
  double probability = 0.5;
};

// The depth a pixel at z reports given the neighbour across the largest jump (z_neighbour,
// 0 when there is none) and its kFlying draw.
inline double FlyingPixelDepth(const FlyingPixelModel& model, double z, double z_neighbour,
                               std::uint64_t bits) {
  if (z_neighbour <= 0) return z;
  const double jump = z_neighbour - z;
  if (jump < model.min_jump_m && jump > -model.min_jump_m) return z;
  if (UniformFromBits(bits) >= model.probability) return z;
  // Strictly between the two surfaces: 5%..95% of the way across.
  return z + (0.05 + 0.9 * UniformLowFromBits(bits)) * jump;
}

}  // namespace autochair::hw::sim
