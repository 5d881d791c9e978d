#pragma once

#include <string>
#include <vector>

#include "hw/sim/world.h"
#include "nav/core/chair_model.h"
#include "nav/core/pose2.h"
#include "server/config/config.h"

namespace autochair::bench {

// One door trial of the world format: start the chair at `start` with no map and ask it to go
// through `door`.
struct DoorTrial {
  std::string door;
  int door_index = 0;  // into world.doors
  nav::Pose2 start;
  int side = 1;  // +1: starts on the door normal's side ("+"), -1 on the other
};

// The world's door_trials, or where it has none the spec's generated starts: `per_side` (at
// most 5) on each side of each door at 1.0, 1.5, 2.0, 2.5, 3.0 m along ±n with lateral offsets
// 0, +0.4, −0.4, +0.7, −0.7 m, facing the door centre turned by 0, +20°, −20°, +30°, −30°.
// Starts whose footprint touches anything are left out and counted in *skipped.
std::vector<DoorTrial> DoorTrials(const hw::sim::World& world, const nav::ChairModel& chair,
                                  int per_side, int* skipped);

// What happened in one trial, judged by the simulator's truth.
struct DoorTrialResult {
  bool traversed = false;  // fully across, at rest >= 1.0 m beyond, no contact, within 90 s
  bool detected = false;   // the mission's door matches the true opening (centre within 0.3 m)
  bool contact = false;
  double perceived_width_m = 0.0;
  double first_distance_m = 0.0;      // chair to opening at the first sighting, m
  double min_side_clearance_m = 0.0;  // footprint to the door edges while passing, m
  double time_s = 0.0;
  std::vector<double> detect_ms;
  std::string outcome;  // the mission's phase and failure, for the record
  // The navigator's events with the true pose when each came (x y yaw, m, rad), for --trace.
  std::vector<std::string> log;
};

// Runs one trial in lockstep: `config` is used as given except for the world, the start, the
// seed and no map.
DoorTrialResult RunDoorTrial(const server::Config& config, const std::string& world_name,
                             const hw::sim::World& world, const DoorTrial& trial, int seed);

}  // namespace autochair::bench
