#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstddef>
#include <memory>
#include <vector>

#include "nav/core/options.h"
#include "nav/perception/perception_types.h"

namespace autochair::nav::perception {

// Settings of the 3D obstacle memory. The probabilities are OctoMap's log-odds sensor model;
// with the defaults a voxel seen occupied for a while (clamped at 0.9) is cleared after 6 frames
// whose rays pass through it (0.6 s at 10 Hz), and a voxel never seen becomes occupied at the
// first hit.
struct ObstacleMemoryOptions {
  double resolution = 0.05;       // voxel edge, m
  double window_half_size = 4.0;  // voxels further than this from the chair in x or y are
                                  // forgotten, m (covers the paper's 4 m x 4 m local costmap)
  double z_min = 0.02;            // lowest voxel centre kept, m (the floor voxel [0, 5 cm) is in)
  double z_max = 1.5;             // highest voxel centre kept, m (the chair's height)
  double max_range = 4.5;         // rays are cut here: free up to it, no hit beyond, m
  double prob_hit = 0.7;          // occupancy probability after one hit
  double prob_miss = 0.4;         // occupancy probability after one pass-through
  double clamping_min = 0.12;     // lower probability bound (keeps re-occupying fast)
  double clamping_max = 0.9;      // upper probability bound (keeps clearing fast)
  double occupancy_threshold = 0.5;  // above this a voxel is occupied
  // An occupied voxel none of whose 26 neighbours is occupied is a flying pixel (a depth mixed
  // between an edge and what lies behind it, seen once, on a line of sight later rays end short
  // of, so never cleared): it is not projected to the 2D cells. Real things span voxels: a
  // chair leg in z, a table top in x and y.
  bool drop_isolated_voxels = true;

  template <class V>
  void VisitFields(V& v) {
    v.Field("resolution", resolution, "voxel edge, m", Range{0.01, 0.5});
    v.Field("window_half_size", window_half_size,
            "memory kept within this distance of the chair in x and y, m", Range{0.5, 20});
    v.Field("z_min", z_min, "lowest voxel centre kept, m", Range{-1, 3});
    v.Field("z_max", z_max, "highest voxel centre kept, m", Range{0, 5});
    v.Field("max_range", max_range, "rays are cut at this length, m", Range{0.2, 20});
    v.Field("prob_hit", prob_hit, "occupancy probability after a hit", Range{0.51, 0.99});
    v.Field("prob_miss", prob_miss, "occupancy probability after a pass-through",
            Range{0.01, 0.49});
    v.Field("clamping_min", clamping_min, "lower occupancy probability bound", Range{0.01, 0.49});
    v.Field("clamping_max", clamping_max, "upper occupancy probability bound", Range{0.51, 0.999});
    v.Field("occupancy_threshold", occupancy_threshold, "above this a voxel is occupied",
            Range{0.1, 0.9});
    v.Field("drop_isolated_voxels", drop_isolated_voxels,
            "occupied voxels without an occupied neighbour are not projected (flying pixels)");
  }
  Status Validate() const;
};

// What the memory knows about a point.
enum class Occupancy { kUnknown, kFree, kOccupied };

// 2D cells (column footprints of voxels), centres in the memory's frame.
struct Cells2D {
  std::vector<Eigen::Vector2f> centres;  // m, ascending in x, then y
  float cell_size = 0.05f;               // m
};

// What one Insert did, for the benchmark and tests.
struct InsertStats {
  std::size_t rays = 0;           // rays cast (distinct endpoint voxels)
  std::size_t free_voxels = 0;    // distinct voxels updated as free
  std::size_t hit_voxels = 0;     // distinct voxels updated as occupied
  std::size_t nodes_deleted = 0;  // octree nodes dropped by the rolling window
};

// A probabilistic 3D voxel memory of obstacles around the chair (an OctoMap octree). Every frame
// casts a ray from the camera to each point: the voxels the ray crosses become more likely free,
// the voxel an obstacle point falls in more likely occupied. So free space clears old obstacles
// in 3D (a person who walked away is gone after a few frames) while overhangs stay: rays that
// pass under a table top never cross its voxels. Only voxels with centres in the z band and in a
// square window around the chair are kept, so work and memory stay bounded as the chair drives.
//
// Speed (the paper skipped this as "the most computationally intensive"): insertion is
// discretised: endpoints are merged per voxel, each voxel is updated at most once per frame
// (a scratch grid over the window dedupes them without hashing), hits win over pass-throughs in
// the same frame, and voxels already clamped free cost one lookup.
//
// Not cleared from missing returns: a pixel with no depth (0) is not a ray to free space, since a
// Kinect reports nothing for surfaces nearer than its minimum range and for black or glossy ones,
// exactly those that must not be cleared. Only points that returned clear space.
//
// Pure data structure: no threads, no I/O. Not thread-safe; the runtime calls it once per frame.
class ObstacleMemory {
 public:
  // Options must be valid (Validate()); invalid ones abort in debug builds.
  explicit ObstacleMemory(const ObstacleMemoryOptions& options = {});
  ~ObstacleMemory();
  ObstacleMemory(ObstacleMemory&&) noexcept;
  ObstacleMemory& operator=(ObstacleMemory&&) noexcept;
  ObstacleMemory(const ObstacleMemory&) = delete;
  ObstacleMemory& operator=(const ObstacleMemory&) = delete;

  // Inserts one frame. All coordinates are in the memory's frame (odom or map), metres.
  // `hits` are obstacle points: the ray up to their voxel is free, their voxel occupied.
  // `pass_through` are points that returned clear space (floor, drop-offs, things above the
  // chair): the ray up to, not including, their voxel is free. Points further than max_range are
  // cut there and only clear. Hits outside the z band or window only clear along their ray.
  // `chair_xy` centres the rolling window; nodes that leave it are deleted first.
  InsertStats Insert(const std::vector<Eigen::Vector3f>& hits,
                     const std::vector<Eigen::Vector3f>& pass_through,
                     const Eigen::Vector3f& sensor_origin, const Eigen::Vector2f& chair_xy);

  // Inserts a perception frame's labelled cloud (base frame): obstacles are hits, every other
  // label passes through. `odom_T_base` places the chair; the sensor origin is in base.
  InsertStats Insert(const LabeledCloud& cloud_base, const Eigen::Isometry3f& odom_T_base,
                     const Eigen::Vector3f& sensor_origin_base);

  // Cells of the window whose column holds an occupied voxel with its centre in [z_lo, z_hi] (m),
  // for the costmap's voxel layer (isolated voxels left out, see drop_isolated_voxels). Cell
  // size = resolution.
  Cells2D OccupiedCells2D(float z_lo, float z_hi) const;

  // Frees every occupied voxel of the window and band whose column centre lies within `radius`
  // (m) of `centre` (memory frame, m): where a tracked person stood and has since left. A person
  // walking out of view leaves voxels no later ray crosses (beside or behind the chair), and
  // those would stay lethal for good. They are left as if never seen: one hit re-occupies them.
  // Returns the number of voxels freed.
  std::size_t ForgetColumns(const Eigen::Vector2f& centre, float radius);

  Occupancy At(const Eigen::Vector3f& point) const;
  bool IsOccupied(const Eigen::Vector3f& point) const { return At(point) == Occupancy::kOccupied; }

  std::size_t NodeCount() const;          // octree nodes (inner and leaf)
  std::size_t MemoryBytes() const;        // octree memory, bytes (OctoMap's estimate)
  Eigen::Vector2f window_centre() const;  // the chair position of the last Insert, m
  const ObstacleMemoryOptions& options() const;
  void Clear();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace autochair::nav::perception
