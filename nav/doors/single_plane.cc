#include "nav/doors/single_plane.h"

#include "nav/doors/door_edges.h"

namespace autochair::nav::doors {

std::vector<DoorCandidate> SinglePlaneCandidates(const WallView& view, const DoorOptions& options) {
  std::vector<DoorCandidate> out;
  const float pad = CoarsePad(options);
  const auto min_width = static_cast<float>(options.min_candidate_width);
  const auto max_width = static_cast<float>(options.max_width);
  const std::vector<WallSegment>& s = view.segments;
  const auto min_length = static_cast<float>(options.min_segment_length);
  auto too_short = [&](const WallSegment& g) { return g.t_max - g.t_min < min_length; };
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (too_short(s[i])) continue;
    for (std::size_t j = i + 1; j < s.size(); ++j) {
      const float coarse_gap = s[j].t_min - s[i].t_max;
      if (coarse_gap < min_width - 2 * pad) continue;
      if (coarse_gap > max_width + 2 * pad) break;  // sorted by t_min: later gaps are wider
      if (too_short(s[j])) continue;
      const EdgeEstimate left = EstimateSegmentEnd(view, s[i], +1, pad, options);
      const EdgeEstimate right = EstimateSegmentEnd(view, s[j], -1, pad, options);
      const float width = right.t - left.t;
      if (width < min_width || width > max_width) continue;
      out.push_back({view.line, left.t, right.t, DoorKind::kSinglePlane, left.support,
                     right.support,
                     CountBandPoints(view, s[i], pad) + CountBandPoints(view, s[j], pad)});
    }
  }
  return out;
}

}  // namespace autochair::nav::doors
