#pragma once

#include "nav/core/options.h"
#include "nav/costmap/inflation.h"

namespace autochair::nav::costmap {

// The static layer: the active map version.
struct StaticLayerOptions {
  int occupied_threshold = 65;  // occupancy at or above this is lethal, percent (map_server)

  template <class V>
  void VisitFields(V& v) {
    v.Field("occupied_threshold", occupied_threshold,
            "map occupancy at or above this is an obstacle, percent", Range{1, 100});
  }
};

// The obstacle layer: perception's 2D obstacles (marking) and scan (ray-traced clearing).
struct ObstacleLayerOptions {
  double obstacle_max_range = 4.5;  // obstacles farther from the sensor are not marked, m
  double raytrace_max_range = 5.0;  // rays clear no farther than this, m
  bool mark_scan_hits = false;      // finite scan ranges mark their end cell too (the points do)
  double max_age_s = 0.5;           // older data makes the layer stale, s (0: never stale)
  // A mark no observation has renewed for this long is forgotten, s (0: kept until a ray
  // clears it). People leave no trail of old marks behind them; what the chair passes out of
  // the camera's view stays in the voxel layer's 3D memory.
  double mark_persistence_s = 2.5;
  // A cell becomes an obstacle when this many frames, each within confirm_window_s of the
  // last, saw something in it: mixed depths at a door jamb's edge wander from frame to frame
  // and never confirm, real things stay put (a person moves a cell or two per frame). 1 marks
  // at the first sight.
  int confirm_observations = 2;
  double confirm_window_s = 0.5;

  template <class V>
  void VisitFields(V& v) {
    v.Field("obstacle_max_range", obstacle_max_range, "farthest obstacle marked, m",
            Range{0.1, 20});
    v.Field("confirm_observations", confirm_observations,
            "frames that must see a cell before it is an obstacle", Range{1, 5});
    v.Field("confirm_window_s", confirm_window_s, "longest gap between confirming frames, s",
            Range{0.05, 5});
    v.Field("mark_persistence_s", mark_persistence_s,
            "marks not renewed for this long are forgotten, s (0 = kept until cleared)",
            Range{0, 600});
    v.Field("raytrace_max_range", raytrace_max_range, "farthest free space cleared, m",
            Range{0.1, 20});
    v.Field("mark_scan_hits", mark_scan_hits, "finite scan ranges mark an obstacle");
    v.Field("max_age_s", max_age_s, "older sensor data makes the layer stale, s (0 = never)",
            Range{0, 10});
  }
};

// The voxel layer: cells projected from perception's 3D obstacle memory.
struct VoxelLayerOptions {
  double max_age_s = 1.0;  // older data makes the layer stale, s (0: never stale)

  template <class V>
  void VisitFields(V& v) {
    v.Field("max_age_s", max_age_s, "older obstacle memory makes the layer stale, s (0 = never)",
            Range{0, 10});
  }
};

// The zone layer: the caregiver's keep-out and slow zones.
struct ZoneLayerOptions {
  double reference_speed = 1.6;  // a slow zone capping at this speed costs nothing, m/s
  int max_slow_cost = 100;       // cost of a slow zone capping at 0 m/s (1..252)

  template <class V>
  void VisitFields(V& v) {
    v.Field("reference_speed", reference_speed, "speed at which a slow zone costs nothing, m/s",
            Range{0.1, 5});
    v.Field("max_slow_cost", max_slow_cost, "cost of the slowest slow zone", Range{1, 252});
  }
};

// Which layers a costmap has (static, obstacle, voxel, zones; inflation always comes last).
struct GlobalCostmapOptions {
  bool use_obstacle_layer = true;  // the planner routes round what the camera sees in the way
  bool use_voxel_layer = true;     // and round what the 3D memory holds out of view
  bool use_zone_layer = true;

  template <class V>
  void VisitFields(V& v) {
    v.Field("use_obstacle_layer", use_obstacle_layer, "mark perception's obstacles");
    v.Field("use_voxel_layer", use_voxel_layer, "mark the 3D obstacle memory");
    v.Field("use_zone_layer", use_zone_layer, "draw keep-out and slow zones");
  }
};

struct LocalCostmapOptions {
  double width = 4.0;            // rolling window around the chair, m (the paper's 4 m x 4 m)
  double height = 4.0;           // m
  double resolution = 0.05;      // m per cell
  bool use_static_layer = true;  // the camera sees 70°: the map covers the sides and back
  bool use_obstacle_layer = true;
  bool use_voxel_layer = true;
  bool use_zone_layer = true;

  template <class V>
  void VisitFields(V& v) {
    v.Field("width", width, "rolling window width, m", Range{1, 50});
    v.Field("height", height, "rolling window height, m", Range{1, 50});
    v.Field("resolution", resolution, "cell size, m", Range{0.01, 0.5});
    v.Field("use_static_layer", use_static_layer, "include the map's walls");
    v.Field("use_obstacle_layer", use_obstacle_layer, "mark and clear perception's obstacles");
    v.Field("use_voxel_layer", use_voxel_layer, "mark the 3D obstacle memory");
    v.Field("use_zone_layer", use_zone_layer, "draw keep-out and slow zones");
  }
};

// All costmap settings: one section per layer, one per costmap.
struct CostmapOptions {
  StaticLayerOptions static_layer;
  ObstacleLayerOptions obstacle_layer;
  VoxelLayerOptions voxel_layer;
  ZoneLayerOptions zone_layer;
  InflationOptions inflation;
  GlobalCostmapOptions global;
  LocalCostmapOptions local;

  template <class V>
  void VisitFields(V& v) {
    v.Section("static_layer", static_layer, "the active map");
    v.Section("obstacle_layer", obstacle_layer, "perception's 2D obstacles and scan");
    v.Section("voxel_layer", voxel_layer, "the 3D obstacle memory");
    v.Section("zone_layer", zone_layer, "keep-out and slow zones");
    v.Section("inflation", inflation, "cost gradient around obstacles");
    v.Section("global", global, "the global costmap over the whole map");
    v.Section("local", local, "the rolling local costmap around the chair");
  }
  Status Validate() const;
};

}  // namespace autochair::nav::costmap
