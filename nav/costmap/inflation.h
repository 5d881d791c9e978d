#pragma once

#include <cstdint>
#include <limits>
#include <vector>

#include "nav/core/options.h"
#include "nav/core/pose2.h"
#include "nav/costmap/bounds.h"
#include "nav/costmap/costmap.h"
#include "nav/costmap/footprint.h"

namespace autochair::nav::costmap {

// Inflation spreads lethal cells into a cost gradient so that paths keep to the middle of
// corridors and doorways, as Nav2's inflation layer does:
//   distance 0 (the lethal cell)           → kLethalCost (254)
//   0 < d ≤ inscribed radius               → kInscribedCost (253): the chair collides whatever
//                                            its heading
//   inscribed < d ≤ inflation_radius       → 252 · … · 1, decaying as exp(-k (d - inscribed)),
//                                            rescaled so it is 252 at the inscribed radius and
//                                            exactly 1 at the inflation radius (no step to 0)
//   d > inflation_radius                   → 0
// d is the Euclidean distance between cell centres, m. Input cells keep their cost when it is
// higher (max combination). Unknown (255) cells stay unknown unless inflation gives them
// kInscribedCost or more (they would collide anyway); with `inflate_unknown` any non-zero
// inflated cost overwrites them.
struct InflationOptions {
  double inflation_radius = 0.8;     // the gradient reaches 1 here, m
  double cost_scaling_factor = 3.0;  // k in exp(-k (d - inscribed)), 1/m
  bool inflate_unknown = false;      // unknown cells take any non-zero inflated cost

  template <class V>
  void VisitFields(V& v) {
    v.Field("inflation_radius", inflation_radius, "cost reaches 1 at this distance, m",
            Range{0.0, 5.0});
    v.Field("cost_scaling_factor", cost_scaling_factor,
            "decay rate of the cost gradient, 1/m (0 = linear)", Range{0.0, 100.0});
    v.Field("inflate_unknown", inflate_unknown,
            "unknown cells take any non-zero inflated cost (otherwise only inscribed or more)");
  }
  Status Validate() const;
};

// The cost profile of one footprint at one resolution: the formula above and a lookup table by
// squared cell distance. Cheap to copy; build it once per configuration.
class InflationProfile {
 public:
  InflationProfile() : InflationProfile(InflationOptions{}, Footprint{}, 0.05) {}
  InflationProfile(const InflationOptions& options, const Footprint& footprint, double resolution);

  // The inflated cost at a distance d (m) from the nearest lethal cell centre.
  Cost CostAtDistance(double d) const;
  // The same for a squared distance in cells (exact for cell-centre distances).
  Cost CostAtSquaredCells(std::int64_t d2) const {
    return d2 < static_cast<std::int64_t>(lut_.size()) ? lut_[static_cast<std::size_t>(d2)]
                                                       : kFreeCost;
  }

  // Cells with a cost at or above this may put the rectangle on an obstacle for some heading:
  // a planner must check the full footprint there and may skip the check below it. It is the
  // cost at the circumscribed radius plus √2 cells (FootprintCost's half-cell rim and the pose
  // anywhere within its cell), or 1 when that lies beyond the inflation radius (then every
  // non-zero cell needs a check — and cost-0 cells too; see circumscribed_within_inflation()).
  Cost circumscribed_cost() const { return circumscribed_cost_; }
  // False when the inflation radius is too small for circumscribed_cost() to be meaningful:
  // cost-0 cells may then still be within the chair's reach of an obstacle.
  bool circumscribed_within_inflation() const { return circumscribed_within_inflation_; }
  // True when a pose in a cell of this cost needs the full footprint check.
  bool NeedsFootprintCheck(Cost c) const {
    return c >= circumscribed_cost_ || !circumscribed_within_inflation_;
  }

