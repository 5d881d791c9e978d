#pragma once

#include <span>

#include "nav/doors/door_options.h"
#include "nav/doors/wall_clusters.h"

namespace autochair::nav::doors {

// Where a run of points ends, along the wall.
struct EdgeEstimate {
  float t = 0.0f;   // m
  int support = 0;  // points in the density window behind the edge
};

// The end of a run of along-wall coordinates `t` (sorted ascending) on side +1 (its largest
// values) or -1 (its smallest). The outermost extreme is biased by noise (outward) and by point
// spacing (inward, up to one spacing); instead the estimate takes the outermost points covering
// edge_slab at the density measured over edge_window, whose centroid lies half their width
// inside the edge on a uniformly sampled surface, noisy or not.
EdgeEstimate EstimateEnd(std::span<const float> t, int side, const DoorOptions& options);

// The end of a segment of a wall view, from the view's full-resolution band within pad of the
// segment (pad covers voxel centroids lying inside the points they stand for).
EdgeEstimate EstimateSegmentEnd(const WallView& view, const WallSegment& segment, int side,
                                float pad, const DoorOptions& options);

}  // namespace autochair::nav::doors
