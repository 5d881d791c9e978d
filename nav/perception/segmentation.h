#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "nav/perception/depth_rays.h"
#include "nav/perception/organized_cloud.h"
#include "nav/perception/perception_options.h"
#include "nav/perception/perception_types.h"

namespace autochair::nav::perception {

// Labels of the organised cloud (steps 3 and 4).
struct Segmentation {
  std::vector<PointLabel> labels;  // one per pixel; meaningful only where the point is valid
  // Where rays that ended below the floor crossed z = 0: the floor that is missing there (the
  // edge of a step down, the mouth of a hole), base frame, m. Labelled kDropOff downstream.
  std::vector<Eigen::Vector3f> dropoff_edges;
};

// Ground / obstacle / drop-off segmentation on the organised cloud.
//  - A candidate is a point whose normal is within normal_threshold_deg of up.
//  - Seeds are candidates at floor level (between -max_step_down and half of
//    ground_centroid_max: a surface sitting at the paper's 10 cm limit, like a 10 cm step top,
//    must not seed through noise). Ground grows from the seeds over image neighbours that are
//    candidates and continue the local plane within a step tolerance, so a 10° ramp stays
//    ground when it rises past 10 cm while a step, a table top or a lower floor does not join.
//  - Points whose normal was spoiled (noise, the foot of a wall) but which lie on the plane of
//    nearby ground within the tolerance are ground too; obstacles must rise out of the floor.
//  - The rest between the floor and max_obstacle_height is obstacle; above it, ignored.
//  - Negative obstacles: a non-ground point lower than -max_step_down is a drop-off, and so is
//    the floor its ray crossed (kept in dropoff_edges) when that crossing is inside the range
//    limits — even when the point itself lies beyond max_range (a deep stairwell).
Segmentation Segment(const OrganizedCloud& cloud, const std::vector<Eigen::Vector3f>& normals,
                     const DepthRays& rays, const PerceptionOptions& options);

// Segment for a stream of frames: keeps its per-pixel scratch between calls and writes into
// `out` reusing its buffers. Same results as Segment.
class Segmenter {
 public:
  void Run(const OrganizedCloud& cloud, const std::vector<Eigen::Vector3f>& normals,
           const DepthRays& rays, const PerceptionOptions& options, Segmentation& out);

 private:
  std::vector<float> height_sigma_;      // vertical noise per pixel, m
  std::vector<std::uint8_t> candidate_;  // per pixel: upward normal, below the chair's height
  std::vector<std::uint8_t> ground_;     // per pixel
  std::vector<int> queue_;               // ground pixels in the order they were reached
  std::vector<int> anchor_;              // per pixel: the ground point it was absorbed from
};

// The valid points with their labels, then the drop-off edges as kDropOff points.
LabeledCloud ToLabeledCloud(const OrganizedCloud& cloud, const Segmentation& segmentation);
// The same into `out`, reusing its buffers.
void ToLabeledCloud(const OrganizedCloud& cloud, const Segmentation& segmentation,
                    LabeledCloud& out);

}  // namespace autochair::nav::perception