  double inscribed_radius() const { return inscribed_; }                 // m
  double circumscribed_radius() const { return circumscribed_; }         // m
  double inflation_radius() const { return options_.inflation_radius; }  // m
  double resolution() const { return resolution_; }                      // m per cell
  // Cells beyond this many of a lethal cell get no cost.
  int radius_cells() const { return radius_cells_; }
  const InflationOptions& options() const { return options_; }

 private:
  InflationOptions options_;
  double resolution_ = 0.05;
  double inscribed_ = 0.0;
  double circumscribed_ = 0.0;
  int radius_cells_ = 0;
  Cost circumscribed_cost_ = 1;
  bool circumscribed_within_inflation_ = true;
  std::vector<Cost> lut_;  // by squared distance in cells
};

// Exact Euclidean distances from every cell centre to the nearest lethal cell centre of a
// costmap (Felzenszwalb & Huttenlocher's linear-time transform), kept as squared cell counts.
class DistanceField : public GridGeometry {
 public:
  // Squared distance of cells with no lethal cell anywhere on the map.
  static constexpr std::int32_t kFar = INT32_MAX;

  DistanceField() = default;

  // Squared distance in cells (kFar without any lethal cell).
  std::int32_t SquaredCells(CellIndex c) const { return d2_[Index(c)]; }
  // Distance to the nearest lethal cell centre, m (+inf without any lethal cell).
  double Distance(CellIndex c) const;
  // Distance at the cell holding a map-frame point; `outside` off the map.
  double DistanceAt(const Eigen::Vector2d& p, double outside = 0.0) const;

  const std::vector<std::int32_t>& squared_cells() const { return d2_; }

 private:
  friend void ComputeDistanceField(const Costmap& map, DistanceField& out, double max_distance);
  std::vector<std::int32_t> d2_;
};

// Fills `out` (reusing its storage) with the distance field of the map's lethal cells, O(cells).
// With a finite `max_distance` (m) only distances up to it (rounded up to whole cells) are
// exact and farther cells read as kFar; that bounded form is several times faster for small
// bounds (it is what inflation uses).
void ComputeDistanceField(const Costmap& map, DistanceField& out,
                          double max_distance = std::numeric_limits<double>::infinity());
DistanceField ComputeDistanceField(const Costmap& map,
                                   double max_distance = std::numeric_limits<double>::infinity());

// The least distance from the footprint at `map_T_base` to a lethal cell, m: the minimum of the
// field over the cells FootprintCost covers (centres within the rectangle grown by half a
// cell), so 0 when a lethal cell is under the chair; it is within about half a cell (either way)
// of the rectangle's true clearance. Cells off the map count as `off_map` m.
double FootprintClearance(const DistanceField& field, const Pose2& map_T_base,
                          const Footprint& footprint, double off_map = 0.0);

// Inflates `in` into `out` (same geometry; `out` may alias `in`; its storage is reused).
void Inflate(const Costmap& in, const InflationProfile& profile, Costmap& out);
// As above, building the profile from the footprint and options (at `in`'s resolution).
void Inflate(const Costmap& in, const Footprint& footprint, const InflationOptions& options,
             Costmap& out);
Costmap Inflated(const Costmap& in, const Footprint& footprint,
                 const InflationOptions& options = {});

// Combines an inflated cost into a cell's current cost by the rule above.
inline Cost CombineInflated(Cost current, Cost inflated, bool inflate_unknown) {
  if (current == kNoInformation) {
    return (inflated >= kInscribedCost || (inflate_unknown && inflated > kFreeCost))
               ? inflated
               : kNoInformation;
  }
  return current > inflated ? current : inflated;
}

// Re-inflates only `window` of `map` in place, reading lethal cells from the window grown by the
// inflation radius (cells outside it must be unchanged since they were last inflated).
// `scratch` holds reusable buffers.
struct InflationScratch {
  std::vector<Cost> region;
  std::vector<std::uint16_t> column, padded, d2;
  DistanceField field;
};
void InflateWindow(Costmap& map, const CellWindow& window, const InflationProfile& profile,
                   InflationScratch& scratch);

}  // namespace autochair::nav::costmap
