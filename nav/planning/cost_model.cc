#include "nav/planning/cost_model.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace autochair::nav::planning {

using costmap::Cost;

namespace {

constexpr double kClassAngle = 2 * std::numbers::pi / CostModel::kHeadingClasses;  // rad

}  // namespace

CostModel::CostModel(const GlobalPlannerOptions& options, const costmap::Footprint& footprint,
                     const costmap::InflationProfile& profile)
    : footprint_(footprint),
      check_from_cost_(profile.circumscribed_within_inflation() ? profile.circumscribed_cost()
                                                                : Cost{0}) {
  for (int c = 0; c <= costmap::kMaxGradedCost; ++c) {
    multiplier_[c] = static_cast<float>(1.0 + options.cost_weight * c / costmap::kMaxGradedCost);
  }
  multiplier_[costmap::kInscribedCost] = kBlocked;
  multiplier_[costmap::kLethalCost] = kBlocked;
  multiplier_[costmap::kNoInformation] =
      options.allow_unknown ? static_cast<float>(1.0 + options.cost_weight * options.unknown_cost /
                                                           costmap::kMaxGradedCost)
                            : kBlocked;
  distinct_classes_ =
      std::abs(footprint.front + footprint.back) < 1e-9 ? kHeadingClasses / 2 : kHeadingClasses;

  // A cell of cost c has no lethal cell centre within sqrt(d2) cells for any d2 whose inflated
  // cost exceeds c; the largest such d2 bounds the distance from below.
  const double res = profile.resolution();
  const int reach = profile.radius_cells() + 2;
  for (int c = 0; c <= costmap::kMaxGradedCost; ++c) {
    std::int64_t beyond = -1;  // largest d2 whose cost exceeds c
    for (std::int64_t d2 = 0; d2 <= static_cast<std::int64_t>(reach) * reach; ++d2) {
      if (profile.CostAtSquaredCells(d2) > c) beyond = d2;
    }
    // The true squared distance is an integer above `beyond`.
    lethal_free_d2_[c] = beyond;
    clear_radius_[c] =
        std::sqrt(static_cast<double>(beyond + 1)) * res - res * std::numbers::sqrt2 / 2;
  }
  // Inscribed, lethal and unknown cells prove nothing.
  for (int c = costmap::kInscribedCost; c <= costmap::kNoInformation; ++c) {
    clear_radius_[c] = -1;
    lethal_free_d2_[c] = -1;
  }

  // Stencils: cell offsets whose centres lie in the rectangle grown by FootprintCost's half-cell
  // rim (plus a hair, so that rounding can only add cells), at each class's heading.
  const double rim = res / 2 * (1 + 1e-6);
  stencil_reach_ = static_cast<int>(std::ceil((footprint.CircumscribedRadius() + rim) / res)) + 1;
  stencils_.resize(distinct_classes_);
  for (int k = 0; k < distinct_classes_; ++k) {
    const double cs = std::cos(k * kClassAngle), sn = std::sin(k * kClassAngle);
    for (int dy = -stencil_reach_; dy <= stencil_reach_; ++dy) {
      for (int dx = -stencil_reach_; dx <= stencil_reach_; ++dx) {
        const Eigen::Vector2d base(cs * dx * res + sn * dy * res, -sn * dx * res + cs * dy * res);
        if (footprint.Contains(base, rim)) {
          stencils_[k].push_back({dx, dy, std::int64_t{dx} * dx + std::int64_t{dy} * dy, 0});
        }
      }
    }
    std::sort(stencils_[k].begin(), stencils_[k].end(),
              [](const StencilCell& a, const StencilCell& b) { return a.d2 < b.d2; });
  }
  stencil_start_.resize(distinct_classes_);
  for (int k = 0; k < distinct_classes_; ++k) {
    for (int c = 0; c < 256; ++c) {
      const auto first =
          std::find_if(stencils_[k].begin(), stencils_[k].end(),
                       [&](const StencilCell& s) { return s.d2 > lethal_free_d2_[c]; });
      stencil_start_[k][c] = static_cast<std::uint16_t>(first - stencils_[k].begin());
    }
  }

  // Tiles: the fewest that a cell below inscribed proves clear, each tile grown by FootprintCost's
  // half-cell rim; the grown tiles together cover exactly the grown rectangle.
  const double pad = res / 2;
  const double length = footprint.front - footprint.back, width = 2 * footprint.half_width;
  int nx = 8, ny = 4;
  for (int count = 1; count <= 32 && nx * ny == 32; ++count) {
    for (int y = 1; y <= 4; ++y) {
      if (count % y || count / y > 8) continue;
      const int x = count / y;
      if (std::hypot(length / x / 2 + pad, width / y / 2 + pad) <
          clear_radius_[costmap::kMaxGradedCost]) {
        nx = x, ny = y;
        break;
      }
    }
  }
  tile_ = {length / nx / 2, -length / nx / 2, width / ny / 2};
  tile_reach_ = std::hypot(tile_.front + pad, tile_.half_width + pad);
  for (int ix = 0; ix < nx; ++ix) {
    for (int iy = 0; iy < ny; ++iy) {
      tile_centres_.emplace_back(footprint.back + (ix + 0.5) * length / nx,
                                 -footprint.half_width + (iy + 0.5) * width / ny);
    }
  }
}

