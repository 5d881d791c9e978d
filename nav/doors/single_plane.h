#pragma once

#include <vector>

#include "nav/doors/door_candidate.h"
#include "nav/doors/wall_clusters.h"

namespace autochair::nav::doors {

// Single-plane detection: every pair of segments of one wall, each at least min_segment_length
// long, with a gap between them of
// min_candidate_width..max_width is a candidate, its edges the segments' facing ends (min/max
// search along the wall, refined by EstimateSegmentEnd).
std::vector<DoorCandidate> SinglePlaneCandidates(const WallView& view, const DoorOptions& options);

}  // namespace autochair::nav::doors
