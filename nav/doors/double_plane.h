#pragma once

#include <vector>

#include "nav/doors/door_candidate.h"
#include "nav/doors/wall_clusters.h"

namespace autochair::nav::doors {

// Double-plane detection for two walls that intersect (more than parallel_tolerance_deg
// apart): a segment of one, min_leaf_length..max_width long, whose near end lies within
// hinge_max_gap of the planes' intersection at z = 0 is a leaf hinged there; the opening runs along
// the other wall from the hinge to the nearest segment on either side of it (nearest-neighbour
// search from the hinge). Each wall is tried as the leaf and as the wall. The hinge-side edge is
// the intersection itself, which is the leaf's visible face: right for a leaf open about 90 degrees
// seen from the opening's side.
std::vector<DoorCandidate> DoublePlaneCandidates(const WallView& a, const WallView& b,
                                                 const DoorOptions& options);

}  // namespace autochair::nav::doors