void CostModel::Reset(const costmap::Costmap& map) {
  if (heading_cache_.size() != map.costs().size()) {
    heading_cache_.assign(map.costs().size(), 0);
  } else {
    for (std::uint32_t i : cached_cells_) heading_cache_[i] = 0;
  }
  cached_cells_.clear();
  map_ = &map;
  if (stencil_width_ != map.width()) {
    stencil_width_ = map.width();
    for (auto& stencil : stencils_) {
      for (StencilCell& s : stencil) s.offset = std::ptrdiff_t{s.dy} * map.width() + s.dx;
    }
  }
}

bool CostModel::CellPoseClear(std::size_t index, int cls) const {
  const Cost c = map_->costs()[index];
  if (c < check_from_cost_) return true;
  const int w = map_->width(), x = static_cast<int>(index % w), y = static_cast<int>(index / w);
  const int r = stencil_reach_;
  if (x < r || y < r || x + r >= w || y + r >= map_->height()) {
    const Eigen::Vector2d centre = map_->CellCenter({x, y});
    return FootprintClear(Pose2(centre.x(), centre.y(), cls * kClassAngle), c);
  }
  const Cost* at = map_->costs().data() + index;
  const std::vector<StencilCell>& stencil = stencils_[cls];
  for (std::size_t k = stencil_start_[cls][c]; k < stencil.size(); ++k) {
    if (at[stencil[k].offset] == costmap::kLethalCost) return false;
  }
  return true;
}

bool CostModel::FootprintClear(const Pose2& pose, Cost c) const {
  if (c < check_from_cost_) return true;
  const double cs = std::cos(pose.yaw()), sn = std::sin(pose.yaw());
  for (const Eigen::Vector2d& t : tile_centres_) {
    const Eigen::Vector2d p(pose.x() + cs * t.x() - sn * t.y(), pose.y() + sn * t.x() + cs * t.y());
    const CellIndex cell = map_->WorldToCellUnchecked(p);
    if (map_->Contains(cell) && clear_radius_[map_->at(cell)] > tile_reach_) continue;
    // Unknown cells under the rectangle do not count: only the centre is held to allow_unknown.
    if (costmap::FootprintInCollision(*map_, Pose2(p.x(), p.y(), pose.yaw()), tile_, false)) {
      return false;
    }
  }
  return true;
}

bool CostModel::HeadingClassFree(std::size_t index, int cls) {
  const int key = cls % distinct_classes_;
  std::uint32_t& entry = heading_cache_[index];
  const std::uint32_t checked = 1u << (2 * key), free = 2u << (2 * key);
  if (!(entry & checked)) {
    if (entry == 0) cached_cells_.push_back(static_cast<std::uint32_t>(index));
    entry |= checked | (CellPoseClear(index, key) ? free : 0u);
  }
  return entry & free;
}

