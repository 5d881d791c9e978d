#include "nav/doors/door_edges.h"

#include <algorithm>
#include <cmath>

namespace autochair::nav::doors {

EdgeEstimate EstimateEnd(std::span<const float> t, int side, const DoorOptions& options) {
  if (t.empty()) return {};
  const int n = static_cast<int>(t.size());
  // outer(k): the k-th value counted from the edge, as a distance outward (side * t).
  auto outer = [&](int k) { return side > 0 ? t[n - 1 - k] : -t[k]; };
  const float extreme = outer(0);
  const float window = std::min(static_cast<float>(options.edge_window), extreme - outer(n - 1));
  int in_window = 0;
  while (in_window < n && outer(in_window) >= extreme - window) ++in_window;
  if (window < 1e-3f || options.edge_slab <= 0 || in_window < 2) {
    return {side * extreme, in_window};
  }
  const float density = static_cast<float>(in_window) / window;  // points per metre
  const int r =
      std::clamp(static_cast<int>(std::lround(density * options.edge_slab)), 1, in_window);
  float sum = 0.0f;
  for (int k = 0; k < r; ++k) sum += outer(k);
  const float edge = sum / static_cast<float>(r) + static_cast<float>(r) / (2.0f * density);
  return {side * edge, in_window};
}

EdgeEstimate EstimateSegmentEnd(const WallView& view, const WallSegment& segment, int side,
                                float pad, const DoorOptions& options) {
  const float reach = static_cast<float>(options.edge_window) + pad;
  const float lo =
      side > 0 ? std::max(segment.t_min - pad, segment.t_max - reach) : segment.t_min - pad;
  const float hi =
      side > 0 ? segment.t_max + pad : std::min(segment.t_max + pad, segment.t_min + reach);
  const auto first = std::lower_bound(view.band_t.begin(), view.band_t.end(), lo);
  const auto last = std::upper_bound(first, view.band_t.end(), hi);
  if (first == last) return {side > 0 ? segment.t_max : segment.t_min, 0};
  return EstimateEnd(std::span<const float>(&*first, static_cast<std::size_t>(last - first)), side,
                     options);
}

}  // namespace autochair::nav::doors
