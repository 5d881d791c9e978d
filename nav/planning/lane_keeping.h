#pragma once

#include <string>
#include <vector>

#include "nav/core/options.h"
#include "nav/core/pose2.h"
#include "nav/costmap/costmap.h"
#include "nav/costmap/footprint.h"
#include "nav/costmap/inflation.h"

namespace autochair::nav::planning {

// Keeping to one side of wide corridors, as people do: the planner's path runs down the middle
// (the cost gradient), where it meets everyone walking in either direction; shifted to the
// right it leaves the other half to oncoming people. Where the room is too tight (doorways,
// furniture) the shift fades out, so the path there stays as planned.
struct LaneOptions {
  std::string side = "right";    // "right", "left" or "none"
  double offset_m = 0.35;        // how far from the planned line, at most, m
  double min_clearance_m = 0.2;  // the shifted footprint keeps this far from obstacles, m
  double transition_m = 0.8;     // the shift fades in and out over this length, m

  template <class V>
  void VisitFields(V& v) {
    v.OneOf("side", side, "keep to this side of wide corridors: right, left or none",
            {"right", "left", "none"});
    v.Field("offset_m", offset_m, "largest shift from the planned line, m", Range{0, 2});
    v.Field("min_clearance_m", min_clearance_m,
            "clearance the shifted footprint keeps from obstacles, m", Range{0, 2});
    v.Field("transition_m", transition_m, "length over which the shift fades in and out, m",
            Range{0.1, 5});
  }
};

// The path shifted sideways where `map` (inflated with `profile`) leaves room: every shifted
// pose's footprint keeps min_clearance_m (by the inflated cost under it), and no pose is
// shifted where it would not; the start and the goal stay where they are. Poses' headings
// follow the shifted line. `path` is assumed densely sampled (a few cm between poses).
std::vector<Pose2> KeepToSide(const std::vector<Pose2>& path, const costmap::Costmap& map,
                              const costmap::Footprint& footprint,
                              const costmap::InflationProfile& profile, const LaneOptions& options);

}  // namespace autochair::nav::planning
