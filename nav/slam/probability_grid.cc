#include "nav/slam/probability_grid.h"

#include <algorithm>
#include <cassert>
#include <cmath>

namespace autochair::nav::slam {
namespace {

// Extra room added on each side when the grid grows, m: about one scan's reach, so a submap
// grows a handful of times over its life.
constexpr double kGrowMargin = 8.0;

double Odds(double p) { return p / (1.0 - p); }

}  // namespace

ProbabilityGrid::ProbabilityGrid(double resolution)
    : geometry_(Eigen::Vector2d::Zero(), resolution, 0, 0) {}

void ProbabilityGrid::GrowToInclude(const Eigen::Vector2d& lo, const Eigen::Vector2d& hi) {
  const double r = geometry_.resolution();
  if (!values_.empty()) {
    const Eigen::Vector2d o = geometry_.origin();
    if (lo.x() >= o.x() && lo.y() >= o.y() && hi.x() < o.x() + geometry_.width_m() &&
        hi.y() < o.y() + geometry_.height_m()) {
      return;
    }
  }
  assert(updated_.empty());  // never grow in the middle of an update
  // New bounds in whole cells of the old lattice, so that old cells copy over unshifted.
  Eigen::Vector2d new_lo = lo.array() - kGrowMargin, new_hi = hi.array() + kGrowMargin;
  if (!values_.empty()) {
    new_lo = new_lo.cwiseMin(geometry_.origin());
    new_hi = new_hi.cwiseMax(geometry_.origin() +
                             Eigen::Vector2d(geometry_.width_m(), geometry_.height_m()));
  }
  const Eigen::Vector2d anchor = geometry_.origin();
  const int shift_x = static_cast<int>(std::floor((new_lo.x() - anchor.x()) / r));
  const int shift_y = static_cast<int>(std::floor((new_lo.y() - anchor.y()) / r));
  const Eigen::Vector2d origin = anchor + r * Eigen::Vector2d(shift_x, shift_y);
  const int width = static_cast<int>(std::ceil((new_hi.x() - origin.x()) / r)) + 1;
  const int height = static_cast<int>(std::ceil((new_hi.y() - origin.y()) / r)) + 1;
  GridGeometry grown(origin, r, width, height);
  std::vector<std::uint16_t> values(grown.cell_count(), kUnknown);
  for (int y = 0; y < geometry_.height(); ++y) {
    const std::size_t from = static_cast<std::size_t>(y) * geometry_.width();
    const std::size_t to = grown.Index({-shift_x, y - shift_y});
    std::copy_n(values_.begin() + from, geometry_.width(), values.begin() + to);
  }
  geometry_ = grown;
  values_ = std::move(values);
}

double ProbabilityGrid::Probability(CellIndex c) const {
  if (!geometry_.Contains(c)) return 0.0;
  return static_cast<double>(values_[geometry_.Index(c)] & ~kUpdatedFlag) / kMaxValue;
}

bool ProbabilityGrid::IsKnown(CellIndex c) const {
  return geometry_.Contains(c) && (values_[geometry_.Index(c)] & ~kUpdatedFlag) != kUnknown;
}

double ProbabilityGrid::Interpolate(const Eigen::Vector2d& p, Eigen::Vector2d* gradient) const {
  const double inv_r = 1.0 / geometry_.resolution();
  const double u = (p.x() - geometry_.origin().x()) * inv_r - 0.5;
  const double v = (p.y() - geometry_.origin().y()) * inv_r - 0.5;
  const double fu = std::floor(u), fv = std::floor(v);
  const int x0 = static_cast<int>(fu), y0 = static_cast<int>(fv);
  const double ax = u - fu, ay = v - fv;
  double q00, q10, q01, q11;
  if (x0 >= 0 && y0 >= 0 && x0 + 1 < geometry_.width() && y0 + 1 < geometry_.height()) {
    const std::size_t i = static_cast<std::size_t>(y0) * geometry_.width() + x0;
    constexpr double k = 1.0 / kMaxValue;
    q00 = values_[i] * k;
    q10 = values_[i + 1] * k;
    q01 = values_[i + geometry_.width()] * k;
    q11 = values_[i + geometry_.width() + 1] * k;
  } else {
    q00 = Probability({x0, y0});
    q10 = Probability({x0 + 1, y0});
    q01 = Probability({x0, y0 + 1});
    q11 = Probability({x0 + 1, y0 + 1});
  }
  const double bottom = q00 + ax * (q10 - q00), top = q01 + ax * (q11 - q01);
  if (gradient) {
    *gradient = Eigen::Vector2d(((1 - ay) * (q10 - q00) + ay * (q11 - q01)) * inv_r,
                                (top - bottom) * inv_r);
  }
  return bottom + ay * (top - bottom);
}

void ProbabilityGrid::ApplyOnce(CellIndex c, const std::vector<std::uint16_t>& table) {
  const std::size_t i = geometry_.Index(c);
  std::uint16_t& cell = values_[i];
  if (cell & kUpdatedFlag) return;
  cell = table[cell] | kUpdatedFlag;
  updated_.push_back(i);
}

void ProbabilityGrid::FinishUpdate() {
  for (std::size_t i : updated_) values_[i] &= ~kUpdatedFlag;
  updated_.clear();
}

std::vector<std::uint16_t> ProbabilityGrid::OddsTable(double p, double min_p, double max_p) {
  std::vector<std::uint16_t> table(kMaxValue + 1);
  const double factor = Odds(p);
  for (int v = 0; v <= kMaxValue; ++v) {
    double q = p;
    if (v != kUnknown) {
      const double o =
          Odds(std::clamp(static_cast<double>(v) / kMaxValue, 1e-6, 1 - 1e-6)) * factor;
      q = o / (1.0 + o);
    }
    q = std::clamp(q, min_p, max_p);
    table[v] = static_cast<std::uint16_t>(std::max(1L, std::lround(q * kMaxValue)));
  }
  return table;
}

}  // namespace autochair::nav::slam
