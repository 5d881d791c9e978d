#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <unordered_map>

namespace autochair::nav::slam {

// The exact positions of the returns written into a submap, summarised per grid cell (count,
// mean, scatter), so that a matcher can fit a scan to the walls with sub-cell accuracy: the
// probability grid only knows which 5 cm cell a return fell in.
class HitMoments {
 public:
  explicit HitMoments(double resolution) : resolution_(resolution) {}

  void Add(const Eigen::Vector2d& hit);

  // The local wall around p: the moments of the 3 x 3 cells around p's cell pooled.
  struct Surface {
    Eigen::Vector2d mean = Eigen::Vector2d::Zero();
    Eigen::Vector2d normal = Eigen::Vector2d::Zero();  // unit; zero when not line-like
    int count = 0;                                     // returns pooled
  };
  // False when fewer than `min_count` returns lie around p.
  bool SurfaceAt(const Eigen::Vector2d& p, int min_count, Surface& out) const;

  std::size_t cells() const { return cells_.size(); }

 private:
  struct Moments {
    // Relative to the cell's corner (small numbers: float would do, double is simpler).
    double n = 0, sx = 0, sy = 0, sxx = 0, sxy = 0, syy = 0;
  };
  static std::int64_t Key(int x, int y) {
    return (static_cast<std::int64_t>(x) << 32) ^ static_cast<std::uint32_t>(y);
  }
  double resolution_;
  std::unordered_map<std::int64_t, Moments> cells_;
};

}  // namespace autochair::nav::slam
