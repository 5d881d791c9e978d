#pragma once

#include "nav/costmap/costmap_options.h"
#include "nav/executive/navigator.h"
#include "nav/executive/safety_gate.h"
#include "nav/perception/obstacle_tracker.h"
#include "nav/planning/global_planner_options.h"
#include "nav/planning/lane_keeping.h"
#include "nav/planning/local_controller.h"
#include "nav/planning/narrow_passage.h"
#include "server/runtime/localization_options.h"
#include "server/runtime/stages/door_mission.h"

namespace autochair::server {

// The navigation stack's settings: one section per module.
struct NavOptions {
  nav::costmap::CostmapOptions costmap;
  // Bounded by expansions rather than wall time, so lockstep runs repeat exactly; at 1 Hz
  // replanning 400k expansions (a few hundred ms at worst) is affordable.
  nav::planning::GlobalPlannerOptions planner = [] {
    nav::planning::GlobalPlannerOptions o;
    o.timeout_ms = 0;
    o.max_expansions = 400000;
    return o;
  }();
  nav::planning::LaneOptions lane;
  nav::perception::TrackerOptions tracker;
  nav::planning::PassageOptions passage;
  DoorMissionOptions door;
  nav::planning::LocalControllerOptions controller;
  nav::executive::NavigatorOptions navigator;
  nav::executive::SafetyGateOptions safety;  // limits only: the gate itself is always on
  LocalizationOptions localization;
  // The world whose ground-truth map the stack navigates on (bundled name or file); empty: the
  // simulated world's own. Another world makes the map out of date on purpose (moved furniture).
  std::string map_world;
  // Navigate on a map at all: false runs the stack without one, as the paper's door traversal
  // does (goals by pose, costmaps from what the camera sees).
  bool use_map = true;

  template <class V>
  void VisitFields(V& v) {
    v.Field("map_world", map_world,
            "world whose ground-truth map the stack navigates on (empty = the simulated one)");
    v.Field("use_map", use_map, "navigate on a map (false: no map, door traversal only)");
    v.Section("costmap", costmap, "global and local costmaps and their layers");
    v.Section("planner", planner, "the global planner");
    v.Section("lane", lane, "keeping to one side of wide corridors");
    v.Section("tracker", tracker, "following people and other moving obstacles");
    v.Section("door", door, "\"go through the door ahead\": detection and traversal");
    v.Section("passage", passage, "straight, centred runs through doorways and other narrow gaps");
    v.Section("controller", controller, "the local controller");
    v.Section("navigator", navigator, "missions, waiting and recoveries");
    v.Section("safety", safety, "the safety gate's limits (the gate cannot be turned off)");
    v.Section("localization", localization, "where the map pose comes from");
  }
};

}  // namespace autochair::server
