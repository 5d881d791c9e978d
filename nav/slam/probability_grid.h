#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <vector>

#include "nav/core/grid_geometry.h"

namespace autochair::nav::slam {

// Occupancy probabilities on a 2D grid that grows as data arrives (a submap's grid).
// A cell holds a 15-bit value v: 0 = unknown, else the probability of occupancy v / 32767.
// Scan matchers read the raw values (unknown reads as probability 0, below every observed cell:
// points in unexplored space score nothing).
class ProbabilityGrid {
 public:
  static constexpr int kMaxValue = 32767;
  static constexpr std::uint16_t kUnknown = 0;

  // An empty grid: no cells until the first GrowToInclude.
  explicit ProbabilityGrid(double resolution);

  const GridGeometry& geometry() const { return geometry_; }
  double resolution() const { return geometry_.resolution(); }
  int width() const { return geometry_.width(); }
  int height() const { return geometry_.height(); }
  const std::vector<std::uint16_t>& values() const { return values_; }
  bool empty() const { return values_.empty(); }

  // Grows the grid (keeping its cells where they are in the world) so that every point of the
  // box [lo, hi] lies inside, with room to spare so that growing is rare.
  void GrowToInclude(const Eigen::Vector2d& lo, const Eigen::Vector2d& hi);

  // 0 for unknown or outside the grid, else the occupancy probability.
  double Probability(CellIndex c) const;
  bool IsKnown(CellIndex c) const;

  // The bilinear interpolation of the probabilities (unknown and outside = 0) between the cell
  // centres around p (map frame, m), and its gradient (1/m) when asked.
  double Interpolate(const Eigen::Vector2d& p, Eigen::Vector2d* gradient = nullptr) const;

  // An update: applies `table` (a new value for each old one) to a cell at most once between
  // two FinishUpdate calls. The cell must be inside the grid.
  void ApplyOnce(CellIndex c, const std::vector<std::uint16_t>& table);
  void FinishUpdate();

  // The table that multiplies a cell's odds by odds(p) (unknown cells become p), with the result
  // clamped to [min_p, max_p].
  static std::vector<std::uint16_t> OddsTable(double p, double min_p, double max_p);

 private:
  static constexpr std::uint16_t kUpdatedFlag = 0x8000;
  GridGeometry geometry_;
  std::vector<std::uint16_t> values_;
  std::vector<std::size_t> updated_;  // cells changed since the last FinishUpdate
};

}  // namespace autochair::nav::slam
