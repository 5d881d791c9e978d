#pragma once

#include "nav/core/option_ranges.h"
#include "nav/core/options.h"
#include "nav/core/status.h"

namespace autochair::nav::doors {

// Every threshold of the door detector. The chair's width is not here: the detector takes the
// ChairModel and accepts openings of at least chair.width + width_margin.
struct DoorOptions {
  // Input preparation.
  double voxel_leaf = 0.03;       // voxel grid edge for plane and cluster search, m (0 = off)
  double floor_clearance = 0.05;  // points lower than this are floor, dropped, m
  // (1) Wall extraction.
  double ransac_distance = 0.04;        // plane inlier distance, m
  int ransac_iterations = 200;          // RANSAC iteration cap (PCL stops earlier when confident)
  double vertical_tolerance_deg = 5.0;  // a wall's normal may be this far from horizontal
  double band_min_z = 0.5;              // wall midsection searched for gaps, m: above
  double band_max_z = 1.1;              // floor clutter and below low headers
  int min_wall_points = 60;             // fewer plane inliers (after voxelling) is no wall
  double min_wall_separation = 0.25;    // a plane parallel to an earlier wall and nearer than
                                        // this is that wall's depth (jambs, trim), not searched, m
  // (2) Wall segments.
  double cluster_tolerance = 0.10;    // wall points closer than this are one segment, m
  int cluster_min_size = 15;          // smaller segments are noise (voxelled points)
  int cluster_max_size = 100000;      // voxelled points
  double min_segment_length = 0.05;   // shorter wall segments bound no opening (posts, clutter), m
  double min_candidate_width = 0.40;  // narrower gaps are not door candidates at all, m
  double parallel_tolerance_deg = 15.0;  // planes closer than this in angle do not intersect
  double hinge_max_gap = 0.20;           // a leaf's near end lies within this of the hinge line, m
  double min_leaf_length = 0.30;         // a shorter segment is no leaf (shelf sides, posts), m
  double leaf_thickness = 0.04;          // a leaf seen from its outer face stands this far into the
                                         // opening (doors are 35-45 mm), m
  // Facing leaves (both leaves of a double doorway open toward the chair, the wall hidden).
  double facing_parallel_tolerance_deg = 25.0;  // the leaves' planes at most this far from
                                                // parallel, and each from square to the line
                                                // through the hinges: leaves open 90..115 deg
  double facing_max_leaf_length = 1.30;  // a longer segment is wall, not a leaf: leaves are at most
                                         // 1.2 m wide, plus a jamb's side face in line, m
  double facing_min_overlap = 0.30;      // the leaves overlap along their direction by this, m
  double facing_max_end_range = 4.0;     // both hinges nearer the viewpoint than this: the camera
                                         // (4.5 m) cuts a corridor's walls off at about 4.5 m, so
                                         // ends that far may be the range's, not hinges, m
  double facing_clear_beyond_m = 0.50;   // no more of a leaf's plane this far past its hinge:
                                         // a wall going on past a gap is a corridor's, m
  double edge_slab = 0.03;       // edge estimate: centroid of the outermost slab this wide, m
  double edge_window = 0.15;     // point density at an edge is measured over this length, m
  double edge_max_behind = 0.0;  // edge points lie at most this far behind the wall's face, m:
                                 // a jamb's side face, seen at an angle, would pull the edge in
  // (3) Validation.
  double width_margin = 0.10;  // an opening must be chair.width + this wide, m
  double max_width = 2.0;      // wider gaps are not doors: hall entrances and double doorways reach
                               // 1.8 m, and a jamb-less edge measures up to ~0.1 m wide, m
  double opening_margin = 0.04;     // the opening tested for stray points is inset by this, m
  double opening_depth = 0.25;      // ... and reaches this far either side of the wall, m
  int max_stray_points = 15;        // more points inside the opening below band_max_z: blocked
  double min_header_height = 1.45;  // chair plus rider: a header lower than this blocks, m
  int max_header_points = 15;       // more points in the opening above band_max_z: low header
  // (4) Search.
  int min_remaining_points = 100;  // stop looking for walls below this many points left
  int max_walls = 5;               // planes tried per call
  int seed = 12345;                // RANSAC sampling seed: same cloud, same answer