int CostModel::EntryHeading(std::size_t index, int move) {
  const int base = 2 * move;  // the move's heading in 22.5° classes
  if (map_->costs()[index] < check_from_cost_) return base;
  for (int cls :
       {base, (base + 1) % kHeadingClasses, (base + kHeadingClasses - 1) % kHeadingClasses}) {
    if (HeadingClassFree(index, cls)) return cls;
  }
  return -1;
}

std::optional<Cost> CostModel::CentreCost(const Eigen::Vector2d& p) const {
  const double fx = (p.x() - map_->origin().x()) / map_->resolution();
  const double fy = (p.y() - map_->origin().y()) / map_->resolution();
  if (!std::isfinite(fx) || !std::isfinite(fy)) return std::nullopt;
  constexpr double kEdge = 1e-6;  // cells: this close to an edge counts as on it
  const int x = static_cast<int>(std::floor(fx)), y = static_cast<int>(std::floor(fy));
  const int x0 = fx - x < kEdge ? x - 1 : x, y0 = fy - y < kEdge ? y - 1 : y;
  std::optional<Cost> best;
  for (int cy = y0; cy <= y; ++cy) {
    for (int cx = x0; cx <= x; ++cx) {
      if (!map_->Contains({cx, cy})) continue;
      const Cost c = map_->at({cx, cy});
      if (multiplier_[c] != kBlocked && (!best || c > *best)) best = c;
    }
  }
  return best;
}

bool CostModel::PoseFree(const Pose2& pose) const {
  const auto c = CentreCost(pose.translation());
  return c && FootprintClear(pose, *c);
}

std::optional<double> CostModel::SegmentCost(const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                                             bool check_footprint) const {
  const Eigen::Vector2d d = b - a;
  const double length = d.norm();
  if (length == 0.0) return 0.0;
  // Every cell the segment passes through, with the length inside it (Amanatides & Woo); where
  // it crosses a cell corner exactly, both cells beside the corner must be traversable too.
  const double res = map_->resolution();
  CellIndex c = map_->WorldToCellUnchecked(a);
  const int sx = d.x() > 0 ? 1 : -1, sy = d.y() > 0 ? 1 : -1;
  const Eigen::Vector2d corner =
      map_->origin() + res * Eigen::Vector2d(c.x + (sx > 0), c.y + (sy > 0));
  const double inf = std::numeric_limits<double>::infinity();
  double tx = d.x() != 0 ? (corner.x() - a.x()) / d.x() : inf;
  double ty = d.y() != 0 ? (corner.y() - a.y()) / d.y() : inf;
  const double dtx = d.x() != 0 ? res / std::abs(d.x()) : inf;
  const double dty = d.y() != 0 ? res / std::abs(d.y()) : inf;
  auto multiplier = [&](CellIndex cell) {
    return map_->Contains(cell) ? multiplier_[map_->at(cell)] : kBlocked;
  };
  double cost = 0.0, t = 0.0;
  while (true) {
    const float m = multiplier(c);
    if (m == kBlocked) return std::nullopt;
    const double next = std::min({tx, ty, 1.0});
    cost += (next - t) * length * m;
    if (next >= 1.0) break;
    t = next;
    if (tx == ty) {
      if (multiplier({c.x + sx, c.y}) == kBlocked || multiplier({c.x, c.y + sy}) == kBlocked) {
        return std::nullopt;
      }
      c.x += sx, c.y += sy, tx += dtx, ty += dty;
    } else if (tx < ty) {
      c.x += sx, tx += dtx;
    } else {
      c.y += sy, ty += dty;
    }
  }
  if (check_footprint) {
    // The rectangle every quarter cell, and at a: the chair turns in place onto the segment.
    const int n = static_cast<int>(std::ceil(length / (res / 4)));
    const double yaw = std::atan2(d.y(), d.x());
    for (int k = 0; k <= n; ++k) {
      const Eigen::Vector2d p = a + d * (static_cast<double>(k) / n);
      if (!PoseFree(Pose2(p.x(), p.y(), yaw))) return std::nullopt;
    }
  }
  return cost;
}

}  // namespace autochair::nav::planning
