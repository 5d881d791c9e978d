#include "nav/costmap/inflation.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>
#include <numbers>

namespace autochair::nav::costmap {
namespace {

// Column distances at or above this are "no lethal cell in this column" (never squared).
constexpr std::int32_t kNoColumnHit = std::numeric_limits<std::int32_t>::max() / 4;

// One row of the Felzenszwalb-Huttenlocher transform: out[x] = min_q (x - q)² + g[q]², over the
// columns q holding a lethal cell (g < kNoColumnHit). The lower envelope's breakpoints are kept
// as exact fractions (numerator / positive denominator) so there is no division or rounding.
// `v`, `zn`, `zd` are scratch of size ≥ n + 1.
void RowTransform(const std::int32_t* g, std::int32_t* out, int n, std::vector<int>& v,
                  std::vector<std::int64_t>& zn, std::vector<std::int64_t>& zd) {
  const auto f = [g](int q) {
    return static_cast<std::int64_t>(g[q]) * g[q] + static_cast<std::int64_t>(q) * q;
  };
  int k = -1;  // index of the rightmost parabola of the lower envelope
  for (int q = 0; q < n; ++q) {
    if (g[q] >= kNoColumnHit) continue;
    const std::int64_t fq = f(q);
    // Pop parabolas that q hides: those whose left breakpoint is right of where q crosses them.
    while (k > 0) {
      const int p = v[k];
      const std::int64_t num = fq - f(p), den = 2 * static_cast<std::int64_t>(q - p);
      if (num * zd[k] > zn[k] * den) break;  // crossing > breakpoint: p stays
      --k;
    }
    if (k >= 0) {
      zn[k + 1] = fq - f(v[k]);
      zd[k + 1] = 2 * static_cast<std::int64_t>(q - v[k]);
    }
    v[++k] = q;
  }
  if (k < 0) {
    std::fill(out, out + n, DistanceField::kFar);
    return;
  }
  int j = 0;
  for (int x = 0; x < n; ++x) {
    while (j < k && zn[j + 1] < x * zd[j + 1]) ++j;
    const std::int64_t dx = x - v[j];
    const std::int64_t d2 = dx * dx + static_cast<std::int64_t>(g[v[j]]) * g[v[j]];
    out[x] = static_cast<std::int32_t>(std::min<std::int64_t>(d2, DistanceField::kFar - 1));
  }
}

// Whether the bounded transform's squared distances fit in 16 bits: (K + 1)² + K² < 2^16.
constexpr int kMaxBoundedCells = 179;

// The bounded transform: d2[i] = exact squared cell distance when ≤ K², else some value > K².
// Columns first (distances clipped at K + 1), then each row takes the minimum over the 2K + 1
// neighbouring columns, a loop the compiler vectorises over 16-bit lanes.
void BoundedSquaredDistances(const Cost* cost, int w, int h, int K, InflationScratch& s) {
  const std::size_t n = static_cast<std::size_t>(w) * static_cast<std::size_t>(h);
  const auto clip = static_cast<std::uint16_t>(K + 1);
  std::vector<std::uint16_t>& g = s.column;
  g.resize(n);
  for (int x = 0; x < w; ++x) g[x] = cost[x] == kLethalCost ? 0 : clip;
  for (int y = 1; y < h; ++y) {
    const std::size_t row = static_cast<std::size_t>(y) * w;
    for (int x = 0; x < w; ++x) {
      const std::uint16_t above =
          static_cast<std::uint16_t>(std::min<int>(g[row - w + x] + 1, clip));
      g[row + x] = cost[row + x] == kLethalCost ? 0 : above;
    }
  }
  for (int y = h - 2; y >= 0; --y) {
    const std::size_t row = static_cast<std::size_t>(y) * w;
    for (int x = 0; x < w; ++x) {
      g[row + x] =
          std::min<std::uint16_t>(g[row + x], static_cast<std::uint16_t>(g[row + w + x] + 1));
    }
  }
  const auto far = static_cast<std::uint16_t>(clip * clip);  // > K² and no overflow below
  s.padded.assign(static_cast<std::size_t>(w) + 2 * K, far);
  s.d2.resize(n);
  for (int y = 0; y < h; ++y) {
    const std::size_t row = static_cast<std::size_t>(y) * w;
    std::uint16_t* padded = s.padded.data() + K;
    for (int x = 0; x < w; ++x) padded[x] = static_cast<std::uint16_t>(g[row + x] * g[row + x]);
    std::uint16_t* out = s.d2.data() + row;
    std::copy(padded, padded + w, out);
    for (int dq = 1; dq <= K; ++dq) {
      const auto dq2 = static_cast<std::uint16_t>(dq * dq);
      const std::uint16_t* left = padded - dq;
      const std::uint16_t* right = padded + dq;
      for (int x = 0; x < w; ++x) {
        const std::uint16_t a = static_cast<std::uint16_t>(left[x] + dq2);
        const std::uint16_t b = static_cast<std::uint16_t>(right[x] + dq2);
        out[x] = std::min(out[x], std::min(a, b));
      }
    }
  }
}

}  // namespace

Status InflationOptions::Validate() const {
  if (!(inflation_radius >= 0.0)) {
    return Status::Error("invalid_config", "inflation.inflation_radius must be >= 0");
  }
  if (!(cost_scaling_factor >= 0.0)) {
    return Status::Error("invalid_config", "inflation.cost_scaling_factor must be >= 0");
  }
  return Status::Ok();
}

InflationProfile::InflationProfile(const InflationOptions& options, const Footprint& footprint,
                                   double resolution)
    : options_(options),
      resolution_(resolution),
      inscribed_(footprint.InscribedRadius()),
      circumscribed_(footprint.CircumscribedRadius()) {
  assert(resolution > 0);
  const double r_cells = std::max(0.0, options_.inflation_radius) / resolution;
  radius_cells_ = static_cast<int>(std::floor(r_cells + 1e-9));
  const auto max_d2 = static_cast<std::int64_t>(std::floor(r_cells * r_cells + 1e-9));
  // Inscribed cells may lie beyond a tiny inflation radius: they are still 253.
  const double i_cells = inscribed_ / resolution;
  const auto max_d2_inscribed = static_cast<std::int64_t>(std::floor(i_cells * i_cells + 1e-9));
  lut_.resize(static_cast<std::size_t>(std::max(max_d2, max_d2_inscribed) + 1));
  for (std::size_t d2 = 0; d2 < lut_.size(); ++d2) {
    lut_[d2] = CostAtDistance(std::sqrt(static_cast<double>(d2)) * resolution);
  }
  radius_cells_ = std::max(radius_cells_, static_cast<int>(std::floor(i_cells + 1e-9)));
  // Reach of the checked footprint from any pose within a cell, relative to that cell's centre.
  const double reach = circumscribed_ + std::numbers::sqrt2 * resolution;
  circumscribed_within_inflation_ = reach <= options_.inflation_radius;
  circumscribed_cost_ =
      circumscribed_within_inflation_ ? std::max<Cost>(1, CostAtDistance(reach)) : Cost{1};
}

Cost InflationProfile::CostAtDistance(double d) const {
  constexpr double kEps = 1e-9;  // m: cell-centre distances computed two ways must agree
  if (d <= kEps) return kLethalCost;
  if (d <= inscribed_ + kEps) return kInscribedCost;
  const double radius = options_.inflation_radius;
  if (d > radius + kEps) return kFreeCost;
  const double span = radius - inscribed_;  // > 0 here
  const double t = std::clamp(d - inscribed_, 0.0, span);
  const double k = options_.cost_scaling_factor;
  double fraction;  // 1 at the inscribed radius, 0 at the inflation radius
  if (k * span < 1e-6) {
    fraction = 1.0 - t / span;
  } else {
    const double tail = std::exp(-k * span);
    fraction = (std::exp(-k * t) - tail) / (1.0 - tail);
  }
  const double cost = 1.0 + (kMaxGradedCost - 1) * fraction;
  return static_cast<Cost>(std::clamp(std::lround(cost), 1L, static_cast<long>(kMaxGradedCost)));
}

double DistanceField::Distance(CellIndex c) const {
  const std::int32_t d2 = SquaredCells(c);
  if (d2 == kFar) return std::numeric_limits<double>::infinity();
  return std::sqrt(static_cast<double>(d2)) * resolution();
}

double DistanceField::DistanceAt(const Eigen::Vector2d& p, double outside) const {
  const std::optional<CellIndex> c = WorldToCell(p);  // nullopt off the map and for NaN
  return c ? Distance(*c) : outside;
}

void ComputeDistanceField(const Costmap& map, DistanceField& out, double max_distance) {
  static_cast<GridGeometry&>(out) = map;
  const int w = map.width(), h = map.height();
  const std::size_t n = static_cast<std::size_t>(w) * static_cast<std::size_t>(h);
  out.d2_.resize(n);
  if (n == 0) return;
  const double bound_cells = std::ceil(max_distance / map.resolution() - 1e-9);
  if (bound_cells <= kMaxBoundedCells) {
    const int K = std::max(0, static_cast<int>(bound_cells));
    InflationScratch s;
    BoundedSquaredDistances(map.costs().data(), w, h, K, s);
    const std::int32_t k2 = K * K;
    for (std::size_t i = 0; i < n; ++i) out.d2_[i] = s.d2[i] <= k2 ? s.d2[i] : DistanceField::kFar;
    return;
  }
  // Pass 1, along columns, row by row for cache locality: vertical distance to the nearest
  // lethal cell in the same column (two sweeps).
  std::vector<std::int32_t> g(n);
  const Cost* cost = map.costs().data();
  for (int x = 0; x < w; ++x) g[x] = cost[x] == kLethalCost ? 0 : kNoColumnHit;
  for (int y = 1; y < h; ++y) {
    const std::size_t row = static_cast<std::size_t>(y) * w;
    for (int x = 0; x < w; ++x) {
      const std::int32_t above = g[row - w + x];
      g[row + x] = cost[row + x] == kLethalCost ? 0 : (above < kNoColumnHit ? above + 1 : above);
    }
  }
  for (int y = h - 2; y >= 0; --y) {
    const std::size_t row = static_cast<std::size_t>(y) * w;
    for (int x = 0; x < w; ++x) {
      const std::int32_t below = g[row + w + x];
      if (below + 1 < g[row + x]) g[row + x] = below + 1;
    }
  }
  // Pass 2, along rows: the lower envelope of parabolas.
  std::vector<int> v(static_cast<std::size_t>(w) + 1);
  std::vector<std::int64_t> zn(static_cast<std::size_t>(w) + 1), zd(zn.size());
  for (int y = 0; y < h; ++y) {
    const std::size_t row = static_cast<std::size_t>(y) * w;
    RowTransform(g.data() + row, out.d2_.data() + row, w, v, zn, zd);
  }
}

DistanceField ComputeDistanceField(const Costmap& map, double max_distance) {
  DistanceField field;
  ComputeDistanceField(map, field, max_distance);
  return field;
}

double FootprintClearance(const DistanceField& field, const Pose2& map_T_base,
                          const Footprint& footprint, double off_map) {
  double best_d2 = std::numeric_limits<double>::infinity();  // squared cells
  const double off_map_cells = off_map / field.resolution();
  ForEachCellUnderFootprint(
      field.origin(), field.resolution(), map_T_base, footprint, [&](CellIndex cell) {
        const double d2 = field.Contains(cell)
                              ? (field.SquaredCells(cell) == DistanceField::kFar
                                     ? std::numeric_limits<double>::infinity()
                                     : static_cast<double>(field.SquaredCells(cell)))
                              : off_map_cells * off_map_cells;
        best_d2 = std::min(best_d2, d2);
        return best_d2 > 0.0;
      });
  return std::sqrt(best_d2) * field.resolution();
}

void InflateWindow(Costmap& map, const CellWindow& window, const InflationProfile& profile,
                   InflationScratch& scratch) {
  const CellWindow win{std::max(window.x0, 0), std::max(window.y0, 0),
                       std::min(window.x1, map.width()), std::min(window.y1, map.height())};
  if (win.empty()) return;
  assert(std::abs(profile.resolution() - map.resolution()) < 1e-9 * map.resolution());
  // Obstacles farther than the radius from the window cannot reach it.
  const int m = profile.radius_cells() + 1;
  const CellWindow region{std::max(win.x0 - m, 0), std::max(win.y0 - m, 0),
                          std::min(win.x1 + m, map.width()), std::min(win.y1 + m, map.height())};
  const int rw = region.x1 - region.x0, rh = region.y1 - region.y0;
  const Cost* source = map.costs().data();
  if (!(region == CellWindow::All(map))) {
    scratch.region.resize(static_cast<std::size_t>(rw) * rh);
    for (int y = 0; y < rh; ++y) {
      const Cost* src = &map.costs()[map.Index({region.x0, region.y0 + y})];
      std::copy(src, src + rw, &scratch.region[static_cast<std::size_t>(y) * rw]);
    }
    source = scratch.region.data();
  }
  const bool inflate_unknown = profile.options().inflate_unknown;
  const auto write = [&](const auto* d2) {  // d2 over the region, row-major
    for (int y = win.y0; y < win.y1; ++y) {
      Cost* row = &map.costs()[map.Index({0, y})];
      const auto* drow = d2 + static_cast<std::size_t>(y - region.y0) * rw;
      for (int x = win.x0; x < win.x1; ++x) {
        row[x] = CombineInflated(row[x], profile.CostAtSquaredCells(drow[x - region.x0]),
                                 inflate_unknown);
      }
    }
  };
  if (profile.radius_cells() + 1 <= kMaxBoundedCells) {
    BoundedSquaredDistances(source, rw, rh, profile.radius_cells() + 1, scratch);
    write(scratch.d2.data());
  } else {
    // Radii over 9 m at 5 cm: the exact transform of the region.
    Costmap copy(Eigen::Vector2d::Zero(), map.resolution(), rw, rh);
    std::copy(source, source + copy.costs().size(), copy.costs().begin());
    ComputeDistanceField(copy, scratch.field);
    write(scratch.field.squared_cells().data());
  }
}

void Inflate(const Costmap& in, const InflationProfile& profile, Costmap& out) {
  if (&out != &in) out = in;
  InflationScratch scratch;
  InflateWindow(out, CellWindow::All(out), profile, scratch);
}

void Inflate(const Costmap& in, const Footprint& footprint, const InflationOptions& options,
             Costmap& out) {
  Inflate(in, InflationProfile(options, footprint, in.resolution()), out);
}

Costmap Inflated(const Costmap& in, const Footprint& footprint, const InflationOptions& options) {
  Costmap out;
  Inflate(in, footprint, options, out);
  return out;
}

}  // namespace autochair::nav::costmap
