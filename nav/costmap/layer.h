#pragma once

#include <optional>
#include <string_view>

#include "nav/core/pose2.h"
#include "nav/core/time.h"
#include "nav/costmap/bounds.h"
#include "nav/costmap/costmap.h"

namespace autochair::nav::costmap {

// One source of costs in a LayeredCostmap, updated in two phases as in Nav2's layer.hpp:
// first every layer grows the bounds of what changed, then every layer writes its costs into
// the master grid inside the union of those bounds. Layers run in the order they were added;
// inflation goes last.
class Layer {
 public:
  virtual ~Layer() = default;

  virtual std::string_view name() const = 0;

  // The master grid was created, resized or moved (whole cells). Layers holding a grid of their
  // own follow it, keeping the cells that stay inside.
  virtual void MatchMaster(const Costmap& master) { (void)master; }

  // Phase 1: takes in new data and grows `bounds` (map frame, m) over every cell whose cost this
  // layer may have changed since the last update. `map_T_base` is the chair's pose.
  virtual void UpdateBounds(const Pose2& map_T_base, Bounds& bounds) = 0;

  // Phase 2: writes this layer's costs into `window` of the master. The window has been reset
  // to the master's default cost and already holds the costs of the layers before this one.
  virtual void UpdateCosts(Costmap& master, const CellWindow& window) = 0;

  // False when the layer's data is too old to drive on (stale data is a fault).
  virtual bool IsCurrent(Time now) const {
    (void)now;
    return true;
  }
};

// A layer holding a grid of the master's geometry fed by a timed sensor: it follows the master
// (keeping cells on whole-cell moves), combines its known cells by maximum (Nav2's
// updateWithMax) and is current while its newest data is at most `max_age_s` old.
class SensorGridLayer : public Layer {
 public:
  explicit SensorGridLayer(double max_age_s) : max_age_s_(max_age_s) {}

  // The stamp of the newest data received.
  std::optional<Time> last_stamp() const { return last_stamp_; }
  // The layer's own grid: kLethalCost marked, kFreeCost seen free, kNoInformation otherwise.
  const Costmap& grid() const { return grid_; }

  void MatchMaster(const Costmap& master) override;
  void UpdateCosts(Costmap& master, const CellWindow& window) override;
  bool IsCurrent(Time now) const override;

 protected:
  void NoteStamp(Time stamp);
  Costmap grid_;

 private:
  double max_age_s_;
  std::optional<Time> last_stamp_;
};

// Combines a layer's cell into the master: unknown layer cells leave it alone, otherwise the
// higher cost wins and known beats unknown.
inline Cost CombineMax(Cost master, Cost layer) {
  if (layer == kNoInformation) return master;
  if (master == kNoInformation || layer > master) return layer;
  return master;
}

// Re-grids `grid` onto `target`'s geometry. When only the origin moved by whole cells at the
// same resolution, cells inside both keep their cost; all others are `fill`.
void ReframeKeeping(Costmap& grid, const Costmap& target, Cost fill);

// True when `stamp` is no older than `max_age_s` at `now` (max_age_s ≤ 0: never stale), and
// there is a stamp at all.
bool IsFresh(std::optional<Time> stamp, Time now, double max_age_s);

}  // namespace autochair::nav::costmap
