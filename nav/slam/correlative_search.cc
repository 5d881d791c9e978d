#include "nav/slam/correlative_search.h"

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace autochair::nav::slam {

double AngularStepFor(const std::vector<Eigen::Vector2f>& points, double resolution) {
  double d = 0.0;
  for (const Eigen::Vector2f& p : points) d = std::max(d, static_cast<double>(p.norm()));
  if (d < resolution) return 0.1;  // points within a cell of the sensor: any step will do
  return std::acos(std::max(-1.0, 1.0 - resolution * resolution / (2.0 * d * d)));
}

CorrelativeMatch CorrelativeSearch(const ProbabilityGrid& grid,
                                   const std::vector<Eigen::Vector2f>& points,
                                   const Pose2& prediction, const SearchWindow& window) {
  CorrelativeMatch best;
  best.pose = prediction;
  if (points.empty() || grid.empty()) return best;
  const double r = grid.resolution();
  const double step =
      window.angular_step_rad > 0 ? window.angular_step_rad : AngularStepFor(points, r);
  const int angles = static_cast<int>(std::ceil(window.angular_rad / step));
  const int cells = static_cast<int>(std::ceil(window.linear_m / r));
  const int side = 2 * cells + 1;
  const int width = grid.width(), height = grid.height();
  const std::uint16_t* values = grid.values().data();
  const Eigen::Vector2d origin = grid.geometry().origin();

  std::vector<std::uint32_t> sums(static_cast<std::size_t>(side) * side);
  std::vector<int> cx(points.size()), cy(points.size());
  double best_weighted = -1.0;
  const double inv_n = 1.0 / (static_cast<double>(points.size()) * ProbabilityGrid::kMaxValue);
  for (int a = -angles; a <= angles; ++a) {
    const double dyaw = a * step;
    const double yaw = prediction.yaw() + dyaw;
    const double c = std::cos(yaw), s = std::sin(yaw);
    // The cell of each point at the predicted translation; candidates shift by whole cells.
    bool inside = true;
    for (std::size_t i = 0; i < points.size(); ++i) {
      const double x = prediction.x() + c * points[i].x() - s * points[i].y();
      const double y = prediction.y() + s * points[i].x() + c * points[i].y();
      cx[i] = static_cast<int>(std::floor((x - origin.x()) / r));
      cy[i] = static_cast<int>(std::floor((y - origin.y()) / r));
      inside = inside && cx[i] - cells >= 0 && cy[i] - cells >= 0 && cx[i] + cells < width &&
               cy[i] + cells < height;
    }
    std::fill(sums.begin(), sums.end(), 0u);
    for (std::size_t i = 0; i < points.size(); ++i) {
      for (int dy = -cells; dy <= cells; ++dy) {
        const int y = cy[i] + dy;
        std::uint32_t* row = sums.data() + static_cast<std::size_t>(dy + cells) * side;
        if (inside) {
          const std::uint16_t* cell = values + static_cast<std::size_t>(y) * width + cx[i] - cells;
          for (int k = 0; k < side; ++k) row[k] += cell[k];
        } else {
          if (y < 0 || y >= height) continue;
          for (int k = 0; k < side; ++k) {
            const int x = cx[i] - cells + k;
            if (x >= 0 && x < width) row[k] += values[static_cast<std::size_t>(y) * width + x];
          }
        }
      }
    }
    const double angle_prior =
        dyaw * dyaw / (2.0 * window.prior_sigma_rad * window.prior_sigma_rad);
    for (int dy = -cells; dy <= cells; ++dy) {
      for (int dx = -cells; dx <= cells; ++dx) {
        const double score = sums[static_cast<std::size_t>(dy + cells) * side + dx + cells] * inv_n;
        const double t2 = r * r * (dx * dx + dy * dy);
        const double weighted =
            score *
            std::exp(-angle_prior - t2 / (2.0 * window.prior_sigma_m * window.prior_sigma_m));
        if (weighted > best_weighted) {
          best_weighted = weighted;
          best.score = score;
          best.pose = Pose2(prediction.x() + dx * r, prediction.y() + dy * r, yaw);
        }
      }
    }
    best.candidates += side * side;
  }
  return best;
}

}  // namespace autochair::nav::slam
