#pragma once

#include "nav/costmap/footprint.h"
#include "nav/costmap/inflation.h"
#include "nav/costmap/layer.h"

namespace autochair::nav::costmap {

// Inflates the master's lethal cells (from every layer before it) into the cost gradient of
// inflation.h. It must be the last layer: it grows the bounds by the inflation radius, so that
// a changed obstacle re-costs all the cells it reaches, and reads lethal cells one radius
// beyond the window (unchanged there, by construction of the bounds).
class InflationLayer : public Layer {
 public:
  InflationLayer(const InflationOptions& options, const Footprint& footprint)
      : options_(options), footprint_(footprint), profile_(options, footprint, 0.05) {}

  // The profile at the master's resolution (valid once the master has a geometry).
  const InflationProfile& profile() const { return profile_; }

  std::string_view name() const override { return "inflation"; }
  void MatchMaster(const Costmap& master) override;
  void UpdateBounds(const Pose2& map_T_base, Bounds& bounds) override;
  void UpdateCosts(Costmap& master, const CellWindow& window) override;

 private:
  InflationOptions options_;
  Footprint footprint_;
  InflationProfile profile_;
  InflationScratch scratch_;
};

}  // namespace autochair::nav::costmap
