#include "hw/sim/camera/depth_rows.h"

#include <algorithm>
#include <cmath>

namespace autochair::hw::sim {
namespace {

// Per pixel of a row, the largest depth jump to a 4-neighbour with a return (0 = none).
// Written branch-free over restrict pointers so that it vectorises; row[-1] and row[width]
// must exist (zero padding).
void EdgeJumps(const float* __restrict row, const float* __restrict up,
               const float* __restrict down, float* __restrict jump, int width) {
  for (int u = 0; u < width; ++u) {
    const float c = row[u];
    const float l = row[u - 1], r = row[u + 1], a = up[u], b = down[u];
    const float dl = static_cast<float>(l > 0.f) * std::fabs(l - c);
    const float dr = static_cast<float>(r > 0.f) * std::fabs(r - c);
    const float da = static_cast<float>(a > 0.f) * std::fabs(a - c);
    const float db = static_cast<float>(b > 0.f) * std::fabs(b - c);
    const float horizontal = dl > dr ? dl : dr;
    const float vertical = da > db ? da : db;
    jump[u] = horizontal > vertical ? horizontal : vertical;
  }
}

}  // namespace

DepthRows::DepthRows(const Model& model, const PixelRandom& rng, std::uint16_t* depth_mm)
    : model_(model),
      rng_(rng),
      depth_mm_(depth_mm),
      normal_table_(NormalQuantileTable()),
      stride_(static_cast<std::size_t>(model.width) + 2),
      sensed_(4 * stride_, 0.0f),
      returned_(3 * static_cast<std::size_t>(model.width), 0.0f),
      jump_(static_cast<std::size_t>(model.width), 0.0f) {}

float* DepthRows::SensedRow(int v) {
  const std::size_t r = (v < 0 || v >= model_.height) ? 3 : static_cast<std::size_t>(v % 3);
  return sensed_.data() + r * stride_ + 1;
}

float* DepthRows::ReturnedRow(int v) {
  return returned_.data() + static_cast<std::size_t>(v % 3) * model_.width;
}

float* DepthRows::StartSensed(int v) {
  float* row = SensedRow(v);
  std::fill(row, row + model_.width, 0.0f);
  return row;
}

float* DepthRows::StartReturned(int v) {
  float* row = ReturnedRow(v);
  std::fill(row, row + model_.width, 0.0f);
  return row;
}

void DepthRows::Finish(int v) {
  const int width = model_.width;
  const float* s_row = SensedRow(v);
  const float* s_up = SensedRow(v - 1);
  const float* s_down = SensedRow(v + 1);
  const float* r_row = ReturnedRow(v);
  std::uint16_t* depth_row = depth_mm_ + static_cast<std::size_t>(v) * width;
  const auto min_jump = static_cast<float>(model_.flying.min_jump_m);
  if (model_.flying_pixels) EdgeJumps(s_row, s_up, s_down, jump_.data(), width);
  const auto first_pixel = static_cast<std::uint32_t>(static_cast<std::size_t>(v) * width);
  // Locals, so the loop keeps them in registers rather than reloading them around the stores.
  const double min_range = model_.min_range;
  const double max_range = model_.max_range;
  const bool flying = model_.flying_pixels;
  const bool noise = model_.noise;
  const float* const normal_table = normal_table_;
  // The noise draw's counter, stepped along the row (PixelRandom::Spread).
  std::uint64_t noise_spread =
      PixelRandom::Spread(first_pixel, static_cast<std::uint32_t>(PixelStream::kNoise));
  for (int u = 0; u < width; ++u, noise_spread += PixelRandom::kPixelSpreadStep) {
    double z = r_row[u];
    if (z <= 0) continue;
    const auto pixel = first_pixel + static_cast<std::uint32_t>(u);
    if (flying && jump_[u] >= min_jump) {
      // At an edge: the neighbour across the largest jump (the first of equals) mixes in.
      const double s = s_row[u];
      const float neighbours[4] = {s_row[u - 1], s_row[u + 1], s_up[u], s_down[u]};
      double z_other = 0;
      double largest = 0;
      for (const float n : neighbours) {
        if (n > 0 && std::abs(n - s) > largest) {
          largest = std::abs(n - s);
          z_other = n;
        }
      }
      z += FlyingPixelDepth(model_.flying, s, z_other, rng_.Bits(pixel, PixelStream::kFlying)) - s;
    }
    if (noise) {
      z += AxialNoiseSigma(z) * StandardNormalFromBits(rng_.FromSpread(noise_spread), normal_table);
    }
    if (z < min_range || z > max_range) continue;
    depth_row[u] = static_cast<std::uint16_t>(z * 1000.0 + 0.5);
  }
}

}  // namespace autochair::hw::sim