  template <class V>
  void VisitFields(V& v) {
    v.Field("voxel_leaf", voxel_leaf, "voxel edge for the plane and cluster search, m (0 = off)",
            Range{0.0, 0.2});
    v.Field("floor_clearance", floor_clearance, "points below this are floor, m", Range{0.0, 0.5});
    v.Field("ransac_distance", ransac_distance, "wall plane inlier distance, m", Range{0.005, 0.2});
    v.Field("ransac_iterations", ransac_iterations, "RANSAC iteration cap", Range{10, 100000});
    v.Field("vertical_tolerance_deg", vertical_tolerance_deg,
            "wall normal tolerance from horizontal, degrees", Range{0.5, 45});
    v.Field("band_min_z", band_min_z, "bottom of the wall midsection, m", Range{0.0, 2.0});
    v.Field("band_max_z", band_max_z, "top of the wall midsection, m", Range{0.1, 2.5});
    v.Field("min_wall_points", min_wall_points, "fewest inliers of a wall plane",
            Range{3, 1000000});
    v.Field("min_wall_separation", min_wall_separation,
            "parallel planes nearer than this to a wall are part of it, m", Range{0.0, 2.0});
    v.Field("cluster_tolerance", cluster_tolerance, "wall segment clustering distance, m",
            Range{0.01, 1.0});
    v.Field("cluster_min_size", cluster_min_size, "smallest wall segment, points",
            Range{1, 1000000});
    v.Field("cluster_max_size", cluster_max_size, "largest wall segment, points",
            Range{1, 10000000});
    v.Field("min_segment_length", min_segment_length, "shortest wall segment bounding a door, m",
            Range{0.0, 2.0});
    v.Field("min_candidate_width", min_candidate_width, "narrower gaps are not door candidates, m",
            Range{0.05, 2.0});
    v.Field("parallel_tolerance_deg", parallel_tolerance_deg,
            "planes within this angle are parallel, degrees", Range{1, 80});
    v.Field("hinge_max_gap", hinge_max_gap, "leaf end to hinge line distance, m", Range{0.0, 1.0});
    v.Field("min_leaf_length", min_leaf_length, "shortest door leaf segment, m", Range{0.0, 2.0});
    v.Field("leaf_thickness", leaf_thickness, "door leaf thickness, m", Range{0.0, 0.2});
    v.Field("facing_parallel_tolerance_deg", facing_parallel_tolerance_deg,
            "facing leaves' largest angle from parallel, degrees", Range{0.5, 45});
    v.Field("facing_max_leaf_length", facing_max_leaf_length, "longest facing leaf segment, m",
            Range{0.1, 10.0});
    v.Field("facing_min_overlap", facing_min_overlap, "facing leaves' least overlap, m",
            Range{0.0, 2.0});
    v.Field("facing_max_end_range", facing_max_end_range,
            "facing leaves' hinges at most this far from the viewpoint, m", Range{0.5, 20.0});
    v.Field("facing_clear_beyond_m", facing_clear_beyond_m,
            "no more of a facing leaf's plane this far past its hinge, m", Range{0.0, 3.0});
    v.Field("edge_slab", edge_slab, "outermost slab used for an edge estimate, m", Range{0.0, 0.3});
    v.Field("edge_window", edge_window, "edge density window, m", Range{0.01, 1.0});
    v.Field("edge_max_behind", edge_max_behind, "edge points' largest distance behind the wall, m",
            Range{0.0, 0.2});
    v.Field("width_margin", width_margin, "opening width beyond the chair's, m", Range{0.0, 1.0});
    v.Field("max_width", max_width, "widest door, m", Range{0.3, 5.0});
    v.Field("opening_margin", opening_margin, "inset of the opening checked for stray points, m",
            Range{0.0, 0.3});
    v.Field("opening_depth", opening_depth, "opening check depth either side of the wall, m",
            Range{0.01, 2.0});
    v.Field("max_stray_points", max_stray_points, "stray points tolerated in the opening",
            Range{0, 100000});
    v.Field("min_header_height", min_header_height, "lowest acceptable header, m", Range{0.5, 3.0});
    v.Field("max_header_points", max_header_points,
            "points tolerated in the opening between band top and min_header_height",
            Range{0, 100000});
    v.Field("min_remaining_points", min_remaining_points, "stop below this many points left",
            Range{3, 1000000});
    v.Field("max_walls", max_walls, "planes tried per call", Range{1, 50});
    v.Field("seed", seed, "RANSAC seed", Range{0, 2147483647});
  }

  Status Validate() const {
    if (Status s = CheckOptionRanges(*this); !s.ok()) return s;
    if (band_min_z >= band_max_z) {
      return Status::Error("invalid_config", "band_min_z must be below band_max_z");
    }
    if (band_max_z > min_header_height) {
      return Status::Error("invalid_config", "band_max_z must not exceed min_header_height");
    }
    if (cluster_min_size > cluster_max_size) {
      return Status::Error("invalid_config", "cluster_min_size exceeds cluster_max_size");
    }
    if (voxel_leaf > 0 && cluster_tolerance < 1.5 * voxel_leaf) {
      return Status::Error("invalid_config",
                           "cluster_tolerance must be at least 1.5 voxel_leaf, or every "
                           "wall falls apart into voxels");
    }
    if (min_leaf_length > facing_max_leaf_length) {
      return Status::Error("invalid_config", "min_leaf_length exceeds facing_max_leaf_length");
    }
    if (min_candidate_width >= max_width) {
      return Status::Error("invalid_config", "min_candidate_width must be below max_width");
    }
    return Status::Ok();
  }
};

}  // namespace autochair::nav::doors
