#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "nav/core/pose2.h"
#include "nav/slam/odometry_noise.h"
#include "nav/slam/range_scan.h"

namespace autochair::nav::slam::testing {

// An analytic world of wall segments (map frame, m), for fake range data with exact truth.
struct Segment {
  Eigen::Vector2d a, b;
};
struct SegmentWorld {
  std::vector<Segment> walls;
  void AddBox(const Eigen::Vector2d& lo, const Eigen::Vector2d& hi);  // four walls
};

// An 8 m x 6 m room with its lower-left corner at the origin, a pillar, a cabinet and a niche
// so that no two poses see the same thing.
SegmentWorld AnalyticRoom();

// A square loop corridor: outer walls side x side (lower-left at the origin), inner block leaving
// a corridor `width` wide, with posts and alcoves on its walls so that matching has features
// along each leg (a bare corridor constrains nothing along its axis).
SegmentWorld SquareCorridor(double side = 12.0, double width = 2.0);

// A laser scan of the world from `pose`: `beams` beams evenly over `fov_rad` centred on the
// heading, each the nearest wall hit within max_range (else +inf), plus N(0, sigma) range noise.
RangeScan SimulateScan(const SegmentWorld& world, const Pose2& pose, int beams = 180,
                       double fov_rad = 3.14159265358979, double max_range = 20.0,
                       double range_sigma = 0.0, NormalRng* rng = nullptr);

// Poses around the corridor's centre line, counter-clockwise, `step` metres apart, turning at
// the corners, for `laps` laps.
std::vector<Pose2> CorridorTour(double side = 12.0, double width = 2.0, double step = 0.3,
                                int laps = 1);

}  // namespace autochair::nav::slam::testing
