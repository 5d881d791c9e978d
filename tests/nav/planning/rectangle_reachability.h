#pragma once

#include <cstdint>
#include <vector>

#include "nav/core/pose2.h"
#include "nav/costmap/costmap.h"
#include "nav/costmap/footprint.h"
#include "nav/costmap/inflation.h"

namespace autochair::nav::planning::testing {

// Ground truth for "can the chair's rectangle drive from A to B", independent of the planner:
// the connected components of a configuration-space lattice over (cell, heading class), the
// classes 22.5° apart. A state is free when its cell is below inscribed (and known) and the
// rectangle at the cell's centre and that heading covers no lethal cell (FootprintInCollision;
// unknown cells under it do not count). Moves, all reversible: turn in place to a neighbouring
// class; or step to one of the 8 neighbouring cells whose direction is within 22.5° of the
// heading, forward or backward, keeping the heading. Both ends of a move must be free (the
// half-cell rim of the footprint check covers what a 22.5° turn or a one-cell step sweeps
// between them). Cells below the profile's circumscribed cost are free at every heading without
// a check (the inflation's own guarantee), so labelling a map costs one footprint check per
// state near walls only.
class RectangleReachability {
 public:
  static constexpr int kHeadingClasses = 16;

  // Labels every state of `map`, which must be inflated with `profile` for `footprint`.
  RectangleReachability(const costmap::Costmap& map, const costmap::Footprint& footprint,
                        const costmap::InflationProfile& profile);

  // True when some free state the pose attaches to (its cell, the two heading classes either
  // side of its yaw) shares a component with one `b` attaches to.
  bool Connected(const Pose2& a, const Pose2& b) const;
  // True when the pose attaches to at least one free state.
  bool OnLattice(const Pose2& pose) const;

  int components() const { return components_; }

 private:
  // Component labels of the free states the pose attaches to (at most two; -1 for none).
  std::pair<std::int32_t, std::int32_t> Labels(const Pose2& pose) const;

  const costmap::Costmap& map_;
  int classes_ = kHeadingClasses;    // distinct classes: 8 for a front-back symmetric rectangle
  std::vector<std::int32_t> label_;  // per state (cell · classes_ + class), -1 when not free
  int components_ = 0;
};

}  // namespace autochair::nav::planning::testing
