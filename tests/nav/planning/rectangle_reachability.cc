#include "tests/nav/planning/rectangle_reachability.h"

#include <cmath>
#include <numbers>

namespace autochair::nav::planning::testing {
namespace {

constexpr double kClassAngle = 2 * std::numbers::pi / RectangleReachability::kHeadingClasses;
constexpr int kDx[8] = {1, 1, 0, -1, -1, -1, 0, 1};
constexpr int kDy[8] = {0, 1, 1, 1, 0, -1, -1, -1};

}  // namespace

RectangleReachability::RectangleReachability(const costmap::Costmap& map,
                                             const costmap::Footprint& footprint,
                                             const costmap::InflationProfile& profile)
    : map_(map) {
  const bool symmetric = std::abs(footprint.front + footprint.back) < 1e-9;
  classes_ = symmetric ? kHeadingClasses / 2 : kHeadingClasses;
  const std::size_t cells = map.costs().size();
  // -2: free, not yet labelled; -1: blocked.
  label_.assign(cells * classes_, -1);
  for (std::size_t i = 0; i < cells; ++i) {
    const costmap::Cost c = map.costs()[i];
    if (c >= costmap::kInscribedCost) continue;
    const bool unchecked = !profile.NeedsFootprintCheck(c);
    const Eigen::Vector2d centre = map.CellCenter(map.IndexToCell(i));
    for (int k = 0; k < classes_; ++k) {
      if (unchecked || !costmap::FootprintInCollision(
                           map, Pose2(centre.x(), centre.y(), k * kClassAngle), footprint)) {
        label_[i * classes_ + k] = -2;
      }
    }
  }
  // Flood fill each component. A move m (heading 2m in classes) is allowed at class k when
  // 2m is within one class of k or of k + 8 (backward); with 8 distinct classes, k + 8 is k.
  const int w = map.width(), h = map.height();
  std::vector<std::uint32_t> stack;
  for (std::size_t s = 0; s < label_.size(); ++s) {
    if (label_[s] != -2) continue;
    const std::int32_t id = components_++;
    label_[s] = id;
    stack.assign(1, static_cast<std::uint32_t>(s));
    while (!stack.empty()) {
      const std::uint32_t u = stack.back();
      stack.pop_back();
      const std::size_t cell = u / classes_;
      const int k = static_cast<int>(u % classes_);
      auto visit = [&](std::size_t v) {
        if (label_[v] == -2) {
          label_[v] = id;
          stack.push_back(static_cast<std::uint32_t>(v));
        }
      };
      visit(cell * classes_ + (k + 1) % classes_);
      visit(cell * classes_ + (k + classes_ - 1) % classes_);
      const int x = static_cast<int>(cell % w), y = static_cast<int>(cell / w);
      for (int m = 0; m < 8; ++m) {
        // Heading offset modulo 180° (forward or backward), in classes.
        const int diff = ((2 * m - k) % 8 + 8) % 8;
        if (diff > 1 && diff < 7) continue;
        const int nx = x + kDx[m], ny = y + kDy[m];
        if (nx < 0 || ny < 0 || nx >= w || ny >= h) continue;
        visit((static_cast<std::size_t>(ny) * w + nx) * classes_ + k);
      }
    }
  }
}

std::pair<std::int32_t, std::int32_t> RectangleReachability::Labels(const Pose2& pose) const {
  const auto cell = map_.WorldToCell(pose.translation());
  if (!cell) return {-1, -1};
  const double c = pose.yaw() / kClassAngle;
  const int lo = static_cast<int>(std::floor(c));
  const auto at = [&](int k) {
    k = ((k % classes_) + classes_) % classes_;
    return label_[map_.Index(*cell) * classes_ + k];
  };
  return {at(lo), at(lo + 1)};
}

bool RectangleReachability::OnLattice(const Pose2& pose) const {
  const auto [a, b] = Labels(pose);
  return a >= 0 || b >= 0;
}

bool RectangleReachability::Connected(const Pose2& a, const Pose2& b) const {
  const auto [a1, a2] = Labels(a);
  const auto [b1, b2] = Labels(b);
  for (std::int32_t x : {a1, a2}) {
    if (x >= 0 && (x == b1 || x == b2)) return true;
  }
  return false;
}

}  // namespace autochair::nav::planning::testing
