#pragma once

#include <cmath>
#include <cstdint>

namespace autochair::nav::perception {

// Integer grid coordinates packed into 64 bits, 21 bits per axis around an offset: ±1 048 576
// cells, which at the smallest allowed voxel (5 mm) is ±5 km, far beyond any camera range.
constexpr std::int64_t kKeyOffset = 1 << 20;
constexpr std::uint64_t kKeyMask = (1u << 21) - 1;

inline std::uint64_t PackKey(std::int64_t ix, std::int64_t iy, std::int64_t iz) {
  return (static_cast<std::uint64_t>(ix + kKeyOffset) & kKeyMask) |
         ((static_cast<std::uint64_t>(iy + kKeyOffset) & kKeyMask) << 21) |
         ((static_cast<std::uint64_t>(iz + kKeyOffset) & kKeyMask) << 42);
}

inline std::int64_t UnpackAxis(std::uint64_t key, int axis) {
  return static_cast<std::int64_t>((key >> (21 * axis)) & kKeyMask) - kKeyOffset;
}

// Grid index of a coordinate; floor so that cells left and right of 0 have the same size.
inline std::int64_t GridIndex(float value, float inverse_size) {
  return static_cast<std::int64_t>(std::floor(value * inverse_size));
}

// GridIndex without the libm floor call: truncation corrected for negative values, exact
// wherever the float is below 2^30 in magnitude (and the same as GridIndex beyond that).
inline std::int64_t FastGridIndex(float value, float inverse_size) {
  const float x = value * inverse_size;
  if (!(std::abs(x) < 1073741824.0f)) return GridIndex(value, inverse_size);
  const std::int64_t t = static_cast<std::int64_t>(x);
  return t - (static_cast<float>(t) > x ? 1 : 0);
}

// Fibonacci hashing: spreads neighbouring keys across a power-of-two table.
inline std::size_t HashKey(std::uint64_t key, int shift) {
  return static_cast<std::size_t>((key * 0x9E3779B97F4A7C15ull) >> shift);
}

}  // namespace autochair::nav::perception
