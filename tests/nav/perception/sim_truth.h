#pragma once

#include <Eigen/Core>
#include <vector>

#include "hw/sim/camera/depth_camera.h"
#include "nav/core/camera_model.h"
#include "nav/perception/perception_options.h"
#include "nav/perception/perception_types.h"

// Scoring of the pipeline's 2D cells against the simulated camera's per-pixel ground truth,
// as the perception issue defines it (5 cm cells, one-cell tolerance, within 4 m).
namespace autochair::nav::perception::testing {

// What one frame should have given, in 2D cells of the base frame: obstacles (walls, boxes,
// leaves, cylinders, people between 2 cm and the chair's height), drop-offs (a hole's lower
// floor or riser) and drivable floor (no obstacle or drop-off in the cell), from the labels and
// noise-free depths of pixels no deeper than `max_depth` (m).
struct SimTruth {
  std::vector<Eigen::Vector2f> obstacles, dropoffs, ground;
};
SimTruth SimTruthCells(const hw::sim::SimCameraFrame& frame, const CameraMount& mount,
                       const PerceptionOptions& options, double max_depth);

// Scores accumulated over frames (counts, so frames weigh by their cells).
struct SimScore {
  double recall_hit = 0, recall_n = 0, precision_hit = 0, precision_n = 0;
  double drop_hit = 0, drop_n = 0, false_sum = 0, ground_n = 0;

  void Add(const PerceptionFrame& result, const SimTruth& truth, double cell);
  double obstacle_recall() const { return recall_n > 0 ? recall_hit / recall_n : 1.0; }
  double obstacle_precision() const { return precision_n > 0 ? precision_hit / precision_n : 1.0; }
  // Share of drop-off truth cells marked as obstacle or drop-off; 1 when none was in view.
  double dropoff_recall() const { return drop_n > 0 ? drop_hit / drop_n : 1.0; }
  double ground_false_obstacle_rate() const { return ground_n > 0 ? false_sum / ground_n : 0.0; }
};

}  // namespace autochair::nav::perception::testing
