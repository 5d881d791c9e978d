#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "nav/costmap/costmap_options.h"
#include "nav/costmap/layer.h"

namespace autochair::nav::costmap {

// A zone the caregiver drew on the map.
struct Zone {
  enum class Kind { kKeepOut, kSlow };
  Kind kind = Kind::kKeepOut;
  std::vector<Eigen::Vector2d> polygon;  // map frame, m; a simple polygon, either winding
  double speed_limit = 0.0;              // slow zones: the cap inside, m/s
  std::string name;                      // for messages
};

// True when the point lies inside the polygon (even-odd rule; points on an edge may go either
// way).
bool PolygonContains(const std::vector<Eigen::Vector2d>& polygon, const Eigen::Vector2d& p);

// Keep-out zones are lethal over every cell whose centre is inside or that an edge crosses (so a
// thin zone is never lost between cell centres); slow zones cost more the slower they are,
// ZoneLayerOptions::max_slow_cost · (1 − limit / reference_speed), over cells whose centre is
// inside. Keep-out overrides anything; slow costs combine by maximum and leave unknown cells
// unknown.
class ZoneLayer : public Layer {
 public:
  explicit ZoneLayer(const ZoneLayerOptions& options = {}) : options_(options) {}

  void SetZones(std::vector<Zone> zones);
  const std::vector<Zone>& zones() const { return zones_; }

  // The speed cap at a map-frame point: the lowest over the zones containing it (0 in a
  // keep-out zone), or nullopt outside every zone. m/s.
  std::optional<double> SpeedLimitAt(const Eigen::Vector2d& p) const;
  // The cost a slow zone with this cap gives its cells.
  Cost SlowZoneCost(double speed_limit) const;

  std::string_view name() const override { return "zones"; }
  void UpdateBounds(const Pose2& map_T_base, Bounds& bounds) override;
  void UpdateCosts(Costmap& master, const CellWindow& window) override;

 private:
  ZoneLayerOptions options_;
  std::vector<Zone> zones_;
  Bounds changed_;  // boxes of the zones set since the last update, old and new
};

}  // namespace autochair::nav::costmap
