#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <optional>
#include <vector>

#include "nav/core/options.h"
#include "nav/core/pose2.h"
#include "nav/costmap/costmap.h"
#include "nav/costmap/inflation.h"

namespace autochair::nav::planning {

// Doorways and other gaps barely wider than the chair: a rectangle reaching one at an angle
// catches the frame with a corner (the paper: "one goal at the midpoint failed in low-clearance
// doors"), so the route runs straight and centred through it, square to the opening, for a
// stretch before and after.
struct PassageOptions {
  bool align = true;             // plan straight, centred runs through narrow passages
  double max_clearance_m = 0.5;  // a path pose this close to an obstacle may be in one, m
  double max_width_m = 1.3;      // openings up to this wide (between obstacle cells) count, m
  double search_radius_m = 0.9;  // obstacles looked for around the narrowest pose, m
  double approach_m = 1.0;       // straight, centred run before the opening's centre line, m
  double exit_m = 1.0;           // ... and after it, m
  double min_run_m = 0.45;       // shortest run either side worth aligning, m
  int max_passages = 8;          // passages aligned along one route

  template <class V>
  void VisitFields(V& v) {
    v.Field("align", align, "plan straight, centred runs through narrow passages");
    v.Field("max_clearance_m", max_clearance_m,
            "path poses this close to an obstacle may be in a narrow passage, m", Range{0.1, 2.0});
    v.Field("max_width_m", max_width_m, "widest opening aligned through, m", Range{0.3, 5.0});
    v.Field("search_radius_m", search_radius_m, "obstacle search radius around a passage, m",
            Range{0.2, 3.0});
    v.Field("approach_m", approach_m, "straight run before a passage, m", Range{0.1, 5.0});
    v.Field("exit_m", exit_m, "straight run after a passage, m", Range{0.1, 5.0});
    v.Field("min_run_m", min_run_m, "shortest straight run worth aligning, m", Range{0.05, 5.0});
    v.Field("max_passages", max_passages, "passages aligned along one route", Range{0, 100});
  }
};

// An opening between obstacles on two sides of a path.
struct NarrowPassage {
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();  // midway between the two sides, map frame
  Eigen::Vector2d axis = Eigen::Vector2d::UnitX();   // unit, square to the opening, along travel
  Eigen::Vector2d left = Eigen::Vector2d::Zero();    // the obstacle cells bounding it
  Eigen::Vector2d right = Eigen::Vector2d::Zero();
  double width_m = 0.0;     // clear width between the two sides' cells, m
  std::size_t pose = 0;     // the path pose nearest the centre
  std::size_t run_end = 0;  // one past the last pose of the narrow stretch holding it
};

// The first narrow passage along `path` at or after pose `from`: a stretch of poses whose cost
// says an obstacle is within max_clearance_m, with lethal cells on both sides of the path at
// most max_width_m apart. `map` must be inflated with `profile`. Nullopt when there is none.
std::optional<NarrowPassage> FindNarrowPassage(const std::vector<Pose2>& path, std::size_t from,
                                               const costmap::Costmap& map,
                                               const costmap::InflationProfile& profile,
                                               const PassageOptions& options);

}  // namespace autochair::nav::planning
