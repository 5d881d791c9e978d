#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "nav/core/options.h"
#include "nav/core/status.h"
#include "nav/slam/hit_moments.h"
#include "nav/slam/probability_grid.h"

namespace autochair::nav::slam {

// How scans are written into submaps.
struct SubmapOptions {
  double resolution = 0.05;  // cell size, m (the 5 cm)
  // Scans a submap receives before it is finished. A new submap starts when the newest one is
  // half full, so that the scan matcher always has one with at least half this many scans.
  int scans_per_submap = 30;
  double hit_probability = 0.6;    // occupancy evidence of a return in its cell
  double miss_probability = 0.46;  // evidence of a ray passing through a cell
  double min_probability = 0.12;   // the odds never go below this (a wall can come back)
  double max_probability = 0.97;   // ... nor above this (a moved chair can vanish)
  bool insert_free_space = true;   // rays clear the cells they cross

  template <class V>
  void VisitFields(V& v) {
    v.Field("resolution", resolution, "submap cell size, m", Range{0.01, 0.5});
    v.Field("scans_per_submap", scans_per_submap, "scans inserted into each submap",
            Range{2, 100000});
    v.Field("hit_probability", hit_probability, "occupancy evidence of a return",
            Range{0.5001, 0.99});
    v.Field("miss_probability", miss_probability, "occupancy evidence of a ray crossing",
            Range{0.01, 0.5});
    v.Field("min_probability", min_probability, "lowest occupancy probability", Range{0.01, 0.5});
    v.Field("max_probability", max_probability, "highest occupancy probability", Range{0.5, 0.999});
    v.Field("insert_free_space", insert_free_space, "rays clear the cells they cross");
  }
  Status Validate() const;
};

// A local map: the scans of a stretch of the trajectory written at their estimated poses into
// one probability grid, in the local SLAM frame (axis-aligned with it).
struct Submap {
  explicit Submap(double resolution) : grid(resolution), returns(resolution) {}
  ProbabilityGrid grid;
  HitMoments returns;     // the exact returns, for sub-cell refinement
  int scans = 0;          // scans inserted so far
  bool finished = false;  // no more scans will be inserted
};

// Writes one scan into a grid: each return's cell gets a hit, each cell its ray crosses a miss
// (once per scan each; a cell both hit and crossed counts as hit).
class RangeInserter {
 public:
  explicit RangeInserter(const SubmapOptions& options);
  // origin: the sensor position, hits: the returns, both in the grid's frame (m).
  void Insert(const Eigen::Vector2d& origin, const std::vector<Eigen::Vector2d>& hits,
              ProbabilityGrid& grid) const;

 private:
  std::vector<std::uint16_t> hit_table_;
  std::vector<std::uint16_t> miss_table_;
  bool insert_free_space_;
};

}  // namespace autochair::nav::slam
