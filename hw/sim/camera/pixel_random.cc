#include "hw/sim/camera/pixel_random.h"

#include <cmath>
#include <vector>

namespace autochair::hw::sim {
namespace {

// Standard normal CDF.
double NormalCdf(double x) { return 0.5 * std::erfc(-x / std::sqrt(2.0)); }

// x with NormalCdf(x) = p, by bisection: run once per table entry, so speed does not matter
// and bisection cannot diverge in the tails as Newton's method can.
double NormalQuantile(double p) {
  double lo = -10.0;
  double hi = 10.0;
  for (int i = 0; i < 60; ++i) {
    const double mid = 0.5 * (lo + hi);
    (NormalCdf(mid) < p ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

std::vector<float> BuildTable() {
  std::vector<float> t(kNormalTableSize + 1);
  // Symmetric by construction, so the mean is exactly zero.
  for (int i = 0; i <= kNormalTableSize / 2; ++i) {
    const double p = i == 0 ? 0.25 / kNormalTableSize : static_cast<double>(i) / kNormalTableSize;
    const auto x = static_cast<float>(NormalQuantile(p));
    t[i] = x;
    t[kNormalTableSize - i] = -x;
  }
  t[kNormalTableSize / 2] = 0.0f;
  return t;
}

}  // namespace

const float* NormalQuantileTable() {
  static const std::vector<float> table = BuildTable();
  return table.data();
}

}  // namespace autochair::hw::sim
