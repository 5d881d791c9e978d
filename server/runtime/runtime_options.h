#pragma once

#include <algorithm>
#include <cmath>
#include <string>

#include "nav/core/options.h"
#include "nav/core/status.h"

namespace autochair::server {

// How the runtime ticks the stack. Defaults are the paper's rates.
struct RuntimeOptions {
  double control_hz = 10.0;          // control loop rate (perception, controller, safety gate), Hz
  double map_update_hz = 1.0;        // map assembly and global replanning rate, Hz
  int command_queue_capacity = 256;  // commands waiting for the next tick; beyond it Post fails

  template <class V>
  void VisitFields(V& v) {
    v.Field("control_hz", control_hz, "control loop rate, Hz", nav::Range{1, 100});
    v.Field("map_update_hz", map_update_hz, "map update and replanning rate, Hz",
            nav::Range{0.1, 10});
    v.Field("command_queue_capacity", command_queue_capacity,
            "commands queued for the next tick before new ones are refused", nav::Range{8, 65536});
  }

  nav::Status Validate() const {
    if (map_update_hz > control_hz) {
      return nav::Status::Error("invalid_config",
                                "map_update_hz must not exceed control_hz (the map updates on "
                                "control ticks)");
    }
    return nav::Status::Ok();
  }

  // Control ticks between two map updates (rounded to the nearest whole tick, at least 1).
  int ticks_per_map_update() const {
    return std::max(1, static_cast<int>(std::lround(control_hz / map_update_hz)));
  }
};

}  // namespace autochair::server
