#pragma once

#include <vector>

#include "nav/slam/hit_moments.h"
#include "nav/slam/probability_grid.h"
#include "nav/slam/submap.h"
#include "tests/nav/slam/synthetic_scans.h"

namespace autochair::nav::slam::testing {

// A submap of the analytic room built from exact full-circle scans at a few known poses.
inline Submap RoomSubmap(double resolution = 0.05) {
  SubmapOptions options;
  options.resolution = resolution;
  RangeInserter inserter(options);
  Submap submap(resolution);
  const SegmentWorld room = AnalyticRoom();
  for (const Pose2& p : {Pose2(1.5, 1.0, 0.0), Pose2(4.0, 3.0, 1.0), Pose2(6.5, 4.5, 2.5),
                         Pose2(3.0, 5.0, -2.0), Pose2(5.0, 1.5, 0.5)}) {
    const RangeScan scan = SimulateScan(room, p, 360, 2 * 3.14159265358979, 20.0);
    std::vector<Eigen::Vector2d> hits;
    for (const Eigen::Vector2f& q : ScanToPoints(scan, 0.1, 20.0)) {
      hits.push_back(p * q.cast<double>());
    }
    // Several times each, so that the walls are confidently occupied.
    for (int k = 0; k < 4; ++k) inserter.Insert(p.translation(), hits, submap.grid);
    for (const Eigen::Vector2d& h : hits) submap.returns.Add(h);
    ++submap.scans;
  }
  return submap;
}

inline ProbabilityGrid RoomGrid(double resolution = 0.05) { return RoomSubmap(resolution).grid; }

}  // namespace autochair::nav::slam::testing
