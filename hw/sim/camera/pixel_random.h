#pragma once

#include <cstdint>

namespace autochair::hw::sim {

// Counter-based randomness for the simulated camera: every draw is a pure function of
// (seed, frame sequence, pixel, stream), so a frame is reproducible bit for bit and does not
// depend on the order in which pixels are rendered. There is no generator state to carry.

// The splitmix64 finaliser: a bijective 64-bit mix with good avalanche.
constexpr std::uint64_t Mix64(std::uint64_t z) {
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

// Independent random streams per pixel; one 64-bit draw each.
enum class PixelStream : std::uint32_t {
  kNoise = 0,     // axial depth noise
  kFlying = 1,    // flying-pixel choice and mixing fraction
  kMaterial = 2,  // metal dropout / multipath, black dropout
  kGlass = 3,     // kGlass + layer: pass through the layer-th glass pane or not
};

class PixelRandom {
 public:
  PixelRandom(std::uint64_t seed, std::uint64_t sequence)
      : key_(Mix64(seed ^ Mix64(sequence + 0x632be59bd9b4e019ULL))) {}

  // 64 random bits for one pixel and stream.
  std::uint64_t Bits(std::uint32_t pixel, std::uint32_t stream) const {
    return FromSpread(Spread(pixel, stream));
  }

  // Bits in two steps, for loops along a row: Bits(pixel + i, stream) ==
  // FromSpread(Spread(pixel, stream) + i * kPixelSpreadStep) (all mod 2^64), which saves the
  // counter's multiply per pixel.
  static constexpr std::uint64_t kSpreadFactor = 0x9e3779b97f4a7c15ULL;
  static constexpr std::uint64_t kPixelSpreadStep = kSpreadFactor << 8;
  static std::uint64_t Spread(std::uint32_t pixel, std::uint32_t stream) {
    const std::uint64_t counter = (static_cast<std::uint64_t>(pixel) << 8) | (stream & 0xffu);
    return counter * kSpreadFactor;
  }
  std::uint64_t FromSpread(std::uint64_t spread) const { return Mix64(key_ ^ spread); }
  // The frame's key: FromSpread(s) == Mix64(key() ^ s), for loops that hash several at once.
  std::uint64_t key() const { return key_; }
  std::uint64_t Bits(std::uint32_t pixel, PixelStream stream) const {
    return Bits(pixel, static_cast<std::uint32_t>(stream));
  }

 private:
  std::uint64_t key_;
};

// Uniform in [0, 1) from the high 32 bits.
inline double UniformFromBits(std::uint64_t bits) {
  // Through int64: x86 converts signed integers in one instruction, unsigned ones in several.
  return static_cast<double>(static_cast<std::int64_t>(bits >> 32)) * (1.0 / 4294967296.0);
}

// Uniform in [0, 1) from the low 32 bits: a second draw, independent of UniformFromBits.
inline double UniformLowFromBits(std::uint64_t bits) {
  return static_cast<double>(static_cast<std::int64_t>(bits & 0xffffffffULL)) *
         (1.0 / 4294967296.0);
}

// The standard normal quantile function sampled at i / kNormalTableSize, i = 0..size (the two
// ends clipped to the quantiles of 1/4 bin): built once, 16 KB, stays in cache.
constexpr int kNormalTableBits = 12;
constexpr int kNormalTableSize = 1 << kNormalTableBits;
const float* NormalQuantileTable();

// A standard normal from 64 random bits by inverting the CDF: 12 bits choose a quantile bin,
// 32 more interpolate linearly inside it. No log/sqrt/cos per pixel (Box-Muller would cost
// more than the ray cast); the density is exact to piecewise-constant over 4096 bins, tails
// cut beyond the 1/16384 quantiles (+-3.8 sigma).
inline double StandardNormalFromBits(std::uint64_t bits, const float* table) {
  const auto bin = static_cast<std::uint32_t>(bits >> (64 - kNormalTableBits));
  const double f = UniformLowFromBits(bits);
  const double lo = table[bin];
  return lo + f * (table[bin + 1] - lo);
}
// The same with the shared table looked up on each call.
inline double StandardNormalFromBits(std::uint64_t bits) {
  return StandardNormalFromBits(bits, NormalQuantileTable());
}

// The same from 32 random bits: 12 choose the bin, 20 interpolate (a millionth of a bin is
// far finer than the millimetre output needs). The depth noise takes two per 64-bit draw.
inline double StandardNormalFromBits32(std::uint32_t bits, const float* table) {
  const std::uint32_t bin = bits >> (32 - kNormalTableBits);
  const double f =
      static_cast<double>(static_cast<std::int32_t>(bits & 0xfffffu)) * (1.0 / 1048576.0);
  const double lo = table[bin];
  return lo + f * (table[bin + 1] - lo);
}

// Pixel p's axial-noise normal: one kNoise draw serves the pixels 2k and 2k + 1 (the low and
// the high 32 bits), which halves the hashing per depth pixel.
inline double NoiseNormal(const PixelRandom& rng, std::uint32_t pixel, const float* table) {
  const std::uint64_t bits = rng.Bits(pixel >> 1, PixelStream::kNoise);
  return StandardNormalFromBits32(static_cast<std::uint32_t>(bits >> (32 * (pixel & 1))), table);
}

}  // namespace autochair::hw::sim
