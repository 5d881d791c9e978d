#pragma once

#include <Eigen/Core>
#include <vector>

#include "nav/doors/door_candidate.h"
#include "nav/doors/wall_clusters.h"

namespace autochair::nav::doors {

// Facing-leaves detection, for a double doorway seen from the side its two leaves open toward:
// both leaves stand about square to the wall and hide it beside both edges, the header is above
// the camera's view, and all the detector sees is two nearly parallel vertical planes
// (within facing_parallel_tolerance_deg) a door's width apart. A segment of each,
// min_leaf_length..facing_max_leaf_length long, overlapping the other by facing_min_overlap
// along their common direction, is a pair of leaves; their far ends from the viewpoint (the
// hinges) are the edges, and the opening's line runs through them, each leaf within
// facing_parallel_tolerance_deg of square to it. Told apart from a corridor whose walls the
// camera's range cuts off: both far ends lie within facing_max_end_range of the viewpoint, and no
// other segment of either plane starts within facing_clear_beyond_m past its far end. The edges are
// the leaves' inner faces at the hinge; a leaf seen from its outer face (the viewpoint outside the
// pair) has its edge moved leaf_thickness toward the other leaf.
std::vector<DoorCandidate> FacingLeavesCandidates(const WallView& a, const WallView& b,
                                                  const Eigen::Vector2f& viewpoint,
                                                  const DoorOptions& options);

}  // namespace autochair::nav::doors
