#include "nav/slam/odometry_noise.h"

#include <cmath>
#include <numbers>

#include "nav/core/angle.h"
#include "nav/core/option_ranges.h"

namespace autochair::nav::slam {

Status OdometryNoiseOptions::Validate() const { return CheckOptionRanges(*this); }

std::uint64_t NormalRng::NextBits() {
  std::uint64_t z = (state_ += 0x9e3779b97f4a7c15ULL);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

double NormalRng::Next() {
  if (has_spare_) {
    has_spare_ = false;
    return spare_;
  }
  // Two uniforms in (0, 1]: 53 random bits each, never 0 so that the log is finite.
  const double u1 = (static_cast<double>(NextBits() >> 11) + 1.0) * 0x1.0p-53;
  const double u2 = static_cast<double>(NextBits() >> 11) * 0x1.0p-53;
  const double radius = std::sqrt(-2.0 * std::log(u1));
  spare_ = radius * std::sin(2.0 * std::numbers::pi * u2);
  has_spare_ = true;
  return radius * std::cos(2.0 * std::numbers::pi * u2);
}

Pose2 OdometryNoise::NoisyStep(const Pose2& step) {
  const double d = std::hypot(step.x(), step.y());
  const double sigma_t = options_.translation_sigma_per_m * d;
  const double sigma_r = DegToRad(options_.rotation_sigma_deg_per_m) * d +
                         options_.rotation_sigma_per_rad * std::abs(step.yaw());
  const double bias = DegToRad(options_.heading_bias_deg_per_m) * d;
  const double dx = sigma_t * rng_.Next();
  const double dy = sigma_t * rng_.Next();
  const double da = sigma_r * rng_.Next();
  return Pose2(step.x() + dx, step.y() + dy, step.yaw() + da + bias);
}

std::vector<Pose2> MakeNoisyOdometry(const std::vector<Pose2>& truth,
                                     const OdometryNoiseOptions& options, std::uint64_t seed) {
  std::vector<Pose2> out;
  if (truth.empty()) return out;
  out.reserve(truth.size());
  OdometryNoise noise(options, seed);
  out.push_back(truth.front());
  for (std::size_t i = 1; i < truth.size(); ++i) {
    out.push_back(out.back() * noise.NoisyStep(Pose2::Between(truth[i - 1], truth[i])));
  }
  return out;
}

}  // namespace autochair::nav::slam
