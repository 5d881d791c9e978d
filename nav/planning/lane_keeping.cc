#include "nav/planning/lane_keeping.h"

#include <algorithm>
#include <cmath>

namespace autochair::nav::planning {
namespace {

constexpr double kStep = 0.05;  // m between the shifts tried

Pose2 Shifted(const Pose2& p, double d, double sign) {
  // The side's unit normal: right of the heading for sign +1.
  return Pose2(p.x() + sign * d * std::sin(p.yaw()), p.y() - sign * d * std::cos(p.yaw()), p.yaw());
}

}  // namespace

std::vector<Pose2> KeepToSide(const std::vector<Pose2>& path, const costmap::Costmap& map,
                              const costmap::Footprint& footprint,
                              const costmap::InflationProfile& profile,
                              const LaneOptions& options) {
  if (options.side == "none" || options.offset_m <= 0 || path.size() < 3) return path;
  const double sign = options.side == "right" ? 1.0 : -1.0;
  const costmap::Cost allowed = profile.CostAtDistance(options.min_clearance_m);
  const std::size_t n = path.size();

  // The largest admissible shift at each pose, tapered to zero at both ends.
  std::vector<double> s(n, 0.0);
  for (std::size_t i = 1; i < n; ++i) {
    s[i] = s[i - 1] + (path[i].translation() - path[i - 1].translation()).norm();
  }
  const double length = s.back();
  std::vector<double> room(n, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    const double taper =
        std::min({1.0, s[i] / options.transition_m, (length - s[i]) / options.transition_m});
    for (double d = options.offset_m * std::max(0.0, taper); d > 1e-9; d -= kStep) {
      const costmap::Cost c =
          costmap::FootprintCost(map, Shifted(path[i], d, sign), footprint, costmap::kLethalCost);
      if (c <= allowed) {
        room[i] = d;
        break;
      }
    }
  }
  // Fade in and out: the least room within a transition (so the shift is gone a transition
  // before a tight spot such as a doorway, where the chair must arrive centred and straight),
  // then the mean over a transition. The mean of minima never exceeds the room at its centre,
  // so every shifted pose stays admissible.
  const auto window = [&](std::size_t i, double half) {
    std::size_t lo = i, hi = i;
    while (lo > 0 && s[i] - s[lo - 1] <= half) --lo;
    while (hi + 1 < n && s[hi + 1] - s[i] <= half) ++hi;
    return std::pair{lo, hi};
  };
  const double half = options.transition_m / 2;
  std::vector<double> least(n);
  for (std::size_t i = 0; i < n; ++i) {
    const auto [lo, hi] = window(i, options.transition_m);
    least[i] = *std::min_element(room.begin() + lo, room.begin() + hi + 1);
  }
  std::vector<Pose2> out(path);
  for (std::size_t i = 1; i + 1 < n; ++i) {
    const auto [lo, hi] = window(i, half);
    double sum = 0;
    for (std::size_t j = lo; j <= hi; ++j) sum += least[j];
    out[i] = Shifted(path[i], sum / static_cast<double>(hi - lo + 1), sign);
  }
  // Headings along the shifted line (the ends keep their own).
  for (std::size_t i = 1; i + 1 < n; ++i) {
    const Eigen::Vector2d d = out[i + 1].translation() - out[i - 1].translation();
    if (d.norm() > 1e-6) out[i] = Pose2(out[i].x(), out[i].y(), std::atan2(d.y(), d.x()));
  }
  // The turned headings must not put the rectangle on anything: else keep the planned path.
  for (const Pose2& p : out) {
    if (costmap::FootprintInCollision(map, p, footprint)) return path;
  }
  return out;
}

}  // namespace autochair::nav::planning
