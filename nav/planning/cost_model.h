#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <limits>
#include <optional>
#include <vector>

#include "nav/core/pose2.h"
#include "nav/costmap/costmap.h"
#include "nav/costmap/footprint.h"
#include "nav/costmap/inflation.h"
#include "nav/planning/global_planner_options.h"

namespace autochair::nav::planning {

// The 8 grid moves, counter-clockwise from +x; move m has heading m · 45°.
inline constexpr std::array<int, 8> kMoveDx = {1, 1, 0, -1, -1, -1, 0, 1};
inline constexpr std::array<int, 8> kMoveDy = {0, 1, 1, 1, 0, -1, -1, -1};

// What the planner may traverse and at what price, on costmaps inflated with one profile:
// - the chair's centre may not be on an inscribed or lethal cell, nor on an unknown one unless
//   allowed;
// - the rectangle (FootprintCost's cells) may not cover a lethal cell at the pose's heading.
//   The rectangle is split into a few tiles; a tile is clear when the lower bound on the
//   obstacle distance that its centre cell's inflated cost implies exceeds the tile's reach
//   (with the default chair, whenever that cell is below inscribed), and only the other tiles
//   are walked cell by cell. Centre costs below the profile's circumscribed cost need no check.
//   (So the costmap must be inflated with `profile`: its costs are trusted.)
// - a step's cost is its length times 1 + cost_weight · cost / 252.
class CostModel {
 public:
  static constexpr float kBlocked = std::numeric_limits<float>::infinity();
  // Headings the search tries for a cell entered by a move: the move's own, then ±22.5°, so a
  // doorway at an angle to the grid is not refused for want of a matching move direction.
  static constexpr int kHeadingClasses = 16;  // 22.5° apart

  CostModel(const GlobalPlannerOptions& options, const costmap::Footprint& footprint,
            const costmap::InflationProfile& profile);

  // Binds the model to a costmap for one plan and clears the per-cell heading cache.
  void Reset(const costmap::Costmap& map);
  const costmap::Costmap& map() const { return *map_; }

  // Cost per metre of standing on a cell of this cost: ≥ 1, or kBlocked.
  float Multiplier(costmap::Cost c) const { return multiplier_[c]; }
  float MultiplierAt(std::size_t index) const { return multiplier_[map_->costs()[index]]; }
  // The cost of the cell holding a map-frame point (unknown off the map).
  costmap::Cost CostAt(const Eigen::Vector2d& p) const {
    const auto cell = map_->WorldToCell(p);
    return cell ? map_->at(*cell) : costmap::kNoInformation;
  }
  // True when a pose on a cell of this cost needs the rectangle checked.
  bool NeedsFootprintCheck(costmap::Cost c) const { return c >= check_from_cost_; }

  // The heading class (0..15, heading class · 22.5°) at which the chair fits at the centre of
  // the cell entered by grid move `move`, trying the move's heading first; -1 when none fits.
  // Cached per cell. The cell itself must not be blocked.
  int EntryHeading(std::size_t index, int move);
  // True when the chair may stand at an arbitrary pose (centre not blocked, footprint clear).
  // A centre exactly on a cell edge or corner (where a diagonal grid step passes between two
  // cells) belongs to every cell touching it, and is not blocked when one of them is not.
  bool PoseFree(const Pose2& pose) const;

  // The cost of driving the straight segment a→b (each cell it crosses, by the length inside
  // it), or nullopt when it crosses a blocked cell. With `check_footprint` the rectangle is also
  // checked at the segment's heading every quarter cell, a included.
  std::optional<double> SegmentCost(const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                                    bool check_footprint) const;

  const costmap::Footprint& footprint() const { return footprint_; }

 private:
  // The footprint check for a pose whose centre cell has cost `c` (not blocked).
  bool FootprintClear(const Pose2& pose, costmap::Cost c) const;
  // The same check for the pose at a cell's centre at heading class `cls` (< distinct_classes_),
  // by the class's stencil where it fits inside the map.
  bool CellPoseClear(std::size_t index, int cls) const;
  bool HeadingClassFree(std::size_t index, int cls);
  // The highest cost among the traversable cells touching p, or nullopt when none is.
  std::optional<costmap::Cost> CentreCost(const Eigen::Vector2d& p) const;

  costmap::Footprint footprint_;
  costmap::Cost check_from_cost_;  // centre costs below this need no footprint check
  std::array<float, 256> multiplier_{};
  // Per cost: a lower bound on the distance from the cell's centre to the nearest lethal cell
  // centre, m, less half a cell diagonal (the pose may be anywhere in the cell).
  std::array<double, 256> clear_radius_{};
  // Tiles of the footprint: centres in the base frame, and each as a footprint of its own.
  std::vector<Eigen::Vector2d> tile_centres_;
  costmap::Footprint tile_;
  double tile_reach_ = 0.0;  // from a tile's centre to its grown corners, m
  // Front-back symmetric footprints look the same at heading θ and θ + π.
  int distinct_classes_ = kHeadingClasses;
  // Per cost: no lethal cell centre lies within this squared distance (cells) of the centre of
  // a cell of that cost.
  std::array<std::int64_t, 256> lethal_free_d2_{};
  // Per distinct heading class, the cells FootprintCost covers for a pose at a cell's centre
  // (a hair more: a cell exactly on the grown outline counts), nearest first; a check starts
  // past those the centre's cost proves clear (stencil_start_), where the nearest obstacle, and
  // so most collisions, lie. `offset` is for the bound map's width.
  struct StencilCell {
    int dx, dy;
    std::int64_t d2;  // dx² + dy²
    std::ptrdiff_t offset;
  };
  std::vector<std::vector<StencilCell>> stencils_;
  std::vector<std::array<std::uint16_t, 256>> stencil_start_;  // per class, per centre cost
  int stencil_reach_ = 0;                                      // largest |dx| or |dy|, cells
  int stencil_width_ = -1;  // the map width the offsets were computed for
  const costmap::Costmap* map_ = nullptr;
  // Per cell: bit 2k = heading class k checked, bit 2k+1 = the chair fits.
  std::vector<std::uint32_t> heading_cache_;
  std::vector<std::uint32_t> cached_cells_;  // cells with a non-zero cache entry
};

}  // namespace autochair::nav::planning
