#include "nav/costmap/layered_costmap.h"

#include <algorithm>
#include <cmath>

namespace autochair::nav::costmap {

void LayeredCostmap::Resize(const Eigen::Vector2d& origin, double resolution, int width,
                            int height) {
  master_ = Costmap(origin, resolution, width, height, default_cost_);
  for (const auto& layer : layers_) layer->MatchMaster(master_);
  full_update_ = true;
}

void LayeredCostmap::MoveOrigin(const Eigen::Vector2d& origin) {
  const Eigen::Vector2d cells =
      ((origin - master_.origin()) / master_.resolution()).array().round();
  if (cells.isZero()) return;
  Costmap moved(master_.origin() + cells * master_.resolution(), master_.resolution(),
                master_.width(), master_.height());
  ReframeKeeping(master_, moved, default_cost_);
  for (const auto& layer : layers_) layer->MatchMaster(master_);
  full_update_ = true;
}

CellWindow LayeredCostmap::UpdateMap(const Pose2& map_T_base) {
  Bounds bounds;
  if (full_update_) bounds = Bounds::Everything();
  for (const auto& layer : layers_) layer->UpdateBounds(map_T_base, bounds);
  full_update_ = false;
  const CellWindow window = ToCellWindow(master_, bounds);
  if (window.empty()) return window;
  for (int y = window.y0; y < window.y1; ++y) {
    const auto row = master_.costs().begin() + static_cast<std::ptrdiff_t>(master_.Index({0, y}));
    std::fill(row + window.x0, row + window.x1, default_cost_);
  }
  for (const auto& layer : layers_) layer->UpdateCosts(master_, window);
  return window;
}

bool LayeredCostmap::IsCurrent(Time now) const {
  return std::all_of(layers_.begin(), layers_.end(),
                     [now](const auto& layer) { return layer->IsCurrent(now); });
}

std::vector<std::string> LayeredCostmap::StaleLayers(Time now) const {
  std::vector<std::string> stale;
  for (const auto& layer : layers_) {
    if (!layer->IsCurrent(now)) stale.emplace_back(layer->name());
  }
  return stale;
}

}  // namespace autochair::nav::costmap
