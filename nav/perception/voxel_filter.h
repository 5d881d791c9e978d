#pragma once

#include "nav/perception/perception_types.h"

namespace autochair::nav::perception {

// Step 2: one point per occupied voxel of edge `voxel_size` (m): the centroid of the voxel's
// points of its strongest label (obstacle > drop-off > ground > ignored), so a voxel where a
// wall meets the floor stays an obstacle and its point lies on the wall. Voxels are found by
// hashing their integer keys in a flat open-addressing table, one pass, no sorting; the output
// keeps the order in which voxels were first met, so it is deterministic. Non-finite points are
// dropped.
LabeledCloud VoxelFilter(const LabeledCloud& cloud, double voxel_size);

// Rank of a label when several share a voxel or a cell: the more dangerous one wins.
constexpr int LabelPriority(PointLabel label) {
  switch (label) {
    case PointLabel::kObstacle:
      return 3;
    case PointLabel::kDropOff:
      return 2;
    case PointLabel::kGround:
      return 1;
    case PointLabel::kIgnored:
      return 0;
  }
  return 0;
}

}  // namespace autochair::nav::perception
