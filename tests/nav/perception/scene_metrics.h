#pragma once

#include <Eigen/Core>
#include <vector>

#include "nav/perception/perception_types.h"
#include "tests/nav/perception/synthetic_frames.h"

// Scoring of 2D cells against a rendered frame's truth, as the perception issue defines it:
// cells of `cell` metres, a detection within `tolerance` cells (Chebyshev) of a truth cell
// matches, and only cells within `max_distance` of the base origin count.
namespace autochair::nav::perception::testing {

struct CellScore {
  double recall = 1.0;     // truth cells with a detection nearby / truth cells
  double precision = 1.0;  // detections with a truth cell nearby / detections
  int truth = 0;
  int detected = 0;
};

// Centres of the cells holding truth pixels of `label` whose depth lies in [min_depth,
// max_depth] (the pipeline's range limits: what it could have seen). For kDropOff the cells
// where the drop-off pixels' rays crossed the floor are included: that is the edge to avoid.
std::vector<Eigen::Vector2f> TruthCells(const RenderedFrame& frame, PointLabel label, double cell,
                                        double min_depth, double max_depth);

CellScore ScoreCells(const std::vector<Eigen::Vector2f>& detected,
                     const std::vector<Eigen::Vector2f>& truth, double cell,
                     double max_distance = 4.0, int tolerance = 1);

// Detected obstacle cells on truth ground that are not within `tolerance` cells of any truth
// obstacle or drop-off cell, divided by the number of truth ground cells.
double GroundFalseObstacleRate(const std::vector<Eigen::Vector2f>& detected_obstacles,
                               const std::vector<Eigen::Vector2f>& truth_ground,
                               const std::vector<Eigen::Vector2f>& truth_blocked, double cell,
                               double max_distance = 4.0, int tolerance = 1);

}  // namespace autochair::nav::perception::testing
