#pragma once

#include <string>

#include "nav/core/options.h"

namespace autochair::server {

struct LocalizationOptions {
  // Where the map pose comes from until SLAM provides it: "sim_truth" corrects the wheel
  // odometry from the simulator's ground truth at update_hz (as a localizer publishing
  // map_T_odom would); "odometry" trusts the wheel odometry from the start pose for ever.
  std::string source = "sim_truth";
  double update_hz = 10.0;  // corrections per second (sim_truth), Hz

  template <class V>
  void VisitFields(V& v) {
    v.OneOf("source", source, "map pose source until SLAM: sim_truth or odometry",
            {"sim_truth", "odometry"});
    v.Field("update_hz", update_hz, "localization corrections per second, Hz",
            nav::Range{0.1, 100});
  }
};

}  // namespace autochair::server
