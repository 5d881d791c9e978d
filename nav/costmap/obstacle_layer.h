#pragma once

#include <deque>
#include <optional>
#include <unordered_map>
#include <vector>

#include "nav/costmap/costmap_options.h"
#include "nav/costmap/layer.h"
#include "nav/costmap/sensor_data.h"

namespace autochair::nav::costmap {

// Perception's 2D obstacles, kept in a grid of its own: each observation first clears the
// cells its scan sees through (2D Bresenham ray tracing up to raytrace_max_range), then marks
// its obstacle points (up to obstacle_max_range). A mark is forgotten when a ray clears it, when
// the rolling window drops it, or when the camera looks at it and no longer sees it for
// mark_persistence_s; what the camera cannot see now (behind or beside the chair, or hidden
// behind something nearer) stays marked, so the chair backing up or turning on the spot still
// knows the door jamb it passed. Cells it has never seen stay unknown and leave the master alone;
// seen cells combine with the master by maximum (cleared cells make unknown master cells free).
class ObstacleLayer : public SensorGridLayer {
 public:
  explicit ObstacleLayer(const ObstacleLayerOptions& options = {})
      : SensorGridLayer(options.max_age_s), options_(options) {}

  // Queued; applied at the next UpdateBounds, in order.
  void AddObservation(ObstacleObservation observation);

  std::string_view name() const override { return "obstacle"; }
  void UpdateBounds(const Pose2& map_T_base, Bounds& bounds) override;

 private:
  void Apply(const ObstacleObservation& observation, Bounds& bounds);
  // Clears the cells from `from` to `to`, the last one only when `include_end`.
  void ClearRay(const Eigen::Vector2d& from, const Eigen::Vector2d& to, bool include_end);
  void Mark(const Eigen::Vector2d& p, Time stamp);
  // Frees the marked cells whose centres lie in the disc.
  void ClearDisc(const FreeDisc& d, Bounds& bounds);
  // A cell's key in newest_mark_, from its centre.
  std::int64_t MarkKey(const Eigen::Vector2d& centre) const;
  // Forgets the marks in view that no observation renewed for the persistence.
  void Forget(Time now, Bounds& bounds);
  // True when the last observation looked at `p` (its bin returned a range reaching p), so a
  // mark there that it did not renew is gone.
  bool InView(const Eigen::Vector2d& p) const;

  ObstacleLayerOptions options_;
  std::vector<ObstacleObservation> pending_;
  // Where the last applied observation looked from, and its rays.
  Eigen::Vector2d view_origin_ = Eigen::Vector2d::Zero();
  ClearingScan view_;
  // Marks in the order they were made, and each marked cell's newest mark, by map cell (a key
  // independent of the rolling grid's origin).
  struct MarkRecord {
    Time stamp;
    std::int64_t key;
    Eigen::Vector2d point;
  };
  std::deque<MarkRecord> marks_;
  struct CellSightings {
    Time newest{};
    int frames = 0;  // consecutive frames (within the confirm window) that saw it
  };
  std::unordered_map<std::int64_t, CellSightings> newest_mark_;
};

}  // namespace autochair::nav::costmap
