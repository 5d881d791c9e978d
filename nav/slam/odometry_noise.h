#pragma once

#include <cstdint>
#include <vector>

#include "nav/core/options.h"
#include "nav/core/pose2.h"
#include "nav/core/status.h"

namespace autochair::nav::slam {

// Synthetic wheel odometry (issue 9's model): per step between consecutive true poses, with d the
// step's distance (m) and a its turn (rad),
//   translation: each component of the step (in the previous pose's frame) gets N(0, sigma_t),
//                sigma_t = translation_sigma_per_m * d;
//   rotation:    the turn gets N(0, sigma_r) plus a bias,
//                sigma_r = rotation_sigma_deg_per_m * d + rotation_sigma_per_rad * |a|,
//                bias    = heading_bias_deg_per_m * d (always counter-clockwise).
struct OdometryNoiseOptions {
  double translation_sigma_per_m = 0.02;  // translation sigma per metre of the step, m/m
  double rotation_sigma_deg_per_m = 1.0;  // rotation sigma per metre of the step, deg/m
  double rotation_sigma_per_rad = 0.02;   // rotation sigma per radian of the turn, rad/rad
  double heading_bias_deg_per_m = 0.3;    // systematic turn per metre travelled, deg/m

  template <class V>
  void VisitFields(V& v) {
    v.Field("translation_sigma_per_m", translation_sigma_per_m,
            "translation sigma per metre of each step, m/m", Range{0, 1});
    v.Field("rotation_sigma_deg_per_m", rotation_sigma_deg_per_m,
            "rotation sigma per metre of each step, deg/m", Range{0, 90});
    v.Field("rotation_sigma_per_rad", rotation_sigma_per_rad,
            "rotation sigma per radian turned, rad/rad", Range{0, 1});
    v.Field("heading_bias_deg_per_m", heading_bias_deg_per_m,
            "systematic heading drift per metre travelled, deg/m", Range{-90, 90});
  }
  Status Validate() const;
};

// A seeded, platform-independent source of standard normal numbers (SplitMix64 + Box-Muller),
// so a seed gives the same odometry with any standard library.
class NormalRng {
 public:
  explicit NormalRng(std::uint64_t seed) : state_(seed) {}
  double Next();  // N(0, 1)

 private:
  std::uint64_t NextBits();
  std::uint64_t state_;
  double spare_ = 0.0;
  bool has_spare_ = false;
};

// Turns true steps into noisy ones.
class OdometryNoise {
 public:
  OdometryNoise(const OdometryNoiseOptions& options, std::uint64_t seed)
      : options_(options), rng_(seed) {}
  // The noisy version of one true step prev_T_next.
  Pose2 NoisyStep(const Pose2& step);

 private:
  OdometryNoiseOptions options_;
  NormalRng rng_;
};

// The odometry trajectory for a sequence of true poses: it starts at truth[0] and chains the
// noisy versions of the true steps.
std::vector<Pose2> MakeNoisyOdometry(const std::vector<Pose2>& truth,
                                     const OdometryNoiseOptions& options, std::uint64_t seed);

}  // namespace autochair::nav::slam
