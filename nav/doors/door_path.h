#pragma once

#include <Eigen/Core>
#include <functional>
#include <optional>
#include <vector>

#include "nav/core/options.h"
#include "nav/core/pose2.h"

namespace autochair::nav::doors {

// How a traversal drives through an opening: straight and centred along its axis from
// approach_m before the opening to exit_m beyond it (the paper: goals up to, through and
// beyond the centre, perpendicular to it; one goal at the midpoint failed in tight doors).
struct DoorPathOptions {
  double approach_m = 1.0;      // straight run before the opening's line, m
  double min_approach_m = 0.6;  // ... at least, when the chair starts nearer, m
  // ... and at most, when the chair cannot turn onto the run nearer the opening (a leaf standing
  // out on this side is beside a run start approach_m before it), m.
  double max_approach_m = 2.0;
  double exit_m = 1.2;        // straight run beyond it, where the chair stops, m
  double on_line_m = 0.12;    // the chair is on the run within this of its line, m
  double on_line_rad = 0.35;  // ... and this of its heading, rad
  double spacing_m = 0.05;    // between path poses, m
  // Once the axle is this near the opening's line, or past it, the chair's front is in the frame:
  // replans go straight on to the exit from where it is, never back to the run's start (which
  // would turn it round in the doorway), m.
  double commit_m = 0.3;

  template <class V>
  void VisitFields(V& v) {
    v.Field("approach_m", approach_m, "straight run before the opening, m", Range{0.2, 5});
    v.Field("min_approach_m", min_approach_m, "shortest straight run before it, m", Range{0.1, 5});
    v.Field("max_approach_m", max_approach_m,
            "longest straight run before it, when the chair cannot turn onto a shorter one, m",
            Range{0.2, 5});
    v.Field("exit_m", exit_m, "straight run beyond the opening, where the chair stops, m",
            Range{0.5, 5});
    v.Field("on_line_m", on_line_m, "on the run within this of its line, m", Range{0.01, 1});
    v.Field("on_line_rad", on_line_rad, "... and this of its heading, rad", Range{0.01, 1.5});
    v.Field("spacing_m", spacing_m, "between path poses, m", Range{0.01, 0.5});
    v.Field("commit_m", commit_m, "this near the opening or past it, go straight on to the exit, m",
            Range{0, 2});
  }
};

// The path from `start` through the opening at `centre` along `axis` (unit, the way through):
// to the start of the straight run (unless the chair is on it already), then straight through
// to the exit, every pose heading along its segment and the exit along the axis. Within
// commit_m of the opening's line or beyond it, straight from `start` to the exit.
// `square`, when given, is the opening's unit normal: an axis tilted from it (along a leaf leaning
// over the opening) has its runs lengthened by 1 / cos(tilt), so that the run still starts
// approach_m before the opening's line and ends exit_m beyond it (the tilt counted up to 60
// degrees).
// `can_turn`, when given, says whether the chair can turn on the spot at a point (map frame):
// the run then starts at the first distance from the usual one (approach_m, or where the chair
// is when nearer) out to max_approach_m, in steps of kRunStep, where it can; with none, at the
// usual one.
std::vector<Pose2> DoorPath(const Pose2& start, const Eigen::Vector2d& centre,
                            const Eigen::Vector2d& axis, const DoorPathOptions& options = {},
                            const std::optional<Eigen::Vector2d>& square = std::nullopt,
                            const std::function<bool(const Eigen::Vector2d&)>& can_turn = {});

// The step between the run starts DoorPath tries, m.
constexpr double kRunStep = 0.1;

}  // namespace autochair::nav::doors
